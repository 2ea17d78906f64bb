// Overhead of the C interface (docs/cosimulation.md): one force-element call through td_contact_evaluate
// against the same contact model called from C++ (ContactModel::evaluate, and the track module's own
// function), and the brake turn stepped in 1 ms steps through td_model_advance_to and through the FMU's
// fmi2DoStep (loaded with dlopen, as an importer does) against sim::Simulator::advance_to.
// Target: the C call <= 1.2x the C++ call (median of interleaved repetitions):
//   build/bench/bench_capi --benchmark_repetitions=10 --benchmark_enable_random_interleaving=true
//                          --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <dlfcn.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "../capi/fmi2.h"
#include "fmu_command.hpp"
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
void fmu_log(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...) {}

void BM_BrakeTurnStepsFmu(benchmark::State& state) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("trackdyn_bench_fmu_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const auto prep = analysis::prepare_scenario(kExamples + "scenarios/brake_turn_kb1.4.yaml");
  const std::string guid = cli::stage_fmu(prep, "bench", cli::fmu_binary(), dir);
  void* lib = dlopen((dir / "binaries/linux64/bench.so").c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!lib) {
    state.SkipWithError("dlopen failed");
    return;
  }
  auto* instantiate = reinterpret_cast<fmi2InstantiateTYPE*>(dlsym(lib, "fmi2Instantiate"));
  auto* enter = reinterpret_cast<fmi2EnterInitializationModeTYPE*>(dlsym(lib, "fmi2EnterInitializationMode"));
  auto* exit_init = reinterpret_cast<fmi2ExitInitializationModeTYPE*>(dlsym(lib, "fmi2ExitInitializationMode"));
  auto* reset = reinterpret_cast<fmi2ResetTYPE*>(dlsym(lib, "fmi2Reset"));
  auto* do_step = reinterpret_cast<fmi2DoStepTYPE*>(dlsym(lib, "fmi2DoStep"));
  auto* get_real = reinterpret_cast<fmi2GetRealTYPE*>(dlsym(lib, "fmi2GetReal"));
  auto* free_instance = reinterpret_cast<fmi2FreeInstanceTYPE*>(dlsym(lib, "fmi2FreeInstance"));
  const fmi2CallbackFunctions cb{fmu_log, nullptr, nullptr, nullptr, nullptr};
  const std::string resources = "file://" + (dir / "resources").string();
  fmi2Component c = instantiate("bench", fmi2CoSimulation, guid.c_str(), resources.c_str(), &cb, fmi2False, fmi2False);
  const auto yaw = static_cast<fmi2ValueReference>(prep.model->input_variables().size() +
                                                   *find_variable(prep.model->output_variables(), "yaw_rate_radps"));
  for (auto _ : state) {
    reset(c);
    enter(c);
    exit_init(c);
    double r = 0, y = 0;
    for (int k = 0; k < 1000; ++k) {
      do_step(c, k * 1e-3, 1e-3, fmi2True);
      get_real(c, &yaw, 1, &y);
      r += y;
    }
    benchmark::DoNotOptimize(r);
  }
  free_instance(c);
  dlclose(lib);
  fs::remove_all(dir);
}
BENCHMARK(BM_BrakeTurnStepsFmu)->Unit(benchmark::kMillisecond);
}  // namespace
