// Key positions that survive jitter, independent of the frame rate (issue 12 item 4, design §4.7):
// synthetic right hands (hand_pauses.hpp), 4 pauses of 5 s and 2 s moves, Gaussian jitter of
// sigma px on every landmark coordinate, 15/30/60/120 fps, fixed RNG seeds, through the whole
// capture path (landmarks -> W -> hand pose -> recorder -> detector).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "capture/hand_pauses.hpp"
#include "dqm/capture/capture.hpp"

using namespace dqm;
using namespace dqm::capture;

namespace {
constexpr double kSigmas[] = {0.0, 0.5, 1.0, 2.0};
constexpr double kFps[] = {15.0, 30.0, 60.0, 120.0};
constexpr std::uint64_t kSeeds[] = {11, 12, 13};
}  // namespace

TEST(KeyPositionsJitter, PlanarHandExactlyFourKeysWithinOneDegreeAndTwoPixels) {
  for (double sigma : kSigmas)
    for (double fps : kFps)
      for (std::uint64_t seed : kSeeds) {
        const auto seq = test::handPausesAndMoves(fps, sigma, seed);
        const auto keys = test::captureHandKeys(seq, Space::kPlanar);
        const auto s = test::scorePauses(keys, seq, Space::kPlanar, 1.0, 2.0);
        SCOPED_TRACE("sigma " + std::to_string(sigma) + " fps " + std::to_string(fps) + " seed " +
                     std::to_string(seed));
        EXPECT_EQ(s.keys, 4u);
        EXPECT_EQ(s.during_move, 0u);
        EXPECT_EQ(s.matched, 4u) << "worst " << s.max_angle_deg << " deg, " << s.max_distance
                                 << " px";
        EXPECT_LE(s.max_angle_deg, 1.0);
        EXPECT_LE(s.max_distance, 2.0);
      }
}

TEST(KeyPositionsJitter, SpatialHandExactlyFourKeysWithinOneDegreeAndTwoPixels) {
  // The spatial frame is built from P5, P9, P10 (design §3), 22-30 px apart: sigma px of landmark
  // jitter gives ~5.3 sigma deg of rotation noise per frame, so the mean of a pause's poses alone
  // is off by ~5.3 sigma / sqrt(3.5 fps) deg (1.4 deg RMS at sigma 2, 15 fps). The key is instead
  // the rule on the hand's shape over the whole recording, fitted to the pause's 21 mean landmarks
  // (capture/hand_keys.hpp): ~5.3 sigma / sqrt(N) deg with N the frames recorded (~390 at 15 fps),
  // 0.5 deg RMS at sigma 2, 15 fps; measured worst 0.82 deg over 10 seeds (bench/driver_key_positions).
  for (double sigma : kSigmas)
    for (double fps : kFps)
      for (std::uint64_t seed : kSeeds) {
        const auto seq = test::handPausesAndMoves(fps, sigma, seed);
        const auto keys = test::captureHandKeys(seq, Space::kSpatial);
        const auto s = test::scorePauses(keys, seq, Space::kSpatial, 1.0, 2.0);
        SCOPED_TRACE("sigma " + std::to_string(sigma) + " fps " + std::to_string(fps) + " seed " +
                     std::to_string(seed));
        EXPECT_EQ(s.keys, 4u);
        EXPECT_EQ(s.detected, 4u);
        EXPECT_EQ(s.during_move, 0u);
        EXPECT_EQ(s.matched, 4u) << "worst " << s.max_angle_deg << " deg, " << s.max_distance << " px";
        EXPECT_LE(s.max_angle_deg, 1.0);
        EXPECT_LE(s.max_distance, 2.0);
      }
}

#if defined(__SANITIZE_ADDRESS__)
#define DQM_JITTER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define DQM_JITTER_ASAN 1
#endif
#endif

TEST(KeyPositionsJitter, CameraFrameHandExactlyFourKeysWithinOneDegreeAndOnePercent) {
  // The same sweep in C (hand_pauses.hpp handPausesInC: the 0.19 m hand ~0.6 m away, 1 mm of world
  // noise per coordinate as in bench/driver_key_positions and driver_depth_noise). One seed per cell
  // here (PnP on every frame); the bench runs 10. The key is the PnP of the recorded world shape against the pause's mean image
  // (capture/hand_keys.hpp handKeyInC); within 1 deg and 6 mm (1% of the distance) of the truth.
  // Under ASan only 15 and 30 fps (the hardest cells; 60 and 120 fps are 80% of the frames, ~7 s
  // of PnP in release, several minutes instrumented).
#ifdef DQM_JITTER_ASAN
  constexpr double kFpsC[] = {15.0, 30.0};
#else
  constexpr double kFpsC[] = {15.0, 30.0, 60.0, 120.0};
#endif
  for (double sigma : kSigmas)
    for (double fps : kFpsC) {
      const auto seq = test::handPausesInC(fps, sigma, 0.001, 2000);
      const auto s = test::scorePauses(test::captureHandKeysInC(seq), seq, Space::kSpatial, 1.0, 0.006);
      SCOPED_TRACE("sigma " + std::to_string(sigma) + " fps " + std::to_string(fps));
      EXPECT_EQ(s.keys, 4u);
      EXPECT_EQ(s.detected, 4u);
      EXPECT_EQ(s.during_move, 0u);
      // Where the bench's 10 seeds all met 1 deg: sigma <= 0.5 px, 1 px from 30 fps, 2 px from 60
      // fps. Below that the PnP's out-of-plane rotation from the pause's ~30 mean images is the
      // limit (worst 1.37 deg at sigma 1, 2.25 deg at sigma 2, 15 fps; docs/camera_frame.md).
      if (sigma <= 0.5 || (sigma <= 1.0 && fps >= 30) || fps >= 60)
        EXPECT_EQ(s.matched, 4u) << "worst " << s.max_angle_deg << " deg, " << 1e3 * s.max_distance << " mm";
      else
        EXPECT_LE(s.max_angle_deg, 2.5);
      EXPECT_LE(s.max_distance, 0.006);
    }
}

TEST(KeyPositionsJitter, KeysAreTakenTheSameTimeIntoThePauseAtEveryFrameRate) {
  // Frame-rate independence: the hold is in seconds, so each key is taken ~4 s after its pause
  // began (the candidate may begin up to ~0.3 s before the move ends, once the hand is within the
  // thresholds of where it stops), at the same time whatever the fps.
  std::vector<std::vector<double>> into(4);
  for (double fps : kFps) {
    const auto seq = test::handPausesAndMoves(fps, 1.0, 5);
    const auto keys = test::captureHandKeys(seq, Space::kPlanar);
    ASSERT_EQ(keys.size(), 4u) << fps;
    for (std::size_t i = 0; i < keys.size(); ++i) {
      into[i].push_back(keys[i].t - seq.begin[i]);
      EXPECT_GE(into[i].back(), 3.6) << "fps " << fps << " key " << i;
      EXPECT_LE(into[i].back(), 4.6) << "fps " << fps << " key " << i;
    }
  }
  for (std::size_t i = 0; i < into.size(); ++i) {
    const auto [lo, hi] = std::minmax_element(into[i].begin(), into[i].end());
    EXPECT_LT(*hi - *lo, 0.2) << "key " << i;
  }
}

TEST(KeyPositionsJitter, DegenerateInputs) {
  // Empty: nothing.
  EXPECT_TRUE(detectKeyPositions({}).empty());
  EXPECT_TRUE(test::captureHandKeys(test::PauseSequence{}, Space::kPlanar).empty());
  // One frame: no pause of 4 s; with hold 0 it is its own key.
  const auto seq = test::handPausesAndMoves(30, 1.0, 3);
  test::PauseSequence one;
  one.frames = {seq.frames.front()};
  EXPECT_TRUE(test::captureHandKeys(one, Space::kSpatial).empty());
  KeyPositionOptions zero;
  zero.hold = 0;
  EXPECT_EQ(test::captureHandKeys(one, Space::kSpatial, zero).size(), 1u);

  // All still (one pose held for 30 s with 2 px jitter): exactly one key, at the held pose.
  const std::vector<test::HandPause> still = {test::fourHandPauses()[1]};
  for (double fps : kFps) {
    const auto s = test::handPausesAndMoves(fps, 2.0, 8, still, 30.0, 2.0);
    const auto keys = test::captureHandKeys(s, Space::kPlanar);
    ASSERT_EQ(keys.size(), 1u) << fps;
    const auto score = test::scorePauses(keys, s, Space::kPlanar);
    EXPECT_EQ(score.matched, 1u) << fps;
  }

  // Missing frames: every third frame without the hand (tracking dropouts), and one 0.8 s loss
  // (< max_gap) inside every pause: the same 4 key positions.
  for (double fps : {15.0, 60.0}) {
    auto s = test::handPausesAndMoves(fps, 1.0, 21);
    for (std::size_t k = 0; k < s.frames.size(); ++k) {
      const double t = s.frames[k].t;
      const double local = std::fmod(t, 7.0);
      if (k % 3 == 1 || (local > 2.0 && local < 2.8)) s.frames[k].right_hand.reset();
    }
    const auto keys = test::captureHandKeys(s, Space::kPlanar);
    const auto score = test::scorePauses(keys, s, Space::kPlanar);
    EXPECT_EQ(score.keys, 4u) << fps;
    EXPECT_EQ(score.matched, 4u) << fps;
  }

  // A gap longer than max_gap (1.5 s without the hand at 1.0-2.5 s of each pause) leaves 2.5 s
  // after it: too short for the 4 s hold, so no key for any pause, and none during the moves.
  {
    auto s = test::handPausesAndMoves(30, 1.0, 22);
    for (auto& f : s.frames) {
      const double local = std::fmod(f.t, 7.0);
      if (local > 1.0 && local < 2.5) f.right_hand.reset();
    }
    EXPECT_TRUE(test::captureHandKeys(s, Space::kPlanar).empty());
  }

  // Gaps (> max_gap) after the key of a long still pause: the poses after each gap are the same
  // pause, judged on a full window again (not on the first, noisy pose), so no second key
  // (2 px jitter, spatial, 15 fps; a 1.2 s gap every 6 s of a 60 s pause).
  for (std::uint64_t seed : kSeeds) {
    auto s = test::handPausesAndMoves(15, 2.0, seed, still, 60.0, 2.0);
    std::erase_if(s.frames, [](const LandmarkFrame& f) {
      return f.t > 6.0 && std::fmod(f.t, 6.0) < 1.2;
    });
    EXPECT_EQ(test::captureHandKeys(s, Space::kSpatial).size(), 1u) << seed;
  }

  // Frames whose timestamps step back are marked by the recorder; the pause survives them.
  {
    auto s = test::handPausesAndMoves(30, 0.5, 23);
    for (std::size_t k = 50; k < s.frames.size(); k += 97) s.frames[k].t -= 0.5;
    const auto keys = test::captureHandKeys(s, Space::kPlanar);
    EXPECT_EQ(test::scorePauses(keys, s, Space::kPlanar).matched, 4u);
  }
}
