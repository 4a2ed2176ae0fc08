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
#include "video_overlay.hpp"
#if DQM_HAVE_VISION
#include <opencv2/imgproc.hpp>

#include "live.hpp"
#include "options.hpp"
#endif
#include "dqm/io/error.hpp"
#include "dqm/render/image.hpp"
#include "dqm/render/renderer.hpp"

namespace fs = std::filesystem;
using namespace dqm;
using namespace dqm::studio;
namespace dqm::studio {
void mechanismSection(Controller& c, double viewAspect);  // mechanism_pane.cpp (issue 18 item 5)
void segmentSection(Controller& c);                       // segment_pane.cpp (issue 12 item 6)
}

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

ImU32 col(render::Rgb c, int a = 255) { return IM_COL32(c.r, c.g, c.b, a); }
ImVec4 col4(render::Rgb c) { return ImVec4(c.r / 255.f, c.g / 255.f, c.b / 255.f, 1.f); }

void tooltip(const char* text) {
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}

/// A 3D pane drawn from a draw callback: the scene and camera are copied at layout time.
struct GlPane {
  render::Scene scene;
  render::OrbitCamera camera;
  ImVec2 pos, size;
  render::Renderer* renderer = nullptr;
  int framebufferHeight = 0;
  float scaleX = 1, scaleY = 1;
  render::RenderStats stats;
};

void drawGlPane(const ImDrawList*, const ImDrawCmd* cmd) {
  auto* p = static_cast<GlPane*>(cmd->UserCallbackData);
  const int x = static_cast<int>(p->pos.x * p->scaleX);
  const int w = static_cast<int>(p->size.x * p->scaleX);
  const int h = static_cast<int>(p->size.y * p->scaleY);
  const int y = p->framebufferHeight - static_cast<int>((p->pos.y + p->size.y) * p->scaleY);
  if (w > 0 && h > 0) p->stats = p->renderer->draw(p->scene, p->camera, x, y, w, h);
}

/// Copies the scene and camera into `pane` and queues its GL drawing in `dl` at (pos, size)
/// (window coordinates; sx, sy: framebuffer pixels per window unit).
void queueGlPane(ImDrawList* dl, GlPane& pane, render::Scene scene, const render::OrbitCamera& camera, ImVec2 pos,
                 ImVec2 size, render::Renderer* renderer, int fbHeight, float sx, float sy) {
  pane.scene = std::move(scene);
  pane.camera = camera;
  pane.pos = pos;
  pane.size = size;
  pane.renderer = renderer;
  pane.framebufferHeight = fbHeight;
  pane.scaleX = sx;
  pane.scaleY = sy;
  dl->AddCallback(drawGlPane, &pane);
  dl->AddCallback(ImDrawCallback_ResetRenderState, nullptr);
}


struct App {
  Controller c;
#if DQM_HAVE_VISION
  LiveSource live;
  CameraRecorder camRec;
  const fs::path camRecTmp = fs::temp_directory_path() / ("dqmotion-studio-" + std::to_string(getpid()) + "-camera.mp4");
  char mediaPath[1024] = "";
  char camVideoPath[1024] = "dqmotion-camera.mp4";
  bool openCamSave = false;
  GLuint videoTexture = 0;
  int videoW = 0, videoH = 0;
  long livePushed = 0;
  std::string lastLiveError;

  /// Opens a camera / video as the source (not while recording: the recording's source stays).
  void openMedia(const std::string& input, bool paused = false) {
    const bool camera = !input.empty() && (std::all_of(input.begin(), input.end(), [](char ch) { return ch >= '0' && ch <= '9'; }) ||
                                           input.rfind("/dev/video", 0) == 0);
    c.setLiveSource(camera ? "camera " + input : fs::path(input).filename().string());
    lastLiveError.clear();
    live.open(input, paused);
  }

  void reconnect() {
    live.reconnect();
    lastLiveError.clear();
    c.setMessage("reconnecting to " + live.status().input);
  }

  /// UI thread: take what the live source produced (never blocks for long), record it.
  void pollLive() {
    const LiveStatus st = live.status();
    if (c.liveSource()) {
      c.cameraFps = st.cameraFps;
      c.trackerFps = st.trackerFps;
      c.liveStatus = st.line();
      c.setLiveFps(st.fps);
    }
    if (st.state == LiveState::kLost && st.error != lastLiveError) {
      lastLiveError = st.error;
      c.setMessage(st.description + " lost: " + st.error + " (Reconnect, or open another source)");
    }
    if (!c.liveSource() && st.state != LiveState::kClosed) {
      live.close();  // a landmark file replaced the live source: stop reading and tracking it
      return;
    }
    std::vector<LiveFrame> got = live.take();
    for (const auto& f : got) {
      ++livePushed;
      if (c.pushFrame(f.landmarks)) {
        if (!camRec.active()) camRec.start(camRecTmp, st.fps);
        camRec.add(f);
      }
    }
    if (camRec.active() && !c.recording()) {
      act([&] {
        const std::size_t n = camRec.stop();
        c.setMessage(c.message() + "; camera recording: " + std::to_string(n) + " frames (Download camera recording)");
      });
    }
    if (!got.empty() && !got.back().bgr.empty()) {
      cv::Mat rgba;
      cv::cvtColor(got.back().bgr, rgba, cv::COLOR_BGR2RGBA);
      if (!videoTexture) glGenTextures(1, &videoTexture);
      glBindTexture(GL_TEXTURE_2D, videoTexture);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, rgba.cols, rgba.rows, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data);
      videoW = rgba.cols;
      videoH = rgba.rows;
    }
  }

  void cameraSaveDialog() {
    if (openCamSave) {
      ImGui::OpenPopup("Save camera recording");
      openCamSave = false;
    }
    if (!ImGui::BeginPopupModal("Save camera recording", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
    ImGui::Text("%zu frames recorded with the landmark overlay", camRec.frames());
    ImGui::SetNextItemWidth(420);
    ImGui::InputText("save as (.mp4)", camVideoPath, sizeof camVideoPath);
    if (ImGui::Button("Save")) {
      act([&] {
        camRec.saveAs(camVideoPath);
        c.setMessage(std::string("wrote ") + camVideoPath);
      });
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
#endif
  ~App() {
#if DQM_HAVE_VISION
    live.close();
    try {
      camRec.stop();
    } catch (const std::exception&) {
      // nothing to report to at exit; the recording was not downloaded
    }
    std::error_code ec;
    fs::remove(camRecTmp, ec);  // the temporary camera recording goes with the session
#endif
  }
  std::vector<CameraDevice> cameras = listCameras();
  int cameraChoice = 0;
  bool recoveryAsked = false;
  GLFWwindow* window = nullptr;
  std::unique_ptr<render::Renderer> renderer;
  std::unique_ptr<render::Framebuffer> exportFbo;  ///< the video export's offscreen framebuffer
  GlPane motionPane, skeletonPane;
  bool byGesture = false;
  char importPath[1024] = "";
  char calibrationPath[1024] = "";
  char exportPath[1024] = "dqmotion-export.csv";
  char sessionPath[1024] = "dqmotion-session.json";
  std::string dialogDir = fs::current_path().string();
  bool openImport = false;
  int plotCoord = 0;
  double lastAdvance = 0;
  std::deque<double> frameTimes;
  double uiFrameMs = 0;

  void calibrationInput(const std::string& path) {
    std::snprintf(calibrationPath, sizeof calibrationPath, "%s", path.c_str());
  }

  /// The depth readout's colour: green while its noise over the last second is under 1 % of the
  /// distance, yellow under 3 %, red above (depth then mostly noise for small motions).
  static ImVec4 depthColour(const DepthReadout& d) {
    if (!d.depth) return ImVec4(0.6f, 0.6f, 0.6f, 1);
    if (!d.noise) return ImVec4(0.85f, 0.85f, 0.85f, 1);
    const double r = *d.noise / std::max(1e-9, *d.depth);
    return r < 0.01 ? ImVec4(0.3f, 1, 0.3f, 1) : r < 0.03 ? ImVec4(1, 0.85f, 0.2f, 1) : ImVec4(1, 0.35f, 0.35f, 1);
  }
  static std::string depthText(const DepthReadout& d) {
    char buf[160];
    if (!d.depth) {
      std::snprintf(buf, sizeof buf, "%s: -- (%s)", capture::name(d.part).c_str(), d.problem.empty() ? "not seen" : d.problem.c_str());
    } else if (d.noise) {
      std::snprintf(buf, sizeof buf, "%s: %.3f m   noise %.1f mm (%.2f %%) over 1 s", capture::name(d.part).c_str(), *d.depth,
                    *d.noise * 1000, 100 * *d.noise / std::max(1e-9, *d.depth));
    } else {
      std::snprintf(buf, sizeof buf, "%s: %.3f m", capture::name(d.part).c_str(), *d.depth);
    }
    return buf;
  }

  /// Frame of spatial capture, field of view or calibration file, the live depth readout.
  void cameraSection() {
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
    ImGui::InputText("calibration", calibrationPath, sizeof calibrationPath);
    tooltip("a calibration file from 'dqmotion calibrate' (.yaml or .json)");
    ImGui::SameLine();
    if (ImGui::SmallButton("Load")) act([&] { c.loadCalibration(calibrationPath); });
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
        ImGui::TextColored(depthColour(d), "%s", depthText(d).c_str());
      }
    }
    tooltip("distance in front of the camera (-z in C) of the captured part now, and its standard deviation "
            "over the last second: green under 1 % of the distance, yellow under 3 %, red above");
  }

  void qualitySection() {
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

  void act(const std::function<void()>& f) {
    try {
      f();
    } catch (const std::exception& e) {
      c.setMessage(std::string("error: ") + e.what());
    }
  }

  /// One picture of the 3D view for the video export: the window's own GL context renders into
  /// an offscreen framebuffer (multisampled, resolved for read-back), then the window's default
  /// framebuffer is bound again for ImGui.
  render::Image renderViewOffscreen(const render::Scene& scene, const render::OrbitCamera& cam, int w, int h) {
    glfwMakeContextCurrent(window);
    if (!exportFbo || exportFbo->width() != w || exportFbo->height() != h)
      exportFbo = std::make_unique<render::Framebuffer>(w, h);
    exportFbo->bind();
    renderer->draw(scene, cam, 0, 0, w, h);
    render::Image img = exportFbo->read();  // leaves framebuffer 0 bound
    int fbw = 0, fbh = 0;
    glfwGetFramebufferSize(window, &fbw, &fbh);
    glViewport(0, 0, fbw, fbh);
    return img;
  }

  // ---- panes -------------------------------------------------------------------------------
  void videoPane(ImVec2 pos, ImVec2 size) {
    ImGui::SetNextWindowPos(pos);
    ImGui::SetNextWindowSize(size);
    ImGui::Begin("Video", nullptr, ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse);
    const VideoOverlay o = c.videoOverlay();
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const float s = std::min(avail.x / static_cast<float>(o.width), avail.y / static_cast<float>(o.height));
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    const ImVec2 p1(p0.x + s * static_cast<float>(o.width), p0.y + s * static_cast<float>(o.height));
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddRectFilled(p0, p1, IM_COL32(20, 20, 20, 255));
#if DQM_HAVE_VISION
    if (videoTexture && videoW > 0 && c.liveSource())
      dl->AddImage(reinterpret_cast<ImTextureID>(static_cast<std::uintptr_t>(videoTexture)), p0, p1);
#endif
    auto P = [&](const std::array<double, 2>& q) {
      return ImVec2(p0.x + s * static_cast<float>(q[0]), p0.y + s * static_cast<float>(q[1]));
    };
    for (const auto& seg : videoPoseSegments(o))  // the body skeleton's lines under its dots
      dl->AddLine(P(seg[0]), P(seg[1]), IM_COL32(230, 230, 230, 200), 2);
    for (const auto& q : o.pose) dl->AddCircleFilled(P(q), 3, IM_COL32(255, 255, 255, 220));
    for (const auto* hand : {&o.leftHand, &o.rightHand}) {
      const int chains[5][5] = {{0, 1, 2, 3, 4}, {0, 5, 6, 7, 8}, {9, 10, 11, 12, -1}, {13, 14, 15, 16, -1}, {0, 17, 18, 19, 20}};
      if (hand->size() != 21) continue;
      for (const auto& ch : chains)
        for (int k = 0; k + 1 < 5 && ch[k + 1] >= 0; ++k)
          dl->AddLine(P((*hand)[static_cast<std::size_t>(ch[k])]), P((*hand)[static_cast<std::size_t>(ch[k + 1])]),
                      IM_COL32(0, 200, 255, 255), 2);
      for (const auto& q : *hand) dl->AddCircleFilled(P(q), 2.5f, IM_COL32(255, 80, 80, 255));
    }
    if (o.showCircle) {
      const ImU32 cc = o.circleArmed ? IM_COL32(255, 0, 0, 255) : IM_COL32(0, 255, 0, 255);
      dl->AddCircle(P({o.cx, o.cy}), s * static_cast<float>(o.r), cc, 48, 3);
      if (const auto cd = countdownDigit(o)) {
        // The digit large and centred in the circle (seed: drawn on the overlay canvas in it).
        const float fontSize = s * static_cast<float>(cd->height);
        const ImVec2 ts = ImGui::GetFont()->CalcTextSizeA(fontSize, FLT_MAX, 0, cd->text.c_str());
        const ImVec2 at = P({cd->cx, cd->cy});
        dl->AddText(ImGui::GetFont(), fontSize, ImVec2(at.x - ts.x / 2, at.y - ts.y / 2), IM_COL32(255, 255, 0, 255),
                    cd->text.c_str());
      }
    }
    if (o.recording) dl->AddCircleFilled(ImVec2(p1.x - 16, p0.y + 16), 8, IM_COL32(255, 0, 0, 255));
    {  // the live depth readout over the picture (bottom left), on a dark band for legibility
      float y = p1.y - 6;
      const auto& ds = c.depthReadout();
      for (auto it = ds.rbegin(); it != ds.rend(); ++it) {
        const std::string text = "depth " + depthText(*it);
        const ImVec2 sz = ImGui::CalcTextSize(text.c_str());
        y -= sz.y + 4;
        dl->AddRectFilled(ImVec2(p0.x + 4, y - 2), ImVec2(p0.x + 12 + sz.x, y + sz.y + 2), IM_COL32(0, 0, 0, 170));
        dl->AddText(ImVec2(p0.x + 8, y), ImGui::ColorConvertFloat4ToU32(depthColour(*it)), text.c_str());
      }
    }
    bool picture = false;
#if DQM_HAVE_VISION
    picture = videoTexture && videoW > 0 && c.liveSource();
#endif
    if (o.pose.empty() && o.rightHand.empty() && !picture)
      dl->AddText(ImVec2(p0.x + 10, p0.y + 10), IM_COL32(160, 160, 160, 255),
                  "no landmarks: load a landmark file (Source) or import a file");
    ImGui::End();
  }

  void skeletonPaneUi(ImVec2 pos, ImVec2 size, int fbHeight, float sx, float sy) {
    ImGui::SetNextWindowPos(pos);
    ImGui::SetNextWindowSize(size);
    ImGui::Begin("Skeleton", nullptr, ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse);
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    ImDrawList* dl = ImGui::GetWindowDrawList();
    if (c.view.selectionUi) {
      const float side = std::min(avail.x, avail.y);
      const ImVec2 o(p0.x + (avail.x - side) / 2, p0.y);
      ImGui::InvisibleButton("figure", ImVec2(avail.x, avail.y));
      if (ImGui::IsItemClicked()) {
        const ImVec2 m = ImGui::GetMousePos();
        c.clickFigure((m.x - o.x) / side, (m.y - o.y) / side);
      }
      dl->AddRectFilled(p0, ImVec2(p0.x + avail.x, p0.y + avail.y), IM_COL32(0, 0, 0, 255));
      for (const auto& item : c.selectionFigure()) {
        const ImVec2 a(o.x + side * static_cast<float>(item.u0), o.y + side * static_cast<float>(item.v0));
        const ImVec2 b(o.x + side * static_cast<float>(item.u1), o.y + side * static_cast<float>(item.v1));
        const ImU32 cc = item.selected ? col(item.color) : IM_COL32(110, 110, 110, 255);
        if (item.part.kind == capture::PartKind::kLimb) dl->AddLine(a, b, cc, item.selected ? 7.f : 4.f);
      }
      for (const auto& item : c.selectionFigure()) {
        if (item.part.kind != capture::PartKind::kJoint) continue;
        const ImVec2 a(o.x + side * static_cast<float>(item.u0), o.y + side * static_cast<float>(item.v0));
        dl->AddCircleFilled(a, item.selected ? 9.f : 6.f, item.selected ? col(item.color) : IM_COL32(200, 200, 200, 255));
      }
      const char* hint = c.captureType() == CaptureType::kJoint  ? "click joints to select them"
                         : c.captureType() == CaptureType::kLimb ? "click limbs to select them"
                                                                : "choose Limb or Joint Motion Capture to select parts";
      dl->AddText(ImVec2(p0.x + 6, p0.y + avail.y - 20), IM_COL32(180, 180, 180, 255), hint);
    } else {
      queueGlPane(dl, skeletonPane, c.skeletonScene(), c.skeletonCamera(avail.x / std::max(avail.y, 1.f)), p0, avail,
                  renderer.get(), fbHeight, sx, sy);
      ImGui::Dummy(avail);
    }
    char fps[64];
    std::snprintf(fps, sizeof fps, "%.1f fps", c.trackerFps > 0 ? c.trackerFps : c.sourceFps());
    dl->AddText(ImVec2(p0.x + 6, p0.y + 4), IM_COL32(255, 255, 0, 255), fps);
    ImGui::End();
  }

  void motionPaneUi(ImVec2 pos, ImVec2 size, int fbHeight, float sx, float sy) {
    ImGui::SetNextWindowPos(pos);
    ImGui::SetNextWindowSize(size);
    ImGui::Begin("3D motion view", nullptr, ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse);
    ImVec2 avail = ImGui::GetContentRegionAvail();
    avail.y -= ImGui::GetFrameHeightWithSpacing() * 1.1f;  // the row under the view
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("view3d", avail, ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
    const ImGuiIO& io = ImGui::GetIO();
    if (ImGui::IsItemActive()) {
      if (ImGui::IsMouseDragging(ImGuiMouseButton_Left, 0))
        c.camera.orbit(io.MouseDelta.x, io.MouseDelta.y, avail.y);
      if (ImGui::IsMouseDragging(ImGuiMouseButton_Right, 0))
        c.camera.pan(io.MouseDelta.x, io.MouseDelta.y, avail.y);
    }
    if (ImGui::IsItemHovered() && io.MouseWheel != 0) c.camera.zoom(std::pow(1.1, io.MouseWheel));
    ImDrawList* dl = ImGui::GetWindowDrawList();
    queueGlPane(dl, motionPane, c.motionScene(), c.camera, p0, avail, renderer.get(), fbHeight, sx, sy);
    // Legend of the motions shown.
    float ly = p0.y + 6;
    for (const auto& m : c.motions()) {
      const std::string text = m.error.empty() ? m.label : m.label + ": " + m.error;
      dl->AddText(ImVec2(p0.x + 8, ly), m.error.empty() ? col(motionColor(m.type)) : IM_COL32(255, 80, 80, 255), text.c_str());
      ly += 16;
    }
    // The row under the view (docs/seed_app.md "Screen"): Select Position slider, Select, Delete,
    // Select Positions.
    int sel = std::max(0, c.selectedPose());
    const int n = static_cast<int>(c.poseCount());
    ImGui::SetNextItemWidth(avail.x * 0.42f);
    ImGui::BeginDisabled(n == 0);
    if (ImGui::SliderInt("Select Position", &sel, 0, std::max(0, n - 1))) c.setSelectedPose(sel);
    tooltip("choose a captured pose; it is highlighted in yellow");
    ImGui::SameLine();
    if (ImGui::Button("Select")) act([&] { c.selectPose(); });
    tooltip("add the chosen pose to the key positions (K)");
    ImGui::SameLine();
    if (ImGui::Button("Delete")) act([&] { c.deletePose(); });
    tooltip("remove the chosen pose from the continuous capture (Delete)");
    ImGui::SameLine();
    if (ImGui::Button("Select Positions")) act([&] { c.selectPositions(); });
    tooltip("take every density-th captured pose as key positions");
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::BeginDisabled(!c.canUndo());
    if (ImGui::Button("Undo")) act([&] { c.undo(); });
    tooltip("undo the last edit (Ctrl+Z)");
    ImGui::EndDisabled();
    ImGui::End();
  }

  void plotsPane(ImVec2 pos, ImVec2 size) {
    ImGui::SetNextWindowPos(pos);
    ImGui::SetNextWindowSize(size);
    ImGui::Begin("Plots", nullptr, ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse);
    const char* names[4] = {"x", "y", "z", "angle"};
    for (int k = 0; k < 4; ++k) {
      if (k) ImGui::SameLine();
      ImGui::RadioButton(names[k], &plotCoord, k);
    }
    ImGui::SameLine();
    const std::string unit = plotCoord == 3 ? "deg" : c.units();
    ImGui::TextDisabled("%s in %s, captured (dashed) vs designed, active track", names[plotCoord],
                        plotCoord == 3 ? "deg" : c.units() == "m" ? "m (frame C)" : "px (frame W)");
    const auto lines = c.plotLines();
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const ImVec2 a0(p0.x + 72, p0.y + 4), a1(p0.x + avail.x - 8, p0.y + avail.y - 20);
    dl->AddRectFilled(p0, ImVec2(p0.x + avail.x, p0.y + avail.y), IM_COL32(255, 255, 255, 255));
    dl->AddRect(a0, a1, IM_COL32(0, 0, 0, 255));
    double tmin = 1e300, tmax = -1e300, vmin = 1e300, vmax = -1e300;
    const auto k = static_cast<std::size_t>(plotCoord);
    for (const auto& l : lines)
      for (std::size_t i = 0; i < l.t.size(); ++i) {
        tmin = std::min(tmin, l.t[i]);
        tmax = std::max(tmax, l.t[i]);
        vmin = std::min(vmin, l.v[k][i]);
        vmax = std::max(vmax, l.v[k][i]);
      }
    if (lines.empty()) {
      dl->AddText(ImVec2(a0.x + 10, a0.y + 10), IM_COL32(90, 90, 90, 255), "nothing captured yet");
    } else {
      if (tmax <= tmin) tmax = tmin + 1;
      if (vmax - vmin < 1e-9) { vmin -= 1; vmax += 1; }
      auto X = [&](double t) { return a0.x + static_cast<float>((t - tmin) / (tmax - tmin)) * (a1.x - a0.x); };
      auto Y = [&](double v) { return a1.y - static_cast<float>((v - vmin) / (vmax - vmin)) * (a1.y - a0.y); };
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.4g %s", vmax, unit.c_str());
      dl->AddText(ImVec2(p0.x + 2, a0.y), IM_COL32(0, 0, 0, 255), buf);
      std::snprintf(buf, sizeof buf, "%.4g %s", vmin, unit.c_str());
      dl->AddText(ImVec2(p0.x + 2, a1.y - 14), IM_COL32(0, 0, 0, 255), buf);
      // seconds, or (an imported table without times) the key positions' row numbers
      const bool seconds = c.plotInSeconds();
      std::snprintf(buf, sizeof buf, seconds ? "t %.2f s" : "row %.0f", tmin);
      dl->AddText(ImVec2(a0.x, a1.y + 2), IM_COL32(0, 0, 0, 255), buf);
      std::snprintf(buf, sizeof buf, seconds ? "%.2f s" : "row %.0f", tmax);
      dl->AddText(ImVec2(a1.x - 50, a1.y + 2), IM_COL32(0, 0, 0, 255), buf);
      float ly = a0.y + 4;
      for (const auto& l : lines) {
        const ImU32 cc = col(l.color == render::colors::kWhite ? render::Rgb{90, 90, 90} : l.color);
        for (std::size_t i = 0; i + 1 < l.t.size(); ++i) {
          if (l.dashed && (i / 4) % 2 == 1 && l.t.size() > 40) continue;
          dl->AddLine(ImVec2(X(l.t[i]), Y(l.v[k][i])), ImVec2(X(l.t[i + 1]), Y(l.v[k][i + 1])), cc, 2);
        }
        if (l.t.size() < 40)
          for (std::size_t i = 0; i < l.t.size(); ++i) dl->AddCircleFilled(ImVec2(X(l.t[i]), Y(l.v[k][i])), 3, cc);
        dl->AddText(ImVec2(a1.x - 200, ly), cc, l.label.c_str());
        ly += 15;
      }
    }
    ImGui::End();
  }

  /// Play / pause / step / loop of whichever source is playing: the live one when open.
  bool liveOpen() const {
#if DQM_HAVE_VISION
    return c.liveSource() && live.active();
#else
    return false;
#endif
  }
  void togglePlay() {
#if DQM_HAVE_VISION
    if (liveOpen()) {
      live.setPaused(live.status().state != LiveState::kPaused);
      return;
    }
#endif
    c.setPlaying(!c.playing());
  }
  void stepOne() {
#if DQM_HAVE_VISION
    if (liveOpen()) {
      live.step();
      return;
    }
#endif
    c.setPlaying(false);
    act([&] { c.advance(1); });
  }
  void toggleLoop() {
#if DQM_HAVE_VISION
    if (liveOpen()) {
      live.setLoop(!live.status().loop);
      return;
    }
#endif
    c.setLoop(!c.loop());
  }

  void sourceSection() {
    // Playback of the current source (landmark file, or the live camera / video).
    const bool liveNow = liveOpen();
    bool paused = !c.playing(), looping = c.loop();
#if DQM_HAVE_VISION
    const LiveStatus st = live.status();
    if (liveNow) {
      paused = st.state == LiveState::kPaused;
      looping = st.loop;
    }
#endif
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
#if DQM_HAVE_VISION
    else ImGui::TextUnformatted(st.line().c_str());
    // Cameras of this machine.
    if (cameras.empty()) {
      ImGui::TextColored(ImVec4(1, 0.6f, 0.2f, 1), "%s", kNoCamera);
      tooltip("no /dev/video* device: plug in a webcam and press Rescan");
    } else {
      std::vector<std::string> labels;
      for (const auto& cam : cameras) labels.push_back(cam.label());
      cameraChoice = std::clamp(cameraChoice, 0, static_cast<int>(cameras.size()) - 1);
      ImGui::SetNextItemWidth(260);
      if (ImGui::BeginCombo("camera", labels[static_cast<std::size_t>(cameraChoice)].c_str())) {
        for (int i = 0; i < static_cast<int>(labels.size()); ++i)
          if (ImGui::Selectable(labels[static_cast<std::size_t>(i)].c_str(), i == cameraChoice)) cameraChoice = i;
        ImGui::EndCombo();
      }
      ImGui::SameLine();
      if (ImGui::Button("Open camera"))
        act([&] { openMedia(std::to_string(cameras[static_cast<std::size_t>(cameraChoice)].number)); });
      tooltip("track this camera off the UI thread");
    }
    ImGui::SameLine();
    if (ImGui::SmallButton("Rescan")) cameras = listCameras();
    tooltip("look for cameras again");
    ImGui::SetNextItemWidth(260);
    ImGui::InputText("video file", mediaPath, sizeof mediaPath);
    tooltip("a video file (or image / image folder), or a camera number / /dev/videoN");
    ImGui::SameLine();
    if (ImGui::Button("Open video")) act([&] { openMedia(mediaPath); });
    if (live.active()) {
      if (st.state == LiveState::kLost) {
        ImGui::TextColored(ImVec4(1, 0.3f, 0.3f, 1), "%s lost: %s", st.description.c_str(), st.error.c_str());
        ImGui::SameLine();
      }
      if (ImGui::Button("Reconnect")) act([&] { reconnect(); });
      tooltip("open the camera / video again (the clock continues)");
      ImGui::SameLine();
      if (ImGui::Button("Close source")) live.close();
    }
    ImGui::BeginDisabled(camRec.active() || camRec.frames() == 0);
    if (ImGui::Button("Download camera recording (MP4)")) openCamSave = true;
    ImGui::EndDisabled();
    tooltip(camRec.frames() ? "save the frames of the last recording, with the landmarks drawn, as MP4"
                            : "record from a camera or video first");
#endif
  }

  void controlBox(ImVec2 pos, ImVec2 size) {
    ImGui::SetNextWindowPos(pos);
    ImGui::SetNextWindowSize(size);
    ImGui::Begin("Control box", nullptr, ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse);
    if (ImGui::CollapsingHeader("Type of Capture", ImGuiTreeNodeFlags_DefaultOpen)) {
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
      int ui = c.view.selectionUi ? 0 : 1;
      const char* uis[] = {"Selection UI", "Pose Skeleton"};
      ImGui::SetNextItemWidth(160);
      if (ImGui::Combo("skeleton pane", &ui, uis, 2)) c.view.selectionUi = ui == 0;
      ImGui::Checkbox("start by gesture", &byGesture);
      tooltip("hold the index fingertip in the green circle: 5 s countdown, then recording");
      ImGui::SameLine();
      if (!c.recording()) {
        ImGui::BeginDisabled(!c.canStartRecording());
        if (ImGui::Button("Start Recording")) act([&] { c.startRecording(byGesture); c.setPlaying(true); });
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
    if (ImGui::CollapsingHeader("Camera and depth", ImGuiTreeNodeFlags_DefaultOpen)) cameraSection();
    if (ImGui::CollapsingHeader("Quality of the last recording", ImGuiTreeNodeFlags_DefaultOpen)) qualitySection();
    if (ImGui::CollapsingHeader("Segments (one person each)", ImGuiTreeNodeFlags_DefaultOpen))
      segmentSection(c);
    if (ImGui::CollapsingHeader("Source", ImGuiTreeNodeFlags_DefaultOpen)) sourceSection();
    if (ImGui::CollapsingHeader("Motion Properties", ImGuiTreeNodeFlags_DefaultOpen)) {
      ImGui::Checkbox("Continuous Motion", &c.view.continuous);
      ImGui::SameLine(200);
      ImGui::Checkbox("Key Positions", &c.view.keyPositions);
      ImGui::Checkbox("Trajectory", &c.view.trajectory);
      ImGui::SameLine(200);
      ImGui::Checkbox("Coordinate Frames", &c.view.frames);
      ImGui::Checkbox("Object", &c.view.object);
      ImGui::SameLine(200);
      ImGui::Checkbox("White Background", &c.view.white);
    }
    if (ImGui::CollapsingHeader("Type of Motion", ImGuiTreeNodeFlags_DefaultOpen)) {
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
      ImGui::SliderInt("Object Size", &c.view.objectSize, 1, 100, "%d %%");
      ImGui::SetNextItemWidth(200);
      if (ImGui::InputInt("Samples", &c.samplesPerMotion, 10, 100))
        c.samplesPerMotion = std::clamp(c.samplesPerMotion, Controller::kMinSamples, Controller::kMaxSamples);
      tooltip("samples per designed motion (the `samples N` script action)");
    }
    if (ImGui::CollapsingHeader("Mechanism", ImGuiTreeNodeFlags_DefaultOpen)) mechanismSection(c, motionAspect());
    if (ImGui::CollapsingHeader("General Settings", ImGuiTreeNodeFlags_DefaultOpen)) {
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
      ImGui::InputText("export to", exportPath, sizeof exportPath);
      tooltip(".csv (pose CSV), .json (session), .txt (seed app), .trc (OpenSim), .glb (glTF); Export Body:\n"
              ".bvh, .trc (33 landmarks), .mot/.sto (joint angles)");
      if (ImGui::Button("Export Key Positions")) act([&] { c.setMessage(Controller::wroteFiles(c.exportKeyPositions(exportPath)) + c.exportNote()); });
      ImGui::SameLine();
      if (ImGui::Button("Export Captured Motion")) act([&] { c.setMessage(Controller::wroteFiles(c.exportCaptured(exportPath)) + c.exportNote()); });
      ImGui::SameLine();
      if (ImGui::Button("Export Scene (glTF)")) act([&] {
        fs::path p = exportPath;
        p.replace_extension(".glb");
        c.setMessage(Controller::wroteFiles(c.exportScene(p)) + c.exportNote());
      });
      tooltip("the capture, its key positions and every designed motion as one .glb (Blender, three.js)");
      ImGui::SameLine();
      if (ImGui::Button("Export Body")) act([&] { c.exportBody(exportPath); });  // sets the message
      tooltip(".bvh skeleton, .trc the 33 landmarks or .mot/.sto joint angles (the extension chooses) from the\n"
              "last recording's landmark frames, else the landmark source's, as `dqmotion export` writes them");
      for (int i = 0; i < kMotionTypes; ++i) {
        const auto t = static_cast<MotionType>(i);
        if (!c.motionChoice(t).enabled) continue;
        if (i) ImGui::SameLine();
        const std::string label = std::string("Export ") + toString(t);
        if (ImGui::Button(label.c_str())) act([&] { c.setMessage(Controller::wroteFiles(c.exportMotion(t, exportPath)) + c.exportNote()); });
      }
      if (ImGui::Button("Download Video")) act([&] {
        fs::path p = exportPath;
        p.replace_extension(".mp4");
        c.exportViewVideo(p);
        c.setMessage("wrote " + p.string());
      });
      tooltip("the 3D view as MP4");
      ImGui::SameLine();
      if (ImGui::Button("Choose File")) openImport = true;
      tooltip("import a file (file dialog)");
      ImGui::SetNextItemWidth(260);
      ImGui::InputText("session", sessionPath, sizeof sessionPath);
      if (ImGui::Button("Save Session")) act([&] { c.saveSession(sessionPath); c.setMessage(std::string("saved ") + sessionPath); });
      ImGui::SameLine();
      if (ImGui::Button("Open Session")) act([&] { c.openSession(sessionPath); });
    }
    ImGui::End();
  }

  /// At start (and whenever asked): an unfinished recording in the journal -> Recover / Discard.
  void recoveryDialog() {
    const auto& pending = c.pendingRecovery();
    if (pending && !recoveryAsked) {
      ImGui::OpenPopup("Recover the unfinished recording?");
      recoveryAsked = true;
    }
    ImGui::SetNextWindowSize(ImVec2(620, 0), ImGuiCond_Appearing);
    if (!ImGui::BeginPopupModal("Recover the unfinished recording?")) return;
    if (!pending) {
      ImGui::CloseCurrentPopup();
      ImGui::EndPopup();
      return;
    }
    ImGui::TextWrapped("The last recording was not finished (the studio crashed, was killed, or quit while recording)."
                       " Its journal is %s.", pending->path.string().c_str());
    ImGui::Spacing();
    ImGui::TextWrapped("%s", pending->describe().c_str());
    ImGui::Spacing();
    ImGui::BeginDisabled(!pending->readable);
    if (ImGui::Button("Recover")) {
      act([&] { c.recover(); });
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndDisabled();
    tooltip("rebuild the capture from the journal (at most the last second is lost)");
    ImGui::SameLine();
    if (ImGui::Button("Discard")) {
      act([&] { c.discardRecovery(); });
      ImGui::CloseCurrentPopup();
    }
    tooltip("delete the journal");
    ImGui::SameLine();
    if (ImGui::Button("Later")) ImGui::CloseCurrentPopup();
    tooltip("decide later (Type of Capture shows it; no new recording until then)");
    ImGui::EndPopup();
  }

  void importDialog() {
    if (openImport) {
      ImGui::OpenPopup("Choose File");
      openImport = false;
    }
    ImGui::SetNextWindowSize(ImVec2(560, 420), ImGuiCond_Appearing);
    if (!ImGui::BeginPopupModal("Choose File")) return;
    ImGui::TextUnformatted(dialogDir.c_str());
    ImGui::BeginChild("files", ImVec2(0, -ImGui::GetFrameHeightWithSpacing() * 2));
    if (ImGui::Selectable("..")) dialogDir = fs::path(dialogDir).parent_path().string();
    std::error_code ec;
    std::vector<fs::directory_entry> entries;
    for (const auto& e : fs::directory_iterator(dialogDir, ec)) entries.push_back(e);
    std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.path() < b.path(); });
    for (const auto& e : entries) {
      const std::string name = e.path().filename().string() + (e.is_directory() ? "/" : "");
      if (ImGui::Selectable(name.c_str())) {
        if (e.is_directory()) dialogDir = e.path().string();
        else std::snprintf(importPath, sizeof importPath, "%s", e.path().string().c_str());
      }
    }
    ImGui::EndChild();
    ImGui::InputText("file", importPath, sizeof importPath);
    if (ImGui::Button("Import")) {
      act([&] { c.importFile(importPath); });
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }

  double motionAspect() const { return motionPane.size.y > 0 ? motionPane.size.x / motionPane.size.y : 4.0 / 3.0; }

  void shortcuts() {
    const ImGuiIO& io = ImGui::GetIO();
    if (io.WantTextInput) return;
    if (ImGui::IsKeyPressed(GLFW_KEY_R, false))
      act([&] {
        if (c.recording()) c.stopRecording();
        else { c.startRecording(byGesture); c.setPlaying(true); }
      });
    if (ImGui::IsKeyPressed(GLFW_KEY_K, false)) act([&] { c.selectPose(); });
    if (ImGui::IsKeyPressed(GLFW_KEY_DELETE, false)) act([&] { c.deletePose(); });
    if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_Z, false)) act([&] { c.undo(); });
    if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_E, false)) act([&] { c.setMessage(Controller::wroteFiles(c.exportCaptured(exportPath)) + c.exportNote()); });
    if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_S, false)) act([&] { c.saveSession(sessionPath); c.setMessage(std::string("saved ") + sessionPath); });
    if (ImGui::IsKeyPressed(GLFW_KEY_SPACE, false)) togglePlay();
    if (ImGui::IsKeyPressed(GLFW_KEY_RIGHT, true)) stepOne();
    if (ImGui::IsKeyPressed(GLFW_KEY_L, false)) toggleLoop();
    if (ImGui::IsKeyPressed(GLFW_KEY_HOME, false)) c.resetView(render::View::kFront, motionAspect());
  }

  /// Lay out and draw one frame.
  void frame() {
    int fbw = 0, fbh = 0, ww = 0, wh = 0;
    glfwGetFramebufferSize(window, &fbw, &fbh);
    glfwGetWindowSize(window, &ww, &wh);
    const float sx = ww > 0 ? static_cast<float>(fbw) / static_cast<float>(ww) : 1.f;
    const float sy = wh > 0 ? static_cast<float>(fbh) / static_cast<float>(wh) : 1.f;
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    const float W = static_cast<float>(ww), H = static_cast<float>(wh);
    const float status = 26, top = std::floor((H - status) * 0.45f), bottom = H - status - top;
    const float third = std::floor(W / 3);
    videoPane(ImVec2(0, 0), ImVec2(third, top));
    skeletonPaneUi(ImVec2(third, 0), ImVec2(third, top), fbh, sx, sy);
    plotsPane(ImVec2(2 * third, 0), ImVec2(W - 2 * third, top));
    motionPaneUi(ImVec2(0, top), ImVec2(2 * third, bottom), fbh, sx, sy);
    controlBox(ImVec2(2 * third, top), ImVec2(W - 2 * third, bottom));
    ImGui::SetNextWindowPos(ImVec2(0, H - status));
    ImGui::SetNextWindowSize(ImVec2(W, status));
    ImGui::Begin("status", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove);
    ImGui::Text("%s | UI %.1f ms", c.statusLine().c_str(), uiFrameMs);
    ImGui::End();
    importDialog();
    recoveryDialog();
#if DQM_HAVE_VISION
    cameraSaveDialog();
#endif
    shortcuts();
    ImGui::Render();
    glViewport(0, 0, fbw, fbh);
    glClearColor(0.1f, 0.1f, 0.1f, 1.f);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  }

  render::Image screenshot() const {
    int fbw = 0, fbh = 0;
    glfwGetFramebufferSize(window, &fbw, &fbh);
    render::Image img;
    img.width = fbw;
    img.height = fbh;
    img.rgba.resize(static_cast<std::size_t>(fbw) * static_cast<std::size_t>(fbh) * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_BACK);
    glReadPixels(0, 0, fbw, fbh, GL_RGBA, GL_UNSIGNED_BYTE, img.rgba.data());
    const std::size_t row = static_cast<std::size_t>(fbw) * 4;
    for (int y = 0; y < fbh / 2; ++y)
      std::swap_ranges(img.rgba.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(y)),
                       img.rgba.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(y + 1)),
                       img.rgba.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(fbh - 1 - y)));
    for (std::size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;
    return img;
  }
};

}  // namespace

int main(int argc, char** argv) {
  int optionsExit = 0;
  const auto parsed = dqm::studio::parseStudioOptions(argc, argv, Controller::defaultJournalPath().string(),
                                                      std::string(kHelp) + Controller::scriptHelp(), optionsExit);
  if (!parsed) return optionsExit;
  std::string script = parsed->script, screenshotPath = parsed->screenshot, landmarks = parsed->landmarks,
              importFile = parsed->importFile, journal = parsed->journal;
  const std::string frameOpt = parsed->frame, calibration = parsed->calibration;
  const std::optional<double> fov = parsed->fov;
  const bool trace = parsed->trace;
  const int width = parsed->width, height = parsed->height;
  std::vector<std::string> actions;
  if (!script.empty()) {
    std::ifstream in(script);
    if (!in) {
      std::cerr << "dqmotion-studio: cannot read the script " << script << "\n";
      return 2;
    }
    for (std::string line; std::getline(in, line);) actions.push_back(line);
  }
  const bool scripted = !script.empty() || !screenshotPath.empty();

  if (!glfwInit()) {
    const char* why = nullptr;
    glfwGetError(&why);
    std::cerr << "dqmotion-studio: no display (" << (why ? why : "glfwInit failed")
              << "); for pictures without a display use 'dqmotion render'\n";
    return 3;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_SAMPLES, 4);
  App app;
  app.window = glfwCreateWindow(width, height, "dqmotion-studio", nullptr, nullptr);
  if (!app.window) {
    const char* why = nullptr;
    glfwGetError(&why);
    std::cerr << "dqmotion-studio: cannot open an OpenGL 3.3 window: " << (why ? why : "?") << "\n";
    glfwTerminate();
    return 3;
  }
  glfwMakeContextCurrent(app.window);
  glfwSwapInterval(scripted ? 0 : 1);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(app.window, true);
  ImGui_ImplOpenGL3_Init("#version 330");
  int rc = 0;
  try {
    app.renderer = std::make_unique<render::Renderer>();
    app.c.renderView = [&app](const render::Scene& scene, const render::OrbitCamera& cam, int w, int h) {
      return app.renderViewOffscreen(scene, cam, w, h);
    };
    app.c.setJournalPath(journal);
    if (!frameOpt.empty()) app.c.setFrameSetting(*parseFrameSetting(frameOpt));
    if (fov) app.c.setFov(*fov);
    if (!landmarks.empty()) app.c.loadLandmarks(landmarks);
    if (!importFile.empty()) app.c.importFile(importFile);
    if (!calibration.empty()) {  // after the source: checked against its image size
      app.calibrationInput(calibration);
      // A bad calibration file is the status line's error; the studio stays usable.
      app.act([&] { app.c.loadCalibration(calibration); });
    }
  } catch (const std::exception& e) {
    std::cerr << "dqmotion-studio: " << e.what() << "\n";
    rc = 2;
  }
  std::size_t next = 0;
  int uiFramesLeft = 0;
  bool quit = rc != 0, shotTaken = false;
  if (trace) {
    std::printf("pid %d\n", static_cast<int>(getpid()));
    std::fflush(stdout);
    app.c.frameRecorded = [](const capture::LandmarkFrame& f) {
      std::printf("recorded frame %lld t %.6f\n", static_cast<long long>(f.frame), f.t);
      std::fflush(stdout);
    };
  }
  // Waits of the script (the UI keeps running): until a time, a live frame count, a source's end.
  double waitUntil = -1, waitDeadline = -1;
  long waitFrames = -1;
  bool waitEnd = false;
  const auto t0 = std::chrono::steady_clock::now();
  auto now = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  auto seconds = [](const std::string& v) {
    std::size_t used = 0;
    double x = -1;
    try {
      x = std::stod(v, &used);
    } catch (const std::exception&) {
    }
    if (used != v.size() || !(x >= 0) || x > 3600) throw std::invalid_argument("wait: seconds 0 ... 3600, got '" + v + "'");
    return x;
  };
  app.c.shellAction = [&](const std::string& name, const std::string& arg) {
    if (name == "wait") {
      waitUntil = now() + seconds(arg);
      app.lastAdvance = now();
      return true;
    }
    if (name == "print-status") {
      std::printf("status: %s\n", app.c.statusLine().c_str());
      std::fflush(stdout);
      return true;
    }
    if (name == "print-quality") {
      if (app.c.qualityReport().empty()) std::printf("quality: no recording yet\n");
      for (const auto& l : app.c.qualityReport()) std::printf("quality: %s\n", l.c_str());
      std::fflush(stdout);
      return true;
    }
    if (name == "print-segments") {
      if (app.c.segments().empty()) std::printf("segments: no recording yet\n");
      for (const auto& l : app.c.segmentLines()) std::printf("segments: %s\n", l.c_str());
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
      uiFramesLeft = std::max(0, std::stoi(arg));
      return true;
    }
    if (name == "screenshot") {
      app.frame();  // draw the current state, then read it back
      render::writePng(app.screenshot(), arg);
      shotTaken = true;
      return true;
    }
#if DQM_HAVE_VISION
    if (name == "open-media" || name == "open-media-paused" || name == "open-camera") {
      if (arg.empty()) throw std::invalid_argument(name + " needs an input");
      app.openMedia(arg, name == "open-media-paused");  // paused: no frame until 'step' or 'play'
      return true;
    }
    if (name == "close-media") {
      app.live.close();
      return true;
    }
    if (name == "reconnect") {
      app.reconnect();
      return true;
    }
    if (name == "wait-frames") {
      const long n = std::stol(arg.empty() ? "1" : arg);
      waitFrames = app.livePushed + std::max(0L, n);
      waitDeadline = now() + 120;
      return true;
    }
    if (name == "wait-end") {
      waitEnd = true;
      waitDeadline = now() + 300;
      return true;
    }
    if (name == "export-camera-video") {
      if (arg.empty()) throw std::invalid_argument("export-camera-video needs OUT.mp4");
      app.camRec.saveAs(arg);
      app.c.setMessage("wrote " + arg);
      return true;
    }
    if (app.liveOpen() && (name == "play" || name == "pause" || name == "step" || name == "loop")) {
      if (name == "play") app.live.setPaused(!(arg.empty() || arg == "on" || arg == "1"));
      else if (name == "pause") app.live.setPaused(true);
      else if (name == "step") {
        const long n = arg.empty() ? 1 : std::stol(arg);
        for (long k = 0; k < n; ++k) app.live.step();
        waitFrames = app.livePushed + std::max(0L, n);  // the script goes on once they arrived
        waitDeadline = now() + 60;
      } else {
        if (arg != "on" && arg != "off") throw std::invalid_argument("loop on|off");
        app.live.setLoop(arg == "on");
      }
      return true;
    }
#endif
    if (name == "quit") {
      quit = true;
      return true;
    }
    return false;
  };
  int frameCount = 0;
  // Real-time playback of the landmark source (interactive, and the script's 'wait').
  auto playRealtime = [&](double start) {
    if (app.c.playing() && app.c.sourceFrames()) {
      const double fps = app.c.sourceFps() > 0 ? app.c.sourceFps() : 30;
      const auto due = static_cast<std::size_t>((start - app.lastAdvance) * fps);
      if (due > 0) {
        app.act([&] { app.c.advance(std::min<std::size_t>(due, 5)); });
        app.lastAdvance += static_cast<double>(due) / fps;
        if (start - app.lastAdvance > 0.5) app.lastAdvance = start;  // fell behind: do not race to catch up
      }
      if (!app.c.loop() && app.c.cursor() >= app.c.sourceFrames()) app.c.setPlaying(false);
    } else {
      app.lastAdvance = start;
    }
  };
  std::string lastMessage;
  while (!quit && !glfwWindowShouldClose(app.window)) {
    glfwPollEvents();
    const double start = now();
    if (scripted) {
#if DQM_HAVE_VISION
      const LiveState ls = app.live.status().state;
      const bool liveDone = ls == LiveState::kEnded || ls == LiveState::kLost || ls == LiveState::kClosed;
#else
      const bool liveDone = true;
#endif
      if (uiFramesLeft > 0) {
        --uiFramesLeft;
        app.c.advance(1);  // one landmark frame per UI frame: deterministic
      } else if (waitUntil >= 0) {
        playRealtime(start);
        if (start >= waitUntil) waitUntil = -1;
      } else if (waitFrames >= 0) {
#if DQM_HAVE_VISION
        if (app.livePushed >= waitFrames || liveDone || start > waitDeadline) waitFrames = -1;
#else
        waitFrames = -1;
#endif
      } else if (waitEnd) {
        if (liveDone || start > waitDeadline) {
          waitEnd = false;
          std::printf("live source: %s\n", app.c.statusLine().c_str());
          std::fflush(stdout);
        }
      } else if (next < actions.size()) {
        const std::string line = actions[next++];
        try {
          app.c.runAction(line);
        } catch (const dqm::io::ParseError& e) {
          std::cerr << "dqmotion-studio: script line " << next << ": " << e.what() << "\n";
          rc = 2;
          quit = true;
        } catch (const std::exception& e) {
          std::cerr << "dqmotion-studio: script line " << next << " (" << line << "): " << e.what() << "\n";
          rc = 2;
          quit = true;
        }
      } else if (frameCount > 2) {
        quit = true;
      }
    } else {
      playRealtime(start);
    }
#if DQM_HAVE_VISION
    app.pollLive();
#endif
    if (scripted && app.c.message() != lastMessage) {
      lastMessage = app.c.message();
      std::printf("message: %s\n", lastMessage.c_str());
      std::fflush(stdout);
    }
    app.frame();
    glFinish();
    app.uiFrameMs = (now() - start) * 1000;
    if (quit && scripted && !screenshotPath.empty() && rc == 0) {
      try {
        render::writePng(app.screenshot(), screenshotPath);
        std::cout << "wrote " << screenshotPath << " (UI frame " << app.uiFrameMs << " ms)\n";
      } catch (const std::exception& e) {
        std::cerr << "dqmotion-studio: " << e.what() << "\n";
        rc = 3;
      }
    }
    glfwSwapBuffers(app.window);
    ++frameCount;
  }
  (void)shotTaken;
  app.renderer.reset();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(app.window);
  glfwTerminate();
  return rc;
}
