// dqmotion vision: camera calibration from a chessboard (issue 12 item 1; `dqmotion calibrate`,
// docs/camera.md).
//
// Each frame looked at (every N-th frame of the source) is searched for the board's inner-corner
// grid (OpenCV cv::findChessboardCorners with adaptive threshold, normalisation and the fast
// check, then cv::cornerSubPix refinement); the frames where it is found are the views, and
// cv::calibrateCamera (Zhang, "A flexible new technique for camera calibration", PAMI 2000; OpenCV
// calib3d docs) fits fx, fy, cx, cy and the five distortion coefficients k1 k2 p1 p2 k3 to them.
// A finite source (video, folder) is read to its end and, when more views than max_views were
// found, max_views of them spread evenly over the sequence are used; a camera stops when it has
// max_views views. The board is given by its INNER corners (OpenCV's patternSize: a board of 10x7
// squares has 9x6); the square size only sets the units of the board poses, not the intrinsics.
#pragma once

#include <opencv2/core.hpp>

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "dqm/capture/camera_model.hpp"
#include "dqm/vision/source.hpp"

namespace dqm::vision {

struct CalibrationOptions {
  int board_cols = 9, board_rows = 6;  ///< inner corners per row and per column
  double square_mm = 25;               ///< the side of one square
  int every = 1;                       ///< look at every N-th frame (1 = all)
  int max_views = 40;                  ///< at most this many views go into calibrateCamera
  int min_views = 3;                   ///< fewer views found than this is an error
  /// Throws std::invalid_argument for a board under 2x2 (or 3x3 total), a square <= 0, every < 1,
  /// max_views < min_views or min_views < 1.
  void validate() const;
};

struct CalibrationResult {
  capture::CameraIntrinsics intrinsics;   ///< source "calibration (rms R px, N views)"
  double rms_px = 0;                      ///< RMS reprojection error over every corner of the views
  int views = 0;                          ///< views used by calibrateCamera
  int views_found = 0;                    ///< frames where the board was found (>= views)
  long frames = 0;                        ///< frames looked at
  std::vector<std::int64_t> view_frames;  ///< the frame numbers of the views used
};

/// The board was not found in enough frames. An invalid_argument (bad input, CLI exit 2); the
/// message names the input, the board and in how many frames it was looked for.
class ChessboardNotFound : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The inner corners of a cols x rows board in `image` (8-bit, 1 or 3 channels), refined to
/// sub-pixel accuracy, row by row; nullopt when the board is not (wholly) visible.
std::optional<std::vector<cv::Point2f>> findChessboard(const cv::Mat& image, int cols, int rows);

/// The board's corner grid in its own plane (z = 0), square_mm apart, in the order of
/// findChessboard.
std::vector<cv::Point3f> chessboardCorners(int cols, int rows, double square_mm);

/// cv::calibrateCamera over `views` (corner lists of findChessboard) of image size w x h.
/// Throws std::invalid_argument when there are fewer than 1 view or the fit fails.
CalibrationResult calibrateViews(const std::vector<std::vector<cv::Point2f>>& views, int width,
                                 int height, const CalibrationOptions& options);

/// Called after each frame looked at: (frames looked at, views found so far).
using CalibrationProgress = std::function<void(long frames, int views)>;
/// Stops the loop early when it returns true (checked once per frame; e.g. SIGINT).
using CalibrationStop = std::function<bool()>;

/// Looks at the frames of `source`, finds the board and calibrates (see the file comment).
/// Throws ChessboardNotFound when fewer than min_views views are found ("INPUT: no 9x6 chessboard
/// (inner corners) found in any of the 120 frames looked at ..."), MediaError when no frame can be
/// read or the frames change size, and whatever the source throws.
CalibrationResult calibrate(FrameSource& source, const CalibrationOptions& options,
                            const CalibrationProgress& progress = {},
                            const CalibrationStop& stop = {});

}  // namespace dqm::vision
