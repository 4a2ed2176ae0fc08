// needs: io
// Fuzzes the OpenSim TRC reader (dqm/io/trc.hpp), with and without an axes assumption.
#include <cstddef>
#include <cstdint>
#include <string>

#include "dqm/io/error.hpp"
#include "dqm/io/trc.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  (void)dqm::io::looksLikeTrc(text);
  for (auto axes : {dqm::io::TrcAxes::kW, dqm::io::TrcAxes::kOpenSim}) {
    dqm::io::TrcReadOptions o;
    o.axes = axes;
    try {
      const auto f = dqm::io::parseTrc(text, "fuzz.trc", o);
      const auto& d = f.data;
      if (d.times.size() != d.positions.size()) __builtin_trap();
      dqm::fuzz::requireFiniteAll(d.times);
      for (const auto& row : d.positions) {
        if (row.size() != d.markers.size()) __builtin_trap();
        for (const auto& p : row)
          if (p) dqm::fuzz::requireFiniteAll(std::array{p->x(), p->y(), p->z()});
      }
    } catch (const dqm::io::ParseError&) {
    }
  }
  return 0;
}
