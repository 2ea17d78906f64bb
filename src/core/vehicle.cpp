#include "trackdyn/core/vehicle.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "trackdyn/core/terrain.hpp"

namespace trackdyn {

void Track::check(const schema::Context& ctx) const {
  check_positions(ctx);
  if (running_gear) {
    // A shoe longer than the road-wheel spacing would bridge two wheels: the layout is inconsistent.
    const double pitch = running_gear->shoe_pitch_m;
    const std::vector<double> x = wheel_positions();
    double spacing = contact_length_m;
    for (std::size_t i = 1; i < x.size(); ++i) spacing = std::min(spacing, x[i] - x[i - 1]);
    if (pitch > spacing + 1e-9)
      ctx.fail("running_gear.shoe_pitch_m",
               fmt::format("expected a shoe pitch no larger than the smallest road-wheel spacing {:g} m, got {:g}",
                           spacing, pitch));
  }
}

void Track::check_positions(const schema::Context& ctx) const {
  const auto& p = road_wheels.positions_m;
  if (p.empty()) return;
  if (static_cast<int>(p.size()) != road_wheels.count)
    ctx.fail("road_wheels.positions_m",
             fmt::format("expected {} positions (road_wheels.count), got {}", road_wheels.count, p.size()));
  const double half = 0.5 * contact_length_m + 1e-9;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (std::abs(p[i]) > half)
      ctx.fail(fmt::format("road_wheels.positions_m[{}]", i),
               fmt::format("expected a position within +/- contact_length_m/2 = {:g} m, got {:g}", half, p[i]));
    if (i > 0 && !(p[i] > p[i - 1]))
      ctx.fail(fmt::format("road_wheels.positions_m[{}]", i), "expected positions increasing from rear to front");
  }
}

std::vector<double> Track::wheel_positions() const {
  if (!road_wheels.positions_m.empty()) return road_wheels.positions_m;
  const int n = road_wheels.count;
  std::vector<double> x(static_cast<std::size_t>(n));
  for (int q = 0; q < n; ++q) x[static_cast<std::size_t>(q)] = contact_length_m * (static_cast<double>(q) / (n - 1) - 0.5);
  return x;
}

void Vehicle::check(const schema::Context& ctx) const {
  if (std::abs(cog.x_m) >= 0.5 * track.contact_length_m)
    ctx.fail("cog.x_m", fmt::format("expected the CoG within the contact length (|x| < {:g} m), got {:g}",
                                    0.5 * track.contact_length_m, cog.x_m));
  if (cog.y_m == 0.0 && !(0.5 * track.gauge_m > 0.0))  // a central CoG is between any two tracks
    ctx.fail("track.gauge_m", fmt::format("expected a gauge whose half is a length > 0 m, got {:g} m", track.gauge_m));
  if (std::abs(cog.y_m) >= 0.5 * track.gauge_m)
    ctx.fail("cog.y_m",
             fmt::format("expected the CoG between the tracks (|y| < {:g} m), got {:g}", 0.5 * track.gauge_m, cog.y_m));
}


}  // namespace trackdyn

namespace trackdyn {
Terrain default_hard_ground() {
  Terrain t;
  t.name = "hard ground (default)";
  t.friction_coefficient = 0.8;
  return t;
}
}  // namespace trackdyn
