#include "dqm/vision/filters.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dqm::vision {

double LowPassFilter::apply(double value, double alpha) {
  const double result = initialized_ ? alpha * value + (1.0 - alpha) * stored_ : value;
  initialized_ = true;
  raw_ = value;
  stored_ = result;
  return result;
}

double OneEuroFilter::alpha(double cutoff) const {
  const double te = 1.0 / frequency_;
  const double tau = 1.0 / (2 * std::numbers::pi * cutoff);
  return 1.0 / (1.0 + tau / te);
}

double OneEuroFilter::apply(std::int64_t t, double value_scale, double value) {
  // As in MediaPipe: a timestamp not after the last one returns the value untouched; the
  // frequency is re-estimated only once two non-zero timestamps are known.
  if (last_us_ >= t) return value;
  if (last_us_ != 0 && t != 0) frequency_ = 1.0 / (static_cast<double>(t - last_us_) * 1e-6);
  last_us_ = t;
  const double dvalue = x_.hasLastRaw() ? (value - x_.lastRaw()) * value_scale * frequency_ : 0.0;
  const double edvalue = dx_.apply(dvalue, alpha(p_.derivate_cutoff));
  const double cutoff = p_.min_cutoff + p_.beta * std::fabs(edvalue);
  return x_.apply(value, alpha(cutoff));
}

void LandmarksSmoother::apply(std::span<NormLandmark> lms, std::int64_t t, int iw, int ih) {
  if (lms.empty()) return;
  if (filters_.size() != 3 * lms.size()) filters_.assign(3 * lms.size(), OneEuroFilter(p_));
  const float W = static_cast<float>(iw), H = static_cast<float>(ih);
  float x0 = lms[0].x, x1 = lms[0].x, y0 = lms[0].y, y1 = lms[0].y;
  for (const auto& m : lms) {
    x0 = std::min(x0, m.x);
    x1 = std::max(x1, m.x);
    y0 = std::min(y0, m.y);
    y1 = std::max(y1, m.y);
  }
  const float objectScale = ((x1 - x0) * W + (y1 - y0) * H) / 2.0f;  // GetObjectScale
  if (objectScale < 1e-6f) return;                                  // min_allowed_object_scale
  const double valueScale = 1.0 / objectScale;
  for (std::size_t i = 0; i < lms.size(); ++i) {
    auto& m = lms[i];
    m.x = static_cast<float>(filters_[3 * i].apply(t, valueScale, m.x * W) / W);
    m.y = static_cast<float>(filters_[3 * i + 1].apply(t, valueScale, m.y * H) / H);
    m.z = static_cast<float>(filters_[3 * i + 2].apply(t, valueScale, m.z * W) / W);
  }
}

void WorldLandmarksSmoother::apply(std::span<capture::WorldLandmark> lms, std::int64_t t) {
  // OneEuroFilterImpl::Apply with disable_value_scaling (landmarks_smoothing_calculator_utils.cc):
  // value_scale 1, no object scale, so no minimum object scale either.
  if (lms.empty()) return;
  if (filters_.size() != 3 * lms.size()) filters_.assign(3 * lms.size(), OneEuroFilter(p_));
  for (std::size_t i = 0; i < lms.size(); ++i) {
    auto& m = lms[i];
    m.x = filters_[3 * i].apply(t, 1.0, m.x);
    m.y = filters_[3 * i + 1].apply(t, 1.0, m.y);
    m.z = filters_[3 * i + 2].apply(t, 1.0, m.z);
  }
}

void VisibilitySmoother::apply(std::span<NormLandmark> lms) {
  if (filters_.size() != lms.size()) filters_.assign(lms.size(), LowPassFilter());
  for (std::size_t i = 0; i < lms.size(); ++i)
    lms[i].visibility = static_cast<float>(filters_[i].apply(lms[i].visibility, alpha_));
}

}  // namespace dqm::vision
