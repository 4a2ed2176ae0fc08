#include "dqm/geometry/pose_distance.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dqm {

Biquaternion biquaternion(const DualQuaternion& pose, double R) {
  if (!(R > 0) || !std::isfinite(R)) throw std::invalid_argument("poseDistance: R must be > 0");
  const DualQuaternion u = pose.normalized();
  const Vec3 d = translation(u);
  const double n = std::sqrt(4 * R * R + d.squaredNorm());
  const Quaternion D{d.x() / n, d.y() / n, d.z() / n, 2 * R / n};  // math (3.5)
  return {D * u.real, D.conjugate() * u.real};                     // math (3.4), (3.6)
}

double poseDistance(const Biquaternion& a, const Biquaternion& b) {
  // math (3.7), for Q2 and for -Q2 (design §3: sign-invariant)
  const double plus = (a.G - b.G).norm2() + (a.H - b.H).norm2();
  const double minus = (a.G + b.G).norm2() + (a.H + b.H).norm2();
  return std::sqrt(std::min(plus, minus));
}

double poseDistance(const DualQuaternion& a, const DualQuaternion& b, double R) {
  return poseDistance(biquaternion(a, R), biquaternion(b, R));
}

}  // namespace dqm
