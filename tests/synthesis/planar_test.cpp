// Planar dyad synthesis: image-space coordinates, the G-manifold constraint, the Burmester dyads
// of known linkages (every dyad type), an independent multi-start Newton check, noise, bad input.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <random>

#include "dqm/synthesis/planar.hpp"
#include "synthesis/known_linkages.hpp"

using namespace dqm;
using namespace dqm::synthesis;
using namespace dqm::synthesis::test;

namespace {

PlanarPose randomPose(std::mt19937_64& rng, double size) {
  std::uniform_real_distribution<double> a(-3.1, 3.1), x(-size, size);
  return {a(rng), Vec2(x(rng), x(rng))};
}

/// The RR dyad among `ds` closest to (f, m, L), and that distance (f, m and L together).
double nearestRR(const std::vector<Dyad>& ds, const Vec2& f, const Vec2& m, double L) {
  double best = INFINITY;
  for (const auto& d : ds)
    if (d.type == DyadType::kRR)
      best = std::min(best, std::max({(d.fixed_pivot - f).norm(), (d.moving_pivot - m).norm(),
                                      std::abs(d.length - L)}));
  return best;
}

/// Distance of a line (point, direction) from another: the larger of the direction's sine and the
/// second line's point's distance from the first line (0 for the same line).
double lineDistance(const Vec2& a, const Vec2& u, const Vec2& b, const Vec2& v, double scale) {
  const Vec2 n(-u.y(), u.x());
  return std::max(std::abs(u.x() * v.y() - u.y() * v.x()) * scale, std::abs(n.dot(b - a)));
}

}  // namespace

TEST(PlanarSynthesis, ImageSpaceRoundTripsAndMatchesTheDualQuaternion) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 200; ++i) {
    const PlanarPose p = randomPose(rng, 500);
    const ImageSpacePoint z = imageSpace(p);
    const PlanarPose q = fromImageSpace({3 * z[0], 3 * z[1], 3 * z[2], 3 * z[3]});  // homogeneous
    EXPECT_NEAR(std::remainder(q.theta - p.theta, 2 * M_PI), 0, 1e-12);
    EXPECT_LT((q.d - p.d).norm(), 1e-12 * 500);
    // through the dual quaternion (math (2.5)) and back
    std::string why;
    const auto r = planarPose(toDualQuaternion(p), 1e-9, &why);
    ASSERT_TRUE(r) << why;
    EXPECT_NEAR(std::remainder(r->theta - p.theta, 2 * M_PI), 0, 1e-12);
    EXPECT_LT((r->d - p.d).norm(), 1e-10);
  }
  EXPECT_THROW(fromImageSpace({1, 2, 0, 0}), DegeneratePose);
}

TEST(PlanarSynthesis, EveryDyadsLinearConstraintIsItsGeometricConstraint) {
  // b(Z) . p against the constraint computed directly (docs/synthesis.md eqns S4, S6-S8):
  // RR: (|R m + d - f|^2 - L^2)/4; PR, RP: signed distance from the line; PP: sin(theta - a)
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int i = 0; i < 300; ++i) {
    const PlanarPose pose = randomPose(rng, 3);
    const Coefficients b = constraintBasis(imageSpace(pose));
    auto dot = [&](const Coefficients& p) {
      double s = 0;
      for (int j = 0; j < 8; ++j) s += b[std::size_t(j)] * p[std::size_t(j)];
      return s;
    };
    Dyad rr;
    rr.fixed_pivot = Vec2(u(rng), u(rng));
    rr.moving_pivot = Vec2(u(rng), u(rng));
    rr.length = std::abs(u(rng)) + 0.1;
    const double g =
        (pose.apply(rr.moving_pivot) - rr.fixed_pivot).squaredNorm() - rr.length * rr.length;
    EXPECT_NEAR(dot(dyadCoefficients(rr)), g / 4, 1e-12 * (1 + std::abs(g)));
    const auto q = quadraticConditions(dyadCoefficients(rr));
    EXPECT_NEAR(q[0], 0, 1e-12);
    EXPECT_NEAR(q[1], 0, 1e-12);
    for (DyadType t : {DyadType::kPR, DyadType::kRP, DyadType::kPP}) {
      Dyad d;
      d.type = t;
      d.fixed_pivot = rr.fixed_pivot;
      d.moving_pivot = rr.moving_pivot;
      d.line_point = Vec2(u(rng), u(rng));
      d.line_direction = unit(u(rng));
      d.angle = u(rng);
      EXPECT_NEAR(dot(dyadCoefficients(d)), constraintError(d, pose), 1e-12) << toString(t);
      const auto qc = quadraticConditions(dyadCoefficients(d));
      EXPECT_EQ(qc[0], 0.0);
      EXPECT_EQ(qc[1], 0.0);
    }
  }
}

TEST(PlanarSynthesis, FiveKeysOfAFourBarGiveBackItsTwoDyads) {
  const Known4R k = crankRocker();
  const double scale = 120;
  for (std::size_t n : {5, 8, 30}) {
    std::vector<PlanarPose> keys;
    for (std::size_t i = 0; i < n; ++i)
      keys.push_back(*k.at(0.3 + 4.2 * double(i) / double(n - 1), 1));
    const auto ds = synthesizeDyads(keys, {{DyadType::kRR}});
    EXPECT_LT(nearestRR(ds, k.f1, k.m1, k.L1), 1e-6 * scale) << n << " keys";
    EXPECT_LT(nearestRR(ds, k.f2, k.m2, k.L2), 1e-6 * scale) << n << " keys";
    // five generic positions have at most four Burmester dyads, each exact at every key (more
    // keys: the pencil's third vector is no longer null and its other intersections are
    // approximate dyads, which the geometric ranking sorts out)
    if (n == 5) {
      EXPECT_LE(ds.size(), 4u);
      for (const auto& d : ds)
        for (const auto& key : keys) EXPECT_LT(std::abs(constraintError(d, key)), 1e-6 * scale);
    }
  }
}

TEST(PlanarSynthesis, SliderCrankGivesItsRRAndPRDyads) {
  KnownSliderCrank k{Vec2(10, 20),  Vec2(0.2, 0.1), Vec2(0.2, 0.1) + Vec2(3.2, 0.4),
                     Vec2(9, 20.4), unit(0.1),      1.0};
  std::vector<PlanarPose> keys;
  for (double t : {0.2, 1.1, 2.3, 3.0, 4.1, 5.2}) keys.push_back(*k.at(t, 1));
  const auto ds = synthesizeDyads(keys);
  EXPECT_LT(nearestRR(ds, k.f1, k.m1, k.L1), 1e-6 * 4);
  double best = INFINITY;
  for (const auto& d : ds)
    if (d.type == DyadType::kPR)
      best = std::min(best, std::max((d.moving_pivot - k.m2).norm(),
                                     lineDistance(k.a, k.u, d.line_point, d.line_direction, 4)));
  EXPECT_LT(best, 1e-6 * 4);
}

TEST(PlanarSynthesis, InvertedSliderCrankGivesItsRRAndRPDyads) {
  KnownInvertedSliderCrank k{Vec2(0, 0), Vec2(0.4, -0.3), unit(0.4), Vec2(2.5, 0.3), 1.0};
  std::vector<PlanarPose> keys;
  for (double t : {0.1, 0.9, 1.7, 2.8, 3.9, 5.0}) keys.push_back(k.at(t));
  const auto ds = synthesizeDyads(keys);
  EXPECT_LT(nearestRR(ds, k.f1, k.m1, k.L1), 1e-6 * 3);
  double best = INFINITY;
  for (const auto& d : ds)
    if (d.type == DyadType::kRP)
      best = std::min(best, std::max((d.fixed_pivot - k.f2).norm(),
                                     lineDistance(k.m1, k.uM, d.line_point, d.line_direction, 3)));
  EXPECT_LT(best, 1e-6 * 3);
}

TEST(PlanarSynthesis, EllipticTrammelKeysLieOnPRDyadsOfTheCardanFamily) {
  const KnownTrammel k{2.0, Vec2(0.3, 0.2)};
  std::vector<PlanarPose> keys;
  for (double phi : {0.2, 0.6, 1.0, 1.5, 2.2, 2.6}) keys.push_back(k.at(phi));
  const auto ds = synthesizeDyads(keys, {{DyadType::kPR}});
  ASSERT_GE(ds.size(), 2u);
  // every point of the Cardan circle runs on a line: each PR dyad found holds at every key
  for (const auto& d : ds)
    for (const auto& key : keys) EXPECT_LT(std::abs(constraintError(d, key)), 1e-9 * 2);
  // the circle's points m1 (x axis) and m1 + (ell, 0) (y axis) are among them up to sampling:
  // the moving pivots found lie on the circle through both with centre m1 + (ell/2, 0) ... in
  // frame M the Cardan circle has diameter ell through m1 and m2
  for (const auto& d : ds) EXPECT_NEAR((d.moving_pivot - (k.m1 + Vec2(1.0, 0))).norm(), 1.0, 1e-9);
}

TEST(PlanarSynthesis, BurmesterDyadsAgreeWithMultiStartNewton) {
  // independent method: solve |R_i m + d_i - f|^2 = |R_1 m + d_1 - f|^2 (i = 2..5) for (f, m)
  // by Newton's method from many starts; every solution it finds is a dyad synthesizeDyads found
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<PlanarPose> keys;
    for (int i = 0; i < 5; ++i) keys.push_back(randomPose(rng, 1.0));
    const auto ds = synthesizeDyads(keys, {{DyadType::kRR}});
    auto g = [&](const Eigen::Vector4d& x) {
      const Vec2 f(x(0), x(1)), m(x(2), x(3));
      Eigen::Vector4d r;
      const double r1 = (keys[0].apply(m) - f).squaredNorm();
      for (int i = 1; i < 5; ++i) r(i - 1) = (keys[std::size_t(i)].apply(m) - f).squaredNorm() - r1;
      return r;
    };
    std::vector<Eigen::Vector4d> found;
    std::uniform_real_distribution<double> s(-4, 4);
    for (int start = 0; start < 300; ++start) {
      Eigen::Vector4d x(s(rng), s(rng), s(rng), s(rng));
      for (int it = 0; it < 60; ++it) {
        Eigen::Matrix4d J;
        const double h = 1e-7;
        for (int c = 0; c < 4; ++c) {
          Eigen::Vector4d xp = x, xm = x;
          xp(c) += h;
          xm(c) -= h;
          J.col(c) = (g(xp) - g(xm)) / (2 * h);
        }
        x -= J.fullPivLu().solve(g(x));
        if (!x.allFinite() || x.norm() > 1e3) break;
      }
      if (!x.allFinite() || x.norm() > 50 || g(x).norm() > 1e-10) continue;
      bool dup = false;
      for (const auto& y : found) dup = dup || (y - x).norm() < 1e-6;
      if (!dup) found.push_back(x);
    }
    for (const auto& x : found) {
      const Vec2 f(x(0), x(1)), m(x(2), x(3));
      const double L = (keys[0].apply(m) - f).norm();
      EXPECT_LT(nearestRR(ds, f, m, L), 1e-7)
          << "trial " << trial << ": Newton found f = (" << f.transpose() << "), m = ("
          << m.transpose() << ")";
    }
    EXPECT_GE(ds.size(), found.size());
  }
}

TEST(PlanarSynthesis, NoisyKeysGivePivotsNearTheTrueOnes) {
  // 30 keys of the crank-rocker (scale 120), translations with noise sigma = 0.1 px
  // (1e-3 of the unit link) and angles 1e-3 rad: the pivots found stay within 2 % of the scale
  // (measured: 0.09 and 0.69 px, i.e. 0.6 %; docs/synthesis.md §7)
  const Known4R k = crankRocker();
  std::mt19937_64 rng(5);
  std::normal_distribution<double> nd(0, 1);
  std::vector<PlanarPose> keys;
  for (int i = 0; i < 30; ++i) {
    PlanarPose p = *k.at(0.3 + 4.2 * i / 29.0, 1);
    p.theta += 1e-3 * nd(rng);
    p.d += 0.12 * Vec2(nd(rng), nd(rng));
    keys.push_back(p);
  }
  const auto ds = synthesizeDyads(keys, {{DyadType::kRR}});
  EXPECT_LT(nearestRR(ds, k.f1, k.m1, k.L1), 0.02 * 120);
  EXPECT_LT(nearestRR(ds, k.f2, k.m2, k.L2), 0.02 * 120);
}

TEST(PlanarSynthesis, BadInputIsRefused) {
  const Known4R k = crankRocker();
  std::vector<PlanarPose> keys;
  for (double t : {0.3, 1.0, 2.0, 3.0}) keys.push_back(*k.at(t, 1));
  EXPECT_THROW(synthesizeDyads(keys), std::invalid_argument);  // 4 keys
  keys.push_back(keys[1]);
  EXPECT_THROW(synthesizeDyads(keys), std::invalid_argument);  // a repeated key
  keys.back() = *k.at(4.0, 1);
  keys.back().theta = NAN;
  EXPECT_THROW(synthesizeDyads(keys), std::invalid_argument);  // not finite
  // a pose turned about x is not planar; one lifted in z neither
  std::string why;
  const DualQuaternion tilted =
      dualQuatFromRotationTranslation(quatFromAxisAngle(Vec3(1, 0, 0), 0.2), Vec3(1, 2, 0));
  EXPECT_FALSE(planarPose(tilted, 1e-6, &why));
  EXPECT_NE(why.find("not about z"), std::string::npos) << why;
  const DualQuaternion lifted =
      dualQuatFromRotationTranslation(Quaternion::identity(), Vec3(1, 2, 3));
  EXPECT_FALSE(planarPose(lifted, 1e-6, &why));
  EXPECT_NE(why.find("z translation"), std::string::npos) << why;
  EXPECT_THROW(parseDyadType("RX"), std::invalid_argument);
}
