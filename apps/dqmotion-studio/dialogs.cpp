// dqmotion-studio: the dialogs (recovery after a crash, import) and the keyboard shortcuts (ui.hpp).
#include <GLFW/glfw3.h>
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

/// At start (and whenever asked): an unfinished recording in the journal -> Recover / Discard.
void App::recoveryDialog() {
  const auto& pending = c.pendingRecovery();
  if (pending && !recovery_asked) {
    ImGui::OpenPopup("Recover the unfinished recording?");
    recovery_asked = true;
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

void App::importDialog() {
  if (open_import) {
    ImGui::OpenPopup("Choose File");
    open_import = false;
  }
  ImGui::SetNextWindowSize(ImVec2(560, 420), ImGuiCond_Appearing);
  if (!ImGui::BeginPopupModal("Choose File")) return;
  ImGui::TextUnformatted(dialog_dir.c_str());
  ImGui::BeginChild("files", ImVec2(0, -ImGui::GetFrameHeightWithSpacing() * 2));
  if (ImGui::Selectable("..")) dialog_dir = fs::path(dialog_dir).parent_path().string();
  std::error_code ec;
  std::vector<fs::directory_entry> entries;
  for (const auto& e : fs::directory_iterator(dialog_dir, ec)) entries.push_back(e);
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.path() < b.path(); });
  for (const auto& e : entries) {
    const std::string name = e.path().filename().string() + (e.is_directory() ? "/" : "");
    if (ImGui::Selectable(name.c_str())) {
      if (e.is_directory()) dialog_dir = e.path().string();
      else std::snprintf(import_path, sizeof import_path, "%s", e.path().string().c_str());
    }
  }
  ImGui::EndChild();
  ImGui::InputText("file", import_path, sizeof import_path);
  if (ImGui::Button("Import")) {
    act([&] { c.importFile(import_path); });
    ImGui::CloseCurrentPopup();
  }
  ImGui::SameLine();
  if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
  ImGui::EndPopup();
}

void App::shortcuts() {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return;
  if (ImGui::IsKeyPressed(GLFW_KEY_R, false))
    act([&] {
      if (c.recording()) c.stopRecording();
      else { c.startRecording(by_gesture); c.setPlaying(true); }
    });
  if (ImGui::IsKeyPressed(GLFW_KEY_K, false)) act([&] { c.selectPose(); });
  if (ImGui::IsKeyPressed(GLFW_KEY_DELETE, false)) act([&] { c.deletePose(); });
  if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_Z, false)) act([&] { c.undo(); });
  if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_E, false)) act([&] { c.setMessage(Controller::wroteFiles(c.exportCaptured(export_path)) + c.exportNote()); });
  if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_S, false)) act([&] { c.saveSession(session_path); c.setMessage(std::string("saved ") + session_path); });
  if (ImGui::IsKeyPressed(GLFW_KEY_SPACE, false)) togglePlay();
  if (ImGui::IsKeyPressed(GLFW_KEY_RIGHT, true)) stepOne();
  if (ImGui::IsKeyPressed(GLFW_KEY_L, false)) toggleLoop();
  if (ImGui::IsKeyPressed(GLFW_KEY_HOME, false)) c.resetView(render::View::kFront, motionAspect());
}

}  // namespace dqm::studio
