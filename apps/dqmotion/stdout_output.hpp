// dqmotion CLI: `-o -`, the result on standard output (issue 16 item 4). For the commands whose
// result is one stream file - track (landmark JSON Lines), capture and design (CSV), export (CSV,
// or with --output-format another of its text formats: trc, mot, sto, txt, json, bvh) - `-o -`
// (also `--output -`, `--output=-`) is rewritten before parsing to a file in a fresh temporary
// folder; the command runs with its own standard output kept aside (its report: said on stderr
// at info level once it ends, the file named <stdout>), and
// when it succeeds the file is copied to standard output and the folder removed. A command that
// wrote several files (one CSV per part) fails: -o - needs one.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace dqm::cli {

/// "<stdout>" when `path` is the temporary file `-o -` writes first, else `otherwise` (the
/// one-argument form: the path as given): how the commands' messages name their output.
std::string shownOutput(const std::filesystem::path& path, const std::string& otherwise);
std::string shownOutput(const std::filesystem::path& path);

class StdoutOutput {
 public:
  /// Rewrites `args` (argv without argv[0]) when it holds `-o -` for a stream command; returns
  /// false (args unchanged) otherwise. Throws std::invalid_argument for an --output-format the
  /// command cannot stream.
  bool prepare(std::vector<std::string>& args, const std::vector<std::string>& commands);
  /// Runs `command` as described above and returns its exit code (kUsage when it wrote several
  /// files, kRuntime when standard output cannot be written).
  int run(const std::function<int()>& command);
  ~StdoutOutput();

 private:
  std::string command_;
  std::filesystem::path dir_, file_;
};

}  // namespace dqm::cli
