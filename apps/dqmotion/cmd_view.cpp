// dqmotion view: one self-contained HTML viewer (three.js inlined; no network; opens from file://)
// of any set of inputs dqmotion reads — sessions with their motions, pose and key-position CSVs,
// paper tables, landmark JSON Lines, seed .txt, TRC (issue 15 item 1; docs/viewer.md).
//
// The data block is io::viewerJson (include/dqm/io/viewer.hpp); the page template and script are
// data/viewer/viewer.html and viewer.js, embedded at build time (data/viewer/embed.cmake); three.js
// is read from the three cache (scripts/fetch-three), found by the one rule:
//   1. the --three DIR option, 2. else the DQM_THREE_DIR environment variable,
//   3. else $HOME/.cache/dqmotion/three.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <stdexcept>
#include <sstream>
#include <string>
#include <vector>

#include "camera_options.hpp"
#include <spdlog/spdlog.h>

#include "command.hpp"
#include "dqm/io/atomic_file.hpp"
#include "dqm/io/convert.hpp"
#include "dqm/io/input.hpp"
#include "dqm/io/session.hpp"
#include "dqm/io/viewer.hpp"
#include "paths.hpp"
#include "view.hpp"

namespace dqm::cli {

// data/viewer/ embedded by data/viewer/embed.cmake (viewer_assets.cpp in the build folder)
extern const unsigned char kViewerHtml[];
extern const std::size_t kViewerHtmlSize;
extern const unsigned char kViewerJs[];
extern const std::size_t kViewerJsSize;

namespace {

namespace fs = std::filesystem;

constexpr const char* kThreeModule = "three.module.min.js";
constexpr const char* kOrbitControls = "OrbitControls.js";

struct ViewArgs {
  std::vector<std::string> inputs;
  std::string output;
  std::string three;
  std::string title;
  CameraOptions camera;
};

fs::path threeDirectory(const std::string& given) {
  if (!given.empty()) return given;
  if (const char* env = std::getenv("DQM_THREE_DIR"); env && *env) return env;
  const char* home = std::getenv("HOME");
  return fs::path(home && *home ? home : ".") / ".cache" / "dqmotion" / "three";
}

std::string readWhole(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string embedded(const unsigned char* bytes, std::size_t n) {
  return std::string(reinterpret_cast<const char*>(bytes), n);
}

/// The session's landmark file, resolved against the session's folder ("" when none).
fs::path landmarkFileOf(const io::Session& s, const fs::path& sessionPath) {
  if (s.landmark_file.empty()) return {};
  fs::path p(s.landmark_file);
  if (p.is_relative()) p = sessionPath.parent_path() / p;
  return p;
}

}  // namespace

ViewerWritten writeViewer(const std::vector<std::string>& paths, const fs::path& out, const std::string& three,
                          const std::string& givenTitle, const io::CameraSettings& camera) {
  const fs::path dir = threeDirectory(three);
  io::ViewerAssets assets;
  assets.page = embedded(kViewerHtml, kViewerHtmlSize);
  assets.script = embedded(kViewerJs, kViewerJsSize);
  for (const char* f : {kThreeModule, kOrbitControls})
    if (!fs::is_regular_file(dir / f))
      throw std::runtime_error("three.js is missing: no " + (dir / f).string() +
                               "; run scripts/fetch-three (or scripts/setup), or give its folder with "
                               "--three DIR or DQM_THREE_DIR");
  assets.three = readWhole(dir / kThreeModule);
  assets.orbit_controls = readWhole(dir / kOrbitControls);

  io::CaptureSettings o;
  o.camera = camera;
  std::vector<io::ViewerInput> inputs;
  std::map<std::string, int> names;
  ViewerWritten w;
  for (const auto& path : paths) {
    io::InputText text = io::readInput(path);
    std::optional<io::Session> session;
    if (text.format == io::FileFormat::kSessionJson) session = io::parseSession(text.text, text.name);
    io::ViewerInput in;
    in.name = io::isStdinName(path) ? "stdin" : fs::path(path).filename().string();
    if (++names[in.name] > 1) in.name = fs::path(path).parent_path().filename().string() + "/" + in.name;
    in.set = io::captureTracks(io::tracksFromInput(std::move(text)), o);
    if (session && !in.set.body_landmarks) {
      // the skeleton: the session's landmark file, captured in the session's frame
      const fs::path lm = landmarkFileOf(*session, path);
      if (!lm.empty() && fs::is_regular_file(lm)) {
        io::CaptureSettings lo = o;
        lo.camera.frame = std::string(capture::toString(in.set.frame));
        try {
          io::TrackSet l = io::captureTracks(io::readTracks(lm), lo);
          if (l.frame == in.set.frame && l.body_landmarks) in.set.body_landmarks = std::move(l.body_landmarks);
        } catch (const std::exception& e) {
          in.set.notes.push_back("skeleton not shown: the landmark file " + lm.string() + ": " + e.what());
        }
      } else if (!lm.empty()) {
        in.set.notes.push_back("skeleton not shown: the landmark file " + lm.string() + " is not there");
      }
    }
    if (!in.set.body_landmarks) {
      // a TRC's markers or joint tracks named as landmarks: their skeleton, where they have times
      try {
        io::LandmarkTable tab = io::landmarksFromTracks(in.set);
        const bool any = std::any_of(tab.points.begin(), tab.points.end(), [](const auto& f) {
          return std::any_of(f.begin(), f.end(), [](const auto& p) { return p.has_value(); });
        });
        const auto timed = std::find_if(in.set.tracks.begin(), in.set.tracks.end(), [](const io::PoseTrack& t) {
          return !t.key_positions && !t.motion;
        });
        if (any && timed != in.set.tracks.end() && io::timesKnown(*timed)) in.set.body_landmarks = std::move(tab);
      } catch (const std::invalid_argument&) {
        // tracks of different lengths: no skeleton (the tracks are still shown)
      }
    }
    w.tracks += in.set.tracks.size();
    inputs.push_back(std::move(in));
  }
  w.inputs = inputs.size();
  const std::string title =
      !givenTitle.empty() ? givenTitle
                          : "dqmotion view: " + (inputs.size() == 1 ? inputs.front().name
                                                                     : std::to_string(inputs.size()) + " inputs");
  const std::string page = io::viewerPage(assets, io::viewerJson(inputs, title), title);
  io::writeFileAtomically(out, page);
  w.bytes = page.size();
  w.problems = io::viewerProblems(inputs);
  return w;
}

namespace {

int runView(const ViewArgs& a) {
  if (fs::path(a.output).extension() != ".html" && fs::path(a.output).extension() != ".htm") {
    spdlog::error(text("dqmotion view: cannot write '", a.output, "': the output name must end in .html"));
    return kUsage;
  }
  std::vector<NamedPath> ins;
  for (const auto& i : a.inputs) ins.push_back({"input", i});
  if (int rc = checkPaths("view", ins, {{"-o", a.output}})) return rc;
  const ViewerWritten w = writeViewer(a.inputs, a.output, a.three, a.title, settingsOf(a.camera));
  for (const auto& p : w.problems) spdlog::warn(text("dqmotion view: warning: ", p));
  std::cout << "wrote " << a.output << " (" << w.tracks << " track(s) from " << w.inputs << " input(s), "
            << (w.bytes + 512) / 1024 << " KiB; open it in a browser, no network needed)\n";
  return kOk;
}

Registrar reg_view("view", "One self-contained HTML viewer (three.js) of sessions, tracks and motions", 65,
              [](CLI::App& app) -> Handler {
                auto a = std::make_shared<ViewArgs>();
                app.footer(
                    "Writes ONE .html file holding three.js, the data and the viewer: it opens from\n"
                    "file:// with no network. It plays the skeleton and the tracks over time (slider,\n"
                    "play/pause), shows key positions and every designed motion (frames, hand object,\n"
                    "limb cylinders, joint points, trajectories), a legend and plots of coordinates and\n"
                    "angles over time. Inputs in different frames (W px and C m) are shown with a\n"
                    "warning, in the page and here. three.js comes from scripts/fetch-three.\n\n"
                    "Examples:\n"
                    "  dqmotion view out/demo/arm_raise/session.json -o arm_raise.html\n"
                    "  dqmotion view keys.csv motion.csv -o both.html");
                app.add_option("inputs", a->inputs,
                               "Sessions, pose/key-position CSVs, paper tables, landmark .jsonl, seed .txt, TRC")
                    ->required()
                    ->check(existingInput());
                app.add_option("-o,--output", a->output, "The .html file to write")->required();
                app.add_option("--three", a->three,
                               "Folder with three.module.min.js and OrbitControls.js (default: DQM_THREE_DIR, "
                               "else ~/.cache/dqmotion/three)");
                app.add_option("--title", a->title, "Title of the page");
                addFrameOptions(app, a->camera);
                return [a] { return runView(*a); };
              });

}  // namespace
}  // namespace dqm::cli
