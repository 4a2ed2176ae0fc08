// dqmotion-studio: the application state and every user action, without a window (design §1.5,
// §2: "the GUI holds its state in a plain controller object that tests drive without a window").
//
// The ImGui shell (main.cpp) only draws what the controller says and calls its actions; scripts
// (--script) and tests call the same actions through runAction(). Poses are dual quaternions in W
// (design §3, storage Q1..Q4, Q0_1..Q0_4); the capture engine records them, the motion engine
// designs motions from the key positions (fit: from the continuous poses), io reads and writes
// every file, render draws them. While recording, every landmark frame, pose and key position is
// also appended to a crash journal (io/journal.hpp) that a later Controller offers to recover.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "dqm/capture/camera_frame.hpp"
#include "dqm/capture/camera_model.hpp"
#include "dqm/capture/capture.hpp"
#include "dqm/capture/identity.hpp"
#include "dqm/motion/motion.hpp"
#include "dqm/render/camera.hpp"
#include "dqm/render/image.hpp"
#include "dqm/render/scene.hpp"
#include "depth_meter.hpp"
#include "mechanism.hpp"
#include "motion_cache.hpp"
#include "playback.hpp"
#include "recording_journal.hpp"
#include "recording_session.hpp"
#include "script_actions.hpp"
#include "views.hpp"

namespace dqm::io {
class JournalWriter;
struct PoseTrack;
struct Session;
struct SessionMechanism;
}

namespace dqm::studio {

/// The frame of spatial capture (issue 12 item 2; docs/camera_frame.md): the metric camera frame C
/// (metres, origin at the camera, x right, y up, z toward the viewer: the subject has z < 0) or
/// design §3's W (source-image pixels with MediaPipe's relative depth). Auto: C when the source's
/// frames carry world landmarks (a live camera or video the studio tracks itself always does; a
/// landmark file written before they existed does not, and falls back to W with a note). Planar
/// capture is always in W.
enum class FrameSetting { kAuto, kCamera, kPixels };
const char* toString(FrameSetting f);  ///< "auto", "camera", "pixels"
std::optional<FrameSetting> parseFrameSetting(const std::string& s);

/// The frame (and intrinsics) a recording started now would use.
struct FramePlan {
  capture::PoseFrame frame = capture::PoseFrame::kPixels;
  std::optional<capture::CameraIntrinsics> camera;  ///< kCamera: for the source's image size
  std::string note;     ///< why Auto chose pixels ("" when it did not)
  std::string problem;  ///< why the chosen frame cannot be used ("" = it can): recording refuses
};


class Controller {
 public:
  Controller();
  ~Controller();

  // ---- inputs -------------------------------------------------------------------------------
  /// Load a landmark JSON Lines file as the source (replaces any previous source).
  void loadLandmarks(const std::filesystem::path& path);
  /// Use these frames as the source (tests, the tracker's output).
  void setLandmarks(std::vector<capture::LandmarkFrame> frames, std::string source);
  /// A live frame (tracker thread -> UI thread): becomes the current frame and is recorded when
  /// recording (and then journaled). Returns whether it was part of the recording.
  bool pushFrame(const capture::LandmarkFrame& f);
  /// A live source (camera / video, tracked by the shell) replaces the landmark source: `name`
  /// is what the status line, the journal and the exports call it ("camera 0", "vtest.avi").
  void setLiveSource(std::string name, double fps = 0);
  bool liveSource() const { return play_.live(); }
  void setLiveFps(double fps) { play_.setLiveFps(fps); }
  /// Called with every frame that becomes part of the recording (the shell's --trace).
  std::function<void(const capture::LandmarkFrame&)> frame_recorded;
  /// The shell's one-line state of the live source (state, position, fps); the status line shows
  /// it instead of the landmark source's.
  std::string live_status;
  /// Advance the landmark source by n frames (play); returns frames consumed.
  std::size_t advance(std::size_t n);
  void setPlaying(bool p) { play_.setPlaying(p); }
  bool playing() const { return play_.playing(); }
  void setLoop(bool l) { play_.setLoop(l); }
  bool loop() const { return play_.loop(); }
  /// Rewind the landmark source to its first frame.
  void rewind();
  std::size_t sourceFrames() const { return play_.frames().size(); }
  std::size_t cursor() const { return play_.cursor(); }
  const capture::LandmarkFrame* currentFrame() const { return play_.current(); }
  const std::string& sourceName() const { return play_.name(); }
  double sourceFps() const { return play_.fps(); }

  /// Import any file io reads (pose CSV, paper table, seed .txt, session, TRC, landmark JSONL):
  /// its tracks become the capture (key-position tracks attach to their part). A landmark file is
  /// loaded as the source instead.
  void importFile(const std::filesystem::path& path);

  // ---- type of capture -----------------------------------------------------------------------
  void setCaptureType(CaptureType t);
  CaptureType captureType() const { return type_; }
  void setSpace(capture::Space s);
  std::optional<capture::Space> space() const { return space_; }
  void toggleJoint(capture::Joint j);
  void toggleLimb(capture::Limb l);
  bool jointSelected(capture::Joint j) const { return joints_.count(j) != 0; }
  bool limbSelected(capture::Limb l) const { return limbs_.count(l) != 0; }
  /// Type, planar/spatial and (limb/joint) a body part chosen, not already recording.
  bool canStartRecording() const;
  std::string whyCannotRecord() const;
  /// Start recording: by gesture (the circle is shown and the gesture starts it) or at once.
  void startRecording(bool byGesture);
  void stopRecording();
  bool recording() const;
  bool waitingForGesture() const;
  /// Record the whole landmark source: start, play every remaining frame, stop.
  void recordAll();

  // ---- the frame of spatial capture and the camera (issue 12 items 1, 2, 8) ------------------
  void setFrameSetting(FrameSetting f);
  FrameSetting frameSetting() const { return frame_setting_; }
  /// Horizontal field of view, degrees in (0, 180) (else std::invalid_argument); replaces a
  /// loaded calibration.
  void setFov(double deg);
  double fov() const { return fov_; }
  bool fovGiven() const { return fov_given_; }
  /// Loads a calibration file (io/calibration_file.hpp, from `dqmotion calibrate`). Throws
  /// io::ParseError for a malformed file, or (when the source's image size is known) for one made
  /// for another aspect ratio; the settings are then unchanged.
  void loadCalibration(const std::filesystem::path& path);
  void clearCalibration();
  const std::filesystem::path& calibrationPath() const { return calibration_path_; }
  /// The intrinsics for images of width x height: the calibration's (scaled; another aspect
  /// ratio throws io::ParseError) or the field of view's.
  capture::CameraIntrinsics intrinsicsFor(int width, int height) const;
  /// What a recording started now would use (type, space, source and the settings above).
  FramePlan framePlan() const;
  /// One live smoothing switch (One Euro, capture/pose_filter.hpp): metric defaults in C, pixel
  /// defaults in W.
  void setSmoothing(bool on);
  bool smoothing() const { return smoothing_; }
  /// The frame of what the 3D view and the plots show (the capture being recorded or the last
  /// one), and its unit: "m" in C, "px" in W.
  capture::PoseFrame shownFrame() const;
  std::string units() const;

  // ---- the live depth readout and the quality report (issue 12 items 6, 7, 8) ----------------
  /// One per captured part (hand capture: the right hand; joints / limbs: the selected ones),
  /// updated with every frame the source delivers; empty before the first frame.
  const std::vector<DepthReadout>& depthReadout() const { return depth_.readout(); }
  /// "depth right hand 0.612 m (noise 0.0031 m over 1 s)" per part, "; " between parts.
  std::string depthLine() const { return depth_.line(); }
  /// The quality report of the last recording (capture::describe(assessCapture)), warnings last.
  const std::vector<std::string>& qualityReport() const { return quality_; }
  /// Where the tracker switched people during the last recording (capture::findIdentitySplits).
  const std::vector<capture::IdentitySplit>& identitySplits() const { return splits_; }

  // ---- the segments of the last recording (issue 12 item 6: one person, never two) ----------
  // segments.cpp. The identity splits cut a recording into segments; the capture (and so every
  // design, plot and export) holds the chosen one, recorded again from its own frames only, so no
  // key position, smoothing filter or PnP seed crosses a split; or, chosen explicitly, all of them
  // joined as they were recorded (the CLI's --segment all). After a recording: the longest, as
  // the CLI's default.
  struct Segment {
    std::size_t number = 0;                      ///< 1-based
    std::size_t frames = 0;                      ///< recorded frames in it
    std::int64_t first_frame = 0, last_frame = 0;  ///< source frame numbers of its first and last
    double t0 = 0, t1 = 0;                       ///< s, its first and last frame's time
    double duration() const { return t1 - t0; }  ///< s, first to last frame
  };
  /// The last recording's segments (one when nobody switched); empty when the capture is not a
  /// recording of this controller (none yet, an import, a session, a recovered journal).
  const std::vector<Segment>& segments() const;
  const capture::SegmentChoice& segmentChoice() const { return seg_.choice; }
  /// The number of the segment the capture holds (1-based); 0 when it holds all of them joined
  /// or when there are no segments.
  std::size_t shownSegment() const;
  /// "2 of 3 (longest): frames 237 to 509, 273 of 795 frames" (capture::SegmentSelection);
  /// "" without segments.
  std::string segmentDescription() const;
  /// One line per segment for the capture pane and print-segments: "segment 2: frames 200 to 359
  /// (160 frames), t 6.667 to 11.967 s, 5.300 s (shown)".
  std::vector<std::string> segmentLines() const;
  /// The capture becomes the chosen segment (a new capture: its edits are replaced, as after a
  /// recording). Throws std::invalid_argument while recording, without segments, or for a number
  /// beyond them; the capture is then unchanged.
  void chooseSegment(const capture::SegmentChoice& choice);

  // ---- the capture and its editing (row under the 3D view) -----------------------------------
  const capture::Capture* capture() const { return capture_.get(); }
  std::size_t trackCount() const;
  std::size_t activeTrack() const { return track_; }
  void setActiveTrack(std::size_t t);
  std::size_t poseCount() const;  ///< continuous poses of the active track
  std::size_t keyCount() const;   ///< key positions of the active track
  int selectedPose() const { return selected_; }
  void setSelectedPose(int i);  ///< clamped to [0, poseCount-1]; -1 = none
  void selectPose();            ///< "Select": the selected pose becomes a key position (all tracks)
  void deletePose();            ///< "Delete": remove it from the continuous capture (all tracks)
  void selectPositions();       ///< "Select Positions": every density-th pose
  void resetKeyPositions();
  void resetContinuous();
  bool undo();
  bool canUndo() const;

  // ---- motions -------------------------------------------------------------------------------
  /// Editable (the UI binds its widgets to it); motions() notices any change.
  MotionChoice& motionChoice(MotionType t) { return choices_[static_cast<int>(t)]; }
  const MotionChoice& motionChoice(MotionType t) const { return choices_[static_cast<int>(t)]; }
  void setMotion(MotionType t, bool enabled, int degree = 3,
                 motion::Parametrization p = motion::Parametrization::kUniform);
  /// The designed motions (recomputed when key positions or parameters changed).
  const std::vector<DesignedMotion>& motions() const;
  int samples_per_motion = 101;  ///< kMinSamples ... kMaxSamples (the `samples` action, the UI)
  static constexpr int kMinSamples = 2, kMaxSamples = 100000;

  // ---- view ----------------------------------------------------------------------------------
  ViewProps view;
  render::OrbitCamera camera;
  /// "Reset To Original Position": frame everything in the chosen view.
  void resetView(render::View v = render::View::kFront, double aspect = 4.0 / 3.0);
  /// The 3D motion view.
  render::Scene motionScene() const;
  /// The live 3D skeleton (current landmark frame) with trajectories of the tracked parts.
  render::Scene skeletonScene() const;
  render::OrbitCamera skeletonCamera(double aspect) const;
  std::vector<FigureItem> selectionFigure() const;
  /// Click on the selection figure at (u, v) in the unit square: toggles the nearest joint (limb
  /// capture: limb) within `radius`; returns the part toggled.
  std::optional<capture::BodyPart> clickFigure(double u, double v, double radius = 0.04);
  VideoOverlay videoOverlay() const;
  using PlotLine = studio::PlotLine;
  std::vector<PlotLine> plotLines() const;
  /// Whether the plotted track's t is time in seconds; false for an imported track without times
  /// (a paper table: t is its row number, and the plot's axis says so).
  bool plotInSeconds() const;

  // ---- files ---------------------------------------------------------------------------------
  /// Export in the format of the extension (design §7: .csv .json .txt .trc); returns files written.
  std::vector<std::filesystem::path> exportKeyPositions(const std::filesystem::path& out) const;
  /// Writes the captured poses; a recovered recording's kept journal is then removed (it is safe).
  std::vector<std::filesystem::path> exportCaptured(const std::filesystem::path& out);
  /// "wrote A, B": the message for the files an export wrote (one per body part when several).
  static std::string wroteFiles(const std::vector<std::filesystem::path>& files);
  /// What an export of the capture must add about its frame: "" in W; in C that the poses are in
  /// metres, with the camera, because io's writers have no frame field yet and their header lines
  /// (pose CSV "frame"/"units", TRC units, sessions) describe W in px.
  std::string exportNote() const;
  std::vector<std::filesystem::path> exportMotion(MotionType t, const std::filesystem::path& out) const;
  /// The capture, its key positions and every designed motion (each an animated object) as one
  /// glTF scene (.glb/.gltf, io/gltf.hpp; docs/exports.md), in the capture's frame and units.
  std::vector<std::filesystem::path> exportScene(const std::filesystem::path& out) const;
  /// The body (issue 14 item 6; export_body.cpp) in the format of the extension: .bvh (the
  /// skeleton, io/bvh.hpp), .trc (the 33 body landmarks), .mot / .sto (joint angles `angles`,
  /// empty = all; docs/joint_angles.md), from bodyFrames() through the same io functions and
  /// options as `dqmotion export LANDMARKS -o OUT` with the studio's frame settings (--frame,
  /// --calibration, --fov): camera frame C in metres by default. Throws std::invalid_argument
  /// naming what is missing (no frames, no body landmarks, BVH in W, an angle's landmarks), and
  /// then writes nothing (every writer is atomic).
  std::vector<std::filesystem::path> exportBody(const std::filesystem::path& out,
                                                const std::vector<std::string>& angles = {});
  /// The landmark frames the body exports use: the last recording's (kept with its capture, with
  /// their world landmarks; a recovered recording's from its journal), else the landmark source's.
  const std::vector<capture::LandmarkFrame>& bodyFrames() const;
  /// "the last recording (N frames)" / "the landmark source (N frames)" / "" (none).
  std::string bodyFramesSource() const;
  /// "Download Video": the skeleton / 3D view rendered frame by frame (headless) to MP4.
  void exportViewVideo(const std::filesystem::path& out, int width = 640, int height = 480) const;
  /// Saves the session; a recovered recording's kept journal is then removed (it is safe).
  void saveSession(const std::filesystem::path& path);
  void openSession(const std::filesystem::path& path);

  // ---- the crash-safe recording journal (design §6, io/journal.hpp) ---------------------------
  /// Where the studio keeps the journal of the recording in progress, by this rule:
  ///   1. $DQM_STUDIO_JOURNAL (a file path), when set and not empty;
  ///   2. else $XDG_STATE_HOME/dqmotion/recording.dqj, when XDG_STATE_HOME is an absolute path;
  ///   3. else $HOME/.local/state/dqmotion/recording.dqj (the XDG default for state);
  ///   4. else <temp dir>/dqmotion-<uid>/recording.dqj.
  static std::filesystem::path defaultJournalPath();
  /// Journal recordings to `path` ("" = no journal, the default of a Controller). Looks for an
  /// unfinished recording left there (pendingRecovery()). Not while recording.
  void setJournalPath(std::filesystem::path path);
  const std::filesystem::path& journalPath() const { return recording_.journal().path(); }
  /// True while a recording is being journaled.
  bool journaling() const { return recording_.journal().writing(); }
  /// Writes what is buffered to the journal and fdatasyncs it (a crash after this loses nothing).
  /// A failure (disk full) ends the journal and says so in the message; it does not throw.
  void syncJournal();
  /// A journal the studio did not finish: a crash, a kill, or a quit while recording (a recording
  /// stopped normally removes its journal).
  using Recovery = RecordingJournal::Recovery;
  const std::optional<Recovery>& pendingRecovery() const { return recording_.journal().pending(); }
  /// Rebuilds the capture from the journal: its landmark frames pushed through a recorder made
  /// with the journaled settings (type, planar/spatial, parts, start), stopped after the last
  /// frame. The journal is KEPT until the recovered capture is safe (saveSession, exportCaptured
  /// or discardRecovery): a second crash before that recovers it again. A damaged journal (a
  /// record failing its check, data after it) is kept as `<journal>.damaged[-N]` and its good
  /// prefix becomes the journal; the message says what was recovered and what was not. Throws
  /// std::invalid_argument when there is none.
  void recover();
  /// Removes the unfinished journal without recovering it, or, after recover(), the journal kept
  /// for the recovered capture (the user gives it up).
  void discardRecovery();
  /// The journal kept for a recovered capture that is not saved yet (empty: none).
  const std::filesystem::path& keptJournal() const { return recording_.journal().kept(); }

  // ---- scripting -----------------------------------------------------------------------------
  /// One action of the script language (see scriptHelp()); throws std::invalid_argument for an
  /// unknown action or bad arguments, io::ParseError for bad files.
  void runAction(const std::string& line);
  /// The language's one table of actions: the controller's (controller_script.cpp), to which the
  /// shell adds its own (screenshot, wait, quit, the live source's) and in front of whose
  /// playback it puts its live source's.
  ScriptActions& scriptActions() { return actions_; }
  static const char* scriptHelp();

  // ---- status --------------------------------------------------------------------------------
  std::string statusLine() const;
  const std::string& message() const { return message_; }
  void setMessage(std::string m) { message_ = std::move(m); }
  /// Measured fps of the camera / tracker (set by the shell).
  double camera_fps = 0, tracker_fps = 0;
  /// Renders one picture of the 3D view for the video export (set by the shell: its window's own
  /// GL context and an offscreen framebuffer, since a second, headless EGL context cannot be made
  /// current beside a GLX window). Unset (tests without a window): a headless OffscreenRenderer.
  std::function<render::Image(const render::Scene&, const render::OrbitCamera&, int, int)> render_view;

  // ---- Mechanism section (issue 18 item 5; mechanism_actions.cpp) -----------------------------
  Mechanism mechanism;
  /// A four-bar from the active track's key positions (planar or spherical by their space).
  void synthesizeMechanism();
  /// Candidate i (0-based) becomes the one shown and animated.
  void pickMechanism(std::size_t i);

 private:
  void addScriptActions();  // controller_script.cpp: these five
  void addInputActions();
  void addRecordingActions();
  void addMotionActions();
  void addViewActions();
  void addFileActions();
  ScriptActions actions_;
  bool runMechanismAction(const std::vector<std::string>& words);
  void addMechanismToScene(render::Scene& s) const;
  std::optional<io::SessionMechanism> mechanismForSession(const io::Session& s) const;
  void restoreMechanism(const io::Session& s);
  void restoreMechanismFrom(const io::SessionMechanism& m);
  /// `timed`: per track, whether its poses have times (empty: all have; see timed_).
  void newCapture(capture::Capture c, std::vector<bool> timed = {});
  /// The recorder's options for the chosen type, space and parts, in `frame` (with `intrinsics`
  /// in C: the thresholds in metres) and the smoothing setting.
  capture::RecorderOptions recorderOptions(bool byGesture, capture::PoseFrame frame,
                                           const std::optional<capture::CameraIntrinsics>& intrinsics) const;
  /// The capture drawn and edited: the recording's so far while recording, else the last one.
  const capture::Capture* shownCapture() const;
  /// A designed motion as the io track its exports write (u, t in seconds when timed).
  io::PoseTrack motionTrack(const DesignedMotion& m) const;
  /// The recording stopped (command or gesture): the capture, its quality report and splits.
  void finishRecording(FinishedRecording done, const std::string& how);
  void updateDepth(const capture::LandmarkFrame& f);
  std::vector<capture::BodyPart> readoutParts() const;
  void resetDepth();
  /// What the journal of a recording started now with `options` says of it.
  io::JournalMeta journalMeta(const capture::RecorderOptions& options, double startT) const;
  std::vector<capture::BodyPart> chosenParts() const;
  capture::Track* activeTrackPtr();
  const capture::Track* activeTrackPtr() const;
  /// Each track's limb length for the 3D view (views::limb_length; 0 for a track not a limb).
  std::vector<double> limbLengths() const;

  Playback play_;

  CaptureType type_ = CaptureType::kNone;
  std::optional<capture::Space> space_;
  std::set<capture::Joint> joints_;
  std::set<capture::Limb> limbs_;
  std::unique_ptr<capture::Capture> capture_;
  /// Per track of an imported capture_: its poses came with times (a paper table's did not; their
  /// t is the row number, so its motions get u only). Empty: every track is timed.
  std::vector<bool> timed_;
  std::unique_ptr<capture::CaptureEditor> editor_;
  std::size_t track_ = 0;
  int selected_ = -1;

  MotionChoices choices_{};
  mutable MotionCache motion_cache_;
  std::size_t edits_ = 0;  ///< bumps on every change of the capture

  std::string message_;

  /// The recording in progress (recorder, journal, the frames it recorded).
  RecordingSession recording_;

  // The frame of spatial capture and the camera.
  FrameSetting frame_setting_ = FrameSetting::kAuto;
  double fov_ = capture::kDefaultHorizontalFovDeg;
  bool fov_given_ = false;
  std::filesystem::path calibration_path_;
  std::optional<capture::CameraIntrinsics> calibration_;  ///< as loaded (its own image size)
  bool smoothing_ = false;
  std::vector<std::string> quality_;
  std::vector<capture::IdentitySplit> splits_;
  /// The last recording's segments (segments.cpp): its frames (with world landmarks, kept only
  /// when it has splits) and options, to record a segment again; the whole capture as recorded.
  struct SegmentState {
    std::size_t capture = 0;  ///< capture_serial_ of the capture it belongs to (0 = none)
    std::vector<capture::LandmarkFrame> frames;
    capture::RecorderOptions options;
    capture::Capture whole;
    std::size_t read = 0;  ///< frames of the whole recording
    std::vector<Segment> list;
    capture::SegmentChoice choice;
    capture::SegmentSelection selection;
  };
  SegmentState seg_;
  std::size_t capture_serial_ = 0;  ///< bumps with every newCapture
  /// At the stop (or a recovery): keeps the segments of what was recorded (its frames, splits and
  /// options), makes the default segment the capture and assesses it.
  void keepSegments(FinishedRecording done);
  /// The capture from the segment `choice` picks, and its quality report.
  void showSegment(const capture::SegmentChoice& choice);
  bool runSegmentAction(const std::vector<std::string>& words);
  DepthMeter depth_;  ///< the live depth readout of the parts a recording would capture
  bool depth_skip_ = false;  ///< advance() skips the readout for frames long before its last
  /// The body exports (export_body.cpp): the frames of the capture's recording, whole (world
  /// landmarks too) and every segment's (empty when the capture is not a recording).
  std::vector<capture::LandmarkFrame> capture_body_;
  std::string capture_body_source_;  ///< the source the recording's frames came from
};

}  // namespace dqm::studio
