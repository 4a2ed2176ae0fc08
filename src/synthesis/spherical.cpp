// Spherical four-bar synthesis from key rotations (docs/synthesis.md §9-11; McCarthy & Soh,
// "Geometric Design of Linkages", 2nd ed. 2011, ch. 8; the pencil of G-manifolds of Ge, Purwar,
// Zhao, Deshpande, ASME JCISE 17(3) 031011, 2017, carried over to the rotations).
#include "dqm/synthesis/spherical.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "dqm/geometry/dual_quaternion.hpp"  // isRotation

namespace dqm::synthesis {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2 * std::numbers::pi;

double wrap2pi(double a) {
  a = std::fmod(a, kTwoPi);
  return a < 0 ? a + kTwoPi : a;
}

/// The angle between two unit-ish vectors, accurate near 0 and pi (atan2 of |a x b| and a . b).
double angleBetween(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

/// The rotation angle from A to B: |A - B|_F = 2 sqrt(2) sin(theta / 2) (tr(A^T B) = 1 + 2 cos).
double rotationAngle(const Mat3& A, const Mat3& B) {
  return 2 * std::asin(std::min(1.0, (A - B).norm() / (2 * std::sqrt(2.0))));
}

/// A fixed unit vector perpendicular to unit n (the coordinate axis least aligned with n).
Vec3 perpendicular(const Vec3& n) {
  Vec3 e = Vec3::Zero();
  Eigen::Index i = 0;
  n.cwiseAbs().minCoeff(&i);
  e(i) = 1;
  return n.cross(e).normalized();
}

/// The canonical one of the equal dyads (u, v, a), (-u, -v, a), (-u, v, pi - a), (u, -v, pi - a):
/// arc <= pi / 2, then u's largest component positive.
SphericalDyad canonical(SphericalDyad d) {
  if (d.arc > kPi / 2) {
    d.fixed_axis = -d.fixed_axis;
    d.arc = kPi - d.arc;
  }
  Eigen::Index i = 0;
  d.fixed_axis.cwiseAbs().maxCoeff(&i);
  if (d.fixed_axis(i) < 0) {
    d.fixed_axis = -d.fixed_axis;
    d.moving_axis = -d.moving_axis;
  }
  return d;
}

/// Solutions (u, v), unit, of u^T W_k v = 0 for every k (the rank-one conditions on the pencil,
/// docs §9): a grid over the hemisphere of u for the local minima of the least singular value of
/// N(u) (rows u^T W_k), each polished by Newton's method on (u^T W_k v, |u|^2 - 1, |v|^2 - 1).
std::vector<std::pair<Vec3, Vec3>> rankOnePoints(const std::vector<Mat3>& W) {
  const std::size_t m = W.size();
  // sigma_min(N(u)) = sqrt of the least eigenvalue of N^T N = sum_k (W_k^T u)(W_k^T u)^T (3 x 3)
  auto leastSingular = [&](const Vec3& u, Vec3* v) {
    Mat3 G = Mat3::Zero();
    for (const Mat3& w : W) {
      const Vec3 r = w.transpose() * u;
      G += r * r.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Mat3> es(G,
                                           v ? Eigen::ComputeEigenvectors : Eigen::EigenvaluesOnly);
    if (v) *v = es.eigenvectors().col(0);
    return std::sqrt(std::max(0.0, es.eigenvalues()(0)));
  };
  // latitude-longitude grid of the upper hemisphere (u and -u are one axis), a little past the
  // equator so a root there has neighbours on both sides
  const int rings = 48, sectors = 96;
  const double dTh = (kPi / 2) / rings;
  const int nth = rings + 3;
  std::vector<double> f(std::size_t(nth * sectors));
  auto dir = [&](int i, int j) {
    const double th = i * dTh, ph = kTwoPi * j / sectors;
    return Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
  };
  for (int i = 0; i < nth; ++i)
    for (int j = 0; j < sectors; ++j)
      f[std::size_t(i * sectors + j)] = leastSingular(dir(i, j), nullptr);
  std::vector<Vec3> starts;
  for (int i = 0; i < nth; ++i)
    for (int j = 0; j < sectors; ++j) {
      const double v = f[std::size_t(i * sectors + j)];
      bool isMin = true;
      for (int di = -1; di <= 1 && isMin; ++di)
        for (int dj = -1; dj <= 1 && isMin; ++dj) {
          if (!di && !dj) continue;
          const int ii = i + di;
          if (ii < 0 || ii >= nth) continue;
          const int jj = (j + dj + sectors) % sectors;
          if (f[std::size_t(ii * sectors + jj)] < v) isMin = false;
        }
      if (isMin) starts.push_back(dir(i, j));
    }
  std::vector<std::pair<Vec3, Vec3>> out;
  for (Vec3 u : starts) {
    Vec3 v;
    leastSingular(u, &v);
    bool ok = false;
    for (int it = 0; it < 40; ++it) {
      Eigen::Matrix<double, Eigen::Dynamic, 1> F(Eigen::Index(m + 2));
      Eigen::MatrixXd J = Eigen::MatrixXd::Zero(Eigen::Index(m + 2), 6);
      for (std::size_t k = 0; k < m; ++k) {
        const Eigen::Index r = Eigen::Index(k);
        F(r) = u.dot(W[k] * v);
        J.block<1, 3>(r, 0) = (W[k] * v).transpose();
        J.block<1, 3>(r, 3) = (W[k].transpose() * u).transpose();
      }
      F(Eigen::Index(m)) = (u.squaredNorm() - 1) / 2;
      F(Eigen::Index(m + 1)) = (v.squaredNorm() - 1) / 2;
      J.block<1, 3>(Eigen::Index(m), 0) = u.transpose();
      J.block<1, 3>(Eigen::Index(m + 1), 3) = v.transpose();
      // m + 2 = 6 equations in 6 unknowns for 5 keys' pencil (m = 4); least squares otherwise
      const Eigen::VectorXd step = J.colPivHouseholderQr().solve(F);
      if (!step.allFinite()) break;
      u -= step.head<3>();
      v -= step.tail<3>();
      if (step.norm() <= 1e-15) {
        ok = true;
        break;
      }
      if (u.norm() > 1e3 || v.norm() > 1e3) break;
    }
    u.normalize();
    v.normalize();
    double worst = 0;
    for (std::size_t k = 0; k < m; ++k) worst = std::max(worst, std::abs(u.dot(W[k] * v)));
    if (!(worst <= 1e-10) && !ok) continue;
    if (!(worst <= 1e-9)) continue;
    bool dup = false;
    for (const auto& [a, b] : out) dup = dup || std::min((a - u).norm(), (a + u).norm()) < 1e-7;
    if (!dup) out.emplace_back(u, v);
  }
  return out;
}

}  // namespace

SphericalCoefficients sphericalBasis(const Mat3& R) {
  // docs eqn S11: u . (R v) = sum_ij u_i R_ij v_j, so b = (vec_rowmajor(R), 1)
  SphericalCoefficients b{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) b[std::size_t(3 * i + j)] = R(i, j);
  b[9] = 1;
  return b;
}

SphericalCoefficients sphericalDyadCoefficients(const SphericalDyad& d) {
  // docs eqn S11: p = (vec_rowmajor(u v^T), -cos a)
  SphericalCoefficients p{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) p[std::size_t(3 * i + j)] = d.fixed_axis(i) * d.moving_axis(j);
  p[9] = -std::cos(d.arc);
  return p;
}

double sphericalConstraintError(const SphericalDyad& d, const Mat3& R) {
  return angleBetween(d.fixed_axis, R * d.moving_axis) - d.arc;
}

std::vector<SphericalDyad> synthesizeSphericalDyads(std::span<const Mat3> keys) {
  if (keys.size() < 5)
    throw std::invalid_argument(
        "spherical four-bar synthesis needs at least 5 key positions, got " +
        std::to_string(keys.size()));
  for (std::size_t i = 0; i < keys.size(); ++i)
    if (!isRotation(keys[i], 1e-6))
      throw std::invalid_argument("key position " + std::to_string(i + 1) +
                                  " is not a finite rotation");
  bool allSame = true;
  for (std::size_t i = 1; i < keys.size(); ++i)
    allSame = allSame && rotationAngle(keys[i], keys[0]) <= 1e-9;
  if (allSame)
    throw std::invalid_argument(
        "the key positions all have one rotation (pure translations): a spherical four-bar moves "
        "only the rotations");
  for (std::size_t i = 0; i < keys.size(); ++i)
    for (std::size_t j = i + 1; j < keys.size(); ++j)
      if (rotationAngle(keys[i], keys[j]) <= 1e-9)
        throw std::invalid_argument("key positions " + std::to_string(i + 1) + " and " +
                                    std::to_string(j + 1) + " have the same rotation");
  // the linear system: one row b(R_i) per key (eqn S11)
  const Eigen::Index n = Eigen::Index(keys.size());
  Eigen::MatrixXd A(n, 10);
  for (Eigen::Index i = 0; i < n; ++i) {
    const SphericalCoefficients b = sphericalBasis(keys[std::size_t(i)]);
    for (int j = 0; j < 10; ++j) A(i, j) = b[std::size_t(j)];
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const double sigmaMax = svd.singularValues()(0);
  // the pencil: the five least right singular vectors (the null space for 5 keys)
  const Eigen::Matrix<double, 10, 5> V = svd.matrixV().rightCols<5>();
  const Eigen::Matrix<double, 9, 5> V9 = V.topRows<9>();
  // its 3 x 3 parts span S; u v^T in S  <=>  u^T W_k v = 0 for a basis W_k of S's orthogonal
  // complement in the 3 x 3 matrices (Frobenius product; docs §9)
  Eigen::JacobiSVD<Eigen::MatrixXd> s9(V9, Eigen::ComputeFullU);
  Eigen::Index rank = 0;
  for (Eigen::Index k = 0; k < s9.singularValues().size(); ++k)
    if (s9.singularValues()(k) > 1e-10 * s9.singularValues()(0)) ++rank;
  std::vector<Mat3> W;
  for (Eigen::Index k = rank; k < 9; ++k) {
    Mat3 w;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) w(i, j) = s9.matrixU()(3 * i + j, k);
    W.push_back(w);
  }
  std::vector<SphericalDyad> out;
  if (W.empty()) return out;
  for (const auto& [u, v] : rankOnePoints(W)) {
    // the arc: for these axes the least-squares cos a is the mean of u . (R_i v) (exact for 5)
    double c = 0;
    for (const Mat3& R : keys) c += u.dot(R * v);
    c /= double(keys.size());
    SphericalDyad d;
    d.fixed_axis = u;
    d.moving_axis = v;
    d.arc = std::acos(std::clamp(c, -1.0, 1.0));
    if (std::abs(c) > 1 + 1e-9) continue;
    if (!(std::sin(d.arc) > 1e-6)) continue;  // arc 0 or pi: the two axes coincide, no link
    const SphericalCoefficients p = sphericalDyadCoefficients(d);
    Eigen::Matrix<double, 10, 1> pv;
    for (int j = 0; j < 10; ++j) pv(j) = p[std::size_t(j)];
    d.algebraic_residual = (A * pv).norm() / pv.norm() / sigmaMax;
    out.push_back(canonical(d));
  }
  return out;
}

// ---- position analysis (docs eqns S12, S13) --------------------------------------------------

namespace {

struct CrankFrame {
  Vec3 e1, e2;  ///< orthonormal, perpendicular to the fixed axis u1
  Vec3 g1, g2;  ///< orthonormal, perpendicular to the moving axis v1
};

CrankFrame crankFrame(const SphericalDyad& D) {
  CrankFrame c;
  c.e1 = perpendicular(D.fixed_axis);
  c.e2 = D.fixed_axis.cross(c.e1);
  c.g1 = perpendicular(D.moving_axis);
  c.g2 = D.moving_axis.cross(c.g1);
  return c;
}

const SphericalDyad& drv(const SphericalFourBar& fb, int driver) {
  return driver == 0 ? fb.a : fb.b;
}
const SphericalDyad& oth(const SphericalFourBar& fb, int driver) {
  return driver == 0 ? fb.b : fb.a;
}

}  // namespace

double sphericalDriverAngle(const SphericalFourBar& fb, int driver, const Mat3& R) {
  const SphericalDyad& D = drv(fb, driver);
  const CrankFrame c = crankFrame(D);
  const Vec3 w = R * D.moving_axis;  // eqn S12 read backwards
  return wrap2pi(std::atan2(w.dot(c.e2), w.dot(c.e1)));
}

std::optional<Mat3> sphericalCouplerRotation(const SphericalFourBar& fb, int driver, double t,
                                             int sigma) {
  const SphericalDyad& D = drv(fb, driver);
  const SphericalDyad& O = oth(fb, driver);
  const CrankFrame c = crankFrame(D);
  // eqn S12: the driver's moving axis on its cone, w1 = cos a1 u1 + sin a1 (cos t e1 + sin t e2),
  // and R0 taking (v1, g1, g2) to (w1, h, w1 x h), h = -sin t e1 + cos t e2 (smooth in t)
  const double ca = std::cos(D.arc), sa = std::sin(D.arc);
  const Vec3 w1 = ca * D.fixed_axis + sa * (std::cos(t) * c.e1 + std::sin(t) * c.e2);
  const Vec3 h = -std::sin(t) * c.e1 + std::cos(t) * c.e2;
  Mat3 Fw, Fm;
  Fw << w1, h, w1.cross(h);
  Fm << D.moving_axis, c.g1, c.g2;
  const Mat3 R0 = Fw * Fm.transpose();
  // eqn S13: R = R0 Rot(v1, phi); u2 . R v2 = cos a2 with Rodrigues' Rot(v1, phi) v2 =
  // (v1.v2) v1 + cos phi (v2 - (v1.v2) v1) + sin phi (v1 x v2): A0 + B cos phi + C sin phi
  const Vec3& v1 = D.moving_axis;
  const Vec3& v2 = O.moving_axis;
  const Vec3 z = R0.transpose() * O.fixed_axis;
  const double k = v1.dot(v2);
  const double A0 = z.dot(v1) * k, B = z.dot(v2) - z.dot(v1) * k, C = z.dot(v1.cross(v2));
  const double K = std::hypot(B, C);
  if (!(K > 1e-12)) return std::nullopt;
  const double cc = (std::cos(O.arc) - A0) / K;
  if (!std::isfinite(cc) || std::abs(cc) > 1 + 1e-12) return std::nullopt;
  const double phi = std::atan2(C, B) + sigma * std::acos(std::clamp(cc, -1.0, 1.0));
  return Mat3(R0 * Eigen::AngleAxisd(phi, v1).toRotationMatrix());
}

namespace {

struct Interval {
  double lo = 0, hi = 0;  ///< hi may exceed 2 pi
  bool full = false;
};

int intervalOf(const std::vector<Interval>& iv, double t, double tol) {
  for (std::size_t k = 0; k < iv.size(); ++k) {
    if (iv[k].full) return int(k);
    double x = wrap2pi(t);
    if (x < iv[k].lo - tol) x += kTwoPi;
    if (x >= iv[k].lo - tol && x <= iv[k].hi + tol) return int(k);
  }
  return -1;
}

SphericalEvaluation evaluateWith(const SphericalFourBar& fb, int driver, std::span<const Mat3> keys,
                                 const SphericalRankOptions& opt) {
  SphericalEvaluation e;
  e.linkage = fb;
  e.driver = driver;
  const SphericalDyad& D = drv(fb, driver);
  const SphericalDyad& O = oth(fb, driver);
  // the crank's circle, sampled: runs of samples where it assembles (docs §5, as planar)
  const std::size_t N = std::max<std::size_t>(opt.samples, 64);
  auto sampleT = [&](std::size_t i) { return kTwoPi * double(i) / double(N); };
  std::vector<char> ok(N);
  for (std::size_t i = 0; i < N; ++i)
    ok[i] = sphericalCouplerRotation(fb, driver, sampleT(i), 1).has_value();
  std::vector<Interval> iv;
  if (std::all_of(ok.begin(), ok.end(), [](char c) { return c != 0; })) {
    iv.push_back({0, kTwoPi, true});
  } else {
    std::size_t start = 0;
    while (start < N && ok[start]) ++start;
    for (std::size_t c = 0; c < N; ++c) {
      const std::size_t i = (start + c) % N;
      if (!ok[i]) continue;
      if (c == 0 || !ok[(start + c - 1) % N]) iv.push_back({sampleT(i), sampleT(i), false});
      double t = sampleT(i);
      if (t < iv.back().lo) t += kTwoPi;
      iv.back().hi = t;
    }
  }
  const double tolT = kTwoPi / double(N) * 1.01;
  auto err = [&](double t, int sigma, const Mat3& key) {
    const auto R = sphericalCouplerRotation(fb, driver, t, sigma);
    return R ? (*R - key).squaredNorm() : std::numeric_limits<double>::infinity();
  };
  const double window = 0.3;
  for (const Mat3& key : keys) {
    SphericalKeyFit best;
    double bestE = std::numeric_limits<double>::infinity();
    const double tk = sphericalDriverAngle(fb, driver, key);
    auto scan = [&](double a, double b, int m) {
      for (int sigma : {1, -1})
        for (int j = 0; j <= m; ++j) {
          const double t = a + (b - a) * j / m;
          const double v = err(t, sigma, key);
          if (v < bestE) bestE = v, best.t = t, best.sigma = sigma;
        }
    };
    scan(tk - window, tk + window, 120);
    if (!std::isfinite(bestE)) scan(0, kTwoPi, int(N));
    if (!std::isfinite(bestE)) {
      e.unreachable = true;
      e.keys.push_back(best);
      continue;
    }
    // golden-section refinement about the best grid point
    const double hstep = 2 * window / 120;
    double a = best.t - hstep, b = best.t + hstep;
    const double g = (std::sqrt(5.0) - 1) / 2;
    for (int it = 0; it < 60; ++it) {
      const double c = b - g * (b - a), d = a + g * (b - a);
      if (err(c, best.sigma, key) < err(d, best.sigma, key))
        b = d;
      else
        a = c;
    }
    const double tm = (a + b) / 2;
    if (err(tm, best.sigma, key) < bestE) best.t = tm;
    best.rotation = *sphericalCouplerRotation(fb, driver, best.t, best.sigma);
    best.residual = rotationAngle(best.rotation, key);
    const int k = intervalOf(iv, best.t, tolT);
    const bool split = k >= 0 && iv[std::size_t(k)].full;
    best.circuit = k < 0 ? -1 : 2 * k + (split && best.sigma < 0 ? 1 : 0);
    e.keys.push_back(best);
  }
  for (const auto& k : e.keys) e.max_residual = std::max(e.max_residual, k.residual);
  if (e.unreachable) e.max_residual = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < e.keys.size(); ++i) {
    if (e.keys[i].circuit != e.keys[0].circuit) e.circuit = true;
    if (e.keys[i].circuit == e.keys[i - 1].circuit && e.keys[i].sigma != e.keys[i - 1].sigma)
      e.branch = true;
  }
  // order (as planar, docs §6): once round either way for a full circle, else monotone
  const int k0 = e.keys.empty() ? -1 : intervalOf(iv, e.keys[0].t, tolT);
  const bool full = k0 >= 0 && iv[std::size_t(k0)].full;
  e.driver_full_range = !iv.empty() && iv[0].full;
  e.circuit_full = full;
  if (k0 >= 0) e.circuit_range = {iv[std::size_t(k0)].lo, iv[std::size_t(k0)].hi};
  std::vector<double> u;
  const double tolU = 1e-9;
  if (full) {
    bool okDir[2] = {true, true};
    for (int s = 0; s < 2; ++s) {
      const double dir = s == 0 ? 1 : -1;
      double prev = 0;
      for (const auto& k : e.keys) {
        const double dlt = wrap2pi(dir * (k.t - e.keys[0].t));
        const double v = dlt > kTwoPi - 1e-9 ? 0 : dlt;
        if (v < prev - tolU) okDir[s] = false;
        prev = v;
      }
    }
    e.order = !okDir[0] && !okDir[1];
    e.direction = okDir[0] ? 1 : okDir[1] ? -1 : 1;
  } else {
    for (const auto& k : e.keys) {
      double x = wrap2pi(k.t);
      if (k0 >= 0 && x < iv[std::size_t(k0)].lo - tolT) x += kTwoPi;
      u.push_back(x);
    }
    bool inc = true, dec = true;
    for (std::size_t i = 1; i < u.size(); ++i) {
      inc = inc && u[i] >= u[i - 1] - tolU;
      dec = dec && u[i] <= u[i - 1] + tolU;
    }
    e.order = !inc && !dec;
    e.direction = (u.size() > 1 && u.back() < u.front()) ? -1 : 1;
  }
  // transmission angle (docs §10): at the follower's moving axis w2 the angle between the
  // great-circle arcs toward the coupler's other axis w1 and toward the follower's fixed axis u2
  if (!e.keys.empty() && !e.unreachable) {
    double t0 = e.keys.front().t, t1;
    if (full) {
      t1 = t0 + e.direction * wrap2pi(e.direction * (e.keys.back().t - t0));
    } else {
      t0 = u.front();
      t1 = u.back();
    }
    double mn = 180, mx = 0;
    const int M = 400;
    for (int j = 0; j <= M; ++j) {
      const double t = t0 + (t1 - t0) * j / M;
      const auto R = sphericalCouplerRotation(fb, driver, t, e.keys.front().sigma);
      if (!R) continue;
      const Vec3 w1 = *R * D.moving_axis, w2 = *R * O.moving_axis;
      const Vec3 tc = w1 - w1.dot(w2) * w2, tf = O.fixed_axis - O.fixed_axis.dot(w2) * w2;
      if (tc.norm() <= 1e-12 || tf.norm() <= 1e-12) continue;
      const double mu = angleBetween(tc, tf) * 180 / kPi;
      mn = std::min(mn, mu);
      mx = std::max(mx, mu);
    }
    if (mx >= mn) {
      e.transmission_min = mn;
      e.transmission_max = mx;
      e.transmission = mn < opt.min_transmission_deg || mx > 180 - opt.min_transmission_deg;
    }
  }
  // the links are arcs: ground angle(u1, u2), driver a1, coupler angle(v1, v2), follower a2
  e.arcs = {angleBetween(D.fixed_axis, O.fixed_axis), D.arc,
            angleBetween(D.moving_axis, O.moving_axis), O.arc};
  {
    const auto [mn, mx] = std::minmax_element(e.arcs.begin(), e.arcs.end());
    e.link_ratio = *mn > 1e-12 ? *mx / *mn : std::numeric_limits<double>::infinity();
    e.link_ratio_defect = e.link_ratio > opt.max_link_ratio;
  }
  // Grashof on the arcs: s + l <= p + q (H.-C. Chiang, "Kinematics of Spherical Mechanisms",
  // Cambridge 1988, ch. 4; as Norton §2.13 for the planar one), the type by the shortest link;
  // whether the crank turns fully is the position analysis's own finding (driver_full_range)
  {
    std::array<double, 4> L = e.arcs;
    std::sort(L.begin(), L.end());
    const double sl = L[0] + L[3], pq = L[1] + L[2];
    if (std::abs(sl - pq) <= 1e-9 * pq) {
      e.grashof = "change-point";
      e.grashof_condition = true;
    } else if (sl < pq) {
      e.grashof_condition = true;
      e.grashof = L[0] == e.arcs[0]   ? "double-crank"
                  : L[0] == e.arcs[1] ? "crank-rocker"
                  : L[0] == e.arcs[2] ? "double-rocker"
                                      : "rocker-crank";
    } else {
      e.grashof_condition = false;
      e.grashof = "non-Grashof (triple rocker)";
    }
  }
  e.recommended = !e.anyDefect();
  return e;
}

bool better(const SphericalEvaluation& x, const SphericalEvaluation& y) {
  if (x.recommended != y.recommended) return x.recommended;
  if (x.unreachable != y.unreachable) return !x.unreachable;
  return x.max_residual < y.max_residual;
}

}  // namespace

SphericalEvaluation evaluateSpherical(const SphericalFourBar& fb, std::span<const Mat3> keys,
                                      const SphericalRankOptions& opt) {
  // either dyad may drive (both are RR): the better kept, as planar
  SphericalEvaluation a = evaluateWith(fb, 0, keys, opt);
  SphericalEvaluation b = evaluateWith(fb, 1, keys, opt);
  return better(b, a) ? b : a;
}

TranslationFit translationFit(std::span<const Mat3> rotations, std::span<const Vec3> translations) {
  // eqn S14: R_i q + d_i = c for every key, least squares in (q, c): [R_i  -I] (q; c) = -d_i
  TranslationFit f;
  const std::size_t n = std::min(rotations.size(), translations.size());
  if (n == 0) return f;
  Eigen::MatrixXd M(Eigen::Index(3 * n), 6);
  Eigen::VectorXd rhs(Eigen::Index(3 * n));
  Vec3 mean = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Index r = Eigen::Index(3 * i);
    M.block<3, 3>(r, 0) = rotations[i];
    M.block<3, 3>(r, 3) = -Mat3::Identity();
    rhs.segment<3>(r) = -translations[i];
    mean += translations[i];
  }
  mean /= double(n);
  // the solution is a line when every key shares one rotation axis (slide along it): the
  // minimum-norm one (complete orthogonal decomposition)
  const Eigen::VectorXd x = M.completeOrthogonalDecomposition().solve(rhs);
  f.moving_centre = x.head<3>();
  f.centre = x.tail<3>();
  double s2 = 0, sp = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = (rotations[i] * f.moving_centre + translations[i] - f.centre).norm();
    f.residuals.push_back(r);
    s2 += r * r;
    f.max = std::max(f.max, r);
    sp += (translations[i] - mean).squaredNorm();
  }
  f.rms = std::sqrt(s2 / double(n));
  f.spread = std::sqrt(sp / double(n));
  return f;
}

SphericalSynthesisResult synthesizeSpherical(std::span<const Mat3> keys,
                                             const SphericalRankOptions& opt) {
  SphericalSynthesisResult r;
  r.dyads = synthesizeSphericalDyads(keys);
  for (std::size_t i = 0; i < r.dyads.size(); ++i)
    for (std::size_t j = i + 1; j < r.dyads.size(); ++j) {
      SphericalEvaluation e = evaluateSpherical({r.dyads[i], r.dyads[j]}, keys, opt);
      bool excluded = false;
      if (opt.max_arc)
        for (double a : e.arcs) excluded = excluded || a > *opt.max_arc;
      if (excluded) {
        ++r.excluded;
        continue;
      }
      r.candidates.push_back(std::move(e));
    }
  std::stable_sort(r.candidates.begin(), r.candidates.end(), better);
  return r;
}

std::vector<std::pair<double, Mat3>> sphericalCouplerMotion(const SphericalEvaluation& e,
                                                            std::size_t n) {
  std::vector<std::pair<double, Mat3>> out;
  if (e.keys.empty() || n < 2 || e.unreachable) return out;
  const int sigma = e.keys.front().sigma;
  if (e.circuit_full) {
    const double t0 = e.keys.front().t;
    for (std::size_t j = 0; j < n; ++j) {
      const double t = t0 + e.direction * kTwoPi * double(j) / double(n - 1);
      if (auto R = sphericalCouplerRotation(e.linkage, e.driver, t, sigma)) out.emplace_back(t, *R);
    }
    return out;
  }
  // an interval: out on key 1's branch, back on the other (the circuit's closed loop)
  const auto [lo, hi] = e.circuit_range;
  const std::size_t half = n / 2;
  for (std::size_t j = 0; j < half; ++j) {
    const double t = lo + (hi - lo) * double(j) / double(std::max<std::size_t>(half - 1, 1));
    if (auto R = sphericalCouplerRotation(e.linkage, e.driver, t, sigma)) out.emplace_back(t, *R);
  }
  for (std::size_t j = 0; j < n - half; ++j) {
    const double t = hi - (hi - lo) * double(j) / double(std::max<std::size_t>(n - half - 1, 1));
    if (auto R = sphericalCouplerRotation(e.linkage, e.driver, t, -sigma)) out.emplace_back(t, *R);
  }
  return out;
}

}  // namespace dqm::synthesis
