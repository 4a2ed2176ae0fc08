// One Euro smoothing of poses (Casiez et al. 2012; issue 12 item 5), live and forward-backward.
#include "dqm/capture/pose_filter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dqm::capture {

namespace {
bool validSample(double t, const DualQuaternion& p) {
  return std::isfinite(t) && p.finite() && p.real.norm2() > kDegenerateNorm2;
}

Eigen::Vector4d vec4(const Quaternion& q) {
  return {q.x, q.y, q.z, q.w};
}
Quaternion quat(const Eigen::Vector4d& v) {
  return {v[0], v[1], v[2], v[3]};
}

// Splits [0, n) into segments at gaps longer than max_gap and steps back in time.
template <class F>
void forEachSegment(const std::vector<PoseSample>& p, double max_gap, F&& f) {
  std::size_t b = 0;
  for (std::size_t i = 1; i <= p.size(); ++i)
    if (i == p.size() || p[i].t < p[i - 1].t || p[i].t - p[i - 1].t > max_gap) {
      f(b, i);
      b = i;
    }
}
}  // namespace

void PoseFilterOptions::validate() const {
  auto bad = [](double v) { return !std::isfinite(v); };
  if (bad(mincutoff) || mincutoff <= 0)
    throw std::invalid_argument("smoothing: mincutoff must be > 0 Hz");
  if (bad(beta) || beta < 0) throw std::invalid_argument("smoothing: beta must be >= 0");
  if (bad(dcutoff) || dcutoff <= 0)
    throw std::invalid_argument("smoothing: dcutoff must be > 0 Hz");
  if (bad(radius) || radius <= 0) throw std::invalid_argument("smoothing: radius must be > 0");
  if (bad(max_gap) || max_gap <= 0) throw std::invalid_argument("smoothing: max gap must be > 0 s");
}

double oneEuroAlpha(double te, double cutoff) {
  // Casiez et al. 2012: alpha = 1 / (1 + tau / Te), tau = 1 / (2 pi fc).
  const double tau = 1.0 / (2.0 * M_PI * cutoff);
  return 1.0 / (1.0 + tau / te);
}

OneEuroFilter::OneEuroFilter(double mincutoff, double beta, double dcutoff)
    : mincutoff_(mincutoff), beta_(beta), dcutoff_(dcutoff) {
  if (!(mincutoff > 0) || !(beta >= 0) || !(dcutoff > 0) || !std::isfinite(mincutoff) ||
      !std::isfinite(beta) || !std::isfinite(dcutoff))
    throw std::invalid_argument("OneEuroFilter: mincutoff, dcutoff must be > 0, beta >= 0");
}

double OneEuroFilter::filter(double t, double x) {
  if (!have_ || t < t_) {
    have_ = true;
    t_ = t;
    x_ = x;
    dx_ = 0;
    return x;
  }
  const double te = t - t_;
  if (te <= 0) return x_;
  t_ = t;
  // Casiez et al. 2012: dx from the last estimate, low-passed at dcutoff; fc = mincutoff +
  // beta |dx_hat|; x_hat = alpha x + (1 - alpha) x_hat_prev.
  const double ad = oneEuroAlpha(te, dcutoff_);
  dx_ = ad * (x - x_) / te + (1 - ad) * dx_;
  const double a = oneEuroAlpha(te, mincutoff_ + beta_ * std::abs(dx_));
  x_ = a * x + (1 - a) * x_;
  return x_;
}

PoseFilter::PoseFilter(PoseFilterOptions opt) : opt_(opt) {
  opt_.validate();
}

DualQuaternion PoseFilter::filter(double t, const DualQuaternion& pose) {
  if (!validSample(t, pose)) return pose;
  const DualQuaternion unit = pose.normalized();
  const Vec3 d = translation(unit);
  Eigen::Vector4d q = vec4(unit.real);
  if (have_ && (t < t_ || t - t_ > opt_.max_gap)) have_ = false;  // restart across a gap
  if (!have_) {
    have_ = true;
    t_ = t;
    d_ = d;
    q_ = q;
    dd_.setZero();
    dq_.setZero();
    return unit;
  }
  const double te = t - t_;
  if (te > 0) {
    t_ = t;
    if (q.dot(q_) < 0) q = -q;  // sign continuity (design §3)
    const double ad = oneEuroAlpha(te, opt_.dcutoff);
    // Translation: one 3-vector signal, its speed |dd_hat| (Casiez et al. 2012).
    dd_ = ad * (d - d_) / te + (1 - ad) * dd_;
    const double at = oneEuroAlpha(te, opt_.mincutoff + opt_.beta * dd_.norm());
    d_ = at * d + (1 - at) * d_;
    // Rotation: the quaternion's components; |dq/dt| ~ omega / 2, so its speed in px/s at the
    // radius R is 2 R |dq_hat| (design §3 pose-distance radius).
    dq_ = ad * (q - q_) / te + (1 - ad) * dq_;
    const double ar = oneEuroAlpha(te, opt_.mincutoff + opt_.beta * 2.0 * opt_.radius * dq_.norm());
    q_ = ar * q + (1 - ar) * q_;
    q_.normalize();  // back onto the unit sphere
  }
  DualQuaternion out = dualQuatFromRotationTranslation(quat(q_), d_);
  return out;
}

std::vector<PoseSample> filterPoses(const std::vector<PoseSample>& poses,
                                    const PoseFilterOptions& opt) {
  PoseFilter f(opt);
  std::vector<PoseSample> out;
  out.reserve(poses.size());
  for (const auto& p : poses) out.push_back(f.filter(p));
  return out;
}

std::vector<PoseSample> filterPosesOffline(const std::vector<PoseSample>& poses,
                                           const PoseFilterOptions& opt) {
  opt.validate();
  std::vector<PoseSample> out = poses;
  forEachSegment(poses, opt.max_gap, [&](std::size_t b, std::size_t e) {
    // Forward pass.
    PoseFilter fwd(opt);
    for (std::size_t i = b; i < e; ++i) out[i].pose = fwd.filter(poses[i].t, poses[i].pose);
    // Backward pass over the forward output, in reverse time (t -> -t keeps Te > 0): the
    // forward-backward (zero-phase) scheme.
    PoseFilter bwd(opt);
    for (std::size_t i = e; i-- > b;) out[i].pose = bwd.filter(-poses[i].t, out[i].pose);
  });
  // Keep the sequence's signs continuous (design §3).
  for (std::size_t i = 1; i < out.size(); ++i)
    out[i].pose = alignedTo(out[i - 1].pose, out[i].pose);
  return out;
}

}  // namespace dqm::capture
