// Key-position recognition (design §4.7; math §3.2 Algorithm 1's intent, hold time in seconds;
// issue 12: a pause judged against its running estimate, with hysteresis).
#include "dqm/capture/key_positions.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dqm::capture {

namespace {
// Timestamps are compared with this slack so that k frames of 1/fps s span k/fps s despite
// rounding (a 4 s hold at 5 fps completes on the 21st pose, not the 22nd).
constexpr double kTimeSlack = 1e-6;
constexpr double kDegToRad = M_PI / 180.0;
}  // namespace

void KeyPositionOptions::validate() const {
  auto bad = [](double v) { return !std::isfinite(v); };
  if (bad(radius) || radius <= 0)
    throw std::invalid_argument("key positions: radius R must be > 0");
  if (bad(threshold) || threshold < 0)
    throw std::invalid_argument("key positions: threshold must be >= 0 (0 = not used)");
  if (bad(angle) || angle < 0 || angle >= 180)
    throw std::invalid_argument("key positions: angle threshold must be in [0, 180) degrees");
  if (bad(distance) || distance < 0)
    throw std::invalid_argument("key positions: distance threshold must be >= 0 (0 = not used)");
  if (threshold == 0 && angle == 0 && distance == 0)
    throw std::invalid_argument(
        "key positions: at least one of threshold, angle and distance must be > 0");
  if (bad(point_threshold) || point_threshold <= 0)
    throw std::invalid_argument("key positions: point threshold must be > 0");
  if (bad(hysteresis) || hysteresis < 1)
    throw std::invalid_argument("key positions: hysteresis must be >= 1");
  if (bad(window) || window < 0)
    throw std::invalid_argument("key positions: window must be >= 0 s");
  if (bad(hold) || hold < 0) throw std::invalid_argument("key positions: hold must be >= 0 s");
  if (bad(max_gap) || max_gap <= 0)
    throw std::invalid_argument("key positions: max gap must be > 0 s");
}

void KeyPositionDetector::Mean::add(const Quaternion& q, const Vec3& d) {
  // design §3: Q and -Q are the same rotation; sum them on the side of the running sum.
  q_sum = q_sum + (dot(q_sum, q) < 0 ? -q : q);
  d_sum += d;
  ++n;
}

DualQuaternion KeyPositionDetector::Mean::pose() const {
  if (n == 0) return DualQuaternion::identity();
  // design §4.7: the mean of the pause's poses, sign-aligned: the normalised quaternion sum (the
  // chordal mean to first order) and the arithmetic mean of the translations.
  return dualQuatFromRotationTranslation(q_sum.normalized(), d_sum / static_cast<double>(n));
}

double rotationAngle(const DualQuaternion& a, const DualQuaternion& b) {
  // Relative rotation a* b; its angle 2 atan2(|v|, |w|) (|w|: Q and -Q alike, design §3).
  const Quaternion r = a.real.conjugate() * b.real;
  return 2.0 * std::atan2(r.vec().norm(), std::abs(r.w));
}

KeyPositionDetector::KeyPositionDetector(KeyPositionOptions opt, KeyMetric metric)
    : opt_(opt), metric_(metric) {
  opt_.validate();
}

double KeyPositionDetector::distance(const DualQuaternion& a, const DualQuaternion& b) const {
  if (metric_ == KeyMetric::kPoint) return (translation(a) - translation(b)).norm();
  return poseDistance(a, b, opt_.radius);  // math (3.4)-(3.7), sign-invariant
}

bool KeyPositionDetector::within(const DualQuaternion& a, const DualQuaternion& b,
                                 double scale) const {
  const double dist = (translation(a) - translation(b)).norm();
  if (metric_ == KeyMetric::kPoint) return dist <= scale * opt_.point_threshold;
  if (opt_.distance > 0 && dist > scale * opt_.distance) return false;
  if (opt_.angle > 0 && rotationAngle(a, b) > scale * opt_.angle * kDegToRad) return false;
  if (opt_.threshold > 0 && poseDistance(a, b, opt_.radius) > scale * opt_.threshold) return false;
  return true;
}

double KeyPositionDetector::settle() const {
  return std::min(opt_.window, 0.25 * opt_.hold);
}

void KeyPositionDetector::reset() {
  armed_ = true;
  have_pause_ = false;
  have_last_ = false;
  recent_.clear();
}

double KeyPositionDetector::pauseSeconds(double t) const {
  return armed_ && have_pause_ ? std::max(0.0, t - t_begin_) : 0.0;
}

double KeyPositionDetector::progress(double t) const {
  if (!armed_ || !have_pause_) return 0.0;
  if (opt_.hold <= 0) return 1.0;
  return std::min(1.0, pauseSeconds(t) / opt_.hold);
}

void KeyPositionDetector::startPause(const PoseSample& s, const Quaternion& q, const Vec3& d) {
  have_pause_ = true;
  anchor_ = dualQuatFromRotationTranslation(q, d);
  t_begin_ = s.t;
  frame_begin_ = s.frame;
  all_ = Mean{};
  settled_ = Mean{};
  all_.add(q, d);
  if (settle() <= kTimeSlack) settled_.add(q, d);
}

DualQuaternion KeyPositionDetector::recentMean() const {
  Mean m;
  for (const Entry& e : recent_) m.add(e.q, e.d);
  return m.pose();
}

std::optional<KeyPositionEvent> KeyPositionDetector::push(const PoseSample& s) {
  // design §4.9: a non-finite time or pose, or |Q| ~ 0, is ignored (it cannot be compared).
  if (!std::isfinite(s.t) || !s.pose.finite() || s.pose.real.norm2() <= kDegenerateNorm2)
    return std::nullopt;
  const DualQuaternion unit = s.pose.normalized();
  const Quaternion q = unit.real;
  const Vec3 d = translation(unit);
  if (!d.allFinite()) return std::nullopt;
  // A gap or a step back in time breaks the current pause (and its recent estimate).
  if (have_last_ && (s.t < last_t_ || s.t - last_t_ > opt_.max_gap)) {
    have_pause_ = false;
    recent_.clear();
  }
  last_t_ = s.t;
  have_last_ = true;

  // The recent estimate: the poses of the last `window` seconds.
  if (recent_.empty()) recent_since_ = s.t;
  recent_.push_back({s.t, q, d});
  while (recent_.front().t < s.t - opt_.window - kTimeSlack) recent_.pop_front();
  const DualQuaternion r = recentMean();

  if (!armed_) {
    // After a key position the recent estimate must leave it by the LEAVE thresholds
    // (hysteresis x enter) before the next can be taken (design §4.7). After a gap it is judged
    // only once it spans the settling time again (not on one noisy pose).
    if (s.t - recent_since_ + kTimeSlack < settle()) return std::nullopt;
    if (within(last_key_, r, opt_.hysteresis)) return std::nullopt;
    armed_ = true;
    have_pause_ = false;
  }
  if (!have_pause_) {
    startPause(s, q, d);
  } else {
    const double age = s.t - t_begin_ + kTimeSlack;
    all_.add(q, d);
    if (age >= settle()) {
      settled_.add(q, d);
      // Judged against the pause's running mean, not one frame (design §4.7).
      if (!within(all_.pose(), r)) startPause(s, q, d);
    }
  }
  if (s.t - t_begin_ + kTimeSlack < opt_.hold) return std::nullopt;

  KeyPositionEvent ev;
  ev.key.t = s.t;
  ev.key.frame = s.frame;
  // The mean of the pause's poses after its settling time (design §4.7), in the sign of the pose
  // that began the pause.
  const Mean& m = settled_.n > 0 ? settled_ : all_;
  ev.key.pose = alignedTo(anchor_, m.pose());
  ev.t_begin = t_begin_;
  ev.frame_begin = frame_begin_;
  ev.count = all_.n;
  ev.averaged = m.n;
  last_key_ = ev.key.pose;
  armed_ = false;
  have_pause_ = false;
  return ev;
}

std::vector<KeyPositionEvent> detectKeyPositions(const std::vector<PoseSample>& poses,
                                                 const KeyPositionOptions& opt, KeyMetric metric) {
  KeyPositionDetector d(opt, metric);
  std::vector<KeyPositionEvent> out;
  for (const auto& p : poses)
    if (auto ev = d.push(p)) out.push_back(*ev);
  return out;
}

}  // namespace dqm::capture
