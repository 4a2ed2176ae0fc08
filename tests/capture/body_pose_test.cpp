#include <gtest/gtest.h>

#include <cmath>

#include "common/random_poses.hpp"
#include "common/synthetic_landmarks.hpp"
#include "dqm/capture/body_pose.hpp"

using namespace dqm;
using namespace dqm::capture;

namespace {
WorldFrame bodyFrame(const test::BodyPoints& b, double visibility = 0.99) {
  test::FrameSpec s;
  s.body = b;
  s.visibility = visibility;
  return toWorld(test::makeFrame(s));
}
const Vec3 kDown(0, -1, 0);
}  // namespace

TEST(LimbRotation, TurnsHangingDownIntoTheLimb) {
  std::mt19937_64 rng(1);
  for (int n = 0; n < 1000; ++n) {
    const Vec3 v = test::randomVec(rng, 300);
    const Quaternion q = limbRotation(v);
    EXPECT_NEAR(q.norm(), 1.0, 1e-14);
    EXPECT_LT((rotate(q, kDown) - v.normalized()).norm(), 1e-13);
    // The minimal rotation: its axis is perpendicular to both V_init and V_final.
    const AxisAngle aa = axisAngle(q);
    if (aa.angle > 1e-6) {
      EXPECT_NEAR(aa.axis.dot(kDown), 0.0, 1e-12);
      EXPECT_NEAR(aa.axis.dot(v.normalized()), 0.0, 1e-12);
    }
  }
}

TEST(LimbRotation, ParallelAntiparallelAndNearlySo) {
  const Quaternion id = limbRotation({0, -5, 0});
  EXPECT_EQ(id.w, 1.0);
  EXPECT_EQ(id.vec().norm(), 0.0);
  const Quaternion flip = limbRotation({0, 3, 0});  // design §3: theta = pi about z
  EXPECT_NEAR(flip.z, 1.0, 0);
  EXPECT_NEAR(flip.w, 0.0, 0);
  for (double e : {1e-6, 1e-9, 1e-13, 1e-17}) {
    for (const Vec3& v : {Vec3(e, 1, 0), Vec3(0, 1, e), Vec3(e, -1, e)}) {
      const Quaternion q = limbRotation(v);
      EXPECT_TRUE(q.finite());
      EXPECT_NEAR(q.norm(), 1.0, 1e-12);
      EXPECT_LT((rotate(q, kDown) - v.normalized()).norm(), 1e-6);
    }
  }
  EXPECT_THROW(limbRotation(Vec3::Zero()), DegeneratePose);
  EXPECT_THROW(limbRotation(Vec3(std::nan(""), 1, 0)), DegeneratePose);
}

TEST(LimbPose, StandingFigureIsIdentityAtTheParents) {
  const WorldFrame w = bodyFrame(test::standingBody());
  for (const auto& li : allLimbs()) {
    for (Space s : {Space::kPlanar, Space::kSpatial}) {
      const PoseResult r = limbPose(w, li.limb, s);
      ASSERT_TRUE(r.ok()) << li.name;
      const RigidTransform T = rigidFromDualQuat(*r.pose);
      EXPECT_LT((T.R - Mat3::Identity()).norm(), 1e-12) << li.name;
      EXPECT_LT((T.d - limbParent(*w.pose, li.limb)).norm(), 1e-9) << li.name;
    }
  }
  // Spine parent = mid-shoulder.
  EXPECT_LT((limbParent(*w.pose, Limb::kSpine) - Vec3(0, 140, 0)).norm(), 1e-9);
  EXPECT_LT((limbChild(*w.pose, Limb::kSpine) - Vec3(0, 0, 0)).norm(), 1e-9);
}

TEST(LimbPose, KnownLimbAnglesAreRecovered) {
  // Raise each limb by a known angle about an axis perpendicular to "down" (so the minimal
  // rotation is exactly that rotation): planar = about z, spatial = about an axis in the x-z plane.
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), az(0, 2 * M_PI);
  for (int n = 0; n < 100; ++n) {
    for (const auto& li : allLimbs()) {
      const double theta = angle(rng), phi = az(rng);
      for (Space s : {Space::kPlanar, Space::kSpatial}) {
        const Vec3 axis = s == Space::kPlanar ? Vec3(0, 0, 1) : Vec3(std::cos(phi), 0, std::sin(phi));
        const Mat3 R = test::rotationAbout(axis, theta);
        test::BodyPoints b = test::standingBody();
        test::setLimb(b, li.limb, R * kDown);
        const WorldFrame w = bodyFrame(b);
        const PoseResult r = limbPose(w, li.limb, s);
        ASSERT_TRUE(r.ok());
        const RigidTransform T = rigidFromDualQuat(*r.pose);
        EXPECT_LT((T.R - R).norm(), 1e-9) << li.name << " theta " << theta;
        Vec3 parent = limbParent(*w.pose, li.limb);
        if (s == Space::kPlanar) parent.z() = 0;
        EXPECT_LT((T.d - parent).norm(), 1e-9);
      }
    }
  }
}

TEST(LimbPose, PlanarIgnoresDepth) {
  test::BodyPoints b = test::standingBody();
  const double theta = 0.7;
  test::setLimb(b, Limb::kLeftUpperLeg, test::rotationAbout({0, 0, 1}, theta) * kDown);
  b[pose::kLeftKnee].z() += 80;  // knee toward the camera: spatial sees it, planar does not
  b[pose::kLeftHip].z() -= 20;
  const WorldFrame w = bodyFrame(b);
  const PoseResult p = limbPose(w, Limb::kLeftUpperLeg, Space::kPlanar);
  const PoseResult s = limbPose(w, Limb::kLeftUpperLeg, Space::kSpatial);
  ASSERT_TRUE(p.ok() && s.ok());
  EXPECT_LT((rigidFromDualQuat(*p.pose).R - test::rotationAbout({0, 0, 1}, theta)).norm(), 1e-9);
  EXPECT_NEAR(rigidFromDualQuat(*p.pose).d.z(), 0.0, 1e-12);
  EXPECT_NEAR(rigidFromDualQuat(*s.pose).d.z(), -20.0, 1e-9);
  EXPECT_GT((rigidFromDualQuat(*s.pose).R - rigidFromDualQuat(*p.pose).R).norm(), 0.1);
}

TEST(JointPose, IsThePoint) {
  test::BodyPoints b = test::standingBody();
  b[pose::kRightKnee] = {-33, -100, 44};
  const WorldFrame w = bodyFrame(b);
  for (const auto& ji : allJoints()) {
    for (Space s : {Space::kPlanar, Space::kSpatial}) {
      const PoseResult r = jointPose(w, ji.joint, s);
      ASSERT_TRUE(r.ok());
      const RigidTransform T = rigidFromDualQuat(*r.pose);
      EXPECT_LT((T.R - Mat3::Identity()).norm(), 1e-15);
      Vec3 p = b[static_cast<std::size_t>(ji.landmark)];
      if (s == Space::kPlanar) p.z() = 0;
      EXPECT_LT((T.d - p).norm(), 1e-9) << ji.name;
    }
  }
  EXPECT_LT((translation(*jointPose(w, Joint::kHead, Space::kSpatial).pose) - b[pose::kNose]).norm(),
            1e-9);
}

TEST(BodyPose, MissingLowVisibilityNaNAndCoincidentAreMarked) {
  WorldFrame none;
  none.width = 640;
  none.height = 480;
  EXPECT_EQ(limbPose(none, Limb::kSpine, Space::kSpatial).status, FrameStatus::kMissingPose);
  EXPECT_EQ(jointPose(none, Joint::kHead, Space::kSpatial).status, FrameStatus::kMissingPose);

  WorldFrame w = bodyFrame(test::standingBody(), 0.3);
  EXPECT_EQ(limbPose(w, Limb::kRightUpperArm, Space::kSpatial).status, FrameStatus::kLowVisibility);
  EXPECT_EQ(jointPose(w, Joint::kLeftKnee, Space::kPlanar).status, FrameStatus::kLowVisibility);
  PoseOptions lenient;
  lenient.min_visibility = 0.2;
  EXPECT_TRUE(limbPose(w, Limb::kRightUpperArm, Space::kSpatial, lenient).ok());

  w = bodyFrame(test::standingBody());
  w.pose->visibility[pose::kLeftHip] = 0.1;  // one of the spine's four points
  EXPECT_EQ(limbPose(w, Limb::kSpine, Space::kSpatial).status, FrameStatus::kLowVisibility);
  EXPECT_TRUE(limbPose(w, Limb::kRightUpperLeg, Space::kSpatial).ok());
  EXPECT_EQ(limbPose(w, Limb::kLeftUpperLeg, Space::kSpatial).status, FrameStatus::kLowVisibility);

  w = bodyFrame(test::standingBody());
  w.pose->p[pose::kRightElbow].y() = std::nan("");
  EXPECT_EQ(limbPose(w, Limb::kRightUpperArm, Space::kSpatial).status, FrameStatus::kNonFinite);
  EXPECT_EQ(limbPose(w, Limb::kRightLowerArm, Space::kPlanar).status, FrameStatus::kNonFinite);
  EXPECT_EQ(jointPose(w, Joint::kRightElbow, Space::kSpatial).status, FrameStatus::kNonFinite);
  EXPECT_TRUE(jointPose(w, Joint::kRightWrist, Space::kSpatial).ok());
  w.pose->visibility[pose::kLeftElbow] = std::nan("");
  EXPECT_EQ(jointPose(w, Joint::kLeftElbow, Space::kSpatial).status, FrameStatus::kNonFinite);

  test::BodyPoints b = test::standingBody();
  b[pose::kLeftKnee] = b[pose::kLeftHip];
  w = bodyFrame(b);
  const PoseResult r = limbPose(w, Limb::kLeftUpperLeg, Space::kSpatial);
  EXPECT_EQ(r.status, FrameStatus::kDegenerate);
  EXPECT_FALSE(r.pose);
  // Planar: a limb pointing straight at the camera has no image-plane direction.
  b = test::standingBody();
  b[pose::kLeftKnee] = b[pose::kLeftHip] + Vec3(0, 0, 100);
  w = bodyFrame(b);
  EXPECT_EQ(limbPose(w, Limb::kLeftUpperLeg, Space::kPlanar).status, FrameStatus::kDegenerate);
  EXPECT_TRUE(limbPose(w, Limb::kLeftUpperLeg, Space::kSpatial).ok());
}

TEST(BodyPose, PartPoseDispatchesWithoutAHand) {
  const WorldFrame w = bodyFrame(test::standingBody());  // no hands in the frame
  EXPECT_TRUE(partPose(w, BodyPart::of(Limb::kSpine), Space::kSpatial).ok());
  EXPECT_TRUE(partPose(w, BodyPart::of(Joint::kHead), Space::kSpatial).ok());
  EXPECT_EQ(partPose(w, BodyPart::of(Hand::kRight), Space::kSpatial).status,
            FrameStatus::kMissingHand);
}
