// Speed of the shear_cells contact model (issue targets: contact evaluate linear in the cell count;
// 10 s step steer with 2 tracks x >= 30 shoes x 4 cells <= 50 ms CPU; the M113 10 s run, 5 s straight
// and 5 s turning at sprocket speeds 12.875 / 1.872 rad/s, <= 50 ms). docs/shear_cells.md.
#include <benchmark/benchmark.h>

#include <optional>
#include <vector>

#include "trackdyn/contact/shear_cells.hpp"
#include "trackdyn/driveline/prescribed.hpp"
#include "trackdyn/models/planar/simulation.hpp"
#include "trackdyn/io/files.hpp"
#include "bench_common.hpp"

using namespace trackdyn;
using namespace trackdyn::contact;

namespace {

using bench::belts;
using bench::m113;
using bench::step;

dynamics::PlanarVehicle planar(const Vehicle& v, const ShearCellsParams& p, dynamics::LoadTransfer lt) {
  const dynamics::ContactFactory f = [&v, p](const TrackModuleParams& g) { return make_shear_cells_contact(g, v, p); };
  return dynamics::make_planar_vehicle(v, bench::m113_ground(), {}, lt, FrictionLaw::LinearSaturated, 0.01, {}, f);
}

}  // namespace

// One contact evaluation (forces + state derivatives) of an M113 track, cells = 18 shoes x along x 2.
static void BM_ShearCellsEvaluate(benchmark::State& state) {
  const Vehicle v = m113();
  ShearCellsParams p;
  p.cells_along = static_cast<int>(state.range(0));
  p.cells_across = 2;
  const auto c = make_shear_cells_contact(make_track_module_params(v, bench::m113_ground()), v, p);
  std::vector<double> x(c->state_size(), 0.2), dx(c->state_size());
  const TrackKinematics k{3.0, 0.1, 0.4, 3.2};
  const TrackLoad load{55000.0, 0.05, 2000.0};
  for (auto _ : state) {
    benchmark::DoNotOptimize(c->evaluate(k, load, x, dx));
    benchmark::DoNotOptimize(dx.data());
  }
  state.counters["cells"] = static_cast<double>(x.size() / 2);
  state.SetComplexityN(static_cast<benchmark::IterationCount>(x.size() / 2));
}
BENCHMARK(BM_ShearCellsEvaluate)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Complexity(benchmark::oN);

// 10 s step steer at 5 / 10 / 15 m/s: straight running, at 1 s the belts step to V -+ dV.
// Grid: M113-sized track with 31 shoes (pitch 0.091 m) x 4 cells (1 along x 4 across) per track.
static void BM_StepSteer10s(benchmark::State& state) {
  Vehicle v = m113();
  v.track.running_gear->shoe_pitch_m = 0.091;
  ShearCellsParams p;
  p.cells_along = 1;
  p.cells_across = 4;
  const auto lt = state.range(1) ? dynamics::LoadTransfer::QuasiStatic : dynamics::LoadTransfer::None;
  const auto model = planar(v, p, lt);
  const double V = static_cast<double>(state.range(0));
  // Belt-speed step sized for ~3 m/s^2 kinematic lateral acceleration: dV = a B / V on the two belts.
  const double dV = 0.5 * 3.0 * v.track.gauge_m / V;
  const auto drive = belts(step(V, V - dV, 1.0), step(V, V + dV, 1.0));
  dynamics::SimulationOptions o;
  o.duration_s = 10.0;
  o.output_interval_s = 0.0;
  o.initial.u_mps = V;
  dynamics::SimulationResult res;
  for (auto _ : state) {
    res = dynamics::simulate(model, drive, o);
    benchmark::DoNotOptimize(res);
  }
  state.counters["shoes"] = static_cast<double>(model.contact->state_size() / 8);
  state.counters["steps"] = static_cast<double>(res.steps);
  state.counters["rhs"] = static_cast<double>(res.rhs_evaluations);
  if (res.status != dynamics::SimStatus::Completed) state.SkipWithError(res.message.c_str());
}
// Second argument: 1 = quasi-static load transfer (its passes share one sweep over the cells per track), 0 = none.
BENCHMARK(BM_StepSteer10s)->ArgsProduct({{5, 10, 15}, {1, 0}})->Unit(benchmark::kMillisecond);

// The M113 10 s run: 5 s straight at 12.875 rad/s on both sprockets, then 5 s with the inner (left)
// sprocket at 1.872 rad/s. Bundled M113 grid: 18 shoes x 2 cells (1 along x 2 across, the default).
static void BM_M113StraightThenTurn10s(benchmark::State& state) {
  const Vehicle v = m113();
  ShearCellsParams p;
  p.cells_along = static_cast<int>(state.range(0));
  const auto lt = state.range(1) ? dynamics::LoadTransfer::QuasiStatic : dynamics::LoadTransfer::None;
  const auto model = planar(v, p, lt);
  const double r = 0.249;
  const auto drive = belts(step(12.875 * r, 1.872 * r, 5.0), driveline::Schedule::constant(12.875 * r));
  dynamics::SimulationOptions o;
  o.duration_s = 10.0;
  o.output_interval_s = 0.0;
  o.initial.u_mps = 12.875 * r;
  dynamics::SimulationResult res;
  for (auto _ : state) {
    res = dynamics::simulate(model, drive, o);
    benchmark::DoNotOptimize(res);
  }
  state.counters["cells"] = static_cast<double>(model.contact->state_size() / 2);
  state.counters["steps"] = static_cast<double>(res.steps);
  state.counters["rhs"] = static_cast<double>(res.rhs_evaluations);
  if (res.status != dynamics::SimStatus::Completed) state.SkipWithError(res.message.c_str());
}
BENCHMARK(BM_M113StraightThenTurn10s)->ArgsProduct({{1, 2}, {1, 0}})->Unit(benchmark::kMillisecond);
