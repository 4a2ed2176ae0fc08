// A spatial hand's key positions from the pause's 21 landmarks and the hand's recorded shape
// (issue 12 item 4; the method and its test are stated in hand_keys.hpp).
#include "dqm/capture/hand_keys.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>

#include "dqm/capture/body_pose.hpp"
#include "dqm/capture/camera_frame.hpp"
#include "dqm/capture/hand_pose.hpp"

namespace dqm::capture {

namespace {
constexpr double kCount = static_cast<double>(hand::kCount);

bool allFinite(const HandPoints21& p) {
  for (const Vec3& v : p)
    if (!v.allFinite()) return false;
  return true;
}
}  // namespace

RigidTransform fitRigid(const HandPoints21& a, const HandPoints21& b) {
  // Arun, Huang, Blostein (PAMI 1987) / Umeyama (PAMI 1991, eqns 39-42 without scale): R from the
  // SVD of the cross-covariance H = sum (b_i - cb)(a_i - ca)^T, det(R) forced to +1.
  Vec3 ca = Vec3::Zero(), cb = Vec3::Zero();
  for (std::size_t i = 0; i < a.size(); ++i) {
    ca += a[i];
    cb += b[i];
  }
  ca /= kCount;
  cb /= kCount;
  Mat3 H = Mat3::Zero();
  for (std::size_t i = 0; i < a.size(); ++i) H += (b[i] - cb) * (a[i] - ca).transpose();
  RigidTransform T;
  if (H.norm() > 0) {
    Eigen::JacobiSVD<Mat3> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Mat3 D = Mat3::Identity();
    if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) D(2, 2) = -1;
    T.R = svd.matrixU() * D * svd.matrixV().transpose();
  }
  T.d = cb - T.R * ca;
  return T;
}

std::optional<HandPoints21> HandShapeMean::add(const HandPoints21& p) {
  if (!allFinite(p)) return std::nullopt;
  if (n_ == 0) gauge_ = p;
  const RigidTransform T = fitRigid(p, gauge_);  // p -> the gauge (generalised Procrustes, one pass)
  HandPoints21 q;
  for (std::size_t i = 0; i < p.size(); ++i) {
    q[i] = T.apply(p[i]);
    sum_[i] += q[i];
  }
  ++n_;
  return q;
}

std::optional<HandPoints21> HandShapeMean::shape() const {
  if (n_ == 0) return std::nullopt;
  HandPoints21 s;
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = sum_[i] / static_cast<double>(n_);
  return s;
}

void PauseShapeSum::add(const HandPoints21& raw, const HandPoints21& aligned) {
  for (std::size_t i = 0; i < raw.size(); ++i) {
    sum_[i] += raw[i];
    aligned_sum_[i] += aligned[i];
    aligned_sum2_ += aligned[i].squaredNorm();
  }
  ++n_;
}

PauseShape PauseShapeSum::result() const {
  PauseShape r;
  r.n = n_;
  if (n_ == 0) return r;
  const double n = static_cast<double>(n_);
  double mean2 = 0;
  for (std::size_t i = 0; i < sum_.size(); ++i) {
    r.mean[i] = sum_[i] / n;
    mean2 += (aligned_sum_[i] / n).squaredNorm();
  }
  // Per-coordinate sample variance: (sum |q|^2 - n |mean|^2) / ((n - 1) 63).
  if (n_ > 1) r.scatter2 = std::max(0.0, (aligned_sum2_ - n * mean2) / ((n - 1) * 3 * kCount));
  return r;
}

bool shapeFits(const HandPoints21& shape, std::size_t shape_frames, const PauseShape& pause) {
  if (pause.n < 2 || shape_frames < 2 || !allFinite(shape) || !allFinite(pause.mean)) return false;
  const RigidTransform T = fitRigid(shape, pause.mean);
  double r2 = 0;
  for (std::size_t i = 0; i < shape.size(); ++i) r2 += (T.apply(shape[i]) - pause.mean[i]).squaredNorm();
  r2 /= 3 * kCount;
  // The shape test (hand_keys.hpp): residual against its expectation under "same shape".
  const double expected = pause.scatter2 * (1.0 / static_cast<double>(pause.n) + 1.0 / static_cast<double>(shape_frames)) *
                          (3 * kCount - 6) / (3 * kCount);
  // A floor for exact data (rounding only): 1e-6 of the shape's RMS radius, squared.
  Vec3 c = Vec3::Zero();
  for (const Vec3& v : shape) c += v;
  c /= kCount;
  double spread2 = 0;
  for (const Vec3& v : shape) spread2 += (v - c).squaredNorm();
  spread2 /= kCount;
  return r2 <= kShapeTestFactor * expected + 1e-12 * spread2;
}

std::optional<DualQuaternion> handKeyFromShape(const HandPoints21& shape, std::size_t shape_frames,
                                               const PauseShape& pause, Hand side,
                                               const DualQuaternion& sign_of) {
  if (!shapeFits(shape, shape_frames, pause)) return std::nullopt;
  RigidTransform F;
  try {
    F = handFrameSpatial(shape, side);  // design §3's rule on the recorded shape
  } catch (const DegeneratePose&) {
    return std::nullopt;
  }
  const RigidTransform T = fitRigid(shape, pause.mean);
  const RigidTransform K{T.R * F.R, T.R * F.d + T.d};  // key = T F
  return alignedTo(sign_of, dualQuatFromRigid(K));
}

std::optional<DualQuaternion> handKeyInC(const HandPoints21& shape_world, std::size_t shape_frames,
                                         const PauseShape& pause_world,
                                         const std::array<Eigen::Vector2d, hand::kCount>& mean_image,
                                         const CameraIntrinsics& k, const std::optional<RigidTransform>& seed,
                                         std::optional<double> wrist_z, Hand side, const DualQuaternion& sign_of) {
  if (!shapeFits(shape_world, shape_frames, pause_world)) return std::nullopt;
  for (const auto& q : mean_image)
    if (!q.allFinite()) return std::nullopt;
  const PnpResult pnp = solvePnP(shape_world, mean_image, k, seed);  // camera_frame.hpp
  if (!pnp.ok()) return std::nullopt;
  HandPoints21 p;
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = pnp.object_to_camera.apply(shape_world[i]);
  if (wrist_z && *wrist_z < 0 && p[hand::kWrist].z() < 0) {
    const Vec3 shift = (*wrist_z / p[hand::kWrist].z() - 1.0) * p[hand::kWrist];  // as CameraFramer
    for (Vec3& v : p) v += shift;
  }
  try {
    return alignedTo(sign_of, dualQuatFromRigid(handFrameSpatial(p, side)));  // design §3's rule in C
  } catch (const DegeneratePose&) {
    return std::nullopt;
  }
}

}  // namespace dqm::capture
