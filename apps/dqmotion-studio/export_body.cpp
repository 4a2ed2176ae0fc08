// dqmotion-studio: the body exports (issue 14 item 6): BVH (.bvh), OpenSim joint angles
// (.mot/.sto) and the TRC of the 33 body landmarks, from the landmark frames of the studio's last
// recording (camera or video, kept with its capture) or, without one, of the landmark file it has
// open. The frames go through the same io functions as `dqmotion export LANDMARKS -o OUT`
// (io::tracksFromLandmarks, io::writeTracks, io::bodyBvh + io::writeBvh), with the studio's
// frame settings as the CLI's --frame / --calibration / --fov, so both write the same bytes.
#include <algorithm>
#include <stdexcept>
#include <system_error>

#include "controller.hpp"
#include "dqm/io/bvh.hpp"
#include "dqm/io/convert.hpp"
#include "dqm/io/formats.hpp"

namespace dqm::studio {
namespace fs = std::filesystem;

const std::vector<capture::LandmarkFrame>& Controller::bodyFrames() const {
  return !capture_body_.empty() ? capture_body_ : play_.frames();
}

std::string Controller::bodyFramesSource() const {
  if (!capture_body_.empty())
    return "the last recording (" + std::to_string(capture_body_.size()) + " frames)";
  if (!play_.frames().empty())
    return "the landmark source (" + std::to_string(play_.frames().size()) + " frames)";
  return "";
}

std::vector<fs::path> Controller::exportBody(const fs::path& out,
                                             const std::vector<std::string>& angles) {
  const std::string what = "Export Body: " + out.string();
  const io::FileFormat fmt = io::outputFormatFromExtension(out);
  if (fmt != io::FileFormat::kBvh && fmt != io::FileFormat::kTrc && fmt != io::FileFormat::kMot)
    throw std::invalid_argument(
        what +
        ": the body exports are .bvh (skeleton), .trc (the 33 landmarks) and "
        ".mot / .sto (joint angles); nothing written");
  if (!angles.empty() && fmt != io::FileFormat::kMot)
    throw std::invalid_argument(
        what + ": joint angles are chosen for a .mot / .sto only; nothing written");
  if (recording()) throw std::invalid_argument(what + ": stop recording first; nothing written");
  const std::vector<capture::LandmarkFrame>& frames = bodyFrames();
  if (frames.empty())
    throw std::invalid_argument(
        what +
        ": no landmark frames (record from a camera or a video, or open a landmark "
        "file); nothing written");
  // Never overwrite an input (apps/dqmotion/paths.hpp's rule): the landmark file shown.
  std::error_code ec;
  if (!play_.live() && !play_.name().empty() && fs::exists(out, ec) && fs::equivalent(out, play_.name(), ec))
    throw std::invalid_argument(
        what + " is the landmark file it reads; choose another name; nothing written");
  if (std::none_of(frames.begin(), frames.end(),
                   [](const capture::LandmarkFrame& f) { return f.pose.has_value(); }))
    throw std::invalid_argument(
        what + ": " + bodyFramesSource() +
        " has no body landmarks (no pose in any frame: nobody tracked, or only hands); BVH, TRC "
        "and .mot need the 33 body landmarks; nothing written");
  // The studio's frame settings are the CLI's --frame, --calibration and --fov.
  io::CaptureSettings cs;
  cs.camera.frame = frame_setting_ == FrameSetting::kCamera   ? "camera"
                    : frame_setting_ == FrameSetting::kPixels ? "pixels"
                                                             : "";
  cs.camera.calibration = calibration_path_.string();
  if (fov_given_ && !calibration_) cs.camera.fov = fov_;
  io::ConvertOptions o;
  o.angles = angles;
  // The segment shown where the tracker switched people (segments.cpp): the same frames as the
  // capture, chosen by the same rule (capture::selectSegment) as the CLI's --segment.
  if (!capture_body_.empty() && !segments().empty()) cs.segment = segmentChoice();
  // The source named in the files: the recording's (a landmark file opened since is another).
  io::TrackSet set =
      io::tracksFromLandmarks(frames, capture_body_.empty() ? play_.name() : capture_body_source_, cs);
  if (!set.body_landmarks || std::none_of(set.body_landmarks->points.begin(),
                                          set.body_landmarks->points.end(), [](const auto& row) {
                                            return std::any_of(
                                                row.begin(), row.end(),
                                                [](const auto& p) { return p.has_value(); });
                                          }))
    throw std::invalid_argument(
        what + ": no frame of " + bodyFramesSource() + " places the body in frame " +
        (set.frame == capture::PoseFrame::kCamera
             ? "C (placing a pose needs its world landmarks, every landmark finite)"
             : "W (every frame's pose has a landmark that is not finite)") +
        "; nothing written");
  const std::string where =
      set.frame == capture::PoseFrame::kCamera
          ? "; in frame C (metres" +
                (set.camera ? ", camera " + set.camera->source : std::string()) + ")"
          : "; in frame W (pixels)";
  std::vector<fs::path> written;
  std::string notes;
  if (fmt == io::FileFormat::kBvh) {
    // As the CLI's writeBodyBvh (apps/dqmotion/cmd_export.cpp): the skeleton is in metres in C.
    if (set.frame != capture::PoseFrame::kCamera)
      throw std::invalid_argument(
          what +
          ": BVH needs the 33 body landmarks in metres in the camera frame C, and the "
          "studio's frame is W pixels (Frame: pixels, or landmarks without world "
          "landmarks); nothing written");
    const io::BodyBvh b = io::bodyBvh(set.body_landmarks->t, set.body_landmarks->points);
    for (const auto& n : b.notes) notes += "; " + n;
    if (out.has_parent_path()) fs::create_directories(out.parent_path());
    io::writeBvh(out, b.bvh);
    written.push_back(out);
  } else {
    if (out.has_parent_path()) fs::create_directories(out.parent_path());
    written = io::writeTracks(out, set, o);
  }
  message_ = wroteFiles(written) + " from " + bodyFramesSource() + where + notes;
  return written;
}

}  // namespace dqm::studio
