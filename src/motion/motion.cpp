#include "dqm/motion/motion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dqm::motion {

const char* toString(Method m) {
  switch (m) {
    case Method::kScrew: return "screw";
    case Method::kBezier: return "bezier";
    case Method::kBSpline: return "bspline";
    case Method::kInterpolate: return "interpolate";
    case Method::kFit: return "fit";
  }
  return "?";
}

Method parseMethod(const std::string& s) {
  if (s == "screw") return Method::kScrew;
  if (s == "bezier") return Method::kBezier;
  if (s == "bspline") return Method::kBSpline;
  if (s == "interpolate") return Method::kInterpolate;
  if (s == "fit") return Method::kFit;
  throw std::invalid_argument("unknown method '" + s +
                              "' (expected screw, bezier, bspline, interpolate or fit)");
}

void PointTraits<DualQuaternion>::validate(const DualQuaternion& q, std::size_t index) {
  if (!q.finite())
    throw std::invalid_argument("key position " + std::to_string(index) + " is not finite");
  if (q.real.norm2() <= kDegenerateNorm2)
    throw DegeneratePose("key position " + std::to_string(index) + ": degenerate pose (|Q| ~ 0)");
}

double PointTraits<DualQuaternion>::distance(const DualQuaternion& a, const DualQuaternion& b,
                                             double R) {
  if (!a.finite() || !b.finite() || a.real.norm2() <= kDegenerateNorm2 ||
      b.real.norm2() <= kDegenerateNorm2)
    return std::numeric_limits<double>::infinity();
  return poseDistance(a, b, R);  // math (3.4)-(3.7)
}

std::vector<double> PointTraits<DualQuaternion>::successiveDistances(
    std::span<const DualQuaternion> pts, double R) {
  std::vector<double> d(pts.empty() ? 0 : pts.size() - 1);
  if (pts.empty()) return d;
  auto bq = [&](const DualQuaternion& q, bool& ok) {
    ok = q.finite() && q.real.norm2() > kDegenerateNorm2;
    return ok ? biquaternion(q, R) : Biquaternion{};
  };
  bool okPrev = false, okNext = false;
  Biquaternion prev = bq(pts[0], okPrev);
  for (std::size_t k = 0; k < d.size(); ++k) {
    const Biquaternion next = bq(pts[k + 1], okNext);
    d[k] = okPrev && okNext ? poseDistance(prev, next) : std::numeric_limits<double>::infinity();
    prev = next;
    okPrev = okNext;
  }
  return d;
}

bool PointTraits<DualQuaternion>::needsAlign(std::span<const DualQuaternion> keys) {
  for (std::size_t k = 1; k < keys.size(); ++k)
    if (dot(keys[k - 1].real, keys[k].real) < 0.0) return true;
  return false;
}

namespace detail {

std::size_t checkedDegree(int degree, std::size_t maxDegree, bool clamp, const char* what,
                          DesignInfo& info) {
  if (degree < 1)
    throw std::invalid_argument(std::string(what) + ": degree must be >= 1, got " +
                                std::to_string(degree));
  auto p = static_cast<std::size_t>(degree);
  if (p > maxDegree) {
    if (!clamp)
      throw std::invalid_argument(std::string(what) + " of degree " + std::to_string(p) +
                                  " needs at least " + std::to_string(p + 1) +
                                  " control positions, got " + std::to_string(maxDegree + 1));
    info.degree_clamped = true;
    info.notes.push_back("degree lowered from " + std::to_string(p) + " to " +
                         std::to_string(maxDegree));
    p = maxDegree;
  }
  info.degree = p;
  return p;
}

std::vector<double> grevilleAbscissae(std::span<const double> U, std::size_t count, std::size_t p) {
  std::vector<double> g(count);
  for (std::size_t i = 0; i < count; ++i) {  // ξ_i = (u_{i+1} + ... + u_{i+p}) / p
    double s = 0.0;
    for (std::size_t j = 1; j <= p; ++j) s += U[i + j];
    g[i] = s / static_cast<double>(p);
  }
  return g;
}

}  // namespace detail

Motion designMotion(std::span<const DualQuaternion> keys, const MotionSpec& spec) {
  return design<DualQuaternion>(keys, spec);
}

Trajectory designTrajectory(std::span<const Vec3> points, const MotionSpec& spec) {
  return design<Vec3>(points, spec);
}

TimeMap TimeMap::through(std::span<const double> u, std::span<const double> t) {
  if (u.size() != t.size())
    throw std::invalid_argument("time map: " + std::to_string(u.size()) + " parameters but " +
                                std::to_string(t.size()) + " times");
  TimeMap m;
  for (std::size_t k = 0; k < u.size(); ++k) {
    if (!std::isfinite(u[k]) || !std::isfinite(t[k]))
      throw std::invalid_argument("time map: parameter or time " + std::to_string(k) + " is not finite");
    if (!m.u_.empty() && !(u[k] > m.u_.back() && t[k] > m.t_.back())) continue;
    m.u_.push_back(u[k]);
    m.t_.push_back(t[k]);
  }
  return m;
}

namespace {
// piecewise-linear interpolation through strictly increasing x (clamped outside)
double piecewiseLinear(const std::vector<double>& x, const std::vector<double>& y, double v) {
  if (x.empty()) return v;
  if (!(v > x.front())) return y.front();
  if (!(v < x.back())) return y.back();
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), v) - x.begin());
  const double s = (v - x[k - 1]) / (x[k] - x[k - 1]);
  return (1.0 - s) * y[k - 1] + s * y[k];
}
}  // namespace

double TimeMap::t(double u) const { return piecewiseLinear(u_, t_, u); }
double TimeMap::u(double t) const { return piecewiseLinear(t_, u_, t); }

std::vector<std::pair<std::size_t, std::size_t>> splitAtGaps(std::span<const double> times,
                                                             double maxGap) {
  if (!(maxGap > 0.0)) throw std::invalid_argument("gap length must be > 0");
  std::vector<std::pair<std::size_t, std::size_t>> out;
  std::size_t first = 0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (!std::isfinite(times[k]))
      throw std::invalid_argument("time " + std::to_string(k) + " is not finite");
    if (k > 0 && times[k] < times[k - 1])
      throw std::invalid_argument("times decrease at pose " + std::to_string(k));
    if (k > 0 && times[k] - times[k - 1] > maxGap) {
      out.emplace_back(first, k);
      first = k;
    }
  }
  if (first < times.size()) out.emplace_back(first, times.size());
  return out;
}

double defaultMaxGap(std::span<const double> times) {
  std::vector<double> steps;
  for (std::size_t k = 1; k < times.size(); ++k)
    if (times[k] > times[k - 1]) steps.push_back(times[k] - times[k - 1]);
  if (steps.empty()) return kMinGapSeconds;
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  return std::max(kMinGapSeconds, 3.0 * steps[steps.size() / 2]);
}

}  // namespace dqm::motion
