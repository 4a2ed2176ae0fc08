#include "dqm/vision/source.hpp"

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <mutex>

namespace dqm::vision {

namespace fs = std::filesystem;

bool isImageFile(const fs::path& p) {
  std::string e = p.extension().string();
  for (auto& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  static const char* kExt[] = {".jpg", ".jpeg", ".png", ".bmp", ".tif", ".tiff", ".webp", ".ppm", ".pgm"};
  return std::any_of(std::begin(kExt), std::end(kExt), [&](const char* x) { return e == x; });
}

namespace {

cv::Mat toBgr(const cv::Mat& m) {
  if (m.type() == CV_8UC3) return m;
  cv::Mat out;
  if (m.channels() == 1) cv::cvtColor(m, out, cv::COLOR_GRAY2BGR);
  else if (m.channels() == 4) cv::cvtColor(m, out, cv::COLOR_BGRA2BGR);
  else m.convertTo(out, CV_8UC3);
  return out;
}

class ImageListSource : public FrameSource {
 public:
  ImageListSource(std::string name, std::vector<fs::path> files, double fps, SourceKind kind)
      : files_(std::move(files)), fps_(fps), kind_(kind) {
    name_ = std::move(name);
  }
  bool next(Frame& f) override {
    cv::Mat img;
    for (; k_ < files_.size(); ++k_) {  // an undecodable image is a missing frame (header)
      img = cv::imread(files_[k_].string(), cv::IMREAD_COLOR);
      if (!img.empty()) break;
      if (kind_ == SourceKind::kImage) throw MediaError(files_[k_].string(), "cannot decode the image");
      missing_.push_back(files_[k_].string());
    }
    if (k_ >= files_.size()) return false;
    f.bgr = toBgr(img);
    f.index = static_cast<std::int64_t>(k_);
    f.t = static_cast<double>(k_) / fps_;
    ++k_;
    return true;
  }
  SourceKind kind() const override { return kind_; }
  std::optional<long> count() const override { return static_cast<long>(files_.size()); }
  double fps() const override { return fps_; }
  std::vector<std::string> missing() const override { return missing_; }

 private:
  std::vector<fs::path> files_;
  double fps_;
  SourceKind kind_;
  std::size_t k_ = 0;
  std::vector<std::string> missing_;
};

class CaptureSource : public FrameSource {
 public:
  CaptureSource(std::string name, cv::VideoCapture cap, SourceKind kind, double fallbackFps)
      : cap_(std::move(cap)), kind_(kind) {
    name_ = std::move(name);
    const double f = cap_.get(cv::CAP_PROP_FPS);
    fps_ = std::isfinite(f) && f > 0 && f < 1000 ? f : fallbackFps;
    const double n = cap_.get(cv::CAP_PROP_FRAME_COUNT);
    if (kind_ == SourceKind::kVideo && std::isfinite(n) && n > 0) count_ = static_cast<long>(n);
    start_ = std::chrono::steady_clock::now();
  }
  bool next(Frame& f) override {
    if (lost_) return false;
    cv::Mat img;  // a fresh buffer per frame: earlier frames may still be in use downstream
    if (!cap_.read(img) || img.empty()) {
      if (kind_ != SourceKind::kCamera) return false;  // a file's end
      // A camera has no end: a failed read is a lost camera (unplugged, driver gone, the
      // stream's writer died). Reported once, naming the source; the source is then closed.
      lost_ = true;
      cap_.release();
      if (k_ == 0) throw MediaError(name_, "camera lost: it delivered no frame");
      throw MediaError(name_, "camera lost after " + std::to_string(k_) + " frames (no further frame could be read)");
    }
    f.bgr = toBgr(img);
    f.index = k_;
    if (kind_ == SourceKind::kCamera) {
      f.t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    } else {
      // The container's timestamp of this frame; frame / fps when it has none or goes backwards.
      const double ms = cap_.get(cv::CAP_PROP_POS_MSEC);
      const double byIndex = static_cast<double>(k_) / fps_;
      f.t = std::isfinite(ms) && ms >= 0 && (k_ == 0 || ms / 1000.0 > last_t_) ? ms / 1000.0 : byIndex;
      if (k_ == 0 && f.t > 0.5) f.t = 0;  // some containers report the end of the first frame
    }
    if (k_ > 0 && f.t <= last_t_) f.t = last_t_ + 1.0 / fps_;
    last_t_ = f.t;
    ++k_;
    return true;
  }
  SourceKind kind() const override { return kind_; }
  std::optional<long> count() const override { return count_; }
  double fps() const override { return fps_; }

 private:
  cv::VideoCapture cap_;
  SourceKind kind_;
  double fps_ = 30;
  std::optional<long> count_;
  std::int64_t k_ = 0;
  double last_t_ = 0;
  bool lost_ = false;
  std::chrono::steady_clock::time_point start_;
};

/// Before the first VideoCapture: FFmpeg quiet, OpenCV's log at errors (header), unless set.
void quietCodecLogs() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (!std::getenv("OPENCV_FFMPEG_LOGLEVEL") && !std::getenv("OPENCV_FFMPEG_DEBUG"))
      setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0);  // AV_LOG_QUIET
    if (!std::getenv("OPENCV_LOG_LEVEL")) cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  });
}

bool allDigits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

}  // namespace

std::unique_ptr<FrameSource> openSource(const std::string& input, const SourceOptions& o) {
  if (o.fps <= 0 || !std::isfinite(o.fps)) throw std::invalid_argument("--fps must be positive");
  quietCodecLogs();
  // A named pipe is a live stream (e.g. a camera relayed by another process): it has no length,
  // cannot seek, and its end is the camera's loss, so it is a camera source opened by name.
  std::error_code fifoEc;
  const bool camera = allDigits(input) || input.rfind("/dev/video", 0) == 0 || fs::is_fifo(input, fifoEc);
  if (camera) {
    cv::VideoCapture cap;
    if (allDigits(input)) cap.open(std::stoi(input));
    else cap.open(input);
    if (!cap.isOpened()) throw MediaError(input, "cannot open the camera");
    if (o.width > 0) cap.set(cv::CAP_PROP_FRAME_WIDTH, o.width);
    if (o.height > 0) cap.set(cv::CAP_PROP_FRAME_HEIGHT, o.height);
    if (o.camera_fps > 0) cap.set(cv::CAP_PROP_FPS, o.camera_fps);
    return std::make_unique<CaptureSource>(input, std::move(cap), SourceKind::kCamera, o.camera_fps > 0 ? o.camera_fps : 30);
  }
  std::error_code ec;
  const fs::path p(input);
  if (!fs::exists(p, ec)) throw MediaError(input, "no such file or folder");
  if (fs::is_directory(p, ec)) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(p, ec))
      if (e.is_regular_file() && isImageFile(e.path())) files.push_back(e.path());
    if (files.empty()) throw MediaError(input, "folder holds no image files (.jpg, .png, ...)");
    std::sort(files.begin(), files.end());
    return std::make_unique<ImageListSource>(input, std::move(files), o.fps, SourceKind::kImageFolder);
  }
  if (isImageFile(p)) {
    if (cv::imread(input).empty()) throw MediaError(input, "cannot decode the image");
    return std::make_unique<ImageListSource>(input, std::vector<fs::path>{p}, o.fps, SourceKind::kImage);
  }
  cv::VideoCapture cap(input);
  if (!cap.isOpened()) throw MediaError(input, "cannot open as video (unknown format or corrupt file)");
  return std::make_unique<CaptureSource>(input, std::move(cap), SourceKind::kVideo, o.fps);
}

}  // namespace dqm::vision
