#include "live.hpp"

#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <system_error>

#include "dqm/io/atomic_file.hpp"
#include "dqm/render/video_writer.hpp"
#include "dqm/vision/overlay.hpp"

namespace dqm::studio {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const char* toString(LiveState s) {
  switch (s) {
    case LiveState::kClosed: return "closed";
    case LiveState::kRunning: return "running";
    case LiveState::kPaused: return "paused";
    case LiveState::kEnded: return "ended";
    case LiveState::kLost: return "LOST";
  }
  return "?";
}

std::string LiveStatus::line() const {
  if (state == LiveState::kClosed) return "no live source";
  char buf[160];
  std::string s = description.empty() ? input : description;
  if (!camera) {
    if (count) std::snprintf(buf, sizeof buf, " %ld/%ld", position, *count);
    else std::snprintf(buf, sizeof buf, " frame %ld", position);
    s += buf;
  }
  if (state == LiveState::kLost) return s + " LOST: " + error;
  if (state != LiveState::kRunning) s += std::string(" ") + toString(state);
  if (loop) s += " loop";
  std::snprintf(buf, sizeof buf, ", camera %.1f fps, tracker %.1f fps", camera_fps, tracker_fps);
  s += buf;
  if (!tracker_problem.empty()) s += " (no landmarks: " + tracker_problem + ")";
  return s;
}

LiveSource::LiveSource(LiveOptions options) : opt_(std::move(options)) {}
LiveSource::~LiveSource() { close(); }

void LiveSource::close() {
  {
    std::lock_guard<std::mutex> lock(m_);
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::lock_guard<std::mutex> lock(m_);
  queue_.clear();
  status_.state = LiveState::kClosed;
}

void LiveSource::open(const std::string& input, bool paused) {
  close();
  {
    std::lock_guard<std::mutex> lock(m_);
    last_t_ = -1;
    last_frame_ = -1;
    status_ = LiveStatus{};
  }
  start(input, 0, 0, paused);
}

void LiveSource::reconnect() {
  std::string input;
  {
    std::lock_guard<std::mutex> lock(m_);
    input = status_.input;
  }
  if (input.empty()) throw std::invalid_argument("Reconnect: nothing was opened");
  close();
  double t0 = 0;
  std::int64_t f0 = 0;
  {
    std::lock_guard<std::mutex> lock(m_);
    const double fps = status_.fps > 0 ? status_.fps : 30;
    if (last_t_ >= 0) t0 = last_t_ + 1.0 / fps;
    f0 = last_frame_ + 1;
  }
  start(input, t0, f0);
}

void LiveSource::start(const std::string& input, double tOffset, std::int64_t frameOffset, bool paused) {
  {
    std::lock_guard<std::mutex> lock(m_);
    stop_ = false;
    paused_ = paused;
    steps_ = 0;
    const long delivered = status_.delivered;
    const bool loop = loop_;
    status_ = LiveStatus{};
    status_.state = paused ? LiveState::kPaused : LiveState::kRunning;
    status_.input = input;
    status_.delivered = delivered;
    status_.loop = loop;
  }
  thread_ = std::thread([this, input, tOffset, frameOffset] { run(input, tOffset, frameOffset); });
}

void LiveSource::setPaused(bool paused) {
  {
    std::lock_guard<std::mutex> lock(m_);
    paused_ = paused;
    if (!paused) steps_ = 0;
    if (status_.state == LiveState::kRunning || status_.state == LiveState::kPaused)
      status_.state = paused ? LiveState::kPaused : LiveState::kRunning;
  }
  cv_.notify_all();
}

void LiveSource::step() {
  {
    std::lock_guard<std::mutex> lock(m_);
    paused_ = true;
    ++steps_;
    if (status_.state == LiveState::kRunning) status_.state = LiveState::kPaused;
  }
  cv_.notify_all();
}

void LiveSource::setLoop(bool loop) {
  {
    std::lock_guard<std::mutex> lock(m_);
    loop_ = loop;
    status_.loop = loop;
  }
  cv_.notify_all();
}

std::vector<LiveFrame> LiveSource::take() {
  std::vector<LiveFrame> out;
  {
    std::lock_guard<std::mutex> lock(m_);
    out.assign(std::make_move_iterator(queue_.begin()), std::make_move_iterator(queue_.end()));
    queue_.clear();
  }
  cv_.notify_all();  // room for a waiting file reader
  return out;
}

LiveStatus LiveSource::status() const {
  std::lock_guard<std::mutex> lock(m_);
  return status_;
}

bool LiveSource::active() const {
  std::lock_guard<std::mutex> lock(m_);
  return status_.state != LiveState::kClosed;
}

void LiveSource::lost(const std::string& why) {
  std::lock_guard<std::mutex> lock(m_);
  status_.state = LiveState::kLost;
  status_.error = why;
}

struct LiveSource::Run {
  std::string input;
  std::unique_ptr<vision::HolisticTracker> tracker;
  /// The source -> tracker loop `dqmotion track` runs too (vision/tracked_stream.hpp): how the
  /// frames end (a file's end, a video cut short, a camera lost) is its rule.
  std::unique_ptr<vision::TrackedStream> stream;
  bool camera = false;
  double fps = 30;
  // Real-time pacing of files: frame t is due at wall_ref + (t - t_ref); re-anchored after a pause.
  Clock::time_point wall_ref{};
  double t_ref = 0;
  bool anchored = false;
  Clock::time_point last_delivered{};
};

std::unique_ptr<vision::FrameSource> LiveSource::openSource(const Run& r) {
  try {
    return vision::openSource(r.input, opt_.source);
  } catch (const std::exception& e) {
    lost(std::string("cannot open it: ") + e.what());
    return nullptr;
  }
}

/// The tracker, when tracking is on; one that cannot be made is said, and the video plays without
/// landmarks.
void LiveSource::startTracker(Run& r) {
  if (!opt_.track) {
    std::lock_guard<std::mutex> lock(m_);
    status_.tracker_problem = "tracking off";
    return;
  }
  try {
    r.tracker = std::make_unique<vision::HolisticTracker>(opt_.tracker);
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(m_);
    status_.tracker_problem = e.what();
  }
}

/// Waits until the next frame may be read: running, or paused with a step asked for.
bool LiveSource::waitForTurn(Run& r) {
  std::unique_lock<std::mutex> lock(m_);
  auto go = [&] { return stop_ || !paused_ || steps_ > 0; };
  status_.idle = !go();  // every frame read before is in the queue (tests wait for this)
  cv_.wait(lock, go);
  status_.idle = false;
  if (stop_) return false;
  if (paused_) {
    --steps_;
    r.anchored = false;
  }
  return true;
}

/// The source gave no frame: a camera lost or a file cut short is lost; a file that ended waits
/// for loop (or stop) and then opens again, the clock running on after its last frame.
bool LiveSource::atEnd(Run& r) {
  if (r.stream->end() != vision::StreamEnd::kEnded) {
    lost(r.stream->why());
    return false;
  }
  std::unique_lock<std::mutex> lock(m_);
  if (!loop_) {
    status_.state = LiveState::kEnded;
    cv_.wait(lock, [&] { return stop_ || loop_; });
    if (stop_) return false;
    status_.state = paused_ ? LiveState::kPaused : LiveState::kRunning;
  }
  const double tOffset = last_t_ + 1.0 / r.fps;
  const std::int64_t frameOffset = last_frame_ + 1;
  lock.unlock();
  auto src = openSource(r);
  if (!src) return false;
  r.stream->restart(std::move(src), tOffset, frameOffset);
  r.anchored = false;
  std::lock_guard<std::mutex> l2(m_);
  status_.position = 0;
  return true;
}

/// A file plays in real time (not paused): waits until frame time t is due.
bool LiveSource::pace(Run& r, double t) {
  bool paused = false;
  {
    std::lock_guard<std::mutex> lock(m_);
    paused = paused_;
  }
  if (!opt_.realtime || r.camera || paused) return true;
  if (!r.anchored) {
    r.wall_ref = Clock::now();
    r.t_ref = t;
    r.anchored = true;
    return true;
  }
  const auto due = r.wall_ref + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t - r.t_ref));
  std::unique_lock<std::mutex> lock(m_);
  cv_.wait_until(lock, due, [&] { return stop_ || paused_; });
  return !stop_;
}

/// Queues a tracked frame for the UI thread: a camera never waits for the UI (the oldest frames
/// go), a file waits for room.
bool LiveSource::deliver(Run& r, vision::TrackedFrame&& f) {
  const auto now = Clock::now();
  LiveFrame out;
  out.landmarks = std::move(f.landmarks);
  out.bgr = f.bgr;
  std::unique_lock<std::mutex> lock(m_);
  auto ema = [](double old, double x) { return old > 0 ? 0.9 * old + 0.1 * x : x; };
  if (r.tracker) status_.tracker_fps = ema(status_.tracker_fps, 1.0 / std::max(1e-6, f.track_seconds));
  if (r.last_delivered != Clock::time_point{})
    status_.camera_fps =
        ema(status_.camera_fps, 1.0 / std::max(1e-6, std::chrono::duration<double>(now - r.last_delivered).count()));
  r.last_delivered = now;
  if (r.camera) {
    while (queue_.size() >= opt_.queue) queue_.pop_front();
  } else {
    cv_.wait(lock, [&] { return stop_ || queue_.size() < opt_.queue; });
    if (stop_) return false;
  }
  status_.width = f.bgr.cols;
  status_.height = f.bgr.rows;
  status_.position = r.stream->read();
  ++status_.delivered;
  last_t_ = out.landmarks.t;
  last_frame_ = out.landmarks.frame;
  queue_.push_back(std::move(out));
  return true;
}

void LiveSource::run(std::string input, double tOffset, std::int64_t frameOffset) {
  Run r;
  r.input = std::move(input);
  auto src = openSource(r);
  if (!src) return;
  r.camera = src->kind() == vision::SourceKind::kCamera;
  r.fps = src->fps() > 0 ? src->fps() : 30;
  {
    std::lock_guard<std::mutex> lock(m_);
    status_.camera = r.camera;
    status_.fps = r.fps;
    status_.count = src->count();
    status_.description = r.camera ? "camera " + r.input : "video " + fs::path(r.input).filename().string();
  }
  startTracker(r);
  r.stream = std::make_unique<vision::TrackedStream>(std::move(src), r.tracker.get(), false, tOffset, frameOffset);
  while (waitForTurn(r)) {
    std::optional<vision::TrackedFrame> got;
    try {
      if (!r.stream->step([&](vision::TrackedFrame&& f) { got = std::move(f); })) {
        if (!atEnd(r)) return;
        continue;
      }
    } catch (const vision::MediaError& e) {
      lost(std::string("a frame could not be read: ") + e.what());
      return;
    } catch (const std::exception& e) {
      lost(std::string("the tracker failed: ") + e.what());
      return;
    }
    if (!pace(r, got->landmarks.t) || !deliver(r, std::move(*got))) return;
  }
}

// ---- the camera recording -------------------------------------------------------------------

CameraRecorder::~CameraRecorder() {
  try {
    if (active()) stop();
  } catch (const std::exception&) {
    // the error was the caller's to see through stop(); a destructor cannot report it
  }
}

void CameraRecorder::start(const fs::path& out, double fps) {
  if (active()) stop();
  path_ = out;
  fps_ = fps > 0 && std::isfinite(fps) ? fps : 30;
  written_ = 0;
  error_.clear();
  done_ = false;
  queue_.clear();
  std::error_code ec;
  fs::remove(out, ec);
  worker_ = std::thread([this] { run(); });
}

void CameraRecorder::add(const LiveFrame& frame) {
  if (!active()) return;
  {
    std::lock_guard<std::mutex> lock(m_);
    queue_.push_back(frame);  // shares the image (cv::Mat is reference counted)
  }
  cv_.notify_all();
}

std::size_t CameraRecorder::stop() {
  if (!active()) return written_;
  {
    std::lock_guard<std::mutex> lock(m_);
    done_ = true;
  }
  cv_.notify_all();
  worker_.join();
  if (!error_.empty()) throw std::runtime_error(error_);
  return written_;
}

void CameraRecorder::saveAs(const fs::path& out) const {
  if (worker_.joinable()) throw std::invalid_argument("Download camera recording: still recording; stop first");
  if (written_ == 0 || !fs::exists(path_))
    throw std::invalid_argument("Download camera recording: nothing recorded from a camera or video yet");
  if (!render::isMp4Path(out))  // the recording is an H.264 MP4: another name would lie about it
    throw std::invalid_argument("Download camera recording: " + out.string() + ": the name must end in .mp4");
  io::copyFileAtomically(path_, out);  // a failed or interrupted save leaves `out` as it was
}

void CameraRecorder::run() {
  // H.264 through render::VideoWriter (as `dqmotion track --overlay`): a temporary renamed over
  // path_ when the recording stops; frames of another size than the first are letterboxed into it.
  std::optional<render::VideoWriter> video;
  std::size_t n = 0;
  std::string error;
  try {
    render::VideoWriterOptions vo;
    vo.fps = fps_;
    vo.mismatch = render::VideoWriterOptions::Mismatch::kFit;
    vo.on_note = [](const std::string& s) { std::fprintf(stderr, "dqmotion-studio: camera recording: %s\n", s.c_str()); };
    video.emplace(path_, std::move(vo));
  } catch (const std::exception& e) {
    error = path_.string() + ": cannot write the camera recording: " + e.what();
  }
  while (true) {
    LiveFrame f;
    {
      std::unique_lock<std::mutex> lock(m_);
      cv_.wait(lock, [&] { return done_ || !queue_.empty(); });
      if (queue_.empty()) break;  // done and drained
      f = std::move(queue_.front());
      queue_.pop_front();
    }
    if (!error.empty() || f.bgr.empty()) continue;
    try {
      cv::Mat canvas = f.bgr.clone();
      vision::drawLandmarks(canvas, f.landmarks);
      video->write(canvas);
      ++n;
    } catch (const std::exception& e) {
      error = path_.string() + ": cannot write the camera recording: " + e.what();
    }
  }
  try {
    if (error.empty() && n > 0) video->finish();
  } catch (const std::exception& e) {
    error = e.what();
  }
  if (!error.empty()) n = 0;
  video.reset();  // unfinished: its temporary is removed
  std::lock_guard<std::mutex> lock(m_);
  written_ = n;
  error_ = error;
}

}  // namespace dqm::studio
