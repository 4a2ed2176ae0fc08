// End-to-end: `dqmotion capture` on generated landmark files (issue 4, "How it is checked").
// Usage: apps_capture_test --dqmotion=PATH [gtest flags]
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "common/scratch_dir.hpp"
#include "capture/camera_frame_scenes.hpp"
#include "capture/hand_pauses.hpp"
#include "common/synthetic_landmarks.hpp"
#include "dqm/io/landmarks_jsonl.hpp"
#if __has_include("dqm/io/pose_csv.hpp")
#include "dqm/io/pose_csv.hpp"
#endif

using namespace dqm;
using namespace dqm::capture;
namespace fs = std::filesystem;

namespace {
std::string g_dqmotion;

fs::path workDir() { return dqm::testing::scratchDir("apps_capture"); }

struct CliRun {
  int rc;
  std::string out, err;
};

CliRun run(const std::string& args) {
  const fs::path out = workDir() / "stdout.txt", err = workDir() / "stderr.txt";
  const std::string cmd = "'" + g_dqmotion + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  auto slurp = [](const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

struct Csv {
  std::vector<std::string> comments;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

std::vector<std::string> splitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::stringstream s(line);
  while (std::getline(s, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

Csv readCsv(const fs::path& p) {
  Csv c;
  std::ifstream in(p);
  EXPECT_TRUE(in.good()) << p;
  std::string line;
  while (std::getline(in, line)) {
    if (line.starts_with("#")) {
      c.comments.push_back(line);
      continue;
    }
    if (c.header.empty()) {
      c.header = splitCells(line);
      continue;
    }
    c.rows.push_back(splitCells(line));
    EXPECT_EQ(c.rows.back().size(), c.header.size()) << line;
  }
  return c;
}

bool hasComment(const Csv& c, const std::string& text) {
  for (const auto& l : c.comments)
    if (l.find(text) != std::string::npos) return true;
  return false;
}

DualQuaternion dqOf(const Csv& c, const std::vector<std::string>& row) {
  std::array<double, 8> a{};
  const char* names[] = {"q1", "q2", "q3", "q4", "q0_1", "q0_2", "q0_3", "q0_4"};
  for (int i = 0; i < 8; ++i) a[i] = std::stod(row[c.col(names[i])]);
  return DualQuaternion::fromArray(a);
}

RigidTransform handTruth(double t) {
  return {test::rotationAbout(Vec3(0.2, 1.0, 0.3).normalized(), 2.0 * t),
          Vec3(80 * std::cos(t), 50 * std::sin(t), 15 * std::sin(2 * t))};
}

// 3 s of a moving right hand at 30 fps; frames 10..12 without the hand.
fs::path handFile() {
  const fs::path p = workDir() / "hand.jsonl";
  std::vector<LandmarkFrame> frames;
  for (int k = 0; k < 90; ++k) {
    test::FrameSpec s;
    s.t = k / 30.0;
    s.frame = k;
    s.body = test::standingBody();
    if (k < 10 || k > 12) s.right_hand = test::handInWorld(handTruth(s.t), Hand::kRight);
    frames.push_back(test::makeFrame(s));
  }
  io::writeLandmarksJsonl(p.string(), frames);
  return p;
}

// A body whose spine holds still and whose left thigh holds at 0 rad for 4.5 s, swings to 0.6 rad
// over 1 s and holds 4.5 s; 10 fps.
fs::path limbFile() {
  const fs::path p = workDir() / "limbs.jsonl";
  std::vector<LandmarkFrame> frames;
  for (int k = 0; k < 100; ++k) {
    const double t = k / 10.0;
    const double a = t < 4.5 ? 0.0 : t < 5.5 ? 0.6 * (t - 4.5) : 0.6;
    frames.push_back(test::thighFrame(t, k, a));
  }
  io::writeLandmarksJsonl(p.string(), frames);
  return p;
}
}  // namespace

TEST(CaptureCli, HandSpatialPosesMatchTheTruth) {
  const fs::path out = workDir() / "hand.csv";
  const CliRun r = run("capture '" + handFile().string() + "' --mode hand-spatial -o '" + out.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("87 poses"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("3 missing hand"), std::string::npos) << r.err;
  const Csv c = readCsv(out);
  EXPECT_EQ(c.header, (std::vector<std::string>{"t", "frame", "q1", "q2", "q3", "q4", "q0_1", "q0_2",
                                                "q0_3", "q0_4", "status"}));
  EXPECT_TRUE(hasComment(c, "# what: captured poses"));
  EXPECT_TRUE(hasComment(c, "spatial continuous capture, right hand"));
  EXPECT_TRUE(hasComment(c, "# frame: W (pixels"));
  EXPECT_TRUE(hasComment(c, "# image size: 640x480"));
  EXPECT_TRUE(hasComment(c, "# quality: right hand: seen in 87 of 90 frames"));
  EXPECT_TRUE(hasComment(c, "# fps: 30"));
  ASSERT_EQ(c.rows.size(), 90u);
  DualQuaternion prev;
  bool have_prev = false;
  for (const auto& row : c.rows) {
    const int frame = std::stoi(row[1]);
    EXPECT_NEAR(std::stod(row[0]), frame / 30.0, 1e-12);
    if (frame >= 10 && frame <= 12) {
      EXPECT_EQ(row[c.col("status")], "missing hand");
      EXPECT_EQ(row[c.col("q1")], "");
      continue;
    }
    EXPECT_EQ(row[c.col("status")], "ok");
    const DualQuaternion q = dqOf(c, row);
    const RigidTransform T = rigidFromDualQuat(q), truth = handTruth(frame / 30.0);
    EXPECT_LT((T.R - truth.R).norm(), 1e-9);
    EXPECT_LT((T.d - truth.d).norm(), 1e-8);
    if (have_prev) {
      EXPECT_GE(dot(q.real, prev.real), 0.0);  // sign-aligned frame to frame
    }
    prev = q;
    have_prev = true;
  }
}

TEST(CaptureCli, HandPlanarEulerColumns) {
  const fs::path out = workDir() / "planar.csv";
  const CliRun r = run("capture '" + handFile().string() + "' --mode hand-planar --columns euler -o '" +
                    out.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  const Csv c = readCsv(out);
  EXPECT_EQ(c.header, (std::vector<std::string>{"t", "frame", "rx", "ry", "rz", "x", "y", "z", "status"}));
  EXPECT_TRUE(hasComment(c, "degrees"));
  EXPECT_TRUE(hasComment(c, "# rotation order: R = Rz*Ry*Rx"));
  for (const auto& row : c.rows) {
    if (row[c.col("status")] != "ok") continue;
    EXPECT_EQ(std::stod(row[c.col("rx")]), 0.0);
    EXPECT_EQ(std::stod(row[c.col("ry")]), 0.0);
    EXPECT_EQ(std::stod(row[c.col("z")]), 0.0);
    // Planar frame: the angle of the projected wrist -> middle-knuckle line.
    const double t = std::stod(row[0]);
    const RigidTransform T = handTruth(t);
    const Vec3 u = T.R * Vec3(0, 1, 0);
    EXPECT_NEAR(std::stod(row[c.col("rz")]), std::atan2(-u.x(), u.y()) * 180 / M_PI, 1e-7);
    const Vec3 p0 = T.apply(test::canonicalRightHand()[0]);
    EXPECT_NEAR(std::stod(row[c.col("x")]), p0.x(), 1e-8);
    EXPECT_NEAR(std::stod(row[c.col("y")]), p0.y(), 1e-8);
  }
}

TEST(CaptureCli, LimbKeyPositionsOneFilePerLimb) {
  const fs::path out = workDir() / "keys.csv", all = workDir() / "all.csv";
  const CliRun r = run("capture '" + limbFile().string() +
                    "' --mode limbs --space planar --parts spine,left-thigh --key-positions -o '" +
                    out.string() + "' --poses '" + all.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  const Csv spine = readCsv(workDir() / "keys-spine.csv");
  const Csv thigh = readCsv(workDir() / "keys-left-upper-leg.csv");
  EXPECT_TRUE(hasComment(thigh, "# what: key positions"));
  // one name per part, its slug apart, and labelled key positions (issue 13 item 7)
  EXPECT_TRUE(hasComment(thigh, "# body part: left upper leg"));
  EXPECT_TRUE(hasComment(thigh, "# part: left-upper-leg"));
  EXPECT_TRUE(hasComment(thigh, "# kind: key positions"));
  ASSERT_EQ(spine.rows.size(), 1u);  // one pause, however long
  ASSERT_EQ(thigh.rows.size(), 2u);
  const double angles[] = {0.0, 0.6};
  for (int i = 0; i < 2; ++i) {
    const AxisAngle aa = axisAngle(dqOf(thigh, thigh.rows[i]).real);
    // The mean of the pause's poses; the pause may begin on the last frame of the swing (within
    // the threshold of the hold), which pulls the mean by at most (0.06 rad) / 46 poses.
    EXPECT_NEAR(aa.axis.z() >= 0 ? aa.angle : -aa.angle, angles[i], 0.002);
  }
  EXPECT_NEAR(std::stod(thigh.rows[0][0]), 4.0, 1e-9);  // taken after the 4 s hold
  const Csv poses = readCsv(workDir() / "all-left-upper-leg.csv");
  EXPECT_EQ(poses.rows.size(), 100u);
  EXPECT_TRUE(hasComment(poses, "# what: captured poses"));
}

TEST(CaptureCli, JointPointsCsv) {
  const fs::path out = workDir() / "joints.csv";
  const CliRun r = run("capture '" + limbFile().string() + "' --mode joints --parts head,left-knee --points -o '" +
                    out.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  const Csv c = readCsv(out);
  EXPECT_EQ(c.header, (std::vector<std::string>{"t", "frame", "part", "x", "y", "z", "status"}));
  ASSERT_EQ(c.rows.size(), 200u);
  EXPECT_EQ(c.rows[0][2], "head");
  EXPECT_EQ(c.rows[1][2], "left-knee");
  EXPECT_EQ(std::stod(c.rows[0][3]), 0.0);
  EXPECT_NEAR(std::stod(c.rows[0][4]), 190.0, 1e-9);  // head = nose
  EXPECT_NEAR(std::stod(c.rows[0][5]), -20.0, 1e-9);
  // The knee at 0.6 rad: hip + 110 px * Rz(0.6) * (0,-1,0).
  const Vec3 knee = Vec3(30, 0, 0) + 110 * (test::rotationAbout({0, 0, 1}, 0.6) * Vec3(0, -1, 0));
  EXPECT_NEAR(std::stod(c.rows.back()[3]), knee.x(), 1e-9);
  EXPECT_NEAR(std::stod(c.rows.back()[4]), knee.y(), 1e-9);
}

TEST(CaptureCli, JointPoseCsvPerJoint) {
  const fs::path out = workDir() / "jp.csv";
  const CliRun r = run("capture '" + limbFile().string() + "' --mode joints --parts head,left-knee -o '" +
                       out.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  const Csv head = readCsv(workDir() / "jp-head.csv");
  const Csv knee = readCsv(workDir() / "jp-left-knee.csv");
  EXPECT_EQ(head.header, (std::vector<std::string>{"t", "frame", "qx", "qy", "qz", "qw", "x", "y", "z", "status"}));
  ASSERT_EQ(knee.rows.size(), 100u);
  EXPECT_EQ(std::stod(knee.rows[0][knee.col("qw")]), 1.0);
  EXPECT_NEAR(std::stod(knee.rows[0][knee.col("x")]), 30.0, 1e-9);
  EXPECT_NEAR(std::stod(knee.rows[0][knee.col("y")]), -110.0, 1e-9);
  EXPECT_NEAR(std::stod(head.rows[0][head.col("y")]), 190.0, 1e-9);
#if __has_include("dqm/io/pose_csv.hpp")
  // The pose CSV reader of io reads what capture writes (gaps, key positions and all).
  const io::PoseTable t = io::readPoseCsv(workDir() / "jp-left-knee.csv");
  ASSERT_EQ(t.rows.size(), 100u);
  EXPECT_EQ(t.lead, io::LeadColumns::kCapture);
  ASSERT_TRUE(t.rows[99].pose);
  const Vec3 knee99 = translation(*t.rows[99].pose);
  EXPECT_NEAR(knee99.x(), std::stod(knee.rows[99][knee.col("x")]), 1e-12);
  ASSERT_NE(t.metadata.find("body part"), nullptr);
  EXPECT_EQ(*t.metadata.find("body part"), "left knee");
  ASSERT_NE(t.metadata.find("part"), nullptr);
  EXPECT_EQ(*t.metadata.find("part"), "left-knee");
  const fs::path he = workDir() / "he.csv";
  ASSERT_EQ(run("capture '" + handFile().string() + "' --mode hand-spatial --columns euler -o '" +
                he.string() + "'").rc, 0);
  const io::PoseTable h = io::readPoseCsv(he);
  EXPECT_EQ(h.rows.size(), 90u);
  EXPECT_FALSE(h.rows[11].pose);  // the frames without the hand are gaps
  ASSERT_TRUE(h.rows[20].pose);
  EXPECT_LT((rigidFromDualQuat(*h.rows[20].pose).R - handTruth(20 / 30.0).R).norm(), 1e-9);
#endif
}

TEST(CaptureCli, GestureSelectsTheRecording) {
  // 10 frames with the fingertip in the circle, 5 s countdown, 2 s of recording, 5 stop frames.
  const fs::path p = workDir() / "gesture.jsonl", out = workDir() / "gesture.csv";
  const Vec3 tip_w(60 - 320, 240 - 50, 0);
  const test::HandPoints in_circle = test::handInWorld(
      {Mat3::Identity(), tip_w - test::canonicalRightHand()[hand::kIndexTip]}, Hand::kRight);
  const test::HandPoints away = test::handInWorld({}, Hand::kRight);
  std::vector<LandmarkFrame> frames;
  for (int k = 0; k < 30 * 8 + 20; ++k) {
    test::FrameSpec s;
    s.t = k / 30.0;
    s.frame = k;
    s.body = test::standingBody();
    const bool in = k < 10 || (k >= 240 && k < 245);
    s.right_hand = in ? in_circle : away;
    frames.push_back(test::makeFrame(s));
  }
  io::writeLandmarksJsonl(p.string(), frames);
  const CliRun r = run("capture '" + p.string() + "' --mode hand-spatial --gesture -o '" + out.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  const Csv c = readCsv(out);
  // Recording from the frame at t = 9/30 + 5 s (frame 159) to frame 239; the 4 recorded stop
  // frames 240..243 are dropped.
  ASSERT_FALSE(c.rows.empty());
  EXPECT_EQ(c.rows.front()[1], "159");
  EXPECT_EQ(c.rows.back()[1], "239");
  EXPECT_EQ(c.rows.size(), 81u);
  // Without the stop gesture in the file: nothing recorded at all is exit 2.
  frames.resize(10);
  io::writeLandmarksJsonl(p.string(), frames);
  EXPECT_EQ(run("capture '" + p.string() + "' --mode hand-spatial --gesture -o '" + out.string() + "'").rc, 2);
}

TEST(CaptureCli, KeyPositionsSurviveJitterWithEverySmoothing) {
  // Issue 12: a right hand pausing 4 times for 5 s, 2 s moves, 1 px of Gaussian jitter on every
  // landmark coordinate at 30 fps: 4 key positions within 1 deg and 2 px of the truth, with
  // smoothing off, live and offline.
  const fs::path in = workDir() / "pauses.jsonl", out = workDir() / "pause-keys.csv";
  const auto seq = test::handPausesAndMoves(30, 1.0, 77);
  io::writeLandmarksJsonl(in.string(), seq.frames);
  for (const std::string smooth : {"off", "live", "offline"}) {
    const CliRun r = run("capture '" + in.string() + "' --mode hand-planar --key-positions --smooth " +
                         smooth + " -o '" + out.string() + "'");
    ASSERT_EQ(r.rc, 0) << r.err;
    EXPECT_NE(r.err.find("4 key positions"), std::string::npos) << smooth << ": " << r.err;
    const Csv c = readCsv(out);
    EXPECT_TRUE(hasComment(c, smooth == "off" ? "# smoothing: off" : "# smoothing: One Euro filter, " + smooth))
        << smooth;
    EXPECT_TRUE(hasComment(c, "# key positions: enter within angle 10 deg, distance 10 px")) << smooth;
    ASSERT_EQ(c.rows.size(), 4u) << smooth;
    std::vector<PoseSample> keys;
    for (const auto& row : c.rows) keys.push_back({std::stod(row[0]), std::stoll(row[1]), dqOf(c, row)});
    const auto score = test::scorePauses(keys, seq, Space::kPlanar);
    EXPECT_EQ(score.matched, 4u) << smooth << ": " << score.max_angle_deg << " deg, "
                                 << score.max_distance << " px";
    EXPECT_EQ(score.during_move, 0u) << smooth;
  }
  // The thresholds are options: a distance threshold of 0.05 px is below the jitter of the
  // window mean, so no pause lasts 4 s; the seed's preset (rotation only, 0.3 ~ 24 deg) still
  // finds the 4 pauses, whose rotations differ by 30-70 deg.
  CliRun r = run("capture '" + in.string() + "' --mode hand-planar --key-positions --distance-threshold 0.05 "
                 "--threshold 0 -o '" + out.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find(" 0 key positions"), std::string::npos) << r.err;
  r = run("capture '" + in.string() + "' --mode hand-planar --key-positions --seed-preset -o '" + out.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("4 key positions"), std::string::npos) << r.err;
  EXPECT_TRUE(hasComment(readCsv(out), "angle 0 deg, distance 0 px, pose distance 0.3 (R 10000 px)"));
}

TEST(CaptureCli, SmoothingAndThresholdOptions) {
  const std::string hand = handFile().string();
  const fs::path out = workDir() / "s.csv";
  CliRun r = run("capture --help");
  ASSERT_EQ(r.rc, 0);
  for (const char* want : {"--angle-threshold", "(default 10; 0 = not used)", "--distance-threshold",
                           "--hysteresis", "(default 1.5)", "--smooth ", "live", "offline",
                           "--smooth-mincutoff", "(default 1)", "--smooth-beta", "(default 0.02"})
    EXPECT_NE(r.out.find(want), std::string::npos) << want;
  // Smoothed continuous poses: as many rows, each pose unit.
  r = run("capture '" + hand + "' --mode hand-spatial --smooth live --smooth-mincutoff 2 --smooth-beta 0.1 -o '" +
          out.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  const Csv c = readCsv(out);
  EXPECT_EQ(c.rows.size(), 90u);
  EXPECT_TRUE(hasComment(c, "# smoothing: One Euro filter, live (mincutoff 2 Hz, beta 0.1 Hz per px/s, dcutoff 1 Hz)"));
  // Bad values: exit 1 for an unknown choice, 2 for a bad number, naming the option.
  EXPECT_EQ(run("capture '" + hand + "' --mode hand-spatial --smooth sometimes -o '" + out.string() + "'").rc, 1);
  r = run("capture '" + hand + "' --mode hand-spatial --smooth live --smooth-mincutoff 0 -o '" + out.string() + "'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("mincutoff"), std::string::npos) << r.err;
  r = run("capture '" + hand + "' --mode hand-spatial --key-positions --angle-threshold -3 -o '" + out.string() + "'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("angle"), std::string::npos) << r.err;
  r = run("capture '" + hand + "' --mode hand-spatial --key-positions --hysteresis 0.5 -o '" + out.string() + "'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("hysteresis"), std::string::npos) << r.err;
}

TEST(CaptureCli, BadInputAndUsageExitCodes) {
  const fs::path out = workDir() / "x.csv";
  CliRun r = run("capture /nonexistent.jsonl --mode joints -o '" + out.string() + "'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("no such file"), std::string::npos) << r.err;  // checked as every command checks it

  const fs::path bad = workDir() / "bad.jsonl";
  {
    std::ofstream o(bad);
    o << io::formatLandmarkLine(LandmarkFrame{0, 0, 640, 480, {}, {}, {}}) << "\n";
    o << "{\"t\": 1, \"frame\": 1, \"width\": 640, \"height\": 480, \"pose\": [[0,0,0,1]], "
         "\"left_hand\": null, \"right_hand\": null}\n";
  }
  r = run("capture '" + bad.string() + "' --mode joints -o '" + out.string() + "'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("bad.jsonl:2: field 'pose'"), std::string::npos) << r.err;

  const std::string hand = handFile().string();
  EXPECT_EQ(run("capture '" + hand + "' --mode feet -o '" + out.string() + "'").rc, 1);
  EXPECT_EQ(run("capture '" + hand + "' --mode joints --parts spine -o '" + out.string() + "'").rc, 1);
  r = run("capture '" + hand + "' --mode joints --parts left-elbow,nose -o '" + out.string() + "'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("nose"), std::string::npos) << r.err;
  r = run("capture '" + hand + "' --mode hand-spatial --key-positions --hold -1 -o '" + out.string() + "'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("hold"), std::string::npos) << r.err;
}

// ---- the metric camera frame C (issue 12 items 2, 3, 8)

namespace {
/// 60 frames of a right hand at 0.5 m seen by a 60 deg camera: image landmarks and MediaPipe-style
/// world landmarks (metres, x right, y down, z away), as the tracker writes them.
fs::path metricHandFile(const capture::CameraIntrinsics& k) {
  const fs::path p = workDir() / "metric_hand.jsonl";
  std::vector<LandmarkFrame> frames;
  std::mt19937_64 rng(7);
  for (int n = 0; n < 60; ++n) {
    const double t = n / 30.0;
    const RigidTransform T{Eigen::AngleAxisd(0.3 * t, Vec3::UnitY()).toRotationMatrix(),
                           Vec3(0.05 * t, 0.02, -0.5 + 0.05 * t)};
    const LandmarkFrame f = test::metricHandFrame(k, T, t, n, 0.0, rng);
    frames.push_back(f);
  }
  io::writeLandmarksJsonl(p.string(), frames);
  return p;
}
}  // namespace

TEST(CaptureCli, SpatialCaptureIsInTheMetricCameraFrameByDefault) {
  const capture::CameraIntrinsics k = capture::intrinsicsFromFov(640, 480, 60);
  const std::string in = metricHandFile(k).string();
  const fs::path out = workDir() / "metric.csv";
  CliRun r = run("capture '" + in + "' --mode hand-spatial -o '" + out.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("frame: camera (C, metres)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("fov 60 deg (default)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("depth noise"), std::string::npos) << r.err;
  Csv c = readCsv(out);
  EXPECT_TRUE(hasComment(c, "# frame: C (metres"));
  EXPECT_TRUE(hasComment(c, "# units: m"));
  EXPECT_TRUE(hasComment(c, "# camera: fov 60 deg (default)"));
  EXPECT_TRUE(hasComment(c, "# quality: frames: 60 read, 60 recorded, 60 tracked"));
  ASSERT_EQ(c.rows.size(), 60u);
  // The hand frame's origin (P9) in C: about 0.5 m in front of the camera, z < 0, moving 5 cm/s.
  for (const auto& row : c.rows) {
    std::array<double, 8> q{};
    for (std::size_t j = 0; j < 8; ++j) q[j] = std::stod(row[2 + j]);
    const Vec3 d = translation(DualQuaternion::fromArray(q));
    EXPECT_LT(d.z(), -0.3);  // centroid z from -0.5 to -0.4 m; P9 lies within 0.1 m of it
    EXPECT_GT(d.z(), -0.7);
  }
  // --fov changes the depth by the ratio of the focal lengths; --frame pixels is frame W.
  r = run("capture '" + in + "' --mode hand-spatial --fov 70 -o '" + out.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(hasComment(readCsv(out), "# camera: fov 70 deg:"));
  r = run("capture '" + in + "' --mode hand-spatial --frame pixels -o '" + out.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  c = readCsv(out);
  EXPECT_TRUE(hasComment(c, "# frame: W (pixels"));
  EXPECT_TRUE(hasComment(c, "# units: px"));
  // Planar capture is in pixels; --frame camera with it, or with landmarks that have no world
  // landmarks, is one clear error (exit 2).
  r = run("capture '" + in + "' --mode hand-planar -o '" + out.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(hasComment(readCsv(out), "# units: px"));
  r = run("capture '" + in + "' --mode hand-planar --frame camera -o '" + out.string() + "'");
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("spatial"), std::string::npos) << r.err;
  r = run("capture '" + handFile().string() + "' --mode hand-spatial --frame camera -o '" + out.string() + "'");
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("no world landmarks"), std::string::npos) << r.err;
  // Without world landmarks the default falls back to pixels and says so.
  r = run("capture '" + handFile().string() + "' --mode hand-spatial -o '" + out.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("NOTE: no world landmarks"), std::string::npos) << r.err;
  // A malformed calibration file: exit 2, naming it.
  const fs::path bad = workDir() / "bad_calibration.yaml";
  std::ofstream(bad) << "%YAML:1.0\ncamera_matrix: [1, 2\n";
  r = run("capture '" + in + "' --mode hand-spatial --calibration '" + bad.string() + "' -o '" + out.string() + "'");
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("bad_calibration.yaml"), std::string::npos) << r.err;
}

TEST(CaptureCli, CameraFrameTracksKeepTheirUnitsThroughEveryFormat) {
  const capture::CameraIntrinsics k = capture::intrinsicsFromFov(640, 480, 60);
  const std::string in = metricHandFile(k).string();
  const fs::path dir = workDir() / "metric_export";
  fs::create_directories(dir);
  // Session JSON: the capture says frame camera, units m, and its camera; it reads back as such.
  CliRun r = run("export '" + in + "' --parts right-hand -o '" + (dir / "s.json").string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  std::ifstream js(dir / "s.json");
  const std::string session((std::istreambuf_iterator<char>(js)), std::istreambuf_iterator<char>());
  EXPECT_NE(session.find("\"frame\": \"camera\""), std::string::npos);
  EXPECT_NE(session.find("\"units\": \"m\""), std::string::npos);
  r = run("export '" + (dir / "s.json").string() + "' -o '" + (dir / "from_session.csv").string() + "' --parts 'right hand'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(hasComment(readCsv(dir / "from_session.csv"), "# units: m"));
  // TRC: millimetres from metres (no invented px_per_m), the note says frame C; read back in m.
  r = run("export '" + in + "' --parts right-hand -o '" + (dir / "h.trc").string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  std::ifstream trc(dir / "h.trc");
  std::string line1;
  std::getline(trc, line1);
  EXPECT_NE(line1.find("px_per_m=1 "), std::string::npos) << line1;
  EXPECT_NE(line1.find("frame=C"), std::string::npos) << line1;
  r = run("export '" + (dir / "h.trc").string() + "' -o '" + (dir / "from_trc.csv").string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  const Csv back = readCsv(dir / "from_trc.csv");
  EXPECT_TRUE(hasComment(back, "# units: m"));
  ASSERT_FALSE(back.rows.empty());
  const double z = std::stod(back.rows.front()[back.col("q0_3")]);  // ~ z/2 for identity rotation
  EXPECT_LT(2 * z, -0.4);
  EXPECT_GT(2 * z, -0.7);
  // The seed app's .txt holds pixels: refused with the reason (exit 2).
  r = run("export '" + in + "' --parts right-hand -o '" + (dir / "h.txt").string() + "'");
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("--frame pixels"), std::string::npos) << r.err;
  // (In W a spatial hand needs the body's wrist for its depth, which this file lacks; planar
  // capture is in W's pixels and makes a seed .txt.)
  r = run("export '" + in + "' --parts right-hand --space planar -o '" + (dir / "h.txt").string() + "'");
  EXPECT_EQ(r.rc, 0) << r.err;
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.starts_with("--dqmotion=")) g_dqmotion = a.substr(11);
  }
  if (g_dqmotion.empty() || !fs::exists(g_dqmotion)) {
    std::fprintf(stderr, "usage: apps_capture_test --dqmotion=PATH_TO_DQMOTION\n");
    return 2;
  }
  const int rc = RUN_ALL_TESTS();
  std::error_code ec;
  fs::remove_all(workDir(), ec);
  return rc;
}

// One person, never two (issue 12 item 6): a standing body, and from frame 60 another person 250 px
// to the right, 0.8 times as large (the tracker switched to them); then the first person again at
// frame 80. 10 fps, 100 frames.
namespace {
fs::path twoPeopleFile() {
  const fs::path p = workDir() / "two_people.jsonl";
  std::vector<LandmarkFrame> frames;
  for (int k = 0; k < 100; ++k) {
    test::BodyPoints b = test::standingBody();
    if (k >= 60 && k < 80)
      for (auto& v : b) v = Vec3(0.8 * v.x() + 250, 0.8 * v.y(), 0.8 * v.z());
    test::FrameSpec s;
    s.t = k / 10.0;
    s.frame = k;
    s.body = b;
    frames.push_back(test::makeFrame(s));
  }
  io::writeLandmarksJsonl(p.string(), frames);
  return p;
}
}  // namespace

TEST(CaptureCli, ATrackerThatSwitchesPeopleIsSplitAndOnlyOneSegmentIsRecorded) {
  const fs::path in = twoPeopleFile(), out = workDir() / "split.csv";
  CliRun r = run("capture '" + in.string() + "' --mode limbs --parts spine -o '" + out.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("WARNING: the tracker switched people 2 time(s): frame 60 (body moved"), std::string::npos) << r.err;
  Csv c = readCsv(out);
  EXPECT_TRUE(hasComment(c, "# identity splits: 2; frame 60 t 6 s (body moved")) << c.comments.front();
  EXPECT_TRUE(hasComment(c, "# segment: 1 of 3 (longest): frames 0 to 59, 60 of 100 frames"));
  ASSERT_EQ(c.rows.size(), 60u);  // the first person only: nothing of the second is joined to it
  EXPECT_EQ(c.rows.back()[c.col("frame")], "59");
  // Another segment on request; all of them joined only when asked, and said so.
  r = run("capture '" + in.string() + "' --mode limbs --parts spine --segment 2 -o '" + out.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  c = readCsv(out);
  ASSERT_EQ(c.rows.size(), 20u);
  EXPECT_EQ(c.rows.front()[c.col("frame")], "60");
  r = run("capture '" + in.string() + "' --mode limbs --parts spine --segment all -o '" + out.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  c = readCsv(out);
  EXPECT_EQ(c.rows.size(), 100u);
  EXPECT_TRUE(hasComment(c, "# segment: all 3 (--segment all: they are joined"));
  // One person throughout: no split, the whole recording.
  r = run("capture '" + limbFile().string() + "' --mode limbs --parts spine -o '" + out.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.err.find("WARNING"), std::string::npos) << r.err;
  c = readCsv(out);
  EXPECT_TRUE(hasComment(c, "# identity splits: 0"));
  EXPECT_TRUE(hasComment(c, "# segment: 1 of 1 (one person throughout)"));
  EXPECT_EQ(c.rows.size(), 100u);
  // Bad choices: a segment that does not exist is bad input, a word that is no choice a usage error.
  EXPECT_EQ(run("capture '" + in.string() + "' --mode limbs --parts spine --segment 4 -o '" + out.string() + "'").rc, 2);
  EXPECT_EQ(run("capture '" + in.string() + "' --mode limbs --parts spine --segment middle -o '" + out.string() + "'").rc, 1);
}

// --quiet (issue 16 item 4): the summary and notes go, the warning stays, word for word.
TEST(CaptureCli, QuietKeepsTheWarningThatTheTrackerSwitchedPeople) {
  const fs::path in = twoPeopleFile(), out = workDir() / "split-quiet.csv";
  const CliRun loud = run("capture '" + in.string() + "' --mode limbs --parts spine -o '" + out.string() + "'");
  const CliRun quiet = run("capture '" + in.string() + "' --mode limbs --parts spine -o '" + out.string() + "' --quiet");
  ASSERT_EQ(loud.rc, 0) << loud.err;
  ASSERT_EQ(quiet.rc, 0) << quiet.err;
  EXPECT_NE(loud.err.find("dqmotion capture: "), std::string::npos) << loud.err;  // the summary
  EXPECT_EQ(quiet.err.find("dqmotion capture: "), std::string::npos) << quiet.err;
  EXPECT_NE(quiet.err.find("  WARNING: the tracker switched people 2 time(s): frame 60 (body moved"), std::string::npos)
      << quiet.err;
  std::istringstream lines(quiet.err);
  for (std::string l; std::getline(lines, l);) {  // warnings only, each as the default says it
    EXPECT_EQ(l.rfind("  WARNING: ", 0), 0u) << l;
    EXPECT_NE(loud.err.find("\n" + l + "\n"), std::string::npos) << l << "\n" << loud.err;
  }
  EXPECT_EQ(quiet.out, loud.out);  // the files written, on stdout either way
}
