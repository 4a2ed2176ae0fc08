// dqmotion io: the one track model every reader fills and every writer, the CLI, the studio and
// the Python module take (docs/architecture.md "The track model").
//
// STORAGE: poses are dual quaternions (Q1..Q4, Q0_1..Q0_4; scalar last) in the set's frame
// (TrackSet::frame): W (pixels of the source image, origin at the image centre, x right, y up,
// z toward the camera) or the metric camera frame C (metres, origin at the camera, the same
// axes). A track's pose is std::nullopt where that frame gave no pose (a gap; never invented).
// Time: t in seconds per row (empty = unknown), frame = the source frame numbers, fps the source
// rate (0 = unknown). Units: TrackSet::unit() ("px" in W, "m" in C).
//
// Typed, not named: what a track follows is a capture::BodyPart (when known), its kind a
// capture::PartKind and its space a capture::Space; the strings files and users see ("right-knee",
// "joint", "spatial") come from capture's toString/slug functions at the file boundary. A track's
// key positions are a second track of the same part (keyPositionsOf / continuousOf).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dqm/capture/body_parts.hpp"
#include "dqm/capture/camera_model.hpp"
#include "dqm/capture/landmarks.hpp"
#include "dqm/capture/status.hpp"
#include "dqm/geometry/dual_quaternion.hpp"

namespace dqm::io {

struct PoseTrack {
  std::string name;  ///< "right hand", "left knee", "table_3_1_planar"
  /// The body part it follows, when known (a paper table's femur, a TRC marker that is not a
  /// joint, a CSV without a part: nullopt).
  std::optional<capture::BodyPart> part;
  capture::PartKind kind = capture::PartKind::kHand;
  capture::Space space = capture::Space::kSpatial;
  std::string what = "captured";  ///< "captured", "key positions", "motion: bspline degree 3", ...
  bool key_positions = false;
  bool motion = false;  ///< a designed motion: `u` holds its parameter in [0,1]
  std::vector<double> t;  ///< seconds (motions: through their map u <-> t); empty = unknown
  /// Motions: the parameter u per row (NaN in a gap); else empty. A motion track with t but no u
  /// holds its parameter in t (as before issue 13) and is written with a u column only.
  std::vector<double> u;
  std::vector<std::int64_t> frame;  ///< source frame numbers; empty = unknown
  std::vector<std::optional<DualQuaternion>> poses;
  double fps = 0;      ///< 0 = unknown
  std::string source;  ///< where the data came from
  /// Number of poses present (not gaps).
  std::size_t present() const;
  /// The poses present, in order (gaps skipped).
  std::vector<DualQuaternion> presentPoses() const;
  /// The part's slug ("right-knee", "spine"), or "" when the part is not known.
  std::string partSlug() const;
  /// Set part (and kind, from the part) from a slug or name ("right-knee", "right hand",
  /// "right"); an unknown text leaves the part unknown and the kind as it was. True when known.
  bool setPart(std::string_view slugOrName);
};

/// The 33 body landmarks frame by frame, in the set's frame (W px or C m): what a TRC exported
/// from landmarks holds (issue 14). points[k][i] is landmark i (capture::pose::Index) of frame k,
/// std::nullopt where that frame did not place it (no pose, or no placement in C).
struct LandmarkTable {
  std::vector<double> t;
  std::vector<std::int64_t> frame;
  std::vector<std::array<std::optional<Vec3>, capture::pose::kCount>> points;
};

struct TrackSet {
  std::vector<PoseTrack> tracks;
  /// Landmark input without --parts: the 33 body landmarks of the captured segment.
  std::optional<LandmarkTable> body_landmarks;
  /// A landmark file as read (io::readTracks): its frames, not captured yet (no tracks; the
  /// caller captures them, io::captureTracks). Empty for every other input and once captured.
  std::vector<capture::LandmarkFrame> landmark_frames;
  int width = 640, height = 480;  ///< the image size of frame W
  std::string source;
  std::vector<std::string> notes;  ///< what reading assumed or converted (the CLI prints them)
  /// The frame of every pose: W (px) or the metric camera frame C (m) (capture/status.hpp).
  capture::PoseFrame frame = capture::PoseFrame::kPixels;
  /// kCamera: the intrinsics the poses were placed with (for width x height), when known.
  std::optional<capture::CameraIntrinsics> camera;
  /// The unit of the translations: "px" or "m".
  std::string_view unit() const { return capture::unitOf(frame); }
  /// A set with the same image size, source, frame and camera, and no tracks or notes.
  TrackSet emptyLike() const;
  /// The pose-distance radius R for this frame: 100 px in W, 0.1 m in C (design §3, issue 12).
  double distanceRadius() const;
};

/// The body part a slug or name denotes: a hand ("right-hand", "right hand", "right"), a joint
/// or a limb (capture::parseBodyPart); nullopt when unknown.
std::optional<capture::BodyPart> partFromText(std::string_view slugOrName);

/// The link between a part's continuous track and its key positions: the other track of the same
/// part (the key-position track of `continuous`, the continuous track of `keys`). Tracks whose
/// part is unknown (files that do not say it) are linked by name, "<name> key positions" to
/// "<name>", as the files that hold them write it. nullptr when there is none.
const PoseTrack* keyPositionsOf(const TrackSet& set, const PoseTrack& continuous);
const PoseTrack* continuousOf(const TrackSet& set, const PoseTrack& keys);

}  // namespace dqm::io
