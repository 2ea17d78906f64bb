// The soft-terrain ride model (docs/ride.md): statics, rigid-road limit, multi-pass, convergence, the
// Li & Tang 2015 case, cross-model static loads, memory contract, bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "trackdyn/scenarios/registry.hpp"
#include "trackdyn/contact/track_module.hpp"
#include "trackdyn/core/error.hpp"
#include "trackdyn/solver/simulator.hpp"
#include "trackdyn/scenarios/ride_scenario.hpp"

using namespace trackdyn;
using namespace trackdyn::soft;

namespace {
constexpr double kG = 9.80665;
const std::string kScenario = std::string(TRACKDYN_EXAMPLES_DIR) + "/scenarios/ride_grade_e_sandy_loam_60kmh.yaml";

std::size_t col(const sim::Model& m, const std::string& name) {
  const auto k = find_variable(m.output_variables(), name);
  EXPECT_TRUE(k.has_value()) << name;
  return k.value_or(0);
}

std::vector<double> static_outputs(const RideModel& m) {
  auto d = m.make_data();
  std::vector<double> y(m.output_variables().size());
  std::vector<double> x = m.static_state();
  m.outputs(0.0, x, 0, *d, y);
  return y;
}

struct Stats {
  double peak = 0, rms = 0;
  sim::SimulationResult result;
  std::vector<std::vector<double>> rows;  // samples after from_s
};

Stats run(const PreparedRide& p, double from_s, double interval_s = 0.005) {
  Stats s;
  auto opt = p.options;
  opt.output_interval_s = interval_s;
  const std::size_t a = col(*p.model, "hull_vertical_acceleration_mps2");
  double ss = 0;
  long n = 0;
  s.result = sim::simulate(*p.model, opt, [&](const sim::Sample& smp) {
    const auto y = smp.y;
    if (smp.t < from_s) return;
    s.peak = std::max(s.peak, std::abs(y[a]));
    ss += y[a] * y[a];
    ++n;
    s.rows.emplace_back(y.begin(), y.end());
  });
  s.rms = n > 0 ? std::sqrt(ss / static_cast<double>(n)) : 0.0;
  return s;
}
}  // namespace

TEST(Ride, StaticSinkageIsBekkerAndNormalForceIsWeight) {
  const auto p = prepare_ride(kScenario, {"ground.road=flat", "duration_s=1"});
  const RideModel& m = *p.model;
  const auto y = static_outputs(m);
  const auto& v = m.setup().vehicle;
  const double W = v.half_vehicle_mass_kg * kG;
  EXPECT_NEAR(y[col(m, "soil_normal_force_N")], W, 1e-6 * W);
  double wheel_sum = y[col(m, "sprocket_force_z_N")] + y[col(m, "idler_force_z_N")];
  for (std::size_t k = 1; k <= m.wheel_count(); ++k) wheel_sum += y[col(m, "wheel_" + std::to_string(k) + "_load_N")];
  EXPECT_NEAR(wheel_sum, W, 1e-6 * W);
  // Independent check: integrate Bekker's p = k z^n exactly over the piecewise-linear sinkage through the
  // static nodes (sprocket, wheels, idler) and compare with the weight.
  const auto& x = m.static_state();
  const double k = m.setup().soil.k_c / v.shoe_width_m + m.setup().soil.k_phi, n = m.setup().soil.n;
  std::vector<double> nx{v.sprocket_x_m}, nz{-(x[0] + v.sprocket_axle_above_cog_m + v.sprocket_x_m * x[1] - v.sprocket_pitch_radius_m)};
  for (std::size_t i = 0; i < m.wheel_count(); ++i) {
    nx.push_back(v.road_wheel_x_m[i]);
    nz.push_back(y[col(m, "wheel_" + std::to_string(m.wheel_count() - i) + "_sinkage_m")]);
  }
  nx.push_back(v.idler_x_m);
  nz.push_back(-(x[0] + v.idler_axle_above_cog_m + v.idler_x_m * x[1] - v.idler_radius_m));
  double F = 0.0;
  for (std::size_t j = 0; j + 1 < nx.size(); ++j) {
    const double za = nz[j], zb = nz[j + 1], L = nx[j + 1] - nx[j];
    const double hi = std::max(za, zb), lo = std::min(za, zb);
    if (hi <= 0) continue;
    if (std::abs(hi - lo) < 1e-12) {
      F += v.shoe_width_m * k * std::pow(hi, n) * L;
      continue;
    }
    const double lo_c = std::max(lo, 0.0);
    F += v.shoe_width_m * k * L * (std::pow(hi, n + 1) - std::pow(lo_c, n + 1)) / ((n + 1) * (hi - lo));
  }
  EXPECT_NEAR(F, W, 0.01 * W);
  // Middle wheels: sinkage of the order of Bekker's inverse of the mean pressure over the wheel base.
  const double base = v.road_wheel_x_m.back() - v.road_wheel_x_m.front() + 0.92;
  const double z_mean = std::pow(W / (v.shoe_width_m * base) / k, 1.0 / n);
  EXPECT_NEAR(y[col(m, "wheel_3_sinkage_m")], z_mean, 0.35 * z_mean);
}

TEST(Ride, FlatRigidRoadConstantSpeedGivesNoVerticalAcceleration) {
  // No slip prescribed, or slip from the force balance (no resistance on flat rigid ground).
  for (const char* slip : {"drive.slip_model=prescribed", "drive.slip_model=dynamic"}) {
    const auto p = prepare_ride(kScenario, {"ground.type=rigid", "ground.road=flat", "drive.ramp_time_s=0",
                                            "drive.slip=0", slip, "duration_s=2", "integrator.fixed_step_s=0.001"});
    const Stats s = run(p, 0.0);
    EXPECT_EQ(s.result.status, sim::Status::Completed);
    EXPECT_LT(s.peak, 1e-3) << slip;
  }
}

TEST(Ride, CrossModelStaticLoadsOnRigidGround) {
  // Soft-soil terms off (rigid ground), no pretension, CoG 0.25 m behind the wheel-base centre: the
  // wheel loads must be the linear distribution of the seed-000 track module for the same vehicle.
  std::vector<std::string> ov{"ground.type=rigid", "ground.road=flat", "ground.rigid_stiffness_N_per_m3=2e10",
                              "duration_s=1", "vehicle.track.running_gear.pretension_N=0", "vehicle.cog.x_m=-0.25"};
  const auto p = prepare_ride(kScenario, ov);
  const RideModel& m = *p.model;
  const auto y = static_outputs(m);
  contact::TrackModuleParams tm;
  tm.contact_length_m = 4.6;
  for (double a : m.setup().vehicle.road_wheel_x_m) tm.wheel_x_m.push_back(a - 0.25);  // from the contact centre
  contact::TrackLoad load;
  load.normal_load_N = m.setup().vehicle.half_vehicle_mass_kg * kG;
  const auto& veh = m.setup().vehicle;  // CoG of hull + wheels from the contact centre
  load.load_centre_x_m = veh.hull_mass_kg() * -0.25 / veh.half_vehicle_mass_kg;
  std::vector<double> expect(6);
  contact::distribute_normal_load(tm, load, expect.data());
  const double mean = load.normal_load_N / 6;
  for (std::size_t i = 0; i < 6; ++i)
    EXPECT_NEAR(y[col(m, "wheel_" + std::to_string(6 - i) + "_load_N")], expect[i], 0.005 * mean) << i;
}

TEST(Ride, MultiPassRearWheelsSinkLessPerPass) {
  const auto p = prepare_ride(kScenario, {"ground.road=flat", "drive.ramp_time_s=0", "drive.max_sprocket_speed_radps=20",
                                          "duration_s=3"});
  const Stats s = run(p, 1.0, 0.01);
  ASSERT_EQ(s.result.status, sim::Status::Completed);
  const RideModel& m = *p.model;
  const std::size_t nw = m.wheel_count();
  std::vector<double> z(nw, 0.0);  // mean sinkage under each wheel, 1 = front
  for (const auto& r : s.rows)
    for (std::size_t k = 0; k < nw; ++k) z[k] += r[col(m, "wheel_" + std::to_string(k + 1) + "_sinkage_m")] / static_cast<double>(s.rows.size());
  double deepest = z[0];
  const double first_pass = z[0];  // virgin soil
  EXPECT_GT(first_pass, 0.005);
  for (std::size_t k = 1; k < nw; ++k) {
    const double increment = std::max(0.0, z[k] - deepest);
    EXPECT_LT(increment, 0.15 * first_pass) << "wheel " << k + 1;
    deepest = std::max(deepest, z[k]);
  }
}

TEST(Ride, MemoryChangesOnlyInAfterStep) {
  const auto p = prepare_ride(kScenario, {"duration_s=2"});
  const RideModel& m = *p.model;
  auto d = m.make_data();
  std::vector<double> x(m.state_variables().size()), dx1(x.size()), dx2(x.size());
  int mode = 0;
  m.initial_state(*d, x, mode);
  x[0] -= 0.02;  // press the hull 2 cm down: deeper sinkage than the memory holds
  auto& rd = static_cast<RideData&>(*d);
  const auto before = rd.grid.max_sinkage_values();
  m.derivatives(0.3, x, mode, *d, dx1);
  m.derivatives(0.3, x, mode, *d, dx2);
  EXPECT_EQ(dx1, dx2);
  EXPECT_EQ(rd.grid.max_sinkage_values(), before);
  m.after_step(0.3, x, mode, *d);
  EXPECT_NE(rd.grid.max_sinkage_values(), before);
}

TEST(Ride, ConvergesWithTimeStepAndTerrainSampling) {
  auto rms = [](std::vector<std::string> ov) {
    ov.push_back("duration_s=5");
    ov.push_back("drive.ramp_time_s=2");
    return run(prepare_ride(kScenario, ov), 2.0).rms;
  };
  const double r4 = rms({"integrator.fixed_step_s=0.004"}), r2 = rms({"integrator.fixed_step_s=0.002"}),
               r1 = rms({"integrator.fixed_step_s=0.001"});
  EXPECT_LT(std::abs(r2 - r1), std::abs(r4 - r1) + 1e-9);
  EXPECT_LT(std::abs(r2 - r1), 0.01 * r1);
  const double s4 = rms({"ground.sample_spacing_m=0.04"}), s2 = rms({"ground.sample_spacing_m=0.02"}),
               s1 = rms({"ground.sample_spacing_m=0.01"});
  EXPECT_LT(std::abs(s2 - s1), std::abs(s4 - s1) + 1e-9);
  EXPECT_LT(std::abs(s2 - s1), 0.02 * s1);
}

TEST(Ride, LiTang2015CaseFewSeeds) {
  // Seed paper: peak vertical CoG acceleration 5.808 m/s^2 (RecurDyn 5.938) in steady running, within
  // about +/-6 m/s^2. The road is random: three seeds here, 20 in docs/ride.md.
  double peak_sum = 0;
  for (int seed : {1, 2, 3}) {
    const auto p = prepare_ride(kScenario, {"ground.iso8608.seed=" + std::to_string(seed)});
    const Stats s = run(p, 6.0);
    EXPECT_NE(s.result.status, sim::Status::IntegratorFailed) << s.result.message;
    EXPECT_GT(s.peak, 0.5 * 5.808) << seed;
    EXPECT_LT(s.peak, 2.0 * 5.808) << seed;
    EXPECT_GT(s.rms, 0.5) << seed;
    EXPECT_LT(s.rms, 5.808) << seed;
    peak_sum += s.peak;
  }
  EXPECT_NEAR(peak_sum / 3, 5.808, 0.35 * 5.808);
}

TEST(Ride, RegisteredAsModelRide) {
  const auto p = analysis::prepare_scenario(kScenario, {"duration_s=0.5"});
  EXPECT_EQ(p.setup.model, "ride");
  EXPECT_EQ(p.model->name(), "ride");
  EXPECT_FALSE(p.summary.empty());
}

TEST(Ride, BadInputNamesTheField) {
  auto field_of = [](const std::vector<std::string>& ov) {
    try {
      (void)prepare_ride(kScenario, ov);
    } catch (const ConfigError& e) {
      return e.field();
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(field_of({"ground.iso8608.iso_class=K"}), "ground.iso8608.iso_class");
  EXPECT_EQ(field_of({"soil.n=0"}), "n");
  EXPECT_EQ(field_of({"soil.friction_angle_deg=95"}), "friction_angle_deg");
  EXPECT_EQ(field_of({"soil.k_phi=-3"}), "k_phi");
  EXPECT_EQ(field_of({"vehicle.track.road_wheels.positions_m=[1,0.5,2,3,4,5]"}), "track.road_wheels.positions_m[1]");
  EXPECT_EQ(field_of({"vehicle.ride.sprocket.x_m=0"}), "ride.sprocket.x_m");
  EXPECT_EQ(field_of({"vehicle.ride.jounce_travel_m=-1"}), "ride.jounce_travel_m");
  EXPECT_EQ(field_of({"model=planar"}), "model");
  try {
    (void)prepare_ride(kScenario, {"ground.road_csv=../../tests/data/road_not_monotonic.csv", "ground.road=csv"});
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "line 4");
  }
}

TEST(Ride, NoStaticEquilibriumIsAnImpossibleStatusNotBadInput) {
  // A soil far too soft for the vehicle (k_c, k_phi a millionth of sandy loam's): it sinks without
  // limit. That is a finding about the inputs, reported as the scenario's `impossible` status (exit 3
  // in the CLI, a status in a sweep); the model refuses to start.
  const std::vector<std::string> soft = {"soil.k_c=0.01", "soil.k_phi=1", "duration_s=1"};
  const auto p = analysis::prepare_scenario(kScenario, soft);
  EXPECT_NE(p.impossible.find("no static equilibrium"), std::string::npos) << p.impossible;
  sim::Simulator s(*p.model, p.options().integrator);
  EXPECT_THROW(s.initialize(), ConfigError);
  // The bundled soil has one.
  EXPECT_TRUE(analysis::prepare_scenario(kScenario, {"duration_s=1"}).impossible.empty());
}

// The ride model's memory map (rut_profile.csv of `trackdyn run --out`): the road the track pressed, from
// behind the start to beyond the distance travelled, as deep as the deepest sinkage the run reported;
// the rut bottom h - z_max lies below the road surface everywhere.
TEST(Ride, TheRutProfileIsTheRoadTheTrackPressed) {
  const auto p = prepare_ride(kScenario, {"duration_s=3"});
  const sim::Model& m = *p.model;
  const auto maps = m.memory_maps();
  ASSERT_EQ(maps.size(), 1u);
  EXPECT_EQ(maps[0].name, "rut_profile");
  ASSERT_EQ(maps[0].columns.size(), 3u);
  std::vector<double> rows;
  double deepest = 0.0, travelled = 0.0;
  const std::size_t zs = col(m, "max_sinkage_m"), xs = col(m, "distance_m");
  auto opt = p.options;
  opt.output_interval_s = 0.005;
  sim::Snapshots at_end;
  at_end.at_end = [&](const sim::ModelData& d) { rows = m.memory_map(0, d); };
  const auto r = sim::simulate(m, opt, [&](const sim::Sample& s) {
    deepest = std::max(deepest, s.y[zs]);
    travelled = std::max(travelled, s.y[xs]);
  }, {}, nullptr, at_end);
  ASSERT_EQ(r.status, sim::Status::Completed) << r.message;
  ASSERT_EQ(rows.size() % 3, 0u);
  ASSERT_GT(rows.size() / 3, 100u);
  EXPECT_LE(rows.size() / 3, maps[0].max_rows);
  double x_min = 1e9, x_max = -1e9, z_max = 0.0;
  for (std::size_t k = 0; k < rows.size(); k += 3) {
    x_min = std::min(x_min, rows[k]);
    x_max = std::max(x_max, rows[k]);
    EXPECT_GT(rows[k + 2], 0.0);
    z_max = std::max(z_max, rows[k + 2]);
    if (k > 0) {
      EXPECT_GT(rows[k], rows[k - 3]);  // along the road, each grid point once
    }
  }
  EXPECT_LT(x_min, 0.0);              // the ground under the parked vehicle
  EXPECT_GT(x_max, travelled);        // and the road it drove on
  EXPECT_NEAR(z_max, deepest, 0.01 * deepest);  // (the outputs are samples; the memory keeps every step)
}
