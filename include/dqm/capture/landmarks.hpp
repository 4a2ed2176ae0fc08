// dqmotion capture: the landmark model (MediaPipe Holistic's output, design §1.1, §3).
//
// Coordinates are MediaPipe's NORMALISED IMAGE values: x, y in [0, 1] from the top-left corner,
// y down; z is relative depth (smaller = closer to the camera) on the same scale as x. For pose
// landmarks z is relative to the hips' midpoint; for hand landmarks z is relative to the hand's
// wrist. Conversion into the fixed frame W (pixels, origin at the image centre, x right, y up,
// z toward the camera) is toWorld() below (design §3).
//
// Optionally a frame also holds the models' METRIC WORLD landmarks (WorldLandmark below), exactly
// as MediaPipe gives them: metres, axes those of MediaPipe's image frame (x right, y DOWN, z AWAY
// from the camera, i.e. smaller z = closer, as the image landmarks' z), already rotated by the ROI
// rotation so that they line up with the image (MediaPipe world_landmark_projection_calculator.cc);
// origin at the hips' midpoint for the pose (pose_landmark/tensors_to_pose_landmarks_and_
// segmentation.pbtxt: "real-world 3D coordinates in meters with the origin at the center between
// hips") and at the hand's approximate geometric centre for a hand (hand_landmark/
// hand_landmark_cpu.pbtxt: "origin in the center of the given ROI"; measured ~2 cm from the
// centroid of the 21 points). They carry no position in the camera: only shape, size and
// rotation. toWAxes() turns one into W's axes (x right, y up, z toward the camera) without
// changing its units or origin.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include "dqm/geometry/types.hpp"

namespace dqm::capture {

/// MediaPipe Pose's 33 landmark indices.
namespace pose {
enum Index : int {
  kNose = 0,
  kLeftEyeInner = 1,
  kLeftEye = 2,
  kLeftEyeOuter = 3,
  kRightEyeInner = 4,
  kRightEye = 5,
  kRightEyeOuter = 6,
  kLeftEar = 7,
  kRightEar = 8,
  kMouthLeft = 9,
  kMouthRight = 10,
  kLeftShoulder = 11,
  kRightShoulder = 12,
  kLeftElbow = 13,
  kRightElbow = 14,
  kLeftWrist = 15,
  kRightWrist = 16,
  kLeftPinky = 17,
  kRightPinky = 18,
  kLeftIndex = 19,
  kRightIndex = 20,
  kLeftThumb = 21,
  kRightThumb = 22,
  kLeftHip = 23,
  kRightHip = 24,
  kLeftKnee = 25,
  kRightKnee = 26,
  kLeftAnkle = 27,
  kRightAnkle = 28,
  kLeftHeel = 29,
  kRightHeel = 30,
  kLeftFootIndex = 31,
  kRightFootIndex = 32,
};
inline constexpr int kCount = 33;
/// MediaPipe's snake_case name of landmark i (its PoseLandmark enum lower-cased, as Pose2Sim's
/// BlazePose marker set names them: "nose", "left_eye_inner", ..., "right_foot_index");
/// "" outside [0, 33).
inline std::string_view name(int i) {
  static constexpr std::string_view kNames[kCount] = {
      "nose",           "left_eye_inner", "left_eye",        "left_eye_outer",
      "right_eye_inner", "right_eye",     "right_eye_outer", "left_ear",
      "right_ear",      "mouth_left",     "mouth_right",     "left_shoulder",
      "right_shoulder", "left_elbow",     "right_elbow",     "left_wrist",
      "right_wrist",    "left_pinky",     "right_pinky",     "left_index",
      "right_index",    "left_thumb",     "right_thumb",     "left_hip",
      "right_hip",      "left_knee",      "right_knee",      "left_ankle",
      "right_ankle",    "left_heel",      "right_heel",      "left_foot_index",
      "right_foot_index"};
  return i >= 0 && i < kCount ? kNames[i] : std::string_view();
}
}  // namespace pose

/// MediaPipe Hands' 21 landmark indices.
namespace hand {
enum Index : int {
  kWrist = 0,
  kThumbCmc = 1,
  kThumbMcp = 2,
  kThumbIp = 3,
  kThumbTip = 4,
  kIndexMcp = 5,
  kIndexPip = 6,
  kIndexDip = 7,
  kIndexTip = 8,
  kMiddleMcp = 9,
  kMiddlePip = 10,
  kMiddleDip = 11,
  kMiddleTip = 12,
  kRingMcp = 13,
  kRingPip = 14,
  kRingDip = 15,
  kRingTip = 16,
  kPinkyMcp = 17,
  kPinkyPip = 18,
  kPinkyDip = 19,
  kPinkyTip = 20,
};
inline constexpr int kCount = 21;
}  // namespace hand

struct PoseLandmark {
  double x = 0, y = 0, z = 0;
  double visibility = 0;  ///< MediaPipe's visibility in [0, 1]
};
struct HandLandmark {
  double x = 0, y = 0, z = 0;
};

using PoseLandmarks = std::array<PoseLandmark, pose::kCount>;
using HandLandmarks = std::array<HandLandmark, hand::kCount>;

/// A metric world landmark: metres, MediaPipe's axes (x right, y down, z away from the camera).
struct WorldLandmark {
  double x = 0, y = 0, z = 0;
};
/// MediaPipe Pose world landmarks (origin at the hips' midpoint), pose::Index order.
using WorldLandmarks33 = std::array<WorldLandmark, pose::kCount>;
/// MediaPipe Hands world landmarks (origin near the hand's centre), hand::Index order.
using WorldLandmarks21 = std::array<WorldLandmark, hand::kCount>;

/// One frame of tracker output. Absent parts are std::nullopt.
/// Hands are named as MediaPipe Holistic names them (left_hand = the person's left hand).
struct LandmarkFrame {
  double t = 0;           ///< seconds since the start of the source
  std::int64_t frame = 0;  ///< frame number in the source, from 0
  int width = 0, height = 0;  ///< source image size in pixels
  std::optional<PoseLandmarks> pose;
  std::optional<HandLandmarks> left_hand;
  std::optional<HandLandmarks> right_hand;
  /// Metric world landmarks (see the top of this file); absent when the part is absent or the
  /// source did not provide them (landmark files written before they existed).
  std::optional<WorldLandmarks33> pose_world{};
  std::optional<WorldLandmarks21> left_hand_world{};
  std::optional<WorldLandmarks21> right_hand_world{};
};

/// Normalised image coordinates -> W (design §3): X = (x - 0.5) w, Y = (0.5 - y) h, Z = -z w.
inline Vec3 toWorld(double x, double y, double z, int width, int height) {
  return {(x - 0.5) * width, (0.5 - y) * height, -z * width};
}

/// A world landmark in W's axes (x right, y up, z toward the camera), still metres about the same
/// origin: (x, -y, -z), a half turn about x (a proper rotation, no mirroring).
inline Vec3 toWAxes(const WorldLandmark& p) {
  return {p.x, -p.y, -p.z};
}

}  // namespace dqm::capture
