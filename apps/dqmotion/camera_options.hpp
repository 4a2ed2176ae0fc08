// dqmotion CLI: the camera options shared by every command that places poses in the camera frame
// (issue 12 items 1 and 8): `--calibration FILE` (from `dqmotion calibrate`) or `--fov DEG` (a
// horizontal field of view; without either, capture::kDefaultHorizontalFovDeg). A command adds
// them to its subcommand and, once it knows the image size, resolves them to the intrinsics:
//
//   auto a = std::make_shared<Args>();               // Args holds a CameraOptions `camera`
//   addCameraOptions(app, a->camera);                 // in the Registrar's setup
//   ...
//   const auto k = resolveCamera(a->camera, width, height);   // in the handler
//   std::cerr << cameraLine("capture", k) << "\n";   // every output says which intrinsics it used
//
// resolveCamera throws io::ParseError (exit 2 in main) for a malformed calibration file or one for
// another aspect ratio; a file for another size of the same aspect ratio is scaled (the line
// says so).
#pragma once

#include <optional>
#include <span>
#include <string>

#include <CLI/CLI.hpp>

#include "dqm/capture/camera_model.hpp"
#include "dqm/capture/landmarks.hpp"
#include "dqm/capture/status.hpp"
#include "dqm/io/camera_settings.hpp"

namespace dqm::cli {

struct CameraOptions {
  std::string frame;                               ///< --frame camera | pixels ("" = default)
  std::string calibration;                         ///< --calibration FILE ("" = none)
  double fov = capture::kDefaultHorizontalFovDeg;  ///< --fov DEG
  CLI::Option* fov_option = nullptr;                ///< set by addCameraOptions
  /// True when --fov was given on the command line.
  bool fovGiven() const { return fov_option != nullptr && fov_option->count() > 0; }
};

/// Adds `--calibration FILE` and `--fov DEG` (mutually exclusive; DEG in (0, 180), else a usage
/// error) to `app`, writing into `o` (which must outlive the parse).
void addCameraOptions(CLI::App& app, CameraOptions& o);
/// Adds `--frame camera|pixels` as well as the camera options (commands that capture poses).
void addFrameOptions(CLI::App& app, CameraOptions& o);

/// The options as io::CameraSettings (the one rule: io/camera_settings.hpp).
io::CameraSettings settingsOf(const CameraOptions& o);

/// --frame for a capture of `space` from `frames`: io::resolveFrame (the camera frame is the
/// default for spatial capture when the frames carry world landmarks, else pixels with a note).
io::FrameChoice resolveFrame(const CameraOptions& o, capture::Space space,
                         std::span<const capture::LandmarkFrame> frames);

/// The intrinsics for images of width x height: the calibration file's (io::loadIntrinsics,
/// scaled to this size) or the field of view's; the source says which ("calibration FILE (rms R
/// px, N views)", "fov 70 deg", "fov 60 deg (default)").
capture::CameraIntrinsics resolveCamera(const CameraOptions& o, int width, int height);

/// "<command>: camera: <capture::describe(k)>", the line every command prints once.
std::string cameraLine(const std::string& command, const capture::CameraIntrinsics& k);

}  // namespace dqm::cli
