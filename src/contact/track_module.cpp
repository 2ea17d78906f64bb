// the track module of Thuvesen (1997) (Thuvesen 1997, ch. 3-4, App. A). Equations: docs/track_module.md.
#include "trackdyn/contact/track_module.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "trackdyn/contact/contact_model.hpp"
#include "trackdyn/core/error.hpp"

namespace trackdyn::contact {

namespace {

constexpr double kPoleYawRate = 1e-12;  // |yaw rate| below which the spin pole is at infinity
constexpr double kPositionSlack = 1e-9;  // m, as Track::check: wheels may sit on the contact ends

void check_wheel_count(std::size_t n) {
  if (n < 2 || n > kMaxRoadWheels)
    throw ConfigError({}, "wheel_x_m",
                      fmt::format("expected 2 to {} road-wheel positions, got {}", kMaxRoadWheels, n));
}

struct Range {
  int lo, hi;
};

// Linear profile N_i = Gr/m + b (x_i - mean) on wheels [lo, hi] carrying the total Gr (> 0) with its
// centre at xr. A linear profile is lowest at an end; end wheels that would go negative are unloaded
// to exactly zero and the profile is refitted on the remaining contiguous wheels (the centre stays
// inside them, see docs). Every pass but the last drops a wheel, so this ends (also for NaN). Returns the loaded range.
Range fit_linear(const double* x, int lo, int hi, double Gr, double xr, double* N) {
  for (;;) {
    const int m = hi - lo + 1;
    if (m == 1) {
      N[lo] = Gr;
      return {lo, hi};
    }
    // One pass over positions shifted by x[lo] (no cancellation: the spread is of the order of the range).
    const double x0 = x[lo];
    double s1 = 0.0, s2 = 0.0;
    for (int i = lo; i <= hi; ++i) {
      const double d = x[i] - x0;
      s1 += d;
      s2 += d * d;
    }
    const double mean = x0 + s1 / m;
    const double S = s2 - s1 * s1 / m;  // sum (x_i - mean)^2 > 0 for distinct positions
    const double a = Gr / m;
    const double b = Gr * (xr - mean) / S;
    if (!(a + b * (x[lo] - mean) >= 0.0)) {
      while (lo < hi && !(a + b * (x[lo] - mean) >= 0.0)) N[lo++] = 0.0;
      continue;
    }
    if (!(a + b * (x[hi] - mean) >= 0.0)) {
      while (hi > lo && !(a + b * (x[hi] - mean) >= 0.0)) N[hi--] = 0.0;
      continue;
    }
    for (int i = lo; i <= hi; ++i) N[i] = a + b * (x[i] - mean);
    return {lo, hi};
  }
}

struct Distribution {
  LoadStatus status = LoadStatus::Linear;
  double lift_N = 0.0;
};

Distribution distribute(const TrackModuleParams& p, const TrackLoad& load, double* N) {
  const double* x = p.wheel_x_m.data();
  const int n = static_cast<int>(p.wheel_x_m.size());
  const double G = load.normal_load_N;
  Distribution out;
  // fit_linear() below writes every load; the early returns write theirs here.
  if (!(G > 0.0)) {  // no contact (also NaN): no load anywhere
    std::fill(N, N + n, 0.0);
    return out;
  }
  const double xc = load.load_centre_x_m;
  if (!(xc >= x[0])) {  // behind the rear wheel (or NaN): all on the rear wheel
    std::fill(N, N + n, 0.0);
    N[0] = G;
    out.status = LoadStatus::Clamped;
    return out;
  }
  if (xc > x[n - 1]) {
    std::fill(N, N + n, 0.0);
    N[n - 1] = G;
    out.status = LoadStatus::Clamped;
    return out;
  }
  const Range r = fit_linear(x, 0, n - 1, G, xc, N);

  // Wheel lift (eq. 3.2): dG = |F_L| sin(alpha) off the leading wheel, the others refitted linearly
  // so that total and centre stay. The lead wheel keeps at least the load without which the centre
  // would leave the remaining wheels (n_min).
  const double F = load.tension_force_N;
  const bool front = !(F < 0.0);
  const double alpha = front ? p.front_track_angle_rad : p.rear_track_angle_rad;
  if (alpha != 0.0 && F != 0.0 && r.lo < r.hi) {
    const double dG = std::abs(F) * std::sin(alpha);
    if (front && r.hi == n - 1 && dG > 0.0) {
      const int k = r.hi;
      const double n_min = std::max(0.0, G * (xc - x[k - 1]) / (x[k] - x[k - 1]));
      const double n_new = std::max(N[k] - dG, n_min);
      if (n_new < N[k]) {
        out.lift_N = N[k] - n_new;
        N[k] = n_new;
        const double Gr = G - n_new;
        fit_linear(x, r.lo, k - 1, Gr, (G * xc - n_new * x[k]) / Gr, N);
      }
    } else if (!front && r.lo == 0 && dG > 0.0) {
      const int k = r.lo;
      const double n_min = std::max(0.0, G * (x[k + 1] - xc) / (x[k + 1] - x[k]));
      const double n_new = std::max(N[k] - dG, n_min);
      if (n_new < N[k]) {
        out.lift_N = N[k] - n_new;
        N[k] = n_new;
        const double Gr = G - n_new;
        fit_linear(x, k + 1, r.hi, Gr, (G * xc - n_new * x[k]) / Gr, N);
      }
    }
  }
  for (int i = 0; i < n; ++i)
    if (N[i] == 0.0) {
      out.status = LoadStatus::Reshaped;
      break;
    }
  return out;
}

// Friction per eq. 3.3 with the ch. 4 regularisation, split into its load-independent part and the
// loads. At fixed kinematics the friction force at wheel i is linear in its load, F_i = N_i u_i, with
// the utilised friction per newton of load
//   u_x,i = -mu_L s_x / d_i,   u_y,i = -mu_T s_y,i / d_i
// where `Law` selects d_i = max(|s_i|, v_reg) or sqrt(|s_i|^2 + v_reg^2). d >= |s| always, so the
// unit-bounded s/d is formed first: no overflow or NaN even if d is tiny.
// The unit part (`UnitFriction`, a view over a flat array) keeps u_i per wheel and, for the linear load
// profile N_i = a + b (x_i - mean) of eq. 3.1 (all wheels loaded), the moments
//   X0 = sum u_x,i, X1 = sum (x_i - mean) u_x,i, Y0, Y1 (the same of u_y), M0 = sum x_i u_y,i, M1 = sum x_i (x_i - mean) u_y,i
// so that a linear profile needs no per-wheel work: F_L = a X0 + b X1, F_T = a Y0 + b Y1, M = a M0 + b M1.
// Head of the unit part: wheel statistics (mean position, 1/S with S = sum (x_i - mean)^2, 1/n), the
// moments, the count of regularised wheels and the spin pole (at infinity: 1/0, x, y).
enum Head : std::size_t {
  kMean, kInvSpread, kInvCount, kX0, kX1, kY0, kY1, kM0, kM1, kRegularised, kPoleAtInfinity, kPoleX, kPoleY, kHeadSize
};

template <class T>  // double (written by unit_friction) or const double (read by combine)
struct UnitView {
  T* head;
  T *ux, *uy, *reg;  // per wheel; reg: 1 where |s_i| < v_reg (regularisation engaged)
  UnitView(T* data, std::size_t n) : head(data), ux(data + kHeadSize), uy(ux + n), reg(uy + n) {}
};
using UnitFriction = UnitView<double>;
using UnitFrictionIn = UnitView<const double>;

constexpr std::size_t unit_friction_size(std::size_t n) { return kHeadSize + 3 * n; }
static_assert(unit_friction_size(kMaxRoadWheels) <= LoadFreePart::kCapacity, "LoadFreePart too small for the track module");

// The spin pole (set_spin_pole), as three values: the unit part keeps it without a whole TrackForces.
struct SpinPole {
  bool at_infinity = true;
  double x_m = 0.0, y_m = 0.0;  // 0 at infinity
};

SpinPole spin_pole(const TrackKinematics& k) {
  // The sliding field (sx - w y, vy + w x) vanishes at x = -vy/w, y = sx/w.
  const double w = k.yaw_rate_radps;
  if (std::abs(w) < kPoleYawRate) return {};
  return {false, -k.vy_mps / w, (k.vx_mps - k.belt_speed_mps) / w};
}

// Mean wheel position, 1/S (S = sum (x_i - mean)^2) and 1/n: fixed for the parameters.
struct WheelStats {
  double mean, inv_spread, inv_count;
};

WheelStats wheel_stats(const TrackModuleParams& p) {
  const double* x = p.wheel_x_m.data();
  const int n = static_cast<int>(p.wheel_x_m.size());
  // As fit_linear forms them (shifted by x[0]: no cancellation).
  const double x0 = x[0];
  double s1 = 0.0, s2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double d = x[i] - x0;
    s1 += d;
    s2 += d * d;
  }
  return {x0 + s1 / n, 1.0 / (s2 - s1 * s1 / n), 1.0 / n};  // S > 0 for distinct positions
}

// Wheel statistics for a unit part whose moments are not formed (see Moments below).
constexpr double kNotFormed = std::numeric_limits<double>::quiet_NaN();
constexpr WheelStats kNoStats{kNotFormed, kNotFormed, kNotFormed};

// Moments = false leaves the moments, the wheel statistics and the regularised count of the head as NaN:
// for a load that combine() distributes wheel by wheel (it reads only the per-wheel values and the pole).
template <FrictionLaw Law, bool Moments>
void unit_friction(const TrackModuleParams& p, const WheelStats& st, const TrackKinematics& k, UnitFriction u) {
  const double* x = p.wheel_x_m.data();
  const int n = static_cast<int>(p.wheel_x_m.size());
  const double mean = st.mean;
  const double sx = k.vx_mps - k.belt_speed_mps;  // eq. 3.4, the same at every pad
  const double vy = k.vy_mps, w = k.yaw_rate_radps;
  const double mu_l = p.mu_longitudinal, mu_t = p.mu_lateral;
  const double v_reg = p.regularisation_speed_mps, v_reg2 = v_reg * v_reg;
  // d > 0 even for an unvalidated v_reg <= 0 (then s = 0 gives s/d = 0, not 0/0).
  const double d_min = std::max(v_reg, std::numeric_limits<double>::min());
  double X0 = 0.0, X1 = 0.0, Y0 = 0.0, Y1 = 0.0, M0 = 0.0, M1 = 0.0, regularised = 0.0;
  for (int i = 0; i < n; ++i) {
    const double sy = vy + w * x[i];
    const double s_2 = sx * sx + sy * sy;
    double d;
    if constexpr (Law == FrictionLaw::LinearSaturated)
      d = std::max(std::sqrt(s_2), d_min);
    else
      d = std::max(std::sqrt(s_2 + v_reg2), d_min);
    const double inv = 1.0 / d;
    const double ux = -mu_l * (sx * inv), uy = -mu_t * (sy * inv);
    const double r = s_2 < v_reg2 ? 1.0 : 0.0;
    u.ux[i] = ux;
    u.uy[i] = uy;
    u.reg[i] = r;
    if constexpr (Moments) {
      const double dx = x[i] - mean;
      X0 += ux;
      X1 += dx * ux;
      Y0 += uy;
      Y1 += dx * uy;
      M0 += x[i] * uy;
      M1 += x[i] * dx * uy;
      regularised += r;
    }
  }
  if constexpr (!Moments) X0 = X1 = Y0 = Y1 = M0 = M1 = regularised = kNotFormed;
  u.head[kMean] = mean;
  u.head[kInvSpread] = st.inv_spread;
  u.head[kInvCount] = st.inv_count;
  u.head[kX0] = X0;
  u.head[kX1] = X1;
  u.head[kY0] = Y0;
  u.head[kY1] = Y1;
  u.head[kM0] = M0;
  u.head[kM1] = M1;
  u.head[kRegularised] = regularised;
  const SpinPole pole = spin_pole(k);
  u.head[kPoleAtInfinity] = pole.at_infinity ? 1.0 : 0.0;
  u.head[kPoleX] = pole.x_m;
  u.head[kPoleY] = pole.y_m;
}

template <bool Moments>
void unit_friction(const TrackModuleParams& p, const WheelStats& st, const TrackKinematics& k, UnitFriction u) {
  p.law == FrictionLaw::Smooth ? unit_friction<FrictionLaw::Smooth, Moments>(p, st, k, u)
                               : unit_friction<FrictionLaw::LinearSaturated, Moments>(p, st, k, u);
}

// The part of the linear-profile test that needs the load alone: a load, its centre within the outermost
// wheels and no wheel-lift term. Only such a load can take the moments (combine() then also asks that both
// end wheels stay loaded); any other is distributed wheel by wheel.
bool may_take_moments(const TrackModuleParams& p, const TrackLoad& load) {
  const double* x = p.wheel_x_m.data();
  const std::size_t n = p.wheel_x_m.size();
  const double G = load.normal_load_N, xc = load.load_centre_x_m, F = load.tension_force_N;
  const double alpha = !(F < 0.0) ? p.front_track_angle_rad : p.rear_track_angle_rad;
  return G > 0.0 && xc >= x[0] && xc <= x[n - 1] && (alpha == 0.0 || F == 0.0);
}

// Forces for one load from the unit part. The linear profile on all wheels (load centre inside the
// wheels, both end wheels loaded, no wheel-lift term) takes the moments; anything else distributes
// the load wheel by wheel (reshaped or clamped profiles, wheel lift).
TrackForces combine(const TrackModuleParams& p, const TrackKinematics& k, const TrackLoad& load, UnitFrictionIn u,
                    WheelForce* wheels) {
  const double* x = p.wheel_x_m.data();
  const int n = static_cast<int>(p.wheel_x_m.size());
  const double G = load.normal_load_N, xc = load.load_centre_x_m;
  const double mean = u.head[kMean];
  const double inv_n = u.head[kInvCount], inv_s = u.head[kInvSpread];
  const double c = (xc - mean) * inv_s;  // N_i = G (1/n + c (x_i - mean))
  const double a = G * inv_n, b = G * c;
  const bool linear =
      may_take_moments(p, load) && a + b * (x[0] - mean) > 0.0 && a + b * (x[n - 1] - mean) > 0.0;
  const double sx = k.vx_mps - k.belt_speed_mps;
  const bool pole_at_infinity = u.head[kPoleAtInfinity] != 0.0;
  // The results are built whole (designated initialisers), not default-constructed and then assigned:
  // that keeps the compiler from clearing the whole struct first (a block store, a tenth of a call).
  if (linear) {
    if (wheels)
      for (int i = 0; i < n; ++i) {
        const double Ni = a + b * (x[i] - mean);
        wheels[i] = WheelForce{x[i], Ni, Ni * u.ux[i], Ni * u.uy[i], sx, k.vy_mps + k.yaw_rate_radps * x[i]};
      }
    const double fl = a * u.head[kX0] + b * u.head[kX1];
    // F = a X0 + b X1 with a = G/n, b = G (x_c - mean)/S: dF/dG = F/G, dF/dx_c = G X1/S.
    return TrackForces{.longitudinal_N = fl,
                       .lateral_N = a * u.head[kY0] + b * u.head[kY1],
                       .moment_Nm = a * u.head[kM0] + b * u.head[kM1],
                       .drive_torque_Nm = fl * p.drive_wheel_radius_m,  // eq. 3.17
                       .spin_pole_at_infinity = pole_at_infinity,
                       .spin_pole_x_m = u.head[kPoleX],
                       .spin_pole_y_m = u.head[kPoleY],
                       .load_status = LoadStatus::Linear,
                       .regularised_wheels = static_cast<int>(u.head[kRegularised]),
                       .has_load_sensitivities = true,
                       .dFL_dG = u.head[kX0] * inv_n + c * u.head[kX1],
                       .dFT_dG = u.head[kY0] * inv_n + c * u.head[kY1],
                       .dFL_dxc_N_per_m = G * inv_s * u.head[kX1],
                       .dFT_dxc_N_per_m = G * inv_s * u.head[kY1],
                       .d2FL_dG_dxc_per_m = inv_s * u.head[kX1],
                       .d2FT_dG_dxc_per_m = inv_s * u.head[kY1]};
  }
  std::array<double, kMaxRoadWheels> buffer;  // NOLINT: written by distribute() before any read
  double* N = buffer.data();
  const Distribution d = distribute(p, load, N);
  double fl = 0.0, ft = 0.0, m = 0.0;
  int regularised = 0;
  for (int i = 0; i < n; ++i) {
    const double fx = N[i] * u.ux[i], fy = N[i] * u.uy[i];
    fl += fx;
    ft += fy;
    m += x[i] * fy;
    regularised += (N[i] > 0.0) & (u.reg[i] != 0.0);
    if (wheels) wheels[i] = WheelForce{x[i], N[i], fx, fy, sx, k.vy_mps + k.yaw_rate_radps * x[i]};
  }
  return TrackForces{.longitudinal_N = fl,
                     .lateral_N = ft,
                     .moment_Nm = m,
                     .drive_torque_Nm = fl * p.drive_wheel_radius_m,  // eq. 3.17
                     .spin_pole_at_infinity = pole_at_infinity,
                     .spin_pole_x_m = u.head[kPoleX],
                     .spin_pole_y_m = u.head[kPoleY],
                     .load_status = d.status,
                     .regularised_wheels = regularised,
                     .wheel_lift_N = d.lift_N};
}

}  // namespace

const char* to_string(LoadStatus s) {
  switch (s) {
    case LoadStatus::Linear: return "linear";
    case LoadStatus::Reshaped: return "reshaped";
    case LoadStatus::Clamped: return "clamped";
  }
  return "unknown";
}

LoadStatus distribute_normal_load(const TrackModuleParams& p, const TrackLoad& load, double* loads_N) {
  check_wheel_count(p.wheel_x_m.size());
  return distribute(p, load, loads_N).status;
}

TrackForces evaluate(const TrackModuleParams& p, const TrackKinematics& k, const TrackLoad& load,
                     WheelForce* wheels) {
  check_wheel_count(p.wheel_x_m.size());
  std::array<double, unit_friction_size(kMaxRoadWheels)> buffer;  // NOLINT: written by unit_friction()
  // One load: the moments and the wheel statistics are formed only if this load can use them.
  const UnitFriction u(buffer.data(), p.wheel_x_m.size());
  if (may_take_moments(p, load))
    unit_friction<true>(p, wheel_stats(p), k, u);
  else
    unit_friction<false>(p, kNoStats, k, u);
  return combine(p, k, load, UnitFrictionIn(buffer.data(), p.wheel_x_m.size()), wheels);
}

std::size_t prepared_size(const TrackModuleParams& p) { return unit_friction_size(p.wheel_x_m.size()); }

namespace {
void check_part_size(const TrackModuleParams& p, std::size_t size) {
  if (size < prepared_size(p))
    throw ConfigError({}, "contact",
                      fmt::format("prepared part of {} values, the track module needs {}", size, prepared_size(p)));
}
}  // namespace

void prepare(const TrackModuleParams& p, const TrackKinematics& k, std::span<double> part) {
  check_wheel_count(p.wheel_x_m.size());
  check_part_size(p, part.size());
  unit_friction<true>(p, wheel_stats(p), k, UnitFriction(part.data(), p.wheel_x_m.size()));
}

TrackForces evaluate_prepared(const TrackModuleParams& p, const TrackKinematics& k, const TrackLoad& load,
                              std::span<const double> part, WheelForce* wheels) {
  check_part_size(p, part.size());
  return combine(p, k, load, UnitFrictionIn(part.data(), p.wheel_x_m.size()), wheels);
}

void set_spin_pole(const TrackKinematics& k, TrackForces& f) {
  const SpinPole pole = spin_pole(k);
  f.spin_pole_at_infinity = pole.at_infinity;
  if (!pole.at_infinity) {  // at infinity the position fields are left as they are
    f.spin_pole_x_m = pole.x_m;
    f.spin_pole_y_m = pole.y_m;
  }
}

void validate(const TrackModuleParams& p) {
  const auto positive = [](double v, const char* field, const char* what) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw ConfigError({}, field, fmt::format("expected {} > 0, got {:g}", what, v));
  };
  positive(p.contact_length_m, "contact_length_m", "a contact length");
  check_wheel_count(p.wheel_x_m.size());
  const double half = 0.5 * p.contact_length_m + kPositionSlack;
  for (std::size_t i = 0; i < p.wheel_x_m.size(); ++i) {
    const double xi = p.wheel_x_m[i];
    if (!(std::abs(xi) <= half))
      throw ConfigError({}, fmt::format("wheel_x_m[{}]", i),
                        fmt::format("expected a position within +/- contact_length_m/2 = {:g} m, got {:g}",
                                    0.5 * p.contact_length_m, xi));
    if (i > 0 && !(xi > p.wheel_x_m[i - 1]))
      throw ConfigError({}, fmt::format("wheel_x_m[{}]", i),
                        "expected positions strictly increasing from rear to front");
  }
  // mu = 0 is allowed here: the frictionless limit is a legitimate check of the hull dynamics
  // (momentum conservation); terrain files still require mu > 0.
  const auto non_negative = [](double v, const char* field) {
    if (!(v >= 0.0) || !std::isfinite(v))
      throw ConfigError({}, field, fmt::format("expected a friction coefficient >= 0, got {:g}", v));
  };
  non_negative(p.mu_longitudinal, "mu_longitudinal");
  non_negative(p.mu_lateral, "mu_lateral");
  // Upper bounds keep every product of the evaluation finite (mu G, omega x, ...) for finite states of
  // physical size; they are far beyond any real track (terrain files allow mu <= 5).
  const auto at_most = [](double v, double hi, const char* field, const char* unit) {
    if (!(v <= hi)) throw ConfigError({}, field, fmt::format("expected at most {:g}{}, got {:g}", hi, unit, v));
  };
  at_most(p.contact_length_m, 1e4, "contact_length_m", " m");
  at_most(p.mu_longitudinal, 5.0, "mu_longitudinal", "");
  at_most(p.mu_lateral, 5.0, "mu_lateral", "");
  at_most(p.drive_wheel_radius_m, 1e3, "drive_wheel_radius_m", " m");
  at_most(p.regularisation_speed_mps, 1e2, "regularisation_speed_mps", " m/s");
  const auto angle = [](double a, const char* field) {
    if (!(a >= 0.0 && a < 0.5 * std::numbers::pi))
      throw ConfigError({}, field, fmt::format("expected an angle in [0, 90) deg, got {:g} deg", a * 180.0 / std::numbers::pi));
  };
  angle(p.front_track_angle_rad, "front_track_angle_rad");
  angle(p.rear_track_angle_rad, "rear_track_angle_rad");
  positive(p.drive_wheel_radius_m, "drive_wheel_radius_m", "a radius");
  if (p.law != FrictionLaw::LinearSaturated && p.law != FrictionLaw::Smooth)
    throw ConfigError({}, "law", "expected FrictionLaw::LinearSaturated or FrictionLaw::Smooth");
  positive(p.regularisation_speed_mps, "regularisation_speed_mps", "a regularisation speed");
}

TrackModuleParams make_track_module_params(const Vehicle& vehicle, const Terrain& terrain, FrictionLaw law,
                                           double regularisation_speed_mps) {
  const auto& t = vehicle.track;
  constexpr double deg = std::numbers::pi / 180.0;
  TrackModuleParams p;
  p.contact_length_m = t.contact_length_m;
  if (t.road_wheels.positions_m.empty() && (t.road_wheels.count < 2 || t.road_wheels.count > static_cast<int>(kMaxRoadWheels)))
    throw ConfigError({}, "vehicle.track.road_wheels.count",
                      fmt::format("expected 2 to {} road wheels, got {}", kMaxRoadWheels, t.road_wheels.count));
  p.wheel_x_m = t.wheel_positions();
  p.mu_longitudinal = terrain.mu_longitudinal();
  p.mu_lateral = terrain.mu_lateral();
  p.front_track_angle_rad = t.front_track_angle_deg * deg;
  p.rear_track_angle_rad = t.rear_track_angle_deg * deg;
  p.drive_wheel_radius_m = t.sprocket_radius_m;
  p.law = law;
  p.regularisation_speed_mps = regularisation_speed_mps;
  try {
    validate(p);
  } catch (const ConfigError& e) {
    // Name the field of the input the value came from.
    const std::string& f = e.field();
    std::string mapped = f;
    if (f.starts_with("wheel_x_m"))
      mapped = t.road_wheels.positions_m.empty() ? "vehicle.track.road_wheels.count"
                                                  : "vehicle.track.road_wheels.positions_m" + f.substr(9);
    else if (f == "contact_length_m")
      mapped = "vehicle.track.contact_length_m";
    else if (f == "mu_longitudinal")
      mapped = "terrain.friction_coefficient";
    else if (f == "mu_lateral")
      mapped = "terrain.lateral_friction_coefficient";
    else if (f == "front_track_angle_rad")
      mapped = "vehicle.track.front_track_angle_deg";
    else if (f == "rear_track_angle_rad")
      mapped = "vehicle.track.rear_track_angle_deg";
    else if (f == "drive_wheel_radius_m")
      mapped = "vehicle.track.sprocket_radius_m";
    throw ConfigError(e.file(), mapped, e.problem());
  }
  return p;
}

TrackModuleContact::TrackModuleContact(TrackModuleParams p) : p_(std::move(p)) {
  validate(p_);
  const WheelStats st = wheel_stats(p_);
  wheel_stats_ = {st.mean, st.inv_spread, st.inv_count};
}

TrackForces TrackModuleContact::evaluate(const TrackKinematics& k, const TrackLoad& load, std::span<const double>,
                                         std::span<double>, WheelForce* wheels) const {
  return contact::evaluate(p_, k, load, wheels);
}

// The parameters were validated at construction (2 to kMaxRoadWheels wheels) and the part holds the
// largest unit part (static_assert above): no checks per call on this path.
bool TrackModuleContact::prepare(const TrackKinematics& k, std::span<const double>, std::span<double>,
                                 LoadFreePart& part) const {
  unit_friction<true>(p_, WheelStats{wheel_stats_[0], wheel_stats_[1], wheel_stats_[2]}, k,
                UnitFriction(part.data.data(), p_.wheel_x_m.size()));
  return true;
}

TrackForces TrackModuleContact::evaluate_prepared(const TrackKinematics& k, const TrackLoad& load,
                                                  const LoadFreePart& part, WheelForce* wheels) const {
  return combine(p_, k, load, UnitFrictionIn(part.data.data(), p_.wheel_x_m.size()), wheels);
}

}  // namespace trackdyn::contact
