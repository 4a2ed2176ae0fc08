// dqmotion capture: the hand's moving frame M as a task position (design §3, math §3.1).
//
// Right hand, spatial: origin d = P9 (middle MCP); j = unit(P10 - P9); i = unit of the part of
// (P5 - P9) orthogonal to j; k = i x j; R = [i j k]. Left hand: the mirror of the rule,
// i = unit of the part of (P9 - P5) orthogonal to j, so a mirrored left hand gives the mirrored
// frame M R M (M = diag(-1, 1, 1)).
// Planar (both hands): d = (P0x, P0y, 0); j = unit of the image-plane projection of P9 - P0;
// R = rotation about z taking y to j (math (3.2)-(3.3)).
// With the palm facing the camera and fingers up, R = I in every case.
// Results are unit dual quaternions (Q0 = 1/2 d Q, math (2.7)).
#pragma once

#include "dqm/capture/body_parts.hpp"
#include "dqm/capture/status.hpp"
#include "dqm/capture/world.hpp"
#include "dqm/geometry/dual_quaternion.hpp"

namespace dqm::capture {

/// Spatial hand frame from 21 hand landmarks in W.
PoseResult handPoseSpatial(const std::array<Vec3, hand::kCount>& p, Hand side,
                           const PoseOptions& opt = {});
/// Planar hand frame from 21 hand landmarks in W (only x and y are used).
PoseResult handPosePlanar(const std::array<Vec3, hand::kCount>& p, const PoseOptions& opt = {});

/// The hand's task position in one frame: kMissingHand without the hand, kMissingDepth for a
/// spatial hand without body landmarks (unless opt.allow_hand_without_pose).
PoseResult handPose(const WorldFrame& f, Hand side, Space space, const PoseOptions& opt = {});

/// The rigid transform (R, d) of the same frame, for callers that want the matrix directly.
/// Throws DegeneratePose when handPoseSpatial would not give kOk.
RigidTransform handFrameSpatial(const std::array<Vec3, hand::kCount>& p, Hand side,
                                const PoseOptions& opt = {});

}  // namespace dqm::capture
