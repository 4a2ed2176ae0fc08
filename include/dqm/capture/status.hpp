// dqmotion capture: why a frame gave no pose (design §4.9: the frame is marked, no pose is invented,
// capture continues), and the result type of every pose function.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include "dqm/geometry/dual_quaternion.hpp"

namespace dqm::capture {

enum class FrameStatus : std::uint8_t {
  kOk = 0,
  kMissingPose,      ///< the frame has no body landmarks
  kMissingHand,      ///< the captured hand is not in the frame
  kMissingDepth,     ///< no depth for the part: in W a spatial hand without a pose wrist (see
                     ///< PoseOptions); in C no world landmarks, or PnP found no placement
  kLowVisibility,    ///< a body landmark used has visibility below PoseOptions::min_visibility
  kNonFinite,        ///< a landmark used is NaN or infinite
  kDegenerate,       ///< coincident or collinear landmarks: no frame can be built
  kOutOfOrder,       ///< timestamp earlier than the previous frame's (recorder only)
  kSizeChanged,      ///< image size differs from the capture's frame W (recorder only)
};

/// "ok", "missing pose", "missing hand", ... (stable strings, used in files).
std::string_view toString(FrameStatus s);
std::optional<FrameStatus> frameStatusFromString(std::string_view s);

/// A pose or the reason there is none. `pose` is a UNIT dual quaternion (|Q| = 1, Q . Q0 = 0)
/// when status == kOk and empty otherwise.
struct PoseResult {
  FrameStatus status = FrameStatus::kOk;
  std::optional<DualQuaternion> pose;
  bool ok() const { return status == FrameStatus::kOk; }
  static PoseResult fail(FrameStatus s) { return {s, std::nullopt}; }
  static PoseResult of(const DualQuaternion& q) { return {FrameStatus::kOk, q}; }
};

/// Capture geometry: planar (image plane, z = 0) or spatial.
enum class Space : std::uint8_t { kPlanar, kSpatial };
std::string_view toString(Space s);  ///< "planar" / "spatial"
std::optional<Space> spaceFromString(std::string_view s);  ///< "planar" / "spatial", else nullopt

/// The frame a spatial capture's poses are in (issue 12 item 2, docs/camera_frame.md):
/// - kPixels: design §3's W (pixels of the source image, origin at the image centre, x right, y up,
///   z toward the camera; depth is MediaPipe's relative z scaled by the image width);
/// - kCamera: the metric camera frame C (metres, origin at the camera's optical centre, the axes
///   of W, so the subject has z < 0), by PnP of the models' world landmarks (camera_frame.hpp).
/// Planar capture is always in the image plane of W (pixels).
enum class PoseFrame : std::uint8_t { kPixels, kCamera };
std::string_view toString(PoseFrame f);  ///< "pixels" / "camera"
std::optional<PoseFrame> poseFrameFromString(std::string_view s);
/// The unit of a frame's translations: "px" / "m".
std::string_view unitOf(PoseFrame f);

/// Tolerances of the pose functions (all have documented defaults).
struct PoseOptions {
  /// Body landmarks with visibility below this mark the frame kLowVisibility (MediaPipe's own
  /// drawing utilities use 0.5).
  double min_visibility = 0.5;
  /// Two landmarks closer than this (px) are coincident: kDegenerate.
  double min_length = 1e-3;
  /// Hand frame: |sin| of the angle between (P5 - P9) and j below this is collinear: kDegenerate.
  double min_sine = 1e-3;
  /// Spatial hand in a frame without body landmarks: false (default) marks it kMissingDepth; true
  /// keeps z relative to the hand's wrist (orientation exact, depth offset unknown).
  bool allow_hand_without_pose = false;
};

}  // namespace dqm::capture
