// Issue 13 items 1-2: a fit that cannot blow up (dense error, controls capped at max(p+1, n/4),
// gaps split the fit, a second-difference smoothing penalty) and motions that carry their
// inputs' time (TimeMap u <-> t).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "dqm/io/pose_csv.hpp"
#include "dqm/motion/motion.hpp"

using namespace dqm;
using namespace dqm::motion;

namespace {

struct TimedPoints {
  std::vector<Vec3> p;
  std::vector<double> t;
};

TimedPoints readCapture(const std::string& name) {
  const io::PoseTable table = io::readPoseCsv(std::string(DQM_DATA_DIR) + "/captures/" + name);
  TimedPoints out;
  for (const auto& r : table.rows)
    if (r.pose && r.t) {
      out.p.push_back(translation(*r.pose));
      out.t.push_back(*r.t);
    }
  return out;
}

// Largest distance of a sample outside the axis-aligned bounding box of the data, and the box's
// diagonal.
std::pair<double, double> worstExcursion(const std::vector<Vec3>& data, const std::vector<Vec3>& samples) {
  Vec3 lo = data.front(), hi = data.front();
  for (const auto& q : data) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  double worst = 0.0;
  for (const auto& s : samples) {
    const Vec3 out = (lo - s).cwiseMax(s - hi).cwiseMax(Vec3::Zero());
    worst = std::max(worst, out.norm());
  }
  return {worst, (hi - lo).norm()};
}

// Samples of a timed design every `dt` seconds over its span (gaps skipped).
template <class P>
std::vector<P> sampleOverTime(const TimedDesign<P>& td, double dt) {
  std::vector<P> out;
  for (double t = td.start(); t <= td.end(); t += dt)
    if (const auto* m = td.at(t)) out.push_back(m->evaluate(m->time().u(t)));
  return out;
}

}  // namespace

TEST(TimedFit, RealTrackedCapturesWithGapsStayInsideTheirBoundingBox) {
  // Debian's vtest.avi tracked (data/captures/README.md): the head and the right wrist, every
  // segment joined, half the frames without a pose. Before issue 13 the tolerance fit of the head
  // took 378 control poses for 384 points and its samples reached 3e8 px. Bound: 10 % of the
  // data's bounding-box diagonal.
  for (const char* file : {"vtest_head_px.csv", "vtest_right_wrist_px.csv", "vtest_head_C.csv"}) {
    const TimedPoints d = readCapture(file);
    ASSERT_GT(d.p.size(), 100u) << file;
    const bool metres = std::string(file).find("_C") != std::string::npos;
    for (double tol : {0.5, 0.05}) {
      for (double lambda : {0.0, 1.0}) {
        MotionSpec spec;
        spec.method = Method::kFit;
        spec.degree = 3;
        spec.param = Parametrization::kChord;
        spec.fit_tolerance = tol;
        spec.distance_radius = metres ? 0.1 : 100.0;  // the frame's R (design §3): 0.1 m in C, 100 px in W
        spec.fit_smoothing = lambda;
        spec.clamp_degree = true;
        const auto td = designTimed<Vec3>(d.p, d.t, spec);
        EXPECT_GT(td.pieces.size(), 1u) << file << ": the gaps split the fit";
        for (std::size_t i = 0; i < td.pieces.size(); ++i) {
          const std::size_t n = td.ranges[i].second - td.ranges[i].first;
          EXPECT_LE(td.pieces[i].controlPoints().size(), std::max<std::size_t>(n == 1 ? 1 : 2, maxFitControls(n, 3)))
              << file << " piece " << i;
        }
        const auto [worst, diag] = worstExcursion(d.p, sampleOverTime(td, 0.01));
        EXPECT_LE(worst, 0.10 * diag) << file << " tol " << tol << " lambda " << lambda;
      }
    }
  }
}

TEST(TimedFit, GapsSplitTheFitAndNothingIsFittedAcrossThem) {
  std::vector<Vec3> p;
  std::vector<double> t;
  for (int k = 0; k < 40; ++k) p.emplace_back(k, std::sin(0.3 * k), 0), t.push_back(0.1 * k);
  for (int k = 0; k < 40; ++k) p.emplace_back(500 + k, 0, 0), t.push_back(10.0 + 0.1 * k);  // 6 s gap
  MotionSpec spec;
  spec.method = Method::kFit;
  spec.fit_controls = 8;
  const auto td = designTimed<Vec3>(p, t, spec);
  ASSERT_EQ(td.pieces.size(), 2u);
  EXPECT_EQ(td.ranges[0], (std::pair<std::size_t, std::size_t>{0, 40}));
  EXPECT_DOUBLE_EQ(td.pieces[0].time().start(), 0.0);
  EXPECT_DOUBLE_EQ(td.pieces[0].time().end(), t[39]);
  EXPECT_DOUBLE_EQ(td.pieces[1].time().start(), 10.0);
  EXPECT_EQ(td.at(7.0), nullptr);  // in the gap
  EXPECT_EQ(td.at(5.0), nullptr);
  EXPECT_EQ(td.at(0.5), &td.pieces[0]);
  EXPECT_EQ(td.at(11.0), &td.pieces[1]);
  // each piece is clamped at its own data's ends (NURBS §9.4.1)
  EXPECT_LT((td.pieces[1].evaluate(0.0) - p[40]).norm(), 1e-12 * 540);
  // the default gap: 0.5 s, or 3 median steps if longer
  EXPECT_DOUBLE_EQ(defaultMaxGap(t), 0.5);
  std::vector<double> slow{0, 1, 2, 3, 10};
  EXPECT_DOUBLE_EQ(defaultMaxGap(slow), 3.0);
  EXPECT_EQ(splitAtGaps(slow, 3.0).size(), 2u);
  // other methods pass through key positions whatever the time between them: one piece
  spec.method = Method::kInterpolate;
  EXPECT_EQ(designTimed<Vec3>(p, t, spec).pieces.size(), 1u);
}

TEST(TimedFit, ControlsAreCappedAtAQuarterOfTheData) {
  std::mt19937 rng(13);
  std::normal_distribution<double> noise(0.0, 5.0);
  std::vector<Vec3> p;
  for (int k = 0; k < 200; ++k) p.emplace_back(k + noise(rng), noise(rng), noise(rng));
  MotionSpec spec;
  spec.method = Method::kFit;
  spec.fit_tolerance = 1e-6;  // unreachable on noise
  const Trajectory m = designTrajectory(p, spec);
  EXPECT_EQ(m.controlPoints().size(), 50u);  // max(p+1, 200/4)
  ASSERT_FALSE(m.info().notes.empty());
  EXPECT_NE(m.info().notes.back().find("not met"), std::string::npos);
  spec.fit_tolerance = 0.0;
  spec.fit_controls = 190;
  const Trajectory c = designTrajectory(p, spec);
  EXPECT_EQ(c.controlPoints().size(), 50u);
  EXPECT_NE(c.info().notes.front().find("lowered to 50"), std::string::npos);
}

TEST(TimedFit, TheErrorIsMeasuredBetweenTheDataToo) {
  // The reported error is the max over the data and 7 points inside every span of the distance
  // to the piecewise-linear interpolant: recomputed here independently, and never below the
  // error at the data alone.
  std::vector<Vec3> p;
  for (int k = 0; k < 60; ++k) p.emplace_back(std::cos(0.2 * k) * 50, std::sin(0.31 * k) * 40, 0.5 * k);
  MotionSpec spec;
  spec.method = Method::kFit;
  spec.fit_controls = 10;
  const Trajectory m = designTrajectory(p, spec);
  const auto u = m.keyParameters();
  double atData = 0.0, dense = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    atData = std::max(atData, (m.evaluate(u[k]) - p[k]).norm());
    if (k + 1 == p.size()) continue;
    for (std::size_t j = 0; j < kFitErrorSamplesPerSpan; ++j) {
      const double s = double(j) / kFitErrorSamplesPerSpan;
      dense = std::max(dense, (m.evaluate((1 - s) * u[k] + s * u[k + 1]) - ((1 - s) * p[k] + s * p[k + 1])).norm());
    }
  }
  dense = std::max(dense, atData);
  // the same arithmetic in a different order: a few ulps of the data's scale (~80)
  EXPECT_NEAR(m.info().fit_max_error, dense, 1e-12 * 80);
  EXPECT_GE(m.info().fit_max_error, atData - 1e-12 * 80);
}

TEST(TimedFit, SmoothingIsThePenalisedLeastSquaresOptimum) {
  // Stationarity of Σ|C(ū_k) − Q_k|² + λ Σ|P_{i−1} − 2P_i + P_{i+1}|² in every interior control
  // (Eilers & Marx 1996): Σ_k N_i(ū_k)(Q_k − C(ū_k)) = λ (DᵀD P)_i. Coordinates are O(10), the
  // sums have ~60 terms: residual 1e-10 is ~1e4 ulps of headroom.
  std::vector<Vec3> pts;
  for (int k = 0; k < 60; ++k) pts.emplace_back(10 * std::cos(0.1 * k), 10 * std::sin(0.23 * k), 0.01 * k * k);
  const auto params = uniformParameters(pts.size());
  const std::size_t p = 3, controls = 12;
  for (double lambda : {0.5, 20.0}) {
    const auto c = fitLeastSquares<Vec3>(pts, p, controls, params, lambda);
    const auto U = c.knots();
    const auto P = c.controlPoints();
    std::vector<Vec3> grad(controls, Vec3::Zero());
    std::vector<double> N(p + 1);
    for (std::size_t k = 1; k + 1 < pts.size(); ++k) {
      const Vec3 r = pts[k] - c.evaluate(params[k]);
      const std::size_t s = findSpan(controls - 1, p, params[k], U);
      basisFuns(s, params[k], p, U, N.data());
      for (std::size_t j = 0; j <= p; ++j) grad[s - p + j] += N[j] * r;
    }
    for (std::size_t r = 1; r + 1 < controls; ++r) {
      const Vec3 d2 = P[r - 1] - 2 * P[r] + P[r + 1];
      grad[r - 1] -= lambda * d2;
      grad[r] += 2 * lambda * d2;
      grad[r + 1] -= lambda * d2;
    }
    for (std::size_t i = 1; i + 1 < controls; ++i) EXPECT_LT(grad[i].norm(), 1e-10) << lambda << " " << i;
  }
  // a large λ pulls the controls onto the straight line between the clamped ends
  const auto stiff = fitLeastSquares<Vec3>(pts, p, controls, params, 1e9);
  const auto P = stiff.controlPoints();
  for (std::size_t i = 1; i + 1 < controls; ++i) EXPECT_LT((P[i - 1] - 2 * P[i] + P[i + 1]).norm(), 1e-4);
  EXPECT_THROW(fitLeastSquares<Vec3>(pts, p, controls, params, -1.0), std::invalid_argument);
}

TEST(TimeMap, MonotoneInverseAndThroughItsNodes) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> step(0.01, 1.0);
  std::vector<double> u{0.0}, t{3.0};
  for (int k = 0; k < 30; ++k) u.push_back(u.back() + step(rng)), t.push_back(t.back() + step(rng));
  for (auto& x : u) x /= u.back();
  const TimeMap m = TimeMap::through(u, t);
  for (std::size_t k = 0; k < u.size(); ++k) {
    EXPECT_NEAR(m.t(u[k]), t[k], 1e-12 * t.back());
    EXPECT_NEAR(m.u(t[k]), u[k], 1e-12);
  }
  double prevT = -1e300, prevU = -1e300;
  for (int j = 0; j <= 1000; ++j) {
    const double uu = j / 1000.0, tt = t.front() + (t.back() - t.front()) * j / 1000.0;
    EXPECT_GE(m.t(uu), prevT);
    EXPECT_GE(m.u(tt), prevU);
    prevT = m.t(uu), prevU = m.u(tt);
    EXPECT_NEAR(m.u(m.t(uu)), uu, 1e-12);  // inverse (both piecewise linear on the same nodes)
  }
  // ties (a repeated pose: zero chord distance) keep the first time; outside: clamped
  const TimeMap tie = TimeMap::through(std::vector<double>{0, 0.5, 0.5, 1}, std::vector<double>{0, 1, 2, 3});
  EXPECT_EQ(tie.nodesU().size(), 3u);
  EXPECT_DOUBLE_EQ(tie.t(0.5), 1.0);
  EXPECT_DOUBLE_EQ(tie.t(2.0), 3.0);
  EXPECT_THROW(TimeMap::through(std::vector<double>{0, 1}, std::vector<double>{0}), std::invalid_argument);
}

TEST(TimeMap, ADesignedCurvePassesThroughItsKeysAtTheirTimes) {
  // interpolation: C(ū_k) = Q_k (NURBS A9.1) and t(ū_k) = t_k, so at the key's time the motion is
  // at the key; for poses and points, every parametrisation
  std::vector<DualQuaternion> keys;
  std::vector<Vec3> pts;
  std::vector<double> times;
  for (int k = 0; k < 7; ++k) {
    const Quaternion q = quatFromAxisAngle(Vec3(0, 0, 1), 0.3 * k);
    keys.push_back(dualQuatFromRotationTranslation(q, Vec3(40.0 * k, 10.0 * k * k, 0)));
    pts.emplace_back(40.0 * k, 10.0 * k * k, 5.0);
    times.push_back(2.0 + 1.5 * k + 0.1 * k * k);  // seconds, uneven
  }
  for (auto par : {Parametrization::kUniform, Parametrization::kChord, Parametrization::kCentripetal}) {
    MotionSpec spec;
    spec.method = Method::kInterpolate;
    spec.param = par;
    const auto td = designTimed<DualQuaternion>(keys, times, spec);
    ASSERT_EQ(td.pieces.size(), 1u);
    const Motion& m = td.pieces.front();
    for (std::size_t k = 0; k < keys.size(); ++k) {
      const DualQuaternion at = m.evaluate(m.time().u(times[k]));
      EXPECT_LT(poseDistance(at, keys[k], 100.0), 1e-9) << k;
    }
    EXPECT_DOUBLE_EQ(td.start(), times.front());
    EXPECT_DOUBLE_EQ(td.end(), times.back());
    const auto tp = designTimed<Vec3>(pts, times, spec);
    for (std::size_t k = 0; k < pts.size(); ++k)
      EXPECT_LT((tp.pieces[0].evaluate(tp.pieces[0].time().u(times[k])) - pts[k]).norm(), 1e-9 * 400) << k;
  }
}
