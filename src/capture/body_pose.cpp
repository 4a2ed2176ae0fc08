// Limb poses (math §4.2, (4.2)-(4.6) with design §3's V_init) and joint poses (math §4.1, (4.1)).
#include "dqm/capture/body_pose.hpp"

#include "dqm/capture/hand_pose.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace dqm::capture {

namespace {
Vec3 mid(const WorldPose& p, const std::array<int, 2>& ix) {
  return 0.5 * (p.p[static_cast<std::size_t>(ix[0])] + p.p[static_cast<std::size_t>(ix[1])]);
}

// kOk when every landmark in `ix` is finite and visible enough.
FrameStatus check(const WorldPose& p, std::initializer_list<int> ix, const PoseOptions& opt) {
  for (int i : ix) {
    const auto k = static_cast<std::size_t>(i);
    if (!p.p[k].allFinite() || !std::isfinite(p.visibility[k])) return FrameStatus::kNonFinite;
  }
  for (int i : ix)
    if (!(p.visibility[static_cast<std::size_t>(i)] >= opt.min_visibility))
      return FrameStatus::kLowVisibility;
  return FrameStatus::kOk;
}

Vec3 flatten(Vec3 v, Space s) {
  if (s == Space::kPlanar) v.z() = 0;  // design §3: planar mode zeroes z
  return v;
}
}  // namespace

Quaternion limbRotation(const Vec3& v) {
  const double len = v.norm();
  if (!std::isfinite(len) || len <= 0) throw DegeneratePose("limbRotation: zero or non-finite limb");
  const Vec3 a(0, -1, 0);  // V_init, hanging down in W (design §3)
  const Vec3 b = v / len;  // V_final
  const Vec3 c = a.cross(b);
  const double s = c.norm();
  const double cosine = a.dot(b);
  if (s <= 1e-12) {
    // Parallel -> identity; antiparallel -> pi about z (design §3).
    return cosine > 0 ? Quaternion::identity() : Quaternion{0, 0, 1, 0};
  }
  const double theta = std::atan2(s, cosine);  // design §3 (robust form of math (4.5))
  const Vec3 axis = c / s;                    // math (4.4), normalised
  const double sh = std::sin(0.5 * theta);
  return {axis.x() * sh, axis.y() * sh, axis.z() * sh, std::cos(0.5 * theta)};  // math (4.6)
}

PoseResult limbPose(const Vec3& parent, const Vec3& child, const PoseOptions& opt) {
  if (!parent.allFinite() || !child.allFinite()) return PoseResult::fail(FrameStatus::kNonFinite);
  const Vec3 v = child - parent;
  if (!(v.norm() > opt.min_length)) return PoseResult::fail(FrameStatus::kDegenerate);
  // d = P_parent; Q0 = 1/2 d Q (math (2.7)).
  return PoseResult::of(dualQuatFromRotationTranslation(limbRotation(v), parent));
}

Vec3 limbParent(const WorldPose& p, Limb l) { return mid(p, info(l).parent); }
Vec3 limbChild(const WorldPose& p, Limb l) { return mid(p, info(l).child); }
Vec3 jointPoint(const WorldPose& p, Joint j) {
  return p.p[static_cast<std::size_t>(info(j).landmark)];
}

PoseResult limbPose(const WorldFrame& f, Limb l, Space space, const PoseOptions& opt) {
  if (!f.pose) return PoseResult::fail(FrameStatus::kMissingPose);
  const LimbInfo& li = info(l);
  const FrameStatus st =
      check(*f.pose, {li.parent[0], li.parent[1], li.child[0], li.child[1]}, opt);
  if (st != FrameStatus::kOk) return PoseResult::fail(st);
  return limbPose(flatten(limbParent(*f.pose, l), space), flatten(limbChild(*f.pose, l), space),
                  opt);
}

PoseResult jointPose(const WorldFrame& f, Joint j, Space space, const PoseOptions& opt) {
  if (!f.pose) return PoseResult::fail(FrameStatus::kMissingPose);
  const FrameStatus st = check(*f.pose, {info(j).landmark}, opt);
  if (st != FrameStatus::kOk) return PoseResult::fail(st);
  // math (4.1): no rotation, d = the joint.
  return PoseResult::of(
      dualQuatFromRotationTranslation(Quaternion::identity(), flatten(jointPoint(*f.pose, j), space)));
}

PoseResult partPose(const WorldFrame& f, const BodyPart& part, Space space,
                    const PoseOptions& opt) {
  switch (part.kind) {
    case PartKind::kHand: return handPose(f, part.hand(), space, opt);
    case PartKind::kJoint: return jointPose(f, part.joint(), space, opt);
    case PartKind::kLimb: return limbPose(f, part.limb(), space, opt);
  }
  return PoseResult::fail(FrameStatus::kMissingPose);
}

}  // namespace dqm::capture
