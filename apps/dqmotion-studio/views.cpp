#include "views.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "dqm/capture/body_pose.hpp"
#include "dqm/capture/world.hpp"
#include "dqm/render/color.hpp"

namespace dqm::studio::views {
using capture::BodyPart;
using capture::PartKind;

namespace {

Vec3 landmarkW(const capture::PoseLandmark& l, int w, int h) {
  return capture::toWorld(l.x, l.y, l.z, w, h);
}

// The selection figure, unit square, v down; the figure faces the viewer (its right on the left).
struct FigurePoint {
  capture::Joint joint;
  double u, v;
};
constexpr FigurePoint kFigure[] = {
    {capture::Joint::kHead, 0.50, 0.10},          {capture::Joint::kRightShoulder, 0.38, 0.25},
    {capture::Joint::kRightElbow, 0.30, 0.40},    {capture::Joint::kRightWrist, 0.24, 0.55},
    {capture::Joint::kLeftShoulder, 0.62, 0.25},  {capture::Joint::kLeftElbow, 0.70, 0.40},
    {capture::Joint::kLeftWrist, 0.76, 0.55},     {capture::Joint::kRightHip, 0.43, 0.56},
    {capture::Joint::kRightKnee, 0.42, 0.75},     {capture::Joint::kRightAnkle, 0.41, 0.93},
    {capture::Joint::kLeftHip, 0.57, 0.56},       {capture::Joint::kLeftKnee, 0.58, 0.75},
    {capture::Joint::kLeftAnkle, 0.59, 0.93},
};
std::array<double, 2> figureAt(capture::Joint j) {
  for (const auto& p : kFigure)
    if (p.joint == j) return {p.u, p.v};
  return {0.5, 0.5};
}
std::array<double, 4> figureLimb(capture::Limb l) {
  using capture::Joint;
  using capture::Limb;
  auto seg = [](Joint a, Joint b) {
    const auto p = figureAt(a), q = figureAt(b);
    return std::array<double, 4>{p[0], p[1], q[0], q[1]};
  };
  switch (l) {
    case Limb::kSpine: return {0.5, 0.25, 0.5, 0.56};
    case Limb::kRightUpperArm: return seg(Joint::kRightShoulder, Joint::kRightElbow);
    case Limb::kRightLowerArm: return seg(Joint::kRightElbow, Joint::kRightWrist);
    case Limb::kLeftUpperArm: return seg(Joint::kLeftShoulder, Joint::kLeftElbow);
    case Limb::kLeftLowerArm: return seg(Joint::kLeftElbow, Joint::kLeftWrist);
    case Limb::kRightUpperLeg: return seg(Joint::kRightHip, Joint::kRightKnee);
    case Limb::kRightLowerLeg: return seg(Joint::kRightKnee, Joint::kRightAnkle);
    case Limb::kLeftUpperLeg: return seg(Joint::kLeftHip, Joint::kLeftKnee);
    case Limb::kLeftLowerLeg: return seg(Joint::kLeftKnee, Joint::kLeftAnkle);
  }
  return {0, 0, 0, 0};
}
double segmentDistance(double u, double v, const std::array<double, 4>& s) {
  const double dx = s[2] - s[0], dy = s[3] - s[1];
  const double len2 = dx * dx + dy * dy;
  const double k = len2 > 0 ? std::clamp(((u - s[0]) * dx + (v - s[1]) * dy) / len2, 0.0, 1.0) : 0;
  return std::hypot(u - (s[0] + k * dx), v - (s[1] + k * dy));
}

}  // namespace

render::Rgb partColor(const BodyPart& p) {
  if (p.kind == PartKind::kHand) return render::colors::kContinuous;
  const auto c = capture::color(p);
  return {c.r, c.g, c.b};
}

double limbLength(const capture::Capture& c, std::size_t track, const std::vector<capture::LandmarkFrame>& frames) {
  if (track >= c.tracks.size() || c.tracks[track].part.kind != PartKind::kLimb) return 0;
  const auto& info = capture::info(c.tracks[track].part.limb());
  double sum = 0;
  int n = 0;
  auto mid = [](const capture::PoseLandmarks& p, std::array<int, 2> ij, int w, int h) -> Vec3 {
    return 0.5 * (landmarkW(p[static_cast<std::size_t>(ij[0])], w, h) +
                  landmarkW(p[static_cast<std::size_t>(ij[1])], w, h));
  };
  const auto& src = frames;
  const bool metric = c.frame == capture::PoseFrame::kCamera;
  for (std::size_t i = 0; i < src.size(); i += std::max<std::size_t>(1, src.size() / 200)) {
    const auto& f = src[i];
    if (metric) {  // C: metres, from the pose's world landmarks (lengths do not depend on the axes)
      if (!f.pose_world) continue;
      auto at = [&](std::array<int, 2> ij) {
        const auto& a = (*f.pose_world)[static_cast<std::size_t>(ij[0])];
        const auto& b = (*f.pose_world)[static_cast<std::size_t>(ij[1])];
        return Vec3(0.5 * (a.x + b.x), 0.5 * (a.y + b.y), 0.5 * (a.z + b.z));
      };
      sum += (at(info.child) - at(info.parent)).norm();
      ++n;
      continue;
    }
    if (!f.pose) continue;
    Vec3 a = mid(*f.pose, info.parent, f.width, f.height), b = mid(*f.pose, info.child, f.width, f.height);
    if (c.mode.space == capture::Space::kPlanar) a.z() = b.z() = 0;
    sum += (b - a).norm();
    ++n;
  }
  return n ? sum / n : 0;
}

render::Scene motionScene(const capture::Capture* c, const std::vector<DesignedMotion>& motions, const ViewProps& view,
                          std::size_t activeTrack, int selectedPose, const std::vector<double>& limbs) {
  render::Scene s;
  s.white_background = view.white;
  s.density = std::clamp(view.density, 1, 100) / 100.0;
  s.object_size = std::clamp(view.object_size, 1, 100) / 100.0;
  if (!c) return s;
  auto glyphFor = [&](const BodyPart& p) {
    if (p.kind == PartKind::kLimb) return render::Glyph::kCylinder;
    if (p.kind == PartKind::kJoint) return render::Glyph::kPoint;
    if (view.frames && view.object) return render::Glyph::kFrameAndObject;
    if (view.object) return render::Glyph::kObject;
    if (view.frames) return render::Glyph::kFrame;
    return render::Glyph::kNone;
  };
  std::optional<std::size_t> activeLayer;
  for (std::size_t ti = 0; ti < c->tracks.size(); ++ti) {
    const auto& track = c->tracks[ti];
    const double limb = ti < limbs.size() ? limbs[ti] : 0.0;
    if (view.continuous && !track.poses.empty()) {
      render::PoseLayer layer;
      layer.name = capture::name(track.part);
      for (const auto& p : track.poses) layer.poses.push_back(rigidFromDualQuat(p.pose));
      layer.color = partColor(track.part);
      layer.glyph = glyphFor(track.part);
      layer.limb_length = limb;
      layer.trajectory = view.trajectory;
      if (ti == activeTrack) activeLayer = s.layers.size();
      s.layers.push_back(std::move(layer));
    }
    if (view.key_positions && !track.key_positions.empty()) {
      render::PoseLayer layer;
      layer.name = capture::name(track.part) + " key positions";
      for (const auto& p : track.key_positions) layer.poses.push_back(rigidFromDualQuat(p.pose));
      layer.color = view.white ? render::colors::kKeyPositionsOnWhite : render::colors::kKeyPositions;
      layer.glyph = glyphFor(track.part);
      if (layer.glyph == render::Glyph::kNone) layer.glyph = render::Glyph::kFrame;
      layer.limb_length = limb;
      layer.glyph_scale = 1.3;
      layer.full_density = true;
      s.layers.push_back(std::move(layer));
    }
  }
  for (const auto& m : motions) {
    if (!m.error.empty()) continue;
    render::PoseLayer layer;
    layer.name = m.label;
    layer.poses = m.poses;
    layer.color = motionColor(m.type);
    layer.glyph = glyphFor(c->tracks[m.track].part);
    layer.limb_length = m.track < limbs.size() ? limbs[m.track] : 0.0;
    layer.trajectory = true;
    layer.tint_frames = true;
    s.layers.push_back(std::move(layer));
  }
  if (activeLayer && selectedPose >= 0)
    s.selected = render::Scene::Selection{*activeLayer, static_cast<std::size_t>(selectedPose)};
  return s;
}

render::Scene skeletonScene(const capture::LandmarkFrame* f, const std::vector<capture::LandmarkFrame>& seen,
                            const PartSelection& sel, bool white) {
  render::Scene s;
  s.white_background = white;
  s.glyph_length = 30;
  s.object_size = 1;
    if (!f || !f->pose) return s;
  const auto& P = *f->pose;
  auto W = [&](int i) { return landmarkW(P[static_cast<std::size_t>(i)], f->width, f->height); };
  auto points = [&](std::initializer_list<int> idx, double scale, render::Rgb color) {
    render::PoseLayer layer;
    layer.glyph = render::Glyph::kPoint;
    layer.glyph_scale = scale;
    layer.color = color;
    layer.full_density = true;
    for (int i : idx) {
      RigidTransform T;
      T.d = W(i);
      layer.poses.push_back(T);
    }
    s.layers.push_back(std::move(layer));
  };
  const render::Rgb fg = white ? render::colors::kBlack : render::colors::kWhite;
  // docs/seed_app.md "Skeleton pane": landmarks 0,2,5,7,8 small, 11-16 and 23-28 large.
  points({0, 2, 5, 7, 8}, 0.6, fg);
  points({11, 12, 13, 14, 15, 16, 23, 24, 25, 26, 27, 28}, 1.2, fg);
  for (auto chain : {std::vector<int>{15, 13, 11, 23, 25, 27}, std::vector<int>{16, 14, 12, 24, 26, 28},
                     std::vector<int>{11, 12}, std::vector<int>{23, 24}, std::vector<int>{7, 2, 0, 5, 8}}) {
    render::LineLayer line;
    line.color = fg;
    for (int i : chain) line.points.push_back(W(i));
    s.lines.push_back(std::move(line));
  }
  // Trajectories of the tracked points: the wrist (hand capture), the selected joints, the
  // selected limbs' parent joints.
  std::vector<std::pair<std::vector<int>, render::Rgb>> tracked;
  if (sel.type == CaptureType::kJoint)
    for (auto j : sel.joints) tracked.push_back({{capture::info(j).landmark}, partColor(BodyPart::of(j))});
  else if (sel.type == CaptureType::kLimb)
    for (auto l : sel.limbs) {
      const auto& in = capture::info(l);
      tracked.push_back({{in.parent[0], in.parent[1]}, partColor(BodyPart::of(l))});
    }
  else
    tracked.push_back({{capture::pose::kRightWrist}, render::colors::kContinuous});
  for (const auto& [idx, color] : tracked) {
    render::LineLayer trail;
    trail.color = color;
    const std::size_t from = seen.size() > 600 ? seen.size() - 600 : 0;
    for (std::size_t k = from; k < seen.size(); ++k) {
      const auto& h = seen[k];
      if (!h.pose) continue;
      Vec3 p = Vec3::Zero();
      for (int i : idx) p += landmarkW((*h.pose)[static_cast<std::size_t>(i)], h.width, h.height);
      trail.points.push_back(p / static_cast<double>(idx.size()));
    }
    s.lines.push_back(std::move(trail));
  }
  return s;
}

render::OrbitCamera skeletonCamera(const capture::LandmarkFrame* f, double aspect) {
  const double w = f && f->width > 0 ? f->width : 640, h = f && f->height > 0 ? f->height : 480;
  render::OrbitCamera cam;
  cam.frame(render::Box3(Vec3(-w / 2, -h / 2, -50), Vec3(w / 2, h / 2, 50)), render::View::kFront, aspect);
  return cam;
}

std::vector<FigureItem> selectionFigure(const PartSelection& sel) {
  std::vector<FigureItem> out;
  for (const auto& l : capture::allLimbs()) {
    const auto s = figureLimb(l.limb);
    out.push_back({BodyPart::of(l.limb), s[0], s[1], s[2], s[3], partColor(BodyPart::of(l.limb)),
                   sel.limbs.count(l.limb) != 0});
  }
  for (const auto& j : capture::allJoints()) {
    const auto p = figureAt(j.joint);
    out.push_back({BodyPart::of(j.joint), p[0], p[1], p[0], p[1], partColor(BodyPart::of(j.joint)),
                   sel.joints.count(j.joint) != 0});
  }
  return out;
}

std::optional<BodyPart> figurePartAt(CaptureType type, double u, double v, double radius) {
  std::optional<BodyPart> best;
  double bestD = radius;
  if (type == CaptureType::kJoint) {
    for (const auto& p : kFigure) {
      const double d = std::hypot(u - p.u, v - p.v);
      if (d <= bestD) {
        bestD = d;
        best = BodyPart::of(p.joint);
      }
    }
  } else if (type == CaptureType::kLimb) {
    for (const auto& l : capture::allLimbs()) {
      const double d = segmentDistance(u, v, figureLimb(l.limb));
      if (d <= bestD) {
        bestD = d;
        best = BodyPart::of(l.limb);
      }
    }
  }
  return best;
}

VideoOverlay videoOverlay(const capture::LandmarkFrame* f, const capture::Recorder* rec) {
  VideoOverlay o;
  if (f) {
    o.width = f->width > 0 ? f->width : 640;
    o.height = f->height > 0 ? f->height : 480;
    if (f->pose)
      for (const auto& l : *f->pose) {
        o.pose.push_back({l.x * o.width, l.y * o.height});
        o.pose_visibility.push_back(l.visibility);
      }
    if (f->left_hand)
      for (const auto& l : *f->left_hand) o.left_hand.push_back({l.x * o.width, l.y * o.height});
    if (f->right_hand)
      for (const auto& l : *f->right_hand) o.right_hand.push_back({l.x * o.width, l.y * o.height});
  }
  if (rec && rec->options().control == capture::StartStop::kGesture) {
    const auto px = rec->options().gesture.circle.inImage(o.width, o.height);
    o.show_circle = true;
    o.cx = px.cx;
    o.cy = px.cy;
    o.r = px.r;
    const auto& g = rec->gestureState();
    o.phase = std::string(capture::toString(g.phase));
    o.seconds_left = g.seconds_left;
    o.circle_armed = g.phase == capture::GesturePhase::kRecording;
  }
  o.recording = rec && rec->recording();
  if (o.phase.empty()) o.phase = o.recording ? "recording" : "idle";
  return o;
}

std::vector<PlotLine> plotLines(const capture::Track* t, std::size_t track, const std::vector<DesignedMotion>& motions) {
  std::vector<PlotLine> out;
  if (!t) return out;
  auto add = [&](std::string label, render::Rgb color, bool dashed, const std::vector<double>& ts,
                 const std::vector<RigidTransform>& poses) {
    PlotLine line{std::move(label), color, dashed, ts, {}};
    for (const auto& p : poses) {
      for (int k = 0; k < 3; ++k) line.v[static_cast<std::size_t>(k)].push_back(p.d[k]);
      line.v[3].push_back(std::acos(std::clamp((p.R.trace() - 1) / 2, -1.0, 1.0)) * 180.0 / 3.14159265358979323846);
    }
    out.push_back(std::move(line));
  };
  const double t0 = t->poses.empty() ? (t->key_positions.empty() ? 0 : t->key_positions.front().t) : t->poses.front().t;
  const double t1 = t->poses.empty() ? (t->key_positions.empty() ? 1 : t->key_positions.back().t) : t->poses.back().t;
  std::vector<double> ts;
  std::vector<RigidTransform> poses;
  for (const auto& p : t->poses) {
    ts.push_back(p.t);
    poses.push_back(rigidFromDualQuat(p.pose));
  }
  if (!poses.empty()) add("captured", partColor(t->part), true, ts, poses);
  ts.clear();
  poses.clear();
  for (const auto& p : t->key_positions) {
    ts.push_back(p.t);
    poses.push_back(rigidFromDualQuat(p.pose));
  }
  if (!poses.empty()) add("key positions", render::Rgb{128, 128, 128}, true, ts, poses);
  for (const auto& m : motions) {
    if (m.track != track || !m.error.empty()) continue;
    // Designed motions are drawn over the captured time span: u in [0,1] -> [t0, t1].
    std::vector<double> mt;
    for (std::size_t k = 0; k < m.poses.size(); ++k)
      mt.push_back(t0 + (t1 - t0) * (m.poses.size() > 1 ? double(k) / double(m.poses.size() - 1) : 0.0));
    add(m.label, motionColor(m.type), false, mt, m.poses);
  }
  return out;
}

}  // namespace dqm::studio::views
