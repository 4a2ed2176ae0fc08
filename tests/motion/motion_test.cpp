// The top-level design API: invariances, sign alignment, degenerate inputs, (R, d) sampling.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/random_poses.hpp"
#include "dqm/motion/motion.hpp"

using namespace dqm;
using namespace dqm::motion;

namespace {

double maxAbsDiff(const DualQuaternion& a, const DualQuaternion& b) {
  double m = 0.0;
  for (int i = 0; i < 8; ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}
double maxAbs(const DualQuaternion& a) {
  double m = 0.0;
  for (int i = 0; i < 8; ++i) m = std::max(m, std::abs(a[i]));
  return m;
}

struct Case {
  Method method;
  int degree;
  Parametrization param;
  std::size_t fit_controls;
};

std::vector<Case> allCases() {
  std::vector<Case> c{{Method::kScrew, 1, Parametrization::kUniform, 0},
                      {Method::kBezier, 1, Parametrization::kUniform, 0}};
  for (int p = 1; p <= 4; ++p) {
    c.push_back({Method::kBSpline, p, Parametrization::kUniform, 0});
    for (auto par : {Parametrization::kUniform, Parametrization::kChord, Parametrization::kCentripetal}) {
      c.push_back({Method::kInterpolate, p, par, 0});
      c.push_back({Method::kFit, p, par, 6});
    }
  }
  return c;
}

MotionSpec specOf(const Case& c) {
  MotionSpec s;
  s.method = c.method;
  s.degree = c.degree;
  s.param = c.param;
  s.fit_controls = c.fit_controls;
  return s;
}

std::string name(const Case& c) {
  return std::string(toString(c.method)) + " p=" + std::to_string(c.degree) + " " + toString(c.param);
}

std::vector<DualQuaternion> randomKeys(std::mt19937_64& rng, std::size_t n) {
  std::vector<DualQuaternion> k(n);
  for (auto& q : k) q = test::randomScale(rng, test::randomPose(rng, 200.0));
  return k;
}

}  // namespace

TEST(Design, InvariantUnderChangeOfFixedAndMovingFrame) {
  std::mt19937_64 rng(31);
  const auto keys = randomKeys(rng, 9);
  for (const auto& c : allCases()) {
    // Chord/centripetal parameters come from the pose distance, which is invariant under
    // rotations of either frame but not under translations (math (3.5) depends on |d|); for
    // uniform parameters every rigid G works.
    const bool usesDistance = c.param != Parametrization::kUniform &&
                              (c.method == Method::kInterpolate || c.method == Method::kFit);
    for (int trial = 0; trial < 3; ++trial) {
      DualQuaternion G = usesDistance
                             ? dualQuatFromRotationTranslation(test::randomUnitQuaternion(rng), Vec3::Zero())
                             : test::randomPose(rng, 300.0);
      std::vector<DualQuaternion> left, right;
      for (const auto& k : keys) left.push_back(G * k), right.push_back(k * G);
      const auto spec = specOf(c);
      const Motion m = designMotion(keys, spec);
      const Motion ml = designMotion(left, spec);
      const Motion mr = designMotion(right, spec);
      for (int s = 0; s <= 20; ++s) {
        const double u = s / 20.0;
        const DualQuaternion q = m.evaluate(u);
        const DualQuaternion gl = G * q, gr = q * G;
        const double tol = 1e-10 * std::max({1.0, maxAbs(gl), maxAbs(gr)});
        EXPECT_LE(maxAbsDiff(ml.evaluate(u), gl), tol) << name(c) << " fixed u=" << u;
        EXPECT_LE(maxAbsDiff(mr.evaluate(u), gr), tol) << name(c) << " moving u=" << u;
      }
    }
  }
}

TEST(Design, SignAlignmentMakesFlippedKeysGiveTheSameBlend) {
  std::mt19937_64 rng(32);
  // keys close together (a real motion), given in arbitrary signs
  std::vector<DualQuaternion> keys;
  for (int k = 0; k < 8; ++k)
    keys.push_back(dualQuatFromRotationTranslation(quatFromAxisAngle(Vec3(0.2, 1, 0.1), 0.3 * k),
                                                   Vec3(10.0 * k, -5.0 * k, 2.0)));
  auto flipped = keys;
  for (std::size_t k = 1; k < flipped.size(); k += 2) flipped[k] = -flipped[k];
  for (const auto& c : allCases()) {
    const auto spec = specOf(c);
    const Motion a = designMotion(keys, spec);
    const Motion b = designMotion(flipped, spec);
    for (int s = 0; s <= 10; ++s)
      EXPECT_LE(maxAbsDiff(a.evaluate(s / 10.0), b.evaluate(s / 10.0)), 1e-10) << name(c);
    if (c.method == Method::kBSpline && c.degree == 3) {
      // without alignment the blend of the flipped keys is a different (wrong) motion
      auto off = spec;
      off.align_signs = false;
      const Motion bad = designMotion(flipped, off);
      EXPECT_GT(maxAbsDiff(bad.evaluate(0.5), a.evaluate(0.5)), 0.1);
    }
  }
}

TEST(Design, RigidSamplesAreRotationsAndMatchTheEightVector) {
  std::mt19937_64 rng(33);
  const auto keys = randomKeys(rng, 6);
  MotionSpec spec;
  spec.method = Method::kInterpolate;
  spec.param = Parametrization::kCentripetal;
  const Motion m = designMotion(keys, spec);
  const auto T = m.sampleRigid(11);
  const auto Q = m.sample(11);
  ASSERT_EQ(T.size(), 11u);
  for (std::size_t k = 0; k < T.size(); ++k) {
    EXPECT_TRUE(isRotation(T[k].R, 1e-12));
    const auto ref = rigidFromDualQuat(Q[k]);
    EXPECT_LT((T[k].d - ref.d).norm(), 1e-9);
  }
  const Mat4 M = m.matrix(1.0);
  const auto last = rigidFromDualQuat(keys.back());
  EXPECT_LT((M.topRightCorner<3, 1>() - last.d).norm(), 1e-9);
  EXPECT_LT((M.topLeftCorner<3, 3>() - last.R).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Design, DegenerateInputsGiveDefinedResultsOrClearErrors) {
  std::mt19937_64 rng(34);
  const auto keys = randomKeys(rng, 4);
  MotionSpec spec;
  // no keys
  EXPECT_THROW(designMotion({}, spec), std::invalid_argument);
  // one key: constant motion for every method
  for (const auto& c : allCases()) {
    const std::vector<DualQuaternion> one{keys[0]};
    const Motion m = designMotion(one, specOf(c));
    EXPECT_EQ(m.degree(), 0u);
    for (const auto& q : m.sample(5)) EXPECT_EQ(maxAbsDiff(q, keys[0]), 0.0);
  }
  // fewer keys than degree + 1
  spec.method = Method::kBSpline;
  spec.degree = 4;
  try {
    (void)designMotion(keys, spec);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("at least 5"), std::string::npos) << e.what();
  }
  spec.method = Method::kInterpolate;
  EXPECT_THROW(designMotion(keys, spec), std::invalid_argument);
  spec.clamp_degree = true;
  const Motion clamped = designMotion(keys, spec);
  EXPECT_EQ(clamped.degree(), 3u);
  EXPECT_TRUE(clamped.info().degree_clamped);
  spec.clamp_degree = false;
  spec.degree = 0;
  EXPECT_THROW(designMotion(keys, spec), std::invalid_argument);
  spec.degree = -2;
  EXPECT_THROW(designMotion(keys, spec), std::invalid_argument);
  // NaN / inf
  auto bad = keys;
  bad[2].dual.y = std::nan("");
  spec.degree = 2;
  EXPECT_THROW(designMotion(bad, spec), std::invalid_argument);
  bad[2].dual.y = INFINITY;
  EXPECT_THROW(designMotion(bad, spec), std::invalid_argument);
  // |Q| ~ 0
  bad = keys;
  bad[1].real = Quaternion::zero();
  EXPECT_THROW(designMotion(bad, spec), DegeneratePose);
  // repeated key positions: fine for the approximations and uniform interpolation ...
  std::vector<DualQuaternion> rep{keys[0], keys[1], keys[1], keys[2], keys[3]};
  for (Method meth : {Method::kScrew, Method::kBezier, Method::kBSpline, Method::kInterpolate}) {
    spec.method = meth;
    spec.param = Parametrization::kUniform;
    const Motion m = designMotion(rep, spec);
    for (const auto& q : m.sample(30)) EXPECT_TRUE(q.finite());
  }
  // ... and an error naming them for chord / centripetal interpolation
  for (auto par : {Parametrization::kChord, Parametrization::kCentripetal}) {
    spec.method = Method::kInterpolate;
    spec.param = par;
    try {
      (void)designMotion(rep, spec);
      ADD_FAILURE();
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("key positions 1 and 2"), std::string::npos) << e.what();
    }
  }
  // all keys one pose: uniform parameters, constant motion (chord would divide by zero)
  std::vector<DualQuaternion> same(5, keys[0]);
  spec.param = Parametrization::kChord;
  const Motion cm = designMotion(same, spec);
  for (const auto& q : cm.sample(7)) EXPECT_LE(maxAbsDiff(q, keys[0]), 1e-12 * maxAbs(keys[0]));
  // fit without a count or tolerance; too many controls
  spec.method = Method::kFit;
  spec.fit_controls = 0;
  spec.fit_tolerance = 0.0;
  EXPECT_THROW(designMotion(keys, spec), std::invalid_argument);
  spec.fit_controls = 9;
  EXPECT_THROW(designMotion(keys, spec), std::invalid_argument);
  spec.fit_controls = 1;
  EXPECT_THROW(designMotion(keys, spec), std::invalid_argument);
  // bad radius
  spec.fit_controls = 3;
  spec.distance_radius = 0.0;
  EXPECT_THROW(designMotion(keys, spec), std::invalid_argument);
  // evaluation outside [0,1]
  spec.distance_radius = 100.0;
  const Motion ok = designMotion(keys, spec);
  EXPECT_THROW((void)ok.evaluate(1.5), std::invalid_argument);
  EXPECT_THROW((void)ok.rigid(std::nan("")), std::invalid_argument);
  // a motion through |Q| = 0 (opposite keys, no alignment): (R, d) is an error, not NaN
  MotionSpec s2;
  s2.method = Method::kScrew;
  s2.align_signs = false;
  const std::vector<DualQuaternion> opp{keys[0], -keys[0]};
  const Motion through = designMotion(opp, s2);
  EXPECT_THROW((void)through.rigid(0.5), DegeneratePose);
}

TEST(Design, TrajectoriesOfPointsUseTheSameAlgorithms) {
  std::vector<Vec3> pts;
  for (int k = 0; k < 12; ++k) pts.emplace_back(100 * std::cos(0.4 * k), 80 * std::sin(0.4 * k), 5.0 * k);
  for (auto par : {Parametrization::kUniform, Parametrization::kChord, Parametrization::kCentripetal}) {
    MotionSpec spec;
    spec.method = Method::kInterpolate;
    spec.param = par;
    const Trajectory t = designTrajectory(pts, spec);
    for (std::size_t k = 0; k < pts.size(); ++k)
      EXPECT_LT((t.evaluate(t.keyParameters()[k]) - pts[k]).norm(), 1e-10);
    if (par == Parametrization::kChord) {
      // chord parameters are proportional to the Euclidean lengths between the points
      const double l01 = (pts[1] - pts[0]).norm(), l12 = (pts[2] - pts[1]).norm();
      const auto u = t.keyParameters();
      EXPECT_NEAR((u[2] - u[1]) / (u[1] - u[0]), l12 / l01, 1e-12);
    }
  }
  MotionSpec fit;
  fit.method = Method::kFit;
  fit.fit_tolerance = 0.5;
  // a fit takes at most max(p+1, n/4) control points: 120 points of the same curve
  std::vector<Vec3> dense;
  for (int k = 0; k < 120; ++k) dense.emplace_back(100 * std::cos(0.04 * k), 80 * std::sin(0.04 * k), 0.5 * k);
  const Trajectory f = designTrajectory(dense, fit);
  EXPECT_LE(f.info().fit_max_error, 0.5);
  std::vector<Vec3> bad = pts;
  bad[3].x() = NAN;
  EXPECT_THROW(designTrajectory(bad, fit), std::invalid_argument);
}

TEST(Design, MethodNamesRoundTrip) {
  for (Method m : {Method::kScrew, Method::kBezier, Method::kBSpline, Method::kInterpolate, Method::kFit})
    EXPECT_EQ(parseMethod(toString(m)), m);
  for (auto p : {Parametrization::kUniform, Parametrization::kChord, Parametrization::kCentripetal})
    EXPECT_EQ(parseParametrization(toString(p)), p);
  EXPECT_THROW(parseMethod("nurbs"), std::invalid_argument);
  EXPECT_THROW(parseParametrization("foley"), std::invalid_argument);
}

TEST(Design, FixedSizeVectorsOfEightDoublesMatchDualQuaternions) {
  using Vec8 = Eigen::Matrix<double, 8, 1>;
  std::mt19937_64 rng(35);
  auto keys = randomKeys(rng, 7);
  alignSigns(keys);
  std::vector<Vec8> v;
  for (const auto& q : keys) {
    const auto a = q.array();
    v.push_back(Eigen::Map<const Vec8>(a.data()));
  }
  for (Method meth : {Method::kBSpline, Method::kInterpolate, Method::kBezier, Method::kScrew}) {
    MotionSpec spec;
    spec.method = meth;
    spec.param = Parametrization::kUniform;  // the Euclidean 8-D distance is not the pose distance
    const Motion m = designMotion(keys, spec);
    const auto m8 = design<Vec8>(std::span<const Vec8>(v), spec);
    for (int s = 0; s <= 10; ++s) {
      const auto q = m.evaluate(s / 10.0);
      const Vec8 w = m8.evaluate(s / 10.0);
      for (int i = 0; i < 8; ++i) EXPECT_NEAR(w(i), q[i], 1e-10 * std::max(1.0, maxAbs(q)));
    }
  }
}
