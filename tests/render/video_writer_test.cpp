// render::VideoWriter (dqm/render/video_writer.hpp): H.264 MP4 files that OpenCV and Chromium read
// back, the codec fallback, even sizes, size mismatches, the temporary-and-rename, the MP4 box
// reader. Issue 14 item 5, issue 13 item 5.
#include "dqm/render/video_writer.hpp"

#include <gtest/gtest.h>

#include "clients/video/chromium_play.hpp"
#include "common/video_read_back.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

namespace fs = std::filesystem;
using namespace dqm::render;

namespace {

using dqm::test::ReadBack;
using dqm::test::readBack;

const fs::path kVtest = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() /
             ("dqm_video_writer_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::size_t entries() const {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(path)) ++n;
    return n;
  }
};

// Sets an environment variable for one scope (the tests of one executable run one at a time).
struct ScopedEnv {
  std::string name;
  ScopedEnv(std::string n, const char* value) : name(std::move(n)) {
    if (value)
      ::setenv(name.c_str(), value, 1);
    else
      ::unsetenv(name.c_str());
  }
  ~ScopedEnv() { ::unsetenv(name.c_str()); }
};

// A frame that changes with i (a moving bar on a gradient): consecutive frames differ.
cv::Mat synthetic(int w, int h, int i) {
  cv::Mat m(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      m.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(x * 255 / std::max(1, w - 1)),
                                        static_cast<uchar>(y * 255 / std::max(1, h - 1)), 128);
  cv::rectangle(m, cv::Rect((i * 7) % std::max(1, w - 20), 0, 20, h), cv::Scalar(255, 255, 255),
                cv::FILLED);
  return m;
}


std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST(VideoWriter, WritesH264ThatOpenCvReadsBackFrameForFrame) {
  TempDir d("h264");
  const fs::path out = d.path / "a.mp4";
  VideoWriterOptions o;
  o.fps = 10;
  VideoWriter w(out, o);
  for (int i = 0; i < 25; ++i) w.write(synthetic(320, 240, i));
  EXPECT_FALSE(fs::exists(out)) << "nothing under the final name before finish()";
  const VideoResult r = w.finish();
  EXPECT_EQ(r.codec, VideoCodec::kH264);
  EXPECT_EQ(r.sample_entry, "avc1");
  EXPECT_EQ(r.frames, 25);
  EXPECT_EQ(r.width, 320);
  EXPECT_EQ(r.height, 240);
  EXPECT_TRUE(r.notes.empty());
  // The box reader and OpenCV's demuxer agree on the codec; the frames and size read back.
  EXPECT_EQ(mp4SampleEntries(out), std::vector<std::string>{"avc1"});
  const ReadBack b = readBack(out);
  EXPECT_EQ(b.fourcc, "avc1");
  EXPECT_EQ(b.frames, 25);
  EXPECT_EQ(b.width, 320);
  EXPECT_EQ(b.height, 240);
  EXPECT_EQ(d.entries(), 1u) << "no temporary or lock file left beside the video";
}

TEST(VideoWriter, RealVideoFramesSurviveTheEncoder) {
  // vtest.avi (Debian's opencv-doc), 768x576: 20 frames re-encoded, decoded, compared. libx264 at
  // its default quality (CRF 23) keeps natural images above 30 dB PSNR; a wrong frame order,
  // color order or padding would fall far below (two different vtest frames: about 25 dB).
  if (!fs::exists(kVtest)) GTEST_SKIP() << kVtest << " is missing (Debian package opencv-doc)";
  cv::VideoCapture in(kVtest.string());
  ASSERT_TRUE(in.isOpened());
  std::vector<cv::Mat> src;
  cv::Mat m;
  while (src.size() < 20 && in.read(m)) src.push_back(m.clone());
  ASSERT_EQ(src.size(), 20u);
  TempDir d("vtest");
  VideoWriterOptions o;
  o.fps = in.get(cv::CAP_PROP_FPS);
  VideoWriter w(d.path / "vtest.mp4", o);
  for (const auto& f : src) w.write(f);
  const VideoResult r = w.finish();
  EXPECT_EQ(r.width, 768);
  EXPECT_EQ(r.height, 576);
  const ReadBack b = readBack(d.path / "vtest.mp4", true);
  ASSERT_EQ(b.frames, 20);
  double worst = 1e9;
  for (int i = 0; i < 20; ++i) {
    const double psnr = cv::PSNR(src[i], b.images[i]);
    EXPECT_GT(psnr, 30.0) << "frame " << i;
    if (i > 0) {
      EXPECT_GT(psnr, cv::PSNR(src[i - 1], b.images[i]))
          << "frame " << i << " is closest to its own source";
    }
    worst = std::min(worst, psnr);
  }
  std::printf("vtest.avi re-encoded as H.264: worst frame PSNR %.2f dB\n", worst);
}

TEST(VideoWriter, OddSizesArePaddedNeverCropped) {
  TempDir d("odd");
  std::vector<std::string> seen;
  VideoWriterOptions o;
  o.fps = 5;
  o.on_note = [&](const std::string& s) { seen.push_back(s); };
  VideoWriter w(d.path / "odd.mp4", o);
  cv::Mat white(241, 321, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int i = 0; i < 6; ++i) w.write(white);
  const VideoResult r = w.finish();
  EXPECT_EQ(r.width, 322);
  EXPECT_EQ(r.height, 242);
  EXPECT_EQ(r.frame_width, 321);
  EXPECT_EQ(r.frame_height, 241);
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_NE(seen[0].find("padded to 322x242"), std::string::npos) << seen[0];
  EXPECT_EQ(r.notes, seen);
  const ReadBack b = readBack(d.path / "odd.mp4", true);
  EXPECT_EQ(b.fourcc, "avc1");
  ASSERT_EQ(b.frames, 6);
  EXPECT_EQ(b.width, 322);
  EXPECT_EQ(b.height, 242);
  // The picture is whole (white up to its last column and row) and the padding is black; the
  // columns next to the edge blur a little through 4:2:0 chroma and the transform.
  const cv::Mat& f = b.images.back();
  EXPECT_GT(cv::mean(f(cv::Rect(0, 0, 318, 238)))[0], 240.0);
  EXPECT_GT(cv::mean(f.col(319).rowRange(0, 238))[0], 200.0);
  EXPECT_LT(cv::mean(f(cv::Rect(321, 0, 1, 238)))[0], 80.0);
  EXPECT_LT(cv::mean(f(cv::Rect(0, 241, 318, 1)))[0], 80.0);
}

TEST(VideoWriter, FallsBackToMpeg4Part2WhenH264IsMissingAndSaysSo) {
  const ScopedEnv env("DQM_VIDEO_H264", "off");  // as if OpenCV's FFmpeg had no H.264 encoder
  TempDir d("fallback");
  std::vector<std::string> seen;
  VideoWriterOptions o;
  o.fps = 10;
  o.on_note = [&](const std::string& s) { seen.push_back(s); };
  VideoWriter w(d.path / "f.mp4", o);
  for (int i = 0; i < 12; ++i) w.write(synthetic(321, 240, i));  // odd: mp4v needs no padding
  EXPECT_EQ(w.codec(), VideoCodec::kMpeg4Part2);
  const VideoResult r = w.finish();
  EXPECT_EQ(r.codec, VideoCodec::kMpeg4Part2);
  EXPECT_EQ(r.sample_entry, "mp4v");
  EXPECT_EQ(r.width, 321);
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_NE(seen[0].find("MPEG-4 Part 2 (mp4v) instead"), std::string::npos) << seen[0];
  EXPECT_NE(seen[0].find("browsers cannot play"), std::string::npos) << seen[0];
  EXPECT_EQ(mp4SampleEntries(d.path / "f.mp4"), std::vector<std::string>{"mp4v"});
  const ReadBack b = readBack(d.path / "f.mp4");
  EXPECT_EQ(b.fourcc, "mp4v");
  EXPECT_EQ(b.frames, 12);
}

TEST(VideoWriter, WithoutFallbackAMissingH264IsAnErrorAndWritesNothing) {
  const ScopedEnv env("DQM_VIDEO_H264", "off");
  TempDir d("nofallback");
  VideoWriterOptions o;
  o.allow_fallback = false;
  {
    VideoWriter w(d.path / "n.mp4", o);
    try {
      w.write(synthetic(64, 48, 0));
      FAIL() << "no error";
    } catch (const RenderError& e) {
      EXPECT_NE(std::string(e.what()).find("no video written"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(d.entries(), 0u);
}

TEST(VideoWriter, TheEnvironmentVariableIsChecked) {
  {
    const ScopedEnv env("DQM_VIDEO_H264", "maybe");
    EXPECT_THROW(h264PolicyFromEnvironment(), std::invalid_argument);
    TempDir d("env");
    EXPECT_THROW(VideoWriter(d.path / "x.mp4"), std::invalid_argument);
    EXPECT_EQ(d.entries(), 0u);
  }
  {
    const ScopedEnv env("DQM_VIDEO_H264", "require");
    EXPECT_EQ(h264PolicyFromEnvironment(), H264Policy::kRequire);
    TempDir d("require");  // this machine has H.264: require writes it
    VideoWriter w(d.path / "r.mp4");
    w.write(synthetic(64, 48, 0));
    EXPECT_EQ(w.finish().sample_entry, "avc1");
  }
  const ScopedEnv env("DQM_VIDEO_H264", nullptr);
  EXPECT_EQ(h264PolicyFromEnvironment(), H264Policy::kAuto);
}

TEST(VideoWriter, ANameThatIsNotMp4IsRefusedBeforeAnythingIsWritten) {
  TempDir d("ext");
  for (const char* name : {"x.png", "x.avi", "x.mkv", "x", "x.mp4.png"})
    EXPECT_THROW(VideoWriter(d.path / name), std::invalid_argument) << name;
  EXPECT_EQ(d.entries(), 0u);
  EXPECT_TRUE(isMp4Path("a/B.MP4"));
  EXPECT_FALSE(isMp4Path("a.mp4/b"));
  VideoWriterOptions o;
  o.fps = 0;
  EXPECT_THROW(VideoWriter(d.path / "a.mp4", o), std::invalid_argument);
  o.fps = std::nan("");
  EXPECT_THROW(VideoWriter(d.path / "a.mp4", o), std::invalid_argument);
  EXPECT_EQ(d.entries(), 0u);
}

TEST(VideoWriter, FramesOfAnotherSizeAreRefusedAndNothingIsLeft) {
  TempDir d("mismatch");
  const fs::path out = d.path / "m.mp4";
  { std::ofstream(out) << "earlier result"; }
  {
    VideoWriter w(out);
    w.write(synthetic(320, 240, 0));
    EXPECT_THROW(w.write(synthetic(160, 240, 1)), RenderError);
    EXPECT_THROW(w.write(cv::Mat()), RenderError);
    EXPECT_THROW(w.write(cv::Mat(240, 320, CV_32FC3)), RenderError);
  }  // destroyed without finish(): the temporary goes, the earlier file stays
  EXPECT_EQ(slurp(out), "earlier result");
  EXPECT_EQ(d.entries(), 1u);
}

TEST(VideoWriter, FramesOfAnotherSizeAreLetterboxedWhenAsked) {
  TempDir d("fit");
  VideoWriterOptions o;
  o.fps = 10;
  o.mismatch = VideoWriterOptions::Mismatch::kFit;
  VideoWriter w(d.path / "fit.mp4", o);
  w.write(cv::Mat(240, 320, CV_8UC3, cv::Scalar(255, 255, 255)));
  w.write(
      cv::Mat(240, 160, CV_8UC3, cv::Scalar(255, 255, 255)));  // half as wide: bars left and right
  w.write(cv::Mat(480, 640, CV_8UC1, cv::Scalar(255)));        // same aspect, grey: fills the frame
  const VideoResult r = w.finish();
  EXPECT_EQ(r.frames, 3);
  EXPECT_EQ(r.fitted, 2);
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("frame 1 is 160x240, the video's 320x240"), std::string::npos)
      << r.notes[0];
  const ReadBack b = readBack(d.path / "fit.mp4", true);
  ASSERT_EQ(b.frames, 3);
  EXPECT_EQ(b.width, 320);
  // Frame 1: 160 white columns centred (80..239), black bars of 80 on each side.
  EXPECT_LT(cv::mean(b.images[1](cv::Rect(0, 0, 70, 240)))[0], 40.0);
  EXPECT_LT(cv::mean(b.images[1](cv::Rect(250, 0, 70, 240)))[0], 40.0);
  EXPECT_GT(cv::mean(b.images[1](cv::Rect(90, 0, 140, 240)))[0], 215.0);
  EXPECT_GT(cv::mean(b.images[2])[0], 215.0);
}

TEST(VideoWriter, FinishReplacesTheTargetWholeAndOnlyOnce) {
  TempDir d("replace");
  const fs::path out = d.path / "r.mp4";
  { std::ofstream(out) << "earlier result"; }
  VideoWriter w(out);
  EXPECT_THROW(w.finish(), RenderError);  // no frames: nothing written
  EXPECT_EQ(slurp(out), "earlier result");
  EXPECT_TRUE(w.finished());
  EXPECT_THROW(w.write(synthetic(64, 48, 0)), RenderError);

  VideoWriter v(out);
  v.write(synthetic(64, 48, 0));
  v.write(synthetic(64, 48, 1));
  v.finish();
  EXPECT_THROW(v.finish(), RenderError);
  EXPECT_EQ(readBack(out).frames, 2);
  EXPECT_EQ(d.entries(), 1u);
}

TEST(Mp4Boxes, BadFilesAreErrorsNotCrashes) {
  TempDir d("boxes");
  EXPECT_THROW(mp4SampleEntries(d.path / "missing.mp4"), RenderError);
  auto write = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(d.path / name, std::ios::binary) << bytes;
    return d.path / name;
  };
  EXPECT_TRUE(mp4SampleEntries(write("empty.mp4", "")).empty());
  EXPECT_THROW(mp4SampleEntries(write("text.mp4", "hello, world: no boxes")), RenderError);
  EXPECT_THROW(mp4SampleEntries(write("short.mp4", std::string("\0\0\0", 3))), RenderError);
  // A box claiming more bytes than the file has, and one claiming fewer than its header.
  EXPECT_THROW(mp4SampleEntries(write("long.mp4", std::string("\0\0\1\0moov", 8))), RenderError);
  EXPECT_THROW(mp4SampleEntries(write("tiny.mp4", std::string("\0\0\0\4moov", 8))), RenderError);
  // A stsd whose entry count promises more entries than it holds.
  const std::string stsd = std::string("\0\0\0\x10stsd\0\0\0\0\0\0\0\2", 16);
  EXPECT_THROW(mp4SampleEntries(write("stsd.mp4", stsd)), RenderError);
  // A real file cut in half: its boxes no longer fit (OpenCV writes mdat first, moov at the end).
  VideoWriter w(d.path / "whole.mp4");
  for (int i = 0; i < 10; ++i) w.write(synthetic(64, 48, i));
  w.finish();
  const std::string whole = slurp(d.path / "whole.mp4");
  EXPECT_THROW(mp4SampleEntries(write("half.mp4", whole.substr(0, whole.size() / 2))), RenderError);
  // A hand-built minimal file: the entry is found through every container, 64-bit sizes too.
  auto box = [](const std::string& type, const std::string& body) {
    const std::size_t n = body.size() + 8;
    std::string s{char(n >> 24), char(n >> 16), char(n >> 8), char(n)};
    return s + type + body;
  };
  const std::string entry = box("avc1", std::string(78, '\0'));
  const std::string built =
      box("ftyp", "isom") +
      box("moov",
          box("trak",
              box("mdia", box("minf", box("stbl", box("stsd", std::string("\0\0\0\0\0\0\0\1", 8) +
                                                                  entry))))));
  EXPECT_EQ(mp4SampleEntries(write("built.mp4", built)), std::vector<std::string>{"avc1"});
  const std::string large = std::string("\0\0\0\1free\0\0\0\0\0\0\0\x18", 16) + std::string(8, 'x');
  EXPECT_EQ(mp4SampleEntries(write("large.mp4", large + built)), std::vector<std::string>{"avc1"});
}

// ------------------------------------------------------------------ Chromium plays the file

using dqm::testing::chromiumMissing;
using dqm::testing::playInChromium;

TEST(VideoInChromium, TheVideoElementPlaysEveryFrame) {
  if (const auto why = chromiumMissing(); !why.empty()) GTEST_SKIP() << why;
  TempDir d("chromium");
  // 30 frames at 15 fps (2 s), and an odd size that the writer pads.
  struct Case {
    int w, h, frames;
    double fps;
  };
  for (const Case c : {Case{320, 240, 30, 15.0}, Case{321, 181, 24, 12.0}}) {
    const fs::path out = d.path / ("c" + std::to_string(c.w) + ".mp4");
    VideoWriterOptions o;
    o.fps = c.fps;
    VideoWriter w(out, o);
    for (int i = 0; i < c.frames; ++i) w.write(synthetic(c.w, c.h, i));
    const VideoResult r = w.finish();
    auto kv = playInChromium(out);
    SCOPED_TRACE(kv["output"]);
    ASSERT_EQ(kv["exit"], "0");
    EXPECT_EQ(kv["error"], "none");
    EXPECT_EQ(kv["ended"], "true");
    const double duration = std::stod(kv["duration"]);
    EXPECT_NEAR(duration, c.frames / c.fps, 1.0 / c.fps) << "duration within one frame";
    EXPECT_EQ(std::stoi(kv["width"]), r.width);
    EXPECT_EQ(std::stoi(kv["height"]), r.height);
    EXPECT_EQ(std::stoi(kv["decoded"]), c.frames) << "getVideoPlaybackQuality().totalVideoFrames";
  }
}

TEST(VideoInChromium, TheMpeg4Part2FallbackIsWhatBrowsersRefuse) {
  // The negative control: the same test on the old codec fails, so the test above can fail.
  if (const auto why = chromiumMissing(); !why.empty()) GTEST_SKIP() << why;
  const ScopedEnv env("DQM_VIDEO_H264", "off");
  TempDir d("chromium_mp4v");
  VideoWriter w(d.path / "old.mp4");
  for (int i = 0; i < 10; ++i) w.write(synthetic(320, 240, i));
  ASSERT_EQ(w.finish().sample_entry, "mp4v");
  auto kv = playInChromium(d.path / "old.mp4");
  SCOPED_TRACE(kv["output"]);
  ASSERT_EQ(kv["exit"], "0");
  EXPECT_NE(kv["error"], "none");
}
