// MediaPipe's ROI arithmetic: anchors, decoding, NMS, rect construction/transformation,
// projection, tracking requirements; and the smoothing filters.
#include "dqm/vision/roi.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "dqm/vision/filters.hpp"

namespace dqm::vision {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

TEST(VisionSsdAnchors, CountsMatchTheModels) {
  // docs/tflite.md "Anchors": 2254 = 28²·2 + 14²·2 + 7²·6; palm: 2016 = 24²·2 + 12²·6.
  EXPECT_EQ(ssdAnchors({}).size(), 2254u);
  SsdAnchorOptions palm;
  palm.num_layers = 4;
  palm.input_width = palm.input_height = 192;
  palm.strides = {8, 16, 16, 16};
  EXPECT_EQ(ssdAnchors(palm).size(), 2016u);
  const auto a = ssdAnchors({});
  EXPECT_FLOAT_EQ(a[0].x, 0.5f / 28);
  EXPECT_FLOAT_EQ(a[1].x, 0.5f / 28);  // two anchors per cell
  EXPECT_FLOAT_EQ(a[2].x, 1.5f / 28);
  EXPECT_FLOAT_EQ(a.back().x, 6.5f / 7);
  EXPECT_FLOAT_EQ(a.back().y, 6.5f / 7);
}

TEST(VisionDecodeDetections, OffsetsAreInInputPixelsAroundTheAnchor) {
  const std::vector<Point2> anchors = {{0.25f, 0.75f}, {0.5f, 0.5f}};
  std::vector<float> boxes(2 * 12, 0.0f), scores = {5.0f, -5.0f};
  boxes[0] = 22.4f;   // x offset: +0.1
  boxes[1] = -22.4f;  // y offset: -0.1
  boxes[2] = 44.8f;   // w 0.2
  boxes[3] = 22.4f;   // h 0.1
  boxes[4] = 0;
  boxes[5] = 224;  // keypoint 0: (0.25, 1.75)
  const auto d = decodeDetections(boxes, scores, anchors, {});
  ASSERT_EQ(d.size(), 1u);  // the second is below 0.5 after the sigmoid
  EXPECT_NEAR(d[0].score, 1 / (1 + std::exp(-5.0)), 1e-6);
  EXPECT_NEAR(d[0].xmin, 0.35f - 0.1f, 1e-6);
  EXPECT_NEAR(d[0].ymin, 0.65f - 0.05f, 1e-6);
  EXPECT_NEAR(d[0].width, 0.2f, 1e-6);
  EXPECT_NEAR(d[0].keypoints[0].y, 1.75f, 1e-6);
  EXPECT_EQ(d[0].keypoints.size(), 4u);
}

Detection box(float x, float y, float w, float h, float s, float kx) {
  return {s, x, y, w, h, {{kx, 0}}};
}

TEST(VisionWeightedNms, MergesOverlapsByScoreAndKeepsSeparateBoxes) {
  std::vector<Detection> d = {box(0, 0, 1, 1, 0.9f, 1), box(0.1f, 0, 1, 1, 0.6f, 2), box(5, 5, 1, 1, 0.7f, 3)};
  const auto out = weightedNms(d, 0.3f);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_FLOAT_EQ(out[0].score, 0.9f);
  EXPECT_NEAR(out[0].xmin, (0 * 0.9f + 0.1f * 0.6f) / 1.5f, 1e-6);
  EXPECT_NEAR(out[0].keypoints[0].x, (1 * 0.9f + 2 * 0.6f) / 1.5f, 1e-6);
  EXPECT_FLOAT_EQ(out[1].xmin, 5);
  EXPECT_TRUE(weightedNms({}, 0.3f).empty());
  EXPECT_NEAR(iou(d[0], d[0]), 1.0f, 1e-6);
  EXPECT_EQ(iou(d[0], d[2]), 0.0f);
}

TEST(VisionAlignmentPointsRect, UprightBodyHasNoRotationAndTwiceTheDistance) {
  // Hip centre at (0.5, 0.6), size point straight above: rotation 0 at the 90° target.
  const std::vector<Point2> kp = {{0.5f, 0.6f}, {0.5f, 0.4f}};
  const NormRect r = alignmentPointsRect(kp, 0, 1, 90 * kPi / 180, 640, 480);
  EXPECT_NEAR(r.rotation, 0, 1e-6);
  EXPECT_FLOAT_EQ(r.x_center, 0.5f);
  EXPECT_NEAR(r.height, 0.4f, 1e-6);                // 2 · 0.2 · 480 px / 480
  EXPECT_NEAR(r.width, 0.4f * 480 / 640, 1e-6);  // square in pixels
  // Lying to the right (size point to the right of the centre): rotated +90° (clockwise).
  const std::vector<Point2> side = {{0.5f, 0.5f}, {0.6f, 0.5f}};
  EXPECT_NEAR(alignmentPointsRect(side, 0, 1, 90 * kPi / 180, 640, 480).rotation, kPi / 2, 1e-6);
}

TEST(VisionTransformRect, SquareLongScaleAndRotatedShift) {
  NormRect r{0.5f, 0.5f, 0.2f, 0.1f, 0};
  const NormRect s = transformRect(r, {2, 2, 0, -0.1f, true}, 100, 100);
  EXPECT_FLOAT_EQ(s.width, 0.4f);
  EXPECT_FLOAT_EQ(s.height, 0.4f);
  EXPECT_NEAR(s.y_center, 0.49f, 1e-6);  // shifted up by 0.1 of the height before squaring
  r.rotation = kPi / 2;                  // shift along the rotated y axis: to the left
  const NormRect t = transformRect(r, {1, 1, 0, -0.1f, false}, 100, 100);
  EXPECT_NEAR(t.x_center, 0.51f, 1e-6);
  EXPECT_NEAR(t.y_center, 0.5f, 1e-6);
}

TEST(VisionProjectLandmarks, CentreCornersAndRotation) {
  const NormRect roi{0.4f, 0.6f, 0.2f, 0.3f, kPi / 2};
  std::vector<NormLandmark> l = {{0.5f, 0.5f, 0.1f}, {1.0f, 0.5f, 0}};
  projectLandmarks(l, roi);
  EXPECT_NEAR(l[0].x, 0.4f, 1e-6);
  EXPECT_NEAR(l[0].y, 0.6f, 1e-6);
  EXPECT_NEAR(l[0].z, 0.02f, 1e-7);  // z scaled by the ROI width
  // The ROI's +x edge, rotated 90° clockwise, points down the image.
  EXPECT_NEAR(l[1].x, 0.4f, 1e-6);
  EXPECT_NEAR(l[1].y, 0.6f + 0.5f * 0.3f, 1e-6);
}

TEST(VisionLetterbox, RemovalInvertsPadding) {
  std::vector<NormLandmark> l = {{0.5f, 0.125f, 0.1f}, {0.5f, 0.875f, 0}};
  removeLetterbox(l, {0, 0.125f, 0, 0.125f});
  EXPECT_NEAR(l[0].y, 0.0f, 1e-6);
  EXPECT_NEAR(l[1].y, 1.0f, 1e-6);
  EXPECT_NEAR(l[0].z, 0.1f, 1e-6);  // no horizontal padding: z unchanged
}

TEST(VisionNormalizeRadians, IntoMinusPiPi) {
  std::mt19937 g(3);
  std::uniform_real_distribution<float> u(-20, 20);
  for (int i = 0; i < 1000; ++i) {
    const float a = u(g), n = normalizeRadians(a);
    EXPECT_GE(n, -kPi - 1e-5f);
    EXPECT_LT(n, kPi + 1e-5f);
    EXPECT_NEAR(std::remainder(a - n, 2 * kPi), 0, 1e-4);
  }
}

std::vector<NormLandmark> uprightHand(float cx, float cy, float s) {
  // A hand with fingers up: wrist at the bottom, MCPs above, in normalised coordinates.
  std::vector<NormLandmark> h(21);
  for (int i = 0; i < 21; ++i) {
    const int finger = i == 0 ? 2 : (i - 1) / 4, joint = i == 0 ? -1 : (i - 1) % 4;
    h[static_cast<std::size_t>(i)] = {cx + s * (static_cast<float>(finger) - 2) * 0.2f,
                                      cy - s * (0.2f + 0.15f * static_cast<float>(joint + 1)), 0, 0, 0};
  }
  h[0] = {cx, cy, 0, 0, 0};
  return h;
}

TEST(VisionHandRects, UprightHandHasNoRotationAndTracksItself) {
  const auto h = uprightHand(0.5f, 0.6f, 0.2f);
  const NormRect r = handLandmarksToRect(h, 640, 480);
  EXPECT_NEAR(r.rotation, 0, 0.2);
  EXPECT_GT(r.width, 0);
  const NormRect roi = transformRect(r, {2, 2, 0, -0.1f, true}, 640, 480);
  // The re-crop rect slightly larger (scale change 30 % < 40 %) contains every landmark: keep.
  NormRect wider = roi;
  wider.width *= 1.3f;
  wider.height *= 1.3f;
  EXPECT_TRUE(keepTracking(roi, h, wider, 640, 480));
  NormRect far = roi;
  far.x_center += roi.width;  // moved a whole ROI: tracking lost
  EXPECT_FALSE(keepTracking(roi, h, far, 640, 480));
  NormRect turned = roi;
  turned.rotation += 50 * kPi / 180;
  EXPECT_FALSE(keepTracking(roi, h, turned, 640, 480));
  const NormRect fromPose = handRectFromPose({0.5f, 0.6f}, {0.4f, 0.45f}, {0.55f, 0.45f}, 640, 480);  // middle (2·index + pinky)/3 = 0.5
  EXPECT_NEAR(fromPose.rotation, 0, 0.1);
  EXPECT_LT(fromPose.y_center, 0.6f);
}

TEST(VisionRefineFromHeatmap, MovesToTheWeightedPeak) {
  const int H = 64, W = 64;
  std::vector<float> hm(static_cast<std::size_t>(H * W), -20.0f);
  hm[static_cast<std::size_t>(30 * W + 40)] = 20.0f;  // one confident cell at row 30, col 40
  std::vector<NormLandmark> l = {{41.5f / W, 31.5f / H, 0, 0, 0}};
  refineFromHeatmap(l, hm, H, W, 1, 7);
  EXPECT_NEAR(l[0].x, 40.0f / W, 1e-4);
  EXPECT_NEAR(l[0].y, 30.0f / H, 1e-4);
  std::vector<NormLandmark> weak = {{10.5f / W, 10.5f / H, 0, 0, 0}};
  refineFromHeatmap(weak, hm, H, W, 1, 7);  // nothing confident nearby: unchanged
  EXPECT_FLOAT_EQ(weak[0].x, 10.5f / W);
}

TEST(VisionOneEuroFilter, ConstantPassesStepIsSmoothedThenConverges) {
  OneEuroFilter f({0.1, 40.0, 1.0});
  // First timestamp 0 is returned as is (MediaPipe: not after the last timestamp).
  EXPECT_EQ(f.apply(0, 1.0, 5.0), 5.0);
  EXPECT_EQ(f.apply(33333, 1.0, 5.0), 5.0);  // first filtered value passes through
  for (int k = 2; k < 10; ++k) EXPECT_DOUBLE_EQ(f.apply(33333 * k, 1.0, 5.0), 5.0);
  double y = f.apply(33333 * 10, 0.01, 6.0);
  EXPECT_GT(y, 5.0);
  EXPECT_LT(y, 6.0);
  for (int k = 11; k < 400; ++k) y = f.apply(33333 * k, 0.01, 6.0);
  EXPECT_NEAR(y, 6.0, 1e-3);
  EXPECT_EQ(f.apply(33333, 1.0, 9.0), 9.0);  // going back in time: untouched
}

TEST(VisionOneEuroFilter, AlphaFromCutoffAndRate) {
  // With β = 0 the filter is an EMA of α = 1/(1 + 1/(2π f_c T_e)): check one step exactly.
  OneEuroFilter f({1.0, 0.0, 1.0});
  (void)f.apply(1, 1, 0.0);
  (void)f.apply(1 + 100000, 1, 0.0);            // 10 Hz from now on
  const double y = f.apply(1 + 200000, 1, 1.0);
  const double te = 0.1, tau = 1 / (2 * std::numbers::pi);
  EXPECT_NEAR(y, 1.0 / (1.0 + tau / te), 1e-12);
}

TEST(VisionLowPassFilter, Ema) {
  LowPassFilter f;
  EXPECT_EQ(f.apply(1.0, 0.1), 1.0);
  EXPECT_NEAR(f.apply(0.0, 0.1), 0.9, 1e-12);
  VisibilitySmoother v(0.1);
  std::vector<NormLandmark> l = {{0, 0, 0, 1.0f, 0}};
  v.apply(l);
  l[0].visibility = 0;
  v.apply(l);
  EXPECT_NEAR(l[0].visibility, 0.9f, 1e-6);
}

}  // namespace
}  // namespace dqm::vision
