// Curves over generic control points: screw (math (2.14)), Bézier (eqn 2.15, de Casteljau),
// B-spline (eqns 2.16-2.17); the sequential evaluator; generic point types.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "common/random_poses.hpp"
#include "dqm/motion/curve.hpp"

using namespace dqm;
using namespace dqm::motion;

namespace {

using Vec8 = Eigen::Matrix<double, 8, 1>;

double maxAbsDiff(const DualQuaternion& a, const DualQuaternion& b) {
  double m = 0.0;
  for (int i = 0; i < 8; ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}
double maxAbs(const DualQuaternion& a) {
  double m = 0.0;
  for (int i = 0; i < 8; ++i) m = std::max(m, std::abs(a[i]));
  return m;
}

std::vector<DualQuaternion> randomKeys(std::mt19937_64& rng, std::size_t n) {
  std::vector<DualQuaternion> k(n);
  for (auto& q : k) q = test::randomScale(rng, test::randomPose(rng, 300.0));
  return k;
}

double binom(int n, int k) {
  double r = 1.0;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

}  // namespace

TEST(Screw, PiecewiseLinearThroughEveryKeyIncludingTheLast) {
  std::mt19937_64 rng(1);
  const auto keys = randomKeys(rng, 5);
  const auto c = Curve<DualQuaternion>::screw(keys);
  for (std::size_t i = 0; i < keys.size(); ++i)
    EXPECT_LE(maxAbsDiff(c.evaluate(double(i) / 4.0), keys[i]), 1e-13 * maxAbs(keys[i]));
  // midpoint of segment 1 is the average (math (2.14) with t = 1/2)
  const DualQuaternion mid = 0.5 * keys[1] + 0.5 * keys[2];
  EXPECT_LE(maxAbsDiff(c.evaluate(0.375), mid), 1e-12 * maxAbs(mid));
  const auto s = c.sample(9);  // last sample is the last key (the seed's loop missed it)
  EXPECT_LE(maxAbsDiff(s.back(), keys.back()), 1e-13 * maxAbs(keys.back()));
}

TEST(Bezier, DeCasteljauEqualsBernsteinSumAndHitsEnds) {
  std::mt19937_64 rng(2);
  for (std::size_t n : {2u, 3u, 8u, 20u}) {
    const auto keys = randomKeys(rng, n);
    const auto c = Curve<DualQuaternion>::bezier(keys);
    EXPECT_EQ(c.degree(), n - 1);
    EXPECT_LE(maxAbsDiff(c.evaluate(0.0), keys.front()), 1e-13 * maxAbs(keys.front()));
    EXPECT_LE(maxAbsDiff(c.evaluate(1.0), keys.back()), 1e-13 * maxAbs(keys.back()));
    for (double u : {0.1, 0.37, 0.5, 0.93}) {
      DualQuaternion ref = 0.0 * keys[0];  // math (2.15): sum B_i^n(t) Q_i
      const int deg = int(n) - 1;
      for (int i = 0; i <= deg; ++i)
        ref = ref + (binom(deg, i) * std::pow(u, i) * std::pow(1 - u, deg - i)) * keys[i];
      double scale = 0.0;
      for (const auto& k : keys) scale = std::max(scale, maxAbs(k));
      EXPECT_LE(maxAbsDiff(c.evaluate(u), ref), 1e-12 * scale * double(n));
    }
  }
}

// The O(n) Bézier evaluation (detail::bezierHorner) against de Casteljau (NURBS Book A1.5) for
// every degree class, random signs and scales, t at the ends, near 0, 1/2 and 1. Tolerance from
// the arithmetic (u = 2^-53, |P| = max |coordinate|, m = degree): bezierHorner <= 15 m u |P| (its
// header), de Casteljau <= 4 m u |P| (m levels of s w_i + t w_{i+1}: 3 roundings, s = 1-t one).
TEST(Bezier, HornerAgreesWithDeCasteljauToTheRoundingBound) {
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> coord(-1.0, 1.0), mag(-3.0, 3.0);
  const double u = std::ldexp(1.0, -53);
  double worst = 0.0;  // observed error / (m u |P|)
  // n = 1100 passes m = 1030, where C(m, m/2) overflows; above 257 points a few parameters only
  // (de Casteljau is O(n^2): at n = 3000 x 49 parameters it ran past 300 s in the asan build)
  for (std::size_t n : {2u, 3u, 4u, 7u, 16u, 17u, 33u, 100u, 257u, 1100u}) {
    std::vector<Vec8> cps(n);
    double P = 0.0;
    for (auto& c : cps) {
      const double s = std::pow(10.0, mag(rng));
      for (int i = 0; i < 8; ++i) c[i] = s * coord(rng);
      P = std::max(P, c.cwiseAbs().maxCoeff());
    }
    const std::size_t m = n - 1;
    const double tol = (15.0 + 4.0) * static_cast<double>(m) * u * P;
    std::vector<double> ts = {0.0, 1.0, 0.5, std::nextafter(0.5, 0.0), std::nextafter(0.5, 1.0),
                              1e-300, 1e-9, 1.0 - 1e-9, std::nextafter(1.0, 0.0)};
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    if (n > 257)
      ts = {0.0, 1.0, std::nextafter(0.5, 1.0), 1e-9, 1.0 - 1e-9};
    else
      for (int k = 0; k < 40; ++k) ts.push_back(unit(rng));
    std::vector<Vec8> w(n);
    for (double t : ts) {
      std::copy(cps.begin(), cps.end(), w.begin());
      const Vec8 ref = detail::deCasteljau(w.data(), n, t);
      const Vec8 fast = detail::bezierHorner(cps.data(), n, t);
      ASSERT_TRUE(fast.allFinite()) << "n=" << n << " t=" << t;
      const double err = (fast - ref).cwiseAbs().maxCoeff();
      EXPECT_LE(err, tol) << "n=" << n << " t=" << t;
      worst = std::max(worst, err / (static_cast<double>(m) * u * P));
    }
    EXPECT_EQ(detail::bezierHorner(cps.data(), n, 0.0), cps.front());  // exact ends
    EXPECT_EQ(detail::bezierHorner(cps.data(), n, 1.0), cps.back());
  }
  std::printf("bezierHorner vs de Casteljau: worst error %.3g m u |P| (bound 19)\n", worst);
}

// Degrees far beyond where the binomial form overflows (C(m, m/2) > 1e308 from m = 1030): finite,
// inside the control points' bounding box, the curve's evaluate and sample agree, and the cost is
// linear (2e4 control points x 101 samples runs in a few milliseconds; not timed here). Degree 2e4
// is 19 times past the overflow; 1e5 took 46 s of the sanitized test run, to show nothing more.
TEST(Bezier, HighDegreeIsFiniteBoundedAndSampledLikeEvaluate) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coord(-1.0, 1.0);
  for (std::size_t n : {5000u, 20000u}) {
    std::vector<Vec3> cps(n);
    for (auto& c : cps) c = Vec3(coord(rng), coord(rng), coord(rng));
    const auto c = Curve<Vec3>::bezier(cps);
    const auto s = c.sample(101);
    const double u = std::ldexp(1.0, -53);
    for (std::size_t k = 0; k < s.size(); ++k) {
      ASSERT_TRUE(s[k].allFinite());
      EXPECT_LE(s[k].cwiseAbs().maxCoeff(), 1.0 + 15.0 * static_cast<double>(n) * u);
      EXPECT_EQ(s[k], c.evaluate(static_cast<double>(k) / 100.0));
    }
    EXPECT_EQ(s.front(), cps.front());
    EXPECT_EQ(s.back(), cps.back());
  }
}

TEST(BSpline, EndsClampedDegreeOneIsScrewDegreeNMinusOneIsBezier) {
  std::mt19937_64 rng(3);
  for (std::size_t n : {2u, 3u, 6u, 9u}) {
    const auto keys = randomKeys(rng, n);
    double scale = 0.0;
    for (const auto& k : keys) scale = std::max(scale, maxAbs(k));
    const auto screw = Curve<DualQuaternion>::screw(keys);
    const auto bez = Curve<DualQuaternion>::bezier(keys);
    const auto lin = Curve<DualQuaternion>::clampedBSpline(keys, 1);
    const auto full = Curve<DualQuaternion>::clampedBSpline(keys, n - 1);
    for (std::size_t p = 1; p < n; ++p) {
      const auto c = Curve<DualQuaternion>::clampedBSpline(keys, p);
      EXPECT_LE(maxAbsDiff(c.evaluate(0.0), keys.front()), 1e-14 * scale);
      EXPECT_LE(maxAbsDiff(c.evaluate(1.0), keys.back()), 1e-14 * scale);
    }
    for (int s = 0; s <= 50; ++s) {
      const double u = s / 50.0;
      EXPECT_LE(maxAbsDiff(lin.evaluate(u), screw.evaluate(u)), 1e-13 * scale) << u;
      EXPECT_LE(maxAbsDiff(full.evaluate(u), bez.evaluate(u)), 1e-12 * scale) << u;
    }
  }
}

TEST(BSpline, ConvexHullOfControlPointsPerCoordinate) {
  // Non-negative basis + partition of unity => each coordinate within its control range.
  std::mt19937_64 rng(4);
  const auto keys = randomKeys(rng, 10);
  const auto c = Curve<DualQuaternion>::clampedBSpline(keys, 3);
  for (int s = 0; s <= 200; ++s) {
    const auto q = c.evaluate(s / 200.0);
    for (int i = 0; i < 8; ++i) {
      double lo = 1e300, hi = -1e300;
      for (const auto& k : keys) lo = std::min(lo, k[i]), hi = std::max(hi, k[i]);
      EXPECT_GE(q[i], lo - 1e-12 * std::abs(lo));
      EXPECT_LE(q[i], hi + 1e-12 * std::abs(hi));
    }
  }
}

TEST(SequentialEvaluator, AgreesWithDirectEvaluationEveryKindAndDegree) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const auto keys = randomKeys(rng, 14);
  double scale = 0.0;
  for (const auto& k : keys) scale = std::max(scale, maxAbs(k));
  std::vector<Curve<DualQuaternion>> curves{Curve<DualQuaternion>::screw(keys),
                                           Curve<DualQuaternion>::bezier(keys)};
  for (std::size_t p = 1; p <= 13; ++p) curves.push_back(Curve<DualQuaternion>::clampedBSpline(keys, p));
  for (const auto& c : curves) {
    const auto s = c.sample(301);
    for (std::size_t k = 0; k < s.size(); ++k) {
      const double u = double(k) / 300.0;
      // Horner on the span power form: error grows like 2^p eps (kHornerMaxDegree = 7)
      EXPECT_LE(maxAbsDiff(s[k], c.evaluate(u)), 1e-12 * scale) << c.degree() << " " << u;
    }
    std::vector<double> us(100);
    for (auto& u : us) u = uni(rng);  // random order: the cache reloads as needed
    std::vector<DualQuaternion> out(us.size());
    c.evaluateMany(us, out);
    for (std::size_t k = 0; k < us.size(); ++k)
      EXPECT_LE(maxAbsDiff(out[k], c.evaluate(us[k])), 1e-12 * scale);
  }
}

TEST(Curve, GenericPointTypesGiveTheSameCoordinates) {
  std::mt19937_64 rng(6);
  const auto keys = randomKeys(rng, 7);
  std::vector<Vec8> k8;
  std::vector<Vec3> k3;
  for (const auto& q : keys) {
    const auto a = q.array();
    k8.push_back(Eigen::Map<const Vec8>(a.data()));
    k3.push_back(q.dual.vec());
  }
  const auto c = Curve<DualQuaternion>::clampedBSpline(keys, 3);
  const auto c8 = Curve<Vec8>::clampedBSpline(k8, 3);
  const auto c3 = Curve<Vec3>::clampedBSpline(k3, 3);
  for (double u : {0.0, 0.2, 0.55, 1.0}) {
    const auto q = c.evaluate(u);
    const Vec8 v = c8.evaluate(u);
    const Vec3 w = c3.evaluate(u);
    for (int i = 0; i < 8; ++i) EXPECT_NEAR(v(i), q[i], 1e-12 * maxAbs(q));
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(w(i), q[4 + i], 1e-12 * maxAbs(q));
  }
}

TEST(Curve, BadParametersAndConstructionAreErrors) {
  std::mt19937_64 rng(7);
  const auto keys = randomKeys(rng, 4);
  const auto c = Curve<DualQuaternion>::clampedBSpline(keys, 2);
  EXPECT_THROW(c.evaluate(-0.01), std::invalid_argument);
  EXPECT_THROW(c.evaluate(1.01), std::invalid_argument);
  EXPECT_THROW(c.evaluate(std::nan("")), std::invalid_argument);
  EXPECT_THROW(Curve<DualQuaternion>::clampedBSpline(keys, 4), std::invalid_argument);
  EXPECT_THROW(Curve<DualQuaternion>::bezier({}), std::invalid_argument);
  EXPECT_THROW(Curve<DualQuaternion>::bspline(keys, 2, {0, 0, 0, 0.5, 1, 1}), std::invalid_argument);
  // a single control point is constant for every kind
  const std::vector<DualQuaternion> one{keys[0]};
  for (const auto& k : {Curve<DualQuaternion>::screw(one), Curve<DualQuaternion>::bezier(one)}) {
    EXPECT_EQ(k.degree(), 0u);
    EXPECT_EQ(maxAbsDiff(k.evaluate(0.3), keys[0]), 0.0);
    EXPECT_EQ(k.sample(3).size(), 3u);
  }
  EXPECT_EQ(c.sample(1).size(), 1u);
  EXPECT_TRUE(c.sample(0).empty());
}
