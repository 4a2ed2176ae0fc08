// OpenSim .mot/.sto of joint angles (issue 14 item 2): every file dqmotion writes read with
// OpenSim's DelimFileAdapter rules (tests/common/opensim_rules.hpp), the angles of the built-in
// recording, and inputs that lack the landmarks an angle needs (a message naming them, no file).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "common/opensim_rules.hpp"
#include "common/scratch_dir.hpp"
#include "dqm/capture/joint_angles.hpp"
#include "dqm/io/convert.hpp"
#include "dqm/io/mot.hpp"
#include "dqm/io/text.hpp"

using namespace dqm;
using namespace dqm::io;
namespace fs = std::filesystem;
namespace osim = dqm::test::opensim;

namespace {
std::string arm() { return std::string(DQM_DATA_DIR) + "/landmarks/arm_raise.jsonl"; }
fs::path dir() { return dqm::testing::scratchDir("mot_opensim"); }
std::size_t col(const osim::Table& t, const std::string& name) {
  return static_cast<std::size_t>(std::find(t.labels.begin(), t.labels.end(), name) - t.labels.begin());
}
}  // namespace

TEST(MotOpenSim, LandmarkExportIsReadByOpenSimsRules) {
  const TrackSet set = captureTracks(readTracks(arm()));
  ASSERT_TRUE(set.body_landmarks);
  for (const char* ext : {".mot", ".sto"}) {
    const fs::path out = dir() / (std::string("angles") + ext);
    writeTracks(out, set);
    const std::string text = readFile(out.string());
    const auto t = osim::readMot(text);
    ASSERT_TRUE(t.ok()) << t.error << "\n" << text.substr(0, 600);
    EXPECT_EQ(t.meta.at("inDegrees"), "yes");
    EXPECT_EQ(t.meta.at("version"), "1");
    EXPECT_EQ(t.labels.size(), static_cast<std::size_t>(capture::kJointAngleCount));
    EXPECT_EQ(t.rows.size(), set.body_landmarks->points.size());
    EXPECT_EQ(t.labels[0], "hip_flexion_r");
    // the recording raises the right arm sideways to 90 degrees: elevation ~90, plane ~0 there
    const std::size_t e = col(t, "shoulder_elevation_r"), p = col(t, "shoulder_plane_r"),
                      k = col(t, "elbow_flexion_r");
    ASSERT_LT(e, t.labels.size());
    double top = -1;
    std::size_t at = 0;
    for (std::size_t r = 0; r < t.rows.size(); ++r)
      if (!std::isnan(t.rows[r][e]) && t.rows[r][e] > top) top = t.rows[r][e], at = r;
    EXPECT_NEAR(top, 90, 12);
    EXPECT_NEAR(t.rows[at][p], 0, 20);
    EXPECT_LT(t.rows[at][k], 25);  // a straight arm
  }
}

TEST(MotOpenSim, AnInputWithoutTheLandmarksSaysWhichAndWritesNothing) {
  // a TRC of the 13 joints: no heels, no toes -> the ankle and hip-rotation angles cannot be filled
  CaptureSettings o;
  o.parts = {"all-joints"};
  const fs::path trc = dir() / "joints.trc", mot = dir() / "joints.mot";
  writeTracks(trc, captureTracks(readTracks(arm()), o));
  const TrackSet joints = readTracks(trc);
  EXPECT_FALSE(joints.body_landmarks);
  fs::remove(mot);
  try {
    writeTracks(mot, joints);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("ankle_dorsiflexion_r needs right_heel, right_foot_index"), std::string::npos) << m;
    EXPECT_NE(m.find("hip_rotation_l needs left_heel, left_foot_index"), std::string::npos) << m;
    EXPECT_EQ(m.find("knee_flexion_r"), std::string::npos) << m;  // that one the joints can fill
  }
  EXPECT_FALSE(fs::exists(mot));
  // the angles the joints can fill, picked
  ConvertOptions pick;
  pick.angles = {"knee_flexion_r", "elbow_flexion_r", "shoulder_elevation_r"};
  writeTracks(mot, joints, pick);
  const auto t = osim::readMot(readFile(mot.string()));
  ASSERT_TRUE(t.ok()) << t.error;
  EXPECT_EQ(t.labels, pick.angles);
  EXPECT_EQ(t.rows.size(), 77u);
  ConvertOptions unknown;
  unknown.angles = {"neck_twist"};
  EXPECT_THROW(writeTracks(dir() / "x.mot", joints, unknown), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir() / "x.mot"));
}

TEST(MotOpenSim, WriterLayoutAndBadInput) {
  MotTable m;
  m.labels = {"knee_flexion_r", "elbow_flexion_r"};
  m.times = {0, 0.5};
  m.rows = {{1.5, std::nullopt}, {2.0, 3.0}};
  m.note = "test";
  const std::string text = formatMot(m);
  EXPECT_EQ(text,
            "dqmotion joint angles\nversion=1\nnRows=2\nnColumns=3\ninDegrees=yes\nDataType=double\n"
            "dqmotion=test\nendheader\ntime\tknee_flexion_r\telbow_flexion_r\n0\t1.5\tNaN\n0.5\t2\t3\n");
  const auto t = osim::readMot(text);
  ASSERT_TRUE(t.ok()) << t.error;
  EXPECT_TRUE(std::isnan(t.rows[0][1]));
  MotTable bad = m;
  bad.rows[1].pop_back();
  EXPECT_THROW(formatMot(bad), std::invalid_argument);
  bad = m;
  bad.labels[0] = "knee flexion";
  EXPECT_THROW(formatMot(bad), std::invalid_argument);
  bad = m;
  bad.rows[0][0] = INFINITY;
  EXPECT_THROW(formatMot(bad), std::invalid_argument);
  bad = m;
  bad.name = "12 34";  // a header line OpenSim would take for data
  EXPECT_THROW(formatMot(bad), std::invalid_argument);
  // the rules refuse what OpenSim refuses
  EXPECT_FALSE(osim::readMot("x\nnRows=1\nendheader\ntime\ta\n0\t1\t2\n").ok());  // row length
  EXPECT_FALSE(osim::readMot("x\nnRows=2\nendheader\ntime\ta\n0\t1\n").ok());     // nRows
  EXPECT_FALSE(osim::readMot("x\n1 2 3\nendheader\ntime\ta\n0\t1\n").ok());       // data in header
  EXPECT_FALSE(osim::readMot("x\ntime\ta\n0\t1\n").ok());                         // no endheader
}
