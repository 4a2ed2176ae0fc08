// The controller's actions of the script language (script_actions.hpp), one entry each; the help
// text is Controller::scriptHelp().
#include <algorithm>
#include <stdexcept>
#include <utility>

#include "controller.hpp"
#include "script_actions.hpp"

namespace dqm::studio {

namespace {

CaptureType captureTypeOf(const std::string& s) {
  if (s == "continuous") return CaptureType::kContinuous;
  if (s == "key-position" || s == "key") return CaptureType::kKeyPosition;
  if (s == "limb" || s == "limbs") return CaptureType::kLimb;
  if (s == "joint" || s == "joints") return CaptureType::kJoint;
  throw std::invalid_argument("unknown type of capture '" + s + "'");
}

capture::Space spaceOf(const std::string& s) {
  if (s == "planar") return capture::Space::kPlanar;
  if (s == "spatial") return capture::Space::kSpatial;
  throw std::invalid_argument("expected planar or spatial, got '" + s + "'");
}

render::View viewOf(const std::string& s) {
  const auto v = render::parseView(s);
  if (!v) throw std::invalid_argument("unknown view '" + s + "'");
  return *v;
}

MotionType motionTypeOf(const std::string& s) {
  const auto t = parseMotionType(s);
  if (!t) throw std::invalid_argument("unknown motion '" + s + "'");
  return *t;
}

}  // namespace

void Controller::addScriptActions() {
  addInputActions();
  addRecordingActions();
  addMotionActions();
  addViewActions();
  addFileActions();
}

// The inputs, the type of capture, the frame and the camera.
void Controller::addInputActions() {
  ScriptActions& A = actions_;
  using W = ScriptWords;
  A.add("load-landmarks", [this](const W& w) { needArguments(w, 1); loadLandmarks(w[1]); });
  A.add("import", [this](const W& w) { needArguments(w, 1); importFile(w[1]); });
  auto mode = [this](const W& w) {
    needArguments(w, 1);
    setCaptureType(captureTypeOf(w[1]));
    if (w.size() > 2) setSpace(spaceOf(w[2]));
  };
  A.add("capture", mode);
  A.add("mode", mode);
  A.add("space", [this](const W& w) { needArguments(w, 1); setSpace(spaceOf(w[1])); });
  A.add("select-joint", [this](const W& w) {
    needArguments(w, 1);
    const auto j = capture::parseJoint(w[1]);
    if (!j) throw std::invalid_argument("unknown joint '" + w[1] + "'");
    toggleJoint(*j);
  });
  A.add("select-limb", [this](const W& w) {
    needArguments(w, 1);
    const auto l = capture::parseLimb(w[1]);
    if (!l) throw std::invalid_argument("unknown limb '" + w[1] + "'");
    toggleLimb(*l);
  });
  A.add("click", [this](const W& w) {
    needArguments(w, 2);
    clickFigure(scriptDouble(w[1], "click"), scriptDouble(w[2], "click"));
  });
  A.add("frame", [this](const W& w) {
    needArguments(w, 1);
    const auto f = parseFrameSetting(w[1]);
    if (!f) throw std::invalid_argument("frame: expected auto, camera or pixels, got '" + w[1] + "'");
    setFrameSetting(*f);
  });
  A.add("fov", [this](const W& w) { needArguments(w, 1); setFov(scriptDouble(w[1], "fov")); });
  A.add("calibration", [this](const W& w) {
    needArguments(w, 1);
    if (w[1] == "none") clearCalibration();
    else loadCalibration(w[1]);
  });
  A.add("smooth", [this](const W& w) { needArguments(w, 1); setSmoothing(scriptOnOff(w[1])); });
}

// Recording, playback of the landmark source (the shell takes playback over while its live source
// is open, and "frames" to count UI frames), recovery, and the capture's editing.
void Controller::addRecordingActions() {
  ScriptActions& A = actions_;
  using W = ScriptWords;
  A.add("record", [this](const W& w) { startRecording(w.size() > 1 && w[1] == "gesture"); });
  A.add("stop", [this](const W&) { stopRecording(); });
  A.add("record-all", [this](const W&) { recordAll(); });
  A.add("frames", [this](const W& w) {
    needArguments(w, 1);
    const int n = scriptInt(w[1], "frames");
    if (n < 0) throw std::invalid_argument("frames: N must be >= 0");
    advance(static_cast<std::size_t>(n));
  });
  A.add("play", [this](const W& w) { play_.setPlaying(w.size() < 2 || scriptOnOff(w[1])); });
  A.add("pause", [this](const W&) { play_.setPlaying(false); });
  A.add("step", [this](const W& w) {
    play_.setPlaying(false);
    advance(w.size() > 1 ? static_cast<std::size_t>(std::max(0, scriptInt(w[1], "step"))) : 1);
  });
  A.add("loop", [this](const W& w) { needArguments(w, 1); play_.setLoop(scriptOnOff(w[1])); });
  A.add("recover", [this](const W&) { recover(); });
  A.add("discard-recovery", [this](const W&) { discardRecovery(); });
  A.add("rewind", [this](const W&) { rewind(); });
  A.add("track", [this](const W& w) {
    needArguments(w, 1);
    setActiveTrack(static_cast<std::size_t>(std::max(0, scriptInt(w[1], "track"))));
  });
  A.add("slider", [this](const W& w) { needArguments(w, 1); setSelectedPose(scriptInt(w[1], "slider")); });
  A.add("select", [this](const W&) { selectPose(); });
  A.add("delete", [this](const W&) { deletePose(); });
  A.add("select-positions", [this](const W&) { selectPositions(); });
  A.add("undo", [this](const W&) { undo(); });
  A.add("reset-keys", [this](const W&) { resetKeyPositions(); });
  A.add("reset-continuous", [this](const W&) { resetContinuous(); });
  A.add("segment", [this](const W& w) { runSegmentAction(w); });
}

// The Motions section and the Mechanism section (mechanism_actions.cpp).
void Controller::addMotionActions() {
  ScriptActions& A = actions_;
  using W = ScriptWords;
  auto motionAction = [this](const W& w) {
    needArguments(w, 1);
    const MotionType t = motionTypeOf(w[1]);
    const bool on = w[0] == "motion";
    auto& c = motionChoice(t);
    if (on && w.size() > 2) {  // checked before anything changes: a refusal changes nothing
      const int degree = scriptInt(w[2], "motion degree");
      if (degree < 1) throw std::invalid_argument("motion degree must be 1 or more, got " + w[2]);
      // the active track's key positions must carry it (the fit's degree is checked against its
      // control poses when designed)
      const std::size_t keys = keyCount();
      if ((t == MotionType::kBSplineApprox || t == MotionType::kBSplineInterp) && keys > 0 &&
          static_cast<std::size_t>(degree) + 1 > keys)
        throw std::invalid_argument("motion " + w[1] + " " + w[2] + ": " + degreeRefusal(degree, keys));
      c.spec.degree = degree;
    }
    c.enabled = on;
    if (on && w.size() > 3) {
      if (t == MotionType::kFit) {
        const int controls = scriptInt(w[3], "fit controls");
        if (controls < 0) throw std::invalid_argument("fit controls must be 0 (by tolerance) or more, got " + w[3]);
        c.spec.fit_controls = static_cast<std::size_t>(controls);
      } else {
        c.spec.param = motion::parseParametrization(w[3]);
      }
    }
  };
  A.add("motion", motionAction);
  A.add("motion-off", motionAction);
  A.add("samples", [this](const W& w) {
    needArguments(w, 1);
    const int n = scriptInt(w[1], "samples");
    if (n < kMinSamples || n > kMaxSamples)
      throw std::invalid_argument("samples: " + std::to_string(kMinSamples) + " ... " + std::to_string(kMaxSamples) +
                                  " samples per motion, got " + w[1]);
    samples_per_motion = n;
  });
  for (const char* name : {"synthesize", "mechanism-pick", "mechanism-phase", "mechanism-animate", "mechanism-clear"})
    A.add(name, [this](const W& w) { runMechanismAction(w); });
}

// The view's properties and camera.
void Controller::addViewActions() {
  ScriptActions& A = actions_;
  using W = ScriptWords;
  A.add("show", [this](const W& w) {
    needArguments(w, 2);
    const bool on = scriptOnOff(w[2]);
    const std::string& what = w[1];
    if (what == "continuous") view.continuous = on;
    else if (what == "keys" || what == "key-positions") view.key_positions = on;
    else if (what == "trajectory") view.trajectory = on;
    else if (what == "frames") view.frames = on;
    else if (what == "object") view.object = on;
    else if (what == "white") view.white = on;
    else if (what == "selection-ui") view.selection_ui = on;
    else throw std::invalid_argument("show: unknown property '" + what + "'");
  });
  A.add("density", [this](const W& w) {
    needArguments(w, 1);
    view.density = std::clamp(scriptInt(w[1], "density"), 1, 100);
  });
  A.add("object-size", [this](const W& w) {
    needArguments(w, 1);
    view.object_size = std::clamp(scriptInt(w[1], "object-size"), 1, 100);
  });
  A.add("reset-view", [this](const W& w) { resetView(w.size() > 1 ? viewOf(w[1]) : render::View::kFront); });
  A.add("view", [this](const W& w) { needArguments(w, 1); resetView(viewOf(w[1])); });
  A.add("orbit", [this](const W& w) {
    needArguments(w, 2);
    camera.orbit(scriptDouble(w[1], "orbit"), scriptDouble(w[2], "orbit"), 480);
  });
  A.add("pan", [this](const W& w) {
    needArguments(w, 2);
    camera.pan(scriptDouble(w[1], "pan"), scriptDouble(w[2], "pan"), 480);
  });
  A.add("zoom", [this](const W& w) { needArguments(w, 1); camera.zoom(scriptDouble(w[1], "zoom")); });
}

// Exports and sessions.
void Controller::addFileActions() {
  ScriptActions& A = actions_;
  using W = ScriptWords;
  A.add("export-keys", [this](const W& w) {
    needArguments(w, 1);
    message_ = wroteFiles(exportKeyPositions(w[1])) + exportNote();
  });
  A.add("export-captured", [this](const W& w) {
    needArguments(w, 1);
    message_ = wroteFiles(exportCaptured(w[1])) + exportNote();
  });
  A.add("export-body", [this](const W& w) {
    needArguments(w, 1);
    std::vector<std::string> angles;
    if (w.size() > 2) {
      std::string item;
      for (char ch : w[2] + ",")
        if (ch != ',') item += ch;
        else if (!item.empty()) angles.push_back(std::exchange(item, std::string()));
    }
    exportBody(w[1], angles);  // sets the message (files, frame, notes)
  });
  A.add("export-scene", [this](const W& w) {
    needArguments(w, 1);
    message_ = wroteFiles(exportScene(w[1])) + exportNote();
  });
  A.add("export-motion", [this](const W& w) {
    needArguments(w, 2);
    message_ = wroteFiles(exportMotion(motionTypeOf(w[1]), w[2])) + exportNote();
  });
  A.add("export-video", [this](const W& w) {
    needArguments(w, 1);
    exportViewVideo(w[1]);
    message_ = "wrote " + w[1];
  });
  A.add("save-session", [this](const W& w) {
    needArguments(w, 1);
    saveSession(w[1]);
    message_ = "session saved to " + w[1] + exportNote();
  });
  A.add("open-session", [this](const W& w) { needArguments(w, 1); openSession(w[1]); });
}

}  // namespace dqm::studio
