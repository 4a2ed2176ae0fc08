// Poses in the camera frame C by PnP (capture/camera_frame.hpp, issue 12 items 2-3): synthetic
// metric hands and bodies at random poses 0.4-3 m in front of a camera, projected, with and
// without image noise.
#include "dqm/capture/camera_frame.hpp"
#include "common/test_cameras.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "capture/camera_frame_scenes.hpp"
#include "dqm/capture/hand_pose.hpp"

using namespace dqm;
using namespace dqm::capture;
using namespace dqm::test;

namespace {

CameraIntrinsics distortedCamera() { return dqm::testing::distortedTestCamera(600, 595); }

std::vector<CameraIntrinsics> cameras() {
  return {intrinsicsFromFov(640, 480, 60), distortedCamera()};
}

template <std::size_t N>
std::span<const Vec3> sp(const std::array<Vec3, N>& a) {
  return {a.data(), N};
}
template <std::size_t N>
std::span<const Vec2> sp(const std::array<Vec2, N>& a) {
  return {a.data(), N};
}

}  // namespace

TEST(CameraFrame, FlipIsDiagOneMinusOneMinusOne) {
  const RigidTransform T{Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()).toRotationMatrix(),
                         Vec3(0.1, 0.2, 1.5)};
  const RigidTransform C = toFrameC(T);
  const Vec3 p(0.3, -0.2, 0.1);
  const Vec3 a = C.apply(p), b = toFrameC(T.apply(p));
  EXPECT_NEAR((a - b).norm(), 0, 1e-15);
  EXPECT_TRUE(isRotation(C.R));
  const RigidTransform back = fromFrameC(C);
  EXPECT_NEAR((back.R - T.R).norm(), 0, 1e-15);
  EXPECT_NEAR((back.d - T.d).norm(), 0, 1e-15);
}

TEST(CameraFrame, NoiseFreeHandsAndBodiesAreRecoveredExactly) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> dist(0.4, 3.0), bodyDist(1.5, 3.0);
  const auto hands = {centred(syntheticHand(0.0)), centred(syntheticHand(0.2)),
                      centred(syntheticHand(0.8))};
  const auto body = syntheticBody();
  double worstR = 0, worstT = 0, worstRms = 0;
  int n = 0;
  for (const CameraIntrinsics& k : cameras()) {
    for (int trial = 0; trial < 60; ++trial) {
      for (const auto& h : hands) {
        const RigidTransform T = placeInFront(k, randomRotation(rng), dist(rng), rng);
        const auto img = imageOf(k, T, h, 0.0, rng);
        const PnpResult r = solvePnP(sp(h), sp(img), k);
        ASSERT_TRUE(r.ok()) << toString(r.status);
        EXPECT_TRUE(r.converged);
        EXPECT_EQ(r.points_used, 21);
        worstR = std::max(worstR, rotationAngle(r.object_to_camera.R, T.R));
        worstT = std::max(worstT, (r.object_to_camera.d - T.d).norm());
        worstRms = std::max(worstRms, r.rms_px);
        ++n;
      }
      const RigidTransform T = placeInFront(k, randomRotation(rng), bodyDist(rng), rng);
      const auto img = imageOf(k, T, body, 0.0, rng);
      const PnpResult r = solvePnP(sp(body), sp(img), k);
      ASSERT_TRUE(r.ok()) << toString(r.status);
      worstR = std::max(worstR, rotationAngle(r.object_to_camera.R, T.R));
      worstT = std::max(worstT, (r.object_to_camera.d - T.d).norm());
      worstRms = std::max(worstRms, r.rms_px);
      ++n;
    }
  }
  std::printf(
      "noise-free PnP, %d poses: worst rotation %.2e rad, translation %.2e m, rms %.2e px\n", n,
      worstR, worstT, worstRms);
  EXPECT_LT(worstR, 1e-6);
  EXPECT_LT(worstT, 1e-6);
}

TEST(CameraFrame, PlanarPointSetIsRecoveredExactly) {
  std::array<Vec3, 20> grid;  // a 5 x 4 board of 3 cm squares, exactly planar
  for (std::size_t i = 0; i < grid.size(); ++i)
    grid[i] = Vec3(0.03 * static_cast<double>(i % 5) - 0.06,
                   0.03 * static_cast<double>(i / 5) - 0.045, 0);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> dist(0.4, 3.0);
  double worstR = 0, worstT = 0;
  for (const CameraIntrinsics& k : cameras()) {
    for (int trial = 0; trial < 100; ++trial) {
      // Within 75 deg of facing the camera (a board seen edge-on has no image).
      const RigidTransform T = placeInFront(k, randomTilt(rng, 1.3), dist(rng), rng);
      const auto img = imageOf(k, T, grid, 0.0, rng);
      const PnpResult r = solvePnP(sp(grid), sp(img), k);
      ASSERT_TRUE(r.ok()) << toString(r.status);
      worstR = std::max(worstR, rotationAngle(r.object_to_camera.R, T.R));
      worstT = std::max(worstT, (r.object_to_camera.d - T.d).norm());
    }
  }
  std::printf("planar board: worst rotation %.2e rad, translation %.2e m\n", worstR, worstT);
  EXPECT_LT(worstR, 1e-6);
  EXPECT_LT(worstT, 1e-6);
}

// Depth noise with image noise sigma: measured against Z^2 sigma / (f sqrt(sum rho^2))
// (camera_frame_scenes.hpp predictedDepthSigma). The ratio's RMS must be near 1: the formula
// ignores the coupling of depth with out-of-plane rotation (more error) and is first order.
TEST(CameraFrame, DepthNoiseFollowsTheFirstOrderPrediction) {
  const auto h = centred(syntheticHand(0.2));
  const CameraIntrinsics k = intrinsicsFromFov(640, 480, 60);
  for (const double sigma : {0.5, 1.0}) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> dist(0.4, 3.0);
    double ratio2 = 0, rel2 = 0, mm2 = 0;
    const int trials = 300;
    for (int t = 0; t < trials; ++t) {
      // Hands roughly facing the camera (within 60 deg), as a tracked hand mostly is.
      const RigidTransform T = placeInFront(k, randomTilt(rng, 1.05), dist(rng), rng);
      const auto img = imageOf(k, T, h, sigma, rng);
      const PnpResult r = solvePnP(sp(h), sp(img), k);
      ASSERT_TRUE(r.ok());
      const double Z = -T.d.z();
      const double dz = r.object_to_camera.d.z() - T.d.z();  // the centred hand's origin
      const double pred = predictedDepthSigma(T, h, sigma, k.fx);
      ratio2 += (dz / pred) * (dz / pred);
      rel2 += (dz / Z) * (dz / Z);
      mm2 += 1e6 * dz * dz;
      // The RMS error itself is sigma-sized: sqrt((2n - 6) / 2n) sigma for 6 parameters.
      EXPECT_LT(r.rms_px, 2.5 * sigma);
    }
    const double ratio = std::sqrt(ratio2 / trials);
    std::printf(
        "image noise %.1f px: depth error rms %.1f mm, %.2f%% of distance (0.4-3 m), "
        "measured / predicted %.2f\n",
        sigma, std::sqrt(mm2 / trials), 100 * std::sqrt(rel2 / trials), ratio);
    EXPECT_GT(ratio, 0.5);
    EXPECT_LT(ratio, 3.0);
  }
}

TEST(CameraFrame, DepthNoiseTableAtFixedDistances) {
  const auto h = centred(syntheticHand(0.2));
  const CameraIntrinsics k = intrinsicsFromFov(640, 480, 60);
  for (const double sigma : {0.5, 1.0}) {
    for (const double Z : {0.5, 1.0, 2.0}) {
      std::mt19937_64 rng(11);
      double s2 = 0, p2 = 0;
      const int trials = 200;
      for (int t = 0; t < trials; ++t) {
        const RigidTransform T = placeInFront(k, randomTilt(rng, 0.5), Z, rng);
        const auto img = imageOf(k, T, h, sigma, rng);
        const PnpResult r = solvePnP(sp(h), sp(img), k);
        ASSERT_TRUE(r.ok());
        const double dz = r.object_to_camera.d.z() - T.d.z();
        s2 += dz * dz;
        const double p = predictedDepthSigma(T, h, sigma, k.fx);
        p2 += p * p;
      }
      const double sd = std::sqrt(s2 / trials), pred = std::sqrt(p2 / trials);
      std::printf("sigma %.1f px at %.1f m: depth error rms %.1f mm (%.2f%%), predicted %.1f mm\n",
                  sigma, Z, 1e3 * sd, 100 * sd / Z, 1e3 * pred);
      EXPECT_LT(sd, 3.0 * pred);
      EXPECT_GT(sd, 0.5 * pred);
    }
  }
}

TEST(CameraFrame, HandFrameRotationFollowsTheSpecRuleOnTheMetricPoints) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> dist(0.4, 3.0);
  const auto h = centred(syntheticHand(0.3));
  for (const CameraIntrinsics& k : cameras()) {
    for (const Hand side : {Hand::kRight, Hand::kLeft}) {
      for (int t = 0; t < 40; ++t) {
        const RigidTransform T = placeInFront(k, randomRotation(rng), dist(rng), rng);
        const auto img = imageOf(k, T, h, 0.0, rng);
        const HandPoseC r = handPoseInC(sp(h), sp(img), k, side);
        ASSERT_TRUE(r.pose.ok());
        // The rule (hand_pose.cpp) on the world landmarks, carried into C by the true transform.
        const RigidTransform M = handFrameSpatial(h, side);
        const RigidTransform truth = T * M;
        const RigidTransform got = rigidFromDualQuat(*r.pose.pose);
        EXPECT_LT(rotationAngle(got.R, truth.R), 1e-6);
        EXPECT_LT((got.d - truth.d).norm(), 1e-6);
        EXPECT_LT((got.d - T.apply(h[hand::kMiddleMcp])).norm(), 1e-6);  // origin at P9
        EXPECT_NEAR((r.points[hand::kWrist] - T.apply(h[hand::kWrist])).norm(), 0, 1e-6);
      }
    }
  }
}

TEST(CameraFrame, PalmFacingTheCameraFingersUpIsIdentityInC) {
  const CameraIntrinsics k = intrinsicsFromFov(640, 480, 60);
  const auto h = centred(syntheticHand(0.0));
  std::mt19937_64 rng(1);
  const RigidTransform T{Mat3::Identity(), Vec3(0.05, -0.02, -0.8)};
  const auto img = imageOf(k, T, h, 0.0, rng);
  const HandPoseC r = handPoseInC(sp(h), sp(img), k, Hand::kRight);
  ASSERT_TRUE(r.pose.ok());
  const RigidTransform got = rigidFromDualQuat(*r.pose.pose);
  EXPECT_LT(rotationAngle(got.R, Mat3::Identity()), 1e-6);
  EXPECT_LT(got.d.z(), 0);  // the subject has z < 0 in C
}

TEST(CameraFrame, SeededAndUnseededAgree) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> dist(0.4, 3.0);
  const auto h = centred(syntheticHand(0.2));
  const CameraIntrinsics k = intrinsicsFromFov(640, 480, 60);
  int seededKept = 0;
  for (int t = 0; t < 100; ++t) {
    const RigidTransform T = placeInFront(k, randomTilt(rng, 1.0), dist(rng), rng);
    const auto img = imageOf(k, T, h, 0.5, rng);
    const PnpResult a = solvePnP(sp(h), sp(img), k);
    // The previous frame's pose: a few degrees and centimetres off.
    const RigidTransform prev{randomTilt(rng, 0.05) * T.R, T.d + Vec3(0.01, -0.01, 0.02)};
    const PnpResult b = solvePnP(sp(h), sp(img), k, prev);
    ASSERT_TRUE(a.ok());
    ASSERT_TRUE(b.ok());
    seededKept += b.used_seed ? 1 : 0;
    EXPECT_LT(rotationAngle(a.object_to_camera.R, b.object_to_camera.R), 1e-7);
    EXPECT_LT((a.object_to_camera.d - b.object_to_camera.d).norm(), 1e-8);
    EXPECT_NEAR(a.rms_px, b.rms_px, 1e-9);
  }
  EXPECT_EQ(seededKept, 100);
}

TEST(CameraFrame, ABadSeedFallsBackToTheInitialisation) {
  std::mt19937_64 rng(4);
  const auto h = centred(syntheticHand(0.2));
  const CameraIntrinsics k = intrinsicsFromFov(640, 480, 60);
  const RigidTransform T = placeInFront(k, randomTilt(rng, 0.5), 1.0, rng);
  const auto img = imageOf(k, T, h, 0.0, rng);
  // Behind the camera: unusable, ignored.
  const RigidTransform behind{T.R, Vec3(0, 0, 1.0)};
  PnpResult r = solvePnP(sp(h), sp(img), k, behind);
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r.used_seed);
  EXPECT_LT((r.object_to_camera.d - T.d).norm(), 1e-6);
  // Turned half a turn: it converges (if at all) to a worse minimum than the initialisation.
  const RigidTransform flipped{Eigen::AngleAxisd(M_PI, Vec3::UnitY()).toRotationMatrix() * T.R,
                               T.d};
  r = solvePnP(sp(h), sp(img), k, flipped);
  ASSERT_TRUE(r.ok());
  EXPECT_LT(rotationAngle(r.object_to_camera.R, T.R), 1e-6);
  EXPECT_LT(r.rms_px, 1e-6);
}

TEST(CameraFrame, RobustLossAndMaskHandleOutliers) {
  std::mt19937_64 rng(8);
  const auto h = centred(syntheticHand(0.2));
  const CameraIntrinsics k = intrinsicsFromFov(640, 480, 60);
  const RigidTransform T = placeInFront(k, randomTilt(rng, 0.6), 1.0, rng);
  auto img = imageOf(k, T, h, 0.3, rng);
  std::array<bool, hand::kCount> mask;
  mask.fill(true);
  for (const std::size_t i : {4u, 8u, 20u}) {
    img[i] += Vec2(40, -30);  // three fingertips badly placed
    mask[i] = false;
  }
  const PnpResult plain = solvePnP(sp(h), sp(img), k);
  PnpOptions huber;
  huber.loss = RobustLoss::kHuber;
  huber.loss_scale_px = 1.0;
  PnpOptions cauchy = huber;
  cauchy.loss = RobustLoss::kCauchy;
  const PnpResult rh = solvePnP(sp(h), sp(img), k, {}, {}, huber);
  const PnpResult rc = solvePnP(sp(h), sp(img), k, {}, {}, cauchy);
  const PnpResult rm = solvePnP(sp(h), sp(img), k, {}, mask);
  ASSERT_TRUE(plain.ok() && rh.ok() && rc.ok() && rm.ok());
  EXPECT_EQ(rm.points_used, 18);
  const auto err = [&](const PnpResult& r) { return (r.object_to_camera.d - T.d).norm(); };
  std::printf(
      "3 outliers of 50 px: translation error plain %.1f mm, Huber %.1f mm, Cauchy %.1f mm, "
      "masked %.1f mm\n",
      1e3 * err(plain), 1e3 * err(rh), 1e3 * err(rc), 1e3 * err(rm));
  EXPECT_LT(err(rh), err(plain));
  EXPECT_LT(err(rc), err(plain));
  EXPECT_LT(err(rm), 0.5 * err(plain));
}

TEST(CameraFrame, BodyPlacementFromVisibleLandmarks) {
  std::mt19937_64 rng(21);
  const auto body = syntheticBody();
  const CameraIntrinsics k = intrinsicsFromFov(640, 480, 60);
  const RigidTransform T = placeInFront(k, randomTilt(rng, 0.4), 2.5, rng);
  auto img = imageOf(k, T, body, 0.0, rng);
  std::array<double, pose::kCount> vis;
  vis.fill(0.9);
  for (const int i : {pose::kLeftKnee, pose::kLeftAnkle, pose::kLeftHeel, pose::kLeftFootIndex}) {
    vis[static_cast<std::size_t>(i)] = 0.1;            // occluded...
    img[static_cast<std::size_t>(i)] += Vec2(80, 60);  // ...and wrong
  }
  vis[0] = std::numeric_limits<double>::quiet_NaN();  // NaN visibility: not used
  const BodyPlacementC r = bodyPlacementInC(sp(body), sp(img), vis, k);
  ASSERT_TRUE(r.pnp.ok());
  EXPECT_EQ(r.pnp.points_used, 28);
  EXPECT_FALSE(r.used[pose::kLeftKnee]);
  EXPECT_FALSE(r.used[pose::kNose]);
  for (std::size_t i = 0; i < body.size(); ++i)
    EXPECT_LT((r.points[i] - T.apply(body[i])).norm(), 1e-6) << i;  // invisible ones too
  EXPECT_LT(r.points[pose::kLeftHip].z(), 0);
}

TEST(CameraFrame, DegenerateInputsAreRefused) {
  const CameraIntrinsics k = intrinsicsFromFov(640, 480, 60);
  std::mt19937_64 rng(2);
  const auto h = centred(syntheticHand(0.2));
  const RigidTransform T = placeInFront(k, Mat3::Identity(), 1.0, rng);
  const auto img = imageOf(k, T, h, 0.0, rng);
  // Fewer than 4 points, directly or after the mask.
  EXPECT_EQ(solvePnP(sp(h).first(3), sp(img).first(3), k).status, PnpStatus::kTooFewPoints);
  EXPECT_EQ(solvePnP(std::span<const Vec3>{}, std::span<const Vec2>{}, k).status,
            PnpStatus::kTooFewPoints);
  std::array<bool, hand::kCount> mask{};
  mask[0] = mask[5] = mask[9] = true;
  EXPECT_EQ(solvePnP(sp(h), sp(img), k, {}, mask).status, PnpStatus::kTooFewPoints);
  // All points the same; collinear points.
  std::array<Vec3, 8> same;
  same.fill(Vec3(0.1, 0.2, 0.3));
  std::array<Vec2, 8> px;
  px.fill(Vec2(320, 240));
  EXPECT_EQ(solvePnP(sp(same), sp(px), k).status, PnpStatus::kDegenerate);
  std::array<Vec3, 8> line;
  for (std::size_t i = 0; i < line.size(); ++i) line[i] = Vec3(0.01 * static_cast<double>(i), 0, 0);
  for (std::size_t i = 0; i < line.size(); ++i)
    px[i] = Vec2(300 + 5.0 * static_cast<double>(i), 240);
  EXPECT_EQ(solvePnP(sp(line), sp(px), k).status, PnpStatus::kDegenerate);
  // NaN / inf in either set.
  auto hw = h;
  hw[7].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solvePnP(sp(hw), sp(img), k).status, PnpStatus::kNonFinite);
  auto iw = img;
  iw[3].x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(solvePnP(sp(h), sp(iw), k).status, PnpStatus::kNonFinite);
  // ...unless the mask leaves it out.
  std::array<bool, hand::kCount> skip3;
  skip3.fill(true);
  skip3[3] = false;
  EXPECT_TRUE(solvePnP(sp(h), sp(iw), k, {}, skip3).ok());
  // The hand functions say so too.
  EXPECT_EQ(handPoseInC(sp(hw), sp(img), k, Hand::kRight).pose.status, FrameStatus::kNonFinite);
  // Mismatched sizes and invalid intrinsics are caller errors.
  EXPECT_THROW(solvePnP(sp(h), sp(img).first(20), k), std::invalid_argument);
  EXPECT_THROW(solvePnP(sp(h), sp(img), k, {}, std::span<const bool>(mask).first(5)),
               std::invalid_argument);
  EXPECT_THROW(handPoseInC(sp(h).first(20), sp(img).first(20), k, Hand::kRight),
               std::invalid_argument);
  CameraIntrinsics bad = k;
  bad.fx = 0;
  EXPECT_THROW(solvePnP(sp(h), sp(img), bad), std::invalid_argument);
}

// An object straddling the camera plane: its image has points seen "through the back". Whatever
// solvePnP returns, it never puts a used point at or behind the camera.
TEST(CameraFrame, NeverReturnsPointsBehindTheCamera) {
  const CameraIntrinsics k = intrinsicsFromFov(640, 480, 60);
  const auto h = centred(syntheticHand(0.2));
  std::mt19937_64 rng(6);
  int refused = 0;
  for (int t = 0; t < 50; ++t) {
    // Centre 2 cm in front of the camera plane, fingers along the optical axis.
    const RigidTransform T{
        randomTilt(rng, 0.3) * Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX()).toRotationMatrix(),
        Vec3(0.0, 0.0, -0.02)};
    std::array<Vec2, hand::kCount> img;
    for (std::size_t i = 0; i < img.size(); ++i)
      img[i] = projectPinhole(k, fromFrameC(T.apply(h[i])));  // pinhole through z < 0 too
    const PnpResult r = solvePnP(sp(h), sp(img), k);
    if (!r.ok()) {
      EXPECT_EQ(r.status, PnpStatus::kBehindCamera);
      ++refused;
      continue;
    }
    for (const Vec3& p : h) EXPECT_LT(r.object_to_camera.apply(p).z(), 0);
    EXPECT_GT(r.rms_px, 1.0);  // not the (impossible) exact fit
  }
  std::printf("straddling the camera plane: %d of 50 refused, the rest fitted in front\n", refused);
}

// hand_pose.cpp's rule on W as an ideal tracker would give it (x, y the pixels, z the true
// relative depth on x's scale, design §3) agrees with the rotation in C up to perspective: W is the
// image, so a hand of depth extent dZ at distance Z is sheared by about dZ / Z (plus the angle of
// its line of sight off the optical axis, zero here: the hand is on the axis).
TEST(CameraFrame, HandFrameRotationAgreesWithTheRuleInPixelsOnTheAxis) {
  const CameraIntrinsics k = intrinsicsFromFov(640, 480, 60);
  const auto h = centred(syntheticHand(0.2));
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> dist(1.0, 3.0);
  double worst = 0, worstBound = 0;
  for (int t = 0; t < 100; ++t) {
    const double Z = dist(rng);
    const RigidTransform T{randomTilt(rng, 1.0), Vec3(0, 0, -Z)};
    const auto img = imageOf(k, T, h, 0.0, rng);
    const double zWrist = T.apply(h[hand::kWrist]).z();
    std::array<Vec3, hand::kCount> w;
    double extent = 0;
    for (std::size_t i = 0; i < w.size(); ++i) {
      const double zc = T.apply(h[i]).z();
      w[i] =
          Vec3(img[i].x() - 0.5 * k.width, 0.5 * k.height - img[i].y(), (zc - zWrist) * k.fx / Z);
      extent = std::max(extent, std::abs(zc - zWrist));
    }
    const RigidTransform inW = handFrameSpatial(w, Hand::kRight);
    const HandPoseC inC = handPoseInC(sp(h), sp(img), k, Hand::kRight);
    ASSERT_TRUE(inC.pose.ok());
    const double angle = rotationAngle(inW.R, rigidFromDualQuat(*inC.pose.pose).R);
    worst = std::max(worst, angle);
    worstBound = std::max(worstBound, extent / Z);
    EXPECT_LT(angle, 2.0 * extent / Z + 1e-9);
  }
  std::printf("rule in W vs C on the axis: worst %.3f deg (dZ/Z up to %.3f rad)\n",
              worst * 180 / M_PI, worstBound);
}
