#include "dqm/render/camera.hpp"

#include <gtest/gtest.h>

#include <numbers>

using namespace dqm;
using namespace dqm::render;

namespace {
Box3 unitBox() { return Box3(Vec3(-100, -50, -20), Vec3(100, 50, 20)); }
}  // namespace

TEST(OrbitCamera, FrontViewMapsWAxesToImageAxes) {
  OrbitCamera cam;
  cam.frame(unitBox(), View::kFront, 4.0 / 3.0);
  const auto c = cam.project(Vec3(0, 0, 0), 640, 480);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->x(), 320, 1e-6);
  EXPECT_NEAR(c->y(), 240, 1e-6);
  const auto right = cam.project(Vec3(50, 0, 0), 640, 480);
  const auto up = cam.project(Vec3(0, 50, 0), 640, 480);
  ASSERT_TRUE(right && up);
  EXPECT_GT(right->x(), c->x());  // +x right
  EXPECT_NEAR(right->y(), c->y(), 1e-6);
  EXPECT_LT(up->y(), c->y());  // +y up (pixel y down)
  // z toward the camera: a point nearer the eye projects farther from the centre.
  const auto nearPt = cam.project(Vec3(50, 0, 10), 640, 480);
  ASSERT_TRUE(nearPt);
  EXPECT_GT(nearPt->x(), right->x());
}

TEST(OrbitCamera, FramedBoxFitsInViewport) {
  for (View v : {View::kFront, View::kSide, View::kTop, View::kIso}) {
    OrbitCamera cam;
    cam.frame(unitBox(), v, 640.0 / 480.0);
    for (int i = 0; i < 8; ++i) {
      const Vec3 corner = unitBox().corner(static_cast<Box3::CornerType>(i));
      const auto p = cam.project(corner, 640, 480);
      ASSERT_TRUE(p);
      EXPECT_GT(p->x(), 0);
      EXPECT_LT(p->x(), 640);
      EXPECT_GT(p->y(), 0);
      EXPECT_LT(p->y(), 480);
    }
  }
}

TEST(OrbitCamera, SideAndTopViews) {
  OrbitCamera side;
  side.frame(unitBox(), View::kSide, 1);
  EXPECT_NEAR(side.eye().y(), 0, 1e-9);
  EXPECT_GT(side.eye().x(), 0);  // looking from +x
  // From +x, +z (toward the video camera) appears on the left.
  EXPECT_LT(side.project(Vec3(0, 0, 10), 100, 100)->x(), 50);
  OrbitCamera top;
  top.frame(unitBox(), View::kTop, 1);
  EXPECT_GT(top.eye().y(), 0);
  EXPECT_TRUE(top.viewMatrix().allFinite());
  // From above with up = -z: +z appears at the bottom, +x to the right.
  EXPECT_GT(top.project(Vec3(0, 0, 10), 100, 100)->y(), 50);
  EXPECT_GT(top.project(Vec3(10, 0, 0), 100, 100)->x(), 50);
}

TEST(OrbitCamera, ViewMatrixIsRigid) {
  OrbitCamera cam;
  cam.yaw = 0.7;
  cam.pitch = -0.3;
  cam.distance = 123;
  cam.target = Vec3(1, 2, 3);
  const Mat4 V = cam.viewMatrix();
  const Mat3 R = V.block<3, 3>(0, 0);
  EXPECT_LT((R * R.transpose() - Mat3::Identity()).norm(), 1e-12);
  EXPECT_NEAR(R.determinant(), 1, 1e-12);
  // The target sits on the -z axis of eye space at the orbit distance.
  const Eigen::Vector4d t = V * Eigen::Vector4d(1, 2, 3, 1);
  EXPECT_NEAR(t.x(), 0, 1e-9);
  EXPECT_NEAR(t.y(), 0, 1e-9);
  EXPECT_NEAR(t.z(), -123, 1e-9);
}

TEST(OrbitCamera, OrbitPanZoomReset) {
  OrbitCamera cam;
  cam.frame(unitBox(), View::kFront, 1);
  const OrbitCamera home = cam;
  cam.orbit(100, 0, 480);
  EXPECT_NEAR(cam.yaw, -100 * std::numbers::pi / 480, 1e-12);
  cam.orbit(0, 1e6, 480);
  EXPECT_NEAR(cam.pitch, std::numbers::pi / 2, 1e-12);  // clamped
  // Pan: the target moves, and in the front view a drag right moves the scene right.
  OrbitCamera p = home;
  const auto before = p.project(Vec3(0, 0, 0), 480, 480);
  p.pan(-30, 0, 480);
  const auto after = p.project(Vec3(0, 0, 0), 480, 480);
  EXPECT_NEAR(after->x() - before->x(), -30, 1e-6);
  cam.zoom(2);
  EXPECT_NEAR(cam.distance, home.distance / 2, 1e-9);
  cam.zoom(0);  // ignored
  cam.zoom(std::numeric_limits<double>::quiet_NaN());
  EXPECT_NEAR(cam.distance, home.distance / 2, 1e-9);
  cam.reset();
  EXPECT_EQ(cam.yaw, home.yaw);
  EXPECT_EQ(cam.pitch, home.pitch);
  EXPECT_EQ(cam.distance, home.distance);
  EXPECT_EQ(cam.target, home.target);
}

TEST(OrbitCamera, EmptyBoxAndBehindEye) {
  OrbitCamera cam;
  cam.frame(Box3(), View::kFront, 1);
  EXPECT_TRUE(cam.eye().allFinite());
  EXPECT_FALSE(cam.project(cam.eye() + Vec3(0, 0, 5), 100, 100));
  EXPECT_EQ(parseView("iso"), View::kIso);
  EXPECT_FALSE(parseView("diagonal"));
}
