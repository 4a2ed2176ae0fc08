// dqmotion io: landmark files, JSON Lines, one frame per line (design §7), exactly:
//
//   {"t": seconds, "frame": n, "width": w, "height": h,
//    "pose": [[x,y,z,visibility] x33] or null,
//    "left_hand": [[x,y,z] x21] or null, "right_hand": [[x,y,z] x21] or null,
//    optionally "pose_world": [[x,y,z] x33], "left_hand_world": [[x,y,z] x21],
//    "right_hand_world": [[x,y,z] x21]}
//
// with MediaPipe's own normalised values (capture/landmarks.hpp: x, y in [0,1] from the top-left,
// y down, z relative depth on x's scale; hand z relative to the hand's wrist). The three *_world
// keys (issue 12; docs/landmarks_jsonl.md) hold the models' metric world landmarks as MediaPipe
// gives them: metres, x right, y down, z away from the camera; pose about the hips' midpoint, a
// hand about its centre. They are written only when the frame has them (a frame without them is
// written byte for byte as before they existed) and are optional when reading: absent or null =
// none, so older files read exactly as before.
// Reading is strict: every other key must be there (unknown extra keys are ignored, for forward
// compatibility); t finite and non-decreasing from line to line; frame an integer >= 0; width and
// height integers > 0; arrays of exactly 33 x 4 / 21 x 3 finite numbers (visibility is not range-
// checked); a *_world key, when not null, exactly 33 x 3 / 21 x 3 finite numbers and only beside
// its part (pose_world with "pose" null is an error); a line that is not JSON - a truncated last
// line included - or an empty line is an error. Every error is io::ParseError(file, line, field),
// field e.g. "pose[5][2]" or "left_hand_world[20][1]".
// Writing prints the shortest decimal that reads back to the same double, so write -> read is
// exact; a non-finite value, or world landmarks without their part, cannot be written
// (std::invalid_argument).
#pragma once

#include <cstddef>
#include <fstream>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "dqm/capture/landmarks.hpp"
#include "dqm/io/atomic_file.hpp"
#include "dqm/io/input.hpp"

namespace dqm::io {

/// Parse one line (without its newline). `file` and `line` only name the place in errors.
capture::LandmarkFrame parseLandmarkLine(std::string_view text, const std::string& file = "<input>",
                                         std::size_t line = 1);
/// One line of the format, without the newline.
std::string formatLandmarkLine(const capture::LandmarkFrame& f);

/// A whole file's text (lines separated by '\n', optional '\r' before it).
std::vector<capture::LandmarkFrame> parseLandmarksJsonl(std::string_view text,
                                                        const std::string& file = "<input>");
std::vector<capture::LandmarkFrame> readLandmarksJsonl(const std::string& path);
void writeLandmarksJsonl(const std::string& path, std::span<const capture::LandmarkFrame> frames);

/// Streaming reader for long recordings: one frame at a time, same checks as readLandmarksJsonl.
/// `path` "-" reads standard input (a pipe, a FIFO and /dev/stdin are read like a file, once).
/// The input limits of io/input.hpp apply: a line longer than limits.max_line, or more than
/// limits.max_bytes in all, is a ParseError naming the limit and how to raise it (the reader
/// never holds more than one line).
class LandmarkJsonlReader {
 public:
  /// Throws ParseError(path, 0, "", "cannot open") when the file cannot be read.
  explicit LandmarkJsonlReader(const std::string& path,
                               const InputLimits& limits = InputLimits::fromEnvironment());
  /// The next frame, or nullopt at the end of the file.
  std::optional<capture::LandmarkFrame> next();
  std::size_t line() const { return line_; }  ///< line number of the last frame read
  std::uint64_t bytesRead() const { return bytes_; }  ///< bytes consumed so far (for progress)

 private:
  std::string path_;  ///< as named in errors ("<stdin>" for "-")
  std::unique_ptr<std::streambuf> in_;  ///< the file, or standard input's descriptor
  InputLimits limits_;
  std::uint64_t bytes_ = 0;  ///< read so far
  std::size_t line_ = 0;
  bool have_t_ = false;
  double last_t_ = 0;
};

/// Streaming writer (the tracker writes as it goes); each write() is one line, into a temporary
/// beside `path` (io/atomic_file.hpp) that close() renames over `path`: until then an earlier
/// file of that name stays as it was. Destroyed without close(): committed the same way on a
/// normal scope exit (errors then go unreported: call close()), discarded while an exception
/// unwinds (the earlier file kept, no fragment). Throws std::runtime_error when the file cannot
/// be opened or written, io::OutputBusy when another process writes `path`.
class LandmarkJsonlWriter {
 public:
  explicit LandmarkJsonlWriter(const std::string& path);
  ~LandmarkJsonlWriter();
  LandmarkJsonlWriter(const LandmarkJsonlWriter&) = delete;
  LandmarkJsonlWriter& operator=(const LandmarkJsonlWriter&) = delete;
  void write(const capture::LandmarkFrame& f);
  /// Flushes the lines written so far into the temporary.
  void flush();
  /// Flush, fsync and rename: the file appears under its name, whole. Throws on failure.
  void close();
  std::size_t count() const { return count_; }

 private:
  std::string path_;
  std::unique_ptr<AtomicFile> file_;
  int exceptions_ = 0;  // std::uncaught_exceptions() at construction
  std::size_t count_ = 0;
};

}  // namespace dqm::io
