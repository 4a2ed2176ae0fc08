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
/// (Controller::runAction); the controller hands it the shell's actions: the waits, the prints,
/// screenshots, the live input's actions and quit. It also plays the landmark source in real time.
class ScriptRunner {
 public:
  ScriptRunner(App& app, std::vector<std::string> lines) : app_(app), lines_(std::move(lines)) {}

  /// Seconds since the runner was made.
  double now() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }

  /// A shell action of the script language: true when it is one (Controller::shellAction).
  bool shellAction(const std::string& name, const std::string& arg) {
    if (name == "wait") {
      waitUntil_ = now() + seconds(arg);
      app_.lastAdvance = now();
      return true;
    }
    if (name == "print-status") return print("status: " + app_.c.statusLine());
    if (name == "print-quality") {
      if (app_.c.qualityReport().empty()) std::printf("quality: no recording yet\n");
      for (const auto& l : app_.c.qualityReport()) std::printf("quality: %s\n", l.c_str());
      std::fflush(stdout);
      return true;
    }
    if (name == "print-segments") {
      if (app_.c.segments().empty()) std::printf("segments: no recording yet\n");
      for (const auto& l : app_.c.segmentLines()) std::printf("segments: %s\n", l.c_str());
      std::fflush(stdout);
      return true;
    }
    if (name == "list-cameras") {
      const auto cams = listCameras();
      if (cams.empty()) std::printf("%s\n", kNoCamera);
      for (const auto& cam : cams) std::printf("%s\n", cam.label().c_str());
      std::fflush(stdout);
      return true;
    }
    if (name == "frames") {
      uiFramesLeft_ = std::max(0, std::stoi(arg));
      return true;
    }
    if (name == "screenshot") {
      app_.frame();  // draw the current state, then read it back
      render::writePng(app_.screenshot(), arg);
      return true;
    }
    if (app_.live->built() && liveAction(name, arg)) return true;
    if (name == "quit") {
      quit = true;
      return true;
    }
    return false;
  }

  /// One UI frame of a scripted run: a landmark frame, a wait, or the next line; quit after the
  /// last line (and two frames drawn).
  void step(double start, int framesDrawn) {
    const bool liveDone = app_.live->finished();
    if (uiFramesLeft_ > 0) {
      --uiFramesLeft_;
      app_.c.advance(1);  // one landmark frame per UI frame: deterministic
    } else if (waitUntil_ >= 0) {
      playRealtime(start);
      if (start >= waitUntil_) waitUntil_ = -1;
    } else if (waitFrames_ >= 0) {
      if (app_.live->framesTaken() >= waitFrames_ || liveDone || start > waitDeadline_) waitFrames_ = -1;
    } else if (waitEnd_) {
      if (liveDone || start > waitDeadline_) {
        waitEnd_ = false;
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
      const auto due = static_cast<std::size_t>((start - app_.lastAdvance) * fps);
      if (due > 0) {
        app_.act([&] { c.advance(std::min<std::size_t>(due, 5)); });
        app_.lastAdvance += static_cast<double>(due) / fps;
        if (start - app_.lastAdvance > 0.5) app_.lastAdvance = start;  // fell behind: do not race to catch up
      }
      if (!c.loop() && c.cursor() >= c.sourceFrames()) c.setPlaying(false);
    } else {
      app_.lastAdvance = start;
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
  bool liveAction(const std::string& name, const std::string& arg) {
    LiveInput& live = *app_.live;
    if (name == "open-media" || name == "open-media-paused" || name == "open-camera") {
      if (arg.empty()) throw std::invalid_argument(name + " needs an input");
      live.openMedia(app_.c, arg, name == "open-media-paused");  // paused: no frame until 'step' or 'play'
      return true;
    }
    if (name == "close-media") {
      live.close();
      return true;
    }
    if (name == "reconnect") {
      live.reconnect(app_.c);
      return true;
    }
    if (name == "wait-frames") {
      const long n = std::stol(arg.empty() ? "1" : arg);
      waitFrames_ = live.framesTaken() + std::max(0L, n);
      waitDeadline_ = now() + 120;
      return true;
    }
    if (name == "wait-end") {
      waitEnd_ = true;
      waitDeadline_ = now() + 300;
      return true;
    }
    if (name == "export-camera-video") {
      if (arg.empty()) throw std::invalid_argument("export-camera-video needs OUT.mp4");
      live.saveRecording(app_.c, arg);
      return true;
    }
    if (live.open(app_.c) && (name == "play" || name == "pause" || name == "step" || name == "loop")) {
      if (name == "play") live.setPaused(!(arg.empty() || arg == "on" || arg == "1"));
      else if (name == "pause") live.setPaused(true);
      else if (name == "step") {
        const long n = arg.empty() ? 1 : std::stol(arg);
        for (long k = 0; k < n; ++k) live.step();
        waitFrames_ = live.framesTaken() + std::max(0L, n);  // the script goes on once they arrived
        waitDeadline_ = now() + 60;
      } else {
        if (arg != "on" && arg != "off") throw std::invalid_argument("loop on|off");
        live.setLoop(arg == "on");
      }
      return true;
    }
    return false;
  }

  App& app_;
  std::vector<std::string> lines_;
  std::size_t next_ = 0;
  const std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  // Waits of the script (the UI keeps running): until a time, a live frame count, a source's end.
  double waitUntil_ = -1, waitDeadline_ = -1;
  long waitFrames_ = -1;
  bool waitEnd_ = false;
  int uiFramesLeft_ = 0;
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
    app.c.renderView = [&app](const render::Scene& scene, const render::OrbitCamera& cam, int w, int h) {
      return app.renderViewOffscreen(scene, cam, w, h);
    };
    app.c.setJournalPath(o.journal);
    if (!o.frame.empty()) app.c.setFrameSetting(*parseFrameSetting(o.frame));
    if (o.fov) app.c.setFov(*o.fov);
    if (!o.landmarks.empty()) app.c.loadLandmarks(o.landmarks);
    if (!o.importFile.empty()) app.c.importFile(o.importFile);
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
    app.c.frameRecorded = [](const capture::LandmarkFrame& f) {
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
  app.c.shellAction = [&script](const std::string& name, const std::string& arg) {
    return script.shellAction(name, arg);
  };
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
    app.uiFrameMs = (script.now() - start) * 1000;
    if (script.quit && scripted && !o.screenshot.empty() && script.rc == 0) {
      try {
        render::writePng(app.screenshot(), o.screenshot);
        std::cout << "wrote " << o.screenshot << " (UI frame " << app.uiFrameMs << " ms)\n";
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
