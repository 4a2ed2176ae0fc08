// dqmotion CLI: resampling, designing every motion, writing result folders (export_common.hpp).
#include "export_common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <fstream>
#include <map>
#include <mutex>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "dqm/io/bvh.hpp"
#include "command.hpp"
#include "dqm/io/error.hpp"
#include "dqm/io/formats.hpp"
#include "interrupt.hpp"
#include "render_command.hpp"

#if DQM_HAVE_MOTION
#include "dqm/io/design.hpp"
#include "dqm/motion/motion.hpp"
#endif

namespace dqm::cli {

namespace fs = std::filesystem;

void parseImageSize(const std::string& s, int& width, int& height) {
  const auto x = s.find_first_of("xX");
  try {
    if (x == std::string::npos) throw std::invalid_argument("");
    std::size_t a = 0, b = 0;
    const int w = std::stoi(s.substr(0, x), &a);
    const int h = std::stoi(s.substr(x + 1), &b);
    if (a != x || b != s.size() - x - 1 || w <= 0 || h <= 0) throw std::invalid_argument("");
    width = w;
    height = h;
  } catch (const std::exception&) {
    throw std::invalid_argument("--image-size must be WIDTHxHEIGHT, e.g. 640x480 (got '" + s + "')");
  }
}

void addResampleOptions(CLI::App& app, ResampleArgs& a) {
  app.add_option("--resample", a.samples,
                 "Replace each track by the motion designed through its poses, sampled N times evenly over "
                 "the poses' own time span (seconds kept; tracks without times: u = k/(N-1))")
      ->check(CLI::Range(std::size_t{2}, std::size_t{10000000}));
  app.add_option("--method", a.method, "Motion for --resample")
      ->check(CLI::IsMember({"screw", "bezier", "bspline", "interpolate", "fit"}))
      ->capture_default_str();
  app.add_option("--degree", a.degree, "B-spline degree (lowered when there are too few poses)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--param", a.param, "Interpolation/fit parametrisation")
      ->check(CLI::IsMember({"uniform", "chord", "centripetal"}))
      ->capture_default_str();
  app.add_option("--controls", a.controls, "Fit: number of control poses (0 = by --tolerance)")
      ->capture_default_str();
  app.add_option("--tolerance", a.tolerance, "Fit: pose-distance tolerance")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--rate", a.rate,
                 "--resample at this many samples per second over each track's own duration "
                 "(instead of N samples spread over it); the duration is kept either way")
      ->check(CLI::PositiveNumber);
  app.add_option("--smoothing", a.smoothing,
                 "Fit: lambda >= 0 of a second-difference penalty on the control poses (P-splines)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--radius", a.radius, "R of the pose distance, in the input's units (default 100 px in frame W, 0.1 m in the camera frame C; design §3)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
}

#if DQM_HAVE_MOTION
bool haveMotion() { return true; }

namespace {

motion::MotionSpec specOf(const std::string& method, int degree, const std::string& param,
                          std::size_t controls, double tolerance, double radius, double smoothing = 0) {
  motion::MotionSpec s;
  s.method = motion::parseMethod(method);
  s.degree = degree;
  s.param = motion::parseParametrization(param);
  s.fit_controls = controls;
  s.fit_tolerance = tolerance;
  s.distance_radius = radius;
  s.fit_smoothing = smoothing;
  s.clamp_degree = true;
  return s;
}

/// The one design step (io/design.hpp) as the CLI samples it: evenly in time (kEvenInTime).
io::TrackDesign designTimed(const io::PoseTrack& in, const motion::MotionSpec& spec, std::size_t N,
                            double rate = 0) {
  io::DesignRequest r;
  r.spec = spec;
  r.samples = N;
  r.rate = rate;
  return io::designTrack(in, r);
}

/// designTimed's samples, its notes added to `notes`.
io::PoseTrack designTrack(const io::PoseTrack& in, const motion::MotionSpec& spec, std::size_t N,
                          std::vector<std::string>& notes, double rate = 0) {
  io::TrackDesign d = designTimed(in, spec, N, rate);
  notes.insert(notes.end(), d.notes.begin(), d.notes.end());
  return std::move(d.track);
}

}  // namespace

std::vector<std::string> resampleTracks(io::TrackSet& set, const ResampleArgs& a) {
  std::vector<std::string> notes;
  // R: given, or the frame's (100 px in W, 0.1 m in C)
  const auto spec = specOf(a.method, a.degree, a.param, a.controls, a.tolerance,
                           a.radius > 0 ? a.radius : set.distanceRadius(), a.smoothing);
  const std::size_t N = a.samples > 0 ? a.samples : 100;
  for (auto& t : set.tracks) t = designTrack(t, spec, N, notes, a.rate);
  return notes;
}

std::vector<std::string> addKeyPositionMotions(io::TrackSet& set, const ResampleArgs& a) {
  std::vector<std::string> notes;
  const auto spec = specOf(a.method, a.degree, a.param, a.controls, a.tolerance,
                           a.radius > 0 ? a.radius : set.distanceRadius(), a.smoothing);
  const std::size_t N = a.samples > 0 ? a.samples : 100;
  const bool anyKeys = std::any_of(set.tracks.begin(), set.tracks.end(),
                                   [](const io::PoseTrack& t) { return t.key_positions && !t.motion; });
  std::vector<io::PoseTrack> designed;
  for (const auto& t : set.tracks) {
    if (t.motion || t.key_positions != anyKeys) continue;
    if (t.present() < 2) {
      notes.push_back(t.name + ": no motion (" + std::to_string(t.present()) + " pose: it is shown as a frame)");
      continue;
    }
    try {
      designed.push_back(designTrack(t, spec, N, notes, a.rate));
    } catch (const std::exception& e) {
      notes.push_back(t.name + ": no motion (" + e.what() + ")");
    }
  }
  for (auto& m : designed) set.tracks.push_back(std::move(m));
  return notes;
}

std::vector<SessionMotion> designEveryMotion(const io::PoseTrack& keys, const io::PoseTrack* fitData,
                                              std::size_t samples, std::vector<std::string>& failures,
                                              bool fitOnly, double radius) {
  struct Job {
    std::string method;
    int degree;
    std::string param;
  };
  std::vector<Job> jobs = {{"screw", 1, "uniform"},          {"bezier", 1, "uniform"},
                           {"bspline", 3, "uniform"},        {"interpolate", 3, "uniform"},
                           {"interpolate", 3, "chord"},      {"interpolate", 3, "centripetal"}};
  std::vector<SessionMotion> out;
  auto run = [&](const Job& j, const io::PoseTrack& data, std::size_t controls) {
    SessionMotion d;
    const auto spec = specOf(j.method, j.degree, j.param, controls, 0.05, radius);
    const std::string label = io::motionLabel(spec);
    try {
      d.design = designTimed(data, spec, samples);
    } catch (const std::exception& e) {
      failures.push_back(data.name + " " + label + ": " + e.what());
      return;
    }
    d.definition.name = io::fileSlug(data.name) + "-" + label;
    d.definition.capture = data.name;
    d.definition.spec = spec;
    // the tolerance is the fit's rule only when no control count is given
    if (spec.method != motion::Method::kFit || controls > 0) d.definition.spec.fit_tolerance = 0;
    d.definition.samples = static_cast<int>(samples);
    out.push_back(std::move(d));
  };
  if (!fitOnly)
    for (const auto& j : jobs) run(j, keys, 0);
  if (fitData && fitData->present() >= 4) {
    // h+1 control poses: one per ~10 captured poses, at least p+1 = 4 (design §4.5: h+1 << N)
    const std::size_t controls = std::max<std::size_t>(4, fitData->present() / 10);
    run({"fit", 3, "chord"}, *fitData, controls);
  } else if (fitData) {
    failures.push_back(fitData->name + " fit: " + std::to_string(fitData->present()) +
                       " captured poses, a cubic fit needs 4");
  }
  return out;
}

#else
bool haveMotion() { return false; }
std::vector<std::string> addKeyPositionMotions(io::TrackSet&, const ResampleArgs&) {
  throw std::invalid_argument("--resample needs the motion library, which this build lacks");
}
std::vector<std::string> resampleTracks(io::TrackSet&, const ResampleArgs&) {
  throw std::invalid_argument("--resample needs the motion library, which this build lacks");
}
std::vector<SessionMotion> designEveryMotion(const io::PoseTrack&, const io::PoseTrack*, std::size_t,
                                              std::vector<std::string>& failures, bool, double) {
  failures.push_back("motion design skipped: this build has no motion library");
  return {};
}
#endif

const std::vector<std::string>& ResultFormats::names() {
  static const std::vector<std::string> n = {"csv", "trc", "txt", "mot", "bvh", "glb", "html"};
  return n;
}

ResultFormats ResultFormats::parse(const std::vector<std::string>& names) {
  ResultFormats f;
  if (names.size() == 1 && names[0] == "all") return f;
  f = ResultFormats{false, false, false, false, false, false, false};
  bool* slot[] = {&f.csv, &f.trc, &f.txt, &f.mot, &f.bvh, &f.glb, &f.html};
  for (const auto& n : names) {
    const auto at = std::find(ResultFormats::names().begin(), ResultFormats::names().end(), n);
    if (at == ResultFormats::names().end()) {
      std::string known;
      for (const auto& k : ResultFormats::names()) known += (known.empty() ? "" : ", ") + k;
      throw std::invalid_argument("unknown format '" + n + "' (known: " + known + ", or all)");
    }
    *slot[at - ResultFormats::names().begin()] = true;
  }
  return f;
}

Written writeResults(const fs::path& dir, const io::TrackSet& captured,
                     const std::vector<SessionMotion>& motions, const std::string& columns,
                     const io::Session* sessionBase, const ResultFormats& f) {
  Written w;
  fs::create_directories(dir);
  io::ConvertOptions o;
  o.columns = columns;
  o.width = captured.width;
  o.height = captured.height;
  auto single = [&](const io::PoseTrack& t) {
    io::TrackSet s = captured.emptyLike();  // size, source, frame and camera
    s.tracks = {t};
    return s;
  };
  // CSV: every track and every motion
  for (const auto& t : f.csv ? captured.tracks : std::vector<io::PoseTrack>{}) {
    try {
      for (const auto& p : io::writeTracks(dir / (io::fileSlug(t.name) + ".csv"), single(t), o)) w.files.push_back(p);
    } catch (const std::invalid_argument& e) {
      w.skipped.push_back("CSV of " + t.name + ": " + e.what());
    }
  }
  for (const auto& m : f.csv ? motions : std::vector<SessionMotion>{}) {
    try {
      for (const auto& p : io::writeTracks(dir / (m.definition.name + ".csv"), single(m.design.track), o))
        w.files.push_back(p);
    } catch (const std::invalid_argument& e) {
      w.skipped.push_back("CSV of " + m.definition.name + ": " + e.what());
    }
  }
  // TRC (OpenSim marker trajectories): the 33 body landmarks when the capture kept them (issue
  // 14), else the continuous joint tracks
  {
    io::TrackSet joints = single(io::PoseTrack{});
    joints.tracks.clear();
    for (const auto& t : captured.tracks)
      if (t.kind == capture::PartKind::kJoint && !t.key_positions) joints.tracks.push_back(t);
    joints.body_landmarks = captured.body_landmarks;
    if (f.trc && (!joints.tracks.empty() || joints.body_landmarks)) {
      try {
        for (const auto& p : io::writeTracks(dir / "joints.trc", joints, o)) w.files.push_back(p);
      } catch (const std::invalid_argument& e) {
        w.skipped.push_back("TRC: " + std::string(e.what()));
      }
    }
    // OpenSim .mot: the joint angles (docs/joint_angles.md), from the 33 body landmarks
    if (f.mot && joints.body_landmarks) {
      try {
        for (const auto& p : io::writeTracks(dir / "angles.mot", joints, o)) w.files.push_back(p);
      } catch (const std::invalid_argument& e) {
        w.skipped.push_back("angles.mot: " + std::string(e.what()));
      }
    }
  }
  // BVH: the body skeleton (docs/exports.md), from the 33 body landmarks in the camera frame C
  if (f.bvh && captured.body_landmarks) {
    if (captured.frame != capture::PoseFrame::kCamera) {
      w.skipped.push_back("body.bvh: it needs the body landmarks in metres in the camera frame C; these are W pixels");
    } else {
      try {
        const io::BodyBvh b = io::bodyBvh(captured.body_landmarks->t, captured.body_landmarks->points);
        io::writeBvh(dir / "body.bvh", b.bvh);
        w.files.push_back(dir / "body.bvh");
        for (const auto& n : b.notes) w.notes.push_back("body.bvh: " + n);
      } catch (const std::exception& e) {
        w.skipped.push_back("body.bvh: " + std::string(e.what()));
      }
    }
  }
  // glTF: the capture (skeleton, tracks, key positions) and every designed motion as an
  // animated object (docs/exports.md)
  if (f.glb) {
    io::TrackSet scene = captured;
    for (const auto& m : motions) {
      io::PoseTrack t = m.design.track;
      t.name = m.definition.name;
      scene.tracks.push_back(std::move(t));
    }
    try {
      for (const auto& p : io::writeTracks(dir / "scene.glb", scene, o)) w.files.push_back(p);
    } catch (const std::invalid_argument& e) {
      w.skipped.push_back("scene.glb: " + std::string(e.what()));
    }
  }
  // Seed .txt: one file per kind of part that fits the seed format (frame W only: the seed app's
  // format holds its pixels)
  if (f.txt && captured.frame == capture::PoseFrame::kCamera) {
    w.skipped.push_back("seed .txt: it holds the seed app's pixel frame W, and these poses are metres in the camera "
                        "frame C (capture with --frame pixels for seed .txt files)");
  } else if (f.txt) {
    std::map<std::string, io::TrackSet> byKind;
    for (const auto& t : captured.tracks) {
      const std::string key = std::string(capture::toString(t.kind)) + (t.key_positions ? "-key-positions" : "");
      auto& s = byKind[key];
      if (s.tracks.empty()) s = captured.emptyLike();
      if (t.kind != capture::PartKind::kHand || s.tracks.empty()) s.tracks.push_back(t);
    }
    for (auto& [key, s] : byKind) {
      // the seed format needs one pose per part and frame: key positions of parts that paused a
      // different number of times cannot share a file; keep the parts with the most
      std::size_t most = 0;
      for (const auto& t : s.tracks) most = std::max(most, t.present());
      std::vector<std::string> left;
      std::vector<io::PoseTrack> kept;
      for (const auto& t : s.tracks) {
        if (t.present() == most)
          kept.push_back(t);
        else
          left.push_back(t.name + " (" + std::to_string(t.present()) + ")");
      }
      if (!left.empty()) {
        std::string l;
        for (const auto& x : left) l += (l.empty() ? "" : ", ") + x;
        w.skipped.push_back("seed-" + key + ".txt holds the parts with " + std::to_string(most) +
                            " poses; left out (one pose per part and frame in that format): " + l);
      }
      s.tracks = kept;
    }
    for (const auto& [key, s] : byKind) {
      try {
        for (const auto& p : io::writeTracks(dir / ("seed-" + key + ".txt"), s, o)) w.files.push_back(p);
      } catch (const std::exception& e) {
        w.skipped.push_back("seed .txt (" + key + "): " + e.what());
      }
    }
  }
  // Session: the captures, the motion definitions, and the motion samples (marked as motions)
  {
    io::TrackSet all = captured;
    for (const auto& m : motions) {
      io::PoseTrack t = m.design.track;
      t.name = m.definition.name;
      all.tracks.push_back(t);
    }
    io::Session s = io::sessionFromTracks(all);
    if (sessionBase) {
      s.source = sessionBase->source;
      s.landmark_file = sessionBase->landmark_file;
      s.landmarks = sessionBase->landmarks;
      s.view = sessionBase->view;
      s.created_by = sessionBase->created_by;
    }
    for (const auto& m : motions) {
      if (!s.findCapture(m.definition.capture)) continue;
      s.motions.push_back(m.definition);
    }
    const fs::path p = dir / "session.json";
    io::writeSession(p, s);
    w.files.push_back(p);
  }
  return w;
}

}  // namespace dqm::cli

// ------------------------------------------------------------------ pipeline

namespace dqm::cli {


#if DQM_HAVE_VISION
int trackInto(TrackArgs a, const fs::path& log) {
  a.progress = false;
  std::ofstream logFile(log, std::ios::app);
  const CommandLog into = CommandLog::into(logFile);
  try {
    return trackToFile(a, into);
  } catch (const io::ParseError& e) {
    into.error("dqmotion track: " + std::string(e.what()));
    return kBadInput;
  } catch (const std::invalid_argument& e) {  // vision::MediaError: a source that cannot be read
    into.error("dqmotion track: bad input: " + std::string(e.what()));
    return kBadInput;
  } catch (const std::exception& e) {  // vision::ModelError, ...
    into.error("dqmotion track: error: " + std::string(e.what()));
    return kRuntime;
  }
}
#endif

#if DQM_HAVE_RENDER
void renderPicture(RenderOptions o, const fs::path& out, const fs::path& log, const std::string& what,
                   Written& w) {
  // One figure at a time in the process (`run --jobs N` shares the one GL driver).
  static std::mutex oneFigure;
  o.output = out.string();
  o.svg = true;  // the same figure as vector graphics beside the PNG (issue 15)
  std::string error;
  {
    std::ofstream logFile(log, std::ios::app);
    const CommandLog into = CommandLog::into(logFile);
    try {
      const std::lock_guard<std::mutex> lock(oneFigure);
      if (const int rc = renderFigure(o, into); rc != kOk) error = "render returned " + std::to_string(rc);
    } catch (const std::exception& e) {
      error = e.what();
      into.warn("dqmotion render: error: " + error);
    }
  }
  fs::path svg = out;
  svg.replace_extension(".svg");
  if (error.empty() && fs::exists(out)) {
    w.files.push_back(out);
    if (fs::exists(svg)) w.files.push_back(svg);
  } else {
    w.skipped.push_back(what + " (" + out.filename().string() + "): " +
                        (error.empty() ? std::string("not written") : error) + ", see " + log.string());
  }
}
#endif

void renderPictures(const fs::path& dir, const io::TrackSet& captured, Written& w) {
#if DQM_HAVE_RENDER
  // `dqmotion render` in this process on the tracks in memory: the same poses, gaps and times as
  // the CSVs beside the pictures; what it says goes to render.log.
  auto render = [&](const RenderOptions& o, const fs::path& out, const std::string& what) {
    renderPicture(o, out, dir / "render.log", what, w);
  };
  // One picture set per kind of part (the first hand only, as the seed's hand captures), each
  // track an input of its own, named as its CSV.
  for (const capture::PartKind partKind : {capture::PartKind::kHand, capture::PartKind::kLimb, capture::PartKind::kJoint}) {
    const std::string kind(capture::toString(partKind));
    std::vector<std::pair<std::string, io::TrackSet>> keys, cont;
    for (const auto& t : captured.tracks) {
      if (t.kind != partKind || t.motion) continue;
      auto& list = t.key_positions ? keys : cont;
      if (partKind != capture::PartKind::kHand || list.empty()) {
        io::TrackSet one = captured.emptyLike();
        one.tracks.push_back(t);
        list.emplace_back(io::fileSlug(t.name), std::move(one));
      }
    }
    if (!keys.empty()) {
      RenderOptions o;
      o.sets = keys;
      o.keys = o.trajectory = true;
      o.view = "iso";
      o.frames = partKind == capture::PartKind::kHand;
      o.motions = {"screw", "bezier", "bspline:3", "interpolate:3:chord"};
      o.title = kind + " key positions and motions";
      render(o, dir / (kind + "-motions.png"), kind + " motions picture");
    }
    if (!cont.empty()) {
      RenderOptions o;
      o.sets = cont;
      o.trajectory = true;
      o.view = "front";
      o.title = kind + " capture";
      render(o, dir / (kind + "-capture.png"), kind + " capture picture");
      RenderOptions plot;
      plot.sets = cont;
      plot.plot = true;
      render(plot, dir / (kind + "-coordinates-plot.png"), kind + " coordinate plot");
      if (partKind == capture::PartKind::kLimb) {
        plot.angles = true;
        render(plot, dir / "limb-angles-plot.png", "limb angle plot");
      }
    }
  }
#else
  (void)dir;
  (void)captured;
  w.skipped.push_back("pictures: this build has no render library");
#endif
}

PipelineResult processLandmarks(const fs::path& jsonl, const fs::path& dir, const PipelineOptions& o) {
  PipelineResult r;
  io::CaptureSettings cs;
  cs.space = o.space;
  cs.parts = o.parts;
  cs.camera = o.camera;
  cs.segment = o.segment;
  io::TrackSet set = io::captureTracks(io::readTracks(jsonl), cs);
  r.notes = set.notes;
  r.tracks = set.tracks.size();
  std::vector<SessionMotion> motions;
  std::vector<std::string> failures;
  const double radius = set.distanceRadius();  // the pose distance's R in the set's units
  for (const auto& keys : set.tracks) {
    if (!keys.key_positions) continue;
    const io::PoseTrack* cont = io::continuousOf(set, keys);  // the same part's capture
    if (keys.present() < 2) {
      r.notes.push_back(keys.name + ": " + std::to_string(keys.present()) +
                        " key position(s), motions need 2 or more; only the fit of the capture");
      if (cont)  // only the fit is designed: the other motions over every captured pose would be
                 // dropped anyway (and a Bézier of the whole capture's degree is meaningless)
        for (auto& x : designEveryMotion(*cont, cont, o.samples, failures, true, radius)) motions.push_back(std::move(x));
      continue;
    }
    auto m = designEveryMotion(keys, cont, o.samples, failures, false, radius);
    for (auto& x : m) {
      for (const auto& n : x.design.notes) r.notes.push_back(n);
      motions.push_back(std::move(x));
    }
  }
  // a continuous track without key positions (nobody paused): its fit all the same (issue 13 item 4)
  for (const auto& cont : set.tracks) {
    if (cont.key_positions || cont.motion) continue;
    if (io::keyPositionsOf(set, cont)) continue;
    r.notes.push_back(cont.name + ": no key positions (no pause); only the fit of the capture");
    for (auto& x : designEveryMotion(cont, &cont, o.samples, failures, true, radius)) {
      for (const auto& n : x.design.notes) r.notes.push_back(n);
      motions.push_back(std::move(x));
    }
  }
  for (const auto& f : failures) r.notes.push_back("not designed: " + f);
  r.motions = motions.size();
  io::Session base;
  base.created_by = "dqmotion run";
  base.source.path = set.source;
  base.source.width = set.width;
  base.source.height = set.height;
  base.landmark_file = o.landmark_reference.empty() ? fs::absolute(jsonl).string() : o.landmark_reference;
  r.written = writeResults(dir, set, motions, o.columns, &base, o.formats);
  if (!set.body_landmarks && (o.formats.mot || o.formats.bvh))  // (writeResults needs them for both)
    r.written.skipped.push_back("angles.mot, body.bvh: they need the 33 body landmarks, which this capture did not "
                                "keep (--parts)");
  for (const auto& n : r.written.notes) r.notes.push_back(n);
  if (o.pictures) renderPictures(dir, set, r.written);
  return r;
}

}  // namespace dqm::cli
