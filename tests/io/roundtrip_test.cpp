// Every file dqmotion writes, dqmotion reads back (issue 13 item 5): write -> read -> the same
// values within the digits written, through the one track model every command uses
// (io::writeTracks / io::readTracks, convert.hpp): pose CSV in every column set, TRC in every unit
// and axes, seed .txt of every kind, session JSON, .mot (read with OpenSim's reader rules), and
// landmark JSON Lines. Labels (issue 13 item 7) come back too: key positions as key positions, a
// motion's u and t, one name per part.
//
// Tolerances: numbers are written as the shortest decimal that reads back to the same double
// (io/number_format.hpp), so what is stored as written (t, frame, u, dq columns, session and
// landmark values) must come back exactly. Where a format stores a conversion (quat / euler /
// matrix columns, TRC units and axes, seed .txt's normalised units) the error is the
// conversion's rounding: a few ulps of each product, relative 1e-12 of the value's magnitude
// (translations up to 500 px; euler angles lose up to 1/cos(pitch), which random rotations keep
// below 1e3), so rotations are checked to 1e-9 and translations to 1e-9 * 500.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "common/opensim_rules.hpp"
#include "common/paper_tables.hpp"
#include "common/random_poses.hpp"
#include "common/scratch_dir.hpp"
#include "dqm/capture/landmarks.hpp"
#include "dqm/io/convert.hpp"
#include "dqm/io/landmarks_jsonl.hpp"
#include "dqm/io/paper_tables.hpp"
#include "dqm/io/pose_csv.hpp"

namespace dqm::io {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) { return dqm::testing::scratchDir("io_roundtrip") / name; }

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

constexpr double kRot = 1e-9, kPos = 1e-9 * 500;

/// Same rigid motion (q and -q are one pose): rotation matrices and translations agree.
void expectSamePose(const DualQuaternion& a, const DualQuaternion& b, const std::string& what, double rot = kRot,
                    double pos = kPos) {
  const Mat3 ra = rotationMatrix(a.real.normalized()), rb = rotationMatrix(b.real.normalized());
  EXPECT_LE((ra - rb).cwiseAbs().maxCoeff(), rot) << what;
  EXPECT_LE((translation(a) - translation(b)).norm(), pos) << what;
}

/// A capture-like set in W: two joints and a hand over 40 frames with gaps, the right knee's key
/// positions, and a designed motion of the hand (u and t).
TrackSet sampleSet() {
  std::mt19937_64 rng(13);
  TrackSet set;
  set.width = 768;
  set.height = 576;
  set.source = "roundtrip";
  const std::size_t n = 40;
  auto base = [&](const std::string& name, const std::string& part, const std::string& kind) {
    PoseTrack t;
    t.name = name;
    EXPECT_TRUE(t.setPart(part)) << part;
    t.kind = capture::partKindFromString(kind).value();
    t.space = capture::Space::kSpatial;
    t.fps = 25;
    for (std::size_t k = 0; k < n; ++k) {
      t.t.push_back(0.04 * static_cast<double>(k) + 1.0 / 3.0);  // not short decimals
      t.frame.push_back(static_cast<std::int64_t>(k) + 7);
    }
    return t;
  };
  for (const auto& [name, slug] : {std::pair<std::string, std::string>{"right knee", "right-knee"}, {"left knee", "left-knee"}}) {
    PoseTrack t = base(name, slug, "joint");
    for (std::size_t k = 0; k < n; ++k)
      t.poses.push_back(k % 9 == 4 ? std::nullopt
                                   : std::optional<DualQuaternion>(dualQuatFromRotationTranslation(
                                         Quaternion::identity(), dqm::test::randomVec(rng, 300))));
    set.tracks.push_back(std::move(t));
  }
  PoseTrack hand = base("right hand", "right-hand", "hand");
  for (std::size_t k = 0; k < n; ++k)
    hand.poses.push_back(k % 11 == 3 ? std::nullopt : std::optional<DualQuaternion>(dqm::test::randomPose(rng, 300)));
  set.tracks.push_back(hand);
  PoseTrack keys = base("right knee key positions", "right-knee", "joint");
  keys.t = {0.5, 1.1, 1.3};
  keys.frame = {11, 26, 31};
  keys.key_positions = true;
  keys.what = "key positions";
  for (int k = 0; k < 3; ++k)
    keys.poses.emplace_back(dualQuatFromRotationTranslation(Quaternion::identity(), dqm::test::randomVec(rng, 300)));
  set.tracks.push_back(keys);
  PoseTrack m = base("right hand bspline", "right-hand", "hand");
  m.motion = true;
  m.what = "motion: bspline degree 3";
  m.frame.clear();
  m.t.clear();
  for (int k = 0; k < 21; ++k) {
    m.u.push_back(k / 20.0);
    m.t.push_back(1.0 / 3.0 + 1.56 * k / 20.0);
    m.poses.emplace_back(dqm::test::randomPose(rng, 300));
  }
  set.tracks.push_back(m);
  return set;
}

TrackSet only(const TrackSet& set, std::size_t i) {
  TrackSet s = set.emptyLike();
  s.tracks.push_back(set.tracks.at(i));
  return s;
}

void expectSameTrack(const PoseTrack& a, const PoseTrack& b, const std::string& what, double rot = kRot,
                     double pos = kPos) {
  EXPECT_EQ(b.name, a.name) << what;
  EXPECT_EQ(b.key_positions, a.key_positions) << what;
  EXPECT_EQ(b.motion, a.motion) << what;
  ASSERT_EQ(b.poses.size(), a.poses.size()) << what;
  for (std::size_t k = 0; k < a.poses.size(); ++k) {
    ASSERT_EQ(b.poses[k].has_value(), a.poses[k].has_value()) << what << " row " << k;
    if (a.poses[k]) expectSamePose(*a.poses[k], *b.poses[k], what + " row " + std::to_string(k), rot, pos);
  }
}

TEST(RoundTrip, PoseCsvEveryColumnSetEveryTrack) {
  const TrackSet set = sampleSet();
  for (const std::string cols : {"dq", "quat", "euler", "matrix"}) {
    for (std::size_t i = 0; i < set.tracks.size(); ++i) {
      const PoseTrack& a = set.tracks[i];
      const fs::path out = scratch("track-" + cols + "-" + std::to_string(i) + ".csv");
      ConvertOptions o;
      o.columns = cols;
      writeTracks(out, only(set, i), o);
      const TrackSet back = readTracks(out);
      ASSERT_EQ(back.tracks.size(), 1u);
      const PoseTrack& b = back.tracks[0];
      const std::string what = cols + " " + a.name;
      expectSameTrack(a, b, what);
      EXPECT_EQ(b.part, a.part) << what;
      EXPECT_EQ(b.kind, a.kind) << what;
      EXPECT_EQ(b.space, a.space) << what;
      EXPECT_EQ(b.what, a.what) << what;
      EXPECT_EQ(b.t, a.t) << what;  // exactly: shortest round-trip decimals
      EXPECT_EQ(b.u, a.u) << what;
      if (!a.motion) {
        EXPECT_EQ(b.frame, a.frame) << what;
      }
      EXPECT_EQ(b.fps, a.fps) << what;
      EXPECT_EQ(back.width, 768) << what;
      EXPECT_EQ(back.height, 576) << what;
      EXPECT_EQ(back.frame, capture::PoseFrame::kPixels) << what;
      if (cols == "dq")  // stored as written: exactly
        for (std::size_t k = 0; k < a.poses.size(); ++k)
          if (a.poses[k]) {
            EXPECT_EQ(b.poses[k]->array(), a.poses[k]->array()) << what << " row " << k;
          }
    }
  }
}

TEST(RoundTrip, TrcEveryUnitAndAxesTakesTheCapturedTracksAndSaysWhatItLeftOut) {
  const TrackSet set = sampleSet();
  // the TRC holds one stream of frames: the captured joints and the hand; the key positions and
  // the motion are left out, and said
  const auto left = leftOutBy("x.trc", set);
  ASSERT_EQ(left.size(), 2u);
  EXPECT_NE(left[0].find("right knee key positions"), std::string::npos) << left[0];
  EXPECT_NE(left[1].find("a designed motion"), std::string::npos) << left[1];
  for (const TrcUnits units : {TrcUnits::kMillimetres, TrcUnits::kMetres, TrcUnits::kPixels})
    for (const TrcAxes axes : {TrcAxes::kW, TrcAxes::kOpenSim}) {
      ConvertOptions o;
      o.units = units;
      o.axes = axes;
      const fs::path out = scratch("set-" + toString(units) + "-" + toString(axes) + ".trc");
      writeTracks(out, set, o);
      const std::string text = slurp(out);
      EXPECT_NE(text.find("what=captured"), std::string::npos);
      const TrackSet back = readTracks(out);
      ASSERT_EQ(back.tracks.size(), 3u);
      const std::string names[3] = {"right_knee", "left_knee", "right_hand"};  // single names
      for (std::size_t j = 0; j < 3; ++j) {
        const PoseTrack& a = set.tracks[j];
        const PoseTrack& b = back.tracks[j];
        EXPECT_EQ(b.name, names[j]);
        EXPECT_EQ(b.t, a.t);
        ASSERT_EQ(b.poses.size(), a.poses.size());
        for (std::size_t k = 0; k < a.poses.size(); ++k) {
          ASSERT_EQ(b.poses[k].has_value(), a.poses[k].has_value()) << names[j] << " " << k;
          if (a.poses[k]) {  // a marker is the position only
            EXPECT_LT((translation(*b.poses[k]) - translation(*a.poses[k])).norm(), kPos) << names[j] << " " << k;
          }
        }
      }
    }
  // key positions alone: a TRC labelled as key positions, read back as key positions
  const fs::path keys = scratch("keys.trc");
  writeTracks(keys, only(set, 3));
  EXPECT_NE(slurp(keys).find("what=key_positions"), std::string::npos);
  const TrackSet kb = readTracks(keys);
  ASSERT_EQ(kb.tracks.size(), 1u);
  EXPECT_TRUE(kb.tracks[0].key_positions);
  EXPECT_EQ(kb.tracks[0].t, set.tracks[3].t);
}

TEST(RoundTrip, SessionJsonKeepsEveryTrackAndAMotionsUAndT) {
  const TrackSet set = sampleSet();
  const fs::path out = scratch("set.json");
  writeTracks(out, set);
  const TrackSet back = readTracks(out);
  ASSERT_EQ(back.tracks.size(), set.tracks.size());
  for (std::size_t i = 0; i < set.tracks.size(); ++i) {
    const PoseTrack& a = set.tracks[i];
    const PoseTrack& b = back.tracks[i];
    expectSameTrack(a, b, "session " + a.name, 0, 0);
    for (std::size_t k = 0; k < a.poses.size(); ++k)
      if (a.poses[k]) {
        EXPECT_EQ(b.poses[k]->array(), a.poses[k]->array()) << a.name << " " << k;
      }
    EXPECT_EQ(b.t, a.t) << a.name;
    EXPECT_EQ(b.u, a.u) << a.name;
    EXPECT_EQ(b.what, a.what) << a.name;
    EXPECT_EQ(b.kind, a.kind) << a.name;
  }
  // a motion without times (a paper table's) keeps its u and comes back without times
  TrackSet untimed = only(set, 4);
  untimed.tracks[0].t.clear();
  writeTracks(scratch("untimed.json"), untimed);
  const TrackSet ub = readTracks(scratch("untimed.json"));
  EXPECT_TRUE(ub.tracks.at(0).t.empty());
  EXPECT_EQ(ub.tracks.at(0).u, untimed.tracks[0].u);
}

TEST(RoundTrip, SeedTxtHandsJointsLimbsAndKeyPositions) {
  // the seed's own poses: what its import makes of the paper tables (a seed limb's rotation is
  // recomputed from its direction, so only such poses survive its file)
  for (const char* name : {"table_3_1_planar.csv", "table_3_2_spatial.csv", "table_4_2_spine.csv"}) {
    const TrackSet in = readTracks(dqm::testing::paperTable(name));
    ASSERT_EQ(in.tracks.size(), 1u);
    ASSERT_TRUE(in.tracks[0].key_positions);
    const fs::path out = scratch(std::string(name) + ".txt");
    writeTracks(out, in);
    const std::string text = slurp(out);
    // labelled as key positions: "key position capture" (hands) or "... -key positions"
    EXPECT_TRUE(text.rfind("key position capture", 0) == 0 || text.find("-key positions\n") != std::string::npos)
        << name << ": " << text.substr(0, text.find('\n'));
    const TrackSet back = readTracks(out);
    ASSERT_EQ(back.tracks.size(), 1u) << name;
    EXPECT_TRUE(back.tracks[0].key_positions) << name;
    ASSERT_EQ(back.tracks[0].poses.size(), in.tracks[0].poses.size()) << name;
    for (std::size_t k = 0; k < in.tracks[0].poses.size(); ++k)
      expectSamePose(*in.tracks[0].poses[k], *back.tracks[0].poses[k], std::string(name) + " " + std::to_string(k));
  }
  // joints: two joints' continuous tracks (gaps are not in the seed's format: the rows present)
  const TrackSet set = sampleSet();
  TrackSet joints = set.emptyLike();
  joints.width = 640;
  joints.height = 480;
  for (std::size_t i = 0; i < 2; ++i) {
    PoseTrack t = set.tracks[i];
    std::vector<std::optional<DualQuaternion>> full;
    for (const auto& p : t.poses) full.push_back(p ? p : std::optional<DualQuaternion>(DualQuaternion::identity()));
    t.poses = full;
    joints.tracks.push_back(t);
  }
  const fs::path jo = scratch("joints.txt");
  writeTracks(jo, joints);
  EXPECT_EQ(slurp(jo).rfind("joint motion\n", 0), 0u);
  const TrackSet jb = readTracks(jo);
  ASSERT_EQ(jb.tracks.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_FALSE(jb.tracks[i].key_positions);
    ASSERT_EQ(jb.tracks[i].poses.size(), joints.tracks[i].poses.size());
    for (std::size_t k = 0; k < joints.tracks[i].poses.size(); ++k)
      EXPECT_LT((translation(*jb.tracks[i].poses[k]) - translation(*joints.tracks[i].poses[k])).norm(), kPos);
  }
  // the seed file holds one kind of part: a set of joints and a hand gives the joints, and says so
  const auto left = leftOutBy("x.txt", set);
  EXPECT_FALSE(left.empty());
  bool handSaid = false;
  for (const auto& l : left) handSaid = handSaid || l.find("'right hand' (a hand") != std::string::npos;
  EXPECT_TRUE(handSaid);
}

TEST(RoundTrip, MotReadsBackUnderOpenSimsRules) {
  // every body landmark of 5 frames as joint tracks named as landmarks (a TRC's markers)
  std::mt19937_64 rng(5);
  TrackSet set;
  for (int i = 0; i < capture::pose::kCount; ++i) {
    PoseTrack t;
    t.name = std::string(capture::pose::name(i));
    t.kind = capture::PartKind::kJoint;
    for (int k = 0; k < 5; ++k) {
      t.t.push_back(k / 7.0);
      t.poses.emplace_back(dualQuatFromRotationTranslation(Quaternion::identity(), dqm::test::randomVec(rng, 300)));
    }
    set.tracks.push_back(t);
  }
  const MotTable want = jointAnglesFromTracks(set);
  const fs::path out = scratch("angles.mot");
  writeTracks(out, set);
  const auto got = dqm::test::opensim::readMot(slurp(out));
  ASSERT_TRUE(got.ok()) << got.error;
  EXPECT_EQ(got.labels, want.labels);
  EXPECT_EQ(got.times, want.times);
  ASSERT_EQ(got.rows.size(), want.rows.size());
  for (std::size_t r = 0; r < want.rows.size(); ++r)
    for (std::size_t c = 0; c < want.labels.size(); ++c) {
      if (want.rows[r][c]) {
        EXPECT_EQ(got.rows[r][c], *want.rows[r][c]) << want.labels[c];  // shortest decimals: exact
      } else {
        EXPECT_TRUE(std::isnan(got.rows[r][c])) << want.labels[c];
      }
    }
}

TEST(RoundTrip, LandmarksJsonlExactly) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<capture::LandmarkFrame> frames;
  for (int k = 0; k < 4; ++k) {
    capture::LandmarkFrame f;
    f.t = k / 30.0;
    f.frame = k;
    f.width = 768;
    f.height = 576;
    if (k != 2) {
      capture::PoseLandmarks p{};
      for (auto& l : p) l = {u(rng), u(rng), u(rng) - 0.5, u(rng)};
      f.pose = p;
      capture::WorldLandmarks33 w{};
      for (auto& l : w) l = {u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5};
      f.pose_world = w;
    }
    if (k != 1) {
      capture::HandLandmarks h{};
      for (auto& l : h) l = {u(rng), u(rng), u(rng) - 0.5};
      f.right_hand = h;
    }
    frames.push_back(f);
  }
  const fs::path out = scratch("lm.jsonl");
  writeLandmarksJsonl(out.string(), frames);
  const auto back = readLandmarksJsonl(out.string());
  ASSERT_EQ(back.size(), frames.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    EXPECT_EQ(back[k].t, frames[k].t);
    EXPECT_EQ(back[k].frame, frames[k].frame);
    EXPECT_EQ(back[k].width, frames[k].width);
    ASSERT_EQ(back[k].pose.has_value(), frames[k].pose.has_value());
    ASSERT_EQ(back[k].right_hand.has_value(), frames[k].right_hand.has_value());
    EXPECT_FALSE(back[k].left_hand.has_value());
    if (frames[k].pose) {
      for (int i = 0; i < capture::pose::kCount; ++i) {
        const auto& a = (*frames[k].pose)[static_cast<std::size_t>(i)];
        const auto& b = (*back[k].pose)[static_cast<std::size_t>(i)];
        EXPECT_EQ(b.x, a.x);
        EXPECT_EQ(b.y, a.y);
        EXPECT_EQ(b.z, a.z);
        EXPECT_EQ(b.visibility, a.visibility);
        EXPECT_EQ((*back[k].pose_world)[static_cast<std::size_t>(i)].z, (*frames[k].pose_world)[static_cast<std::size_t>(i)].z);
      }
    }
    if (frames[k].right_hand) {
      for (std::size_t i = 0; i < frames[k].right_hand->size(); ++i) {
        EXPECT_EQ((*back[k].right_hand)[i].z, (*frames[k].right_hand)[i].z);
      }
    }
  }
}

// Issue 13 item 3: one rule for the paper tables. The reader `design` uses (readPoseCsv) and the
// one export, render and the studio use (readTracks) give the same poses in the same labelled
// frame W (pixels of a 640 x 480 image), for every table.
TEST(RoundTrip, PaperTablesReadIntoOneLabelledFrameByEveryReader) {
  for (const char* name : {"table_3_1_planar.csv", "table_3_2_spatial.csv", "table_4_1_femur.csv",
                           "table_4_2_spine.csv"}) {
    const std::string path = dqm::testing::paperTable(name);
    if (!fs::exists(path)) continue;
    const PoseTable design = readPoseCsv(path);
    const TrackSet other = readTracks(path);
    ASSERT_EQ(other.tracks.size(), 1u);
    ASSERT_EQ(design.rows.size(), other.tracks[0].poses.size()) << name;
    EXPECT_EQ(other.frame, capture::PoseFrame::kPixels);
    EXPECT_EQ(*design.metadata.find("units"), "px") << name;
    EXPECT_EQ(design.metadata.find("frame")->rfind("W ", 0), 0u) << name;
    EXPECT_EQ(*design.metadata.find("image size"), "640x480") << name;
    EXPECT_EQ(*design.metadata.find("kind"), "key positions") << name;
    // the layout label cites the repo's own docs (docs/design.md §8), not a spec outside the repo
    const std::string want = std::string(name) == "table_3_1_planar.csv"    ? "planar hand (design §8)"
                             : std::string(name) == "table_3_2_spatial.csv" ? "spatial hand, homogeneous (design §8)"
                                                                             : "limb (design §8)";
    ASSERT_NE(design.metadata.find("layout"), nullptr) << name;
    EXPECT_EQ(*design.metadata.find("layout"), want) << name;
    for (std::size_t k = 0; k < design.rows.size(); ++k)
      EXPECT_EQ(design.rows[k].pose->array(), other.tracks[0].poses[k]->array()) << name << " " << k;
  }
  // and in pixels, not the table's normalised units
  const PaperTable raw = readPaperTable(dqm::testing::paperTable("table_3_1_planar.csv"));
  const TrackSet w = readTracks(dqm::testing::paperTable("table_3_1_planar.csv"));
  const Vec3 dn = translation(raw.poses().front());  // normalised image units, as printed
  const Vec3 dw = translation(*w.tracks[0].poses.front());
  // the table's d is the hand's position in normalised image units (design §8); into W by design §3:
  // X = (x - 0.5) w, Y = (0.5 - y) h for w x h = 640 x 480 (the issue's -187.7, -99.8 px);
  // 1e-9 px: a few roundings of products of magnitude 640
  EXPECT_NEAR(dw.x(), (dn.x() - 0.5) * 640, 1e-9);
  EXPECT_NEAR(dw.y(), (0.5 - dn.y()) * 480, 1e-9);
}

}  // namespace
}  // namespace dqm::io
