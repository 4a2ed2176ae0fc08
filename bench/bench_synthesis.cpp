// Planar four-bar synthesis time against the number of key positions n (issue 18): the dyads
// alone (the n x 8 SVD, the conic intersection, the line fits) and the whole synthesis (every
// pair of dyads evaluated: position analysis at each key, 2048-sample circuit analysis, defects).
// Keys: the crank-rocker of tests/synthesis/known_linkages.hpp over crank angles 0.3..4.5 rad,
// with noise 0.12 px / 1e-3 rad (so n > 5 is a real least-squares fit). One core.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "dqm/synthesis/planar.hpp"
#include "dqm/synthesis/spherical.hpp"
#include "synthesis/known_linkages.hpp"
#include "synthesis/known_spherical.hpp"

using namespace dqm::synthesis;

namespace {

std::vector<PlanarPose> keys(std::size_t n) {
  const test::Known4R k = test::crankRocker();
  std::mt19937_64 rng(1);
  std::normal_distribution<double> nd(0, 1);
  std::vector<PlanarPose> out;
  for (std::size_t i = 0; i < n; ++i) {
    PlanarPose p = *k.at(0.3 + 4.2 * double(i) / double(n - 1), 1);
    if (n > 5) {
      p.theta += 1e-3 * nd(rng);
      p.d += 0.12 * Vec2(nd(rng), nd(rng));
    }
    out.push_back(p);
  }
  return out;
}

void BM_Dyads(benchmark::State& state) {
  const auto k = keys(std::size_t(state.range(0)));
  std::size_t found = 0;
  for (auto _ : state) {
    const auto d = synthesizeDyads(k);
    found = d.size();
    benchmark::DoNotOptimize(d.data());
  }
  state.counters["dyads"] = double(found);
}

void BM_Synthesize(benchmark::State& state) {
  const auto k = keys(std::size_t(state.range(0)));
  std::size_t cands = 0;
  double best = 0;
  for (auto _ : state) {
    const auto r = synthesize(k);
    cands = r.candidates.size();
    best = r.candidates.empty() ? -1 : r.candidates.front().max_residual;
    benchmark::DoNotOptimize(r.candidates.data());
  }
  state.counters["candidates"] = double(cands);
  state.counters["best_max_residual_px"] = best;
}

}  // namespace

BENCHMARK(BM_Dyads)->Arg(5)->Arg(8)->Arg(16)->Arg(32)->Arg(64)->Arg(128)->Arg(1024)->Unit(
    benchmark::kMicrosecond);
BENCHMARK(BM_Synthesize)
    ->Arg(5)
    ->Arg(8)
    ->Arg(16)
    ->Arg(32)
    ->Arg(64)
    ->Arg(128)
    ->Unit(benchmark::kMillisecond);

// Spherical four-bars (issue 18 item 3): the rotations of the spherical crank-rocker of
// tests/synthesis/known_spherical.hpp (ground 60, crank 20, coupler 50, follower 45 deg) over
// crank angles 0.3..5.3 rad, with noise 1e-3 rad (a rotation vector per key) for n > 5.
namespace {

std::vector<dqm::Mat3> sphericalKeys(std::size_t n) {
  const test::KnownSpherical k = test::sphericalCrankRocker();
  const dqm::Mat3 G = test::axisAngle(dqm::Vec3(0.3, -0.5, 0.8), 0.9);
  const dqm::Mat3 H = test::axisAngle(dqm::Vec3(-0.7, 0.2, 0.4), 1.3);
  std::mt19937_64 rng(2);
  std::normal_distribution<double> nd(0, 1e-3);
  std::vector<dqm::Mat3> out;
  for (std::size_t i = 0; i < n; ++i) {
    dqm::Mat3 R = *k.key(0.3 + 5.0 * double(i) / double(n - 1), 1, 0.3, G, H);
    if (n > 5) {
      const dqm::Vec3 w(nd(rng), nd(rng), nd(rng));
      R = test::axisAngle(w, w.norm()) * R;
    }
    out.push_back(R);
  }
  return out;
}

void BM_SphericalDyads(benchmark::State& state) {
  const auto k = sphericalKeys(std::size_t(state.range(0)));
  std::size_t found = 0;
  for (auto _ : state) {
    const auto d = synthesizeSphericalDyads(k);
    found = d.size();
    benchmark::DoNotOptimize(d.data());
  }
  state.counters["dyads"] = double(found);
}

void BM_SphericalSynthesize(benchmark::State& state) {
  const auto k = sphericalKeys(std::size_t(state.range(0)));
  std::size_t cands = 0;
  double best = 0;
  for (auto _ : state) {
    const auto r = synthesizeSpherical(k);
    cands = r.candidates.size();
    best = r.candidates.empty() ? -1 : r.candidates.front().max_residual;
    benchmark::DoNotOptimize(r.candidates.data());
  }
  state.counters["candidates"] = double(cands);
  state.counters["best_max_residual_deg"] = best * 180 / 3.141592653589793;
}

}  // namespace

BENCHMARK(BM_SphericalDyads)->Arg(5)->Arg(8)->Arg(32)->Arg(128)->Arg(1024)->Unit(
    benchmark::kMicrosecond);
BENCHMARK(BM_SphericalSynthesize)->Arg(5)->Arg(8)->Arg(32)->Arg(128)->Unit(benchmark::kMillisecond);
