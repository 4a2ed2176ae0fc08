// The shared camera options (camera_options.hpp).
#include "camera_options.hpp"

#include <cmath>
#include <cstdio>

#include "dqm/io/calibration_file.hpp"
#include "dqm/io/camera_settings.hpp"

namespace dqm::cli {

void addCameraOptions(CLI::App& app, CameraOptions& o) {
  char fovHelp[256];
  std::snprintf(fovHelp, sizeof fovHelp,
                "horizontal field of view of the camera in degrees when there is no calibration "
                "(default %g: a typical laptop webcam; docs/camera.md)",
                capture::kDefaultHorizontalFovDeg);
  auto* cal =
      app.add_option("--calibration", o.calibration,
                     "camera intrinsics from 'dqmotion calibrate' (.yaml or .json); scaled to "
                     "the input's size when it has the same aspect ratio")
          ->type_name("FILE");
  o.fov_option = app.add_option("--fov", o.fov, fovHelp)
                    ->type_name("DEG")
                    ->check(CLI::Validator(
                        [](std::string& s) -> std::string {
                          try {
                            std::size_t used = 0;
                            const double v = std::stod(s, &used);
                            if (used == s.size() && std::isfinite(v) && v > 0 && v < 180) return "";
                          } catch (const std::exception&) {
                          }
                          return "--fov " + s + ": a field of view in degrees, between 0 and 180";
                        },
                        "DEG in (0, 180)", "fov"));
  cal->excludes(o.fov_option);
}

void addFrameOptions(CLI::App& app, CameraOptions& o) {
  app.add_option("--frame", o.frame,
                 "frame of spatial poses: camera (metres, origin at the camera, x right, y up, z "
                 "toward the viewer; placed by PnP of the tracker's world landmarks: the default) "
                 "| pixels (design §3's W: source-image pixels with MediaPipe's relative depth) "
                 "(docs/camera_frame.md)")
      ->check(CLI::IsMember({"camera", "pixels"}));
  addCameraOptions(app, o);
}

io::CameraSettings settingsOf(const CameraOptions& o) {
  io::CameraSettings s;
  s.frame = o.frame;
  s.calibration = o.calibration;
  if (o.fovGiven() || o.fov != capture::kDefaultHorizontalFovDeg) s.fov = o.fov;  // given, or set by a caller
  return s;
}

io::FrameChoice resolveFrame(const CameraOptions& o, capture::Space space,
                             std::span<const capture::LandmarkFrame> frames) {
  return io::resolveFrame(settingsOf(o), space, frames);
}

capture::CameraIntrinsics resolveCamera(const CameraOptions& o, int width, int height) {
  return io::resolveCamera(settingsOf(o), width, height);
}

std::string cameraLine(const std::string& command, const capture::CameraIntrinsics& k) {
  return command + ": camera: " + capture::describe(k);
}

}  // namespace dqm::cli
