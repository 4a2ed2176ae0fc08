// dqmotion-studio with the tracker: the live input (live_input.hpp) over LiveSource and
// CameraRecorder (live.hpp): the source tracked off the UI thread, its last picture as a GL
// texture, the camera recording kept in a temporary MP4 until it is downloaded.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>
#include <imgui.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include <unistd.h>

#include "cameras.hpp"
#include "live.hpp"
#include "live_input.hpp"
#include "ui.hpp"

namespace dqm::studio {

namespace fs = std::filesystem;

namespace {

class TrackedInput final : public LiveInput {
 public:
  ~TrackedInput() override {
    live_.close();
    try {
      cam_rec_.stop();
    } catch (const std::exception&) {
      // nothing to report to at exit; the recording was not downloaded
    }
    std::error_code ec;
    fs::remove(cam_rec_tmp_, ec);  // the temporary camera recording goes with the session
  }

  bool built() const override { return true; }
  bool open(const Controller& c) const override { return c.liveSource() && live_.active(); }

  /// Opens a camera / video as the source (not while recording: the recording's source stays).
  void openMedia(Controller& c, const std::string& input, bool paused) override {
    const bool camera = !input.empty() && (std::all_of(input.begin(), input.end(), [](char ch) { return ch >= '0' && ch <= '9'; }) ||
                                           input.rfind("/dev/video", 0) == 0);
    c.setLiveSource(camera ? "camera " + input : fs::path(input).filename().string());
    last_live_error_.clear();
    live_.open(input, paused);
  }

  void reconnect(Controller& c) override {
    live_.reconnect();
    last_live_error_.clear();
    c.setMessage("reconnecting to " + live_.status().input);
  }

  void close() override { live_.close(); }
  bool paused() const override { return live_.status().state == LiveState::kPaused; }
  void setPaused(bool paused) override { live_.setPaused(paused); }
  void step() override { live_.step(); }
  bool loop() const override { return live_.status().loop; }
  void setLoop(bool on) override { live_.setLoop(on); }

  bool finished() const override {
    const LiveState ls = live_.status().state;
    return ls == LiveState::kEnded || ls == LiveState::kLost || ls == LiveState::kClosed;
  }
  long framesTaken() const override { return live_pushed_; }

  void poll(Controller& c, const Act& act) override {
    const LiveStatus st = live_.status();
    if (c.liveSource()) {
      c.camera_fps = st.camera_fps;
      c.tracker_fps = st.tracker_fps;
      c.live_status = st.line();
      c.setLiveFps(st.fps);
    }
    if (st.state == LiveState::kLost && st.error != last_live_error_) {
      last_live_error_ = st.error;
      c.setMessage(st.description + " lost: " + st.error + " (Reconnect, or open another source)");
    }
    if (!c.liveSource() && st.state != LiveState::kClosed) {
      live_.close();  // a landmark file replaced the live source: stop reading and tracking it
      return;
    }
    std::vector<LiveFrame> got = live_.take();
    for (const auto& f : got) {
      ++live_pushed_;
      if (c.pushFrame(f.landmarks)) {
        if (!cam_rec_.active()) cam_rec_.start(cam_rec_tmp_, st.fps);
        cam_rec_.add(f);
      }
    }
    if (cam_rec_.active() && !c.recording()) {
      act([&] {
        const std::size_t n = cam_rec_.stop();
        c.setMessage(c.message() + "; camera recording: " + std::to_string(n) + " frames (Download camera recording)");
      });
    }
    if (!got.empty() && !got.back().bgr.empty()) {
      cv::Mat rgba;
      cv::cvtColor(got.back().bgr, rgba, cv::COLOR_BGR2RGBA);
      if (!video_texture_) glGenTextures(1, &video_texture_);
      glBindTexture(GL_TEXTURE_2D, video_texture_);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, rgba.cols, rgba.rows, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data);
      video_w_ = rgba.cols;
    }
  }

  std::uintptr_t picture(const Controller& c) const override {
    return video_texture_ && video_w_ > 0 && c.liveSource() ? static_cast<std::uintptr_t>(video_texture_) : 0;
  }

  std::string statusLine() const override { return live_.status().line(); }

  void sourceUi(Controller& c, const Act& act) override {
    const LiveStatus st = live_.status();
    // Cameras of this machine.
    if (cameras_.empty()) {
      ImGui::TextColored(ImVec4(1, 0.6f, 0.2f, 1), "%s", kNoCamera);
      tooltip("no /dev/video* device: plug in a webcam and press Rescan");
    } else {
      std::vector<std::string> labels;
      for (const auto& cam : cameras_) labels.push_back(cam.label());
      camera_choice_ = std::clamp(camera_choice_, 0, static_cast<int>(cameras_.size()) - 1);
      ImGui::SetNextItemWidth(260);
      if (ImGui::BeginCombo("camera", labels[static_cast<std::size_t>(camera_choice_)].c_str())) {
        for (int i = 0; i < static_cast<int>(labels.size()); ++i)
          if (ImGui::Selectable(labels[static_cast<std::size_t>(i)].c_str(), i == camera_choice_)) camera_choice_ = i;
        ImGui::EndCombo();
      }
      ImGui::SameLine();
      if (ImGui::Button("Open camera"))
        act([&] { openMedia(c, std::to_string(cameras_[static_cast<std::size_t>(camera_choice_)].number), false); });
      tooltip("track this camera off the UI thread");
    }
    ImGui::SameLine();
    if (ImGui::SmallButton("Rescan")) cameras_ = listCameras();
    tooltip("look for cameras again");
    ImGui::SetNextItemWidth(260);
    ImGui::InputText("video file", media_path_, sizeof media_path_);
    tooltip("a video file (or image / image folder), or a camera number / /dev/videoN");
    ImGui::SameLine();
    if (ImGui::Button("Open video")) act([&] { openMedia(c, media_path_, false); });
    if (live_.active()) {
      if (st.state == LiveState::kLost) {
        ImGui::TextColored(ImVec4(1, 0.3f, 0.3f, 1), "%s lost: %s", st.description.c_str(), st.error.c_str());
        ImGui::SameLine();
      }
      if (ImGui::Button("Reconnect")) act([&] { reconnect(c); });
      tooltip("open the camera / video again (the clock continues)");
      ImGui::SameLine();
      if (ImGui::Button("Close source")) live_.close();
    }
    ImGui::BeginDisabled(cam_rec_.active() || cam_rec_.frames() == 0);
    if (ImGui::Button("Download camera recording (MP4)")) open_cam_save_ = true;
    ImGui::EndDisabled();
    tooltip(cam_rec_.frames() ? "save the frames of the last recording, with the landmarks drawn, as MP4"
                             : "record from a camera or video first");
  }

  void dialogs(Controller& c, const Act& act) override {
    if (open_cam_save_) {
      ImGui::OpenPopup("Save camera recording");
      open_cam_save_ = false;
    }
    if (!ImGui::BeginPopupModal("Save camera recording", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
    ImGui::Text("%zu frames recorded with the landmark overlay", cam_rec_.frames());
    ImGui::SetNextItemWidth(420);
    ImGui::InputText("save as (.mp4)", cam_video_path_, sizeof cam_video_path_);
    if (ImGui::Button("Save")) {
      act([&] { saveRecording(c, cam_video_path_); });
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }

  void saveRecording(Controller& c, const std::string& path) override {
    cam_rec_.saveAs(path);
    c.setMessage("wrote " + path);
  }

 private:
  LiveSource live_;
  CameraRecorder cam_rec_;
  const fs::path cam_rec_tmp_ =
      fs::temp_directory_path() / ("dqmotion-studio-" + std::to_string(getpid()) + "-camera.mp4");
  char media_path_[1024] = "";
  char cam_video_path_[1024] = "dqmotion-camera.mp4";
  bool open_cam_save_ = false;
  GLuint video_texture_ = 0;
  int video_w_ = 0;
  long live_pushed_ = 0;
  std::string last_live_error_;
  std::vector<CameraDevice> cameras_ = listCameras();
  int camera_choice_ = 0;
};

}  // namespace

std::unique_ptr<LiveInput> makeLiveInput() { return std::make_unique<TrackedInput>(); }

}  // namespace dqm::studio
