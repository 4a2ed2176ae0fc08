// dqmotion motion: B-spline knots, basis functions and parametrisations (scalar, non-template).
//
// NOTATION (NURBS Book, Piegl & Tiller, used throughout dqm::motion): a degree-p B-spline with
// `count` = n+1 control points has the knot vector U = {u_0, ..., u_m}, m = n + p + 1, stored as a
// std::vector<double> of count + p + 1 knots in non-decreasing order. Every curve in dqm::motion is
// CLAMPED on the domain [0, 1]: u_0 = ... = u_p = 0 and u_{m-p} = ... = u_m = 1 (math §2.3.3).
// Basis values are returned in an array N[0..p] with N[j] = N_{span-p+j, p}(u) (NURBS Book A2.2).
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace dqm::motion {

/// How the parameter values ū_k of the key positions are chosen (design §4.4).
enum class Parametrization {
  kUniform,      ///< ū_k = k/n (math (2.19))
  kChord,        ///< ū_k from cumulative pose distances (NURBS Book eqn 9.5)
  kCentripetal,  ///< ū_k from cumulative square roots of pose distances (NURBS Book eqn 9.6)
};

const char* toString(Parametrization p);
/// "uniform" | "chord" | "centripetal"; throws std::invalid_argument otherwise.
Parametrization parseParametrization(const std::string& s);

/// Clamped uniform knots on [0,1] for `count` control points and degree p (p <= count-1; p ==
/// count-1 is a single Bézier span): internal knots j/(count-p), j = 1..count-p-1 (math §2.3.3, and
/// math (2.20), which is the same rule with n = count-1). Throws std::invalid_argument if
/// count < p+1.
std::vector<double> clampedUniformKnots(std::size_t count, std::size_t p);

/// NURBS Book A2.1 FindSpan: the span index i with U[i] <= u < U[i+1], p <= i <= n, where
/// n = count-1; u == U[n+1] returns n (so the domain end belongs to the last span).
/// u must lie in [U[p], U[n+1]] (not checked here).
std::size_t findSpan(std::size_t n, std::size_t p, double u, std::span<const double> U);

/// NURBS Book A2.2 BasisFuns: the p+1 non-vanishing basis functions at u in span i, into N[0..p].
/// Scratch: left/right need p+1 doubles each (pass nullptr to use a stack buffer when p <= 31).
void basisFuns(std::size_t i, double u, std::size_t p, std::span<const double> U, double* N);

/// Power-basis (Taylor) form of the p+1 non-vanishing basis functions on span i: with
/// u = U[i] + (U[i+1]-U[i]) t, N_{i-p+j,p}(u) = sum_k M[j*(p+1)+k] t^k, t in [0,1]. This is A2.2
/// run on polynomials in t instead of numbers (the denominators of A2.2 do not depend on u).
/// Used by the span-cached evaluator. M must hold (p+1)^2 doubles. U[i] < U[i+1] required.
void spanPowerBasis(std::size_t i, std::size_t p, std::span<const double> U, double* M);

/// ū_k = k/(count-1), k = 0..count-1 (math (2.19)); count == 1 gives {0}.
std::vector<double> uniformParameters(std::size_t count);

/// Parameters from the distances between successive points (dist.size() == count-1):
/// chord: ū_k = ū_{k-1} + d_k / Σd (NURBS Book eqn 9.5); centripetal: with sqrt(d_k) (eqn 9.6);
/// uniform: eqn 2.19 (dist ignored). If Σd == 0 (all points the same) the uniform parameters are
/// returned. Distances must be finite and >= 0 (std::invalid_argument otherwise).
std::vector<double> parametersFromDistances(std::span<const double> dist, Parametrization kind);

/// Knots by averaging (NURBS Book eqn 9.8) for interpolating count = n+1 points with degree p:
/// u_{j+p} = (1/p) Σ_{i=j}^{j+p-1} ū_i, j = 1..n-p; clamped at 0 and 1.
std::vector<double> averagedKnots(std::span<const double> params, std::size_t p);

/// Knots for least-squares fitting with h+1 = controls control points (NURBS Book eqns 9.68-9.69):
/// with m+1 = params.size() data, d = (m+1)/(h-p+1), u_{p+j} = (1-α) ū_{i-1} + α ū_i with
/// i = int(j d), α = j d - i, j = 1..h-p. Requires p <= h <= m.
std::vector<double> fittingKnots(std::span<const double> params, std::size_t controls,
                                 std::size_t p);

/// Validate a clamped knot vector on [0,1] for count control points and degree p: size, finite,
/// non-decreasing, clamped, interior multiplicity <= p. Throws std::invalid_argument (naming what).
void validateClampedKnots(std::span<const double> U, std::size_t count, std::size_t p);

}  // namespace dqm::motion
