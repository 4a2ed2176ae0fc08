// dqmotion capture: a spatial hand's key positions from the 21 landmarks of the whole pause and the
// hand's shape over the whole recording (issue 12 item 4: within 1 deg at sigma >= 0.5 px). Pure.
//
// STORAGE ORDERS (once for this header): points Vec3 (x, y, z) in the track's frame (W px or C
// metres, design §3 / docs/camera_frame.md); a RigidTransform maps p to R p + d; dual quaternions
// (Q1..Q4, Q0_1..Q0_4), each part scalar LAST.
//
// Why: design §3's spatial hand frame is built from P5, P9 and P10 alone, 22-30 px (2-3 cm) apart, so
// sigma px of landmark jitter gives ~5.3 sigma deg of rotation per frame, and the mean of a pause's
// n poses is still off by ~5.3 sigma / sqrt(n) deg (docs/key_positions.md) — whatever the
// averaging, as long as only that pause's three points define it. The other 18 landmarks say
// nothing about where the rule's axes lie in the hand, but they fix the hand's rigid motion well,
// and the hand keeps its shape from pause to pause. So:
//  1. the hand's SHAPE S is the Procrustes mean of every frame's 21 points, each aligned rigidly
//     (least squares, Arun/Huang/Blostein PAMI 1987, Umeyama PAMI 1991 without scale) to the first
//     frame (the gauge); it averages the noise of all N frames recorded, not one pause's n;
//  2. the rule's frame on the shape, F = handFrameSpatial(S) (so on a noise-free hand the key is
//     exactly design §3's frame);
//  3. the pause's mean landmarks L are fitted rigidly by T: S -> L (21 points: its rotation noise is
//     ~sigma / (sqrt(n) * 45 px RMS spread), a fifth of the rule's). L is the mean over the frames of
//     the LAST HALF of the hold (the recorder's choice, 2 s by default) among those the detector
//     averaged: a candidate pause can begin while the move into it is still fading out (the
//     detector's thresholds let 10 deg and 2 cm of drift through), so the first half may hold that
//     tail and bias the key (measured in C at sigma 0: up to 0.8 deg); halving n costs little here,
//     since the fit's noise is small beside the shape's;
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
#include "dqm/capture/camera_model.hpp"
#include "dqm/capture/landmarks.hpp"
#include "dqm/geometry/dual_quaternion.hpp"

namespace dqm::capture {

using HandPoints21 = std::array<Vec3, hand::kCount>;

/// 21 zero points (an Eigen vector's default constructor leaves it uninitialised, so `{}` is not zero).
inline HandPoints21 zeroHandPoints() {
  HandPoints21 p;
  p.fill(Vec3::Zero());
  return p;
}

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
  HandPoints21 gauge_ = zeroHandPoints(), sum_ = zeroHandPoints();
  std::size_t n_ = 0;
};

/// What a pause contributes: the mean of its frames' points, how many, and their scatter.
struct PauseShape {
  HandPoints21 mean = zeroHandPoints();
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
  HandPoints21 sum_ = zeroHandPoints(), aligned_sum_ = zeroHandPoints();
  double aligned_sum2_ = 0;
  std::size_t n_ = 0;
};

inline constexpr double kShapeTestFactor = 3.0;

/// The shape test above: whether the pause's mean shape fits `shape` (of shape_frames frames)
/// within its noise. False for fewer than 2 frames on either side or non-finite points.
bool shapeFits(const HandPoints21& shape, std::size_t shape_frames, const PauseShape& pause);

/// In the camera frame C (PoseFrame::kCamera) the same idea on the tracker's inputs, since a
/// frame's points in C are its PnP of its own noisy world landmarks (camera_frame.hpp) and that
/// PnP's out-of-plane rotation of a near-planar hand is biased by the world noise (measured: 0.9 deg
/// at 1 mm of world noise, not averaging out over a pause): S is the Procrustes mean of the WORLD
/// landmarks (metres, MediaPipe's axes), the pause gives the mean of its image landmarks (px), and
/// the key is T F with F = handFrameSpatial(S) and T the PnP of S against the pause's mean image
/// (solvePnP, seeded); when the pause's frames took their depth from the body's wrist
/// (HandDepth), the hand is moved along its wrist's ray to the mean wrist depth `wrist_z` (C's z,
/// < 0) as the framer does. `pause_world` is the pause's world landmarks for the shape test.
/// nullopt when the test fails, PnP fails or the rule is degenerate.
std::optional<DualQuaternion> handKeyInC(const HandPoints21& shape_world, std::size_t shape_frames,
                                         const PauseShape& pause_world,
                                         const std::array<Eigen::Vector2d, hand::kCount>& mean_image,
                                         const CameraIntrinsics& k, const std::optional<RigidTransform>& seed,
                                         std::optional<double> wrist_z, Hand side, const DualQuaternion& sign_of);

/// The key of a pause from the hand's shape (2-4 above), in the sign of `sign_of`; nullopt when
/// the pause fails the shape test, has fewer than 2 frames, or the rule is degenerate on the shape.
std::optional<DualQuaternion> handKeyFromShape(const HandPoints21& shape, std::size_t shape_frames,
                                               const PauseShape& pause, Hand side,
                                               const DualQuaternion& sign_of);

}  // namespace dqm::capture
