#include "trackdyn/models/ride/ride_model.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "trackdyn/models/ride/track_shoe.hpp"

namespace trackdyn::soft {
namespace {
constexpr double kG = 9.80665;
constexpr double kGaussX = 0.5773502691896258;  // 2-point Gauss-Legendre abscissa (weights 1)

// State layout.
constexpr std::size_t kZ = 0, kTheta = 1, kVz = 2, kW = 3, kD = 4, kV = 5, kS = 6, kWheels = 7;
constexpr double kSlipSpeedFloor = 0.1;
constexpr double kFreeMargin = 0.03;  // m: a track piece this far above the road at both ends is free  // m/s: track speed below which slip is taken relative to this
}  // namespace

// ---------------------------------------------------------------- parameters

void RideVehicle::check(const schema::Context& ctx) const {
  const auto& a = road_wheel_x_m;
  if (a.size() < 2) ctx.fail("road_wheel_x_m", fmt::format("expected at least 2 road wheels, got {}", a.size()));
  if (a.size() > 64) ctx.fail("road_wheel_x_m", fmt::format("expected at most 64 road wheels, got {}", a.size()));
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(a[i])) ctx.fail(fmt::format("road_wheel_x_m[{}]", i), "expected a finite number");
    if (i > 0 && !(a[i] > a[i - 1] + shoe_pitch_m))
      ctx.fail(fmt::format("road_wheel_x_m[{}]", i),
               fmt::format("expected positions increasing rear to front, more than one shoe pitch ({:g} m) apart",
                           shoe_pitch_m));
  }
  const bool rear_drive = sprocket == SprocketPosition::Rear;
  const char* behind = rear_drive ? "sprocket_x_m" : "idler_x_m";
  const char* ahead = rear_drive ? "idler_x_m" : "sprocket_x_m";
  const End r = rear_end(), f = front_end();
  if (!(r.x_m < a.front() - 0.01))
    ctx.fail(behind, fmt::format("expected the {} behind the rear road wheel (< {:g} m), got {:g}",
                                 rear_drive ? "sprocket" : "idler", a.front(), r.x_m));
  if (!(f.x_m > a.back() + 0.01))
    ctx.fail(ahead, fmt::format("expected the {} ahead of the front road wheel (> {:g} m), got {:g}",
                                rear_drive ? "idler" : "sprocket", a.back(), f.x_m));
  // The track between sprocket and idler is held shoe by shoe: bound the count before anything is sized.
  const double shoes = (f.x_m - r.x_m) / shoe_pitch_m;
  if (!(shoes <= 10000.0))
    ctx.fail("shoe_pitch_m", fmt::format("a track of {:g} m from sprocket to idler in shoes of {:g} m gives {:.3g} shoes, more "
                                         "than 10000",
                                         f.x_m - r.x_m, shoe_pitch_m, shoes));
  if (!(hull_mass_kg() > 0.0))
    ctx.fail("road_wheel_mass_kg", fmt::format("expected the road wheels ({} x {:g} kg) lighter than half_vehicle_mass_kg",
                                               a.size(), road_wheel_mass_kg));
}

// ---------------------------------------------------------------- the half vehicle from the vehicle file

namespace {
// Axle x (from the contact centre) of an end wheel whose free span leaves the end road wheel (centre at
// x_w, height r_w: at the design position on flat ground) at angle alpha to the ground and is tangent to
// the end wheel (radius r_e, axle height h) from below: the lower common tangent of the two circles
// rising at alpha gives (x_e - x_w) sin(alpha) - (h - r_w) cos(alpha) = -(r_e - r_w).
double end_wheel_x(double x_w, double r_w, double h, double r_e, double alpha_deg, double outward) {
  const double a = alpha_deg * std::numbers::pi / 180.0;
  return x_w + outward * ((h - r_w) * std::cos(a) - (r_e - r_w)) / std::sin(a);
}
}  // namespace

RideVehicle half_vehicle(const Vehicle& vehicle) {
  if (!vehicle.ride)
    throw ConfigError({}, "ride",
                      "missing: the ride model (model: ride) needs the vehicle's `ride` group (road-wheel mass and "
                      "radius, jounce and rebound travel, idler and sprocket axles; `trackdyn schema vehicle`, docs/ride.md)");
  if (!vehicle.suspension)
    throw ConfigError({}, "suspension",
                      "missing: the ride model (model: ride) takes the per-wheel spring and damper (heave rates / road "
                      "wheels) and the pitch inertia (pitch_radius_of_gyration_m) from the vehicle's `suspension` group");
  if (!vehicle.track.running_gear)
    throw ConfigError({}, "track.running_gear",
                      "missing: the ride model (model: ride) takes the shoe pitch, pretension and sprocket position from "
                      "`track.running_gear`");
  if (!(vehicle.track.shoe_width_m > 0.0))
    throw ConfigError({}, "track.shoe_width_m", "expected a shoe width > 0 m: required by the ride model (model: ride)");
  const RideGear& g = *vehicle.ride;
  const Suspension& su = *vehicle.suspension;
  const RunningGear& rg = *vehicle.track.running_gear;
  const Track& tr = vehicle.track;
  RideVehicle h;
  h.derived_from_vehicle_file = true;
  h.name = vehicle.name.empty() ? "half vehicle" : vehicle.name + " (half vehicle)";
  h.source = vehicle.source;
  h.half_vehicle_mass_kg = 0.5 * vehicle.mass_kg;
  h.pitch_inertia_kgm2 = h.half_vehicle_mass_kg * su.pitch_radius_of_gyration_m * su.pitch_radius_of_gyration_m;
  h.road_wheel_mass_kg = g.road_wheel_mass_kg;
  h.road_wheel_radius_m = g.road_wheel_radius_m;
  const std::vector<double> at = tr.wheel_positions();  // from the contact centre, rear to front
  const double n = static_cast<double>(at.size());
  h.road_wheel_x_m.clear();
  for (double a : at) h.road_wheel_x_m.push_back(a - vehicle.cog.x_m);
  if (!(vehicle.cog.height_m > g.road_wheel_radius_m))
    throw ConfigError({}, "ride.road_wheel_radius_m",
                      fmt::format("expected the road-wheel axles ({:g} m above the ground) below the CoG (cog.height_m = "
                                  "{:g} m)",
                                  g.road_wheel_radius_m, vehicle.cog.height_m));
  h.road_wheel_axle_below_cog_m = vehicle.cog.height_m - g.road_wheel_radius_m;
  h.suspension_stiffness_N_per_m = su.heave_stiffness_N_per_m / n;
  h.suspension_damping_Ns_per_m = su.heave_damping_Ns_per_m / n;
  h.suspension_travel_m = g.jounce_travel_m;
  h.rebound_travel_m = g.rebound_travel_m;
  h.stop_stiffness_ratio = g.stop_stiffness_ratio;
  h.sprocket = rg.sprocket;
  const bool rear_drive = rg.sprocket == SprocketPosition::Rear;
  // End wheels: x given, or from the track angle at that end (front_/rear_track_angle_deg).
  auto end_x = [&](const EndWheel& e, double r_e, bool front, const std::string& group) {
    if (std::isfinite(e.x_m)) return e.x_m - vehicle.cog.x_m;
    const double angle = front ? tr.front_track_angle_deg : tr.rear_track_angle_deg;
    if (!(angle > 0.0))
      throw ConfigError({}, "ride." + group + ".x_m",
                        fmt::format("missing: give the axle position, or track.{}_track_angle_deg > 0 to derive it from "
                                    "the free span",
                                    front ? "front" : "rear"));
    const double xw = front ? at.back() : at.front();
    return end_wheel_x(xw, g.road_wheel_radius_m, e.axle_height_m, r_e, angle, front ? 1.0 : -1.0) - vehicle.cog.x_m;
  };
  h.sprocket_x_m = end_x(g.sprocket, tr.sprocket_radius_m, !rear_drive, "sprocket");
  h.sprocket_axle_above_cog_m = g.sprocket.axle_height_m - vehicle.cog.height_m;
  h.sprocket_pitch_radius_m = tr.sprocket_radius_m;
  h.idler_x_m = end_x(g.idler, g.idler.radius_m, rear_drive, "idler");
  h.idler_axle_above_cog_m = g.idler.axle_height_m - vehicle.cog.height_m;
  h.idler_radius_m = g.idler.radius_m;
  h.track_pretension_N = rg.pretension_N;
  h.shoe_width_m = tr.shoe_width_m;
  h.shoe_pitch_m = rg.shoe_pitch_m;
  if (g.max_sinkage_m > 0.0) h.max_sinkage_m = g.max_sinkage_m;
  else if (vehicle.ground_clearance_m) h.max_sinkage_m = *vehicle.ground_clearance_m;
  else
    throw ConfigError({}, "ride.max_sinkage_m",
                      "missing: give ride.max_sinkage_m or the vehicle's ground_clearance_m (the sinkage at which the "
                      "ride model calls the vehicle immobilised)");
  // The derived half vehicle's own checks, named as the vehicle file's fields.
  try {
    schema::validate(h);
  } catch (const ConfigError& e) {
    static const std::pair<std::string_view, std::string_view> kWhere[] = {
        {"sprocket_x_m", "ride.sprocket.x_m"},          {"idler_x_m", "ride.idler.x_m"},
        {"road_wheel_x_m", "track.road_wheels.positions_m"}, {"road_wheel_mass_kg", "ride.road_wheel_mass_kg"},
        {"shoe_pitch_m", "track.running_gear.shoe_pitch_m"}};
    for (const auto& [from, to] : kWhere)
      if (e.field().rfind(from, 0) == 0)
        throw ConfigError({}, std::string(to) + e.field().substr(from.size()),
                          e.problem() + " (in the half vehicle derived for the ride model)");
    throw ConfigError({}, e.field(), e.problem() + " (in the half vehicle derived for the ride model)");
  }
  return h;
}

RideVehicle::End RideVehicle::rear_end() const {
  if (sprocket == SprocketPosition::Rear) return {sprocket_x_m, sprocket_axle_above_cog_m, sprocket_pitch_radius_m};
  return {idler_x_m, idler_axle_above_cog_m, idler_radius_m};
}

RideVehicle::End RideVehicle::front_end() const {
  if (sprocket == SprocketPosition::Rear) return {idler_x_m, idler_axle_above_cog_m, idler_radius_m};
  return {sprocket_x_m, sprocket_axle_above_cog_m, sprocket_pitch_radius_m};
}

double RideDrive::sprocket_speed(double t) const {
  if (ramp_time_s <= 0.0 || t >= ramp_time_s) return max_sprocket_speed_radps;
  if (t <= 0.0) return 0.0;
  const double u = t / ramp_time_s;
  return max_sprocket_speed_radps * u * u * (3.0 - 2.0 * u);
}

double RideDrive::sprocket_acceleration(double t) const {
  if (t <= 0.0 || ramp_time_s <= 0.0 || t >= ramp_time_s) return 0.0;
  const double u = t / ramp_time_s;
  return max_sprocket_speed_radps * 6.0 * u * (1.0 - u) / ramp_time_s;
}

double RideDrive::sprocket_angle(double t) const {
  if (t <= 0.0) return 0.0;
  const double T = ramp_time_s, w = max_sprocket_speed_radps;
  if (T <= 0.0) return w * t;
  if (t >= T) return w * (0.5 * T + (t - T));
  const double u = t / T;
  return w * t * u * u * (1.0 - 0.5 * u);  // w T (u^3 - u^4 / 2), without forming w T (1e308 s overflows)
}


// ---------------------------------------------------------------- model

RideModel::RideModel(RideSetup setup) : s_(std::move(setup)) {
  schema::validate(s_.vehicle);
  schema::validate(s_.soil);
  schema::validate(s_.drive);
  const auto& v = s_.vehicle;
  law_ = make_soil_law(s_.soil, v.shoe_width_m);
  nw_ = v.road_wheel_x_m.size();
  m_h_ = v.hull_mass_kg();
  free_length_ = m_h_ * kG / (static_cast<double>(nw_) * v.suspension_stiffness_N_per_m);
  rear_ = v.rear_end();
  front_ = v.front_end();
  k_stop_ = v.stop_stiffness_ratio * v.suspension_stiffness_N_per_m;
  jounce_ = v.suspension_travel_m;
  rebound_ = v.rebound_travel_m > 0.0 ? v.rebound_travel_m : std::numeric_limits<double>::infinity();

  // Terrain grid over the whole run (the motion is prescribed, so its extent is known).
  const double dx = s_.sample_spacing_m;
  grid_x0_ = rear_.x_m - 2.0;
  const double x1 = distance_bound(s_.duration_s) + front_.x_m + 2.0;
  const double points = std::ceil((x1 - grid_x0_) / dx) + 2.0;  // a double first: no integer may overflow
  if (!(points <= 50e6))
    throw ConfigError({}, "ground.sample_spacing_m",
                      fmt::format("the terrain grid over the {:.4g} m this run may travel (drive.max_sprocket_speed_radps "
                                  "= {:g} rad/s for duration_s = {:g} s) would need {:.3g} points, more than 5e7: use a "
                                  "coarser spacing or a shorter run",
                                  x1 - grid_x0_, s_.drive.max_sprocket_speed_radps, s_.duration_s, points));
  const auto count = static_cast<std::size_t>(points);
  road_h_ = s_.road.sample(grid_x0_, dx, count);

  states_ = {{"hull_z_m", "m", "CoG height above the road datum"},
             {"hull_pitch_rad", "rad", "hull pitch, + nose up"},
             {"hull_vz_mps", "m/s", "CoG vertical velocity, + up"},
             {"hull_pitch_rate_radps", "rad/s", "pitch rate, + nose up"},
             {"distance_m", "m", "distance travelled by the CoG"},
             {"speed_mps", "m/s", "forward speed of the vehicle"},
             {"slip_distance_m", "m", "track slip displacement relative to the ground since the start"}};
  for (std::size_t i = 0; i < nw_; ++i)
    states_.push_back({fmt::format("wheel_{}_z_m", nw_ - i), "m", "road-wheel axle height (1 = front)"});
  for (std::size_t i = 0; i < nw_; ++i)
    states_.push_back({fmt::format("wheel_{}_vz_mps", nw_ - i), "m/s", "road-wheel vertical velocity (1 = front)"});

  // The terrain is laid out for the schedule's largest speed: an input may not exceed it.
  inputs_ = {{"sprocket_speed_radps", "rad/s",
              "sprocket angular speed set from outside (NaN: the drive's cubic STEP); at most "
              "drive.max_sprocket_speed_radps, for which the terrain is laid out",
              0.0, s_.drive.max_sprocket_speed_radps}};
  outputs_ = {
      {"hull_vertical_acceleration_mps2", "m/s^2", "CoG vertical acceleration, + up (0 at rest)"},
      {"hull_heave_m", "m", "CoG height change from the static position, + up"},
      {"hull_pitch_deg", "deg", "hull pitch, + nose up"},
      {"hull_pitch_acceleration_radps2", "rad/s^2", "pitch acceleration, + nose up"},
      {"distance_m", "m", "distance travelled by the CoG"},
      {"vehicle_speed_mps", "m/s", "forward speed of the vehicle"},
      {"sprocket_speed_radps", "rad/s", "prescribed sprocket speed (cubic STEP)"},
      {"slip", "-", "track slip i = 1 - v / (r omega) (0 while r omega < 0.1 m/s)"},
      {"tractive_force_N", "N", "Janosi-Hanamoto shear thrust of the soil on the track = sprocket pull minus pretension"},
      {"compaction_resistance_N", "N", "horizontal component of the soil normal force on inclined track parts (+ resisting)"},
      {"sprocket_force_z_N", "N", "vertical force of the track on the sprocket (+ up)"},
      {"idler_force_z_N", "N", "vertical force of the track on the idler (+ up)"},
      {"soil_normal_force_N", "N", "total soil normal force on the track"},
      {"max_sinkage_m", "m", "largest sinkage under the track now"},
  };
  for (std::size_t k = 1; k <= nw_; ++k)
    outputs_.push_back({fmt::format("wheel_{}_load_N", k), "N", fmt::format("force of the track on road wheel {} (1 = front), + up", k)});
  for (std::size_t k = 1; k <= nw_; ++k)
    outputs_.push_back({fmt::format("wheel_{}_sinkage_m", k), "m", fmt::format("soil sinkage under road wheel {}", k)});
  for (std::size_t k = 1; k <= nw_; ++k)
    outputs_.push_back({fmt::format("wheel_{}_shoe_pressure_Pa", k), "Pa",
                        fmt::format("peak of the linear pressure under the shoe beneath road wheel {}", k)});
  for (std::size_t k = 1; k <= nw_; ++k)
    outputs_.push_back({fmt::format("wheel_{}_travel_m", k), "m",
                        fmt::format("suspension travel of road wheel {} from the design position, + up (jounce)", k)});
  outputs_.push_back({"stop_force_N", "N", "sum of the force magnitudes in the jounce and rebound stops"});
  solve_static();
}

namespace {
// True when the sprocket speed is set from outside (input 0 not NaN).
bool speed_set(const sim::ModelData& d) { return !d.inputs.empty() && !std::isnan(d.inputs[0]); }
}  // namespace

// The sprocket speed: the input when set from outside, else the drive's cubic STEP.
double RideModel::omega(double t, const sim::ModelData& d) const {
  return speed_set(d) ? d.inputs[0] : s_.drive.sprocket_speed(t);
}

double RideModel::omega_rate(double t, const sim::ModelData& d) const {
  return speed_set(d) ? 0.0 : s_.drive.sprocket_acceleration(t);
}

// Forward speed: the state (slip_model dynamic, or prescribed on the schedule, where the state follows
// (1 - i) r omega exactly), or (1 - i) r omega of the input (prescribed slip with a speed set from outside).
double RideModel::speed(double t, std::span<const double> x, const sim::ModelData& d) const {
  if (s_.drive.slip_model == SlipModel::Prescribed && speed_set(d))
    return (1.0 - s_.drive.slip) * s_.vehicle.sprocket_pitch_radius_m * omega(t, d);
  return x[kV];
}

const VariableList& RideModel::input_variables() const { return inputs_; }

void RideModel::scheduled_inputs(double t, std::span<double> u) const { u[0] = s_.drive.sprocket_speed(t); }

double RideModel::distance_bound(double t) const {
  return 1.02 * s_.vehicle.sprocket_pitch_radius_m * s_.drive.sprocket_angle(t) + 1.0;
}

std::unique_ptr<sim::ModelData> RideModel::make_data() const {
  auto d = std::make_unique<RideData>();
  d->inputs.assign(inputs_.size(), std::numeric_limits<double>::quiet_NaN());
  d->grid = TerrainGrid(grid_x0_, s_.sample_spacing_m, road_h_);
  const auto& v = s_.vehicle;
  const auto shoes = static_cast<std::size_t>(std::ceil((front_.x_m - rear_.x_m) / v.shoe_pitch_m)) + 4;
  d->shoe_N.assign(shoes, 0.0);
  d->shoe_M.assign(shoes, 0.0);
  d->shoe_shear.assign(shoes, 0.0);
  d->shoe_ahead.assign(shoes + 1, 0.0);
  d->node_F.assign(nw_ + 2, 0.0);
  d->node_x.assign(nw_ + 2, 0.0);
  d->node_z.assign(nw_ + 2, 0.0);
  d->span_T.assign(nw_ + 1, 0.0);
  d->f.wheel_track_force.assign(nw_, 0.0);
  d->f.wheel_susp_force.assign(nw_, 0.0);
  d->f.wheel_sinkage.assign(nw_, 0.0);
  d->f.wheel_travel.assign(nw_, 0.0);
  d->f.wheel_shoe_pressure.assign(nw_, 0.0);
  if (!zmax_static_.empty()) d->grid.set_max_sinkage_values(zmax_static_);
  return d;
}

void RideModel::node_geometry(double t, std::span<const double> x, RideData& d) const {
  const auto& v = s_.vehicle;
  (void)t;
  const double X = x[kD], Z = x[kZ], th = x[kTheta];
  d.node_x[0] = X + rear_.x_m;
  d.node_z[0] = Z + rear_.above_cog_m + rear_.x_m * th - rear_.radius_m;
  for (std::size_t i = 0; i < nw_; ++i) {
    d.node_x[i + 1] = X + v.road_wheel_x_m[i];
    d.node_z[i + 1] = x[kWheels + i] - v.road_wheel_radius_m;
  }
  d.node_x[nw_ + 1] = X + front_.x_m;
  d.node_z[nw_ + 1] = Z + front_.above_cog_m + front_.x_m * th - front_.radius_m;
}

void RideModel::evaluate(double t, std::span<const double> x, RideData& d, RideForces& f) const {
  const auto& v = s_.vehicle;
  node_geometry(t, x, d);
  const std::size_t K = nw_ + 2;
  const double p = v.shoe_pitch_m, b = v.shoe_width_m;
  const double track_speed = v.sprocket_pitch_radius_m * omega(t, d);
  const double slip = (track_speed - speed(t, x, d)) / std::max(track_speed, kSlipSpeedFloor);
  const double phase = -x[kS];  // shoes slip back relative to the ground
  const double j_limit = std::abs(x[kS]);
  // A diverged trial state (non-finite or absurd) must not reach the integer shoe indexing: report NaN
  // forces and let the integrator's non-finite check end the run with its status.
  auto sane = [](double q) { return std::isfinite(q) && std::abs(q) < 1e9; };
  bool ok = sane(phase) && sane(x[kZ]) && sane(x[kTheta]);
  for (std::size_t k = 0; k < K && ok; ++k) ok = sane(d.node_x[k]) && sane(d.node_z[k]);
  if (!ok) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    f.hull_force_z = f.hull_moment = f.thrust = f.compaction_resistance = f.soil_normal_total = nan;
    f.sprocket_force_z = f.idler_force_z = f.max_sinkage = f.stop_force = nan;
    std::fill(f.wheel_track_force.begin(), f.wheel_track_force.end(), nan);
    std::fill(f.wheel_travel.begin(), f.wheel_travel.end(), nan);
    std::fill(f.wheel_susp_force.begin(), f.wheel_susp_force.end(), nan);
    std::fill(f.wheel_sinkage.begin(), f.wheel_sinkage.end(), nan);
    f.shoe_phase = 0.0;
    f.shoe_first = 0;
    return;
  }
  const long k_lo = static_cast<long>(std::floor((d.node_x[0] - phase) / p));
  const long k_hi = static_cast<long>(std::floor((d.node_x[K - 1] - phase) / p));
  const auto nshoe = std::min(static_cast<std::size_t>(k_hi - k_lo + 1), d.shoe_N.size());
  f.shoe_phase = phase;
  f.shoe_first = k_lo;
  std::fill(d.shoe_N.begin(), d.shoe_N.begin() + static_cast<long>(nshoe), 0.0);
  std::fill(d.shoe_M.begin(), d.shoe_M.begin() + static_cast<long>(nshoe), 0.0);
  std::fill(d.node_F.begin(), d.node_F.end(), 0.0);
  double compaction = 0.0, normal_total = 0.0, max_sink = 0.0;
  const TerrainGrid& g = d.grid;

  // Soil normal force: each span (straight between nodes) split at the shoe pins; 2-point Gauss per piece.
  for (std::size_t j = 0; j + 1 < K; ++j) {
    const double xa = d.node_x[j], xb = d.node_x[j + 1], za = d.node_z[j];
    const double L = xb - xa, slope = (d.node_z[j + 1] - za) / L;
    double u = xa;
    long k = static_cast<long>(std::floor((u - phase) / p));
    double span_N = 0.0, span_Ma = 0.0;
    double clear_u = 0.0;
    {
      double h_u = 0.0, zm_u = 0.0;
      g.lookup(u, h_u, zm_u);
      clear_u = za - h_u;
    }
    while (u < xb) {
      const double pin = phase + static_cast<double>(k + 1) * p;
      const double w = std::min(pin, xb);
      // Skip pieces clearly above the ground (free spans): both ends higher than the road by more than
      // the profile can rise within one piece.
      double h_w = 0.0, zm_w = 0.0;
      g.lookup(w, h_w, zm_w);
      const double clear_w = (za + slope * (w - xa)) - h_w;
      const bool free_piece = clear_u > kFreeMargin && clear_w > kFreeMargin;
      clear_u = clear_w;
      if (w > u && !free_piece) {
        const double m = 0.5 * (u + w), hl = 0.5 * (w - u);
        const double rear_pin = phase + static_cast<double>(k) * p;
        double dN = 0.0, dMa = 0.0, dMr = 0.0;
        for (int q = -1; q <= 1; q += 2) {
          const double xq = m + q * hl * kGaussX;
          double hq = 0.0, zmq = 0.0;
          g.lookup(xq, hq, zmq);
          const double zs = hq - (za + slope * (xq - xa));
          if (zs > max_sink) max_sink = zs;
          const double pr = law_.pressure(zs, zmq);
          const double fq = b * hl * pr;
          dN += fq;
          dMa += fq * (xq - xa);
          dMr += fq * (xq - rear_pin);
        }
        span_N += dN;
        span_Ma += dMa;
        const auto ks = static_cast<std::size_t>(std::clamp(k - k_lo, 0L, static_cast<long>(nshoe) - 1));
        d.shoe_N[ks] += dN;
        d.shoe_M[ks] += dMr;
        compaction += dN * slope;
      }
      if (pin >= xb) break;
      u = pin;
      ++k;
    }
    d.node_F[j] += span_N - span_Ma / L;
    d.node_F[j + 1] += span_Ma / L;
    normal_total += span_N;
  }

  // Shear under each shoe from its linear pressure; thrust ahead of each shoe for the track tension.
  const double x_front = d.node_x[nw_];  // shear displacement counted from the front road wheel
  double thrust = 0.0;
  d.shoe_ahead[nshoe] = 0.0;
  // Fast path for fully loaded shoes (trapezoid) behind the shear start: exp(-|j|/K) factorises into a
  // per-shoe and a per-point factor, one exp per shoe instead of one per quadrature point (same value).
  const double xi0 = 0.5 * p * (1.0 - kGaussX), xi1 = 0.5 * p * (1.0 + kGaussX);
  const double aslip = std::abs(slip), sgn = slip < 0.0 ? -1.0 : 1.0;
  const double e0 = std::exp(aslip * xi0 / law_.K), e1 = std::exp(aslip * xi1 / law_.K);
  for (std::size_t ks = nshoe; ks-- > 0;) {
    double F = 0.0;
    const double N = d.shoe_N[ks];
    if (N > 0.0) {
      const double Mc = d.shoe_M[ks] - 0.5 * p * N;
      const ShoePressure sp = linear_shoe_pressure(N, Mc, p, b);
      const double front_pin = phase + static_cast<double>(k_lo + static_cast<long>(ks) + 1) * p;
      const double df = x_front - front_pin;
      if (sp.contact == ShoeContact::Trapezoid && df + p - xi1 > 0.0 && aslip * (df + p - xi0) <= j_limit) {
        const double base = std::exp(-aslip * (df + p) / law_.K);
        const double t0 = (law_.c + sp.at(xi0) * law_.tan_phi) * (1.0 - base * e0);
        const double t1 = (law_.c + sp.at(xi1) * law_.tan_phi) * (1.0 - base * e1);
        F = sgn * b * 0.5 * p * (t0 + t1);
      } else {
        F = shoe_shear_force(sp, law_, p, b, df, slip, j_limit);
      }
    }
    d.shoe_shear[ks] = F;
    d.shoe_ahead[ks] = d.shoe_ahead[ks + 1] + F;
    thrust += F;
  }

  // Track tension per span (pretension + thrust generated ahead of the span's midpoint) and its
  // vertical components on the nodes (a taut straight span pulls each end toward the other).
  const double T0 = v.track_pretension_N;
  for (std::size_t j = 0; j + 1 < K; ++j) {
    const double xm = 0.5 * (d.node_x[j] + d.node_x[j + 1]);
    const long km = static_cast<long>(std::floor((xm - phase) / p));
    const auto ks = static_cast<std::size_t>(std::clamp(km - k_lo, 0L, static_cast<long>(nshoe) - 1));
    const double frac = std::clamp((phase + static_cast<double>(km + 1) * p - xm) / p, 0.0, 1.0);
    const double T = T0 + d.shoe_ahead[ks + 1] + frac * d.shoe_shear[ks];
    d.span_T[j] = T;
    const double dx = d.node_x[j + 1] - d.node_x[j], dz = d.node_z[j + 1] - d.node_z[j];
    const double fz = T * dz / std::hypot(dx, dz);
    d.node_F[j] += fz;
    d.node_F[j + 1] -= fz;
  }

  // Suspension.
  const double Z = x[kZ], th = x[kTheta], vz = x[kVz], w = x[kW];
  // Travel stops: linear springs of rate k_stop beyond the jounce and rebound travels (from the design
  // position, where gap = 0 and the spring carries hull weight / wheel count).
  double Fz = 0.0, M = 0.0, stops = 0.0;
  for (std::size_t i = 0; i < nw_; ++i) {
    const double a = v.road_wheel_x_m[i];
    const double gap = (Z - v.road_wheel_axle_below_cog_m + a * th) - x[kWheels + i];
    const double gap_rate = vz + a * w - x[kWheels + nw_ + i];
    double Fs = v.suspension_stiffness_N_per_m * (free_length_ - gap) - v.suspension_damping_Ns_per_m * gap_rate;
    double Fstop = 0.0;
    if (-gap > jounce_) Fstop = k_stop_ * (-gap - jounce_);
    else if (gap > rebound_) Fstop = -k_stop_ * (gap - rebound_);
    Fs += Fstop;
    stops += std::abs(Fstop);
    f.wheel_travel[i] = -gap;
    f.wheel_susp_force[i] = Fs;
    f.wheel_track_force[i] = d.node_F[i + 1];
    f.wheel_sinkage[i] = g.height(d.node_x[i + 1]) - d.node_z[i + 1];
    Fz += Fs;
    M += a * Fs;
  }
  // Track on sprocket and idler: vertical node forces at their x, horizontal span pulls at their rims.
  const double FS = d.node_F[0], FI = d.node_F[K - 1];
  Fz += FS + FI;
  M += rear_.x_m * FS + front_.x_m * FI;
  {
    const double dx = d.node_x[1] - d.node_x[0], dz = d.node_z[1] - d.node_z[0];
    const double Fx = d.span_T[0] * dx / std::hypot(dx, dz);  // forward
    M -= (rear_.above_cog_m - rear_.radius_m) * Fx;
  }
  {
    const double dx = d.node_x[K - 1] - d.node_x[K - 2], dz = d.node_z[K - 1] - d.node_z[K - 2];
    const double Fx = -d.span_T[K - 2] * dx / std::hypot(dx, dz);  // rearward
    M -= (front_.above_cog_m - front_.radius_m) * Fx;
  }
  f.hull_force_z = Fz;
  f.hull_moment = M;
  const bool rear_drive = v.sprocket == SprocketPosition::Rear;
  f.sprocket_force_z = rear_drive ? FS : FI;
  f.idler_force_z = rear_drive ? FI : FS;
  f.stop_force = stops;
  f.thrust = thrust;
  f.compaction_resistance = compaction;
  f.soil_normal_total = normal_total;
  f.max_sinkage = max_sink;
}

void RideModel::derivatives(double t, std::span<const double> x, int /*mode*/, sim::ModelData& data,
                            std::span<double> dxdt) const {
  auto& d = static_cast<RideData&>(data);
  RideForces& f = d.f;
  evaluate(t, x, d, f);
  const auto& v = s_.vehicle;
  dxdt[kZ] = x[kVz];
  dxdt[kTheta] = x[kW];
  dxdt[kVz] = f.hull_force_z / m_h_ - kG;
  dxdt[kW] = f.hull_moment / v.pitch_inertia_kgm2;
  const double r = v.sprocket_pitch_radius_m;
  const double vx = speed(t, x, d);
  dxdt[kD] = vx;
  dxdt[kS] = r * omega(t, d) - vx;
  if (s_.drive.slip_model == SlipModel::Prescribed)
    dxdt[kV] = (1.0 - s_.drive.slip) * r * omega_rate(t, d);
  else
    dxdt[kV] = (f.thrust - f.compaction_resistance -
                s_.drive.internal_resistance_coefficient * v.half_vehicle_mass_kg * kG * (x[kV] > 0 ? 1.0 : 0.0)) /
               v.half_vehicle_mass_kg;
  for (std::size_t i = 0; i < nw_; ++i) {
    dxdt[kWheels + i] = x[kWheels + nw_ + i];
    dxdt[kWheels + nw_ + i] = (f.wheel_track_force[i] - f.wheel_susp_force[i]) / v.road_wheel_mass_kg - kG;
  }
}

void RideModel::solve_static() {
  const auto& v = s_.vehicle;
  const std::size_t n = 2 + nw_;
  auto data = make_data();
  auto& d = static_cast<RideData&>(*data);
  std::vector<double> x(kWheels + 2 * nw_, 0.0), dx(x.size());
  const double W = v.half_vehicle_mass_kg * kG;
  const double len = v.road_wheel_x_m.back() - v.road_wheel_x_m.front() + (v.road_wheel_x_m[1] - v.road_wheel_x_m[0]);
  const double z0 = law_.virgin_sinkage(W / (v.shoe_width_m * len));
  double mean_zw = 0.0;
  for (std::size_t i = 0; i < nw_; ++i) {
    x[kWheels + i] = d.grid.height(v.road_wheel_x_m[i]) + v.road_wheel_radius_m - z0;
    mean_zw += x[kWheels + i] / static_cast<double>(nw_);
  }
  x[kZ] = mean_zw + v.road_wheel_axle_below_cog_m;
  auto residual = [&](const std::vector<double>& xs, std::vector<double>& r) {
    derivatives(0.0, xs, 0, d, dx);
    r[0] = dx[kVz] * m_h_;
    r[1] = dx[kW] * v.pitch_inertia_kgm2;
    for (std::size_t i = 0; i < nw_; ++i) r[2 + i] = dx[kWheels + nw_ + i] * v.road_wheel_mass_kg;
  };
  auto unknown = [&](std::size_t u) -> double& { return u == 0 ? x[kZ] : u == 1 ? x[kTheta] : x[kWheels + u - 2]; };
  std::vector<double> r(n), r2(n);
  Eigen::MatrixXd J(static_cast<long>(n), static_cast<long>(n));
  Eigen::VectorXd rhs(static_cast<long>(n));
  // Newton on virgin soil, then again with the memory the static sinkage leaves (so that the state is an
  // equilibrium of the model as it runs: memory interpolated between grid points).
  // Converged at a residual of 1e-7 of the weight; where the residual has a small jump near the root (the
  // memory's interpolation between grid points under a shoe), the best point within 1e-3 of the weight
  // (a wheel force 0.1 % of the weight away from balance) is taken.
  for (int pass = 0; pass < 3; ++pass) {
    bool ok = false;
    double best = std::numeric_limits<double>::infinity();
    std::vector<double> x_best = x;
    for (int it = 0; it < 100; ++it) {
      residual(x, r);
      double rmax = 0.0;
      for (double e : r) rmax = std::max(rmax, std::abs(e));
      if (rmax < best) {
        best = rmax;
        x_best = x;
      }
      if (rmax < 1e-7 * W) {
        ok = true;
        break;
      }
      for (std::size_t u = 0; u < n; ++u) {
        const double h = 1e-8;
        const double keep = unknown(u);
        unknown(u) = keep + h;
        residual(x, r2);
        unknown(u) = keep;
        for (std::size_t q = 0; q < n; ++q) J(static_cast<long>(q), static_cast<long>(u)) = (r2[q] - r[q]) / h;
        rhs[static_cast<long>(u)] = -r[u];
      }
      Eigen::VectorXd step = J.partialPivLu().solve(rhs);
      const double big = step.lpNorm<Eigen::Infinity>();
      const double limit = 0.01;  // m (or rad): damped Newton
      if (!std::isfinite(big)) break;
      if (big > limit) step *= limit / big;
      // Backtracking: the residual has kinks (where the sinkage meets the soil's memory, which is where
      // the second pass's equilibrium lies), across which a full step can cycle; halve until it falls.
      std::vector<double> keep(n);
      for (std::size_t u = 0; u < n; ++u) keep[u] = unknown(u);
      for (int half = 0; half < 30; ++half) {
        for (std::size_t u = 0; u < n; ++u) unknown(u) = keep[u] + step[static_cast<long>(u)];
        residual(x, r2);
        double r2max = 0.0;
        for (double e : r2) r2max = std::max(r2max, std::abs(e));
        if (r2max < rmax) break;
        step *= 0.5;
      }
    }
    if (!ok && best < 1e-3 * W) {
      x = x_best;
      ok = true;
    }
    if (!ok) {
      no_equilibrium_ = "no static equilibrium of this vehicle on this soil: the static sinkage does not converge "
                        "(it sinks without limit, or deeper than the model covers)";
      return;
    }
    after_step(0.0, x, 0, d);
  }
  x_static_ = x;
  // The vehicle has pressed the soil to its static sinkage before it starts.
  zmax_static_ = d.grid.max_sinkage_values();
}

void RideModel::initial_state(sim::ModelData& data, std::span<double> x, int& mode) const {
  if (!no_equilibrium_.empty()) throw ConfigError({}, "ground", no_equilibrium_);
  auto& d = static_cast<RideData&>(data);
  d.grid.set_max_sinkage_values(zmax_static_);
  std::copy(x_static_.begin(), x_static_.end(), x.begin());
  // Without a ramp the run starts at speed: no slip yet (dynamic) or the prescribed slip.
  const double slip0 = s_.drive.slip_model == SlipModel::Prescribed ? s_.drive.slip : 0.0;
  x[kV] = (1.0 - slip0) * s_.vehicle.sprocket_pitch_radius_m * omega(0.0, data);
  mode = 0;
}

void RideModel::after_step(double t, std::span<const double> x, int /*mode*/, sim::ModelData& data) const {
  auto& d = static_cast<RideData&>(data);
  node_geometry(t, x, d);
  for (double v : d.node_x)
    if (!std::isfinite(v)) return;
  TerrainGrid& g = d.grid;
  const std::size_t K = nw_ + 2;
  std::size_t j = 0;
  for (std::size_t q = g.first_index_at_or_after(d.node_x[0]); q < g.size(); ++q) {
    const double xg = g.x_at(q);
    if (xg > d.node_x[K - 1]) break;
    while (j + 2 < K && xg > d.node_x[j + 1]) ++j;
    const double w = (xg - d.node_x[j]) / (d.node_x[j + 1] - d.node_x[j]);
    const double zt = d.node_z[j] + w * (d.node_z[j + 1] - d.node_z[j]);
    g.record(q, g.height_at(q) - zt);
  }
}

void RideModel::outputs(double t, std::span<const double> x, int mode, sim::ModelData& data, std::span<double> y) const {
  auto& d = static_cast<RideData&>(data);
  std::vector<double> dx(x.size());
  derivatives(t, x, mode, data, dx);
  const RideForces& f = d.f;
  const auto& v = s_.vehicle;
  std::size_t o = 0;
  y[o++] = dx[kVz];
  y[o++] = x[kZ] - x_static_[kZ];
  y[o++] = x[kTheta] * 180.0 / std::numbers::pi;
  y[o++] = dx[kW];
  y[o++] = x[kD];
  const double w = omega(t, data), vx = speed(t, x, data);
  y[o++] = vx;
  y[o++] = w;
  const double vt = v.sprocket_pitch_radius_m * w;
  y[o++] = vt > kSlipSpeedFloor ? (vt - vx) / vt : 0.0;
  y[o++] = f.thrust;
  y[o++] = f.compaction_resistance;
  y[o++] = f.sprocket_force_z;
  y[o++] = f.idler_force_z;
  y[o++] = f.soil_normal_total;
  y[o++] = f.max_sinkage;
  for (std::size_t k = 0; k < nw_; ++k) y[o++] = f.wheel_track_force[nw_ - 1 - k];
  for (std::size_t k = 0; k < nw_; ++k) y[o++] = f.wheel_sinkage[nw_ - 1 - k];
  const double p = v.shoe_pitch_m;
  const std::size_t o_pressure = o;
  o += nw_;
  for (std::size_t k = 0; k < nw_; ++k) y[o++] = f.wheel_travel[nw_ - 1 - k];
  y[o++] = f.stop_force;
  o = o_pressure;
  for (std::size_t k = 0; k < nw_; ++k) {
    const std::size_t i = nw_ - 1 - k;
    const double xn = d.node_x[i + 1];
    if (!std::isfinite(xn) || !std::isfinite(f.shoe_phase) || std::abs(xn) > 1e9) {
      y[o++] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    const long ks = static_cast<long>(std::floor((xn - f.shoe_phase) / p)) - f.shoe_first;
    double pmax = 0.0;
    if (ks >= 0 && static_cast<std::size_t>(ks) < d.shoe_N.size()) {
      const auto u = static_cast<std::size_t>(ks);
      const double N = d.shoe_N[u];
      pmax = linear_shoe_pressure(N, d.shoe_M[u] - 0.5 * p * N, p, v.shoe_width_m).max();
    }
    y[o++] = pmax;
  }
}

// Immobilised when a road wheel sinks beyond max_sinkage_m. Travel beyond the jounce and rebound
// stops is not a verdict: the stops carry it (stop_force_N).
void RideModel::monitor(double t, std::span<const double> x, int /*mode*/, sim::ModelData& data, sim::Verdict& verdict) const {
  auto& d = static_cast<RideData&>(data);
  const auto& v = s_.vehicle;
  node_geometry(t, x, d);
  double sink = 0.0;
  for (std::size_t i = 0; i < nw_; ++i) sink = std::max(sink, d.grid.height(d.node_x[i + 1]) - d.node_z[i + 1]);
  verdict.indicator = "max_wheel_sinkage_m";
  verdict.indicator_max = std::max(verdict.indicator_max, sink);
  if (verdict.unstable) return;
  if (sink > v.max_sinkage_m) {
    verdict.unstable = true;
    verdict.since_s = t;
    verdict.reason = fmt::format("vehicle immobilised: road-wheel sinkage {:.3f} m exceeds max_sinkage_m {:g} m", sink,
                                 v.max_sinkage_m);
  }
}

std::vector<double> RideModel::breakpoints() const {
  if (s_.drive.ramp_time_s > 0.0) return {s_.drive.ramp_time_s};
  return {};
}

std::string RideModel::describe_state(std::span<const double> x, int /*mode*/) const {
  return fmt::format("hull z {:.4f} m, pitch {:.3f} deg, vz {:.3f} m/s", x[kZ], x[kTheta] * 180.0 / std::numbers::pi,
                     x[kVz]);
}

// The suspension's time scales (the soil under a wheel is softer than a stiff spring, so a spring far
// beyond its plausible rate sets the fastest one): wheel hop sqrt(m_w / k), its damping m_w / c, hull
// heave sqrt(m_h / (n k)).
std::vector<sim::MemoryMapInfo> RideModel::memory_maps() const {
  return {{"rut_profile",
           "the terrain memory where the run ended: one row per grid point of the road the track pressed",
           {{"x_m", "m", "distance along the road (the run starts with the rear end wheel near x = 0)"},
            {"road_height_m", "m", "height of the undisturbed road surface (ISO 8608 profile), + up"},
            {"rut_depth_m", "m", "rut depth: the largest sinkage below the road surface reached there"}},
           road_h_.size(),
           fmt::format("ground.sample_spacing_m = {:g} m over the {} points this run may reach", s_.sample_spacing_m,
                       road_h_.size())}};
}

std::vector<double> RideModel::memory_map(std::size_t k, const sim::ModelData& data) const {
  if (k != 0) return {};
  const TerrainGrid& g = static_cast<const RideData&>(data).grid;
  std::vector<double> rows;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (g.max_sinkage_at(i) > 0.0) rows.insert(rows.end(), {g.x_at(i), g.height_at(i), g.max_sinkage_at(i)});
  return rows;
}

std::vector<sim::TimeScale> RideModel::time_scales() const {
  const auto& v = s_.vehicle;
  const double k = v.suspension_stiffness_N_per_m, c = v.suspension_damping_Ns_per_m, mw = v.road_wheel_mass_kg;
  const double n = static_cast<double>(nw_);
  // Named as the file the user wrote names them: the vehicle file's heave rates (per wheel: / n) or the
  // half-vehicle file's per-wheel rates.
  const bool full = v.derived_from_vehicle_file;
  const std::string spring = full ? fmt::format("vehicle suspension.heave_stiffness_N_per_m = {:g} N/m / {} wheels", k * n, nw_)
                                  : fmt::format("vehicle suspension_stiffness_N_per_m = {:g} N/m", k);
  const std::string damper = full ? fmt::format("vehicle suspension.heave_damping_Ns_per_m = {:g} N s/m / {} wheels", c * n, nw_)
                                  : fmt::format("vehicle suspension_damping_Ns_per_m = {:g} N s/m", c);
  const std::string wheel = fmt::format("{} = {:g} kg", full ? "ride.road_wheel_mass_kg" : "road_wheel_mass_kg", mw);
  const std::string ratio = full ? "ride.stop_stiffness_ratio" : "stop_stiffness_ratio";
  std::vector<sim::TimeScale> out;
  out.push_back({std::sqrt(mw / k), fmt::format("{} on {} (wheel hop)", spring, wheel)});
  if (c > 0.0) out.push_back({mw / c, fmt::format("{} on {}", damper, wheel)});
  out.push_back({std::sqrt(mw / ((1.0 + v.stop_stiffness_ratio) * k)),
                 fmt::format("vehicle {} = {:g} x the spring rate ({}) on {} (wheel on its travel stop)", ratio,
                             v.stop_stiffness_ratio, spring, wheel)});
  out.push_back({std::sqrt(m_h_ / (n * k)), fmt::format("{} x {} wheels under the hull mass {:g} kg (heave)", spring, nw_, m_h_)});
  return out;
}

}  // namespace trackdyn::soft
