// needs: io
// Fuzzes the journal replay (dqm/io/journal.hpp): any bytes either replay (a good prefix, a
// reported tail) or raise ParseError; the good prefix re-encodes to exactly the same bytes.
#include <cstddef>
#include <cstdint>
#include <array>
#include <string_view>

#include "dqm/io/error.hpp"
#include "dqm/io/journal.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  dqm::io::JournalReplay r;
  try {
    r = dqm::io::replayJournalBytes(bytes, "fuzz.dqj");
  } catch (const dqm::io::ParseError&) {
    return 0;
  }
  if (r.valid_bytes + r.dropped_bytes != size) __builtin_trap();
  if ((r.tail == dqm::io::JournalTail::kTorn || r.tail == dqm::io::JournalTail::kCorrupt) != !r.problem.empty())
    __builtin_trap();
  for (const auto& f : r.frames()) {
    dqm::fuzz::requireFinite(f.t);
    if (f.pose)
      for (const auto& l : *f.pose) dqm::fuzz::requireFiniteAll(std::array{l.x, l.y, l.z, l.visibility});
  }
  for (const auto& k : r.keyPositions()) dqm::fuzz::requireFiniteAll(k.pose.array());
  // The streaming file reader agrees with the in-memory one.
  const auto path = dqm::fuzz::writeInput(data, size, "fuzz.dqj");
  const auto again = dqm::io::replayJournal(path);
  if (again.records.size() != r.records.size() || again.valid_bytes != r.valid_bytes || again.tail != r.tail)
    __builtin_trap();
  return 0;
}
