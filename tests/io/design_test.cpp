// The one design step (io/design.hpp, issue 17 item 2): which design a track gets, how it is
// sampled, its label and notes, checked against the motion library called directly.
#include "dqm/io/design.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/paper_tables.hpp"
#include "dqm/geometry/dual_quaternion.hpp"
#include "dqm/io/convert.hpp"

namespace dqm::io {
namespace {

const PoseTrack& named(const TrackSet& s, const std::string& name) {
  for (const auto& t : s.tracks)
    if (t.name == name) return t;
  throw std::runtime_error("no track '" + name + "'");
}

TrackSet armRaise() {
  // the built-in recording: joints, limbs and the right hand, in C, with times
  return captureTracks(readTracks(std::string(DQM_DATA_DIR) + "/landmarks/arm_raise.jsonl"));
}

motion::MotionSpec bspline(int degree) {
  motion::MotionSpec s;
  s.method = motion::Method::kBSpline;
  s.degree = degree;
  s.clamp_degree = true;
  return s;
}

// Exact agreement: the step calls the same engine on the same poses and evaluates it at the u it
// writes, u_k = k/(N-1), so every sample is the engine's value there bit for bit.
template <class M>
auto sampledAt(const M& m, std::size_t N) {
  std::vector<decltype(m.evaluate(0.0))> out;
  for (std::size_t k = 0; k < N; ++k)
    out.push_back(m.evaluate(k == 0 ? 0.0 : static_cast<double>(k) / static_cast<double>(N - 1)));
  return out;
}

void expectSameDq(const DualQuaternion& a, const DualQuaternion& b) {
  for (int i = 0; i < 8; ++i) EXPECT_EQ(a[i], b[i]) << "component " << i;
}

TEST(DesignTrack, APaperTableIsDesignedOnItsPosesAndSampledAtEvenU) {
  const TrackSet set = readTracks(dqm::testing::paperTable("table_3_1_planar.csv"));
  const PoseTrack& keys = set.tracks.front();
  DesignRequest r;
  r.spec = bspline(3);
  r.samples = 37;
  r.sampling = Sampling::kEvenInU;
  r.timed = false;  // a paper table's rows are no times
  const TrackDesign d = designTrack(keys, r);
  const auto direct = sampledAt(motion::designMotion(keys.presentPoses(), r.spec), 37);
  ASSERT_EQ(d.track.poses.size(), 37u);
  ASSERT_EQ(d.track.u.size(), 37u);
  EXPECT_TRUE(d.track.t.empty());
  for (std::size_t k = 0; k < 37; ++k) {
    ASSERT_TRUE(d.track.poses[k]);
    expectSameDq(*d.track.poses[k], direct[k]);
    EXPECT_EQ(d.track.u[k], k == 0 ? 0.0 : static_cast<double>(k) / 36.0);
  }
  EXPECT_TRUE(d.track.motion);
  EXPECT_EQ(d.label, "bspline-p3");
  EXPECT_EQ(d.track.name, keys.name + " bspline-p3");
  EXPECT_EQ(d.track.kind, keys.kind);
  EXPECT_EQ(d.track.space, keys.space);
  ASSERT_FALSE(d.notes.empty());
  EXPECT_NE(d.notes.front().find("no times"), std::string::npos) << d.notes.front();
}

TEST(DesignTrack, AJointIsDesignedOnItsPointsAndAHandOnItsPoses) {
  const TrackSet set = armRaise();
  const PoseTrack& wrist = named(set, "right wrist");
  const PoseTrack& hand = named(set, "right hand");
  ASSERT_EQ(wrist.kind, capture::PartKind::kJoint);
  DesignRequest r;
  r.spec = bspline(3);
  r.samples = 25;
  r.sampling = Sampling::kEvenInU;
  const TrackDesign j = designTrack(wrist, r);
  std::vector<Vec3> pts;
  for (const auto& q : wrist.presentPoses()) pts.push_back(translation(q));
  const auto points = sampledAt(motion::designTrajectory(pts, r.spec), 25);
  ASSERT_EQ(j.track.poses.size(), 25u);
  for (std::size_t k = 0; k < 25; ++k) {
    ASSERT_TRUE(j.track.poses[k]);
    // a point: no rotation, the trajectory's point as the translation (exact: 2 (p/2) = p)
    EXPECT_EQ(j.track.poses[k]->real.w, 1.0);
    EXPECT_EQ(j.track.poses[k]->real.vec().norm(), 0.0);
    EXPECT_EQ((translation(*j.track.poses[k]) - points[k]).norm(), 0.0);
  }
  const TrackDesign h = designTrack(hand, r);
  const auto poses = sampledAt(motion::designMotion(hand.presentPoses(), r.spec), 25);
  for (std::size_t k = 0; k < 25; ++k) expectSameDq(*h.track.poses[k], poses[k]);
}

TEST(DesignTrack, TimedPosesKeepTheirSpanInSecondsEitherWay) {
  const TrackSet set = armRaise();
  const PoseTrack& hand = named(set, "right hand");
  const std::vector<double> times = poseTimes(hand);
  ASSERT_GT(times.size(), 10u);
  DesignRequest r;
  r.spec = bspline(3);
  r.samples = 41;
  // kEvenInTime: t evenly over the poses' own span, both ends included, u through the time map
  const TrackDesign even = designTrack(hand, r);
  ASSERT_EQ(even.track.t.size(), 41u);
  EXPECT_EQ(even.track.t.front(), times.front());
  EXPECT_EQ(even.track.t.back(), times.back());
  const double step = (times.back() - times.front()) / 40.0;
  for (std::size_t k = 1; k < 41; ++k)  // rounding of t0 + span k/40: a few ulps of the span
    EXPECT_NEAR(even.track.t[k] - even.track.t[k - 1], step, 1e-12 * (times.back() - times.front()));
  EXPECT_GT(even.track.fps, 0.0);
  // kEvenInU: u = k/40, t = the time map's t(u), increasing from the first time to the last
  r.sampling = Sampling::kEvenInU;
  const TrackDesign byU = designTrack(hand, r);
  ASSERT_EQ(byU.track.t.size(), 41u);
  EXPECT_NEAR(byU.track.t.front(), times.front(), 1e-9);
  EXPECT_NEAR(byU.track.t.back(), times.back(), 1e-9);
  for (std::size_t k = 1; k < 41; ++k) EXPECT_GT(byU.track.t[k], byU.track.t[k - 1]);
  // the same poses with their times ignored: no t
  r.timed = false;
  EXPECT_TRUE(designTrack(hand, r).track.t.empty());
}

TEST(DesignTrack, AFitAcrossAGapLeavesTheGapEmptyInTime) {
  const TrackSet set = armRaise();
  PoseTrack hand = named(set, "right hand");
  ASSERT_EQ(hand.t.size(), hand.poses.size());
  // a 3 s hole in the middle of the recording (a lost person): later times moved on by 3 s
  const std::size_t mid = hand.poses.size() / 2;
  for (std::size_t i = mid; i < hand.t.size(); ++i) hand.t[i] += 3.0;
  DesignRequest r;
  r.spec.method = motion::Method::kFit;
  r.spec.degree = 3;
  r.spec.fit_controls = 6;
  r.spec.clamp_degree = true;
  r.samples = 200;
  const TrackDesign d = designTrack(hand, r);
  EXPECT_EQ(d.pieces.size(), 2u);
  std::size_t empty = 0;
  for (std::size_t k = 0; k < d.track.poses.size(); ++k) {
    if (d.track.poses[k]) continue;
    ++empty;
    EXPECT_TRUE(std::isnan(d.track.u[k]));
    EXPECT_GT(d.track.t[k], hand.t[mid - 1]);
    EXPECT_LT(d.track.t[k], hand.t[mid]);
  }
  EXPECT_GT(empty, 0u);
  EXPECT_NE(d.track.what.find("in 2 piece(s)"), std::string::npos) << d.track.what;
}

TEST(DesignTrack, LabelsAreMadeOnce) {
  motion::MotionSpec s;
  s.method = motion::Method::kScrew;
  EXPECT_EQ(motionLabel(s), "screw");
  s.method = motion::Method::kBezier;
  EXPECT_EQ(motionLabel(s), "bezier");
  s.method = motion::Method::kBSpline;
  s.degree = 4;
  EXPECT_EQ(motionLabel(s), "bspline-p4");
  s.method = motion::Method::kInterpolate;
  s.param = motion::Parametrization::kChord;
  EXPECT_EQ(motionLabel(s), "interpolate-p4-chord");
  s.method = motion::Method::kFit;
  s.param = motion::Parametrization::kCentripetal;
  EXPECT_EQ(motionLabel(s), "fit-p4-centripetal");
  EXPECT_EQ(motionLegend(motion::Method::kScrew, 1), "screw");
  EXPECT_EQ(motionLegend(motion::Method::kBezier, 7), "bezier");
  EXPECT_EQ(motionLegend(motion::Method::kInterpolate, 2), "interpolate p=2");
}

TEST(DesignTrack, ALoweredDegreeIsSaid) {
  const TrackSet set = readTracks(dqm::testing::paperTable("table_3_1_planar.csv"));
  DesignRequest r;
  r.spec = bspline(9);  // 8 key positions carry degree 7 at most
  const TrackDesign d = designTrack(set.tracks.front(), r);
  EXPECT_EQ(d.info.degree, 7u);
  bool said = false;
  for (const auto& n : d.notes) said = said || n.find("degree") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST(DesignTrack, BadInputIsRefusedWithItsReason) {
  PoseTrack none;
  none.name = "left knee";
  none.kind = capture::PartKind::kJoint;
  none.poses.assign(5, std::nullopt);
  DesignRequest r;
  r.spec = bspline(3);
  try {
    designTrack(none, r);
    FAIL() << "a track without poses was designed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("left knee"), std::string::npos) << e.what();
  }
  const TrackSet set = readTracks(dqm::testing::paperTable("table_3_1_planar.csv"));
  r.samples = 0;
  EXPECT_THROW(designTrack(set.tracks.front(), r), std::invalid_argument);
  r.samples = 10;
  r.spec.clamp_degree = false;  // degree 9 on 8 keys, not lowered: the engine's refusal
  r.spec.degree = 9;
  EXPECT_THROW(designTrack(set.tracks.front(), r), std::invalid_argument);
}

TEST(PoseTimes, OnlyIncreasingFiniteTimesOfThePosesPresent) {
  PoseTrack t;
  t.poses = {DualQuaternion(), std::nullopt, DualQuaternion(), DualQuaternion()};
  t.t = {0.0, 5.0, 0.1, 0.2};  // the missing pose's time is not looked at
  EXPECT_EQ(poseTimes(t), (std::vector<double>{0.0, 0.1, 0.2}));
  t.t = {0.0, 5.0, 0.3, 0.2};
  EXPECT_TRUE(poseTimes(t).empty());  // decreasing
  t.t = {0.0, 5.0, std::nan(""), 0.2};
  EXPECT_TRUE(poseTimes(t).empty());  // not finite
  t.t = {1.0, 5.0, 1.0, 1.0};
  EXPECT_TRUE(poseTimes(t).empty());  // one instant
  t.t = {0.0, 0.1};
  EXPECT_TRUE(poseTimes(t).empty());  // not one time per pose
  t.t = {0.0, 5.0, 0.1, 0.2};
  t.motion = true;
  EXPECT_TRUE(poseTimes(t).empty());  // a motion's t is its own
}

}  // namespace
}  // namespace dqm::io
