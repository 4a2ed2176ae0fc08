// `dqmotion synthesize --animate OUT.mp4 --drawing OUT.png` (issue 18 item 4): the video is read
// back (H.264 avc1, the frames asked for, 800 x 600, the linkage moving: consecutive frames differ
// where the linkage is, the coupler's red drawn) and the PNG too, for a known planar crank-rocker
// and for the paper's spatial Table 3.2 (a spherical four-bar). A bad --animate name is usage
// (exit 1) and writes nothing.
//
// Usage: apps_synthesize_video_test --dqmotion=PATH [gtest flags]
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/cli_files.hpp"
#include "common/scratch_dir.hpp"
#include "common/video_read_back.hpp"
#include "dqm/render/video_writer.hpp"

namespace fs = std::filesystem;

namespace {

std::string g_dqmotion;

fs::path work(const std::string& name) {
  const fs::path p = dqm::testing::scratchDir("apps_synthesize_video") / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

struct CliRun {
  int rc;
  std::string err;
};

CliRun run(const fs::path& dir, const std::string& args) {
  const fs::path err = dir / "stderr.txt";
  const std::string cmd =
      "'" + g_dqmotion + "' synthesize " + args + " >/dev/null 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  CliRun r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, dqm::testing::slurp(err)};
  fs::remove(err);
  return r;
}

/// Pixels of the coupler's red (214, 39, 40), BGR: full where the linkage is in front, faint
/// (30 % over white) where a spherical one passes behind the sphere, blurred by anti-aliasing and
/// H.264's 4:2:0 chroma; the blue links, green keys, grey and black are not counted.
int redPixels(const cv::Mat& bgr) {
  int n = 0;
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      n += p[2] > 150 && p[2] - p[1] > 40 && p[2] - p[0] > 40;
    }
  return n;
}

/// Pixels that differ by more than 60 in some channel.
int changed(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  int n = 0;
  for (int y = 0; y < d.rows; ++y)
    for (int x = 0; x < d.cols; ++x) {
      const cv::Vec3b p = d.at<cv::Vec3b>(y, x);
      n += std::max({p[0], p[1], p[2]}) > 60;
    }
  return n;
}

void checkVideoAndPng(const fs::path& mp4, const fs::path& png, int frames) {
  EXPECT_EQ(dqm::render::mp4SampleEntries(mp4), std::vector<std::string>{"avc1"});
  const dqm::test::ReadBack b = dqm::test::readBack(mp4, true);
  EXPECT_EQ(b.fourcc, "avc1");
  EXPECT_EQ(b.frames, frames);
  EXPECT_EQ(b.width, 800);
  EXPECT_EQ(b.height, 600);
  ASSERT_EQ(int(b.images.size()), frames);
  // the linkage moves: frames a quarter of the motion apart differ in many pixels, and every
  // frame shows the coupler
  for (int i = 0; i + frames / 4 < frames; i += frames / 4) {
    EXPECT_GT(changed(b.images[std::size_t(i)], b.images[std::size_t(i + frames / 4)]), 200)
        << "frames " << i << " and " << i + frames / 4;
  }
  for (const cv::Mat& m : b.images) EXPECT_GT(redPixels(m), 50);
  const cv::Mat img = cv::imread(png.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty()) << png;
  EXPECT_EQ(img.cols, 800);
  EXPECT_GT(img.rows, 100);
  EXPECT_GT(redPixels(img), 200);
  EXPECT_EQ(dqm::testing::slurp(png).substr(1, 3), "PNG");
}

}  // namespace

TEST(SynthesizeVideo, PlanarCrankRockerMovesThroughItsTurn) {
  const fs::path d = work("planar");
  // the crank-rocker of tests/apps/synthesize.cmake (f1 (0,0), f2 (3,0.5), crank 1, follower 2.5)
  std::ofstream(d / "keys.csv") << R"(# kind: key positions
# units: m
label,qx,qy,qz,qw,x,y,z
K1,0,0,0.3752817621674695,0.9269107826454922,0.039608551127961356,0.52232925315327705,0
K2,0,0,0.21997801717883142,0.97550482928485283,-0.43259530643252631,1.4400249430056817,0
K3,0,0,0.18237776270656364,0.98322853481281169,-1.1697956208707518,1.476759769089506,0
K4,0,0,0.23898240875306748,0.97102389687719926,-1.8133147663118665,0.51814288589131807,0
K5,0,0,0.42037081167291002,0.90735240160229857,-1.240900395527754,-0.81576513031490427,0
K6,0,0,0.51828073561297283,0.85521054664478713,-0.38619338486376775,-0.90529046689497306,0
)";
  const CliRun r = run(d, "'" + (d / "keys.csv").string() + "' -o '" + (d / "l.json").string() +
                              "' --dyads RR --animate '" + (d / "l.mp4").string() +
                              "' --animate-frames 48 --drawing '" + (d / "l.png").string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  checkVideoAndPng(d / "l.mp4", d / "l.png", 48);
}

TEST(SynthesizeVideo, SphericalFromTable32) {
  const fs::path d = work("spherical");
  const std::string t32 = std::string(DQM_SOURCE_DIR) + "/data/paper_tables/table_3_2_spatial.csv";
  const CliRun r = run(d, "'" + t32 + "' -o '" + (d / "s.json").string() + "' --animate '" +
                              (d / "s.mp4").string() + "' --animate-frames 40 --drawing '" +
                              (d / "s.png").string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("spherical"), std::string::npos) << r.err;
  EXPECT_NE(dqm::testing::slurp(d / "s.json").find("\"kind\": \"spherical-four-bar\""),
            std::string::npos);
  checkVideoAndPng(d / "s.mp4", d / "s.png", 40);
}

TEST(SynthesizeVideo, AnimateMustBeMp4) {
  const fs::path d = work("bad");
  const std::string t32 = std::string(DQM_SOURCE_DIR) + "/data/paper_tables/table_3_2_spatial.csv";
  const CliRun r = run(d, "'" + t32 + "' -o '" + (d / "s.json").string() + "' --animate '" +
                              (d / "s.avi").string() + "'");
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find(".mp4"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "s.json"));
  EXPECT_FALSE(fs::exists(d / "s.avi"));
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--dqmotion=", 0) == 0) g_dqmotion = a.substr(11);
  }
  if (g_dqmotion.empty()) {
    std::cerr << "usage: apps_synthesize_video_test --dqmotion=PATH\n";
    return 2;
  }
  return RUN_ALL_TESTS();
}
