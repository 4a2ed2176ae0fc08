// Spherical four-bar synthesis (issue 18 item 3; docs/synthesis.md §9-11): key rotations of
// KNOWN spherical four-bars, made here by plain spherical geometry (two circles on the sphere
// intersected) independently of the library's position analysis, give those linkages back; the
// constraint identity; the translation fit; bad inputs.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include "dqm/synthesis/spherical.hpp"
#include "synthesis/known_spherical.hpp"

namespace dqm::synthesis {
namespace {

using test::axisAngle;
using test::kDeg;
using test::KnownSpherical;
using test::sphericalCrankRocker;

const Mat3 kG = axisAngle(Vec3(0.3, -0.5, 0.8), 0.9);
const Mat3 kH = axisAngle(Vec3(-0.7, 0.2, 0.4), 1.3);

std::vector<Mat3> keysAt(const KnownSpherical& k, const std::vector<double>& ts, int sigma = 1) {
  std::vector<Mat3> keys;
  for (double t : ts) keys.push_back(*k.key(t, sigma, ts.front(), kG, kH));
  return keys;
}

/// The distance of two dyads as joint axes: (u, v, a) ~ (-u, -v, a) ~ (-u, v, pi - a).
double dyadDistance(const SphericalDyad& x, const SphericalDyad& y) {
  double best = INFINITY;
  for (int su : {1, -1})
    for (int sv : {1, -1}) {
      const double arc = su * sv > 0 ? y.arc : std::numbers::pi - y.arc;
      best = std::min(
          best, std::max({(x.fixed_axis - su * y.fixed_axis).norm(),
                          (x.moving_axis - sv * y.moving_axis).norm(), std::abs(x.arc - arc)}));
    }
  return best;
}

double nearest(const std::vector<SphericalDyad>& found, const SphericalDyad& want) {
  double best = INFINITY;
  for (const auto& d : found) best = std::min(best, dyadDistance(d, want));
  return best;
}

std::vector<double> evenly(int n, double t0, double span) {
  std::vector<double> t;
  for (int i = 0; i < n; ++i) t.push_back(t0 + span * i / std::max(1, n - 1));
  return t;
}

TEST(Spherical, ConstraintIsLinearInTheCoefficients) {
  // b(R) . p = u . (R v) - cos a exactly (eqn S11), for random rotations and dyads
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  for (int i = 0; i < 50; ++i) {
    const Mat3 R = axisAngle(Vec3(g(rng), g(rng), g(rng)), g(rng));
    SphericalDyad d;
    d.fixed_axis = Vec3(g(rng), g(rng), g(rng)).normalized();
    d.moving_axis = Vec3(g(rng), g(rng), g(rng)).normalized();
    d.arc = std::abs(g(rng));
    const auto b = sphericalBasis(R);
    const auto p = sphericalDyadCoefficients(d);
    double s = 0;
    for (int j = 0; j < 10; ++j) s += b[std::size_t(j)] * p[std::size_t(j)];
    EXPECT_NEAR(s, d.fixed_axis.dot(R * d.moving_axis) - std::cos(d.arc), 1e-14);
  }
}

TEST(Spherical, GeneratorIsASphericalFourBar) {
  // the test's own keys keep both dyads' arcs (so the recovery below tests the synthesis)
  const KnownSpherical k = sphericalCrankRocker();
  const auto keys = keysAt(k, evenly(12, 0.2, 5.5));
  for (const auto& d : k.dyads(1, 0.2, kG, kH))
    for (const Mat3& R : keys) EXPECT_NEAR(sphericalConstraintError(d, R), 0, 1e-12);
}

TEST(Spherical, FiveExactKeysGiveBothDyadsBack) {
  const KnownSpherical k = sphericalCrankRocker();
  const std::vector<double> ts{0.3, 1.2, 2.0, 3.1, 4.4};
  const auto keys = keysAt(k, ts);
  const auto found = synthesizeSphericalDyads(keys);
  EXPECT_LE(found.size(), 6u);  // at most six spherical Burmester axis pairs (docs §9)
  for (const auto& want : k.dyads(1, ts.front(), kG, kH)) EXPECT_LT(nearest(found, want), 1e-6);
  for (const auto& d : found) {
    EXPECT_LT(d.algebraic_residual, 1e-9);
    for (const Mat3& R : keys) EXPECT_NEAR(sphericalConstraintError(d, R), 0, 1e-8);
  }
}

TEST(Spherical, MoreExactKeysLeastSquares) {
  const KnownSpherical k = sphericalCrankRocker();
  for (int n : {8, 30}) {
    const auto ts = evenly(n, 0.1, 6.0);
    const auto keys = keysAt(k, ts);
    const auto found = synthesizeSphericalDyads(keys);
    for (const auto& want : k.dyads(1, ts.front(), kG, kH))
      EXPECT_LT(nearest(found, want), 1e-6) << n << " keys";
  }
}

TEST(Spherical, RandomFiveRotationsEveryDyadSatisfiesThem) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<Mat3> keys;
    for (int i = 0; i < 5; ++i) keys.push_back(axisAngle(Vec3(g(rng), g(rng), g(rng)), g(rng)));
    const auto found = synthesizeSphericalDyads(keys);
    EXPECT_LE(found.size(), 6u);
    for (const auto& d : found) {
      EXPECT_NEAR(d.fixed_axis.norm(), 1, 1e-12);
      EXPECT_NEAR(d.moving_axis.norm(), 1, 1e-12);
      EXPECT_LE(d.arc, std::numbers::pi / 2 + 1e-12);
      for (const Mat3& R : keys) EXPECT_NEAR(sphericalConstraintError(d, R), 0, 1e-8);
    }
  }
}

TEST(Spherical, EveryRealBurmesterSolutionIsFound) {
  // an independent solver: Newton's method from 300 random starts on the five-position equations
  // themselves, u . (R_i v) = c (i = 1..5), |u| = |v| = 1 (7 equations, 7 unknowns u, v, c);
  // every real solution it finds (with |c| < 1 and the axes apart) is one of the dyads found
  std::mt19937 rng(17);
  std::normal_distribution<double> g;
  int checked = 0;
  for (int trial = 0; trial < 4; ++trial) {
    std::vector<Mat3> keys;
    for (int i = 0; i < 5; ++i) keys.push_back(axisAngle(Vec3(g(rng), g(rng), g(rng)), g(rng)));
    const auto found = synthesizeSphericalDyads(keys);
    for (int start = 0; start < 300; ++start) {
      Eigen::Matrix<double, 7, 1> x;
      for (int j = 0; j < 7; ++j) x(j) = g(rng);
      x.head<3>().normalize();
      x.segment<3>(3).normalize();
      x(6) = std::tanh(x(6));
      bool conv = false;
      for (int it = 0; it < 60 && !conv; ++it) {
        const Vec3 u = x.head<3>(), v = x.segment<3>(3);
        Eigen::Matrix<double, 7, 1> F;
        Eigen::Matrix<double, 7, 7> J = Eigen::Matrix<double, 7, 7>::Zero();
        for (int i = 0; i < 5; ++i) {
          F(i) = u.dot(keys[std::size_t(i)] * v) - x(6);
          J.block<1, 3>(i, 0) = (keys[std::size_t(i)] * v).transpose();
          J.block<1, 3>(i, 3) = (keys[std::size_t(i)].transpose() * u).transpose();
          J(i, 6) = -1;
        }
        F(5) = (u.squaredNorm() - 1) / 2;
        F(6) = (v.squaredNorm() - 1) / 2;
        J.block<1, 3>(5, 0) = u.transpose();
        J.block<1, 3>(6, 3) = v.transpose();
        const Eigen::Matrix<double, 7, 1> step = J.fullPivLu().solve(F);
        if (!step.allFinite()) break;
        x -= step;
        conv = step.norm() < 1e-14;
      }
      if (!conv || std::abs(x(6)) >= 1 - 1e-6) continue;
      SphericalDyad d;
      d.fixed_axis = x.head<3>().normalized();
      d.moving_axis = x.segment<3>(3).normalized();
      d.arc = std::acos(x(6));
      EXPECT_LT(nearest(found, d), 1e-7) << "trial " << trial << ": a real solution was missed";
      ++checked;
    }
  }
  EXPECT_GT(checked, 50);
}

TEST(Spherical, KnownCrankRockerRanksFirstWithoutDefects) {
  const KnownSpherical k = sphericalCrankRocker();
  const auto ts = evenly(8, 0.3, 5.0);
  const auto keys = keysAt(k, ts);
  const auto r = synthesizeSpherical(keys);
  ASSERT_FALSE(r.candidates.empty());
  const auto& best = r.candidates.front();
  EXPECT_LT(best.max_residual, 1e-6);
  EXPECT_TRUE(best.recommended) << "circuit " << best.circuit << " branch " << best.branch
                                << " order " << best.order << " transmission " << best.transmission;
  EXPECT_TRUE(best.driver_full_range);
  EXPECT_EQ(best.grashof, "crank-rocker");
  const auto want = k.dyads(1, ts.front(), kG, kH);
  const auto& L = best.linkage;
  EXPECT_LT(std::min(std::max(dyadDistance(L.a, want[0]), dyadDistance(L.b, want[1])),
                     std::max(dyadDistance(L.a, want[1]), dyadDistance(L.b, want[0]))),
            1e-6);
  // the arcs: ground 60, crank 20, coupler 50, follower 45 degrees (either order)
  std::array<double, 4> arcs = best.arcs;
  std::sort(arcs.begin(), arcs.end());
  EXPECT_NEAR(arcs[0] / kDeg, 20, 1e-5);
  EXPECT_NEAR(arcs[1] / kDeg, 45, 1e-5);
  EXPECT_NEAR(arcs[2] / kDeg, 50, 1e-5);
  EXPECT_NEAR(arcs[3] / kDeg, 60, 1e-5);
  // the coupler's motion passes through every key
  const auto m = sphericalCouplerMotion(best, 2001);
  ASSERT_GT(m.size(), 1000u);
  for (const Mat3& K : keys) {
    double d = INFINITY;
    for (const auto& [t, R] : m) d = std::min(d, (R - K).norm());
    EXPECT_LT(d, 0.01);
  }
}

TEST(Spherical, KeysOutOfOrderAreAnOrderDefect) {
  const KnownSpherical k = sphericalCrankRocker();
  std::vector<double> ts{0.3, 2.0, 1.2, 3.1, 4.4, 5.0};
  const auto keys = keysAt(k, ts);
  const auto want = k.dyads(1, ts.front(), kG, kH);
  const auto e = evaluateSpherical({want[0], want[1]}, keys);
  EXPECT_LT(e.max_residual, 1e-6);
  EXPECT_TRUE(e.order);
  EXPECT_FALSE(e.recommended);
}

TEST(Spherical, NoisyKeysStayNear) {
  const KnownSpherical k = sphericalCrankRocker();
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0, 1e-3);
  const auto ts = evenly(20, 0.3, 5.5);
  auto keys = keysAt(k, ts);
  for (Mat3& R : keys) {  // a random rotation vector of about 1.7e-3 rad on each key
    const Vec3 w(g(rng), g(rng), g(rng));
    R = axisAngle(w, w.norm()) * R;
  }
  const auto r = synthesizeSpherical(keys);
  ASSERT_FALSE(r.candidates.empty());
  const auto& best = r.candidates.front();
  EXPECT_LT(best.max_residual, 0.01);
  const auto want = k.dyads(1, ts.front(), kG, kH);
  for (const auto& w : want) EXPECT_LT(nearest(r.dyads, w), 0.02);
}

TEST(Spherical, TranslationFitFindsTheCentre) {
  // keys turning about the point c (frame W) with the coupler point q (frame M) on it:
  // d_i = c - R_i q; the fit's residuals vanish; added offsets are what it reports
  const KnownSpherical k = sphericalCrankRocker();
  const auto keys = keysAt(k, evenly(7, 0.3, 5.0));
  const Vec3 c(1, -2, 0.5), q(0.3, 0.2, -0.4);
  std::vector<Vec3> d;
  for (const Mat3& R : keys) d.push_back(c - R * q);
  auto f = translationFit(keys, d);
  EXPECT_LT((f.centre - c).norm(), 1e-9);
  EXPECT_LT((f.moving_centre - q).norm(), 1e-9);
  EXPECT_LT(f.max, 1e-9);
  EXPECT_GT(f.spread, 0.1);
  d[3] += Vec3(0, 0, 0.2);
  f = translationFit(keys, d);
  EXPECT_GT(f.max, 0.05);
}

TEST(Spherical, BadInputs) {
  const KnownSpherical k = sphericalCrankRocker();
  const auto keys = keysAt(k, {0.3, 1.2, 2.0, 3.1, 4.4});
  EXPECT_THROW(synthesizeSphericalDyads(std::span(keys).first(4)), std::invalid_argument);
  const std::vector<Mat3> same(6, Mat3::Identity());  // pure translations: no rotation at all
  try {
    synthesizeSphericalDyads(same);
    ADD_FAILURE() << "pure translations accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pure translations"), std::string::npos) << e.what();
  }
  auto twice = keys;
  twice.push_back(keys[2]);
  EXPECT_THROW(synthesizeSphericalDyads(twice), std::invalid_argument);
  auto notRot = keys;
  notRot[1] *= 2;
  EXPECT_THROW(synthesizeSphericalDyads(notRot), std::invalid_argument);
  notRot = keys;
  notRot[0](0, 0) = NAN;
  EXPECT_THROW(synthesizeSphericalDyads(notRot), std::invalid_argument);
}

}  // namespace
}  // namespace dqm::synthesis
