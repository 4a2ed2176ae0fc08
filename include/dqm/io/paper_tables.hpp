// dqmotion io: the seed report's tables of captured key positions (design §8).
//
// The CSV files in shared/data/paper_tables/ are transcribed as printed: a comment line, a header
// `label,q0,q1,q2,q3,q00,q10,q20,q30`, then one row per key position. What the eight numbers mean
// depends on the table; PaperLayout makes it explicit and toPose() turns a row into a dual
// quaternion in dqmotion's storage order (Q1..Q4, Q0_1..Q0_4; scalar last).
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "dqm/geometry/dual_quaternion.hpp"

namespace dqm::io {

enum class PaperLayout {
  /// Table 3.1 (planar hand): (Q; Q0) scalar-last, unit, Plücker holds; d in normalised image units.
  kPlanarHand,
  /// Table 3.2 (spatial hand): both halves printed scalar-FIRST (w,x,y,z), Q not unit (0.75-1.0);
  /// homogeneous data, |d| ~ 1 (the seed normalised positions).
  kSpatialHand,
  /// Tables 4.1/4.2 (femur, spine): columns 5-8 are the unit rotation (0,0,sin,cos), columns 3-4
  /// are (Q0_1, Q0_2), columns 1-2 are zero.
  kLimb,
};

struct PaperRow {
  std::string label;
  std::array<double, 8> printed{};  ///< the eight numbers as printed
};

struct PaperTable {
  std::string name;  ///< e.g. "table_3_1_planar"
  PaperLayout layout = PaperLayout::kPlanarHand;
  std::vector<PaperRow> rows;
  /// The rows as dual quaternions (storage order fixed by the layout).
  std::vector<DualQuaternion> poses() const;
};

/// Interpret one printed row (pure).
DualQuaternion toPose(PaperLayout layout, const std::array<double, 8>& printed);
/// Layout from the file name (table_3_1*, table_3_2*, table_4_*); throws std::invalid_argument.
PaperLayout paperLayoutFromName(const std::string& filename);
/// Read a paper table; throws dqm::io::ParseError naming file, line and field on bad input.
PaperTable readPaperTable(const std::filesystem::path& path);
/// The same from text already read (io::readInput); `path` names the table (its layout comes
/// from the file name) and the file in errors.
PaperTable parsePaperTable(std::string_view text, const std::filesystem::path& path);
/// True if the file looks like a paper table (its header line is the printed one).
bool isPaperTable(const std::filesystem::path& path);
/// True if the text's first line that is neither blank nor a `#` comment is the printed header.
bool isPaperTableText(std::string_view text);

}  // namespace dqm::io
