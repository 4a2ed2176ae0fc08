// dqmotion-studio: the control column: source, camera frame, capture, recording, editing, motions, view, exports, sessions, quality, segments and the mechanism (ui.hpp).
#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "ui.hpp"
#include "video_overlay.hpp"

namespace dqm::studio {

namespace fs = std::filesystem;

void App::controlBox(ImVec2 pos, ImVec2 size) {
  beginPane("Control box", pos, size);
  if (ImGui::CollapsingHeader("Type of Capture", ImGuiTreeNodeFlags_DefaultOpen)) captureSection();
  if (ImGui::CollapsingHeader("Camera and depth", ImGuiTreeNodeFlags_DefaultOpen)) cameraSection();
  if (ImGui::CollapsingHeader("Quality of the last recording", ImGuiTreeNodeFlags_DefaultOpen)) qualitySection();
  if (ImGui::CollapsingHeader("Segments (one person each)", ImGuiTreeNodeFlags_DefaultOpen))
    segmentSection(c);
  if (ImGui::CollapsingHeader("Source", ImGuiTreeNodeFlags_DefaultOpen)) sourceSection();
  if (ImGui::CollapsingHeader("Motion Properties", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::Checkbox("Continuous Motion", &c.view.continuous);
    ImGui::SameLine(200);
    ImGui::Checkbox("Key Positions", &c.view.key_positions);
    ImGui::Checkbox("Trajectory", &c.view.trajectory);
    ImGui::SameLine(200);
    ImGui::Checkbox("Coordinate Frames", &c.view.frames);
    ImGui::Checkbox("Object", &c.view.object);
    ImGui::SameLine(200);
    ImGui::Checkbox("White Background", &c.view.white);
  }
  if (ImGui::CollapsingHeader("Type of Motion", ImGuiTreeNodeFlags_DefaultOpen)) motionTypeSection();
  if (ImGui::CollapsingHeader("Mechanism", ImGuiTreeNodeFlags_DefaultOpen)) mechanismSection(c, motionAspect());
  if (ImGui::CollapsingHeader("General Settings", ImGuiTreeNodeFlags_DefaultOpen)) generalSection();
  ImGui::End();
}

/// The type of capture, planar / spatial, the skeleton pane's use, start / stop and recovery.
void App::captureSection() {
  const std::pair<CaptureType, const char*> types[] = {
      {CaptureType::kContinuous, "Continuous Motion Capture"}, {CaptureType::kKeyPosition, "Key Position Capture"},
      {CaptureType::kLimb, "Limb Motion Capture"}, {CaptureType::kJoint, "Joint Motion Capture"}};
  ImGui::BeginDisabled(c.recording());
  for (const auto& [t, name] : types) {
    bool on = c.captureType() == t;
    if (ImGui::Checkbox(name, &on)) act([&] { c.setCaptureType(on ? t : CaptureType::kNone); });
  }
  ImGui::BeginDisabled(c.captureType() == CaptureType::kNone);
  bool planar = c.space() == capture::Space::kPlanar, spatial = c.space() == capture::Space::kSpatial;
  if (ImGui::Checkbox("Planar", &planar) && planar) act([&] { c.setSpace(capture::Space::kPlanar); });
  ImGui::SameLine();
  if (ImGui::Checkbox("Spatial", &spatial) && spatial) act([&] { c.setSpace(capture::Space::kSpatial); });
  ImGui::EndDisabled();
  ImGui::EndDisabled();
  int ui = c.view.selection_ui ? 0 : 1;
  const char* uis[] = {"Selection UI", "Pose Skeleton"};
  ImGui::SetNextItemWidth(160);
  if (ImGui::Combo("skeleton pane", &ui, uis, 2)) c.view.selection_ui = ui == 0;
  ImGui::Checkbox("start by gesture", &by_gesture);
  tooltip("hold the index fingertip in the green circle: 5 s countdown, then recording");
  ImGui::SameLine();
  if (!c.recording()) {
    ImGui::BeginDisabled(!c.canStartRecording());
    if (ImGui::Button("Start Recording")) act([&] { c.startRecording(by_gesture); c.setPlaying(true); });
    ImGui::EndDisabled();
    if (!c.canStartRecording()) tooltip(c.whyCannotRecord().c_str());
    else tooltip("R");
  } else if (ImGui::Button("Stop Recording")) {
    act([&] { c.stopRecording(); });
  }
  if (c.pendingRecovery()) {
    ImGui::TextColored(ImVec4(1, 0.8f, 0.2f, 1), "unfinished recording in the journal");
    ImGui::SameLine();
    if (ImGui::SmallButton("Recover")) act([&] { c.recover(); });
    ImGui::SameLine();
    if (ImGui::SmallButton("Discard")) act([&] { c.discardRecovery(); });
  }
}

/// Each type of motion, shown or not, with its degree, parametrisation and fit settings; the
/// density, object size and samples per motion.
void App::motionTypeSection() {
  const int keys = static_cast<int>(c.keyCount());
  const char* names[] = {"Screw", "Bezier", "B-Spline Approximation", "B-Spline Interpolation", "Least-squares fit"};
  for (int i = 0; i < kMotionTypes; ++i) {
    const auto t = static_cast<MotionType>(i);
    MotionChoice& ch = c.motionChoice(t);
    ImGui::PushID(i);
    ImGui::PushStyleColor(ImGuiCol_Text, col4(motionColor(t) == render::Rgb{0, 0, 0} ? render::colors::kWhite : motionColor(t)));
    ImGui::Checkbox(names[i], &ch.enabled);
    ImGui::PopStyleColor();
    if (t == MotionType::kBSplineApprox || t == MotionType::kBSplineInterp || t == MotionType::kFit) {
      ImGui::SameLine(230);
      ImGui::SetNextItemWidth(70);
      const int maxDeg = std::max(1, (t == MotionType::kFit ? static_cast<int>(c.poseCount()) : keys) - 1);
      ImGui::SliderInt("degree", &ch.spec.degree, 1, std::max(1, std::min(maxDeg, 10)));
      tooltip("degrees 1 ... N-1 for N key positions");
    }
    if (t == MotionType::kBSplineInterp || t == MotionType::kFit) {
      ImGui::SameLine();
      int p = static_cast<int>(ch.spec.param);
      const char* ps[] = {"uniform", "chord", "centripetal"};
      ImGui::SetNextItemWidth(100);
      if (ImGui::Combo("##param", &p, ps, 3)) ch.spec.param = static_cast<motion::Parametrization>(p);
    }
    if (t == MotionType::kFit) {
      ImGui::SetNextItemWidth(100);
      int controls = static_cast<int>(std::min<std::size_t>(ch.spec.fit_controls, 1u << 24));
      if (ImGui::InputInt("controls (0 = tolerance)", &controls))
        ch.spec.fit_controls = static_cast<std::size_t>(std::max(0, controls));
      if (ch.spec.fit_controls == 0) {
        ImGui::SetNextItemWidth(100);
        ImGui::InputDouble("tolerance", &ch.spec.fit_tolerance, 0.01, 0.1, "%.3f");
      }
    }
    ImGui::PopID();
  }
  ImGui::SetNextItemWidth(200);
  ImGui::SliderInt("Density", &c.view.density, 1, 100, "%d %%");
  ImGui::SetNextItemWidth(200);
  ImGui::SliderInt("Object Size", &c.view.object_size, 1, 100, "%d %%");
  ImGui::SetNextItemWidth(200);
  if (ImGui::InputInt("Samples", &c.samples_per_motion, 10, 100))
    c.samples_per_motion = std::clamp(c.samples_per_motion, Controller::kMinSamples, Controller::kMaxSamples);
  tooltip("samples per designed motion (the `samples N` script action)");
}

/// Resets, the 3D view's presets, every export, the video, the import and the session.
void App::generalSection() {
  if (ImGui::Button("Reset Key Positions")) act([&] { c.resetKeyPositions(); });
  ImGui::SameLine();
  if (ImGui::Button("Reset Continuous Motion")) act([&] { c.resetContinuous(); });
  if (ImGui::Button("Reset To Original Position")) act([&] { c.resetView(render::View::kFront, motionAspect()); });
  tooltip("reset the 3D view (Home)");
  for (auto v : {render::View::kSide, render::View::kTop, render::View::kIso}) {
    ImGui::SameLine();
    const char* n = v == render::View::kSide ? "side" : v == render::View::kTop ? "top" : "iso";
    if (ImGui::SmallButton(n)) act([&] { c.resetView(v, motionAspect()); });
  }
  ImGui::SetNextItemWidth(260);
  ImGui::InputText("export to", export_path, sizeof export_path);
  tooltip(".csv (pose CSV), .json (session), .txt (seed app), .trc (OpenSim), .glb (glTF); Export Body:\n"
          ".bvh, .trc (33 landmarks), .mot/.sto (joint angles)");
  if (ImGui::Button("Export Key Positions")) act([&] { c.setMessage(Controller::wroteFiles(c.exportKeyPositions(export_path)) + c.exportNote()); });
  ImGui::SameLine();
  if (ImGui::Button("Export Captured Motion")) act([&] { c.setMessage(Controller::wroteFiles(c.exportCaptured(export_path)) + c.exportNote()); });
  ImGui::SameLine();
  if (ImGui::Button("Export Scene (glTF)")) act([&] {
    fs::path p = export_path;
    p.replace_extension(".glb");
    c.setMessage(Controller::wroteFiles(c.exportScene(p)) + c.exportNote());
  });
  tooltip("the capture, its key positions and every designed motion as one .glb (Blender, three.js)");
  ImGui::SameLine();
  if (ImGui::Button("Export Body")) act([&] { c.exportBody(export_path); });  // sets the message
  tooltip(".bvh skeleton, .trc the 33 landmarks or .mot/.sto joint angles (the extension chooses) from the\n"
          "last recording's landmark frames, else the landmark source's, as `dqmotion export` writes them");
  for (int i = 0; i < kMotionTypes; ++i) {
    const auto t = static_cast<MotionType>(i);
    if (!c.motionChoice(t).enabled) continue;
    if (i) ImGui::SameLine();
    const std::string label = std::string("Export ") + toString(t);
    if (ImGui::Button(label.c_str())) act([&] { c.setMessage(Controller::wroteFiles(c.exportMotion(t, export_path)) + c.exportNote()); });
  }
  if (ImGui::Button("Download Video")) act([&] {
    fs::path p = export_path;
    p.replace_extension(".mp4");
    c.exportViewVideo(p);
    c.setMessage("wrote " + p.string());
  });
  tooltip("the 3D view as MP4");
  ImGui::SameLine();
  if (ImGui::Button("Choose File")) open_import = true;
  tooltip("import a file (file dialog)");
  ImGui::SetNextItemWidth(260);
  ImGui::InputText("session", session_path, sizeof session_path);
  if (ImGui::Button("Save Session")) act([&] { c.saveSession(session_path); c.setMessage(std::string("saved ") + session_path); });
  ImGui::SameLine();
  if (ImGui::Button("Open Session")) act([&] { c.openSession(session_path); });
}

void App::sourceSection() {
  // Playback of the current source (landmark file, or the live camera / video).
  const bool liveNow = live->open(c);
  bool paused = !c.playing(), looping = c.loop();
  if (liveNow) {
    paused = live->paused();
    looping = live->loop();
  }
  if (ImGui::Button(paused ? "Play" : "Pause")) togglePlay();
  tooltip("play / pause the source (Space)");
  ImGui::SameLine();
  if (ImGui::Button("Step")) stepOne();
  tooltip("one frame forward, paused (Right arrow)");
  ImGui::SameLine();
  ImGui::BeginDisabled(liveNow);
  if (ImGui::Button("Rewind")) c.rewind();
  tooltip("back to the first frame of the landmark file");
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Checkbox("Loop", &looping)) toggleLoop();
  tooltip("start again at the end of the file (L)");
  if (!liveNow) ImGui::Text("landmarks: %zu / %zu frames", c.cursor(), c.sourceFrames());
  else ImGui::TextUnformatted(live->statusLine().c_str());
  live->sourceUi(c, actor());  // cameras, a video file, reconnect, the camera recording
}

/// Frame of spatial capture, field of view or calibration file, the live depth readout.
void App::cameraSection() {
  ImGui::BeginDisabled(c.recording());
  int f = static_cast<int>(c.frameSetting());
  const char* frames[] = {"auto (camera with world landmarks)", "camera C (metres)", "pixels W (px)"};
  ImGui::SetNextItemWidth(260);
  if (ImGui::Combo("frame", &f, frames, 3)) act([&] { c.setFrameSetting(static_cast<FrameSetting>(f)); });
  tooltip("the frame of spatial poses: C = metres, origin at the camera, x right, y up, z toward you "
          "(the subject has z < 0); W = source-image pixels. Planar capture is always in px.");
  float fov = static_cast<float>(c.fov());
  ImGui::SetNextItemWidth(160);
  ImGui::BeginDisabled(!c.calibrationPath().empty());
  if (ImGui::SliderFloat("FOV (deg)", &fov, 30.f, 120.f, "%.1f") && fov > 0) act([&] { c.setFov(fov); });
  ImGui::EndDisabled();
  tooltip("horizontal field of view of the camera when there is no calibration (default 60: a laptop webcam)");
  ImGui::SameLine();
  bool smooth = c.smoothing();
  if (ImGui::Checkbox("smooth", &smooth)) act([&] { c.setSmoothing(smooth); });
  tooltip("live One Euro smoothing of the poses as they are recorded");
  ImGui::SetNextItemWidth(260);
  ImGui::InputText("calibration", calibration_path, sizeof calibration_path);
  tooltip("a calibration file from 'dqmotion calibrate' (.yaml or .json)");
  ImGui::SameLine();
  if (ImGui::SmallButton("Load")) act([&] { c.loadCalibration(calibration_path); });
  ImGui::SameLine();
  ImGui::BeginDisabled(c.calibrationPath().empty());
  if (ImGui::SmallButton("Clear")) act([&] { c.clearCalibration(); });
  ImGui::EndDisabled();
  ImGui::EndDisabled();
  const FramePlan plan = c.framePlan();
  if (!plan.problem.empty()) ImGui::TextColored(ImVec4(1, 0.35f, 0.35f, 1), "frame C unavailable: %s", plan.problem.c_str());
  else if (plan.frame == capture::PoseFrame::kCamera) ImGui::Text("spatial: frame C (m), %s", plan.camera->source.c_str());
  else ImGui::TextDisabled("frame W (px)%s%s", plan.note.empty() ? "" : ": ", plan.note.c_str());
  if (ImGui::IsItemHovered() && plan.camera) ImGui::SetTooltip("%s", capture::describe(*plan.camera).c_str());
  if (c.depthReadout().empty()) {
    ImGui::TextDisabled("depth from the camera: no frame yet");
  } else {
    ImGui::TextUnformatted("depth from the camera (-z in C):");
    for (const auto& d : c.depthReadout()) {
      ImGui::Bullet();
      ImGui::TextColored(depthColor(d), "%s", depthText(d).c_str());
    }
  }
  tooltip("distance in front of the camera (-z in C) of the captured part now, and its standard deviation "
          "over the last second: green under 1 % of the distance, yellow under 3 %, red above");
}

void App::qualitySection() {
  const auto& q = c.qualityReport();
  if (q.empty()) {
    ImGui::TextDisabled("record something: its quality report shows here");
    return;
  }
  for (const auto& l : q) {
    const bool warning = l.rfind("WARNING: ", 0) == 0;
    if (warning) ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.6f, 0.2f, 1));
    ImGui::TextWrapped("%s", l.c_str());
    if (warning) ImGui::PopStyleColor();
  }
}

}  // namespace dqm::studio
