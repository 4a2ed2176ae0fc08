// Reliability helpers: deterministic synthetic landmark frames (a standing person whose right hand
// pauses at a key pose for 6 s, then moves for 3 s to the next, cyclically), used by the crash
// test's child, the soak driver and the robustness tests.
//
// Frames are MediaPipe-normalised (design §3 / landmarks.hpp): x, y in [0, 1] from the top-left,
// y down, z relative depth in units of the image width; hand z relative to the wrist.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "dqm/capture/landmarks.hpp"

namespace dqm::test {

struct SyntheticOptions {
  double fps = 60;
  int width = 640, height = 480;
  double hold_s = 6.0;   ///< pause at each key pose (the detector needs 4 s of it, design §4.7)
  double move_s = 3.0;   ///< then move to the next
  double noise_px = 0.5; ///< deterministic jitter amplitude (pixels)
};

/// A reproducible hash of (frame, index) -> [-1, 1] (SplitMix64 finaliser, Steele et al. 2014).
inline double jitter(std::uint64_t k, std::uint64_t i) {
  std::uint64_t z = k * 0x9E3779B97F4A7C15ull + i * 0xBF58476D1CE4E5B9ull + 0x94D049BB133111EBull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

/// The right hand's pose at time t: in-plane angle (rad), tilt about x (rad), centre in W (px).
struct HandPose {
  double angle = 0, tilt = 0, cx = 0, cy = 0, cz = 0;
};

inline HandPose keyHandPose(int i) {
  static constexpr std::array<HandPose, 6> keys{{
      {0.0, 0.0, 120, 40, 0},
      {0.5, 0.2, 160, 90, 10},
      {-0.4, -0.3, 90, 120, -20},
      {1.0, 0.1, 40, 60, 5},
      {0.2, 0.5, 150, -10, 0},
      {-0.8, 0.0, 110, 10, 15},
  }};
  return keys[static_cast<std::size_t>(((i % 6) + 6) % 6)];
}

inline HandPose handPoseAt(double t, const SyntheticOptions& o) {
  const double period = o.hold_s + o.move_s;
  const double c = std::floor(t / period);
  const double s = t - c * period;
  const int i = static_cast<int>(c);
  const HandPose a = keyHandPose(i), b = keyHandPose(i + 1);
  if (s < o.hold_s) return a;
  const double u = 0.5 - 0.5 * std::cos(std::numbers::pi * (s - o.hold_s) / o.move_s);  // ease in/out
  return {a.angle + u * (b.angle - a.angle), a.tilt + u * (b.tilt - a.tilt), a.cx + u * (b.cx - a.cx),
          a.cy + u * (b.cy - a.cy), a.cz + u * (b.cz - a.cz)};
}

/// Frame k of the synthetic sequence (t = k / fps).
inline capture::LandmarkFrame syntheticFrame(std::int64_t k, const SyntheticOptions& o = {}) {
  using namespace capture;
  LandmarkFrame f;
  f.frame = k;
  f.t = static_cast<double>(k) / o.fps;
  f.width = o.width;
  f.height = o.height;
  const auto uk = static_cast<std::uint64_t>(k);
  const double w = o.width, h = o.height;
  auto toNorm = [&](double X, double Y, double Z, std::uint64_t idx) {
    X += o.noise_px * jitter(uk, 3 * idx);
    Y += o.noise_px * jitter(uk, 3 * idx + 1);
    Z += o.noise_px * jitter(uk, 3 * idx + 2);
    return std::array<double, 3>{X / w + 0.5, 0.5 - Y / h, -Z / w};  // inverse of toWorld (design §3)
  };

  // The right hand: a planar template (px, hand frame: y along the fingers, x across the palm),
  // tilted about x then turned in the image plane, then moved to the pose's centre.
  static constexpr std::array<std::array<double, 2>, hand::kCount> tmpl{{
      {0, 0},     {-25, 15}, {-40, 30}, {-50, 45}, {-58, 60},   // wrist, thumb
      {-24, 80},  {-26, 110}, {-27, 128}, {-28, 145},          // index
      {-6, 84},   {-6, 116}, {-6, 136}, {-6, 154},              // middle
      {12, 80},   {13, 108}, {14, 126}, {15, 142},              // ring
      {28, 72},   {31, 94},  {33, 108}, {35, 121},              // pinky
  }};
  const HandPose p = handPoseAt(f.t, o);
  const double ca = std::cos(p.angle), sa = std::sin(p.angle), ct = std::cos(p.tilt), st = std::sin(p.tilt);
  HandLandmarks hand{};
  std::array<double, 3> wristW{};
  for (std::size_t i = 0; i < tmpl.size(); ++i) {
    const double x = tmpl[i][0], y = tmpl[i][1] - 80;  // centre about the MCP row
    const double y1 = ct * y, z1 = st * y;             // tilt about x
    const double X = p.cx + ca * x - sa * y1, Y = p.cy + sa * x + ca * y1, Z = p.cz + z1;
    const auto n = toNorm(X, Y, Z, 100 + i);
    if (i == 0) wristW = n;
    hand[i] = {n[0], n[1], n[2] - wristW[2]};  // hand z is relative to the wrist
  }

  // The body: a standing figure (px in W), the right arm reaching to the hand's wrist.
  PoseLandmarks body{};
  const double hx = hand[0].x, hy = hand[0].y;
  const double wristX = (hx - 0.5) * w, wristY = (0.5 - hy) * h;
  std::array<std::array<double, 3>, pose::kCount> pts{};
  auto set = [&](int i, double X, double Y, double Z) { pts[static_cast<std::size_t>(i)] = {X, Y, Z}; };
  set(pose::kNose, 0, 150, 20);
  for (int i = 1; i <= 10; ++i) set(i, (i % 2 ? -1 : 1) * (5.0 + i), 155 + (i > 8 ? -12 : 0), 10);
  set(pose::kLeftShoulder, -60, 100, 0);
  set(pose::kRightShoulder, 60, 100, 0);
  set(pose::kLeftElbow, -80, 20, 0);
  set(pose::kLeftWrist, -85, -50, 10);
  set(pose::kRightWrist, wristX, wristY, p.cz);
  set(pose::kRightElbow, 0.5 * (60 + wristX) + 20, 0.5 * (100 + wristY) - 20, 0);
  set(pose::kLeftPinky, -88, -60, 10);
  set(pose::kLeftIndex, -84, -64, 10);
  set(pose::kLeftThumb, -80, -58, 12);
  set(pose::kRightPinky, wristX + 8, wristY + 12, p.cz);
  set(pose::kRightIndex, wristX - 6, wristY + 16, p.cz);
  set(pose::kRightThumb, wristX - 12, wristY + 8, p.cz);
  set(pose::kLeftHip, -40, -100, 0);
  set(pose::kRightHip, 40, -100, 0);
  set(pose::kLeftKnee, -42, -170, 5);
  set(pose::kRightKnee, 42, -170, 5);
  set(pose::kLeftAnkle, -44, -230, 0);
  set(pose::kRightAnkle, 44, -230, 0);
  set(pose::kLeftHeel, -46, -236, -5);
  set(pose::kRightHeel, 46, -236, -5);
  set(pose::kLeftFootIndex, -40, -238, 15);
  set(pose::kRightFootIndex, 40, -238, 15);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto n = toNorm(pts[i][0], pts[i][1], pts[i][2], i);
    body[i] = {n[0], n[1], n[2], 0.95};
  }
  // The pose wrist's z and the hand wrist agree (the hand's z is added to the pose wrist's z).
  body[pose::kRightWrist].z = wristW[2];
  f.pose = body;
  f.right_hand = hand;
  return f;
}

}  // namespace dqm::test
