// The recorder: landmark frames -> tracks of poses, marked frames and key positions
// (design §1.2-1.3, §4.7-4.9; math §3.4, §4).
#include "dqm/capture/recorder.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dqm/capture/body_pose.hpp"
#include "dqm/capture/world.hpp"

namespace dqm::capture {

std::string_view toString(CaptureKind k) {
  switch (k) {
    case CaptureKind::kHand: return "hand";
    case CaptureKind::kJoints: return "joints";
    case CaptureKind::kLimbs: return "limbs";
  }
  return "?";
}

CaptureMode CaptureMode::hand(Hand h, Space s, bool key_positions) {
  return {CaptureKind::kHand, s, key_positions, {BodyPart::of(h)}};
}

CaptureMode CaptureMode::joints(const std::vector<Joint>& j, Space s, bool key_positions) {
  CaptureMode m{CaptureKind::kJoints, s, key_positions, {}};
  for (Joint x : j) m.parts.push_back(BodyPart::of(x));
  return m;
}

CaptureMode CaptureMode::limbs(const std::vector<Limb>& l, Space s, bool key_positions) {
  CaptureMode m{CaptureKind::kLimbs, s, key_positions, {}};
  for (Limb x : l) m.parts.push_back(BodyPart::of(x));
  return m;
}

void CaptureMode::validate() const {
  if (parts.empty()) throw std::invalid_argument("capture mode: no body part selected");
  const PartKind want = kind == CaptureKind::kHand     ? PartKind::kHand
                        : kind == CaptureKind::kJoints ? PartKind::kJoint
                                                       : PartKind::kLimb;
  if (kind == CaptureKind::kHand && parts.size() != 1)
    throw std::invalid_argument("capture mode: hand capture follows exactly one hand");
  const int count = want == PartKind::kHand ? 2 : want == PartKind::kJoint ? kJointCount : kLimbCount;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (parts[i].kind != want || parts[i].id < 0 || parts[i].id >= count)
      throw std::invalid_argument("capture mode: part " + std::to_string(i) + " is not a " +
                                  std::string(toString(kind)) + " part");
    for (std::size_t k = 0; k < i; ++k)
      if (parts[k] == parts[i])
        throw std::invalid_argument("capture mode: '" + name(parts[i]) + "' selected twice");
  }
}

std::string describe(const CaptureMode& m) {
  std::string s(toString(m.space));
  if (m.kind == CaptureKind::kHand) {
    s += m.key_positions ? " key-position capture" : " continuous capture";
  } else {
    s += m.kind == CaptureKind::kJoints ? " joint capture" : " limb capture";
    if (m.key_positions) s += " with key positions";
  }
  s += m.kind == CaptureKind::kHand ? ", " : ": ";
  for (std::size_t i = 0; i < m.parts.size(); ++i) s += (i ? ", " : "") + name(m.parts[i]);
  return s;
}

const Track* Capture::find(const BodyPart& p) const {
  for (const auto& t : tracks)
    if (t.part == p) return &t;
  return nullptr;
}
Track* Capture::find(const BodyPart& p) {
  for (auto& t : tracks)
    if (t.part == p) return &t;
  return nullptr;
}

Recorder::Recorder(RecorderOptions opt) : opt_(std::move(opt)), gesture_(opt_.gesture) {
  opt_.mode.validate();
  opt_.keys.validate();
  if (opt_.smoothing) opt_.smoothing->validate();
  if (opt_.frame == PoseFrame::kCamera) {
    if (opt_.mode.space != Space::kSpatial)
      throw std::invalid_argument(
          "capture: the camera frame is for spatial capture (planar capture is in the image plane, px)");
    if (!opt_.camera) throw std::invalid_argument("capture: the camera frame needs the camera's intrinsics");
    framer_.emplace(*opt_.camera, opt_.pose.min_visibility);  // validates them
  }
  reset();
}

void Recorder::reset() {
  gesture_.reset();
  capture_ = Capture{};
  capture_.mode = opt_.mode;
  capture_.frame = opt_.frame;
  if (framer_) framer_->reset();
  for (const auto& p : opt_.mode.parts) capture_.tracks.push_back(Track{p, {}, {}, {}, {}});
  detectors_.clear();
  if (opt_.mode.key_positions)
    for (const auto& p : opt_.mode.parts)
      detectors_.emplace_back(opt_.keys,
                              p.kind == PartKind::kJoint ? KeyMetric::kPoint : KeyMetric::kPose);
  filters_.clear();
  if (opt_.smoothing)
    for (std::size_t i = 0; i < opt_.mode.parts.size(); ++i) filters_.emplace_back(*opt_.smoothing);
  frame_times_.clear();
  hand_keys_.assign(opt_.mode.parts.size(), HandKeyState{});
  started_ = false;
  have_last_t_ = false;
}

const KeyPositionDetector* Recorder::detector(std::size_t track) const {
  return track < detectors_.size() ? &detectors_[track] : nullptr;
}

void Recorder::beginCapture(double t) {
  capture_ = Capture{};
  capture_.mode = opt_.mode;
  capture_.frame = opt_.frame;
  if (framer_) framer_->reset();
  for (const auto& p : opt_.mode.parts) capture_.tracks.push_back(Track{p, {}, {}, {}, {}});
  for (auto& d : detectors_) d.reset();
  for (auto& f : filters_) f.reset();
  capture_.t_start = t;
  capture_.t_stop = t;
  frame_times_.clear();
  hand_keys_.assign(opt_.mode.parts.size(), HandKeyState{});
  have_last_t_ = false;
  started_ = true;
}

void Recorder::start(double t) {
  if (recording()) return;
  gesture_.commandStart(t);
  beginCapture(t);
}

void Recorder::stop(double t) {
  const bool was = recording();
  gesture_.commandStop(t);
  if (was && !recording()) refineHandKeys();
}

bool Recorder::handKeys(std::size_t track) const {
  return opt_.mode.key_positions && opt_.mode.space == Space::kSpatial && track < hand_keys_.size() &&
         capture_.tracks[track].part.kind == PartKind::kHand;
}

std::optional<DualQuaternion> Recorder::handKey(std::size_t track, const HandKeyState::Pause& p,
                                                const DualQuaternion& sign_of) const {
  const HandKeyState& st = hand_keys_[track];
  const Hand side = capture_.tracks[track].part.hand();
  if (p.camera) {
    const auto shape = st.world_shape.shape();
    if (!shape || !capture_.camera) return std::nullopt;
    return handKeyInC(*shape, st.world_shape.count(), p.world, p.image, *capture_.camera, p.seed, p.wrist_z, side,
                      sign_of);
  }
  const auto shape = st.shape.shape();
  if (!shape) return std::nullopt;
  return handKeyFromShape(*shape, st.shape.count(), p.shape, side, sign_of);
}

void Recorder::refineHandKeys() {
  // Every key from the shape of the whole recording (hand_keys.hpp); a pause that fails the shape
  // test keeps the detector's mean pose.
  for (std::size_t i = 0; i < capture_.tracks.size(); ++i) {
    if (!handKeys(i)) continue;
    HandKeyState& st = hand_keys_[i];
    Track& tr = capture_.tracks[i];
    const auto shape = st.shape.shape();
    if (!shape || st.pauses.size() != tr.key_positions.size()) continue;
    for (std::size_t k = 0; k < tr.key_positions.size(); ++k) {
      PoseSample key = st.detected[k];
      if (auto q = handKey(i, st.pauses[k], key.pose)) key.pose = *q;
      if (k > 0) key.pose = alignedTo(tr.key_positions[k - 1].pose, key.pose);  // design §3 signs
      tr.key_positions[k] = key;
    }
  }
}

double Recorder::elapsed() const {
  const GestureState& g = gesture_.state();
  if (g.phase != GesturePhase::kRecording) return g.elapsed;
  return have_last_t_ ? std::max(0.0, last_t_ - g.record_start) : 0.0;
}

PushResult Recorder::push(const LandmarkFrame& f) {
  PushResult r;
  if (opt_.control == StartStop::kGesture) {
    r.event = gesture_.update(f);
    if (r.event == GestureEvent::kRecordingStarted) beginCapture(f.t);
    if (r.event == GestureEvent::kRecordingStopped) {
      // design §4.8: drop the poses recorded while the stop gesture was held.
      r.dropped = dropFrom(gesture_.state().drop_from);
      refineHandKeys();
      return r;
    }
  }
  if (!gesture_.recording()) return r;
  if (!started_) beginCapture(f.t);
  recordFrame(f, r);
  return r;
}

void Recorder::recordFrame(const LandmarkFrame& f, PushResult& r) {
  auto markAll = [&](FrameStatus s) {
    for (auto& t : capture_.tracks) t.marked.push_back({f.t, f.frame, s});
  };
  if (!std::isfinite(f.t)) {
    markAll(FrameStatus::kNonFinite);
    return;
  }
  if (have_last_t_ && f.t < last_t_) {
    markAll(FrameStatus::kOutOfOrder);
    return;
  }
  if (f.width <= 0 || f.height <= 0) {
    markAll(FrameStatus::kSizeChanged);
    return;
  }
  if (frame_times_.empty()) {
    capture_.width = f.width;
    capture_.height = f.height;
    capture_.t_start = f.t;
  } else if (f.width != capture_.width || f.height != capture_.height) {
    markAll(FrameStatus::kSizeChanged);
    return;
  }
  have_last_t_ = true;
  last_t_ = f.t;
  r.recorded = true;
  frame_times_.push_back(f.t);
  capture_.frames = frame_times_.size();
  capture_.t_stop = f.t;

  // The frame of the poses: W (design §3), or C by PnP of the world landmarks (camera_frame.hpp).
  std::optional<CameraFrameResult> placed;
  if (framer_) {
    placed = framer_->place(f);  // intrinsics of another aspect ratio: std::invalid_argument
    capture_.camera = framer_->intrinsicsUsed();
  }
  const WorldFrame w = placed ? placed->frame : toWorld(f);
  PoseOptions po = opt_.pose;
  if (placed) po.min_length = 1e-4;  // metres in C: 0.1 mm
  for (std::size_t i = 0; i < capture_.tracks.size(); ++i) {
    Track& tr = capture_.tracks[i];
    if (placed) {  // a part seen but not placed in C: why
      const FrameStatus st = tr.part.kind == PartKind::kHand ? placed->hand(tr.part.hand()) : placed->body;
      if (st != FrameStatus::kOk && st != FrameStatus::kMissingPose && st != FrameStatus::kMissingHand) {
        tr.marked.push_back({f.t, f.frame, st});
        continue;
      }
    }
    const PoseResult pr = partPose(w, tr.part, opt_.mode.space, po);
    if (!pr.ok()) {
      tr.marked.push_back({f.t, f.frame, pr.status});  // design §4.9: mark, invent nothing
      continue;
    }
    PoseSample s{f.t, f.frame, *pr.pose};
    if (i < filters_.size()) s.pose = filters_[i].filter(s.t, s.pose);  // live One Euro smoothing
    if (!tr.poses.empty()) s.pose = alignedTo(tr.poses.back().pose, s.pose);  // design §3 signs
    tr.poses.push_back(s);
    tr.recorded.push_back(s);
    r.added.push_back({i, false, s});
    std::optional<HandPoints21> aligned;
    const bool hk = handKeys(i);
    if (hk) {
      const auto& hand = tr.part.hand() == Hand::kLeft ? w.left_hand : w.right_hand;
      HandKeyState& st = hand_keys_[i];
      if (hand) aligned = st.shape.add(hand->p);
      if (aligned) {
        HandKeyState::Frame fr;
        fr.t = f.t;
        fr.raw = hand->p;
        fr.aligned = *aligned;
        const bool left = tr.part.hand() == Hand::kLeft;
        const auto& wl = left ? f.left_hand_world : f.right_hand_world;
        const auto& il = left ? f.left_hand : f.right_hand;
        const std::optional<PnpResult> pnp = !placed ? std::nullopt : left ? placed->left_pnp : placed->right_pnp;
        if (placed && wl && il && pnp && pnp->ok()) {
          for (std::size_t j = 0; j < fr.world.size(); ++j) {
            fr.world[j] = {(*wl)[j].x, (*wl)[j].y, (*wl)[j].z};
            fr.image[j] = {(*il)[j].x * f.width, (*il)[j].y * f.height};  // px (camera_frame.hpp)
          }
          if (auto wa = st.world_shape.add(fr.world)) {
            fr.camera = true;
            fr.world_aligned = *wa;
            fr.depth_from_body = left ? placed->left_depth_from_body : placed->right_depth_from_body;
            fr.wrist_z = hand->p[hand::kWrist].z();
            fr.pnp = pnp->object_to_camera;
          }
        }
        st.recent.push_back(fr);
        // the frames a key can average: at most those of the last hold (+ 1 s of slack)
        while (st.recent.front().t < f.t - opt_.keys.hold - 1.0) st.recent.pop_front();
      }
    }
    if (i < detectors_.size()) {
      if (auto ev = detectors_[i].push(s)) {
        PoseSample key = ev->key;
        if (hk) {
          // The pause's frames: those of the last half of the hold among the ones the detector
          // averaged (hand_keys.hpp: the move into the pause may still be fading out in the first).
          HandKeyState& st = hand_keys_[i];
          PauseShapeSum sum, world;
          HandKeyState::Pause pause;
          pause.camera = placed.has_value();
          pause.image.fill(Eigen::Vector2d::Zero());
          std::size_t fromBody = 0;
          double wristZ = 0;
          const std::size_t n = std::min(ev->averaged, st.recent.size());
          const double from = key.t - 0.5 * opt_.keys.hold - 1e-6;
          for (std::size_t j = st.recent.size() - n; j < st.recent.size(); ++j) {
            const HandKeyState::Frame& e = st.recent[j];
            if (e.t < from) continue;
            sum.add(e.raw, e.aligned);
            if (!e.camera) {
              pause.camera = false;  // C needs every frame's world and image landmarks
              continue;
            }
            world.add(e.world, e.world_aligned);
            for (std::size_t q = 0; q < pause.image.size(); ++q) pause.image[q] += e.image[q];
            fromBody += e.depth_from_body ? 1 : 0;
            wristZ += e.wrist_z;
            pause.seed = e.pnp;
          }
          pause.shape = sum.result();
          pause.world = world.result();
          if (pause.camera && world.count() > 0) {
            const double m = static_cast<double>(world.count());
            for (auto& q : pause.image) q /= m;
            // the depth rule of the pause's frames (HandDepth): the mean wrist depth when they
            // took it from the body (most of them), else the hand's own PnP
            if (2 * fromBody > world.count()) pause.wrist_z = wristZ / m;
          }
          st.pauses.push_back(pause);
          st.detected.push_back(key);
          if (auto q = handKey(i, st.pauses.back(), key.pose)) key.pose = *q;  // live: the shape so far; again at the stop
        }
        if (!tr.key_positions.empty()) key.pose = alignedTo(tr.key_positions.back().pose, key.pose);
        tr.key_positions.push_back(key);
        r.added.push_back({i, true, key});
        ++r.new_keys;
      }
    }
  }
}

std::size_t Recorder::dropFrom(double t0) {
  std::size_t dropped = 0;
  auto late = [t0](const auto& s) { return s.t >= t0; };
  for (auto& tr : capture_.tracks) {
    const auto n = tr.poses.size();
    std::erase_if(tr.poses, late);
    dropped += n - tr.poses.size();
    std::erase_if(tr.recorded, late);
    std::erase_if(tr.key_positions, late);
    const std::size_t idx = static_cast<std::size_t>(&tr - capture_.tracks.data());
    if (idx < hand_keys_.size()) {
      HandKeyState& st = hand_keys_[idx];
      while (!st.detected.empty() && st.detected.back().t >= t0) {
        st.detected.pop_back();
        st.pauses.pop_back();
      }
    }
    std::erase_if(tr.marked, late);
  }
  std::erase_if(frame_times_, [t0](double t) { return t >= t0; });
  capture_.frames = frame_times_.size();
  capture_.t_stop = frame_times_.empty() ? capture_.t_start : frame_times_.back();
  return dropped;
}

Capture captureSequence(const std::vector<LandmarkFrame>& frames, const RecorderOptions& opt) {
  Recorder rec(opt);
  if (frames.empty()) return rec.capture();
  if (opt.control == StartStop::kCommand) rec.start(frames.front().t);
  for (const auto& f : frames) rec.push(f);
  if (rec.recording()) rec.stop(frames.back().t);
  return rec.capture();
}

void smoothCaptureOffline(Capture& c, const PoseFilterOptions& filter, const KeyPositionOptions& keys) {
  filter.validate();
  keys.validate();
  for (auto& tr : c.tracks) {
    tr.poses = filterPosesOffline(tr.poses, filter);
    tr.recorded = tr.poses;
    if (!c.mode.key_positions) continue;
    tr.key_positions.clear();
    const KeyMetric metric = tr.part.kind == PartKind::kJoint ? KeyMetric::kPoint : KeyMetric::kPose;
    for (const auto& ev : detectKeyPositions(tr.poses, keys, metric)) {
      PoseSample key = ev.key;
      if (!tr.key_positions.empty()) key.pose = alignedTo(tr.key_positions.back().pose, key.pose);
      tr.key_positions.push_back(key);  // sign-aligned among themselves (design §3)
    }
  }
}

}  // namespace dqm::capture
