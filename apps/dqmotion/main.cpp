// dqmotion: the command-line tool (a thin shell over the libraries).
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <map>

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include "completion.hpp"
#include "stdout_output.hpp"

#include "command.hpp"
#include "dqm/geometry/types.hpp"
#include "dqm/io/error.hpp"

namespace dqm::cli {

std::vector<Command>& registry() {
  static std::vector<Command> r;
  return r;
}

namespace {
bool g_missingInput = false;
}  // namespace

void noteMissingInput() { g_missingInput = true; }
bool missingInputNoted() { return g_missingInput; }

bool stderrIsTerminal() { return isatty(STDERR_FILENO) != 0; }

namespace {
double nowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

void setupLogging(bool quiet, bool verbose) {
  auto logger = spdlog::get("dqmotion");
  if (!logger) logger = spdlog::stderr_logger_mt("dqmotion");
  logger->set_pattern("%v");
  logger->set_level(quiet ? spdlog::level::warn : verbose ? spdlog::level::debug : spdlog::level::info);
  logger->flush_on(spdlog::level::debug);
  spdlog::set_default_logger(logger);
}

Progress::Progress(std::string label, long total, std::string unit)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      active_(stderrIsTerminal() && total > 0 && spdlog::should_log(spdlog::level::info)),
      lines_(!stderrIsTerminal() && spdlog::should_log(spdlog::level::info)) {
  if (const char* v = std::getenv("DQM_PROGRESS_INTERVAL"); v && *v) {
    char* end = nullptr;
    const double x = std::strtod(v, &end);
    if (end && *end == '\0' && x >= 0) interval_ = x;
  }
  start_ = last_line_ = nowSeconds();
}

Progress::~Progress() { finish(); }

std::string Progress::line(long done, double seconds) const {
  // the rate and ETA of what was done so far: fps = done / elapsed, ETA = (total - done) / rate
  const double rate = seconds > 0 ? static_cast<double>(done) / seconds : 0;
  char buf[200];
  if (total_ > 0) {
    const long pct = done * 100 / total_;
    if (rate > 0 && done < total_)
      std::snprintf(buf, sizeof buf, "%s: %ld/%ld %s (%ld%%), %.1f %s/s, ETA %.0f s", label_.c_str(), done, total_,
                    unit_.c_str(), pct, rate, unit_ == "frames" ? "frame" : unit_.c_str(),
                    static_cast<double>(total_ - done) / rate);
    else
      std::snprintf(buf, sizeof buf, "%s: %ld/%ld %s (%ld%%), %.1f s", label_.c_str(), done, total_, unit_.c_str(),
                    pct, seconds);
  } else {
    std::snprintf(buf, sizeof buf, "%s: %ld %s, %.1f %s/s", label_.c_str(), done, unit_.c_str(), rate,
                  unit_ == "frames" ? "frame" : unit_.c_str());
  }
  std::string out = buf;
  if (unit_ == "frames") {  // "frame/s" reads as fps
    const std::size_t at = out.find(" frame/s");
    if (at != std::string::npos) out.replace(at, 8, " fps");
  }
  return out;
}

void Progress::update(long done) {
  done_ = done;
  if (lines_ && !finished_) {
    const double now = nowSeconds();
    if (now - last_line_ >= interval_) {
      last_line_ = now;
      printed_ = true;
      spdlog::info(line(done, now - start_));
    }
    return;
  }
  if (!active_ || finished_) return;
  const int width = 30;
  const long filled = total_ > 0 ? std::min<long>(width, done * width / total_) : 0;
  if (filled == last_drawn_ && done != total_) return;
  last_drawn_ = filled;
  std::fprintf(stderr, "\r%s [%s%s] %ld/%ld", label_.c_str(), std::string(filled, '#').c_str(),
               std::string(width - filled, '.').c_str(), done, total_);
  std::fflush(stderr);
}

void Progress::finish() {
  if (active_ && !finished_) std::fprintf(stderr, "\n");
  if (lines_ && printed_ && !finished_) spdlog::info(line(done_, nowSeconds() - start_) + ", done");
  finished_ = true;
}

}  // namespace dqm::cli

int main(int argc, char** argv) {
  using namespace dqm::cli;
  setupLogging(false, false);  // the messages before and while parsing; the flags' level after
  CLI::App app{
      "dqmotion: webcam motion capture and rational motion design with dual quaternions.\n"
      "Run 'dqmotion COMMAND --help' for a command's options and an example."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "dqmotion " DQM_VERSION);
  bool quiet = false, verbose = false;
  auto* q = app.add_flag("-q,--quiet", quiet, "Only warnings and errors on stderr: no progress, no notes");
  app.add_flag("-v,--verbose", verbose, "Also debug messages on stderr (what each step runs)")->excludes(q);
  app.fallthrough();  // the two also after the command: dqmotion run ... --quiet
  std::string outputFormat;
  app.add_option("--output-format", outputFormat,
                 "With -o - (standard output): the format written (track: jsonl; capture, design: csv; "
                 "export: csv, trc, mot, sto, txt, json or bvh; default the first)");

  auto& cmds = registry();
  std::sort(cmds.begin(), cmds.end(),
            [](const Command& a, const Command& b) { return a.order < b.order; });
  std::map<CLI::App*, Handler> handlers;
  for (auto& c : cmds) {
    CLI::App* sub = app.add_subcommand(c.name, c.description);
    handlers[sub] = c.setup(*sub);
  }
  addCompletionFlag(app, "dqmotion");
  // -o - : the result on standard output (stdout_output.hpp)
  std::vector<std::string> args(argv + 1, argv + argc);
  std::vector<std::string> names;
  for (const auto& c : cmds) names.push_back(c.name);
  StdoutOutput toStdout;
  bool streaming = false;
  try {
    streaming = toStdout.prepare(args, names);
  } catch (const std::exception& e) {
    spdlog::error(text("dqmotion: ", e.what()));
    return kUsage;
  }
  std::vector<char*> av = {argv[0]};
  for (auto& x : args) av.push_back(x.data());
  try {
    app.parse(static_cast<int>(av.size()), av.data());
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    // a missing or unreadable input is bad input (exit 2) in every subcommand, whether the
    // option check (existingInput) or the command's reading finds it
    return rc == 0 ? kOk : missingInputNoted() ? kBadInput : kUsage;
  }
  setupLogging(quiet, verbose);
  for (auto& [sub, handler] : handlers) {
    if (!sub->parsed()) continue;
    try {
      return streaming ? toStdout.run(handler) : handler();
    } catch (const dqm::io::ParseError& e) {
      spdlog::error(text("dqmotion ", sub->get_name(), ": ", e.what()));
      return kBadInput;
    } catch (const dqm::DegeneratePose& e) {
      spdlog::error(text("dqmotion ", sub->get_name(), ": bad input: ", e.what()));
      return kBadInput;
    } catch (const std::invalid_argument& e) {
      spdlog::error(text("dqmotion ", sub->get_name(), ": bad input: ", e.what()));
      return kBadInput;
    } catch (const std::exception& e) {
      spdlog::error(text("dqmotion ", sub->get_name(), ": error: ", e.what()));
      return kRuntime;
    }
  }
  return kUsage;
}
