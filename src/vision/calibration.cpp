// Camera calibration from a chessboard (calibration.hpp).
#include "dqm/vision/calibration.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace dqm::vision {
namespace {

std::string boardText(const CalibrationOptions& o) {
  return std::to_string(o.board_cols) + "x" + std::to_string(o.board_rows);
}

// The views used: all when there are at most `max` of them, else `max` spread evenly (the first
// and the last included), so a long video's calibration sees its whole range of poses.
std::vector<std::size_t> spread(std::size_t n, std::size_t max) {
  std::vector<std::size_t> idx;
  if (n <= max) {
    for (std::size_t i = 0; i < n; ++i) idx.push_back(i);
    return idx;
  }
  for (std::size_t i = 0; i < max; ++i)
    idx.push_back(max == 1 ? 0
                           : static_cast<std::size_t>(
                                 std::llround(static_cast<double>(i) * static_cast<double>(n - 1) /
                                              static_cast<double>(max - 1))));
  return idx;
}

}  // namespace

void CalibrationOptions::validate() const {
  if (board_cols < 2 || board_rows < 2 || board_cols * board_rows < 6)
    throw std::invalid_argument(
        "board " + boardText(*this) +
        ": needs at least 2 inner corners each way (e.g. 9x6 for 10x7 squares)");
  if (!std::isfinite(square_mm) || square_mm <= 0)
    throw std::invalid_argument("square size " + std::to_string(square_mm) +
                                " mm: must be positive");
  if (every < 1)
    throw std::invalid_argument("--every " + std::to_string(every) + ": must be at least 1");
  if (min_views < 1 || max_views < min_views)
    throw std::invalid_argument("--max-views " + std::to_string(max_views) + ": must be at least " +
                                std::to_string(std::max(1, min_views)));
}

std::optional<std::vector<cv::Point2f>> findChessboard(const cv::Mat& image, int cols, int rows) {
  if (image.empty()) return std::nullopt;
  cv::Mat gray;
  if (image.channels() == 3)
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4)
    cv::cvtColor(image, gray, cv::COLOR_BGRA2GRAY);
  else
    gray = image;
  const cv::Size pattern(cols, rows);
  // Large frames: detect on a copy at most 1280 px wide/high (detection time grows with the area),
  // then refine on the full image.
  const int longest = std::max(gray.cols, gray.rows);
  const double scale = longest > 1280 ? 1280.0 / longest : 1.0;
  cv::Mat small = gray;
  if (scale < 1) cv::resize(gray, small, cv::Size(), scale, scale, cv::INTER_AREA);
  std::vector<cv::Point2f> corners;
  const int flags =
      cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK;
  if (!cv::findChessboardCorners(small, pattern, corners, flags)) return std::nullopt;
  if (scale < 1)
    for (auto& c : corners) c *= 1.0 / scale;
  // cornerSubPix's search window: at most 0.4 of the smallest corner spacing so that it holds one
  // corner only (OpenCV's samples use 11x11 half-size, too large for small boards), 2..11 px.
  double spacing = 1e9;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const auto& p = corners[static_cast<std::size_t>(r * cols + c)];
      if (c + 1 < cols)
        spacing = std::min<double>(
            spacing, cv::norm(p - corners[static_cast<std::size_t>(r * cols + c + 1)]));
      if (r + 1 < rows)
        spacing = std::min<double>(
            spacing, cv::norm(p - corners[static_cast<std::size_t>((r + 1) * cols + c)]));
    }
  const int half = std::clamp(static_cast<int>(spacing * 0.4), 2, 11);
  cv::cornerSubPix(gray, corners, cv::Size(half, half), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 50, 1e-3));
  return corners;
}

std::vector<cv::Point3f> chessboardCorners(int cols, int rows, double square_mm) {
  std::vector<cv::Point3f> grid;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      grid.emplace_back(static_cast<float>(c * square_mm), static_cast<float>(r * square_mm), 0.f);
  return grid;
}

CalibrationResult calibrateViews(const std::vector<std::vector<cv::Point2f>>& views, int width,
                                 int height, const CalibrationOptions& options) {
  if (views.empty()) throw std::invalid_argument("calibration: no views");
  const auto grid = chessboardCorners(options.board_cols, options.board_rows, options.square_mm);
  std::vector<std::vector<cv::Point3f>> objects(views.size(), grid);
  cv::Mat K, dist;
  std::vector<cv::Mat> rvecs, tvecs;
  double rms = 0;
  try {
    // OpenCV calib3d docs: calibrateCamera (Zhang 2000, then Levenberg-Marquardt over all views),
    // the 5-coefficient model k1 k2 p1 p2 k3
    rms = cv::calibrateCamera(
        objects, views, cv::Size(width, height), K, dist, rvecs, tvecs, 0,
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-12));
  } catch (const cv::Exception& e) {
    throw std::invalid_argument(std::string("calibration failed: ") + e.what());
  }
  CalibrationResult r;
  auto& k = r.intrinsics;
  k.width = width;
  k.height = height;
  k.fx = K.at<double>(0, 0);
  k.fy = K.at<double>(1, 1);
  k.cx = K.at<double>(0, 2);
  k.cy = K.at<double>(1, 2);
  const auto d = [&](int i) {
    return i < static_cast<int>(dist.total()) ? dist.at<double>(i) : 0.0;
  };
  k.k1 = d(0);
  k.k2 = d(1);
  k.p1 = d(2);
  k.p2 = d(3);
  k.k3 = d(4);
  r.rms_px = rms;
  r.views = static_cast<int>(views.size());
  char buf[96];
  std::snprintf(buf, sizeof buf, "calibration (rms %.3g px, %d views)", rms, r.views);
  k.source = buf;
  if (auto problem = capture::intrinsicsProblem(k))
    throw std::invalid_argument("calibration failed: " + *problem +
                                " (the views are too few or too alike)");
  return r;
}

CalibrationResult calibrate(FrameSource& source, const CalibrationOptions& options,
                            const CalibrationProgress& progress, const CalibrationStop& stop) {
  options.validate();
  const bool live = source.kind() == SourceKind::kCamera;
  std::vector<std::vector<cv::Point2f>> found;
  std::vector<std::int64_t> foundFrames;
  cv::Size size;
  long read = 0, looked = 0;
  Frame frame;
  while ((!stop || !stop()) && source.next(frame)) {
    if (read++ % options.every != 0) continue;
    if (frame.bgr.empty()) continue;
    if (size.empty()) {
      size = frame.bgr.size();
    } else if (frame.bgr.size() != size) {
      throw MediaError(source.name(),
                       "frame " + std::to_string(frame.index) + " is " +
                           std::to_string(frame.bgr.cols) + "x" + std::to_string(frame.bgr.rows) +
                           ", the first was " + std::to_string(size.width) + "x" +
                           std::to_string(size.height) + ": a calibration needs one image size");
    }
    ++looked;
    if (auto corners = findChessboard(frame.bgr, options.board_cols, options.board_rows)) {
      found.push_back(std::move(*corners));
      foundFrames.push_back(frame.index);
    }
    if (progress) progress(looked, static_cast<int>(found.size()));
    if (live && static_cast<int>(found.size()) >= options.max_views) break;
  }
  if (looked == 0) throw MediaError(source.name(), "no frames could be read");
  if (static_cast<int>(found.size()) < options.min_views) {
    const std::string board = "a " + boardText(options) + " chessboard (inner corners)";
    if (found.empty())
      throw ChessboardNotFound(
          source.name() + ": no " + boardText(options) +
          " chessboard (inner corners) found in any of the " + std::to_string(looked) +
          (looked == 1 ? " frame" : " frames") +
          " looked at (check --board: a board of 10x7 squares has 9x6 inner corners)");
    throw ChessboardNotFound(source.name() + ": " + board + " found in only " +
                             std::to_string(found.size()) + " of the " + std::to_string(looked) +
                             " frames looked at; at least " + std::to_string(options.min_views) +
                             " views are needed");
  }
  std::vector<std::vector<cv::Point2f>> views;
  std::vector<std::int64_t> viewFrames;
  for (std::size_t i : spread(found.size(), static_cast<std::size_t>(options.max_views))) {
    views.push_back(found[i]);
    viewFrames.push_back(foundFrames[i]);
  }
  CalibrationResult r = calibrateViews(views, size.width, size.height, options);
  r.views_found = static_cast<int>(found.size());
  r.frames = looked;
  r.view_frames = std::move(viewFrames);
  return r;
}

}  // namespace dqm::vision
