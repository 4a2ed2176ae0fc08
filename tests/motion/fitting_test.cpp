// Global interpolation (NURBS Book A9.1) and least-squares fitting (NURBS Book §9.4.1).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "common/random_poses.hpp"
#include "dqm/motion/fitting.hpp"
#include "dqm/motion/motion.hpp"

using namespace dqm;
using namespace dqm::motion;

namespace {

double maxAbsDiff(const DualQuaternion& a, const DualQuaternion& b) {
  double m = 0.0;
  for (int i = 0; i < 8; ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}
double scaleOf(const std::vector<DualQuaternion>& v) {
  double m = 0.0;
  for (const auto& q : v)
    for (int i = 0; i < 8; ++i) m = std::max(m, std::abs(q[i]));
  return m;
}

// A smooth "captured" motion: rotation about a slowly turning axis plus a translation loop.
DualQuaternion smoothPose(double s) {
  const Quaternion q = quatFromAxisAngle(Vec3(std::sin(s), 1.0, 0.3 * std::cos(2 * s)), 1.5 * s);
  return dualQuatFromRotationTranslation(q, Vec3(200 * std::cos(s), 150 * std::sin(2 * s), 40 * s));
}

}  // namespace

TEST(Interpolation, ControlPointsAgreeWithDenseSolveForSmallN) {
  std::mt19937_64 rng(21);
  for (std::size_t n = 2; n <= 12; ++n) {
    std::vector<DualQuaternion> pts(n);
    for (auto& q : pts) q = test::randomPose(rng, 100.0);
    alignSigns(pts);
    for (std::size_t p = 1; p < n && p <= 5; ++p) {
      const auto params = uniformParameters(n);
      const auto ip = interpolate<DualQuaternion>(pts, p, params, KnotRule::kAveraged);
      // dense: A P = Q with A[k][i] = N_{i,p}(ū_k), solved by Eigen per coordinate
      const auto U = ip.curve.knots();
      Eigen::MatrixXd A = Eigen::MatrixXd::Zero(long(n), long(n));
      std::vector<double> N(p + 1);
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t s = findSpan(n - 1, p, params[k], U);
        basisFuns(s, params[k], p, U, N.data());
        for (std::size_t j = 0; j <= p; ++j) A(long(k), long(s - p + j)) = N[j];
      }
      Eigen::MatrixXd Q(long(n), 8);
      for (std::size_t k = 0; k < n; ++k)
        for (int c = 0; c < 8; ++c) Q(long(k), c) = pts[k][c];
      const Eigen::MatrixXd P = A.fullPivLu().solve(Q);
      const auto cps = ip.curve.controlPoints();
      const double scale = P.cwiseAbs().maxCoeff();
      for (std::size_t k = 0; k < n; ++k)
        for (int c = 0; c < 8; ++c) EXPECT_NEAR(cps[k][c], P(long(k), c), 1e-11 * scale);
    }
  }
}

TEST(Interpolation, ReproducesEveryKeyForEveryParametrisationAndDegree) {
  std::mt19937_64 rng(22);
  for (std::size_t n : {2u, 3u, 5u, 8u, 17u}) {
    std::vector<DualQuaternion> keys(n);
    for (auto& q : keys) q = test::randomScale(rng, test::randomPose(rng, 300.0));
    for (auto param : {Parametrization::kUniform, Parametrization::kChord, Parametrization::kCentripetal}) {
      for (int p = 1; p < int(n) && p <= 7; ++p) {
        MotionSpec spec;
        spec.method = Method::kInterpolate;
        spec.degree = p;
        spec.param = param;
        const Motion m = designMotion(keys, spec);
        ASSERT_EQ(m.keyParameters().size(), n);
        auto aligned = keys;
        alignSigns(aligned);
        const double scale = scaleOf(aligned);
        for (std::size_t k = 0; k < n; ++k) {
          const auto q = m.evaluate(m.keyParameters()[k]);
          // rounding: the solve's error is ~ cond * eps; averaged knots keep cond small
          EXPECT_LE(maxAbsDiff(q, aligned[k]), 1e-11 * scale)
              << "n=" << n << " p=" << p << " " << toString(param) << " k=" << k;
        }
        EXPECT_EQ(m.keyParameters().front(), 0.0);
        EXPECT_EQ(m.keyParameters().back(), 1.0);
      }
    }
  }
}

TEST(Interpolation, UniformKnotsFallBackToAveragedForManyKeys) {
  std::vector<DualQuaternion> keys;
  for (int k = 0; k < 600; ++k) keys.push_back(smoothPose(k * 0.01));
  MotionSpec spec;
  spec.method = Method::kInterpolate;
  spec.degree = 3;
  spec.param = Parametrization::kUniform;
  const Motion big = designMotion(keys, spec);
  EXPECT_TRUE(big.info().uniform_knots_fallback);
  EXPECT_FALSE(big.info().notes.empty());
  for (std::size_t k = 0; k < keys.size(); k += 37)
    EXPECT_LE(maxAbsDiff(big.evaluate(big.keyParameters()[k]), keys[k]), 1e-9);
  // the seed's eight key positions keep the seed's knots (eqn 2.20)
  std::vector<DualQuaternion> few(keys.begin(), keys.begin() + 8);
  const Motion small = designMotion(few, spec);
  EXPECT_FALSE(small.info().uniform_knots_fallback);
  const auto U = small.knots();
  const auto seed = clampedUniformKnots(8, 3);
  ASSERT_EQ(U.size(), seed.size());
  for (std::size_t i = 0; i < U.size(); ++i) EXPECT_EQ(U[i], seed[i]);
}

TEST(Fitting, ErrorFallsAsControlsGrowAndIsExactWhenHPlusOneIsN) {
  std::mt19937_64 rng(23);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<DualQuaternion> data;
  for (int k = 0; k < 200; ++k) {
    const DualQuaternion q = smoothPose(k * 0.02);
    data.push_back(dualQuatFromRigid(rigidFromDualQuat(q).R,
                                     rigidFromDualQuat(q).d + Vec3(noise(rng), noise(rng), noise(rng))));
  }
  alignSigns(data);
  MotionSpec spec;
  spec.method = Method::kFit;
  spec.degree = 3;
  spec.param = Parametrization::kCentripetal;
  double prev = 1e300;
  for (std::size_t h1 : {4u, 6u, 10u, 20u, 40u}) {
    spec.fit_controls = h1;
    const Motion m = designMotion(data, spec);
    EXPECT_EQ(m.controlPoints().size(), h1);
    // clamped ends
    EXPECT_LE(maxAbsDiff(m.evaluate(0.0), data.front()), 1e-12 * scaleOf(data));
    EXPECT_LE(maxAbsDiff(m.evaluate(1.0), data.back()), 1e-12 * scaleOf(data));
    EXPECT_LT(m.info().fit_max_error, prev) << h1;
    prev = m.info().fit_max_error;
  }
  // h + 1 = N: the least-squares curve is the interpolant (fitLeastSquares; designMotion caps the
  // count at max(p+1, N/4), issue 13)
  const auto params = parametersFor<DualQuaternion>(data, spec.param, spec.distance_radius, false);
  const auto exact = fitLeastSquares<DualQuaternion>(data, 3, data.size(), params);
  for (std::size_t k = 0; k < data.size(); ++k)
    EXPECT_LE(maxAbsDiff(exact.evaluate(params[k]), data[k]), 1e-9 * scaleOf(data));
  spec.fit_controls = data.size();
  const Motion capped = designMotion(data, spec);
  EXPECT_EQ(capped.controlPoints().size(), data.size() / 4);
}

TEST(Fitting, LeastSquaresResidualIsOrthogonalToTheBasis) {
  // Normal equations (NURBS eqn 9.66): the residual Q_k - C(ū_k) at the data is orthogonal to
  // every interior basis function. Checked per coordinate on 3-D points.
  std::vector<Vec3> pts;
  for (int k = 0; k < 60; ++k) pts.emplace_back(std::cos(0.1 * k), std::sin(0.23 * k), 0.01 * k * k);
  const auto params = uniformParameters(pts.size());
  const std::size_t p = 3, controls = 9;
  const auto c = fitLeastSquares<Vec3>(pts, p, controls, params);
  const auto U = c.knots();
  std::vector<Vec3> dot(controls, Vec3::Zero());
  std::vector<double> N(p + 1);
  for (std::size_t k = 1; k + 1 < pts.size(); ++k) {
    const Vec3 r = pts[k] - c.evaluate(params[k]);
    const std::size_t s = findSpan(controls - 1, p, params[k], U);
    basisFuns(s, params[k], p, U, N.data());
    for (std::size_t j = 0; j <= p; ++j) dot[s - p + j] += N[j] * r;
  }
  for (std::size_t i = 1; i + 1 < controls; ++i) EXPECT_LT(dot[i].norm(), 1e-12) << i;
}

TEST(Fitting, ByToleranceMeetsItWithFewControls) {
  std::vector<DualQuaternion> data;
  for (int k = 0; k < 500; ++k) data.push_back(smoothPose(k * 0.005));
  MotionSpec spec;
  spec.method = Method::kFit;
  spec.degree = 3;
  spec.param = Parametrization::kChord;
  spec.fit_tolerance = 1e-3;
  spec.distance_radius = 100.0;
  const Motion m = designMotion(data, spec);
  EXPECT_LE(m.info().fit_max_error, 1e-3);
  EXPECT_LT(m.controlPoints().size(), 60u);  // a smooth motion needs few control poses
  EXPECT_GE(m.controlPoints().size(), 4u);
  // one fewer control pose does not meet it (bisection found the boundary)
  spec.fit_tolerance = 0.0;
  spec.fit_controls = m.controlPoints().size() - 1;
  if (spec.fit_controls >= 4) {
    EXPECT_GT(designMotion(data, spec).info().fit_max_error, 1e-3);
  }
}

TEST(Fitting, CaptureWithPausesAndConstantCaptureAreDefined) {
  // a still hand: many identical poses in a row (zero distances) then motion
  std::vector<DualQuaternion> data(50, smoothPose(0.0));
  for (int k = 1; k < 100; ++k) data.push_back(smoothPose(k * 0.01));
  MotionSpec spec;
  spec.method = Method::kFit;
  spec.degree = 3;
  spec.param = Parametrization::kChord;
  spec.fit_controls = 12;
  // chord: the 50 equal poses share parameter 0, so eqn 9.69 puts interior knots on the domain
  // start: a clear error naming the fit (documented), while uniform parameters fit fine
  try {
    (void)designMotion(data, spec);
    ADD_FAILURE() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("least-squares fitting"), std::string::npos) << e.what();
  }
  spec.param = Parametrization::kUniform;
  const Motion u = designMotion(data, spec);
  for (const auto& q : u.sample(50)) EXPECT_TRUE(q.finite());
  EXPECT_LE(maxAbsDiff(u.evaluate(0.0), data.front()), 1e-12 * scaleOf(data));
  spec.param = Parametrization::kCentripetal;
  std::vector<DualQuaternion> still(30, smoothPose(1.0));
  const Motion m = designMotion(still, spec);  // all the same: uniform parameters, constant motion
  for (const auto& q : m.sample(10)) EXPECT_LE(maxAbsDiff(q, still[0]), 1e-12 * scaleOf(still));
}
