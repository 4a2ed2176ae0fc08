// Key-position recall and precision over the jitter sweep (issue 12 item 4/9; design §4.7, §6).
//
// Synthetic right hands (tests/capture/hand_pauses.hpp): 4 pauses of 5 s, 2 s moves between
// them, Gaussian jitter sigma px on every landmark coordinate, at 15/30/60/120 fps, `--seeds`
// fixed RNG seeds per cell. A key position is a true positive when it is taken inside a pause
// and lies within 1 degree and 2 px of that pause's truth (pixels frame W), one per pause.
//   recall = true positives / pauses, precision = true positives / key positions found.
// Also printed: keys found, pauses with a key inside them whatever its accuracy (detected),
// keys taken during a move, the worst angle and distance error of the keys taken inside a pause,
// and the One Euro filter's noise reduction on a still hand (variance of the pose's translation and
// rotation, raw / filtered), live and offline.
// Then the same sweep in the metric camera frame C (hand_pauses.hpp handPausesInC, as
// bench/driver_depth_noise part 2): the metric hand ~0.6 m away, sigma px on the image landmarks and
// --world-noise MM (default 1; the tracker gives 1.6-10 mm) on every world-landmark coordinate,
// metric defaults; TP within 1 deg and 6 mm (1% of the distance). --world-noise -1 skips it.
//
//   driver_key_positions [--seeds N] [--angle DEG] [--distance PX] [--threshold X]
//                        [--window S] [--hysteresis F] [--smooth off|live|offline] [--world-noise MM]
// Prints numbers; asserts nothing.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "capture/hand_pauses.hpp"
#include "dqm/capture/pose_filter.hpp"

using namespace dqm;
using namespace dqm::capture;

namespace {

struct Cell {
  std::size_t pauses = 0, keys = 0, tp = 0, moves = 0, detected = 0;
  double max_deg = 0, max_px = 0;
};

const char* smoothName(int s) {
  return s == 0 ? "off" : s == 1 ? "live" : "offline";
}

std::vector<PoseSample> keysOf(const test::PauseSequence& seq, Space space,
                               const KeyPositionOptions& keys, int smooth,
                               const PoseFilterOptions& filter) {
  RecorderOptions o;
  o.mode = CaptureMode::hand(Hand::kRight, space, true);
  o.keys = keys;
  if (smooth == 1) o.smoothing = filter;
  Capture c = captureSequence(seq.frames, o);
  if (smooth == 2) smoothCaptureOffline(c, filter, keys);
  return c.tracks.at(0).key_positions;
}

void noiseReduction(const PoseFilterOptions& filter) {
  std::printf(
      "\nOne Euro filter on a still spatial right hand (sigma 1 px, 20 s; mincutoff %g Hz, "
      "beta %g, dcutoff %g Hz):\n",
      filter.mincutoff, filter.beta, filter.dcutoff);
  std::printf("%6s  %-8s %14s %14s\n", "fps", "filter", "var(d) ratio", "var(rot) ratio");
  for (double fps : {15.0, 30.0, 60.0, 120.0}) {
    std::mt19937_64 rng(99);
    const test::HandPause still{0.2, 0.1, -0.1, {30, -20, 10}};
    std::vector<PoseSample> raw;
    const auto part = BodyPart::of(Hand::kRight);
    for (std::int64_t k = 0; k < static_cast<std::int64_t>(20 * fps); ++k) {
      test::FrameSpec s;
      s.t = static_cast<double>(k) / fps;
      s.frame = k;
      s.body = test::standingBody();
      s.right_hand = test::handInWorld(test::handPauseTransform(still), Hand::kRight);
      LandmarkFrame f = test::makeFrame(s);
      test::addNoise(f, rng, 1.0);
      const PoseResult r = partPose(toWorld(f), part, Space::kSpatial);
      if (r.ok()) raw.push_back({s.t, k, *r.pose});
    }
    // Variances about the true pose, skipping the first 2 s (the filter's start).
    const DualQuaternion truth = dualQuatFromRigid(test::handPauseTransform(still));
    auto variances = [&](const std::vector<PoseSample>& v) {
      double vd = 0, vr = 0;
      std::size_t n = 0;
      for (const auto& p : v) {
        if (p.t < 2.0) continue;
        vd += (translation(p.pose) - translation(truth)).squaredNorm();
        const double a = rotationAngle(p.pose, truth);
        vr += a * a;
        ++n;
      }
      return std::pair{vd / static_cast<double>(n), vr / static_cast<double>(n)};
    };
    const auto [rd, rr] = variances(raw);
    const auto live = filterPoses(raw, filter);
    const auto offline = filterPosesOffline(raw, filter);
    const auto [ld, lr] = variances(live);
    const auto [od, orr] = variances(offline);
    std::printf("%6.0f  %-8s %14.1f %14.1f\n", fps, "live", rd / ld, rr / lr);
    std::printf("%6.0f  %-8s %14.1f %14.1f\n", fps, "offline", rd / od, rr / orr);
  }
}

void sweepInC(int seeds, double worldNoiseMm) {
  const KeyPositionOptions m = KeyPositionOptions::metricDefaults();
  std::printf(
      "\nKey positions in the camera frame C (%d seeds per cell): the metric right hand ~0.6 m away,\n"
      "sigma px on every image landmark + %g mm on every world coordinate; metric defaults (angle %g deg,\n"
      "distance %g m, pose distance %g with R %g m). TP: inside a pause, within 1 deg and 6 mm of its truth.\n",
      seeds, worldNoiseMm, m.angle, m.distance, m.threshold, m.radius);
  std::printf("%6s %5s %7s %9s %6s %8s %7s %9s %8s\n", "sigma", "fps", "recall", "precision", "keys", "detected",
              "inmove", "max deg", "max mm");
  for (double sigma : {0.0, 0.5, 1.0, 2.0}) {
    for (double fps : {15.0, 30.0, 60.0, 120.0}) {
      Cell c;
      for (int s = 0; s < seeds; ++s) {
        const auto seq = test::handPausesInC(fps, sigma, 1e-3 * worldNoiseMm, 2000 + static_cast<std::uint64_t>(s));
        const auto score = test::scorePauses(test::captureHandKeysInC(seq), seq, Space::kSpatial, 1.0, 0.006);
        c.pauses += seq.begin.size();
        c.keys += score.keys;
        c.tp += score.matched;
        c.detected += score.detected;
        c.moves += score.during_move;
        c.max_deg = std::max(c.max_deg, score.max_angle_deg);
        c.max_px = std::max(c.max_px, 1e3 * score.max_distance);
      }
      const double recall = c.pauses ? static_cast<double>(c.tp) / static_cast<double>(c.pauses) : 0;
      const double precision = c.keys ? static_cast<double>(c.tp) / static_cast<double>(c.keys) : 0;
      std::printf("%6.1f %5.0f %7.3f %9.3f %6zu %5zu/%-2zu %7zu %9.3f %8.3f\n", sigma, fps, recall, precision, c.keys,
                  c.detected, c.pauses, c.moves, c.max_deg, c.max_px);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 5, smooth = 0;
  double worldNoiseMm = 1.0;
  KeyPositionOptions keys;
  PoseFilterOptions filter;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    const double v = std::atof(argv[i + 1]);
    if (a == "--seeds")
      seeds = std::atoi(argv[i + 1]);
    else if (a == "--angle")
      keys.angle = v;
    else if (a == "--distance")
      keys.distance = v;
    else if (a == "--threshold")
      keys.threshold = v;
    else if (a == "--window")
      keys.window = v;
    else if (a == "--hysteresis")
      keys.hysteresis = v;
    else if (a == "--world-noise")
      worldNoiseMm = v;
    else if (a == "--mincutoff")
      filter.mincutoff = v;
    else if (a == "--beta")
      filter.beta = v;
    else if (a == "--smooth")
      smooth = std::string(argv[i + 1]) == "live"      ? 1
               : std::string(argv[i + 1]) == "offline" ? 2
                                                       : 0;
    else {
      std::fprintf(stderr, "unknown option %s\n", argv[i]);
      return 2;
    }
  }
  keys.validate();
  std::printf(
      "Key positions over the jitter sweep: 4 pauses of 5 s, 2 s moves, %d seeds per cell;\n"
      "angle %g deg, distance %g px, pose distance %g (R %g), hysteresis %g, window %g s, "
      "hold %g s; smoothing %s.\n"
      "TP: inside a pause, within 1 deg and 2 px of its truth (pixels frame W).\n",
      seeds, keys.angle, keys.distance, keys.threshold, keys.radius, keys.hysteresis, keys.window,
      keys.hold, smoothName(smooth));
  for (Space space : {Space::kPlanar, Space::kSpatial}) {
    std::printf("\n%s hand\n", std::string(toString(space)).c_str());
    std::printf("%6s %5s %7s %9s %6s %8s %7s %9s %8s\n", "sigma", "fps", "recall", "precision",
                "keys", "detected", "inmove", "max deg", "max px");
    for (double sigma : {0.0, 0.5, 1.0, 2.0}) {
      for (double fps : {15.0, 30.0, 60.0, 120.0}) {
        Cell c;
        for (int s = 0; s < seeds; ++s) {
          const auto seq =
              test::handPausesAndMoves(fps, sigma, 1000 + static_cast<std::uint64_t>(s));
          const auto found = keysOf(seq, space, keys, smooth, filter);
          const auto score = test::scorePauses(found, seq, space);
          c.pauses += seq.begin.size();
          c.keys += score.keys;
          c.tp += score.matched;
          c.detected += score.detected;
          c.moves += score.during_move;
          c.max_deg = std::max(c.max_deg, score.max_angle_deg);
          c.max_px = std::max(c.max_px, score.max_distance);
        }
        const double recall =
            c.pauses ? static_cast<double>(c.tp) / static_cast<double>(c.pauses) : 0;
        const double precision =
            c.keys ? static_cast<double>(c.tp) / static_cast<double>(c.keys) : 0;
        std::printf("%6.1f %5.0f %7.3f %9.3f %6zu %5zu/%-2zu %7zu %9.3f %8.3f\n", sigma, fps,
                    recall, precision, c.keys, c.detected, c.pauses, c.moves, c.max_deg, c.max_px);
      }
    }
  }
  noiseReduction(filter);
  if (worldNoiseMm >= 0) sweepInC(seeds, worldNoiseMm);
  return 0;
}
