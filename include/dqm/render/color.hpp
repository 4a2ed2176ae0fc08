// dqmotion render: colors of the original app (docs/seed_app.md), RGB 0-255.
// Storage: Rgb{r, g, b}, one byte each.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "dqm/capture/body_parts.hpp"

namespace dqm::render {

/// One color type for the whole tree: the body parts' (capture, a layer below render).
using Rgb = capture::Rgb;

namespace colors {
// Motion colors (docs/seed_app.md "Motion colors").
inline constexpr Rgb kContinuous{0, 0, 255};
inline constexpr Rgb kScrew{102, 102, 0};
inline constexpr Rgb kBezier{255, 0, 0};
inline constexpr Rgb kBSplineApprox{0, 255, 0};  // "green"
inline constexpr Rgb kBSplineInterp{153, 76, 0};
inline constexpr Rgb kSelected{255, 255, 0};  // selected pose: yellow
/// Key positions: the seed draws them like the continuous capture; we use white (black on a white
/// background) so they stand out from every motion color.
inline constexpr Rgb kKeyPositions{255, 255, 255};
inline constexpr Rgb kKeyPositionsOnWhite{0, 0, 0};
/// Least-squares fit (no seed color; the seed could not filter): teal.
inline constexpr Rgb kLeastSquares{0, 160, 160};

// Coordinate frame axes (docs/seed_app.md "3D view": x blue, y green, z purple).
inline constexpr Rgb kAxisX{0, 0, 255};
inline constexpr Rgb kAxisY{0, 255, 0};
inline constexpr Rgb kAxisZ{128, 0, 128};

inline constexpr Rgb kBlack{0, 0, 0};
inline constexpr Rgb kWhite{255, 255, 255};
}  // namespace colors

/// The 13 joints of math §4.1/§5.4.2 in the order design §1.2 lists them, with their colors.
struct NamedColor {
  std::string_view name;
  Rgb color;
};
inline constexpr std::array<NamedColor, 13> kJointColors{{
    {"head", {102, 0, 102}},
    {"right shoulder", {255, 140, 0}},
    {"left shoulder", {85, 107, 47}},
    {"right elbow", {128, 128, 0}},
    {"left elbow", {0, 255, 0}},
    {"right wrist", {255, 20, 147}},
    {"left wrist", {0, 250, 154}},
    {"right hip", {0, 0, 255}},
    {"left hip", {255, 0, 0}},
    {"right knee", {138, 43, 226}},
    {"left knee", {244, 164, 96}},
    {"right ankle", {106, 90, 205}},
    {"left ankle", {112, 128, 144}},
}};
/// The 9 limbs of math §4.2 with their colors.
inline constexpr std::array<NamedColor, 9> kLimbColors{{
    {"spine", {128, 0, 0}},
    {"right upper arm", {0, 0, 255}},
    {"right lower arm", {0, 255, 255}},
    {"left upper arm", {139, 0, 139}},
    {"left lower arm", {255, 0, 255}},
    {"right upper leg", {139, 69, 19}},
    {"right lower leg", {204, 0, 102}},
    {"left upper leg", {255, 69, 0}},
    {"left lower leg", {128, 128, 128}},
}};

/// Color of a joint or limb by its name (case-insensitive, '_' or '-' accepted for ' ');
/// returns fallback when the name is unknown.
Rgb bodyPartColor(std::string_view name, Rgb fallback = colors::kContinuous);

/// Color of a motion kind: "continuous"/"captured", "key"/"keys", "screw", "bezier",
/// "bspline"/"approximation", "interpolation", "lsq"/"fit"; fallback otherwise.
Rgb motionColor(std::string_view kind, Rgb fallback = colors::kContinuous);

}  // namespace dqm::render
