// dqmotion-studio without the tracker: a live input with no source (live_input.hpp).
#include <stdexcept>

#include "live_input.hpp"

namespace dqm::studio {

namespace {

class NoLiveInput final : public LiveInput {
 public:
  bool built() const override { return false; }
  bool open(const Controller&) const override { return false; }
  void openMedia(Controller&, const std::string&, bool) override {
    throw std::runtime_error("this build has no tracker: open a landmark file instead");
  }
  void reconnect(Controller&) override {}
  void close() override {}
  bool paused() const override { return true; }
  void setPaused(bool) override {}
  void step() override {}
  bool loop() const override { return false; }
  void setLoop(bool) override {}
  bool finished() const override { return true; }
  long framesTaken() const override { return 0; }
  void poll(Controller&, const Act&) override {}
  std::uintptr_t picture(const Controller&) const override { return 0; }
  std::string statusLine() const override { return {}; }
  void sourceUi(Controller&, const Act&) override {}
  void dialogs(Controller&, const Act&) override {}
  void saveRecording(Controller&, const std::string&) override {
    throw std::runtime_error("this build has no tracker: there is no camera recording");
  }
};

}  // namespace

std::unique_ptr<LiveInput> makeLiveInput() { return std::make_unique<NoLiveInput>(); }

}  // namespace dqm::studio
