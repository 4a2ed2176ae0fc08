// The studio's controller driven without a window: scripted user actions produce the right
// captures, motions and files (issue 7).
#include "common/paper_tables.hpp"
#include "common/scratch_dir.hpp"
#include "controller.hpp"
#include "video_overlay.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <random>
#include <fstream>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cameras.hpp"

#include "dqm/geometry/pose_distance.hpp"
#include "dqm/io/calibration_file.hpp"
#include "dqm/io/error.hpp"
#include "dqm/io/gltf.hpp"
#include "dqm/io/journal.hpp"
#include "dqm/io/landmarks_jsonl.hpp"
#include "dqm/io/session.hpp"
#include "dqm/io/convert.hpp"
#include "studio/metric_landmarks.hpp"
#include "studio/synthetic_landmarks.hpp"

namespace fs = std::filesystem;
using namespace dqm;
using namespace dqm::studio;

namespace {
const std::string kTable = dqm::testing::paperTable("table_3_1_planar.csv");

fs::path tmpDir() { return dqm::testing::scratchDir("studio_test"); }

fs::path landmarkFile() {
  const fs::path p = tmpDir() / "hand.jsonl";
  if (!fs::exists(p)) io::writeLandmarksJsonl(p.string(), testdata::makeSequence().frames);
  return p;
}

double angleZ(const RigidTransform& T) { return std::atan2(T.R(1, 0), T.R(0, 0)); }
}  // namespace

TEST(Controller, StartRecordingNeedsTypeSpaceAndParts) {
  Controller c;
  EXPECT_FALSE(c.canStartRecording());
  EXPECT_EQ(c.whyCannotRecord(), "choose a type of capture");
  EXPECT_THROW(c.setSpace(capture::Space::kPlanar), std::invalid_argument);
  c.setCaptureType(CaptureType::kJoint);
  EXPECT_EQ(c.whyCannotRecord(), "choose planar or spatial");
  c.setSpace(capture::Space::kSpatial);
  EXPECT_EQ(c.whyCannotRecord(), "select at least one joint");
  EXPECT_THROW(c.startRecording(false), std::invalid_argument);
  c.toggleJoint(capture::Joint::kRightKnee);
  EXPECT_TRUE(c.canStartRecording());
  c.toggleJoint(capture::Joint::kRightKnee);
  EXPECT_FALSE(c.canStartRecording());
  c.setCaptureType(CaptureType::kContinuous);
  EXPECT_TRUE(c.canStartRecording());
}

TEST(Controller, KeyPositionCaptureFindsThePauses) {
  Controller c;
  c.runAction("load-landmarks " + landmarkFile().string());
  c.runAction("capture key-position spatial");
  c.runAction("record-all");
  ASSERT_NE(c.capture(), nullptr);
  ASSERT_EQ(c.trackCount(), 1u);
  const auto keys = testdata::defaultKeys();
  ASSERT_EQ(c.keyCount(), keys.size());
  const auto& track = c.capture()->tracks[0];
  EXPECT_EQ(track.poses.size(), testdata::makeSequence().frames.size());
  for (std::size_t k = 0; k < keys.size(); ++k) {
    // The spatial hand frame's origin is P9 and R = Rz(theta) (design §3). A key position is the
    // mean of the pause's poses, all within the detector's threshold of the pose that began the
    // pause (design §4.7), so it lies within that threshold of the true key pose.
    const DualQuaternion truth = dualQuatFromRotationTranslation(
        quatFromAxisAngle(Vec3(0, 0, 1), keys[k].theta), keys[k].d);
    const capture::KeyPositionOptions defaults;
    EXPECT_LT(poseDistance(track.key_positions[k].pose, truth, defaults.radius), defaults.threshold)
        << "key " << k;
    const RigidTransform T = rigidFromDualQuat(track.key_positions[k].pose);
    EXPECT_LT(std::abs(angleZ(T) - keys[k].theta), 0.1) << "key " << k;
  }
}

TEST(Controller, EditingRowSelectDeleteUndoSelectPositions) {
  Controller c;
  c.loadLandmarks(landmarkFile());
  c.setCaptureType(CaptureType::kContinuous);
  c.setSpace(capture::Space::kPlanar);
  c.recordAll();
  const std::size_t n = c.poseCount();
  ASSERT_GT(n, 100u);
  EXPECT_EQ(c.keyCount(), 0u);
  EXPECT_THROW(c.selectPose(), std::invalid_argument);  // no pose chosen
  c.setSelectedPose(10);
  c.selectPose();
  EXPECT_EQ(c.keyCount(), 1u);
  c.setSelectedPose(static_cast<int>(n) + 100);  // clamped
  EXPECT_EQ(c.selectedPose(), static_cast<int>(n) - 1);
  c.deletePose();
  EXPECT_EQ(c.poseCount(), n - 1);
  EXPECT_TRUE(c.undo());
  EXPECT_EQ(c.poseCount(), n);
  EXPECT_TRUE(c.undo());
  EXPECT_EQ(c.keyCount(), 0u);
  EXPECT_FALSE(c.undo());
  c.view.density = 10;  // every 10th pose
  c.selectPositions();
  EXPECT_EQ(c.keyCount(), (n + 9) / 10);
  c.setSelectedPose(5);
  c.deletePose();
  c.deletePose();
  EXPECT_EQ(c.poseCount(), n - 2);
  c.resetContinuous();
  EXPECT_EQ(c.poseCount(), n);
  c.resetKeyPositions();
  EXPECT_EQ(c.keyCount(), 0u);
  // The selected pose is highlighted in the 3D view.
  c.setSelectedPose(7);
  const auto scene = c.motionScene();
  ASSERT_TRUE(scene.selected);
  EXPECT_EQ(scene.selected->pose, 7u);
}

TEST(Controller, MotionsFollowKeyPositionsAndParameters) {
  Controller c;
  c.runAction("import " + kTable);
  ASSERT_EQ(c.trackCount(), 1u);
  ASSERT_EQ(c.keyCount(), 8u);
  EXPECT_EQ(c.poseCount(), 0u);
  c.runAction("motion bspline 3");
  c.runAction("motion interpolate 3 centripetal");
  c.runAction("motion bezier");
  c.runAction("motion screw");
  const auto& keys = c.capture()->tracks[0].key_positions;
  auto first = keys.front().pose, last = keys.back().pose;
  ASSERT_EQ(c.motions().size(), 4u);
  for (const auto& m : c.motions()) {
    ASSERT_TRUE(m.error.empty()) << m.label << ": " << m.error;
    ASSERT_EQ(m.samples.size(), 101u);
    // Every one of these motions starts and ends at the end key positions (clamped knots,
    // Bézier end points, interpolation, screw).
    EXPECT_LT(poseDistance(m.samples.front(), first, kBodyDistanceRadius), 1e-9) << m.label;
    EXPECT_LT(poseDistance(m.samples.back(), last, kBodyDistanceRadius), 1e-9) << m.label;
  }
  // Colors in the 3D view: one layer per motion in the seed's color.
  const auto scene = c.motionScene();
  int found = 0;
  for (const auto& l : scene.layers)
    for (auto t : {MotionType::kScrew, MotionType::kBezier, MotionType::kBSplineApprox, MotionType::kBSplineInterp})
      if (l.color == motionColor(t) && l.trajectory) ++found;
  EXPECT_EQ(found, 4);
  // Parameters change the motion; so do the key positions.
  auto bspline = [&] {
    for (const auto& m : c.motions())
      if (m.type == MotionType::kBSplineApprox) return m;
    return DesignedMotion{};
  };
  const auto before = bspline().samples.at(50);
  c.runAction("motion bspline 2");
  EXPECT_GT(poseDistance(bspline().samples.at(50), before, kBodyDistanceRadius), 1e-6);
  c.runAction("motion-off bezier");
  c.runAction("motion-off screw");
  c.runAction("motion-off interpolate");
  ASSERT_EQ(c.motions().size(), 1u);
  c.runAction("reset-keys");
  ASSERT_EQ(c.motions().size(), 1u);
  EXPECT_FALSE(c.motions()[0].error.empty());  // no key positions left: said, not crashed
  EXPECT_TRUE(c.undo());
  EXPECT_TRUE(c.motions()[0].error.empty());
}

TEST(Controller, ExportsEveryKindInSessionAndTrcAndSeedText) {
  Controller c;
  c.loadLandmarks(landmarkFile());
  c.runAction("capture key-position planar");
  c.runAction("record-all");
  c.runAction("motion bspline 3");
  const fs::path dir = tmpDir();
  c.runAction("export-motion bspline " + (dir / "motion.json").string());
  const io::Session s = io::readSession(dir / "motion.json");
  ASSERT_EQ(s.captures.size(), 1u);
  ASSERT_EQ(s.captures[0].samples.size(), c.motions()[0].samples.size());
  for (std::size_t k = 0; k < s.captures[0].samples.size(); k += 10)
    EXPECT_LT(poseDistance(*s.captures[0].samples[k].pose, c.motions()[0].samples[k], 100), 1e-9);
  c.runAction("export-keys " + (dir / "keys.txt").string());
  const auto keys = io::readTracks(dir / "keys.txt");
  ASSERT_EQ(keys.tracks.size(), 1u);
  EXPECT_EQ(keys.tracks[0].present(), c.keyCount());
  c.runAction("export-captured " + (dir / "captured.trc").string());
  EXPECT_TRUE(fs::exists(dir / "captured.trc"));
  EXPECT_EQ(io::readTracks(dir / "captured.trc").tracks.at(0).present(), c.poseCount());
  EXPECT_THROW(c.runAction("export-motion bezier " + (dir / "x.json").string()), std::invalid_argument);
  // Pose CSV, when this build's io has the CSV writer.
  try {
    c.exportMotion(MotionType::kBSplineApprox, dir / "motion.csv");
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).find("not built") == std::string::npos) throw;
    return;
  }
  EXPECT_EQ(io::readTracks(dir / "motion.csv").tracks.at(0).present(), 101u);
}

// Issue 13 item 8: a degree the key positions cannot carry is refused with a message (the seed
// offered 1 ... n-1 for n key positions), never lowered silently; the samples are a control; a
// motion's export has u and t in seconds through its map u <-> t (as the CLI writes it), and a
// session keeps both.
TEST(Controller, ADegreeTheKeysCannotCarryIsRefusedAndSamplesAreAControl) {
  Controller c;
  c.runAction("import " + kTable);
  ASSERT_EQ(c.keyCount(), 8u);
  try {
    c.runAction("motion bspline 8");
    ADD_FAILURE() << "degree 8 through 8 key positions was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("8 key positions carry degrees 1 ... 7"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(c.motionChoice(MotionType::kBSplineApprox).enabled);  // refused: nothing changed
  c.runAction("motion bspline 7");
  ASSERT_EQ(c.motions().size(), 1u);
  EXPECT_TRUE(c.motions()[0].error.empty()) << c.motions()[0].error;
  EXPECT_NE(c.motions()[0].label.find("p=7"), std::string::npos) << c.motions()[0].label;
  // a paper table has no times: its motion has u only (its row numbers are no seconds)
  EXPECT_EQ(c.motions()[0].u().size(), c.motions()[0].samples.size());
  EXPECT_TRUE(c.motions()[0].t().empty());
  EXPECT_FALSE(c.plotInSeconds());  // its plot's axis is the row number, not seconds
  // fewer key positions later (another file): the motion says why, it is not clamped to p = 2
  const fs::path three = tmpDir() / "three_keys.csv";
  {
    std::ofstream o(three);
    o << "# kind: key positions\nqx,qy,qz,qw,x,y,z\n0,0,0,1,0,0,0\n0,0,0.2588190451,0.9659258263,50,0,0\n"
         "0,0,0.5,0.8660254038,100,20,0\n";
  }
  c.runAction("import " + three.string());
  ASSERT_EQ(c.keyCount(), 3u);
  ASSERT_EQ(c.motions().size(), 1u);
  EXPECT_TRUE(c.motions()[0].samples.empty());
  EXPECT_NE(c.motions()[0].error.find("degree 7 refused: 3 key positions carry degrees 1 ... 2"), std::string::npos)
      << c.motions()[0].error;
  EXPECT_THROW(c.runAction("motion bspline 5"), std::invalid_argument);
  c.runAction("motion bspline 2");
  EXPECT_TRUE(c.motions()[0].error.empty()) << c.motions()[0].error;
  // the samples control
  c.runAction("samples 33");
  EXPECT_EQ(c.motions()[0].samples.size(), 33u);
  EXPECT_EQ(c.motions()[0].u().size(), 33u);
  EXPECT_THROW(c.runAction("samples 1"), std::invalid_argument);
  EXPECT_THROW(c.runAction("samples many"), std::invalid_argument);
  EXPECT_EQ(c.samples_per_motion, 33);
}

TEST(Controller, MotionExportsCarryUAndTimeInSeconds) {
  Controller c;
  c.loadLandmarks(landmarkFile());
  c.runAction("capture key-position planar");
  c.runAction("record-all");
  ASSERT_GE(c.keyCount(), 2u);
  c.runAction("motion bspline 1");
  ASSERT_EQ(c.motions().size(), 1u);
  const DesignedMotion m = c.motions()[0];
  ASSERT_TRUE(m.error.empty()) << m.error;
  ASSERT_EQ(m.t().size(), m.samples.size());  // the keys are timed: t through the motion's map
  EXPECT_TRUE(c.plotInSeconds());
  const auto& keys = c.capture()->tracks.at(0).key_positions;
  // the map runs from the first key's time to the last's (seconds), not over u in [0, 1]
  EXPECT_DOUBLE_EQ(m.t().front(), keys.front().t);
  EXPECT_DOUBLE_EQ(m.t().back(), keys.back().t);
  for (std::size_t k = 1; k < m.t().size(); ++k) EXPECT_GE(m.t()[k], m.t()[k - 1]);
  const fs::path dir = tmpDir();
  for (const char* name : {"timed.csv", "timed.json"}) {
    try {
      c.exportMotion(MotionType::kBSplineApprox, dir / name);
    } catch (const std::invalid_argument& e) {
      if (std::string(e.what()).find("not built") != std::string::npos) continue;
      throw;
    }
    const auto back = io::readTracks(dir / name);
    ASSERT_EQ(back.tracks.size(), 1u) << name;
    EXPECT_TRUE(back.tracks[0].motion) << name;
    EXPECT_EQ(back.tracks[0].t, m.t()) << name;
    EXPECT_EQ(back.tracks[0].u, m.u()) << name;
  }
}

// Issue 14 item 6: the studio's export of the whole scene (glTF): the captured track, its key
// positions and every designed motion, each one node animated over the motion's own samples.
TEST(Controller, ExportSceneIsOneGltfOfCaptureKeysAndEveryMotion) {
  Controller c;
  c.loadLandmarks(landmarkFile());
  c.runAction("capture key-position planar");
  c.runAction("record-all");
  ASSERT_GE(c.keyCount(), 2u);
  c.runAction("motion bspline 1");
  c.runAction("motion screw");
  ASSERT_EQ(c.motions().size(), 2u);
  const fs::path dir = tmpDir();
  c.runAction("export-scene " + (dir / "scene.glb").string());
  const io::GltfDocument g = io::readGltf(dir / "scene.glb");
  const int group = g.find("motions");  // one animated "object" per designed motion under it
  ASSERT_GE(group, 0);
  const auto& objects = g.nodes[static_cast<std::size_t>(group)].children;
  ASSERT_EQ(objects.size(), c.motions().size());
  for (std::size_t i = 0; i < objects.size(); ++i) {
    std::size_t samples = 0;  // its translation channel holds the motion's samples
    for (const auto& a : g.animations)
      for (const auto& ch : a.channels)
        if (ch.node == objects[i] && ch.path == "translation") samples = ch.times.size();
    EXPECT_EQ(samples, c.motions()[i].samples.size()) << g.nodes[static_cast<std::size_t>(objects[i])].name;
  }
  std::size_t keys = 0;
  for (const auto& n : g.nodes) keys += n.extras.find("\"t\"") != std::string::npos && n.name.find("key_") != std::string::npos;
  EXPECT_EQ(keys, c.keyCount());
  // a scene is glTF: another extension is refused and writes nothing
  EXPECT_THROW(c.runAction("export-scene " + (dir / "scene.csv").string()), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir / "scene.csv"));
}

TEST(Controller, JointAndLimbCaptureWithTheSelectionFigure) {
  Controller c;
  c.loadLandmarks(landmarkFile());
  c.runAction("capture joint spatial");
  // Click the figure's right wrist (its right is on the viewer's left) and the left knee.
  std::optional<capture::BodyPart> hit;
  for (const auto& item : c.selectionFigure())
    if (item.part == capture::BodyPart::of(capture::Joint::kRightWrist)) hit = c.clickFigure(item.u0 + 0.01, item.v0);
  ASSERT_TRUE(hit);
  EXPECT_TRUE(c.jointSelected(capture::Joint::kRightWrist));
  c.runAction("select-joint left-knee");
  EXPECT_FALSE(c.clickFigure(0.99, 0.01));  // nothing there
  c.runAction("record-all");
  ASSERT_EQ(c.trackCount(), 2u);
  c.runAction("select-positions");
  c.runAction("motion interpolate 3");
  ASSERT_EQ(c.motions().size(), 2u);
  for (const auto& m : c.motions()) EXPECT_TRUE(m.error.empty()) << m.error;
  const auto scene = c.motionScene();
  bool wristPoints = false;
  for (const auto& l : scene.layers)
    wristPoints = wristPoints || (l.glyph == render::Glyph::kPoint && l.color == render::bodyPartColor("right wrist"));
  EXPECT_TRUE(wristPoints);
  // One file per joint, and the message names them all.
  c.runAction("export-captured " + (tmpDir() / "joints.csv").string());
  for (const char* part : {"right-wrist", "left-knee"}) {
    const fs::path f = tmpDir() / (std::string("joints-") + part + ".csv");
    EXPECT_TRUE(fs::exists(f)) << f;
    EXPECT_NE(c.message().find(f.string()), std::string::npos) << c.message();
  }

  Controller limbs;
  limbs.loadLandmarks(landmarkFile());
  limbs.runAction("capture limb planar");
  limbs.runAction("select-limb spine");
  limbs.runAction("record-all");
  ASSERT_EQ(limbs.trackCount(), 1u);
  const auto ls = limbs.motionScene();
  ASSERT_FALSE(ls.layers.empty());
  EXPECT_EQ(ls.layers[0].glyph, render::Glyph::kCylinder);
  EXPECT_NEAR(ls.layers[0].limb_length, 180, 1e-6);  // mid-shoulder (0,100) to mid-hip (0,-80)
}

TEST(Controller, SessionRoundTrip) {
  Controller a;
  a.loadLandmarks(landmarkFile());
  a.runAction("capture key-position spatial");
  a.runAction("record-all");
  a.runAction("motion bezier");
  a.runAction("motion interpolate 2 chord");
  a.runAction("show white on");
  a.runAction("density 40");
  a.runAction("slider 12");
  const fs::path p = tmpDir() / "session.json";
  a.runAction("save-session " + p.string());
  Controller b;
  b.runAction("open-session " + p.string());
  ASSERT_EQ(b.trackCount(), 1u);
  EXPECT_EQ(b.keyCount(), a.keyCount());
  EXPECT_EQ(b.poseCount(), a.poseCount());
  EXPECT_EQ(b.sourceFrames(), a.sourceFrames());
  EXPECT_TRUE(b.view.white);
  EXPECT_EQ(b.view.density, 40);
  EXPECT_EQ(b.selectedPose(), 12);
  EXPECT_TRUE(b.motionChoice(MotionType::kBezier).enabled);
  EXPECT_EQ(b.motionChoice(MotionType::kBSplineInterp).spec.param, motion::Parametrization::kChord);
  ASSERT_EQ(b.motions().size(), a.motions().size());
  for (std::size_t m = 0; m < a.motions().size(); ++m)
    EXPECT_LT(poseDistance(a.motions()[m].samples[33], b.motions()[m].samples[33], 100), 1e-6);
}

TEST(Controller, ScriptErrorsAreClear) {
  Controller c;
  EXPECT_THROW(c.runAction("fly-to-the-moon"), std::invalid_argument);
  EXPECT_THROW(c.runAction("density lots"), std::invalid_argument);
  EXPECT_THROW(c.runAction("motion spiral"), std::invalid_argument);
  EXPECT_THROW(c.runAction("import"), std::invalid_argument);
  EXPECT_THROW(c.runAction("stop"), std::invalid_argument);
  EXPECT_THROW(c.runAction("load-landmarks /no/such.jsonl"), std::exception);
  EXPECT_NO_THROW(c.runAction("   # a comment"));
  EXPECT_NO_THROW(c.runAction(""));
  c.runAction("density 500");
  EXPECT_EQ(c.view.density, 100);
  EXPECT_FALSE(std::string(Controller::scriptHelp()).empty());
}

TEST(Controller, GestureStartsAndStopsTheRecording) {
  // Fingertip in the circle for 10+ frames, countdown 5 s, recording, fingertip in for 5 frames.
  auto seq = testdata::makeSequence();
  const int w = 640, h = 480;
  auto touch = [&](capture::LandmarkFrame& f) {
    // circle centre (60, 50) px from the top-left -> normalised
    (*f.right_hand)[capture::hand::kIndexTip] = {60.0 / w, 50.0 / h, 0};
  };
  for (int i = 0; i < 12; ++i) touch(seq.frames[static_cast<std::size_t>(i)]);
  const std::size_t stopAt = seq.frames.size() - 20;
  for (std::size_t i = stopAt; i < stopAt + 6; ++i) touch(seq.frames[i]);
  Controller c;
  c.setLandmarks(seq.frames, "gesture");
  c.runAction("capture continuous spatial");
  c.runAction("record gesture");
  EXPECT_TRUE(c.waitingForGesture());
  EXPECT_TRUE(c.videoOverlay().show_circle);
  c.advance(20);
  EXPECT_EQ(c.videoOverlay().phase, "countdown");
  c.advance(seq.frames.size());
  EXPECT_FALSE(c.recording());  // stopped by the gesture
  ASSERT_NE(c.capture(), nullptr);
  // Recording began 5 s after the start gesture and ended where the stop gesture began.
  const auto& poses = c.capture()->tracks[0].poses;
  ASSERT_FALSE(poses.empty());
  EXPECT_NEAR(poses.front().t, seq.frames[9].t + 5.0, 2.0 / 30);
  EXPECT_LT(poses.back().t, seq.frames[stopAt].t);
}

// ---- the crash journal (design §6: a recording survives a crash, at most the last second lost) ----

namespace {
/// Poses of two captures agree exactly (same frames, same recorder arithmetic).
void expectSamePoses(const capture::Capture& a, const capture::Capture& b) {
  ASSERT_EQ(a.tracks.size(), b.tracks.size());
  for (std::size_t t = 0; t < a.tracks.size(); ++t) {
    ASSERT_EQ(a.tracks[t].part, b.tracks[t].part);
    ASSERT_EQ(a.tracks[t].poses.size(), b.tracks[t].poses.size()) << "track " << t;
    for (std::size_t k = 0; k < a.tracks[t].poses.size(); ++k) {
      EXPECT_EQ(a.tracks[t].poses[k].frame, b.tracks[t].poses[k].frame);
      EXPECT_EQ(a.tracks[t].poses[k].pose.array(), b.tracks[t].poses[k].pose.array()) << "pose " << k;
    }
    ASSERT_EQ(a.tracks[t].key_positions.size(), b.tracks[t].key_positions.size());
    for (std::size_t k = 0; k < a.tracks[t].key_positions.size(); ++k)
      EXPECT_EQ(a.tracks[t].key_positions[k].pose.array(), b.tracks[t].key_positions[k].pose.array());
  }
}
}  // namespace

TEST(ControllerJournal, PathRule) {
  auto with = [](const char* name, const char* value) {
    if (value) setenv(name, value, 1);
    else unsetenv(name);
  };
  const char* keep[] = {"DQM_STUDIO_JOURNAL", "XDG_STATE_HOME", "HOME"};
  std::vector<std::optional<std::string>> saved;
  for (const char* k : keep) saved.push_back(std::getenv(k) ? std::optional<std::string>(std::getenv(k)) : std::nullopt);
  with("DQM_STUDIO_JOURNAL", "/x/j.dqj");
  with("XDG_STATE_HOME", "/state");
  EXPECT_EQ(Controller::defaultJournalPath(), fs::path("/x/j.dqj"));
  with("DQM_STUDIO_JOURNAL", "");
  EXPECT_EQ(Controller::defaultJournalPath(), fs::path("/state/dqmotion/recording.dqj"));
  with("XDG_STATE_HOME", "relative/state");  // XDG: relative paths are invalid, ignored
  with("HOME", "/home/u");
  EXPECT_EQ(Controller::defaultJournalPath(), fs::path("/home/u/.local/state/dqmotion/recording.dqj"));
  with("XDG_STATE_HOME", nullptr);
  EXPECT_EQ(Controller::defaultJournalPath(), fs::path("/home/u/.local/state/dqmotion/recording.dqj"));
  with("HOME", nullptr);
  EXPECT_EQ(Controller::defaultJournalPath().filename(), "recording.dqj");
  for (std::size_t i = 0; i < 3; ++i) with(keep[i], saved[i] ? saved[i]->c_str() : nullptr);
}

TEST(ControllerJournal, StoppedRecordingLeavesNoJournal) {
  const fs::path j = tmpDir() / "stopped" / "recording.dqj";
  Controller c;
  c.setJournalPath(j);
  EXPECT_FALSE(c.pendingRecovery());
  c.loadLandmarks(landmarkFile());
  c.runAction("capture continuous spatial");
  c.runAction("record");
  EXPECT_TRUE(c.journaling());
  EXPECT_NE(c.statusLine().find("journal " + j.string()), std::string::npos) << c.statusLine();
  c.advance(40);
  EXPECT_TRUE(fs::exists(j));
  c.runAction("stop");
  EXPECT_FALSE(c.journaling());
  EXPECT_FALSE(fs::exists(j));
  Controller next;
  next.setJournalPath(j);
  EXPECT_FALSE(next.pendingRecovery());
  EXPECT_THROW(next.recover(), std::invalid_argument);
  EXPECT_THROW(next.runAction("discard-recovery"), std::invalid_argument);
}

TEST(ControllerJournal, RecoversAKeyPositionRecordingAfterTheControllerIsDropped) {
  const fs::path j = tmpDir() / "dropped.dqj";
  const auto seq = testdata::makeSequence();
  const std::size_t crashAt = seq.frames.size() * 2 / 3;
  // What the recording held at the crash: the same frames recorded and stopped there.
  Controller truth;
  truth.setLandmarks({seq.frames.begin(), seq.frames.begin() + static_cast<std::ptrdiff_t>(crashAt)}, "hand.jsonl");
  truth.runAction("capture key-position spatial");
  truth.recordAll();
  ASSERT_GT(truth.keyCount(), 1u);
  {
    Controller c;
    c.setJournalPath(j);
    c.setLandmarks(seq.frames, "hand.jsonl");
    c.runAction("capture key-position spatial");
    c.runAction("record");
    c.advance(crashAt);
    ASSERT_TRUE(c.recording());
    // Dropped without stopping (the window closed, or the process ends mid-recording).
  }
  ASSERT_TRUE(fs::exists(j));
  Controller c;
  c.setJournalPath(j);
  ASSERT_TRUE(c.pendingRecovery());
  const auto& r = *c.pendingRecovery();
  EXPECT_TRUE(r.readable);
  EXPECT_EQ(r.frames, crashAt);
  EXPECT_EQ(r.poses, truth.poseCount());
  EXPECT_EQ(r.keys, truth.keyCount());
  EXPECT_EQ(r.source, "hand.jsonl");
  EXPECT_NE(r.describe().find("key-position capture"), std::string::npos) << r.describe();
  // A new recording may not overwrite it.
  c.runAction("capture continuous planar");
  c.loadLandmarks(landmarkFile());
  EXPECT_THROW(c.runAction("record"), std::invalid_argument);
  c.runAction("recover");
  EXPECT_FALSE(c.pendingRecovery());
  // The journal stays until the recovered capture is safe: a second crash now loses nothing.
  EXPECT_TRUE(fs::exists(j));
  EXPECT_EQ(c.keptJournal(), j);
  EXPECT_NE(c.statusLine().find("recovered recording not saved yet, journal kept in " + j.string()), std::string::npos)
      << c.statusLine();
  {
    Controller again;  // the studio died again before anything was saved
    again.setJournalPath(j);
    ASSERT_TRUE(again.pendingRecovery());
    EXPECT_EQ(again.pendingRecovery()->frames, crashAt);
  }
  EXPECT_EQ(c.captureType(), CaptureType::kKeyPosition);  // the journaled settings are back
  EXPECT_EQ(c.space(), capture::Space::kSpatial);
  ASSERT_NE(c.capture(), nullptr);
  expectSamePoses(*c.capture(), *truth.capture());
  // Motions design from the recovered key positions as from any capture (degree 1: two or more
  // key positions carry it; a higher degree than they carry is refused, issue 13 item 8).
  c.runAction("motion bspline 1");
  ASSERT_EQ(c.motions().size(), 1u);
  EXPECT_TRUE(c.motions()[0].error.empty()) << c.motions()[0].error;
  // Saving the session makes it safe: then the journal goes.
  c.saveSession(tmpDir() / "recovered.dqs.json");
  EXPECT_FALSE(fs::exists(j));
  EXPECT_TRUE(c.keptJournal().empty());
}

namespace {
/// A journal of `frames` recorded frames of a continuous spatial capture, left unfinished.
void crashedRecording(const fs::path& j, std::size_t frames) {
  Controller c;
  c.setJournalPath(j);
  c.setLandmarks(testdata::makeSequence().frames, "hand.jsonl");
  c.runAction("capture continuous spatial");
  c.runAction("record");
  c.advance(frames);
  c.syncJournal();
}
}  // namespace

TEST(ControllerJournal, ANewRecordingMovesAnUnsavedRecoveredJournalAsideAndExportReleasesIt) {
  const fs::path j = tmpDir() / "aside" / "recording.dqj";
  fs::remove_all(j.parent_path());
  crashedRecording(j, 50);
  Controller c;
  c.setJournalPath(j);
  c.recover();
  ASSERT_EQ(c.keptJournal(), j);
  // Recording again before saving: the recovered journal is moved, never overwritten.
  c.setLandmarks(testdata::makeSequence().frames, "hand.jsonl");
  c.runAction("record");
  c.advance(20);
  c.runAction("stop");
  EXPECT_FALSE(fs::exists(j));  // the new recording stopped normally
  const fs::path aside = j.string() + ".recovered";
  ASSERT_TRUE(fs::exists(aside));
  EXPECT_EQ(io::replayJournal(aside).frames().size(), 50u);
  EXPECT_TRUE(c.keptJournal().empty());
  // Export of a recovered capture releases its journal.
  crashedRecording(j, 30);
  Controller d;
  d.setJournalPath(j);
  d.recover();
  ASSERT_TRUE(fs::exists(j));
  d.exportCaptured(tmpDir() / "aside" / "captured.csv");
  EXPECT_FALSE(fs::exists(j));
  // Discard after recovery gives the journal up on purpose.
  crashedRecording(j, 30);
  Controller e;
  e.setJournalPath(j);
  e.recover();
  e.runAction("discard-recovery");
  EXPECT_FALSE(fs::exists(j));
  EXPECT_NE(e.capture(), nullptr);  // the capture in memory stays
}

TEST(ControllerJournal, ADamagedJournalIsKeptAndItsGoodPartSurvivesASecondCrash) {
  const fs::path j = tmpDir() / "damaged" / "recording.dqj";
  fs::remove_all(j.parent_path());
  crashedRecording(j, 42);
  const auto size = fs::file_size(j);
  {
    // One byte flipped in the middle: a record fails its check; everything after it is dropped.
    std::fstream f(j, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(static_cast<std::streamoff>(size / 2));
    char ch = 0;
    f.get(ch);
    f.seekp(static_cast<std::streamoff>(size / 2));
    f.put(static_cast<char>(ch ^ 0x5a));
  }
  Controller c;
  c.setJournalPath(j);
  ASSERT_TRUE(c.pendingRecovery());
  EXPECT_EQ(c.pendingRecovery()->tail, "corrupt");
  const std::size_t good = c.pendingRecovery()->frames;
  ASSERT_GT(good, 0u);
  ASSERT_LT(good, 42u);
  c.recover();
  const fs::path damaged = j.string() + ".damaged";
  ASSERT_TRUE(fs::exists(damaged)) << c.message();
  EXPECT_EQ(fs::file_size(damaged), size);  // kept whole, as it was
  EXPECT_NE(c.message().find("damaged after byte"), std::string::npos) << c.message();
  EXPECT_NE(c.message().find(damaged.string()), std::string::npos) << c.message();
  // The good part is the journal now: a second crash recovers the same frames, cleanly.
  ASSERT_TRUE(fs::exists(j));
  Controller again;
  again.setJournalPath(j);
  ASSERT_TRUE(again.pendingRecovery());
  EXPECT_EQ(again.pendingRecovery()->frames, good);
  EXPECT_NE(again.pendingRecovery()->tail, "corrupt");
}

TEST(ControllerJournal, AJournalThatFailsMidRecordingSaysSoAndIsRemovedAtTheStop) {
  // The journal hits a file size limit (as a full disk would stop it) in a child process.
  const fs::path j = tmpDir() / "failing" / "recording.dqj";
  fs::remove_all(j.parent_path());
  fs::create_directories(j.parent_path());
  const fs::path lm = landmarkFile();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    struct rlimit lim {};
    lim.rlim_cur = lim.rlim_max = 48 * 1024;
    ::signal(SIGXFSZ, SIG_IGN);  // write(2) then fails with EFBIG instead of killing the process
    if (::setrlimit(RLIMIT_FSIZE, &lim) != 0) _exit(10);
    try {
      Controller c;
      c.setJournalPath(j);
      c.loadLandmarks(lm);
      c.runAction("capture continuous spatial");
      c.runAction("record");
      if (!c.journaling()) _exit(11);
      bool said = false;
      for (std::size_t k = 0; k < c.sourceFrames() && !said; ++k) {
        c.advance(1);
        c.syncJournal();  // written now, not when the flusher's interval comes round
        said = c.message().find("the crash journal failed") != std::string::npos;  // at once
      }
      if (!said || c.journaling()) _exit(12);
      c.advance(c.sourceFrames());
      c.runAction("stop");
      if (fs::exists(j)) _exit(13);  // no stale journal for the next start to offer
      _exit(0);
    } catch (...) {
      _exit(14);
    }
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "10 setrlimit, 11 no journal, 12 failure not said, 13 stale journal, 14 threw";
  Controller next;
  next.setJournalPath(j);
  EXPECT_FALSE(next.pendingRecovery());
}

TEST(ControllerJournal, RecoversACrashImageWithATornTail) {
  // A crash image: the journal file as it is on disk mid-recording (synced), its last record cut
  // as a kill during write(2) leaves it. After frame 120 come its two joints' pose records
  // (97 bytes each: 13 framing + u32 stream + f64 t + i64 frame + 8 f64, io/journal.hpp): cutting
  // 40 bytes tears a pose record (frame 120 survives and its poses are rebuilt from it), 300 bytes
  // reach into the frame record itself (frame 120 is gone).
  const fs::path j = tmpDir() / "live.dqj", image = tmpDir() / "crash.dqj";
  const auto seq = testdata::makeSequence();
  Controller c;
  c.setJournalPath(j);
  c.setLandmarks(seq.frames, "synthetic");
  c.runAction("capture joint planar");
  c.runAction("select-joint right-wrist");
  c.runAction("select-joint left-knee");
  c.runAction("record");
  c.advance(120);
  c.syncJournal();
  for (const auto& [cut, frames] : {std::pair<std::uintmax_t, std::size_t>{40, 120}, {300, 119}}) {
    SCOPED_TRACE("cut " + std::to_string(cut));
    fs::copy_file(j, image, fs::copy_options::overwrite_existing);
    fs::resize_file(image, fs::file_size(image) - cut);
    Controller truth;
    truth.setLandmarks({seq.frames.begin(), seq.frames.begin() + static_cast<std::ptrdiff_t>(frames)}, "synthetic");
    truth.runAction("capture joint planar");
    truth.runAction("select-joint right-wrist");
    truth.runAction("select-joint left-knee");
    truth.recordAll();

    Controller after;
    after.setJournalPath(image);
    ASSERT_TRUE(after.pendingRecovery());
    EXPECT_EQ(after.pendingRecovery()->tail, "torn");
    EXPECT_EQ(after.pendingRecovery()->frames, frames);
      after.recover();
    EXPECT_EQ(after.captureType(), CaptureType::kJoint);
    EXPECT_TRUE(after.jointSelected(capture::Joint::kRightWrist));
    EXPECT_TRUE(after.jointSelected(capture::Joint::kLeftKnee));
    expectSamePoses(*after.capture(), *truth.capture());
  }
  c.runAction("stop");
  EXPECT_FALSE(fs::exists(j));
}

TEST(ControllerJournal, GarbageJournalCanOnlyBeDiscarded) {
  const fs::path j = tmpDir() / "garbage.dqj";
  std::ofstream(j) << "this is not a journal";
  Controller c;
  c.setJournalPath(j);
  ASSERT_TRUE(c.pendingRecovery());
  EXPECT_FALSE(c.pendingRecovery()->readable);
  EXPECT_THROW(c.recover(), std::invalid_argument);
  EXPECT_NE(c.statusLine().find("unfinished recording"), std::string::npos);
  c.discardRecovery();
  EXPECT_FALSE(c.pendingRecovery());
  EXPECT_FALSE(fs::exists(j));
}

TEST(ControllerJournal, UnwritableJournalDoesNotStopTheRecording) {
  Controller c;
  c.setJournalPath("/proc/no-such-dir/recording.dqj");
  c.loadLandmarks(landmarkFile());
  c.runAction("capture continuous planar");
  c.runAction("record");
  EXPECT_FALSE(c.journaling());
  EXPECT_NE(c.message().find("no crash journal"), std::string::npos) << c.message();
  c.advance(30);
  c.runAction("stop");
  EXPECT_EQ(c.poseCount(), 30u);
}

// ---- playback of the landmark source, status line ------------------------------------------

TEST(Controller, PauseStepLoopOfTheLandmarkSource) {
  Controller c;
  c.loadLandmarks(landmarkFile());
  const std::size_t n = c.sourceFrames();
  c.runAction("play on");
  EXPECT_TRUE(c.playing());
  c.runAction("pause");
  EXPECT_FALSE(c.playing());
  c.runAction("step");
  c.runAction("step 4");
  EXPECT_EQ(c.cursor(), 5u);
  EXPECT_NE(c.statusLine().find("landmarks hand.jsonl [5/" + std::to_string(n) + ", paused]"), std::string::npos)
      << c.statusLine();
  c.runAction("loop on");
  c.advance(n);  // wraps around
  EXPECT_EQ(c.cursor(), 5u);
  EXPECT_NE(c.statusLine().find("loop"), std::string::npos);
}

TEST(Controller, StatusLineNamesALiveSource) {
  Controller c;
  c.setLiveSource("vtest.avi", 10);
  EXPECT_NE(c.statusLine().find("source: vtest.avi"), std::string::npos) << c.statusLine();
  c.live_status = "video vtest.avi 12/795, camera 10.0 fps, tracker 41.0 fps";
  EXPECT_NE(c.statusLine().find("source: video vtest.avi 12/795, camera 10.0 fps"), std::string::npos);
  EXPECT_DOUBLE_EQ(c.sourceFps(), 10);
  capture::LandmarkFrame f = testdata::makeSequence().frames[0];
  c.runAction("capture continuous spatial");
  c.setJournalPath(tmpDir() / "live-status.dqj");
  EXPECT_FALSE(c.pushFrame(f));
  c.runAction("record");
  f.t += 0.1;
  EXPECT_TRUE(c.pushFrame(f));
  f.t += 1.5;
  EXPECT_TRUE(c.pushFrame(f));  // recording began at the frame before 'record': 1.6 s so far
  EXPECT_NE(c.statusLine().find("RECORDING 1.6 s"), std::string::npos) << c.statusLine();
  EXPECT_NE(c.statusLine().find("journal " + (tmpDir() / "live-status.dqj").string()), std::string::npos);
  EXPECT_THROW(c.setLiveSource("camera 1"), std::invalid_argument);  // not while recording
  c.runAction("stop");
}

// ---- the camera list -------------------------------------------------------------------------

TEST(Cameras, ListsVideoNodesWithTheirSysfsNames) {
  const fs::path dev = tmpDir() / "dev", sys = tmpDir() / "sys";
  fs::create_directories(dev);
  for (const char* f : {"video0", "video1", "video10", "video2", "videox", "vide", "null", "video-1"})
    std::ofstream(dev / f) << "";
  fs::create_directories(dev / "video3");  // a directory, not a device
  auto attr = [&](const char* node, const char* file, const char* text) {
    fs::create_directories(sys / node);
    std::ofstream(sys / node / file) << text;
  };
  attr("video0", "name", "Integrated Camera: Integrated C\n");
  attr("video0", "index", "0\n");
  attr("video1", "name", "Integrated Camera: Integrated C\n");
  attr("video1", "index", "1\n");  // the same camera's metadata node
  attr("video10", "name", "  USB Cam  \n");
  const auto cams = listCameras(dev, sys);
  ASSERT_EQ(cams.size(), 3u);
  EXPECT_EQ(cams[0].number, 0);
  EXPECT_EQ(cams[0].name, "Integrated Camera: Integrated C");
  EXPECT_EQ(cams[0].device, dev / "video0");
  EXPECT_EQ(cams[0].label(), "camera 0: Integrated Camera: Integrated C (" + (dev / "video0").string() + ")");
  EXPECT_EQ(cams[1].number, 2);
  EXPECT_EQ(cams[1].name, "");  // no sysfs entry
  EXPECT_EQ(cams[1].label(), "camera 2 (" + (dev / "video2").string() + ")");
  EXPECT_EQ(cams[2].number, 10);
  EXPECT_EQ(cams[2].name, "USB Cam");
}

TEST(Cameras, NoneFoundIsAnEmptyList) {
  EXPECT_TRUE(listCameras(tmpDir() / "no-such-dev", tmpDir() / "no-such-sys").empty());
  const fs::path empty = tmpDir() / "empty-dev";
  fs::create_directories(empty);
  EXPECT_TRUE(listCameras(empty, empty).empty());
  EXPECT_STREQ(kNoCamera, "no camera found");
}

TEST(ControllerJournal, RecoversAGestureStartedRecording) {
  // The gesture's frames before the start are journaled too: recovery replays the whole gesture.
  auto seq = testdata::makeSequence();
  for (int i = 0; i < 12; ++i) (*seq.frames[static_cast<std::size_t>(i)].right_hand)[capture::hand::kIndexTip] = {60.0 / 640, 50.0 / 480, 0};
  const std::size_t crashAt = 400;  // well after the 5 s countdown, no stop gesture yet
  const fs::path j = tmpDir() / "gesture.dqj";
  auto record = [&](Controller& c, std::size_t n) {
    c.setLandmarks({seq.frames.begin(), seq.frames.begin() + static_cast<std::ptrdiff_t>(n)}, "gesture");
    c.runAction("capture continuous spatial");
    c.runAction("record gesture");
    c.advance(n);
  };
  Controller truth;
  record(truth, crashAt);
  ASSERT_TRUE(truth.recording());
  truth.stopRecording();
  ASSERT_GT(truth.poseCount(), 100u);
  {
    Controller c;
    c.setJournalPath(j);
    record(c, crashAt);
  }
  Controller c;
  c.setJournalPath(j);
  ASSERT_TRUE(c.pendingRecovery());
  EXPECT_EQ(c.pendingRecovery()->frames, crashAt);
  c.recover();
  expectSamePoses(*c.capture(), *truth.capture());
  EXPECT_NEAR(c.capture()->tracks[0].poses.front().t, seq.frames[9].t + 5.0, 2.0 / 30);
}

// ---- the camera frame C, the camera, the depth readout, the quality report (issue 12) -------

namespace {
using testdata::metricHand;
using testdata::movingAt;
using testdata::stillAt;
using testdata::trueDepth;

void writeText(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }
}  // namespace

TEST(ControllerCameraFrame, FrameFovAndCalibrationCommands) {
  Controller c;
  EXPECT_EQ(c.frameSetting(), FrameSetting::kAuto);
  EXPECT_DOUBLE_EQ(c.fov(), capture::kDefaultHorizontalFovDeg);
  c.runAction("frame camera");
  EXPECT_EQ(c.frameSetting(), FrameSetting::kCamera);
  c.runAction("frame pixels");
  EXPECT_EQ(c.frameSetting(), FrameSetting::kPixels);
  c.runAction("frame auto");
  EXPECT_THROW(c.runAction("frame metres"), std::invalid_argument);
  EXPECT_THROW(c.runAction("fov 0"), std::invalid_argument);
  EXPECT_THROW(c.runAction("fov 180"), std::invalid_argument);
  EXPECT_THROW(c.runAction("fov wide"), std::invalid_argument);
  c.runAction("fov 75");
  EXPECT_DOUBLE_EQ(c.fov(), 75);
  EXPECT_NEAR(capture::horizontalFovDeg(c.intrinsicsFor(640, 480)), 75, 1e-9);
  EXPECT_EQ(c.intrinsicsFor(640, 480).source, "fov 75 deg");

  // A malformed calibration file: a clear error naming the file; nothing changes.
  const fs::path bad = tmpDir() / "bad_calibration.yaml";
  writeText(bad, "dqmotion_calibration: 1\nimage_width: 640\nfx: [oops\n");
  try {
    c.runAction("calibration " + bad.string());
    FAIL() << "a malformed calibration file was accepted";
  } catch (const io::ParseError& e) {
    EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
  }
  EXPECT_TRUE(c.calibrationPath().empty());
  EXPECT_EQ(c.intrinsicsFor(640, 480).source, "fov 75 deg");
  EXPECT_THROW(c.runAction("calibration " + (tmpDir() / "no_such.yaml").string()), io::ParseError);

  // A good one (640x480): scaled to another size of the same aspect ratio; another aspect ratio
  // is a ParseError naming both sizes.
  io::CalibrationRecord r;
  r.intrinsics = capture::intrinsicsFromFov(640, 480, 62);
  r.intrinsics.cx = 322;
  r.rms_px = 0.3;
  r.views = 12;
  const fs::path good = tmpDir() / "camera.yaml";
  io::writeCalibrationFile(good, r);
  c.runAction("calibration " + good.string());
  EXPECT_EQ(c.calibrationPath(), good);
  EXPECT_NE(c.message().find("calibration " + good.string()), std::string::npos) << c.message();
  const auto k2 = c.intrinsicsFor(1280, 960);
  EXPECT_NEAR(k2.cx, 644, 1e-9);
  try {
    (void)c.intrinsicsFor(1280, 720);
    FAIL() << "intrinsics for another aspect ratio were accepted";
  } catch (const io::ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("640x480"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("1280x720"), std::string::npos) << e.what();
  }
  c.runAction("calibration none");
  EXPECT_TRUE(c.calibrationPath().empty());

  // With a 1280x720 source loaded, the 640x480 calibration is refused at once, and a recording
  // in C with it would be too.
  const auto k720 = capture::intrinsicsFromFov(1280, 720, 60);
  c.setLandmarks(metricHand(k720, 10, stillAt), "hd.jsonl");
  EXPECT_THROW(c.loadCalibration(good), io::ParseError);
  EXPECT_TRUE(c.calibrationPath().empty());
  c.runAction("capture continuous spatial");
  EXPECT_EQ(c.framePlan().frame, capture::PoseFrame::kCamera);
  EXPECT_TRUE(c.framePlan().problem.empty()) << c.framePlan().problem;
  c.runAction("capture continuous planar");
  EXPECT_EQ(c.framePlan().frame, capture::PoseFrame::kPixels);  // planar stays in px
}

TEST(ControllerCameraFrame, AutoIsPixelsForLandmarksWithoutWorldLandmarks) {
  Controller c;
  c.loadLandmarks(landmarkFile());  // the synthetic hand of W: no world landmarks
  EXPECT_NE(c.message().find("no world landmarks"), std::string::npos) << c.message();
  c.runAction("capture continuous spatial");
  const FramePlan plan = c.framePlan();
  EXPECT_EQ(plan.frame, capture::PoseFrame::kPixels);
  EXPECT_NE(plan.note.find("no world landmarks"), std::string::npos);
  // Asked for explicitly, the camera frame is refused with the reason.
  c.runAction("frame camera");
  try {
    c.runAction("record");
    FAIL() << "recording in C without world landmarks started";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("world landmarks"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(c.recording());
  c.runAction("frame auto");
  c.runAction("record-all");
  EXPECT_EQ(c.capture()->frame, capture::PoseFrame::kPixels);
  EXPECT_EQ(c.units(), "px");
  // The depth readout says why it has no depth.
  ASSERT_EQ(c.depthReadout().size(), 1u);
  EXPECT_FALSE(c.depthReadout()[0].depth);
  EXPECT_NE(c.statusLine().find("depth right hand: no world landmarks"), std::string::npos) << c.statusLine();
}

TEST(ControllerCameraFrame, RecordingInTheCameraFrameIsInMetres) {
  const auto k = capture::intrinsicsFromFov(640, 480, 60);
  Controller c;
  c.setLandmarks(metricHand(k, 90, movingAt), "metric.jsonl");
  c.runAction("capture continuous spatial");
  c.runAction("record-all");
  ASSERT_NE(c.capture(), nullptr);
  EXPECT_EQ(c.capture()->frame, capture::PoseFrame::kCamera);
  ASSERT_TRUE(c.capture()->camera);
  EXPECT_EQ(c.capture()->camera->source, "fov 60 deg (default)");
  EXPECT_EQ(c.units(), "m");
  EXPECT_NE(c.message().find("in frame C (m)"), std::string::npos) << c.message();
  EXPECT_NE(c.statusLine().find("(frame C, m)"), std::string::npos) << c.statusLine();
  const auto& poses = c.capture()->tracks.at(0).poses;
  ASSERT_EQ(poses.size(), 90u);
  for (const auto& p : poses) {
    const Vec3 d = rigidFromDualQuat(p.pose).d;
    EXPECT_NEAR(-d.z(), trueDepth(movingAt(p.t)), 1e-6) << p.t;  // noise-free: PnP is exact
  }
  // The quality report: frames and the hand's line, in metres.
  ASSERT_GE(c.qualityReport().size(), 2u);
  EXPECT_EQ(c.qualityReport()[0], "frames: 90 read, 90 recorded, 90 tracked");
  EXPECT_NE(c.qualityReport()[1].find("right hand: seen in 90 of 90 frames (100%), distance 0."), std::string::npos)
      << c.qualityReport()[1];
  EXPECT_TRUE(c.identitySplits().empty());
  // The plots and the 3D view are in metres too.
  const auto lines = c.plotLines();
  ASSERT_FALSE(lines.empty());
  for (double z : lines[0].v[2]) EXPECT_LT(z, -0.3);
  // An export says that its poses are in C, in metres (io's header lines cannot say so yet).
  c.runAction("export-captured " + (tmpDir() / "metric.csv").string());
  EXPECT_NE(c.message().find("in frame C (metres, camera fov 60 deg (default))"), std::string::npos)
      << c.message();
  const auto back = io::readTracks(tmpDir() / "metric.csv");
  EXPECT_EQ(back.frame, capture::PoseFrame::kCamera) << "the file says its frame and units";
  ASSERT_EQ(back.tracks.at(0).present(), 90u);
  EXPECT_LT(rigidFromDualQuat(back.tracks[0].presentPoses()[0]).d.z(), -0.3);
  // The same frames in W when asked for.
  c.runAction("frame pixels");
  c.runAction("rewind");
  c.runAction("record-all");
  EXPECT_EQ(c.capture()->frame, capture::PoseFrame::kPixels);
  EXPECT_EQ(c.units(), "px");
  EXPECT_EQ(c.exportNote(), "");
}

TEST(ControllerCameraFrame, KeyPositionsInTheCameraFrameUseMetricThresholds) {
  const auto k = capture::intrinsicsFromFov(640, 480, 60);
  // Two 5 s pauses 0.1 m apart, 1 s between (read with the pixel defaults, 10 "px" = 10 m, they
  // would be one pause).
  auto at = [](double t) -> RigidTransform {
    const double e = std::clamp(t - 5.0, 0.0, 1.0);
    return {Mat3::Identity(), Vec3(-0.05 + 0.1 * e, 0.0, -0.6)};
  };
  Controller c;
  c.setLandmarks(metricHand(k, 330, at), "pauses.jsonl");
  c.runAction("capture key-position spatial");
  c.runAction("record-all");
  EXPECT_EQ(c.capture()->frame, capture::PoseFrame::kCamera);
  ASSERT_EQ(c.keyCount(), 2u);
  const auto& keys = c.capture()->tracks[0].key_positions;
  EXPECT_NEAR(rigidFromDualQuat(keys[1].pose).d.x() - rigidFromDualQuat(keys[0].pose).d.x(), 0.1, 1e-3);
}

TEST(ControllerCameraFrame, DepthReadoutIsTheHandsDistanceAndItsNoise) {
  const auto k = capture::intrinsicsFromFov(640, 480, 60);
  Controller c;
  EXPECT_TRUE(c.depthReadout().empty());
  c.setLandmarks(metricHand(k, 60, stillAt), "still.jsonl");
  c.runAction("frames 45");
  ASSERT_EQ(c.depthReadout().size(), 1u);
  const DepthReadout d = c.depthReadout()[0];
  EXPECT_EQ(d.part, capture::BodyPart::of(capture::Hand::kRight));
  ASSERT_TRUE(d.depth);
  EXPECT_NEAR(*d.depth, trueDepth(stillAt(0)), 1e-6);
  ASSERT_TRUE(d.noise);  // the last second: 30 or 31 frames at 30 fps
  EXPECT_LT(*d.noise, 1e-6);
  EXPECT_GE(d.samples, 30u);
  EXPECT_LE(d.samples, 31u);
  EXPECT_NE(c.statusLine().find("depth right hand 0.59"), std::string::npos) << c.statusLine();
  EXPECT_NE(c.depthLine().find(" m (noise 0.0000 m over 1 s)"), std::string::npos) << c.depthLine();
  // A narrower field of view: the same image is a farther hand (depth ~ the focal length).
  c.runAction("fov 40");
  c.runAction("rewind");
  c.runAction("frames 5");
  ASSERT_TRUE(c.depthReadout()[0].depth);
  const double ratio = *c.depthReadout()[0].depth / *d.depth;
  EXPECT_NEAR(ratio, std::tan(30 * M_PI / 180) / std::tan(20 * M_PI / 180), 0.1) << ratio;
  // A moving hand: the noise is the spread of its depth over the last second.
  Controller m;
  m.setLandmarks(metricHand(k, 60, movingAt), "moving.jsonl");
  m.runAction("frames 60");
  ASSERT_TRUE(m.depthReadout()[0].noise);
  EXPECT_GT(*m.depthReadout()[0].noise, 1e-3);
  EXPECT_NEAR(*m.depthReadout()[0].depth, trueDepth(movingAt(59 / 30.0)), 1e-6);
}

TEST(ControllerCameraFrame, DepthReadoutOfTheSelectedJoints) {
  const auto k = capture::intrinsicsFromFov(640, 480, 60);
  Controller c;
  c.setLandmarks(metricHand(k, 20, stillAt, /*body=*/true), "body.jsonl");
  c.runAction("capture joint spatial");
  c.runAction("select-joint right-hip");
  c.runAction("select-joint head");
  c.runAction("frames 10");
  ASSERT_EQ(c.depthReadout().size(), 2u);
  for (const auto& d : c.depthReadout()) {
    ASSERT_TRUE(d.depth) << capture::name(d.part) << ": " << d.problem;
    EXPECT_NEAR(*d.depth, 2.5, 0.15) << capture::name(d.part);
  }
  c.runAction("record-all");
  EXPECT_EQ(c.capture()->frame, capture::PoseFrame::kCamera);
  for (const auto& t : c.capture()->tracks)
    for (const auto& p : t.poses) EXPECT_LT(rigidFromDualQuat(p.pose).d.z(), -2.0);
}

TEST(ControllerCameraFrame, ASwitchOfPeopleIsAWarningAfterTheRecording) {
  auto frames = testdata::makeSequence().frames;
  // From frame 200 on "another person": every landmark 0.3 image widths to the left.
  for (std::size_t i = 200; i < frames.size(); ++i) {
    for (auto& l : *frames[i].pose) l.x -= 0.3;
    for (auto& l : *frames[i].right_hand) l.x -= 0.3;
  }
  Controller c;
  c.setLandmarks(frames, "two-people.jsonl");
  c.runAction("capture continuous planar");
  c.runAction("record-all");
  ASSERT_EQ(c.identitySplits().size(), 1u);
  EXPECT_EQ(c.identitySplits()[0].frame, 200);
  EXPECT_NE(c.message().find("WARNING: the tracker switched people 1 time during the recording (first at frame 200"),
            std::string::npos)
      << c.message();
  EXPECT_NE(c.statusLine().find("WARNING: the tracker switched people"), std::string::npos);
  EXPECT_EQ(c.qualityReport().back().rfind("WARNING: the tracker switched people", 0), 0u);
  // The capture holds the longest segment (segments_test.cpp): the report says which.
  EXPECT_EQ(c.qualityReport()[1], "identity splits: 1; segment 2 of 2 (longest): frames 200 to 641, 442 of 642 frames");
}

TEST(ControllerCameraFrame, ARecordingInCIsRecoveredInCFromItsJournal) {
  const auto k = capture::intrinsicsFromFov(640, 480, 60);
  const auto frames = metricHand(k, 60, movingAt);
  const fs::path j = tmpDir() / "camera-frame.dqj";
  std::vector<capture::PoseSample> truth;
  {
    Controller c;
    c.setJournalPath(j);
    c.setLandmarks(frames, "metric.jsonl");
    c.runAction("fov 55");
    c.runAction("capture continuous spatial");
    c.runAction("record");
    c.advance(40);
    ASSERT_TRUE(c.recording());
  }  // dropped mid-recording
  Controller c;
  c.setJournalPath(j);
  ASSERT_TRUE(c.pendingRecovery());
  c.recover();
  ASSERT_NE(c.capture(), nullptr);
  EXPECT_EQ(c.capture()->frame, capture::PoseFrame::kCamera);
  ASSERT_TRUE(c.capture()->camera);
  EXPECT_EQ(c.capture()->camera->source, "fov 55 deg");
  ASSERT_EQ(c.capture()->tracks.at(0).poses.size(), 40u);
  EXPECT_EQ(c.capture()->frames, 40u);
  for (const auto& p : c.capture()->tracks[0].poses) EXPECT_LT(rigidFromDualQuat(p.pose).d.z(), -0.3);
  c.discardRecovery();
}

TEST(ControllerCameraFrame, LiveSmoothingInCSteadiesTheDepthOfAStillHand) {
  const auto k = capture::intrinsicsFromFov(640, 480, 60);
  auto frames = metricHand(k, 90, stillAt);  // a still hand: what the filter changes is the jitter
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0, 0.5 / 640);  // 0.5 px of landmark jitter
  for (auto& f : frames)
    for (auto& l : *f.right_hand) {
      l.x += g(rng);
      l.y += g(rng);
    }
  auto record = [&](bool smooth) {
    Controller c;
    c.setLandmarks(frames, "jitter.jsonl");
    c.runAction(smooth ? "smooth on" : "smooth off");
    c.runAction("capture continuous spatial");
    c.runAction("record-all");
    EXPECT_EQ(c.capture()->frame, capture::PoseFrame::kCamera);
    return c.capture()->tracks.at(0).poses;
  };
  const auto raw = record(false), smooth = record(true);
  ASSERT_EQ(raw.size(), smooth.size());
  // The metric filter (1 px read as 1 mm) moves the poses by millimetres, not by metres.
  double rawErr = 0, smoothErr = 0, maxShift = 0;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const double truth = trueDepth(stillAt(raw[i].t));
    rawErr += std::abs(-rigidFromDualQuat(raw[i].pose).d.z() - truth);
    smoothErr += std::abs(-rigidFromDualQuat(smooth[i].pose).d.z() - truth);
    maxShift = std::max(maxShift, (rigidFromDualQuat(raw[i].pose).d - rigidFromDualQuat(smooth[i].pose).d).norm());
  }
  EXPECT_GT(maxShift, 1e-4);
  EXPECT_LT(maxShift, 0.05);
  EXPECT_LT(smoothErr, 0.8 * rawErr);  // jittery depth is steadier smoothed
}

// ---- the video pane's overlay: skeleton lines and the countdown digit (issue 15) ----------------

TEST(VideoOverlay, SkeletonSegmentsBetweenSeenLandmarks) {
  VideoOverlay o;
  EXPECT_TRUE(videoPoseSegments(o).empty());  // no body
  for (int i = 0; i < 33; ++i) o.pose.push_back({10.0 * i, 5.0 * i});
  const auto all = videoPoseSegments(o);  // no visibilities: every connection
  EXPECT_EQ(all.size(), 35u);              // MediaPipe's POSE_CONNECTIONS
  // Shoulder to shoulder (11-12) is one of them, between those landmarks' points.
  bool shoulders = false;
  for (const auto& s : all) shoulders = shoulders || (s[0] == o.pose[11] && s[1] == o.pose[12]);
  EXPECT_TRUE(shoulders);
  // Landmarks not seen (visibility < 0.5: the legs out of the picture) drop their segments.
  o.pose_visibility.assign(33, 1.0);
  for (int i = 25; i < 33; ++i) o.pose_visibility[static_cast<std::size_t>(i)] = 0.1;
  const auto seen = videoPoseSegments(o);
  EXPECT_EQ(seen.size(), 35u - 10u);  // 25..32 touch 10 connections (23-25, 24-26 and the 8 below)
  for (const auto& s : seen)
    for (const auto& p : s) EXPECT_LT(p[0], 250.0);  // no landmark from 25 on
  o.pose.pop_back();
  EXPECT_TRUE(videoPoseSegments(o).empty());  // not a whole body
}

TEST(VideoOverlay, CountdownDigitLargeAndCentredInTheCircle) {
  VideoOverlay o;
  o.show_circle = true;
  o.cx = 500;
  o.cy = 120;
  o.r = 60;
  o.phase = "waiting";
  EXPECT_FALSE(countdownDigit(o));
  o.phase = "countdown";
  o.seconds_left = 4.2;
  const auto d = countdownDigit(o);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->text, "5");  // whole seconds left, rounded up
  EXPECT_EQ(d->cx, 500);    // the circle's centre, not the picture's
  EXPECT_EQ(d->cy, 120);
  EXPECT_NEAR(d->height, 1.4 * 60, 1e-12);  // large: the digit's glyph about one radius tall
  o.seconds_left = 0.01;
  EXPECT_EQ(countdownDigit(o)->text, "1");
  o.seconds_left = std::nan("");
  EXPECT_EQ(countdownDigit(o)->text, "1");
  o.r = 0;
  EXPECT_FALSE(countdownDigit(o));
  o.r = 60;
  o.show_circle = false;
  EXPECT_FALSE(countdownDigit(o));
}

TEST(VideoOverlay, ControllerCarriesTheLandmarksVisibility) {
  Controller c;
  c.setLandmarks(studio::testdata::makeSequence().frames, "synthetic");
  c.runAction("frames 3");  // the overlay shows the frame played
  const VideoOverlay o = c.videoOverlay();
  ASSERT_EQ(o.pose.size(), 33u);
  EXPECT_EQ(o.pose_visibility.size(), o.pose.size());
  EXPECT_FALSE(videoPoseSegments(o).empty());
}
