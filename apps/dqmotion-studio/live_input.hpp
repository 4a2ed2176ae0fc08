// dqmotion-studio: the window's live input (issue 17 item 5) - a camera or a video tracked off the
// UI thread (live.hpp), its last picture as a texture, the camera recording (MP4 with the
// landmarks drawn). With the tracker built it is live_input.cpp's; without, no_live_input.cpp's,
// which has no source. The window asks this interface, never the build.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "controller.hpp"

namespace dqm::studio {

/// Runs an action, its error into the status line (App::act).
using Act = std::function<void(const std::function<void()>&)>;

class LiveInput {
 public:
  virtual ~LiveInput() = default;
  /// Whether this build tracks cameras and videos (the script's open-media and the like exist).
  virtual bool built() const = 0;
  /// A live source is the controller's source and is open: play, pause, step and loop go to it.
  virtual bool open(const Controller& c) const = 0;
  /// Open a camera (a number, /dev/videoN) or a video / image file; paused: before its first frame.
  virtual void openMedia(Controller& c, const std::string& input, bool paused) = 0;
  virtual void reconnect(Controller& c) = 0;
  virtual void close() = 0;
  virtual bool paused() const = 0;
  virtual void setPaused(bool paused) = 0;
  virtual void step() = 0;
  virtual bool loop() const = 0;
  virtual void setLoop(bool on) = 0;
  /// The source ended, was lost or closed (or there is none): a script's waits end.
  virtual bool finished() const = 0;
  /// Frames taken from the source so far (the script's wait-frames).
  virtual long framesTaken() const = 0;
  /// UI thread, once per frame: take what the source produced (never blocks for long), record it,
  /// update the picture.
  virtual void poll(Controller& c, const Act& act) = 0;
  /// The last picture as an ImGui texture id while the source is the controller's; 0 when none.
  virtual std::uintptr_t picture(const Controller& c) const = 0;
  /// The source's status line.
  virtual std::string statusLine() const = 0;
  /// The Source section's live part: cameras, a video file, reconnect, close, download.
  virtual void sourceUi(Controller& c, const Act& act) = 0;
  /// Its dialogs (save the camera recording), once per frame.
  virtual void dialogs(Controller& c, const Act& act) = 0;
  /// Save the last camera recording as an MP4 (the script's export-camera-video).
  virtual void saveRecording(Controller& c, const std::string& path) = 0;
};

/// This build's live input.
std::unique_ptr<LiveInput> makeLiveInput();

}  // namespace dqm::studio
