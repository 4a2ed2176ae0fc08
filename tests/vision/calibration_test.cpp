// Camera calibration (vision/calibration.hpp) on synthetic chessboard pictures of a camera with
// KNOWN intrinsics (synthetic_chessboard.hpp): fx, fy within 1%, cx, cy within 2 px, RMS < 0.5 px;
// the board found where it is; the bad inputs (issue 12 item 1).
#include "dqm/vision/calibration.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <filesystem>
#include <random>
#include <string>

#include "dqm/capture/camera_model.hpp"
#include "synthetic_chessboard.hpp"

using namespace dqm;
using namespace dqm::vision;
namespace fs = std::filesystem;
using dqm::testing::BoardPose;
using dqm::testing::ChessboardRenderer;
using dqm::testing::TrueCamera;

namespace {

constexpr int kCols = 9, kRows = 6;
constexpr double kSquare = 20;

const TrueCamera& truth() {
  static const TrueCamera cam;  // fx = fy = 800, cx 330, cy 235, k1 -0.1, 640x480
  return cam;
}

const ChessboardRenderer& renderer() {
  static const ChessboardRenderer r(truth());
  return r;
}

fs::path scratch() {
  static const fs::path dir = [] {
    auto p = fs::temp_directory_path() / ("dqm_vision_calibration_" + std::to_string(::getpid()));
    fs::create_directories(p);
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(
          fs::temp_directory_path() / ("dqm_vision_calibration_" + std::to_string(::getpid())), ec);
    });
    return p;
  }();
  return dir;
}

// A folder of `n` board pictures (PNG, lossless), made once per name.
fs::path boardFolder(const std::string& name, int n, unsigned seed = 1) {
  const fs::path dir = scratch() / name;
  if (fs::exists(dir)) return dir;
  fs::create_directories(dir);
  const auto poses = renderer().poses(n, kCols, kRows, kSquare, seed);
  for (int i = 0; i < n; ++i) {
    char file[32];
    std::snprintf(file, sizeof file, "view_%03d.png", i);
    cv::imwrite((dir / file).string(),
                renderer().render(kCols, kRows, kSquare, poses[static_cast<std::size_t>(i)]));
  }
  return dir;
}

cv::Mat noise(unsigned seed) {
  cv::Mat img(truth().height, truth().width, CV_8UC3);
  cv::theRNG().state = seed;
  cv::randu(img, 0, 255);
  cv::GaussianBlur(img, img, cv::Size(0, 0), 3);
  return img;
}

CalibrationOptions boardOptions() {
  CalibrationOptions o;
  o.board_cols = kCols;
  o.board_rows = kRows;
  o.square_mm = kSquare;
  return o;
}

}  // namespace

TEST(Calibration, FindsTheCornersWhereTheyAre) {
  const auto poses = renderer().poses(4, kCols, kRows, kSquare, 5);
  for (const auto& p : poses) {
    const auto found = findChessboard(renderer().render(kCols, kRows, kSquare, p), kCols, kRows);
    ASSERT_TRUE(found);
    const auto want = renderer().corners(kCols, kRows, kSquare, p);
    ASSERT_EQ(found->size(), want.size());
    double worst = 0, sum = 0;
    for (std::size_t i = 0; i < want.size(); ++i) {
      const double e = cv::norm((*found)[i] - want[i]);
      worst = std::max(worst, e);
      sum += e;
    }
    const double mean = sum / static_cast<double>(want.size());
    std::printf("corner error: mean %.3f px, worst %.3f px\n", mean, worst);
    EXPECT_LT(mean, 0.1) << "corner error, px";
    EXPECT_LT(worst, 0.3) << "corner error, px";
  }
  EXPECT_FALSE(findChessboard(noise(1), kCols, kRows));
  EXPECT_FALSE(findChessboard(cv::Mat(), kCols, kRows));
}

TEST(Calibration, RecoversTheKnownIntrinsicsFromAFolder) {
  const fs::path dir = boardFolder("views15", 15);
  auto source = openSource(dir.string());
  long calls = 0;
  const auto r = calibrate(*source, boardOptions(), [&](long, int) { ++calls; });
  const auto& k = r.intrinsics;
  std::printf(
      "recovered fx %.3f fy %.3f cx %.3f cy %.3f k1 %.5f k2 %.5f p1 %.6f p2 %.6f k3 %.5f, rms %.4f "
      "px, "
      "%d views of %ld frames (truth fx 800 fy 800 cx 330 cy 235 k1 -0.1)\n",
      k.fx, k.fy, k.cx, k.cy, k.k1, k.k2, k.p1, k.p2, k.k3, r.rms_px, r.views, r.frames);
  EXPECT_NEAR(k.fx, truth().fx, 0.01 * truth().fx);
  EXPECT_NEAR(k.fy, truth().fy, 0.01 * truth().fy);
  EXPECT_NEAR(k.cx, truth().cx, 2.0);
  EXPECT_NEAR(k.cy, truth().cy, 2.0);
  EXPECT_NEAR(k.k1, truth().k1, 0.02);
  EXPECT_LT(r.rms_px, 0.5);
  EXPECT_EQ(r.views, 15);
  EXPECT_EQ(r.views_found, 15);
  EXPECT_EQ(r.frames, 15);
  EXPECT_EQ(calls, 15);
  EXPECT_EQ(k.width, 640);
  EXPECT_EQ(k.height, 480);
  EXPECT_FALSE(capture::intrinsicsProblem(k));
  EXPECT_NE(k.source.find("15 views"), std::string::npos) << k.source;

  // the model in capture/ projects as OpenCV does, with these intrinsics
  cv::Matx33d K(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  std::vector<double> d{k.k1, k.k2, k.p1, k.p2, k.k3};
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> xy(-0.4, 0.4), z(0.3, 5);
  std::vector<cv::Point3d> pts;
  for (int i = 0; i < 200; ++i) {
    const double depth = z(rng);
    pts.emplace_back(xy(rng) * depth, xy(rng) * depth, depth);
  }
  std::vector<cv::Point2d> cvPx;
  cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, d, cvPx);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto uv = capture::project(k, Vec3(pts[i].x, pts[i].y, pts[i].z));
    EXPECT_NEAR(uv.x(), cvPx[i].x, 1e-6);
    EXPECT_NEAR(uv.y(), cvPx[i].y, 1e-6);
  }
}

TEST(Calibration, EveryNthFrameAndAtMostMaxViews) {
  const fs::path dir = boardFolder("views15", 15);
  auto o = boardOptions();
  o.every = 2;
  auto source = openSource(dir.string());
  const auto r = calibrate(*source, o);
  EXPECT_EQ(r.frames, 8);  // frames 0, 2, ..., 14
  EXPECT_EQ(r.views, 8);
  EXPECT_EQ(r.view_frames.front(), 0);
  EXPECT_EQ(r.view_frames.back(), 14);

  o.every = 1;
  o.max_views = 5;
  auto again = openSource(dir.string());
  const auto s = calibrate(*again, o);
  EXPECT_EQ(s.frames, 15);
  EXPECT_EQ(s.views_found, 15);
  EXPECT_EQ(s.views, 5);
  EXPECT_EQ(s.view_frames, (std::vector<std::int64_t>{0, 4, 7, 11, 14}));  // spread evenly
  EXPECT_NE(s.intrinsics.source.find("5 views"), std::string::npos);
}

TEST(Calibration, NoChessboardSaysInHowManyFrames) {
  const fs::path dir = scratch() / "no_board";
  fs::create_directories(dir);
  for (int i = 0; i < 6; ++i)
    cv::imwrite((dir / ("f" + std::to_string(i) + ".png")).string(), noise(i + 1));
  auto source = openSource(dir.string());
  try {
    calibrate(*source, boardOptions());
    FAIL() << "expected ChessboardNotFound";
  } catch (const ChessboardNotFound& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("in any of the 6 frames looked at"), std::string::npos) << m;
    EXPECT_NE(m.find("9x6"), std::string::npos) << m;
    EXPECT_NE(m.find(dir.string()), std::string::npos) << m;
  }
  // the wrong board size is not found either
  auto o = boardOptions();
  o.board_cols = 7;
  o.board_rows = 4;
  auto boards = openSource(boardFolder("views4", 4, 9).string());
  try {
    calibrate(*boards, o);
    FAIL() << "expected ChessboardNotFound";
  } catch (const ChessboardNotFound& e) {
    EXPECT_NE(std::string(e.what()).find("7x4"), std::string::npos) << e.what();
  }
}

TEST(Calibration, TooFewViewsSaysHowMany) {
  const fs::path dir = scratch() / "two_boards";
  fs::create_directories(dir);
  const auto poses = renderer().poses(2, kCols, kRows, kSquare, 3);
  cv::imwrite((dir / "a.png").string(), renderer().render(kCols, kRows, kSquare, poses[0]));
  cv::imwrite((dir / "b.png").string(), noise(7));
  cv::imwrite((dir / "c.png").string(), renderer().render(kCols, kRows, kSquare, poses[1]));
  cv::imwrite((dir / "d.png").string(), noise(8));
  auto source = openSource(dir.string());
  try {
    calibrate(*source, boardOptions());
    FAIL() << "expected ChessboardNotFound";
  } catch (const ChessboardNotFound& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("found in only 2 of the 4 frames looked at"), std::string::npos) << m;
  }
}

TEST(Calibration, FramesOfAnotherSizeAreAnError) {
  const fs::path dir = scratch() / "mixed";
  fs::create_directories(dir);
  const auto poses = renderer().poses(1, kCols, kRows, kSquare, 4);
  const cv::Mat img = renderer().render(kCols, kRows, kSquare, poses[0]);
  cv::imwrite((dir / "a.png").string(), img);
  cv::Mat half;
  cv::resize(img, half, cv::Size(), 0.5, 0.5);
  cv::imwrite((dir / "b.png").string(), half);
  auto source = openSource(dir.string());
  try {
    calibrate(*source, boardOptions());
    FAIL() << "expected MediaError";
  } catch (const MediaError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("320x240"), std::string::npos) << m;
    EXPECT_NE(m.find("640x480"), std::string::npos) << m;
  }
}

TEST(Calibration, OptionsAreChecked) {
  auto bad = [](auto change) {
    auto o = boardOptions();
    change(o);
    return o;
  };
  EXPECT_NO_THROW(boardOptions().validate());
  EXPECT_THROW(bad([](auto& o) { o.board_cols = 1; }).validate(), std::invalid_argument);
  EXPECT_THROW(bad([](auto& o) { o.square_mm = 0; }).validate(), std::invalid_argument);
  EXPECT_THROW(bad([](auto& o) { o.every = 0; }).validate(), std::invalid_argument);
  EXPECT_THROW(bad([](auto& o) { o.max_views = 2; }).validate(), std::invalid_argument);
  // a missing input is the source's MediaError
  EXPECT_THROW(openSource((scratch() / "nothing_here").string()), MediaError);
}
