// dqmotion-studio: the plots pane: x, y, z or angle of the active track over time, captured (dashed) against designed (ui.hpp).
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

void App::plotsPane(ImVec2 pos, ImVec2 size) {
  beginPane("Plots", pos, size);
  const char* names[4] = {"x", "y", "z", "angle"};
  for (int k = 0; k < 4; ++k) {
    if (k) ImGui::SameLine();
    ImGui::RadioButton(names[k], &plot_coord, k);
  }
  ImGui::SameLine();
  const std::string unit = plot_coord == 3 ? "deg" : c.units();
  ImGui::TextDisabled("%s in %s, captured (dashed) vs designed, active track", names[plot_coord],
                      plot_coord == 3 ? "deg" : c.units() == "m" ? "m (frame C)" : "px (frame W)");
  const auto lines = c.plotLines();
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 a0(p0.x + 72, p0.y + 4), a1(p0.x + avail.x - 8, p0.y + avail.y - 20);
  dl->AddRectFilled(p0, ImVec2(p0.x + avail.x, p0.y + avail.y), IM_COL32(255, 255, 255, 255));
  dl->AddRect(a0, a1, IM_COL32(0, 0, 0, 255));
  double tmin = 1e300, tmax = -1e300, vmin = 1e300, vmax = -1e300;
  const auto k = static_cast<std::size_t>(plot_coord);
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

}  // namespace dqm::studio
