// The studio's live input without a window (issue 7): a video file played, paused, stepped and
// looped off the UI thread; a source that fails mid-stream (a truncated copy of Debian's
// vtest.avi) reported as lost and reopenable; the camera recording written to MP4 with the
// landmark overlay.
#include "common/scratch_dir.hpp"
#include "live.hpp"
#include "dqm/render/video_writer.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "studio/synthetic_landmarks.hpp"

namespace fs = std::filesystem;
using namespace dqm;
using namespace dqm::studio;
using namespace std::chrono_literals;

namespace {
const std::string kVtest = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";

fs::path tmpDir() { return dqm::testing::scratchDir("studio_live"); }

LiveOptions fast() {
  LiveOptions o;
  o.track = false;      // the tracker has its own tests; these are about the plumbing
  o.realtime = false;
  return o;
}

/// A small MJPG AVI: frame k is a grey level 10 k (so frames can be told apart after decoding).
fs::path shortVideo(int frames) {
  const fs::path p = tmpDir() / ("short" + std::to_string(frames) + ".avi");
  if (fs::exists(p)) return p;
  cv::VideoWriter w(p.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, cv::Size(160, 120));
  EXPECT_TRUE(w.isOpened());
  for (int k = 0; k < frames; ++k) w.write(cv::Mat(120, 160, CV_8UC3, cv::Scalar::all(10 * k)));
  return p;
}

/// Takes frames until `n` arrived or the state is `until` (or 120 s passed).
std::vector<LiveFrame> collect(LiveSource& s, std::size_t n, std::optional<LiveState> until = std::nullopt) {
  std::vector<LiveFrame> out;
  const auto deadline = std::chrono::steady_clock::now() + 120s;  // a hang's safety net
  while (out.size() < n && std::chrono::steady_clock::now() < deadline) {
    for (auto& f : s.take()) out.push_back(std::move(f));
    if (until && s.status().state == *until) {
      for (auto& f : s.take()) out.push_back(std::move(f));
      break;
    }
    std::this_thread::sleep_for(2ms);
  }
  return out;
}

bool waitFor(LiveSource& s, LiveState state) {
  const auto deadline = std::chrono::steady_clock::now() + 120s;  // a hang's safety net
  while (s.status().state != state && std::chrono::steady_clock::now() < deadline) {
    s.take();
    std::this_thread::sleep_for(2ms);
  }
  return s.status().state == state;
}

/// Takes (and drops) frames until the reader waits with nothing in flight (or 120 s passed: a
/// safety net for a hang, never what a passing run waits for).
bool waitIdle(LiveSource& s) {
  const auto deadline = std::chrono::steady_clock::now() + 120s;
  while (!s.status().idle && std::chrono::steady_clock::now() < deadline) {
    s.take();
    std::this_thread::sleep_for(2ms);
  }
  return s.status().idle;
}
}  // namespace

TEST(LiveSource, PlaysAVideoFileInTimeOrder) {
  if (!fs::exists(kVtest)) GTEST_SKIP() << kVtest << " missing (Debian's opencv-doc)";
  LiveSource s(fast());
  s.open(kVtest);
  const auto frames = collect(s, 30);
  ASSERT_EQ(frames.size(), 30u);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    EXPECT_EQ(frames[k].bgr.cols, 768);
    EXPECT_EQ(frames[k].bgr.rows, 576);
    EXPECT_EQ(frames[k].landmarks.width, 768);
    EXPECT_EQ(frames[k].landmarks.frame, static_cast<std::int64_t>(k));
    if (k) {
      EXPECT_GT(frames[k].landmarks.t, frames[k - 1].landmarks.t);
    }
  }
  const LiveStatus st = s.status();
  EXPECT_EQ(st.description, "video vtest.avi");
  EXPECT_FALSE(st.camera);
  ASSERT_TRUE(st.count);
  EXPECT_EQ(*st.count, 795);
  EXPECT_DOUBLE_EQ(st.fps, 10);
  EXPECT_EQ(st.tracker_problem, "tracking off");
  EXPECT_NE(st.line().find("video vtest.avi"), std::string::npos) << st.line();
  s.close();
  EXPECT_EQ(s.status().state, LiveState::kClosed);
  EXPECT_FALSE(s.active());
}

TEST(LiveSource, PauseAndStepDeliverExactlyTheFramesAskedFor) {
  LiveSource s(fast());
  s.open(shortVideo(40).string());
  s.setPaused(true);
  // The frame being read when the pause came is delivered; then the reader waits (idle).
  ASSERT_TRUE(waitIdle(s));
  s.take();
  const long before = s.status().delivered;
  std::this_thread::sleep_for(100ms);
  EXPECT_TRUE(s.take().empty());
  EXPECT_EQ(s.status().state, LiveState::kPaused);
  for (int k = 0; k < 3; ++k) s.step();
  const auto stepped = collect(s, 3);
  ASSERT_EQ(stepped.size(), 3u);
  std::this_thread::sleep_for(100ms);
  EXPECT_TRUE(s.take().empty());
  EXPECT_EQ(s.status().delivered, before + 3);
  EXPECT_EQ(stepped[1].landmarks.frame, stepped[0].landmarks.frame + 1);
  EXPECT_NE(s.status().line().find("paused"), std::string::npos);
  s.setPaused(false);
  EXPECT_TRUE(waitFor(s, LiveState::kEnded));
  EXPECT_EQ(s.status().delivered, 40);
  EXPECT_NE(s.status().line().find("40/40 ended"), std::string::npos) << s.status().line();
}

TEST(LiveSource, LoopStartsAgainWithTheClockRunningOn) {
  const int n = 12;
  LiveSource s(fast());
  s.setLoop(true);
  s.open(shortVideo(n).string());
  const auto frames = collect(s, 3 * n + 2);
  ASSERT_GE(frames.size(), static_cast<std::size_t>(3 * n + 2));  // take() hands over all that is queued
  for (std::size_t k = 1; k < frames.size(); ++k) {
    EXPECT_GT(frames[k].landmarks.t, frames[k - 1].landmarks.t) << k;
    EXPECT_EQ(frames[k].landmarks.frame, frames[k - 1].landmarks.frame + 1) << k;
  }
  // The picture of frame n is the file's first again (grey 0), of frame n - 1 its last.
  EXPECT_LT(cv::mean(frames[static_cast<std::size_t>(n)].bgr)[0], 5);
  EXPECT_GT(cv::mean(frames[static_cast<std::size_t>(n - 1)].bgr)[0], 100);
  EXPECT_NEAR(frames[static_cast<std::size_t>(n)].landmarks.t - frames[static_cast<std::size_t>(n - 1)].landmarks.t, 0.1, 1e-9);
  s.setLoop(false);
  EXPECT_TRUE(waitFor(s, LiveState::kEnded));
  // Turning loop on at the end plays it again.
  s.setLoop(true);
  EXPECT_GE(collect(s, 2).size(), 2u);
}

TEST(LiveSource, ATruncatedVideoIsReportedLostAndAnotherSourceOpens) {
  if (!fs::exists(kVtest)) GTEST_SKIP() << kVtest << " missing (Debian's opencv-doc)";
  const fs::path cut = tmpDir() / "vtest_cut.avi";
  ASSERT_EQ(std::system(("head -c 2000000 " + kVtest + " > " + cut.string()).c_str()), 0);
  LiveSource s(fast());
  s.open(cut.string());
  const auto frames = collect(s, 100000, LiveState::kLost);
  ASSERT_EQ(s.status().state, LiveState::kLost) << s.status().line();
  EXPECT_GT(frames.size(), 10u);
  EXPECT_LT(frames.size(), 795u);
  const LiveStatus st = s.status();
  EXPECT_NE(st.error.find("truncated"), std::string::npos) << st.error;
  EXPECT_NE(st.line().find("LOST"), std::string::npos);
  // Reconnect reads it again, the clock continuing after the last frame delivered...
  s.reconnect();
  const auto again = collect(s, 5);
  ASSERT_EQ(again.size(), 5u);
  EXPECT_GT(again[0].landmarks.t, frames.back().landmarks.t);
  EXPECT_EQ(again[0].landmarks.frame, frames.back().landmarks.frame + 1);
  // ... and another source opens as usual.
  s.open(shortVideo(5).string());
  EXPECT_EQ(collect(s, 5).size(), 5u);
  EXPECT_TRUE(waitFor(s, LiveState::kEnded));
}

TEST(LiveSource, MissingInputsAreLostNotThrown) {
  LiveSource s(fast());
  s.open((tmpDir() / "no-such-video.avi").string());
  EXPECT_TRUE(waitFor(s, LiveState::kLost));
  EXPECT_NE(s.status().error.find("cannot open it"), std::string::npos) << s.status().error;
  s.open("/dev/video99");
  EXPECT_TRUE(waitFor(s, LiveState::kLost));
  EXPECT_NE(s.status().error.find("cannot open"), std::string::npos) << s.status().error;
  LiveSource never(fast());
  EXPECT_THROW(never.reconnect(), std::invalid_argument);
}

TEST(CameraRecorder, WritesEveryFrameWithTheLandmarksToMp4) {
  const fs::path out = tmpDir() / "camera.mp4";
  const auto seq = testdata::makeSequence();
  CameraRecorder rec;
  EXPECT_THROW(rec.saveAs(tmpDir() / "x.mp4"), std::invalid_argument);  // nothing recorded yet
  rec.start(out, 10);
  EXPECT_TRUE(rec.active());
  const int n = 25;
  for (int k = 0; k < n; ++k) {
    LiveFrame f;
    f.bgr = cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(0));
    f.landmarks = seq.frames[static_cast<std::size_t>(k)];
    if (k == 3) cv::resize(f.bgr, f.bgr, cv::Size(320, 240));  // a size change is resized back
    rec.add(f);
  }
  EXPECT_THROW(rec.saveAs(tmpDir() / "x.mp4"), std::invalid_argument);  // still recording
  EXPECT_EQ(rec.stop(), static_cast<std::size_t>(n));
  EXPECT_FALSE(rec.active());
  const fs::path saved = tmpDir() / "saved.mp4";
  EXPECT_THROW(rec.saveAs(tmpDir() / "saved.png"), std::invalid_argument);  // not an image
  EXPECT_FALSE(fs::exists(tmpDir() / "saved.png"));
  rec.saveAs(saved);
  EXPECT_EQ(dqm::render::mp4SampleEntries(saved), std::vector<std::string>{"avc1"});  // H.264
  cv::VideoCapture cap(saved.string());
  ASSERT_TRUE(cap.isOpened());
  EXPECT_EQ(cap.get(cv::CAP_PROP_FRAME_WIDTH), 640);
  EXPECT_EQ(cap.get(cv::CAP_PROP_FRAME_HEIGHT), 480);
  int read = 0;
  cv::Mat img, first;
  while (cap.read(img)) {
    if (read == 0) first = img.clone();
    ++read;
  }
  EXPECT_EQ(read, n);
  // The overlay: the right hand's landmarks (orange lines, white joints) are drawn on the black
  // frame around the hand's position in the image.
  ASSERT_FALSE(first.empty());
  const auto& hand = *seq.frames[0].right_hand;
  cv::Mat grey;
  cv::cvtColor(first, grey, cv::COLOR_BGR2GRAY);
  const cv::Point wrist(static_cast<int>(hand[0].x * 640), static_cast<int>(hand[0].y * 480));
  const cv::Rect around(std::max(0, wrist.x - 80), std::max(0, wrist.y - 120), 160, 160);
  EXPECT_GT(cv::countNonZero(grey(around & cv::Rect(0, 0, 640, 480)) > 100), 50);
  EXPECT_LT(cv::countNonZero(grey > 100), 640 * 480 / 10);  // but not everywhere
}

TEST(CameraRecorder, AnUnwritableFileIsAnErrorAtStop) {
  CameraRecorder rec;
  rec.start("/proc/no-such-dir/camera.mp4", 10);
  LiveFrame f;
  f.bgr = cv::Mat(120, 160, CV_8UC3, cv::Scalar::all(0));
  rec.add(f);
  EXPECT_THROW(rec.stop(), std::runtime_error);
  EXPECT_EQ(rec.frames(), 0u);
  EXPECT_THROW(rec.saveAs(tmpDir() / "x.mp4"), std::invalid_argument);
}
