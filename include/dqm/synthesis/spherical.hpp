// dqmotion synthesis: spherical four-bar linkages from the rotations of spatial key positions
// (issue 18 item 3; docs/synthesis.md §9-11).
//
// STORAGE ORDERS (stated once):
//   Mat3 R          a key's rotation, the moving frame M seen from the fixed frame W: x_W = R x_M.
//   Vec3            (x, y, z); axes are unit vectors through the sphere's centre.
//   SphericalCoefficients p = (p11, p12, p13, p21, ..., p33, p10) = (vec_rowmajor(u v^T), -cos a):
//                   the spherical G-manifold's 10 coefficients in the basis b(R) =
//                   (vec_rowmajor(R), 1) of sphericalBasis() (docs/synthesis.md eqn S11).
//
// A spherical RR dyad: a fixed axis u (frame W) and a moving axis v (frame M) joined by a link of
// arc a (the angle between them): u . (R v) = cos a at every pose (McCarthy & Soh, "Geometric
// Design of Linkages", 2nd ed. 2011, ch. 8; docs eqn S11). A spherical four-bar is two such dyads;
// every axis passes through one point, the sphere's centre, so the linkage moves only the keys'
// rotations: their translations are ignored and reported (translationFit()).
// Pure: no I/O.
#pragma once

#include <Eigen/Core>

#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "dqm/geometry/types.hpp"

namespace dqm::synthesis {

using SphericalCoefficients = std::array<double, 10>;

/// b(R) = (R11, R12, R13, R21, ..., R33, 1) (docs eqn S11): u . (R v) - cos a = b(R) . p.
SphericalCoefficients sphericalBasis(const Mat3& R);

struct SphericalDyad {
  Vec3 fixed_axis = Vec3::UnitZ();   ///< u, unit, frame W
  Vec3 moving_axis = Vec3::UnitZ();  ///< v, unit, frame M
  double arc = 0;                    ///< a = angle(u, R v) in [0, pi] (radians)
  /// |A p| / (|p| sigma_max) of the keys' linear system (0 when the keys satisfy it exactly).
  double algebraic_residual = 0;
};

/// p = (vec(u v^T), -cos a) (docs eqn S11).
SphericalCoefficients sphericalDyadCoefficients(const SphericalDyad& d);
/// The dyad's constraint at a rotation, as an angle: angle(u, R v) - a (radians).
double sphericalConstraintError(const SphericalDyad& d, const Mat3& R);

/// Every real spherical RR dyad the key rotations (n >= 5) determine: exact for 5 keys (the
/// spherical Burmester axes, at most six pairs), least squares for more (the pencil of the five
/// least right singular vectors with the rank-one conditions imposed; docs §9). (u, v, a),
/// (-u, -v, a), (-u, v, pi - a) are one dyad (the same joint axes): each is returned with arc <=
/// pi / 2 and u's largest component positive. Throws std::invalid_argument for fewer than 5 keys,
/// a key that is not a rotation, keys that all share one rotation (pure translations) or two keys
/// with the same rotation.
std::vector<SphericalDyad> synthesizeSphericalDyads(std::span<const Mat3> keys);

struct SphericalFourBar {
  SphericalDyad a, b;
};

/// Where the linkage puts the coupler with dyad `driver` (0: a, 1: b) at crank angle t on the
/// assembly branch sigma (+1 / -1), or nullopt where it does not assemble (docs eqns S12, S13).
std::optional<Mat3> sphericalCouplerRotation(const SphericalFourBar& fb, int driver, double t,
                                             int sigma);
/// The crank angle of the driving dyad at a rotation (exact on the linkage's motion, eqn S12).
double sphericalDriverAngle(const SphericalFourBar& fb, int driver, const Mat3& R);

struct SphericalKeyFit {
  double t = 0;                      ///< the crank angle of the reachable rotation nearest the key
  int sigma = 1;                     ///< its assembly branch
  int circuit = -1;                  ///< the circuit it lies on
  Mat3 rotation = Mat3::Identity();  ///< the coupler rotation the linkage reaches there
  double residual = 0;               ///< the rotation angle from the key to it (radians)
};

struct SphericalEvaluation {
  SphericalFourBar linkage;
  int driver = 0;
  std::vector<SphericalKeyFit> keys;
  double max_residual = 0;  ///< radians: the largest coupler rotation angle from a key
  /// The same defects as the planar four-bar (transmission: the angle between the coupler's and
  /// the follower's great circles at the follower's moving axis, docs §10).
  bool circuit = false, branch = false, order = false, transmission = false,
       link_ratio_defect = false, unreachable = false;
  bool anyDefect() const {
    return circuit || branch || order || transmission || link_ratio_defect || unreachable;
  }
  std::string grashof;             ///< as planar: crank-rocker, double-crank, ..., non-Grashof
  bool grashof_condition = false;  ///< s + l <= p + q on the arcs (docs §10)
  bool driver_full_range = false;  ///< the crank turns all the way round (position analysis)
  std::optional<double> transmission_min, transmission_max;  ///< degrees, key 1 to key n
  std::array<double, 4> arcs{};  ///< ground, driver, coupler, follower (radians)
  double link_ratio = 1;         ///< longest / shortest arc
  bool recommended = false;
  // key 1's circuit: the crank's range [lo, hi] (hi may pass 2 pi), whole circle, direction
  std::array<double, 2> circuit_range{0, 0};
  bool circuit_full = false;
  int direction = 1;
};

struct SphericalRankOptions {
  double min_transmission_deg = 30;
  double max_link_ratio = 20;
  std::optional<double> max_arc;  ///< every arc at most this (radians), else excluded
  std::size_t samples = 2048;
};

SphericalEvaluation evaluateSpherical(const SphericalFourBar& fb, std::span<const Mat3> keys,
                                      const SphericalRankOptions& opt = {});

/// The translations a spherical linkage cannot move: the least-squares sphere centre c (frame W)
/// and coupler point q (frame M) with R_i q + d_i = c for every key (docs eqn S14); per key
/// |R_i q + d_i - c|.
struct TranslationFit {
  Vec3 centre = Vec3::Zero();         ///< c, frame W
  Vec3 moving_centre = Vec3::Zero();  ///< q, frame M
  std::vector<double> residuals;      ///< per key (lengths)
  double rms = 0, max = 0;
  double spread = 0;  ///< RMS distance of the keys' translations from their mean
};
TranslationFit translationFit(std::span<const Mat3> rotations, std::span<const Vec3> translations);

struct SphericalSynthesisResult {
  std::vector<SphericalDyad> dyads;
  std::vector<SphericalEvaluation> candidates;  ///< recommended first, then by max_residual
  std::size_t excluded = 0;
};

SphericalSynthesisResult synthesizeSpherical(std::span<const Mat3> keys,
                                             const SphericalRankOptions& opt = {});

/// The coupler's rotation over key 1's circuit, from key 1 in the direction that reaches key 2:
/// (crank angle, rotation) pairs, n of them.
std::vector<std::pair<double, Mat3>> sphericalCouplerMotion(const SphericalEvaluation& e,
                                                            std::size_t n);

}  // namespace dqm::synthesis
