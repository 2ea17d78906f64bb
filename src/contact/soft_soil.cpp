// Soft-soil contact model on track-shoe cells. Equations: docs/soft_soil.md.
#include "trackdyn/contact/soft_soil.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "trackdyn/core/error.hpp"
#include "trackdyn/terrain/rut_grid.hpp"

namespace trackdyn::contact {

namespace {

// The inner shear-cell grid: unit friction (its per-wheel sums are pure utilisation sums), the soil's
// shear modulus, and a damping ratio scaled so that T_d = 2 zeta sqrt(K / (mu_eff g)) with the soil's
// effective friction mu_eff = tan(phi) + c A / W (A the contact area, W the static track load).
ShearCellsContact make_cells(const TrackModuleParams& g, const ShearCellsLayout& layout, const SoftSoilSetup& s,
                             const SoftSoilParams& p) {
  TrackModuleParams unit = g;
  unit.mu_longitudinal = 1.0;
  unit.mu_lateral = 1.0;
  const double tan_phi = std::tan(s.soil.friction_angle_deg * std::numbers::pi / 180.0);
  const double area = g.contact_length_m * layout.shoe_width_m;
  double mu_eff = tan_phi + (s.static_load_N > 0.0 ? s.soil.cohesion_Pa * area / s.static_load_N : 0.0);
  mu_eff = std::clamp(mu_eff, 0.05, 5.0);
  ShearCellsParams cp;
  cp.shear_modulus_m = s.soil.shear_deformation_modulus_m;
  cp.damping_ratio = p.damping_ratio / std::sqrt(mu_eff);
  cp.cells_along = p.cells_along;
  cp.cells_across = p.cells_across;
  cp.formulation = ShearFormulation::Transport;
  cp.pressure_spread = PressureSpread::Tributary;
  try {
    return ShearCellsContact(unit, layout, cp);
  } catch (const ConfigError& e) {
    if (e.field() == "shear_modulus_m") throw ConfigError(e.file(), "soil.shear_deformation_modulus_m", e.problem());
    if (e.field() == "damping_ratio") throw ConfigError(e.file(), "damping_ratio", e.problem());
    if (e.field() == "shoe_width_m")  // the cells' message names shear_cells: name the model in use
      throw ConfigError(e.file(), "shoe_width_m",
                        fmt::format("required by contact model soft_soil (the width of its contact patch, the soil's "
                                    "plate width b): expected a shoe width > 0 m, got {:g}",
                                    layout.shoe_width_m));
    throw;
  }
}

inline double sat(double v, double v0) { return v / std::sqrt(v * v + v0 * v0); }

}  // namespace

SoftSoilContact::SoftSoilContact(TrackModuleParams geometry, ShearCellsLayout layout, SoftSoilSetup setup,
                                 SoftSoilParams params)
    : geom_(std::move(geometry)),
      setup_(std::move(setup)),
      params_(params),
      shear_(make_cells(geom_, layout, setup_, params_)),
      law_(soft::make_soil_law(setup_.soil, layout.shoe_width_m, setup_.gravity_mps2)) {
  try {
    schema::validate(setup_.soil);
  } catch (const ConfigError& e) {
    throw ConfigError(e.file(), "soil." + e.field(), e.problem());
  }
  if (!(params_.grid_spacing_m > 0.0) || !std::isfinite(params_.grid_spacing_m))
    throw ConfigError({}, "grid_spacing_m", fmt::format("expected a grid spacing > 0 m, got {:g}", params_.grid_spacing_m));
  if (!(params_.resistance_speed_mps > 0.0) || !std::isfinite(params_.resistance_speed_mps))
    throw ConfigError({}, "resistance_speed_mps",
                      fmt::format("expected a resistance speed > 0 m/s, got {:g}", params_.resistance_speed_mps));
  if (params_.max_grid_tiles < 1) throw ConfigError({}, "max_grid_tiles", "expected at least 1 tile");
  nx_ = shear_.cells_x();
  ny_ = shear_.cells_y();
  for (std::size_t i = 0; i < nx_;) {  // runs of columns carrying one wheel, rear to front
    std::size_t e = i + 1;
    while (e < nx_ && shear_.column_wheel(e) == shear_.column_wheel(i)) ++e;
    runs_.push_back({i, e, shear_.column_wheel(i)});
    i = e;
  }
  K_p_ = soft::passive_earth_pressure_coefficient(setup_.soil.friction_angle_deg * std::numbers::pi / 180.0);
  sqrt_K_p_ = std::sqrt(K_p_);
  diagnostics_ = {
      {"sinkage_front_m", "m", "sinkage under the front cells of the track (mean across it), + down"},
      {"sinkage_rear_m", "m", "sinkage under the rear cells of the track (mean across it), + down"},
      {"sinkage_mean_m", "m", "mean sinkage over the track's cells"},
      {"sinkage_max_m", "m", "deepest sinkage under the track (the rut it leaves)"},
      {"compaction_resistance_N", "N", "compaction (motion) resistance of the rut, magnitude"},
      {"bulldozing_resistance_N", "N", "lateral bulldozing resistance of the soil pushed sideways, magnitude"},
      {"gross_traction_N", "N", "shear force of the soil along the track (through the belt), + forward"},
      {"drawbar_pull_N", "N", "gross traction plus the (negative) compaction resistance, + forward"},
      {"slip", "-", "longitudinal slip (V_belt - v_x) / max(|V_belt|, |v_x|): + driving, - skidding"},
  };
}

void SoftSoilContact::shear_forces(const double* sums, const double* N, double& fx, double& fy, double& m) const {
  const std::size_t n = geom_.wheel_x_m.size();
  const double *sx = sums, *sy = sums + n, *sm = sums + 2 * n;
  const double A = shear_.cell_area_m2(), c = law_.c, tp = law_.tan_phi;
  fx = fy = m = 0.0;
  for (std::size_t q = 0; q < n; ++q) {
    const double strength = (c + tp * shear_.wheel_pressure_Pa(q, N[q])) * A;  // per cell, at full utilisation
    fx -= strength * sx[q];
    fy -= strength * sy[q];
    m -= strength * sm[q];
  }
}

void SoftSoilContact::prepare_soil(const TrackKinematics& k, double* prep) const {
  double* run_memory = prep + 1;  // [row][run]
  double* bull = run_memory + ny_ * runs_.size();  // [run][side][S, Sx], side 0: right row (iy 0), 1: left row
  double* rut = bull + 4 * runs_.size();
  double* rut_p = rut + nx_ * ny_;
  double* col_sat = rut_p + nx_ * ny_;
  const double dx = shear_.cell_length_m(), vr = params_.resistance_speed_mps, w = k.yaw_rate_radps;
  prep[0] = 1.0;
  for (std::size_t r = 0; r < runs_.size(); ++r) {
    double S[2] = {0.0, 0.0}, Sx[2] = {0.0, 0.0};
    for (std::size_t ix = runs_[r].begin; ix < runs_[r].end; ++ix) {
      const double x = shear_.cell_x_m(ix);
      const double s = col_sat[ix] = sat(k.vy_mps + w * x, vr);
      const int side = s > 0.0 ? 1 : 0;  // the left face pushes when the column slides left
      S[side] += dx * s;
      Sx[side] += x * dx * s;
    }
    for (int side = 0; side < 2; ++side) {
      bull[4 * r + 2 * side] = S[side];
      bull[4 * r + 2 * side + 1] = Sx[side];
    }
  }
  const soft::RutGrid* ruts = k.ruts;
  const bool any = ruts && !ruts->empty();
  const double cs = std::cos(k.heading_rad), sn = std::sin(k.heading_rad);
  const std::size_t nr = runs_.size();
  const double x0 = shear_.cell_x_m(0);
  for (std::size_t iy = 0; iy < ny_; ++iy) {
    double* row = rut + iy * nx_;
    double* row_p = rut_p + iy * nx_;
    std::fill(run_memory + iy * nr, run_memory + (iy + 1) * nr, 0.0);
    const double y = shear_.cell_y_m(iy);
    // the row's cells on the ground: evenly spaced along the track's heading
    if (!any || !ruts->rut_depths_along(k.ground_x_m + cs * x0 - sn * y, k.ground_y_m + sn * x0 + cs * y, cs * dx,
                                        sn * dx, nx_, row)) {
      std::fill(row, row + nx_, 0.0);
      std::fill(row_p, row_p + nx_, 0.0);
      continue;
    }
    for (std::size_t r = 0; r < nr; ++r)
      for (std::size_t ix = runs_[r].begin; ix < runs_[r].end; ++ix) {
        row_p[ix] = law_.virgin(row[ix]);
        if (row[ix] > 0.0) run_memory[iy * nr + r] = 1.0;
      }
  }
}

SoftSoilContact::SoilState SoftSoilContact::soil_state(const TrackKinematics& k, const double* N, double* z) const {
  std::vector<double> prep(prep_size());
  prepare_soil(k, prep.data());
  return soil_from(k, N, prep.data(), z);
}

// Along each row in the direction the ground moves under it (from the leading end), the ground has been
// pressed to z_run (the deepest sinkage so far: by this pass's cells ahead, or before: the terrain
// memory) at the pressure p_run of the virgin curve there. A cell whose pressure exceeds p_run presses
// fresh soil to its virgin sinkage (work E(z) - E(z_run) per unit area); one below it rides on the
// reloading line (elastic, no work lost). A row over virgin ground is the same computation per run of
// columns carrying one wheel (the pressure is uniform over a run): O(wheels) per row instead of O(cells).
SoftSoilContact::SoilState SoftSoilContact::soil_from(const TrackKinematics& k, const double* N, const double* prep,
                                                      double* zout) const {
  SoilState st;
  const std::size_t nw = geom_.wheel_x_m.size(), nr = runs_.size();
  const double dx = shear_.cell_length_m(), dy = shear_.cell_width_m();
  const double vr = params_.resistance_speed_mps, w = k.yaw_rate_radps;
  const double inv_n1 = 1.0 / (law_.n + 1.0);
  const double* run_memory = prep + 1;
  const double* bull = run_memory + ny_ * nr;
  const double* rut = bull + 4 * nr;
  const double* rut_p = rut + nx_ * ny_;
  const double* col_sat = rut_p + nx_ * ny_;
  std::array<double, kMaxRoadWheels> pw, zw;  // NOLINT: written for q < nw before any read
  const double layer = params_.layer_depth_m > 0.0 ? params_.layer_depth_m : std::numeric_limits<double>::infinity();
  for (std::size_t q = 0; q < nw; ++q) {
    pw[q] = shear_.wheel_pressure_Pa(q, std::max(N[q], 0.0));
    zw[q] = std::min(law_.virgin_sinkage(pw[q]), layer);  // a soft layer over firm ground stops at its depth
  }
  const double wt = law_.unit_weight * K_p_, wc = 2.0 * law_.c * sqrt_K_p_;
  auto q_b = [&](double z) { return z * (0.5 * wt * z + wc); };  // bulldozing resistance per metre
  double z_sum = 0.0, z_front = 0.0, z_rear = 0.0, z_max = 0.0;
  double bull_y = 0.0, bull_m = 0.0, res_x = 0.0, res_m = 0.0, compaction = 0.0;
  for (std::size_t iy = 0; iy < ny_; ++iy) {
    const double y = shear_.cell_y_m(iy);
    const double v_row = k.vx_mps - w * y;  // the row's longitudinal velocity over the ground
    const bool forward = v_row >= 0.0;      // the ground enters the patch at the front
    const bool left_face = iy == ny_ - 1, right_face = iy == 0;
    double z_run = 0.0, e_run = 0.0, p_run = 0.0, dE = 0.0;
    // One cell (or run of cells at one pressure) with the terrain memory zm under it (at the virgin
    // pressure pm): its sinkage.
    auto press = [&](int wq, double zm, double pm) {
      if (zm > z_run) {
        z_run = zm;
        p_run = pm;
        e_run = zm * p_run * inv_n1;
      }
      const double p = wq >= 0 ? pw[static_cast<std::size_t>(wq)] : 0.0;
      if (!(p > 0.0)) return 0.0;
      if (p >= p_run) {
        const double z = zw[static_cast<std::size_t>(wq)];
        if (z > z_run) {
          const double e = z * (z < layer ? p : law_.virgin(z)) * inv_n1;
          dE += e - e_run;
          z_run = z;
          e_run = e;
          p_run = p;
        }
        return z;
      }
      // On the reloading line, but never shallower than virgin soil under the same pressure: Wong's
      // slope k_u = k_0 + A_u z_max, measured on deep ruts, would let a shallow rut spring back above it.
      const double z = z_run - (p_run - p) / law_.unloading_slope(z_run);
      const double zv = zw[static_cast<std::size_t>(wq)];
      return z > zv ? z : zv;
    };
    for (std::size_t q = 0; q < nr; ++q) {
      const std::size_t r = forward ? nr - 1 - q : q;
      const Run& run = runs_[r];
      if (!zout && !(run_memory[iy * nr + r] > 0.0)) {  // virgin ground under the whole run
        const double z = press(run.wheel, 0.0, 0.0);
        const double cols = static_cast<double>(run.end - run.begin);
        z_sum += z * cols;
        z_max = std::max(z_max, z);
        if (run.end == nx_) z_front += z;
        if (run.begin == 0) z_rear += z;
        if (params_.bulldozing && z > 0.0) {
          const double qb = q_b(z);
          for (int side = 0; side < 2; ++side)
            if ((side == 1 && left_face) || (side == 0 && right_face)) {
              bull_y -= qb * bull[4 * r + 2 * side];
              bull_m -= qb * bull[4 * r + 2 * side + 1];
            }
        }
        continue;
      }
      for (std::size_t c = 0; c < run.end - run.begin; ++c) {
        const std::size_t ix = forward ? run.end - 1 - c : run.begin + c;
        const double z = press(run.wheel, rut[iy * nx_ + ix], rut_p[iy * nx_ + ix]);
        if (zout) zout[iy * nx_ + ix] = z;
        z_sum += z;
        z_max = std::max(z_max, z);
        if (ix == nx_ - 1) z_front += z;
        if (ix == 0) z_rear += z;
        if (params_.bulldozing && z > 0.0 && (left_face || right_face)) {
          const double x = shear_.cell_x_m(ix);
          const double s = col_sat[ix];
          if ((s > 0.0 && left_face) || (s < 0.0 && right_face)) {
            const double f = -q_b(z) * dx * s;
            bull_y += f;
            bull_m += x * f;
          }
        }
      }
    }
    const double r = dE * dy;  // compaction resistance of this row: work per distance travelled
    compaction += r;
    if (params_.compaction_resistance) {
      const double f = -r * sat(v_row, vr);
      res_x += f;
      res_m -= y * f;
    }
  }
  const double cells = static_cast<double>(nx_ * ny_), rows = static_cast<double>(ny_);
  st.sinkage_mean_m = z_sum / cells;
  st.sinkage_front_m = z_front / rows;
  st.sinkage_rear_m = z_rear / rows;
  st.sinkage_max_m = z_max;
  st.compaction_N = compaction;
  st.bulldozing_N = std::abs(bull_y);
  st.resistance_x_N = res_x;
  st.bulldozing_y_N = bull_y;
  st.moment_Nm = res_m + bull_m;
  return st;
}

// LoadFreePart layout: the shear sums (3 n), then the soil's prepared part (prepare_soil) when it fits,
// else a -1 (the soil terms are then prepared again for every load).
bool SoftSoilContact::prepare(const TrackKinematics& k, std::span<const double> x, std::span<double> dxdt,
                              LoadFreePart& part) const {
  shear_.prepare(k, x, dxdt, part);
  const std::size_t n = geom_.wheel_x_m.size();
  double* soil = part.data.data() + 3 * n;
  if (3 * n + prep_size() > LoadFreePart::kCapacity)
    *soil = -1.0;
  else
    prepare_soil(k, soil);
  return true;
}

SoftSoilContact::Solved SoftSoilContact::solve(const TrackKinematics& k, const TrackLoad& load, const LoadFreePart& part,
                                               double* N, double* z) const {
  const std::size_t n = geom_.wheel_x_m.size();
  double fx = 0.0, fy = 0.0, m = 0.0, tension = 0.0;
  const LoadStatus status = shear_.solve_wheel_loads(load, std::span<double>(N, n), tension, [&] {
    shear_forces(part.data.data(), N, fx, fy, m);
    return fx;
  });
  const double* prep = part.data.data() + 3 * n;
  Solved out;
  out.soil = prep[0] < 0.0 ? soil_state(k, N, z) : soil_from(k, N, prep, z);
  TrackForces& f = out.forces;
  f.longitudinal_N = fx;
  f.lateral_N = fy + out.soil.bulldozing_y_N;
  f.moment_Nm = m + out.soil.moment_Nm;
  f.motion_resistance_N = out.soil.resistance_x_N;
  f.drive_torque_Nm = fx * geom_.drive_wheel_radius_m;
  f.load_status = status;
  set_spin_pole(k, f);
  return out;
}

TrackForces SoftSoilContact::evaluate_prepared(const TrackKinematics& k, const TrackLoad& load,
                                               const LoadFreePart& part, WheelForce* wheels) const {
  const std::size_t n = geom_.wheel_x_m.size();
  std::array<double, kMaxRoadWheels> Nb;  // NOLINT: written before any read (wheel loads)
  double* N = Nb.data();
  const TrackForces f = solve(k, load, part, N, nullptr).forces;
  if (wheels) {
    const double* sx = part.data.data();
    const double* sy = sx + n;
    const double A = shear_.cell_area_m2();
    for (std::size_t q = 0; q < n; ++q) {
      const double xq = geom_.wheel_x_m[q];
      const double strength = (law_.c + law_.tan_phi * shear_.wheel_pressure_Pa(q, N[q])) * A;
      wheels[q] = WheelForce{xq, N[q], -strength * sx[q], -strength * sy[q], k.vx_mps - k.belt_speed_mps,
                             k.vy_mps + k.yaw_rate_radps * xq};
    }
  }
  return f;
}

SoftSoilContact::Ground SoftSoilContact::ground(const TrackKinematics& k, const TrackLoad& load,
                                                std::span<const double> x, bool with_sinkage) const {
  std::vector<double> dx(x.size());
  LoadFreePart part;
  prepare(k, x, dx, part);
  Ground g{std::vector<double>(geom_.wheel_x_m.size(), 0.0), std::vector<double>(with_sinkage ? nx_ * ny_ : 0, 0.0), {}};
  g.solved = solve(k, load, part, g.N.data(), with_sinkage ? g.z.data() : nullptr);
  return g;
}

// The ground the track left during the step, at the sinkage on the memory before this press: per row of
// cells, with the row's deepest sinkage, the strip its trailing end left (at least one grid spacing
// long) and the ground under the trailing cell itself; per column, the strip it slid off sideways.
void SoftSoilContact::press_ground(const TrackKinematics& k, const Ground& g, double dt_s, soft::RutGrid& ruts) const {
  const std::size_t nx = nx_, ny = ny_, nw = geom_.wheel_x_m.size();
  const double* N = g.N.data();
  const double* z = g.z.data();
  const double cs = std::cos(k.heading_rad), sn = std::sin(k.heading_rad);
  const double dx = shear_.cell_length_m(), dy = shear_.cell_width_m(), h = ruts.spacing_m();
  const double half = 0.5 * geom_.contact_length_m;
  double p_top = 0.0;
  for (std::size_t q = 0; q < nw; ++q) p_top = std::max(p_top, shear_.wheel_pressure_Pa(q, std::max(N[q], 0.0)));
  for (std::size_t iy = 0; iy < ny; ++iy) {
    const double y = shear_.cell_y_m(iy);
    const double v_row = k.vx_mps - k.yaw_rate_radps * y;
    double z_row = 0.0;
    for (std::size_t ix = 0; ix < nx; ++ix) z_row = std::max(z_row, z[iy * nx + ix]);
    if (!(z_row > 0.0)) continue;
    const double strip = std::min(std::abs(v_row) * std::max(dt_s, 0.0) + h, geom_.contact_length_m);
    const double sign = v_row >= 0.0 ? -1.0 : 1.0;  // trailing end: the rear when moving forward
    const double x_mid = sign * (half - 0.5 * dx) + sign * 0.5 * strip;
    const double a = 0.5 * (strip + dx);
    ruts.press(k.ground_x_m + cs * x_mid - sn * y, k.ground_y_m + sn * x_mid + cs * y, cs, sn, a, 0.5 * dy, z_row,
               p_top);
  }
  // Ground the track slides off sideways (a turn: the patch sweeps an annulus, and most of it leaves
  // through the side edges, not the rear): per column, the strip |v_lat| dt wide beyond the edge the
  // ground moves towards, at the column's deepest sinkage. Consecutive strips tile the ground the edge
  // passed, so no strip smaller than the grid is rounded up to a node; each reaches 1e-6 h further on
  // both sides, so that a node on the line between two strips is in one of them despite rounding.
  const double eps = 1e-6 * h;
  const double y_lo = shear_.cell_y_m(0), y_hi = shear_.cell_y_m(ny - 1);
  const double y_min = std::min(y_lo, y_hi) - 0.5 * dy, y_max = std::max(y_lo, y_hi) + 0.5 * dy;
  for (std::size_t ix = 0; ix < nx; ++ix) {
    const double x = shear_.cell_x_m(ix);
    const double w = std::abs(k.vy_mps + k.yaw_rate_radps * x) * std::max(dt_s, 0.0);
    if (!(w > 0.0)) continue;
    double z_col = 0.0;
    for (std::size_t iy = 0; iy < ny; ++iy) z_col = std::max(z_col, z[iy * nx + ix]);
    if (!(z_col > 0.0)) continue;
    // the track moving left (+y) over the ground leaves it behind its right edge
    const double y = k.vy_mps + k.yaw_rate_radps * x > 0.0 ? y_min - 0.5 * w : y_max + 0.5 * w;
    ruts.press(k.ground_x_m + cs * x - sn * y, k.ground_y_m + sn * x + cs * y, cs, sn, 0.5 * dx + eps, 0.5 * w + eps, z_col,
               p_top, false);
  }
}

void SoftSoilContact::press(const TrackKinematics& k, const TrackLoad& load, std::span<const double> x, double dt_s,
                            soft::RutGrid& ruts) const {
  press_ground(k, ground(k, load, x, true), dt_s, ruts);
}

std::string SoftSoilContact::verdict(const SoilState& s) const {
  const double clearance = setup_.ground_clearance_m;
  if (!std::isfinite(clearance) || s.sinkage_max_m <= clearance) return {};
  return fmt::format("the track sank {:.3f} m into {}, deeper than the ground clearance {:.3f} m: the hull's belly "
                     "rests on the ground and the vehicle is immobilised (bogged down)",
                     s.sinkage_max_m, setup_.soil.name.empty() ? std::string("the soil") : setup_.soil.name, clearance);
}

void SoftSoilContact::after_step(std::span<const TrackStep> tracks, double dt_s, soft::RutGrid& ruts,
                                 std::span<std::string> verdicts) const {
  // Every track's sinkage on the memory the step saw first (the verdicts), then the presses.
  std::vector<Ground> g;
  g.reserve(tracks.size());
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    g.push_back(ground(tracks[i].k, tracks[i].load, tracks[i].x, true));
    if (i < verdicts.size()) verdicts[i] = verdict(g.back().solved.soil);
  }
  for (std::size_t i = 0; i < tracks.size(); ++i) press_ground(tracks[i].k, g[i], dt_s, ruts);
}

void SoftSoilContact::diagnostics(const TrackKinematics& k, const TrackLoad& load, std::span<const double> x,
                                  std::span<double> out) const {
  const Ground g = ground(k, load, x, false);
  const SoilState& s = g.solved.soil;
  const TrackForces& f = g.solved.forces;
  const double vt = k.belt_speed_mps, vx = k.vx_mps;
  const double ref = std::max(std::abs(vt), std::abs(vx));
  const double slip = ref > 1e-9 ? (vt - vx) / ref : 0.0;
  const double vals[] = {s.sinkage_front_m, s.sinkage_rear_m, s.sinkage_mean_m, s.sinkage_max_m, s.compaction_N,
                         s.bulldozing_N,    f.longitudinal_N,  f.longitudinal_N + f.motion_resistance_N, slip};
  std::copy(std::begin(vals), std::end(vals), out.begin());
}

std::shared_ptr<const ContactModel> make_soft_soil_contact(const TrackModuleParams& geometry, const Vehicle& vehicle,
                                                           const soft::Soil& soil, double gravity_mps2,
                                                           const SoftSoilParams& params) {
  const ShearCellsLayout layout = cell_layout(vehicle, "soft_soil");
  SoftSoilSetup setup;
  setup.soil = soil;
  setup.ground_clearance_m = vehicle.ground_clearance_m.value_or(std::nan(""));
  setup.gravity_mps2 = gravity_mps2;
  setup.static_load_N = 0.5 * vehicle.mass_kg * gravity_mps2;
  try {
    return std::make_shared<const SoftSoilContact>(geometry, layout, std::move(setup), params);
  } catch (const ConfigError& e) {
    throw scenario_field_error(e, "soft_soil");
  }
}

SlipCoupling SoftSoilContact::slip_coupling(double load_N) const {
  const double tan_phi = std::tan(setup_.soil.friction_angle_deg * std::numbers::pi / 180.0);
  const double area = geom_.contact_length_m * shear_.layout().shoe_width_m;
  const double strength = setup_.soil.cohesion_Pa * area + tan_phi * load_N;
  return shear_.slip_coupling(strength,
                              fmt::format("soil strength c A + tan(phi) G = {:.3g} N", strength),
                              "soil shear_deformation_modulus_m");
}

std::vector<sim::TimeScale> SoftSoilContact::time_scales(double /*load_N*/, double speed_mps) const {
  return shear_.time_scales(speed_mps, "soil shear_deformation_modulus_m");
}

}  // namespace trackdyn::contact
