#include "stdout_output.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <stdexcept>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include "command.hpp"

namespace fs = std::filesystem;

namespace dqm::cli {
namespace {

/// The formats each stream command can write to standard output, the default first.
const std::map<std::string, std::vector<std::string>>& streamFormats() {
  static const std::map<std::string, std::vector<std::string>> m = {
      {"track", {"jsonl"}},
      {"capture", {"csv"}},
      {"design", {"csv"}},
      {"export", {"csv", "trc", "mot", "sto", "txt", "json", "bvh"}},
  };
  return m;
}

/// The temporary file `-o -` writes first (empty when there is none), for shownOutput.
fs::path& stdoutFile() {
  static fs::path f;
  return f;
}

/// Every diagnostic names the result "<stdout>": the command's report (what it printed on its
/// standard output, captured in `report`) goes to stderr at info level with the temporary file's
/// name replaced.
void logReport(const fs::path& report, const std::string& tmp) {
  std::ifstream in(report, std::ios::binary);
  for (std::string line; std::getline(in, line);) {
    for (std::size_t at = line.find(tmp); !tmp.empty() && at != std::string::npos;
         at = line.find(tmp, at + 8))
      line.replace(at, tmp.size(), "<stdout>");
    spdlog::info(line);
  }
}

}  // namespace

std::string shownOutput(const std::filesystem::path& path, const std::string& otherwise) {
  return !stdoutFile().empty() && path == stdoutFile() ? "<stdout>" : otherwise;
}

std::string shownOutput(const std::filesystem::path& path) { return shownOutput(path, path.string()); }

bool StdoutOutput::prepare(std::vector<std::string>& args,
                           const std::vector<std::string>& commands) {
  std::size_t cmd = args.size();
  for (std::size_t i = 0; i < args.size(); ++i)
    if (std::find(commands.begin(), commands.end(), args[i]) != commands.end()) {
      cmd = i;
      break;
    }
  if (cmd == args.size()) return false;
  const auto formats = streamFormats().find(args[cmd]);
  if (formats == streamFormats().end()) return false;
  std::size_t at = args.size();  // the "-" (or "--output=-") to replace
  bool joined = false;
  std::string format = formats->second.front();
  for (std::size_t i = 0; i < args.size(); ++i) {
    if ((args[i] == "-o" || args[i] == "--output") && i + 1 < args.size() && args[i + 1] == "-")
      at = i + 1;
    if (args[i] == "--output=-") {
      at = i;
      joined = true;
    }
    if (args[i] == "--output-format" && i + 1 < args.size()) format = args[i + 1];
    if (args[i].rfind("--output-format=", 0) == 0) format = args[i].substr(16);
  }
  if (at == args.size()) return false;
  const auto& ok = formats->second;
  if (std::find(ok.begin(), ok.end(), format) == ok.end()) {
    std::string list;
    for (const auto& f : ok) list += (list.empty() ? "" : ", ") + f;
    throw std::invalid_argument("--output-format " + format + ": `" + args[cmd] + " -o -` writes " +
                                list);
  }
  const char* tmp = std::getenv("TMPDIR");
  std::string name = (fs::path(tmp && *tmp ? tmp : "/tmp") / "dqmotion-stdout.XXXXXX").string();
  if (::mkdtemp(name.data()) == nullptr)
    throw std::runtime_error("cannot create a temporary folder for -o - in " +
                             fs::path(name).parent_path().string() + ": " + std::strerror(errno));
  command_ = args[cmd];
  dir_ = name;
  file_ = dir_ / ("stdout." + format);
  stdoutFile() = file_;
  args[at] = joined ? "--output=" + file_.string() : file_.string();
  return true;
}

int StdoutOutput::run(const std::function<int()>& command) {
  // the command's own standard output (its report) is kept in a file of the folder meanwhile
  // (a dot file: not a result) and then said on stderr, naming the result <stdout>
  std::cout.flush();
  std::fflush(stdout);
  const fs::path report = dir_ / ".report";
  const int saved = ::dup(STDOUT_FILENO);
  const int fd = ::open(report.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (saved < 0 || fd < 0 || ::dup2(fd, STDOUT_FILENO) < 0) {
    if (fd >= 0) ::close(fd);
    if (saved >= 0) ::close(saved);
    spdlog::error(text("dqmotion ", command_, ": cannot redirect standard output for -o -"));
    return kRuntime;
  }
  ::close(fd);
  auto restore = [&] {
    std::cout.flush();
    std::fflush(stdout);
    ::dup2(saved, STDOUT_FILENO);
    ::close(saved);
    logReport(report, file_.string());
  };
  int rc = kRuntime;
  try {
    rc = command();
  } catch (...) {
    restore();
    throw;
  }
  restore();
  if (rc != kOk) return rc;
  std::vector<fs::path> written;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir_, ec))
    if (e.path().filename().string().rfind('.', 0) != 0) written.push_back(e.path());
  if (written.size() != 1) {
    spdlog::error(text("dqmotion ", command_, ": -o - needs one output file, this wrote ", written.size(),
                       " (one per track or part): choose one part with --parts, or give -o a file name"));
    return kUsage;
  }
  std::ifstream in(written.front(), std::ios::binary);
  char buf[1 << 16];
  while (in) {
    in.read(buf, sizeof buf);
    const std::streamsize n = in.gcount();
    if (n > 0 &&
        std::fwrite(buf, 1, static_cast<std::size_t>(n), stdout) != static_cast<std::size_t>(n)) {
      spdlog::error(text("dqmotion ", command_, ": cannot write standard output: ", std::strerror(errno)));
      return kRuntime;
    }
  }
  if (std::fflush(stdout) != 0) {
    spdlog::error(text("dqmotion ", command_, ": cannot write standard output: ", std::strerror(errno)));
    return kRuntime;
  }
  return kOk;
}

StdoutOutput::~StdoutOutput() {
  if (!dir_.empty()) {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
}

}  // namespace dqm::cli
