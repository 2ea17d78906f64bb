#pragma once
// The two simplest drives: belt speeds prescribed as functions of time (no states), and sprocket
// torques prescribed as functions of time acting on a drive-wheel inertia per side. docs/driveline.md.
#include <cmath>
#include <optional>
#include <string_view>

#include "trackdyn/core/schema.hpp"
#include "trackdyn/driveline/drive_model.hpp"
#include "trackdyn/driveline/schedule.hpp"

namespace trackdyn::driveline {

struct PrescribedSpeedsParams {
  Schedule left_belt_speed_mps;
  Schedule right_belt_speed_mps;
  std::optional<double> drive_wheel_radius_m;  // only for the wheel speed/torque diagnostics

  template <class V>
  void visit(V& v) {
    v.group("left_belt_speed_mps", left_belt_speed_mps, "left track belt speed v(t), m/s, + driving forward");
    v.group("right_belt_speed_mps", right_belt_speed_mps, "right track belt speed v(t), m/s, + driving forward");
    v.field("drive_wheel_radius_m", drive_wheel_radius_m,
            {.unit = "m", .doc = "drive-wheel radius for the torque diagnostics (absent: the vehicle's sprocket radius)", .min = 0.0, .max = 1e3, .min_open = true, .plausible_min = 0.05, .plausible_max = 1.5});
  }
};

// No continuous states, no events: v_left(t), v_right(t) straight from the schedules.
class PrescribedSpeedsDrive final : public DriveModel {
 public:
  // Validates `p` (ConfigError). `vehicle_radius_m` is used when p.drive_wheel_radius_m is absent.
  explicit PrescribedSpeedsDrive(PrescribedSpeedsParams p, std::optional<double> vehicle_radius_m = {});
  const PrescribedSpeedsParams& params() const { return p_; }

 private:
  std::string_view do_name() const override { return "prescribed_speeds"; }
  std::size_t do_state_size() const override { return 0; }
  std::optional<double> do_drive_wheel_radius() const override { return r_; }
  DriveState do_initial_state(double v0_mps) const override;
  SidePair do_belt_speeds(double t, StateRef s) const override;
  VariableList do_input_variables() const override;
  std::vector<double> do_scheduled_inputs(double t) const override {
    return {p_.left_belt_speed_mps.value(t), p_.right_belt_speed_mps.value(t)};
  }
  void do_derivatives(double, StateRef, SidePair, std::span<double>) const override {}
  DriveOutputs do_outputs(double t, StateRef s, SidePair track_force_N) const override;
  std::vector<double> do_breakpoints() const override;

  PrescribedSpeedsParams p_;
  std::optional<double> r_;
};

struct PrescribedTorquesParams {
  Schedule left_torque_Nm;
  Schedule right_torque_Nm;
  double wheel_inertia_kgm2 = std::nan("");  // J, each side, reduced to the drive wheel
  std::optional<double> drive_wheel_radius_m;

  template <class V>
  void visit(V& v) {
    v.group("left_torque_Nm", left_torque_Nm, "left drive-wheel torque T(t), N m, + driving forward");
    v.group("right_torque_Nm", right_torque_Nm, "right drive-wheel torque T(t), N m, + driving forward");
    v.field("wheel_inertia_kgm2", wheel_inertia_kgm2,
            {.unit = "kg m^2", .doc = "rotational inertia of one side's drive train, reduced to its drive wheel", .min = 0.0, .min_open = true, .required = true, .plausible_min = 0.01, .plausible_max = 1e4});
    v.field("drive_wheel_radius_m", drive_wheel_radius_m,
            {.unit = "m", .doc = "drive-wheel radius r, torque = F_L r (absent: the vehicle's sprocket radius)",
             .min = 0.0, .max = 1e3, .min_open = true, .plausible_min = 0.05, .plausible_max = 1.5});
  }
};

// States x = [w_left, w_right] (rad/s, drive-wheel speeds); J dw/dt = T(t) - F_L r; v = w r.
class PrescribedTorquesDrive final : public DriveModel {
 public:
  static constexpr std::size_t kLeft = 0, kRight = 1;
  // Validates `p` (ConfigError); throws when neither p nor `vehicle_radius_m` give a radius.
  explicit PrescribedTorquesDrive(PrescribedTorquesParams p, std::optional<double> vehicle_radius_m = {});
  const PrescribedTorquesParams& params() const { return p_; }
  double radius_m() const { return r_; }

 private:
  std::string_view do_name() const override { return "prescribed_torques"; }
  std::size_t do_state_size() const override { return 2; }
  std::optional<double> do_drive_wheel_radius() const override { return r_; }
  DriveState do_initial_state(double v0_mps) const override;
  SidePair do_belt_speeds(double t, StateRef s) const override;
  void do_derivatives(double t, StateRef s, SidePair track_force_N, std::span<double> dxdt) const override;
  VariableList do_state_variables() const override;
  VariableList do_input_variables() const override;
  std::vector<double> do_scheduled_inputs(double t) const override {
    return {p_.left_torque_Nm.value(t), p_.right_torque_Nm.value(t)};
  }
  DriveOutputs do_outputs(double t, StateRef s, SidePair track_force_N) const override;
  std::vector<double> do_breakpoints() const override;
  std::vector<BeltInertia> do_belt_inertias() const override;

  PrescribedTorquesParams p_;
  double r_ = 0.0;
};

// The radius a drive uses: its own field when given, else the vehicle's; ConfigError naming `field`
// when neither is available.
double resolve_drive_wheel_radius(const std::optional<double>& own, const std::optional<double>& vehicle,
                                  std::string_view field);

}  // namespace trackdyn::driveline
