// Synthetic metric hands and bodies for the PnP tests and bench/driver_camera_frame.cpp
// (capture/camera_frame.hpp). Object frames have W's axes (x right, y up, z toward the viewer).
#pragma once

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "dqm/capture/camera_frame.hpp"

namespace dqm::test {

/// A right hand, palm toward +z, fingers up (+y), index on +x (so design §3's frame is I), wrist at
/// the origin, metres, 0.19 m from the wrist to the middle fingertip; fingers slightly curled.
/// `curl` (0..1) bends the fingers toward the palm (out of the palm plane, -z).
inline std::array<Vec3, capture::hand::kCount> syntheticHand(double curl = 0.2) {
  // x (across the palm), y (along the hand), z (out of the palm) of the straight hand.
  const std::array<Vec3, capture::hand::kCount> flat{{
      {0.000, 0.000, 0.000},  // wrist
      {0.025, 0.025, 0.005},   {0.045, 0.045, 0.012},
      {0.060, 0.065, 0.018},   {0.070, 0.085, 0.022},  // thumb
      {0.025, 0.090, 0.000},   {0.028, 0.130, 0.000},
      {0.030, 0.155, 0.000},   {0.031, 0.175, 0.000},  // index
      {0.000, 0.095, 0.000},   {0.000, 0.140, 0.000},
      {0.000, 0.168, 0.000},   {0.000, 0.190, 0.000},  // middle
      {-0.022, 0.088, -0.002}, {-0.024, 0.128, 0.0},
      {-0.025, 0.152, 0.0},    {-0.026, 0.172, 0.0},  // ring
      {-0.042, 0.078, -0.005}, {-0.047, 0.105, 0.0},
      {-0.050, 0.122, 0.0},    {-0.052, 0.138, 0.0},  // pinky
  }};
  std::array<Vec3, capture::hand::kCount> p = flat;
  // Curl: each finger joint beyond the MCP drops by curl * (distance from the MCP)^1.5 toward -z
  // and shortens a little, a plausible half-closed hand.
  for (int f = 0; f < 4; ++f) {
    const auto mcp = static_cast<std::size_t>(5 + 4 * f);
    for (std::size_t j = mcp + 1; j < mcp + 4; ++j) {
      const double s = flat[j].y() - flat[mcp].y();
      p[j].z() -= curl * 3.0 * std::pow(s, 1.5);
      p[j].y() -= curl * 0.3 * s;
    }
  }
  return p;
}

/// A standing body facing +z, hip-centred (MediaPipe's pose world origin), metres, 1.6 m tall.
inline std::array<Vec3, capture::pose::kCount> syntheticBody() {
  return {{
      {0.000, 0.620, 0.080},                                                      // nose
      {0.015, 0.650, 0.070},   {0.030, 0.650, 0.065},    {0.045, 0.650, 0.060},   // left eye
      {-0.015, 0.650, 0.070},  {-0.030, 0.650, 0.065},   {-0.045, 0.650, 0.060},  // right eye
      {0.075, 0.630, 0.000},   {-0.075, 0.630, 0.000},                            // ears
      {0.025, 0.590, 0.070},   {-0.025, 0.590, 0.070},                            // mouth
      {0.180, 0.500, 0.000},   {-0.180, 0.500, 0.000},                            // shoulders
      {0.220, 0.220, 0.020},   {-0.220, 0.220, 0.020},                            // elbows
      {0.240, -0.020, 0.080},  {-0.240, -0.020, 0.080},                           // wrists
      {0.250, -0.100, 0.090},  {-0.250, -0.100, 0.090},                           // pinkies
      {0.240, -0.110, 0.110},  {-0.240, -0.110, 0.110},                           // index
      {0.230, -0.070, 0.110},  {-0.230, -0.070, 0.110},                           // thumbs
      {0.100, 0.000, 0.000},   {-0.100, 0.000, 0.000},                            // hips
      {0.110, -0.450, 0.030},  {-0.110, -0.450, 0.030},                           // knees
      {0.110, -0.880, -0.020}, {-0.110, -0.880, -0.020},                          // ankles
      {0.110, -0.930, -0.060}, {-0.110, -0.930, -0.060},                          // heels
      {0.120, -0.950, 0.120},  {-0.120, -0.950, 0.120},                           // foot index
  }};
}

template <std::size_t N>
Vec3 centroidOf(const std::array<Vec3, N>& p) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& q : p) c += q;
  return c / static_cast<double>(N);
}

/// The same points with their centroid at the origin (MediaPipe's hand world landmarks are
/// centred on the hand).
template <std::size_t N>
std::array<Vec3, N> centred(std::array<Vec3, N> p) {
  const Vec3 c = centroidOf(p);
  for (Vec3& q : p) q -= c;
  return p;
}

/// A uniformly random rotation (Shoemake, "Uniform random rotations", Graphics Gems III, 1992).
inline Mat3 randomRotation(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  const double u1 = u(rng), u2 = u(rng), u3 = u(rng);
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  const double t1 = 2 * M_PI * u2, t2 = 2 * M_PI * u3;
  return Eigen::Quaterniond(b * std::cos(t2), a * std::sin(t1), a * std::cos(t1), b * std::sin(t2))
      .toRotationMatrix();
}

/// A rotation by at most max_angle (rad) about a random axis.
inline Mat3 randomTilt(std::mt19937_64& rng, double max_angle) {
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(0, 1);
  const Vec3 ax = Vec3(g(rng), g(rng), g(rng)).normalized();
  return Eigen::AngleAxisd(max_angle * u(rng), ax).toRotationMatrix();
}

/// Object -> C with the object's origin at `distance` metres, seen at a random pixel in the
/// central half of the image, rotated by R.
inline RigidTransform placeInFront(const capture::CameraIntrinsics& k, const Mat3& R,
                                   double distance, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> ux(0.25 * k.width, 0.75 * k.width);
  std::uniform_real_distribution<double> uy(0.25 * k.height, 0.75 * k.height);
  const Vec3 dir = capture::unprojectRay(k, Eigen::Vector2d(ux(rng), uy(rng))).normalized();
  return {R, capture::toFrameC(Vec3(distance * dir))};
}

/// The pixels of object points seen through T (object -> C), plus Gaussian noise sigma px.
template <std::size_t N>
std::array<capture::Vec2, N> imageOf(const capture::CameraIntrinsics& k, const RigidTransform& T,
                                     const std::array<Vec3, N>& p, double sigma,
                                     std::mt19937_64& rng) {
  std::normal_distribution<double> g(0, 1);
  std::array<capture::Vec2, N> out;
  for (std::size_t i = 0; i < N; ++i) {
    out[i] = capture::project(k, capture::fromFrameC(T.apply(p[i])));
    if (sigma > 0) out[i] += sigma * capture::Vec2(g(rng), g(rng));
  }
  return out;
}

/// Angle of R_a^T R_b (rad).
inline double rotationAngle(const Mat3& a, const Mat3& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

/// First-order depth noise of PnP for points p (object frame) seen through T with image noise
/// sigma px and focal length f px: the depth Z follows the image scale s = f S / Z, and the
/// least-squares scale from n points at image radii r_i (px) has sigma_s / s = sigma /
/// sqrt(sum r_i^2), so sigma_Z = Z^2 sigma / (f sqrt(sum rho_i^2)), rho_i the points' distances
/// (m) from their centroid across the line of sight.
template <std::size_t N>
double predictedDepthSigma(const RigidTransform& T, const std::array<Vec3, N>& p, double sigma,
                           double f) {
  std::array<Vec3, N> c;
  for (std::size_t i = 0; i < N; ++i) c[i] = T.apply(p[i]);
  const Vec3 m = centroidOf(c);
  const Vec3 ray = m.normalized();
  double s2 = 0;
  for (const Vec3& q : c) {
    const Vec3 d = q - m;
    s2 += (d - d.dot(ray) * ray).squaredNorm();
  }
  const double Z = m.norm();
  return Z * Z * sigma / (f * std::sqrt(s2));
}

/// A tracker frame of the synthetic right hand placed by T (object -> C): image landmarks
/// normalised (with Gaussian pixel noise sigma) and, with `world`, world landmarks in MediaPipe's
/// axes (x right, y down, z away: (x, -y, -z) of the object's W axes), centred as MediaPipe's.
inline capture::LandmarkFrame metricHandFrame(const capture::CameraIntrinsics& k, const RigidTransform& T,
                                              double t, std::int64_t n, double sigma, std::mt19937_64& rng,
                                              bool world = true) {
  const auto obj = centred(syntheticHand());
  const auto img = imageOf(k, T, obj, sigma, rng);
  capture::LandmarkFrame f;
  f.t = t;
  f.frame = n;
  f.width = k.width;
  f.height = k.height;
  capture::HandLandmarks h{};
  capture::WorldLandmarks21 w{};
  for (std::size_t i = 0; i < obj.size(); ++i) {
    h[i] = {img[i].x() / k.width, img[i].y() / k.height, 0};
    w[i] = {obj[i].x(), -obj[i].y(), -obj[i].z()};
  }
  f.right_hand = h;
  if (world) f.right_hand_world = w;
  return f;
}

}  // namespace dqm::test
