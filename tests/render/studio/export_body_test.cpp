// The studio's body exports (issue 14 item 6): `export-body OUT` writes BVH, OpenSim .mot/.sto and
// the 33-landmark TRC from the landmark frames of a recording made in the studio, or of the
// landmark file it has open, byte for byte as `dqmotion export LANDMARKS -o OUT` writes them (the
// same io functions and options: the studio's frame settings are the CLI's --frame / --fov);
// input that cannot fill a format is refused naming what is missing, and nothing is written.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/scratch_dir.hpp"
#include "controller.hpp"
#include "dqm/capture/landmarks.hpp"
#include "dqm/io/bvh.hpp"
#include "dqm/io/landmarks_jsonl.hpp"
#include "dqm/io/session.hpp"

namespace fs = std::filesystem;
using namespace dqm;
using namespace dqm::studio;

namespace {

fs::path tmpDir() {
  return dqm::testing::scratchDir("studio_export_body");
}
const fs::path kArm = fs::path(DQM_DATA_DIR) / "landmarks" / "arm_raise.jsonl";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// `dqmotion export IN -o OUT ARGS`, its exit status (stdout and stderr to a log beside OUT).
int cli(const fs::path& in, const fs::path& out, const std::string& args = "") {
  fs::create_directories(out.parent_path());
  const std::string cmd = std::string("'") + DQMOTION + "' export '" + in.string() + "' -o '" +
                          out.string() + "' " + args + " >'" + out.string() + ".log' 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

const char* kFormats[] = {"arm.bvh", "arm.trc", "arm.mot", "arm.sto"};

/// The studio's files in `studio` equal the CLI's from kArm (written to `cliDir`), byte for byte.
void expectSameAsCli(const fs::path& studio, const fs::path& cliDir,
                     const std::string& cliArgs = "") {
  for (const char* f : kFormats) {
    ASSERT_EQ(cli(kArm, cliDir / f, cliArgs), 0) << slurp(cliDir / (std::string(f) + ".log"));
    ASSERT_TRUE(fs::exists(studio / f)) << f;
    const std::string a = slurp(studio / f), b = slurp(cliDir / f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, b) << f << ": the studio's file differs from dqmotion export's";
  }
}

void exportAll(Controller& c, const fs::path& dir) {
  for (const char* f : kFormats) c.runAction("export-body " + (dir / f).string());
}

/// The studio's files in `dir` equal the CLI's from `frames` (written to a file of their own;
/// the one difference, the source's name in the TRC and .mot, is put back to kArm's).
void expectSameAsCliOn(const std::vector<capture::LandmarkFrame>& frames, const fs::path& dir,
                       const std::string& tag) {
  const fs::path part = tmpDir() / (tag + "-frames.jsonl");
  io::writeLandmarksJsonl(part.string(), frames);
  for (const char* f : kFormats) {
    ASSERT_EQ(cli(part, tmpDir() / (tag + "-cli") / f), 0);
    std::string want = slurp(tmpDir() / (tag + "-cli") / f);
    for (std::size_t at; (at = want.find(part.string())) != std::string::npos;)
      want.replace(at, part.string().size(), kArm.string());
    EXPECT_FALSE(want.empty()) << f;
    EXPECT_EQ(slurp(dir / f), want) << f << ": the studio's file differs from dqmotion export's";
  }
}

// Opens a landmark file and records all of it: the right wrist, spatial joint capture.
void recordRightWristOf(Controller& c, const fs::path& landmarks) {
  c.loadLandmarks(landmarks);
  c.setCaptureType(CaptureType::kJoint);
  c.setSpace(capture::Space::kSpatial);
  c.toggleJoint(capture::Joint::kRightWrist);
  c.recordAll();
}

std::string refusal(Controller& c, const std::string& action) {
  try {
    c.runAction(action);
  } catch (const std::exception& e) {  // invalid_argument, or io::ParseError for a bad input
    return e.what();
  }
  return "(no refusal)";
}

}  // namespace

TEST(ControllerExportBody, ALandmarkFileOpenedInTheStudioExportsAsTheCliDoes) {
  Controller c;
  c.loadLandmarks(kArm);
  const fs::path dir = tmpDir() / "file";
  exportAll(c, dir);
  EXPECT_NE(
      c.message().find("from the landmark source (77 frames); in frame C (metres, camera fov"),
      std::string::npos)
      << c.message();
  expectSameAsCli(dir, tmpDir() / "file-cli");
  // the frame is said in the files: the TRC's header, the .mot's note
  EXPECT_NE(slurp(dir / "arm.trc").find("frame=C"), std::string::npos);
  EXPECT_NE(slurp(dir / "arm.mot").find("frame C (metres)"), std::string::npos);
  // the BVH is the skeleton of the CLI's test: 21 joints, 77 frames at 0.25 s
  const io::Bvh b = io::readBvh(dir / "arm.bvh");
  EXPECT_EQ(b.joints.size(), 21u);
  EXPECT_EQ(b.frames.size(), 77u);
  EXPECT_DOUBLE_EQ(b.frame_time, 0.25);
}

TEST(ControllerExportBody, TheStudiosFieldOfViewIsTheClisFov) {
  Controller c;
  c.loadLandmarks(kArm);
  c.runAction("fov 75");
  const fs::path dir = tmpDir() / "fov";
  exportAll(c, dir);
  expectSameAsCli(dir, tmpDir() / "fov-cli", "--fov 75");
  // and another field of view gives other numbers (the setting is used)
  ASSERT_EQ(cli(kArm, tmpDir() / "fov-default" / "arm.trc"), 0);
  EXPECT_NE(slurp(dir / "arm.trc"), slurp(tmpDir() / "fov-default" / "arm.trc"));
}

TEST(ControllerExportBody, ARecordingFromALiveSourceKeepsItsLandmarkFramesForTheExport) {
  // The shell's tracker pushes frames (with world landmarks) one by one, as a camera or video does;
  // the live source is named as the video file is.
  const auto frames = io::readLandmarksJsonl(kArm.string());
  Controller c;
  c.setLiveSource(kArm.string(), 4);
  c.setCaptureType(CaptureType::kKeyPosition);
  c.setSpace(capture::Space::kSpatial);
  c.pushFrame(frames.front());  // before the recording: not part of it
  c.startRecording(false);
  for (std::size_t i = 1; i < frames.size(); ++i) c.pushFrame(frames[i]);
  // not while recording
  EXPECT_NE(refusal(c, "export-body " + (tmpDir() / "live" / "early.bvh").string())
                .find("stop recording"),
            std::string::npos);
  c.stopRecording();
  ASSERT_EQ(c.bodyFrames().size(), frames.size() - 1);
  EXPECT_EQ(c.bodyFrames().front().t, frames[1].t);
  const fs::path dir = tmpDir() / "live";
  exportAll(c, dir);
  EXPECT_NE(c.message().find("from the last recording (76 frames)"), std::string::npos)
      << c.message();
  // the CLI on the same 76 frames
  expectSameAsCliOn({frames.begin() + 1, frames.end()}, dir, "live");
  // the session carries the recording's frames: reopened, the same body; the CLI reads them too
  c.saveSession(tmpDir() / "live.json");
  Controller d;
  d.openSession(tmpDir() / "live.json");
  EXPECT_EQ(d.bodyFrames().size(), frames.size() - 1);
  d.runAction("export-body " + (tmpDir() / "reopened" / "arm.bvh").string());
  EXPECT_EQ(slurp(tmpDir() / "reopened" / "arm.bvh"), slurp(dir / "arm.bvh"));
  ASSERT_EQ(cli(tmpDir() / "live.json", tmpDir() / "session-cli" / "arm.bvh"), 0);
  EXPECT_EQ(slurp(tmpDir() / "session-cli" / "arm.bvh"), slurp(dir / "arm.bvh"));
  // a new capture that is not a recording (an import) has no recording frames: the source's
  d.importFile(fs::path(DQM_DATA_DIR) / "paper_tables" / "table_3_1_planar.csv");
  EXPECT_EQ(d.bodyFramesSource(), "the landmark source (76 frames)");
}

TEST(ControllerExportBody, ARecordingRecoveredFromItsJournalExportsItsJournaledFrames) {
  const auto frames = io::readLandmarksJsonl(kArm.string());
  const fs::path j = tmpDir() / "crash.dqj";
  {
    Controller c;
    c.setJournalPath(j);
    c.loadLandmarks(kArm);
    c.runAction("capture continuous spatial");
    c.runAction("record");
    c.advance(40);
    ASSERT_TRUE(c.recording());
  }  // dropped mid-recording (a crash)
  Controller c;
  c.setJournalPath(j);
  ASSERT_TRUE(c.pendingRecovery());
  c.recover();
  EXPECT_EQ(c.bodyFramesSource(), "the last recording (40 frames)");
  const fs::path dir = tmpDir() / "recovered";
  exportAll(c, dir);
  expectSameAsCliOn({frames.begin(), frames.begin() + 40}, dir, "recovered");
  c.discardRecovery();
}

// A recording in which the tracker switched people (issue 12 item 6): the body exports hold the
// segment the studio shows, as `dqmotion export --segment N` does on the same frames; another
// segment gives other files. From frame 40 on the body (and its hands) stands 0.45 image widths
// to the left: 288 px in 0.25 s, beyond the split rule's 0.5 + 3 x 0.25 torso lengths (a torso of
// about 100 px here), so the frames split in two: 0-39 (the longest) and 40-76.
TEST(ControllerExportBody, TheSegmentShownIsTheSegmentExported) {
  auto frames = io::readLandmarksJsonl(kArm.string());
  for (std::size_t i = 40; i < frames.size(); ++i) {
    for (auto& l : *frames[i].pose) l.x -= 0.45;
    for (auto* h : {&frames[i].left_hand, &frames[i].right_hand})
      if (*h)
        for (auto& l : **h) l.x -= 0.45;
  }
  const fs::path two = tmpDir() / "two-people.jsonl";
  io::writeLandmarksJsonl(two.string(), frames);
  Controller c;
  recordRightWristOf(c, two);
  ASSERT_EQ(c.segments().size(), 2u);
  for (const std::string seg : {"1", "2"}) {
    c.runAction("segment " + seg);
    const fs::path dir = tmpDir() / ("segment" + seg);
    for (const char* f : {"arm.trc", "arm.bvh"}) {
      c.runAction("export-body " + (dir / f).string());
      const fs::path want = tmpDir() / ("segment" + seg + "-cli") / f;
      ASSERT_EQ(cli(two, want, "--segment " + seg), 0) << slurp(want.string() + ".log");
      EXPECT_EQ(slurp(dir / f), slurp(want)) << "segment " << seg << " " << f;
    }
    EXPECT_EQ(io::readBvh(dir / "arm.bvh").frames.size(), seg == "1" ? 40u : 37u);
  }
  EXPECT_NE(slurp(tmpDir() / "segment1" / "arm.trc"), slurp(tmpDir() / "segment2" / "arm.trc"));
}

TEST(ControllerExportBody, RecordAllOfTheLandmarkFileIsTheFileItself) {
  Controller c;
  recordRightWristOf(c, kArm);
  EXPECT_EQ(c.bodyFramesSource(), "the last recording (77 frames)");
  const fs::path dir = tmpDir() / "all";
  exportAll(c, dir);
  expectSameAsCli(dir, tmpDir() / "all-cli");
}

TEST(ControllerExportBody, WhatTheDataCannotFillIsRefusedNamingItAndNothingIsWritten) {
  const fs::path dir = tmpDir() / "bad";
  fs::create_directories(dir);
  const fs::path keep = dir / "keep.bvh";
  std::ofstream(keep) << "an earlier file\n";
  auto nothingWritten = [&](const std::vector<std::string>& names) {
    for (const auto& n : names) EXPECT_FALSE(fs::exists(dir / n)) << n;
    EXPECT_EQ(slurp(keep), "an earlier file\n");
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string n = e.path().filename().string();
      EXPECT_TRUE(n == "keep.bvh" || n == "knees.mot") << "left behind: " << n;
    }
  };
  {  // nothing to export
    Controller c;
    EXPECT_NE(refusal(c, "export-body " + keep.string()).find("no landmark frames"),
              std::string::npos);
    EXPECT_NE(refusal(c, "export-body").find("needs 1 argument"), std::string::npos);
  }
  const auto frames = io::readLandmarksJsonl(kArm.string());
  {  // a hand-only recording: no pose in any frame
    auto hands = frames;
    for (auto& f : hands) {
      f.pose.reset();
      f.pose_world.reset();
    }
    ASSERT_TRUE(hands[10].right_hand.has_value());
    Controller c;
    c.setLandmarks(hands, "hands.jsonl");
    c.setCaptureType(CaptureType::kKeyPosition);
    c.setSpace(capture::Space::kSpatial);
    c.recordAll();
    for (const char* f : {"keep.bvh", "hands.trc", "hands.mot"}) {
      const std::string m = refusal(c, "export-body " + (dir / f).string());
      EXPECT_NE(m.find("the last recording (77 frames) has no body landmarks"), std::string::npos)
          << m;
      EXPECT_NE(m.find("nothing written"), std::string::npos) << m;
    }
  }
  {  // no heels or toes (not finite): in C the body cannot be placed (PnP takes every landmark); in
     // W the ankle angles cannot be filled, and the knees can
    auto feet = frames;
    for (auto& f : feet)
      for (int i : {capture::pose::kLeftHeel, capture::pose::kRightHeel,
                    capture::pose::kLeftFootIndex, capture::pose::kRightFootIndex}) {
        auto& p = (*f.pose)[static_cast<std::size_t>(i)];
        p.x = p.y = p.z = NAN;
        (*f.pose_world)[static_cast<std::size_t>(i)] = {NAN, NAN, NAN};
      }
    Controller c;
    c.setLandmarks(feet, "feet.jsonl");
    std::string m = refusal(c, "export-body " + keep.string());
    EXPECT_NE(m.find("no frame of the landmark source (77 frames) places the body in frame C"),
              std::string::npos)
        << m;
    c.runAction("frame pixels");
    m = refusal(c, "export-body " + (dir / "feet.mot").string());
    EXPECT_NE(m.find("ankle_dorsiflexion_r needs right_heel, right_foot_index"), std::string::npos)
        << m;
    m = refusal(c, "export-body " + (dir / "feet.sto").string() + " ankle_dorsiflexion_l");
    EXPECT_NE(m.find("ankle_dorsiflexion_l needs left_heel, left_foot_index"), std::string::npos)
        << m;
    m = refusal(c, "export-body " + (dir / "feet.mot").string() + " no_such_angle");
    EXPECT_NE(m.find("no_such_angle"), std::string::npos) << m;
    c.runAction("export-body " + (dir / "knees.mot").string() + " knee_flexion_r,knee_flexion_l");
    const std::string knees = slurp(dir / "knees.mot");
    EXPECT_NE(knees.find("knee_flexion_r"), std::string::npos);
    EXPECT_EQ(knees.find("ankle"), std::string::npos);
  }
  {  // the pixel frame W: no BVH (it is in metres in C); formats the body exports do not write
    Controller c;
    c.loadLandmarks(kArm);
    c.runAction("frame pixels");
    std::string m = refusal(c, "export-body " + keep.string());
    EXPECT_NE(m.find("BVH needs the 33 body landmarks in metres in the camera frame C"),
              std::string::npos)
        << m;
    m = refusal(c, "export-body " + (dir / "arm.csv").string());
    EXPECT_NE(m.find(".bvh (skeleton), .trc"), std::string::npos) << m;
    m = refusal(c, "export-body " + (dir / "arm.trc").string() + " knee_flexion_r");
    EXPECT_NE(m.find("for a .mot / .sto only"), std::string::npos) << m;
  }
  {  // a landmark file without world landmarks cannot be placed in C
    auto flat = frames;
    for (auto& f : flat) {
      f.pose_world.reset();
      f.left_hand_world.reset();
      f.right_hand_world.reset();
    }
    Controller c;
    c.setLandmarks(flat, "flat.jsonl");
    c.runAction("frame camera");
    EXPECT_NE(refusal(c, "export-body " + keep.string()).find("world landmarks"),
              std::string::npos);
  }
  nothingWritten({"hands.trc", "hands.mot", "feet.mot", "feet.sto", "arm.csv", "arm.trc"});
}
