// needs: io geometry
// Crash safety (design §6): a recording process is killed with SIGKILL mid-recording; replaying its
// journal must recover everything but at most the last second, every recovered record must be
// exactly what was recorded, and a torn final record must be detected and dropped.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>

#include "dqm/io/journal.hpp"
#include "reliability/synthetic.hpp"

extern char** environ;

namespace fs = std::filesystem;
using namespace dqm;
using Clock = std::chrono::steady_clock;

namespace {

fs::path tempPath(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("dqm_crash_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

/// What the child reported before it was killed: frame k appended (returned) at appended[k]
/// (paced: every frame; burst: every 25th, others absent), and the moment of the kill.
struct KillReport {
  std::map<std::int64_t, Clock::time_point> appended;
  std::int64_t lastReported = -1;
  Clock::time_point killed;
};

/// Starts the child, reads its reports until it says it appended frame `killAt` (however long
/// that takes on this machine), then kills it with SIGKILL.
KillReport recordAndKill(const fs::path& journal, const char* mode, std::int64_t killAt) {
  int out[2];
  if (::pipe(out) != 0) throw std::runtime_error("pipe");
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, out[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&fa, out[0]);
  const std::string path = journal.string();
  std::string exe = DQM_JOURNAL_CHILD;
  std::string m = mode;
  char* argv[] = {exe.data(), const_cast<char*>(path.c_str()), m.data(), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(out[1]);
  if (rc != 0) throw std::runtime_error("posix_spawn " + exe + ": " + std::strerror(rc));
  FILE* in = ::fdopen(out[0], "r");
  KillReport rep;
  char line[128];
  bool started = false;
  while (std::fgets(line, sizeof line, in)) {
    if (!started) {
      started = std::strncmp(line, "recording", 9) == 0;
      continue;
    }
    long long k = 0, ns = 0;
    if (std::sscanf(line, "%lld %lld", &k, &ns) != 2) continue;
    rep.appended[k] = Clock::time_point(std::chrono::nanoseconds(ns));
    rep.lastReported = k;
    if (k >= killAt) break;
  }
  rep.killed = Clock::now();
  ::kill(pid, SIGKILL);
  std::fclose(in);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "child exited on its own";
  if (rep.lastReported < killAt) throw std::runtime_error("the child stopped before frame " + std::to_string(killAt));
  return rep;
}

bool sameFrame(const capture::LandmarkFrame& a, const capture::LandmarkFrame& b) {
  auto eq = [](const auto& x, const auto& y) {
    if (x.has_value() != y.has_value()) return false;
    return !x || std::memcmp(x->data(), y->data(), sizeof(*x)) == 0;  // bit-exact
  };
  return a.t == b.t && a.frame == b.frame && a.width == b.width && a.height == b.height && eq(a.pose, b.pose) &&
         eq(a.left_hand, b.left_hand) && eq(a.right_hand, b.right_hand);
}

std::string describeDifference(const capture::LandmarkFrame& a, const capture::LandmarkFrame& b) {
  char buf[256];
  if (a.t != b.t || a.frame != b.frame) {
    std::snprintf(buf, sizeof buf, "t %.17g vs %.17g, frame %lld vs %lld", a.t, b.t, static_cast<long long>(a.frame),
                  static_cast<long long>(b.frame));
    return buf;
  }
  if (a.pose && b.pose)
    for (std::size_t i = 0; i < a.pose->size(); ++i) {
      const auto &p = (*a.pose)[i], &q = (*b.pose)[i];
      if (p.x != q.x || p.y != q.y || p.z != q.z || p.visibility != q.visibility) {
        std::snprintf(buf, sizeof buf, "pose[%zu] (%.17g %.17g %.17g) vs (%.17g %.17g %.17g)", i, p.x, p.y, p.z, q.x,
                      q.y, q.z);
        return buf;
      }
    }
  if (a.right_hand && b.right_hand)
    for (std::size_t i = 0; i < a.right_hand->size(); ++i) {
      const auto &p = (*a.right_hand)[i], &q = (*b.right_hand)[i];
      if (p.x != q.x || p.y != q.y || p.z != q.z) {
        std::snprintf(buf, sizeof buf, "right_hand[%zu] (%.17g %.17g %.17g) vs (%.17g %.17g %.17g)", i, p.x, p.y, p.z,
                      q.x, q.y, q.z);
        return buf;
      }
    }
  return "parts present differ";
}

/// The recovered frames are exactly frames 0..n-1 of the synthetic sequence; the poses (one per
/// frame, appended after it) are frames 0..m-1 with n - slack <= m <= n.
std::size_t checkRecoveredPrefix(const io::JournalReplay& rep, std::size_t slack = 1) {
  const auto frames = rep.frames();
  const auto poses = rep.poses(0);
  const test::SyntheticOptions syn;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const auto want = test::syntheticFrame(static_cast<std::int64_t>(k), syn);
    EXPECT_TRUE(sameFrame(frames[k], want)) << "frame " << k << ": " << describeDifference(frames[k], want);
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_LE(poses.size(), frames.size());
  EXPECT_GE(poses.size() + slack, frames.size());
  for (std::size_t k = 0; k < poses.size(); ++k) EXPECT_EQ(poses[k].frame, static_cast<std::int64_t>(k));
  return frames.size();
}

}  // namespace

TEST(CrashSafety, SigkillMidRecordingLosesAtMostTheLastSecond) {
  double worst = 0;
  // Killed once frame 36, 66 or 102 was appended (about 0.6, 1.1 and 1.7 s at 60 fps).
  for (std::int64_t killAt : {36, 66, 102}) {
    const fs::path journal = tempPath("paced_" + std::to_string(killAt) + ".dqj");
    const KillReport kill = recordAndKill(journal, "paced", killAt);
    const io::JournalReplay rep = io::replayJournal(journal);
    EXPECT_NE(rep.tail, io::JournalTail::kClosed);  // it was killed, it never closed
    EXPECT_NE(rep.tail, io::JournalTail::kCorrupt) << rep.problem;
    const std::size_t n = checkRecoveredPrefix(rep);
    ASSERT_GT(n, 0u) << "nothing was recovered";
    ASSERT_EQ(rep.meta.fps, 60.0);
    // Frames 0..n-1 were recovered. The first one lost (frame n, when the child reported it) was
    // appended within the last second before the kill, by the child's own clock: every frame
    // appended earlier survived. Judged by when frames really were appended, so a child slowed
    // by a loaded machine is judged by what it did, not by its schedule.
    double loss = 0;
    const auto first = kill.appended.find(static_cast<std::int64_t>(n));
    if (first != kill.appended.end()) loss = std::chrono::duration<double>(kill.killed - first->second).count();
    std::cout << "[ crash    ] killed after frame " << kill.lastReported << ": " << n
              << " frames recovered (tail " << io::toString(rep.tail) << "), lost frames appended in the last "
              << 1000.0 * loss << " ms\n";
    EXPECT_LE(loss, 1.0) << "a frame appended more than a second before the kill was lost";
    worst = std::max(worst, loss);

    // A torn final record (the writer died inside a write): append one more frame, cut it in half.
    const auto before = fs::file_size(journal);
    {
      auto w = io::JournalWriter::resume(journal);
      w.append(test::syntheticFrame(static_cast<std::int64_t>(n)));
      w.flush();
      const auto after = fs::file_size(journal);
      ASSERT_GT(after, before);
      fs::copy_file(journal, tempPath("torn.dqj"), fs::copy_options::overwrite_existing);
      fs::resize_file(tempPath("torn.dqj"), before + (after - before) / 2);
    }
    const io::JournalReplay torn = io::replayJournal(tempPath("torn.dqj"));
    EXPECT_EQ(torn.tail, io::JournalTail::kTorn);
    EXPECT_GT(torn.dropped_bytes, 0u);
    EXPECT_EQ(torn.frames().size(), n) << "the torn record must be dropped, not misread";
    checkRecoveredPrefix(torn, 1);
    // And the restart continues from the good prefix.
    {
      auto w = io::JournalWriter::resume(tempPath("torn.dqj"));
      w.append(test::syntheticFrame(static_cast<std::int64_t>(n)));
      w.close();
    }
    const io::JournalReplay resumed = io::replayJournal(tempPath("torn.dqj"));
    EXPECT_EQ(resumed.tail, io::JournalTail::kClosed);
    EXPECT_EQ(checkRecoveredPrefix(resumed, 2), n + 1);
  }
  ::testing::Test::RecordProperty("worst_loss_ms", std::to_string(static_cast<int>(1000 * worst)));
  fs::remove_all(tempPath("").parent_path());
}

TEST(CrashSafety, SigkillDuringBurstWritesNeverYieldsAMisreadRecord) {
  // Unpaced, each record written at once: the kill lands at an arbitrary point of the stream.
  for (std::int64_t killAt : {50, 400}) {
    const fs::path journal = tempPath("burst_" + std::to_string(killAt) + ".dqj");
    const KillReport kill = recordAndKill(journal, "burst", killAt);
    const io::JournalReplay rep = io::replayJournal(journal);
    EXPECT_NE(rep.tail, io::JournalTail::kClosed);
    EXPECT_NE(rep.tail, io::JournalTail::kCorrupt) << rep.problem;
    EXPECT_EQ(rep.valid_bytes + rep.dropped_bytes, fs::file_size(journal));
    const std::size_t n = checkRecoveredPrefix(rep);
    std::cout << "[ crash    ] burst killed after frame " << kill.lastReported << ": " << n << " frames, tail "
              << io::toString(rep.tail) << ", " << rep.dropped_bytes << " bytes dropped\n";
    // flush_interval 0: every frame the child reported was written before it said so.
    EXPECT_GE(n, static_cast<std::size_t>(kill.lastReported + 1));
  }
  fs::remove_all(tempPath("").parent_path());
}
