// dqmotion vision: frame sources (design §1.1, §5): a webcam (OpenCV VideoCapture by device index
// or /dev/video* path, requested size and fps) or a live stream in a named pipe (FIFO, e.g. a
// camera relayed by another process as y4m or MJPEG), a video file, an image file, or a folder of
// images (sorted by name, timestamped at a given fps). Frames are 8-bit BGR; t in seconds from the
// start (the container's timestamps when it has them; wall clock for cameras).
//
// End of stream vs. loss: files and folders end (next() returns false). A camera never ends: a
// read that fails is the camera lost (unplugged, driver gone, the pipe's writer died) and next()
// throws MediaError "<input>: camera lost after N frames ..." (or "... delivered no frame" when
// none came), once; the source is then closed and later calls return false. Other sources stay
// usable and new ones can be opened. A read blocks at most as long as the backend waits (V4L2:
// its select timeout, ~10 s; a pipe: until its writer writes or exits).
//
// Damage: an image of a folder that cannot be decoded is a missing frame: it is skipped (its
// frame number stays unused, so every frame keeps its own number and time) and named by
// missing(). A video that is cut or damaged simply ends early: compare the frames read with
// count(). FFmpeg's own log (one line per damaged packet, thousands for a damaged file) is
// silenced before the first video is opened (OPENCV_FFMPEG_LOGLEVEL=-8, AV_LOG_QUIET, read by
// OpenCV's FFmpeg backend once, when it starts; a value already set is kept), and OpenCV's log is
// lowered to errors unless OPENCV_LOG_LEVEL is set.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace dqm::vision {

/// Unreadable or unknown media: names the input. An invalid_argument (bad input, CLI exit 2).
class MediaError : public std::invalid_argument {
 public:
  MediaError(const std::string& input, const std::string& message) : std::invalid_argument(input + ": " + message) {}
};

struct Frame {
  cv::Mat bgr;
  double t = 0;
  std::int64_t index = 0;
};

struct SourceOptions {
  double fps = 30;          ///< frame rate given to image folders (and videos without timestamps)
  int width = 0, height = 0;  ///< requested camera size (0 = the camera's default)
  double camera_fps = 0;    ///< requested camera frame rate (0 = default)
};

enum class SourceKind { kCamera /* or a live stream in a FIFO */, kVideo, kImage, kImageFolder };

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// The next frame; false at the end. Throws MediaError when a frame cannot be decoded, and for
  /// a camera (kCamera) when it is lost (see the top of this header).
  virtual bool next(Frame& frame) = 0;
  virtual SourceKind kind() const = 0;
  /// Number of frames when known (files, folders), else nullopt (camera).
  virtual std::optional<long> count() const = 0;
  virtual double fps() const = 0;
  /// Inputs skipped so far because they could not be decoded (image folders: the file names).
  virtual std::vector<std::string> missing() const { return {}; }
  const std::string& name() const { return name_; }

 protected:
  std::string name_;
};

/// Opens `input`: a camera ("0", "1", … or /dev/videoN) or a FIFO (a live stream, kCamera: the
/// open waits for the pipe's writer), an image file (.jpg .jpeg .png .bmp .tif
/// .tiff .webp .ppm .pgm), a folder of such images, or any video file OpenCV can decode.
/// Throws MediaError when it does not exist or cannot be opened.
std::unique_ptr<FrameSource> openSource(const std::string& input, const SourceOptions& options = {});

/// True when the extension is one of the image extensions above (case-insensitive).
bool isImageFile(const std::filesystem::path& p);

}  // namespace dqm::vision
