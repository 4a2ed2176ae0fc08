// Key rotations of KNOWN spherical four-bars, made by plain spherical geometry (two circles on
// the sphere intersected), independently of the synthesis library's position analysis
// (tests/synthesis/spherical_test.cpp, bench/bench_synthesis.cpp).
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <numbers>
#include <optional>

#include "dqm/synthesis/spherical.hpp"

namespace dqm::synthesis::test {

inline constexpr double kDeg = std::numbers::pi / 180;

inline Mat3 axisAngle(const Vec3& axis, double a) {
  return Eigen::AngleAxisd(a, axis.normalized()).toRotationMatrix();
}

/// The orthonormal frame (a, b', a x b') of two unit vectors (Gram-Schmidt), as columns.
inline Mat3 frameOf(const Vec3& a, const Vec3& b) {
  const Vec3 bp = (b - a.dot(b) * a).normalized();
  Mat3 F;
  F << a, bp, a.cross(bp);
  return F;
}

/// A spherical 4R: fixed axes u1, u2; crank arc a1 about u1, coupler arc beta, follower arc a2
/// about u2. At crank angle t the crank's moving axis is w1(t) = Rot(u1, t) w1(0); the follower's
/// w2 is the point at arc beta from w1 and a2 from u2 on side sigma (two circles on the sphere).
struct KnownSpherical {
  Vec3 u1, u2, w10;
  double a1, beta, a2;
  Vec3 w1(double t) const { return axisAngle(u1, t) * w10; }
  std::optional<Vec3> w2(double t, int sigma) const {
    const Vec3 p = w1(t);
    // w2 = x p + y u2 + z (p x u2): p . w2 = cos beta, u2 . w2 = cos a2, |w2| = 1
    const double g = p.dot(u2);
    const double det = 1 - g * g;
    const double x = (std::cos(beta) - g * std::cos(a2)) / det;
    const double y = (std::cos(a2) - g * std::cos(beta)) / det;
    const Vec3 n = p.cross(u2);
    const double z2 = (1 - (x * x + y * y + 2 * x * y * g)) / n.squaredNorm();
    if (z2 < 0) return std::nullopt;
    return Vec3(x * p + y * u2 + sigma * std::sqrt(z2) * n);
  }
  /// The coupler rotation at crank angle t relative to the one at t0 (the moving frame is the
  /// coupler's pose at t0), moved by the rotations G (fixed frame) and H (moving frame).
  std::optional<Mat3> key(double t, int sigma, double t0, const Mat3& G, const Mat3& H) const {
    const auto a = w2(t, sigma), b = w2(t0, sigma);
    if (!a || !b) return std::nullopt;
    return Mat3(G * frameOf(w1(t), *a) * frameOf(w1(t0), *b).transpose() * H);
  }
  /// The two dyads in the frames of key(): fixed axes G u, moving axes H^T (axis at t0).
  std::array<SphericalDyad, 2> dyads(int sigma, double t0, const Mat3& G, const Mat3& H) const {
    SphericalDyad d1, d2;
    d1.fixed_axis = G * u1;
    d1.moving_axis = H.transpose() * w1(t0);
    d1.arc = a1;
    d2.fixed_axis = G * u2;
    d2.moving_axis = H.transpose() * *w2(t0, sigma);
    d2.arc = a2;
    return {d1, d2};
  }
};

/// Ground 60 deg, crank 20, coupler 50, follower 45: s + l = 80 < 95, shortest the crank
/// (a crank-rocker).
inline KnownSpherical sphericalCrankRocker() {
  KnownSpherical k;
  k.u1 = Vec3::UnitZ();
  k.u2 = Vec3(std::sin(60 * kDeg), 0, std::cos(60 * kDeg));
  k.a1 = 20 * kDeg;
  k.beta = 50 * kDeg;
  k.a2 = 45 * kDeg;
  k.w10 = axisAngle(Vec3::UnitY(), k.a1) * Vec3::UnitZ();
  return k;
}

}  // namespace dqm::synthesis::test
