#pragma once
// Rigid hull in the ground plane (x, y, yaw) on two track modules (Thuvesen 1997) at +- half the gauge, with
// load transfer through the CoG height, on an inclined plane of any slope and direction.
// Equations and conventions: docs/transient.md.
//
// Frames: ground (X, Y) in the plane of the slope, Z normal to it; body axes x forward, y left, z up,
// origin at the CoG. Track modules use body axes (the tracks are parallel to the hull).
#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "trackdyn/contact/contact_model.hpp"
#include "trackdyn/contact/track_module.hpp"
#include "trackdyn/core/schema.hpp"
#include "trackdyn/core/terrain.hpp"
#include "trackdyn/core/vehicle.hpp"
#include "trackdyn/driveline/drive_model.hpp"

namespace trackdyn::dynamics {

enum class LoadTransfer {
  None,         // static loads only (CoG position and slope)
  QuasiStatic,  // plus the inertia forces of the current accelerations through the CoG height
  Suspension,   // through heave/pitch/roll of the hull on spring-dampers to each track (6 more states)
};

struct Slope {
  double angle_deg = 0.0;             // inclination of the plane
  double ascent_direction_deg = 0.0;  // direction of steepest ascent, from the ground X axis (CCW)

  template <class V>
  void visit(V& v) {
    v.field("angle_deg", angle_deg, {.unit = "deg", .doc = "inclination of the ground plane", .min = 0.0, .max = 90.0,
                                     .max_open = true});
    v.field("ascent_direction_deg", ascent_direction_deg,
            {.unit = "deg", .doc = "direction of steepest ascent, counter-clockwise from the ground X axis"});
  }
};

// The immutable model.
struct PlanarVehicle {
  double mass_kg = 0, yaw_inertia_kgm2 = 0;
  double cog_x_m = 0, cog_y_m = 0, cog_height_m = 0;  // CoG relative to the midpoint of the contact centres
  double gauge_m = 0;
  double gravity_mps2 = kStandardGravity;
  double slope_rad = 0, ascent_direction_rad = 0;
  double rolling_resistance = 0;  // SRR, opposing each track's longitudinal motion
  LoadTransfer load_transfer = LoadTransfer::QuasiStatic;
  contact::TrackModuleParams track;  // geometry and friction, both tracks alike (= contact->geometry())
  std::shared_ptr<const contact::ContactModel> contact;  // the contact model of both tracks
  // LoadTransfer::Suspension only (per track; inertias of the hull)
  double heave_k = 0, heave_c = 0, pitch_k = 0, pitch_c = 0, roll_inertia_kgm2 = 0, pitch_inertia_kgm2 = 0;
};

// Builds a contact model for one track from the shared geometry (road wheels, mu, drive-wheel radius).
using ContactFactory = std::function<std::shared_ptr<const contact::ContactModel>(const contact::TrackModuleParams&)>;

// Builds and validates the model (ConfigError naming vehicle./terrain. fields). The vehicle must give
// yaw_radius_of_gyration_m > 0. `drive_wheel_radius_m` (the drive's, when it has one) replaces the
// vehicle's sprocket radius; `contact` builds the contact model (default: the track module of Thuvesen (1997)).
PlanarVehicle make_planar_vehicle(const Vehicle& vehicle, const Terrain& terrain, const Slope& slope,
                                  LoadTransfer load_transfer, contact::FrictionLaw law, double regularisation_speed_mps,
                                  std::optional<double> drive_wheel_radius_m = {}, const ContactFactory& contact = {});

// Hull state: CoG position and heading in ground axes, velocities in body axes; with the suspension
// option also heave (up), roll (about +x) and pitch (about +y, nose down) of the hull relative to the
// tracks, measured from static equilibrium (small angles).
struct HullState {
  double x_m = 0, y_m = 0, heading_rad = 0;
  double u_mps = 0, v_mps = 0, yaw_rate_radps = 0;
  double heave_m = 0, heave_rate_mps = 0, roll_rad = 0, roll_rate_radps = 0, pitch_rad = 0, pitch_rate_radps = 0;
};
inline constexpr std::size_t kHullStates = 12;

// Everything the hull equations produce at one instant.
struct HullEvaluation {
  double ax_mps2 = 0, ay_mps2 = 0;  // CoG acceleration in body axes (inertial)
  double yaw_acceleration_radps2 = 0;
  double du_dt = 0, dv_dt = 0;      // body-velocity derivatives
  double heave_acceleration_mps2 = 0, roll_acceleration_radps2 = 0, pitch_acceleration_radps2 = 0;  // suspension
  contact::TrackForces left, right;
  double rolling_resistance_left_N = 0, rolling_resistance_right_N = 0;  // opposing each track's motion
  double load_left_N = 0, load_right_N = 0;  // normal load per track
  double load_centre_x_m = 0;                // resultant of each track's load, from its contact centre, + forward
  double load_centre_right_x_m = 0;          // the right track's (differs from the left's only with suspension)
  int load_iterations = 0;                   // track-module evaluation passes (load transfer, wheel lift)
  bool track_unloaded = false;               // one track's load reached zero (tip-over onset)
  bool load_transfer_converged = true;       // the load-transfer passes agreed (else the last pass is returned)
  double load_left_unclamped_N = 0;          // quasi-static: the left load the final accelerations call for
  double load_centre_final_x_m = 0;          // quasi-static: the load centre they call for (not clamped)
  bool at_lift_off = false;                  // not converged, passes alternating between a track lifted and
                                             // loaded: the solution is the lift-off itself
  bool load_centre_outside = false;          // the load centre would lie behind the rear or ahead of the front
                                             // road wheel (clamped there): the hull pitches over that wheel
};

// The contact models' own states of both tracks (slices of the caller's state vector) and where their
// derivatives go; empty for stateless contact models.
struct ContactStates {
  std::span<const double> left, right;
  std::span<double> dleft, dright;
  const soft::RutGrid* ruts = nullptr;  // terrain memory for contact models that read it (soft_soil)
};

// Hull equations for belt speeds (left, right). `wheels_left/right` (size n, optional) get per-wheel
// forces.
HullEvaluation evaluate_hull(const PlanarVehicle& m, const HullState& s, driveline::SidePair belt_speeds_mps,
                             const ContactStates& contact_states, contact::WheelForce* wheels_left = nullptr,
                             contact::WheelForce* wheels_right = nullptr);
// The same for a stateless contact model.
HullEvaluation evaluate_hull(const PlanarVehicle& m, const HullState& s, driveline::SidePair belt_speeds_mps,
                             contact::WheelForce* wheels_left = nullptr, contact::WheelForce* wheels_right = nullptr);

// The longitudinal ground forces each drive wheel must react: the friction force F_L on its belt.
// Rolling resistance is an external resistance on the hull (it retards the hull at SRR g and
// dissipates SRR G u); the drive pays for it through the traction F_L that balances it, not as a
// second load (which, added with its sign, would push the belts and feed energy in).
inline driveline::SidePair drive_forces(const HullEvaluation& e) {
  return {e.left.longitudinal_N, e.right.longitudinal_N};
}

// Positions of the two contact centres relative to the CoG in body axes.
struct TrackPlacement {
  double x_m, y_left_m, y_right_m;
};
TrackPlacement track_placement(const PlanarVehicle& m);
// Kinematics of the left and right tracks' contacts (in track axes) for hull state s and belt speeds,
// with each contact centre's place and heading on the ground.
std::array<contact::TrackKinematics, 2> track_kinematics(const PlanarVehicle& m, const HullState& s,
                                                         driveline::SidePair belt_speeds_mps);

// Kinetic energy of the hull (translation + yaw) and its momenta in ground axes.
double hull_kinetic_energy(const PlanarVehicle& m, const HullState& s);
std::array<double, 3> hull_momentum(const PlanarVehicle& m, const HullState& s);  // px, py, Lz about origin

}  // namespace trackdyn::dynamics
