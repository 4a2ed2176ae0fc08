// dqmotion vision: MediaPipe's ImageToTensorCalculator (design §5), sampling like its GL converter: a rotated region of
// an image, resampled bilinearly into a w×h RGB float tensor (NHWC, row-major) with values in
// [lo, hi]. With keep_aspect_ratio the region is first widened to the tensor's aspect ratio and
// the letterbox padding is returned.
#pragma once

#include <opencv2/core.hpp>

#include <span>

#include "dqm/vision/roi.hpp"

namespace dqm::vision {

enum class Border { kZero, kReplicate };

/// `bgr` is an 8-bit 3-channel image (OpenCV's BGR order); `out` has w·h·3 floats.
Padding4 imageToTensor(const cv::Mat& bgr, const NormRect& roi, int w, int h, bool keep_aspect_ratio, Border border,
                       float lo, float hi, std::span<float> out);

}  // namespace dqm::vision
