// dqmotion capture: run the capture engine over a landmark file (design §1.2-1.3, §4.7-4.9, §7).
//
//   dqmotion capture LANDMARKS.jsonl --mode hand-planar|hand-spatial|joints|limbs
//       [--hand right|left] [--space planar|spatial] [--key-positions]
//       [--parts right-knee,left-upper-leg,...] [--angle-threshold DEG] [--distance-threshold PX]
//       [--threshold X --radius R] [--hysteresis F] [--window S] [--hold S]
//       [--point-threshold PX] [--seed-preset] [--smooth off|live|offline]
//       [--smooth-mincutoff HZ] [--smooth-beta B] [--gesture] [--columns dq|quat|euler|matrix]
//       [--points] [--poses ALL.csv] -o OUT.csv
//
// Output: a pose CSV per body part (design §7; the layout io/pose_csv.hpp reads: '# key: value'
// header lines, then t, frame and the chosen column set, plus a status column that readers
// ignore; frames without a pose are rows with empty pose cells). One part: OUT itself; several:
// OUT-<slug>.csv each. Joints default to the quat columns (identity rotation, then x,y,z); with
// --points, joint mode writes one points table instead (t,frame,part,x,y,z,status).
// With --key-positions OUT holds the key positions and --poses names an optional second file
// for the continuous poses. Key positions: capture/key_positions.hpp (a pause judged against its
// running mean, with hysteresis). Smoothing: capture/pose_filter.hpp (One Euro filter, Casiez et
// al. 2012): `live` filters each pose as it is recorded (before key-position detection),
// `offline` smooths the whole capture forward-backward (zero lag) and detects the key positions
// again on the smoothed poses.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "camera_options.hpp"
#include <spdlog/spdlog.h>

#include "command.hpp"
#include "interrupt.hpp"
#include "paths.hpp"
#include "stdout_output.hpp"

#ifdef DQM_HAVE_CAPTURE
#include "dqm/capture/capture.hpp"
#include "dqm/capture/identity.hpp"
#include "dqm/geometry/geometry.hpp"
#include "dqm/io/atomic_file.hpp"
#include "dqm/io/convert.hpp"
#include "dqm/io/landmarks_jsonl.hpp"
#include "dqm/io/number_format.hpp"

namespace dqm::cli {
namespace {

struct CaptureArgs {
  std::string input, output, poses_output;
  std::string mode, hand = "right", space = "spatial", parts, columns;  // columns "" = mode default
  bool key_positions = false, seed_preset = false, gesture = false, points = false;
  std::optional<double> threshold, hold, radius, point_threshold, min_visibility;
  std::optional<double> angle, distance, hysteresis, window;
  std::string smooth = "off";
  std::optional<double> smooth_mincutoff, smooth_beta;
  std::string segment = "longest";  ///< longest | first | all | N (1-based): which person's segment
  CameraOptions camera;             ///< --frame, --calibration, --fov
  // Resolved by runCapture (for the file headers).
  capture::KeyPositionOptions keys;
  capture::PoseFilterOptions filter;
  std::vector<capture::IdentitySplit> splits;  ///< where the tracker switched people
  std::string segmentLine;                     ///< what was kept, for the header and the summary
  std::vector<std::string> quality;            ///< the quality report (capture/quality.hpp)
};

std::string fmt(double v) { return io::formatDouble(v); }

double estimateFps(const capture::Capture& c) {
  if (c.frames < 2 || c.t_stop <= c.t_start) return 0;
  return static_cast<double>(c.frames - 1) / (c.t_stop - c.t_start);
}

/// The header of a capture CSV, as the `# key: value` lines io's writers put first. `part` names
/// the track ("right wrist") and `slug` its body-part slug ("right-wrist"; empty for a points
/// table of several parts). The keys `kind`, `body part`, `part`, `part kind` and `mode` are those
/// io/pose_csv.cpp reads (issue 13 item 7: key positions read back as key positions, one name per
/// part); io adds `columns` (and for euler files its `rotation order`) to a pose CSV.
io::PoseMetadata header(const std::string& what, bool keys, const capture::Capture& c, const std::string& part,
                        const std::string& slug, const CaptureArgs& a) {
  io::PoseMetadata md;
  auto add = [&](std::string key, std::string value) { md.entries.emplace_back(std::move(key), std::move(value)); };
  md.comments.emplace_back("dqmotion capture");
  add("what", what);
  add("kind", keys ? "key positions" : "captured");
  add("capture mode", capture::describe(c.mode));
  add("mode", std::string(capture::toString(c.mode.space)));
  add("body part", part);
  if (!slug.empty()) add("part", slug);
  if (!c.tracks.empty()) add("part kind", std::string(capture::toString(c.tracks.front().part.kind)));
  if (c.frame == capture::PoseFrame::kCamera)
    add("frame", "C (metres, origin at the camera's optical centre, x right, y up, z toward the viewer: the subject "
                 "has z < 0; docs/camera_frame.md)");
  else
    add("frame", "W (pixels of the source image, origin at the image centre, x right, y up, z toward the camera)");
  add("image size", std::to_string(c.width) + "x" + std::to_string(c.height));
  if (c.camera) add("camera", capture::describe(*c.camera));
  add("units", std::string(capture::unitOf(c.frame)) + (a.columns == "euler" ? ", degrees" : ""));
  add("source", a.input);
  // One person, never two (capture/identity.hpp): where the tracker switched people, and which
  // segment this file holds.
  for (const auto& l : a.quality) add("quality", l);
  std::string splits = std::to_string(a.splits.size());
  for (const auto& sp : a.splits) splits += "; frame " + std::to_string(sp.frame) + " t " + fmt(sp.t) + " s (" + sp.why + ")";
  add("identity splits", splits);
  add("segment", a.segmentLine);
  add("fps", io::formatDouble(estimateFps(c)) + " (from the timestamps)");
  if (a.smooth == "off") {
    add("smoothing", "off");
  } else {
    const capture::PoseFilterOptions f = a.filter;
    add("smoothing", "One Euro filter, " + a.smooth + " (mincutoff " + fmt(f.mincutoff) + " Hz, beta " + fmt(f.beta) +
                         " Hz per " + std::string(capture::unitOf(c.frame)) + "/s, dcutoff " + fmt(f.dcutoff) + " Hz)");
  }
  if (a.key_positions) {
    const capture::KeyPositionOptions& k = a.keys;
    const std::string u(capture::unitOf(c.frame));
    add("key positions", "enter within angle " + fmt(k.angle) + " deg, distance " + fmt(k.distance) + " " + u +
                             ", pose distance " + fmt(k.threshold) + " (R " + fmt(k.radius) + " " + u + "), joints " +
                             fmt(k.point_threshold) + " " + u + " (0 = not used) of the pause's running mean over a " +
                             fmt(k.window) + " s window; leave at " + fmt(k.hysteresis) + "x; hold " + fmt(k.hold) + " s");
  }
  return md;
}

struct Row {
  double t;
  std::int64_t frame;
  std::optional<DualQuaternion> pose;
  std::string_view status;
};

// Poses and marked frames merged in time order (marked frames become rows with empty cells).
std::vector<Row> rowsOf(const capture::Track& tr, bool keys) {
  std::vector<Row> rows;
  if (keys) {
    for (const auto& k : tr.key_positions) rows.push_back({k.t, k.frame, k.pose, "ok"});
    return rows;
  }
  std::size_t i = 0, j = 0;
  while (i < tr.poses.size() || j < tr.marked.size()) {
    const bool takePose = j >= tr.marked.size() ||
                          (i < tr.poses.size() && tr.poses[i].frame <= tr.marked[j].frame);
    if (takePose) {
      rows.push_back({tr.poses[i].t, tr.poses[i].frame, tr.poses[i].pose, "ok"});
      ++i;
    } else {
      rows.push_back({tr.marked[j].t, tr.marked[j].frame, std::nullopt, capture::toString(tr.marked[j].status)});
      ++j;
    }
  }
  return rows;
}

// Every file goes to a temporary beside it; all of a run's files are committed together at the
// end (io/atomic_file.hpp), so a failure leaves the earlier files as they were.
std::ostream& openOut(io::AtomicFileSet& files, const std::filesystem::path& p) {
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
  return files.add(p).stream();
}

std::filesystem::path partPath(const std::filesystem::path& out, const capture::Track& tr,
                               std::size_t tracks) {
  if (tracks <= 1) return out;
  return out.parent_path() /
         (out.stem().string() + "-" + capture::slug(tr.part) + out.extension().string());
}

// Through io's writers (pose_csv.hpp, convert.hpp): the same column sets, number format and checks
// as every other pose CSV and points table dqmotion writes.
std::vector<std::filesystem::path> writePoseCsv(io::AtomicFileSet& files, const std::filesystem::path& out,
                                                const capture::Capture& c, bool keys,
                                                const CaptureArgs& a) {
  const io::PoseColumns columns = io::parsePoseColumns(a.columns);
  std::vector<std::filesystem::path> written;
  for (const auto& tr : c.tracks) {
    const auto path = partPath(out, tr, c.tracks.size());
    io::PoseTable table;
    table.metadata = header(keys ? "key positions" : "captured poses", keys, c, capture::name(tr.part),
                            capture::slug(tr.part), a);
    table.lead = io::LeadColumns::kCapture;
    table.has_status = true;
    for (const Row& r : rowsOf(tr, keys)) {
      io::PoseRow row;
      row.t = r.t;
      row.frame = r.frame;
      row.pose = r.pose;
      row.status = std::string(r.status);
      table.rows.push_back(std::move(row));
    }
    std::ostream& o = openOut(files, path);
    o << io::formatPoseCsv(table, columns);
    if (!o) throw std::runtime_error("write failed: '" + path.string() + "'");
    written.push_back(path);
  }
  return written;
}

std::filesystem::path writePointsCsv(io::AtomicFileSet& files, const std::filesystem::path& out,
                                     const capture::Capture& c, bool keys, const CaptureArgs& a) {
  std::string parts;
  for (const auto& tr : c.tracks) parts += (parts.empty() ? "" : ", ") + capture::slug(tr.part);
  // One row per (frame, joint), frames in time order, joints in the selection's order.
  std::map<std::pair<double, std::int64_t>, std::vector<io::PointRow>> byFrame;
  for (const auto& tr : c.tracks)
    for (const Row& r : rowsOf(tr, keys))
      byFrame[{r.t, r.frame}].push_back(
          {r.t, r.frame, capture::slug(tr.part), r.pose ? std::optional<Vec3>(translation(*r.pose)) : std::nullopt,
           std::string(r.status)});
  std::vector<io::PointRow> rows;
  for (auto& [key, list] : byFrame)
    for (auto& row : list) rows.push_back(std::move(row));
  std::ostream& o = openOut(files, out);
  o << io::formatPointsCsv(header(keys ? "joint key positions (points)" : "joint trajectories (points)", keys, c, parts,
                                  "", a),
                           rows);
  if (!o) throw std::runtime_error("write failed: '" + out.string() + "'");
  return out;
}

/// The capture mode --mode, --hand / --parts and --key-positions ask for, into `ro`; kUsage (said)
/// when they do not fit together.
int modeOf(const CaptureArgs& a, capture::RecorderOptions& ro) {
  using namespace capture;
  CaptureKind kind;
  Space space = a.space == "planar" ? Space::kPlanar : Space::kSpatial;
  if (a.mode == "hand-planar" || a.mode == "hand-spatial") {
    kind = CaptureKind::kHand;
    space = a.mode == "hand-planar" ? Space::kPlanar : Space::kSpatial;
  } else if (a.mode == "joints") {
    kind = CaptureKind::kJoints;
  } else if (a.mode == "limbs") {
    kind = CaptureKind::kLimbs;
  } else {
    spdlog::error("dqmotion capture: --mode must be hand-planar, hand-spatial, joints or limbs");
    return kUsage;
  }
  ro.mode.kind = kind;
  ro.mode.space = space;
  ro.mode.key_positions = a.key_positions;
  if (kind == CaptureKind::kHand) {
    if (!a.parts.empty()) {
      spdlog::error("dqmotion capture: --parts is for joints and limbs; use --hand for the hand");
      return kUsage;
    }
    ro.mode.parts = {BodyPart::of(a.hand == "left" ? Hand::kLeft : Hand::kRight)};
  } else {
    const std::string list = a.parts.empty() ? (kind == CaptureKind::kJoints ? "all-joints" : "all-limbs")
                                             : a.parts;
    ro.mode.parts = parseBodyParts(list);
    const PartKind want = kind == CaptureKind::kJoints ? PartKind::kJoint : PartKind::kLimb;
    for (const auto& p : ro.mode.parts)
      if (p.kind != want) {
        spdlog::error(text("dqmotion capture: '", name(p), "' is not a ",
                           (want == PartKind::kJoint ? "joint" : "limb"), " (--mode ", a.mode, ")"));
        return kUsage;
      }
  }
  if (a.points && kind != CaptureKind::kJoints) {
    spdlog::error("dqmotion capture: --points is for --mode joints");
    return kUsage;
  }
  return kOk;
}

/// Every landmark frame of the input, read once, with progress: KiB of a regular file, or frames
/// from a pipe or standard input (issue 16 item 4); an interrupt stops the reading.
std::vector<capture::LandmarkFrame> readFrames(const std::string& input) {
  io::LandmarkJsonlReader reader(input);
  std::vector<capture::LandmarkFrame> frames;
  std::error_code ec;
  const bool sized = input != "-" && std::filesystem::is_regular_file(input, ec);
  const auto bytes = sized ? std::filesystem::file_size(input, ec) : std::uintmax_t{0};
  const bool kib = sized && !ec && bytes > 0;
  Progress reading("capture", kib ? static_cast<long>((bytes + 1023) / 1024) : 0, kib ? "KiB" : "frames");
  while (!interrupt::requested()) {
    auto f = reader.next();
    if (!f) break;
    frames.push_back(std::move(*f));
    reading.update(kib ? static_cast<long>(reader.bytesRead() / 1024) : static_cast<long>(frames.size()));
  }
  if (kib) reading.update(static_cast<long>((reader.bytesRead() + 1023) / 1024));
  return frames;
}

/// The key-position thresholds and the smoothing filter the options ask for, from the defaults
/// of the frame (metres in C); each validated (std::invalid_argument -> exit 2, naming the value).
void keyAndFilterOptions(const CaptureArgs& a, bool metric, capture::RecorderOptions& ro,
                         capture::PoseFilterOptions& filter) {
  using namespace capture;
  if (metric) ro.keys = KeyPositionOptions::metricDefaults();  // thresholds in metres
  if (a.seed_preset) ro.keys = KeyPositionOptions::seedPreset();
  if (a.threshold) ro.keys.threshold = *a.threshold;
  if (a.hold) ro.keys.hold = *a.hold;
  if (a.radius) ro.keys.radius = *a.radius;
  if (a.point_threshold) ro.keys.point_threshold = *a.point_threshold;
  if (a.angle) ro.keys.angle = *a.angle;
  if (a.distance) ro.keys.distance = *a.distance;
  if (a.hysteresis) ro.keys.hysteresis = *a.hysteresis;
  if (a.window) ro.keys.window = *a.window;
  if (a.min_visibility) ro.pose.min_visibility = *a.min_visibility;
  ro.keys.validate();
  filter = metric ? PoseFilterOptions::metricDefaults() : PoseFilterOptions{};
  if (a.smooth_mincutoff) filter.mincutoff = *a.smooth_mincutoff;
  if (a.smooth_beta) filter.beta = *a.smooth_beta;
  filter.validate();
  if (a.smooth == "live") ro.smoothing = filter;
}

/// What was captured, on stderr: the mode, the frame and camera, the quality report (kept in
/// args.quality for the headers), the identity splits and each part's poses and gaps.
void report(const capture::Capture& c, std::size_t read, const std::string& frameNote, CaptureArgs& args) {
  using namespace capture;
  spdlog::info(text("dqmotion capture: ", describe(c.mode), "; ", c.frames, " of ", read, " frames recorded, ",
                    c.width, "x", c.height, " px", (args.smooth == "off" ? "" : ", smoothing " + args.smooth)));
  spdlog::info(text("  frame: ", (c.frame == PoseFrame::kCamera ? "camera (C, metres)" : "pixels (W, px)")));
  if (c.camera) spdlog::info("  " + cameraLine("camera", *c.camera).substr(8));
  if (!frameNote.empty()) spdlog::info("  NOTE: " + frameNote);
  CaptureQuality q = assessCapture(c);  // issue 12 item 7: in every header and the summary
  q.frames_read = read;
  args.quality = describe(q);
  for (const auto& l : args.quality) {  // the assessment's "WARNING: ..." lines are warnings
    if (l.rfind("WARNING: ", 0) == 0) spdlog::warn("  " + l);
    else spdlog::info("  " + l);
  }
  if (!args.splits.empty()) {
    std::string w = text("  WARNING: the tracker switched people ", args.splits.size(), " time(s):");
    for (const auto& sp : args.splits) w += text(" frame ", sp.frame, " (", sp.why, ");");
    spdlog::warn(w + text(" segment ", args.segmentLine));
  }
  for (const auto& tr : c.tracks) {
    std::map<std::string_view, std::size_t> why;
    for (const auto& m : tr.marked) ++why[toString(m.status)];
    std::string line = text("  ", name(tr.part), ": ", tr.poses.size(), " poses");
    if (args.key_positions) line += text(", ", tr.key_positions.size(), " key positions");
    for (const auto& [w, k] : why) line += text(", ", k, " ", w);
    spdlog::info(line);
  }
}

int runCapture(const CaptureArgs& a) {
  using namespace capture;
  RecorderOptions ro;
  if (int rc = modeOf(a, ro)) return rc;
  const CaptureKind kind = ro.mode.kind;
  const Space space = ro.mode.space;
  CaptureArgs args = a;
  if (args.columns.empty()) args.columns = kind == CaptureKind::kJoints ? "quat" : "dq";
  try {
    io::parsePoseColumns(args.columns);  // validate before the work
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument("--columns must be dq, quat, euler or matrix, not '" + args.columns + "'");
  }
  const auto segmentChoice = SegmentChoice::parse(a.segment);
  if (!segmentChoice) throw std::invalid_argument("--segment " + a.segment + ": longest, first, all or a number >= 1");

  if (int rc = checkPaths("capture", {{"input", a.input}}, {{"-o", a.output}, {"--poses", a.poses_output}}))
    return rc;
  for (const NamedPath& o : {NamedPath{"-o", a.output}, NamedPath{"--poses", a.poses_output}})
    if (int rc = checkOutputExtension("capture", o, {".csv"}, a.points ? "a points CSV" : "a pose CSV")) return rc;
  interrupt::install();  // SIGINT / SIGTERM: stop reading, write what was captured, exit 130 / 143
  std::vector<LandmarkFrame> frames = readFrames(a.input);  // read once; split where the tracker switched people
  const std::size_t n = frames.size();
  args.splits = findIdentitySplits(frames);
  // The segments between splits; one is recorded, so no motion joins two people.
  const SegmentSelection sel = selectSegment(frames, args.splits, *segmentChoice);
  const std::size_t from = sel.begin, to = sel.end;
  args.segmentLine = sel.description;

  // The frame: C by PnP of the world landmarks (default for spatial capture), or W (px).
  const io::FrameChoice fc = resolveFrame(a.camera, space, std::span(frames).subspan(from, to - from));
  ro.frame = fc.frame;
  ro.camera = fc.camera;
  const bool metric = fc.frame == PoseFrame::kCamera;
  PoseFilterOptions filter;
  keyAndFilterOptions(a, metric, ro, filter);
  ro.control = a.gesture ? StartStop::kGesture : StartStop::kCommand;
  args.keys = ro.keys;
  args.filter = filter;
  Recorder rec(ro);

  double last_t = 0;
  {
    Progress recording("capture", static_cast<long>(to - from), "frames");
    for (std::size_t i = from; i < to; ++i) {
      if (i == from && !a.gesture) rec.start(frames[i].t);
      rec.push(frames[i]);
      last_t = frames[i].t;
      recording.update(static_cast<long>(i - from + 1));
    }
  }
  if (rec.recording()) rec.stop(last_t);
  Capture& c = rec.capture();
  if (a.smooth == "offline") smoothCaptureOffline(c, filter, ro.keys);  // zero lag, keys again
  if (interrupt::requested() && c.frames == 0) {
    spdlog::error(text("dqmotion capture: interrupted (", interrupt::signalName(),
                       ") before any frame was recorded: nothing written"));
    return interrupt::exitCode();
  }
  if (n == 0) throw std::invalid_argument(a.input + ": no landmark frames");
  if (c.frames == 0) {
    spdlog::error(text("dqmotion capture: nothing was recorded", (a.gesture ? " (no start gesture in the file)" : "")));
    return kBadInput;
  }

  report(c, n, fc.note, args);

  // no file written may be the input or another of the files (each part's name included)
  std::vector<NamedPath> outs;
  for (const auto& [label, out] : {std::pair<std::string, std::string>{"-o", a.output}, {"--poses", a.poses_output}}) {
    if (out.empty()) continue;
    if (args.points) outs.push_back({label, out});
    else for (const auto& tr : c.tracks) outs.push_back({label, partPath(out, tr, c.tracks.size())});
  }
  if (int rc = checkPaths("capture", {{"input", a.input}}, outs)) return rc;
  std::vector<std::filesystem::path> written;
  io::AtomicFileSet files;
  std::vector<io::PartsManifest> manifests;  // an earlier capture's parts that this one lacks go
  auto write = [&](const std::filesystem::path& out, bool keys) {
    std::vector<std::filesystem::path> paths;
    if (args.points) paths.push_back(writePointsCsv(files, out, c, keys, args));
    else paths = writePoseCsv(files, out, c, keys, args);
    manifests.emplace_back(out).record(files, paths);
    written.insert(written.end(), paths.begin(), paths.end());
  };
  write(a.output, a.key_positions);
  if (!a.poses_output.empty()) write(a.poses_output, false);
  files.commit();
  for (auto& m : manifests)
    for (const auto& p : m.finish())
      spdlog::info(text("dqmotion capture: removed ", p.string(),
                        " (a part of an earlier capture to the same name that this one does not have)"));
  for (const auto& p : written) std::cout << p.string() << "\n";
  if (interrupt::requested()) {
    std::string m = text("dqmotion capture: interrupted (", interrupt::signalName(), "): kept ", c.frames,
                         " frames (of ", n, " read) in");
    for (const auto& p : written) m += " " + shownOutput(p);
    spdlog::error(m);
    return interrupt::exitCode();
  }
  return kOk;
}

static Registrar reg_capture(
    "capture", "Capture hand, joint or limb poses and key positions from a landmark file", 20,
    [](CLI::App& app) -> Handler {
      auto a = std::make_shared<CaptureArgs>();
      app.add_option("landmarks", a->input, "landmark file (JSON Lines, design §7; - = standard input)")
          ->required()
          ->check(existingInput());  // missing or a folder: exit 2, as in every command
      app.add_option("-o,--output", a->output, "CSV to write (poses, or key positions with --key-positions)")
          ->required();
      app.add_option("--mode", a->mode, "hand-planar | hand-spatial | joints | limbs")->required();
      app.add_option("--hand", a->hand, "hand to capture: right | left (hand modes)")
          ->check(CLI::IsMember({"right", "left"}));
      app.add_option("--space", a->space, "joints/limbs: planar | spatial (default spatial)")
          ->check(CLI::IsMember({"planar", "spatial"}));
      app.add_option("--parts", a->parts,
                     "joints/limbs to capture, comma-separated slugs (right-knee,left-upper-leg,spine,"
                     "head,...; all-joints, all-limbs); default: all of the mode's kind");
      app.add_flag("--key-positions", a->key_positions,
                   "recognise key positions (pauses, design §4.7) and write them to -o");
      app.add_option("--poses", a->poses_output, "with --key-positions: also write the continuous poses here");
      const capture::KeyPositionOptions kd, km = capture::KeyPositionOptions::metricDefaults();
      const capture::PoseFilterOptions fd, fm = capture::PoseFilterOptions::metricDefaults();
      app.add_option("--angle-threshold", a->angle,
                     "key positions: a pause's recent mean stays within this rotation of its running "
                     "mean, degrees (default " + fmt(kd.angle) + "; 0 = not used)");
      app.add_option("--distance-threshold", a->distance,
                     "key positions: ... and within this distance, in the frame's units (default " +
                         fmt(kd.distance) + " px in W, " + fmt(km.distance) + " m in C; 0 = not used)");
      app.add_option("--threshold", a->threshold,
                     "key positions: ... and within this pose distance (math (3.4)-(3.7); default " +
                         fmt(kd.threshold) + "; 0 = not used)");
      app.add_option("--radius", a->radius,
                     "key positions: pose-distance radius R (default " + fmt(kd.radius) + " px in W, " +
                         fmt(km.radius) + " m in C)");
      app.add_option("--hysteresis", a->hysteresis,
                     "key positions: after a key, the pose must leave it by this factor times the "
                     "thresholds before the next (default " + fmt(kd.hysteresis) + ")");
      app.add_option("--window", a->window,
                     "key positions: seconds of poses in a pause's recent mean (default " +
                         fmt(kd.window) + ")");
      app.add_option("--hold", a->hold,
                     "key positions: seconds the pause must last (default " + fmt(kd.hold) + ")");
      app.add_option("--point-threshold", a->point_threshold,
                     "key positions of joints: distance threshold (default " + fmt(kd.point_threshold) +
                         " px in W, " + fmt(km.point_threshold) + " m in C)");
      app.add_flag("--seed-preset", a->seed_preset,
                   "key positions with the seed's R = 10000, pose-distance threshold 0.3 and no "
                   "angle or distance threshold");
      addFrameOptions(app, a->camera);
      app.add_option("--segment", a->segment,
                     "one person, never two: where the landmarks jump or the body changes size as no "
                     "person can (the tracker switched people) the recording splits into segments; "
                     "record the longest | first | all (joined, as before) | N (1-based) (default longest)")
          ->check([](const std::string& v) {
            return capture::SegmentChoice::parse(v) ? std::string() : std::string("longest, first, all or a number >= 1");
          });
      app.add_option("--smooth", a->smooth,
                     "One Euro smoothing of the poses: off | live (causal, as recorded) | offline "
                     "(forward-backward, zero lag) (default off)")
          ->check(CLI::IsMember({"off", "live", "offline"}));
      app.add_option("--smooth-mincutoff", a->smooth_mincutoff,
                     "smoothing: cutoff at rest, Hz (default " + fmt(fd.mincutoff) + ")");
      app.add_option("--smooth-beta", a->smooth_beta,
                     "smoothing: cutoff increase per unit/s of speed (default " + fmt(fd.beta) +
                         " per px/s in W, " + fmt(fm.beta) + " per m/s in C; a rotation counts as R = " +
                         fmt(fd.radius) + " px or " + fmt(fm.radius) + " m per radian)");
      app.add_option("--min-visibility", a->min_visibility,
                     "body landmarks below this visibility mark the frame (default 0.5)");
      app.add_flag("--gesture", a->gesture,
                   "record only between the start and stop gestures (index fingertip in the circle)");
      app.add_option("--columns", a->columns,
                     "pose columns: dq | quat | euler | matrix (default dq; joints: quat)")
          ->check(CLI::IsMember({"dq", "quat", "euler", "matrix"}));
      app.add_flag("--points", a->points,
                   "joints: one points table (t,frame,part,x,y,z,status) instead of a pose CSV per joint");
      app.footer(
          "Example: dqmotion capture take1.jsonl --mode limbs --parts spine,left-upper-leg "
          "--key-positions -o keys.csv");
      return [a] { return runCapture(*a); };
    });

}  // namespace
}  // namespace dqm::cli
#endif  // DQM_HAVE_CAPTURE
