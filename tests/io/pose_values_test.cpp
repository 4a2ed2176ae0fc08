// No non-finite or zero pose is ever written, and readers normalise safely (issue 19 items 6 and
// 10): Q = (1e200, 0, 0, 1e200) is a pose, 1e-400 reads as 0, a 10 MB field is not echoed whole,
// a CSV with two pose column sets is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>

#include "common/scratch_dir.hpp"
#include "dqm/io/convert.hpp"
#include "dqm/io/error.hpp"
#include "dqm/io/landmarks_jsonl.hpp"
#include "dqm/io/number_format.hpp"
#include "dqm/io/pose_csv.hpp"
#include "dqm/io/pose_values.hpp"
#include "dqm/io/seed_txt.hpp"
#include "dqm/io/session.hpp"
#include "dqm/io/text.hpp"
#include "dqm/io/trc.hpp"

using namespace dqm;
using namespace dqm::io;
namespace fs = std::filesystem;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

fs::path scratch(const std::string& name) {
  return dqm::testing::scratchDir("io_pose_values") / name;
}

void put(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
}

bool finiteAndNonZero(const DualQuaternion& q) {
  return q.finite() && q.real.norm() > 0.1;
}

TrackSet oneTrack(std::vector<std::optional<DualQuaternion>> poses) {
  TrackSet s;
  s.width = 640;
  s.height = 480;
  PoseTrack t;
  t.name = "right hand";
  t.kind = capture::PartKind::kHand;
  t.poses = std::move(poses);
  s.tracks.push_back(t);
  return s;
}

}  // namespace

TEST(PoseValues, HugeAndTinyPosesAreScaledNotBroken) {
  const DualQuaternion big{{1e200, 0, 0, 1e200}, {3e200, 0, 0, 0}};
  const DualQuaternion s = safePose(big);
  EXPECT_TRUE(s.finite());
  EXPECT_NEAR(s.real.x / s.real.w, 1.0, 0.0);  // the same pose: only the scale changed
  EXPECT_NEAR(s.dual.x / s.real.w, 3.0, 1e-15);
  const DualQuaternion n = s.normalized();
  EXPECT_NEAR(n.real.norm(), 1.0, 1e-15);
  const DualQuaternion tiny{{0, 0, 1e-300, 1e-300}, {0, 0, 0, 0}};
  EXPECT_NEAR(safePose(tiny).normalized().real.w, std::sqrt(0.5), 1e-15);
  const DualQuaternion unit{{0, 0, 0, 1}, {1, 2, 3, 0}};
  EXPECT_EQ(safePose(unit).array(), unit.array());  // ordinary poses pass unchanged
}

TEST(PoseValues, ZeroAndNonFinitePosesAreRefused) {
  EXPECT_THROW(safePose({{0, 0, 0, 0}, {1, 0, 0, 0}}), DegeneratePose);
  EXPECT_THROW(safePose({{kNaN, 0, 0, 1}, {0, 0, 0, 0}}), std::invalid_argument);
  EXPECT_THROW(safePose({{0, 0, 0, 1}, {INFINITY, 0, 0, 0}}), std::invalid_argument);
  // the translation overflows once the tiny Q is scaled up
  EXPECT_FALSE(poseProblem({{0, 0, 0, 1e-300}, {1e300, 0, 0, 0}}).empty());
  EXPECT_THROW(formatDouble(kNaN), std::invalid_argument);
  EXPECT_THROW(formatDouble(-INFINITY), std::invalid_argument);
}

TEST(PoseValues, APoseCsvWithHugeValuesExportsFinitePosesEverywhere) {
  // issue 19: exported as 0,0,0,0 to seed .txt (and nan, -inf from larger values), rc 0
  put(scratch("big.csv"),
      "q1,q2,q3,q4,q0_1,q0_2,q0_3,q0_4\n1e200,0,0,1e200,0,0,0,0\n1e300,0,0,1e300,1e300,0,0,0\n");
  const TrackSet set = readTracks(scratch("big.csv"));
  ASSERT_EQ(set.tracks.size(), 1u);
  for (const auto& p : set.tracks[0].poses) {
    ASSERT_TRUE(p);
    EXPECT_TRUE(p->finite());
    EXPECT_TRUE(finiteAndNonZero(p->normalized()));
  }
  for (const char* out : {"big.txt", "big-dq.csv", "big.json", "big.trc"}) {
    ConvertOptions o;
    EXPECT_NO_THROW(writeTracks(scratch(out), set, o)) << out;
    const TrackSet back = readTracks(scratch(out));  // dqmotion reads its own file back
    for (const auto& t : back.tracks)
      for (const auto& p : t.poses)
        if (p) {
          EXPECT_TRUE(p->finite()) << out;
        }
  }
  ConvertOptions quat;
  quat.columns = "quat";
  writeTracks(scratch("big-quat.csv"), set, quat);  // was a zero quaternion the reader refused
  const TrackSet q = readTracks(scratch("big-quat.csv"));
  EXPECT_NEAR(q.tracks[0].poses[0]->normalized().real.x, std::sqrt(0.5), 1e-15);
  const std::string seed = [&] {
    std::ifstream f(scratch("big.txt"));
    return std::string(std::istreambuf_iterator<char>(f), {});
  }();
  EXPECT_EQ(seed.find("nan"), std::string::npos) << seed;
  EXPECT_EQ(seed.find("inf"), std::string::npos) << seed;
  EXPECT_EQ(seed.find("0,0,0,0 "), std::string::npos) << seed;
}

TEST(PoseValues, EveryWriterRefusesAZeroOrNonFinitePoseAndWritesNothing) {
  const DualQuaternion zero{{0, 0, 0, 0}, {0, 0, 0, 0}};
  const DualQuaternion nan{{kNaN, 0, 0, 1}, {0, 0, 0, 0}};
  for (const auto& bad : {zero, nan}) {
    const TrackSet set = oneTrack({DualQuaternion::identity(), bad});
    for (const char* out : {"bad.txt", "bad.csv", "bad.json", "bad.trc"}) {
      fs::remove(scratch(out));
      EXPECT_ANY_THROW(writeTracks(scratch(out), set, {})) << out;
      EXPECT_FALSE(fs::exists(scratch(out))) << out;
    }
    ConvertOptions quat;
    quat.columns = "quat";
    EXPECT_ANY_THROW(writeTracks(scratch("bad-quat.csv"), set, quat));
  }
  PoseTable t;
  PoseRow r;
  r.pose = zero;
  t.rows.push_back(r);
  EXPECT_THROW(formatPoseCsv(t, PoseColumns::kDualQuat), DegeneratePose);  // was 0,0,0,0 in the file
}

TEST(PoseValues, ReadersRefuseAZeroPoseWithFileAndLine) {
  put(scratch("zero.csv"), "q1,q2,q3,q4,q0_1,q0_2,q0_3,q0_4\n0,0,0,1,0,0,0,0\n0,0,0,0,1,0,0,0\n");
  try {
    readPoseCsv(scratch("zero.csv"));
    ADD_FAILURE() << "a zero Q was read";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), 3u) << e.what();
  }
  put(scratch("zero.txt"), "continuous motion\n0,0,0,0 0,0,0\n");
  EXPECT_THROW(readSeedTxt(scratch("zero.txt")), ParseError);
  put(scratch("big.txt"), "continuous motion\n1e200,0,0,1e200 0.1,0.2,0\n");
  const SeedFile s = readSeedTxt(scratch("big.txt"));
  EXPECT_TRUE(finiteAndNonZero(s.parts.at(0).poses.at(0)));
}

TEST(PoseValues, UnderflowReadsAsZeroAndOverflowIsRefused) {
  EXPECT_EQ(parseFinite("1e-400"), 0.0);
  EXPECT_TRUE(std::signbit(*parseFinite("-1e-400")));
  EXPECT_EQ(parseFinite("4.9e-324"), 4.9e-324);
  EXPECT_FALSE(parseFinite("1e400"));
  EXPECT_FALSE(parseFinite("1e400x"));
  put(scratch("tiny.csv"), "q1,q2,q3,q4,q0_1,q0_2,q0_3,q0_4\n1e-400,0,0,1,0,0,0,0\n");
  EXPECT_EQ(readPoseCsv(scratch("tiny.csv")).rows.at(0).pose->real.x, 0.0);
  const auto f = parseLandmarkLine(
      R"({"t":1e-400,"frame":0,"width":640,"height":480,"pose":null,"left_hand":null,"right_hand":null})");
  EXPECT_EQ(f.t, 0.0);
}

TEST(PoseValues, AHugeBadFieldIsNotEchoedWhole) {
  const std::string field = "1" + std::string(10 << 20, '0') + "x";  // 10 MB, not a number
  put(scratch("huge.csv"), "q1,q2,q3,q4,q0_1,q0_2,q0_3,q0_4\n" + field + ",0,0,1,0,0,0,0\n");
  try {  // by default the 1 MiB line limit refuses the line first (io/input.hpp): a short message
    readPoseCsv(scratch("huge.csv"));
    ADD_FAILURE() << "the bad field was read";
  } catch (const ParseError& e) {
    EXPECT_LT(std::string(e.what()).size(), 300u);
    EXPECT_NE(std::string(e.what()).find("line longer than the limit"), std::string::npos) << e.what();
  }
  ::setenv("DQMOTION_MAX_LINE_BYTES", "64M", 1);  // raised: the field itself is refused, in excerpt
  try {
    readPoseCsv(scratch("huge.csv"));
    ADD_FAILURE() << "the bad field was read";
  } catch (const ParseError& e) {
    EXPECT_LT(std::string(e.what()).size(), 300u);
    EXPECT_NE(std::string(e.what()).find("characters)"), std::string::npos) << e.what();
  }
  ::unsetenv("DQMOTION_MAX_LINE_BYTES");
  try {
    parseLandmarkLine(R"({"t":)" + field + "}");
    ADD_FAILURE() << "the bad line was read";
  } catch (const ParseError& e) {
    EXPECT_LT(std::string(e.what()).size(), 600u);
  }
  EXPECT_EQ(excerpt("short"), "short");
}

TEST(PoseValues, ACsvWithTwoPoseColumnSetsIsRefused) {
  // issue 19: dq and quat with different values silently used dq
  put(scratch("both.csv"),
      "# kind: "
      "test\nq1,q2,q3,q4,q0_1,q0_2,q0_3,q0_4,qx,qy,qz,qw,x,y,z\n0,0,0,1,0,0,0,0,0,0,1,0,1,2,3\n");
  try {
    readPoseCsv(scratch("both.csv"));
    ADD_FAILURE() << "two column sets were read";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), 2u);
    EXPECT_NE(std::string(e.what()).find("two pose column sets (dq and quat)"), std::string::npos)
        << e.what();
  }
}
