// One Euro smoothing of poses (Casiez et al. 2012; issue 12 item 5): live and zero-lag offline.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "capture/hand_pauses.hpp"
#include "dqm/capture/pose_filter.hpp"
#include "dqm/capture/recorder.hpp"

using namespace dqm;
using namespace dqm::capture;

namespace {
DualQuaternion poseOf(double angle_z, const Vec3& d) {
  return dualQuatFromRotationTranslation(quatFromAxisAngle({0, 0, 1}, angle_z), d);
}

std::vector<PoseSample> sequence(double fps, double seconds,
                                 const std::function<DualQuaternion(double)>& f) {
  std::vector<PoseSample> out;
  for (std::int64_t k = 0; k < static_cast<std::int64_t>(seconds * fps); ++k) {
    const double t = static_cast<double>(k) / fps;
    out.push_back({t, k, f(t)});
  }
  return out;
}

double meanSquaredError(const std::vector<PoseSample>& v, const DualQuaternion& truth, double from,
                        bool rotation) {
  double s = 0;
  std::size_t n = 0;
  for (const auto& p : v) {
    if (p.t < from) continue;
    const double e =
        rotation ? rotationAngle(p.pose, truth) : (translation(p.pose) - translation(truth)).norm();
    s += e * e;
    ++n;
  }
  return s / static_cast<double>(n);
}
}  // namespace

TEST(OneEuro, AlphaAndScalarFilter) {
  // alpha = 1 / (1 + tau / Te), tau = 1 / (2 pi fc) (Casiez et al. 2012).
  EXPECT_NEAR(oneEuroAlpha(1.0 / 30, 1.0), 1.0 / (1.0 + 30.0 / (2 * M_PI)), 1e-15);
  OneEuroFilter f(1.0, 0.0, 1.0);
  EXPECT_EQ(f.filter(0.0, 5.0), 5.0);  // the first sample passes
  const double a = oneEuroAlpha(0.1, 1.0);
  EXPECT_NEAR(f.filter(0.1, 6.0), a * 6 + (1 - a) * 5, 1e-15);    // beta 0: plain low-pass
  EXPECT_NEAR(f.filter(0.1, 100.0), a * 6 + (1 - a) * 5, 1e-15);  // repeated time: unchanged
  EXPECT_EQ(f.filter(0.05, 7.0), 7.0);                            // back in time: restart
  EXPECT_THROW(OneEuroFilter(0, 0, 1), std::invalid_argument);
  EXPECT_THROW(OneEuroFilter(1, -1, 1), std::invalid_argument);
}

TEST(OneEuro, ConstantStaysConstant) {
  const DualQuaternion q = poseOf(0.7, {12, -30, 5});
  for (double fps : {15.0, 120.0}) {
    const auto in = sequence(fps, 5, [&](double) { return q; });
    for (const auto& out : {filterPoses(in), filterPosesOffline(in)})
      for (const auto& p : out) {
        EXPECT_LT(poseDistance(p.pose, q, 100), 1e-12);
        EXPECT_NEAR(p.pose.real.norm(), 1.0, 1e-12);
      }
  }
  // Signs flipping frame to frame (Q and -Q, design §3): still the same pose, continuous signs.
  auto in = sequence(30, 3, [&](double) { return q; });
  for (std::size_t i = 1; i < in.size(); i += 2) in[i].pose = -in[i].pose;
  const auto out = filterPoses(in);
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_LT(poseDistance(out[i].pose, q, 100), 1e-12);
    if (i) {
      EXPECT_GT(dot(out[i].pose.real, out[i - 1].pose.real), 0);
    }
  }
}

TEST(OneEuro, StepIsFollowedWithoutOvershoot) {
  const DualQuaternion a = poseOf(0.0, {0, 0, 0}), b = poseOf(0.5, {100, 0, 0});
  for (double fps : {15.0, 30.0, 120.0}) {
    const auto in = sequence(fps, 4, [&](double t) { return t < 1.0 ? a : b; });
    const auto out = filterPoses(in);
    for (const auto& p : out) {
      const double x = translation(p.pose).x();
      EXPECT_GE(x, -1e-9);
      EXPECT_LE(x, 100 + 1e-9);  // no overshoot
      if (p.t >= 2.0) {          // 1 s after the step: there
        EXPECT_NEAR(x, 100, 0.5) << fps;
        EXPECT_NEAR(rotationAngle(p.pose, b), 0, 0.005) << fps;
      }
    }
  }
}

TEST(OneEuro, NoiseVarianceReducedOnAStillPose) {
  // A still pose with N(0, 1 px) on each translation axis and N(0, 1 deg) on each rotation axis.
  // Defaults (mincutoff 1 Hz, beta 0.02): at 30 fps the mean squared error falls by >= 5x live
  // and >= 10x offline (a plain 1 Hz low-pass gives alpha / (2 - alpha) = 1/10.5; the speed
  // term raises the cutoff a little on noise).
  const DualQuaternion truth = poseOf(0.3, {40, 20, -10});
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  constexpr double deg = M_PI / 180.0;
  auto in = sequence(30, 60, [&](double) {
    const Quaternion dq = quatFromAxisAngle({1, 0, 0}, n(rng) * deg) *
                          quatFromAxisAngle({0, 1, 0}, n(rng) * deg) *
                          quatFromAxisAngle({0, 0, 1}, n(rng) * deg);
    const Vec3 d = translation(truth) + Vec3(n(rng), n(rng), n(rng));
    return dualQuatFromRotationTranslation(truth.real * dq, d);
  });
  const auto live = filterPoses(in), offline = filterPosesOffline(in);
  for (bool rot : {false, true}) {
    const double raw = meanSquaredError(in, truth, 2.0, rot);
    EXPECT_GT(raw / meanSquaredError(live, truth, 2.0, rot), 5.0)
        << (rot ? "rotation" : "translation");
    EXPECT_GT(raw / meanSquaredError(offline, truth, 2.0, rot), 10.0)
        << (rot ? "rotation" : "translation");
  }
}

TEST(OneEuro, OfflineHasNoDelayOnARamp) {
  // x = 20 t px and a rotation of 10 deg/s: the live filter lags (its cutoff at 20 px/s is
  // ~1.4 Hz: ~2 px behind); forward-backward cancels the lag away from the ends.
  const double fps = 60;
  auto truthAt = [](double t) { return poseOf(10 * M_PI / 180 * t, {20 * t, 5, 0}); };
  const auto in = sequence(fps, 10, truthAt);
  const auto live = filterPoses(in), offline = filterPosesOffline(in);
  double live_lag = 0, offline_err = 0, offline_rot = 0;
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (in[i].t < 2.0 || in[i].t > 8.0) continue;
    const DualQuaternion truth = truthAt(in[i].t);
    live_lag = std::max(live_lag, translation(truth).x() - translation(live[i].pose).x());
    offline_err = std::max(offline_err, (translation(offline[i].pose) - translation(truth)).norm());
    offline_rot = std::max(offline_rot, rotationAngle(offline[i].pose, truth));
  }
  EXPECT_GT(live_lag, 1.0);
  EXPECT_LT(offline_err, 0.02);
  EXPECT_LT(offline_rot, 1e-4);
}

TEST(OneEuro, TimeStampsWithGaps) {
  const DualQuaternion a = poseOf(0.0, {0, 0, 0}), b = poseOf(1.0, {200, 0, 0});
  // A gap longer than max_gap (1 s): the filter restarts, nothing is blended across it.
  std::vector<PoseSample> in;
  for (int k = 0; k < 30; ++k) in.push_back({k / 30.0, k, a});
  for (int k = 0; k < 30; ++k) in.push_back({3.0 + k / 30.0, 30 + k, b});
  for (const auto& out : {filterPoses(in), filterPosesOffline(in)}) {
    for (std::size_t i = 0; i < 30; ++i) EXPECT_LT(poseDistance(out[i].pose, a, 100), 1e-12);
    for (std::size_t i = 30; i < 60; ++i) EXPECT_LT(poseDistance(out[i].pose, b, 100), 1e-12);
  }
  // A shorter gap (0.5 s, < max_gap): Te is the real time step, so the output moves most of the
  // way at once (alpha >= alpha(0.5 s, 1 Hz) = 0.76), never past the new value.
  PoseFilter f;
  for (int k = 0; k < 30; ++k) f.filter(k / 30.0, a);
  const double x = translation(f.filter(29 / 30.0 + 0.5, b)).x();
  EXPECT_GT(x, oneEuroAlpha(0.5, 1.0) * 200 - 1e-9);
  EXPECT_LE(x, 200);
  // Repeated and earlier time stamps, NaN and degenerate poses: no NaN out, never a crash.
  PoseFilter g;
  g.filter(1.0, a);
  EXPECT_TRUE(g.filter(1.0, b).finite());
  EXPECT_LT(poseDistance(g.filter(1.0, b), a, 100), 1e-12);  // same time: the estimate stays
  EXPECT_LT(poseDistance(g.filter(0.5, b), b, 100), 1e-12);  // back in time: restart
  DualQuaternion bad = a;
  bad.real.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(g.filter(0.6, bad).finite());  // passed through, state untouched
  EXPECT_LT(poseDistance(g.filter(0.6, b), b, 100), 1e-12);
  EXPECT_EQ(filterPoses({}).size(), 0u);
  EXPECT_EQ(filterPosesOffline({}).size(), 0u);
  EXPECT_EQ(filterPosesOffline({{0.0, 0, a}}).size(), 1u);
}

TEST(OneEuro, InvalidOptions) {
  auto bad = [](auto change) {
    PoseFilterOptions o;
    change(o);
    EXPECT_THROW(PoseFilter{o}, std::invalid_argument);
  };
  bad([](PoseFilterOptions& o) { o.mincutoff = 0; });
  bad([](PoseFilterOptions& o) { o.beta = -1; });
  bad([](PoseFilterOptions& o) { o.dcutoff = std::nan(""); });
  bad([](PoseFilterOptions& o) { o.max_gap = 0; });
  bad([](PoseFilterOptions& o) { o.radius = -1; });
}

TEST(OneEuro, RecorderSmoothsLiveAndOffline) {
  // A still spatial hand with 1 px landmark jitter: smoothing (live or offline) brings the poses
  // closer to the truth; key positions are still found.
  const std::vector<test::HandPause> still = {test::fourHandPauses()[2]};
  const auto seq = test::handPausesAndMoves(30, 1.0, 4, still, 8.0, 2.0);
  RecorderOptions o;
  o.mode = CaptureMode::hand(Hand::kRight, Space::kSpatial, true);
  const Capture raw = captureSequence(seq.frames, o);
  o.smoothing = PoseFilterOptions{};
  const Capture live = captureSequence(seq.frames, o);
  Capture offline = raw;
  smoothCaptureOffline(offline, PoseFilterOptions{}, o.keys);
  const double e_raw = meanSquaredError(raw.tracks[0].poses, seq.spatial[0], 1.0, false);
  EXPECT_GT(e_raw / meanSquaredError(live.tracks[0].poses, seq.spatial[0], 1.0, false), 3.0);
  EXPECT_GT(e_raw / meanSquaredError(offline.tracks[0].poses, seq.spatial[0], 1.0, false), 6.0);
  for (const Capture* c : {&raw, &live, static_cast<const Capture*>(&offline)}) {
    ASSERT_EQ(c->tracks[0].key_positions.size(), 1u);
    EXPECT_EQ(c->tracks[0].poses.size(), raw.tracks[0].poses.size());
    EXPECT_EQ(c->tracks[0].recorded.size(), c->tracks[0].poses.size());
  }
}
