#include "dqm/render/camera.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dqm::render {

std::optional<View> parseView(std::string_view name) {
  if (name == "front") return View::kFront;
  if (name == "side") return View::kSide;
  if (name == "top") return View::kTop;
  if (name == "iso") return View::kIso;
  return std::nullopt;
}

Vec3 OrbitCamera::eye() const {
  return target + distance * Vec3(std::cos(pitch) * std::sin(yaw), std::sin(pitch),
                                  std::cos(pitch) * std::cos(yaw));
}

Vec3 OrbitCamera::up() const {
  // d/dpitch of the eye direction: perpendicular to it and well defined at pitch = +-pi/2.
  return Vec3(-std::sin(pitch) * std::sin(yaw), std::cos(pitch), -std::sin(pitch) * std::cos(yaw));
}

Mat4 OrbitCamera::viewMatrix() const {
  // gluLookAt: rows are the eye basis (s, u, -f), then the translation.
  const Vec3 e = eye();
  const Vec3 f = (target - e).normalized();
  const Vec3 s = f.cross(up()).normalized();
  const Vec3 u = s.cross(f);
  Mat4 V = Mat4::Identity();
  V.block<1, 3>(0, 0) = s.transpose();
  V.block<1, 3>(1, 0) = u.transpose();
  V.block<1, 3>(2, 0) = -f.transpose();
  V(0, 3) = -s.dot(e);
  V(1, 3) = -u.dot(e);
  V(2, 3) = f.dot(e);
  return V;
}

Mat4 OrbitCamera::projectionMatrix(double aspect) const {
  // gluPerspective.
  const double n = std::max(distance * 1e-3, 1e-9), fa = distance * 100 + 1;
  const double f = 1.0 / std::tan(fovy / 2);
  Mat4 P = Mat4::Zero();
  P(0, 0) = f / aspect;
  P(1, 1) = f;
  P(2, 2) = (fa + n) / (n - fa);
  P(2, 3) = 2 * fa * n / (n - fa);
  P(3, 2) = -1;
  return P;
}

void OrbitCamera::frame(const Box3& box, View view, double aspect) {
  switch (view) {
    case View::kFront: yaw = 0; pitch = 0; break;
    case View::kSide: yaw = std::numbers::pi / 2; pitch = 0; break;
    case View::kTop: yaw = 0; pitch = std::numbers::pi / 2; break;
    case View::kIso: yaw = std::numbers::pi / 4; pitch = std::atan(1 / std::sqrt(2.0)); break;
  }
  if (box.isEmpty()) {
    target = Vec3::Zero();
    distance = 10;
  } else {
    target = box.center();
    double radius = 0.5 * box.diagonal().norm();
    if (!(radius > 0)) radius = 1;
    // The bounding sphere fits the narrower of the two fields of view (85 % of it).
    const double half = std::min(fovy / 2, std::atan(std::tan(fovy / 2) * aspect));
    distance = radius / std::sin(half) / 0.85;
  }
  setHome();
}

void OrbitCamera::orbit(double dx, double dy, double viewportHeight) {
  const double k = std::numbers::pi / std::max(viewportHeight, 1.0);
  yaw -= dx * k;
  pitch = std::clamp(pitch + dy * k, -std::numbers::pi / 2, std::numbers::pi / 2);
}

void OrbitCamera::pan(double dx, double dy, double viewportHeight) {
  // World length of one pixel at the target's depth.
  const double perPixel = 2 * distance * std::tan(fovy / 2) / std::max(viewportHeight, 1.0);
  const Vec3 f = (target - eye()).normalized();
  const Vec3 s = f.cross(up()).normalized();
  const Vec3 u = s.cross(f);
  target += (-dx * s + dy * u) * perPixel;
}

void OrbitCamera::zoom(double factor) {
  if (factor > 0 && std::isfinite(factor)) distance /= factor;
}

void OrbitCamera::setHome() { home_ = Placement{target, distance, yaw, pitch}; }

void OrbitCamera::reset() {
  if (!home_) return;
  target = home_->target;
  distance = home_->distance;
  yaw = home_->yaw;
  pitch = home_->pitch;
}

std::optional<Eigen::Vector2d> OrbitCamera::project(const Vec3& p, int width, int height) const {
  const Eigen::Vector4d c =
      projectionMatrix(static_cast<double>(width) / std::max(height, 1)) * viewMatrix() *
      Eigen::Vector4d(p.x(), p.y(), p.z(), 1);
  if (c.w() <= 0) return std::nullopt;
  const double nx = c.x() / c.w(), ny = c.y() / c.w();
  return Eigen::Vector2d((nx + 1) / 2 * width, (1 - ny) / 2 * height);
}

}  // namespace dqm::render
