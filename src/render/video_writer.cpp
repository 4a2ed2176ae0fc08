#include "dqm/render/video_writer.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <stdexcept>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "dqm/io/atomic_file.hpp"

namespace dqm::render {
namespace fs = std::filesystem;

std::string toString(VideoCodec c) {
  return c == VideoCodec::kH264 ? "H.264 (avc1)" : "MPEG-4 Part 2 (mp4v)";
}

std::string sampleEntry(VideoCodec c) {
  return c == VideoCodec::kH264 ? "avc1" : "mp4v";
}

H264Policy h264PolicyFromEnvironment() {
  const char* v = std::getenv("DQM_VIDEO_H264");
  const std::string s = v ? v : "";
  if (s.empty() || s == "auto") return H264Policy::kAuto;
  if (s == "off") return H264Policy::kOff;
  if (s == "require") return H264Policy::kRequire;
  throw std::invalid_argument("DQM_VIDEO_H264='" + s + "': use auto, off or require");
}

bool isMp4Path(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return e == ".mp4";
}

// ------------------------------------------------------------------------- MP4 boxes

namespace {

// Reads `n` bytes at `at` (big-endian fields, ISO/IEC 14496-12 §4.2); false when the file is
// shorter.
bool readAt(std::ifstream& in, std::uint64_t at, char* out, std::size_t n) {
  in.clear();
  in.seekg(static_cast<std::streamoff>(at));
  in.read(out, static_cast<std::streamsize>(n));
  return static_cast<std::size_t>(in.gcount()) == n;
}

std::uint64_t be(const char* b, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | static_cast<unsigned char>(b[i]);
  return v;
}

// Walks the boxes in [begin, end) of the file (ISO/IEC 14496-12 §4.2: 32-bit size and type;
// size 1 = a 64-bit size follows; size 0 = to the end of the parent), seeking past the payloads
// (mdat is never read) and descending into the containers on the way to stsd, whose entries
// (§8.5.2: version/flags, entry_count, then sample entries that are boxes themselves) are the
// sample entries collected.
void walk(std::ifstream& in, std::uint64_t begin, std::uint64_t end, std::vector<std::string>& out,
          const fs::path& path) {
  auto bad = [&](const std::string& why) {
    return RenderError(path.string() + ": not an MP4 (" + why + ")");
  };
  std::uint64_t at = begin;
  char h[16];
  while (at < end) {
    if (end - at < 8 || !readAt(in, at, h, 8)) throw bad("a box header is cut off");
    std::uint64_t size = be(h, 4);
    const std::string type(h + 4, 4);
    std::uint64_t header = 8;
    if (size == 1) {
      if (end - at < 16 || !readAt(in, at + 8, h + 8, 8)) throw bad("a box header is cut off");
      size = be(h + 8, 8);
      header = 16;
    } else if (size == 0) {
      size = end - at;
    }
    if (size < header || size > end - at) throw bad("box '" + type + "' does not fit its parent");
    const std::uint64_t body = at + header, next = at + size;
    if (type == "moov" || type == "trak" || type == "mdia" || type == "minf" || type == "stbl") {
      walk(in, body, next, out, path);
    } else if (type == "stsd") {
      if (next - body < 8 || !readAt(in, body, h, 8)) throw bad("stsd is cut off");
      const std::uint64_t count = be(h + 4, 4);
      std::uint64_t e = body + 8;
      for (std::uint64_t i = 0; i < count; ++i) {
        if (next - e < 8 || !readAt(in, e, h, 8)) throw bad("a sample entry is cut off");
        const std::uint64_t esize = be(h, 4);
        if (esize < 8 || esize > next - e) throw bad("a sample entry does not fit stsd");
        out.emplace_back(h + 4, 4);
        e += esize;
      }
    }
    at = next;
  }
}

}  // namespace

std::vector<std::string> mp4SampleEntries(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (!in || ec) throw RenderError("cannot read " + path.string());
  std::vector<std::string> out;
  walk(in, 0, size, out, path);
  return out;
}

// ------------------------------------------------------------------------- VideoWriter

struct VideoWriter::Impl {
  VideoWriterOptions opt;
  fs::path target;
  std::optional<io::AtomicFile> file;
  cv::VideoWriter writer;
  VideoCodec codec = VideoCodec::kH264;
  H264Policy policy = H264Policy::kAuto;
  cv::Size first{0, 0}, stored{0, 0};
  int frames = 0, fitted = 0;
  bool finished = false;
  std::vector<std::string> notes;

  void note(const std::string& s) {
    notes.push_back(s);
    if (opt.on_note) opt.on_note(s);
  }

  bool tryOpen(VideoCodec c, cv::Size size) {
    const int fourcc = c == VideoCodec::kH264 ? cv::VideoWriter::fourcc('a', 'v', 'c', '1')
                                              : cv::VideoWriter::fourcc('m', 'p', '4', 'v');
    // The FFmpeg backend only: another backend (GStreamer) could accept the fourcc and write a
    // different container or codec.
    try {
      writer.open(file->tempPath().string(), cv::CAP_FFMPEG, fourcc, opt.fps, size, true);
    } catch (const cv::Exception&) {
      return false;
    }
    if (writer.isOpened() && writer.getBackendName() != "FFMPEG") writer.release();
    return writer.isOpened();
  }

  void open(cv::Size size) {
    first = size;
    // H.264 4:2:0 stores chroma at half resolution in both directions (ISO/IEC 14496-10 §6.2), so
    // libx264 needs even sizes: pad (never crop) the odd ones.
    cv::Size h264{size.width + (size.width & 1), size.height + (size.height & 1)};
    const bool wantH264 = policy != H264Policy::kOff;
    if (wantH264 && tryOpen(VideoCodec::kH264, h264)) {
      codec = VideoCodec::kH264;
      stored = h264;
      if (h264 != size)
        note("frames of " + std::to_string(size.width) + "x" + std::to_string(size.height) +
             " are padded to " + std::to_string(h264.width) + "x" + std::to_string(h264.height) +
             " (H.264 needs even sizes): a black column on the right / a black row at the bottom");
      return;
    }
    const std::string why = policy == H264Policy::kOff
                                ? "H.264 is turned off (DQM_VIDEO_H264=off)"
                                : "OpenCV's FFmpeg backend has no H.264 (avc1) encoder";
    if (!opt.allow_fallback || policy == H264Policy::kRequire)
      throw RenderError(target.string() + ": " + why + "; no video written" +
                        (policy == H264Policy::kRequire ? " (DQM_VIDEO_H264=require)" : ""));
    if (!tryOpen(VideoCodec::kMpeg4Part2, size))
      throw RenderError(target.string() + ": " + why +
                        ", and MPEG-4 Part 2 (mp4v) cannot be opened either");
    codec = VideoCodec::kMpeg4Part2;
    stored = size;
    note(why + ": " + target.string() +
         " is written as MPEG-4 Part 2 (mp4v) instead, which video players read but browsers "
         "cannot play");
  }

  cv::Mat fit(const cv::Mat& bgr) {
    // Scale to fit the first frame's size, keeping the aspect ratio; centred on black.
    const double s = std::min(double(first.width) / bgr.cols, double(first.height) / bgr.rows);
    const cv::Size scaled{std::max(1, int(std::lround(bgr.cols * s))),
                          std::max(1, int(std::lround(bgr.rows * s)))};
    cv::Mat canvas(first, CV_8UC3, cv::Scalar(0, 0, 0)), small;
    cv::resize(bgr, small, scaled, 0, 0, s < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
    small.copyTo(canvas(cv::Rect((first.width - scaled.width) / 2,
                                 (first.height - scaled.height) / 2, scaled.width, scaled.height)));
    return canvas;
  }
};

VideoWriter::VideoWriter(fs::path target, VideoWriterOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.opt = std::move(options);
  m.target = std::move(target);
  if (!isMp4Path(m.target))
    throw std::invalid_argument(m.target.string() +
                                ": a video is written as MP4 (H.264); the name must end in .mp4");
  if (!(m.opt.fps > 0) || !std::isfinite(m.opt.fps))
    throw std::invalid_argument(m.target.string() + ": the frame rate must be positive");
  m.policy = h264PolicyFromEnvironment();
  m.file.emplace(m.target);
}

VideoWriter::~VideoWriter() {
  if (impl_ && !impl_->finished) discard();
}

void VideoWriter::write(const cv::Mat& frame) {
  Impl& m = *impl_;
  if (m.finished) throw RenderError(m.target.string() + ": the video is already finished");
  if (frame.empty()) throw RenderError(m.target.string() + ": an empty frame");
  if (frame.depth() != CV_8U) throw RenderError(m.target.string() + ": frames must be 8-bit");
  cv::Mat bgr;
  if (frame.channels() == 3)
    bgr = frame;
  else if (frame.channels() == 1)
    cv::cvtColor(frame, bgr, cv::COLOR_GRAY2BGR);
  else if (frame.channels() == 4)
    cv::cvtColor(frame, bgr, cv::COLOR_BGRA2BGR);
  else
    throw RenderError(m.target.string() + ": frames must have 1, 3 or 4 channels");
  if (!m.writer.isOpened()) m.open(bgr.size());
  if (bgr.size() != m.first) {
    const std::string sizes = std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) +
                              ", the video's " + std::to_string(m.first.width) + "x" +
                              std::to_string(m.first.height);
    if (m.opt.mismatch == VideoWriterOptions::Mismatch::kRefuse)
      throw RenderError(m.target.string() + ": frame " + std::to_string(m.frames) + " is " + sizes +
                        " (every frame must have the first one's size)");
    if (m.fitted == 0)
      m.note("frame " + std::to_string(m.frames) + " is " + sizes +
             ": frames of another size are scaled to fit, letterboxed in black");
    bgr = m.fit(bgr);
    ++m.fitted;
  }
  if (m.stored != m.first) {
    cv::Mat padded;
    cv::copyMakeBorder(bgr, padded, 0, m.stored.height - m.first.height, 0,
                       m.stored.width - m.first.width, cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0));
    bgr = padded;
  }
  m.writer.write(bgr);
  ++m.frames;
}

VideoResult VideoWriter::finish() {
  Impl& m = *impl_;
  if (m.finished) throw RenderError(m.target.string() + ": the video is already finished");
  if (m.frames == 0) {
    discard();
    throw RenderError(m.target.string() + ": no frames to write; nothing written");
  }
  m.writer.release();  // writes the MP4's index (moov)
  VideoResult r;
  r.path = m.target;
  r.codec = m.codec;
  r.frames = m.frames;
  r.width = m.stored.width;
  r.height = m.stored.height;
  r.frame_width = m.first.width;
  r.frame_height = m.first.height;
  r.fitted = m.fitted;
  r.fps = m.opt.fps;
  r.notes = m.notes;
  std::error_code ec;
  if (fs::is_regular_file(m.file->tempPath(), ec)) {
    std::vector<std::string> entries;
    try {
      entries = mp4SampleEntries(m.file->tempPath());
    } catch (const RenderError& e) {
      discard();
      throw RenderError(m.target.string() + ": the encoder wrote no readable MP4 (" + e.what() +
                        "); nothing written");
    }
    if (entries.size() != 1 || entries.front() != sampleEntry(m.codec)) {
      std::string got;
      for (const auto& s : entries) got += (got.empty() ? "" : ", ") + s;
      discard();
      throw RenderError(
          m.target.string() + ": opened as " + toString(m.codec) + " but the file holds " +
          (got.empty() ? std::string("no video track") : "'" + got + "'") + "; nothing written");
    }
    r.sample_entry = entries.front();
  }
  m.file->commit();  // renamed over the target whole
  m.finished = true;
  return r;
}

void VideoWriter::discard() noexcept {
  Impl& m = *impl_;
  try {
    if (m.writer.isOpened()) m.writer.release();
  } catch (...) {
  }
  if (m.file) m.file->discard();
  m.finished = true;
}

int VideoWriter::frames() const {
  return impl_->frames;
}
bool VideoWriter::finished() const {
  return impl_->finished;
}
VideoCodec VideoWriter::codec() const {
  return impl_->codec;
}
const std::vector<std::string>& VideoWriter::notes() const {
  return impl_->notes;
}
const fs::path& VideoWriter::target() const {
  return impl_->target;
}

}  // namespace dqm::render
