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

#include <unistd.h>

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

}  // namespace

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
  args[at] = joined ? "--output=" + file_.string() : file_.string();
  return true;
}

int StdoutOutput::run(const std::function<int()>& command) {
  // the command's own standard output (its report) goes to stderr meanwhile
  std::cout.flush();
  std::fflush(stdout);
  const int saved = ::dup(STDOUT_FILENO);
  if (saved < 0 || ::dup2(STDERR_FILENO, STDOUT_FILENO) < 0) {
    std::cerr << "dqmotion " << command_ << ": cannot redirect standard output for -o -\n";
    return kRuntime;
  }
  int rc = kRuntime;
  try {
    rc = command();
  } catch (...) {
    std::cout.flush();
    std::fflush(stdout);
    ::dup2(saved, STDOUT_FILENO);
    ::close(saved);
    throw;
  }
  std::cout.flush();
  std::fflush(stdout);
  ::dup2(saved, STDOUT_FILENO);
  ::close(saved);
  if (rc != kOk) return rc;
  std::vector<fs::path> written;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir_, ec))
    if (e.path().filename().string().rfind('.', 0) != 0) written.push_back(e.path());
  if (written.size() != 1) {
    std::cerr << "dqmotion " << command_ << ": -o - needs one output file, this wrote "
              << written.size()
              << " (one per track or part): choose one part with --parts, or give -o a file name\n";
    return kUsage;
  }
  std::ifstream in(written.front(), std::ios::binary);
  char buf[1 << 16];
  while (in) {
    in.read(buf, sizeof buf);
    const std::streamsize n = in.gcount();
    if (n > 0 &&
        std::fwrite(buf, 1, static_cast<std::size_t>(n), stdout) != static_cast<std::size_t>(n)) {
      std::cerr << "dqmotion " << command_
                << ": cannot write standard output: " << std::strerror(errno) << "\n";
      return kRuntime;
    }
  }
  if (std::fflush(stdout) != 0) {
    std::cerr << "dqmotion " << command_
              << ": cannot write standard output: " << std::strerror(errno) << "\n";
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
