// Speed of `trackdyn sweep` (issue targets: 10 000 brake turns (kb x speed x CoG height) <= 5 s wall on
// 2 cores; parallel efficiency >= 90 % from 1 to 2 threads). Cases of bench/sweep_10000.yaml: the
// Gerbert & Olsson brake turn with quasi-static load transfer, torques from the 4 m/s stationary circle.
#include <benchmark/benchmark.h>

#include <time.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "trackdyn/analysis/sweep.hpp"
#include "trackdyn/driveline/cletrac.hpp"
#include "trackdyn/scenarios/planar_scenario.hpp"
#include "trackdyn/models/planar/stationary.hpp"
#include "trackdyn/io/cache.hpp"
#include "trackdyn/io/yaml.hpp"

using namespace trackdyn;

namespace {
const std::string kBrakeTurn = TRACKDYN_EXAMPLES_DIR "/scenarios/brake_turn_kb1.4.yaml";

// A grid study of 10 brake factors x 10 speeds x 2 CoG heights over the brake turn (the ranges of
// bench/sweep_10000.yaml), with `load_transfer` as given; written once.
const analysis::SweepPlan& plan(const std::string& load_transfer) {
  static std::map<std::string, analysis::SweepPlan> plans;
  auto it = plans.find(load_transfer);
  if (it != plans.end()) return it->second;
  const std::string file = "/tmp/trackdyn_bench_sweep_" + load_transfer + ".yaml";
  std::ofstream(file) << "scenario: " << kBrakeTurn << "\nset: [\"load_transfer=" << load_transfer << "\"]\nparameters:\n"
                      << "  - {path: drive.cletrac.brake_factor, from: 1.2, to: 2.16, count: 10}\n"
                      << "  - {path: initial.speed_mps, from: 2.5, to: 7.0, step: 0.5}\n"
                      << "  - {path: vehicle.cog.height_m, values: [0.6, 1.0]}\n";
  return plans.emplace(load_transfer, analysis::plan_sweep(file)).first->second;
}
const char* kLoadTransfer[] = {"none", "quasi_static"};
}  // namespace

// One case, prepared and run: YAML from the cache, stationary circle, 10 s brake turn with the summary
// sampled every 10 ms (the time split is in the counters).
static void BM_SweepCase(benchmark::State& state) {
  const auto& p = plan(kLoadTransfer[state.range(0)]);
  state.SetLabel(kLoadTransfer[state.range(0)]);
  const io::CacheScope cache;
  std::size_t i = 0;
  double prepare = 0.0, simulate = 0.0, n = 0.0;
  for (auto _ : state) {
    const auto r = analysis::run_case(p, i);
    benchmark::DoNotOptimize(r);
    prepare += r.prepare_s;
    simulate += r.simulate_s;
    n += 1.0;
    i = (i + 37) % p.cases.size();
  }
  state.counters["prepare_ms"] = 1e3 * prepare / n;
  state.counters["simulate_ms"] = 1e3 * simulate / n;
}
BENCHMARK(BM_SweepCase)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Preparing one case only (what a case costs before its simulation), YAML cached.
static void BM_SweepPrepare(benchmark::State& state) {
  const io::CacheScope cache;
  const auto& planar = analysis::model_entry("planar");
  for (auto _ : state) {
    auto prep = analysis::prepare_scenario(planar, kBrakeTurn, {"load_transfer=quasi_static", "drive.cletrac.brake_factor=1.5",
                                                                "initial.speed_mps=5", "vehicle.cog.height_m=0.8"});
    benchmark::DoNotOptimize(prep);
  }
}
BENCHMARK(BM_SweepPrepare)->Unit(benchmark::kMicrosecond);

// The stationary-circle calibration inside each brake-turn case (Newton solve of the circle).
static void BM_SweepCalibration(benchmark::State& state) {
  const auto run = dynamics::prepare_run(kBrakeTurn, {"load_transfer=quasi_static", "vehicle.cog.height_m=0.8"});
  const auto* cletrac = run.scenario.drive.as<driveline::CletracParams>();
  if (!cletrac) {
    state.SkipWithError("the brake turn has no Cletrac drive");
    return;
  }
  const driveline::CletracDrive probe(*cletrac, run.model.track.drive_wheel_radius_m);
  const double U = probe.locked_speed_ratio();
  for (auto _ : state) {
    auto c = dynamics::solve_stationary_circle(run.model, 4.0, U, true, run.scenario.stability.max_side_slip_deg);
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_SweepCalibration)->Unit(benchmark::kMicrosecond);

// 200 cases on 1 and 2 threads (wall time: parallel efficiency = t1 / (2 t2)).
static void BM_Sweep200(benchmark::State& state) {
  const auto& p = plan("quasi_static");
  for (auto _ : state) {
    auto r = analysis::run_sweep(p, static_cast<unsigned>(state.range(0)));
    benchmark::DoNotOptimize(r);
  }
  state.counters["cases_per_s"] = benchmark::Counter(static_cast<double>(p.cases.size()) * static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Sweep200)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

// Issue 19 item 4: the spin-out map (examples/studies/spin_out_map.yaml: kb 1.1-2.0 x 3-8 m/s, 110 brake
// turns) on one thread with integrator.method dopri5 (0: before, where the slipping kb = 1.1 cases take
// ~75 000 right-hand sides each) and auto (1: after). Counters: the distribution of the per-case cost
// (median, 99th percentile, max) in right-hand sides and in CPU time per case (prepared and run), and
// max / median.
static void BM_SpinOutMapCaseCosts(benchmark::State& state) {
  static const char* kMethod[] = {"dopri5", "auto"};
  const auto p = analysis::plan_sweep(TRACKDYN_EXAMPLES_DIR "/studies/spin_out_map.yaml",
                                      {std::string("integrator.method=") + kMethod[state.range(0)]});
  state.SetLabel(kMethod[state.range(0)]);
  // Per case: the thread's CPU time of run_case (wall time on a shared machine is mostly other work).
  auto cpu_s = [] {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  };
  const io::CacheScope cache;
  std::vector<double> rhs, ms;
  for (auto _ : state) {
    rhs.clear();
    ms.clear();
    for (std::size_t i = 0; i < p.cases.size(); ++i) {
      const double t0 = cpu_s();
      const auto c = analysis::run_case(p, i);
      ms.push_back(1e3 * (cpu_s() - t0));
      rhs.push_back(static_cast<double>(c.stats.rhs_evaluations));
    }
  }
  auto quantile = [](std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
  };
  state.counters["rhs_median"] = quantile(rhs, 0.5);
  state.counters["rhs_p99"] = quantile(rhs, 0.99);
  state.counters["rhs_max"] = quantile(rhs, 1.0);
  state.counters["ms_median"] = quantile(ms, 0.5);
  state.counters["ms_p99"] = quantile(ms, 0.99);
  state.counters["ms_max"] = quantile(ms, 1.0);
  state.counters["ms_max_over_median"] = quantile(ms, 1.0) / quantile(ms, 0.5);
}
BENCHMARK(BM_SpinOutMapCaseCosts)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
