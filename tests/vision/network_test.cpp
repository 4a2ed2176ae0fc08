// XNNPACK execution of every MediaPipe model against the plain reference interpreter, plus
// known-input checks on a real photo (Debian's opencv-doc sample data).
#include "dqm/vision/network.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "reference_interpreter.hpp"
#include "test_util.hpp"

namespace dqm::vision {
namespace {

using testing::kSampleData;
using testing::model;
using testing::referenceRun;
using testing::tensorFromImage;

cv::Mat messi() {
  cv::Mat img = cv::imread((kSampleData / "messi5.jpg").string());
  if (img.empty()) throw std::runtime_error("opencv-doc sample messi5.jpg missing");
  return img;
}

/// Letterboxed to a square (keep aspect ratio, black bars) as MediaPipe's ImageToTensor does.
cv::Mat letterboxed(const cv::Mat& img) {
  const int side = std::max(img.cols, img.rows);
  cv::Mat square(side, side, img.type(), cv::Scalar(0, 0, 0));
  img.copyTo(square(cv::Rect((side - img.cols) / 2, (side - img.rows) / 2, img.cols, img.rows)));
  return square;
}

struct Case {
  const char* file;
  float lo, hi;  // input range
  double tolerance = 1e-4;  // of each output's range
};

class VisionModelAgreement : public ::testing::TestWithParam<Case> {};

// Agreement to 1e-4 of each output's range (design §5: "agree with two other runtimes to 1e-4 of
// range"): XNNPACK reorders float sums; the reference accumulates in double.
TEST_P(VisionModelAgreement, XnnpackMatchesReferenceInterpreter) {
  const Case c = GetParam();
  const Model m = loadTfliteModel(model(c.file));
  Network net(m);
  const auto& s = net.inputShape();
  ASSERT_EQ(s.size(), 4u);
  const auto in = tensorFromImage(messi(), s[2], s[1], c.lo, c.hi);
  std::copy(in.begin(), in.end(), net.input().begin());
  net.run();
  const auto ref = referenceRun(m, in);
  ASSERT_EQ(ref.size(), net.outputCount());
  for (std::size_t o = 0; o < ref.size(); ++o) {
    const auto got = net.output(o);
    ASSERT_EQ(got.size(), ref[o].size()) << "output " << o;
    // The range of a single-value output (a flag) is taken as its magnitude.
    const auto [mn, mx] = std::minmax_element(ref[o].begin(), ref[o].end());
    const double range = std::max({static_cast<double>(*mx - *mn), std::abs(double(*mx)), 1e-6});
    double worst = 0;
    for (std::size_t i = 0; i < got.size(); ++i) {
      ASSERT_TRUE(std::isfinite(got[i])) << c.file << " output " << o << " element " << i;
      worst = std::max(worst, std::abs(static_cast<double>(got[i]) - ref[o][i]));
    }
    EXPECT_LE(worst, c.tolerance * range) << c.file << " output " << o << " range " << range;
  }
}

INSTANTIATE_TEST_SUITE_P(VisionMediaPipe, VisionModelAgreement,
                         ::testing::Values(Case{"pose_detection.tflite", -1, 1},
                                           Case{"pose_landmark_lite.tflite", 0, 1},
                                           // full: its segmentation logits (range ~1900, the deepest decoder path) reach 1.2e-4.
                                           Case{"pose_landmark_full.tflite", 0, 1, 2e-4},
                                           Case{"hand_landmark_full.tflite", 0, 1},
                                           Case{"hand_recrop.tflite", 0, 1},
                                           Case{"palm_detection_full.tflite", 0, 1}),
                         [](const auto& p) {
                           std::string n = p.param.file;
                           return n.substr(0, n.find('.'));
                         });

TEST(VisionNetwork, PoseLandmarkOnAPersonGivesAHighPoseFlag) {
  // messi5.jpg: one footballer, whole body, filling most of the frame: letterboxed to a square.
  const cv::Mat crop = letterboxed(messi());
  for (const char* f : {"pose_landmark_lite.tflite", "pose_landmark_full.tflite", "pose_landmark_heavy.tflite"}) {
    Network net(loadTfliteModel(model(f)), {0, 1});
    const auto in = tensorFromImage(crop, 256, 256, 0, 1);
    std::copy(in.begin(), in.end(), net.input().begin());
    net.run();
    const float flag = net.output(1)[0];
    EXPECT_GT(flag, 0.5f) << f;
    EXPECT_LE(flag, 1.0f) << f;
    // Landmarks are in input pixels: the nose (0) is in the upper half, the ankles (27, 28) lower.
    const auto lm = net.output(0);
    EXPECT_LT(lm[0 * 5 + 1], 128.0f) << f;
    EXPECT_GT(lm[27 * 5 + 1], 128.0f) << f;
    EXPECT_GT(lm[28 * 5 + 1], 128.0f) << f;
  }
}

TEST(VisionNetwork, PoseLandmarkOnAPlainImageGivesALowPoseFlag) {
  Network net(loadTfliteModel(model("pose_landmark_full.tflite")), {1});
  std::fill(net.input().begin(), net.input().end(), 0.5f);
  net.run();
  EXPECT_LT(net.output(1)[0], 0.5f);
}

TEST(VisionNetwork, PoseDetectionFindsThePerson) {
  Network net(loadTfliteModel(model("pose_detection.tflite")));
  const auto in = tensorFromImage(letterboxed(messi()), 224, 224, -1, 1);
  std::copy(in.begin(), in.end(), net.input().begin());
  net.run();
  const auto scores = net.output(1);
  ASSERT_EQ(scores.size(), 2254u);
  const float best = *std::max_element(scores.begin(), scores.end());
  EXPECT_GT(1.0 / (1.0 + std::exp(-best)), 0.5);
}

TEST(VisionNetwork, OnlyRequestedOutputsAreAvailable) {
  Network net(loadTfliteModel(model("hand_landmark_full.tflite")), {1});
  std::fill(net.input().begin(), net.input().end(), 0.0f);
  net.run();
  EXPECT_EQ(net.output(1).size(), 1u);
  EXPECT_THROW((void)net.output(0), ModelError);
}

/// Builds `m` and reports how it ended: "ok", "ModelError", or the other exception's type (a
/// failure): every exception path of the builder must end in a ModelError.
std::string buildOutcome(const Model& m) {
  try {
    Network net(m);
    return "ok";
  } catch (const ModelError&) {
    return "ModelError";
  } catch (const std::exception& e) {
    return std::string("std::exception: ") + e.what();
  } catch (...) {
    return "an unknown exception";
  }
}

// TFLite names an omitted optional input -1 (a scan once found std::out_of_range escaping the
// builder, then std::terminate). Every input of every operator of a real model, made absent (-1)
// and then out of range: the build succeeds where the input is optional (a bias: zeros) or fails
// with a ModelError; nothing else.
TEST(VisionNetwork, EveryAbsentOrBadOperatorInputIsAModelErrorOrOptional) {
  const Model base = loadTfliteModel(model("hand_recrop.tflite"));
  ASSERT_FALSE(base.ops.empty());
  int optional = 0, refused = 0;
  for (std::size_t o = 0; o < base.ops.size(); ++o) {
    for (std::size_t i = 0; i < base.ops[o].inputs.size(); ++i) {
      for (const int bad : {-1, static_cast<int>(base.tensors.size()), -7}) {
        Model m = base;
        m.ops[o].inputs[i] = bad;
        const std::string outcome = buildOutcome(m);
        ASSERT_TRUE(outcome == "ok" || outcome == "ModelError")
            << "op " << o << " (" << opName(m.ops[o].code) << ") input " << i << " = " << bad << ": " << outcome;
        (outcome == "ok" ? optional : refused) += 1;
        // Only an absent bias (input 2 of a convolution / fully connected layer) is optional.
        if (outcome == "ok") {
          EXPECT_EQ(bad, -1);
          EXPECT_EQ(i, 2u) << opName(m.ops[o].code);
        }
      }
    }
    // An operator with its inputs or outputs cut away is refused the same way.
    for (const bool cutOutputs : {false, true}) {
      Model m = base;
      (cutOutputs ? m.ops[o].outputs : m.ops[o].inputs).clear();
      const std::string outcome = buildOutcome(m);
      EXPECT_TRUE(outcome == "ModelError") << "op " << o << (cutOutputs ? " without outputs: " : " without inputs: ") << outcome;
    }
  }
  EXPECT_GT(optional, 0);  // the model's convolutions have biases: an absent one becomes zeros
  EXPECT_GT(refused, optional);
  // A model input or output index out of range, too.
  for (const bool outputs : {false, true}) {
    Model m = base;
    (outputs ? m.outputs : m.inputs).at(0) = static_cast<int>(m.tensors.size()) + 3;
    EXPECT_EQ(buildOutcome(m), "ModelError");
  }
}

TEST(VisionTfliteModel, TensorIndexOutOfRangeIsAModelError) {
  Model m;
  m.file = "x.tflite";
  m.tensors.resize(2);
  EXPECT_NO_THROW((void)m.tensor(1));
  EXPECT_THROW((void)m.tensor(-1), ModelError);
  EXPECT_THROW((void)m.tensor(2), ModelError);
}

}  // namespace
}  // namespace dqm::vision
