// One person, never two (issue 12 item 6): splits where no human motion could have moved or
// resized the tracked body, and nowhere else (walking, approaching the camera, fast hands,
// tracker jitter and dropouts).
#include "dqm/capture/identity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace dqm::capture {
namespace {

constexpr int kW = 640, kH = 480;

/// A body whose torso midpoint is at (cx, cy) px with torso length `torso` px (shoulders above
/// the hips, shoulder width = half the torso), jittered by `sigma` px on every landmark.
PoseLandmarks bodyAt(double cx, double cy, double torso, double sigma, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, sigma);
  PoseLandmarks p{};
  for (auto& l : p) l = {cx / kW, cy / kH, 0, 1};
  auto put = [&](int i, double x, double y) { p[i] = {(x + n(rng)) / kW, (y + n(rng)) / kH, 0, 1}; };
  put(pose::kLeftShoulder, cx + torso / 4, cy - torso / 2);
  put(pose::kRightShoulder, cx - torso / 4, cy - torso / 2);
  put(pose::kLeftHip, cx + torso / 4, cy + torso / 2);
  put(pose::kRightHip, cx - torso / 4, cy + torso / 2);
  return p;
}

HandLandmarks handAt(double wx, double wy, double palm, double sigma, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, sigma);
  HandLandmarks h{};
  for (auto& l : h) l = {wx / kW, (wy - palm / 2) / kH, 0};
  h[hand::kWrist] = {(wx + n(rng)) / kW, (wy + n(rng)) / kH, 0};
  h[hand::kMiddleMcp] = {(wx + n(rng)) / kW, (wy - palm + n(rng)) / kH, 0};
  return h;
}

LandmarkFrame frameAt(int k, double fps) {
  LandmarkFrame f;
  f.frame = k;
  f.t = k / fps;
  f.width = kW;
  f.height = kH;
  return f;
}

TEST(IdentitySplits, OnePersonWalkingWithJitterAndDropoutsIsOneSegment) {
  for (double fps : {15.0, 30.0, 60.0}) {
    std::mt19937 rng(7);
    std::vector<LandmarkFrame> frames;
    for (int k = 0; k < static_cast<int>(20 * fps); ++k) {
      if (k % 37 < 4) continue;  // the tracker loses the person for a few frames now and then
      const double t = k / fps;
      // Walks across and back, 400 px in 5 s: 0.8 torso lengths per second.
      const double x = 120 + 200 * std::abs(std::fmod(t / 5.0, 2.0) - 1.0) * 2;
      LandmarkFrame f = frameAt(k, fps);
      f.pose = bodyAt(x, 240, 100, 2.0, rng);
      frames.push_back(f);
    }
    EXPECT_TRUE(findIdentitySplits(frames).empty()) << fps << " fps: " << findIdentitySplits(frames).front().why;
  }
}

TEST(IdentitySplits, ApproachingTheCameraIsNotANewPerson) {
  std::mt19937 rng(3);
  std::vector<LandmarkFrame> frames;
  for (int k = 0; k < 150; ++k) {  // 5 s at 30 fps, the torso grows 60 -> 180 px (x3)
    LandmarkFrame f = frameAt(k, 30);
    f.pose = bodyAt(320, 240, 60 * std::pow(3.0, k / 150.0), 1.0, rng);
    frames.push_back(f);
  }
  EXPECT_TRUE(findIdentitySplits(frames).empty());
}

TEST(IdentitySplits, ATrackerThatJumpsToAnotherPersonSplitsExactlyThere) {
  std::mt19937 rng(11);
  std::vector<LandmarkFrame> frames;
  for (int k = 0; k < 200; ++k) {
    LandmarkFrame f = frameAt(k, 30);
    // Frames 0-79 person A at the left; 80-139 person B at the right; from 140 A again after a
    // 1 s gap (140-169 no one): 360 px from where B was, 4 of B's torso lengths, too far for 1 s.
    if (k >= 140 && k < 170) continue;
    const bool b = k >= 80 && k < 140;
    f.pose = b ? bodyAt(500, 250, 90, 1.0, rng) : bodyAt(140, 240, 100, 1.0, rng);
    frames.push_back(f);
  }
  const auto splits = findIdentitySplits(frames);
  ASSERT_EQ(splits.size(), 2u);
  EXPECT_EQ(splits[0].frame, 80);
  EXPECT_NE(splits[0].why.find("body moved"), std::string::npos) << splits[0].why;
  EXPECT_EQ(splits[1].frame, 170);
  const auto seg = segmentOfFrames(frames.size(), splits);
  EXPECT_EQ(seg.front(), 0);
  EXPECT_EQ(seg[splits[0].index - 1], 0);
  EXPECT_EQ(seg[splits[0].index], 1);
  EXPECT_EQ(seg.back(), 2);
}

TEST(IdentitySplits, ASuddenChangeOfBodySizeSplitsEvenInPlace) {
  std::mt19937 rng(5);
  std::vector<LandmarkFrame> frames;
  for (int k = 0; k < 60; ++k) {
    LandmarkFrame f = frameAt(k, 30);
    f.pose = bodyAt(320, 240, k < 30 ? 80 : 160, 0.5, rng);  // a second person behind, twice as large
    frames.push_back(f);
  }
  const auto splits = findIdentitySplits(frames);
  ASSERT_EQ(splits.size(), 1u);
  EXPECT_EQ(splits[0].frame, 30);
  EXPECT_NE(splits[0].why.find("size changed x2.0"), std::string::npos) << splits[0].why;
}

TEST(IdentitySplits, FastHandsAloneStayOneSegmentAndAJumpSplits) {
  std::mt19937 rng(9);
  std::vector<LandmarkFrame> frames;
  for (int k = 0; k < 120; ++k) {
    LandmarkFrame f = frameAt(k, 30);
    const double a = 2 * std::numbers::pi * k / 30.0;  // a 150 px circle once a second: 940 px/s = 19 palms/s
    f.right_hand = handAt(320 + 150 * std::cos(a), 240 + 150 * std::sin(a), 50, 1.0, rng);
    if (k >= 60) f.left_hand = handAt(k == 90 ? 600 : 100, 400, 50, 1.0, rng);  // one wild frame at 90
    frames.push_back(f);
  }
  const auto splits = findIdentitySplits(frames);
  ASSERT_EQ(splits.size(), 2u);  // into the wild frame and back out of it
  EXPECT_EQ(splits[0].frame, 90);
  EXPECT_NE(splits[0].why.find("left hand moved"), std::string::npos) << splits[0].why;
  EXPECT_EQ(splits[1].frame, 91);
}

TEST(IdentitySplits, DegenerateInputs) {
  EXPECT_TRUE(findIdentitySplits({}).empty());
  std::mt19937 rng(1);
  std::vector<LandmarkFrame> frames(1, frameAt(0, 30));
  frames[0].pose = bodyAt(320, 240, 100, 0, rng);
  EXPECT_TRUE(findIdentitySplits(frames).empty());
  // Nothing seen, a collapsed body (all landmarks in one point), NaN landmarks: never a split.
  frames.push_back(frameAt(1, 30));
  frames.push_back(frameAt(2, 30));
  frames.back().pose = bodyAt(320, 240, 0, 0, rng);
  frames.push_back(frameAt(3, 30));
  frames.back().pose = bodyAt(NAN, 240, 100, 0, rng);
  frames.push_back(frameAt(4, 30));
  frames.back().pose = bodyAt(322, 240, 100, 0, rng);
  EXPECT_TRUE(findIdentitySplits(frames).empty());
  EXPECT_EQ(segmentOfFrames(3, {}), (std::vector<int>{0, 0, 0}));
  IdentityOptions bad;
  bad.body_max_speed = 0;
  EXPECT_THROW(findIdentitySplits(frames, bad), std::invalid_argument);
  bad = {};
  bad.max_scale_step = 1.0;
  EXPECT_THROW(findIdentitySplits(frames, bad), std::invalid_argument);
}

}  // namespace
}  // namespace dqm::capture
