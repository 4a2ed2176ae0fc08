#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/random_poses.hpp"
#include "common/synthetic_landmarks.hpp"
#include "dqm/capture/hand_pose.hpp"

using namespace dqm;
using namespace dqm::capture;

namespace {
const Mat3 kMirror = Eigen::Vector3d(-1, 1, 1).asDiagonal();

WorldFrame frameWith(const RigidTransform& T, Hand side, bool body = true) {
  test::FrameSpec s;
  if (body) s.body = test::standingBody();
  (side == Hand::kRight ? s.right_hand : s.left_hand) = test::handInWorld(T, side);
  return toWorld(test::makeFrame(s));
}

double rotationAngleBetween(const Mat3& A, const Mat3& B) {
  const double c = ((A.transpose() * B).trace() - 1.0) / 2.0;
  return std::acos(std::clamp(c, -1.0, 1.0));
}

void expectUnitRigid(const DualQuaternion& q) {
  EXPECT_NEAR(q.real.norm(), 1.0, 1e-12);
  EXPECT_NEAR(dot(q.real, q.dual), 0.0, 1e-9);
  EXPECT_TRUE(q.finite());
}
}  // namespace

TEST(HandPose, PalmFacingCameraFingersUpIsIdentity) {
  // design §3 / math §3.1: "y-axis pointing up at no rotation", both hands, both modes.
  const RigidTransform T{Mat3::Identity(), Vec3(-100, 50, 20)};
  for (Hand side : {Hand::kRight, Hand::kLeft}) {
    const WorldFrame w = frameWith(T, side);
    const PoseResult sp = handPose(w, side, Space::kSpatial);
    ASSERT_TRUE(sp.ok()) << toString(sp.status);
    const RigidTransform S = rigidFromDualQuat(*sp.pose);
    EXPECT_LT((S.R - Mat3::Identity()).norm(), 1e-12);
    EXPECT_LT((S.d - T.d).norm(), 1e-9);  // d = P9
    expectUnitRigid(*sp.pose);

    const PoseResult pl = handPose(w, side, Space::kPlanar);
    ASSERT_TRUE(pl.ok());
    const RigidTransform P = rigidFromDualQuat(*pl.pose);
    EXPECT_LT((P.R - Mat3::Identity()).norm(), 1e-12);
    EXPECT_LT((P.d - Vec3(-100, 50 - 90, 0)).norm(), 1e-9);  // d = (P0x, P0y, 0)
    expectUnitRigid(*pl.pose);
  }
}

TEST(HandPose, SpatialRecoversRandomRigidMotions) {
  std::mt19937_64 rng(42);
  for (int n = 0; n < 200; ++n) {
    RigidTransform T = test::randomRigid(rng, 200.0);
    for (Hand side : {Hand::kRight, Hand::kLeft}) {
      const PoseResult r = handPose(frameWith(T, side), side, Space::kSpatial);
      ASSERT_TRUE(r.ok());
      const RigidTransform S = rigidFromDualQuat(*r.pose);
      // Rounding through normalised coordinates: ~1e-16 relative on 300 px lengths.
      EXPECT_LT((S.R - T.R).norm(), 1e-10);
      EXPECT_LT((S.d - T.d).norm(), 1e-9);
      EXPECT_TRUE(isRotation(S.R, 1e-12));
      expectUnitRigid(*r.pose);
    }
  }
}

TEST(HandPose, LeftAndRightHandsMirrorEachOther) {
  // A right hand mirrored in the y-z plane (x -> -x) is a left hand; its frame is M R M, d -> M d.
  std::mt19937_64 rng(7);
  for (int n = 0; n < 100; ++n) {
    const RigidTransform T = test::randomRigid(rng, 200.0);
    test::HandPoints right = test::handInWorld(T, Hand::kRight);
    test::HandPoints left = right;
    for (auto& p : left) p = kMirror * p;
    const RigidTransform R1 = handFrameSpatial(right, Hand::kRight);
    const RigidTransform L1 = handFrameSpatial(left, Hand::kLeft);
    EXPECT_LT((L1.R - kMirror * R1.R * kMirror).norm(), 1e-12);
    EXPECT_LT((L1.d - kMirror * R1.d).norm(), 1e-12);
    EXPECT_TRUE(isRotation(L1.R, 1e-12));
    // Reading the mirrored points with the right-hand rule would give a left-handed answer,
    // which the rule avoids: its x axis would point the other way.
    const RigidTransform wrong = handFrameSpatial(left, Hand::kRight);
    EXPECT_GT((wrong.R.col(0) - L1.R.col(0)).norm(), 1.9);
    // Planar frames mirror to the rotation by the opposite angle: M Rz(a) M = Rz(-a).
    const PoseResult pr = handPosePlanar(right), pl = handPosePlanar(left);
    ASSERT_TRUE(pr.ok() && pl.ok());
    const Mat3 Rr = rigidFromDualQuat(*pr.pose).R, Rl = rigidFromDualQuat(*pl.pose).R;
    EXPECT_LT((Rl - kMirror * Rr * kMirror).norm(), 1e-12);
  }
}

TEST(HandPose, PlanarIsTheRotationAboutZOfTheWristToKnuckleLine) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), tilt(-0.8, 0.8);
  for (int n = 0; n < 200; ++n) {
    const double theta = angle(rng);
    // In-plane rotation only: the planar frame is exactly Rz(theta).
    RigidTransform T{test::rotationAbout({0, 0, 1}, theta), test::randomVec(rng, 150)};
    PoseResult r = handPose(frameWith(T, Hand::kRight), Hand::kRight, Space::kPlanar);
    ASSERT_TRUE(r.ok());
    RigidTransform P = rigidFromDualQuat(*r.pose);
    EXPECT_LT((P.R - T.R).norm(), 1e-10);
    const Vec3 p0 = T.apply(test::canonicalRightHand()[0]);
    EXPECT_LT((P.d - Vec3(p0.x(), p0.y(), 0)).norm(), 1e-9);
    // With a tilt out of the image plane, the angle is that of the projected P9 - P0.
    T.R = test::rotationAbout({0, 0, 1}, theta) * test::rotationAbout({1, 0, 0}, tilt(rng));
    r = handPose(frameWith(T, Hand::kRight), Hand::kRight, Space::kPlanar);
    ASSERT_TRUE(r.ok());
    P = rigidFromDualQuat(*r.pose);
    const Vec3 y = T.R.col(1);
    const double expected = std::atan2(-y.x(), y.y());
    EXPECT_LT((P.R - test::rotationAbout({0, 0, 1}, expected)).norm(), 1e-10);
    EXPECT_NEAR(P.d.z(), 0.0, 0.0);
    EXPECT_EQ(r.pose->real.x, 0.0);
    EXPECT_EQ(r.pose->real.y, 0.0);
  }
}

TEST(HandPose, NoisyLandmarksStayCloseToTheTruth) {
  // 0.5 px of noise on 30 px (P9-P10) and 22 px (P5-P9) baselines: per-frame angle errors of order
  // sigma * sqrt(2) / 22 ~ 0.03 rad; the bounds below are ~5 sigma.
  std::mt19937_64 rng(11);
  const double sigma = 0.5;
  double sum_angle = 0, max_angle = 0, max_d = 0;
  const int n = 500;
  for (int k = 0; k < n; ++k) {
    const RigidTransform T = test::randomRigid(rng, 150.0);
    test::FrameSpec s;
    s.body = test::standingBody();
    s.right_hand = test::handInWorld(T, Hand::kRight);
    LandmarkFrame f = test::makeFrame(s);
    test::addNoise(f, rng, sigma);
    const PoseResult r = handPose(toWorld(f), Hand::kRight, Space::kSpatial);
    ASSERT_TRUE(r.ok());
    const RigidTransform S = rigidFromDualQuat(*r.pose);
    const double a = rotationAngleBetween(S.R, T.R);
    sum_angle += a;
    max_angle = std::max(max_angle, a);
    max_d = std::max(max_d, (S.d - T.d).norm());
  }
  EXPECT_LT(sum_angle / n, 0.05);
  EXPECT_LT(max_angle, 0.2);
  EXPECT_LT(max_d, 5 * sigma * std::sqrt(3.0) * std::sqrt(2.0));
}

TEST(HandPose, DegenerateAndMissingInputsAreMarkedNeverNaN) {
  const RigidTransform T{Mat3::Identity(), Vec3(10, 20, 30)};
  test::HandPoints h = test::handInWorld(T, Hand::kRight);

  test::HandPoints coincident = h;
  coincident[hand::kMiddlePip] = coincident[hand::kMiddleMcp];
  EXPECT_EQ(handPoseSpatial(coincident, Hand::kRight).status, FrameStatus::kDegenerate);

  test::HandPoints collinear = h;  // index MCP on the line of the middle finger
  collinear[hand::kIndexMcp] = h[hand::kMiddleMcp] + 2.0 * (h[hand::kMiddlePip] - h[hand::kMiddleMcp]);
  EXPECT_EQ(handPoseSpatial(collinear, Hand::kRight).status, FrameStatus::kDegenerate);
  EXPECT_FALSE(handPoseSpatial(collinear, Hand::kRight).pose);
  EXPECT_THROW(handFrameSpatial(collinear, Hand::kRight), DegeneratePose);

  test::HandPoints samePoint = h;
  samePoint[hand::kIndexMcp] = samePoint[hand::kMiddleMcp];
  EXPECT_EQ(handPoseSpatial(samePoint, Hand::kLeft).status, FrameStatus::kDegenerate);

  test::HandPoints flat = h;
  flat[hand::kWrist] = flat[hand::kMiddleMcp] + Vec3(0, 0, 50);  // wrist straight behind P9
  EXPECT_EQ(handPosePlanar(flat).status, FrameStatus::kDegenerate);

  test::HandPoints nan = h;
  nan[hand::kIndexMcp].x() = std::nan("");
  EXPECT_EQ(handPoseSpatial(nan, Hand::kRight).status, FrameStatus::kNonFinite);
  EXPECT_TRUE(handPosePlanar(nan).ok());  // planar uses P0 and P9 only
  nan[hand::kWrist].y() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(handPosePlanar(nan).status, FrameStatus::kNonFinite);

  test::HandPoints unrelated = h;
  unrelated[hand::kPinkyTip].z() = std::nan("");
  EXPECT_TRUE(handPoseSpatial(unrelated, Hand::kRight).ok());

  // All landmarks at one point (a collapsed detection).
  test::HandPoints one;
  one.fill(Vec3(5, 5, 5));
  EXPECT_EQ(handPoseSpatial(one, Hand::kRight).status, FrameStatus::kDegenerate);
  EXPECT_EQ(handPosePlanar(one).status, FrameStatus::kDegenerate);

  // Missing hand, and a spatial hand without a body (no depth).
  const WorldFrame w = frameWith(T, Hand::kRight, /*body=*/false);
  EXPECT_EQ(handPose(w, Hand::kLeft, Space::kSpatial).status, FrameStatus::kMissingHand);
  EXPECT_EQ(handPose(w, Hand::kRight, Space::kSpatial).status, FrameStatus::kMissingDepth);
  EXPECT_TRUE(handPose(w, Hand::kRight, Space::kPlanar).ok());
  PoseOptions allow;
  allow.allow_hand_without_pose = true;
  const PoseResult r = handPose(w, Hand::kRight, Space::kSpatial, allow);
  ASSERT_TRUE(r.ok());
  const RigidTransform S = rigidFromDualQuat(*r.pose);
  EXPECT_LT((S.R - Mat3::Identity()).norm(), 1e-12);  // orientation exact
  EXPECT_NEAR(S.d.x(), 10, 1e-9);
  EXPECT_NEAR(S.d.z(), 0.0, 1e-9);  // depth relative to the hand's wrist (P9 level with P0)
}

TEST(HandPose, RandomGarbageNeverGivesNaN) {
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> pick(0, 5), idx(0, 20);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int n = 0; n < 2000; ++n) {
    test::HandPoints h;
    for (auto& p : h) p = Vec3(u(rng), u(rng), u(rng)) * std::pow(10.0, 3 * u(rng));
    // Collapse some points onto others, or poison them.
    for (int k = 0; k < 3; ++k) {
      const int a = idx(rng), b = idx(rng);
      switch (pick(rng)) {
        case 0: h[a] = h[b]; break;
        case 1: h[a].x() = std::nan(""); break;
        case 2: h[a] = h[b] + 1e-9 * Vec3(u(rng), u(rng), u(rng)); break;
        default: break;
      }
    }
    for (Hand side : {Hand::kRight, Hand::kLeft}) {
      const PoseResult r = handPoseSpatial(h, side);
      EXPECT_EQ(r.ok(), r.pose.has_value());
      if (r.pose) {
        EXPECT_TRUE(r.pose->finite());
      }
    }
    const PoseResult p = handPosePlanar(h);
    if (p.pose) {
      EXPECT_TRUE(p.pose->finite());
    }
  }
}
