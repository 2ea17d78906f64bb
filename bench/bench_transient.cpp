// Speed of the transient model (issue targets: 10 s kb = 1.3 brake turn <= 2 ms CPU with output off;
// cost linear in simulated time and in road-wheel count).
#include <benchmark/benchmark.h>

#include "trackdyn/dynamics/scenario.hpp"

using namespace trackdyn;

namespace {
dynamics::PreparedRun& brake_turn() {
  static dynamics::PreparedRun run = dynamics::prepare_run(TRACKDYN_EXAMPLES_DIR "/scenarios/brake_turn_kb1.3.yaml");
  return run;
}
}  // namespace

// The whole 10 s manoeuvre, output off (calibration done once, outside the loop).
static void BM_BrakeTurn10s(benchmark::State& state) {
  auto& run = brake_turn();
  auto opt = run.options;
  opt.output_interval_s = 0.0;
  opt.duration_s = static_cast<double>(state.range(0));
  for (auto _ : state) {
    auto res = dynamics::simulate(run.model, *run.drive, opt);
    benchmark::DoNotOptimize(res);
    state.counters["steps"] = static_cast<double>(res.steps);
    state.counters["rhs"] = static_cast<double>(res.rhs_evaluations);
  }
}
BENCHMARK(BM_BrakeTurn10s)->Arg(10)->Arg(20)->Arg(40)->Unit(benchmark::kMillisecond);

// Road-wheel count: the same manoeuvre with n wheels per track.
static void BM_BrakeTurnWheels(benchmark::State& state) {
  const auto run = dynamics::prepare_run(TRACKDYN_EXAMPLES_DIR "/scenarios/brake_turn_kb1.3.yaml",
                                         {"vehicle.track.road_wheels.count=" + std::to_string(state.range(0))});
  const auto& model = run.model;
  auto opt = run.options;
  opt.output_interval_s = 0.0;
  for (auto _ : state) {
    auto res = dynamics::simulate(model, *run.drive, opt);
    benchmark::DoNotOptimize(res);
    state.counters["rhs"] = static_cast<double>(res.rhs_evaluations);
  }
}
BENCHMARK(BM_BrakeTurnWheels)->Arg(6)->Arg(12)->Arg(24)->Unit(benchmark::kMillisecond);

// One evaluation of the hull equations (both track modules, load transfer).
static void BM_HullEvaluation(benchmark::State& state) {
  auto& run = brake_turn();
  dynamics::HullState h;
  h.u_mps = 4.0;
  h.v_mps = -0.2;
  h.yaw_rate_radps = 0.7;
  for (auto _ : state) benchmark::DoNotOptimize(dynamics::evaluate_hull(run.model, h, {2.9, 4.6}));
}
BENCHMARK(BM_HullEvaluation);
