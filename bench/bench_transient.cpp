// Speed of the transient model (issue targets: 10 s kb = 1.3 brake turn <= 2 ms CPU with output off;
// cost linear in simulated time and in road-wheel count).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "trackdyn/scenarios/registry.hpp"
#include "trackdyn/analysis/run.hpp"
#include "trackdyn/scenarios/planar_scenario.hpp"
#include "trackdyn/io/csv_format.hpp"
#include "trackdyn/solver/simulator.hpp"
#include "trackdyn/io/files.hpp"

using namespace trackdyn;

namespace {
dynamics::PreparedRun& brake_turn() {
  static dynamics::PreparedRun run = dynamics::prepare_run(TRACKDYN_EXAMPLES_DIR "/scenarios/brake_turn_kb1.3.yaml");
  return run;
}
// The same scenario through the model-independent layer (what `trackdyn run` simulates).
const analysis::PreparedScenario& brake_turn_scenario() {
  static const auto prep = analysis::prepare_scenario(TRACKDYN_EXAMPLES_DIR "/scenarios/brake_turn_kb1.3.yaml");
  return prep;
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

// The stationary circle (4 m/s, U = 1.5, Gerbert & Olsson vehicle, no load transfer) solved directly:
// continuation from 0.5 m/s plus Newton (issue 6 item 7; the settle-and-adjust simulations it
// replaced took 1.6-2.5 ms CPU on the same shared machine, against 0.09 ms).
static void BM_StationaryCircle(benchmark::State& state) {
  const auto v = load_vehicle(TRACKDYN_EXAMPLES_DIR "/vehicles/gerbert_olsson_1982.yaml");
  const auto t = load_terrain(TRACKDYN_EXAMPLES_DIR "/terrain/gerbert_olsson_1982.yaml");
  const auto lt = state.range(0) ? dynamics::LoadTransfer::QuasiStatic : dynamics::LoadTransfer::None;
  const auto m = dynamics::make_planar_vehicle(v, t, {}, lt, contact::FrictionLaw::LinearSaturated, 0.01);
  for (auto _ : state) {
    auto c = dynamics::solve_stationary_circle(m, 4.0, 1.5, true);
    benchmark::DoNotOptimize(c);
    state.counters["evaluations"] = static_cast<double>(c.evaluations);
  }
}
BENCHMARK(BM_StationaryCircle)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The stiff case: 10 s from rest (straight running inside the regularisation band, then a steady turn),
// output off, with the explicit and the implicit method. Target: within 2x the brake turn's CPU time.
static void BM_StartFromRest10s(benchmark::State& state) {
  const bool implicit = state.range(0) == 1;
  static const auto prep = analysis::prepare_scenario(TRACKDYN_EXAMPLES_DIR "/scenarios/start_from_rest_then_turn.yaml");
  auto opt = prep.options();
  opt.output_interval_s = 0.0;
  if (!implicit) {  // the explicit method with its default options
    opt.integrator.method = sim::IntegrationMethod::Dopri5;
    opt.integrator.max_step_s = sim::IntegratorOptions{}.max_step_s;
  }
  for (auto _ : state) {
    auto res = sim::simulate(*prep.model, opt);
    benchmark::DoNotOptimize(res);
    state.counters["steps"] = static_cast<double>(res.stats.steps);
    state.counters["rhs"] = static_cast<double>(res.stats.rhs_evaluations);
  }
  state.SetLabel(implicit ? "cvode" : "dopri5");
}
BENCHMARK(BM_StartFromRest10s)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Output cost: the kb = 1.3 run with its 100 Hz samples as CSV text, made by the writer `trackdyn run
// --out` uses (io::OutputCsv, taken in chunks whenever full()); with Arg 1 the chunks also go to a
// temporary file with fwrite, as the CLI does. Against the same run with output off (BM_BrakeTurn10s/10).
static void BM_BrakeTurn10sWithCsv(benchmark::State& state) {
  const auto& prep = brake_turn_scenario();
  const auto opt = prep.options();
  std::FILE* f = state.range(0) ? std::tmpfile() : nullptr;
  if (state.range(0) && !f) {
    state.SkipWithError("no temporary file");
    return;
  }
  io::OutputCsv table(*prep.model);
  std::size_t bytes = 0;
  auto flush = [&] {
    bytes += table.size();
    if (f) std::fwrite(table.text().data(), 1, table.size(), f);
    table.clear();
  };
  for (auto _ : state) {
    bytes = 0;
    if (f) std::rewind(f);
    auto res = sim::simulate(*prep.model, opt, [&](const sim::Sample& s) {
      table.add_row(s.t, s.y);
      if (table.full()) flush();
    });
    flush();
    benchmark::DoNotOptimize(res);
  }
  if (f) std::fclose(f);
  state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_BrakeTurn10sWithCsv)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The same run sampled at 100 Hz (model outputs evaluated at each sample), nothing formatted: the part
// of BM_BrakeTurn10sWithCsv that is output evaluation rather than text.
static void BM_BrakeTurn10sOutputsOnly(benchmark::State& state) {
  const auto& prep = brake_turn_scenario();
  const auto opt = prep.options();
  double sum = 0.0;
  for (auto _ : state) {
    auto res = sim::simulate(*prep.model, opt, [&](const sim::Sample& s) { sum += s.y[0]; });
    benchmark::DoNotOptimize(res);
  }
  benchmark::DoNotOptimize(sum);
}
BENCHMARK(BM_BrakeTurn10sOutputsOnly)->Unit(benchmark::kMillisecond);

// What `trackdyn run` simulates for the kb = 1.3 run (analysis::run_prepared: the 100 Hz samples feed
// the summary), without --out (Arg 0: only the summary's columns are computed) and with --out's CSV
// writer streaming to a temporary file (Arg 1: every column, formatted and written; Arg 2: `--columns
// x_m,y_m,heading_rad,u_mps,v_mps,yaw_rate_radps,side_slip_deg`, state outputs only). Their ratio is
// the cost of the CSV as the CLI's CPU figure measures it, without the process's set-up.
static void BM_BrakeTurn10sRun(benchmark::State& state) {
  const auto& prep = brake_turn_scenario();
  const bool csv = state.range(0) >= 1;
  std::vector<std::size_t> kept;
  if (state.range(0) == 2)
    for (const char* name : {"x_m", "y_m", "heading_rad", "u_mps", "v_mps", "yaw_rate_radps", "side_slip_deg"})
      kept.push_back(*find_variable(prep.model->output_variables(), name));
  std::FILE* f = csv ? std::tmpfile() : nullptr;
  if (csv && !f) {
    state.SkipWithError("no temporary file");
    return;
  }
  if (f) std::setvbuf(f, nullptr, _IONBF, 0);  // as the CLI: one write(2) per chunk
  io::OutputCsv table(*prep.model, kept);
  for (auto _ : state) {
    if (f) std::rewind(f);
    auto on_sample = [&](const sim::Sample& s) {
      table.add_row(s.t, s.y);
      if (table.full()) {
        std::fwrite(table.text().data(), 1, table.size(), f);
        table.clear();
      }
    };
    auto res = analysis::run_prepared(prep, csv ? sim::SampleObserver(on_sample) : sim::SampleObserver(), {}, {}, kept);
    if (f) {
      std::fwrite(table.text().data(), 1, table.size(), f);
      table.clear();
    }
    benchmark::DoNotOptimize(res);
  }
  if (f) std::fclose(f);
  state.SetLabel(!csv ? "no --out" : kept.empty() ? "--out (CSV)" : "--out --columns (7 state outputs)");
}
BENCHMARK(BM_BrakeTurn10sRun)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// One CSV number (7 significant digits): every output value of the kb = 1.3 run's 100 Hz samples
// (50 000 numbers of all the run's magnitudes, in row order), formatted one after the other;
// ns_per_value is CPU time per number.
static void BM_FormatNumber7(benchmark::State& state) {
  const auto& prep = brake_turn_scenario();
  std::vector<double> values;
  sim::simulate(*prep.model, prep.options(),
                [&](const sim::Sample& s) { values.insert(values.end(), s.y.begin(), s.y.end()); });
  std::vector<char> text(values.size() * 33);
  for (auto _ : state) {
    char* p = text.data();
    for (double v : values) {
      p = io::format_number7(v, p);
      *p++ = ',';
    }
    benchmark::DoNotOptimize(p);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * values.size()));
  state.counters["ns_per_value"] = benchmark::Counter(static_cast<double>(values.size()) * 1e-9,
                                                     benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
}
BENCHMARK(BM_FormatNumber7);
