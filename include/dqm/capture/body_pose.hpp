// dqmotion capture: limb poses (math §4.2) and joint poses (math §4.1) from the body landmarks
// (design §3). Neither needs a visible hand.
//
// Limb: parent P_p, child P_c; V_init = (0, -1, 0) (hanging down in W); V_final = unit(P_c - P_p);
// s = unit(V_init x V_final); theta = atan2(|V_init x V_final|, V_init . V_final); Q from (s, theta)
// (math (4.6)); d = P_p. Parallel -> identity; antiparallel -> theta = pi about z.
// Planar mode zeroes z of both points first.
// Joint: identity rotation, d = the joint (planar: z = 0).
// Results are unit dual quaternions (Q0 = 1/2 d Q, math (2.7)).
#pragma once

#include "dqm/capture/body_parts.hpp"
#include "dqm/capture/status.hpp"
#include "dqm/capture/world.hpp"

namespace dqm::capture {

/// The limb rotation alone: the quaternion turning V_init = (0,-1,0) into unit(v) (design §3).
/// v must be non-zero and finite (throws DegeneratePose otherwise).
Quaternion limbRotation(const Vec3& v);
/// Limb pose from the parent and child points (already in W and, for planar, already flattened).
PoseResult limbPose(const Vec3& parent, const Vec3& child, const PoseOptions& opt = {});

/// Parent and child point of a limb in W (midpoints for the spine); nullopt-free: no checks.
Vec3 limbParent(const WorldPose& p, Limb l);
Vec3 limbChild(const WorldPose& p, Limb l);
/// Joint point in W.
Vec3 jointPoint(const WorldPose& p, Joint j);

/// Limb pose in one frame: kMissingPose / kLowVisibility / kNonFinite / kDegenerate or the pose.
PoseResult limbPose(const WorldFrame& f, Limb l, Space space, const PoseOptions& opt = {});
/// Joint pose in one frame (identity rotation, d = the joint).
PoseResult jointPose(const WorldFrame& f, Joint j, Space space, const PoseOptions& opt = {});

/// Any part: dispatches to handPose / limbPose / jointPose.
PoseResult partPose(const WorldFrame& f, const BodyPart& part, Space space,
                    const PoseOptions& opt = {});

}  // namespace dqm::capture
