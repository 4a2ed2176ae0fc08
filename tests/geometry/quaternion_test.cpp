#include <gtest/gtest.h>

#include "common/random_poses.hpp"

using namespace dqm;
using dqm::test::kEps;

TEST(Quaternion, StorageIsScalarLast) {
  const Quaternion q{1, 2, 3, 4};
  EXPECT_EQ(q.array(), (std::array<double, 4>{1, 2, 3, 4}));
  EXPECT_EQ(q[3], 4);
  EXPECT_EQ(Quaternion::identity().w, 1);
}

TEST(Quaternion, HamiltonProductBasis) {
  const Quaternion i{1, 0, 0, 0}, j{0, 1, 0, 0}, k{0, 0, 1, 0}, one{0, 0, 0, 1};
  auto eq = [](const Quaternion& a, const Quaternion& b) { return (a - b).norm() == 0; };
  EXPECT_TRUE(eq(i * j, k));
  EXPECT_TRUE(eq(j * k, i));
  EXPECT_TRUE(eq(k * i, j));
  EXPECT_TRUE(eq(i * i, -one));
  EXPECT_TRUE(eq(i * j * k, -one));
}

TEST(Quaternion, ProductIsAssociativeAndNormMultiplicative) {
  std::mt19937_64 rng(1);
  for (int n = 0; n < 1000; ++n) {
    const auto a = 3.0 * test::randomUnitQuaternion(rng), b = test::randomUnitQuaternion(rng),
               c = 0.5 * test::randomUnitQuaternion(rng);
    EXPECT_LT(((a * b) * c - a * (b * c)).norm(), 32 * kEps);
    EXPECT_NEAR((a * b).norm(), a.norm() * b.norm(), 16 * kEps);
    EXPECT_LT(((a * b).conjugate() - b.conjugate() * a.conjugate()).norm(), 16 * kEps);
  }
}

TEST(Quaternion, MatrixRoundTripOnRandomRotations) {
  std::mt19937_64 rng(2);
  for (int n = 0; n < 5000; ++n) {
    const Quaternion q = test::randomUnitQuaternion(rng);
    const Mat3 R = rotationMatrix(q);
    ASSERT_TRUE(isRotation(R, 1e-14));
    const Quaternion back = quatFromMatrix(R);
    // q and -q are the same rotation
    EXPECT_LT(std::min((back - q).norm(), (back + q).norm()), 1e-14);
    EXPECT_LT((rotationMatrix(back) - R).cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(Quaternion, MatrixOfHomogeneousQuaternionIsTheSameRotation) {
  std::mt19937_64 rng(3);
  for (int n = 0; n < 1000; ++n) {
    const Quaternion q = test::randomUnitQuaternion(rng);
    const double s = (n % 2 ? -1 : 1) * (0.01 + n * 0.01);
    EXPECT_LT((rotationMatrix(s * q) - rotationMatrix(q)).cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(Quaternion, MatrixNearHalfTurnsIsRobust) {
  // Rotations by ~π exercise the non-trace branches of the robust conversion.
  for (const Vec3& axis : {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 1, 1)}) {
    for (double eps : {0.0, 1e-12, 1e-8, 1e-4}) {
      const Quaternion q = quatFromAxisAngle(axis, M_PI - eps);
      const Mat3 R = rotationMatrix(q);
      const Quaternion back = quatFromMatrix(R);
      EXPECT_LT((rotationMatrix(back) - R).cwiseAbs().maxCoeff(), 1e-14);
      EXPECT_NEAR(back.norm(), 1.0, 4 * kEps);
    }
  }
}

TEST(Quaternion, RotationMatrixEntry23SignFix) {
  // design §3: entry (2,3) of eqn 2.4 must be 2(q2 q3 - q4 q1). A rotation of +90° about x takes
  // y to z, so R(1,2) (row 2, column 3 in 1-based terms) must be -1.
  const Mat3 R = rotationMatrix(quatFromAxisAngle(Vec3::UnitX(), M_PI / 2));
  EXPECT_NEAR(R(1, 2), -1.0, 1e-15);
  EXPECT_NEAR((R * Vec3::UnitY() - Vec3::UnitZ()).norm(), 0.0, 1e-15);
}

TEST(Quaternion, AxisAngleRoundTrip) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> ang(0.0, M_PI);
  for (int n = 0; n < 2000; ++n) {
    const Vec3 axis = test::randomVec(rng, 1).normalized();
    const double a = ang(rng);
    const AxisAngle aa = axisAngle(quatFromAxisAngle(axis, a));
    EXPECT_NEAR(aa.angle, a, 1e-12);
    if (a > 1e-6) {
      EXPECT_LT((aa.axis - axis).norm(), 1e-9);
    }
  }
  // identity, tiny and half-turn
  EXPECT_EQ(axisAngle(Quaternion::identity()).angle, 0.0);
  EXPECT_NEAR(axisAngle(quatFromAxisAngle(Vec3::UnitY(), 1e-9)).angle, 1e-9, 1e-20);
  EXPECT_NEAR(axisAngle(quatFromAxisAngle(Vec3::UnitY(), M_PI)).angle, M_PI, 1e-15);
}

TEST(Quaternion, DegenerateIsAClearError) {
  EXPECT_THROW(Quaternion::zero().normalized(), DegeneratePose);
  EXPECT_THROW(rotationMatrix(Quaternion{1e-13, 0, 0, 0}), DegeneratePose);
  EXPECT_THROW(rotationMatrix(Quaternion{NAN, 0, 0, 1}), DegeneratePose);
  EXPECT_THROW(quatFromAxisAngle(Vec3::Zero(), 1.0), DegeneratePose);
  EXPECT_NO_THROW(quatFromAxisAngle(Vec3::Zero(), 0.0));
  EXPECT_THROW(quatFromMatrix(Mat3::Constant(NAN)), DegeneratePose);
}

TEST(Quaternion, RotateAgreesWithSandwichProduct) {
  std::mt19937_64 rng(5);
  for (int n = 0; n < 1000; ++n) {
    const Quaternion q = 2.0 * test::randomUnitQuaternion(rng);
    const Vec3 v = test::randomVec(rng, 10);
    const Quaternion s = q * Quaternion::pure(v) * q.conjugate() / q.norm2();
    EXPECT_LT((rotate(q, v) - s.vec()).norm(), 1e-13);
  }
}
