// End-to-end: SIGINT / SIGTERM during `dqmotion track`, `run` and `capture` are results, not damage
// (issue 19 item 3). Real runs are killed once their output shows progress (the file polled for
// complete lines; the deadline is only a safety net, it never decides the outcome): the exit code
// is 128 + the signal, every landmark line parses with the project's reader, the message says what
// was kept, the overlay MP4 opens and holds as many frames as the landmark file, CSVs read whole.
// Tracking tests need Debian's opencv-doc sample video and the model cache (skipped without).
//
// Usage: apps_interrupt_test --dqmotion=PATH [gtest flags]
#include <gtest/gtest.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/cli_files.hpp"
#include "common/scratch_dir.hpp"
#include "dqm/io/landmarks_jsonl.hpp"
#include "dqm/io/pose_csv.hpp"
#include "dqm/vision/models.hpp"
#include "reliability/synthetic.hpp"

extern char** environ;

using namespace dqm;
namespace fs = std::filesystem;

namespace {

std::string g_dqmotion;
const fs::path kVtest = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";

fs::path workDir() {
  return dqm::testing::scratchDir("apps_interrupt");
}

using dqm::testing::slurp;
bool haveModels() { return dqm::testing::haveTrackerModels(); }

/// A dqmotion child with stdout / stderr in files.
struct Child {
  pid_t pid = -1;
  fs::path out, err;
};

Child spawn(const std::vector<std::string>& args, const std::string& tag) {
  Child c;
  c.out = workDir() / (tag + ".stdout");
  c.err = workDir() / (tag + ".stderr");
  std::vector<std::string> argv = {g_dqmotion};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargs;
  for (auto& a : argv) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, c.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, c.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  const int rc = posix_spawn(&c.pid, g_dqmotion.c_str(), &fa, nullptr, cargs.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) c.pid = -1;
  return c;
}

/// Exit status of the child (128 + signal when a signal ended it).
int wait(const Child& c) {
  int status = 0;
  while (waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// Complete lines (ending in '\n') of `target`, or of a file under target's folder's parent whose
/// name holds target's name: a writer may fill a temporary beside it (renamed at the end), and
/// `run` builds its results in a hidden folder beside the final one (moved into place at the end).
std::size_t completeLines(const fs::path& target) {
  std::size_t best = 0;
  std::error_code ec;
  const fs::path root = target.parent_path().parent_path();
  for (auto it = fs::recursive_directory_iterator(root, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (!it->is_regular_file(ec) ||
        it->path().filename().string().find(target.filename().string()) == std::string::npos)
      continue;
    const std::string s = slurp(it->path());
    best =
        std::max<std::size_t>(best, static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')));
  }
  return best;
}

/// Polls until `target` has at least n complete lines or the child ended. False if the child
/// ended first or the safety deadline (10 min) passed.
bool waitForLines(const Child& c, const fs::path& target, std::size_t n) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(10);
  while (std::chrono::steady_clock::now() < deadline) {
    if (completeLines(target) >= n) return true;
    int status = 0;
    if (waitpid(c.pid, &status, WNOHANG) == c.pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

/// Every line of a landmark file read by the project's reader; the number of frames.
std::size_t readAllFrames(const fs::path& p) {
  io::LandmarkJsonlReader r(p.string());
  std::size_t n = 0;
  while (r.next()) ++n;
  return n;
}

/// Frames decoded from a video (-1 when it does not open).
long videoFrames(const fs::path& p) {
  cv::VideoCapture cap(p.string());
  if (!cap.isOpened()) return -1;
  long n = 0;
  for (cv::Mat m; cap.read(m) && !m.empty();) ++n;
  return n;
}

const char* name(int sig) {
  return sig == SIGINT ? "SIGINT" : "SIGTERM";
}

class Interrupt : public ::testing::TestWithParam<int> {};

TEST_P(Interrupt, TrackKeepsCompleteLandmarksAndAPlayableOverlay) {
  if (!fs::exists(kVtest)) GTEST_SKIP() << "opencv-doc sample video missing";
  if (!haveModels()) GTEST_SKIP() << "no model cache (scripts/fetch-models)";
  const int sig = GetParam();
  const fs::path dir = workDir() / (std::string("track-") + name(sig)) / "out";  // completeLines
  fs::create_directories(dir);
  const fs::path jsonl = dir / "out.jsonl", mp4 = dir / "out.mp4";
  const Child c = spawn({"track", kVtest.string(), "-o", jsonl.string(), "--overlay", mp4.string(),
                         "--complexity", "0", "--no-hands"},
                        std::string("track-") + name(sig));
  ASSERT_GT(c.pid, 0);
  ASSERT_TRUE(waitForLines(c, jsonl, 3)) << slurp(c.err);
  kill(c.pid, sig);
  const int rc = wait(c);
  const std::string err = slurp(c.err);
  EXPECT_EQ(rc, 128 + sig) << err;
  const std::size_t frames = readAllFrames(jsonl);  // throws (fails the test) on a broken line
  EXPECT_GE(frames, 3u);
  EXPECT_LT(frames, 795u);  // vtest.avi has 795: it was interrupted
  EXPECT_NE(err.find(std::string("interrupted (") + name(sig) + "): kept " +
                     std::to_string(frames) + " frames in " + jsonl.string()),
            std::string::npos)
      << err;
  EXPECT_EQ(videoFrames(mp4), static_cast<long>(frames))
      << "the overlay MP4 must open with every frame";
}

TEST_P(Interrupt, RunKeepsTheTrackedFramesAndSaysSo) {
  if (!fs::exists(kVtest)) GTEST_SKIP() << "opencv-doc sample video missing";
  if (!haveModels()) GTEST_SKIP() << "no model cache (scripts/fetch-models)";
  const int sig = GetParam();
  const fs::path dir = workDir() / (std::string("run-") + name(sig));
  const fs::path jsonl = dir / "vtest" / "landmarks.jsonl", mp4 = dir / "vtest" / "overlay.mp4";
  const Child c = spawn({"run", kVtest.string(), "-o", dir.string(), "--no-pictures"},
                        std::string("run-") + name(sig));
  ASSERT_GT(c.pid, 0);
  ASSERT_TRUE(waitForLines(c, jsonl, 3)) << slurp(c.err) << slurp(c.out);
  kill(c.pid, sig);  // to `run` only: it tells its `track`
  const int rc = wait(c);
  const std::string err = slurp(c.err), out = slurp(c.out);
  EXPECT_EQ(rc, 128 + sig) << err << out;
  const std::size_t frames = readAllFrames(jsonl);
  EXPECT_GE(frames, 3u);
  EXPECT_LT(frames, 795u);
  EXPECT_NE(err.find(std::string("dqmotion run: interrupted (") + name(sig) +
                     "): 0 of 1 input(s) done, kept " + std::to_string(frames) + " frames in " +
                     jsonl.string()),
            std::string::npos)
      << err;
  EXPECT_NE(out.find("interrupted while tracking"), std::string::npos) << out;
  EXPECT_EQ(videoFrames(mp4), static_cast<long>(frames));
}

TEST_P(Interrupt, CaptureOfALiveStreamWritesWholeCsvs) {
  // The recording comes through a named pipe, as from a live relay: `capture` has read 300 frames
  // and waits for more when the signal comes; the pipe then closes (what a dying relay does).
  const int sig = GetParam();
  const fs::path dir = workDir() / (std::string("capture-") + name(sig));
  fs::create_directories(dir);
  const fs::path src = dir / "frames.jsonl", fifo = dir / "live.jsonl", csv = dir / "hand.csv";
  const std::size_t kFrames = 300;
  {
    io::LandmarkJsonlWriter w(src.string());
    for (std::size_t k = 0; k < kFrames; ++k)
      w.write(test::syntheticFrame(static_cast<std::int64_t>(k)));
    w.flush();
  }
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const Child c = spawn({"capture", fifo.string(), "-o", csv.string(), "--mode", "hand-spatial"},
                        std::string("capture-") + name(sig));
  ASSERT_GT(c.pid, 0);
  const int fd = open(fifo.c_str(), O_WRONLY);  // returns once capture has opened the pipe
  ASSERT_GE(fd, 0);
  const std::string data = slurp(src);
  for (std::size_t off = 0; off < data.size();) {
    const ssize_t k = write(fd, data.data() + off, data.size() - off);
    ASSERT_GT(k, 0);
    off += static_cast<std::size_t>(k);
  }
  kill(c.pid, sig);
  close(fd);
  const int rc = wait(c);
  const std::string err = slurp(c.err);
  EXPECT_EQ(rc, 128 + sig) << err;
  // "kept K frames (of N read) in CSV": it stops after the frame it is on, so N <= what was sent
  // Parsed by hand: GCC 12's <regex> warns (-Wmaybe-uninitialized) under the asan preset.
  const std::string lead = std::string("dqmotion capture: interrupted (") + name(sig) + "): kept ";
  const auto at = err.find(lead);
  ASSERT_NE(at, std::string::npos) << err;
  char* end = nullptr;
  const std::size_t kept = std::strtoul(err.c_str() + at + lead.size(), &end, 10);
  ASSERT_EQ(std::string(end).rfind(" frames (of ", 0), 0u) << err;
  const std::size_t read = std::strtoul(end + 12, &end, 10);
  ASSERT_EQ(std::string(end).rfind(" read) in ", 0), 0u) << err;
  const std::string rest = end + 10;
  EXPECT_GT(kept, 0u);
  EXPECT_LE(kept, read);
  EXPECT_LE(read, kFrames);
  EXPECT_EQ(rest.substr(0, rest.find('\n')), csv.string());
  const auto table = io::readPoseCsv(csv);  // throws on a cut file
  EXPECT_EQ(table.rows.size(), kept);  // the right hand's pose in every recorded frame
}

INSTANTIATE_TEST_SUITE_P(Signals, Interrupt, ::testing::Values(SIGTERM, SIGINT),
                         [](const ::testing::TestParamInfo<int>& i) {
                           return std::string(name(i.param));
                         });

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.starts_with("--dqmotion=")) g_dqmotion = a.substr(11);
  }
  if (g_dqmotion.empty()) {
    std::fprintf(stderr, "usage: apps_interrupt_test --dqmotion=PATH_TO_DQMOTION\n");
    return 2;
  }
  return RUN_ALL_TESTS();
}
