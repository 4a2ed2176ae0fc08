// dqmotion-studio: what every pane of the window shares (Dear ImGui helpers, the 3D pane drawn
// from a draw callback, the action runner) and the window itself (App, app.cpp), whose panes are
// one file each: video_pane.cpp, skeleton_pane.cpp, motion_pane.cpp, plots_pane.cpp,
// control_box.cpp (the control column), dialogs.cpp; main.cpp runs the frame loop and the script.
#pragma once

#include <imgui.h>

#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "controller.hpp"
#include "dqm/render/image.hpp"
#include "dqm/render/renderer.hpp"
#include "live_input.hpp"

struct GLFWwindow;

namespace dqm::studio {

inline ImU32 col(render::Rgb c, int a = 255) { return IM_COL32(c.r, c.g, c.b, a); }
inline ImVec4 col4(render::Rgb c) { return ImVec4(c.r / 255.f, c.g / 255.f, c.b / 255.f, 1.f); }
/// The hovered item's tooltip.
inline void tooltip(const char* text) {
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}

/// Opens one fixed pane of the window's layout at (pos, size): no resizing, moving or collapsing.
/// ImGui::End() closes it.
inline void beginPane(const char* title, ImVec2 pos, ImVec2 size) {
  ImGui::SetNextWindowPos(pos);
  ImGui::SetNextWindowSize(size);
  ImGui::Begin(title, nullptr, ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse);
}

/// A 3D pane drawn from a draw callback: the scene and camera are copied at layout time.
struct GlPane {
  render::Scene scene;
  render::OrbitCamera camera;
  ImVec2 pos, size;
  render::Renderer* renderer = nullptr;
  int framebuffer_height = 0;
  float scale_x = 1, scale_y = 1;
  render::RenderStats stats;
};

/// Copies the scene and camera into `pane` and queues its GL drawing in `dl` at (pos, size)
/// (window coordinates; sx, sy: framebuffer pixels per window unit).
void queueGlPane(ImDrawList* dl, GlPane& pane, render::Scene scene, const render::OrbitCamera& camera, ImVec2 pos,
                 ImVec2 size, render::Renderer* renderer, int fbHeight, float sx, float sy);

void mechanismSection(Controller& c, double viewAspect);  // mechanism_pane.cpp (issue 18 item 5)
void segmentSection(Controller& c);                       // segment_pane.cpp (issue 12 item 6)

/// The window: the controller, the live input, the GL panes and the control column's fields.
struct App {
  Controller c;
  std::unique_ptr<LiveInput> live = makeLiveInput();
  bool recovery_asked = false;
  GLFWwindow* window = nullptr;
  std::unique_ptr<render::Renderer> renderer;
  std::unique_ptr<render::Framebuffer> export_fbo;  ///< the video export's offscreen framebuffer
  GlPane motion_pane, skeleton_pane;
  bool by_gesture = false;
  char import_path[1024] = "";
  char calibration_path[1024] = "";
  char export_path[1024] = "dqmotion-export.csv";
  char session_path[1024] = "dqmotion-session.json";
  std::string dialog_dir;
  bool open_import = false;
  int plot_coord = 0;
  double last_advance = 0;
  std::deque<double> frame_times;
  double ui_frame_ms = 0;

  App();
  ~App();
  /// Runs an action; its error goes to the status line.
  void act(const std::function<void()>& f);
  Act actor() {
    return [this](const std::function<void()>& f) { act(f); };
  }
  void calibrationInput(const std::string& path);
  /// One picture of the 3D view for the video export (the window's own GL context).
  render::Image renderViewOffscreen(const render::Scene& scene, const render::OrbitCamera& cam, int w, int h);
  /// Play / pause / step / loop of whichever source is playing: the live one when open.
  void togglePlay();
  void stepOne();
  void toggleLoop();
  /// The 3D motion view's aspect (for framing the camera on reset).
  double motionAspect() const { return motion_pane.size.y > 0 ? motion_pane.size.x / motion_pane.size.y : 4.0 / 3.0; }

  // the panes (one file each) and the dialogs
  void videoPane(ImVec2 pos, ImVec2 size);                                          // video_pane.cpp
  void skeletonPaneUi(ImVec2 pos, ImVec2 size, int fbHeight, float sx, float sy);  // skeleton_pane.cpp
  void motionPaneUi(ImVec2 pos, ImVec2 size, int fbHeight, float sx, float sy);    // motion_pane.cpp
  void plotsPane(ImVec2 pos, ImVec2 size);                                          // plots_pane.cpp
  void controlBox(ImVec2 pos, ImVec2 size);                                         // control_box.cpp
  void captureSection();
  void motionTypeSection();
  void generalSection();
  void sourceSection();
  void cameraSection();
  void qualitySection();
  void recoveryDialog();  // dialogs.cpp
  void importDialog();
  void shortcuts();

  /// Lay out and draw one frame.
  void frame();
  render::Image screenshot() const;
};

/// The depth readout's color and text (video_pane.cpp; the control column shows them too).
ImVec4 depthColor(const DepthReadout& d);
std::string depthText(const DepthReadout& d);

}  // namespace dqm::studio
