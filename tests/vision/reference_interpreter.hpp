// A deliberately plain TFLite interpreter for tests: straightforward loops, double accumulation,
// written from the operator definitions (docs/tflite.md, TensorFlow Lite's reference
// kernels' semantics), independent of XNNPACK. Slow; for checking the fast path only.
// Tensors NHWC float32, row-major.
#pragma once

#include <vector>

#include "dqm/vision/tflite_model.hpp"

namespace dqm::vision::testing {

/// Runs every operator in order; returns the model's outputs (model.outputs order).
std::vector<std::vector<float>> referenceRun(const Model& model, const std::vector<float>& input);

}  // namespace dqm::vision::testing
