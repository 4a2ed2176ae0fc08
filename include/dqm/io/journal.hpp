// dqmotion io: the crash-safe recording journal (design §6 "a recording survives a crash").
//
// While a recording is in progress everything it produces (landmark frames, poses, key positions,
// events) is appended to a journal file. After a crash (SIGKILL, power loss) replayJournal() gives
// back every complete record; a torn or corrupt final record is detected by its length and CRC and
// dropped, never misread.
//
// File layout (all integers and doubles LITTLE-ENDIAN; doubles IEEE-754 binary64):
//   file header, 16 bytes:  "DQMJOURN" | u32 version (=1) | u32 reserved (=0)
//   then records:           u32 magic 0x524A5144 ("DQJR") | u32 n = payload length | u8 type |
//                           n payload bytes | u32 CRC-32 of (the 4 length bytes, type, payload)
// The first record is always Meta (JSON text). Payloads by type:
//   Meta (1)          UTF-8 JSON object (JournalMeta below)
//   Frame (2)         f64 t | i64 frame | i32 width | i32 height | u8 parts (bit0 pose, bit1 left
//                     hand, bit2 right hand, bit3 pose world, bit4 left hand world, bit5 right
//                     hand world) | [pose: 33 x (x,y,z,visibility) f64] |
//                     [left: 21 x (x,y,z) f64] | [right: 21 x (x,y,z) f64] |
//                     [pose world: 33 x (x,y,z) f64] | [left world: 21 x (x,y,z) f64] |
//                     [right world: 21 x (x,y,z) f64]   (present parts only; the world landmarks
//                     are metres, capture/landmarks.hpp, so a recovered recording is placed in the
//                     camera frame C again. Journals written before bits 3-5 existed read as before)
//   Pose (3)          u32 stream | f64 t | i64 frame | 8 x f64 dual quaternion (Q1..Q4, Q0_1..Q0_4)
//   KeyPosition (4)   the same layout as Pose
//   Event (5)         f64 t | UTF-8 text (the rest of the payload), e.g. "drop 12" or "stop"
//   End (6)           empty: the writer closed the journal cleanly
// Dual quaternions are in dqmotion's storage order: scalar LAST (design §3).
//
// Durability: every record is serialised into a user-space buffer that is written to the file
// (one write(2) per batch, so a killed process loses at most the unwritten batch) whenever it is
// older than flush_interval, and the file is fdatasync'ed whenever it is dirty and sync_interval
// has passed (design §6: "flushed at least every second"). A background thread enforces both
// intervals even when no new records arrive.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "dqm/capture/landmarks.hpp"
#include "dqm/geometry/dual_quaternion.hpp"

namespace dqm::io {

/// CRC-32 (ISO 3309 / ITU-T V.42, reflected polynomial 0xEDB88320, as zlib's crc32()).
/// Pass a previous result as `crc` to continue a running checksum.
std::uint32_t crc32(std::span<const std::byte> data, std::uint32_t crc = 0);
std::uint32_t crc32(std::string_view data, std::uint32_t crc = 0);

/// What a journal records: enough to rebuild the capture it came from.
struct JournalMeta {
  std::string what = "capture";      ///< e.g. "capture", "key position capture", "joint capture"
  std::string mode;                  ///< capture mode, e.g. "spatial" / "planar"
  std::string body_part;             ///< e.g. "right hand", "limbs", "joints"
  std::vector<std::string> streams;  ///< names of the pose streams; Pose.stream indexes this list
  std::string source;                ///< source video / camera description
  double fps = 0;                    ///< nominal frame rate of the source (0 = unknown)
  int width = 0, height = 0;         ///< source image size in pixels
  std::string started;               ///< wall-clock start time, ISO 8601 UTC (the writer fills it)
  std::map<std::string, std::string> extra;  ///< anything else the capture needs (parameters)
};

/// One pose of a captured stream (or a key position), in W (design §3).
struct JournalPose {
  std::uint32_t stream = 0;  ///< index into JournalMeta::streams
  double t = 0;              ///< seconds, the frame's timestamp
  std::int64_t frame = 0;    ///< source frame number
  DualQuaternion pose;
};
struct JournalKeyPosition : JournalPose {};
struct JournalEvent {
  double t = 0;
  std::string text;
};

using JournalRecord =
    std::variant<capture::LandmarkFrame, JournalPose, JournalKeyPosition, JournalEvent>;

struct JournalOptions {
  /// Longest time a record may sit in the user-space buffer before it is written to the file.
  std::chrono::milliseconds flush_interval{200};
  /// Longest time written data may sit in the page cache before fdatasync (power-loss safety).
  std::chrono::milliseconds sync_interval{1000};
  /// Run the background flusher (otherwise intervals are only checked when a record is appended).
  bool background_flush = true;
  /// Overwrite an existing file (otherwise create() refuses to).
  bool overwrite = false;
};

/// Appends records to a journal. Thread-safe. Errors (disk full, I/O error) throw
/// std::system_error from the call that meets them (or the next append, for background errors).
class JournalWriter {
 public:
  /// Creates a new journal and writes its header and meta record (synced before returning).
  static JournalWriter create(const std::filesystem::path& path, JournalMeta meta,
                              JournalOptions options = {});
  /// Reopens a journal after a crash: replays it, truncates a torn/corrupt tail, and continues
  /// appending after the last good record. Throws ParseError if the file is not a journal.
  static JournalWriter resume(const std::filesystem::path& path, JournalOptions options = {});

  JournalWriter(JournalWriter&&) noexcept;
  JournalWriter& operator=(JournalWriter&&) noexcept;
  ~JournalWriter();  ///< close() if still open; errors are swallowed here (call close() to see them)

  void append(const capture::LandmarkFrame& frame);
  void append(const JournalPose& pose);
  void append(const JournalKeyPosition& key);
  void append(const JournalEvent& event);
  void append(const JournalRecord& record);

  /// Writes everything buffered to the file (write(2) only, no fdatasync).
  void flush();
  /// flush() and fdatasync.
  void sync();
  /// Writes the End record, syncs and closes. Idempotent.
  void close();

  bool isOpen() const;
  const std::filesystem::path& path() const;
  std::uint64_t recordsWritten() const;  ///< records appended through this writer (meta included)

 private:
  struct Impl;
  explicit JournalWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// How a journal ended.
enum class JournalTail {
  kClosed,   ///< an End record: the writer closed it cleanly
  kOpen,     ///< every byte is a complete record but there is no End record (process stopped)
  kTorn,     ///< the final record is incomplete (the writer died mid-write): it was dropped
  kCorrupt,  ///< a record failed its magic/CRC check: it and everything after it were dropped
};
const char* toString(JournalTail tail);

struct JournalReplay {
  JournalMeta meta;
  std::vector<JournalRecord> records;  ///< in file order, the meta and End records excluded
  JournalTail tail = JournalTail::kOpen;
  std::uint64_t valid_bytes = 0;    ///< length of the good prefix (header + complete records)
  std::uint64_t dropped_bytes = 0;  ///< bytes after it that were dropped
  std::string problem;              ///< what was wrong with the dropped tail (empty if nothing)

  // Convenience views, in file order.
  std::vector<capture::LandmarkFrame> frames() const;
  std::vector<JournalPose> poses(std::uint32_t stream) const;
  std::vector<JournalKeyPosition> keyPositions() const;
  std::vector<JournalEvent> events() const;
};

/// Replays a journal (read-only). Throws ParseError (naming the file and the record) if the file
/// is missing, is not a journal, lacks its meta record, or holds a record that passes its CRC but
/// cannot be decoded (a foreign or newer file, not crash damage). A torn or corrupt tail is NOT an
/// error: it is dropped and reported in `tail`, `dropped_bytes` and `problem`.
JournalReplay replayJournal(const std::filesystem::path& path);
/// The same over bytes already in memory (`name` is used in error messages).
JournalReplay replayJournalBytes(std::string_view bytes, const std::string& name = "<journal>");

}  // namespace dqm::io
