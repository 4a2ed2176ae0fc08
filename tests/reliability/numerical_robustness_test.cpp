// needs: motion capture geometry
// Numerical robustness (design §6, §4.9): randomized extreme but valid inputs — poses 1e-8 apart,
// huge translations (1e6 px), near-antipodal quaternions, near-singular interpolation systems,
// near-degenerate landmarks. Whatever the engines return must be finite; where they cannot give a
// result they must throw one of the documented errors (std::invalid_argument, or
// dqm::DegeneratePose, a std::domain_error), never return NaN/inf and never crash.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "common/random_poses.hpp"
#include "dqm/capture/capture.hpp"
#include "dqm/geometry/geometry.hpp"
#include "dqm/motion/motion.hpp"
#include "reliability/synthetic.hpp"

using namespace dqm;

namespace {

bool finite(const DualQuaternion& q) {
  for (double v : q.array())
    if (!std::isfinite(v)) return false;
  return true;
}
bool finite(const RigidTransform& T) { return T.R.allFinite() && T.d.allFinite(); }

/// Tally of how the engine answered.
struct Outcome {
  int results = 0, documented_errors = 0;
  std::vector<std::string> messages;
};

/// Runs f; a documented exception is counted, anything else fails the test.
void guarded(Outcome& o, const std::function<void()>& f) {
  try {
    f();
    ++o.results;
  } catch (const DegeneratePose& e) {
    ++o.documented_errors;
    if (o.messages.size() < 3) o.messages.push_back(std::string("DegeneratePose: ") + e.what());
  } catch (const std::invalid_argument& e) {
    ++o.documented_errors;
    if (o.messages.size() < 3) o.messages.push_back(std::string("invalid_argument: ") + e.what());
  }
  // any other exception type escapes to GoogleTest and fails the test
}

/// Designs every kind of motion through keys and checks every output is finite.
void exerciseMotions(const std::vector<DualQuaternion>& keys, Outcome& o, const std::string& what) {
  using motion::Method;
  using motion::Parametrization;
  struct Case {
    Method m;
    Parametrization p;
    int degree;
  };
  const Case cases[] = {{Method::kScrew, Parametrization::kUniform, 1},       {Method::kBezier, Parametrization::kUniform, 1},
                        {Method::kBSpline, Parametrization::kUniform, 3},     {Method::kInterpolate, Parametrization::kUniform, 3},
                        {Method::kInterpolate, Parametrization::kChord, 3},   {Method::kInterpolate, Parametrization::kCentripetal, 2},
                        {Method::kFit, Parametrization::kChord, 3}};
  for (const auto& c : cases) {
    guarded(o, [&] {
      motion::MotionSpec spec;
      spec.method = c.m;
      spec.param = c.p;
      spec.degree = c.degree;
      spec.clamp_degree = true;
      if (c.m == Method::kFit) spec.fit_controls = std::max<std::size_t>(2, std::min<std::size_t>(keys.size() / 2, 6));
      const motion::Motion m = motion::designMotion(keys, spec);
      for (const auto& q : m.controlPoints())
        ASSERT_TRUE(finite(q)) << what << ": non-finite control point, method " << motion::toString(c.m);
      for (const auto& q : m.sample(41))
        ASSERT_TRUE(finite(q)) << what << ": non-finite sample, method " << motion::toString(c.m);
      for (double u : {0.0, 1e-12, 0.5, 1.0 - 1e-12, 1.0}) {
        // (R, d) where the motion has a usable Q; DegeneratePose (documented) where |Q| ~ 0.
        try {
          const RigidTransform T = m.rigid(u);
          ASSERT_TRUE(finite(T)) << what << ": non-finite (R, d) at u = " << u;
        } catch (const DegeneratePose&) {
        }
      }
    });
  }
}

/// A rotation by `angle` about a random axis.
Quaternion tinyRotation(std::mt19937_64& rng, double angle) {
  Vec3 axis = test::randomVec(rng, 1.0);
  if (axis.norm() < 1e-3) axis = Vec3(1, 2, 3);
  return quatFromAxisAngle(axis.normalized(), angle);
}

}  // namespace

TEST(NumericalRobustness, PosesOneE8Apart) {
  std::mt19937_64 rng(11);
  Outcome o;
  for (int trial = 0; trial < 40; ++trial) {
    const Quaternion q0 = test::randomUnitQuaternion(rng);
    const Vec3 d0 = test::randomVec(rng, 500);
    std::vector<DualQuaternion> keys;
    const int n = 4 + trial % 5;
    for (int i = 0; i < n; ++i) {
      const double step = 1e-8 * (1 + (i % 3));
      const Quaternion q = (q0 * tinyRotation(rng, step * i)).normalized();
      keys.push_back(dualQuatFromRotationTranslation(q, d0 + Vec3(step * i, -step * i, 0.5 * step * i)));
    }
    exerciseMotions(keys, o, "1e-8 apart");
    guarded(o, [&] {
      const double dist = poseDistance(keys[0], keys[1], kBodyDistanceRadius);
      ASSERT_TRUE(std::isfinite(dist));
      ASSERT_LT(dist, 1e-6);
    });
  }
  std::printf("1e-8 apart: %d results, %d documented errors%s%s\n", o.results, o.documented_errors,
              o.messages.empty() ? "" : ", e.g. ", o.messages.empty() ? "" : o.messages[0].c_str());
  EXPECT_GT(o.results, 0);
}

TEST(NumericalRobustness, HugeTranslations) {
  std::mt19937_64 rng(12);
  Outcome o;
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<DualQuaternion> keys;
    const int n = 3 + trial % 6;
    for (int i = 0; i < n; ++i) {
      const double scale = trial % 2 ? 1e6 : 1e6 * (1 + i);
      keys.push_back(dualQuatFromRotationTranslation(test::randomUnitQuaternion(rng), test::randomVec(rng, scale)));
    }
    // Homogeneous keys (random positive weights) are valid input too.
    if (trial % 3 == 0)
      for (auto& k : keys) k = std::uniform_real_distribution<double>(0.2, 5.0)(rng) * k;
    exerciseMotions(keys, o, "huge translations");
    guarded(o, [&] {
      const RigidTransform T = rigidFromDualQuat(keys[0]);
      ASSERT_TRUE(finite(T));
      const DualQuaternion back = dualQuatFromRigid(T.R, T.d);
      ASSERT_TRUE(finite(back));
      ASSERT_LT((rigidFromDualQuat(back).d - T.d).norm(), 1e-9 * T.d.norm() + 1e-6);
    });
  }
  std::printf("huge translations: %d results, %d documented errors\n", o.results, o.documented_errors);
  EXPECT_EQ(o.documented_errors, 0) << o.messages.front();  // valid poses: every method must work
}

TEST(NumericalRobustness, NearAntipodalQuaternions) {
  std::mt19937_64 rng(13);
  Outcome o;
  for (int trial = 0; trial < 60; ++trial) {
    // Successive keys: the same rotation with the opposite sign (the same pose, design §3), or a
    // rotation by nearly pi (Q_i . Q_{i-1} ~ 0), each slightly perturbed.
    std::vector<DualQuaternion> keys;
    Quaternion q = test::randomUnitQuaternion(rng);
    const int n = 3 + trial % 5;
    const double eps = std::pow(10.0, -2.0 - trial % 12);
    for (int i = 0; i < n; ++i) {
      keys.push_back(dualQuatFromRotationTranslation(q, test::randomVec(rng, 300)));
      const Quaternion turn = trial % 2 ? quatFromAxisAngle(Vec3(0, 0, 1), std::numbers::pi - eps)
                                        : quatFromAxisAngle(Vec3(0, 1, 0), 2 * std::numbers::pi - eps);
      q = (turn * q).normalized();  // 2pi - eps: q -> about -q
    }
    exerciseMotions(keys, o, "near-antipodal");
    // Without sign alignment a screw blend of q and ~-q passes near |Q| = 0: (R, d) there must be
    // DegeneratePose or finite, never NaN.
    guarded(o, [&] {
      motion::MotionSpec spec;
      spec.method = motion::Method::kScrew;
      spec.align_signs = false;
      const auto m = motion::designMotion(keys, spec);
      for (int k = 0; k <= 200; ++k) {
        const double u = k / 200.0;
        ASSERT_TRUE(finite(m.evaluate(u)));
        try {
          ASSERT_TRUE(finite(m.rigid(u)));
        } catch (const DegeneratePose&) {
        }
      }
    });
    guarded(o, [&] { ASSERT_TRUE(std::isfinite(poseDistance(keys[0], keys[1], kBodyDistanceRadius))); });
  }
  std::printf("near-antipodal: %d results, %d documented errors\n", o.results, o.documented_errors);
  EXPECT_GT(o.results, 0);
}

TEST(NumericalRobustness, NearSingularInterpolationSystems) {
  std::mt19937_64 rng(14);
  Outcome o;
  for (int trial = 0; trial < 30; ++trial) {
    std::vector<DualQuaternion> keys;
    const int n = 20 + 7 * (trial % 6);
    // Clusters: runs of keys 1e-9..1e-12 apart separated by big jumps — chord and centripetal
    // parameters then crowd together and the collocation matrix is nearly singular; uniform
    // knots of many keys are the seed's ill-conditioned case (eqn 2.20).
    DualQuaternion base = test::randomPose(rng, 300);
    const double tiny = std::pow(10.0, -9.0 - trial % 4);
    for (int i = 0; i < n; ++i) {
      if (i % 5 == 0) base = test::randomPose(rng, 300);
      const Quaternion q = (base.real * tinyRotation(rng, tiny * (i % 5))).normalized();
      keys.push_back(dualQuatFromRotationTranslation(q, translation(base) + Vec3::Constant(tiny * (i % 5))));
    }
    exerciseMotions(keys, o, "near-singular");
  }
  // Many keys with uniform parameters (the seed's knots).
  std::vector<DualQuaternion> many;
  for (int i = 0; i < 400; ++i) many.push_back(test::randomPose(rng, 300));
  exerciseMotions(many, o, "400 uniform keys");
  std::printf("near-singular: %d results, %d documented errors%s%s\n", o.results, o.documented_errors,
              o.messages.empty() ? "" : ", e.g. ", o.messages.empty() ? "" : o.messages[0].c_str());
  EXPECT_GT(o.results, 0);
}

TEST(NumericalRobustness, ExactlyRepeatedAndZeroKeysGiveDocumentedErrors) {
  std::mt19937_64 rng(15);
  const DualQuaternion p = test::randomPose(rng);
  // Chord interpolation through two identical successive keys: documented error (motion.hpp).
  motion::MotionSpec spec;
  spec.method = motion::Method::kInterpolate;
  spec.param = motion::Parametrization::kChord;
  spec.degree = 2;
  const DualQuaternion other = test::randomPose(rng);
  const std::vector<DualQuaternion> repeated{p, other, other, p};
  EXPECT_THROW(motion::designMotion(repeated, spec), std::invalid_argument);
  // A zero quaternion: DegeneratePose; NaN: invalid_argument.
  std::vector<DualQuaternion> zero{p, DualQuaternion{Quaternion::zero(), Quaternion::zero()}, other};
  EXPECT_THROW(motion::designMotion(zero, spec), DegeneratePose);
  std::vector<DualQuaternion> nan{p, other};
  nan[1].dual.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(motion::designMotion(nan, spec), std::invalid_argument);
}

TEST(NumericalRobustness, CaptureEnginesNeverEmitNonFinitePoses) {
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> u01(0, 1);
  capture::RecorderOptions opts[3];
  opts[0].mode = capture::CaptureMode::hand(capture::Hand::kRight, capture::Space::kSpatial, true);
  opts[1].mode = capture::CaptureMode::limbs({capture::Limb::kSpine, capture::Limb::kRightUpperArm, capture::Limb::kRightLowerArm},
                                             capture::Space::kSpatial, true);
  opts[2].mode = capture::CaptureMode::hand(capture::Hand::kRight, capture::Space::kPlanar, true);
  for (const auto& opt : opts) {
    capture::Recorder rec(opt);
    rec.start(0);
    for (int k = 0; k < 3000; ++k) {
      capture::LandmarkFrame f = test::syntheticFrame(k);
      auto& hand = *f.right_hand;
      auto& body = *f.pose;
      switch (k % 10) {
        case 0:  // nearly coincident hand landmarks (P9, P10, P5 within 1e-12)
          hand[capture::hand::kMiddlePip] = {hand[9].x + 1e-12, hand[9].y, hand[9].z};
          break;
        case 1:  // collinear P5, P9, P10
          hand[capture::hand::kIndexMcp] = {2 * hand[9].x - hand[10].x, 2 * hand[9].y - hand[10].y,
                                            2 * hand[9].z - hand[10].z};
          break;
        case 2:  // huge but finite normalised values
          for (auto& l : hand) l = {l.x * 1e6, l.y * 1e6, l.z * 1e6};
          break;
        case 3:  // a limb of zero length, and one of 1e-10
          body[capture::pose::kRightElbow] = body[capture::pose::kRightShoulder];
          body[capture::pose::kRightWrist].x = body[capture::pose::kRightElbow].x + 1e-10;
          break;
        case 4:  // antiparallel limb (straight up), spine upside down
          body[capture::pose::kRightElbow] = body[capture::pose::kRightShoulder];
          body[capture::pose::kRightElbow].y -= 0.2;
          std::swap(body[capture::pose::kLeftHip], body[capture::pose::kLeftShoulder]);
          break;
        case 5:  // NaN and inf in the landmarks
          hand[7].x = std::numeric_limits<double>::quiet_NaN();
          hand[capture::hand::kMiddleMcp].y = std::numeric_limits<double>::quiet_NaN();
          body[capture::pose::kRightShoulder].y = std::numeric_limits<double>::infinity();
          break;
        case 7:  // wrist and middle MCP coincide (the planar frame's two points)
          hand[capture::hand::kMiddleMcp] = hand[capture::hand::kWrist];
          break;
        case 6:  // random noise everywhere
          for (auto& l : hand) l = {u01(rng), u01(rng), u01(rng) - 0.5};
          break;
        default:
          break;
      }
      rec.push(f);
    }
    rec.stop(3000 / 60.0);
    std::size_t poses = 0, marked = 0;
    for (const auto& t : rec.capture().tracks) {
      for (const auto& s : t.poses) {
        ASSERT_TRUE(finite(s.pose)) << "non-finite pose at t = " << s.t;
        ASSERT_NEAR(s.pose.real.norm(), 1.0, 1e-9);  // capture poses are unit (status.hpp)
      }
      for (const auto& s : t.key_positions) ASSERT_TRUE(finite(s.pose));
      poses += t.poses.size();
      marked += t.marked.size();
    }
    std::printf("%s: %zu poses, %zu frames marked\n", capture::describe(opt.mode).c_str(), poses, marked);
    EXPECT_GT(poses, 0u);
    EXPECT_GT(marked, 0u);  // the NaN frames at least
  }
}
