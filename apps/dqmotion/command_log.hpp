// Where a command's messages go when another command calls it in the same process (issue 17
// item 4): on the console as the command itself prints them, or into a log file.
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace dqm::cli {

/// `said`: the lines a command prints on standard output ("wrote OUT (...)"); `note`: what it logs
/// at info level (notes, summaries); `warn`: warnings; `error`: the message before a failure.
struct CommandLog {
  std::function<void(const std::string&)> said, note, warn, error;
  /// The command's own: standard output, and spdlog at info, warn and error.
  static CommandLog console();
  /// Everything into one stream (a log file), one line each, in order.
  static CommandLog into(std::ostream& out);
};

}  // namespace dqm::cli
