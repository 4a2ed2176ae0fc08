// dqmotion-studio: the video pane: the source's picture (live input) under its landmarks, the gesture circle and its countdown, the recording dot and the depth readout (ui.hpp).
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

/// The depth readout's color: green while its noise over the last second is under 1 % of the
/// distance, yellow under 3 %, red above (depth then mostly noise for small motions).
ImVec4 depthColor(const DepthReadout& d) {
  if (!d.depth) return ImVec4(0.6f, 0.6f, 0.6f, 1);
  if (!d.noise) return ImVec4(0.85f, 0.85f, 0.85f, 1);
  const double r = *d.noise / std::max(1e-9, *d.depth);
  return r < 0.01 ? ImVec4(0.3f, 1, 0.3f, 1) : r < 0.03 ? ImVec4(1, 0.85f, 0.2f, 1) : ImVec4(1, 0.35f, 0.35f, 1);
}

std::string depthText(const DepthReadout& d) {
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

// ---- panes -------------------------------------------------------------------------------
void App::videoPane(ImVec2 pos, ImVec2 size) {
  beginPane("Video", pos, size);
  const VideoOverlay o = c.videoOverlay();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float s = std::min(avail.x / static_cast<float>(o.width), avail.y / static_cast<float>(o.height));
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const ImVec2 p1(p0.x + s * static_cast<float>(o.width), p0.y + s * static_cast<float>(o.height));
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(p0, p1, IM_COL32(20, 20, 20, 255));
  const std::uintptr_t picture = live->picture(c);
  if (picture) dl->AddImage(reinterpret_cast<ImTextureID>(picture), p0, p1);
  auto P = [&](const std::array<double, 2>& q) {
    return ImVec2(p0.x + s * static_cast<float>(q[0]), p0.y + s * static_cast<float>(q[1]));
  };
  for (const auto& seg : videoPoseSegments(o))  // the body skeleton's lines under its dots
    dl->AddLine(P(seg[0]), P(seg[1]), IM_COL32(230, 230, 230, 200), 2);
  for (const auto& q : o.pose) dl->AddCircleFilled(P(q), 3, IM_COL32(255, 255, 255, 220));
  for (const auto* hand : {&o.left_hand, &o.right_hand}) {
    const int chains[5][5] = {{0, 1, 2, 3, 4}, {0, 5, 6, 7, 8}, {9, 10, 11, 12, -1}, {13, 14, 15, 16, -1}, {0, 17, 18, 19, 20}};
    if (hand->size() != 21) continue;
    for (const auto& ch : chains)
      for (int k = 0; k + 1 < 5 && ch[k + 1] >= 0; ++k)
        dl->AddLine(P((*hand)[static_cast<std::size_t>(ch[k])]), P((*hand)[static_cast<std::size_t>(ch[k + 1])]),
                    IM_COL32(0, 200, 255, 255), 2);
    for (const auto& q : *hand) dl->AddCircleFilled(P(q), 2.5f, IM_COL32(255, 80, 80, 255));
  }
  if (o.show_circle) {
    const ImU32 cc = o.circle_armed ? IM_COL32(255, 0, 0, 255) : IM_COL32(0, 255, 0, 255);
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
      dl->AddText(ImVec2(p0.x + 8, y), ImGui::ColorConvertFloat4ToU32(depthColor(*it)), text.c_str());
    }
  }
  if (o.pose.empty() && o.right_hand.empty() && !picture)
    dl->AddText(ImVec2(p0.x + 10, p0.y + 10), IM_COL32(160, 160, 160, 255),
                "no landmarks: load a landmark file (Source) or import a file");
  ImGui::End();
}

}  // namespace dqm::studio
