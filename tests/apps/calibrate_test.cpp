// End-to-end: `dqmotion calibrate` on synthetic chessboard pictures of a camera with KNOWN
// intrinsics (tests/vision/synthetic_chessboard.hpp) and on OpenCV's own sample views; the bad
// inputs; and the shared --calibration / --fov options (apps/dqmotion/camera_options.hpp)
// (issue 12 item 1).
// Usage: apps_calibrate_test --dqmotion=PATH [gtest flags]
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "camera_options.hpp"
#include "common/progress_lines.hpp"
#include "common/scratch_dir.hpp"
#include "dqm/io/calibration_file.hpp"
#include "dqm/io/error.hpp"
#include "synthetic_chessboard.hpp"

using namespace dqm;
namespace fs = std::filesystem;
using dqm::testing::ChessboardRenderer;
using dqm::testing::TrueCamera;

namespace {
std::string g_dqmotion;

constexpr int kCols = 9, kRows = 6;
constexpr double kSquare = 20;

fs::path workDir() {
  return dqm::testing::scratchDir("apps_calibrate");
}

struct CliRun {
  int rc;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

CliRun run(const std::string& args) {
  const fs::path out = workDir() / "stdout.txt", err = workDir() / "stderr.txt";
  const std::string cmd =
      "'" + g_dqmotion + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

std::string q(const fs::path& p) {
  return "'" + p.string() + "'";
}

const TrueCamera& truth() {
  static const TrueCamera cam;  // fx = fy = 800, cx 330, cy 235, k1 -0.1, 640x480
  return cam;
}

const ChessboardRenderer& renderer() {
  static const ChessboardRenderer r(truth());
  return r;
}

// A folder of 15 board pictures (PNG), made once.
const fs::path& boards() {
  static const fs::path dir = [] {
    const fs::path d = workDir() / "boards";
    fs::create_directories(d);
    const auto poses = renderer().poses(15, kCols, kRows, kSquare, 21);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "board_%02zu.png", i);
      cv::imwrite((d / name).string(), renderer().render(kCols, kRows, kSquare, poses[i]));
    }
    return d;
  }();
  return dir;
}

const fs::path& noBoards() {
  static const fs::path dir = [] {
    const fs::path d = workDir() / "no_boards";
    fs::create_directories(d);
    for (int i = 0; i < 4; ++i) {
      cv::Mat img(480, 640, CV_8UC3);
      cv::theRNG().state = static_cast<std::uint64_t>(i + 1);
      cv::randu(img, 0, 255);
      cv::imwrite((d / ("empty_" + std::to_string(i) + ".png")).string(), img);
    }
    return d;
  }();
  return dir;
}

void expectTruth(const io::CalibrationRecord& r, double fTolerance = 0.01,
                 double cTolerance = 2.0) {
  const auto& k = r.intrinsics;
  EXPECT_NEAR(k.fx, truth().fx, fTolerance * truth().fx);
  EXPECT_NEAR(k.fy, truth().fy, fTolerance * truth().fy);
  EXPECT_NEAR(k.cx, truth().cx, cTolerance);
  EXPECT_NEAR(k.cy, truth().cy, cTolerance);
  ASSERT_TRUE(r.rms_px);
  EXPECT_LT(*r.rms_px, 0.5);
  EXPECT_EQ(k.width, truth().width);
  EXPECT_EQ(k.height, truth().height);
}

}  // namespace

TEST(CalibrateCli, RecoversTheKnownIntrinsicsAsYamlAndJson) {
  const fs::path yaml = workDir() / "calib.yaml", json = workDir() / "calib.json";
  const auto a = run("calibrate " + q(boards()) + " -o " + q(yaml) + " --board 9x6 --square 20");
  ASSERT_EQ(a.rc, 0) << a.out << a.err;
  EXPECT_NE(a.out.find("found in 15 of 15 frames looked at, 15 views used"), std::string::npos)
      << a.out;
  EXPECT_NE(a.out.find("rms reprojection error"), std::string::npos) << a.out;
  const auto r = io::readCalibrationFile(yaml);
  const auto& k = r.intrinsics;
  std::printf(
      "CLI recovered fx %.3f fy %.3f cx %.3f cy %.3f k1 %.5f, rms %.4f px (truth 800 800 330 235 "
      "-0.1)\n",
      k.fx, k.fy, k.cx, k.cy, k.k1, *r.rms_px);
  expectTruth(r);
  EXPECT_NEAR(k.k1, truth().k1, 0.02);
  EXPECT_EQ(r.views, 15);
  EXPECT_EQ(r.frames, 15);
  EXPECT_EQ(r.board_cols, 9);
  EXPECT_EQ(r.board_rows, 6);
  EXPECT_EQ(r.square_mm, 20);

  // JSON by the extension: the same numbers (the same views, deterministic)
  const auto b = run("calibrate " + q(boards()) + " -o " + q(json) + " --square 20");
  ASSERT_EQ(b.rc, 0) << b.out << b.err;
  EXPECT_EQ(slurp(json).front(), '{');
  const auto j = io::readCalibrationFile(json);
  EXPECT_EQ(j.intrinsics.fx, k.fx);
  EXPECT_EQ(j.intrinsics.cy, k.cy);
  EXPECT_EQ(j.intrinsics.k1, k.k1);
  EXPECT_EQ(j.rms_px, r.rms_px);
  // nothing but the result beside it (written through a temporary)
  for (const auto& e : fs::directory_iterator(workDir()))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

TEST(CalibrateCli, EveryNthFrameAndMaxViews) {
  const fs::path out = workDir() / "every.yaml";
  const auto a = run("calibrate " + q(boards()) + " -o " + q(out) + " --every 3 --max-views 4");
  ASSERT_EQ(a.rc, 0) << a.out << a.err;
  const auto r = io::readCalibrationFile(out);
  EXPECT_EQ(r.frames, 5);  // frames 0, 3, 6, 9, 12
  EXPECT_EQ(r.views, 4);
  EXPECT_EQ(r.square_mm, 25);  // the default
  EXPECT_NE(a.out.find("found in 5 of 5 frames looked at, 4 views used"), std::string::npos)
      << a.out;
}

TEST(CalibrateCli, AVideoWorksToo) {
  const fs::path video = workDir() / "boards.avi";
  {
    cv::VideoWriter w(video.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                      cv::Size(640, 480));
    if (!w.isOpened()) GTEST_SKIP() << "this OpenCV cannot write MJPEG AVI";
    w.set(cv::VIDEOWRITER_PROP_QUALITY, 100);
    const auto poses = renderer().poses(12, kCols, kRows, kSquare, 33);
    for (const auto& p : poses) {
      const cv::Mat img = renderer().render(kCols, kRows, kSquare, p);
      for (int i = 0; i < 2; ++i) w.write(img);  // each pose for two frames
    }
  }
  const fs::path out = workDir() / "video.json";
  const auto a = run("calibrate " + q(video) + " -o " + q(out) + " --every 2 --square 20");
  ASSERT_EQ(a.rc, 0) << a.out << a.err;
  const auto r = io::readCalibrationFile(out);
  EXPECT_EQ(r.frames, 12);
  EXPECT_EQ(r.views, 12);
  expectTruth(r, 0.015, 3.0);  // JPEG-compressed frames: a little looser
}

TEST(CalibrateCli, OpenCvsOwnSampleViews) {
  // OpenCV's left01..left14.jpg (9x6 inner corners, 640x480), with OpenCV's own result beside them
  // in left_intrinsics.yml: fx = fy = 535.9, cx 342.3, cy 235.6 (calibrated with a fixed aspect
  // ratio).
  const fs::path samples = DQM_OPENCV_SAMPLES;
  if (!fs::exists(samples / "left01.jpg")) GTEST_SKIP() << "no OpenCV samples in " << samples;
  const fs::path dir = workDir() / "left";
  fs::create_directories(dir);
  for (const auto& e : fs::directory_iterator(samples)) {
    const std::string n = e.path().filename().string();
    if (n.size() == 10 && n.starts_with("left") && n.ends_with(".jpg"))
      fs::copy_file(e.path(), dir / n);
  }
  const fs::path out = workDir() / "left.yaml";
  const auto a = run("calibrate " + q(dir) + " -o " + q(out));
  ASSERT_EQ(a.rc, 0) << a.out << a.err;
  const auto r = io::readCalibrationFile(out);
  std::printf(
      "OpenCV samples: fx %.2f fy %.2f cx %.2f cy %.2f, rms %.3f px, %d views (OpenCV: 535.9 535.9 "
      "342.3 "
      "235.6)\n",
      r.intrinsics.fx, r.intrinsics.fy, r.intrinsics.cx, r.intrinsics.cy, *r.rms_px, *r.views);
  EXPECT_NEAR(r.intrinsics.fx, 535.9, 0.015 * 535.9);
  EXPECT_NEAR(r.intrinsics.fy, 535.9, 0.015 * 535.9);
  EXPECT_NEAR(r.intrinsics.cx, 342.3, 3);
  EXPECT_NEAR(r.intrinsics.cy, 235.6, 3);
  EXPECT_LT(*r.rms_px, 0.5);
}

TEST(CalibrateCli, NoChessboardSaysInHowManyFramesAndKeepsTheOldFile) {
  const fs::path out = workDir() / "keep.yaml";
  ASSERT_EQ(run("calibrate " + q(boards()) + " -o " + q(out) + " --max-views 5").rc, 0);
  const std::string before = slurp(out);
  const auto a = run("calibrate " + q(noBoards()) + " -o " + q(out));
  EXPECT_EQ(a.rc, 2) << a.out << a.err;
  EXPECT_NE(a.err.find("no 9x6 chessboard (inner corners) found in any of the 4 frames looked at"),
            std::string::npos)
      << a.err;
  // one error line (progress lines come and go with the machine's speed: not counted)
  EXPECT_EQ(dqm::test::nonProgressLines(a.err), 1u) << "one error line:\n" << a.err;
  EXPECT_EQ(slurp(out), before);
  // the wrong board size: not found either, and said so with the size asked for
  const auto b =
      run("calibrate " + q(boards()) + " -o " + q(workDir() / "x.yaml") + " --board 8x6 --every 5");
  EXPECT_EQ(b.rc, 2) << b.err;
  EXPECT_NE(b.err.find("no 8x6 chessboard (inner corners) found in any of the 3 frames looked at"),
            std::string::npos)
      << b.err;
}

TEST(CalibrateCli, BadInputsAndUsage) {
  const fs::path out = workDir() / "bad.yaml";
  const auto missing = run("calibrate " + q(workDir() / "no_such_video.mp4") + " -o " + q(out));
  EXPECT_EQ(missing.rc, 2) << missing.err;
  EXPECT_NE(missing.err.find("no_such_video.mp4"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(out));
  const std::string in = q(boards());
  EXPECT_EQ(run("calibrate " + in + " -o " + q(workDir() / "calib.xml")).rc, 1);  // not .yaml/.json
  EXPECT_EQ(run("calibrate " + in + " -o " + q(out) + " --board 9by6").rc, 1);
  EXPECT_EQ(run("calibrate " + in + " -o " + q(out) + " --board 1x6").rc, 1);
  EXPECT_EQ(run("calibrate " + in + " -o " + q(out) + " --every 0").rc, 1);
  EXPECT_EQ(run("calibrate " + in + " -o " + q(out) + " --square -3").rc, 1);
  EXPECT_EQ(run("calibrate " + in + " -o " + q(out) + " --max-views 2").rc, 1);
  EXPECT_EQ(run("calibrate " + in).rc, 1);  // -o is required
  EXPECT_FALSE(fs::exists(out));
  const auto help = run("calibrate --help");
  EXPECT_EQ(help.rc, 0);
  EXPECT_NE(help.out.find("60 deg"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("INNER corners"), std::string::npos) << help.out;
  EXPECT_NE(run("--help").out.find("calibrate"), std::string::npos);
}

// ---- the shared camera options ----------------------------------------------------------------

namespace {

// Parses `args` into a fresh app with the camera options; returns the options (or throws what
// CLI11 throws).
cli::CameraOptions parseCamera(std::vector<std::string> args) {
  CLI::App app{"test"};
  cli::CameraOptions o;
  cli::addCameraOptions(app, o);
  std::reverse(args.begin(), args.end());  // CLI11 takes a vector in reverse order
  app.parse(args);
  o.fov_option = nullptr;  // the app is gone (so fovGiven() is false): for --calibration and errors
  return o;
}

}  // namespace

TEST(CameraOptions, DefaultFovIsSaid) {
  CLI::App app{"test"};
  cli::CameraOptions o;
  cli::addCameraOptions(app, o);
  app.parse(std::vector<std::string>{});
  const auto k = cli::resolveCamera(o, 640, 480);
  EXPECT_NEAR(k.fx, 320 / std::tan(30 * 3.14159265358979323846 / 180), 1e-9);
  EXPECT_EQ(k.source, "fov 60 deg (default)");
  EXPECT_EQ(
      cli::cameraLine("capture", k).rfind("capture: camera: fov 60 deg (default): fx 554.3", 0), 0)
      << cli::cameraLine("capture", k);
  EXPECT_NE(app.help().find("default 60"), std::string::npos) << app.help();
}

TEST(CameraOptions, FovGiven) {
  CLI::App app{"test"};
  cli::CameraOptions o;
  cli::addCameraOptions(app, o);
  app.parse(std::vector<std::string>{"90", "--fov"});
  const auto k = cli::resolveCamera(o, 640, 480);
  EXPECT_DOUBLE_EQ(k.fx, 320);  // pinhole: (640/2) / tan(45 deg)
  EXPECT_EQ(k.source, "fov 90 deg");
}

TEST(CameraOptions, BadFovAndBothOptionsAreUsageErrors) {
  for (const char* bad : {"0", "180", "-10", "wide", "nan"})
    EXPECT_THROW(parseCamera({"--fov", bad}), CLI::ValidationError) << bad;
  EXPECT_THROW(parseCamera({"--fov", "70", "--calibration", "c.yaml"}), CLI::ExcludesError);
}

TEST(CameraOptions, CalibrationFileIsUsedScaledOrRefused) {
  io::CalibrationRecord rec;
  rec.intrinsics.width = 640;
  rec.intrinsics.height = 480;
  rec.intrinsics.fx = 801;
  rec.intrinsics.fy = 799;
  rec.intrinsics.cx = 330;
  rec.intrinsics.cy = 235;
  rec.intrinsics.k1 = -0.1;
  rec.rms_px = 0.05;
  rec.views = 12;
  const fs::path file = workDir() / "options.yaml";
  io::writeCalibrationFile(file, rec);
  const auto o = parseCamera({"--calibration", file.string()});
  const auto k = cli::resolveCamera(o, 640, 480);
  EXPECT_EQ(k.fx, 801);
  EXPECT_EQ(k.k1, -0.1);
  EXPECT_EQ(k.source, "calibration " + file.string() + " (rms 0.05 px, 12 views)");
  const auto big = cli::resolveCamera(o, 1280, 960);
  EXPECT_EQ(big.fx, 1602);
  EXPECT_NE(big.source.find("scaled from 640x480"), std::string::npos) << big.source;
  try {
    cli::resolveCamera(o, 1280, 720);
    FAIL() << "expected an error for another aspect ratio";
  } catch (const io::ParseError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(file.string()), std::string::npos) << m;
    EXPECT_NE(m.find("1280x720"), std::string::npos) << m;
  }
  // a malformed file: one ParseError naming it
  const fs::path broken = workDir() / "broken.yaml";
  std::ofstream(broken) << "fx: 800\nfy: [\n";
  try {
    cli::resolveCamera(parseCamera({"--calibration", broken.string()}), 640, 480);
    FAIL() << "expected a ParseError";
  } catch (const io::ParseError& e) {
    EXPECT_NE(std::string(e.what()).find(broken.string()), std::string::npos) << e.what();
  }
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.starts_with("--dqmotion=")) g_dqmotion = a.substr(11);
  }
  if (g_dqmotion.empty() || !fs::exists(g_dqmotion)) {
    std::fprintf(stderr, "usage: apps_calibrate_test --dqmotion=PATH_TO_DQMOTION\n");
    return 2;
  }
  return RUN_ALL_TESTS();
}
