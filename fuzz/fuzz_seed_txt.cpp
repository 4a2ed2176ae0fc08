// needs: io
// Fuzzes the seed app's .txt import (dqm/io/seed_txt.hpp) under each mode assumption.
#include <cstddef>
#include <cstdint>
#include <string>

#include "dqm/io/error.hpp"
#include "dqm/io/seed_txt.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  (void)dqm::io::looksLikeSeedTxt(text);
  for (auto mode : {dqm::io::SeedMode::kAuto, dqm::io::SeedMode::kPlanar, dqm::io::SeedMode::kSpatial}) {
    dqm::io::SeedOptions o;
    o.mode = mode;
    try {
      const auto f = dqm::io::parseSeedTxt(text, "fuzz.txt", o);
      if (f.parts.empty()) __builtin_trap();
      for (const auto& part : f.parts) {
        if (part.poses.empty()) __builtin_trap();  // documented: a part without poses is an error
        for (const auto& q : part.poses) dqm::fuzz::requireFiniteAll(q.array());
      }
    } catch (const dqm::io::ParseError&) {
    }
  }
  return 0;
}
