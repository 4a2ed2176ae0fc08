// Gesture start/stop (design §4.8; math §3.4: 10 frames to start, 5 s countdown, 5 frames to stop,
// consecutive counts - the seed's cumulative counters are not reproduced).
#include "dqm/capture/gesture.hpp"

#include <algorithm>
#include <cmath>

namespace dqm::capture {

namespace {
constexpr double kTimeSlack = 1e-6;  // s; as in key_positions.cpp
}

GestureCircle::Pixels GestureCircle::inImage(int width, int height) const {
  const double sx = width / kRefWidth, sy = height / kRefHeight;
  return {cx * sx, cy * sy, r * std::min(sx, sy)};
}

bool GestureCircle::contains(double x, double y, int width, int height) const {
  if (!std::isfinite(x) || !std::isfinite(y)) return false;
  const Pixels c = inImage(width, height);
  return std::hypot(x - c.cx, y - c.cy) <= c.r;
}

std::string_view toString(GesturePhase p) {
  switch (p) {
    case GesturePhase::kIdle: return "idle";
    case GesturePhase::kArmed: return "armed";
    case GesturePhase::kCountdown: return "countdown";
    case GesturePhase::kRecording: return "recording";
    case GesturePhase::kStopped: return "stopped";
  }
  return "?";
}

GestureMachine::GestureMachine(GestureOptions opt) : opt_(opt) {}

std::optional<std::array<double, 2>> GestureMachine::fingertip(const LandmarkFrame& f, Hand h) {
  const auto& hand_lm = h == Hand::kRight ? f.right_hand : f.left_hand;
  if (!hand_lm) return std::nullopt;
  const HandLandmark& tip = (*hand_lm)[hand::kIndexTip];
  const double x = tip.x * f.width, y = tip.y * f.height;  // image pixels, top-left origin
  if (!std::isfinite(x) || !std::isfinite(y)) return std::nullopt;
  return std::array<double, 2>{x, y};
}

bool GestureMachine::inside(const LandmarkFrame& f) const {
  auto in = [&](Hand h) {
    const auto tip = fingertip(f, h);
    return tip && opt_.circle.contains((*tip)[0], (*tip)[1], f.width, f.height);
  };
  switch (opt_.hand) {
    case GestureHand::kRight: return in(Hand::kRight);
    case GestureHand::kLeft: return in(Hand::kLeft);
    case GestureHand::kEither: return in(Hand::kRight) || in(Hand::kLeft);
  }
  return false;
}

GestureEvent GestureMachine::update(const LandmarkFrame& f) { return update(f.t, inside(f)); }

GestureEvent GestureMachine::update(double t, bool in) {
  if (!std::isfinite(t)) return GestureEvent::kNone;  // design §4.9: a frame without a time is ignored
  switch (s_.phase) {
    case GesturePhase::kIdle:
    case GesturePhase::kArmed:
      if (!in) {
        s_.start_count = 0;
        s_.phase = GesturePhase::kIdle;
        return GestureEvent::kNone;
      }
      ++s_.start_count;
      s_.phase = GesturePhase::kArmed;
      if (s_.start_count < opt_.start_frames) return GestureEvent::kNone;
      s_.start_count = 0;
      s_.countdown_start = t;
      s_.waiting_for_exit = true;
      if (opt_.countdown <= 0) {
        s_.phase = GesturePhase::kRecording;
        s_.record_start = t;
        s_.elapsed = 0;
        s_.stop_count = 0;
        return GestureEvent::kRecordingStarted;
      }
      s_.phase = GesturePhase::kCountdown;
      s_.seconds_left = opt_.countdown;
      return GestureEvent::kCountdownStarted;

    case GesturePhase::kCountdown:
      if (!in) s_.waiting_for_exit = false;
      s_.seconds_left = std::max(0.0, s_.countdown_start + opt_.countdown - t);
      if (s_.seconds_left > kTimeSlack) return GestureEvent::kNone;
      s_.seconds_left = 0;
      s_.phase = GesturePhase::kRecording;
      s_.record_start = t;
      s_.elapsed = 0;
      s_.stop_count = 0;
      return GestureEvent::kRecordingStarted;

    case GesturePhase::kRecording:
      s_.elapsed = t - s_.record_start;
      if (!in) {
        s_.waiting_for_exit = false;
        s_.stop_count = 0;
        return GestureEvent::kNone;
      }
      if (s_.waiting_for_exit) return GestureEvent::kNone;
      if (s_.stop_count == 0) stop_run_start_ = t;
      ++s_.stop_count;
      if (s_.stop_count < opt_.stop_frames) return GestureEvent::kNone;
      s_.phase = GesturePhase::kStopped;
      s_.record_stop = t;
      s_.drop_from = stop_run_start_;
      s_.elapsed = stop_run_start_ - s_.record_start;
      return GestureEvent::kRecordingStopped;

    case GesturePhase::kStopped:
      return GestureEvent::kNone;
  }
  return GestureEvent::kNone;
}

GestureEvent GestureMachine::commandStart(double t, bool with_countdown) {
  if (s_.phase == GesturePhase::kRecording) return GestureEvent::kNone;
  s_ = GestureState{};
  s_.countdown_start = t;
  s_.waiting_for_exit = true;
  if (with_countdown && opt_.countdown > 0) {
    s_.phase = GesturePhase::kCountdown;
    s_.seconds_left = opt_.countdown;
    return GestureEvent::kCountdownStarted;
  }
  s_.phase = GesturePhase::kRecording;
  s_.record_start = t;
  return GestureEvent::kRecordingStarted;
}

GestureEvent GestureMachine::commandStop(double t) {
  if (s_.phase == GesturePhase::kCountdown) {  // cancel the countdown
    s_ = GestureState{};
    return GestureEvent::kNone;
  }
  if (s_.phase != GesturePhase::kRecording) return GestureEvent::kNone;
  s_.phase = GesturePhase::kStopped;
  s_.record_stop = t;
  s_.drop_from = t;
  s_.stop_count = 0;
  s_.elapsed = t - s_.record_start;
  return GestureEvent::kRecordingStopped;
}

void GestureMachine::reset() { s_ = GestureState{}; }

}  // namespace dqm::capture
