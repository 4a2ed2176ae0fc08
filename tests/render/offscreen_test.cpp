#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include <opencv2/videoio.hpp>

#include "dqm/geometry/quaternion.hpp"
#include "dqm/io/paper_tables.hpp"
#include "dqm/render/renderer.hpp"
#include "gl_support.hpp"

using namespace dqm;
using namespace dqm::render;
using dqm::render::testing::colorNear;
using dqm::render::testing::countShade;

namespace {
constexpr int kW = 320, kH = 240;

OrbitCamera cameraFor(const Box3& box, View v) {
  OrbitCamera cam;
  cam.frame(box, v, double(kW) / kH);
  return cam;
}

Box3 cube(double h) { return Box3(Vec3::Constant(-h), Vec3::Constant(h)); }

PoseLayer circleLayer(Rgb color, double radius, double y, int n) {
  PoseLayer layer;
  layer.color = color;
  layer.glyphs = false;
  layer.trajectory = true;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / (n - 1);
    RigidTransform T;
    T.d = Vec3(radius * std::cos(a), y + radius * 0.3 * std::sin(a), 0);
    layer.poses.push_back(T);
  }
  return layer;
}
}  // namespace

TEST(Offscreen, ContextIsOpenGL33) {
  DQM_REQUIRE_GL(r);
  EXPECT_FALSE(r->description().empty());
}

TEST(Offscreen, EmptySceneIsBackground) {
  DQM_REQUIRE_GL(r);
  for (bool white : {false, true}) {
    Scene s;
    s.white_background = white;
    const Image img = r->render(s, cameraFor(cube(1), View::kFront), kW, kH);
    ASSERT_EQ(img.width, kW);
    ASSERT_EQ(img.height, kH);
    const Rgb bg = white ? colors::kWhite : colors::kBlack;
    EXPECT_EQ(img.at(0, 0), bg);
    EXPECT_EQ(img.at(kW - 1, kH - 1), bg);
    EXPECT_EQ(countShade(img, bg, 0.99 * (white ? 1 : 0)), white ? kW * kH : kW * kH);
  }
}

TEST(Offscreen, FrameAxesAreColoredWhereTheyProject) {
  DQM_REQUIRE_GL(r);
  Scene s;
  s.glyph_length = 100;
  s.object_size = 1;
  PoseLayer layer;
  layer.poses = {RigidTransform::identity()};
  s.layers.push_back(layer);
  // Front view: x to the right (blue), y up (green).
  {
    const OrbitCamera cam = cameraFor(cube(100), View::kFront);
    const Image img = r->render(s, cam, kW, kH);
    const auto px = cam.project(Vec3(60, 0, 0), kW, kH), py = cam.project(Vec3(0, 60, 0), kW, kH);
    EXPECT_TRUE(colorNear(img, px->x(), px->y(), colors::kAxisX));
    EXPECT_TRUE(colorNear(img, py->x(), py->y(), colors::kAxisY));
    EXPECT_FALSE(colorNear(img, px->x(), px->y(), colors::kAxisY));
    // Nothing drawn on the -x side (no axis points there).
    const auto nx = cam.project(Vec3(-60, 0, 0), kW, kH);
    EXPECT_EQ(img.at(int(nx->x()), int(nx->y())), colors::kBlack);
  }
  // Side view (from +x): z (purple) toward the video camera shows on the left.
  {
    const OrbitCamera cam = cameraFor(cube(100), View::kSide);
    const Image img = r->render(s, cam, kW, kH);
    const auto pz = cam.project(Vec3(0, 0, 60), kW, kH);
    EXPECT_LT(pz->x(), kW / 2.0);
    EXPECT_TRUE(colorNear(img, pz->x(), pz->y(), colors::kAxisZ));
  }
  // A rotated pose: 90 degrees about z puts its x axis (blue) on W's +y.
  {
    s.layers[0].poses[0].R = rotationMatrix(quatFromAxisAngle(Vec3(0, 0, 1), std::numbers::pi / 2));
    const OrbitCamera cam = cameraFor(cube(100), View::kFront);
    const Image img = r->render(s, cam, kW, kH);
    const auto up = cam.project(Vec3(0, 60, 0), kW, kH), left = cam.project(Vec3(-60, 0, 0), kW, kH);
    EXPECT_TRUE(colorNear(img, up->x(), up->y(), colors::kAxisX));
    EXPECT_TRUE(colorNear(img, left->x(), left->y(), colors::kAxisY));
  }
}

TEST(Offscreen, OverlaidTrajectoriesInTheirColors) {
  DQM_REQUIRE_GL(r);
  Scene s;
  s.layers.push_back(circleLayer(colors::kScrew, 80, 60, 60));
  s.layers.push_back(circleLayer(colors::kBezier, 80, 0, 60));
  s.layers.push_back(circleLayer(colors::kBSplineApprox, 80, -60, 60));
  const OrbitCamera cam = cameraFor(s.bounds(), View::kFront);
  const Image img = r->render(s, cam, kW, kH);
  for (const auto& layer : s.layers) {
    int hits = 0, total = 0;
    for (std::size_t i = 0; i + 1 < layer.poses.size(); i += 3) {
      const auto p = cam.project(0.5 * (layer.poses[i].d + layer.poses[i + 1].d), kW, kH);
      ++total;
      hits += colorNear(img, p->x(), p->y(), layer.color, 1, 0.7) ? 1 : 0;
    }
    EXPECT_GE(hits, total * 9 / 10) << layer.color.r << "," << layer.color.g;
  }
  // The centres of the loops are background.
  const auto c = cam.project(Vec3(0, 30, 0), kW, kH);
  EXPECT_EQ(img.at(int(c->x()), int(c->y())), colors::kBlack);
}

TEST(Offscreen, SelectedPoseIsYellow) {
  DQM_REQUIRE_GL(r);
  Scene s;
  s.glyph_length = 30;
  s.object_size = 1;
  PoseLayer layer;
  for (int i = 0; i < 5; ++i) {
    RigidTransform T;
    T.d = Vec3(-100 + 50 * i, 0, 0);
    layer.poses.push_back(T);
  }
  s.layers.push_back(layer);
  const OrbitCamera cam = cameraFor(Box3(Vec3(-120, -40, -10), Vec3(120, 40, 10)), View::kFront);
  const Image before = r->render(s, cam, kW, kH);
  EXPECT_EQ(countShade(before, colors::kSelected, 0.6), 0);
  s.selected = Scene::Selection{0, 3};
  const Image img = r->render(s, cam, kW, kH);
  const auto p = cam.project(Vec3(50 + 15, 0, 0), kW, kH);
  EXPECT_TRUE(colorNear(img, p->x(), p->y(), colors::kSelected, 2, 0.6));
  const auto q = cam.project(Vec3(-100 + 15, 0, 0), kW, kH);
  EXPECT_FALSE(colorNear(img, q->x(), q->y(), colors::kSelected, 2, 0.6));
  s.selected = Scene::Selection{4, 0};  // out of range: ignored
  EXPECT_EQ(countShade(r->render(s, cam, kW, kH), colors::kSelected, 0.6), 0);
}

TEST(Offscreen, LimbCylindersJointPointsAndObjects) {
  DQM_REQUIRE_GL(r);
  Scene s;
  s.glyph_length = 40;
  s.object_size = 1;
  PoseLayer limb;
  limb.glyph = Glyph::kCylinder;
  limb.color = bodyPartColor("right upper arm");
  limb.limb_length = 100;
  RigidTransform T;
  T.d = Vec3(-80, 50, 0);
  limb.poses = {T};  // hangs straight down (V_init = -y)
  s.layers.push_back(limb);
  PoseLayer joint;
  joint.glyph = Glyph::kPoint;
  joint.color = bodyPartColor("left knee");
  T.d = Vec3(60, 0, 0);
  joint.poses = {T};
  s.layers.push_back(joint);
  PoseLayer hand;
  hand.glyph = Glyph::kObject;
  hand.color = colors::kBezier;
  T.d = Vec3(0, -50, 0);
  hand.poses = {T};
  s.layers.push_back(hand);
  const OrbitCamera cam = cameraFor(Box3(Vec3(-100, -100, -20), Vec3(100, 100, 20)), View::kFront);
  const Image img = r->render(s, cam, kW, kH);
  const auto mid = cam.project(Vec3(-80, 0, 0), kW, kH);
  EXPECT_TRUE(colorNear(img, mid->x(), mid->y(), limb.color));
  const auto above = cam.project(Vec3(-80, 70, 0), kW, kH);
  EXPECT_FALSE(colorNear(img, above->x(), above->y(), limb.color));
  const auto j = cam.project(Vec3(60, 0, 0), kW, kH);
  EXPECT_TRUE(colorNear(img, j->x(), j->y(), joint.color));
  const auto h = cam.project(Vec3(0, -50 - 0.3 * 40, 0), kW, kH);  // the palm below the origin
  EXPECT_TRUE(colorNear(img, h->x(), h->y(), hand.color));
}

TEST(Offscreen, TenThousandPosesAreInstanced) {
  DQM_REQUIRE_GL(r);
  Scene s;
  PoseLayer layer;
  for (int i = 0; i < 10000; ++i) {
    RigidTransform T;
    T.d = Vec3(std::cos(i * 0.01) * 200, i * 0.03, std::sin(i * 0.01) * 200);
    T.R = rotationMatrix(quatFromAxisAngle(Vec3(0, 1, 0), i * 0.01));
    layer.poses.push_back(T);
  }
  layer.trajectory = true;
  s.layers.push_back(layer);
  const OrbitCamera cam = cameraFor(s.bounds(), View::kIso);
  r->render(s, cam, kW, kH);
  EXPECT_EQ(r->lastStats().instances, 10000u);
  EXPECT_EQ(r->lastStats().draw_calls, 2u);  // one instanced call for the frames, one for lines
  EXPECT_EQ(r->lastStats().line_vertices, 2u * 9999u);
  EXPECT_TRUE(r->lastStats().line_frames);  // dense: frames as line segments
  s.density = 0.1;
  const Image img = r->render(s, cam, kW, kH);
  EXPECT_EQ(r->lastStats().instances, 1000u);
  EXPECT_FALSE(r->lastStats().line_frames);
  EXPECT_GT(countShade(img, colors::kAxisY), 100);
}

TEST(Offscreen, PaperTable31PlanarHand) {
  DQM_REQUIRE_GL(r);
  const auto table = io::readPaperTable(std::string(DQM_SHARED_DIR) +
                                        "/data/paper_tables/table_3_1_planar.csv");
  Scene s;
  PoseLayer layer;
  layer.poses = toRigid(table.poses());
  layer.trajectory = true;
  layer.color = colors::kContinuous;
  s.layers.push_back(layer);
  s.white_background = true;
  const OrbitCamera cam = cameraFor(s.bounds(), View::kFront);
  const Image img = r->render(s, cam, kW, kH);
  EXPECT_EQ(img.at(0, 0), colors::kWhite);
  // Every key position's origin is covered by its frame (drawn, not background).
  for (const auto& T : layer.poses) {
    const auto p = cam.project(T.d, kW, kH);
    ASSERT_TRUE(p);
    EXPECT_GT(p->x(), 0);
    EXPECT_LT(p->x(), kW);
    bool drawn = false;
    for (int dy = -2; dy <= 2; ++dy)
      for (int dx = -2; dx <= 2; ++dx)
        drawn = drawn || img.at(std::clamp(int(p->x()) + dx, 0, kW - 1),
                                std::clamp(int(p->y()) + dy, 0, kH - 1)) != colors::kWhite;
    EXPECT_TRUE(drawn);
  }
}

TEST(Offscreen, PngAndMp4Files) {
  DQM_REQUIRE_GL(r);
  Scene s;
  s.layers.push_back(circleLayer(colors::kBezier, 50, 0, 30));
  const OrbitCamera cam = cameraFor(s.bounds(), View::kFront);
  const Image img = r->render(s, cam, kW, kH);
  const auto dir = std::filesystem::temp_directory_path() / "dqm_render_test";
  std::filesystem::create_directories(dir);
  writePng(img, dir / "a.png");
  const Image back = readImage(dir / "a.png");
  ASSERT_EQ(back.width, kW);
  ASSERT_EQ(back.height, kH);
  EXPECT_EQ(back.rgba, img.rgba);  // PNG is lossless
  {
    VideoFile video(dir / "a.mp4", kW, kH, 10);
    for (int i = 0; i < 12; ++i) video.write(img);
    EXPECT_THROW(video.write(Image(10, 10)), RenderError);
    EXPECT_EQ(video.frames(), 12);
    EXPECT_EQ(video.close().sample_entry, "avc1");  // H.264; without close() nothing is left
  }
  cv::VideoCapture cap((dir / "a.mp4").string());
  ASSERT_TRUE(cap.isOpened());
  EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_COUNT)), 12);
  EXPECT_THROW(writePng(img, dir / "no_such_dir" / "x.png"), RenderError);
  EXPECT_THROW(readImage(dir / "missing.png"), RenderError);
  EXPECT_THROW(Framebuffer(0, 10), RenderError);
  std::filesystem::remove_all(dir);
}
