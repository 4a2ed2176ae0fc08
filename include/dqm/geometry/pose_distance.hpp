// dqmotion geometry: the biquaternion pose distance (math (3.4)-(3.7), design §3).
//
// A pose (Q unit, d) maps to the pair of unit quaternions G = D Q, H = D* Q with
//   D = (d / sqrt(4R^2 + |d|^2), 2R / sqrt(4R^2 + |d|^2))   (vector, scalar)   (math (3.5))
// and the distance between two poses is sqrt(|G1-G2|^2 + |H1-H2|^2) (math (3.7)), made
// sign-invariant here by taking the smaller value over Q2 and -Q2.
// R is a length in the units of d: with R = 10000 and d in pixels (the seed) the distance is in
// practice a rotation measure (0.3 ~ 24 deg); a body-sized R (~100 px) weighs translation in.
#pragma once

#include "dqm/geometry/dual_quaternion.hpp"

namespace dqm {

inline constexpr double kSeedDistanceRadius = 10000.0;  ///< math §3.2
inline constexpr double kBodyDistanceRadius = 100.0;    ///< design §4.7 default

struct Biquaternion {
  Quaternion G, H;
};

/// (G, H) of a pose; the pose is normalised first (homogeneous input welcome). R > 0.
Biquaternion biquaternion(const DualQuaternion& pose, double R);
/// Sign-invariant pose distance. Throws DegeneratePose for |Q| ~ 0, std::invalid_argument for R <= 0.
double poseDistance(const DualQuaternion& a, const DualQuaternion& b, double R);
/// Same, from precomputed biquaternions.
double poseDistance(const Biquaternion& a, const Biquaternion& b);

}  // namespace dqm
