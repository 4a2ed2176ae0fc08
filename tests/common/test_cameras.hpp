// The distorted 640x480 test camera of the capture tests (camera model, frame C): OpenCV's five
// distortion coefficients all non-zero, a principal point off the centre, non-square pixels.
#pragma once

#include "dqm/capture/camera_model.hpp"

namespace dqm::testing {

inline capture::CameraIntrinsics distortedTestCamera(double fx, double fy) {
  capture::CameraIntrinsics k;
  k.fx = fx;
  k.fy = fy;
  k.cx = 330;
  k.cy = 235;
  k.k1 = -0.1;
  k.k2 = 0.02;
  k.p1 = 0.001;
  k.p2 = -0.0005;
  k.k3 = 0.001;
  k.width = 640;
  k.height = 480;
  return k;
}

}  // namespace dqm::testing
