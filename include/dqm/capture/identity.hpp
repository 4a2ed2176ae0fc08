// dqmotion capture: one person, never two (issue 12 item 6).
//
// A single-person tracker that loses its subject may pick up somebody else: the landmarks then
// jump across the image, or the body's size in the image changes at once. No human motion does
// that, so such a change splits the recording into segments, and nothing downstream (key
// positions, fitting, plots) may join two segments into one trajectory.
//
// Quantities (pixels of the source image, design §3's W without depth):
//   body scale  s = |mid-shoulder - mid-hip| (the torso length; MediaPipe Pose landmarks 11, 12,
//               23, 24), or, for a hand seen without a body, the palm length |wrist - middle MCP|
//               (MediaPipe Hands landmarks 0 and 9);
//   centre      c = the torso's midpoint (or the wrist).
// Between two consecutive frames in which the part is seen, dt apart, the segment goes on while
//   |c2 - c1| <= s (max_jump + max_speed dt)            (a bounded speed, in body scales)
//   |ln(s2 / s1)| <= ln(max_scale_step) + max_scale_rate dt
// with s the smaller of s1, s2. The defaults are stated beside each option below.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "dqm/capture/landmarks.hpp"

namespace dqm::capture {

struct IdentityOptions {
  /// Body: torso speed limit, torso lengths per second. 3 ≈ 1.5 m/s for a 0.5 m torso, a brisk
  /// walk; the torso (not the hands) of a person in front of a webcam moves far slower.
  double body_max_speed = 3.0;
  /// Body: jump allowed between any two frames, torso lengths (landmark jitter is ~0.05).
  double body_max_jump = 0.5;
  /// Hand (seen without a body): wrist speed limit, palm lengths per second. 60 ≈ 6 m/s for a
  /// 0.1 m palm, beyond a fast throw.
  double hand_max_speed = 60.0;
  /// Hand: jump allowed between any two frames, palm lengths.
  double hand_max_jump = 1.5;
  /// Size ratio allowed between two frames whatever their distance in time (1.5: 50 %).
  double max_scale_step = 1.5;
  /// Further size change allowed per second, as |ln ratio| (1.0: walking up to a camera).
  double max_scale_rate = 1.0;
};

/// Where a new segment starts: frames[index] is its first frame.
struct IdentitySplit {
  std::size_t index = 0;
  double t = 0;
  std::int64_t frame = 0;
  std::string why;  ///< "body moved 4.1 torso lengths in 0.033 s", "body size changed x1.9 in 0.5 s"
};

/// The splits of a recording (by the body when frames have one, else by each hand; a hand's split
/// splits the whole recording). Frames must be in time order. Options must be positive (else
/// std::invalid_argument).
std::vector<IdentitySplit> findIdentitySplits(std::span<const LandmarkFrame> frames, const IdentityOptions& options = {});

/// Segment number of each frame (0 for the first segment, +1 after each split).
std::vector<int> segmentOfFrames(std::size_t frameCount, std::span<const IdentitySplit> splits);

/// Which segment of a split recording to keep: the longest (the default), the first, all of them
/// joined (as before splits existed; the splits then say they are different people), or number N.
struct SegmentChoice {
  enum class Kind : std::uint8_t { kLongest, kFirst, kAll, kNumber };
  Kind kind = Kind::kLongest;
  std::size_t number = 0;  ///< kNumber: 1-based
  /// "longest" | "first" | "all" | N (an integer >= 1); nullopt for anything else.
  static std::optional<SegmentChoice> parse(std::string_view text);
  std::string toString() const;  ///< the text parse() reads
};

/// The frames kept: [begin, end) of the recording, segments first..last (0-based) of count.
struct SegmentSelection {
  std::size_t begin = 0, end = 0;
  std::size_t first = 0, last = 0, count = 1;
  /// For headers and summaries: "1 of 1 (one person throughout)", "2 of 4 (longest): frames 237
  /// to 509, 273 of 795 frames", "all 4 (--segment all: ...)".
  std::string description;
};

/// The segment `choice` picks among those `splits` make of `frames` (from findIdentitySplits).
/// Throws std::invalid_argument when choice is a number beyond the segments.
SegmentSelection selectSegment(std::span<const LandmarkFrame> frames, std::span<const IdentitySplit> splits,
                               const SegmentChoice& choice = {});

}  // namespace dqm::capture
