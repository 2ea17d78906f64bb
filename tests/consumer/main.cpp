// Uses the installed library: solves the CVR(T) level-ground turn and checks it against eq. 22.
#include <trackdyn/models/steady/skid_steer.hpp>

#include <cmath>
#include <cstdio>

int main() {
  trackdyn::Vehicle v;
  v.mass_kg = 8074;
  v.track.contact_length_m = 2.62;
  v.track.gauge_m = 1.716;
  v.track.sprocket_radius_m = 0.25;
  trackdyn::steady::SteadyCase c;
  c.steer_ratio = 2.0;
  const auto r = trackdyn::steady::solve(v, trackdyn::default_hard_ground(), c);
  const double expected = 3.0 * (0.858 + r.tracks.beta_outer * 1.31);
  std::printf("R = %.4f m (eq. 22: %.4f m)\n", r.radius_m, expected);
  return r.ok() && std::abs(r.radius_m - expected) < 1e-9 ? 0 : 1;
}
