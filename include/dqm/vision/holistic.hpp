// dqmotion vision: the Holistic tracker — MediaPipe Holistic's pose + both hands pipeline on the
// models of @mediapipe/holistic@0.5.1675471629, executed by XNNPACK (design §5).
//
// Output: dqm::capture::LandmarkFrame in MediaPipe's normalised image coordinates (x, y in [0,1]
// from the top-left, y down; pose z relative to the hips' midpoint, hand z relative to the wrist,
// both on the scale of x), hands named as Holistic names them (left_hand = the person's left),
// and, for every part found, the models' metric world landmarks (capture/landmarks.hpp: metres,
// MediaPipe's axes x right, y down, z away from the camera; pose about the hips' midpoint, hands
// about the hand's centre), rotated by the ROI's rotation as MediaPipe's
// WorldLandmarkProjectionCalculator does. With smoothing on, the pose world landmarks get
// MediaPipe's world filter (pose_landmark_filtering.pbtxt: one-euro 0.1, 40, 1 without value
// scaling); hand world landmarks, like Holistic's hand landmarks, are not smoothed.
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "dqm/capture/landmarks.hpp"
#include "dqm/vision/roi.hpp"

namespace dqm::vision {

struct TrackerOptions {
  int complexity = 1;           ///< pose landmark model: 0 lite, 1 full, 2 heavy
  bool smooth = true;           ///< MediaPipe's landmark smoothing (video); false for single images
  bool static_image = false;    ///< run pose detection on every frame (no tracking between frames)
  bool hands = true;            ///< track both hands
  std::filesystem::path models;  ///< model directory; empty = the lookup rule of models.hpp
};

/// Accumulated per-model timings and counts. Times are CPU milliseconds of the thread that ran
/// them (CLOCK_THREAD_CPUTIME_ID), so a busy machine does not inflate them; wall-clock rates are
/// the caller's to measure.
struct TrackerStats {
  long frames = 0;
  long pose_found = 0;      ///< frames with a pose
  long detections_run = 0;  ///< frames on which pose detection ran (tracking lost or first frame)
  long hands_found = 0;     ///< hands found, both sides counted
  double ms_detection = 0, ms_pose = 0, ms_recrop = 0, ms_hand = 0;
  long n_recrop = 0, n_hand = 0;
  double cpu_pose_stage = 0;  ///< whole pose half (crops, models, decoding, smoothing)
  double cpu_hand_stage = 0;  ///< whole hands half
};

/// The pose half: detection when tracking is lost, landmarks, smoothing, next-frame ROI.
struct PoseResult {
  bool found = false;
  std::array<NormLandmark, 33> landmarks{};  ///< smoothed when smoothing is on
  capture::WorldLandmarks33 world{};         ///< metric, rotated into the image; smoothed likewise
  NormRect roi;                              ///< the ROI the landmarks were predicted in
};

/// One hand from the hand landmark model.
struct HandResult {
  std::array<NormLandmark, 21> landmarks{};  ///< normalised image landmarks
  capture::WorldLandmarks21 world{};         ///< metric, rotated into the image by the hand ROI
};

class HolisticTracker {
 public:
  explicit HolisticTracker(const TrackerOptions& options = {});
  ~HolisticTracker();
  HolisticTracker(const HolisticTracker&) = delete;
  HolisticTracker& operator=(const HolisticTracker&) = delete;

  /// Tracks one frame synchronously (pose, then hands). `t` in seconds; frames must come in time order.
  capture::LandmarkFrame track(const cv::Mat& bgr, double t, std::int64_t frame);

  /// Pipelined tracking for video: the hand landmarks of frame k run on a second thread while the
  /// pose and the hands' re-crop of frame k+1 run on the caller's (one XNNPACK thread each).
  /// Results equal track()'s exactly. Returns the frame that finished (the previous one), if any.
  std::optional<capture::LandmarkFrame> push(const cv::Mat& bgr, double t, std::int64_t frame);
  /// Waits for and returns the last frame still in flight, if any.
  std::optional<capture::LandmarkFrame> finish();

  /// Forgets all tracking and smoothing state (a new sequence starts).
  void reset();

  const TrackerStats& stats() const;
  const TrackerOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Converts a pose result + hands to the capture layer's frame.
capture::LandmarkFrame toLandmarkFrame(const PoseResult& pose, const std::optional<HandResult>& left,
                                       const std::optional<HandResult>& right, double t, std::int64_t frame,
                                       int width, int height);

/// MediaPipe's WorldLandmarkProjectionCalculator (world_landmark_projection_calculator.cc): world
/// landmarks predicted in a rotated ROI are rotated by the ROI's rotation (x' = c x - s y,
/// y' = s x + c y, z kept), neither scaled nor moved. `raw` holds x, y, z per landmark (the model's
/// output, as TensorsToLandmarksCalculator without image size reads it); the first out.size() are used.
void projectWorldLandmarks(std::span<const float> raw, float rotation, std::span<capture::WorldLandmark> out);

}  // namespace dqm::vision
