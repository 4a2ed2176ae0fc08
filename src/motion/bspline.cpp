#include "dqm/motion/bspline.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dqm::motion {

const char* toString(Parametrization p) {
  switch (p) {
    case Parametrization::kUniform: return "uniform";
    case Parametrization::kChord: return "chord";
    case Parametrization::kCentripetal: return "centripetal";
  }
  return "?";
}

Parametrization parseParametrization(const std::string& s) {
  if (s == "uniform") return Parametrization::kUniform;
  if (s == "chord") return Parametrization::kChord;
  if (s == "centripetal") return Parametrization::kCentripetal;
  throw std::invalid_argument("unknown parametrisation '" + s +
                              "' (expected uniform, chord or centripetal)");
}

std::vector<double> clampedUniformKnots(std::size_t count, std::size_t p) {
  if (count < p + 1)
    throw std::invalid_argument("clampedUniformKnots: degree " + std::to_string(p) + " needs at least " +
                                std::to_string(p + 1) + " control points, got " +
                                std::to_string(count));
  std::vector<double> U(count + p + 1, 0.0);
  const std::size_t spans = count - p;  // math (2.20): n - p + 1 with n = count - 1
  for (std::size_t j = 1; j < spans; ++j)
    U[p + j] = static_cast<double>(j) / static_cast<double>(spans);
  for (std::size_t k = count; k < U.size(); ++k) U[k] = 1.0;
  return U;
}

std::size_t findSpan(std::size_t n, std::size_t p, double u, std::span<const double> U) {
  // NURBS Book A2.1 (binary search)
  if (u >= U[n + 1]) return n;
  if (u <= U[p]) {
    // first non-empty span at the start (clamped: span p)
    std::size_t i = p;
    while (i < n && U[i + 1] <= u) ++i;
    return i;
  }
  std::size_t low = p, high = n + 1;
  std::size_t mid = (low + high) / 2;
  while (u < U[mid] || u >= U[mid + 1]) {
    if (u < U[mid])
      high = mid;
    else
      low = mid;
    mid = (low + high) / 2;
  }
  return mid;
}

void basisFuns(std::size_t i, double u, std::size_t p, std::span<const double> U, double* N) {
  // NURBS Book A2.2
  constexpr std::size_t kStack = 32;
  double leftBuf[kStack], rightBuf[kStack];
  std::vector<double> heap;
  double* left = leftBuf;
  double* right = rightBuf;
  if (p + 1 > kStack) {
    heap.assign(2 * (p + 1), 0.0);
    left = heap.data();
    right = heap.data() + p + 1;
  }
  N[0] = 1.0;
  for (std::size_t j = 1; j <= p; ++j) {
    left[j] = u - U[i + 1 - j];
    right[j] = U[i + j] - u;
    double saved = 0.0;
    for (std::size_t r = 0; r < j; ++r) {
      const double temp = N[r] / (right[r + 1] + left[j - r]);
      N[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    N[j] = saved;
  }
}

void spanPowerBasis(std::size_t i, std::size_t p, std::span<const double> U, double* M) {
  // NURBS Book A2.2 on polynomials in t, u = U[i] + h t. left[j](t) = (U[i]-U[i+1-j]) + h t,
  // right[j](t) = (U[i+j]-U[i]) - h t; the A2.2 denominator right[r+1]+left[j-r] =
  // U[i+r+1]-U[i+1-j+r] is constant on the span.
  const std::size_t w = p + 1;
  const double h = U[i + 1] - U[i];
  std::fill(M, M + w * w, 0.0);
  M[0] = 1.0;  // N[0] = 1
  std::vector<double> saved(w), temp(w);
  for (std::size_t j = 1; j <= p; ++j) {
    std::fill(saved.begin(), saved.end(), 0.0);
    for (std::size_t r = 0; r < j; ++r) {
      double* Nr = M + r * w;
      const double denom = U[i + r + 1] - U[i + 1 - j + r];
      for (std::size_t k = 0; k < w; ++k) temp[k] = Nr[k] / denom;
      const double ra = U[i + r + 1] - U[i];      // right[r+1] = ra - h t
      const double la = U[i] - U[i + 1 - j + r];  // left[j-r]  = la + h t
      // N[r] = saved + right[r+1] * temp
      for (std::size_t k = w; k-- > 0;) Nr[k] = saved[k] + ra * temp[k] - (k ? h * temp[k - 1] : 0.0);
      // saved = left[j-r] * temp
      for (std::size_t k = w; k-- > 0;) saved[k] = la * temp[k] + (k ? h * temp[k - 1] : 0.0);
    }
    std::copy(saved.begin(), saved.end(), M + j * w);
  }
}

std::vector<double> uniformParameters(std::size_t count) {
  std::vector<double> u(count, 0.0);
  if (count < 2) return u;
  const double n = static_cast<double>(count - 1);
  for (std::size_t k = 0; k < count; ++k) u[k] = static_cast<double>(k) / n;  // math (2.19)
  u.back() = 1.0;
  return u;
}

std::vector<double> parametersFromDistances(std::span<const double> dist, Parametrization kind) {
  const std::size_t count = dist.size() + 1;
  if (kind == Parametrization::kUniform) return uniformParameters(count);
  std::vector<double> w(dist.size());
  double total = 0.0;
  for (std::size_t k = 0; k < dist.size(); ++k) {
    if (!std::isfinite(dist[k]) || dist[k] < 0.0)
      throw std::invalid_argument("parametrisation: distance " + std::to_string(k) +
                                  " is negative or not finite");
    // NURBS Book eqn 9.5 (chord) / eqn 9.6 (centripetal)
    w[k] = kind == Parametrization::kChord ? dist[k] : std::sqrt(dist[k]);
    total += w[k];
  }
  if (!(total > 0.0)) return uniformParameters(count);  // all points coincide
  std::vector<double> u(count, 0.0);
  double acc = 0.0;
  for (std::size_t k = 1; k < count; ++k) {
    acc += w[k - 1];
    u[k] = acc / total;
  }
  u.back() = 1.0;
  return u;
}

std::vector<double> averagedKnots(std::span<const double> params, std::size_t p) {
  const std::size_t count = params.size();
  if (count < p + 1) throw std::invalid_argument("averagedKnots: too few parameters for the degree");
  std::vector<double> U(count + p + 1, 0.0);
  const std::size_t n = count - 1;
  for (std::size_t j = 1; j + p <= n; ++j) {  // NURBS Book eqn 9.8
    double s = 0.0;
    for (std::size_t i = j; i < j + p; ++i) s += params[i];
    U[j + p] = s / static_cast<double>(p);
  }
  for (std::size_t k = count; k < U.size(); ++k) U[k] = 1.0;
  return U;
}

std::vector<double> fittingKnots(std::span<const double> params, std::size_t controls,
                                 std::size_t p) {
  const std::size_t m = params.size() - 1;
  const std::size_t h = controls - 1;
  if (controls < p + 1 || h > m)
    throw std::invalid_argument("fittingKnots: need degree+1 <= controls <= data count");
  std::vector<double> U(controls + p + 1, 0.0);
  const double d = static_cast<double>(m + 1) / static_cast<double>(h - p + 1);  // eqn 9.68
  for (std::size_t j = 1; j + p <= h; ++j) {                                       // eqn 9.69
    const double jd = static_cast<double>(j) * d;
    const auto i = static_cast<std::size_t>(jd);
    const double a = jd - static_cast<double>(i);
    U[p + j] = (1.0 - a) * params[i - 1] + a * params[std::min(i, m)];
  }
  for (std::size_t k = controls; k < U.size(); ++k) U[k] = 1.0;
  return U;
}

void validateClampedKnots(std::span<const double> U, std::size_t count, std::size_t p) {
  if (U.size() != count + p + 1)
    throw std::invalid_argument("knot vector: expected " + std::to_string(count + p + 1) +
                                " knots for " + std::to_string(count) + " control points of degree " +
                                std::to_string(p) + ", got " + std::to_string(U.size()));
  for (std::size_t k = 0; k < U.size(); ++k) {
    if (!std::isfinite(U[k])) throw std::invalid_argument("knot vector: knot " + std::to_string(k) + " not finite");
    if (k && U[k] < U[k - 1])
      throw std::invalid_argument("knot vector: knot " + std::to_string(k) + " decreases");
  }
  for (std::size_t k = 0; k <= p; ++k)
    if (U[k] != 0.0 || U[count + k] != 1.0)
      throw std::invalid_argument("knot vector: not clamped on [0,1]");
  if (count > p + 1 && (U[p + 1] <= 0.0 || U[count - 1] >= 1.0))
    throw std::invalid_argument("knot vector: an interior knot lies on the domain end");
  std::size_t run = 1;
  for (std::size_t k = p + 2; k < count; ++k) {
    run = (U[k] == U[k - 1]) ? run + 1 : 1;
    if (run > p) throw std::invalid_argument("knot vector: interior knot multiplicity above the degree");
  }
}

}  // namespace dqm::motion
