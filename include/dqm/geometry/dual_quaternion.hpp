// dqmotion geometry: dual quaternions Q^ = Q + eps Q0 and rigid transforms (R, d).
//
// STORAGE ORDER: 8 numbers (Q1, Q2, Q3, Q4, Q0_1, Q0_2, Q0_3, Q0_4): the real part Q then the dual
// part Q0, each scalar LAST (x, y, z, w) (math (2.2), (2.5); design §3).
// Dual quaternions are HOMOGENEOUS: Q need not be unit, and s*Q^ (s != 0, s = -1 included) is the
// same pose. A rigid pose satisfies the Plücker condition Q . Q0 = 0.
// A rigid transform maps p to R p + d (the moving frame M seen from the fixed frame W).
#pragma once

#include <array>
#include <span>
#include <vector>

#include "dqm/geometry/quaternion.hpp"

namespace dqm {

struct RigidTransform {
  Mat3 R = Mat3::Identity();
  Vec3 d = Vec3::Zero();

  static RigidTransform identity() { return {}; }
  /// 4x4 homogeneous matrix [R d; 0 0 0 1].
  Mat4 matrix() const;
  /// From a 4x4 matrix; the bottom row must be (0,0,0,1) and R a rotation (not checked here;
  /// use isRotation()).
  static RigidTransform fromMatrix(const Mat4& M);
  Vec3 apply(const Vec3& p) const { return R * p + d; }
  RigidTransform inverse() const { return {R.transpose(), -(R.transpose() * d)}; }
};
/// a ∘ b: first b, then a.
RigidTransform operator*(const RigidTransform& a, const RigidTransform& b);
/// True if R is orthonormal with det +1 to within tol.
bool isRotation(const Mat3& R, double tol = 1e-9);

struct DualQuaternion {
  Quaternion real = Quaternion::identity();  ///< Q
  Quaternion dual = Quaternion::zero();      ///< Q0

  static DualQuaternion identity() { return {}; }
  /// From 8 numbers in storage order (Q1..Q4, Q0_1..Q0_4).
  static DualQuaternion fromArray(std::span<const double, 8> a);
  std::array<double, 8> array() const;
  double operator[](int i) const { return i < 4 ? real[i] : dual[i - 4]; }
  double& operator[](int i) { return i < 4 ? real[i] : dual[i - 4]; }

  bool finite() const { return real.finite() && dual.finite(); }
  /// Quaternion conjugate Q* + eps Q0*.
  DualQuaternion conjugate() const { return {real.conjugate(), dual.conjugate()}; }
  /// Dual-number conjugate Q - eps Q0.
  DualQuaternion dualConjugate() const { return {real, -dual}; }
  /// Both conjugates: Q* - eps Q0*.
  DualQuaternion combinedConjugate() const { return {real.conjugate(), -dual.conjugate()}; }
  /// Plücker residual (Q . Q0) / (Q . Q): zero for a rigid pose, scale-invariant.
  double pluckerResidual() const;
  /// Unit dual quaternion of the same pose: Q/|Q| and Q0 with its component along Q removed,
  /// so that |Q| = 1 and Q . Q0 = 0. Throws DegeneratePose if |Q| ~ 0 or not finite.
  DualQuaternion normalized() const;
};

inline DualQuaternion operator+(const DualQuaternion& a, const DualQuaternion& b) {
  return {a.real + b.real, a.dual + b.dual};
}
inline DualQuaternion operator-(const DualQuaternion& a, const DualQuaternion& b) {
  return {a.real - b.real, a.dual - b.dual};
}
inline DualQuaternion operator-(const DualQuaternion& a) { return {-a.real, -a.dual}; }
inline DualQuaternion operator*(double s, const DualQuaternion& a) {
  return {s * a.real, s * a.dual};
}
/// Dual quaternion product (A + eps A0)(B + eps B0) = AB + eps (A B0 + A0 B): composition of poses,
/// a * b = first b, then a.
inline DualQuaternion operator*(const DualQuaternion& a, const DualQuaternion& b) {
  return {a.real * b.real, a.real * b.dual + a.dual * b.real};
}

/// (R, d) -> Q^: Q from R (robust), Q0 = 1/2 d Q (math (2.7); d a pure quaternion).
DualQuaternion dualQuatFromRigid(const RigidTransform& T);
DualQuaternion dualQuatFromRigid(const Mat3& R, const Vec3& d);
DualQuaternion dualQuatFromRotationTranslation(const Quaternion& q, const Vec3& d);
/// Q^ -> (R, d): R from eqn 2.13 / QQ*, d = (Q0 Q* - Q Q0*) / (QQ*) (math (2.8), design §3).
/// Works for homogeneous, non-Plücker input. Throws DegeneratePose if |Q| ~ 0.
RigidTransform rigidFromDualQuat(const DualQuaternion& q);
/// d alone, math (2.8).
Vec3 translation(const DualQuaternion& q);
/// The translation exactly as math (2.6) is PRINTED. It returns -d (design §3); kept only so a
/// test can pin the sign fix and the seed .txt importer can undo it. Do not use for poses.
Vec3 translationSeedEqn26AsPrinted(const DualQuaternion& q);

/// Flip signs (real and dual together) so that Q_i . Q_{i-1} >= 0 along the sequence (design §3).
void alignSigns(std::span<DualQuaternion> poses);
/// Flip b if needed so that a.real . b.real >= 0.
DualQuaternion alignedTo(const DualQuaternion& reference, const DualQuaternion& b);

}  // namespace dqm
