// Speed targets of the steady-state analysis (issue: <= 1 us median for one full solve).
#include <benchmark/benchmark.h>

#include "trackdyn/models/steady/skid_steer.hpp"
#include "trackdyn/io/files.hpp"

using namespace trackdyn;

static Vehicle cvrt() { return load_vehicle(TRACKDYN_EXAMPLES_DIR "/vehicles/cvrt.yaml"); }

// One full solve: operating condition, both betas, forces, torques, radius, speeds, slip factor, power.
static void BM_SteadySolveFull(benchmark::State& state) {
  const Vehicle v = cvrt();
  const Terrain t = default_hard_ground();
  steady::SteadyCase c;
  c.steer_ratio = 2.0;
  c.speed_mps = 3.0;
  c.gradient_deg = static_cast<double>(state.range(0)) / 10.0;
  const steady::Model model(v, t);
  for (auto _ : state) {
    auto r = model.solve(c);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_SteadySolveFull)->Arg(0)->Arg(50)->Arg(150);

// Building the model: validation of vehicle and terrain, C/L and its steering limit.
static void BM_SteadyModelSetup(benchmark::State& state) {
  const Vehicle v = cvrt();
  const Terrain t = default_hard_ground();
  for (auto _ : state) {
    steady::Model model(v, t);
    benchmark::DoNotOptimize(model);
  }
}
BENCHMARK(BM_SteadyModelSetup);

// The per-case cost inside a sweep (validation and the C/L limit done once per batch).
static void BM_SteadySweep621(benchmark::State& state) {
  const Vehicle v = cvrt();
  const Terrain t = default_hard_ground();
  std::vector<steady::SteadyCase> cases;
  for (int i = 0; i <= 620; ++i) {
    steady::SteadyCase c;
    c.steer_ratio = 1.3 + 0.01 * i;
    c.gradient_deg = 3.0;
    cases.push_back(c);
  }
  const steady::Model model(v, t);
  for (auto _ : state) {
    auto r = model.solve_batch(cases);
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(state.iterations() * 621);
}
BENCHMARK(BM_SteadySweep621);

static void BM_TrackPair(benchmark::State& state) {
  const double xe = static_cast<double>(state.range(0)) / 100.0;
  const double lim = steady::operating_condition_limit(0.655);
  for (auto _ : state) benchmark::DoNotOptimize(steady::solve_track_pair(0.655, xe, lim));
}
BENCHMARK(BM_TrackPair)->Arg(0)->Arg(50)->Arg(120);

static void BM_SlipRadiusInverse(benchmark::State& state) {
  double x = 0.01;
  for (auto _ : state) {
    benchmark::DoNotOptimize(steady::slip_radius(x));
    x = x > 0.98 ? 0.01 : x + 0.0137;
  }
}
BENCHMARK(BM_SlipRadiusInverse);
