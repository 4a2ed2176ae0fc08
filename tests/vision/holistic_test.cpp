// The Holistic tracker end to end on Debian's sample photos (opencv-doc): poses found where people
// are, hands beside the pose's wrists, nothing on a blank frame; tracking, pipelining, errors.
#include "dqm/vision/holistic.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "dqm/vision/tflite_model.hpp"
#include "test_util.hpp"

namespace dqm::vision {
namespace {

using testing::kSampleData;

cv::Mat sample(const char* name) {
  cv::Mat m = cv::imread((kSampleData / name).string());
  if (m.empty()) throw std::runtime_error(std::string("sample image missing: ") + name);
  return m;
}

TrackerOptions stillOptions() {
  TrackerOptions o;
  o.smooth = false;
  o.static_image = true;
  return o;
}

double dist(double ax, double ay, double bx, double by) { return std::hypot(ax - bx, ay - by); }

TEST(VisionHolistic, FootballerPhotoGivesAPlausibleBodyAndBothHands) {
  HolisticTracker tracker(stillOptions());
  const cv::Mat img = sample("messi5.jpg");
  const auto f = tracker.track(img, 0, 0);
  EXPECT_EQ(f.width, img.cols);
  EXPECT_EQ(f.height, img.rows);
  ASSERT_TRUE(f.pose.has_value());
  const auto& p = *f.pose;
  using namespace capture::pose;
  // Facing the camera: the person's left side is on the image's right.
  EXPECT_GT(p[kLeftShoulder].x, p[kRightShoulder].x);
  EXPECT_GT(p[kLeftWrist].x, p[kRightWrist].x);
  // Head above hips above ankles (y grows downwards).
  EXPECT_LT(p[kNose].y, p[kLeftHip].y);
  EXPECT_LT(p[kLeftHip].y, p[kLeftAnkle].y);
  EXPECT_GT(p[kNose].visibility, 0.9);
  for (const auto& m : p) {
    EXPECT_GT(m.x, -0.2);
    EXPECT_LT(m.x, 1.2);
    EXPECT_GE(m.visibility, 0.0);
    EXPECT_LE(m.visibility, 1.0);
  }
  // Hands: the person's left hand next to the pose's left wrist, and the right one likewise.
  ASSERT_TRUE(f.left_hand.has_value());
  ASSERT_TRUE(f.right_hand.has_value());
  const auto& L = *f.left_hand;
  const auto& R = *f.right_hand;
  EXPECT_LT(dist(L[0].x, L[0].y, p[kLeftWrist].x, p[kLeftWrist].y), 0.06);
  EXPECT_LT(dist(R[0].x, R[0].y, p[kRightWrist].x, p[kRightWrist].y), 0.06);
  for (const auto& m : L) EXPECT_TRUE(std::isfinite(m.z));
  const auto st = tracker.stats();
  EXPECT_EQ(st.frames, 1);
  EXPECT_EQ(st.detections_run, 1);
  EXPECT_EQ(st.hands_found, 2);
}

TEST(VisionHolistic, BasketballPhotoFindsThePlayerOnTheLeft) {
  HolisticTracker tracker(stillOptions());
  const auto f = tracker.track(sample("basketball1.png"), 0, 0);
  ASSERT_TRUE(f.pose.has_value());
  EXPECT_LT((*f.pose)[capture::pose::kNose].x, 0.3);  // the full-length player stands at the left
}

TEST(VisionHolistic, BlankFrameHasNothing) {
  HolisticTracker tracker(stillOptions());
  const cv::Mat grey(480, 640, CV_8UC3, cv::Scalar(128, 128, 128));
  const auto f = tracker.track(grey, 0, 7);
  EXPECT_FALSE(f.pose.has_value());
  EXPECT_FALSE(f.left_hand.has_value());
  EXPECT_FALSE(f.right_hand.has_value());
  EXPECT_EQ(f.frame, 7);
}

TEST(VisionHolistic, NoHandsOption) {
  TrackerOptions o = stillOptions();
  o.hands = false;
  HolisticTracker tracker(o);
  const auto f = tracker.track(sample("messi5.jpg"), 0, 0);
  EXPECT_TRUE(f.pose.has_value());
  EXPECT_FALSE(f.left_hand.has_value());
  EXPECT_FALSE(f.right_hand.has_value());
}

std::vector<cv::Mat> sequence() {
  const cv::Mat a = sample("basketball1.png"), b = sample("basketball2.png");
  return {a, b, a, b, a, b};
}

TEST(VisionHolistic, VideoModeTracksWithoutDetectingAgain) {
  HolisticTracker tracker;  // video: smoothing and tracking on
  const auto frames = sequence();
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const auto f = tracker.track(frames[k], static_cast<double>(k) / 30.0, static_cast<std::int64_t>(k));
    ASSERT_TRUE(f.pose.has_value()) << k;
  }
  EXPECT_EQ(tracker.stats().detections_run, 1);  // the ROI came from the previous frame's landmarks
  EXPECT_EQ(tracker.stats().pose_found, 6);
}

void expectSameFrame(const capture::LandmarkFrame& a, const capture::LandmarkFrame& b) {
  EXPECT_EQ(a.frame, b.frame);
  EXPECT_EQ(a.t, b.t);
  ASSERT_EQ(a.pose.has_value(), b.pose.has_value());
  if (a.pose)
    for (std::size_t i = 0; i < a.pose->size(); ++i) {
      EXPECT_EQ((*a.pose)[i].x, (*b.pose)[i].x);
      EXPECT_EQ((*a.pose)[i].visibility, (*b.pose)[i].visibility);
    }
  for (auto h : {&capture::LandmarkFrame::left_hand, &capture::LandmarkFrame::right_hand}) {
    ASSERT_EQ((a.*h).has_value(), (b.*h).has_value());
    if ((a.*h))
      for (std::size_t i = 0; i < 21; ++i) {
        EXPECT_EQ((*(a.*h))[i].x, (*(b.*h))[i].x);
        EXPECT_EQ((*(a.*h))[i].z, (*(b.*h))[i].z);
      }
  }
  // The metric world landmarks likewise (issue 12 item 3).
  ASSERT_EQ(a.pose_world.has_value(), b.pose_world.has_value());
  if (a.pose_world)
    for (std::size_t i = 0; i < a.pose_world->size(); ++i) {
      EXPECT_EQ((*a.pose_world)[i].x, (*b.pose_world)[i].x);
      EXPECT_EQ((*a.pose_world)[i].z, (*b.pose_world)[i].z);
    }
  for (auto h : {&capture::LandmarkFrame::left_hand_world, &capture::LandmarkFrame::right_hand_world}) {
    ASSERT_EQ((a.*h).has_value(), (b.*h).has_value());
    if ((a.*h))
      for (std::size_t i = 0; i < 21; ++i) {
        EXPECT_EQ((*(a.*h))[i].y, (*(b.*h))[i].y);
        EXPECT_EQ((*(a.*h))[i].z, (*(b.*h))[i].z);
      }
  }
}

TEST(VisionHolistic, PipelinedEqualsSynchronousFrameForFrame) {
  const auto frames = sequence();
  HolisticTracker sync, piped;
  std::vector<capture::LandmarkFrame> a, b;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const double t = static_cast<double>(k) / 30.0;
    a.push_back(sync.track(frames[k], t, static_cast<std::int64_t>(k)));
    if (auto f = piped.push(frames[k], t, static_cast<std::int64_t>(k))) b.push_back(*f);
  }
  if (auto f = piped.finish()) b.push_back(*f);
  EXPECT_FALSE(piped.finish().has_value());
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) expectSameFrame(a[k], b[k]);
  EXPECT_EQ(sync.stats().hands_found, piped.stats().hands_found);
}

TEST(VisionHolistic, ResetStartsANewSequence) {
  HolisticTracker tracker;
  const cv::Mat img = sample("messi5.jpg");
  const auto first = tracker.track(img, 0, 0);
  (void)tracker.track(img, 1.0 / 30, 1);
  tracker.reset();
  const auto again = tracker.track(img, 0, 0);
  expectSameFrame(first, again);
  EXPECT_EQ(tracker.stats().detections_run, 2);
}

TEST(VisionHolistic, BadOptionsAndMissingModels) {
  TrackerOptions o;
  o.complexity = 3;
  EXPECT_THROW(HolisticTracker{o}, std::invalid_argument);
  o.complexity = 1;
  o.models = "/nonexistent/models";
  try {
    HolisticTracker t(o);
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("scripts/fetch-models"), std::string::npos);
  }
}

TEST(VisionHolistic, AnotherValidModelInPlaceOfOneIsRefusedAtLoad) {
  // hand_recrop.tflite saved as pose_detection.tflite: a valid TFLite file of the wrong shape.
  namespace fs = std::filesystem;
  const fs::path src = modelDirectory();
  const fs::path dir = fs::path(DQM_BINARY_DIR) / "vision_test_tmp" / "swapped_models";
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* f : {"pose_landmark_full.tflite", "hand_recrop.tflite", "hand_landmark_full.tflite"})
    fs::copy_file(modelFile(src, f), dir / f);
  fs::copy_file(modelFile(src, "hand_recrop.tflite"), dir / "pose_detection.tflite");
  TrackerOptions o;
  o.models = dir;
  try {
    HolisticTracker t(o);
    FAIL() << "accepted a wrong model";
  } catch (const ModelError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("pose_detection.tflite"), std::string::npos) << m;
    EXPECT_NE(m.find("unexpected input shape [1,256,256,3]"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace dqm::vision
