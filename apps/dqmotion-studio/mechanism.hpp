// dqmotion-studio: the Mechanism section's state (issue 18 item 5), tested without a window.
// Synthesizes a four-bar from the active track's key positions (planar when every key is planar,
// else spherical from their rotations: library synthesis, docs/synthesis.md), lists the ranked
// candidates with their errors and defects, keeps the one picked and moves it through its
// circuit (a phase in [0, 1)) for the 3D view: links as line segments in frame W, the coupler's
// pose as one frame.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "dqm/geometry/dual_quaternion.hpp"
#include "dqm/render/scene.hpp"
#include "dqm/synthesis/planar.hpp"
#include "dqm/synthesis/spherical.hpp"

namespace dqm::studio {

struct MechanismRow {
  std::string type;         ///< "RRRR", "RRRP", ...
  std::string grashof;      ///< "crank-rocker", ...
  std::string defects;      ///< "none" or "branch, order, ..."
  double max_residual = 0;  ///< in residualUnit()
  bool recommended = false;
};

class Mechanism {
 public:
  /// Synthesizes from key poses (frame W of the capture, `units` its length unit). Throws
  /// std::invalid_argument with the library's message (fewer than 5 keys, pure translations, ...);
  /// the earlier result stays then.
  void synthesize(std::span<const DualQuaternion> keys, const std::string& capture,
                  const std::string& units);
  /// Picks candidate i (0-based, of candidates()); throws std::invalid_argument out of range.
  void pick(std::size_t i);
  void clear();
  bool empty() const { return kind_.empty(); }
  /// "planar-four-bar" | "spherical-four-bar" | "" (none).
  const std::string& kind() const { return kind_; }
  const std::string& capture() const { return capture_; }
  const std::vector<MechanismRow>& candidates() const { return rows_; }
  std::size_t picked() const { return picked_; }
  /// The unit of max_residual: the keys' length unit (planar) or "deg" (spherical).
  std::string residualUnit() const;
  /// One line about the picked candidate ("RRRR crank-rocker, max residual 0.1 px, recommended").
  std::string summary() const;
  /// Planar: "", spherical: the translations the linkage ignores (the sphere-centre fit).
  std::string translationNote() const;

  double phase = 0;     ///< where the animation is along the picked linkage's circuit, [0, 1)
  bool animate = true;  ///< the shell advances the phase while true
  double period = 6;    ///< seconds per circuit
  void advance(double seconds);

  /// The picked linkage at `phase` for the 3D view (frame W): ground, links, coupler.
  std::vector<render::LineLayer> lines() const;
  /// The coupler's pose at `phase` (frame W); nullopt without a linkage that moves.
  std::optional<RigidTransform> coupler() const;
  /// The coupler's poses along the whole circuit (what `phase` runs through).
  const std::vector<RigidTransform>& path() const { return path_; }

 private:
  std::string kind_, capture_, units_;
  std::vector<synthesis::PlanarPose> planar_keys_;
  std::optional<synthesis::SynthesisResult> planar_;
  std::vector<Mat3> rotations_;
  std::vector<Vec3> translations_;
  std::optional<synthesis::SphericalSynthesisResult> spherical_;
  synthesis::TranslationFit fit_;
  double radius_ = 1;  ///< the sphere drawn: the keys' RMS distance from the fitted centre
  std::vector<MechanismRow> rows_;
  std::size_t picked_ = 0;
  std::vector<RigidTransform> path_;
  std::vector<double> path_t_;  ///< the driver's parameter at each path pose
  void rebuildPath();
  std::size_t pathIndex() const;
};

}  // namespace dqm::studio
