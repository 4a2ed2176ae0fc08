// The studio's segments and its recovery in the camera frame C (issue 12: item 6 "one person, never
// two: ... nothing is blended across a split", in the studio; item 8's sessions/studio recovery in
// C), driven through the controller without a window.
//
// Segments: a recording in which the tracker switched people is cut at the identity split; the
// capture (and so designs, plots and exports) holds one segment, recorded again from its own frames
// only. The independent method every check compares with is a second controller that is given just
// that segment's frames as its source and records them: the segment's capture must equal it bit for
// bit (the same recorder, options and frames: no tolerance to derive), and "all" (the recording as
// made) must differ from it where something crossed the split.
//
// Recovery: the journal keeps each frame's world landmarks, so a recording in C dropped mid-way is
// placed in C again by the recorder at recovery and equals, bit for bit, the uninterrupted
// recording of the same frames, its key positions included (a spatial hand's keys are made again
// from the whole recording's shape at the stop, hand_keys.hpp, so the keys journaled while
// recording are not those keys).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "common/scratch_dir.hpp"
#include "controller.hpp"
#include "dqm/io/convert.hpp"
#include "dqm/io/journal.hpp"
#include "studio/metric_landmarks.hpp"
#include "studio/synthetic_landmarks.hpp"

namespace fs = std::filesystem;
using namespace dqm;
using namespace dqm::studio;

namespace {

fs::path tmpDir() {
  return dqm::testing::scratchDir("studio_test");
}

constexpr std::size_t kSwitchW = 200;  // makeSequence(): 642 frames at 30 fps

/// The synthetic right hand and body of W (4 pauses of 4.6 s, 1 s moves) where, from frame 200
/// on, "another person" stands 0.3 image widths to the left: one identity split at frame 200.
/// Segment 1 (frames 0-199) holds the first pause; segment 2 (200-641) the rest of the second,
/// 3.5 s, too short for a key (hold 4 s), and the third and fourth.
std::vector<capture::LandmarkFrame> twoPeopleW() {
  auto frames = testdata::makeSequence().frames;
  for (std::size_t i = kSwitchW; i < frames.size(); ++i) {
    for (auto& l : *frames[i].pose) l.x -= 0.3;
    for (auto& l : *frames[i].right_hand) l.x -= 0.3;
  }
  return frames;
}

std::vector<capture::LandmarkFrame> slice(const std::vector<capture::LandmarkFrame>& f,
                                          std::size_t b, std::size_t e) {
  return {f.begin() + static_cast<std::ptrdiff_t>(b), f.begin() + static_cast<std::ptrdiff_t>(e)};
}

/// What recording `frames` alone gives, with the same settings (`setup`: script actions; `after`:
/// actions after the recording, e.g. a segment choice).
capture::Capture recordedAlone(const std::vector<capture::LandmarkFrame>& frames,
                               const std::vector<std::string>& setup,
                               const std::vector<std::string>& after = {}) {
  Controller c;
  c.setLandmarks(frames, "alone.jsonl");
  for (const auto& a : setup) c.runAction(a);
  c.runAction("record-all");
  for (const auto& a : after) c.runAction(a);
  EXPECT_NE(c.capture(), nullptr);
  return c.capture() ? *c.capture() : capture::Capture{};
}

void expectSamePose(const capture::PoseSample& a, const capture::PoseSample& b,
                    const std::string& what) {
  EXPECT_EQ(a.frame, b.frame) << what;
  EXPECT_EQ(a.t, b.t) << what;
  EXPECT_EQ(a.pose.array(), b.pose.array()) << what;  // bit for bit
}

/// Bit-identical captures: every track's poses, recorded poses and key positions.
void expectSameCapture(const capture::Capture& a, const capture::Capture& b) {
  EXPECT_EQ(a.frame, b.frame);
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_EQ(a.t_start, b.t_start);
  EXPECT_EQ(a.t_stop, b.t_stop);
  ASSERT_EQ(a.tracks.size(), b.tracks.size());
  for (std::size_t t = 0; t < a.tracks.size(); ++t) {
    const auto &x = a.tracks[t], &y = b.tracks[t];
    ASSERT_EQ(x.part, y.part);
    ASSERT_EQ(x.poses.size(), y.poses.size()) << "track " << t;
    for (std::size_t k = 0; k < x.poses.size(); ++k)
      expectSamePose(x.poses[k], y.poses[k], "pose " + std::to_string(k));
    ASSERT_EQ(x.recorded.size(), y.recorded.size());
    for (std::size_t k = 0; k < x.recorded.size(); ++k)
      expectSamePose(x.recorded[k], y.recorded[k], "recorded " + std::to_string(k));
    ASSERT_EQ(x.key_positions.size(), y.key_positions.size()) << "track " << t;
    for (std::size_t k = 0; k < x.key_positions.size(); ++k)
      expectSamePose(x.key_positions[k], y.key_positions[k], "key " + std::to_string(k));
    EXPECT_EQ(x.marked.size(), y.marked.size());
  }
}

bool sameBits(const DualQuaternion& a, const DualQuaternion& b) {
  return a.array() == b.array();
}

}  // namespace

// ---- segments: the list, the default, the choice ---------------------------------------------

TEST(ControllerSegments, ListsTheSegmentsAndHoldsTheLongestRecordedAlone) {
  const auto frames = twoPeopleW();
  const std::vector<std::string> setup{"capture key-position planar"};
  Controller c;
  c.setLandmarks(frames, "two-people.jsonl");
  EXPECT_TRUE(c.segments().empty());  // nothing recorded yet
  for (const auto& a : setup) c.runAction(a);
  c.runAction("record-all");
  ASSERT_EQ(c.identitySplits().size(), 1u);
  ASSERT_EQ(c.segments().size(), 2u);
  const auto& s1 = c.segments()[0];
  const auto& s2 = c.segments()[1];
  EXPECT_EQ(s1.number, 1u);
  EXPECT_EQ(s1.frames, kSwitchW);
  EXPECT_EQ(s1.first_frame, 0);
  EXPECT_EQ(s1.last_frame, 199);
  EXPECT_EQ(s1.t0, frames[0].t);
  EXPECT_EQ(s1.t1, frames[199].t);
  EXPECT_EQ(s1.duration(), frames[199].t - frames[0].t);
  EXPECT_EQ(s2.number, 2u);
  EXPECT_EQ(s2.frames, frames.size() - kSwitchW);
  EXPECT_EQ(s2.first_frame, 200);
  EXPECT_EQ(s2.last_frame, static_cast<std::int64_t>(frames.size()) - 1);
  EXPECT_EQ(s2.t0, frames[200].t);
  EXPECT_EQ(s2.t1, frames.back().t);
  // The longest (the CLI's default) is what the capture holds, and exactly what recording its
  // frames alone gives.
  EXPECT_EQ(c.segmentChoice().kind, capture::SegmentChoice::Kind::kLongest);
  EXPECT_EQ(c.shownSegment(), 2u);
  expectSameCapture(*c.capture(), recordedAlone(slice(frames, kSwitchW, frames.size()), setup));
  EXPECT_EQ(c.keyCount(), 2u);  // the second pause is cut to 3.5 s by the split: no key
  for (const auto& p : c.capture()->tracks[0].poses) EXPECT_GE(p.frame, 200);
  // The lines the capture pane shows.
  const auto lines = c.segmentLines();
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "segment 1: frames 0 to 199 (200 frames), t 0.000 to 6.633 s, 6.633 s");
  EXPECT_EQ(lines[1],
            "segment 2: frames 200 to 641 (442 frames), t 6.667 to 21.367 s, 14.700 s (shown)");
  // The quality report is the shown segment's, of the whole recording's frames.
  ASSERT_GE(c.qualityReport().size(), 2u);
  EXPECT_EQ(c.qualityReport()[0].rfind("frames: 642 read, 442 recorded", 0), 0u)
      << c.qualityReport()[0];
  EXPECT_EQ(c.qualityReport()[1],
            "identity splits: 1; segment 2 of 2 (longest): frames 200 to 641, 442 of 642 frames");
  EXPECT_NE(c.qualityReport().back().find("the capture holds segment 2 of 2"), std::string::npos)
      << c.qualityReport().back();
  EXPECT_NE(c.message().find("WARNING: the tracker switched people 1 time"), std::string::npos)
      << c.message();
}

TEST(ControllerSegments, ChoosingASegmentGivesDesignsAndExportsOfItsFramesOnly) {
  const auto frames = twoPeopleW();
  const std::vector<std::string> setup{"capture key-position planar"};
  Controller c;
  c.setLandmarks(frames, "two-people.jsonl");
  for (const auto& a : setup) c.runAction(a);
  c.runAction("record-all");
  ASSERT_EQ(c.segments().size(), 2u);

  // Segment 1: the first person only, as recording frames 0-199 alone gives it.
  c.runAction("segment 1");
  EXPECT_EQ(c.shownSegment(), 1u);
  EXPECT_EQ(c.segmentChoice().kind, capture::SegmentChoice::Kind::kNumber);
  expectSameCapture(*c.capture(), recordedAlone(slice(frames, 0, kSwitchW), setup));
  EXPECT_EQ(c.keyCount(), 1u);
  EXPECT_NE(c.message().find("segment 1 of 2 (1): frames 0 to 199, 200 of 642 frames"),
            std::string::npos)
      << c.message();
  EXPECT_EQ(c.segmentLines()[0].substr(c.segmentLines()[0].size() - 7), "(shown)");
  const fs::path poses1 = tmpDir() / "segment1.csv";
  c.runAction("export-captured " + poses1.string());
  EXPECT_NE(c.message().find("; segment 1 of 2"), std::string::npos) << c.message();
  {
    const auto back = io::readTracks(poses1);
    ASSERT_EQ(back.tracks.size(), 1u);
    EXPECT_EQ(back.tracks[0].present(), kSwitchW);
    for (double t : back.tracks[0].t) EXPECT_LE(t, frames[kSwitchW - 1].t + 1e-9);
  }

  // Segment 2: its two key positions design a motion that never reaches the first person.
  c.runAction("segment 2");
  ASSERT_EQ(c.keyCount(), 2u);
  c.runAction("motion screw");
  ASSERT_EQ(c.motions().size(), 1u);
  const DesignedMotion& m = c.motions()[0];
  ASSERT_TRUE(m.error.empty()) << m.error;
  ASSERT_FALSE(m.t().empty());
  const auto& keys = c.capture()->tracks[0].key_positions;
  for (double t : m.t()) {
    EXPECT_GE(t, keys.front().t - 1e-9);
    EXPECT_LE(t, keys.back().t + 1e-9);
    EXPECT_GE(t, frames[kSwitchW].t);  // after the split
  }
  const fs::path keys2 = tmpDir() / "segment2_keys.csv";
  c.runAction("export-keys " + keys2.string());
  {
    const auto back = io::readTracks(keys2);
    ASSERT_EQ(back.tracks.size(), 1u);
    ASSERT_EQ(back.tracks[0].present(), 2u);
    for (double t : back.tracks[0].t) EXPECT_GE(t, frames[kSwitchW].t);
  }

  // All, joined as recorded (the CLI's --segment all): both people in one capture; the split
  // cut the second pause, so 3 keys, and the first key lies before the split.
  c.runAction("segment all");
  EXPECT_EQ(c.shownSegment(), 0u);
  EXPECT_EQ(c.poseCount(), frames.size());
  EXPECT_EQ(c.keyCount(), 3u);
  EXPECT_LT(c.capture()->tracks[0].key_positions.front().t, frames[kSwitchW].t);
  EXPECT_NE(c.qualityReport().back().find("all 2 segments are joined"), std::string::npos)
      << c.qualityReport().back();
  EXPECT_EQ(c.segmentDescription(),
            "all 2 joined as recorded (the splits say they are different people)");
  EXPECT_NE(c.message().find("segment all 2 joined as recorded"), std::string::npos) << c.message();
  for (const auto& l : c.segmentLines())
    EXPECT_NE(l.find("(shown, joined)"), std::string::npos) << l;
  // And back to the default.
  c.runAction("segment longest");
  EXPECT_EQ(c.shownSegment(), 2u);
  c.runAction("segment first");
  EXPECT_EQ(c.shownSegment(), 1u);
}

TEST(ControllerSegments, BadChoicesAreRefusedAndChangeNothing) {
  Controller c;
  EXPECT_THROW(c.runAction("segment 1"), std::invalid_argument);  // no recording
  c.setLandmarks(twoPeopleW(), "two-people.jsonl");
  c.runAction("capture continuous planar");
  c.runAction("record-all");
  ASSERT_EQ(c.segments().size(), 2u);
  const fs::path csv = tmpDir() / "segments_import.csv";
  c.runAction("export-captured " + csv.string());
  const capture::Capture before = *c.capture();
  for (const char* bad : {"segment 3", "segment 0", "segment -1", "segment two", "segment",
                          "segment 1 2", "segment 1.5"}) {
    SCOPED_TRACE(bad);
    EXPECT_THROW(c.runAction(bad), std::invalid_argument);
    expectSameCapture(*c.capture(), before);
    EXPECT_EQ(c.shownSegment(), 2u);
  }
  try {
    c.runAction("segment 3");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("the recording has 2 segments"), std::string::npos)
        << e.what();
  }
  // Not while recording.
  c.runAction("rewind");
  c.runAction("record");
  EXPECT_THROW(c.runAction("segment 1"), std::invalid_argument);
  c.runAction("stop");
  // An imported capture has no segments of this studio's recording.
  c.runAction("import " + csv.string());
  EXPECT_TRUE(c.segments().empty());
  EXPECT_EQ(c.shownSegment(), 0u);
  EXPECT_EQ(c.segmentDescription(), "");
  EXPECT_THROW(c.runAction("segment 1"), std::invalid_argument);
}

TEST(ControllerSegments, OnePersonThroughoutIsOneSegmentAndChangesNothing) {
  const auto frames = testdata::makeSequence().frames;
  Controller c;
  c.setLandmarks(frames, "hand.jsonl");
  c.runAction("capture key-position planar");
  c.runAction("record-all");
  EXPECT_TRUE(c.identitySplits().empty());
  ASSERT_EQ(c.segments().size(), 1u);
  EXPECT_EQ(c.segmentLines().at(0),
            "segment 1: frames 0 to 641 (642 frames), t 0.000 to 21.367 s, 21.367 s (shown)");
  EXPECT_EQ(c.segmentDescription(), "1 of 1 (one person throughout)");
  EXPECT_EQ(c.exportNote(), "");  // nothing to say in W without splits
  const capture::Capture whole = *c.capture();
  EXPECT_EQ(c.keyCount(), 4u);
  for (const char* a : {"segment all", "segment 1", "segment first", "segment longest"}) {
    c.runAction(a);
    expectSameCapture(*c.capture(), whole);
  }
  EXPECT_NE(c.message().find("nobody switched"), std::string::npos) << c.message();
  EXPECT_THROW(c.runAction("segment 2"), std::invalid_argument);
  // The quality report has no splits line, as before segments existed.
  for (const auto& l : c.qualityReport())
    EXPECT_EQ(l.find("identity splits"), std::string::npos) << l;
}

// ---- in the camera frame C: nothing blended across the split ---------------------------------

namespace {
constexpr std::size_t kSwitchC = 150;

/// A still metric hand at 0.6 m and a body at 2.5 m (tests/render/studio/metric_landmarks.hpp),
/// 300 frames at 30 fps; from frame 150 on, "another person" of the same build 0.25 image widths
/// to the left (160 px: 0.17 m at the hand, the body's torso ~110 px): one identity split.
std::vector<capture::LandmarkFrame> twoPeopleC(const capture::CameraIntrinsics& k) {
  auto frames = testdata::metricHand(k, 300, testdata::stillAt, /*body=*/true);
  for (std::size_t i = kSwitchC; i < frames.size(); ++i) {
    for (auto& l : *frames[i].pose) l.x -= 0.25;
    for (auto& l : *frames[i].right_hand) l.x -= 0.25;
  }
  return frames;
}
}  // namespace

TEST(ControllerSegments, InTheCameraFrameTheSmoothingNeverCrossesTheSplit) {
  const auto k = capture::intrinsicsFromFov(640, 480, 60);
  const auto frames = twoPeopleC(k);
  // Live One Euro smoothing carries state from frame to frame: joined, the second person's first
  // poses are pulled toward the first person's place.
  const std::vector<std::string> setup{"frame camera", "smooth on", "capture key-position spatial"};
  Controller c;
  c.setLandmarks(frames, "two-people-metric.jsonl");
  for (const auto& a : setup) c.runAction(a);
  c.runAction("record-all");
  ASSERT_EQ(c.capture()->frame, capture::PoseFrame::kCamera);
  ASSERT_EQ(c.identitySplits().size(), 1u);
  EXPECT_EQ(c.identitySplits()[0].frame, static_cast<std::int64_t>(kSwitchC));
  ASSERT_EQ(c.segments().size(), 2u);
  EXPECT_EQ(c.shownSegment(), 1u);  // equal lengths: the longest is the first
  expectSameCapture(*c.capture(), recordedAlone(slice(frames, 0, kSwitchC), setup));
  EXPECT_EQ(c.keyCount(), 1u);  // 5 s still: one key

  c.runAction("segment 2");
  const capture::Capture alone = recordedAlone(slice(frames, kSwitchC, frames.size()), setup);
  expectSameCapture(*c.capture(), alone);
  EXPECT_EQ(c.keyCount(), 1u);
  EXPECT_NE(c.exportNote().find("in frame C (metres, camera fov 60 deg (default)); segment 2 of 2"),
            std::string::npos)
      << c.exportNote();
  const DualQuaternion first2 = c.capture()->tracks[0].poses.front().pose;

  // Joined, the same frame's pose is somewhere else: the filter blended the two people. The jump
  // is 0.17 m; the One Euro filter's first output after it moves a fraction alpha < 1 of it
  // (its derivative is itself low-passed, so the cutoff has not risen yet): more than 1 cm short.
  c.runAction("segment all");
  const auto& joined = c.capture()->tracks[0].poses;
  const auto at = std::find_if(joined.begin(), joined.end(), [](const capture::PoseSample& p) {
    return p.frame == static_cast<std::int64_t>(kSwitchC);
  });
  ASSERT_NE(at, joined.end());
  const double gap = (translation(at->pose) - translation(first2)).norm();
  EXPECT_GT(gap, 0.01) << "joined, the first pose after the split is " << gap
                       << " m from the second person's";
  EXPECT_LT(gap, 0.17 + 1e-3);
}

// ---- recovery in C equals the uninterrupted recording ------------------------------------------

namespace {
/// The metric hand with two 5 s pauses 0.1 m apart and a 1 s move between (11 s, 330 frames), with
/// 0.3 px of image jitter and 1 mm of world-landmark jitter (so the keys made at the stop from the
/// recorded shape differ from the keys taken while recording).
std::vector<capture::LandmarkFrame> twoPausesC(const capture::CameraIntrinsics& k) {
  auto at = [](double t) -> RigidTransform {
    const double e = std::clamp(t - 5.0, 0.0, 1.0);
    return {Mat3::Identity(), Vec3(-0.05 + 0.1 * e, 0.0, -0.6)};
  };
  auto frames = testdata::metricHand(k, 330, at);
  std::mt19937_64 rng(41);
  std::normal_distribution<double> px(0, 0.3), mm(0, 0.001);
  for (auto& f : frames) {
    for (auto& l : *f.right_hand) {
      l.x += px(rng) / k.width;
      l.y += px(rng) / k.height;
    }
    for (auto& w : *f.right_hand_world) {
      w.x += mm(rng);
      w.y += mm(rng);
      w.z += mm(rng);
    }
  }
  return frames;
}
}  // namespace

TEST(ControllerSegments, ARecordingInCRecoveredFromItsJournalEqualsTheUninterruptedOne) {
  const auto k = capture::intrinsicsFromFov(640, 480, 60);
  const auto frames = twoPausesC(k);
  constexpr std::size_t kCrashAt = 320;  // both pauses held 4 s or more: 2 keys
  for (const bool smooth : {false, true}) {
    SCOPED_TRACE(smooth ? "smoothing on" : "smoothing off");
    const std::vector<std::string> setup{"frame camera", "fov 55",
                                         smooth ? "smooth on" : "smooth off",
                                         "capture key-position spatial"};
    const fs::path j = tmpDir() / (smooth ? "recover-c-smooth.dqj" : "recover-c.dqj");
    {
      Controller c;
      c.setJournalPath(j);
      c.setLandmarks(frames, "metric.jsonl");
      for (const auto& a : setup) c.runAction(a);
      c.runAction("record");
      c.advance(kCrashAt);
      ASSERT_TRUE(c.recording());
    }  // dropped mid-recording: the journal is left unfinished
    // The uninterrupted recording of the same frames, stopped at the same frame.
    Controller u;
    u.setLandmarks(frames, "metric.jsonl");
    for (const auto& a : setup) u.runAction(a);
    u.runAction("record");
    u.advance(kCrashAt);
    u.runAction("stop");
    ASSERT_EQ(u.capture()->frame, capture::PoseFrame::kCamera);
    ASSERT_EQ(u.keyCount(), 2u);

    Controller r;
    r.setJournalPath(j);
    ASSERT_TRUE(r.pendingRecovery());
    r.recover();
    EXPECT_NE(r.message().find("placed in frame C again from the journaled world landmarks"),
              std::string::npos)
        << r.message();
    ASSERT_NE(r.capture(), nullptr);
    ASSERT_EQ(r.capture()->frame, capture::PoseFrame::kCamera);
    ASSERT_TRUE(r.capture()->camera && u.capture()->camera);
    EXPECT_EQ(r.capture()->camera->fx, u.capture()->camera->fx);
    EXPECT_EQ(r.capture()->camera->cx, u.capture()->camera->cx);
    EXPECT_EQ(r.capture()->camera->source, "fov 55 deg");
    EXPECT_EQ(r.smoothing(), smooth);
    expectSameCapture(*r.capture(), *u.capture());
    EXPECT_EQ(r.units(), "m");
    // Why the journal's own key positions could not simply be taken (as the recovery in C did
    // before it placed the frames again): they are the keys of the recording so far, made before
    // the stop refined them from the whole recording's shape.
    const io::JournalReplay rep = io::replayJournal(j);
    const auto journaled = rep.keyPositions();
    ASSERT_EQ(journaled.size(), 2u);
    bool anyDiffers = false;
    for (std::size_t i = 0; i < journaled.size(); ++i)
      anyDiffers =
          anyDiffers || !sameBits(journaled[i].pose, u.capture()->tracks[0].key_positions[i].pose);
    EXPECT_TRUE(anyDiffers);
    r.discardRecovery();
  }
}

TEST(ControllerSegments, ARecoveredRecordingIsCutAtItsSplitsToo) {
  const auto frames = twoPeopleW();
  constexpr std::size_t kCrashAt = 500;  // segments of 200 and 300 frames
  const std::vector<std::string> setup{"capture key-position planar"};
  const fs::path j = tmpDir() / "recover-two-people.dqj";
  {
    Controller c;
    c.setJournalPath(j);
    c.setLandmarks(frames, "two-people.jsonl");
    for (const auto& a : setup) c.runAction(a);
    c.runAction("record");
    c.advance(kCrashAt);
    ASSERT_TRUE(c.recording());
  }  // dropped mid-recording
  Controller r;
  r.setJournalPath(j);
  ASSERT_TRUE(r.pendingRecovery());
  r.recover();
  ASSERT_EQ(r.identitySplits().size(), 1u);
  EXPECT_EQ(r.identitySplits()[0].frame, static_cast<std::int64_t>(kSwitchW));
  ASSERT_EQ(r.segments().size(), 2u);
  EXPECT_EQ(r.segments()[1].frames, kCrashAt - kSwitchW);
  EXPECT_EQ(r.shownSegment(), 2u);  // the longest
  expectSameCapture(*r.capture(), recordedAlone(slice(frames, kSwitchW, kCrashAt), setup));
  EXPECT_NE(r.message().find("WARNING: the tracker switched people 1 time"), std::string::npos)
      << r.message();
  r.runAction("segment 1");
  expectSameCapture(*r.capture(), recordedAlone(slice(frames, 0, kSwitchW), setup));
  r.runAction("segment all");  // the recording as it was made, joined
  expectSameCapture(*r.capture(),
                    recordedAlone(slice(frames, 0, kCrashAt), setup, {"segment all"}));
  r.discardRecovery();
}
