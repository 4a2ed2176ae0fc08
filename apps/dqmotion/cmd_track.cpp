// dqmotion track: the native Holistic tracker over a camera, video, image or folder of images
// (design §1.1, §5; issue 5). Writes one landmark line per input frame, in order (design §7).
// A camera lost mid-stream (vision/source.hpp) ends the run with one error line and exit 3; the
// frames read before it are tracked and written. SIGINT / SIGTERM (interrupt.hpp) end it after the
// current frame: the landmark file and the overlay video are closed as on a normal end, what was
// kept is said, exit 130 / 143. A video that ends before its container's frame count (cut or
// damaged) and images of a folder that cannot be decoded are warnings on stderr (exit 0; the
// frames that could be read are tracked, each under its own frame number).
//
//   dqmotion track INPUT -o LANDMARKS.jsonl [--complexity 0|1|2] [--fps F] [--overlay OUT.mp4]
//                  [--no-hands] [--models DIR] [--frames N] [--width W --height H]
#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>

#include <spdlog/spdlog.h>

#include "command.hpp"
#include "source_options.hpp"
#include "paths.hpp"
#include "stdout_output.hpp"
#include "interrupt.hpp"
#include "track_command.hpp"

#if DQM_HAVE_VISION
#include "dqm/render/video_writer.hpp"
#include "dqm/vision/holistic.hpp"
#include "dqm/vision/models.hpp"
#include "dqm/vision/overlay.hpp"
#include "dqm/vision/source.hpp"
#include "dqm/vision/tracked_stream.hpp"
#include "dqm/io/landmarks_jsonl.hpp"
#include "dqm/io/atomic_file.hpp"
#endif

namespace dqm::cli {
#if DQM_HAVE_VISION
using Writer = io::LandmarkJsonlWriter;  // design §7 landmark lines

int trackToFile(const TrackArgs& a, const CommandLog& log) {
  // The overlay is an H.264 MP4 (render::VideoWriter): another name would lie about its content.
  if (!a.overlay.empty() && !render::isMp4Path(a.overlay)) {
    log.error(text("dqmotion track: --overlay ", a.overlay,
                       ": the overlay is an H.264 video; its name must end in .mp4"));
    return kUsage;
  }
  // never the input as an output, nor both outputs one file; one writer per output at a time
  if (int rc = checkPaths("track", {{"input", a.input}}, {{"-o", a.output}, {"--overlay", a.overlay}}))
    return rc;
  if (int rc = checkOutputExtension("track", {"-o", a.output}, {".jsonl"}, "landmarks as JSON Lines"))
    return rc;
  const io::OutputLock outputLock(a.output);
  interrupt::install();
  auto source = vision::openSource(a.input, a.source);
  // The overlay: H.264, written to a temporary beside it and renamed when whole (also when
  // interrupted); images of a folder with another size than the first are letterboxed into it.
  std::optional<render::VideoWriter> video;
  if (!a.overlay.empty()) {
    render::VideoWriterOptions vo;
    vo.fps = source->fps();
    vo.mismatch = render::VideoWriterOptions::Mismatch::kFit;
    vo.on_note = [&log](const std::string& s) { log.warn("dqmotion track: warning: --overlay: " + s); };
    video.emplace(a.overlay, std::move(vo));
  }
  const bool still = source->kind() == vision::SourceKind::kImage;

  vision::TrackerOptions to;
  to.complexity = a.complexity;
  to.hands = !a.no_hands;
  to.models = vision::modelDirectory(a.models);
  to.smooth = !still;        // design §5: smoothing for video, off for single images
  to.static_image = still;
  vision::HolisticTracker tracker(to);

  Writer writer(a.output);
  long total = source->count().value_or(0);
  if (a.max_frames > 0 && (total == 0 || a.max_frames < total)) total = a.max_frames;
  std::optional<Progress> progress;
  if (a.progress) progress.emplace("track", total, "frames");

  long frames = 0, withPose = 0;
  auto emit = [&](vision::TrackedFrame&& f) {
    writer.write(f.landmarks);
    if (f.landmarks.pose) ++withPose;
    if (video) {
      cv::Mat canvas = f.bgr.clone();
      vision::drawLandmarks(canvas, f.landmarks);
      video->write(canvas);
    }
    ++frames;
    if (progress) progress->update(frames);
  };

  // The source -> tracker loop the studio's live source runs too (vision/tracked_stream.hpp),
  // pipelined: reading and tracking overlap. A camera lost ends it; the frames so far are kept.
  const auto t0 = std::chrono::steady_clock::now();
  vision::TrackedStream stream(std::move(source), &tracker, true);
  // SIGINT / SIGTERM: checked once per frame; the frame in the tracker is finished below.
  while ((a.max_frames <= 0 || stream.read() < a.max_frames) && !interrupt::requested() && stream.step(emit)) {
  }
  stream.finish(emit);
  if (frames > 0) writer.close();  // renamed over -o, whole (with no frame: see the throw below)
  std::optional<render::VideoResult> overlay;
  if (video && video->frames() > 0) overlay = video->finish();  // the MP4's index, renamed over --overlay
  if (overlay && overlay->fitted > 0)
    log.warn(text("dqmotion track: warning: --overlay: ", overlay->fitted, " of ", overlay->frames,
                      " frames had another size than the first (", overlay->frame_width, "x", overlay->frame_height,
                      ") and were scaled to fit, letterboxed"));
  if (progress) progress->finish();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (interrupt::requested()) {
    std::string msg = text("dqmotion track: interrupted (", interrupt::signalName(), "): kept ", frames,
                         " frames in ", shownOutput(a.output));
    if (overlay) msg += text(" and the overlay video ", a.overlay, " (", overlay->frames, " frames, whole)");
    log.error(msg);
    return interrupt::exitCode();
  }
  // Frames that could not be read: a cut or damaged video, undecodable images of a folder.
  for (const auto& m : stream.source().missing())
    log.warn(text("dqmotion track: warning: ", m, ": cannot decode the image; its frame is missing"));
  if (stream.end() == vision::StreamEnd::kTruncated)
    log.warn(text("dqmotion track: warning: ", stream.why(), " (", a.input, ")"));
  if (stream.end() == vision::StreamEnd::kLost) {  // one error line; the landmark file holds every frame read before
    log.error(text("dqmotion track: error: ", stream.why(), "; ", frames, " frames tracked and written to ",
                       shownOutput(a.output)));
    return kRuntime;
  }
  if (frames == 0) throw vision::MediaError(a.input, "no frames could be read");
  char summary[512];
  std::snprintf(summary, sizeof summary, "track: %ld frames, pose detected in %ld (%.1f%%), %.1f fps -> %s", frames,
                withPose, 100.0 * static_cast<double>(withPose) / static_cast<double>(frames),
                static_cast<double>(frames) / s, a.output.c_str());
  log.said(summary);
  return kOk;
}

static Registrar reg_track("track", "Track body and hand landmarks in a camera, video, image or image folder", 10,
                     [](CLI::App& app) -> Handler {
                       auto a = std::make_shared<TrackArgs>();
                       app.add_option("input", a->input,
                                      "camera index (0, 1, ...), /dev/videoN or a FIFO carrying a live stream, a "
                                      "video file, an image, or a folder of images (sorted by name)")
                           ->required();
                       app.add_option("-o,--output", a->output, "landmark file to write (JSON Lines, design §7)")
                           ->required();
                       app.add_option("--complexity", a->complexity, "pose model: 0 lite, 1 full, 2 heavy")
                           ->check(CLI::Range(0, 2));
                       addSourceOptions(app, a->source);
                       app.add_option("--overlay", a->overlay, "also write the video with the landmarks drawn: an H.264 MP4 (the name must end "
                                      "in .mp4; images of another size than the first are letterboxed into it)");
                       app.add_flag("--no-hands", a->no_hands, "track the body only");
                       app.add_option("--models", a->models,
                                      "model folder (default: $DQM_MODEL_DIR, else ~/.cache/dqmotion/models; "
                                      "fill it with scripts/fetch-models)");
                       app.add_option("--frames", a->max_frames, "stop after N frames");
                       app.footer(
                           "Exit status: 0 done (a video that ends before its container's frame count, or\n"
                           "images of a folder that cannot be decoded, are a warning on stderr naming what is\n"
                           "missing: \"the video ended after N of its M frames: the file is truncated or\n"
                           "damaged\"), 1 usage, 2 bad input, 3 runtime failure (a camera lost: the frames\n"
                           "before it are kept),\n"
                           "130 / 143 interrupted by SIGINT / SIGTERM (the current frame is finished, the\n"
                           "landmark file and the overlay video are closed whole, what was kept is said).\n"
                           "The overlay is H.264 (browsers play it); where OpenCV's FFmpeg has no H.264 encoder\n"
                           "it is MPEG-4 Part 2 with a warning saying so (DQM_VIDEO_H264=off forces that path,\n"
                           "DQM_VIDEO_H264=require makes it an error instead).\n\n"
                           "Example: dqmotion track /usr/share/doc/opencv-doc/examples/data/vtest.avi "
                           "-o vtest.jsonl --overlay vtest_overlay.mp4");
                       return [a] { return trackToFile(*a, CommandLog::console()); };
                     });
#else
static Registrar reg_track("track", "Track landmarks (not built: needs the vision library)", 10, [](CLI::App& app) -> Handler {
  app.allow_extras();
  return [] {
    spdlog::error("dqmotion track: this build has no vision library (OpenCV, XNNPACK, flatbuffers)");
    return kRuntime;
  };
});
#endif
}  // namespace dqm::cli
