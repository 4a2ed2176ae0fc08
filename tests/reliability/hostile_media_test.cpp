// needs: vision capture io geometry
// Hostile and broken media (design §6): truncated and corrupt video files, a camera that
// disappears mid-stream (a FIFO whose feeder is SIGKILLed: live_feed.hpp), a zero-size or absurd
// image, a model file cut short or replaced by another file. Each must give one clear error (a
// vision::MediaError / vision::ModelError naming the input) or a valid result, never a crash or a
// NaN, and the tracker must stay usable afterwards. Uses Debian's opencv-doc sample media and the
// model cache (skipped where they are missing).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include "common/progress_lines.hpp"
#include "common/scratch_dir.hpp"
#include "dqm/io/landmarks_jsonl.hpp"
#include "dqm/vision/holistic.hpp"
#include "dqm/vision/models.hpp"
#include "dqm/vision/source.hpp"
#include "dqm/vision/tflite_model.hpp"
#include "reliability/live_feed.hpp"

namespace fs = std::filesystem;
using namespace dqm;

namespace {

const fs::path kMedia = "/usr/share/doc/opencv-doc/examples/data";

fs::path scratch() { return dqm::testing::scratchDir("hostile"); }

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}
void spit(const fs::path& p, std::string_view s) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(s.data(), static_cast<std::streamsize>(s.size()));
}

bool finiteFrame(const capture::LandmarkFrame& f) {
  auto ok = [](double v) { return std::isfinite(v); };
  if (f.pose)
    for (const auto& l : *f.pose)
      if (!ok(l.x) || !ok(l.y) || !ok(l.z) || !ok(l.visibility)) return false;
  for (const auto* h : {&f.left_hand, &f.right_hand})
    if (*h)
      for (const auto& l : **h)
        if (!ok(l.x) || !ok(l.y) || !ok(l.z)) return false;
  return true;
}

/// Reads every frame of a media input (at most `cap`). Returns "ok <n>" or the one error.
std::string drain(const std::string& input, int cap = 400) {
  try {
    auto src = vision::openSource(input);
    vision::Frame f;
    int n = 0;
    while (n < cap && src->next(f)) {
      if (f.bgr.empty()) return "empty frame " + std::to_string(n);
      ++n;
    }
    return "ok " + std::to_string(n);
  } catch (const vision::MediaError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(fs::path(input).filename().string()), std::string::npos) << "error does not name the input: "
                                                                                << what;
    return std::string("error: ") + what;
  }
}

fs::path modelDir() { return vision::modelDirectory(); }
bool haveModels() {
  return fs::exists(modelDir() / "pose_detection.tflite") && fs::exists(modelDir() / "hand_recrop.tflite");
}

/// A model directory of links to the cache (made once).
fs::path brokenModelDir() {
  const fs::path dir = scratch() / "models";
  if (!fs::exists(dir)) {
    fs::create_directories(dir);
    for (const auto& e : fs::directory_iterator(modelDir())) fs::create_symlink(e.path(), dir / e.path().filename());
  }
  return dir;
}
void restoreModel(const fs::path& dir) {
  fs::remove(dir / "pose_detection.tflite");
  fs::create_symlink(modelDir() / "pose_detection.tflite", dir / "pose_detection.tflite");
}
/// With pose_detection.tflite replaced by `bytes`, the tracker must refuse to start with a
/// ModelError naming the file (and, if it wrongly starts, must at least not crash on a frame).
void expectTrackerRefuses(const fs::path& dir, const char* what, const std::string& bytes) {
  const fs::path victim = dir / "pose_detection.tflite";
  fs::remove(victim);
  spit(victim, bytes);
  vision::TrackerOptions o;
  o.models = dir;
  try {
    vision::HolisticTracker tracker(o);
    ADD_FAILURE() << "tracker started with pose_detection.tflite replaced by " << what;
    const cv::Mat img(480, 640, CV_8UC3, cv::Scalar(90, 120, 150));
    try {
      EXPECT_TRUE(finiteFrame(tracker.track(img, 0.0, 0)));
    } catch (const std::exception& e) {
      std::printf("tracking with %s: %s\n", what, e.what());
    }
  } catch (const vision::ModelError& e) {
    std::printf("pose_detection.tflite = %s: %s\n", what, e.what());
    EXPECT_NE(std::string(e.what()).find("pose_detection"), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(HostileMedia, TruncatedCorruptAndFakeVideosGiveOneClearError) {
  if (!fs::exists(kMedia / "Megamind.avi")) GTEST_SKIP() << "opencv-doc sample media missing";
  const std::string video = slurp(kMedia / "Megamind.avi");
  // Cut short at several points, including inside the header.
  for (double frac : {0.0005, 0.01, 0.3, 0.9}) {
    const fs::path p = scratch() / ("cut_" + std::to_string(static_cast<int>(frac * 10000)) + ".avi");
    spit(p, std::string_view(video).substr(0, static_cast<std::size_t>(frac * static_cast<double>(video.size()))));
    std::printf("truncated %.2f%%: %s\n", 100 * frac, drain(p.string()).c_str());
  }
  // Bytes overwritten in the middle of the stream (and in the header).
  std::string bad = video;
  for (std::size_t i = bad.size() / 3; i < bad.size() / 3 + 20000; i += 7) bad[i] = static_cast<char>(bad[i] ^ 0x5A);
  spit(scratch() / "corrupt.avi", bad);
  std::printf("corrupt stream: %s\n", drain((scratch() / "corrupt.avi").string()).c_str());
  bad = video;
  for (std::size_t i = 8; i < 400; ++i) bad[i] = static_cast<char>(i * 31);
  spit(scratch() / "corrupt_header.avi", bad);
  std::printf("corrupt header: %s\n", drain((scratch() / "corrupt_header.avi").string()).c_str());
  // Debian ships a really broken file.
  if (fs::exists(kMedia / "Megamind_bugy.avi"))
    std::printf("Megamind_bugy.avi: %s\n", drain((kMedia / "Megamind_bugy.avi").string()).c_str());
  // Zero-size files and text dressed up as media.
  spit(scratch() / "empty.avi", "");
  EXPECT_EQ(drain((scratch() / "empty.avi").string()).rfind("error: ", 0), 0u);
  spit(scratch() / "empty.png", "");
  EXPECT_EQ(drain((scratch() / "empty.png").string()).rfind("error: ", 0), 0u);
  spit(scratch() / "text.jpg", "this is not a picture\n");
  EXPECT_EQ(drain((scratch() / "text.jpg").string()).rfind("error: ", 0), 0u);
  spit(scratch() / "text.mp4", std::string(5000, 'x'));
  EXPECT_EQ(drain((scratch() / "text.mp4").string()).rfind("error: ", 0), 0u);
  EXPECT_EQ(drain((scratch() / "does_not_exist.avi").string()).rfind("error: ", 0), 0u);
  // A truncated image.
  if (fs::exists(kMedia / "messi5.jpg")) {
    const std::string jpg = slurp(kMedia / "messi5.jpg");
    spit(scratch() / "cut.jpg", std::string_view(jpg).substr(0, jpg.size() / 2));
    std::printf("truncated jpeg: %s\n", drain((scratch() / "cut.jpg").string()).c_str());
  }
}

TEST(HostileMedia, ModelFilesCutShortOrReplacedGiveModelError) {
  if (!haveModels()) GTEST_SKIP() << "no model cache (scripts/fetch-models)";
  const std::string good = slurp(modelDir() / "hand_recrop.tflite");
  int errors = 0;
  // Every cut of the file (a sample of offsets, header and tail included) is a ModelError.
  for (std::size_t cut : {std::size_t{0}, std::size_t{3}, std::size_t{8}, std::size_t{64}, std::size_t{1000},
                          good.size() / 4, good.size() / 2, good.size() - 100, good.size() - 1}) {
    try {
      (void)vision::parseTfliteModel(
          std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(good.data()), cut), "cut.tflite");
      ADD_FAILURE() << "a model cut to " << cut << " bytes was accepted";
    } catch (const vision::ModelError& e) {
      EXPECT_NE(std::string(e.what()).find("cut.tflite"), std::string::npos);
      ++errors;
    }
  }
  EXPECT_EQ(errors, 9);
  // A model directory where one model is broken: the tracker refuses to start with a ModelError
  // naming that file; with the directory repaired it starts.
  const fs::path dir = brokenModelDir();
  const std::string pd = slurp(modelDir() / "pose_detection.tflite");
  const std::string jpeg = fs::exists(kMedia / "messi5.jpg") ? slurp(kMedia / "messi5.jpg") : std::string(3000, 'j');
  expectTrackerRefuses(dir, "cut short", pd.substr(0, pd.size() / 2));
  expectTrackerRefuses(dir, "zero bytes", "");
  expectTrackerRefuses(dir, "a JPEG", jpeg);
  restoreModel(dir);
  vision::TrackerOptions o;
  o.models = dir;
  EXPECT_NO_THROW(vision::HolisticTracker{o});
}

// A model replaced by ANOTHER valid TFLite model (hand_recrop.tflite saved as
// pose_detection.tflite) is refused when the tracker loads it, naming the file.
TEST(HostileMedia, ModelReplacedByAnotherModelIsRefusedAtLoad) {
  if (!haveModels()) GTEST_SKIP() << "no model cache (scripts/fetch-models)";
  const fs::path dir = brokenModelDir();
  expectTrackerRefuses(dir, "another model (hand_recrop)", slurp(modelDir() / "hand_recrop.tflite"));
  restoreModel(dir);
}

TEST(HostileMedia, AbsurdImagesGiveAClearErrorOrNoLandmarksAndTheTrackerStaysUsable) {
  if (!haveModels()) GTEST_SKIP() << "no model cache (scripts/fetch-models)";
  vision::TrackerOptions o;
  o.static_image = true;
  o.smooth = false;
  vision::HolisticTracker tracker(o);
  struct Case {
    const char* what;
    cv::Mat image;
  };
  const Case cases[] = {
      {"empty Mat", cv::Mat()},
      {"1x1", cv::Mat(1, 1, CV_8UC3, cv::Scalar(10, 20, 30))},
      {"1x4000", cv::Mat(1, 4000, CV_8UC3, cv::Scalar(200, 0, 0))},
      {"3000x2", cv::Mat(3000, 2, CV_8UC3, cv::Scalar(0, 200, 0))},
      {"grey 8UC1", cv::Mat(480, 640, CV_8UC1, cv::Scalar(128))},
      {"4 channels", cv::Mat(480, 640, CV_8UC4, cv::Scalar(1, 2, 3, 4))},
      {"float image", cv::Mat(480, 640, CV_32FC3, cv::Scalar(0.5, 0.5, 0.5))},
      {"all black", cv::Mat(480, 640, CV_8UC3, cv::Scalar(0, 0, 0))},
      {"4000x4000 noise", [] {
         cv::Mat m(4000, 4000, CV_8UC3);
         cv::randu(m, cv::Scalar::all(0), cv::Scalar::all(255));
         return m;
       }()},
  };
  double t = 0;
  for (const auto& c : cases) {
    try {
      const auto f = tracker.track(c.image, t, static_cast<std::int64_t>(t * 30));
      EXPECT_TRUE(finiteFrame(f)) << c.what << ": non-finite landmarks";
      std::printf("%-16s -> %s\n", c.what, f.pose ? "a pose (finite)" : "no pose");
    } catch (const std::invalid_argument& e) {  // vision::MediaError is one
      std::printf("%-16s -> error: %s\n", c.what, e.what());
    }
    t += 1.0 / 30;
  }
  // Still usable: a real photo of a person gives a finite pose.
  if (fs::exists(kMedia / "messi5.jpg")) {
    const cv::Mat img = cv::imread((kMedia / "messi5.jpg").string());
    ASSERT_FALSE(img.empty());
    const auto f = tracker.track(img, t, 999);
    EXPECT_TRUE(finiteFrame(f));
    std::printf("messi5.jpg after the hostile inputs -> %s\n", f.pose ? "a pose" : "no pose");
  }
}

// A camera that disappears mid-stream: frames arrive and are tracked, the feeder is SIGKILLed
// mid-frame, next() throws one MediaError naming the source ("camera lost after N frames") in
// bounded time, and the same process then opens another live source and tracks it.
TEST(HostileMedia, CameraLostMidStreamIsOneErrorAndTheTrackerStaysUsable) {
  if (!haveModels()) GTEST_SKIP() << "no model cache (scripts/fetch-models)";
  if (!fs::exists(kMedia / "messi5.jpg")) GTEST_SKIP() << "opencv-doc sample media missing";
  const test::Watchdog watchdog(600);  // ends a hang only: far beyond any loaded machine
  const cv::Mat person = cv::imread((kMedia / "messi5.jpg").string());
  const auto stream = test::y4mOf({person}, 30);
  vision::HolisticTracker tracker;
  const fs::path fifo = scratch() / "camera.fifo";
  int tracked = 0, withPose = 0;
  std::string error;
  double waited = 0;
  {
    test::LiveFeed feed(fifo, stream, 120.0, 5);  // 5 frames, half a frame, then SIGKILL
    auto src = vision::openSource(fifo.string());
    ASSERT_EQ(src->kind(), vision::SourceKind::kCamera);
    vision::Frame f;
    auto t0 = std::chrono::steady_clock::now();
    try {
      while (src->next(f)) {
        const auto lf = tracker.track(f.bgr, f.t, f.index);
        EXPECT_TRUE(finiteFrame(lf));
        ++tracked;
        withPose += lf.pose ? 1 : 0;
        t0 = std::chrono::steady_clock::now();
      }
    } catch (const vision::MediaError& e) {
      error = e.what();
    }
    waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_TRUE(feed.kill());
    EXPECT_FALSE(src->next(f));
  }
  EXPECT_EQ(tracked, 5);
  EXPECT_GE(withPose, 4);  // messi5.jpg shows a person the tracker finds
  EXPECT_NE(error.find(fifo.string() + ": camera lost after 5 frames"), std::string::npos) << error;
  EXPECT_LT(waited, 60.0);  // a hang's safety net, not a speed bar (the loss is seen at EOF of the pipe)
  std::printf("camera lost: %d frames tracked (%d with a pose), then after %.3f s: %s\n", tracked, withPose, waited,
              error.c_str());
  // Usable afterwards: a new live source through the same path, tracked by the same tracker.
  test::LiveFeed again(fifo, stream, 120.0);
  auto src = vision::openSource(fifo.string());
  vision::Frame f;
  int poses = 0;
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(src->next(f)) << k;
    poses += tracker.track(f.bgr, 1.0 + f.t, 100 + f.index).pose ? 1 : 0;
  }
  EXPECT_GE(poses, 2);
}

// `dqmotion track` on a camera that disappears: one error line, exit 3 (runtime), and the
// landmark file holds every frame read before the loss.
TEST(HostileMedia, TrackCommandOnALostCameraWritesTheFramesSoFarAndFails) {
  if (!haveModels()) GTEST_SKIP() << "no model cache (scripts/fetch-models)";
  if (!fs::exists(kMedia / "messi5.jpg")) GTEST_SKIP() << "opencv-doc sample media missing";
  const fs::path exe = fs::path(DQM_BINARY_DIR) / "apps" / "dqmotion" / "dqmotion";
  if (!fs::exists(exe)) GTEST_SKIP() << "dqmotion is not built";
  const test::Watchdog watchdog(600);  // ends a hang only: far beyond any loaded machine
  const fs::path fifo = scratch() / "cli_camera.fifo", out = scratch() / "lost.jsonl",
                 err = scratch() / "lost.err";
  test::LiveFeed feed(fifo, test::y4mOf({cv::imread((kMedia / "messi5.jpg").string())}, 30), 120.0, 8);
  const std::string cmd = "'" + exe.string() + "' track '" + fifo.string() + "' -o '" + out.string() +
                          "' --no-hands >/dev/null 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << cmd;
  EXPECT_EQ(WEXITSTATUS(status), 3) << cmd;
  const std::string stderrText = slurp(err);
  // one line besides the progress lines (those come and go with the machine's speed)
  EXPECT_EQ(dqm::test::nonProgressLines(stderrText), 1u) << stderrText;
  EXPECT_NE(stderrText.find("camera lost after 8 frames"), std::string::npos) << stderrText;
  EXPECT_NE(stderrText.find(fifo.string()), std::string::npos) << stderrText;
  EXPECT_NE(stderrText.find("8 frames tracked and written to"), std::string::npos) << stderrText;
  const auto frames = io::readLandmarksJsonl(out.string());
  ASSERT_EQ(frames.size(), 8u);
  for (std::size_t k = 0; k < frames.size(); ++k) EXPECT_EQ(frames[k].frame, static_cast<std::int64_t>(k));
  std::printf("dqmotion track, camera lost: exit %d, %zu landmark lines, stderr: %s", WEXITSTATUS(status),
              frames.size(), stderrText.c_str());
}
