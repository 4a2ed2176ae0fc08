// The controller's collaborators on their own (issue 17 item 5): the script table, the playback,
// the motion cache, the recording session and the views as functions; and what the controller
// does through them.
#include <gtest/gtest.h>

#include <filesystem>
#include <cmath>
#include <map>
#include <utility>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/paper_tables.hpp"
#include "common/scratch_dir.hpp"
#include "controller.hpp"
#include "depth_meter.hpp"
#include "dqm/capture/camera_model.hpp"
#include "dqm/io/landmarks_jsonl.hpp"
#include "dqm/io/convert.hpp"
#include "dqm/io/error.hpp"
#include "dqm/io/journal.hpp"
#include "motion_cache.hpp"
#include "playback.hpp"
#include "recording_session.hpp"
#include "script_actions.hpp"
#include "studio/synthetic_landmarks.hpp"
#include "views.hpp"

namespace fs = std::filesystem;
using namespace dqm;
using namespace dqm::studio;

namespace {
std::vector<capture::LandmarkFrame> frames(std::size_t n) {
  auto all = testdata::makeSequence().frames;
  all.resize(std::min(n, all.size()));
  return all;
}
}  // namespace

// add replaces, insert puts an action in front of the one before (or of nothing), words and
// comments are split as the script's lines are, and unknown names are refused by the caller.
TEST(ScriptActions, AddReplacesInsertWrapsAndLinesSplit) {
  ScriptActions A;
  std::vector<std::string> log;
  A.add("play", [&](const ScriptWords& w) { log.push_back("landmarks " + (w.size() > 1 ? w[1] : "")); });
  EXPECT_TRUE(A.run({"play", "on"}));
  bool live = true;
  A.insert("play", [&](const ScriptWords& w, const ScriptActions::Action& before) {
    if (!live) return before(w);
    log.push_back("live");
  });
  EXPECT_TRUE(A.run({"play"}));
  live = false;
  EXPECT_TRUE(A.run({"play", "off"}));
  A.insert("new", [&](const ScriptWords& w, const ScriptActions::Action& before) {
    before(w);  // nothing before: a no-op
    log.push_back("new");
  });
  EXPECT_TRUE(A.run({"new"}));
  EXPECT_FALSE(A.run({"nothing"}));
  EXPECT_FALSE(A.run({}));
  EXPECT_EQ(log, (std::vector<std::string>{"landmarks on", "live", "landmarks off", "new"}));
  A.add("play", [&](const ScriptWords&) { log.push_back("replaced"); });
  EXPECT_TRUE(A.run({"play"}));
  EXPECT_EQ(log.back(), "replaced");

  EXPECT_EQ(scriptWords("  motion  bspline 3 # a comment"), (ScriptWords{"motion", "bspline", "3"}));
  EXPECT_TRUE(scriptWords("# only a comment").empty());
  EXPECT_THROW(needArguments({"fov"}, 1), std::invalid_argument);
  EXPECT_NO_THROW(needArguments({"fov", "60"}, 1));
  EXPECT_EQ(scriptInt("-3", "n"), -3);
  EXPECT_THROW(scriptInt("3.5", "n"), std::invalid_argument);
  EXPECT_THROW(scriptDouble("inf", "x"), std::invalid_argument);
  EXPECT_TRUE(scriptOnOff("yes"));
  EXPECT_FALSE(scriptOnOff("0"));
  EXPECT_THROW(scriptOnOff("maybe"), std::invalid_argument);
}

// The controller's table and the shell's are one: an action the shell adds is run by runAction,
// and an unknown one names itself.
TEST(ScriptActions, TheShellsActionsJoinTheControllers) {
  Controller c;
  int screenshots = 0;
  c.scriptActions().add("screenshot", [&](const ScriptWords&) { ++screenshots; });
  c.runAction("screenshot out.png");
  EXPECT_EQ(screenshots, 1);
  c.runAction("fov 70");
  EXPECT_DOUBLE_EQ(c.fov(), 70);
  try {
    c.runAction("fly away");
    FAIL() << "an unknown action ran";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown action 'fly'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(c.runAction("fov"), std::invalid_argument);
}

// The cursor walks the frames once, or round again when looping and allowed; rewinding forgets
// what was delivered; a live source has no frames and its own fps.
TEST(Playback, NextLoopsOnlyWhenAskedAndAllowed) {
  Playback p;
  p.openFrames(frames(3), "three.jsonl");
  EXPECT_EQ(p.name(), "three.jsonl");
  EXPECT_FALSE(p.live());
  std::size_t n = 0;
  while (const auto* f = p.next(true)) {
    p.deliver(*f);
    ++n;
  }
  EXPECT_EQ(n, 3u);
  EXPECT_EQ(p.delivered().size(), 3u);
  EXPECT_EQ(p.current()->frame, p.frames().back().frame);
  EXPECT_EQ(p.atCursor(), nullptr);
  p.setLoop(true);
  EXPECT_EQ(p.next(false), nullptr);  // a recording never loops
  const auto* again = p.next(true);
  ASSERT_NE(again, nullptr);
  EXPECT_EQ(again->frame, p.frames().front().frame);
  p.rewind();
  EXPECT_EQ(p.cursor(), 0u);
  EXPECT_TRUE(p.delivered().empty());
  EXPECT_EQ(p.current(), nullptr);
  EXPECT_GT(p.fps(), 0);
  p.openLive("camera 0", 25);
  EXPECT_TRUE(p.live());
  EXPECT_TRUE(p.frames().empty());
  EXPECT_EQ(p.next(true), nullptr);
  EXPECT_DOUBLE_EQ(p.fps(), 25);
}

// The cache designs again exactly when an input changed, and its motions are designMotion's.
TEST(MotionCache, DesignsAgainOnlyWhenAnInputChanged) {
  Controller c;
  c.importFile(dqm::testing::paperTable("table_3_1_planar.csv"));
  ASSERT_NE(c.capture(), nullptr);
  MotionInputs in;
  in.capture = c.capture();
  in.choices = defaultMotionChoices();
  in.choices[static_cast<std::size_t>(MotionType::kBSplineApprox)].enabled = true;
  in.samples = 21;
  MotionCache cache;
  const auto* first = &cache.motions(in);
  ASSERT_EQ(first->size(), c.capture()->tracks.size());
  const DesignedMotion direct =
      designMotion(*c.capture(), 0, MotionType::kBSplineApprox, in.choices[static_cast<std::size_t>(MotionType::kBSplineApprox)],
                   21, true);
  ASSERT_TRUE(direct.error.empty()) << direct.error;
  ASSERT_EQ((*first)[0].samples.size(), 21u);
  for (std::size_t k = 0; k < 21; ++k)
    EXPECT_EQ((*first)[0].samples[k].array(), direct.samples[k].array());
  EXPECT_EQ((*first)[0].label, direct.label);
  const DualQuaternion before = (*first)[0].samples[5];
  // the same inputs: the same motions, not designed again (the samples are left as they are)
  const_cast<std::vector<DesignedMotion>&>(*first)[0].samples[5] = DualQuaternion();
  EXPECT_EQ(cache.motions(in)[0].samples[5].array(), DualQuaternion().array());
  // any change designs again: samples, choices, edits, timing, invalidate()
  in.samples = 22;
  EXPECT_EQ(cache.motions(in)[0].samples.size(), 22u);
  in.choices[static_cast<std::size_t>(MotionType::kScrew)].enabled = true;
  EXPECT_EQ(cache.motions(in).size(), 2 * c.capture()->tracks.size());
  in.samples = 21;
  in.choices[static_cast<std::size_t>(MotionType::kScrew)].enabled = false;
  EXPECT_EQ(cache.motions(in)[0].samples[5].array(), before.array());
  const_cast<std::vector<DesignedMotion>&>(cache.motions(in))[0].samples[5] = DualQuaternion();
  ++in.edits;
  EXPECT_EQ(cache.motions(in)[0].samples[5].array(), before.array());
  const_cast<std::vector<DesignedMotion>&>(cache.motions(in))[0].samples[5] = DualQuaternion();
  cache.invalidate();
  EXPECT_EQ(cache.motions(in)[0].samples[5].array(), before.array());
  in.capture = nullptr;
  EXPECT_TRUE(cache.motions(in).empty());
}

// A degree its key positions cannot carry is refused with its reason, not lowered.
TEST(MotionCache, ARefusedDegreeSaysWhy) {
  Controller c;
  c.importFile(dqm::testing::paperTable("table_3_1_planar.csv"));
  MotionChoice choice = defaultMotionChoices()[static_cast<std::size_t>(MotionType::kBSplineApprox)];
  choice.enabled = true;
  choice.spec.degree = 40;
  const DesignedMotion d = designMotion(*c.capture(), 0, MotionType::kBSplineApprox, choice, 11, true);
  EXPECT_NE(d.error.find("degree 40 refused"), std::string::npos) << d.error;
  EXPECT_TRUE(d.samples.empty());
}

// The views are functions of what they are given: the controller's scenes are the functions'
// (and the selection figure's parts are the ones the click finds).
TEST(Views, TheControllersViewsAreTheFunctionsOfItsState) {
  Controller c;
  c.setLandmarks(frames(40), "seq.jsonl");
  c.advance(40);
  const render::Scene mine = c.skeletonScene();
  std::set<capture::Joint> joints;
  std::set<capture::Limb> limbs;
  const render::Scene theirs = views::skeletonScene(c.currentFrame(), {}, {CaptureType::kNone, joints, limbs}, false);
  ASSERT_EQ(mine.layers.size(), theirs.layers.size());
  EXPECT_EQ(mine.lines.size(), theirs.lines.size());
  for (std::size_t i = 0; i < mine.layers.size(); ++i) EXPECT_EQ(mine.layers[i].poses.size(), theirs.layers[i].poses.size());
  EXPECT_EQ(views::skeletonScene(nullptr, {}, {CaptureType::kNone, joints, limbs}, false).layers.size(), 0u);
  // the overlay of no frame: the default size, idle
  const VideoOverlay none = views::videoOverlay(nullptr, nullptr);
  EXPECT_EQ(none.width, 640);
  EXPECT_EQ(none.phase, "idle");
  EXPECT_EQ(c.videoOverlay().pose.size(), views::videoOverlay(c.currentFrame(), nullptr).pose.size());
  // the figure: every joint and limb once; a click on a joint's dot finds that joint
  const auto figure = views::selectionFigure({CaptureType::kJoint, joints, limbs});
  EXPECT_EQ(figure.size(), capture::allJoints().size() + capture::allLimbs().size());
  for (const FigureItem& item : figure)
    if (item.part.kind == capture::PartKind::kJoint) {
      const auto hit = views::figurePartAt(CaptureType::kJoint, item.u0, item.v0, 0.01);
      ASSERT_TRUE(hit.has_value());
      EXPECT_EQ(*hit, item.part);
    }
  EXPECT_FALSE(views::figurePartAt(CaptureType::kContinuous, 0.5, 0.1, 0.2).has_value());
  // plots of no track: none
  EXPECT_TRUE(views::plotLines(nullptr, 0, {}).empty());
}

// Opening a session ends a live source, as opening a landmark file does (the shell then closes
// its camera or video).
TEST(Controller, OpeningASessionEndsALiveSource) {
  const fs::path dir = dqm::testing::scratchDir("collaborators_test");
  Controller c;
  c.importFile(dqm::testing::paperTable("table_3_1_planar.csv"));
  c.saveSession(dir / "s.json");
  Controller d;
  d.setLiveSource("camera 0", 30);
  ASSERT_TRUE(d.liveSource());
  d.openSession(dir / "s.json");
  EXPECT_FALSE(d.liveSource());
  EXPECT_NE(d.capture(), nullptr);
}

// "Reset To Original Position" frames what is drawn, as the CLI's figures do: a limb capture's
// poses are its parent joint (an arm raised: the shoulder, still), its cylinders reach a limb's
// length beyond; every cylinder's far end is in the picture.
TEST(Controller, ResetViewFramesTheLimbsCylindersNotOnlyTheirJoint) {
  Controller c;
  c.loadLandmarks(fs::path(DQM_DATA_DIR) / "landmarks" / "arm_raise.jsonl");
  c.setCaptureType(CaptureType::kLimb);
  c.setSpace(capture::Space::kSpatial);
  c.toggleLimb(capture::Limb::kRightUpperArm);
  c.recordAll();
  c.view.object = true;
  c.resetView(render::View::kFront, 4.0 / 3.0);
  const render::Scene s = c.motionScene();
  std::size_t ends = 0;
  for (const auto& layer : s.layers) {
    if (layer.glyph != render::Glyph::kCylinder) continue;
    ASSERT_GT(layer.limb_length, 0.1);  // metres: an upper arm
    for (const auto& p : layer.poses) {
      const auto px = c.camera.project(p.d + p.R * Vec3(0, -layer.limb_length, 0), 640, 480);
      ASSERT_TRUE(px.has_value());
      EXPECT_GE(px->x(), 0);
      EXPECT_LE(px->x(), 640);
      EXPECT_GE(px->y(), 0);
      EXPECT_LE(px->y(), 480);
      ++ends;
    }
  }
  EXPECT_GT(ends, 10u);
}

namespace {
/// The journal meta a recording of `opt` needs for its replay (the streams are its parts).
io::JournalMeta metaOf(const capture::RecorderOptions& opt) {
  io::JournalMeta meta;
  meta.mode = std::string(capture::toString(opt.mode.space));
  for (const auto& p : opt.mode.parts) meta.streams.push_back(capture::slug(p));
  meta.width = 640;
  meta.height = 480;
  return meta;
}
void expectSamePoses(const capture::Capture& a, const capture::Capture& b) {
  ASSERT_EQ(a.tracks.size(), b.tracks.size());
  for (std::size_t i = 0; i < a.tracks.size(); ++i) {
    ASSERT_EQ(a.tracks[i].poses.size(), b.tracks[i].poses.size()) << i;
    ASSERT_EQ(a.tracks[i].key_positions.size(), b.tracks[i].key_positions.size()) << i;
    for (std::size_t k = 0; k < a.tracks[i].poses.size(); ++k) {
      EXPECT_EQ(a.tracks[i].poses[k].t, b.tracks[i].poses[k].t);
      EXPECT_EQ(a.tracks[i].poses[k].pose.array(), b.tracks[i].poses[k].pose.array()) << k;
    }
  }
  EXPECT_EQ(a.t_start, b.t_start);
  EXPECT_EQ(a.t_stop, b.t_stop);
  EXPECT_EQ(a.frames, b.frames);
}
}  // namespace

// A recording session records what a plain recorder records, keeps the frames it recorded, and
// its journal, replayed as a recovery does, gives the same capture again; the journal of a
// finished recording is removed.
TEST(RecordingSession, RecordsWhatTheRecorderRecordsAndItsJournalReplaysToTheSame) {
  // the frames from the start on (the studio pushes the source's frames from its cursor)
  auto all = frames(160);
  ASSERT_GT(all.size(), 110u);
  all.erase(all.begin(), all.begin() + 10);
  capture::RecorderOptions opt;
  opt.mode = capture::CaptureMode::hand(capture::Hand::kRight, capture::Space::kSpatial, true);
  opt.control = capture::StartStop::kCommand;
  const double t0 = all.front().t;

  capture::Recorder plain(opt);
  plain.start(t0);
  for (const auto& f : all) plain.push(f);
  plain.stop(all.back().t);

  const fs::path journal = dqm::testing::scratchDir("collaborators_test") / "session.dqj";
  RecordingSession s;
  s.journal().setPath(journal);
  EXPECT_THROW((void)s.stop(0), std::invalid_argument);  // not recording
  std::string message;
  s.start(opt, t0, metaOf(opt), message);
  ASSERT_TRUE(s.active());
  EXPECT_FALSE(s.waitingForGesture());
  EXPECT_TRUE(s.journal().writing()) << message;
  std::size_t recorded = 0;
  for (const auto& f : all) recorded += s.push(f, message).recorded ? 1 : 0;
  ASSERT_NE(s.recorder(), nullptr);
  s.journal().sync(message);

  // the journal as a crash leaves it, replayed as the recovery does
  bool placedAgain = false;
  const FinishedRecording replayed = RecordingSession::replay(io::replayJournal(journal), opt, t0, placedAgain);
  EXPECT_TRUE(placedAgain);  // frame W: always pushed through the recorder again

  const FinishedRecording done = s.stop(all.back().t);
  EXPECT_FALSE(s.active());
  EXPECT_EQ(s.recorder(), nullptr);
  expectSamePoses(done.capture, plain.capture());
  ASSERT_FALSE(done.capture.tracks[0].key_positions.empty());  // the sequence pauses
  EXPECT_EQ(done.frames.size(), recorded);
  EXPECT_EQ(done.frames.front().t, t0);
  EXPECT_TRUE(done.splits.empty());  // one person
  EXPECT_EQ(done.options.mode.parts, opt.mode.parts);
  expectSamePoses(replayed.capture, done.capture);
  EXPECT_EQ(replayed.frames.size(), done.frames.size());

  EXPECT_TRUE(fs::exists(journal));
  s.closeJournal(all.back().t, message);
  EXPECT_FALSE(fs::exists(journal)) << message;  // a finished recording leaves no journal

  // abandoned: no result, nothing recorded any more
  s.start(opt, t0, metaOf(opt), message);
  s.abandon();
  EXPECT_FALSE(s.active());
  EXPECT_FALSE(s.push(all[20], message).recorded);
}

// The camera of a recording in C goes into the journal's meta and comes back exactly; intrinsics
// that cannot be used are a parse error naming the journal.
TEST(RecordingSession, TheCameraRoundTripsThroughTheJournalMeta) {
  capture::CameraIntrinsics k;
  k.fx = 612.3456789012345;
  k.fy = 611.1;
  k.cx = 319.75;
  k.cy = 240.125;
  k.k1 = -0.123456789;
  k.k2 = 0.0456;
  k.p1 = 1e-4;
  k.p2 = -2e-4;
  k.k3 = 0.001;
  k.width = 640;
  k.height = 480;
  k.source = "calibration.yaml";
  std::map<std::string, std::string> extra;
  RecordingSession::writeCamera(k, extra);
  auto get = [&](const std::string& key) { return extra.at(key); };
  const capture::CameraIntrinsics back = RecordingSession::readCamera(get, "j.dqj");
  EXPECT_EQ(back.fx, k.fx);
  EXPECT_EQ(back.fy, k.fy);
  EXPECT_EQ(back.cx, k.cx);
  EXPECT_EQ(back.cy, k.cy);
  EXPECT_EQ(back.k1, k.k1);
  EXPECT_EQ(back.k2, k.k2);
  EXPECT_EQ(back.p1, k.p1);
  EXPECT_EQ(back.p2, k.p2);
  EXPECT_EQ(back.k3, k.k3);
  EXPECT_EQ(back.width, k.width);
  EXPECT_EQ(back.height, k.height);
  EXPECT_EQ(back.source, k.source);
  extra["camera_fx"] = "-5";
  EXPECT_THROW((void)RecordingSession::readCamera(get, "j.dqj"), io::ParseError);
  extra["camera_fx"] = "many";
  EXPECT_THROW((void)RecordingSession::readCamera(get, "j.dqj"), std::invalid_argument);
}

// The depth meter on the built-in recording (world landmarks, frame C): each frame's depth of the
// right hand is -z of its pose placed in C, the noise is the sample standard deviation of the
// depths of the last second (computed here again from the depths it gave), a frame earlier than
// the last starts a new second, and the controller shows what the meter says.
TEST(DepthMeter, DepthsAndTheLastSecondsNoiseOfTheBuiltInRecording) {
  const auto frames = io::readLandmarksJsonl(std::string(DQM_DATA_DIR) + "/landmarks/arm_raise.jsonl");
  ASSERT_GT(frames.size(), 40u);
  const std::vector<capture::BodyPart> parts = {capture::BodyPart::of(capture::Hand::kRight)};
  auto fov60 = [](int w, int h) { return capture::intrinsicsFromFov(w, h, 60); };
  DepthMeter meter;
  std::vector<std::pair<double, double>> seen;  // (t, depth)
  for (const auto& f : frames) {
    meter.update(f, parts, fov60);
    ASSERT_EQ(meter.readout().size(), 1u);
    const DepthReadout& d = meter.readout()[0];
    EXPECT_EQ(d.part, parts[0]);
    ASSERT_TRUE(d.depth.has_value()) << d.problem;
    EXPECT_GT(*d.depth, 0.5);  // in front of the camera, metres
    EXPECT_LT(*d.depth, 5.0);
    seen.emplace_back(f.t, *d.depth);
    std::vector<double> last;
    for (const auto& [t, z] : seen)
      if (t >= f.t - 1.0) last.push_back(z);
    EXPECT_EQ(d.samples, last.size());
    if (last.size() >= 3) {
      double mean = 0, ss = 0;
      for (double z : last) mean += z / static_cast<double>(last.size());
      for (double z : last) ss += (z - mean) * (z - mean);
      ASSERT_TRUE(d.noise.has_value());
      EXPECT_NEAR(*d.noise, std::sqrt(ss / static_cast<double>(last.size() - 1)), 1e-12);
    }
  }
  EXPECT_NE(meter.line().find("depth right hand "), std::string::npos) << meter.line();
  meter.update(frames.front(), parts, fov60);  // rewound: a new second
  EXPECT_EQ(meter.readout()[0].samples, 1u);
  EXPECT_FALSE(meter.readout()[0].noise.has_value());
  meter.reset();
  EXPECT_TRUE(meter.readout().empty());

  Controller c;
  c.setLandmarks(frames, "arm_raise");
  c.setCaptureType(CaptureType::kContinuous);
  c.advance(frames.size());
  DepthMeter again;
  for (const auto& f : frames) again.update(f, parts, fov60);
  ASSERT_EQ(c.depthReadout().size(), 1u);
  EXPECT_EQ(c.depthReadout()[0].depth, again.readout()[0].depth);
  EXPECT_EQ(c.depthLine(), again.line());
}
