// dqmotion-studio: live input off the UI thread (issue 7) — a camera or video file read and
// tracked on a worker thread (LiveSource), and the camera recording written to MP4 with the
// landmark overlay on a second one (CameraRecorder), as the original's "Download Video" did
// (docs/seed_app.md "General Settings").
//
// Times: LiveFrame.landmarks.t is seconds, strictly increasing over the whole life of a
// LiveSource — a loop to the file's start or a reconnect continues the clock (and the frame
// numbers) after the last frame delivered, so the recorder downstream always sees time order.
// Images are 8-bit BGR (OpenCV's order).
#pragma once

#include <opencv2/core.hpp>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "dqm/capture/landmarks.hpp"
#include "dqm/vision/holistic.hpp"
#include "dqm/vision/source.hpp"
#include "dqm/vision/tracked_stream.hpp"

namespace dqm::studio {

struct LiveFrame {
  capture::LandmarkFrame landmarks;  ///< without pose/hands when the tracker is not available
  cv::Mat bgr;
};

enum class LiveState {
  kClosed,   ///< nothing open
  kRunning,  ///< frames coming
  kPaused,   ///< waiting for play or step (video files and cameras alike)
  kEnded,    ///< a video file reached its end (loop off)
  kLost,     ///< the source failed: could not be opened, a read failed, a camera stopped, a file is
            ///< cut short; `error` says why, reconnect() opens it again
};
const char* toString(LiveState s);

struct LiveOptions {
  bool track = true;                ///< run the Holistic tracker (false: frames only)
  vision::TrackerOptions tracker;   ///< its options (models: the lookup rule of models.hpp)
  bool realtime = true;             ///< play video files at their frame rate (false: as fast as taken)
  std::size_t queue = 8;            ///< frames waiting for take(): files wait, cameras drop the oldest
  vision::SourceOptions source;
};

struct LiveStatus {
  LiveState state = LiveState::kClosed;
  std::string input;                 ///< as given to open()
  std::string description;           ///< "camera 0", "video vtest.avi"
  bool camera = false;
  long delivered = 0;                ///< frames handed to take() since open() (loops, reconnects)
  long position = 0;                 ///< frames read in the current pass over the file
  std::optional<long> count;         ///< frames the file says it has
  double fps = 0;                    ///< the source's nominal rate
  double camera_fps = 0, tracker_fps = 0;  ///< measured (exponential moving averages)
  int width = 0, height = 0;
  bool loop = false;
  bool idle = false;                 ///< the reader waits (paused, no step asked): nothing is in flight
  std::string error;                 ///< why it is Lost
  std::string tracker_problem;        ///< why frames carry no landmarks ("" = tracking)
  /// "video vtest.avi 120/795 paused, camera 10.0 fps, tracker 35.2 fps" / "camera 0 LOST: ...".
  std::string line() const;
};

class LiveSource {
 public:
  explicit LiveSource(LiveOptions options = {});
  ~LiveSource();
  LiveSource(const LiveSource&) = delete;
  LiveSource& operator=(const LiveSource&) = delete;

  /// Opens `input` (camera number, /dev/videoN, video file, image, image folder) on the worker
  /// thread; failures are reported by status() (state Lost), never thrown. Starts unpaused.
  void open(const std::string& input, bool paused = false);
  /// Opens the last input again; the clock continues after the last frame delivered.
  void reconnect();
  void close();
  void setPaused(bool paused);
  /// One frame forward; pauses first when running.
  void step();
  void setLoop(bool loop);
  /// The frames delivered since the last call, in order (UI thread; never blocks for long).
  std::vector<LiveFrame> take();
  LiveStatus status() const;
  /// Something was opened and not closed (any state but Closed).
  bool active() const;

 private:
  void start(const std::string& input, double tOffset, std::int64_t frameOffset, bool paused = false);
  void run(std::string input, double tOffset, std::int64_t frameOffset);
  // The steps of run(), on the worker thread; each returns false when the run ends (stopped, or
  // the source lost: then said in the status).
  struct Run;  ///< one run's source, tracker, position and real-time clock (live.cpp)
  std::unique_ptr<vision::FrameSource> openSource(const Run& r);  ///< nullptr: lost (said)
  void startTracker(Run& r);
  bool waitForTurn(Run& r);
  bool atEnd(Run& r);
  bool pace(Run& r, double t);
  bool deliver(Run& r, vision::TrackedFrame&& f);
  void lost(const std::string& why);

  LiveOptions opt_;
  std::thread thread_;
  mutable std::mutex m_;
  std::condition_variable cv_;
  std::deque<LiveFrame> queue_;
  bool stop_ = false, paused_ = false, loop_ = false;
  int steps_ = 0;
  LiveStatus status_;
  double last_t_ = -1;
  std::int64_t last_frame_ = -1;
};

/// Writes the frames given to it (the camera recording) to an H.264 MP4 (render::VideoWriter, as
/// `dqmotion track --overlay`) with the landmarks drawn by vision::drawLandmarks, on its own thread.
/// Every frame keeps the size of the first one (later ones are scaled to fit, letterboxed).
class CameraRecorder {
 public:
  CameraRecorder() = default;
  ~CameraRecorder();
  CameraRecorder(const CameraRecorder&) = delete;
  CameraRecorder& operator=(const CameraRecorder&) = delete;

  /// Starts a new recording into `out` at `fps` frames per second (replacing any previous one).
  void start(const std::filesystem::path& out, double fps);
  void add(const LiveFrame& frame);
  /// Waits until every frame is written and closes the file; returns the frames written. Throws
  /// std::runtime_error when the file could not be written.
  std::size_t stop();
  bool active() const { return worker_.joinable(); }
  /// Frames written by the last finished recording (0 = none).
  std::size_t frames() const { return written_; }
  const std::filesystem::path& path() const { return path_; }
  /// Copies the finished recording to `out` (".mp4"). Throws std::invalid_argument when there is
  /// none yet or one is still being recorded.
  void saveAs(const std::filesystem::path& out) const;

 private:
  void run();
  std::thread worker_;
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<LiveFrame> queue_;
  bool done_ = false;
  std::filesystem::path path_;
  double fps_ = 30;
  std::size_t written_ = 0;
  std::string error_;
};

}  // namespace dqm::studio
