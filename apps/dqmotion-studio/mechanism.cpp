// dqmotion-studio: the Mechanism section's state (issue 18 item 5; see mechanism.hpp).
#include "mechanism.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "dqm/io/number_format.hpp"

namespace dqm::studio {

namespace {

constexpr double kDeg = 180 / std::numbers::pi;

std::string defectList(bool circuit, bool branch, bool order, bool transmission, bool ratio,
                       bool unreachable) {
  std::string s;
  auto add = [&](bool on, const char* n) {
    if (on) s += (s.empty() ? "" : ", ") + std::string(n);
  };
  add(unreachable, "unreachable");
  add(circuit, "circuit");
  add(branch, "branch");
  add(order, "order");
  add(transmission, "transmission");
  add(ratio, "link ratio");
  return s.empty() ? "none" : s;
}

Vec3 onPlane(const Eigen::Vector2d& p) {
  return {p.x(), p.y(), 0};
}

/// Points of the great-circle arc from a to b (unit) on the sphere of radius r about c
/// (slerp, Shoemake 1985).
std::vector<Vec3> arcPoints(const Vec3& c, double r, const Vec3& a, const Vec3& b) {
  const double ang = std::atan2(a.cross(b).norm(), a.dot(b));
  const int n = std::max(2, int(ang / 0.05) + 2);
  std::vector<Vec3> out;
  for (int i = 0; i <= n; ++i) {
    const double s = double(i) / n;
    const Vec3 p = ang > 1e-9
                       ? Vec3((std::sin((1 - s) * ang) * a + std::sin(s * ang) * b) / std::sin(ang))
                       : a;
    out.push_back(c + r * p);
  }
  return out;
}

}  // namespace

void Mechanism::synthesize(std::span<const DualQuaternion> keys, const std::string& capture,
                           const std::string& units) {
  std::vector<synthesis::PlanarPose> planar;
  bool allPlanar = true;
  for (const auto& q : keys) {
    if (auto p = synthesis::planarPose(q, 1e-6))
      planar.push_back(*p);
    else
      allPlanar = false;
  }
  Mechanism next;
  next.capture_ = capture;
  next.units_ = units;
  next.phase = 0;
  next.animate = animate;
  next.period = period;
  if (allPlanar) {
    next.planar_ = synthesis::synthesize(planar);  // throws for fewer than 5 keys
    next.planar_keys_ = std::move(planar);
    next.kind_ = "planar-four-bar";
    for (const auto& e : next.planar_->candidates) {
      const auto& d = e.defects;
      next.rows_.push_back(
          {e.linkage.typeName(), e.grashof,
           defectList(d.circuit, d.branch, d.order, d.transmission, d.link_ratio, d.unreachable),
           e.max_residual, e.recommended});
    }
  } else {
    for (const auto& q : keys) {
      next.rotations_.push_back(rotationMatrix(q.real));
      next.translations_.push_back(translation(q));
    }
    next.spherical_ = synthesis::synthesizeSpherical(next.rotations_);
    next.fit_ = synthesis::translationFit(next.rotations_, next.translations_);
    double r2 = 0;
    for (const Vec3& d : next.translations_) r2 += (d - next.fit_.centre).squaredNorm();
    next.radius_ = std::sqrt(r2 / double(std::max<std::size_t>(1, next.translations_.size())));
    if (!(next.radius_ > 1e-9)) next.radius_ = 1;
    next.kind_ = "spherical-four-bar";
    for (const auto& e : next.spherical_->candidates)
      next.rows_.push_back({"RRRR", e.grashof,
                            defectList(e.circuit, e.branch, e.order, e.transmission,
                                       e.link_ratio_defect, e.unreachable),
                            e.max_residual * kDeg, e.recommended});
  }
  *this = std::move(next);
  rebuildPath();
}

void Mechanism::pick(std::size_t i) {
  if (i >= rows_.size())
    throw std::invalid_argument("mechanism-pick: candidate " + std::to_string(i + 1) + " of " +
                                std::to_string(rows_.size()));
  picked_ = i;
  phase = 0;
  rebuildPath();
}

void Mechanism::clear() {
  *this = Mechanism{};
}

std::string Mechanism::residualUnit() const {
  return kind_ == "spherical-four-bar" ? "deg" : units_;
}

std::string Mechanism::summary() const {
  if (kind_.empty()) return "no mechanism";
  if (rows_.empty()) return "no candidate four-bar through these key positions";
  const auto& r = rows_[picked_];
  std::ostringstream s;
  s << (kind_ == "spherical-four-bar" ? "spherical " : "") << r.type << " " << r.grashof
    << ", max residual " << io::formatDouble(std::round(r.max_residual * 1e4) / 1e4) << " "
    << residualUnit()
    << (r.recommended ? ", recommended" : ", not recommended (" + r.defects + ")");
  return s.str();
}

std::string Mechanism::translationNote() const {
  if (kind_ != "spherical-four-bar") return "";
  std::ostringstream s;
  s << "translations ignored: spread " << io::formatDouble(std::round(fit_.spread * 1e3) / 1e3)
    << " " << units_ << ", off the sphere centre by up to "
    << io::formatDouble(std::round(fit_.max * 1e3) / 1e3) << " " << units_;
  return s.str();
}

void Mechanism::advance(double seconds) {
  if (!animate || path_.empty() || !(period > 0)) return;
  phase = std::fmod(phase + seconds / period, 1.0);
  if (phase < 0) phase += 1;
}

void Mechanism::rebuildPath() {
  path_.clear();
  path_t_.clear();
  const std::size_t n = 241;
  if (planar_ && picked_ < planar_->candidates.size()) {
    for (const auto& [t, p] : synthesis::couplerMotion(planar_->candidates[picked_], n)) {
      const RigidTransform T = rigidFromDualQuat(synthesis::toDualQuaternion(p));
      path_.push_back(T);
      path_t_.push_back(t);
    }
  } else if (spherical_ && picked_ < spherical_->candidates.size()) {
    for (const auto& [t, R] :
         synthesis::sphericalCouplerMotion(spherical_->candidates[picked_], n)) {
      path_.push_back({R, fit_.centre - R * fit_.moving_centre});  // eqn S14: d = c - R q
      path_t_.push_back(t);
    }
  }
}

std::size_t Mechanism::pathIndex() const {
  if (path_.empty()) return 0;
  const double p = std::clamp(phase, 0.0, 1.0);
  return std::min(path_.size() - 1, std::size_t(std::lround(p * double(path_.size() - 1))));
}

std::optional<RigidTransform> Mechanism::coupler() const {
  if (path_.empty()) return std::nullopt;
  return path_[pathIndex()];
}

std::vector<render::LineLayer> Mechanism::lines() const {
  std::vector<render::LineLayer> out;
  const auto T = coupler();
  if (!T) return out;
  const render::Rgb kLink{31, 119, 180}, kCoupler{214, 39, 40}, kGround{150, 150, 150};
  auto segments = [&](std::vector<Vec3> pts, render::Rgb c, bool strip) {
    render::LineLayer l;
    l.points = std::move(pts);
    l.color = c;
    l.strip = strip;
    out.push_back(std::move(l));
  };
  if (planar_) {
    using synthesis::DyadType;
    const auto& L = planar_->candidates[picked_].linkage;
    const double span = std::max(planar_->scale, 1e-9) * 4;
    std::vector<Vec3> links, coupler, ground;
    std::vector<Vec3> moving;
    std::vector<Vec3> fixed;
    for (const synthesis::Dyad* d : {&L.a, &L.b}) {
      if (d->type == DyadType::kRR) {
        const Vec3 P = T->apply(onPlane(d->moving_pivot));
        links.push_back(onPlane(d->fixed_pivot));
        links.push_back(P);
        moving.push_back(P);
        fixed.push_back(onPlane(d->fixed_pivot));
      } else if (d->type == DyadType::kPR) {
        moving.push_back(T->apply(onPlane(d->moving_pivot)));
        ground.push_back(onPlane(d->line_point - span * d->line_direction));
        ground.push_back(onPlane(d->line_point + span * d->line_direction));
      } else if (d->type == DyadType::kRP) {
        const Vec3 q = T->apply(onPlane(d->line_point));
        const Vec3 u = T->R * onPlane(d->line_direction);
        links.push_back(q - span * u);
        links.push_back(q + span * u);
        fixed.push_back(onPlane(d->fixed_pivot));
      }
    }
    if (moving.size() == 2) coupler = {moving[0], moving[1]};
    for (const Vec3& P : moving) coupler.push_back(P), coupler.push_back(T->d);
    if (fixed.size() == 2) ground.push_back(fixed[0]), ground.push_back(fixed[1]);
    segments(ground, kGround, false);
    segments(links, kLink, false);
    segments(coupler, kCoupler, false);
  } else if (spherical_) {
    const auto& L = spherical_->candidates[picked_].linkage;
    const Vec3 c = fit_.centre;
    const double r = radius_;
    const Vec3 w1 = T->R * L.a.moving_axis, w2 = T->R * L.b.moving_axis;
    // the two fixed axes through the centre, the ground arc between them
    segments({c - 0.2 * r * L.a.fixed_axis, c + 1.2 * r * L.a.fixed_axis,
              c - 0.2 * r * L.b.fixed_axis, c + 1.2 * r * L.b.fixed_axis},
             kGround, false);
    segments(arcPoints(c, r, L.a.fixed_axis, L.b.fixed_axis), kGround, true);
    segments(arcPoints(c, r, L.a.fixed_axis, w1), kLink, true);
    segments(arcPoints(c, r, L.b.fixed_axis, w2), kLink, true);
    segments(arcPoints(c, r, w1, w2), kCoupler, true);
    segments({c, c + r * w1, c, c + r * w2}, kCoupler, false);  // the moving axes
  }
  return out;
}

}  // namespace dqm::studio
