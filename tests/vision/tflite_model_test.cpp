// The TFLite reader: fp16 conversion, folding of DEQUANTIZE/DENSIFY, the models' inventory
// (docs/tflite.md), bad files, and the model lookup rule.
#include "dqm/vision/tflite_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <utility>

#include "test_util.hpp"

namespace dqm::vision {
namespace {

using testing::model;

std::vector<std::uint8_t> bytesOf(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string errorOf(const std::vector<std::uint8_t>& bytes) {
  try {
    (void)parseTfliteModel(bytes, "bad.tflite");
  } catch (const ModelError& e) {
    return e.what();
  }
  return {};
}

TEST(VisionHalfToFloat, KnownValues) {
  EXPECT_EQ(halfToFloat(0x3c00), 1.0f);
  EXPECT_EQ(halfToFloat(0xc000), -2.0f);
  EXPECT_EQ(halfToFloat(0x7bff), 65504.0f);            // largest normal
  EXPECT_EQ(halfToFloat(0x0400), std::ldexp(1.0f, -14));  // smallest normal
  EXPECT_EQ(halfToFloat(0x0001), std::ldexp(1.0f, -24));  // smallest subnormal
  EXPECT_EQ(halfToFloat(0x3555), (1.0f + 0x155 / 1024.0f) / 4.0f);  // exponent 13 - 15, fraction 0x155
  EXPECT_TRUE(std::isinf(halfToFloat(0x7c00)));
  EXPECT_TRUE(std::isnan(halfToFloat(0x7e00)));
  EXPECT_TRUE(std::signbit(halfToFloat(0x8000)));
  EXPECT_EQ(halfToFloat(0x8000), 0.0f);
}

TEST(VisionHalfToFloat, RoundTripsEveryFiniteHalfThroughFloat) {
  // Every finite binary16 value is exactly representable in binary32: check monotonicity and
  // the spacing 2^(e-10) between neighbours, an independent description of the format.
  float prev = halfToFloat(0x0000);
  for (std::uint32_t h = 1; h < 0x7c00; ++h) {
    const float f = halfToFloat(static_cast<std::uint16_t>(h));
    const int e = std::max(static_cast<int>((h - 1) >> 10), 1) - 15;  // binade of the lower neighbour
    ASSERT_EQ(f - prev, std::ldexp(1.0f, e - 10)) << std::hex << h;
    prev = f;
  }
}

TEST(VisionTfliteModel, InventoryOfTheHolisticModels) {
  struct Expect {
    const char* file;
    std::vector<int> input;
    std::size_t outputs;
    std::set<OpCode> ops;
  };
  using O = OpCode;
  const std::vector<Expect> all = {
      {"pose_detection.tflite", {1, 224, 224, 3}, 2,
       {O::kConv2D, O::kDepthwiseConv2D, O::kAdd, O::kPad, O::kReshape, O::kDepthToSpace, O::kResizeBilinear,
        O::kConcatenation}},
      {"pose_landmark_full.tflite", {1, 256, 256, 3}, 5,
       {O::kConv2D, O::kDepthwiseConv2D, O::kAdd, O::kPad, O::kResizeBilinear, O::kReshape, O::kMaxPool2D,
        O::kLogistic}},
      {"hand_landmark_full.tflite", {1, 224, 224, 3}, 4,
       {O::kConv2D, O::kDepthwiseConv2D, O::kAdd, O::kFullyConnected, O::kLogistic, O::kMean}},
      {"hand_recrop.tflite", {1, 256, 256, 3}, 1,
       {O::kConv2D, O::kDepthwiseConv2D, O::kPRelu, O::kMaxPool2D, O::kAdd, O::kPad, O::kStridedSlice}},
      {"palm_detection_full.tflite", {1, 192, 192, 3}, 2,
       {O::kConv2D, O::kDepthwiseConv2D, O::kPRelu, O::kAdd, O::kMaxPool2D, O::kReshape, O::kPad,
        O::kResizeBilinear, O::kConcatenation}},
  };
  for (const auto& e : all) {
    const Model m = loadTfliteModel(model(e.file));
    ASSERT_EQ(m.inputs.size(), 1u) << e.file;
    EXPECT_EQ(m.tensor(m.inputs[0]).shape, e.input) << e.file;
    EXPECT_EQ(m.outputs.size(), e.outputs) << e.file;
    std::set<OpCode> ops;
    for (const auto& op : m.ops) ops.insert(op.code);
    EXPECT_EQ(ops, e.ops) << e.file;  // DEQUANTIZE and DENSIFY folded away
    for (const auto& op : m.ops)
      if (op.code == O::kConv2D || op.code == O::kDepthwiseConv2D || op.code == O::kFullyConnected) {
        const TensorInfo& w = m.tensor(op.inputs[1]);
        ASSERT_TRUE(w.constant) << e.file << " " << w.name;
        ASSERT_EQ(w.values.size(), w.elements()) << e.file << " " << w.name;
        for (float v : w.values) ASSERT_TRUE(std::isfinite(v)) << e.file << " " << w.name;
      }
  }
}

TEST(VisionTfliteModel, SparseWeightsAreDensifiedWithTheirZeros) {
  // pose_detection keeps 38 of its weights sparse (CSR, last dimension) behind DENSIFY: after
  // folding those tensors are dense and contain the zeros the sparse format omitted.
  const auto bytes = bytesOf(model("pose_detection.tflite"));
  const Model m = parseTfliteModel(bytes, "pose_detection.tflite");
  std::size_t withZeros = 0;
  for (const auto& op : m.ops)
    if (op.code == OpCode::kConv2D) {
      const auto& w = m.tensor(op.inputs[1]).values;
      const auto zeros = static_cast<std::size_t>(std::count(w.begin(), w.end(), 0.0f));
      if (zeros * 4 > w.size()) ++withZeros;  // sparse weights: mostly zeros
    }
  EXPECT_GE(withZeros, 20u);
}

TEST(VisionTfliteModel, TruncatedFileIsAClearError) {
  auto bytes = bytesOf(model("hand_recrop.tflite"));
  for (std::size_t keep : {bytes.size() / 2, bytes.size() - 100, std::size_t{64}, std::size_t{9}}) {
    std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<long>(keep));
    const std::string msg = errorOf(cut);
    EXPECT_NE(msg.find("bad.tflite"), std::string::npos) << keep << ": " << msg;
    EXPECT_FALSE(msg.empty()) << keep;
  }
}

TEST(VisionTfliteModel, ForeignFilesAreRejected) {
  const auto jpeg = bytesOf(testing::kSampleData / "messi5.jpg");
  EXPECT_NE(errorOf(jpeg).find("not a TFLite model"), std::string::npos);
  EXPECT_NE(errorOf({}).find("too short"), std::string::npos);
  auto bytes = bytesOf(model("hand_recrop.tflite"));
  bytes[4] = 'X';  // identifier TFL3 -> XFL3
  EXPECT_NE(errorOf(bytes).find("TFL3"), std::string::npos);
}

TEST(VisionTfliteModel, CorruptOffsetsAreCaughtByTheVerifier) {
  // Overwrite the root table's vtable offset with garbage: verification must fail, not crash.
  auto bytes = bytesOf(model("hand_recrop.tflite"));
  const auto root = bytes[0] | bytes[1] << 8 | bytes[2] << 16 | bytes[3] << 24;
  for (int k = 0; k < 4; ++k) bytes[static_cast<std::size_t>(root + k)] = 0x7f;
  EXPECT_FALSE(errorOf(bytes).empty());
}

TEST(VisionTfliteModel, MissingFileNamesIt) {
  try {
    (void)loadTfliteModel("/nonexistent/x.tflite");
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.tflite"), std::string::npos);
  }
}

// Where `pattern` first occurs in `bytes` (npos when it does not), and whether it occurs once.
std::pair<std::size_t, bool> findBytes(const std::vector<std::uint8_t>& bytes, const std::vector<std::uint8_t>& pattern) {
  const auto it = std::search(bytes.begin(), bytes.end(), pattern.begin(), pattern.end());
  if (it == bytes.end()) return {std::string::npos, false};
  const auto again = std::search(it + 1, bytes.end(), pattern.begin(), pattern.end());
  return {static_cast<std::size_t>(it - bytes.begin()), again == bytes.end()};
}

// The first `n` elements of a dense float constant as the file stores them: float32 as is;
// float16 through the inverse of halfToFloat, which is exact and one-to-one on finite halves.
std::vector<std::uint8_t> storedBytes(const TensorInfo& t, std::size_t n) {
  std::vector<std::uint8_t> out;
  if (t.type == TensorType::kFloat32) {
    out.resize(4 * n);
    std::memcpy(out.data(), t.values.data(), out.size());
    return out;
  }
  static const std::map<std::uint32_t, std::uint16_t> inverse = [] {
    std::map<std::uint32_t, std::uint16_t> m;
    for (std::uint32_t h = 0; h < 0x10000; ++h) {
      const float f = halfToFloat(static_cast<std::uint16_t>(h));
      if (std::isfinite(f)) m[std::bit_cast<std::uint32_t>(f)] = static_cast<std::uint16_t>(h);
    }
    return m;
  }();
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint16_t h = inverse.at(std::bit_cast<std::uint32_t>(t.values[k]));
    out.push_back(static_cast<std::uint8_t>(h & 0xff));  // flatbuffers data: little endian
    out.push_back(static_cast<std::uint8_t>(h >> 8));
  }
  return out;
}

TEST(VisionTfliteModel, NonFiniteWeightsAreAClearErrorNamingTheTensor) {
  // A real model with one float of one constant buffer patched to NaN or inf, in memory: for a
  // float32 constant and for a float16 one (folded through DEQUANTIZE), the load must fail and
  // name the tensor (or the DEQUANTIZE output holding the same values).
  int patchedFp32 = 0, patchedFp16 = 0;
  for (const char* file : {"hand_recrop.tflite", "palm_detection_full.tflite", "pose_landmark_full.tflite",
                           "hand_landmark_full.tflite", "pose_detection.tflite"}) {
    if (patchedFp32 > 0 && patchedFp16 > 0) break;  // both kinds seen: enough (keeps the test fast)
    const auto bytes = bytesOf(model(file));
    const Model m = parseTfliteModel(bytes, file);
    for (const TensorType type : {TensorType::kFloat32, TensorType::kFloat16}) {
      if ((type == TensorType::kFloat32 ? patchedFp32 : patchedFp16) > 0) continue;
      for (const auto& t : m.tensors) {
        if (!t.constant || t.type != type || t.values.size() != t.elements() || t.values.size() < 32) continue;
        const std::vector<std::uint8_t> pattern = storedBytes(t, 16);
        const auto [at, unique] = findBytes(bytes, pattern);
        if (at == std::string::npos || !unique) continue;  // not locatable without the schema
        std::set<std::string> names;  // the tensor and any folded copy of it
        for (const auto& u : m.tensors)
          if (u.values == t.values) names.insert(u.name);
        const std::size_t width = type == TensorType::kFloat32 ? 4 : 2;
        for (const bool nan : {true, false}) {
          auto bad = bytes;
          const std::size_t k = at + 5 * width;  // element 5
          if (type == TensorType::kFloat32) {
            const std::uint32_t v = nan ? 0x7fc00000u : 0xff800000u;  // quiet NaN, -inf
            std::memcpy(&bad[k], &v, 4);
          } else {
            const std::uint16_t v = nan ? 0x7e00 : 0x7c00;  // half NaN, +inf
            std::memcpy(&bad[k], &v, 2);
          }
          const std::string msg = errorOf(bad);
          ASSERT_NE(msg.find("has non-finite values"), std::string::npos) << file << " " << t.name << ": " << msg;
          EXPECT_NE(msg.find("element 5 is " + std::string(nan ? "NaN" : "inf")), std::string::npos) << msg;
          EXPECT_NE(msg.find("bad.tflite"), std::string::npos) << msg;
          bool named = false;
          for (const auto& n : names) named = named || msg.find("tensor '" + n + "'") != std::string::npos;
          EXPECT_TRUE(named) << msg;
        }
        (type == TensorType::kFloat32 ? patchedFp32 : patchedFp16)++;
        break;  // one tensor of this type
      }
    }
  }
  EXPECT_GE(patchedFp32, 1);
  EXPECT_GE(patchedFp16, 1);
  std::printf("non-finite weights: patched %d float32 and %d float16 constants, each refused\n", patchedFp32,
              patchedFp16);
}

TEST(VisionTfliteModel, FiniteCheckCostAtLoad) {
  // Not a timed assertion: prints what the NaN/inf scan adds to a load of the full pose model
  // (measured once on the heavy one, 27.5 M constants: load 413 ms, scan 6.7 ms).
  const auto path = model("pose_landmark_full.tflite");
  const auto bytes = bytesOf(path);
  const auto t0 = std::chrono::steady_clock::now();
  const Model m = parseTfliteModel(bytes, path.string());
  const auto t1 = std::chrono::steady_clock::now();
  std::size_t n = 0, finite = 0;
  for (const auto& t : m.tensors) {
    n += t.values.size();
    for (float v : t.values) finite += std::isfinite(v) ? 1 : 0;
  }
  const auto t2 = std::chrono::steady_clock::now();
  EXPECT_EQ(finite, n);
  std::printf("%s: load %.2f ms (incl. the finite check); a scan of its %zu constant floats %.2f ms\n",
              path.filename().c_str(), std::chrono::duration<double, std::milli>(t1 - t0).count(), n,
              std::chrono::duration<double, std::milli>(t2 - t1).count());
}

TEST(VisionModelLookup, OptionThenEnvironmentThenHome) {
  const char* old = std::getenv("DQM_MODEL_DIR");
  const std::string saved = old ? old : "";
  ::setenv("DQM_MODEL_DIR", "/env/models", 1);
  EXPECT_EQ(modelDirectory("/opt/m"), "/opt/m");
  EXPECT_EQ(modelDirectory(), "/env/models");
  ::unsetenv("DQM_MODEL_DIR");
  EXPECT_EQ(modelDirectory(), std::filesystem::path(std::getenv("HOME")) / ".cache/dqmotion/models");
  if (old) ::setenv("DQM_MODEL_DIR", saved.c_str(), 1);
}

TEST(VisionModelLookup, MissingModelSaysWhatToRun) {
  try {
    (void)modelFile("/nonexistent", "pose_detection.tflite");
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("scripts/fetch-models"), std::string::npos);
  }
  EXPECT_EQ(poseLandmarkModelName(1), "pose_landmark_full.tflite");
  EXPECT_THROW((void)poseLandmarkModelName(3), std::invalid_argument);
}

}  // namespace
}  // namespace dqm::vision
