// A spatial hand's key from the pause's 21 landmarks and the recorded shape (hand_keys.hpp,
// issue 12 item 4): the rigid fit, the noise-free identity with design §3's rule, the shape test and
// bad inputs. The sweep over jitter and frame rates is key_positions_jitter_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Geometry>

#include "common/synthetic_landmarks.hpp"
#include "dqm/capture/hand_keys.hpp"
#include "dqm/capture/hand_pose.hpp"

using namespace dqm;
using namespace dqm::capture;

namespace {

RigidTransform someTransform(double a) {
  return {test::rotationAbout(Vec3(0.3, -0.5, 0.8).normalized(), a), Vec3(40 * a, -25, 7)};
}

HandPoints21 moved(const HandPoints21& p, const RigidTransform& T) {
  HandPoints21 q;
  for (std::size_t i = 0; i < p.size(); ++i) q[i] = T.apply(p[i]);
  return q;
}

double angleDeg(const Mat3& a, const Mat3& b) {
  const Eigen::AngleAxisd r(a.transpose() * b);
  return std::abs(r.angle()) * 180.0 / M_PI;
}

}  // namespace

TEST(HandKeys, FitRigidRecoversATransformToRounding) {
  const HandPoints21 a = test::canonicalHand(Hand::kRight);
  for (double angle : {0.0, 0.4, 2.0, 3.1}) {
    const RigidTransform T = someTransform(angle);
    const RigidTransform F = fitRigid(a, moved(a, T));
    // 1e-12 relative to the hand's ~100 px: the SVD's rounding, far below any jitter.
    EXPECT_LT((F.R - T.R).norm(), 1e-12) << angle;
    EXPECT_LT((F.d - T.d).norm(), 1e-10) << angle;
    EXPECT_NEAR(F.R.determinant(), 1.0, 1e-12);
  }
  // a mirrored copy still gives a rotation (det +1), never a reflection
  HandPoints21 m = a;
  for (auto& v : m) v.x() = -v.x();
  EXPECT_NEAR(fitRigid(a, m).R.determinant(), 1.0, 1e-12);
  // coincident points: identity rotation, the translation between them
  const HandPoints21 z = zeroHandPoints();
  const RigidTransform I = fitRigid(z, z);
  EXPECT_LT((I.R - Mat3::Identity()).norm(), 1e-15);
}

TEST(HandKeys, NoiseFreeKeyIsSpecRuleOnThePause) {
  for (Hand side : {Hand::kRight, Hand::kLeft}) {
    const HandPoints21 shape = moved(test::canonicalHand(side), someTransform(0.7));
    HandShapeMean mean;
    for (double a : {0.0, 0.5, 1.0, 2.5}) ASSERT_TRUE(mean.add(moved(shape, someTransform(a))));
    const RigidTransform P = someTransform(-1.3);
    const HandPoints21 pauseMean = moved(shape, P);
    PauseShapeSum sum;
    for (int k = 0; k < 5; ++k) sum.add(pauseMean, shape);
    const PauseShape pause = sum.result();
    EXPECT_EQ(pause.n, 5u);
    EXPECT_NEAR(pause.scatter2, 0.0, 1e-9);
    const auto key = handKeyFromShape(*mean.shape(), mean.count(), pause, side, DualQuaternion::identity());
    ASSERT_TRUE(key.has_value());
    const RigidTransform rule = handFrameSpatial(pauseMean, side);
    const RigidTransform got = rigidFromDualQuat(*key);
    EXPECT_LT(angleDeg(got.R, rule.R), 1e-9);
    EXPECT_LT((got.d - rule.d).norm(), 1e-9);
  }
}

TEST(HandKeys, WithJitterTheKeyBeatsTheRuleOnThePauseMean) {
  // sigma 1 px on 21 points, 600 frames for the shape (40 s at 15 fps) and 40 for the pause: the
  // rule on the pause's mean is off by ~5.3 sigma / sqrt(40) = 0.84 deg RMS (hand_keys.hpp), the
  // shape's key by ~5.3 sigma / sqrt(600) = 0.22 deg RMS plus the 21-point fit's ~0.1 deg; the worst
  // of 20 trials of a 3-D error is about 2.2 x its RMS: ~0.5 deg against ~1.8 deg.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  const HandPoints21 truth = test::canonicalHand(Hand::kRight);
  auto noisy = [&](const HandPoints21& p) {
    HandPoints21 q = p;
    for (auto& v : q) v += Vec3(n(rng), n(rng), n(rng));
    return q;
  };
  double worstShape = 0, worstRule = 0;
  for (int trial = 0; trial < 20; ++trial) {
    HandShapeMean mean;
    for (int k = 0; k < 600; ++k) mean.add(noisy(moved(truth, someTransform(0.01 * k))));
    const RigidTransform P = someTransform(1.0 + 0.1 * trial);
    PauseShapeSum sum;
    for (int k = 0; k < 40; ++k) {
      const HandPoints21 f = noisy(moved(truth, P));
      sum.add(f, moved(f, fitRigid(f, truth)));
    }
    const PauseShape pause = sum.result();
    EXPECT_NEAR(std::sqrt(pause.scatter2), 1.0, 0.1);  // the jitter (the 6 rigid dof aligned away)
    const RigidTransform want = handFrameSpatial(moved(truth, P), Hand::kRight);
    const auto key = handKeyFromShape(*mean.shape(), mean.count(), pause, Hand::kRight, DualQuaternion::identity());
    ASSERT_TRUE(key.has_value()) << trial;  // the same shape passes the shape test
    worstShape = std::max(worstShape, angleDeg(rigidFromDualQuat(*key).R, want.R));
    worstRule = std::max(worstRule, angleDeg(handFrameSpatial(pause.mean, Hand::kRight).R, want.R));
  }
  EXPECT_LT(worstShape, 1.0);
  EXPECT_LT(worstShape, 0.7 * worstRule) << "rule on the pause mean: " << worstRule << " deg";
}

TEST(HandKeys, AHandThatChangedShapeFailsTheShapeTest) {
  // The recording's shape is an open hand; the pause holds a fist (fingertips 40 px toward the
  // palm). 0.5 px of jitter: the residual is ~100x the test's bound.
  std::mt19937_64 rng(9);
  std::normal_distribution<double> n(0.0, 0.5);
  const HandPoints21 open = test::canonicalHand(Hand::kRight);
  HandPoints21 fist = open;
  for (int tip : {8, 12, 16, 20}) fist[static_cast<std::size_t>(tip)] += Vec3(0, -40, 25);
  HandShapeMean mean;
  for (int k = 0; k < 50; ++k) {
    HandPoints21 q = open;
    for (auto& v : q) v += Vec3(n(rng), n(rng), n(rng));
    mean.add(q);
  }
  PauseShapeSum sum;
  for (int k = 0; k < 50; ++k) {
    HandPoints21 q = fist;
    for (auto& v : q) v += Vec3(n(rng), n(rng), n(rng));
    sum.add(q, q);
  }
  EXPECT_FALSE(handKeyFromShape(*mean.shape(), mean.count(), sum.result(), Hand::kRight, DualQuaternion::identity()));
}

TEST(HandKeys, BadInputsGiveNoKey) {
  const HandPoints21 a = test::canonicalHand(Hand::kRight);
  HandShapeMean mean;
  EXPECT_FALSE(mean.shape().has_value());
  HandPoints21 bad = a;
  bad[3].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(mean.add(bad).has_value());
  EXPECT_EQ(mean.count(), 0u);
  mean.add(a);
  mean.add(a);
  PauseShapeSum one;
  one.add(a, a);
  // one frame: no scatter to test against
  EXPECT_FALSE(handKeyFromShape(*mean.shape(), mean.count(), one.result(), Hand::kRight, DualQuaternion::identity()));
  // a degenerate shape (every point the same): the rule has no frame
  const HandPoints21 z = zeroHandPoints();
  PauseShapeSum zs;
  zs.add(z, z);
  zs.add(z, z);
  EXPECT_FALSE(handKeyFromShape(z, 5, zs.result(), Hand::kRight, DualQuaternion::identity()));
  PauseShape nan = zs.result();
  nan.mean[0].y() = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(handKeyFromShape(a, 5, nan, Hand::kRight, DualQuaternion::identity()));
}
