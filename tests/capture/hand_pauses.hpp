// Test/bench helper: a right hand that pauses and moves, as landmark frames with Gaussian jitter
// (issue 12: 4 pauses of 5 s, 2 s moves between them, sigma px on every coordinate, any fps).
//
// The hand's spatial frame M (design §3) follows pose i during pause i and a smoothstep blend of
// (rotation angles, translation) during the move from pose i to pose i+1. The truth of pause i is
// what the capture computes from the NOISE-FREE frame of that pause (planar or spatial), so
// planar and spatial modes are checked against their own exact pose.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "capture/camera_frame_scenes.hpp"
#include "common/synthetic_landmarks.hpp"
#include "dqm/capture/body_pose.hpp"
#include "dqm/capture/hand_pose.hpp"
#include "dqm/capture/recorder.hpp"

namespace dqm::test {

struct HandPause {
  double angle_z, tilt_x, tilt_y;  ///< radians: R = Rz(angle_z) Rx(tilt_x) Ry(tilt_y)
  Vec3 d;                          ///< P9 in W, px
};

inline std::vector<HandPause> fourHandPauses() {
  constexpr double deg = M_PI / 180.0;
  return {{0.0, 0.0, 0.0, {-120, 40, 0}},
          {40 * deg, 10 * deg, -10 * deg, {80, 60, 30}},
          {-30 * deg, -15 * deg, 15 * deg, {20, -90, -20}},
          {10 * deg, 5 * deg, 0.0, {150, 0, 10}}};
}

inline RigidTransform handPauseTransform(const HandPause& p) {
  return {rotationAbout({0, 0, 1}, p.angle_z) * rotationAbout({1, 0, 0}, p.tilt_x) *
              rotationAbout({0, 1, 0}, p.tilt_y),
          p.d};
}

struct PauseSequence {
  std::vector<capture::LandmarkFrame> frames;
  std::vector<double> begin, end;               ///< pause i spans [begin[i], end[i]] s
  std::vector<DualQuaternion> planar, spatial;  ///< the truth of pause i in each mode
};

/// Pauses of pause_s seconds with move_s-second moves between them, sampled at fps, every
/// landmark coordinate (body and hand) jittered by N(0, sigma) px. Fixed seed: reproducible.
inline PauseSequence handPausesAndMoves(double fps, double sigma, std::uint64_t seed,
                                        const std::vector<HandPause>& pauses = fourHandPauses(),
                                        double pause_s = 5.0, double move_s = 2.0) {
  PauseSequence out;
  const double period = pause_s + move_s;
  const double total = static_cast<double>(pauses.size()) * period - move_s;
  auto frameOf = [&](const HandPause& h, double t, std::int64_t k) {
    FrameSpec s;
    s.t = t;
    s.frame = k;
    s.body = standingBody();
    s.right_hand = handInWorld(handPauseTransform(h), capture::Hand::kRight);
    return makeFrame(s);
  };
  for (std::size_t i = 0; i < pauses.size(); ++i) {
    out.begin.push_back(static_cast<double>(i) * period);
    out.end.push_back(static_cast<double>(i) * period + pause_s);
    const capture::WorldFrame w = capture::toWorld(frameOf(pauses[i], 0, 0));
    out.planar.push_back(
        *capture::partPose(w, capture::BodyPart::of(capture::Hand::kRight), capture::Space::kPlanar)
             .pose);
    out.spatial.push_back(*capture::partPose(w, capture::BodyPart::of(capture::Hand::kRight),
                                             capture::Space::kSpatial)
                               .pose);
  }
  std::mt19937_64 rng(seed);
  for (std::int64_t k = 0;; ++k) {
    const double t = static_cast<double>(k) / fps;
    if (t > total + 1e-9) break;
    const std::size_t i = std::min(pauses.size() - 1, static_cast<std::size_t>(t / period));
    const double local = t - static_cast<double>(i) * period;
    HandPause h = pauses[i];
    if (local > pause_s && i + 1 < pauses.size()) {  // moving to the next pause (smoothstep)
      double s = (local - pause_s) / move_s;
      s = s * s * (3 - 2 * s);
      const HandPause& n = pauses[i + 1];
      h = {h.angle_z + s * (n.angle_z - h.angle_z), h.tilt_x + s * (n.tilt_x - h.tilt_x),
           h.tilt_y + s * (n.tilt_y - h.tilt_y), h.d + s * (n.d - h.d)};
    }
    capture::LandmarkFrame f = frameOf(h, t, k);
    if (sigma > 0) addNoise(f, rng, sigma);
    out.frames.push_back(f);
  }
  return out;
}

/// The same scene in the metric camera frame C (bench/driver_depth_noise part 2): the metric
/// synthetic right hand (camera_frame_scenes.hpp, 0.19 m) ~0.6 m from a 60 deg camera at
/// 640x480, 4 pauses of pause_s with move_s moves, sigma px of jitter on every image landmark and
/// world_noise_m on every world-landmark coordinate. The truth (spatial) is design §3's rule on the
/// noise-free hand in C; `planar` is left empty. Fixed seed: reproducible.
inline PauseSequence handPausesInC(double fps, double sigma, double world_noise_m, std::uint64_t seed,
                                   double pause_s = 5.0, double move_s = 2.0) {
  struct PauseC {
    double angle_z, tilt_x, tilt_y;
    Vec3 d;  ///< the hand's centroid in C, m
  };
  constexpr double deg = M_PI / 180.0;
  const std::vector<PauseC> pauses{{0.0, 0.0, 0.0, {-0.12, 0.04, -0.60}},
                                   {40 * deg, 10 * deg, -10 * deg, {0.08, 0.06, -0.57}},
                                   {-30 * deg, -15 * deg, 15 * deg, {0.02, -0.09, -0.62}},
                                   {10 * deg, 5 * deg, 0.0, {0.15, 0.0, -0.59}}};
  auto transformOf = [](const PauseC& p) {
    return RigidTransform{rotationAbout({0, 0, 1}, p.angle_z) * rotationAbout({1, 0, 0}, p.tilt_x) *
                              rotationAbout({0, 1, 0}, p.tilt_y),
                          p.d};
  };
  const double period = pause_s + move_s;
  const double total = static_cast<double>(pauses.size()) * period - move_s;
  const capture::CameraIntrinsics k = capture::intrinsicsFromFov(640, 480, capture::kDefaultHorizontalFovDeg);
  const auto obj = centred(syntheticHand());
  PauseSequence out;
  for (std::size_t i = 0; i < pauses.size(); ++i) {
    out.begin.push_back(static_cast<double>(i) * period);
    out.end.push_back(static_cast<double>(i) * period + pause_s);
    std::array<Vec3, capture::hand::kCount> inC;
    for (std::size_t j = 0; j < obj.size(); ++j) inC[j] = transformOf(pauses[i]).apply(obj[j]);
    out.spatial.push_back(dualQuatFromRigid(capture::handFrameSpatial(inC, capture::Hand::kRight)));
  }
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, 1);
  for (std::int64_t n = 0;; ++n) {
    const double t = static_cast<double>(n) / fps;
    if (t > total + 1e-9) break;
    const std::size_t i = std::min(pauses.size() - 1, static_cast<std::size_t>(t / period));
    const double local = t - static_cast<double>(i) * period;
    PauseC p = pauses[i];
    if (local > pause_s && i + 1 < pauses.size()) {
      double u = (local - pause_s) / move_s;
      u = u * u * (3 - 2 * u);
      const PauseC& q = pauses[i + 1];
      p = {p.angle_z + u * (q.angle_z - p.angle_z), p.tilt_x + u * (q.tilt_x - p.tilt_x),
           p.tilt_y + u * (q.tilt_y - p.tilt_y), p.d + u * (q.d - p.d)};
    }
    const auto img = imageOf(k, transformOf(p), obj, sigma, rng);
    capture::LandmarkFrame f;
    f.t = t;
    f.frame = n;
    f.width = k.width;
    f.height = k.height;
    capture::HandLandmarks h{};
    capture::WorldLandmarks21 w{};
    for (std::size_t j = 0; j < obj.size(); ++j) {
      h[j] = {img[j].x() / k.width, img[j].y() / k.height, 0};
      // MediaPipe's world axes: x right, y down, z away
      w[j] = {obj[j].x() + world_noise_m * g(rng), -obj[j].y() + world_noise_m * g(rng),
              -obj[j].z() + world_noise_m * g(rng)};
    }
    f.right_hand = h;
    f.right_hand_world = w;
    out.frames.push_back(f);
  }
  return out;
}

/// Key-position capture of the right hand in C over handPausesInC (metric defaults).
inline std::vector<capture::PoseSample> captureHandKeysInC(const PauseSequence& seq) {
  capture::RecorderOptions o;
  o.mode = capture::CaptureMode::hand(capture::Hand::kRight, capture::Space::kSpatial, true);
  o.frame = capture::PoseFrame::kCamera;
  o.camera = capture::intrinsicsFromFov(640, 480, capture::kDefaultHorizontalFovDeg);
  o.keys = capture::KeyPositionOptions::metricDefaults();
  return capture::captureSequence(seq.frames, o).tracks.at(0).key_positions;
}

/// How the key positions of one capture compare with the truth of a PauseSequence.
struct PauseScore {
  std::size_t keys = 0;         ///< key positions found
  std::size_t matched = 0;      ///< keys taken inside a pause, within the tolerances, one per pause
  std::size_t detected = 0;     ///< pauses with at least one key taken inside (any accuracy)
  std::size_t during_move = 0;  ///< keys taken outside every pause
  double max_angle_deg = 0;     ///< over the keys taken inside a pause
  double max_distance = 0;      ///< px, same keys
};

inline PauseScore scorePauses(const std::vector<capture::PoseSample>& keys,
                              const PauseSequence& seq, capture::Space space, double tol_deg = 1.0,
                              double tol_px = 2.0) {
  PauseScore s;
  s.keys = keys.size();
  const auto& truth = space == capture::Space::kPlanar ? seq.planar : seq.spatial;
  std::vector<bool> used(truth.size(), false), seen(truth.size(), false);
  for (const auto& k : keys) {
    std::size_t i = 0;
    while (i < truth.size() && !(k.t >= seq.begin[i] - 1e-9 && k.t <= seq.end[i] + 1e-9)) ++i;
    if (i == truth.size()) {
      ++s.during_move;
      continue;
    }
    if (!seen[i]) ++s.detected;
    seen[i] = true;
    const Quaternion r = truth[i].real.conjugate() * k.pose.real.normalized();
    const double angle = 2.0 * std::atan2(r.vec().norm(), std::abs(r.w)) * 180.0 / M_PI;
    const double dist = (translation(k.pose) - translation(truth[i])).norm();
    s.max_angle_deg = std::max(s.max_angle_deg, angle);
    s.max_distance = std::max(s.max_distance, dist);
    if (!used[i] && angle <= tol_deg && dist <= tol_px) {
      used[i] = true;
      ++s.matched;
    }
  }
  return s;
}

/// Key-position capture of the right hand over a PauseSequence (command start and stop).
inline std::vector<capture::PoseSample> captureHandKeys(
    const PauseSequence& seq, capture::Space space, const capture::KeyPositionOptions& keys = {}) {
  capture::RecorderOptions o;
  o.mode = capture::CaptureMode::hand(capture::Hand::kRight, space, true);
  o.keys = keys;
  const capture::Capture c = capture::captureSequence(seq.frames, o);
  return c.tracks.at(0).key_positions;
}

}  // namespace dqm::test
