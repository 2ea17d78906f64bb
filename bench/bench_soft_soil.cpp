// Speed of the soft_soil contact model (issue targets: a 10 s M113 soft-soil turn with 2 tracks x 31
// shoes x 4 cells and a 5 cm terrain grid <= 50 ms CPU; cost linear in cells and independent of the
// distance travelled, with bounded memory). docs/soft_soil.md.
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "trackdyn/contact/soft_soil.hpp"
#include "trackdyn/driveline/prescribed.hpp"
#include "trackdyn/io/files.hpp"
#include "trackdyn/models/planar/planar_model.hpp"
#include "trackdyn/scenarios/files.hpp"
#include "trackdyn/solver/simulator.hpp"
#include "trackdyn/terrain/rut_grid.hpp"
#include "bench_common.hpp"

using namespace trackdyn;
using namespace trackdyn::contact;

namespace {

using bench::m113;
using bench::step;

soft::Soil soil() { return soft::load_soil(TRACKDYN_EXAMPLES_DIR "/soils/sandy_loam.yaml"); }

dynamics::PlanarVehicle planar(const Vehicle& v, const SoftSoilParams& p) {
  const soft::Soil s = soil();
  const dynamics::ContactFactory f = [&v, p, s](const TrackModuleParams& g) {
    return make_soft_soil_contact(g, v, s, 9.81, p);
  };
  return dynamics::make_planar_vehicle(v, bench::m113_ground(), {}, dynamics::LoadTransfer::QuasiStatic,
                                       FrictionLaw::LinearSaturated, 0.01, {}, f);
}

std::shared_ptr<const driveline::DriveModel> belts(driveline::Schedule l, driveline::Schedule r) {
  return std::make_shared<const driveline::PrescribedSpeedsDrive>(bench::belts(std::move(l), std::move(r)));
}

struct RunFigures {
  sim::SimulationResult res;
  std::size_t tiles = 0, bytes = 0;
};

RunFigures run(const dynamics::PlanarModel& model, double duration_s) {
  RunFigures f;
  sim::Simulator s(model, {});
  s.initialize();
  s.advance_to(duration_s);
  f.res.stats = s.stats();
  if (const auto* g = dynamics::PlanarModel::terrain_memory(s.data())) {
    f.tiles = g->tiles();
    f.bytes = g->memory_bytes();
  }
  return f;
}

}  // namespace

// The M113 10 s soft-soil run on sandy loam: 5 s straight at 12.875 rad/s on both sprockets, then 5 s
// with the inner (left) sprocket at 1.872 rad/s. Grid: 31 shoes (pitch 0.091 m) x 4 cells per shoe
// (argument: cells along x cells across = 1 x 4 or 2 x 2), 5 cm terrain memory.
static void BM_SoftSoilStraightThenTurn10s(benchmark::State& state) {
  Vehicle v = m113();
  v.track.running_gear->shoe_pitch_m = 0.091;
  SoftSoilParams p;
  p.cells_along = static_cast<int>(state.range(0));
  p.cells_across = 4 / p.cells_along;
  const double r = 0.249;
  const dynamics::PlanarModel model(planar(v, p), belts(step(12.875 * r, 1.872 * r, 5.0), driveline::Schedule::constant(12.875 * r)),
                                    dynamics::HullState{0, 0, 0, 12.875 * r * 0.9, 0, 0});
  RunFigures f;
  for (auto _ : state) {
    f = run(model, 10.0);
    benchmark::DoNotOptimize(f);
  }
  state.counters["cells"] = static_cast<double>(model.vehicle().contact->state_size() / 2);
  state.counters["steps"] = static_cast<double>(f.res.stats.steps);
  state.counters["rhs"] = static_cast<double>(f.res.stats.rhs_evaluations);
  state.counters["grid_tiles"] = static_cast<double>(f.tiles);
  state.counters["grid_MiB"] = static_cast<double>(f.bytes) / (1024.0 * 1024.0);
}
BENCHMARK(BM_SoftSoilStraightThenTurn10s)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// Straight running at 3.2 m/s for 10 / 20 / 40 / 80 s (32 to 256 m): cost per simulated second and the
// terrain memory as the distance grows.
static void BM_SoftSoilStraightDistance(benchmark::State& state) {
  Vehicle v = m113();
  v.track.running_gear->shoe_pitch_m = 0.091;
  SoftSoilParams p;
  p.cells_along = 1;
  p.cells_across = 4;
  const double V = 12.875 * 0.249;
  const dynamics::PlanarModel model(planar(v, p), belts(driveline::Schedule::constant(V), driveline::Schedule::constant(V)),
                                    dynamics::HullState{0, 0, 0, 0.9 * V, 0, 0});
  const double T = static_cast<double>(state.range(0));
  RunFigures f;
  for (auto _ : state) {
    f = run(model, T);
    benchmark::DoNotOptimize(f);
  }
  state.counters["rhs"] = static_cast<double>(f.res.stats.rhs_evaluations);
  state.counters["ms_per_s"] =
      benchmark::Counter(T, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["grid_tiles"] = static_cast<double>(f.tiles);
  state.counters["grid_MiB"] = static_cast<double>(f.bytes) / (1024.0 * 1024.0);
}
BENCHMARK(BM_SoftSoilStraightDistance)->Arg(10)->Arg(20)->Arg(40)->Arg(80)->Unit(benchmark::kMillisecond);

// One contact evaluation (shear sweep + soil) of an M113 track on a pressed ground, cells = 18 shoes x
// along x 2 across: linear in the cell count.
static void BM_SoftSoilEvaluate(benchmark::State& state) {
  const Vehicle v = m113();
  SoftSoilParams p;
  p.cells_along = static_cast<int>(state.range(0));
  const auto c = make_soft_soil_contact(make_track_module_params(v, bench::m113_ground()), v, soil(), 9.81, p);
  std::vector<double> x(c->state_size(), 0.1), dx(x.size());
  soft::RutGrid ruts;
  TrackKinematics k{3.0, 0.1, 0.2, 3.2, 0.0, 0.0, 0.0, &ruts};
  const TrackLoad load{55000.0, 0.05, 0.0};
  const ContactModel::TrackStep track{k, load, x};
  std::string verdict;
  c->after_step({&track, 1}, 0.01, ruts, {&verdict, 1});
  k.vx_mps = 2.9;
  for (auto _ : state) {
    auto f = c->evaluate(k, load, x, dx);
    benchmark::DoNotOptimize(f);
  }
  state.SetComplexityN(static_cast<benchmark::IterationCount>(c->state_size() / 2));
}
BENCHMARK(BM_SoftSoilEvaluate)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Complexity(benchmark::oN);
