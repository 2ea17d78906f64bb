#include "trackdyn/models/planar/planar_vehicle.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace trackdyn::dynamics {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

PlanarVehicle make_planar_vehicle(const Vehicle& vehicle, const Terrain& terrain, const Slope& slope,
                                  LoadTransfer load_transfer, contact::FrictionLaw law, double regularisation_speed_mps,
                                  std::optional<double> drive_wheel_radius_m, const ContactFactory& contact) {
  PlanarVehicle m;
  m.track = contact::make_track_module_params(vehicle, terrain, law, regularisation_speed_mps);
  if (drive_wheel_radius_m) m.track.drive_wheel_radius_m = *drive_wheel_radius_m;
  m.contact = contact ? contact(m.track) : std::make_shared<const contact::TrackModuleContact>(m.track);
  if (!m.contact) throw ConfigError({}, "contact", "the contact factory returned no model");
  m.track = m.contact->geometry();  // one description of the geometry: the contact model's
  if (!(vehicle.yaw_radius_of_gyration_m > 0.0))
    throw ConfigError({}, "vehicle.yaw_radius_of_gyration_m", "the transient model needs a yaw radius of gyration > 0 m");
  try {
    schema::validate(slope);  // the same ranges as in scenario files
  } catch (const ConfigError& e) {
    throw ConfigError(e.file(), "slope." + e.field(), e.problem());
  }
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
  if (load_transfer == LoadTransfer::Suspension) {
    if (!vehicle.suspension)
      throw ConfigError({}, "vehicle.suspension", "load_transfer: suspension needs the vehicle's suspension group");
    const auto& su = *vehicle.suspension;
    m.heave_k = su.heave_stiffness_N_per_m;
    m.heave_c = su.heave_damping_Ns_per_m;
    m.pitch_k = su.pitch_stiffness_Nm_per_rad;
    m.pitch_c = su.pitch_damping_Nms_per_rad;
    m.roll_inertia_kgm2 = vehicle.mass_kg * su.roll_radius_of_gyration_m * su.roll_radius_of_gyration_m;
    m.pitch_inertia_kgm2 = vehicle.mass_kg * su.pitch_radius_of_gyration_m * su.pitch_radius_of_gyration_m;
  }
  return m;
}

TrackPlacement track_placement(const PlanarVehicle& m) {
  return {-m.cog_x_m, 0.5 * m.gauge_m - m.cog_y_m, -0.5 * m.gauge_m - m.cog_y_m};
}

std::array<contact::TrackKinematics, 2> track_kinematics(const PlanarVehicle& m, const HullState& s,
                                                         driveline::SidePair belt) {
  const TrackPlacement tp = track_placement(m);
  const double r = s.yaw_rate_radps;
  std::array<contact::TrackKinematics, 2> k{
      contact::TrackKinematics{s.u_mps - r * tp.y_left_m, s.v_mps + r * tp.x_m, r, belt.left},
      contact::TrackKinematics{s.u_mps - r * tp.y_right_m, s.v_mps + r * tp.x_m, r, belt.right}};
  if (m.contact && m.contact->uses_terrain_memory()) {  // where the contact centres are on the ground
    const double c = std::cos(s.heading_rad), sn = std::sin(s.heading_rad);
    const double y[2] = {tp.y_left_m, tp.y_right_m};
    for (int i = 0; i < 2; ++i) {
      k[i].ground_x_m = s.x_m + c * tp.x_m - sn * y[i];
      k[i].ground_y_m = s.y_m + sn * tp.x_m + c * y[i];
      k[i].heading_rad = s.heading_rad;
    }
  }
  return k;
}

namespace {
// Both tracks' contacts at fixed kinematics and states, evaluated for loads that change between the
// hull's load-transfer passes: models that can split off their load-independent work (prepare) do it
// once here; the others are evaluated in full every time.
class TrackPair {
 public:
  TrackPair(const contact::ContactModel& c, const contact::TrackKinematics& kl, const contact::TrackKinematics& kr,
            const ContactStates& cs, contact::WheelForce* wl, contact::WheelForce* wr)
      : c_(c), kl_(kl), kr_(kr), cs_(cs), wl_(wl), wr_(wr) {
    prepared_ = c_.prepare(kl_, cs_.left, cs_.dleft, pl_) && c_.prepare(kr_, cs_.right, cs_.dright, pr_);
  }
  contact::TrackForces left(const contact::TrackLoad& load) const {
    return prepared_ ? c_.evaluate_prepared(kl_, load, pl_, wl_) : c_.evaluate(kl_, load, cs_.left, cs_.dleft, wl_);
  }
  contact::TrackForces right(const contact::TrackLoad& load) const {
    return prepared_ ? c_.evaluate_prepared(kr_, load, pr_, wr_) : c_.evaluate(kr_, load, cs_.right, cs_.dright, wr_);
  }

 private:
  const contact::ContactModel& c_;
  const contact::TrackKinematics &kl_, &kr_;
  const ContactStates& cs_;
  contact::WheelForce *wl_, *wr_;
  contact::LoadFreePart pl_, pr_;
  bool prepared_ = false;
};

// Rolling resistance per newton of track load, opposing each track's longitudinal motion and
// regularised at the friction speed (load-independent: once per evaluation, not per pass).
struct RollingFactors {
  double left, right;
  RollingFactors(const PlanarVehicle& m, const contact::TrackKinematics& kl, const contact::TrackKinematics& kr) {
    const double vreg = m.track.regularisation_speed_mps;
    left = -m.rolling_resistance * std::tanh(kl.vx_mps / vreg);
    right = -m.rolling_resistance * std::tanh(kr.vx_mps / vreg);
  }
};

// Net in-plane force (Fx, Fy) on the hull and its yaw acceleration, from the track modules' outputs.
std::array<double, 2> hull_forces(const PlanarVehicle& m, const TrackPlacement& tp, const RollingFactors& rf,
                                  HullEvaluation& e) {
  e.rolling_resistance_left_N = rf.left * e.load_left_N;
  e.rolling_resistance_right_N = rf.right * e.load_right_N;
  const double fl = e.left.longitudinal_N + e.left.motion_resistance_N + e.rolling_resistance_left_N;
  const double fr = e.right.longitudinal_N + e.right.motion_resistance_N + e.rolling_resistance_right_N;
  const double Fy = e.left.lateral_N + e.right.lateral_N;
  const double Mz = e.left.moment_Nm + e.right.moment_Nm + tp.x_m * Fy - (tp.y_left_m * fl + tp.y_right_m * fr);
  e.yaw_acceleration_radps2 = Mz / m.yaw_inertia_kgm2;
  return {fl + fr, Fy};
}

// Load transfer through the hull-track spring-dampers: the loads follow from the suspension states,
// so there is no algebraic loop. Per track s at lateral offset y_s from the CoG:
//   F_z,s = G_s,static - k_z (z + phi y_s) - c_z (z' + phi' y_s)        (ground reaction, >= 0)
//   P_s   = -x_cog G_s,static - k_p theta - c_p theta'                    (pitch moment on the hull)
// the ground reaction of track s sits at x_c,s = -P_s / F_z,s from its contact centre, and
//   m z'' = sum F_z,s - N,   I_xx phi'' = sum y_s F_z,s + h sum F_y,   I_yy theta'' = sum P_s - h sum F_x + x_cog sum F_z,s
HullEvaluation evaluate_suspended(const PlanarVehicle& m, const HullState& s, const TrackPlacement& tp,
                                  const contact::TrackKinematics& kl, const contact::TrackKinematics& kr, double gx,
                                  double gy, double N, const ContactStates& cs, contact::WheelForce* wheels_left,
                                  contact::WheelForce* wheels_right) {
  HullEvaluation e;
  const double gl_static = 0.5 * N + N * m.cog_y_m / m.gauge_m, gr_static = N - gl_static;
  const double y[2] = {tp.y_left_m, tp.y_right_m};
  const double g_static[2] = {gl_static, gr_static};
  double fz[2], xc[2];
  const double x_lo = m.track.wheel_x_m.front(), x_hi = m.track.wheel_x_m.back();
  double pitch_moment = 0.0;
  for (int k = 0; k < 2; ++k) {
    fz[k] = std::max(0.0, g_static[k] - m.heave_k * (s.heave_m + s.roll_rad * y[k]) -
                              m.heave_c * (s.heave_rate_mps + s.roll_rate_radps * y[k]));
    const double p = -m.cog_x_m * g_static[k] - m.pitch_k * s.pitch_rad - m.pitch_c * s.pitch_rate_radps;
    const double xc_free = fz[k] > 0.0 ? -p / fz[k] : 0.0;
    if (!(xc_free >= x_lo && xc_free <= x_hi)) e.load_centre_outside = true;
    xc[k] = fz[k] > 0.0 ? std::clamp(xc_free, x_lo, x_hi) : 0.0;
    pitch_moment += -xc[k] * fz[k];  // what the track can actually transmit
  }
  e.load_left_N = fz[0];
  e.load_right_N = fz[1];
  e.load_centre_x_m = xc[0];
  e.load_centre_right_x_m = xc[1];
  e.track_unloaded = fz[0] <= 0.0 || fz[1] <= 0.0;
  const bool lift = m.track.front_track_angle_rad > 0.0 || m.track.rear_track_angle_rad > 0.0;
  double tl = 0.0, tr = 0.0;
  const TrackPair tracks(*m.contact, kl, kr, cs, wheels_left, wheels_right);
  const RollingFactors rf(m, kl, kr);
  e.load_transfer_converged = false;
  for (int it = 0; it < 40; ++it) {
    e.left = tracks.left({fz[0], xc[0], tl});
    e.right = tracks.right({fz[1], xc[1], tr});
    ++e.load_iterations;
    if (!lift || std::abs(e.left.longitudinal_N - tl) + std::abs(e.right.longitudinal_N - tr) <= 1e-9 * N) {
      e.load_transfer_converged = true;
      break;
    }
    tl = e.left.longitudinal_N;
    tr = e.right.longitudinal_N;
  }
  const auto [Fx, Fy] = hull_forces(m, tp, rf, e);
  e.ax_mps2 = Fx / m.mass_kg + gx;
  e.ay_mps2 = Fy / m.mass_kg + gy;
  e.du_dt = e.ax_mps2 + s.v_mps * s.yaw_rate_radps;
  e.dv_dt = e.ay_mps2 - s.u_mps * s.yaw_rate_radps;
  const double h = m.cog_height_m;
  e.heave_acceleration_mps2 = (fz[0] + fz[1] - N) / m.mass_kg;
  e.roll_acceleration_radps2 = (y[0] * fz[0] + y[1] * fz[1] + h * Fy) / m.roll_inertia_kgm2;
  e.pitch_acceleration_radps2 = (pitch_moment - h * Fx + m.cog_x_m * (fz[0] + fz[1])) / m.pitch_inertia_kgm2;
  return e;
}
}  // namespace

HullEvaluation evaluate_hull(const PlanarVehicle& m, const HullState& s, driveline::SidePair belt,
                             contact::WheelForce* wheels_left, contact::WheelForce* wheels_right) {
  if (m.contact && m.contact->state_size() > 0)
    throw ConfigError({}, "contact", fmt::format("contact model '{}' has states: pass them to evaluate_hull",
                                                 m.contact->name()));
  return evaluate_hull(m, s, belt, ContactStates{}, wheels_left, wheels_right);
}

namespace {
// No suspension states: loads from the static distribution, plus the quasi-static load transfer if
// asked for (one return of one named result: no copy of it).
HullEvaluation evaluate_rigid(const PlanarVehicle& m, const HullState& s, const TrackPlacement& tp,
                              const contact::TrackKinematics& kl, const contact::TrackKinematics& kr, double gx,
                              double gy, double g_normal, double N, const ContactStates& cs,
                              contact::WheelForce* wheels_left, contact::WheelForce* wheels_right) {
  HullEvaluation e;
  const double r = s.yaw_rate_radps;
  const bool transfer = m.load_transfer == LoadTransfer::QuasiStatic;
  const bool lift = m.track.front_track_angle_rad > 0.0 || m.track.rear_track_angle_rad > 0.0;
  double tension_l = 0.0, tension_r = 0.0;
  // The passes below change only the loads: the contacts' load-independent work is done once.
  const TrackPair tracks(*m.contact, kl, kr, cs, wheels_left, wheels_right);
  const RollingFactors rf(m, kl, kr);
  bool passes_unloaded = false, passes_loaded = false;  // whether some pass had a track unloaded, some not
  // One pass: loads for assumed CoG accelerations (ax, ay) and track tensions -> forces -> the
  // accelerations those forces produce.
  auto pass = [&](double ax_in, double ay_in) {
    // In-plane inertia and gravity "forces" per unit mass acting at the CoG height.
    const double fx = transfer ? gx - ax_in : gx, fy = transfer ? gy - ay_in : gy;
    // Pitch: both tracks' load centres move to x_cog + h fx / g_normal (from each contact centre, which
    // the CoG is cog_x ahead of). Roll: moments about the centre-line split left (+gauge/2) and right.
    const double h = m.cog_height_m;
    e.load_centre_x_m = m.cog_x_m + h * fx / g_normal;
    e.load_centre_outside = !(e.load_centre_x_m >= m.track.wheel_x_m.front() && e.load_centre_x_m <= m.track.wheel_x_m.back());
    const double dl = (N * m.cog_y_m + m.mass_kg * h * fy) / m.gauge_m;
    e.load_left_N = std::clamp(0.5 * N + dl, 0.0, N);
    e.load_right_N = N - e.load_left_N;
    e.track_unloaded = e.load_left_N <= 0.0 || e.load_right_N <= 0.0;
    (e.track_unloaded ? passes_unloaded : passes_loaded) = true;
    e.left = tracks.left({e.load_left_N, e.load_centre_x_m, tension_l});
    e.right = tracks.right({e.load_right_N, e.load_centre_x_m, tension_r});
    const auto [Fx, Fy] = hull_forces(m, tp, rf, e);
    ++e.load_iterations;
    return std::array<double, 2>{Fx / m.mass_kg + gx, Fy / m.mass_kg + gy};
  };
  // Start from the centripetal accelerations (exact in a steady turn).
  double ax = -s.v_mps * r, ay = s.u_mps * r;
  auto next = pass(ax, ay);
  e.load_transfer_converged = !(transfer || lift);  // one pass is exact without load transfer or wheel lift
  if (transfer || lift) {
    // The loads are affine in (ax, ay) and each track's forces smooth in its load and load centre, so
    // Newton's method converges in about two passes (plain fixed-point iteration contracts only by
    // ~0.5 per pass). Its Jacobian d(A - a)/da comes from the contacts' load sensitivities where they
    // give them (dA_x/da_x = sum dF_L/dx_c dx_c/da_x / m, dA_x/da_y = sum (dF_L/dG + rolling) dG/da_y / m,
    // likewise for A_y with F_T; dx_c/da_x = -h/g_n, dG_left/da_y = -m h/gauge unless clamped), else
    // from finite differences once (chord method). Track tensions for the wheel-lift term are
    // updated by fixed point alongside.
    double j00 = -1.0, j01 = 0.0, j10 = 0.0, j11 = -1.0;  // d(A - a)/da
    // With the sensitivities the residual is exactly quadratic near the current point (G_s is affine
    // in a_y, x_c in a_x, F_s bilinear in (G_s, x_c)):  r(a + d) = r + J d + q d_x d_y  with
    // q = sum d2F_s/(dG dx_c) dG_s/da_y dx_c/da_x / m. The step solves that model, so one more pass
    // normally ends the iteration.
    double q0 = 0.0, q1 = 0.0;
    auto exact_jacobian = [&] {
      if (!e.left.has_load_sensitivities || !e.right.has_load_sensitivities) return false;
      const double h = m.cog_height_m, inv_m = 1.0 / m.mass_kg;
      const double dxc_dax = -h / g_normal;
      const double dgl_day = e.load_left_N > 0.0 && e.load_left_N < N ? -m.mass_kg * h / m.gauge_m : 0.0;
      j00 = (e.left.dFL_dxc_N_per_m + e.right.dFL_dxc_N_per_m) * dxc_dax * inv_m - 1.0;
      j01 = ((e.left.dFL_dG + rf.left) - (e.right.dFL_dG + rf.right)) * dgl_day * inv_m;
      j10 = (e.left.dFT_dxc_N_per_m + e.right.dFT_dxc_N_per_m) * dxc_dax * inv_m;
      j11 = (e.left.dFT_dG - e.right.dFT_dG) * dgl_day * inv_m - 1.0;
      q0 = (e.left.d2FL_dG_dxc_per_m - e.right.d2FL_dG_dxc_per_m) * dgl_day * dxc_dax * inv_m;
      q1 = (e.left.d2FT_dG_dxc_per_m - e.right.d2FT_dG_dxc_per_m) * dgl_day * dxc_dax * inv_m;
      return true;
    };
    bool exact = transfer && exact_jacobian();
    if (transfer && !exact) {
      const HullEvaluation at_start = e;
      const double hx = 1e-3 * (1.0 + std::abs(ax)), hy = 1e-3 * (1.0 + std::abs(ay));
      const auto fx1 = pass(ax + hx, ay), fy1 = pass(ax, ay + hy);
      j00 = (fx1[0] - next[0]) / hx - 1.0;
      j10 = (fx1[1] - next[1]) / hx;
      j01 = (fy1[0] - next[0]) / hy;
      j11 = (fy1[1] - next[1]) / hy - 1.0;
      // Leave e (forces, and the per-wheel forces if asked for) at the current point again.
      if (wheels_left || wheels_right) {
        next = pass(ax, ay);
      } else {
        const int passes = e.load_iterations;
        e = at_start;
        e.load_iterations = passes;
      }
    }
    for (int it = 0; it < 40; ++it) {
      const double r0 = next[0] - ax, r1 = next[1] - ay;
      const double dt_l = e.left.longitudinal_N - tension_l, dt_r = e.right.longitudinal_N - tension_r;
      const double scale = 1e-10 * (1.0 + std::abs(ax) + std::abs(ay));
      if (std::abs(r0) + std::abs(r1) <= scale && (!lift || std::abs(dt_l) + std::abs(dt_r) <= 1e-9 * N)) {
        e.load_transfer_converged = true;
        break;
      }
      const double det = j00 * j11 - j01 * j10;
      if (transfer && std::abs(det) > 1e-12) {
        double dx = -(j11 * r0 - j01 * r1) / det, dy = -(-j10 * r0 + j00 * r1) / det;
        if (exact) {
          // Newton on the quadratic model (no contact passes): a few steps from the linear one. A model
          // step that runs away (far outside the linear step's size) is not taken.
          const double lin_x = dx, lin_y = dy, bound = 4.0 * (std::abs(dx) + std::abs(dy)) + 1e-6;
          for (int k = 0; k < 8; ++k) {
            const double f0 = r0 + j00 * dx + j01 * dy + q0 * dx * dy;
            const double f1 = r1 + j10 * dx + j11 * dy + q1 * dx * dy;
            const double m00 = j00 + q0 * dy, m01 = j01 + q0 * dx, m10 = j10 + q1 * dy, m11 = j11 + q1 * dx;
            const double dm = m00 * m11 - m01 * m10;
            if (!(std::abs(dm) > 1e-12)) break;
            const double sx = (m11 * f0 - m01 * f1) / dm, sy = (-m10 * f0 + m00 * f1) / dm;
            dx -= sx;
            dy -= sy;
            if (std::abs(sx) + std::abs(sy) <= 1e-3 * scale) break;
          }
          if (!(std::abs(dx - lin_x) + std::abs(dy - lin_y) <= bound)) {
            dx = lin_x;
            dy = lin_y;
          }
        }
        ax += dx;
        ay += dy;
      } else {
        ax = next[0];
        ay = next[1];
      }
      if (lift) {
        tension_l = e.left.longitudinal_N;
        tension_r = e.right.longitudinal_N;
      }
      next = pass(ax, ay);
      if (exact) exact = exact_jacobian();  // Newton while the contacts give sensitivities, then chord
    }
  }
  ax = next[0];
  ay = next[1];
  // Newton alternating between a track lifted and loaded has its solution at the lift-off itself
  // (the loads' kink), where it cannot settle on either side.
  e.at_lift_off = !e.load_transfer_converged && passes_unloaded && passes_loaded;
  // The left track's load the final accelerations call for, before clamping to [0, N].
  e.load_left_unclamped_N =
      0.5 * N + (N * m.cog_y_m + m.mass_kg * m.cog_height_m * (transfer ? gy - ay : gy)) / m.gauge_m;
  e.load_centre_final_x_m = m.cog_x_m + m.cog_height_m * (transfer ? gx - ax : gx) / g_normal;
  e.load_centre_right_x_m = e.load_centre_x_m;
  e.ax_mps2 = ax;
  e.ay_mps2 = ay;
  e.du_dt = ax + s.v_mps * r;
  e.dv_dt = ay - s.u_mps * r;
  return e;
}
}  // namespace

HullEvaluation evaluate_hull(const PlanarVehicle& m, const HullState& s, driveline::SidePair belt,
                             const ContactStates& cs, contact::WheelForce* wheels_left,
                             contact::WheelForce* wheels_right) {
  if (!m.contact) throw ConfigError({}, "contact", "planar vehicle without a contact model (use make_planar_vehicle)");
  const TrackPlacement tp = track_placement(m);
  const double g = m.gravity_mps2;
  // Gravity: normal component and the in-plane (downhill) component in body axes.
  const bool level = m.slope_rad == 0.0;
  const double g_normal = level ? g : g * std::cos(m.slope_rad);
  double gx = 0.0, gy = 0.0;
  if (!level) {
    const double g_plane = g * std::sin(m.slope_rad);
    const double rel = m.ascent_direction_rad - s.heading_rad;
    gx = -g_plane * std::cos(rel);
    gy = -g_plane * std::sin(rel);
  }
  const double N = m.mass_kg * g_normal;

  auto kinematics = track_kinematics(m, s, belt);
  kinematics[0].ruts = kinematics[1].ruts = cs.ruts;
  const contact::TrackKinematics &kl = kinematics[0], &kr = kinematics[1];

  if (m.load_transfer == LoadTransfer::Suspension) return evaluate_suspended(m, s, tp, kl, kr, gx, gy, N, cs, wheels_left, wheels_right);
  return evaluate_rigid(m, s, tp, kl, kr, gx, gy, g_normal, N, cs, wheels_left, wheels_right);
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
