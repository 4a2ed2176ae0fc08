#include "dqm/render/scene.hpp"

#include <algorithm>
#include <cmath>

namespace dqm::render {

Box3 Scene::bounds() const {
  Box3 box;  // empty
  for (const auto& layer : layers)
    for (const auto& p : layer.poses) box.extend(p.d);
  for (const auto& line : lines)
    for (const auto& p : line.points) box.extend(p);
  return box;
}

double Scene::effectiveGlyphLength() const {
  const double size = std::clamp(object_size, 0.01, 1.0);
  if (glyph_length > 0) return glyph_length * size;
  const Box3 b = bounds();
  double diag = b.isEmpty() ? 0 : b.diagonal().norm();
  if (!(diag > 0)) diag = 1;  // a single pose: unit glyphs
  return 0.1 * diag * size;
}

std::vector<std::size_t> densityIndices(std::size_t n, double density) {
  std::vector<std::size_t> out;
  if (n == 0) return out;
  const double d = std::isfinite(density) ? std::clamp(density, 0.0, 1.0) : 1.0;
  const std::size_t m =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(static_cast<double>(n) * d)));
  if (m == 1) return {0};
  out.reserve(m);
  for (std::size_t j = 0; j < m; ++j)
    out.push_back(static_cast<std::size_t>(
        std::llround(static_cast<double>(j) * static_cast<double>(n - 1) / static_cast<double>(m - 1))));
  return out;
}

std::vector<RigidTransform> toRigid(const std::vector<DualQuaternion>& poses) {
  std::vector<RigidTransform> out;
  out.reserve(poses.size());
  for (const auto& q : poses) out.push_back(rigidFromDualQuat(q));
  return out;
}

}  // namespace dqm::render
