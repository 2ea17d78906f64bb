// Speed of the soft-terrain ride model (issue target: 20 s at 60 km/h on a grade E road with the
// Li & Tang 2015 Table 1 vehicle <= 100 ms CPU, single thread, output off; cost linear in simulated
// distance: 10 / 20 / 40 s). The model (road synthesis, static equilibrium) is built outside the loop;
// BM_RideBuild measures that part.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "trackdyn/scenarios/ride_scenario.hpp"

using namespace trackdyn;

namespace {
const std::string kScenario = TRACKDYN_EXAMPLES_DIR "/scenarios/ride_grade_e_sandy_loam_60kmh.yaml";

const soft::PreparedRide& ride(long seconds) {
  static std::map<long, soft::PreparedRide> cache;
  auto it = cache.find(seconds);
  if (it == cache.end())
    it = cache.emplace(seconds, soft::prepare_ride(kScenario, {"duration_s=" + std::to_string(seconds)})).first;
  return it->second;
}
}  // namespace

// Steady 60 km/h after the 6 s STEP: simulated distance ~ 16.75 m/s x (t - 3 s).
static void BM_RideGradeE(benchmark::State& state) {
  const auto& p = ride(state.range(0));
  auto opt = p.options;
  opt.output_interval_s = 0.0;
  for (auto _ : state) {
    auto res = sim::simulate(*p.model, opt);
    benchmark::DoNotOptimize(res);
    state.counters["steps"] = static_cast<double>(res.stats.steps);
    state.counters["rhs"] = static_cast<double>(res.stats.rhs_evaluations);
    state.counters["distance_m"] = res.final_state.size() > 4 ? res.final_state[4] : 0.0;
  }
}
BENCHMARK(BM_RideGradeE)->Arg(10)->Arg(20)->Arg(40)->Arg(80)->Unit(benchmark::kMillisecond);

// Building the model: ISO 8608 synthesis on the terrain grid + static equilibrium.
static void BM_RideBuild(benchmark::State& state) {
  for (auto _ : state) {
    auto p = soft::prepare_ride(kScenario, {"duration_s=20"});
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_RideBuild)->Unit(benchmark::kMillisecond);
