// Overhead of the C interface (docs/cosimulation.md): one force-element call through td_contact_evaluate
// against the same contact model called from C++ (ContactModel::evaluate, and the track module's own
// function), and a model stepped in 1 ms steps through td_model_advance_to against sim::Simulator.
// Target: the C call <= 1.2x the C++ call (median of interleaved repetitions):
//   build/bench/bench_capi --benchmark_repetitions=10 --benchmark_enable_random_interleaving=true
//                          --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <string>

#include "trackdyn/trackdyn.h"
#include "trackdyn/analysis/run.hpp"
#include "trackdyn/contact/contact_model.hpp"
#include "trackdyn/io/document.hpp"
#include "trackdyn/scenarios/planar_scenario.hpp"
#include "trackdyn/scenarios/registry.hpp"

using namespace trackdyn;

namespace {
const std::string kExamples = TRACKDYN_EXAMPLES_DIR "/";
const std::string kContact =
    "vehicle: vehicles/gerbert_olsson_1982.yaml\nterrain: terrain/gerbert_olsson_1982.yaml\ncontact: {model: track_module}\n";

// A turning, slipping, driven track: spin + slip, offset load centre, wheel lift at the front.
const contact::TrackKinematics kKin{4.0, 0.15, 0.6, 4.3};
const contact::TrackLoad kLoad{24525.0, 0.12, 8000.0};

void BM_ForceElementCpp(benchmark::State& state) {
  const auto c = dynamics::load_contact_element(io::Document::in_memory(kContact, "<bench>", kExamples));
  contact::TrackKinematics k = kKin;
  contact::TrackLoad load = kLoad;
  for (auto _ : state) {
    benchmark::DoNotOptimize(k);
    benchmark::DoNotOptimize(load);
    contact::TrackForces f = c->evaluate(k, load, {}, {});
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_ForceElementCpp);

void BM_ForceElementCApi(benchmark::State& state) {
  td_contact* c = nullptr;
  char error[512];
  if (td_contact_create(kContact.c_str(), "<bench>", kExamples.c_str(), &c, error, sizeof error) != TD_OK) {
    state.SkipWithError(error);
    return;
  }
  td_track_kinematics k{kKin.vx_mps, kKin.vy_mps, kKin.yaw_rate_radps, kKin.belt_speed_mps};
  td_track_load load{kLoad.normal_load_N, kLoad.load_centre_x_m, kLoad.tension_force_N};
  td_track_forces f{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(k);
    benchmark::DoNotOptimize(load);
    benchmark::DoNotOptimize(td_contact_evaluate(c, &k, &load, nullptr, nullptr, 0, &f));
    benchmark::DoNotOptimize(f);
  }
  td_contact_free(c);
}
BENCHMARK(BM_ForceElementCApi);

// One second of the brake turn (kb = 1.4) in 1 ms steps, reading one output after each step.
void BM_BrakeTurnStepsNative(benchmark::State& state) {
  const auto prep = analysis::prepare_scenario(kExamples + "scenarios/brake_turn_kb1.4.yaml");
  const auto yaw = *find_variable(prep.model->output_variables(), "yaw_rate_radps");
  for (auto _ : state) {
    sim::Simulator s(*prep.model, prep.setup.integrator);
    s.initialize();
    double r = 0;
    for (int k = 1; k <= 1000; ++k) {
      s.advance_to(k * 1e-3);
      r += s.outputs()[yaw];
    }
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_BrakeTurnStepsNative)->Unit(benchmark::kMillisecond);

void BM_BrakeTurnStepsCApi(benchmark::State& state) {
  td_model* m = nullptr;
  char error[512];
  if (td_model_create_from_file((kExamples + "scenarios/brake_turn_kb1.4.yaml").c_str(), nullptr, 0, &m, error,
                                sizeof error) != TD_OK) {
    state.SkipWithError(error);
    return;
  }
  size_t yaw = 0;
  td_model_find(m, TD_OUTPUT, "yaw_rate_radps", &yaw);
  for (auto _ : state) {
    td_model_reset(m);
    double r = 0, y = 0;
    for (int k = 1; k <= 1000; ++k) {
      td_model_advance_to(m, k * 1e-3);
      td_model_output(m, yaw, &y);
      r += y;
    }
    benchmark::DoNotOptimize(r);
  }
  td_model_free(m);
}
BENCHMARK(BM_BrakeTurnStepsCApi)->Unit(benchmark::kMillisecond);
}  // namespace
