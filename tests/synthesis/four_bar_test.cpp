// Four-bars: position analysis against independently generated linkages, defects (circuit,
// branch, order), Grashof type, ranking of synthesized candidates, the coupler's motion, and the
// paper's Table 3.1.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/paper_tables.hpp"
#include "dqm/io/paper_tables.hpp"
#include "dqm/synthesis/planar.hpp"
#include "synthesis/known_linkages.hpp"

using namespace dqm;
using namespace dqm::synthesis;
using namespace dqm::synthesis::test;

namespace {

std::vector<PlanarPose> keysAt(const Known4R& k, const std::vector<double>& t,
                               const std::vector<int>& s) {
  std::vector<PlanarPose> keys;
  for (std::size_t i = 0; i < t.size(); ++i) keys.push_back(*k.at(t[i], s[i]));
  return keys;
}

}  // namespace

TEST(FourBar, PositionAnalysisReachesTheKeysOfTheKnownLinkage) {
  const Known4R k = crankRocker();
  const auto keys = keysAt(k, {0.3, 1.2, 2.0, 3.1, 4.4}, {1, 1, 1, 1, 1});
  const Evaluation e = evaluate(k.linkage(), keys);
  EXPECT_LT(e.max_residual, 1e-6 * 120);
  EXPECT_LT(e.max_rotation_error, 1e-8);
  EXPECT_FALSE(e.defects.circuit);
  EXPECT_FALSE(e.defects.branch);
  EXPECT_FALSE(e.defects.order);
  EXPECT_EQ(e.grashof, "crank-rocker");
  EXPECT_TRUE(e.driver_full_range);
  // the transmission angle at each key lies in the range reported over the motion
  ASSERT_TRUE(e.transmission_min && e.transmission_max);
  for (const auto& key : keys) {
    const Vec2 P1 = key.apply(k.m1), P2 = key.apply(k.m2);
    const Vec2 c = P2 - P1, o = P2 - k.f2;
    const double mu = std::acos(c.dot(o) / (c.norm() * o.norm())) * 180 / M_PI;
    EXPECT_GE(mu, *e.transmission_min - 1e-6);
    EXPECT_LE(mu, *e.transmission_max + 1e-6);
  }
}

TEST(FourBar, KeysOnBothAssembliesOfACrankRockerAreACircuitDefect) {
  const Known4R k = crankRocker();
  const Evaluation e =
      evaluate(k.linkage(), keysAt(k, {0.3, 1.2, 2.0, 3.1, 4.4}, {1, 1, 1, -1, -1}));
  EXPECT_LT(e.max_residual, 1e-6 * 120);  // every key is reachable ...
  EXPECT_TRUE(e.defects.circuit);         // ... but not on one assembly
  EXPECT_FALSE(e.recommended);
}

TEST(FourBar, KeysOutOfCrankOrderAreAnOrderDefect) {
  const Known4R k = crankRocker();
  const Evaluation e = evaluate(k.linkage(), keysAt(k, {0.3, 2.0, 1.2, 3.1, 4.4}, {1, 1, 1, 1, 1}));
  EXPECT_FALSE(e.defects.circuit);
  EXPECT_TRUE(e.defects.order);
  // clockwise order is an order too
  const Evaluation cw =
      evaluate(k.linkage(), keysAt(k, {4.4, 3.1, 2.0, 1.2, 0.3}, {1, 1, 1, 1, 1}));
  EXPECT_FALSE(cw.defects.order);
  EXPECT_EQ(cw.direction, -1);
}

TEST(FourBar, BothBranchesOfATripleRockerAreABranchDefect) {
  // non-Grashof: s + l = 1.6 + 3 > 1.8 + 2.2
  Known4R k{{0, 0}, {3, 0}, {0, 0}, Vec2(2.2, 0), 1.8, 1.6};
  // the crank angles where it assembles: one interval about t = 0
  std::vector<double> ok;
  for (int i = -3000; i <= 3000; ++i)
    if (k.at(i * M_PI / 3000, 1)) ok.push_back(i * M_PI / 3000);
  ASSERT_FALSE(ok.empty());
  const double lo = ok.front(), hi = ok.back();
  ASSERT_LT(hi - lo, 2 * M_PI - 0.1);  // the input rocks
  const double w = hi - lo;
  const auto keys = keysAt(
      k, {lo + 0.2 * w, lo + 0.4 * w, lo + 0.6 * w, lo + 0.5 * w, lo + 0.3 * w}, {1, 1, 1, -1, -1});
  const Evaluation e = evaluate(k.linkage(), keys);
  EXPECT_EQ(e.grashof, "non-Grashof (triple rocker)");
  EXPECT_FALSE(e.driver_full_range);
  EXPECT_LT(e.max_residual, 1e-6 * 3);
  EXPECT_FALSE(e.defects.circuit);  // one circuit: the branches join at the toggles
  EXPECT_TRUE(e.defects.branch);
}

TEST(FourBar, SynthesisRanksTheKnownLinkageFirstForEveryType) {
  // 4R
  {
    const Known4R k = crankRocker();
    const auto keys = keysAt(k, {0.3, 1.2, 2.0, 3.1, 4.4}, {1, 1, 1, 1, 1});
    const SynthesisResult r = synthesize(keys);
    ASSERT_FALSE(r.candidates.empty());
    const Evaluation& best = r.candidates.front();
    EXPECT_EQ(best.linkage.typeName(), "RRRR");
    EXPECT_LT(best.max_residual, 1e-6 * 120);
    EXPECT_TRUE(best.recommended);
    // ranked: recommended first, then by residual
    for (std::size_t i = 1; i < r.candidates.size(); ++i)
      if (r.candidates[i].recommended == r.candidates[i - 1].recommended &&
          r.candidates[i].defects.any() == r.candidates[i - 1].defects.any() &&
          r.candidates[i].recommended) {
        EXPECT_GE(r.candidates[i].max_residual, r.candidates[i - 1].max_residual);
      }
  }
  // slider-crank
  {
    KnownSliderCrank k{Vec2(10, 20),  Vec2(0.2, 0.1), Vec2(0.2, 0.1) + Vec2(3.2, 0.4),
                       Vec2(9, 20.4), unit(0.1),      1.0};
    std::vector<PlanarPose> keys;
    for (double t : {0.2, 1.1, 2.3, 3.0, 4.1, 5.2}) keys.push_back(*k.at(t, 1));
    const SynthesisResult r = synthesize(keys, {{DyadType::kRR, DyadType::kPR}});
    bool found = false;
    for (const auto& c : r.candidates)
      found = found ||
              (c.linkage.typeName() == "RRRP" && c.max_residual < 1e-6 * 4 && !c.defects.circuit &&
               !c.defects.branch && !c.defects.order && c.grashof == "crank-slider");
    EXPECT_TRUE(found);
  }
  // inverted slider-crank
  {
    KnownInvertedSliderCrank k{Vec2(0, 0), Vec2(0.4, -0.3), unit(0.4), Vec2(2.5, 0.3), 1.0};
    std::vector<PlanarPose> keys;
    for (double t : {0.1, 0.9, 1.7, 2.8, 3.9, 5.0}) keys.push_back(k.at(t));
    const SynthesisResult r = synthesize(keys, {{DyadType::kRR, DyadType::kRP}});
    bool found = false;
    for (const auto& c : r.candidates)
      found = found || (c.linkage.typeName() == "RRPR" && c.max_residual < 1e-6 * 3 &&
                        !c.defects.circuit && !c.defects.branch && !c.defects.order);
    EXPECT_TRUE(found);
  }
  // elliptic trammel
  {
    const KnownTrammel k{2.0, Vec2(0.3, 0.2)};
    std::vector<PlanarPose> keys;
    for (double phi : {0.2, 0.6, 1.0, 1.5, 2.2, 2.6}) keys.push_back(k.at(phi));
    const SynthesisResult r = synthesize(keys, {{DyadType::kPR}});
    ASSERT_FALSE(r.candidates.empty());
    EXPECT_EQ(r.candidates.front().linkage.typeName(), "PRRP");
    EXPECT_LT(r.candidates.front().max_residual, 1e-6 * 2);
  }
}

TEST(FourBar, CouplerMotionSatisfiesBothDyadsAndPassesThroughTheKeys) {
  const Known4R k = crankRocker();
  const auto keys = keysAt(k, {0.3, 1.2, 2.0, 3.1, 4.4}, {1, 1, 1, 1, 1});
  const Evaluation e = evaluate(k.linkage(), keys);
  const auto motion = couplerMotion(e, 3601);
  ASSERT_EQ(motion.size(), 3601u);  // a crank: the whole turn assembles
  for (const auto& [t, p] : motion) {
    EXPECT_LT(std::abs(constraintError(e.linkage.a, p)), 1e-9 * 120);
    EXPECT_LT(std::abs(constraintError(e.linkage.b, p)), 1e-9 * 120);
  }
  // every key within the sampling step's travel of some sample (crank step 0.1 deg, radius 120 px)
  for (const auto& key : keys) {
    double best = INFINITY;
    for (const auto& [t, p] : motion) best = std::min(best, (p.d - key.d).norm());
    EXPECT_LT(best, 1.0);
  }
}

TEST(FourBar, NoisyKeysOfAFourBarGiveASmallGeometricResidual) {
  // noise 0.12 px (sigma) on 20 keys of the crank-rocker (scale 120): the best candidate's
  // max residual stays below 2 px (measured 0.8-1.1 px for 16-128 keys at this noise;
  // docs/synthesis.md §7)
  const Known4R k = crankRocker();
  std::mt19937_64 rng(9);
  std::normal_distribution<double> nd(0, 1);
  std::vector<PlanarPose> keys;
  for (int i = 0; i < 20; ++i) {
    PlanarPose p = *k.at(0.3 + 4.2 * i / 19.0, 1);
    p.theta += 1e-3 * nd(rng);
    p.d += 0.12 * Vec2(nd(rng), nd(rng));
    keys.push_back(p);
  }
  const SynthesisResult r = synthesize(keys, {{DyadType::kRR}});
  ASSERT_FALSE(r.candidates.empty());
  EXPECT_LT(r.candidates.front().max_residual, 2.0);
  EXPECT_TRUE(r.candidates.front().recommended);
}

TEST(FourBar, PaperTable31GivesARankedDefectCheckedList) {
  const io::PaperTable t = io::readPaperTable(dqm::testing::paperTable("table_3_1_planar.csv"));
  std::vector<PlanarPose> keys;
  for (const auto& q : t.poses()) {
    std::string why;
    const auto p = planarPose(q, 1e-6, &why);
    ASSERT_TRUE(p) << why;
    keys.push_back(*p);
  }
  ASSERT_EQ(keys.size(), 8u);
  const SynthesisResult r = synthesize(keys);
  ASSERT_FALSE(r.candidates.empty());
  for (const auto& c : r.candidates) {
    EXPECT_EQ(c.keys.size(), 8u);
    EXPECT_EQ(c.recommended, !c.defects.any());
    // the reported residual is the largest key residual
    double mx = 0;
    for (const auto& kf : c.keys) mx = std::max(mx, kf.residual);
    if (!c.defects.unreachable) {
      EXPECT_DOUBLE_EQ(c.max_residual, mx);
    }
  }
  for (std::size_t i = 1; i < r.candidates.size(); ++i)
    EXPECT_FALSE(r.candidates[i].recommended && !r.candidates[i - 1].recommended);
}

TEST(FourBar, ConstraintsExcludeCandidates) {
  const Known4R k = crankRocker();
  const auto keys = keysAt(k, {0.3, 1.2, 2.0, 3.1, 4.4}, {1, 1, 1, 1, 1});
  RankOptions o;
  o.max_length = 1.0;  // every link of this linkage is longer (120 px .. 365 px)
  const SynthesisResult r = synthesize(keys, {{DyadType::kRR}}, o);
  EXPECT_TRUE(r.candidates.empty());
  EXPECT_GT(r.excluded, 0u);
  RankOptions region;
  region.pivot_region = std::array<double, 4>{-1e4, -1e4, 1e4, 1e4};
  EXPECT_FALSE(synthesize(keys, {{DyadType::kRR}}, region).candidates.empty());
}
