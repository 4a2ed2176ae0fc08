// dqmotion geometry: quaternions.
//
// STORAGE ORDER: q = (q1, q2, q3, q4) = (x, y, z, w), scalar LAST (math (2.2), design §3).
// Eigen's Quaterniond constructor takes (w, x, y, z); it is deliberately not used in this API.
// Products are Hamilton products. Quaternions are homogeneous where they encode rotations:
// q and s*q (s != 0, including s = -1) are the same rotation.
#pragma once

#include <array>
#include <cmath>

#include "dqm/geometry/types.hpp"

namespace dqm {

struct Quaternion {
  double x = 0, y = 0, z = 0, w = 1;

  constexpr Quaternion() = default;
  constexpr Quaternion(double x_, double y_, double z_, double w_) : x(x_), y(y_), z(z_), w(w_) {}
  /// Pure quaternion (v, 0).
  static Quaternion pure(const Vec3& v) { return {v.x(), v.y(), v.z(), 0.0}; }
  static constexpr Quaternion identity() { return {0, 0, 0, 1}; }
  static constexpr Quaternion zero() { return {0, 0, 0, 0}; }

  Vec3 vec() const { return {x, y, z}; }
  double operator[](int i) const { return i == 0 ? x : i == 1 ? y : i == 2 ? z : w; }
  double& operator[](int i) { return i == 0 ? x : i == 1 ? y : i == 2 ? z : w; }
  std::array<double, 4> array() const { return {x, y, z, w}; }

  double norm2() const { return x * x + y * y + z * z + w * w; }
  double norm() const { return std::sqrt(norm2()); }
  bool finite() const {
    return std::isfinite(x) && std::isfinite(y) && std::isfinite(z) && std::isfinite(w);
  }
  /// Conjugate Q* = (-x, -y, -z, w) (math §2.2).
  Quaternion conjugate() const { return {-x, -y, -z, w}; }
  /// Unit quaternion along this one; throws DegeneratePose if |q| ~ 0 or not finite.
  Quaternion normalized() const;
  /// Inverse Q* / (QQ*); throws DegeneratePose if |q| ~ 0.
  Quaternion inverse() const;
};

inline Quaternion operator+(const Quaternion& a, const Quaternion& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z, a.w + b.w};
}
inline Quaternion operator-(const Quaternion& a, const Quaternion& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z, a.w - b.w};
}
inline Quaternion operator-(const Quaternion& a) { return {-a.x, -a.y, -a.z, -a.w}; }
inline Quaternion operator*(double s, const Quaternion& a) {
  return {s * a.x, s * a.y, s * a.z, s * a.w};
}
inline Quaternion operator*(const Quaternion& a, double s) { return s * a; }
inline Quaternion operator/(const Quaternion& a, double s) { return (1.0 / s) * a; }

/// Hamilton product: (v1,s1)(v2,s2) = (s1 v2 + s2 v1 + v1 x v2, s1 s2 - v1.v2) (math (2.3)).
inline Quaternion operator*(const Quaternion& a, const Quaternion& b) {
  return {a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
          a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
          a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z};
}

/// Euclidean inner product of the 4-vectors.
inline double dot(const Quaternion& a, const Quaternion& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w;
}

/// Rotation by angle (radians) about a unit axis: (sin(θ/2) s, cos(θ/2)) (math (4.6)).
/// The axis is normalised here; a zero axis gives the identity only when angle == 0, else throws.
Quaternion quatFromAxisAngle(const Vec3& axis, double angle);

struct AxisAngle {
  Vec3 axis{0, 0, 1};  ///< unit axis; (0,0,1) for the identity
  double angle = 0;    ///< radians in [0, π]
};
/// Axis and angle of a (homogeneous) rotation quaternion; robust near 0 and π.
AxisAngle axisAngle(const Quaternion& q);

/// Rotation matrix of a homogeneous quaternion: math (2.13)'s matrix divided by QQ*
/// (design §3; eqn 2.4's entry (2,3) as printed has a sign typo). Throws DegeneratePose if |q| ~ 0.
Mat3 rotationMatrix(const Quaternion& q);

/// Unit quaternion (w >= 0) of a rotation matrix; robust branch on the largest of
/// (trace, R00, R11, R22) (Shepperd 1978). R is assumed orthonormal with det = +1;
/// a slightly non-orthonormal R gives the quaternion of its nearest rotation to first order.
Quaternion quatFromMatrix(const Mat3& R);

/// Rotate a vector: q v q* / (qq*).
Vec3 rotate(const Quaternion& q, const Vec3& v);

}  // namespace dqm
