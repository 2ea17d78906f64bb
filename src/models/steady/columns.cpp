#include "trackdyn/models/steady/columns.hpp"

#include <cmath>
#include <string_view>

namespace trackdyn::steady {

const std::vector<ResultColumn>& result_columns() {
  using R = SteadyResult;
  static const std::vector<ResultColumn> cols = {
      {"steer_ratio", "-", "steer ratio n = outer / inner sprocket speed", [](const R& r) { return r.steer_ratio; }},
      {"radius_m", "m", "radius of turn to the vehicle centre-line", [](const R& r) { return r.radius_m; }},
      {"operating_condition", "-", "operating condition X'e = external longitudinal load / (mu Z)",
       [](const R& r) { return r.operating_condition; }, true},
      {"operating_condition_limit", "-", "largest |X'e| that still steers at this C/L",
       [](const R& r) { return r.operating_condition_limit; }, true},
      {"beta_outer", "-", "outer track: non-dimensional slip radius", [](const R& r) { return r.tracks.beta_outer; }},
      {"beta_inner", "-", "inner track: non-dimensional slip radius", [](const R& r) { return r.tracks.beta_inner; }},
      {"force_outer_nd", "-", "outer track: force X'o = X / (mu Z)", [](const R& r) { return r.tracks.force_outer; }},
      {"force_inner_nd", "-", "inner track: force X'i = X / (mu Z)", [](const R& r) { return r.tracks.force_inner; }},
      {"moment_outer_nd", "-", "outer track: slew moment M'o = M / (mu Z L)", [](const R& r) { return r.tracks.moment_outer; }},
      {"moment_inner_nd", "-", "inner track: slew moment M'i = M / (mu Z L)", [](const R& r) { return r.tracks.moment_inner; }},
      {"force_outer_N", "N", "outer track: longitudinal force, + forward", [](const R& r) { return r.force_outer_N; }},
      {"force_inner_N", "N", "inner track: longitudinal force, + forward", [](const R& r) { return r.force_inner_N; }},
      {"torque_outer_Nm", "N m", "outer sprocket torque", [](const R& r) { return r.torque_outer_Nm; }},
      {"torque_inner_Nm", "N m", "inner sprocket torque", [](const R& r) { return r.torque_inner_Nm; }},
      {"speed_mps", "m/s", "vehicle speed along its path", [](const R& r) { return r.speed_mps; }, true},
      {"acceleration_mps2", "m/s^2", "longitudinal acceleration", [](const R& r) { return r.acceleration_mps2; }, true},
      {"yaw_rate_radps", "rad/s", "yaw rate", [](const R& r) { return r.yaw_rate_radps; }},
      {"sprocket_speed_outer_radps", "rad/s", "outer sprocket speed", [](const R& r) { return r.sprocket_speed_outer_radps; }},
      {"sprocket_speed_inner_radps", "rad/s", "inner sprocket speed", [](const R& r) { return r.sprocket_speed_inner_radps; }},
      {"slip_factor", "-", "slip factor 1 + (beta_o + beta_i) L / (2 R)", [](const R& r) { return r.slip_factor; }},
      {"power_regenerative_W", "W", "sprocket power with a regenerative steering transmission",
       [](const R& r) { return r.power_regenerative_W; }},
      {"power_non_regenerative_W", "W", "sprocket power with a non-regenerative steering transmission",
       [](const R& r) { return r.power_non_regenerative_W; }},
      {"power_required_W", "W", "sprocket power for the vehicle's own steering transmission",
       [](const R& r) { return r.power_required_W; }},
      {"lateral_acceleration_mps2", "m/s^2", "lateral acceleration (above 3 m/s^2: beyond the low-speed validity)",
       [](const R& r) { return r.lateral_acceleration_mps2; }},
  };
  return cols;
}

std::optional<double> table_cell(const ResultColumn& c, const SteadyResult& r, const SteadyCase& in) {
  const std::string_view n = c.name;
  if (!r.ok() && n == "steer_ratio" && in.steer_ratio) return *in.steer_ratio;
  if (!r.ok() && n == "radius_m" && in.radius_m) return *in.radius_m;
  if (!r.computed() && !c.always) return std::nullopt;
  const double x = c.get(r);
  if (!std::isfinite(x)) return std::nullopt;
  return x;
}

}  // namespace trackdyn::steady
