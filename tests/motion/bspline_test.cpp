// B-spline knots, basis functions (NURBS Book A2.1/A2.2), parametrisations, density selection.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dqm/motion/bspline.hpp"

using namespace dqm::motion;

namespace {

// Cox-de Boor recursion (math (2.17)) straight from the definition, 0/0 = 0: an independent
// reference for A2.2.
double coxDeBoor(std::size_t i, std::size_t p, double u, const std::vector<double>& U) {
  if (p == 0) {
    if (U[i] <= u && u < U[i + 1]) return 1.0;
    // u == 1 belongs to the last non-empty span (A2.1 convention)
    if (u == U.back() && U[i] < U[i + 1] && U[i + 1] == U.back()) return 1.0;
    return 0.0;
  }
  double a = 0.0, b = 0.0;
  if (U[i + p] > U[i]) a = (u - U[i]) / (U[i + p] - U[i]) * coxDeBoor(i, p - 1, u, U);
  if (U[i + p + 1] > U[i + 1])
    b = (U[i + p + 1] - u) / (U[i + p + 1] - U[i + 1]) * coxDeBoor(i + 1, p - 1, u, U);
  return a + b;
}

}  // namespace

TEST(Knots, ClampedUniformMatchesSeedExample) {
  // math §2.3.3: U = {0,0,0,0.5,1,1,1} for p = 2 and four control points
  const auto U = clampedUniformKnots(4, 2);
  ASSERT_EQ(U.size(), 7u);
  const std::vector<double> want{0, 0, 0, 0.5, 1, 1, 1};
  for (std::size_t k = 0; k < U.size(); ++k) EXPECT_EQ(U[k], want[k]);
  EXPECT_THROW(clampedUniformKnots(3, 3), std::invalid_argument);
  const auto bez = clampedUniformKnots(4, 3);  // a single Bézier span
  EXPECT_EQ(bez, (std::vector<double>{0, 0, 0, 0, 1, 1, 1, 1}));
}

TEST(Basis, MatchesCoxDeBoorNonNegativePartitionOfUnity) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (std::size_t p = 1; p <= 6; ++p) {
    for (std::size_t count : {p + 1, p + 2, p + 5, std::size_t{20}}) {
      // random non-uniform clamped knots as well as uniform ones
      for (int variant = 0; variant < 2; ++variant) {
        auto U = clampedUniformKnots(count, p);
        if (variant == 1) {
          std::vector<double> inner;
          for (std::size_t k = p + 1; k < count; ++k) inner.push_back(uni(rng));
          std::sort(inner.begin(), inner.end());
          for (std::size_t k = 0; k < inner.size(); ++k) U[p + 1 + k] = inner[k];
        }
        validateClampedKnots(U, count, p);
        for (int s = 0; s <= 200; ++s) {
          const double u = s == 200 ? 1.0 : (s == 0 ? 0.0 : uni(rng));
          const std::size_t i = findSpan(count - 1, p, u, U);
          ASSERT_GE(i, p);
          ASSERT_LE(i, count - 1);
          ASSERT_LE(U[i], u);
          ASSERT_TRUE(u < U[i + 1] || (u == 1.0 && i == count - 1));
          std::vector<double> N(p + 1);
          basisFuns(i, u, p, U, N.data());
          double sum = 0.0;
          for (std::size_t j = 0; j <= p; ++j) {
            EXPECT_GE(N[j], 0.0);
            sum += N[j];
            // A2.2 agrees with the recursion of math (2.17)
            EXPECT_NEAR(N[j], coxDeBoor(i - p + j, p, u, U), 1e-13) << p << " " << u;
          }
          EXPECT_NEAR(sum, 1.0, 8.0 * double(p) * 2.2e-16);
        }
      }
    }
  }
}

TEST(Basis, SpanPowerFormAgreesWithA22) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (std::size_t p = 1; p <= 7; ++p) {
    const std::size_t count = p + 6;
    const auto U = clampedUniformKnots(count, p);
    for (std::size_t i = p; i < count; ++i) {
      std::vector<double> M((p + 1) * (p + 1)), N(p + 1);
      spanPowerBasis(i, p, U, M.data());
      for (int s = 0; s < 20; ++s) {
        const double t = uni(rng);
        const double u = U[i] + (U[i + 1] - U[i]) * t;
        basisFuns(i, u, p, U, N.data());
        for (std::size_t j = 0; j <= p; ++j) {
          double v = 0.0;
          for (std::size_t k = p + 1; k-- > 0;) v = v * t + M[j * (p + 1) + k];
          EXPECT_NEAR(v, N[j], 64 * 2.2e-16 * std::pow(2.0, double(p)));
        }
      }
    }
  }
}

TEST(Parameters, UniformChordCentripetal) {
  const auto u = uniformParameters(5);
  EXPECT_EQ(u, (std::vector<double>{0, 0.25, 0.5, 0.75, 1}));  // math (2.19)
  const std::vector<double> d{1, 4, 4};
  const auto c = parametersFromDistances(d, Parametrization::kChord);
  EXPECT_DOUBLE_EQ(c[1], 1.0 / 9);
  EXPECT_DOUBLE_EQ(c[2], 5.0 / 9);
  EXPECT_EQ(c[3], 1.0);
  const auto s = parametersFromDistances(d, Parametrization::kCentripetal);
  EXPECT_DOUBLE_EQ(s[1], 1.0 / 5);
  EXPECT_DOUBLE_EQ(s[2], 3.0 / 5);
  // all points the same: uniform parameters (documented)
  const std::vector<double> z{0, 0, 0};
  EXPECT_EQ(parametersFromDistances(z, Parametrization::kChord), uniformParameters(4));
  const std::vector<double> bad{1, -1};
  EXPECT_THROW(parametersFromDistances(bad, Parametrization::kChord), std::invalid_argument);
  const std::vector<double> nan{1, std::nan("")};
  EXPECT_THROW(parametersFromDistances(nan, Parametrization::kCentripetal), std::invalid_argument);
}

TEST(Knots, AveragedAndFitting) {
  const std::vector<double> u{0, 0.1, 0.3, 0.6, 0.7, 1.0};
  const auto U = averagedKnots(u, 2);  // NURBS eqn 9.8
  ASSERT_EQ(U.size(), 9u);
  EXPECT_DOUBLE_EQ(U[3], (0.1 + 0.3) / 2);
  EXPECT_DOUBLE_EQ(U[4], (0.3 + 0.6) / 2);
  EXPECT_DOUBLE_EQ(U[5], (0.6 + 0.7) / 2);
  validateClampedKnots(U, 6, 2);
  const auto F = fittingKnots(u, 4, 2);  // eqns 9.68-9.69: d = 6/(3-2+1) = 3
  ASSERT_EQ(F.size(), 7u);
  EXPECT_DOUBLE_EQ(F[3], u[2]);  // j=1: i = 3, α = 0 -> ū_2
  const auto G = fittingKnots(u, 5, 2);  // h = 4: d = 6/(4-2+1) = 2
  EXPECT_DOUBLE_EQ(G[3], u[1]);          // j=1: i = 2, α = 0 -> ū_1
  EXPECT_DOUBLE_EQ(G[4], u[3]);          // j=2: i = 4, α = 0 -> ū_3
  const auto H = fittingKnots(u, 6, 3);  // h = 5, p = 3: d = 6/(5-3+1) = 2; j=1: ū_1
  EXPECT_DOUBLE_EQ(H[4], u[1]);
  validateClampedKnots(F, 4, 2);
  EXPECT_THROW(fittingKnots(u, 7, 2), std::invalid_argument);
  EXPECT_THROW(fittingKnots(u, 2, 2), std::invalid_argument);
}

TEST(Knots, ValidationRejectsBadVectors) {
  EXPECT_THROW(validateClampedKnots(std::vector<double>{0, 0, 1}, 2, 1), std::invalid_argument);
  EXPECT_THROW(validateClampedKnots(std::vector<double>{0, 0, 0.7, 0.5, 1, 1}, 4, 1),
               std::invalid_argument);
  EXPECT_THROW(validateClampedKnots(std::vector<double>{0, 0.1, 0.5, 1, 1}, 3, 1),
               std::invalid_argument);
  EXPECT_THROW(validateClampedKnots(std::vector<double>{0, 0, 0.5, 0.5, 1, 1}, 4, 1),
               std::invalid_argument);  // multiplicity 2 > p = 1
  EXPECT_THROW(validateClampedKnots(std::vector<double>{0, 0, std::nan(""), 1, 1}, 3, 1),
               std::invalid_argument);
  EXPECT_NO_THROW(validateClampedKnots(std::vector<double>{0, 0, 0.5, 1, 1}, 3, 1));
}
