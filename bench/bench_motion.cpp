// Motion engine throughput (design §6): evaluated poses per second for cubic B-spline, Bézier (n = 8)
// and screw motions, sequential and random parameters, homogeneous 8-vector and with conversion to
// (R, d); global interpolation of 1 000 / 10 000 / 100 000 poses; least-squares fit of 100 000.
// items_per_second is poses/s (one core).
//
// Interpolation and fitting touch ~15 MB of fresh memory per 100 000 poses; on this VM a first
// touch page fault is expensive, so they run twice: "cold" (default malloc: glibc returns the
// big blocks to the kernel after each call, every call faults its pages in again, as a one-off
// call in the app does) and "warm" (after mallopt keeps freed memory in the process, which times
// the algorithm itself). Warm runs are registered last, because mallopt is process-wide.
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <cmath>
#include <random>
#include <vector>

#include "common/random_poses.hpp"
#include "dqm/motion/motion.hpp"

using namespace dqm;
using namespace dqm::motion;

namespace {

constexpr std::size_t kSamples = 100000;  // poses per benchmark iteration

std::vector<DualQuaternion> keys(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<DualQuaternion> k(n);
  for (auto& q : k) q = test::randomPose(rng, 300.0);
  alignSigns(k);
  return k;
}

// A smooth captured-like motion (for interpolation and fitting).
std::vector<DualQuaternion> smooth(std::size_t n) {
  std::vector<DualQuaternion> v(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double s = 6.0 * double(k) / double(n);
    const Quaternion q = quatFromAxisAngle(Vec3(std::sin(s), 1.0, 0.3 * std::cos(2 * s)), 1.5 * s);
    v[k] = dualQuatFromRotationTranslation(q, Vec3(200 * std::cos(s), 150 * std::sin(2 * s), 40 * s));
  }
  alignSigns(v);
  return v;
}

std::vector<double> randomParams(std::size_t n) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> v(n);
  for (auto& x : v) x = u(rng);
  return v;
}

Curve<DualQuaternion> curveOf(const std::string& kind) {
  if (kind == "bspline") return Curve<DualQuaternion>::clampedBSpline(keys(64, 1), 3);
  if (kind == "bezier") return Curve<DualQuaternion>::bezier(keys(8, 2));
  return Curve<DualQuaternion>::screw(keys(64, 3));
}

void sequential(benchmark::State& state, const std::string& kind) {
  const auto c = curveOf(kind);
  std::vector<DualQuaternion> out(kSamples);
  for (auto _ : state) {
    c.sampleInto(out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(kSamples));
}

void sequentialRigid(benchmark::State& state, const std::string& kind) {
  const auto c = curveOf(kind);
  std::vector<RigidTransform> out(kSamples);
  for (auto _ : state) {
    SequentialEvaluator<DualQuaternion> ev(c);
    const double inv = 1.0 / double(kSamples - 1);
    for (std::size_t k = 0; k < kSamples; ++k)
      out[k] = rigidFromDualQuat(ev.eval(std::min(1.0, double(k) * inv)));  // math (2.13), (2.8)
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(kSamples));
}

void randomAccess(benchmark::State& state, const std::string& kind) {
  const auto c = curveOf(kind);
  const auto us = randomParams(kSamples);
  std::vector<DualQuaternion> out(kSamples);
  for (auto _ : state) {
    for (std::size_t k = 0; k < kSamples; ++k) out[k] = c.evaluate(us[k]);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(kSamples));
}

void randomRigid(benchmark::State& state, const std::string& kind) {
  const auto c = curveOf(kind);
  const auto us = randomParams(kSamples);
  std::vector<RigidTransform> out(kSamples);
  for (auto _ : state) {
    for (std::size_t k = 0; k < kSamples; ++k) out[k] = rigidFromDualQuat(c.evaluate(us[k]));
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(kSamples));
}

void BM_BSplineCubic3D_Sequential(benchmark::State& state) {
  std::vector<Vec3> pts;
  for (const auto& q : keys(64, 4)) pts.push_back(q.dual.vec());
  const auto c = Curve<Vec3>::clampedBSpline(pts, 3);
  std::vector<Vec3> out(kSamples);
  for (auto _ : state) {
    c.sampleInto(out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(kSamples));
}

void keepFreedMemory() {
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

void interpolateBench(benchmark::State& state, Parametrization param) {
  const auto data = smooth(std::size_t(state.range(0)));
  MotionSpec spec;
  spec.method = Method::kInterpolate;
  spec.degree = 3;
  spec.param = param;
  spec.align_signs = false;  // already aligned
  bool fallback = false;
  for (auto _ : state) {
    const Motion m = designMotion(data, spec);
    fallback = m.info().uniform_knots_fallback;
    benchmark::DoNotOptimize(m.controlPoints().data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["knots_fallback"] = fallback ? 1 : 0;
}

void interpolateWarm(benchmark::State& state, Parametrization param) {
  keepFreedMemory();
  interpolateBench(state, param);
}

void fitWarm(benchmark::State& state, bool byTolerance);

void fitBench(benchmark::State& state, bool byTolerance) {
  const auto data = smooth(100000);
  MotionSpec spec;
  spec.method = Method::kFit;
  spec.degree = 3;
  spec.param = Parametrization::kCentripetal;
  spec.align_signs = false;
  if (byTolerance)
    spec.fit_tolerance = 1e-4;
  else
    spec.fit_controls = std::size_t(state.range(0));
  std::size_t controls = 0;
  double err = 0;
  for (auto _ : state) {
    const Motion m = designMotion(data, spec);
    controls = m.controlPoints().size();
    err = m.info().fit_max_error;
    benchmark::DoNotOptimize(m.controlPoints().data());
  }
  state.SetItemsProcessed(state.iterations() * 100000);
  state.counters["controls"] = double(controls);
  state.counters["max_error"] = err;
}

void fitWarm(benchmark::State& state, bool byTolerance) {
  keepFreedMemory();
  fitBench(state, byTolerance);
}

}  // namespace

BENCHMARK_CAPTURE(sequential, bspline_cubic_8d, std::string("bspline"));
BENCHMARK_CAPTURE(sequentialRigid, bspline_cubic_8d_to_Rd, std::string("bspline"));
BENCHMARK_CAPTURE(randomAccess, bspline_cubic_8d, std::string("bspline"));
BENCHMARK_CAPTURE(randomRigid, bspline_cubic_8d_to_Rd, std::string("bspline"));
BENCHMARK(BM_BSplineCubic3D_Sequential);
BENCHMARK_CAPTURE(sequential, bezier_n8, std::string("bezier"));
BENCHMARK_CAPTURE(sequentialRigid, bezier_n8_to_Rd, std::string("bezier"));
BENCHMARK_CAPTURE(randomAccess, bezier_n8, std::string("bezier"));
BENCHMARK_CAPTURE(randomRigid, bezier_n8_to_Rd, std::string("bezier"));
BENCHMARK_CAPTURE(sequential, screw, std::string("screw"));
BENCHMARK_CAPTURE(sequentialRigid, screw_to_Rd, std::string("screw"));
BENCHMARK_CAPTURE(randomAccess, screw, std::string("screw"));
BENCHMARK_CAPTURE(randomRigid, screw_to_Rd, std::string("screw"));
BENCHMARK_CAPTURE(interpolateBench, uniform, Parametrization::kUniform)
    ->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(interpolateBench, chord, Parametrization::kChord)
    ->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(interpolateBench, centripetal, Parametrization::kCentripetal)
    ->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(fitBench, controls, false)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(fitBench, tolerance_1e-4, true)->Unit(benchmark::kMillisecond);
// warm memory (see the header comment): keep these last
BENCHMARK_CAPTURE(interpolateWarm, uniform, Parametrization::kUniform)
    ->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(interpolateWarm, chord, Parametrization::kChord)
    ->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(interpolateWarm, centripetal, Parametrization::kCentripetal)
    ->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(fitWarm, controls, false)->Arg(1000)->Unit(benchmark::kMillisecond);
