// The CLI's progress lines (apps/dqmotion/command.hpp Progress) in a captured stderr: a line about
// every second when stderr is not a terminal, so how many appear depends on the machine's speed.
// Tests that count stderr's lines count the others.
//   "track: 120/795 frames (15%), 14.2 fps, ETA 47 s"   "track: 8 frames, 17.0 fps"
//   "calibrate: 4/4 frames (100%), 1.3 s"
#pragma once

#include <cctype>
#include <cstddef>
#include <string>
#include <string_view>

namespace dqm::test {

inline bool isProgressLine(std::string_view line) {
  const std::size_t colon = line.find(": ");
  if (colon == std::string_view::npos || colon == 0) return false;
  for (std::size_t i = 0; i < colon; ++i)
    if (!std::islower(static_cast<unsigned char>(line[i]))) return false;  // a command's name
  const std::string_view rest = line.substr(colon + 2);
  if (rest.empty() || !std::isdigit(static_cast<unsigned char>(rest[0]))) return false;
  return rest.find("%)") != std::string_view::npos || rest.find(" fps") != std::string_view::npos ||
         rest.find("/s") != std::string_view::npos;
}

/// Lines of `text` that are not progress lines (a last line without '\n' counts too).
inline std::size_t nonProgressLines(std::string_view text) {
  std::size_t n = 0;
  for (std::size_t at = 0; at < text.size();) {
    std::size_t end = text.find('\n', at);
    if (end == std::string_view::npos) end = text.size();
    if (!isProgressLine(text.substr(at, end - at))) ++n;
    at = end + 1;
  }
  return n;
}

}  // namespace dqm::test
