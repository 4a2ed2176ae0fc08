// dqmotion-studio: the control box's Mechanism section (issue 18 item 5), Dear ImGui. The state
// and the actions are the controller's (mechanism.hpp, mechanism_actions.cpp); the same things are
// the script actions synthesize, mechanism-pick N, mechanism-phase P, mechanism-animate on|off.
#include <imgui.h>

#include <cstdio>
#include <exception>
#include <string>

#include "controller.hpp"

namespace dqm::studio {

void mechanismSection(Controller& c, double viewAspect) {
  Mechanism& m = c.mechanism;
  m.advance(ImGui::GetIO().DeltaTime);
  auto guarded = [&](auto f) {
    try {
      f();
    } catch (const std::exception& e) {
      c.setMessage(e.what());
    }
  };
  // a new linkage: the 3D view is framed again so that its pivots and links are in the picture
  // (the keys alone can leave a planar linkage's fixed pivots out of view)
  if (ImGui::Button("Synthesize"))
    guarded([&] {
      c.synthesizeMechanism();
      c.resetView(render::View::kFront, viewAspect);
    });
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "four-bar linkages through the active track's key positions: planar keys give planar "
        "four-bars (4R, slider-crank, ...), spatial keys spherical ones (docs/synthesis.md)");
  ImGui::SameLine();
  ImGui::TextUnformatted(m.empty() ? "from the active track's key positions"
                                   : (m.kind() + " from '" + m.capture() + "'").c_str());
  if (m.empty()) return;
  if (m.candidates().empty()) {
    ImGui::TextWrapped("%s", m.summary().c_str());
    return;
  }
  const std::string unit = m.residualUnit();
  const ImGuiTableFlags flags = ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg |
                                ImGuiTableFlags_ScrollY | ImGuiTableFlags_SizingFixedFit;
  if (ImGui::BeginTable("mechanism candidates", 5, flags, ImVec2(0, 150))) {
    ImGui::TableSetupScrollFreeze(0, 1);
    ImGui::TableSetupColumn("#");
    ImGui::TableSetupColumn("type");
    ImGui::TableSetupColumn("Grashof");
    ImGui::TableSetupColumn(("max error (" + unit + ")").c_str());
    ImGui::TableSetupColumn("defects", ImGuiTableColumnFlags_WidthStretch);
    ImGui::TableHeadersRow();
    for (std::size_t i = 0; i < m.candidates().size(); ++i) {
      const MechanismRow& r = m.candidates()[i];
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      char label[32];
      std::snprintf(label, sizeof label, "%zu", i + 1);
      if (ImGui::Selectable(label, i == m.picked(), ImGuiSelectableFlags_SpanAllColumns))
        guarded([&] { c.pickMechanism(i); });
      ImGui::TableSetColumnIndex(1);
      ImGui::TextUnformatted(r.type.c_str());
      ImGui::TableSetColumnIndex(2);
      ImGui::TextUnformatted(r.grashof.c_str());
      ImGui::TableSetColumnIndex(3);
      ImGui::Text("%.4g", r.max_residual);
      ImGui::TableSetColumnIndex(4);
      if (r.recommended)
        ImGui::TextColored(ImVec4(0.4f, 0.9f, 0.4f, 1), "none (recommended)");
      else
        ImGui::TextUnformatted(r.defects.c_str());
    }
    ImGui::EndTable();
  }
  ImGui::Checkbox("Animate", &m.animate);
  ImGui::SameLine();
  float phase = static_cast<float>(m.phase);
  ImGui::SetNextItemWidth(200);
  if (ImGui::SliderFloat("phase", &phase, 0.0f, 1.0f, "%.2f")) m.phase = phase;
  ImGui::TextWrapped("%s", m.summary().c_str());
  if (const std::string t = m.translationNote(); !t.empty()) ImGui::TextWrapped("%s", t.c_str());
  if (!m.candidates().empty() && !m.candidates().front().recommended)
    ImGui::TextWrapped("no candidate without defects: the best fit is shown, not recommended");
}

}  // namespace dqm::studio
