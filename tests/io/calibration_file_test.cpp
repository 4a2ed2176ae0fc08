// The camera calibration file (io/calibration_file.hpp): YAML and JSON round trips, loadIntrinsics
// with scaling, and every malformed file as one ParseError naming the file (issue 12 item 1).
#include "dqm/io/calibration_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "common/scratch_dir.hpp"
#include "dqm/io/error.hpp"

using namespace dqm;
using namespace dqm::io;
namespace fs = std::filesystem;

namespace {

fs::path dir() {
  return dqm::testing::scratchDir("io_calibration_file");
}

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
}

CalibrationRecord sample() {
  CalibrationRecord r;
  auto& k = r.intrinsics;
  k.width = 640;
  k.height = 480;
  k.fx = 800.123456789;
  k.fy = 799.9876543;
  k.cx = 330.25;
  k.cy = 234.75;
  k.k1 = -0.1000001;
  k.k2 = 0.0123;
  k.p1 = 1e-4;
  k.p2 = -2.5e-4;
  k.k3 = -0.004;
  r.rms_px = 0.0412;
  r.views = 15;
  r.frames = 30;
  r.board_cols = 9;
  r.board_rows = 6;
  r.square_mm = 20;
  return r;
}

void expectSame(const CalibrationRecord& a, const CalibrationRecord& b) {
  const auto &x = a.intrinsics, &y = b.intrinsics;
  EXPECT_EQ(x.width, y.width);
  EXPECT_EQ(x.height, y.height);
  EXPECT_EQ(x.fx, y.fx);  // exact: numbers are written in their round-trip form
  EXPECT_EQ(x.fy, y.fy);
  EXPECT_EQ(x.cx, y.cx);
  EXPECT_EQ(x.cy, y.cy);
  EXPECT_EQ(x.k1, y.k1);
  EXPECT_EQ(x.k2, y.k2);
  EXPECT_EQ(x.p1, y.p1);
  EXPECT_EQ(x.p2, y.p2);
  EXPECT_EQ(x.k3, y.k3);
  EXPECT_EQ(a.rms_px, b.rms_px);
  EXPECT_EQ(a.views, b.views);
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_EQ(a.board_cols, b.board_cols);
  EXPECT_EQ(a.board_rows, b.board_rows);
  EXPECT_EQ(a.square_mm, b.square_mm);
}

// The error of reading `text` as file `name`; fails the test when there is none.
std::string errorOf(const std::string& name, const std::string& text) {
  const fs::path p = dir() / name;
  writeText(p, text);
  try {
    readCalibrationFile(p);
  } catch (const ParseError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(p.string()), std::string::npos) << "the error does not name the file: " << m;
    return m;
  } catch (const std::exception& e) {
    ADD_FAILURE() << name << ": not a ParseError: " << e.what();
    return e.what();
  }
  ADD_FAILURE() << name << ": read without an error:\n" << text;
  return "";
}

const char* kGoodYaml =
    "# a hand-written calibration\n"
    "---\n"
    "image_width: 640\n"
    "image_height: 480\n"
    "fx: 800\n"
    "fy: 800\n"
    "cx: 320  # centre\n"
    "cy: 240\n"
    "distortion: [-0.1, 0, 0, 0, 0]\n";

}  // namespace

TEST(CalibrationFile, RoundTripsInBothFormats) {
  for (const char* name : {"calib.yaml", "calib.yml", "calib.json", "CALIB.JSON"}) {
    const fs::path p = dir() / name;
    writeCalibrationFile(p, sample());
    expectSame(readCalibrationFile(p), sample());
    // no temporary is left beside it (written through AtomicFile)
    for (const auto& e : fs::directory_iterator(dir()))
      EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
  // the optional fields may be absent
  CalibrationRecord bare;
  bare.intrinsics = capture::intrinsicsFromFov(1280, 720, 70);
  for (auto f : {CalibrationFormat::kYaml, CalibrationFormat::kJson})
    expectSame(parseCalibration(formatCalibration(bare, f), "x", f), bare);
}

TEST(CalibrationFile, RandomRecordsRoundTrip) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 200; ++i) {
    CalibrationRecord r;
    auto& k = r.intrinsics;
    k.width = 100 + static_cast<int>(u(rng) * 4000);
    k.height = 100 + static_cast<int>(u(rng) * 3000);
    k.fx = 50 + u(rng) * 5000;
    k.fy = k.fx * (0.9 + 0.2 * u(rng));
    k.cx = u(rng) * k.width;
    k.cy = u(rng) * k.height;
    k.k1 = (u(rng) - 0.5) * 1e-1;
    k.k2 = (u(rng) - 0.5) * 1e-7;
    k.p1 = (u(rng) - 0.5) * 1e300;
    k.p2 = -0.0;
    k.k3 = u(rng) < 0.5 ? 0 : 1e-300;
    r.rms_px = u(rng);
    r.views = 1 + static_cast<int>(u(rng) * 50);
    r.frames = *r.views + static_cast<long>(u(rng) * 5000);
    for (auto f : {CalibrationFormat::kYaml, CalibrationFormat::kJson})
      expectSame(parseCalibration(formatCalibration(r, f), "x", f), r);
  }
}

TEST(CalibrationFile, ReadsTheDocumentedSubset) {
  const fs::path p = dir() / "hand.yaml";
  writeText(p, kGoodYaml);
  const auto r = readCalibrationFile(p);
  EXPECT_EQ(r.intrinsics.fx, 800);
  EXPECT_EQ(r.intrinsics.cx, 320);
  EXPECT_EQ(r.intrinsics.k1, -0.1);
  EXPECT_FALSE(r.rms_px);
  // four coefficients: k3 = 0; quoted strings, unknown keys and CRLF line ends are fine
  writeText(
      p,
      "%YAML 1.2\r\nimage_width: 640\r\nimage_height: 480\r\nfx: 800\r\nfy: 800\r\ncx: 320\r\n"
      "cy: 240\r\ndistortion: [-0.1, 0.01, 0, 0]\r\nboard: \"7x5\"\r\nmade_by: 'someone # not a "
      "comment'\r\n");
  const auto q = readCalibrationFile(p);
  EXPECT_EQ(q.intrinsics.k2, 0.01);
  EXPECT_EQ(q.intrinsics.k3, 0);
  EXPECT_EQ(q.board_cols, 7);
  EXPECT_EQ(q.board_rows, 5);
  // an unknown extension is sniffed
  const fs::path t = dir() / "calib.txt";
  writeText(t, formatCalibration(sample(), CalibrationFormat::kJson));
  expectSame(readCalibrationFile(t), sample());
  writeText(t, formatCalibration(sample(), CalibrationFormat::kYaml));
  expectSame(readCalibrationFile(t), sample());
}

TEST(CalibrationFile, MalformedFilesAreOneErrorNamingTheFile) {
  struct Case {
    const char* name;
    std::string text, expect;
  };
  const std::string good = kGoodYaml;
  auto without = [&](const std::string& key) {
    std::string s = good;
    const auto at = s.find(key + ":");
    return s.erase(at, s.find('\n', at) - at + 1);
  };
  auto with = [&](const std::string& key, const std::string& value) {
    std::string s = without(key);
    return s + key + ": " + value + "\n";
  };
  const std::vector<Case> cases = {
      {"empty.yaml", "", "empty"},
      {"comments.yaml", "# nothing\n\n", "empty"},
      {"binary.yaml", std::string("\x89PNG\r\n\x1a\n\0\0", 10), "key: value"},
      {"no_fx.yaml", without("fx"), "'fx': missing"},
      {"no_distortion.yaml", without("distortion"), "'distortion': missing"},
      {"text_fx.yaml", with("fx", "eight hundred"), "'fx': expected a finite number"},
      {"nan_fx.yaml", with("fx", ".nan"), "'fx'"},
      {"inf_fy.yaml", with("fy", "1e999"), "'fy'"},
      {"zero_fx.yaml", with("fx", "0"), "focal lengths"},
      {"negative_fy.yaml", with("fy", "-800"), "focal lengths"},
      {"cx_outside.yaml", with("cx", "700"), "principal point"},
      {"cy_negative.yaml", with("cy", "-1"), "principal point"},
      {"width_fraction.yaml", with("image_width", "640.5"),
       "'image_width': expected a whole number"},
      {"width_zero.yaml", with("image_width", "0"), "'image_width'"},
      {"short_distortion.yaml", with("distortion", "[-0.1, 0]"), "found 2"},
      {"long_distortion.yaml", with("distortion", "[0, 0, 0, 0, 0, 0, 0, 0]"), "found 8"},
      {"bad_coefficient.yaml", with("distortion", "[-0.1, x, 0, 0, 0]"),
       "'distortion': expected a finite number"},
      {"open_list.yaml", with("distortion", "[-0.1, 0, 0"), "must end with ']'"},
      {"scalar_distortion.yaml", with("distortion", "-0.1"), "expected a list"},
      {"nested.yaml", with("distortion", "\n  - -0.1\n  - 0"), "nested"},
      {"duplicate.yaml", good + "fx: 801\n", "'fx': given twice"},
      {"no_colon.yaml", good + "hello\n", "expected 'key: value'"},
      {"version.yaml", good + "dqmotion_calibration: 2\n", "version 2"},
      {"negative_rms.yaml", good + "rms_px: -1\n", "'rms_px'"},
      {"views_zero.yaml", good + "views: 0\n", "'views'"},
      {"frames_few.yaml", good + "views: 10\nframes: 3\n", "'frames'"},
      {"board.yaml", good + "board: nine by six\n", "'board': expected COLSxROWS"},
      {"square.yaml", good + "square_mm: 0\n", "'square_mm'"},
      {"quoted_fx.yaml", with("fx", "\"800"), "unterminated"},
      {"bad.json", "{\"image_width\": 640,", "not valid JSON"},
      {"array.json", "[1, 2, 3]", "expected a JSON object"},
      {"empty.json", "{}", "empty"},
      {"string_fx.json",
       R"({"image_width":640,"image_height":480,"fx":"800","fy":800,"cx":320,"cy":240,"distortion":[0,0,0,0,0]})",
       "'fx': expected a number"},
      {"null_cy.json",
       R"({"image_width":640,"image_height":480,"fx":800,"fy":800,"cx":320,"cy":null,"distortion":[0,0,0,0,0]})",
       "'cy': expected a number"},
      {"object_distortion.json",
       R"({"image_width":640,"image_height":480,"fx":800,"fy":800,"cx":320,"cy":240,"distortion":{"k1":0}})",
       "'distortion': expected a list"},
      {"string_coefficient.json",
       R"({"image_width":640,"image_height":480,"fx":800,"fy":800,"cx":320,"cy":240,"distortion":[0,"0",0,0,0]})",
       "'distortion': expected a number"},
      {"missing.json", R"({"image_width":640,"image_height":480})", "'fx': missing"},
  };
  for (const auto& c : cases) {
    const std::string m = errorOf(c.name, c.text);
    EXPECT_NE(m.find(c.expect), std::string::npos) << c.name << ": " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << c.name << ": not one line: " << m;
  }
  // a file that is not there
  try {
    readCalibrationFile(dir() / "no_such_file.yaml");
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_file.yaml"), std::string::npos);
  }
}

TEST(CalibrationFile, LoadIntrinsicsSaysWhereTheyCameFrom) {
  const fs::path p = dir() / "load.yaml";
  writeCalibrationFile(p, sample());
  const auto k = loadIntrinsics(p);
  EXPECT_EQ(k.source, "calibration " + p.string() + " (rms 0.0412 px, 15 views)");
  EXPECT_EQ(k.fx, sample().intrinsics.fx);
  // the same size: unchanged; half the size: scaled; the source says so
  EXPECT_EQ(loadIntrinsics(p, 640, 480).fx, k.fx);
  const auto half = loadIntrinsics(p, 320, 240);
  EXPECT_DOUBLE_EQ(half.fx, k.fx / 2);
  EXPECT_DOUBLE_EQ(half.cy, k.cy / 2);
  EXPECT_NE(half.source.find("scaled from 640x480"), std::string::npos) << half.source;
  // a bare file: no rms or views to tell
  const fs::path bare = dir() / "bare.yaml";
  writeText(bare, kGoodYaml);
  EXPECT_EQ(loadIntrinsics(bare).source, "calibration " + bare.string());
}

TEST(CalibrationFile, AnotherImageSizeIsOneErrorNamingTheFile) {
  const fs::path p = dir() / "size.json";
  writeCalibrationFile(p, sample());
  try {
    loadIntrinsics(p, 1280, 720);
    FAIL() << "expected an error";
  } catch (const ParseError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(p.string()), std::string::npos) << m;
    EXPECT_NE(m.find("640x480"), std::string::npos) << m;
    EXPECT_NE(m.find("1280x720"), std::string::npos) << m;
  }
}

TEST(CalibrationFile, WritingRefusesBadRecordsAndKeepsTheOldFile) {
  const fs::path p = dir() / "keep.yaml";
  writeCalibrationFile(p, sample());
  auto bad = sample();
  bad.intrinsics.fx = -1;
  EXPECT_THROW(writeCalibrationFile(p, bad), std::invalid_argument);
  expectSame(readCalibrationFile(p), sample());
  EXPECT_THROW(writeCalibrationFile(dir() / "calib.xml", sample()), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir() / "calib.xml"));
  EXPECT_EQ(calibrationFormatFor("a.YML"), CalibrationFormat::kYaml);
  EXPECT_FALSE(calibrationFormatFor("a.yaml.bak"));
}
