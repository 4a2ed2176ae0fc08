// dqmotion io: glTF 2.0 export and reader through tinygltf (layout and conventions: gltf.hpp).
#include "dqm/io/gltf.hpp"

#include <tiny_gltf.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "dqm/io/atomic_file.hpp"
#include "dqm/io/error.hpp"

namespace dqm::io {

namespace {

using Vec3f = std::array<float, 3>;

/// MediaPipe Pose's POSE_CONNECTIONS (mediapipe/python/solutions/pose_connections.py): the
/// segments drawn between the 33 landmarks.
constexpr std::array<std::array<int, 2>, 35> kPoseConnections = {{
    {0, 1},   {1, 2},   {2, 3},   {3, 7},   {0, 4},   {4, 5},   {5, 6},   {6, 8},   {9, 10},
    {11, 12}, {11, 13}, {13, 15}, {15, 17}, {15, 19}, {15, 21}, {17, 19}, {12, 14}, {14, 16},
    {16, 18}, {16, 20}, {16, 22}, {18, 20}, {11, 23}, {12, 24}, {23, 24}, {23, 25}, {24, 26},
    {25, 27}, {26, 28}, {27, 29}, {28, 30}, {29, 31}, {30, 32}, {27, 31}, {28, 32},
}};

// Sizes of the glyphs, metres.
constexpr float kMarkerRadius = 0.015f;
constexpr float kBoneHalfWidth = 0.006f;
constexpr float kTriadLength = 0.06f, kTriadHalfWidth = 0.003f;

/// One sampled node: per sample a time, a translation, a rotation (x, y, z, w) and whether it is
/// present (a gap is scale 0).
struct Samples {
  std::vector<double> t;
  std::vector<Vec3> d;
  std::vector<Quaternion> q;
  std::vector<Vec3> scale;
  bool rotates = false, scales = false;
};

tinygltf::Value num(double x) {
  return tinygltf::Value(x);
}
tinygltf::Value str(const std::string& s) {
  return tinygltf::Value(s);
}

/// Shortest-arc rotation taking +Y onto the direction of v (half-angle form of the axis-angle
/// rotation, e.g. Melax, "The Shortest Arc Quaternion", Game Programming Gems 1 §2.10).
Quaternion fromYTo(const Vec3& v) {
  const double n = v.norm();
  if (!(n > 0)) return Quaternion::identity();
  const Vec3 u = v / n;
  const Vec3 y(0, 1, 0);
  const double c = y.dot(u);
  if (c < -1 + 1e-12) return {1, 0, 0, 0};  // half a turn about x
  const Vec3 a = y.cross(u);
  return Quaternion(a.x(), a.y(), a.z(), 1 + c).normalized();
}

class Builder {
 public:
  Builder() {
    model_.asset.version = "2.0";
    model_.asset.generator = "dqmotion";
    model_.buffers.emplace_back();
    model_.scenes.emplace_back();
    model_.scenes[0].name = "dqmotion";
    model_.defaultScene = 0;
  }
  tinygltf::Model& model() { return model_; }

  int view(const void* data, std::size_t bytes, int target) {
    auto& b = model_.buffers[0].data;
    while (b.size() % 4) b.push_back(0);  // glTF 2.0 §3.6.2.4: aligned accessors
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = b.size();
    v.byteLength = bytes;
    if (target) v.target = target;
    const auto* p = static_cast<const unsigned char*>(data);
    b.insert(b.end(), p, p + bytes);
    model_.bufferViews.push_back(v);
    return static_cast<int>(model_.bufferViews.size() - 1);
  }
  /// A float accessor of `components` numbers per element, with its min/max (required for
  /// POSITION and animation inputs, glTF 2.0 §5.1.1).
  int floats(const std::vector<float>& x, int components, int type, int target = 0) {
    tinygltf::Accessor a;
    a.bufferView = view(x.data(), x.size() * sizeof(float), target);
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.count = x.size() / static_cast<std::size_t>(components);
    a.type = type;
    a.minValues.assign(static_cast<std::size_t>(components),
                       std::numeric_limits<double>::infinity());
    a.maxValues.assign(static_cast<std::size_t>(components),
                       -std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < x.size(); ++i) {
      const std::size_t c = i % static_cast<std::size_t>(components);
      a.minValues[c] = std::min(a.minValues[c], static_cast<double>(x[i]));
      a.maxValues[c] = std::max(a.maxValues[c], static_cast<double>(x[i]));
    }
    model_.accessors.push_back(a);
    return static_cast<int>(model_.accessors.size() - 1);
  }
  int indices(const std::vector<std::uint16_t>& ix) {
    tinygltf::Accessor a;
    a.bufferView =
        view(ix.data(), ix.size() * sizeof(std::uint16_t), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    a.count = ix.size();
    a.type = TINYGLTF_TYPE_SCALAR;
    model_.accessors.push_back(a);
    return static_cast<int>(model_.accessors.size() - 1);
  }
  int material(const std::string& name, std::array<double, 3> rgb) {
    tinygltf::Material m;
    m.name = name;
    m.pbrMetallicRoughness.baseColorFactor = {rgb[0], rgb[1], rgb[2], 1.0};
    m.pbrMetallicRoughness.metallicFactor = 0.0;
    m.pbrMetallicRoughness.roughnessFactor = 0.8;
    model_.materials.push_back(m);
    return static_cast<int>(model_.materials.size() - 1);
  }
  /// A flat-shaded triangle soup (3 vertices per face) as one primitive.
  tinygltf::Primitive primitive(const std::vector<Vec3f>& tri, int mat) {
    std::vector<float> pos, nor;
    std::vector<std::uint16_t> ix;
    for (std::size_t f = 0; f + 2 < tri.size(); f += 3) {
      const Vec3 a(tri[f][0], tri[f][1], tri[f][2]), b(tri[f + 1][0], tri[f + 1][1], tri[f + 1][2]),
          c(tri[f + 2][0], tri[f + 2][1], tri[f + 2][2]);
      const Vec3 n =
          (b - a).cross(c - a).normalized();  // counter-clockwise = front (glTF §3.7.2.1)
      for (std::size_t k = 0; k < 3; ++k) {
        for (int i = 0; i < 3; ++i) pos.push_back(tri[f + k][static_cast<std::size_t>(i)]);
        for (int i = 0; i < 3; ++i) nor.push_back(static_cast<float>(n[i]));
        ix.push_back(static_cast<std::uint16_t>(ix.size()));
      }
    }
    tinygltf::Primitive p;
    p.attributes["POSITION"] = floats(pos, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER);
    p.attributes["NORMAL"] = floats(nor, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER);
    p.indices = indices(ix);
    p.material = mat;
    p.mode = TINYGLTF_MODE_TRIANGLES;
    return p;
  }
  int mesh(const std::string& name, std::vector<tinygltf::Primitive> prims) {
    tinygltf::Mesh m;
    m.name = name;
    m.primitives = std::move(prims);
    model_.meshes.push_back(std::move(m));
    return static_cast<int>(model_.meshes.size() - 1);
  }
  /// A node named `name` (made unique with _2, _3, ...: loaders rename duplicates their own way).
  int node(const std::string& name, int parent, int mesh = -1) {
    tinygltf::Node n;
    n.name = name;
    for (int k = 2; !names_.insert(n.name).second; ++k) n.name = name + "_" + std::to_string(k);
    n.mesh = mesh;
    model_.nodes.push_back(std::move(n));
    const int i = static_cast<int>(model_.nodes.size() - 1);
    if (parent < 0)
      model_.scenes[0].nodes.push_back(i);
    else
      model_.nodes[static_cast<std::size_t>(parent)].children.push_back(i);
    return i;
  }
  tinygltf::Node& at(int i) { return model_.nodes[static_cast<std::size_t>(i)]; }

  /// Animate node `n` with `s` in animation `anim` (LINEAR channels; glTF 2.0 §3.11).
  void animate(tinygltf::Animation& anim, int n, const Samples& s) {
    std::vector<float> t, d, q, sc;
    for (std::size_t k = 0; k < s.t.size(); ++k) {
      t.push_back(static_cast<float>(s.t[k]));
      for (int i = 0; i < 3; ++i) d.push_back(static_cast<float>(s.d[k][i]));
      if (s.rotates)
        for (double v : s.q[k].array()) q.push_back(static_cast<float>(v));
      if (s.scales)
        for (int i = 0; i < 3; ++i) sc.push_back(static_cast<float>(s.scale[k][i]));
    }
    const int input = floats(t, 1, TINYGLTF_TYPE_SCALAR);
    auto channel = [&](const std::vector<float>& out, int comps, int type, const char* path) {
      tinygltf::AnimationSampler smp;
      smp.input = input;
      smp.output = floats(out, comps, type);
      smp.interpolation = "LINEAR";
      anim.samplers.push_back(smp);
      tinygltf::AnimationChannel ch;
      ch.sampler = static_cast<int>(anim.samplers.size() - 1);
      ch.target_node = n;
      ch.target_path = path;
      anim.channels.push_back(ch);
    };
    channel(d, 3, TINYGLTF_TYPE_VEC3, "translation");
    if (s.rotates) channel(q, 4, TINYGLTF_TYPE_VEC4, "rotation");
    if (s.scales) channel(sc, 3, TINYGLTF_TYPE_VEC3, "scale");
    // the node's rest transform: its first sample (what a loader shows without the animation)
    auto& nd = at(n);
    nd.translation = {s.d[0].x(), s.d[0].y(), s.d[0].z()};
    if (s.rotates) nd.rotation = {s.q[0].x, s.q[0].y, s.q[0].z, s.q[0].w};
    if (s.scales) nd.scale = {s.scale[0].x(), s.scale[0].y(), s.scale[0].z()};
  }

 private:
  tinygltf::Model model_;
  std::set<std::string> names_;
};

/// The 12 triangles of an axis-aligned box (counter-clockwise seen from outside).
std::vector<Vec3f> box(Vec3f lo, Vec3f hi) {
  auto P = [&](int i) {
    return Vec3f{i & 1 ? hi[0] : lo[0], i & 2 ? hi[1] : lo[1], i & 4 ? hi[2] : lo[2]};
  };
  // corners by bits (x, y, z); faces as quads a b c d counter-clockwise from outside
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  std::vector<Vec3f> tri;
  for (const auto& q : quads) {
    for (int i : {q[0], q[1], q[2], q[0], q[2], q[3]}) tri.push_back(P(i));
  }
  return tri;
}

std::vector<Vec3f> octahedron(float r) {
  const Vec3f X{r, 0, 0}, x{-r, 0, 0}, Y{0, r, 0}, y{0, -r, 0}, Z{0, 0, r}, z{0, 0, -r};
  return {X, Y, Z, Y, x, Z, x, y, Z, y, X, Z, Y, X, z, x, Y, z, y, x, z, X, y, z};
}

struct Meshes {
  int marker = -1, bone = -1, triad = -1, object = -1;
};

Meshes makeMeshes(Builder& b) {
  Meshes m;
  // docs/seed_app.md "3D view": +x blue, +y green, +z purple
  const int blue = b.material("axis_x", {0.1, 0.3, 1.0});
  const int green = b.material("axis_y", {0.1, 0.8, 0.2});
  const int purple = b.material("axis_z", {0.7, 0.2, 0.8});
  const int white = b.material("landmark", {0.95, 0.95, 0.95});
  const int grey = b.material("bone", {0.6, 0.6, 0.65});
  const int orange = b.material("object", {1.0, 0.55, 0.1});
  const float L = kTriadLength, w = kTriadHalfWidth;
  auto triad = [&] {
    return std::vector<tinygltf::Primitive>{b.primitive(box({0, -w, -w}, {L, w, w}), blue),
                                            b.primitive(box({-w, 0, -w}, {w, L, w}), green),
                                            b.primitive(box({-w, -w, 0}, {w, w, L}), purple)};
  };
  m.marker = b.mesh("landmark", {b.primitive(octahedron(kMarkerRadius), white)});
  m.bone = b.mesh(
      "bone",
      {b.primitive(box({-kBoneHalfWidth, 0, -kBoneHalfWidth}, {kBoneHalfWidth, 1, kBoneHalfWidth}),
                   grey)});
  m.triad = b.mesh("frame", triad());
  auto obj = triad();
  // the seed's object: a plate below the origin in the moving frame's x-y plane (like the hand
  // object's palm, render/mesh.hpp), the frame's axes on it
  obj.push_back(b.primitive(box({-0.035f, -0.07f, -0.006f}, {0.035f, 0.0f, 0.006f}), orange));
  m.object = b.mesh("object", std::move(obj));
  return m;
}

/// The times of a track's rows: t, else u (motions with u only), else frames at fps or 30 Hz.
std::vector<double> rowTimes(const PoseTrack& t, bool& fromU) {
  fromU = false;
  const std::size_t n = t.poses.size();
  if (t.t.size() == n) return t.t;
  if (t.motion && t.u.size() == n) {
    fromU = true;
    return t.u;
  }
  std::vector<double> out(n);
  for (std::size_t k = 0; k < n; ++k) out[k] = static_cast<double>(k) / (t.fps > 0 ? t.fps : 30.0);
  return out;
}

/// Rows kept as samples: finite times whose float32 values strictly increase (glTF 2.0 §3.11:
/// the input must be strictly increasing).
std::vector<std::size_t> usableRows(const std::vector<double>& t) {
  std::vector<std::size_t> rows;
  float last = -std::numeric_limits<float>::infinity();
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!std::isfinite(t[k])) continue;
    const float f = static_cast<float>(t[k]);
    if (!(f > last)) continue;
    rows.push_back(k);
    last = f;
  }
  return rows;
}

/// Samples of per-row optional transforms; nullopt when no row is present. Gaps: scale 0, the
/// nearest earlier present transform (the first present one before any).
struct Xf {
  Vec3 d;
  Quaternion q;
  Vec3 scale{1, 1, 1};
};
std::optional<Samples> sample(const std::vector<double>& t, const std::vector<std::size_t>& rows,
                              const std::vector<std::optional<Xf>>& x, bool rotates, bool scales) {
  Samples s;
  s.rotates = rotates;
  std::optional<Xf> first;
  for (std::size_t k : rows)
    if (x[k]) {
      first = x[k];
      break;
    }
  if (!first) return std::nullopt;
  Xf last = *first;
  bool gaps = false;
  for (std::size_t k : rows) {
    const bool present = x[k].has_value();
    if (present) {
      Xf v = *x[k];
      // one hemisphere along the sequence (design §3), so component-wise and slerp agree
      if (rotates && v.q.x * last.q.x + v.q.y * last.q.y + v.q.z * last.q.z + v.q.w * last.q.w < 0)
        v.q = -v.q;
      last = v;
    }
    gaps = gaps || !present;
    s.t.push_back(t[k]);
    s.d.push_back(last.d);
    s.q.push_back(last.q);
    s.scale.push_back(present ? last.scale : Vec3::Zero());
  }
  s.scales = scales || gaps;
  return s;
}

/// A pose's transform in glTF's units; nullopt for no pose, a non-finite one or |Q| ~ 0 (no
/// rigid transform: shown as a gap, never invented).
std::optional<Xf> xfOf(const std::optional<DualQuaternion>& p, double scale) {
  if (!p || !p->finite()) return std::nullopt;
  try {
    const DualQuaternion n = p->normalized();
    return Xf{translation(n) * scale, n.real, {1, 1, 1}};
  } catch (const DegeneratePose&) {
    return std::nullopt;
  }
}

tinygltf::Value poseValue(const DualQuaternion& q) {
  tinygltf::Value::Array a;
  for (double v : q.array()) a.push_back(num(v));
  return tinygltf::Value(std::move(a));
}

std::string snake(const std::string& name) {
  std::string o = fileSlug(name);
  for (auto& c : o)
    if (c == '-' || c == '.') c = '_';
  return o;
}

/// A track's times (its u as seconds when it has none: `from_u`), the rows that can be sampled,
/// and each row's transform (scaled by `s`; none where the row has no pose).
struct TrackTransforms {
  bool from_u = false;
  std::vector<double> t;
  std::vector<std::size_t> rows;
  std::vector<std::optional<Xf>> x;
};
TrackTransforms transformsOf(const PoseTrack& track, double s) {
  TrackTransforms out;
  out.t = rowTimes(track, out.from_u);
  out.rows = usableRows(out.t);
  out.x.resize(track.poses.size());
  for (std::size_t k = 0; k < out.x.size(); ++k) out.x[k] = xfOf(track.poses[k], s);
  return out;
}

/// What formatGltf writes into: the model, its meshes, the one animation, the scale to metres and
/// the samples skipped.
struct GltfScene {
  Builder b;
  Meshes mesh;
  tinygltf::Animation capture;
  double s = 1;
  std::size_t skipped = 0;
  GltfScene() : mesh(makeMeshes(b)) {}
  void addSampled(int node, const std::optional<Samples>& smp) {
    if (smp && !smp->t.empty()) b.animate(capture, node, smp.value());
  }
};

/// The skeleton: the 33 body landmarks and their bones when the set has them, else its joints.
void addSkeleton(GltfScene& sc, const TrackSet& set, bool body, const std::vector<const PoseTrack*>& joints) {
  Builder& b = sc.b;
  const Meshes& mesh = sc.mesh;
  const double s = sc.s;
  const int root = b.node("skeleton", -1);
  if (body) {
    const LandmarkTable& lt = *set.body_landmarks;
    const auto rows = usableRows(lt.t);
    sc.skipped += lt.t.size() - rows.size();
    std::array<bool, capture::pose::kCount> placed{};
    for (int i = 0; i < capture::pose::kCount; ++i) {
      std::vector<std::optional<Xf>> x(lt.points.size());
      for (std::size_t k = 0; k < lt.points.size(); ++k)
        if (const auto& p = lt.points[k][static_cast<std::size_t>(i)])
          x[k] = Xf{*p * s, Quaternion::identity(), {1, 1, 1}};
      const auto smp = sample(lt.t, rows, x, false, false);
      if (!smp) continue;  // never placed: no node
      placed[static_cast<std::size_t>(i)] = true;
      const int n = b.node(std::string(capture::pose::name(i)), root, mesh.marker);
      tinygltf::Value::Object ex{{"landmark", tinygltf::Value(i)}};
      b.at(n).extras = tinygltf::Value(std::move(ex));
      sc.addSampled(n, smp);
    }
    for (const auto& [a, c] : kPoseConnections) {
      if (!placed[static_cast<std::size_t>(a)] || !placed[static_cast<std::size_t>(c)]) continue;
      std::vector<std::optional<Xf>> x(lt.points.size());
      for (std::size_t k = 0; k < lt.points.size(); ++k) {
        const auto& pa = lt.points[k][static_cast<std::size_t>(a)];
        const auto& pc = lt.points[k][static_cast<std::size_t>(c)];
        if (!pa || !pc) continue;
        const Vec3 v = (*pc - *pa) * s;
        x[k] = Xf{*pa * s, fromYTo(v), {1, v.norm(), 1}};  // the unit box along +Y spans a -> c
      }
      const auto smp = sample(lt.t, rows, x, true, true);
      if (!smp) continue;
      const int n = b.node("bone_" + std::string(capture::pose::name(a)) + "__" +
                               std::string(capture::pose::name(c)),
                           root, mesh.bone);
      sc.addSampled(n, smp);
    }
  } else {
    for (const PoseTrack* t : joints) {
      TrackTransforms tx = transformsOf(*t, s);
      for (auto& x : tx.x)
        if (x) x->q = Quaternion::identity();  // a joint is a point
      const int n = b.node(snake(t->name), root, mesh.marker);
      sc.addSampled(n, sample(tx.t, tx.rows, tx.x, false, false));
    }
  }
}

/// Continuous tracks with rotations (hands, limbs): an animated triad each.
void addTracks(GltfScene& sc, const std::vector<const PoseTrack*>& tracks) {
  Builder& b = sc.b;
  const int root = b.node("tracks", -1);
  for (const PoseTrack* t : tracks) {
    const TrackTransforms tx = transformsOf(*t, sc.s);
    const int n = b.node(snake(t->name), root, sc.mesh.triad);
    tinygltf::Value::Object ex{
        {"track", str(t->name)}, {"kind", str(std::string(capture::toString(t->kind)))}, {"what", str(t->what)}};
    b.at(n).extras = tinygltf::Value(std::move(ex));
    sc.addSampled(n, sample(tx.t, tx.rows, tx.x, true, false));
  }
}

/// Key positions: static frames.
void addKeyPositions(GltfScene& sc, const std::vector<const PoseTrack*>& keys) {
  Builder& b = sc.b;
  const int root = b.node("key positions", -1);
  for (const PoseTrack* t : keys) {
    const int group = b.node(snake(t->name), root);
    const std::string prefix =
        keys.size() == 1 ? "key_" : snake(t->part ? t->partSlug() : t->name) + "_key_";
    int i = 0;
    for (std::size_t k = 0; k < t->poses.size(); ++k) {
      const auto x = xfOf(t->poses[k], sc.s);
      if (!x) continue;
      const int n = b.node(prefix + std::to_string(++i), group, sc.mesh.triad);
      auto& nd = b.at(n);
      nd.translation = {x->d.x(), x->d.y(), x->d.z()};
      nd.rotation = {x->q.x, x->q.y, x->q.z, x->q.w};
      tinygltf::Value::Object ex{{"track", str(t->name)}, {"pose_dq", poseValue(*t->poses[k])}};
      if (k < t->t.size() && std::isfinite(t->t[k])) ex["t"] = num(t->t[k]);
      if (k < t->frame.size()) ex["frame"] = num(static_cast<double>(t->frame[k]));
      nd.extras = tinygltf::Value(std::move(ex));
    }
  }
}

/// Designed motions: the object moved by each motion.
void addMotions(GltfScene& sc, const std::vector<const PoseTrack*>& motions) {
  Builder& b = sc.b;
  const int root = b.node("motions", -1);
  for (const PoseTrack* t : motions) {
    const TrackTransforms tx = transformsOf(*t, sc.s);
    const auto smp = sample(tx.t, tx.rows, tx.x, true, false);
    if (!smp) continue;
    const int n = b.node(snake(t->name), root, sc.mesh.object);
    tinygltf::Value::Object ex{
        {"track", str(t->name)},
        {"what", str(t->what)},
        {"samples", tinygltf::Value(static_cast<int>(smp->t.size()))},
        {"time", str(tx.from_u ? "u in [0,1] as seconds (the motion has no times)"
                           : "t in seconds (the motion's map u <-> t)")}};
    b.at(n).extras = tinygltf::Value(std::move(ex));
    b.animate(sc.capture, n, *smp);
  }
}

/// The asset's `dqmotion` extras: the frame, units, scale, axes, time and gaps, the source.
tinygltf::Value::Object assetInfo(const TrackSet& set, const GltfOptions& o, bool metric, double s, std::size_t skipped) {
  tinygltf::Value::Object info{
      {"frame",
       str(metric ? "C (metric camera frame: metres, origin at the camera, x right, y up, z toward "
                    "the camera)"
                  : "W (pixels, origin at the image centre, x right, y up, z toward the camera)")},
      {"units", str("m")},
      {"scale_to_m", num(s)},
      {"rotation_from_frame", str("1,0,0/0,1,0/0,0,1")},
      {"axes", str("glTF: +Y up, +Z the asset's front (toward the camera), -X its right; p_gltf = "
                   "scale_to_m * R p_frame")},
      {"time", str("seconds")},
      {"gaps", str("scale 0 at a sample without a pose (its translation and rotation held)")},
      {"source", str(set.source)},
  };
  if (!metric) info["px_per_m"] = num(o.px_per_m);
  if (skipped) info["skipped_samples"] = tinygltf::Value(static_cast<int>(skipped));
  return info;
}

}  // namespace

std::string formatGltf(const TrackSet& set, const GltfOptions& o) {
  const bool metric = set.frame == capture::PoseFrame::kCamera;
  if (!metric && !(o.px_per_m > 0)) throw std::invalid_argument("glTF: px_per_m must be > 0");
  const bool body = set.body_landmarks && !set.body_landmarks->points.empty();
  std::vector<const PoseTrack*> joints, tracks, keys, motions;
  for (const auto& t : set.tracks) {
    if (t.present() == 0) continue;
    if (t.motion)
      motions.push_back(&t);
    else if (t.key_positions)
      keys.push_back(&t);
    else if (t.kind == capture::PartKind::kJoint)
      joints.push_back(&t);
    else
      tracks.push_back(&t);
  }
  if (!body && joints.empty() && tracks.empty() && keys.empty() && motions.empty())
    throw std::invalid_argument("glTF: nothing to write: the input has no landmarks and no poses");

  GltfScene sc;
  sc.s = metric ? 1.0 : 1.0 / o.px_per_m;  // gltf.hpp: p_gltf = s p_frame
  // one animation for everything, on the capture's clock: Blender's importer makes only the first
  // glTF animation active (the others become muted NLA tracks) and three.js plays one clip at a
  // time, so the motions move with the capture as in the seed's 3D view
  sc.capture.name = kGltfAnimationName;
  if (body || !joints.empty()) addSkeleton(sc, set, body, joints);
  if (!tracks.empty()) addTracks(sc, tracks);
  if (!keys.empty()) addKeyPositions(sc, keys);
  if (!motions.empty()) addMotions(sc, motions);
  auto& m = sc.b.model();
  if (!sc.capture.channels.empty()) m.animations.push_back(std::move(sc.capture));
  tinygltf::Value::Object ax{{"dqmotion", tinygltf::Value(assetInfo(set, o, metric, sc.s, sc.skipped))}};
  m.asset.extras = tinygltf::Value(std::move(ax));
  m.buffers[0].name = "dqmotion";

  tinygltf::TinyGLTF writer;
  std::ostringstream out;
  if (!writer.WriteGltfSceneToStream(&m, out, /*prettyPrint=*/!o.binary, o.binary))
    throw std::runtime_error("glTF: tinygltf could not serialise the scene");
  return out.str();
}

void writeGltf(const std::filesystem::path& path, const TrackSet& set, const GltfOptions& o) {
  const std::string bytes = formatGltf(set, o);  // whole before the file is touched
  AtomicFile f(path);
  f.stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  f.commit();
}

// ------------------------------------------------------------------ reader

int GltfDocument::find(const std::string& n) const {
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].name == n) return static_cast<int>(i);
  return -1;
}

namespace {

std::vector<double> readFloats(const tinygltf::Model& m, int accessor, int& components,
                               const std::string& name) {
  if (accessor < 0 || static_cast<std::size_t>(accessor) >= m.accessors.size())
    throw ParseError(name, 0, "/accessors",
                     "accessor " + std::to_string(accessor) + " does not exist");
  const auto& a = m.accessors[static_cast<std::size_t>(accessor)];
  components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
  if (a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || components <= 0 || a.bufferView < 0)
    throw ParseError(name, 0, "/accessors/" + std::to_string(accessor), "not a float accessor");
  const auto& v = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
  const auto& buf = m.buffers[static_cast<std::size_t>(v.buffer)].data;
  const std::size_t stride =
      v.byteStride ? v.byteStride : sizeof(float) * static_cast<std::size_t>(components);
  const std::size_t begin = v.byteOffset + a.byteOffset;
  if (a.count &&
      begin + stride * (a.count - 1) + sizeof(float) * static_cast<std::size_t>(components) >
          buf.size())
    throw ParseError(name, 0, "/accessors/" + std::to_string(accessor), "runs past its buffer");
  std::vector<double> out;
  for (std::size_t i = 0; i < a.count; ++i)
    for (int c = 0; c < components; ++c) {
      float f = 0;
      std::memcpy(&f, buf.data() + begin + i * stride + sizeof(float) * static_cast<std::size_t>(c),
                  sizeof f);
      out.push_back(f);
    }
  return out;
}

}  // namespace

GltfDocument parseGltf(const std::string& bytes, const std::string& name) {
  tinygltf::TinyGLTF loader;
  loader.SetStoreOriginalJSONForExtrasAndExtensions(true);
  tinygltf::Model m;
  std::string err, warn;
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  const bool ok = binary ? loader.LoadBinaryFromMemory(&m, &err, &warn, p,
                                                       static_cast<unsigned int>(bytes.size()))
                         : loader.LoadASCIIFromString(&m, &err, &warn, bytes.data(),
                                                      static_cast<unsigned int>(bytes.size()), "");
  if (!ok)
    throw ParseError(name, 0, "", "glTF loader: " + (err.empty() ? std::string("refused") : err));
  GltfDocument d;
  d.meshes = m.meshes.size();
  d.generator = m.asset.generator;
  d.asset_extras = m.asset.extras_json_string;
  if (!m.scenes.empty())
    d.scene_roots = m.scenes[static_cast<std::size_t>(std::max(0, m.defaultScene))].nodes;
  for (const auto& n : m.nodes) {
    GltfNode g;
    g.name = n.name;
    g.children = n.children;
    g.has_mesh = n.mesh >= 0;
    if (n.translation.size() == 3)
      std::copy(n.translation.begin(), n.translation.end(), g.translation.begin());
    if (n.rotation.size() == 4) std::copy(n.rotation.begin(), n.rotation.end(), g.rotation.begin());
    if (n.scale.size() == 3) std::copy(n.scale.begin(), n.scale.end(), g.scale.begin());
    g.extras = n.extras_json_string;
    d.nodes.push_back(std::move(g));
  }
  for (std::size_t i = 0; i < d.nodes.size(); ++i)
    for (int c : d.nodes[i].children)
      d.nodes[static_cast<std::size_t>(c)].parent = static_cast<int>(i);
  for (const auto& a : m.animations) {
    GltfAnimation ga;
    ga.name = a.name;
    for (const auto& ch : a.channels) {
      const auto& smp = a.samplers[static_cast<std::size_t>(ch.sampler)];
      GltfChannel gc;
      gc.node = ch.target_node;
      gc.path = ch.target_path;
      gc.interpolation = smp.interpolation;
      int ci = 0, co = 0;
      gc.times = readFloats(m, smp.input, ci, name);
      const auto vals = readFloats(m, smp.output, co, name);
      if (vals.size() != gc.times.size() * static_cast<std::size_t>(co))
        throw ParseError(name, 0, "/animations/" + a.name,
                         "sampler output count differs from its input");
      for (std::size_t k = 0; k < gc.times.size(); ++k)
        gc.values.emplace_back(vals.begin() + static_cast<std::ptrdiff_t>(k) * co,
                               vals.begin() + static_cast<std::ptrdiff_t>(k + 1) * co);
      ga.channels.push_back(std::move(gc));
    }
    d.animations.push_back(std::move(ga));
  }
  return d;
}

GltfDocument readGltf(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw ParseError(path.string(), 0, "", "cannot open file");
  std::ostringstream b;
  b << f.rdbuf();
  return parseGltf(b.str(), path.string());
}

}  // namespace dqm::io
