// Stationary circle solved directly (solve_stationary_circle): agreement with prescribed-speed
// simulations, the friction limit, symmetry, stability, statuses, and the calibration of the
// Gerbert & Olsson brake-turn runs (seed 000 sec. 6.2).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>

#include "trackdyn/driveline/prescribed.hpp"
#include "trackdyn/scenarios/planar_scenario.hpp"
#include "trackdyn/models/planar/simulation.hpp"
#include "trackdyn/models/planar/stationary.hpp"
#include "trackdyn/io/files.hpp"

using namespace trackdyn;
using namespace trackdyn::dynamics;

namespace {
const std::string kScenarios = TRACKDYN_EXAMPLES_DIR "/scenarios/";

PlanarVehicle go_model(LoadTransfer lt = LoadTransfer::None, double cog_x = 0.0, double mu = 0.8) {
  auto v = load_vehicle(TRACKDYN_EXAMPLES_DIR "/vehicles/gerbert_olsson_1982.yaml");
  auto t = load_terrain(TRACKDYN_EXAMPLES_DIR "/terrain/gerbert_olsson_1982.yaml");
  v.cog.x_m = cog_x;
  t.friction_coefficient = mu;
  return make_planar_vehicle(v, t, {}, lt, contact::FrictionLaw::LinearSaturated, 0.01);
}

// The belts held at the solved speeds from straight running at the circle's speed: the state the
// simulated vehicle has settled on at the end of a long run.
HullState prescribed_speed_run(const PlanarVehicle& m, const StationaryCircleResult& c, bool left_inner, double duration_s) {
  driveline::PrescribedSpeedsParams p;
  p.left_belt_speed_mps = driveline::Schedule::constant(left_inner ? c.belt_inner_mps : c.belt_outer_mps);
  p.right_belt_speed_mps = driveline::Schedule::constant(left_inner ? c.belt_outer_mps : c.belt_inner_mps);
  const driveline::PrescribedSpeedsDrive drive(p, m.track.drive_wheel_radius_m);
  SimulationOptions o;
  o.duration_s = duration_s;
  o.output_interval_s = 0.0;
  o.initial.u_mps = c.speed_mps;
  o.stability.max_side_slip_deg = 179.0;
  const auto r = simulate(m, drive, o);
  EXPECT_NE(r.status, SimStatus::IntegratorFailed) << r.message;
  return r.final_hull;
}
// The hull equations at fixed belts integrated by classical RK4 (1 ms) from `s`, suspension states
// included: independent of the solver's linearisation (the simulator starts its suspension at static
// equilibrium, so it cannot start exactly on a suspended circle).
// Returns the largest |r - r_ref| between t_from and t_to.
double yaw_rate_excursion(const PlanarVehicle& m, HullState s, driveline::SidePair belts, double r_ref, double t_from,
                          double t_to) {
  using X = std::array<double, 9>;
  auto pack = [](const HullState& h) {
    return X{h.u_mps, h.v_mps, h.yaw_rate_radps, h.heave_m, h.heave_rate_mps, h.roll_rad, h.roll_rate_radps, h.pitch_rad, h.pitch_rate_radps};
  };
  auto unpack = [](const X& x) {
    HullState h;
    h.u_mps = x[0], h.v_mps = x[1], h.yaw_rate_radps = x[2], h.heave_m = x[3], h.heave_rate_mps = x[4];
    h.roll_rad = x[5], h.roll_rate_radps = x[6], h.pitch_rad = x[7], h.pitch_rate_radps = x[8];
    return h;
  };
  auto f = [&](const X& x) {
    const HullState h = unpack(x);
    const auto e = evaluate_hull(m, h, belts);
    return X{e.du_dt, e.dv_dt, e.yaw_acceleration_radps2, h.heave_rate_mps, e.heave_acceleration_mps2, h.roll_rate_radps,
             e.roll_acceleration_radps2, h.pitch_rate_radps, e.pitch_acceleration_radps2};
  };
  auto axpy = [](const X& x, double a, const X& d) {
    X y;
    for (std::size_t i = 0; i < 9; ++i) y[i] = x[i] + a * d[i];
    return y;
  };
  const double dt = 1e-3;
  X x = pack(s);
  double largest = 0.0;
  for (long k = 1; k <= std::lround(t_to / dt); ++k) {
    const X k1 = f(x), k2 = f(axpy(x, 0.5 * dt, k1)), k3 = f(axpy(x, 0.5 * dt, k2)), k4 = f(axpy(x, dt, k3));
    for (std::size_t i = 0; i < 9; ++i) x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    if (static_cast<double>(k) * dt >= t_from) largest = std::max(largest, std::abs(x[2] - r_ref));
  }
  return largest;
}
}  // namespace

TEST(Stationary, CirclesUpToTheFrictionLimitMatchPrescribedSpeedRuns) {
  // Issue 6 item 7: 5.1-5.6 m/s were reported as "no stationary circle" by the old settle-and-adjust
  // method although prescribed-speed runs settle there. The solved circle, run as prescribed belt
  // speeds from straight running, must be where the simulated vehicle ends up: yaw rate within 0.5 %.
  const auto m = go_model();
  for (double speed : {5.0, 5.3, 5.54, 5.6}) {
    const auto c = solve_stationary_circle(m, speed, 1.5, true);
    ASSERT_TRUE(c.found()) << speed << ": " << c.reason;
    EXPECT_EQ(c.status, StationaryStatus::Stable) << speed << ": " << c.reason;
    EXPECT_NEAR(c.speed_mps, speed, 1e-9 * speed);
    EXPECT_NEAR(c.belt_outer_mps / c.belt_inner_mps, 1.5, 1e-12);
    const auto h = prescribed_speed_run(m, c, true, 40.0);
    // required: 0.5 %; measured: ~1e-10 (the run settles onto the solved circle to its tolerance)
    EXPECT_NEAR(h.yaw_rate_radps / c.yaw_rate_radps, 1.0, 1e-6) << speed;
    EXPECT_NEAR(std::hypot(h.u_mps, h.v_mps) / speed, 1.0, 1e-6) << speed;
  }
}

TEST(Stationary, WithLoadTransferAndAForwardCogTheCircleMatchesTheRunToo) {
  // Quasi-static load transfer (an inner algebraic loop in the hull equations), and the set-up that
  // used to fail with "bad input": CoG 0.2 m forward on mu = 0.6 at 4 m/s.
  for (const auto& [m, speed] : {std::pair{go_model(LoadTransfer::QuasiStatic), 5.6}, std::pair{go_model(LoadTransfer::None, 0.2, 0.6), 4.0}}) {
    const auto c = solve_stationary_circle(m, speed, 1.5, true);
    ASSERT_EQ(c.status, StationaryStatus::Stable) << c.reason;
    const auto h = prescribed_speed_run(m, c, true, 40.0);
    EXPECT_NEAR(h.yaw_rate_radps / c.yaw_rate_radps, 1.0, 1e-6);
    EXPECT_NEAR(h.v_mps / c.hull.v_mps, 1.0, 1e-5);
  }
}

TEST(Stationary, BeyondTheFrictionLimitIsAPhysicalStatus) {
  const auto m = go_model();
  const double mu_g = 0.8 * m.gravity_mps2;
  const auto c = solve_stationary_circle(m, 5.7, 1.5, true);
  EXPECT_EQ(c.status, StationaryStatus::BeyondFrictionLimit);
  EXPECT_FALSE(c.found());
  EXPECT_EQ(c.reason.rfind("beyond the friction limit", 0), 0u) << c.reason;
  // The limit (issue 6: about 5.64 m/s at U = 1.5): the lateral acceleration there has nearly used
  // up the friction, and can never exceed it (all ground forces together are at most mu N).
  EXPECT_GT(c.max_speed_mps, 5.6);
  EXPECT_LT(c.max_speed_mps, 5.7);
  EXPECT_GT(c.max_speed_lateral_acceleration_mps2, 0.95 * mu_g);
  EXPECT_LE(c.max_speed_lateral_acceleration_mps2, mu_g);
  // Just below the limit the circle is found (continuation from a low belt speed reaches it).
  const auto below = solve_stationary_circle(m, c.max_speed_mps - 2e-3, 1.5, true);
  EXPECT_TRUE(below.found()) << below.reason;
  // Far beyond: the same status.
  EXPECT_EQ(solve_stationary_circle(m, 12.0, 1.5, true).status, StationaryStatus::BeyondFrictionLimit);
  // Where V(W) has no maximum (CoG 0.3 m towards the inner track) the faster steady states are
  // sideways drifts with the belts spinning (side-slip -72 deg at 8 m/s): also beyond the limit.
  auto v = load_vehicle(TRACKDYN_EXAMPLES_DIR "/vehicles/gerbert_olsson_1982.yaml");
  v.cog.y_m = 0.3;
  const auto side = make_planar_vehicle(v, load_terrain(TRACKDYN_EXAMPLES_DIR "/terrain/gerbert_olsson_1982.yaml"), {},
                                        LoadTransfer::None, contact::FrictionLaw::LinearSaturated, 0.01);
  const auto drift = solve_stationary_circle(side, 8.0, 1.5, true);
  EXPECT_EQ(drift.status, StationaryStatus::BeyondFrictionLimit);
  EXPECT_NE(drift.reason.find("drifts sideways"), std::string::npos) << drift.reason;
  // allowing any side-slip, the drift is found, and it is a steady state of the hull equations
  const auto any = solve_stationary_circle(side, 8.0, 1.5, true, 180.0);
  ASSERT_TRUE(any.found()) << any.reason;
  EXPECT_LT(any.side_slip_rad, -60.0 * std::numbers::pi / 180.0);
  EXPECT_LT(any.residual, 1e-8);
}

TEST(Stationary, LateralAccelerationNeverExceedsMuG) {
  const auto m = go_model();
  for (double speed : {0.05, 0.5, 2.0, 4.0, 5.0, 5.5, 5.62})
    for (double U : {1.2, 1.5, 2.5}) {
      const auto c = solve_stationary_circle(m, speed, U, true);
      if (!c.found()) {
        EXPECT_EQ(c.status, StationaryStatus::BeyondFrictionLimit) << c.reason;
        continue;
      }
      EXPECT_LE(std::abs(c.lateral_acceleration_mps2), 0.8 * m.gravity_mps2) << speed << " " << U;
      EXPECT_NEAR(c.lateral_acceleration_mps2, c.speed_mps * c.speed_mps / c.radius_m, 1e-9 * c.lateral_acceleration_mps2 + 1e-15);
      EXPECT_LT(c.residual, 1e-8);
    }
}

TEST(Stationary, TheRightTurnIsTheMirrorImage) {
  const auto m = go_model(LoadTransfer::QuasiStatic);
  const auto l = solve_stationary_circle(m, 4.5, 1.5, true);
  const auto r = solve_stationary_circle(m, 4.5, 1.5, false);
  ASSERT_TRUE(l.found() && r.found());
  EXPECT_NEAR(r.yaw_rate_radps, -l.yaw_rate_radps, 1e-9);
  EXPECT_NEAR(r.side_slip_rad, -l.side_slip_rad, 1e-9);
  EXPECT_NEAR(r.belt_inner_mps, l.belt_inner_mps, 1e-9);
  EXPECT_NEAR(r.force_inner_N, l.force_inner_N, 1e-6);
  EXPECT_NEAR(r.force_outer_N, l.force_outer_N, 1e-6);
}

TEST(Stationary, SlowCircleTendsToTheQuasiStaticSkidTurn) {
  // At low speed inertia vanishes: no net force, so the two tracks' longitudinal forces cancel, and the
  // circle is the same at half the speed (Coulomb friction depends on the direction of sliding only,
  // away from the regularisation speed).
  const auto m = go_model();
  const auto a = solve_stationary_circle(m, 0.4, 1.5, true), b = solve_stationary_circle(m, 0.2, 1.5, true);
  ASSERT_TRUE(a.found() && b.found());
  EXPECT_NEAR(a.force_inner_N / a.force_outer_N, -1.0, 2e-3);
  EXPECT_NEAR(a.radius_m / b.radius_m, 1.0, 2e-3);
  EXPECT_LT(std::abs(a.side_slip_rad), 0.01);  // CoG central: the hull turns about the CoG's normal
}

TEST(Stationary, NoCircleOnASlopeOrAtSpeedRatioOne) {
  auto v = load_vehicle(TRACKDYN_EXAMPLES_DIR "/vehicles/gerbert_olsson_1982.yaml");
  auto t = load_terrain(TRACKDYN_EXAMPLES_DIR "/terrain/gerbert_olsson_1982.yaml");
  const auto slope = make_planar_vehicle(v, t, {.angle_deg = 5.0}, LoadTransfer::None, contact::FrictionLaw::LinearSaturated, 0.01);
  const auto c = solve_stationary_circle(slope, 3.0, 1.5, true);
  EXPECT_EQ(c.status, StationaryStatus::NoCircle);
  EXPECT_NE(c.reason.find("spiral"), std::string::npos);
  EXPECT_EQ(solve_stationary_circle(go_model(), 3.0, 1.0, true).status, StationaryStatus::NoCircle);
}

TEST(Stationary, BadArgumentsAreConfigErrors) {
  const auto m = go_model();
  auto field = [&](double speed, double U) {
    try {
      solve_stationary_circle(m, speed, U, true);
    } catch (const ConfigError& e) {
      return e.field();
    }
    return std::string("no error");
  };
  EXPECT_EQ(field(0.0, 1.5), "speed_mps");
  EXPECT_EQ(field(-1.0, 1.5), "speed_mps");
  EXPECT_EQ(field(std::nan(""), 1.5), "speed_mps");
  EXPECT_EQ(field(4.0, 0.9), "speed_ratio");
  EXPECT_EQ(field(4.0, std::numeric_limits<double>::infinity()), "speed_ratio");
  EXPECT_THROW(solve_stationary_circle(m, 4.0, 1.5, true, 0.0), ConfigError);
  EXPECT_THROW(solve_stationary_circle(PlanarVehicle{}, 4.0, 1.5, true), ConfigError);
}

TEST(Stationary, StabilityFromTheEigenvaluesAgreesWithADisturbedRun) {
  // Stable circles: every eigenvalue of the linearised hull equations has a negative real part, and a
  // run started 10 % off the circle's yaw rate comes back to it.
  const auto m = go_model();
  const auto c = solve_stationary_circle(m, 5.3, 1.5, true);
  ASSERT_EQ(c.status, StationaryStatus::Stable);
  ASSERT_EQ(c.eigenvalues.size(), 3u);
  for (const auto& e : c.eigenvalues) EXPECT_LT(e.real(), 0.0);
  driveline::PrescribedSpeedsParams p;
  p.left_belt_speed_mps = driveline::Schedule::constant(c.belt_inner_mps);
  p.right_belt_speed_mps = driveline::Schedule::constant(c.belt_outer_mps);
  const driveline::PrescribedSpeedsDrive drive(p, m.track.drive_wheel_radius_m);
  SimulationOptions o;
  o.output_interval_s = 0.0;
  o.initial = c.hull;
  o.initial.yaw_rate_radps *= 1.1;
  // decays like exp(lambda_max t): after 8 time constants the disturbance is below 0.1 % of its start
  o.duration_s = 8.0 / -c.largest_eigenvalue_real_per_s;
  const auto r = simulate(m, drive, o);
  EXPECT_NEAR(r.final_hull.yaw_rate_radps, c.yaw_rate_radps, 1e-3 * 0.1 * c.yaw_rate_radps);
}

TEST(Stationary, AnUnstableCircleIsReportedAsSuchAndADisturbanceGrows) {
  // CoG 0.5 m aft on the suspension, tight turn (U = 10) at 2 m/s: the circle exists but a pitch/yaw
  // oscillation grows (a complex pair in the right half-plane). Checked by integrating the hull
  // equations from the circle with a 1e-6 disturbance: it grows at the rate the eigenvalues give, and
  // on the stable 4 m/s circle of the bundled vehicle it decays at the rate they give.
  auto v = load_vehicle(TRACKDYN_EXAMPLES_DIR "/vehicles/gerbert_olsson_1982.yaml");
  const auto t = load_terrain(TRACKDYN_EXAMPLES_DIR "/terrain/gerbert_olsson_1982.yaml");
  const auto stable_model = make_planar_vehicle(v, t, {}, LoadTransfer::Suspension, contact::FrictionLaw::LinearSaturated, 0.01);
  v.cog.x_m = -0.5;
  const auto aft = make_planar_vehicle(v, t, {}, LoadTransfer::Suspension, contact::FrictionLaw::LinearSaturated, 0.01);
  const auto u = solve_stationary_circle(aft, 2.0, 10.0, true);
  ASSERT_EQ(u.status, StationaryStatus::Unstable) << u.reason;
  EXPECT_TRUE(u.found());
  EXPECT_EQ(u.reason.rfind("unstable", 0), 0u);
  EXPECT_GT(u.largest_eigenvalue_real_per_s, 0.0);
  const auto s = solve_stationary_circle(stable_model, 4.0, 1.5, true);
  ASSERT_EQ(s.status, StationaryStatus::Stable);
  for (const auto* c : {&u, &s}) {
    const auto& m = c == &u ? aft : stable_model;
    HullState start = c->hull;
    const double d0 = 1e-6 * c->yaw_rate_radps;
    start.yaw_rate_radps += d0;
    // The disturbance oscillates: its envelope over one-second windows, once the slowest mode
    // dominates, grows (or decays) at the rate of the eigenvalue with the largest real part.
    const double t1 = c == &u ? 8.0 : 2.0, t2 = t1 + 4.0;
    const driveline::SidePair belts{c->belt_inner_mps, c->belt_outer_mps};
    const double e1 = yaw_rate_excursion(m, start, belts, c->yaw_rate_radps, t1, t1 + 1.0);
    const double e2 = yaw_rate_excursion(m, start, belts, c->yaw_rate_radps, t2, t2 + 1.0);
    const double rate = std::log(e2 / e1) / (t2 - t1);
    EXPECT_NEAR(rate, c->largest_eigenvalue_real_per_s, 0.15 * std::abs(c->largest_eigenvalue_real_per_s));
    if (c == &u) {
      EXPECT_GT(e2, 100.0 * d0);
    }
  }
}

TEST(Stationary, SuspensionStatesAreSolvedToo) {
  const auto m = go_model(LoadTransfer::Suspension);
  const auto q = solve_stationary_circle(go_model(LoadTransfer::QuasiStatic), 4.0, 1.5, true);
  const auto c = solve_stationary_circle(m, 4.0, 1.5, true);
  ASSERT_EQ(c.status, StationaryStatus::Stable) << c.reason;
  EXPECT_EQ(c.eigenvalues.size(), 9u);
  EXPECT_GT(c.hull.roll_rad, 0.0);  // leaning out of a left turn
  // the settled suspension carries (nearly) the quasi-static load transfer (see the transient tests)
  EXPECT_NEAR(c.yaw_rate_radps / q.yaw_rate_radps, 1.0, 2e-3);
}

TEST(Stationary, CalibrationKeepsTheBundledFiguresAndReportsNoCircleAsAStatus) {
  // The bundled figures of docs/transient.md (4 m/s, U = 1.5, no transfer), found before by the
  // settle-and-adjust simulations: yaw rate 0.804 rad/s, R = 4.98 m, Mbs = 304.1 N m, Mm = 167.0 N m.
  auto run = prepare_run(kScenarios + "stationary_circle_4mps.yaml");
  EXPECT_TRUE(run.calibration_failure.empty());
  EXPECT_EQ(run.calibration_status, "stable");
  EXPECT_NEAR(run.calibration_value("yaw_rate_radps"), 0.804, 5e-4);
  EXPECT_NEAR(run.calibration_value("radius_m"), 4.98, 5e-3);
  EXPECT_NEAR(run.calibration_value("stationary_brake_torque_Nm"), 304.1, 0.05);
  EXPECT_NEAR(run.calibration_value("engine_torque_Nm"), 167.0, 0.05);
  // the old method's values (settle tolerance 1e-7 m/s^2): the same to 1e-6 relative
  EXPECT_NEAR(run.calibration_value("yaw_rate_radps") / 0.803954897884, 1.0, 1e-6);
  EXPECT_NEAR(run.calibration_value("track_force_inner_N") / -8188.0880142, 1.0, 1e-6);
  EXPECT_NEAR(run.calibration_value("track_force_outer_N") / 9506.97176425, 1.0, 1e-6);
  // 5.54 m/s was "no stationary circle" (exit 2) before; 6 m/s is beyond the friction limit: a status.
  EXPECT_TRUE(prepare_run(kScenarios + "stationary_circle_4mps.yaml", {"stationary_calibration.speed_mps=5.54"})
                  .calibration_failure.empty());
  const auto beyond = prepare_run(kScenarios + "stationary_circle_4mps.yaml", {"stationary_calibration.speed_mps=6"});
  EXPECT_EQ(beyond.calibration_status, "beyond_friction_limit");
  EXPECT_EQ(beyond.calibration_failure.rfind("beyond the friction limit", 0), 0u);
  const auto fwd = prepare_run(kScenarios + "stationary_circle_4mps.yaml", {"vehicle.cog.x_m=0.2", "terrain.friction_coefficient=0.6"});
  EXPECT_TRUE(fwd.calibration_failure.empty()) << fwd.calibration_failure;
}
