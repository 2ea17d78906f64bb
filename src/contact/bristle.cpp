#include "trackdyn/contact/bristle.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace trackdyn::contact {

BristleContact::BristleContact(TrackModuleParams geometry, BristleParams params) : p_(std::move(geometry)), b_(params) {
  validate(p_);
  schema::validate(b_);
  for (std::size_t i = 0; i < p_.wheel_x_m.size(); ++i) {
    states_.push_back({fmt::format("wheel{}_bristle_x_m", i + 1), "m",
                       fmt::format("bristle deflection at road wheel {} along the track", i + 1)});
    states_.push_back({fmt::format("wheel{}_bristle_y_m", i + 1), "m",
                       fmt::format("bristle deflection at road wheel {} across the track", i + 1)});
  }
}

TrackForces BristleContact::evaluate(const TrackKinematics& k, const TrackLoad& load, std::span<const double> z,
                                     std::span<double> dz, WheelForce* wheels) const {
  const std::size_t n = p_.wheel_x_m.size();
  std::array<double, kMaxRoadWheels> buffer;  // NOLINT: written by distribute_normal_load before any read
  double* N = buffer.data();
  TrackForces f;
  f.load_status = distribute_normal_load(p_, load, N);
  const double sx = k.vx_mps - k.belt_speed_mps;  // pad sliding velocity along the track (eq. 3.4)
  const double w = k.yaw_rate_radps;
  const double s0 = b_.stiffness_per_m, s1 = b_.damping_s_per_m, vd = b_.damping_speed_mps;
  const double mu[2] = {p_.mu_longitudinal, p_.mu_lateral};
  double fl = 0.0, ft = 0.0, m = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = p_.wheel_x_m[i];
    const double s[2] = {sx, k.vy_mps + w * x};
    const double speed = std::hypot(s[0], s[1]);
    const double damping = s1 * std::exp(-(speed / vd) * (speed / vd));
    double fi[2];
    for (int a = 0; a < 2; ++a) {
      const double za = z[2 * i + a];
      // With mu = 0 on an axis the bristle carries nothing and stays undeflected.
      const double dza = mu[a] > 0.0 ? s[a] - s0 * speed * za / mu[a] : -s0 * speed * za;
      if (!dz.empty()) dz[2 * i + a] = dza;
      fi[a] = mu[a] > 0.0 ? -N[i] * (s0 * za + damping * dza) : 0.0;
    }
    fl += fi[0];
    ft += fi[1];
    m += x * fi[1];
    if (wheels) wheels[i] = WheelForce{x, N[i], fi[0], fi[1], s[0], s[1]};
  }
  f.longitudinal_N = fl;
  f.lateral_N = ft;
  f.moment_Nm = m;
  f.drive_torque_Nm = fl * p_.drive_wheel_radius_m;
  set_spin_pole(k, f);
  return f;
}

double BristleContact::stored_energy_J(std::span<const double> z, const TrackLoad& load) const {
  std::array<double, kMaxRoadWheels> buffer;  // NOLINT: written by distribute_normal_load before any read
  distribute_normal_load(p_, load, buffer.data());
  double e = 0.0;
  for (std::size_t i = 0; i < p_.wheel_x_m.size(); ++i)
    e += 0.5 * buffer[i] * b_.stiffness_per_m * (z[2 * i] * z[2 * i] + z[2 * i + 1] * z[2 * i + 1]);
  return e;
}

SlipCoupling BristleContact::slip_coupling(double load_N) const {
  SlipCoupling c;
  c.stiffness_N_per_m = b_.stiffness_per_m * load_N;
  c.stiffness_origin = fmt::format("bristle stiffness_per_m = {:g} 1/m on a track load of {:.3g} N ({:.3g} N/m) (while the "
                                   "pads stick)",
                                   b_.stiffness_per_m, load_N, c.stiffness_N_per_m);
  if (b_.damping_s_per_m > 0.0) {
    c.damping_Ns_per_m = b_.damping_s_per_m * load_N;
    c.damping_origin = fmt::format("bristle damping_s_per_m = {:g} s/m on a track load of {:.3g} N ({:.3g} N s/m) (while the "
                                   "pads stick)",
                                   b_.damping_s_per_m, load_N, c.damping_Ns_per_m);
  }
  return c;
}

std::vector<sim::TimeScale> BristleContact::time_scales(double /*load_N*/, double speed_mps) const {
  // dz/dt = s - sigma0 |s| M^-1 z: the deflection relaxes at sigma0 |s| / mu while the pad slides at |s|.
  const double mu = std::max(p_.mu_longitudinal, p_.mu_lateral);
  if (!(speed_mps > 0.0) || !(mu > 0.0)) return {};
  return {{mu / (b_.stiffness_per_m * speed_mps),
           fmt::format("bristle stiffness_per_m = {:g} 1/m with mu {:g} at a sliding speed of {:g} m/s (while the pads "
                       "slide that fast: relaxation of the bristles, mu / (sigma0 V))",
                       b_.stiffness_per_m, mu, speed_mps)}};
}

}  // namespace trackdyn::contact
