// dqmotion-studio: the skeleton pane: the selection figure (click joints or limbs) or the live 3D skeleton (ui.hpp).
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

void App::skeletonPaneUi(ImVec2 pos, ImVec2 size, int fbHeight, float sx, float sy) {
  beginPane("Skeleton", pos, size);
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  if (c.view.selection_ui) {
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
    queueGlPane(dl, skeleton_pane, c.skeletonScene(), c.skeletonCamera(avail.x / std::max(avail.y, 1.f)), p0, avail,
                renderer.get(), fbHeight, sx, sy);
    ImGui::Dummy(avail);
  }
  char fps[64];
  std::snprintf(fps, sizeof fps, "%.1f fps", c.tracker_fps > 0 ? c.tracker_fps : c.sourceFps());
  dl->AddText(ImVec2(p0.x + 6, p0.y + 4), IM_COL32(255, 255, 0, 255), fps);
  ImGui::End();
}

}  // namespace dqm::studio
