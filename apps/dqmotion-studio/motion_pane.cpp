// dqmotion-studio: the 3D motion view: orbit / pan / zoom, the motions' legend and the row under the view (Select Position, Select, Delete, Select Positions, Undo) (ui.hpp).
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

void App::motionPaneUi(ImVec2 pos, ImVec2 size, int fbHeight, float sx, float sy) {
  beginPane("3D motion view", pos, size);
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
  queueGlPane(dl, motion_pane, c.motionScene(), c.camera, p0, avail, renderer.get(), fbHeight, sx, sy);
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

}  // namespace dqm::studio
