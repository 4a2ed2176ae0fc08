// The controller's collaborators on their own (issue 17 item 5): the script table, the playback,
// the motion cache and the views as functions; and what the controller does through them.
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/paper_tables.hpp"
#include "common/scratch_dir.hpp"
#include "controller.hpp"
#include "dqm/io/convert.hpp"
#include "motion_cache.hpp"
#include "playback.hpp"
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
    ASSERT_GT(layer.limbLength, 0.1);  // metres: an upper arm
    for (const auto& p : layer.poses) {
      const auto px = c.camera.project(p.d + p.R * Vec3(0, -layer.limbLength, 0), 640, 480);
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
