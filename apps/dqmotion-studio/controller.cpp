#include "controller.hpp"
#include "recording_journal.hpp"
#include "script_actions.hpp"
#include "views.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "dqm/io/calibration_file.hpp"
#include "dqm/io/convert.hpp"
#include "dqm/io/design.hpp"
#include "dqm/io/error.hpp"
#include "dqm/io/formats.hpp"
#include "dqm/io/journal.hpp"
#include "dqm/io/landmarks_jsonl.hpp"
#include "dqm/io/number_format.hpp"
#include "dqm/io/session.hpp"
#include "dqm/render/color.hpp"
#include "dqm/render/figure.hpp"
#include "dqm/render/image.hpp"
#include "dqm/render/renderer.hpp"

namespace dqm::studio {
namespace fs = std::filesystem;
using capture::BodyPart;
using capture::FrameStatus;
using capture::PartKind;

const char* toString(CaptureType t) {
  switch (t) {
    case CaptureType::kNone: return "none";
    case CaptureType::kContinuous: return "continuous";
    case CaptureType::kKeyPosition: return "key-position";
    case CaptureType::kLimb: return "limb";
    case CaptureType::kJoint: return "joint";
  }
  return "?";
}

const char* toString(FrameSetting f) {
  switch (f) {
    case FrameSetting::kAuto: return "auto";
    case FrameSetting::kCamera: return "camera";
    case FrameSetting::kPixels: return "pixels";
  }
  return "?";
}

std::optional<FrameSetting> parseFrameSetting(const std::string& s) {
  for (auto f : {FrameSetting::kAuto, FrameSetting::kCamera, FrameSetting::kPixels})
    if (s == toString(f)) return f;
  return std::nullopt;
}

namespace {

}  // namespace

Controller::Controller() : choices_(defaultMotionChoices()) {
  addScriptActions();
  camera.frame(render::Box3(Vec3(-320, -240, -100), Vec3(320, 240, 100)), render::View::kFront, 4.0 / 3.0); }
Controller::~Controller() = default;

// ---- inputs ---------------------------------------------------------------------------------

void Controller::loadLandmarks(const fs::path& path) {
  setLandmarks(io::readLandmarksJsonl(path.string()), path.string());
}

void Controller::setLandmarks(std::vector<capture::LandmarkFrame> frames, std::string source) {
  if (recording()) throw std::invalid_argument("stop recording before changing the source");
  play_.openFrames(std::move(frames), std::move(source));
  live_status.clear();
  resetDepth();
  message_ = "source: " + play_.name() + " (" + std::to_string(play_.frames().size()) + " frames)";
  const FramePlan plan = framePlan();
  if (!plan.note.empty()) message_ += "; " + plan.note;
}

bool Controller::pushFrame(const capture::LandmarkFrame& f) {
  play_.deliver(f);
  if (!depth_skip_) updateDepth(f);
  if (!recording_.active()) return false;
  const auto r = recording_.push(f, message_);  // journaled, and kept when recorded
  if (r.new_keys) {
    message_ = "key position taken at t = " + std::to_string(f.t) + " s";
    ++edits_;
  }
  if (r.recorded) {
    ++edits_;
    if (frame_recorded) frame_recorded(f);
  }
  if (r.event == capture::GestureEvent::kRecordingStarted) message_ = "recording (gesture)";
  if (r.event == capture::GestureEvent::kRecordingStopped) {
    finishRecording(recording_.stop(f.t), "recording stopped by the gesture (" + std::to_string(r.dropped) +
                                              " poses of the stop gesture dropped)");
    recording_.closeJournal(f.t, message_);
  }
  return r.recorded;
}

void Controller::setLiveSource(std::string name, double fps) {
  if (recording()) throw std::invalid_argument("stop recording before changing the source");
  play_.openLive(std::move(name), fps);
  resetDepth();
  message_ = "source: " + play_.name();
}

std::size_t Controller::advance(std::size_t n) {
  std::size_t done = 0;
  for (; done < n; ++done) {
    const capture::LandmarkFrame* f = play_.next(/*mayLoop=*/!recording());
    if (!f) break;
    // The depth readout needs the last second only: a long advance (record-all) skips the PnP of
    // the frames long before its end.
    depth_skip_ = n - done > 256;
    pushFrame(*f);
  }
  depth_skip_ = false;
  return done;
}

void Controller::rewind() {
  play_.rewind();
  resetDepth();
}

void Controller::importFile(const fs::path& path) {
  const auto format = io::detectInputFormat(path);
  if (format == io::FileFormat::kLandmarksJsonl) {
    loadLandmarks(path);
    return;
  }
  if (format == io::FileFormat::kSessionJson) {
    openSession(path);
    return;
  }
  io::TrackSet set = io::readTracks(path);
  std::vector<bool> timed;
  capture::Capture c = io::captureFromTracks(set, &timed);
  if (c.tracks.empty()) throw std::invalid_argument(path.string() + ": no poses to import");
  play_.rename(path.string());
  newCapture(std::move(c), std::move(timed));
  std::string notes;
  for (const auto& n : set.notes) notes += " " + n;
  message_ = "imported " + path.filename().string() + " (" + io::toString(format) + ", " +
             std::to_string(capture_->tracks.size()) + " tracks)." + notes;
}

// ---- type of capture ------------------------------------------------------------------------

void Controller::setCaptureType(CaptureType t) {
  if (recording()) throw std::invalid_argument("cannot change the type of capture while recording");
  type_ = t;
  if (t == CaptureType::kLimb || t == CaptureType::kJoint) view.selection_ui = true;
}

void Controller::setSpace(capture::Space s) {
  if (recording()) throw std::invalid_argument("cannot change planar/spatial while recording");
  if (type_ == CaptureType::kNone) throw std::invalid_argument("choose a type of capture first");
  space_ = s;
}

void Controller::toggleJoint(capture::Joint j) {
  if (!joints_.erase(j)) joints_.insert(j);
}
void Controller::toggleLimb(capture::Limb l) {
  if (!limbs_.erase(l)) limbs_.insert(l);
}

std::vector<BodyPart> Controller::chosenParts() const {
  std::vector<BodyPart> out;
  if (type_ == CaptureType::kJoint)
    for (auto j : joints_) out.push_back(BodyPart::of(j));
  if (type_ == CaptureType::kLimb)
    for (auto l : limbs_) out.push_back(BodyPart::of(l));
  return out;
}

std::string Controller::whyCannotRecord() const {
  if (recording()) return "already recording";
  if (type_ == CaptureType::kNone) return "choose a type of capture";
  if (!space_) return "choose planar or spatial";
  if ((type_ == CaptureType::kJoint || type_ == CaptureType::kLimb) && chosenParts().empty())
    return type_ == CaptureType::kJoint ? "select at least one joint" : "select at least one limb";
  return "";
}

bool Controller::canStartRecording() const { return whyCannotRecord().empty(); }

capture::RecorderOptions Controller::recorderOptions(bool byGesture, capture::PoseFrame frame,
                                                     const std::optional<capture::CameraIntrinsics>& intrinsics) const {
  capture::RecorderOptions opt;
  switch (type_) {
    case CaptureType::kContinuous: opt.mode = capture::CaptureMode::hand(capture::Hand::kRight, *space_, false); break;
    case CaptureType::kKeyPosition: opt.mode = capture::CaptureMode::hand(capture::Hand::kRight, *space_, true); break;
    case CaptureType::kJoint: opt.mode = capture::CaptureMode::joints({joints_.begin(), joints_.end()}, *space_, false); break;
    case CaptureType::kLimb: opt.mode = capture::CaptureMode::limbs({limbs_.begin(), limbs_.end()}, *space_, false); break;
    case CaptureType::kNone: break;
  }
  opt.control = byGesture ? capture::StartStop::kGesture : capture::StartStop::kCommand;
  // The frame fixed at the recording's start (framePlan): in C the thresholds are in metres.
  opt.frame = frame;
  opt.camera = intrinsics;
  const bool metric = frame == capture::PoseFrame::kCamera;
  if (metric) opt.keys = capture::KeyPositionOptions::metricDefaults();
  if (smoothing_) opt.smoothing = metric ? capture::PoseFilterOptions::metricDefaults() : capture::PoseFilterOptions{};
  return opt;
}

void Controller::startRecording(bool byGesture) {
  const std::string why = whyCannotRecord();
  if (!why.empty()) throw std::invalid_argument("cannot start recording: " + why);
  if (recording_.journal().pending())
    throw std::invalid_argument("cannot start recording: an unfinished recording is waiting in " +
                                recording_.journal().pending()->path.string() + "; Recover or Discard it first");
  const FramePlan plan = framePlan();
  if (!plan.problem.empty()) throw std::invalid_argument("cannot start recording: " + plan.problem);
  // the frame and intrinsics are fixed at the start
  const capture::RecorderOptions opt = recorderOptions(byGesture, plan.frame, plan.camera);
  const capture::LandmarkFrame* at = play_.atCursor() ? play_.atCursor() : play_.current();
  const double t = at ? at->t : 0.0;
  const std::string where = plan.frame == capture::PoseFrame::kCamera
                                ? " in frame C (m), camera " + plan.camera->source
                                : " in frame W (px)" + (plan.note.empty() ? "" : ": " + plan.note);
  message_ = byGesture ? "hold the index fingertip in the green circle to start recording" + where
                       : "recording: " + capture::describe(opt.mode) + where;
  recording_.start(opt, t, journalMeta(opt, t), message_);
  view.selection_ui = false;  // show the live skeleton while recording
}

void Controller::stopRecording() {
  if (!recording_.active()) throw std::invalid_argument("not recording");
  const double t = play_.current() ? play_.current()->t : 0.0;
  finishRecording(recording_.stop(t), "recording stopped");
  recording_.closeJournal(t, message_);
}

void Controller::finishRecording(FinishedRecording done, const std::string& how) {
  std::vector<capture::LandmarkFrame> body = done.frames;  // the body exports' frames (all segments)
  keepSegments(std::move(done));  // the capture: the longest segment; its quality report
  capture_body_ = std::move(body);
  capture_body_source_ = play_.name();
  std::size_t warnings = 0;
  for (const auto& l : quality_) warnings += l.rfind("WARNING: ", 0) == 0 ? 1 : 0;
  message_ = how + ": " + std::to_string(capture_->frames) + " frames, " + std::to_string(poseCount()) +
             " poses, " + std::to_string(keyCount()) + " key positions in frame " +
             (capture_->frame == capture::PoseFrame::kCamera ? "C (m)" : "W (px)");
  // The report's headline: the first part's line (its depth noise), then every warning.
  for (const auto& l : quality_)
    if (l.rfind("WARNING: ", 0) == 0) message_ += "; " + l;
  if (warnings == 0 && quality_.size() > 1) message_ += "; quality: " + quality_.back();
}

// ---- the frame of spatial capture, the camera, the depth readout ---------------------------

void Controller::setFrameSetting(FrameSetting f) {
  if (recording()) throw std::invalid_argument("cannot change the frame while recording");
  frame_setting_ = f;
  message_ = std::string("frame of spatial capture: ") + toString(f);
  const FramePlan plan = framePlan();
  if (!plan.note.empty()) message_ += " (" + plan.note + ")";
  if (!plan.problem.empty()) message_ += " (" + plan.problem + ")";
}

void Controller::setFov(double deg) {
  if (recording()) throw std::invalid_argument("cannot change the camera while recording");
  if (!std::isfinite(deg) || deg <= 0 || deg >= 180)
    throw std::invalid_argument("fov: a horizontal field of view in degrees, between 0 and 180");
  fov_ = deg;
  fov_given_ = true;
  calibration_.reset();
  calibration_path_.clear();
  resetDepth();
  std::ostringstream m;
  m << "camera: horizontal field of view " << deg << " deg (no calibration)";
  message_ = m.str();
}

void Controller::loadCalibration(const fs::path& path) {
  if (recording()) throw std::invalid_argument("cannot change the camera while recording");
  capture::CameraIntrinsics k = io::loadIntrinsics(path);  // io::ParseError: settings unchanged
  const capture::LandmarkFrame* f = play_.current() ? play_.current() : !play_.frames().empty() ? &play_.frames()[std::min(play_.cursor(), play_.frames().size() - 1)] : nullptr;
  if (f && f->width > 0 && f->height > 0) (void)io::loadIntrinsics(path, f->width, f->height);  // another aspect ratio
  calibration_ = std::move(k);
  calibration_path_ = path;
  resetDepth();
  message_ = "camera: " + capture::describe(*calibration_);
}

void Controller::clearCalibration() {
  if (recording()) throw std::invalid_argument("cannot change the camera while recording");
  calibration_.reset();
  calibration_path_.clear();
  resetDepth();
  message_ = "camera: no calibration; horizontal field of view " + io::formatDouble(fov_) + " deg";
}

capture::CameraIntrinsics Controller::intrinsicsFor(int width, int height) const {
  if (calibration_) {
    if (!capture::sameAspectRatio(calibration_->width, calibration_->height, width, height))
      throw io::ParseError(calibration_path_.string(), 0, "",
                           "calibrated for " + std::to_string(calibration_->width) + "x" +
                               std::to_string(calibration_->height) + " images, the source is " +
                               std::to_string(width) + "x" + std::to_string(height) +
                               " (another aspect ratio): calibrate the camera at this size, or use a field of view");
    return capture::scaledTo(*calibration_, width, height);
  }
  capture::CameraIntrinsics k = capture::intrinsicsFromFov(width, height, fov_);
  if (!fov_given_) k.source += " (default)";
  return k;
}

FramePlan Controller::framePlan() const {
  FramePlan p;
  if (frame_setting_ == FrameSetting::kPixels) return p;
  if (space_ == capture::Space::kPlanar) {
    p.note = "planar capture is in the image plane (px)";
    return p;
  }
  auto hasWorld = [](const capture::LandmarkFrame& f) {
    return f.pose_world || f.left_hand_world || f.right_hand_world;
  };
  // A live camera or video is tracked by the studio itself: its frames carry world landmarks.
  bool world = play_.live() || (play_.current() && hasWorld(*play_.current()));
  for (std::size_t i = 0; !world && i < play_.frames().size(); ++i) world = hasWorld(play_.frames()[i]);
  if (!world) {
    if (frame_setting_ == FrameSetting::kCamera)
      p.problem = "the camera frame needs world landmarks and the source's frames have none (a landmark file "
                  "written before they were): track the video again, or choose the pixel frame";
    else
      p.note = "no world landmarks in the source (written before they were): poses in frame W (px); track the "
               "video again for the metric camera frame";
    return p;
  }
  const capture::LandmarkFrame* sized = nullptr;
  if (play_.atCursor() && play_.atCursor()->width > 0) sized = play_.atCursor();
  else if (play_.current() && play_.current()->width > 0) sized = play_.current();
  for (std::size_t i = 0; !sized && i < play_.frames().size(); ++i)
    if (play_.frames()[i].width > 0 && play_.frames()[i].height > 0) sized = &play_.frames()[i];
  p.frame = capture::PoseFrame::kCamera;
  if (!sized) {
    p.problem = "the camera frame needs the image size: wait for the source's first frame";
    return p;
  }
  try {
    p.camera = intrinsicsFor(sized->width, sized->height);
  } catch (const std::exception& e) {
    p.problem = e.what();
  }
  return p;
}

void Controller::setSmoothing(bool on) {
  if (recording()) throw std::invalid_argument("cannot change the smoothing while recording");
  smoothing_ = on;
  message_ = on ? "live smoothing on (One Euro filter)" : "live smoothing off";
}

capture::PoseFrame Controller::shownFrame() const {
  const capture::Capture* c = shownCapture();
  return c ? c->frame : capture::PoseFrame::kPixels;
}

std::string Controller::units() const { return std::string(capture::unitOf(shownFrame())); }

std::vector<BodyPart> Controller::readoutParts() const {
  if (type_ == CaptureType::kJoint || type_ == CaptureType::kLimb) return chosenParts();
  return {BodyPart::of(capture::Hand::kRight)};  // hand capture is of the right hand
}

void Controller::resetDepth() { depth_.reset(); }

void Controller::updateDepth(const capture::LandmarkFrame& f) {
  depth_.update(f, readoutParts(), [this](int w, int h) { return intrinsicsFor(w, h); });
}

// ---- the journal ----------------------------------------------------------------------------

namespace {
CaptureType parseCaptureType(const std::string& s) {
  for (auto t : {CaptureType::kContinuous, CaptureType::kKeyPosition, CaptureType::kLimb, CaptureType::kJoint})
    if (s == toString(t)) return t;
  throw std::invalid_argument("unknown type of capture '" + s + "'");
}
}  // namespace

fs::path Controller::defaultJournalPath() { return RecordingJournal::defaultPath(); }

void Controller::setJournalPath(fs::path path) {
  if (recording()) throw std::invalid_argument("cannot change the journal while recording");
  recording_.journal().setPath(std::move(path));
}

io::JournalMeta Controller::journalMeta(const capture::RecorderOptions& opt, double startT) const {
  io::JournalMeta meta;
  meta.what = std::string(toString(type_)) + " capture";
  meta.mode = std::string(capture::toString(*space_));
  std::string parts;
  for (const auto& p : opt.mode.parts) {
    meta.streams.push_back(capture::slug(p));
    parts += (parts.empty() ? "" : ",") + capture::slug(p);
  }
  meta.body_part = parts;
  meta.source = play_.name();
  meta.fps = sourceFps();
  const capture::LandmarkFrame* f = play_.atCursor() ? play_.atCursor() : play_.current();
  if (f) {
    meta.width = f->width;
    meta.height = f->height;
  }
  const bool byGesture = opt.control == capture::StartStop::kGesture;
  meta.extra = {{"type", toString(type_)}, {"control", byGesture ? "gesture" : "command"},
                {"start_t", exactNumber(startT)}, {"parts", parts}, {"writer", "dqmotion-studio"},
                {"frame", std::string(capture::toString(opt.frame))}, {"smoothing", smoothing_ ? "on" : "off"}};
  // a recovery places the frames in C with the same intrinsics
  if (opt.camera) RecordingSession::writeCamera(*opt.camera, meta.extra);
  return meta;
}

void Controller::syncJournal() { recording_.journal().sync(message_); }

void Controller::discardRecovery() { recording_.journal().discard(message_); }

void Controller::recover() {
  RecordingJournal& journal = recording_.journal();
  const auto& pending = journal.pending();
  if (!pending) throw std::invalid_argument("no unfinished recording to recover");
  if (recording()) throw std::invalid_argument("stop recording before recovering another one");
  if (!pending->readable)
    throw std::invalid_argument("the journal " + pending->path.string() + " cannot be recovered (" +
                                pending->problem + "); discard it");
  const fs::path journalPath = pending->path;
  const io::JournalReplay rep = io::replayJournal(journalPath);
  auto get = [&](const std::string& key) -> std::string {
    const auto it = rep.meta.extra.find(key);
    if (it == rep.meta.extra.end())
      throw io::ParseError(journalPath.string(), 0, key, "the journal's meta record lacks '" + key + "' (not written by the studio)");
    return it->second;
  };
  const CaptureType type = parseCaptureType(get("type"));
  const bool byGesture = get("control") == "gesture";
  const double startT = scriptDouble(get("start_t"), "start_t");
  const capture::Space space = rep.meta.mode == "planar" ? capture::Space::kPlanar : capture::Space::kSpatial;
  std::set<capture::Joint> joints;
  std::set<capture::Limb> limbs;
  if (type == CaptureType::kJoint || type == CaptureType::kLimb)
    for (const auto& p : capture::parseBodyParts(get("parts"))) {
      if (p.kind == PartKind::kJoint) joints.insert(p.joint());
      if (p.kind == PartKind::kLimb) limbs.insert(p.limb());
    }
  // The frame of its poses (journals written before the camera frame: pixels) and the camera.
  capture::PoseFrame frame = capture::PoseFrame::kPixels;
  std::optional<capture::CameraIntrinsics> journalCamera;
  if (const auto it = rep.meta.extra.find("frame"); it != rep.meta.extra.end()) {
    const auto f = capture::poseFrameFromString(it->second);
    if (!f) throw io::ParseError(journalPath.string(), 0, "frame", "unknown frame '" + it->second + "'");
    frame = *f;
  }
  if (frame == capture::PoseFrame::kCamera) journalCamera = RecordingSession::readCamera(get, journalPath.string());
  const auto sm = rep.meta.extra.find("smoothing");
  // The settings of the lost recording become the current ones.
  type_ = type;
  space_ = space;
  smoothing_ = sm != rep.meta.extra.end() && sm->second == "on";
  if (type == CaptureType::kJoint) joints_ = joints;
  if (type == CaptureType::kLimb) limbs_ = limbs;
  bool world = true;
  FinishedRecording done =
      RecordingSession::replay(rep, recorderOptions(byGesture, frame, journalCamera), startT, world);
  const auto frames = rep.frames();
  play_.setDelivered(frames);
  resetDepth();
  play_.rename(rep.meta.source);
  std::vector<capture::LandmarkFrame> body;  // the body exports' frames: the recovered recording's
  for (const auto& f : frames)
    if (f.t >= done.capture.t_start && f.t <= done.capture.t_stop) body.push_back(f);
  if (done.frames.empty()) {
    splits_.clear();
    newCapture(std::move(done.capture));
  } else {
    // One person, never two, in a recovered recording too: its segments as at a stop (segments.cpp).
    keepSegments(std::move(done));
  }
  capture_body_ = std::move(body);
  capture_body_source_ = play_.name();
  message_ = "recovered the unfinished recording: " + std::to_string(frames.size()) + " frames, " +
             std::to_string(poseCount()) + " poses, " + std::to_string(keyCount()) + " key positions (journal " +
             io::toString(rep.tail) + ")";
  if (frame == capture::PoseFrame::kCamera)
    message_ += world ? "; placed in frame C again from the journaled world landmarks"
                      : "; in frame C as journaled (a journal without world landmarks)";
  if (!splits_.empty() && !quality_.empty()) message_ += "; " + quality_.back();  // the switch of people
  journal.takePending(rep, message_);
}

bool Controller::recording() const { return recording_.active(); }
bool Controller::waitingForGesture() const { return recording_.waitingForGesture(); }

const capture::Capture* Controller::shownCapture() const {
  return recording_.recorder() ? &recording_.recorder()->capture() : capture_.get();
}

void Controller::recordAll() {
  startRecording(false);
  advance(play_.frames().size() - std::min(play_.cursor(), play_.frames().size()));
  stopRecording();
}

// ---- capture and editing --------------------------------------------------------------------

void Controller::newCapture(capture::Capture c, std::vector<bool> timed) {
  capture_ = std::make_unique<capture::Capture>(std::move(c));
  timed_ = std::move(timed);
  editor_ = std::make_unique<capture::CaptureEditor>(*capture_);
  track_ = 0;
  mechanism.clear();  // a new capture: the Mechanism section synthesizes again (issue 18)
  selected_ = -1;
  ++edits_;
  ++capture_serial_;  // the segments of an earlier recording no longer apply (segments.cpp)
  capture_body_.clear();  // set again by finishRecording / recover for a recording
  resetView();
}

std::size_t Controller::trackCount() const {
  const capture::Capture* c = shownCapture();
  return c ? c->tracks.size() : 0;
}

void Controller::setActiveTrack(std::size_t t) {
  if (t >= trackCount()) throw std::invalid_argument("no track " + std::to_string(t));
  track_ = t;
  selected_ = -1;
}

const capture::Track* Controller::activeTrackPtr() const {
  const capture::Capture* c = shownCapture();
  if (!c || track_ >= c->tracks.size()) return nullptr;
  return &c->tracks[track_];
}
capture::Track* Controller::activeTrackPtr() {
  if (recording() || !capture_ || track_ >= capture_->tracks.size()) return nullptr;
  return &capture_->tracks[track_];
}

std::size_t Controller::poseCount() const {
  const auto* t = activeTrackPtr();
  return t ? t->poses.size() : 0;
}
std::size_t Controller::keyCount() const {
  const auto* t = activeTrackPtr();
  return t ? t->key_positions.size() : 0;
}

void Controller::setSelectedPose(int i) {
  const int n = static_cast<int>(poseCount());
  selected_ = n == 0 || i < 0 ? -1 : std::min(i, n - 1);
}

void Controller::selectPose() {
  auto* t = activeTrackPtr();
  if (!t || selected_ < 0) throw std::invalid_argument("Select: choose a pose with the slider first");
  const auto frame = t->poses[static_cast<std::size_t>(selected_)].frame;
  const std::size_t changed = editor_->selectKeyPositionAtFrame(frame);
  ++edits_;
  message_ = changed ? "pose " + std::to_string(selected_) + " added to the key positions"
                     : "pose " + std::to_string(selected_) + " is already a key position";
}

void Controller::deletePose() {
  auto* t = activeTrackPtr();
  if (!t || selected_ < 0) throw std::invalid_argument("Delete: choose a pose with the slider first");
  const auto frame = t->poses[static_cast<std::size_t>(selected_)].frame;
  editor_->deleteFrame(frame);
  ++edits_;
  message_ = "pose " + std::to_string(selected_) + " deleted";
  setSelectedPose(selected_);
}

void Controller::selectPositions() {
  if (!editor_ || poseCount() == 0) throw std::invalid_argument("Select Positions: nothing captured");
  // "take every density-th captured pose": density 100 % -> every pose, 10 % -> every 10th.
  const auto k = static_cast<std::size_t>(std::max(1L, std::lround(100.0 / std::max(1, view.density))));
  editor_->selectEveryKth(k);
  ++edits_;
  message_ = "every " + std::to_string(k) + "th pose selected: " + std::to_string(keyCount()) +
             " key positions";
}

void Controller::resetKeyPositions() {
  if (!editor_) return;
  editor_->resetKeyPositions();
  ++edits_;
  message_ = "key positions reset";
}

void Controller::resetContinuous() {
  if (!editor_) return;
  editor_->resetPoses();
  ++edits_;
  setSelectedPose(selected_);
  message_ = "continuous motion reset to the recording";
}

bool Controller::undo() {
  if (!editor_ || !editor_->undo()) {
    message_ = "nothing to undo";
    return false;
  }
  ++edits_;
  setSelectedPose(selected_);
  message_ = "undone";
  return true;
}

bool Controller::canUndo() const { return editor_ && editor_->canUndo(); }

// ---- motions --------------------------------------------------------------------------------

void Controller::setMotion(MotionType t, bool enabled, int degree, motion::Parametrization p) {
  auto& c = choices_[static_cast<int>(t)];
  c.enabled = enabled;
  c.spec.degree = degree;
  c.spec.param = p;
  motion_cache_.invalidate();
}

const std::vector<DesignedMotion>& Controller::motions() const {
  return motion_cache_.motions({shownCapture(), edits_, choices_,
                                samples_per_motion, recording() ? std::vector<bool>{} : timed_});
}

// ---- view -----------------------------------------------------------------------------------

void Controller::resetView(render::View v, double aspect) {
  const render::Scene s = motionScene();
  // What is drawn, as the CLI's figures frame it (render/figure.hpp): a limb's cylinders reach a
  // limb's length past its poses, which are its parent joint only (an arm raised: the shoulder).
  render::Box3 box = render::drawnBounds(s);
  if (box.isEmpty()) box = render::Box3(Vec3(-320, -240, -100), Vec3(320, 240, 100));
  camera.frame(box, v, aspect);
}

std::vector<double> Controller::limbLengths() const {
  const capture::Capture* c = shownCapture();
  std::vector<double> out;
  if (!c) return out;
  const auto& frames = play_.delivered().empty() ? play_.frames() : play_.delivered();
  for (std::size_t i = 0; i < c->tracks.size(); ++i) out.push_back(views::limbLength(*c, i, frames));
  return out;
}

render::Scene Controller::motionScene() const {
  render::Scene s = views::motionScene(shownCapture(), motions(), view, track_,
                                       selected_, limbLengths());
  addMechanismToScene(s);
  return s;
}

render::Scene Controller::skeletonScene() const {
  return views::skeletonScene(currentFrame(), play_.delivered(), {type_, joints_, limbs_}, view.white);
}

render::OrbitCamera Controller::skeletonCamera(double aspect) const {
  return views::skeletonCamera(currentFrame(), aspect);
}

std::vector<FigureItem> Controller::selectionFigure() const { return views::selectionFigure({type_, joints_, limbs_}); }

std::optional<BodyPart> Controller::clickFigure(double u, double v, double radius) {
  const std::optional<BodyPart> part = views::figurePartAt(type_, u, v, radius);
  if (part && part->kind == PartKind::kJoint) toggleJoint(part->joint());
  if (part && part->kind == PartKind::kLimb) toggleLimb(part->limb());
  return part;
}

VideoOverlay Controller::videoOverlay() const { return views::videoOverlay(currentFrame(), recording_.recorder()); }

bool Controller::plotInSeconds() const { return recording() || track_ >= timed_.size() || timed_[track_]; }

std::vector<PlotLine> Controller::plotLines() const {
  return views::plotLines(activeTrackPtr(), track_, motions());
}

// ---- files ----------------------------------------------------------------------------------

namespace {
io::TrackSet captureTracks(const capture::Capture& c, const std::string& source, double fps, bool keys) {
  io::TrackSet all = io::tracksFromCapture(c, source, fps);
  io::TrackSet out = all;
  out.tracks.clear();
  for (auto& t : all.tracks)
    if (t.key_positions == keys) out.tracks.push_back(std::move(t));
  return out;
}
}  // namespace

std::vector<fs::path> Controller::exportKeyPositions(const fs::path& out) const {
  if (!capture_) throw std::invalid_argument("Export Key Positions: nothing captured");
  const auto set = captureTracks(*capture_, play_.name(), sourceFps(), true);
  if (set.tracks.empty()) throw std::invalid_argument("Export Key Positions: there are no key positions");
  return io::writeTracks(out, set);
}

std::string Controller::wroteFiles(const std::vector<fs::path>& files) {
  std::string s = "wrote";
  for (std::size_t i = 0; i < files.size(); ++i) s += (i ? ", " : " ") + files[i].string();
  return files.empty() ? "wrote nothing" : s;
}

std::string Controller::exportNote() const {
  // io's writers state the frame and units the tracks carry (io::TrackSet::frame): say it here too
  // A recording the tracker split holds one segment (segments.cpp): the export says which.
  const std::string seg =
      segments().size() > 1 ? "; segment " + segmentDescription() : std::string();
  if (!capture_ || capture_->frame != capture::PoseFrame::kCamera) return seg;
  return "; in frame C (metres" +
         (capture_->camera ? ", camera " + capture_->camera->source : std::string()) + ")" + seg;
}

std::vector<fs::path> Controller::exportCaptured(const fs::path& out) {
  if (!capture_) throw std::invalid_argument("Export Captured Motion: nothing captured");
  const auto set = captureTracks(*capture_, play_.name(), sourceFps(), false);
  bool any = false;
  for (const auto& t : set.tracks) any = any || t.present() > 0;
  if (!any) throw std::invalid_argument("Export Captured Motion: the capture has no continuous poses");
  auto files = io::writeTracks(out, set);
  recording_.journal().releaseKept("exported", message_);
  return files;
}

io::PoseTrack Controller::motionTrack(const DesignedMotion& m) const {
  const auto& track = capture_->tracks[m.track];
  // the design step's samples: u per sample, and t in seconds through the motion's map u <-> t
  // when its keys are timed (issue 13 item 8: the CLI's motion CSV columns); `kind` as the CLI's
  io::PoseTrack pt = m.design.track;
  pt.name = m.label;
  pt.part = track.part;
  pt.kind = track.part.kind;
  pt.space = capture_->mode.space;
  pt.what = m.design.description;
  pt.source = play_.name();
  return pt;
}

std::vector<fs::path> Controller::exportMotion(MotionType type, const fs::path& out) const {
  if (!capture_) throw std::invalid_argument("export motion: nothing captured");
  io::TrackSet set;
  set.width = capture_->width > 0 ? capture_->width : 640;
  set.height = capture_->height > 0 ? capture_->height : 480;
  set.source = play_.name();
  set.frame = capture_->frame;  // the motions are in the capture's frame and units
  set.camera = capture_->camera;
  for (const auto& m : motions()) {
    if (m.type != type) continue;
    if (!m.error.empty()) throw std::invalid_argument("export motion " + m.label + ": " + m.error);
    set.tracks.push_back(motionTrack(m));
  }
  if (set.tracks.empty())
    throw std::invalid_argument(std::string("export motion: the ") + toString(type) +
                                " motion is not chosen (Type of Motion)");
  return io::writeTracks(out, set);
}

std::vector<fs::path> Controller::exportScene(const fs::path& out) const {
  if (!capture_) throw std::invalid_argument("Export Scene: nothing captured");
  if (io::outputFormatFromExtension(out) != io::FileFormat::kGltf)
    throw std::invalid_argument("Export Scene: " + out.string() + ": a scene is a glTF file; name it .glb or .gltf");
  io::TrackSet set = captureTracks(*capture_, play_.name(), sourceFps(), false);
  for (auto& k : captureTracks(*capture_, play_.name(), sourceFps(), true).tracks) set.tracks.push_back(std::move(k));
  for (const auto& m : motions())
    if (m.error.empty()) set.tracks.push_back(motionTrack(m));
  return io::writeTracks(out, set);
}

void Controller::exportViewVideo(const fs::path& out, int width, int height) const {
  const render::Scene full = motionScene();
  if (full.layers.empty()) throw std::invalid_argument("Download Video: nothing to show");
  // The shell's renderer (its window's context, an FBO) or, without a window, a headless one.
  std::unique_ptr<render::OffscreenRenderer> headless;
  if (!render_view) headless = std::make_unique<render::OffscreenRenderer>();
  render::VideoFile video(out, width, height, 30);
  std::size_t longest = 0;
  for (const auto& l : full.layers) longest = std::max(longest, l.poses.size());
  const auto steps = render::densityIndices(longest, std::min(1.0, 300.0 / double(std::max<std::size_t>(1, longest))));
  render::OrbitCamera cam = camera;
  for (std::size_t step : steps) {
    render::Scene s = full;
    const double frac = longest > 1 ? double(step) / double(longest - 1) : 1.0;
    for (auto& l : s.layers)
      l.poses.resize(std::min(l.poses.size(), static_cast<std::size_t>(std::lround(frac * double(l.poses.size() - 1))) + 1));
    s.selected.reset();
    video.write(render_view ? render_view(s, cam, width, height) : headless->render(s, cam, width, height));
  }
  video.close();  // H.264, renamed over `out` whole (an exception before leaves `out` as it was)
}

void Controller::saveSession(const fs::path& path) {
  io::Session s;
  if (capture_) s = io::sessionFromTracks(io::tracksFromCapture(*capture_, play_.name(), sourceFps()));
  s.created_by = "dqmotion-studio";
  s.source.path = play_.name();
  s.source.fps = sourceFps();
  if (!play_.frames().empty()) {
    s.source.width = play_.frames().front().width;
    s.source.height = play_.frames().front().height;
    if (fs::path(play_.name()).extension() == ".jsonl" && fs::exists(play_.name()))
      s.landmark_file = fs::absolute(play_.name()).string();
    else
      s.landmarks = play_.frames();
  } else if (!capture_body_.empty()) {
    // A live recording's landmark frames (with world landmarks) go with it: the session reopens
    // as their landmark source, and `dqmotion export SESSION -o x.bvh` reads them too.
    s.source.width = capture_body_.front().width;
    s.source.height = capture_body_.front().height;
    s.landmarks = capture_body_;
  }
  std::string base;
  for (const auto& c : s.captures)
    if (!c.key_positions.empty() || !c.samples.empty()) {
      base = c.name;
      break;
    }
  if (!base.empty())
    for (int i = 0; i < kMotionTypes; ++i) {
      const auto& c = choices_[static_cast<std::size_t>(i)];
      if (!c.enabled) continue;
      io::MotionDefinition d;
      d.name = toString(static_cast<MotionType>(i));
      d.capture = base;
      d.spec.method = c.spec.method;
      d.spec.degree = c.spec.degree;
      d.spec.param = c.spec.param;
      if (c.spec.method == motion::Method::kFit) {  // the fit's settings only where they apply
        d.spec.fit_controls = c.spec.fit_controls;
        if (c.spec.fit_controls == 0) d.spec.fit_tolerance = c.spec.fit_tolerance;
      }
      d.samples = samples_per_motion;
      s.motions.push_back(d);
    }
  s.view.white_background = view.white;
  s.view.density_percent = view.density;
  s.view.object_size_percent = view.object_size;
  s.view.layers.continuous = view.continuous;
  s.view.layers.key_positions = view.key_positions;
  s.view.layers.trajectory = view.trajectory;
  s.view.layers.frames = view.frames;
  s.view.layers.object = view.object;
  s.view.selected_pose = selected_;
  s.view.camera.target = camera.target;
  s.view.camera.distance = camera.distance;
  s.view.camera.yaw_deg = camera.yaw * 180 / 3.14159265358979323846;
  s.view.camera.pitch_deg = camera.pitch * 180 / 3.14159265358979323846;
  s.view.camera.fov_deg = camera.fovy * 180 / 3.14159265358979323846;
  s.mechanism = mechanismForSession(s);
  io::writeSession(path, s);
  recording_.journal().releaseKept("saved", message_);
}

void Controller::openSession(const fs::path& path) {
  const io::Session s = io::readSession(path);
  std::vector<capture::LandmarkFrame> frames = s.landmarks;
  if (frames.empty() && !s.landmark_file.empty()) {
    fs::path lf = s.landmark_file;
    if (lf.is_relative()) lf = path.parent_path() / lf;
    frames = io::readLandmarksJsonl(lf.string());
  }
  // the session's landmarks (or none) replace the source, a live one too
  play_.openFrames(std::move(frames), s.source.path.empty() ? path.string() : s.source.path);
  recording_.abandon();
  resetDepth();
  std::vector<bool> timed;
  capture::Capture c = io::captureFromTracks(io::tracksFromSession(s), &timed);
  if (!c.tracks.empty()) newCapture(std::move(c), std::move(timed));
  else {
    capture_.reset();
    editor_.reset();
  }
  for (auto& ch : choices_) ch.enabled = false;
  for (const auto& d : s.motions) {
    std::optional<MotionType> t;
    for (int i = 0; i < kMotionTypes; ++i)
      if (d.spec.method == methodOf(static_cast<MotionType>(i))) t = static_cast<MotionType>(i);
    if (!t) continue;
    auto& ch = choices_[static_cast<int>(*t)];
    ch.enabled = true;
    ch.spec.degree = d.spec.degree;
    ch.spec.param = d.spec.param;
    if (*t == MotionType::kFit) {
      ch.spec.fit_controls = d.spec.fit_controls;
      if (d.spec.fit_tolerance > 0) ch.spec.fit_tolerance = d.spec.fit_tolerance;
    }
    samples_per_motion = d.samples > 1 ? d.samples : samples_per_motion;
  }
  motion_cache_.invalidate();
  view.white = s.view.white_background;
  view.density = s.view.density_percent;
  view.object_size = s.view.object_size_percent;
  view.continuous = s.view.layers.continuous;
  view.key_positions = s.view.layers.key_positions;
  view.trajectory = s.view.layers.trajectory;
  view.frames = s.view.layers.frames;
  view.object = s.view.layers.object;
  setSelectedPose(s.view.selected_pose);
  camera.target = s.view.camera.target;
  camera.distance = s.view.camera.distance;
  camera.yaw = s.view.camera.yaw_deg * 3.14159265358979323846 / 180;
  camera.pitch = s.view.camera.pitch_deg * 3.14159265358979323846 / 180;
  camera.fovy = s.view.camera.fov_deg * 3.14159265358979323846 / 180;
  camera.setHome();
  message_ = "session " + path.filename().string() + " opened";
  restoreMechanism(s);
}

// ---- scripting ------------------------------------------------------------------------------

const char* Controller::scriptHelp() {
  return R"(Script actions (one per line; '#' starts a comment):
  load-landmarks FILE          landmark JSON Lines file as the source
  synthesize                   Mechanism: four-bars through the active track's key positions
                               (planar keys: planar four-bars, else spherical; docs/synthesis.md)
  mechanism-pick N             show and animate candidate N (1 = the best)
  mechanism-phase P            where the linkage is along its circuit, P in [0, 1]
  mechanism-animate on|off     move it (the shell advances the phase) or hold it
  mechanism-clear              no mechanism
  import FILE                  pose CSV, paper table, seed .txt, TRC, session, landmark file
  capture continuous|key-position|limb|joint [planar|spatial]
  mode continuous|key-position|limb|joint planar|spatial   (same as capture)
  space planar|spatial
  select-joint NAME | select-limb NAME                     toggle a body part (e.g. right-knee)
  click U V                    click the selection figure at (U, V) in [0,1]^2
  frame auto|camera|pixels     the frame of spatial capture: camera = C (metres, origin at the
                               camera, z toward the viewer: the subject has z < 0), pixels = W
                               (px); auto (default): camera when the frames carry world landmarks
  fov DEG                      the camera's horizontal field of view (default 60; no calibration)
  calibration FILE|none        intrinsics from 'dqmotion calibrate' (.yaml/.json) instead of the fov
  smooth on|off                live One Euro smoothing of the poses (metric defaults in C)
  record                       start recording now; 'record gesture' waits for the gesture
  stop                         stop recording
  record-all                   start, play the whole source, stop
  frames N                     advance N frames (landmark source; UI frames in the app)
  play [on|off] | pause | step [N] | loop on|off | rewind
                               the live source (open-media) when one is open, else the landmarks
  recover | discard-recovery   the unfinished recording of the journal (after a crash)
  track N                      the track the slider and plots refer to
  slider N | select | delete | select-positions | undo
  reset-keys | reset-continuous | reset-view [front|side|top|iso]
  motion screw|bezier|bspline|interpolate|fit [DEGREE] [uniform|chord|centripetal|CONTROLS]
                               (a DEGREE the key positions cannot carry is refused)
  motion-off TYPE
  samples N                    samples per designed motion (2 ... 100000; default 101)
  show continuous|keys|trajectory|frames|object|white|selection-ui on|off
  density PERCENT | object-size PERCENT
  view front|side|top|iso | orbit DX DY | pan DX DY | zoom FACTOR
  export-keys OUT | export-captured OUT | export-motion TYPE OUT   (.csv .json .txt .trc .glb)
  export-scene OUT.glb     the capture, its key positions and every designed motion (glTF)
  export-body OUT [ANGLES]     the body from the last recording's landmark frames (else the
                               landmark source's): .bvh skeleton, .trc the 33 landmarks, .mot/.sto
                               joint angles (ANGLES: e.g. knee_flexion_r,elbow_flexion_l; default
                               all), as `dqmotion export` writes them, in the studio's frame
                               (camera frame C in metres by default; the files say which)
  export-video OUT.mp4         the 3D view as a video
  segment longest|first|all|N  where the tracker switched people, the capture (designs, plots,
                               exports) holds one segment, recorded again from its own frames
                               (default longest), or all of them joined as recorded
  save-session OUT.json | open-session IN.json
  screenshot OUT.png | quit    (application only))";
}

void Controller::runAction(const std::string& line) {
  const ScriptWords w = scriptWords(line);
  if (w.empty()) return;
  if (!actions_.run(w)) throw std::invalid_argument("unknown action '" + w[0] + "' (see --help)");
}

std::string Controller::statusLine() const {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  if (play_.live() && !live_status.empty()) {
    s << "source: " << live_status;  // the shell's: kind, name, position, camera and tracker fps
  } else {
    s << "source: ";
    if (play_.name().empty()) s << "none";
    else s << (play_.live() ? "" : play_.frames().empty() ? "file " : "landmarks ") << fs::path(play_.name()).filename().string();
    if (!play_.frames().empty())
      s << " [" << play_.cursor() << "/" << play_.frames().size() << (play_.playing() ? ", playing" : ", paused") << (play_.loop() ? ", loop" : "") << "]";
    s << " | camera " << camera_fps << " fps | tracker " << tracker_fps << " fps";
  }
  s << " | ";
  if (const capture::Recorder* recorder = recording_.recorder()) {
    const auto& g = recorder->gestureState();
    if (g.phase == capture::GesturePhase::kCountdown) s << "countdown " << g.seconds_left << " s";
    else s << (recorder->recording() ? "RECORDING " : "waiting for the gesture ") << recorder->elapsed() << " s";
    if (recording_.journal().writing()) s << ", journal " << recording_.journal().path().string();
    else s << ", no journal";
  } else {
    s << "not recording";
    if (recording_.journal().pending()) s << " (unfinished recording in " << recording_.journal().pending()->path.string() << ")";
    else if (!recording_.journal().kept().empty())
      s << " (recovered recording not saved yet, journal kept in " << recording_.journal().kept().string() << ")";
  }
  if (trackCount())
    s << " | " << poseCount() << " poses, " << keyCount() << " key positions (frame "
      << (shownFrame() == capture::PoseFrame::kCamera ? "C, m" : "W, px") << ")";
  if (!recording() && space_ == capture::Space::kSpatial) {
    const FramePlan plan = framePlan();  // what the next spatial recording would use
    if (!plan.problem.empty()) s << " | frame C unavailable: " << plan.problem;
    else if (plan.frame == capture::PoseFrame::kCamera) s << " | next: frame C (m), " << plan.camera->source;
    else s << " | next: frame W (px)";
  }
  if (!depth_.readout().empty()) s << " | " << depth_.line();
  if (!message_.empty()) s << " | " << message_;
  return s.str();
}

}  // namespace dqm::studio
