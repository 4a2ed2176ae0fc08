// dqmotion io: pose checks for readers and writers; see pose_values.hpp.
#include "dqm/io/pose_values.hpp"

#include <cmath>
#include <stdexcept>

#include "dqm/geometry/types.hpp"

namespace dqm::io {

namespace {

double maxAbsReal(const DualQuaternion& q) {
  return std::max(std::max(std::abs(q.real.x), std::abs(q.real.y)),
                  std::max(std::abs(q.real.z), std::abs(q.real.w)));
}

DualQuaternion scaled(const DualQuaternion& q) {
  const double m = maxAbsReal(q);
  if (m >= 0x1p-40 && m <= 0x1p40) return q;
  const int e = std::ilogb(m) + 1;  // m * 2^-e in [0.5, 1)
  DualQuaternion r;
  for (int i = 0; i < 8; ++i) r[i] = std::ldexp(q[i], -e);
  return r;
}

}  // namespace

std::string poseProblem(const DualQuaternion& q) {
  if (!q.finite()) return "a pose value is not finite";
  if (maxAbsReal(q) == 0.0) return "the real part Q of the pose is zero (not a pose)";
  if (!scaled(q).finite()) return "the pose's translation part is too large to represent";
  return {};
}

DualQuaternion safePose(const DualQuaternion& q, const std::string& what) {
  const std::string p = poseProblem(q);
  if (p.empty()) return scaled(q);
  if (q.finite() && maxAbsReal(q) == 0.0) throw DegeneratePose(what + ": " + p);
  throw std::invalid_argument(what + ": " + p);
}

}  // namespace dqm::io
