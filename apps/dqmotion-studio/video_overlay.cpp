#include "video_overlay.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace dqm::studio {
namespace {
// MediaPipe Pose's POSE_CONNECTIONS (mediapipe/python/solutions/pose_connections.py), as
// src/vision/overlay.cpp draws them on the tracker's video.
constexpr std::pair<int, int> kPose[] = {
    {0, 1},   {1, 2},   {2, 3},   {3, 7},   {0, 4},   {4, 5},   {5, 6},   {6, 8},   {9, 10},
    {11, 12}, {11, 13}, {13, 15}, {15, 17}, {15, 19}, {15, 21}, {17, 19}, {12, 14}, {14, 16},
    {16, 18}, {16, 20}, {16, 22}, {18, 20}, {11, 23}, {12, 24}, {23, 24}, {23, 25}, {24, 26},
    {25, 27}, {26, 28}, {27, 29}, {28, 30}, {29, 31}, {30, 32}, {27, 31}, {28, 32}};
}  // namespace

std::vector<std::array<Point2, 2>> videoPoseSegments(const VideoOverlay& o) {
  std::vector<std::array<Point2, 2>> out;
  if (o.pose.size() != 33) return out;
  const bool vis = o.pose_visibility.size() == o.pose.size();
  for (auto [a, b] : kPose) {
    const auto ia = static_cast<std::size_t>(a), ib = static_cast<std::size_t>(b);
    if (vis && (o.pose_visibility[ia] < 0.5 || o.pose_visibility[ib] < 0.5)) continue;
    out.push_back({o.pose[ia], o.pose[ib]});
  }
  return out;
}

std::optional<CountdownDigit> countdownDigit(const VideoOverlay& o) {
  if (!o.show_circle || o.phase != "countdown" || !(o.r > 0)) return std::nullopt;
  CountdownDigit d;
  const double left = std::isfinite(o.seconds_left) ? std::max(1.0, std::ceil(o.seconds_left)) : 1.0;
  d.text = std::to_string(static_cast<long>(left));
  d.cx = o.cx;
  d.cy = o.cy;
  d.height = 1.4 * o.r;
  return d;
}

}  // namespace dqm::studio
