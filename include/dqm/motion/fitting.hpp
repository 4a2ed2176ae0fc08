// dqmotion motion: global B-spline interpolation (NURBS Book A9.1, math §2.3.4) and least-squares
// fitting (NURBS Book §9.4.1), generic over the control-point type (see curve.hpp).
//
// Both solve banded systems in O(n·p²) with BandedLU (no dense solver). Points are solved for as
// whole P values (all coordinates at once, one parametrisation and one knot vector for the real and
// dual parts together: design §4.4).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "dqm/motion/banded.hpp"
#include "dqm/motion/curve.hpp"

namespace dqm::motion {

/// Knot placement for global interpolation.
enum class KnotRule {
  kSeedUniform,  ///< clamped uniform knots, math (2.20) (ill-conditioned for many points)
  kAveraged,     ///< averaging of the parameters, NURBS Book eqn 9.8
};

/// Above this growth (BandedLU::inverseNormEstimate: how much the solve can amplify the data) the
/// seed's uniform knots are considered ill-conditioned and designMotion() falls back to averaged
/// knots (DesignInfo reports it). Measured growth, cubic: uniform knots 6.9 (8 keys), 71 (20),
/// 2.3e3 (40), 4.6e7 (100), 3e28 (400); averaged knots 4.75 for every n. Quintic: uniform 35 (8),
/// 6e3 (20), 1.3e22 (100); averaged 21.
inline constexpr double kUniformKnotsMaxGrowth = 1e3;

/// The (count x count) collocation matrix A[k][i] = N_{i,p}(ū_k) (NURBS Book eqn 9.3 / math
/// (2.18)) in band storage, factorised. Throws std::invalid_argument if it is singular (e.g. two
/// equal parameters, or a knot span without a parameter: Schoenberg-Whitney violated).
BandedLU collocationLU(std::span<const double> params, std::span<const double> U, std::size_t p);

/// Normal equations of the least-squares fit (NURBS Book eqn 9.66, matrix NᵀN) for the interior
/// unknowns P_1..P_{h-1}, in band storage (bandwidth max(p, 2)), factorised. smoothing = λ >= 0
/// adds λ DᵀD, D the second-difference operator on P_0..P_h (P-splines, Eilers & Marx 1996,
/// Statist. Sci. 11(2) eqn 4 with d = 2; a Tikhonov penalty).
BandedLU normalEquationsLU(std::span<const double> params, std::span<const double> U,
                           std::size_t p, std::size_t controls, double smoothing = 0.0);

/// The largest number of control poses the fit chooses for `count` data points of degree p:
/// max(p+1, count/4) (integer division). At least 4 data per control pose keeps every
/// control's least-squares system over-determined; ~count controls for count noisy points make
/// the fit an interpolant of the noise, whose oscillation between the data is unbounded
/// (issue 13: 378 controls for 384 tracked points reached 64e6 px).
inline std::size_t maxFitControls(std::size_t count, std::size_t p) {
  return std::max<std::size_t>(p + 1, count / 4);
}

template <ControlPoint P>
struct Interpolant {
  Curve<P> curve;               ///< passes through every point at its parameter
  std::vector<double> params;   ///< ū_k, one per point
  double growth = 1.0;          ///< BandedLU::inverseNormEstimate() of the solved system
};

/// Global interpolation (NURBS Book A9.1): control points P with C(ū_k) = Q_k for every k.
/// params: one per point, strictly increasing from 0 to 1. 1 <= p <= points.size()-1.
template <ControlPoint P>
Interpolant<P> interpolate(std::span<const P> points, std::size_t p, std::vector<double> params,
                           KnotRule rule) {
  const std::size_t count = points.size();
  if (count < 2) throw std::invalid_argument("interpolation needs at least 2 points");
  if (p < 1 || p > count - 1)
    throw std::invalid_argument("interpolation of degree " + std::to_string(p) + " needs at least " +
                                std::to_string(p + 1) + " points, got " + std::to_string(count));
  if (params.size() != count) throw std::invalid_argument("interpolation: one parameter per point");
  for (std::size_t k = 1; k < count; ++k)
    if (!(params[k] > params[k - 1]))
      throw std::invalid_argument("interpolation: parameters of points " + std::to_string(k - 1) +
                                  " and " + std::to_string(k) + " are not increasing");
  std::vector<double> U = rule == KnotRule::kSeedUniform ? clampedUniformKnots(count, p)  // eqn 2.20
                                                        : averagedKnots(params, p);      // eqn 9.8
  BandedLU lu = collocationLU(params, U, p);
  std::vector<P> cps(points.begin(), points.end());
  lu.solveInPlace(std::span<P>(cps));
  const double growth = lu.inverseNormEstimate();
  Interpolant<P> out{Curve<P>::bspline(std::move(cps), p, std::move(U)), std::move(params), growth};
  return out;
}

/// Least-squares fit (NURBS Book §9.4.1) of data Q_0..Q_m with `controls` = h+1 control points,
/// degree p, P_0 = Q_0 and P_h = Q_m (clamped ends), knots by eqns 9.68-9.69.
/// Requires p+1 <= controls <= data.size() and params.size() == data.size() (non-decreasing,
/// 0 to 1). controls == data.size() (and smoothing 0): the fit is exact, and it is computed as
/// the global interpolant with averaged knots (NURBS eqn 9.8; zero error is the least-squares
/// optimum, and the square normal equations with eqn 9.69 knots would be needlessly
/// ill-conditioned). smoothing = λ >= 0 minimises Σ_k |C(ū_k) − Q_k|² + λ Σ_i |P_{i−1} − 2P_i +
/// P_{i+1}|² instead (P-splines, Eilers & Marx 1996): λ = 0 is the plain least-squares fit, large
/// λ pulls the control poses onto a straight line between the clamped ends.
template <ControlPoint P>
Curve<P> fitLeastSquares(std::span<const P> data, std::size_t p, std::size_t controls,
                         std::span<const double> params, double smoothing = 0.0) {
  const std::size_t count = data.size();
  if (count < 2) throw std::invalid_argument("least-squares fitting needs at least 2 points");
  if (p < 1) throw std::invalid_argument("least-squares fitting: degree must be >= 1");
  if (controls < p + 1 || controls > count)
    throw std::invalid_argument("least-squares fitting of degree " + std::to_string(p) + " needs " +
                                std::to_string(p + 1) + ".." + std::to_string(count) +
                                " control points, got " + std::to_string(controls));
  if (params.size() != count) throw std::invalid_argument("least-squares fitting: one parameter per point");
  if (!(smoothing >= 0.0) || !std::isfinite(smoothing))
    throw std::invalid_argument("least-squares fitting: smoothing must be a finite number >= 0");
  const std::size_t m = count - 1, h = controls - 1;
  if (controls == count && smoothing == 0.0) {
    std::vector<double> u(params.begin(), params.end());
    bool increasing = true;
    for (std::size_t k = 1; k < count; ++k) increasing = increasing && u[k] > u[k - 1];
    if (!increasing)
      throw std::invalid_argument("least-squares fitting: as many control points as data needs "
                                  "distinct parameters (the data repeat a pose)");
    return interpolate<P>(data, p, std::move(u), KnotRule::kAveraged).curve;
  }
  std::vector<double> U = fittingKnots(params, controls, p);
  try {
    validateClampedKnots(U, controls, p);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("least-squares fitting: ") + e.what() +
                                " (too many data share one parameter for " +
                                std::to_string(controls) + " control points: use fewer control "
                                "points or the uniform parametrisation)");
  }
  std::vector<P> cps(controls, data[0]);
  cps[h] = data[m];
  if (h >= 2) {
    const BandedLU lu = normalEquationsLU(params, U, p, controls, smoothing);
    const P zero = 0.0 * data[0];
    std::vector<P> rhs(h - 1, zero);
    if (smoothing > 0.0) {
      // the fixed ends P_0 = Q_0, P_h = Q_m in the second differences r = 1..h-1 (rows
      // P_{r-1} - 2P_r + P_{r+1}) move to the right-hand side: -λ Σ_r D_{r,i} D_{r,j} P_j, j ∈ {0, h}
      const double c[3] = {1.0, -2.0, 1.0};
      for (std::size_t r = 1; r < h; ++r)
        for (std::size_t a = 0; a < 3; ++a) {
          const std::size_t i = r - 1 + a;
          if (i < 1 || i > h - 1) continue;
          for (std::size_t b = 0; b < 3; ++b) {
            const std::size_t j = r - 1 + b;
            if (j == 0) rhs[i - 1] = rhs[i - 1] + (-smoothing * c[a] * c[b]) * data[0];
            if (j == h) rhs[i - 1] = rhs[i - 1] + (-smoothing * c[a] * c[b]) * data[m];
          }
        }
    }
    std::vector<double> N(p + 1);
    for (std::size_t k = 1; k < m; ++k) {
      const std::size_t s = findSpan(h, p, params[k], U);  // NURBS Book A2.1
      basisFuns(s, params[k], p, U, N.data());             // NURBS Book A2.2
      // R_k = Q_k - N_{0,p}(ū_k) Q_0 - N_{h,p}(ū_k) Q_m (NURBS Book eqn 9.63)
      P Rk = data[k];
      if (s - p == 0) Rk = Rk + (-N[0]) * data[0];
      if (s == h) Rk = Rk + (-N[p]) * data[m];
      for (std::size_t j = 0; j <= p; ++j) {  // R_i = sum_k N_{i,p}(ū_k) R_k (eqn 9.67)
        const std::size_t i = s - p + j;
        if (i >= 1 && i <= h - 1 && N[j] != 0.0) rhs[i - 1] = rhs[i - 1] + N[j] * Rk;
      }
    }
    lu.solveInPlace(std::span<P>(rhs));
    for (std::size_t i = 1; i < h; ++i) cps[i] = rhs[i - 1];
  }
  return Curve<P>::bspline(std::move(cps), p, std::move(U));
}

}  // namespace dqm::motion
