// dqmotion capture: capture modes, the recorded capture, and the recorder that fills it from
// landmark frames (design §1.2-1.3, math §3.4, §4).
//
// Modes: the hand (right or left) continuous or key-position x planar or spatial (math §3.4);
// joints and limbs (any subset) continuous, key positions optional. Recording starts and stops by
// command or by the gesture circle (gesture.hpp). Every pose of a track is a unit dual quaternion
// in W (pixels of the capture's image, design §3) or, for a spatial capture with
// PoseFrame::kCamera, in the metric camera frame C (metres, camera_frame.hpp), sign-aligned to the previous pose of that track
// (Q_i . Q_{i-1} >= 0); key positions likewise among themselves. A frame that gives no pose for a
// track is recorded in that track's `marked` list with the reason; nothing is invented.
// A spatial hand's key positions are not the detector's mean pose but design §3's rule on the hand's
// recorded shape fitted to the pause's landmarks (hand_keys.hpp; made again from the whole
// recording's shape at the stop); every other key position is the detector's (key_positions.hpp).
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dqm/capture/body_parts.hpp"
#include "dqm/capture/camera_frame.hpp"
#include "dqm/capture/camera_model.hpp"
#include "dqm/capture/gesture.hpp"
#include "dqm/capture/hand_keys.hpp"
#include "dqm/capture/key_positions.hpp"
#include "dqm/capture/landmarks.hpp"
#include "dqm/capture/pose_filter.hpp"
#include "dqm/capture/status.hpp"

namespace dqm::capture {

enum class CaptureKind : std::uint8_t { kHand, kJoints, kLimbs };
std::string_view toString(CaptureKind k);  ///< "hand", "joints", "limbs"

struct CaptureMode {
  CaptureKind kind = CaptureKind::kHand;
  Space space = Space::kSpatial;
  /// Hand: key-position capture (true) or continuous (false). Joints/limbs: also detect key
  /// positions while recording. The continuous poses are kept in both cases.
  bool key_positions = false;
  /// Hand: exactly one hand part. Joints: joint parts. Limbs: limb parts. No duplicates.
  std::vector<BodyPart> parts;

  static CaptureMode hand(Hand h, Space s, bool key_positions = false);
  static CaptureMode joints(const std::vector<Joint>& j, Space s, bool key_positions = false);
  static CaptureMode limbs(const std::vector<Limb>& l, Space s, bool key_positions = false);
  /// Throws std::invalid_argument when parts do not fit the kind (or are empty / duplicated).
  void validate() const;
};
/// "spatial key-position capture, right hand", "planar limb capture: spine, left upper leg", ...
std::string describe(const CaptureMode& m);

/// A frame that gave no pose for a track, and why.
struct MarkedFrame {
  double t = 0;
  std::int64_t frame = 0;
  FrameStatus status = FrameStatus::kOk;
};

/// Everything captured for one body part.
struct Track {
  BodyPart part;
  std::vector<PoseSample> poses;          ///< current (edited) poses, time order
  std::vector<PoseSample> recorded;       ///< as recorded; "reset poses" restores it
  std::vector<PoseSample> key_positions;  ///< time order
  std::vector<MarkedFrame> marked;        ///< frames without a pose, time order
};

struct Capture {
  CaptureMode mode;
  PoseFrame frame = PoseFrame::kPixels;  ///< the frame of every pose (status.hpp)
  /// The intrinsics the poses were placed in C with (scaled to width x height); kCamera only.
  std::optional<CameraIntrinsics> camera;
  int width = 0, height = 0;  ///< the source image size (frame W: its pixels, design §3)
  double t_start = 0;         ///< time of the first recorded frame
  double t_stop = 0;          ///< time of the last recorded frame
  std::size_t frames = 0;     ///< frames recorded (after dropping the stop gesture's)
  std::vector<Track> tracks;  ///< one per mode.parts, same order

  const Track* find(const BodyPart& p) const;
  Track* find(const BodyPart& p);
};

enum class StartStop : std::uint8_t { kCommand, kGesture };

struct RecorderOptions {
  CaptureMode mode;
  StartStop control = StartStop::kCommand;
  GestureOptions gesture;
  KeyPositionOptions keys;  ///< joints use keys.point_threshold (Euclidean px), others the pose thresholds
  PoseOptions pose;
  /// kCamera: spatial poses in the metric camera frame C, placed by PnP of the frame's world
  /// landmarks with `camera` (scaled to the frames' image size; another aspect ratio throws
  /// std::invalid_argument at the first frame). Requires Space::kSpatial and `camera`. Frames
  /// without world landmarks, or whose PnP fails, mark their parts kMissingDepth. Key-position
  /// and smoothing thresholds are then in metres (KeyPositionOptions::metricDefaults()).
  PoseFrame frame = PoseFrame::kPixels;
  std::optional<CameraIntrinsics> camera;
  /// Live smoothing (One Euro filter, pose_filter.hpp) of every track's poses as they are
  /// recorded, before key-position detection; nullopt = none (the default).
  std::optional<PoseFilterOptions> smoothing;
};

/// One sample a push() added to the capture: a continuous pose or (key) a key position of track
/// `track`, as it stands in the capture after the push.
struct AddedSample {
  std::size_t track = 0;
  bool key = false;
  PoseSample sample;
};

/// What one push() did: its event, and every sample it added, in the order added (for each track
/// in turn: its pose, then the key position it completed), so that a caller keeping a copy (the
/// studio's crash journal) appends these instead of comparing the capture's sizes.
struct PushResult {
  GestureEvent event = GestureEvent::kNone;
  bool recorded = false;       ///< the frame was part of the recording
  std::size_t new_keys = 0;    ///< key positions taken at this frame (over all tracks)
  std::size_t dropped = 0;     ///< poses dropped as the stop gesture's (on kRecordingStopped)
  std::vector<AddedSample> added;  ///< at most one pose per track, and the keys it completed
};

class Recorder {
 public:
  /// Validates the mode and the key-position options (std::invalid_argument).
  explicit Recorder(RecorderOptions opt);

  /// Feed every frame, in time order, whether recording or not (the gesture needs them all).
  PushResult push(const LandmarkFrame& f);
  /// Start recording now (key/button); frames pushed from now on are recorded.
  void start(double t);
  /// Stop recording now; nothing is dropped.
  void stop(double t);
  /// Discard the capture and go back to idle.
  void reset();

  bool recording() const { return gesture_.recording(); }
  /// Seconds recorded: while recording, from its start to the last frame recorded (whether started
  /// by gesture or by command); once stopped, the recording's length.
  double elapsed() const;
  const GestureState& gestureState() const { return gesture_.state(); }
  GestureMachine& gesture() { return gesture_; }
  /// Detector state of track i (progress of the current pause, for the UI); nullptr without keys.
  const KeyPositionDetector* detector(std::size_t track) const;
  const Capture& capture() const { return capture_; }
  Capture& capture() { return capture_; }
  const RecorderOptions& options() const { return opt_; }

 private:
  void beginCapture(double t);
  void recordFrame(const LandmarkFrame& f, PushResult& r);
  std::size_t dropFrom(double t);
  RecorderOptions opt_;
  GestureMachine gesture_;
  Capture capture_;
  std::vector<KeyPositionDetector> detectors_;
  std::vector<PoseFilter> filters_;  ///< one per track with opt_.smoothing
  std::optional<CameraFramer> framer_;  ///< PoseFrame::kCamera
  std::vector<double> frame_times_;  ///< t of every recorded frame (for dropping the stop gesture)
  /// Spatial hand key positions from the pause's landmarks and the recorded shape (hand_keys.hpp):
  /// per track, the shape so far, the points of the frames of the last hold, and per key its
  /// pause and its pose as the detector gave it (kept when the shape test fails).
  struct HandKeyState {
    HandShapeMean shape;
    HandShapeMean world_shape;  ///< kCamera: the world landmarks' shape (handKeyInC)
    struct Frame {
      double t = 0;
      HandPoints21 raw = zeroHandPoints(), aligned = zeroHandPoints();  ///< the track's frame; the shape's gauge
      bool camera = false;        ///< kCamera: the fields below are set
      HandPoints21 world = zeroHandPoints(), world_aligned = zeroHandPoints();
      std::array<Eigen::Vector2d, hand::kCount> image;  ///< px (set with `camera`)
      bool depth_from_body = false;
      double wrist_z = 0;  ///< the wrist's z in C as placed
      RigidTransform pnp;  ///< the frame's own PnP (a seed)
    };
    std::deque<Frame> recent;  ///< oldest first
    struct Pause {
      PauseShape shape, world;
      bool camera = false;
      std::array<Eigen::Vector2d, hand::kCount> image;  ///< mean px (zeroed where it is summed)
      std::optional<double> wrist_z;                      ///< mean, when the depth came from the body
      RigidTransform seed;
    };
    std::vector<Pause> pauses;
    std::vector<PoseSample> detected;
  };
  std::optional<DualQuaternion> handKey(std::size_t track, const HandKeyState::Pause& p,
                                       const DualQuaternion& sign_of) const;
  std::vector<HandKeyState> hand_keys_;  ///< one per track (unused by other than spatial hands)
  bool handKeys(std::size_t track) const;
  void refineHandKeys();  ///< every key of every spatial hand track from the final shape
  bool started_ = false;
  bool have_last_t_ = false;
  double last_t_ = 0;
};

/// Offline capture of a whole landmark sequence: records every frame (command start at the first,
/// stop after the last) or, with control = kGesture, what the gesture circle selects.
Capture captureSequence(const std::vector<LandmarkFrame>& frames, const RecorderOptions& opt);

/// Offline (zero-lag) smoothing of a finished capture: every track's poses (and its `recorded`
/// copy) by forward-backward One Euro filtering (filterPosesOffline); with mode.key_positions the
/// key positions are detected again on the smoothed poses with `keys`.
void smoothCaptureOffline(Capture& c, const PoseFilterOptions& filter, const KeyPositionOptions& keys);

}  // namespace dqm::capture
