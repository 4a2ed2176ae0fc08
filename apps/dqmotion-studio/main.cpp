// dqmotion-studio: the Dear ImGui + GLFW + OpenGL 3.3 shell over the Controller (issue 7).
// The canonical ImGui frame loop (poll -> new frame -> panes -> render); the 3D panes are drawn
// by dqm::render::Renderer from an ImGui draw callback into the pane's viewport.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <algorithm>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include "cameras.hpp"
#include "controller.hpp"
#include "dqm/io/error.hpp"
#include "dqm/render/image.hpp"
#include "options.hpp"
#include "ui.hpp"

namespace fs = std::filesystem;
using namespace dqm;
using namespace dqm::studio;

namespace {

// The end of --help: the option list itself is options.cpp's (CLI11).
const char* kHelp = R"(Crash journal: while recording, every landmark frame, pose and key position is appended to
$DQM_STUDIO_JOURNAL, else $XDG_STATE_HOME/dqmotion/recording.dqj (XDG_STATE_HOME absolute), else
~/.local/state/dqmotion/recording.dqj; it is flushed at least every 0.2 s and synced every second.
A recording stopped normally removes it; one left behind (crash, kill, quit while recording) is
offered for recovery at the next start (Recover / Discard; script: recover, discard-recovery).

Live input (with the tracker built): the Source section lists the cameras (/dev/video*) and opens
a camera or a video file, tracked off the UI thread; video files play, pause, step and loop; a
lost camera or a damaged file is reported and Reconnect opens it again. While recording from a
live source its frames, with the landmarks drawn, go to an MP4 that "Download camera recording"
saves. Shell script actions:
  open-media INPUT | open-camera N   a camera number, /dev/videoN or a video / image file
  open-media-paused INPUT            the same, paused before its first frame (then step / play)
  close-media | reconnect | list-cameras | print-status (the status line, on stdout)
  print-quality                      the last recording's quality report, 'quality: ' lines
  print-segments                     its segments between identity splits, 'segments: ' lines
  wait-frames N                      wait until N more live frames arrived (or the source ends)
  wait-end                           wait until the live source ends or is lost, print its state
  wait SECONDS                       run the UI for SECONDS, playing the landmark source in real time
  export-camera-video OUT.mp4        the last camera recording
  (play, pause, step, loop act on the live source while one is open)

Keys: R start/stop recording, K select the slider's pose as a key position, Delete delete it,
Ctrl+Z undo, Ctrl+E export the captured motion, Ctrl+S save the session, Space play/pause,
Right arrow step one frame, L loop on/off, Home reset the view.
Mouse in the 3D view: left drag orbit, right drag pan, wheel zoom.

)";

/// The script of --script (and --screenshot's run), one line per UI frame through the controller
/// (Controller::runAction), whose one table of actions it adds the shell's to: the waits, the
/// prints, screenshots, the live input's actions and quit. It also plays the landmark source in
/// real time.
class ScriptRunner {
 public:
  ScriptRunner(App& app, std::vector<std::string> lines) : app_(app), lines_(std::move(lines)) {}

  /// Seconds since the runner was made.
  double now() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }

  /// The shell's actions, added to the controller's table (script_actions.hpp): the waits, the
  /// prints, screenshots, UI frames, quit and (a build with the tracker) the live input's, which
  /// takes playback over while its source is open.
  void addActions(ScriptActions& A) {
    using W = ScriptWords;
    auto arg = [](const W& w) { return w.size() > 1 ? w[1] : std::string(); };
    A.add("wait", [this, arg](const W& w) {
      wait_until_ = now() + seconds(arg(w));
      app_.last_advance = now();
    });
    A.add("print-status", [this](const W&) { print("status: " + app_.c.statusLine()); });
    A.add("print-quality", [this](const W&) {
      if (app_.c.qualityReport().empty()) std::printf("quality: no recording yet\n");
      for (const auto& l : app_.c.qualityReport()) std::printf("quality: %s\n", l.c_str());
      std::fflush(stdout);
    });
    A.add("print-segments", [this](const W&) {
      if (app_.c.segments().empty()) std::printf("segments: no recording yet\n");
      for (const auto& l : app_.c.segmentLines()) std::printf("segments: %s\n", l.c_str());
      std::fflush(stdout);
    });
    A.add("list-cameras", [](const W&) {
      const auto cams = listCameras();
      if (cams.empty()) std::printf("%s\n", kNoCamera);
      for (const auto& cam : cams) std::printf("%s\n", cam.label().c_str());
      std::fflush(stdout);
    });
    // N UI frames, one landmark frame each (deterministic), instead of N frames at once
    A.add("frames", [this](const W& w) {
      needArguments(w, 1);
      const int n = scriptInt(w[1], "frames");
      if (n < 0) throw std::invalid_argument("frames: N must be >= 0");
      ui_frames_left_ = n;
    });
    A.add("screenshot", [this, arg](const W& w) {
      app_.frame();  // draw the current state, then read it back
      render::writePng(app_.screenshot(), arg(w));
    });
    A.add("quit", [this](const W&) { quit = true; });
    if (app_.live->built()) addLiveActions(A);
  }

  /// One UI frame of a scripted run: a landmark frame, a wait, or the next line; quit after the
  /// last line (and two frames drawn).
  void step(double start, int framesDrawn) {
    const bool liveDone = app_.live->finished();
    if (ui_frames_left_ > 0) {
      --ui_frames_left_;
      app_.c.advance(1);  // one landmark frame per UI frame: deterministic
    } else if (wait_until_ >= 0) {
      playRealtime(start);
      if (start >= wait_until_) wait_until_ = -1;
    } else if (wait_frames_ >= 0) {
      if (app_.live->framesTaken() >= wait_frames_ || liveDone || start > wait_deadline_) wait_frames_ = -1;
    } else if (wait_end_) {
      if (liveDone || start > wait_deadline_) {
        wait_end_ = false;
        print("live source: " + app_.c.statusLine());
      }
    } else if (next_ < lines_.size()) {
      const std::string line = lines_[next_++];
      try {
        app_.c.runAction(line);
      } catch (const dqm::io::ParseError& e) {
        std::cerr << "dqmotion-studio: script line " << next_ << ": " << e.what() << "\n";
        rc = 2;
        quit = true;
      } catch (const std::exception& e) {
        std::cerr << "dqmotion-studio: script line " << next_ << " (" << line << "): " << e.what() << "\n";
        rc = 2;
        quit = true;
      }
    } else if (framesDrawn > 2) {
      quit = true;
    }
  }

  /// Real-time playback of the landmark source (interactive, and the script's 'wait').
  void playRealtime(double start) {
    Controller& c = app_.c;
    if (c.playing() && c.sourceFrames()) {
      const double fps = c.sourceFps() > 0 ? c.sourceFps() : 30;
      const auto due = static_cast<std::size_t>((start - app_.last_advance) * fps);
      if (due > 0) {
        app_.act([&] { c.advance(std::min<std::size_t>(due, 5)); });
        app_.last_advance += static_cast<double>(due) / fps;
        if (start - app_.last_advance > 0.5) app_.last_advance = start;  // fell behind: do not race to catch up
      }
      if (!c.loop() && c.cursor() >= c.sourceFrames()) c.setPlaying(false);
    } else {
      app_.last_advance = start;
    }
  }

  bool quit = false;
  int rc = 0;

 private:
  static double seconds(const std::string& v) {
    std::size_t used = 0;
    double x = -1;
    try {
      x = std::stod(v, &used);
    } catch (const std::exception&) {
    }
    if (used != v.size() || !(x >= 0) || x > 3600) throw std::invalid_argument("wait: seconds 0 ... 3600, got '" + v + "'");
    return x;
  }

  static bool print(const std::string& line) {
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
    return true;
  }

  /// The live input's actions (a build with the tracker).
  void addLiveActions(ScriptActions& A) {
    using W = ScriptWords;
    LiveInput& live = *app_.live;
    auto arg = [](const W& w) { return w.size() > 1 ? w[1] : std::string(); };
    for (const char* name : {"open-media", "open-media-paused", "open-camera"})
      A.add(name, [this, &live, arg](const W& w) {
        if (arg(w).empty()) throw std::invalid_argument(w[0] + " needs an input");
        live.openMedia(app_.c, arg(w), w[0] == "open-media-paused");  // paused: no frame until 'step' or 'play'
      });
    A.add("close-media", [&live](const W&) { live.close(); });
    A.add("reconnect", [this, &live](const W&) { live.reconnect(app_.c); });
    A.add("wait-frames", [this, &live, arg](const W& w) {
      const long n = std::stol(arg(w).empty() ? "1" : arg(w));
      wait_frames_ = live.framesTaken() + std::max(0L, n);
      wait_deadline_ = now() + 120;
    });
    A.add("wait-end", [this](const W&) {
      wait_end_ = true;
      wait_deadline_ = now() + 300;
    });
    A.add("export-camera-video", [this, &live, arg](const W& w) {
      if (arg(w).empty()) throw std::invalid_argument("export-camera-video needs OUT.mp4");
      live.saveRecording(app_.c, arg(w));
    });
    // Playback: the live source while one is open, else the landmark source (the controller's).
    A.insert("play", [this, &live, arg](const W& w, const ScriptActions::Action& before) {
      if (!live.open(app_.c)) return before(w);
      live.setPaused(!(arg(w).empty() || arg(w) == "on" || arg(w) == "1"));
    });
    A.insert("pause", [this, &live](const W& w, const ScriptActions::Action& before) {
      if (!live.open(app_.c)) return before(w);
      live.setPaused(true);
    });
    A.insert("step", [this, &live, arg](const W& w, const ScriptActions::Action& before) {
      if (!live.open(app_.c)) return before(w);
      const long n = arg(w).empty() ? 1 : std::stol(arg(w));
      for (long k = 0; k < n; ++k) live.step();
      wait_frames_ = live.framesTaken() + std::max(0L, n);  // the script goes on once they arrived
      wait_deadline_ = now() + 60;
    });
    A.insert("loop", [this, &live, arg](const W& w, const ScriptActions::Action& before) {
      if (!live.open(app_.c)) return before(w);
      if (arg(w) != "on" && arg(w) != "off") throw std::invalid_argument("loop on|off");
      live.setLoop(arg(w) == "on");
    });
  }

  App& app_;
  std::vector<std::string> lines_;
  std::size_t next_ = 0;
  const std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  // Waits of the script (the UI keeps running): until a time, a live frame count, a source's end.
  double wait_until_ = -1, wait_deadline_ = -1;
  long wait_frames_ = -1;
  bool wait_end_ = false;
  int ui_frames_left_ = 0;
};

/// GLFW, an OpenGL 3.3 core window and Dear ImGui on it; false (said on stderr) when there is no
/// display or no such context.
bool openWindow(App& app, int width, int height, bool scripted) {
  if (!glfwInit()) {
    const char* why = nullptr;
    glfwGetError(&why);
    std::cerr << "dqmotion-studio: no display (" << (why ? why : "glfwInit failed")
              << "); for pictures without a display use 'dqmotion render'\n";
    return false;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_SAMPLES, 4);
  app.window = glfwCreateWindow(width, height, "dqmotion-studio", nullptr, nullptr);
  if (!app.window) {
    const char* why = nullptr;
    glfwGetError(&why);
    std::cerr << "dqmotion-studio: cannot open an OpenGL 3.3 window: " << (why ? why : "?") << "\n";
    glfwTerminate();
    return false;
  }
  glfwMakeContextCurrent(app.window);
  glfwSwapInterval(scripted ? 0 : 1);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(app.window, true);
  ImGui_ImplOpenGL3_Init("#version 330");
  return true;
}

/// The renderer, and what the command line asked to open: the journal, the frame settings, a
/// landmark file, an import, a calibration. Returns 0, or 2 for an input that cannot be opened.
int startUp(App& app, const StudioOptions& o) {
  int rc = 0;
  try {
    app.renderer = std::make_unique<render::Renderer>();
    app.c.render_view = [&app](const render::Scene& scene, const render::OrbitCamera& cam, int w, int h) {
      return app.renderViewOffscreen(scene, cam, w, h);
    };
    app.c.setJournalPath(o.journal);
    if (!o.frame.empty()) app.c.setFrameSetting(*parseFrameSetting(o.frame));
    if (o.fov) app.c.setFov(*o.fov);
    if (!o.landmarks.empty()) app.c.loadLandmarks(o.landmarks);
    if (!o.import_file.empty()) app.c.importFile(o.import_file);
    if (!o.calibration.empty()) {  // after the source: checked against its image size
      app.calibrationInput(o.calibration);
      // A bad calibration file is the status line's error; the studio stays usable.
      app.act([&] { app.c.loadCalibration(o.calibration); });
    }
  } catch (const std::exception& e) {
    std::cerr << "dqmotion-studio: " << e.what() << "\n";
    rc = 2;
  }
  if (o.trace) {
    std::printf("pid %d\n", static_cast<int>(getpid()));
    std::fflush(stdout);
    app.c.frame_recorded = [](const capture::LandmarkFrame& f) {
      std::printf("recorded frame %lld t %.6f\n", static_cast<long long>(f.frame), f.t);
      std::fflush(stdout);
    };
  }
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  int optionsExit = 0;
  const auto parsed = dqm::studio::parseStudioOptions(argc, argv, Controller::defaultJournalPath().string(),
                                                      std::string(kHelp) + Controller::scriptHelp(), optionsExit);
  if (!parsed) return optionsExit;
  const StudioOptions& o = *parsed;
  std::vector<std::string> lines;
  if (!o.script.empty()) {
    std::ifstream in(o.script);
    if (!in) {
      std::cerr << "dqmotion-studio: cannot read the script " << o.script << "\n";
      return 2;
    }
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  const bool scripted = !o.script.empty() || !o.screenshot.empty();
  App app;
  if (!openWindow(app, o.width, o.height, scripted)) return 3;
  ScriptRunner script(app, std::move(lines));
  script.rc = startUp(app, o);
  script.quit = script.rc != 0;
  script.addActions(app.c.scriptActions());
  int frameCount = 0;
  std::string lastMessage;
  while (!script.quit && !glfwWindowShouldClose(app.window)) {
    glfwPollEvents();
    const double start = script.now();
    if (scripted)
      script.step(start, frameCount);
    else
      script.playRealtime(start);
    app.live->poll(app.c, app.actor());
    if (scripted && app.c.message() != lastMessage) {
      lastMessage = app.c.message();
      std::printf("message: %s\n", lastMessage.c_str());
      std::fflush(stdout);
    }
    app.frame();
    glFinish();
    app.ui_frame_ms = (script.now() - start) * 1000;
    if (script.quit && scripted && !o.screenshot.empty() && script.rc == 0) {
      try {
        render::writePng(app.screenshot(), o.screenshot);
        std::cout << "wrote " << o.screenshot << " (UI frame " << app.ui_frame_ms << " ms)\n";
      } catch (const std::exception& e) {
        std::cerr << "dqmotion-studio: " << e.what() << "\n";
        script.rc = 3;
      }
    }
    glfwSwapBuffers(app.window);
    ++frameCount;
  }
  app.renderer.reset();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(app.window);
  glfwTerminate();
  return script.rc;
}
