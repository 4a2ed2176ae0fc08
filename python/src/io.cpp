// dqmotion Python bindings: every file format io reads and writes, through its one in-memory model
// (io/convert.hpp's TrackSet, as `dqmotion export` converts): pose CSV, paper tables, seed .txt,
// OpenSim TRC, session JSON and landmark JSONL in; pose CSV, TRC, .mot/.sto, BVH, glTF (.glb/.gltf),
// seed .txt and session JSON out. A track set is a dict (see python/dqmotion/__init__.py):
//   {"tracks": [track...], "width", "height", "source", "notes", "frame": "pixels"|"camera",
//    "camera": intrinsics dict or None, "body_landmarks": {"t", "frame", "points" (N, 33, 3)} or None}
//   track = {"name", "part", "kind", "space", "what", "key_positions", "motion", "t" (N,), "u" (N,),
//            "frame" (N,) int64, "poses" (N, 8) with NaN rows for gaps, "fps", "source"}
#include <filesystem>

#include "common.hpp"
#include "dqm/io/bvh.hpp"
#include "dqm/io/convert.hpp"
#include "dqm/io/formats.hpp"
#include "dqm/io/input.hpp"

namespace dqm::py_bind {
namespace {

using I64Array = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

template <class T>
T get(const py::dict& d, const char* key, T fallback) {
  return d.contains(key) && !d[key].is_none() ? d[key].cast<T>() : fallback;
}

py::dict cameraDict(const capture::CameraIntrinsics& k) {
  py::dict d;
  d["fx"] = k.fx, d["fy"] = k.fy, d["cx"] = k.cx, d["cy"] = k.cy;
  d["k1"] = k.k1, d["k2"] = k.k2, d["p1"] = k.p1, d["p2"] = k.p2, d["k3"] = k.k3;
  d["width"] = k.width, d["height"] = k.height, d["source"] = k.source;
  return d;
}
capture::CameraIntrinsics cameraOf(const py::dict& d) {
  capture::CameraIntrinsics k;
  k.fx = get(d, "fx", 0.0), k.fy = get(d, "fy", 0.0), k.cx = get(d, "cx", 0.0), k.cy = get(d, "cy", 0.0);
  k.k1 = get(d, "k1", 0.0), k.k2 = get(d, "k2", 0.0), k.p1 = get(d, "p1", 0.0), k.p2 = get(d, "p2", 0.0);
  k.k3 = get(d, "k3", 0.0);
  k.width = get(d, "width", 0), k.height = get(d, "height", 0);
  k.source = get(d, "source", std::string());
  if (!(k.fx > 0) || !(k.fy > 0) || k.width <= 0 || k.height <= 0)
    throw std::invalid_argument("camera: fx, fy, width and height must be > 0");
  return k;
}

py::dict trackDict(const io::PoseTrack& t) {
  py::dict d;
  d["name"] = t.name;
  d["part"] = t.partSlug();
  d["kind"] = std::string(capture::toString(t.kind));
  d["space"] = std::string(capture::toString(t.space));
  d["what"] = t.what;
  d["key_positions"] = t.key_positions;
  d["motion"] = t.motion;
  d["t"] = vectorArray(t.t);
  d["u"] = vectorArray(t.u);
  I64Array f(static_cast<py::ssize_t>(t.frame.size()));
  std::copy(t.frame.begin(), t.frame.end(), f.mutable_data());
  d["frame"] = f;
  d["poses"] = optionalPosesArray(t.poses);
  d["fps"] = t.fps;
  d["source"] = t.source;
  return d;
}

io::PoseTrack trackOf(const py::dict& d, std::size_t index) {
  const std::string what = "tracks[" + std::to_string(index) + "]";
  if (!d.contains("poses")) throw std::invalid_argument(what + ": no 'poses' array");
  io::PoseTrack t;
  t.name = get(d, "name", "track " + std::to_string(index + 1));
  const std::string part = get(d, "part", std::string());
  const std::string kind = get(d, "kind", std::string("hand"));
  const std::string space = get(d, "space", std::string("spatial"));
  t.what = get(d, "what", std::string("captured"));
  t.key_positions = get(d, "key_positions", false);
  t.motion = get(d, "motion", false);
  t.fps = get(d, "fps", 0.0);
  t.source = get(d, "source", std::string());
  if (kind != "hand" && kind != "joint" && kind != "limb")
    throw std::invalid_argument(what + ": kind must be hand, joint or limb, not '" + kind + "'");
  t.kind = *capture::partKindFromString(kind);
  const auto sp = capture::spaceFromString(space);
  if (!sp) throw std::invalid_argument(what + ": space must be planar or spatial, not '" + space + "'");
  t.space = *sp;
  if (!part.empty()) {
    t.part = io::partFromText(part);
    if (!t.part)
      throw std::invalid_argument(what + ": part '" + part + "' is not a body part (a slug such as right-hand, left-knee, spine)");
    if (t.part->kind != t.kind)
      throw std::invalid_argument(what + ": part '" + part + "' is a " + std::string(capture::toString(t.part->kind)) +
                                  ", not a " + kind);
  }
  t.poses = optionalPosesOf(py::cast<DArray>(d["poses"]), what + "['poses']");
  const std::size_t n = t.poses.size();
  auto column = [&](const char* key) {
    std::vector<double> v;
    if (d.contains(key) && !d[key].is_none()) v = vectorOf(py::cast<DArray>(d[key]), what + "['" + key + "']");
    if (!v.empty() && v.size() != n)
      throw std::invalid_argument(what + "['" + key + "']: " + std::to_string(v.size()) + " values for " +
                                  std::to_string(n) + " poses");
    return v;
  };
  t.t = column("t");
  t.u = column("u");
  for (std::size_t k = 0; k < t.t.size(); ++k)
    if (!std::isfinite(t.t[k]) || (k && t.t[k] < t.t[k - 1]))
      throw std::invalid_argument(what + "['t']: value " + std::to_string(k) + " is not finite or decreases");
  if (d.contains("frame") && !d["frame"].is_none()) {
    I64Array f(d["frame"]);
    if (f.ndim() != 1) throw std::invalid_argument(what + "['frame']: expected a 1-D array");
    t.frame.assign(f.data(), f.data() + f.shape(0));
    if (!t.frame.empty() && t.frame.size() != n)
      throw std::invalid_argument(what + "['frame']: " + std::to_string(t.frame.size()) + " values for " +
                                  std::to_string(n) + " poses");
  }
  return t;
}

py::dict setDict(const io::TrackSet& s) {
  py::dict d;
  py::list tracks;
  for (const auto& t : s.tracks) tracks.append(trackDict(t));
  d["tracks"] = tracks;
  d["width"] = s.width;
  d["height"] = s.height;
  d["source"] = s.source;
  d["notes"] = s.notes;
  d["frame"] = std::string(capture::toString(s.frame));
  d["unit"] = std::string(s.unit());
  d["camera"] = s.camera ? py::object(cameraDict(*s.camera)) : py::object(py::none());
  if (s.body_landmarks) {
    const auto& L = *s.body_landmarks;
    py::dict b;
    b["t"] = vectorArray(L.t);
    I64Array f(static_cast<py::ssize_t>(L.frame.size()));
    std::copy(L.frame.begin(), L.frame.end(), f.mutable_data());
    b["frame"] = f;
    auto p = newArray({static_cast<py::ssize_t>(L.points.size()), capture::pose::kCount, 3});
    for (std::size_t k = 0; k < L.points.size(); ++k)
      for (std::size_t i = 0; i < static_cast<std::size_t>(capture::pose::kCount); ++i)
        for (int j = 0; j < 3; ++j)
          p.mutable_data()[(k * capture::pose::kCount + i) * 3 + static_cast<std::size_t>(j)] =
              L.points[k][i] ? (*L.points[k][i])[j] : NAN;
    b["points"] = p;
    d["body_landmarks"] = b;
  } else {
    d["body_landmarks"] = py::none();
  }
  return d;
}

io::TrackSet setOf(const py::dict& d) {
  io::TrackSet s;
  if (!d.contains("tracks")) throw std::invalid_argument("track set: no 'tracks' list");
  std::size_t i = 0;
  for (const auto& t : d["tracks"].cast<py::list>()) s.tracks.push_back(trackOf(t.cast<py::dict>(), i++));
  s.width = get(d, "width", 640);
  s.height = get(d, "height", 480);
  if (s.width <= 0 || s.height <= 0) throw std::invalid_argument("track set: width and height must be > 0");
  s.source = get(d, "source", std::string());
  s.notes = get(d, "notes", std::vector<std::string>());
  const std::string frame = get(d, "frame", std::string("pixels"));
  if (frame == "pixels" || frame == "W") s.frame = capture::PoseFrame::kPixels;
  else if (frame == "camera" || frame == "C") s.frame = capture::PoseFrame::kCamera;
  else throw std::invalid_argument("track set: frame must be pixels (W) or camera (C), not '" + frame + "'");
  if (d.contains("camera") && !d["camera"].is_none()) s.camera = cameraOf(d["camera"].cast<py::dict>());
  if (d.contains("body_landmarks") && !d["body_landmarks"].is_none()) {
    const auto b = d["body_landmarks"].cast<py::dict>();
    io::LandmarkTable L;
    const DArray p = py::cast<DArray>(b["points"]);
    const std::size_t n = rows(p, {capture::pose::kCount, 3}, "body_landmarks['points']");
    L.t = vectorOf(py::cast<DArray>(b["t"]), "body_landmarks['t']");
    if (L.t.size() != n) throw std::invalid_argument("body_landmarks: t and points have different lengths");
    if (b.contains("frame")) {
      I64Array f(b["frame"]);
      L.frame.assign(f.data(), f.data() + f.size());
    }
    if (L.frame.size() != n) {
      L.frame.resize(n);
      for (std::size_t k = 0; k < n; ++k) L.frame[k] = static_cast<std::int64_t>(k);
    }
    L.points.resize(n);
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t i2 = 0; i2 < static_cast<std::size_t>(capture::pose::kCount); ++i2) {
        const double* q = p.data() + (k * capture::pose::kCount + i2) * 3;
        if (std::isnan(q[0]) && std::isnan(q[1]) && std::isnan(q[2])) continue;
        if (!std::isfinite(q[0]) || !std::isfinite(q[1]) || !std::isfinite(q[2]))
          throw std::invalid_argument("body_landmarks: point " + std::to_string(i2) + " of frame " +
                                      std::to_string(k) + " is partly NaN or inf");
        L.points[k][i2] = Vec3(q[0], q[1], q[2]);
      }
    s.body_landmarks = std::move(L);
  }
  return s;
}

struct Opts {
  std::string format, space, columns, units, axes, seed_mode, frame, calibration, segment;
  int width = 640, height = 480;
  double px_per_m = io::kDefaultPxPerM;
  std::optional<double> fov;
  std::vector<std::string> parts, angles;
};

io::CaptureSettings captureSettings(const Opts& o) {
  io::CaptureSettings c;
  const auto space = capture::spaceFromString(o.space);
  if (!space) throw std::invalid_argument("space must be planar or spatial");
  c.space = *space;
  c.parts = o.parts;
  c.camera.frame = o.frame;
  c.camera.calibration = o.calibration;
  c.camera.fov = o.fov;
  const auto seg = capture::SegmentChoice::parse(o.segment);
  if (!seg) throw std::invalid_argument("segment " + o.segment + ": longest, first, all or a number >= 1");
  c.segment = *seg;
  return c;
}

io::ConvertOptions convertOptions(const Opts& o) {
  io::ConvertOptions c;
  c.width = o.width;
  c.height = o.height;
  if (c.width <= 0 || c.height <= 0) throw std::invalid_argument("width and height must be > 0");
  c.seed_mode = o.seed_mode == "planar" ? io::SeedMode::kPlanar
                : o.seed_mode == "spatial" ? io::SeedMode::kSpatial
                : o.seed_mode == "auto" ? io::SeedMode::kAuto
                : throw std::invalid_argument("seed_mode must be auto, planar or spatial");
  c.units = io::trcUnitsFromString(o.units);
  c.px_per_m = o.px_per_m;
  if (!(c.px_per_m > 0) || !std::isfinite(c.px_per_m)) throw std::invalid_argument("px_per_m must be > 0");
  c.axes = io::trcAxesFromString(o.axes);
  if (o.columns != "dq" && o.columns != "quat" && o.columns != "euler" && o.columns != "matrix")
    throw std::invalid_argument("columns must be dq, quat, euler or matrix, not '" + o.columns + "'");
  c.columns = o.columns;
  c.format = io::formatFromName(o.format);
  c.angles = o.angles;
  captureSettings(o);  // every option is checked, whether this call uses it or not
  return c;
}

/// Read, then capture a landmark file's frames (or keep the parts asked for), as the CLI does.
io::TrackSet readAndCapture(const std::string& path, const Opts& o) {
  const auto co = convertOptions(o);  // the options checked before anything is read
  const auto cs = captureSettings(o);
  return io::captureTracks(io::readTracks(path, co), cs);
}

std::vector<std::string> strings(const std::vector<std::filesystem::path>& p) {
  std::vector<std::string> s;
  for (const auto& x : p) s.push_back(x.string());
  return s;
}

void requireInput(const std::string& path) {
  std::error_code ec;
  if (path != "-" && !std::filesystem::exists(path, ec))
    throw std::filesystem::filesystem_error("cannot open: no such file", path,
                                            std::make_error_code(std::errc::no_such_file_or_directory));
}

/// writeTracks, and the body skeleton for .bvh as `dqmotion export` writes it (cmd_export.cpp's
/// writeBodyBvh: the 33 body landmarks in C, io::bodyBvh, io::writeBvh).
std::vector<std::string> writeAny(const std::string& path, const io::TrackSet& set, const io::ConvertOptions& o) {
  if (io::outputFormatFromExtension(path) != io::FileFormat::kBvh) return strings(io::writeTracks(path, set, o));
  if (set.frame != capture::PoseFrame::kCamera || !set.body_landmarks)
    throw std::invalid_argument(
        "BVH needs the 33 body landmarks in metres in the camera frame C (landmarks with world landmarks, "
        "without parts or frame='pixels'); this input gives " +
        std::string(set.body_landmarks ? "them in W pixels" : "no body landmarks") + "; nothing written");
  const io::BodyBvh b = io::bodyBvh(set.body_landmarks->t, set.body_landmarks->points);
  const std::filesystem::path out(path);
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  io::writeBvh(out, b.bvh);
  return {path};
}

// The keyword arguments every reader/writer takes (defaults as `dqmotion export`).
#define DQM_IO_ARGS                                                                                              \
  py::kw_only(), py::arg("format") = "auto", py::arg("width") = 640, py::arg("height") = 480,                    \
      py::arg("space") = "spatial", py::arg("parts") = std::vector<std::string>(), py::arg("columns") = "dq",     \
      py::arg("units") = "m", py::arg("px_per_m") = io::kDefaultPxPerM, py::arg("axes") = "opensim",             \
      py::arg("seed_mode") = "auto", py::arg("frame") = "", py::arg("calibration") = "",                         \
      py::arg("fov") = py::none(), py::arg("segment") = "longest", py::arg("angles") = std::vector<std::string>()
#define DQM_IO_PARAMS                                                                                          \
  const std::string &format, int width, int height, const std::string &space,                                  \
      const std::vector<std::string> &parts, const std::string &columns, const std::string &units,             \
      double px_per_m, const std::string &axes, const std::string &seed_mode, const std::string &frame,         \
      const std::string &calibration, std::optional<double> fov, const std::string &segment,                   \
      const std::vector<std::string> &angles
#define DQM_IO_OPTS \
  Opts { format, space, columns, units, axes, seed_mode, frame, calibration, segment, width, height, px_per_m, fov, parts, angles }

}  // namespace

void bindIo(py::module_& m) {
  m.def(
      "read",
      [](const std::string& path, DQM_IO_PARAMS) {
        requireInput(path);
        return setDict(readAndCapture(path, DQM_IO_OPTS));
      },
      py::arg("path"), DQM_IO_ARGS);
  m.def(
      "write",
      [](const std::string& path, const py::dict& tracks, DQM_IO_PARAMS) {
        const io::TrackSet s = setOf(tracks);
        return writeAny(path, s, convertOptions(DQM_IO_OPTS));
      },
      py::arg("path"), py::arg("tracks"), DQM_IO_ARGS);
  m.def(
      "convert",
      [](const std::string& input, const std::string& output, DQM_IO_PARAMS) {
        requireInput(input);
        std::error_code ec;
        if (input != "-" && std::filesystem::equivalent(input, output, ec))
          throw std::invalid_argument("convert: the output " + output + " is the input");
        const Opts opts = DQM_IO_OPTS;
        return writeAny(output, readAndCapture(input, opts), convertOptions(opts));
      },
      py::arg("input"), py::arg("output"), DQM_IO_ARGS);
  m.def("left_out_by", [](const std::string& path, const py::dict& tracks) {
    return io::leftOutBy(path, setOf(tracks));
  });
  m.def("detect_format", [](const std::string& path) {
    requireInput(path);
    return io::toString(io::detectInputFormat(path));
  });
  m.def("read_bvh", [](const std::string& path) {
    requireInput(path);
    const io::Bvh b = io::readBvh(path);
    py::list joints;
    for (const auto& j : b.joints) {
      py::dict d;
      d["name"] = j.name;
      d["parent"] = j.parent;
      d["offset"] = py::make_tuple(j.offset.x(), j.offset.y(), j.offset.z());
      d["channels"] = j.channels;
      d["end_site"] = j.end_site ? py::object(py::make_tuple(j.end_site->x(), j.end_site->y(), j.end_site->z()))
                                 : py::object(py::none());
      joints.append(d);
    }
    const std::size_t nc = b.channelCount();
    auto frames = newArray({static_cast<py::ssize_t>(b.frames.size()), static_cast<py::ssize_t>(nc)});
    for (std::size_t k = 0; k < b.frames.size(); ++k)
      std::copy(b.frames[k].begin(), b.frames[k].end(), frames.mutable_data() + k * nc);
    py::dict d;
    d["joints"] = joints;
    d["frame_time"] = b.frame_time;
    d["frames"] = frames;
    return d;
  });
}

}  // namespace dqm::py_bind
