// dqmotion-studio: the views as functions of what they show. The 3D motion view, the live
// skeleton and its camera, the selection figure, the video overlay and the plots are computed
// here from the capture, the designed motions, the source's frames and the settings passed in;
// the controller only passes its state (controller.hpp), and tests can call them directly.
// Coordinates: the 3D views in the capture's frame (W px / C m, design §3); the selection figure in
// a unit square (u right, v down); the overlay in source-image pixels (x right, y down).
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "dqm/capture/body_parts.hpp"
#include "dqm/capture/capture.hpp"
#include "dqm/capture/landmarks.hpp"
#include "dqm/capture/recorder.hpp"
#include "dqm/render/camera.hpp"
#include "dqm/render/scene.hpp"
#include "motion_cache.hpp"

namespace dqm::studio {

/// "Type of Capture" (docs/seed_app.md "Control box"; mutually exclusive).
enum class CaptureType { kNone, kContinuous, kKeyPosition, kLimb, kJoint };
const char* toString(CaptureType t);

/// "Motion Properties" + density / object size sliders (docs/seed_app.md).
struct ViewProps {
  bool continuous = true, key_positions = true, trajectory = true, frames = true, object = false,
       white = false;
  int density = 100;     ///< 1..100 %
  int object_size = 70;   ///< 1..100 %
  bool selection_ui = true;  ///< skeleton pane: selection figure (true) or live 3D skeleton
};

/// The selection figure of the skeleton pane: joints as dots and limbs as segments in a unit
/// square (u right, v DOWN, like screen pixels), each clickable.
struct FigureItem {
  capture::BodyPart part;
  double u0, v0, u1, v1;  ///< a joint: u0 == u1, v0 == v1
  render::Rgb color;
  bool selected;
};

/// What the video pane overlays: landmarks in source pixels (top-left origin, y down), the
/// gesture circle and the countdown.
struct VideoOverlay {
  int width = 640, height = 480;
  std::vector<std::array<double, 2>> pose, left_hand, right_hand;
  bool show_circle = false;
  double cx = 0, cy = 0, r = 0;
  bool circle_armed = false;    ///< red while recording (a stop), green before
  std::string phase;           ///< gesture phase words
  double seconds_left = 0;      ///< countdown
  bool recording = false;
  std::vector<double> pose_visibility;  ///< per pose landmark (same order as pose), 0 ... 1
};

/// Plot data: per coordinate (x, y, z) of a track: captured (dashed) vs designed.
struct PlotLine {
  std::string label;
  render::Rgb color;
  bool dashed;
  std::vector<double> t;
  std::array<std::vector<double>, 4> v;  ///< x, y, z, rotation angle (deg)
};

/// The capture's part selection: its type and the joints / limbs chosen.
struct PartSelection {
  CaptureType type = CaptureType::kNone;
  const std::set<capture::Joint>& joints;
  const std::set<capture::Limb>& limbs;
};

namespace views {

/// A part's color in the views: the hand's continuous color, else the part's own (capture).
render::Rgb partColor(const capture::BodyPart& p);
/// The mean length of track `track`'s limb over (at most 200 of) `frames` (C: from the world
/// landmarks, metres; W: pixels, planar without z); 0 when the track is not a limb.
double limbLength(const capture::Capture& c, std::size_t track, const std::vector<capture::LandmarkFrame>& frames);
/// The 3D motion view: each track's continuous poses and key positions (as `view` shows them), and
/// every designed motion; `limbs` per track (views::limbLength); the selected pose of the active track.
render::Scene motionScene(const capture::Capture* c, const std::vector<DesignedMotion>& motions, const ViewProps& view,
                          std::size_t activeTrack, int selectedPose, const std::vector<double>& limbs);
/// The live 3D skeleton of frame `f` (none: empty) and the trails of the tracked parts over the
/// last 600 frames `seen`.
render::Scene skeletonScene(const capture::LandmarkFrame* f, const std::vector<capture::LandmarkFrame>& seen,
                            const PartSelection& sel, bool white);
render::OrbitCamera skeletonCamera(const capture::LandmarkFrame* f, double aspect);
std::vector<FigureItem> selectionFigure(const PartSelection& sel);
/// The part of the selection figure nearest (u, v) within `radius`: a joint (joint capture) or a
/// limb (limb capture); none for other types.
std::optional<capture::BodyPart> figurePartAt(CaptureType type, double u, double v, double radius);
/// What the video pane draws over frame `f` (none: only the size 640 x 480), with the gesture's
/// circle and countdown of `rec` (none: idle).
VideoOverlay videoOverlay(const capture::LandmarkFrame* f, const capture::Recorder* rec);
/// Track `t` (index `track`): its captured poses, key positions and designed motions, the motions
/// over the captured time span.
std::vector<PlotLine> plotLines(const capture::Track* t, std::size_t track, const std::vector<DesignedMotion>& motions);

}  // namespace views
}  // namespace dqm::studio
