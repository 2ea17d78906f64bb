#pragma once
// The drive interface the transient hull integration calls: an immutable DriveModel (parameters)
// and a separate DriveState (continuous states + one discrete mode). Independent of the hull.
// Equations, sign conventions, events and how to add a transmission: docs/driveline.md.
//
// Sign conventions (both sides alike):
//  * belt speed v (m/s): speed of the track assembly relative to its pads, + when driving forward
//    (contact::TrackKinematics::belt_speed_mps); v = omega_wheel * r for a drive wheel of radius r;
//  * track force F_L (N): longitudinal force the ground exerts on the track, + forward
//    (contact::TrackForces::longitudinal_N). The drive wheel delivers the torque M = F_L * r to its
//    track (Thuvesen 1997, eq. 3.17 / A.31), so F_L > 0 loads the driveline when it drives forward and
//    F_L * v is the power the driveline delivers to that track.
//
// Call sequence for an integrator (the events are simple zero crossings, located by the caller):
//   s = model.initial_state(v0);  model.resolve_mode(t0, s, F0);
//   loop: integrate derivatives() with s.mode frozen, ending every step exactly at breakpoints();
//         watch event_functions(): event k fires when g_k goes from > 0 (step start) to <= 0;
//         at a located event call handle_event(k, ...) with the state at (or just after) the
//         crossing; at a breakpoint call resolve_mode(...); then continue with the new mode.
// Within one mode derivatives() is smooth in the state, so an adaptive integrator never has to step
// across a kink; the discontinuities are exactly the events and the breakpoints.
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "trackdyn/core/model.hpp"
#include "trackdyn/core/variables.hpp"

namespace trackdyn::driveline {

// A left/right pair (m/s, N, N m, rad/s depending on use).
struct SidePair {
  double left = 0.0;
  double right = 0.0;
};

// The mutable part: continuous states (model-specific meaning and units, size model.state_size())
// and a discrete mode (model-specific, see mode_name(); 0 for drives without modes).
struct DriveState {
  std::vector<double> x;
  int mode = 0;
};

// Input k of `inputs` if it is set (not NaN), else `scheduled`.
inline double input_or(std::span<const double> inputs, std::size_t k, double scheduled) {
  return k < inputs.size() && inputs[k] == inputs[k] ? inputs[k] : scheduled;
}

// A read-only view of a state, so that an integrator can pass a slice of its own state vector.
// `inputs` (size input_variables().size(), or empty) are values set from outside between steps; NaN
// or an empty span means "use the drive's own schedule".
struct StateRef {
  std::span<const double> x;
  int mode = 0;
  std::span<const double> inputs = {};
  StateRef(std::span<const double> states, int discrete_mode, std::span<const double> u = {})
      : x(states), mode(discrete_mode), inputs(u) {}
  StateRef(const DriveState& s) : x(s.x), mode(s.mode) {}  // implicit on purpose
  // Input k if it is set, else `scheduled`.
  double input_or(std::size_t k, double scheduled) const { return driveline::input_or(inputs, k, scheduled); }
};

// What handle_event() / resolve_mode() did. `what` is static text ("brake locked", ...).
struct ModeChange {
  bool changed = false;
  int from = 0;
  int to = 0;
  std::string_view what;
};

inline constexpr double kNotDefined = std::numeric_limits<double>::quiet_NaN();

// Diagnostics at one instant. Power balance of every drive:
//   source_power_W = dissipated_power_W + track_power_W + dE/dt,  E = kinetic_energy_J.
struct DriveOutputs {
  SidePair belt_speed_mps;
  SidePair wheel_speed_radps{kNotDefined, kNotDefined};  // NaN when the drive-wheel radius is unknown
  SidePair wheel_torque_Nm{kNotDefined, kNotDefined};    // torque delivered to the track = F_L * r
  double track_power_W = 0.0;       // F_L,left v_left + F_L,right v_right
  double source_power_W = 0.0;      // engine (Um Mm wc), prescribed torques (T w); prescribed speeds: = track power
  double engine_torque_Nm = kNotDefined;  // Cletrac: Mm(t)
  double brake_torque_Nm = 0.0;     // torque of the brake on its drum, + opposing + drum rotation;
                                    // locked: the reaction torque the lock carries
  double brake_capacity_Nm = 0.0;   // largest torque the brake can carry now (kb * Mb(t))
  double dissipated_power_W = 0.0;  // brake: Mb * wb >= 0 (0 when locked)
  double kinetic_energy_J = 0.0;    // of the driveline's own inertias
};

// An inertia of the drive as the mass it puts on one belt (kg): a mode of the drive's states whose belt
// speed v obeys m dv/dt = -(dF/dv) v against each track's slip slope dF/dv. `origin` names the
// parameters ("carrier_inertia_kgm2 = 70 kg m^2 through track_side_ratio 3.2 and drive_wheel_radius_m
// 0.275 m"), for the time scales of the model the drive is part of.
struct BeltInertia {
  double mass_kg = 0.0;
  std::string origin;
};

// Base class of every drive (transmission). Public functions check sizes and forward to the private
// virtual hooks (non-virtual interface). A new transmission derives from it and implements the hooks;
// docs/driveline.md lists what each hook must guarantee. Size mismatches throw ConfigError (API misuse).
class DriveModel {
 public:
  virtual ~DriveModel() = default;

  // "prescribed_speeds", "prescribed_torques", "cletrac", ...
  std::string_view name() const { return do_name(); }
  // Number of continuous states.
  std::size_t state_size() const { return do_state_size(); }
  // Names and units of the continuous states (size state_size()).
  VariableList state_variables() const { return do_state_variables(); }
  // Inputs that may be set from outside between steps (they override the schedules while set).
  VariableList input_variables() const { return do_input_variables(); }
  // The schedules' values of those inputs at t (what acts while an input is not set).
  std::vector<double> scheduled_inputs(double t) const { return do_scheduled_inputs(t); }
  // Number of event functions (constant for a model).
  std::size_t event_count() const { return do_event_count(); }
  // Drive-wheel radius r (m) used for torques, when the drive has one.
  std::optional<double> drive_wheel_radius_m() const { return do_drive_wheel_radius(); }

  // State for straight running at vehicle speed v0 (m/s): both belts at v0, no relative motion in the
  // transmission. The mode is provisional: call resolve_mode() at the start time.
  DriveState initial_state(double v0_mps) const;
  // Belt speeds (m/s) of the left and right track.
  SidePair belt_speeds(double t, StateRef s) const;
  // dx/dt for the track forces F_L (N) acting on the drive wheels; dxdt.size() == state_size().
  void derivatives(double t, StateRef s, SidePair track_force_N, std::span<double> dxdt) const;
  // Event function values, g.size() == event_count(); an event fires when g_k falls from > 0 to <= 0.
  void event_functions(double t, StateRef s, SidePair track_force_N, std::span<double> g) const;
  // Applies event k located at time t (state at or just after the crossing): switches the mode and
  // may project the state (a locking drum is set to exactly zero speed).
  // `inputs` as in StateRef (empty: the schedules).
  ModeChange handle_event(std::size_t k, double t, std::span<double> x, int& mode, SidePair track_force_N,
                          std::span<const double> inputs = {}) const;
  ModeChange handle_event(std::size_t k, double t, DriveState& s, SidePair track_force_N,
                          std::span<const double> inputs = {}) const {
    return handle_event(k, t, std::span<double>(s.x), s.mode, track_force_N, inputs);
  }
  // Makes the mode consistent with (t, x, F): at the start, after every breakpoint and after an input
  // was set from outside (inputs may jump). Idempotent; returns changed = false when nothing had to change.
  ModeChange resolve_mode(double t, std::span<double> x, int& mode, SidePair track_force_N,
                          std::span<const double> inputs = {}) const;
  ModeChange resolve_mode(double t, DriveState& s, SidePair track_force_N, std::span<const double> inputs = {}) const {
    return resolve_mode(t, std::span<double>(s.x), s.mode, track_force_N, inputs);
  }
  // Diagnostics (speeds, torques, powers, energy).
  DriveOutputs outputs(double t, StateRef s, SidePair track_force_N) const;
  // Times where an input jumps or kinks (union over the drive's schedules), increasing.
  std::vector<double> breakpoints() const { return do_breakpoints(); }
  // Readable name of a discrete mode.
  std::string_view mode_name(int mode) const { return do_mode_name(mode); }
  // The drive's inertias reduced to the belts (empty: none, e.g. prescribed belt speeds), and the time
  // scales of its own (e.g. a regularised brake), with the parameters that set them.
  std::vector<BeltInertia> belt_inertias() const { return do_belt_inertias(); }
  std::vector<sim::TimeScale> time_scales() const { return do_time_scales(); }

 protected:
  DriveModel() = default;
  DriveModel(const DriveModel&) = default;
  DriveModel& operator=(const DriveModel&) = default;

 private:
  virtual std::string_view do_name() const = 0;
  virtual std::size_t do_state_size() const = 0;
  virtual std::size_t do_event_count() const { return 0; }
  virtual VariableList do_state_variables() const;
  virtual VariableList do_input_variables() const { return {}; }
  virtual std::vector<double> do_scheduled_inputs(double) const { return {}; }
  virtual std::optional<double> do_drive_wheel_radius() const = 0;
  virtual DriveState do_initial_state(double v0_mps) const = 0;
  virtual SidePair do_belt_speeds(double t, StateRef s) const = 0;
  virtual void do_derivatives(double t, StateRef s, SidePair track_force_N, std::span<double> dxdt) const = 0;
  virtual void do_event_functions(double, StateRef, SidePair, std::span<double>) const {}
  virtual ModeChange do_handle_event(std::size_t k, double t, std::span<double> x, int& mode, SidePair track_force_N,
                                     std::span<const double> inputs) const;
  virtual ModeChange do_resolve_mode(double, std::span<double>, int& mode, SidePair, std::span<const double>) const {
    return {false, mode, mode, {}};
  }
  virtual DriveOutputs do_outputs(double t, StateRef s, SidePair track_force_N) const = 0;
  virtual std::vector<double> do_breakpoints() const = 0;
  virtual std::string_view do_mode_name(int) const { return "continuous"; }
  virtual std::vector<BeltInertia> do_belt_inertias() const { return {}; }
  virtual std::vector<sim::TimeScale> do_time_scales() const { return {}; }
};

}  // namespace trackdyn::driveline
