// dqmotion Python bindings: landmark frames as arrays, and the capture engine over them
// (design §1.2-1.3, §4.7-4.9): hand / limb / joint poses and key positions, in frame W (pixels) or
// C (metres), as `dqmotion capture` computes them (apps/dqmotion/cmd_capture.cpp).
//
// Landmarks as arrays (a dict, N frames): t (N,), frame (N,) int64, width (N,) and height (N,)
// int, pose (N, 33, 4) = x, y, z, visibility in MediaPipe's normalised image coordinates,
// left_hand / right_hand (N, 21, 3), pose_world (N, 33, 3) and left_hand_world / right_hand_world
// (N, 21, 3) in metres (capture/landmarks.hpp); a part absent from a frame is all NaN there.
#include "landmark_arrays.hpp"

#include <map>

#include "dqm/capture/capture.hpp"
#include "dqm/capture/identity.hpp"
#include "dqm/io/camera_settings.hpp"
#include "dqm/io/landmarks_jsonl.hpp"

namespace dqm::py_bind {
namespace {

/// The optional array of a part: (N, count, stride) or absent / None.
std::optional<DArray> partArray(const py::dict& d, const char* key, std::size_t n, py::ssize_t count,
                                py::ssize_t stride) {
  if (!d.contains(key) || d[key].is_none()) return std::nullopt;
  DArray a = py::cast<DArray>(d[key]);
  if (rows(a, {count, stride}, std::string("landmarks['") + key + "']") != n)
    throw std::invalid_argument(std::string("landmarks['") + key + "']: " + std::to_string(a.shape(0)) +
                                " frames, but t has " + std::to_string(n));
  return a;
}

bool present(const double* p, std::size_t values) {
  bool any = false, all = true;
  for (std::size_t i = 0; i < values; ++i) {
    any = any || !std::isnan(p[i]);
    all = all && std::isfinite(p[i]);
  }
  return any && all ? true : any ? throw std::invalid_argument("partly NaN") : false;
}

}  // namespace

std::vector<capture::LandmarkFrame> framesOf(const py::dict& d) {
  for (const char* k : {"t", "width", "height"})
    if (!d.contains(k)) throw std::invalid_argument(std::string("landmarks: no '") + k + "' array");
  const auto t = vectorOf(py::cast<DArray>(d["t"]), "landmarks['t']");
  const std::size_t n = t.size();
  auto intsOf = [&](const char* key, bool required) {
    std::vector<std::int64_t> v(n);
    if (!d.contains(key)) {
      if (required) throw std::invalid_argument(std::string("landmarks: no '") + key + "' array");
      for (std::size_t k = 0; k < n; ++k) v[k] = static_cast<std::int64_t>(k);
      return v;
    }
    py::array_t<std::int64_t, py::array::c_style | py::array::forcecast> a(d[key]);
    if (a.ndim() == 0) {
      for (auto& x : v) x = *a.data();
      return v;
    }
    if (a.ndim() != 1 || static_cast<std::size_t>(a.shape(0)) != n)
      throw std::invalid_argument(std::string("landmarks['") + key + "']: expected " + std::to_string(n) +
                                  " values (one per frame)");
    std::copy(a.data(), a.data() + n, v.begin());
    return v;
  };
  const auto frame = intsOf("frame", false), width = intsOf("width", true), height = intsOf("height", true);
  const auto pose = partArray(d, "pose", n, 33, 4), lh = partArray(d, "left_hand", n, 21, 3),
             rh = partArray(d, "right_hand", n, 21, 3), pw = partArray(d, "pose_world", n, 33, 3),
             lw = partArray(d, "left_hand_world", n, 21, 3), rw = partArray(d, "right_hand_world", n, 21, 3);
  std::vector<capture::LandmarkFrame> out(n);
  auto take = [&](const std::optional<DArray>& a, std::size_t k, std::size_t values, const char* what) -> const double* {
    if (!a) return nullptr;
    const double* p = a->data() + k * values;
    try {
      return present(p, values) ? p : nullptr;
    } catch (const std::invalid_argument&) {
      throw std::invalid_argument(std::string("landmarks: ") + what + " of frame " + std::to_string(k) +
                                  " is partly NaN or inf (an absent part is all NaN)");
    }
  };
  for (std::size_t k = 0; k < n; ++k) {
    auto& f = out[k];
    if (!std::isfinite(t[k])) throw std::invalid_argument("landmarks: t of frame " + std::to_string(k) + " is not finite");
    if (width[k] <= 0 || height[k] <= 0 || width[k] > 1 << 20 || height[k] > 1 << 20)
      throw std::invalid_argument("landmarks: frame " + std::to_string(k) + " has no valid image size");
    f.t = t[k];
    f.frame = frame[k];
    f.width = static_cast<int>(width[k]);
    f.height = static_cast<int>(height[k]);
    if (const double* p = take(pose, k, 33 * 4, "pose")) {
      capture::PoseLandmarks L;
      for (std::size_t i = 0; i < 33; ++i) L[i] = {p[4 * i], p[4 * i + 1], p[4 * i + 2], p[4 * i + 3]};
      f.pose = L;
    }
    auto hand = [&](const std::optional<DArray>& a, const char* what) -> std::optional<capture::HandLandmarks> {
      const double* p = take(a, k, 21 * 3, what);
      if (!p) return std::nullopt;
      capture::HandLandmarks L;
      for (std::size_t i = 0; i < 21; ++i) L[i] = {p[3 * i], p[3 * i + 1], p[3 * i + 2]};
      return L;
    };
    f.left_hand = hand(lh, "left_hand");
    f.right_hand = hand(rh, "right_hand");
    if (const double* p = take(pw, k, 33 * 3, "pose_world")) {
      capture::WorldLandmarks33 L;
      for (std::size_t i = 0; i < 33; ++i) L[i] = {p[3 * i], p[3 * i + 1], p[3 * i + 2]};
      f.pose_world = L;
    }
    auto handW = [&](const std::optional<DArray>& a, const char* what) -> std::optional<capture::WorldLandmarks21> {
      const double* p = take(a, k, 21 * 3, what);
      if (!p) return std::nullopt;
      capture::WorldLandmarks21 L;
      for (std::size_t i = 0; i < 21; ++i) L[i] = {p[3 * i], p[3 * i + 1], p[3 * i + 2]};
      return L;
    };
    f.left_hand_world = handW(lw, "left_hand_world");
    f.right_hand_world = handW(rw, "right_hand_world");
    if (k > 0 && !(f.t >= out[k - 1].t))
      throw std::invalid_argument("landmarks: t decreases at frame " + std::to_string(k));
  }
  return out;
}

py::dict framesDict(std::span<const capture::LandmarkFrame> frames) {
  const auto n = static_cast<py::ssize_t>(frames.size());
  auto t = newArray({n});
  py::array_t<std::int64_t> frame({n});
  py::array_t<std::int32_t> width({n}), height({n});
  auto pose = newArray({n, 33, 4}), lh = newArray({n, 21, 3}), rh = newArray({n, 21, 3}),
       pw = newArray({n, 33, 3}), lw = newArray({n, 21, 3}), rw = newArray({n, 21, 3});
  for (auto* a : {&pose, &lh, &rh, &pw, &lw, &rw}) std::fill(a->mutable_data(), a->mutable_data() + a->size(), NAN);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const auto& f = frames[k];
    t.mutable_data()[k] = f.t;
    frame.mutable_data()[k] = f.frame;
    width.mutable_data()[k] = f.width;
    height.mutable_data()[k] = f.height;
    if (f.pose)
      for (std::size_t i = 0; i < 33; ++i) {
        double* p = pose.mutable_data() + (k * 33 + i) * 4;
        const auto& L = (*f.pose)[i];
        p[0] = L.x, p[1] = L.y, p[2] = L.z, p[3] = L.visibility;
      }
    auto put3 = [&](py::array_t<double>& a, std::size_t count, const auto& L) {
      for (std::size_t i = 0; i < count; ++i) {
        double* p = a.mutable_data() + (k * count + i) * 3;
        p[0] = L[i].x, p[1] = L[i].y, p[2] = L[i].z;
      }
    };
    if (f.left_hand) put3(lh, 21, *f.left_hand);
    if (f.right_hand) put3(rh, 21, *f.right_hand);
    if (f.pose_world) put3(pw, 33, *f.pose_world);
    if (f.left_hand_world) put3(lw, 21, *f.left_hand_world);
    if (f.right_hand_world) put3(rw, 21, *f.right_hand_world);
  }
  py::dict d;
  d["t"] = t;
  d["frame"] = frame;
  d["width"] = width;
  d["height"] = height;
  d["pose"] = pose;
  d["left_hand"] = lh;
  d["right_hand"] = rh;
  d["pose_world"] = pw;
  d["left_hand_world"] = lw;
  d["right_hand_world"] = rw;
  return d;
}

namespace {

struct CaptureArgs {
  std::string mode, hand, parts, frame, calibration, segment, smooth;
  bool key_positions = false, seed_preset = false, gesture = false;
  std::optional<double> fov, threshold, hold, radius, point_threshold, angle, distance, hysteresis, window,
      min_visibility, smooth_mincutoff, smooth_beta;
};

py::dict samplesDict(std::span<const capture::PoseSample> s) {
  auto t = newArray({static_cast<py::ssize_t>(s.size())});
  py::array_t<std::int64_t> frame({static_cast<py::ssize_t>(s.size())});
  std::vector<DualQuaternion> poses(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) {
    t.mutable_data()[k] = s[k].t;
    frame.mutable_data()[k] = s[k].frame;
    poses[k] = s[k].pose;
  }
  py::dict d;
  d["t"] = t;
  d["frame"] = frame;
  d["poses"] = posesArray(poses);
  return d;
}

// The capture engine over frames, as cmd_capture.cpp's runCapture (same defaults and order).
py::dict runCapture(const std::vector<capture::LandmarkFrame>& frames, const CaptureArgs& a) {
  using namespace capture;
  if (frames.empty()) throw std::invalid_argument("capture: no landmark frames");
  CaptureKind kind;
  Space space = Space::kSpatial;
  if (a.mode == "hand-planar" || a.mode == "hand-spatial") {
    kind = CaptureKind::kHand;
    space = a.mode == "hand-planar" ? Space::kPlanar : Space::kSpatial;
  } else if (a.mode == "joints" || a.mode == "limbs" || a.mode == "joints-planar" || a.mode == "limbs-planar") {
    kind = a.mode.starts_with("joints") ? CaptureKind::kJoints : CaptureKind::kLimbs;
    space = a.mode.ends_with("-planar") ? Space::kPlanar : Space::kSpatial;
  } else {
    throw std::invalid_argument("capture: mode must be hand-planar, hand-spatial, joints, limbs, joints-planar or "
                                "limbs-planar, not '" + a.mode + "'");
  }
  RecorderOptions ro;
  ro.mode.kind = kind;
  ro.mode.space = space;
  ro.mode.key_positions = a.key_positions;
  if (kind == CaptureKind::kHand) {
    if (!a.parts.empty()) throw std::invalid_argument("capture: parts are for joints and limbs; use hand= for a hand");
    if (a.hand != "right" && a.hand != "left") throw std::invalid_argument("capture: hand must be right or left");
    ro.mode.parts = {BodyPart::of(a.hand == "left" ? Hand::kLeft : Hand::kRight)};
  } else {
    const std::string list = a.parts.empty() ? (kind == CaptureKind::kJoints ? "all-joints" : "all-limbs") : a.parts;
    ro.mode.parts = parseBodyParts(list);
    const PartKind want = kind == CaptureKind::kJoints ? PartKind::kJoint : PartKind::kLimb;
    for (const auto& p : ro.mode.parts)
      if (p.kind != want)
        throw std::invalid_argument("capture: '" + name(p) + "' is not a " +
                                    (want == PartKind::kJoint ? "joint" : "limb") + " (mode " + a.mode + ")");
  }
  const auto choice = SegmentChoice::parse(a.segment);
  if (!choice) throw std::invalid_argument("capture: segment " + a.segment + ": longest, first, all or a number >= 1");
  const auto splits = findIdentitySplits(frames);
  const SegmentSelection sel = selectSegment(frames, splits, *choice);
  io::CameraSettings cs;
  cs.frame = a.frame;
  cs.calibration = a.calibration;
  cs.fov = a.fov;
  const io::FrameChoice fc = io::resolveFrame(cs, space, std::span(frames).subspan(sel.begin, sel.end - sel.begin));
  ro.frame = fc.frame;
  ro.camera = fc.camera;
  const bool metric = fc.frame == PoseFrame::kCamera;
  if (metric) ro.keys = KeyPositionOptions::metricDefaults();  // thresholds in metres
  if (a.seed_preset) ro.keys = KeyPositionOptions::seedPreset();
  auto set = [](double& to, const std::optional<double>& v) {
    if (v) to = *v;
  };
  set(ro.keys.threshold, a.threshold);
  set(ro.keys.hold, a.hold);
  set(ro.keys.radius, a.radius);
  set(ro.keys.point_threshold, a.point_threshold);
  set(ro.keys.angle, a.angle);
  set(ro.keys.distance, a.distance);
  set(ro.keys.hysteresis, a.hysteresis);
  set(ro.keys.window, a.window);
  set(ro.pose.min_visibility, a.min_visibility);
  ro.keys.validate();
  PoseFilterOptions filter = metric ? PoseFilterOptions::metricDefaults() : PoseFilterOptions{};
  set(filter.mincutoff, a.smooth_mincutoff);
  set(filter.beta, a.smooth_beta);
  filter.validate();
  if (a.smooth != "off" && a.smooth != "live" && a.smooth != "offline")
    throw std::invalid_argument("capture: smooth must be off, live or offline");
  if (a.smooth == "live") ro.smoothing = filter;
  ro.control = a.gesture ? StartStop::kGesture : StartStop::kCommand;
  Recorder rec(ro);
  double last_t = 0;
  for (std::size_t i = sel.begin; i < sel.end; ++i) {
    if (i == sel.begin && !a.gesture) rec.start(frames[i].t);
    rec.push(frames[i]);
    last_t = frames[i].t;
  }
  if (rec.recording()) rec.stop(last_t);
  Capture& c = rec.capture();
  if (a.smooth == "offline") smoothCaptureOffline(c, filter, ro.keys);

  py::dict out;
  out["mode"] = describe(c.mode);
  out["space"] = std::string(toString(c.mode.space));
  out["frame"] = c.frame == PoseFrame::kCamera ? "C" : "W";
  out["unit"] = std::string(unitOf(c.frame));
  out["width"] = c.width;
  out["height"] = c.height;
  out["frames"] = c.frames;
  out["frames_read"] = frames.size();
  out["camera"] = c.camera ? py::object(py::cast(describe(*c.camera))) : py::object(py::none());
  out["note"] = fc.note;
  py::list sp;
  for (const auto& s : splits) sp.append(py::make_tuple(s.index, s.t, s.frame, s.why));
  out["splits"] = sp;
  out["segment"] = sel.description;
  CaptureQuality q = assessCapture(c);
  q.frames_read = frames.size();
  out["quality"] = describe(q);
  py::dict kd;
  kd["angle"] = ro.keys.angle;
  kd["distance"] = ro.keys.distance;
  kd["threshold"] = ro.keys.threshold;
  kd["radius"] = ro.keys.radius;
  kd["point_threshold"] = ro.keys.point_threshold;
  kd["hysteresis"] = ro.keys.hysteresis;
  kd["window"] = ro.keys.window;
  kd["hold"] = ro.keys.hold;
  out["key_position_options"] = kd;
  py::dict tracks;
  for (const auto& tr : c.tracks) {
    py::dict d = samplesDict(tr.poses);
    d["name"] = name(tr.part);
    d["kind"] = tr.part.kind == PartKind::kHand ? "hand" : tr.part.kind == PartKind::kJoint ? "joint" : "limb";
    py::dict keys = samplesDict(tr.key_positions);
    d["key_t"] = keys["t"];
    d["key_frame"] = keys["frame"];
    d["key_poses"] = keys["poses"];
    auto mt = newArray({static_cast<py::ssize_t>(tr.marked.size())});
    py::array_t<std::int64_t> mf({static_cast<py::ssize_t>(tr.marked.size())});
    py::list ms;
    for (std::size_t k = 0; k < tr.marked.size(); ++k) {
      mt.mutable_data()[k] = tr.marked[k].t;
      mf.mutable_data()[k] = tr.marked[k].frame;
      ms.append(std::string(toString(tr.marked[k].status)));
    }
    d["marked_t"] = mt;
    d["marked_frame"] = mf;
    d["marked_status"] = ms;
    tracks[py::str(slug(tr.part))] = d;
  }
  out["tracks"] = tracks;
  return out;
}

}  // namespace

void bindCapture(py::module_& m) {
  m.def("read_landmarks", [](const std::string& path) { return framesDict(io::readLandmarksJsonl(path)); });
  m.def("write_landmarks", [](const std::string& path, const py::dict& d) {
    const auto frames = framesOf(d);
    io::writeLandmarksJsonl(path, frames);
  });
  m.def(
      "capture",
      [](const py::object& landmarks, const std::string& mode, const std::string& hand, const std::string& parts,
         bool key_positions, const std::string& frame, const std::string& calibration, std::optional<double> fov,
         const std::string& segment, const std::string& smooth, bool seed_preset, bool gesture,
         std::optional<double> threshold, std::optional<double> hold, std::optional<double> radius,
         std::optional<double> point_threshold, std::optional<double> angle, std::optional<double> distance,
         std::optional<double> hysteresis, std::optional<double> window, std::optional<double> min_visibility,
         std::optional<double> smooth_mincutoff, std::optional<double> smooth_beta) {
        CaptureArgs a{mode, hand, parts, frame, calibration, segment, smooth, key_positions, seed_preset, gesture,
                      fov, threshold, hold, radius, point_threshold, angle, distance, hysteresis, window,
                      min_visibility, smooth_mincutoff, smooth_beta};
        std::vector<capture::LandmarkFrame> frames;
        if (py::isinstance<py::dict>(landmarks)) frames = framesOf(landmarks.cast<py::dict>());
        else frames = io::readLandmarksJsonl(py::str(landmarks).cast<std::string>());
        return runCapture(frames, a);
      },
      py::arg("landmarks"), py::arg("mode"), py::arg("hand") = "right", py::arg("parts") = "",
      py::arg("key_positions") = false, py::arg("frame") = "", py::arg("calibration") = "", py::arg("fov") = py::none(),
      py::arg("segment") = "longest", py::arg("smooth") = "off", py::arg("seed_preset") = false,
      py::arg("gesture") = false, py::arg("threshold") = py::none(), py::arg("hold") = py::none(),
      py::arg("radius") = py::none(), py::arg("point_threshold") = py::none(), py::arg("angle") = py::none(),
      py::arg("distance") = py::none(), py::arg("hysteresis") = py::none(), py::arg("window") = py::none(),
      py::arg("min_visibility") = py::none(), py::arg("smooth_mincutoff") = py::none(),
      py::arg("smooth_beta") = py::none());
}

}  // namespace dqm::py_bind
