// Speed targets of the track module: evaluate() with 6 road wheels <= 100 ns median, linear in n.
// Run: build/bench/bench_track_module --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <numbers>
#include <vector>

#include "trackdyn/contact/track_module.hpp"

using namespace trackdyn::contact;

namespace {

TrackModuleParams params(int n, FrictionLaw law) {
  TrackModuleParams p;
  p.contact_length_m = 1.6;
  p.wheel_x_m.resize(static_cast<std::size_t>(n));
  for (int q = 0; q < n; ++q) p.wheel_x_m[static_cast<std::size_t>(q)] = 1.6 * (static_cast<double>(q) / (n - 1) - 0.5);
  p.mu_longitudinal = 0.8;
  p.mu_lateral = 0.7;
  p.front_track_angle_rad = 20.0 * std::numbers::pi / 180.0;
  p.rear_track_angle_rad = 15.0 * std::numbers::pi / 180.0;
  p.law = law;
  p.regularisation_speed_mps = 0.01;
  validate(p);
  return p;
}

// A turning, slipping, driven track: spin + slip, offset load centre, wheel lift at the front.
void run(benchmark::State& state, FrictionLaw law, bool per_wheel) {
  const int n = static_cast<int>(state.range(0));
  const TrackModuleParams p = params(n, law);
  TrackKinematics k{4.0, 0.15, 0.6, 4.3};
  TrackLoad load{24525.0, 0.12, 8000.0};
  std::vector<WheelForce> wheels(static_cast<std::size_t>(n));
  for (auto _ : state) {
    benchmark::DoNotOptimize(k);
    benchmark::DoNotOptimize(load);
    TrackForces f = evaluate(p, k, load, per_wheel ? wheels.data() : nullptr);
    benchmark::DoNotOptimize(f);
  }
  state.SetComplexityN(n);
}

void BM_TrackModuleEvaluate(benchmark::State& state) { run(state, FrictionLaw::LinearSaturated, false); }
void BM_TrackModuleEvaluateSmooth(benchmark::State& state) { run(state, FrictionLaw::Smooth, false); }
void BM_TrackModuleEvaluatePerWheel(benchmark::State& state) { run(state, FrictionLaw::LinearSaturated, true); }

// Worst case for the load distribution: centre beyond eq. 3.1 validity (rear wheels lift off, refit)
// and a lift larger than the front wheel can give (limited by the centre, second fit).
void BM_TrackModuleEvaluateLiftOff(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const TrackModuleParams p = params(n, FrictionLaw::LinearSaturated);
  TrackKinematics k{4.0, 0.15, 0.6, 4.3};
  TrackLoad load{24525.0, 0.55, 1e5};
  for (auto _ : state) {
    benchmark::DoNotOptimize(k);
    benchmark::DoNotOptimize(load);
    TrackForces f = evaluate(p, k, load);
    benchmark::DoNotOptimize(f);
  }
  state.SetComplexityN(n);
}

void BM_TrackModuleDistribute(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const TrackModuleParams p = params(n, FrictionLaw::LinearSaturated);
  TrackLoad load{24525.0, 0.12, 8000.0};
  std::vector<double> N(static_cast<std::size_t>(n));
  for (auto _ : state) {
    benchmark::DoNotOptimize(load);
    LoadStatus s = distribute_normal_load(p, load, N.data());
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(N.data());
  }
  state.SetComplexityN(n);
}

}  // namespace

BENCHMARK(BM_TrackModuleEvaluate)->Arg(6)->Arg(12)->Arg(24)->Complexity(benchmark::oN);
BENCHMARK(BM_TrackModuleEvaluateSmooth)->Arg(6)->Arg(12)->Arg(24)->Complexity(benchmark::oN);
BENCHMARK(BM_TrackModuleEvaluatePerWheel)->Arg(6)->Arg(12)->Arg(24)->Complexity(benchmark::oN);
BENCHMARK(BM_TrackModuleEvaluateLiftOff)->Arg(6)->Arg(12)->Arg(24)->Complexity(benchmark::oN);
BENCHMARK(BM_TrackModuleDistribute)->Arg(6)->Arg(12)->Arg(24)->Complexity(benchmark::oN);
