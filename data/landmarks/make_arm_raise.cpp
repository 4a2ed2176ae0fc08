// Generator of data/landmarks/arm_raise.jsonl (a built-in landmark recording for `dqmotion demo`
// and the `dqmotion run` tests when no tracker is at hand). Not part of the build; to regenerate:
//
//   g++ -std=c++20 -O2 -I include -I tests -I /usr/include/eigen3 data/landmarks/make_arm_raise.cpp \
//       build/release/src/io/libio.a build/release/src/capture/libcapture.a build/release/src/motion/libmotion.a \
//       build/release/src/geometry/libgeometry.a -o /tmp/make_arm_raise && /tmp/make_arm_raise data/landmarks/arm_raise.jsonl
//
// The scene (W px, 640x480, 4 frames/s, 19 s): a person standing facing the camera raises the right
// arm sideways in two steps, 0 -> 45 -> 90 degrees from hanging, holding each posture 5 s (so the
// key-position detector, hold 4 s, takes one key position per posture); the right hand follows the
// wrist, palm to the camera, fingers along the forearm, turning with it. The hand is the test
// helpers' canonical hand scaled by kHandScale = 0.3 (wrist to middle MCP 27 px = 0.10 m, wrist to
// middle tip 48 px = 0.18 m at 270 px per metre, an adult's hand, as the body's own hand landmarks
// 15-22 imply; messi5's tracked hands measure 0.094-0.106 m wrist to middle MCP,
// docs/camera_frame.md). Until 2026-12-17 it was scale 1 (0.59 m long): its PnP, its world
// landmarks and the body's wrist then disagreed by the 0.33 m from wrist to MCP. Every body
// landmark carries Gaussian noise of 0.5 px and every hand landmark 0.25 px (seed 6; the issue
// measured 0.1-0.3 px for the tracker's still hands; at 0.5 px this 13 px RMS hand's PnP flips
// between its planar twins, up to 35 deg from frame to frame in C, and the 45 deg posture gave no
// key), and values are rounded to 5 decimals (1/100000 of the image, below 0.01 px) to keep the
// file small.
// World landmarks (as the tracker writes them: metres, MediaPipe's axes x right, y down, z away;
// the pose's about the hips' midpoint, each hand's about its centroid) are the same points scaled
// to a 1.55 m eye height (270 px per metre, so a 60 deg camera sees the person about 2 m away),
// with Gaussian noise of 1 mm, rounded to 0.1 mm: the capture then runs in the metric camera frame.
#include <cmath>
#include <cstdio>
#include <random>

#include "common/synthetic_landmarks.hpp"
#include "dqm/io/landmarks_jsonl.hpp"

using namespace dqm;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT.jsonl\n", argv[0]);
    return 1;
  }
  constexpr double pi = 3.14159265358979323846;
  const double fps = 4;
  std::mt19937_64 rng(6);
  std::vector<capture::LandmarkFrame> frames;
  auto angleAt = [&](double t) {  // degrees from hanging
    auto ramp = [](double a, double b, double s) { return a + (b - a) * (0.5 - 0.5 * std::cos(pi * s)); };
    if (t < 5) return 0.0;
    if (t < 7) return ramp(0, 45, (t - 5) / 2);
    if (t < 12) return 45.0;
    if (t < 14) return ramp(45, 90, (t - 12) / 2);
    return 90.0;
  };
  for (int k = 0; k < 77; ++k) {
    const double t = k / fps;
    const double a = angleAt(t) * pi / 180;
    test::BodyPoints b = test::standingBody();
    const Vec3 dir(-std::sin(a), -std::cos(a), 0);  // the person's right is -x in W
    test::setLimb(b, capture::Limb::kRightUpperArm, dir);
    test::setLimb(b, capture::Limb::kRightLowerArm, dir);
    // hand: fingers (M's +y) along the arm direction, palm to the camera; origin P9 beyond the wrist
    RigidTransform T;
    T.R = test::rotationAbout({0, 0, 1}, std::atan2(-dir.x(), dir.y()));
    const Vec3 wrist = b[capture::pose::kRightWrist];
    constexpr double kHandScale = 0.3;
    const test::HandPoints canon = test::canonicalHand(capture::Hand::kRight, kHandScale);
    T.d = wrist - T.R * canon[0];
    test::FrameSpec s;
    s.t = t;
    s.frame = k;
    s.body = b;
    s.right_hand = test::handInWorld(T, capture::Hand::kRight, kHandScale);
    capture::LandmarkFrame f = test::makeFrame(s);
    {
      // test::addNoise's draws (pose first, then the hand; one N(0, 1) stream, so the body's noise
      // is the same as with addNoise(f, rng, 0.5)), the hand's at kHandNoisePx
      std::normal_distribution<double> n(0.0, 1.0);
      const double w = f.width, h = f.height;
      for (auto& l : *f.pose) {
        l.x += 0.5 * n(rng) / w;
        l.y += 0.5 * n(rng) / h;
        l.z += 0.5 * n(rng) / w;
      }
      constexpr double kHandNoisePx = 0.25;
      for (auto& l : *f.right_hand) {
        l.x += kHandNoisePx * n(rng) / w;
        l.y += kHandNoisePx * n(rng) / h;
        l.z += kHandNoisePx * n(rng) / w;
      }
    }
    auto r5 = [](double v) { return std::round(v * 1e5) / 1e5; };
    for (auto& l : *f.pose) {
      l.x = r5(l.x);
      l.y = r5(l.y);
      l.z = r5(l.z);
      l.visibility = r5(l.visibility);
    }
    for (auto& l : *f.right_hand) {
      l.x = r5(l.x);
      l.y = r5(l.y);
      l.z = r5(l.z);
    }
    // World landmarks from the noise-free points (W px -> metres in MediaPipe's axes).
    constexpr double kPxPerM = 270.0;
    std::normal_distribution<double> mm(0.0, 0.001);
    auto r4 = [](double v) { return std::round(v * 1e4) / 1e4; };
    auto toWorld = [&](const Vec3& p, const Vec3& origin) {
      const Vec3 q = (p - origin) / kPxPerM;
      return capture::WorldLandmark{r4(q.x() + mm(rng)), r4(-q.y() + mm(rng)), r4(-q.z() + mm(rng))};
    };
    const Vec3 hips = 0.5 * (b[capture::pose::kLeftHip] + b[capture::pose::kRightHip]);
    capture::WorldLandmarks33 pw{};
    for (std::size_t i = 0; i < pw.size(); ++i) pw[i] = toWorld(b[i], hips);
    f.pose_world = pw;
    Vec3 centroid = Vec3::Zero();
    for (const auto& q : *s.right_hand) centroid += q;
    centroid /= static_cast<double>(s.right_hand->size());
    capture::WorldLandmarks21 hw{};
    for (std::size_t i = 0; i < hw.size(); ++i) hw[i] = toWorld((*s.right_hand)[i], centroid);
    f.right_hand_world = hw;
    frames.push_back(f);
  }
  io::writeLandmarksJsonl(argv[1], frames);
  return 0;
}
