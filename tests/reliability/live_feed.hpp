// A camera that can disappear, for tests without a camera (design §6 "a camera that disappears
// mid-stream"): a named pipe (FIFO) fed by a child process with a live YUV4MPEG2 (y4m) stream of
// real video frames. dqm::vision::openSource takes a FIFO as a camera (SourceKind::kCamera,
// opened by name through OpenCV's VideoCapture, the FFmpeg backend), so reading it goes through
// the same code as a /dev/videoN path; SIGKILL on the feeder is the camera vanishing: the reader
// sees the pipe close, mid-frame.
//
// The child only calls async-signal-safe functions (open, write, nanosleep, kill, _exit): the
// stream is encoded in the parent before fork, so a multithreaded test process is safe to fork.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <cerrno>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace dqm::test {

/// A y4m stream: the header line and one "FRAME\n" + I420 planes chunk per frame.
struct Y4m {
  std::string header;
  std::vector<std::string> frames;
};

/// BGR frames (all one size; cropped to even width and height for 4:2:0) as y4m at `fps`.
inline Y4m y4mOf(const std::vector<cv::Mat>& bgr, int fps) {
  if (bgr.empty()) throw std::invalid_argument("y4mOf: no frames");
  const int w = bgr[0].cols & ~1, h = bgr[0].rows & ~1;
  Y4m out;
  // YUV4MPEG2 header: size, rate, progressive, square pixels, full-range 4:2:0 (C420jpeg).
  out.header = "YUV4MPEG2 W" + std::to_string(w) + " H" + std::to_string(h) + " F" + std::to_string(fps) +
               ":1 Ip A1:1 C420jpeg\n";
  for (const auto& f : bgr) {
    cv::Mat yuv;
    cv::cvtColor(f(cv::Rect(0, 0, w, h)), yuv, cv::COLOR_BGR2YUV_I420);
    std::string chunk = "FRAME\n";
    chunk.append(reinterpret_cast<const char*>(yuv.data), yuv.total() * yuv.elemSize());
    out.frames.push_back(std::move(chunk));
  }
  return out;
}

/// The first `n` frames of a video file (fewer if it is shorter).
inline std::vector<cv::Mat> videoFrames(const std::string& path, int n) {
  cv::VideoCapture cap(path);
  std::vector<cv::Mat> out;
  cv::Mat f;
  while (static_cast<int>(out.size()) < n && cap.read(f)) out.push_back(f.clone());
  return out;
}

/// Kills the test process if it is still running after `seconds` (a hang is a failure, not a
/// stuck CI job): SIGALRM's default action ends the process, which ctest reports.
struct Watchdog {
  explicit Watchdog(unsigned seconds) { ::alarm(seconds); }
  ~Watchdog() { ::alarm(0); }
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;
};

/// The FIFO and its feeder. The feeder writes the stream's frames in a loop, one per 1/fps
/// seconds, until kill(); with `dieAfter` > 0 it writes that many frames, then half of the next
/// one, and SIGKILLs itself (a deterministic "camera unplugged mid-frame").
class LiveFeed {
 public:
  LiveFeed(std::filesystem::path fifo, Y4m stream, double fps, long dieAfter = 0)
      : path_(std::move(fifo)), stream_(std::move(stream)) {
    std::filesystem::remove(path_);
    if (::mkfifo(path_.c_str(), 0600) != 0) throw std::runtime_error("mkfifo " + path_.string() + " failed");
    const long periodNs = static_cast<long>(1e9 / fps);
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      const int fd = ::open(path_.c_str(), O_WRONLY);  // waits for the reader
      if (fd < 0) ::_exit(2);
      if (!writeAll(fd, stream_.header.data(), stream_.header.size())) ::_exit(0);
      const timespec period{periodNs / 1000000000L, periodNs % 1000000000L};
      for (long k = 0;; ++k) {
        const std::string& f = stream_.frames[static_cast<std::size_t>(k) % stream_.frames.size()];
        if (dieAfter > 0 && k == dieAfter) {
          (void)writeAll(fd, f.data(), f.size() / 2);
          ::kill(::getpid(), SIGKILL);
        }
        if (!writeAll(fd, f.data(), f.size())) ::_exit(0);  // the reader went away
        ::nanosleep(&period, nullptr);
      }
    }
  }
  ~LiveFeed() {
    kill();
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  LiveFeed(const LiveFeed&) = delete;
  LiveFeed& operator=(const LiveFeed&) = delete;

  const std::filesystem::path& path() const { return path_; }
  /// SIGKILL the feeder (if still alive) and reap it; true if it died of SIGKILL.
  bool kill() {
    if (pid_ <= 0) return killed_;
    ::kill(pid_, SIGKILL);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    killed_ = WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
    pid_ = -1;
    return killed_;
  }

 private:
  static bool writeAll(int fd, const char* p, std::size_t n) {
    while (n > 0) {
      const ssize_t w = ::write(fd, p, n);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) return false;
      p += w;
      n -= static_cast<std::size_t>(w);
    }
    return true;
  }

  std::filesystem::path path_;
  Y4m stream_;
  pid_t pid_ = -1;
  bool killed_ = false;
};

}  // namespace dqm::test
