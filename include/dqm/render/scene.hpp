// dqmotion render: what the 3D view shows (pure data, no GL).
//
// Positions and poses are in the fixed frame W (design §3). A PoseLayer is one motion (captured,
// key positions, or a designed motion) drawn as glyphs at every "density"-th pose (coordinate
// frames, the hand object, limb cylinders or joint points) and/or as a trajectory polyline through
// the translations. Poses are RigidTransform{R, d} (world_T_part: p_W = R p_part + d).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dqm/geometry/dual_quaternion.hpp"
#include "dqm/render/camera.hpp"
#include "dqm/render/color.hpp"

namespace dqm::render {

enum class Glyph {
  kNone,      ///< trajectory only
  kFrame,     ///< coordinate frame (x blue, y green, z purple); hand poses
  kObject,    ///< the hand object mesh, tinted with the layer color
  kFrameAndObject,
  kCylinder,  ///< a limb: cylinder from d along R*(0,-1,0), length limb_length
  kPoint,     ///< a joint: sphere at d
};

struct PoseLayer {
  std::string name;
  std::vector<RigidTransform> poses;
  Rgb color = colors::kContinuous;
  Glyph glyph = Glyph::kFrame;
  bool trajectory = false;  ///< polyline through the translations
  bool glyphs = true;       ///< draw the glyphs (false: trajectory only)
  double limb_length = 0;    ///< cylinder length in W units; 0 = 4 glyph lengths
  double glyph_scale = 1;    ///< multiplies the scene's glyph length for this layer
  /// Frames in the axis colors (x blue, y green, z purple), or all in the layer color (to tell
  /// overlaid motions apart).
  bool tint_frames = false;
  /// Draw every pose's glyph regardless of the scene's density (key positions: they are few).
  bool full_density = false;
};

struct LineLayer {
  std::vector<Vec3> points;
  Rgb color = colors::kWhite;
  bool strip = true;  ///< a polyline (true) or separate segments from point pairs (false)
};

struct Scene {
  std::vector<PoseLayer> layers;
  std::vector<LineLayer> lines;  ///< extra polylines (skeleton, axes)
  bool white_background = false;
  double density = 1.0;     ///< fraction (0, 1] of each layer's poses drawn as glyphs (math §5.4)
  double object_size = 0.7;  ///< (0, 1], scales frames, objects, cylinders, points (math §5.4)
  /// W length of a glyph at object_size 1; 0 = automatic (10 % of the scene's bounding diagonal,
  /// so pictures of pixel-unit and normalised-unit data look alike).
  double glyph_length = 0;
  /// The selected pose, drawn yellow (docs/seed_app.md) with its layer's glyph.
  struct Selection {
    std::size_t layer = 0, pose = 0;
  };
  std::optional<Selection> selected;

  /// Bounding box of every translation and line point (empty box when there is none).
  Box3 bounds() const;
  /// The glyph length actually used (glyph_length or the automatic one), times object_size.
  double effectiveGlyphLength() const;
  Rgb background() const { return white_background ? colors::kWhite : colors::kBlack; }
};

/// Indices of the poses drawn at a density in (0, 1]: m = max(1, round(n * density)) poses spread
/// evenly from the first to the last (both included when m >= 2). Density outside (0, 1] is clamped.
std::vector<std::size_t> densityIndices(std::size_t n, double density);

/// Rigid transforms of a list of dual quaternions (design §3 conversion; throws DegeneratePose).
std::vector<RigidTransform> toRigid(const std::vector<DualQuaternion>& poses);

}  // namespace dqm::render
