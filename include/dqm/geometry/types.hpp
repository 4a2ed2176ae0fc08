// dqmotion geometry: shared vector/matrix types and errors.
// Vectors and matrices are Eigen's column vectors; matrices act on column vectors (p' = R p + d).
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>

namespace dqm {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;

/// Thrown when a pose cannot be interpreted: |Q| ~ 0 ("degenerate pose"), NaN or inf coordinates.
class DegeneratePose : public std::domain_error {
 public:
  explicit DegeneratePose(const std::string& what) : std::domain_error(what) {}
};

/// |Q|^2 at or below this is a degenerate pose (design §3: never a NaN, a clear error instead).
inline constexpr double kDegenerateNorm2 = 1e-24;

}  // namespace dqm
