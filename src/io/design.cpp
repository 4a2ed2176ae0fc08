// One design step: a track's poses -> the sampled motion through them (design.hpp).
#include "dqm/io/design.hpp"

#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>

#include "dqm/geometry/dual_quaternion.hpp"

namespace dqm::io {

namespace {

DualQuaternion atPoint(const Vec3& p) {
  return dualQuatFromRotationTranslation(Quaternion::identity(), p);
}

/// kEvenInTime on a timed design: evenly in time over the poses' own span, t0 + k/rate or N
/// samples (both ends included); a gap between a fit's pieces is an empty pose and u NaN.
template <class P>
void sampleInTime(const motion::TimedDesign<P>& td, std::size_t N, double rate, PoseTrack& out,
                  const std::function<DualQuaternion(const P&)>& pose) {
  const double t0 = td.start(), t1 = td.end(), span = t1 - t0;
  if (rate > 0) N = static_cast<std::size_t>(std::floor(span * rate + 1e-9)) + 1;
  for (std::size_t k = 0; k < N; ++k) {
    const double t =
        rate > 0 ? t0 + static_cast<double>(k) / rate
        : N > 1  ? (k + 1 == N ? t1 : t0 + span * static_cast<double>(k) / static_cast<double>(N - 1))
                 : t0;
    out.t.push_back(t);
    if (const auto* m = td.at(t)) {
      const double u = m->time().u(t);
      out.u.push_back(u);
      out.poses.emplace_back(pose(m->evaluate(u)));
    } else {  // a gap of a fit: nothing is fitted across it
      out.u.push_back(std::nan(""));
      out.poses.emplace_back(std::nullopt);
    }
  }
  out.fps = rate > 0 ? rate : (N > 1 && span > 0 ? static_cast<double>(N - 1) / span : 0.0);
}

/// One motion at u = k/(N-1) (u_k exactly as written, evaluated at those same numbers), t through
/// its time map when it has one.
template <class P>
void sampleInU(const motion::MotionT<P>& m, std::size_t N, PoseTrack& out,
               const std::function<DualQuaternion(const P&)>& pose) {
  for (std::size_t k = 0; k < N; ++k) {
    const double u = k == 0 ? 0.0 : static_cast<double>(k) / static_cast<double>(N - 1);
    out.u.push_back(u);
    out.poses.emplace_back(pose(m.evaluate(u)));
    if (!m.time().empty()) out.t.push_back(m.time().t(u));
  }
}

template <class P>
DesignPiece pieceOf(const motion::MotionT<P>& m, const std::function<DualQuaternion(const P&)>& pose) {
  DesignPiece piece;
  piece.degree = m.degree();
  piece.knots.assign(m.knots().begin(), m.knots().end());
  for (const P& c : m.controlPoints()) piece.controls.push_back(pose(c));
  if (!m.time().empty()) {
    piece.t0 = m.time().start();
    piece.t1 = m.time().end();
  }
  return piece;
}

/// The design (one motion, or motion::designTimed's pieces) and its samples, by the request's rule.
template <class P>
void design(const std::vector<P>& data, const std::vector<double>& times, const DesignRequest& r,
            const std::function<motion::MotionT<P>(const std::vector<P>&)>& one,
            const std::function<DualQuaternion(const P&)>& pose, TrackDesign& d) {
  motion::TimedDesign<P> td;
  if (times.empty() || r.sampling == Sampling::kEvenInU) {
    motion::MotionT<P> m = one(data);
    if (times.size() >= 2) {
      try {
        m.setTimes(times);
      } catch (const std::invalid_argument&) {  // a design without one parameter per pose: no t
      }
    }
    td.info = m.info();
    td.pieces.push_back(std::move(m));
  } else {
    td = motion::designTimed<P>(data, times, r.spec, r.max_gap);
  }
  d.info = td.info;
  d.max_gap = td.max_gap;
  for (const auto& m : td.pieces) d.pieces.push_back(pieceOf<P>(m, pose));
  d.by_time = !times.empty() && (r.sampling == Sampling::kEvenInTime ||
                                 (r.sampling == Sampling::kFitInTime && r.spec.method == motion::Method::kFit));
  if (d.by_time)
    sampleInTime<P>(td, r.samples, r.rate, d.track, pose);
  else
    sampleInU<P>(td.pieces.front(), r.samples, d.track, pose);
}

}  // namespace

std::string motionLabel(const motion::MotionSpec& s) {
  std::string l = motion::toString(s.method);
  if (s.method == motion::Method::kBSpline || s.method == motion::Method::kInterpolate ||
      s.method == motion::Method::kFit)
    l += "-p" + std::to_string(s.degree);
  if (s.method == motion::Method::kInterpolate || s.method == motion::Method::kFit)
    l += std::string("-") + motion::toString(s.param);
  return l;
}

std::string motionDescription(const motion::MotionSpec& s, const motion::DesignInfo& info) {
  std::string d = std::string("motion: ") + motion::toString(s.method);
  if (s.method != motion::Method::kScrew) d += " degree " + std::to_string(info.degree);
  if (s.method == motion::Method::kInterpolate || s.method == motion::Method::kFit)
    d += std::string(" ") + motion::toString(s.param);
  return d;
}

std::string motionLegend(motion::Method method, std::size_t degree_used) {
  std::string l = motion::toString(method);
  if (method != motion::Method::kScrew && method != motion::Method::kBezier)
    l += " p=" + std::to_string(degree_used);
  return l;
}

std::vector<double> poseTimes(const PoseTrack& in) {
  std::vector<double> t;
  if (in.motion || in.t.size() != in.poses.size()) return t;
  for (std::size_t i = 0; i < in.poses.size(); ++i) {
    if (!in.poses[i]) continue;
    if (!std::isfinite(in.t[i]) || (!t.empty() && in.t[i] < t.back())) return {};
    t.push_back(in.t[i]);
  }
  if (t.size() > 1 && !(t.back() > t.front())) return {};  // one instant: no duration to keep
  return t;
}

TrackDesign designTrack(const PoseTrack& in, const DesignRequest& r) {
  const auto keys = in.presentPoses();
  if (keys.empty()) throw std::invalid_argument("track '" + in.name + "' has no poses");
  if (r.samples < 1) throw std::invalid_argument("designTrack: at least one sample");
  TrackDesign d;
  d.label = motionLabel(r.spec);
  PoseTrack& out = d.track;
  out.name = in.name + " " + d.label;
  out.part = in.part;
  out.kind = in.kind;
  out.space = in.space;
  out.source = in.source;
  out.motion = true;
  out.what = "motion: " + d.label + " from " + std::to_string(keys.size()) + " " +
             (in.key_positions ? "key positions" : "poses") + " of " + in.name;
  const std::vector<double> times = r.timed ? poseTimes(in) : std::vector<double>{};
  if (in.kind == capture::PartKind::kJoint) {  // a joint is a point: its trajectory (design §3)
    std::vector<Vec3> pts;
    for (const auto& q : keys) pts.push_back(translation(q));
    design<Vec3>(
        pts, times, r, [&](const std::vector<Vec3>& p) { return motion::designTrajectory(p, r.spec); },
        atPoint, d);
  } else {
    design<DualQuaternion>(
        keys, times, r,
        [&](const std::vector<DualQuaternion>& k) { return motion::designMotion(k, r.spec); },
        [](const DualQuaternion& q) { return q; }, d);
  }
  d.description = motionDescription(r.spec, d.info);
  if (r.spec.method == motion::Method::kFit) {  // the dense error (DesignInfo::fit_max_error), stated
    char buf[160];
    std::snprintf(buf, sizeof buf, "; %zu control poses in %zu piece(s), fit max distance %.4g (dense)",
                  d.info.controls, d.pieces.size(), d.info.fit_max_error);
    out.what += buf;
  }
  const std::string who = in.name + " " + d.label + ": ";
  if (times.empty()) d.notes.push_back(who + "the poses have no times: written on u in [0,1] only");
  for (const auto& n : d.info.notes) d.notes.push_back(who + n);
  if (d.info.degree_clamped && d.info.notes.empty())
    d.notes.push_back(who + "degree lowered to " + std::to_string(d.info.degree) + " for " +
                      std::to_string(keys.size()) + " poses");
  return d;
}

}  // namespace dqm::io
