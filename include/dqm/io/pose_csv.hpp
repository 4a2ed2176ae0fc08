// dqmotion io: pose CSV files (design §7) — captures, key positions, designed motions.
//
// Layout: `#` comment lines first, each `# key: value` (metadata: kind, method and parameters,
// mode, body part, frame, units, source, fps, ...; a comment without ':' is kept as a comment),
// then one header row, then one pose per row. Columns:
//   lead   `t,frame` for captures (seconds, source frame number) or `u` for designed motions
//          (parameter in [0,1]), then `t` and/or `frame` when a motion's rows carry them (a
//          motion sampled at a capture's frames: written only then, so plain motions stay `u`;
//          files without them read as before); optional `label` and `part` text columns (no
//          commas in them)
//   status optional, last: why a row has no pose (capture/status.hpp words: "missing hand", ...;
//          "ok" for a pose), as `dqmotion capture` writes its rows
//   pose   one column set, with these exact names:
//     dq      q1,q2,q3,q4,q0_1,q0_2,q0_3,q0_4   the 8 homogeneous numbers, storage order
//             (Q1..Q4 scalar last, then Q0), written as given (round trips exactly)
//     quat    qx,qy,qz,qw,x,y,z                 unit rotation quaternion (scalar last) + d
//     euler   rx,ry,rz,x,y,z                    degrees, R = Rz(rz) Ry(ry) Rx(rx) (stated in the
//             `# rotation order:` header line) + d
//     matrix  m00,m01,m02,m03,m10,...,m23       [R | d], row-major 3x4
// Missing values are empty cells: a row whose pose cells are all empty has no pose (a gap).
// Readers accept any column set (if several are complete: dq, then quat, euler, matrix), ignore
// unknown extra columns, and throw dqm::io::ParseError naming file, line and field for: a wrong
// number of fields, non-numbers, NaN/inf, an unknown header, a partly empty pose, a zero
// quaternion, a non-rotation matrix, a comment after the header, a file without header or rows.
// The seed's paper tables (design §8) are read too (readPoseCsv delegates to readPaperTable), and
// converted on reading into frame W (px, a 640 x 480 image) by convert.hpp's tracksFromPaperTable:
// the one rule every command and the studio use (issue 13 item 3).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "dqm/geometry/dual_quaternion.hpp"
#include "dqm/io/input.hpp"

namespace dqm::io {

enum class PoseColumns { kDualQuat, kQuat, kEuler, kMatrix };
/// "dq" | "quat" | "euler" | "matrix"
const char* toString(PoseColumns c);
/// Parses the names above; throws std::invalid_argument otherwise.
PoseColumns parsePoseColumns(const std::string& s);
/// The exact column names of a set.
const std::vector<std::string>& poseColumnNames(PoseColumns c);

/// The Euler order line written for `euler` files (and the only one read).
inline constexpr const char* kEulerOrder = "R = Rz*Ry*Rx (rx, ry, rz in degrees about the fixed x, y, z axes)";

enum class LeadColumns {
  kNone,     ///< no parameter columns (e.g. key positions, control points)
  kCapture,  ///< t (seconds), frame
  kMotion,   ///< u in [0,1], plus t / frame when any row has one
};

struct PoseRow {
  std::optional<double> t;             ///< seconds (captures)
  std::optional<std::int64_t> frame;   ///< source frame number (captures)
  std::optional<double> u;             ///< motion parameter (designed motions)
  std::string label;                   ///< `label` column (key position / control point names)
  std::string part;                    ///< `part` column (body part)
  std::string status;                  ///< `status` column ("ok", or why the row has no pose)
  std::optional<DualQuaternion> pose;  ///< std::nullopt: empty cells (no pose in this row)
};

/// The `# key: value` header block, in file order.
struct PoseMetadata {
  std::vector<std::pair<std::string, std::string>> entries;
  std::vector<std::string> comments;  ///< `#` lines without "key: value"
  /// Value of a key, or nullptr.
  const std::string* find(const std::string& key) const;
  /// Set (replace or append) a key. Keys and values must be one line; keys hold no ':'.
  void set(const std::string& key, const std::string& value);
};

struct PoseTable {
  PoseMetadata metadata;
  PoseColumns columns = PoseColumns::kDualQuat;  ///< read: the set found; write: see writePoseCsv
  LeadColumns lead = LeadColumns::kNone;
  bool has_label = false;  ///< a `label` column
  bool has_part = false;   ///< a `part` column
  bool has_status = false; ///< a `status` column (the last)
  std::vector<PoseRow> rows;
  /// Every row's pose; throws std::invalid_argument naming the first row without one.
  std::vector<DualQuaternion> poses() const;
};

/// The CSV text of a table in the given column set (ignores table.columns). quat/euler/matrix
/// convert each pose to (R, d) (math (2.13), (2.8)): DegeneratePose for |Q| ~ 0. Text cells
/// with ',', '"' or a line break, and non-finite numbers, are std::invalid_argument.
std::string formatPoseCsv(const PoseTable& table, PoseColumns columns);
/// Write formatPoseCsv(table, columns) to a file (std::runtime_error if it cannot be written).
void writePoseCsv(const std::filesystem::path& path, const PoseTable& table, PoseColumns columns);
void writePoseCsv(const std::filesystem::path& path, const PoseTable& table);  ///< table.columns

/// Parse CSV text; `file` names it in errors.
PoseTable parsePoseCsv(std::string_view text, const std::string& file);
/// Read a pose CSV or a paper table (poses in W px; metadata `kind: key positions`, `frame`,
/// `units`, `image size`, `mode`, `source`, `layout`, `conversion`; labels).
/// The file is read once (io::readInput: a pipe, a FIFO or "-" = stdin work too).
PoseTable readPoseCsv(const std::filesystem::path& path);
/// The same from an input already read: a paper table when its header is the printed one (or its
/// format is FileFormat::kPaperTable), else a pose CSV (ParseError when reading stopped at content that is neither, input.hpp).
PoseTable readPoseCsv(const InputText& input);

// Bridges to the track model of convert.hpp (readTracks / writeTracks use them).
struct PoseTrack;
struct TrackSet;
/// One track from a pose CSV (name from `body part`/`name` metadata or the file stem).
TrackSet tracksFromPoseCsv(const std::filesystem::path& path);
/// One track from a table already read; `source` names the input, `stem` is the fallback name.
TrackSet tracksFromPoseTable(const PoseTable& table, const std::string& source, const std::string& stem);
/// One track as pose CSV text in the column set named by `columns` (dq | quat | euler | matrix).
std::string formatTrackCsv(const PoseTrack& track, const TrackSet& set, const std::string& columns);
/// formatTrackCsv written to a file (through an AtomicFile: whole or not at all).
void writeTrackCsv(const std::filesystem::path& path, const PoseTrack& track, const TrackSet& set,
                   const std::string& columns);

}  // namespace dqm::io
