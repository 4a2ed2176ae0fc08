// dqmotion render: the orbit camera of the 3D view (orbit, pan, zoom, reset, chosen view).
//
// Scene coordinates are the fixed frame W (design §3: x right, y up, z toward the camera). The eye
// sits at target + distance * (cos(pitch) sin(yaw), sin(pitch), cos(pitch) cos(yaw)); yaw = pitch
// = 0 is the front view (looking down -z, as the video is seen). Matrices act on column vectors
// and follow OpenGL's conventions (right-handed eye space, clip z in [-1, 1]).
// Pixel coordinates: x right, y DOWN, origin at the top-left corner of the viewport.
#pragma once

#include <optional>
#include <string_view>

#include <Eigen/Geometry>

#include "dqm/geometry/types.hpp"

namespace dqm::render {

using Box3 = Eigen::AlignedBox3d;

enum class View { kFront, kSide, kTop, kIso };
/// "front", "side", "top", "iso"; std::nullopt otherwise.
std::optional<View> parseView(std::string_view name);

class OrbitCamera {
 public:
  Vec3 target = Vec3::Zero();
  double distance = 1000;
  double yaw = 0;    ///< radians about +y
  double pitch = 0;  ///< radians, clamped to [-pi/2, pi/2]
  double fovy = 0.7853981633974483;  ///< vertical field of view, radians (45 degrees)

  /// The eye position and the up vector (the derivative of the eye direction along pitch, so the
  /// top view is well defined).
  Vec3 eye() const;
  Vec3 up() const;
  Mat4 viewMatrix() const;
  /// Perspective projection (gluPerspective); near/far from the distance.
  Mat4 projectionMatrix(double aspect) const;

  /// Point the camera at a view direction and frame the box (fills ~85 % of the viewport).
  void frame(const Box3& box, View view, double aspect);
  /// Orbit by a mouse drag of (dx, dy) pixels in a viewport of height h (a drag across the
  /// viewport turns by pi).
  void orbit(double dx, double dy, double viewportHeight);
  /// Pan so that the point under the cursor follows a drag of (dx, dy) pixels.
  void pan(double dx, double dy, double viewportHeight);
  /// Zoom: distance /= factor (factor > 1 moves closer).
  void zoom(double factor);
  /// Remember the current placement as the home placement; reset() goes back to it.
  void setHome();
  void reset();

  /// Project a W point to pixels of a width x height viewport; std::nullopt behind the eye.
  std::optional<Eigen::Vector2d> project(const Vec3& p, int width, int height) const;

 private:
  struct Placement {
    Vec3 target;
    double distance, yaw, pitch;
  };
  std::optional<Placement> home_;
};

}  // namespace dqm::render
