#include "playback.hpp"

#include <utility>

namespace dqm::studio {

void Playback::openFrames(std::vector<capture::LandmarkFrame> frames, std::string name) {
  frames_ = std::move(frames);
  name_ = std::move(name);
  live_ = false;
  rewind();
}

void Playback::openLive(std::string name, double fps) {
  frames_.clear();
  name_ = std::move(name);
  live_ = true;
  live_fps_ = fps;
  playing_ = false;
  rewind();
}

void Playback::rewind() {
  cursor_ = 0;
  delivered_.clear();
  current_.reset();
}

void Playback::deliver(const capture::LandmarkFrame& f) {
  current_ = f;
  delivered_.push_back(f);
  if (delivered_.size() > 20000) delivered_.erase(delivered_.begin(), delivered_.begin() + 10000);
}

void Playback::setDelivered(std::vector<capture::LandmarkFrame> frames) {
  delivered_ = std::move(frames);
  current_.reset();
  if (!delivered_.empty()) current_ = delivered_.back();
}

const capture::LandmarkFrame* Playback::next(bool mayLoop) {
  if (cursor_ >= frames_.size()) {
    if (!loop_ || !mayLoop || frames_.empty()) return nullptr;
    cursor_ = 0;
  }
  return &frames_[cursor_++];
}

double Playback::fps() const {
  if (live_) return live_fps_;
  if (frames_.size() < 2) return 0;
  const double span = frames_.back().t - frames_.front().t;
  return span > 0 ? static_cast<double>(frames_.size() - 1) / span : 0;
}

}  // namespace dqm::studio
