// The pinhole camera model (capture/camera_model.hpp): FOV intrinsics, scaling, validation,
// projection and its inverse (issue 12 item 1).
#include "dqm/capture/camera_model.hpp"
#include "common/test_cameras.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

using namespace dqm;
using namespace dqm::capture;

namespace {

CameraIntrinsics distorted() { return dqm::testing::distortedTestCamera(800, 790); }

}  // namespace

TEST(CameraModel, NinetyDegreesOn640PixelsIsFocalLength320) {
  const auto k = intrinsicsFromFov(640, 480, 90);
  EXPECT_NEAR(k.fx, 320.0, 1e-9);
  EXPECT_NEAR(k.fy, 320.0, 1e-9);
  EXPECT_DOUBLE_EQ(k.cx, 320.0);
  EXPECT_DOUBLE_EQ(k.cy, 240.0);
  EXPECT_FALSE(k.hasDistortion());
  EXPECT_EQ(k.source, "fov 90 deg");
  EXPECT_NEAR(horizontalFovDeg(k), 90.0, 1e-9);
  EXPECT_FALSE(intrinsicsProblem(k));
}

TEST(CameraModel, FovRoundTripsForEverySize) {
  for (double fov : {20.0, kDefaultHorizontalFovDeg, 75.5, 120.0, 170.0})
    for (auto [w, h] : {std::pair{640, 480}, {1280, 720}, {1920, 1080}, {333, 777}}) {
      const auto k = intrinsicsFromFov(w, h, fov);
      EXPECT_NEAR(horizontalFovDeg(k), fov, 1e-9);
      // pinhole: a point at the left edge of the image is fov/2 off the axis
      const Vec3 edge = unprojectPinhole(k, {0.0, h / 2.0}, 1.0);
      EXPECT_NEAR(std::atan2(-edge.x(), edge.z()) * 180 / std::numbers::pi, fov / 2, 1e-9);
    }
}

TEST(CameraModel, DefaultFovIsStated) {
  EXPECT_DOUBLE_EQ(kDefaultHorizontalFovDeg, 60.0);
  const auto k = intrinsicsFromFov(640, 480);
  EXPECT_NEAR(k.fx, 320.0 / std::tan(std::numbers::pi / 6), 1e-9);  // 554.26
}

TEST(CameraModel, BadFovOrSizeThrows) {
  EXPECT_THROW(intrinsicsFromFov(640, 480, 0), std::invalid_argument);
  EXPECT_THROW(intrinsicsFromFov(640, 480, 180), std::invalid_argument);
  EXPECT_THROW(intrinsicsFromFov(640, 480, -5), std::invalid_argument);
  EXPECT_THROW(intrinsicsFromFov(640, 480, std::numeric_limits<double>::quiet_NaN()),
               std::invalid_argument);
  EXPECT_THROW(intrinsicsFromFov(0, 480, 60), std::invalid_argument);
  EXPECT_THROW(intrinsicsFromFov(640, -1, 60), std::invalid_argument);
}

TEST(CameraModel, ScalingKeepsTheFieldOfViewAndTheRays) {
  const auto k = distorted();
  const auto s = scaledTo(k, 1280, 960);
  EXPECT_DOUBLE_EQ(s.fx, 1600);
  EXPECT_DOUBLE_EQ(s.fy, 1580);
  EXPECT_DOUBLE_EQ(s.cx, 660);
  EXPECT_DOUBLE_EQ(s.cy, 470);
  EXPECT_EQ(s.k1, k.k1);
  EXPECT_EQ(s.width, 1280);
  EXPECT_NE(s.source.find("scaled from 640x480"), std::string::npos);
  EXPECT_NEAR(horizontalFovDeg(s), horizontalFovDeg(k), 1e-12);
  // the same camera point lands on the same place of the picture, in both sizes
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> xy(-0.4, 0.4), z(0.5, 3);
  for (int i = 0; i < 100; ++i) {
    const double d = z(rng);
    const Vec3 p{xy(rng) * d, xy(rng) * d, d};
    const auto a = project(k, p), b = project(s, p);
    EXPECT_NEAR(b.x(), 2 * a.x(), 1e-9);
    EXPECT_NEAR(b.y(), 2 * a.y(), 1e-9);
  }
  // the same size is the same intrinsics; a 16:9 camera at 1920x1080 is also 1280x720
  EXPECT_EQ(scaledTo(k, 640, 480).source, k.source);
  const auto hd = intrinsicsFromFov(1920, 1080, 70);
  const auto small = scaledTo(hd, 1280, 720);
  EXPECT_NEAR(small.fx, intrinsicsFromFov(1280, 720, 70).fx, 1e-9);
  EXPECT_NEAR(small.cy, 360, 1e-9);
}

TEST(CameraModel, AnotherAspectRatioIsAnError) {
  const auto k = distorted();
  try {
    scaledTo(k, 1280, 720);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("640x480"), std::string::npos) << m;
    EXPECT_NE(m.find("1280x720"), std::string::npos) << m;
    EXPECT_NE(m.find("aspect ratio"), std::string::npos) << m;
  }
  EXPECT_THROW(scaledTo(k, 0, 0), std::invalid_argument);
  EXPECT_TRUE(sameAspectRatio(1920, 1080, 1920, 1088));
  EXPECT_TRUE(sameAspectRatio(640, 480, 320, 240));
  EXPECT_FALSE(sameAspectRatio(640, 480, 640, 360));
}

TEST(CameraModel, ValidationNamesTheProblem) {
  EXPECT_FALSE(intrinsicsProblem(distorted()));
  EXPECT_NO_THROW(validate(distorted()));
  auto bad = [](auto change) {
    auto k = distorted();
    change(k);
    return intrinsicsProblem(k).value_or("");
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NE(bad([](auto& k) { k.fx = 0; }).find("focal"), std::string::npos);
  EXPECT_NE(bad([](auto& k) { k.fy = -1; }).find("focal"), std::string::npos);
  EXPECT_NE(bad([&](auto& k) { k.fx = nan; }).find("focal"), std::string::npos);
  EXPECT_NE(bad([&](auto& k) { k.fy = inf; }).find("focal"), std::string::npos);
  EXPECT_NE(bad([](auto& k) { k.cx = -1; }).find("principal point"), std::string::npos);
  EXPECT_NE(bad([](auto& k) { k.cy = 481; }).find("principal point"), std::string::npos);
  EXPECT_NE(bad([&](auto& k) { k.cx = nan; }).find("principal point"), std::string::npos);
  EXPECT_NE(bad([&](auto& k) { k.k2 = inf; }).find("distortion"), std::string::npos);
  EXPECT_NE(bad([](auto& k) { k.width = 0; }).find("image size"), std::string::npos);
  auto k = distorted();
  k.fx = -3;
  EXPECT_THROW(validate(k), std::invalid_argument);
}

TEST(CameraModel, ProjectUnprojectRoundTrip) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> xy(-0.45, 0.45), z(0.2, 10);
  for (const auto& k : {distorted(), intrinsicsFromFov(640, 480, 60)}) {
    for (int i = 0; i < 500; ++i) {
      const double d = z(rng);
      const Vec3 p{xy(rng) * d, xy(rng) * d, d};
      const Eigen::Vector2d uv = project(k, p);
      const Vec3 back = unproject(k, uv, d);
      EXPECT_NEAR((back - p).norm() / d, 0.0, 1e-9) << p.transpose();
      const Eigen::Vector2d again = project(k, back);
      EXPECT_NEAR((again - uv).norm(), 0.0, 1e-7);
      // the undistorted pinhole pair is exact too
      const Vec3 pin = unprojectPinhole(k, projectPinhole(k, p), d);
      EXPECT_NEAR((pin - p).norm() / d, 0.0, 1e-12);
    }
  }
}

TEST(CameraModel, DistortionFollowsOpenCvsFormula) {
  // a hand-computed point: x' = 0.3, y' = -0.2 (OpenCV calib3d docs: distortion model)
  const auto k = distorted();
  const double x = 0.3, y = -0.2, r2 = x * x + y * y;
  const double radial = 1 + k.k1 * r2 + k.k2 * r2 * r2 + k.k3 * r2 * r2 * r2;
  const double xd = x * radial + 2 * k.p1 * x * y + k.p2 * (r2 + 2 * x * x);
  const double yd = y * radial + k.p1 * (r2 + 2 * y * y) + 2 * k.p2 * x * y;
  const auto uv = project(k, Vec3{x * 2, y * 2, 2});
  EXPECT_NEAR(uv.x(), k.fx * xd + k.cx, 1e-9);
  EXPECT_NEAR(uv.y(), k.fy * yd + k.cy, 1e-9);
  // barrel distortion (k1 < 0) pulls points toward the centre
  EXPECT_LT(std::abs(uv.x() - k.cx), std::abs(projectPinhole(k, Vec3{x * 2, y * 2, 2}).x() - k.cx));
  EXPECT_THROW(project(k, Vec3{0, 0, 0}), std::domain_error);
  EXPECT_THROW(project(k, Vec3{0, 0, -1}), std::domain_error);
}

TEST(CameraModel, FrameCIsHalfATurnAboutX) {
  const Vec3 cv{0.1, 0.2, 1.5};  // in front of the camera, below the axis (y down)
  const Vec3 c = toFrameC(cv);
  EXPECT_LT(c.z(), 0);  // design §3: the subject has z < 0 in C
  EXPECT_LT(c.y(), 0);  // and is below the axis (y up)
  EXPECT_EQ(fromFrameC(c), cv);
}

TEST(CameraModel, DescribeSaysWhichIntrinsics) {
  auto k = intrinsicsFromFov(640, 480, 90);
  EXPECT_EQ(describe(k), "fov 90 deg: fx 320.0 fy 320.0 cx 320.0 cy 240.0 px, 640x480");
  EXPECT_NE(describe(distorted()).find("k1 -0.1"), std::string::npos);
}
