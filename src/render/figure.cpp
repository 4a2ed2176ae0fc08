#include "dqm/render/figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "dqm/render/mesh.hpp"
#include "dqm/render/plot.hpp"

namespace dqm::render {
namespace {

constexpr int kTitleBand = 34;

Rgb fg(const Scene& s) {
  return s.white_background ? colors::kBlack : colors::kWhite;
}

std::vector<std::string> words(const std::string& s) {
  std::vector<std::string> w;
  std::string cur;
  for (char c : s) {
    if (c == ' ') {
      if (!cur.empty()) w.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) w.push_back(cur);
  return w;
}

/// One legend entry per color drawn (layers of one color are one thing to the reader: the same
/// motion method of several parts), in the order the colors first appear. The entry's label is
/// the layers' common last words ("bezier" for "spine bezier", "left knee bezier"), or the first
/// layer's name and how many more share the color.
std::vector<LegendEntry> layerEntries(const Scene& s) {
  struct Group {
    Rgb color;
    std::vector<std::string> names;
  };
  std::vector<Group> groups;
  for (const auto& l : s.layers) {
    if (l.poses.empty()) continue;
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&](const Group& g) { return g.color == l.color; });
    if (it == groups.end())
      groups.push_back({l.color, {l.name}});
    else if (std::find(it->names.begin(), it->names.end(), l.name) == it->names.end())
      it->names.push_back(l.name);
  }
  std::vector<LegendEntry> e;
  for (const auto& g : groups) {
    if (g.names.size() == 1) {
      e.push_back({g.names.front(), g.color, false});
      continue;
    }
    // Degrees differ between parts ("p=2", "p=3"): left out of the common words.
    auto noDegree = [](std::vector<std::string> w) {
      std::erase_if(w, [](const std::string& x) { return x.rfind("p=", 0) == 0; });
      return w;
    };
    std::vector<std::string> common = noDegree(words(g.names.front()));
    for (const auto& n : g.names) {
      const auto w = noDegree(words(n));
      std::size_t k = 0;
      while (k < common.size() && k < w.size() &&
             common[common.size() - 1 - k] == w[w.size() - 1 - k])
        ++k;
      common.erase(common.begin(), common.end() - static_cast<std::ptrdiff_t>(k));
    }
    std::string label;
    for (const auto& w : common) label += (label.empty() ? "" : " ") + w;
    if (label.empty() || label == "positions")
      label = g.names.front() + " and " + std::to_string(g.names.size() - 1) + " more";
    else
      label += " (" + std::to_string(g.names.size()) + " parts)";
    e.push_back({label, g.color, false});
  }
  return e;
}

std::string lengthLabel(double v, const std::string& unit) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g %s", v, unit.c_str());
  return buf;
}

/// Flat shading as the GL mesh shader (renderer.cpp kMeshFs): color * (0.55 + 0.45 |n . l|),
/// l the headlight (0.3, 0.5, 1) in eye space.
Rgb shade(Rgb c, const Vec3& nEye) {
  const double k = 0.55 + 0.45 * std::abs(nEye.normalized().dot(Vec3(0.3, 0.5, 1.0).normalized()));
  auto ch = [&](std::uint8_t v) {
    return static_cast<std::uint8_t>(std::clamp(std::lround(v * k), 0L, 255L));
  };
  return {ch(c.r), ch(c.g), ch(c.b)};
}

struct Projector {
  Mat4 view, proj;
  int w, h;
  double focal;  ///< pixels per unit length at unit depth: (h / 2) / tan(fovy / 2)
  Projector(const OrbitCamera& c, int width, int height)
      : view(c.viewMatrix()),
        proj(c.projectionMatrix(double(width) / std::max(height, 1))),
        w(width),
        h(height),
        focal(0.5 * height / std::tan(c.fovy / 2)) {}
  Vec3 eye(const Vec3& p) const {
    return (view * Eigen::Vector4d(p.x(), p.y(), p.z(), 1)).head<3>();
  }
  /// Pixel position and depth (distance along the view direction; <= 0 behind the eye).
  bool px(const Vec3& p, Point2d& out, double& depth) const {
    const Eigen::Vector4d c = proj * view * Eigen::Vector4d(p.x(), p.y(), p.z(), 1);
    depth = c.w();
    if (c.w() <= 1e-12) return false;
    out = {(c.x() / c.w() + 1) / 2 * w, (1 - c.y() / c.w()) / 2 * h};
    return true;
  }
};

struct Sorted {
  double depth;
  DrawItem item;
};

}  // namespace

double niceBelow(double x) {
  if (!(x > 0) || !std::isfinite(x)) return 0;
  const double e = std::pow(10.0, std::floor(std::log10(x)));
  const double f = x / e;
  return (f >= 5 ? 5 : f >= 2 ? 2 : 1) * e;
}

FigureLayout figureLayout(const Scene& scene, const FigureOptions& o, int width, int height) {
  FigureLayout l;
  l.width = width;
  l.height = height;
  l.view_y = o.title.empty() ? 0 : kTitleBand;
  l.view_h = height - l.view_y;
  int legend = 0;
  if (o.legend) {
    const auto e = layerEntries(scene);
    if (!e.empty()) legend = legendPanel(e, l.view_h, fg(scene), scene.background()).width;
  }
  legend = std::min(legend, width / 2);  // very many long names: the view keeps half the width
  l.view_w = width - legend;
  if (l.view_w < 16 || l.view_h < 16)
    throw std::invalid_argument("figure: " + std::to_string(width) + "x" + std::to_string(height) +
                                " leaves no room for the 3D view beside the title and legend");
  return l;
}

double addGrid(Scene& scene, View view) {
  if (scene.glyph_length <= 0)
    scene.glyph_length = scene.effectiveGlyphLength() / std::clamp(scene.object_size, 0.01, 1.0);
  const Box3 b = drawnBounds(scene);
  if (b.isEmpty()) return 0;
  // The grid's two in-plane axes and the plane's normal axis (at the box's far / lower side).
  int a0 = 0, a1 = 1, n = 2;
  switch (view) {
    case View::kFront:
      a0 = 0;
      a1 = 1;
      n = 2;
      break;
    case View::kSide:
      a0 = 2;
      a1 = 1;
      n = 0;
      break;
    case View::kTop:
    case View::kIso:
      a0 = 0;
      a1 = 2;
      n = 1;
      break;
  }
  const double ext = std::max(b.max()[a0] - b.min()[a0], b.max()[a1] - b.min()[a1]);
  const auto ticks = niceTicks(0, ext > 0 ? ext : 1, 8);
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1;
  auto lo = [&](int a) { return std::floor(b.min()[a] / step) * step; };
  auto hi = [&](int a) { return std::ceil(b.max()[a] / step) * step; };
  LineLayer grid;
  grid.strip = false;
  grid.color = scene.white_background ? Rgb{215, 215, 215} : Rgb{70, 70, 70};
  const double plane = b.min()[n];
  for (int pass = 0; pass < 2; ++pass) {
    const int along = pass == 0 ? a0 : a1, across = pass == 0 ? a1 : a0;
    for (double v = lo(across); v <= hi(across) + step * 0.5; v += step) {
      Vec3 p0, p1;
      p0[n] = p1[n] = plane;
      p0[across] = p1[across] = v;
      p0[along] = lo(along);
      p1[along] = hi(along);
      grid.points.push_back(p0);
      grid.points.push_back(p1);
    }
  }
  // Drawn first, so every other line is over it.
  scene.lines.insert(scene.lines.begin(), std::move(grid));
  return step;
}

Box3 drawnBounds(const Scene& scene) {
  Box3 box = scene.bounds();
  const double L = scene.effectiveGlyphLength();
  for (const auto& layer : scene.layers) {
    if (!layer.glyphs || layer.glyph == Glyph::kNone) continue;
    const double s = L * layer.glyph_scale * 1.25;  // 1.25: the selected pose's glyph is larger
    for (const auto& p : layer.poses) {
      if (layer.glyph == Glyph::kCylinder) {
        const double len = layer.limb_length > 0 ? layer.limb_length : 4 * L;
        box.extend(p.d + p.R * Vec3(0, -len, 0));
      } else {
        box.extend(p.d + Vec3::Constant(s * 1.2));
        box.extend(p.d - Vec3::Constant(s * 1.2));
      }
    }
  }
  return box;
}

void frameTightly(OrbitCamera& camera, const Box3& box, View view, int width, int height,
                  double fill) {
  camera.frame(box, view, double(width) / std::max(height, 1));
  if (box.isEmpty() || !(box.diagonal().norm() > 0)) return;
  for (int iter = 0; iter < 6; ++iter) {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    bool behind = false;
    for (int k = 0; k < 8; ++k) {
      const auto p = camera.project(box.corner(static_cast<Box3::CornerType>(k)), width, height);
      if (!p) {
        behind = true;
        break;
      }
      x0 = std::min(x0, p->x());
      x1 = std::max(x1, p->x());
      y0 = std::min(y0, p->y());
      y1 = std::max(y1, p->y());
    }
    if (behind) {
      camera.distance *= 2;
      continue;
    }
    // Centre: move the target onto the projected centre (pan(dx, dy) moves the picture by the drag,
    // so the opposite of the centre's offset from the middle of the picture).
    camera.pan(width / 2.0 - (x0 + x1) / 2, height / 2.0 - (y0 + y1) / 2, height);
    // Scale: the projected size is about inversely proportional to the distance.
    const double span = std::max((x1 - x0) / width, (y1 - y0) / height);
    if (!(span > 0)) break;
    camera.distance *= span / fill;
  }
  camera.setHome();
}

Drawing sceneDrawing(const Scene& scene, const OrbitCamera& camera, int width, int height) {
  Drawing d;
  d.width = width;
  d.height = height;
  d.background = scene.background();
  const Projector P(camera, width, height);
  const double L = scene.effectiveGlyphLength();
  std::vector<Sorted> items;
  const double lineW = std::max(2.0, height / 360.0);
  auto segment = [&](const Vec3& a, const Vec3& b, Rgb c, double w, bool caps) {
    Point2d pa, pb;
    double da = 0, db = 0;
    if (!P.px(a, pa, da) || !P.px(b, pb, db)) return;
    DrawItem it;
    it.kind = DrawItem::Kind::kPolyline;
    it.points = {pa, pb};
    it.color = c;
    it.width = w;
    it.round_caps = caps;
    items.push_back({(da + db) / 2, std::move(it)});
  };
  auto glyph = [&](const PoseLayer& layer, const RigidTransform& T, Rgb color, bool selected) {
    const double s = L * layer.glyph_scale * (selected ? 1.25 : 1.0);
    const bool tint = selected || layer.tint_frames;
    auto frame = [&](double len) {
      const Rgb axis[3] = {colors::kAxisX, colors::kAxisY, colors::kAxisZ};
      for (int a = 0; a < 3; ++a)
        segment(T.d, T.d + len * T.R.col(a), tint ? color : axis[a], lineW, false);
    };
    auto object = [&] {
      static const Mesh mesh = makeHandObject();
      const Mat3 Rv = P.view.block<3, 3>(0, 0);
      for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
        std::vector<Point2d> poly;
        double depth = 0;
        Vec3 v[3];
        bool ok = true;
        for (int k = 0; k < 3; ++k) {
          const auto& q = mesh.vertices[mesh.indices[i + static_cast<std::size_t>(k)]].position;
          v[k] = T.d + T.R * (s * Vec3(q[0], q[1], q[2]));
          Point2d p;
          double dk = 0;
          ok = ok && P.px(v[k], p, dk);
          poly.push_back(p);
          depth += dk / 3;
        }
        if (!ok) continue;
        DrawItem it;
        it.kind = DrawItem::Kind::kPolygon;
        it.points = std::move(poly);
        it.filled = true;
        it.color = shade(color, Rv * (v[1] - v[0]).cross(v[2] - v[0]));
        items.push_back({depth, std::move(it)});
      }
    };
    switch (layer.glyph) {
      case Glyph::kNone:
        break;
      case Glyph::kFrame:
        frame(s);
        break;
      case Glyph::kObject:
        object();
        break;
      case Glyph::kFrameAndObject:
        frame(s * 1.2);
        object();
        break;
      case Glyph::kCylinder: {
        // A limb: a thick round-capped stroke as wide as the cylinder's projected diameter.
        const double len = layer.limb_length > 0 ? layer.limb_length : 4 * L;
        const Vec3 a = T.d, b = T.d + T.R * Vec3(0, -len, 0);
        const double depth = std::max(1e-9, -P.eye(0.5 * (a + b)).z());
        segment(a, b, shade(color, Vec3(0.3, 0.5, 1.0)),
                std::max(1.5, 2 * 0.08 * s * P.focal / depth), true);
        break;
      }
      case Glyph::kPoint: {
        Point2d c;
        double depth = 0;
        if (!P.px(T.d, c, depth)) break;
        DrawItem it;
        it.kind = DrawItem::Kind::kCircle;
        it.points = {c};
        it.width = std::max(1.5, 0.2 * s * P.focal / depth);
        it.filled = true;
        it.color = color;
        items.push_back({depth, std::move(it)});
        break;
      }
    }
  };
  for (const auto& layer : scene.layers) {
    if (layer.glyphs)
      for (std::size_t i :
           densityIndices(layer.poses.size(), layer.full_density ? 1.0 : scene.density))
        glyph(layer, layer.poses[i], layer.color, false);
    if (layer.trajectory)
      for (std::size_t i = 0; i + 1 < layer.poses.size(); ++i)
        segment(layer.poses[i].d, layer.poses[i + 1].d, layer.color, lineW, false);
  }
  if (scene.selected && scene.selected->layer < scene.layers.size()) {
    const PoseLayer& layer = scene.layers[scene.selected->layer];
    if (scene.selected->pose < layer.poses.size()) {
      PoseLayer shown = layer;
      if (shown.glyph == Glyph::kNone) shown.glyph = Glyph::kFrame;
      glyph(shown, layer.poses[scene.selected->pose], colors::kSelected, true);
    }
  }
  // Extra lines (the grid first, so it stays behind: drawn at the farthest depth).
  for (std::size_t li = 0; li < scene.lines.size(); ++li) {
    const auto& line = scene.lines[li];
    const std::size_t stride = line.strip ? 1 : 2;
    const std::size_t before = items.size();
    for (std::size_t i = 0; i + 1 < line.points.size(); i += stride)
      segment(line.points[i], line.points[i + 1], line.color, li == 0 && !line.strip ? 1.0 : lineW,
              false);
    if (li == 0 && !line.strip)
      for (std::size_t k = before; k < items.size(); ++k) items[k].depth = 1e300;
  }
  std::stable_sort(items.begin(), items.end(),
                   [](const Sorted& a, const Sorted& b) { return a.depth > b.depth; });
  for (auto& s : items) d.items.push_back(std::move(s.item));
  return d;
}

Drawing figureOverlay(const Scene& scene, const OrbitCamera& camera, const FigureLayout& layout,
                      const FigureOptions& o) {
  Drawing d;
  d.width = layout.width;
  d.height = layout.height;
  d.background = scene.background();
  d.fill_background = false;
  const Rgb f = fg(scene);
  if (!o.title.empty())
    d.text({layout.view_x + layout.view_w / 2.0, 23.0}, o.title, 14, f, Anchor::kMiddle, true);
  if (o.legend) {
    const auto e = layerEntries(scene);
    if (!e.empty()) {
      Drawing panel = legendPanel(e, layout.view_h, f, scene.background());
      d.place(panel, layout.view_x + layout.view_w, layout.view_y);
    }
  }
  const double x0 = layout.view_x + 14.0, y0 = layout.view_y + layout.view_h - 16.0;
  if (o.scale_bar) {
    // Length of one pixel at the depth of the camera's target (perspective: nearer is larger).
    const double perPixel =
        2 * camera.distance * std::tan(camera.fovy / 2) / std::max(layout.view_h, 1);
    const double len = niceBelow(0.2 * layout.view_w * perPixel);
    if (len > 0) {
      const double px = len / perPixel;
      d.line({x0, y0}, {x0 + px, y0}, f, 2);
      d.line({x0, y0 - 5}, {x0, y0 + 5}, f, 2);
      d.line({x0 + px, y0 - 5}, {x0 + px, y0 + 5}, f, 2);
      d.text({x0 + px / 2, y0 - 8}, lengthLabel(len, o.unit), 10, f, Anchor::kMiddle);
    }
  }
  if (o.axes) {
    // The W axes' directions as seen (x blue, y green, z purple: docs/seed_app.md "3D view").
    const Mat3 Rv = camera.viewMatrix().block<3, 3>(0, 0);
    const double cx = layout.view_x + layout.view_w - 40.0, cy = layout.view_y + layout.view_h - 40.0,
                 r = 24;
    const Rgb axis[3] = {colors::kAxisX, colors::kAxisY, colors::kAxisZ};
    const char* name[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
      const Vec3 v = Rv.col(a);
      const Point2d tip{cx + r * v.x(), cy - r * v.y()};
      d.line({cx, cy}, tip, axis[a], 2);
      d.text({tip[0] + 4 * v.x(), tip[1] - 4 * v.y() + 4}, name[a], 9, axis[a], Anchor::kMiddle);
    }
  }
  return d;
}

Drawing figureDrawing(const Scene& scene, const OrbitCamera& camera, const FigureLayout& layout,
                      const FigureOptions& o) {
  Drawing d;
  d.width = layout.width;
  d.height = layout.height;
  d.background = scene.background();
  d.place(sceneDrawing(scene, camera, layout.view_w, layout.view_h), layout.view_x, layout.view_y);
  d.place(figureOverlay(scene, camera, layout, o), 0, 0);
  return d;
}

Image figureImage(const Image& view, const Scene& scene, const OrbitCamera& camera,
                  const FigureLayout& layout, const FigureOptions& o) {
  if (view.width != layout.view_w || view.height != layout.view_h)
    throw std::invalid_argument("figureImage: the view picture is " + std::to_string(view.width) +
                                "x" + std::to_string(view.height) + ", the layout's view " +
                                std::to_string(layout.view_w) + "x" + std::to_string(layout.view_h));
  Image base(layout.width, layout.height, scene.background());
  for (int y = 0; y < view.height; ++y)
    std::copy_n(
        view.rgba.begin() + static_cast<std::ptrdiff_t>(y) * view.width * 4, view.width * 4,
        base.rgba.begin() +
            (static_cast<std::ptrdiff_t>(layout.view_y + y) * layout.width + layout.view_x) * 4);
  Drawing overlay = figureOverlay(scene, camera, layout, o);
  return rasterize(overlay, base);
}

}  // namespace dqm::render
