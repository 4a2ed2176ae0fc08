#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/synthetic_landmarks.hpp"
#include "dqm/capture/key_positions.hpp"

using namespace dqm;
using namespace dqm::capture;

namespace {
constexpr double kDeg = M_PI / 180.0;

DualQuaternion poseOf(double angle_z, double tilt_x, const Vec3& d) {
  const Quaternion q = quatFromAxisAngle({0, 0, 1}, angle_z) * quatFromAxisAngle({1, 0, 0}, tilt_x);
  return dualQuatFromRotationTranslation(q, d);
}

struct Hold {
  double angle, tilt;
  Vec3 d;
};

// Holds of `hold_s` seconds separated by `move_s` seconds of smooth motion between them, sampled
// at fps, with a wobble of +-wobble_px (each axis scaled so the norm stays within) and
// +-wobble_deg. Returns the samples; hold i starts at i * (hold_s + move_s).
std::vector<PoseSample> holdsAndMoves(const std::vector<Hold>& holds, double fps, double hold_s,
                                      double move_s, double wobble_px, double wobble_deg,
                                      std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const double period = hold_s + move_s;
  const double total = static_cast<double>(holds.size()) * period - move_s;
  std::vector<PoseSample> out;
  for (std::int64_t k = 0;; ++k) {
    const double t = static_cast<double>(k) / fps;
    if (t > total + 1e-9) break;
    const std::size_t i = std::min(holds.size() - 1, static_cast<std::size_t>(t / period));
    const double local = t - static_cast<double>(i) * period;
    Hold h = holds[i];
    if (local > hold_s && i + 1 < holds.size()) {  // moving to the next hold (smoothstep)
      double s = (local - hold_s) / move_s;
      s = s * s * (3 - 2 * s);
      const Hold& n = holds[i + 1];
      h = {h.angle + s * (n.angle - h.angle), h.tilt + s * (n.tilt - h.tilt),
           h.d + s * (n.d - h.d)};
    }
    const Vec3 jitter = Vec3(u(rng), u(rng), u(rng)) * (wobble_px / std::sqrt(3.0));
    out.push_back({t, k,
                   poseOf(h.angle + wobble_deg * kDeg * u(rng) / std::sqrt(2.0),
                          h.tilt + wobble_deg * kDeg * u(rng) / std::sqrt(2.0), h.d + jitter)});
  }
  return out;
}

const std::vector<Hold> kHolds = {
    {0.0, 0.0, {-120, 40, 0}},
    {40 * kDeg, 10 * kDeg, {80, 60, 30}},
    {-30 * kDeg, -20 * kDeg, {20, -90, -20}},
    {10 * kDeg, 0.0, {150, 0, 10}},
};
}  // namespace

TEST(KeyPositions, DefaultsMatchTheDocumentedSensitivity) {
  // The pose distance at small motions (key_positions.hpp): t / (sqrt(2) R) for a translation by
  // t px at the image centre, sqrt(2) * 2 sin(phi / 4) for a rotation by phi.
  const KeyPositionOptions o;
  KeyPositionDetector d(o);
  const DualQuaternion a = poseOf(0, 0, {0, 0, 0});
  EXPECT_NEAR(d.distance(a, poseOf(0, 0, {10, 0, 0})), 10 / (std::sqrt(2.0) * 100), 1e-3);
  EXPECT_NEAR(d.distance(a, poseOf(5 * kDeg, 0, {0, 0, 0})),
              std::sqrt(2.0) * 2 * std::sin(5 * kDeg / 4), 1e-9);
  // Enter thresholds: 10 deg, 10 px, pose distance 0.15 (all must hold).
  EXPECT_NEAR(o.angle, 10.0, 0);
  EXPECT_NEAR(o.distance, 10.0, 0);
  EXPECT_TRUE(d.within(a, poseOf(5 * kDeg, 0, {8, 0, 0})));
  EXPECT_TRUE(d.within(a, poseOf(9.5 * kDeg, 0, {0, 0, 0})));
  EXPECT_TRUE(d.within(a, poseOf(0, 0, {0, 9.5, 0})));
  EXPECT_FALSE(d.within(a, poseOf(0, 0, {10.5, 0, 0})));
  EXPECT_FALSE(d.within(a, poseOf(0, 10.5 * kDeg, {0, 0, 0})));
  // Near the image centre the default pose-distance threshold does not bind inside the angle and
  // distance box (10 deg + 10 px ~ 0.141); set lower, it rounds the box's corner.
  EXPECT_TRUE(d.within(a, poseOf(9.9 * kDeg, 0, {9.9, 0, 0})));
  EXPECT_NEAR(d.distance(a, poseOf(9.9 * kDeg, 0, {9.9, 0, 0})), 0.1407, 1e-3);
  KeyPositionOptions tighter;
  tighter.threshold = 0.12;
  EXPECT_FALSE(KeyPositionDetector(tighter).within(a, poseOf(9.9 * kDeg, 0, {9.9, 0, 0})));
  // Leave thresholds: hysteresis 1.5 x enter.
  EXPECT_TRUE(d.within(a, poseOf(0, 0, {14.5, 0, 0}), o.hysteresis));
  EXPECT_FALSE(d.within(a, poseOf(0, 0, {15.5, 0, 0}), o.hysteresis));
  EXPECT_NEAR(rotationAngle(a, poseOf(0.3, 0, {5, 5, 5})), 0.3, 1e-12);
  EXPECT_NEAR(rotationAngle(a, -poseOf(0.3, 0, {5, 5, 5})), 0.3, 1e-12);  // sign-invariant
  // Seed preset: rotation measure, 0.3 ~ 24 deg; translation nearly ignored; no angle/distance.
  KeyPositionDetector seed(KeyPositionOptions::seedPreset());
  EXPECT_NEAR(seed.distance(a, poseOf(24.3 * kDeg, 0, {0, 0, 0})), 0.3, 0.003);
  EXPECT_LT(seed.distance(a, poseOf(0, 0, {50, 0, 0})), 0.01);
  EXPECT_TRUE(seed.within(a, poseOf(20 * kDeg, 0, {50, 0, 0})));
  EXPECT_FALSE(seed.within(a, poseOf(26 * kDeg, 0, {0, 0, 0})));
}

TEST(KeyPositions, FindsExactlyThePausesAtEveryFrameRate) {
  std::vector<std::vector<KeyPositionEvent>> all;
  for (double fps : {5.0, 30.0, 60.0}) {
    const auto seq = holdsAndMoves(kHolds, fps, 4.5, 1.5, 5.0, 2.5, 17);
    const auto keys = detectKeyPositions(seq);
    ASSERT_EQ(keys.size(), kHolds.size()) << "fps " << fps;
    for (std::size_t i = 0; i < keys.size(); ++i) {
      const double start = static_cast<double>(i) * 6.0;
      const DualQuaternion truth = poseOf(kHolds[i].angle, kHolds[i].tilt, kHolds[i].d);
      // The mean of the pause is within the wobble of the held pose.
      EXPECT_LT(poseDistance(keys[i].key.pose, truth, 100.0), 0.03)
          << "fps " << fps << " key " << i;
      EXPECT_LT((translation(keys[i].key.pose) - kHolds[i].d).norm(), 3.0);
      EXPECT_NEAR(keys[i].key.pose.real.norm(), 1.0, 1e-12);
      // Taken 4 s (hold) after the pause began, within a frame; the pause began near its start.
      EXPECT_GE(keys[i].key.t - keys[i].t_begin, 4.0 - 1e-9);
      EXPECT_LT(keys[i].key.t - keys[i].t_begin, 4.0 + 1.0 / fps + 1e-9);
      EXPECT_GE(keys[i].t_begin, start - 0.5);
      EXPECT_LE(keys[i].t_begin, start + 0.5);
      EXPECT_GE(keys[i].count, static_cast<std::size_t>(4.0 * fps));
      // Averaged: the poses after the settling time (0.5 s).
      EXPECT_GE(keys[i].averaged, static_cast<std::size_t>(3.5 * fps));
      EXPECT_LT(keys[i].averaged, keys[i].count);
    }
    all.push_back(keys);
  }
  // The same key positions, whatever the frame rate.
  for (std::size_t i = 0; i < kHolds.size(); ++i) {
    EXPECT_LT(poseDistance(all[0][i].key.pose, all[2][i].key.pose, 100.0), 0.04);
    EXPECT_LT(poseDistance(all[1][i].key.pose, all[2][i].key.pose, 100.0), 0.04);
  }
}

TEST(KeyPositions, ExactHoldAtFiveFpsCompletesOnTheFrameAtFourSeconds) {
  std::vector<PoseSample> seq;
  for (int k = 0; k <= 20; ++k) seq.push_back({k * 0.2, k, poseOf(0, 0, {1, 2, 3})});
  const auto keys = detectKeyPositions(seq);
  ASSERT_EQ(keys.size(), 1u);
  EXPECT_EQ(keys[0].key.frame, 20);  // k * 0.2 need not be exactly 4: the slack covers it
  EXPECT_EQ(keys[0].count, 21u);
  EXPECT_EQ(keys[0].averaged, 18u);  // t = 0.6 ... 4.0: after the 0.5 s settling time
  seq.pop_back();
  EXPECT_TRUE(detectKeyPositions(seq).empty());
}

TEST(KeyPositions, SlowDriftIsNoPause) {
  // Successive frames differ by far less than the threshold (the seed's test would accept it),
  // but the recent mean leaves the running mean's 10 px within the hold time: a drift of v px/s
  // is v (age - window) / 2 px from the running mean, 10 px at 3.8 s < 4 s.
  for (double fps : {5.0, 30.0, 60.0}) {
    std::vector<PoseSample> seq;
    KeyPositionDetector d;
    double max_step = 0;
    for (std::int64_t k = 0; k < static_cast<std::int64_t>(30 * fps); ++k) {
      const double t = static_cast<double>(k) / fps;
      // 6 px/s and 2.5 deg/s: ~0.06 per second in the pose distance.
      seq.push_back({t, k, poseOf(2.5 * kDeg * t, 0, Vec3(-90 + 6 * t, 20, 0))});
      if (k > 0) max_step = std::max(max_step, d.distance(seq[k - 1].pose, seq[k].pose));
    }
    EXPECT_LT(max_step, 0.1 / 4);
    EXPECT_TRUE(detectKeyPositions(seq).empty()) << "fps " << fps;
  }
}

TEST(KeyPositions, OneKeyPerPauseAndReArmOnlyAfterMovingAway) {
  // A 13 s hold gives one key, not three.
  std::vector<PoseSample> seq;
  for (int k = 0; k < 13 * 30; ++k) seq.push_back({k / 30.0, k, poseOf(0.1, 0, {5, 5, 5})});
  EXPECT_EQ(detectKeyPositions(seq).size(), 1u);
  // Moving by less than the threshold and pausing again gives no second key...
  const int n = static_cast<int>(seq.size());
  for (int k = 0; k < 6 * 30; ++k)
    seq.push_back({(n + k) / 30.0, n + k, poseOf(0.1, 0, {11, 5, 5})});
  EXPECT_EQ(detectKeyPositions(seq).size(), 1u);
  // ...moving past it and pausing does.
  const int m = static_cast<int>(seq.size());
  for (int k = 0; k < 6 * 30; ++k)
    seq.push_back({(m + k) / 30.0, m + k, poseOf(0.1, 0, {40, 5, 5})});
  EXPECT_EQ(detectKeyPositions(seq).size(), 2u);
}

TEST(KeyPositions, MissingFramesAndGaps) {
  auto seq = holdsAndMoves(kHolds, 30.0, 4.5, 1.5, 4.0, 2.0, 5);
  // Every third frame missing (tracking dropouts): the same pauses.
  std::vector<PoseSample> sparse;
  for (std::size_t i = 0; i < seq.size(); ++i)
    if (i % 3 != 1) sparse.push_back(seq[i]);
  EXPECT_EQ(detectKeyPositions(sparse).size(), kHolds.size());
  // A 2 s gap (> max_gap) inside the first hold splits it into 1.5 s + 1 s: no key for it.
  std::vector<PoseSample> gapped;
  for (const auto& s : seq)
    if (s.t < 1.5 || s.t > 3.5) gapped.push_back(s);
  EXPECT_EQ(detectKeyPositions(gapped).size(), kHolds.size() - 1);
  // Time going backwards restarts the pause, never crashes.
  KeyPositionDetector d;
  EXPECT_FALSE(d.push({10.0, 0, DualQuaternion::identity()}));
  EXPECT_FALSE(d.push({5.0, 1, DualQuaternion::identity()}));
  EXPECT_NEAR(d.pauseSeconds(5.0), 0.0, 0);
  for (int k = 1; k < 8; ++k)
    EXPECT_FALSE(d.push({5.0 + 0.5 * k, 1 + k, DualQuaternion::identity()}));
  EXPECT_TRUE(d.push({9.0, 9, DualQuaternion::identity()}));
}

TEST(KeyPositions, SignFlippedPosesAreTheSamePause) {
  std::vector<PoseSample> seq;
  for (int k = 0; k <= 40; ++k) {
    DualQuaternion q = poseOf(0.3, 0.2, {10, -20, 30});
    if (k % 2) q = -q;  // Q and -Q: the same pose
    seq.push_back({k * 0.1, k, q});
  }
  const auto keys = detectKeyPositions(seq);
  ASSERT_EQ(keys.size(), 1u);
  EXPECT_LT(poseDistance(keys[0].key.pose, poseOf(0.3, 0.2, {10, -20, 30}), 100), 1e-12);
  EXPECT_GT(dot(keys[0].key.pose.real, seq[0].pose.real), 0);  // the anchor's sign
}

TEST(KeyPositions, PointMetricForJoints) {
  auto point = [](const Vec3& p) {
    return dualQuatFromRotationTranslation(Quaternion::identity(), p);
  };
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<PoseSample> seq;
  std::int64_t k = 0;
  auto add = [&](double seconds, const Vec3& from, const Vec3& to, double wobble) {
    const std::int64_t n = static_cast<std::int64_t>(seconds * 30);
    for (std::int64_t i = 0; i < n; ++i, ++k) {
      const double s = static_cast<double>(i) / static_cast<double>(n);
      seq.push_back(
          {static_cast<double>(k) / 30.0, k,
           point(from + s * (to - from) + wobble * Vec3(u(rng), u(rng), u(rng)) / std::sqrt(3.0))});
    }
  };
  add(4.5, {0, 0, 0}, {0, 0, 0}, 5);
  add(1.0, {0, 0, 0}, {100, 0, 0}, 0);
  add(4.5, {100, 0, 0}, {100, 0, 0}, 5);
  add(10.0, {100, 0, 0}, {160, 0, 0}, 0);  // 6 px/s drift: 10 px from its running mean in 3.8 s
  const auto keys = detectKeyPositions(seq, {}, KeyMetric::kPoint);
  ASSERT_EQ(keys.size(), 2u);
  EXPECT_LT(translation(keys[0].key.pose).norm(), 2.5);
  EXPECT_LT((translation(keys[1].key.pose) - Vec3(100, 0, 0)).norm(), 2.5);
  EXPECT_NEAR(
      KeyPositionDetector({}, KeyMetric::kPoint).distance(point({0, 0, 0}), point({3, 4, 0})), 5.0,
      1e-12);
  // A slower drift (2 px/s: 8 px over the hold, 3.5 px from the running mean) is a pause.
  seq.clear();
  k = 0;
  add(10.0, {0, 0, 0}, {20, 0, 0}, 0);
  EXPECT_EQ(detectKeyPositions(seq, {}, KeyMetric::kPoint).size(), 1u);
}

TEST(KeyPositions, NonFiniteAndDegenerateSamplesAreIgnored) {
  KeyPositionDetector d;
  const DualQuaternion q = poseOf(0.2, 0, {1, 2, 3});
  EXPECT_FALSE(d.push({0.0, 0, q}));
  EXPECT_FALSE(d.push({std::nan(""), 1, q}));
  DualQuaternion bad = q;
  bad.dual.x = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(d.push({0.3, 2, bad}));
  EXPECT_FALSE(d.push({0.6, 3, DualQuaternion{Quaternion::zero(), Quaternion::zero()}}));
  EXPECT_NEAR(d.pauseSeconds(0.6), 0.6, 1e-12);  // the pause goes on
  for (int k = 1; k <= 8; ++k) {
    const auto ev = d.push({0.5 * k, 3 + k, q});
    EXPECT_EQ(ev.has_value(), k == 8) << k;  // 4 s after the pause began at t = 0
  }
}

TEST(KeyPositions, ProgressForTheUi) {
  KeyPositionOptions o;
  o.max_gap = 3;
  KeyPositionDetector d(o);
  const DualQuaternion q = poseOf(0, 0, {1, 1, 1});
  d.push({0.0, 0, q});
  EXPECT_NEAR(d.progress(1.0), 0.25, 1e-12);
  d.push({2.0, 1, q});
  EXPECT_NEAR(d.pauseSeconds(2.0), 2.0, 1e-12);
  EXPECT_TRUE(d.push({4.0, 2, q}));
  EXPECT_FALSE(d.armed());
  EXPECT_EQ(d.progress(5.0), 0.0);
  d.reset();
  EXPECT_TRUE(d.armed());
}

TEST(KeyPositions, InvalidOptionsAreRejected) {
  auto bad = [](auto change) {
    KeyPositionOptions o;
    change(o);
    EXPECT_THROW(KeyPositionDetector{o}, std::invalid_argument);
  };
  bad([](KeyPositionOptions& o) { o.radius = 0; });
  bad([](KeyPositionOptions& o) { o.threshold = -1; });
  bad([](KeyPositionOptions& o) { o.threshold = std::nan(""); });
  bad([](KeyPositionOptions& o) { o.hold = -1; });
  bad([](KeyPositionOptions& o) { o.point_threshold = 0; });
  bad([](KeyPositionOptions& o) { o.max_gap = 0; });
  bad([](KeyPositionOptions& o) { o.angle = -1; });
  bad([](KeyPositionOptions& o) { o.angle = 180; });
  bad([](KeyPositionOptions& o) { o.distance = std::nan(""); });
  bad([](KeyPositionOptions& o) { o.hysteresis = 0.9; });
  bad([](KeyPositionOptions& o) { o.window = -0.1; });
  bad([](KeyPositionOptions& o) {
    o.threshold = o.angle = o.distance = 0;
  });  // nothing to judge by
  KeyPositionOptions angle_only;
  angle_only.threshold = angle_only.distance = 0;
  EXPECT_NO_THROW(KeyPositionDetector{angle_only});
  KeyPositionOptions zero;
  zero.hold = 0;  // every pose is its own pause: one key, then re-arm on moving away
  KeyPositionDetector d(zero);
  EXPECT_TRUE(d.push({0, 0, DualQuaternion::identity()}));
  EXPECT_FALSE(d.push({0.1, 1, DualQuaternion::identity()}));
}
