// dqmotion render: procedural meshes (pure, no GL).
// Storage: Mesh::vertices holds per-vertex position, normal and color; triangles index it
// counter-clockwise seen from outside. Units: 1 = one "glyph length" (scaled per scene).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "dqm/render/color.hpp"

namespace dqm::render {

struct Vertex {
  std::array<float, 3> position{};
  std::array<float, 3> normal{};
  std::array<float, 3> color{1, 1, 1};  ///< 0..1
};

struct Mesh {
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;  ///< triangles
  void append(const Mesh& other);
};

/// Cylinder of the given radius from (0,0,0) to (0,-length,0) (a limb hangs down at V_init,
/// design §3 limb pose), capped, `sides` facets.
Mesh makeCylinder(float radius, float length, int sides, Rgb color = colors::kWhite);
/// UV sphere of radius r at the origin.
Mesh makeSphere(float radius, int slices, int stacks, Rgb color = colors::kWhite);
/// Axis-aligned box with the given min/max corners.
Mesh makeBox(std::array<float, 3> lo, std::array<float, 3> hi, Rgb color = colors::kWhite);
/// A coordinate frame: three unit-length axis rods along +x (blue), +y (green), +z (purple)
/// (docs/seed_app.md "3D view"), rod radius `radius`, each with a cone-shaped tip.
Mesh makeFrame(float radius = 0.04f);
/// A right-hand object in the hand frame M (design §3: origin at the middle-finger MCP, y toward the
/// fingers, x toward the index finger, z out of the palm): a palm plate below the origin, four
/// fingers above it and a thumb on the index side. About 1 unit tall.
Mesh makeHandObject();

}  // namespace dqm::render
