// dqmotion capture: the pinhole camera model with lens distortion (issue 12 item 1;
// docs/camera.md). Pure code: no I/O, no OpenCV. The calibration file is read by
// io/calibration_file.hpp and made by vision/calibration.hpp (`dqmotion calibrate`).
//
// Coordinates. Pixels (u, v): OpenCV's convention, u right, v down, the centre of the top-left
// pixel at (0, 0). Camera points (x, y, z): OpenCV's camera frame, x right, y down, z forward
// (the viewing direction), so a visible point has z > 0. design §3's camera frame C (x right, y up,
// z toward the viewer) is the same frame turned half a turn about x: toFrameC / fromFrameC.
//
// Model (OpenCV calib3d docs, "Camera Calibration and 3D Reconstruction": the pinhole model with
// Brown-Conrady distortion, coefficients ordered k1, k2, p1, p2, k3):
//   x' = x / z, y' = y / z,  r^2 = x'^2 + y'^2
//   x'' = x' (1 + k1 r^2 + k2 r^4 + k3 r^6) + 2 p1 x' y' + p2 (r^2 + 2 x'^2)
//   y'' = y' (1 + k1 r^2 + k2 r^4 + k3 r^6) + p1 (r^2 + 2 y'^2) + 2 p2 x' y'
//   u = fx x'' + cx,  v = fy y'' + cy
//
// Intrinsics without a calibration: a horizontal field of view, square pixels, the principal
// point at the image centre and no distortion (pinhole: fx = (w/2) / tan(fov/2), Hartley &
// Zisserman, Multiple View Geometry, 2nd ed., §6.1). The default, kDefaultHorizontalFovDeg = 60
// deg, is a typical laptop webcam: data sheets give the DIAGONAL field of view, 68-78 deg (e.g.
// Microsoft LifeCam HD-3000 68.5, LifeCam Cinema 73, Logitech C920 78), which is about 57-70 deg
// horizontal at 4:3 or 16:9 (users measure 53 deg for the HD-3000); 60 deg horizontal is 67 deg
// diagonal at 16:9 and 72 deg at 4:3. A wrong FOV scales every depth by one factor,
// tan(fov_true/2) / tan(fov/2) (about 12% for 6 deg off); calibrate for metric accuracy.
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>

#include "dqm/geometry/types.hpp"

namespace dqm::capture {

/// The horizontal field of view assumed for a camera without a calibration (see the file comment).
inline constexpr double kDefaultHorizontalFovDeg = 60.0;

/// Pinhole intrinsics with OpenCV's five distortion coefficients, for one image size.
struct CameraIntrinsics {
  double fx = 0, fy = 0;  ///< focal lengths, pixels
  double cx = 0, cy = 0;  ///< principal point, pixels (see the file comment for the convention)
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;  ///< distortion, in OpenCV's order
  int width = 0, height = 0;                      ///< the image size these intrinsics are for
  /// Where they came from, for every output to say: "calibration FILE (rms R px, N views)" or
  /// "fov D deg" / "fov D deg (default)".
  std::string source;

  bool hasDistortion() const { return k1 != 0 || k2 != 0 || p1 != 0 || p2 != 0 || k3 != 0; }
};

/// Intrinsics from a horizontal field of view in degrees (0 < fov < 180): fx = fy =
/// (w/2) / tan(fov/2), cx = w/2, cy = h/2, no distortion; source "fov D deg". Throws
/// std::invalid_argument for a size <= 0 or a fov outside (0, 180).
CameraIntrinsics intrinsicsFromFov(int width, int height,
                                   double horizontal_fov_deg = kDefaultHorizontalFovDeg);

/// The horizontal field of view of `k` in degrees: 2 atan((w/2) / fx) (pinhole, distortion
/// ignored).
double horizontalFovDeg(const CameraIntrinsics& k);

/// True when w1 x h1 and w2 x h2 have the same aspect ratio within `tolerance` (relative), e.g.
/// 1920x1080 and 640x360; 1920x1088 (a 16-row padded 1080p) also counts as 16:9.
bool sameAspectRatio(int w1, int h1, int w2, int h2, double tolerance = 0.01);

/// `k` for the image size width x height of the same aspect ratio: fx, cx scale by width / k.width,
/// fy, cy by height / k.height (continuous pixel coordinates; the half-pixel shift of OpenCV's
/// pixel-centre origin is ignored, at most |s - 1| / 2 px); distortion is unchanged (it acts on
/// normalised coordinates). The source gains " scaled from WxH". Throws std::invalid_argument
/// (naming both sizes) for another aspect ratio or a size <= 0. The same size returns `k`
/// unchanged.
CameraIntrinsics scaledTo(const CameraIntrinsics& k, int width, int height);

/// What is wrong with `k`, or nullopt: width and height > 0; fx, fy finite and > 0; cx in
/// [0, width], cy in [0, height]; the distortion coefficients finite.
std::optional<std::string> intrinsicsProblem(const CameraIntrinsics& k);
/// Throws std::invalid_argument with intrinsicsProblem(k) when there is one.
void validate(const CameraIntrinsics& k);

/// OpenCV's distortion of normalised coordinates (x', y') -> (x'', y'') (see the file comment).
Eigen::Vector2d distortNormalized(const CameraIntrinsics& k, const Eigen::Vector2d& xy);
/// The inverse of distortNormalized by fixed-point iteration (as OpenCV's undistortPoints), to
/// 1e-12 or 100 iterations. Exact (no iteration) when `k` has no distortion.
Eigen::Vector2d undistortNormalized(const CameraIntrinsics& k, const Eigen::Vector2d& xy);

/// The pixel of camera point p (z > 0), with distortion. Throws std::domain_error for z <= 0.
Eigen::Vector2d project(const CameraIntrinsics& k, const Vec3& p);
/// The pixel of camera point p by the plain pinhole (no distortion): (fx x/z + cx, fy y/z + cy).
Eigen::Vector2d projectPinhole(const CameraIntrinsics& k, const Vec3& p);
/// The normalised undistorted ray (x/z, y/z, 1) through pixel `uv` (distortion removed).
Vec3 unprojectRay(const CameraIntrinsics& k, const Eigen::Vector2d& uv);
/// The camera point at depth z (> 0) seen at pixel `uv`: z * unprojectRay(k, uv). project() of
/// it gives `uv` back.
Vec3 unproject(const CameraIntrinsics& k, const Eigen::Vector2d& uv, double z);
/// The inverse of projectPinhole: the point at depth z through `uv`, distortion ignored.
Vec3 unprojectPinhole(const CameraIntrinsics& k, const Eigen::Vector2d& uv, double z);

/// OpenCV camera frame (x right, y down, z forward) -> design §3's camera frame C (x right, y up,
/// z toward the viewer): (x, -y, -z). Its own inverse.
inline Vec3 toFrameC(const Vec3& p) {
  return {p.x(), -p.y(), -p.z()};
}
inline Vec3 fromFrameC(const Vec3& p) {
  return {p.x(), -p.y(), -p.z()};
}

/// One line for outputs: "<source>: fx 800.0 fy 800.0 cx 320.0 cy 240.0 px, 640x480[, distortion
/// k1 .. k3]".
std::string describe(const CameraIntrinsics& k);

}  // namespace dqm::capture
