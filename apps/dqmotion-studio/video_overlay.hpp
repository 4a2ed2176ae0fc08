// dqmotion-studio: what the video pane draws over the picture, as pure geometry (tested without a
// window): the body skeleton's line segments and the gesture countdown's digit.
// Coordinates: pixels of the source image (x right, y down), as VideoOverlay's.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "controller.hpp"

namespace dqm::studio {

using Point2 = std::array<double, 2>;

/// The pose skeleton's segments (MediaPipe's POSE_CONNECTIONS) between landmarks both seen
/// (visibility >= 0.5 where the overlay carries visibilities); none unless all 33 landmarks are
/// there.
std::vector<std::array<Point2, 2>> videoPoseSegments(const VideoOverlay& o);

/// The countdown digit: its text (whole seconds left, rounded up, at least 1), centre (the gesture
/// circle's centre) and font size (line height, image pixels: 1.4 circle radii, so the digit's
/// glyph, about 0.7 of the line height, is about one radius tall). std::nullopt outside the
/// countdown or without the circle.
struct CountdownDigit {
  std::string text;
  double cx = 0, cy = 0, height = 0;
};
std::optional<CountdownDigit> countdownDigit(const VideoOverlay& o);

}  // namespace dqm::studio
