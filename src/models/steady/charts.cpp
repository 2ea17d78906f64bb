#include "trackdyn/models/steady/charts.hpp"

#include "trackdyn/models/steady/skid_steer.hpp"

namespace trackdyn::steady {

Charts make_charts() {
  Charts ch;
  for (int k = 1; k < 400; ++k) {
    const double x = k / 400.0;
    const double b = slip_radius(x);
    ch.track.push_back({x, b, slew_moment(b)});
  }
  for (int ci = 1; ci <= 10; ++ci) {
    const double c = 0.1 * ci;
    const double lim = operating_condition_limit(c);
    // The saturated end points, where the curves meet the X' = +-1 boundaries.
    ch.track_forces.push_back({c, -lim, -1.0, 1.0 - lim});
    for (int k = -200; k <= 200; ++k) {
      const double xe = lim * k / 200.0 * (1.0 - 1e-9);
      const auto s = solve_track_pair(c, xe, lim);
      if (s.steerable) ch.track_forces.push_back({c, xe, s.tracks.force_inner, s.tracks.force_outer});
    }
    ch.track_forces.push_back({c, lim, lim - 1.0, 1.0});
  }
  for (int k = 1; k <= 300; ++k) {
    const double c = 0.005 * k;
    const auto s = solve_track_pair(c, 0.0);
    ch.level_ground.push_back({c, s.tracks.force_outer, s.tracks.beta_outer});
    ch.limit.push_back({c, s.limit});
  }
  return ch;
}

}  // namespace trackdyn::steady
