// needs: io geometry
// Inputs the fuzzers once crashed on (fuzz/regressions/<target>/), replayed through the same
// readers in the ordinary test build: each must now give a ParseError or a table that writes back.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "dqm/io/error.hpp"
#include "dqm/io/pose_csv.hpp"
#include "dqm/io/session.hpp"
#include "dqm/io/trc.hpp"

namespace fs = std::filesystem;

namespace {
const fs::path kRegressions = fs::path(DQM_SOURCE_DIR) / "fuzz" / "regressions";

std::vector<std::pair<std::string, std::string>> inputs(const std::string& target) {
  std::vector<std::pair<std::string, std::string>> out;
  const fs::path dir = kRegressions / target;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::ifstream f(e.path(), std::ios::binary);
    std::ostringstream ss;
    ss << f.rdbuf();
    out.emplace_back(e.path().filename().string(), ss.str());
  }
  return out;
}
}  // namespace

TEST(FuzzRegressions, SessionReaderThrowsOnlyParseError) {
  // e.g. a number too large for a double ("0.37e112375") escaped as nlohmann's out_of_range.
  const auto in = inputs("session");
  EXPECT_FALSE(in.empty());
  for (const auto& [name, text] : in) {
    try {
      const auto s = dqm::io::parseSession(text, name);
      EXPECT_NO_THROW((void)dqm::io::parseSession(dqm::io::formatSession(s, false), "again")) << name;
    } catch (const dqm::io::ParseError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos);
    }
  }
}

TEST(FuzzRegressions, PoseCsvThatReadsAlsoWritesBack) {
  // e.g. a carriage return inside a comment line: read, then refused by the writer.
  const auto in = inputs("pose_csv");
  EXPECT_FALSE(in.empty());
  for (const auto& [name, text] : in) {
    try {
      const auto t = dqm::io::parsePoseCsv(text, name);
      EXPECT_NO_THROW((void)dqm::io::formatPoseCsv(t, dqm::io::PoseColumns::kDualQuat)) << name;
    } catch (const dqm::io::ParseError&) {
    }
  }
}

TEST(FuzzRegressions, TrcFrameNumbersBeyondALongAreAParseError) {
  // e.g. a Frame# of 1.6e42: converting it to long was undefined behaviour (UBSan).
  const auto in = inputs("trc");
  EXPECT_FALSE(in.empty());
  for (const auto& [name, text] : in) {
    try {
      (void)dqm::io::parseTrc(text, name);
    } catch (const dqm::io::ParseError&) {
    }
  }
}
