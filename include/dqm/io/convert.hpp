// dqmotion io: one in-memory model of "poses over time for some body parts" that every file format
// reads into and writes from, so `dqmotion export IN -o OUT` converts between any two formats.
//
// STORAGE: poses are dual quaternions (Q1..Q4, Q0_1..Q0_4; scalar last) in the set's frame: W
// (pixels of the source image, origin at the image centre, x right, y up, z toward the camera) or
// the metric camera frame C (metres, origin at the camera, the same axes; TrackSet::frame).
// A track's pose is std::nullopt where that frame gave no pose (a gap; never invented).
//
// Reading (readTracks: the input read once, from a file, a pipe or "-" = stdin, within the limits
// of input.hpp; its format asked for (ConvertOptions::format) or from the content, formats.hpp):
//   pose CSV       one track per file (pose_csv.hpp), when that reader is built; a points table
//                  (`capture --points`) one joint track per part
//   paper table    one key-position track, converted into W as a seed import of what the seed app
//                  would have exported for it (seed_txt.hpp; image size from the options)
//   seed .txt      one track per body part (seed_txt.hpp), its assumptions in notes
//   OpenSim TRC    one joint track per marker (identity rotation, d = the marker), trc.hpp
//   session JSON   per capture: its samples (if any) and its key positions (a second track)
//   landmark JSONL read into its frames (TrackSet::landmark_frames), no tracks. Then
//                  captureTracks / tracksFromLandmarks capture them with the capture engine
//                  (captureSequence, CaptureSettings): the parts asked for
//                  (default: every joint, every limb and the right hand), in the space asked for,
//                  key positions detected too (one extra track per part that has any); spatial
//                  poses in the camera frame C when the landmarks carry world landmarks
//                  (io/camera_settings.hpp); one person only (the segment of
//                  capture::selectSegment); the quality report and the splits in the notes
// Writing (writeTracks, format from OUT's extension):
//   .csv   one file per track (OUT itself when there is one track, else OUT-<part>.csv)
//   .trc   from landmarks (body_landmarks): the 33 body landmarks under MediaPipe's snake_case
//          names; else every joint track's joint and every hand's frame origin, as a marker named
//          snake_case ("right_knee"; limbs are not markers: their ends are joints); tracks must
//          have the same number of frames. Missing = NaN (OpenSim's reader)
//   .mot / .sto  joint angles in degrees over time (capture/joint_angles.hpp, docs/joint_angles.md)
//          from the 33 body landmarks (body_landmarks), else from the joint tracks and marker
//          tracks named as landmarks; an angle whose landmarks the input never has is an error
//          naming them, and nothing is written
//   .glb / .gltf  glTF 2.0 (io/gltf.hpp): the 33 landmarks (else the joints) as an animated
//          skeleton, hand/limb tracks as animated frames, key positions as frames key_1..key_n,
//          each designed motion (PoseTrack::motion) as an animated object; metres, Y up
//   .txt   the seed app's format (kind from the tracks: joints, limbs or one hand)
//   (.trc, .txt and .mot take the captured tracks when there are any, else the designed motions,
//   else the key positions; leftOutBy names what each leaves out)
//   .json  a session holding every track as a capture
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dqm/capture/camera_model.hpp"
#include "dqm/capture/identity.hpp"
#include "dqm/capture/landmarks.hpp"
#include "dqm/capture/status.hpp"
#include "dqm/geometry/dual_quaternion.hpp"
#include "dqm/io/camera_settings.hpp"
#include "dqm/io/formats.hpp"
#include "dqm/io/input.hpp"
#include "dqm/io/mot.hpp"
#include "dqm/io/paper_tables.hpp"
#include "dqm/io/pose_csv.hpp"
#include "dqm/io/seed_txt.hpp"
#include "dqm/io/session.hpp"
#include "dqm/io/track.hpp"
#include "dqm/io/trc.hpp"

namespace dqm::capture {
struct Capture;
}

namespace dqm::io {

struct ConvertOptions {
  int width = 640, height = 480;  ///< image size for seed .txt and paper tables (not recorded there)
  SeedMode seed_mode = SeedMode::kAuto;
  /// TRC: metres in OpenSim's axes (Y up) by default (issue 14); for poses in W, mm/m need px_per_m.
  TrcUnits units = TrcUnits::kMetres;
  double px_per_m = kDefaultPxPerM;
  TrcAxes axes = TrcAxes::kOpenSim;
  std::string columns = "dq";  ///< pose CSV column set: dq | quat | euler | matrix
  /// The input's format (`--format`); Unknown = from the content, then the extension (input.hpp).
  FileFormat format = FileFormat::kUnknown;
  /// .mot/.sto output: the joint angles to write (column names; empty = every angle).
  std::vector<std::string> angles;
};

/// What the capture engine is asked for when landmark frames become tracks (captureTracks).
struct CaptureSettings {
  /// The capture space, and the parts to capture (slugs/names, all-joints/all-limbs; empty =
  /// every joint, every limb and the right hand).
  capture::Space space = capture::Space::kSpatial;
  std::vector<std::string> parts;
  /// The frame and camera of spatial capture (io/camera_settings.hpp), and which person's
  /// segment to keep where the tracker switched people (capture/identity.hpp).
  CameraSettings camera;
  capture::SegmentChoice segment;
};

/// Landmark frames captured (see the top): the parts asked for, their key positions, the body
/// landmarks, the quality report and the identity splits in the notes; `source` names them in
/// the notes and the files written. The studio exports its recordings' frames through it (issue
/// 14 item 6), as the CLI does.
TrackSet tracksFromLandmarks(const std::vector<capture::LandmarkFrame>& frames, const std::string& source,
                             const CaptureSettings& settings = {});
/// The tracks of what readTracks read: a landmark file's frames (TrackSet::landmark_frames)
/// captured with `settings` (tracksFromLandmarks; the reader's notes first); any other set's
/// tracks, those of settings.parts when given (selectParts; the capture space, camera and
/// segment do not apply). Reading and capturing are two steps: readers only read.
TrackSet captureTracks(TrackSet read, const CaptureSettings& settings = {});
/// Read any supported input once (readInput: a file, a pipe, a FIFO, "-" = stdin; format as in
/// options.format) and convert it into tracks; a landmark JSONL is read into its frames
/// (TrackSet::landmark_frames, no tracks): captureTracks captures them. Throws ParseError for bad files (and the input limits) and
/// std::invalid_argument for an unsupported format.
TrackSet readTracks(const std::filesystem::path& path, const ConvertOptions& options = {});
/// The same from an input already read (readInput); its text is released once parsed, so pass
/// it with std::move when it is not needed afterwards.
TrackSet tracksFromInput(InputText input, const ConvertOptions& options = {});
/// The files writeTracks(out, set) writes: `out`, or OUT-<part>.csv per track for several tracks
/// in a CSV.
std::vector<std::filesystem::path> outputPaths(const std::filesystem::path& out, const TrackSet& set);
/// Write to `out` in the format of its extension; returns the files written. Every file goes
/// through a temporary (io/atomic_file.hpp); several per-part CSVs are committed together, after
/// all are written, so a failure leaves every earlier file as it was.
/// The parts of an earlier CSV write of `out` that this one does not produce are removed
/// (io::PartsManifest) and, when `removed` is given, added to it.
/// Throws std::invalid_argument when the tracks do not fit that format.
std::vector<std::filesystem::path> writeTracks(const std::filesystem::path& out, const TrackSet& set,
                                               const ConvertOptions& options = {},
                                               std::vector<std::filesystem::path>* removed = nullptr);

/// What writeTracks(out, set) leaves out of `set`, one "'name' (why)" per track: a .trc or .mot
/// holds one stream of frames (the captured tracks; else the designed motions; else the key
/// positions) and a .trc no limbs and only tracks of its markers' number of frames; a seed .txt
/// one kind of part (the first track's) and one hand. Empty for the other formats (they hold all).
std::vector<std::string> leftOutBy(const std::filesystem::path& out, const TrackSet& set);

/// Keep only the tracks whose name, slug or part matches one of `parts` (case-insensitive;
/// ' ', '_' and '-' equivalent; all-joints / all-limbs / all-hands match by kind). Throws std::invalid_argument naming a part that matches nothing.
void selectParts(TrackSet& set, const std::vector<std::string>& parts);

// Conversions used by readTracks/writeTracks and by the CLI's run/demo.
TrackSet tracksFromPaperTable(const PaperTable& table, int width = 640, int height = 480);
TrackSet tracksFromSeed(const SeedFile& file, int width, int height);
TrackSet tracksFromTrc(const TrcFile& file);
/// A `capture --points` table (formats.hpp kPointsCsvHeader): one joint track per part, identity
/// rotation, d = the point, gaps where the row's x, y, z are empty. Throws ParseError.
TrackSet tracksFromPointsCsv(std::string_view text, const std::string& name);
/// One row of a points table: joint `part` (its slug) at a frame, its point, or (none) `status`
/// saying why not.
struct PointRow {
  double t = 0;
  std::int64_t frame = 0;
  std::string part;
  std::optional<Vec3> point;
  std::string status = "ok";
};
/// A points table's text: `metadata` as `#` lines (its comments, then its `key: value` entries,
/// as a pose CSV's), kPointsCsvHeader, then `rows` in their order. std::invalid_argument for a
/// header line with a line break, a cell with a comma, quote or line break, or a non-finite
/// number (what tracksFromPointsCsv refuses).
std::string formatPointsCsv(const PoseMetadata& metadata, const std::vector<PointRow>& rows);
TrackSet tracksFromSession(const Session& session);
/// Every track of a capture (gaps where a frame gave no pose), plus one key-position track per
/// track that has key positions ("<part> key positions").
TrackSet tracksFromCapture(const capture::Capture& capture, const std::string& source, double fps);
/// The way back: a capture holding every track that is not a designed motion (motions are
/// recomputed from their definitions), each key-position track joined to the track of its part.
/// A track without a part follows its name's joint or limb, else the right hand. `timed` (when
/// given): per track of the capture, whether its poses came with times (a paper table's do not:
/// their t is the row number, which is no time of the motion's).
capture::Capture captureFromTracks(const TrackSet& set, std::vector<bool>* timed = nullptr);
Session sessionFromTracks(const TrackSet& set);
TrcTrajectories trajectoriesFromTracks(const TrackSet& set);
SeedFile seedFileFromTracks(const TrackSet& set);
/// The 33 body landmarks per frame: set.body_landmarks, else built from the continuous joint
/// tracks (a joint's landmark) and tracks named as landmarks ("left_heel", e.g. a TRC's markers).
LandmarkTable landmarksFromTracks(const TrackSet& set);
/// Joint angles (degrees) per frame for `angles` (names; empty = all). Throws
/// std::invalid_argument naming each angle whose landmarks the input never has (and which), or an
/// unknown angle name.
MotTable jointAnglesFromTracks(const TrackSet& set, const std::vector<std::string>& angles = {});
/// A file-name-safe form of a track name ("right upper arm" -> "right-upper-arm").
std::string fileSlug(const std::string& name);

}  // namespace dqm::io
