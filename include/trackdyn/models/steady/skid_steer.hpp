#pragma once
// Steady-state low-speed skid steer (Merritt/Steeds as taught at RMCS; Purdy & Wormell 2004).
// Equations, derivation, assumptions and sign conventions: docs/steady_state.md.
// Non-dimensional quantities carry a trailing prime in the docs: X' = X/(mu Z), M' = M/(mu Z L).
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "trackdyn/core/schema.hpp"
#include "trackdyn/core/terrain.hpp"
#include "trackdyn/core/vehicle.hpp"

namespace trackdyn::steady {

// ---- One track (uniform load, isotropic Coulomb friction, rigid ground) ----
// X'(beta) = beta * asinh(1/|beta|): odd, X'(0) = 0, X'(+-inf) = +-1.
double track_force(double beta);
// M'(beta) = [sqrt(1+beta^2) - beta^2 asinh(1/|beta|)] / 2: even, M'(0) = 1/2, M'(+-inf) = 0.
double slew_moment(double beta);
// dX'/dbeta = asinh(1/|beta|) - 1/sqrt(1+beta^2) > 0. Note dM'/dX' = -beta exactly.
double track_force_slope(double beta);
// Inverse beta(X') for X' in [-1, 1] (+-inf at +-1). Throws ConfigError (field track_force) outside or for NaN.
double slip_radius(double track_force);

// ---- Two tracks: longitudinal X'o + X'i = X'e and yaw (C/L)(X'o - X'i) = M'o + M'i ----
struct TrackPair {
  double beta_outer = 0, beta_inner = 0;
  double force_outer = 0, force_inner = 0;    // X'
  double moment_outer = 0, moment_inner = 0;  // M'
};

struct PairSolution {
  bool steerable = false;
  TrackPair tracks;
  double limit = 0;  // largest |X'e| that still steers for this C/L
  int iterations = 0;
};

// Largest operating condition X'e that still steers for geometric ratio C/L (Purdy & Wormell's Fig. 6);
// the smallest is its negative. In (0, 2).
double operating_condition_limit(double geometric_ratio);
// Solves both tracks for C/L > 0 and X'e. Outside (-limit, limit): steerable = false.
PairSolution solve_track_pair(double geometric_ratio, double operating_condition);
// Same, with the limit already known (sweeps over X'e at one C/L).
PairSolution solve_track_pair(double geometric_ratio, double operating_condition, double limit);

// X'e from gradient, specific rolling resistance and longitudinal acceleration (they add):
// X'e = Xe/(mu Z), Z = W cos(theta)/2  =>  X'e = (2/mu) [tan(theta) + SRR + a/(g cos(theta))].
double operating_condition(double mu, double gradient_rad, double specific_rolling_resistance,
                           double acceleration_mps2, double gravity_mps2);

// ---- The full analysis (Purdy & Wormell's flow chart, Fig. 10) ----
struct SteadyCase {
  std::optional<double> steer_ratio;  // n = omega_o / omega_i > 1 ...
  std::optional<double> radius_m;     // ... or the radius of turn to the vehicle centre-line
  double speed_mps = 1.0;             // vehicle speed along its path (centre-line)
  double gradient_deg = 0.0;          // uphill positive
  double acceleration_mps2 = 0.0;     // along the path
  std::optional<double> available_power_kW;  // when given, acceleration is solved for (iteration)

  template <class V>
  void visit(V& v) {
    v.field("steer_ratio", steer_ratio, {.doc = "outer/inner sprocket speed ratio n", .min = 1.0, .min_open = true});
    v.field("radius_m", radius_m, {.unit = "m", .doc = "radius of turn to the vehicle centre-line", .min = 0.0, .max = 1e7, .min_open = true, .plausible_min = 0.5, .plausible_max = 1e4});
    v.field("speed_mps", speed_mps, {.unit = "m/s", .doc = "vehicle speed", .min = 0.0, .max = 1e3, .plausible_max = 30.0});
    v.field("gradient_deg", gradient_deg, {.unit = "deg", .doc = "slope of the ground along the path, uphill +", .min = -90.0,
                                           .max = 90.0, .min_open = true, .max_open = true});
    v.field("acceleration_mps2", acceleration_mps2, {.unit = "m/s^2", .doc = "longitudinal acceleration", .min = -1e3, .max = 1e3, .plausible_min = -10.0, .plausible_max = 10.0});
    v.field("available_power_kW", available_power_kW,
            {.unit = "kW", .doc = "prescribed sprocket power; the acceleration it supports is solved", .min = 0.0, .max = 1e6, .plausible_max = 3000.0});
  }
  void check(const schema::Context& ctx) const;
};

enum class Status {
  Ok,
  NotSteerable,          // |X'e| beyond the limit for this C/L: the radius of turn would be infinite
  RadiusUnreachable,     // requested radius needs the inner sprocket to stop or reverse (n <= 1 or < 0)
  PowerBeyondSteering,   // the power would accelerate past the steering limit
  EnginePowerExceeded,   // computed, but needs more power than the vehicle's driveline.engine_power_kW
  NumericalFailure,      // a derived quantity is not finite (inputs at the edge of double range)
  PhysicallyImpossible,  // computed, but beyond any vehicle (a sprocket above 1e5 rad/s: a unit slip?)
};
const char* to_string(Status s);

struct SteadyResult {
  Status status = Status::Ok;
  std::string message;  // why, for any status but Ok
  // non-dimensional
  double geometric_ratio = 0;            // C/L
  double operating_condition = 0;        // X'e
  double operating_condition_limit = 0;  // +- limit on X'e
  TrackPair tracks;
  // dimensional
  double normal_load_per_track_N = 0;  // Z
  double force_outer_N = 0, force_inner_N = 0;
  double torque_outer_Nm = 0, torque_inner_Nm = 0;
  double steer_ratio = 0, radius_m = 0, speed_mps = 0, acceleration_mps2 = 0;
  double yaw_rate_radps = 0;
  double sprocket_speed_outer_radps = 0, sprocket_speed_inner_radps = 0;
  double slip_factor = 0;
  double power_regenerative_W = 0, power_non_regenerative_W = 0;
  double power_required_W = 0;  // for the vehicle's steering transmission
  double lateral_acceleration_mps2 = 0;
  bool beyond_low_speed_validity = false;  // lateral acceleration above 0.3 g
  int iterations = 0;

  bool ok() const { return status == Status::Ok; }
  // Every number is computed and finite (ok, or ok but beyond the engine's power).
  bool computed() const {
    return status == Status::Ok || status == Status::EnginePowerExceeded || status == Status::PhysicallyImpossible;
  }
};

// Lateral acceleration above which the method is outside its stated validity (Purdy & Wormell 2004: ~0.3 g).
inline constexpr double kLowSpeedLateralLimit_mps2 = 3.0;

// The prepared analysis for one vehicle on one terrain (validated once, C/L and its limit cached).
class Model {
 public:
  // Throws ConfigError (field path prefixed vehicle./terrain.) for invalid or unsupported inputs.
  Model(Vehicle vehicle, Terrain terrain);
  // One case: validates it (ConfigError), then returns the full result set.
  SteadyResult solve(const SteadyCase& c) const;
  // Batch entry point: many cases in, one result per case out (all validated before any is solved).
  std::vector<SteadyResult> solve_batch(std::span<const SteadyCase> cases) const;

  const Vehicle& vehicle() const { return vehicle_; }
  const Terrain& terrain() const { return terrain_; }
  double geometric_ratio() const { return c_; }
  double operating_condition_limit() const { return limit_; }

 private:
  SteadyResult evaluate(const SteadyCase& c, double acceleration_mps2) const;
  SteadyResult solve_for_power(const SteadyCase& c) const;
  // Engine-power limit and the finiteness guard, applied to every result leaving the model.
  SteadyResult finish(SteadyResult r) const;
  Vehicle vehicle_;
  Terrain terrain_;
  double L_ = 0, C_ = 0, c_ = 0, limit_ = 0;
};

// Convenience: Model(vehicle, terrain).solve(c).
SteadyResult solve(const Vehicle& vehicle, const Terrain& terrain, const SteadyCase& c);
// Convenience: Model(vehicle, terrain).solve_batch(cases).
std::vector<SteadyResult> solve_batch(const Vehicle& vehicle, const Terrain& terrain, std::span<const SteadyCase> cases);

}  // namespace trackdyn::steady
