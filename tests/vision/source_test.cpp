// Frame sources: image files, sorted image folders at a given fps, video files with container
// timestamps, clear errors for missing, empty and corrupt media, and a live stream (FIFO) as a
// camera whose loss mid-stream is one MediaError.
#include "dqm/vision/source.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include "../reliability/live_feed.hpp"
#include "test_util.hpp"

namespace dqm::vision {
namespace {

namespace fs = std::filesystem;
using testing::kSampleData;

fs::path tempDir(const std::string& name) { return testing::freshDir("vision_test_tmp", name); }

TEST(VisionSource, ImageFile) {
  auto s = openSource((kSampleData / "messi5.jpg").string());
  EXPECT_EQ(s->kind(), SourceKind::kImage);
  EXPECT_EQ(s->count(), 1);
  Frame f;
  ASSERT_TRUE(s->next(f));
  EXPECT_EQ(f.bgr.type(), CV_8UC3);
  EXPECT_EQ(f.t, 0.0);
  EXPECT_FALSE(s->next(f));
}

TEST(VisionSource, FolderIsSortedAndTimedAtTheGivenFps) {
  const fs::path d = tempDir("folder");
  // Written out of order; a non-image file is ignored.
  fs::copy_file(kSampleData / "basketball2.png", d / "b.png");
  fs::copy_file(kSampleData / "basketball1.png", d / "a.png");
  fs::copy_file(kSampleData / "messi5.jpg", d / "c.JPG");
  std::ofstream(d / "notes.txt") << "not an image";
  SourceOptions o;
  o.fps = 10;
  auto s = openSource(d.string(), o);
  EXPECT_EQ(s->kind(), SourceKind::kImageFolder);
  EXPECT_EQ(s->count(), 3);
  const cv::Mat a = cv::imread((kSampleData / "basketball1.png").string());
  Frame f;
  std::vector<double> ts;
  std::vector<int> widths;
  while (s->next(f)) {
    ts.push_back(f.t);
    widths.push_back(f.bgr.cols);
    if (f.index == 0) {
      EXPECT_EQ(cv::norm(f.bgr, a, cv::NORM_INF), 0.0);  // a.png comes first
    }
  }
  EXPECT_EQ(ts, (std::vector<double>{0.0, 0.1, 0.2}));
  EXPECT_EQ(widths.back(), 548);  // messi5.jpg last
}

TEST(VisionSource, VideoHasIncreasingContainerTimestamps) {
  auto s = openSource((kSampleData / "vtest.avi").string());
  EXPECT_EQ(s->kind(), SourceKind::kVideo);
  ASSERT_TRUE(s->count().has_value());
  EXPECT_GT(*s->count(), 100);
  EXPECT_NEAR(s->fps(), 10.0, 1.0);
  Frame f;
  double last = -1;
  for (int k = 0; k < 20; ++k) {
    ASSERT_TRUE(s->next(f));
    EXPECT_EQ(f.index, k);
    EXPECT_GT(f.t, last);
    EXPECT_NEAR(f.t, k / s->fps(), 0.5 / s->fps());
    last = f.t;
  }
}

// Issue 19 item 10: an undecodable image of a folder is a missing frame (named by missing()); the
// frames around it keep their own numbers and times.
TEST(VisionSource, FolderSkipsAnUndecodableImageAsAMissingFrame) {
  const fs::path d = tempDir("folder_missing");
  fs::copy_file(kSampleData / "basketball1.png", d / "a.png");
  std::ofstream(d / "b.png") << "not a png";
  fs::copy_file(kSampleData / "basketball2.png", d / "c.png");
  SourceOptions o;
  o.fps = 10;
  auto s = openSource(d.string(), o);
  EXPECT_EQ(s->count(), 3);
  const cv::Mat c = cv::imread((kSampleData / "basketball2.png").string());
  Frame f;
  std::vector<std::int64_t> idx;
  std::vector<double> ts;
  while (s->next(f)) {
    idx.push_back(f.index);
    ts.push_back(f.t);
    if (f.index == 2) {
      EXPECT_EQ(cv::norm(f.bgr, c, cv::NORM_INF), 0.0);
    }
  }
  EXPECT_EQ(idx, (std::vector<std::int64_t>{0, 2}));
  ASSERT_EQ(ts.size(), 2u);
  EXPECT_DOUBLE_EQ(ts[1], 0.2);
  EXPECT_EQ(s->missing(), (std::vector<std::string>{(d / "b.png").string()}));
}

// A video cut short and damaged inside: it ends before the container's frame count, and reading it
// writes (next to) nothing on stderr: FFmpeg's per-packet messages are silenced (source.hpp).
TEST(VisionSource, DamagedVideoEndsEarlyWithoutFloodingStderr) {
  const fs::path d = tempDir("damaged");
  std::ifstream in(kSampleData / "vtest.avi", std::ios::binary);
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  data.resize(data.size() / 8);  // cut: ~100 of 795 frames
  std::uint32_t x = 12345;       // and damaged: 64 bytes of noise every 4 KiB past the headers
  for (std::size_t off = 64 * 1024; off + 64 < data.size(); off += 4096)
    for (std::size_t k = 0; k < 64; ++k) data[off + k] = static_cast<char>((x = x * 1664525u + 1013904223u) >> 24);
  const fs::path clip = d / "damaged.avi", log = d / "stderr.txt";
  std::ofstream(clip, std::ios::binary) << data;

  std::fflush(stderr);
  const int saved = dup(2);
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ASSERT_GE(fd, 0);
  dup2(fd, 2);
  ::close(fd);
  long read = 0;
  std::optional<long> count;
  {
    auto s = openSource(clip.string());
    count = s->count();
    Frame f;
    try {
      while (s->next(f)) ++read;
    } catch (const MediaError&) {
    }
  }
  std::fflush(stderr);
  dup2(saved, 2);
  ::close(saved);
  std::ifstream l(log);
  std::size_t lines = 0;
  for (std::string line; std::getline(l, line);) ++lines;
  ASSERT_TRUE(count.has_value());
  EXPECT_EQ(*count, 795);
  EXPECT_GT(read, 0);
  EXPECT_LT(read, *count);
  EXPECT_LE(lines, 2u) << "codec messages on stderr";
}

TEST(VisionSource, ClearErrors) {
  auto message = [](const std::string& input) {
    try {
      (void)openSource(input);
    } catch (const MediaError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("/nonexistent/clip.mp4").find("no such file"), std::string::npos);
  const fs::path d = tempDir("bad");
  EXPECT_NE(message(d.string()).find("no image files"), std::string::npos);
  std::ofstream(d / "broken.png") << "not a png";
  EXPECT_NE(message((d / "broken.png").string()).find("cannot decode"), std::string::npos);
  std::ofstream(d / "broken.avi") << "definitely not a video";
  EXPECT_NE(message((d / "broken.avi").string()).find("cannot open as video"), std::string::npos);
  SourceOptions o;
  o.fps = 0;
  EXPECT_THROW((void)openSource((kSampleData / "messi5.jpg").string(), o), std::invalid_argument);
}

TEST(VisionSource, FifoIsALiveCameraWhoseLossIsOneClearError) {
  // No camera here or in CI: a FIFO fed with vtest.avi's frames (y4m) by a child process goes
  // through the camera path (kCamera, VideoCapture opened by name); SIGKILL on the feeder is the
  // camera disappearing mid-stream (../reliability/live_feed.hpp).
  const test::Watchdog watchdog(600);  // ends a hang only: far beyond any loaded machine
  const auto frames = test::videoFrames((kSampleData / "vtest.avi").string(), 6);
  ASSERT_EQ(frames.size(), 6u);
  const fs::path fifo = tempDir("fifo") / "camera.fifo";
  test::LiveFeed feed(fifo, test::y4mOf(frames, 30), 60.0);
  auto s = openSource(fifo.string());
  EXPECT_EQ(s->kind(), SourceKind::kCamera);
  EXPECT_FALSE(s->count().has_value());
  EXPECT_NEAR(s->fps(), 30.0, 1e-9);  // the stream's rate (y4m F30:1)
  Frame f;
  double last = -1;
  for (int k = 0; k < 10; ++k) {
    ASSERT_TRUE(s->next(f)) << k;
    EXPECT_EQ(f.index, k);
    EXPECT_GT(f.t, last);
    last = f.t;
    ASSERT_EQ(f.bgr.size(), frames[0].size());
    // 4:2:0 chroma subsampling and the YUV<->BGR rounding: a few levels per pixel on average.
    const double mean = cv::norm(f.bgr, frames[static_cast<std::size_t>(k) % 6], cv::NORM_L1) /
                        static_cast<double>(f.bgr.total() * 3);
    EXPECT_LT(mean, 4.0) << k;
  }
  ASSERT_TRUE(feed.kill());
  const auto t0 = std::chrono::steady_clock::now();
  std::string error;
  int after = 0;
  try {
    while (s->next(f)) ++after;  // at most what was already in the pipe
  } catch (const MediaError& e) {
    error = e.what();
  }
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NE(error.find(fifo.string()), std::string::npos) << error;
  EXPECT_NE(error.find("camera lost after"), std::string::npos) << error;
  EXPECT_LE(after, 1);
  EXPECT_LT(waited, 60.0);  // a hang's safety net, not a speed bar (the loss is seen at EOF of the pipe)
  EXPECT_FALSE(s->next(f));  // reported once; the source is closed
  std::printf("camera lost: %d frames before the kill, %d after, error after %.3f s: %s\n", 10, after, waited,
              error.c_str());
  // The process stays usable: a file and a new live feed open and read.
  auto v = openSource((kSampleData / "vtest.avi").string());
  ASSERT_TRUE(v->next(f));
  test::LiveFeed again(fifo, test::y4mOf(frames, 30), 60.0);
  auto s2 = openSource(fifo.string());
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(s2->next(f));
}

TEST(VisionSource, CameraCutMidFrameGetsExactlyTheWholeFrames) {
  // The feeder writes 7 frames and half of the 8th, then SIGKILLs itself: 7 frames, then the
  // error (a torn frame is never delivered).
  const test::Watchdog watchdog(600);  // ends a hang only: far beyond any loaded machine
  const auto frames = test::videoFrames((kSampleData / "vtest.avi").string(), 3);
  const fs::path fifo = tempDir("fifo_cut") / "camera.fifo";
  test::LiveFeed feed(fifo, test::y4mOf(frames, 25), 200.0, 7);
  auto s = openSource(fifo.string());
  Frame f;
  int n = 0;
  std::string error;
  try {
    while (s->next(f)) ++n;
  } catch (const MediaError& e) {
    error = e.what();
  }
  EXPECT_EQ(n, 7);
  EXPECT_NE(error.find("camera lost after 7 frames"), std::string::npos) << error;
  EXPECT_TRUE(feed.kill());  // it died of its own SIGKILL
}

}  // namespace
}  // namespace dqm::vision
