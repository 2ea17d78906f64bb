#include "trackdyn/driveline/cletrac.hpp"

#include <fmt/format.h>

#include <limits>
#include <string>

#include "trackdyn/core/error.hpp"
#include "trackdyn/driveline/prescribed.hpp"  // resolve_drive_wheel_radius

namespace trackdyn::driveline {

namespace {
constexpr int kFwd = static_cast<int>(CletracMode::SlipForward);
constexpr int kBwd = static_cast<int>(CletracMode::SlipBackward);
constexpr int kLocked = static_cast<int>(CletracMode::Locked);
constexpr int kReg = static_cast<int>(CletracMode::Regularised);

// The load terms of the equations of motion:
//   A = Um Mm - (Mu + Mi)/Ut   (net torque on the carrier without the brake)
//   B = (Up/Ut)(Mu - Mi)       (net torque on the drum's relative coordinate without the brake)
struct Terms {
  double a, b;
};
}  // namespace

void CletracParams::check(const schema::Context& ctx) const {
  // Locked speed ratio U = (1 + Up)/(1 - Up): below Up = 1e-4 the locked turn is a straight line to
  // rounding (U - 1 < 2e-4, radius > 10^4 gauges) and the stationary calibration cannot find a circle.
  if (planetary_ratio < 1e-4)
    ctx.fail("planetary_ratio", fmt::format("expected a planetary ratio >= 1e-4 (smaller locks the brake into "
                                            "straight running: no turn to calibrate or steer), got {:g}",
                                            planetary_ratio));
  if (const double lo = brake_torque_Nm.min_value(); lo < 0.0)
    ctx.fail("brake_torque_Nm",
             fmt::format("expected brake torques >= 0 N m (the brake opposes the drum's motion; the side is "
                         "chosen by `turn`), got a minimum of {:g}",
                         lo));
}

CletracDrive::CletracDrive(CletracParams p, std::optional<double> vehicle_radius_m) : p_(std::move(p)) {
  schema::validate(p_);
  r_ = resolve_drive_wheel_radius(p_.drive_wheel_radius_m, vehicle_radius_m, "drive_wheel_radius_m");
}

double CletracDrive::locked_speed_ratio() const { return (1.0 + p_.planetary_ratio) / (1.0 - p_.planetary_ratio); }

SidePair CletracDrive::to_sides(double inner, double outer) const {
  return p_.turn == TurnSide::Left ? SidePair{inner, outer} : SidePair{outer, inner};
}
double CletracDrive::inner_of(SidePair s) const { return p_.turn == TurnSide::Left ? s.left : s.right; }
double CletracDrive::outer_of(SidePair s) const { return p_.turn == TurnSide::Left ? s.right : s.left; }

CletracKinematics CletracDrive::kinematics(std::span<const double> x) const {
  if (x.size() != 2) throw ConfigError({}, "drive state", fmt::format("drive 'cletrac': expected 2 entries, got {}", x.size()));
  CletracKinematics k;
  const double Up = p_.planetary_ratio, Ut = p_.track_side_ratio;
  k.carrier_radps = x[kCarrier];
  k.drum_radps = x[kDrum];
  k.engine_radps = p_.engine_side_ratio * x[kCarrier];
  const double rel = x[kDrum] - x[kCarrier];       // drum speed relative to the carrier
  k.inner_shaft_radps = x[kCarrier] + Up * rel;     // planetary (A.18)
  k.outer_shaft_radps = x[kCarrier] - Up * rel;     // differential (A.19): w2 + w4 = 2 wc
  k.inner_wheel_radps = k.inner_shaft_radps / Ut;
  k.outer_wheel_radps = k.outer_shaft_radps / Ut;
  if (k.inner_wheel_radps != 0.0) k.speed_ratio = k.outer_wheel_radps / k.inner_wheel_radps;
  else k.speed_ratio = k.outer_wheel_radps == 0.0 ? std::numeric_limits<double>::quiet_NaN()
                                                  : std::copysign(std::numeric_limits<double>::infinity(), k.outer_wheel_radps);
  return k;
}

double CletracDrive::engine_torque_Nm(double t, std::span<const double> u) const {
  return input_or(u, kEngineTorqueInput, p_.engine_torque_Nm.value(t));
}

double CletracDrive::brake_capacity_Nm(double t, std::span<const double> u) const {
  return p_.brake_factor * input_or(u, kBrakeTorqueInput, p_.brake_torque_Nm.value(t));
}

VariableList CletracDrive::do_input_variables() const {
  return {{"engine_torque_Nm", "N m", "engine torque Mm, + driving forward; overrides the schedule while set"},
          {"brake_torque_Nm", "N m",
           "steering-brake torque Mb >= 0 before brake_factor (capacity kb Mb); overrides the schedule while set",
           0.0}};
}

static Terms load_terms(const CletracParams& p, double r, double engine_torque, double inner_force, double outer_force) {
  const double Mi = inner_force * r, Mu = outer_force * r;
  return {p.engine_side_ratio * engine_torque - (Mu + Mi) / p.track_side_ratio,
          p.planetary_ratio / p.track_side_ratio * (Mu - Mi)};
}

double CletracDrive::lock_torque_Nm(double t, SidePair f, std::span<const double> u) const {
  const Terms q = load_terms(p_, r_, engine_torque_Nm(t, u), inner_of(f), outer_of(f));
  const double wc_dot_locked = (q.a - q.b) / (p_.carrier_inertia_kgm2 + p_.brake_inertia_kgm2);
  return q.b + p_.brake_inertia_kgm2 * wc_dot_locked;
}

CletracStationary CletracDrive::stationary_torques(double inner_force_N, double outer_force_N) const {
  CletracStationary s;
  s.inner_wheel_torque_Nm = inner_force_N * r_;
  s.outer_wheel_torque_Nm = outer_force_N * r_;
  const double Ut = p_.track_side_ratio;
  s.brake_torque_Nm = p_.planetary_ratio / Ut * (s.outer_wheel_torque_Nm - s.inner_wheel_torque_Nm);
  s.carrier_torque_Nm = s.brake_torque_Nm + (s.outer_wheel_torque_Nm + s.inner_wheel_torque_Nm) / Ut;
  s.engine_torque_Nm = s.carrier_torque_Nm / p_.engine_side_ratio;
  return s;
}

std::size_t CletracDrive::do_event_count() const { return p_.brake_law == BrakeLaw::LockEvent ? 1 : 0; }

static void check_mode(const CletracParams& p, int mode) {
  const bool ok = p.brake_law == BrakeLaw::Regularised ? true : (mode == kFwd || mode == kBwd || mode == kLocked);
  if (!ok) throw ConfigError({}, "drive mode", fmt::format("drive 'cletrac' (brake_law lock_event): invalid mode {}", mode));
}

DriveState CletracDrive::do_initial_state(double v0_mps) const {
  const double wc = v0_mps * p_.track_side_ratio / r_;
  const int mode = p_.brake_law == BrakeLaw::Regularised ? kReg : (v0_mps < 0.0 ? kBwd : kFwd);
  return {{wc, wc}, mode};
}

SidePair CletracDrive::do_belt_speeds(double, StateRef s) const {
  const CletracKinematics k = kinematics(s.x);
  return to_sides(k.inner_wheel_radps * r_, k.outer_wheel_radps * r_);
}

double CletracDrive::applied_brake_torque(double t, double drum_radps, int mode, std::span<const double> u) const {
  const double cap = brake_capacity_Nm(t, u);
  if (p_.brake_law == BrakeLaw::Regularised)
    return cap * drum_radps / std::hypot(drum_radps, p_.brake_regularisation_radps);
  return mode == kBwd ? -cap : cap;
}

void CletracDrive::do_derivatives(double t, StateRef s, SidePair f, std::span<double> dxdt) const {
  check_mode(p_, s.mode);
  const Terms q = load_terms(p_, r_, engine_torque_Nm(t, s.inputs), inner_of(f), outer_of(f));
  const double Jc = p_.carrier_inertia_kgm2, Jb = p_.brake_inertia_kgm2;
  if (p_.brake_law == BrakeLaw::LockEvent && s.mode == kLocked) {
    dxdt[kCarrier] = (q.a - q.b) / (Jc + Jb);
    dxdt[kDrum] = 0.0;
    return;
  }
  const double Mb = applied_brake_torque(t, s.x[kDrum], s.mode, s.inputs);
  const double wc_dot = (q.a - Mb) / Jc;
  dxdt[kCarrier] = wc_dot;
  dxdt[kDrum] = wc_dot + (q.b - Mb) / Jb;
}

void CletracDrive::do_event_functions(double t, StateRef s, SidePair f, std::span<double> g) const {
  check_mode(p_, s.mode);
  if (p_.brake_law == BrakeLaw::Regularised) return;  // no events
  if (s.mode == kLocked) g[0] = brake_capacity_Nm(t, s.inputs) - std::abs(lock_torque_Nm(t, f, s.inputs));
  else g[0] = s.mode == kBwd ? -s.x[kDrum] : s.x[kDrum];
}

ModeChange CletracDrive::release_if_overloaded(double t, int& mode, SidePair f, std::span<const double> u) const {
  const double lock = lock_torque_Nm(t, f, u);
  if (!(std::abs(lock) > brake_capacity_Nm(t, u))) return {false, mode, mode, {}};
  const int from = mode;
  mode = lock > 0.0 ? kFwd : kBwd;  // the drum starts to turn the way the excess torque pushes it
  return {true, from, mode, "brake released"};
}

ModeChange CletracDrive::drum_at_rest(double t, std::span<double> x, int& mode, SidePair f,
                                      std::span<const double> u) const {
  const int from = mode;
  const double cap = brake_capacity_Nm(t, u), lock = lock_torque_Nm(t, f, u);
  if (cap > 0.0 && std::abs(lock) <= cap) {
    x[kDrum] = 0.0;  // project the (tiny) overshoot of the located crossing
    mode = kLocked;
    return {true, from, mode, "brake locked"};
  }
  // The brake cannot hold the drum: it turns the way the net torque pushes it (the brake torque
  // then opposes that motion). Without any net torque it keeps its direction.
  int to = from;
  if (lock > 0.0) to = kFwd;
  else if (lock < 0.0) to = kBwd;
  if ((to == kFwd && x[kDrum] < 0.0) || (to == kBwd && x[kDrum] > 0.0)) x[kDrum] = 0.0;
  mode = to;
  return {to != from, from, to, to != from ? std::string_view("drum reversed") : std::string_view()};
}

ModeChange CletracDrive::do_handle_event(std::size_t, double t, std::span<double> x, int& mode, SidePair f,
                                         std::span<const double> u) const {
  check_mode(p_, mode);
  if (mode == kLocked) return release_if_overloaded(t, mode, f, u);
  return drum_at_rest(t, x, mode, f, u);
}

ModeChange CletracDrive::do_resolve_mode(double t, std::span<double> x, int& mode, SidePair f,
                                         std::span<const double> u) const {
  const int from = mode;
  if (p_.brake_law == BrakeLaw::Regularised) {
    mode = kReg;
    return {from != kReg, from, kReg, from != kReg ? std::string_view("regularised brake") : std::string_view()};
  }
  check_mode(p_, mode);
  if (mode == kLocked) {
    x[kDrum] = 0.0;  // a locked drum is at rest by definition
    return release_if_overloaded(t, mode, f, u);
  }
  if (x[kDrum] != 0.0) {
    mode = x[kDrum] > 0.0 ? kFwd : kBwd;  // a turning drum: the brake opposes its motion
    return {mode != from, from, mode, mode != from ? std::string_view("drum direction") : std::string_view()};
  }
  return drum_at_rest(t, x, mode, f, u);
}

DriveOutputs CletracDrive::do_outputs(double t, StateRef s, SidePair f) const {
  check_mode(p_, s.mode);
  const CletracKinematics k = kinematics(s.x);
  const double Fi = inner_of(f), Fo = outer_of(f);
  DriveOutputs o;
  o.belt_speed_mps = to_sides(k.inner_wheel_radps * r_, k.outer_wheel_radps * r_);
  o.wheel_speed_radps = to_sides(k.inner_wheel_radps, k.outer_wheel_radps);
  o.wheel_torque_Nm = to_sides(Fi * r_, Fo * r_);
  o.track_power_W = Fi * r_ * k.inner_wheel_radps + Fo * r_ * k.outer_wheel_radps;
  o.engine_torque_Nm = engine_torque_Nm(t, s.inputs);
  o.source_power_W = p_.engine_side_ratio * o.engine_torque_Nm * k.carrier_radps;
  o.brake_capacity_Nm = brake_capacity_Nm(t, s.inputs);
  const bool locked = p_.brake_law == BrakeLaw::LockEvent && s.mode == kLocked;
  o.brake_torque_Nm = locked ? lock_torque_Nm(t, f, s.inputs) : applied_brake_torque(t, k.drum_radps, s.mode, s.inputs);
  o.dissipated_power_W = locked ? 0.0 : o.brake_torque_Nm * k.drum_radps;
  const double rel = k.drum_radps - k.carrier_radps;
  o.kinetic_energy_J = 0.5 * p_.carrier_inertia_kgm2 * k.carrier_radps * k.carrier_radps +
                       0.5 * p_.brake_inertia_kgm2 * rel * rel;
  return o;
}

std::vector<double> CletracDrive::do_breakpoints() const {
  return merge_breakpoints(p_.engine_torque_Nm.breakpoints(), p_.brake_torque_Nm.breakpoints());
}

std::string_view CletracDrive::do_mode_name(int mode) const {
  switch (mode) {
    case kFwd: return "slip_forward";
    case kBwd: return "slip_backward";
    case kLocked: return "brake_locked";
    case kReg: return "regularised";
    default: return "invalid";
  }
}

// The drive's modes on the belts (derivation: docs/driveline.md, "Time scales"): slipping, the carrier
// moves both belts alike, sum v = 2 r wc / Ut, mass Ut^2 Jc / (2 r^2) on each; the drum moves them against
// each other, v_u - v_i = 2 r Up (wc - wb) / Ut, mass Ut^2 Jb / (2 r^2 Up^2); locked, both shafts move
// the belts in the ratio (1 - Up) : (1 + Up), mass Ut^2 (Jc + Jb) / (2 r^2 (1 + Up^2)).
std::vector<BeltInertia> CletracDrive::do_belt_inertias() const {
  const double Jc = p_.carrier_inertia_kgm2, Jb = p_.brake_inertia_kgm2;
  const double Up = p_.planetary_ratio, Ut = p_.track_side_ratio, r2 = r_ * r_;
  const std::string through = fmt::format("through track_side_ratio {:g} and drive_wheel_radius_m {:g} m", Ut, r_);
  std::vector<BeltInertia> out;
  const double mc = Ut * Ut * Jc / (2.0 * r2);
  out.push_back({mc, fmt::format("drive.cletrac.carrier_inertia_kgm2 = {:g} kg m^2 ({}: {:.3g} kg on each belt)", Jc,
                                 through, mc)});
  const double mb = Ut * Ut * Jb / (2.0 * r2 * Up * Up);
  out.push_back({mb, fmt::format("drive.cletrac.brake_inertia_kgm2 = {:g} kg m^2 ({}, planetary_ratio {:g}: {:.3g} kg on "
                                 "each belt)",
                                 Jb, through, Up, mb)});
  const double ml = Ut * Ut * (Jc + Jb) / (2.0 * r2 * (1.0 + Up * Up));
  out.push_back({ml, fmt::format("drive.cletrac.carrier_inertia_kgm2 + brake_inertia_kgm2 = {:g} kg m^2 with the drum "
                                 "locked ({}, planetary_ratio {:g}: {:.3g} kg on each belt)",
                                 Jc + Jb, through, Up, ml)});
  return out;
}

std::vector<sim::TimeScale> CletracDrive::do_time_scales() const {
  if (p_.brake_law != BrakeLaw::Regularised) return {};
  const double cap = p_.brake_factor * p_.brake_torque_Nm.max_value();
  if (!(cap > 0.0)) return {};
  const double Jc = p_.carrier_inertia_kgm2, Jb = p_.brake_inertia_kgm2;
  return {{Jc * Jb / (Jc + Jb) * p_.brake_regularisation_radps / cap,
           fmt::format("drive.cletrac.brake_regularisation_radps = {:g} rad/s with brake_inertia_kgm2 = {:g} kg m^2, "
                       "carrier_inertia_kgm2 = {:g} kg m^2 and a brake torque of {:.3g} N m (while the drum turns slower "
                       "than brake_regularisation_radps: regularised brake law)",
                       p_.brake_regularisation_radps, Jb, Jc, cap)}};
}

}  // namespace trackdyn::driveline
