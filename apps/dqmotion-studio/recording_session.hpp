// dqmotion-studio: a recording session (issue 17 item 5) — the recorder of the recording in
// progress, its crash journal (recording_journal.hpp) and the frames it recorded, and what a
// recording leaves when it ends: stopped by a command or the gesture, or recovered from the journal
// of one the studio did not finish. The controller chooses what is recorded (the capture type, the
// parts, the frame) and what becomes of the result (segments, the capture shown, the messages).
//
// Times are the source's seconds; frames keep their world landmarks (the identity splits, the
// segments and the body exports need them).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dqm/capture/camera_model.hpp"
#include "dqm/capture/identity.hpp"
#include "dqm/capture/recorder.hpp"
#include "dqm/io/journal.hpp"
#include "recording_journal.hpp"

namespace dqm::studio {

/// A recording that ended.
struct FinishedRecording {
  capture::Capture capture;          ///< as recorded, every person in it
  capture::RecorderOptions options;  ///< what it was recorded with (to record a segment again)
  /// The frames it recorded, up to the capture's stop: the identity splits, the segments, the body
  /// exports. Empty for a journal whose poses were taken as journaled (RecordingSession::replay).
  std::vector<capture::LandmarkFrame> frames;
  std::vector<capture::IdentitySplit> splits;  ///< capture::findIdentitySplits(frames)
};

class RecordingSession {
 public:
  RecordingJournal& journal() { return journal_; }
  const RecordingJournal& journal() const { return journal_; }

  /// Starts recording with `options`: at once from `t` (StartStop::kCommand) or when the start
  /// gesture is made (kGesture), journaled with `meta` when the journal has a path (a journal that
  /// cannot be made is said in `message`; the recording goes on in memory).
  void start(const capture::RecorderOptions& options, double t, const io::JournalMeta& meta,
             std::string& message);
  bool active() const { return recorder_ != nullptr; }
  /// Active and still waiting for the start gesture.
  bool waitingForGesture() const { return recorder_ && !recorder_->recording(); }
  /// The recorder while active (the capture so far, the gesture's state), else nullptr.
  const capture::Recorder* recorder() const { return recorder_.get(); }

  /// A frame of the source while active: through the recorder, into the journal (the frame, then
  /// what the recorder says it added from it), kept when recorded. Its event kRecordingStopped
  /// (the stop gesture) means the recording ended: call stop().
  capture::PushResult push(const capture::LandmarkFrame& f, std::string& message);
  /// Ends the recording at `t` (a recorder still recording is stopped there). The journal stays
  /// open for closeJournal(). Throws std::invalid_argument when not active.
  FinishedRecording stop(double t);
  /// The recording ended at `t`: its journal is closed and removed (said in `message` if not).
  void closeJournal(double t, std::string& message) { journal_.close(t, message); }
  /// Drops a recording in progress without a result (a new source or session replaces it).
  void abandon() { recorder_.reset(); }

  /// The recording a journal holds, as the uninterrupted one would have ended: its frames pushed
  /// through a recorder with `options` (from `start_t`, or from the start gesture), stopped at the
  /// last frame or by the stop gesture in it. A journal in C without world landmarks (written
  /// before they were journaled) cannot be placed again: its journaled poses and key positions
  /// are taken as they are (`placed_again` false) and the result has no frames.
  static FinishedRecording replay(const io::JournalReplay& journal,
                                  const capture::RecorderOptions& options, double start_t,
                                  bool& placed_again);

  /// The camera of a recording in the journal's meta (`camera_fx`, ... `camera_source`), so that a
  /// recovery places the frames with the same intrinsics.
  static void writeCamera(const capture::CameraIntrinsics& k,
                          std::map<std::string, std::string>& extra);
  /// The camera written by writeCamera; `get` reads a key (throwing when it is missing). Throws
  /// io::ParseError (naming `journal`) for intrinsics that cannot be used.
  static capture::CameraIntrinsics readCamera(
      const std::function<std::string(const std::string&)>& get, const std::string& journal);

 private:
  std::unique_ptr<capture::Recorder> recorder_;
  std::vector<capture::LandmarkFrame> frames_;
  RecordingJournal journal_;
};

}  // namespace dqm::studio
