// dqmotion io: the seed web app's `.txt` export, imported and exported (design §7).
//
// IN MEMORY every pose is a dual quaternion in dqmotion's storage order (Q1..Q4, Q0_1..Q0_4,
// scalar last) in the fixed frame W (pixels, origin at the image centre, x right, y up, z toward
// the camera; design §3).
//
// ON DISK (what the seed app's saveContinuous/saveKey write, ahalwah/Research program/src/file3.js):
//   line 1: `continuous motion` | `key position capture` | `joint motion` | `limb motion`,
//           optionally followed by `-key positions` (e.g. `joint motion-key positions`).
//   hand files: one pose per line `r0,r1,r2,r3 dx,dy,dz`.
//   joint/limb files: per body part a name line (`right upper arm`, `left knee`) then one pose line
//           per frame, every part with the same number of frames.
// What the numbers mean (seed code; design §7):
//   - positions are in NORMALISED image units (x, y in [0, 1] from the top-left corner, y down,
//     z MediaPipe's relative depth on x's scale) and, for hands and limbs, NEGATED: the app printed
//     them with eqn 2.6 as printed, which returns -d (design §3).
//   - joint lines carry `0,0,0,1` and the joint position NOT negated, with z already flipped
//     (the app wrote its joint array [x, y, -z] directly, without eqn 2.6).
//   - planar hand: r = (0, 0, sin θ/2, cos θ/2), θ measured in normalised units; d = -(wrist x, y, 0).
//   - spatial hand: r is SCALAR-FIRST (w, x, y, z) and not unit, for the app's own frame
//     (i opposite the index MCP, k into the palm): at rest it is a half turn about the image z;
//     d is minus the middle MCP normalised to a UNIT vector (the app normalised positions), so the
//     hand's absolute position is lost.
//   - limbs: r scalar-last, the rotation taking the image's (0, 1, 0) (down) to the limb direction
//     in normalised units; d = -parent joint (normalised units, MediaPipe z).
//   - planar/spatial is not recorded: it is recognised from the numbers (planar quaternions are
//     (0, 0, s, c) and planar z is 0) unless the caller says which.
// Conversions into W (this file's functions; each import lists what it assumed):
//   position P (normalised) -> W = ((x - 0.5) w, (0.5 - y) h, -z w) (design §3), image size w x h
//   (default 640 x 480, the seed's video element);
//   planar hand angle θ -> atan2(w sin θ, h cos θ) (the direction of the hand's y axis rescaled from
//   normalised units to pixels);
//   spatial hand Q_W = Rx(π) Q_seed Ry(π) (image axes -> W, then the app's frame -> design §3's frame);
//   limbs: the limb direction is rescaled to pixels and mapped to W, and the limb rotation is
//   recomputed from it as design §3 defines it (V_init = (0,-1,0)).
// Export applies the exact inverses, so W -> .txt -> W round trips. Two of the app's defects are
// not reproduced on export: spatial hand positions are written as the (negated) normalised image
// position instead of a unit vector, and every frame is written (the app dropped the last one).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "dqm/geometry/dual_quaternion.hpp"

namespace dqm::io {

/// What the header line says was captured.
enum class SeedKind { kContinuousMotion, kKeyPositionCapture, kJointMotion, kLimbMotion };
/// Planar or spatial; Auto = recognise from the numbers (import only).
enum class SeedMode { kAuto, kPlanar, kSpatial };

/// The header word of a kind: "continuous motion", "key position capture", ...
std::string seedHeader(SeedKind k);

struct SeedPart {
  std::string name;                  ///< "right hand", "right upper arm", "left knee"
  std::vector<DualQuaternion> poses;  ///< in W
};

struct SeedFile {
  SeedKind kind = SeedKind::kContinuousMotion;
  bool key_positions = false;  ///< `-key positions` header, or `key position capture`
  SeedMode mode = SeedMode::kPlanar;  ///< planar or spatial (as recognised or assumed)
  std::vector<SeedPart> parts;        ///< hand files: one part, "right hand"
  std::vector<std::string> assumptions;  ///< what the import assumed, one sentence each
};

struct SeedOptions {
  int width = 640, height = 480;  ///< source image size in pixels (the seed's 640 x 480)
  SeedMode mode = SeedMode::kAuto;
};

/// Parse seed text; `filename` names the file in errors. Throws ParseError (file, line, field
/// r0..r3 / dx..dz / header / name) for an unknown header, a wrong number of numbers, a non-number,
/// NaN/inf, a zero quaternion, an unknown body part, a part without poses, parts of different
/// lengths, or a pose line before any name line.
SeedFile parseSeedTxt(const std::string& text, const std::string& filename,
                      const SeedOptions& options = {});
SeedFile readSeedTxt(const std::filesystem::path& path, const SeedOptions& options = {});

/// What the seed app would have written for these poses (see the header comment).
/// Throws std::invalid_argument if the content does not fit the kind (hand kind with other than one
/// part, joint/limb parts of different lengths, unknown part names, a planar export of a pose that
/// rotates out of the image plane, mode Auto) or options.width/height <= 0.
std::string formatSeedTxt(const SeedFile& file, const SeedOptions& options = {});
void writeSeedTxt(const std::filesystem::path& path, const SeedFile& file,
                  const SeedOptions& options = {});

/// True if the first line is one of the seed headers.
bool looksLikeSeedTxt(const std::string& head);

/// The joint and limb names the seed app wrote (its own vocabulary, docs/seed_app.md).
const std::vector<std::string>& seedJointNames();
const std::vector<std::string>& seedLimbNames();

}  // namespace dqm::io
