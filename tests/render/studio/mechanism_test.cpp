// The studio's Mechanism section driven without a window (issue 18 item 5): the script actions
// synthesize / mechanism-pick N / mechanism-phase P on the paper's planar Table 3.1 and spatial
// Table 3.2, the linkage in the 3D view's scene, the session round trip (and sessions without a
// mechanism still open), bad actions.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "common/paper_tables.hpp"
#include "common/scratch_dir.hpp"
#include "controller.hpp"
#include "dqm/io/session.hpp"

namespace fs = std::filesystem;
using namespace dqm;
using namespace dqm::studio;

namespace {

const std::string kPlanar = dqm::testing::paperTable("table_3_1_planar.csv");
const std::string kSpatial = dqm::testing::paperTable("table_3_2_spatial.csv");

fs::path dir() {
  return dqm::testing::scratchDir("studio_mechanism_test");
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(StudioMechanism, PlanarKeysGiveARankedListToPickAndAnimate) {
  Controller c;
  c.runAction("import " + kPlanar);
  ASSERT_EQ(c.keyCount(), 8u);
  const std::size_t linesBefore = c.motionScene().lines.size();
  c.runAction("synthesize");
  const Mechanism& m = c.mechanism;
  EXPECT_EQ(m.kind(), "planar-four-bar");
  ASSERT_GE(m.candidates().size(), 2u);
  // the list is ranked as the CLI's: recommended first, then by max residual
  for (std::size_t i = 1; i < m.candidates().size(); ++i) {
    const auto& a = m.candidates()[i - 1];
    const auto& b = m.candidates()[i];
    EXPECT_TRUE(a.recommended || !b.recommended);
    if (a.recommended == b.recommended && std::isfinite(b.max_residual)) {
      EXPECT_LE(a.max_residual, b.max_residual);
    }
    EXPECT_FALSE(b.defects.empty());
  }
  EXPECT_NE(c.message().find("four-bar candidates"), std::string::npos) << c.message();
  EXPECT_EQ(m.picked(), 0u);
  c.runAction("mechanism-pick 2");
  EXPECT_EQ(m.picked(), 1u);
  // the 3D view shows the linkage and its coupler, which moves with the phase
  const render::Scene s0 = c.motionScene();
  EXPECT_GT(s0.lines.size(), linesBefore);
  ASSERT_TRUE(m.coupler().has_value());
  c.runAction("mechanism-animate off");
  c.runAction("mechanism-phase 0");
  const RigidTransform a = *m.coupler();
  c.runAction("mechanism-phase 0.4");
  const RigidTransform b = *m.coupler();
  EXPECT_GT((a.d - b.d).norm() + (a.R - b.R).norm(), 1e-6);
  EXPECT_FALSE(m.animate);
  c.mechanism.advance(1.0);  // held: the phase stays
  EXPECT_DOUBLE_EQ(m.phase, 0.4);
  c.runAction("mechanism-animate on");
  c.mechanism.advance(0.6);
  EXPECT_NEAR(m.phase, 0.4 + 0.6 / m.period, 1e-12);
}

TEST(StudioMechanism, SpatialKeysGiveSphericalFourBars) {
  Controller c;
  c.runAction("import " + kSpatial);
  ASSERT_EQ(c.keyCount(), 8u);
  c.runAction("synthesize");
  const Mechanism& m = c.mechanism;
  EXPECT_EQ(m.kind(), "spherical-four-bar");
  ASSERT_FALSE(m.candidates().empty());
  EXPECT_EQ(m.residualUnit(), "deg");
  EXPECT_EQ(m.candidates().front().type, "RRRR");
  EXPECT_NE(m.translationNote().find("translations ignored"), std::string::npos);
  EXPECT_FALSE(c.motionScene().lines.empty());
  EXPECT_FALSE(m.path().empty());
}

TEST(StudioMechanism, SessionKeepsThePickAndOldSessionsStillOpen) {
  const fs::path plain = dir() / "plain.json", with = dir() / "with.json";
  {
    Controller c;
    c.runAction("import " + kPlanar);
    c.runAction("save-session " + plain.string());  // no mechanism yet: no field
    c.runAction("synthesize");
    c.runAction("mechanism-pick 3");
    c.runAction("mechanism-animate off");
    c.runAction("mechanism-phase 0.25");
    c.runAction("save-session " + with.string());
  }
  EXPECT_EQ(slurp(plain).find("\"mechanism\""), std::string::npos);
  const io::Session s = io::readSession(with);
  ASSERT_TRUE(s.mechanism.has_value());
  EXPECT_EQ(s.mechanism->kind, "planar-four-bar");
  EXPECT_EQ(s.mechanism->picked, 2);
  EXPECT_DOUBLE_EQ(s.mechanism->phase, 0.25);
  EXPECT_FALSE(s.mechanism->animate);
  Controller d;
  d.runAction("open-session " + with.string());
  EXPECT_EQ(d.mechanism.kind(), "planar-four-bar");
  EXPECT_EQ(d.mechanism.picked(), 2u);
  EXPECT_EQ(d.mechanism.candidates()[2].type, s.mechanism->type);
  EXPECT_DOUBLE_EQ(d.mechanism.phase, 0.25);
  EXPECT_NE(d.message().find("mechanism 3 restored"), std::string::npos) << d.message();
  Controller e;
  e.runAction("open-session " + plain.string());
  EXPECT_TRUE(e.mechanism.empty());
  EXPECT_EQ(e.keyCount(), 8u);
  // a mechanism naming a capture the session lacks is refused, naming the field
  std::string bad = slurp(with);
  const auto at = bad.find("\"capture\": \"", bad.find("\"mechanism\""));
  ASSERT_NE(at, std::string::npos);
  bad.insert(at + 12, "nobody ");
  std::ofstream(dir() / "bad.json") << bad;
  try {
    io::readSession(dir() / "bad.json");
    ADD_FAILURE() << "a mechanism of an unknown capture was read";
  } catch (const std::exception& x) {
    EXPECT_NE(std::string(x.what()).find("/mechanism/capture"), std::string::npos) << x.what();
  }
}

TEST(StudioMechanism, BadActionsAreClear) {
  Controller c;
  EXPECT_THROW(c.runAction("synthesize"), std::invalid_argument);  // no key positions
  EXPECT_THROW(c.runAction("mechanism-pick 1"), std::invalid_argument);
  c.runAction("import " + kPlanar);
  c.runAction("synthesize");
  EXPECT_THROW(c.runAction("mechanism-pick 0"), std::invalid_argument);
  EXPECT_THROW(c.runAction("mechanism-pick 100000"), std::invalid_argument);
  EXPECT_THROW(c.runAction("mechanism-pick x"), std::invalid_argument);
  EXPECT_THROW(c.runAction("mechanism-phase 2"), std::invalid_argument);
  EXPECT_THROW(c.runAction("mechanism-animate maybe"), std::invalid_argument);
  EXPECT_EQ(c.mechanism.picked(), 0u);  // a refusal changes nothing
  c.runAction("mechanism-clear");
  EXPECT_TRUE(c.mechanism.empty());
  // a new capture drops the mechanism of the old keys
  c.runAction("synthesize");
  c.runAction("import " + kSpatial);
  EXPECT_TRUE(c.mechanism.empty());
}
