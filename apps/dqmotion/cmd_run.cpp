// dqmotion run: video or camera -> tracked landmarks -> capture -> key positions -> every designed
// motion -> files (CSV, TRC, seed .txt, .mot, BVH, glTF, viewer, session JSON) and pictures, in one step, for several
// inputs (design §1.7, issue 6). Each input's results go to OUTDIR/<input-stem>/; a failed input is
// reported and the others continue; the exit code is the worst failure (2 bad input, 3 runtime).
// SIGINT / SIGTERM (interrupt.hpp): the tracking in progress is told (the signal is forwarded to
// `dqmotion track`, which finishes its frame and closes the landmark file and overlay video whole);
// an input being designed is finished and written; no further input starts; what was kept is
// said; exit 130 / 143.
//
// Past one machine (issue 16 item 5; docs/scale.md): --manifest FILE lists inputs (one a line);
// --shard K/N (or --shards N with K from $JOB_COMPLETION_INDEX, a Kubernetes Indexed Job, or
// $SLURM_ARRAY_TASK_ID - $SLURM_ARRAY_TASK_MIN, a Slurm job array, whose N may come from
// $SLURM_ARRAY_TASK_COUNT) takes input i of the whole list when i mod N == K, so N processes
// share the list with each input done by exactly one; the result folders are named from the whole
// list, the same in every shard. A result folder is complete when it holds dqmotion-done.txt,
// written last, just before the folder is moved into place whole (io::AtomicFolder): with
// --resume (on with --manifest) such a folder is skipped, and an input whose folder lacks it (a
// run killed half-way leaves only a hidden temporary, removed here) is done again.
#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <spdlog/spdlog.h>

#include "camera_options.hpp"
#include "command.hpp"
#include "dqm/io/atomic_file.hpp"
#include "dqm/io/error.hpp"
#include "dqm/io/formats.hpp"
#include "dqm/io/input.hpp"
#include "export_common.hpp"
#include "interrupt.hpp"
#include "paths.hpp"
#include "view.hpp"

namespace dqm::cli {
namespace {

namespace fs = std::filesystem;

struct RunArgs {
  std::vector<std::string> inputs;
  std::string outdir;
  unsigned jobs = 1;
  std::string space = "spatial";
  std::vector<std::string> parts;
  std::string columns = "dq";
  std::size_t samples = 101;
  long frames = 0;
  std::string models;
  bool pictures = true;
  bool overlay = true;
  CameraOptions camera;  ///< --frame, --calibration, --fov
  std::string segment = "longest";
  std::vector<std::string> formats = {"all"};  ///< --formats (ResultFormats::parse)
  std::string manifest;                        ///< --manifest FILE: more inputs, one a line
  std::string shard;                           ///< --shard K/N (0 <= K < N)
  long shards = 0;                             ///< --shards N (K from the scheduler's index)
  bool resume = false, no_resume = false;       ///< --resume / --no-resume (default: on with --manifest)
};

/// The marker a complete result folder holds, written last (see the file comment).
constexpr const char* kDoneMarker = "dqmotion-done.txt";

bool isCamera(const std::string& s) {
  if (s.rfind("/dev/video", 0) == 0) return true;
  return !s.empty() && s.size() <= 2 && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::string stemOf(const std::string& input) {
  if (io::isStdinName(input)) return "stdin";
  if (isCamera(input)) return "camera" + std::string(fs::path(input).filename().string());
  const fs::path p(input);
  const std::string s = p.stem().string();
  return s.empty() ? "input" : s;
}

struct Outcome {
  int code = kOk;
  std::string report;
  bool started = false;
  std::string kept;  ///< interrupted while tracking: what was kept
  bool skipped = false;  ///< --resume: done by an earlier run
};

/// Complete lines of a file (a landmark JSONL: one frame a line).
std::size_t lineCount(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);)
    if (!in.eof()) ++n;
  return n;
}

/// The "warning:" lines of a log (what `track` said about missing frames).
std::vector<std::string> warningsIn(const fs::path& log) {
  std::ifstream in(log);
  std::vector<std::string> w;
  for (std::string line; std::getline(in, line);)
    if (line.find("warning: ") != std::string::npos) w.push_back(line.substr(line.find("warning: ") + 9));
  return w;
}

Outcome runOne(const std::string& input, const fs::path& dir, const RunArgs& a) {
  Outcome out;
  out.started = true;
  std::ostringstream r;
  try {
    fs::path landmarks;
    std::string reference;
    const bool camera = isCamera(input);
    io::FileFormat fmt = io::FileFormat::kUnknown;
    std::optional<io::InputText> streamed;  // a pipe, a FIFO or - (stdin): read once, here
    if (!camera) {
      std::error_code ec;
      if (!io::isStdinName(input) && !fs::exists(input)) throw std::invalid_argument("no such file: " + input);
      if (!io::isStdinName(input) && (fs::is_regular_file(input, ec) || fs::is_directory(input, ec))) {
        fmt = io::detectInputFormat(input);  // a file: a video goes on to `track` by its name
      } else {
        streamed = io::readInput(input);
        fmt = streamed->format;
        if (fmt != io::FileFormat::kLandmarksJsonl)
          throw std::invalid_argument(streamed->name + ": " +
                                      (fmt == io::FileFormat::kUnknown ? std::string("not recognised")
                                                                      : "a " + io::toString(fmt)) +
                                      "; from a pipe or standard input `run` reads landmark JSONL "
                                      "(give a video or an image folder by its name)");
      }
    }
    fs::create_directories(dir);
    if (streamed) {  // kept beside the results: the session refers to it
      landmarks = dir / "landmarks.jsonl";
      reference = "landmarks.jsonl";
      io::writeFileAtomically(landmarks, streamed->text);
      streamed.reset();
    } else if (fmt == io::FileFormat::kLandmarksJsonl) {
      landmarks = input;
      reference = fs::absolute(input).string();
    } else if (camera || fmt == io::FileFormat::kVideo || fmt == io::FileFormat::kImage ||
               (fmt == io::FileFormat::kUnknown && fs::is_directory(input))) {
#if DQM_HAVE_VISION
      landmarks = dir / "landmarks.jsonl";
      reference = "landmarks.jsonl";
      // `dqmotion track` in this process (track_command.hpp), what it says into track.log
      TrackArgs ta;
      ta.input = input;
      ta.output = landmarks.string();
      if (a.overlay && !camera && fmt == io::FileFormat::kVideo) ta.overlay = (dir / "overlay.mp4").string();
      ta.max_frames = a.frames > 0 ? a.frames : 0;
      ta.models = a.models;
      const fs::path log = dir / "track.log";
      const int rc = trackInto(ta, log);
      if (interrupt::requested()) {  // track saw the signal too and kept what it had
        out.code = interrupt::exitCode();
        const std::size_t n = fs::exists(landmarks) ? lineCount(landmarks) : 0;
        out.kept = std::to_string(n) + " frames in " + landmarks.string();
        if (fs::exists(dir / "overlay.mp4")) out.kept += " and " + (dir / "overlay.mp4").string();
        r << "  interrupted while tracking (dqmotion track returned " << rc << "): kept " << out.kept
          << "; nothing designed\n";
        out.report = r.str();
        return out;
      }
      if (rc != 0) {
        out.code = rc == kBadInput ? kBadInput : kRuntime;
        r << "  tracking failed (dqmotion track returned " << rc << "); see " << log.string() << "\n";
        out.report = r.str();
        return out;
      }
      r << "  tracked " << input << " -> " << landmarks.string() << "\n";
      for (const auto& w : warningsIn(log)) r << "  warning: " << w << "\n";
      if (fs::exists(dir / "overlay.mp4")) r << "  overlay video " << (dir / "overlay.mp4").string() << "\n";
#else
      throw std::runtime_error(
          "this build has no tracker (vision library): give a landmark .jsonl file instead");
#endif
    } else {
      throw std::invalid_argument(input + ": a " + io::toString(fmt) +
                                  " is not a video, camera or landmark file");
    }
    PipelineOptions po;
    po.space = capture::spaceFromString(a.space).value();  // CLI11 checked the word
    po.parts = a.parts;
    po.columns = a.columns;
    po.samples = a.samples;
    po.pictures = a.pictures;
    po.landmark_reference = reference;
    po.camera = settingsOf(a.camera);
    po.segment = *capture::SegmentChoice::parse(a.segment);
    po.formats = ResultFormats::parse(a.formats);
    const PipelineResult res = processLandmarks(landmarks, dir, po);
    r << "  captured " << res.tracks << " track(s), designed " << res.motions << " motion(s)\n";
    for (const auto& n : res.notes) r << "  note: " << n << "\n";
    for (const auto& s : res.written.skipped) r << "  skipped: " << s << "\n";
    std::size_t files = res.written.files.size();
    if (po.formats.html) {
      try {  // the browser viewer of the session (docs/viewer.md)
        writeViewer({(dir / "session.json").string()}, dir / "viewer.html");
        ++files;
      } catch (const std::exception& e) {
        r << "  skipped: viewer.html: " << e.what() << "\n";
      }
    }
    r << "  wrote " << files << " file(s) in " << dir.string() << "\n";
  } catch (const io::ParseError& e) {
    out.code = kBadInput;
    r << "  FAILED: " << e.what() << "\n";
  } catch (const std::invalid_argument& e) {
    out.code = kBadInput;
    r << "  FAILED: bad input: " << e.what() << "\n";
  } catch (const std::exception& e) {
    out.code = kRuntime;
    r << "  FAILED: " << e.what() << "\n";
  }
  out.report = r.str();
  return out;
}

void replaceAll(std::string& s, const std::string& from, const std::string& to) {
  for (std::size_t p = 0; !from.empty() && (p = s.find(from, p)) != std::string::npos; p += to.size())
    s.replace(p, from.size(), to);
}

/// runOne into a fresh hidden folder beside `dir`, moved into place whole when the input is done
/// (io::AtomicFolder), so an earlier run's files and this run's never mix; what an earlier run
/// left there and this one replaced or dropped is said on stderr. A failed input leaves the
/// earlier results as they were (its track.log, if any, is kept as <dir>.track.log).
/// The line of the done marker that names the input (absolute, unless a camera or stdin).
std::string doneLine(const std::string& input) {
  const bool named = !isCamera(input) && !io::isStdinName(input);
  std::error_code ec;
  const fs::path full = named ? fs::weakly_canonical(fs::absolute(input), ec) : fs::path(input);
  return "input: " + (named && !ec ? full.string() : input);
}

/// True when `dir` is a complete result folder of `input` (its done marker names it).
bool isDone(const fs::path& dir, const std::string& input) {
  std::ifstream in(dir / kDoneMarker);
  std::string line;
  return in && std::getline(in, line) && line == doneLine(input);
}

/// Removes the hidden temporaries (<parent>/.<name>.tmp-*) that a killed run left beside `dir`,
/// except `keep`; called while this process holds the folder's output lock.
void removeStaleTemporaries(const fs::path& dir, const fs::path& keep) {
  std::error_code ec;
  const std::string prefix = "." + dir.filename().string() + ".tmp-";
  std::vector<fs::path> stale;
  for (const auto& e : fs::directory_iterator(dir.parent_path(), ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind(prefix, 0) == 0 && n.size() == prefix.size() + 6 && e.path() != keep &&
        e.is_directory(ec))
      stale.push_back(e.path());
  }
  for (const auto& p : stale) fs::remove_all(p, ec);
}

Outcome runInto(const std::string& input, const fs::path& dir, const RunArgs& a, bool resume) {
  Outcome out;
  std::optional<io::AtomicFolder> folder;
  try {
    folder.emplace(dir);
  } catch (const std::exception& e) {
    out.code = kRuntime;
    out.report = std::string("  FAILED: ") + e.what() + "\n";
    return out;
  }
  spdlog::debug("dqmotion run: {} -> {} (building in {})", input, dir.string(), folder->path().string());
  if (resume) {
    // the lock is ours now: a folder another process finished meanwhile is seen here
    if (isDone(dir, input)) {
      out.started = true;
      out.skipped = true;
      out.report = "  skipped: done by an earlier run (" + (dir / kDoneMarker).string() + ")\n";
      return out;
    }
    removeStaleTemporaries(dir, folder->path());
  }
  const std::string temp = folder->path().string();
  out = runOne(input, folder->path(), a);
  if (out.code == kOk && out.kept.empty()) {
    try {  // the last file of a complete folder
      io::writeFileAtomically(folder->path() / kDoneMarker, doneLine(input) + "\n");
    } catch (const std::exception& e) {
      out.code = kRuntime;
      out.report += std::string("  FAILED: ") + e.what() + "\n";
    }
  }
  replaceAll(out.report, temp, dir.string());  // the report names the final place
  replaceAll(out.kept, temp, dir.string());
  const bool keep = out.code == kOk || !out.kept.empty() || !fs::exists(dir);
  try {
    if (!keep) {
      const fs::path log = folder->path() / "track.log";
      if (fs::exists(log)) {
        const fs::path kept = dir.string() + ".track.log";
        io::copyFileAtomically(log, kept);
        replaceAll(out.report, (dir / "track.log").string(), kept.string());
      }
      out.report += "  the results of an earlier run in " + dir.string() + " were kept as they were\n";
      return out;
    }
    const io::FolderReplacement r = folder->commit();
    if (r.existed) {
      static std::mutex m;
      std::lock_guard<std::mutex> lock(m);
      std::string said = text("dqmotion run: replaced the earlier results in ", dir.string(), ": ", r.replaced.size(),
                           " file(s) rewritten, ", r.removed.size(), " no longer produced and removed");
      for (std::size_t i = 0; i < r.removed.size() && i < 20; ++i) said += text((i ? ", " : " ("), r.removed[i]);
      if (!r.removed.empty()) said += (r.removed.size() > 20 ? ", ...)" : ")");
      spdlog::info(said);
    }
  } catch (const std::exception& e) {
    out.code = kRuntime;
    out.report += std::string("  FAILED: ") + e.what() + "\n";
  }
  return out;
}

/// The inputs a manifest lists: one a line, blank lines and lines starting with # left out; a
/// relative name is relative to the manifest's folder. Throws std::invalid_argument.
std::vector<std::string> readManifest(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::invalid_argument("cannot read the manifest " + file);
  std::vector<std::string> out;
  const fs::path base = fs::path(file).parent_path();
  for (std::string line; std::getline(in, line);) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    line.erase(0, first);
    const fs::path p(line);
    out.push_back(p.is_absolute() || isCamera(line) || io::isStdinName(line) ? line : (base / p).string());
  }
  return out;
}

/// A non-negative integer (all of `s`), or nullopt.
std::optional<long> parseIndex(std::string_view s) {
  long v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || v < 0) return std::nullopt;
  return v;
}

struct Shard {
  long k = 0, n = 1;
  std::string from;  ///< where K came from ("--shard", "JOB_COMPLETION_INDEX", ...); empty: no sharding
};

/// This process's share (see the file comment); throws std::invalid_argument (a usage error).
Shard shardOf(const RunArgs& a) {
  Shard sh;
  if (!a.shard.empty()) {
    const std::size_t slash = a.shard.find('/');
    const auto k = parseIndex(std::string_view(a.shard).substr(0, slash));
    const auto n = slash == std::string::npos ? std::nullopt : parseIndex(std::string_view(a.shard).substr(slash + 1));
    if (!k || !n || *n < 1 || *k >= *n)
      throw std::invalid_argument("--shard " + a.shard + ": expected K/N with 0 <= K < N (e.g. 0/4)");
    return {*k, *n, "--shard"};
  }
  if (a.manifest.empty() && a.shards == 0) return sh;
  const auto env = [](const char* name) -> std::optional<std::string> {
    const char* v = std::getenv(name);
    return v && *v ? std::optional<std::string>(v) : std::nullopt;
  };
  std::optional<long> k, n;
  if (a.shards > 0) n = a.shards;
  if (auto v = env("JOB_COMPLETION_INDEX")) {
    sh.from = "JOB_COMPLETION_INDEX";
    k = parseIndex(*v);
  } else if (auto w = env("SLURM_ARRAY_TASK_ID")) {
    sh.from = "SLURM_ARRAY_TASK_ID";
    k = parseIndex(*w);
    if (auto lo = env("SLURM_ARRAY_TASK_MIN"); k && lo) {
      const auto m = parseIndex(*lo);
      k = m && *m <= *k ? std::optional<long>(*k - *m) : std::nullopt;
    }
    if (!n)
      if (auto c = env("SLURM_ARRAY_TASK_COUNT")) n = parseIndex(*c);
  } else if (a.shards > 0) {
    throw std::invalid_argument("--shards " + std::to_string(a.shards) +
                                " needs this process's index: --shard K/N, $JOB_COMPLETION_INDEX or "
                                "$SLURM_ARRAY_TASK_ID");
  } else {
    return sh;  // a manifest, not sharded
  }
  if (!k) throw std::invalid_argument("$" + sh.from + " is not a non-negative index");
  if (!n || *n < 1)
    throw std::invalid_argument("$" + sh.from + " is set: give the number of shards with --shards N");
  if (*k >= *n)
    throw std::invalid_argument("$" + sh.from + " = " + std::to_string(*k) + " is not below --shards " +
                                std::to_string(*n));
  sh.k = *k;
  sh.n = *n;
  return sh;
}

int runAll(RunArgs a) {
  if (!a.manifest.empty()) {
    try {
      const auto listed = readManifest(a.manifest);
      a.inputs.insert(a.inputs.end(), listed.begin(), listed.end());
    } catch (const std::invalid_argument& e) {
      spdlog::error(text("dqmotion run: ", e.what()));
      return kBadInput;
    }
  }
  if (a.inputs.empty()) {
    spdlog::error("dqmotion run: no inputs (give them on the command line or in --manifest FILE)");
    return a.manifest.empty() ? kUsage : kBadInput;
  }
  Shard shard;
  try {
    shard = shardOf(a);
  } catch (const std::invalid_argument& e) {
    spdlog::error(text("dqmotion run: ", e.what()));
    return kUsage;
  }
  const bool resume = !a.no_resume && (a.resume || !a.manifest.empty());
  interrupt::install();
  const fs::path outdir(a.outdir);
  fs::create_directories(outdir);
  // distinct folders for inputs with the same stem
  std::vector<fs::path> dirs;
  std::map<std::string, int> seen;
  for (const auto& in : a.inputs) {
    std::string s = stemOf(in);
    const int k = ++seen[s];
    if (k > 1) s += "-" + std::to_string(k);
    dirs.push_back(outdir / s);
  }
  // an input inside the folder it would be replaced by (or the output folder itself) is refused
  for (const auto& in : a.inputs) {
    if (isCamera(in)) continue;
    if (samePath(in, outdir)) {
      spdlog::error(text("dqmotion run: -o ", outdir.string(), " is the input ", in,
                         ": refusing to overwrite an input; choose another output folder"));
      return kUsage;
    }
    for (const auto& d : dirs)
      if (isInside(in, d)) {
        spdlog::error(text("dqmotion run: the input ", in, " lies in ", d.string(),
                           ", which this run replaces with its results: refusing to overwrite an input; "
                           "choose another output folder"));
        return kUsage;
      }
  }
  // this shard's inputs (all without sharding); the folders above are named from the whole list
  std::vector<std::size_t> mine;
  for (std::size_t i = 0; i < a.inputs.size(); ++i)
    if (static_cast<long>(i % static_cast<std::size_t>(shard.n)) == shard.k) mine.push_back(i);
  if (!shard.from.empty())
    spdlog::info("dqmotion run: shard {}/{} (from {}): {} of {} input(s)", shard.k, shard.n, shard.from, mine.size(),
                 a.inputs.size());
  std::vector<Outcome> results(a.inputs.size());
  std::atomic<std::size_t> next{0}, done{0};
  Progress progress("run", static_cast<long>(mine.size()), "inputs");
  std::mutex m;
  auto worker = [&] {
    for (;;) {
      if (interrupt::requested()) return;  // no further input starts
      const std::size_t j = next++;
      if (j >= mine.size()) return;
      const std::size_t i = mine[j];
      results[i] = runInto(a.inputs[i], dirs[i], a, resume);
      std::lock_guard<std::mutex> lock(m);
      progress.update(static_cast<long>(++done));
    }
  };
  const unsigned n = std::max(1u, std::min<unsigned>(a.jobs, static_cast<unsigned>(std::max<std::size_t>(1, mine.size()))));
  std::vector<std::thread> pool;
  for (unsigned k = 0; k < n; ++k) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  progress.finish();
  int worst = kOk, failed = 0;
  if (interrupt::requested()) {  // SIGINT / SIGTERM: what was kept, exit 130 / 143
    std::size_t finished = 0, notStarted = 0;
    std::string kept;
    for (const std::size_t i : mine) {
      if (!results[i].started) {
        ++notStarted;
        results[i].report = "  not started: interrupted\n";
      } else if (!results[i].kept.empty()) {
        kept += (kept.empty() ? "" : "; ") + results[i].kept;
      } else if (results[i].code == kOk) {
        ++finished;
      }
    }
    for (const std::size_t i : mine)
      std::cout << a.inputs[i] << " -> " << dirs[i].string() << "\n" << results[i].report;
    std::string said = text("dqmotion run: interrupted (", interrupt::signalName(), "): ", finished, " of ",
                         mine.size(), " input(s) done");
    if (!kept.empty()) said += text(", kept ", kept);
    if (notStarted) said += text(", ", notStarted, " not started");
    spdlog::error(said);
    return interrupt::exitCode();
  }
  std::size_t skipped = 0;
  for (const std::size_t i : mine) {
    std::cout << a.inputs[i] << " -> " << dirs[i].string() << (results[i].code ? "  [FAILED]" : "") << "\n"
              << results[i].report;
    if (results[i].skipped) ++skipped;
    if (results[i].code) {
      ++failed;
      worst = std::max(worst, results[i].code);
    }
  }
  std::cout << mine.size() - static_cast<std::size_t>(failed) << " of " << mine.size() << " input(s) done"
            << (skipped ? " (" + std::to_string(skipped) + " by an earlier run)" : "")
            << (failed ? ", " + std::to_string(failed) + " failed" : "") << "\n";
  return worst;
}

Registrar reg_run(
    "run",
    "Video/camera/landmarks -> capture -> key positions -> every motion -> files and pictures, in "
    "one step",
    70, [](CLI::App& app) -> Handler {
      auto a = std::make_shared<RunArgs>();
      app.footer(
          "Each input's results go to OUTDIR/<input-stem>/: landmarks.jsonl (tracked inputs),\n"
          "overlay.mp4, one CSV per captured track and designed motion, joints.trc, seed-*.txt,\n"
          "angles.mot, body.bvh, scene.glb, viewer.html (--formats picks), session.json and PNG\n"
          "pictures/plots. A failed input is reported and the others go on;\n"
          "the exit code is the worst failure (2 bad input, 3 runtime). SIGINT / SIGTERM stop the\n"
          "run after the current frame (tracking) or input (design): the files are closed whole, what\n"
          "was kept is said, and the exit code is 130 / 143.\n\n"
          "Examples:\n"
          "  dqmotion run /usr/share/doc/opencv-doc/examples/data/vtest.avi -o out/run --frames 100\n"
          "  dqmotion run a.jsonl b.jsonl c.mp4 -o out/batch --jobs 2 --parts all-limbs --space planar");
      app.add_option("inputs", a->inputs,
                     "Videos, camera indices (0, /dev/video0), image folders or landmark .jsonl files "
                     "(landmarks also from a pipe, a FIFO or - = standard input)");
      app.add_option("--manifest", a->manifest,
                     "File listing more inputs, one a line (# comments; relative to its folder); "
                     "implies --resume (docs/scale.md)");
      app.add_option("--shard", a->shard,
                     "K/N: take input i of the whole list when i mod N = K (0 <= K < N); default with "
                     "--manifest: K from $JOB_COMPLETION_INDEX or $SLURM_ARRAY_TASK_ID");
      app.add_option("--shards", a->shards,
                     "N, the number of shards, when K comes from $JOB_COMPLETION_INDEX or "
                     "$SLURM_ARRAY_TASK_ID (Slurm: default $SLURM_ARRAY_TASK_COUNT)")
          ->check(CLI::Range(1L, 1000000L));
      auto* resume = app.add_flag("--resume", a->resume,
                                  "Skip an input whose folder is complete (holds dqmotion-done.txt); on "
                                  "with --manifest");
      app.add_flag("--no-resume", a->no_resume, "Redo every input, complete or not")->excludes(resume);
      app.add_option("-o,--output", a->outdir, "Output folder")->required();
      app.add_option("--jobs", a->jobs, "Inputs processed at once")->check(CLI::Range(1u, 64u))->capture_default_str();
      app.add_option("--space", a->space, "Capture planar or spatial poses")
          ->check(CLI::IsMember({"planar", "spatial"}))
          ->capture_default_str();
      app.add_option("--mode", a->space, "Same as --space")->check(CLI::IsMember({"planar", "spatial"}));
      app.add_option("--parts", a->parts,
                     "Body parts to capture (slugs, all-joints, all-limbs, right-hand, left-hand; default: "
                     "every joint and limb and the right hand)")
          ->delimiter(',');
      addFrameOptions(app, a->camera);
      app.add_option("--segment", a->segment,
                     "where the tracker switched people, keep the longest | first | all | N (1-based) "
                     "segment (default longest)")
          ->check([](const std::string& v) {
            return capture::SegmentChoice::parse(v) ? std::string() : std::string("longest, first, all or a number >= 1");
          });
      app.add_option("--columns", a->columns, "CSV column set")
          ->check(CLI::IsMember({"dq", "quat", "euler", "matrix"}))
          ->capture_default_str();
      app.add_option("--samples", a->samples, "Samples per designed motion")
          ->check(CLI::Range(std::size_t{2}, std::size_t{1000000}))
          ->capture_default_str();
      app.add_option("--frames", a->frames, "Track at most N frames of each video (0 = all)");
      app.add_option("--models", a->models, "Model folder for the tracker");
      app.add_option("--formats", a->formats,
                     "Files each result folder gets, comma-separated: csv, trc (the 33 body landmarks, "
                     "OpenSim), txt (the seed app's), mot (joint angles), bvh (the body skeleton), glb "
                     "(glTF: capture, key positions, motions), html (the viewer), or all; session.json "
                     "always (docs/exports.md)")
          ->delimiter(',')
          ->check([](const std::string& n) {
            try {
              ResultFormats::parse({n});
              return std::string();
            } catch (const std::invalid_argument& e) {
              return std::string(e.what());
            }
          })
          ->capture_default_str();
      app.add_flag("!--no-pictures", a->pictures, "Do not render PNG pictures and plots");
      app.add_flag("!--no-overlay", a->overlay, "Do not write the overlay video of tracked inputs");
      return [a] { return runAll(*a); };
    });

}  // namespace
}  // namespace dqm::cli
