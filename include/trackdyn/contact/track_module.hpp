#pragma once
// The track module of Thuvesen 1997 (Thuvesen 1997, ch. 3-4 and Appendix A): a planar track-ground force
// element, like a tyre model. A pure function: track kinematics + normal load + parameters -> forces,
// moment and diagnostics. Equations, conventions and the friction regularisation: docs/track_module.md.
//
// Track axes: origin at the contact mid-point C, x forward along the track, y to the left, z up;
// yaw rate positive counter-clockwise seen from above. Forces are those the ground exerts on the track.
#include <cstddef>
#include <span>
#include <vector>

#include "trackdyn/core/schema.hpp"
#include "trackdyn/core/terrain.hpp"
#include "trackdyn/core/vehicle.hpp"

namespace trackdyn::soft {
class RutGrid;  // terrain memory (terrain/rut_grid.hpp)
}  // namespace trackdyn::soft

namespace trackdyn::contact {

// Most road wheels one module may have: evaluate() keeps the loads in a stack buffer of this size
// (no heap allocation); validate() rejects more.
inline constexpr std::size_t kMaxRoadWheels = 512;

// How utilised friction depends on sliding speed (Thuvesen 1997, ch. 4 / Fig. 4.1).
enum class FrictionLaw {
  LinearSaturated,  // mu * min(1, |v| / v_reg): linear below the regularisation speed, Coulomb above
  Smooth,           // mu * |v| / sqrt(|v|^2 + v_reg^2)
};

struct TrackModuleParams {
  double contact_length_m = 1.6;
  std::vector<double> wheel_x_m;  // road-wheel positions from C, + forward, rear to front (n >= 2)
  double mu_longitudinal = 0.8;   // mu_L
  double mu_lateral = 0.8;        // mu_T
  double front_track_angle_rad = 0.0;  // alpha of the free span at the front (wheel-lift term)
  double rear_track_angle_rad = 0.0;
  double drive_wheel_radius_m = 0.275;  // D_drive / 2 (eq. 3.17)
  FrictionLaw law = FrictionLaw::LinearSaturated;
  double regularisation_speed_mps = 0.01;  // v_reg
};

struct TrackKinematics {
  double vx_mps = 0.0;       // velocity of C along the track (absolute, in track axes)
  double vy_mps = 0.0;       // velocity of C across the track
  double yaw_rate_radps = 0.0;
  double belt_speed_mps = 0.0;  // v_rel: assembly relative to pads, + when driving forward (eq. 3.4)
  // Where C is on the ground (ground axes X, Y) and the heading of the track's x axis from X: contact
  // models with terrain memory (soft_soil) place their cells on the ground with it; others ignore it.
  double ground_x_m = 0.0, ground_y_m = 0.0, heading_rad = 0.0;
  // The terrain memory (ruts) the contact reads, or none (virgin ground). Read-only here: it changes
  // only after accepted steps (ContactModel::press).
  const soft::RutGrid* ruts = nullptr;
};

struct TrackLoad {
  double normal_load_N = 0.0;  // G, total normal load on this track (>= 0)
  double load_centre_x_m = 0.0;  // position of the resultant normal load from C, + forward
  double tension_force_N = 0.0;  // F_L used for the wheel-lift term dG = F_L sin(alpha) (eq. 3.2);
                                 // the leading wheel is the front one for F_L >= 0
};

enum class LoadStatus {
  Linear,    // eq. 3.1 / A.14 holds: all wheels loaded
  Reshaped,  // one or more end wheels unloaded to zero (lift-off); total and centre preserved
  Clamped,   // the load centre lies outside the outermost wheels: all load on that end wheel
};

struct WheelForce {
  double x_m;          // position from C
  double normal_N;     // >= 0
  double fx_N, fy_N;   // friction on the track at this wheel
  double slide_vx_mps, slide_vy_mps;  // pad sliding velocity relative to ground
};

struct TrackForces {
  // F_L: the longitudinal force the ground exerts through the belt (what the drive wheel reacts).
  double longitudinal_N = 0.0;
  double lateral_N = 0.0;       // F_T
  double moment_Nm = 0.0;       // M about C (about +z)
  // Longitudinal ground force on the track that does not pass through the belt (soft soil: the
  // compaction resistance of the rut, pressing on the running gear), + forward; acts on the hull like
  // the rolling resistance. Its moment about C is in moment_Nm. 0 on hard ground.
  double motion_resistance_N = 0.0;
  double drive_torque_Nm = 0.0;  // M_drive = F_L * D/2 (eq. 3.17)
  // Spin pole (instantaneous centre of the pads' sliding motion) in track axes.
  bool spin_pole_at_infinity = true;  // |yaw rate| below 1e-12 rad/s
  double spin_pole_x_m = 0.0, spin_pole_y_m = 0.0;
  LoadStatus load_status = LoadStatus::Linear;
  int regularised_wheels = 0;  // wheels sliding slower than v_reg (regularisation engaged)
  double wheel_lift_N = 0.0;   // load actually removed from the leading wheel by the wheel-lift term
                               // (<= |tension_force_N| sin(alpha); less when the wheel lifts off or
                               // when the centre would otherwise leave the remaining wheels)
  // Sensitivities of F_L and F_T to the normal load G (N per N) and to the load centre x_c (N per m)
  // at this load and kinematics, where the model gives them (has_load_sensitivities). The hull's
  // load-transfer iteration uses them in place of finite differences.
  // Where given, the forces are bilinear in (G, x_c) near this load, with the mixed derivatives
  // d2F/(dG dx_c) (per m): the iteration then solves its quadratic model exactly.
  bool has_load_sensitivities = false;
  double dFL_dG = 0.0, dFT_dG = 0.0;
  double dFL_dxc_N_per_m = 0.0, dFT_dxc_N_per_m = 0.0;
  double d2FL_dG_dxc_per_m = 0.0, d2FT_dG_dxc_per_m = 0.0;
};

const char* to_string(LoadStatus s);

// Normal load per road wheel: linear profile (eq. 3.1 / A.14) with the wheel-lift term, reshaped so
// that no wheel carries a negative load while the total and its centre stay as given.
// Writes n = wheel_x_m.size() loads into `loads_N`.
LoadStatus distribute_normal_load(const TrackModuleParams& p, const TrackLoad& load, double* loads_N);

// Evaluates the module. `wheels` (optional) receives per-wheel forces (size n).
TrackForces evaluate(const TrackModuleParams& p, const TrackKinematics& k, const TrackLoad& load,
                     WheelForce* wheels = nullptr);

// The same evaluation in two parts, for many loads at one kinematics (the hull's load-transfer passes):
// prepare() writes the load-independent part (friction per newton of load at every wheel and its
// moments; prepared_size(p) values) into `part`; evaluate_prepared() then costs O(1) for a linear load
// profile and O(wheels) otherwise. evaluate() is prepare() + evaluate_prepared() on a stack buffer, so
// both give identical numbers. ConfigError if `part` is too small.
std::size_t prepared_size(const TrackModuleParams& p);
void prepare(const TrackModuleParams& p, const TrackKinematics& k, std::span<double> part);
TrackForces evaluate_prepared(const TrackModuleParams& p, const TrackKinematics& k, const TrackLoad& load,
                              std::span<const double> part, WheelForce* wheels = nullptr);

// Spin pole of the pads' sliding field from the track kinematics (rigid track: the same for every contact
// model): x = -vy/w, y = (vx - v_belt)/w, or at infinity for |w| < 1e-12 rad/s. Sets the three fields of f.
void set_spin_pole(const TrackKinematics& k, TrackForces& f);

// Throws ConfigError naming the field when parameters are invalid (n < 2, unsorted wheels, mu <= 0, ...).
void validate(const TrackModuleParams& p);

// Parameters for one track of `vehicle` on `terrain`: contact length, road-wheel positions
// (Track::wheel_positions), mu_L / mu_T, the free-span angles (deg -> rad) and the sprocket radius as
// the drive-wheel radius. Validated; a ConfigError names the vehicle./terrain. field it comes from.
TrackModuleParams make_track_module_params(const Vehicle& vehicle, const Terrain& terrain,
                                           FrictionLaw law = FrictionLaw::LinearSaturated,
                                           double regularisation_speed_mps = 0.01);

}  // namespace trackdyn::contact
