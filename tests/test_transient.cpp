// Transient planar vehicle (seed 000): invariants, cross-model agreement, the Gerbert & Olsson runs.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "trackdyn/driveline/prescribed.hpp"
#include "trackdyn/scenarios/planar_scenario.hpp"
#include "trackdyn/models/steady/skid_steer.hpp"
#include "trackdyn/io/files.hpp"

using namespace trackdyn;
using namespace trackdyn::dynamics;

namespace {
const std::string kScenarios = TRACKDYN_EXAMPLES_DIR "/scenarios/";

Vehicle go_vehicle() { return load_vehicle(TRACKDYN_EXAMPLES_DIR "/vehicles/gerbert_olsson_1982.yaml"); }
Terrain go_terrain() { return load_terrain(TRACKDYN_EXAMPLES_DIR "/terrain/gerbert_olsson_1982.yaml"); }

PlanarVehicle model(const Vehicle& v = go_vehicle(), const Terrain& t = go_terrain(), Slope slope = {},
                    LoadTransfer lt = LoadTransfer::None, double vreg = 0.01, const ContactFactory& contact = {}) {
  return make_planar_vehicle(v, t, slope, lt, contact::FrictionLaw::LinearSaturated, vreg, {}, contact);
}

driveline::PrescribedSpeedsDrive speeds(driveline::Schedule left, driveline::Schedule right) {
  driveline::PrescribedSpeedsParams p;
  p.left_belt_speed_mps = std::move(left);
  p.right_belt_speed_mps = std::move(right);
  return driveline::PrescribedSpeedsDrive(p, 0.275);
}
driveline::PrescribedSpeedsDrive speeds(double left, double right) {
  return speeds(driveline::Schedule::constant(left), driveline::Schedule::constant(right));
}

// Observer that records the CoG position each time the heading passes a whole turn (interpolated).
struct WholeTurns {
  std::vector<std::array<double, 2>> at;
  double prev_heading = 0.0;
  HullState prev;
  void operator()(const Sample& s) {
    const double turn = 2 * std::numbers::pi;
    const double k = std::floor(s.hull.heading_rad / turn);
    if (s.t > 0 && k > std::floor(prev_heading / turn)) {
      const double w = (turn * k - prev_heading) / (s.hull.heading_rad - prev_heading);
      at.push_back({prev.x_m + w * (s.hull.x_m - prev.x_m), prev.y_m + w * (s.hull.y_m - prev.y_m)});
    }
    prev_heading = s.hull.heading_rad;
    prev = s.hull;
  }
};

SimulationOptions options(double duration, double u0 = 0.0, double interval = 0.0) {
  SimulationOptions o;
  o.duration_s = duration;
  o.initial.u_mps = u0;
  o.output_interval_s = interval;
  return o;
}
}  // namespace

TEST(Transient, AtRestWithZeroInputsNothingMoves) {
  const auto m = model();
  const auto d = speeds(0.0, 0.0);
  const auto r = simulate(m, d, options(60.0));
  EXPECT_EQ(r.status, SimStatus::Completed);
  const auto& h = r.final_hull;
  for (double x : {h.x_m, h.y_m, h.heading_rad, h.u_mps, h.v_mps, h.yaw_rate_radps}) EXPECT_EQ(x, 0.0);
}

TEST(Transient, StraightRunningAtConstantSpeedStaysStraight) {
  const auto m = model();
  const auto d = speeds(4.0, 4.0);
  const auto r = simulate(m, d, options(30.0, 4.0));
  EXPECT_NEAR(r.final_hull.x_m, 120.0, 1e-9);
  EXPECT_EQ(r.final_hull.y_m, 0.0);
  EXPECT_EQ(r.final_hull.heading_rad, 0.0);
}

TEST(Transient, PivotTurnSpinsInPlace) {
  const auto m = model();
  const auto d = speeds(-1.0, 1.0);
  double max_offset = 0.0;
  const auto r = simulate(m, d, options(10.0, 0.0, 0.01), [&](const Sample& s) {
    max_offset = std::max(max_offset, std::hypot(s.hull.x_m, s.hull.y_m));
  });
  EXPECT_LT(max_offset, 1e-9);
  EXPECT_GT(r.final_hull.yaw_rate_radps, 0.1);  // right belt forward, left back: counter-clockwise
  EXPECT_LT(std::abs(r.final_hull.u_mps) + std::abs(r.final_hull.v_mps), 1e-9);
  // and the mirror image spins the other way at the same rate
  const auto mirror = simulate(m, speeds(1.0, -1.0), options(10.0));
  EXPECT_NEAR(mirror.final_hull.yaw_rate_radps, -r.final_hull.yaw_rate_radps, 1e-12);
}

TEST(Transient, VerySlowTurnDoesNotCreepAfterStopping) {
  // A slow turn below the regularisation speed, then both belts stop: the vehicle must come to rest
  // and stay there (no creep from the regularised friction).
  const auto m = model();
  const auto d = speeds(driveline::Schedule::step(5.0, 0.004, 0.0), driveline::Schedule::step(5.0, 0.008, 0.0));
  HullState at6, at60;
  auto o = options(60.0, 0.0, 0.5);
  const auto r = simulate(m, d, o, [&](const Sample& s) {
    if (std::abs(s.t - 6.0) < 1e-9) at6 = s.hull;
  });
  at60 = r.final_hull;
  EXPECT_GT(std::abs(at6.heading_rad), 1e-4);  // it did turn
  EXPECT_LT(std::hypot(at60.x_m - at6.x_m, at60.y_m - at6.y_m), 1e-9);
  EXPECT_LT(std::abs(at60.heading_rad - at6.heading_rad), 1e-9);
}

TEST(Transient, WithoutFrictionMomentumIsConserved) {
  // Terrain files need mu > 0; the contact model itself accepts mu = 0.
  const auto m = model(go_vehicle(), go_terrain(), {}, LoadTransfer::None, 0.01, [](contact::TrackModuleParams p) {
    p.mu_longitudinal = p.mu_lateral = 0.0;
    return std::make_shared<const contact::TrackModuleContact>(p);
  });
  const auto d = speeds(1.0, 3.0);
  auto o = options(5.0, 3.0, 0.1);
  o.initial.v_mps = 0.4;
  o.initial.yaw_rate_radps = 0.7;
  o.initial.x_m = 2.0;
  o.stability.max_side_slip_deg = 180.0;  // it spins freely: that is the point here, not a verdict
  const auto p0 = hull_momentum(m, o.initial);
  const double e0 = hull_kinetic_energy(m, o.initial);
  const auto r = simulate(m, d, o, [&](const Sample& s) {
    const auto p = hull_momentum(m, s.hull);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(p[k], p0[k], 1e-6 * (1 + std::abs(p0[k]))) << s.t;
    EXPECT_NEAR(hull_kinetic_energy(m, s.hull), e0, 1e-6 * e0);
  });
  EXPECT_EQ(r.status, SimStatus::Completed);
}

TEST(Transient, WithTheDriveDisengagedKineticEnergyNeverIncreases) {
  // Prescribed zero sprocket torques: the tracks roll freely on their drive-wheel inertia.
  driveline::PrescribedTorquesParams p;
  p.left_torque_Nm = driveline::Schedule::constant(0.0);
  p.right_torque_Nm = driveline::Schedule::constant(0.0);
  p.wheel_inertia_kgm2 = 2.0;
  const driveline::PrescribedTorquesDrive d(p, 0.275);
  const auto m = model(go_vehicle(), go_terrain(), {}, LoadTransfer::QuasiStatic);
  auto o = options(8.0, 4.0, 0.002);
  o.initial.yaw_rate_radps = 1.0;  // a spinning, sliding start
  o.initial.v_mps = 0.5;
  double prev = INFINITY, first = 0;
  int n = 0;
  const auto r = simulate(m, d, o, [&](const Sample& s) {
    const double e = hull_kinetic_energy(m, s.hull) + s.drive.kinetic_energy_J;
    if (n++ == 0) first = e;
    EXPECT_LE(e, prev + 1e-9 * first) << s.t;
    prev = e;
  });
  // Free-rolling tracks keep the forward motion; the sliding (yaw and side-slip) energy is dissipated.
  const double sliding0 = 0.5 * m.yaw_inertia_kgm2 * 1.0 + 0.5 * m.mass_kg * 0.25;
  EXPECT_LT(prev, first - 0.5 * sliding0);
  EXPECT_LT(std::abs(r.final_hull.yaw_rate_radps), 1e-3);
}

TEST(Transient, RollingResistanceSlowsACoastingVehicleAndDissipatesItsWork) {
  // Straight coasting on free-rolling tracks (zero sprocket torques) with rolling resistance SRR: the
  // resistance retards the hull, m du/dt = -SRR m g (u >> v_reg), and what the hull and the tracks
  // lose is its work SRR m g * distance (the drive wheels carry no part of it: an external
  // resistance, not a torque that could push the belts). Failed before the fix: the drive received
  // F_L + rolling resistance, so the belts ran ahead, the ground pushed the hull on, and the vehicle
  // kept its 4 m/s with its energy constant.
  Terrain t = go_terrain();
  const double srr = 0.05;
  t.specific_rolling_resistance = srr;
  driveline::PrescribedTorquesParams p;
  p.left_torque_Nm = driveline::Schedule::constant(0.0);
  p.right_torque_Nm = driveline::Schedule::constant(0.0);
  p.wheel_inertia_kgm2 = 2.0;
  const driveline::PrescribedTorquesDrive d(p, 0.275);
  const auto m = model(go_vehicle(), t);
  const double g = m.gravity_mps2;
  auto o = options(6.0, 4.0, 0.01);
  double e_prev = INFINITY, e_first = 0.0, u_first = 0.0, x_prev = 0.0, work = 0.0;
  bool first = true;
  const auto r = simulate(m, d, o, [&](const Sample& s) {
    const double e = hull_kinetic_energy(m, s.hull) + s.drive.kinetic_energy_J;
    if (first) {
      e_first = e;
      u_first = s.hull.u_mps;
      first = false;
    } else {
      work += srr * m.mass_kg * g * (s.hull.x_m - x_prev);  // u >> v_reg: tanh = 1 to 1e-100
    }
    EXPECT_LT(e, e_prev) << s.t;  // strictly dissipative while it moves
    e_prev = e;
    x_prev = s.hull.x_m;
  });
  ASSERT_EQ(r.status, SimStatus::Completed) << r.message;
  // Deceleration SRR g: after 6 s at 0.49 m/s^2 the speed is 4 - 2.94 m/s (a track with inertia takes
  // a little of the kinetic energy, hence the 2 %).
  EXPECT_NEAR((u_first - r.final_hull.u_mps) / (srr * g * 6.0), 1.0, 0.02) << r.final_hull.u_mps;
  EXPECT_NEAR((e_first - e_prev) / work, 1.0, 0.02);
}

// Tip-over is a terminal verdict at the static limit of the quasi-static load transfer. A turn whose
// speed rises slowly (a_y ~ V^2/R grows, a_x stays small) on ground grippy enough (mu g > g B/(2h)):
// the inner track unloads when m h a_y = N B/2, i.e. at a_y = g B/(2h). The run ends there, as an
// unstable status, instead of going on with one track floating (before: "completed", or minutes of
// steps against an inconsistent load distribution).
TEST(Transient, TipOverInATurnEndsTheRunAtTheStaticLimit) {
  Vehicle v = go_vehicle();
  v.cog.height_m = 1.2;  // B/(2h) = 0.67 < mu = 0.8: it tips before it slides
  const auto m = model(v, go_terrain(), {}, LoadTransfer::QuasiStatic);
  const auto d = speeds(driveline::Schedule::ramp(0.0, 20.0, 1.25, 6.0), driveline::Schedule::ramp(0.0, 20.0, 1.25, 9.0));
  auto o = options(20.0, 1.25, 0.01);
  o.stability.max_side_slip_deg = 80.0;  // the verdict looked for here is the tip-over
  double ay_last = 0.0;
  const auto r = simulate(m, d, o, [&](const Sample& s) { ay_last = s.eval.ay_mps2; });
  ASSERT_EQ(r.status, SimStatus::Unstable) << r.message;
  EXPECT_NE(r.message.find("left track lifted off"), std::string::npos) << r.message;  // the inner one
  EXPECT_NE(r.message.find("tips over"), std::string::npos) << r.message;
  EXPECT_LT(r.t_end, 19.0);
  EXPECT_NEAR(r.unstable_since_s, r.t_end, 1e-12);
  const double limit = m.gravity_mps2 * m.gauge_m / (2.0 * m.cog_height_m);
  EXPECT_NEAR(std::abs(ay_last) / limit, 1.0, 0.03) << ay_last << " m/s^2 at the last sample, limit " << limit;
  // The same turn with the CoG at 0.5 m stays on both tracks to the end.
  v.cog.height_m = 0.5;
  const auto low = simulate(model(v, go_terrain(), {}, LoadTransfer::QuasiStatic), d, o);
  EXPECT_EQ(low.message.find("tips over"), std::string::npos) << low.message;
  EXPECT_DOUBLE_EQ(low.t_end, 20.0);
}

// Parked across a side slope (belts held): the uphill track unloads once tan(theta) > (B/2)/h, before
// the vehicle slides (tan(theta) < mu here). 25 deg stays, 35 deg tips at once.
TEST(Transient, ParkedAcrossASideSlopeTipsPastTheStaticTipAngle) {
  Vehicle v = go_vehicle();
  v.cog.height_m = 1.5;
  const double tip_angle_deg = std::atan2(0.5 * v.track.gauge_m, 1.5) * 180.0 / std::numbers::pi;
  ASSERT_GT(tip_angle_deg, 25.0);
  ASSERT_LT(tip_angle_deg, 35.0);
  for (const double angle : {25.0, 35.0}) {
    const auto m = model(v, go_terrain(), {angle, 90.0}, LoadTransfer::QuasiStatic);  // ascent to the left
    const auto r = simulate(m, speeds(0.0, 0.0), options(2.0, 0.0, 0.1));
    if (angle < tip_angle_deg) {
      EXPECT_EQ(r.status, SimStatus::Completed) << angle << ": " << r.message;
      EXPECT_DOUBLE_EQ(r.t_end, 2.0);
    } else {
      ASSERT_EQ(r.status, SimStatus::Unstable) << angle;
      EXPECT_NE(r.message.find("left track lifted off"), std::string::npos) << r.message;  // the uphill one
      EXPECT_LT(r.t_end, 0.1);
    }
  }
}

// With the spring-damper suspension the verdict is the hull angle past the static tip angle (the CoG
// over the end road wheel); a tall vehicle braking one track hard pitches over within a fraction of a
// second, and the run ends there.
TEST(Transient, SuspendedHullPastItsTipAngleEndsTheRun) {
  auto run = prepare_run(kScenarios + "brake_turn_kb1.3.yaml", {"load_transfer=suspension", "vehicle.cog.height_m=5"});
  run.options.output_interval_s = 0.0;
  const auto r = simulate(run.model, *run.drive, run.options);
  ASSERT_EQ(r.status, SimStatus::Unstable) << r.message;
  EXPECT_NE(r.message.find("past the static tip angle"), std::string::npos) << r.message;
  EXPECT_LT(r.t_end, run.options.duration_s);
  EXPECT_LT(r.rhs_evaluations, 20000);
  // Quasi-static: with a 5 m CoG the load transfer has no consistent solution within 0.02 s of the
  // turn's start; the run ends there with that verdict (before: 91 000 steps for 1.2 s against an
  // inconsistent load distribution, then "completed").
  auto qs = prepare_run(kScenarios + "brake_turn_kb1.3.yaml", {"load_transfer=quasi_static", "vehicle.cog.height_m=5"});
  qs.options.output_interval_s = 0.0;
  const auto rq = simulate(qs.model, *qs.drive, qs.options);
  ASSERT_EQ(rq.status, SimStatus::Unstable) << rq.message;
  EXPECT_NE(rq.message.find("no consistent load distribution"), std::string::npos) << rq.message;
  EXPECT_LT(rq.t_end, 0.1);
  EXPECT_LT(rq.rhs_evaluations, 20000);
}

TEST(Transient, SteadyStateRadiusMatchesTheSteadyStateAnalysis) {
  // Many road wheels, uniform load (CoG central, no load transfer), isotropic mu, low speed: the
  // transient model's steady radius must match the RMCS analysis within 1 %.
  Vehicle v = go_vehicle();
  v.track.road_wheels.count = 80;
  v.cog.height_m = 0.0;
  const auto m = model(v, go_terrain(), {}, LoadTransfer::None, 1e-4);
  const steady::Model rmcs(v, go_terrain());
  for (double n : {1.5, 2.0, 3.0, 5.0}) {
    const double vi = 0.2, vo = n * vi;  // inner = left
    const auto r = simulate(m, speeds(vi, vo), options(40.0, 0.5 * (vi + vo)));
    ASSERT_EQ(r.status, SimStatus::Completed);
    const double R = std::hypot(r.final_hull.u_mps, r.final_hull.v_mps) / r.final_hull.yaw_rate_radps;
    steady::SteadyCase c;
    c.steer_ratio = n;
    const double R_ss = rmcs.solve(c).radius_m;
    EXPECT_NEAR(R / R_ss, 1.0, 0.01) << "n = " << n << ": transient " << R << " m, steady " << R_ss << " m";
  }
}

TEST(Transient, BrakeTurnReproducesGerbertAndOlsson) {
  // Seed 000: full braking after 1.1 s, yaw velocity there 0.748 rad/s (Gerbert & Olsson 0.757).
  for (const char* lt : {"none", "quasi_static"}) {
    auto run = prepare_run(kScenarios + "brake_turn_kb1.3.yaml", {std::string("load_transfer=") + lt});
    run.options.output_interval_s = 0.0;
    const auto r = simulate(run.model, *run.drive, run.options);
    ASSERT_EQ(r.status, SimStatus::Completed) << r.message;
    ASSERT_FALSE(r.events.empty());
    EXPECT_EQ(r.events.front().what, "brake locked");
    EXPECT_NEAR(r.events.front().t, 1.1, 0.3) << lt;
    EXPECT_NEAR(r.events.front().hull.yaw_rate_radps / 0.748, 1.0, 0.025) << lt;
  }
}

TEST(Transient, HigherBrakeFactorLocksSooner) {
  double prev = INFINITY;
  for (const char* f : {"brake_turn_kb1.3.yaml", "brake_turn_kb1.4.yaml", "brake_turn_kb1.5.yaml"}) {
    auto run = prepare_run(kScenarios + f);
    run.options.output_interval_s = 0.0;
    const auto r = simulate(run.model, *run.drive, run.options);
    ASSERT_FALSE(r.events.empty()) << f;
    EXPECT_LT(r.events.front().t, prev) << f;
    prev = r.events.front().t;
  }
}

TEST(Transient, FixedStepYawRateAtFullBrakingConvergesToTheAdaptiveValue) {
  auto run = prepare_run(kScenarios + "brake_turn_kb1.3.yaml");
  auto o = run.options;
  o.output_interval_s = 0.0;
  o.duration_s = 2.0;
  o.integrator.relative_tolerance = 1e-10;
  o.integrator.absolute_tolerance = 1e-12;
  const double ref = simulate(run.model, *run.drive, o).events.at(0).hull.yaw_rate_radps;
  o.integrator.method = IntegrationMethod::FixedRk4;
  double prev_err = INFINITY;
  for (double dt : {0.01, 0.003, 0.001, 0.0003}) {
    o.integrator.fixed_step_s = dt;
    const auto r = simulate(run.model, *run.drive, o);
    ASSERT_FALSE(r.events.empty()) << dt;
    const double err = std::abs(r.events.front().hull.yaw_rate_radps - ref);
    EXPECT_LT(err, prev_err) << dt;
    prev_err = err;
  }
  EXPECT_LT(prev_err / ref, 1e-4);
  // The default adaptive settings are within 0.1 % of the converged value (the speed target's condition).
  const auto def = simulate(run.model, *run.drive, run.options).events.at(0).hull.yaw_rate_radps;
  EXPECT_NEAR(def / ref, 1.0, 1e-3);
}

TEST(Transient, RegularisationConvergesAsItsSpeedShrinks) {
  double prev_t = 0, prev_diff = INFINITY;
  for (double vreg : {0.1, 0.03, 0.01, 0.003, 0.001}) {
    auto run = prepare_run(kScenarios + "brake_turn_kb1.3.yaml", {fmt::format("contact.regularisation_speed_mps={}", vreg)});
    run.options.output_interval_s = 0.0;
    run.options.duration_s = 2.0;
    const double t = simulate(run.model, *run.drive, run.options).events.at(0).t;
    if (prev_t > 0) {
      const double diff = std::abs(t - prev_t);
      EXPECT_LT(diff, prev_diff) << vreg;
      prev_diff = diff;
    }
    prev_t = t;
  }
  EXPECT_LT(prev_diff, 0.01);
}

TEST(Transient, SpeedStudyFlagsSpinOutAtHighSpeed) {
  // One brake torque and engine torque (from the 4 m/s stationary circle) at increasing entry speeds.
  auto run_at = [](double v) {
    auto run = prepare_run(kScenarios + "brake_turn_kb1.3.yaml", {fmt::format("initial.speed_mps={}", v)});
    run.options.output_interval_s = 0.0;
    return simulate(run.model, *run.drive, run.options);
  };
  const auto r4 = run_at(4.0), r5 = run_at(5.0), r7 = run_at(7.0);
  EXPECT_EQ(r4.status, SimStatus::Completed);
  EXPECT_EQ(r5.status, SimStatus::Completed);
  EXPECT_EQ(r7.status, SimStatus::Unstable);
  EXPECT_GT(r5.max_side_slip_rad, r4.max_side_slip_rad);
  EXPECT_GT(r7.unstable_since_s, 0.0);
}

TEST(Transient, SlopeSpiralDriftsDownhillAndTheCogPositionTurnsIt) {
  // Constant belt speeds on a 10 deg slope rising towards +Y: each revolution of the circle ends lower
  // on the slope; moving the CoG fore or aft rotates the drift direction (seed 000, Figs. 6.4-6.5).
  auto drift = [](double cog_x) {
    Vehicle v = go_vehicle();
    v.cog.x_m = cog_x;
    Slope s;
    s.angle_deg = 10.0;
    s.ascent_direction_deg = 90.0;
    const auto m = model(v, go_terrain(), s, LoadTransfer::QuasiStatic);
    WholeTurns turns;
    simulate(m, speeds(1.0, 1.5), options(120.0, 1.25, 0.01), std::ref(turns));
    const auto& at_turns = turns.at;
    EXPECT_GE(at_turns.size(), 3u);
    const auto& a = at_turns[1];
    const auto& b = at_turns.back();
    const double n = static_cast<double>(at_turns.size() - 2);
    return std::array<double, 2>{(b[0] - a[0]) / n, (b[1] - a[1]) / n};  // drift per revolution
  };
  const auto c0 = drift(0.0), cf = drift(0.3), ca = drift(-0.3);
  EXPECT_LT(c0[1], -0.1);  // each revolution ends further down the slope (-Y)
  const double a0 = std::atan2(c0[1], c0[0]), af = std::atan2(cf[1], cf[0]), aa = std::atan2(ca[1], ca[0]);
  std::printf("drift per revolution: cog 0: (%.3f, %.3f) %.1f deg; fore: (%.3f, %.3f) %.1f deg; aft: (%.3f, %.3f) %.1f deg\n", c0[0], c0[1], a0 * 180 / std::numbers::pi, cf[0], cf[1], af * 180 / std::numbers::pi, ca[0], ca[1], aa * 180 / std::numbers::pi);
  const auto turn = [](double a, double b) { return std::remainder(a - b, 2 * std::numbers::pi) * 180 / std::numbers::pi; };
  EXPECT_GT(std::abs(turn(af, a0)), 5.0);
  EXPECT_GT(std::abs(turn(aa, a0)), 5.0);
  EXPECT_LT(turn(af, a0) * turn(aa, a0), 0.0);  // fore and aft turn it opposite ways
}

TEST(Transient, BadScenarioInputsAreConfigErrors) {
  const std::string f = kScenarios + "brake_turn_kb1.3.yaml";
  EXPECT_THROW(prepare_run(f, {"drive.cletrac.brake_factor=0"}), ConfigError);
  EXPECT_THROW(prepare_run(f, {"drive.cletrac.carrier_inertia_kgm2=-1"}), ConfigError);
  EXPECT_THROW(prepare_run(f, {"slope.angle_deg=90"}), ConfigError);
  EXPECT_THROW(prepare_run(f, {"duration_s=0"}), ConfigError);
  EXPECT_THROW(prepare_run(f, {"vehicle=missing.yaml"}), ConfigError);
  try {
    prepare_run(f, {"integrator.method=euler"});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "integrator.method");
  }
}

TEST(Transient, IntegratorFailureIsAStatusWithTimeAndState) {
  // A step budget too small for the run (above the 200 least steps check_budget refuses up front): the
  // integrator layer must stop with a failure status that
  // names the time and the state, and keep the samples written before it.
  auto run = prepare_run(kScenarios + "brake_turn_kb1.3.yaml", {"integrator.max_steps=250"});
  int samples = 0;
  run.options.output_interval_s = 0.01;
  const auto r = simulate(run.model, *run.drive, run.options, [&](const Sample&) { ++samples; });
  ASSERT_EQ(r.status, SimStatus::IntegratorFailed);
  EXPECT_NE(r.message.find("step budget"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("t = "), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("state at"), std::string::npos) << r.message;
  EXPECT_GT(r.t_end, 0.0);
  EXPECT_LT(r.t_end, run.options.duration_s);
  EXPECT_GE(samples, 1);  // what was written before the failure stays
}

TEST(Transient, FixedStepBlowUpIsAnIntegratorFailureNotASpinOut) {
  // Fixed RK4 with a 1 s step on the brake turn diverges: that is a numerical failure, not physics.
  auto run = prepare_run(kScenarios + "brake_turn_kb1.3.yaml",
                         {"integrator.method=fixed_rk4", "integrator.fixed_step_s=1"});
  const auto r = simulate(run.model, *run.drive, run.options);
  EXPECT_EQ(r.status, SimStatus::IntegratorFailed) << r.message;
  EXPECT_NE(r.message.find("fixed step"), std::string::npos) << r.message;
}

TEST(Transient, SuspensionSettlesToTheQuasiStaticLoadTransfer) {
  // In a steady circle the spring-damper option must come to the loads the quasi-static one computes.
  const auto sm = model(go_vehicle(), go_terrain(), {}, LoadTransfer::Suspension);
  const auto qm = model(go_vehicle(), go_terrain(), {}, LoadTransfer::QuasiStatic);
  const auto r = simulate(sm, speeds(3.2, 4.8), options(30.0, 4.0));
  ASSERT_EQ(r.status, SimStatus::Completed);
  const auto es = evaluate_hull(sm, r.final_hull, {3.2, 4.8});
  HullState rigid = r.final_hull;
  rigid.heave_m = rigid.roll_rad = rigid.pitch_rad = 0.0;
  rigid.heave_rate_mps = rigid.roll_rate_radps = rigid.pitch_rate_radps = 0.0;
  const auto eq = evaluate_hull(qm, rigid, {3.2, 4.8});
  EXPECT_GT(eq.load_right_N - eq.load_left_N, 1000.0);  // a left turn loads the outer (right) track
  // Per-track pitch springs carry equal moments, so the lighter track's load centre shifts more than
  // the common one of the quasi-static option: compare the loads and the total pitch moment (the small
  // load difference follows from the slightly different lateral forces).
  EXPECT_NEAR(es.load_left_N / eq.load_left_N, 1.0, 1e-3);
  EXPECT_NEAR(es.load_right_N / eq.load_right_N, 1.0, 1e-3);
  const double pitch_s = es.load_left_N * es.load_centre_x_m + es.load_right_N * es.load_centre_right_x_m;
  const double pitch_q = (eq.load_left_N + eq.load_right_N) * eq.load_centre_x_m;
  const double N = eq.load_left_N + eq.load_right_N;
  EXPECT_NEAR(pitch_s, pitch_q, 0.002 * N * 0.8);  // 0.2 % of the weight times the half contact length
  EXPECT_NEAR(es.yaw_acceleration_radps2, 0.0, 1e-6);
  EXPECT_GT(r.final_hull.roll_rad, 0.0);  // leaning out of a left turn: roll about +x lifts the left side
  // and at rest it stays exactly in static equilibrium
  const auto rest = simulate(sm, speeds(0.0, 0.0), options(10.0));
  EXPECT_EQ(rest.final_hull.heave_m, 0.0);
  EXPECT_EQ(rest.final_hull.pitch_rad, 0.0);
}

TEST(Transient, BrakeFactorOneNeverLocksTheDrum) {
  // Seed 000 sec. 6.2: the brake factor had to exceed a certain value to slow the drum at all.
  auto run = prepare_run(kScenarios + "stationary_circle_4mps.yaml");
  run.options.output_interval_s = 0.0;
  const auto r = simulate(run.model, *run.drive, run.options);
  EXPECT_TRUE(r.events.empty());
  EXPECT_LT(std::abs(r.final_hull.yaw_rate_radps), 0.1);
  EXPECT_GT(run.calibration_value("stationary_brake_torque_Nm"), 0.0);
}

TEST(Transient, VerySlowSteadyTurnClosesItsCircleWithoutCreep) {
  // Belt speeds below the regularisation speed: the vehicle still runs a closed circle - after whole
  // turns it is back where it started (no creeping drift of the centre). A larger v_reg keeps the
  // (stiff, regularised) run short; the property does not depend on its value.
  const auto m = model(go_vehicle(), go_terrain(), {}, LoadTransfer::None, 0.1);
  const auto d = speeds(0.04, 0.08);
  auto o = options(1.0, 0.06, 0.5);
  const double r0 = simulate(m, d, options(50.0, 0.06)).final_hull.yaw_rate_radps;
  ASSERT_GT(r0, 0.0);
  o.duration_s = 2.2 * 2 * std::numbers::pi / r0;
  o.integrator.max_step_s = 0.5;
  WholeTurns turns;
  simulate(m, d, o, std::ref(turns));
  const auto& at_turns = turns.at;
  ASSERT_EQ(at_turns.size(), 2u);
  EXPECT_LT(std::hypot(at_turns[1][0] - at_turns[0][0], at_turns[1][1] - at_turns[0][1]), 1e-4);
}
