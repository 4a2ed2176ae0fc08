// dqmotion capture: one landmark frame converted into the fixed frame W (design §3).
//
// W: right-handed, units = pixels of the source image, origin at the image centre, x right, y up,
// z toward the camera. X = (x - 0.5) w, Y = (0.5 - y) h, Z = -z w (landmarks.hpp toWorld()).
// Hand landmark z is relative to the hand's wrist; the pose wrist's z (pose landmark 15 for the
// left hand, 16 for the right) is added first, so hand and body share one depth origin (the hips).
// Arrays are indexed by MediaPipe's landmark indices (pose::Index, hand::Index).
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "dqm/capture/landmarks.hpp"
#include "dqm/geometry/types.hpp"

namespace dqm::capture {

struct WorldPose {
  std::array<Vec3, pose::kCount> p;             ///< positions in W (px)
  std::array<double, pose::kCount> visibility;  ///< MediaPipe visibility, copied
};

struct WorldHand {
  std::array<Vec3, hand::kCount> p;  ///< positions in W (px)
  /// True when the pose wrist's z was added (design §3). False when the frame had no pose: z is then
  /// relative to the hand's own wrist, so the hand's depth (not its orientation) is unknown.
  bool depth_from_pose = false;
};

struct WorldFrame {
  double t = 0;
  std::int64_t frame = 0;
  int width = 0, height = 0;
  std::optional<WorldPose> pose;
  std::optional<WorldHand> left_hand, right_hand;
};

/// design §3 conversion of a whole frame. Non-finite input is converted as is (NaN stays NaN);
/// the pose functions check finiteness of the landmarks they use.
WorldFrame toWorld(const LandmarkFrame& f);

/// Inverse of toWorld() for one point: W -> MediaPipe normalised (x, y, z) (for tests and overlays).
inline Vec3 toNormalized(const Vec3& P, int width, int height) {
  return {P.x() / width + 0.5, 0.5 - P.y() / height, -P.z() / width};
}

}  // namespace dqm::capture
