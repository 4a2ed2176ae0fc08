#include "dqm/io/paper_tables.hpp"

#include <stdexcept>

#include "dqm/io/error.hpp"
#include "dqm/io/text.hpp"

namespace dqm::io {

namespace {
constexpr const char* kHeader = "label,q0,q1,q2,q3,q00,q10,q20,q30";
}

DualQuaternion toPose(PaperLayout layout, const std::array<double, 8>& c) {
  switch (layout) {
    case PaperLayout::kPlanarHand:  // design §8: scalar-last as printed
      return {{c[0], c[1], c[2], c[3]}, {c[4], c[5], c[6], c[7]}};
    case PaperLayout::kSpatialHand:  // design §8: printed scalar-first (w,x,y,z), both halves
      return {{c[1], c[2], c[3], c[0]}, {c[5], c[6], c[7], c[4]}};
    case PaperLayout::kLimb:  // design §8: rotation in columns 5-8, (Q0_1, Q0_2) in columns 3-4
      return {{c[4], c[5], c[6], c[7]}, {c[2], c[3], 0.0, 0.0}};
  }
  throw std::invalid_argument("toPose: unknown layout");
}

std::vector<DualQuaternion> PaperTable::poses() const {
  std::vector<DualQuaternion> out;
  out.reserve(rows.size());
  for (const auto& r : rows) out.push_back(toPose(layout, r.printed));
  return out;
}

PaperLayout paperLayoutFromName(const std::string& filename) {
  if (filename.find("table_3_1") != std::string::npos) return PaperLayout::kPlanarHand;
  if (filename.find("table_3_2") != std::string::npos) return PaperLayout::kSpatialHand;
  if (filename.find("table_4_") != std::string::npos) return PaperLayout::kLimb;
  throw std::invalid_argument("not a paper table name: " + filename);
}

bool isPaperTableText(std::string_view text) {
  std::size_t a = 0;
  while (a < text.size()) {
    std::size_t b = text.find('\n', a);
    if (b == std::string_view::npos) b = text.size();
    const std::string_view line = trim(text.substr(a, b - a));
    if (!line.empty() && line.front() != '#') return line == kHeader;
    a = b + 1;
  }
  return false;
}

bool isPaperTable(const std::filesystem::path& path) {
  try {
    return isPaperTableText(readFile(path.string()));
  } catch (const ParseError&) {
  }
  return false;
}

PaperTable readPaperTable(const std::filesystem::path& path) {
  return parsePaperTable(readFile(path.string()), path);
}

PaperTable parsePaperTable(std::string_view text, const std::filesystem::path& path) {
  const std::string file = path.string();
  PaperTable t;
  t.name = path.stem().string();
  try {
    t.layout = paperLayoutFromName(path.filename().string());
  } catch (const std::invalid_argument& e) {
    throw ParseError(file, 0, "", std::string(e.what()) +
                                      " (a paper table's layout comes from its file name: "
                                      "table_3_1*, table_3_2* or table_4_*)");
  }
  bool header = false;
  std::size_t lineNo = 0;
  static const char* names[8] = {"q0", "q1", "q2", "q3", "q00", "q10", "q20", "q30"};
  for (auto raw : split(text, '\n')) {
    ++lineNo;
    const auto line = trim(raw);
    if (line.empty() || line.front() == '#') continue;
    if (!header) {
      if (line != kHeader) throw ParseError(file, lineNo, "", "unknown header (expected '" +
                                                                   std::string(kHeader) + "')");
      header = true;
      continue;
    }
    const auto f = split(line, ',');
    if (f.size() != 9)
      throw ParseError(file, lineNo, "", "expected 9 columns, got " + std::to_string(f.size()));
    PaperRow row;
    row.label = std::string(trim(f[0]));
    for (int i = 0; i < 8; ++i) {
      const auto v = parseFinite(f[i + 1]);
      if (!v) throw ParseError(file, lineNo, names[i], "not a finite number: '" +
                                                           excerpt(trim(f[i + 1])) + "'");
      row.printed[i] = *v;
    }
    t.rows.push_back(row);
  }
  if (!header) throw ParseError(file, lineNo, "", "truncated file: no header");
  if (t.rows.empty()) throw ParseError(file, lineNo, "", "no rows");
  return t;
}

}  // namespace dqm::io
