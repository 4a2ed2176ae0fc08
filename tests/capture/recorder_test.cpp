#include <gtest/gtest.h>

#include <cmath>

#include "common/random_poses.hpp"
#include "common/synthetic_landmarks.hpp"
#include "dqm/capture/recorder.hpp"

using namespace dqm;
using namespace dqm::capture;

namespace {
// The hand's true pose at time t: a rotation about a tilted axis through 1.5 turns over 10 s
// (so the raw quaternion changes sign), translating along a circle.
RigidTransform handTruth(double t) {
  const Vec3 axis = Vec3(0.3, 1.0, 0.4).normalized();
  return {test::rotationAbout(axis, 3 * M_PI * t / 10.0),
          Vec3(100 * std::cos(t), 60 * std::sin(t), 20 * std::sin(0.5 * t))};
}

// A frame whose right index fingertip is at image pixel (x, y) (hand upright, palm to camera).
test::HandPoints handWithTipAt(double x, double y, int w = 640, int h = 480) {
  const Vec3 tip_w(x - w / 2.0, h / 2.0 - y, 0);
  return test::handInWorld({Mat3::Identity(), tip_w - test::canonicalRightHand()[hand::kIndexTip]},
                           Hand::kRight);
}

RecorderOptions handOptions(Space s, bool keys = false) {
  RecorderOptions o;
  o.mode = CaptureMode::hand(Hand::kRight, s, keys);
  return o;
}
}  // namespace

TEST(Recorder, ContinuousSpatialHandMatchesTruthAndMarksMissingFrames) {
  Recorder rec(handOptions(Space::kSpatial));
  EXPECT_FALSE(rec.recording());
  rec.start(0.0);
  EXPECT_TRUE(rec.recording());
  const double fps = 30;
  int missing = 0;
  for (int k = 0; k < 300; ++k) {
    const double t = k / fps;
    test::FrameSpec s;
    s.t = t;
    s.frame = k;
    s.body = test::standingBody();
    if (k % 10 != 3) s.right_hand = test::handInWorld(handTruth(t), Hand::kRight);
    else ++missing;
    const PushResult r = rec.push(test::makeFrame(s));
    EXPECT_TRUE(r.recorded);
  }
  EXPECT_DOUBLE_EQ(rec.elapsed(), 299 / fps);  // command start: from the start to the last frame
  rec.stop(10.0);
  EXPECT_FALSE(rec.recording());
  EXPECT_DOUBLE_EQ(rec.elapsed(), 10.0);  // stopped: the recording's length
  const Capture& c = rec.capture();
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  EXPECT_EQ(c.frames, 300u);
  ASSERT_EQ(c.tracks.size(), 1u);
  const Track& tr = c.tracks[0];
  EXPECT_EQ(tr.part, BodyPart::of(Hand::kRight));
  EXPECT_EQ(tr.poses.size(), 300u - missing);
  EXPECT_EQ(tr.recorded.size(), tr.poses.size());
  ASSERT_EQ(tr.marked.size(), static_cast<std::size_t>(missing));
  for (const auto& m : tr.marked) {
    EXPECT_EQ(m.status, FrameStatus::kMissingHand);
    EXPECT_EQ(m.frame % 10, 3);
  }
  for (std::size_t i = 0; i < tr.poses.size(); ++i) {
    const RigidTransform T = rigidFromDualQuat(tr.poses[i].pose);
    const RigidTransform truth = handTruth(tr.poses[i].t);
    EXPECT_LT((T.R - truth.R).norm(), 1e-9);
    EXPECT_LT((T.d - truth.d).norm(), 1e-8);
    EXPECT_NEAR(tr.poses[i].t, static_cast<double>(tr.poses[i].frame) / fps, 1e-12);
    if (i) {
      EXPECT_GE(dot(tr.poses[i].pose.real, tr.poses[i - 1].pose.real), 0.0);  // design §3
    }
  }
  // The motion turns 1.5 times: the continuous branch ends near (-axis, 0), the opposite of the
  // w >= 0 quaternion a matrix conversion gives; alignment keeps the sequence on that branch.
  EXPECT_LT(tr.poses.back().pose.real.vec().dot(Vec3(0.3, 1.0, 0.4).normalized()), -0.99);
  EXPECT_LT(tr.poses.back().pose.real.w, 0.0);
  EXPECT_TRUE(tr.key_positions.empty());
}

TEST(Recorder, PlanarHandOverSeveralFrameRatesWithNoise) {
  for (double fps : {5.0, 30.0, 60.0}) {
    Recorder rec(handOptions(Space::kPlanar));
    rec.start(0);
    std::mt19937_64 rng(4);
    for (int k = 0; k < static_cast<int>(4 * fps); ++k) {
      const double t = k / fps;
      const double theta = 0.8 * std::sin(t);
      test::FrameSpec s;
      s.t = t;
      s.frame = k;
      s.right_hand = test::handInWorld({test::rotationAbout({0, 0, 1}, theta), Vec3(50 * t, 10, 0)},
                                       Hand::kRight);  // planar needs no body
      LandmarkFrame f = test::makeFrame(s);
      test::addNoise(f, rng, 0.3);
      rec.push(f);
    }
    const Track& tr = rec.capture().tracks[0];
    ASSERT_EQ(tr.poses.size(), static_cast<std::size_t>(4 * fps));
    for (const auto& p : tr.poses) {
      const AxisAngle aa = axisAngle(p.pose.real);
      const double angle = aa.axis.z() >= 0 ? aa.angle : -aa.angle;
      // 0.3 px noise on the 90 px wrist-to-knuckle line: ~0.005 rad; bound 6 sigma.
      EXPECT_NEAR(angle, 0.8 * std::sin(p.t), 0.03);
      EXPECT_NEAR(translation(p.pose).z(), 0.0, 1e-12);
    }
  }
}

TEST(Recorder, GestureStartStopDropsTheStopFrames) {
  RecorderOptions o = handOptions(Space::kSpatial);
  o.control = StartStop::kGesture;
  Recorder rec(o);
  std::int64_t k = 0;
  const double fps = 30;
  std::vector<PushResult> results;
  auto push = [&](const std::optional<test::HandPoints>& hand) {
    test::FrameSpec s;
    s.t = static_cast<double>(k) / fps;
    s.frame = k++;
    s.body = test::standingBody();
    s.right_hand = hand;
    results.push_back(rec.push(test::makeFrame(s)));
    return results.back();
  };
  const test::HandPoints in_circle = handWithTipAt(60, 50);
  const test::HandPoints away = test::handInWorld({Mat3::Identity(), {0, 0, 0}}, Hand::kRight);
  for (int i = 0; i < 10; ++i) push(in_circle);
  EXPECT_EQ(rec.gestureState().phase, GesturePhase::kCountdown);
  EXPECT_FALSE(results.back().recorded);
  while (!rec.recording()) push(away);
  EXPECT_EQ(results.back().event, GestureEvent::kRecordingStarted);
  EXPECT_TRUE(results.back().recorded);
  for (int i = 0; i < 60; ++i) push(away);
  const std::size_t before = rec.capture().tracks[0].poses.size();
  EXPECT_EQ(before, 61u);
  for (int i = 0; i < 4; ++i) push(in_circle);
  EXPECT_EQ(rec.capture().tracks[0].poses.size(), before + 4);  // not yet known to be a stop
  const PushResult last = push(in_circle);
  EXPECT_EQ(last.event, GestureEvent::kRecordingStopped);
  EXPECT_FALSE(last.recorded);
  EXPECT_EQ(last.dropped, 4u);
  const Capture& c = rec.capture();
  EXPECT_EQ(c.tracks[0].poses.size(), before);
  EXPECT_EQ(c.frames, before);
  EXPECT_LT(c.tracks[0].poses.back().t, rec.gestureState().drop_from);
  EXPECT_NEAR(c.t_start, c.tracks[0].poses.front().t, 0);
  EXPECT_NEAR(c.t_stop, c.tracks[0].poses.back().t, 0);
  // Frames after the stop are not recorded.
  push(away);
  EXPECT_EQ(rec.capture().tracks[0].poses.size(), before);
}

TEST(Recorder, KeyPositionHandCapture) {
  Recorder rec(handOptions(Space::kSpatial, /*keys=*/true));
  rec.start(0);
  const double fps = 10;
  std::size_t keys = 0;
  const RigidTransform A{test::rotationAbout({0, 0, 1}, 0.3), {-80, 20, 0}};
  const RigidTransform B{test::rotationAbout({1, 0, 0}, 0.6), {90, -30, 20}};
  for (int k = 0; k < 130; ++k) {
    const double t = k / fps;
    // 0-5 s at A, 5-7 s moving, 7-13 s at B
    RigidTransform T = A;
    if (t >= 7) T = B;
    else if (t > 5) {
      const double s = (t - 5) / 2;
      T.R = rotationMatrix(quatFromMatrix(A.R) * (1 - s) + quatFromMatrix(B.R) * s);
      T.d = (1 - s) * A.d + s * B.d;
    }
    test::FrameSpec f;
    f.t = t;
    f.frame = k;
    f.body = test::standingBody();
    f.right_hand = test::handInWorld(T, Hand::kRight);
    keys += rec.push(test::makeFrame(f)).new_keys;
  }
  const Track& tr = rec.capture().tracks[0];
  EXPECT_EQ(keys, 2u);
  ASSERT_EQ(tr.key_positions.size(), 2u);
  EXPECT_LT(poseDistance(tr.key_positions[0].pose, dualQuatFromRigid(A), 100), 1e-9);
  EXPECT_LT(poseDistance(tr.key_positions[1].pose, dualQuatFromRigid(B), 100), 1e-9);
  EXPECT_NEAR(tr.key_positions[0].t, 4.0, 1e-9);
  EXPECT_EQ(tr.poses.size(), 130u);  // the continuous poses are kept too
  ASSERT_NE(rec.detector(0), nullptr);
  EXPECT_FALSE(rec.detector(0)->armed());
}

// What push() reports it added, appended frame by frame, is the capture: every track's poses and
// key positions, equal after every push (a limb capture with key positions, three tracks, with
// frames where some parts are missing, and a spatial hand capture with its live key poses).
TEST(Recorder, WhatEachPushReportsAddedRebuildsTheCapture) {
  auto check = [](const RecorderOptions& opt, const std::vector<LandmarkFrame>& frames, std::size_t& added_keys) {
    Recorder rec(opt);
    rec.start(frames.front().t);
    std::vector<std::vector<PoseSample>> poses, keys;
    added_keys = 0;
    for (const auto& f : frames) {
      const PushResult r = rec.push(f);
      for (const AddedSample& a : r.added) {
        auto& to = a.key ? keys : poses;
        if (to.size() <= a.track) to.resize(a.track + 1);
        to[a.track].push_back(a.sample);
        added_keys += a.key ? 1 : 0;
      }
      const auto& tracks = rec.capture().tracks;
      poses.resize(std::max(poses.size(), tracks.size()));
      keys.resize(std::max(keys.size(), tracks.size()));
      ASSERT_EQ(poses.size(), tracks.size()) << f.frame;
      for (std::size_t i = 0; i < tracks.size(); ++i) {
        ASSERT_EQ(poses[i].size(), tracks[i].poses.size()) << f.frame;
        ASSERT_EQ(keys[i].size(), tracks[i].key_positions.size()) << f.frame;
        for (std::size_t k = 0; k < poses[i].size(); ++k) {
          EXPECT_EQ(poses[i][k].frame, tracks[i].poses[k].frame);
          EXPECT_EQ(poses[i][k].pose.array(), tracks[i].poses[k].pose.array());
        }
        for (std::size_t k = 0; k < keys[i].size(); ++k)
          EXPECT_EQ(keys[i][k].pose.array(), tracks[i].key_positions[k].pose.array());
      }
    }
  };
  std::size_t keys = 0;
  std::vector<LandmarkFrame> body;
  for (int k = 0; k < 120; ++k) {
    const double t = k / 10.0;
    const double a = t < 4 ? 0.0 : t < 6 ? 0.3 * (t - 4) : 0.6;  // holds, swings, holds
    LandmarkFrame f = test::thighFrame(t, k, a);
    if (k == 30) (*f.pose)[pose::kLeftKnee].visibility = 0.1;  // one part missing
    if (k == 31) f.pose.reset();                                // every part missing
    body.push_back(f);
  }
  RecorderOptions lo;
  lo.mode = CaptureMode::limbs({Limb::kSpine, Limb::kLeftUpperLeg, Limb::kRightLowerArm}, Space::kSpatial, true);
  check(lo, body, keys);
  EXPECT_GE(keys, 3u);  // the spine and the arm hold throughout, the leg twice

  std::vector<LandmarkFrame> hand;
  const RigidTransform A{test::rotationAbout({0, 0, 1}, 0.3), {-80, 20, 0}};
  const RigidTransform B{test::rotationAbout({1, 0, 0}, 0.6), {90, -30, 20}};
  for (int k = 0; k < 130; ++k) {
    test::FrameSpec f;
    f.t = k / 10.0;
    f.frame = k;
    f.body = test::standingBody();
    if (k != 60) f.right_hand = test::handInWorld(f.t < 6.5 ? A : B, Hand::kRight);
    hand.push_back(test::makeFrame(f));
  }
  check(handOptions(Space::kSpatial, /*keys=*/true), hand, keys);
  EXPECT_EQ(keys, 2u);
}

TEST(Recorder, LimbsAndJointsNeedNoHandAndMarkLowVisibility) {
  RecorderOptions lo;
  lo.mode = CaptureMode::limbs({Limb::kSpine, Limb::kLeftUpperLeg, Limb::kRightLowerArm},
                               Space::kSpatial, true);
  RecorderOptions jo;
  jo.mode = CaptureMode::joints({Joint::kHead, Joint::kRightKnee}, Space::kPlanar, true);
  std::vector<LandmarkFrame> frames;
  for (int k = 0; k < 100; ++k) {
    const double t = k / 20.0;
    LandmarkFrame f = test::thighFrame(t, k, 0.5 * std::sin(t));  // no hands at all
    if (k == 40) (*f.pose)[pose::kLeftKnee].visibility = 0.1;
    if (k == 41) f.pose.reset();
    if (k == 42) (*f.pose)[pose::kRightKnee].x = std::nan("");
    frames.push_back(f);
  }
  const Capture lc = captureSequence(frames, lo);
  ASSERT_EQ(lc.tracks.size(), 3u);
  EXPECT_EQ(lc.frames, 100u);
  EXPECT_EQ(lc.tracks[0].poses.size(), 99u);  // spine: only the frame without a pose
  EXPECT_EQ(lc.tracks[1].poses.size(), 98u);  // left upper leg: also the low-visibility knee
  ASSERT_EQ(lc.tracks[1].marked.size(), 2u);
  EXPECT_EQ(lc.tracks[1].marked[0].status, FrameStatus::kLowVisibility);
  EXPECT_EQ(lc.tracks[1].marked[0].frame, 40);
  EXPECT_EQ(lc.tracks[1].marked[1].status, FrameStatus::kMissingPose);
  for (const auto& p : lc.tracks[1].poses) {
    const AxisAngle aa = axisAngle(p.pose.real);
    EXPECT_NEAR(aa.axis.z() >= 0 ? aa.angle : -aa.angle, 0.5 * std::sin(p.t), 1e-9);
  }
  // The spine never moves: one key position; the swinging leg has none.
  EXPECT_EQ(lc.tracks[0].key_positions.size(), 1u);
  EXPECT_TRUE(lc.tracks[1].key_positions.empty());

  const Capture jc = captureSequence(frames, jo);
  ASSERT_EQ(jc.tracks.size(), 2u);
  EXPECT_EQ(jc.tracks[1].poses.size(), 98u);
  EXPECT_EQ(jc.tracks[1].marked[1].status, FrameStatus::kNonFinite);
  for (const auto& p : jc.tracks[0].poses) {
    EXPECT_LT((translation(p.pose) - Vec3(0, 190, 0)).norm(), 1e-9);  // head = nose, planar z = 0
    EXPECT_EQ(p.pose.real.w, 1.0);
  }
  EXPECT_EQ(jc.tracks[0].key_positions.size(), 1u);  // the head holds still (point metric)
}

TEST(Recorder, OutOfOrderAndResizedFramesAreMarked) {
  Recorder rec(handOptions(Space::kPlanar));
  rec.start(0);
  auto frame = [](double t, std::int64_t k, int w) {
    test::FrameSpec s;
    s.t = t;
    s.frame = k;
    s.width = w;
    s.right_hand = test::handInWorld({}, Hand::kRight);
    return test::makeFrame(s);
  };
  EXPECT_TRUE(rec.push(frame(0.0, 0, 640)).recorded);
  EXPECT_TRUE(rec.push(frame(0.1, 1, 640)).recorded);
  EXPECT_FALSE(rec.push(frame(0.05, 2, 640)).recorded);
  EXPECT_FALSE(rec.push(frame(0.2, 3, 800)).recorded);
  EXPECT_FALSE(rec.push(frame(0.3, 4, 0)).recorded);
  EXPECT_TRUE(rec.push(frame(0.4, 5, 640)).recorded);
  EXPECT_FALSE(rec.push(frame(std::nan(""), 6, 640)).recorded);
  const Track& tr = rec.capture().tracks[0];
  EXPECT_EQ(tr.poses.size(), 3u);
  ASSERT_EQ(tr.marked.size(), 4u);
  EXPECT_EQ(tr.marked[0].status, FrameStatus::kOutOfOrder);
  EXPECT_EQ(tr.marked[1].status, FrameStatus::kSizeChanged);
  EXPECT_EQ(tr.marked[2].status, FrameStatus::kSizeChanged);
  EXPECT_EQ(tr.marked[3].status, FrameStatus::kNonFinite);
  // Not recording: frames are ignored.
  rec.stop(0.5);
  EXPECT_FALSE(rec.push(frame(0.6, 7, 640)).recorded);
  rec.reset();
  EXPECT_TRUE(rec.capture().tracks[0].poses.empty());
}

TEST(Recorder, ModesValidateAndDescribeThemselves) {
  EXPECT_EQ(describe(CaptureMode::hand(Hand::kRight, Space::kSpatial, true)),
            "spatial key-position capture, right hand");
  EXPECT_EQ(describe(CaptureMode::limbs({Limb::kSpine, Limb::kLeftUpperLeg}, Space::kPlanar)),
            "planar limb capture: spine, left upper leg");
  EXPECT_EQ(describe(CaptureMode::joints({Joint::kLeftKnee}, Space::kSpatial, true)),
            "spatial joint capture with key positions: left knee");
  CaptureMode bad = CaptureMode::joints({}, Space::kSpatial);
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = CaptureMode::joints({Joint::kHead, Joint::kHead}, Space::kSpatial);
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = CaptureMode::joints({Joint::kHead}, Space::kSpatial);
  bad.parts.push_back(BodyPart::of(Limb::kSpine));
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = CaptureMode::hand(Hand::kLeft, Space::kSpatial);
  bad.parts.push_back(BodyPart::of(Hand::kRight));
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  RecorderOptions o;
  o.mode = CaptureMode::limbs({}, Space::kSpatial);
  EXPECT_THROW(Recorder{o}, std::invalid_argument);
  o = handOptions(Space::kSpatial, true);
  o.keys.hold = -1;
  EXPECT_THROW(Recorder{o}, std::invalid_argument);
  EXPECT_TRUE(captureSequence({}, handOptions(Space::kSpatial)).tracks[0].poses.empty());
}

TEST(Recorder, NoisyLimbAnglesAtSeveralFrameRatesWithMissingFrames) {
  // The left thigh swings as a(t) = 0.7 sin(t) in the image plane; 0.5 px landmark noise on a
  // 110 px limb gives angle errors ~ sqrt(2) * 0.5 / 110 = 0.0064 rad; the bound is 6 sigma.
  for (double fps : {5.0, 30.0, 60.0}) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(fps));
    std::vector<LandmarkFrame> frames;
    for (int k = 0; k < static_cast<int>(6 * fps); ++k) {
      const double t = static_cast<double>(k) / fps;
      LandmarkFrame f = test::thighFrame(t, k, 0.7 * std::sin(t));
      if (k % 7 == 5) f.pose.reset();  // every 7th frame the tracker lost the body
      test::addNoise(f, rng, 0.5);
      frames.push_back(f);
    }
    RecorderOptions o;
    o.mode = CaptureMode::limbs({Limb::kLeftUpperLeg}, Space::kPlanar);
    const Capture c = captureSequence(frames, o);
    const Track& tr = c.tracks[0];
    EXPECT_EQ(tr.poses.size() + tr.marked.size(), frames.size());
    for (const auto& m : tr.marked) {
      EXPECT_EQ(m.status, FrameStatus::kMissingPose);
      EXPECT_EQ(m.frame % 7, 5);
    }
    for (const auto& p : tr.poses) {
      const AxisAngle aa = axisAngle(p.pose.real);
      EXPECT_NEAR(aa.axis.z() >= 0 ? aa.angle : -aa.angle, 0.7 * std::sin(p.t), 0.04) << fps;
      EXPECT_LT((translation(p.pose) - Vec3(30, 0, 0)).norm(), 3.0);  // parent = left hip
    }
  }
}
