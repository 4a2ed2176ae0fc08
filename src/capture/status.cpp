#include "dqm/capture/status.hpp"

#include <array>

namespace dqm::capture {

namespace {
constexpr std::array<std::string_view, 9> kNames{
    "ok",         "missing pose", "missing hand", "missing depth", "low visibility",
    "non-finite", "degenerate",   "out of order", "size changed"};
}

std::string_view toString(FrameStatus s) { return kNames.at(static_cast<std::size_t>(s)); }

std::optional<FrameStatus> frameStatusFromString(std::string_view s) {
  for (std::size_t i = 0; i < kNames.size(); ++i)
    if (kNames[i] == s) return static_cast<FrameStatus>(i);
  return std::nullopt;
}

std::string_view toString(Space s) { return s == Space::kPlanar ? "planar" : "spatial"; }

std::optional<Space> spaceFromString(std::string_view s) {
  if (s == "planar") return Space::kPlanar;
  if (s == "spatial") return Space::kSpatial;
  return std::nullopt;
}

std::string_view toString(PoseFrame f) { return f == PoseFrame::kCamera ? "camera" : "pixels"; }

std::optional<PoseFrame> poseFrameFromString(std::string_view s) {
  if (s == "camera") return PoseFrame::kCamera;
  if (s == "pixels") return PoseFrame::kPixels;
  return std::nullopt;
}

std::string_view unitOf(PoseFrame f) { return f == PoseFrame::kCamera ? "m" : "px"; }

}  // namespace dqm::capture
