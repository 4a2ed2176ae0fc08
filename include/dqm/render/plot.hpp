// dqmotion render: line plots of joint coordinates / limb angles over time (OpenCV drawing).
// A Series is (t[i], v[i]) pairs; NaN values break the line (missing samples).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "dqm/geometry/dual_quaternion.hpp"
#include "dqm/render/drawing.hpp"
#include "dqm/render/image.hpp"

namespace dqm::render {

struct Series {
  std::string label;
  std::vector<double> t, v;
  Rgb color = colors::kContinuous;
  bool dashed = false;  ///< e.g. captured dashed, designed solid
};

struct Plot {
  std::string title, xlabel = "t (s)", ylabel;
  std::vector<Series> series;
  int width = 900, height = 540;
  bool white_background = true;
  /// A legend panel right of the data area listing every series (columns as the height needs);
  /// false: none (a figure of stacked panels shares one legend, see legendPanel()).
  bool legend = true;
};

/// "Nice" axis ticks covering [lo, hi] with about `target` intervals (Heckbert, "Nice numbers for
/// graph labels", Graphics Gems, 1990): step is 1, 2 or 5 times a power of ten.
std::vector<double> niceTicks(double lo, double hi, int target = 6);

/// Draw the plot: axes, ticks with labels, axis labels, title, one line per series, a legend.
/// Where the plot data area is: see plotArea(). Throws std::invalid_argument when a series' t and
/// v differ in length.
Image renderPlot(const Plot& plot);
/// The same plot as a vector drawing (renderPlot rasterises it; toSvg writes it as SVG).
Drawing plotDrawing(const Plot& plot);

/// The pixel rectangle (x0, y0, x1, y1) of the data area of a plot of this size.
std::array<int, 4> plotArea(const Plot& plot);

/// Images one below the other (left-aligned, white where an image is narrower).
Image stackImages(const std::vector<Image>& images);

/// Series for a pose sequence: x, y, z of the translations ("<prefix> x" ...) and, when
/// withAngle, the rotation angle in degrees ("<prefix> angle"); t = times (same length as poses).
std::vector<Series> poseSeries(const std::vector<RigidTransform>& poses,
                               const std::vector<double>& t, const std::string& prefix,
                               bool withAngle);

}  // namespace dqm::render
