// dqmotion vision: one source read into one tracker, frame by frame — the loop `dqmotion track`
// and the studio's live source share (issue 17 item 4). It reads a frame, tracks it (or, with no
// tracker, gives it its time, number and size only) and hands it on with its image; pipelined, the
// tracker runs one frame behind (HolisticTracker::push, results equal track()'s) and finish() hands
// on the last one. Where the frames stop it says how, by one rule for both apps:
//   ended      a file or folder read to its end;
//   truncated  a video that ended more than one frame before its container's frame count (one
//              frame of slack: containers round their durations): cut or damaged;
//   lost       a camera lost (the source's MediaError, vision/source.hpp) or one that stopped
//              delivering frames.
// A frame of a file that cannot be decoded (MediaError) and a tracker failure are thrown to the
// caller. Times are seconds, frame numbers the source's, both offset by restart()'s offsets.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>

#include "dqm/capture/landmarks.hpp"
#include "dqm/vision/holistic.hpp"
#include "dqm/vision/source.hpp"

namespace dqm::vision {

/// A frame tracked, with the image it was tracked on (8-bit BGR).
struct TrackedFrame {
  capture::LandmarkFrame landmarks;
  cv::Mat bgr;
  double track_seconds = 0;  ///< the tracker's time on it (0 without a tracker; pipelined: 0)
};

enum class StreamEnd {
  kReading,    ///< the source may give more frames
  kEnded,      ///< read to its end
  kTruncated,  ///< a video that ended before its container's frame count (why() says how far)
  kLost,       ///< a camera lost (why() says what the source said)
};
const char* toString(StreamEnd e);  ///< "reading", "ended", "truncated", "lost"

class TrackedStream {
 public:
  using Sink = std::function<void(TrackedFrame&&)>;
  /// `tracker` may be null (frames only) and must outlive the stream; `pipelined` runs it one
  /// frame behind (faster on a file: reading and tracking overlap).
  /// The offsets as restart()'s.
  TrackedStream(std::unique_ptr<FrameSource> source, HolisticTracker* tracker,
                bool pipelined = false, double t_offset = 0, std::int64_t frame_offset = 0);

  /// Reads the next frame and tracks it; what is done goes to `out` (pipelined: the frame before).
  /// False when the source gave no frame: end() says why (nothing is read after that).
  bool step(const Sink& out);
  /// Pipelined: hands the frame still in the tracker to `out` (nothing otherwise).
  void finish(const Sink& out);
  /// A new opening of the input (a loop to a file's start, a reconnect): its times and frame
  /// numbers are offset by these (the caller continues its clock), the tracker starts afresh.
  void restart(std::unique_ptr<FrameSource> source, double t_offset, std::int64_t frame_offset);

  StreamEnd end() const { return end_; }
  const std::string& why() const { return why_; }  ///< "" unless truncated or lost
  long read() const { return read_; }              ///< frames read from this opening
  const FrameSource& source() const { return *source_; }

 private:
  void emit(const capture::LandmarkFrame& f, const Sink& out);
  void atEnd();
  std::unique_ptr<FrameSource> source_;
  HolisticTracker* tracker_;
  bool pipelined_;
  std::deque<cv::Mat> pending_;  ///< images of the frames in the pipelined tracker
  double t_offset_ = 0;
  std::int64_t frame_offset_ = 0;
  long read_ = 0;
  StreamEnd end_ = StreamEnd::kReading;
  std::string why_;
};

}  // namespace dqm::vision
