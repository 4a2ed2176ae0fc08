// dqmotion-studio: the segments of the last recording in the control box (issue 12 item 6, "one
// person, never two"), Dear ImGui. The list and the choice are the controller's (segments.cpp);
// the same choice is the script action `segment longest|first|all|N`.
#include <imgui.h>

#include <exception>
#include <string>

#include "controller.hpp"

namespace dqm::studio {

void segmentSection(Controller& c) {
  const auto& segs = c.segments();
  if (segs.empty()) {
    ImGui::TextDisabled("record something: its segments (one person each) show here");
    return;
  }
  if (segs.size() == 1) {
    ImGui::TextWrapped("one person throughout: %s", c.segmentLines().front().c_str());
    return;
  }
  auto choose = [&](const capture::SegmentChoice& ch) {
    try {
      c.chooseSegment(ch);
    } catch (const std::exception& e) {
      c.setMessage(std::string("error: ") + e.what());
    }
  };
  ImGui::TextWrapped(
      "the tracker switched people: the capture, its designs and exports hold the chosen segment");
  ImGui::BeginDisabled(c.recording());
  const std::size_t shown = c.shownSegment();
  const auto lines = c.segmentLines();
  for (std::size_t i = 0; i < segs.size(); ++i) {
    ImGui::PushID(static_cast<int>(i));
    if (ImGui::RadioButton(lines[i].c_str(), shown == segs[i].number)) {
      capture::SegmentChoice ch;
      ch.kind = capture::SegmentChoice::Kind::kNumber;
      ch.number = segs[i].number;
      choose(ch);
    }
    ImGui::PopID();
  }
  if (ImGui::RadioButton("all, joined as recorded (different people in one trajectory)",
                         shown == 0)) {
    capture::SegmentChoice ch;
    ch.kind = capture::SegmentChoice::Kind::kAll;
    choose(ch);
  }
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "as dqmotion capture --segment all: the motions then join the people on both sides of a "
        "split");
  if (ImGui::SmallButton("Longest")) choose(capture::SegmentChoice{});
  ImGui::EndDisabled();
}

}  // namespace dqm::studio
