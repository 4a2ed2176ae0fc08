#include "dqm/geometry/quaternion.hpp"

#include <algorithm>
#include <string>

namespace dqm {

namespace {
void requireNonDegenerate(const Quaternion& q, const char* where) {
  if (!q.finite()) throw DegeneratePose(std::string(where) + ": quaternion is not finite");
  if (q.norm2() <= kDegenerateNorm2)
    throw DegeneratePose(std::string(where) + ": degenerate pose (|Q| ~ 0)");
}
}  // namespace

Quaternion Quaternion::normalized() const {
  requireNonDegenerate(*this, "Quaternion::normalized");
  return *this / norm();
}

Quaternion Quaternion::inverse() const {
  requireNonDegenerate(*this, "Quaternion::inverse");
  return conjugate() / norm2();
}

Quaternion quatFromAxisAngle(const Vec3& axis, double angle) {
  const double n = axis.norm();
  if (!std::isfinite(n) || !std::isfinite(angle))
    throw DegeneratePose("quatFromAxisAngle: axis or angle not finite");
  if (n == 0.0) {
    if (angle == 0.0) return Quaternion::identity();
    throw DegeneratePose("quatFromAxisAngle: zero axis with non-zero angle");
  }
  const double s = std::sin(0.5 * angle) / n;  // math (4.6)
  return {s * axis.x(), s * axis.y(), s * axis.z(), std::cos(0.5 * angle)};
}

AxisAngle axisAngle(const Quaternion& q_in) {
  Quaternion q = q_in.normalized();
  if (q.w < 0) q = -q;
  const double s = q.vec().norm();
  AxisAngle r;
  r.angle = 2.0 * std::atan2(s, q.w);  // robust at 0 and π, unlike acos
  if (s > 0) r.axis = q.vec() / s;
  return r;
}

Mat3 rotationMatrix(const Quaternion& q) {
  requireNonDegenerate(q, "rotationMatrix");
  const double x = q.x, y = q.y, z = q.z, w = q.w;
  const double s = 1.0 / q.norm2();
  Mat3 R;
  // math (2.13) (homogeneous form) divided by QQ*; entry (2,3) = 2(q2q3 - q4q1) (design §3 fix).
  R << (w * w + x * x - y * y - z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),  //
      2 * (x * y + w * z), (w * w - x * x + y * y - z * z), 2 * (y * z - w * x),    //
      2 * (x * z - w * y), 2 * (y * z + w * x), (w * w - x * x - y * y + z * z);
  return s * R;
}

Quaternion quatFromMatrix(const Mat3& R) {
  if (!R.allFinite()) throw DegeneratePose("quatFromMatrix: matrix not finite");
  const double t = R.trace();
  const double d0 = R(0, 0), d1 = R(1, 1), d2 = R(2, 2);
  Quaternion q;
  // Shepperd's method: pick the largest of 4w^2-1 = t, 4x^2-1 = 2R00 - t, ... for stability.
  const double m = std::max({t, d0, d1, d2});
  if (m == t) {
    const double r = std::sqrt(1.0 + t);
    const double s = 0.5 / r;
    q = {(R(2, 1) - R(1, 2)) * s, (R(0, 2) - R(2, 0)) * s, (R(1, 0) - R(0, 1)) * s, 0.5 * r};
  } else if (m == d0) {
    const double r = std::sqrt(std::max(0.0, 1.0 + d0 - d1 - d2));
    const double s = 0.5 / r;
    q = {0.5 * r, (R(0, 1) + R(1, 0)) * s, (R(0, 2) + R(2, 0)) * s, (R(2, 1) - R(1, 2)) * s};
  } else if (m == d1) {
    const double r = std::sqrt(std::max(0.0, 1.0 - d0 + d1 - d2));
    const double s = 0.5 / r;
    q = {(R(0, 1) + R(1, 0)) * s, 0.5 * r, (R(1, 2) + R(2, 1)) * s, (R(0, 2) - R(2, 0)) * s};
  } else {
    const double r = std::sqrt(std::max(0.0, 1.0 - d0 - d1 + d2));
    const double s = 0.5 / r;
    q = {(R(0, 2) + R(2, 0)) * s, (R(1, 2) + R(2, 1)) * s, 0.5 * r, (R(1, 0) - R(0, 1)) * s};
  }
  if (q.w < 0) q = -q;
  return q.normalized();
}

Vec3 rotate(const Quaternion& q, const Vec3& v) { return rotationMatrix(q) * v; }

}  // namespace dqm
