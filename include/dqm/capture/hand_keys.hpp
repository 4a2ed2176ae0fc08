// dqmotion capture: a spatial hand's key positions from the 21 landmarks of the whole pause and the
// hand's shape over the whole recording (issue 12 item 4: within 1 deg at sigma >= 0.5 px). Pure.
//
// STORAGE ORDERS (once for this header): points Vec3 (x, y, z) in the track's frame (W px or C
// metres, SPEC §3 / docs/camera_frame.md); a RigidTransform maps p to R p + d; dual quaternions
// (Q1..Q4, Q0_1..Q0_4), each part scalar LAST.
//
// Why: SPEC §3's spatial hand frame is built from P5, P9 and P10 alone, 22-30 px (2-3 cm) apart, so
// sigma px of landmark jitter gives ~5.3 sigma deg of rotation per frame, and the mean of a pause's
// n poses is still off by ~5.3 sigma / sqrt(n) deg (docs/key_positions.md) — whatever the
// averaging, as long as only that pause's three points define it. The other 18 landmarks say
// nothing about where the rule's axes lie in the hand, but they fix the hand's rigid motion well,
// and the hand keeps its shape from pause to pause. So:
//  1. the hand's SHAPE S is the Procrustes mean of every frame's 21 points, each aligned rigidly
//     (least squares, Arun/Huang/Blostein PAMI 1987, Umeyama PAMI 1991 without scale) to the first
//     frame (the gauge); it averages the noise of all N frames recorded, not one pause's n;
//  2. the rule's frame on the shape, F = handFrameSpatial(S) (so on a noise-free hand the key is
//     exactly SPEC §3's frame);
//  3. the pause's mean landmarks L (the frames its key averages) are fitted rigidly by T: S -> L
//     (21 points: its rotation noise is ~sigma / (sqrt(n) * 45 px RMS spread), a fifth of the rule's);
//  4. the key is T F.
// A pause whose mean shape does not fit S within its noise (a hand that changed shape: a fist
// after an open hand) keeps the mean of its own poses: the fit's mean squared residual per
// coordinate must stay below kShapeTestFactor x its expectation s2 (1/n + 1/N) (63 - 6) / 63, s2 the
// per-coordinate scatter of the pause's frames, each aligned rigidly to the gauge, about their mean
// (so the hand's rigid jitter, e.g. PnP's depth, does not count as shape noise); a chi-square test
// on 57 degrees of freedom, whose 1e-6 quantile is ~2.1 x its mean: a factor 3 rejects only a real
// change of shape.
#pragma once

#include <array>
#include <optional>

#include "dqm/capture/body_parts.hpp"
#include "dqm/capture/landmarks.hpp"
#include "dqm/geometry/dual_quaternion.hpp"

namespace dqm::capture {

using HandPoints21 = std::array<Vec3, hand::kCount>;

/// Least-squares rigid transform T (no scale, det R = +1) with T a_i ~ b_i (Arun et al. 1987,
/// Umeyama 1991). Identity for coincident points.
RigidTransform fitRigid(const HandPoints21& a, const HandPoints21& b);

/// The running Procrustes mean of a hand's shape (1 above).
class HandShapeMean {
 public:
  /// Adds one frame's 21 points and returns them aligned rigidly to the gauge (the first frame);
  /// nullopt (nothing added) when a point is not finite.
  std::optional<HandPoints21> add(const HandPoints21& p);
  std::size_t count() const { return n_; }
  /// The mean shape in the first frame's gauge; nullopt before any frame.
  std::optional<HandPoints21> shape() const;

 private:
  HandPoints21 gauge_{}, sum_{};
  std::size_t n_ = 0;
};

/// What a pause contributes: the mean of its frames' points, how many, and their scatter.
struct PauseShape {
  HandPoints21 mean{};
  std::size_t n = 0;
  double scatter2 = 0;  ///< per-coordinate variance of the frames about `mean` (units^2)
};

/// Accumulates a pause's frames: the raw points (their mean) and the gauge-aligned ones (their
/// scatter, from the sums of q and |q|^2).
class PauseShapeSum {
 public:
  void add(const HandPoints21& raw, const HandPoints21& aligned);
  PauseShape result() const;
  std::size_t count() const { return n_; }

 private:
  HandPoints21 sum_{}, aligned_sum_{};
  double aligned_sum2_ = 0;
  std::size_t n_ = 0;
};

inline constexpr double kShapeTestFactor = 3.0;

/// The key of a pause from the hand's shape (2-4 above), in the sign of `sign_of`; nullopt when
/// the pause fails the shape test, has fewer than 2 frames, or the rule is degenerate on the shape.
std::optional<DualQuaternion> handKeyFromShape(const HandPoints21& shape, std::size_t shape_frames,
                                               const PauseShape& pause, Hand side,
                                               const DualQuaternion& sign_of);

}  // namespace dqm::capture
