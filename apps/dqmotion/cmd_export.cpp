// dqmotion export: convert between every file format (design §7), pick parts, resample as a
// designed motion. Input format from --format or the file's content (then its extension), output
// format from OUT's extension. The input is read once (a pipe, a FIFO, /dev/stdin or - work).
#include <filesystem>
#include <iostream>
#include <sstream>

#include <spdlog/spdlog.h>
#include <string>
#include <vector>

#include "camera_options.hpp"
#include "command.hpp"
#include "dqm/io/bvh.hpp"
#include "dqm/io/convert.hpp"
#include "dqm/io/formats.hpp"
#include "dqm/io/input.hpp"
#include "dqm/io/landmarks_jsonl.hpp"
#include "dqm/io/session.hpp"
#include "export_common.hpp"
#include "paths.hpp"
#include "stdout_output.hpp"

namespace dqm::cli {
namespace {

struct ExportArgs {
  std::string input, output;
  std::string columns = "dq", units = "m", axes = "OpenSim", image_size = "640x480", seed_mode = "auto";
  std::string space = "spatial";
  std::string format = "auto";
  double px_per_m = io::kDefaultPxPerM;
  std::vector<std::string> parts;
  std::vector<std::string> angles;  ///< .mot/.sto: joint angles to write (empty = all)
  CameraOptions camera;  ///< landmark input: --frame, --calibration, --fov
  std::string segment = "longest";
  ResampleArgs resample;
};

/// BVH from a session: the body skeleton needs its landmarks (embedded, or the landmark file it
/// names, relative to the session), read as a landmark JSONL input.
io::InputText bvhLandmarkInput(io::InputText in) {
  if (in.format != io::FileFormat::kSessionJson) return in;
  const io::Session s = io::parseSession(in.text, in.name);
  std::vector<capture::LandmarkFrame> frames = s.landmarks;
  if (frames.empty() && !s.landmark_file.empty()) {
    std::filesystem::path f(s.landmark_file);
    if (f.is_relative()) f = in.path.parent_path() / f;
    frames = io::readLandmarksJsonl(f.string());
  }
  if (frames.empty())
    throw std::invalid_argument(in.name + ": BVH needs the session's body landmarks, and this session holds none "
                                "(no embedded landmarks, no landmark file); nothing written");
  io::InputText l = std::move(in);
  l.text.clear();
  for (const auto& fr : frames) l.text += io::formatLandmarkLine(fr) + "\n";
  l.format = io::FileFormat::kLandmarksJsonl;
  return l;
}

/// The body skeleton (io/bvh.hpp) from the 33 landmarks in C; notes to stderr.
int writeBodyBvh(const io::TrackSet& set, const std::string& input, const std::filesystem::path& out) {
  if (set.frame != capture::PoseFrame::kCamera || !set.body_landmarks)
    throw std::invalid_argument(
        "BVH needs the 33 body landmarks in metres in the camera frame C (landmarks with world landmarks, "
        "without --parts or --frame pixels); this input gives " +
        std::string(set.body_landmarks ? "them in W pixels" : "no body landmarks") + "; nothing written");
  const io::BodyBvh b = io::bodyBvh(set.body_landmarks->t, set.body_landmarks->points);
  for (const auto& n : b.notes) spdlog::info("  note: " + n);
  if (int rc = checkPaths("export", {{"input", input}}, {{"-o", out}})) return rc;
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  const bool existed = std::filesystem::is_regular_file(out);
  io::writeBvh(out, b.bvh);
  if (existed) spdlog::info("dqmotion export: replaced " + out.string());
  std::cout << out.string() << "\n";
  return kOk;
}

int runExport(const ExportArgs& a) {
  io::ConvertOptions o;
  parseImageSize(a.image_size, o.width, o.height);
  o.columns = a.columns;
  o.units = io::trcUnitsFromString(a.units);
  o.axes = io::trcAxesFromString(a.axes);
  o.px_per_m = a.px_per_m;
  o.seed_mode = a.seed_mode == "planar"    ? io::SeedMode::kPlanar
                : a.seed_mode == "spatial" ? io::SeedMode::kSpatial
                                           : io::SeedMode::kAuto;
  io::CaptureSettings cs;  // landmark input: what to capture; other input: the parts to keep
  cs.space = capture::spaceFromString(a.space).value();  // CLI11 checked the word
  cs.parts = a.parts;
  cs.camera = settingsOf(a.camera);
  cs.segment = *capture::SegmentChoice::parse(a.segment);
  o.format = io::formatFromName(a.format);
  o.angles = a.angles;
  const auto outFmt = io::outputFormatFromExtension(a.output);
  if (outFmt != io::FileFormat::kPoseCsv && outFmt != io::FileFormat::kTrc && outFmt != io::FileFormat::kMot &&
      outFmt != io::FileFormat::kSeedTxt && outFmt != io::FileFormat::kSessionJson && outFmt != io::FileFormat::kBvh &&
      outFmt != io::FileFormat::kGltf) {
    spdlog::error(text("dqmotion export: cannot write '", a.output,
                       "': the output name must end in .csv, .trc, .mot, .sto, .txt, .json, .bvh, .glb or .gltf"));
    return kUsage;
  }
  if (int rc = checkPaths("export", {{"input", a.input}}, {{"-o", a.output}})) return rc;
  io::InputText in = io::readInput(a.input, o.format);  // read once; released once parsed
  const std::string inName = in.name;
  const auto inFmt = in.format;
  if (outFmt == io::FileFormat::kBvh) in = bvhLandmarkInput(std::move(in));
  io::TrackSet set = io::captureTracks(io::tracksFromInput(std::move(in), o), cs);
  spdlog::info("dqmotion export: read {} ({}): {} track(s)", inName, io::toString(inFmt), set.tracks.size());
  for (const auto& n : set.notes) spdlog::info("  note: " + n);
  if ((a.resample.samples > 0 || a.resample.rate > 0) && outFmt == io::FileFormat::kGltf) {
    // glTF holds the capture, its key positions and the motions designed through them (the
    // seed's object view): the motions are added, nothing is replaced
    for (const auto& n : addKeyPositionMotions(set, a.resample)) spdlog::info("  note: " + n);
  } else if (a.resample.samples > 0 || a.resample.rate > 0) {
    const auto notes = resampleTracks(set, a.resample);
    set.body_landmarks.reset();  // the output is the designed motions, not the captured landmarks
    for (const auto& n : notes) spdlog::info("  note: " + n);
  }
  const std::filesystem::path out(a.output);
  if (outFmt == io::FileFormat::kBvh) return writeBodyBvh(set, a.input, out);
  std::vector<NamedPath> outs;
  for (const auto& p : io::outputPaths(out, set)) outs.push_back({"-o", p});
  if (int rc = checkPaths("export", {{"input", a.input}}, outs)) return rc;
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  std::vector<std::filesystem::path> existed, removed;
  for (const auto& p : outs)
    if (std::filesystem::is_regular_file(p.path)) existed.push_back(p.path);
  for (const auto& l : io::leftOutBy(out, set))  // what the format cannot hold (issue 13 item 5)
    spdlog::info(text("dqmotion export: ", shownOutput(out, out.filename().string()), " leaves out ", l));
  const auto written = io::writeTracks(out, set, o, &removed);
  for (const auto& p : existed) spdlog::info("dqmotion export: replaced " + p.string());
  for (const auto& p : removed)
    spdlog::info(text("dqmotion export: removed ", p.string(), " (a part of an earlier export to ",
                      out.filename().string(), " that this one does not have)"));
  for (const auto& p : written) std::cout << p.string() << "\n";
  return kOk;
}

Registrar reg_export(
    "export",
    "Convert between file formats: pose CSV, paper tables, landmark JSONL, session JSON, seed "
    ".txt, OpenSim TRC; write .mot joint angles and glTF (.glb)",
    60, [](CLI::App& app) -> Handler {
      auto a = std::make_shared<ExportArgs>();
      app.footer(
          "The input format is recognised from the file's content (then its extension) unless\n"
          "--format names it; the output format comes from OUT's extension (.csv .trc .mot .sto\n"
          ".txt .json .bvh .glb .gltf). A TRC from landmarks holds the 33 body landmarks\n"
          "(MediaPipe's names) in metres in OpenSim's axes; a .mot/.sto the joint angles\n"
          "(docs/joint_angles.md); a .bvh the body skeleton in metres, Y up; a .glb/.gltf the\n"
          "animated skeleton, the key positions as frames key_1..key_n and, with --resample, the\n"
          "motion designed through each part's key positions as an animated object, in metres,\n"
          "Y up (docs/exports.md).\n"
          "IN may be a pipe, a FIFO, /dev/stdin or - (standard input): it is read once. Several\n"
          "tracks written to one .csv become OUT-<part>.csv. Notes on what was assumed go to\n"
          "stderr, the files written to stdout.\n\n"
          "Examples:\n"
          "  dqmotion export KeyPositions.txt -o keys.csv --columns euler\n"
          "  dqmotion export landmarks.jsonl -o markers.trc\n"
          "  dqmotion export landmarks.jsonl -o angles.mot\n"
          "  dqmotion export landmarks.jsonl -o body.bvh\n"
          "  dqmotion export landmarks.jsonl -o scene.glb --resample 100 --method bspline\n"
          "  dqmotion export session.json -o joints.trc --parts right-wrist,left-wrist --units m\n"
          "  dqmotion export table_3_1_planar.csv -o screw.csv --resample 101 --method screw");
      app.add_option("input", a->input, "Input file (- = standard input)")->required()->check(existingInput());
      app.add_option("--format", a->format, "Input format (default: recognised from the content)")
          ->check(CLI::IsMember({"auto", "csv", "paper-table", "jsonl", "json", "txt", "trc"}))
          ->capture_default_str();
      app.add_option("-o,--output", a->output, "Output file (.csv, .trc, .mot/.sto, .txt, .json, .bvh or .glb/.gltf)")->required();
      app.add_option("--columns", a->columns, "CSV column set")
          ->check(CLI::IsMember({"dq", "quat", "euler", "matrix"}))
          ->capture_default_str();
      app.add_option("--units", a->units,
                     "TRC units (default m: metres in the camera frame C; px = W pixels as they are)")
          ->check(CLI::IsMember({"mm", "m", "px"}))
          ->capture_default_str();
      app.add_option("--px-per-m", a->px_per_m,
                     "Pixels per metre for TRC mm/m (default 1000: 1 px = 1 mm); stated in the file")
          ->check(CLI::PositiveNumber)
          ->capture_default_str();
      app.add_option("--axes", a->axes,
                     "TRC axes: OpenSim (default; X forward = z, Y up, Z = subject's right = -x, the "
                     "rotation stated in the file) or W/C's own (x right, y up, z toward the camera)")
          ->check(CLI::IsMember({"W", "OpenSim", "w", "opensim"}))
          ->capture_default_str();
      app.add_option("--angles", a->angles,
                     ".mot/.sto: joint angles to write (default all; docs/joint_angles.md), e.g. "
                     "knee_flexion_r,elbow_flexion_l")
          ->delimiter(',');
      app.add_option("--parts", a->parts, "Tracks/body parts to keep (names or slugs, comma-separated)")
          ->delimiter(',');
      app.add_option("--image-size", a->image_size,
                     "Image size WxH assumed for seed .txt and paper-table positions (not recorded "
                     "in those files)")
          ->capture_default_str();
      app.add_option("--seed-mode", a->seed_mode, "Seed .txt input: planar, spatial or auto (recognised)")
          ->check(CLI::IsMember({"auto", "planar", "spatial"}))
          ->capture_default_str();
      addFrameOptions(app, a->camera);
      app.add_option("--segment", a->segment,
                     "landmark input: where the tracker switched people, keep the longest | first | all | N "
                     "(1-based) segment (default longest)")
          ->check([](const std::string& v) {
            return capture::SegmentChoice::parse(v) ? std::string() : std::string("longest, first, all or a number >= 1");
          });
      app.add_option("--space", a->space, "Landmark input: capture planar or spatial poses")
          ->check(CLI::IsMember({"planar", "spatial"}))
          ->capture_default_str();
      addResampleOptions(app, a->resample);
      return [a] { return runExport(*a); };
    });

}  // namespace
}  // namespace dqm::cli
