// Planar four-bars from two dyads: position analysis, defects, ranking (docs/synthesis.md §5-6).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "dqm/synthesis/planar.hpp"

namespace dqm::synthesis {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2 * std::numbers::pi;

double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}
Vec2 rotate(double theta, const Vec2& p) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * p.x() - s * p.y(), s * p.x() + c * p.y()};
}
Vec2 normalOf(const Vec2& u) {
  return {-u.y(), u.x()};
}
double angleOf(const Vec2& v) {
  return std::atan2(v.y(), v.x());
}
double wrap2pi(double a) {
  a = std::fmod(a, kTwoPi);
  return a < 0 ? a + kTwoPi : a;
}
double wrapPi(double a) {
  return std::remainder(a, kTwoPi);
}

int priority(DyadType t) {
  return t == DyadType::kRR ? 0 : t == DyadType::kPR ? 1 : t == DyadType::kRP ? 2 : 3;
}

const Dyad& driverDyad(const FourBar& fb, int driver) {
  return driver == 0 ? fb.a : fb.b;
}
const Dyad& otherDyad(const FourBar& fb, int driver) {
  return driver == 0 ? fb.b : fb.a;
}

bool hasMovingPivot(const Dyad& d) {
  return d.type == DyadType::kRR || d.type == DyadType::kPR;
}
bool hasFixedPivot(const Dyad& d) {
  return d.type == DyadType::kRR || d.type == DyadType::kRP;
}

/// The closing equation of the other dyad reduces to cos(theta + beta) = c (docs eqn S10):
/// theta = -beta + sigma acos(c), none when |c| > 1.
std::optional<double> solveCos(double beta, double c, int sigma) {
  if (!std::isfinite(c) || std::abs(c) > 1 + 1e-12) return std::nullopt;
  return -beta + sigma * std::acos(std::clamp(c, -1.0, 1.0));
}

/// Points of the coupler (frame M) whose errors measure a key's residual: the frame's origin and
/// the moving pivots / the moving line's point.
std::vector<Vec2> couplerPoints(const FourBar& fb) {
  std::vector<Vec2> pts{Vec2::Zero()};
  for (const Dyad* d : {&fb.a, &fb.b}) {
    if (hasMovingPivot(*d)) pts.push_back(d->moving_pivot);
    if (d->type == DyadType::kRP) pts.push_back(d->line_point);
  }
  return pts;
}

double poseError2(const std::vector<Vec2>& pts, const PlanarPose& a, const PlanarPose& b) {
  double s = 0;
  for (const Vec2& p : pts) s += (a.apply(p) - b.apply(p)).squaredNorm();
  return s;
}

bool singleBranch(const FourBar& fb, int driver) {
  return driverDyad(fb, driver).type == DyadType::kRP || otherDyad(fb, driver).type == DyadType::kPP;
}

struct Interval {
  double lo = 0, hi = 0;                ///< hi may exceed 2 pi for an angle interval through 0
  bool full = false;                    ///< the whole circle
  bool free_lo = false, free_hi = false;  ///< ends at the sampled range's bounds (not toggles)
};

/// Where t lies: the index of its interval, or -1.
int intervalOf(const std::vector<Interval>& iv, double t, bool angle, double tol) {
  for (std::size_t k = 0; k < iv.size(); ++k) {
    if (iv[k].full) return int(k);
    double x = t;
    if (angle) {
      x = wrap2pi(t);
      if (x < iv[k].lo - tol) x += kTwoPi;
    }
    if (x >= iv[k].lo - tol && x <= iv[k].hi + tol) return int(k);
  }
  return -1;
}

double linkScale(const FourBar& fb, std::span<const PlanarPose> keys) {
  double s = 0;
  for (const Dyad* d : {&fb.a, &fb.b}) {
    if (d->type == DyadType::kRR) s = std::max(s, d->length);
    if (hasMovingPivot(*d)) s = std::max(s, d->moving_pivot.norm());
    if (hasFixedPivot(*d)) s = std::max(s, d->fixed_pivot.norm());
  }
  for (const auto& k : keys) s = std::max(s, k.d.norm());
  return s > 0 ? s : 1.0;
}

Evaluation evaluateWith(const FourBar& fb, int driver, std::span<const PlanarPose> keys,
                        const RankOptions& opt) {
  Evaluation e;
  e.linkage = fb;
  e.driver = driver;
  const Dyad& D = driverDyad(fb, driver);
  const Dyad& O = otherDyad(fb, driver);
  const bool angle = driverIsAngle(fb, driver);
  const double ell = linkScale(fb, keys);
  const std::vector<Vec2> pts = couplerPoints(fb);
  const std::vector<int> sigmas =
      singleBranch(fb, driver) ? std::vector<int>{1} : std::vector<int>{1, -1};
  e.two_branches = sigmas.size() == 2;

  // the driver's range, sampled (docs §5.2)
  std::vector<double> tk;
  for (const auto& k : keys) tk.push_back(driverParameter(fb, driver, k));
  double lo = 0, hi = kTwoPi;
  if (!angle) {
    const auto [mn, mx] = std::minmax_element(tk.begin(), tk.end());
    const double span = *mx - *mn;
    lo = *mn - 2 * span - ell;
    hi = *mx + 2 * span + ell;
  }
  const std::size_t N = std::max<std::size_t>(opt.samples, 64);
  auto sampleT = [&](std::size_t i) {
    return angle ? kTwoPi * double(i) / double(N) : lo + (hi - lo) * double(i) / double(N - 1);
  };
  std::vector<char> ok(N);
  for (std::size_t i = 0; i < N; ++i) ok[i] = couplerPose(fb, driver, sampleT(i), 1).has_value();
  std::vector<Interval> iv;
  const double step = angle ? kTwoPi / double(N) : (hi - lo) / double(N - 1);
  if (std::all_of(ok.begin(), ok.end(), [](char c) { return c != 0; }) && angle) {
    iv.push_back({0, kTwoPi, true, false, false});
  } else {
    // runs of feasible samples; an angle run through t = 0 is joined with the one before 2 pi
    std::size_t start = 0;
    if (angle) {
      while (start < N && ok[start]) ++start;  // begin at an infeasible sample
    }
    for (std::size_t c = 0; c < N; ++c) {
      const std::size_t i = angle ? (start + c) % N : c;
      if (!ok[i]) continue;
      const bool first = c == 0 || !ok[angle ? (start + c - 1) % N : c - 1];
      if (first) {
        Interval in;
        in.lo = sampleT(i);
        in.free_lo = !angle && i == 0;
        iv.push_back(in);
      }
      double t = sampleT(i);
      if (angle && t < iv.back().lo) t += kTwoPi;
      iv.back().hi = t;
      iv.back().free_hi = !angle && i == N - 1;
    }
  }
  const double tolT = step * 1.01;

  // the reachable pose nearest each key (docs §5.3): a grid over a window about the key's own
  // driver parameter, then a golden-section refinement about the best grid point
  const double window = angle ? 0.3 : 0.3 * ell;
  auto err = [&](double t, int sigma, const PlanarPose& key) {
    const auto p = couplerPose(fb, driver, t, sigma);
    return p ? poseError2(pts, *p, key) : std::numeric_limits<double>::infinity();
  };
  for (std::size_t i = 0; i < keys.size(); ++i) {
    KeyFit best;
    double bestE = std::numeric_limits<double>::infinity();
    auto scan = [&](double a, double b, int m) {
      for (int sigma : sigmas)
        for (int j = 0; j <= m; ++j) {
          const double t = a + (b - a) * j / m;
          const double v = err(t, sigma, keys[i]);
          if (v < bestE) bestE = v, best.t = t, best.sigma = sigma;
        }
    };
    scan(tk[i] - window, tk[i] + window, 120);
    if (!std::isfinite(bestE)) scan(angle ? 0 : lo, angle ? kTwoPi : hi, int(N));
    if (!std::isfinite(bestE)) {
      e.defects.unreachable = true;
      e.keys.push_back(best);
      continue;
    }
    const double h = angle ? 2 * window / 120 : 2 * window / 120;
    double a = best.t - h, b = best.t + h;
    const double g = (std::sqrt(5.0) - 1) / 2;
    for (int it = 0; it < 60; ++it) {
      const double c = b - g * (b - a), d = a + g * (b - a);
      if (err(c, best.sigma, keys[i]) < err(d, best.sigma, keys[i]))
        b = d;
      else
        a = c;
    }
    const double tm = (a + b) / 2;
    if (err(tm, best.sigma, keys[i]) < bestE) best.t = tm;
    best.pose = *couplerPose(fb, driver, best.t, best.sigma);
    double r = 0;
    for (const Vec2& p : pts) r = std::max(r, (best.pose.apply(p) - keys[i].apply(p)).norm());
    best.residual = r;
    best.origin_error = (best.pose.d - keys[i].d).norm();
    best.rotation_error = std::abs(wrapPi(best.pose.theta - keys[i].theta));
    const int k = intervalOf(iv, best.t, angle, tolT);
    const bool split = k >= 0 && (iv[std::size_t(k)].full ||
                                  (iv[std::size_t(k)].free_lo && iv[std::size_t(k)].free_hi));
    best.circuit = k < 0 ? -1 : 2 * k + (split && best.sigma < 0 ? 1 : 0);
    e.keys.push_back(best);
  }
  for (const auto& k : e.keys) {
    e.max_residual = std::max(e.max_residual, k.residual);
    e.max_rotation_error = std::max(e.max_rotation_error, k.rotation_error);
  }
  if (e.defects.unreachable) e.max_residual = std::numeric_limits<double>::infinity();

  // circuit and branch defects (docs §6.1)
  for (std::size_t i = 1; i < e.keys.size(); ++i) {
    if (e.keys[i].circuit != e.keys[0].circuit) e.defects.circuit = true;
    if (e.keys[i].circuit == e.keys[i - 1].circuit && e.keys[i].sigma != e.keys[i - 1].sigma)
      e.defects.branch = true;
  }
  // order: the keys' driver parameters in one direction (once round for a full circle)
  const int k0 = e.keys.empty() ? -1 : intervalOf(iv, e.keys[0].t, angle, tolT);
  const bool full = k0 >= 0 && iv[std::size_t(k0)].full;
  e.driver_full_range = angle && !iv.empty() && iv[0].full;
  e.circuit_full = full;
  if (k0 >= 0) e.circuit_range = {iv[std::size_t(k0)].lo, iv[std::size_t(k0)].hi};
  std::vector<double> u;
  const double tolU = 1e-9;
  if (full) {
    bool okDir[2] = {true, true};
    for (int s = 0; s < 2; ++s) {
      const double dir = s == 0 ? 1 : -1;
      double prev = 0;
      for (const auto& k : e.keys) {
        const double dlt = wrap2pi(dir * (k.t - e.keys[0].t));
        const double v = dlt > kTwoPi - 1e-9 ? 0 : dlt;
        if (v < prev - tolU) okDir[s] = false;
        prev = v;
      }
    }
    e.defects.order = !okDir[0] && !okDir[1];
    e.direction = okDir[0] ? 1 : okDir[1] ? -1 : 1;
  } else {
    for (const auto& k : e.keys) {
      double x = k.t;
      if (angle && k0 >= 0) {
        x = wrap2pi(k.t);
        if (x < iv[std::size_t(k0)].lo - tolT) x += kTwoPi;
      }
      u.push_back(x);
    }
    bool inc = true, dec = true;
    for (std::size_t i = 1; i < u.size(); ++i) {
      inc = inc && u[i] >= u[i - 1] - tolU;
      dec = dec && u[i] <= u[i - 1] + tolU;
    }
    e.defects.order = !inc && !dec;
    e.direction = (u.size() > 1 && u.back() < u.front()) ? -1 : 1;
  }

  // transmission angle from key 1 to key n on key 1's branch (docs §6.2)
  if (!e.keys.empty() && !e.defects.unreachable && hasMovingPivot(D) &&
      (O.type == DyadType::kRR || O.type == DyadType::kPR)) {
    double t0 = e.keys.front().t, t1;
    if (full) {
      t1 = t0 + e.direction * wrap2pi(e.direction * (e.keys.back().t - t0));
    } else {
      t1 = angle ? u.back() : e.keys.back().t;
      t0 = angle ? u.front() : t0;
    }
    double mn = 180, mx = 0;
    const int M = 400;
    for (int j = 0; j <= M; ++j) {
      const double t = t0 + (t1 - t0) * j / M;
      const auto p = couplerPose(fb, driver, t, e.keys.front().sigma);
      if (!p) continue;
      const Vec2 P1 = p->apply(D.moving_pivot), P2 = p->apply(O.moving_pivot);
      const Vec2 coupler = P2 - P1;
      const Vec2 out =
          O.type == DyadType::kRR ? Vec2(P2 - O.fixed_pivot) : normalOf(O.line_direction);
      if (coupler.norm() <= 0 || out.norm() <= 0) continue;
      const double mu =
          std::acos(std::clamp(coupler.dot(out) / (coupler.norm() * out.norm()), -1.0, 1.0)) * 180 /
          kPi;
      mn = std::min(mn, mu);
      mx = std::max(mx, mu);
    }
    if (mx >= mn) {
      e.transmission_min = mn;
      e.transmission_max = mx;
      e.defects.transmission = mn < opt.min_transmission_deg || mx > 180 - opt.min_transmission_deg;
    }
  }

  // links, Grashof (docs §6.3)
  if (hasFixedPivot(D) && hasFixedPivot(O))
    e.link_lengths.push_back((D.fixed_pivot - O.fixed_pivot).norm());
  if (D.type == DyadType::kRR) e.link_lengths.push_back(D.length);
  if (hasMovingPivot(D) && hasMovingPivot(O))
    e.link_lengths.push_back((D.moving_pivot - O.moving_pivot).norm());
  if (O.type == DyadType::kRR) e.link_lengths.push_back(O.length);
  if (e.link_lengths.size() >= 2) {
    const auto [mn, mx] = std::minmax_element(e.link_lengths.begin(), e.link_lengths.end());
    e.link_ratio = *mn > 1e-12 * *mx ? *mx / *mn : std::numeric_limits<double>::infinity();
    e.defects.link_ratio = e.link_ratio > opt.max_link_ratio;
  }
  if (D.type == DyadType::kRR && O.type == DyadType::kRR) {
    // Grashof: s + l <= p + q (Norton, "Design of Machinery", §2.13)
    const double g = e.link_lengths[0], a = D.length, b = e.link_lengths[2], c = O.length;
    std::array<double, 4> L{g, a, b, c};
    std::sort(L.begin(), L.end());
    const double sl = L[0] + L[3], pq = L[1] + L[2];
    const double s = L[0];
    if (std::abs(sl - pq) <= 1e-9 * pq) {
      e.grashof = "change-point";
      e.grashof_condition = true;
    } else if (sl < pq) {
      e.grashof_condition = true;
      e.grashof = s == g   ? "double-crank"
                  : s == a ? "crank-rocker"
                  : s == b ? "double-rocker"
                           : "rocker-crank";
    } else {
      e.grashof_condition = false;
      e.grashof = "non-Grashof (triple rocker)";
    }
  } else if (D.type == DyadType::kRR && O.type == DyadType::kPR) {
    // the crank turns fully iff crank + |offset| <= coupler (Norton §2.13, slider-crank)
    const double offset = std::abs(normalOf(O.line_direction).dot(D.fixed_pivot - O.line_point));
    const double b = (D.moving_pivot - O.moving_pivot).norm();
    e.grashof_condition = D.length + offset <= b;
    e.grashof = *e.grashof_condition ? "crank-slider" : "rocker-slider";
  } else if (angle) {
    e.grashof = e.driver_full_range ? "driver rotates fully" : "driver oscillates";
  } else {
    e.grashof = "slider-driven";
  }
  e.recommended = !e.defects.any();
  return e;
}

/// Better: no defect first, an unreachable key last, else the smaller max residual (the
/// geometric fit ranks; defects only decide what is recommended).
bool better(const Evaluation& x, const Evaluation& y) {
  if (x.recommended != y.recommended) return x.recommended;
  if (x.defects.unreachable != y.defects.unreachable) return !x.defects.unreachable;
  return x.max_residual < y.max_residual;
}

bool insideRegion(const Vec2& p, const std::array<double, 4>& r) {
  return p.x() >= std::min(r[0], r[2]) && p.x() <= std::max(r[0], r[2]) &&
         p.y() >= std::min(r[1], r[3]) && p.y() <= std::max(r[1], r[3]);
}

bool lineCrossesRegion(const Vec2& a, const Vec2& u, const std::array<double, 4>& r) {
  const Vec2 n = normalOf(u);
  double mn = INFINITY, mx = -INFINITY;
  for (double x : {r[0], r[2]})
    for (double y : {r[1], r[3]}) {
      const double s = n.dot(Vec2(x, y) - a);
      mn = std::min(mn, s);
      mx = std::max(mx, s);
    }
  return mn <= 0 && mx >= 0;
}

}  // namespace

std::string FourBar::typeName() const {
  DyadType x = a.type, y = b.type;
  if (priority(x) > priority(y)) std::swap(x, y);
  using T = DyadType;
  if (x == T::kRR && y == T::kRR) return "RRRR";
  if (x == T::kRR && y == T::kPR) return "RRRP";
  if (x == T::kRR && y == T::kRP) return "RRPR";
  if (x == T::kPR && y == T::kPR) return "PRRP";
  if (x == T::kPR && y == T::kRP) return "PRPR";
  if (x == T::kRP && y == T::kRP) return "RPPR";
  if (x == T::kRR && y == T::kPP) return "RRPP";
  if (x == T::kPR && y == T::kPP) return "PRPP";
  return std::string(toString(x)) + toString(y);
}

bool canDrive(const FourBar& fb, int driver) {
  const Dyad& D = driverDyad(fb, driver);
  const Dyad& O = otherDyad(fb, driver);
  if (D.type == DyadType::kPP) return false;
  if (D.type == DyadType::kRP) return O.type == DyadType::kRP;
  return true;
}

bool driverIsAngle(const FourBar& fb, int driver) {
  return driverDyad(fb, driver).type != DyadType::kPR;
}

double driverParameter(const FourBar& fb, int driver, const PlanarPose& pose) {
  const Dyad& D = driverDyad(fb, driver);
  switch (D.type) {
    case DyadType::kRR:
      return wrap2pi(angleOf(pose.apply(D.moving_pivot) - D.fixed_pivot));
    case DyadType::kPR:
      return D.line_direction.dot(pose.apply(D.moving_pivot) - D.line_point);
    default:
      return wrap2pi(pose.theta);
  }
}

std::optional<PlanarPose> couplerPose(const FourBar& fb, int driver, double t, int sigma) {
  if (!canDrive(fb, driver)) return std::nullopt;
  const Dyad& D = driverDyad(fb, driver);
  const Dyad& O = otherDyad(fb, driver);
  if (D.type == DyadType::kRP) {
    // RP + RP: theta = t; both fixed pivots on their moving lines: two linear equations in d,
    // (R n_k) . d = (R n_k) . f_k - h_k  (eqn S7 with theta known)
    if (sigma < 0) return std::nullopt;
    const Vec2 n1 = rotate(t, normalOf(D.line_direction)),
               n2 = rotate(t, normalOf(O.line_direction));
    const double det = cross(n1, n2);
    if (std::abs(det) < 1e-12) return std::nullopt;
    const double r1 = n1.dot(D.fixed_pivot) - normalOf(D.line_direction).dot(D.line_point);
    const double r2 = n2.dot(O.fixed_pivot) - normalOf(O.line_direction).dot(O.line_point);
    // Cramer's rule for [n1^T; n2^T] d = (r1, r2)
    return PlanarPose{t,
                      Vec2((r1 * n2.y() - r2 * n1.y()) / det, (n1.x() * r2 - n2.x() * r1) / det)};
  }
  // the driving dyad places its moving pivot P1 (eqn S9)
  const Vec2 m1 = D.moving_pivot;
  const Vec2 P1 = D.type == DyadType::kRR
                      ? Vec2(D.fixed_pivot + D.length * Vec2(std::cos(t), std::sin(t)))
                      : Vec2(D.line_point + t * D.line_direction);
  std::optional<double> theta;
  switch (O.type) {
    case DyadType::kRR: {
      // |P1 + R w - f2| = L2, w = m2 - m1: (R w) . e = (|w|^2 + |e|^2 - L2^2)/2, e = f2 - P1 (eqn
      // S10)
      const Vec2 w = O.moving_pivot - m1, e = O.fixed_pivot - P1;
      if (w.norm() < 1e-12 || e.norm() < 1e-12) return std::nullopt;
      const double k = (w.squaredNorm() + e.squaredNorm() - O.length * O.length) / 2;
      theta = solveCos(angleOf(w) - angleOf(e), k / (w.norm() * e.norm()), sigma);
      break;
    }
    case DyadType::kPR: {
      // n . (P1 + R w) = h: (R w) . n = h - n . P1 (eqn S10)
      const Vec2 w = O.moving_pivot - m1, n = normalOf(O.line_direction);
      if (w.norm() < 1e-12) return std::nullopt;
      theta =
          solveCos(angleOf(w) - angleOf(n), (n.dot(O.line_point) - n.dot(P1)) / w.norm(), sigma);
      break;
    }
    case DyadType::kRP: {
      // (R n) . (f2 - d) = h, d = P1 - R m1: (R n) . e = h - n . m1, e = f2 - P1 (eqn S10)
      const Vec2 n = normalOf(O.line_direction), e = O.fixed_pivot - P1;
      if (e.norm() < 1e-12) return std::nullopt;
      theta =
          solveCos(angleOf(n) - angleOf(e), (n.dot(O.line_point) - n.dot(m1)) / e.norm(), sigma);
      break;
    }
    case DyadType::kPP:
      if (sigma < 0) return std::nullopt;
      theta = O.angle;
      break;
  }
  if (!theta) return std::nullopt;
  return PlanarPose{*theta, P1 - rotate(*theta, m1)};
}

Evaluation evaluate(const FourBar& fb, std::span<const PlanarPose> keys, const RankOptions& opt) {
  std::optional<Evaluation> best;
  for (int driver : {0, 1}) {
    if (!canDrive(fb, driver)) continue;
    // a dyad of lower priority drives only when both are of one type (RR drives RR + PR)
    if (priority(driverDyad(fb, driver).type) > priority(otherDyad(fb, driver).type)) continue;
    Evaluation e = evaluateWith(fb, driver, keys, opt);
    if (!best || better(e, *best)) best = std::move(e);
  }
  if (!best) throw std::invalid_argument(fb.typeName() + ": no dyad of this pair can drive it");
  return *best;
}

SynthesisResult synthesize(std::span<const PlanarPose> keys, const DyadOptions& dopt,
                           const RankOptions& ropt) {
  SynthesisResult r;
  r.dyads = synthesizeDyads(keys, dopt);
  {
    Vec2 c = Vec2::Zero();
    for (const auto& k : keys) c += k.d;
    c /= double(keys.size());
    double s2 = 0;
    for (const auto& k : keys) s2 += (k.d - c).squaredNorm();
    r.scale = std::sqrt(s2 / double(keys.size()));
  }
  for (std::size_t i = 0; i < r.dyads.size(); ++i)
    for (std::size_t j = i + 1; j < r.dyads.size(); ++j) {
      FourBar fb{r.dyads[i], r.dyads[j]};
      if (priority(fb.a.type) > priority(fb.b.type)) std::swap(fb.a, fb.b);
      if (!canDrive(fb, 0) && !canDrive(fb, 1)) continue;  // PP + PP, RP + PP
      if (fb.a.type == DyadType::kRP && fb.b.type == DyadType::kRP && !canDrive(fb, 0)) continue;
      bool excluded = false;
      for (const Dyad* d : {&fb.a, &fb.b}) {
        if (ropt.pivot_region) {
          if (hasFixedPivot(*d) && !insideRegion(d->fixed_pivot, *ropt.pivot_region))
            excluded = true;
          if (d->type == DyadType::kPR &&
              !lineCrossesRegion(d->line_point, d->line_direction, *ropt.pivot_region))
            excluded = true;
        }
      }
      Evaluation e = evaluate(fb, keys, ropt);
      if (ropt.max_length)
        for (double L : e.link_lengths) excluded = excluded || L > *ropt.max_length;
      if (excluded) {
        ++r.excluded;
        continue;
      }
      r.candidates.push_back(std::move(e));
    }
  std::stable_sort(r.candidates.begin(), r.candidates.end(), better);
  return r;
}

std::vector<std::pair<double, PlanarPose>> couplerMotion(const Evaluation& e, std::size_t n) {
  std::vector<std::pair<double, PlanarPose>> out;
  if (e.keys.empty() || n < 2 || e.defects.unreachable) return out;
  const int sigma = e.keys.front().sigma;
  if (e.circuit_full) {
    const double t0 = e.keys.front().t;
    for (std::size_t j = 0; j < n; ++j) {
      const double t = t0 + e.direction * kTwoPi * double(j) / double(n - 1);
      if (auto p = couplerPose(e.linkage, e.driver, t, sigma)) out.emplace_back(t, *p);
    }
    return out;
  }
  // an interval: out on key 1's branch, back on the other (the circuit's closed loop)
  const auto [lo, hi] = e.circuit_range;
  const std::size_t half = e.two_branches ? n / 2 : n;
  for (std::size_t j = 0; j < half; ++j) {
    const double t = lo + (hi - lo) * double(j) / double(std::max<std::size_t>(half - 1, 1));
    if (auto p = couplerPose(e.linkage, e.driver, t, sigma)) out.emplace_back(t, *p);
  }
  for (std::size_t j = 0; e.two_branches && j < n - half; ++j) {
    const double t = hi - (hi - lo) * double(j) / double(std::max<std::size_t>(n - half - 1, 1));
    if (auto p = couplerPose(e.linkage, e.driver, t, -sigma)) out.emplace_back(t, *p);
  }
  return out;
}

}  // namespace dqm::synthesis
