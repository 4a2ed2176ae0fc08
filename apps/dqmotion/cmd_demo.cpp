// dqmotion demo: everything on the built-in inputs, into one folder (issue 6; what scripts/demo
// runs). The seed report's four paper tables -> every kind of motion; the built-in landmark
// recording (data/landmarks/arm_raise.jsonl) -> capture -> key positions -> motions; and, when the
// tracker is built and its models are installed, a Debian sample video (opencv-doc) tracked and
// put through the same pipeline. Writes CSV, TRC, seed .txt, session JSON, and (with the render
// library) PNG figures and plots and the overlay video; then prints what it wrote and how to open
// it. What cannot be done in this build is skipped with the reason.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <system_error>

#include <unistd.h>
#include <string>
#include <vector>

#if DQM_HAVE_VISION
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#endif

#include <spdlog/spdlog.h>

#include "command.hpp"
#include "data_dir.hpp"
#include "dqm/io/atomic_file.hpp"
#include "dqm/io/convert.hpp"
#include "dqm/io/paper_tables.hpp"
#include "export_common.hpp"
#include "view.hpp"

namespace dqm::cli {
namespace {

namespace fs = std::filesystem;

struct DemoArgs {
  std::string outdir = "out/demo";
  std::string video;  ///< empty: the built-in camera move over Debian's messi5.jpg
  long frames = 0;
  bool pictures = true;
  bool tracking = true;
};

constexpr const char* kSamplePhoto = "/usr/share/doc/opencv-doc/examples/data/messi5.jpg";

#if DQM_HAVE_VISION
/// The built-in video: a 640x480 image sequence of a camera moving over Debian's messi5.jpg (a
/// person in full view): 4.5 s still, 2 s of zoom and pan, 4.5 s still, at 30 fps, so that each
/// still reads as a key position (hold 4 s). Debian's sample
/// videos show no person the tracker can see (vtest.avi's people are a few pixels tall).
fs::path writeCameraMove(const fs::path& folder) {
  const cv::Mat img = cv::imread(kSamplePhoto, cv::IMREAD_COLOR);
  if (img.empty()) throw std::runtime_error(std::string("cannot read ") + kSamplePhoto);
  fs::create_directories(folder);
  const int n = 330;
  for (int k = 0; k < n; ++k) {
    const double s = std::clamp((k - 135) / 60.0, 0.0, 1.0);
    const double e = s * s * (3 - 2 * s);  // smoothstep: starts and ends at rest
    const double zoom = 1.0 + 0.35 * e, dx = -90.0 * e, dy = 30.0 * e;
    const double fit = std::min(640.0 / img.cols, 480.0 / img.rows) * zoom;
    const cv::Matx23d m(fit, 0, 320 - fit * img.cols / 2 + dx, 0, fit, 240 - fit * img.rows / 2 + dy);
    cv::Mat out;
    cv::warpAffine(img, out, cv::Mat(m), cv::Size(640, 480), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
    char name[32];
    std::snprintf(name, sizeof name, "frame_%03d.png", k);
    cv::imwrite((folder / name).string(), out);
  }
  return folder;
}
#endif

/// First data folder holding the paper tables (data_dir.hpp: installed, or the shared folder's
/// copy, then the repo's, in a build tree).
fs::path paperTableDir() { return findData("paper_tables"); }

void listFiles(const std::string& title, const fs::path& root, const Written& w) {
  std::cout << title << "\n";
  for (const auto& f : w.files) std::cout << "  " << fs::relative(f, root).string() << "\n";
  for (const auto& s : w.skipped) std::cout << "  skipped: " << s << "\n";
}

/// The browser viewer of a result folder's session (docs/viewer.md), or why it was skipped.
void addViewer(const fs::path& dir, Written& w) {
  try {
    writeViewer({(dir / "session.json").string()}, dir / "viewer.html");
    w.files.push_back(dir / "viewer.html");
  } catch (const std::exception& e) {
    w.skipped.push_back("viewer.html: " + std::string(e.what()));
  }
}

int runDemo(DemoArgs a) {
  const fs::path root = fs::absolute(a.outdir);
  fs::create_directories(root);
  std::vector<std::string> skipped;
  std::size_t files = 0;
  if (!haveMotion()) skipped.push_back("motion design: this build has no motion library");
  Progress progress("demo", 6);
  spdlog::debug("dqmotion demo: data folders looked in: {}", dataDirsSearched());
  long step = 0;

  // 1. The paper tables: every kind of motion from each table's key positions.
  const fs::path tables = paperTableDir();
  if (tables.empty()) {
    skipped.push_back("paper tables: no paper_tables/ in " + dataDirsSearched());
  } else {
    for (const char* name : {"table_3_1_planar", "table_3_2_spatial", "table_4_1_femur", "table_4_2_spine"}) {
      const fs::path in = tables / (std::string(name) + ".csv");
      progress.update(++step);
      if (!fs::exists(in)) {
        skipped.push_back(in.string() + ": missing");
        continue;
      }
      const io::TrackSet set = io::tracksFromPaperTable(io::readPaperTable(in));
      std::vector<std::string> failures;
      const auto motions = designEveryMotion(set.tracks.front(), nullptr, 101, failures);
      const fs::path dir = root / "tables" / name;
      Written w = writeResults(dir, set, motions, "dq");
      // the table as printed, for `dqmotion render` (it reads paper tables directly)
      const fs::path printed = dir / (std::string(name) + "-as-printed.csv");
      io::copyFileAtomically(in, printed);
      w.files.push_back(printed);
#if DQM_HAVE_RENDER
      if (a.pictures) {
        // `dqmotion render` in this process, on the table's key positions in memory
        const bool hand = std::string(name).find("table_3") == 0;
        RenderOptions o;
        o.sets = {{std::string(name) + "-as-printed", set}};
        o.keys = o.trajectory = true;
        o.frames = hand;
        o.view = hand ? "iso" : "front";
        o.motions = {"screw", "bezier", "bspline:3", "interpolate:3:chord"};
        renderPicture(o, dir / "motions.png", dir / "render.log", "picture of " + std::string(name), w);
      }
#endif
      addViewer(dir, w);
      for (const auto& f : failures) w.skipped.push_back("motion " + f);
      listFiles(std::string("Paper table ") + name + " (" + std::to_string(motions.size()) +
                    " motions from " + std::to_string(set.tracks.front().present()) + " key positions):",
                root, w);
      files += w.files.size();
    }
  }

  // 2. The built-in landmark recording: capture, key positions, motions, files, pictures.
  {
    progress.update(++step);
    const fs::path rec = findData(fs::path("landmarks") / "arm_raise.jsonl");
    if (rec.empty()) {
      skipped.push_back("built-in recording landmarks/arm_raise.jsonl: not in " + dataDirsSearched());
    } else {
      PipelineOptions po;
      po.pictures = a.pictures;
      PipelineResult r = processLandmarks(rec, root / "arm_raise", po);
      addViewer(root / "arm_raise", r.written);
      listFiles("Built-in landmark recording arm_raise.jsonl (a person raising the right arm in two "
                "steps; " + std::to_string(r.tracks) + " tracks, " + std::to_string(r.motions) +
                    " motions):",
                root, r.written);
      files += r.written.files.size();
    }
  }

  // 3. A Debian sample video through the tracker.
  progress.update(++step);
#if DQM_HAVE_VISION
  if (!a.tracking) {
    skipped.push_back("tracking the sample video: --no-tracking");
  } else if (a.video.empty() && !fs::exists(kSamplePhoto)) {
    skipped.push_back(std::string("tracking: sample photo ") + kSamplePhoto +
                      " not found (installed by scripts/setup with opencv-doc)");
  } else if (!a.video.empty() && !fs::exists(a.video)) {
    skipped.push_back("tracking: sample video " + a.video + " not found");
  } else {
    const fs::path dir = root / (a.video.empty() ? fs::path("camera_move") : fs::path(a.video).stem());
    fs::create_directories(dir);
    // The built-in sequence's frames live in a temporary folder only while they are tracked (the
    // overlay video in the output shows them).
    fs::path tmpFrames;
    std::string label = a.video;
    if (a.video.empty()) {
      tmpFrames = fs::temp_directory_path() / ("dqmotion-demo-frames-" + std::to_string(getpid()));
      a.video = writeCameraMove(tmpFrames).string();
      label = std::string("camera move over ") + kSamplePhoto;
    }
    const fs::path lm = dir / "landmarks.jsonl";
    // `dqmotion track` in this process (track_command.hpp), what it says into track.log
    TrackArgs ta;
    ta.input = a.video;
    ta.output = lm.string();
    ta.overlay = (dir / "overlay.mp4").string();
    ta.max_frames = a.frames > 0 ? a.frames : 0;
    const int rc = trackInto(ta, dir / "track.log");
    if (!tmpFrames.empty()) fs::remove_all(tmpFrames);
    if (rc != 0) {
      skipped.push_back("tracking " + a.video + ": dqmotion track returned " + std::to_string(rc) +
                        " (models missing? run scripts/fetch-models; see " + (dir / "track.log").string() + ")");
    } else {
      PipelineOptions po;
      po.pictures = a.pictures;
      po.landmark_reference = "landmarks.jsonl";
      try {
        PipelineResult r = processLandmarks(lm, dir, po);
        addViewer(dir, r.written);
        r.written.files.insert(r.written.files.begin(), lm);
        if (fs::exists(dir / "overlay.mp4")) r.written.files.insert(r.written.files.begin() + 1, dir / "overlay.mp4");
        listFiles("Tracked video: " + label + " (" +
                      std::to_string(r.tracks) + " tracks, " + std::to_string(r.motions) + " motions):",
                  root, r.written);
        files += r.written.files.size();
      } catch (const std::exception& e) {
        skipped.push_back("capture from the tracked video: " + std::string(e.what()));
      }
    }
  }
#else
  skipped.push_back("tracking the sample video: this build has no tracker (vision library)");
#endif
#if !DQM_HAVE_RENDER
  skipped.push_back("PNG figures and plots: this build has no render library");
#endif
  progress.finish();

  std::cout << "\nWrote " << files << " files under " << root.string() << "\n";
  for (const auto& s : skipped) std::cout << "skipped: " << s << "\n";
  std::cout << "\nHow to open them:\n"
               "  *.png          any image viewer (xdg-open FILE.png)\n"
               "  *.mp4          any video player (the tracked landmarks drawn over the video)\n"
               "  viewer.html    any web browser (3D view, time slider, legend, plots; no network)\n"
               "  *.csv          a spreadsheet or pandas; '#' lines say what the file holds\n"
               "  joints.trc     OpenSim: File > Preview Experimental Data\n"
               "  seed-*.txt     the original web app's Choose File import (captures in frame W, px)\n"
               "  session.json   restores the captures, key positions and motions; convert it with\n"
               "                 dqmotion export " << (root / "arm_raise" / "session.json").string()
            << " -o OUT.csv|.trc|.txt\n";
  return kOk;
}

Registrar reg_demo("demo", "Run everything on the built-in inputs (paper tables, a recording, a sample video)", 80,
              [](CLI::App& app) -> Handler {
                auto a = std::make_shared<DemoArgs>();
                app.footer(
                    "Writes into one folder (default out/demo): tables/<table>/ for the seed report's\n"
                    "tables, arm_raise/ for the built-in recording, <video>/ for the tracked sample\n"
                    "video; then lists every file and how to open it.\n\n"
                    "Example:\n  dqmotion demo -o out/demo");
                app.add_option("-o,--output", a->outdir, "Output folder")->capture_default_str();
                app.add_option("--video", a->video,
                               "Video to track (default: a built-in camera move over Debian's messi5.jpg)")
                    ->check(CLI::Validator(
                        [](std::string& v) -> std::string {
                          std::error_code ec;
                          if (fs::exists(v, ec)) return {};  // a video file or an image folder
                          noteMissingInput();  // a named input that is not there: exit 2 (command.hpp)
                          return "no such video or image folder: " + v;
                        },
                        "VIDEO or FOLDER", "EXISTING_VIDEO"));
                app.add_option("--frames", a->frames, "Frames of the video to track (0 = all)")
                    ->capture_default_str();
                app.add_flag("!--no-pictures", a->pictures, "Skip PNG pictures and plots");
                app.add_flag("!--no-tracking", a->tracking, "Skip tracking the sample video");
                return [a] { return runDemo(*a); };
              });

}  // namespace
}  // namespace dqm::cli
