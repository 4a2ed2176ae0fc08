// dqmotion vision: a TFLite model executed by XNNPACK (design §5, docs/tflite.md).
//
// Tensors are float32, NHWC, row-major, as the model's shapes say. Every call into XNNPACK's
// 2022 snapshot API lives in src/vision/xnn_network.cpp and nowhere else.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "dqm/vision/tflite_model.hpp"

namespace dqm::vision {

class Network {
 public:
  /// Builds the XNNPACK runtime for `model`. `outputs` lists which of the model's outputs (indices
  /// into model.outputs) are needed; empty = all. Operators that feed no needed output are not
  /// run. `threads` > 1 gives XNNPACK a thread pool. Throws ModelError for anything unmappable.
  explicit Network(const Model& model, std::vector<int> outputs = {}, int threads = 1);
  ~Network();
  Network(Network&&) noexcept;
  Network& operator=(Network&&) noexcept;

  /// The model's i-th input buffer (write the input here, then run()).
  std::span<float> input(std::size_t i = 0);
  const std::vector<int>& inputShape(std::size_t i = 0) const;
  /// The model's i-th output (index into model.outputs); must be one of the requested outputs.
  std::span<const float> output(std::size_t i) const;
  const std::vector<int>& outputShape(std::size_t i) const;
  std::size_t outputCount() const;

  void run();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dqm::vision
