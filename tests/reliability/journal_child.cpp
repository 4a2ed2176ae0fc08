// The crash test's child: records synthetic 60 fps landmark frames (and one pose per frame) to a
// journal until it is killed. Usage: reliability_journal_child <journal> paced|burst [fps]
//   paced  frame k is appended at t0 + k/fps (real time, like a camera), default journal options
//   burst  frames are appended as fast as possible, each written at once (flush_interval 0), so a
//          SIGKILL is likely to land inside a write
// The steady-clock time of frame 0 (ns, CLOCK_MONOTONIC) is stored in the meta as "t0_steady_ns".
// After appending frame k (and its pose) the child reports "k NS" on stdout, NS the steady-clock
// time the append returned (paced: every frame; burst: every 25th), so the parent kills it at a
// chosen frame and knows when each frame really was appended, whatever the machine's speed.
#include <sys/prctl.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "dqm/io/journal.hpp"
#include "reliability/synthetic.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s <journal> paced|burst [fps]\n", argv[0]);
    return 1;
  }
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive the test
  const std::string mode = argv[2];
  dqm::test::SyntheticOptions syn;
  if (argc > 3) syn.fps = std::atof(argv[3]);
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now() + std::chrono::milliseconds(20);

  dqm::io::JournalMeta meta;
  meta.what = "capture";
  meta.mode = "spatial";
  meta.body_part = "right hand";
  meta.streams = {"right hand"};
  meta.source = "synthetic";
  meta.fps = syn.fps;
  meta.width = syn.width;
  meta.height = syn.height;
  meta.extra["t0_steady_ns"] =
      std::to_string(std::chrono::duration_cast<std::chrono::nanoseconds>(t0.time_since_epoch()).count());
  dqm::io::JournalOptions opt;
  opt.overwrite = true;
  if (mode == "burst") opt.flush_interval = std::chrono::milliseconds(0);
  auto journal = dqm::io::JournalWriter::create(argv[1], meta, opt);
  std::fputs("recording\n", stdout);
  std::fflush(stdout);

  const auto limit = std::chrono::seconds(60);  // a safety stop if nobody kills us
  for (std::int64_t k = 0;; ++k) {
    const auto due = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(static_cast<double>(k) / syn.fps));
    if (mode == "paced") std::this_thread::sleep_until(due);
    if (Clock::now() - t0 > limit) break;
    const auto frame = dqm::test::syntheticFrame(k, syn);
    journal.append(frame);
    const auto hp = dqm::test::handPoseAt(frame.t, syn);
    const dqm::Quaternion q = dqm::quatFromAxisAngle(dqm::Vec3(0, 0, 1), hp.angle);
    journal.append(dqm::io::JournalPose{0, frame.t, k,
                                        dqm::dualQuatFromRotationTranslation(q, dqm::Vec3(hp.cx, hp.cy, hp.cz))});
    if (mode == "paced" || k % 25 == 0) {
      const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
      std::printf("%lld %lld\n", static_cast<long long>(k), static_cast<long long>(ns));
      std::fflush(stdout);
    }
  }
  journal.close();
  return 0;
}
