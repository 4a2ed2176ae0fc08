// The real dqmotion-studio under Xvfb, driven by a script (issue 7's CI check): the screenshot is
// checked by properties (panes present, motion colors drawn in the 3D view), and the files the
// script exported are read back.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

#if DQM_HAVE_LIVE
#include <opencv2/videoio.hpp>

#include "common/cli_files.hpp"
#endif

#include "common/paper_tables.hpp"
#include "common/video_read_back.hpp"
#include "common/scratch_dir.hpp"
#include "dqm/io/convert.hpp"
#include "dqm/io/journal.hpp"
#include "dqm/io/landmarks_jsonl.hpp"
#include "dqm/render/color.hpp"
#include "dqm/render/image.hpp"
#include "render/gl_support.hpp"
#include "studio/metric_landmarks.hpp"
#include "studio/synthetic_landmarks.hpp"

namespace fs = std::filesystem;
using namespace dqm;
using namespace dqm::render;

namespace {
const std::string kTable = dqm::testing::paperTable("table_3_1_planar.csv");

fs::path tmpDir() { return dqm::testing::scratchDir("studio_app"); }

bool haveXvfb() { return std::system("command -v Xvfb > /dev/null 2>&1") == 0; }

/// tests/render/studio/with_xvfb.sh: a private Xvfb per run, its display chosen by the server.
/// (An absolute path from CMake: __FILE__ is relative when a compiler cache rewrites paths.)
const std::string kWithXvfb = DQM_WITH_XVFB;

/// The command line of one scripted run; the journal always in the test's folder (never the
/// user's), so a run never finds another's unfinished recording.
std::string studioCommand(const std::string& script, const fs::path& shot, const std::string& size,
                          const std::string& extra, const fs::path& log, const fs::path& journal) {
  const fs::path s = log.parent_path() / (log.stem().string() + "_script.txt");
  std::ofstream(s) << script;
  return "DQM_STUDIO_JOURNAL=" + journal.string() + " " + kWithXvfb + " " +
         std::string(DQM_STUDIO) + " --size " + size + " --script " + s.string() +
         (shot.empty() ? "" : " --screenshot " + shot.string()) + " " + extra + " > " + log.string() + " 2>&1";
}

int runStudio(const std::string& script, const fs::path& shot, const std::string& size = "1280x800",
              const std::string& extra = "", const fs::path& log = tmpDir() / "log.txt",
              const fs::path& journal = tmpDir() / "journal.dqj") {
  const int rc = std::system(studioCommand(script, shot, size, extra, log, journal).c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string readText(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

/// The first number after `prefix` in the log ("recording stopped: 15 frames" -> 15), or -1.
long numberAfter(const std::string& text, const std::string& prefix) {
  const auto at = text.find(prefix);
  if (at == std::string::npos) return -1;
  return std::atol(text.c_str() + at + prefix.size());
}

long countLines(const std::string& text, const std::string& prefix) {
  long n = 0;
  for (std::size_t at = text.find(prefix); at != std::string::npos; at = text.find(prefix, at + 1))
    if (at == 0 || text[at - 1] == '\n') ++n;
  return n;
}

struct Rect {
  int x0, y0, x1, y1;
};
int count(const Image& img, Rect r, const std::function<bool(Rgb)>& pred) {
  int n = 0;
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) n += pred(img.at(x, y)) ? 1 : 0;
  return n;
}
}  // namespace

TEST(StudioApp, ScriptedSessionScreenshotAndExports) {
  if (!haveXvfb()) GTEST_SKIP() << "Xvfb is not installed: no display to open a window on";
  const fs::path lm = tmpDir() / "hand.jsonl";
  io::writeLandmarksJsonl(lm.string(), studio::testdata::makeSequence().frames);
  const fs::path shot = tmpDir() / "studio.png", csv = tmpDir() / "bspline.csv", json = tmpDir() / "keys.json";
  const std::string script =
      "load-landmarks " + lm.string() + "\n"
      "frames 3\n"
      "import " + kTable + "\n"
      "motion bezier\n"
      "motion bspline 3\n"
      "motion interpolate 3 chord\n"
      "show trajectory on\n"
      "export-motion bspline " + csv.string() + "\n"
      "export-keys " + json.string() + "\n"
      "frames 2\n";
  const int rc = runStudio(script, shot);
  if (rc == 3) {
    std::ifstream log(tmpDir() / "log.txt");
    const std::string text((std::istreambuf_iterator<char>(log)), {});
    GTEST_SKIP() << "no OpenGL window could be made: " << text;
  }
  ASSERT_EQ(rc, 0);
  const Image img = readImage(shot);
  ASSERT_EQ(img.width, 1280);
  ASSERT_EQ(img.height, 800);
  // The layout (main.cpp): status line 26 px; top row 45 % of the rest; thirds across.
  const int top = static_cast<int>((800 - 26) * 0.45), third = 1280 / 3;
  const Rect video{4, 24, third - 4, top - 4}, plots{2 * third + 8, 50, 1280 - 8, top - 30},
      view3d{8, top + 30, 2 * third - 8, 800 - 26 - 40}, control{2 * third + 4, top + 24, 1276, 774};
  // Plots pane: a white plot area.
  EXPECT_GT(count(img, plots, [](Rgb c) { return c == colors::kWhite; }), (plots.x1 - plots.x0) * (plots.y1 - plots.y0) / 2);
  // 3D view: black background with the three motions in the seed's colors.
  const int area = (view3d.x1 - view3d.x0) * (view3d.y1 - view3d.y0);
  EXPECT_GT(count(img, view3d, [](Rgb c) { return c == colors::kBlack; }), area / 2);
  for (Rgb want : {colors::kBezier, colors::kBSplineApprox, colors::kBSplineInterp})
    EXPECT_GT(count(img, view3d, [&](Rgb c) { return dqm::render::testing::isShadeOf(c, want, 0.5, 30); }), 40)
        << int(want.r) << "," << int(want.g) << "," << int(want.b);
  // Video pane: the landmark overlay (white pose dots, blue hand lines) over the dark canvas.
  EXPECT_GT(count(img, video, [](Rgb c) { return c.r > 200 && c.g > 200 && c.b > 200; }), 20);
  EXPECT_GT(count(img, video, [](Rgb c) { return c.b > 200 && c.g > 150 && c.r < 60; }), 20);
  // Control box: text and widgets (many light text pixels on the dark window).
  EXPECT_GT(count(img, control, [](Rgb c) { return c.r > 180 && c.g > 180 && c.b > 180; }), 500);
  // What the script exported.
  const auto motion = io::readTracks(csv);
  ASSERT_EQ(motion.tracks.size(), 1u);
  EXPECT_EQ(motion.tracks[0].present(), 101u);
  const auto keys = io::readTracks(json);
  ASSERT_FALSE(keys.tracks.empty());
  EXPECT_EQ(keys.tracks[0].present(), 8u);
}

TEST(StudioApp, BadScriptFailsWithBadInput) {
  if (!haveXvfb()) GTEST_SKIP() << "Xvfb is not installed";
  const int rc = runStudio("import /no/such/file.csv\n", tmpDir() / "never.png", "640x480");
  if (rc == 3) GTEST_SKIP() << "no OpenGL window could be made";
  EXPECT_EQ(rc, 2);
  EXPECT_FALSE(fs::exists(tmpDir() / "never.png"));
}

TEST(StudioApp, HelpDocumentsScriptAndScreenshot) {
  const std::string out = (tmpDir() / "help.txt").string();
  ASSERT_EQ(std::system((std::string(DQM_STUDIO) + " --help > " + out).c_str()), 0);
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("--script"), std::string::npos);
  EXPECT_NE(text.find("--screenshot"), std::string::npos);
  EXPECT_NE(text.find("export-motion"), std::string::npos);
  // The crash journal's path rule and the actions that answer the recovery question.
  for (const char* want : {"--journal", "DQM_STUDIO_JOURNAL", "XDG_STATE_HOME", "recover | discard-recovery",
                           "export-camera-video", "wait-frames", "| pause | step", "--frame camera|pixels",
                           "--fov DEG", "--calibration FILE", "frame auto|camera|pixels", "calibration FILE|none",
                           "print-quality", "z < 0"})
    EXPECT_NE(text.find(want), std::string::npos) << want;
}

// ---- the camera frame C: --frame, --fov, --calibration, the depth readout (issue 12) ---------

namespace {
/// All 'status: ' lines of a log.
std::vector<std::string> statusLines(const std::string& text) {
  std::vector<std::string> out;
  for (std::size_t at = text.find("status: "); at != std::string::npos; at = text.find("status: ", at + 1))
    if (at == 0 || text[at - 1] == '\n') out.push_back(text.substr(at, text.find('\n', at) - at));
  return out;
}
/// The number after "depth <part> " in a status line ("depth right hand 0.612 m"), or NaN.
double depthIn(const std::string& line, const std::string& part) {
  const std::string key = "depth " + part + " ";
  const auto at = line.find(key);
  if (at == std::string::npos) return std::nan("");
  char* end = nullptr;
  const double v = std::strtod(line.c_str() + at + key.size(), &end);
  return end && std::strncmp(end, " m", 2) == 0 ? v : std::nan("");
}
}  // namespace

TEST(StudioApp, FrameFovAndCalibrationOptions) {
  // Bad values of the options are usage errors before any window opens.
  for (const char* bad : {" --frame metres", " --fov 0", " --fov wide", " --fov 60 --calibration x.yaml"}) {
    const int rc = std::system((std::string(DQM_STUDIO) + bad + " > /dev/null 2>&1").c_str());
    EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 1) << bad;
  }
  if (!haveXvfb()) GTEST_SKIP() << "Xvfb is not installed";
  const fs::path dir = tmpDir() / "camera_options";
  fs::create_directories(dir);
  const fs::path bad = dir / "bad_calibration.yaml", lm = dir / "metric.jsonl", log = dir / "log.txt";
  std::ofstream(bad) << "dqmotion_calibration: 1\nimage_width: 640\nfx: [oops\n";
  const auto k = capture::intrinsicsFromFov(640, 480, 60);
  io::writeLandmarksJsonl(lm.string(), studio::testdata::metricHand(k, 60, studio::testdata::stillAt));
  // A malformed --calibration is the status line's error; the studio goes on with the field of
  // view, and the depth readout reads the hand's distance.
  const int rc = runStudio("capture continuous spatial\nprint-status\nframes 40\nprint-status\nfov 70\nframes 1\n"
                           "print-status\nframe pixels\nprint-status\n",
                           {}, "1280x800", "--frame camera --calibration " + bad.string() + " --landmarks " + lm.string(),
                           log, dir / "journal.dqj");
  if (rc == 3) GTEST_SKIP() << "no OpenGL window could be made";
  ASSERT_EQ(rc, 0) << readText(log);
  const auto st = statusLines(readText(log));
  ASSERT_EQ(st.size(), 4u) << readText(log);
  EXPECT_NE(st[0].find("error: "), std::string::npos) << st[0];
  EXPECT_NE(st[0].find(bad.string()), std::string::npos) << st[0];
  EXPECT_NE(st[1].find("next: frame C (m), fov 60 deg (default)"), std::string::npos) << st[1];
  const double d60 = depthIn(st[1], "right hand");
  EXPECT_NEAR(d60, studio::testdata::trueDepth(studio::testdata::stillAt(0)), 1e-3) << st[1];
  EXPECT_NE(st[1].find("(noise 0.0000 m over 1 s)"), std::string::npos) << st[1];
  EXPECT_NE(st[2].find("next: frame C (m), fov 70 deg"), std::string::npos) << st[2];
  EXPECT_LT(depthIn(st[2], "right hand"), d60);  // a wider field of view: a nearer hand
  EXPECT_NE(st[3].find("next: frame W (px)"), std::string::npos) << st[3];

  // In a script, a malformed calibration file stops the script with a clear error (exit 2).
  const int rc2 = runStudio("calibration " + bad.string() + "\n", {}, "640x480", "", dir / "log2.txt", dir / "journal.dqj");
  EXPECT_EQ(rc2, 2) << readText(dir / "log2.txt");
  const std::string text2 = readText(dir / "log2.txt");
  EXPECT_NE(text2.find("script line 1"), std::string::npos) << text2;
  EXPECT_NE(text2.find(bad.string()), std::string::npos) << text2;
}

TEST(StudioApp, ALandmarkRecordingInTheCameraFrameIsExportedInMetres) {
  if (!haveXvfb()) GTEST_SKIP() << "Xvfb is not installed";
  const fs::path dir = tmpDir() / "camera_frame";
  fs::create_directories(dir);
  const fs::path lm = dir / "metric.jsonl", csv = dir / "captured.csv", log = dir / "log.txt", shot = dir / "studio_camera.png";
  const auto k = capture::intrinsicsFromFov(640, 480, 60);
  io::writeLandmarksJsonl(lm.string(), studio::testdata::metricHand(k, 90, studio::testdata::movingAt));
  const int rc = runStudio("load-landmarks " + lm.string() + "\ncapture continuous spatial\nrecord-all\nprint-status\n"
                           "print-quality\nexport-captured " + csv.string() + "\nframes 2\n",
                           shot, "1600x1000", "", log, dir / "journal.dqj");
  if (rc == 3) GTEST_SKIP() << "no OpenGL window could be made";
  ASSERT_EQ(rc, 0) << readText(log);
  const std::string text = readText(log);
  EXPECT_NE(text.find("key positions in frame C (m)"), std::string::npos) << text;
  EXPECT_NE(text.find("quality: frames: 90 read, 90 recorded, 90 tracked"), std::string::npos) << text;
  EXPECT_NE(text.find("in frame C (metres"), std::string::npos) << text;  // the export's message
  EXPECT_NE(text.find("quality: right hand: seen in 90 of 90 frames (100%), distance 0."), std::string::npos) << text;
  const auto set = io::readTracks(csv);
  EXPECT_EQ(set.frame, capture::PoseFrame::kCamera) << "the CSV's header says frame C, units m";
  ASSERT_EQ(set.tracks.size(), 1u);
  ASSERT_EQ(set.tracks[0].present(), 90u);
  for (const auto& q : set.tracks[0].presentPoses()) {
    const Vec3 d = rigidFromDualQuat(q).d;
    EXPECT_LT(d.z(), -0.3);  // metres in front of the camera
    EXPECT_GT(d.z(), -0.7);
  }
  EXPECT_TRUE(fs::exists(shot));
}

// ---- the crash journal: a real process killed mid-recording ---------------------------------

TEST(StudioApp, SigkillMidRecordingIsRecoveredAtTheNextStart) {
  if (!haveXvfb()) GTEST_SKIP() << "Xvfb is not installed";
  const fs::path dir = tmpDir() / "kill";
  fs::create_directories(dir);
  const fs::path lm = dir / "hand.jsonl", journal = dir / "state" / "recording.dqj", log = dir / "log.txt";
  io::writeLandmarksJsonl(lm.string(), studio::testdata::makeSequence().frames);
  // Record the landmark file played in real time (30 fps) until killed.
  const std::string cmd = studioCommand("load-landmarks " + lm.string() + "\ncapture continuous spatial\nrecord\nplay on\nwait 120\n",
                                        {}, "640x480", "--trace", log, journal);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Kill the studio (not with_xvfb.sh, which then tidies its X server away) once 2.5 s are recorded.
  long studioPid = -1;
  bool killed = false;
  int status = 0;
  // Polled until 75 frames are recorded however slow the machine; the deadline only ends a hang.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (!killed && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const std::string text = readText(log);
    studioPid = numberAfter(text, "pid ");
    if (studioPid > 0 && countLines(text, "recorded frame ") >= 75) {
      ASSERT_EQ(kill(static_cast<pid_t>(studioPid), SIGKILL), 0);
      killed = true;
    }
    if (waitpid(child, &status, WNOHANG) == child) break;
  }
  if (!killed) {
    const std::string text = readText(log);
    kill(child, SIGTERM);
    waitpid(child, &status, 0);
    if (text.find("cannot open an OpenGL") != std::string::npos || text.find("no display") != std::string::npos)
      GTEST_SKIP() << "no OpenGL window could be made: " << text;
    FAIL() << "the studio did not record: " << text;
  }
  waitpid(child, &status, 0);
  // What the studio had recorded when it died: the last 'recorded frame F t T' line (printed and
  // flushed right after each frame was recorded and journaled).
  const std::string text = readText(log);
  long lastFrame = -1;
  double lastT = -1;
  for (std::size_t at = text.find("recorded frame "); at != std::string::npos; at = text.find("recorded frame ", at + 1)) {
    char* end = nullptr;
    const long f = std::strtol(text.c_str() + at + 15, &end, 10);
    if (std::strncmp(end, " t ", 3) != 0) continue;  // a line cut by the kill
    char* tend = nullptr;
    const double t = std::strtod(end + 3, &tend);
    if (*tend != '\n') continue;
    lastFrame = f;
    lastT = t;
  }
  ASSERT_GE(lastFrame, 74);
  ASSERT_TRUE(fs::exists(journal));
  const io::JournalReplay rep = io::replayJournal(journal);
  EXPECT_NE(rep.tail, io::JournalTail::kClosed);
  const auto frames = rep.frames();
  ASSERT_FALSE(frames.empty());
  for (std::size_t k = 0; k < frames.size(); ++k) EXPECT_EQ(frames[k].frame, frames[0].frame + static_cast<std::int64_t>(k));
  // design §6: at most the last second is lost. Source time is wall time here (real-time playback).
  const double lost = lastT - frames.back().t;
  std::printf("SIGKILL after %ld recorded frames (t %.3f s): journal holds %zu frames up to t %.3f s, %ld frames = %.3f s lost (tail %s)\n",
              lastFrame - frames[0].frame + 1, lastT, frames.size(), frames.back().t,
              lastFrame - static_cast<long>(frames.back().frame), lost, io::toString(rep.tail));
  RecordProperty("lost_seconds", std::to_string(lost));
  EXPECT_GE(lost, 0.0);
  EXPECT_LE(lost, 1.0);

  // The next start finds it and recovers it; the script answers the Recover / Discard question.
  const fs::path csv = dir / "recovered.csv", shot = dir / "recovered.png";
  ASSERT_EQ(runStudio("recover\nexport-captured " + csv.string() + "\nframes 2\n", shot, "1280x800", "", dir / "log2.txt", journal), 0)
      << readText(dir / "log2.txt");
  EXPECT_FALSE(fs::exists(journal));
  const auto tracks = io::readTracks(csv);
  ASSERT_EQ(tracks.tracks.size(), 1u);
  EXPECT_EQ(tracks.tracks[0].present(), frames.size());  // the right hand is seen in every synthetic frame
  EXPECT_NE(readText(dir / "log2.txt").find("recovered the unfinished recording: " + std::to_string(frames.size()) + " frames, " +
                                            std::to_string(frames.size()) + " poses"),
            std::string::npos)
      << readText(dir / "log2.txt");
  EXPECT_TRUE(fs::exists(shot));
}

TEST(StudioApp, AJournalLeftOnDiskIsOfferedAndCanBeDiscarded) {
  if (!haveXvfb()) GTEST_SKIP() << "Xvfb is not installed";
  const fs::path dir = tmpDir() / "discard";
  fs::create_directories(dir);
  const fs::path journal = dir / "recording.dqj";
  {
    io::JournalMeta meta;
    meta.what = "continuous capture";
    meta.extra = {{"type", "continuous"}, {"control", "command"}, {"start_t", "0"}, {"parts", "right-hand"}};
    auto w = io::JournalWriter::create(journal, meta);
    for (const auto& f : studio::testdata::makeSequence().frames) w.append(f);
    w.sync();
  }  // closed, but left behind: the studio offers it
  const int rc = runStudio("print-status\ndiscard-recovery\nprint-status\n", dir / "shot.png", "1280x800", "", dir / "log.txt", journal);
  if (rc == 3) GTEST_SKIP() << "no OpenGL window could be made";
  ASSERT_EQ(rc, 0) << readText(dir / "log.txt");
  const std::string text = readText(dir / "log.txt");
  EXPECT_NE(text.find("not recording (unfinished recording in " + journal.string() + ")"), std::string::npos) << text;
  EXPECT_NE(text.find("unfinished recording discarded"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(journal));
}

// ---- live video: the camera recording, play/pause/step/loop, a source that fails --------------

#if DQM_HAVE_LIVE
namespace {
const std::string kVtest = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";

struct VideoInfo {
  int frames = 0, width = 0, height = 0;
};
VideoInfo readVideo(const fs::path& p) {
  cv::VideoCapture cap(p.string());
  VideoInfo v;
  if (!cap.isOpened()) return v;
  v.width = static_cast<int>(cap.get(cv::CAP_PROP_FRAME_WIDTH));
  v.height = static_cast<int>(cap.get(cv::CAP_PROP_FRAME_HEIGHT));
  cv::Mat img;
  while (cap.read(img)) ++v.frames;
  return v;
}
}  // namespace

TEST(StudioApp, CameraRecordingOfAVideoIsSavedAsMp4) {
  if (!haveXvfb()) GTEST_SKIP() << "Xvfb is not installed";
  if (!fs::exists(kVtest)) GTEST_SKIP() << kVtest << " missing (Debian's opencv-doc)";
  const fs::path dir = tmpDir() / "camrec";
  fs::create_directories(dir);
  const fs::path mp4 = dir / "camera.mp4", shot = dir / "shot.png", log = dir / "log.txt";
  const int rc = runStudio("open-media " + kVtest + "\ncapture continuous spatial\nwait-frames 3\nrecord\nwait-frames 12\n"
                           "stop\nexport-camera-video " + mp4.string() + "\nprint-status\n",
                           shot, "1280x800", "--trace", log, dir / "journal.dqj");
  if (rc == 3) GTEST_SKIP() << "no OpenGL window could be made";
  ASSERT_EQ(rc, 0) << readText(log);
  const std::string text = readText(log);
  const long recorded = countLines(text, "recorded frame ");
  EXPECT_GE(recorded, 12);
  EXPECT_EQ(numberAfter(text, "recording stopped: "), recorded) << text;
  EXPECT_EQ(numberAfter(text, "camera recording: "), recorded) << text;
  EXPECT_EQ(dqm::render::mp4SampleEntries(mp4), std::vector<std::string>{"avc1"});  // H.264
  const VideoInfo v = readVideo(mp4);
  EXPECT_EQ(v.frames, recorded);
  EXPECT_EQ(v.width, 768);
  EXPECT_EQ(v.height, 576);
  // The status line names the source and its state.
  EXPECT_NE(text.find("status: source: video vtest.avi "), std::string::npos) << text;
  EXPECT_EQ(text.find("source: none"), std::string::npos);
  // The video pane shows the picture (vtest's colors, not the dark empty canvas).
  const Image img = readImage(shot);
  const int top = static_cast<int>((800 - 26) * 0.45), third = 1280 / 3;
  const Rect video{8, 30, third - 8, top - 60};
  EXPECT_GT(count(img, video, [](Rgb c) { return c.g > 60 && std::abs(int(c.g) - int(c.r)) + std::abs(int(c.g) - int(c.b)) > 20; }),
            (video.x1 - video.x0) * (video.y1 - video.y0) / 4);
}

TEST(StudioApp, VideoPauseStepAndLoop) {
  if (!haveXvfb()) GTEST_SKIP() << "Xvfb is not installed";
  const fs::path dir = tmpDir() / "playback";
  fs::create_directories(dir);
  const fs::path clip = dir / "clip.avi", log = dir / "log.txt";
  {
    cv::VideoWriter w(clip.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, cv::Size(320, 240));
    ASSERT_TRUE(w.isOpened());
    for (int k = 0; k < 12; ++k) w.write(cv::Mat(240, 320, CV_8UC3, cv::Scalar(20.0 * k, 100, 50)));
  }
  // Opened paused, so a slow machine cannot play the clip to its end before the script looks
  // (a 'wait-frames 2' then 'pause' once raced a loaded CI machine and lost).
  const int rc = runStudio("open-media-paused " + clip.string() + "\nstep 2\nwait 0.4\nprint-status\nwait 0.4\nprint-status\n"
                           "step 3\nprint-status\nloop on\nplay on\nwait-frames 16\nprint-status\n",
                           {}, "1280x800", "", log, dir / "journal.dqj");
  if (rc == 3) GTEST_SKIP() << "no OpenGL window could be made";
  ASSERT_EQ(rc, 0) << readText(log);
  const std::string text = readText(log);
  std::vector<std::string> st;
  for (std::size_t at = text.find("status: "); at != std::string::npos; at = text.find("status: ", at + 1))
    st.push_back(text.substr(at, text.find('\n', at) - at));
  ASSERT_EQ(st.size(), 4u) << text;
  // Paused: the position stands still; step 3 moves it by exactly 3; loop wraps past the end.
  std::vector<int> p;
  for (const auto& line : st) {
    const auto at = line.find("clip.avi ");
    ASSERT_NE(at, std::string::npos) << line;
    ASSERT_NE(line.find("/12", at), std::string::npos) << line;
    p.push_back(std::atoi(line.c_str() + at + 9));
    if (p.size() <= 3) {
      EXPECT_NE(line.find("paused"), std::string::npos) << line;
    }
  }
  EXPECT_EQ(p[0], 2);  // two steps from before the first frame: frames 1 and 2 shown
  EXPECT_EQ(p[0], p[1]);
  EXPECT_EQ(p[2], p[1] + 3);
  EXPECT_NE(st[3].find("loop"), std::string::npos) << st[3];
  EXPECT_EQ(st[3].find("paused"), std::string::npos) << st[3];
  EXPECT_EQ(st[3].find("ended"), std::string::npos) << st[3];
  EXPECT_LT(p[3], p[2] + 16);  // the position restarted within the file
}

TEST(StudioApp, AVideoRecordedInTheCameraFrameIsInMetresWithADepthReadout) {
  if (!haveXvfb()) GTEST_SKIP() << "Xvfb is not installed";
  if (!fs::exists(kVtest)) GTEST_SKIP() << kVtest << " missing (Debian's opencv-doc)";
  if (!dqm::testing::haveTrackerModels()) GTEST_SKIP() << "no tracker models in the model cache";
  const fs::path dir = tmpDir() / "camera_frame_video";
  fs::create_directories(dir);
  const fs::path csv = dir / "hips.csv", log = dir / "log.txt", clip = dir / "vtest_walkers.avi";
  // vtest's frames 163-202: the tracker finds a walker there (before frame ~160 it finds nobody).
  {
    cv::VideoCapture in(kVtest);
    ASSERT_TRUE(in.isOpened());
    cv::Mat img;
    for (int i = 0; i < 163; ++i) ASSERT_TRUE(in.read(img));
    cv::VideoWriter out(clip.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, cv::Size(768, 576));
    ASSERT_TRUE(out.isOpened());
    for (int i = 0; i < 40 && in.read(img); ++i) out.write(img);
  }
  // The studio tracks the video itself, so its frames carry world landmarks: C is the default.
  const int rc = runStudio("open-media " + clip.string() + "\ncapture joint spatial\nselect-joint right-hip\nwait-frames 3\n"
                           "record\nwait-frames 5\nprint-status\nwait-frames 5\nprint-status\nwait-frames 5\nprint-status\n"
                           "stop\nprint-status\nprint-quality\nexport-captured " + csv.string() + "\n",
                           {}, "1280x800", "", log, dir / "journal.dqj");
  if (rc == 3) GTEST_SKIP() << "no OpenGL window could be made";
  ASSERT_EQ(rc, 0) << readText(log);
  const std::string text = readText(log);
  EXPECT_NE(text.find("right hip in frame C (m), camera fov 60 deg (default)"), std::string::npos) << text;
  // The depth readout: present and finite while the body is tracked (vtest's people are metres away).
  const auto st = statusLines(text);
  ASSERT_EQ(st.size(), 4u) << text;
  int finite = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NE(st[i].find("depth right hip"), std::string::npos) << st[i];
    const double d = depthIn(st[i], "right hip");
    if (std::isfinite(d)) {
      ++finite;
      EXPECT_GT(d, 0.5) << st[i];
      EXPECT_LT(d, 50) << st[i];
    }
  }
  EXPECT_GE(finite, 1) << text;
  EXPECT_NE(st[3].find("(frame C, m)"), std::string::npos) << st[3];
  EXPECT_NE(text.find("quality: frames: "), std::string::npos) << text;
  const auto set = io::readTracks(csv);
  ASSERT_EQ(set.tracks.size(), 1u);
  ASSERT_GT(set.tracks[0].present(), 0u);
  for (const auto& q : set.tracks[0].presentPoses()) {
    const Vec3 d = rigidFromDualQuat(q).d;
    EXPECT_LT(d.z(), 0) << "the subject is in front of the camera: z < 0 in C";
    EXPECT_GT(d.z(), -50) << "metres, not pixels";
  }
}

TEST(StudioApp, ATruncatedVideoIsReportedAndTheAppStaysUsable) {
  if (!haveXvfb()) GTEST_SKIP() << "Xvfb is not installed";
  if (!fs::exists(kVtest)) GTEST_SKIP() << kVtest << " missing (Debian's opencv-doc)";
  const fs::path dir = tmpDir() / "truncated";
  fs::create_directories(dir);
  const fs::path cut = dir / "vtest_cut.avi", lm = dir / "hand.jsonl", csv = dir / "after.csv", log = dir / "log.txt";
  ASSERT_EQ(std::system(("head -c 400000 " + kVtest + " > " + cut.string()).c_str()), 0);
  io::writeLandmarksJsonl(lm.string(), studio::testdata::makeSequence().frames);
  const int rc = runStudio("open-media " + cut.string() + "\nwait-end\nprint-status\nreconnect\nwait-frames 2\nprint-status\n"
                           "load-landmarks " + lm.string() + "\ncapture continuous planar\nrecord-all\nexport-captured " + csv.string() + "\n",
                           dir / "shot.png", "1280x800", "", log, dir / "journal.dqj");
  if (rc == 3) GTEST_SKIP() << "no OpenGL window could be made";
  ASSERT_EQ(rc, 0) << readText(log);
  const std::string text = readText(log);
  EXPECT_NE(text.find("LOST: the video ended after"), std::string::npos) << text;
  EXPECT_NE(text.find("truncated or damaged"), std::string::npos) << text;
  EXPECT_NE(text.find("message: video vtest_cut.avi lost:"), std::string::npos) << text;  // the visible message
  // Reconnect reads it again; then another source works as usual.
  const auto second = text.find("status: ", text.find("status: ") + 1);
  ASSERT_NE(second, std::string::npos);
  EXPECT_NE(text.find("video vtest_cut.avi", second), std::string::npos) << text;
  EXPECT_EQ(io::readTracks(csv).tracks.at(0).present(), studio::testdata::makeSequence().frames.size());
}
#endif

// ---- the 3D view's video from inside the running studio (issue 15) -----------------------------

TEST(StudioApp, ExportVideoUsesTheWindowsContext) {
  // Before, export-video made a second, headless EGL context, which cannot be made current beside
  // the window's (EGL_BAD_ACCESS), and the script aborted. Now the window's own context renders
  // into an offscreen framebuffer feeding render::VideoWriter (H.264).
  if (!haveXvfb()) GTEST_SKIP() << "Xvfb is not installed";
  const fs::path mp4 = tmpDir() / "view.mp4", log = tmpDir() / "video_log.txt";
  fs::remove(mp4);
  const std::string script =
      "import " + kTable + "\n"
      "motion bezier\n"
      "show trajectory on\n"
      "export-video " + mp4.string() + "\n"
      "print-status\n";
  const int rc = runStudio(script, {}, "1280x800", "", log);
  if (rc == 3) GTEST_SKIP() << "no OpenGL window could be made: " << readText(log);
  ASSERT_EQ(rc, 0) << readText(log);
  EXPECT_EQ(readText(log).find("EGL"), std::string::npos) << readText(log);
  const auto v = dqm::test::readBack(mp4, true);
  EXPECT_EQ(v.fourcc, "avc1");
  EXPECT_EQ(v.width, 640);
  EXPECT_EQ(v.height, 480);
  // The bezier motion's 101 samples grow pose by pose: one frame each (at most 300 frames).
  EXPECT_EQ(v.frames, 101) << readText(log);
  ASSERT_FALSE(v.images.empty());
  // The last frame shows the whole motion in the seed's bezier red on the 3D view's background.
  const cv::Mat& last = v.images.back();
  int red = 0;
  for (int y = 0; y < last.rows; ++y)
    for (int x = 0; x < last.cols; ++x) {
      const auto p = last.at<cv::Vec3b>(y, x);  // BGR
      red += p[2] > 150 && p[1] < 80 && p[0] < 80 ? 1 : 0;
    }
  EXPECT_GT(red, 200);
}
