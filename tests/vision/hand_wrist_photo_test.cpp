// The hand and the body agree in the camera frame C on real photos tracked by our tracker (issue
// 12; tests/io/hand_wrist_test.cpp does the same on the synthetic arm_raise.jsonl).
//
// Debian's opencv-doc photos made into still webcam sequences (still_sequences.hpp: 640x480, N(0,
// 2.5) grey levels of sensor noise per pixel and channel, fixed seed, 150 frames at 30 fps),
// tracked by the Holistic tracker as video, placed in C frame by frame as `dqmotion capture` places
// them (CameraFramer, the 60 deg default FOV, HandDepth::kAuto). With P0 the hand's wrist and P9
// its middle MCP (the hand frame's origin, design §3) in C, and W the body's wrist landmark in C
// (the same side, visibility >= 0.5):
//
//   |P9 - (W + (P9 - P0))| = |P0 - W|   the origin against the body's wrist plus the hand's own
//                                       wrist-to-knuckle vector;
//   | |P9 - W| - |P9 - P0| | <= |P0 - W| the origin a palm length |P9 - P0| from the body's wrist,
//
// so one bound on the wrist gap |P0 - W| bounds both. The bound, from the hand's size: the hand
// model's wrist and the pose model's wrist mark the same joint, so they must lie within HALF A PALM
// (|P9 - P0| / 2, ~5 cm) of each other; a gap beyond it puts the body's wrist nearer the palm's
// middle than the hand's wrist, another point of the hand. The depth: both messi5 views' hands are
// small in the image (RMS spread < 30 px), so HandDepth::kAuto moves each along its wrist's viewing
// ray to the depth of the body's wrist; the gap is then the sum of (a) the two models' wrist
// landmarks' image disagreement, (b) the hand PnP's residual at P0 and (c) the body PnP's at its
// wrist, each times Z / f, across the line of sight, and no depth noise of the hand enters it.
// The tracker's first 0.5 s converge from the detection ROI (docs/camera_frame.md: the spine's
// depth moves 10 cm): the bound applies from frame 15 on (the nearer view's left hand is 5.6-14 cm
// off in frames 0-7 with its two wrists only 2-5 px apart in the image: the placements, (b) and
// (c), had not settled).
// Measured (printed; docs/camera_frame.md): the gap's median 3-37 mm, its maximum 11-47 mm, against
// half palms of 44-51 mm. The hand's OWN depth (HandDepth::kOwn, printed too) lies 0.24-0.59 m
// beyond the body's wrist on these hands (12-36 % of the distance), which is why small hands take
// the body's. The basketball photos' hands (~10 px across) are not checked: the two models' wrists
// there are 2-35 px apart in the image (a known limit, still_sequence_test.cpp).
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

constexpr int kFrames = 150;           // 5 s at 30 fps
constexpr std::int64_t kSettled = 15;  // the tracker's first 0.5 s converge (see above)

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

/// One frame's hand and body wrist in C.
struct WristGap {
  std::int64_t frame = 0;
  bool depthFromBody = false;
  double gap = 0;       ///< |P0 - W|, m
  double across = 0;    ///< its part across the line of sight through W, m
  double farther = 0;   ///< its part along it, m (> 0: the hand's wrist farther from the camera)
  double imagePx = 0;   ///< the two models' wrist landmarks apart in the image, px
  double palm = 0;      ///< |P9 - P0|, m
  double origin = 0;    ///< | |P9 - W| - |P9 - P0| |, m
  double distance = 0;  ///< |W|, m
};

std::vector<WristGap> measure(const std::vector<LandmarkFrame>& frames, Hand h, HandDepth depth) {
  std::vector<WristGap> out;
  CameraFramerOptions fo;
  fo.hand_depth = depth;
  CameraFramer framer(intrinsicsFromFov(640, 480, kDefaultHorizontalFovDeg), fo);
  const auto wi = static_cast<std::size_t>(h == Hand::kLeft ? pose::kLeftWrist : pose::kRightWrist);
  for (const auto& f : frames) {
    const CameraFrameResult r = framer.place(f);
    const auto& hand = h == Hand::kLeft ? r.frame.left_hand : r.frame.right_hand;
    const auto& img = h == Hand::kLeft ? f.left_hand : f.right_hand;
    if (!r.frame.pose || !hand || !img || !f.pose || (*f.pose)[wi].visibility < 0.5) continue;
    WristGap g;
    g.frame = f.frame;
    g.depthFromBody = h == Hand::kLeft ? r.left_depth_from_body : r.right_depth_from_body;
    const Vec3 W = r.frame.pose->p[wi];
    const Vec3 P0 = hand->p[hand::kWrist], P9 = hand->p[hand::kMiddleMcp];
    const Vec3 d = P0 - W, ray = W.normalized();  // the line of sight through the body's wrist
    g.gap = d.norm();
    g.farther = d.dot(ray);
    g.across = (d - g.farther * ray).norm();
    g.imagePx = std::hypot(((*img)[0].x - (*f.pose)[wi].x) * f.width,
                           ((*img)[0].y - (*f.pose)[wi].y) * f.height);
    g.palm = (P9 - P0).norm();
    g.origin = std::abs((P9 - W).norm() - g.palm);
    g.distance = W.norm();
    out.push_back(g);
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

template <class F>
std::vector<double> column(const std::vector<WristGap>& g, F get, std::int64_t from = 0) {
  std::vector<double> v;
  for (const auto& e : g)
    if (e.frame >= from) v.push_back(get(e));
  return v;
}

void print(const std::string& what, const std::vector<WristGap>& g) {
  auto med = [&](auto get) { return median(column(g, get, kSettled)); };
  auto mx = [&](auto get) {
    const auto v = column(g, get, kSettled);
    return v.empty() ? NAN : *std::max_element(v.begin(), v.end());
  };
  std::size_t fromBody = 0;
  double all = 0;
  for (const auto& e : g) {
    fromBody += e.depthFromBody ? 1 : 0;
    all = std::max(all, e.gap);
  }
  std::printf(
      "%-34s %3zu frames (%3zu depth from the body), distance %.3f m, half palm %.4f m; from frame "
      "%lld: wrist gap "
      "|P0-W| median %.4f max %.4f m (across %.4f / %.4f, farther %+.4f m median), image gap "
      "median %.2f max %.2f "
      "px, | |P9-W| - |P9-P0| | max %.4f m; all frames: gap max %.4f m\n",
      what.c_str(), g.size(), fromBody, med([](const WristGap& e) { return e.distance; }),
      med([](const WristGap& e) { return e.palm / 2; }), static_cast<long long>(kSettled),
      med([](const WristGap& e) { return e.gap; }), mx([](const WristGap& e) { return e.gap; }),
      med([](const WristGap& e) { return e.across; }),
      mx([](const WristGap& e) { return e.across; }),
      med([](const WristGap& e) { return e.farther; }),
      med([](const WristGap& e) { return e.imagePx; }),
      mx([](const WristGap& e) { return e.imagePx; }),
      mx([](const WristGap& e) { return e.origin; }), all);
}

#if defined(__SANITIZE_ADDRESS__)
#define DQM_HAND_WRIST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define DQM_HAND_WRIST_ASAN 1
#endif
#endif

TEST(HandWristPhoto, MessiHandsSitAtTheBodysWristInC) {
#ifdef DQM_HAND_WRIST_ASAN
  // 300 tracked frames (~16 s in release, minutes under ASan); the placement it checks runs under
  // the sanitizers in HandWrist.* (tests/io/hand_wrist_test.cpp) and CameraCapture.*.
  GTEST_SKIP() << "a 300-frame tracking measurement: run in the release build";
#endif
  for (const auto& p : {vt::StillPhoto{"messi5.jpg"}, vt::messiNearer()}) {
    const auto& frames = tracked(p);
    ASSERT_EQ(frames.size(), static_cast<std::size_t>(kFrames));
    for (Hand h : {Hand::kRight, Hand::kLeft}) {
      const std::string what = p.label() + " " + std::string(name(h));
      SCOPED_TRACE(what);
      const auto gaps = measure(frames, h, HandDepth::kAuto);
      print(what, gaps);
      print(what + " (own PnP depth)", measure(frames, h, HandDepth::kOwn));
      // The hand and the body's wrist are placed in every frame from the settled one on.
      EXPECT_GE(gaps.size(), static_cast<std::size_t>(kFrames - kSettled));
      for (const auto& g : gaps) {
        EXPECT_TRUE(g.depthFromBody) << g.frame;  // small hands: the body's depth (see above)
        if (g.frame < kSettled) continue;
        EXPECT_GT(g.palm, 0.06) << g.frame;  // an adult's wrist to middle MCP, ~0.10 m
        EXPECT_LT(g.palm, 0.14) << g.frame;
        EXPECT_LT(g.gap, g.palm / 2) << "frame " << g.frame << ": the hand's wrist " << g.gap
                                     << " m from the body's (image " << g.imagePx << " px)";
        EXPECT_LE(g.origin, g.gap + 1e-12) << g.frame;  // the triangle inequality above
      }
    }
  }
}

}  // namespace
}  // namespace dqm::vision
