// dqmotion CLI: subcommand registry, exit codes and terminal helpers.
// Each cmd_*.cpp defines one subcommand and registers it with a static Registrar:
//
//   static dqm::cli::Registrar reg("design", 30, [](CLI::App& app) { ...; return handler; });
//
// The setup function adds its options to `app` (a subcommand) and returns the function to run.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdio>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace dqm::cli {

/// Exit codes (every subcommand; the table in README.md "Exit codes", checked by
/// tests/apps/exit_codes.cmake): 0 ok, 1 usage (an unknown or bad option, a bad option value, a
/// missing argument, an output that would overwrite an input), 2 bad input (a missing, unreadable
/// or malformed input file, data the command cannot use), 3 runtime failure, 130 / 143
/// interrupted by SIGINT / SIGTERM (interrupt.hpp).
enum Exit : int { kOk = 0, kUsage = 1, kBadInput = 2, kRuntime = 3 };

/// Called by an input-file check (paths.hpp existingInput) that refuses its file while the
/// command line is parsed: the parse error that follows is bad input (exit 2), not usage.
void noteMissingInput();
/// True once noteMissingInput was called.
bool missingInputNoted();

using Handler = std::function<int()>;
using Setup = std::function<Handler(CLI::App&)>;

struct Command {
  std::string name;
  std::string description;
  int order = 0;  ///< position in --help
  Setup setup;
};

std::vector<Command>& registry();

struct Registrar {
  Registrar(std::string name, std::string description, int order, Setup setup) {
    registry().push_back({std::move(name), std::move(description), order, std::move(setup)});
  }
};

/// True when stderr is a terminal (progress bars are drawn only then).
bool stderrIsTerminal();

/// Progress on stderr (issue 16 item 4). On a terminal a bar redrawn in place; otherwise (a log
/// file, a pipe, a batch scheduler) a line about every second, "track: 120/795 frames (15%),
/// 14.2 fps, ETA 47 s", through spdlog at info level, and a last line when done if any was
/// printed. --quiet turns both off. $DQM_PROGRESS_INTERVAL (seconds, default 1; 0 = a line at
/// every update) sets the lines' spacing.
class Progress {
 public:
  Progress(std::string label, long total, std::string unit = "steps");
  ~Progress();
  void update(long done);
  void finish();

 private:
  std::string line(long done, double seconds) const;
  std::string label_, unit_;
  long total_;
  bool active_;  ///< the terminal bar
  bool lines_;   ///< the lines (not a terminal)
  bool finished_ = false;
  long last_drawn_ = -1, done_ = 0;
  double interval_ = 1.0, start_ = 0, last_line_ = 0;
  bool printed_ = false;
};

/// The CLI's diagnostics (spdlog's default logger, stderr, "%v"): --quiet = warnings and errors
/// only, --verbose = debug messages too. Every diagnostic of the CLI goes through it: notes and
/// summaries spdlog::info, warnings spdlog::warn, detail spdlog::debug, the message before a
/// non-zero exit spdlog::error (always shown). main() sets it up at info before parsing and again
/// with the flags after.
void setupLogging(bool quiet, bool verbose);

/// The text `x...` would print on an ostream (the same number formatting as std::cerr <<), for a
/// diagnostic passed to spdlog whole.
template <class... T>
std::string text(const T&... x) {
  std::ostringstream s;
  (s << ... << x);
  return s.str();
}

}  // namespace dqm::cli
