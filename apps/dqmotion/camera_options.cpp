// The shared camera options (camera_options.hpp).
#include "camera_options.hpp"

#include <cmath>
#include <cstdio>

#include "dqm/io/calibration_file.hpp"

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
  o.fovOption = app.add_option("--fov", o.fov, fovHelp)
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
  cal->excludes(o.fovOption);
}

capture::CameraIntrinsics resolveCamera(const CameraOptions& o, int width, int height) {
  if (!o.calibration.empty()) return io::loadIntrinsics(o.calibration, width, height);
  capture::CameraIntrinsics k = capture::intrinsicsFromFov(width, height, o.fov);
  if (!o.fovGiven()) k.source += " (default)";
  return k;
}

std::string cameraLine(const std::string& command, const capture::CameraIntrinsics& k) {
  return command + ": camera: " + capture::describe(k);
}

}  // namespace dqm::cli
