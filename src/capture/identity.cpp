#include "dqm/capture/identity.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>

namespace dqm::capture {

namespace {

/// Where a part is and how big it is in the image (pixels), at time t.
struct Seen {
  double cx = 0, cy = 0, scale = 0, t = 0;
};

double px(double v, int size) { return v * static_cast<double>(size); }

std::optional<Seen> bodySeen(const LandmarkFrame& f) {
  if (!f.pose) return std::nullopt;
  const auto& p = *f.pose;
  auto mid = [&](int a, int b, bool xAxis) {
    return xAxis ? px((p[a].x + p[b].x) / 2, f.width) : px((p[a].y + p[b].y) / 2, f.height);
  };
  const double sx = mid(pose::kLeftShoulder, pose::kRightShoulder, true), sy = mid(pose::kLeftShoulder, pose::kRightShoulder, false);
  const double hx = mid(pose::kLeftHip, pose::kRightHip, true), hy = mid(pose::kLeftHip, pose::kRightHip, false);
  Seen s{(sx + hx) / 2, (sy + hy) / 2, std::hypot(sx - hx, sy - hy), f.t};  // torso midpoint, torso length
  if (!std::isfinite(s.cx) || !std::isfinite(s.cy) || !(s.scale > 1e-6)) return std::nullopt;
  return s;
}

std::optional<Seen> handSeen(const LandmarkFrame& f, const std::optional<HandLandmarks>& h) {
  if (!h) return std::nullopt;
  const auto& w = (*h)[hand::kWrist];
  const auto& m = (*h)[hand::kMiddleMcp];
  Seen s{px(w.x, f.width), px(w.y, f.height), std::hypot(px(m.x - w.x, f.width), px(m.y - w.y, f.height)), f.t};
  if (!std::isfinite(s.cx) || !std::isfinite(s.cy) || !(s.scale > 1e-6)) return std::nullopt;
  return s;
}

/// Why `now` cannot be the same part as `before` (empty: it can).
std::string jump(const Seen& before, const Seen& now, double maxJump, double maxSpeed, const IdentityOptions& o,
                 const char* part, const char* unit) {
  const double dt = std::max(0.0, now.t - before.t);
  const double s = std::min(before.scale, now.scale);
  const double moved = std::hypot(now.cx - before.cx, now.cy - before.cy) / s;  // in body scales
  char buf[160];
  if (moved > maxJump + maxSpeed * dt) {
    std::snprintf(buf, sizeof buf, "%s moved %.1f %s in %.3f s", part, moved, unit, dt);
    return buf;
  }
  const double ratio = now.scale / before.scale;
  if (std::abs(std::log(ratio)) > std::log(o.max_scale_step) + o.max_scale_rate * dt) {
    std::snprintf(buf, sizeof buf, "%s size changed x%.2f in %.3f s", part, ratio, dt);
    return buf;
  }
  return {};
}

}  // namespace

std::vector<IdentitySplit> findIdentitySplits(std::span<const LandmarkFrame> frames, const IdentityOptions& o) {
  for (double v : {o.body_max_speed, o.body_max_jump, o.hand_max_speed, o.hand_max_jump, o.max_scale_rate})
    if (!(v > 0) || !std::isfinite(v)) throw std::invalid_argument("identity split options must be positive");
  if (!(o.max_scale_step > 1) || !std::isfinite(o.max_scale_step))
    throw std::invalid_argument("identity split: max_scale_step must be > 1");
  std::vector<IdentitySplit> splits;
  std::optional<Seen> lastBody, lastLeft, lastRight;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const LandmarkFrame& f = frames[i];
    const auto b = bodySeen(f);
    const auto l = handSeen(f, f.left_hand), r = handSeen(f, f.right_hand);
    std::string why;
    if (b && lastBody) why = jump(*lastBody, *b, o.body_max_jump, o.body_max_speed, o, "body", "torso lengths");
    if (why.empty() && !b) {  // hands judge identity only where no body is seen
      if (l && lastLeft) why = jump(*lastLeft, *l, o.hand_max_jump, o.hand_max_speed, o, "left hand", "palm lengths");
      if (why.empty() && r && lastRight)
        why = jump(*lastRight, *r, o.hand_max_jump, o.hand_max_speed, o, "right hand", "palm lengths");
    }
    if (!why.empty()) {
      splits.push_back({i, f.t, f.frame, why});
      lastBody.reset();  // a new person: what was seen of the old one says nothing of them
      lastLeft.reset();
      lastRight.reset();
    }
    if (b) lastBody = b;
    if (l) lastLeft = l;
    if (r) lastRight = r;
  }
  return splits;
}

std::vector<int> segmentOfFrames(std::size_t frameCount, std::span<const IdentitySplit> splits) {
  std::vector<int> seg(frameCount, 0);
  int s = 0;
  std::size_t next = 0;
  for (std::size_t i = 0; i < frameCount; ++i) {
    while (next < splits.size() && splits[next].index <= i) {
      ++s;
      ++next;
    }
    seg[i] = s;
  }
  return seg;
}

}  // namespace dqm::capture
