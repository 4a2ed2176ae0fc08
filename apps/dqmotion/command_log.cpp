// Where a command's messages go (command_log.hpp).
#include "command_log.hpp"

#include <iostream>

#include <spdlog/spdlog.h>

namespace dqm::cli {

CommandLog CommandLog::console() {
  CommandLog l;
  l.said = [](const std::string& s) { std::cout << s << "\n"; };
  l.note = [](const std::string& s) { spdlog::info(s); };
  l.warn = [](const std::string& s) { spdlog::warn(s); };
  l.error = [](const std::string& s) { spdlog::error(s); };
  return l;
}

CommandLog CommandLog::into(std::ostream& out) {
  CommandLog l;
  l.said = l.note = l.warn = l.error = [&out](const std::string& s) { out << s << "\n" << std::flush; };
  return l;
}

}  // namespace dqm::cli
