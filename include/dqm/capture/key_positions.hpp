// dqmotion capture: key-position recognition while recording (design §4.7; the intent of math §3.2
// Algorithm 1: "the user pauses, the pose is stored").
//
// A pause is judged against its own RUNNING ESTIMATE, never against one noisy frame (issue 12,
// design §4.7):
// - the recent estimate r(t) is the mean of the poses of the last `window` seconds (so a single
//   jittery frame moves it by 1/n of its error, n = frames in the window);
// - a candidate pause begins at a pose and accumulates the mean m of its poses. After its
//   settling time (min(window, hold / 4) s, during which it is not judged) the candidate goes on
//   while r stays within the ENTER thresholds of m; when r leaves them, a new candidate begins at
//   the current pose;
// - when the candidate has lasted `hold` seconds (from frame timestamps: the frame rate does not
//   enter) ONE key position is taken: the sign-aligned mean of the candidate's poses after its
//   settling time (the end of the move that led into the pause is left out);
// - the detector then disarms until r lies beyond the LEAVE thresholds (hysteresis x enter) of
//   that key position (hysteresis: a pause is entered within `enter`, left beyond `leave`, so
//   jitter around a held pose never takes it twice).
// A gap without poses longer than max_gap, or a step back in time, restarts the candidate and
// the recent estimate; a disarmed detector then re-arms only once r spans the settling time again.
//
// Thresholds (enter; all that are > 0 must hold; 0 = not used):
// - angle: the rotation between r and m, degrees;
// - distance: |d_r - d_m|, in the units of the poses' translation (px in W, design §3);
// - threshold: the biquaternion pose distance with radius R (math (3.4)-(3.7)), the seed's
//   measure. A pure translation by t px changes it by at most t / (sqrt(2) R), a rotation by phi
//   by sqrt(2) * 2 sin(phi/4) ~ phi / sqrt(2) (at R = 100: 0.1 ~ 14 px or ~8 deg).
// Joints (KeyMetric::kPoint, poses that are points) use point_threshold (px) alone.
//
// Defaults: angle 10 deg, distance 10 px, pose distance 0.15 (R = 100 px), hysteresis 1.5,
// window 0.5 s, hold 4 s; joints 10 px. In the metric camera frame C: metricDefaults(). (Near the image centre 10 deg and 10 px together give a
// pose distance of 0.141, so the default 0.15 only backs the other two up; the seed preset and
// users who set it lower judge by it.)
// A slow drift at v reads as a pause only while v (hold - window) / 2 stays below the threshold
// (its distance from the running mean): v below ~5.7 px/s or ~5.7 deg/s at the defaults.
// The window mean of jitter of sigma per frame is ~sigma / sqrt(window * fps). The spatial hand
// frame, built from P5, P9 and P10 22-30 px apart (design §3), turns 2 px of landmark jitter at
// 15 fps into ~10 deg of rotation per frame, ~3.7 deg in the window mean; 10 deg keeps every
// pause of the issue-12 sweep (bench/driver_key_positions.cpp, docs/key_positions.md).
// The seed's values (R = 10000, threshold 0.3 ~ 24 deg of rotation, translation almost ignored,
// no angle or distance threshold) are seedPreset().
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "dqm/geometry/dual_quaternion.hpp"
#include "dqm/geometry/pose_distance.hpp"

namespace dqm::capture {

enum class KeyMetric : std::uint8_t { kPose, kPoint };

struct KeyPositionOptions {
  double radius = kBodyDistanceRadius;  ///< R of the pose distance, px (design §4.7)
  double threshold = 0.15;              ///< enter threshold, pose distance (kPose); 0 = not used
  double angle = 10.0;            ///< enter threshold, rotation in degrees (kPose); 0 = not used
  double distance = 10.0;         ///< enter threshold, translation (px in W) (kPose); 0 = not used
  double point_threshold = 10.0;  ///< enter threshold, px (kPoint)
  double hysteresis = 1.5;        ///< leave thresholds = hysteresis x enter (>= 1)
  double window = 0.5;            ///< s of poses in the recent estimate
  double hold = 4.0;              ///< s the pause must last (design §4.7 default)
  double max_gap = 1.0;           ///< s without a pose that break a pause
  /// The seed's values (math §3.2): R = 10000, pose-distance threshold 0.3, hold 4 s; no angle or
  /// distance threshold.
  static KeyPositionOptions seedPreset() {
    KeyPositionOptions o;
    o.radius = kSeedDistanceRadius;
    o.threshold = 0.3;
    o.angle = 0;
    o.distance = 0;
    return o;
  }
  /// The defaults for poses in the metric camera frame C (issue 12): the pixel defaults read as
  /// millimetres, except the distances, doubled for the depth noise of a body metres away:
  /// R = 0.1 m, distance 0.02 m, joints 0.02 m; angle, pose distance, hysteresis and times as above.
  static KeyPositionOptions metricDefaults() {
    KeyPositionOptions o;
    o.radius = 0.1;
    o.distance = 0.02;
    o.point_threshold = 0.02;
    return o;
  }
  /// Throws std::invalid_argument for R <= 0, a threshold < 0 or NaN, no pose threshold > 0,
  /// point_threshold <= 0, hysteresis < 1, window < 0, hold < 0, max_gap <= 0.
  void validate() const;
};

/// A pose with its time and frame number in the source.
struct PoseSample {
  double t = 0;
  std::int64_t frame = 0;
  DualQuaternion pose;
};

/// What the detector reports when it takes a key position.
struct KeyPositionEvent {
  PoseSample key;      ///< mean pose (unit); t/frame of the frame that completed the hold
  double t_begin = 0;  ///< time of the first pose of the pause
  std::int64_t frame_begin = 0;
  std::size_t count = 0;     ///< poses in the pause
  std::size_t averaged = 0;  ///< poses averaged into the key (those after the settling time)
};

class KeyPositionDetector {
 public:
  explicit KeyPositionDetector(KeyPositionOptions opt = {}, KeyMetric metric = KeyMetric::kPose);

  /// Feed the next pose (timestamps non-decreasing; an earlier one restarts the pause).
  /// Returns the key position when this pose completes a pause. A sample with a non-finite time
  /// or pose, or a degenerate pose (|Q| ~ 0), is ignored.
  std::optional<KeyPositionEvent> push(const PoseSample& s);
  /// Forget the current pause and re-arm (e.g. after a tracking loss).
  void reset();

  /// Pose distance (kPose, math (3.4)-(3.7)) or Euclidean distance of the translations (kPoint).
  double distance(const DualQuaternion& a, const DualQuaternion& b) const;
  /// True when b lies within scale x the enter thresholds of a (every threshold in use).
  bool within(const DualQuaternion& a, const DualQuaternion& b, double scale = 1.0) const;
  bool armed() const { return armed_; }
  /// Seconds the current candidate pause has lasted at time t (0 when none or disarmed).
  double pauseSeconds(double t) const;
  /// Fraction of the hold time reached at time t, in [0, 1] (for a UI progress ring).
  double progress(double t) const;
  const KeyPositionOptions& options() const { return opt_; }
  KeyMetric metric() const { return metric_; }

  /// Sign-aligned running sums of a set of poses: their mean rotation (the normalised sum of
  /// the quaternions aligned to the first, design §3/§4.7) and mean translation.
  struct Mean {
    Quaternion q_sum = Quaternion::zero();
    Vec3 d_sum = Vec3::Zero();
    std::size_t n = 0;
    void add(const Quaternion& q, const Vec3& d);
    DualQuaternion pose() const;  ///< unit; identity when n == 0
  };

 private:
  struct Entry {
    double t;
    Quaternion q;
    Vec3 d;
  };
  void startPause(const PoseSample& s, const Quaternion& q, const Vec3& d);
  DualQuaternion recentMean() const;
  double settle() const;

  KeyPositionOptions opt_;
  KeyMetric metric_;
  bool armed_ = true;
  bool have_pause_ = false;
  DualQuaternion anchor_;  ///< the pose that began the pause (its sign is the key's)
  double t_begin_ = 0;
  std::int64_t frame_begin_ = 0;
  Mean all_, settled_;
  std::deque<Entry> recent_;
  double recent_since_ = 0;  ///< time of the first pose since recent_ was last cleared
  double last_t_ = 0;
  bool have_last_ = false;
  DualQuaternion last_key_;
};

/// Rotation angle between the rotations of two poses, radians in [0, pi] (sign-invariant).
double rotationAngle(const DualQuaternion& a, const DualQuaternion& b);

/// Offline: run a detector over a whole sequence and return its key positions.
std::vector<KeyPositionEvent> detectKeyPositions(const std::vector<PoseSample>& poses,
                                                 const KeyPositionOptions& opt = {},
                                                 KeyMetric metric = KeyMetric::kPose);

}  // namespace dqm::capture
