#pragma once
// Stationary circular motion of the planar vehicle with its belts in a fixed speed ratio, solved
// directly as a nonlinear system of the steady hull equations (not by simulating until it settles).
// Equations, method and the status when no circle exists: docs/transient.md, "Stationary circle".
#include <complex>
#include <string>
#include <vector>

#include "trackdyn/models/planar/planar_vehicle.hpp"

namespace trackdyn::dynamics {

enum class StationaryStatus {
  Stable,               // a stationary circle at the requested speed; all eigenvalues in the left half-plane
  Unstable,             // the circle exists (equilibrium) but a small disturbance grows: runs do not settle on it
  BeyondFrictionLimit,  // the requested speed cannot be reached at this speed ratio: friction is exhausted
  NoCircle,             // no stationary circle for another reason (slope, straight running, no steady state)
};
const char* to_string(StationaryStatus s);

struct StationaryCircleResult {
  StationaryStatus status = StationaryStatus::NoCircle;
  std::string reason;  // why it is not Stable (empty when it is)
  bool found() const { return status == StationaryStatus::Stable || status == StationaryStatus::Unstable; }

  // The circle (valid when found()).
  double belt_inner_mps = 0, belt_outer_mps = 0;
  double yaw_rate_radps = 0, radius_m = 0, side_slip_rad = 0, speed_mps = 0;
  double force_inner_N = 0, force_outer_N = 0;  // longitudinal forces the drive wheels react (F_L + rolling resistance)
  double lateral_acceleration_mps2 = 0;         // V r, towards the centre of the circle
  HullState hull;                               // heading 0 at the origin; suspension deflections when modelled
  // Linearised hull dynamics about the circle at fixed belt speeds (u, v, r and, with the suspension,
  // heave/roll/pitch and their rates): eigenvalues in 1/s, and the largest real part.
  std::vector<std::complex<double>> eigenvalues;
  double largest_eigenvalue_real_per_s = 0;

  // Along the continuation in belt speed: the highest CoG speed met at this speed ratio (the friction
  // limit when the status is BeyondFrictionLimit) and that state's lateral acceleration.
  double max_speed_mps = 0, max_speed_lateral_acceleration_mps2 = 0;
  double residual = 0;   // largest scaled residual at the solution (accelerations / g)
  int iterations = 0;    // Newton iterations, all stages
  int evaluations = 0;   // evaluate_hull calls, all stages
};

// Belt speeds inner = 2 W / (1 + U), outer = U inner (U = `speed_ratio` = outer/inner, inner track on
// the left when `left_inner`), with the mean belt speed W and the hull velocity (u, v, r) such that the
// hull accelerations vanish and the CoG speed is `speed_mps`. The ordinary circles end at the friction
// limit: the first maximum of the CoG speed along the belt speed, or where the side-slip has grown by
// more than `max_side_slip_growth_deg` from the slow circle's (a sideways drift; the default is the
// transient runs' spin-out criterion). Bad arguments (speed not > 0, U not >= 1, a model that is not
// valid) throw ConfigError; everything physical is a status.
StationaryCircleResult solve_stationary_circle(const PlanarVehicle& model, double speed_mps, double speed_ratio,
                                               bool left_inner, double max_side_slip_growth_deg = 30.0);

}  // namespace trackdyn::dynamics
