// dqmotion capture: smoothing of pose sequences with the One Euro filter (Casiez, Roussel and
// Vogel, "1 Euro filter: a simple speed-based low-pass filter for noisy input in interactive
// systems", CHI 2012), live (causal) or offline (zero lag, forward-backward). Pure code.
//
// One Euro filter, per sample at time t with Te = t - t_prev (seconds, from the time stamps):
//   x_hat = alpha x + (1 - alpha) x_hat_prev   (exponential smoothing)
//   alpha(fc) = 1 / (1 + tau / Te), tau = 1 / (2 pi fc)
//   dx = (x - x_hat_prev) / Te;  dx_hat = lowpass(dx, alpha(dcutoff))
//   fc = mincutoff + beta |dx_hat|;  x_hat = lowpass(x, alpha(fc))
// (all: Casiez et al. 2012, section "The 1 euro filter" and its pseudocode).
// At rest the cutoff is mincutoff (strong smoothing, little jitter); as the speed grows the
// cutoff rises with beta (little lag).
//
// A pose is filtered as two parts that share mincutoff, beta and dcutoff:
// - translation d: the 3-vector filtered as one signal, |dx_hat| its speed (units/s);
// - rotation: the QUATERNION COMPONENTS, each incoming quaternion first sign-aligned to the last
//   filtered one (design §3: Q and -Q are one rotation, so the signal stays continuous), the
//   4-vector filtered and then renormalised. Its speed |dq/dt| is ~ omega / 2 (omega in rad/s);
//   the cutoff uses radius * omega, a rotation's speed in px/s at the pose-distance radius R
//   (design §3), so that one beta serves both parts.
// Time stamps: a gap longer than max_gap, or a step back in time, restarts the filter at that
// sample (nothing is blended across it); a repeated time stamp returns the current estimate.
//
// Offline (zero lag): forward-backward filtering (Oppenheim & Schafer, Discrete-Time Signal
// Processing, zero-phase filtering): the causal filter forward over a segment, then again over
// its output in reverse time order; the two lags cancel (exactly on a ramp away from the ends).
// Segments are split at the gaps as above.
#pragma once

#include <vector>

#include "dqm/capture/key_positions.hpp"
#include "dqm/geometry/dual_quaternion.hpp"
#include "dqm/geometry/pose_distance.hpp"

namespace dqm::capture {

struct PoseFilterOptions {
  double mincutoff = 1.0;  ///< Hz: cutoff at rest
  double beta = 0.02;      ///< cutoff slope: Hz per (px/s) of speed
  double dcutoff = 1.0;    ///< Hz: cutoff of the speed estimate (Casiez et al. 2012 use 1 Hz)
  double radius = kBodyDistanceRadius;  ///< px per radian: a rotation's speed as R * omega
  double max_gap = 1.0;                 ///< s: a longer gap restarts the filter
  /// The defaults for poses in the metric camera frame C: the pixel defaults with 1 px read as
  /// 1 mm (beta 20 Hz per m/s, R = 0.1 m per radian).
  static PoseFilterOptions metricDefaults() {
    PoseFilterOptions o;
    o.beta = 20.0;
    o.radius = 0.1;
    return o;
  }
  /// Throws std::invalid_argument for mincutoff, dcutoff, radius or max_gap <= 0, beta < 0, NaN.
  void validate() const;
};

/// The cutoff-dependent smoothing factor alpha = 1 / (1 + tau / Te), tau = 1 / (2 pi fc)
/// (Casiez et al. 2012).
double oneEuroAlpha(double te, double cutoff);

/// One Euro filter for one scalar signal (exposed for tests and other callers).
class OneEuroFilter {
 public:
  explicit OneEuroFilter(double mincutoff = 1.0, double beta = 0.0, double dcutoff = 1.0);
  /// Filter x at time t. The first sample (and every one after reset()) passes unchanged.
  double filter(double t, double x);
  void reset() { have_ = false; }

 private:
  double mincutoff_, beta_, dcutoff_;
  bool have_ = false;
  double t_ = 0, x_ = 0, dx_ = 0;
};

/// Live (causal) One Euro filter of a pose sequence.
class PoseFilter {
 public:
  explicit PoseFilter(PoseFilterOptions opt = {});
  /// Filter the pose at time t; returns a unit dual quaternion. A non-finite time or pose, or a
  /// degenerate one (|Q| ~ 0), is returned unchanged and leaves the filter as it was.
  DualQuaternion filter(double t, const DualQuaternion& pose);
  PoseSample filter(const PoseSample& s) { return {s.t, s.frame, filter(s.t, s.pose)}; }
  void reset() { have_ = false; }
  const PoseFilterOptions& options() const { return opt_; }

 private:
  PoseFilterOptions opt_;
  bool have_ = false;
  double t_ = 0;
  Vec3 d_ = Vec3::Zero(), dd_ = Vec3::Zero();
  Eigen::Vector4d q_ = Eigen::Vector4d::Zero(), dq_ = Eigen::Vector4d::Zero();
};

/// The live filter over a whole sequence (time order), one output per input.
std::vector<PoseSample> filterPoses(const std::vector<PoseSample>& poses,
                                    const PoseFilterOptions& opt = {});
/// Zero-lag offline smoothing: forward-backward One Euro filtering, one output per input.
std::vector<PoseSample> filterPosesOffline(const std::vector<PoseSample>& poses,
                                           const PoseFilterOptions& opt = {});

}  // namespace dqm::capture
