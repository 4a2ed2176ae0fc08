// One source read into one tracker, frame by frame (tracked_stream.hpp).
#include "dqm/vision/tracked_stream.hpp"

#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <utility>

namespace dqm::vision {

const char* toString(StreamEnd e) {
  switch (e) {
    case StreamEnd::kReading:
      return "reading";
    case StreamEnd::kEnded:
      return "ended";
    case StreamEnd::kTruncated:
      return "truncated";
    case StreamEnd::kLost:
      return "lost";
  }
  return "?";
}

TrackedStream::TrackedStream(std::unique_ptr<FrameSource> source, HolisticTracker* tracker,
                             bool pipelined, double t_offset, std::int64_t frame_offset)
    : source_(std::move(source)),
      tracker_(tracker),
      pipelined_(pipelined && tracker != nullptr),
      t_offset_(t_offset),
      frame_offset_(frame_offset) {
  if (!source_) throw std::invalid_argument("TrackedStream: no source");
}

void TrackedStream::emit(const capture::LandmarkFrame& f, const Sink& out) {
  TrackedFrame done;
  done.landmarks = f;
  done.bgr = pending_.front();
  pending_.pop_front();
  out(std::move(done));
}

/// The source gave no frame: lost (a camera), truncated (a video short of its count) or ended.
void TrackedStream::atEnd() {
  if (source_->kind() == SourceKind::kCamera) {
    end_ = StreamEnd::kLost;
    why_ = "the camera stopped delivering frames (unplugged, or taken by another program)";
    return;
  }
  const auto count = source_->count();
  if (source_->kind() == SourceKind::kVideo && count && read_ + 1 < *count) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "the video ended after %ld of its %ld frames: the file is truncated or damaged",
                  read_, *count);
    end_ = StreamEnd::kTruncated;
    why_ = buf;
    return;
  }
  end_ = StreamEnd::kEnded;
}

bool TrackedStream::step(const Sink& out) {
  if (end_ != StreamEnd::kReading) return false;
  Frame f;
  bool got = false;
  try {
    got = source_->next(f);
  } catch (const MediaError& e) {
    if (source_->kind() != SourceKind::kCamera) throw;  // a frame of a file that cannot be decoded
    end_ = StreamEnd::kLost;
    why_ = e.what();
    return false;
  }
  if (!got) {
    atEnd();
    return false;
  }
  ++read_;
  f.t += t_offset_;
  f.index += frame_offset_;
  if (!tracker_) {
    TrackedFrame done;
    done.landmarks.t = f.t;
    done.landmarks.frame = f.index;
    done.landmarks.width = f.bgr.cols;
    done.landmarks.height = f.bgr.rows;
    done.bgr = f.bgr;
    out(std::move(done));
    return true;
  }
  pending_.push_back(f.bgr);  // cv::Mat shares the image: no copy
  if (pipelined_) {
    if (auto done = tracker_->push(f.bgr, f.t, f.index)) emit(*done, out);
    return true;
  }
  const auto a = std::chrono::steady_clock::now();
  TrackedFrame done;
  done.landmarks = tracker_->track(f.bgr, f.t, f.index);
  done.track_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
  done.bgr = pending_.front();
  pending_.pop_front();
  out(std::move(done));
  return true;
}

void TrackedStream::finish(const Sink& out) {
  if (!pipelined_) return;
  if (auto done = tracker_->finish()) emit(*done, out);
}

void TrackedStream::restart(std::unique_ptr<FrameSource> source, double t_offset,
                            std::int64_t frame_offset) {
  if (!source) throw std::invalid_argument("TrackedStream: no source");
  if (pipelined_ && tracker_)
    (void)tracker_->finish();  // a frame still in flight belongs to the old opening
  source_ = std::move(source);
  pending_.clear();
  if (tracker_) tracker_->reset();
  t_offset_ = t_offset;
  frame_offset_ = frame_offset;
  read_ = 0;
  end_ = StreamEnd::kReading;
  why_.clear();
}

}  // namespace dqm::vision
