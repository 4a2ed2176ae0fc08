// dqmotion vision: MediaPipe's detection / region-of-interest arithmetic (design §5), as free
// functions. Each cites the MediaPipe calculator whose logic it reproduces (public repository
// google-ai-edge/mediapipe, mediapipe/calculators/{tflite,tensor,util}/ and modules/holistic_landmark/).
//
// Coordinates: NORMALISED image units, x right, y down, origin top-left ([0,1] across the image).
// Rotations: radians, CLOCKWISE in the image (MediaPipe's NormalizedRect.rotation).
// Arithmetic in float, as MediaPipe's calculators do.
#pragma once

#include <array>
#include <span>
#include <vector>

namespace dqm::vision {

struct Point2 {
  float x = 0, y = 0;
};

/// A rotated rectangle: MediaPipe's NormalizedRect.
struct NormRect {
  float x_center = 0, y_center = 0, width = 0, height = 0, rotation = 0;
};

/// A detection: axis-aligned box plus keypoints (MediaPipe's Detection with relative location data).
struct Detection {
  float score = 0;
  float xmin = 0, ymin = 0, width = 0, height = 0;
  std::vector<Point2> keypoints;
};

/// Letterbox padding fractions [left, top, right, bottom] of an ImageToTensor crop.
using Padding4 = std::array<float, 4>;

/// A landmark in normalised coordinates with MediaPipe's optional scores.
struct NormLandmark {
  float x = 0, y = 0, z = 0, visibility = 0, presence = 0;
};

struct SsdAnchorOptions {
  int num_layers = 5;
  int input_width = 224, input_height = 224;
  float anchor_offset_x = 0.5f, anchor_offset_y = 0.5f;
  std::vector<int> strides = {8, 16, 32, 32, 32};
  int anchors_per_cell_per_layer = 2;  // one aspect ratio (1.0) + the interpolated scale
};

/// SsdAnchorsCalculator with fixed_anchor_size: anchor centres, layers with equal strides merged.
std::vector<Point2> ssdAnchors(const SsdAnchorOptions& o);

struct DetectionDecodeOptions {
  int num_coords = 12, num_keypoints = 4;
  float scale = 224;               // x_scale = y_scale = w_scale = h_scale
  float score_clipping = 100;      // score_clipping_thresh
  float min_score = 0.5f;          // min_score_thresh
};

/// TensorsToDetectionsCalculator (reverse_output_order: boxes are x, y, w, h; sigmoid scores).
std::vector<Detection> decodeDetections(std::span<const float> boxes, std::span<const float> scores,
                                        const std::vector<Point2>& anchors, const DetectionDecodeOptions& o);

/// IoU of the axis-aligned boxes.
float iou(const Detection& a, const Detection& b);

/// NonMaxSuppressionCalculator, algorithm WEIGHTED, IoU overlap: clusters of overlap > threshold
/// are replaced by their score-weighted mean box and keypoints; best first.
std::vector<Detection> weightedNms(std::vector<Detection> detections, float min_suppression_threshold);

/// DetectionLetterboxRemovalCalculator.
Detection removeLetterbox(const Detection& d, const Padding4& pad);
/// LandmarkLetterboxRemovalCalculator (z scaled as x).
void removeLetterbox(std::span<NormLandmark> lms, const Padding4& pad);

/// MediaPipe's NormalizeRadians: into [-π, π).
float normalizeRadians(float angle);

/// AlignmentPointsRectsCalculator: centre at keypoint `start`, size twice the distance to `end`
/// (in pixels), rotation target − atan2(−dy, dx).
NormRect alignmentPointsRect(std::span<const Point2> keypoints, int start, int end, float target_angle_rad,
                             int image_width, int image_height);

struct RectTransform {
  float scale_x = 1, scale_y = 1, shift_x = 0, shift_y = 0;
  bool square_long = false;
};
/// RectTransformationCalculator::TransformNormalizedRect.
NormRect transformRect(NormRect r, const RectTransform& t, int image_width, int image_height);

/// LandmarkProjectionCalculator: from ROI-relative [0,1] coordinates into the image; z scaled by
/// the ROI width.
void projectLandmarks(std::span<NormLandmark> lms, const NormRect& roi);

/// RefineLandmarksFromHeatmapCalculator (kernel_size, min_confidence_to_refine 0.5): the x, y of
/// each landmark become the sigmoid-weighted centroid of its heatmap channel around it.
/// heatmap is [H, W, C] with C ≥ lms.size().
void refineFromHeatmap(std::span<NormLandmark> lms, std::span<const float> heatmap, int hm_height, int hm_width,
                       int hm_channels, int kernel_size);

/// HandDetectionsFromPoseToRectsCalculator: keypoints [wrist, pinky, index] (normalised); centre the
/// estimated middle finger (2·index + pinky)/3, size twice its distance to the wrist, rotation 90°.
NormRect handRectFromPose(const Point2& wrist, const Point2& pinky, const Point2& index, int image_width,
                          int image_height);

/// HandLandmarksToRectCalculator over the palm subset {0,1,2,3,5,6,9,10,13,14,17,18} of 21 landmarks.
NormRect handLandmarksToRect(std::span<const NormLandmark> hand21, int image_width, int image_height);

struct RoiTrackingOptions {
  float rotation_degrees = 40, translation = 0.2f, scale = 0.4f;  // rect_requirements
  float recrop_rect_margin = -0.1f;                               // landmarks_requirements
};
/// RoiTrackingCalculator: true when the previous-frame rect may be kept instead of the re-crop rect.
bool keepTracking(const NormRect& prev, std::span<const NormLandmark> prev_landmarks, const NormRect& recrop,
                  int image_width, int image_height, const RoiTrackingOptions& o = {});

}  // namespace dqm::vision
