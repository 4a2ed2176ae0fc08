#include <gtest/gtest.h>

#include "common/random_poses.hpp"

using namespace dqm;

namespace {
double maxAbs(const Mat3& a, const Mat3& b) { return (a - b).cwiseAbs().maxCoeff(); }
}  // namespace

TEST(DualQuaternion, StorageOrder) {
  const auto q = DualQuaternion::fromArray(std::array<double, 8>{1, 2, 3, 4, 5, 6, 7, 8});
  EXPECT_EQ(q.real.w, 4);
  EXPECT_EQ(q.dual.x, 5);
  EXPECT_EQ(q[7], 8);
  EXPECT_EQ(q.array(), (std::array<double, 8>{1, 2, 3, 4, 5, 6, 7, 8}));
}

TEST(DualQuaternion, RigidRoundTripOnRandomTransforms) {
  std::mt19937_64 rng(10);
  for (int n = 0; n < 5000; ++n) {
    const double scale = n < 2500 ? 1.0 : 1000.0;
    const RigidTransform T = test::randomRigid(rng, scale);
    const DualQuaternion q = dualQuatFromRigid(T);
    // built poses satisfy the Plücker condition and are unit
    EXPECT_LT(std::abs(q.pluckerResidual()), 1e-15 * scale);
    EXPECT_NEAR(q.real.norm(), 1.0, 1e-15);
    const RigidTransform back = rigidFromDualQuat(q);
    ASSERT_TRUE(isRotation(back.R, 1e-14));
    EXPECT_LT(maxAbs(back.R, T.R), 1e-14);
    EXPECT_LT((back.d - T.d).norm(), 1e-14 * scale * 4);
    // 4x4 round trip
    const RigidTransform viaM = RigidTransform::fromMatrix(back.matrix());
    EXPECT_EQ(viaM.matrix(), back.matrix());
    EXPECT_EQ(back.matrix()(3, 3), 1.0);
    EXPECT_EQ(back.matrix().row(3).head<3>().norm(), 0.0);
  }
}

TEST(DualQuaternion, HomogeneousInputIsAValidPose) {
  std::mt19937_64 rng(11);
  for (int n = 0; n < 2000; ++n) {
    const DualQuaternion q = test::randomPose(rng);
    const DualQuaternion s = test::randomScale(rng, q);
    const RigidTransform a = rigidFromDualQuat(q), b = rigidFromDualQuat(s);
    EXPECT_LT(maxAbs(a.R, b.R), 1e-14);
    EXPECT_LT((a.d - b.d).norm(), 1e-12);
    const DualQuaternion u = s.normalized();
    EXPECT_NEAR(u.real.norm(), 1.0, 1e-15);
    EXPECT_LT(std::abs(dot(u.real, u.dual)), 1e-12);
  }
}

TEST(DualQuaternion, TranslationWithoutPluckerCondition) {
  // eqn 2.8 recovers d even when Q . Q0 != 0 (math §2.2): adding a multiple of Q to Q0 leaves d.
  std::mt19937_64 rng(12);
  for (int n = 0; n < 1000; ++n) {
    const DualQuaternion q = test::randomPose(rng, 100);
    DualQuaternion bent = q;
    bent.dual = bent.dual + 0.3 * q.real;
    EXPECT_GT(std::abs(bent.pluckerResidual()), 0.1);
    EXPECT_LT((translation(bent) - translation(q)).norm(), 1e-12);
    // normalisation projects it back onto the Plücker quadric without moving d
    const DualQuaternion u = bent.normalized();
    EXPECT_LT(std::abs(u.pluckerResidual()), 1e-14);
    EXPECT_LT((translation(u) - translation(q)).norm(), 1e-12);
  }
}

TEST(DualQuaternion, SeedEqn26AsPrintedReturnsMinusD) {
  // design §3 sign fix: eqn 2.6 as printed is -d; eqn 2.8 is d.
  std::mt19937_64 rng(13);
  for (int n = 0; n < 1000; ++n) {
    const RigidTransform T = test::randomRigid(rng, 50);
    const DualQuaternion q = 1.7 * dualQuatFromRigid(T);
    EXPECT_LT((translationSeedEqn26AsPrinted(q) + T.d).norm(), 1e-12);
    EXPECT_LT((translation(q) - T.d).norm(), 1e-12);
  }
}

TEST(DualQuaternion, ProductComposesRigidTransforms) {
  std::mt19937_64 rng(14);
  for (int n = 0; n < 2000; ++n) {
    const RigidTransform A = test::randomRigid(rng, 100), B = test::randomRigid(rng, 100);
    const DualQuaternion p = dualQuatFromRigid(A) * dualQuatFromRigid(B);
    const RigidTransform AB = A * B, got = rigidFromDualQuat(p);
    EXPECT_LT(maxAbs(got.R, AB.R), 1e-13);
    EXPECT_LT((got.d - AB.d).norm(), 1e-11);
    // the conjugate is the inverse pose
    const DualQuaternion qa = dualQuatFromRigid(A);
    const RigidTransform inv = rigidFromDualQuat(qa.conjugate());
    EXPECT_LT(maxAbs(inv.R, A.inverse().R), 1e-13);
    EXPECT_LT((inv.d - A.inverse().d).norm(), 1e-11);
  }
}

TEST(DualQuaternion, PointTransformByCombinedConjugate) {
  // p' = Q^ (1 + eps p) Q^ combined-conjugate gives R p + d for a unit pose.
  std::mt19937_64 rng(15);
  for (int n = 0; n < 500; ++n) {
    const RigidTransform T = test::randomRigid(rng, 10);
    const DualQuaternion q = dualQuatFromRigid(T);
    const Vec3 p = test::randomVec(rng, 10);
    const DualQuaternion P{Quaternion::identity(), Quaternion::pure(p)};
    const DualQuaternion r = q * P * q.combinedConjugate();
    EXPECT_LT((r.dual.vec() - T.apply(p)).norm(), 1e-12);
  }
}

TEST(DualQuaternion, AlignSignsMakesSuccessiveRealPartsAgree) {
  std::mt19937_64 rng(16);
  std::vector<DualQuaternion> poses, flipped;
  for (int n = 0; n < 200; ++n) {
    const DualQuaternion q = dualQuatFromRotationTranslation(
        quatFromAxisAngle(Vec3(0.2, 1, 0.1), 0.05 * n), Vec3(n, 0, 0));
    poses.push_back(q);
    flipped.push_back((rng() & 1) ? -q : q);
  }
  alignSigns(flipped);
  for (std::size_t i = 1; i < flipped.size(); ++i)
    EXPECT_GE(dot(flipped[i].real, flipped[i - 1].real), 0);
  // the whole sequence now equals the original up to one global sign
  const double s = dot(flipped[0].real, poses[0].real) > 0 ? 1 : -1;
  for (std::size_t i = 0; i < poses.size(); ++i)
    for (int k = 0; k < 8; ++k) EXPECT_EQ(flipped[i][k], s * poses[i][k]);
}

TEST(DualQuaternion, DegeneratePoseIsAClearError) {
  DualQuaternion z{Quaternion::zero(), Quaternion{1, 2, 3, 0}};
  EXPECT_THROW(rigidFromDualQuat(z), DegeneratePose);
  EXPECT_THROW(z.normalized(), DegeneratePose);
  EXPECT_THROW(z.pluckerResidual(), DegeneratePose);
  DualQuaternion n{Quaternion{0, 0, 0, 1}, Quaternion{INFINITY, 0, 0, 0}};
  EXPECT_THROW(translation(n), DegeneratePose);
}
