// dqmotion io: JSON session files — everything needed to restore a session (design §1.6, §7).
//
// STORAGE: poses are 8 numbers in dqmotion's order (Q1, Q2, Q3, Q4, Q0_1, Q0_2, Q0_3, Q0_4; scalar
// last), in the fixed frame W (pixels, origin at the image centre, x right, y up, z toward the
// camera). Landmarks are MediaPipe's normalised image values (capture/landmarks.hpp).
//
// On disk (schema "dqmotion-session", schema_version 1; fields with defaults may be omitted):
//   { "schema": "dqmotion-session", "schema_version": 1, "created_by": "...",
//     "source": {"path": "...", "fps": 30, "width": 640, "height": 480},
//     "landmarks": {"file": "landmarks.jsonl"}            (a reference, relative to the session)
//               | {"frames": [ {"t", "frame", "width", "height",
//                               "pose": [[x,y,z,visibility] x33] | null,
//                               "left_hand": [[x,y,z] x21] | null, "right_hand": ... } ]},
//     "captures": [ {"name", "part": "right-hand", "kind": "hand|joint|limb",
//                    "space": "planar|spatial", "mode": "continuous|key-positions",
//                    "fps", "source", "metadata": {string: string},
//                    "samples": [ {"t", "frame", "status": "ok", "pose": [8] | null} ],
//                    "key_positions": [ {"t", "frame", "pose": [8]} ] } ],
//     "motions": [ {"name", "capture", "method": "screw|bezier|bspline|interpolate|fit",
//                   "degree", "parametrisation": "uniform|chord|centripetal",
//                   "control_points", "tolerance", "distance_radius", "samples"} ],
//     "view": {"white_background", "density_percent", "object_size_percent",
//              "layers": {"continuous", "key_positions", "trajectory", "frames", "object",
//                         "motions", "skeleton", "plots"},
//              "shown_motions": [names], "selected_pose",
//              "camera": {"target": [x,y,z], "distance", "yaw_deg", "pitch_deg", "fov_deg"}},
//     "mechanism": {"capture", "kind": "planar-four-bar|spherical-four-bar", "picked", "type",
//                   "phase", "animate"} (optional; issue 18) }
// Readers validate every field: a bad one throws ParseError(file, 0, "<JSON pointer>", message),
// e.g. field "/captures/0/samples/3/pose/2"; JSON syntax errors give the line number.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "dqm/capture/body_parts.hpp"
#include "dqm/capture/landmarks.hpp"
#include "dqm/capture/status.hpp"
#include "dqm/geometry/dual_quaternion.hpp"
#include "dqm/motion/motion.hpp"

namespace dqm::io {

inline constexpr int kSessionSchemaVersion = 1;
inline constexpr const char* kSessionSchema = "dqmotion-session";

struct SessionSource {
  std::string path;  ///< video/camera/landmark file the session came from ("" = none)
  double fps = 0;    ///< 0 = unknown
  int width = 0, height = 0;  ///< image size (frame W's pixels); 0 = unknown
  friend bool operator==(const SessionSource&, const SessionSource&) = default;
};

struct SessionSample {
  double t = 0;
  std::int64_t frame = 0;
  std::string status = "ok";             ///< capture::toString(FrameStatus) words
  std::optional<DualQuaternion> pose;  ///< present iff status == "ok"
  /// A designed motion's parameter u at this sample (its t through the motion's map u <-> t);
  /// written as "u" only when present (issue 13 item 8: sessions keep a motion's u and t). Last,
  /// so {t, frame, status, pose} initialises as before.
  std::optional<double> u;
};

struct SessionKeyPosition {
  double t = 0;
  std::int64_t frame = 0;
  DualQuaternion pose;
};

struct SessionCapture {
  std::string name;   ///< unique within the session, e.g. "right-hand", "table_3_1_planar"
  std::string part;   ///< body part slug ("right-hand", "left-knee", "spine") or "" if unknown
  capture::PartKind kind = capture::PartKind::kHand;  ///< "hand" | "joint" | "limb" in the file
  capture::Space space = capture::Space::kSpatial;    ///< "planar" | "spatial" in the file
  std::string mode = "continuous";  ///< continuous | key-positions
  double fps = 0;
  std::string source;
  std::map<std::string, std::string> metadata;
  std::vector<SessionSample> samples;
  std::vector<SessionKeyPosition> key_positions;
};

/// A named motion of one capture: the motion library's one specification (motion::MotionSpec)
/// and how many poses are drawn along it. The file holds the spec's fields under the keys
/// "method" (motion::toString(Method)), "degree", "parametrisation" (uniform | chord |
/// centripetal), "control_points" (fit_controls), "tolerance" (fit_tolerance) and
/// "distance_radius"; align_signs, clamp_degree, fit_smoothing and spec.samples are not stored
/// (they keep their defaults when read).
struct MotionDefinition {
  std::string name;     ///< unique within the session
  std::string capture;  ///< the capture whose key positions (fit: samples) it is designed from
  motion::MotionSpec spec;
  int samples = 101;  ///< poses drawn/exported along the motion
  friend bool operator==(const MotionDefinition&, const MotionDefinition&) = default;
};

/// The studio's view state (a plain struct; the GUI and the renderer map it onto their own).
struct ViewSettings {
  bool white_background = false;  ///< seed: black background, white on request
  int density_percent = 100;      ///< 1..100 (seed default 100)
  int object_size_percent = 70;   ///< 1..100 (seed default 70)
  struct Layers {
    bool continuous = true, key_positions = true, trajectory = true, frames = true,
         object = false, motions = true, skeleton = true, plots = false;
    friend bool operator==(const Layers&, const Layers&) = default;
  } layers;
  std::vector<std::string> shown_motions;  ///< names of motions drawn; empty = all
  int selected_pose = -1;                  ///< -1 = none
  struct Camera {
    Vec3 target = Vec3::Zero();  ///< W
    double distance = 700;       ///< px (the seed's hand view is at z = 700)
    double yaw_deg = 0, pitch_deg = 0;
    double fov_deg = 45;
    bool operator==(const Camera& o) const {
      return target == o.target && distance == o.distance && yaw_deg == o.yaw_deg &&
             pitch_deg == o.pitch_deg && fov_deg == o.fov_deg;
    }
  } camera;
  bool operator==(const ViewSettings& o) const {
    return white_background == o.white_background && density_percent == o.density_percent &&
           object_size_percent == o.object_size_percent && layers == o.layers &&
           shown_motions == o.shown_motions && selected_pose == o.selected_pose &&
           camera == o.camera;
  }
};

/// The studio's Mechanism section (issue 18 item 5): the four-bar synthesized from a capture's key
/// positions and the candidate picked. The linkage itself is not stored: it is synthesized again
/// from the capture's key positions when the session is opened (the synthesis is deterministic),
/// and `type` checks that the pick still names the same kind of candidate.
struct SessionMechanism {
  std::string capture;               ///< the capture whose key positions it was made from
  std::string kind;                  ///< "planar-four-bar" | "spherical-four-bar"
  int picked = 0;                    ///< the candidate's index in the ranked list (0 = the best)
  std::string type;                  ///< the picked candidate's type, e.g. "RRRR"
  double phase = 0;                  ///< the animation's phase in [0, 1)
  bool animate = true;
};

struct Session {
  int schema_version = kSessionSchemaVersion;
  std::string created_by = "dqmotion";
  SessionSource source;
  /// Landmarks: either a reference to a landmark JSONL file (relative to the session file, or
  /// absolute) or embedded frames; both empty = none.
  std::string landmark_file;
  std::vector<capture::LandmarkFrame> landmarks;
  std::vector<SessionCapture> captures;
  std::vector<MotionDefinition> motions;
  ViewSettings view;
  std::optional<SessionMechanism> mechanism;  ///< absent in sessions without one (and older ones)

  const SessionCapture* findCapture(const std::string& name) const;
};

/// Check cross-references and values (unique names, motions refer to existing captures, enum
/// words, ranges); throws std::invalid_argument naming the first problem.
void validateSession(const Session& s);

/// Serialise (validates first). Pretty-printed with 1-space indent when `pretty` (a sample, a key
/// position, a pose and a landmark point on one line each), else compact on one line. The text
/// is streamed as it is made (no JSON tree, no copy of the whole file in memory: issue 19
/// defect 8); numbers in io's shortest round-trip form (number_format.hpp), so write -> read is
/// exact. A non-finite number cannot be written (std::invalid_argument).
std::string formatSession(const Session& s, bool pretty = true);
void writeSession(std::ostream& out, const Session& s, bool pretty = true);
/// Through an io::AtomicFile: the file is whole or, on any failure, untouched.
void writeSession(const std::filesystem::path& path, const Session& s, bool pretty = true);

/// Parse and validate; `filename` names the file in errors (ParseError with the JSON pointer of
/// the bad field, or the line of a JSON syntax error).
Session parseSession(const std::string& text, const std::string& filename);
Session readSession(const std::filesystem::path& path);

/// True if the text is a JSON object whose "schema" is "dqmotion-session".
bool looksLikeSession(const std::string& head);

}  // namespace dqm::io
