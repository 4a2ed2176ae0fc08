// Tests of the viewer's JSON block and page (io/viewer.hpp): the JSON parses back (nlohmann, an
// independent parser) and carries every input, track, time, unit and pose exactly; the derived
// translation and rotation agree with geometry's rigidFromDualQuat; the built-in recording's
// skeleton goes in whole; inputs in different frames are reported; the page assembly (markers,
// base64 against RFC 4648's vectors, refusal of text that would end the inlined script).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

#include "common/random_poses.hpp"
#include "dqm/capture/body_parts.hpp"
#include "dqm/io/convert.hpp"
#include "dqm/io/paper_tables.hpp"
#include "dqm/io/viewer.hpp"

using namespace dqm;
using namespace dqm::io;
namespace fs = std::filesystem;
using nlohmann::json;
using dqm::test::randomPose;
using dqm::test::randomScale;

namespace {

PoseTrack randomTrack(std::mt19937_64& rng, const std::string& name, std::size_t n, bool withTimes) {
  PoseTrack t;
  t.name = name;
  t.setPart("right-hand");
  for (std::size_t k = 0; k < n; ++k) {
    if (withTimes) t.t.push_back(0.1 * static_cast<double>(k) + 1.0 / 3.0);
    t.frame.push_back(static_cast<std::int64_t>(k));
    if (k == 2)
      t.poses.emplace_back(std::nullopt);  // a gap
    else
      t.poses.emplace_back(randomScale(rng, randomPose(rng)));  // homogeneous, not unit
  }
  return t;
}

ViewerInput input(const std::string& name, capture::PoseFrame f, std::vector<PoseTrack> tracks) {
  ViewerInput in;
  in.name = name;
  in.set.frame = f;
  in.set.tracks = std::move(tracks);
  return in;
}

}  // namespace

TEST(Viewer, JsonParsesBackWithEveryTrackTimeUnitAndPose) {
  std::mt19937_64 rng(15);
  PoseTrack motion = randomTrack(rng, "right-hand-bspline-p3", 9, true);
  motion.motion = true;
  motion.what = "motion: bspline degree 3";
  motion.u.resize(9);
  for (std::size_t k = 0; k < 9; ++k) motion.u[k] = static_cast<double>(k) / 8.0;
  PoseTrack keys = randomTrack(rng, "right hand key positions", 4, false);
  keys.key_positions = true;
  const std::vector<ViewerInput> inputs = {
      input("session.json", capture::PoseFrame::kPixels, {randomTrack(rng, "right hand", 7, true), motion, keys})};
  const json j = json::parse(viewerJson(inputs, "a <title> & more"));
  EXPECT_EQ(j["schema"], "dqmotion-viewer");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["title"], "a <title> & more");
  EXPECT_EQ(j["frame"], "pixels");
  EXPECT_EQ(j["unit"], "px");
  EXPECT_TRUE(j["problems"].empty());
  ASSERT_EQ(j["inputs"].size(), 1u);
  const json& in = j["inputs"][0];
  EXPECT_EQ(in["unit"], "px");
  EXPECT_EQ(in["frame"], "pixels");
  ASSERT_EQ(in["tracks"].size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const PoseTrack& t = inputs[0].set.tracks[i];
    const json& jt = in["tracks"][i];
    EXPECT_EQ(jt["name"], t.name);
    EXPECT_EQ(jt["motion"], t.motion);
    EXPECT_EQ(jt["key_positions"], t.key_positions);
    ASSERT_EQ(jt["poses"].size(), t.poses.size());
    if (t.t.empty()) {
      EXPECT_TRUE(jt["t"].is_null());
    } else {
      ASSERT_EQ(jt["t"].size(), t.t.size());
      for (std::size_t k = 0; k < t.t.size(); ++k) EXPECT_EQ(jt["t"][k].get<double>(), t.t[k]);  // exact
    }
    for (std::size_t k = 0; k < t.poses.size(); ++k) {
      if (!t.poses[k]) {
        EXPECT_TRUE(jt["poses"][k].is_null());
        EXPECT_TRUE(jt["p"][k].is_null());
        EXPECT_TRUE(jt["r"][k].is_null());
        continue;
      }
      for (int c = 0; c < 8; ++c) EXPECT_EQ(jt["poses"][k][c].get<double>(), (*t.poses[k])[c]);  // scalar last, exact
      // p = d (math (2.8)), r: a unit quaternion of R; both against geometry's own conversion
      const RigidTransform T = rigidFromDualQuat(*t.poses[k]);
      for (int c = 0; c < 3; ++c) EXPECT_EQ(jt["p"][k][c].get<double>(), T.d[c]);
      const Quaternion q{jt["r"][k][0].get<double>(), jt["r"][k][1].get<double>(), jt["r"][k][2].get<double>(),
                         jt["r"][k][3].get<double>()};
      EXPECT_NEAR(q.norm(), 1.0, 1e-14);
      // R from the quaternion: entries of products of unit numbers, a few ulps each
      EXPECT_LT((rotationMatrix(q) - T.R).cwiseAbs().maxCoeff(), 1e-13);
    }
  }
  EXPECT_EQ(in["tracks"][1]["u"].size(), 9u);
  EXPECT_FALSE(in["tracks"][0].contains("u"));
  EXPECT_TRUE(in["skeleton"].is_null());
}

TEST(Viewer, StringsCannotEndTheScriptElement) {
  const auto in = input("x</script><!--.csv", capture::PoseFrame::kPixels, {});
  const std::string s = viewerJson({in}, "</script>");
  EXPECT_EQ(s.find('<'), std::string::npos);
  EXPECT_EQ(s.find('>'), std::string::npos);
  EXPECT_EQ(json::parse(s)["inputs"][0]["name"], "x</script><!--.csv");  // and it reads back
}

TEST(Viewer, BuiltInRecordingCarriesItsSkeletonAndMetres) {
  const TrackSet set = captureTracks(readTracks(fs::path(DQM_DATA_DIR) / "landmarks" / "arm_raise.jsonl"));
  ASSERT_TRUE(set.body_landmarks);
  ViewerInput in{"arm_raise.jsonl", set};
  const json j = json::parse(viewerJson({in}, "arm raise"));
  const json& ji = j["inputs"][0];
  EXPECT_EQ(ji["unit"], std::string(set.unit()));
  EXPECT_EQ(j["unit"], std::string(set.unit()));
  ASSERT_EQ(ji["tracks"].size(), set.tracks.size());
  for (std::size_t i = 0; i < set.tracks.size(); ++i) {
    EXPECT_EQ(ji["tracks"][i]["name"], set.tracks[i].name);
    EXPECT_EQ(ji["tracks"][i]["poses"].size(), set.tracks[i].poses.size());
  }
  ASSERT_FALSE(ji["skeleton"].is_null());
  ASSERT_EQ(ji["skeleton"]["points"].size(), set.body_landmarks->points.size());
  ASSERT_EQ(ji["skeleton"]["t"].size(), set.body_landmarks->t.size());
  for (const auto& f : ji["skeleton"]["points"]) EXPECT_EQ(f.size(), 33u);
  // every limb track gets the median length of its landmarks: positive and body-sized
  int limbs = 0;
  for (std::size_t i = 0; i < set.tracks.size(); ++i) {
    if (set.tracks[i].kind != capture::PartKind::kLimb) continue;
    ++limbs;
    ASSERT_TRUE(ji["tracks"][i]["length"].is_number()) << set.tracks[i].name;
    const double L = ji["tracks"][i]["length"].get<double>();
    EXPECT_GT(L, 0.0);
    EXPECT_LT(L, set.frame == capture::PoseFrame::kCamera ? 1.5 : 640.0) << set.tracks[i].name;
  }
  EXPECT_GT(limbs, 0);
}

TEST(Viewer, LimbLengthIsTheMedianOfItsLandmarks) {
  TrackSet set;
  LandmarkTable b;
  const capture::LimbInfo& li = capture::info(capture::Limb::kRightUpperArm);
  for (double len : {10.0, 30.0, 20.0}) {  // median 20
    std::array<std::optional<Vec3>, capture::pose::kCount> f{};
    f[static_cast<std::size_t>(li.parent[0])] = Vec3(1, 2, 3);
    f[static_cast<std::size_t>(li.child[0])] = Vec3(1, 2 - len, 3);
    b.points.push_back(f);
    b.t.push_back(0);
  }
  set.body_landmarks = b;
  PoseTrack t;
  t.name = "right upper arm";
  t.setPart("right-upper-arm");
  t.kind = capture::PartKind::kLimb;
  EXPECT_DOUBLE_EQ(limbLength(set, t), 20.0);
  t.kind = capture::PartKind::kJoint;
  EXPECT_EQ(limbLength(set, t), 0.0);  // not a limb
  t.kind = capture::PartKind::kLimb;
  set.body_landmarks.reset();
  EXPECT_EQ(limbLength(set, t), 0.0);  // no landmarks
}

TEST(Viewer, DifferentFramesAreReportedNamingBoth) {
  const auto a = input("arm.json", capture::PoseFrame::kCamera, {});
  const auto b = input("table.csv", capture::PoseFrame::kPixels, {});
  const auto p = viewerProblems({a, b});
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("arm.json in frame C (m)"), std::string::npos) << p[0];
  EXPECT_NE(p[0].find("table.csv in frame W (px)"), std::string::npos) << p[0];
  const json j = json::parse(viewerJson({a, b}, "t"));
  EXPECT_EQ(j["unit"], "mixed");
  EXPECT_EQ(j["frame"], "mixed");
  EXPECT_EQ(j["problems"][0], p[0]);
  EXPECT_TRUE(viewerProblems({a, a}).empty());
  EXPECT_TRUE(viewerProblems({}).empty());
}

TEST(Viewer, PaperTableKeyPositionsHaveNoTimes) {
  const TrackSet set =
      tracksFromPaperTable(readPaperTable(fs::path(DQM_SHARED_DIR) / "data" / "paper_tables" / "table_3_2_spatial.csv"));
  const json j = json::parse(viewerJson({ViewerInput{"table_3_2_spatial.csv", set}}, "t"));
  const json& t = j["inputs"][0]["tracks"][0];
  EXPECT_TRUE(t["t"].is_null());  // the table has no times: the page plays u
  EXPECT_EQ(t["poses"].size(), set.tracks[0].poses.size());
  EXPECT_EQ(j["unit"], "px");
}

TEST(Viewer, ColorsFollowTheSeedsMotionColors) {
  PoseTrack t;
  t.motion = true;
  t.what = "motion: screw";
  EXPECT_EQ(viewerColor(t), (std::array<int, 3>{102, 102, 0}));
  t.what = "motion: bezier";
  EXPECT_EQ(viewerColor(t), (std::array<int, 3>{255, 0, 0}));
  t.what = "motion: interpolate degree 3 uniform";
  EXPECT_EQ(viewerColor(t), (std::array<int, 3>{153, 76, 0}));
  t.what = "motion: interpolate degree 3 chord";
  EXPECT_NE(viewerColor(t), (std::array<int, 3>{153, 76, 0}));  // told apart from uniform
  t.motion = false;
  t.setPart("left-knee");
  const capture::Rgb c = capture::color(capture::BodyPart::of(capture::Joint::kLeftKnee));
  EXPECT_EQ(viewerColor(t), (std::array<int, 3>{c.r, c.g, c.b}));
}

TEST(Viewer, Base64MatchesRfc4648Vectors) {  // RFC 4648 §10
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foob"), "Zm9vYg==");
  EXPECT_EQ(base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64(std::string("\xff\xfe\x00", 3)), "//4A");
}

TEST(Viewer, PageReplacesEveryMarkerOnce) {
  ViewerAssets a;
  a.page = "<title>DQM_TITLE</title><script type=\"importmap\">/*DQM_IMPORT_MAP*/</script>"
           "<script type=\"application/json\">/*DQM_DATA*/</script><script type=\"module\">/*DQM_SCRIPT*/</script>";
  a.script = "import * as THREE from 'three';";
  a.three = "export const x = 1;";
  a.orbit_controls = "export const y = 2;";
  const std::string page = viewerPage(a, "{\"k\":1}", "A & B");
  EXPECT_EQ(page.find("DQM_"), std::string::npos);
  EXPECT_NE(page.find("<title>A &amp; B</title>"), std::string::npos);
  EXPECT_NE(page.find("{\"k\":1}"), std::string::npos);
  // the import map is JSON whose URLs decode to the modules
  const auto b = page.find("importmap\">") + 11;
  const json map = json::parse(page.substr(b, page.find("</script>", b) - b));
  EXPECT_EQ(map["imports"]["three"], "data:text/javascript;base64," + base64(a.three));
  EXPECT_EQ(map["imports"]["three/addons/OrbitControls.js"], "data:text/javascript;base64," + base64(a.orbit_controls));

  ViewerAssets bad = a;
  bad.script = "let s = '</SCRIPT>';";
  EXPECT_THROW(viewerPage(bad, "{}", "t"), std::invalid_argument);
  bad = a;
  bad.page = "no markers";
  EXPECT_THROW(viewerPage(bad, "{}", "t"), std::invalid_argument);
  bad = a;
  bad.page += "/*DQM_DATA*/";  // twice
  EXPECT_THROW(viewerPage(bad, "{}", "t"), std::invalid_argument);
}

TEST(Viewer, RowNumbersOfASessionAreNotTimes) {
  // what sessionFromTracks writes for a track without times (t = row), read back: no times
  const TrackSet table =
      tracksFromPaperTable(readPaperTable(fs::path(DQM_SHARED_DIR) / "data" / "paper_tables" / "table_3_1_planar.csv"));
  const TrackSet back = tracksFromSession(sessionFromTracks(table));
  ASSERT_EQ(back.tracks.size(), 1u);
  ASSERT_EQ(back.tracks[0].t.size(), back.tracks[0].poses.size());
  EXPECT_FALSE(timesKnown(back.tracks[0]));
  EXPECT_TRUE(json::parse(viewerJson({ViewerInput{"s.json", back}}, "t"))["inputs"][0]["tracks"][0]["t"].is_null());
  PoseTrack t = back.tracks[0];
  t.fps = 30;  // with a rate the times are taken as given
  EXPECT_TRUE(timesKnown(t));
  t.fps = 0;
  t.t[1] = 0.5;  // real times
  EXPECT_TRUE(timesKnown(t));
  t.t.pop_back();  // not one per pose
  EXPECT_FALSE(timesKnown(t));
}
