// dqmotion capture: poses in the metric camera frame C by PnP (issue 12 items 2 and 3;
// docs/camera_frame.md, design §3 "Camera frame C"). Pure code: no I/O, no OpenCV.
//
// STORAGE ORDERS (once for this header): Vec3 (x, y, z); image points Vec2 (u, v) in pixels, as
// camera_model.hpp (OpenCV's convention: u right, v down, the centre of the top-left pixel at
// (0, 0); MediaPipe's normalised (x, y) is (x * width, y * height)); RigidTransform maps p to
// R p + d; dual quaternions are (Q1..Q4, Q0_1..Q0_4), each part scalar LAST (design §3).
//
// Frame C: metres, origin at the camera's optical centre, x right, y up, z toward the viewer, so
// everything the camera sees has z < 0. OpenCV's camera frame (x right, y down, z forward) is
// C turned half a turn about x: p_C = F p_cv with F = diag(1, -1, -1) (F = F^T = F^-1).
//
// Object points ("world" landmarks): metric points in any RIGHT-HANDED frame of the object (e.g.
// MediaPipe's hand or pose world landmarks: metres, x right, y down, z away from the camera, origin
// at the hand's centre or at the hips). solvePnP finds the rigid transform T (rotation +
// translation, no scale, no mirror) with project(F T p_i) = image_i as nearly as the data allow.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "dqm/capture/body_parts.hpp"
#include "dqm/capture/camera_model.hpp"
#include "dqm/capture/landmarks.hpp"
#include "dqm/capture/status.hpp"
#include "dqm/capture/world.hpp"
#include "dqm/geometry/dual_quaternion.hpp"

namespace dqm::capture {

using Vec2 = Eigen::Vector2d;

/// C <-> OpenCV camera frame: F = diag(1, -1, -1), its own inverse (docs/camera_frame.md).
inline const Mat3& cameraFrameFlip() {
  static const Mat3 F = Vec3(1, -1, -1).asDiagonal();
  return F;
}
/// A transform into OpenCV's camera frame -> the same transform into C (F T), and back.
RigidTransform toFrameC(const RigidTransform& T_cv);
RigidTransform fromFrameC(const RigidTransform& T_c);

enum class PnpStatus : std::uint8_t {
  kOk = 0,
  kTooFewPoints,  ///< fewer than 4 points used (after the mask)
  kNonFinite,     ///< a used object or image point is NaN or infinite
  kDegenerate,    ///< the used object points are coincident or collinear: no pose is defined
  kBehindCamera,  ///< the best pose puts a used point at or behind the camera plane (z_C >= 0)
  kNoSolution,    ///< no initialisation gave a finite pose
};
/// "ok", "too few points", "non-finite", "degenerate", "behind camera", "no solution".
std::string_view toString(PnpStatus s);

/// Robust loss on each point's reprojection error r (px): Huber rho = r^2/2 (r <= s),
/// s (r - s/2) otherwise; Cauchy rho = s^2/2 ln(1 + (r/s)^2) (Hartley & Zisserman, 2nd ed.,
/// §A6.8). Minimised by iteratively reweighted least squares inside Levenberg-Marquardt.
enum class RobustLoss : std::uint8_t { kNone, kHuber, kCauchy };

struct PnpOptions {
  RobustLoss loss = RobustLoss::kNone;
  double loss_scale_px = 2.0;  ///< s above: errors beyond it weigh less
  int max_iterations = 100;    ///< Levenberg-Marquardt iterations per start
  /// The seeded result is kept unless the unseeded one's RMS error is lower by more than this (px):
  /// near-ambiguous poses then stay on the branch of the previous frame instead of flipping.
  double seed_margin_px = 0.25;
  /// Object sets with sqrt(l3 / l1) below this (l: eigenvalues of their scatter, l1 >= l2 >= l3)
  /// also start from a plane homography and its mirror-ambiguous twin (near-planar case).
  double planar_ratio = 0.3;
};

struct PnpResult {
  PnpStatus status = PnpStatus::kNoSolution;
  /// Object frame -> C (metres): p_C = R p + d. Identity unless status == kOk.
  RigidTransform object_to_camera;
  double rms_px = 0;       ///< RMS reprojection error over the used points, through project()
  bool converged = false;  ///< Levenberg-Marquardt stopped on a small step or gradient, not the cap
  int iterations = 0;      ///< of the start that was kept
  int points_used = 0;
  bool used_seed = false;  ///< the kept result is the one refined from the seed
  bool ok() const { return status == PnpStatus::kOk; }
  /// object_to_camera as a unit dual quaternion (Q0 = 1/2 d Q, math (2.7)).
  DualQuaternion pose() const { return dualQuatFromRigid(object_to_camera); }
};

/// The pose of a metric object in C from n >= 4 correspondences world[i] <-> image[i] (see the file
/// comment). Starts: EPnP (Lepetit, Moreno-Noguer, Fua, IJCV 2009) for non-planar sets; for
/// near-planar ones also the plane homography (H&Z Alg. 4.2, decomposed as Zhang, PAMI 2000, §2.3)
/// and its twin; `seed` (e.g. the previous frame's object_to_camera). Each is refined by
/// Levenberg-Marquardt on SE(3) (H&Z §A6.2) over the undistorted reprojection error; the lowest
/// robust cost wins (the seed within opt.seed_margin_px). `mask` (empty = all; else
/// world.size() entries) excludes points, e.g. those of low visibility. Data problems come back as
/// a status; mismatched sizes or invalid intrinsics throw std::invalid_argument.
PnpResult solvePnP(std::span<const Vec3> world, std::span<const Vec2> image,
                   const CameraIntrinsics& k, const std::optional<RigidTransform>& seed = {},
                   std::span<const bool> mask = {}, const PnpOptions& opt = {});

/// A hand in C (issue 12 item 3).
struct HandPoseC {
  PnpResult pnp;  ///< world-landmark frame -> C; seed the next frame with pnp.object_to_camera
  /// The hand frame M in C: design §3's spatial rule (handFrameSpatial) applied to `points`, so its
  /// rotation is R_pnp times the rule on the world landmarks and its origin is P9 in C.
  PoseResult pose;
  std::array<Vec3, hand::kCount> points{};  ///< the 21 landmarks in C (metres), when pnp.ok()
};

/// The hand frame in C from the 21 metric world landmarks, the 21 image landmarks (px) and the
/// intrinsics. pose.status: kOk; kMissingDepth when PnP fails (pnp.status says why);
/// kNonFinite / kDegenerate from the hand-frame rule. Throws std::invalid_argument for sizes != 21.
HandPoseC handPoseInC(std::span<const Vec3> world, std::span<const Vec2> image,
                      const CameraIntrinsics& k, Hand side,
                      const std::optional<RigidTransform>& seed = {}, const PnpOptions& opt = {});

/// The body placed in C (issue 12 item 3).
struct BodyPlacementC {
  PnpResult pnp;                            ///< pose world frame (hip-centred, metres) -> C
  std::array<Vec3, pose::kCount> points{};  ///< all 33 landmarks in C = T * world, when pnp.ok()
  std::array<bool, pose::kCount> used{};    ///< the landmarks PnP used (visibility >= threshold)
};

/// Options of bodyPlacementInC: body landmarks of occluded limbs are often wrong, so Huber.
inline PnpOptions bodyPnpOptions() {
  PnpOptions o;
  o.loss = RobustLoss::kHuber;
  o.loss_scale_px = 3.0;
  return o;
}

/// The transform of the pose world frame into C by PnP of the landmarks with visibility >=
/// min_visibility (MediaPipe's drawing threshold 0.5, as PoseOptions), and every landmark mapped
/// through it (joints and limb end points in metres). Throws std::invalid_argument for sizes != 33.
BodyPlacementC bodyPlacementInC(std::span<const Vec3> world, std::span<const Vec2> image,
                                std::span<const double> visibility, const CameraIntrinsics& k,
                                double min_visibility = 0.5,
                                const std::optional<RigidTransform>& seed = {},
                                const PnpOptions& opt = bodyPnpOptions());

/// One landmark frame placed in C (issue 12 items 2-3): what the recorder records for
/// PoseFrame::kCamera.
struct CameraFrameResult {
  /// The frame in C: pose.p = the 33 body landmarks in C (metres; visibility copied), hands = the
  /// 21 landmarks in C (depth_from_pose = true: PnP gives each hand its own depth). A part that
  /// could not be placed is absent, and its status below says why.
  WorldFrame frame;
  /// Per part: kOk; kMissingPose / kMissingHand (not in this frame); kMissingDepth (the frame
  /// has no world landmarks for it, e.g. a landmark file from before they were written, or PnP
  /// failed: the PnpResult says why); kNonFinite.
  FrameStatus body = FrameStatus::kMissingPose;
  FrameStatus left_hand = FrameStatus::kMissingHand, right_hand = FrameStatus::kMissingHand;
  std::optional<PnpResult> body_pnp, left_pnp, right_pnp;  ///< each PnP that was run
  /// The hand's depth was taken from the body's wrist (CameraFramer's hand-depth rule).
  bool left_depth_from_body = false, right_depth_from_body = false;
  FrameStatus hand(Hand h) const { return h == Hand::kLeft ? left_hand : right_hand; }
};

/// Where a hand's depth in C comes from.
/// - kOwn: the hand's own PnP (21 landmarks);
/// - kBodyWrist: the hand, as placed by its PnP, is moved along the viewing ray of its wrist until
///   the wrist has the depth of the body's wrist (pose landmark 15 / 16) as the body's PnP placed
///   it; its rotation and shape are kept. Needs the body placed and its wrist visible;
/// - kAuto (the default): kBodyWrist when the hand is small in the image, its landmarks' RMS
///   distance from their centroid below small_hand_px, else kOwn. The depth from a PnP of points
///   spread r px has relative noise ~ sigma / r (docs/camera_frame.md); a hand 12 px across at 2 m
///   moved by 2-10 % per frame in Debian's photos (docs/camera_frame.md, "Measured"), the body's
///   wrist by 0.2 %. A hand near the camera (r >= small_hand_px, within about 1 m for a 60 deg
///   camera) places itself better than the body, which is then mostly out of view.
enum class HandDepth : std::uint8_t { kAuto, kOwn, kBodyWrist };

struct CameraFramerOptions {
  double min_visibility = 0.5;  ///< body landmarks used by the body's PnP (and the wrist anchor)
  HandDepth hand_depth = HandDepth::kAuto;
  double small_hand_px = 30.0;  ///< kAuto: hands spread less than this (RMS, px) take the body's depth
};

/// Places landmark frames in C one after the other: the body by bodyPlacementInC, each hand by
/// handPoseInC, each seeded with its own placement in the previous frame (forgotten when the part
/// is lost), so near-ambiguous poses stay on one branch.
class CameraFramer {
 public:
  /// `k`: the camera's intrinsics for any image size of the same aspect ratio (scaledTo).
  /// Validates k (std::invalid_argument).
  explicit CameraFramer(CameraIntrinsics k, double min_visibility = 0.5);
  CameraFramer(CameraIntrinsics k, const CameraFramerOptions& options);
  /// `f` in C, with the intrinsics scaled to f's image size; std::invalid_argument (naming both
  /// sizes) for an image of another aspect ratio or a size <= 0.
  CameraFrameResult place(const LandmarkFrame& f);
  /// Forget the seeds (a new recording).
  void reset();
  /// The intrinsics as given, and as scaled for the last frame's size.
  const CameraIntrinsics& intrinsics() const { return given_; }
  const CameraIntrinsics& intrinsicsUsed() const { return used_; }

 private:
  CameraIntrinsics given_, used_;
  CameraFramerOptions opt_;
  std::optional<RigidTransform> seed_body_, seed_left_, seed_right_;
};

}  // namespace dqm::capture
