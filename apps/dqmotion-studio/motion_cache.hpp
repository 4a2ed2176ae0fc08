// dqmotion-studio: the Motions section's types and its cache of designed motions. The cache
// designs every enabled type of motion for every track of the capture through the one design step
// (io/design.hpp: io::designTrack), and designs again only when what the motions depend on has
// changed: the capture (its edit count), the choices or the samples per motion.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "dqm/capture/capture.hpp"
#include "dqm/geometry/types.hpp"
#include "dqm/io/design.hpp"
#include "dqm/motion/motion.hpp"
#include "dqm/render/color.hpp"

namespace dqm::studio {

/// "Type of Motion" rows (docs/seed_app.md) plus the least-squares filter (design §4.5).
enum class MotionType { kScrew = 0, kBezier, kBSplineApprox, kBSplineInterp, kFit };
inline constexpr int kMotionTypes = 5;
const char* toString(MotionType t);  ///< "screw", "bezier", "bspline", "interpolate", "fit"
std::optional<MotionType> parseMotionType(const std::string& s);
render::Rgb motionColor(MotionType t);

/// One type of motion in the Motions section: shown or not, and its specification (the motion
/// library's one type: its method is the type's; degree for the B-splines and the fit, param for
/// interpolation and the fit, fit_controls (0 = by fit_tolerance) for the fit). R, the samples and
/// the degree rule are the capture's and the section's, set when designed (Controller::recompute).
struct MotionChoice {
  bool enabled = false;
  motion::MotionSpec spec;
  friend bool operator==(const MotionChoice&, const MotionChoice&) = default;
};

/// The motion library's method of a type of motion.
motion::Method methodOf(MotionType t);
/// Why a B-spline of `degree` cannot be designed through `keys` key positions (p <= n - 1).
std::string degreeRefusal(int degree, std::size_t keys);

/// The section's choices, by MotionType.
using MotionChoices = std::array<MotionChoice, kMotionTypes>;
/// The defaults: each type's method; the fit with 8 control positions and tolerance 0.05.
MotionChoices defaultMotionChoices();

/// One designed motion of one track: what the one design step made (io::TrackDesign, as the CLI
/// has it: design.track's u = k/(N-1) per sample, and t in seconds through the motion's map u <-> t
/// through its key positions' (a fit: its data's) times, empty when they have no increasing
/// times), and its samples as the views draw them.
struct DesignedMotion {
  MotionType type;
  std::size_t track = 0;
  std::string label;                     ///< "right hand bspline p=3"
  io::TrackDesign design;
  std::vector<DualQuaternion> samples;   ///< design.track's poses (every one present)
  std::vector<RigidTransform> poses;     ///< the same, as (R, d)
  std::string error;                     ///< why it could not be designed ("" = ok)
  const std::vector<double>& u() const { return design.track.u; }
  const std::vector<double>& t() const { return design.track.t; }
};

/// What the motions of a capture are designed from, besides the capture.
struct MotionInputs {
  const capture::Capture* capture = nullptr;  ///< nullptr: no motions
  std::size_t edits = 0;       ///< the capture's edit count: a change designs again
  MotionChoices choices{};
  int samples = 101;           ///< samples per motion (at least 2 are taken)
  /// Per track, whether its poses have times (a paper table's have not: its motions get u only);
  /// tracks beyond it are timed.
  std::vector<bool> timed;
};

/// One motion of one track: the design step's samples and label, or why it could not be designed
/// (a degree its key positions cannot carry is refused with its reason, never lowered).
DesignedMotion designMotion(const capture::Capture& c, std::size_t track, MotionType type,
                            const MotionChoice& choice, int samples, bool timed);

class MotionCache {
 public:
  /// The motions of every track (in track order) and every enabled type (in MotionType order);
  /// designed again when the inputs differ from the last call's or after invalidate().
  const std::vector<DesignedMotion>& motions(const MotionInputs& in);
  void invalidate() { valid_ = false; }

 private:
  bool valid_ = false;
  const capture::Capture* capture_ = nullptr;
  std::size_t edits_ = 0;
  MotionChoices choices_{};
  int samples_ = 0;
  std::vector<bool> timed_;
  std::vector<DesignedMotion> motions_;
};

}  // namespace dqm::studio
