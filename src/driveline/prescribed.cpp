#include "trackdyn/driveline/prescribed.hpp"

#include <fmt/format.h>

#include <string>

#include "trackdyn/core/error.hpp"

namespace trackdyn::driveline {

double resolve_drive_wheel_radius(const std::optional<double>& own, const std::optional<double>& vehicle,
                                  std::string_view field) {
  if (own) return *own;
  if (vehicle) {
    if (!(*vehicle > 0.0) || !std::isfinite(*vehicle))
      throw ConfigError({}, std::string(field), "the vehicle's drive-wheel radius must be a finite number > 0");
    return *vehicle;
  }
  throw ConfigError({}, std::string(field),
                    "missing: give the drive-wheel radius here or pass the vehicle's sprocket radius");
}

// ---- prescribed belt speeds ----
PrescribedSpeedsDrive::PrescribedSpeedsDrive(PrescribedSpeedsParams p, std::optional<double> vehicle_radius_m)
    : p_(std::move(p)) {
  schema::validate(p_);
  if (p_.drive_wheel_radius_m || vehicle_radius_m)
    r_ = resolve_drive_wheel_radius(p_.drive_wheel_radius_m, vehicle_radius_m, "drive_wheel_radius_m");
}

DriveState PrescribedSpeedsDrive::do_initial_state(double) const { return {}; }

SidePair PrescribedSpeedsDrive::do_belt_speeds(double t, StateRef s) const {
  return {s.input_or(0, p_.left_belt_speed_mps.value(t)), s.input_or(1, p_.right_belt_speed_mps.value(t))};
}

VariableList PrescribedSpeedsDrive::do_input_variables() const {
  return {{"left_belt_speed_mps", "m/s", "left belt speed; overrides the schedule while set"},
          {"right_belt_speed_mps", "m/s", "right belt speed; overrides the schedule while set"}};
}

DriveOutputs PrescribedSpeedsDrive::do_outputs(double t, StateRef s, SidePair f) const {
  DriveOutputs o;
  o.belt_speed_mps = do_belt_speeds(t, s);
  if (r_) {
    o.wheel_speed_radps = {o.belt_speed_mps.left / *r_, o.belt_speed_mps.right / *r_};
    o.wheel_torque_Nm = {f.left * *r_, f.right * *r_};
  }
  o.track_power_W = f.left * o.belt_speed_mps.left + f.right * o.belt_speed_mps.right;
  o.source_power_W = o.track_power_W;  // an ideal speed source supplies whatever the tracks take
  return o;
}

std::vector<double> PrescribedSpeedsDrive::do_breakpoints() const {
  return merge_breakpoints(p_.left_belt_speed_mps.breakpoints(), p_.right_belt_speed_mps.breakpoints());
}

// ---- prescribed drive-wheel torques ----
PrescribedTorquesDrive::PrescribedTorquesDrive(PrescribedTorquesParams p, std::optional<double> vehicle_radius_m)
    : p_(std::move(p)) {
  schema::validate(p_);
  r_ = resolve_drive_wheel_radius(p_.drive_wheel_radius_m, vehicle_radius_m, "drive_wheel_radius_m");
}

DriveState PrescribedTorquesDrive::do_initial_state(double v0_mps) const {
  return {{v0_mps / r_, v0_mps / r_}, 0};
}

SidePair PrescribedTorquesDrive::do_belt_speeds(double, StateRef s) const {
  return {s.x[kLeft] * r_, s.x[kRight] * r_};
}

void PrescribedTorquesDrive::do_derivatives(double t, StateRef s, SidePair f, std::span<double> dxdt) const {
  const double J = p_.wheel_inertia_kgm2;
  dxdt[kLeft] = (s.input_or(0, p_.left_torque_Nm.value(t)) - f.left * r_) / J;
  dxdt[kRight] = (s.input_or(1, p_.right_torque_Nm.value(t)) - f.right * r_) / J;
}

VariableList PrescribedTorquesDrive::do_state_variables() const {
  return {{"left_wheel_speed_radps", "rad/s", "left drive-wheel angular speed"},
          {"right_wheel_speed_radps", "rad/s", "right drive-wheel angular speed"}};
}

VariableList PrescribedTorquesDrive::do_input_variables() const {
  return {{"left_torque_Nm", "N m", "left drive-wheel torque; overrides the schedule while set"},
          {"right_torque_Nm", "N m", "right drive-wheel torque; overrides the schedule while set"}};
}

DriveOutputs PrescribedTorquesDrive::do_outputs(double t, StateRef s, SidePair f) const {
  DriveOutputs o;
  const double wl = s.x[kLeft], wr = s.x[kRight];
  o.belt_speed_mps = {wl * r_, wr * r_};
  o.wheel_speed_radps = {wl, wr};
  o.wheel_torque_Nm = {f.left * r_, f.right * r_};
  o.track_power_W = f.left * o.belt_speed_mps.left + f.right * o.belt_speed_mps.right;
  o.source_power_W = s.input_or(0, p_.left_torque_Nm.value(t)) * wl + s.input_or(1, p_.right_torque_Nm.value(t)) * wr;
  o.kinetic_energy_J = 0.5 * p_.wheel_inertia_kgm2 * (wl * wl + wr * wr);
  return o;
}

std::vector<double> PrescribedTorquesDrive::do_breakpoints() const {
  return merge_breakpoints(p_.left_torque_Nm.breakpoints(), p_.right_torque_Nm.breakpoints());
}

std::vector<BeltInertia> PrescribedTorquesDrive::do_belt_inertias() const {
  const double J = p_.wheel_inertia_kgm2, m = J / (r_ * r_);
  return {{m, fmt::format("drive.prescribed_torques.wheel_inertia_kgm2 = {:g} kg m^2 (through drive_wheel_radius_m {:g} m: "
                          "{:.3g} kg on each belt)",
                          J, r_, m)}};
}

}  // namespace trackdyn::driveline
