// dqmotion-studio: the live depth readout (issue 12 item 8) — each captured part's distance in
// front of the camera in the current frame and how much it varied over the last second, from the
// frame's world landmarks placed in the metric camera frame C (capture/camera_frame.hpp) with the
// camera's intrinsics. Its own framer, seeded frame to frame; metres; t in the source's seconds.
#pragma once

#include <cstddef>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dqm/capture/body_parts.hpp"
#include "dqm/capture/camera_frame.hpp"
#include "dqm/capture/camera_model.hpp"
#include "dqm/capture/landmarks.hpp"

namespace dqm::studio {

/// The live depth readout of one captured part (issue 12 item 8): its distance in front of the
/// camera (-z in C, metres; hand: the hand frame's origin P9; joint: the joint; limb: its parent
/// end) in the current frame, and the standard deviation of that depth over the last second.
struct DepthReadout {
  capture::BodyPart part;
  std::optional<double> depth;  ///< m; nullopt when the part is not placed in C in this frame
  std::optional<double> noise;  ///< m, sample std over the last second (>= 3 depths)
  std::size_t samples = 0;      ///< depths in the last second
  std::string problem;          ///< why there is no depth now ("" = there is)
};

class DepthMeter {
 public:
  /// The intrinsics for a source image of width x height (the studio's camera setting).
  using Intrinsics = std::function<capture::CameraIntrinsics(int width, int height)>;

  /// Forgets the framer and the last second (a new source, camera or setting).
  void reset();
  /// The depths of `parts` in frame `f`; a frame earlier than the last (rewound, looped) starts a
  /// new second. The framer is made with `intrinsics` at the first frame that needs it.
  void update(const capture::LandmarkFrame& f, const std::vector<capture::BodyPart>& parts,
              const Intrinsics& intrinsics);
  const std::vector<DepthReadout>& readout() const { return depth_; }
  /// "depth right hand 0.612 m (noise 0.0031 m over 1 s)" per part, "; " between parts.
  std::string line() const;

 private:
  std::optional<capture::CameraFramer> framer_;
  std::vector<DepthReadout> depth_;
  std::vector<std::deque<std::pair<double, double>>>
      history_;  ///< per part: (t, depth) of the last second
  std::vector<capture::BodyPart> parts_;
};

}  // namespace dqm::studio
