// The pinhole camera model with OpenCV's distortion (camera_model.hpp).
#include "dqm/capture/camera_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

namespace dqm::capture {
namespace {

std::string sizeText(int w, int h) {
  return std::to_string(w) + "x" + std::to_string(h);
}

std::string fmt(double v, const char* spec = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, spec, v);
  return buf;
}

constexpr double deg2rad(double d) {
  return d * std::numbers::pi / 180.0;
}

}  // namespace

CameraIntrinsics intrinsicsFromFov(int width, int height, double horizontalFovDeg) {
  if (width <= 0 || height <= 0)
    throw std::invalid_argument("image size " + sizeText(width, height) + ": must be positive");
  if (!std::isfinite(horizontalFovDeg) || horizontalFovDeg <= 0 || horizontalFovDeg >= 180)
    throw std::invalid_argument("field of view " + fmt(horizontalFovDeg) +
                                " deg: must be between 0 and 180 (exclusive)");
  CameraIntrinsics k;
  k.width = width;
  k.height = height;
  // pinhole: fx = (w/2) / tan(fov/2) (Hartley & Zisserman §6.1); square pixels: fy = fx
  k.fx = (width / 2.0) / std::tan(deg2rad(horizontalFovDeg) / 2.0);
  k.fy = k.fx;
  k.cx = width / 2.0;  // principal point at the image centre
  k.cy = height / 2.0;
  k.source = "fov " + fmt(horizontalFovDeg) + " deg";
  return k;
}

double horizontalFovDeg(const CameraIntrinsics& k) {
  // pinhole: fov = 2 atan((w/2) / fx)
  return 2.0 * std::atan((k.width / 2.0) / k.fx) * 180.0 / std::numbers::pi;
}

bool sameAspectRatio(int w1, int h1, int w2, int h2, double tolerance) {
  if (w1 <= 0 || h1 <= 0 || w2 <= 0 || h2 <= 0) return false;
  const double a1 = static_cast<double>(w1) / h1, a2 = static_cast<double>(w2) / h2;
  return std::abs(a1 - a2) <= tolerance * std::max(a1, a2);
}

CameraIntrinsics scaledTo(const CameraIntrinsics& k, int width, int height) {
  if (width == k.width && height == k.height) return k;
  if (width <= 0 || height <= 0)
    throw std::invalid_argument("image size " + sizeText(width, height) + ": must be positive");
  if (!sameAspectRatio(k.width, k.height, width, height))
    throw std::invalid_argument("the intrinsics are for " + sizeText(k.width, k.height) +
                                " images, these are " + sizeText(width, height) +
                                " (another aspect ratio): calibrate at this size");
  // pinhole: pixel coordinates scale with the image, u' = u * w'/w, v' = v * h'/h
  const double sx = static_cast<double>(width) / k.width;
  const double sy = static_cast<double>(height) / k.height;
  CameraIntrinsics s = k;
  s.fx *= sx;
  s.cx *= sx;
  s.fy *= sy;
  s.cy *= sy;
  s.width = width;
  s.height = height;
  s.source += " scaled from " + sizeText(k.width, k.height);
  return s;
}

std::optional<std::string> intrinsicsProblem(const CameraIntrinsics& k) {
  if (k.width <= 0 || k.height <= 0)
    return "image size " + sizeText(k.width, k.height) + " is not positive";
  if (!std::isfinite(k.fx) || !std::isfinite(k.fy) || k.fx <= 0 || k.fy <= 0)
    return "focal lengths fx " + fmt(k.fx) + ", fy " + fmt(k.fy) + " must be finite and positive";
  if (!std::isfinite(k.cx) || !std::isfinite(k.cy) || k.cx < 0 || k.cx > k.width || k.cy < 0 ||
      k.cy > k.height)
    return "principal point (" + fmt(k.cx) + ", " + fmt(k.cy) + ") is not inside the " +
           sizeText(k.width, k.height) + " image";
  for (double d : {k.k1, k.k2, k.p1, k.p2, k.k3})
    if (!std::isfinite(d)) return "a distortion coefficient is not finite";
  return std::nullopt;
}

void validate(const CameraIntrinsics& k) {
  if (auto p = intrinsicsProblem(k)) throw std::invalid_argument("camera intrinsics: " + *p);
}

Eigen::Vector2d distortNormalized(const CameraIntrinsics& k, const Eigen::Vector2d& xy) {
  // OpenCV calib3d docs: distortion model (radial k1 k2 k3, tangential p1 p2)
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y;
  const double radial = 1 + r2 * (k.k1 + r2 * (k.k2 + r2 * k.k3));
  return {x * radial + 2 * k.p1 * x * y + k.p2 * (r2 + 2 * x * x),
          y * radial + k.p1 * (r2 + 2 * y * y) + 2 * k.p2 * x * y};
}

Eigen::Vector2d undistortNormalized(const CameraIntrinsics& k, const Eigen::Vector2d& xy) {
  if (!k.hasDistortion()) return xy;
  // Fixed-point iteration x = (x'' - tangential(x)) / radial(x), as OpenCV's undistortPoints
  // (calib3d undistort.dispatch.cpp, cvUndistortPointsInternal).
  Eigen::Vector2d p = xy;
  for (int i = 0; i < 100; ++i) {
    const double x = p.x(), y = p.y();
    const double r2 = x * x + y * y;
    const double radial = 1 + r2 * (k.k1 + r2 * (k.k2 + r2 * k.k3));
    const double dx = 2 * k.p1 * x * y + k.p2 * (r2 + 2 * x * x);
    const double dy = k.p1 * (r2 + 2 * y * y) + 2 * k.p2 * x * y;
    const Eigen::Vector2d next{(xy.x() - dx) / radial, (xy.y() - dy) / radial};
    const double step = (next - p).norm();
    p = next;
    if (step < 1e-12) break;
  }
  return p;
}

Eigen::Vector2d projectPinhole(const CameraIntrinsics& k, const Vec3& p) {
  // pinhole: u = fx x/z + cx, v = fy y/z + cy
  return {k.fx * p.x() / p.z() + k.cx, k.fy * p.y() / p.z() + k.cy};
}

Eigen::Vector2d project(const CameraIntrinsics& k, const Vec3& p) {
  if (!(p.z() > 0))
    throw std::domain_error("project: the point is not in front of the camera (z <= 0)");
  // OpenCV calib3d docs: u = fx x'' + cx, v = fy y'' + cy with (x'', y'') the distorted x/z, y/z
  const Eigen::Vector2d d = distortNormalized(k, {p.x() / p.z(), p.y() / p.z()});
  return {k.fx * d.x() + k.cx, k.fy * d.y() + k.cy};
}

Vec3 unprojectRay(const CameraIntrinsics& k, const Eigen::Vector2d& uv) {
  // inverse pinhole: x'' = (u - cx) / fx, y'' = (v - cy) / fy, then the distortion removed
  const Eigen::Vector2d n =
      undistortNormalized(k, {(uv.x() - k.cx) / k.fx, (uv.y() - k.cy) / k.fy});
  return {n.x(), n.y(), 1.0};
}

Vec3 unproject(const CameraIntrinsics& k, const Eigen::Vector2d& uv, double z) {
  return z * unprojectRay(k, uv);
}

Vec3 unprojectPinhole(const CameraIntrinsics& k, const Eigen::Vector2d& uv, double z) {
  // inverse pinhole: x = z (u - cx) / fx, y = z (v - cy) / fy
  return {z * (uv.x() - k.cx) / k.fx, z * (uv.y() - k.cy) / k.fy, z};
}

std::string describe(const CameraIntrinsics& k) {
  std::string s = (k.source.empty() ? std::string("intrinsics") : k.source) + ": fx " +
                  fmt(k.fx, "%.1f") + " fy " + fmt(k.fy, "%.1f") + " cx " + fmt(k.cx, "%.1f") +
                  " cy " + fmt(k.cy, "%.1f") + " px, " + sizeText(k.width, k.height);
  if (k.hasDistortion())
    s += ", distortion k1 " + fmt(k.k1, "%.4g") + " k2 " + fmt(k.k2, "%.4g") + " p1 " +
         fmt(k.p1, "%.4g") + " p2 " + fmt(k.p2, "%.4g") + " k3 " + fmt(k.k3, "%.4g");
  return s;
}

}  // namespace dqm::capture
