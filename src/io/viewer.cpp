// dqmotion io: the viewer's JSON block and page (see viewer.hpp).
#include "dqm/io/viewer.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <map>
#include <stdexcept>

#include "dqm/capture/body_parts.hpp"
#include "dqm/geometry/dual_quaternion.hpp"
#include "dqm/io/number_format.hpp"

namespace dqm::io {

namespace {

/// A JSON string; '<', '>' and '&' as \u escapes so the text can sit inside <script>.
void str(std::string& o, const std::string& s) {
  static const char* hex = "0123456789abcdef";
  o += '"';
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\r': o += "\\r"; break;
      case '\t': o += "\\t"; break;
      default:
        if (c < 0x20 || c == '<' || c == '>' || c == '&') {
          o += "\\u00";
          o += hex[c >> 4];
          o += hex[c & 15];
        } else {
          o += ch;
        }
    }
  }
  o += '"';
}

void num(std::string& o, double v) { o += std::isfinite(v) ? formatDouble(v) : "null"; }

/// [a,b,...]: a JSON array of numbers (non-finite as null).
void nums(std::string& o, std::initializer_list<double> vs) {
  o += '[';
  bool first = true;
  for (double v : vs) {
    if (!first) o += ',';
    first = false;
    num(o, v);
  }
  o += ']';
}

void vec(std::string& o, const Vec3& v) { nums(o, {v.x(), v.y(), v.z()}); }

template <class T, class F>
void list(std::string& o, const std::vector<T>& xs, F each) {
  o += '[';
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (i) o += ',';
    each(xs[i]);
  }
  o += ']';
}

bool contains(const std::string& s, const char* w) { return s.find(w) != std::string::npos; }

std::string frameWord(capture::PoseFrame f) { return std::string(capture::toString(f)); }

void track(std::string& o, const TrackSet& set, const PoseTrack& t) {
  o += "{\"name\":";
  str(o, t.name);
  o += ",\"part\":";
  str(o, t.partSlug());
  o += ",\"kind\":";
  str(o, std::string(capture::toString(t.kind)));
  o += ",\"space\":";
  str(o, std::string(capture::toString(t.space)));
  o += ",\"what\":";
  str(o, t.what);
  o += t.key_positions ? ",\"key_positions\":true" : ",\"key_positions\":false";
  o += t.motion ? ",\"motion\":true" : ",\"motion\":false";
  const auto c = viewerColor(t);
  o += ",\"color\":[" + std::to_string(c[0]) + "," + std::to_string(c[1]) + "," +
       std::to_string(c[2]) + "]";
  o += ",\"length\":";
  const double len = limbLength(set, t);
  if (len > 0)
    num(o, len);
  else
    o += "null";
  o += ",\"t\":";
  if (timesKnown(t))
    list(o, t.t, [&](double v) { num(o, v); });
  else
    o += "null";
  if (t.u.size() == t.poses.size() && !t.u.empty()) {
    o += ",\"u\":";
    list(o, t.u, [&](double v) { num(o, v); });
  }
  // Each pose once through rigidFromDualQuat (math (2.8) for d; eqn 2.13 / QQ* for R): a pose
  // that is degenerate (|Q| ~ 0) is shown as a gap.
  std::vector<std::optional<RigidTransform>> rigid(t.poses.size());
  for (std::size_t i = 0; i < t.poses.size(); ++i) {
    if (!t.poses[i] || !t.poses[i]->finite()) continue;
    try {
      rigid[i] = rigidFromDualQuat(*t.poses[i]);
    } catch (const DegeneratePose&) {
    }
  }
  o += ",\"poses\":";
  list(o, t.poses, [&](const std::optional<DualQuaternion>& q) {
    if (!q) {
      o += "null";
      return;
    }
    const auto& d = *q;  // Q1..Q4, Q0_1..Q0_4 (scalar last, design §3)
    nums(o, {d[0], d[1], d[2], d[3], d[4], d[5], d[6], d[7]});
  });
  o += ",\"p\":";
  list(o, rigid, [&](const std::optional<RigidTransform>& r) {
    if (r)
      vec(o, r->d);
    else
      o += "null";
  });
  o += ",\"r\":";
  list(o, rigid, [&](const std::optional<RigidTransform>& r) {
    if (!r) {
      o += "null";
      return;
    }
    const Quaternion q = quatFromMatrix(r->R).normalized();  // x, y, z, w (design §3)
    nums(o, {q.x, q.y, q.z, q.w});
  });
  o += '}';
}

}  // namespace

bool timesKnown(const PoseTrack& t) {
  if (t.t.size() != t.poses.size() || t.t.empty()) return false;
  if (t.fps > 0) return true;
  // a session holds a time for every sample: sessionFromTracks writes the row number where the
  // track had no times and no rate (io/convert.cpp); such "times" 0, 1, 2, ... are not seconds
  for (std::size_t k = 0; k < t.t.size(); ++k)
    if (t.t[k] != static_cast<double>(k) || (k < t.frame.size() && t.frame[k] != static_cast<std::int64_t>(k)))
      return true;
  return false;
}

std::vector<std::string> viewerProblems(const std::vector<ViewerInput>& inputs) {
  std::vector<std::string> out;
  std::map<capture::PoseFrame, std::vector<std::string>> by;
  for (const auto& in : inputs) by[in.set.frame].push_back(in.name);
  if (by.size() < 2) return out;
  std::string s = "the inputs are in different frames and units, so their positions cannot be compared "
                  "in one view:";
  bool first = true;
  for (const auto& [f, names] : by) {
    s += first ? " " : "; ";
    first = false;
    std::string n;
    for (const auto& x : names) n += (n.empty() ? "" : ", ") + x;
    s += n + " in frame " + (f == capture::PoseFrame::kCamera ? "C (m)" : "W (px)");
  }
  s += ". Capture them in one frame (--frame pixels or --frame camera) to compare them.";
  out.push_back(s);
  return out;
}

std::array<int, 3> viewerColor(const PoseTrack& t) {
  const std::string w = t.what + " " + t.name;
  if (t.motion) {  // docs/seed_app.md "Motion colors"
    if (contains(w, "screw")) return {102, 102, 0};
    if (contains(w, "bezier") || contains(w, "Bézier")) return {255, 0, 0};
    if (contains(w, "interpolate") || contains(w, "interpolation")) {
      if (contains(w, "centripetal")) return {230, 150, 60};
      if (contains(w, "chord")) return {200, 110, 20};
      return {153, 76, 0};
    }
    if (contains(w, "fit")) return {160, 0, 200};
    if (contains(w, "bspline") || contains(w, "B-spline")) return {0, 160, 0};
    return {0, 0, 255};
  }
  if (const auto part = t.part ? t.part : partFromText(t.name)) {
    const capture::Rgb c = capture::color(*part);
    return {c.r, c.g, c.b};
  }
  return {0, 0, 255};  // seed: continuous motion blue
}

double limbLength(const TrackSet& set, const PoseTrack& t) {
  if (t.kind != capture::PartKind::kLimb || !set.body_landmarks) return 0;
  const auto part = t.part ? t.part : partFromText(t.name);
  if (!part || part->kind != capture::PartKind::kLimb) return 0;
  const capture::LimbInfo& li = capture::info(part->limb());
  std::vector<double> lengths;
  for (const auto& frame : set.body_landmarks->points) {
    const auto& a0 = frame[static_cast<std::size_t>(li.parent[0])];
    const auto& a1 = frame[static_cast<std::size_t>(li.parent[1])];
    const auto& b0 = frame[static_cast<std::size_t>(li.child[0])];
    const auto& b1 = frame[static_cast<std::size_t>(li.child[1])];
    if (!a0 || !a1 || !b0 || !b1) continue;
    // design §3: a limb end is the midpoint of its landmark pair (the spine's), else the landmark
    const Vec3 a = 0.5 * (*a0 + *a1), b = 0.5 * (*b0 + *b1);
    const double l = (b - a).norm();
    if (std::isfinite(l)) lengths.push_back(l);
  }
  if (lengths.empty()) return 0;
  const auto mid = lengths.begin() + static_cast<std::ptrdiff_t>(lengths.size() / 2);
  std::nth_element(lengths.begin(), mid, lengths.end());
  return *mid;
}

std::string viewerJson(const std::vector<ViewerInput>& inputs, const std::string& title) {
  std::string o;
  o += "{\"schema\":\"dqmotion-viewer\",\"version\":1,\"title\":";
  str(o, title);
  const auto problems = viewerProblems(inputs);
  const bool mixed = !problems.empty();
  const capture::PoseFrame f0 = inputs.empty() ? capture::PoseFrame::kPixels : inputs.front().set.frame;
  o += ",\"frame\":";
  str(o, mixed ? "mixed" : frameWord(f0));
  o += ",\"unit\":";
  str(o, mixed ? "mixed" : std::string(capture::unitOf(f0)));
  o += ",\"problems\":";
  list(o, problems, [&](const std::string& s) { str(o, s); });
  o += ",\"inputs\":";
  list(o, inputs, [&](const ViewerInput& in) {
    const TrackSet& s = in.set;
    o += "{\"name\":";
    str(o, in.name);
    o += ",\"source\":";
    str(o, s.source);
    o += ",\"frame\":";
    str(o, frameWord(s.frame));
    o += ",\"unit\":";
    str(o, std::string(s.unit()));
    o += ",\"width\":" + std::to_string(s.width) + ",\"height\":" + std::to_string(s.height);
    o += ",\"notes\":";
    list(o, s.notes, [&](const std::string& n) { str(o, n); });
    o += ",\"tracks\":";
    list(o, s.tracks, [&](const PoseTrack& t) { track(o, s, t); });
    o += ",\"skeleton\":";
    if (s.body_landmarks && !s.body_landmarks->points.empty()) {
      const LandmarkTable& b = *s.body_landmarks;
      o += "{\"t\":";
      list(o, b.t, [&](double v) { num(o, v); });
      o += ",\"points\":[";
      for (std::size_t k = 0; k < b.points.size(); ++k) {
        if (k) o += ',';
        o += '[';
        for (std::size_t i = 0; i < b.points[k].size(); ++i) {
          if (i) o += ',';
          if (b.points[k][i])
            vec(o, *b.points[k][i]);
          else
            o += "null";
        }
        o += ']';
      }
      o += "]}";
    } else {
      o += "null";
    }
    o += '}';
  });
  o += '}';
  return o;
}

std::string base64(const std::string& bytes) {  // RFC 4648 §4
  static const char* a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string o;
  o.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned>(static_cast<unsigned char>(bytes[i])) << 16 |
                       static_cast<unsigned>(static_cast<unsigned char>(bytes[i + 1])) << 8 |
                       static_cast<unsigned>(static_cast<unsigned char>(bytes[i + 2]));
    o += a[v >> 18 & 63];
    o += a[v >> 12 & 63];
    o += a[v >> 6 & 63];
    o += a[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned>(static_cast<unsigned char>(bytes[i])) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned>(static_cast<unsigned char>(bytes[i + 1])) << 8;
    o += a[v >> 18 & 63];
    o += a[v >> 12 & 63];
    o += i + 1 < bytes.size() ? a[v >> 6 & 63] : '=';
    o += '=';
  }
  return o;
}

namespace {
std::string htmlEscape(const std::string& s) {
  std::string o;
  for (const char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

void replaceOnce(std::string& page, const std::string& marker, const std::string& with) {
  const auto p = page.find(marker);
  if (p == std::string::npos || page.find(marker, p + marker.size()) != std::string::npos)
    throw std::invalid_argument("viewer template: the marker " + marker + " must occur exactly once");
  page.replace(p, marker.size(), with);
}

bool holdsScriptEnd(const std::string& s) {
  std::string l(s);
  std::transform(l.begin(), l.end(), l.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return l.find("</script") != std::string::npos || l.find("<!--") != std::string::npos;
}
}  // namespace

std::string viewerPage(const ViewerAssets& a, const std::string& json, const std::string& title) {
  if (holdsScriptEnd(a.script))
    throw std::invalid_argument("viewer script holds \"</script\" or \"<!--\": it cannot be inlined");
  if (holdsScriptEnd(json))
    throw std::invalid_argument("viewer data holds \"</script\" or \"<!--\": it cannot be inlined");
  std::string page = a.page;
  // The import map (data: URLs) lets both modules load from file:// with no request.
  std::string map = "{\"imports\":{\"three\":\"data:text/javascript;base64," + base64(a.three) +
                    "\",\"three/addons/OrbitControls.js\":\"data:text/javascript;base64," +
                    base64(a.orbit_controls) + "\"}}";
  // the script first (it must hold no other marker), the data last (the largest text)
  replaceOnce(page, kViewerScriptMarker, a.script);
  replaceOnce(page, kViewerImportMapMarker, map);
  replaceOnce(page, kViewerTitleMarker, htmlEscape(title));
  replaceOnce(page, kViewerDataMarker, json);
  return page;
}

}  // namespace dqm::io
