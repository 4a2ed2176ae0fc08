// dqmotion render: 3D views as figures for papers (issue 15): a grid behind the scene, the camera
// framed on everything drawn, a title, a legend listing every layer in its color, a scale bar in
// the data's unit and an axis triad; the same figure as PNG (GL picture + overlay) or as a vector
// SVG of the projected lines, frames, cylinders, points and objects (depth sorted: far first).
// Pixel coordinates as drawing.hpp (x right, y down, origin top-left); W as scene.hpp.
#pragma once

#include <string>
#include <vector>

#include "dqm/render/camera.hpp"
#include "dqm/render/drawing.hpp"
#include "dqm/render/scene.hpp"

namespace dqm::render {

struct FigureOptions {
  std::string title;
  std::string unit = "px";  ///< of W's lengths: the scale bar's and the grid's
  bool grid = true, scale_bar = true, axes = true, legend = true;
};

/// Where the 3D view sits in a figure of width x height: a title band on top (when there is a
/// title) and a legend panel at the right (when there are layers to list).
struct FigureLayout {
  int width = 0, height = 0;
  int view_x = 0, view_y = 0, view_w = 0, view_h = 0;
};
FigureLayout figureLayout(const Scene& scene, const FigureOptions& o, int width, int height);

/// Freeze the automatic glyph length (so it does not change), then add a square grid in the plane
/// behind the scene as seen from `view` (front: z = z min; side: x = x min; top and iso: the floor
/// y = y min), spacing a nice number (1, 2, 5 x 10^k) of W units. Returns the spacing (0: no grid,
/// the scene is empty).
double addGrid(Scene& scene, View view);

/// Every point drawn: translations, line points, and the glyphs' extents (frame axes, cylinder
/// ends, object size), so a camera framed on it clips nothing.
Box3 drawnBounds(const Scene& scene);

/// Point the camera along `view` and frame `box` tightly: OrbitCamera::frame (the bounding sphere),
/// then a few steps that centre the box's projected corners in the picture and scale the distance
/// until they span `fill` of its width or height (whichever is reached first), so every corner
/// stays inside with a margin of (1 - fill) / 2 on the tighter side.
void frameTightly(OrbitCamera& camera, const Box3& box, View view, int width, int height,
                  double fill = 0.88);

/// The scene projected by the camera into a width x height picture as vector items, far to near
/// (painter's algorithm), on the scene's background.
Drawing sceneDrawing(const Scene& scene, const OrbitCamera& camera, int width, int height);

/// Title, legend, scale bar and axis triad for a figure laid out by `layout` (transparent: drawn
/// over the 3D view's picture or its sceneDrawing).
Drawing figureOverlay(const Scene& scene, const OrbitCamera& camera, const FigureLayout& layout,
                      const FigureOptions& o);

/// The figure as one drawing: background, sceneDrawing in the view rectangle, overlay.
Drawing figureDrawing(const Scene& scene, const OrbitCamera& camera, const FigureLayout& layout,
                      const FigureOptions& o);

/// The figure as one picture: `view` (the GL picture, layout.view_w x layout.view_h) placed in the view
/// rectangle on the background, then the overlay.
Image figureImage(const Image& view, const Scene& scene, const OrbitCamera& camera,
                  const FigureLayout& layout, const FigureOptions& o);

/// A nice number (1, 2 or 5 x 10^k) at most x (x > 0): the scale bar's length.
double niceBelow(double x);

}  // namespace dqm::render
