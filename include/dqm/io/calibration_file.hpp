// dqmotion io: the camera calibration file (issue 12 item 1; docs/camera.md), written by
// `dqmotion calibrate` and read by every command that takes `--calibration FILE`.
//
// Two spellings of one flat record, chosen by the extension (.yaml / .yml or .json):
//
//   # dqmotion camera calibration (docs/camera.md)
//   dqmotion_calibration: 1
//   image_width: 640
//   image_height: 480
//   fx: 800.21
//   fy: 800.05
//   cx: 329.87
//   cy: 235.12
//   distortion: [-0.0998, 0.0012, 0.0001, -0.0002, -0.004]  # k1, k2, p1, p2, k3 (OpenCV's order)
//   rms_px: 0.041
//   views: 15
//   frames: 15
//   board: 9x6
//   square_mm: 20
//
// JSON holds the same keys in one object ("board": "9x6", "distortion": [ ... ]). The YAML reader
// reads this subset only (no OpenCV here: the io layer does not depend on it): one `key: value` per
// line, `#` comments, an optional `---` / `%YAML` header, numbers, a flow list `[a, b, ...]`, plain
// or quoted strings; anything else (nesting, block lists, anchors) is an error naming the line.
// Required: image_width, image_height, fx, fy, cx, cy, distortion (4 or 5 numbers; k3 = 0 when
// 4). The rest is optional; unknown keys are ignored (later versions may add some); a key given
// twice is an error in YAML (JSON keeps the last). Numbers are written in their shortest round-trip
// form (number_format.hpp).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "dqm/capture/camera_model.hpp"

namespace dqm::io {

/// What a calibration file holds.
struct CalibrationRecord {
  capture::CameraIntrinsics intrinsics;       ///< width/height: the image size calibrated
  std::optional<double> rms_px;               ///< RMS reprojection error over the views, pixels
  std::optional<int> views;                   ///< views (frames with the board) used
  std::optional<long> frames;                 ///< frames looked at
  std::optional<int> board_cols, board_rows;  ///< the board's INNER corners (OpenCV patternSize)
  std::optional<double> square_mm;            ///< the board's square size
};

enum class CalibrationFormat { kYaml, kJson };

/// The format for a file name: .yaml / .yml -> YAML, .json -> JSON (case-insensitive); nullopt
/// for any other extension.
std::optional<CalibrationFormat> calibrationFormatFor(const std::filesystem::path& p);

/// The file's text. Throws std::invalid_argument when the intrinsics are invalid
/// (capture::intrinsicsProblem) or a number is not finite.
std::string formatCalibration(const CalibrationRecord& r, CalibrationFormat format);
/// Parses a calibration file's text; `file` names it in errors. Throws ParseError (file, line,
/// field, what is wrong) for anything malformed, missing or out of range (invalid intrinsics).
CalibrationRecord parseCalibration(std::string_view text, const std::string& file,
                                   CalibrationFormat format);

/// Writes `r` to `path` atomically (atomic_file.hpp), in the format of its extension. Throws
/// std::invalid_argument for another extension or invalid intrinsics, OutputBusy /
/// std::runtime_error when it cannot be written (the old file is then kept).
void writeCalibrationFile(const std::filesystem::path& path, const CalibrationRecord& r);
/// Reads a calibration file (format by its extension; another extension: JSON when the text starts
/// with '{', else YAML). Throws ParseError naming the file.
CalibrationRecord readCalibrationFile(const std::filesystem::path& path);

/// "calibration FILE (rms R px, N views)" (the parts the record has).
std::string calibrationSource(const std::filesystem::path& path, const CalibrationRecord& r);

/// The intrinsics of a calibration file, their source set by calibrationSource.
capture::CameraIntrinsics loadIntrinsics(const std::filesystem::path& path);
/// The same, for images of width x height: scaled when the file is for another size of the same
/// aspect ratio (capture::scaledTo); another aspect ratio is a ParseError naming the file and both
/// sizes ("calibrated for 640x480 images, the input is 1280x720 ...").
capture::CameraIntrinsics loadIntrinsics(const std::filesystem::path& path, int width, int height);

}  // namespace dqm::io
