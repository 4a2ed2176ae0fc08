// Poses in the metric camera frame C by PnP (issue 12 items 2-3; docs/camera_frame.md).
// Internally everything is in OpenCV's camera frame (x right, y down, z forward) on undistorted
// normalised image coordinates; results are turned into C by F = diag(1, -1, -1) at the end.
#include "dqm/capture/camera_frame.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "dqm/capture/hand_pose.hpp"

namespace dqm::capture {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// A camera-frame depth (m) at or below this counts as behind the camera.
constexpr double kMinDepth = 1e-9;

struct Pose {
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();
};

// The correspondences actually used: object point, undistorted normalised image point.
struct Problem {
  std::vector<Vec3> P;
  std::vector<Vec2> m;
  double fx = 1, fy = 1;  // residuals are scaled to (undistorted) pixels
  RobustLoss loss = RobustLoss::kNone;
  double s = 1;  // loss scale, px
};

// rho(e) of the robust loss for a reprojection error e >= 0 in px (H&Z §A6.8).
double rho(const Problem& pb, double e) {
  switch (pb.loss) {
    case RobustLoss::kHuber:
      return e <= pb.s ? 0.5 * e * e : pb.s * (e - 0.5 * pb.s);
    case RobustLoss::kCauchy:
      return 0.5 * pb.s * pb.s * std::log1p((e / pb.s) * (e / pb.s));
    case RobustLoss::kNone:
      break;
  }
  return 0.5 * e * e;
}
// The IRLS weight rho'(e) / e (Triggs et al., "Bundle adjustment - a modern synthesis", 2000,
// §3.3).
double weight(const Problem& pb, double e) {
  switch (pb.loss) {
    case RobustLoss::kHuber:
      return e <= pb.s ? 1.0 : pb.s / e;
    case RobustLoss::kCauchy:
      return 1.0 / (1.0 + (e / pb.s) * (e / pb.s));
    case RobustLoss::kNone:
      break;
  }
  return 1.0;
}

// p_c = R p + t, written out: the sums of the matrix product in its order ((r0 p0 + r1 p1) + r2 p2)
// then + t, kept in registers (cost() and refine() run it for every point of every trial, most of
// a sanitized `dqmotion run` when it was an Eigen expression).
struct Point3 {
  double x, y, z;
};
Point3 apply(const Pose& T, const Vec3& p) {
  const Mat3& R = T.R;
  const double px = p.x(), py = p.y(), pz = p.z();
  return {R(0, 0) * px + R(0, 1) * py + R(0, 2) * pz + T.t.x(),
          R(1, 0) * px + R(1, 1) * py + R(1, 2) * pz + T.t.y(),
          R(2, 0) * px + R(2, 1) * py + R(2, 2) * pz + T.t.z()};
}

// Total robust cost; +inf when a point is at or behind the camera or anything is non-finite.
double cost(const Problem& pb, const Pose& T) {
  double c = 0;
  for (std::size_t i = 0; i < pb.P.size(); ++i) {
    const Point3 pc = apply(T, pb.P[i]);
    if (!(pc.z > kMinDepth)) return kInf;
    // the reprojection residual in pixels: pinhole x = X/Z, y = Y/Z on normalised coordinates
    // (H&Z eqn 6.1)
    const double rx = pb.fx * (pc.x / pc.z - pb.m[i].x()), ry = pb.fy * (pc.y / pc.z - pb.m[i].y());
    c += rho(pb, std::sqrt(rx * rx + ry * ry));
  }
  return std::isfinite(c) ? c : kInf;
}

bool inFront(const Problem& pb, const Pose& T) {
  for (const Vec3& p : pb.P)
    if (!((T.R * p + T.t).z() > kMinDepth)) return false;
  return true;
}

Mat3 expSO3(const Vec3& w) {
  // Rodrigues' formula (H&Z eqn A4.9).
  const double th = w.norm();
  if (th < 1e-300) return Mat3::Identity();
  return Eigen::AngleAxisd(th, w / th).toRotationMatrix();
}

Mat3 nearestRotation(const Mat3& M) {
  // The closest rotation in the Frobenius norm: U diag(1, 1, det(U V^T)) V^T (H&Z §A4.4,
  // Umeyama, PAMI 1991, eqn 39).
  Eigen::JacobiSVD<Mat3> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const double s = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * Vec3(1, 1, s).asDiagonal() * svd.matrixV().transpose();
}

struct Refined {
  Pose T;
  double cost = kInf;
  bool converged = false;
  int iterations = 0;
};

// Levenberg-Marquardt on SE(3) (H&Z §A6.2, the multiplicative update of Marquardt's damping
// diag(J^T J)). Left perturbation: p_c -> exp([w]x) p_c + v, so d p_c / d(w, v) = [-[p_c]x, I]
// (Blanco, "A tutorial on SE(3) transformation parameterizations", 2010, §10.3); robust losses
// by IRLS weights recomputed at every iteration (Triggs et al. 2000, §3.3).
Refined refine(const Problem& pb, const Pose& start, int max_iterations) {
  Refined out;
  out.T = start;
  out.cost = cost(pb, start);
  if (!std::isfinite(out.cost)) return out;
  double lambda = 1e-4;
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  for (int it = 0; it < max_iterations; ++it) {
    out.iterations = it + 1;
    // The normal equations A = sum w J^T J, g = sum w J^T r, J = Jp Jt (2x6) per point, with
    // Jp = d(projection) / d p_c scaled to pixels = [fx/z, 0, -fx x/z^2; 0, fy/z, -fy y/z^2] and
    // Jt = [-[p_c]x, I]. Written out in scalars (the zeros of Jp and Jt skipped): the same sums in
    // the same order as the matrix products, and kept in registers, which matters under the
    // sanitizers (this loop was most of a sanitized `dqmotion run`).
    std::array<double, 36> A{};
    std::array<double, 6> g{};
    for (std::size_t i = 0; i < pb.P.size(); ++i) {
      const Point3 pc = apply(out.T, pb.P[i]);
      const double x = pc.x, y = pc.y, z = pc.z;
      const double rx = pb.fx * (x / z - pb.m[i].x()), ry = pb.fy * (y / z - pb.m[i].y());
      const double w = weight(pb, std::sqrt(rx * rx + ry * ry));
      const double iz = 1.0 / z;
      const double a = pb.fx * iz, b = -pb.fx * x * iz * iz;  // Jp row 0: (a, 0, b)
      const double c = pb.fy * iz, d = -pb.fy * y * iz * iz;  // Jp row 1: (0, c, d)
      // Jt rows: (0, z, -y | 1 0 0), (-z, 0, x | 0 1 0), (y, -x, 0 | 0 0 1)
      const std::array<double, 6> j0{b * y, a * z - b * x, -a * y, a, 0.0, b};
      const std::array<double, 6> j1{-c * z + d * y, -d * x, c * x, 0.0, c, d};
      for (std::size_t p = 0; p < 6; ++p) {
        const double u0 = w * j0[p], u1 = w * j1[p];
        for (std::size_t q = 0; q < 6; ++q) A[6 * p + q] += u0 * j0[q] + u1 * j1[q];
        g[p] += u0 * rx + u1 * ry;
      }
    }
    double gmax = 0;
    for (double gi : g) gmax = std::max(gmax, std::abs(gi));
    if (gmax <= 1e-14 * (1.0 + out.cost)) {
      out.converged = true;
      break;
    }
    bool accepted = false;
    while (lambda < 1e12) {
      Mat6 Ad;
      for (int p = 0; p < 6; ++p)
        for (int q = 0; q < 6; ++q) Ad(p, q) = A[static_cast<std::size_t>(6 * p + q)];
      for (int p = 0; p < 6; ++p) Ad(p, p) += lambda * (Ad(p, p) + 1e-12);
      const Vec6 delta = -Ad.ldlt().solve(Eigen::Map<const Vec6>(g.data()));
      if (!delta.allFinite()) {
        lambda *= 10;
        continue;
      }
      const Mat3 dR = expSO3(delta.head<3>());
      // Re-orthonormalised through the unit quaternion (cheaper than an SVD, same to rounding).
      Pose cand{Eigen::Quaterniond(dR * out.T.R).normalized().toRotationMatrix(),
                dR * out.T.t + delta.tail<3>()};
      const double c = cost(pb, cand);
      if (c < out.cost) {
        const double decrease = out.cost - c;
        const double old = out.cost;
        out.T = cand;
        out.cost = c;
        lambda = std::max(lambda / 10, 1e-12);
        accepted = true;
        const double step =
            delta.head<3>().norm() + delta.tail<3>().norm() / (1.0 + out.T.t.norm());
        // Converged: the step or the relative decrease is at the level of rounding in the cost.
        if (step < 1e-12 || decrease <= 1e-14 * old) out.converged = true;
        break;
      }
      lambda *= 10;
    }
    if (!accepted) {
      // No step lowers the cost at any damping: a minimum to working precision.
      out.converged = true;
      break;
    }
    if (out.converged) break;
  }
  return out;
}

// Rigid transform taking the points a_i to b_i in the least-squares sense (Arun, Huang, Blostein,
// PAMI 1987; Umeyama, PAMI 1991, without scale).
Pose absoluteOrientation(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  Vec3 ca = Vec3::Zero(), cb = Vec3::Zero();
  for (std::size_t i = 0; i < a.size(); ++i) {
    ca += a[i];
    cb += b[i];
  }
  ca /= static_cast<double>(a.size());
  cb /= static_cast<double>(b.size());
  Mat3 H = Mat3::Zero();
  for (std::size_t i = 0; i < a.size(); ++i) H += (b[i] - cb) * (a[i] - ca).transpose();
  Pose T;
  T.R = nearestRotation(H);
  T.t = cb - T.R * ca;
  return T;
}

struct Scatter {
  Vec3 centroid = Vec3::Zero();
  Vec3 l = Vec3::Zero();      // eigenvalues, DESCENDING
  Mat3 E = Mat3::Identity();  // eigenvectors in columns, same order, det +1
};

Scatter scatter(const std::vector<Vec3>& P) {
  Scatter s;
  for (const Vec3& p : P) s.centroid += p;
  s.centroid /= static_cast<double>(P.size());
  Mat3 C = Mat3::Zero();
  for (const Vec3& p : P) C += (p - s.centroid) * (p - s.centroid).transpose();
  C /= static_cast<double>(P.size());
  Eigen::SelfAdjointEigenSolver<Mat3> es(C);  // ascending
  for (int i = 0; i < 3; ++i) {
    s.l(i) = std::max(0.0, es.eigenvalues()(2 - i));
    s.E.col(i) = es.eigenvectors().col(2 - i);
  }
  if (s.E.determinant() < 0) s.E.col(2) = -s.E.col(2);
  return s;
}

// ---- EPnP (Lepetit, Moreno-Noguer, Fua, "EPnP: an accurate O(n) solution to the PnP problem",
// IJCV 81(2), 2009). ----
std::vector<Pose> epnp(const Problem& pb, const Scatter& sc) {
  const std::size_t n = pb.P.size();
  // §3.1: control points: the centroid and the principal directions scaled by the spread.
  std::array<Vec3, 4> cw;
  cw[0] = sc.centroid;
  for (int j = 0; j < 3; ++j)
    cw[static_cast<std::size_t>(j) + 1] = sc.centroid + std::sqrt(sc.l(j)) * sc.E.col(j);
  Mat3 Cm;
  for (int j = 0; j < 3; ++j) Cm.col(j) = cw[static_cast<std::size_t>(j) + 1] - cw[0];
  const Eigen::PartialPivLU<Mat3> lu(Cm);
  // §3.1 eqn 1: barycentric coordinates p_i = sum_j alpha_ij c_j, sum_j alpha_ij = 1.
  std::vector<Eigen::Vector4d> alpha(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 a = lu.solve(pb.P[i] - cw[0]);
    alpha[i] << 1.0 - a.sum(), a.x(), a.y(), a.z();
  }
  // §3.2 eqn 7: M x = 0, two rows per point (normalised coordinates: f = 1, c = 0).
  Eigen::Matrix<double, 12, 12> MtM = Eigen::Matrix<double, 12, 12>::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Matrix<double, 2, 12> M = Eigen::Matrix<double, 2, 12>::Zero();
    for (int j = 0; j < 4; ++j) {
      const double a = alpha[i](j);
      M(0, 3 * j) = a;
      M(0, 3 * j + 2) = -a * pb.m[i].x();
      M(1, 3 * j + 1) = a;
      M(1, 3 * j + 2) = -a * pb.m[i].y();
    }
    MtM.noalias() += M.transpose() * M;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>> es(MtM);
  // §3.3 eqn 8: x = sum_k beta_k v_k over the 4 right-singular vectors of smallest singular value.
  std::array<Eigen::Matrix<double, 12, 1>, 4> v;
  for (std::size_t k = 0; k < 4; ++k) v[k] = es.eigenvectors().col(static_cast<int>(k));
  // §3.3 eqn 11 (linearised): L beta_bar = rho over the 6 control-point distances, beta_bar =
  // (b11, b12, b22, b13, b23, b33, b14, b24, b34, b44) (OpenCV's epnp.cpp order).
  constexpr std::array<std::array<int, 2>, 6> pairs{
      {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}};
  Eigen::Matrix<double, 6, 10> L;
  Eigen::Matrix<double, 6, 1> rhs;
  for (int r = 0; r < 6; ++r) {
    const int a = pairs[static_cast<std::size_t>(r)][0], b = pairs[static_cast<std::size_t>(r)][1];
    std::array<Vec3, 4> dv;
    for (std::size_t k = 0; k < 4; ++k) dv[k] = v[k].segment<3>(3 * a) - v[k].segment<3>(3 * b);
    L.row(r) << dv[0].dot(dv[0]), 2 * dv[0].dot(dv[1]), dv[1].dot(dv[1]), 2 * dv[0].dot(dv[2]),
        2 * dv[1].dot(dv[2]), dv[2].dot(dv[2]), 2 * dv[0].dot(dv[3]), 2 * dv[1].dot(dv[3]),
        2 * dv[2].dot(dv[3]), dv[3].dot(dv[3]);
    rhs(r) = (cw[static_cast<std::size_t>(a)] - cw[static_cast<std::size_t>(b)]).squaredNorm();
  }
  auto lsq = [&](std::initializer_list<int> cols) {
    Eigen::MatrixXd Ls(6, static_cast<Eigen::Index>(cols.size()));
    int c = 0;
    for (int col : cols) Ls.col(c++) = L.col(col);
    return Eigen::VectorXd(Ls.colPivHouseholderQr().solve(rhs));
  };
  std::vector<Eigen::Vector4d> starts;
  {  // N = 4, approximated by (b11, b12, b13, b14) (as OpenCV's find_betas_approx_1)
    const Eigen::VectorXd B = lsq({0, 1, 3, 6});
    Eigen::Vector4d be;
    if (B(0) < 0) {
      be(0) = std::sqrt(-B(0));
      for (int k = 1; k < 4; ++k) be(k) = -B(k) / be(0);
    } else {
      be(0) = std::sqrt(B(0));
      for (int k = 1; k < 4; ++k) be(k) = be(0) > 0 ? B(k) / be(0) : 0.0;
    }
    starts.push_back(be);
  }
  {  // N = 2: (b11, b12, b22) (§3.3 "Case N = 2")
    const Eigen::VectorXd B = lsq({0, 1, 2});
    Eigen::Vector4d be = Eigen::Vector4d::Zero();
    const double sgn = B(0) < 0 ? -1.0 : 1.0;
    be(0) = std::sqrt(std::abs(B(0)));
    be(1) = sgn * B(2) > 0 ? std::sqrt(std::abs(B(2))) : 0.0;
    if (sgn * B(1) < 0) be(0) = -be(0);
    starts.push_back(be);
  }
  {  // N = 3: (b11, b12, b22, b13, b23) (§3.3 "Case N = 3")
    const Eigen::VectorXd B = lsq({0, 1, 2, 3, 4});
    Eigen::Vector4d be = Eigen::Vector4d::Zero();
    const double sgn = B(0) < 0 ? -1.0 : 1.0;
    be(0) = std::sqrt(std::abs(B(0)));
    be(1) = sgn * B(2) > 0 ? std::sqrt(std::abs(B(2))) : 0.0;
    if (sgn * B(1) < 0) be(0) = -be(0);
    be(2) = be(0) != 0 ? sgn * B(3) / be(0) : 0.0;
    starts.push_back(be);
  }
  std::vector<Pose> out;
  for (Eigen::Vector4d be : starts) {
    // §3.4: Gauss-Newton on the betas over the distance constraints (eqn 15).
    for (int it = 0; it < 5; ++it) {
      Eigen::Matrix<double, 10, 1> bb;
      bb << be(0) * be(0), be(0) * be(1), be(1) * be(1), be(0) * be(2), be(1) * be(2),
          be(2) * be(2), be(0) * be(3), be(1) * be(3), be(2) * be(3), be(3) * be(3);
      Eigen::Matrix<double, 6, 4> A;
      Eigen::Matrix<double, 6, 1> r;
      for (int i = 0; i < 6; ++i) {
        const auto l = L.row(i);
        A(i, 0) = 2 * l(0) * be(0) + l(1) * be(1) + l(3) * be(2) + l(6) * be(3);
        A(i, 1) = l(1) * be(0) + 2 * l(2) * be(1) + l(4) * be(2) + l(7) * be(3);
        A(i, 2) = l(3) * be(0) + l(4) * be(1) + 2 * l(5) * be(2) + l(8) * be(3);
        A(i, 3) = l(6) * be(0) + l(7) * be(1) + l(8) * be(2) + 2 * l(9) * be(3);
        r(i) = rhs(i) - l.dot(bb);
      }
      const Eigen::Vector4d dx = A.colPivHouseholderQr().solve(r);
      if (!dx.allFinite()) break;
      be += dx;
    }
    // §3.3: camera control points, then the camera points; the sign gives positive depths.
    std::array<Vec3, 4> cc;
    for (std::size_t j = 0; j < 4; ++j) {
      cc[j].setZero();
      for (std::size_t k = 0; k < 4; ++k)
        cc[j] += be(static_cast<int>(k)) * v[k].segment<3>(static_cast<int>(3 * j));
    }
    std::vector<Vec3> pc(n);
    double zsum = 0;
    for (std::size_t i = 0; i < n; ++i) {
      pc[i].setZero();
      for (std::size_t j = 0; j < 4; ++j) pc[i] += alpha[i](static_cast<int>(j)) * cc[j];
      zsum += pc[i].z();
    }
    if (zsum < 0)
      for (Vec3& p : pc) p = -p;
    // §3.3 end: R, t by absolute orientation (Arun et al. 1987 / Umeyama 1991).
    const Pose T = absoluteOrientation(pb.P, pc);
    if (T.R.allFinite() && T.t.allFinite()) out.push_back(T);
  }
  return out;
}

// ---- Near-planar start: the homography of the best-fit plane (H&Z Alg. 4.2, normalised DLT),
// decomposed as Zhang, "A flexible new technique for camera calibration", PAMI 2000, §2.3 (with
// K = I on normalised coordinates): H ~ [r1 r2 t]. ----
Eigen::Matrix3d normalisingTransform(const std::vector<Vec2>& x) {
  // H&Z §4.4.4: centroid to the origin, mean distance sqrt(2).
  Vec2 c = Vec2::Zero();
  for (const Vec2& p : x) c += p;
  c /= static_cast<double>(x.size());
  double d = 0;
  for (const Vec2& p : x) d += (p - c).norm();
  d /= static_cast<double>(x.size());
  const double s = d > 0 ? std::sqrt(2.0) / d : 1.0;
  Eigen::Matrix3d T;
  T << s, 0, -s * c.x(), 0, s, -s * c.y(), 0, 0, 1;
  return T;
}

std::vector<Pose> planarStarts(const Problem& pb, const Scatter& sc) {
  const std::size_t n = pb.P.size();
  std::vector<Vec2> a(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 q = sc.E.transpose() * (pb.P[i] - sc.centroid);
    a[i] = q.head<2>();  // plane coordinates; the out-of-plane part is dropped for the start
  }
  const Eigen::Matrix3d Ta = normalisingTransform(a), Tm = normalisingTransform(pb.m);
  Eigen::MatrixXd A(2 * static_cast<Eigen::Index>(n), 9);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 x = Ta * Vec3(a[i].x(), a[i].y(), 1);
    const Vec3 u = Tm * Vec3(pb.m[i].x(), pb.m[i].y(), 1);
    const auto r = static_cast<Eigen::Index>(2 * i);
    // H&Z eqn 4.3 (x' = u): [0^T, -w' x^T, y' x^T; w' x^T, 0^T, -x' x^T].
    A.row(r) << 0, 0, 0, -u.z() * x.transpose(), u.y() * x.transpose();
    A.row(r + 1) << u.z() * x.transpose(), 0, 0, 0, -u.x() * x.transpose();
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::VectorXd h = svd.matrixV().col(8);
  Eigen::Matrix3d Hn;
  Hn << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  Eigen::Matrix3d H = Tm.inverse() * Hn * Ta;  // H&Z Alg. 4.2 (iii): denormalise
  const double s = 0.5 * (H.col(0).norm() + H.col(1).norm());
  if (!(s > 0) || !H.allFinite()) return {};
  H /= s;
  if (H(2, 2) < 0) H = -H;  // the plane's centre in front of the camera (t_z > 0)
  Mat3 Rp0;
  Rp0.col(0) = H.col(0);
  Rp0.col(1) = H.col(1);
  Rp0.col(2) = H.col(0).cross(H.col(1));
  const Mat3 Rp = nearestRotation(Rp0);  // Zhang 2000, Appendix C
  const Vec3 tc = H.col(2);              // the camera point of the centroid
  std::vector<Pose> out;
  // p_c = Rp E^T (p - centroid) + tc.
  const Mat3 R = Rp * sc.E.transpose();
  out.push_back({R, tc - R * sc.centroid});
  // The twin of the planar ambiguity (Collins & Bartoli, "Infinitesimal plane-based pose
  // estimation", IJCV 2014, §5): the plane normal mirrored about the line of sight.
  const Vec3 nrm = Rp.col(2), ray = tc.normalized();
  const Vec3 n2 = 2 * nrm.dot(ray) * ray - nrm;
  const Vec3 ax = nrm.cross(n2);
  if (ax.norm() > 1e-9) {
    const Mat3 Rf =
        Eigen::AngleAxisd(std::atan2(ax.norm(), nrm.dot(n2)), ax.normalized()).toRotationMatrix();
    const Mat3 R2 = Rf * R;
    out.push_back({R2, tc - R2 * sc.centroid});
  }
  return out;
}

double rmsPx(const CameraIntrinsics& k, std::span<const Vec3> world, std::span<const Vec2> image,
             const std::vector<std::size_t>& used, const Pose& T) {
  double s = 0;
  for (std::size_t i : used) s += (project(k, T.R * world[i] + T.t) - image[i]).squaredNorm();
  return std::sqrt(s / static_cast<double>(used.size()));
}

PnpResult failed(PnpStatus st, int used) {
  PnpResult r;
  r.status = st;
  r.points_used = used;
  return r;
}

}  // namespace

RigidTransform toFrameC(const RigidTransform& T_cv) {
  const Mat3& F = cameraFrameFlip();
  return {F * T_cv.R, F * T_cv.d};
}
RigidTransform fromFrameC(const RigidTransform& T_c) {
  const Mat3& F = cameraFrameFlip();
  return {F * T_c.R, F * T_c.d};
}

std::string_view toString(PnpStatus s) {
  switch (s) {
    case PnpStatus::kOk:
      return "ok";
    case PnpStatus::kTooFewPoints:
      return "too few points";
    case PnpStatus::kNonFinite:
      return "non-finite";
    case PnpStatus::kDegenerate:
      return "degenerate";
    case PnpStatus::kBehindCamera:
      return "behind camera";
    case PnpStatus::kNoSolution:
      break;
  }
  return "no solution";
}

PnpResult solvePnP(std::span<const Vec3> world, std::span<const Vec2> image,
                   const CameraIntrinsics& k, const std::optional<RigidTransform>& seed,
                   std::span<const bool> mask, const PnpOptions& opt) {
  if (world.size() != image.size())
    throw std::invalid_argument("solvePnP: " + std::to_string(world.size()) +
                                " object points but " + std::to_string(image.size()) +
                                " image points");
  if (!mask.empty() && mask.size() != world.size())
    throw std::invalid_argument("solvePnP: mask has " + std::to_string(mask.size()) +
                                " entries for " + std::to_string(world.size()) + " points");
  validate(k);
  if (!(opt.loss_scale_px > 0) || opt.max_iterations < 1)
    throw std::invalid_argument("solvePnP: loss_scale_px must be > 0 and max_iterations >= 1");

  std::vector<std::size_t> used;
  for (std::size_t i = 0; i < world.size(); ++i)
    if (mask.empty() || mask[i]) used.push_back(i);
  const int n = static_cast<int>(used.size());
  if (n < 4) return failed(PnpStatus::kTooFewPoints, n);
  for (std::size_t i : used)
    if (!world[i].allFinite() || !image[i].allFinite()) return failed(PnpStatus::kNonFinite, n);

  Problem pb;
  pb.fx = k.fx;
  pb.fy = k.fy;
  pb.loss = opt.loss;
  pb.s = opt.loss_scale_px;
  for (std::size_t i : used) {
    pb.P.push_back(world[i]);
    const Vec3 ray = unprojectRay(k, image[i]);  // undistorted normalised (x, y, 1)
    if (!ray.allFinite()) return failed(PnpStatus::kNonFinite, n);
    pb.m.push_back(ray.head<2>());
  }

  const Scatter sc = scatter(pb.P);
  // Coincident points: no scale; collinear: the rotation about the line is free.
  if (!(sc.l(0) > 1e-24) || !(sc.l(1) > 1e-12 * sc.l(0))) return failed(PnpStatus::kDegenerate, n);

  std::vector<Pose> starts;
  const double planarity = std::sqrt(sc.l(2) / sc.l(0));
  if (planarity > 1e-6)
    for (const Pose& T : epnp(pb, sc)) starts.push_back(T);
  if (planarity < opt.planar_ratio)
    for (const Pose& T : planarStarts(pb, sc)) starts.push_back(T);

  bool anyFinite = false;
  Refined best;
  for (const Pose& T0 : starts) {
    if (T0.R.allFinite() && T0.t.allFinite()) anyFinite = true;
    const Refined r = refine(pb, T0, opt.max_iterations);
    if (r.cost < best.cost) best = r;
  }
  bool usedSeed = false;
  if (seed) {
    const RigidTransform S = fromFrameC(*seed);
    if (S.R.allFinite() && S.d.allFinite() && isRotation(S.R, 1e-6)) {
      const Refined r = refine(pb, {nearestRotation(S.R), S.d}, opt.max_iterations);
      if (std::isfinite(r.cost)) {
        anyFinite = true;
        const bool keep = !std::isfinite(best.cost) ||
                          rmsPx(k, world, image, used, r.T) <=
                              rmsPx(k, world, image, used, best.T) + opt.seed_margin_px;
        if (keep) {
          best = r;
          usedSeed = true;
        }
      }
    }
  }
  if (!std::isfinite(best.cost)) {
    // Finite starts that all put a point behind the camera, or no finite start at all.
    bool behind = false;
    for (const Pose& T0 : starts)
      if (T0.R.allFinite() && T0.t.allFinite() && !inFront(pb, T0)) behind = true;
    return failed(behind || anyFinite ? PnpStatus::kBehindCamera : PnpStatus::kNoSolution, n);
  }
  PnpResult res;
  res.status = PnpStatus::kOk;
  res.object_to_camera = toFrameC(RigidTransform{best.T.R, best.T.t});
  res.rms_px = rmsPx(k, world, image, used, best.T);
  res.converged = best.converged;
  res.iterations = best.iterations;
  res.points_used = n;
  res.used_seed = usedSeed;
  return res;
}

HandPoseC handPoseInC(std::span<const Vec3> world, std::span<const Vec2> image,
                      const CameraIntrinsics& k, Hand side,
                      const std::optional<RigidTransform>& seed, const PnpOptions& opt) {
  if (world.size() != static_cast<std::size_t>(hand::kCount) ||
      image.size() != static_cast<std::size_t>(hand::kCount))
    throw std::invalid_argument("handPoseInC: needs 21 world and 21 image landmarks, got " +
                                std::to_string(world.size()) + " and " +
                                std::to_string(image.size()));
  HandPoseC out;
  out.pnp = solvePnP(world, image, k, seed, {}, opt);
  if (!out.pnp.ok()) {
    out.pose =
        PoseResult::fail(out.pnp.status == PnpStatus::kNonFinite ? FrameStatus::kNonFinite
                                                                 : FrameStatus::kMissingDepth);
    return out;
  }
  for (std::size_t i = 0; i < out.points.size(); ++i)
    out.points[i] = out.pnp.object_to_camera.apply(world[i]);
  // design §3 spatial hand frame on the metric points in C: the rule is equivariant under rotations,
  // so R = R_pnp * rule(world) and d = T(P9). Tolerances in metres (0.1 mm).
  PoseOptions po;
  po.min_length = 1e-4;
  out.pose = handPoseSpatial(out.points, side, po);
  return out;
}

BodyPlacementC bodyPlacementInC(std::span<const Vec3> world, std::span<const Vec2> image,
                                std::span<const double> visibility, const CameraIntrinsics& k,
                                double min_visibility, const std::optional<RigidTransform>& seed,
                                const PnpOptions& opt) {
  constexpr auto kN = static_cast<std::size_t>(pose::kCount);
  if (world.size() != kN || image.size() != kN || visibility.size() != kN)
    throw std::invalid_argument(
        "bodyPlacementInC: needs 33 world, image and visibility values, got " +
        std::to_string(world.size()) + ", " + std::to_string(image.size()) + " and " +
        std::to_string(visibility.size()));
  BodyPlacementC out;
  // Visibility below the threshold (or NaN) excludes the landmark.
  for (std::size_t i = 0; i < kN; ++i) out.used[i] = visibility[i] >= min_visibility;
  out.pnp = solvePnP(world, image, k, seed, out.used, opt);
  if (out.pnp.ok())
    for (std::size_t i = 0; i < kN; ++i) out.points[i] = out.pnp.object_to_camera.apply(world[i]);
  return out;
}

CameraFramer::CameraFramer(CameraIntrinsics k, double min_visibility)
    : CameraFramer(std::move(k), CameraFramerOptions{min_visibility, HandDepth::kAuto, 30.0}) {}

CameraFramer::CameraFramer(CameraIntrinsics k, const CameraFramerOptions& options)
    : given_(std::move(k)), used_(given_), opt_(options) {
  validate(given_);
}

void CameraFramer::reset() {
  seed_body_.reset();
  seed_left_.reset();
  seed_right_.reset();
}

CameraFrameResult CameraFramer::place(const LandmarkFrame& f) {
  if (f.width != used_.width || f.height != used_.height) used_ = scaledTo(given_, f.width, f.height);
  const double w = f.width, h = f.height;
  CameraFrameResult r;
  r.frame.t = f.t;
  r.frame.frame = f.frame;
  r.frame.width = f.width;
  r.frame.height = f.height;
  if (f.pose && !f.pose_world) {
    r.body = FrameStatus::kMissingDepth;
  } else if (f.pose) {
    std::array<Vec3, pose::kCount> world;
    std::array<Vec2, pose::kCount> image;
    std::array<double, pose::kCount> vis;
    for (int i = 0; i < pose::kCount; ++i) {
      const auto& q = (*f.pose_world)[static_cast<std::size_t>(i)];
      const auto& l = (*f.pose)[static_cast<std::size_t>(i)];
      world[static_cast<std::size_t>(i)] = {q.x, q.y, q.z};  // MediaPipe's axes: right-handed
      image[static_cast<std::size_t>(i)] = {l.x * w, l.y * h};  // normalised -> px (camera_model.hpp)
      vis[static_cast<std::size_t>(i)] = l.visibility;
    }
    const BodyPlacementC b = bodyPlacementInC(world, image, vis, used_, opt_.min_visibility, seed_body_);
    r.body_pnp = b.pnp;
    if (b.pnp.ok()) {
      r.body = FrameStatus::kOk;
      r.frame.pose = WorldPose{b.points, vis};
      seed_body_ = b.pnp.object_to_camera;
    } else {
      r.body = b.pnp.status == PnpStatus::kNonFinite ? FrameStatus::kNonFinite : FrameStatus::kMissingDepth;
      seed_body_.reset();
    }
  }
  if (!f.pose) seed_body_.reset();
  for (const Hand side : {Hand::kLeft, Hand::kRight}) {
    const bool left = side == Hand::kLeft;
    const auto& lm = left ? f.left_hand : f.right_hand;
    const auto& wl = left ? f.left_hand_world : f.right_hand_world;
    auto& seed = left ? seed_left_ : seed_right_;
    FrameStatus& st = left ? r.left_hand : r.right_hand;
    if (!lm) {
      seed.reset();
      continue;
    }
    if (!wl) {
      st = FrameStatus::kMissingDepth;
      seed.reset();
      continue;
    }
    std::array<Vec3, hand::kCount> world;
    std::array<Vec2, hand::kCount> image;
    for (int i = 0; i < hand::kCount; ++i) {
      const auto& q = (*wl)[static_cast<std::size_t>(i)];
      const auto& l = (*lm)[static_cast<std::size_t>(i)];
      world[static_cast<std::size_t>(i)] = {q.x, q.y, q.z};
      image[static_cast<std::size_t>(i)] = {l.x * w, l.y * h};
    }
    const HandPoseC hp = handPoseInC(world, image, used_, side, seed);
    (left ? r.left_pnp : r.right_pnp) = hp.pnp;
    if (hp.pnp.ok()) {
      st = FrameStatus::kOk;
      seed = hp.pnp.object_to_camera;  // the hand's own placement seeds the next frame
      std::array<Vec3, hand::kCount> points = hp.points;
      // The hand's depth rule (HandDepth): the body's wrist for a hand small in the image.
      const int wristIndex = left ? pose::kLeftWrist : pose::kRightWrist;
      const bool bodyWrist = r.frame.pose && (*f.pose)[static_cast<std::size_t>(wristIndex)].visibility >= opt_.min_visibility;
      bool anchor = false;
      if (bodyWrist && opt_.hand_depth == HandDepth::kBodyWrist) {
        anchor = true;
      } else if (bodyWrist && opt_.hand_depth == HandDepth::kAuto) {
        Vec2 c = Vec2::Zero();
        for (const Vec2& q : image) c += q;
        c /= static_cast<double>(image.size());
        double r2 = 0;
        for (const Vec2& q : image) r2 += (q - c).squaredNorm();
        anchor = std::sqrt(r2 / static_cast<double>(image.size())) < opt_.small_hand_px;
      }
      if (anchor) {
        const Vec3 wb = r.frame.pose->p[static_cast<std::size_t>(wristIndex)];
        const Vec3 wh = points[hand::kWrist];
        if (wb.z() < 0 && wh.z() < 0) {
          const Vec3 shift = (wb.z() / wh.z() - 1.0) * wh;  // the wrist along its ray to depth z_b
          for (Vec3& q : points) q += shift;
          (left ? r.left_depth_from_body : r.right_depth_from_body) = true;
        }
      }
      (left ? r.frame.left_hand : r.frame.right_hand) = WorldHand{points, true};
    } else {
      st = hp.pose.status;
      seed.reset();
    }
  }
  return r;
}

}  // namespace dqm::capture
