// The seed's four key-position tables (design §8) through every method at several degrees.
#include <gtest/gtest.h>

#include <filesystem>

#include "dqm/io/paper_tables.hpp"
#include "dqm/motion/motion.hpp"

using namespace dqm;
using namespace dqm::motion;

namespace {

std::filesystem::path tableDir() {
  const std::filesystem::path shared = std::filesystem::path(DQM_SHARED_DIR) / "data/paper_tables";
  if (std::filesystem::exists(shared)) return shared;
  return std::filesystem::path(DQM_DATA_DIR) / "paper_tables";
}

double maxAbsDiff(const DualQuaternion& a, const DualQuaternion& b) {
  double m = 0.0;
  for (int i = 0; i < 8; ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

}  // namespace

TEST(MotionPaperTables, EveryTableThroughEveryMethod) {
  const char* names[] = {"table_3_1_planar.csv", "table_3_2_spatial.csv", "table_4_1_femur.csv",
                         "table_4_2_spine.csv"};
  for (const char* name : names) {
    const auto table = io::readPaperTable(tableDir() / name);
    const auto keys = table.poses();
    ASSERT_GE(keys.size(), 8u) << name;
    auto aligned = keys;
    alignSigns(aligned);
    for (Method meth : {Method::kScrew, Method::kBezier, Method::kBSpline, Method::kInterpolate, Method::kFit}) {
      for (int p : {1, 2, 3, 5}) {
        for (auto par : {Parametrization::kUniform, Parametrization::kChord, Parametrization::kCentripetal}) {
          MotionSpec spec;
          spec.method = meth;
          spec.degree = p;
          spec.param = par;
          spec.fit_controls = 6;
          spec.distance_radius = 1.0;  // the tables' d are in normalised image units
          const Motion m = designMotion(keys, spec);
          const auto rigid = m.sampleRigid(101);
          ASSERT_EQ(rigid.size(), 101u);
          for (const auto& T : rigid) {
            EXPECT_TRUE(isRotation(T.R, 1e-9)) << name;
            EXPECT_TRUE(T.d.allFinite()) << name;
          }
          // both ends are the first and last key position for every method
          EXPECT_LT(maxAbsDiff(m.evaluate(0.0), aligned.front()), 1e-12) << name << " " << toString(meth);
          EXPECT_LT(maxAbsDiff(m.evaluate(1.0), aligned.back()), 1e-12) << name << " " << toString(meth);
          if (meth == Method::kInterpolate || meth == Method::kScrew) {
            for (std::size_t k = 0; k < keys.size(); ++k) {
              EXPECT_LT(maxAbsDiff(m.evaluate(m.keyParameters()[k]), aligned[k]), 1e-10)
                  << name << " " << toString(meth) << " p=" << p << " k=" << k;
            }
          }
        }
      }
    }
  }
}
