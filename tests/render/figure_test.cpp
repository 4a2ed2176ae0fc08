// Figures for papers (issue 15): the vector Drawing (raster and SVG agree on what is drawn), the
// legend panel lists every entry inside the picture, plots as SVG, and 3D figures: projection
// agreeing with the camera, depth order, the camera framed on everything drawn (nothing touches
// the border), the legend's colors those of the layers drawn.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "dqm/geometry/quaternion.hpp"
#include "dqm/render/drawing.hpp"
#include "dqm/render/figure.hpp"
#include "dqm/render/plot.hpp"
#include "render/gl_support.hpp"
#include "render/svg_check.hpp"

using namespace dqm;
using namespace dqm::render;
using dqm::render::testing::elementsNamed;
using dqm::render::testing::hexColor;
using dqm::render::testing::parseXml;
using dqm::render::testing::XmlElement;

namespace {
std::vector<XmlElement> parsed(const std::string& svg) {
  std::vector<XmlElement> all;
  std::string why;
  EXPECT_TRUE(parseXml(svg, all, &why)) << why;
  return all;
}
std::set<std::string> texts(const std::vector<XmlElement>& all) {
  std::set<std::string> out;
  for (const auto& e : elementsNamed(all, "text")) out.insert(e.text);
  return out;
}
std::vector<std::string> jointNames() {
  std::vector<std::string> n;
  for (const auto& j : kJointColors) n.emplace_back(j.name);
  return n;
}
/// Every pixel on the picture's outer `band` pixels is `bg`.
bool borderIs(const Image& img, Rgb bg, int band = 2) {
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const bool edge = x < band || y < band || x >= img.width - band || y >= img.height - band;
      if (edge && img.at(x, y) != bg) return false;
    }
  return true;
}
/// A limb hanging from a moving shoulder: cylinders whose far ends lie outside the translations'
/// bounding box (what clipped demo table_4_2_spine).
std::vector<RigidTransform> swingingLimb(int n) {
  std::vector<RigidTransform> out;
  for (int i = 0; i < n; ++i) {
    const double a = -1.2 + 2.4 * i / (n - 1);
    RigidTransform T;
    T.R = Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix();
    T.d = Vec3(100.0 * i / (n - 1), 0, 0);
    out.push_back(T);
  }
  return out;
}
}  // namespace

TEST(Drawing, SvgIsWellFormedAndEscapesText) {
  Drawing d;
  d.width = 200;
  d.height = 100;
  d.line({1, 2}, {50, 60}, colors::kBezier, 2, true);
  d.rect({10, 10}, {40, 30}, colors::kBlack, false);
  d.circle({100, 50}, 4, colors::kBSplineApprox);
  d.polygon({{0, 0}, {10, 0}, {5, 8}}, colors::kScrew);
  d.text({20, 80}, "a < b & c > \"d\" 'e'", 10, colors::kBlack, Anchor::kMiddle, true, true);
  const auto all = parsed(toSvg(d));
  ASSERT_FALSE(all.empty());
  EXPECT_EQ(all.front().name, "svg");
  EXPECT_EQ(all.front().attrs.at("width"), "200");
  EXPECT_EQ(texts(all).count("a < b & c > \"d\" 'e'"), 1u);
  EXPECT_EQ(elementsNamed(all, "polyline").at(0).attrs.at("stroke"), hexColor(colors::kBezier));
  EXPECT_EQ(elementsNamed(all, "polyline").at(0).attrs.count("stroke-dasharray"), 1u);
  EXPECT_EQ(elementsNamed(all, "polygon").size(), 1u);
  EXPECT_TRUE(elementsNamed(all, "image").empty());  // vector, never an embedded picture
  // The parser is strict: a broken document is refused.
  std::vector<XmlElement> junk;
  EXPECT_FALSE(parseXml("<svg><g></svg>", junk));
  EXPECT_FALSE(parseXml("<svg a=\"1\">x & y</svg>", junk));
}

TEST(Drawing, RasterBackgroundAndOverlay) {
  Drawing d;
  d.width = 64;
  d.height = 48;
  d.background = colors::kBlack;
  d.rect({10, 10}, {20, 20}, colors::kBezier, true);
  const Image img = rasterize(d);
  EXPECT_EQ(img.at(0, 0), colors::kBlack);
  EXPECT_EQ(img.at(15, 15), colors::kBezier);
  // Over a base picture: its pixels kept where nothing is drawn.
  const Image base(64, 48, colors::kBSplineApprox);
  const Image over = rasterize(d, base);
  EXPECT_EQ(over.at(0, 0), colors::kBSplineApprox);
  EXPECT_EQ(over.at(15, 15), colors::kBezier);
  EXPECT_THROW(rasterize(d, Image(10, 10)), std::invalid_argument);
}

TEST(Legend, ListsEveryEntryInsideThePanel) {
  std::vector<LegendEntry> e;
  for (const auto& j : kJointColors) e.push_back({std::string(j.name), j.color, false});
  for (int height : {600, 200, 90}) {  // tall: one column; short: several
    const Drawing panel = legendPanel(e, height, colors::kBlack, colors::kWhite);
    std::set<std::string> seen;
    for (const auto& it : panel.items) {
      if (it.kind != DrawItem::Kind::kText) continue;
      seen.insert(it.text);
      EXPECT_LE(it.points[0][0] + textWidth(it.text, it.size), panel.width + 1e-9)
          << it.text << " h " << height;
      EXPECT_LE(it.points[0][1], panel.height) << it.text << " h " << height;
      EXPECT_GE(it.points[0][1] - it.size, 0) << it.text;
    }
    for (const auto& n : jointNames()) EXPECT_EQ(seen.count(n), 1u) << n << " h " << height;
    if (height == 90) {  // 4 rows a column: 4 columns, each about as wide as the widest label
      EXPECT_GE(panel.width,
                3 * legendPanel({e[0]}, height, colors::kBlack, colors::kWhite).width - 60);
    }
  }
}

TEST(PlotFigure, ThirteenJointsAllInTheLegendPngAndSvg) {
  Plot p;
  p.title = "joints";
  p.ylabel = "x (px, frame W)";
  p.width = 700;
  p.height = 300;  // short: the legend needs columns
  for (std::size_t k = 0; k < kJointColors.size(); ++k) {
    Series s;
    s.label = std::string(kJointColors[k].name);
    s.color = kJointColors[k].color;
    for (int i = 0; i < 20; ++i) {
      s.t.push_back(i / 10.0);
      s.v.push_back(double(k) * 10 + i);
    }
    p.series.push_back(s);
  }
  const auto all = parsed(toSvg(plotDrawing(p)));
  const auto t = texts(all);
  for (const auto& n : jointNames()) EXPECT_EQ(t.count(n), 1u) << n;
  EXPECT_EQ(t.count("joints"), 1u);
  EXPECT_EQ(t.count("x (px, frame W)"), 1u);
  // Each series' polyline in its color, and its legend swatch in the same color.
  for (const auto& j : kJointColors) {
    int lines = 0;
    for (const auto& e : elementsNamed(all, "polyline"))
      lines += e.attrs.at("stroke") == hexColor(j.color) ? 1 : 0;
    EXPECT_GE(lines, 2) << j.name;  // the data and the swatch
  }
  // Nothing of the legend leaves the picture; the PNG is the same size with a white background.
  for (const auto& it : plotDrawing(p).items)
    if (it.kind == DrawItem::Kind::kText) {
      EXPECT_LE(it.points[0][0] + (it.anchor == Anchor::kStart ? textWidth(it.text, it.size) : 0),
                p.width)
          << it.text;
    }
  const Image img = renderPlot(p);
  EXPECT_EQ(img.width, 700);
  EXPECT_EQ(img.at(1, 1), colors::kWhite);
  p.white_background = false;
  EXPECT_EQ(renderPlot(p).at(1, 1), colors::kBlack);
}

TEST(SceneDrawing, PointsWhereTheCameraProjectsThemFarFirst) {
  Scene s;
  PoseLayer near, far;
  near.name = "near";
  far.name = "far";
  near.glyph = far.glyph = Glyph::kPoint;
  near.color = colors::kBezier;
  far.color = colors::kBSplineApprox;
  RigidTransform a, b;
  a.d = Vec3(0, 0, 10);  // nearer the front camera (it looks down -z)
  b.d = Vec3(0, 0, -10);
  near.poses = {a};
  far.poses = {b};
  s.layers = {near, far};  // near listed first: the drawing still puts it last
  OrbitCamera cam;
  cam.frame(drawnBounds(s), View::kFront, 4.0 / 3.0);
  const Drawing d = sceneDrawing(s, cam, 400, 300);
  std::vector<const DrawItem*> circles;
  for (const auto& it : d.items)
    if (it.kind == DrawItem::Kind::kCircle) circles.push_back(&it);
  ASSERT_EQ(circles.size(), 2u);
  EXPECT_EQ(circles[0]->color, colors::kBSplineApprox);
  EXPECT_EQ(circles[1]->color, colors::kBezier);
  EXPECT_GT(circles[1]->width, circles[0]->width);  // perspective: nearer is larger
  const auto p = cam.project(a.d, 400, 300);
  ASSERT_TRUE(p);
  EXPECT_NEAR(circles[1]->points[0][0], p->x(), 1e-9);
  EXPECT_NEAR(circles[1]->points[0][1], p->y(), 1e-9);
}

TEST(Figure, FramedOnEverythingDrawnNothingTouchesTheBorder) {
  Scene s;
  s.white_background = true;
  PoseLayer limb;
  limb.name = "right upper arm";
  limb.glyph = Glyph::kCylinder;
  limb.color = bodyPartColor("right upper arm");
  limb.poses = swingingLimb(9);
  s.layers = {limb};
  // The cylinders' far ends are outside the translations' box, inside drawnBounds.
  const Box3 b = drawnBounds(s);
  EXPECT_LT(b.min().y(), s.bounds().min().y() - 1);
  for (View v : {View::kFront, View::kSide, View::kTop, View::kIso}) {
    OrbitCamera cam;
    cam.frame(b, v, 4.0 / 3.0);
    for (int k = 0; k < 8; ++k) {
      const Vec3 corner = b.corner(static_cast<Box3::CornerType>(k));
      const auto p = cam.project(corner, 400, 300);
      ASSERT_TRUE(p);
      EXPECT_GT(p->x(), 0);
      EXPECT_LT(p->x(), 400);
      EXPECT_GT(p->y(), 0);
      EXPECT_LT(p->y(), 300);
    }
  }
  OrbitCamera cam;
  cam.frame(b, View::kFront, 4.0 / 3.0);
  DQM_REQUIRE_GL(r);
  const Image img = r->render(s, cam, 400, 300);
  EXPECT_TRUE(borderIs(img, colors::kWhite, 3));
  EXPECT_GT(dqm::render::testing::countShade(img, limb.color, 0.4), 200);  // the limbs are drawn
}

TEST(Figure, LegendColorsAreTheLayersDrawnAndSvgMatchesPng) {
  Scene s;
  s.white_background = true;
  PoseLayer m1, m2;
  m1.name = "bezier";
  m2.name = "bspline p=3";
  m1.color = colors::kBezier;
  m2.color = colors::kBSplineInterp;
  m1.glyph = m2.glyph = Glyph::kNone;
  m1.trajectory = m2.trajectory = true;
  for (int i = 0; i < 30; ++i) {
    RigidTransform T;
    T.d = Vec3(i * 10.0, 50 * std::sin(i / 5.0), 0);
    m1.poses.push_back(T);
    T.d.y() += 80;
    m2.poses.push_back(T);
  }
  s.layers = {m1, m2};
  FigureOptions fo;
  fo.title = "two motions";
  EXPECT_GT(addGrid(s, View::kFront), 0);
  const FigureLayout layout = figureLayout(s, fo, 640, 400);
  EXPECT_LT(layout.view_w, 640);  // the legend panel takes the right
  EXPECT_GT(layout.view_y, 0);    // the title band
  OrbitCamera cam;
  cam.frame(drawnBounds(s), View::kFront, double(layout.view_w) / layout.view_h);
  const auto all = parsed(toSvg(figureDrawing(s, cam, layout, fo)));
  const auto t = texts(all);
  EXPECT_EQ(t.count("bezier"), 1u);
  EXPECT_EQ(t.count("bspline p=3"), 1u);
  EXPECT_EQ(t.count("two motions"), 1u);
  bool scale = false;
  for (const auto& x : t) scale = scale || (x.size() > 3 && x.substr(x.size() - 3) == " px");
  EXPECT_TRUE(scale) << "a scale bar label in px";
  for (Rgb c : {colors::kBezier, colors::kBSplineInterp}) {
    int n = 0;
    for (const auto& e : elementsNamed(all, "polyline"))
      n += e.attrs.at("stroke") == hexColor(c) ? 1 : 0;
    EXPECT_GE(n, 29 + 1) << hexColor(c);  // 29 trajectory segments and the legend swatch
  }
  DQM_REQUIRE_GL(r);
  const Image img = figureImage(r->render(s, cam, layout.view_w, layout.view_h), s, cam, layout, fo);
  EXPECT_EQ(img.width, 640);
  EXPECT_EQ(img.height, 400);
  EXPECT_EQ(img.at(0, 0), colors::kWhite);
  // Both colors drawn, in the view and (the swatches) in the legend panel.
  for (Rgb c : {colors::kBezier, colors::kBSplineInterp}) {
    int view = 0, legend = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x)
        if (dqm::render::testing::isShadeOf(img.at(x, y), c, 0.8, 30))
          ++(x < layout.view_w ? view : legend);
    EXPECT_GT(view, 100) << hexColor(c);
    EXPECT_GT(legend, 20) << hexColor(c);
  }
}

TEST(Figure, BadSizesAndNiceNumbers) {
  Scene s;
  PoseLayer l;
  l.name = "a very long layer name that needs a wide legend panel";
  l.poses = {RigidTransform{}};
  s.layers = {l};
  FigureOptions fo;
  fo.title = "t";
  EXPECT_THROW(figureLayout(s, fo, 20, 40), std::invalid_argument);
  EXPECT_EQ(niceBelow(7.3), 5);
  EXPECT_DOUBLE_EQ(niceBelow(0.031), 0.02);
  EXPECT_EQ(niceBelow(100), 100);
  EXPECT_EQ(niceBelow(0), 0);
  EXPECT_EQ(niceBelow(std::nan("")), 0);
  Scene empty;
  EXPECT_EQ(addGrid(empty, View::kIso), 0);
}
