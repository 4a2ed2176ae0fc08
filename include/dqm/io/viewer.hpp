// dqmotion io: the data and the page of `dqmotion view` — one self-contained HTML file that shows
// tracks, key positions, designed motions and the body skeleton in three.js (issue 15 item 1;
// docs/viewer.md).
//
// STORAGE in the JSON block (schema "dqmotion-viewer", version 1):
//   times "t" in seconds (null for a track whose data has no times, timesKnown: a paper table's key
//   positions and the motions designed from them; the page then plays their parameter u = k/(N-1));
//   positions in the data's units (frame W: px, frame C: m: TrackSet::unit());
//   "poses": dual quaternions as 8 numbers (Q1..Q4, Q0_1..Q0_4), scalar LAST (design §3), null in a gap;
//   "p": each pose's translation d (math (2.8)) and "r": its rotation as a unit quaternion
//   (x, y, z, w; scalar last), computed here so the page does no dual-quaternion algebra;
//   "skeleton": the 33 MediaPipe body landmarks per frame ([x, y, z] or null), when known.
//   Strings have '<', '>' and '&' escaped (\u003c ...), so the block can sit in a <script> element.
//
//   { "schema": "dqmotion-viewer", "version": 1, "title": "...", "frame": "pixels|camera|mixed",
//     "unit": "px|m|mixed", "problems": ["..."],
//     "inputs": [ { "name", "source", "frame", "unit", "width", "height", "notes": [..],
//        "tracks": [ { "name", "part", "kind", "space", "what", "key_positions", "motion",
//                      "color": [r, g, b], "length": L | null, "t": [..] | null, "u": [..]?,
//                      "poses": [..], "p": [..], "r": [..] } ],
//        "skeleton": null | { "t": [..], "points": [ [ [x,y,z] | null  x33 ] ] } } ] }
#pragma once

#include <array>
#include <string>
#include <vector>

#include "dqm/io/convert.hpp"

namespace dqm::io {

/// One input of the viewer: a file's tracks under the name the legend shows.
struct ViewerInput {
  std::string name;  ///< e.g. the file name "session.json"
  TrackSet set;
};

/// What makes these inputs not comparable in one view: tracks in different frames (W px and C m).
/// Empty when every input is in the same frame. Each entry names the inputs and their units.
std::vector<std::string> viewerProblems(const std::vector<ViewerInput>& inputs);

/// Display color of a track (RGB 0..255): a designed motion by its method (docs/seed_app.md: screw
/// 102,102,0; Bézier red; B-spline approximation green; interpolation 153,76,0, lighter for the
/// chord and centripetal variants; the fit purple); a captured or key-position track by its body
/// part (capture/body_parts.hpp; hands the continuous-motion blue).
std::array<int, 3> viewerColor(const PoseTrack& track);

/// A limb track's length in the set's units: the median over frames of |child - parent| of its
/// landmarks (capture/body_parts.hpp) in set.body_landmarks; 0 when unknown (not a limb, no
/// landmarks).
double limbLength(const TrackSet& set, const PoseTrack& track);

/// True when the track's t holds seconds: one per pose, and not the row numbers 0, 1, 2, ... (with
/// frames 0, 1, 2, ... and no rate) that a session holds for a track that had no times.
bool timesKnown(const PoseTrack& track);

/// The JSON block (see the top of this file). Non-finite numbers are written as null.
std::string viewerJson(const std::vector<ViewerInput>& inputs, const std::string& title);

/// The parts of the page: the HTML template (holding the markers below once each), the page's
/// module script, three.js's ES module build and its OrbitControls module.
struct ViewerAssets {
  std::string page;            ///< data/viewer/viewer.html
  std::string script;          ///< data/viewer/viewer.js
  std::string three;           ///< three's build/three.module.min.js
  std::string orbit_controls;  ///< three's examples/jsm/controls/OrbitControls.js
};

/// Markers in the template, replaced by viewerPage.
inline constexpr const char* kViewerImportMapMarker = "/*DQM_IMPORT_MAP*/";
inline constexpr const char* kViewerDataMarker = "/*DQM_DATA*/";
inline constexpr const char* kViewerScriptMarker = "/*DQM_SCRIPT*/";
inline constexpr const char* kViewerTitleMarker = "DQM_TITLE";

/// The self-contained page: the import map maps "three" and "three/addons/OrbitControls.js" to
/// data: URLs (base64) of the modules, the JSON goes into a <script type="application/json">,
/// the script into a <script type="module">. Throws std::invalid_argument when the template lacks
/// a marker or the script holds "</script" (it could not be inlined).
std::string viewerPage(const ViewerAssets& assets, const std::string& json, const std::string& title);

/// RFC 4648 base64 (with '=' padding).
std::string base64(const std::string& bytes);

}  // namespace dqm::io
