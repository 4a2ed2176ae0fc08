// dqmotion vision: MediaPipe's landmark smoothing for video (design §5): the one-euro filter
// (mediapipe/util/filtering/one_euro_filter.cc, Casiez et al. 2012), the low-pass visibility
// filter, and LandmarksSmoothingCalculator's per-landmark use of them. Timestamps in microseconds.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "dqm/capture/landmarks.hpp"
#include "dqm/vision/roi.hpp"

namespace dqm::vision {

/// Exponential low-pass filter: y = α·x + (1 − α)·y_prev; the first value passes through.
class LowPassFilter {
 public:
  double apply(double value, double alpha);
  bool hasLastRaw() const { return initialized_; }
  double lastRaw() const { return raw_; }
  void reset() { initialized_ = false; }

 private:
  bool initialized_ = false;
  double raw_ = 0, stored_ = 0;
};

struct OneEuroParams {
  double min_cutoff = 1.0, beta = 0.0, derivate_cutoff = 1.0;
  double frequency = 30.0;  ///< until two timestamps give the real rate
};

/// MediaPipe's OneEuroFilter: α(f_c) = 1 / (1 + τ/T_e), τ = 1/(2π f_c), T_e = 1/frequency;
/// f_c = min_cutoff + β·|filtered derivative|, derivative scaled by value_scale.
class OneEuroFilter {
 public:
  explicit OneEuroFilter(OneEuroParams p = {}) : p_(p), frequency_(p.frequency) {}
  double apply(std::int64_t timestamp_us, double value_scale, double value);

 private:
  double alpha(double cutoff) const;
  OneEuroParams p_;
  double frequency_;
  std::int64_t last_us_ = 0;
  LowPassFilter x_, dx_;
};

/// LandmarksSmoothingCalculator with a one-euro filter per coordinate. Landmarks are scaled to
/// pixels (x·W, y·H, z·W) and the derivative by 1 / object scale, the object scale being the mean of
/// the landmarks' bounding-box width and height in pixels.
class LandmarksSmoother {
 public:
  explicit LandmarksSmoother(OneEuroParams p) : p_(p) {}
  void apply(std::span<NormLandmark> lms, std::int64_t timestamp_us, int image_width, int image_height);
  void reset() { filters_.clear(); }

 private:
  OneEuroParams p_;
  std::vector<OneEuroFilter> filters_;  // 3 per landmark
};

/// LandmarksSmoothingCalculator on world landmarks with one_euro_filter { disable_value_scaling:
/// true } (pose_landmark_filtering.pbtxt): a one-euro filter per coordinate on the metres as they
/// are, the derivative unscaled (world landmarks do not grow with the person's size in the image).
class WorldLandmarksSmoother {
 public:
  explicit WorldLandmarksSmoother(OneEuroParams p) : p_(p) {}
  void apply(std::span<capture::WorldLandmark> lms, std::int64_t timestamp_us);
  void reset() { filters_.clear(); }

 private:
  OneEuroParams p_;
  std::vector<OneEuroFilter> filters_;  // 3 per landmark
};

/// VisibilitySmoothingCalculator with low_pass_filter {alpha}.
class VisibilitySmoother {
 public:
  explicit VisibilitySmoother(double alpha) : alpha_(alpha) {}
  void apply(std::span<NormLandmark> lms);
  void reset() { filters_.clear(); }

 private:
  double alpha_;
  std::vector<LowPassFilter> filters_;
};

}  // namespace dqm::vision
