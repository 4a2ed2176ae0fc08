// Tests for format detection: every format recognised from content written by its own writer (or
// from the shared data), extensions for outputs, and files that are none of them.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/paper_tables.hpp"
#include "dqm/io/formats.hpp"
#include "dqm/io/error.hpp"
#include "dqm/io/seed_txt.hpp"
#include "dqm/io/session.hpp"
#include "dqm/io/trc.hpp"

using namespace dqm;
using namespace dqm::io;

namespace {
std::string table(const std::string& name) { return dqm::testing::paperTable(name); }
}  // namespace

TEST(Formats, PaperTablesFromTheSharedData) {
  for (const char* t : {"table_3_1_planar.csv", "table_3_2_spatial.csv", "table_4_1_femur.csv",
                        "table_4_2_spine.csv"})
    EXPECT_EQ(detectInputFormat(table(t)), FileFormat::kPaperTable) << t;
}

TEST(Formats, EachWriterOutputIsRecognised) {
  TrcTrajectories d;
  d.markers = {"a"};
  d.times = {0};
  d.positions = {{Vec3(1, 2, 3)}};
  EXPECT_EQ(detectFormat(formatTrc(d)), FileFormat::kTrc);

  Session s;
  EXPECT_EQ(detectFormat(formatSession(s)), FileFormat::kSessionJson);
  EXPECT_EQ(detectFormat(formatSession(s, false)), FileFormat::kSessionJson);

  SeedFile f;
  f.kind = SeedKind::kJointMotion;
  f.mode = SeedMode::kSpatial;
  f.parts = {{"head", {DualQuaternion::identity()}}};
  EXPECT_EQ(detectFormat(formatSeedTxt(f)), FileFormat::kSeedTxt);
}

TEST(Formats, PoseCsvColumnSets) {
  EXPECT_EQ(detectFormat("# kind: key positions\n# frame: W\nu,q1,q2,q3,q4,q0_1,q0_2,q0_3,q0_4\n0,0,0,0,1,0,0,0,0\n"),
            FileFormat::kPoseCsv);
  EXPECT_EQ(detectFormat("t,frame,qx,qy,qz,qw,x,y,z\n"), FileFormat::kPoseCsv);
  EXPECT_EQ(detectFormat("t,frame,rx,ry,rz,x,y,z,extra\n"), FileFormat::kPoseCsv);
  EXPECT_EQ(detectFormat("u,m00,m01,m02,m03,m10,m11,m12,m13,m20,m21,m22,m23\n"), FileFormat::kPoseCsv);
  // an incomplete column set is not a pose CSV
  EXPECT_EQ(detectFormat("t,frame,qx,qy,qz,x,y,z\n"), FileFormat::kUnknown);
  EXPECT_EQ(detectFormat("u,m00,m01,m02,m03,m10,m11,m12,m13,m20,m21,m22\n"), FileFormat::kUnknown);
}

TEST(Formats, LandmarkJsonlLine) {
  EXPECT_EQ(detectFormat("{\"t\":0,\"frame\":0,\"width\":640,\"height\":480,\"pose\":null,"
                         "\"left_hand\":null,\"right_hand\":null}\n{\"t\":0.03}\n"),
            FileFormat::kLandmarksJsonl);
  EXPECT_EQ(detectFormat("{\"something\": 1}\n"), FileFormat::kUnknown);
}

TEST(Formats, MediaByMagicBytes) {
  const std::string avi = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";
  if (std::filesystem::exists(avi)) {
    EXPECT_EQ(detectInputFormat(avi), FileFormat::kVideo);
  }
  const std::string png = "/usr/share/doc/opencv-doc/examples/data/box.png";
  if (std::filesystem::exists(png)) {
    EXPECT_EQ(detectInputFormat(png), FileFormat::kImage);
  }
  EXPECT_EQ(detectFormat(std::string("\0\0\0\x18" "ftypmp42", 12)), FileFormat::kVideo);
  EXPECT_EQ(detectFormat("\xff\xd8\xff\xe0"), FileFormat::kImage);
}

TEST(Formats, UnknownContent) {
  EXPECT_EQ(detectFormat(""), FileFormat::kUnknown);
  EXPECT_EQ(detectFormat("hello world\n"), FileFormat::kUnknown);
  EXPECT_EQ(detectFormat("# only comments\n"), FileFormat::kUnknown);
  EXPECT_THROW(detectInputFormat("/nonexistent/file.csv"), ParseError);
}

TEST(Formats, OutputExtensions) {
  EXPECT_EQ(outputFormatFromExtension("a/b.csv"), FileFormat::kPoseCsv);
  EXPECT_EQ(outputFormatFromExtension("b.CSV"), FileFormat::kPoseCsv);
  EXPECT_EQ(outputFormatFromExtension("b.json"), FileFormat::kSessionJson);
  EXPECT_EQ(outputFormatFromExtension("b.jsonl"), FileFormat::kLandmarksJsonl);
  EXPECT_EQ(outputFormatFromExtension("b.txt"), FileFormat::kSeedTxt);
  EXPECT_EQ(outputFormatFromExtension("b.trc"), FileFormat::kTrc);
  EXPECT_EQ(outputFormatFromExtension("b.BVH"), FileFormat::kBvh);
  EXPECT_EQ(outputFormatFromExtension("b.mp4"), FileFormat::kVideo);
  EXPECT_EQ(outputFormatFromExtension("b.png"), FileFormat::kImage);
  EXPECT_EQ(outputFormatFromExtension("b"), FileFormat::kUnknown);
  EXPECT_EQ(outputFormatFromExtension("b.xlsx"), FileFormat::kUnknown);
  EXPECT_EQ(toString(FileFormat::kTrc), "OpenSim TRC");
}
