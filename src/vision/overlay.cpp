#include "dqm/vision/overlay.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <utility>

namespace dqm::vision {

namespace {

// MediaPipe's pose and hand connection lists (solutions/pose_connections.py, hands_connections.py).
constexpr std::pair<int, int> kPose[] = {
    {0, 1},   {1, 2},   {2, 3},   {3, 7},   {0, 4},   {4, 5},   {5, 6},   {6, 8},   {9, 10},  {11, 12}, {11, 13},
    {13, 15}, {15, 17}, {15, 19}, {15, 21}, {17, 19}, {12, 14}, {14, 16}, {16, 18}, {16, 20}, {16, 22}, {18, 20},
    {11, 23}, {12, 24}, {23, 24}, {23, 25}, {24, 26}, {25, 27}, {26, 28}, {27, 29}, {28, 30}, {29, 31}, {30, 32},
    {27, 31}, {28, 32}};
constexpr std::pair<int, int> kHand[] = {{0, 1},   {1, 2},   {2, 3},   {3, 4},   {0, 5},   {5, 6},   {6, 7},
                                         {7, 8},   {5, 9},   {9, 10},  {10, 11}, {11, 12}, {9, 13},  {13, 14},
                                         {14, 15}, {15, 16}, {13, 17}, {17, 18}, {18, 19}, {19, 20}, {0, 17}};

cv::Point px(double x, double y, const cv::Mat& img) {
  return {static_cast<int>(std::lround(x * img.cols)), static_cast<int>(std::lround(y * img.rows))};
}

void drawHand(cv::Mat& img, const capture::HandLandmarks& h, const cv::Scalar& color, int thick) {
  for (auto [a, b] : kHand)
    cv::line(img, px(h[a].x, h[a].y, img), px(h[b].x, h[b].y, img), color, thick, cv::LINE_AA);
  for (const auto& m : h) cv::circle(img, px(m.x, m.y, img), thick + 1, cv::Scalar(255, 255, 255), -1, cv::LINE_AA);
}

}  // namespace

void drawLandmarks(cv::Mat& img, const capture::LandmarkFrame& f) {
  const int thick = std::max(1, std::min(img.cols, img.rows) / 240);
  if (f.pose) {
    const auto& p = *f.pose;
    for (auto [a, b] : kPose)
      if (p[a].visibility >= 0.5 && p[b].visibility >= 0.5)
        cv::line(img, px(p[a].x, p[a].y, img), px(p[b].x, p[b].y, img), cv::Scalar(230, 230, 230), thick + 1,
                 cv::LINE_AA);
    for (const auto& m : p)
      if (m.visibility >= 0.5) cv::circle(img, px(m.x, m.y, img), thick + 2, cv::Scalar(60, 60, 230), -1, cv::LINE_AA);
  }
  if (f.left_hand) drawHand(img, *f.left_hand, cv::Scalar(80, 200, 80), thick);
  if (f.right_hand) drawHand(img, *f.right_hand, cv::Scalar(40, 140, 255), thick);
}

}  // namespace dqm::vision
