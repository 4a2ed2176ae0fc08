// dqmotion render: the one MP4 writer behind every video dqmotion writes (`track --overlay`, and
// so `run` and `demo`; `render -o OUT.mp4`; the studio's camera recording and view video) —
// issue 14 item 5, issue 13 item 5.
//
// Storage: frames are cv::Mat, 8-bit BGR (OpenCV's order; 1-channel grey and 4-channel BGRA are
// converted), rows top to bottom. The file is an MP4 (ISO/IEC 14496-12) holding one H.264 track
// (ISO/IEC 14496-10, sample entry `avc1`, ISO/IEC 14496-15 §5.4), which browsers play.
//
// What it does:
//   - Encodes H.264 through OpenCV's FFmpeg backend (cv::CAP_FFMPEG, fourcc `avc1`; Debian's
//     libavcodec uses libx264). Opening with that backend and codec is checked, and on finish() the
//     written file's sample entry is read back from its boxes (mp4SampleEntries) and must be the
//     codec opened.
//   - When the H.264 encoder is missing: falls back to MPEG-4 Part 2 (`mp4v`, which browsers
//     cannot play) with a note that says so, or — when fallback is off — throws RenderError.
//     The environment variable DQM_VIDEO_H264 forces either path: `off` behaves as if the H.264
//     encoder were missing (the fallback, or the error), `require` turns the fallback off (a
//     missing encoder is an error); unset or `auto` is the default.
//   - H.264 (4:2:0) needs even frame sizes: an odd width or height is padded with one black column
//     on the right / one black row at the bottom (never cropped), and a note says so.
//   - Frames whose size differs from the first frame's are refused (RenderError) or, with
//     Mismatch::kFit, scaled to fit the first frame's size keeping their aspect (letterboxed in
//     black); the first such frame gives a note, VideoResult::fitted counts them.
//   - Writes to a hidden temporary beside the target (io::AtomicFile, same extension) and renames
//   it
//     over the target in finish(): the target never holds half a video. Without finish() (an
//     exception, discard()) the temporary is removed and the target stays as it was. A run that is
//     interrupted (SIGINT/SIGTERM, apps/dqmotion/interrupt.hpp) calls finish() on the frames it
//     has: the video it keeps is whole and playable. A SIGKILL can leave a hidden .<name>.tmp-*
//     file.
//   - The target must end in .mp4 (any case): another extension is refused (std::invalid_argument)
//     before anything is written, so a name never lies about its content.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "dqm/render/error.hpp"  // RenderError

namespace dqm::render {

enum class VideoCodec { kH264, kMpeg4Part2 };
/// "H.264 (avc1)" / "MPEG-4 Part 2 (mp4v)".
std::string toString(VideoCodec c);
/// The MP4 sample entry of the codec: "avc1" / "mp4v".
std::string sampleEntry(VideoCodec c);

/// How DQM_VIDEO_H264 asks for H.264 (see the file comment).
enum class H264Policy { kAuto, kOff, kRequire };
/// DQM_VIDEO_H264 read now: unset, "" or "auto" = kAuto, "off" = kOff, "require" = kRequire.
/// Throws std::invalid_argument naming the variable for any other value.
H264Policy h264PolicyFromEnvironment();

struct VideoWriterOptions {
  double fps = 30;
  /// Frames of another size than the first: refused, or scaled to fit (letterboxed).
  enum class Mismatch { kRefuse, kFit } mismatch = Mismatch::kRefuse;
  /// H.264 missing: write MPEG-4 Part 2 with a note (true) or throw RenderError (false).
  /// DQM_VIDEO_H264=require turns it off too.
  bool allow_fallback = true;
  /// Called with each note as it arises (the codec fallback, padding, the first fitted frame);
  /// the notes are also kept in VideoResult::notes.
  std::function<void(const std::string&)> on_note;
};

/// What finish() wrote.
struct VideoResult {
  std::filesystem::path path;
  VideoCodec codec = VideoCodec::kH264;
  std::string sample_entry;  ///< read back from the file's boxes
  int frames = 0;
  int width = 0, height = 0;            ///< stored size (padded to even for H.264)
  int frame_width = 0, frame_height = 0;  ///< the first frame's size
  int fitted = 0;                       ///< frames scaled to fit (Mismatch::kFit)
  double fps = 0;
  std::vector<std::string> notes;
};

/// True when the path's extension is .mp4 (any case): what VideoWriter accepts.
bool isMp4Path(const std::filesystem::path& p);

class VideoWriter {
 public:
  /// Checks the extension (std::invalid_argument), locks `target` and creates the temporary
  /// (io::AtomicFile: io::OutputBusy, std::runtime_error); the encoder opens on the first frame,
  /// at that frame's size. Throws std::invalid_argument for fps <= 0 or not finite.
  explicit VideoWriter(std::filesystem::path target, VideoWriterOptions options = {});
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Adds one frame (see Storage). Throws RenderError for an empty frame, an unsupported type, a
  /// size other than the first (Mismatch::kRefuse), or when no encoder opens.
  void write(const cv::Mat& frame);
  /// Closes the encoder, checks the file's sample entry, renames it over the target. Throws
  /// RenderError when no frame was written or the file is not what was opened (the temporary is
  /// then removed, the target untouched). Once only.
  VideoResult finish();
  /// Removes the temporary; the target stays as it was.
  void discard() noexcept;

  int frames() const;
  bool finished() const;
  /// The codec the encoder opened with (H.264 until the first frame).
  VideoCodec codec() const;
  const std::vector<std::string>& notes() const;
  const std::filesystem::path& target() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The sample entries (4-character codes such as "avc1", "mp4v") of every track of an MP4 file,
/// read from its boxes (ISO/IEC 14496-12 §4.2 box header, §8.5.2 stsd): moov/trak/mdia/minf/stbl/
/// stsd. Throws RenderError when the file cannot be read or its boxes do not fit their parents.
std::vector<std::string> mp4SampleEntries(const std::filesystem::path& path);

}  // namespace dqm::render
