// The model interface, the step API and the stateful (bristle) contact model.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>

#include "trackdyn/scenarios/registry.hpp"
#include "trackdyn/analysis/run.hpp"
#include "trackdyn/contact/bristle.hpp"
#include "trackdyn/driveline/cletrac.hpp"
#include "trackdyn/driveline/prescribed.hpp"
#include "trackdyn/analysis/cell_maps.hpp"
#include "trackdyn/models/planar/planar_model.hpp"
#include "trackdyn/scenarios/planar_scenario.hpp"
#include "trackdyn/solver/simulator.hpp"
#include "trackdyn/io/files.hpp"

using namespace trackdyn;

namespace {
const std::string kScenarios = TRACKDYN_EXAMPLES_DIR "/scenarios/";

Vehicle go_vehicle() { return load_vehicle(TRACKDYN_EXAMPLES_DIR "/vehicles/gerbert_olsson_1982.yaml"); }
Terrain go_terrain() { return load_terrain(TRACKDYN_EXAMPLES_DIR "/terrain/gerbert_olsson_1982.yaml"); }

std::shared_ptr<const driveline::DriveModel> belts(double left, double right) {
  driveline::PrescribedSpeedsParams p;
  p.left_belt_speed_mps = driveline::Schedule::constant(left);
  p.right_belt_speed_mps = driveline::Schedule::constant(right);
  return std::make_shared<driveline::PrescribedSpeedsDrive>(p, 0.275);
}

dynamics::ContactFactory bristle(contact::BristleParams b = {}) {
  return [b](const contact::TrackModuleParams& g) { return std::make_shared<const contact::BristleContact>(g, b); };
}

dynamics::PlanarVehicle vehicle_on(double slope_deg, const dynamics::ContactFactory& c, double mu = 0.8) {
  auto t = go_terrain();
  t.friction_coefficient = mu;
  dynamics::Slope s;
  s.angle_deg = slope_deg;
  return dynamics::make_planar_vehicle(go_vehicle(), t, s, dynamics::LoadTransfer::None,
                                       contact::FrictionLaw::LinearSaturated, 0.01, {}, c);
}
}  // namespace

TEST(StepApi, OneMillisecondStepsFromOutsideMatchSimulate) {
  // The same brake turn driven from outside in 1 ms steps (reading outputs after each) and by simulate():
  // the step API continues the same integration, so the two agree to far below the tolerance.
  const auto prep = analysis::prepare_scenario(kScenarios + "brake_turn_kb1.3.yaml");
  auto opt = prep.options();
  opt.output_interval_s = 0.0;
  const auto ref = sim::simulate(*prep.model, opt);
  sim::Simulator s(*prep.model, opt.integrator);
  s.initialize();
  const auto yaw = *find_variable(prep.model->output_variables(), "yaw_rate_radps");
  double yaw_max = 0.0;
  for (int k = 1; k <= 10000; ++k) {
    ASSERT_TRUE(s.advance_to(1e-3 * k));
    ASSERT_NEAR(s.time(), 1e-3 * k, 1e-12);
    yaw_max = std::max(yaw_max, s.outputs()[yaw]);
  }
  ASSERT_EQ(ref.final_state.size(), s.state().size());
  for (std::size_t i = 0; i < ref.final_state.size(); ++i)
    EXPECT_NEAR(s.state()[i], ref.final_state[i], 1e-7 * (1.0 + std::abs(ref.final_state[i]))) << i;
  ASSERT_EQ(s.events().size(), ref.events.size());
  EXPECT_NEAR(s.events().at(0).t, ref.events.at(0).t, 1e-9);
  EXPECT_GT(yaw_max, 0.7);
}

TEST(StepApi, SnapshotsLeaveTheRunUnchanged) {
  // Exact states at chosen instants (cell maps) stop the run there: the adaptive integration takes the
  // same steps, every grid sample and the final state are bit-identical, and a snapshot on the grid is
  // the grid sample's state. Times outside [0, duration] are an error.
  const auto prep = analysis::prepare_scenario(kScenarios + "brake_turn_kb1.3.yaml");
  auto opt = prep.options();
  opt.output_interval_s = 0.01;
  using Rows = std::vector<std::pair<double, std::vector<double>>>;
  Rows plain, with;
  const auto keep = [](Rows& r) { return [&r](const sim::Sample& s) { r.emplace_back(s.t, std::vector<double>(s.x.begin(), s.x.end())); }; };
  const auto a = sim::simulate(*prep.model, opt, keep(plain));
  Rows snaps;
  const auto b = sim::simulate(*prep.model, opt, keep(with), {}, nullptr, {{0.0, 0.5555, 2.0, 3.3333}, keep(snaps), {}});
  EXPECT_EQ(a.stats.steps, b.stats.steps);
  EXPECT_EQ(a.final_state, b.final_state);
  ASSERT_EQ(plain.size(), with.size());
  for (std::size_t k = 0; k < plain.size(); ++k) {
    ASSERT_EQ(plain[k].first, with[k].first);
    ASSERT_EQ(plain[k].second, with[k].second) << "t = " << plain[k].first;
  }
  ASSERT_EQ(snaps.size(), 4u);
  EXPECT_EQ(snaps[1].first, 0.5555);
  int on_grid = 0;
  for (const auto& [t, x] : plain)
    if (t == 2.0) {
      EXPECT_EQ(x, snaps[2].second);
      ++on_grid;
    }
  EXPECT_EQ(on_grid, 1);
  EXPECT_THROW(sim::simulate(*prep.model, opt, {}, {}, nullptr, {{-1.0}, {}, {}}), ConfigError);
  EXPECT_THROW(sim::simulate(*prep.model, opt, {}, {}, nullptr, {{2.0, 1.0}, {}, {}}), ConfigError);
  EXPECT_THROW(sim::simulate(*prep.model, opt, {}, {}, nullptr, {{opt.duration_s + 1.0}, {}, {}}), ConfigError);
}

TEST(StepApi, UnevenStepsGiveTheSameSamplesAndVerdict) {
  // A spin-out driven from outside in uneven steps (13.7 ms, never on the 10 ms grid): the grid samples
  // are bit-identical to simulate()'s, and so is the verdict, although most steps end inside an
  // integration step (its after-step hook and monitor wait until that step's samples are out).
  const auto prep = analysis::prepare_scenario(kScenarios + "speed_study_7mps.yaml");
  const auto opt = prep.options();
  using Rows = std::vector<std::pair<double, std::vector<double>>>;
  Rows whole, pieces;
  const auto keep = [](Rows& r) { return [&r](const sim::Sample& s) { r.emplace_back(s.t, std::vector<double>(s.x.begin(), s.x.end())); }; };
  const auto ref = sim::simulate(*prep.model, opt, keep(whole));
  ASSERT_EQ(ref.status, sim::Status::Unstable);
  sim::Simulator s(*prep.model, opt.integrator);
  s.set_sampling(opt.output_interval_s, keep(pieces));
  s.initialize();
  for (int k = 1; 0.0137 * k < opt.duration_s; ++k) ASSERT_TRUE(s.advance_to(0.0137 * k));
  ASSERT_TRUE(s.advance_to(opt.duration_s));  // without a horizon set, the end's grid sample comes with it
  EXPECT_EQ(s.verdict().since_s, ref.verdict.since_s);
  EXPECT_EQ(s.verdict().indicator_max, ref.verdict.indicator_max);
  EXPECT_EQ(s.stats().steps, ref.stats.steps);
  ASSERT_EQ(pieces.size(), whole.size());
  for (std::size_t k = 0; k < whole.size(); ++k) {
    ASSERT_EQ(pieces[k].first, whole[k].first);
    ASSERT_EQ(pieces[k].second, whole[k].second) << "t = " << whole[k].first;
  }
}

TEST(StepApi, StopWhenUnstableEndsAtTheVerdict) {
  // integrator.stop_when_unstable: the spin-out ends at the first output instant at or after the
  // verdict's time, with the verdict, samples and state of the full run up to there; a stable run is
  // bit-identical with and without it.
  const auto prep = analysis::prepare_scenario(kScenarios + "speed_study_7mps.yaml");
  auto opt = prep.options();
  using Rows = std::vector<std::pair<double, std::vector<double>>>;
  Rows full, cut;
  const auto keep = [](Rows& r) { return [&r](const sim::Sample& s) { r.emplace_back(s.t, std::vector<double>(s.x.begin(), s.x.end())); }; };
  const auto a = sim::simulate(*prep.model, opt, keep(full));
  opt.integrator.stop_when_unstable = true;
  const auto b = sim::simulate(*prep.model, opt, keep(cut));
  ASSERT_EQ(a.status, sim::Status::Unstable);
  EXPECT_EQ(b.status, sim::Status::Unstable);
  EXPECT_EQ(b.verdict.since_s, a.verdict.since_s);
  EXPECT_EQ(b.message, a.message.substr(0, a.message.find(" (max")) + b.message.substr(b.message.find(" (max")));
  EXPECT_GE(b.t_end, a.verdict.since_s);
  EXPECT_LT(b.t_end, a.verdict.since_s + opt.output_interval_s + 1e-9);
  EXPECT_LT(10 * b.stats.rhs_evaluations, 6 * a.stats.rhs_evaluations);  // 1.83 s of the 10 s
  ASSERT_FALSE(cut.empty());
  EXPECT_EQ(cut.back().first, b.t_end);
  ASSERT_LT(cut.size(), full.size());
  for (std::size_t k = 0; k < cut.size(); ++k) {
    ASSERT_EQ(cut[k].first, full[k].first);
    ASSERT_EQ(cut[k].second, full[k].second) << "t = " << full[k].first;
  }
  EXPECT_EQ(b.final_state, cut.back().second);
  // Without an output grid the run still ends with a sample at its last instant.
  auto no_grid = opt;
  no_grid.output_interval_s = 0.0;
  Rows sparse;
  const auto e = sim::simulate(*prep.model, no_grid, keep(sparse));
  EXPECT_EQ(e.status, sim::Status::Unstable);
  EXPECT_LT(e.t_end, opt.duration_s);
  ASSERT_FALSE(sparse.empty());
  EXPECT_EQ(sparse.back().first, e.t_end);
  // fixed_rk4 would cut its steps at the checks: refused before the run.
  auto rk4 = opt;
  rk4.integrator.method = sim::IntegrationMethod::FixedRk4;
  EXPECT_THROW(sim::simulate(*prep.model, rk4), ConfigError);

  const auto stable = analysis::prepare_scenario(kScenarios + "brake_turn_kb1.3.yaml");
  auto o2 = stable.options();
  const auto c = sim::simulate(*stable.model, o2);
  o2.integrator.stop_when_unstable = true;
  const auto d = sim::simulate(*stable.model, o2);
  EXPECT_EQ(c.status, sim::Status::Completed);
  EXPECT_EQ(d.status, sim::Status::Completed);
  EXPECT_EQ(c.t_end, d.t_end);
  EXPECT_EQ(c.final_state, d.final_state);
  EXPECT_EQ(c.stats.steps, d.stats.steps);
  ASSERT_EQ(c.events.size(), d.events.size());
  EXPECT_EQ(c.events.at(0).t, d.events.at(0).t);
}

TEST(StepApi, InputsChangeBetweenSteps) {
  // Prescribed belt speeds declared as inputs: setting them from outside turns the vehicle exactly as a
  // schedule with the same values does.
  const auto m = vehicle_on(0.0, {});
  const dynamics::PlanarModel straight(m, belts(2.0, 2.0), {.u_mps = 2.0});
  sim::Simulator s(straight, {});
  s.initialize();
  ASSERT_TRUE(s.advance_to(1.0));
  s.set_input("left_belt_speed_mps", 1.0);
  s.set_input("right_belt_speed_mps", 3.0);
  ASSERT_TRUE(s.advance_to(6.0));
  // reference: the turn from the state reached at 1 s
  const dynamics::PlanarModel turning(m, belts(1.0, 3.0), {.u_mps = 2.0});
  sim::Simulator r(turning, {});
  std::vector<double> x1(s.state().size());
  {
    sim::Simulator a(straight, {});
    a.initialize();
    ASSERT_TRUE(a.advance_to(1.0));
    x1.assign(a.state().begin(), a.state().end());
  }
  r.initialize(1.0, x1, 0);
  ASSERT_TRUE(r.advance_to(6.0));
  for (std::size_t i = 0; i < x1.size(); ++i) EXPECT_NEAR(s.state()[i], r.state()[i], 1e-6 * (1 + std::abs(r.state()[i])));
  EXPECT_GT(s.output("yaw_rate_radps"), 0.3);
  EXPECT_THROW(s.set_input("throttle", 1.0), ConfigError);
}

namespace {
// The Gerbert & Olsson brake turn without its calibration, with the engine and brake torques as given
// (`engine` and `brake` are schedule mappings in YAML flow style), integrated to relative tolerance `rtol`.
io::Document cletrac_turn(const std::string& engine, const std::string& brake, double rtol) {
  return io::Document::in_memory(R"(
name: cletrac turn commanded from outside
vehicle: ../vehicles/gerbert_olsson_1982.yaml
terrain: ../terrain/gerbert_olsson_1982.yaml
duration_s: 6
initial: {speed_mps: 4.0}
integrator: {relative_tolerance: )" + (std::ostringstream() << rtol).str() + R"(, absolute_tolerance: 1e-12}
load_transfer: none
contact: {friction_law: linear_saturated, regularisation_speed_mps: 0.01}
drive:
  type: cletrac
  cletrac: {turn: left, carrier_inertia_kgm2: 70, brake_inertia_kgm2: 0.7, planetary_ratio: 0.2,
            engine_side_ratio: 2.5, track_side_ratio: 3.2, drive_wheel_radius_m: 0.275, brake_factor: 1.4,
            engine_torque_Nm: )" + engine + R"(, brake_torque_Nm: )" + brake + R"(}
)",
                                 "<cletrac turn>", kScenarios);
}
}  // namespace

namespace {
// Largest relative difference of the hull and drive states over a 6 s Cletrac turn, 1 ms steps: the brake
// applied at 0.5 s and the engine torque raised at 3 s as schedules in the file (a) and as inputs set
// before every step from outside (b). Checks modes and events on the way.
struct OutsideVsFile {
  double worst_state = 0.0, worst_event_s = 0.0, yaw_rate_radps = 0.0;
  bool locked = false;
};
OutsideVsFile outside_vs_file(double rtol) {
  const auto file = analysis::prepare_scenario(cletrac_turn("{type: step, t0_s: 3.0, before: 167.0, after: 190.0}",
                                                            "{type: step, t0_s: 0.5, before: 0.0, after: 304.1}", rtol));
  const auto outside =
      analysis::prepare_scenario(cletrac_turn("{type: constant, value: 0}", "{type: constant, value: 0}", rtol));
  sim::Simulator a(*file.model, file.setup.integrator), b(*outside.model, outside.setup.integrator);
  a.initialize();
  b.initialize();
  OutsideVsFile r;
  for (int k = 0; k < 6000; ++k) {
    const double t = k / 1000.0;
    b.set_input("engine_torque_Nm", t < 3.0 ? 167.0 : 190.0);
    b.set_input("brake_torque_Nm", t < 0.5 ? 0.0 : 304.1);
    EXPECT_TRUE(a.advance_to((k + 1) / 1000.0));
    EXPECT_TRUE(b.advance_to((k + 1) / 1000.0));
    for (std::size_t i = 0; i < a.state().size(); ++i)
      r.worst_state = std::max(r.worst_state, std::abs(a.state()[i] - b.state()[i]) / (1.0 + std::abs(a.state()[i])));
    EXPECT_EQ(a.mode(), b.mode()) << "t = " << t;
  }
  // the file run has no input events; the outside one has its lock at the same time
  EXPECT_EQ(a.events().size(), b.events().size());
  for (std::size_t e = 0; e < std::min(a.events().size(), b.events().size()); ++e) {
    r.worst_event_s = std::max(r.worst_event_s, std::abs(a.events()[e].t - b.events()[e].t));
    EXPECT_EQ(a.events()[e].what, b.events()[e].what);
    r.locked = r.locked || a.events()[e].what == "brake locked";
  }
  r.yaw_rate_radps = b.output("yaw_rate_radps");
  return r;
}
}  // namespace

TEST(StepApi, CletracTorquesSetFromOutsideEqualTheSameScheduleInTheFile) {
  // The two runs integrate the same equations; they differ only in where dopri5 steps: the file's
  // breakpoint ends a step exactly at 0.5 s, the outside run steps past it and is restarted there. So they
  // agree to the integrator's tolerance, and the difference shrinks with it.
  const OutsideVsFile loose = outside_vs_file(1e-6), tight = outside_vs_file(1e-11);
  EXPECT_TRUE(tight.locked);                 // the input brake does lock the drum
  EXPECT_GT(tight.yaw_rate_radps, 0.5);      // and the vehicle turns
  EXPECT_LE(loose.worst_state, 1e-3);
  EXPECT_LE(tight.worst_state, 1e-8);
  EXPECT_LE(tight.worst_event_s, 1e-8);
  EXPECT_LT(tight.worst_state, 1e-3 * loose.worst_state);

  const auto outside =
      analysis::prepare_scenario(cletrac_turn("{type: constant, value: 0}", "{type: constant, value: 0}", 1e-6));
  const auto& in = outside.model->input_variables();
  ASSERT_EQ(in.size(), 2u);
  {  // the schedules' values of the inputs
    const auto file = analysis::prepare_scenario(cletrac_turn("{type: step, t0_s: 3.0, before: 167.0, after: 190.0}",
                                                              "{type: step, t0_s: 0.5, before: 0.0, after: 304.1}", 1e-6));
    std::vector<double> u(2);
    file.model->scheduled_inputs(0.0, u);
    EXPECT_EQ(u, (std::vector<double>{167.0, 0.0}));
    file.model->scheduled_inputs(3.5, u);
    EXPECT_EQ(u, (std::vector<double>{190.0, 304.1}));
  }
  EXPECT_EQ(in[0].name, "engine_torque_Nm");
  EXPECT_EQ(in[0].unit, "N m");
  EXPECT_EQ(in[1].name, "brake_torque_Nm");
  sim::Simulator b(*outside.model, outside.setup.integrator);
  b.initialize();
  b.set_input("engine_torque_Nm", 167.0);
  b.set_input("brake_torque_Nm", 304.1);
  ASSERT_TRUE(b.advance_to(4.0));
  EXPECT_EQ(b.mode(), static_cast<int>(driveline::CletracMode::Locked));
  EXPECT_GT(std::abs(b.output("brake_torque_Nm")), 100.0);
  // NaN hands an input back to the file's schedule (0 here): the brake lets go.
  b.set_input("brake_torque_Nm", std::nan(""));
  ASSERT_TRUE(b.advance_to(4.5));
  EXPECT_NE(b.mode(), static_cast<int>(driveline::CletracMode::Locked));
  // A brake torque is >= 0: a negative one is refused with the input's name and range.
  try {
    b.set_input("brake_torque_Nm", -5.0);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("brake_torque_Nm"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("expected a value in [0,"), std::string::npos) << e.what();
  }
}

TEST(Bristle, ParkedOnTwentyDegreesDoesNotCreep) {
  // Velocity regularisation creeps at v_reg tan(theta)/mu (0.27 m per minute on 20 deg at 0.01 m/s);
  // the bristle state holds the load like a stiff spring: < 1 mm in 60 s.
  const auto creep = dynamics::PlanarModel(vehicle_on(20.0, {}), belts(0.0, 0.0), {});
  const auto held = dynamics::PlanarModel(vehicle_on(20.0, bristle()), belts(0.0, 0.0), {});
  const auto rc = sim::simulate(creep, {60.0, 0.0, {}});
  const auto rb = sim::simulate(held, {60.0, 0.0, {}});
  ASSERT_EQ(rb.status, sim::Status::Completed) << rb.message;
  const double moved_reg = std::hypot(rc.final_state[0], rc.final_state[1]);
  const double moved_bristle = std::hypot(rb.final_state[0], rb.final_state[1]);
  EXPECT_GT(moved_reg, 0.1);
  EXPECT_LT(moved_bristle, 1e-3);
  // The analytic hold for monotone loading: the bristle deflects to z = tan(theta)/sigma0 while the pad
  // slides x = integral dz / (1 - sigma0 z / mu) = -(mu/sigma0) ln(1 - tan(theta)/mu).
  const double mu = 0.8, s0 = contact::BristleParams{}.stiffness_per_m;
  const double x = -(mu / s0) * std::log(1.0 - std::tan(20.0 * std::numbers::pi / 180.0) / mu);
  EXPECT_NEAR(moved_bristle, x, 0.03 * x);
  // and it is at rest
  EXPECT_LT(std::hypot(rb.final_state[3], rb.final_state[4]), 1e-6);
}

TEST(Bristle, BrakeTurnYawRateAtLockMatchesTheRegularisedModule) {
  const auto reg = analysis::prepare_scenario(kScenarios + "brake_turn_kb1.3.yaml");
  const auto bri = analysis::prepare_scenario(kScenarios + "brake_turn_kb1.3.yaml", {"contact.model=bristle"});
  auto o = reg.options();
  o.output_interval_s = 0.0;
  o.duration_s = 3.0;
  const auto a = sim::simulate(*reg.model, o);
  const auto b = sim::simulate(*bri.model, o);
  ASSERT_FALSE(a.events.empty());
  ASSERT_FALSE(b.events.empty());
  const auto yaw = *find_variable(reg.model->state_variables(), "yaw_rate_radps");
  const auto yaw_b = *find_variable(bri.model->state_variables(), "yaw_rate_radps");
  EXPECT_NEAR(b.events[0].x[yaw_b] / a.events[0].x[yaw], 1.0, 0.01);
  EXPECT_NEAR(b.events[0].t, a.events[0].t, 0.1);
}

TEST(Bristle, WithoutFrictionMomentumAndEnergyAreConserved) {
  const auto m = vehicle_on(0.0, [](contact::TrackModuleParams g) {
    g.mu_longitudinal = g.mu_lateral = 0.0;
    return std::make_shared<const contact::BristleContact>(g, contact::BristleParams{});
  });
  const dynamics::PlanarModel pm(m, belts(1.0, 3.0), {.x_m = 2.0, .u_mps = 3.0, .v_mps = 0.4, .yaw_rate_radps = 0.7},
                                 {.max_side_slip_deg = 180.0});
  const double e0 = dynamics::hull_kinetic_energy(m, pm.hull_state(std::vector<double>{2.0, 0, 0, 3.0, 0.4, 0.7}));
  const auto r = sim::simulate(pm, {5.0, 0.0, {}});
  EXPECT_NEAR(dynamics::hull_kinetic_energy(m, pm.hull_state(r.final_state)), e0, 1e-6 * e0);
}

TEST(Bristle, KineticPlusElasticEnergyNeverIncreasesWithTheDriveOff) {
  // Free-rolling tracks (zero torques) on a level plane: the hull's kinetic energy, the drive's and the
  // bristles' elastic energy together can only be dissipated.
  auto t = go_terrain();
  const auto m = dynamics::make_planar_vehicle(go_vehicle(), t, {}, dynamics::LoadTransfer::None,
                                               contact::FrictionLaw::LinearSaturated, 0.01, {}, bristle());
  driveline::PrescribedTorquesParams p;
  p.left_torque_Nm = driveline::Schedule::constant(0.0);
  p.right_torque_Nm = driveline::Schedule::constant(0.0);
  p.wheel_inertia_kgm2 = 2.0;
  const dynamics::PlanarModel pm(m, std::make_shared<driveline::PrescribedTorquesDrive>(p, 0.275),
                                 {.u_mps = 3.0, .v_mps = 0.5, .yaw_rate_radps = 0.6}, {.max_side_slip_deg = 180.0});
  const auto& outs = pm.output_variables();
  const auto ke = *find_variable(outs, "hull_energy_J"), de = *find_variable(outs, "drive_energy_J"),
             ce = *find_variable(outs, "contact_energy_J");
  double prev = INFINITY;
  int rises = 0;
  sim::simulate(pm, {8.0, 0.01, {}}, [&](const sim::Sample& s) {
    const double e = s.y[ke] + s.y[de] + s.y[ce];
    if (e > prev + 1e-6 * (1.0 + prev)) ++rises;
    prev = e;
  });
  EXPECT_EQ(rises, 0);
}

TEST(Integrators, CvodeAgreesWithDopri5OnTheStiffStartAndTheBrakeTurn) {
  // The implicit BDF method and the explicit one solve the same equations: final states and event times
  // agree to the tolerances' order.
  for (const char* f : {"start_from_rest_then_turn.yaml", "brake_turn_kb1.3.yaml"}) {
    const auto prep = analysis::prepare_scenario(kScenarios + f);
    auto o = prep.options();
    o.output_interval_s = 0.0;
    o.integrator.relative_tolerance = 1e-8;
    o.integrator.absolute_tolerance = 1e-10;
    o.integrator.method = sim::IntegrationMethod::Dopri5;
    const auto a = sim::simulate(*prep.model, o);
    o.integrator.method = sim::IntegrationMethod::Cvode;
    const auto b = sim::simulate(*prep.model, o);
    ASSERT_EQ(a.status, sim::Status::Completed) << f;
    ASSERT_EQ(b.status, sim::Status::Completed) << f << b.message;
    for (std::size_t i = 3; i < 6; ++i)  // velocities
      EXPECT_NEAR(b.final_state[i], a.final_state[i], 2e-4 * (1.0 + std::abs(a.final_state[i]))) << f << " state " << i;
    ASSERT_EQ(a.events.size(), b.events.size()) << f;
    for (std::size_t k = 0; k < a.events.size(); ++k) EXPECT_NEAR(a.events[k].t, b.events[k].t, 1e-3) << f;
    EXPECT_LT(b.stats.rhs_evaluations, a.stats.rhs_evaluations) << f;
  }
}

TEST(Docs, ColumnDictionaryIsGeneratedFromTheDeclaredOutputs) {
  // docs/columns.md must list exactly the declared outputs (regenerate with scripts/gen_docs.sh).
  std::ifstream f(TRACKDYN_EXAMPLES_DIR "/../docs/columns.md");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string page = ss.str();
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"brake_turn_kb1.3.yaml", {}},
      {"brake_turn_kb1.3.yaml", {"load_transfer=suspension", "contact.model=bristle"}},
      {"ride_grade_e_sandy_loam_60kmh.yaml", {}}};
  for (const auto& [file, sets] : cases) {
    const auto prep = analysis::prepare_scenario(kScenarios + file, sets);
    std::string table = "| column | unit | meaning |\n|---|---|---|\n| `t_s` | s | time |\n";
    for (const auto& v : prep.model->output_variables()) {
      EXPECT_EQ(v.doc.find('|'), std::string::npos) << v.name;
      table += "| `" + v.name + "` | " + (v.unit == "mode" ? std::string("name") : v.unit) + " | " + v.doc + " |\n";
    }
    EXPECT_NE(page.find(table), std::string::npos) << file << ": docs/columns.md is out of date: run scripts/gen_docs.sh";
  }
  std::string cells = "| column | unit | meaning |\n|---|---|---|\n";
  for (const auto& v : dynamics::cell_map_columns()) cells += "| `" + v.name + "` | " + v.unit + " | " + v.doc + " |\n";
  EXPECT_NE(page.find(cells), std::string::npos) << "cell maps: docs/columns.md is out of date: run scripts/gen_docs.sh";
}

// ---------------------------------------------------------------------------------------------------
// The speed work of the sweep (issue: 10 000 cases): each shortcut must leave the results as they were.
namespace {
// The track module with its load sensitivities hidden: the hull's load-transfer iteration then uses
// its finite-difference Jacobian, the reference for the Newton iteration on the sensitivities.
class NoSensitivities final : public contact::ContactModel {
 public:
  explicit NoSensitivities(contact::TrackModuleParams p) : m_(std::move(p)) {}
  std::string_view name() const override { return "no_sensitivities"; }
  const contact::TrackModuleParams& geometry() const override { return m_.geometry(); }
  contact::TrackForces evaluate(const contact::TrackKinematics& k, const contact::TrackLoad& load,
                                std::span<const double> x, std::span<double> dxdt,
                                contact::WheelForce* wheels) const override {
    auto f = m_.evaluate(k, load, x, dxdt, wheels);
    f.has_load_sensitivities = false;
    return f;
  }

 private:
  contact::TrackModuleContact m_;
};
}  // namespace

TEST(LoadTransfer, NewtonOnTheLoadSensitivitiesReachesTheFiniteDifferenceSolution) {
  const auto v = go_vehicle();
  const auto t = go_terrain();
  const auto build = [&](const dynamics::ContactFactory& c) {
    return dynamics::make_planar_vehicle(v, t, {}, dynamics::LoadTransfer::QuasiStatic,
                                         contact::FrictionLaw::LinearSaturated, 0.01, {}, c);
  };
  const auto exact = build({});
  const auto fd = build([](const contact::TrackModuleParams& g) { return std::make_shared<const NoSensitivities>(g); });
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.5, 8.0), vv(-1.0, 1.0), r(-1.2, 1.2), slip(-1.0, 1.0);
  int fewer = 0;
  for (int i = 0; i < 200; ++i) {
    dynamics::HullState s;
    s.u_mps = u(rng);
    s.v_mps = vv(rng);
    s.yaw_rate_radps = r(rng);
    const driveline::SidePair belts{s.u_mps + slip(rng), s.u_mps + slip(rng)};
    const auto a = dynamics::evaluate_hull(exact, s, belts), b = dynamics::evaluate_hull(fd, s, belts);
    const double scale = 1.0 + std::abs(b.ax_mps2) + std::abs(b.ay_mps2);
    EXPECT_NEAR(a.ax_mps2, b.ax_mps2, 1e-9 * scale) << i;
    EXPECT_NEAR(a.ay_mps2, b.ay_mps2, 1e-9 * scale) << i;
    EXPECT_NEAR(a.yaw_acceleration_radps2, b.yaw_acceleration_radps2, 1e-8 * (1.0 + std::abs(b.yaw_acceleration_radps2)));
    EXPECT_NEAR(a.load_left_N, b.load_left_N, 1e-7 * exact.mass_kg);
    fewer += a.load_iterations < b.load_iterations;
  }
  // The exact Jacobian saves passes nearly always (not where a wheel lifts off: the reshaped profile
  // gives no sensitivities and the iteration goes on with its last Jacobian).
  EXPECT_GT(fewer, 150);
}

TEST(SelectedOutputs, StateColumnsAreTheFullOutputsAndTheSummaryIsUnchanged) {
  const auto prep = analysis::prepare_scenario(kScenarios + "brake_turn_kb1.3.yaml", {"load_transfer=quasi_static"});
  const sim::Model& m = *prep.model;
  const auto& outs = m.output_variables();
  std::vector<std::size_t> cols;
  for (const char* n : {"side_slip_deg", "speed_mps", "yaw_rate_radps", "carrier_speed_radps"})
    cols.push_back(*find_variable(outs, n));
  // At every sample of a run: the selected columns equal what outputs() writes, bit for bit.
  auto data = m.make_data();
  std::vector<double> full(outs.size()), sel(outs.size());
  int samples = 0;
  sim::simulate(m, prep.options(), [&](const sim::Sample& s) {
    m.outputs(s.t, s.x, s.mode, *data, full);
    std::fill(sel.begin(), sel.end(), std::numeric_limits<double>::quiet_NaN());
    m.selected_outputs(s.t, s.x, s.mode, *data, cols, sel);
    for (std::size_t c : cols) ASSERT_EQ(std::memcmp(&full[c], &sel[c], sizeof(double)), 0) << outs[c].name;
    ++samples;
  });
  EXPECT_GT(samples, 1000);
  // A run that keeps only its summary (selected outputs) and one that also takes every column agree.
  const auto alone = analysis::run_prepared(prep);
  const auto with_all = analysis::run_prepared(prep, [](const sim::Sample&) {});
  ASSERT_EQ(alone.summary.size(), with_all.summary.size());
  for (std::size_t k = 0; k < alone.summary.size(); ++k) {
    ASSERT_TRUE(alone.summary[k].value && with_all.summary[k].value) << alone.summary[k].name;
    EXPECT_EQ(*alone.summary[k].value, *with_all.summary[k].value) << alone.summary[k].name;
  }
  EXPECT_EQ(alone.result.final_state, with_all.result.final_state);
  // An out-of-range column is API misuse.
  sim::Simulator sim(m, prep.options().integrator);
  EXPECT_THROW(sim.set_sampling(0.01, [](const sim::Sample&) {}, {outs.size()}), ConfigError);
  // An observer of some columns only (run_prepared's also_columns, what Python's run(columns=...) asks
  // for): those columns bit for bit as in the full run; state columns alone need no force evaluation,
  // so the force columns are then not computed (NaN).
  std::vector<std::vector<double>> all_rows;
  analysis::run_prepared(prep, [&](const sim::Sample& s) { all_rows.emplace_back(s.y.begin(), s.y.end()); });
  const std::size_t moment = *find_variable(outs, "right_moment_Nm");
  for (const bool with_force : {false, true}) {
    std::vector<std::size_t> some = {*find_variable(outs, "yaw_rate_radps")};
    if (with_force) some.push_back(*find_variable(outs, "left_force_long_N"));
    std::vector<std::vector<double>> some_rows;
    const auto part = analysis::run_prepared(
        prep, [&](const sim::Sample& s) { some_rows.emplace_back(s.y.begin(), s.y.end()); }, {}, {}, some);
    ASSERT_EQ(all_rows.size(), some_rows.size());
    for (std::size_t i = 0; i < all_rows.size(); ++i) {
      for (std::size_t c : some) ASSERT_EQ(std::memcmp(&all_rows[i][c], &some_rows[i][c], sizeof(double)), 0) << outs[c].name;
      if (!with_force) {
        ASSERT_TRUE(std::isnan(some_rows[i][moment]));
      }
    }
    EXPECT_EQ(part.result.final_state, with_all.result.final_state);
  }
  const std::vector<std::size_t> beyond = {outs.size()};
  EXPECT_THROW(analysis::run_prepared(prep, [](const sim::Sample&) {}, {}, {}, beyond), ConfigError);
}

TEST(EventFunctions, ReusingTheLastDerivativeEvaluationChangesNothing) {
  // After a derivative evaluation at (t, x) the event functions there reuse its drive forces; at any
  // other point they evaluate afresh. Both must equal a fresh evaluation bit for bit.
  const auto prep = analysis::prepare_scenario(kScenarios + "brake_turn_kb1.3.yaml", {"load_transfer=quasi_static"});
  const sim::Model& m = *prep.model;
  ASSERT_GT(m.event_count(), 0u);
  sim::Simulator s(m, prep.options().integrator);
  s.initialize();
  for (double t : {0.3, 0.9, 1.5, 4.0}) {  // before and after the lock
    ASSERT_TRUE(s.advance_to(t));
    const std::vector<double> x(s.state().begin(), s.state().end());
    auto warm = m.make_data(), fresh = m.make_data();
    std::vector<double> dx(x.size()), g1(m.event_count()), g2(m.event_count()), g3(m.event_count());
    m.derivatives(t, x, s.mode(), *warm, dx);
    m.event_functions(t, x, s.mode(), *warm, g1);   // reused
    m.event_functions(t, x, s.mode(), *fresh, g2);  // computed
    std::vector<double> y = x;
    y[3] += 1e-3;
    m.event_functions(t, y, s.mode(), *warm, g3);   // a different state: not reused
    std::vector<double> g4(m.event_count());
    m.event_functions(t, y, s.mode(), *fresh, g4);
    for (std::size_t k = 0; k < g1.size(); ++k) {
      EXPECT_EQ(std::memcmp(&g1[k], &g2[k], sizeof(double)), 0) << t;
      EXPECT_EQ(std::memcmp(&g3[k], &g4[k], sizeof(double)), 0) << t;
    }
  }
}
