#include "dqm/render/scene.hpp"

#include <gtest/gtest.h>

#include "dqm/render/color.hpp"
#include "dqm/render/mesh.hpp"

using namespace dqm;
using namespace dqm::render;

TEST(DensityIndices, CountEndsAndOrder) {
  for (std::size_t n : {1u, 2u, 3u, 10u, 97u, 1000u}) {
    for (double d : {0.01, 0.1, 0.33, 0.5, 0.7, 1.0}) {
      const auto idx = densityIndices(n, d);
      const std::size_t m = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(static_cast<double>(n) * d)));
      ASSERT_EQ(idx.size(), m) << n << " " << d;
      EXPECT_EQ(idx.front(), 0u);
      if (m >= 2) {
        EXPECT_EQ(idx.back(), n - 1);
      }
      for (std::size_t i = 1; i < idx.size(); ++i) EXPECT_LT(idx[i - 1], idx[i]);
    }
  }
  EXPECT_TRUE(densityIndices(0, 1).empty());
  EXPECT_EQ(densityIndices(10, 5).size(), 10u);   // clamped to 1
  EXPECT_EQ(densityIndices(10, -1).size(), 1u);   // clamped to the minimum of one pose
  EXPECT_EQ(densityIndices(10, std::nan("")).size(), 10u);
}

TEST(Scene, BoundsAndGlyphLength) {
  Scene s;
  EXPECT_TRUE(s.bounds().isEmpty());
  EXPECT_GT(s.effectiveGlyphLength(), 0);
  PoseLayer layer;
  RigidTransform a, b;
  a.d = Vec3(-100, 0, 0);
  b.d = Vec3(100, 0, 0);
  layer.poses = {a, b};
  s.layers.push_back(layer);
  s.lines.push_back({{Vec3(0, 50, 0)}, colors::kWhite, true});
  const Box3 box = s.bounds();
  EXPECT_EQ(box.min(), Vec3(-100, 0, 0));
  EXPECT_EQ(box.max(), Vec3(100, 50, 0));
  s.object_size = 1;
  EXPECT_NEAR(s.effectiveGlyphLength(), 0.1 * std::hypot(200.0, 50.0), 1e-9);
  s.object_size = 0.5;
  s.glyph_length = 20;
  EXPECT_NEAR(s.effectiveGlyphLength(), 10, 1e-12);
  EXPECT_EQ(s.background(), colors::kBlack);
  s.white_background = true;
  EXPECT_EQ(s.background(), colors::kWhite);
}

TEST(Scene, ToRigidRoundTrip) {
  const Quaternion q = quatFromAxisAngle(Vec3(0, 0, 1), 0.5);
  const Vec3 d(3, -4, 5);
  const auto T = toRigid({dualQuatFromRotationTranslation(q, d)});
  ASSERT_EQ(T.size(), 1u);
  EXPECT_LT((T[0].d - d).norm(), 1e-12);
  EXPECT_THROW(toRigid({DualQuaternion{Quaternion::zero(), Quaternion::zero()}}), DegeneratePose);
}

TEST(Colors, SeedAppColors) {
  EXPECT_EQ(bodyPartColor("right_wrist"), (Rgb{255, 20, 147}));
  EXPECT_EQ(bodyPartColor("Left Lower Leg"), (Rgb{128, 128, 128}));
  EXPECT_EQ(bodyPartColor("nose", colors::kWhite), colors::kWhite);
  EXPECT_EQ(motionColor("screw"), (Rgb{102, 102, 0}));
  EXPECT_EQ(motionColor("interpolation"), (Rgb{153, 76, 0}));
  EXPECT_EQ(motionColor("bezier"), (Rgb{255, 0, 0}));
  EXPECT_EQ(motionColor("bspline"), (Rgb{0, 255, 0}));
}

namespace {
void expectValidMesh(const Mesh& m, const char* what = "") {
  SCOPED_TRACE(what);
  ASSERT_FALSE(m.vertices.empty());
  ASSERT_EQ(m.indices.size() % 3, 0u);
  for (auto i : m.indices) ASSERT_LT(i, m.vertices.size());
  for (const auto& v : m.vertices) {
    const double n = std::hypot(v.normal[0], v.normal[1], v.normal[2]);
    EXPECT_NEAR(n, 1, 1e-5);
  }
  // Counter-clockwise from outside: each triangle's geometric normal agrees with its vertices'.
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    const auto& a = m.vertices[m.indices[t]];
    const auto& b = m.vertices[m.indices[t + 1]];
    const auto& c = m.vertices[m.indices[t + 2]];
    const Eigen::Vector3f pa(a.position.data()), pb(b.position.data()), pc(c.position.data());
    const Eigen::Vector3f g = (pb - pa).cross(pc - pa);
    if (g.norm() < 1e-9f) continue;  // degenerate sliver at a pole
    const Eigen::Vector3f n = Eigen::Vector3f(a.normal.data()) + Eigen::Vector3f(b.normal.data()) +
                              Eigen::Vector3f(c.normal.data());
    EXPECT_GT(g.dot(n), 0) << "triangle " << t / 3;
  }
}
}  // namespace

TEST(Mesh, CylinderSpansTheLimb) {
  const Mesh c = makeCylinder(0.5f, 3.f, 12);
  expectValidMesh(c, "cylinder");
  // Convex: every normal points away from the centre (0, -1.5, 0).
  for (const auto& v : c.vertices) {
    const Eigen::Vector3f p(v.position.data()), n(v.normal.data());
    EXPECT_GT((p - Eigen::Vector3f(0, -1.5f, 0)).dot(n), 0);
  }
  for (const auto& v : c.vertices) {
    EXPECT_LE(std::hypot(v.position[0], v.position[2]), 0.5 + 1e-6);
    EXPECT_LE(v.position[1], 1e-6);
    EXPECT_GE(v.position[1], -3 - 1e-6);
  }
}

TEST(Mesh, SphereFrameBoxHand) {
  const Mesh s = makeSphere(2.f, 12, 8);
  expectValidMesh(s, "sphere");
  for (const auto& v : s.vertices)
    EXPECT_NEAR(std::hypot(v.position[0], v.position[1], v.position[2]), 2, 1e-5);
  const Mesh f = makeFrame();
  expectValidMesh(f, "frame");
  // Each axis' farthest vertex carries that axis' color.
  for (int axis = 0; axis < 3; ++axis) {
    const Vertex* best = nullptr;
    for (const auto& v : f.vertices)
      if (!best || v.position[axis] > best->position[axis]) best = &v;
    EXPECT_NEAR(best->position[axis], 1, 1e-6);
    const Rgb want = axis == 0 ? colors::kAxisX : axis == 1 ? colors::kAxisY : colors::kAxisZ;
    EXPECT_NEAR(best->color[0] * 255, want.r, 0.5);
    EXPECT_NEAR(best->color[1] * 255, want.g, 0.5);
    EXPECT_NEAR(best->color[2] * 255, want.b, 0.5);
  }
  expectValidMesh(makeBox({0, 0, 0}, {1, 2, 3}), "box");
  const Mesh h = makeHandObject();
  expectValidMesh(h, "hand");
  float ymin = 1e9f, ymax = -1e9f;
  for (const auto& v : h.vertices) {
    ymin = std::min(ymin, v.position[1]);
    ymax = std::max(ymax, v.position[1]);
  }
  EXPECT_LT(ymin, -0.4f);  // palm below the MCP origin
  EXPECT_GT(ymax, 0.4f);   // fingers above it
}
