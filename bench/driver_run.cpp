// `dqmotion run` against the recording's length (issue 19 item 7): for each size a synthetic
// landmark recording of N frames at 60 fps (tests/reliability/synthetic.hpp: a standing person
// whose right hand pauses at a key pose for 6 s and moves for 3 s to the next) is written as JSONL
// and `dqmotion run FILE -o DIR --no-pictures` is timed (capture, key positions, every motion,
// every file). Prints seconds and microseconds per frame; the growth should be linear (the last
// column, time per frame, roughly flat). Numbers only: nothing is asserted.
//
//   driver_run [--sizes 1000,2000,5000,10000,20000,50000,100000] [--dqmotion PATH] [--keep DIR]
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "dqm/io/landmarks_jsonl.hpp"
#include "reliability/synthetic.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;

int runCommand(std::vector<std::string> args, const fs::path& log) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return 127;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<long> sizes = {1000, 2000, 5000, 10000, 20000, 50000, 100000};
  std::string exe = DQM_CLI;
  fs::path keep;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--sizes" && i + 1 < argc) {
      sizes.clear();
      std::string s = argv[++i];
      for (std::size_t p = 0; p < s.size();) {
        const std::size_t q = s.find(',', p);
        sizes.push_back(std::stol(s.substr(p, q - p)));
        p = q == std::string::npos ? s.size() : q + 1;
      }
    } else if (a == "--dqmotion" && i + 1 < argc) {
      exe = argv[++i];
    } else if (a == "--keep" && i + 1 < argc) {
      keep = argv[++i];
    } else {
      std::fprintf(stderr, "usage: driver_run [--sizes N,N,...] [--dqmotion PATH] [--keep DIR]\n");
      return 1;
    }
  }
  const fs::path root =
      keep.empty() ? fs::temp_directory_path() / ("dqm-driver-run-" + std::to_string(getpid()))
                   : keep;
  fs::create_directories(root);
  std::printf("dqmotion run on synthetic recordings (60 fps, --no-pictures): %s\n", exe.c_str());
  std::printf("%10s %10s %14s %10s\n", "frames", "seconds", "us/frame", "exit");
  int worst = 0;
  for (const long n : sizes) {
    const fs::path in = root / ("rec-" + std::to_string(n) + ".jsonl");
    {
      dqm::io::LandmarkJsonlWriter w(in.string());
      for (long k = 0; k < n; ++k) w.write(dqm::test::syntheticFrame(k));
      w.flush();
    }
    const fs::path out = root / ("run-" + std::to_string(n));
    fs::remove_all(out);
    const auto t0 = std::chrono::steady_clock::now();
    const int rc = runCommand({exe, "run", in.string(), "-o", out.string(), "--no-pictures"},
                              root / ("run-" + std::to_string(n) + ".log"));
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%10ld %10.2f %14.1f %10d\n", n, s, 1e6 * s / static_cast<double>(n), rc);
    std::fflush(stdout);
    if (rc != 0) worst = rc;
    if (keep.empty()) {
      fs::remove(in);
      fs::remove_all(out);
    }
  }
  if (keep.empty()) fs::remove_all(root);
  return worst == 0 ? 0 : 1;
}
