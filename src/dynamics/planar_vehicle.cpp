#include "trackdyn/dynamics/planar_vehicle.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace trackdyn::dynamics {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

PlanarVehicle make_planar_vehicle(const Vehicle& vehicle, const Terrain& terrain, const Slope& slope,
                                  LoadTransfer load_transfer, contact::FrictionLaw law, double regularisation_speed_mps) {
  PlanarVehicle m;
  m.track = contact::make_track_module_params(vehicle, terrain, law, regularisation_speed_mps);
  if (!(vehicle.yaw_radius_of_gyration_m > 0.0))
    throw ConfigError({}, "vehicle.yaw_radius_of_gyration_m", "the transient model needs a yaw radius of gyration > 0 m");
  if (!(slope.angle_deg >= 0.0 && slope.angle_deg < 90.0) || !std::isfinite(slope.ascent_direction_deg))
    throw ConfigError({}, "slope.angle_deg", fmt::format("expected [0, 90) deg, got {}", slope.angle_deg));
  m.mass_kg = vehicle.mass_kg;
  m.yaw_inertia_kgm2 = vehicle.mass_kg * vehicle.yaw_radius_of_gyration_m * vehicle.yaw_radius_of_gyration_m;
  m.cog_x_m = vehicle.cog.x_m;
  m.cog_y_m = vehicle.cog.y_m;
  m.cog_height_m = vehicle.cog.height_m;
  m.gauge_m = vehicle.track.gauge_m;
  m.gravity_mps2 = terrain.gravity_mps2;
  m.slope_rad = slope.angle_deg * kDeg;
  m.ascent_direction_rad = slope.ascent_direction_deg * kDeg;
  m.rolling_resistance = terrain.specific_rolling_resistance;
  m.load_transfer = load_transfer;
  return m;
}

TrackPlacement track_placement(const PlanarVehicle& m) {
  return {-m.cog_x_m, 0.5 * m.gauge_m - m.cog_y_m, -0.5 * m.gauge_m - m.cog_y_m};
}

HullEvaluation evaluate_hull(const PlanarVehicle& m, const HullState& s, driveline::SidePair belt,
                             contact::WheelForce* wheels_left, contact::WheelForce* wheels_right) {
  HullEvaluation e;
  const TrackPlacement tp = track_placement(m);
  const double g = m.gravity_mps2;
  // Gravity: normal component and the in-plane (downhill) component in body axes.
  const double g_normal = g * std::cos(m.slope_rad);
  const double g_plane = g * std::sin(m.slope_rad);
  const double rel = m.ascent_direction_rad - s.heading_rad;
  const double gx = -g_plane * std::cos(rel), gy = -g_plane * std::sin(rel);
  const double N = m.mass_kg * g_normal;
  const double r = s.yaw_rate_radps;

  contact::TrackKinematics kl{s.u_mps - r * tp.y_left_m, s.v_mps + r * tp.x_m, r, belt.left};
  contact::TrackKinematics kr{s.u_mps - r * tp.y_right_m, s.v_mps + r * tp.x_m, r, belt.right};

  const bool transfer = m.load_transfer == LoadTransfer::QuasiStatic;
  const bool lift = m.track.front_track_angle_rad > 0.0 || m.track.rear_track_angle_rad > 0.0;
  double tension_l = 0.0, tension_r = 0.0;
  // One pass: loads for assumed CoG accelerations (ax, ay) and track tensions -> forces -> the
  // accelerations those forces produce.
  auto pass = [&](double ax_in, double ay_in) {
    // In-plane inertia and gravity "forces" per unit mass acting at the CoG height.
    const double fx = transfer ? gx - ax_in : gx, fy = transfer ? gy - ay_in : gy;
    // Pitch: both tracks' load centres move to x_cog + h fx / g_normal (from each contact centre, which
    // the CoG is cog_x ahead of). Roll: moments about the centre-line split left (+gauge/2) and right.
    const double h = m.cog_height_m;
    e.load_centre_x_m = m.cog_x_m + h * fx / g_normal;
    const double dl = (N * m.cog_y_m + m.mass_kg * h * fy) / m.gauge_m;
    e.load_left_N = std::clamp(0.5 * N + dl, 0.0, N);
    e.load_right_N = N - e.load_left_N;
    e.track_unloaded = e.load_left_N <= 0.0 || e.load_right_N <= 0.0;
    e.left = contact::evaluate(m.track, kl, {e.load_left_N, e.load_centre_x_m, tension_l}, wheels_left);
    e.right = contact::evaluate(m.track, kr, {e.load_right_N, e.load_centre_x_m, tension_r}, wheels_right);
    // Rolling resistance opposes each track's longitudinal motion (regularised at the friction speed).
    const double vreg = m.track.regularisation_speed_mps;
    const double rr_l = -m.rolling_resistance * e.load_left_N * std::tanh(kl.vx_mps / vreg);
    const double rr_r = -m.rolling_resistance * e.load_right_N * std::tanh(kr.vx_mps / vreg);
    e.rolling_resistance_left_N = rr_l;
    e.rolling_resistance_right_N = rr_r;
    const double Fx = e.left.longitudinal_N + e.right.longitudinal_N + rr_l + rr_r;
    const double Fy = e.left.lateral_N + e.right.lateral_N;
    const double Mz = e.left.moment_Nm + e.right.moment_Nm + tp.x_m * Fy -
                      (tp.y_left_m * (e.left.longitudinal_N + rr_l) + tp.y_right_m * (e.right.longitudinal_N + rr_r));
    e.yaw_acceleration_radps2 = Mz / m.yaw_inertia_kgm2;
    ++e.load_iterations;
    return std::array<double, 2>{Fx / m.mass_kg + gx, Fy / m.mass_kg + gy};
  };
  // Start from the centripetal accelerations (exact in a steady turn).
  double ax = -s.v_mps * r, ay = s.u_mps * r;
  auto next = pass(ax, ay);
  if (transfer || lift) {
    // The loads are affine in (ax, ay) and the forces linear in the loads as long as no wheel lifts
    // off, so a chord-Newton iteration with a finite-difference Jacobian converges in one or two
    // steps (plain fixed-point iteration contracts only by ~0.5 per pass). Track tensions for the
    // wheel-lift term are updated by fixed point alongside.
    double j00 = -1.0, j01 = 0.0, j10 = 0.0, j11 = -1.0;  // d(F - z)/dz
    if (transfer) {
      const double hx = 1e-3 * (1.0 + std::abs(ax)), hy = 1e-3 * (1.0 + std::abs(ay));
      const auto fx1 = pass(ax + hx, ay), fy1 = pass(ax, ay + hy);
      j00 = (fx1[0] - next[0]) / hx - 1.0;
      j10 = (fx1[1] - next[1]) / hx;
      j01 = (fy1[0] - next[0]) / hy;
      j11 = (fy1[1] - next[1]) / hy - 1.0;
      next = pass(ax, ay);  // leave e (forces, wheels) at the current point again
    }
    const double det = j00 * j11 - j01 * j10;
    for (int it = 0; it < 40; ++it) {
      const double r0 = next[0] - ax, r1 = next[1] - ay;
      const double dt_l = e.left.longitudinal_N - tension_l, dt_r = e.right.longitudinal_N - tension_r;
      const double scale = 1e-10 * (1.0 + std::abs(ax) + std::abs(ay));
      if (std::abs(r0) + std::abs(r1) <= scale && (!lift || std::abs(dt_l) + std::abs(dt_r) <= 1e-9 * N)) break;
      if (transfer && std::abs(det) > 1e-12) {
        ax -= (j11 * r0 - j01 * r1) / det;
        ay -= (-j10 * r0 + j00 * r1) / det;
      } else {
        ax = next[0];
        ay = next[1];
      }
      if (lift) {
        tension_l = e.left.longitudinal_N;
        tension_r = e.right.longitudinal_N;
      }
      next = pass(ax, ay);
    }
  }
  ax = next[0];
  ay = next[1];
  e.ax_mps2 = ax;
  e.ay_mps2 = ay;
  e.du_dt = ax + s.v_mps * r;
  e.dv_dt = ay - s.u_mps * r;
  return e;
}

double hull_kinetic_energy(const PlanarVehicle& m, const HullState& s) {
  return 0.5 * m.mass_kg * (s.u_mps * s.u_mps + s.v_mps * s.v_mps) +
         0.5 * m.yaw_inertia_kgm2 * s.yaw_rate_radps * s.yaw_rate_radps;
}

std::array<double, 3> hull_momentum(const PlanarVehicle& m, const HullState& s) {
  const double c = std::cos(s.heading_rad), sn = std::sin(s.heading_rad);
  const double vx = s.u_mps * c - s.v_mps * sn, vy = s.u_mps * sn + s.v_mps * c;
  const double px = m.mass_kg * vx, py = m.mass_kg * vy;
  return {px, py, s.x_m * py - s.y_m * px + m.yaw_inertia_kgm2 * s.yaw_rate_radps};
}

}  // namespace trackdyn::dynamics
