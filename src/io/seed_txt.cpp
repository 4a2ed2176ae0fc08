// dqmotion io: the seed app's .txt import/export. Format and conversions: seed_txt.hpp.
#include "dqm/io/seed_txt.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "dqm/io/atomic_file.hpp"
#include "dqm/io/error.hpp"
#include "dqm/io/number_format.hpp"
#include "dqm/io/pose_values.hpp"
#include "dqm/io/text.hpp"

namespace dqm::io {

namespace {

const char* const kKeySuffix = "-key positions";

// Half turns about x and y (design §3 image frame -> W; seed frame -> design §3 hand frame).
const Quaternion kRx{1, 0, 0, 0};
const Quaternion kRy{0, 1, 0, 0};

std::string lower(std::string_view s) {
  std::string o(s);
  for (auto& c : o) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return o;
}

/// Shortest rotation taking unit vector a to unit vector b (axis unit(a x b), angle
/// atan2(|a x b|, a.b): math (4.6) as design §3 states it); antiparallel -> half turn about z.
Quaternion minimalRotation(const Vec3& a, const Vec3& b) {
  const Vec3 c = a.cross(b);
  const double s = c.norm(), cth = a.dot(b);
  if (s < 1e-15) {
    if (cth > 0) return Quaternion::identity();
    return {0, 0, 1, 0};  // design §3: antiparallel -> theta = pi about z
  }
  return quatFromAxisAngle(c / s, std::atan2(s, cth));
}

/// Normalised image coordinates -> W (design §3).
Vec3 toW(const Vec3& n, int w, int h) { return {(n.x() - 0.5) * w, (0.5 - n.y()) * h, -n.z() * w}; }
/// W -> normalised image coordinates (inverse of toW).
Vec3 fromW(const Vec3& p, int w, int h) { return {p.x() / w + 0.5, 0.5 - p.y() / h, -p.z() / w}; }

struct Line {
  std::size_t number = 0;
  std::array<double, 4> r{};
  Vec3 d = Vec3::Zero();
};

struct RawPart {
  std::string name;
  std::size_t name_line = 0;
  std::vector<Line> lines;
};

Line parsePoseLine(std::string_view s, std::size_t ln, const std::string& file) {
  s = trim(s);
  std::vector<std::string_view> groups;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    const std::size_t b = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    if (i > b) groups.push_back(s.substr(b, i - b));
  }
  if (groups.size() != 2)
    throw ParseError(file, ln, groups.empty() ? "r0" : (groups.size() < 2 ? "dx" : "dz"),
                     "expected 'r0,r1,r2,r3 dx,dy,dz' (two groups separated by one space), found " +
                         std::to_string(groups.size()) + " group(s)");
  Line out;
  out.number = ln;
  const auto q = split(groups[0], ',');
  const auto d = split(groups[1], ',');
  if (q.size() != 4)
    throw ParseError(file, ln, q.size() < 4 ? "r" + std::to_string(q.size()) : "r3",
                     "expected 4 comma-separated quaternion numbers, found " +
                         std::to_string(q.size()));
  if (d.size() != 3) {
    static const char* names[] = {"dx", "dy", "dz"};
    throw ParseError(file, ln, d.size() < 3 ? names[d.size()] : "dz",
                     "expected 3 comma-separated translation numbers, found " +
                         std::to_string(d.size()));
  }
  for (int k = 0; k < 4; ++k) {
    const auto v = parseFinite(q[k]);
    if (!v)
      throw ParseError(file, ln, "r" + std::to_string(k),
                       "not a finite number: '" + excerpt(q[k]) + "'");
    out.r[k] = *v;
  }
  static const char* dn[] = {"dx", "dy", "dz"};
  for (int k = 0; k < 3; ++k) {
    const auto v = parseFinite(d[k]);
    if (!v) throw ParseError(file, ln, dn[k], "not a finite number: '" + excerpt(d[k]) + "'");
    out.d[k] = *v;
  }
  // A quaternion is homogeneous (pose_values.hpp): scale by max|r_k| before squaring, so that
  // (1e200, 0, 0, 1e200) is a rotation and only an exact zero is degenerate.
  double m = 0;
  for (double v : out.r) m = std::max(m, std::abs(v));
  if (m == 0) throw ParseError(file, ln, "r0", "zero quaternion (degenerate pose)");
  if (m < 0x1p-40 || m > 0x1p40)
    for (double& v : out.r) v = std::ldexp(v, -(std::ilogb(m) + 1));
  return out;
}

bool isPlanarLine(const Line& l) { return l.r[0] == 0 && l.r[1] == 0 && l.d.z() == 0; }

std::string sizeText(const SeedOptions& o) {
  return std::to_string(o.width) + "x" + std::to_string(o.height);
}

void checkSize(const SeedOptions& o) {
  if (o.width <= 0 || o.height <= 0)
    throw std::invalid_argument("seed .txt: image size must be positive, got " + sizeText(o));
}

std::string fmt(double v) { return formatDouble(v); }

std::string poseLine(const std::array<double, 4>& r, const Vec3& d) {
  return fmt(r[0]) + "," + fmt(r[1]) + "," + fmt(r[2]) + "," + fmt(r[3]) + " " + fmt(d.x()) + "," +
         fmt(d.y()) + "," + fmt(d.z());
}

struct Decomposed {
  Quaternion q;  // unit
  Vec3 p;        // W
};
Decomposed decompose(const DualQuaternion& pose) {
  const DualQuaternion dq = safePose(pose, "seed .txt export");  // no NaN, no zero Q written
  const RigidTransform T = rigidFromDualQuat(dq);  // throws DegeneratePose
  return {dq.real.normalized(), T.d};
}

}  // namespace

std::string seedHeader(SeedKind k) {
  switch (k) {
    case SeedKind::kContinuousMotion: return "continuous motion";
    case SeedKind::kKeyPositionCapture: return "key position capture";
    case SeedKind::kJointMotion: return "joint motion";
    case SeedKind::kLimbMotion: return "limb motion";
  }
  return "continuous motion";
}

const std::vector<std::string>& seedJointNames() {
  static const std::vector<std::string> n = {
      "head",      "right shoulder", "right elbow", "right wrist", "left shoulder",
      "left elbow", "left wrist",    "right hip",   "right knee",  "right ankle",
      "left hip",  "left knee",      "left ankle"};
  return n;
}
const std::vector<std::string>& seedLimbNames() {
  static const std::vector<std::string> n = {
      "spine",          "right upper arm", "right lower arm", "left upper arm", "left lower arm",
      "right upper leg", "right lower leg", "left upper leg", "left lower leg"};
  return n;
}

namespace {
std::optional<std::pair<SeedKind, bool>> parseHeader(std::string_view line) {
  std::string h(trim(line));
  bool key = false;
  if (h.size() > std::string(kKeySuffix).size() &&
      h.compare(h.size() - std::string(kKeySuffix).size(), std::string::npos, kKeySuffix) == 0) {
    key = true;
    h = std::string(trim(h.substr(0, h.size() - std::string(kKeySuffix).size())));
  }
  for (SeedKind k : {SeedKind::kContinuousMotion, SeedKind::kKeyPositionCapture,
                     SeedKind::kJointMotion, SeedKind::kLimbMotion})
    if (h == seedHeader(k)) return std::make_pair(k, key || k == SeedKind::kKeyPositionCapture);
  return std::nullopt;
}
}  // namespace

bool looksLikeSeedTxt(const std::string& head) {
  const auto nl = head.find('\n');
  return parseHeader(head.substr(0, nl)).has_value();
}

namespace {

/// The lines after the header as body parts: one "right hand" for a hand file; else a name line
/// (a joint or limb of `names`) before each part's pose lines. Every part has one pose per frame.
std::vector<RawPart> readParts(const std::vector<std::string_view>& lines, const std::string& file,
                               const SeedFile& out, bool hand) {
  const auto& names = out.kind == SeedKind::kJointMotion ? seedJointNames() : seedLimbNames();
  std::vector<RawPart> parts;
  if (hand) parts.push_back({"right hand", 1, {}});
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::string_view s = trim(lines[i]);
    if (s.empty()) continue;
    const std::size_t ln = i + 1;
    if (!hand && s.find(',') == std::string_view::npos) {
      const std::string n = lower(s);
      if (std::find(names.begin(), names.end(), n) == names.end())
        throw ParseError(file, ln, "name",
                         "unknown " + std::string(out.kind == SeedKind::kJointMotion ? "joint" : "limb") +
                             " name '" + std::string(s) + "'");
      for (const auto& p : parts)
        if (p.name == n) throw ParseError(file, ln, "name", "body part '" + n + "' appears twice");
      if (!parts.empty() && parts.back().lines.empty())
        throw ParseError(file, parts.back().name_line, "name",
                         "body part '" + parts.back().name + "' has no pose lines");
      parts.push_back({n, ln, {}});
      continue;
    }
    if (parts.empty())
      throw ParseError(file, ln, "name", "pose line before the first body-part name line");
    parts.back().lines.push_back(parsePoseLine(s, ln, file));
  }
  if (parts.empty())
    throw ParseError(file, lines.size() + 1, "name", "no body part in a joint/limb file (truncated)");
  if (parts.back().lines.empty())
    throw ParseError(file, hand ? lines.size() + 1 : parts.back().name_line, hand ? "r0" : "name",
                     hand ? "no pose lines (truncated file)"
                          : "body part '" + parts.back().name + "' has no pose lines (truncated)");
  for (const auto& p : parts)
    if (p.lines.size() != parts.front().lines.size())
      throw ParseError(file, p.name_line, "frames",
                       "body part '" + p.name + "' has " + std::to_string(p.lines.size()) +
                           " poses, '" + parts.front().name + "' has " +
                           std::to_string(parts.front().lines.size()) +
                           " (every part must have one pose per frame)");
  return parts;
}

/// Planar or spatial: as asked, or recognised from the lines (the file does not record it).
void chooseMode(const std::vector<RawPart>& parts, const std::string& file, const SeedOptions& opt, SeedFile& out) {
  bool allPlanar = true;
  for (const auto& p : parts)
    for (const auto& l : p.lines) {
      const bool planarLine = out.kind == SeedKind::kJointMotion ? l.d.z() == 0 : isPlanarLine(l);
      allPlanar = allPlanar && planarLine;
    }
  if (opt.mode == SeedMode::kAuto) {
    out.mode = allPlanar ? SeedMode::kPlanar : SeedMode::kSpatial;
    out.assumptions.push_back(
        std::string("the seed file does not record planar/spatial: recognised as ") +
        (allPlanar ? "planar (every quaternion is (0,0,s,c) and every z is 0)"
                   : "spatial (some quaternion or z is out of the image plane)"));
    return;
  }
  out.mode = opt.mode;
  out.assumptions.push_back(std::string("mode ") + (opt.mode == SeedMode::kPlanar ? "planar" : "spatial") +
                            " as requested");
  if (opt.mode == SeedMode::kPlanar && out.kind != SeedKind::kJointMotion)
    for (const auto& p : parts)
      for (const auto& l : p.lines)
        if (l.r[0] != 0 || l.r[1] != 0)
          throw ParseError(file, l.number, l.r[0] != 0 ? "r0" : "r1",
                           "not a planar quaternion (0,0,s,c) but planar mode was requested");
}

/// One pose line of a `kind` file as a pose in W (w x h pixels): the seed app's conventions undone
/// (docs/seed_app.md, design §3). `jointRotations` counts joint lines with a rotation (ignored).
DualQuaternion poseInW(const Line& l, SeedKind kind, bool planar, int w, int h, const std::string& file,
                       std::size_t& jointRotations) {
  Quaternion q;
  Vec3 p;
  switch (kind) {
    case SeedKind::kContinuousMotion:
    case SeedKind::kKeyPositionCapture: {
      p = toW(-l.d, w, h);  // the app wrote -d (eqn 2.6 as printed)
      if (planar) {
        p.z() = 0;
        const double th = 2 * std::atan2(l.r[2], l.r[3]);
        const double thW = std::atan2(w * std::sin(th), h * std::cos(th));
        q = {0, 0, std::sin(thW / 2), std::cos(thW / 2)};
      } else {
        const Quaternion qs = Quaternion{l.r[1], l.r[2], l.r[3], l.r[0]}.normalized();
        q = (kRx * qs * kRy).normalized();
      }
      break;
    }
    case SeedKind::kJointMotion: {
      if (l.r[0] != 0 || l.r[1] != 0 || l.r[2] != 0 || l.r[3] != 1) ++jointRotations;
      q = Quaternion::identity();
      // joints: [x, y, -z] written directly (not negated, z already flipped)
      p = {(l.d.x() - 0.5) * w, (0.5 - l.d.y()) * h, planar ? 0.0 : l.d.z() * w};
      break;
    }
    case SeedKind::kLimbMotion: {
      p = toW(-l.d, w, h);
      const Quaternion qs = Quaternion{l.r[0], l.r[1], l.r[2], l.r[3]}.normalized();
      const Vec3 vImg = rotate(qs, Vec3(0, 1, 0));
      Vec3 vW(vImg.x() * w, -vImg.y() * h, -vImg.z() * w);
      if (planar) {
        p.z() = 0;
        vW.z() = 0;
      }
      if (vW.norm() < 1e-12)
        throw ParseError(file, l.number, "r0", "limb direction along the image z axis in planar mode");
      q = minimalRotation(Vec3(0, -1, 0), vW.normalized());
      break;
    }
  }
  return dualQuatFromRotationTranslation(q, p);
}

}  // namespace

SeedFile parseSeedTxt(const std::string& text, const std::string& file, const SeedOptions& opt) {
  if (opt.width <= 0 || opt.height <= 0)
    throw std::invalid_argument("seed .txt: image size must be positive, got " + sizeText(opt));
  std::vector<std::string_view> lines = split(text, '\n');
  if (!lines.empty() && lines.back().empty()) lines.pop_back();
  SeedFile out;
  if (lines.empty() || trim(lines[0]).empty())
    throw ParseError(file, 1, "header", "empty file: expected a seed header line");
  const auto hdr = parseHeader(lines[0]);
  if (!hdr)
    throw ParseError(file, 1, "header",
                     "unknown header '" + std::string(trim(lines[0])) +
                         "' (expected continuous motion, key position capture, joint motion or "
                         "limb motion, optionally + '-key positions')");
  out.kind = hdr->first;
  out.key_positions = hdr->second;
  const bool hand = out.kind == SeedKind::kContinuousMotion || out.kind == SeedKind::kKeyPositionCapture;
  const std::vector<RawPart> parts = readParts(lines, file, out, hand);
  chooseMode(parts, file, opt, out);
  out.assumptions.push_back("image size " + sizeText(opt) +
                            " px assumed (the seed file does not record it; the seed app's video "
                            "was 640x480); positions converted from normalised image units into W");
  double qmin = 1e300, qmax = 0;
  std::size_t jointRotations = 0;
  for (const auto& rp : parts) {
    SeedPart sp;
    sp.name = rp.name;
    for (const auto& l : rp.lines) {
      const double qn = std::sqrt(l.r[0] * l.r[0] + l.r[1] * l.r[1] + l.r[2] * l.r[2] + l.r[3] * l.r[3]);
      qmin = std::min(qmin, qn);
      qmax = std::max(qmax, qn);
      sp.poses.push_back(poseInW(l, out.kind, out.mode == SeedMode::kPlanar, opt.width, opt.height, file,
                                 jointRotations));
    }
    alignSigns(sp.poses);
    out.parts.push_back(std::move(sp));
  }
  // what the conversion assumed, said once per file
  const bool planar = out.mode == SeedMode::kPlanar;
  if (hand) {
    out.assumptions.push_back("the seed records the right hand only: poses named 'right hand'");
    if (planar)
      out.assumptions.push_back(
          "planar hand angles rescaled from normalised image units to pixels (aspect " +
          sizeText(opt) + ")");
    else
      out.assumptions.push_back(
          "spatial hand quaternions read scalar-first (w,x,y,z), normalised, and turned from the "
          "app's hand frame into design §3's (Q_W = Rx(pi) Q Ry(pi)); the app stored hand positions as "
          "unit vectors, so absolute hand positions are not recoverable and are taken as "
          "normalised image coordinates, as the app's own importer did");
  }
  if (hand || out.kind == SeedKind::kLimbMotion)
    out.assumptions.push_back("translations negated back (the app wrote -d: eqn 2.6 as printed)");
  if (out.kind == SeedKind::kLimbMotion)
    out.assumptions.push_back(
        "limb rotations recomputed from the limb direction rescaled to pixels (V_init = (0,-1,0), "
        "design §3)");
  if (out.kind == SeedKind::kJointMotion)
    out.assumptions.push_back("joint positions read as written (the app did not negate them)");
  if (jointRotations)
    out.assumptions.push_back(std::to_string(jointRotations) +
                              " joint line(s) had a rotation other than 0,0,0,1: ignored (joints "
                              "are points)");
  if (qmax - qmin > 1e-6 || std::abs(qmax - 1) > 1e-6)
    out.assumptions.push_back("quaternions were not unit (|q| from " + formatDouble(qmin) + " to " +
                              formatDouble(qmax) + "): normalised");
  if (out.key_positions) out.assumptions.push_back("the file holds key positions");
  return out;
}

SeedFile readSeedTxt(const std::filesystem::path& path, const SeedOptions& options) {
  return parseSeedTxt(readFile(path.string()), path.string(), options);
}

std::string formatSeedTxt(const SeedFile& f, const SeedOptions& opt) {
  checkSize(opt);
  const int w = opt.width, h = opt.height;
  if (f.mode == SeedMode::kAuto)
    throw std::invalid_argument("seed .txt export: say planar or spatial (mode Auto)");
  const bool planar = f.mode == SeedMode::kPlanar;
  const bool hand = f.kind == SeedKind::kContinuousMotion || f.kind == SeedKind::kKeyPositionCapture;
  if (f.parts.empty()) throw std::invalid_argument("seed .txt export: nothing to write");
  if (hand && f.parts.size() != 1)
    throw std::invalid_argument("seed .txt export: a hand file holds exactly one part");
  const auto& names = f.kind == SeedKind::kJointMotion ? seedJointNames() : seedLimbNames();
  std::ostringstream o;
  o << seedHeader(f.kind);
  if (f.key_positions) o << kKeySuffix;  // saveKey: alias + "-key positions"
  o << "\n";
  for (const auto& part : f.parts) {
    if (part.poses.empty())
      throw std::invalid_argument("seed .txt export: part '" + part.name + "' has no poses");
    if (!hand) {
      if (part.poses.size() != f.parts.front().poses.size())
        throw std::invalid_argument("seed .txt export: every part needs the same number of poses");
      const std::string n = lower(part.name);
      if (std::find(names.begin(), names.end(), n) == names.end())
        throw std::invalid_argument("seed .txt export: '" + part.name + "' is not a seed " +
                                    (f.kind == SeedKind::kJointMotion ? "joint" : "limb") + " name");
      o << n << "\n";
    }
    for (std::size_t i = 0; i < part.poses.size(); ++i) {
      const Decomposed D = decompose(part.poses[i]);
      const Quaternion& q = D.q;
      std::array<double, 4> r{};
      Vec3 d = Vec3::Zero();
      auto notPlanar = [&](const char* what) {
        return std::invalid_argument("seed .txt export: pose " + std::to_string(i) + " of '" +
                                     part.name + "' " + what + " (planar export)");
      };
      switch (f.kind) {
        case SeedKind::kContinuousMotion:
        case SeedKind::kKeyPositionCapture: {
          d = -fromW(D.p, w, h);
          if (planar) {
            if (std::abs(q.x) > 1e-9 || std::abs(q.y) > 1e-9) throw notPlanar("rotates out of the image plane");
            if (std::abs(D.p.z()) > 1e-6) throw notPlanar("has z != 0");
            d.z() = 0;
            const double thW = 2 * std::atan2(q.z, q.w);
            const double th = std::atan2(std::sin(thW) / w, std::cos(thW) / h);
            r = {0, 0, std::sin(th / 2), std::cos(th / 2)};
          } else {
            const Quaternion qs = kRx.conjugate() * q * kRy.conjugate();
            r = {qs.w, qs.x, qs.y, qs.z};  // scalar-first, as the app wrote it
          }
          break;
        }
        case SeedKind::kJointMotion: {
          const Vec3 n = fromW(D.p, w, h);
          if (planar && std::abs(D.p.z()) > 1e-6) throw notPlanar("has z != 0");
          r = {0, 0, 0, 1};
          d = {n.x(), n.y(), planar ? 0.0 : -n.z()};
          break;
        }
        case SeedKind::kLimbMotion: {
          d = -fromW(D.p, w, h);
          const Vec3 vW = rotate(q, Vec3(0, -1, 0));
          Vec3 vImg(vW.x() / w, -vW.y() / h, -vW.z() / w);
          if (planar) {
            if (std::abs(D.p.z()) > 1e-6 || std::abs(vW.z()) > 1e-9)
              throw notPlanar("leaves the image plane");
            d.z() = 0;
            vImg.z() = 0;
          }
          const Quaternion qs = minimalRotation(Vec3(0, 1, 0), vImg.normalized());
          r = {qs.x, qs.y, qs.z, qs.w};
          if (planar) r[0] = r[1] = 0;
          break;
        }
      }
      o << poseLine(r, d) << "\n";
    }
  }
  return o.str();
}

void writeSeedTxt(const std::filesystem::path& path, const SeedFile& file,
                  const SeedOptions& options) {
  writeFileAtomically(path, formatSeedTxt(file, options));
}

}  // namespace dqm::io
