// dqmotion design: rational motions through / near key positions (design §4.1-4.6).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include <spdlog/spdlog.h>

#include "command.hpp"
#include "design_jobs.hpp"
#include "dqm/io/atomic_file.hpp"
#include "dqm/io/design.hpp"
#include "dqm/io/gltf.hpp"
#include "dqm/io/input.hpp"
#include "dqm/io/paper_tables.hpp"
#include "dqm/io/number_format.hpp"
#include "paths.hpp"

namespace dqm::cli {

namespace {

void copyKey(const io::PoseMetadata& from, io::PoseMetadata& to, const char* key) {
  if (const std::string* v = from.find(key)) to.set(key, *v);
}

/// The control points of every piece (labels P<j>, or piece<i>-P<j> when the fit has pieces), with
/// the degree, the knots of a single piece and what the column set keeps of the weights.
io::PoseTable controlPointsTable(const DesignJob& job, const io::PoseTable& in, const std::string& inName,
                                 const io::TrackDesign& d) {
  const io::DesignPiece& first = d.pieces.front();
  const bool pieces = d.pieces.size() > 1;
  io::PoseTable cp;
  cp.has_label = true;
  cp.metadata.set("kind", "control points of " + d.description);
  cp.metadata.set("degree", std::to_string(first.degree));
  if (!pieces && !first.knots.empty()) {
    std::string U;
    for (double x : first.knots) U += (U.empty() ? "" : " ") + io::formatDouble(x);
    cp.metadata.set("knots", U);
  }
  if (pieces) cp.metadata.set("pieces", std::to_string(d.pieces.size()) + " (labels piece<i>-P<j>; each piece has its own knots)");
  cp.metadata.set("weights", job.columns == io::PoseColumns::kDualQuat
                                 ? "kept (homogeneous dual quaternions)"
                                 : "lost (this column set holds poses only; use --columns dq)");
  for (const char* k : {"mode", "body part", "part", "part kind", "frame", "units", "image size"})
    copyKey(in.metadata, cp.metadata, k);
  cp.metadata.set("source", "designed from " + inName);
  for (std::size_t pi = 0; pi < d.pieces.size(); ++pi) {
    const auto& cps = d.pieces[pi].controls;
    for (std::size_t i = 0; i < cps.size(); ++i) {
      io::PoseRow r;
      r.label = (pieces ? "piece" + std::to_string(pi + 1) + "-" : std::string()) + "P" + std::to_string(i);
      r.pose = cps[i];
      cp.rows.push_back(std::move(r));
    }
  }
  return cp;
}

/// What the motion file says of its design: method, degree, knots, the fit's controls and error,
/// how it was sampled and what the poses are.
void describeDesign(const DesignJob& job, const io::TrackDesign& d, bool timed, io::PoseMetadata& md) {
  const motion::MotionSpec& spec = job.spec;
  md.set("kind", d.description);
  md.set("method", motion::toString(spec.method));
  md.set("degree", std::to_string(d.info.degree));
  if (spec.method == motion::Method::kInterpolate || spec.method == motion::Method::kFit)
    md.set("parametrisation", motion::toString(spec.param));
  if (spec.method == motion::Method::kInterpolate)
    md.set("knots", d.info.uniform_knots_fallback || spec.param != motion::Parametrization::kUniform
                        ? "averaged (NURBS Book eqn 9.8)"
                        : "clamped uniform (math (2.20))");
  if (spec.method == motion::Method::kFit) {
    md.set("control poses", std::to_string(d.info.controls) + " (at most max(p+1, n/4) per piece)");
    md.set("fit max distance", io::formatDouble(d.info.fit_max_error));
    md.set("fit error", "the largest pose distance between the curve and the piecewise-linear "
                        "interpolant of the data, at the data and " +
                        std::to_string(motion::kFitErrorSamplesPerSpan - 1) +
                        " points inside every data span");
    if (spec.fit_smoothing > 0)
      md.set("fit smoothing", io::formatDouble(spec.fit_smoothing) +
                                  " (second-difference penalty on the control poses, Eilers & Marx 1996)");
    if (timed)
      md.set("fit pieces", std::to_string(d.pieces.size()) + " (split at gaps longer than " +
                               io::formatDouble(d.max_gap) + " s; nothing is fitted across a gap)");
  }
  if (spec.method == motion::Method::kInterpolate || spec.method == motion::Method::kFit)
    md.set("distance radius", io::formatDouble(spec.distance_radius));
  md.set("sign alignment", spec.align_signs ? "on" : "off");
  md.set("key positions", std::to_string(d.info.keys));
  if (d.by_time) {
    md.set("samples", std::to_string(job.samples) + " at t = t0 + k (t1 - t0)/(N-1), both ends included; "
                      "rows in a gap have no pose");
    md.set("time", "t in seconds, the data's; u is each piece's parameter, through the piecewise-linear "
                   "map u <-> t through the data's (u_k, t_k)");
  } else {
    md.set("samples", std::to_string(job.samples) + " at u = k/(N-1), both ends included");
    if (timed)
      md.set("time", "t in seconds: the piecewise-linear map u <-> t through the key positions' "
                     "(u_k, t_k)");
  }
  md.set("poses", job.homogeneous && job.columns == io::PoseColumns::kDualQuat
                      ? "homogeneous dual quaternions as evaluated"
                      : "unit dual quaternions (the same poses as the evaluated motion)");
  if (!d.info.notes.empty()) {
    std::string all;
    for (const auto& n : d.info.notes) all += (all.empty() ? "" : "; ") + n;
    md.set("note", all);
  }
}

}  // namespace

DesignResult runDesignJob(const DesignJob& job) {
  if (job.samples < 1) throw std::invalid_argument("--samples must be at least 1");
  DesignResult res;
  const io::InputText text = io::readInput(job.input, job.format);  // the one read of the input
  const io::PoseTable in = io::readPoseCsv(text);
  const std::string inName = text.name;
  // The key positions as a track (a paper table is read into W pixels, io/pose_csv.hpp, so the
  // body-sized default R = 100 px, design §3, holds for it as for a capture); rows without a pose
  // are skipped, poses whose times are incomplete or decreasing are designed on u only.
  io::PoseTrack keys = io::tracksFromPoseTable(in, inName, "key positions").tracks.front();
  keys.motion = false;  // a motion file read as keys: its samples are the poses designed through
  const std::size_t gaps = keys.poses.size() - keys.present();
  if (gaps) res.notes.push_back(inName + ": skipped " + std::to_string(gaps) + " rows without a pose");
  if (keys.present() == 0) throw std::invalid_argument(inName + ": no poses to design a motion from");
  // The one design step: a fit of timed poses evenly in time, split at gaps longer than
  // job.max_gap; every other motion on u = k/(N-1), t through its map u <-> t.
  io::DesignRequest request;
  request.spec = job.spec;
  request.samples = job.samples;
  request.max_gap = job.max_gap;
  request.sampling = io::Sampling::kFitInTime;
  const io::TrackDesign d = io::designTrack(keys, request);
  const bool timed = !io::poseTimes(keys).empty();
  res.info = d.info;
  for (const auto& n : d.notes) res.notes.push_back(n);

  io::PoseTable out;
  out.lead = io::LeadColumns::kMotion;
  describeDesign(job, d, timed, out.metadata);
  for (const char* k : {"mode", "body part", "part", "part kind", "frame", "units", "image size", "fps"})
    copyKey(in.metadata, out.metadata, k);
  out.metadata.set("source", "designed from " + inName);
  const io::PoseTrack& m = d.track;
  for (std::size_t k = 0; k < m.poses.size(); ++k) {
    io::PoseRow r;
    if (std::isfinite(m.u[k])) r.u = m.u[k];  // NaN: a gap of a fit
    if (k < m.t.size()) r.t = m.t[k];
    if (m.poses[k]) r.pose = job.homogeneous ? *m.poses[k] : m.poses[k]->normalized();  // DegeneratePose where |Q(u)| ~ 0
    out.rows.push_back(std::move(r));
  }
  if (job.output.has_parent_path()) std::filesystem::create_directories(job.output.parent_path());
  // the samples and the control points are committed together, after both are written
  io::AtomicFileSet files;
  if (io::outputFormatFromExtension(job.output) == io::FileFormat::kGltf) {
    // glTF (io/gltf.hpp): the key positions as frames and the motion as the animated object
    io::TrackSet set = io::tracksFromPoseTable(out, inName, "motion");
    set.tracks.front().name = d.description;
    io::TrackSet keySet = io::tracksFromPoseTable(in, inName, "key positions");
    for (auto& k : keySet.tracks) {
      k.name = "key positions";
      k.key_positions = true;
      k.motion = false;
      set.tracks.push_back(std::move(k));
    }
    io::GltfOptions g;
    std::string ext = job.output.extension().string();
    for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    g.binary = ext != ".gltf";
    const std::string bytes = io::formatGltf(set, g);
    files.add(job.output).stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  } else {
    files.add(job.output).stream() << io::formatPoseCsv(out, job.columns);
  }
  res.written.push_back(job.output);

  if (job.control_points) {
    if (job.control_points->has_parent_path())
      std::filesystem::create_directories(job.control_points->parent_path());
    files.add(*job.control_points).stream() << io::formatPoseCsv(controlPointsTable(job, in, inName, d), job.columns);
    res.written.push_back(*job.control_points);
  }
  files.commit();
  return res;
}

namespace {

struct DesignArgs {
  std::string input, output, control_points;
  std::string method = "bspline", param = "uniform", columns = "dq", format = "auto";
  int degree = 3;
  std::size_t samples = 100;
  std::size_t fit_controls = 0;
  double fit_tolerance = 0.0;
  double fit_smoothing = 0.0;
  double max_gap = 0.0;
  double radius = kBodyDistanceRadius;
  bool no_align = false, clamp_degree = false, homogeneous = false;
};

Registrar reg_design(
    "design", "Design a rational motion (screw, Bézier, B-spline, interpolation, fit) from key positions",
    30, [](CLI::App& app) -> Handler {
      auto a = std::make_shared<DesignArgs>();
      app.footer(
          "IN is a pose CSV (any column set; rows without a pose are skipped) or one of the seed's\n"
          "paper tables, recognised from the content unless --format names it; a pipe, a FIFO,\n"
          "/dev/stdin or - (standard input) is read like a file, once. OUT gets N poses at\n"
          "u = k/(N-1), both ends included; its first column is u, then t (seconds) when the\n"
          "input's poses have times: the piecewise-linear map through the keys' (u_k, t_k).\n"
          "A fit of a timed capture is sampled evenly in time and split at gaps (--max-gap):\n"
          "nothing is fitted across a gap, whose rows have no pose. The fit uses at most\n"
          "max(p+1, n/4) control poses and reports its error on a dense sampling.\n"
          "Methods: screw (piecewise, math (2.14)), bezier (degree n-1, (2.15)), bspline\n"
          "(approximation, clamped uniform knots, eqns 2.16-2.17), interpolate (through every key,\n"
          "NURBS A9.1), fit (least squares, NURBS 9.4.1: --fit-controls H or --fit-tolerance T).\n"
          "Chord/centripetal parameters come from the pose distance with radius --radius (units of d).\n"
          "Uniform interpolation of many keys falls back to averaged knots (reported as a note).\n\n"
          "Examples:\n"
          "  dqmotion design --method interpolate --degree 3 --param centripetal --samples 101 \\\n"
          "      table_3_1_planar.csv -o interp.csv --control-points cp.csv\n"
          "  dqmotion design --method fit --fit-tolerance 0.05 --samples 500 capture.csv -o smooth.csv\n"
          "  dqmotion design --method bezier --columns euler keys.csv -o bezier.csv\n"
          "  dqmotion design --method bspline --samples 200 keys.csv -o motion.glb");
      app.add_option("input", a->input, "key positions (pose CSV or paper table; - = standard input)")
          ->required()
          ->check(existingInput());
      app.add_option("--format", a->format, "input format (default: recognised from the content)")
          ->check(CLI::IsMember({"auto", "csv", "paper-table"}))
          ->capture_default_str();
      app.add_option("-o,--output", a->output,
                     "motion samples (pose CSV), or a glTF (.glb/.gltf): the key positions as frames and the "
                     "motion as an animated object (docs/exports.md)")
          ->required();
      app.add_option("--method", a->method, "screw | bezier | bspline | interpolate | fit")
          ->check(CLI::IsMember({"screw", "bezier", "bspline", "interpolate", "fit"}))
          ->capture_default_str();
      app.add_option("--degree", a->degree, "degree p (bspline, interpolate, fit)")->capture_default_str();
      app.add_option("--param", a->param, "parametrisation: uniform | chord | centripetal")
          ->check(CLI::IsMember({"uniform", "chord", "centripetal"}))
          ->capture_default_str();
      app.add_option("--samples", a->samples, "number of samples N (>= 1)")
          ->check(CLI::PositiveNumber)
          ->capture_default_str();
      app.add_option("--control-points", a->control_points, "also write the control points (pose CSV)");
      app.add_option("--columns", a->columns, "CSV column set: dq | quat | euler | matrix")
          ->check(CLI::IsMember({"dq", "quat", "euler", "matrix"}))
          ->capture_default_str();
      auto* fc = app.add_option("--fit-controls", a->fit_controls, "fit: number of control poses h+1");
      auto* ft = app.add_option("--fit-tolerance", a->fit_tolerance,
                                "fit: largest pose distance from the data (chooses h)");
      fc->excludes(ft);
      app.add_option("--fit-smoothing", a->fit_smoothing,
                     "fit: lambda >= 0 of a second-difference penalty on the control poses "
                     "(P-splines; 0 = plain least squares)")
          ->check(CLI::NonNegativeNumber)
          ->capture_default_str();
      app.add_option("--max-gap", a->max_gap,
                     "fit of a timed capture: a step longer than this (s) splits it into pieces "
                     "(default: 0.5 s or 3 median steps if longer)")
          ->check(CLI::NonNegativeNumber);
      app.add_option("--radius", a->radius,
                     "pose distance radius R (math (3.5)), units of d (default 100 px; paper "
                     "tables are read into pixels too)");
      app.add_flag("--no-align", a->no_align, "do not align the signs of the key positions (design §3)");
      app.add_flag("--clamp-degree", a->clamp_degree, "lower a degree the keys cannot carry instead of failing");
      app.add_flag("--homogeneous", a->homogeneous, "dq: write Q^(u) as evaluated (not normalised)");
      return [a]() -> int {
        DesignJob job;
        job.input = a->input;
        job.output = a->output;
        if (!a->control_points.empty()) job.control_points = a->control_points;
        job.samples = a->samples;
        job.columns = io::parsePoseColumns(a->columns);
        job.homogeneous = a->homogeneous;
        job.spec.method = motion::parseMethod(a->method);
        job.spec.degree = a->degree;
        job.spec.param = motion::parseParametrization(a->param);
        job.spec.fit_controls = a->fit_controls;
        job.spec.fit_tolerance = a->fit_tolerance;
        job.spec.fit_smoothing = a->fit_smoothing;
        job.max_gap = a->max_gap;
        job.spec.distance_radius = a->radius;
        job.format = io::formatFromName(a->format);
        job.spec.align_signs = !a->no_align;
        job.spec.clamp_degree = a->clamp_degree;
        job.spec.samples = a->samples;
        if (job.spec.method == motion::Method::kFit && a->fit_controls == 0 && !(a->fit_tolerance > 0))
          throw std::invalid_argument("--method fit needs --fit-controls H or --fit-tolerance T");
        if (int rc = checkPaths("design", {{"input", a->input}},
                                {{"-o", a->output}, {"--control-points", a->control_points}}))
          return rc;
        if (int rc = checkOutputExtension("design", {"-o", a->output}, {".csv", ".glb", ".gltf"},
                                          "a pose CSV or a glTF scene"))
          return rc;
        if (int rc = checkOutputExtension("design", {"--control-points", a->control_points}, {".csv"}, "a pose CSV"))
          return rc;
        const DesignResult r = runDesignJob(job);
        for (const auto& n : r.notes) spdlog::info(text("dqmotion design: ", n));
        for (const auto& p : r.written) std::cout << p.string() << "\n";
        return kOk;
      };
    });

}  // namespace

}  // namespace dqm::cli
