// Tests of the soft_soil contact model (src/contact/soft_soil.cpp, docs/soft_soil.md) and its terrain
// memory. Expected values come from closed forms (Bekker's sinkage and compaction resistance, the
// Janosi-Hanamoto traction integral of Wong's straight-running theory), from Wong's repetitive loading,
// from the shear_cells model in the hard-ground limit and from energy dissipation, never from the
// model's own output.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "trackdyn/contact/shear_cells.hpp"
#include "trackdyn/contact/soft_soil.hpp"
#include "trackdyn/core/error.hpp"
#include "trackdyn/core/variables.hpp"
#include "trackdyn/io/document.hpp"
#include "trackdyn/io/files.hpp"
#include "trackdyn/models/planar/planar_model.hpp"
#include "trackdyn/scenarios/files.hpp"
#include "trackdyn/scenarios/registry.hpp"
#include "trackdyn/solver/simulator.hpp"
#include "trackdyn/terrain/rut_grid.hpp"

using namespace trackdyn;
using namespace trackdyn::contact;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
const std::string kScenarios = TRACKDYN_EXAMPLES_DIR "/scenarios/";

// Five wheels, each carrying an equal share of the contact length: with a central load and the
// tributary spread the pressure is uniform, W / (L b). No free-span angles (no wheel lift).
TrackModuleParams uniform_geometry(double L = 3.0) {
  TrackModuleParams g;
  g.contact_length_m = L;
  for (int q = 0; q < 5; ++q) g.wheel_x_m.push_back((q + 0.5) * L / 5 - 0.5 * L);
  g.mu_longitudinal = g.mu_lateral = 0.8;
  g.drive_wheel_radius_m = 0.249;
  return g;
}

soft::Soil test_soil() {
  soft::Soil s;
  s.name = "test loam";
  s.n = 0.8;
  s.k_c = 30000.0;
  s.k_phi = 2.0e6;
  s.cohesion_Pa = 2000.0;
  s.friction_angle_deg = 30.0;
  s.shear_deformation_modulus_m = 0.025;
  s.unloading_k0_N_per_m3 = 0.0;
  s.unloading_Au_N_per_m4 = 2e10;  // a rut that springs back a little (k_u = A_u z_max)
  return s;
}

constexpr double kWidth = 0.5, kLength = 3.0;

SoftSoilContact make(const soft::Soil& s, int along = 4, int across = 2, double clearance = std::nan("")) {
  ShearCellsLayout layout;
  layout.shoe_pitch_m = 0.15;
  layout.shoe_width_m = kWidth;
  SoftSoilSetup setup;
  setup.soil = s;
  setup.static_load_N = 60000.0;
  setup.ground_clearance_m = clearance;
  SoftSoilParams p;
  p.cells_along = along;
  p.cells_across = across;
  return SoftSoilContact(uniform_geometry(kLength), layout, setup, p);
}

// Forces at the steady shear state of constant kinematics.
TrackForces steady_forces(const SoftSoilContact& c, const TrackKinematics& k, const TrackLoad& load) {
  std::vector<double> x(c.state_size(), 0.0), dx(c.state_size(), 0.0);
  c.cells().steady_state(k, x);
  return c.evaluate(k, load, x, dx);
}

double bekker_sinkage(const soft::Soil& s, double b, double p) { return std::pow(p / (s.k_c / b + s.k_phi), 1.0 / s.n); }

}  // namespace

// Wong's straight-running theory, uniform pressure p = W / (b L), slip i (j = i x from the front):
//   gross traction  F = b L (c + p tan phi) [1 - K / (i L) (1 - exp(-i L / K))]
//   compaction resistance  R_c = b (k_c / b + k_phi) z0^(n+1) / (n + 1),  z0 = (p / (k_c/b + k_phi))^(1/n)
// The shear transport (shared with shear_cells) is exact for steady uniform slip at any cell size, so
// one cell per shoe gives the traction of the closed form over a range of i L / K from 0.05 to 50.
TEST(SoftSoil, StraightRunningTractionAndCompactionMatchTheClosedForms) {
  const soft::Soil s = test_soil();
  const double W = 60000.0, Vt = 2.0, p = W / (kWidth * kLength), K = s.shear_deformation_modulus_m;
  const double tan_phi = std::tan(s.friction_angle_deg * kDeg);
  const double z0 = bekker_sinkage(s, kWidth, p);
  const double k_eq = s.k_c / kWidth + s.k_phi;
  const double Rc = kWidth * k_eq * std::pow(z0, s.n + 1.0) / (s.n + 1.0);
  for (int along : {1, 16}) {
    const SoftSoilContact c = make(s, along, 2);
    for (double i : {0.05 * K / kLength, 0.5 * K / kLength, 0.05, 0.1, 0.3, 50 * K / kLength}) {
      const TrackKinematics k{Vt * (1.0 - i), 0.0, 0.0, Vt};
      const TrackForces f = steady_forces(c, k, {W, 0.0, 0.0});
      const double F = kWidth * kLength * (s.cohesion_Pa + p * tan_phi) * (1.0 - K / (i * kLength) * (1.0 - std::exp(-i * kLength / K)));
      EXPECT_NEAR(f.longitudinal_N, F, 1e-9 * F) << "slip " << i << ", cells along " << along;
      EXPECT_NEAR(-f.motion_resistance_N, Rc, 1e-2 * Rc) << "slip " << i;
      EXPECT_NEAR(f.lateral_N, 0.0, 1e-9 * W);
      EXPECT_NEAR(f.moment_Nm, 0.0, 1e-9 * W * kLength);
      std::vector<double> x(c.state_size()), d(c.diagnostic_variables().size());
      c.cells().steady_state(k, x);
      c.diagnostics(k, {W, 0.0, f.longitudinal_N}, x, d);
      const auto col = [&](const char* name) { return d[*find_variable(c.diagnostic_variables(), name)]; };
      EXPECT_NEAR(col("sinkage_mean_m"), z0, 1e-3 * z0);
      EXPECT_NEAR(col("slip"), i, 1e-12);
      EXPECT_NEAR(col("drawbar_pull_N"), F - Rc, 1e-2 * Rc + 1e-9 * F);
    }
  }
}

TEST(SoftSoil, StaticSinkageOfTheParkedTrackIsBekkers) {
  for (const char* file : {"lete_sand.yaml", "sandy_loam.yaml", "snow_us.yaml", "clayey_soil.yaml"}) {
    const soft::Soil s = soft::load_soil(std::string(TRACKDYN_EXAMPLES_DIR) + "/soils/" + file);
    const SoftSoilContact c = make(s);
    const double W = 40000.0, p = W / (kWidth * kLength);
    std::vector<double> x(c.state_size(), 0.0), d(c.diagnostic_variables().size());
    c.diagnostics({}, {W, 0.0, 0.0}, x, d);
    const double z = d[*find_variable(c.diagnostic_variables(), "sinkage_mean_m")];
    EXPECT_NEAR(z, bekker_sinkage(s, kWidth, p), 5e-3 * z) << file;
    // At rest no resistance acts: no work is done on the soil without motion.
    std::vector<double> dx(x.size());
    const TrackForces f = c.evaluate({}, {W, 0.0, 0.0}, x, dx);
    EXPECT_EQ(f.motion_resistance_N, 0.0) << file;
  }
}

// Wong's repetitive loading: the ground a track has pressed carries the same pressure again on its
// reloading line, so a second pass of the same load sinks no deeper (and does no compaction work), a
// lighter one sinks less, a heavier one sinks beyond the rut on the virgin curve with less work than
// on virgin ground. The rut the first pass left is in the terrain memory, along the path only.
TEST(SoftSoil, SecondPassSinksLessAndTheFirstPassLeavesItsRut) {
  const soft::Soil s = test_soil();
  const SoftSoilContact c = make(s, 2, 2);
  const double W = 60000.0, V = 2.0, dt = 0.005, p = W / (kWidth * kLength);
  const double z0 = bekker_sinkage(s, kWidth, p);
  soft::RutGrid ruts(0.05);
  std::vector<double> x(c.state_size(), 0.0), dx(x.size()), d(c.diagnostic_variables().size());
  const auto col = [&](const char* name) { return d[*find_variable(c.diagnostic_variables(), name)]; };
  struct Pass {
    double resistance = 0, sinkage_max = 0;
  };
  auto drive = [&](double load, double from, double to, bool press) {
    Pass out;
    for (double X = from; X <= to; X += V * dt) {
      TrackKinematics k{0.95 * V, 0.0, 0.0, V, X, 0.0, 0.0, &ruts};
      const TrackForces f = c.evaluate(k, {load, 0.0, 0.0}, x, dx);
      c.diagnostics(k, {load, 0.0, f.longitudinal_N}, x, d);
      if (X > from + 5.0 && X < to - 5.0) {  // the track is wholly on the rut of the first pass
        out.resistance = std::max(out.resistance, -f.motion_resistance_N);
        out.sinkage_max = std::max(out.sinkage_max, col("sinkage_max_m"));
      }
      if (press) c.press(k, {load, 0.0, f.longitudinal_N}, x, dt, ruts);
    }
    return out;
  };
  const Pass first = drive(W, -10.0, 10.0, true);
  EXPECT_NEAR(first.sinkage_max, z0, 1e-3 * z0);
  // The rut: the first pass's sinkage along its path, nothing beside it.
  for (double X : {-2.0, 0.0, 3.0}) {
    EXPECT_NEAR(ruts.rut_depth(X, 0.0), z0, 2e-3 * z0) << X;  // (stored as float)
    EXPECT_EQ(ruts.rut_depth(X, 1.0), 0.0) << X;
  }
  const Pass same = drive(W, -10.0, 10.0, false);
  EXPECT_NEAR(same.sinkage_max, z0, 1e-3 * z0);
  EXPECT_LT(same.resistance, 1e-2 * first.resistance);  // (the rut is stored in single precision)
  const Pass lighter = drive(0.5 * W, -10.0, 10.0, false);
  EXPECT_LT(lighter.sinkage_max, z0);
  EXPECT_GT(lighter.sinkage_max, bekker_sinkage(s, kWidth, 0.5 * p));  // on the reloading line, above virgin
  const Pass heavier = drive(1.5 * W, -10.0, 10.0, false);
  const double z15 = bekker_sinkage(s, kWidth, 1.5 * p);
  EXPECT_NEAR(heavier.sinkage_max, z15, 1e-3 * z15);
  const double k_eq = s.k_c / kWidth + s.k_phi;
  const double E = [&](double z) { return k_eq * std::pow(z, s.n + 1.0) / (s.n + 1.0); }(z15) -
                   k_eq * std::pow(z0, s.n + 1.0) / (s.n + 1.0);
  EXPECT_NEAR(heavier.resistance, kWidth * E, 2e-2 * kWidth * E);
}

// The run-based evaluation on virgin ground and the cell-by-cell one (with the sinkage of every cell
// asked for) are the same computation.
TEST(SoftSoil, RunAndCellEvaluationsAgree) {
  const SoftSoilContact c = make(test_soil(), 3, 3);
  std::vector<double> N = {9000, 11000, 13000, 15000, 17000}, z(c.cells().cell_count());
  for (const TrackKinematics k : {TrackKinematics{2.0, 0.3, 0.4, 2.2}, TrackKinematics{-1.0, -0.2, -0.5, -0.8}}) {
    const auto a = c.soil_state(k, N.data());
    const auto b = c.soil_state(k, N.data(), z.data());
    EXPECT_NEAR(a.resistance_x_N, b.resistance_x_N, 1e-9 * std::abs(b.resistance_x_N) + 1e-12);
    EXPECT_NEAR(a.bulldozing_y_N, b.bulldozing_y_N, 1e-9 * std::abs(b.bulldozing_y_N) + 1e-12);
    EXPECT_NEAR(a.moment_Nm, b.moment_Nm, 1e-9 * std::abs(b.moment_Nm) + 1e-12);
    EXPECT_NEAR(a.sinkage_mean_m, b.sinkage_mean_m, 1e-12);
    EXPECT_NE(b.bulldozing_y_N, 0.0);
    // Bulldozing opposes the lateral sliding, compaction the motion: both dissipate.
    EXPECT_LT(b.bulldozing_y_N * k.vy_mps, 0.0);
    EXPECT_LT(b.resistance_x_N * k.vx_mps, 0.0);
  }
}

// Limit: a soil that does not sink (very large k_phi), without cohesion, with tan phi = mu and the shear
// modulus of the hard-ground run gives the shear_cells results (the M113 steady turn).
TEST(SoftSoilPlanar, HardGroundLimitIsTheShearCellsTurn) {
  auto run = [](const std::vector<std::string>& sets) {
    auto o = sets;
    o.push_back("duration_s=20");
    const auto p = analysis::prepare_scenario(kScenarios + "soft_m113_lete_sand_steady_turn.yaml", o);
    sim::SimulationOptions opt = p.options();
    opt.output_interval_s = 0.0;
    const auto r = sim::simulate(*p.model, opt);
    EXPECT_EQ(r.status, sim::Status::Completed) << r.message;
    const double u = r.final_state[3], v = r.final_state[4], w = r.final_state[5];
    return std::array<double, 2>{w, std::hypot(u, v) / w};
  };
  const auto hard = run({"contact.model=shear_cells", "contact.shear_cells.shear_modulus_m=0.02",
                         "contact.shear_cells.cells_along=1", "contact.shear_cells.cells_across=2"});
  const auto soft = run({"soil.k_phi=1e13", "soil.k_c=0", "soil.cohesion_Pa=0",
                         "soil.friction_angle_deg=" + std::to_string(std::atan(0.8) / kDeg),
                         "soil.shear_deformation_modulus_m=0.02"});
  EXPECT_NEAR(soft[0], hard[0], 1e-2 * hard[0]);  // yaw rate
  EXPECT_NEAR(soft[1], hard[1], 1e-2 * hard[1]);  // radius
}

// With the drive off (belts free: zero sprocket torques) the hull and driveline lose kinetic energy at
// every sample on every soil: compaction, bulldozing and shear only dissipate.
TEST(SoftSoilPlanar, KineticEnergyFallsWithTheDriveOff) {
  // (The M113 sinks about 0.5 m into the deep U.S. snow of Wong's table, past its ground clearance: that
  // run ends immobilised at once, see TooWeakSoilEndsImmobilised.)
  for (const char* soil : {"lete_sand", "sandy_loam", "upland_sandy_loam", "clayey_soil"}) {
    // Coasting at 3 m/s with a yaw rate, sprocket torques zero: the belts run free.
    const std::string text = std::string(R"(
name: coasting on soft soil
vehicle: ../vehicles/m113.yaml
terrain: ../terrain/m113_hard_ground.yaml
soil: ../soils/)") + soil + R"(.yaml
contact: {model: soft_soil, soft_soil: {cells_along: 1, cells_across: 2}}
duration_s: 3
initial: {speed_mps: 3}
load_transfer: quasi_static
drive:
  type: prescribed_torques
  prescribed_torques:
    wheel_inertia_kgm2: 12
    drive_wheel_radius_m: 0.249
    left_torque_Nm: {type: constant, value: 0}
    right_torque_Nm: {type: constant, value: 0}
output: {interval_s: 0.01}
)";
    const auto p = analysis::prepare_scenario(io::Document::in_memory(text, "<coast>", kScenarios));
    const auto& outs = p.model->output_variables();
    const auto hull = *find_variable(outs, "hull_energy_J"), drive = *find_variable(outs, "drive_energy_J");
    double last = INFINITY, first = 0.0;
    int samples = 0;
    const auto r = sim::simulate(*p.model, p.options(), [&](const sim::Sample& s) {
      const double e = s.y[hull] + s.y[drive];
      if (samples == 0) first = e;
      EXPECT_LE(e, last * (1.0 + 1e-9)) << soil << " at t = " << s.t;
      last = e;
      ++samples;
    });
    EXPECT_NE(r.status, sim::Status::IntegratorFailed) << soil << ": " << r.message;
    EXPECT_GT(samples, 100) << soil << ": " << r.message << " " << r.verdict.reason;
    EXPECT_LT(last, first) << soil;
  }
}

TEST(SoftSoilPlanar, TooWeakSoilEndsImmobilised) {
  const auto p = analysis::prepare_scenario(kScenarios + "soft_m113_lete_sand_steady_turn.yaml",
                                            {"soil=../soils/snow_us.yaml", "soil.k_phi=20000", "soil.k_c=100"});
  const auto r = sim::simulate(*p.model, p.options());
  EXPECT_EQ(r.status, sim::Status::Unstable);
  EXPECT_TRUE(r.verdict.terminal);
  EXPECT_NE(r.verdict.reason.find("immobilised"), std::string::npos) << r.verdict.reason;
  EXPECT_LT(r.t_end, 1.0);
}

TEST(SoftSoilPlanar, ScenarioErrorsNameTheField) {
  try {
    analysis::prepare_scenario(kScenarios + "soft_m113_lete_sand_steady_turn.yaml", {"soil.n=-1"});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("lete_sand.yaml"), std::string::npos) << e.what();
    EXPECT_EQ(e.field(), "n") << e.what();
  }
  try {  // soft_soil without a soil
    analysis::prepare_scenario(kScenarios + "m113_steady_turn.yaml", {"contact.model=soft_soil"});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "soil") << e.what();
  }
}

TEST(RutGrid, InterpolatesPressesRectanglesAndStaysBounded) {
  soft::RutGrid g(0.1, 4);
  EXPECT_EQ(g.rut_depth(0.3, 0.3), 0.0);
  g.press(0.0, 0.0, 1.0, 0.0, 0.5, 0.2, 0.04, 50000.0);  // 1 m x 0.4 m along X
  EXPECT_NEAR(g.rut_depth(0.3, 0.1), 0.04, 1e-7);
  EXPECT_EQ(g.rut_depth(0.7, 0.0), 0.0);
  EXPECT_NEAR(g.rut_depth(0.55, 0.0), 0.02, 1e-7);  // halfway between a pressed and an unpressed node
  EXPECT_NEAR(g.max_pressure(0.2, 0.0), 50000.0, 1e-2);
  g.press(0.0, 0.0, 1.0, 0.0, 0.5, 0.2, 0.01, 10.0);  // a shallower press leaves the deeper rut
  EXPECT_NEAR(g.rut_depth(0.3, 0.1), 0.04, 1e-7);
  // Rotated rectangle: along the diagonal.
  const double c = std::sqrt(0.5);
  g.press(10.0, 10.0, c, c, 1.0, 0.05, 0.02, 1.0);
  EXPECT_NEAR(g.rut_depth(10.5, 10.5), 0.02, 1e-7);
  EXPECT_EQ(g.rut_depth(10.5, 9.5), 0.0);
  // Bounded: far-apart presses beyond the tile budget forget the oldest ground.
  for (int i = 0; i < 10; ++i) g.press_node(100.0 * i, 0.0, 0.01, 1.0);
  EXPECT_LE(g.tiles(), 4u);
  EXPECT_GT(g.forgotten_tiles(), 0u);
  EXPECT_THROW(soft::RutGrid(0.0), ConfigError);
  // Far from the origin nothing overflows: beyond the grid's range the ground is virgin.
  g.press_node(1e300, -1e300, 0.1, 1.0);
  EXPECT_EQ(g.rut_depth(1e300, -1e300), 0.0);
  EXPECT_EQ(g.rut_depth(std::nan(""), 0.0), 0.0);
}

// rut_depths_along() reads what rut_depth() reads at each point of the line (also across tiles and
// tile edges), and says when no point lies on pressed ground.
TEST(RutGrid, DepthsAlongALineAreThePointDepths) {
  soft::RutGrid g(0.05);
  g.press(1.0, 0.3, std::cos(0.4), std::sin(0.4), 1.4, 0.3, 0.03, 1.0);  // across several tiles
  std::vector<double> out(60);
  const double X0 = -0.3, Y0 = -0.2, dX = 0.047, dY = 0.021;
  ASSERT_TRUE(g.rut_depths_along(X0, Y0, dX, dY, out.size(), out.data()));
  int pressed = 0;
  for (std::size_t p = 0; p < out.size(); ++p) {
    const double t = static_cast<double>(p);
    EXPECT_NEAR(out[p], g.rut_depth(X0 + t * dX, Y0 + t * dY), 1e-12) << p;
    pressed += out[p] > 0.0;
  }
  EXPECT_GT(pressed, 10);
  EXPECT_FALSE(g.rut_depths_along(50.0, 50.0, 0.05, 0.0, out.size(), out.data()));
}

// A track sliding sideways (no motion along it) leaves the ground it swept behind its trailing side
// edge: the whole swept strip is a rut of the track's sinkage, the ground ahead of it is not touched.
TEST(SoftSoil, ATrackSlidingSidewaysLeavesTheGroundItSwept) {
  const soft::Soil s = test_soil();
  const SoftSoilContact c = make(s, 2, 2);
  const double W = 60000.0, V = 0.5, dt = 0.01, p = W / (kWidth * kLength);
  const double z0 = bekker_sinkage(s, kWidth, p);
  soft::RutGrid ruts(0.05);
  std::vector<double> x(c.state_size(), 0.0), dx(x.size());
  double Y = 0.0;
  for (int i = 0; i < 400; ++i, Y += V * dt) {  // 2 m to the left (+Y), heading along X
    const TrackKinematics k{0.0, V, 0.0, 0.0, 0.0, Y, 0.0, &ruts};
    const TrackForces f = c.evaluate(k, {W, 0.0, 0.0}, x, dx);
    c.press(k, {W, 0.0, f.longitudinal_N}, x, dt, ruts);
  }
  // Swept: from the start position's right edge (Y = -b/2) to the end position's right edge.
  for (double Yq : {-0.2, 0.0, 0.5, 1.0, 1.5, 1.7})
    for (double Xq : {-1.2, 0.0, 1.1}) EXPECT_NEAR(ruts.rut_depth(Xq, Yq), z0, 2e-3 * z0) << Xq << ", " << Yq;
  EXPECT_EQ(ruts.rut_depth(0.0, Y + 0.5 * kWidth + 0.1), 0.0);  // ahead of the track
  EXPECT_EQ(ruts.rut_depth(0.0, -0.5 * kWidth - 0.1), 0.0);     // beyond where it started
  EXPECT_EQ(ruts.rut_depth(0.5 * kLength + 0.1, 1.0), 0.0);     // beyond its ends
}

// The planar model's rut map (sim::Model::memory_maps, `trackdyn run --out` writes it as rut_map.csv)
// is the terrain memory where the run ended: both tracks' ruts along their paths, as deep as the
// sinkage the tracks reported, nothing beside them.
TEST(SoftSoilPlanar, TheRutMapHoldsBothTracksRutsAlongThePath) {
  const auto prep = analysis::prepare_scenario(kScenarios + "soft_m113_lete_sand_steady_turn.yaml", {"duration_s=6"});
  const sim::Model& model = *prep.model;
  const auto maps = model.memory_maps();
  ASSERT_EQ(maps.size(), 1u);
  EXPECT_EQ(maps[0].name, "rut_map");
  ASSERT_EQ(maps[0].columns.size(), 4u);
  EXPECT_EQ(maps[0].columns[2].name, "rut_depth_m");
  std::vector<double> rows;
  const auto& outs = model.output_variables();
  const std::size_t ix = *find_variable(outs, "x_m"), iy = *find_variable(outs, "y_m"), ih = *find_variable(outs, "heading_rad");
  const std::size_t zl = *find_variable(outs, "left_sinkage_max_m"), zr = *find_variable(outs, "right_sinkage_max_m");
  struct Pose {
    double t, X, Y, psi;
  };
  std::vector<Pose> path;
  double deepest = 0.0;
  sim::Snapshots snaps;
  snaps.at_end = [&](const sim::ModelData& d) { rows = model.memory_map(0, d); };
  const auto r = sim::simulate(model, prep.options(),
                               [&](const sim::Sample& s) {
                                 path.push_back({s.t, s.y[ix], s.y[iy], s.y[ih]});
                                 deepest = std::max({deepest, s.y[zl], s.y[zr]});
                               },
                               {}, nullptr, snaps);
  ASSERT_EQ(r.status, sim::Status::Completed) << r.message;
  ASSERT_FALSE(rows.empty());
  ASSERT_EQ(rows.size() % 4, 0u);
  EXPECT_LE(rows.size() / 4, maps[0].max_rows);
  double map_deepest = 0.0;
  for (std::size_t k = 0; k < rows.size(); k += 4) {
    EXPECT_GE(rows[k + 2], 0.0);
    map_deepest = std::max(map_deepest, rows[k + 2]);
  }
  EXPECT_NEAR(map_deepest, deepest, 5e-3 * deepest);  // the rut is the deepest sinkage (kept in single precision)
  // The ground each track's centre and rear end stood on at t = 3 s (left since: the patch is on the
  // far side of the circle at 6 s) is rutted; ground 2 m outside the outer track then is not.
  const dynamics::PlanarVehicle& v = dynamic_cast<const dynamics::PlanarModel&>(model).vehicle();
  auto depth_at = [&](double X, double Y) {
    double best = 1e9, z = -1.0;
    for (std::size_t k = 0; k < rows.size(); k += 4) {
      const double d = std::hypot(rows[k] - X, rows[k + 1] - Y);
      if (d < best) best = d, z = rows[k + 2];
    }
    return best < 0.05 ? z : 0.0;  // the nearest pressed node within a grid spacing, else virgin ground
  };
  const auto at3 = std::find_if(path.begin(), path.end(), [](const Pose& q) { return q.t >= 3.0; });
  ASSERT_NE(at3, path.end());
  const double c = std::cos(at3->psi), sn = std::sin(at3->psi);
  auto ground = [&](double bx, double by) { return std::array<double, 2>{at3->X + c * bx - sn * by, at3->Y + sn * bx + c * by}; };
  const double half = 0.5 * v.track.contact_length_m;
  for (const double side : {0.5, -0.5}) {
    const double by = side * v.gauge_m - v.cog_y_m;
    for (const double bx : {-v.cog_x_m, -v.cog_x_m - half + 0.1}) {
      const auto P = ground(bx, by);
      EXPECT_GT(depth_at(P[0], P[1]), 0.3 * deepest) << "track " << side << " at x " << bx;
    }
  }
  const auto out_there = ground(-v.cog_x_m, -0.5 * v.gauge_m - v.cog_y_m - 2.0);
  EXPECT_EQ(depth_at(out_there[0], out_there[1]), 0.0);
}
