// Every TRC dqmotion writes, read with OpenSim's own rules (tests/common/opensim_rules.hpp, from
// opensim-core's TRCFileAdapter::extendRead and FileAdapter::tokenize): missing markers as NaN,
// the 33 body landmarks under MediaPipe's names from landmark files, joints in snake_case, no limb
// markers, metres in OpenSim's axes with the rotation stated (issue 14 item 1).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "common/opensim_rules.hpp"
#include "common/scratch_dir.hpp"
#include "dqm/capture/landmarks.hpp"
#include "dqm/geometry/dual_quaternion.hpp"
#include "dqm/io/convert.hpp"
#include "dqm/io/text.hpp"
#include "dqm/io/trc.hpp"

using namespace dqm;
using namespace dqm::io;
namespace fs = std::filesystem;
namespace osim = dqm::test::opensim;

namespace {

std::string arm() { return std::string(DQM_DATA_DIR) + "/landmarks/arm_raise.jsonl"; }

fs::path dir() { return dqm::testing::scratchDir("trc_opensim"); }

}  // namespace

TEST(TrcOpenSim, TheRulesRefuseTrailingEmptyCellsAndAcceptNaN) {
  // the regression of issue 14: a row ending in a missing marker written as empty cells is one
  // token short in OpenSim's tokenizer (RowLengthMismatch); NaN cells are read (as NaN)
  const std::string head =
      "PathFileType\t4\t(X/Y/Z)\tx.trc\n"
      "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n"
      "30\t30\t1\t2\tm\t30\t1\t1\n"
      "Frame#\tTime\ta\t\t\tb\t\t\n"
      "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n"
      "\n";
  EXPECT_EQ(osim::tokenize("1\t0\t1\t2\t3\t\t\t", "\t\r").size(), 7u);  // 8 fields, 7 tokens
  const auto bad = osim::readTrc(head + "1\t0\t1\t2\t3\t\t\t\n");
  EXPECT_NE(bad.error.find("RowLengthMismatch"), std::string::npos) << bad.error;
  const auto good = osim::readTrc(head + "1\t0\t1\t2\t3\tNaN\tNaN\tNaN\n");
  ASSERT_TRUE(good.ok()) << good.error;
  EXPECT_TRUE(std::isnan(good.rows[0][3]));
}

TEST(TrcOpenSim, MissingMarkersAtTheRowEndAreRead) {
  TrcTrajectories d;
  d.markers = {"right_wrist", "left_wrist"};
  for (int f = 0; f < 50; ++f) {
    d.times.push_back(f / 30.0);
    d.positions.push_back({Vec3(0.1 * f, 1, -2), f % 3 ? std::nullopt : std::optional<Vec3>(Vec3(0, 1, -2))});
  }
  for (TrcAxes a : {TrcAxes::kW, TrcAxes::kOpenSim}) {
    TrcWriteOptions o;
    o.units = TrcUnits::kMetres;
    o.metric = true;
    o.axes = a;
    const std::string text = formatTrc(d, o);
    const auto t = osim::readTrc(text);
    ASSERT_TRUE(t.ok()) << t.error;
    EXPECT_EQ(t.rows.size(), 50u);
    EXPECT_EQ(t.labels, d.markers);
    EXPECT_EQ(t.meta.at("Units"), "m");
    EXPECT_TRUE(std::isnan(t.rows[1][3]));
    EXPECT_FALSE(std::isnan(t.rows[0][3]));
    // and dqmotion's reader reads them back: NaN = missing
    const TrcFile back = parseTrc(text, "x.trc");
    ASSERT_EQ(back.data.positions.size(), 50u);
    EXPECT_FALSE(back.data.positions[1][1].has_value());
    ASSERT_TRUE(back.data.positions[3][1].has_value());
    EXPECT_LE((*back.data.positions[3][1] - Vec3(0, 1, -2)).norm(), 1e-12);
    EXPECT_LE((*back.data.positions[7][0] - Vec3(0.7, 1, -2)).norm(), 1e-12);
  }
}

TEST(TrcOpenSim, LandmarkExportHoldsThe33LandmarksInMetresInOpenSimAxes) {
  const TrackSet set = captureTracks(readTracks(arm()));
  ASSERT_TRUE(set.body_landmarks.has_value());
  ASSERT_EQ(set.frame, capture::PoseFrame::kCamera);
  const fs::path out = dir() / "landmarks.trc";
  writeTracks(out, set);  // the defaults: metres, OpenSim axes
  const std::string text = readFile(out.string());
  const auto t = osim::readTrc(text);
  ASSERT_TRUE(t.ok()) << t.error;
  ASSERT_EQ(t.labels.size(), 33u);
  for (int i = 0; i < 33; ++i) EXPECT_EQ(t.labels[static_cast<std::size_t>(i)], capture::pose::name(i));
  EXPECT_EQ(t.labels[29], "left_heel");
  EXPECT_EQ(t.labels[32], "right_foot_index");
  EXPECT_EQ(t.rows.size(), set.body_landmarks->points.size());
  EXPECT_EQ(t.meta.at("Units"), "m");
  EXPECT_NE(text.find("rotation_from_frame=0,0,1/0,1,0/-1,0,0"), std::string::npos);
  EXPECT_NE(text.find("frame=C"), std::string::npos);
  // OpenSim's Y is C's y and its X is C's z: the subject (z < 0 in C) is at X < 0
  std::size_t placed = 0;
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    const auto& p = set.body_landmarks->points[k][capture::pose::kNose];
    if (!p) {
      EXPECT_TRUE(std::isnan(t.rows[k][0]));
      continue;
    }
    ++placed;
    EXPECT_NEAR(t.rows[k][0], p->z(), 1e-12);
    EXPECT_NEAR(t.rows[k][1], p->y(), 1e-12);
    EXPECT_NEAR(t.rows[k][2], -p->x(), 1e-12);
    EXPECT_LT(t.rows[k][0], 0.0);
  }
  EXPECT_GT(placed, 0u);
  // dqmotion reads it back as 33 marker tracks in C
  const TrackSet back = readTracks(out);
  ASSERT_EQ(back.tracks.size(), 33u);
  EXPECT_EQ(back.tracks[0].name, "nose");
  EXPECT_EQ(back.frame, capture::PoseFrame::kCamera);
}

TEST(TrcOpenSim, JointExportIsSnakeCaseWithoutLimbMarkers) {
  CaptureSettings o;
  o.parts = {"all-joints", "all-limbs"};
  const TrackSet set = captureTracks(readTracks(arm()), o);
  EXPECT_FALSE(set.body_landmarks.has_value());
  const fs::path out = dir() / "joints.trc";
  for (TrcUnits u : {TrcUnits::kMetres, TrcUnits::kMillimetres}) {
    ConvertOptions w;
    w.units = u;
    writeTracks(out, set, w);
    const auto t = osim::readTrc(readFile(out.string()));
    ASSERT_TRUE(t.ok()) << t.error;
    ASSERT_EQ(t.labels.size(), 13u);  // 13 joints; the 9 limbs are not markers
    EXPECT_EQ(t.labels[0], "head");
    EXPECT_NE(std::find(t.labels.begin(), t.labels.end(), "right_knee"), t.labels.end());
    for (const auto& l : t.labels) EXPECT_EQ(l.find('-'), std::string::npos) << l;
    EXPECT_EQ(t.rows.size(), 77u);
  }
  // pixels, when asked (frame W)
  CaptureSettings px = o;
  px.camera.frame = "pixels";
  const TrackSet w = captureTracks(readTracks(arm()), px);
  ConvertOptions wo;
  wo.units = TrcUnits::kPixels;
  wo.axes = TrcAxes::kW;
  writeTracks(out, w, wo);
  const auto t = osim::readTrc(readFile(out.string()));
  ASSERT_TRUE(t.ok()) << t.error;
  EXPECT_EQ(t.meta.at("Units"), "px");
  EXPECT_EQ(t.rows.size(), 77u);
  // limbs only: no markers, said so
  CaptureSettings limbs;
  limbs.parts = {"all-limbs"};
  EXPECT_THROW(writeTracks(out, captureTracks(readTracks(arm()), limbs)), std::invalid_argument);
}
