#pragma once
// One design step (issue 17 item 2): a track's poses in, the sampled motion designed through them
// out, for the CLI (design, export --resample, run) and the studio alike. It chooses the design
// (joints on their points, design §3; every other part on its poses) and makes the label once.
// Samples are in the input's frame and units; u in [0, 1]; t in seconds.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "dqm/io/convert.hpp"
#include "dqm/motion/motion.hpp"

namespace dqm::io {

/// Where a designed motion is sampled.
enum class Sampling : std::uint8_t {
  /// Timed poses: motion::designTimed (a fit split at the gaps of its data), sampled evenly in t
  /// over the poses' own span (or at `rate` Hz), a gap between pieces left empty. Poses without
  /// times: one motion at u = k/(N-1). What the CLI writes.
  kEvenInTime,
  /// One motion through all poses at u = k/(N-1); t through its time map when the poses have
  /// increasing times. What the studio draws and exports.
  kEvenInU,
  /// What `dqmotion design` writes: a fit of timed poses as kEvenInTime (split at its gaps,
  /// evenly in t); any other motion, or poses without times, as kEvenInU.
  kFitInTime,
};

struct DesignRequest {
  motion::MotionSpec spec;
  std::size_t samples = 100;  ///< N (at least 1)
  double rate = 0;            ///< kEvenInTime: samples per second instead of N (0 = use N)
  /// A fit of timed poses: a step longer than this (s) splits it (0: motion::defaultMaxGap).
  double max_gap = 0;
  Sampling sampling = Sampling::kEvenInTime;
  /// false: the poses' times are no times (a paper table's rows): the motion gets no t.
  bool timed = true;
};

/// One designed motion: its degree, knots (empty for a screw motion) and control points as
/// homogeneous dual quaternions (a joint's trajectory: its control points as translations).
struct DesignPiece {
  std::size_t degree = 0;
  std::vector<double> knots;
  std::vector<DualQuaternion> controls;
  double t0 = 0, t1 = 0;  ///< the time it spans (0, 0 without times)
};

struct TrackDesign {
  /// name "<input> <label>", part, kind, space and source of the input; `motion` set; u and t per
  /// sample (t empty when untimed); `what` says what it was designed from.
  PoseTrack track;
  std::string label;          ///< motionLabel(spec)
  std::string description;    ///< motionDescription(spec, info): a motion file's `kind`
  motion::DesignInfo info;    ///< of the first piece (kEvenInU: the one motion)
  /// What was designed, one piece per part of a fit split at gaps (else one).
  std::vector<DesignPiece> pieces;
  /// Each sample was taken at its time (a timed fit; kEvenInTime): else at u = k/(N-1).
  bool by_time = false;
  double max_gap = 0;  ///< a timed fit: the gap length it was split at (s)
  std::vector<std::string> notes;  ///< "<input> <label>: ...", one sentence each
};

/// The label files and `what` lines carry: "screw", "bezier", "bspline-p3",
/// "interpolate-p3-chord", "fit-p3-uniform" (the degree asked for).
std::string motionLabel(const motion::MotionSpec& spec);
/// What a motion file's `kind` says, with the degree used: "motion: screw", "motion: bezier
/// degree 4", "motion: bspline degree 3", "motion: interpolate degree 3 chord".
std::string motionDescription(const motion::MotionSpec& spec, const motion::DesignInfo& info);
/// The label legends show, with the degree used: "screw", "bezier", "bspline p=3".
std::string motionLegend(motion::Method method, std::size_t degree_used);

/// The times of a track's present poses (seconds), or empty where any is missing or non-finite,
/// they decrease, or they span no time.
std::vector<double> poseTimes(const PoseTrack& track);

/// Design through the present poses of `in` and sample. Throws std::invalid_argument when the
/// track has no poses or the design fails (the message says why).
TrackDesign designTrack(const PoseTrack& in, const DesignRequest& request);

}  // namespace dqm::io
