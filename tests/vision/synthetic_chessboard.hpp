// Synthetic chessboard pictures taken by a camera of KNOWN intrinsics, for the calibration tests
// (tests/vision/calibration_test.cpp, tests/apps/calibrate_test.cpp; issue 12 item 1).
//
// Rendered by inverse mapping: every pixel is split into S x S sub-pixels; the centre of each is
// undistorted to its normalised ray (cv::undistortPoints with the true distortion, iterated to
// 1e-12; computed once per renderer), the ray is intersected with the board's plane (the
// homography [r1 r2 t] of the pose, inverted: Zhang 2000, eqn 2) and the sub-pixel takes the
// color of the square it hits. The pixel is the mean of its sub-pixels, so edges are
// anti-aliased and, with distortion, curved exactly as the lens curves them.
//
// The board: cols x rows INNER corners (OpenCV's patternSize), so (cols+1) x (rows+1) squares of
// side `square`, corner (c, r) at (c*square, r*square, 0), a white margin of one square around the
// squares, on a grey background.
#pragma once

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <random>
#include <vector>

namespace dqm::testing {

struct TrueCamera {
  double fx = 800, fy = 800, cx = 330, cy = 235;
  double k1 = -0.1, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
  int width = 640, height = 480;
  cv::Matx33d K() const { return {fx, 0, cx, 0, fy, cy, 0, 0, 1}; }
  std::vector<double> dist() const { return {k1, k2, p1, p2, k3}; }
};

struct BoardPose {
  cv::Vec3d rvec, tvec;
};

class ChessboardRenderer {
 public:
  explicit ChessboardRenderer(const TrueCamera& cam, int supersample = 4)
      : cam_(cam), s_(supersample) {
    std::vector<cv::Point2f> px;
    px.reserve(static_cast<std::size_t>(cam.width) * cam.height * s_ * s_);
    for (int v = 0; v < cam.height; ++v)
      for (int u = 0; u < cam.width; ++u)
        for (int j = 0; j < s_; ++j)
          for (int i = 0; i < s_; ++i)  // sub-pixel centres; pixel centres at integers (OpenCV)
            px.emplace_back(static_cast<float>(u - 0.5 + (i + 0.5) / s_),
                            static_cast<float>(v - 0.5 + (j + 0.5) / s_));
    cv::undistortPoints(
        px, rays_, cam.K(), cam.dist(), cv::noArray(), cv::noArray(),
        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
  }

  /// The BGR picture of the board at `pose`.
  cv::Mat render(int cols, int rows, double square, const BoardPose& pose) const {
    cv::Matx33d R;
    cv::Rodrigues(pose.rvec, R);
    // homography board (x, y, 1) -> camera ray: [r1 r2 t] (Zhang 2000)
    const cv::Matx33d H(R(0, 0), R(0, 1), pose.tvec[0], R(1, 0), R(1, 1), pose.tvec[1], R(2, 0),
                        R(2, 1), pose.tvec[2]);
    const cv::Matx33d Hi = H.inv();
    cv::Mat gray(cam_.height, cam_.width, CV_8UC1);
    const double x0 = -2 * square, x1 = (cols + 1) * square;  // board with its white margin
    const double y0 = -2 * square, y1 = (rows + 1) * square;
    std::size_t n = 0;
    for (int v = 0; v < cam_.height; ++v)
      for (int u = 0; u < cam_.width; ++u) {
        double sum = 0;
        for (int k = 0; k < s_ * s_; ++k, ++n) {
          const cv::Point2f& r = rays_[n];
          const cv::Vec3d b = Hi * cv::Vec3d(r.x, r.y, 1.0);
          double value = kBackground;
          if (b[2] > 0) {  // the plane is in front of the camera along this ray
            const double bx = b[0] / b[2], by = b[1] / b[2];
            if (bx >= x0 && bx < x1 && by >= y0 && by < y1) {
              const int ix = static_cast<int>(std::floor(bx / square)) + 1;  // 0..cols: the squares
              const int iy = static_cast<int>(std::floor(by / square)) + 1;
              const bool inSquares = ix >= 0 && ix <= cols && iy >= 0 && iy <= rows;
              value = inSquares && (ix + iy) % 2 == 0 ? kBlack : kWhite;
            }
          }
          sum += value;
        }
        gray.at<unsigned char>(v, u) = cv::saturate_cast<unsigned char>(sum / (s_ * s_));
      }
    cv::Mat bgr;
    cv::cvtColor(gray, bgr, cv::COLOR_GRAY2BGR);
    return bgr;
  }

  /// The true pixel positions of the inner corners at `pose` (cv::projectPoints, with distortion).
  std::vector<cv::Point2f> corners(int cols, int rows, double square, const BoardPose& pose) const {
    std::vector<cv::Point3f> grid;
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c)
        grid.emplace_back(static_cast<float>(c * square), static_cast<float>(r * square), 0.f);
    std::vector<cv::Point2f> out;
    cv::projectPoints(grid, pose.rvec, pose.tvec, cam_.K(), cam_.dist(), out);
    return out;
  }

  /// `n` board poses (seeded, repeatable): 400..650 units away, tilted 15..45 deg about a random
  /// axis in the board's plane and turned up to 25 deg in it, each with the whole board and its
  /// margin at least 8 px inside the picture.
  std::vector<BoardPose> poses(int n, int cols, int rows, double square, unsigned seed = 1) const {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<BoardPose> out;
    const double pi = 3.14159265358979323846;
    while (static_cast<int>(out.size()) < n) {
      const double axisAngle = u(rng) * 2 * pi, tilt = (15 + 30 * u(rng)) * pi / 180;
      const double spin = (u(rng) - 0.5) * 50 * pi / 180;
      cv::Matx33d Rt, Rs;
      cv::Rodrigues(cv::Vec3d(std::cos(axisAngle), std::sin(axisAngle), 0) * tilt, Rt);
      cv::Rodrigues(cv::Vec3d(0, 0, spin), Rs);
      const cv::Matx33d R = Rs * Rt;
      const double z = 400 + 250 * u(rng);
      const cv::Vec3d centreCam(z * (u(rng) - 0.5) * 0.4, z * (u(rng) - 0.5) * 0.3, z);
      const cv::Vec3d centreBoard((cols - 1) * square / 2, (rows - 1) * square / 2, 0);
      BoardPose p;
      cv::Rodrigues(R, p.rvec);
      p.tvec = centreCam - R * centreBoard;
      if (inView(cols, rows, square, p)) out.push_back(p);
    }
    return out;
  }

  static constexpr double kBlack = 30, kWhite = 225, kBackground = 110;

 private:
  bool inView(int cols, int rows, double square, const BoardPose& p) const {
    // the outline of the board with its margin, sampled along each edge (distortion bends it)
    std::vector<cv::Point3f> outline;
    const double x0 = -2 * square, x1 = (cols + 1) * square, y0 = -2 * square,
                 y1 = (rows + 1) * square;
    for (int i = 0; i <= 20; ++i) {
      const double a = i / 20.0;
      outline.emplace_back(static_cast<float>(x0 + a * (x1 - x0)), static_cast<float>(y0), 0.f);
      outline.emplace_back(static_cast<float>(x0 + a * (x1 - x0)), static_cast<float>(y1), 0.f);
      outline.emplace_back(static_cast<float>(x0), static_cast<float>(y0 + a * (y1 - y0)), 0.f);
      outline.emplace_back(static_cast<float>(x1), static_cast<float>(y0 + a * (y1 - y0)), 0.f);
    }
    std::vector<cv::Point2f> px;
    cv::projectPoints(outline, p.rvec, p.tvec, cam_.K(), cam_.dist(), px);
    for (const auto& q : px)
      if (q.x < 8 || q.y < 8 || q.x > static_cast<float>(cam_.width - 9) ||
          q.y > static_cast<float>(cam_.height - 9))
        return false;
    return true;
  }

  TrueCamera cam_;
  int s_;
  std::vector<cv::Point2f> rays_;
};

}  // namespace dqm::testing
