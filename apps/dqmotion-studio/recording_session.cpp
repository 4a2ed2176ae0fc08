// dqmotion-studio: a recording session — recorder, journal, the frames recorded, the result
// (recording_session.hpp).
#include "recording_session.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "dqm/io/error.hpp"
#include "script_actions.hpp"

namespace dqm::studio {

namespace {

/// The result of a recorder that ended: its frames to the capture's stop (a dropped stop
/// gesture's frames are not part of it) and where the tracker switched people in them (one
/// person, never two: issue 12 item 6).
FinishedRecording finished(capture::Capture c, capture::RecorderOptions options,
                           std::vector<capture::LandmarkFrame> frames) {
  FinishedRecording done;
  std::erase_if(frames, [&](const capture::LandmarkFrame& f) { return f.t > c.t_stop; });
  done.splits = capture::findIdentitySplits(frames);
  done.capture = std::move(c);
  done.options = std::move(options);
  done.frames = std::move(frames);
  return done;
}

}  // namespace

void RecordingSession::start(const capture::RecorderOptions& options, double t,
                             const io::JournalMeta& meta, std::string& message) {
  recorder_ = std::make_unique<capture::Recorder>(options);
  frames_.clear();
  if (options.control == capture::StartStop::kCommand) recorder_->start(t);
  if (!journal_.path().empty()) journal_.open(meta, message);
}

capture::PushResult RecordingSession::push(const capture::LandmarkFrame& f, std::string& message) {
  if (!recorder_) return {};
  capture::PushResult r = recorder_->push(f);
  journal_.append(f, r, message);  // the frame, then what the recorder says it added from it
  // Kept whole (world landmarks too) for the identity splits at the stop, to record a segment
  // again from its own frames when the tracker switched people, and for the body exports.
  if (r.recorded) frames_.push_back(f);
  return r;
}

FinishedRecording RecordingSession::stop(double t) {
  if (!recorder_) throw std::invalid_argument("not recording");
  if (recorder_->recording()) recorder_->stop(t);
  FinishedRecording done = finished(recorder_->capture(), recorder_->options(), std::move(frames_));
  recorder_.reset();
  frames_ = {};
  return done;
}

FinishedRecording RecordingSession::replay(const io::JournalReplay& rep,
                                           const capture::RecorderOptions& options, double startT,
                                           bool& placedAgain) {
  capture::Recorder rec(options);
  const auto frames = rep.frames();
  // A journal's frames carry their world landmarks (io/journal.hpp, frame bits 3-5), so a capture
  // in C is placed again from them like one in W: pushed through the recorder, it gives what the
  // uninterrupted recording gave (its key positions made at the stop included).
  placedAgain = options.frame != capture::PoseFrame::kCamera ||
                std::any_of(frames.begin(), frames.end(), [](const capture::LandmarkFrame& f) {
                  return f.pose_world || f.left_hand_world || f.right_hand_world;
                });
  const bool byGesture = options.control == capture::StartStop::kGesture;
  if (placedAgain) {
    std::vector<capture::LandmarkFrame> recorded;
    if (!byGesture) rec.start(startT);
    bool stoppedByGesture = false;
    for (const auto& f : frames) {
      const capture::PushResult pr = rec.push(f);
      if (pr.recorded) recorded.push_back(f);  // for the identity splits, as at a stop
      if (pr.event == capture::GestureEvent::kRecordingStopped) {
        stoppedByGesture = true;
        break;
      }
    }
    if (!stoppedByGesture && rec.recording()) rec.stop(frames.empty() ? startT : frames.back().t);
    return finished(rec.capture(), options, std::move(recorded));
  }
  // Written before world landmarks were journaled: its journaled poses, as they are.
  capture::Capture& c = rec.capture();
  c.camera = options.camera;
  c.width = rep.meta.width;
  c.height = rep.meta.height;
  for (std::uint32_t si = 0; si < c.tracks.size(); ++si)
    for (const auto& p : rep.poses(si)) {
      c.tracks[si].poses.push_back({p.t, p.frame, p.pose});
      c.tracks[si].recorded.push_back({p.t, p.frame, p.pose});
    }
  for (const auto& k : rep.keyPositions())
    if (k.stream < c.tracks.size())
      c.tracks[k.stream].key_positions.push_back({k.t, k.frame, k.pose});
  // Recorded: from the start (a gesture's: the first journaled pose) to the last frame.
  double t0 = startT;
  if (byGesture) {
    t0 = frames.empty() ? startT : frames.back().t;
    for (const auto& tr : c.tracks)
      if (!tr.poses.empty()) t0 = std::min(t0, tr.poses.front().t);
  }
  c.t_start = t0;
  c.t_stop = frames.empty() ? t0 : frames.back().t;
  c.frames = static_cast<std::size_t>(std::count_if(
      frames.begin(), frames.end(), [&](const capture::LandmarkFrame& f) { return f.t >= t0; }));
  FinishedRecording done;
  done.capture = std::move(c);
  done.options = options;
  return done;
}

void RecordingSession::writeCamera(const capture::CameraIntrinsics& k,
                                   std::map<std::string, std::string>& extra) {
  const std::pair<const char*, double> values[] = {{"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx},
                                                   {"cy", k.cy}, {"k1", k.k1}, {"k2", k.k2},
                                                   {"p1", k.p1}, {"p2", k.p2}, {"k3", k.k3}};
  for (const auto& [key, v] : values) extra[std::string("camera_") + key] = exactNumber(v);
  extra["camera_width"] = std::to_string(k.width);
  extra["camera_height"] = std::to_string(k.height);
  extra["camera_source"] = k.source;
}

capture::CameraIntrinsics RecordingSession::readCamera(
    const std::function<std::string(const std::string&)>& get, const std::string& journal) {
  capture::CameraIntrinsics k;
  const std::pair<const char*, double*> values[] = {{"fx", &k.fx}, {"fy", &k.fy}, {"cx", &k.cx},
                                                    {"cy", &k.cy}, {"k1", &k.k1}, {"k2", &k.k2},
                                                    {"p1", &k.p1}, {"p2", &k.p2}, {"k3", &k.k3}};
  for (const auto& [key, v] : values) {
    const std::string name = std::string("camera_") + key;
    *v = scriptDouble(get(name), name);
  }
  k.width = scriptInt(get("camera_width"), "camera_width");
  k.height = scriptInt(get("camera_height"), "camera_height");
  k.source = get("camera_source");
  if (const auto why = capture::intrinsicsProblem(k))
    throw io::ParseError(journal, 0, "camera", *why);
  return k;
}

}  // namespace dqm::studio
