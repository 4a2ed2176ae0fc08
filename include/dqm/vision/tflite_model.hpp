// dqmotion vision: a TFLite model read into plain structs (design §5, docs/tflite.md).
//
// Storage: tensor shapes as in the file (activations NHWC); constant data as float32 (FLOAT16 and
// sparse constants are folded to dense float32 at load: DEQUANTIZE and DENSIFY operators disappear)
// or, for INT32 tensors, as int32 (shapes, paddings, axes, slice bounds).
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace dqm::vision {

/// Every failure to read or map a model: names the file and what is wrong with it.
class ModelError : public std::runtime_error {
 public:
  ModelError(const std::string& file, const std::string& message)
      : std::runtime_error(file + ": " + message), file_(file) {}
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

/// TFLite BuiltinOperator codes used by MediaPipe's models (docs/tflite.md "Enumerations").
enum class OpCode : int {
  kAdd = 0,
  kConcatenation = 2,
  kConv2D = 3,
  kDepthwiseConv2D = 4,
  kDepthToSpace = 5,
  kDequantize = 6,
  kFullyConnected = 9,
  kLogistic = 14,
  kMaxPool2D = 17,
  kMul = 18,
  kReshape = 22,
  kResizeBilinear = 23,
  kPad = 34,
  kMean = 40,
  kStridedSlice = 45,
  kPRelu = 54,
  kDensify = 124,
};
const char* opName(OpCode op);

/// TFLite TensorType values.
enum class TensorType : int { kFloat32 = 0, kFloat16 = 1, kInt32 = 2, kUint8 = 3, kInt64 = 4, kInt8 = 9 };

enum class Padding : int { kSame = 0, kValid = 1 };
enum class Activation : int { kNone = 0, kRelu = 1, kReluN1To1 = 2, kRelu6 = 3, kTanh = 4 };

struct TensorInfo {
  std::string name;
  std::vector<int> shape;
  TensorType type = TensorType::kFloat32;
  bool constant = false;         ///< has data (after folding)
  std::vector<float> values;     ///< constant float data (float32 / folded float16 / densified)
  std::vector<std::int32_t> ints;  ///< constant INT32 data
  std::size_t elements() const;
};

/// One operator with the options of its kind (unused fields keep their defaults).
struct OpInfo {
  OpCode code = OpCode::kAdd;
  std::vector<int> inputs;   ///< tensor indices, -1 = optional input absent
  std::vector<int> outputs;
  Padding padding = Padding::kSame;
  int stride_w = 1, stride_h = 1;
  int dilation_w = 1, dilation_h = 1;
  int depth_multiplier = 1;
  int filter_w = 1, filter_h = 1;
  Activation activation = Activation::kNone;
  int axis = 0;          ///< CONCATENATION
  int block_size = 1;    ///< DEPTH_TO_SPACE
  bool align_corners = false, half_pixel_centers = false;  ///< RESIZE_BILINEAR
  bool keep_dims = false;  ///< MEAN
  bool keep_num_dims = false;  ///< FULLY_CONNECTED
  int begin_mask = 0, end_mask = 0, ellipsis_mask = 0, new_axis_mask = 0, shrink_axis_mask = 0;
  std::vector<int> new_shape;  ///< RESHAPE options
};

struct Model {
  std::string file;  ///< where it was read from (for messages)
  std::vector<TensorInfo> tensors;
  std::vector<OpInfo> ops;  ///< in execution order, DEQUANTIZE/DENSIFY of constants removed
  std::vector<int> inputs, outputs;
  /// Tensor `i`; ModelError (never std::out_of_range) for an absent (-1) or out-of-range index.
  const TensorInfo& tensor(int i) const {
    if (i < 0 || static_cast<std::size_t>(i) >= tensors.size())
      throw ModelError(file, i == -1 ? "an operator's required input is absent (tensor index -1)"
                                     : "tensor index " + std::to_string(i) + " is out of range");
    return tensors[static_cast<std::size_t>(i)];
  }
};

/// Parses a TFLite flatbuffer; `file` is used in messages only. Throws ModelError when the buffer
/// fails flatbuffers verification, is not TFL3, uses anything outside the inventory above, or
/// holds a constant with NaN or inf values once folded ("tensor 'NAME' has non-finite values").
Model parseTfliteModel(std::span<const std::uint8_t> bytes, const std::string& file);

/// Reads and parses a .tflite file (ModelError when unreadable).
Model loadTfliteModel(const std::filesystem::path& path);

/// IEEE 754 binary16 -> float (all cases: subnormals, inf, NaN).
float halfToFloat(std::uint16_t h);

}  // namespace dqm::vision
