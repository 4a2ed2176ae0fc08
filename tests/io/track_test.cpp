// The typed track model (io/track.hpp, issue 17 item 1): parts, kinds and spaces as types, the
// words files hold for them, the link between a part's capture and its key positions, and the
// capture <-> tracks conversions both ways.
#include "dqm/io/track.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "dqm/capture/recorder.hpp"
#include "dqm/io/convert.hpp"

namespace dqm::io {
namespace {

TEST(TrackModel, EveryPartsSlugAndNameReadBackAsThatPart) {
  std::vector<capture::BodyPart> all = {capture::BodyPart::of(capture::Hand::kRight),
                                        capture::BodyPart::of(capture::Hand::kLeft)};
  for (const auto& j : capture::allJoints()) all.push_back(capture::BodyPart::of(j.joint));
  for (const auto& l : capture::allLimbs()) all.push_back(capture::BodyPart::of(l.limb));
  ASSERT_EQ(all.size(), 24u);
  for (const auto& p : all) {
    EXPECT_EQ(partFromText(capture::slug(p)), p) << capture::slug(p);
    EXPECT_EQ(partFromText(capture::name(p)), p) << capture::name(p);
    PoseTrack t;
    t.kind = p.kind == capture::PartKind::kHand ? capture::PartKind::kJoint : capture::PartKind::kHand;
    ASSERT_TRUE(t.setPart(capture::slug(p)));
    EXPECT_EQ(t.kind, p.kind) << "the kind follows the part";
    EXPECT_EQ(t.partSlug(), capture::slug(p));
  }
  EXPECT_EQ(partFromText("right"), capture::BodyPart::of(capture::Hand::kRight));
  EXPECT_EQ(partFromText("Left_Hand"), capture::BodyPart::of(capture::Hand::kLeft));
}

TEST(TrackModel, UnknownPartsStayUnknownAndKeepTheKind) {
  for (const char* text : {"", "left heel", "table_3_1_planar", "right-hand-2"}) {
    PoseTrack t;
    t.kind = capture::PartKind::kJoint;
    EXPECT_FALSE(partFromText(text)) << text;
    EXPECT_FALSE(t.setPart(text)) << text;
    EXPECT_FALSE(t.part);
    EXPECT_EQ(t.kind, capture::PartKind::kJoint);
    EXPECT_EQ(t.partSlug(), "");
  }
}

TEST(TrackModel, KindAndSpaceWordsRoundTrip) {
  for (auto k : {capture::PartKind::kHand, capture::PartKind::kJoint, capture::PartKind::kLimb}) {
    EXPECT_EQ(capture::partKindFromString(capture::toString(k)), k);
    EXPECT_EQ(capture::partKindFromString(std::string(capture::toString(k)) + "s"), k);
  }
  for (auto s : {capture::Space::kPlanar, capture::Space::kSpatial})
    EXPECT_EQ(capture::spaceFromString(capture::toString(s)), s);
  for (const char* bad : {"", "Hand", "joint ", "plane", "3d"}) {
    EXPECT_FALSE(capture::partKindFromString(bad)) << bad;
    EXPECT_FALSE(capture::spaceFromString(bad)) << bad;
  }
}

PoseTrack track(const std::string& name, std::optional<capture::BodyPart> part, bool keys, bool motion = false) {
  PoseTrack t;
  t.name = name;
  t.part = part;
  if (part) t.kind = part->kind;
  t.key_positions = keys;
  t.motion = motion;
  t.poses.emplace_back(DualQuaternion::identity());
  return t;
}

TEST(TrackModel, KeyPositionsAreLinkedToTheirPartsCapture) {
  const auto knee = capture::BodyPart::of(capture::Joint::kLeftKnee);
  const auto hand = capture::BodyPart::of(capture::Hand::kRight);
  TrackSet set;
  // the names do not follow "<name> key positions": the part links them
  set.tracks = {track("hand keys", hand, true), track("knee", knee, false), track("hand", hand, false),
                track("knee bspline", knee, false, true), track("pauses of the knee", knee, true)};
  EXPECT_EQ(continuousOf(set, set.tracks[0]), &set.tracks[2]);
  EXPECT_EQ(keyPositionsOf(set, set.tracks[2]), &set.tracks[0]);
  EXPECT_EQ(continuousOf(set, set.tracks[4]), &set.tracks[1]) << "a designed motion is not a capture";
  EXPECT_EQ(keyPositionsOf(set, set.tracks[1]), &set.tracks[4]);
  EXPECT_EQ(keyPositionsOf(set, set.tracks[3]), &set.tracks[4]) << "a motion of the part finds the part's keys";
  set.tracks.erase(set.tracks.begin() + 4);
  EXPECT_EQ(keyPositionsOf(set, set.tracks[1]), nullptr);
}

TEST(TrackModel, TwoCapturesOfOnePartAreToldApartByName) {
  const auto hand = capture::BodyPart::of(capture::Hand::kRight);
  TrackSet set;
  set.tracks = {track("take 1", hand, false), track("take 2", hand, false), track("take 2 key positions", hand, true),
                track("take 1 key positions", hand, true)};
  EXPECT_EQ(keyPositionsOf(set, set.tracks[0]), &set.tracks[3]);
  EXPECT_EQ(keyPositionsOf(set, set.tracks[1]), &set.tracks[2]);
  EXPECT_EQ(continuousOf(set, set.tracks[2]), &set.tracks[1]);
  EXPECT_EQ(continuousOf(set, set.tracks[3]), &set.tracks[0]);
}

TEST(TrackModel, TracksWithoutAPartAreLinkedByNameOnly) {
  TrackSet set;
  set.tracks = {track("marker", std::nullopt, false), track("other key positions", std::nullopt, true),
                track("marker key positions", std::nullopt, true)};
  EXPECT_EQ(keyPositionsOf(set, set.tracks[0]), &set.tracks[2]);
  EXPECT_EQ(continuousOf(set, set.tracks[1]), nullptr);
  EXPECT_EQ(continuousOf(set, set.tracks[2]), &set.tracks[0]);
  // a known part is never linked to an unknown one, whatever the names
  set.tracks[0].part = capture::BodyPart::of(capture::Joint::kHead);
  EXPECT_EQ(keyPositionsOf(set, set.tracks[0]), nullptr);
}

TEST(TrackModel, ACaptureSurvivesTracksAndBack) {
  capture::Capture c;
  c.width = 800;
  c.height = 600;
  c.frame = capture::PoseFrame::kCamera;
  c.mode.space = capture::Space::kSpatial;
  c.mode.kind = capture::CaptureKind::kJoints;
  for (auto j : {capture::Joint::kRightKnee, capture::Joint::kLeftElbow}) {
    capture::Track tr;
    tr.part = capture::BodyPart::of(j);
    for (int k = 0; k < 5; ++k) {
      capture::PoseSample s;
      s.t = 0.1 * k;
      s.frame = k;
      s.pose = dualQuatFromRotationTranslation(Quaternion::identity(), Vec3(0.1 * k, static_cast<double>(j), -1));
      tr.poses.push_back(s);
      tr.recorded.push_back(s);
      if (k % 2 == 0) tr.key_positions.push_back(s);
    }
    c.mode.parts.push_back(tr.part);
    c.tracks.push_back(tr);
  }
  const TrackSet set = tracksFromCapture(c, "test", 10);
  ASSERT_EQ(set.tracks.size(), 4u);  // two captures and their key positions
  for (const auto& t : set.tracks) {
    ASSERT_TRUE(t.part);
    EXPECT_EQ(t.kind, capture::PartKind::kJoint);
    EXPECT_EQ(t.space, capture::Space::kSpatial);
    const PoseTrack* other = t.key_positions ? continuousOf(set, t) : keyPositionsOf(set, t);
    ASSERT_NE(other, nullptr) << t.name;
    EXPECT_EQ(other->part, t.part);
  }
  std::vector<bool> timed;
  const capture::Capture back = captureFromTracks(set, &timed);
  EXPECT_EQ(back.width, 800);
  EXPECT_EQ(back.frame, capture::PoseFrame::kCamera);
  EXPECT_EQ(back.mode.kind, capture::CaptureKind::kJoints);
  ASSERT_EQ(back.tracks.size(), 2u);
  EXPECT_EQ(timed, (std::vector<bool>{true, true}));
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back.tracks[i].part, c.tracks[i].part);
    ASSERT_EQ(back.tracks[i].poses.size(), 5u);
    ASSERT_EQ(back.tracks[i].key_positions.size(), 3u);
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(back.tracks[i].key_positions[k].frame, c.tracks[i].key_positions[k].frame);
      EXPECT_EQ(back.tracks[i].key_positions[k].pose.dual.array(), c.tracks[i].key_positions[k].pose.dual.array());
    }
  }
}

}  // namespace
}  // namespace dqm::io
