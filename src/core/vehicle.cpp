#include "trackdyn/core/vehicle.hpp"

#include <fmt/format.h>

#include "trackdyn/core/terrain.hpp"
#include "trackdyn/io/yaml.hpp"

namespace trackdyn {

void Track::check(const schema::Context& ctx) const {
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
  if (std::abs(cog.y_m) >= 0.5 * track.gauge_m)
    ctx.fail("cog.y_m",
             fmt::format("expected the CoG between the tracks (|y| < {:g} m), got {:g}", 0.5 * track.gauge_m, cog.y_m));
}

Vehicle load_vehicle(const std::string& path, const std::vector<std::string>& overrides) {
  return io::load_yaml_file<Vehicle>(path, overrides);
}

Terrain load_terrain(const std::string& path, const std::vector<std::string>& overrides) {
  return io::load_yaml_file<Terrain>(path, overrides);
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
