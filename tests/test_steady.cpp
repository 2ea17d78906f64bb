// Steady-state skid steer (seed 001): analytic limits, inverse, vehicle equations, kinematics, power.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <limits>
#include <random>

#include "trackdyn/models/steady/charts.hpp"
#include "trackdyn/models/steady/skid_steer.hpp"
#include "trackdyn/io/files.hpp"

using namespace trackdyn;
using namespace trackdyn::steady;

namespace {
// Direct numerical quadrature of the defining integrals (seed 001, eqs. 2-8), independent of the
// closed forms: X' = 1/2 int_{-1}^{1} b/sqrt(b^2+u^2) du, M' = 1/2 int u^2/sqrt(b^2+u^2) du.
double quad(double b, bool moment) {
  const int n = 200000;  // midpoint rule with the substitution u = sinh-like clustering not needed for |b| >= 0.05
  double s = 0.0;
  for (int i = 0; i < n; ++i) {
    const double u = -1.0 + (i + 0.5) * 2.0 / n;
    const double r = std::sqrt(b * b + u * u);
    s += (moment ? u * u : b) / r;
  }
  return 0.5 * s * 2.0 / n;
}

Vehicle cvrt() { return load_vehicle(TRACKDYN_EXAMPLES_DIR "/vehicles/cvrt.yaml"); }
}  // namespace

TEST(SteadyTrack, ClosedFormsMatchQuadratureOfTheDefiningIntegrals) {
  for (double b : {0.05, 0.2, 0.3682, 1.0, 3.0, 9.0, 20.0}) {
    EXPECT_NEAR(track_force(b), quad(b, false), 1e-7) << b;
    EXPECT_NEAR(slew_moment(b), quad(b, true), 1e-7) << b;
  }
}

TEST(SteadyTrack, AnalyticLimits) {
  EXPECT_EQ(track_force(0.0), 0.0);
  EXPECT_EQ(slew_moment(0.0), 0.5);  // pure spin: M = mu Z L / 2
  EXPECT_NEAR(track_force(1e-9), 1e-9 * std::log(2e9), 1e-15);
  EXPECT_NEAR(slew_moment(1e-6), 0.5, 1e-11);
  EXPECT_EQ(track_force(INFINITY), 1.0);
  EXPECT_EQ(track_force(-INFINITY), -1.0);
  EXPECT_EQ(slew_moment(INFINITY), 0.0);
  // Large beta asymptotics: 1 - X' ~ 1/(6 b^2), M' ~ 1/(3 b)
  for (double b : {1e3, 1e5}) {
    EXPECT_NEAR((1.0 - track_force(b)) * 6.0 * b * b, 1.0, 1e-5);
    EXPECT_NEAR(slew_moment(b) * 3.0 * b, 1.0, 1e-5);
  }
  // Series branch joins the closed form continuously
  EXPECT_NEAR(slew_moment(8.0 - 1e-12), slew_moment(8.0), 1e-13);
  EXPECT_NEAR(track_force_slope(8.0 - 1e-12), track_force_slope(8.0), 1e-13);
}

TEST(SteadyTrack, SymmetryAndMonotonicity) {
  double prev_x = -1.0;
  for (double b = -50.0; b <= 50.0; b += 0.0137) {
    EXPECT_DOUBLE_EQ(track_force(-b), -track_force(b));
    EXPECT_DOUBLE_EQ(slew_moment(-b), slew_moment(b));
    EXPECT_GT(track_force(b), prev_x);
    if (b - 0.0137 > 0) {
      EXPECT_LE(slew_moment(b), slew_moment(b - 0.0137) + 1e-15);  // M' falls with |beta|
    }
    prev_x = track_force(b);
    EXPECT_GT(track_force_slope(b), 0.0);
  }
}

TEST(SteadyTrack, SlopeIsTheDerivativeAndMomentForceSlopeIsMinusBeta) {
  for (double b : {0.01, 0.3, 1.0, 5.0, 7.9, 8.1, 30.0}) {
    const double h = 1e-6 * b;
    const double dx = (track_force(b + h) - track_force(b - h)) / (2 * h);
    const double dm = (slew_moment(b + h) - slew_moment(b - h)) / (2 * h);
    EXPECT_NEAR(track_force_slope(b) / dx, 1.0, 1e-6) << b;
    EXPECT_NEAR(dm / dx, -b, 1e-5 * (1 + b)) << b;  // dM'/dX' = -beta
  }
}

TEST(SteadyTrack, InverseRoundTrips) {
  // X' -> beta -> X' over the whole open range, 1e-12 relative.
  for (double x : {1e-300, 1e-200, 1e-12, 1e-6, 1e-3, 0.01, 0.1, 0.3, 0.5, 0.635, 0.9, 0.99, 0.999999, 1.0 - 1e-12}) {
    for (double s : {1.0, -1.0}) {
      const double b = slip_radius(s * x);
      EXPECT_NEAR(track_force(b) / (s * x), 1.0, 1e-12) << x;
      EXPECT_EQ(std::signbit(b), s < 0);
    }
  }
  // beta -> X' -> beta: 1e-12 relative where the inverse is well conditioned (|beta| <= 50: the
  // condition number of beta(X') grows like 3 beta^2, so beyond that double precision in X' limits it).
  for (double b = 1e-8; b <= 50.0; b *= 1.37) {
    EXPECT_NEAR(slip_radius(track_force(b)) / b, 1.0, 1e-12) << b;
    EXPECT_NEAR(slip_radius(track_force(-b)) / -b, 1.0, 1e-12) << b;
  }
  EXPECT_EQ(slip_radius(0.0), 0.0);
  EXPECT_EQ(slip_radius(1.0), INFINITY);
  EXPECT_EQ(slip_radius(-1.0), -INFINITY);
  EXPECT_THROW(slip_radius(1.0 + 1e-12), ConfigError);
  EXPECT_THROW(slip_radius(std::nan("")), ConfigError);
}

TEST(SteadyTrack, OutOfRangeArgumentsAreConfigErrorsNamingTheParameter) {
  // The error policy: bad input is a ConfigError with the field path (not std::domain_error /
  // std::invalid_argument), so the CLI and the bindings report it as bad input.
  auto field = [](auto&& call) {
    try {
      call();
    } catch (const ConfigError& e) {
      return e.field();
    }
    return std::string("no ConfigError");
  };
  for (double x : {-1.5, 1.0 + 1e-12, std::nan(""), std::numeric_limits<double>::infinity()})
    EXPECT_EQ(field([&] { slip_radius(x); }), "track_force") << x;
  for (double c : {0.0, -0.3, std::nan(""), std::numeric_limits<double>::infinity()}) {
    EXPECT_EQ(field([&] { operating_condition_limit(c); }), "geometric_ratio") << c;
    EXPECT_EQ(field([&] { solve_track_pair(c, 0.0); }), "geometric_ratio") << c;
  }
}

TEST(SteadyPair, CrossCheckNumbersOfTheNote) {
  // ../shared/notes/rmcs_steady_state.md: independent implementation's values.
  const auto one = solve_track_pair(1.0, 0.0);
  EXPECT_NEAR(one.tracks.beta_outer, 0.2007, 5e-5);
  EXPECT_NEAR(one.tracks.force_outer, 0.4635, 5e-5);
  const auto cv = solve_track_pair(0.858 / 1.31, 0.0);
  EXPECT_NEAR(cv.tracks.beta_outer, 0.3682, 5e-5);
  EXPECT_NEAR(cv.tracks.force_outer, 0.6350, 5e-5);
  EXPECT_NEAR(cv.tracks.moment_outer, 0.4159, 5e-5);
}

TEST(SteadyPair, SolutionSatisfiesBothVehicleEquationsOverTheSteerableRange) {
  int checked = 0;
  for (double c = 0.1; c <= 1.0 + 1e-9; c += 0.05) {
    const double lim = operating_condition_limit(c);
    for (int k = -40; k <= 40; ++k) {
      const double xe = lim * k / 40.0 * (1.0 - 1e-6);
      const auto s = solve_track_pair(c, xe, lim);
      ASSERT_TRUE(s.steerable);
      const auto& t = s.tracks;
      // recompute from the betas alone
      const double xo = track_force(t.beta_outer), xi = track_force(t.beta_inner);
      EXPECT_NEAR(xo + xi, xe, 1e-10) << c << " " << xe;
      EXPECT_NEAR(c * (xo - xi), slew_moment(t.beta_outer) + slew_moment(t.beta_inner), 1e-10) << c << " " << xe;
      EXPECT_GT(t.beta_outer, t.beta_inner);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 19 * 81);
}

TEST(SteadyPair, LevelGroundForcesAreEqualAndOpposite) {
  for (double c = 0.1; c <= 1.5; c += 0.1) {
    const auto s = solve_track_pair(c, 0.0);
    EXPECT_NEAR(s.tracks.force_outer, -s.tracks.force_inner, 1e-13);
    EXPECT_NEAR(s.tracks.beta_outer, -s.tracks.beta_inner, 1e-12);
    // Level ground: C/L = M'/X' at the solution
    EXPECT_NEAR(c, s.tracks.moment_outer / s.tracks.force_outer, 1e-12);
  }
}

TEST(SteadyPair, MirrorSymmetryOfTheOperatingCondition) {
  for (double c : {0.3, 0.655, 1.0}) {
    for (double xe : {0.2, 0.7, 1.1}) {
      const auto p = solve_track_pair(c, xe), m = solve_track_pair(c, -xe);
      if (!p.steerable) continue;
      EXPECT_NEAR(p.tracks.beta_outer, -m.tracks.beta_inner, 1e-9 * (1 + std::abs(p.tracks.beta_outer)));
      EXPECT_NEAR(p.tracks.beta_inner, -m.tracks.beta_outer, 1e-9 * (1 + std::abs(p.tracks.beta_inner)));
    }
  }
}

TEST(SteadyPair, LimitOfSteerability) {
  double prev = 0.0;
  for (double c = 0.05; c <= 1.5; c += 0.05) {
    const double lim = operating_condition_limit(c);
    EXPECT_GT(lim, 0.0);
    EXPECT_LT(lim, 2.0);
    // Long thin vehicles (small C/L) already use nearly all friction to steer on level ground (Fig. 5),
    // so any operating load soon makes them unsteerable: the limit rises with C/L (Fig. 6).
    EXPECT_GT(lim, prev);
    prev = lim;
    // At the limit the outer track saturates and the inner track alone balances the yaw moment
    const double xi = lim - 1.0;
    EXPECT_NEAR(c * (1.0 - xi), slew_moment(slip_radius(xi)), 1e-10);
    // Just inside: steerable, with a large but finite slip radius; just outside: not steerable.
    const auto in = solve_track_pair(c, lim * (1 - 1e-4));
    EXPECT_TRUE(in.steerable);
    EXPECT_TRUE(std::isfinite(in.tracks.beta_outer));
    EXPECT_FALSE(solve_track_pair(c, lim * (1 + 1e-9)).steerable);
    EXPECT_FALSE(solve_track_pair(c, -lim * (1 + 1e-9)).steerable);
    EXPECT_FALSE(solve_track_pair(c, 2.5).steerable);
  }
}

TEST(SteadyPair, LimitIsExactlyOneAtHalfGeometricRatio) {
  // At C/L = 1/2 the limit has the inner track force-free: (1/2)(1 - 0) = M'(0) = 1/2, so X'e = 1.
  EXPECT_NEAR(operating_condition_limit(0.5), 1.0, 1e-12);
}

TEST(SteadyOperatingCondition, GradientRollingResistanceAcceleration) {
  const double mu = 0.7, g = 9.81;
  EXPECT_NEAR(operating_condition(mu, std::atan(0.05), 0, 0, g), 2 * 0.05 / mu, 1e-15);
  EXPECT_NEAR(operating_condition(mu, 0, 0.04, 0, g), 2 * 0.04 / mu, 1e-15);
  EXPECT_NEAR(operating_condition(mu, 0, 0, 1.5, g), 2 * 1.5 / (mu * g), 1e-15);
  // They add; downhill is negative.
  const double th = 0.1;
  EXPECT_NEAR(operating_condition(mu, th, 0.03, 0.5, g),
              operating_condition(mu, th, 0, 0, g) + operating_condition(mu, th, 0.03, 0, g) -
                  operating_condition(mu, th, 0, 0, g) + 2 * 0.5 / (mu * g * std::cos(th)),
              1e-14);
  EXPECT_LT(operating_condition(mu, -0.1, 0, 0, g), 0.0);
}

TEST(SteadyModel, RadiusFallsMonotonicallyWithSteerRatioAndLevelsOut) {
  const Model m(cvrt(), default_hard_ground());
  double prev = std::numeric_limits<double>::infinity(), prev_drop = prev;
  for (double n = 1.3; n <= 7.5 + 1e-9; n += 0.1) {
    SteadyCase c;
    c.steer_ratio = n;
    const auto r = m.solve(c);
    ASSERT_TRUE(r.ok());
    EXPECT_LT(r.radius_m, prev);
    const double drop = prev - r.radius_m;
    if (std::isfinite(prev)) {
      EXPECT_LT(drop, prev_drop);  // levelling out (convex)
    }
    prev_drop = std::isfinite(prev) ? drop : std::numeric_limits<double>::infinity();
    prev = r.radius_m;
  }
  // Cross-check numbers of the note (hard level ground, eq. 22).
  for (auto [n, R] : {std::pair{1.3, 10.28}, {2.0, 4.02}, {7.5, 1.75}}) {
    SteadyCase c;
    c.steer_ratio = n;
    EXPECT_NEAR(m.solve(c).radius_m, R, 0.006) << n;
  }
  // As n -> inf the radius tends to C - beta_i L (inner sprocket stopped)
  SteadyCase big;
  big.steer_ratio = 1e9;
  const auto rb = m.solve(big);
  EXPECT_NEAR(rb.radius_m, 0.858 - rb.tracks.beta_inner * 1.31, 1e-6);
}

TEST(SteadyModel, HardLevelGroundRadiusIsIndependentOfFrictionAndSlipFactorIsOne) {
  Terrain a = default_hard_ground(), b = default_hard_ground();
  b.friction_coefficient = 0.3;
  SteadyCase c;
  c.steer_ratio = 2.5;
  const auto ra = Model(cvrt(), a).solve(c), rb = Model(cvrt(), b).solve(c);
  EXPECT_NEAR(ra.radius_m, rb.radius_m, 1e-12);
  EXPECT_NEAR(ra.slip_factor, 1.0, 1e-12);
  // Eq. 22: R = (n+1)/(n-1) (C + beta_o L)
  EXPECT_NEAR(ra.radius_m, 3.5 / 1.5 * (0.858 + ra.tracks.beta_outer * 1.31), 1e-12);
  // Torque scales with mu
  EXPECT_NEAR(rb.torque_outer_Nm / ra.torque_outer_Nm, 0.3 / 0.8, 1e-12);
}

TEST(SteadyModel, KinematicsAndPower) {
  Vehicle v = cvrt();
  Terrain t = default_hard_ground();
  t.specific_rolling_resistance = 0.04;
  const Model m(v, t);
  for (double n : {1.3, 2.0, 4.0, 7.5}) {
    SteadyCase c;
    c.steer_ratio = n;
    c.speed_mps = 3.0;
    c.gradient_deg = 4.0;
    const auto r = m.solve(c);
    ASSERT_TRUE(r.ok());
    EXPECT_NEAR(r.sprocket_speed_outer_radps / r.sprocket_speed_inner_radps, n, 1e-12);
    EXPECT_NEAR(r.yaw_rate_radps * r.radius_m, 3.0, 1e-12);
    // The mean sprocket speed against the no-slip value is the slip factor (eq. 23)
    const double mean = 0.5 * (r.sprocket_speed_outer_radps + r.sprocket_speed_inner_radps) * v.track.sprocket_radius_m;
    EXPECT_NEAR(mean / 3.0, r.slip_factor, 1e-12);
    EXPECT_GT(r.slip_factor, 1.0);  // heavy going: beta_o > -beta_i, the engine must speed up
    EXPECT_LE(r.power_regenerative_W, r.power_non_regenerative_W);
    EXPECT_NEAR(r.torque_outer_Nm, r.force_outer_N * v.track.sprocket_radius_m, 1e-9);
    // Power = sum of sprocket torque x speed; the regenerative total equals the tractive work
    // plus friction dissipation, which must be positive.
    const double climb = v.mass_kg * t.gravity_mps2 * (std::sin(c.gradient_deg * std::numbers::pi / 180) +
                                                       0.04 * std::cos(c.gradient_deg * std::numbers::pi / 180)) * 3.0;
    EXPECT_GT(r.power_regenerative_W, climb);
  }
}

TEST(SteadyModel, RadiusInputInvertsSteerRatioInput) {
  const Model m(cvrt(), default_hard_ground());
  SteadyCase a;
  a.steer_ratio = 3.3;
  a.gradient_deg = 6.0;
  const auto ra = m.solve(a);
  SteadyCase b = a;
  b.steer_ratio.reset();
  b.radius_m = ra.radius_m;
  const auto rb = m.solve(b);
  ASSERT_TRUE(rb.ok());
  EXPECT_NEAR(rb.steer_ratio, 3.3, 1e-12);
  // Below C - beta_i L the inner sprocket would have to reverse.
  b.radius_m = 0.5 * (0.858 - ra.tracks.beta_inner * 1.31);
  const auto rc = m.solve(b);
  EXPECT_EQ(rc.status, Status::RadiusUnreachable);
  EXPECT_NE(rc.message.find("smallest radius"), std::string::npos);
}

TEST(SteadyModel, NotSteerableIsAResultWithTheLimitNeverNaN) {
  const Model m(cvrt(), default_hard_ground());
  SteadyCase c;
  c.steer_ratio = 2.0;
  c.gradient_deg = 38.0;  // X'e = 2 tan / mu = 1.95 > limit
  const auto r = m.solve(c);
  EXPECT_EQ(r.status, Status::NotSteerable);
  EXPECT_NEAR(r.operating_condition_limit, m.operating_condition_limit(), 0);
  EXPECT_NE(r.message.find("limit"), std::string::npos);
  EXPECT_EQ(r.radius_m, 0.0);
  EXPECT_FALSE(std::isnan(r.operating_condition));
  // Sweeping towards the limit: the radius stays finite, grows without bound near the limit, then the
  // status flips (never a NaN or a huge number past the limit).
  c.gradient_deg = 0;
  const double level = m.solve(c).radius_m;
  double last = 0;
  bool flipped = false;
  for (double deg = 0; deg < 40; deg += 0.25) {
    c.gradient_deg = deg;
    const auto s = m.solve(c);
    if (!s.ok()) {
      flipped = true;
      EXPECT_EQ(s.status, Status::NotSteerable);
      continue;
    }
    EXPECT_FALSE(flipped);  // once unsteerable, steeper stays unsteerable
    EXPECT_TRUE(std::isfinite(s.radius_m));
    EXPECT_GT(s.radius_m, 0.0);
    last = s.radius_m;
  }
  EXPECT_TRUE(flipped);
  EXPECT_GT(last, 3.0 * level);
}

TEST(SteadyModel, PrescribedPowerSolvesTheAcceleration) {
  const Model m(cvrt(), default_hard_ground());
  SteadyCase c;
  c.steer_ratio = 2.0;
  c.speed_mps = 4.0;
  c.available_power_kW = 90.0;
  const auto r = m.solve(c);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(r.power_required_W, 90e3, 1e-6 * 90e3);
  // Feeding the solved acceleration back gives the same power
  SteadyCase d = c;
  d.available_power_kW.reset();
  d.acceleration_mps2 = r.acceleration_mps2;
  EXPECT_NEAR(m.solve(d).power_required_W, 90e3, 1e-3);
  // More power than the turn can use before the steering limit
  c.available_power_kW = 5000.0;
  EXPECT_EQ(m.solve(c).status, Status::PowerBeyondSteering);
}

TEST(SteadyModel, BadCasesThrowConfigErrorNamingTheField) {
  const Model m(cvrt(), default_hard_ground());
  SteadyCase c;
  c.steer_ratio = 1.0;
  try {
    m.solve(c);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "steer_ratio");
  }
  SteadyCase both;
  both.steer_ratio = 2;
  both.radius_m = 3;
  EXPECT_THROW(m.solve(both), ConfigError);
  SteadyCase none;
  EXPECT_THROW(m.solve(none), ConfigError);
  Terrain aniso = default_hard_ground();
  aniso.lateral_friction_coefficient = 0.5;
  try {
    Model bad(cvrt(), aniso);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "terrain.lateral_friction_coefficient");
  }
  Terrain zero = default_hard_ground();
  zero.friction_coefficient = 0.0;
  EXPECT_THROW(Model(cvrt(), zero), ConfigError);
}

TEST(SteadyModel, BatchEqualsSingleSolves) {
  const Model m(cvrt(), default_hard_ground());
  std::vector<SteadyCase> cases;
  for (double n = 1.5; n < 6; n += 0.5) {
    SteadyCase c;
    c.steer_ratio = n;
    c.gradient_deg = 3;
    cases.push_back(c);
  }
  const auto batch = m.solve_batch(cases);
  ASSERT_EQ(batch.size(), cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) EXPECT_EQ(batch[i].radius_m, m.solve(cases[i]).radius_m);
  cases[3].steer_ratio = 0.5;
  try {
    m.solve_batch(cases);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "cases[3].steer_ratio");
  }
}

TEST(SteadyCharts, CurvesMeetTheBoundariesAndLinesOfConstantOperatingConditionHaveSlopeMinusOne) {
  const auto ch = make_charts();
  ASSERT_FALSE(ch.track_forces.empty());
  for (const auto& row : ch.track_forces) {
    EXPECT_NEAR(row[2] + row[3], row[1], 1e-10);  // X'i + X'o = X'e
    EXPECT_LE(std::abs(row[2]), 1.0);
    EXPECT_LE(std::abs(row[3]), 1.0);
  }
  for (const auto& row : ch.limit) EXPECT_NEAR(row[1], operating_condition_limit(row[0]), 1e-12);
  for (const auto& row : ch.track) EXPECT_NEAR(track_force(row[1]), row[0], 1e-12);
}

TEST(SteadyModel, PrescribedPowerWithARadiusOnlyReachableWhenAccelerating) {
  // R = 1.2 m is below C - beta_i L at constant speed; it becomes reachable once the inner track is
  // driven hard enough, i.e. at some acceleration - which costs power.
  const Model m(cvrt(), default_hard_ground());
  SteadyCase c;
  c.radius_m = 1.2;
  c.speed_mps = 3.0;
  EXPECT_EQ(m.solve(c).status, Status::RadiusUnreachable);  // at a = 0
  c.available_power_kW = 80.0;
  const auto low = m.solve(c);
  EXPECT_EQ(low.status, Status::RadiusUnreachable);
  EXPECT_NE(low.message.find("cannot hold this turn"), std::string::npos);
  c.available_power_kW = 250.0;  // more than the CVR(T)'s 140 kW engine: computed, and flagged
  const auto high = m.solve(c);
  ASSERT_TRUE(high.computed()) << high.message;
  EXPECT_EQ(high.status, Status::EnginePowerExceeded);
  EXPECT_NEAR(high.power_required_W, 250e3, 1e-6 * 250e3);
  EXPECT_GT(high.acceleration_mps2, 0.0);
}
