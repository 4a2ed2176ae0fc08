// The models' metric world landmarks (issue 12 item 3): the pose and hand landmark models' world
// outputs, rotated into the image as MediaPipe's WorldLandmarkProjectionCalculator does, on
// Debian's sample photo messi5.jpg (opencv-doc): present, finite, metric (a shoulder width, a palm
// length), about the right origin, in MediaPipe's axes (x right, y down, z away from the camera)
// and of the same 2-D layout as the image landmarks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "dqm/vision/filters.hpp"
#include "dqm/vision/holistic.hpp"
#include "test_util.hpp"

namespace dqm::vision {
namespace {

using capture::WorldLandmark;
using testing::kSampleData;

cv::Mat messi() {
  cv::Mat m = cv::imread((kSampleData / "messi5.jpg").string());
  if (m.empty()) throw std::runtime_error("sample image missing: messi5.jpg");
  return m;
}

TrackerOptions stillOptions() {
  TrackerOptions o;
  o.smooth = false;
  o.static_image = true;
  return o;
}

const capture::LandmarkFrame& messiFrame() {
  static const capture::LandmarkFrame f = [] {
    HolisticTracker tracker(stillOptions());
    return tracker.track(messi(), 0, 0);
  }();
  return f;
}

double dist3(const WorldLandmark& a, const WorldLandmark& b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) +
                   (a.z - b.z) * (a.z - b.z));
}
WorldLandmark mid(const WorldLandmark& a, const WorldLandmark& b) {
  return {(a.x + b.x) / 2, (a.y + b.y) / 2, (a.z + b.z) / 2};
}
double degrees(double rad) {
  return rad * 180.0 / std::numbers::pi;
}
// The angle from a to b in a y-down image plane, and the difference of two such angles in [0, 180].
double angle2(double ax, double ay, double bx, double by) {
  return std::atan2(by - ay, bx - ax);
}
double angleDiff(double a, double b) {
  double d = std::fmod(std::fabs(a - b), 2 * std::numbers::pi);
  if (d > std::numbers::pi) d = 2 * std::numbers::pi - d;
  return degrees(d);
}

TEST(VisionWorldLandmarks, ProjectionRotatesOnlyAsMediaPipe) {
  // world_landmark_projection_calculator.cc: x' = cos a x - sin a y, y' = sin a x + cos a y, z
  // kept.
  const std::vector<float> raw = {1, 0, 0.5f, 0, 2, -1, 3, 4, 0};
  std::array<WorldLandmark, 3> out{};
  projectWorldLandmarks(raw, 0, out);
  EXPECT_EQ(out[2].x, 3);
  EXPECT_EQ(out[2].y, 4);
  projectWorldLandmarks(raw, std::numbers::pi_v<float> / 2, out);
  EXPECT_NEAR(out[0].x, 0, 1e-6);
  EXPECT_NEAR(out[0].y, 1, 1e-6);
  EXPECT_EQ(out[0].z, 0.5);
  EXPECT_NEAR(out[1].x, -2, 1e-6);
  EXPECT_NEAR(out[1].y, 0, 1e-6);
  EXPECT_EQ(out[1].z, -1);
  EXPECT_NEAR(std::hypot(out[2].x, out[2].y), 5, 1e-5);  // lengths kept
  std::array<WorldLandmark, 4> four{};
  EXPECT_THROW(projectWorldLandmarks(raw, 0, four), std::invalid_argument);
}

TEST(VisionWorldLandmarks, MessiPoseWorldIsMetricAndHipCentred) {
  const auto& f = messiFrame();
  ASSERT_TRUE(f.pose.has_value());
  ASSERT_TRUE(f.pose_world.has_value());
  const auto& w = *f.pose_world;
  for (const auto& m : w) {
    EXPECT_TRUE(std::isfinite(m.x) && std::isfinite(m.y) && std::isfinite(m.z));
    EXPECT_LT(std::fabs(m.x) + std::fabs(m.y) + std::fabs(m.z), 3.0);  // within a body's size
  }
  using namespace capture::pose;
  const double shoulders = dist3(w[kLeftShoulder], w[kRightShoulder]);
  const WorldLandmark hips = mid(w[kLeftHip], w[kRightHip]);
  const double hipOffset = std::sqrt(hips.x * hips.x + hips.y * hips.y + hips.z * hips.z);
  const WorldLandmark neck = mid(w[kLeftShoulder], w[kRightShoulder]);
  std::printf(
      "messi5 pose world: shoulder width %.3f m, hips' midpoint %.4f m from the origin, "
      "mid-shoulder y %.3f m, nose (%.3f, %.3f, %.3f) m\n",
      shoulders, hipOffset, neck.y, w[kNose].x, w[kNose].y, w[kNose].z);
  EXPECT_GT(shoulders, 0.25);
  EXPECT_LT(shoulders, 0.55);
  EXPECT_LT(hipOffset, 0.1);
  // MediaPipe's axes: y down (the head above the hips has y < 0), x right in the image (facing
  // the camera, the person's left shoulder is on the image's right).
  EXPECT_LT(neck.y, -0.3);
  EXPECT_LT(w[kNose].y, neck.y);
  EXPECT_GT(w[kLeftShoulder].x, w[kRightShoulder].x);
  EXPECT_LT(w[kLeftHip].y, w[kLeftKnee].y);
  EXPECT_LT(w[kLeftKnee].y, w[kLeftAnkle].y);
}

// Image landmarks in pixels (y down) and world landmarks (m, y down): the angle of a->b agrees.
template <class Image, class World>
double imageWorldAngle(const Image& img, const World& w, int a, int b, int width, int height) {
  const auto ia = img[static_cast<std::size_t>(a)], ib = img[static_cast<std::size_t>(b)];
  const auto wa = w[static_cast<std::size_t>(a)], wb = w[static_cast<std::size_t>(b)];
  return angleDiff(angle2(ia.x * width, ia.y * height, ib.x * width, ib.y * height),
                   angle2(wa.x, wa.y, wb.x, wb.y));
}

// The 2-D layouts after the best scale (least squares about the centroids, no rotation): the
// residual's RMS as a fraction of the image points' RMS spread.
template <class Image, class World>
double layoutMismatch(const Image& img, const World& w, int width, int height) {
  const std::size_t n = img.size();
  double cix = 0, ciy = 0, cwx = 0, cwy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    cix += img[i].x * width, ciy += img[i].y * height, cwx += w[i].x, cwy += w[i].y;
  }
  const double dn = static_cast<double>(n);
  cix /= dn, ciy /= dn, cwx /= dn, cwy /= dn;
  double iw = 0, ww = 0, ii = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double ix = img[i].x * width - cix, iy = img[i].y * height - ciy, wx = w[i].x - cwx,
                 wy = w[i].y - cwy;
    iw += ix * wx + iy * wy, ww += wx * wx + wy * wy, ii += ix * ix + iy * iy;
  }
  const double s = iw / ww;
  double r = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = img[i].x * width - cix - s * (w[i].x - cwx),
                 dy = img[i].y * height - ciy - s * (w[i].y - cwy);
    r += dx * dx + dy * dy;
  }
  return std::sqrt(r / ii);
}

TEST(VisionWorldLandmarks, MessiPoseWorldHasTheImageLayout) {
  const auto& f = messiFrame();
  ASSERT_TRUE(f.pose && f.pose_world);
  using namespace capture::pose;
  const double spine =
      imageWorldAngle(*f.pose, *f.pose_world, kLeftHip, kLeftShoulder, f.width, f.height);
  const double upperArm =
      imageWorldAngle(*f.pose, *f.pose_world, kRightShoulder, kRightElbow, f.width, f.height);
  const double mismatch = layoutMismatch(*f.pose, *f.pose_world, f.width, f.height);
  std::printf(
      "messi5 pose: image vs world angle, left hip->shoulder %.1f deg, right shoulder->elbow %.1f "
      "deg; "
      "layout mismatch %.3f\n",
      spine, upperArm, mismatch);
  EXPECT_LT(spine, 20.0);
  EXPECT_LT(upperArm, 20.0);
  EXPECT_LT(mismatch, 0.3);
}

TEST(VisionWorldLandmarks, MessiHandWorldIsMetricAndHasTheImageLayout) {
  const auto& f = messiFrame();
  using namespace capture::hand;
  int checked = 0;
  for (int side = 0; side < 2; ++side) {
    const auto& img = side == 0 ? f.left_hand : f.right_hand;
    const auto& world = side == 0 ? f.left_hand_world : f.right_hand_world;
    ASSERT_TRUE(img.has_value()) << side;
    ASSERT_TRUE(world.has_value()) << side;
    const auto& w = *world;
    double cx = 0, cy = 0, cz = 0;
    for (const auto& m : w) {
      EXPECT_TRUE(std::isfinite(m.x) && std::isfinite(m.y) && std::isfinite(m.z));
      cx += m.x / 21, cy += m.y / 21, cz += m.z / 21;
    }
    const double palm = dist3(w[kWrist], w[kMiddleMcp]);
    const double centre = std::sqrt(cx * cx + cy * cy + cz * cz);
    const double angle = imageWorldAngle(*img, w, kWrist, kMiddleMcp, f.width, f.height);
    const double index = imageWorldAngle(*img, w, kIndexMcp, kPinkyMcp, f.width, f.height);
    const double mismatch = layoutMismatch(*img, w, f.width, f.height);
    std::printf(
        "messi5 %s hand world: wrist-middle MCP %.4f m, centroid %.4f m from the origin; image vs "
        "world "
        "angle wrist->middle MCP %.1f deg, index->pinky MCP %.1f deg; layout mismatch %.3f\n",
        side == 0 ? "left" : "right", palm, centre, angle, index, mismatch);
    EXPECT_GT(palm, 0.05);
    EXPECT_LT(palm, 0.12);
    EXPECT_LT(centre, 0.06);  // origin near the hand's centre
    EXPECT_LT(angle, 20.0);
    EXPECT_LT(index, 20.0);
    EXPECT_LT(mismatch, 0.3);
    ++checked;
  }
  EXPECT_EQ(checked, 2);
}

TEST(VisionWorldLandmarks, AbsentWithoutTheirPart) {
  HolisticTracker tracker(stillOptions());
  const cv::Mat grey(480, 640, CV_8UC3, cv::Scalar(128, 128, 128));
  const auto f = tracker.track(grey, 0, 0);
  EXPECT_FALSE(f.pose_world.has_value());
  EXPECT_FALSE(f.left_hand_world.has_value());
  EXPECT_FALSE(f.right_hand_world.has_value());
  TrackerOptions o = stillOptions();
  o.hands = false;
  HolisticTracker noHands(o);
  const auto g = noHands.track(messi(), 0, 0);
  EXPECT_TRUE(g.pose_world.has_value());
  EXPECT_FALSE(g.left_hand_world.has_value());
  EXPECT_FALSE(g.right_hand_world.has_value());
}

TEST(VisionWorldLandmarks, VideoSmoothingStartsFromTheRawValuesAndStaysClose) {
  // pose_landmark_filtering.pbtxt's world filter: the first frame passes through unchanged. Later
  // frames are predicted in the tracked ROI (from the previous frame's landmarks, not the
  // detector's), which moves the model's world output: by a few centimetres in the image plane,
  // by up to ~0.3 m in depth (z) at the feet (the model's own depth noise, issue 12); the
  // shoulder width stays that of the still photo.
  HolisticTracker video;
  const cv::Mat img = messi();
  const auto& raw = messiFrame();
  ASSERT_TRUE(raw.pose_world);
  using namespace capture::pose;
  const double width0 = dist3((*raw.pose_world)[kLeftShoulder], (*raw.pose_world)[kRightShoulder]);
  double far = 0, farInPlane = 0;
  for (int k = 0; k < 5; ++k) {
    const auto f = video.track(img, k / 30.0, k);
    ASSERT_TRUE(f.pose_world.has_value()) << k;
    const auto& w = *f.pose_world;
    for (std::size_t i = 0; i < w.size(); ++i) {
      if (k == 0) {
        EXPECT_EQ(w[i].x, (*raw.pose_world)[i].x) << i;
        EXPECT_EQ(w[i].z, (*raw.pose_world)[i].z) << i;
      }
      far = std::max(far, dist3(w[i], (*raw.pose_world)[i]));
      farInPlane = std::max(
          farInPlane, std::hypot(w[i].x - (*raw.pose_world)[i].x, w[i].y - (*raw.pose_world)[i].y));
    }
    EXPECT_NEAR(dist3(w[kLeftShoulder], w[kRightShoulder]), width0, 0.05) << k;
    ASSERT_TRUE(f.left_hand_world && f.right_hand_world) << k;
  }
  std::printf(
      "messi5 repeated, video mode: pose world landmarks at most %.3f m (in x, y: %.3f m) from the "
      "still photo's\n",
      far, farInPlane);
  EXPECT_LT(farInPlane, 0.1);
  EXPECT_LT(far, 0.5);
}

TEST(VisionWorldLandmarks, WorldSmootherIsAOneEuroFilterOnMetres) {
  // disable_value_scaling: the same filter whatever the values' spread (no object scale).
  WorldLandmarksSmoother s({0.1, 40.0, 1.0});
  std::array<WorldLandmark, 2> a{WorldLandmark{0, 0, 0}, WorldLandmark{1, 1, 1}};
  s.apply(a, 1000);
  EXPECT_EQ(a[1].x, 1);  // the first value passes through
  std::array<WorldLandmark, 2> b{WorldLandmark{0.1, 0, 0}, WorldLandmark{1, 1, 1}};
  s.apply(b, 34333);
  EXPECT_GT(b[0].x, 0.0);
  EXPECT_LT(b[0].x, 0.1);  // moved part of the way
  EXPECT_EQ(b[1].x, 1);    // a still point stays
  OneEuroFilter ref({0.1, 40.0, 1.0});
  (void)ref.apply(1000, 1.0, 0.0);
  EXPECT_EQ(b[0].x, ref.apply(34333, 1.0, 0.1));
}

}  // namespace
}  // namespace dqm::vision
