// Depth noise of a still hand: the pixels frame W's depth rule vs PnP in the camera frame C
// (issue 12 items 2, 3, 9; capture/camera_frame.hpp).
//
// A synthetic right hand (tests/capture/camera_frame_scenes.hpp, 0.19 m long, palm toward the
// camera) held still at 0.5, 1 and 2 m on the optical axis of a 640x480 camera with a 60 deg
// horizontal field of view (f = 554 px), 180 frames, Gaussian jitter of 0.3 px on every image
// coordinate. The depth is the hand frame's origin (P9, design §3).
//  (a) W, design §3's rule: hand z + pose wrist z (world.cpp toWorld, hand_pose.cpp handPose). The
//      tracker's relative z cannot be computed here, so it is simulated: the true relative depth
//      (metres * f / Z, on x's scale) plus Gaussian noise. Two noise levels: the issue's
//      measurement (a still photo, 0.1-0.3 px image jitter, hand depth in W with sd 20 px: noise 20
//      px on the pose wrist's z, 0.3 px on the hand's) and a best case (0.3 px on both). A W pixel
//      at the hand is Z / f metres; W's depth is relative to the hips, so it never gives the
//      distance.
//  (b) C, PnP of the 21 world landmarks against the 21 image landmarks, seeded with the previous
//      frame: world landmarks exact, and with 1 mm Gaussian jitter on each world coordinate (the
//      hand model's own world-landmark noise is not known here; 1 mm is an assumption).
//
//   driver_camera_frame [--frames N] [--jitter PX] [--seed S]
// Prints numbers; asserts nothing.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "capture/camera_frame_scenes.hpp"
#include "dqm/capture/hand_pose.hpp"
#include "dqm/capture/world.hpp"

using namespace dqm;
using namespace dqm::capture;
using namespace dqm::test;

namespace {

struct Stats {
  double mean = 0, sd = 0;
};
Stats stats(const std::vector<double>& v) {
  Stats s;
  if (v.empty()) return s;
  for (double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(s.sd / static_cast<double>(v.size() > 1 ? v.size() - 1 : 1));
  return s;
}

// W depth (px) of P9 over the frames, design §3's rule on simulated tracker output.
std::vector<double> depthW(const CameraIntrinsics& k, const RigidTransform& T,
                           const std::array<Vec3, hand::kCount>& h, double jitter,
                           double wrist_z_noise_px, int frames, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0, 1);
  const double w = k.width, hgt = k.height;
  std::array<Vec3, hand::kCount> cv;  // OpenCV camera frame
  for (std::size_t i = 0; i < h.size(); ++i) cv[i] = fromFrameC(T.apply(h[i]));
  const double Z = cv[hand::kWrist].z();
  // The hips 0.3 m behind the wrist (a hand held out in front of the body).
  const double wristRelHips = -0.3;
  std::vector<double> out;
  for (int f = 0; f < frames; ++f) {
    LandmarkFrame lf;
    lf.width = k.width;
    lf.height = k.height;
    PoseLandmarks pose{};
    for (auto& l : pose) l.visibility = 1;
    // MediaPipe z: relative depth on x's scale (normalised by the width), smaller = closer.
    pose[pose::kRightWrist].z = (wristRelHips * k.fx / Z + wrist_z_noise_px * g(rng)) / w;
    HandLandmarks hand{};
    for (std::size_t i = 0; i < h.size(); ++i) {
      const Vec2 px = project(k, cv[i]) + jitter * Vec2(g(rng), g(rng));
      hand[i].x = px.x() / w;
      hand[i].y = px.y() / hgt;
      hand[i].z = ((cv[i].z() - Z) * k.fx / Z + jitter * g(rng)) / w;
    }
    const auto wrist = project(k, cv[hand::kWrist]);
    pose[pose::kRightWrist].x = wrist.x() / w;
    pose[pose::kRightWrist].y = wrist.y() / hgt;
    lf.pose = pose;
    lf.right_hand = hand;
    const PoseResult r = handPose(toWorld(lf), Hand::kRight, Space::kSpatial);
    if (r.ok()) out.push_back(translation(*r.pose).z());
  }
  return out;
}

// C depth (m, distance = -z) of P9 over the frames by PnP seeded with the previous frame.
std::vector<double> depthC(const CameraIntrinsics& k, const RigidTransform& T,
                           const std::array<Vec3, hand::kCount>& h, double jitter,
                           double world_noise_m, int frames, std::mt19937_64& rng, double* rms) {
  std::normal_distribution<double> g(0, 1);
  std::vector<double> out;
  std::optional<RigidTransform> seed;
  double rmsSum = 0;
  for (int f = 0; f < frames; ++f) {
    const auto img = imageOf(k, T, h, jitter, rng);
    auto world = h;
    for (Vec3& p : world) p += world_noise_m * Vec3(g(rng), g(rng), g(rng));
    const HandPoseC r = handPoseInC(world, img, k, Hand::kRight, seed);
    if (!r.pose.ok()) {
      seed.reset();
      continue;
    }
    seed = r.pnp.object_to_camera;
    rmsSum += r.pnp.rms_px;
    out.push_back(-translation(*r.pose.pose).z());
  }
  *rms = out.empty() ? 0 : rmsSum / static_cast<double>(out.size());
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 180;
  double jitter = 0.3;
  unsigned long seedValue = 12;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--frames")
      frames = std::atoi(argv[i + 1]);
    else if (a == "--jitter")
      jitter = std::atof(argv[i + 1]);
    else if (a == "--seed")
      seedValue = std::strtoul(argv[i + 1], nullptr, 10);
    else {
      std::fprintf(stderr, "usage: driver_camera_frame [--frames N] [--jitter PX] [--seed S]\n");
      return 2;
    }
  }
  const CameraIntrinsics k = intrinsicsFromFov(640, 480, 60);
  const auto h = centred(syntheticHand(0.2));
  std::printf("still right hand, %d frames, %.2f px image jitter, %s\n", frames, jitter,
              describe(k).c_str());
  std::printf("depth of the hand frame's origin P9: standard deviation over the frames\n\n");
  std::printf("%-6s  %-44s  %10s  %9s  %8s  %s\n", "dist", "method", "sd", "sd mm", "sd %", "note");
  for (const double Z : {0.5, 1.0, 2.0}) {
    std::mt19937_64 rng(seedValue);
    // Palm toward the camera, tilted 20 deg about x, centred on the optical axis.
    const RigidTransform T{Eigen::AngleAxisd(0.35, Vec3::UnitX()).toRotationMatrix(),
                           Vec3(0, 0, -Z)};
    const double pxToM = Z / k.fx;  // a W pixel at the hand's distance
    for (const double wristNoise : {20.0, jitter}) {
      const Stats s = stats(depthW(k, T, h, jitter, wristNoise, frames, rng));
      char label[64];
      std::snprintf(label, sizeof label, "W (hand z + pose wrist z), z noise %.1f px", wristNoise);
      std::printf("%4.1f m  %-44s  %7.2f px  %9.2f  %7.2f%%  %s\n", Z, label, s.sd,
                  1e3 * s.sd * pxToM, 100 * s.sd * pxToM / Z, "relative to the hips, no distance");
    }
    for (const double worldNoise : {0.0, 0.001}) {
      double rms = 0;
      const Stats s = stats(depthC(k, T, h, jitter, worldNoise, frames, rng, &rms));
      char label[64];
      std::snprintf(label, sizeof label, "C (PnP, seeded), world noise %.0f mm", 1e3 * worldNoise);
      char note[96];
      std::snprintf(note, sizeof note,
                    "mean %.4f m (true %.4f), rms %.2f px, predicted sd %.2f mm (centroid)", s.mean,
                    -T.apply(h[hand::kMiddleMcp]).z(), rms,
                    1e3 * predictedDepthSigma(T, h, jitter, k.fx));
      std::printf("%4.1f m  %-44s  %7.2f mm  %9.2f  %7.2f%%  %s\n", Z, label, 1e3 * s.sd,
                  1e3 * s.sd, 100 * s.sd / Z, note);
    }
  }
  // Cost per frame (numbers only): a hand at 1 m, 0.3 px jitter, unseeded and seeded.
  {
    std::mt19937_64 rng(seedValue);
    const RigidTransform T{Eigen::AngleAxisd(0.35, Vec3::UnitX()).toRotationMatrix(),
                           Vec3(0, 0, -1.0)};
    std::vector<std::array<Vec2, hand::kCount>> imgs;
    for (int f = 0; f < 2000; ++f) imgs.push_back(imageOf(k, T, h, jitter, rng));
    for (const bool seeded : {false, true}) {
      std::optional<RigidTransform> seed;
      double sink = 0;
      const auto t0 = std::chrono::steady_clock::now();
      for (const auto& img : imgs) {
        const HandPoseC r = handPoseInC(h, img, k, Hand::kRight, seed);
        if (seeded && r.pnp.ok()) seed = r.pnp.object_to_camera;
        sink += r.pnp.rms_px;
      }
      const double us =
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() /
          static_cast<double>(imgs.size());
      std::printf("\nhandPoseInC (%s): %.1f us per frame (mean rms %.3f px)",
                  seeded ? "seeded" : "unseeded", us, sink / static_cast<double>(imgs.size()));
    }
    std::printf("\n");
  }
  return 0;
}
