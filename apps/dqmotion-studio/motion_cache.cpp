#include "motion_cache.hpp"

#include <algorithm>
#include <stdexcept>

#include "dqm/io/design.hpp"
#include "dqm/render/scene.hpp"

namespace dqm::studio {

const char* toString(MotionType t) {
  switch (t) {
    case MotionType::kScrew: return "screw";
    case MotionType::kBezier: return "bezier";
    case MotionType::kBSplineApprox: return "bspline";
    case MotionType::kBSplineInterp: return "interpolate";
    case MotionType::kFit: return "fit";
  }
  return "?";
}

std::optional<MotionType> parseMotionType(const std::string& s) {
  for (int i = 0; i < kMotionTypes; ++i)
    if (s == toString(static_cast<MotionType>(i))) return static_cast<MotionType>(i);
  if (s == "approximation") return MotionType::kBSplineApprox;
  if (s == "interpolation") return MotionType::kBSplineInterp;
  return std::nullopt;
}

render::Rgb motionColor(MotionType t) {
  switch (t) {
    case MotionType::kScrew: return render::colors::kScrew;
    case MotionType::kBezier: return render::colors::kBezier;
    case MotionType::kBSplineApprox: return render::colors::kBSplineApprox;
    case MotionType::kBSplineInterp: return render::colors::kBSplineInterp;
    case MotionType::kFit: return render::colors::kLeastSquares;
  }
  return render::colors::kContinuous;
}

std::string degreeRefusal(int degree, std::size_t keys) {
  if (keys < 2)
    return "degree " + std::to_string(degree) + " refused: " + std::to_string(keys) +
           " key position(s) carry no B-spline (it needs 2 or more)";
  return "degree " + std::to_string(degree) + " refused: " + std::to_string(keys) +
         " key positions carry degrees 1 ... " + std::to_string(keys - 1);
}

motion::Method methodOf(MotionType t) {
  switch (t) {
    case MotionType::kScrew: return motion::Method::kScrew;
    case MotionType::kBezier: return motion::Method::kBezier;
    case MotionType::kBSplineApprox: return motion::Method::kBSpline;
    case MotionType::kBSplineInterp: return motion::Method::kInterpolate;
    case MotionType::kFit: return motion::Method::kFit;
  }
  return motion::Method::kBSpline;
}

MotionChoices defaultMotionChoices() {
  MotionChoices out{};
  for (int i = 0; i < kMotionTypes; ++i) {
    motion::MotionSpec& s = out[static_cast<std::size_t>(i)].spec;
    s.method = methodOf(static_cast<MotionType>(i));
    if (s.method == motion::Method::kFit) {
      s.fit_controls = 8;
      s.fit_tolerance = 0.05;
    }
  }
  return out;
}

DesignedMotion designMotion(const capture::Capture& c, std::size_t track, MotionType type,
                            const MotionChoice& choice, int samples, bool timed) {
  DesignedMotion d;
  d.type = type;
  d.track = track;
  const capture::Track& tr = c.tracks[track];
  const auto& src = type == MotionType::kFit ? tr.poses : tr.key_positions;
  motion::MotionSpec spec = choice.spec;
  // a degree the key positions cannot carry is refused with its reason, never lowered
  // silently (issue 13 item 8; the seed offered degrees 1 ... n-1 for n key positions)
  spec.clamp_degree = false;
  spec.samples = static_cast<std::size_t>(std::max(2, samples));
  // R of the pose distance in the capture's units: 100 px in W, 0.1 m in C (issue 12)
  if (c.frame == capture::PoseFrame::kCamera)
    spec.distance_radius = capture::KeyPositionOptions::metricDefaults().radius;
  if (type == MotionType::kFit) spec.fit_controls = std::min(spec.fit_controls, src.size());
  d.label = capture::name(tr.part) + " " + toString(type);
  try {
    if (src.empty())
      throw std::invalid_argument(type == MotionType::kFit ? "no captured poses" : "no key positions");
    if ((type == MotionType::kBSplineApprox || type == MotionType::kBSplineInterp) &&
        static_cast<std::size_t>(std::max(1, spec.degree)) + 1 > src.size())
      throw std::invalid_argument(degreeRefusal(spec.degree, src.size()));
    // the one design step (io/design.hpp): joints on their points, the rest on their poses,
    // sampled at u = k/(N-1) with t through the keys' (a fit: its data's) times
    io::PoseTrack in;
    in.name = capture::name(tr.part);
    in.kind = tr.part.kind;
    for (const auto& s : src) {
      in.poses.emplace_back(s.pose);
      in.t.push_back(s.t);
    }
    io::DesignRequest request;
    request.spec = spec;
    request.samples = spec.samples;
    request.sampling = io::Sampling::kEvenInU;
    request.timed = timed;
    d.design = io::designTrack(in, request);
    d.label = in.name + " " + io::motionLegend(spec.method, d.design.info.degree);
    for (const auto& q : d.design.track.poses) d.samples.push_back(*q);
    d.poses = render::toRigid(d.samples);
  } catch (const std::exception& e) {
    d.error = e.what();
    d.design = {};
    d.poses.clear();
    d.samples.clear();
  }
  return d;
}

const std::vector<DesignedMotion>& MotionCache::motions(const MotionInputs& in) {
  if (valid_ && capture_ == in.capture && edits_ == in.edits && choices_ == in.choices && samples_ == in.samples &&
      timed_ == in.timed)
    return motions_;
  valid_ = true;
  capture_ = in.capture;
  edits_ = in.edits;
  choices_ = in.choices;
  samples_ = in.samples;
  timed_ = in.timed;
  motions_.clear();
  if (!in.capture) return motions_;
  for (std::size_t ti = 0; ti < in.capture->tracks.size(); ++ti) {
    // an imported track without times (a paper table) gets no t: its row numbers are no time
    const bool timed = ti >= in.timed.size() || in.timed[ti];
    for (int mi = 0; mi < kMotionTypes; ++mi) {
      const MotionChoice& choice = in.choices[static_cast<std::size_t>(mi)];
      if (choice.enabled)
        motions_.push_back(designMotion(*in.capture, ti, static_cast<MotionType>(mi), choice, in.samples, timed));
    }
  }
  return motions_;
}

}  // namespace dqm::studio
