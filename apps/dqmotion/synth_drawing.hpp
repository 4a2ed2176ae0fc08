// dqmotion synthesize: the drawings of a linkage (issue 18 item 4). One 2D canvas of primitives
// in drawing units (y up), written as SVG text or rasterised (OpenCV imgproc, anti-aliased) into
// 8-bit BGR frames for a PNG or the --animate video. Planar linkages are drawn in their plane;
// spherical ones as an orthographic view of the unit sphere their axes pierce.
#pragma once

#include <Eigen/Core>

#include <array>
#include <span>
#include <string>
#include <vector>

#include "dqm/synthesis/planar.hpp"
#include "dqm/capture/body_parts.hpp"
#include "dqm/synthesis/spherical.hpp"

#if DQM_HAVE_VIDEO
#include <opencv2/core/mat.hpp>
#endif

namespace dqm::cli {

using capture::Rgb;  // the one color type (capture/body_parts.hpp)

/// Primitives in drawing units, y up. Widths and radii in pixels.
struct Canvas {
  struct Line {
    Eigen::Vector2d a, b;
    Rgb color;
    double width = 1;
    bool dashed = false;
    double opacity = 1;
  };
  struct Dot {
    Eigen::Vector2d c;
    double radius = 4;
    Rgb fill, stroke;
    bool square = false;
  };
  struct Text {
    Eigen::Vector2d p;
    std::string text;
  };
  std::vector<Line> lines;
  std::vector<Dot> dots;
  std::vector<Text> texts;
  std::string title;
  Eigen::Vector2d lo = Eigen::Vector2d::Zero(), hi = Eigen::Vector2d::Ones();  ///< the view

  void line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, Rgb c, double w = 1,
            bool dashed = false, double opacity = 1) {
    lines.push_back({a, b, c, w, dashed, opacity});
  }
  void polyline(const std::vector<Eigen::Vector2d>& p, Rgb c, double w = 1, double opacity = 1) {
    for (std::size_t i = 1; i < p.size(); ++i) line(p[i - 1], p[i], c, w, false, opacity);
  }
  /// The view: the primitives' bounds plus a 10 % margin, square units.
  void fitView();
};

/// The pixel size of a canvas `width` wide (height by the view's aspect, at least 2).
std::array<int, 2> canvasSize(const Canvas& c, int width);
std::string toSvg(const Canvas& c, int width = 800);
#if DQM_HAVE_VIDEO
/// The canvas rasterised into a w x h BGR frame (the view fitted, centred).
cv::Mat toImage(const Canvas& c, int w, int h);
#endif

// ---- what is drawn --------------------------------------------------------------------------

/// The planar four-bar at every key (its reached pose), the keys' frames (x red, y green) and
/// numbers, the coupler curve of the frame's origin.
Canvas planarDrawing(const synthesis::Evaluation& e, std::span<const synthesis::PlanarPose> keys);
/// The planar four-bar at one coupler pose over the faint keys and coupler curve; the view is
/// `view` (lo, hi) so the frames of a video stay put.
Canvas planarFrame(const synthesis::Evaluation& e, std::span<const synthesis::PlanarPose> keys,
                   const synthesis::PlanarPose& pose, const std::string& caption);

/// A spherical view: orthographic, looking at the sphere from the direction of the mean fixed
/// axis. The linkage's great-circle arcs at every key, the keys' moving axes, the crank circle.
Canvas sphericalDrawing(const synthesis::SphericalEvaluation& e,
                        std::span<const Eigen::Matrix3d> keys);
Canvas sphericalFrame(const synthesis::SphericalEvaluation& e,
                      std::span<const Eigen::Matrix3d> keys, const Eigen::Matrix3d& rotation,
                      const std::string& caption);

}  // namespace dqm::cli
