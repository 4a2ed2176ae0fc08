// Tests for the conversion layer behind `dqmotion export` (io/convert.hpp): every reader into the
// track model and every writer out of it, chained through all formats and back, part selection,
// the built-in landmark recording, and errors for tracks a format cannot hold.
#include <gtest/gtest.h>

#include <algorithm>

#include <filesystem>
#include <fstream>
#include <random>
#include <tuple>

#include "common/paper_tables.hpp"
#include "common/random_poses.hpp"
#include "common/synthetic_landmarks.hpp"
#include "dqm/io/convert.hpp"
#include "dqm/io/error.hpp"
#include "dqm/io/landmarks_jsonl.hpp"

using namespace dqm;
using namespace dqm::io;
namespace fs = std::filesystem;

namespace {

fs::path tmpDir() {
  const fs::path d = fs::path(DQM_BINARY_DIR) / "io_export_test";
  fs::create_directories(d);
  return d;
}

std::string table(const std::string& name) { return dqm::testing::paperTable(name); }

void expectSameTrackPoses(const PoseTrack& a, const PoseTrack& b, double rtol, double dtol) {
  ASSERT_EQ(a.poses.size(), b.poses.size()) << a.name << " vs " << b.name;
  for (std::size_t i = 0; i < a.poses.size(); ++i) {
    ASSERT_EQ(a.poses[i].has_value(), b.poses[i].has_value()) << a.name << " " << i;
    if (!a.poses[i]) continue;
    const RigidTransform A = rigidFromDualQuat(*a.poses[i]), B = rigidFromDualQuat(*b.poses[i]);
    EXPECT_LE((A.R - B.R).cwiseAbs().maxCoeff(), rtol) << a.name << " " << i;
    EXPECT_LE((A.d - B.d).norm(), dtol) << a.name << " " << i;
  }
}

/// A joint set of three tracks with a gap, in W px.
TrackSet jointSet() {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-200, 200);
  TrackSet s;
  for (const char* n : {"right wrist", "left knee", "head"}) {
    PoseTrack t;
    t.name = n;
    t.kind = capture::PartKind::kJoint;
    t.space = capture::Space::kSpatial;
    t.fps = 30;
    for (int k = 0; k < 12; ++k) {
      t.t.push_back(k / 30.0);
      t.frame.push_back(k);
      if (k == 5 && std::string(n) == "head")
        t.poses.emplace_back(std::nullopt);
      else
        t.poses.emplace_back(dualQuatFromRotationTranslation(Quaternion::identity(), Vec3(u(rng), u(rng), u(rng))));
    }
    s.tracks.push_back(t);
  }
  return s;
}

}  // namespace

TEST(Export, PaperTablesReadIntoW) {
  const TrackSet s = readTracks(table("table_3_1_planar.csv"));
  ASSERT_EQ(s.tracks.size(), 1u);
  const PoseTrack& t = s.tracks[0];
  EXPECT_TRUE(t.key_positions);
  EXPECT_EQ(t.space, capture::Space::kPlanar);
  EXPECT_EQ(t.name, "table_3_1_planar");
  // Table 3.1's d is in normalised image units; in W it lies inside the 640x480 image
  for (const auto& q : t.presentPoses()) {
    const Vec3 d = translation(q);
    EXPECT_LE(std::abs(d.x()), 320.0);
    EXPECT_LE(std::abs(d.y()), 240.0);
    EXPECT_EQ(d.z(), 0.0);
  }
  EXPECT_FALSE(s.notes.empty());
  for (const char* n : {"table_3_2_spatial.csv", "table_4_1_femur.csv", "table_4_2_spine.csv"}) {
    const TrackSet x = readTracks(table(n));
    ASSERT_EQ(x.tracks.size(), 1u) << n;
    EXPECT_GE(x.tracks[0].present(), 5u) << n;
  }
}

TEST(Export, JointsThroughEveryFormatAndBack) {
  const TrackSet s = jointSet();
  const fs::path d = tmpDir();
  // TRC (units mm at 1000 px/m, then m at 250 px/m, OpenSim axes)
  for (auto [units, scale, axes] : {std::tuple{TrcUnits::kMillimetres, 1000.0, TrcAxes::kW},
                                    std::tuple{TrcUnits::kMetres, 250.0, TrcAxes::kOpenSim}}) {
    ConvertOptions o;
    o.units = units;
    o.px_per_m = scale;
    o.axes = axes;
    writeTracks(d / "j.trc", s, o);
    const TrackSet b = readTracks(d / "j.trc");
    ASSERT_EQ(b.tracks.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
      std::string snake = fileSlug(s.tracks[i].name);  // markers are snake_case (issue 14)
      std::replace(snake.begin(), snake.end(), '-', '_');
      EXPECT_EQ(b.tracks[i].name, snake);
      expectSameTrackPoses(s.tracks[i], b.tracks[i], 0.0, 1e-9);
    }
    EXPECT_EQ(b.tracks[0].t, s.tracks[0].t);
  }
  // session JSON: exact, gaps kept
  writeTracks(d / "j.json", s);
  const TrackSet j = readTracks(d / "j.json");
  ASSERT_EQ(j.tracks.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) expectSameTrackPoses(s.tracks[i], j.tracks[i], 0.0, 0.0);
  EXPECT_EQ(j.tracks[2].frame, s.tracks[2].frame);
  // seed .txt: gaps cannot be written (the app had none): take the gap-free tracks
  TrackSet noGap = s;
  selectParts(noGap, {"right-wrist", "left knee"});
  ASSERT_EQ(noGap.tracks.size(), 2u);
  writeTracks(d / "j.txt", noGap);
  const TrackSet t = readTracks(d / "j.txt");
  ASSERT_EQ(t.tracks.size(), 2u);
  EXPECT_EQ(t.tracks[0].partSlug(), "right-wrist");
  for (std::size_t i = 0; i < 2; ++i) expectSameTrackPoses(noGap.tracks[i], t.tracks[i], 0.0, 1e-9);
  // CSV: one file per track
  const auto files = writeTracks(d / "j.csv", s, {});
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[0].filename(), "j-right-wrist.csv");
  for (std::size_t i = 0; i < 3; ++i) {
    const TrackSet c = readTracks(files[i]);
    ASSERT_EQ(c.tracks.size(), 1u);
    expectSameTrackPoses(s.tracks[i], c.tracks[0], 0.0, 0.0);
  }
}

TEST(Export, HandPosesThroughCsvColumnSets) {
  std::mt19937_64 rng(8);
  TrackSet s;
  PoseTrack t;
  t.name = "right hand";
  t.kind = capture::PartKind::kHand;
  for (int k = 0; k < 20; ++k) {
    t.t.push_back(k * 0.1);
    t.frame.push_back(k);
    t.poses.emplace_back(test::randomPose(rng, 300.0));
  }
  s.tracks.push_back(t);
  const fs::path d = tmpDir();
  for (const char* cols : {"dq", "quat", "euler", "matrix"}) {
    ConvertOptions o;
    o.columns = cols;
    writeTracks(d / "h.csv", s, o);
    const TrackSet b = readTracks(d / "h.csv");
    ASSERT_EQ(b.tracks.size(), 1u) << cols;
    // quat/euler/matrix go through (R, d) and back: a few ulps of rotation, |d| <= ~500 px
    expectSameTrackPoses(t, b.tracks[0], 1e-12, 1e-9);
  }
  // and through the seed's spatial hand format
  writeTracks(d / "h.txt", s);
  expectSameTrackPoses(t, readTracks(d / "h.txt").tracks[0], 1e-12, 1e-9);
}

TEST(Export, BuiltInLandmarkRecordingCaptures) {
  const std::string path = std::string(DQM_DATA_DIR) + "/landmarks/arm_raise.jsonl";
  CaptureSettings o;
  o.parts = {"right-upper-arm", "right-wrist", "right-hand"};
  const TrackSet read = readTracks(path);  // the frames, not captured: readers only read
  EXPECT_TRUE(read.tracks.empty());
  EXPECT_EQ(read.landmark_frames.size(), 77u);
  const TrackSet s = captureTracks(read, o);
  EXPECT_TRUE(s.landmark_frames.empty());
  const PoseTrack* arm = nullptr;
  const PoseTrack* armKeys = nullptr;
  for (const auto& t : s.tracks) {
    if (t.name == "right upper arm") arm = &t;
    if (t.name == "right upper arm key positions") armKeys = &t;
  }
  ASSERT_NE(arm, nullptr);
  EXPECT_EQ(arm->present(), 77u);
  ASSERT_NE(armKeys, nullptr);
  // three held postures: hanging, 45 and 90 degrees sideways -> three key positions whose limb
  // directions are those (1 px noise, ~100 px limb: within a degree or so)
  ASSERT_EQ(armKeys->present(), 3u);
  const double want[] = {0, 45, 90};
  for (std::size_t i = 0; i < 3; ++i) {
    const Vec3 v = rotate(armKeys->poses[i]->real, Vec3(0, -1, 0));
    const double ang = std::atan2(-v.x(), -v.y()) * 180 / 3.14159265358979323846;
    EXPECT_NEAR(ang, want[i], 2.0) << i;
  }
  EXPECT_THROW(
      [&] {
        CaptureSettings bad;
        bad.parts = {"right-tail"};
        captureTracks(readTracks(path), bad);
      }(),
      std::invalid_argument);
}

TEST(Export, SelectParts) {
  TrackSet s = jointSet();
  selectParts(s, {"HEAD", "right_wrist"});
  ASSERT_EQ(s.tracks.size(), 2u);
  EXPECT_EQ(s.tracks[0].name, "head");  // in the order asked for
  TrackSet all = jointSet();
  selectParts(all, {"all-joints"});
  EXPECT_EQ(all.tracks.size(), 3u);
  TrackSet none = jointSet();
  EXPECT_THROW(selectParts(none, {"spine"}), std::invalid_argument);
}

TEST(Export, FormatsRefuseWhatTheyCannotHold) {
  const fs::path d = tmpDir();
  // a TRC row is one frame of every marker: of tracks of different lengths it takes those of the
  // most common length and says which it left out (issue 13 item 5: sessions convert)
  TrackSet s = jointSet();
  s.tracks[1].poses.pop_back();
  const auto leftTrc = leftOutBy(d / "x.trc", s);
  ASSERT_EQ(leftTrc.size(), 1u);
  EXPECT_NE(leftTrc[0].find("'" + s.tracks[1].name + "'"), std::string::npos) << leftTrc[0];
  writeTracks(d / "x.trc", s);
  EXPECT_EQ(readTracks(d / "x.trc").tracks.size(), 2u);
  TrackSet mixed = jointSet();
  mixed.tracks[0].kind = capture::PartKind::kLimb;
  EXPECT_THROW(writeTracks(d / "x.txt", mixed), std::invalid_argument);  // mixed kinds
  // the seed file holds one hand: the first, the others said
  TrackSet hands = jointSet();
  for (auto& t : hands.tracks) t.kind = capture::PartKind::kHand;
  EXPECT_EQ(leftOutBy(d / "x.txt", hands).size(), 2u);
  writeTracks(d / "x.txt", hands);
  EXPECT_EQ(readTracks(d / "x.txt").tracks.size(), 1u);
  EXPECT_THROW(writeTracks(d / "x.xlsx", jointSet()), std::invalid_argument);
  EXPECT_THROW(writeTracks(d / "x.csv", TrackSet{}), std::invalid_argument);
  // unknown input content
  std::ofstream(d / "junk.dat") << "hello\n";
  EXPECT_THROW(readTracks(d / "junk.dat"), ParseError);
  // media need tracking first
  const std::string avi = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";
  if (fs::exists(avi)) {
    EXPECT_THROW(readTracks(avi), std::invalid_argument);
  }
}

TEST(Export, MalformedInputsKeepTheirReadersErrors) {
  const fs::path d = tmpDir();
  std::ofstream(d / "bad.txt") << "joint motion\nhead\n0,0,0,1 0.5,zz,0\n";
  try {
    readTracks(d / "bad.txt");
    FAIL() << "no error";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), 3u);
    EXPECT_EQ(e.field(), "dy");
  }
  std::ofstream(d / "bad.trc") << "PathFileType\t4\t(X/Y/Z)\tx.trc\nDataRate\n";
  EXPECT_THROW(readTracks(d / "bad.trc"), ParseError);
}
