// Test helpers: one headless renderer per test executable, and color checks by property.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>

#include "dqm/render/renderer.hpp"

namespace dqm::render::testing {

/// The shared offscreen renderer, or nullptr (with the reason) when no GL context can be made.
inline OffscreenRenderer* renderer(std::string* why = nullptr) {
  static std::string reason;
  static std::unique_ptr<OffscreenRenderer> r = [] {
    try {
      return std::make_unique<OffscreenRenderer>();
    } catch (const RenderError& e) {
      reason = e.what();
      return std::unique_ptr<OffscreenRenderer>();
    }
  }();
  if (why) *why = reason;
  return r.get();
}

#define DQM_REQUIRE_GL(r)                                               \
  std::string why_;                                                     \
  auto* r = ::dqm::render::testing::renderer(&why_);                    \
  if (!r) GTEST_SKIP() << "no OpenGL context can be made: " << why_

/// True when c is `want` shaded by a factor k in [kmin, 1.05] (lighting scales colors), to within
/// tol per channel.
inline bool isShadeOf(Rgb c, Rgb want, double kmin = 0.45, double tol = 40) {
  const double w2 = double(want.r) * want.r + double(want.g) * want.g + double(want.b) * want.b;
  if (w2 == 0) return c.r < tol && c.g < tol && c.b < tol;
  const double k = (double(c.r) * want.r + double(c.g) * want.g + double(c.b) * want.b) / w2;
  if (k < kmin || k > 1.05) return false;
  return std::abs(c.r - k * want.r) < tol && std::abs(c.g - k * want.g) < tol &&
         std::abs(c.b - k * want.b) < tol;
}

/// Some pixel within `radius` of (x, y) is a shade of `want`.
inline bool colorNear(const Image& img, double x, double y, Rgb want, int radius = 2,
                       double kmin = 0.45) {
  const int cx = static_cast<int>(std::lround(x)), cy = static_cast<int>(std::lround(y));
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      const int px = cx + dx, py = cy + dy;
      if (px < 0 || py < 0 || px >= img.width || py >= img.height) continue;
      if (isShadeOf(img.at(px, py), want, kmin)) return true;
    }
  return false;
}

inline int countShade(const Image& img, Rgb want, double kmin = 0.45) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) n += isShadeOf(img.at(x, y), want, kmin) ? 1 : 0;
  return n;
}

}  // namespace dqm::render::testing
