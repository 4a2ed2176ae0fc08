// dqmotion io: crash-safe recording journal. Layout and durability rules: journal.hpp.
#include "dqm/io/journal.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <ctime>
#include <exception>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <system_error>
#include <thread>

#include "dqm/io/error.hpp"

namespace dqm::io {

// ---------------------------------------------------------------------------------------------
// CRC-32, table-driven, reflected polynomial 0xEDB88320 (ISO 3309; the algorithm of zlib's crc32,
// "A Painless Guide to CRC Error Detection Algorithms", Williams 1993, §10 reflected table).
namespace {
constexpr std::array<std::uint32_t, 256> makeCrcTable() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t n = 0; n < 256; ++n) {
    std::uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[n] = c;
  }
  return t;
}
constexpr std::array<std::uint32_t, 256> kCrcTable = makeCrcTable();
}  // namespace

std::uint32_t crc32(std::span<const std::byte> data, std::uint32_t crc) {
  std::uint32_t c = crc ^ 0xFFFFFFFFu;
  for (std::byte b : data) c = kCrcTable[(c ^ std::to_integer<std::uint32_t>(b)) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::uint32_t crc32(std::string_view data, std::uint32_t crc) {
  return crc32(std::as_bytes(std::span<const char>(data.data(), data.size())), crc);
}

namespace {

constexpr char kFileMagic[8] = {'D', 'Q', 'M', 'J', 'O', 'U', 'R', 'N'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kFileHeaderSize = 16;
constexpr std::uint32_t kRecordMagic = 0x524A5144u;  // bytes "DQJR" little-endian
constexpr std::size_t kRecordHeaderSize = 9;         // magic, length, type
constexpr std::size_t kRecordOverhead = kRecordHeaderSize + 4;  // + CRC
constexpr std::uint32_t kMaxPayload = 16u << 20;  // no record is near this; larger = corrupt length
constexpr std::size_t kBufferLimit = 1u << 20;     // write out early when the buffer grows past this

enum class Type : std::uint8_t { kMeta = 1, kFrame = 2, kPose = 3, kKeyPosition = 4, kEvent = 5, kEnd = 6 };

constexpr std::size_t kPoseValues = 4 * capture::pose::kCount;
constexpr std::size_t kHandValues = 3 * capture::hand::kCount;
constexpr std::size_t kPoseWorldValues = 3 * capture::pose::kCount;
constexpr std::size_t kFrameFixed = 8 + 8 + 4 + 4 + 1;
constexpr std::size_t kPoseRecord = 4 + 8 + 8 + 8 * 8;

// ---- little-endian encoding ------------------------------------------------------------------
class Encoder {
 public:
  explicit Encoder(std::string& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
  }
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void i64(std::int64_t v) { u64(static_cast<std::uint64_t>(v)); }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  void bytes(std::string_view s) { out_.append(s); }

 private:
  std::string& out_;
};

std::uint32_t getU32(const char* p) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(static_cast<unsigned char>(p[i])) << (8 * i);
  return v;
}

class Decoder {
 public:
  explicit Decoder(std::string_view s) : s_(s) {}
  bool has(std::size_t n) const { return s_.size() - pos_ >= n; }
  std::size_t remaining() const { return s_.size() - pos_; }
  std::uint8_t u8() { need(1); return static_cast<std::uint8_t>(s_[pos_++]); }
  std::uint32_t u32() {
    need(4);
    const std::uint32_t v = getU32(s_.data() + pos_);
    pos_ += 4;
    return v;
  }
  std::uint64_t u64() {
    need(8);
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i)
      v |= static_cast<std::uint64_t>(static_cast<unsigned char>(s_[pos_ + static_cast<std::size_t>(i)])) << (8 * i);
    pos_ += 8;
    return v;
  }
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
  std::int64_t i64() { return static_cast<std::int64_t>(u64()); }
  double f64() {
    const double v = std::bit_cast<double>(u64());
    if (!std::isfinite(v)) throw std::runtime_error("non-finite number");
    return v;
  }
  std::string_view rest() {
    std::string_view r = s_.substr(pos_);
    pos_ = s_.size();
    return r;
  }

 private:
  void need(std::size_t n) const {
    if (!has(n)) throw std::runtime_error("payload too short");
  }
  std::string_view s_;
  std::size_t pos_ = 0;
};

void requireFinite(double v, const char* what) {
  if (!std::isfinite(v)) throw std::invalid_argument(std::string("journal: non-finite ") + what);
}

// ---- record payloads -------------------------------------------------------------------------
std::string metaJson(const JournalMeta& m) {
  nlohmann::json j;
  j["schema"] = "dqmotion-journal";
  j["version"] = kVersion;
  j["what"] = m.what;
  j["mode"] = m.mode;
  j["body_part"] = m.body_part;
  j["streams"] = m.streams;
  j["source"] = m.source;
  j["fps"] = m.fps;
  j["width"] = m.width;
  j["height"] = m.height;
  j["started"] = m.started;
  j["extra"] = m.extra;
  return j.dump();
}

JournalMeta parseMeta(std::string_view text) {
  // Throws std::runtime_error (wrapped into ParseError by the caller) on anything unexpected.
  nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) throw std::runtime_error("meta record is not a JSON object");
  auto str = [&](const char* k) {
    const auto it = j.find(k);
    if (it == j.end() || !it->is_string()) throw std::runtime_error(std::string("meta: missing string '") + k + "'");
    return it->get<std::string>();
  };
  auto integer = [&](const char* k) {
    const auto it = j.find(k);
    if (it == j.end() || !it->is_number_integer()) throw std::runtime_error(std::string("meta: missing integer '") + k + "'");
    const auto v = it->get<std::int64_t>();
    if (v < 0 || v > 1000000) throw std::runtime_error(std::string("meta: '") + k + "' out of range");
    return static_cast<int>(v);
  };
  if (str("schema") != "dqmotion-journal") throw std::runtime_error("meta: wrong schema");
  JournalMeta m;
  m.what = str("what");
  m.mode = str("mode");
  m.body_part = str("body_part");
  m.source = str("source");
  m.started = str("started");
  m.width = integer("width");
  m.height = integer("height");
  const auto fps = j.find("fps");
  if (fps == j.end() || !fps->is_number() || !std::isfinite(fps->get<double>()) || fps->get<double>() < 0)
    throw std::runtime_error("meta: bad 'fps'");
  m.fps = fps->get<double>();
  const auto streams = j.find("streams");
  if (streams == j.end() || !streams->is_array()) throw std::runtime_error("meta: missing 'streams'");
  for (const auto& s : *streams) {
    if (!s.is_string()) throw std::runtime_error("meta: stream name is not a string");
    m.streams.push_back(s.get<std::string>());
  }
  const auto extra = j.find("extra");
  if (extra == j.end() || !extra->is_object()) throw std::runtime_error("meta: missing 'extra'");
  for (const auto& [k, v] : extra->items()) {
    if (!v.is_string()) throw std::runtime_error("meta: extra value is not a string");
    m.extra[k] = v.get<std::string>();
  }
  return m;
}

void encodeFrame(Encoder& e, const capture::LandmarkFrame& f) {
  requireFinite(f.t, "frame time");
  e.f64(f.t);
  e.i64(f.frame);
  e.i32(f.width);
  e.i32(f.height);
  const std::uint8_t parts = static_cast<std::uint8_t>(
      (f.pose ? 1u : 0u) | (f.left_hand ? 2u : 0u) | (f.right_hand ? 4u : 0u) | (f.pose_world ? 8u : 0u) |
      (f.left_hand_world ? 16u : 0u) | (f.right_hand_world ? 32u : 0u));
  e.u8(parts);
  if (f.pose)
    for (const auto& l : *f.pose) {
      for (double v : {l.x, l.y, l.z, l.visibility}) {
        requireFinite(v, "pose landmark");
        e.f64(v);
      }
    }
  for (const auto* hand : {&f.left_hand, &f.right_hand})
    if (*hand)
      for (const auto& l : **hand)
        for (double v : {l.x, l.y, l.z}) {
          requireFinite(v, "hand landmark");
          e.f64(v);
        }
  // The world landmarks (metres; issue 12 item 5: a recovered capture is placed in C again).
  auto world = [&](const auto& w) {
    for (const auto& l : w)
      for (double v : {l.x, l.y, l.z}) {
        requireFinite(v, "world landmark");
        e.f64(v);
      }
  };
  if (f.pose_world) world(*f.pose_world);
  if (f.left_hand_world) world(*f.left_hand_world);
  if (f.right_hand_world) world(*f.right_hand_world);
}

capture::LandmarkFrame decodeFrame(Decoder& d) {
  capture::LandmarkFrame f;
  f.t = d.f64();
  f.frame = d.i64();
  f.width = d.i32();
  f.height = d.i32();
  const std::uint8_t parts = d.u8();
  if (parts & ~63u) throw std::runtime_error("unknown landmark parts flags");
  const std::size_t expect = ((parts & 1u) ? kPoseValues : 0) + ((parts & 2u) ? kHandValues : 0) +
                             ((parts & 4u) ? kHandValues : 0) + ((parts & 8u) ? kPoseWorldValues : 0) +
                             ((parts & 16u) ? kHandValues : 0) + ((parts & 32u) ? kHandValues : 0);
  if (d.remaining() != 8 * expect) throw std::runtime_error("frame payload has the wrong size");
  if (parts & 1u) {
    f.pose.emplace();
    for (auto& l : *f.pose) {
      l.x = d.f64();
      l.y = d.f64();
      l.z = d.f64();
      l.visibility = d.f64();
    }
  }
  for (auto [bit, hand] : {std::pair{2u, &f.left_hand}, std::pair{4u, &f.right_hand}})
    if (parts & bit) {
      hand->emplace();
      for (auto& l : **hand) {
        l.x = d.f64();
        l.y = d.f64();
        l.z = d.f64();
      }
    }
  auto world = [&](auto& w) {
    for (auto& l : w) {
      l.x = d.f64();
      l.y = d.f64();
      l.z = d.f64();
    }
  };
  if (parts & 8u) world(f.pose_world.emplace());
  if (parts & 16u) world(f.left_hand_world.emplace());
  if (parts & 32u) world(f.right_hand_world.emplace());
  return f;
}

void encodePose(Encoder& e, const JournalPose& p) {
  requireFinite(p.t, "pose time");
  e.u32(p.stream);
  e.f64(p.t);
  e.i64(p.frame);
  for (double v : p.pose.array()) {
    requireFinite(v, "dual quaternion");
    e.f64(v);
  }
}

JournalPose decodePose(Decoder& d) {
  if (d.remaining() != kPoseRecord) throw std::runtime_error("pose payload has the wrong size");
  JournalPose p;
  p.stream = d.u32();
  p.t = d.f64();
  p.frame = d.i64();
  std::array<double, 8> a{};
  for (double& v : a) v = d.f64();
  p.pose = DualQuaternion::fromArray(a);
  return p;
}

/// One complete framed record: magic, length, type, payload, CRC(length, type, payload).
void frameRecord(std::string& out, Type type, const std::string& payload) {
  Encoder e(out);
  e.u32(kRecordMagic);
  const std::size_t crcStart = out.size();
  e.u32(static_cast<std::uint32_t>(payload.size()));
  e.u8(static_cast<std::uint8_t>(type));
  e.bytes(payload);
  const std::uint32_t crc = crc32(std::string_view(out).substr(crcStart));
  e.u32(crc);
}

std::string encodeRecord(const JournalRecord& r, Type& type) {
  std::string payload;
  Encoder e(payload);
  std::visit(
      [&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, capture::LandmarkFrame>) {
          type = Type::kFrame;
          encodeFrame(e, v);
        } else if constexpr (std::is_same_v<T, JournalKeyPosition>) {
          type = Type::kKeyPosition;
          encodePose(e, v);
        } else if constexpr (std::is_same_v<T, JournalPose>) {
          type = Type::kPose;
          encodePose(e, v);
        } else {
          type = Type::kEvent;
          requireFinite(v.t, "event time");
          e.f64(v.t);
          e.bytes(v.text);
        }
      },
      r);
  return payload;
}

std::string isoNowUtc() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

[[noreturn]] void throwErrno(const std::string& what) {
  throw std::system_error(errno, std::generic_category(), what);
}

void writeAll(int fd, std::string_view data, const std::string& path) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      throwErrno("journal: write " + path);
    }
    data.remove_prefix(static_cast<std::size_t>(n));
  }
}

void syncDirectory(const std::filesystem::path& file) {
  // Make the new directory entry durable too (a synced file whose name is lost is lost).
  const auto dir = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    (void)::fsync(fd);
    ::close(fd);
  }
}

// ---- replay ------------------------------------------------------------------------------------
/// A byte source for replay: a file streamed in pieces, or bytes in memory.
struct Source {
  virtual ~Source() = default;
  /// Reads up to n bytes into out (replacing its content); returns the count read.
  virtual std::size_t read(std::string& out, std::size_t n) = 0;
};
struct MemorySource final : Source {
  explicit MemorySource(std::string_view b) : bytes(b) {}
  std::size_t read(std::string& out, std::size_t n) override {
    const std::size_t k = std::min(n, bytes.size() - pos);
    out.assign(bytes.data() + pos, k);
    pos += k;
    return k;
  }
  std::string_view bytes;
  std::size_t pos = 0;
};
struct FileSource final : Source {
  explicit FileSource(std::ifstream& f) : in(f) {}
  std::size_t read(std::string& out, std::size_t n) override {
    out.resize(n);
    in.read(out.data(), static_cast<std::streamsize>(n));
    const auto k = static_cast<std::size_t>(in.gcount());
    out.resize(k);
    return k;
  }
  std::ifstream& in;
};

struct ReplayState {
  JournalReplay result;
  std::uint64_t end_record_offset = 0;  // where the final End record starts (tail == Closed)
};

ReplayState replay(Source& src, const std::string& name) {
  ReplayState st;
  JournalReplay& r = st.result;
  std::string head;
  if (src.read(head, kFileHeaderSize) < kFileHeaderSize || std::memcmp(head.data(), kFileMagic, 8) != 0)
    throw ParseError(name, 0, "header", "not a dqmotion journal (bad or missing file header)");
  const std::uint32_t version = getU32(head.data() + 8);
  if (version != kVersion)
    throw ParseError(name, 0, "version", "unsupported journal version " + std::to_string(version));

  std::uint64_t offset = kFileHeaderSize;
  std::uint64_t index = 0;  // records seen, meta included
  bool haveMeta = false;
  bool closed = false;
  std::string hdr, body;
  auto fail = [&](JournalTail tail, std::string problem, std::uint64_t dropped) {
    r.tail = tail;
    r.problem = std::move(problem);
    r.dropped_bytes = dropped;
  };
  for (;;) {
    const std::size_t got = src.read(hdr, kRecordHeaderSize);
    if (got == 0) break;
    const std::string at = "record " + std::to_string(index + 1) + " at byte " + std::to_string(offset);
    if (got < kRecordHeaderSize) {
      fail(JournalTail::kTorn, at + ": incomplete record header", got);
      break;
    }
    const std::uint32_t magic = getU32(hdr.data());
    const std::uint32_t length = getU32(hdr.data() + 4);
    if (magic != kRecordMagic || length > kMaxPayload) {
      std::string rest;
      std::uint64_t dropped = got;
      while (std::size_t k = src.read(rest, 1u << 16)) dropped += k;
      fail(JournalTail::kCorrupt, at + (magic != kRecordMagic ? ": bad record magic" : ": implausible record length"),
           dropped);
      break;
    }
    const std::size_t want = std::size_t{length} + 4;
    const std::size_t gotBody = src.read(body, want);
    if (gotBody < want) {
      fail(JournalTail::kTorn, at + ": incomplete record (" + std::to_string(kRecordHeaderSize + gotBody) + " of " +
                                  std::to_string(kRecordOverhead + length) + " bytes)",
           got + gotBody);
      break;
    }
    std::uint32_t crc = crc32(std::string_view(hdr).substr(4));
    crc = crc32(std::string_view(body).substr(0, length), crc);
    if (crc != getU32(body.data() + length)) {
      std::string rest;
      std::uint64_t dropped = got + gotBody;
      while (std::size_t k = src.read(rest, 1u << 16)) dropped += k;
      fail(JournalTail::kCorrupt, at + ": CRC mismatch", dropped);
      break;
    }
    // A complete record whose checksum holds: it must decode, or the file is not ours.
    const auto type = static_cast<Type>(static_cast<std::uint8_t>(hdr[8]));
    Decoder d(std::string_view(body).substr(0, length));
    try {
      if (index == 0 && type != Type::kMeta) throw std::runtime_error("the first record is not the meta record");
      if (index > 0 && type == Type::kMeta) throw std::runtime_error("a second meta record");
      if (type != Type::kEnd) closed = false;
      switch (type) {
        case Type::kMeta:
          r.meta = parseMeta(d.rest());
          haveMeta = true;
          break;
        case Type::kFrame:
          r.records.emplace_back(decodeFrame(d));
          break;
        case Type::kPose:
          r.records.emplace_back(decodePose(d));
          break;
        case Type::kKeyPosition: {
          JournalKeyPosition k;
          static_cast<JournalPose&>(k) = decodePose(d);
          r.records.emplace_back(k);
          break;
        }
        case Type::kEvent: {
          JournalEvent ev;
          ev.t = d.f64();
          ev.text = std::string(d.rest());
          r.records.emplace_back(std::move(ev));
          break;
        }
        case Type::kEnd:
          if (length != 0) throw std::runtime_error("End record with a payload");
          closed = true;
          st.end_record_offset = offset;
          break;
        default:
          throw std::runtime_error("unknown record type " + std::to_string(static_cast<int>(type)));
      }
      if (type == Type::kPose || type == Type::kKeyPosition) {
        const std::uint32_t stream = std::visit(
            [](const auto& v) -> std::uint32_t {
              if constexpr (std::is_base_of_v<JournalPose, std::decay_t<decltype(v)>>) return v.stream;
              else return 0;
            },
            r.records.back());
        if (!r.meta.streams.empty() && stream >= r.meta.streams.size())
          throw std::runtime_error("pose stream index " + std::to_string(stream) + " beyond the meta's streams");
      }
    } catch (const ParseError&) {
      throw;
    } catch (const std::exception& e) {
      throw ParseError(name, 0, "record " + std::to_string(index + 1),
                       "at byte " + std::to_string(offset) + ": " + e.what());
    }
    offset += kRecordOverhead + length;
    ++index;
  }
  if (!haveMeta)
    throw ParseError(name, 0, "meta", "no meta record (the journal was cut off when it was created)" +
                                          (r.problem.empty() ? std::string() : ": " + r.problem));
  r.valid_bytes = offset;
  if (r.problem.empty()) r.tail = closed ? JournalTail::kClosed : JournalTail::kOpen;
  return st;
}

ReplayState replayFile(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw ParseError(path.string(), 0, "", "cannot open journal");
  FileSource src(f);
  return replay(src, path.string());
}

}  // namespace

const char* toString(JournalTail tail) {
  switch (tail) {
    case JournalTail::kClosed: return "closed";
    case JournalTail::kOpen: return "open";
    case JournalTail::kTorn: return "torn";
    case JournalTail::kCorrupt: return "corrupt";
  }
  return "?";
}

// ---- writer ----------------------------------------------------------------------------------
struct JournalWriter::Impl {
  using Clock = std::chrono::steady_clock;
  std::filesystem::path path;
  JournalOptions opts;
  int fd = -1;
  mutable std::mutex m;
  std::condition_variable cv;
  std::string buffer;
  Clock::time_point oldest{};     // when the oldest buffered record was appended
  Clock::time_point last_sync{};  // when the file was last fdatasync'ed
  bool dirty = false;             // written to the file since the last sync
  bool stop = false;
  bool open = false;
  std::exception_ptr bg_error;
  std::uint64_t records = 0;
  std::size_t stream_count = 0;  // from the meta; 0 = streams not named, any index accepted
  std::thread flusher;

  void flushLocked() {
    if (buffer.empty()) return;
    writeAll(fd, buffer, path.string());
    buffer.clear();
    dirty = true;
  }
  void syncLocked() {
    flushLocked();
    if (!dirty) return;
    if (::fdatasync(fd) != 0) throwErrno("journal: fdatasync " + path.string());
    dirty = false;
    last_sync = Clock::now();
  }
  void maybeFlushLocked(Clock::time_point now) {
    if (!buffer.empty() && (buffer.size() >= kBufferLimit || now - oldest >= opts.flush_interval)) flushLocked();
  }
  void startFlusher() {
    if (!opts.background_flush) return;
    const auto tick = std::max<std::chrono::milliseconds>(
        std::chrono::milliseconds(5), std::min(opts.flush_interval, opts.sync_interval) / 2);
    flusher = std::thread([this, tick] {
      std::unique_lock lock(m);
      while (!stop) {
        cv.wait_for(lock, tick);
        if (stop) break;
        try {
          const auto now = Clock::now();
          maybeFlushLocked(now);
          if (dirty && now - last_sync >= opts.sync_interval) {
            // Sync without holding the lock, so appends never wait for the disk.
            dirty = false;
            last_sync = now;
            lock.unlock();
            const int rc = ::fdatasync(fd);
            const int err = errno;
            lock.lock();
            if (rc != 0) {
              dirty = true;
              throw std::system_error(err, std::generic_category(), "journal: fdatasync " + path.string());
            }
          }
        } catch (...) {
          if (!bg_error) bg_error = std::current_exception();
        }
      }
    });
  }
  void appendLocked(Type type, const std::string& payload) {
    if (bg_error) std::rethrow_exception(bg_error);
    if (!open) throw std::logic_error("journal: append after close");
    const auto now = Clock::now();
    if (buffer.empty()) oldest = now;
    frameRecord(buffer, type, payload);
    ++records;
    maybeFlushLocked(now);
    if (!opts.background_flush && dirty && now - last_sync >= opts.sync_interval) syncLocked();
  }
  void closeNow() {
    if (!open) return;
    {
      std::lock_guard lock(m);
      stop = true;
    }
    cv.notify_all();
    if (flusher.joinable()) flusher.join();
    std::lock_guard lock(m);
    open = false;
    try {
      frameRecord(buffer, Type::kEnd, {});
      ++records;
      syncLocked();
    } catch (...) {
      ::close(fd);
      fd = -1;
      throw;
    }
    const int rc = ::close(fd);
    fd = -1;
    if (rc != 0) throwErrno("journal: close " + path.string());
    if (bg_error) std::rethrow_exception(bg_error);
  }
};

namespace {
void checkStream(std::size_t count, std::uint32_t stream) {
  if (count != 0 && stream >= count)
    throw std::invalid_argument("journal: pose stream " + std::to_string(stream) + " is not named in the meta");
}
}  // namespace

JournalWriter::JournalWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
JournalWriter::JournalWriter(JournalWriter&&) noexcept = default;
JournalWriter& JournalWriter::operator=(JournalWriter&& other) noexcept {
  if (this != &other) {
    if (impl_) {
      try {
        impl_->closeNow();
      } catch (...) {
      }
    }
    impl_ = std::move(other.impl_);
  }
  return *this;
}
JournalWriter::~JournalWriter() {
  if (!impl_) return;
  try {
    impl_->closeNow();
  } catch (...) {
    // Destructors must not throw; call close() to see the error.
  }
}

JournalWriter JournalWriter::create(const std::filesystem::path& path, JournalMeta meta, JournalOptions options) {
  if (meta.started.empty()) meta.started = isoNowUtc();
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->opts = options;
  impl->stream_count = meta.streams.size();
  const int flags = O_WRONLY | O_CREAT | O_CLOEXEC | (options.overwrite ? O_TRUNC : O_EXCL);
  impl->fd = ::open(path.c_str(), flags, 0644);
  if (impl->fd < 0) throwErrno("journal: create " + path.string());
  std::string head(kFileMagic, 8);
  Encoder e(head);
  e.u32(kVersion);
  e.u32(0);
  frameRecord(head, Type::kMeta, metaJson(meta));
  impl->open = true;
  impl->records = 1;
  try {
    writeAll(impl->fd, head, path.string());
    if (::fdatasync(impl->fd) != 0) throwErrno("journal: fdatasync " + path.string());
  } catch (...) {
    ::close(impl->fd);
    throw;
  }
  syncDirectory(path);
  impl->last_sync = Impl::Clock::now();
  impl->startFlusher();
  return JournalWriter(std::move(impl));
}

JournalWriter JournalWriter::resume(const std::filesystem::path& path, JournalOptions options) {
  const ReplayState st = replayFile(path);
  std::uint64_t keep = st.result.valid_bytes;
  if (st.result.tail == JournalTail::kClosed) keep = st.end_record_offset;  // reopen: drop the End mark
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->opts = options;
  impl->stream_count = st.result.meta.streams.size();
  impl->fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (impl->fd < 0) throwErrno("journal: open " + path.string());
  if (::ftruncate(impl->fd, static_cast<off_t>(keep)) != 0 ||
      ::lseek(impl->fd, static_cast<off_t>(keep), SEEK_SET) < 0 || ::fdatasync(impl->fd) != 0) {
    const int err = errno;
    ::close(impl->fd);
    throw std::system_error(err, std::generic_category(), "journal: truncate " + path.string());
  }
  impl->open = true;
  impl->last_sync = Impl::Clock::now();
  impl->startFlusher();
  return JournalWriter(std::move(impl));
}

void JournalWriter::append(const JournalRecord& record) {
  if (const auto* p = std::get_if<JournalPose>(&record)) checkStream(impl_->stream_count, p->stream);
  if (const auto* k = std::get_if<JournalKeyPosition>(&record)) checkStream(impl_->stream_count, k->stream);
  Type type{};
  const std::string payload = encodeRecord(record, type);
  std::lock_guard lock(impl_->m);
  impl_->appendLocked(type, payload);
}
void JournalWriter::append(const capture::LandmarkFrame& frame) {
  std::string payload;
  Encoder e(payload);
  encodeFrame(e, frame);
  std::lock_guard lock(impl_->m);
  impl_->appendLocked(Type::kFrame, payload);
}
void JournalWriter::append(const JournalPose& pose) { append(JournalRecord(pose)); }
void JournalWriter::append(const JournalKeyPosition& key) { append(JournalRecord(key)); }
void JournalWriter::append(const JournalEvent& event) { append(JournalRecord(event)); }

void JournalWriter::flush() {
  std::lock_guard lock(impl_->m);
  if (impl_->bg_error) std::rethrow_exception(impl_->bg_error);
  if (impl_->open) impl_->flushLocked();
}
void JournalWriter::sync() {
  std::lock_guard lock(impl_->m);
  if (impl_->bg_error) std::rethrow_exception(impl_->bg_error);
  if (impl_->open) impl_->syncLocked();
}
void JournalWriter::close() {
  if (impl_) impl_->closeNow();
}
bool JournalWriter::isOpen() const {
  if (!impl_) return false;
  std::lock_guard lock(impl_->m);
  return impl_->open;
}
const std::filesystem::path& JournalWriter::path() const { return impl_->path; }
std::uint64_t JournalWriter::recordsWritten() const {
  std::lock_guard lock(impl_->m);
  return impl_->records;
}

// ---- replay API --------------------------------------------------------------------------------
JournalReplay replayJournal(const std::filesystem::path& path) { return replayFile(path).result; }

JournalReplay replayJournalBytes(std::string_view bytes, const std::string& name) {
  MemorySource src(bytes);
  return replay(src, name).result;
}

std::vector<capture::LandmarkFrame> JournalReplay::frames() const {
  std::vector<capture::LandmarkFrame> out;
  for (const auto& r : records)
    if (const auto* f = std::get_if<capture::LandmarkFrame>(&r)) out.push_back(*f);
  return out;
}
std::vector<JournalPose> JournalReplay::poses(std::uint32_t stream) const {
  std::vector<JournalPose> out;
  for (const auto& r : records)
    if (const auto* p = std::get_if<JournalPose>(&r); p && p->stream == stream) out.push_back(*p);
  return out;
}
std::vector<JournalKeyPosition> JournalReplay::keyPositions() const {
  std::vector<JournalKeyPosition> out;
  for (const auto& r : records)
    if (const auto* k = std::get_if<JournalKeyPosition>(&r)) out.push_back(*k);
  return out;
}
std::vector<JournalEvent> JournalReplay::events() const {
  std::vector<JournalEvent> out;
  for (const auto& r : records)
    if (const auto* e = std::get_if<JournalEvent>(&r)) out.push_back(*e);
  return out;
}

}  // namespace dqm::io
