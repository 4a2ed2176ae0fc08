// dqmotion io: the one check every pose passes on its way into or out of a file (issue 19).
//
// A dual quaternion Q + eps Q0 is homogeneous: (lambda Q, lambda Q0), lambda != 0, is the same
// pose (math (2.13) divides by Q.Q; design §3). So a pose whose numbers are finite but too
// large or too small to square — Q = (1e200, 0, 0, 1e200), whose Q.Q overflows to inf and
// normalises to 0 — is scaled first, by a power of two (exact), so that max|Q_i| lies in
// [0.5, 1). Only an exactly zero Q or a non-finite number is refused.
#pragma once

#include <string>

#include "dqm/geometry/dual_quaternion.hpp"

namespace dqm::io {

/// Why `q` cannot be a pose ("" when it can): a non-finite number, or a zero real part Q.
/// Also refused: a pose whose dual part overflows when Q is scaled to a safe size.
std::string poseProblem(const DualQuaternion& q);

/// `q`, scaled by a power of two when max|Q_i| is outside [2^-40, 2^40] (the same pose, see the
/// file comment), so that normalising and converting it cannot overflow or underflow. Throws
/// DegeneratePose for a zero Q and std::invalid_argument for a non-finite number, both
/// "<what>: <poseProblem>".
DualQuaternion safePose(const DualQuaternion& q, const std::string& what = "pose");

}  // namespace dqm::io
