// Shear-displacement contact model on track-shoe cells. Equations: docs/shear_cells.md.
#include "trackdyn/contact/shear_cells.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "trackdyn/core/error.hpp"

namespace trackdyn::contact {

namespace {

constexpr double kMinBeltSpeed = 1e-12;      // m/s, classic formulation: floor of |V_t| in t = d / |V_t|
constexpr double kMaxUtilisation = 1.0 - 1e-15;  // for j = -K ln(1 - |s|) in diagnostics
constexpr std::size_t kMaxCells = 200000;

// Janosi-Hanamoto utilisation 1 - exp(-r/K), r >= 0.
inline double janosi(double r, double K) { return -std::expm1(-r / K); }

}  // namespace

const char* to_string(ShearFormulation f) {
  switch (f) {
    case ShearFormulation::Transport: return "transport";
    case ShearFormulation::Classic: return "classic";
  }
  return "unknown";
}

ShearCellsContact::ShearCellsContact(TrackModuleParams geometry, ShearCellsLayout layout, ShearCellsParams params)
    : geom_(std::move(geometry)), layout_(layout), params_(params) {
  validate(geom_);
  const double K = params_.shear_modulus_m;
  if (!(K > 0.0) || !std::isfinite(K))
    throw ConfigError({}, "shear_modulus_m", fmt::format("expected a shear deformation modulus K > 0 m, got {:g}", K));
  if (!(params_.damping_ratio >= 0.0) || !(params_.damping_ratio <= 10.0))
    throw ConfigError({}, "damping_ratio", fmt::format("expected a damping ratio in [0, 10], got {:g}", params_.damping_ratio));
  if (params_.cells_along < 1 || params_.cells_along > 64)
    throw ConfigError({}, "cells_along", fmt::format("expected 1 to 64 cells per shoe along, got {}", params_.cells_along));
  if (params_.cells_across < 1 || params_.cells_across > 64)
    throw ConfigError({}, "cells_across",
                      fmt::format("expected 1 to 64 cells per shoe across, got {}", params_.cells_across));
  if (params_.formulation != ShearFormulation::Transport && params_.formulation != ShearFormulation::Classic)
    throw ConfigError({}, "formulation", "expected transport or classic");
  if (params_.pressure_spread != PressureSpread::Tributary && params_.pressure_spread != PressureSpread::UnderWheel)
    throw ConfigError({}, "pressure_spread", "expected tributary or under_wheel");
  const double L = geom_.contact_length_m;
  const std::vector<double>& xw = geom_.wheel_x_m;
  const double pitch = layout_.shoe_pitch_m;
  if (!(pitch > 0.0) || !std::isfinite(pitch))
    throw ConfigError({}, "shoe_pitch_m", fmt::format("expected a shoe pitch > 0 m, got {:g}", pitch));
  double spacing = L;
  for (std::size_t i = 1; i < xw.size(); ++i) spacing = std::min(spacing, xw[i] - xw[i - 1]);
  if (pitch > spacing + 1e-9)
    throw ConfigError({}, "shoe_pitch_m",
                      fmt::format("expected a shoe pitch no larger than the smallest road-wheel spacing {:g} m, got {:g}",
                                  spacing, pitch));
  if (!(layout_.shoe_width_m > 0.0) || !std::isfinite(layout_.shoe_width_m))
    throw ConfigError({}, "shoe_width_m",
                      fmt::format("required by contact model shear_cells (its contact-patch width): expected a shoe width "
                                  "> 0 m, got {:g}{}",
                                  layout_.shoe_width_m, layout_.shoe_width_m == 0.0 ? " (not given)" : ""));
  if (!(layout_.pretension_N >= 0.0) || !std::isfinite(layout_.pretension_N))
    throw ConfigError({}, "pretension_N", fmt::format("expected a pretension >= 0 N, got {:g}", layout_.pretension_N));
  if (layout_.sprocket != SprocketPosition::Front && layout_.sprocket != SprocketPosition::Rear)
    throw ConfigError({}, "sprocket", "expected front or rear");

  // Grid: whole shoes over the contact length (the shoe length is fitted to it).
  // The count is checked as a double first: a pitch of 1e-300 m gives 1e300 shoes (no integer holds it).
  const double shoes = std::max(1.0, std::round(L / pitch));
  if (!(shoes <= static_cast<double>(kMaxCells)))
    throw ConfigError({}, "shoe_pitch_m",
                      fmt::format("a contact length of {:g} m in shoes of {:g} m gives {:.3g} shoes per track, more than "
                                  "the {} cells a track may have",
                                  L, pitch, shoes, kMaxCells));
  shoes_ = static_cast<std::size_t>(shoes);
  nx_ = shoes_ * static_cast<std::size_t>(params_.cells_along);
  ny_ = static_cast<std::size_t>(params_.cells_across);
  if (nx_ * ny_ > kMaxCells)
    throw ConfigError({}, "cells_along", fmt::format("expected at most {} cells per track, got {}", kMaxCells, nx_ * ny_));
  dx_ = L / static_cast<double>(nx_);
  dy_ = layout_.shoe_width_m / static_cast<double>(ny_);
  area_ = dx_ * dy_;
  xc_.resize(nx_);
  yc_.resize(ny_);
  for (std::size_t i = 0; i < nx_; ++i) xc_[i] = -0.5 * L + (static_cast<double>(i) + 0.5) * dx_;
  for (std::size_t i = 0; i < ny_; ++i) yc_[i] = -0.5 * layout_.shoe_width_m + (static_cast<double>(i) + 0.5) * dy_;

  // Which wheel's load each column carries.
  const std::size_t n = xw.size();
  column_wheel_.assign(nx_, -1);
  auto nearest = [&](double x) {
    std::size_t best = 0;
    for (std::size_t w = 1; w < n; ++w)
      if (std::abs(xw[w] - x) < std::abs(xw[best] - x)) best = w;
    return best;
  };
  for (std::size_t i = 0; i < nx_; ++i) {
    const std::size_t w = nearest(xc_[i]);
    if (params_.pressure_spread == PressureSpread::Tributary || std::abs(xc_[i] - xw[w]) <= 0.5 * pitch + 1e-12)
      column_wheel_[i] = static_cast<int>(w);
  }
  std::vector<int> columns(n, 0);
  for (int w : column_wheel_)
    if (w >= 0) ++columns[static_cast<std::size_t>(w)];
  for (std::size_t w = 0; w < n; ++w)
    if (columns[w] == 0) {  // every wheel carries at least the column under it
      std::size_t best = 0;
      for (std::size_t i = 1; i < nx_; ++i)
        if (std::abs(xc_[i] - xw[w]) < std::abs(xc_[best] - xw[w])) best = i;
      const int old = column_wheel_[best];
      if (old >= 0 && columns[static_cast<std::size_t>(old)] == 1)
        throw ConfigError({}, "shoe_pitch_m",
                          fmt::format("road wheels {} and {} fall on the same cell: refine the grid (cells_along) or "
                                      "check the wheel layout",
                                      old, w));
      if (old >= 0) --columns[static_cast<std::size_t>(old)];
      column_wheel_[best] = static_cast<int>(w);
      columns[w] = 1;
    }
  inv_wheel_area_.resize(n);
  for (std::size_t w = 0; w < n; ++w) inv_wheel_area_[w] = 1.0 / (columns[w] * dx_ * layout_.shoe_width_m);

  // T_d = 2 zeta / omega_0 with omega_0 = sqrt(mu g / K), the hull's frequency on the initial shear
  // stiffness mu W / K (independent of the mass); mu: the larger coefficient, g the standard value.
  const double mu = std::max(geom_.mu_longitudinal, geom_.mu_lateral);
  damping_time_s_ = mu > 0.0 ? 2.0 * params_.damping_ratio * std::sqrt(K / (mu * kStandardGravity)) : 0.0;

  sin_front_ = std::sin(geom_.front_track_angle_rad);
  sin_rear_ = std::sin(geom_.rear_track_angle_rad);
  wheel_mean_x_ = 0.0;
  for (double xw_i : xw) wheel_mean_x_ += xw_i;
  wheel_mean_x_ /= static_cast<double>(n);
  wheel_sxx_ = 0.0;
  for (double xw_i : xw) wheel_sxx_ += (xw_i - wheel_mean_x_) * (xw_i - wheel_mean_x_);
  // Runs of columns carrying the same wheel (-1: none), rear to front: the sweep's inner loops.
  for (std::size_t i = 0; i < nx_;) {
    std::size_t e = i + 1;
    while (e < nx_ && column_wheel_[e] == column_wheel_[i]) ++e;
    runs_.push_back({i, e, column_wheel_[i]});
    i = e;
  }
  base_ = geom_;
  base_.front_track_angle_rad = 0.0;
  base_.rear_track_angle_rad = 0.0;

  if (params_.formulation == ShearFormulation::Transport) {
    states_.reserve(2 * nx_ * ny_);
    for (std::size_t iy = 0; iy < ny_; ++iy)
      for (std::size_t ix = 0; ix < nx_; ++ix) {
        states_.push_back({fmt::format("cell_{}_{}_sx", ix, iy), "-",
                           fmt::format("shear utilisation along x of cell ({}, {}) at x = {:.4f} m, y = {:.4f} m", ix, iy,
                                       xc_[ix], yc_[iy])});
        states_.push_back({fmt::format("cell_{}_{}_sy", ix, iy), "-",
                           fmt::format("shear utilisation along y of cell ({}, {})", ix, iy)});
      }
  }
}

void ShearCellsContact::initial_state(std::span<double> x) const { std::fill(x.begin(), x.end(), 0.0); }

std::array<double, 2> ShearCellsContact::span_tensions(double F) const {
  // Track loop equilibrium of the ground run: T_rear = T_front + F. The slack span keeps the
  // pretension (both sprocket layouts, see docs): driving (F > 0) tightens the rear span, braking the front.
  const double T0 = layout_.pretension_N;
  if (!std::isfinite(F)) return {T0, T0};
  return {T0 + std::max(-F, 0.0), T0 + std::max(F, 0.0)};
}

LoadStatus ShearCellsContact::wheel_loads(const TrackLoad& load, std::span<double> N) const {
  const std::size_t n = geom_.wheel_x_m.size();
  if (N.size() != n) throw ConfigError({}, "loads_N", fmt::format("expected {} entries, got {}", n, N.size()));
  LoadStatus status = distribute_normal_load(base_, {load.normal_load_N, load.load_centre_x_m, 0.0}, N.data());
  const double G = load.normal_load_N;
  if (!(G > 0.0) || status == LoadStatus::Clamped) return status;
  const auto [Tf, Tr] = span_tensions(load.tension_force_N);
  const double df = Tf * sin_front_, dr = Tr * sin_rear_;
  if (df == 0.0 && dr == 0.0) return status;
  // End wheels lose the vertical span-tension components; an affine correction over all wheels keeps
  // the total and the centre (rigid hull on equal wheel springs).
  const double* x = geom_.wheel_x_m.data();
  const double mean = wheel_mean_x_, S = wheel_sxx_;
  const double a = (df + dr) / static_cast<double>(n);
  const double b = (df * (x[n - 1] - mean) + dr * (x[0] - mean)) / S;
  N[0] -= dr;
  N[n - 1] -= df;
  bool negative = false;
  for (std::size_t i = 0; i < n; ++i) {
    N[i] += a + b * (x[i] - mean);
    if (N[i] < 0.0) negative = true;
  }
  if (negative) {  // an end wheel lifts off: clamp and keep the total (the centre moves slightly)
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) sum += (N[i] = std::max(N[i], 0.0));
    const double scale = sum > 0.0 ? G / sum : 0.0;
    for (std::size_t i = 0; i < n; ++i) N[i] *= scale;
    status = LoadStatus::Reshaped;
  }
  return status;
}

// The exponentially fitted upwind flux of the transport (docs/shear_cells.md, sec. 5.3). A cell of
// length dx with sliding rate r = |v_s| / K and transport rate a = |V_t| / dx has, in a steady state,
// the profile s = s_hat + (s_in - s_hat) e^(-theta xi/dx) (xi from its inflow face, theta = r / a,
// s_hat = v_s / |v_s|); its outflow face value in terms of its cell average s is
//     o = phi s + (1 - phi) s_hat,   phi(theta) = theta / (e^theta - 1),
// and the flux a o = (a phi) s + psi v_s / K with psi(theta) = (1 - phi) / theta (no division by V_t or
// |v_s|). `fitted` returns a phi and psi: bounded (0 <= a phi <= a, 0 <= psi <= 1/2), Lipschitz in
// (r, a), smooth away from r = a = 0; a = 0 (belt at rest) gives no transport; a series near theta = 0.
namespace {
// With inv_a = 1 / a (0 when a is 0 or subnormal). theta < 1/4: series of psi to theta^9 (next term 5.3e-10
// theta^11, below 1e-16); else e = exp(-theta): phi = theta e / (1 - e), psi = (1 - e - theta e) /
// (theta (1 - e)), one exponential and one division.
inline void fitted(double r, double a, double inv_a, double& a_phi, double& psi) {
  if (!(r < 700.0 * a)) {  // theta >= 700 (or a = 0): phi = theta e^-theta ~ 0, psi = 1 / theta
    a_phi = 0.0;
    psi = r > 0.0 ? a / r : 0.0;
    return;
  }
  const double t = r * inv_a;
  if (t < 0.25) {  // psi = 1/2 - t/12 + t^3/720 - t^5/30240 + t^7/1209600 - t^9/47900160
    const double t2 = t * t;
    psi = 0.5 - t * (1.0 / 12.0 -
                     t2 * (1.0 / 720.0 - t2 * (1.0 / 30240.0 - t2 * (1.0 / 1209600.0 - t2 * (1.0 / 47900160.0)))));
    a_phi = a - r * psi;  // a phi = a (1 - theta psi)
  } else {
    const double e = std::exp(-t), d = 1.0 - e;
    const double q = 1.0 / (t * d);
    psi = (d - t * e) * q;
    a_phi = r * t * e * q;
  }
}
}  // namespace

// One pass over the cells: state derivatives and, per road wheel, the sums of the stress utilisation
// u over its cells (sx = sum u_x, sy = sum u_y, sm = sum (mu_T x u_y - mu_L y u_x)). The forces are
// linear in the wheel loads: F_x = -mu_L sum_w p_w A sx_w with p_w = N_w / A_w. Rows (fixed y) are
// contiguous in the state vector; inside a row the columns of one wheel are a contiguous run, swept in
// the direction the track material moves (from the entering edge), each cell passing its outflow flux on.
template <bool Classic>
void ShearCellsContact::sweep(const TrackKinematics& k, std::span<const double> s, std::span<double> ds, double* sx,
                              double* sy, double* sm) const {
  const double K = params_.shear_modulus_m, invK = 1.0 / K;
  const double mu_l = geom_.mu_longitudinal, mu_t = geom_.mu_lateral;
  const double vt = k.belt_speed_mps, w = k.yaw_rate_radps, vy = k.vy_mps;
  const double half = 0.5 * geom_.contact_length_m;
  const double a = std::abs(vt) / dx_;  // transport rate |c| / dx
  const double inv_a = a > 1e-300 ? 1.0 / a : 0.0;  // (0 for a subnormal a: no overflow to inf)
  const double Td = damping_time_s_;
  const bool forward = vt >= 0.0;       // material enters at the front (x = +L/2)
  const double inv_vt = 1.0 / std::max(std::abs(vt), kMinBeltSpeed);
  const double* xc = xc_.data();
  const std::size_t nw = geom_.wheel_x_m.size(), nr = runs_.size();
  std::fill(sx, sx + nw, 0.0);
  std::fill(sy, sy + nw, 0.0);
  std::fill(sm, sm + nw, 0.0);
  for (std::size_t iy = 0; iy < ny_; ++iy) {
    const double y = yc_[iy];
    const double vsx = k.vx_mps - w * y - vt;
    const double vsx2 = vsx * vsx;
    const double* srow = Classic ? nullptr : s.data() + 2 * iy * nx_;
    double* drow = Classic ? nullptr : ds.data() + 2 * iy * nx_;
    double fx_in = 0.0, fy_in = 0.0;  // flux into the next cell downstream (0 at the entering edge)
    for (std::size_t q = 0; q < nr; ++q) {
      const Run& run = runs_[forward ? nr - 1 - q : q];  // from the entering edge
      double rx = 0.0, ry = 0.0, rxy = 0.0;  // sums of u_x, u_y, x u_y over the run
      // Blocks of cells in the direction of the material: first the sliding velocities and flux
      // coefficients of the block (independent per cell, so the exponentials overlap), then the states.
      constexpr std::size_t kBlock = 32;
      const std::size_t len = run.end - run.begin;
      for (std::size_t b0 = 0; b0 < len; b0 += kBlock) {
        const std::size_t m = std::min(kBlock, len - b0);
        std::array<double, kBlock> VY, V, AP, PS;  // NOLINT: written for j < m before any read
        std::array<std::size_t, kBlock> IX;        // NOLINT
        for (std::size_t j = 0; j < m; ++j) {
          const std::size_t ix = forward ? run.end - 1 - (b0 + j) : run.begin + b0 + j;
          IX[j] = ix;
          const double vsy = vy + w * xc[ix];
          VY[j] = vsy;
          V[j] = std::sqrt(vsx2 + vsy * vsy);
          if constexpr (!Classic) fitted(V[j] * invK, a, inv_a, AP[j], PS[j]);
        }
        for (std::size_t j = 0; j < m; ++j) {
          const std::size_t ix = IX[j];
          const double x = xc[ix], vsy = VY[j], v = V[j];
          double ux, uy;  // stress utilisation of the cell
          if constexpr (Classic) {
            const double d = forward ? half - x : x + half;  // distance from the entering edge
            const double g = v > 0.0 ? janosi(v * d * inv_vt, K) / v : 0.0;  // |j| = v t, direction of j = of v
            ux = g * vsx;
            uy = g * vsy;
          } else {
            const double sxc = srow[2 * ix], syc = srow[2 * ix + 1];
            const double a_phi = AP[j], psi = PS[j];
            // The cell's outflow flux a o = a phi s + psi v_s / K, passed on downstream.
            const double fx_out = a_phi * sxc + psi * vsx * invK, fy_out = a_phi * syc + psi * vsy * invK;
            const double dsx = (vsx - v * sxc) * invK + fx_in - fx_out;
            const double dsy = (vsy - v * syc) * invK + fy_in - fy_out;
            fx_in = fx_out;
            fy_in = fy_out;
            drow[2 * ix] = dsx;
            drow[2 * ix + 1] = dsy;
            // Transient damping, saturated so that the friction limit is never exceeded.
            const double tx = sxc + Td * dsx, ty = syc + Td * dsy;
            const double u2 = tx * tx + ty * ty;
            const double f = 1.0 / std::sqrt(std::max(1.0, u2));  // 1 inside the unit disc
            ux = tx * f;
            uy = ty * f;
          }
          rx += ux;
          ry += uy;
          rxy += x * uy;
        }
      }
      if (run.wheel >= 0) {
        const auto qw = static_cast<std::size_t>(run.wheel);
        sx[qw] += rx;
        sy[qw] += ry;
        sm[qw] += mu_t * rxy - mu_l * y * rx;  // moment about C per unit (-p A): x F_y - y F_x
      }
    }
  }
}

bool ShearCellsContact::prepare(const TrackKinematics& k, std::span<const double> x, std::span<double> dxdt,
                                LoadFreePart& part) const {
  const std::size_t n = geom_.wheel_x_m.size();
  const bool classic = params_.formulation == ShearFormulation::Classic;
  if (!classic && (x.size() != 2 * cell_count() || dxdt.size() != 2 * cell_count()))
    throw ConfigError({}, "x", fmt::format("expected {} shear states, got {} (derivatives {})", 2 * cell_count(),
                                           x.size(), dxdt.size()));
  double* sums = part.data.data();  // sx, sy, sm per wheel (n <= kMaxRoadWheels: validated)
  if (classic)
    sweep<true>(k, x, dxdt, sums, sums + n, sums + 2 * n);
  else
    sweep<false>(k, x, dxdt, sums, sums + n, sums + 2 * n);
  return true;
}

TrackForces ShearCellsContact::evaluate_prepared(const TrackKinematics& k, const TrackLoad& load,
                                                 const LoadFreePart& part, WheelForce* wheels) const {
  const std::size_t n = geom_.wheel_x_m.size();
  const double *sx = part.data.data(), *sy = sx + n, *sm = sx + 2 * n;
  std::array<double, kMaxRoadWheels> Nb;  // NOLINT: written before any read (wheel loads)
  double* N = Nb.data();
  const double mu_l = geom_.mu_longitudinal, mu_t = geom_.mu_lateral;
  auto forces = [&](double& fx, double& fy, double& m) {
    fx = fy = m = 0.0;
    for (std::size_t q = 0; q < n; ++q) {
      const double pa = N[q] * inv_wheel_area_[q] * area_;  // p A of one cell
      fx -= mu_l * pa * sx[q];
      fy -= mu_t * pa * sy[q];
      m -= pa * sm[q];
    }
  };
  // The track tension that moves load off the end wheels is this track's own longitudinal force.
  double fx = 0.0, fy = 0.0, m = 0.0, tension = 0.0;
  const LoadStatus status = solve_wheel_loads(load, std::span<double>(N, n), tension, [&] {
    forces(fx, fy, m);
    return fx;
  });
  TrackForces f;
  f.longitudinal_N = fx;
  f.lateral_N = fy;
  f.moment_Nm = m;
  f.drive_torque_Nm = fx * geom_.drive_wheel_radius_m;
  f.load_status = status;
  set_spin_pole(k, f);
  // Load moved off the end wheels by the span tensions (before any lift-off clamp).
  const auto [Tf, Tr] = span_tensions(tension);
  f.wheel_lift_N = load.normal_load_N > 0.0
                       ? Tf * sin_front_ + Tr * sin_rear_
                       : 0.0;
  if (wheels)
    for (std::size_t q = 0; q < n; ++q) {
      const double xq = geom_.wheel_x_m[q], pa = N[q] * inv_wheel_area_[q] * area_;
      wheels[q] = WheelForce{xq, N[q], -mu_l * pa * sx[q], -mu_t * pa * sy[q], k.vx_mps - k.belt_speed_mps, k.vy_mps + k.yaw_rate_radps * xq};
    }
  return f;
}

void ShearCellsContact::cells(const TrackKinematics& k, const TrackLoad& load, std::span<const double> x,
                              std::span<CellDiagnostics> out) const {
  if (out.size() != cell_count())
    throw ConfigError({}, "out", fmt::format("expected {} cells, got {}", cell_count(), out.size()));
  const bool classic = params_.formulation == ShearFormulation::Classic;
  if (!classic && x.size() != 2 * cell_count())
    throw ConfigError({}, "x", fmt::format("expected {} shear states, got {}", 2 * cell_count(), x.size()));
  std::vector<double> ds(classic ? 0 : x.size());
  // State rates (they enter the damping term) and the track force that sets the span tensions.
  const TrackForces f = evaluate(k, load, x, ds);
  const bool tension_matters = geom_.front_track_angle_rad > 0.0 || geom_.rear_track_angle_rad > 0.0;
  std::vector<double> N(geom_.wheel_x_m.size());
  wheel_loads({load.normal_load_N, load.load_centre_x_m, tension_matters ? f.longitudinal_N : load.tension_force_N}, N);
  const double K = params_.shear_modulus_m;
  const double vt = k.belt_speed_mps, w = k.yaw_rate_radps, half = 0.5 * geom_.contact_length_m;
  for (std::size_t iy = 0; iy < ny_; ++iy)
    for (std::size_t ix = 0; ix < nx_; ++ix) {
      const std::size_t c = iy * nx_ + ix;
      CellDiagnostics& d = out[c];
      d.x_m = xc_[ix];
      d.y_m = yc_[iy];
      d.wheel = column_wheel_[ix];
      d.pressure_Pa = d.wheel >= 0 ? N[static_cast<std::size_t>(d.wheel)] * inv_wheel_area_[static_cast<std::size_t>(d.wheel)] : 0.0;
      d.slide_vx_mps = k.vx_mps - w * d.y_m - vt;
      d.slide_vy_mps = k.vy_mps + w * d.x_m;
      const double v = std::hypot(d.slide_vx_mps, d.slide_vy_mps);
      double ux, uy;  // stress utilisation
      if (classic) {
        const double dist = vt >= 0.0 ? half - d.x_m : d.x_m + half;
        d.contact_time_s = dist / std::max(std::abs(vt), kMinBeltSpeed);
        d.shear_x_m = d.slide_vx_mps * d.contact_time_s;
        d.shear_y_m = d.slide_vy_mps * d.contact_time_s;
        const double g = v > 0.0 ? janosi(v * d.contact_time_s, K) / v : 0.0;
        d.utilisation_x = ux = g * d.slide_vx_mps;
        d.utilisation_y = uy = g * d.slide_vy_mps;
      } else {
        d.utilisation_x = x[2 * c];
        d.utilisation_y = x[2 * c + 1];
        const double u = std::hypot(d.utilisation_x, d.utilisation_y);
        const double r = -K * std::log1p(-std::min(u, kMaxUtilisation));
        d.shear_x_m = u > 0.0 ? r * d.utilisation_x / u : 0.0;
        d.shear_y_m = u > 0.0 ? r * d.utilisation_y / u : 0.0;
        ux = d.utilisation_x + damping_time_s_ * ds[2 * c];
        uy = d.utilisation_y + damping_time_s_ * ds[2 * c + 1];
        const double m = std::hypot(ux, uy);
        if (m > 1.0) ux /= m, uy /= m;
      }
      d.stress_x_Pa = -geom_.mu_longitudinal * d.pressure_Pa * ux;
      d.stress_y_Pa = -geom_.mu_lateral * d.pressure_Pa * uy;
    }
}

void ShearCellsContact::steady_state(const TrackKinematics& k, std::span<double> x) const {
  if (params_.formulation == ShearFormulation::Classic) return;
  if (x.size() != 2 * cell_count())
    throw ConfigError({}, "x", fmt::format("expected {} shear states, got {}", 2 * cell_count(), x.size()));
  const double invK = 1.0 / params_.shear_modulus_m;
  const double vt = k.belt_speed_mps, w = k.yaw_rate_radps, a = std::abs(vt) / dx_;
  const double inv_a = a > 1e-300 ? 1.0 / a : 0.0;  // (0 for a subnormal a: no overflow to inf)
  for (std::size_t iy = 0; iy < ny_; ++iy) {
    double fx_in = 0.0, fy_in = 0.0;  // flux from the upwind cell
    for (std::size_t q = 0; q < nx_; ++q) {
      const std::size_t ix = vt >= 0.0 ? nx_ - 1 - q : q;  // upwind order
      const std::size_t c = iy * nx_ + ix;
      const double vsx = k.vx_mps - w * yc_[iy] - vt, vsy = k.vy_mps + w * xc_[ix];
      const double r = std::sqrt(vsx * vsx + vsy * vsy) * invK;
      double a_phi, psi;
      fitted(r, a, inv_a, a_phi, psi);
      const double den = r + a_phi;
      if (den > 0.0) {  // 0 = (v_s - |v_s| s)/K + f_in - (a phi s + psi v_s / K)
        x[2 * c] = ((1.0 - psi) * vsx * invK + fx_in) / den;
        x[2 * c + 1] = ((1.0 - psi) * vsy * invK + fy_in) / den;
      }
      fx_in = a_phi * x[2 * c] + psi * vsx * invK;
      fy_in = a_phi * x[2 * c + 1] + psi * vsy * invK;
    }
  }
}

double ShearCellsContact::stiffness_rate(const TrackKinematics& k) const {
  const double invK = 1.0 / params_.shear_modulus_m;
  const double vt = k.belt_speed_mps, w = k.yaw_rate_radps, a = std::abs(vt) / dx_;
  double worst = 0.0;
  for (std::size_t iy = 0; iy < ny_; ++iy)
    for (std::size_t ix = 0; ix < nx_; ++ix) {
      const double vsx = k.vx_mps - w * yc_[iy] - vt, vsy = k.vy_mps + w * xc_[ix];
      worst = std::max(worst, std::sqrt(vsx * vsx + vsy * vsy) * invK + a);
    }
  return worst;
}

ShearCellsLayout cell_layout(const Vehicle& vehicle, std::string_view model) {
  const Track& t = vehicle.track;
  if (!t.running_gear)
    throw ConfigError({}, "vehicle.track.running_gear",
                      fmt::format("required by contact model {}: the track's running_gear group (sprocket, "
                                  "shoe_pitch_m, pretension_N; trackdyn schema vehicle), and track.shoe_width_m > 0",
                                  model));
  if (!(t.shoe_width_m > 0.0) || !std::isfinite(t.shoe_width_m))
    throw ConfigError({}, "vehicle.track.shoe_width_m",
                      fmt::format("required by contact model {} (the width of its contact patch{}): expected a shoe "
                                  "width > 0 m, got {:g}{}",
                                  model, model == "soft_soil" ? ", the soil's plate width b" : "", t.shoe_width_m,
                                  t.shoe_width_m == 0.0 ? " (not given)" : ""));
  ShearCellsLayout layout;
  layout.shoe_pitch_m = t.running_gear->shoe_pitch_m;
  layout.shoe_width_m = t.shoe_width_m;
  layout.pretension_N = t.running_gear->pretension_N;
  layout.sprocket = t.running_gear->sprocket;
  return layout;
}

ConfigError scenario_field_error(const ConfigError& e, std::string_view group) {
  const std::string& f = e.field();
  std::string mapped = fmt::format("contact.{}.{}", group, f);
  if (f == "shoe_pitch_m" || f == "pretension_N" || f == "sprocket")
    mapped = "vehicle.track.running_gear." + f;
  else if (f == "shoe_width_m")
    mapped = "vehicle.track.shoe_width_m";
  else if (f.starts_with("wheel_x_m") || f.find("_rad") != std::string::npos || f == "contact_length_m" ||
           f.starts_with("mu_") || f == "drive_wheel_radius_m" || f == "regularisation_speed_mps" || f.starts_with("soil."))
    mapped = f;  // geometry (named by the caller that built it) and the scenario's soil
  return ConfigError(e.file(), mapped, e.problem());
}

std::shared_ptr<const ContactModel> make_shear_cells_contact(const TrackModuleParams& geometry, const Vehicle& vehicle,
                                                             const ShearCellsParams& params) {
  const ShearCellsLayout layout = cell_layout(vehicle, "shear_cells");
  try {
    return std::make_shared<const ShearCellsContact>(geometry, layout, params);
  } catch (const ConfigError& e) {
    throw scenario_field_error(e, "shear_cells");
  }
}

}  // namespace trackdyn::contact

namespace trackdyn::contact {

void advance_states(const ShearCellsContact& c, const TrackKinematics& k, const TrackLoad& load, double duration_s,
                    long steps, std::span<double> x) {
  const std::size_t n = c.state_size();
  if (x.size() != n) throw ConfigError({}, "x", fmt::format("expected {} shear states, got {}", n, x.size()));
  if (steps < 1) throw ConfigError({}, "steps", "expected at least one step");
  std::vector<double> k1(n), k2(n), k3(n), k4(n), tmp(n);
  const double dt = duration_s / static_cast<double>(steps);
  for (long q = 0; q < steps; ++q) {
    c.evaluate(k, load, x, k1);
    for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + 0.5 * dt * k1[i];
    c.evaluate(k, load, tmp, k2);
    for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + 0.5 * dt * k2[i];
    c.evaluate(k, load, tmp, k3);
    for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + dt * k3[i];
    c.evaluate(k, load, tmp, k4);
    for (std::size_t i = 0; i < n; ++i) x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }
}

namespace {
// RK4 steps of the transport states over duration_s: well inside the stability limit (2.8 / stiffness
// rate) and at least 2000 per run.
double study_steps(const ShearCellsContact& model, double vt, double slide_speed_mps, double duration_s) {
  const double rate = model.stiffness_rate({vt - slide_speed_mps, 0.0, 0.0, vt});
  return std::ceil(std::max(2000.0, 4.0 * rate * duration_s));
}
}  // namespace

double belt_speed_study_cell_updates(const ShearCellsContact& model, double slide_speed_mps, double duration_s,
                                     std::span<const double> belt_speeds_mps) {
  double steps = 0.0;
  for (double vt : belt_speeds_mps) steps += study_steps(model, vt, slide_speed_mps, duration_s);
  return steps * static_cast<double>(model.cell_count());
}

std::vector<BeltSpeedPoint> belt_speed_study(const ShearCellsContact& model, const TrackLoad& load,
                                             double slide_speed_mps, double duration_s,
                                             std::span<const double> belt_speeds_mps) {
  if (model.params().formulation != ShearFormulation::Transport)
    throw ConfigError({}, "formulation", "the belt-speed study starts from the transport formulation");
  if (!(slide_speed_mps > 0.0) || !std::isfinite(slide_speed_mps))
    throw ConfigError({}, "slide_speed_mps", fmt::format("expected a sliding speed > 0 m/s, got {:g}", slide_speed_mps));
  if (!(duration_s > 0.0) || !std::isfinite(duration_s))
    throw ConfigError({}, "duration_s", fmt::format("expected a duration > 0 s, got {:g}", duration_s));
  for (double vt : belt_speeds_mps)
    if (!(vt > 0.0) || !std::isfinite(vt))
      throw ConfigError({}, "belt_speeds_mps", fmt::format("expected belt speeds > 0 m/s, got {:g}", vt));
  const double work = belt_speed_study_cell_updates(model, slide_speed_mps, duration_s, belt_speeds_mps);
  if (!(work <= kMaxBeltStudyCellUpdates))
    throw ConfigError({}, "duration_s",
                      fmt::format("{:g} s at {:g} m/s sliding needs {:.3g} cell updates over these belt speeds, above "
                                  "the limit of {:g}: a shorter duration, a lower sliding speed or fewer belt speeds",
                                  duration_s, slide_speed_mps, work, kMaxBeltStudyCellUpdates));
  ShearCellsParams cp = model.params();
  cp.formulation = ShearFormulation::Classic;
  const ShearCellsContact classic(model.geometry(), model.layout(), cp);
  const std::size_t n = model.state_size(), cells = model.cell_count();
  std::vector<double> s(n), tmp(n), zero(n, 0.0), ds(n);
  std::vector<CellDiagnostics> diag(cells);
  std::vector<BeltSpeedPoint> out;
  for (double vt : belt_speeds_mps) {
    BeltSpeedPoint p;
    p.belt_speed_mps = vt;
    p.slid_distance_m = slide_speed_mps * duration_s;
    const TrackKinematics k{vt - slide_speed_mps, 0.0, 0.0, vt};
    // Classic: stateless. The trailing cell (the rearmost: material enters at the front) has the
    // longest contact time.
    p.classic_force_N = classic.evaluate(k, load, {}, {}).longitudinal_N;
    classic.cells(k, load, {}, diag);
    p.contact_time_s = diag[0].contact_time_s;
    p.classic_shear_m = std::abs(diag[0].shear_x_m);
    // Transport: classical RK4 on the states at constant kinematics (study_steps).
    std::fill(s.begin(), s.end(), 0.0);
    advance_states(model, k, load, duration_s, static_cast<long>(study_steps(model, vt, slide_speed_mps, duration_s)), s);
    p.transport_force_N = model.evaluate(k, load, s, ds).longitudinal_N;
    model.cells(k, load, s, diag);
    p.transport_shear_m = std::abs(diag[0].shear_x_m);
    std::fill(tmp.begin(), tmp.end(), 0.0);
    model.steady_state(k, tmp);
    p.steady_force_N = model.evaluate(k, load, tmp, ds).longitudinal_N;
    // Slip stiffness at zero sliding, undeformed contact: central difference in v_x.
    const double h = 1e-7 * std::max(vt, 1e-3);
    const TrackKinematics kp{vt + h, 0.0, 0.0, vt}, km{vt - h, 0.0, 0.0, vt};
    p.classic_stiffness_Nspm = -(classic.evaluate(kp, load, {}, {}).longitudinal_N -
                                 classic.evaluate(km, load, {}, {}).longitudinal_N) / (2.0 * h);
    p.transport_stiffness_Nspm = -(model.evaluate(kp, load, zero, ds).longitudinal_N -
                                   model.evaluate(km, load, zero, ds).longitudinal_N) / (2.0 * h);
    out.push_back(p);
  }
  return out;
}

// ---------------------------------------------------------------- time scales

SlipCoupling ShearCellsContact::slip_coupling(double load_N) const {
  return slip_coupling(geom_.mu_longitudinal * load_N,
                       fmt::format("mu {:g} x track load {:.3g} N", geom_.mu_longitudinal, load_N), "contact shear_modulus_m");
}

std::vector<sim::TimeScale> ShearCellsContact::time_scales(double /*load_N*/, double speed_mps) const {
  return time_scales(speed_mps, "contact shear_modulus_m");
}

SlipCoupling ShearCellsContact::slip_coupling(double strength_N, const std::string& strength_words,
                                              const std::string& modulus) const {
  const double K = params_.shear_modulus_m;
  SlipCoupling c;
  c.stiffness_N_per_m = strength_N / K;
  c.stiffness_origin = fmt::format("{} = {:g} m (initial shear stiffness {} / K = {:.3g} N/m) (while the shear states "
                                   "are far from saturation)",
                                   modulus, K,
                                   strength_words, c.stiffness_N_per_m);
  if (damping_time_s_ > 0.0) {
    c.damping_Ns_per_m = c.stiffness_N_per_m * damping_time_s_;
    c.damping_origin = fmt::format("{} = {:g} m with damping_ratio {:g} (shear damping {:.3g} N s/m) (while the shear "
                                   "states change)",
                                   modulus, K,
                                   params_.damping_ratio, c.damping_Ns_per_m);
  }
  return c;
}

std::vector<sim::TimeScale> ShearCellsContact::time_scales(double speed_mps, const std::string& modulus) const {
  std::vector<sim::TimeScale> out;
  if (params_.formulation != ShearFormulation::Transport || !(speed_mps > 0.0)) return out;
  const double K = params_.shear_modulus_m;
  out.push_back({K / speed_mps, fmt::format("{} = {:g} m against a belt speed of {:g} m/s (while the cells slide "
                                            "that fast: relaxation of the shear states, K / V)",
                                            modulus, K, speed_mps)});
  out.push_back({dx_ / speed_mps, fmt::format("cells of {:.3g} m (shoe_pitch_m {:g} m / cells_along {}) passing at {:g} "
                                              "m/s (transport of the shear states)",
                                              dx_, layout_.shoe_pitch_m, params_.cells_along, speed_mps)});
  return out;
}

}  // namespace trackdyn::contact
