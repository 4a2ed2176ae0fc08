// dqmotion render: a 2D vector drawing (figures for papers): lines, polylines, rectangles,
// circles, polygons and text, rasterised to an Image (OpenCV) or written as SVG, so a figure's PNG
// and SVG show the same thing.
// Coordinates: pixels, x right, y DOWN, origin at the top-left corner (as SVG and Image).
// Items are drawn in order (painter's algorithm: a 3D figure sorts them far to near first).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "dqm/render/color.hpp"
#include "dqm/render/image.hpp"

namespace dqm::render {

using Point2d = std::array<double, 2>;

enum class Anchor { kStart, kMiddle, kEnd };  ///< text alignment about its x (SVG text-anchor)

struct DrawItem {
  enum class Kind { kPolyline, kPolygon, kRect, kCircle, kText };
  Kind kind = Kind::kPolyline;
  std::vector<Point2d>
      points;  ///< Polyline / Polygon vertices; Rect: two corners; Circle/Text: one
  Rgb color = colors::kBlack;
  double width = 1;     ///< stroke width (px); Circle: radius
  bool filled = false;  ///< Rect / Circle / Polygon filled (else outlined)
  bool dashed = false;  ///< Polyline: 10 px drawn, 6 px skipped
  bool round_caps = false;
  // Text
  std::string text;
  double size = 12;  ///< text height (px, of a capital letter)
  Anchor anchor = Anchor::kStart;
  bool vertical = false;  ///< rotated 90 degrees counter-clockwise (reads bottom to top)
  bool bold = false;
};

struct Drawing {
  int width = 0, height = 0;
  Rgb background = colors::kWhite;
  bool fill_background = true;  ///< false: transparent (an overlay over a raster picture)
  std::vector<DrawItem> items;

  void line(Point2d a, Point2d b, Rgb c, double w = 1, bool dashed = false);
  void polyline(std::vector<Point2d> pts, Rgb c, double w = 1, bool dashed = false);
  void rect(Point2d a, Point2d b, Rgb c, bool filled, double w = 1);
  void circle(Point2d c, double r, Rgb col, bool filled = true);
  void polygon(std::vector<Point2d> pts, Rgb c);
  void text(Point2d at, std::string s, double size, Rgb c, Anchor a = Anchor::kStart,
            bool bold = false, bool vertical = false);
  /// Append `other` translated by (dx, dy).
  void place(const Drawing& other, double dx, double dy);
};

/// Width (px) of `text` at cap height `size`, as rasterize() draws it (OpenCV's Hershey simplex).
double textWidth(const std::string& text, double size);

/// Draw the items over `base` (same size; its pixels kept where nothing is drawn), or over the
/// background when base is empty. Throws std::invalid_argument when base has another size.
Image rasterize(const Drawing& d, const Image& base = Image());

/// A standalone SVG 1.1 document (UTF-8; text XML-escaped; numbers with 2 decimals).
std::string toSvg(const Drawing& d);

/// Drawings one below the other (left-aligned), and side by side (top-aligned); the first one's
/// background.
Drawing stackDrawings(const std::vector<Drawing>& parts);
Drawing besideDrawings(const Drawing& left, const Drawing& right);

/// A legend entry: a line swatch (dashed or solid) in `color`, then the label.
struct LegendEntry {
  std::string label;
  Rgb color;
  bool dashed = false;
};

/// A legend panel `height` px high listing EVERY entry: rows of 18 px in as many columns as the
/// height needs, each column as wide as its longest label; its width follows. `title` above.
Drawing legendPanel(const std::vector<LegendEntry>& entries, int height, Rgb foreground,
                    Rgb background, const std::string& title = "");

}  // namespace dqm::render
