// dqmotion-studio: the window (ui.hpp) - its actions, the 3D panes' GL drawing, the video
// export's offscreen picture, play / pause / step / loop of whichever source plays, the layout of
// one frame and the screenshot.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <utility>

#include "ui.hpp"

namespace dqm::studio {

namespace {

void drawGlPane(const ImDrawList*, const ImDrawCmd* cmd) {
  auto* p = static_cast<GlPane*>(cmd->UserCallbackData);
  const int x = static_cast<int>(p->pos.x * p->scale_x);
  const int w = static_cast<int>(p->size.x * p->scale_x);
  const int h = static_cast<int>(p->size.y * p->scale_y);
  const int y = p->framebuffer_height - static_cast<int>((p->pos.y + p->size.y) * p->scale_y);
  if (w > 0 && h > 0) p->stats = p->renderer->draw(p->scene, p->camera, x, y, w, h);
}

}  // namespace

void queueGlPane(ImDrawList* dl, GlPane& pane, render::Scene scene, const render::OrbitCamera& camera, ImVec2 pos,
                 ImVec2 size, render::Renderer* renderer, int fbHeight, float sx, float sy) {
  pane.scene = std::move(scene);
  pane.camera = camera;
  pane.pos = pos;
  pane.size = size;
  pane.renderer = renderer;
  pane.framebuffer_height = fbHeight;
  pane.scale_x = sx;
  pane.scale_y = sy;
  dl->AddCallback(drawGlPane, &pane);
  dl->AddCallback(ImDrawCallback_ResetRenderState, nullptr);
}

App::App() : dialog_dir(std::filesystem::current_path().string()) {}

App::~App() { live->close(); }

void App::act(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    c.setMessage(std::string("error: ") + e.what());
  }
}

void App::calibrationInput(const std::string& path) {
  std::snprintf(calibration_path, sizeof calibration_path, "%s", path.c_str());
}

/// One picture of the 3D view for the video export: the window's own GL context renders into
/// an offscreen framebuffer (multisampled, resolved for read-back), then the window's default
/// framebuffer is bound again for ImGui.
render::Image App::renderViewOffscreen(const render::Scene& scene, const render::OrbitCamera& cam, int w, int h) {
  glfwMakeContextCurrent(window);
  if (!export_fbo || export_fbo->width() != w || export_fbo->height() != h)
    export_fbo = std::make_unique<render::Framebuffer>(w, h);
  export_fbo->bind();
  renderer->draw(scene, cam, 0, 0, w, h);
  render::Image img = export_fbo->read();  // leaves framebuffer 0 bound
  int fbw = 0, fbh = 0;
  glfwGetFramebufferSize(window, &fbw, &fbh);
  glViewport(0, 0, fbw, fbh);
  return img;
}

void App::togglePlay() {
  if (live->open(c)) {
    live->setPaused(!live->paused());
    return;
  }
  c.setPlaying(!c.playing());
}

void App::stepOne() {
  if (live->open(c)) {
    live->step();
    return;
  }
  c.setPlaying(false);
  act([&] { c.advance(1); });
}

void App::toggleLoop() {
  if (live->open(c)) {
    live->setLoop(!live->loop());
    return;
  }
  c.setLoop(!c.loop());
}

/// Lay out and draw one frame.
void App::frame() {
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
  ImGui::Text("%s | UI %.1f ms", c.statusLine().c_str(), ui_frame_ms);
  ImGui::End();
  importDialog();
  recoveryDialog();
  live->dialogs(c, actor());
  shortcuts();
  ImGui::Render();
  glViewport(0, 0, fbw, fbh);
  glClearColor(0.1f, 0.1f, 0.1f, 1.f);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

render::Image App::screenshot() const {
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

}  // namespace dqm::studio
