// dqmotion io: OpenSim .trc marker files for joint trajectories (design §7).
//
// In memory, trajectories are in the fixed frame W (design §3): pixels of the source image, origin at
// the image centre, x right, y up, z toward the camera. positions[frame][marker] is a point in W, or
// std::nullopt where the marker is missing in that frame.
//
// On disk (tab-separated, OpenSim's layout):
//   PathFileType  4  (X/Y/Z)  <file name>  dqmotion: axes=W px_per_m=1000 frame=W(...)
//                 rotation_from_frame=1,0,0/0,1,0/0,0,1 what=key_positions source=...
//   DataRate  CameraRate  NumFrames  NumMarkers  Units  OrigDataRate  OrigDataStartFrame  OrigNumFrames
//   30  30  120  13  mm  30  1  120
//   Frame#  Time  <marker 1>  <tab>  <tab>  <marker 2> ...
//   <tab>  <tab>  X1  Y1  Z1  X2  Y2  Z2 ...
//   <blank line>
//   1  0  x  y  z  ...                  (missing markers: NaN NaN NaN)
// Missing markers are written as NaN: OpenSim's tokenizer (FileAdapter::tokenize, opensim-core
// OpenSim/Common/FileAdapter.cpp) keeps empty cells between tabs but drops those at the end of a
// line, so a row ending in empty cells is too short for TRCFileAdapter::extendRead
// (RowLengthMismatch); a marker with any empty cell is NaN there, and std::stod reads "NaN".
// The reader takes three NaN or three empty cells as a missing marker.
// rotation_from_frame states R (row-major, rows '/'-separated) with p_file = R p_frame, p_frame
// in W or C (the frame= note) before the unit scale.
// Units are mm, m or px. Pixels are not a physical length, so mm/m need a scale: px_per_m
// (default 1000 px per metre, i.e. 1 px = 1 mm), written in the dqmotion note of line 1 so the
// reader can undo it. Y is up in both W and OpenSim. Axes: `W` writes W's axes as they are (design §7);
// `OpenSim` writes OpenSim's ground convention for a subject facing the camera: X forward
// (= W's z), Y up (= W's y), Z to the subject's right (= −W's x) — a proper rotation about y.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "dqm/geometry/types.hpp"

namespace dqm::io {

enum class TrcUnits { kMillimetres, kMetres, kPixels };
enum class TrcAxes { kW, kOpenSim };

/// "mm", "m", "px".
std::string toString(TrcUnits u);
/// From "mm", "m", "px"; throws std::invalid_argument otherwise.
TrcUnits trcUnitsFromString(const std::string& s);
/// "W", "OpenSim".
std::string toString(TrcAxes a);
/// From "W"/"w" or "OpenSim"/"opensim"; throws std::invalid_argument otherwise.
TrcAxes trcAxesFromString(const std::string& s);

/// Default scale between W pixels and metres (1 px = 1 mm), stated in every file written.
inline constexpr double kDefaultPxPerM = 1000.0;

struct TrcTrajectories {
  std::vector<std::string> markers;  ///< marker names (no tabs)
  std::vector<double> times;         ///< seconds, one per frame
  std::vector<std::vector<std::optional<Vec3>>> positions;  ///< [frame][marker], W pixels
  double data_rate = 0;  ///< frames per second; 0 = estimate from times when writing
};

struct TrcWriteOptions {
  TrcUnits units = TrcUnits::kMillimetres;
  double px_per_m = kDefaultPxPerM;  ///< used for mm and m; must be > 0
  TrcAxes axes = TrcAxes::kW;
  std::string file_name;  ///< the name field of line 1 (default: "dqmotion.trc")
  std::string source;     ///< free text in the dqmotion note (no tabs/newlines)
  /// What the markers hold, in the note as what=<words joined by _>: "captured", "key positions"
  /// or "motion" (issue 13 item 7); empty: not written.
  std::string what;
  /// The positions are metres in the camera frame C (issue 12), not W pixels: px_per_m is then
  /// 1 (a "pixel" is a metre) and the note says frame=C.
  bool metric = false;
};

/// Format a TRC file. Throws std::invalid_argument for inconsistent input (marker count per frame,
/// frame/time count mismatch, non-finite values, tab/newline in a name, px_per_m <= 0).
std::string formatTrc(const TrcTrajectories& data, const TrcWriteOptions& options = {});
/// Write formatTrc() to a file; throws std::runtime_error if the file cannot be written.
void writeTrc(const std::filesystem::path& path, const TrcTrajectories& data,
              const TrcWriteOptions& options = {});

struct TrcReadOptions {
  /// Scale used when the file is in mm/m and has no dqmotion note stating its own.
  double px_per_m = kDefaultPxPerM;
  /// Axes assumed when the file has no dqmotion note.
  TrcAxes axes = TrcAxes::kW;
};

struct TrcFile {
  TrcTrajectories data;  ///< converted back into W pixels
  TrcUnits units = TrcUnits::kMillimetres;  ///< as stated in the file
  double px_per_m = kDefaultPxPerM;        ///< the scale used for the conversion
  TrcAxes axes = TrcAxes::kW;               ///< the axes the file was in
  bool metric = false;  ///< the note says frame=C: data are metres in the camera frame
  double camera_rate = 0, orig_data_rate = 0;
  long orig_data_start_frame = 1, orig_num_frames = 0;
  std::vector<long> frame_numbers;  ///< the Frame# column
  std::string file_name;            ///< name field of line 1
  std::string source;               ///< from the dqmotion note, if any
  std::string what;                 ///< the note's what= ("key positions"), if any
  std::vector<std::string> assumptions;  ///< what the reader assumed (no note, ...)
};

/// Parse TRC text; `filename` names the file in errors. Throws ParseError (file, line, field) on
/// a wrong header, unknown units, wrong column count, non-numbers, NaN/inf, partly missing markers,
/// or a row count that differs from NumFrames (truncated file).
TrcFile parseTrc(const std::string& text, const std::string& filename,
                 const TrcReadOptions& options = {});
TrcFile readTrc(const std::filesystem::path& path, const TrcReadOptions& options = {});
/// True if the text starts with a TRC header line (`PathFileType`).
bool looksLikeTrc(const std::string& head);

}  // namespace dqm::io
