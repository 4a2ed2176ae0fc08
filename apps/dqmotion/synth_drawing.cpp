// The drawings of a synthesized linkage (issue 18 item 4): see synth_drawing.hpp.
#include "synth_drawing.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "dqm/io/number_format.hpp"

#if DQM_HAVE_VIDEO
#include <opencv2/imgproc.hpp>
#endif

namespace dqm::cli {

namespace {

using synthesis::Dyad;
using synthesis::DyadType;
using synthesis::PlanarPose;
using V2 = Eigen::Vector2d;
using V3 = Eigen::Vector3d;

constexpr Rgb kBlack{0, 0, 0}, kWhite{255, 255, 255}, kGrey{170, 170, 170}, kBlue{31, 119, 180},
    kRed{214, 39, 40}, kGreen{44, 160, 44}, kKeyX{230, 0, 0}, kKeyY{0, 150, 0}, kDark{68, 68, 68};

std::string hex(Rgb c) {
  char b[8];
  std::snprintf(b, sizeof b, "#%02x%02x%02x", c.r, c.g, c.b);
  return b;
}

V2 rot2(double th, const V2& p) {
  return {std::cos(th) * p.x() - std::sin(th) * p.y(), std::sin(th) * p.x() + std::cos(th) * p.y()};
}

/// The planar linkage at one pose: links, coupler, moving pivots (opacity o).
void drawPlanarLinkage(Canvas& c, const synthesis::FourBar& L, const PlanarPose& p, double span,
                       double o) {
  std::vector<V2> moving;
  for (const Dyad* d : {&L.a, &L.b}) {
    if (d->type == DyadType::kRR) {
      const V2 P = p.apply(d->moving_pivot);
      c.line(d->fixed_pivot, P, kBlue, 2, false, o);
      moving.push_back(P);
    } else if (d->type == DyadType::kPR) {
      moving.push_back(p.apply(d->moving_pivot));
    } else if (d->type == DyadType::kRP) {
      const V2 q = p.apply(d->line_point), u = rot2(p.theta, d->line_direction);
      c.line(q - span * u, q + span * u, kGreen, 2, false, o);
    }
  }
  if (moving.size() == 2) c.line(moving[0], moving[1], kRed, 3, false, o);
  for (const V2& P : moving) c.line(P, p.d, kRed, 1, false, o);
  for (const V2& P : moving) c.dots.push_back({P, 4, kWhite, kBlack, false});
}

double planarSpan(const synthesis::Evaluation& e, std::span<const PlanarPose> keys) {
  const auto& L = e.linkage;
  std::vector<V2> pts;
  for (const auto& k : keys) pts.push_back(k.d);
  for (const Dyad* d : {&L.a, &L.b})
    if (d->type == DyadType::kRR || d->type == DyadType::kRP) pts.push_back(d->fixed_pivot);
  for (const auto& kf : e.keys)
    for (const Dyad* d : {&L.a, &L.b})
      if (d->type == DyadType::kRR || d->type == DyadType::kPR)
        pts.push_back(kf.pose.apply(d->moving_pivot));
  V2 lo = pts.front(), hi = pts.front();
  for (const auto& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return std::max({hi.x() - lo.x(), hi.y() - lo.y(), 1e-9});
}

/// Everything but the linkage: the coupler curve, fixed lines, fixed pivots, the keys' frames
/// (their numbers when `numbers`), at opacity o.
void planarBackground(Canvas& c, const synthesis::Evaluation& e, std::span<const PlanarPose> keys,
                      double span, double o, bool numbers) {
  const auto& L = e.linkage;
  const auto m = synthesis::couplerMotion(e, 721);
  std::vector<V2> curve;
  for (const auto& [t, p] : m) curve.push_back(p.d);
  c.polyline(curve, kGrey, 1);
  for (const Dyad* d : {&L.a, &L.b})
    if (d->type == DyadType::kPR)
      c.line(d->line_point - 3 * span * d->line_direction,
             d->line_point + 3 * span * d->line_direction, kDark, 1, true);
  const double a = 0.08 * span;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const PlanarPose& k = keys[i];
    c.line(k.d, k.apply(V2(a, 0)), kKeyX, 1.5, false, o);
    c.line(k.d, k.apply(V2(0, a)), kKeyY, 1.5, false, o);
    if (numbers) c.texts.push_back({k.d, std::to_string(i + 1)});
  }
}

void planarFixedPivots(Canvas& c, const synthesis::FourBar& L) {
  for (const Dyad* d : {&L.a, &L.b})
    if (d->type == DyadType::kRR || d->type == DyadType::kRP)
      c.dots.push_back({d->fixed_pivot, 5, kBlack, kBlack, true});
}

// ---- spherical: orthographic view of the unit sphere ------------------------------------------

struct View {
  V3 x, y, z;  ///< screen right, screen up, toward the viewer
  V2 operator()(const V3& p) const { return {p.dot(x), p.dot(y)}; }
  bool front(const V3& p) const { return p.dot(z) >= -1e-9; }
};

View viewOf(const synthesis::SphericalFourBar& L) {
  View v;
  v.z = L.a.fixed_axis + L.b.fixed_axis;
  if (v.z.norm() < 1e-6) v.z = L.a.fixed_axis;
  v.z.normalize();
  // screen up: the world's z where it is not the view direction, else y
  V3 up = std::abs(v.z.z()) < 0.9 ? V3::UnitZ() : V3::UnitY();
  v.x = up.cross(v.z).normalized();
  v.y = v.z.cross(v.x);
  return v;
}

/// The great-circle arc from a to b (unit), its far side faint.
void arc(Canvas& c, const View& v, const V3& a, const V3& b, Rgb col, double w, double o,
         bool dashed = false) {
  const double ang = std::atan2(a.cross(b).norm(), a.dot(b));
  const int n = std::max(2, int(ang / 0.05) + 2);
  V3 prev = a;
  for (int i = 1; i <= n; ++i) {
    const double s = double(i) / n;
    // slerp (Shoemake 1985): sin((1-s) ang) / sin ang a + sin(s ang) / sin ang b
    const V3 p =
        ang > 1e-9 ? V3((std::sin((1 - s) * ang) * a + std::sin(s * ang) * b) / std::sin(ang)) : a;
    const bool front = v.front(prev) && v.front(p);
    c.line(v(prev), v(p), col, w, dashed, front ? o : 0.3 * o);
    prev = p;
  }
}

void sphereOutline(Canvas& c) {
  std::vector<V2> ring;
  for (int i = 0; i <= 180; ++i) {
    const double a = 2 * std::numbers::pi * i / 180;
    ring.emplace_back(std::cos(a), std::sin(a));
  }
  c.polyline(ring, kGrey, 1);
}

void drawSphericalLinkage(Canvas& c, const View& v, const synthesis::SphericalFourBar& L,
                          const Eigen::Matrix3d& R, double o) {
  const V3 w1 = R * L.a.moving_axis, w2 = R * L.b.moving_axis;
  arc(c, v, L.a.fixed_axis, w1, kBlue, 2, o);
  arc(c, v, L.b.fixed_axis, w2, kBlue, 2, o);
  arc(c, v, w1, w2, kRed, 3, o);
  for (const V3& w : {w1, w2})
    c.dots.push_back({v(w), 4, v.front(w) ? kWhite : kGrey, kBlack, false});
}

void sphericalBackground(Canvas& c, const View& v, const synthesis::SphericalEvaluation& e,
                         std::span<const Eigen::Matrix3d> keys, double o, bool numbers) {
  const auto& L = e.linkage;
  sphereOutline(c);
  // the paths of both moving axes over key 1's circuit
  const auto m = synthesis::sphericalCouplerMotion(e, 721);
  for (const V3& ax : {L.a.moving_axis, L.b.moving_axis}) {
    for (std::size_t i = 1; i < m.size(); ++i) {
      const V3 p = m[i - 1].second * ax, q = m[i].second * ax;
      c.line(v(p), v(q), kGrey, 1, false, v.front(p) ? 1.0 : 0.4);
    }
  }
  arc(c, v, L.a.fixed_axis, L.b.fixed_axis, kDark, 1, 1, true);  // the ground
  // the keys: where their rotations put both moving axes (green), numbered at the first
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const V3 p = keys[i] * L.a.moving_axis, q = keys[i] * L.b.moving_axis;
    c.line(v(p), v(q), kKeyY, 1.5, false, o);
    c.dots.push_back({v(p), 2.5, kKeyY, kKeyY, false});
    c.dots.push_back({v(q), 2.5, kKeyY, kKeyY, false});
    if (numbers) c.texts.push_back({v(p), std::to_string(i + 1)});
  }
}

void sphericalFixed(Canvas& c, const View& v, const synthesis::SphericalFourBar& L) {
  for (const V3& u : {L.a.fixed_axis, L.b.fixed_axis})
    c.dots.push_back({v(u), 5, kBlack, kBlack, true});
}

}  // namespace

void Canvas::fitView() {
  bool any = false;
  V2 a = V2::Zero(), b = V2::Zero();
  auto add = [&](const V2& p) {
    if (!p.allFinite()) return;
    if (!any) a = b = p, any = true;
    a = a.cwiseMin(p);
    b = b.cwiseMax(p);
  };
  for (const auto& l : lines) add(l.a), add(l.b);
  for (const auto& d : dots) add(d.c);
  for (const auto& t : texts) add(t.p);
  const double span = std::max({b.x() - a.x(), b.y() - a.y(), 1e-9});
  lo = a - V2::Constant(0.1 * span);
  hi = b + V2::Constant(0.1 * span);
}

std::array<int, 2> canvasSize(const Canvas& c, int width) {
  const double s = width / std::max(c.hi.x() - c.lo.x(), 1e-300);
  return {width, std::max(2, int(std::lround((c.hi.y() - c.lo.y()) * s)))};
}

std::string toSvg(const Canvas& c, int width) {
  const auto [W, H] = canvasSize(c, width);
  const double s = W / (c.hi.x() - c.lo.x());
  auto X = [&](const V2& p) { return io::formatDouble((p.x() - c.lo.x()) * s); };
  auto Y = [&](const V2& p) { return io::formatDouble((c.hi.y() - p.y()) * s); };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" viewBox=\"0 0 " << W << " " << H << "\">\n";
  o << "<title>" << c.title << "</title>\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (const auto& l : c.lines) {
    o << "<line x1=\"" << X(l.a) << "\" y1=\"" << Y(l.a) << "\" x2=\"" << X(l.b) << "\" y2=\""
      << Y(l.b) << "\" stroke=\"" << hex(l.color) << "\" stroke-width=\""
      << io::formatDouble(l.width) << "\"";
    if (l.dashed) o << " stroke-dasharray=\"6 4\"";
    if (l.opacity < 1) o << " opacity=\"" << io::formatDouble(l.opacity) << "\"";
    o << "/>\n";
  }
  for (const auto& d : c.dots) {
    if (d.square)
      o << "<rect x=\"" << io::formatDouble((d.c.x() - c.lo.x()) * s - d.radius) << "\" y=\""
        << io::formatDouble((c.hi.y() - d.c.y()) * s - d.radius) << "\" width=\""
        << io::formatDouble(2 * d.radius) << "\" height=\"" << io::formatDouble(2 * d.radius)
        << "\" fill=\"" << hex(d.fill) << "\"/>\n";
    else
      o << "<circle cx=\"" << X(d.c) << "\" cy=\"" << Y(d.c) << "\" r=\""
        << io::formatDouble(d.radius) << "\" fill=\"" << hex(d.fill) << "\" stroke=\""
        << hex(d.stroke) << "\"/>\n";
  }
  for (const auto& t : c.texts)
    o << "<text x=\"" << X(t.p) << "\" y=\"" << Y(t.p) << "\" font-size=\"12\" dx=\"4\" dy=\"-4\">"
      << t.text << "</text>\n";
  o << "</svg>\n";
  return o.str();
}

#if DQM_HAVE_VIDEO
cv::Mat toImage(const Canvas& c, int w, int h) {
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const double s = std::min(w / (c.hi.x() - c.lo.x()), h / (c.hi.y() - c.lo.y()));
  const double ox = (w - (c.hi.x() - c.lo.x()) * s) / 2, oy = (h - (c.hi.y() - c.lo.y()) * s) / 2;
  // fixed-point coordinates (4 fractional bits) for anti-aliased sub-pixel lines
  constexpr int kShift = 4;
  constexpr double kOne = 1 << kShift;
  auto P = [&](const V2& p) {
    return cv::Point(int(std::lround((ox + (p.x() - c.lo.x()) * s) * kOne)),
                     int(std::lround((oy + (c.hi.y() - p.y()) * s) * kOne)));
  };
  auto col = [](Rgb k, double o) {  // over white
    auto m = [&](unsigned char v) { return 255 * (1 - o) + v * o; };
    return cv::Scalar(m(k.b), m(k.g), m(k.r));
  };
  for (const auto& l : c.lines) {
    const int th = std::max(1, int(std::lround(l.width)));
    if (!l.dashed) {
      cv::line(img, P(l.a), P(l.b), col(l.color, l.opacity), th, cv::LINE_AA, kShift);
      continue;
    }
    const double len = (l.b - l.a).norm() * s;  // pixels
    const int n = std::max(1, int(len / 10));
    for (int i = 0; i < n; ++i) {
      const V2 a = l.a + (l.b - l.a) * (double(i) / n);
      const V2 b = l.a + (l.b - l.a) * ((i + 0.6) / n);
      cv::line(img, P(a), P(b), col(l.color, l.opacity), th, cv::LINE_AA, kShift);
    }
  }
  for (const auto& d : c.dots) {
    const int r = int(std::lround(d.radius * kOne));
    if (d.square) {
      const cv::Point q = P(d.c);
      cv::rectangle(img, cv::Point(q.x - r, q.y - r), cv::Point(q.x + r, q.y + r), col(d.fill, 1),
                    cv::FILLED, cv::LINE_AA, kShift);
    } else {
      cv::circle(img, P(d.c), r, col(d.fill, 1), cv::FILLED, cv::LINE_AA, kShift);
      cv::circle(img, P(d.c), r, col(d.stroke, 1), 1, cv::LINE_AA, kShift);
    }
  }
  for (const auto& t : c.texts) {
    const cv::Point q = P(t.p);
    cv::putText(img, t.text, cv::Point(q.x / int(kOne) + 4, q.y / int(kOne) - 4),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  if (!c.title.empty())
    cv::putText(img, c.title, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
  return img;
}
#endif

Canvas planarDrawing(const synthesis::Evaluation& e, std::span<const PlanarPose> keys) {
  Canvas c;
  c.title = e.linkage.typeName() + " four-bar at every key (dqmotion synthesize)";
  const double span = planarSpan(e, keys);
  planarBackground(c, e, keys, span, 1, true);
  for (const auto& kf : e.keys)
    if (!e.defects.unreachable) drawPlanarLinkage(c, e.linkage, kf.pose, span, 0.8);
  planarFixedPivots(c, e.linkage);
  c.fitView();
  return c;
}

Canvas planarFrame(const synthesis::Evaluation& e, std::span<const PlanarPose> keys,
                   const PlanarPose& pose, const std::string& caption) {
  Canvas c;
  c.title = caption;
  const double span = planarSpan(e, keys);
  planarBackground(c, e, keys, span, 0.35, true);
  drawPlanarLinkage(c, e.linkage, pose, span, 1);
  planarFixedPivots(c, e.linkage);
  c.fitView();
  return c;
}

Canvas sphericalDrawing(const synthesis::SphericalEvaluation& e,
                        std::span<const Eigen::Matrix3d> keys) {
  Canvas c;
  c.title =
      "spherical RRRR four-bar at every key, unit sphere seen along the mean fixed axis "
      "(dqmotion synthesize)";
  const View v = viewOf(e.linkage);
  sphericalBackground(c, v, e, keys, 1, true);
  if (!e.unreachable)
    for (const auto& kf : e.keys) drawSphericalLinkage(c, v, e.linkage, kf.rotation, 0.8);
  sphericalFixed(c, v, e.linkage);
  c.lo = V2(-1.15, -1.15);
  c.hi = V2(1.15, 1.15);
  return c;
}

Canvas sphericalFrame(const synthesis::SphericalEvaluation& e,
                      std::span<const Eigen::Matrix3d> keys, const Eigen::Matrix3d& rotation,
                      const std::string& caption) {
  Canvas c;
  c.title = caption;
  const View v = viewOf(e.linkage);
  sphericalBackground(c, v, e, keys, 0.35, true);
  drawSphericalLinkage(c, v, e.linkage, rotation, 1);
  sphericalFixed(c, v, e.linkage);
  c.lo = V2(-1.15, -1.15);
  c.hi = V2(1.15, 1.15);
  return c;
}

}  // namespace dqm::cli
