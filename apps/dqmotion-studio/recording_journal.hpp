// dqmotion-studio: the crash journal of the studio's recordings (io/journal.hpp). Where it is kept,
// the one written while recording (every landmark frame, then the poses and key positions the
// recorder says it added from it), an unfinished one found there (a crash, a kill, a quit while
// recording) to recover or discard, and a recovered recording's journal, kept until its capture is
// saved or exported. Nothing here throws on a failing disk while recording: the journal ends,
// and the message passed in says so; the recording goes on in memory.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "dqm/capture/recorder.hpp"
#include "dqm/io/journal.hpp"

namespace dqm::studio {

class RecordingJournal {
 public:
  /// A journal the studio did not finish.
  struct Recovery {
    std::filesystem::path path;
    bool readable = true;       ///< false: not a journal / unreadable; it can only be discarded
    std::string problem;        ///< why not readable, or what was dropped from its tail
    std::string what, source, started, tail;  ///< meta; tail = io::toString(JournalTail)
    std::size_t frames = 0, poses = 0, keys = 0;
    double seconds = 0;         ///< source time the journal covers
    std::string describe() const;
  };

  RecordingJournal();
  ~RecordingJournal();
  /// Where the studio keeps it by default (Controller::defaultJournalPath() says the rule).
  static std::filesystem::path defaultPath();

  /// Journal recordings to `path` ("" = none) and look there for an unfinished one (pending()).
  void setPath(std::filesystem::path path);
  const std::filesystem::path& path() const { return path_; }
  /// True while a recording is being journaled.
  bool writing() const { return writer_ != nullptr; }
  const std::optional<Recovery>& pending() const { return pending_; }
  /// The journal kept for a recovered capture that is not saved yet (empty: none).
  const std::filesystem::path& kept() const { return kept_; }

  /// Starts the journal of a recording (`meta`), first moving a kept journal aside (never
  /// overwritten). Without a path: nothing. A journal that cannot be made adds why to `message`.
  void open(const io::JournalMeta& meta, std::string& message);
  /// The frame, then what the recorder said it added from it. A failure ends the journal and
  /// says so in `message`.
  void append(const capture::LandmarkFrame& f, const capture::PushResult& added, std::string& message);
  /// The recording stopped at `t`: the journal is closed and removed (a finished recording leaves
  /// none), or the stale file of one that failed is removed.
  void close(double t, std::string& message);
  /// Writes what is buffered and fdatasyncs it; a failure ends the journal (said in `message`).
  void sync(std::string& message);

  /// The pending journal was recovered (`replay`): it becomes the kept one, until the capture is
  /// safe, so a second crash before that recovers it again. A journal damaged inside is kept whole
  /// as `<journal>.damaged[-N]` and its good prefix becomes the journal. Adds to `message` what was
  /// done (and when the good part could not be copied back, that nothing is kept).
  void takePending(const io::JournalReplay& replay, std::string& message);
  /// A recovered capture is safe (saved, exported): its kept journal is removed.
  void releaseKept(const char* why, std::string& message);
  /// Removes the pending journal, or (none pending) the kept one; std::invalid_argument when there
  /// is neither. Sets `message`.
  void discard(std::string& message);

 private:
  void scan();
  void failed(const std::exception& e, std::string& message);
  void moveKeptAside(std::string& message);

  std::filesystem::path path_;
  std::unique_ptr<io::JournalWriter> writer_;
  bool failed_ = false;  ///< the recording's journal failed: its partial file is stale
  std::optional<Recovery> pending_;
  std::filesystem::path kept_;  ///< a recovered capture's journal, until the capture is safe
};

}  // namespace dqm::studio
