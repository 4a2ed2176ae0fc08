// dqmotion calibrate: camera intrinsics from a chessboard seen by the camera (issue 12 item 1;
// vision/calibration.hpp, docs/camera.md). Looks at every N-th frame of a video, an image folder
// or a live camera, finds the board's inner corners and fits fx, fy, cx, cy and the distortion
// with OpenCV's calibrateCamera; writes the calibration file (io/calibration_file.hpp), YAML or
// JSON by the extension, whole or not at all. A board never found is exit 2, saying in how many
// frames it was looked for. A live camera stops at --max-views views, or at SIGINT / SIGTERM
// (interrupt.hpp: the views found so far are calibrated and written when there are enough; exit
// 130 / 143).
//
//   dqmotion calibrate INPUT -o calib.yaml|calib.json [--board COLSxROWS] [--square MM]
//                      [--every N] [--max-views N] [--fps F] [--width W --height H]
#include <cstdio>
#include <iostream>
#include <string>

#include <spdlog/spdlog.h>

#include "command.hpp"
#include "source_options.hpp"
#include "interrupt.hpp"
#include "paths.hpp"

#if DQM_HAVE_VISION
#include "dqm/io/atomic_file.hpp"
#include "dqm/io/calibration_file.hpp"
#include "dqm/vision/calibration.hpp"
#include "dqm/vision/source.hpp"
#endif

namespace dqm::cli {
#if DQM_HAVE_VISION
namespace {

struct CalibrateArgs {
  std::string input, output, board = "9x6";
  double square = 25;
  int every = 1, maxViews = 40;
  vision::SourceOptions source;  ///< --fps, --width, --height (source_options.hpp)
};

int runCalibrate(const CalibrateArgs& a) {
  if (!io::calibrationFormatFor(a.output)) {
    spdlog::error(text("dqmotion calibrate: -o ", a.output, ": a calibration file is .yaml, .yml or .json"));
    return kUsage;
  }
  vision::CalibrationOptions o;
  {
    int cols = 0, rows = 0;
    char x = 0, extra = 0;
    if (std::sscanf(a.board.c_str(), "%d%c%d%c", &cols, &x, &rows, &extra) != 3 ||
        (x != 'x' && x != 'X')) {
      spdlog::error(text("dqmotion calibrate: --board ", a.board,
                         ": expected COLSxROWS inner corners, e.g. 9x6 (a board of 10x7 squares)"));
      return kUsage;
    }
    o.board_cols = cols;
    o.board_rows = rows;
  }
  o.square_mm = a.square;
  o.every = a.every;
  o.max_views = a.maxViews;
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    spdlog::error(text("dqmotion calibrate: ", e.what()));
    return kUsage;
  }
  if (int rc = checkPaths("calibrate", {{"input", a.input}}, {{"-o", a.output}})) return rc;
  const io::OutputLock outputLock(a.output);  // one writer per output, for the whole run
  interrupt::install();

  auto source = vision::openSource(a.input, a.source);
  const bool live = source->kind() == vision::SourceKind::kCamera;
  const long total = source->count().value_or(0);
  Progress progress("calibrate", total > 0 ? (total + a.every - 1) / a.every : 0, "frames");
  if (live)
    spdlog::info(text("dqmotion calibrate: show the ", a.board,
                      " board (inner corners) at many angles and distances; stops at ", a.maxViews,
                      " views or Ctrl-C"));
  int lastViews = 0;
  vision::CalibrationResult result;
  try {
    result = vision::calibrate(
        *source, o,
        [&](long frames, int views) {
          progress.update(frames);
          if (live && views != lastViews) {
            spdlog::info(text("dqmotion calibrate: view ", views, " of ", a.maxViews, " (frame ", frames, ")"));
            lastViews = views;
          }
        },
        [] { return interrupt::requested(); });
  } catch (const vision::ChessboardNotFound& e) {
    if (!interrupt::requested()) throw;
    progress.finish();
    spdlog::error(text("dqmotion calibrate: interrupted (", interrupt::signalName(), "): ", e.what(),
                       "; nothing written"));
    return interrupt::exitCode();
  }
  progress.finish();
  for (const auto& m : source->missing())
    spdlog::warn(text("dqmotion calibrate: warning: ", m, ": cannot decode the image; skipped"));

  io::CalibrationRecord rec;
  rec.intrinsics = result.intrinsics;
  rec.rms_px = result.rms_px;
  rec.views = result.views;
  rec.frames = result.frames;
  rec.board_cols = o.board_cols;
  rec.board_rows = o.board_rows;
  rec.square_mm = o.square_mm;
  io::writeCalibrationFile(a.output, rec);

  const auto& k = result.intrinsics;
  std::printf("calibrate: board %s found in %d of %ld frames looked at, %d views used\n",
              a.board.c_str(), result.views_found, result.frames, result.views);
  std::printf("calibrate: %dx%d  fx %.2f fy %.2f cx %.2f cy %.2f px (horizontal fov %.1f deg)\n",
              k.width, k.height, k.fx, k.fy, k.cx, k.cy, capture::horizontalFovDeg(k));
  std::printf("calibrate: distortion k1 %.5g k2 %.5g p1 %.5g p2 %.5g k3 %.5g\n", k.k1, k.k2, k.p1,
              k.p2, k.k3);
  std::printf("calibrate: rms reprojection error %.3f px -> %s\n", result.rms_px, a.output.c_str());
  if (result.rms_px > 1.0)
    spdlog::warn(
        "dqmotion calibrate: warning: the rms reprojection error is above 1 px: blurred "
        "or mis-detected "
        "views (check --board and --square, hold the board still)");
  if (interrupt::requested()) {
    spdlog::error(text("dqmotion calibrate: interrupted (", interrupt::signalName(), "): calibrated from the ",
                       result.views, " views found and written to ", a.output));
    return interrupt::exitCode();
  }
  return kOk;
}

}  // namespace

static Registrar reg_calibrate(
    "calibrate", "Camera intrinsics from a chessboard in a video, image folder or live camera", 5,
    [](CLI::App& app) -> Handler {
      auto a = std::make_shared<CalibrateArgs>();
      app.add_option(
             "input", a->input,
             "camera index (0, 1, ...), /dev/videoN or a FIFO, a video file, or a folder of images "
             "(sorted by name) showing the chessboard")
          ->required();
      app.add_option("-o,--output", a->output,
                     "calibration file to write: .yaml / .yml or .json (docs/camera.md)")
          ->required();
      app.add_option(
             "--board", a->board,
             "the board's INNER corners, columns x rows (default 9x6: a board of 10x7 squares)")
          ->type_name("COLSxROWS");
      app.add_option("--square", a->square,
                     "side of one square in mm (default 25; sets the units of the "
                     "board poses only, not the intrinsics)")
          ->type_name("MM")
          ->check(CLI::PositiveNumber);
      app.add_option("--every", a->every, "look at every N-th frame (default 1: all)")
          ->type_name("N")
          ->check(CLI::PositiveNumber);
      app.add_option(
             "--max-views", a->maxViews,
             "use at most N views (default 40), spread evenly over a video or folder; a camera "
             "stops when it has N")
          ->type_name("N")
          ->check(CLI::Range(3, 1000));
      addSourceOptions(app, a->source);
      app.footer(
          "Print a chessboard (e.g. OpenCV's pattern.png: 10x7 squares, 9x6 inner corners), hold "
          "it flat\n"
          "and show it at 10-40 different angles (tilted 15-45 deg) and distances, filling much of "
          "the\n"
          "picture; calibrate at the size you will capture at (another size of the same aspect "
          "ratio is\n"
          "scaled; another aspect ratio is refused). Without a calibration, commands assume a "
          "horizontal\n"
          "field of view of 60 deg (--fov), a typical laptop webcam.\n\n"
          "Exit status: 0 written, 1 usage, 2 bad input (a missing or unreadable input; the board "
          "found\n"
          "in fewer than 3 frames: the message says in how many frames it was looked for), 3 "
          "runtime\n"
          "failure, 130 / 143 interrupted (the views found are calibrated and written when "
          "enough).\n\n"
          "Example: dqmotion calibrate board_video.mp4 -o calib.yaml --board 9x6 --square 25 "
          "--every 5");
      return [a] { return runCalibrate(*a); };
    });
#else
static Registrar reg_calibrate("calibrate",
                     "Camera intrinsics from a chessboard (not built: needs the vision library)", 5,
                     [](CLI::App& app) -> Handler {
                       app.allow_extras();
                       return [] {
                         spdlog::error("dqmotion calibrate: this build has no vision library (OpenCV)");
                         return kRuntime;
                       };
                     });
#endif
}  // namespace dqm::cli
