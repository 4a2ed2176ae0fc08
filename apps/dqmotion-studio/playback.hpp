// dqmotion-studio: the source the controller plays. Either a landmark file's frames (a cursor into
// them, play / pause, loop) or a live source (a camera or video the shell tracks and pushes frame by
// frame); and, for both, the current frame and the frames delivered since the source was set (the
// skeleton's trails).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "dqm/capture/landmarks.hpp"

namespace dqm::studio {

class Playback {
 public:
  /// A landmark file's frames (or a session's) become the source, named `name`, at the first frame.
  void openFrames(std::vector<capture::LandmarkFrame> frames, std::string name);
  /// A live source named `name` replaces the frames (paused); `fps` 0 when not known.
  void openLive(std::string name, double fps);
  /// The source is now called `name` (an import, a recovered journal's source).
  void rename(std::string name) { name_ = std::move(name); }
  /// Back to the first frame; nothing delivered.
  void rewind();
  /// `f` was delivered: it is the current frame and joins the trail (the last 10 000 to 20 000).
  void deliver(const capture::LandmarkFrame& f);
  /// The trail becomes `frames` and the current frame their last (a recovered recording's).
  void setDelivered(std::vector<capture::LandmarkFrame> frames);
  /// The next file frame to deliver, the cursor moved past it; at the end, the first again when
  /// looping and `mayLoop`, else nullptr.
  const capture::LandmarkFrame* next(bool mayLoop);

  bool live() const { return live_; }
  double liveFps() const { return live_fps_; }
  void setLiveFps(double fps) { live_fps_ = fps; }
  bool playing() const { return playing_; }
  void setPlaying(bool p) { playing_ = p; }
  bool loop() const { return loop_; }
  void setLoop(bool l) { loop_ = l; }

  const std::string& name() const { return name_; }
  const std::vector<capture::LandmarkFrame>& frames() const { return frames_; }
  std::size_t cursor() const { return cursor_; }
  /// The file frame at the cursor (the next to deliver); nullptr at the end or without frames.
  const capture::LandmarkFrame* atCursor() const { return cursor_ < frames_.size() ? &frames_[cursor_] : nullptr; }
  /// The frame delivered last; nullptr before the first.
  const capture::LandmarkFrame* current() const { return current_ ? &*current_ : nullptr; }
  const std::vector<capture::LandmarkFrame>& delivered() const { return delivered_; }
  /// Frames per second: the live source's, else the file's over its time span (0: unknown).
  double fps() const;

 private:
  std::vector<capture::LandmarkFrame> frames_;
  std::size_t cursor_ = 0;
  bool playing_ = false, loop_ = false;
  std::string name_;
  bool live_ = false;
  double live_fps_ = 0;
  std::optional<capture::LandmarkFrame> current_;
  std::vector<capture::LandmarkFrame> delivered_;
};

}  // namespace dqm::studio
