// glTF 2.0 export (io/gltf.hpp): round trips through tinygltf's loader (parseGltf), the animated
// nodes sampled as glTF defines LINEAR (glTF 2.0 spec Appendix C: lerp, slerp for rotations)
// against dqmotion's own poses, the structure loaders see, real landmarks, and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include "common/scratch_dir.hpp"
#include "dqm/io/convert.hpp"
#include "dqm/io/error.hpp"
#include "dqm/io/formats.hpp"
#include "dqm/io/gltf.hpp"
#include "dqm/motion/motion.hpp"

namespace dqm::io {
namespace {

namespace fs = std::filesystem;

// Tolerances from float32 (unit roundoff 2^-24 ~ 6e-8): positions below 4 m round by <= 2.4e-7 m
// each; a time t <= 20 s by <= 1.2e-6 s, i.e. <= 2.4e-6 m at the <= 2 m/s of these scenes; a
// lerp of two rounded values adds no more than their rounding. Rotations: components <= 1 round
// by 6e-8, slerp of rounded inputs stays within a few times that.
constexpr double kPosTol = 5e-6;
constexpr double kRotTol = 1e-6;

/// glTF 2.0 Appendix C: the value of a LINEAR (or STEP) channel at time t, clamped at the ends.
std::vector<double> sampleChannel(const GltfChannel& c, double t) {
  const auto& T = c.times;
  if (t <= T.front()) return c.values.front();
  if (t >= T.back()) return c.values.back();
  std::size_t k = 0;
  while (T[k + 1] <= t) ++k;
  if (c.interpolation == "STEP") return c.values[k];
  const double s = (t - T[k]) / (T[k + 1] - T[k]);
  const auto& a = c.values[k];
  auto b = c.values[k + 1];
  std::vector<double> out(a.size());
  if (c.path != "rotation") {
    for (std::size_t i = 0; i < a.size(); ++i) out[i] = (1 - s) * a[i] + s * b[i];
    return out;
  }
  double dot = 0;
  for (std::size_t i = 0; i < 4; ++i) dot += a[i] * b[i];
  if (dot < 0) {  // the shorter arc (Appendix C's slerp)
    for (auto& x : b) x = -x;
    dot = -dot;
  }
  if (dot > 1 - 1e-12) {
    for (std::size_t i = 0; i < 4; ++i) out[i] = (1 - s) * a[i] + s * b[i];
  } else {
    const double th = std::acos(dot), sn = std::sin(th);
    for (std::size_t i = 0; i < 4; ++i)
      out[i] = (std::sin((1 - s) * th) * a[i] + std::sin(s * th) * b[i]) / sn;
  }
  double n = 0;
  for (double x : out) n += x * x;
  for (auto& x : out) x /= std::sqrt(n);
  return out;
}

const GltfChannel* channelOf(const GltfDocument& d, int node, const std::string& path) {
  for (const auto& a : d.animations)
    for (const auto& c : a.channels)
      if (c.node == node && c.path == path) return &c;
  return nullptr;
}

const GltfAnimation* animationNamed(const GltfDocument& d, const std::string& name) {
  for (const auto& a : d.animations)
    if (a.name == name) return &a;
  return nullptr;
}

/// Largest component difference between two unit quaternions (x, y, z, w), q and -q the same.
double rotationGap(const std::vector<double>& a, const Quaternion& b) {
  const Quaternion u = b.normalized();
  double plus = 0, minus = 0;
  for (int i = 0; i < 4; ++i) {
    plus = std::max(plus, std::abs(a[static_cast<std::size_t>(i)] - u[i]));
    minus = std::max(minus, std::abs(a[static_cast<std::size_t>(i)] + u[i]));
  }
  return std::min(plus, minus);
}

/// key_<n> or <part>_key_<n>.
bool isKeyNode(const std::string& name) {
  const auto at = name.rfind("key_");
  if (at == std::string::npos || at + 4 >= name.size() || (at > 0 && name[at - 1] != '_'))
    return false;
  return std::all_of(name.begin() + static_cast<std::ptrdiff_t>(at + 4), name.end(),
                     [](char c) { return c >= '0' && c <= '9'; });
}

/// A scene in C: the 33 landmarks moving on known curves (landmark 5 missing in frame 3), a hand
/// track turning about y, its key positions and the B-spline motion designed through them.
struct Scene {
  TrackSet set;
  std::optional<motion::Motion> motion;
  PoseTrack motionTrack;
};

Vec3 landmarkAt(int i, double t) {
  return {0.1 * i - 1.6 + 0.2 * std::sin(t), 1.0 - 0.03 * i + 0.1 * t,
          -3.0 + 0.05 * std::cos(2 * t + i)};
}

DualQuaternion handAt(double t) {
  const double a = 0.6 * t;  // about y
  return dualQuatFromRotationTranslation(Quaternion(0, std::sin(a / 2), 0, std::cos(a / 2)),
                                         Vec3(0.3 + 0.1 * t, 1.2, -2.5 + 0.05 * t));
}

Scene makeScene() {
  Scene s;
  s.set.frame = capture::PoseFrame::kCamera;
  s.set.source = "synthetic";
  LandmarkTable lt;
  PoseTrack hand;
  hand.name = "right hand";
  hand.setPart("right-hand");
  hand.kind = capture::PartKind::kHand;
  hand.fps = 10;
  for (int k = 0; k < 20; ++k) {
    const double t = 0.1 * k;
    lt.t.push_back(t);
    lt.frame.push_back(k);
    std::array<std::optional<Vec3>, capture::pose::kCount> row{};
    for (int i = 0; i < capture::pose::kCount; ++i)
      if (!(i == 5 && k == 3)) row[static_cast<std::size_t>(i)] = landmarkAt(i, t);
    lt.points.push_back(row);
    hand.t.push_back(t);
    hand.frame.push_back(k);
    hand.poses.emplace_back(handAt(t));
  }
  s.set.body_landmarks = lt;
  PoseTrack keys = hand;
  keys.name = "right hand key positions";
  keys.key_positions = true;
  keys.what = "key positions";
  keys.t.clear();
  keys.frame.clear();
  keys.poses.clear();
  for (int k : {0, 6, 12, 19}) {
    keys.t.push_back(hand.t[static_cast<std::size_t>(k)]);
    keys.frame.push_back(k);
    keys.poses.push_back(hand.poses[static_cast<std::size_t>(k)]);
  }
  motion::MotionSpec spec;
  spec.method = motion::Method::kBSpline;
  spec.degree = 3;
  const auto td = motion::designTimed<DualQuaternion>(keys.presentPoses(), keys.t, spec);
  s.motion.emplace(td.pieces.front());
  PoseTrack& m = s.motionTrack;
  m.name = "right hand key positions bspline-p3";
  m.kind = capture::PartKind::kHand;
  m.motion = true;
  m.what = "motion: bspline-p3";
  for (int k = 0; k < 40; ++k) {
    const double t = td.start() + (td.end() - td.start()) * k / 39.0;
    const double u = s.motion->time().u(t);
    m.t.push_back(t);
    m.u.push_back(u);
    m.poses.emplace_back(s.motion->evaluate(u).normalized());
  }
  s.set.tracks = {hand, keys, m};
  return s;
}

TEST(Gltf, RoundTripHasTheNodesAnimationsAndAxesNote) {
  const Scene sc = makeScene();
  const std::string glb = formatGltf(sc.set);
  ASSERT_GE(glb.size(), 12u);
  EXPECT_EQ(glb.substr(0, 4), "glTF");  // glTF 2.0 §4.4.3 header magic
  EXPECT_EQ(detectFormat(glb), FileFormat::kGltf);
  const GltfDocument d = parseGltf(glb, "scene.glb");
  EXPECT_EQ(d.generator, "dqmotion");
  // roots: skeleton, tracks, key positions, motions
  ASSERT_EQ(d.scene_roots.size(), 4u);
  for (const char* n : {"skeleton", "tracks", "key positions", "motions"})
    EXPECT_GE(d.find(n), 0) << n;
  // 33 landmarks + 35 MediaPipe connections in the skeleton
  const auto& skel = d.nodes[static_cast<std::size_t>(d.find("skeleton"))];
  EXPECT_EQ(skel.children.size(), 33u + 35u);
  for (const char* n : {"nose", "left_heel", "right_foot_index", "bone_left_shoulder__left_elbow"})
    EXPECT_GE(d.find(n), 0) << n;
  // one key-position track: key_1..key_4, each with its time
  for (int i = 1; i <= 4; ++i) EXPECT_GE(d.find("key_" + std::to_string(i)), 0) << i;
  EXPECT_LT(d.find("key_5"), 0);
  EXPECT_NE(d.nodes[static_cast<std::size_t>(d.find("key_2"))].extras.find("\"t\":0.6"),
            std::string::npos)
      << d.nodes[static_cast<std::size_t>(d.find("key_2"))].extras;
  // names unique (loaders keep them)
  std::set<std::string> names;
  for (const auto& n : d.nodes) EXPECT_TRUE(names.insert(n.name).second) << n.name;
  // one animation: 33 landmarks (translation; landmark 5 has a gap: + scale), 35 bones
  // (translation, rotation, scale), the hand and the motion (translation, rotation; no gaps)
  ASSERT_EQ(d.animations.size(), 1u);
  const GltfAnimation* ma = animationNamed(d, kGltfAnimationName);
  ASSERT_NE(ma, nullptr);
  EXPECT_EQ(ma->channels.size(), 33u + 1u + 35u * 3u + 2u + 2u);
  const int mn = d.find("right_hand_key_positions_bspline_p3");
  EXPECT_NE(channelOf(d, mn, "rotation"), nullptr);
  EXPECT_EQ(channelOf(d, mn, "scale"), nullptr);
  for (const auto& a : d.animations)
    for (const auto& c : a.channels) {
      EXPECT_EQ(c.interpolation, "LINEAR");
      for (std::size_t k = 1; k < c.times.size(); ++k) ASSERT_GT(c.times[k], c.times[k - 1]);
    }
  EXPECT_NE(d.asset_extras.find("\"rotation_from_frame\":\"1,0,0/0,1,0/0,0,1\""), std::string::npos)
      << d.asset_extras;
  EXPECT_NE(d.asset_extras.find("\"units\":\"m\""), std::string::npos);
}

TEST(Gltf, TheMotionNodeFollowsTheDesignedMotionAtItsSamplesAndLerpsBetween) {
  const Scene sc = makeScene();
  const GltfDocument d = parseGltf(formatGltf(sc.set), "scene.glb");
  const int n = d.find("right_hand_key_positions_bspline_p3");
  ASSERT_GE(n, 0);
  const GltfChannel* tr = channelOf(d, n, "translation");
  const GltfChannel* ro = channelOf(d, n, "rotation");
  ASSERT_TRUE(tr && ro);
  const PoseTrack& m = sc.motionTrack;
  ASSERT_EQ(tr->times.size(), m.poses.size());
  for (std::size_t k = 0; k < m.poses.size(); ++k) {
    // at a sample: the motion evaluated at that time through its map u <-> t
    const DualQuaternion q = sc.motion->evaluate(sc.motion->time().u(m.t[k])).normalized();
    const auto p = sampleChannel(*tr, m.t[k]);
    const Vec3 want = translation(q);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(p[static_cast<std::size_t>(i)], want[i], kPosTol) << k;
    EXPECT_LT(rotationGap(sampleChannel(*ro, m.t[k]), q.real), kRotTol) << k;
  }
  for (std::size_t k = 0; k + 1 < m.poses.size(); ++k) {
    // between samples: glTF's lerp / slerp of dqmotion's two neighbouring poses
    const double s = 0.3, t = (1 - s) * m.t[k] + s * m.t[k + 1];
    const Vec3 a = translation(*m.poses[k]), b = translation(*m.poses[k + 1]);
    const auto p = sampleChannel(*tr, t);
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(p[static_cast<std::size_t>(i)], (1 - s) * a[i] + s * b[i], kPosTol) << k;
    // slerp by dqmotion's own quaternions: R(s) = a (a* b)^s
    Quaternion qa = m.poses[k]->real.normalized(), qb = m.poses[k + 1]->real.normalized();
    if (qa.x * qb.x + qa.y * qb.y + qa.z * qb.z + qa.w * qb.w < 0) qb = -qb;
    const Quaternion rel = qa.conjugate() * qb;
    const double half = std::atan2(rel.vec().norm(), rel.w);
    const Vec3 axis = rel.vec().norm() > 0 ? Vec3(rel.vec() / rel.vec().norm()) : Vec3(1, 0, 0);
    const Quaternion step =
        Quaternion::pure(axis * std::sin(s * half)) + Quaternion(0, 0, 0, std::cos(s * half));
    EXPECT_LT(rotationGap(sampleChannel(*ro, t), qa * step), kRotTol) << k;
  }
}

TEST(Gltf, LandmarksHandAndKeysSitWhereDqmotionPutsThem) {
  const Scene sc = makeScene();
  const GltfDocument d = parseGltf(formatGltf(sc.set), "scene.glb");
  const LandmarkTable& lt = *sc.set.body_landmarks;
  for (int i : {0, 11, 16, 32}) {
    const int n = d.find(std::string(capture::pose::name(i)));
    ASSERT_GE(n, 0);
    EXPECT_EQ(d.nodes[static_cast<std::size_t>(n)].parent, d.find("skeleton"));
    const GltfChannel* c = channelOf(d, n, "translation");
    ASSERT_NE(c, nullptr);
    for (std::size_t k = 0; k < lt.t.size(); ++k) {
      const auto p = sampleChannel(*c, lt.t[k]);
      for (int j = 0; j < 3; ++j)
        EXPECT_NEAR(p[static_cast<std::size_t>(j)], (*lt.points[k][static_cast<std::size_t>(i)])[j],
                    kPosTol);
    }
  }
  // a bone spans its two landmarks: translation at a, rotation * (0, scale_y, 0) = b - a
  const int bone = d.find("bone_left_shoulder__left_elbow");
  ASSERT_GE(bone, 0);
  for (std::size_t k = 0; k < lt.t.size(); ++k) {
    const auto q = sampleChannel(*channelOf(d, bone, "rotation"), lt.t[k]);
    const auto sc3 = sampleChannel(*channelOf(d, bone, "scale"), lt.t[k]);
    const Quaternion Q(q[0], q[1], q[2], q[3]);
    const Quaternion y = Q * Quaternion::pure(Vec3(0, sc3[1], 0)) * Q.conjugate();
    const Vec3 want =
        *lt.points[k][capture::pose::kLeftElbow] - *lt.points[k][capture::pose::kLeftShoulder];
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(y.vec()[j], want[j], kPosTol);
  }
  // the gap: landmark 5 is scale 0 in frame 3 only
  const int n5 = d.find(std::string(capture::pose::name(5)));
  const GltfChannel* s5 = channelOf(d, n5, "scale");
  ASSERT_NE(s5, nullptr);
  ASSERT_EQ(s5->times.size(), lt.t.size());
  for (std::size_t k = 0; k < lt.t.size(); ++k)
    EXPECT_EQ(sampleChannel(*s5, s5->times[k])[0], k == 3 ? 0.0 : 1.0) << k;
  // the hand track: its poses
  const int h = d.find("right_hand");
  ASSERT_GE(h, 0);
  for (std::size_t k = 0; k < lt.t.size(); ++k) {
    const DualQuaternion q = handAt(lt.t[k]);
    const auto p = sampleChannel(*channelOf(d, h, "translation"), lt.t[k]);
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(p[static_cast<std::size_t>(j)], translation(q)[j], kPosTol);
    EXPECT_LT(rotationGap(sampleChannel(*channelOf(d, h, "rotation"), lt.t[k]), q.real), kRotTol);
  }
  // key positions: static, at the key's pose
  const auto& key3 = d.nodes[static_cast<std::size_t>(d.find("key_3"))];
  const DualQuaternion q3 = handAt(1.2);
  for (int j = 0; j < 3; ++j)
    EXPECT_NEAR(key3.translation[static_cast<std::size_t>(j)], translation(q3)[j], 1e-12);
  EXPECT_LT(rotationGap({key3.rotation[0], key3.rotation[1], key3.rotation[2], key3.rotation[3]},
                        q3.real),
            1e-15);
  EXPECT_EQ(channelOf(d, d.find("key_3"), "translation"), nullptr);
}

TEST(Gltf, FrameWIsScaledToMetresAndSeveralKeyTracksArePrefixed) {
  TrackSet set;  // frame W, pixels
  for (const char* part : {"right wrist", "left wrist"}) {
    PoseTrack k;
    k.name = std::string(part) + " key positions";
    k.setPart(part);
    k.kind = capture::PartKind::kJoint;
    k.key_positions = true;
    for (int i = 0; i < 3; ++i) {
      k.t.push_back(i);
      k.poses.emplace_back(
          dualQuatFromRotationTranslation(Quaternion::identity(), Vec3(100.0 * i, 50, -20)));
    }
    set.tracks.push_back(k);
  }
  GltfOptions o;
  o.px_per_m = 500;
  const GltfDocument d = parseGltf(formatGltf(set, o), "w.glb");
  const int n = d.find("left_wrist_key_3");
  ASSERT_GE(n, 0);
  EXPECT_GE(d.find("right_wrist_key_1"), 0);
  EXPECT_LT(d.find("key_1"), 0);
  EXPECT_NEAR(d.nodes[static_cast<std::size_t>(n)].translation[0], 200.0 / 500, 1e-12);
  EXPECT_NEAR(d.nodes[static_cast<std::size_t>(n)].translation[1], 50.0 / 500, 1e-12);
  EXPECT_NE(d.asset_extras.find("\"px_per_m\":500"), std::string::npos) << d.asset_extras;
  EXPECT_TRUE(d.animations.empty());
  o.px_per_m = 0;
  EXPECT_THROW(formatGltf(set, o), std::invalid_argument);
}

TEST(Gltf, ADegeneratePoseIsAGapAndDuplicateNamesStayApart) {
  TrackSet set;
  set.frame = capture::PoseFrame::kCamera;
  for (int copy = 0; copy < 2; ++copy) {
    PoseTrack t;
    t.name = "right hand";  // twice: the second node becomes right_hand_2
    t.kind = capture::PartKind::kHand;
    for (int k = 0; k < 3; ++k) {
      t.t.push_back(k);
      t.poses.emplace_back(handAt(k));
    }
    t.poses[1] = DualQuaternion{Quaternion::zero(), Quaternion::zero()};  // |Q| = 0: no rigid pose
    set.tracks.push_back(t);
  }
  const GltfDocument d = parseGltf(formatGltf(set), "degenerate.glb");
  const int a = d.find("right_hand"), b = d.find("right_hand_2");
  ASSERT_GE(a, 0);
  ASSERT_GE(b, 0);
  const GltfChannel* sc = channelOf(d, a, "scale");
  ASSERT_NE(sc, nullptr);
  EXPECT_EQ(sampleChannel(*sc, sc->times[1])[0], 0.0);
  EXPECT_EQ(sampleChannel(*sc, sc->times[2])[0], 1.0);
  // the gap holds the previous present pose
  const auto p = sampleChannel(*channelOf(d, a, "translation"), sc->times[1]);
  for (int j = 0; j < 3; ++j)
    EXPECT_NEAR(p[static_cast<std::size_t>(j)], translation(handAt(0))[j], kPosTol);
}

TEST(Gltf, TheJsonFormLoadsTheSame) {
  const Scene sc = makeScene();
  GltfOptions o;
  o.binary = false;
  const std::string text = formatGltf(sc.set, o);
  EXPECT_EQ(text.front(), '{');
  const GltfDocument a = parseGltf(text, "scene.gltf"),
                     b = parseGltf(formatGltf(sc.set), "scene.glb");
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  ASSERT_EQ(a.animations.size(), b.animations.size());
  for (std::size_t i = 0; i < a.animations.size(); ++i)
    for (std::size_t c = 0; c < a.animations[i].channels.size(); ++c)
      EXPECT_EQ(a.animations[i].channels[c].values, b.animations[i].channels[c].values);
}

TEST(Gltf, RealLandmarksThroughWriteTracks) {
  const fs::path in = fs::path(DQM_DATA_DIR) / "landmarks" / "arm_raise.jsonl";
  const TrackSet set = captureTracks(readTracks(in));
  ASSERT_TRUE(set.body_landmarks);
  const fs::path out = testing::scratchDir("gltf") / "arm.glb";
  ASSERT_EQ(writeTracks(out, set), std::vector<fs::path>{out});
  const GltfDocument d = readGltf(out);
  const LandmarkTable& lt = *set.body_landmarks;
  const int wrist = d.find("right_wrist");
  ASSERT_GE(wrist, 0);
  const GltfChannel* c = channelOf(d, wrist, "translation");
  ASSERT_NE(c, nullptr);
  std::size_t checked = 0;
  for (std::size_t k = 0; k < lt.t.size(); ++k) {
    const auto& p = lt.points[k][capture::pose::kRightWrist];
    if (!p) continue;
    const auto g = sampleChannel(*c, lt.t[k]);
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(g[static_cast<std::size_t>(j)], (*p)[j], kPosTol);
    ++checked;
  }
  EXPECT_GT(checked, lt.t.size() / 2);
  // key positions of every part (several tracks): prefixed, each with its time
  std::size_t keyNodes = 0;
  for (const auto& n : d.nodes)
    if (isKeyNode(n.name)) {
      ++keyNodes;
      EXPECT_NE(n.extras.find("\"t\":"), std::string::npos) << n.name;
    }
  std::size_t keysIn = 0;
  for (const auto& t : set.tracks)
    if (t.key_positions) keysIn += t.present();
  EXPECT_EQ(keyNodes, keysIn);
  ASSERT_EQ(d.animations.size(), 1u);
  EXPECT_EQ(d.animations[0].name, kGltfAnimationName);
}

TEST(Gltf, NothingToWriteIsRefusedAndLeavesTheFile) {
  const fs::path out = testing::scratchDir("gltf") / "x.glb";
  { std::ofstream(out) << "before"; }
  TrackSet empty;
  PoseTrack gaps;
  gaps.name = "right hand";
  gaps.poses = {std::nullopt, std::nullopt};
  empty.tracks.push_back(gaps);
  EXPECT_THROW(writeTracks(out, empty), std::invalid_argument);
  std::ifstream f(out);
  std::stringstream s;
  s << f.rdbuf();
  EXPECT_EQ(s.str(), "before");
  // a glTF is no input
  InputText in;
  in.path = out;
  in.name = out.string();
  in.text = formatGltf(makeScene().set);
  in.format = FileFormat::kGltf;
  EXPECT_THROW(tracksFromInput(in), std::invalid_argument);
  // tinygltf's loader refuses a truncated file
  const std::string glb = formatGltf(makeScene().set);
  EXPECT_THROW(parseGltf(glb.substr(0, glb.size() / 2), "cut.glb"), ParseError);
  EXPECT_THROW(parseGltf("glTF\x02", "tiny.glb"), ParseError);
}

}  // namespace
}  // namespace dqm::io
