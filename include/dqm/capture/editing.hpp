// dqmotion capture: editing a capture afterwards (math §5.4, docs/seed_app.md: position
// slider, Select, Delete, "Select Positions" by density, Reset Key Positions, Reset Continuous
// Motion) with undo of the last edit (and the ones before it).
//
// Poses are addressed by track index and pose index (into Track::poses), or by frame number for
// all tracks at once. Every operation is one undo step; beginGroup()/endGroup() make several one
// step. Key positions stay in time order and sign-aligned (Q_i . Q_{i-1} >= 0, design §3).
// Indices out of range throw std::out_of_range; k = 0 throws std::invalid_argument.
#pragma once

#include <cstddef>
#include <cstdint>
#include <variant>
#include <vector>

#include "dqm/capture/recorder.hpp"

namespace dqm::capture {

class CaptureEditor {
 public:
  explicit CaptureEditor(Capture& c) : c_(&c) {}

  /// Add pose `pose` of track `track` to its key positions. False (and no edit) if a key position
  /// with the same frame number is already there.
  bool selectKeyPosition(std::size_t track, std::size_t pose);
  /// Remove a key position.
  void deleteKeyPosition(std::size_t track, std::size_t key);
  /// Remove a pose from the continuous capture (the recorded original stays for resetPoses();
  /// a key position taken from that pose stays: key positions are copies).
  void deletePose(std::size_t track, std::size_t pose);
  /// Key positions := poses 0, k, 2k, ... of the track ("Select Positions" by density).
  void selectEveryKth(std::size_t track, std::size_t k);
  void resetKeyPositions(std::size_t track);
  /// Restore the poses as recorded (undoes every deletion; "Reset Continuous Motion").
  void resetPoses(std::size_t track);

  /// All tracks at once, one undo step each: the pose with this frame number in every track that
  /// has one. Return how many tracks changed.
  std::size_t selectKeyPositionAtFrame(std::int64_t frame);
  std::size_t deleteFrame(std::int64_t frame);
  void selectEveryKth(std::size_t k);  ///< every track
  void resetKeyPositions();           ///< every track
  void resetPoses();                  ///< every track

  void beginGroup();
  void endGroup();
  /// Undo the last edit (step). False when there is nothing to undo.
  bool undo();
  bool canUndo() const { return !steps_.empty(); }
  std::size_t undoDepth() const { return steps_.size(); }
  /// Forget the history (e.g. after the capture was replaced).
  void clearHistory() { steps_.clear(); }

  const Capture& capture() const { return *c_; }

 private:
  struct KeysWere {
    std::size_t track;
    std::vector<PoseSample> keys;
  };
  struct PoseWasDeleted {
    std::size_t track, index;
    PoseSample sample;
  };
  struct PosesWere {
    std::size_t track;
    std::vector<PoseSample> poses;
  };
  using Op = std::variant<KeysWere, PoseWasDeleted, PosesWere>;
  Track& track(std::size_t i);
  void record(Op op);
  std::vector<std::vector<Op>> steps_;
  int group_depth_ = 0;
  bool group_open_ = false;
  Capture* c_;
};

/// Index of the pose with this frame number in a track (binary search), or nullopt.
std::optional<std::size_t> findFrame(const Track& t, std::int64_t frame);

}  // namespace dqm::capture
