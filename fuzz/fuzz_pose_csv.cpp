// needs: io
// Fuzzes the pose CSV reader (dqm/io/pose_csv.hpp). An accepted table must hold finite poses and,
// written again as `dq` (which round trips exactly), must read back to the same numbers; the other
// column sets must write too (DegeneratePose allowed only for |Q| ~ 0, as documented).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "dqm/geometry/dual_quaternion.hpp"
#include "dqm/io/error.hpp"
#include "dqm/io/pose_csv.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  dqm::io::PoseTable table;
  try {
    table = dqm::io::parsePoseCsv(text, "fuzz.csv");
  } catch (const dqm::io::ParseError&) {
    return 0;
  }
  if (table.rows.empty()) __builtin_trap();  // documented: a file without rows is an error
  for (const auto& r : table.rows) {
    if (r.t) dqm::fuzz::requireFinite(*r.t);
    if (r.u) dqm::fuzz::requireFinite(*r.u);
    if (r.pose) dqm::fuzz::requireFiniteAll(r.pose->array());
  }
  // Text cells that the reader accepted but the writer refuses (',', '"', line breaks) cannot
  // occur: the reader splits on ','. So writing must succeed.
  const auto again = dqm::io::parsePoseCsv(dqm::io::formatPoseCsv(table, dqm::io::PoseColumns::kDualQuat), "rt.csv");
  if (again.rows.size() != table.rows.size()) __builtin_trap();
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const auto &a = table.rows[i], &b = again.rows[i];
    if (a.pose.has_value() != b.pose.has_value()) __builtin_trap();
    if (a.pose && a.pose->array() != b.pose->array()) __builtin_trap();
    // Lead columns (t, frame, u: also t / frame beside u), labels and parts must survive.
    if (a.t != b.t || a.frame != b.frame || a.u != b.u) __builtin_trap();
    if (a.label != b.label || a.part != b.part) __builtin_trap();
  }
  for (auto cols : {dqm::io::PoseColumns::kQuat, dqm::io::PoseColumns::kEuler, dqm::io::PoseColumns::kMatrix}) {
    try {
      (void)dqm::io::formatPoseCsv(table, cols);
    } catch (const dqm::DegeneratePose&) {
    }
  }
  return 0;
}
