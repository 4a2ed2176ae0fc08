// The hand and the body agree in the camera frame C (issue 12: in the built-in arm_raise.jsonl the
// right-hand track sat 0.30-0.36 m from the body's right wrist at frames 0, 40 and 76).
//
// The cause was the file, not the placement: its generator (data/landmarks/make_arm_raise.cpp)
// drew the hand at the test helpers' scale 1, 160 px long on a body 432 px tall, so at its 270 px
// per metre the hand was 0.59 m long and its frame's origin, the middle MCP P9, lay 90 px = 0.333 m
// beyond the wrist. The file now has an adult hand (scale 0.3: P0-P9 0.10 m, 0.18 m long).
//
// What is checked, on every frame of the file, through the capture path `dqmotion capture` uses
// (CameraFramer, 60 deg default FOV, the HandDepth rule):
//  - the hand's wrist P0 in C lies within kWristGap of the body's wrist (landmark 16). The hand is
//    small in the image (13 px RMS < 30 px), so HandDepth::kAuto gives it the body wrist's depth and
//    the gap is across the line of sight: the two wrists are the same point in the generator, with
//    0.5 px (body) and 0.25 px (hand) of image noise, so their image gap has sd 0.56 px per axis and
//    stays below 5 x 0.56 = 2.8 px (a 2-D gap beyond 5 sd has probability e^-12.5 per frame), plus
//    the hand PnP's reprojection residual at P0 (~0.5 px with 1 mm world noise; 2.7 px allowed):
//    5.5 px, at Z / f = 2.05 m / 554 px = 3.7 mm per px, 20 mm;
//  - the hand track's origin (P9) lies |P9 - P0| of the hand's world landmarks from the body's
//    wrist, within the same 20 mm.
#include <gtest/gtest.h>

#include <cstdio>

#include "dqm/capture/camera_frame.hpp"
#include "dqm/capture/recorder.hpp"
#include "dqm/io/landmarks_jsonl.hpp"

using namespace dqm;
using namespace dqm::capture;

namespace {
constexpr double kWristGap = 0.020;  // m, derived above

const std::vector<LandmarkFrame>& armRaise() {
  static const std::vector<LandmarkFrame> f =
      io::readLandmarksJsonl(std::string(DQM_DATA_DIR) + "/landmarks/arm_raise.jsonl");
  return f;
}
}  // namespace

TEST(HandWrist, ArmRaiseHandSitsAtTheBodysWristInC) {
  const auto& frames = armRaise();
  ASSERT_EQ(frames.size(), 77u);
  const CameraIntrinsics k = intrinsicsFromFov(frames[0].width, frames[0].height);
  CameraFramer framer(k);
  RecorderOptions o;
  o.mode = CaptureMode::hand(Hand::kRight, Space::kSpatial, false);
  o.frame = PoseFrame::kCamera;
  o.camera = k;
  o.keys = KeyPositionOptions::metricDefaults();
  const Capture c = captureSequence(frames, o);
  const Track& hand = c.tracks.at(0);
  ASSERT_EQ(hand.poses.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    const CameraFrameResult r = framer.place(frames[i]);
    ASSERT_TRUE(r.frame.pose && r.frame.right_hand);
    EXPECT_TRUE(r.right_depth_from_body);  // a small hand: the HandDepth rule applies
    const Vec3 wrist = r.frame.pose->p[pose::kRightWrist];
    const Vec3 p0 = r.frame.right_hand->p[hand::kWrist];
    EXPECT_LT((p0 - wrist).norm(), kWristGap);
    const auto& w = *frames[i].right_hand_world;
    const double palm = (Vec3(w[9].x, w[9].y, w[9].z) - Vec3(w[0].x, w[0].y, w[0].z)).norm();
    EXPECT_NEAR(palm, 0.100, 0.006);  // the generator's hand: 27 px / 270 px per m, 1 mm noise
    const Vec3 origin = translation(hand.poses[i].pose);
    EXPECT_NEAR((origin - wrist).norm(), palm, kWristGap);
    if (i == 0 || i == 40 || i == 76)
      std::printf("frame %zu: hand origin %.4f m from the body's right wrist (P0 %.4f m; |P9-P0| %.4f m)\n", i,
                  (origin - wrist).norm(), (p0 - wrist).norm(), palm);
  }
}

TEST(HandWrist, OwnDepthAgreesWithTheBodyOnArmRaise) {
  // The hand's own PnP (HandDepth::kOwn), without the body's depth: the file's hand and body now
  // have one scale, so the hand's own depth lands at the body's wrist too, within PnP's depth noise
  // for a hand 13 px RMS at 2 m: sigma_Z ~ Z^2 sigma / (f sqrt(sum rho^2)) (docs/camera_frame.md)
  // = 2.05^2 * 0.25 / (554 * sqrt(21) * 0.048) = 9 mm, plus 1 mm of world noise on a 0.05 m RMS
  // hand (2 %, 41 mm): 5 sd of their sum, 0.21 m; 0.25 m allowed. The old file's hand, 3.3x too large in the
  // world, was placed at the same depth but its origin 0.33 m off.
  const auto& frames = armRaise();
  CameraFramerOptions fo;
  fo.hand_depth = HandDepth::kOwn;
  CameraFramer framer(intrinsicsFromFov(frames[0].width, frames[0].height), fo);
  double worst = 0;
  for (const auto& f : frames) {
    const CameraFrameResult r = framer.place(f);
    ASSERT_TRUE(r.frame.pose && r.frame.right_hand);
    EXPECT_FALSE(r.right_depth_from_body);
    worst = std::max(worst, (r.frame.right_hand->p[hand::kWrist] - r.frame.pose->p[pose::kRightWrist]).norm());
  }
  EXPECT_LT(worst, 0.25);
  std::printf("own PnP depth: worst hand wrist - body wrist %.4f m\n", worst);
}
