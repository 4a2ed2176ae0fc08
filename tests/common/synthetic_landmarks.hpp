// Test helpers: synthetic MediaPipe landmark frames from known hand poses and body postures.
//
// Positions are built in the fixed frame W (design §3: px, origin at the image centre, x right, y up,
// z toward the camera) and converted to MediaPipe's normalised values with the exact inverse of
// capture::toWorld(), hand z made relative to the hand's wrist (whose total z goes into the pose
// wrist landmark), so capture's conversion recovers them to rounding.
#pragma once

#include <array>
#include <optional>
#include <random>

#include "dqm/capture/body_parts.hpp"
#include "dqm/capture/landmarks.hpp"
#include "dqm/capture/world.hpp"
#include "dqm/geometry/geometry.hpp"

namespace dqm::test {

using HandPoints = std::array<Vec3, capture::hand::kCount>;
using BodyPoints = std::array<Vec3, capture::pose::kCount>;

/// The right hand in its own spatial frame M (design §3), palm in the x-y plane facing +z, fingers
/// along +y, the index side at +x, origin at P9 (middle MCP), P10 exactly on +y, P5 exactly in
/// the x-y plane, the wrist P0 exactly on -y (so the planar frame has R = I too). Units px at
/// scale 1 (a hand ~160 px long); thumb and fingertips curl slightly toward +z.
inline HandPoints canonicalRightHand(double scale = 1.0) {
  HandPoints p{{
      {0, -90, 0},                                                    // 0 wrist
      {20, -75, 5},   {38, -55, 10},  {50, -38, 12},  {58, -22, 14},  // 1-4 thumb
      {22, -3, 0},    {24, 27, 3},    {25, 47, 6},    {26, 63, 9},    // 5-8 index
      {0, 0, 0},      {0, 30, 0},     {0, 52, 4},     {0, 70, 8},     // 9-12 middle
      {-20, -3, -1},  {-21, 25, 2},   {-22, 45, 5},   {-23, 60, 8},   // 13-16 ring
      {-38, -10, -2}, {-40, 12, 1},   {-42, 27, 3},   {-44, 40, 5},   // 17-20 pinky
  }};
  for (auto& v : p) v *= scale;
  return p;
}

/// The canonical hand of either side: the left hand is the mirror image (x -> -x) of the right.
inline HandPoints canonicalHand(capture::Hand side, double scale = 1.0) {
  HandPoints p = canonicalRightHand(scale);
  if (side == capture::Hand::kLeft)
    for (auto& v : p) v.x() = -v.x();
  return p;
}

/// Hand landmarks in W for the hand's spatial frame at pose T (p_W = R p_M + d).
inline HandPoints handInWorld(const RigidTransform& T, capture::Hand side, double scale = 1.0) {
  HandPoints p = canonicalHand(side, scale);
  for (auto& v : p) v = T.apply(v);
  return p;
}

/// A person standing upright facing the camera, arms hanging, in W px for a 640x480 image (the
/// person's left side is at +x). Every limb hangs straight down except the feet.
inline BodyPoints standingBody() {
  using namespace capture::pose;
  BodyPoints p;
  p.fill(Vec3::Zero());
  auto both = [&](int left, int right, double x, double y, double z = 0) {
    p[static_cast<std::size_t>(left)] = {x, y, z};
    p[static_cast<std::size_t>(right)] = {-x, y, z};
  };
  p[kNose] = {0, 190, -20};
  both(kLeftEyeInner, kRightEyeInner, 5, 200, -15);
  both(kLeftEye, kRightEye, 10, 200, -15);
  both(kLeftEyeOuter, kRightEyeOuter, 15, 200, -15);
  both(kLeftEar, kRightEar, 25, 195, 0);
  both(kMouthLeft, kMouthRight, 8, 175, -15);
  both(kLeftShoulder, kRightShoulder, 50, 140);
  both(kLeftElbow, kRightElbow, 50, 70);
  both(kLeftWrist, kRightWrist, 50, 5);
  both(kLeftPinky, kRightPinky, 55, -15);
  both(kLeftIndex, kRightIndex, 48, -20);
  both(kLeftThumb, kRightThumb, 44, -10);
  both(kLeftHip, kRightHip, 30, 0);
  both(kLeftKnee, kRightKnee, 30, -110);
  both(kLeftAnkle, kRightAnkle, 30, -220);
  both(kLeftHeel, kRightHeel, 30, -230, 10);
  both(kLeftFootIndex, kRightFootIndex, 35, -232, -25);
  return p;
}

/// Re-pose one limb: its child (and, through the chain, nothing else) moves to
/// parent + length * unit(direction), keeping the limb's current length when length <= 0.
/// For arm/leg chains call the upper limb first, then the lower one.
inline void setLimb(BodyPoints& b, capture::Limb l, const Vec3& direction, double length = 0) {
  const auto& li = capture::info(l);
  const Vec3 parent = 0.5 * (b[li.parent[0]] + b[li.parent[1]]);
  const Vec3 child = 0.5 * (b[li.child[0]] + b[li.child[1]]);
  const double len = length > 0 ? length : (child - parent).norm();
  const Vec3 target = parent + len * direction.normalized();
  if (l == capture::Limb::kSpine) {  // move both hips with the mid-hip
    const Vec3 shift = target - child;
    b[li.child[0]] += shift;
    b[li.child[1]] += shift;
  } else {
    // Move the child joint and everything below it in its chain by the same shift.
    using namespace capture::pose;
    const Vec3 shift = target - child;
    const int c = li.child[0];
    b[static_cast<std::size_t>(c)] += shift;
    auto also = [&](std::initializer_list<int> ix) {
      for (int i : ix) b[static_cast<std::size_t>(i)] += shift;
    };
    if (c == kLeftElbow) also({kLeftWrist, kLeftPinky, kLeftIndex, kLeftThumb});
    if (c == kRightElbow) also({kRightWrist, kRightPinky, kRightIndex, kRightThumb});
    if (c == kLeftWrist) also({kLeftPinky, kLeftIndex, kLeftThumb});
    if (c == kRightWrist) also({kRightPinky, kRightIndex, kRightThumb});
    if (c == kLeftKnee) also({kLeftAnkle, kLeftHeel, kLeftFootIndex});
    if (c == kRightKnee) also({kRightAnkle, kRightHeel, kRightFootIndex});
    if (c == kLeftAnkle) also({kLeftHeel, kLeftFootIndex});
    if (c == kRightAnkle) also({kRightHeel, kRightFootIndex});
  }
}

/// W -> normalised pose landmarks (exact inverse of toWorld), all with the given visibility.
inline capture::PoseLandmarks bodyToNormalized(const BodyPoints& b, int w, int h,
                                               double visibility = 0.99) {
  capture::PoseLandmarks out;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const Vec3 n = capture::toNormalized(b[i], w, h);
    out[i] = {n.x(), n.y(), n.z(), visibility};
  }
  return out;
}

/// W -> normalised hand landmarks with z relative to the hand's wrist: z_k = -(Z_k - Z_0) / w.
inline capture::HandLandmarks handToNormalized(const HandPoints& p, int w, int h) {
  capture::HandLandmarks out;
  const double z0 = capture::toNormalized(p[0], w, h).z();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 n = capture::toNormalized(p[i], w, h);
    out[i] = {n.x(), n.y(), n.z() - z0};
  }
  return out;
}

struct FrameSpec {
  double t = 0;
  std::int64_t frame = 0;
  int width = 640, height = 480;
  std::optional<BodyPoints> body;           ///< W px; nullopt = no pose this frame
  std::optional<HandPoints> right_hand;     ///< W px
  std::optional<HandPoints> left_hand;      ///< W px
  double visibility = 0.99;
};

/// One LandmarkFrame. When a body and a hand are both given, the body's wrist landmark is moved
/// onto the hand's wrist P0 (x, y and z), as the tracker reports them, so the hand's depth comes
/// out right through the pose wrist (design §3).
inline capture::LandmarkFrame makeFrame(const FrameSpec& s) {
  capture::LandmarkFrame f;
  f.t = s.t;
  f.frame = s.frame;
  f.width = s.width;
  f.height = s.height;
  if (s.body) {
    BodyPoints b = *s.body;
    if (s.right_hand) b[capture::pose::kRightWrist] = (*s.right_hand)[0];
    if (s.left_hand) b[capture::pose::kLeftWrist] = (*s.left_hand)[0];
    f.pose = bodyToNormalized(b, s.width, s.height, s.visibility);
  }
  if (s.right_hand) f.right_hand = handToNormalized(*s.right_hand, s.width, s.height);
  if (s.left_hand) f.left_hand = handToNormalized(*s.left_hand, s.width, s.height);
  return f;
}

/// Add Gaussian noise of sigma px (in W, i.e. sigma/w in normalised x and z, sigma/h in y) to
/// every landmark of a frame.
inline void addNoise(capture::LandmarkFrame& f, std::mt19937_64& rng, double sigma_px) {
  std::normal_distribution<double> n(0.0, sigma_px);
  const double w = f.width, h = f.height;
  if (f.pose)
    for (auto& l : *f.pose) {
      l.x += n(rng) / w;
      l.y += n(rng) / h;
      l.z += n(rng) / w;
    }
  for (auto* hand : {&f.left_hand, &f.right_hand})
    if (*hand)
      for (auto& l : **hand) {
        l.x += n(rng) / w;
        l.y += n(rng) / h;
        l.z += n(rng) / w;
      }
}

/// Rotation about a unit axis (radians) as a matrix.
inline Mat3 rotationAbout(const Vec3& axis, double angle) {
  return rotationMatrix(quatFromAxisAngle(axis, angle));
}

/// Frame `frame` at time t of the standing body with its left thigh turned by `angle` rad about z
/// (in the image plane) from pointing down; no hands.
inline capture::LandmarkFrame thighFrame(double t, std::int64_t frame, double angle) {
  BodyPoints b = standingBody();
  setLimb(b, capture::Limb::kLeftUpperLeg, rotationAbout({0, 0, 1}, angle) * Vec3(0, -1, 0));
  FrameSpec s;
  s.t = t;
  s.frame = frame;
  s.body = b;
  return makeFrame(s);
}

}  // namespace dqm::test
