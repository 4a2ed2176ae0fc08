// dqmotion CLI: helpers shared by `export`, `run` and `demo` — resampling tracks as designed
// motions, designing every kind of motion from a track, and writing a folder of result files.
//
// Poses are dual quaternions (Q1..Q4, Q0_1..Q0_4; scalar last) in W (design §3), as in io/convert.hpp.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "dqm/io/convert.hpp"
#include "dqm/io/design.hpp"
#include "render_command.hpp"
#include "track_command.hpp"

namespace dqm::cli {

/// "640x480" -> 640, 480; throws std::invalid_argument.
void parseImageSize(const std::string& s, int& width, int& height);

struct ResampleArgs {
  std::size_t samples = 0;          ///< 0 = no resampling
  std::string method = "bspline";   ///< screw | bezier | bspline | interpolate | fit
  int degree = 3;
  std::string param = "uniform";    ///< uniform | chord | centripetal
  std::size_t controls = 0;         ///< fit: control poses (0 = by tolerance)
  double tolerance = 0.05;          ///< fit: pose-distance tolerance
  double radius = 0;                ///< R of the pose distance (0 = the frame's: 100 px, 0.1 m)
  double rate = 0;                  ///< samples per second over the track's duration (0: `samples` spread over it)
  double smoothing = 0;             ///< fit: λ of the second-difference penalty (MotionSpec::fit_smoothing)
};
void addResampleOptions(CLI::App& app, ResampleArgs& a);

/// Replace every track by the motion designed through its poses, sampled `samples` times (or at
/// `rate` Hz) evenly over the poses' own time span, so the duration is kept; each track's t is
/// seconds and u the motion parameter (through the motion's map u <-> t). A fit is split at gaps
/// (motion::designTimed): rows in a gap have no pose. Tracks without times: u = k/(N-1), no t.
/// Returns notes (degrees clamped, fallbacks). Needs the motion library (else invalid_argument).
std::vector<std::string> resampleTracks(io::TrackSet& set, const ResampleArgs& a);

/// glTF export (issue 14 item 4): append to `set` the motion designed through each key-position
/// track (every continuous track when there are none), sampled as resampleTracks does; the
/// captured tracks and landmarks stay. A track with fewer than 2 poses, or one a motion cannot be
/// designed from, is skipped with a note. Returns the notes.
std::vector<std::string> addKeyPositionMotions(io::TrackSet& set, const ResampleArgs& a);

/// One designed motion of a result folder: its definition (for the session) and what the one
/// design step made of it (io::TrackDesign: the samples, u and t, the label, the notes).
struct SessionMotion {
  io::MotionDefinition definition;
  io::TrackDesign design;
};

/// Every kind of motion from one key-position track: screw, Bézier, B-spline approximation
/// (degree 3, lowered when there are fewer keys), global interpolation (uniform, chord and
/// centripetal), and — for a continuous track (`fitData` non-empty) — the least-squares fit.
/// Methods that fail on these keys are reported in `failures` and skipped. `fitOnly`: only the
/// fit of `fitData` (a part with fewer than 2 key positions: issue 19 item 7).
std::vector<SessionMotion> designEveryMotion(const io::PoseTrack& keys, const io::PoseTrack* fitData,
                                              std::size_t samples, std::vector<std::string>& failures,
                                              bool fitOnly = false, double radius = 100);

/// True when this build has the motion library.
bool haveMotion();

/// The files a result folder holds, for the summary printed at the end.
struct Written {
  std::vector<std::filesystem::path> files;
  std::vector<std::string> skipped;  ///< what was not written, and why
  std::vector<std::string> notes;    ///< what a writer remarked (held frames, uneven times)
};

/// The file formats a result folder gets (`run --formats`, issue 14 item 6); the session JSON is
/// always written (it is the record the others are made from). Names: csv, trc, txt (the seed
/// app's .txt), mot (joint angles), bvh (the body skeleton), glb (glTF scene), html (the viewer).
struct ResultFormats {
  bool csv = true, trc = true, txt = true, mot = true, bvh = true, glb = true, html = true;
  /// "csv,trc,glb" -> those only; "all" -> every one. Throws std::invalid_argument naming an
  /// unknown name.
  static ResultFormats parse(const std::vector<std::string>& names);
  static const std::vector<std::string>& names();
};

/// Write into `dir`, as `f` asks: CSV (every track and every motion, in `columns`), TRC (the 33
/// body landmarks, else the joint tracks), the seed .txt (when the tracks fit it), angles.mot
/// (joint angles, when the capture kept the body landmarks), body.bvh (the skeleton, body
/// landmarks in C), scene.glb (the capture, its key positions and every designed motion), and
/// always session.json (captures + motion definitions + motion samples). What a format cannot
/// hold goes to `skipped` with the reason.
Written writeResults(const std::filesystem::path& dir, const io::TrackSet& captured,
                     const std::vector<SessionMotion>& motions, const std::string& columns,
                     const io::Session* sessionBase = nullptr, const ResultFormats& f = {});

#if DQM_HAVE_VISION
/// `dqmotion track` in this process (track_command.hpp) with no progress lines, what it says
/// appended to `log`; its exit code, an exception mapped as the command's would be (bad input 2,
/// any other failure 3) and its message logged.
int trackInto(TrackArgs a, const std::filesystem::path& log);
#endif

#if DQM_HAVE_RENDER
/// One picture by `dqmotion render` in this process (render_command.hpp), to `out` and its .svg,
/// what it says appended to `log`; the files go to w.files, or why not to w.skipped ("<what>
/// (<file>): <why>, see <log>"). One figure at a time in the process.
void renderPicture(RenderOptions o, const std::filesystem::path& out, const std::filesystem::path& log,
                   const std::string& what, Written& w);
#endif

/// Options of the landmarks -> capture -> key positions -> motions -> files (+ pictures) pipeline.
struct PipelineOptions {
  capture::Space space = capture::Space::kSpatial;  ///< capture space
  std::vector<std::string> parts;  ///< empty: every joint, every limb, the right hand
  std::string columns = "dq";      ///< CSV column set
  std::size_t samples = 101;       ///< samples per designed motion
  bool pictures = true;            ///< PNG figures and plots (when the render library is built)
  std::string landmark_reference;  ///< the session's landmark file reference ("" = the input path)
  io::CameraSettings camera;       ///< frame and camera of spatial capture (io/camera_settings.hpp)
  capture::SegmentChoice segment;  ///< which person's segment to keep (capture/identity.hpp)
  ResultFormats formats;           ///< which files the folder gets (`--formats`)
};

struct PipelineResult {
  Written written;
  std::vector<std::string> notes;     ///< what reading/capture/design assumed or remarked
  std::size_t tracks = 0, motions = 0;
};

/// Capture a landmark JSONL file, design every motion from each part's key positions (and fit its
/// continuous capture), write CSV/TRC/seed .txt/session JSON and pictures into `dir`.
PipelineResult processLandmarks(const std::filesystem::path& jsonl, const std::filesystem::path& dir,
                                const PipelineOptions& o);

/// Pictures (via `dqmotion render`) of the track CSVs written into `dir` (writeResults) for the
/// tracks of `captured`, per kind of part: every motion over the key positions, and plots of
/// coordinates / limb angles. Adds to `w`; skipped when this build has no render library or
/// rendering fails (the reason goes to w.skipped).
void renderPictures(const std::filesystem::path& dir, const io::TrackSet& captured, Written& w);

}  // namespace dqm::cli
