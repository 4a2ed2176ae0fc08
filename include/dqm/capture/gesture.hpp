// dqmotion capture: the hands-free start/stop gesture (design §4.8, math §3.4, §5.4.1).
//
// A circle, centre (60, 50) radius 30 in the pixels of a 640x480 image (top-left origin, y down,
// as drawn over the video), scaled to the actual image: centre (cx w/640, cy h/480), radius
// r min(w/640, h/480). The index fingertip (hand landmark 8) inside the circle for 10 CONSECUTIVE
// frames arms the start; a 5 s countdown (frame timestamps) follows; then recording. During
// recording, the fingertip inside for 5 consecutive frames stops it, and the poses recorded while
// that stop gesture was held (from the first of those frames on) are to be dropped.
// After the start gesture, the fingertip must leave the circle (or vanish) once before a stop can
// be counted, so a finger left in the circle through the countdown does not stop the recording.
// A frame without the fingertip counts as outside (it breaks a run).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include "dqm/capture/body_parts.hpp"
#include "dqm/capture/landmarks.hpp"

namespace dqm::capture {

struct GestureCircle {
  static constexpr double kRefWidth = 640, kRefHeight = 480;
  double cx = 60, cy = 50, r = 30;  ///< in 640x480 reference pixels (move it by changing these)

  struct Pixels {
    double cx, cy, r;
  };
  /// The circle in the pixels of a width x height image.
  Pixels inImage(int width, int height) const;
  /// Is image point (x, y) px (top-left origin) inside (distance <= r)?
  bool contains(double x, double y, int width, int height) const;
};

/// Which index fingertip gestures.
enum class GestureHand : std::uint8_t { kRight, kLeft, kEither };

struct GestureOptions {
  GestureCircle circle;
  int start_frames = 10;   ///< consecutive frames inside to start (design §4.8)
  int stop_frames = 5;     ///< consecutive frames inside to stop
  double countdown = 5.0;  ///< seconds between the start gesture and recording
  GestureHand hand = GestureHand::kEither;
};

enum class GesturePhase : std::uint8_t {
  kIdle,       ///< waiting for the start gesture, fingertip not in the circle
  kArmed,      ///< fingertip in the circle, counting toward start_frames
  kCountdown,  ///< start gesture done, counting down
  kRecording,  ///< recording (a stop gesture may be counting: stop_count > 0)
  kStopped,    ///< recording ended (by gesture or command); reset() to start again
};
std::string_view toString(GesturePhase p);  ///< "idle", "armed", "countdown", "recording", "stopped"

/// Everything a UI needs to draw the circle and the countdown.
struct GestureState {
  GesturePhase phase = GesturePhase::kIdle;
  int start_count = 0;        ///< consecutive inside frames toward the start (idle/armed)
  int stop_count = 0;         ///< consecutive inside frames toward the stop (recording)
  double seconds_left = 0;    ///< countdown: seconds until recording starts
  double elapsed = 0;         ///< recording: seconds since it started (stopped: its length)
  double countdown_start = 0; ///< t of the frame that completed the start gesture
  double record_start = 0;    ///< t at which recording began
  double record_stop = 0;     ///< t at which it ended
  /// Stopped by gesture: t of the first frame of the stop gesture; poses with t >= this belong to
  /// the gesture and are dropped. Stopped by command: equals record_stop (nothing dropped).
  double drop_from = 0;
  bool waiting_for_exit = false;  ///< fingertip must leave the circle before a stop counts
};

enum class GestureEvent : std::uint8_t {
  kNone,
  kCountdownStarted,
  kRecordingStarted,
  kRecordingStopped,
};

class GestureMachine {
 public:
  explicit GestureMachine(GestureOptions opt = {});

  /// Feed a frame. The fingertip is taken from the hand(s) chosen in the options (kEither:
  /// inside when either hand's fingertip is inside).
  GestureEvent update(const LandmarkFrame& f);
  /// Same, when the caller has decided whether the fingertip is inside this frame. A non-finite
  /// t is ignored (no state change).
  GestureEvent update(double t, bool inside);
  /// Is the chosen fingertip of this frame inside the circle?
  bool inside(const LandmarkFrame& f) const;

  /// Start by command (key/button): immediate recording, or a countdown first.
  GestureEvent commandStart(double t, bool with_countdown = false);
  /// Stop by command: nothing is dropped.
  GestureEvent commandStop(double t);
  /// Back to idle (a new capture).
  void reset();

  const GestureState& state() const { return s_; }
  bool recording() const { return s_.phase == GesturePhase::kRecording; }
  const GestureOptions& options() const { return opt_; }
  /// Move or resize the circle (reference 640x480 pixels).
  void setCircle(const GestureCircle& c) { opt_.circle = c; }

  /// The index fingertip (landmark 8) of one hand in image pixels (top-left origin, y down);
  /// nullopt when that hand is absent or the point is not finite.
  static std::optional<std::array<double, 2>> fingertip(const LandmarkFrame& f, Hand h);

 private:
  GestureOptions opt_;
  GestureState s_;
  double stop_run_start_ = 0;
};

}  // namespace dqm::capture
