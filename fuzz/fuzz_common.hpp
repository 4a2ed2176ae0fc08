// libFuzzer harness helpers. Every reader takes a path, so each input is written to a per-process
// scratch file first. A reader may reject an input only with dqm::io::ParseError (design §6: "bad
// input -> one clear error naming file/line/field"); any other exception escapes the harness and
// libFuzzer reports it as a crash, as it does for sanitizer reports and leaks.
#pragma once

#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace dqm::fuzz {

/// Where scratch files go: /dev/shm (memory) when there is one, else the temp directory.
inline std::filesystem::path baseDir() {
  std::error_code ec;
  if (std::filesystem::is_directory("/dev/shm", ec)) return "/dev/shm";
  return std::filesystem::temp_directory_path();
}

/// A scratch directory for this fuzzing process (removed at exit).
inline const std::filesystem::path& scratchDir() {
  static const std::filesystem::path dir = [] {
    auto d = baseDir() / ("dqm_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(baseDir() / ("dqm_fuzz_" + std::to_string(::getpid())), ec);
    });
    return d;
  }();
  return dir;
}

/// Writes the input to scratchDir()/name and returns the path.
inline std::filesystem::path writeInput(const std::uint8_t* data, std::size_t size, const std::string& name) {
  const auto p = scratchDir() / name;
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  f.close();
  if (!f) std::abort();
  return p;
}

/// A reader's output must never hold NaN or inf (design §4.9, §7): trap if it does.
inline void requireFinite(double v) {
  if (!std::isfinite(v)) {
    std::fputs("reader produced a non-finite number\n", stderr);
    __builtin_trap();
  }
}
template <class Range>
void requireFiniteAll(const Range& r) {
  for (double v : r) requireFinite(v);
}

}  // namespace dqm::fuzz
