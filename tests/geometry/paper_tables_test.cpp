// The seed's four tables of captured key positions (design §8), read with their layouts made explicit.
#include <gtest/gtest.h>

#include <fstream>

#include "common/paper_tables.hpp"
#include "common/random_poses.hpp"
#include "dqm/io/error.hpp"
#include "dqm/io/paper_tables.hpp"

using namespace dqm;

namespace {
std::string table(const std::string& name) { return dqm::testing::paperTable(name); }
// Entries are printed with 4-6 decimals: residuals of order 1e-4 are rounding, not error.
constexpr double kPrinted4 = 5e-5 * 8;  // 8 products of terms each rounded at 0.5e-4
}  // namespace

TEST(PaperTables, Table31PlanarIsUnitPluckerAndInTheImage) {
  const auto t = io::readPaperTable(table("table_3_1_planar.csv"));
  ASSERT_EQ(t.rows.size(), 8u);
  for (const auto& q : t.poses()) {
    EXPECT_NEAR(q.real.norm(), 1.0, 1e-5);
    EXPECT_LT(std::abs(q.pluckerResidual()), 1e-6);
    EXPECT_EQ(q.real.x, 0.0);  // planar: rotation about z only
    EXPECT_EQ(q.real.y, 0.0);
    const Vec3 d = translation(q);
    // planar wrist position in normalised image units
    EXPECT_NEAR(d.z(), 0.0, 1e-12);
    EXPECT_GT(d.x(), 0.0);
    EXPECT_LT(d.x(), 1.0);
    EXPECT_GT(d.y(), 0.0);
    EXPECT_LT(d.y(), 1.0);
    // and eqn 2.6 as printed gives the negated translation
    EXPECT_LT((translationSeedEqn26AsPrinted(q) + d).norm(), 1e-12);
  }
}

TEST(PaperTables, Table32SpatialIsScalarFirstHomogeneousWithUnitLengthD) {
  const auto t = io::readPaperTable(table("table_3_2_spatial.csv"));
  ASSERT_EQ(t.rows.size(), 8u);
  for (const auto& q : t.poses()) {
    const double n = q.real.norm();
    EXPECT_GT(n, 0.70);
    EXPECT_LT(n, 1.0 + 1e-3);
    // Plücker holds only with the scalar-first reading of BOTH halves
    EXPECT_LT(std::abs(q.pluckerResidual()), 2 * kPrinted4);
    EXPECT_NEAR(translation(q).norm(), 1.0, 0.05);  // the seed normalised positions
    const RigidTransform T = rigidFromDualQuat(q);
    EXPECT_TRUE(isRotation(T.R, 1e-12));
  }
}

TEST(PaperTables, Tables41And42AreUnitPlanarLimbPoses) {
  for (const char* name : {"table_4_1_femur.csv", "table_4_2_spine.csv"}) {
    const auto t = io::readPaperTable(table(name));
    ASSERT_EQ(t.rows.size(), 8u) << name;
    for (const auto& q : t.poses()) {
      EXPECT_NEAR(q.real.norm(), 1.0, 2e-5) << name;
      EXPECT_LT(std::abs(q.pluckerResidual()), 1e-12) << name;
      const Vec3 d = translation(q);
      EXPECT_NEAR(d.z(), 0.0, 1e-12);
      // the parent joint in normalised image units
      EXPECT_GT(d.x(), 0.0) << name;
      EXPECT_LT(d.x(), 1.0) << name;
      EXPECT_GT(d.y(), 0.0) << name;
      EXPECT_LT(d.y(), 1.0) << name;
    }
  }
}

TEST(PaperTables, RowC7OfTable41IsACopyOf42) {
  const auto femur = io::readPaperTable(table("table_4_1_femur.csv"));
  const auto spine = io::readPaperTable(table("table_4_2_spine.csv"));
  EXPECT_EQ(femur.rows[6].label, "C7");
  EXPECT_EQ(femur.rows[6].printed, spine.rows[6].printed);
}

TEST(PaperTables, BadFilesAreNamedErrors) {
  const std::string dir = std::string(DQM_BINARY_DIR) + "/test_tmp";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/table_3_1_bad.csv";
  {
    std::ofstream f(path);
    f << "label,q0,q1,q2,q3,q00,q10,q20,q30\nC1,0,0,abc,1,0,0,0,0\n";
  }
  try {
    io::readPaperTable(path);
    FAIL();
  } catch (const io::ParseError& e) {
    EXPECT_EQ(e.line(), 2u);
    EXPECT_EQ(e.field(), "q2");
  }
  {
    std::ofstream f(path);
    f << "label,q0,q1,q2,q3,q00,q10,q20,q30\nC1,0,0,0\n";
  }
  EXPECT_THROW(io::readPaperTable(path), io::ParseError);
  {
    std::ofstream f(path);
    f << "label,a,b\n";
  }
  EXPECT_THROW(io::readPaperTable(path), io::ParseError);
  EXPECT_THROW(io::readPaperTable(dir + "/table_3_1_missing.csv"), io::ParseError);
}
