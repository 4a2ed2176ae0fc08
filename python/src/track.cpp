// dqmotion Python bindings: the Holistic tracker (design §1.1, §5) over a video file, an image or a
// folder of images, to landmark arrays (capture.cpp's dict), as `dqmotion track` runs it
// (apps/dqmotion/cmd_track.cpp): pipelined, smoothing for video, off for a single image; models from
// the user's cache (vision/models.hpp: models=, else $DQM_MODEL_DIR, else ~/.cache/dqmotion/models).
// The GIL is released while frames are read and tracked; it is taken back only to call
// progress(done, total) and to check for Ctrl-C, once per frame.
#include "landmark_arrays.hpp"

#ifdef DQM_HAVE_VISION
#include <pybind11/functional.h>

#include "dqm/vision/holistic.hpp"
#include "dqm/vision/models.hpp"
#include "dqm/vision/source.hpp"
#endif

namespace dqm::py_bind {

#ifdef DQM_HAVE_VISION
namespace {

py::dict track(const std::string& input, int complexity, bool hands, const std::string& models, double fps,
               long max_frames, const py::object& progress) {
  if (complexity < 0 || complexity > 2) throw std::invalid_argument("complexity must be 0, 1 or 2");
  if (!(fps > 0) || !std::isfinite(fps)) throw std::invalid_argument("fps must be > 0");
  if (max_frames < 0) throw std::invalid_argument("max_frames must be >= 0 (0 = all)");
  if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
    throw std::invalid_argument("progress must be a callable progress(done, total) or None");
  // A number is a camera for vision::openSource: this function reads files only.
  if (!input.empty() && input.find_first_not_of("0123456789") == std::string::npos)
    throw std::invalid_argument("track: '" + input + "' is a camera index; track() reads a video, an image or a folder");
  std::vector<capture::LandmarkFrame> out;
  std::vector<std::string> missing;
  long total = 0;
  std::string kind;
  {
    py::gil_scoped_release release;
    vision::SourceOptions so;
    so.fps = fps;
    auto source = vision::openSource(input, so);
    if (source->kind() == vision::SourceKind::kCamera)
      throw std::invalid_argument("track: '" + input + "' is a camera or a live stream; track() reads files");
    const bool still = source->kind() == vision::SourceKind::kImage;
    kind = source->kind() == vision::SourceKind::kVideo ? "video" : still ? "image" : "image folder";
    vision::TrackerOptions to;
    to.complexity = complexity;
    to.hands = hands;
    to.models = vision::modelDirectory(models);
    to.smooth = !still;  // design §5: smoothing for video, off for single images
    to.static_image = still;
    vision::HolisticTracker tracker(to);
    total = source->count().value_or(0);
    if (max_frames > 0 && (total == 0 || max_frames < total)) total = max_frames;
    auto report = [&] {
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (!progress.is_none()) progress(out.size(), total);
    };
    vision::Frame fr;
    long read = 0;
    while ((max_frames <= 0 || read < max_frames) && source->next(fr)) {
      ++read;
      if (auto done = tracker.push(fr.bgr, fr.t, fr.index)) {
        out.push_back(std::move(*done));
        report();
      }
    }
    if (auto done = tracker.finish()) {
      out.push_back(std::move(*done));
      report();
    }
    missing = source->missing();
  }
  if (out.empty()) throw vision::MediaError(input, "no frames could be read");
  py::dict d = framesDict(out);
  d["missing"] = missing;
  d["source"] = kind;
  return d;
}

}  // namespace
#endif

void bindTrack(py::module_& m) {
#ifdef DQM_HAVE_VISION
  m.def("track", &track, py::arg("input"), py::kw_only(), py::arg("complexity") = 1, py::arg("hands") = true,
        py::arg("models") = "", py::arg("fps") = 30.0, py::arg("max_frames") = 0, py::arg("progress") = py::none());
#else
  (void)m;
#endif
}

}  // namespace dqm::py_bind
