// Tests for the OpenSim .trc reader/writer: round trips in every unit and axis convention,
// missing markers, foreign files without a dqmotion note, and every malformed case naming
// file, line and field.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "dqm/io/error.hpp"
#include "dqm/io/trc.hpp"

using namespace dqm;
using namespace dqm::io;

namespace {

TrcTrajectories randomTrajectories(unsigned seed, std::size_t frames, std::size_t markers) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-400.0, 400.0);
  TrcTrajectories d;
  for (std::size_t j = 0; j < markers; ++j) d.markers.push_back("marker " + std::to_string(j));
  for (std::size_t f = 0; f < frames; ++f) {
    d.times.push_back(static_cast<double>(f) / 30.0);
    std::vector<std::optional<Vec3>> row;
    for (std::size_t j = 0; j < markers; ++j) {
      if ((f + j) % 7 == 3)
        row.emplace_back(std::nullopt);
      else
        row.emplace_back(Vec3(u(rng), u(rng), u(rng)));
    }
    d.positions.push_back(row);
  }
  return d;
}

void expectSame(const TrcTrajectories& a, const TrcTrajectories& b, double tol) {
  ASSERT_EQ(a.markers, b.markers);
  ASSERT_EQ(a.times.size(), b.times.size());
  for (std::size_t f = 0; f < a.times.size(); ++f) {
    EXPECT_EQ(a.times[f], b.times[f]);
    ASSERT_EQ(a.positions[f].size(), b.positions[f].size());
    for (std::size_t j = 0; j < a.positions[f].size(); ++j) {
      ASSERT_EQ(a.positions[f][j].has_value(), b.positions[f][j].has_value()) << f << "," << j;
      if (a.positions[f][j]) {
        EXPECT_LE((*a.positions[f][j] - *b.positions[f][j]).norm(), tol);
      }
    }
  }
}

/// The ParseError a parse throws (fails the test if none).
ParseError parseErrorOf(const std::string& text) {
  try {
    parseTrc(text, "bad.trc");
  } catch (const ParseError& e) {
    return e;
  }
  ADD_FAILURE() << "no ParseError for:\n" << text;
  return ParseError("", 0, "", "");
}

std::string smallFile() {
  TrcTrajectories d;
  d.markers = {"right wrist", "left wrist"};
  d.times = {0.0, 0.5};
  d.positions = {{Vec3(1, 2, 3), Vec3(4, 5, 6)}, {Vec3(7, 8, 9), std::nullopt}};
  TrcWriteOptions o;
  o.units = TrcUnits::kPixels;
  return formatTrc(d, o);
}

std::vector<std::string> linesOf(const std::string& s) {
  std::vector<std::string> out;
  std::size_t a = 0, b;
  while ((b = s.find('\n', a)) != std::string::npos) {
    out.push_back(s.substr(a, b - a));
    a = b + 1;
  }
  return out;
}
std::string joinLines(const std::vector<std::string>& l) {
  std::string s;
  for (const auto& x : l) s += x + "\n";
  return s;
}

}  // namespace

TEST(Trc, RoundTripEveryUnitAndAxes) {
  const auto d = randomTrajectories(7, 40, 13);
  for (TrcUnits u : {TrcUnits::kMillimetres, TrcUnits::kMetres, TrcUnits::kPixels})
    for (TrcAxes a : {TrcAxes::kW, TrcAxes::kOpenSim})
      for (double scale : {1000.0, 280.0}) {
        TrcWriteOptions o;
        o.units = u;
        o.axes = a;
        o.px_per_m = scale;
        o.source = "unit test";
        const TrcFile back = parseTrc(formatTrc(d, o), "rt.trc");
        EXPECT_EQ(back.units, u);
        EXPECT_EQ(back.axes, a);
        EXPECT_EQ(back.px_per_m, scale);
        EXPECT_EQ(back.source, "unit test");
        EXPECT_TRUE(back.assumptions.empty());
        // one multiplication and one division by the scale: a few ulps of |p| <= 700 px
        expectSame(d, back.data, 1e-12 * 700);
        EXPECT_NEAR(back.data.data_rate, 30.0, 1e-9);
        ASSERT_EQ(back.frame_numbers.size(), 40u);
        EXPECT_EQ(back.frame_numbers.front(), 1);
      }
}

TEST(Trc, PixelsInWAreWrittenExactly) {
  const auto d = randomTrajectories(3, 5, 2);
  TrcWriteOptions o;
  o.units = TrcUnits::kPixels;
  expectSame(d, parseTrc(formatTrc(d, o), "px.trc").data, 0.0);
}

TEST(Trc, HeaderIsOpenSimLayout) {
  const auto l = linesOf(smallFile());
  ASSERT_GE(l.size(), 8u);
  EXPECT_EQ(l[0].rfind("PathFileType\t4\t(X/Y/Z)\t", 0), 0u);
  EXPECT_EQ(l[1],
            "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\t"
            "OrigNumFrames");
  EXPECT_EQ(l[2], "2\t2\t2\t2\tpx\t2\t1\t2");  // 2 frames 0.5 s apart: 2 Hz
  EXPECT_EQ(l[3], "Frame#\tTime\tright wrist\t\t\tleft wrist\t\t");
  EXPECT_EQ(l[4], "\t\tX1\tY1\tZ1\tX2\tY2\tZ2");
  EXPECT_EQ(l[5], "");
  EXPECT_EQ(l[6], "1\t0\t1\t2\t3\t4\t5\t6");
  EXPECT_EQ(l[7], "2\t0.5\t7\t8\t9\tNaN\tNaN\tNaN");  // missing: NaN (OpenSim)
}

TEST(Trc, AnEstimatedRateIsWrittenToNineDigits) {
  // 11 frames 0.1 s apart, times accumulated as a video's timestamps come (t += 0.1):
  // (n - 1) / span = 10.000000000000002
  TrcTrajectories d;
  d.markers = {"nose"};
  double t = 0;
  for (int k = 0; k <= 10; ++k, t += 0.1) {
    d.times.push_back(t);
    d.positions.push_back({Vec3(k, 0, 0)});
  }
  d.data_rate = 10.0 / (d.times.back() - d.times.front());
  ASSERT_NE(d.data_rate, 10.0);
  const auto l = linesOf(formatTrc(d));
  ASSERT_GE(l.size(), 3u);
  EXPECT_EQ(l[2].substr(0, 8), "10\t10\t11");
  d.data_rate = 29.97002997;  // NTSC: kept
  EXPECT_EQ(linesOf(formatTrc(d))[2].substr(0, 11), "29.97003\t29");
}

TEST(Trc, OpenSimAxesAreAProperRotationOfW) {
  TrcTrajectories d;
  d.markers = {"a"};
  d.times = {0};
  d.positions = {{Vec3(1, 2, 3)}};
  TrcWriteOptions o;
  o.units = TrcUnits::kPixels;
  o.axes = TrcAxes::kOpenSim;
  const auto l = linesOf(formatTrc(d, o));
  EXPECT_EQ(l[6], "1\t0\t3\t2\t-1");  // X = z (forward), Y = y (up), Z = -x (subject's right)
}

TEST(Trc, MillimetresUseTheStatedScale) {
  TrcTrajectories d;
  d.markers = {"a"};
  d.times = {0};
  d.positions = {{Vec3(100, -50, 25)}};
  TrcWriteOptions o;  // mm, 1000 px per m: 1 px = 1 mm
  auto l = linesOf(formatTrc(d, o));
  EXPECT_EQ(l[6], "1\t0\t100\t-50\t25");
  EXPECT_NE(l[0].find("px_per_m=1000"), std::string::npos);
  o.units = TrcUnits::kMetres;
  o.px_per_m = 500;  // 500 px per metre: 100 px = 0.2 m
  l = linesOf(formatTrc(d, o));
  EXPECT_EQ(l[6], "1\t0\t0.2\t-0.1\t0.05");
}

TEST(Trc, ForeignFileWithoutNoteUsesStatedAssumptions) {
  const std::string text =
      "PathFileType\t4\t(X/Y/Z)\twalk.trc\n"
      "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\t"
      "OrigNumFrames\n"
      "60.00\t60.00\t2\t1\tm\t60.00\t1\t2\n"
      "Frame#\tTime\tRASI\t\t\n"
      "\t\tX1\tY1\tZ1\t\n"
      "\n"
      "1\t0.000\t1.0\t0.9\t0.2\t\n"
      "2\t0.017\t1.1\t0.9\t0.2\t\n";
  TrcReadOptions ro;
  ro.px_per_m = 200;
  const TrcFile f = parseTrc(text, "walk.trc", ro);
  ASSERT_EQ(f.assumptions.size(), 1u);
  EXPECT_NE(f.assumptions[0].find("200"), std::string::npos);
  EXPECT_EQ(f.data.markers, std::vector<std::string>{"RASI"});
  EXPECT_NEAR(f.data.positions[1][0]->x(), 220.0, 1e-9);  // 1.1 m * 200 px/m
  EXPECT_EQ(f.data.data_rate, 60.0);
}

TEST(Trc, Detection) {
  EXPECT_TRUE(looksLikeTrc(smallFile()));
  EXPECT_FALSE(looksLikeTrc("t,frame,q1\n"));
}

TEST(Trc, WriterRejectsInconsistentInput) {
  TrcTrajectories d;
  d.markers = {"a"};
  d.times = {0, 1};
  d.positions = {{Vec3(1, 2, 3)}};
  EXPECT_THROW(formatTrc(d), std::invalid_argument);
  d.positions.push_back({Vec3(1, 2, 3), Vec3(1, 1, 1)});
  EXPECT_THROW(formatTrc(d), std::invalid_argument);
  d.positions[1] = {Vec3(NAN, 0, 0)};
  EXPECT_THROW(formatTrc(d), std::invalid_argument);
  d.positions[1] = {Vec3(0, 0, 0)};
  d.markers = {"a\tb"};
  EXPECT_THROW(formatTrc(d), std::invalid_argument);
  d.markers = {"a"};
  TrcWriteOptions o;
  o.px_per_m = 0;
  EXPECT_THROW(formatTrc(d, o), std::invalid_argument);
  EXPECT_NO_THROW(formatTrc(d));
}

TEST(Trc, MalformedFilesNameFileLineAndField) {
  const auto good = linesOf(smallFile());
  struct Case {
    std::size_t line;  // 1-based line to replace (0 = truncate instead)
    std::string replacement;
    std::size_t wantLine;
    std::string wantField;
  };
  const std::vector<Case> cases = {
      {1, "PathFileTyp\t4\t(X/Y/Z)\tx.trc", 1, "PathFileType"},
      {1, "PathFileType\t3\t(X/Y/Z)\tx.trc", 1, "PathFileType"},
      {1, "PathFileType\t4\t(X/Y/Z)\tx.trc\tdqmotion: axes=W px_per_m=-2", 1, "px_per_m"},
      {1, "PathFileType\t4\t(X/Y/Z)\tx.trc\tdqmotion: axes=Q px_per_m=2", 1, "axes"},
      {2, "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame",
       2, "OrigNumFrames"},
      {3, "2\t2\t2\t2\tinch\t2\t1\t2", 3, "Units"},
      {3, "x\t2\t2\t2\tpx\t2\t1\t2", 3, "DataRate"},
      {3, "2\t2\t2.5\t2\tpx\t2\t1\t2", 3, "NumFrames"},
      {3, "2\t2\t2\t3\tpx\t2\t1\t2", 4, "NumMarkers"},
      {3, "2\t2\t2\t2\tpx\t2\t1", 3, "OrigNumFrames"},
      {4, "Frame\tTime\tright wrist\t\t\tleft wrist\t\t", 4, "Frame#"},
      {5, "\t\tX1\tY1\tZ1\tX2\tZ2\tY2", 5, "Y2"},
      {7, "1\t0\t1\t2\t3\t4\t5", 7, "columns"},
      {7, "1\t0\t1\tabc\t3\t4\t5\t6", 7, "Y1"},
      {7, "1\t0\t1\tnan\t3\t4\t5\t6", 7, "Y1"},
      {7, "1\t0\t1\t2\tinf\t4\t5\t6", 7, "Z1"},
      {7, "1\t0\t1\t\t3\t4\t5\t6", 7, "Y1"},
      {7, "1\tt\t1\t2\t3\t4\t5\t6", 7, "Time"},
      {7, "one\t0\t1\t2\t3\t4\t5\t6", 7, "Frame#"},
  };
  for (const auto& c : cases) {
    auto l = good;
    l[c.line - 1] = c.replacement;
    const ParseError e = parseErrorOf(joinLines(l));
    EXPECT_EQ(e.file(), "bad.trc") << c.replacement;
    EXPECT_EQ(e.line(), c.wantLine) << c.replacement << " -> " << e.what();
    EXPECT_EQ(e.field(), c.wantField) << c.replacement << " -> " << e.what();
  }
  // truncated: last data row missing; and header only
  auto l = good;
  l.pop_back();
  ParseError e = parseErrorOf(joinLines(l));
  EXPECT_EQ(e.field(), "NumFrames");
  EXPECT_EQ(e.line(), 8u);
  l.resize(3);
  e = parseErrorOf(joinLines(l));
  EXPECT_EQ(e.line(), 4u);
  EXPECT_EQ(e.field(), "Frame#");
  // an extra row beyond NumFrames
  l = good;
  l.push_back("3\t1\t1\t2\t3\t4\t5\t6");
  e = parseErrorOf(joinLines(l));
  EXPECT_EQ(e.line(), 9u);
  EXPECT_EQ(e.field(), "NumFrames");
  // empty file
  e = parseErrorOf("");
  EXPECT_EQ(e.line(), 1u);
}

TEST(Trc, MissingFileIsAParseError) {
  EXPECT_THROW(readTrc("/nonexistent/dir/x.trc"), ParseError);
}
