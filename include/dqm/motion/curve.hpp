// dqmotion motion: curves over control points of any type (dual quaternions, 3-D points, ...).
//
// A control point type P needs a default constructor, copy, P + P and double * P (ControlPoint).
// Works for dqm::DualQuaternion (8 homogeneous coordinates, storage order Q1..Q4, Q0_1..Q0_4),
// Eigen fixed-size vectors (Vec3 for joints, Eigen::Matrix<double, D, 1> generally), etc.
// Every curve is parametrised on [0, 1] and evaluates to a P (for dual quaternions: a homogeneous
// dual quaternion, a rational motion in E^3; math §2.2-2.3):
//   Screw   : piecewise Q(t) = (1-t) Q_i + t Q_{i+1} (math (2.14)), key i at u = i/(n-1);
//   Bezier  : degree n-1 over n control points (math (2.15)): de Casteljau up to
//             kDeCasteljauMaxPoints points, above that the normalised Horner scheme (O(n) per
//             parameter, any degree; see detail::bezierHorner);
//   BSpline : degree p, clamped knots on [0,1] (math (2.16)-(2.17)), NURBS Book A2.1/A2.2.
// A single control point is a constant curve (any kind).
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "dqm/motion/bspline.hpp"

namespace dqm::motion {

template <class P>
concept ControlPoint = std::copyable<P> && std::default_initializable<P> &&
                       requires(const P& a, const P& b, double s) {
                         { a + b } -> std::convertible_to<P>;
                         { s * a } -> std::convertible_to<P>;
                       };

enum class CurveKind { kScrew, kBezier, kBSpline };

/// Highest degree for which the sequential evaluator uses the span's power (Taylor) form and
/// Horner's rule; above it, A2.2 on the cached span (the power form loses accuracy ~2^p eps).
inline constexpr std::size_t kHornerMaxDegree = 7;

/// Bézier curves of at most this many control points are evaluated by de Casteljau (O(n^2) per
/// parameter, NURBS Book A1.5); longer ones by detail::bezierHorner (O(n), any degree).
inline constexpr std::size_t kDeCasteljauMaxPoints = 16;

namespace detail {
inline void checkParameter(double u) {
  if (!(u >= 0.0 && u <= 1.0))
    throw std::invalid_argument("motion parameter u = " + std::to_string(u) + " is outside [0, 1]");
}
/// de Casteljau in place over w[0..n) (math (2.15) evaluated as NURBS Book A1.5).
template <ControlPoint P>
P deCasteljau(P* w, std::size_t n, double t) {
  const double s = 1.0 - t;
  for (std::size_t k = 1; k < n; ++k)
    for (std::size_t i = 0; i + k < n; ++i) w[i] = s * w[i] + t * w[i + 1];
  return w[0];
}

/// The Bézier of degree m = n-1 over cp[0..n) at t in [0,1] in O(m) (math (2.15), the Bernstein
/// sum B(t) = sum_i C(m,i) t^i s^(m-i) P_i, s = 1-t), without overflow for any degree.
/// Horner's rule in r = t/s (the nested Bernstein form, Schumaker & Volk, CAGD 3 (1986) 149-154):
///   B(t) = s^m X_0,  X_m = P_m,  X_{i-1} = P_{i-1} + c_i X_i,  c_i = r (m-i+1)/i
/// (c_1 ... c_i = C(m,i) r^i). X_0 grows like W_0 = (1+r)^m = s^-m (W: the same recurrence on 1s),
/// so each step is normalised: A_i = X_i / W_i is a convex combination,
///   A_{i-1} = b_{i-1} P_{i-1} + (c_i / (b_i + c_i)) A_i,  b_i = 1/W_i,  b_{i-1} = b_i / (b_i + c_i),
/// and B(t) = s^m W_0 A_0 = A_0 since s^m W_0 = (s + t)^m = 1. For t > 1/2 the reversed polygon is
/// evaluated at 1-t (exact: Sterbenz), so r <= 1 and b only decreases (an underflow of b to 0 drops
/// a weight below 1e-308). Ends are exact: A_0 = P_0 at t = 0, P_m at t = 1.
/// Rounding (first order, u = 2^-53, |P| = max |coordinate|): each c_i carries <= 4u (s, r, the
/// ratio, the product) and each b_{i-1} two more roundings; these perturb the normalised Bernstein
/// weights by at most 2 (4 + 2) m u in sum, and the m convex steps add <= 3 m u |P|: in all
/// |fl(B(t)) - B(t)| <= 15 m u |P| (tests/motion/curve_test.cpp checks it against de Casteljau).
template <ControlPoint P>
P bezierHorner(const P* cp, std::size_t n, double t) {
  const std::size_t m = n - 1;
  if (m == 0) return cp[0];
  const bool reversed = t > 0.5;
  const double x = reversed ? 1.0 - t : t;
  const double r = x / (1.0 - x);  // <= 1
  auto at = [&](std::size_t i) -> const P& { return reversed ? cp[m - i] : cp[i]; };
  P acc = at(m);
  double b = 1.0;
  for (std::size_t i = m; i >= 1; --i) {
    const double c = r * (static_cast<double>(m - i + 1) / static_cast<double>(i));
    const double d = b + c;
    b = b / d;
    acc = b * at(i - 1) + (c / d) * acc;
  }
  return acc;
}
}  // namespace detail

template <ControlPoint P>
class SequentialEvaluator;

template <ControlPoint P>
class Curve {
 public:
  Curve() : kind_(CurveKind::kBezier), cps_(1) {}

  /// Piecewise screw motion through the keys (math (2.14)). At least one key.
  static Curve screw(std::vector<P> keys) { return Curve(CurveKind::kScrew, std::move(keys), 1, {}); }
  /// Bézier of degree n-1 (math (2.15)). At least one control point.
  static Curve bezier(std::vector<P> cps) {
    const std::size_t p = cps.empty() ? 0 : cps.size() - 1;
    return Curve(CurveKind::kBezier, std::move(cps), p, {});
  }
  /// B-spline of degree p with a clamped knot vector on [0,1] (validated: see
  /// validateClampedKnots). Throws std::invalid_argument.
  static Curve bspline(std::vector<P> cps, std::size_t p, std::vector<double> knots) {
    return Curve(CurveKind::kBSpline, std::move(cps), p, std::move(knots));
  }
  /// B-spline of degree p with clamped uniform knots (math §2.3.3); needs cps.size() >= p+1.
  static Curve clampedBSpline(std::vector<P> cps, std::size_t p) {
    auto U = clampedUniformKnots(cps.size(), p);
    return Curve(CurveKind::kBSpline, std::move(cps), p, std::move(U));
  }

  CurveKind kind() const { return kind_; }
  /// Polynomial degree of each piece (screw: 1, Bézier: n-1, B-spline: p; 0 for one point).
  std::size_t degree() const { return cps_.size() == 1 ? 0 : degree_; }
  std::span<const P> controlPoints() const { return cps_; }
  /// Knot vector (B-spline only; empty otherwise).
  std::span<const double> knots() const { return knots_; }

  /// Evaluate at u in [0,1] (throws std::invalid_argument outside, NaN included). B-spline:
  /// A2.1 FindSpan + A2.2 BasisFuns + sum; Bézier: de Casteljau (<= kDeCasteljauMaxPoints points)
  /// or detail::bezierHorner; screw: eqn 2.14 on the segment.
  P evaluate(double u) const {
    detail::checkParameter(u);
    const std::size_t n = cps_.size();
    if (n == 1) return cps_[0];
    switch (kind_) {
      case CurveKind::kScrew: {
        const double x = u * static_cast<double>(n - 1);
        const std::size_t i = std::min(static_cast<std::size_t>(x), n - 2);
        const double t = x - static_cast<double>(i);
        return (1.0 - t) * cps_[i] + t * cps_[i + 1];  // math (2.14)
      }
      case CurveKind::kBezier: {
        if (n <= kDeCasteljauMaxPoints) {
          P w[kDeCasteljauMaxPoints];
          std::copy(cps_.begin(), cps_.end(), w);
          return detail::deCasteljau(w, n, u);
        }
        return detail::bezierHorner(cps_.data(), n, u);
      }
      case CurveKind::kBSpline: {
        const std::size_t p = degree_;
        const std::size_t span = findSpan(n - 1, p, u, knots_);  // NURBS Book A2.1
        constexpr std::size_t kStack = 32;
        double Nb[kStack];
        std::vector<double> heap;
        double* N = Nb;
        if (p + 1 > kStack) {
          heap.resize(p + 1);
          N = heap.data();
        }
        basisFuns(span, u, p, knots_, N);  // NURBS Book A2.2
        const P* c = cps_.data() + (span - p);
        P acc = N[0] * c[0];  // math (2.16) / NURBS Book A3.1
        for (std::size_t j = 1; j <= p; ++j) acc = acc + N[j] * c[j];
        return acc;
      }
    }
    return cps_[0];
  }

  /// N samples at u_k = k/(N-1), both ends included (N == 1: u = 0), via the sequential evaluator.
  std::vector<P> sample(std::size_t N) const {
    std::vector<P> out(N);
    sampleInto(out);
    return out;
  }
  void sampleInto(std::span<P> out) const;
  /// Evaluate at many parameters (any order; fastest when sorted), via the sequential evaluator.
  void evaluateMany(std::span<const double> us, std::span<P> out) const;

 private:
  friend class SequentialEvaluator<P>;
  Curve(CurveKind kind, std::vector<P> cps, std::size_t p, std::vector<double> knots)
      : kind_(kind), degree_(p), cps_(std::move(cps)), knots_(std::move(knots)) {
    if (cps_.empty()) throw std::invalid_argument("a motion needs at least one control point");
    if (kind_ == CurveKind::kBSpline) {
      if (p < 1 && cps_.size() > 1) throw std::invalid_argument("B-spline degree must be >= 1");
      if (cps_.size() < p + 1)
        throw std::invalid_argument("B-spline of degree " + std::to_string(p) + " needs at least " +
                                    std::to_string(p + 1) + " control points, got " +
                                    std::to_string(cps_.size()));
      validateClampedKnots(knots_, cps_.size(), p);
    }
  }

  CurveKind kind_;
  std::size_t degree_ = 0;
  std::vector<P> cps_;
  std::vector<double> knots_;
};

/// Evaluates one curve at a stream of parameters, reusing the current span: for a B-spline of
/// degree <= kHornerMaxDegree the span's power form (p+1 coefficient points, from spanPowerBasis)
/// is computed once per span and each parameter costs p Horner steps; above that degree the
/// span index is cached and A2.2 runs per parameter. Bézier: de Casteljau into a reused buffer
/// (<= kDeCasteljauMaxPoints points), else detail::bezierHorner (O(n) per parameter).
/// Not thread-safe (one evaluator per thread); the curve must outlive it.
template <ControlPoint P>
class SequentialEvaluator {
 public:
  explicit SequentialEvaluator(const Curve<P>& c) : c_(c) {
    const std::size_t p = c_.degree_;
    if (c_.kind_ == CurveKind::kBSpline) {
      coef_.resize(p + 1);
      M_.resize((p + 1) * (p + 1));
    } else if (c_.kind_ == CurveKind::kBezier && c_.cps_.size() <= kDeCasteljauMaxPoints) {
      coef_.resize(c_.cps_.size());
    }
  }

  P operator()(double u) {
    detail::checkParameter(u);
    return eval(u);
  }

  /// Unchecked fast path; u must lie in [0, 1].
  P eval(double u) {
    const std::size_t n = c_.cps_.size();
    if (n == 1) return c_.cps_[0];
    switch (c_.kind_) {
      case CurveKind::kScrew: {
        const double x = u * static_cast<double>(n - 1);
        const std::size_t i = std::min(static_cast<std::size_t>(x), n - 2);
        const double t = x - static_cast<double>(i);
        return (1.0 - t) * c_.cps_[i] + t * c_.cps_[i + 1];  // math (2.14)
      }
      case CurveKind::kBezier:
        if (n > kDeCasteljauMaxPoints) return detail::bezierHorner(c_.cps_.data(), n, u);
        std::copy(c_.cps_.begin(), c_.cps_.end(), coef_.begin());
        return detail::deCasteljau(coef_.data(), n, u);
      case CurveKind::kBSpline: {
        if (!(u >= lo_ && (u < hi_ || (u == hi_ && hi_ == 1.0)))) load(u);
        const std::size_t p = c_.degree_;
        if (p <= kHornerMaxDegree) {
          const double t = (u - lo_) * inv_h_;
          P acc = coef_[p];  // Horner on the span's power form
          for (std::size_t k = p; k-- > 0;) acc = t * acc + coef_[k];
          return acc;
        }
        basisFuns(span_, u, p, c_.knots_, M_.data());  // NURBS Book A2.2
        const P* cp = c_.cps_.data() + (span_ - p);
        P acc = M_[0] * cp[0];
        for (std::size_t j = 1; j <= p; ++j) acc = acc + M_[j] * cp[j];
        return acc;
      }
    }
    return c_.cps_[0];
  }

 private:
  void load(double u) {
    const std::size_t n = c_.cps_.size(), p = c_.degree_;
    const auto& U = c_.knots_;
    span_ = findSpan(n - 1, p, u, U);  // NURBS Book A2.1
    lo_ = U[span_];
    hi_ = U[span_ + 1];
    inv_h_ = 1.0 / (hi_ - lo_);
    if (p > kHornerMaxDegree) return;
    spanPowerBasis(span_, p, U, M_.data());
    const P* cp = c_.cps_.data() + (span_ - p);
    for (std::size_t k = 0; k <= p; ++k) {  // coefficient of t^k: sum_j M[j][k] P_{span-p+j}
      P acc = M_[k] * cp[0];
      for (std::size_t j = 1; j <= p; ++j) acc = acc + M_[j * (p + 1) + k] * cp[j];
      coef_[k] = acc;
    }
  }

  const Curve<P>& c_;
  std::vector<P> coef_;
  std::vector<double> M_;
  std::size_t span_ = 0;
  double lo_ = 1.0, hi_ = 0.0, inv_h_ = 0.0;  // empty until the first load
};

template <ControlPoint P>
void Curve<P>::sampleInto(std::span<P> out) const {
  const std::size_t N = out.size();
  if (N == 0) return;
  SequentialEvaluator<P> ev(*this);
  if (N == 1) {
    out[0] = ev.eval(0.0);
    return;
  }
  const double last = static_cast<double>(N - 1);
  for (std::size_t k = 0; k < N; ++k) out[k] = ev.eval(static_cast<double>(k) / last);  // k/(N-1)
}

template <ControlPoint P>
void Curve<P>::evaluateMany(std::span<const double> us, std::span<P> out) const {
  if (us.size() != out.size()) throw std::invalid_argument("evaluateMany: size mismatch");
  SequentialEvaluator<P> ev(*this);
  for (std::size_t k = 0; k < us.size(); ++k) out[k] = ev(us[k]);
}

}  // namespace dqm::motion
