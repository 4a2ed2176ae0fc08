// The hand's moving frame M (design §3, math §3.1, (3.2)-(3.3)).
#include "dqm/capture/hand_pose.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace dqm::capture {

namespace {
bool finite(const Vec3& v) { return v.allFinite(); }

struct Frame {
  FrameStatus status = FrameStatus::kOk;
  Mat3 R = Mat3::Identity();
};

// design §3 spatial hand frame: j = unit(P10 - P9); i = unit((P5 - P9) orthogonalised to j)
// (mirrored for the left hand); k = i x j; R = [i j k].
Frame spatialFrame(const std::array<Vec3, hand::kCount>& p, Hand side, const PoseOptions& opt) {
  const Vec3& p5 = p[hand::kIndexMcp];
  const Vec3& p9 = p[hand::kMiddleMcp];
  const Vec3& p10 = p[hand::kMiddlePip];
  if (!finite(p5) || !finite(p9) || !finite(p10)) return {FrameStatus::kNonFinite, {}};
  const Vec3 u = p10 - p9;
  const double ulen = u.norm();
  if (!(ulen > opt.min_length)) return {FrameStatus::kDegenerate, {}};
  const Vec3 j = u / ulen;
  const Vec3 v = side == Hand::kRight ? Vec3(p5 - p9) : Vec3(p9 - p5);
  const double vlen = v.norm();
  if (!(vlen > opt.min_length)) return {FrameStatus::kDegenerate, {}};
  const Vec3 vperp = v - v.dot(j) * j;  // Gram-Schmidt
  const double plen = vperp.norm();
  if (!(plen > opt.min_sine * vlen)) return {FrameStatus::kDegenerate, {}};  // collinear
  const Vec3 i = vperp / plen;
  const Vec3 k = i.cross(j);
  Frame f;
  f.R.col(0) = i;
  f.R.col(1) = j;
  f.R.col(2) = k;
  return f;
}
}  // namespace

PoseResult handPoseSpatial(const std::array<Vec3, hand::kCount>& p, Hand side,
                           const PoseOptions& opt) {
  const Frame f = spatialFrame(p, side, opt);
  if (f.status != FrameStatus::kOk) return PoseResult::fail(f.status);
  // d = P9 (design §3); Q0 = 1/2 d Q (math (2.7)).
  return PoseResult::of(dualQuatFromRigid(f.R, p[hand::kMiddleMcp]));
}

RigidTransform handFrameSpatial(const std::array<Vec3, hand::kCount>& p, Hand side,
                                const PoseOptions& opt) {
  const Frame f = spatialFrame(p, side, opt);
  if (f.status != FrameStatus::kOk)
    throw DegeneratePose(std::string("handFrameSpatial: ") + std::string(toString(f.status)));
  return {f.R, p[hand::kMiddleMcp]};
}

PoseResult handPosePlanar(const std::array<Vec3, hand::kCount>& p, const PoseOptions& opt) {
  const Vec3& p0 = p[hand::kWrist];
  const Vec3& p9 = p[hand::kMiddleMcp];
  if (!std::isfinite(p0.x()) || !std::isfinite(p0.y()) || !std::isfinite(p9.x()) ||
      !std::isfinite(p9.y()))
    return PoseResult::fail(FrameStatus::kNonFinite);
  // design §3 planar: j = unit of the image-plane projection of P9 - P0.
  const double ux = p9.x() - p0.x(), uy = p9.y() - p0.y();
  const double len = std::hypot(ux, uy);
  if (!(len > opt.min_length)) return PoseResult::fail(FrameStatus::kDegenerate);
  const double jx = ux / len, jy = uy / len;
  // Rotation about z by theta takes (0,1) to (-sin theta, cos theta) = j (math (3.2)).
  const double theta = std::atan2(-jx, jy);
  const Quaternion q{0, 0, std::sin(0.5 * theta), std::cos(0.5 * theta)};
  return PoseResult::of(dualQuatFromRotationTranslation(q, Vec3(p0.x(), p0.y(), 0.0)));
}

PoseResult handPose(const WorldFrame& f, Hand side, Space space, const PoseOptions& opt) {
  const auto& h = side == Hand::kRight ? f.right_hand : f.left_hand;
  if (!h) return PoseResult::fail(FrameStatus::kMissingHand);
  if (space == Space::kPlanar) return handPosePlanar(h->p, opt);
  if (!h->depth_from_pose && !opt.allow_hand_without_pose)
    return PoseResult::fail(FrameStatus::kMissingDepth);
  return handPoseSpatial(h->p, side, opt);
}

}  // namespace dqm::capture
