// The source -> tracker loop `dqmotion track` and the studio's live source share
// (vision/tracked_stream.hpp): every frame handed on once, in order, with the image it was tracked
// on; the pipelined tracker gives what the synchronous one gives; and how the frames end, by one
// rule: a folder read to its end, a video cut short (truncated, with how far it got), a live
// camera killed mid-stream (lost); a restart continues the caller's clock and numbering.
#include "dqm/vision/tracked_stream.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "../reliability/live_feed.hpp"
#include "test_util.hpp"

namespace dqm::vision {
namespace {

namespace fs = std::filesystem;
using testing::kSampleData;

fs::path tempDir(const std::string& name) { return testing::freshDir("tracked_stream_tmp", name); }

std::vector<TrackedFrame> readAll(TrackedStream& s, long most = 1 << 30) {
  std::vector<TrackedFrame> out;
  auto sink = [&](TrackedFrame&& f) { out.push_back(std::move(f)); };
  while (s.read() < most && s.step(sink)) {
  }
  s.finish(sink);
  return out;
}

/// A folder of `n` frames of vtest.avi (PNG, lossless: the frames read back are these).
std::vector<cv::Mat> folderOf(const fs::path& d, int n) {
  const auto frames = test::videoFrames((kSampleData / "vtest.avi").string(), n);
  for (std::size_t k = 0; k < frames.size(); ++k)
    cv::imwrite((d / ("f" + std::to_string(100 + k) + ".png")).string(), frames[k]);
  return frames;
}

TEST(VisionTrackedStream, AFolderEndsWithEveryFrameOnceInOrderWithItsImage) {
  const fs::path d = tempDir("folder");
  const auto frames = folderOf(d, 4);
  SourceOptions o;
  o.fps = 10;
  TrackedStream s(openSource(d.string(), o), nullptr);
  EXPECT_EQ(s.end(), StreamEnd::kReading);
  const auto got = readAll(s);
  ASSERT_EQ(got.size(), 4u);
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k].landmarks.frame, static_cast<std::int64_t>(k));
    EXPECT_DOUBLE_EQ(got[k].landmarks.t, static_cast<double>(k) / 10.0);
    EXPECT_EQ(got[k].landmarks.width, frames[k].cols);
    EXPECT_EQ(got[k].landmarks.height, frames[k].rows);
    EXPECT_FALSE(got[k].landmarks.pose.has_value());  // no tracker: frames only
    EXPECT_EQ(cv::norm(got[k].bgr, frames[k], cv::NORM_INF), 0.0) << k;
  }
  EXPECT_EQ(s.end(), StreamEnd::kEnded);
  EXPECT_EQ(s.why(), "");
  EXPECT_EQ(s.read(), 4);
  // nothing is read after the end
  EXPECT_FALSE(s.step([](TrackedFrame&&) { FAIL() << "a frame after the end"; }));

  // a loop: the caller's clock and numbering continue, the count starts again
  s.restart(openSource(d.string(), o), 0.4, 4);
  const auto again = readAll(s);
  ASSERT_EQ(again.size(), 4u);
  for (std::size_t k = 0; k < again.size(); ++k) {
    EXPECT_EQ(again[k].landmarks.frame, static_cast<std::int64_t>(4 + k));
    EXPECT_NEAR(again[k].landmarks.t, 0.4 + static_cast<double>(k) / 10.0, 1e-12);
  }
  EXPECT_EQ(s.end(), StreamEnd::kEnded);
  EXPECT_EQ(s.read(), 4);
}

TEST(VisionTrackedStream, AVideoCutShortIsTruncatedAndSaysHowFarItGot) {
  const fs::path d = tempDir("cut");
  std::ifstream in(kSampleData / "vtest.avi", std::ios::binary);
  const std::string whole((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const fs::path cut = d / "cut.avi";
  std::ofstream(cut, std::ios::binary) << whole.substr(0, whole.size() / 40);  // ~20 of 795 frames
  TrackedStream s(openSource(cut.string()), nullptr);
  const auto got = readAll(s);
  ASSERT_GT(got.size(), 0u);
  ASSERT_LT(got.size(), 795u);
  EXPECT_EQ(s.end(), StreamEnd::kTruncated);
  EXPECT_EQ(s.why(), "the video ended after " + std::to_string(got.size()) +
                         " of its 795 frames: the file is truncated or damaged");
  EXPECT_STREQ(toString(s.end()), "truncated");
}

TEST(VisionTrackedStream, ACameraKilledMidStreamIsLostAfterItsWholeFrames) {
  const test::Watchdog watchdog(600);  // ends a hang only: far beyond any loaded machine
  const auto frames = test::videoFrames((kSampleData / "vtest.avi").string(), 3);
  const fs::path fifo = tempDir("fifo") / "camera.fifo";
  test::LiveFeed feed(fifo, test::y4mOf(frames, 25), 200.0, 5);  // 5 frames, then SIGKILL
  TrackedStream s(openSource(fifo.string()), nullptr);
  const auto got = readAll(s);
  EXPECT_EQ(got.size(), 5u);
  EXPECT_EQ(s.end(), StreamEnd::kLost);
  EXPECT_NE(s.why().find("camera lost after 5 frames"), std::string::npos) << s.why();
  EXPECT_TRUE(feed.kill());
}

TEST(VisionTrackedStream, PipelinedGivesWhatSynchronousGivesWithTheImageItTracked) {
  // a person the detector finds at once (vtest.avi's walkers are too small for the first frames),
  // shifted a little from frame to frame so the tracker follows a moving ROI
  const fs::path d = tempDir("tracked");
  const cv::Mat photo = cv::imread((kSampleData / "messi5.jpg").string());
  ASSERT_FALSE(photo.empty());
  for (int k = 0; k < 5; ++k) {
    cv::Mat shifted;
    const cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, 4 * k, 0, 1, 2 * k);
    cv::warpAffine(photo, shifted, M, photo.size());
    cv::imwrite((d / ("f" + std::to_string(k) + ".png")).string(), shifted);
  }
  TrackerOptions to;
  to.complexity = 0;
  HolisticTracker syncTracker(to), pipedTracker(to);
  TrackedStream sync(openSource(d.string()), &syncTracker, false);
  TrackedStream piped(openSource(d.string()), &pipedTracker, true);
  const auto a = readAll(sync), b = readAll(piped);
  ASSERT_EQ(a.size(), 5u);
  ASSERT_EQ(b.size(), 5u);
  bool anyPose = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].landmarks.frame, b[k].landmarks.frame);
    EXPECT_EQ(a[k].landmarks.t, b[k].landmarks.t);
    ASSERT_EQ(a[k].landmarks.pose.has_value(), b[k].landmarks.pose.has_value()) << k;
    if (a[k].landmarks.pose) {
      anyPose = true;
      for (std::size_t i = 0; i < a[k].landmarks.pose->size(); ++i)
        EXPECT_EQ((*a[k].landmarks.pose)[i].x, (*b[k].landmarks.pose)[i].x) << k << " " << i;
    }
    EXPECT_EQ(cv::norm(a[k].bgr, b[k].bgr, cv::NORM_INF), 0.0) << k;  // the image it was tracked on
    EXPECT_GT(a[k].track_seconds, 0.0);
  }
  EXPECT_TRUE(anyPose) << "the footballer: a pose in some frame";
  EXPECT_EQ(sync.end(), StreamEnd::kEnded);
  EXPECT_EQ(piped.end(), StreamEnd::kEnded);
}

TEST(VisionTrackedStream, NoSourceIsRefused) {
  EXPECT_THROW(TrackedStream(nullptr, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace dqm::vision
