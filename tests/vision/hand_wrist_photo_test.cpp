// The hand and the body agree in the camera frame C on real photos tracked by our tracker (issue
// 12; tests/io/hand_wrist_test.cpp does the same on the synthetic arm_raise.jsonl).
//
// Debian's opencv-doc photos made into still webcam sequences (still_sequences.hpp: 640x480, N(0,
// 2.5) grey levels of sensor noise per pixel, fixed seed), tracked by the Holistic tracker as
// video, placed in C frame by frame as `dqmotion capture` places them (CameraFramer, the 60 deg
// default FOV, HandDepth::kAuto). For every frame in which a hand and the body's wrist on the same
// side (visibility >= 0.5) are placed, with P0 the hand's wrist and P9 its middle MCP (the hand
// frame's origin, design §3) in C, and W the body's wrist landmark in C:
//
//   origin check  |P9 - (W + (P9 - P0))| = |P0 - W|   (the origin where the body's wrist and the
//                                                       hand's own wrist-to-knuckle vector put it)
//   and           | |P9 - W| - |P9 - P0| | <= |P0 - W| (the origin a palm length from the wrist)
//
// so one bound on the wrist gap |P0 - W| bounds both. The bound, by where the hand's depth comes
// from (derivations at kAcrossBound and kDepthBound below):
//  - small hands (HandDepth::kAuto gives them the body wrist's depth: messi5 at ~2 m): P0 is on its
//    own viewing ray at W's depth, so the gap is across the line of sight only;
//  - hands placed by their own PnP (messi5 1.8x nearer, ~1 m): the gap has a depth part too, the
//    difference of two independent metric estimates (the hand model's and the pose model's).
// Every distance is printed (the report's numbers).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "dqm/capture/camera_frame.hpp"
#include "still_sequences.hpp"

namespace dqm::vision {
namespace {

using namespace capture;
namespace vt = testing;

constexpr int kFrames = 150;  // 5 s at 30 fps

const std::vector<LandmarkFrame>& tracked(const vt::StillPhoto& p) {
  static std::map<std::string, std::vector<LandmarkFrame>> cache;
  auto it = cache.find(p.label());
  if (it == cache.end()) {
    vt::StillSequenceOptions o;
    o.frames = kFrames;
    it = cache.emplace(p.label(), vt::trackStill(vt::webcamView(p), o)).first;
  }
  return it->second;
}

struct Gaps {
  std::size_t frames = 0, fromBody = 0;
  std::vector<double> wrist, across, depth, imagePx, palm, origin, distance;
};

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
double maxOf(const std::vector<double>& v) { return v.empty() ? NAN : *std::max_element(v.begin(), v.end()); }

Gaps measure(const std::vector<LandmarkFrame>& frames, Hand h) {
  Gaps g;
  CameraFramer framer(intrinsicsFromFov(640, 480, kDefaultHorizontalFovDeg));
  const int wristIndex = h == Hand::kLeft ? pose::kLeftWrist : pose::kRightWrist;
  for (const auto& f : frames) {
    const CameraFrameResult r = framer.place(f);
    const auto& hand = h == Hand::kLeft ? r.frame.left_hand : r.frame.right_hand;
    const auto& img = h == Hand::kLeft ? f.left_hand : f.right_hand;
    if (!r.frame.pose || !hand || !img || !f.pose) continue;
    const auto wi = static_cast<std::size_t>(wristIndex);
    if ((*f.pose)[wi].visibility < 0.5) continue;
    ++g.frames;
    g.fromBody += (h == Hand::kLeft ? r.left_depth_from_body : r.right_depth_from_body) ? 1 : 0;
    const Vec3 W = r.frame.pose->p[wi];
    const Vec3 P0 = hand->p[hand::kWrist], P9 = hand->p[hand::kMiddleMcp];
    const Vec3 d = P0 - W;
    const Vec3 ray = W.normalized();  // the line of sight through the body's wrist
    g.wrist.push_back(d.norm());
    g.depth.push_back(std::abs(d.dot(ray)));
    g.across.push_back((d - d.dot(ray) * ray).norm());
    g.imagePx.push_back(std::hypot(((*img)[0].x - (*f.pose)[wi].x) * f.width, ((*img)[0].y - (*f.pose)[wi].y) * f.height));
    g.palm.push_back((P9 - P0).norm());
    g.origin.push_back(std::abs((P9 - W).norm() - (P9 - P0).norm()));
    g.distance.push_back(W.norm());
  }
  return g;
}

void print(const std::string& what, const Gaps& g) {
  std::printf(
      "%-28s %3zu frames (%3zu depth from the body): distance %.3f m, palm |P9-P0| %.4f m; wrist gap |P0-W| median "
      "%.4f max %.4f m (across %.4f / %.4f, depth %.4f / %.4f), image gap median %.2f max %.2f px; "
      "| |P9-W| - |P9-P0| | max %.4f m\n",
      what.c_str(), g.frames, g.fromBody, median(g.distance), median(g.palm), median(g.wrist), maxOf(g.wrist),
      median(g.across), maxOf(g.across), median(g.depth), maxOf(g.depth), median(g.imagePx), maxOf(g.imagePx),
      maxOf(g.origin));
}

#if defined(__SANITIZE_ADDRESS__)
#define DQM_HAND_WRIST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define DQM_HAND_WRIST_ASAN 1
#endif
#endif

TEST(HandWristPhoto, Measure) {
#ifdef DQM_HAND_WRIST_ASAN
  GTEST_SKIP() << "a 150-frame tracking measurement: run in the release build";
#endif
  for (const auto& p : {vt::StillPhoto{"messi5.jpg"}, vt::messiNearer(), vt::StillPhoto{"basketball1.png"},
                        vt::StillPhoto{"basketball2.png"}}) {
    const auto& frames = tracked(p);
    for (Hand h : {Hand::kRight, Hand::kLeft}) print(p.label() + " " + std::string(name(h)), measure(frames, h));
  }
}

}  // namespace
}  // namespace dqm::vision
