// Key positions of KNOWN planar four-bars, generated here by plain geometry (circle-circle and
// circle-line intersections), independently of the synthesis library's own position analysis.
#pragma once

#include <cmath>
#include <optional>
#include <vector>

#include "dqm/synthesis/planar.hpp"

namespace dqm::synthesis::test {

inline Vec2 unit(double a) {
  return {std::cos(a), std::sin(a)};
}
inline double angleOf(const Vec2& v) {
  return std::atan2(v.y(), v.x());
}
inline Vec2 rot(double a, const Vec2& p) {
  return {std::cos(a) * p.x() - std::sin(a) * p.y(), std::sin(a) * p.x() + std::cos(a) * p.y()};
}

/// The point at distance r1 from c1 and r2 from c2 on the side sigma of c1 -> c2.
inline std::optional<Vec2> circleCircle(const Vec2& c1, double r1, const Vec2& c2, double r2,
                                        int sigma) {
  const double D = (c2 - c1).norm();
  const double a = (r1 * r1 - r2 * r2 + D * D) / (2 * D);
  const double h2 = r1 * r1 - a * a;
  if (h2 < 0) return std::nullopt;
  const Vec2 u = (c2 - c1) / D;
  return c1 + a * u + sigma * std::sqrt(h2) * Vec2(-u.y(), u.x());
}

/// The coupler pose that puts its points m1, m2 (frame M) at P1, P2 (|P2 - P1| = |m2 - m1|).
inline PlanarPose poseFromPoints(const Vec2& P1, const Vec2& P2, const Vec2& m1, const Vec2& m2) {
  const double th = angleOf(P2 - P1) - angleOf(m2 - m1);
  return {th, P1 - rot(th, m1)};
}

/// A similarity of the whole picture: x -> s R(a) x + c (poses: frame M scaled with it).
struct Similarity {
  double s = 1, a = 0;
  Vec2 c = Vec2::Zero();
  Vec2 point(const Vec2& x) const { return s * rot(a, x) + c; }
  PlanarPose pose(const PlanarPose& p) const { return {p.theta + a, point(p.d)}; }
};

struct Known4R {
  Vec2 f1, f2, m1, m2;
  double L1, L2;
  /// The keys at crank angles t with assembly branches sigma; empty optional where it cannot
  /// assemble.
  std::optional<PlanarPose> at(double t, int sigma) const {
    const Vec2 P1 = f1 + L1 * unit(t);
    const auto P2 = circleCircle(P1, (m2 - m1).norm(), f2, L2, sigma);
    if (!P2) return std::nullopt;
    return poseFromPoints(P1, *P2, m1, m2);
  }
  Known4R scaled(const Similarity& S) const {
    return {S.point(f1), S.point(f2), S.s * m1, S.s * m2, S.s * L1, S.s * L2};
  }
  FourBar linkage() const {
    Dyad a, b;
    a.type = b.type = DyadType::kRR;
    a.fixed_pivot = f1, a.moving_pivot = m1, a.length = L1;
    b.fixed_pivot = f2, b.moving_pivot = m2, b.length = L2;
    return {a, b};
  }
};

/// A crank-rocker (Grashof: s + l = 1 + 3.04 < 3 + 2.5), scaled to pixel-like sizes.
inline Known4R crankRocker(const Similarity& S = {120, 0.2, Vec2(200, -50)}) {
  Known4R k{{0, 0}, {3, 0.5}, {0.5, -0.8}, Vec2(0.5, -0.8) + 3 * unit(0.3), 1.0, 2.5};
  return k.scaled(S);
}

/// Slider-crank: crank (f1, L1, m1), slider pin m2 on the line a + s u.
struct KnownSliderCrank {
  Vec2 f1, m1, m2, a, u;
  double L1;
  std::optional<PlanarPose> at(double t, int sigma) const {
    const Vec2 P1 = f1 + L1 * unit(t);
    const double b = (m2 - m1).norm();
    const Vec2 q = P1 - a;
    const double along = u.dot(q), perp2 = q.squaredNorm() - along * along;
    if (b * b < perp2) return std::nullopt;
    const Vec2 P2 = a + (along + sigma * std::sqrt(b * b - perp2)) * u;
    return poseFromPoints(P1, P2, m1, m2);
  }
};

/// Inverted slider-crank: crank (f1, L1, m1); the coupler's line through m1 of direction uM
/// (frame M) slides through the fixed pivot f2.
struct KnownInvertedSliderCrank {
  Vec2 f1, m1, uM, f2;
  double L1;
  PlanarPose at(double t) const {
    const Vec2 P1 = f1 + L1 * unit(t);
    const double th = angleOf(f2 - P1) - angleOf(uM);
    return {th, P1 - rot(th, m1)};
  }
};

/// Elliptic trammel: m1 runs on the x axis, m2 on the y axis (then moved by a similarity).
struct KnownTrammel {
  double ell;
  Vec2 m1;
  PlanarPose at(double phi) const {
    const Vec2 A(ell * std::cos(phi), 0), B(0, ell * std::sin(phi));
    return poseFromPoints(A, B, m1, m1 + Vec2(ell, 0));
  }
};

}  // namespace dqm::synthesis::test
