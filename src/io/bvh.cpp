// dqmotion io: BVH writer, reader and forward kinematics; the body skeleton from landmarks.
// Conventions, skeleton and rotation rules: bvh.hpp.
#include "dqm/io/bvh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

#include "dqm/io/atomic_file.hpp"
#include "dqm/io/error.hpp"
#include "dqm/io/number_format.hpp"
#include "dqm/io/text.hpp"

namespace dqm::io {

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

bool isRotation(const std::string& c) {
  return c == "Xrotation" || c == "Yrotation" || c == "Zrotation";
}
bool isPosition(const std::string& c) {
  return c == "Xposition" || c == "Yposition" || c == "Zposition";
}

Mat3 axisRotation(char axis, double degrees) {
  const double r = degrees / kDeg, c = std::cos(r), s = std::sin(r);
  Mat3 m = Mat3::Identity();
  switch (axis) {
    case 'X':
      m << 1, 0, 0, 0, c, -s, 0, s, c;
      break;
    case 'Y':
      m << c, 0, s, 0, 1, 0, -s, 0, c;
      break;
    default:
      m << c, -s, 0, s, c, 0, 0, 0, 1;
      break;
  }
  return m;
}

bool badName(const std::string& n) {
  return n.empty() || n.find_first_of(" \t\r\n{}") != std::string::npos;
}

}  // namespace

std::size_t Bvh::channelCount() const {
  std::size_t n = 0;
  for (const auto& j : joints) n += j.channels.size();
  return n;
}

int Bvh::find(const std::string& name) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

Mat3 bvhRotation(const std::vector<std::string>& channels, const std::vector<double>& values) {
  // the product of the rotation channels in the order listed (bvh.hpp; Meredith & Maddock 2001)
  Mat3 r = Mat3::Identity();
  for (std::size_t i = 0; i < channels.size() && i < values.size(); ++i)
    if (isRotation(channels[i])) r = r * axisRotation(channels[i][0], values[i]);
  return r;
}

BvhPose bvhForwardKinematics(const Bvh& bvh, std::size_t frame) {
  if (frame >= bvh.frames.size())
    throw std::out_of_range("BVH: frame " + std::to_string(frame) + " of " +
                            std::to_string(bvh.frames.size()));
  const auto& values = bvh.frames[frame];
  BvhPose p;
  const std::size_t n = bvh.joints.size();
  p.rotation.resize(n);
  p.position.resize(n);
  p.end_site.resize(n);
  std::size_t at = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const BvhJoint& joint = bvh.joints[j];
    std::vector<double> v(values.begin() + static_cast<std::ptrdiff_t>(at),
                          values.begin() + static_cast<std::ptrdiff_t>(at + joint.channels.size()));
    at += joint.channels.size();
    Vec3 translation = Vec3::Zero();
    for (std::size_t c = 0; c < joint.channels.size(); ++c)
      if (isPosition(joint.channels[c])) translation[joint.channels[c][0] - 'X'] = v[c];
    const Mat3 local = bvhRotation(joint.channels, v);
    if (joint.parent < 0) {
      p.position[j] = joint.offset + translation;  // root: OFFSET + position channels
      p.rotation[j] = local;
    } else {
      const auto q = static_cast<std::size_t>(joint.parent);
      // P = P_parent + R_parent OFFSET; R = R_parent R_local (bvh.hpp)
      p.position[j] = p.position[q] + p.rotation[q] * (joint.offset + translation);
      p.rotation[j] = p.rotation[q] * local;
    }
    if (joint.end_site) p.end_site[j] = p.position[j] + p.rotation[j] * *joint.end_site;
  }
  return p;
}

// ------------------------------------------------------------------ writing

std::string formatBvh(const Bvh& bvh) {
  if (bvh.joints.empty()) throw std::invalid_argument("BVH: no joints");
  if (!(bvh.frame_time > 0) || !std::isfinite(bvh.frame_time))
    throw std::invalid_argument("BVH: the frame time must be a positive number");
  const std::size_t n = bvh.joints.size();
  std::vector<std::vector<std::size_t>> children(n);
  for (std::size_t j = 0; j < n; ++j) {
    const BvhJoint& joint = bvh.joints[j];
    if (badName(joint.name))
      throw std::invalid_argument("BVH: joint name '" + joint.name +
                                  "' is empty or has white space or braces");
    if ((j == 0) != (joint.parent < 0) || joint.parent >= static_cast<int>(j))
      throw std::invalid_argument("BVH: joint '" + joint.name +
                                  "': one root first, every parent before its children");
    for (const auto& c : joint.channels)
      if (!isRotation(c) && !isPosition(c))
        throw std::invalid_argument("BVH: unknown channel '" + c + "'");
    if (!joint.offset.allFinite() || (joint.end_site && !joint.end_site->allFinite()))
      throw std::invalid_argument("BVH: joint '" + joint.name + "' has a non-finite offset");
    if (joint.parent >= 0) children[static_cast<std::size_t>(joint.parent)].push_back(j);
  }
  // children must follow in depth-first order for the channel order to be the file's
  std::vector<std::size_t> order;
  std::vector<std::size_t> stack{0};
  while (!stack.empty()) {
    const std::size_t j = stack.back();
    stack.pop_back();
    order.push_back(j);
    for (auto it = children[j].rbegin(); it != children[j].rend(); ++it) stack.push_back(*it);
  }
  for (std::size_t i = 0; i < n; ++i)
    if (order[i] != i) throw std::invalid_argument("BVH: the joints are not in depth-first order");
  const std::size_t nc = bvh.channelCount();

  std::ostringstream o;
  auto vec = [](const Vec3& v) {
    return formatDouble(v.x()) + " " + formatDouble(v.y()) + " " + formatDouble(v.z());
  };
  o << "HIERARCHY\n";
  // recursive print through an explicit stack of (joint, depth, closing?)
  struct Item {
    std::size_t j;
    std::size_t depth;
    bool close;
  };
  std::vector<Item> todo{{0, 0, false}};
  while (!todo.empty()) {
    const Item it = todo.back();
    todo.pop_back();
    const std::string ind(it.depth, '\t');
    const BvhJoint& joint = bvh.joints[it.j];
    if (it.close) {
      if (joint.end_site)
        o << ind << "\tEnd Site\n"
          << ind << "\t{\n"
          << ind << "\t\tOFFSET " << vec(*joint.end_site) << "\n"
          << ind << "\t}\n";
      o << ind << "}\n";
      continue;
    }
    o << ind << (it.j == 0 ? "ROOT " : "JOINT ") << joint.name << "\n" << ind << "{\n";
    o << ind << "\tOFFSET " << vec(joint.offset) << "\n";
    o << ind << "\tCHANNELS " << joint.channels.size();
    for (const auto& c : joint.channels) o << " " << c;
    o << "\n";
    todo.push_back({it.j, it.depth, true});
    for (auto c = children[it.j].rbegin(); c != children[it.j].rend(); ++c)
      todo.push_back({*c, it.depth + 1, false});
  }
  o << "MOTION\nFrames: " << bvh.frames.size() << "\nFrame Time: " << formatDouble(bvh.frame_time)
    << "\n";
  for (std::size_t f = 0; f < bvh.frames.size(); ++f) {
    const auto& row = bvh.frames[f];
    if (row.size() != nc)
      throw std::invalid_argument("BVH: frame " + std::to_string(f) + " has " +
                                  std::to_string(row.size()) + " values, the hierarchy " +
                                  std::to_string(nc) + " channels");
    for (std::size_t c = 0; c < nc; ++c) {
      if (!std::isfinite(row[c]))
        throw std::invalid_argument("BVH: a non-finite value in frame " + std::to_string(f));
      o << (c ? " " : "") << formatDouble(row[c]);
    }
    o << "\n";
  }
  return o.str();
}

void writeBvh(const std::filesystem::path& path, const Bvh& bvh) {
  writeFileAtomically(path, formatBvh(bvh));
}

// ------------------------------------------------------------------ reading

namespace {

struct Token {
  std::string text;
  std::size_t line;
};

class Tokens {
 public:
  Tokens(const std::string& text, std::string file) : file_(std::move(file)) {
    std::size_t line = 1, i = 0;
    while (i < text.size()) {
      const char c = text[i];
      if (c == '\n') {
        ++line;
        ++i;
        continue;
      }
      if (c == ' ' || c == '\t' || c == '\r') {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < text.size() && text[j] != ' ' && text[j] != '\t' && text[j] != '\r' &&
             text[j] != '\n')
        ++j;
      tokens_.push_back({text.substr(i, j - i), line});
      i = j;
    }
  }
  bool done() const { return at_ >= tokens_.size(); }
  const Token& peek(const std::string& what) const {
    if (done())
      throw ParseError(file_, lastLine(), what, "file ends before " + what + " (truncated)");
    return tokens_[at_];
  }
  const Token& next(const std::string& what) {
    const Token& t = peek(what);
    ++at_;
    return t;
  }
  void expect(const std::string& word) {
    const Token& t = next(word);
    if (t.text != word)
      throw ParseError(file_, t.line, word, "expected '" + word + "', found '" + t.text + "'");
  }
  double number(const std::string& what) {
    const Token& t = next(what);
    const auto v = parseFinite(t.text);
    if (!v) throw ParseError(file_, t.line, what, "'" + t.text + "' is not a finite number");
    return *v;
  }
  std::size_t lastLine() const { return tokens_.empty() ? 1 : tokens_.back().line; }
  const std::string& file() const { return file_; }

 private:
  std::vector<Token> tokens_;
  std::size_t at_ = 0;
  std::string file_;
};

Vec3 readOffset(Tokens& t) {
  t.expect("OFFSET");
  const double x = t.number("OFFSET x"), y = t.number("OFFSET y"), z = t.number("OFFSET z");
  return {x, y, z};
}

void readJoint(Tokens& t, Bvh& bvh, int parent, std::size_t depth) {
  if (depth > 256)
    throw ParseError(t.file(), t.peek("joint").line, "JOINT", "hierarchy nested deeper than 256");
  BvhJoint j;
  j.parent = parent;
  const Token& nameTok = t.next("joint name");
  j.name = nameTok.text;
  while (t.peek("{").text != "{") j.name += "_" + t.next("joint name").text;  // as Blender joins
  t.expect("{");
  j.offset = readOffset(t);
  const Token& ch = t.next("CHANNELS");
  if (ch.text != "CHANNELS")
    throw ParseError(t.file(), ch.line, "CHANNELS", "expected CHANNELS, found '" + ch.text + "'");
  const Token& cnt = t.next("channel count");
  const auto nv = parseFinite(cnt.text);
  if (!nv || *nv < 0 || *nv > 6 || std::floor(*nv) != *nv)
    throw ParseError(t.file(), cnt.line, "CHANNELS",
                     "channel count '" + cnt.text + "' is not 0 to 6");
  for (int i = 0; i < static_cast<int>(*nv); ++i) {
    const Token& c = t.next("channel");
    if (!isRotation(c.text) && !isPosition(c.text))
      throw ParseError(t.file(), c.line, "CHANNELS", "unknown channel '" + c.text + "'");
    j.channels.push_back(c.text);
  }
  const int me = static_cast<int>(bvh.joints.size());
  bvh.joints.push_back(j);
  while (true) {
    const Token& k = t.next("}");
    if (k.text == "}") return;
    if (k.text == "JOINT") {
      readJoint(t, bvh, me, depth + 1);
    } else if (k.text == "End") {
      t.expect("Site");
      t.expect("{");
      const Vec3 e = readOffset(t);
      t.expect("}");
      bvh.joints[static_cast<std::size_t>(me)].end_site = e;
    } else {
      throw ParseError(t.file(), k.line, "JOINT",
                       "expected JOINT, End Site or '}', found '" + k.text + "'");
    }
  }
}

}  // namespace

Bvh parseBvh(const std::string& text, const std::string& file) {
  Tokens t(text, file);
  Bvh bvh;
  const Token& h = t.next("HIERARCHY");
  if (h.text != "HIERARCHY")
    throw ParseError(file, h.line, "HIERARCHY", "not a BVH file (it must start with HIERARCHY)");
  t.expect("ROOT");
  readJoint(t, bvh, -1, 0);
  const Token& m = t.next("MOTION");
  if (m.text != "MOTION")
    throw ParseError(file, m.line, "MOTION",
                     "expected MOTION after the hierarchy, found '" + m.text + "'");
  t.expect("Frames:");
  const Token& nf = t.next("Frames");
  const auto frames = parseFinite(nf.text);
  if (!frames || *frames < 0 || std::floor(*frames) != *frames || *frames > 1e8)
    throw ParseError(file, nf.line, "Frames", "'" + nf.text + "' is not a frame count");
  t.expect("Frame");
  t.expect("Time:");
  const std::size_t timeLine = t.peek("Frame Time").line;
  bvh.frame_time = t.number("Frame Time");
  if (!(bvh.frame_time > 0))
    throw ParseError(file, timeLine, "Frame Time", "the frame time must be > 0");
  const std::size_t nc = bvh.channelCount(), n = static_cast<std::size_t>(*frames);
  // frames are lines: each must hold exactly the hierarchy's channel count
  std::size_t line = 0;
  std::vector<double> row;
  while (!t.done()) {
    const Token& v = t.peek("a frame");
    if (v.line != line && !row.empty()) {
      if (row.size() != nc)
        throw ParseError(file, line, "frame",
                         std::to_string(row.size()) + " values, the hierarchy has " +
                             std::to_string(nc) + " channels");
      bvh.frames.push_back(std::move(row));
      row.clear();
    }
    line = v.line;
    row.push_back(t.number("frame value"));
  }
  if (!row.empty()) {
    if (row.size() != nc)
      throw ParseError(file, line, "frame",
                       std::to_string(row.size()) + " values, the hierarchy has " +
                           std::to_string(nc) + " channels");
    bvh.frames.push_back(std::move(row));
  }
  if (bvh.frames.size() != n)
    throw ParseError(file, t.lastLine(), "Frames",
                     "Frames: says " + std::to_string(n) + " but the file holds " +
                         std::to_string(bvh.frames.size()) +
                         (bvh.frames.size() < n ? " (truncated)" : ""));
  return bvh;
}

Bvh readBvh(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw ParseError(path.string(), 0, "", "cannot open file");
  std::ostringstream s;
  s << f.rdbuf();
  return parseBvh(s.str(), path.string());
}

// ------------------------------------------------------------------ the body skeleton

namespace {

namespace P = capture::pose;

enum class Rule { kTriad, kSwing, kIdentity };

/// Points of the skeleton derived from the landmarks (bvh.hpp's table).
enum Point : int {
  kPelvis,
  kChest,
  kHeadMid,
  kNose,
  kLShoulder,
  kLElbow,
  kLWrist,
  kLHandEnd,
  kLHip,
  kLKnee,
  kLAnkle,
  kLToe,
  kRShoulder,
  kRElbow,
  kRWrist,
  kRHandEnd,
  kRHip,
  kRKnee,
  kRAnkle,
  kRToe,
  kPointCount
};

struct JointDef {
  const char* name;
  int parent;
  int at;     ///< Point where the joint is
  int end;    ///< Point its bone points to (-1: none)
  Vec3 rest;  ///< rest direction a of the bone (or of the primary axis)
  Rule rule;
  Vec3 rest_secondary;  ///< TRIAD: s in the rest pose
  int offset_sign;  ///< the offset from the parent: sign × the parent's bone (0: at the parent)
  bool end_site;    ///< the bone's end is an End Site (no child there)
};

const Vec3 X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);

const std::vector<JointDef>& defs() {
  static const std::vector<JointDef> d = {
      {"Hips", -1, kPelvis, kLHip, X, Rule::kTriad, Y, 0, false},
      {"Spine", 0, kPelvis, kChest, Y, Rule::kTriad, X, 0, false},
      {"Chest", 1, kChest, kLShoulder, X, Rule::kTriad, Y, 1, false},
      {"Neck", 2, kChest, kHeadMid, Y, Rule::kTriad, X, 0, false},
      {"Head", 3, kHeadMid, kNose, Z, Rule::kTriad, X, 1, true},
      {"LeftShoulder", 2, kChest, kLShoulder, X, Rule::kSwing, Vec3::Zero(), 0, false},
      {"LeftArm", 5, kLShoulder, kLElbow, X, Rule::kSwing, Vec3::Zero(), 1, false},
      {"LeftForeArm", 6, kLElbow, kLWrist, X, Rule::kSwing, Vec3::Zero(), 1, false},
      {"LeftHand", 7, kLWrist, kLHandEnd, X, Rule::kTriad, Z, 1, true},
      {"RightShoulder", 2, kChest, kRShoulder, -X, Rule::kSwing, Vec3::Zero(), 0, false},
      {"RightArm", 9, kRShoulder, kRElbow, -X, Rule::kSwing, Vec3::Zero(), 1, false},
      {"RightForeArm", 10, kRElbow, kRWrist, -X, Rule::kSwing, Vec3::Zero(), 1, false},
      {"RightHand", 11, kRWrist, kRHandEnd, -X, Rule::kTriad, Z, 1, true},
      {"LeftUpLeg", 0, kLHip, kLKnee, -Y, Rule::kSwing, Vec3::Zero(), 1, false},
      {"LeftLeg", 13, kLKnee, kLAnkle, -Y, Rule::kSwing, Vec3::Zero(), 1, false},
      {"LeftFoot", 14, kLAnkle, kLToe, Z, Rule::kTriad, X, 1, false},
      {"LeftToe", 15, kLToe, -1, Z, Rule::kIdentity, Vec3::Zero(), 1, false},
      {"RightUpLeg", 0, kRHip, kRKnee, -Y, Rule::kSwing, Vec3::Zero(), -1, false},
      {"RightLeg", 17, kRKnee, kRAnkle, -Y, Rule::kSwing, Vec3::Zero(), 1, false},
      {"RightFoot", 18, kRAnkle, kRToe, Z, Rule::kTriad, X, 1, false},
      {"RightToe", 19, kRToe, -1, Z, Rule::kIdentity, Vec3::Zero(), 1, false},
  };
  return d;
}

/// The skeleton's points and the TRIAD second directions of one frame (nullopt: a landmark
/// missing).
struct FramePoints {
  std::array<Vec3, kPointCount> p;
  std::array<Vec3, 21> secondary;  ///< per joint (TRIAD joints only)
};

std::optional<FramePoints> framePoints(const BodyLandmarks& row) {
  for (int i : bodyBvhLandmarks())
    if (!row[static_cast<std::size_t>(i)]) return std::nullopt;
  auto L = [&](int i) { return *row[static_cast<std::size_t>(i)]; };
  auto mid = [&](int a, int b) -> Vec3 { return 0.5 * (L(a) + L(b)); };
  FramePoints f;
  f.p[kPelvis] = mid(P::kLeftHip, P::kRightHip);
  f.p[kChest] = mid(P::kLeftShoulder, P::kRightShoulder);
  f.p[kHeadMid] = mid(P::kLeftEar, P::kRightEar);
  f.p[kNose] = L(P::kNose);
  f.p[kLShoulder] = L(P::kLeftShoulder);
  f.p[kLElbow] = L(P::kLeftElbow);
  f.p[kLWrist] = L(P::kLeftWrist);
  f.p[kLHandEnd] = mid(P::kLeftIndex, P::kLeftPinky);
  f.p[kLHip] = L(P::kLeftHip);
  f.p[kLKnee] = L(P::kLeftKnee);
  f.p[kLAnkle] = L(P::kLeftAnkle);
  f.p[kLToe] = L(P::kLeftFootIndex);
  f.p[kRShoulder] = L(P::kRightShoulder);
  f.p[kRElbow] = L(P::kRightElbow);
  f.p[kRWrist] = L(P::kRightWrist);
  f.p[kRHandEnd] = mid(P::kRightIndex, P::kRightPinky);
  f.p[kRHip] = L(P::kRightHip);
  f.p[kRKnee] = L(P::kRightKnee);
  f.p[kRAnkle] = L(P::kRightAnkle);
  f.p[kRToe] = L(P::kRightFootIndex);
  f.secondary.fill(Vec3::Zero());
  const Vec3 trunk = f.p[kChest] - f.p[kPelvis];
  const Vec3 shoulders = L(P::kLeftShoulder) - L(P::kRightShoulder);
  const Vec3 ears = L(P::kLeftEar) - L(P::kRightEar);
  f.secondary[0] = trunk;
  f.secondary[1] = shoulders;
  f.secondary[2] = trunk;
  f.secondary[3] = ears;
  f.secondary[4] = ears;
  f.secondary[8] = L(P::kLeftIndex) - L(P::kLeftPinky);
  f.secondary[12] = L(P::kRightIndex) - L(P::kRightPinky);
  // the foot's lateral axis (ankle - heel) × (foot_index - heel) (bvh.hpp)
  f.secondary[15] =
      (L(P::kLeftAnkle) - L(P::kLeftHeel)).cross(L(P::kLeftFootIndex) - L(P::kLeftHeel));
  f.secondary[19] =
      (L(P::kRightAnkle) - L(P::kRightHeel)).cross(L(P::kRightFootIndex) - L(P::kRightHeel));
  return f;
}

/// The TRIAD frame [b, n, b × n] with n = unit(s - (s·b) b) (TRIAD; Shuster & Oh 1981); nullopt
/// when s is (nearly) parallel to b.
std::optional<Mat3> triadFrame(const Vec3& bUnit, const Vec3& s) {
  const Vec3 n = s - s.dot(bUnit) * bUnit;
  if (!(n.norm() > 1e-6 * s.norm())) return std::nullopt;  // |b × s| < 1e-6 |s| (or s = 0)
  Mat3 f;
  f.col(0) = bUnit;
  f.col(1) = n.normalized();
  f.col(2) = bUnit.cross(f.col(1));
  return f;
}

/// The shortest-arc rotation taking unit a to unit b: R = I + [v]ₓ + [v]ₓ² / (1 + c), v = a × b,
/// c = a·b (Rodrigues' formula with sin θ k = v; Shuster 1993, the Euler axis/angle); at c = -1 a
/// half turn about an axis perpendicular to a (z, or x where a is along z).
Mat3 shortestArc(const Vec3& a, const Vec3& b) {
  const Vec3 v = a.cross(b);
  const double c = a.dot(b);
  if (c < -1.0 + 1e-12) {
    Vec3 k = std::abs(a.z()) > 0.9 ? Vec3(1, 0, 0) : Vec3(0, 0, 1);
    k = (k - k.dot(a) * a).normalized();
    return 2.0 * k * k.transpose() - Mat3::Identity();  // half turn about k
  }
  Mat3 vx;
  vx << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return Mat3::Identity() + vx + vx * vx / (1.0 + c);
}

/// Z X Y Euler angles (degrees) of R = Rz(z) Rx(x) Ry(y) (bvh.hpp): R21 = sin x, R01 = -sin z cos
/// x, R11 = cos z cos x, R20 = -cos x sin y, R22 = cos x cos y.
std::array<double, 3> zxyDegrees(const Mat3& r, const std::array<double, 3>& previous) {
  const double x = std::atan2(r(2, 1), std::hypot(r(0, 1), r(1, 1)));
  double z = 0, y = 0;
  if (std::hypot(r(0, 1), r(1, 1)) > 1e-12) {
    z = std::atan2(-r(0, 1), r(1, 1));
    y = std::atan2(-r(2, 0), r(2, 2));
  } else {
    // cos x = 0: only z ± y is fixed; keep y = 0 and take z from the first column
    z = std::atan2(r(1, 0), r(0, 0));
  }
  std::array<double, 3> out{z * kDeg, x * kDeg, y * kDeg};
  for (int i : {0, 2}) {  // whole turns toward the previous frame (x is within ±90°)
    const auto k = static_cast<std::size_t>(i);
    out[k] += 360.0 * std::round((previous[k] - out[k]) / 360.0);
  }
  return out;
}

/// Six significant digits, for notes (a drift of 0.04999999999999999 s reads 0.05).
std::string sig6(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string framesList(const std::vector<std::size_t>& f) {
  std::string s;
  std::size_t i = 0, shown = 0;
  while (i < f.size() && shown < 12) {
    std::size_t j = i;
    while (j + 1 < f.size() && f[j + 1] == f[j] + 1) ++j;
    s += (s.empty() ? "" : ", ") + std::to_string(f[i]) + (j > i ? "-" + std::to_string(f[j]) : "");
    i = j + 1;
    ++shown;
  }
  if (i < f.size()) s += ", ...";
  return s;
}

}  // namespace

const std::vector<std::string>& bodyBvhJointNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& d : defs()) n.emplace_back(d.name);
    return n;
  }();
  return names;
}

const std::vector<int>& bodyBvhLandmarks() {
  static const std::vector<int> l = {
      P::kNose,       P::kLeftEar,       P::kRightEar,      P::kLeftShoulder, P::kRightShoulder,
      P::kLeftElbow,  P::kRightElbow,    P::kLeftWrist,     P::kRightWrist,   P::kLeftPinky,
      P::kRightPinky, P::kLeftIndex,     P::kRightIndex,    P::kLeftHip,      P::kRightHip,
      P::kLeftKnee,   P::kRightKnee,     P::kLeftAnkle,     P::kRightAnkle,   P::kLeftHeel,
      P::kRightHeel,  P::kLeftFootIndex, P::kRightFootIndex};
  return l;
}

std::optional<std::vector<Vec3>> bodyJointTargets(const BodyLandmarks& row) {
  const auto f = framePoints(row);
  if (!f) return std::nullopt;
  std::vector<Vec3> out;
  for (const auto& d : defs()) out.push_back(f->p[static_cast<std::size_t>(d.at)]);
  return out;
}

namespace {

/// One BVH frame of a frame with a body: the root's position, then every joint's ZXY angles
/// (degrees, unwrapped against `lastAngles`, which it updates), parents first.
std::vector<double> frameRow(const FramePoints& f, std::vector<std::array<double, 3>>& lastAngles,
                             std::size_t& triadFallbacks) {
  const auto& D = defs();
  const std::size_t nj = D.size();
  std::vector<Mat3> world(nj);
  std::vector<double> row;
  for (std::size_t j = 0; j < nj; ++j) {
    const JointDef& d = D[j];
    const Mat3 parent =
        d.parent < 0 ? Mat3::Identity() : world[static_cast<std::size_t>(d.parent)];
    Mat3 w = parent;
    if (d.rule != Rule::kIdentity) {
      const Vec3 b = (f.p[static_cast<std::size_t>(d.end)] - f.p[static_cast<std::size_t>(d.at)])
                         .normalized();
      std::optional<Mat3> fr;
      if (d.rule == Rule::kTriad) {
        fr = triadFrame(b, f.secondary[j]);
        if (!fr) ++triadFallbacks;
      }
      if (fr) {
        // R = F(b, s) F(a, s_rest)ᵀ (TRIAD, bvh.hpp)
        w = *fr * triadFrame(d.rest, d.rest_secondary)->transpose();
      } else {
        // zero twist relative to the parent: the shortest arc from a to b' = R_parentᵀ b
        w = parent * shortestArc(d.rest, parent.transpose() * b);
      }
    }
    world[j] = w;
    const Mat3 local = parent.transpose() * w;
    if (d.parent < 0) {
      const Vec3& p = f.p[static_cast<std::size_t>(d.at)];
      row.insert(row.end(), {p.x(), p.y(), p.z()});
    }
    const auto a = zxyDegrees(local, lastAngles[j]);
    lastAngles[j] = a;
    row.insert(row.end(), a.begin(), a.end());
  }
  return row;
}

/// Frame Time: the median captured interval from frame `first` on (bvh.hpp), with notes when
/// there is one frame only or the intervals are uneven.
void setFrameTime(BodyBvh& out, const std::vector<double>& t, std::size_t first) {
  Bvh& bvh = out.bvh;
  std::vector<double> dt;
  for (std::size_t k = first + 1; k < t.size(); ++k) dt.push_back(t[k] - t[k - 1]);
  if (dt.empty()) {
    bvh.frame_time = 1.0 / 30.0;
    out.notes.push_back(
        "BVH: one frame: Frame Time 1/30 s (a stated default; one frame has no interval)");
  } else {
    const double m = median(dt);
    if (!(m > 0))
      throw std::invalid_argument("BVH: the frame times do not increase (median interval " +
                                  formatDouble(m) + " s)");
    bvh.frame_time = m;
    bool uneven = false;
    for (double d : dt) uneven = uneven || std::abs(d - m) > 0.01 * m;
    if (uneven) {
      double drift = 0;
      for (std::size_t k = first; k < t.size(); ++k)
        drift = std::max(drift, std::abs(t[k] - (t[first] + static_cast<double>(k - first) * m)));
      out.notes.push_back("BVH: the frame times are uneven (intervals " +
                          sig6(*std::min_element(dt.begin(), dt.end())) + " to " +
                          sig6(*std::max_element(dt.begin(), dt.end())) +
                          " s): one BVH frame per captured frame at the median interval " +
                          sig6(m) + " s; the written time line is up to " + sig6(drift) +
                          " s off the captured times");
    }
  }
}

}  // namespace

BodyBvh bodyBvh(const std::vector<double>& t, const std::vector<BodyLandmarks>& rows) {
  if (t.size() != rows.size())
    throw std::invalid_argument("BVH: " + std::to_string(rows.size()) + " landmark frames but " +
                                std::to_string(t.size()) + " times");
  for (double v : t)
    if (!std::isfinite(v)) throw std::invalid_argument("BVH: a frame time is not finite");
  std::vector<std::optional<FramePoints>> pts;
  std::array<bool, P::kCount> seen{};
  for (const auto& r : rows) {
    pts.push_back(framePoints(r));
    for (std::size_t i = 0; i < r.size(); ++i) seen[i] = seen[i] || r[i].has_value();
  }
  std::string lack;
  for (int i : bodyBvhLandmarks())
    if (!seen[static_cast<std::size_t>(i)])
      lack += (lack.empty() ? "" : ", ") + std::string(P::name(i));
  if (rows.empty() || !lack.empty())
    throw std::invalid_argument(
        "BVH: the input lacks body landmarks the skeleton needs (nothing written; landmarks from "
        "the tracker, a landmark "
        "JSONL or a session with landmarks, give all 33): " +
        (rows.empty() ? std::string("no frames") : "missing in every frame: " + lack));
  const auto& D = defs();
  const std::size_t nj = D.size();
  // a frame has a body when every landmark is there and no bone has zero length
  auto usable = [&](const FramePoints& f) {
    for (const auto& d : D)
      if (d.end >= 0 &&
          !((f.p[static_cast<std::size_t>(d.end)] - f.p[static_cast<std::size_t>(d.at)]).norm() >
            1e-9))
        return false;
    return true;
  };
  std::size_t first = rows.size();
  for (std::size_t k = 0; k < rows.size(); ++k)
    if (pts[k] && usable(*pts[k])) {
      first = k;
      break;
    }
  if (first == rows.size())
    throw std::invalid_argument(
        "BVH: no frame has every landmark the skeleton needs at distinct points "
        "(nothing written); needs: nose, ears, shoulders, elbows, wrists, index, pinky, hips, "
        "knees, ankles, heels, foot_index");
  BodyBvh out;
  out.first_frame = first;

  // median bone lengths over the frames with a body (bvh.hpp)
  std::vector<double> length(nj, 0.0);
  for (std::size_t j = 0; j < nj; ++j) {
    if (D[j].end < 0) continue;
    std::vector<double> ls;
    for (const auto& f : pts)
      if (f && usable(*f))
        ls.push_back(
            (f->p[static_cast<std::size_t>(D[j].end)] - f->p[static_cast<std::size_t>(D[j].at)])
                .norm());
    length[j] = median(ls);
  }
  Bvh& bvh = out.bvh;
  for (std::size_t j = 0; j < nj; ++j) {
    BvhJoint b;
    b.name = D[j].name;
    b.parent = D[j].parent;
    if (D[j].parent >= 0) {
      const JointDef& p = D[static_cast<std::size_t>(D[j].parent)];
      b.offset = static_cast<double>(D[j].offset_sign) *
                 length[static_cast<std::size_t>(D[j].parent)] * p.rest;
    }
    b.channels = D[j].parent < 0 ? std::vector<std::string>{"Xposition", "Yposition", "Zposition",
                                                            "Zrotation", "Xrotation", "Yrotation"}
                                 : std::vector<std::string>{"Zrotation", "Xrotation", "Yrotation"};
    if (D[j].end_site) b.end_site = length[j] * D[j].rest;
    if (D[j].rule == Rule::kIdentity) {
      // a display length: a quarter of the foot (the parent's bone), bvh.hpp
      b.end_site = 0.25 * length[static_cast<std::size_t>(D[j].parent)] * D[j].rest;
    }
    bvh.joints.push_back(std::move(b));
  }

  // per-frame rotations
  std::vector<double> previous;  // the last frame written
  std::vector<std::array<double, 3>> lastAngles(nj, {0.0, 0.0, 0.0});
  std::vector<std::size_t> held;
  std::size_t triadFallbacks = 0;
  for (std::size_t k = first; k < rows.size(); ++k) {
    if (!pts[k] || !usable(*pts[k])) {
      held.push_back(k);
      bvh.frames.push_back(previous);
      continue;
    }
    std::vector<double> row = frameRow(*pts[k], lastAngles, triadFallbacks);
    bvh.frames.push_back(row);
    previous = std::move(row);
  }
  out.held = held;

  setFrameTime(out, t, first);
  if (first > 0)
    out.notes.push_back("BVH: frames 0-" + std::to_string(first - 1) +
                        " have no body; the BVH starts at captured frame " + std::to_string(first) +
                        " (t = " + formatDouble(t[first]) + " s)");
  if (!held.empty())
    out.notes.push_back("BVH: " + std::to_string(held.size()) +
                        " frame(s) without a body hold the last pose (captured frames " +
                        framesList(held) + ")");
  if (triadFallbacks > 0)
    out.notes.push_back("BVH: " + std::to_string(triadFallbacks) +
                        " joint rotation(s) had their twist direction along the bone; zero twist "
                        "relative to the parent used");
  return out;
}

}  // namespace dqm::io
