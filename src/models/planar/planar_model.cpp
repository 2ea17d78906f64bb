#include "trackdyn/models/planar/planar_model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

#include "trackdyn/core/error.hpp"
#include "trackdyn/terrain/rut_grid.hpp"

namespace trackdyn::dynamics {

namespace {
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The drive forces of the last derivative evaluation and where it was made. The integrator's last
// evaluation of an accepted step is at the step's end, where the event functions are evaluated next:
// they reuse it instead of evaluating the hull again. Only an exact (bitwise) match of time, state,
// mode and inputs is reused, so results do not depend on it.
struct LastForces {
  bool valid = false;
  double t = 0.0;
  int mode = 0;
  std::vector<double> x, inputs;
  driveline::SidePair forces{};
  contact::TrackLoad loads[2]{};  // the tracks' loads there (after_step presses the ground with them)

  static bool same(std::span<const double> a, const std::vector<double>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
  }
  bool matches(double t_now, std::span<const double> x_now, int mode_now, std::span<const double> in) const {
    return valid && std::memcmp(&t, &t_now, sizeof t) == 0 && mode == mode_now && same(x_now, x) && same(in, inputs);
  }
  void store(double t_now, std::span<const double> x_now, int mode_now, std::span<const double> in,
             driveline::SidePair f, const HullEvaluation& e) {
    t = t_now;
    mode = mode_now;
    x.assign(x_now.begin(), x_now.end());
    inputs.assign(in.begin(), in.end());
    forces = f;
    loads[0] = {e.load_left_N, e.load_centre_x_m, e.left.longitudinal_N};
    loads[1] = {e.load_right_N, e.load_centre_right_x_m, e.right.longitudinal_N};
    valid = true;
  }
};

double side_slip_rad(double u, double v) { return std::atan2(v, std::abs(u)); }

// The CoG side-slip angle atan(v / |u|) in degrees of the last (u, v) it was formed for: the monitor
// and the outputs at a sample ask for it at the same state (a bitwise match only).
struct SideSlipMemo {
  double u = std::numeric_limits<double>::quiet_NaN(), v = 0.0, deg = 0.0;
  double operator()(double u_now, double v_now) {
    if (std::memcmp(&u, &u_now, sizeof u) != 0 || std::memcmp(&v, &v_now, sizeof v) != 0) {
      u = u_now;
      v = v_now;
      deg = side_slip_rad(u_now, v_now) * kRadToDeg;
    }
    return deg;
  }
};

struct PlanarData final : sim::ModelData {
  std::vector<contact::WheelForce> wl, wr;
  std::vector<double> dx;
  LastForces last;
  SideSlipMemo side_slip_deg;
  // Set by derivatives() when an evaluation found a track without load (possibly at a trial state):
  // only a hint that monitor() should look at the accepted state, never a result.
  bool lift_hint = false;
  // Terrain memory (contact models that read it: soft_soil), changed only in after_step().
  std::unique_ptr<soft::RutGrid> ruts;
  double last_step_t = kNaN;
  std::string immobilised;      // set by after_step: a track's rut deeper than the ground clearance
  double no_headway_since = -1.0;  // tracks spinning without headway since (s), -1: not
};
const soft::RutGrid* ruts_of(const sim::ModelData& d) { return static_cast<const PlanarData&>(d).ruts.get(); }
}  // namespace

const soft::RutGrid* PlanarModel::terrain_memory(const sim::ModelData& data) { return ruts_of(data); }

PlanarModel::PlanarModel(PlanarVehicle vehicle, std::shared_ptr<const driveline::DriveModel> drive, HullState initial,
                         StabilityOptions stability)
    : m_(std::move(vehicle)), drive_(std::move(drive)), initial_(initial), stability_(stability) {
  if (!drive_) throw ConfigError({}, "drive", "planar model without a drive");
  if (!m_.contact) throw ConfigError({}, "contact", "planar model without a contact model (use make_planar_vehicle)");
  schema::validate(stability_);
  contact::validate(m_.track);
  states_ = {{"x_m", "m", "CoG X in ground axes"},
             {"y_m", "m", "CoG Y in ground axes"},
             {"heading_rad", "rad", "heading from the ground X axis, + counter-clockwise"},
             {"u_mps", "m/s", "CoG velocity along the body x axis (forward)"},
             {"v_mps", "m/s", "CoG velocity along the body y axis (left)"},
             {"yaw_rate_radps", "rad/s", "yaw rate, + counter-clockwise seen from above"}};
  std::size_t n = states_.size();
  if (m_.load_transfer == LoadTransfer::Suspension) {
    suspension_ = {n, 6};
    for (const auto& v : VariableList{{"heave_m", "m", "hull heave relative to the tracks, + up, from static equilibrium"},
                                      {"heave_rate_mps", "m/s", "heave rate"},
                                      {"roll_rad", "rad", "hull roll about +x"},
                                      {"roll_rate_radps", "rad/s", "roll rate"},
                                      {"pitch_rad", "rad", "hull pitch about +y (nose down)"},
                                      {"pitch_rate_radps", "rad/s", "pitch rate"}})
      states_.push_back(v);
    n += 6;
  } else {
    suspension_ = {n, 0};
  }
  const auto& cv = m_.contact->state_variables();
  contact_left_ = {n, cv.size()};
  for (const auto& v : cv) states_.push_back({"left_" + v.name, v.unit, "left track: " + v.doc});
  n += cv.size();
  contact_right_ = {n, cv.size()};
  for (const auto& v : cv) states_.push_back({"right_" + v.name, v.unit, "right track: " + v.doc});
  n += cv.size();
  const auto dv = drive_->state_variables();
  drive_slice_ = {n, dv.size()};
  for (const auto& v : dv) states_.push_back(v);
  inputs_ = drive_->input_variables();
  wheels_ = m_.track.wheel_x_m.size();

  outputs_ = {{"x_m", "m", "CoG X in ground axes"},
              {"y_m", "m", "CoG Y in ground axes"},
              {"heading_rad", "rad", "heading from the ground X axis"},
              {"u_mps", "m/s", "CoG velocity, body x (forward)"},
              {"v_mps", "m/s", "CoG velocity, body y (left)"},
              {"yaw_rate_radps", "rad/s", "yaw rate, + counter-clockwise"},
              {"side_slip_deg", "deg", "CoG side-slip angle atan(v / abs(u))"},
              {"speed_mps", "m/s", "CoG speed"},
              {"ax_mps2", "m/s^2", "CoG acceleration, body x (inertial)"},
              {"ay_mps2", "m/s^2", "CoG acceleration, body y (inertial)"}};
  for (const char* side : {"left", "right"}) {
    const std::string s = side;
    outputs_.push_back({s + "_belt_speed_mps", "m/s", s + " belt speed, + driving forward"});
    outputs_.push_back({s + "_force_long_N", "N", s + " track: longitudinal ground force F_L, + forward"});
    outputs_.push_back({s + "_force_lat_N", "N", s + " track: lateral ground force F_T, + left"});
    outputs_.push_back({s + "_moment_Nm", "N m", s + " track: ground moment about its contact centre, + CCW"});
    outputs_.push_back({s + "_drive_torque_Nm", "N m", s + " drive-wheel torque F_L r"});
    outputs_.push_back({s + "_spin_pole_x_m", "m", s + " track spin pole x from the contact centre (empty: at infinity)"});
    outputs_.push_back({s + "_spin_pole_y_m", "m", s + " track spin pole y from the contact centre (empty: at infinity)"});
    outputs_.push_back({s + "_load_N", "N", s + " track normal load"});
    outputs_.push_back({s + "_regularised_wheels", "-", s + " track: road wheels sliding slower than the regularisation speed"});
    for (std::size_t q = 0; q < wheels_; ++q)
      outputs_.push_back({fmt::format("{}_wheel{}_load_N", s, q + 1), "N",
                          fmt::format("{} track: normal load of road wheel {} (rear to front)", s, q + 1)});
  }
  outputs_.push_back({"load_centre_x_m", "m", "left track's load centre from its contact centre, + forward"});
  outputs_.push_back({"load_centre_right_x_m", "m", "right track's load centre from its contact centre, + forward"});
  if (suspension_.size > 0) {
    outputs_.push_back({"heave_m", "m", "hull heave, + up"});
    outputs_.push_back({"roll_deg", "deg", "hull roll about +x"});
    outputs_.push_back({"pitch_deg", "deg", "hull pitch about +y (nose down)"});
  }
  outputs_.push_back({"drive_mode", "mode", "drive mode (e.g. brake_locked)"});
  outputs_.push_back({"engine_torque_Nm", "N m", "engine torque (empty: drive without engine)"});
  outputs_.push_back({"brake_torque_Nm", "N m", "steering-brake torque on its drum"});
  outputs_.push_back({"brake_power_W", "W", "power dissipated in the steering brake"});
  outputs_.push_back({"drive_energy_J", "J", "kinetic energy of the driveline's inertias"});
  outputs_.push_back({"hull_energy_J", "J", "kinetic energy of the hull (translation + yaw)"});
  if (contact_left_.size > 0) outputs_.push_back({"contact_energy_J", "J", "elastic energy stored in both contacts"});
  const auto& diag = m_.contact->diagnostic_variables();
  diagnostics_ = diag.size();
  for (const char* side : {"left", "right"})
    for (const auto& v : diag) outputs_.push_back({std::string(side) + "_" + v.name, v.unit, std::string(side) + " track: " + v.doc});
  for (const auto& v : dv) outputs_.push_back(v);
}

void PlanarModel::scheduled_inputs(double t, std::span<double> u) const {
  const auto v = drive_->scheduled_inputs(t);
  for (std::size_t k = 0; k < u.size(); ++k) u[k] = k < v.size() ? v[k] : kNaN;
}

std::unique_ptr<sim::ModelData> PlanarModel::make_data() const {
  auto d = std::make_unique<PlanarData>();
  d->inputs.assign(inputs_.size(), kNaN);
  d->wl.resize(wheels_);
  d->wr.resize(wheels_);
  d->dx.resize(states_.size());
  if (m_.contact->uses_terrain_memory())
    d->ruts = std::make_unique<soft::RutGrid>(m_.contact->terrain_grid_spacing_m(), m_.contact->terrain_grid_max_tiles());
  return d;
}

HullState PlanarModel::hull_state(std::span<const double> x) const {
  HullState h{x[0], x[1], x[2], x[3], x[4], x[5]};
  if (suspension_.size > 0) {
    const std::size_t o = suspension_.offset;
    h.heave_m = x[o];
    h.heave_rate_mps = x[o + 1];
    h.roll_rad = x[o + 2];
    h.roll_rate_radps = x[o + 3];
    h.pitch_rad = x[o + 4];
    h.pitch_rate_radps = x[o + 5];
  }
  return h;
}

std::span<const double> PlanarModel::drive_state(std::span<const double> x) const {
  return x.subspan(drive_slice_.offset, drive_slice_.size);
}

void PlanarModel::initial_state(sim::ModelData&, std::span<double> x, int& mode) const {
  std::fill(x.begin(), x.end(), 0.0);
  x[0] = initial_.x_m;
  x[1] = initial_.y_m;
  x[2] = initial_.heading_rad;
  x[3] = initial_.u_mps;
  x[4] = initial_.v_mps;
  x[5] = initial_.yaw_rate_radps;
  m_.contact->initial_state(x.subspan(contact_left_.offset, contact_left_.size));
  m_.contact->initial_state(x.subspan(contact_right_.offset, contact_right_.size));
  const auto ds = drive_->initial_state(initial_.u_mps);
  std::copy(ds.x.begin(), ds.x.end(), x.begin() + static_cast<std::ptrdiff_t>(drive_slice_.offset));
  mode = ds.mode;
}

HullEvaluation PlanarModel::evaluate(double t, std::span<const double> x, int mode, std::span<const double> inputs,
                                     std::span<double> dxdt, contact::WheelForce* wl, contact::WheelForce* wr,
                                     const soft::RutGrid* ruts) const {
  const HullState h = hull_state(x);
  const driveline::StateRef ds(drive_state(x), mode, inputs);
  ContactStates cs;
  cs.ruts = ruts;
  cs.left = x.subspan(contact_left_.offset, contact_left_.size);
  cs.right = x.subspan(contact_right_.offset, contact_right_.size);
  if (!dxdt.empty()) {
    cs.dleft = dxdt.subspan(contact_left_.offset, contact_left_.size);
    cs.dright = dxdt.subspan(contact_right_.offset, contact_right_.size);
  }
  return evaluate_hull(m_, h, drive_->belt_speeds(t, ds), cs, wl, wr);
}

void PlanarModel::derivatives(double t, std::span<const double> x, int mode, sim::ModelData& data,
                              std::span<double> dy) const {
  const HullEvaluation e = evaluate(t, x, mode, data.inputs, dy, nullptr, nullptr, ruts_of(data));
  auto& d = static_cast<PlanarData&>(data);
  d.last.store(t, x, mode, data.inputs, drive_forces(e), e);
  if (e.track_unloaded || e.load_centre_outside || !e.load_transfer_converged) d.lift_hint = true;
  const double c = std::cos(x[2]), s = std::sin(x[2]);
  dy[0] = x[3] * c - x[4] * s;
  dy[1] = x[3] * s + x[4] * c;
  dy[2] = x[5];
  dy[3] = e.du_dt;
  dy[4] = e.dv_dt;
  dy[5] = e.yaw_acceleration_radps2;
  if (suspension_.size > 0) {
    const std::size_t o = suspension_.offset;
    dy[o] = x[o + 1];
    dy[o + 1] = e.heave_acceleration_mps2;
    dy[o + 2] = x[o + 3];
    dy[o + 3] = e.roll_acceleration_radps2;
    dy[o + 4] = x[o + 5];
    dy[o + 5] = e.pitch_acceleration_radps2;
  }
  drive_->derivatives(t, driveline::StateRef(drive_state(x), mode, data.inputs), drive_forces(e),
                      dy.subspan(drive_slice_.offset, drive_slice_.size));
}

void PlanarModel::event_functions(double t, std::span<const double> x, int mode, sim::ModelData& data,
                                  std::span<double> g) const {
  if (g.empty()) return;
  auto& d = static_cast<PlanarData&>(data);
  const driveline::SidePair forces = d.last.matches(t, x, mode, data.inputs)
                                         ? d.last.forces
                                         : drive_forces(evaluate(t, x, mode, data.inputs, d.dx, nullptr, nullptr, ruts_of(data)));
  drive_->event_functions(t, driveline::StateRef(drive_state(x), mode, data.inputs), forces, g);
}

sim::ModeChange PlanarModel::handle_event(std::size_t k, double t, std::span<double> x, int& mode,
                                          sim::ModelData& data) const {
  auto& d = static_cast<PlanarData&>(data);
  const HullEvaluation e = evaluate(t, x, mode, data.inputs, d.dx, nullptr, nullptr, ruts_of(data));
  const auto ch = drive_->handle_event(k, t, x.subspan(drive_slice_.offset, drive_slice_.size), mode, drive_forces(e),
                                       data.inputs);
  return {ch.changed, ch.from, ch.to, std::string(ch.what)};
}

sim::ModeChange PlanarModel::resolve_mode(double t, std::span<double> x, int& mode, sim::ModelData& data) const {
  auto& d = static_cast<PlanarData&>(data);
  const HullEvaluation e = evaluate(t, x, mode, data.inputs, d.dx, nullptr, nullptr, ruts_of(data));
  const auto ch = drive_->resolve_mode(t, x.subspan(drive_slice_.offset, drive_slice_.size), mode, drive_forces(e),
                                       data.inputs);
  return {ch.changed, ch.from, ch.to, std::string(ch.what)};
}

void PlanarModel::outputs(double t, std::span<const double> x, int mode, sim::ModelData& data,
                          std::span<double> y) const {
  auto& d = static_cast<PlanarData&>(data);
  const HullState h = hull_state(x);
  const HullEvaluation e = evaluate(t, x, mode, data.inputs, d.dx, d.wl.data(), d.wr.data(), ruts_of(data));
  const auto dr = drive_->outputs(t, driveline::StateRef(drive_state(x), mode, data.inputs), drive_forces(e));
  put_state_outputs(x, d, y);
  std::size_t k = kStateOutputs;
  auto put = [&](double v) { y[k++] = v; };
  put(e.ax_mps2);
  put(e.ay_mps2);
  const double belts[2] = {dr.belt_speed_mps.left, dr.belt_speed_mps.right};
  const contact::TrackForces* f[2] = {&e.left, &e.right};
  const double loads[2] = {e.load_left_N, e.load_right_N};
  const std::vector<contact::WheelForce>* w[2] = {&d.wl, &d.wr};
  for (int s = 0; s < 2; ++s) {
    put(belts[s]);
    put(f[s]->longitudinal_N);
    put(f[s]->lateral_N);
    put(f[s]->moment_Nm);
    put(f[s]->drive_torque_Nm);
    put(f[s]->spin_pole_at_infinity ? kNaN : f[s]->spin_pole_x_m);
    put(f[s]->spin_pole_at_infinity ? kNaN : f[s]->spin_pole_y_m);
    put(loads[s]);
    put(f[s]->regularised_wheels);
    for (const auto& wf : *w[s]) put(wf.normal_N);
  }
  put(e.load_centre_x_m);
  put(e.load_centre_right_x_m);
  if (suspension_.size > 0) {
    put(h.heave_m);
    put(h.roll_rad * kRadToDeg);
    put(h.pitch_rad * kRadToDeg);
  }
  put(mode);
  put(dr.engine_torque_Nm);
  put(dr.brake_torque_Nm);
  put(dr.dissipated_power_W);
  put(dr.kinetic_energy_J);
  put(hull_kinetic_energy(m_, h));
  if (contact_left_.size > 0)
    put(m_.contact->stored_energy_J(x.subspan(contact_left_.offset, contact_left_.size),
                                    {e.load_left_N, e.load_centre_x_m, 0.0}) +
        m_.contact->stored_energy_J(x.subspan(contact_right_.offset, contact_right_.size),
                                    {e.load_right_N, e.load_centre_right_x_m, 0.0}));
  if (diagnostics_ > 0) {
    auto k2 = track_kinematics(m_, h, dr.belt_speed_mps);
    k2[0].ruts = k2[1].ruts = ruts_of(data);
    m_.contact->diagnostics(k2[0], {e.load_left_N, e.load_centre_x_m, e.left.longitudinal_N},
                            x.subspan(contact_left_.offset, contact_left_.size), y.subspan(k, diagnostics_));
    k += diagnostics_;
    m_.contact->diagnostics(k2[1], {e.load_right_N, e.load_centre_right_x_m, e.right.longitudinal_N},
                            x.subspan(contact_right_.offset, contact_right_.size), y.subspan(k, diagnostics_));
    k += diagnostics_;
  }
  // the drive's states: written by put_state_outputs
}

void PlanarModel::put_state_outputs(std::span<const double> x, sim::ModelData& data, std::span<double> y) const {
  const HullState h = hull_state(x);
  y[0] = h.x_m;
  y[1] = h.y_m;
  y[2] = h.heading_rad;
  y[3] = h.u_mps;
  y[4] = h.v_mps;
  y[5] = h.yaw_rate_radps;
  y[6] = static_cast<PlanarData&>(data).side_slip_deg(h.u_mps, h.v_mps);
  y[7] = std::sqrt(h.u_mps * h.u_mps + h.v_mps * h.v_mps);  // not hypot: speeds cannot overflow a square
  const auto ds = drive_state(x);
  std::copy(ds.begin(), ds.end(), y.end() - static_cast<std::ptrdiff_t>(ds.size()));
}

void PlanarModel::selected_outputs(double t, std::span<const double> x, int mode, sim::ModelData& data,
                                   std::span<const std::size_t> columns, std::span<double> y) const {
  const std::size_t drive_first = outputs_.size() - drive_slice_.size;
  const bool state_only =
      std::all_of(columns.begin(), columns.end(), [&](std::size_t c) { return c < kStateOutputs || c >= drive_first; });
  if (state_only)
    put_state_outputs(x, data, y);
  else
    outputs(t, x, mode, data, y);
}

// Tip-over at the accepted state (x at t), "" if none. The planar model has no kinematics for a hull
// rolling or pitching over a track or road wheel, so a tip-over is a terminal verdict:
//  - quasi-static load transfer: no load distribution balances the hull any more: a track's load
//    reached zero (roll over the other track) or the load centre would lie ahead of the front or
//    behind the rear road wheel (pitch over it);
//  - spring-damper suspension: the roll or pitch angle has carried the CoG over the outer track or the
//    end road wheel (the static tip angle; the springs can no longer bring it back).
std::string PlanarModel::tip_over(double t, std::span<const double> x, int mode, sim::ModelData& data) const {
  auto& d = static_cast<PlanarData&>(data);
  const double h = m_.cog_height_m;
  const double x_front = m_.track.wheel_x_m.back() - m_.cog_x_m, x_rear = m_.cog_x_m - m_.track.wheel_x_m.front();
  if (m_.load_transfer == LoadTransfer::Suspension) {
    if (!(h > 0.0)) return {};
    const HullState s = hull_state(x);
    const double roll_limit = std::atan2(0.5 * m_.gauge_m - std::abs(m_.cog_y_m), h);
    const double pitch_limit = std::atan2(std::min(x_front, x_rear), h);
    if (std::abs(s.roll_rad) > roll_limit)
      return fmt::format("the hull rolled {:.1f} deg at t = {:.3f} s, past the static tip angle {:.1f} deg (the CoG over "
                         "the outer track): the vehicle tips over, which the planar model cannot follow; the run ends "
                         "there",
                         s.roll_rad * kRadToDeg, t, roll_limit * kRadToDeg);
    if (std::abs(s.pitch_rad) > pitch_limit)
      return fmt::format("the hull pitched {:.1f} deg at t = {:.3f} s, past the static tip angle {:.1f} deg (the CoG over "
                         "the end road wheel): the vehicle tips over, which the planar model cannot follow; the run "
                         "ends there",
                         s.pitch_rad * kRadToDeg, t, pitch_limit * kRadToDeg);
    return {};
  }
  if (!d.lift_hint) return {};  // no evaluation since the last check found a track unloaded or a centre outside
  d.lift_hint = false;
  const HullEvaluation e = evaluate(t, x, mode, data.inputs, d.dx, nullptr, nullptr, ruts_of(data));
  // A lift-off is reported when the loads agree with it: the passes converged, or the final
  // accelerations call for (within 2 % of the weight, as passes alternating at the lift-off do) no
  // load on that track as well. Otherwise the load transfer jumped to one track without a consistent
  // solution (reported below as such).
  const double n_total = e.load_left_N + e.load_right_N, free = e.load_left_unclamped_N;
  const bool consistent = e.load_transfer_converged || free <= 0.02 * n_total || free >= 0.98 * n_total;
  if ((e.track_unloaded || e.at_lift_off) && consistent) {
    const std::string limit =
        h > 0.0 ? fmt::format(" (static limit g B/(2h) = {:.2f} m/s^2 for a centred CoG)", m_.gravity_mps2 * m_.gauge_m / (2.0 * h))
                : std::string();
    return fmt::format("the {} track lifted off the ground (load 0 N) at t = {:.3f} s, lateral acceleration {:.2f} "
                       "m/s^2{}: the vehicle tips over, which the planar model cannot follow; the run ends there",
                       e.load_left_N < e.load_right_N ? "left" : "right", t, e.ay_mps2, limit);
  }
  const double xc_end = e.load_centre_final_x_m;
  const bool outside_too = !(xc_end >= m_.track.wheel_x_m.front() && xc_end <= m_.track.wheel_x_m.back());
  if (e.load_centre_outside && (e.load_transfer_converged || outside_too)) {
    const bool ahead = e.load_centre_x_m > m_.track.wheel_x_m.back();
    const double arm = ahead ? x_front : x_rear;
    const std::string limit =
        h > 0.0 ? fmt::format(" (static limit g x/h = {:.2f} m/s^2, x = {:.3f} m from the CoG to that wheel)", m_.gravity_mps2 * arm / h, arm)
                : std::string();
    return fmt::format("the load centre would lie {} road wheel at t = {:.3f} s, longitudinal acceleration {:.2f} "
                       "m/s^2{}: the vehicle pitches over that wheel, which the planar model cannot follow; the run "
                       "ends there",
                       ahead ? "ahead of the front" : "behind the rear", t, e.ax_mps2, limit);
  }
  if (!e.load_transfer_converged)
    return fmt::format("the quasi-static load transfer found no consistent load distribution at t = {:.3f} s (its "
                       "loop of loads and accelerations diverges: the CoG, {:.3g} m high, is too high for a load "
                       "transfer without roll and pitch dynamics in this manoeuvre; load_transfer: suspension models "
                       "them); the run ends there",
                       t, h);
  return {};
}

void PlanarModel::after_step(double t, std::span<const double> x, int mode, sim::ModelData& data) const {
  auto& d = static_cast<PlanarData&>(data);
  if (!d.ruts) return;
  const double dt = std::isfinite(d.last_step_t) ? std::max(t - d.last_step_t, 0.0) : 0.0;
  d.last_step_t = t;
  const HullState h = hull_state(x);
  // The loads at the accepted state: the step's last derivative evaluation was there (on the memory the
  // step saw), else evaluated now.
  if (!d.last.matches(t, x, mode, data.inputs)) {
    const HullEvaluation e = evaluate(t, x, mode, data.inputs, d.dx, nullptr, nullptr, d.ruts.get());
    d.last.store(t, x, mode, data.inputs, drive_forces(e), e);
  }
  auto k = track_kinematics(m_, h, drive_->belt_speeds(t, driveline::StateRef(drive_state(x), mode, data.inputs)));
  k[0].ruts = k[1].ruts = d.ruts.get();
  const contact::ContactModel::TrackStep tracks[2] = {
      {k[0], d.last.loads[0], x.subspan(contact_left_.offset, contact_left_.size)},
      {k[1], d.last.loads[1], x.subspan(contact_right_.offset, contact_right_.size)}};
  // The verdicts (the sinkage on the memory the step saw), then the ground both tracks left; the memo
  // of the forces is then stale (they were found on the memory before).
  std::string why[2];
  m_.contact->after_step(tracks, dt, *d.ruts, why);
  d.last.valid = false;
  for (int s = 0; s < 2 && d.immobilised.empty(); ++s)
    if (!why[s].empty()) d.immobilised = fmt::format("{} track at t = {:.3f} s: {}", s == 0 ? "left" : "right", t, why[s]);
}

std::string PlanarModel::no_headway(double t, std::span<const double> x, int mode, sim::ModelData& data) const {
  // Both tracks run at speed (> 0.5 m/s) while neither contact centre moves over the ground in its
  // belt's direction at more than 2 % of its belt speed (standing, or sliding back down a slope the
  // soil cannot carry it up), for 2 s: slip of 100 % or more, the vehicle digs itself in.
  constexpr double kMinBelt = 0.5, kSlipShare = 0.02, kFor = 2.0;
  auto& d = static_cast<PlanarData&>(data);
  const auto belts = drive_->belt_speeds(t, driveline::StateRef(drive_state(x), mode, data.inputs));
  const auto k = track_kinematics(m_, hull_state(x), belts);
  const bool spinning = std::abs(belts.left) > kMinBelt && std::abs(belts.right) > kMinBelt &&
                        k[0].vx_mps * std::copysign(1.0, belts.left) < kSlipShare * std::abs(belts.left) &&
                        k[1].vx_mps * std::copysign(1.0, belts.right) < kSlipShare * std::abs(belts.right);
  if (!spinning) {
    d.no_headway_since = -1.0;
    return {};
  }
  if (d.no_headway_since < 0.0) d.no_headway_since = t;
  if (t - d.no_headway_since < kFor) return {};
  return fmt::format("immobilised: the tracks run at {:.2f} / {:.2f} m/s (left / right) but have made no headway "
                     "since t = {:.3f} s (contact centres at {:.3f} / {:.3f} m/s over the ground, slip of 100 % or "
                     "more): the vehicle is bogged down or slides back; the run ends there",
                     belts.left, belts.right, d.no_headway_since, k[0].vx_mps, k[1].vx_mps);
}

void PlanarModel::monitor(double t, std::span<const double> x, int mode, sim::ModelData& data, sim::Verdict& v) const {
  if (v.indicator.empty()) v.indicator = "max_side_slip_deg";
  if (v.terminal) return;  // the run ended there: nothing after it is judged
  if (auto& d = static_cast<PlanarData&>(data); d.ruts) {  // soft ground: bogged down
    std::string why = d.immobilised.empty() ? no_headway(t, x, mode, data)
                                            : "immobilised: the " + d.immobilised + "; the run ends there";
    if (!why.empty()) {
      if (!v.unstable) v.since_s = t;
      v.unstable = true;
      v.terminal = true;
      v.reason = std::move(why);
      return;
    }
  }
  if (std::string tip = tip_over(t, x, mode, data); !tip.empty()) {
    if (!v.unstable) v.since_s = t;
    v.unstable = true;
    v.terminal = true;
    v.reason = std::move(tip);
    return;
  }
  // Below the minimum speed the side-slip angle is not judged (compared squared: no square root).
  const double min_speed = stability_.min_speed_mps;
  if (x[3] * x[3] + x[4] * x[4] < min_speed * min_speed) return;
  const double b = std::abs(static_cast<PlanarData&>(data).side_slip_deg(x[3], x[4]));
  const bool new_max = b > v.indicator_max;
  v.indicator_max = std::max(v.indicator_max, b);
  const bool became_unstable = b > stability_.max_side_slip_deg && !v.unstable;
  if (became_unstable) {
    v.unstable = true;
    v.since_s = t;
  }
  if (became_unstable || (v.unstable && new_max))  // the reason names the largest side-slip so far
    v.reason = fmt::format("CoG side-slip exceeded {:g} deg at t = {:.3f} s (max {:.1f} deg): spin-out",
                           stability_.max_side_slip_deg, v.since_s, v.indicator_max);
}

std::string PlanarModel::describe_state(std::span<const double> x, int mode) const {
  return fmt::format("x {:.4g} m, y {:.4g} m, heading {:.4g} rad, u {:.4g} m/s, v {:.4g} m/s, r {:.4g} rad/s, mode {}",
                     x[0], x[1], x[2], x[3], x[4], x[5], drive_->mode_name(mode));
}

PlanarSnapshot PlanarModel::snapshot(double t, std::span<const double> x, int mode, std::span<const double> inputs) const {
  PlanarSnapshot s;
  s.hull = hull_state(x);
  s.wheels_left.resize(wheels_);
  s.wheels_right.resize(wheels_);
  std::vector<double> dx(states_.size());
  s.eval = evaluate(t, x, mode, inputs, dx, s.wheels_left.data(), s.wheels_right.data());
  s.drive = drive_->outputs(t, driveline::StateRef(drive_state(x), mode, inputs), drive_forces(s.eval));
  s.side_slip_rad = side_slip_rad(s.hull.u_mps, s.hull.v_mps);
  return s;
}

std::vector<sim::MemoryMapInfo> PlanarModel::memory_maps() const {
  if (!m_.contact->uses_terrain_memory()) return {};
  const std::size_t nodes = static_cast<std::size_t>(soft::RutGrid::kTile) * soft::RutGrid::kTile;
  return {{"rut_map",
           "the terrain memory where the run ended: one row per grid node a track pressed",
           {{"X_m", "m", "node X in ground axes"},
            {"Y_m", "m", "node Y in ground axes"},
            {"rut_depth_m", "m", "rut depth: the deepest sinkage reached at the node (the ground below its first level)"},
            {"max_pressure_Pa", "Pa", "the largest normal pressure the soil carried at the node"}},
           m_.contact->terrain_grid_max_tiles() * nodes,
           fmt::format("contact.{}.max_grid_tiles = {} tiles of {} nodes", m_.contact->name(),
                       m_.contact->terrain_grid_max_tiles(), nodes)}};
}

std::vector<double> PlanarModel::memory_map(std::size_t k, const sim::ModelData& data) const {
  const soft::RutGrid* ruts = ruts_of(data);
  if (k != 0 || !ruts) return {};
  std::vector<double> rows;
  const auto samples = ruts->samples();
  rows.reserve(4 * samples.size());
  for (const auto& n : samples) rows.insert(rows.end(), {n.X_m, n.Y_m, n.rut_m, n.pressure_Pa});
  return rows;
}

std::vector<sim::TimeScale> PlanarModel::time_scales() const {
  std::vector<sim::TimeScale> out;
  const double load = 0.5 * m_.mass_kg * m_.gravity_mps2;  // static load per track
  // The largest belt speed the run starts with or its schedules step to (from the initial drive state).
  const auto d0 = drive_->initial_state(initial_.u_mps);
  double speed = std::abs(initial_.u_mps);
  auto belts = [&](double t) {
    const auto v = drive_->belt_speeds(t, d0);
    speed = std::max({speed, std::abs(v.left), std::abs(v.right)});
  };
  belts(0.0);
  for (const double b : drive_->breakpoints()) {
    belts(b);
    belts(b + 1e-9 * std::max(1.0, std::abs(b)));
  }
  if (!std::isfinite(speed)) speed = 0.0;
  // Inertias on one belt against its track's slopes.
  std::vector<driveline::BeltInertia> masses{
      {0.5 * m_.mass_kg, fmt::format("vehicle mass_kg = {:g} kg (half on each track)", m_.mass_kg)}};
  for (auto& b : drive_->belt_inertias()) masses.push_back(std::move(b));
  const auto c = m_.contact->slip_coupling(load);
  for (const auto& m : masses) {
    if (!(m.mass_kg > 0.0)) continue;
    if (c.damping_Ns_per_m > 0.0)
      out.push_back({m.mass_kg / c.damping_Ns_per_m, fmt::format("{} against {}", m.origin, c.damping_origin)});
    if (c.stiffness_N_per_m > 0.0)
      out.push_back({std::sqrt(m.mass_kg / c.stiffness_N_per_m), fmt::format("{} on {}", m.origin, c.stiffness_origin)});
  }
  for (auto& t : m_.contact->time_scales(load, speed)) out.push_back(std::move(t));
  for (auto& t : drive_->time_scales()) out.push_back(std::move(t));
  if (m_.load_transfer == LoadTransfer::Suspension) {  // both tracks' springs and dampers under the hull
    const double m = m_.mass_kg, y = 0.5 * m_.gauge_m;
    auto mode = [&](double inertia, double k, double cd, const char* what, const char* kname, const char* cname,
                    double k_own, double c_own, const char* unit_k, const char* unit_c) {
      if (k > 0.0 && inertia > 0.0)
        out.push_back({std::sqrt(inertia / k), fmt::format("vehicle suspension.{} = {:g} {} on both tracks ({})", kname,
                                                           k_own, unit_k, what)});
      if (cd > 0.0 && inertia > 0.0)
        out.push_back({inertia / cd, fmt::format("vehicle suspension.{} = {:g} {} on both tracks ({})", cname, c_own,
                                                 unit_c, what)});
    };
    mode(m, 2.0 * m_.heave_k, 2.0 * m_.heave_c, "heave", "heave_stiffness_N_per_m", "heave_damping_Ns_per_m", m_.heave_k,
         m_.heave_c, "N/m", "N s/m");
    mode(m_.roll_inertia_kgm2, 2.0 * m_.heave_k * y * y, 2.0 * m_.heave_c * y * y, "roll", "heave_stiffness_N_per_m",
         "heave_damping_Ns_per_m", m_.heave_k, m_.heave_c, "N/m", "N s/m");
    mode(m_.pitch_inertia_kgm2, 2.0 * m_.pitch_k, 2.0 * m_.pitch_c, "pitch", "pitch_stiffness_Nm_per_rad",
         "pitch_damping_Nms_per_rad", m_.pitch_k, m_.pitch_c, "N m/rad", "N m s/rad");
  }
  std::erase_if(out, [](const sim::TimeScale& t) { return !(t.seconds > 0.0) || !std::isfinite(t.seconds); });
  return out;
}

}  // namespace trackdyn::dynamics
