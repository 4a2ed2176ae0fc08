#include "dqm/geometry/dual_quaternion.hpp"

#include <cmath>

#include <Eigen/LU>

namespace dqm {

Mat4 RigidTransform::matrix() const {
  Mat4 M = Mat4::Identity();
  M.topLeftCorner<3, 3>() = R;
  M.topRightCorner<3, 1>() = d;
  return M;
}

RigidTransform RigidTransform::fromMatrix(const Mat4& M) {
  return {M.topLeftCorner<3, 3>(), M.topRightCorner<3, 1>()};
}

RigidTransform operator*(const RigidTransform& a, const RigidTransform& b) {
  return {a.R * b.R, a.R * b.d + a.d};
}

bool isRotation(const Mat3& R, double tol) {
  if (!R.allFinite()) return false;
  return (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff() <= tol &&
         std::abs(R.determinant() - 1.0) <= tol;
}

DualQuaternion DualQuaternion::fromArray(std::span<const double, 8> a) {
  return {{a[0], a[1], a[2], a[3]}, {a[4], a[5], a[6], a[7]}};
}

std::array<double, 8> DualQuaternion::array() const {
  return {real.x, real.y, real.z, real.w, dual.x, dual.y, dual.z, dual.w};
}

double DualQuaternion::pluckerResidual() const {
  const double n2 = real.norm2();
  if (!(n2 > kDegenerateNorm2)) throw DegeneratePose("pluckerResidual: degenerate pose (|Q| ~ 0)");
  return dot(real, dual) / n2;
}

DualQuaternion DualQuaternion::normalized() const {
  if (!finite()) throw DegeneratePose("DualQuaternion::normalized: not finite");
  const double n2 = real.norm2();
  if (n2 <= kDegenerateNorm2) throw DegeneratePose("DualQuaternion::normalized: |Q| ~ 0");
  const double n = std::sqrt(n2);
  const Quaternion q = real / n;
  const Quaternion q0 = dual / n;
  // Remove the component of Q0 along Q (Plücker projection); keeps d = (Q0Q* - QQ0*)/QQ* unchanged.
  return {q, q0 - dot(q, q0) * q};
}

DualQuaternion dualQuatFromRotationTranslation(const Quaternion& q, const Vec3& d) {
  return {q, 0.5 * (Quaternion::pure(d) * q)};  // math (2.7)
}

DualQuaternion dualQuatFromRigid(const Mat3& R, const Vec3& d) {
  return dualQuatFromRotationTranslation(quatFromMatrix(R), d);
}

DualQuaternion dualQuatFromRigid(const RigidTransform& T) { return dualQuatFromRigid(T.R, T.d); }

Vec3 translation(const DualQuaternion& q) {
  const double n2 = q.real.norm2();
  if (!q.finite()) throw DegeneratePose("translation: pose not finite");
  if (n2 <= kDegenerateNorm2) throw DegeneratePose("translation: degenerate pose (|Q| ~ 0)");
  // math (2.8): d = (Q0 Q* - Q Q0*) / (Q Q*)
  const Quaternion t = q.dual * q.real.conjugate() - q.real * q.dual.conjugate();
  return t.vec() / n2;
}

Vec3 translationSeedEqn26AsPrinted(const DualQuaternion& q) {
  const double S2 = q.real.norm2();
  const double Q1 = q.real.x, Q2 = q.real.y, Q3 = q.real.z, Q4 = q.real.w;
  const double P1 = q.dual.x, P2 = q.dual.y, P3 = q.dual.z, P4 = q.dual.w;
  // math (2.6) exactly as printed (returns -d; design §3)
  return (2.0 / S2) * Vec3(P4 * Q1 - P1 * Q4 + P2 * Q3 - P3 * Q2,  //
                           P4 * Q2 - P2 * Q4 + P3 * Q1 - P1 * Q3,  //
                           P4 * Q3 - P3 * Q4 + P1 * Q2 - P2 * Q1);
}

RigidTransform rigidFromDualQuat(const DualQuaternion& q) {
  return {rotationMatrix(q.real), translation(q)};
}

DualQuaternion alignedTo(const DualQuaternion& reference, const DualQuaternion& b) {
  return dot(reference.real, b.real) < 0 ? -b : b;
}

void alignSigns(std::span<DualQuaternion> poses) {
  for (std::size_t i = 1; i < poses.size(); ++i) poses[i] = alignedTo(poses[i - 1], poses[i]);
}

}  // namespace dqm
