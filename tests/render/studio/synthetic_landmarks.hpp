// Test data: a landmark sequence of a standing person whose right hand pauses at known key poses
// (design §4.7: "the user pauses, the pose is stored"), in MediaPipe's normalised image values.
// Hand key pose k: middle-finger MCP P9 at d_k (W pixels), fingers rotated by theta_k about W's z
// (palm to the camera: R = Rz(theta_k), design §3).
#pragma once

#include <cmath>
#include <vector>

#include "dqm/capture/landmarks.hpp"

namespace dqm::studio::testdata {

struct HandKey {
  Vec3 d;        ///< P9 in W pixels
  double theta;  ///< radians about z
};

inline std::vector<HandKey> defaultKeys() {
  return {{Vec3(-120, 40, 0), 0.0}, {Vec3(-20, 90, 0), 0.4}, {Vec3(80, 60, 0), 0.9},
          {Vec3(140, -30, 0), 0.3}};
}

struct Sequence {
  std::vector<capture::LandmarkFrame> frames;
  std::vector<HandKey> keys;
  double fps = 30, hold = 4.6, move = 1.0;
};

/// Normalised image coordinates of a W point (inverse of capture::toWorld).
inline capture::HandLandmark toImage(const Vec3& P, int w, int h) {
  return {P.x() / w + 0.5, 0.5 - P.y() / h, -P.z() / w};
}

inline Sequence makeSequence(std::vector<HandKey> keys = defaultKeys(), double fps = 30) {
  Sequence s;
  s.keys = keys;
  s.fps = fps;
  const int w = 640, h = 480;
  auto frameAt = [&](std::int64_t index, const Vec3& d, double theta) {
    capture::LandmarkFrame f;
    f.t = static_cast<double>(index) / fps;
    f.frame = index;
    f.width = w;
    f.height = h;
    const double c = std::cos(theta), sn = std::sin(theta);
    auto hand = [&](double x, double y) {  // hand frame (x toward the index MCP, y to the fingers)
      return toImage(d + Vec3(c * x - sn * y, sn * x + c * y, 0), w, h);
    };
    capture::HandLandmarks H{};
    // Fingers: index (x = 22), middle (0), ring (-20), little (-38); joints every 22 px.
    const double fx[4] = {22, 0, -20, -38};
    H[capture::hand::kWrist] = hand(0, -70);
    for (int k = 0; k < 4; ++k)
      for (int j = 0; j < 4; ++j) H[static_cast<std::size_t>(5 + 4 * k + j)] = hand(fx[k], 22.0 * j);
    for (int j = 0; j < 4; ++j) H[static_cast<std::size_t>(1 + j)] = hand(30 + 10 * j, -55 + 18 * j);
    f.right_hand = H;
    capture::PoseLandmarks P{};
    auto body = [&](int i, double X, double Y) {
      const auto q = toImage(Vec3(X, Y, 0), w, h);
      P[static_cast<std::size_t>(i)] = {q.x, q.y, 0, 0.95};
    };
    for (int i = 0; i < capture::pose::kCount; ++i) body(i, 0, 150);  // face points near the head
    body(capture::pose::kNose, 0, 170);
    body(capture::pose::kLeftEye, 15, 180);
    body(capture::pose::kRightEye, -15, 180);
    body(capture::pose::kLeftEar, 30, 172);
    body(capture::pose::kRightEar, -30, 172);
    body(capture::pose::kLeftShoulder, 70, 100);
    body(capture::pose::kRightShoulder, -70, 100);
    body(capture::pose::kLeftElbow, 90, 20);
    body(capture::pose::kLeftWrist, 100, -60);
    body(capture::pose::kLeftHip, 45, -80);
    body(capture::pose::kRightHip, -45, -80);
    body(capture::pose::kLeftKnee, 50, -160);
    body(capture::pose::kRightKnee, -50 + 0.2 * d.x(), -160);
    body(capture::pose::kLeftAnkle, 50, -230);
    body(capture::pose::kRightAnkle, -50 + 0.3 * d.x(), -232);
    // The right arm reaches for the hand: wrist at the hand's wrist, elbow between.
    const Vec3 wrist = d + Vec3(sn * 70, -c * 70, 0);
    body(capture::pose::kRightWrist, wrist.x(), wrist.y());
    body(capture::pose::kRightElbow, 0.5 * (wrist.x() - 70), 0.5 * (wrist.y() + 100) - 20);
    for (int i : {capture::pose::kRightPinky, capture::pose::kRightIndex, capture::pose::kRightThumb})
      body(i, wrist.x(), wrist.y());
    f.pose = P;
    return f;
  };
  std::int64_t index = 0;
  const auto holdFrames = static_cast<std::int64_t>(std::lround(s.hold * fps));
  const auto moveFrames = static_cast<std::int64_t>(std::lround(s.move * fps));
  for (std::size_t k = 0; k < keys.size(); ++k) {
    for (std::int64_t i = 0; i < holdFrames; ++i) s.frames.push_back(frameAt(index++, keys[k].d, keys[k].theta));
    if (k + 1 == keys.size()) break;
    for (std::int64_t i = 1; i <= moveFrames; ++i) {
      const double a = static_cast<double>(i) / static_cast<double>(moveFrames);
      const double e = a * a * (3 - 2 * a);  // smoothstep
      s.frames.push_back(frameAt(index++, (1 - e) * keys[k].d + e * keys[k + 1].d,
                                 (1 - e) * keys[k].theta + e * keys[k + 1].theta));
    }
  }
  return s;
}

}  // namespace dqm::studio::testdata
