// dqmotion io: JSON session files. Schema and conventions: session.hpp.
#include "dqm/io/session.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include <nlohmann/json.hpp>

#include "dqm/io/atomic_file.hpp"
#include "dqm/io/error.hpp"
#include "dqm/io/number_format.hpp"
#include "dqm/io/pose_values.hpp"
#include "dqm/io/text.hpp"

namespace dqm::io {

using Json = nlohmann::ordered_json;

namespace {

const std::set<std::string> kKinds = {"hand", "joint", "limb"};
const std::set<std::string> kSpaces = {"planar", "spatial"};
const std::set<std::string> kModes = {"continuous", "key-positions"};
const std::set<std::string> kMethods = {"screw", "bezier", "bspline", "interpolate", "fit"};
const std::set<std::string> kParams = {"uniform", "chord", "centripetal"};
const std::set<std::string> kStatuses = {"ok",           "missing pose",   "missing hand",
                                         "missing depth", "low visibility", "non-finite",
                                         "degenerate",   "out of order",   "size changed"};

std::string list(const std::set<std::string>& s) {
  std::string o;
  for (const auto& x : s) o += (o.empty() ? "" : ", ") + x;
  return o;
}

// ---------------------------------------------------------------- writing

/// JSON text written as it goes (issue 19 defect 8: no DOM of every sample, no string of the
/// whole file): numbers in io's shortest round-trip form (number_format.hpp), containers laid out
/// like nlohmann's dump(1) (one-space indent) or dump() (compact), except that a container opened
/// `oneLine` (a pose, a landmark point, one sample) is written on one line.
class JsonWriter {
 public:
  JsonWriter(std::ostream& out, bool pretty) : out_(out), pretty_(pretty) { buf_.reserve(kFlush + 4096); }
  ~JsonWriter() = default;
  JsonWriter(const JsonWriter&) = delete;
  JsonWriter& operator=(const JsonWriter&) = delete;

  JsonWriter& key(std::string_view k) {
    element();
    string(k);
    buf_ += pretty_ ? ": " : ":";
    after_key_ = true;
    key_ = k;
    return *this;
  }
  void beginObject(bool oneLine = false) { open('{', oneLine); }
  void endObject() { close('}'); }
  void beginArray(bool oneLine = false) { open('[', oneLine); }
  void endArray() { close(']'); }

  void number(double v) {
    element();
    if (!std::isfinite(v))  // never a NaN or an infinity in a file (a reader would refuse it)
      throw std::invalid_argument("session: cannot write a non-finite number (field \"" + std::string(key_) + "\")");
    buf_ += formatDouble(v);
    flushIfFull();
  }
  void integer(std::int64_t v) {
    element();
    buf_ += std::to_string(v);
  }
  void boolean(bool v) {
    element();
    buf_ += v ? "true" : "false";
  }
  void null() {
    element();
    buf_ += "null";
  }
  void text(std::string_view v) {
    element();
    string(v);
    flushIfFull();
  }
  /// The final line break, and everything flushed.
  void end() {
    buf_ += '\n';
    flush();
  }
  /// Writes what is buffered; throws when the stream has failed.
  void flush() {
    out_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    buf_.clear();
    if (!out_) throw std::runtime_error("session: write failed");
  }

 private:
  static constexpr std::size_t kFlush = 64 * 1024;
  struct Level {
    bool one_line = false;
    bool any = false;
  };

  void open(char c, bool oneLine) {
    element();
    buf_ += c;
    levels_.push_back({oneLine || (!levels_.empty() && levels_.back().one_line), false});
  }
  void close(char c) {
    const Level l = levels_.back();
    levels_.pop_back();
    if (l.any && pretty_ && !l.one_line) newline();
    buf_ += c;
    flushIfFull();
  }
  /// Before a value or a key: the separator and, when pretty, the line break and indent.
  void element() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (levels_.empty()) return;
    Level& l = levels_.back();
    if (l.any) buf_ += ',';
    if (pretty_) {
      if (!l.one_line)
        newline();
      else if (l.any)
        buf_ += ' ';
    }
    l.any = true;
  }
  void newline() {
    buf_ += '\n';
    buf_.append(levels_.size(), ' ');
  }
  void string(std::string_view v) {
    const bool plain = std::all_of(v.begin(), v.end(), [](char ch) {
      const auto u = static_cast<unsigned char>(ch);
      return u >= 0x20 && u < 0x7f && ch != '"' && ch != '\\';
    });
    if (plain) {
      buf_ += '"';
      buf_ += v;
      buf_ += '"';
    } else {
      buf_ += Json(std::string(v)).dump();  // escapes; throws on invalid UTF-8, as before
    }
  }
  void flushIfFull() {
    if (buf_.size() >= kFlush) flush();
  }

  std::ostream& out_;
  bool pretty_;
  std::string buf_;
  std::vector<Level> levels_;
  bool after_key_ = false;
  std::string_view key_;  // the last key written (names a bad number)
};

void writePose(JsonWriter& w, const DualQuaternion& q) {
  w.beginArray(true);
  for (double v : safePose(q, "session").array()) w.number(v);  // never a NaN or zero Q
  w.endArray();
}

void writeFrame(JsonWriter& w, const capture::LandmarkFrame& f) {
  w.beginObject();
  w.key("t").number(f.t);
  w.key("frame").integer(f.frame);
  w.key("width").integer(f.width);
  w.key("height").integer(f.height);
  w.key("pose");
  if (f.pose) {
    w.beginArray();
    for (const auto& p : *f.pose) {
      w.beginArray(true);
      w.number(p.x);
      w.number(p.y);
      w.number(p.z);
      w.number(p.visibility);
      w.endArray();
    }
    w.endArray();
  } else {
    w.null();
  }
  // Hands (null when absent) and the models' metric world landmarks (issue 12: the camera frame is
  // computed from them; written only when the frame has them, as in the landmark JSONL).
  auto points = [&w](const char* name, const auto& pts, bool nullWhenAbsent) {
    if (!pts) {
      if (nullWhenAbsent) w.key(name).null();
      return;
    }
    w.key(name);
    w.beginArray();
    for (const auto& p : *pts) {
      w.beginArray(true);
      w.number(p.x);
      w.number(p.y);
      w.number(p.z);
      w.endArray();
    }
    w.endArray();
  };
  points("left_hand", f.left_hand, true);
  points("right_hand", f.right_hand, true);
  points("pose_world", f.pose_world, false);
  points("left_hand_world", f.left_hand_world, false);
  points("right_hand_world", f.right_hand_world, false);
  w.endObject();
}

void writeCapture(JsonWriter& w, const SessionCapture& c) {
  w.beginObject();
  w.key("name").text(c.name);
  w.key("part").text(c.part);
  w.key("kind").text(capture::toString(c.kind));
  w.key("space").text(capture::toString(c.space));
  w.key("mode").text(c.mode);
  w.key("fps").number(c.fps);
  w.key("source").text(c.source);
  w.key("metadata");
  w.beginObject();
  for (const auto& [k, v] : c.metadata) w.key(k).text(v);
  w.endObject();
  w.key("samples");
  w.beginArray();
  for (const auto& sm : c.samples) {
    w.beginObject(true);
    w.key("t").number(sm.t);
    if (sm.u) w.key("u").number(*sm.u);
    w.key("frame").integer(sm.frame);
    w.key("status").text(sm.status);
    w.key("pose");
    if (sm.pose)
      writePose(w, *sm.pose);
    else
      w.null();
    w.endObject();
  }
  w.endArray();
  w.key("key_positions");
  w.beginArray();
  for (const auto& k : c.key_positions) {
    w.beginObject(true);
    w.key("t").number(k.t);
    w.key("frame").integer(k.frame);
    w.key("pose");
    writePose(w, k.pose);
    w.endObject();
  }
  w.endArray();
  w.endObject();
}

void writeJson(std::ostream& out, const Session& s, bool pretty) {
  JsonWriter w(out, pretty);
  w.beginObject();
  w.key("schema").text(kSessionSchema);
  w.key("schema_version").integer(s.schema_version);
  w.key("created_by").text(s.created_by);
  w.key("source");
  w.beginObject();
  w.key("path").text(s.source.path);
  w.key("fps").number(s.source.fps);
  w.key("width").integer(s.source.width);
  w.key("height").integer(s.source.height);
  w.endObject();
  if (!s.landmark_file.empty()) {
    w.key("landmarks");
    w.beginObject();
    w.key("file").text(s.landmark_file);
    w.endObject();
  } else if (!s.landmarks.empty()) {
    w.key("landmarks");
    w.beginObject();
    w.key("frames");
    w.beginArray();
    for (const auto& f : s.landmarks) writeFrame(w, f);
    w.endArray();
    w.endObject();
  }
  w.key("captures");
  w.beginArray();
  for (const auto& c : s.captures) writeCapture(w, c);
  w.endArray();
  w.key("motions");
  w.beginArray();
  for (const auto& m : s.motions) {
    w.beginObject();
    w.key("name").text(m.name);
    w.key("capture").text(m.capture);
    w.key("method").text(motion::toString(m.spec.method));
    w.key("degree").integer(m.spec.degree);
    w.key("parametrisation").text(motion::toString(m.spec.param));
    w.key("control_points").integer(static_cast<std::int64_t>(m.spec.fit_controls));
    w.key("tolerance").number(m.spec.fit_tolerance);
    w.key("distance_radius").number(m.spec.distance_radius);
    w.key("samples").integer(m.samples);
    w.endObject();
  }
  w.endArray();
  const auto& v = s.view;
  w.key("view");
  w.beginObject();
  w.key("white_background").boolean(v.white_background);
  w.key("density_percent").integer(v.density_percent);
  w.key("object_size_percent").integer(v.object_size_percent);
  w.key("layers");
  w.beginObject();
  w.key("continuous").boolean(v.layers.continuous);
  w.key("key_positions").boolean(v.layers.key_positions);
  w.key("trajectory").boolean(v.layers.trajectory);
  w.key("frames").boolean(v.layers.frames);
  w.key("object").boolean(v.layers.object);
  w.key("motions").boolean(v.layers.motions);
  w.key("skeleton").boolean(v.layers.skeleton);
  w.key("plots").boolean(v.layers.plots);
  w.endObject();
  w.key("shown_motions");
  w.beginArray();
  for (const auto& n : v.shown_motions) w.text(n);
  w.endArray();
  w.key("selected_pose").integer(v.selected_pose);
  w.key("camera");
  w.beginObject();
  w.key("target");
  w.beginArray(true);
  w.number(v.camera.target.x());
  w.number(v.camera.target.y());
  w.number(v.camera.target.z());
  w.endArray();
  w.key("distance").number(v.camera.distance);
  w.key("yaw_deg").number(v.camera.yaw_deg);
  w.key("pitch_deg").number(v.camera.pitch_deg);
  w.key("fov_deg").number(v.camera.fov_deg);
  w.endObject();
  w.endObject();
  if (s.mechanism) {  // issue 18 item 5: the studio's Mechanism section
    const auto& m = *s.mechanism;
    w.key("mechanism");
    w.beginObject();
    w.key("capture").text(m.capture);
    w.key("kind").text(m.kind);
    w.key("picked").integer(m.picked);
    w.key("type").text(m.type);
    w.key("phase").number(m.phase);
    w.key("animate").boolean(m.animate);
    w.endObject();
  }
  w.endObject();
  w.end();
}

// ---------------------------------------------------------------- reading

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& ptr, const std::string& msg) const {
    throw ParseError(file_, 0, ptr.empty() ? "/" : ptr, msg);
  }

  const Json& object(const Json& j, const std::string& ptr,
                     std::initializer_list<const char*> allowed) const {
    if (!j.is_object()) fail(ptr, "expected a JSON object");
    for (auto it = j.begin(); it != j.end(); ++it) {
      bool ok = false;
      for (const char* a : allowed) ok = ok || it.key() == a;
      if (!ok) fail(ptr + "/" + it.key(), "unknown field");
    }
    return j;
  }
  const Json* opt(const Json& obj, const char* key) const {
    const auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
  }
  const Json& req(const Json& obj, const char* key, const std::string& ptr) const {
    const Json* p = opt(obj, key);
    if (!p) fail(ptr + "/" + key, "required field missing");
    return *p;
  }
  double number(const Json& j, const std::string& ptr) const {
    if (!j.is_number()) fail(ptr, "expected a number, found " + std::string(j.type_name()));
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(ptr, "not a finite number");
    return v;
  }
  std::int64_t integer(const Json& j, const std::string& ptr, std::int64_t lo,
                       std::int64_t hi) const {
    const double v = number(j, ptr);
    if (v != std::floor(v)) fail(ptr, "expected a whole number");
    if (v < static_cast<double>(lo) || v > static_cast<double>(hi))
      fail(ptr, "out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return static_cast<std::int64_t>(v);
  }
  int int32(const Json& j, const std::string& ptr, int lo, int hi) const {
    return static_cast<int>(integer(j, ptr, lo, hi));
  }
  bool boolean(const Json& j, const std::string& ptr) const {
    if (!j.is_boolean()) fail(ptr, "expected true or false");
    return j.get<bool>();
  }
  std::string string(const Json& j, const std::string& ptr) const {
    if (!j.is_string()) fail(ptr, "expected a string, found " + std::string(j.type_name()));
    return j.get<std::string>();
  }
  std::string word(const Json& j, const std::string& ptr, const std::set<std::string>& allowed) const {
    const std::string s = string(j, ptr);
    if (!allowed.count(s)) fail(ptr, "unknown value '" + s + "' (expected one of: " + list(allowed) + ")");
    return s;
  }
  const Json& array(const Json& j, const std::string& ptr, std::optional<std::size_t> size = {}) const {
    if (!j.is_array()) fail(ptr, "expected an array, found " + std::string(j.type_name()));
    if (size && j.size() != *size)
      fail(ptr, "expected " + std::to_string(*size) + " elements, found " + std::to_string(j.size()));
    return j;
  }
  DualQuaternion pose(const Json& j, const std::string& ptr) const {
    array(j, ptr, 8);
    std::array<double, 8> a{};
    for (std::size_t i = 0; i < 8; ++i) a[i] = number(j[i], ptr + "/" + std::to_string(i));
    const DualQuaternion q = DualQuaternion::fromArray(a);
    if (const std::string why = poseProblem(q); !why.empty()) fail(ptr, "degenerate pose: " + why);
    return safePose(q);  // scaled when |Q| would overflow or underflow (pose_values.hpp)
  }

  capture::LandmarkFrame frame(const Json& j, const std::string& p) const {
    object(j, p, {"t", "frame", "width", "height", "pose", "left_hand", "right_hand", "pose_world",
                  "left_hand_world", "right_hand_world"});
    capture::LandmarkFrame f;
    f.t = number(req(j, "t", p), p + "/t");
    f.frame = integer(req(j, "frame", p), p + "/frame", 0, INT64_C(1) << 52);
    f.width = int32(req(j, "width", p), p + "/width", 1, 1 << 16);
    f.height = int32(req(j, "height", p), p + "/height", 1, 1 << 16);
    if (const Json* pj = opt(j, "pose"); pj && !pj->is_null()) {
      const std::string pp = p + "/pose";
      array(*pj, pp, capture::pose::kCount);
      capture::PoseLandmarks lm{};
      for (std::size_t i = 0; i < lm.size(); ++i) {
        const std::string ip = pp + "/" + std::to_string(i);
        array((*pj)[i], ip, 4);
        lm[i] = {number((*pj)[i][0], ip + "/0"), number((*pj)[i][1], ip + "/1"),
                 number((*pj)[i][2], ip + "/2"), number((*pj)[i][3], ip + "/3")};
      }
      f.pose = lm;
    }
    auto hand = [&](const char* key) -> std::optional<capture::HandLandmarks> {
      const Json* hj = opt(j, key);
      if (!hj || hj->is_null()) return std::nullopt;
      const std::string hp = p + "/" + key;
      array(*hj, hp, capture::hand::kCount);
      capture::HandLandmarks lm{};
      for (std::size_t i = 0; i < lm.size(); ++i) {
        const std::string ip = hp + "/" + std::to_string(i);
        array((*hj)[i], ip, 3);
        lm[i] = {number((*hj)[i][0], ip + "/0"), number((*hj)[i][1], ip + "/1"),
                 number((*hj)[i][2], ip + "/2")};
      }
      return lm;
    };
    f.left_hand = hand("left_hand");
    f.right_hand = hand("right_hand");
    // World landmarks (optional; sessions written before them have none): only beside their part.
    auto world = [&]<std::size_t N>(const char* key, const char* part, bool havePart) {
      std::optional<std::array<capture::WorldLandmark, N>> out;
      const Json* wj = opt(j, key);
      if (!wj || wj->is_null()) return out;
      const std::string wp = p + "/" + key;
      if (!havePart) fail(wp, std::string("world landmarks without \"") + part + "\"");
      array(*wj, wp, N);
      std::array<capture::WorldLandmark, N> lm{};
      for (std::size_t i = 0; i < N; ++i) {
        const std::string ip = wp + "/" + std::to_string(i);
        array((*wj)[i], ip, 3);
        lm[i] = {number((*wj)[i][0], ip + "/0"), number((*wj)[i][1], ip + "/1"), number((*wj)[i][2], ip + "/2")};
      }
      out = lm;
      return out;
    };
    f.pose_world = world.template operator()<capture::pose::kCount>("pose_world", "pose", f.pose.has_value());
    f.left_hand_world = world.template operator()<capture::hand::kCount>("left_hand_world", "left_hand", f.left_hand.has_value());
    f.right_hand_world = world.template operator()<capture::hand::kCount>("right_hand_world", "right_hand", f.right_hand.has_value());
    return f;
  }

  Session session(const Json& j) const {
    object(j, "", {"schema", "schema_version", "created_by", "source", "landmarks", "captures",
                   "motions", "view", "mechanism"});
    Session s;
    if (string(req(j, "schema", ""), "/schema") != kSessionSchema)
      fail("/schema", std::string("not a dqmotion session (expected \"") + kSessionSchema + "\")");
    s.schema_version = int32(req(j, "schema_version", ""), "/schema_version", 1, 1 << 30);
    if (s.schema_version > kSessionSchemaVersion)
      fail("/schema_version", "schema version " + std::to_string(s.schema_version) +
                                  " is newer than this dqmotion reads (" +
                                  std::to_string(kSessionSchemaVersion) + ")");
    if (const Json* c = opt(j, "created_by")) s.created_by = string(*c, "/created_by");
    if (const Json* src = opt(j, "source")) {
      object(*src, "/source", {"path", "fps", "width", "height"});
      if (const Json* x = opt(*src, "path")) s.source.path = string(*x, "/source/path");
      if (const Json* x = opt(*src, "fps")) {
        s.source.fps = number(*x, "/source/fps");
        if (s.source.fps < 0) fail("/source/fps", "must be >= 0");
      }
      if (const Json* x = opt(*src, "width")) s.source.width = int32(*x, "/source/width", 0, 1 << 16);
      if (const Json* x = opt(*src, "height")) s.source.height = int32(*x, "/source/height", 0, 1 << 16);
    }
    if (const Json* lm = opt(j, "landmarks")) {
      object(*lm, "/landmarks", {"file", "frames"});
      const Json* file = opt(*lm, "file");
      const Json* frames = opt(*lm, "frames");
      if (file && frames) fail("/landmarks", "give either \"file\" or \"frames\", not both");
      if (file) {
        s.landmark_file = string(*file, "/landmarks/file");
        if (s.landmark_file.empty()) fail("/landmarks/file", "empty file name");
      }
      if (frames) {
        array(*frames, "/landmarks/frames");
        for (std::size_t i = 0; i < frames->size(); ++i)
          s.landmarks.push_back(frame((*frames)[i], "/landmarks/frames/" + std::to_string(i)));
      }
    }
    if (const Json* caps = opt(j, "captures")) {
      array(*caps, "/captures");
      for (std::size_t i = 0; i < caps->size(); ++i) s.captures.push_back(captureOf((*caps)[i], "/captures/" + std::to_string(i)));
    }
    if (const Json* ms = opt(j, "motions")) {
      array(*ms, "/motions");
      for (std::size_t i = 0; i < ms->size(); ++i) s.motions.push_back(motionOf((*ms)[i], "/motions/" + std::to_string(i)));
    }
    if (const Json* v = opt(j, "view")) s.view = viewOf(*v, "/view");
    if (const Json* m = opt(j, "mechanism")) {  // issue 18 item 5 (absent in older sessions)
      object(*m, "/mechanism", {"capture", "kind", "picked", "type", "phase", "animate"});
      SessionMechanism sm;
      sm.capture = string(req(*m, "capture", "/mechanism"), "/mechanism/capture");
      sm.kind = string(req(*m, "kind", "/mechanism"), "/mechanism/kind");
      if (sm.kind != "planar-four-bar" && sm.kind != "spherical-four-bar")
        fail("/mechanism/kind",
             "expected planar-four-bar or spherical-four-bar, got '" + sm.kind + "'");
      if (const Json* x = opt(*m, "picked")) sm.picked = int32(*x, "/mechanism/picked", 0, 1 << 20);
      if (const Json* x = opt(*m, "type")) sm.type = string(*x, "/mechanism/type");
      if (const Json* x = opt(*m, "phase")) {
        sm.phase = number(*x, "/mechanism/phase");
        if (!(sm.phase >= 0 && sm.phase <= 1)) fail("/mechanism/phase", "must be in [0, 1]");
      }
      if (const Json* x = opt(*m, "animate")) sm.animate = boolean(*x, "/mechanism/animate");
      s.mechanism = sm;
    }
    // cross-references, each named by its JSON pointer
    std::set<std::string> caps, motions;
    for (std::size_t i = 0; i < s.captures.size(); ++i)
      if (!caps.insert(s.captures[i].name).second)
        fail("/captures/" + std::to_string(i) + "/name", "a second capture named '" + s.captures[i].name + "'");
    for (std::size_t i = 0; i < s.motions.size(); ++i) {
      const std::string mp = "/motions/" + std::to_string(i);
      if (!motions.insert(s.motions[i].name).second)
        fail(mp + "/name", "a second motion named '" + s.motions[i].name + "'");
      if (!caps.count(s.motions[i].capture))
        fail(mp + "/capture", "no capture named '" + s.motions[i].capture + "'");
    }
    for (std::size_t i = 0; i < s.view.shown_motions.size(); ++i)
      if (!motions.count(s.view.shown_motions[i]))
        fail("/view/shown_motions/" + std::to_string(i), "no motion named '" + s.view.shown_motions[i] + "'");
    if (s.mechanism && !caps.count(s.mechanism->capture))
      fail("/mechanism/capture", "no capture named '" + s.mechanism->capture + "'");
    return s;
  }

  SessionCapture captureOf(const Json& j, const std::string& p) const {
    object(j, p, {"name", "part", "kind", "space", "mode", "fps", "source", "metadata", "samples",
                  "key_positions"});
    SessionCapture c;
    c.name = string(req(j, "name", p), p + "/name");
    if (c.name.empty()) fail(p + "/name", "empty name");
    if (const Json* x = opt(j, "part")) c.part = string(*x, p + "/part");
    if (const Json* x = opt(j, "kind")) c.kind = *capture::partKindFromString(word(*x, p + "/kind", kKinds));
    if (const Json* x = opt(j, "space")) c.space = *capture::spaceFromString(word(*x, p + "/space", kSpaces));
    if (const Json* x = opt(j, "mode")) c.mode = word(*x, p + "/mode", kModes);
    if (const Json* x = opt(j, "fps")) {
      c.fps = number(*x, p + "/fps");
      if (c.fps < 0) fail(p + "/fps", "must be >= 0");
    }
    if (const Json* x = opt(j, "source")) c.source = string(*x, p + "/source");
    if (const Json* md = opt(j, "metadata")) {
      if (!md->is_object()) fail(p + "/metadata", "expected a JSON object of strings");
      for (auto it = md->begin(); it != md->end(); ++it)
        c.metadata[it.key()] = string(it.value(), p + "/metadata/" + it.key());
    }
    if (const Json* sm = opt(j, "samples")) {
      array(*sm, p + "/samples");
      for (std::size_t i = 0; i < sm->size(); ++i) {
        const std::string sp = p + "/samples/" + std::to_string(i);
        const Json& e = (*sm)[i];
        object(e, sp, {"t", "u", "frame", "status", "pose"});
        SessionSample s;
        s.t = number(req(e, "t", sp), sp + "/t");
        if (const Json* u = opt(e, "u")) s.u = number(*u, sp + "/u");
        s.frame = integer(req(e, "frame", sp), sp + "/frame", 0, INT64_C(1) << 52);
        if (const Json* st = opt(e, "status")) s.status = word(*st, sp + "/status", kStatuses);
        const Json* pj = opt(e, "pose");
        if (pj && !pj->is_null()) s.pose = pose(*pj, sp + "/pose");
        if ((s.status == "ok") != s.pose.has_value())
          fail(sp + "/pose", s.pose ? "a pose on a sample whose status is not ok"
                                    : "status ok but no pose");
        if (!c.samples.empty() && s.t < c.samples.back().t)
          fail(sp + "/t", "time goes backwards");
        c.samples.push_back(s);
      }
    }
    if (const Json* kp = opt(j, "key_positions")) {
      array(*kp, p + "/key_positions");
      for (std::size_t i = 0; i < kp->size(); ++i) {
        const std::string kpp = p + "/key_positions/" + std::to_string(i);
        const Json& e = (*kp)[i];
        object(e, kpp, {"t", "frame", "pose"});
        SessionKeyPosition k;
        if (const Json* x = opt(e, "t")) k.t = number(*x, kpp + "/t");
        if (const Json* x = opt(e, "frame")) k.frame = integer(*x, kpp + "/frame", 0, INT64_C(1) << 52);
        k.pose = pose(req(e, "pose", kpp), kpp + "/pose");
        c.key_positions.push_back(k);
      }
    }
    return c;
  }

  MotionDefinition motionOf(const Json& j, const std::string& p) const {
    object(j, p, {"name", "capture", "method", "degree", "parametrisation", "control_points",
                  "tolerance", "distance_radius", "samples"});
    MotionDefinition m;
    m.name = string(req(j, "name", p), p + "/name");
    if (m.name.empty()) fail(p + "/name", "empty name");
    m.capture = string(req(j, "capture", p), p + "/capture");
    motion::MotionSpec& s = m.spec;
    s.method = motion::parseMethod(word(req(j, "method", p), p + "/method", kMethods));
    if (const Json* x = opt(j, "degree")) s.degree = int32(*x, p + "/degree", 1, 64);
    if (const Json* x = opt(j, "parametrisation"))
      s.param = motion::parseParametrization(word(*x, p + "/parametrisation", kParams));
    if (const Json* x = opt(j, "control_points"))
      s.fit_controls = static_cast<std::size_t>(int32(*x, p + "/control_points", 0, 1 << 24));
    if (const Json* x = opt(j, "tolerance")) {
      s.fit_tolerance = number(*x, p + "/tolerance");
      if (s.fit_tolerance < 0) fail(p + "/tolerance", "must be >= 0");
    }
    if (const Json* x = opt(j, "distance_radius")) {
      s.distance_radius = number(*x, p + "/distance_radius");
      if (!(s.distance_radius > 0)) fail(p + "/distance_radius", "must be > 0");
    }
    if (const Json* x = opt(j, "samples")) m.samples = int32(*x, p + "/samples", 2, 1 << 24);
    return m;
  }

  ViewSettings viewOf(const Json& j, const std::string& p) const {
    object(j, p, {"white_background", "density_percent", "object_size_percent", "layers",
                  "shown_motions", "selected_pose", "camera"});
    ViewSettings v;
    if (const Json* x = opt(j, "white_background")) v.white_background = boolean(*x, p + "/white_background");
    if (const Json* x = opt(j, "density_percent")) v.density_percent = int32(*x, p + "/density_percent", 1, 100);
    if (const Json* x = opt(j, "object_size_percent")) v.object_size_percent = int32(*x, p + "/object_size_percent", 1, 100);
    if (const Json* l = opt(j, "layers")) {
      const std::string lp = p + "/layers";
      object(*l, lp, {"continuous", "key_positions", "trajectory", "frames", "object", "motions",
                      "skeleton", "plots"});
      auto b = [&](const char* k, bool& out) {
        if (const Json* x = opt(*l, k)) out = boolean(*x, lp + "/" + k);
      };
      b("continuous", v.layers.continuous);
      b("key_positions", v.layers.key_positions);
      b("trajectory", v.layers.trajectory);
      b("frames", v.layers.frames);
      b("object", v.layers.object);
      b("motions", v.layers.motions);
      b("skeleton", v.layers.skeleton);
      b("plots", v.layers.plots);
    }
    if (const Json* x = opt(j, "shown_motions")) {
      array(*x, p + "/shown_motions");
      for (std::size_t i = 0; i < x->size(); ++i)
        v.shown_motions.push_back(string((*x)[i], p + "/shown_motions/" + std::to_string(i)));
    }
    if (const Json* x = opt(j, "selected_pose")) v.selected_pose = int32(*x, p + "/selected_pose", -1, 1 << 30);
    if (const Json* c = opt(j, "camera")) {
      const std::string cp = p + "/camera";
      object(*c, cp, {"target", "distance", "yaw_deg", "pitch_deg", "fov_deg"});
      if (const Json* t = opt(*c, "target")) {
        array(*t, cp + "/target", 3);
        for (int i = 0; i < 3; ++i) v.camera.target[i] = number((*t)[i], cp + "/target/" + std::to_string(i));
      }
      if (const Json* x = opt(*c, "distance")) {
        v.camera.distance = number(*x, cp + "/distance");
        if (!(v.camera.distance > 0)) fail(cp + "/distance", "must be > 0");
      }
      if (const Json* x = opt(*c, "yaw_deg")) v.camera.yaw_deg = number(*x, cp + "/yaw_deg");
      if (const Json* x = opt(*c, "pitch_deg")) v.camera.pitch_deg = number(*x, cp + "/pitch_deg");
      if (const Json* x = opt(*c, "fov_deg")) {
        v.camera.fov_deg = number(*x, cp + "/fov_deg");
        if (!(v.camera.fov_deg > 0 && v.camera.fov_deg < 180)) fail(cp + "/fov_deg", "must be in (0, 180)");
      }
    }
    return v;
  }

 private:
  std::string file_;
};

}  // namespace

const SessionCapture* Session::findCapture(const std::string& name) const {
  for (const auto& c : captures)
    if (c.name == name) return &c;
  return nullptr;
}

void validateSession(const Session& s) {
  auto bad = [](const std::string& m) { throw std::invalid_argument("session: " + m); };
  if (s.schema_version < 1 || s.schema_version > kSessionSchemaVersion)
    bad("unsupported schema version " + std::to_string(s.schema_version));
  if (!s.landmark_file.empty() && !s.landmarks.empty())
    bad("landmarks given both as a file reference and embedded");
  std::set<std::string> names;
  for (const auto& c : s.captures) {
    if (c.name.empty()) bad("a capture without a name");
    if (!names.insert(c.name).second) bad("two captures named '" + c.name + "'");
    if (!kModes.count(c.mode)) bad("capture '" + c.name + "': unknown mode '" + c.mode + "'");
    for (const auto& sm : c.samples) {
      if (!kStatuses.count(sm.status)) bad("capture '" + c.name + "': unknown status '" + sm.status + "'");
      if ((sm.status == "ok") != sm.pose.has_value())
        bad("capture '" + c.name + "': a sample's pose does not match its status");
    }
  }
  std::set<std::string> mnames;
  for (const auto& m : s.motions) {
    if (m.name.empty()) bad("a motion without a name");
    if (!mnames.insert(m.name).second) bad("two motions named '" + m.name + "'");
    if (!names.count(m.capture)) bad("motion '" + m.name + "' refers to unknown capture '" + m.capture + "'");
    if (m.spec.degree < 1) bad("motion '" + m.name + "': degree must be >= 1");
    if (m.samples < 2) bad("motion '" + m.name + "': samples must be >= 2");
    if (!(m.spec.distance_radius > 0)) bad("motion '" + m.name + "': distance_radius must be > 0");
    if (!(m.spec.fit_tolerance >= 0)) bad("motion '" + m.name + "': tolerance must be >= 0");
    if (m.spec.fit_controls > (1u << 24)) bad("motion '" + m.name + "': control_points must be <= 2^24");
  }
  for (const auto& n : s.view.shown_motions)
    if (!mnames.count(n)) bad("view shows unknown motion '" + n + "'");
  if (s.view.density_percent < 1 || s.view.density_percent > 100) bad("density_percent not in 1..100");
  if (s.view.object_size_percent < 1 || s.view.object_size_percent > 100)
    bad("object_size_percent not in 1..100");
  if (const auto& m = s.mechanism) {
    if (!names.count(m->capture)) bad("the mechanism refers to unknown capture '" + m->capture + "'");
    if (m->kind != "planar-four-bar" && m->kind != "spherical-four-bar")
      bad("mechanism: unknown kind '" + m->kind + "'");
    if (m->picked < 0) bad("mechanism: picked must be >= 0");
    if (!(m->phase >= 0 && m->phase <= 1)) bad("mechanism: phase not in [0, 1]");
  }
}

void writeSession(std::ostream& out, const Session& s, bool pretty) {
  validateSession(s);
  writeJson(out, s, pretty);
}

std::string formatSession(const Session& s, bool pretty) {
  std::ostringstream out;
  writeSession(out, s, pretty);
  return std::move(out).str();
}

void writeSession(const std::filesystem::path& path, const Session& s, bool pretty) {
  validateSession(s);  // before the target is locked or a temporary made
  AtomicFile f(path);
  writeJson(f.stream(), s, pretty);  // streamed into the temporary (issue 19 defect 8)
  f.commit();
}

Session parseSession(const std::string& text, const std::string& file) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& e) {
    // e.byte is the 1-based byte offset of the error: count the lines before it.
    const std::size_t upto = std::min<std::size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    const std::size_t line = 1 + static_cast<std::size_t>(
                                     std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(upto), '\n'));
    throw ParseError(file, line, "", std::string("JSON syntax error: ") + e.what());
  } catch (const Json::exception& e) {  // e.g. out_of_range 406, a number too large for a double
    throw ParseError(file, 0, "", std::string("JSON error: ") + e.what());
  }
  const Reader r(file);
  Session s = r.session(j);
  try {
    validateSession(s);
  } catch (const std::invalid_argument& e) {
    // cross-reference problems: name the section
    throw ParseError(file, 0, "/", e.what());
  }
  return s;
}

Session readSession(const std::filesystem::path& path) {
  return parseSession(readFile(path.string()), path.string());
}

bool looksLikeSession(const std::string& head) {
  const std::string_view h = trim(head);
  if (h.empty() || h.front() != '{') return false;
  const auto k = h.find("\"schema\"");
  if (k == std::string_view::npos) return false;
  return h.find(std::string("\"") + kSessionSchema + "\"", k) != std::string_view::npos;
}

}  // namespace dqm::io
