// Pose CSV (design §7): round trips for every column set, metadata, gaps, paper tables, bad files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "common/random_poses.hpp"
#include "dqm/io/convert.hpp"
#include "dqm/io/error.hpp"
#include "dqm/io/pose_csv.hpp"

using namespace dqm;
using namespace dqm::io;

namespace {

PoseTable sampleTable(std::mt19937_64& rng, LeadColumns lead, std::size_t n = 12) {
  PoseTable t;
  t.lead = lead;
  t.has_label = true;
  t.has_part = true;
  t.metadata.set("kind", "captured");
  t.metadata.set("body part", "right hand");
  t.metadata.set("fps", "30");
  t.metadata.comments.push_back("written by pose_csv_test");
  for (std::size_t i = 0; i < n; ++i) {
    PoseRow r;
    if (lead == LeadColumns::kCapture) {
      r.t = 0.1 * double(i) + 1.0 / 3.0;
      r.frame = std::int64_t(i) + 7;
    }
    if (lead == LeadColumns::kMotion) r.u = double(i) / double(n - 1);
    r.label = "C" + std::to_string(i + 1);
    r.part = "right hand";
    r.pose = test::randomPose(rng, 400.0);
    t.rows.push_back(r);
  }
  return t;
}

// Same pose (R, d) up to the sign of the homogeneous dual quaternion.
void expectSamePose(const DualQuaternion& a, const DualQuaternion& b, double tolR, double tolD) {
  const auto A = rigidFromDualQuat(a), B = rigidFromDualQuat(b);
  EXPECT_LT((A.R - B.R).cwiseAbs().maxCoeff(), tolR);
  EXPECT_LT((A.d - B.d).cwiseAbs().maxCoeff(), tolD);
}

std::string errorOf(const std::string& text) {
  try {
    (void)parsePoseCsv(text, "bad.csv");
  } catch (const ParseError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(PoseCsv, DualQuaternionColumnsRoundTripExactly) {
  std::mt19937_64 rng(1);
  PoseTable t = sampleTable(rng, LeadColumns::kCapture);
  t.rows[3].pose = test::randomScale(rng, *t.rows[3].pose);  // homogeneous: kept as given
  const std::string text = formatPoseCsv(t, PoseColumns::kDualQuat);
  EXPECT_NE(text.find("t,frame,part,label,q1,q2,q3,q4,q0_1,q0_2,q0_3,q0_4\n"), std::string::npos);
  const PoseTable r = parsePoseCsv(text, "mem.csv");
  EXPECT_EQ(r.columns, PoseColumns::kDualQuat);
  EXPECT_EQ(r.lead, LeadColumns::kCapture);
  ASSERT_EQ(r.rows.size(), t.rows.size());
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    EXPECT_EQ(*r.rows[i].t, *t.rows[i].t);  // shortest round-trip decimal: bit exact
    EXPECT_EQ(*r.rows[i].frame, *t.rows[i].frame);
    EXPECT_EQ(r.rows[i].label, t.rows[i].label);
    EXPECT_EQ(r.rows[i].part, "right hand");
    for (int k = 0; k < 8; ++k) EXPECT_EQ((*r.rows[i].pose)[k], (*t.rows[i].pose)[k]);
  }
  ASSERT_NE(r.metadata.find("body part"), nullptr);
  EXPECT_EQ(*r.metadata.find("body part"), "right hand");
  EXPECT_EQ(*r.metadata.find("fps"), "30");
  EXPECT_EQ(*r.metadata.find("columns"), "dq");
  ASSERT_EQ(r.metadata.comments.size(), 1u);
  EXPECT_EQ(r.metadata.comments[0], "written by pose_csv_test");
}

TEST(PoseCsv, QuatEulerMatrixColumnsRoundTripThePose) {
  std::mt19937_64 rng(2);
  const PoseTable t = sampleTable(rng, LeadColumns::kMotion);
  for (PoseColumns c : {PoseColumns::kQuat, PoseColumns::kEuler, PoseColumns::kMatrix}) {
    const std::string text = formatPoseCsv(t, c);
    const PoseTable r = parsePoseCsv(text, "mem.csv");
    EXPECT_EQ(r.columns, c) << toString(c);
    EXPECT_EQ(r.lead, LeadColumns::kMotion);
    ASSERT_EQ(r.rows.size(), t.rows.size());
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      EXPECT_EQ(*r.rows[i].u, *t.rows[i].u);
      // conversions (R <-> q, degrees <-> radians) lose a few ulps; d is ~400 px
      expectSamePose(*r.rows[i].pose, *t.rows[i].pose, 1e-12, 1e-10);
    }
    if (c == PoseColumns::kEuler) {
      EXPECT_NE(text.find(std::string("# rotation order: ") + kEulerOrder), std::string::npos);
    }
  }
}

TEST(PoseCsv, EulerColumnsAreDegreesInTheStatedOrder) {
  const std::string text =
      "# rotation order: R = Rz*Ry*Rx (rx, ry, rz in degrees about the fixed x, y, z axes)\n"
      "rx,ry,rz,x,y,z\n0,0,90,1,2,3\n";
  const PoseTable r = parsePoseCsv(text, "e.csv");
  const auto T = rigidFromDualQuat(*r.rows[0].pose);
  EXPECT_NEAR(T.R(0, 1), -1.0, 1e-15);  // 90° about z takes y to -x
  EXPECT_NEAR(T.R(1, 0), 1.0, 1e-15);
  EXPECT_NEAR(T.d.z(), 3.0, 1e-15);
  EXPECT_NE(errorOf("# rotation order: R = Rx*Ry*Rz\nrx,ry,rz,x,y,z\n0,0,0,0,0,0\n").find("rotation order"),
            std::string::npos);
}

TEST(PoseCsv, GapsExtraColumnsAndColumnOrder) {
  const std::string text =
      "# kind: captured\n"
      "frame,extra,t,qw,qx,qy,qz,x,y,z,note\n"
      "3,9,0.5,1,0,0,0,10,20,30,hello\n"
      "4,9,0.6,,,,,,,,missing hand\n"
      "5,,,0.70710678118654757,0,0,0.70710678118654757,1,2,3,\n";
  const PoseTable r = parsePoseCsv(text, "g.csv");
  EXPECT_EQ(r.columns, PoseColumns::kQuat);
  ASSERT_EQ(r.rows.size(), 3u);
  EXPECT_TRUE(r.rows[0].pose.has_value());
  EXPECT_FALSE(r.rows[1].pose.has_value());
  EXPECT_EQ(*r.rows[1].frame, 4);
  EXPECT_FALSE(r.rows[2].t.has_value());
  EXPECT_LT((rigidFromDualQuat(*r.rows[0].pose).d - Vec3(10, 20, 30)).norm(), 1e-12);
  EXPECT_THROW((void)r.poses(), std::invalid_argument);
  // a gap is written back as empty cells
  const std::string again = formatPoseCsv(r, PoseColumns::kDualQuat);
  EXPECT_NE(again.find("0.6,4,,,,,,,,\n"), std::string::npos) << again;
  EXPECT_FALSE(parsePoseCsv(again, "again.csv").rows[1].pose.has_value());
}

TEST(PoseCsv, FrameColumnOfCapturesRoundTripsWithGapsAndLargeNumbers) {
  // design §7: captures lead with t and frame. Frame numbers are integers (64-bit), kept exactly,
  // also where the pose is a gap or the time is missing.
  std::mt19937_64 rng(11);
  PoseTable t = sampleTable(rng, LeadColumns::kCapture, 5);
  t.rows[1].pose.reset();
  t.rows[2].t.reset();
  t.rows[3].frame = std::int64_t{1} << 40;
  t.rows[4].frame.reset();
  for (PoseColumns c : {PoseColumns::kDualQuat, PoseColumns::kQuat, PoseColumns::kEuler, PoseColumns::kMatrix}) {
    const std::string text = formatPoseCsv(t, c);
    const PoseTable r = parsePoseCsv(text, "f.csv");
    EXPECT_EQ(r.lead, LeadColumns::kCapture);
    ASSERT_EQ(r.rows.size(), t.rows.size());
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      EXPECT_EQ(r.rows[i].frame, t.rows[i].frame) << toString(c) << " row " << i;
      EXPECT_EQ(r.rows[i].t, t.rows[i].t) << toString(c) << " row " << i;
      EXPECT_EQ(r.rows[i].pose.has_value(), t.rows[i].pose.has_value());
    }
  }
}

TEST(PoseCsv, FrameAndTimeBesideUAreWrittenBack) {
  // A motion sampled at a capture's frames carries u, t and frame: nothing read is dropped when
  // it is written again (the writer used to write only u for motions).
  std::mt19937_64 rng(12);
  PoseTable t = sampleTable(rng, LeadColumns::kMotion, 6);
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    t.rows[i].frame = std::int64_t(3 * i) + 100;
    t.rows[i].t = double(3 * i + 100) / 30.0;
  }
  t.rows[2].frame.reset();
  const std::string text = formatPoseCsv(t, PoseColumns::kDualQuat);
  EXPECT_NE(text.find("\nu,t,frame,part,label,q1,"), std::string::npos) << text;
  const PoseTable r = parsePoseCsv(text, "m.csv");
  EXPECT_EQ(r.lead, LeadColumns::kMotion);
  ASSERT_EQ(r.rows.size(), t.rows.size());
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    EXPECT_EQ(r.rows[i].u, t.rows[i].u);
    EXPECT_EQ(r.rows[i].t, t.rows[i].t);
    EXPECT_EQ(r.rows[i].frame, t.rows[i].frame);
  }
  // Written once more: the same text (a fixed point).
  EXPECT_EQ(formatPoseCsv(r, PoseColumns::kDualQuat), text);

  // Only frames (no times): `u,frame`. A file read with `frame` beside `u` keeps it.
  for (auto& row : t.rows) row.t.reset();
  EXPECT_NE(formatPoseCsv(t, PoseColumns::kQuat).find("\nu,frame,part,label,qx,"), std::string::npos);
  const PoseTable f = parsePoseCsv("u,frame,q1,q2,q3,q4,q0_1,q0_2,q0_3,q0_4\n0,12,0,0,0,1,0,0,0,0\n1,,0,0,0,1,0,0,0,0\n", "uf.csv");
  const std::string back = formatPoseCsv(f, PoseColumns::kDualQuat);
  EXPECT_NE(back.find("u,frame,q1,q2,q3,q4,q0_1,q0_2,q0_3,q0_4\n0,12,0,0,0,1,0,0,0,0\n1,,0,0,0,1,0,0,0,0\n"),
            std::string::npos)
      << back;
}

TEST(PoseCsv, PlainMotionsAndOldFilesWithoutFrameStayAsTheyWere) {
  // A designed motion without t/frame is written with `u` only, as before; files that lack the
  // frame column (captures with t only, motions, key positions) read as before.
  std::mt19937_64 rng(13);
  const PoseTable m = sampleTable(rng, LeadColumns::kMotion, 3);
  const std::string text = formatPoseCsv(m, PoseColumns::kDualQuat);
  EXPECT_NE(text.find("\nu,part,label,q1,"), std::string::npos) << text;
  const PoseTable r = parsePoseCsv(text, "m.csv");
  for (const auto& row : r.rows) {
    EXPECT_FALSE(row.frame.has_value());
    EXPECT_FALSE(row.t.has_value());
  }
  const PoseTable old = parsePoseCsv("t,qx,qy,qz,qw,x,y,z\n0.5,0,0,0,1,1,2,3\n", "old.csv");
  EXPECT_EQ(old.lead, LeadColumns::kCapture);
  EXPECT_EQ(old.rows[0].t, 0.5);
  EXPECT_FALSE(old.rows[0].frame.has_value());
  // Written again as a capture: t and frame (empty).
  EXPECT_NE(formatPoseCsv(old, PoseColumns::kQuat).find("t,frame,qx,qy,qz,qw,x,y,z\n0.5,,"), std::string::npos);
  const PoseTable keys = parsePoseCsv("label,q1,q2,q3,q4,q0_1,q0_2,q0_3,q0_4\nK1,0,0,0,1,0,0,0,0\n", "k.csv");
  EXPECT_EQ(keys.lead, LeadColumns::kNone);
  EXPECT_FALSE(keys.rows[0].frame.has_value());
  // A frame cell that is not an integer is an error naming the field.
  EXPECT_NE(errorOf("t,frame,q1,q2,q3,q4,q0_1,q0_2,q0_3,q0_4\n0,1.5,0,0,0,1,0,0,0,0\n").find("frame"),
            std::string::npos);
}

TEST(PoseCsv, MalformedFilesNameFileLineAndField) {
  const std::string head = "u,q1,q2,q3,q4,q0_1,q0_2,q0_3,q0_4\n";
  const std::string ok = "0,0,0,0,1,0,0,0,0\n";
  EXPECT_EQ(errorOf(head + ok), "");
  // wrong column count
  auto e = errorOf(head + ok + "0.5,0,0,0,1,0,0,0\n");
  EXPECT_NE(e.find("bad.csv:3"), std::string::npos) << e;
  EXPECT_NE(e.find("expected 9 fields, got 8"), std::string::npos) << e;
  // truncated in the middle of the last row
  e = errorOf(head + ok + "1,0,0,0,1,0");
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  // non-number, NaN, inf
  e = errorOf(head + "0,0,0,abc,1,0,0,0,0\n");
  EXPECT_NE(e.find("bad.csv:2: field 'q3'"), std::string::npos) << e;
  EXPECT_NE(errorOf(head + "0,0,0,0,nan,0,0,0,0\n").find("field 'q4'"), std::string::npos);
  EXPECT_NE(errorOf(head + "0,0,0,0,1,0,inf,0,0\n").find("field 'q0_2'"), std::string::npos);
  // partly empty pose
  EXPECT_NE(errorOf(head + "0,0,0,0,1,,0,0,0\n").find("field 'q0_1'"), std::string::npos);
  // unknown header, duplicate column, empty file, header only
  EXPECT_NE(errorOf("a,b,c\n1,2,3\n").find("unknown header"), std::string::npos);
  EXPECT_NE(errorOf("qx,qy,qz,qw,x,y\n0,0,0,1,0,0\n").find("unknown header"), std::string::npos);
  EXPECT_NE(errorOf("u,u,q1,q2,q3,q4,q0_1,q0_2,q0_3,q0_4\n").find("field 'u'"), std::string::npos);
  EXPECT_NE(errorOf("").find("no header"), std::string::npos);
  EXPECT_NE(errorOf("# kind: motion\n").find("no header"), std::string::npos);
  EXPECT_NE(errorOf(head).find("no rows"), std::string::npos);
  // zero quaternion, non-rotation matrix, bad frame, u out of range, late comment
  EXPECT_NE(errorOf("qx,qy,qz,qw,x,y,z\n0,0,0,0,1,2,3\n").find("field 'qx'"), std::string::npos);
  EXPECT_NE(errorOf(head + "0,0,0,0,0,1,0,0,0\n").find("field 'q1'"), std::string::npos);
  EXPECT_NE(errorOf("m00,m01,m02,m03,m10,m11,m12,m13,m20,m21,m22,m23\n2,0,0,0,0,1,0,0,0,0,1,0\n")
                .find("rotation"),
            std::string::npos);
  EXPECT_NE(errorOf("t,frame,q1,q2,q3,q4,q0_1,q0_2,q0_3,q0_4\n0,1.5,0,0,0,1,0,0,0,0\n").find("field 'frame'"),
            std::string::npos);
  EXPECT_NE(errorOf(head + "1.5,0,0,0,1,0,0,0,0\n").find("field 'u'"), std::string::npos);
  EXPECT_NE(errorOf(head + ok + "# late\n").find("comment line after the header"), std::string::npos);
}

TEST(PoseCsv, WriterRejectsWhatItCannotWrite) {
  std::mt19937_64 rng(3);
  PoseTable t = sampleTable(rng, LeadColumns::kNone, 2);
  t.rows[0].label = "a,b";
  EXPECT_THROW(formatPoseCsv(t, PoseColumns::kDualQuat), std::invalid_argument);
  t.rows[0].label = "a";
  t.rows[1].pose->dual.x = NAN;
  EXPECT_THROW(formatPoseCsv(t, PoseColumns::kDualQuat), std::invalid_argument);
  t.rows[1].pose = DualQuaternion{Quaternion::zero(), Quaternion::zero()};
  EXPECT_THROW(formatPoseCsv(t, PoseColumns::kQuat), DegeneratePose);
  EXPECT_THROW(t.metadata.set("a:b", "c"), std::invalid_argument);
  EXPECT_THROW(t.metadata.set("a", "c\nd"), std::invalid_argument);
  EXPECT_THROW(parsePoseColumns("xyz"), std::invalid_argument);
  for (PoseColumns c : {PoseColumns::kDualQuat, PoseColumns::kQuat, PoseColumns::kEuler, PoseColumns::kMatrix})
    EXPECT_EQ(parsePoseColumns(toString(c)), c);
}

TEST(PoseCsv, FilesAndPaperTables) {
  std::mt19937_64 rng(4);
  const PoseTable t = sampleTable(rng, LeadColumns::kCapture, 5);
  const auto path = std::filesystem::path(DQM_BINARY_DIR) / "pose_csv_test_roundtrip.csv";
  writePoseCsv(path, t, PoseColumns::kMatrix);
  const PoseTable r = readPoseCsv(path);
  EXPECT_EQ(r.columns, PoseColumns::kMatrix);
  ASSERT_EQ(r.rows.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) expectSamePose(*r.rows[i].pose, *t.rows[i].pose, 1e-12, 1e-10);
  std::filesystem::remove(path);
  try {
    (void)readPoseCsv(std::filesystem::path(DQM_BINARY_DIR) / "does_not_exist.csv");
    ADD_FAILURE();
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("does_not_exist.csv"), std::string::npos);
  }
  // the paper tables read through the same entry point, labels kept
  std::filesystem::path dir = std::filesystem::path(DQM_SHARED_DIR) / "data/paper_tables";
  if (!std::filesystem::exists(dir)) dir = std::filesystem::path(DQM_DATA_DIR) / "paper_tables";
  const PoseTable p = readPoseCsv(dir / "table_3_1_planar.csv");
  EXPECT_TRUE(p.has_label);
  EXPECT_EQ(p.rows.front().label, "C1");
  EXPECT_EQ(*p.metadata.find("kind"), "key positions");
  // read into W pixels (issue 13 item 3): as export, render and the studio read the table
  EXPECT_EQ(*p.metadata.find("units"), "px");
  EXPECT_EQ(p.rows.front().pose->array(), readTracks(dir / "table_3_1_planar.csv").tracks.at(0).poses.at(0)->array());
  EXPECT_GE(p.rows.size(), 8u);
}

// The status column (`dqmotion capture`'s rows): written last, read back row by row, in every
// column set; a row without a pose keeps its reason, and status text with a comma is refused.
TEST(PoseCsv, StatusColumnRoundTripsWithGaps) {
  std::mt19937_64 rng(41);
  for (PoseColumns cols : {PoseColumns::kDualQuat, PoseColumns::kQuat, PoseColumns::kEuler, PoseColumns::kMatrix}) {
    PoseTable t = sampleTable(rng, LeadColumns::kCapture);
    t.has_status = true;
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      t.rows[i].status = "ok";
      if (i % 4 == 2) {
        t.rows[i].pose.reset();
        t.rows[i].status = "missing hand";
      }
    }
    const std::string text = formatPoseCsv(t, cols);
    const std::size_t from = text.find("\nt,frame,") + 1;
    const std::string head = text.substr(from, text.find('\n', from) - from);
    EXPECT_EQ(head.substr(head.rfind(',') + 1), "status") << head;
    const PoseTable back = parsePoseCsv(text, "status.csv");
    EXPECT_TRUE(back.has_status);
    ASSERT_EQ(back.rows.size(), t.rows.size());
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      EXPECT_EQ(back.rows[i].status, t.rows[i].status) << i;
      EXPECT_EQ(back.rows[i].pose.has_value(), t.rows[i].pose.has_value()) << i;
      if (t.rows[i].pose) expectSamePose(*back.rows[i].pose, *t.rows[i].pose, 1e-12, 1e-9);
    }
    t.rows[0].status = "lost, then found";
    EXPECT_THROW((void)formatPoseCsv(t, cols), std::invalid_argument);
  }
  // Files without the column read as before: no status.
  PoseTable plain = sampleTable(rng, LeadColumns::kCapture);
  EXPECT_FALSE(parsePoseCsv(formatPoseCsv(plain, PoseColumns::kDualQuat), "plain.csv").has_status);
}

// A points table written by formatPointsCsv reads back through tracksFromPointsCsv: one joint track
// per part in first-seen order, each point as d with the identity rotation, gaps where a row has
// none, the frame from its header; bad cells are refused before anything is written.
TEST(PointsCsv, WrittenTablesReadBackAsJointTracks) {
  PoseMetadata md;
  md.comments.push_back("dqmotion capture");
  md.entries.emplace_back("frame", "C (metres, x right, y up, z toward the viewer)");
  md.entries.emplace_back("units", "m");
  md.entries.emplace_back("capture mode", "spatial joint capture: head, left knee");
  std::vector<PointRow> rows;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> x(-2.0, 2.0);
  for (int k = 0; k < 20; ++k)
    for (const char* part : {"head", "left-knee"}) {
      PointRow r{k / 30.0, 100 + k, part, Vec3(x(rng), x(rng), -1.0 - 0.1 * k), "ok"};
      if (k == 7 && std::string(part) == "left-knee") {
        r.point.reset();
        r.status = "low visibility";
      }
      rows.push_back(r);
    }
  const std::string text = formatPointsCsv(md, rows);
  EXPECT_EQ(text.rfind("# dqmotion capture\n# frame: C", 0), 0u);
  const TrackSet set = tracksFromPointsCsv(text, "points.csv");
  EXPECT_EQ(set.frame, capture::PoseFrame::kCamera);
  ASSERT_EQ(set.tracks.size(), 2u);
  EXPECT_EQ(set.tracks[0].partSlug(), "head");
  EXPECT_EQ(set.tracks[1].partSlug(), "left-knee");
  for (std::size_t p = 0; p < 2; ++p) {
    const PoseTrack& tr = set.tracks[p];
    ASSERT_EQ(tr.poses.size(), 20u);
    for (std::size_t k = 0; k < 20; ++k) {
      const PointRow& r = rows[2 * k + p];
      EXPECT_EQ(tr.t[k], r.t);
      EXPECT_EQ(tr.frame[k], r.frame);
      ASSERT_EQ(tr.poses[k].has_value(), r.point.has_value()) << k;
      if (r.point) {
        EXPECT_LT((translation(*tr.poses[k]) - *r.point).norm(), 1e-12);
      }
    }
  }
  rows[3].part = "left,knee";
  EXPECT_THROW((void)formatPointsCsv(md, rows), std::invalid_argument);
  rows[3].part = "left-knee";
  rows[4].point = Vec3(std::nan(""), 0, 0);
  EXPECT_THROW((void)formatPointsCsv(md, rows), std::invalid_argument);
}
