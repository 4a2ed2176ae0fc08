// dqmotion synthesis: planar four-bar linkages from key positions (issue 18; docs/synthesis.md).
//
// STORAGE ORDERS (stated once):
//   PlanarPose      (theta, d): the moving frame M seen from the fixed frame W, p -> R(theta) p +
//   d,
//                   R(theta) the rotation about z by theta (radians, counter-clockwise).
//   ImageSpacePoint (Z1, Z2, Z3, Z4), the planar quaternion of Ravani & Roth / McCarthy
//                   ("Introduction to Theoretical Kinematics" 1990, ch. 3): Z3 = sin(theta/2),
//                   Z4 = cos(theta/2), Z1 = (dx Z3 - dy Z4)/2, Z2 = (dx Z4 + dy Z3)/2; homogeneous.
//   Coefficients    p = (p1..p8) of the G-manifold (Ge, Purwar, Zhao, Deshpande, ASME JCISE 17(3)
//                   031011, 2017) in the monomial basis b(Z) of constraintBasis(), index 0..7.
//   Vec2            (x, y).
//
// A dyad constrains the moving frame by one equation b(Z) . p = 0 (derived in docs/synthesis.md):
//   RR  moving pivot m (frame M) on the circle about the fixed pivot f (frame W), radius L
//   PR  moving pivot m on a line fixed in W      (prismatic to the ground, revolute on the coupler)
//   RP  fixed pivot f on a line fixed in M       (revolute to the ground, prismatic on the coupler)
//   PP  the coupler keeps its orientation angle  (prismatic to the ground and to the coupler)
// Pure: no I/O.
#pragma once

#include <Eigen/Core>

#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "dqm/geometry/dual_quaternion.hpp"

namespace dqm::synthesis {

using Vec2 = Eigen::Vector2d;

struct PlanarPose {
  double theta = 0;                 ///< rotation about z (radians)
  Vec2 d = Vec2::Zero();            ///< translation
  Vec2 apply(const Vec2& p) const;  ///< R(theta) p + d
};

/// A dual quaternion whose rotation is about z and whose translation has no z part (within `tol`,
/// relative to |Q| and to the key positions' own size) as a planar pose; otherwise std::nullopt
/// and *why says what was found (a tilt of the rotation axis in degrees or a z translation).
std::optional<PlanarPose> planarPose(const DualQuaternion& q, double tol = 1e-6,
                                     std::string* why = nullptr);
/// The planar pose as a dual quaternion (math (2.5): Q0 = 1/2 d Q).
DualQuaternion toDualQuaternion(const PlanarPose& p);

using ImageSpacePoint = std::array<double, 4>;
/// Planar quaternion coordinates (docs/synthesis.md eqn S1; McCarthy 1990 ch. 3).
ImageSpacePoint imageSpace(const PlanarPose& p);
/// Back from (homogeneous) image-space coordinates; throws DegeneratePose for Z3 = Z4 = 0.
PlanarPose fromImageSpace(const ImageSpacePoint& z);

using Coefficients = std::array<double, 8>;
/// b(Z) = (Z1^2+Z2^2, Z1Z3+Z2Z4, Z2Z3-Z1Z4, Z2Z4-Z1Z3, -(Z2Z3+Z1Z4), Z3Z4, Z3^2-Z4^2, Z3^2+Z4^2)
/// (docs/synthesis.md eqn S3): every dyad's constraint is b(Z) . p = 0.
Coefficients constraintBasis(const ImageSpacePoint& z);
/// The two quadratic conditions a real RR dyad's p satisfies (docs/synthesis.md eqn S5):
/// p1 p6 - p3 p4 + p2 p5 = 0 and 2 p1 p7 + p2 p4 + p3 p5 = 0 (1-based as in the docs).
std::array<double, 2> quadraticConditions(const Coefficients& p);

enum class DyadType { kRR, kPR, kRP, kPP };
const char* toString(DyadType t);
/// "RR" | "PR" | "RP" | "PP"; throws std::invalid_argument otherwise.
DyadType parseDyadType(const std::string& s);

struct Dyad {
  DyadType type = DyadType::kRR;
  Vec2 fixed_pivot = Vec2::Zero();   ///< RR, RP (frame W)
  Vec2 moving_pivot = Vec2::Zero();  ///< RR, PR (frame M)
  double length = 0;                 ///< RR: |moving pivot in W - fixed pivot|
  Vec2 line_point =
      Vec2::Zero();  ///< PR: a point of the fixed line (W); RP: of the moving line (M)
  Vec2 line_direction = Vec2::UnitX();  ///< unit direction of that line
  double angle = 0;                     ///< PP: the coupler's orientation theta (radians)
  /// The algebraic fit: the smallest singular value(s) of the key positions' linear system that
  /// this dyad came from, relative to the largest (0 when the keys satisfy it exactly).
  double algebraic_residual = 0;
};

/// p of a dyad (docs/synthesis.md eqns S4, S6, S7, S8), scaled so that p1 = 1 for RR.
Coefficients dyadCoefficients(const Dyad& d);
/// The dyad's geometric constraint at a pose, in lengths: RR |R m + d - f| - L; PR / RP the
/// signed distance from the line; PP sin(theta - angle) (dimensionless).
double constraintError(const Dyad& d, const PlanarPose& pose);

struct DyadOptions {
  std::vector<DyadType> types = {DyadType::kRR, DyadType::kPR, DyadType::kRP, DyadType::kPP};
};

/// Every real dyad of the given types that the key positions (n >= 5) determine: exact for 5 keys
/// (the Burmester dyads), least squares for more (the pencil of the three least right singular
/// vectors with the quadratic conditions imposed, Ge et al. 2017; docs/synthesis.md §3). Throws
/// std::invalid_argument for fewer than 5 keys.
std::vector<Dyad> synthesizeDyads(std::span<const PlanarPose> keys, const DyadOptions& opt = {});

// ---------------------------------------------------------------------------------------------
// Four-bars: two dyads, their position analysis, defects and ranking (docs/synthesis.md §5-6).

struct FourBar {
  Dyad a, b;
  /// "RRRR" (4R), "RRRP" (slider-crank, RR + PR), "RRPR" (inverted slider-crank, RR + RP),
  /// "PRRP" (elliptic trammel, PR + PR), "PRPR" (PR + RP), "RPPR" (RP + RP), "RRPP" (RR + PP),
  /// "PRPP" (PR + PP): the joints ground-to-ground around the loop.
  std::string typeName() const;
};

/// Where the linkage puts the coupler (one assembly branch), or nullopt where it cannot assemble.
/// driver 0: `a` drives (its crank angle, slider travel or, for RP, the coupler angle), 1: `b`.
/// sigma: +1 / -1, the assembly branch (the sign of the closing equation's arccos).
std::optional<PlanarPose> couplerPose(const FourBar& fb, int driver, double t, int sigma);
/// True when `driver` can drive this pair (a PP dyad cannot; RP drives only RP + RP).
bool canDrive(const FourBar& fb, int driver);
/// The input parameter t of the driving dyad at a pose (exact on the linkage's motion).
double driverParameter(const FourBar& fb, int driver, const PlanarPose& pose);
/// True when the driver's parameter is an angle (period 2 pi).
bool driverIsAngle(const FourBar& fb, int driver);

struct KeyFit {
  double t = 0;               ///< the driver's parameter at the reachable pose nearest the key
  int sigma = 1;              ///< its assembly branch
  int circuit = -1;           ///< the circuit (connected part of the motion) it lies on
  PlanarPose pose;            ///< the coupler pose the linkage reaches there
  double residual = 0;        ///< the largest distance, key to reached pose, of the coupler frame's
                              ///< origin and the moving pivots/line points (lengths)
  double origin_error = 0;    ///< that of the coupler frame's origin alone
  double rotation_error = 0;  ///< |theta - theta_key| (radians)
};

struct Defects {
  bool circuit = false;  ///< keys on different circuits (cannot be reached without disassembly)
  bool branch =
      false;           ///< consecutive keys on different branches of one circuit (a toggle between)
  bool order = false;  ///< the keys are not reached in their order as the driver moves one way
  bool transmission = false;  ///< the transmission angle leaves [min, 180 - min] between the keys
  bool link_ratio = false;    ///< longest / shortest link above the limit
  bool unreachable = false;   ///< some key cannot be assembled at all
  bool any() const {
    return circuit || branch || order || transmission || link_ratio || unreachable;
  }
};

struct Evaluation {
  FourBar linkage;
  int driver = 0;
  std::vector<KeyFit> keys;
  double max_residual = 0;
  double max_rotation_error = 0;  ///< radians
  Defects defects;
  std::string grashof;  ///< "crank-rocker", "double-crank", "double-rocker", "rocker-crank",
                        ///< "change-point", "non-Grashof (triple rocker)", "crank-slider",
                        ///< "rocker-slider", or "driver rotates fully" / "driver oscillates"
  std::optional<bool> grashof_condition;  ///< s + l <= p + q (4R) / crank + offset <= coupler
  bool driver_full_range = false;         ///< an angle driver can turn all the way round
  std::optional<double> transmission_min, transmission_max;  ///< degrees, from key 1 to key n
  double link_ratio = 1;                                     ///< longest / shortest link
  std::vector<double> link_lengths;  ///< ground, driver, coupler, follower (those that exist)
  std::vector<std::string> notes;
  bool recommended = false;  ///< no defect
  // the circuit of the first key, for couplerMotion: the driver's range [lo, hi] on it (an angle
  // range may pass 2 pi), whether it is the whole circle, and the way the driver turns
  std::array<double, 2> circuit_range{0, 0};
  bool circuit_full = false;
  bool two_branches = true;
  int direction = 1;
};

struct RankOptions {
  double min_transmission_deg = 30;  ///< transmission angle within [min, 180 - min]
  double max_link_ratio = 20;
  std::optional<double> max_length;  ///< every link at most this long (else excluded)
  /// Fixed pivots inside [x0, x1] x [y0, y1] (lines: must cross it), else excluded.
  std::optional<std::array<double, 4>> pivot_region;
  std::size_t samples = 2048;  ///< samples of the driver's range for the circuit analysis
};

/// Position analysis of a linkage at every key with both drivers it allows (the better kept):
/// residuals, circuit / branch / order defects, Grashof type, transmission angle, link ratio.
Evaluation evaluate(const FourBar& fb, std::span<const PlanarPose> keys,
                    const RankOptions& opt = {});

struct SynthesisResult {
  std::vector<Dyad> dyads;
  std::vector<Evaluation> candidates;  ///< ranked: recommended first, then by max_residual
  std::size_t excluded = 0;            ///< pairs outside --max-length / --pivot-region
  double scale = 1;                    ///< the key positions' size (RMS distance from their centre)
};

/// Dyads of the given types, every pair of them as a four-bar, evaluated and ranked.
SynthesisResult synthesize(std::span<const PlanarPose> keys, const DyadOptions& dopt = {},
                           const RankOptions& ropt = {});

/// The coupler's motion over the driver's range on the circuit of the first key: (t, pose)
/// pairs, `n` of them, from the first key onward in the direction that reaches the second.
std::vector<std::pair<double, PlanarPose>> couplerMotion(const Evaluation& e, std::size_t n);

}  // namespace dqm::synthesis
