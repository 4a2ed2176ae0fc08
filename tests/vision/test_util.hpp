// Shared helpers for the vision tests: model paths (the documented lookup rule) and sample media.
#pragma once

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "dqm/vision/models.hpp"

namespace dqm::vision::testing {

inline const std::filesystem::path kSampleData = "/usr/share/doc/opencv-doc/examples/data";

inline std::filesystem::path model(const std::string& name) { return modelFile(modelDirectory(), name); }

/// A fresh, empty folder <build>/<tag>/<name> for one test's files (removed and made again).
inline std::filesystem::path freshDir(const std::string& tag, const std::string& name) {
  const std::filesystem::path d = std::filesystem::path(DQM_BINARY_DIR) / tag / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// `image` resized to w×h, RGB, scaled to [lo, hi], NHWC float.
inline std::vector<float> tensorFromImage(const cv::Mat& bgr, int w, int h, float lo, float hi) {
  cv::Mat rgb, small;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  cv::resize(rgb, small, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  std::vector<float> out(static_cast<std::size_t>(w * h * 3));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        out[(static_cast<std::size_t>(y) * w + x) * 3 + c] =
            lo + (hi - lo) * static_cast<float>(small.at<cv::Vec3b>(y, x)[c]) / 255.0f;
  return out;
}

}  // namespace dqm::vision::testing
