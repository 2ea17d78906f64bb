// Property tests over 10^4 random valid vehicles (seeded, reproducible): the steady model never
// returns NaN/inf where it computes, its two-track solution has the mirror symmetry of the equations,
// the track module mirrors left and right turns, and the same input gives the same result twice.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "trackdyn/contact/track_module.hpp"
#include "trackdyn/models/steady/skid_steer.hpp"

using namespace trackdyn;

namespace {
constexpr int kCases = 10000;

// Log-uniform in [lo, hi]: vehicles from small to very large weigh the same.
double log_uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::exp(std::uniform_real_distribution<double>(std::log(lo), std::log(hi))(rng));
}
double uniform(std::mt19937_64& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

// A random vehicle inside the plausible ranges of the schema.
Vehicle random_vehicle(std::mt19937_64& rng) {
  Vehicle v;
  v.name = "random";
  v.mass_kg = log_uniform(rng, 200.0, 1.5e5);
  v.track.contact_length_m = uniform(rng, 0.5, 8.0);
  v.track.gauge_m = uniform(rng, 0.4, 5.0);
  v.track.sprocket_radius_m = uniform(rng, 0.1, 0.8);
  v.driveline.steering = rng() % 2 ? SteeringPower::Regenerative : SteeringPower::NonRegenerative;
  v.driveline.engine_power_kW = rng() % 3 ? uniform(rng, 20.0, 1500.0) : 0.0;
  return v;
}
Terrain random_terrain(std::mt19937_64& rng) {
  Terrain t;
  t.friction_coefficient = uniform(rng, 0.1, 1.2);
  t.specific_rolling_resistance = uniform(rng, 0.0, 0.15);
  return t;
}
steady::SteadyCase random_case(std::mt19937_64& rng) {
  steady::SteadyCase c;
  if (rng() % 2) c.steer_ratio = 1.0 + log_uniform(rng, 1e-3, 50.0);
  else c.radius_m = log_uniform(rng, 0.5, 2000.0);
  c.speed_mps = uniform(rng, 0.0, 20.0);
  c.gradient_deg = uniform(rng, -30.0, 30.0);
  c.acceleration_mps2 = uniform(rng, -2.0, 2.0);
  if (rng() % 5 == 0 && c.speed_mps > 0.1) c.available_power_kW = uniform(rng, 1.0, 1000.0);
  return c;
}

bool bits_equal(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_finite(const steady::SteadyResult& r, int i) {
  const double always[] = {r.geometric_ratio, r.operating_condition, r.operating_condition_limit, r.speed_mps,
                           r.acceleration_mps2};
  for (double x : always) ASSERT_TRUE(std::isfinite(x)) << "case " << i << " " << steady::to_string(r.status);
  if (!r.computed()) return;
  const double nums[] = {r.tracks.beta_outer, r.tracks.beta_inner, r.tracks.force_outer, r.tracks.force_inner,
                         r.tracks.moment_outer, r.tracks.moment_inner, r.force_outer_N, r.force_inner_N,
                         r.torque_outer_Nm, r.torque_inner_Nm, r.steer_ratio, r.radius_m, r.yaw_rate_radps,
                         r.sprocket_speed_outer_radps, r.sprocket_speed_inner_radps, r.slip_factor,
                         r.power_regenerative_W, r.power_non_regenerative_W, r.power_required_W,
                         r.lateral_acceleration_mps2};
  for (double x : nums) ASSERT_TRUE(std::isfinite(x)) << "case " << i;
}
}  // namespace

TEST(Properties, SteadyModelNeverReturnsNonFiniteNumbersAndRepeatsItself) {
  std::mt19937_64 rng(20261214);
  int computed = 0, flagged_power = 0;
  for (int i = 0; i < kCases; ++i) {
    const Vehicle v = random_vehicle(rng);
    const Terrain t = random_terrain(rng);
    const steady::SteadyCase c = random_case(rng);
    const steady::Model m(v, t);
    const auto a = m.solve(c);
    expect_finite(a, i);
    if (testing::Test::HasFatalFailure()) return;
    const auto b = m.solve(c);  // the same input twice: bit-identical
    ASSERT_EQ(a.status, b.status) << i;
    ASSERT_TRUE(bits_equal(a.radius_m, b.radius_m) && bits_equal(a.power_required_W, b.power_required_W) &&
                bits_equal(a.torque_outer_Nm, b.torque_outer_Nm))
        << i;
    computed += a.computed();
    if (a.status == steady::Status::EnginePowerExceeded) {
      ++flagged_power;
      EXPECT_GT(a.power_required_W, v.driveline.engine_power_kW * 1e3) << i;
    } else if (a.ok() && v.driveline.engine_power_kW > 0) {
      EXPECT_LE(a.power_required_W, v.driveline.engine_power_kW * 1e3 * (1 + 1e-12)) << i;
    }
  }
  // The sample covers both outcomes (not an empty test).
  EXPECT_GT(computed, kCases / 4);
  EXPECT_GT(flagged_power, 0);
}

TEST(Properties, TwoTrackSolutionHasTheMirrorSymmetryOfItsEquations) {
  // (beta_o, beta_i, X'e) -> (-beta_i, -beta_o, -X'e) maps solutions onto solutions (docs/steady_state.md).
  std::mt19937_64 rng(7);
  for (int i = 0; i < kCases; ++i) {
    const double c = log_uniform(rng, 0.05, 5.0);
    const double limit = steady::operating_condition_limit(c);
    const double xe = uniform(rng, -0.999, 0.999) * limit;
    const auto p = steady::solve_track_pair(c, xe, limit);
    const auto q = steady::solve_track_pair(c, -xe, limit);
    ASSERT_TRUE(p.steerable && q.steerable) << i;
    const double tol = 1e-7 * (1.0 + std::abs(p.tracks.beta_outer) + std::abs(p.tracks.beta_inner));
    EXPECT_NEAR(q.tracks.beta_outer, -p.tracks.beta_inner, tol) << "c " << c << " xe " << xe;
    EXPECT_NEAR(q.tracks.beta_inner, -p.tracks.beta_outer, tol) << "c " << c << " xe " << xe;
    EXPECT_NEAR(q.tracks.force_outer, -p.tracks.force_inner, 1e-9) << i;
    ASSERT_FALSE(testing::Test::HasFailure());
  }
}

TEST(Properties, TrackModuleMirrorsALeftTurnIntoARightTurn) {
  // Reflecting y -> -y: (vx, vy, r, belt) -> (vx, -vy, -r, belt) gives (F_L, -F_T, -M), same loads.
  std::mt19937_64 rng(11);
  for (int i = 0; i < kCases; ++i) {
    Vehicle v = random_vehicle(rng);
    v.track.road_wheels.count = 2 + static_cast<int>(rng() % 8);
    Terrain t = random_terrain(rng);
    if (rng() % 2) t.lateral_friction_coefficient = uniform(rng, 0.1, 1.2);
    v.track.front_track_angle_deg = uniform(rng, 0.0, 40.0);
    const auto law = rng() % 2 ? contact::FrictionLaw::Smooth : contact::FrictionLaw::LinearSaturated;
    const auto p = contact::make_track_module_params(v, t, law, uniform(rng, 0.001, 0.1));
    contact::TrackKinematics k;
    k.vx_mps = uniform(rng, -15.0, 15.0);
    k.vy_mps = uniform(rng, -3.0, 3.0);
    k.yaw_rate_radps = uniform(rng, -2.0, 2.0);
    k.belt_speed_mps = uniform(rng, -15.0, 15.0);
    contact::TrackLoad load;
    load.normal_load_N = 0.5 * v.mass_kg * 9.81;
    load.load_centre_x_m = uniform(rng, -0.3, 0.3) * v.track.contact_length_m;
    load.tension_force_N = uniform(rng, -0.5, 0.5) * load.normal_load_N;
    contact::TrackKinematics km = k;
    km.vy_mps = -k.vy_mps;
    km.yaw_rate_radps = -k.yaw_rate_radps;
    const auto a = contact::evaluate(p, k, load);
    const auto b = contact::evaluate(p, km, load);
    const double scale = 1e-12 * (1.0 + load.normal_load_N);
    ASSERT_NEAR(b.longitudinal_N, a.longitudinal_N, scale) << i;
    ASSERT_NEAR(b.lateral_N, -a.lateral_N, scale) << i;
    ASSERT_NEAR(b.moment_Nm, -a.moment_Nm, scale * (1.0 + v.track.contact_length_m)) << i;
    ASSERT_TRUE(std::isfinite(a.longitudinal_N) && std::isfinite(a.lateral_N) && std::isfinite(a.moment_Nm)) << i;
    // Friction never exceeds mu times the load.
    ASSERT_LE(std::abs(a.longitudinal_N), p.mu_longitudinal * load.normal_load_N * (1 + 1e-12) + 1e-9) << i;
    ASSERT_LE(std::abs(a.lateral_N), p.mu_lateral * load.normal_load_N * (1 + 1e-12) + 1e-9) << i;
  }
}
