#include <gtest/gtest.h>

#include <cmath>

#include "common/synthetic_landmarks.hpp"
#include "dqm/capture/world.hpp"

using namespace dqm;
using namespace dqm::capture;

TEST(World, CornersAndCentre) {
  // design §3: X = (x - 0.5) w, Y = (0.5 - y) h, Z = -z w.
  EXPECT_TRUE(toWorld(0.5, 0.5, 0, 640, 480).isApprox(Vec3(0, 0, 0)));
  EXPECT_TRUE(toWorld(0, 0, 0, 640, 480).isApprox(Vec3(-320, 240, 0)));
  EXPECT_TRUE(toWorld(1, 1, 0, 640, 480).isApprox(Vec3(320, -240, 0)));
  // Smaller z = closer to the camera = larger Z (z toward the camera).
  EXPECT_DOUBLE_EQ(toWorld(0.5, 0.5, -0.25, 640, 480).z(), 160.0);
}

TEST(World, ToNormalizedIsTheInverse) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-400, 400);
  for (int i = 0; i < 100; ++i) {
    const Vec3 P(u(rng), u(rng), u(rng));
    const Vec3 n = toNormalized(P, 1280, 720);
    EXPECT_LT((toWorld(n.x(), n.y(), n.z(), 1280, 720) - P).norm(), 1e-12 * 400);
  }
}

TEST(World, HandDepthAddsThePoseWrist) {
  test::FrameSpec s;
  s.body = test::standingBody();
  RigidTransform T;
  T.d = {-100, 50, 37};  // hand 37 px in front of the hips
  s.right_hand = test::handInWorld(T, Hand::kRight);
  s.left_hand = test::handInWorld(RigidTransform{Mat3::Identity(), {90, 40, -12}}, Hand::kLeft);
  const LandmarkFrame f = test::makeFrame(s);
  // The hand's own z is relative to its wrist: the wrist itself is 0.
  EXPECT_DOUBLE_EQ((*f.right_hand)[hand::kWrist].z, 0.0);
  const WorldFrame w = toWorld(f);
  ASSERT_TRUE(w.right_hand && w.left_hand && w.pose);
  EXPECT_TRUE(w.right_hand->depth_from_pose);
  for (int k = 0; k < hand::kCount; ++k) {
    EXPECT_LT((w.right_hand->p[k] - (*s.right_hand)[k]).norm(), 1e-9);
    EXPECT_LT((w.left_hand->p[k] - (*s.left_hand)[k]).norm(), 1e-9);
  }
  EXPECT_NEAR(w.pose->visibility[pose::kNose], 0.99, 0);

  // Without body landmarks the hand keeps z relative to its own wrist.
  LandmarkFrame g = f;
  g.pose.reset();
  const WorldFrame wg = toWorld(g);
  EXPECT_FALSE(wg.right_hand->depth_from_pose);
  EXPECT_NEAR(wg.right_hand->p[hand::kWrist].z(), 0.0, 1e-12);
}

TEST(World, NaNStaysNaN) {
  LandmarkFrame f;
  f.width = 640;
  f.height = 480;
  f.pose.emplace();
  (*f.pose)[3].x = std::nan("");
  const WorldFrame w = toWorld(f);
  EXPECT_FALSE(w.pose->p[3].allFinite());
  EXPECT_TRUE(w.pose->p[4].allFinite());
}
