// dqmotion motion: the top-level design API used by the CLI, the capture engine and the studio.
//
//   MotionSpec spec;                          // method, degree, parametrisation, ...
//   spec.method = Method::kInterpolate; spec.param = Parametrization::kCentripetal;
//   Motion m = designMotion(keys, spec);      // keys: dual quaternions (storage Q1..Q4, Q0_1..Q0_4)
//   DualQuaternion q = m.evaluate(0.5);       // homogeneous dual quaternion at u in [0,1]
//   RigidTransform T = m.rigid(0.5);          // (R, d) (math (2.13) / (2.8)); m.matrix(u): 4x4
//   auto poses = m.sample(100);               // u = k/99, both ends included
//   m.controlPoints();                        // the control positions (interpolation: seed's C_new)
//
// The same algorithms on 3-D points (joint trajectories): designTrajectory(points, spec).
// Any other point type: design<P>(keys, spec) with a PointTraits<P> specialisation.
//
// Conventions: every motion is parametrised on [0,1]. Key positions are homogeneous: their scale
// is their weight in the rational motion (it is NOT normalised away). With align_signs (default)
// each key is first flipped (real and dual parts together) so that Q_i . Q_{i-1} >= 0 (design §3).
//
// Degenerate inputs (design §4.9), all std::invalid_argument unless said:
//  - no keys; NaN/inf coordinates; an unknown method;
//  - |Q| ~ 0 in a key: dqm::DegeneratePose;
//  - one key: every method gives the constant motion at that pose (degree 0);
//  - fewer keys than degree+1 (B-spline, interpolation, fit controls): an error naming the counts,
//    or, with clamp_degree, the degree lowered to what the keys allow (DesignInfo::degree_clamped);
//  - repeated keys: fine for screw, Bézier, B-spline, uniform interpolation and fitting; for chord /
//    centripetal interpolation two successive keys at zero pose distance are an error naming them
//    (the interpolation conditions would contradict); if ALL keys are one pose, uniform parameters
//    are used (constant motion);
//  - uniform interpolation of many keys: the seed's knots (eqn 2.20) become ill-conditioned
//    (growth > kUniformKnotsMaxGrowth); averaged knots (NURBS eqn 9.8) are used instead and
//    DesignInfo::uniform_knots_fallback / notes say so;
//  - evaluation outside [0,1]; to (R, d) where the motion passes through |Q| ~ 0: DegeneratePose.
#pragma once

#include <cmath>
#include <cstdio>
#include <concepts>
#include <cstddef>
#include <algorithm>
#include <limits>
#include <span>
#include <utility>
#include <string>
#include <vector>

#include "dqm/geometry/dual_quaternion.hpp"
#include "dqm/geometry/pose_distance.hpp"
#include "dqm/motion/curve.hpp"
#include "dqm/motion/fitting.hpp"

namespace dqm::motion {

enum class Method { kScrew, kBezier, kBSpline, kInterpolate, kFit };
const char* toString(Method m);
/// "screw" | "bezier" | "bspline" | "interpolate" | "fit"; throws std::invalid_argument.
Method parseMethod(const std::string& s);

struct MotionSpec {
  Method method = Method::kBSpline;
  int degree = 3;  ///< B-spline, interpolation, fit (screw: 1, Bézier: n-1 regardless)
  Parametrization param = Parametrization::kUniform;  ///< interpolation and fit
  std::size_t samples = 100;        ///< default N for MotionT::sample()
  /// fit: h+1 control poses (0: chosen by fit_tolerance). Either way at most
  /// maxFitControls(n, p) = max(p+1, n/4): a larger count is lowered to it (a note says so).
  std::size_t fit_controls = 0;
  double fit_tolerance = 0.0;       ///< fit: max dense error (below), used when fit_controls == 0
  /// fit: λ >= 0 of the second-difference penalty on the control poses (fitLeastSquares;
  /// P-splines, Eilers & Marx 1996). 0 = plain least squares (NURBS Book §9.4.1).
  double fit_smoothing = 0.0;
  double distance_radius = kBodyDistanceRadius;  ///< R of the pose distance (math (3.5))
  bool align_signs = true;          ///< design §3 sign consistency before blending
  bool clamp_degree = false;        ///< lower a too-high degree instead of throwing
  friend bool operator==(const MotionSpec&, const MotionSpec&) = default;
};

struct DesignInfo {
  Method method = Method::kBSpline;
  std::size_t degree = 0;  ///< the degree actually used
  Parametrization param = Parametrization::kUniform;
  std::size_t keys = 0;      ///< number of key positions (data points for fit)
  std::size_t controls = 0;  ///< number of control points of the result
  bool degree_clamped = false;
  bool uniform_knots_fallback = false;  ///< uniform interpolation used averaged knots (see above)
  double growth = 1.0;  ///< interpolation: BandedLU::inverseNormEstimate (amplification of data)
  /// fit: the dense error, max over the data AND kFitErrorSamplesPerSpan − 1 parameters inside
  /// every data span [ū_k, ū_{k+1}] of distance(C(u), L(u)), L the piecewise-linear (screw,
  /// math (2.14)) interpolant of the data at their parameters: a curve that swings away
  /// between the data cannot report a small error.
  double fit_max_error = 0.0;
  std::vector<std::string> notes;       ///< human-readable remarks (fallbacks, clamps)
};

/// What design<P> needs to know about a point type: finiteness / validity, a distance (for chord
/// and centripetal parameters and for the fit tolerance) and sign alignment.
template <class P>
struct PointTraits;

template <>
struct PointTraits<DualQuaternion> {
  /// Throws std::invalid_argument (non-finite) or DegeneratePose (|Q| ~ 0) naming the index.
  static void validate(const DualQuaternion& q, std::size_t index);
  /// The pose distance (math (3.4)-(3.7)) with radius R; +inf where a pose is degenerate.
  static double distance(const DualQuaternion& a, const DualQuaternion& b, double R);
  /// distance(pts[k], pts[k+1], R) for every k, each pose's biquaternion computed once.
  static std::vector<double> successiveDistances(std::span<const DualQuaternion> pts, double R);
  /// True if alignSigns would flip anything.
  static bool needsAlign(std::span<const DualQuaternion> keys);
  static void align(std::span<DualQuaternion> keys) { alignSigns(keys); }
};

template <int D>
struct PointTraits<Eigen::Matrix<double, D, 1>> {
  static void validate(const Eigen::Matrix<double, D, 1>& p, std::size_t index) {
    if (!p.allFinite())
      throw std::invalid_argument("point " + std::to_string(index) + " is not finite");
  }
  static double distance(const Eigen::Matrix<double, D, 1>& a, const Eigen::Matrix<double, D, 1>& b,
                         double) {
    return (a - b).norm();
  }
  static std::vector<double> successiveDistances(std::span<const Eigen::Matrix<double, D, 1>> pts,
                                                 double R) {
    std::vector<double> d(pts.empty() ? 0 : pts.size() - 1);
    for (std::size_t k = 0; k < d.size(); ++k) d[k] = distance(pts[k], pts[k + 1], R);
    return d;
  }
  static bool needsAlign(std::span<const Eigen::Matrix<double, D, 1>>) { return false; }
  static void align(std::span<Eigen::Matrix<double, D, 1>>) {}
};

/// Evaluations per data span for DesignInfo::fit_max_error.
inline constexpr std::size_t kFitErrorSamplesPerSpan = 8;

/// The stated, monotone map between a motion's parameter u and time t (seconds): piecewise linear
/// through nodes (u_k, t_k), both strictly increasing — the key positions' (or the data's)
/// parameters and times. Outside the nodes it is clamped. Empty: the inputs had no times.
class TimeMap {
 public:
  TimeMap() = default;
  /// Nodes through (u[k], t[k]); a node whose u or t does not increase past the last kept node
  /// is skipped (a repeated pose at zero distance keeps its first time). Throws
  /// std::invalid_argument for different sizes or non-finite values.
  static TimeMap through(std::span<const double> u, std::span<const double> t);
  bool empty() const { return u_.empty(); }
  double t(double u) const;  ///< seconds at parameter u
  double u(double t) const;  ///< parameter at time t (the inverse of t(u) on the nodes' range)
  double start() const { return t_.empty() ? 0.0 : t_.front(); }
  double end() const { return t_.empty() ? 0.0 : t_.back(); }
  std::span<const double> nodesU() const { return u_; }
  std::span<const double> nodesT() const { return t_; }

 private:
  std::vector<double> u_, t_;
};

template <ControlPoint P>
class MotionT {
 public:
  MotionT(Curve<P> c, std::vector<double> keyParams, DesignInfo info)
      : curve_(std::move(c)), key_params_(std::move(keyParams)), info_(std::move(info)) {}

  const Curve<P>& curve() const { return curve_; }
  const DesignInfo& info() const { return info_; }
  /// Homogeneous value at u in [0,1].
  P evaluate(double u) const { return curve_.evaluate(u); }
  /// N samples at u = k/(N-1), both ends included.
  std::vector<P> sample(std::size_t N) const { return curve_.sample(N); }
  std::span<const P> controlPoints() const { return curve_.controlPoints(); }
  std::span<const double> knots() const { return curve_.knots(); }
  std::size_t degree() const { return curve_.degree(); }
  /// One parameter per key position: where the motion passes it (screw, interpolation, fit: ū_k)
  /// or, for Bézier / B-spline approximation, the key's Greville abscissa (where it pulls most).
  std::span<const double> keyParameters() const { return key_params_; }
  /// u <-> t (seconds); empty unless setTimes() was called.
  const TimeMap& time() const { return time_; }
  /// The map through (keyParameters()[k], times[k]): the keys' (or data's) times, one per key.
  void setTimes(std::span<const double> times) {
    if (times.size() != key_params_.size())
      throw std::invalid_argument("motion times: one time per key position (" +
                                  std::to_string(key_params_.size()) + "), got " +
                                  std::to_string(times.size()));
    time_ = TimeMap::through(key_params_, times);
  }

  /// (R, d) at u (math (2.13) and (2.8)); DegeneratePose where |Q(u)| ~ 0.
  RigidTransform rigid(double u) const
    requires std::same_as<P, DualQuaternion>
  {
    return rigidFromDualQuat(curve_.evaluate(u));
  }
  Mat4 matrix(double u) const
    requires std::same_as<P, DualQuaternion>
  {
    return rigid(u).matrix();
  }
  std::vector<RigidTransform> sampleRigid(std::size_t N) const
    requires std::same_as<P, DualQuaternion>
  {
    const auto q = curve_.sample(N);
    std::vector<RigidTransform> out(q.size());
    for (std::size_t k = 0; k < q.size(); ++k) out[k] = rigidFromDualQuat(q[k]);
    return out;
  }

 private:
  Curve<P> curve_;
  std::vector<double> key_params_;
  DesignInfo info_;
  TimeMap time_;
};

using Motion = MotionT<DualQuaternion>;
using Trajectory = MotionT<Vec3>;

namespace detail {
std::size_t checkedDegree(int degree, std::size_t maxDegree, bool clamp, const char* what,
                          DesignInfo& info);
std::vector<double> grevilleAbscissae(std::span<const double> U, std::size_t count, std::size_t p);
}  // namespace detail

/// Parameters ū_k of the points for a parametrisation, from ONE distance between successive
/// points (design §4.4). `forInterpolation`: zero distance between two successive (not all) points
/// is an error.
template <ControlPoint P>
std::vector<double> parametersFor(std::span<const P> pts, Parametrization kind, double radius,
                                  bool forInterpolation) {
  if (kind == Parametrization::kUniform || pts.size() < 2) return uniformParameters(pts.size());
  const std::vector<double> dist = PointTraits<P>::successiveDistances(pts, radius);
  double total = 0.0;
  for (std::size_t k = 0; k < dist.size(); ++k) {
    if (!std::isfinite(dist[k]))
      throw std::invalid_argument("distance between points " + std::to_string(k) + " and " +
                                  std::to_string(k + 1) + " is not finite");
    total += dist[k];
  }
  if (forInterpolation && total > 0.0) {
    for (std::size_t k = 0; k < dist.size(); ++k)
      if (dist[k] <= 1e-12 * total)
        throw std::invalid_argument(
            "key positions " + std::to_string(k) + " and " + std::to_string(k + 1) +
            " are the same pose (distance 0): " + toString(kind) +
            " interpolation cannot pass through both at different parameters; remove the "
            "duplicate or use the uniform parametrisation");
  }
  return parametersFromDistances(dist, kind);
}

namespace detail {

/// Global interpolation through every key (NURBS Book A9.1): the seed's uniform knots (math
/// (2.20)), or averaged knots (NURBS eqn 9.8) for chord / centripetal parameters and where the
/// uniform ones are ill-conditioned.
template <ControlPoint P>
MotionT<P> interpolationDesign(std::span<const P> keys, const MotionSpec& spec, DesignInfo info) {
  const std::size_t n = keys.size();
  const std::size_t p = checkedDegree(spec.degree, n - 1, spec.clamp_degree, "interpolation", info);
  info.controls = n;
  auto params = parametersFor<P>(keys, spec.param, spec.distance_radius, true);
  const bool uniform = spec.param == Parametrization::kUniform;
  auto ip = uniform ? interpolate<P>(keys, p, params, KnotRule::kSeedUniform)
                    : interpolate<P>(keys, p, std::move(params), KnotRule::kAveraged);
  if (uniform && !(ip.growth <= kUniformKnotsMaxGrowth)) {
    auto avg = interpolate<P>(keys, p, std::move(params), KnotRule::kAveraged);
    if (avg.growth < ip.growth) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.3g", ip.growth);
      info.uniform_knots_fallback = true;
      info.notes.push_back("uniform knots (math (2.20)) are ill-conditioned for " +
                           std::to_string(n) + " key positions of degree " + std::to_string(p) +
                           " (growth " + buf +
                           "); used knots averaged from the uniform parameters (NURBS eqn 9.8)");
      ip = std::move(avg);
    }
  }
  info.growth = ip.growth;
  return MotionT<P>(std::move(ip.curve), std::move(ip.params), std::move(info));
}

/// The dense error of a fit (DesignInfo::fit_max_error): the largest distance from the curve to
/// the piecewise-linear interpolant of the data (math (2.14)), at the data and inside every span.
template <ControlPoint P>
struct DenseFitError {
  std::vector<double> u;
  std::vector<P> ref;
  double radius = 1;
  DenseFitError(std::span<const P> keys, const std::vector<double>& params, double r) : radius(r) {
    const std::size_t n = keys.size();
    for (std::size_t k = 0; k < n; ++k) {
      u.push_back(params[k]);
      ref.push_back(keys[k]);
      if (k + 1 == n || !(params[k + 1] > params[k])) continue;
      for (std::size_t j = 1; j < kFitErrorSamplesPerSpan; ++j) {
        const double s = double(j) / double(kFitErrorSamplesPerSpan);
        u.push_back((1.0 - s) * params[k] + s * params[k + 1]);
        ref.push_back((1.0 - s) * keys[k] + s * keys[k + 1]);  // eqn 2.14
      }
    }
  }
  double operator()(const Curve<P>& c) const {
    std::vector<P> at(u.size());
    c.evaluateMany(u, at);
    double e = 0.0;
    for (std::size_t k = 0; k < at.size(); ++k) {
      const double d = PointTraits<P>::distance(at[k], ref[k], radius);
      e = std::isfinite(d) ? std::max(e, d) : std::numeric_limits<double>::infinity();
    }
    return e;
  }
};

inline std::string fitToleranceNote(double err, double tolerance, std::size_t n, std::size_t cap) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.4g (tolerance %.4g)", err, tolerance);
  return "fit: the tolerance is not met with the most control poses the " + std::to_string(n) +
         " poses support (" + std::to_string(cap) + " = max(p+1, n/4)): dense error " + buf;
}

/// A fit of degree p whose control count meets spec.fit_tolerance: bisection on h+1 in
/// [p+1, maxFitControls(n, p)] (the error is not strictly monotone in h, so this finds a small
/// count that meets the tolerance); if even the cap does not meet it, the cap is used and a note
/// gives the error reached.
template <ControlPoint P>
MotionT<P> fitByTolerance(std::span<const P> keys, std::size_t p, std::vector<double> params,
                          const MotionSpec& spec, const DenseFitError<P>& errorOf, DesignInfo info) {
  const std::size_t n = keys.size();
  const double lambda = spec.fit_smoothing;
  std::size_t lo = p + 1, hi = std::max(lo, maxFitControls(n, p));
  Curve<P> best = fitLeastSquares<P>(keys, p, lo, params, lambda);
  double bestErr = errorOf(best);
  if (bestErr > spec.fit_tolerance && hi == lo)
    info.notes.push_back(fitToleranceNote(bestErr, spec.fit_tolerance, n, hi));
  if (bestErr > spec.fit_tolerance && hi > lo) {
    Curve<P> top = fitLeastSquares<P>(keys, p, hi, params, lambda);
    double topErr = errorOf(top);
    if (topErr > spec.fit_tolerance) {
      info.notes.push_back(fitToleranceNote(topErr, spec.fit_tolerance, n, hi));
      lo = hi - 1;  // skip the search: the cap's curve is the answer
    }
    while (hi - lo > 1) {
      const std::size_t mid = lo + (hi - lo) / 2;
      Curve<P> c = fitLeastSquares<P>(keys, p, mid, params, lambda);
      const double e = errorOf(c);
      if (e <= spec.fit_tolerance) {
        hi = mid;
        top = std::move(c);
        topErr = e;
      } else {
        lo = mid;
      }
    }
    best = std::move(top);
    bestErr = topErr;
    lo = hi;
  }
  info.controls = lo;
  info.fit_max_error = bestErr;
  return MotionT<P>(std::move(best), std::move(params), std::move(info));
}

/// Least-squares fitting (NURBS Book 9.4.1) with spec.fit_controls control poses (lowered to
/// maxFitControls), or as few as meet spec.fit_tolerance.
template <ControlPoint P>
MotionT<P> fitDesign(std::span<const P> keys, const MotionSpec& spec, DesignInfo info) {
  const std::size_t n = keys.size();
  auto params = parametersFor<P>(keys, spec.param, spec.distance_radius, false);
  const DenseFitError<P> errorOf(keys, params, spec.distance_radius);
  if (!(spec.fit_smoothing >= 0.0) || !std::isfinite(spec.fit_smoothing))
    throw std::invalid_argument("fit: smoothing must be a finite number >= 0");
  std::size_t controls = spec.fit_controls;
  if (controls == 0) {
    if (!(spec.fit_tolerance > 0.0) || !std::isfinite(spec.fit_tolerance))
      throw std::invalid_argument("fit: give a number of control poses or a tolerance > 0");
    const std::size_t p = checkedDegree(spec.degree, n - 1, spec.clamp_degree, "fitting", info);
    return fitByTolerance<P>(keys, p, std::move(params), spec, errorOf, std::move(info));
  }
  if (controls > n)
    throw std::invalid_argument("fit: " + std::to_string(controls) + " control poses requested but only " +
                                std::to_string(n) + " poses given");
  if (controls < 2) throw std::invalid_argument("fit: at least 2 control poses are needed");
  const std::size_t p = checkedDegree(spec.degree, controls - 1, spec.clamp_degree, "fitting", info);
  if (controls > maxFitControls(n, p)) {
    info.notes.push_back("fit: " + std::to_string(controls) + " control poses lowered to " +
                         std::to_string(maxFitControls(n, p)) + " (at most max(p+1, n/4) for " +
                         std::to_string(n) + " poses)");
    controls = maxFitControls(n, p);
  }
  auto c = fitLeastSquares<P>(keys, p, controls, params, spec.fit_smoothing);
  info.fit_max_error = errorOf(c);
  info.controls = controls;
  return MotionT<P>(std::move(c), std::move(params), std::move(info));
}

}  // namespace detail

/// Design a motion of any point type through / near the keys (see the header comment).
template <ControlPoint P>
MotionT<P> design(std::span<const P> keysIn, const MotionSpec& spec) {
  if (keysIn.empty()) throw std::invalid_argument("designing a motion needs at least one key position");
  for (std::size_t k = 0; k < keysIn.size(); ++k) PointTraits<P>::validate(keysIn[k], k);
  if (!(spec.distance_radius > 0.0) || !std::isfinite(spec.distance_radius))
    throw std::invalid_argument("distance radius must be > 0");
  // Sign alignment (design §3) on a copy, made only when something flips.
  std::vector<P> alignedCopy;
  std::span<const P> keys = keysIn;
  if (spec.align_signs && PointTraits<P>::needsAlign(keysIn)) {
    alignedCopy.assign(keysIn.begin(), keysIn.end());
    PointTraits<P>::align(alignedCopy);
    keys = alignedCopy;
  }
  auto owned = [&] { return std::vector<P>(keys.begin(), keys.end()); };
  const std::size_t n = keys.size();
  DesignInfo info;
  info.method = spec.method;
  info.param = spec.param;
  info.keys = n;
  if (n == 1) {  // design §4.9: a single key position is the constant motion
    info.controls = 1;
    info.notes.push_back("a single key position: constant motion");
    return MotionT<P>(Curve<P>::bezier(owned()), {0.0}, std::move(info));
  }
  switch (spec.method) {
    case Method::kScrew: {
      info.degree = 1;
      info.controls = n;
      auto up = uniformParameters(n);
      return MotionT<P>(Curve<P>::screw(owned()), std::move(up), std::move(info));
    }
    case Method::kBezier: {
      info.degree = n - 1;
      info.controls = n;
      auto up = uniformParameters(n);  // Greville abscissae of a Bézier: i/(n-1)
      return MotionT<P>(Curve<P>::bezier(owned()), std::move(up), std::move(info));
    }
    case Method::kBSpline: {
      const std::size_t p = detail::checkedDegree(spec.degree, n - 1, spec.clamp_degree,
                                                  "B-spline approximation", info);
      info.controls = n;
      auto c = Curve<P>::clampedBSpline(owned(), p);
      auto g = detail::grevilleAbscissae(c.knots(), n, p);
      return MotionT<P>(std::move(c), std::move(g), std::move(info));
    }
    case Method::kInterpolate: return detail::interpolationDesign<P>(keys, spec, std::move(info));
    case Method::kFit: return detail::fitDesign<P>(keys, spec, std::move(info));
  }
  throw std::invalid_argument("unknown motion method");
}

/// A fit of a capture is not made across its gaps. splitAtGaps: the index ranges [first, last)
/// of the pieces between steps t_{k+1} − t_k > maxGap. Throws for non-finite or decreasing times
/// or maxGap <= 0.
std::vector<std::pair<std::size_t, std::size_t>> splitAtGaps(std::span<const double> times,
                                                             double maxGap);
/// The shortest step that counts as a gap: kMinGapSeconds (0.5 s), or 3 median steps if longer
/// (a slow camera's frames are not gaps).
inline constexpr double kMinGapSeconds = 0.5;
double defaultMaxGap(std::span<const double> times);

/// A design of timed inputs: one motion per piece, each with its TimeMap through its keys' (or
/// data's) times. Only Method::kFit is split at gaps (a trajectory filter of a capture); the other
/// methods pass through key positions whatever lies between them: one piece.
template <ControlPoint P>
struct TimedDesign {
  std::vector<MotionT<P>> pieces;
  std::vector<std::pair<std::size_t, std::size_t>> ranges;  ///< the inputs of each piece
  DesignInfo info;  ///< the first piece's, with keys/controls summed, the worst fit error, all notes
  double max_gap = 0.0;  ///< the gap length used (fit)
  double start() const { return pieces.empty() ? 0.0 : pieces.front().time().start(); }
  double end() const { return pieces.empty() ? 0.0 : pieces.back().time().end(); }
  /// The piece whose time range holds t (nullptr in a gap).
  const MotionT<P>* at(double t) const {
    for (const auto& m : pieces)
      if (t >= m.time().start() && t <= m.time().end()) return &m;
    return nullptr;
  }
};

/// design<P> on inputs with times (seconds, finite, non-decreasing, one per point); maxGap <= 0:
/// defaultMaxGap(times). A piece too short for the degree gets a lower one (a note says so).
template <ControlPoint P>
TimedDesign<P> designTimed(std::span<const P> points, std::span<const double> times,
                           const MotionSpec& spec, double maxGap = 0.0) {
  if (times.size() != points.size())
    throw std::invalid_argument("timed design: one time per pose (" + std::to_string(points.size()) +
                                "), got " + std::to_string(times.size()));
  TimedDesign<P> out;
  if (spec.method == Method::kFit && points.size() > 1) {
    out.max_gap = maxGap > 0.0 ? maxGap : defaultMaxGap(times);
    out.ranges = splitAtGaps(times, out.max_gap);
  } else {
    out.ranges = {{0, points.size()}};
  }
  for (const auto& [a, b] : out.ranges) {
    MotionSpec ps = spec;
    if (out.ranges.size() > 1) {  // a short piece: a lower degree and fewer controls, noted
      ps.clamp_degree = true;
      const std::size_t n = b - a;
      if (ps.fit_controls > 0 && n >= 2) {
        const std::size_t p = std::min<std::size_t>(static_cast<std::size_t>(std::max(1, spec.degree)), n - 1);
        ps.fit_controls = std::min({ps.fit_controls, n, std::max<std::size_t>(2, maxFitControls(n, p))});
      }
    }
    auto m = design<P>(points.subspan(a, b - a), ps);
    m.setTimes(times.subspan(a, b - a));
    out.pieces.push_back(std::move(m));
  }
  out.info = out.pieces.front().info();
  out.info.keys = points.size();
  out.info.controls = 0;
  out.info.notes.clear();
  char buf[160];
  if (out.ranges.size() > 1) {
    std::snprintf(buf, sizeof buf, "fit split at %zu gaps longer than %.3g s into %zu pieces",
                  out.ranges.size() - 1, out.max_gap, out.ranges.size());
    out.info.notes.push_back(buf);
  }
  for (std::size_t i = 0; i < out.pieces.size(); ++i) {
    const auto& pi = out.pieces[i].info();
    out.info.controls += pi.controls;
    out.info.fit_max_error = std::max(out.info.fit_max_error, pi.fit_max_error);
    out.info.degree_clamped = out.info.degree_clamped || pi.degree_clamped;
    for (const auto& note : pi.notes) {
      if (out.ranges.size() > 1) {
        std::snprintf(buf, sizeof buf, "piece %zu (%.3f-%.3f s): ", i + 1,
                      out.pieces[i].time().start(), out.pieces[i].time().end());
        out.info.notes.push_back(buf + note);
      } else {
        out.info.notes.push_back(note);
      }
    }
  }
  return out;
}

/// Hand / limb poses.
Motion designMotion(std::span<const DualQuaternion> keys, const MotionSpec& spec);
/// Joint trajectories (3-D points; align_signs has no effect).
Trajectory designTrajectory(std::span<const Vec3> points, const MotionSpec& spec);

}  // namespace dqm::motion
