// dqmotion-studio: the segments of a recording in which the tracker switched people (issue 12
// item 6, "one person, never two": landmark speeds or a change of body scale that no human motion
// can make split a track into segments; nothing is blended across a split).
//
// capture::findIdentitySplits (capture/identity.hpp) finds the splits in the recorded frames at
// the stop; the segments are the runs of frames between them. The capture the studio designs from,
// plots and exports is one segment, recorded again from that segment's frames alone with the
// recording's own options (the same frame, camera, thresholds and smoothing): a key position, the
// One Euro filter's state, the hand-key shape mean (hand_keys.hpp) or the PnP seed of the frame
// before never reaches across a split, and the segment's capture is exactly what recording its
// frames alone gives. "all" is the recording as it was made, joined (the CLI's --segment all).
// The default is the longest segment, as `dqmotion capture`, `run` and `export` choose.
#include <algorithm>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "controller.hpp"

namespace dqm::studio {

const std::vector<Controller::Segment>& Controller::segments() const {
  static const std::vector<Segment> none;
  return seg_.capture != 0 && seg_.capture == capture_serial_ ? seg_.list : none;
}

std::size_t Controller::shownSegment() const {
  if (segments().empty() || seg_.choice.kind == capture::SegmentChoice::Kind::kAll) return 0;
  return seg_.selection.first + 1;
}

std::string Controller::segmentDescription() const {
  return segments().empty() ? std::string() : seg_.selection.description;
}

std::vector<std::string> Controller::segmentLines() const {
  std::vector<std::string> out;
  const std::size_t shown = shownSegment();
  const bool all = !segments().empty() && shown == 0;
  for (const Segment& s : segments()) {
    char b[256];
    std::snprintf(b, sizeof b,
                  "segment %zu: frames %lld to %lld (%zu frames), t %.3f to %.3f s, %.3f s%s",
                  s.number, static_cast<long long>(s.first_frame),
                  static_cast<long long>(s.last_frame), s.frames, s.t0, s.t1, s.duration(),
                  all                 ? " (shown, joined)"
                  : s.number == shown ? " (shown)"
                                      : "");
    out.emplace_back(b);
  }
  return out;
}

void Controller::keepSegments(FinishedRecording done) {
  seg_ = SegmentState{};
  splits_ = std::move(done.splits);
  const std::vector<capture::LandmarkFrame>& frames = done.frames;
  // The runs of frames between the splits (SegmentSelection's [begin, end) of each).
  std::size_t begin = 0;
  auto add = [&](std::size_t end) {
    if (end <= begin) return;
    Segment s;
    s.number = seg_.list.size() + 1;
    s.frames = end - begin;
    s.first_frame = frames[begin].frame;
    s.last_frame = frames[end - 1].frame;
    s.t0 = frames[begin].t;
    s.t1 = frames[end - 1].t;
    seg_.list.push_back(s);
    begin = end;
  };
  for (const auto& sp : splits_) add(sp.index);
  add(frames.size());
  seg_.options = done.options;
  seg_.options.control =
      capture::StartStop::kCommand;  // a segment runs from its first frame to its last
  seg_.whole = std::move(done.capture);
  seg_.read = frames.size();
  seg_.choice = capture::SegmentChoice{};  // the longest
  seg_.selection = capture::selectSegment(frames, splits_, seg_.choice);
  if (!splits_.empty())
    seg_.frames = std::move(done.frames);  // to record a segment again; not needed for one
  showSegment(seg_.choice);
}

void Controller::showSegment(const capture::SegmentChoice& choice) {
  // One segment (nobody switched): its frames are not kept, and every choice is the whole.
  capture::SegmentSelection sel =
      seg_.frames.empty() ? seg_.selection : capture::selectSegment(seg_.frames, splits_, choice);
  if (!seg_.frames.empty() &&
      choice.kind == capture::SegmentChoice::Kind::kAll)  // the studio's words, not the CLI's
    sel.description = "all " + std::to_string(sel.count) +
                      " joined as recorded (the splits say they are different people)";
  capture::Capture c;
  if (seg_.frames.empty() || choice.kind == capture::SegmentChoice::Kind::kAll) {
    c = seg_.whole;  // one person throughout, or all segments joined: the recording as it was made
  } else {
    capture::Recorder rec(seg_.options);
    rec.start(seg_.frames[sel.begin].t);
    for (std::size_t i = sel.begin; i < sel.end; ++i) rec.push(seg_.frames[i]);
    rec.stop(seg_.frames[sel.end - 1].t);
    c = rec.capture();
  }
  std::vector<capture::LandmarkFrame> body = std::move(capture_body_);  // the same recording's
  newCapture(std::move(c));  // bumps capture_serial_: the segments belong to this capture
  capture_body_ = std::move(body);
  seg_.capture = capture_serial_;
  seg_.choice = choice;
  seg_.selection = sel;

  // The quality report of the capture shown (issue 12 item 7), with the splits and the segment.
  capture::CaptureQuality q = capture::assessCapture(*capture_);
  q.frames_read = seg_.read;
  q.splits = splits_.size();
  if (!splits_.empty()) q.segment = sel.description;
  quality_ = capture::describe(q);
  if (!splits_.empty()) {
    std::ostringstream w;
    w.setf(std::ios::fixed);
    w.precision(2);
    w << "WARNING: the tracker switched people " << splits_.size()
      << (splits_.size() == 1 ? " time" : " times") << " during the recording (first at frame "
      << splits_.front().frame << ", t " << splits_.front().t << " s: " << splits_.front().why
      << "); the poses before and after are different people: "
      << (choice.kind == capture::SegmentChoice::Kind::kAll
              ? "all " + std::to_string(seg_.list.size()) + " segments are joined"
              : "the capture holds segment " + std::to_string(sel.first + 1) + " of " +
                    std::to_string(seg_.list.size()))
      << " (segment N | all to choose)";
    quality_.push_back(w.str());
  }
}

void Controller::chooseSegment(const capture::SegmentChoice& choice) {
  if (recording()) throw std::invalid_argument("segment: stop recording first");
  if (segments().empty())
    throw std::invalid_argument(
        "segment: the capture is not a recording of this session (record one first)");
  if (choice.kind == capture::SegmentChoice::Kind::kNumber &&
      (choice.number < 1 || choice.number > seg_.list.size()))
    throw std::invalid_argument("segment " + choice.toString() + ": the recording has " +
                                std::to_string(seg_.list.size()) +
                                (seg_.list.size() == 1 ? " segment" : " segments"));
  showSegment(choice);
  message_ = "segment " + seg_.selection.description + ": " + std::to_string(poseCount()) +
             " poses, " + std::to_string(keyCount()) + " key positions";
  if (splits_.empty()) message_ += " (nobody switched: the whole recording)";
}

bool Controller::runSegmentAction(const std::vector<std::string>& w) {
  if (w.empty() || w[0] != "segment") return false;
  if (w.size() != 2)
    throw std::invalid_argument("segment: expected one of longest, first, all or a number N >= 1");
  const auto choice = capture::SegmentChoice::parse(w[1]);
  if (!choice)
    throw std::invalid_argument(
        "segment: expected one of longest, first, all or a number N >= 1, got '" + w[1] + "'");
  chooseSegment(*choice);
  return true;
}

}  // namespace dqm::studio
