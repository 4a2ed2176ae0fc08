// dqmotion io: reading an input once, within stated limits. Rules: input.hpp.
#include "dqm/io/input.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <vector>

#include "dqm/io/error.hpp"
#include "dqm/io/text.hpp"

namespace dqm::io {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kHeadBytes = 64 * 1024;  // what format detection looks at (formats.hpp)
constexpr std::size_t kChunk = 256 * 1024;

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// "4G", "512M", "64K" or the number: the shortest form parseByteSize reads back.
std::string suffixForm(std::uint64_t b) {
  if (b && b % (std::uint64_t{1} << 30) == 0) return std::to_string(b >> 30) + "G";
  if (b && b % (std::uint64_t{1} << 20) == 0) return std::to_string(b >> 20) + "M";
  if (b && b % (std::uint64_t{1} << 10) == 0) return std::to_string(b >> 10) + "K";
  return std::to_string(b);
}

std::uint64_t fromVariable(const char* var, std::uint64_t fallback) {
  const char* v = std::getenv(var);
  if (!v || !*v) return fallback;
  try {
    return parseByteSize(v);
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument(std::string(var) + "='" + excerpt(v) +
                                "' is not a size in bytes (e.g. 4G, 512M, 64K or 1048576)");
  }
}

/// Closes a descriptor this reader opened (never standard input).
struct Descriptor {
  int fd = -1;
  bool own = false;
  ~Descriptor() {
    if (own && fd >= 0) ::close(fd);
  }
};

}  // namespace

std::uint64_t parseByteSize(const std::string& text) {
  const std::string s(trim(text));
  std::size_t i = 0;
  std::uint64_t v = 0;
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
  for (; i < s.size() && std::isdigit(static_cast<unsigned char>(s[i])); ++i) {
    const std::uint64_t d = static_cast<std::uint64_t>(s[i] - '0');
    if (v > (kMax - d) / 10) throw std::invalid_argument("size too large: " + s);
    v = v * 10 + d;
  }
  if (i == 0) throw std::invalid_argument("not a size: " + s);
  const std::string unit = lower(std::string(trim(std::string_view(s).substr(i))));
  int shift = 0;
  if (unit.empty() || unit == "b")
    shift = 0;
  else if (unit == "k" || unit == "kb" || unit == "kib")
    shift = 10;
  else if (unit == "m" || unit == "mb" || unit == "mib")
    shift = 20;
  else if (unit == "g" || unit == "gb" || unit == "gib")
    shift = 30;
  else
    throw std::invalid_argument("unknown unit in size: " + s);
  if (v > (kMax >> shift)) throw std::invalid_argument("size too large: " + s);
  v <<= shift;
  if (v == 0) throw std::invalid_argument("a size must be at least 1 byte: " + s);
  return v;
}

std::string describeBytes(std::uint64_t b) {
  if (b && b % (std::uint64_t{1} << 30) == 0) return std::to_string(b >> 30) + " GiB";
  if (b && b % (std::uint64_t{1} << 20) == 0) return std::to_string(b >> 20) + " MiB";
  if (b && b % (std::uint64_t{1} << 10) == 0) return std::to_string(b >> 10) + " KiB";
  return std::to_string(b) + (b == 1 ? " byte" : " bytes");
}

InputLimits InputLimits::fromEnvironment() {
  InputLimits l;
  l.max_bytes = fromVariable(kMaxInputBytesVar, l.max_bytes);
  l.max_line = fromVariable(kMaxLineBytesVar, l.max_line);
  return l;
}

namespace {
/// "2 GiB (2147483648 bytes)", or "100 bytes".
std::string limitText(std::uint64_t limit) {
  const std::string d = describeBytes(limit);
  return d.ends_with("byte") || d.ends_with("bytes") ? d : d + " (" + std::to_string(limit) + " bytes)";
}
}  // namespace

void throwInputTooLarge(const std::string& name, std::uint64_t limit) {
  throw ParseError(name, 0, "",
                   "input larger than the limit of " + limitText(limit) + "; set " + kMaxInputBytesVar +
                       " to raise it (e.g. " + kMaxInputBytesVar + "=" + suffixForm(limit * 2) + ")");
}

void throwLineTooLong(const std::string& name, std::size_t line, std::uint64_t limit) {
  throw ParseError(name, line, "",
                   "line longer than the limit of " + limitText(limit) + "; set " + kMaxLineBytesVar +
                       " to raise it (e.g. " + kMaxLineBytesVar + "=" + suffixForm(limit * 2) + ")");
}

bool isStdinName(const fs::path& path) { return path.native() == "-"; }

std::string inputName(const fs::path& path) { return isStdinName(path) ? "<stdin>" : path.string(); }

FileFormat formatFromName(const std::string& name) {
  const std::string n = lower(name);
  if (n.empty() || n == "auto") return FileFormat::kUnknown;
  if (n == "csv") return FileFormat::kPoseCsv;
  if (n == "paper-table") return FileFormat::kPaperTable;
  if (n == "jsonl") return FileFormat::kLandmarksJsonl;
  if (n == "json") return FileFormat::kSessionJson;
  if (n == "txt") return FileFormat::kSeedTxt;
  if (n == "trc") return FileFormat::kTrc;
  throw std::invalid_argument("unknown format '" + name + "' (one of " + formatNames() + ")");
}

const char* formatNames() { return "auto, csv, paper-table, jsonl, json, txt, trc"; }

FileFormat inputFormatFromExtension(const fs::path& path) {
  switch (outputFormatFromExtension(path)) {
    case FileFormat::kPoseCsv: return FileFormat::kPoseCsv;
    case FileFormat::kSeedTxt: return FileFormat::kSeedTxt;
    case FileFormat::kTrc: return FileFormat::kTrc;
    case FileFormat::kLandmarksJsonl: return FileFormat::kLandmarksJsonl;
    case FileFormat::kSessionJson: return FileFormat::kSessionJson;
    default: return FileFormat::kUnknown;
  }
}

InputText readInput(const fs::path& path, FileFormat format, const InputLimits& limits) {
  InputText in;
  in.path = path;
  in.name = inputName(path);
  Descriptor d;
  if (isStdinName(path)) {
    d.fd = STDIN_FILENO;
  } else {
    d.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);  // the one open of this input
    if (d.fd < 0) {
      const int e = errno;
      throw ParseError(in.name, 0, "", std::string("cannot open file (") + std::strerror(e) + ")");
    }
    d.own = true;
  }
  struct stat st {};
  if (::fstat(d.fd, &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw ParseError(in.name, 0, "", "is a folder, not a file");
    in.regular = S_ISREG(st.st_mode);
    if (in.regular) {  // the fast path: the size is known before reading
      const auto size = static_cast<std::uint64_t>(st.st_size);
      if (size > limits.max_bytes) throwInputTooLarge(in.name, limits.max_bytes);
      in.text.reserve(static_cast<std::size_t>(size));
    }
  }

  bool decided = false, checkLines = false;
  std::size_t scanned = 0, lineStart = 0, lineNo = 1;
  auto scanLines = [&] {  // the lines completed since the last call, and the one still open
    while (scanned < in.text.size()) {
      const void* p = std::memchr(in.text.data() + scanned, '\n', in.text.size() - scanned);
      if (!p) {
        scanned = in.text.size();
        break;
      }
      const std::size_t nl = static_cast<std::size_t>(static_cast<const char*>(p) - in.text.data());
      if (nl - lineStart > limits.max_line) throwLineTooLong(in.name, lineNo, limits.max_line);
      lineStart = scanned = nl + 1;
      ++lineNo;
    }
    if (in.text.size() - lineStart > limits.max_line) throwLineTooLong(in.name, lineNo, limits.max_line);
  };
  // returns false when reading stops here (content that holds no poses, or is not recognised)
  auto decide = [&]() -> bool {
    decided = true;
    if (format != FileFormat::kUnknown) {
      in.format = format;
    } else {
      in.format = detectFormat(in.text.size() > kHeadBytes ? in.text.substr(0, kHeadBytes) : in.text);
      if (in.format == FileFormat::kUnknown) in.format = inputFormatFromExtension(path);
      if (in.format == FileFormat::kUnknown || in.format == FileFormat::kVideo ||
          in.format == FileFormat::kImage) {
        in.complete = false;
        return false;
      }
    }
    // a session JSON is one JSON document (possibly one line): only the size limit applies
    checkLines = in.format != FileFormat::kSessionJson;
    return true;
  };

  std::vector<char> buf(kChunk);
  for (;;) {
    const ssize_t n = ::read(d.fd, buf.data(), buf.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      throw ParseError(in.name, 0, "", std::string("read error (") + std::strerror(e) + ")");
    }
    if (n == 0) break;
    if (in.text.size() + static_cast<std::uint64_t>(n) > limits.max_bytes)
      throwInputTooLarge(in.name, limits.max_bytes);
    in.text.append(buf.data(), static_cast<std::size_t>(n));
    if (!decided && in.text.size() >= kHeadBytes && !decide()) return in;
    if (checkLines) scanLines();
  }
  if (!decided && !decide()) return in;
  if (checkLines) scanLines();
  return in;
}

}  // namespace dqm::io
