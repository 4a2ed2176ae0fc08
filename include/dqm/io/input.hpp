// dqmotion io: an input is read ONCE, as a stream, within stated limits (issue 19 item 5).
//
//   const io::InputText in = io::readInput(path);           // "-" = standard input
//   ... in.format, in.text ...                              // parse from the buffer
//
// Every command that reads poses opens its input exactly once: the bytes are read into memory
// (a regular file in one go, of its known size; a pipe, FIFO, /dev/stdin or `-` in chunks until
// its end), the format is decided from the first 64 KiB, and the readers parse that buffer. So
// `dqmotion design <(cat keys.csv)`, `... /dev/stdin < keys.csv` and a named FIFO work like a
// file.
//
// The format, in this order: the one asked for (`--format`, formatFromName below); else the
// content's first bytes (formats.hpp's rules); else the name's extension (.csv pose CSV, .txt
// seed .txt, .trc TRC, .jsonl landmark JSONL, .json session JSON), so that reader names what is
// wrong. Content that holds no poses (video, image) or that no rule recognises is not read on:
// `text` then holds only the first bytes and `complete` is false (the caller's error needs no
// more: `design /dev/zero` stops at once).
//
// Limits (stated in README.md), each refused with one ParseError naming the input, the limit and
// how to raise it (the CLI exits 2, as for any bad input):
//   input size   2 GiB  (DQMOTION_MAX_INPUT_BYTES)
//   line length  1 MiB  (DQMOTION_MAX_LINE_BYTES) for the line-based formats; a session JSON is
//                       one JSON document (it may be written on one line) and has only the size
//                       limit
// The variables take a number of bytes with an optional K, M or G suffix (KiB, MiB, GiB), e.g.
// DQMOTION_MAX_INPUT_BYTES=8G. Streaming readers (LandmarkJsonlReader) apply the same limits.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "dqm/io/formats.hpp"

namespace dqm::io {

inline constexpr std::uint64_t kDefaultMaxInputBytes = std::uint64_t{2} << 30;  // 2 GiB
inline constexpr std::uint64_t kDefaultMaxLineBytes = std::uint64_t{1} << 20;   // 1 MiB
inline constexpr const char* kMaxInputBytesVar = "DQMOTION_MAX_INPUT_BYTES";
inline constexpr const char* kMaxLineBytesVar = "DQMOTION_MAX_LINE_BYTES";

struct InputLimits {
  std::uint64_t max_bytes = kDefaultMaxInputBytes;  ///< the whole input
  std::uint64_t max_line = kDefaultMaxLineBytes;    ///< one line, without its '\n'
  /// The defaults, replaced by DQMOTION_MAX_INPUT_BYTES / DQMOTION_MAX_LINE_BYTES when set.
  /// Throws std::invalid_argument naming a variable whose value is not a size.
  static InputLimits fromEnvironment();
};

/// "123", "64K", "8M", "2G" (K/M/G binary; an optional trailing "B" or "iB") -> bytes (>= 1);
/// throws std::invalid_argument for anything else.
std::uint64_t parseByteSize(const std::string& text);
/// "2 GiB", "1 MiB", "100 bytes" (the unit that divides the value exactly).
std::string describeBytes(std::uint64_t bytes);

/// The ParseError for an input over the size limit ("<name>: input larger than the limit of
/// 2 GiB (2147483648 bytes); set DQMOTION_MAX_INPUT_BYTES (e.g. =4G) to raise it").
[[noreturn]] void throwInputTooLarge(const std::string& name, std::uint64_t limit);
/// The ParseError for a line over the line limit (names the line number).
[[noreturn]] void throwLineTooLong(const std::string& name, std::size_t line, std::uint64_t limit);

/// True for "-", the name of standard input.
bool isStdinName(const std::filesystem::path& path);
/// How an input is named in messages: "<stdin>" for "-", else the path as given.
std::string inputName(const std::filesystem::path& path);

/// A format named on the command line (`--format`): csv (pose CSV), paper-table, jsonl (landmark
/// JSONL), json (session JSON), txt (seed .txt), trc (OpenSim TRC); case-insensitive. "auto" or
/// "" is Unknown (detect). Throws std::invalid_argument for another name.
FileFormat formatFromName(const std::string& name);
/// The names formatFromName accepts, for help texts: "auto, csv, paper-table, jsonl, json, txt, trc".
const char* formatNames();
/// The input format of a name's extension (as above); Unknown for none.
FileFormat inputFormatFromExtension(const std::filesystem::path& path);

struct InputText {
  std::string name;  ///< inputName(path): names the input in errors
  std::filesystem::path path;  ///< as given
  std::string text;  ///< the content (only its first bytes when !complete)
  FileFormat format = FileFormat::kUnknown;
  bool complete = true;   ///< false: reading stopped after the first bytes (see the file comment)
  bool regular = false;   ///< a regular file (it could be opened again by name)
};

/// Read `path` ("-" = standard input) once, within `limits`; `format` Unknown = decide (see the
/// file comment). Throws ParseError(name, 0, "", "cannot open file (...)") when it cannot be
/// opened, "is a folder", and the limit errors above.
InputText readInput(const std::filesystem::path& path, FileFormat format = FileFormat::kUnknown,
                    const InputLimits& limits = InputLimits::fromEnvironment());

}  // namespace dqm::io
