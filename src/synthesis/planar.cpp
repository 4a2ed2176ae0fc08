// Planar dyad synthesis in image space (docs/synthesis.md §1-4; Ge, Purwar, Zhao, Deshpande,
// ASME JCISE 17(3) 031011, 2017; Deshpande & Purwar, ASME JMR 9(6) 061005, 2017).
#include "dqm/synthesis/planar.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace dqm::synthesis {

namespace {

constexpr double kPi = std::numbers::pi;

double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

Vec2 rotate(double theta, const Vec2& p) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * p.x() - s * p.y(), s * p.x() + c * p.y()};
}

/// The unit normal (-u_y, u_x) of a line of direction u (docs/synthesis.md eqn S6).
Vec2 normalOf(const Vec2& u) {
  return {-u.y(), u.x()};
}

// ---- polynomials (ascending coefficients), for the resultant of two conics -------------------
using Poly = std::vector<double>;

Poly mul(const Poly& a, const Poly& b) {
  Poly r(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) r[i + j] += a[i] * b[j];
  return r;
}
Poly sub(const Poly& a, const Poly& b) {
  Poly r(std::max(a.size(), b.size()), 0.0);
  for (std::size_t i = 0; i < a.size(); ++i) r[i] += a[i];
  for (std::size_t i = 0; i < b.size(); ++i) r[i] -= b[i];
  return r;
}
Poly scale(double s, const Poly& a) {
  Poly r = a;
  for (double& x : r) x *= s;
  return r;
}

/// Real roots (and near-real ones, real part kept) by the companion matrix's eigenvalues.
std::vector<double> realRoots(Poly p) {
  double big = 0;
  for (double c : p) big = std::max(big, std::abs(c));
  if (!(big > 0)) return {};
  while (p.size() > 1 && std::abs(p.back()) <= 1e-12 * big) p.pop_back();
  const std::size_t n = p.size() - 1;
  if (n == 0) return {};
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(Eigen::Index(n), Eigen::Index(n));
  for (std::size_t i = 1; i < n; ++i) C(Eigen::Index(i), Eigen::Index(i - 1)) = 1.0;
  for (std::size_t i = 0; i < n; ++i) C(Eigen::Index(i), Eigen::Index(n - 1)) = -p[i] / p[n];
  Eigen::EigenSolver<Eigen::MatrixXd> es(C, false);
  std::vector<double> r;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
    const auto z = es.eigenvalues()[i];
    if (std::abs(z.imag()) <= 1e-6 * (1.0 + std::abs(z.real()))) r.push_back(z.real());
  }
  return r;
}

/// f(x, y) = mu^T N mu with mu = (x, y, 1).
double conicAt(const Eigen::Matrix3d& N, double x, double y) {
  const Eigen::Vector3d m(x, y, 1.0);
  return m.dot(N * m);
}

/// Points lambda of P^2 with lambda^T M1 lambda = lambda^T M2 lambda = 0 (at most 4): the real
/// roots of the resultant (Sylvester, in y) of the two conics in the chart mu3 = 1 after a fixed
/// generic rotation T (so no intersection lies at mu3 = 0), each polished by Newton's method.
std::vector<Eigen::Vector3d> intersectConics(Eigen::Matrix3d M1, Eigen::Matrix3d M2) {
  M1 /= std::max(M1.cwiseAbs().maxCoeff(), 1e-300);
  M2 /= std::max(M2.cwiseAbs().maxCoeff(), 1e-300);
  Eigen::Matrix3d T;
  {
    // a fixed rotation with no special direction (Rz(0.7) Ry(0.43) Rx(1.1))
    const double a = 0.7, b = 0.43, c = 1.1;
    Eigen::Matrix3d Rz, Ry, Rx;
    Rz << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
    Ry << std::cos(b), 0, std::sin(b), 0, 1, 0, -std::sin(b), 0, std::cos(b);
    Rx << 1, 0, 0, 0, std::cos(c), -std::sin(c), 0, std::sin(c), std::cos(c);
    T = Rz * Ry * Rx;
  }
  const Eigen::Matrix3d N1 = T.transpose() * M1 * T, N2 = T.transpose() * M2 * T;
  // f_k as a quadratic in y: A_k y^2 + B_k(x) y + C_k(x)
  auto A = [](const Eigen::Matrix3d& N) { return N(1, 1); };
  auto B = [](const Eigen::Matrix3d& N) { return Poly{2 * N(1, 2), 2 * N(0, 1)}; };
  auto C = [](const Eigen::Matrix3d& N) { return Poly{N(2, 2), 2 * N(0, 2), N(0, 0)}; };
  const double A1 = A(N1), A2 = A(N2);
  const Poly B1 = B(N1), B2 = B(N2), C1 = C(N1), C2 = C(N2);
  // Res_y = (A1 C2 - A2 C1)^2 - (A1 B2 - A2 B1)(B1 C2 - B2 C1)  (Sylvester resultant of two
  // quadratics; e.g. Cox, Little, O'Shea, "Ideals, Varieties, and Algorithms", §3.6)
  const Poly ac = sub(scale(A1, C2), scale(A2, C1));
  const Poly ab = sub(scale(A1, B2), scale(A2, B1));
  const Poly bc = sub(mul(B1, C2), mul(B2, C1));
  const Poly res = sub(mul(ac, ac), mul(ab, bc));
  std::vector<Eigen::Vector3d> out;
  for (double x : realRoots(res)) {
    // y: the linear combination A2 f1 - A1 f2 has no y^2 term; else the roots of f1
    std::vector<double> ys;
    auto eval = [](const Poly& p, double v) {
      double s = 0;
      for (std::size_t i = p.size(); i-- > 0;) s = s * v + p[i];
      return s;
    };
    const double lin = A2 * eval(B1, x) - A1 * eval(B2, x);
    if (std::abs(lin) > 1e-14) ys.push_back(-(A2 * eval(C1, x) - A1 * eval(C2, x)) / lin);
    for (const auto& [Ak, Bk, Ck] : {std::tuple{A1, B1, C1}, std::tuple{A2, B2, C2}}) {
      const double b = eval(Bk, x), c = eval(Ck, x);
      if (std::abs(Ak) > 1e-14) {
        const double disc = b * b - 4 * Ak * c;
        if (disc >= -1e-10 * (b * b + std::abs(4 * Ak * c))) {
          const double r = std::sqrt(std::max(0.0, disc));
          ys.push_back((-b + r) / (2 * Ak));
          ys.push_back((-b - r) / (2 * Ak));
        }
      } else if (std::abs(b) > 1e-14) {
        ys.push_back(-c / b);
      }
    }
    double bestErr = INFINITY, by = 0;
    for (double y : ys) {
      const double e = std::abs(conicAt(N1, x, y)) + std::abs(conicAt(N2, x, y));
      if (std::isfinite(e) && e < bestErr) bestErr = e, by = y;
    }
    if (!std::isfinite(bestErr)) continue;
    // Newton on (f1, f2) = 0 in (x, y); grad f = 2 (N mu)_{x,y}
    double px = x, py = by;
    for (int it = 0; it < 12; ++it) {
      const Eigen::Vector3d m(px, py, 1.0);
      const Eigen::Vector3d g1 = 2 * N1 * m, g2 = 2 * N2 * m;
      Eigen::Matrix2d J;
      J << g1(0), g1(1), g2(0), g2(1);
      const Eigen::Vector2d f(m.dot(N1 * m), m.dot(N2 * m));
      if (std::abs(J.determinant()) < 1e-300) break;
      const Eigen::Vector2d step = J.partialPivLu().solve(f);
      px -= step(0);
      py -= step(1);
      if (step.norm() <= 1e-15 * (1 + std::hypot(px, py))) break;
    }
    const Eigen::Vector3d mu(px, py, 1.0);
    const double tol = 1e-9 * mu.squaredNorm();
    if (!(std::abs(mu.dot(N1 * mu)) <= tol && std::abs(mu.dot(N2 * mu)) <= tol)) continue;
    const Eigen::Vector3d lam = (T * mu).normalized();
    bool dup = false;
    for (const auto& o : out) dup = dup || std::min((o - lam).norm(), (o + lam).norm()) < 1e-9;
    if (!dup) out.push_back(lam);
  }
  return out;
}

/// Symmetric 8x8 matrices of the two quadratic conditions (eqn S5): q(p) = p^T Q p.
std::array<Eigen::Matrix<double, 8, 8>, 2> conditionMatrices() {
  Eigen::Matrix<double, 8, 8> Q1 = Eigen::Matrix<double, 8, 8>::Zero(), Q2 = Q1;
  auto put = [](Eigen::Matrix<double, 8, 8>& Q, int i, int j, double v) {
    Q(i, j) += v / 2;
    Q(j, i) += v / 2;
  };
  put(Q1, 0, 5, 1);   //  p1 p6
  put(Q1, 2, 3, -1);  // -p3 p4
  put(Q1, 1, 4, 1);   //  p2 p5
  put(Q2, 0, 6, 2);   // 2 p1 p7
  put(Q2, 1, 3, 1);   //  p2 p4
  put(Q2, 2, 4, 1);   //  p3 p5
  return {Q1, Q2};
}

/// Key positions in a frame where their translations have centre 0 and RMS size 1 (the dyad
/// problem is equivariant under this similarity: docs/synthesis.md §4).
struct Normalization {
  Vec2 centre = Vec2::Zero();
  double size = 1;
};

Normalization normalizationOf(std::span<const PlanarPose> keys) {
  Normalization n;
  for (const auto& k : keys) n.centre += k.d;
  n.centre /= double(keys.size());
  double s2 = 0;
  for (const auto& k : keys) s2 += (k.d - n.centre).squaredNorm();
  n.size = std::sqrt(s2 / double(keys.size()));
  if (!(n.size > 1e-12)) n.size = 1;  // pure rotations about one point: any unit will do
  return n;
}

Dyad denormalize(Dyad d, const Normalization& n) {
  d.fixed_pivot = n.size * d.fixed_pivot + n.centre;
  d.moving_pivot = n.size * d.moving_pivot;
  d.length *= n.size;
  if (d.type == DyadType::kPR)
    d.line_point = n.size * d.line_point + n.centre;  // a line of W
  else if (d.type == DyadType::kRP)
    d.line_point = n.size * d.line_point;  // a line of M
  return d;
}

/// Dyad of coefficients p (normalized frame) for a line type, per eqns S6-S8.
std::optional<Dyad> lineDyad(Coefficients p, DyadType type) {
  Dyad d;
  d.type = type;
  if (type == DyadType::kPR) {
    // p = (0, 2nx, 2ny, 0, 0, 2 m x n, -m.n, -h)  (eqn S6)
    const double k = std::hypot(p[1], p[2]) / 2;
    if (!(k > 1e-12)) return std::nullopt;
    for (double& x : p) x /= k;
    const Vec2 n(p[1] / 2, p[2] / 2);
    const double mxn = p[5] / 2, mdn = -p[6], h = -p[7];
    d.moving_pivot = mdn * n + mxn * Vec2(n.y(), -n.x());
    d.line_point = h * n;
    d.line_direction = Vec2(n.y(), -n.x());
    return d;
  }
  if (type == DyadType::kRP) {
    // p = (0, 0, 0, -2nx, -2ny, 2 n x f, -n.f, -h)  (eqn S7)
    const double k = std::hypot(p[3], p[4]) / 2;
    if (!(k > 1e-12)) return std::nullopt;
    for (double& x : p) x /= k;
    const Vec2 n(-p[3] / 2, -p[4] / 2);
    const double nxf = p[5] / 2, ndf = -p[6], h = -p[7];
    d.fixed_pivot = ndf * n + nxf * Vec2(-n.y(), n.x());
    d.line_point = h * n;
    d.line_direction = Vec2(n.y(), -n.x());
    return d;
  }
  // PP: p = (0, 0, 0, 0, 0, 2 cos a, sin a, 0)  (eqn S8)
  if (!(std::hypot(p[5], p[6]) > 1e-12)) return std::nullopt;
  d.angle = std::atan2(p[6], p[5] / 2);
  return d;
}

}  // namespace

Vec2 PlanarPose::apply(const Vec2& p) const {
  return rotate(theta, p) + d;
}

std::optional<PlanarPose> planarPose(const DualQuaternion& q, double tol, std::string* why) {
  const double n = q.real.norm();
  if (!(n > std::sqrt(kDegenerateNorm2)) || !q.finite()) throw DegeneratePose("degenerate pose");
  const double tilt = std::hypot(q.real.x, q.real.y) / n;
  const Vec3 d = translation(q);
  std::ostringstream w;
  if (tilt > tol) {
    // the angle between the rotation axis and z
    const double axis = std::hypot(tilt, std::abs(q.real.z) / n);
    const double deg = std::atan2(tilt, std::abs(q.real.z) / n) * 180 / kPi;
    w << "rotation not about z (axis " << (axis > 0 ? deg : 0.0) << " deg from z)";
  }
  if (std::abs(d.z()) > tol * std::max(1.0, d.norm())) {
    if (!w.str().empty()) w << ", ";
    w << "z translation " << d.z();
  }
  if (!w.str().empty()) {
    if (why) *why = w.str();
    return std::nullopt;
  }
  return PlanarPose{2 * std::atan2(q.real.z, q.real.w), Vec2(d.x(), d.y())};
}

DualQuaternion toDualQuaternion(const PlanarPose& p) {
  return dualQuatFromRotationTranslation(
      Quaternion(0, 0, std::sin(p.theta / 2), std::cos(p.theta / 2)), Vec3(p.d.x(), p.d.y(), 0));
}

ImageSpacePoint imageSpace(const PlanarPose& p) {
  // docs/synthesis.md eqn S1 (McCarthy 1990 ch. 3, planar quaternions; the image space of Ge et al. 2017)
  const double s = std::sin(p.theta / 2), c = std::cos(p.theta / 2);
  return {(p.d.x() * s - p.d.y() * c) / 2, (p.d.x() * c + p.d.y() * s) / 2, s, c};
}

PlanarPose fromImageSpace(const ImageSpacePoint& z) {
  const double w = z[2] * z[2] + z[3] * z[3];
  if (!(w > kDegenerateNorm2)) throw DegeneratePose("degenerate planar quaternion (Z3 = Z4 = 0)");
  // d = 2 (Z1 Z3 + Z2 Z4, Z2 Z3 - Z1 Z4) / (Z3^2 + Z4^2)  (inverse of eqn S1)
  return {2 * std::atan2(z[2], z[3]),
          Vec2(2 * (z[0] * z[2] + z[1] * z[3]) / w, 2 * (z[1] * z[2] - z[0] * z[3]) / w)};
}

Coefficients constraintBasis(const ImageSpacePoint& z) {
  const double Z1 = z[0], Z2 = z[1], Z3 = z[2], Z4 = z[3];
  // eqn S3
  return {Z1 * Z1 + Z2 * Z2,    Z1 * Z3 + Z2 * Z4, Z2 * Z3 - Z1 * Z4, Z2 * Z4 - Z1 * Z3,
          -(Z2 * Z3 + Z1 * Z4), Z3 * Z4,           Z3 * Z3 - Z4 * Z4, Z3 * Z3 + Z4 * Z4};
}

std::array<double, 2> quadraticConditions(const Coefficients& p) {
  return {p[0] * p[5] - p[2] * p[3] + p[1] * p[4], 2 * p[0] * p[6] + p[1] * p[3] + p[2] * p[4]};
}

const char* toString(DyadType t) {
  switch (t) {
    case DyadType::kRR:
      return "RR";
    case DyadType::kPR:
      return "PR";
    case DyadType::kRP:
      return "RP";
    case DyadType::kPP:
      return "PP";
  }
  return "?";
}

DyadType parseDyadType(const std::string& s) {
  for (DyadType t : {DyadType::kRR, DyadType::kPR, DyadType::kRP, DyadType::kPP})
    if (s == toString(t)) return t;
  throw std::invalid_argument("unknown dyad type '" + s + "' (RR, PR, RP or PP)");
}

Coefficients dyadCoefficients(const Dyad& d) {
  switch (d.type) {
    case DyadType::kRR: {
      // eqn S4
      const Vec2 f = d.fixed_pivot, m = d.moving_pivot;
      return {1,
              -f.x(),
              -f.y(),
              m.x(),
              m.y(),
              -cross(m, f),
              m.dot(f) / 2,
              (m.squaredNorm() + f.squaredNorm() - d.length * d.length) / 4};
    }
    case DyadType::kPR: {
      // eqn S6
      const Vec2 n = normalOf(d.line_direction), m = d.moving_pivot;
      return {0, 2 * n.x(), 2 * n.y(), 0, 0, 2 * cross(m, n), -m.dot(n), -n.dot(d.line_point)};
    }
    case DyadType::kRP: {
      // eqn S7
      const Vec2 n = normalOf(d.line_direction), f = d.fixed_pivot;
      return {0, 0, 0, -2 * n.x(), -2 * n.y(), 2 * cross(n, f), -n.dot(f), -n.dot(d.line_point)};
    }
    case DyadType::kPP:
      // eqn S8
      return {0, 0, 0, 0, 0, 2 * std::cos(d.angle), std::sin(d.angle), 0};
  }
  return {};
}

double constraintError(const Dyad& d, const PlanarPose& pose) {
  switch (d.type) {
    case DyadType::kRR:
      return (pose.apply(d.moving_pivot) - d.fixed_pivot).norm() - d.length;
    case DyadType::kPR:
      return normalOf(d.line_direction).dot(pose.apply(d.moving_pivot) - d.line_point);
    case DyadType::kRP: {
      const Vec2 local = rotate(-pose.theta, d.fixed_pivot - pose.d);  // f in frame M
      return normalOf(d.line_direction).dot(local - d.line_point);
    }
    case DyadType::kPP:
      return std::sin(pose.theta - d.angle);
  }
  return 0;
}

std::vector<Dyad> synthesizeDyads(std::span<const PlanarPose> keys, const DyadOptions& opt) {
  if (keys.size() < 5)
    throw std::invalid_argument("four-bar synthesis needs at least 5 key positions, got " +
                                std::to_string(keys.size()));
  for (std::size_t i = 0; i < keys.size(); ++i)
    if (!std::isfinite(keys[i].theta) || !keys[i].d.allFinite())
      throw std::invalid_argument("key position " + std::to_string(i + 1) + " is not finite");
  const Normalization nz = normalizationOf(keys);
  for (std::size_t i = 0; i < keys.size(); ++i)
    for (std::size_t j = i + 1; j < keys.size(); ++j)
      if ((keys[i].d - keys[j].d).norm() <= 1e-12 * nz.size &&
          std::abs(std::sin((keys[i].theta - keys[j].theta) / 2)) <= 1e-12)
        throw std::invalid_argument("key positions " + std::to_string(i + 1) + " and " +
                                    std::to_string(j + 1) + " are the same pose");
  // the linear system: one row b(Z_i) per key (eqn S3), in the normalized frame
  const Eigen::Index n = Eigen::Index(keys.size());
  Eigen::MatrixXd A(n, 8);
  for (Eigen::Index i = 0; i < n; ++i) {
    PlanarPose k = keys[std::size_t(i)];
    k.d = (k.d - nz.centre) / nz.size;
    const Coefficients b = constraintBasis(imageSpace(k));
    for (int j = 0; j < 8; ++j) A(i, j) = b[std::size_t(j)];
  }
  auto has = [&](DyadType t) {
    return std::find(opt.types.begin(), opt.types.end(), t) != opt.types.end();
  };
  std::vector<Dyad> out;
  auto residualOf = [&](const Coefficients& p) {
    Eigen::Matrix<double, 8, 1> v;
    for (int j = 0; j < 8; ++j) v(j) = p[std::size_t(j)];
    return (A * v).norm() / v.norm();
  };
  const double sigmaMax = Eigen::JacobiSVD<Eigen::MatrixXd>(A).singularValues()(0);

  if (has(DyadType::kRR)) {
    // the pencil: the three least right singular vectors (exactly the null space for 5 keys);
    // p = V lambda, and the two quadratic conditions become two conics in lambda (Ge et al. 2017;
    // docs/synthesis.md §3)
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
    const Eigen::Matrix<double, 8, 3> V = svd.matrixV().rightCols<3>();
    const auto Q = conditionMatrices();
    const Eigen::Matrix3d M1 = V.transpose() * Q[0] * V, M2 = V.transpose() * Q[1] * V;
    for (const Eigen::Vector3d& lam : intersectConics(M1, M2)) {
      const Eigen::Matrix<double, 8, 1> pv = V * lam;
      if (std::abs(pv(0)) < 1e-9 * pv.norm()) continue;  // p1 = 0: a line, found below
      Coefficients p;
      for (int j = 0; j < 8; ++j) p[std::size_t(j)] = pv(j) / pv(0);
      Dyad d;
      d.type = DyadType::kRR;
      d.fixed_pivot = Vec2(-p[1], -p[2]);
      d.moving_pivot = Vec2(p[3], p[4]);
      // p8 = (|m|^2 + |f|^2 - L^2)/4  (eqn S4)
      const double L2 = d.moving_pivot.squaredNorm() + d.fixed_pivot.squaredNorm() - 4 * p[7];
      if (!(L2 > 1e-18)) continue;
      if (d.fixed_pivot.norm() > 1e4 || d.moving_pivot.norm() > 1e4) continue;  // a line, in effect
      d.length = std::sqrt(L2);
      d.algebraic_residual = residualOf(p) / sigmaMax;
      out.push_back(denormalize(d, nz));
    }
  }
  // line dyads: the same system with the coefficients their type sets to zero removed (eqns
  // S6-S8), fitted by the least right singular vector(s); no quadratic condition is left
  auto fitLine = [&](DyadType type, std::vector<int> cols) {
    Eigen::MatrixXd As(n, Eigen::Index(cols.size()));
    for (std::size_t c = 0; c < cols.size(); ++c) As.col(Eigen::Index(c)) = A.col(cols[c]);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(As, Eigen::ComputeFullV);
    const Eigen::Index k = Eigen::Index(cols.size());
    const auto& sv = svd.singularValues();
    // exact families (a Cardan motion: every point of a circle runs on a line) give a null space
    // of dimension 2; sample it (six members) rather than keep one arbitrary vector
    const Eigen::Index rank = sv.size();
    const bool twoDim = k >= 2 && rank >= k && sv(k - 2) <= 1e-9 * sv(0);
    const bool twoDimShort = rank < k - 1;  // fewer rows than unknowns - 1
    std::vector<Eigen::VectorXd> vs;
    if (twoDim || twoDimShort) {
      for (int j = 0; j < 6; ++j) {
        const double a = kPi * j / 6;
        vs.push_back(std::cos(a) * svd.matrixV().col(k - 1) +
                     std::sin(a) * svd.matrixV().col(k - 2));
      }
    } else {
      vs.push_back(svd.matrixV().col(k - 1));
    }
    for (const auto& v : vs) {
      Coefficients p{};
      for (std::size_t c = 0; c < cols.size(); ++c) p[std::size_t(cols[c])] = v(Eigen::Index(c));
      if (auto d = lineDyad(p, type)) {
        d->algebraic_residual = residualOf(p) / sigmaMax;
        out.push_back(denormalize(*d, nz));
      }
    }
  };
  if (has(DyadType::kPR)) fitLine(DyadType::kPR, {1, 2, 5, 6, 7});
  if (has(DyadType::kRP)) fitLine(DyadType::kRP, {3, 4, 5, 6, 7});
  if (has(DyadType::kPP)) fitLine(DyadType::kPP, {5, 6});
  return out;
}

}  // namespace dqm::synthesis
