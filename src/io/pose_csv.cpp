// dqmotion io: pose CSV reading and writing (design §7); see pose_csv.hpp.
#include "dqm/io/pose_csv.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <stdexcept>

#include "dqm/geometry/euler.hpp"
#include "dqm/io/atomic_file.hpp"
#include "dqm/io/convert.hpp"
#include "dqm/io/error.hpp"
#include "dqm/io/number_format.hpp"
#include "dqm/io/paper_tables.hpp"
#include "dqm/io/pose_values.hpp"
#include "dqm/io/text.hpp"

namespace dqm::io {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string cell(double v) {
  if (!std::isfinite(v)) throw std::invalid_argument("pose CSV: cannot write a non-finite number");
  return formatDouble(v);
}

void checkText(const std::string& s, const char* what) {
  if (s.find_first_of(",\"\r\n") != std::string::npos)
    throw std::invalid_argument(std::string("pose CSV: ") + what + " '" + s +
                                "' holds a comma, quote or line break");
}

/// The pose as the numbers of a column set.
std::vector<double> poseCells(const DualQuaternion& pose, PoseColumns c) {
  const DualQuaternion q = safePose(pose, "pose CSV");  // never a NaN or a zero Q written
  if (c == PoseColumns::kDualQuat) {
    const auto a = q.array();
    return {a.begin(), a.end()};
  }
  const RigidTransform T = rigidFromDualQuat(q);  // math (2.13) / (2.8); DegeneratePose if |Q|~0
  switch (c) {
    case PoseColumns::kQuat: {
      Quaternion r = q.real.normalized();
      if (r.w < 0) r = -r;  // same rotation; w >= 0 reads better
      return {r.x, r.y, r.z, r.w, T.d.x(), T.d.y(), T.d.z()};
    }
    case PoseColumns::kEuler: {
      const Vec3 e = eulerXYZFromMatrix(T.R) / kDeg;  // R = Rz Ry Rx
      return {e.x(), e.y(), e.z(), T.d.x(), T.d.y(), T.d.z()};
    }
    case PoseColumns::kMatrix: {
      std::vector<double> m;
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) m.push_back(T.R(i, j));
        m.push_back(T.d(i));
      }
      return m;
    }
    case PoseColumns::kDualQuat: break;
  }
  return {};
}

struct Header {
  std::vector<std::string> names;
  PoseColumns set = PoseColumns::kDualQuat;
  std::vector<std::size_t> pose_idx;  // field index of each pose column
  std::optional<std::size_t> t, frame, u, label, part, status;
};

Header parseHeader(std::string_view line, const std::string& file, std::size_t lineNo) {
  Header h;
  std::map<std::string, std::size_t> index;
  for (auto f : split(line, ',')) {
    std::string name(trim(f));
    if (name.empty()) throw ParseError(file, lineNo, "", "empty column name in the header");
    if (!index.emplace(name, h.names.size()).second)
      throw ParseError(file, lineNo, name, "column named twice in the header");
    h.names.push_back(std::move(name));
  }
  bool found = false;
  for (PoseColumns c : {PoseColumns::kDualQuat, PoseColumns::kQuat, PoseColumns::kEuler, PoseColumns::kMatrix}) {
    const auto& want = poseColumnNames(c);
    std::vector<std::size_t> idx;
    for (const auto& n : want) {
      auto it = index.find(n);
      if (it == index.end()) break;
      idx.push_back(it->second);
    }
    if (idx.size() == want.size()) {
      // two complete sets could disagree, and which one is the pose would be a guess
      if (found)
        throw ParseError(file, lineNo, "",
                         std::string("the header holds two pose column sets (") + toString(h.set) + " and " +
                             toString(c) + "); keep one");
      h.set = c;
      h.pose_idx = std::move(idx);
      found = true;
    }
  }
  if (!found)
    throw ParseError(file, lineNo, "",
                     "unknown header: no complete pose column set (dq: q1,q2,q3,q4,q0_1,q0_2,q0_3,"
                     "q0_4; quat: qx,qy,qz,qw,x,y,z; euler: rx,ry,rz,x,y,z; matrix: m00..m23)");
  auto opt = [&](const char* n) -> std::optional<std::size_t> {
    auto it = index.find(n);
    if (it == index.end()) return std::nullopt;
    return it->second;
  };
  h.t = opt("t");
  h.frame = opt("frame");
  h.u = opt("u");
  h.label = opt("label");
  h.part = opt("part");
  h.status = opt("status");
  return h;
}

DualQuaternion poseFromCells(const std::vector<double>& v, PoseColumns c, const std::string& file,
                             std::size_t lineNo) {
  switch (c) {
    case PoseColumns::kDualQuat: {
      // homogeneous: scaled before anything squares it (pose_values.hpp), so Q = (1e200, 0, 0,
      // 1e200) is a pose and only Q = 0 is degenerate
      const DualQuaternion q{{v[0], v[1], v[2], v[3]}, {v[4], v[5], v[6], v[7]}};
      if (const std::string why = poseProblem(q); !why.empty())
        throw ParseError(file, lineNo, "q1", "degenerate pose: " + why);
      return safePose(q);
    }
    case PoseColumns::kQuat: {
      const DualQuaternion rot = {{v[0], v[1], v[2], v[3]}, Quaternion::zero()};
      if (!poseProblem(rot).empty())
        throw ParseError(file, lineNo, "qx", "the rotation quaternion is zero");
      const DualQuaternion q =
          dualQuatFromRotationTranslation(safePose(rot).real, Vec3(v[4], v[5], v[6]));  // math (2.7)
      if (const std::string why = poseProblem(q); !why.empty())
        throw ParseError(file, lineNo, "x", why);
      return q;
    }
    case PoseColumns::kEuler: {
      const Mat3 R = matrixFromEulerXYZ(Vec3(v[0], v[1], v[2]) * kDeg);
      return dualQuatFromRigid(R, Vec3(v[3], v[4], v[5]));
    }
    case PoseColumns::kMatrix: {
      Mat3 R;
      Vec3 d;
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) R(i, j) = v[std::size_t(4 * i + j)];
        d(i) = v[std::size_t(4 * i + 3)];
      }
      if (!isRotation(R, 1e-6))
        throw ParseError(file, lineNo, "m00", "R (m00..m22) is not a rotation matrix");
      return dualQuatFromRigid(R, d);
    }
  }
  throw ParseError(file, lineNo, "", "unknown column set");
}

}  // namespace

const char* toString(PoseColumns c) {
  switch (c) {
    case PoseColumns::kDualQuat: return "dq";
    case PoseColumns::kQuat: return "quat";
    case PoseColumns::kEuler: return "euler";
    case PoseColumns::kMatrix: return "matrix";
  }
  return "?";
}

PoseColumns parsePoseColumns(const std::string& s) {
  if (s == "dq") return PoseColumns::kDualQuat;
  if (s == "quat") return PoseColumns::kQuat;
  if (s == "euler") return PoseColumns::kEuler;
  if (s == "matrix") return PoseColumns::kMatrix;
  throw std::invalid_argument("unknown column set '" + s + "' (expected dq, quat, euler or matrix)");
}

const std::vector<std::string>& poseColumnNames(PoseColumns c) {
  static const std::vector<std::string> dq{"q1", "q2", "q3", "q4", "q0_1", "q0_2", "q0_3", "q0_4"};
  static const std::vector<std::string> quat{"qx", "qy", "qz", "qw", "x", "y", "z"};
  static const std::vector<std::string> euler{"rx", "ry", "rz", "x", "y", "z"};
  static const std::vector<std::string> matrix{"m00", "m01", "m02", "m03", "m10", "m11",
                                               "m12", "m13", "m20", "m21", "m22", "m23"};
  switch (c) {
    case PoseColumns::kDualQuat: return dq;
    case PoseColumns::kQuat: return quat;
    case PoseColumns::kEuler: return euler;
    case PoseColumns::kMatrix: return matrix;
  }
  return dq;
}

const std::string* PoseMetadata::find(const std::string& key) const {
  for (const auto& [k, v] : entries)
    if (k == key) return &v;
  return nullptr;
}

void PoseMetadata::set(const std::string& key, const std::string& value) {
  if (key.empty() || key.find_first_of(":\r\n") != std::string::npos ||
      value.find_first_of("\r\n") != std::string::npos)
    throw std::invalid_argument("pose CSV metadata: bad key or value '" + key + "'");
  for (auto& [k, v] : entries)
    if (k == key) {
      v = value;
      return;
    }
  entries.emplace_back(key, value);
}

std::vector<DualQuaternion> PoseTable::poses() const {
  std::vector<DualQuaternion> out;
  out.reserve(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!rows[i].pose) throw std::invalid_argument("row " + std::to_string(i + 1) + " has no pose");
    out.push_back(*rows[i].pose);
  }
  return out;
}

std::string formatPoseCsv(const PoseTable& table, PoseColumns columns) {
  std::string s;
  PoseMetadata md = table.metadata;
  md.set("columns", toString(columns));
  if (columns == PoseColumns::kEuler) md.set("rotation order", kEulerOrder);
  for (const auto& c : md.comments) {
    if (c.find_first_of("\r\n") != std::string::npos)
      throw std::invalid_argument("pose CSV: a comment holds a line break");
    s += "# " + c + "\n";
  }
  for (const auto& [k, v] : md.entries) {
    if (k.empty() || k.find_first_of(":\r\n") != std::string::npos || v.find_first_of("\r\n") != std::string::npos)
      throw std::invalid_argument("pose CSV metadata: bad key or value '" + k + "'");
    s += "# " + k + ": " + v + "\n";
  }
  std::vector<std::string> head;
  // A motion's rows may also carry t and frame (a motion sampled at a capture's frames, or a
  // file read with them beside u): written after u so that nothing read is dropped (design §7).
  bool motionT = false, motionFrame = false;
  if (table.lead == LeadColumns::kMotion)
    for (const auto& r : table.rows) motionT = motionT || r.t.has_value(), motionFrame = motionFrame || r.frame.has_value();
  if (table.lead == LeadColumns::kCapture) head = {"t", "frame"};
  if (table.lead == LeadColumns::kMotion) {
    head = {"u"};
    if (motionT) head.emplace_back("t");
    if (motionFrame) head.emplace_back("frame");
  }
  if (table.has_part) head.push_back("part");
  if (table.has_label) head.push_back("label");
  for (const auto& n : poseColumnNames(columns)) head.push_back(n);
  if (table.has_status) head.push_back("status");
  for (std::size_t i = 0; i < head.size(); ++i) s += (i ? "," : "") + head[i];
  s += "\n";
  const std::size_t width = poseColumnNames(columns).size();
  for (const auto& r : table.rows) {
    std::string line;
    std::vector<std::string> cells;
    if (table.lead == LeadColumns::kCapture) {
      cells.push_back(r.t ? cell(*r.t) : "");
      cells.push_back(r.frame ? std::to_string(*r.frame) : "");
    }
    if (table.lead == LeadColumns::kMotion) {
      cells.push_back(r.u ? cell(*r.u) : "");
      if (motionT) cells.push_back(r.t ? cell(*r.t) : "");
      if (motionFrame) cells.push_back(r.frame ? std::to_string(*r.frame) : "");
    }
    if (table.has_part) {
      checkText(r.part, "part");
      cells.push_back(r.part);
    }
    if (table.has_label) {
      checkText(r.label, "label");
      cells.push_back(r.label);
    }
    if (r.pose) {
      for (double v : poseCells(*r.pose, columns)) cells.push_back(cell(v));
    } else {
      for (std::size_t i = 0; i < width; ++i) cells.emplace_back();
    }
    if (table.has_status) {
      checkText(r.status, "status");
      cells.push_back(r.status);
    }
    for (std::size_t i = 0; i < cells.size(); ++i) line += (i ? "," : "") + cells[i];
    s += line + "\n";
  }
  return s;
}

void writePoseCsv(const std::filesystem::path& path, const PoseTable& table, PoseColumns columns) {
  writeFileAtomically(path, formatPoseCsv(table, columns));
}

void writePoseCsv(const std::filesystem::path& path, const PoseTable& table) {
  writePoseCsv(path, table, table.columns);
}

PoseTable parsePoseCsv(std::string_view text, const std::string& file) {
  PoseTable t;
  std::optional<Header> h;
  std::size_t lineNo = 0;
  std::size_t eulerOrderLine = 0;
  const auto lines = split(text, '\n');
  for (std::size_t li = 0; li < lines.size(); ++li) {
    ++lineNo;
    const std::string_view line = trim(lines[li]);
    if (line.empty()) continue;
    // What the writer cannot write back: a line break inside a line, a quote in a cell.
    if (line.find('\r') != std::string_view::npos || (line.front() != '#' && line.find('"') != std::string_view::npos))
      throw ParseError(file, lineNo, "", "carriage return or '\"' inside a line (CSV quoting is not supported)");
    if (line.front() == '#') {
      if (h) throw ParseError(file, lineNo, "", "comment line after the header (comments come first)");
      const std::string_view body = trim(line.substr(1));
      const std::size_t colon = body.find(':');
      if (colon == std::string_view::npos || colon == 0) {
        t.metadata.comments.emplace_back(body);
      } else {
        const std::string key(trim(body.substr(0, colon)));
        t.metadata.entries.emplace_back(key, std::string(trim(body.substr(colon + 1))));
        if (key == "rotation order") eulerOrderLine = lineNo;
      }
      continue;
    }
    if (!h) {
      h = parseHeader(line, file, lineNo);
      t.columns = h->set;
      t.lead = h->u ? LeadColumns::kMotion : (h->t || h->frame) ? LeadColumns::kCapture : LeadColumns::kNone;
      t.has_label = h->label.has_value();
      t.has_part = h->part.has_value();
      t.has_status = h->status.has_value();
      if (h->set == PoseColumns::kEuler && eulerOrderLine) {
        const std::string* order = t.metadata.find("rotation order");
        if (order && *order != kEulerOrder)
          throw ParseError(file, eulerOrderLine, "rotation order",
                           "unsupported Euler order '" + *order + "' (dqmotion reads " +
                               std::string(kEulerOrder) + ")");
      }
      continue;
    }
    const auto f = split(line, ',');
    if (f.size() != h->names.size())
      throw ParseError(file, lineNo, "",
                       "expected " + std::to_string(h->names.size()) + " fields, got " +
                           std::to_string(f.size()) +
                           (li + 1 >= lines.size() || (li + 2 == lines.size() && trim(lines[li + 1]).empty())
                                ? " (truncated file?)"
                                : ""));
    PoseRow row;
    auto number = [&](std::size_t i) -> std::optional<double> {
      const auto s = trim(f[i]);
      if (s.empty()) return std::nullopt;
      const auto v = parseFinite(s);
      if (!v) throw ParseError(file, lineNo, h->names[i], "not a finite number: '" + excerpt(s) + "'");
      return v;
    };
    if (h->t) row.t = number(*h->t);
    if (h->u) {
      row.u = number(*h->u);
      if (row.u && (*row.u < 0.0 || *row.u > 1.0))
        throw ParseError(file, lineNo, "u", "motion parameter outside [0, 1]");
    }
    if (h->frame) {
      const auto s = trim(f[*h->frame]);
      if (!s.empty()) {
        std::int64_t v = 0;
        const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (ec != std::errc() || p != s.data() + s.size())
          throw ParseError(file, lineNo, "frame", "not an integer frame number: '" + excerpt(s) + "'");
        row.frame = v;
      }
    }
    if (h->label) row.label = std::string(trim(f[*h->label]));
    if (h->part) row.part = std::string(trim(f[*h->part]));
    if (h->status) row.status = std::string(trim(f[*h->status]));
    std::vector<double> v(h->pose_idx.size());
    std::size_t present = 0;
    std::string firstEmpty;
    for (std::size_t k = 0; k < h->pose_idx.size(); ++k) {
      const auto x = number(h->pose_idx[k]);
      if (x) {
        v[k] = *x;
        ++present;
      } else if (firstEmpty.empty()) {
        firstEmpty = h->names[h->pose_idx[k]];
      }
    }
    if (present == v.size())
      row.pose = poseFromCells(v, h->set, file, lineNo);
    else if (present != 0)
      throw ParseError(file, lineNo, firstEmpty, "missing value in a partly filled pose");
    t.rows.push_back(std::move(row));
  }
  if (!h) throw ParseError(file, lineNo, "", "no header row (empty or truncated file)");
  if (t.rows.empty()) throw ParseError(file, lineNo, "", "no rows after the header (truncated file?)");
  return t;
}

PoseTable readPoseCsv(const std::filesystem::path& path) {
  return readPoseCsv(readInput(path, FileFormat::kPoseCsv));  // a paper table is still one
}

PoseTable readPoseCsv(const InputText& in) {
  if (in.format == FileFormat::kPaperTable || isPaperTableText(in.text)) {
    // One rule for the paper tables (issue 13 item 3): converted on reading into frame W (pixels
    // of a 640 x 480 image, design §3) by tracksFromPaperTable, as export, render and the studio
    // read them (convert.hpp), and labelled so.
    const PaperTable pt = parsePaperTable(in.text, in.path);
    const TrackSet set = tracksFromPaperTable(pt);
    const PoseTrack& tr = set.tracks.at(0);
    if (tr.poses.size() != pt.rows.size())
      throw ParseError(in.name, 1, "", "paper table: " + std::to_string(pt.rows.size()) + " rows but " +
                                           std::to_string(tr.poses.size()) + " poses converted");
    PoseTable t;
    t.metadata.set("kind", "key positions");
    t.metadata.set("body part", tr.name);
    if (tr.part) t.metadata.set("part", tr.partSlug());
    t.metadata.set("part kind", std::string(capture::toString(tr.kind)));
    t.metadata.set("mode", std::string(capture::toString(tr.space)));
    t.metadata.set("frame", "W (pixels of the source image, origin at the image centre, x right, y up, z toward the camera)");
    t.metadata.set("units", std::string(set.unit()));
    t.metadata.set("image size", std::to_string(set.width) + "x" + std::to_string(set.height));
    t.metadata.set("source", "seed report table " + pt.name + " (" + in.name + ")");
    t.metadata.set("layout", pt.layout == PaperLayout::kPlanarHand    ? "planar hand (design §8)"
                             : pt.layout == PaperLayout::kSpatialHand ? "spatial hand, homogeneous (design §8)"
                                                                      : "limb (design §8)");
    std::string notes;
    for (const auto& n : set.notes) notes += (notes.empty() ? "" : "; ") + n;
    t.metadata.set("conversion", notes);
    t.has_label = true;
    for (std::size_t i = 0; i < tr.poses.size(); ++i) {
      PoseRow r;
      r.label = pt.rows[i].label;
      r.pose = tr.poses[i];
      t.rows.push_back(std::move(r));
    }
    return t;
  }
  if (!in.complete)
    throw ParseError(in.name, 1, "", "not a pose CSV or paper table (" +
                                         (in.format == FileFormat::kUnknown ? std::string("unrecognised content")
                                                                           : "a " + toString(in.format)) +
                                         "; name the format with --format)");
  return parsePoseCsv(in.text, in.name);
}

// ------------------------------------------------------------- bridges to convert.hpp

TrackSet tracksFromPoseCsv(const std::filesystem::path& path) {
  return tracksFromPoseTable(readPoseCsv(path), path.string(), path.stem().string());
}

TrackSet tracksFromPoseTable(const PoseTable& t, const std::string& source, const std::string& stem) {
  TrackSet set;
  set.source = source;
  PoseTrack tr;
  auto meta = [&](const char* k) -> std::string {
    const std::string* v = t.metadata.find(k);
    return v ? *v : std::string();
  };
  tr.name = meta("body part");
  if (tr.name.empty()) tr.name = meta("name");
  if (tr.name.empty()) tr.name = stem;
  std::string part = meta("part");
  // capture CSVs before issue 13 named a part "right wrist (right-wrist)": one name, its slug apart
  if (const auto open = tr.name.rfind(" ("); open != std::string::npos && tr.name.back() == ')') {
    const std::string inner = tr.name.substr(open + 2, tr.name.size() - open - 3);
    if (part.empty() || part == inner) {
      part = inner;
      tr.name.resize(open);
    }
  }
  if (!part.empty() && !tr.setPart(part))
    set.notes.push_back("part '" + part + "' is not a body part dqmotion knows: read without one");
  if (const auto k = capture::partKindFromString(meta("part kind"))) tr.kind = *k;
  if (const auto s = capture::spaceFromString(meta("mode"))) tr.space = *s;
  std::string kind = meta("kind");
  if (kind.empty() && meta("what") == "key positions") kind = "key positions";  // capture, before issue 13
  if (!kind.empty()) tr.what = kind;
  tr.key_positions = kind == "key positions";
  tr.motion = t.lead == LeadColumns::kMotion || kind.rfind("motion", 0) == 0;
  tr.source = meta("source");
  // The frame (issue 12): "frame: C (metres ...)" or "units: m[, degrees]" is the camera frame.
  {
    const std::string frame = meta("frame"), units = meta("units");
    if (frame.rfind("C ", 0) == 0 || frame == "C" || units == "m" || units.rfind("m,", 0) == 0)
      set.frame = capture::PoseFrame::kCamera;
  }
  if (!meta("fps").empty()) {
    if (const auto v = parseFinite(meta("fps"))) tr.fps = *v;
  }
  const std::string size = meta("image size");
  if (const auto x = size.find('x'); x != std::string::npos) {
    const auto w = parseFinite(std::string_view(size).substr(0, x));
    const auto hh = parseFinite(std::string_view(size).substr(x + 1));
    if (w && hh) {
      set.width = static_cast<int>(*w);
      set.height = static_cast<int>(*hh);
    }
  }
  bool anyT = false, anyU = false, anyFrame = false;
  for (const auto& r : t.rows)
    anyT = anyT || r.t.has_value(), anyU = anyU || (tr.motion && r.u.has_value()),
    anyFrame = anyFrame || r.frame.has_value();
  for (const auto& r : t.rows) {
    if (anyT) tr.t.push_back(r.t.value_or(NAN));
    if (anyU) tr.u.push_back(r.u.value_or(NAN));
    if (anyFrame) tr.frame.push_back(r.frame.value_or(-1));
    tr.poses.push_back(r.pose);
  }
  set.tracks.push_back(std::move(tr));
  return set;
}

void writeTrackCsv(const std::filesystem::path& path, const PoseTrack& track, const TrackSet& set,
                   const std::string& columns) {
  writeFileAtomically(path, formatTrackCsv(track, set, columns));
}

std::string formatTrackCsv(const PoseTrack& track, const TrackSet& set, const std::string& columns) {
  PoseTable t;
  t.metadata.set("kind", track.what.empty() ? (track.motion ? "motion" : "captured") : track.what);
  if (!track.name.empty()) t.metadata.set("body part", track.name);
  if (track.part) t.metadata.set("part", track.partSlug());
  t.metadata.set("part kind", std::string(capture::toString(track.kind)));
  t.metadata.set("mode", std::string(capture::toString(track.space)));
  if (set.frame == capture::PoseFrame::kCamera) {
    t.metadata.set("frame", "C (metres, origin at the camera's optical centre, x right, y up, z toward the viewer: the subject has z < 0)");
    if (set.camera) t.metadata.set("camera", capture::describe(*set.camera));
  } else {
    t.metadata.set("frame", "W (pixels of the source image, origin at the image centre, x right, y up, z toward the camera)");
  }
  t.metadata.set("units", std::string(set.unit()));
  t.metadata.set("image size", std::to_string(set.width) + "x" + std::to_string(set.height));
  if (!track.source.empty()) t.metadata.set("source", track.source);
  else if (!set.source.empty()) t.metadata.set("source", set.source);
  if (track.fps > 0) t.metadata.set("fps", formatDouble(track.fps));
  const bool haveT = !track.t.empty(), haveFrame = !track.frame.empty(), haveU = !track.u.empty();
  if (haveU && track.u.size() != track.poses.size())
    throw std::invalid_argument("track '" + track.name + "': parameters and poses differ in number");
  if (haveT && track.t.size() != track.poses.size())
    throw std::invalid_argument("track '" + track.name + "': times and poses differ in number");
  if (haveFrame && track.frame.size() != track.poses.size())
    throw std::invalid_argument("track '" + track.name + "': frames and poses differ in number");
  t.lead = track.motion ? LeadColumns::kMotion : (haveT || haveFrame) ? LeadColumns::kCapture : LeadColumns::kNone;
  for (std::size_t i = 0; i < track.poses.size(); ++i) {
    PoseRow r;
    // a motion track without `u` keeps its parameter in `t` (as before issue 13; the studio's
    // exports): written as the u column
    const bool tIsU = track.motion && !haveU;
    if (haveT && std::isfinite(track.t[i])) (tIsU ? r.u : r.t) = track.t[i];
    if (haveU && std::isfinite(track.u[i])) r.u = track.u[i];
    if (haveFrame && track.frame[i] >= 0) r.frame = track.frame[i];
    r.pose = track.poses[i];
    t.rows.push_back(std::move(r));
  }
  return formatPoseCsv(t, parsePoseColumns(columns));
}

}  // namespace dqm::io
