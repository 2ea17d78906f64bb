// Stationary circle of the planar vehicle solved directly: damped Newton (finite-difference Jacobian,
// backtracking line search, step limit) on the steady hull equations, with starting points from the
// kinematic circle at a low belt speed and continuation in the mean belt speed. See docs/transient.md.
#include "trackdyn/models/planar/stationary.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "trackdyn/core/error.hpp"

namespace trackdyn::dynamics {

const char* to_string(StationaryStatus s) {
  switch (s) {
    case StationaryStatus::Stable: return "stable";
    case StationaryStatus::Unstable: return "unstable";
    case StationaryStatus::BeyondFrictionLimit: return "beyond_friction_limit";
    case StationaryStatus::NoCircle: return "no_stationary_circle";
  }
  return "?";
}

namespace {
// At most 7 unknowns and 9 ODE states: fixed-capacity storage, no heap.
using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 9, 1>;
using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 9, 9>;

constexpr double kResidualTolerance = 1e-11;  // scaled accelerations (/ g): 1e-10 m/s^2
constexpr double kAcceptTolerance = 1e-8;     // accepted when Newton stalls at round-off (inner load loop)

// The steady problem. Hull unknowns y = (u, v, r) and, with the suspension, the deflections
// (z, phi, theta) at zero rates; the mean belt speed W sets the belts (inner, outer) = (2W, 2UW)/(1+U).
struct Problem {
  const PlanarVehicle& m;
  double ratio;
  bool left_inner;
  bool suspension;
  double g;
  int evaluations = 0;

  int hull_size() const { return suspension ? 6 : 3; }

  driveline::SidePair belts(double W) const {
    const double inner = 2.0 * W / (1.0 + ratio), outer = ratio * inner;
    return left_inner ? driveline::SidePair{inner, outer} : driveline::SidePair{outer, inner};
  }

  HullState state(const Vec& y) const {
    HullState s;
    s.u_mps = y(0);
    s.v_mps = y(1);
    s.yaw_rate_radps = y(2);
    if (suspension) {
      s.heave_m = y(3);
      s.roll_rad = y(4);
      s.pitch_rad = y(5);
    }
    return s;
  }

  HullEvaluation eval(const HullState& s, double W) {
    ++evaluations;
    return evaluate_hull(m, s, belts(W));
  }

  // Scaled steady residual: hull accelerations / g (angular ones times the gauge).
  Vec hull_residual(const Vec& y, double W) {
    const auto e = eval(state(y), W);
    Vec f(hull_size());
    const double B = m.gauge_m;
    f(0) = e.du_dt / g;
    f(1) = e.dv_dt / g;
    f(2) = e.yaw_acceleration_radps2 * B / g;
    if (suspension) {
      f(3) = e.heave_acceleration_mps2 / g;
      f(4) = e.roll_acceleration_radps2 * B / g;
      f(5) = e.pitch_acceleration_radps2 * B / g;
    }
    return f;
  }

  // Typical magnitudes of the unknowns (finite-difference steps, step limits).
  Vec hull_scale(double W) const {
    const double s = std::max(std::abs(W), 0.05);
    Vec c(hull_size());
    c(0) = c(1) = s;
    c(2) = s / m.gauge_m;
    if (suspension) c(3) = c(4) = c(5) = 1e-3;
    return c;
  }
};

struct NewtonOutcome {
  bool converged = false;
  int iterations = 0;
  double residual = std::numeric_limits<double>::infinity();
};

// Damped Newton for f(x) = 0: forward-difference Jacobian, each step limited to half the typical size
// of every unknown (a trust region in scaled variables), then backtracking on |f|^2 (Armijo).
template <class F>
NewtonOutcome newton(F&& f, Vec& x, const Vec& scale, int max_iterations = 60) {
  NewtonOutcome out;
  const auto n = x.size();
  Vec fx = f(x);
  for (int it = 0; it <= max_iterations; ++it) {
    if (!fx.allFinite()) return out;
    out.residual = fx.lpNorm<Eigen::Infinity>();
    if (out.residual <= kResidualTolerance) {
      out.converged = true;
      return out;
    }
    if (it == max_iterations) break;
    ++out.iterations;
    Mat J(n, n);
    for (Eigen::Index j = 0; j < n; ++j) {
      const double h = 1e-7 * std::max(std::abs(x(j)), scale(j));
      Vec xp = x;
      xp(j) += h;
      J.col(j) = (f(xp) - fx) / h;
    }
    if (!J.allFinite()) return out;
    const Eigen::FullPivLU<Mat> lu(J);
    if (lu.rank() < n) return out;
    Vec dx = lu.solve(-fx);
    if (!dx.allFinite()) return out;
    const double reach = (dx.array().abs() / scale.array()).maxCoeff();
    if (reach > 0.5) dx *= 0.5 / reach;
    const double phi0 = fx.squaredNorm();
    double lambda = 1.0;
    bool accepted = false;
    for (int ls = 0; ls < 30; ++ls, lambda *= 0.5) {
      const Vec xt = x + lambda * dx;
      const Vec ft = f(xt);
      if (ft.allFinite() && ft.squaredNorm() <= (1.0 - 1e-4 * lambda) * phi0) {
        x = xt;
        fx = ft;
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      // No decrease: at round-off level (e.g. the inner load-transfer loop's tolerance) that is success.
      out.converged = out.residual <= kAcceptTolerance;
      return out;
    }
    if ((lambda * dx.array().abs() / scale.array()).maxCoeff() < 1e-13) {
      out.residual = fx.lpNorm<Eigen::Infinity>();
      out.converged = out.residual <= kAcceptTolerance;
      return out;
    }
  }
  return out;
}

struct Point {
  Vec y;     // hull unknowns
  double W;  // mean belt speed
  double speed;
};

double cog_speed(const Vec& y) { return std::hypot(y(0), y(1)); }

// Prescribed belts (mean W): the hull velocity of the steady circle, from `guess`.
std::optional<Point> solve_fixed_belts(Problem& p, Vec guess, double W, int& iterations) {
  const auto r = newton([&](const Vec& y) { return p.hull_residual(y, W); }, guess, p.hull_scale(W));
  iterations += r.iterations;
  if (!r.converged) return std::nullopt;
  return Point{guess, W, cog_speed(guess)};
}

// The kinematic (no-slip) circle for mean belt speed W and variants with less yaw rate: skid steering
// always turns slower than the kinematic circle.
std::vector<Vec> kinematic_guesses(const Problem& p, double W) {
  const auto b = p.belts(W);
  const double r = (b.right - b.left) / p.m.gauge_m;
  std::vector<Vec> out;
  for (double f : {1.0, 0.7, 0.4, 0.15}) {
    Vec y = Vec::Zero(p.hull_size());
    y(2) = f * r;
    y(0) = W - y(2) * p.m.cog_y_m;
    y(1) = y(2) * p.m.cog_x_m;
    out.push_back(y);
    y(1) = 0.0;
    out.push_back(y);
  }
  return out;
}

double& slot(HullState& t, int k) {
  double* slots[9] = {&t.u_mps, &t.v_mps, &t.yaw_rate_radps, &t.heave_m, &t.heave_rate_mps, &t.roll_rad,
                      &t.roll_rate_radps, &t.pitch_rad, &t.pitch_rate_radps};
  return *slots[k];
}

// Linearised hull ODE at fixed belts: states (u, v, r) and, with the suspension, (z, z', phi, phi',
// theta, theta'); central differences.
Mat ode_jacobian(Problem& p, const HullState& s0, double W) {
  const int n = p.suspension ? 9 : 3;
  auto rhs = [&](const HullState& s) {
    const auto e = p.eval(s, W);
    Vec d(n);
    d(0) = e.du_dt;
    d(1) = e.dv_dt;
    d(2) = e.yaw_acceleration_radps2;
    if (p.suspension) {
      d(3) = s.heave_rate_mps;
      d(4) = e.heave_acceleration_mps2;
      d(5) = s.roll_rate_radps;
      d(6) = e.roll_acceleration_radps2;
      d(7) = s.pitch_rate_radps;
      d(8) = e.pitch_acceleration_radps2;
    }
    return d;
  };
  const double sv = std::max(std::abs(W), 0.05);
  const double typical[9] = {sv, sv, sv / p.m.gauge_m, 1e-3, 1e-2, 1e-3, 1e-2, 1e-3, 1e-2};
  Mat J(n, n);
  for (int j = 0; j < n; ++j) {
    HullState a = s0, b = s0;
    const double h = 1e-6 * std::max(std::abs(slot(a, j)), typical[j]);
    slot(a, j) += h;
    slot(b, j) -= h;
    J.col(j) = (rhs(a) - rhs(b)) / (2.0 * h);
  }
  return J;
}
}  // namespace

StationaryCircleResult solve_stationary_circle(const PlanarVehicle& model, double speed_mps, double speed_ratio,
                                               bool left_inner, double max_side_slip_growth_deg) {
  if (!(std::isfinite(speed_mps) && speed_mps > 0.0))
    throw ConfigError({}, "speed_mps", fmt::format("the stationary circle needs a CoG speed > 0 m/s, got {}", speed_mps));
  if (!(std::isfinite(speed_ratio) && speed_ratio >= 1.0))
    throw ConfigError({}, "speed_ratio",
                      fmt::format("the speed ratio outer/inner of the belts must be >= 1, got {}", speed_ratio));
  if (!(max_side_slip_growth_deg > 0.0 && max_side_slip_growth_deg <= 180.0))
    throw ConfigError({}, "max_side_slip_growth_deg",
                      fmt::format("expected a side-slip growth in (0, 180] deg, got {}", max_side_slip_growth_deg));
  if (!(model.mass_kg > 0.0 && model.yaw_inertia_kgm2 > 0.0 && model.gauge_m > 0.0 && model.gravity_mps2 > 0.0))
    throw ConfigError({}, "model", "the planar vehicle is not built (use make_planar_vehicle)");
  if (model.contact && model.contact->state_size() > 0)
    throw ConfigError({}, "contact", "the stationary-circle solver needs a stateless contact model");

  StationaryCircleResult out;
  if (speed_ratio == 1.0) {
    out.reason = "no stationary circle: with the speed ratio 1 both belts run at one speed and the vehicle drives straight";
    return out;
  }
  if (model.slope_rad > 0.0) {
    out.reason = fmt::format(
        "no stationary circle: on a {:.3g} deg slope the downhill force turns with the heading, the path is a "
        "drifting spiral",
        model.slope_rad * 180.0 / std::numbers::pi);
    return out;
  }

  Problem p{model, speed_ratio, left_inner, model.load_transfer == LoadTransfer::Suspension,
            model.gravity_mps2 * std::cos(model.slope_rad)};
  const double V = speed_mps;
  const double mu_g = std::max(model.track.mu_longitudinal, model.track.mu_lateral) * p.g;
  auto finish_counts = [&] { out.evaluations = p.evaluations; };

  // 1. A low belt speed where the circle surely exists (friction far from exhausted): from the
  //    kinematic circle.
  double W = std::min(V, 0.5);
  std::optional<Point> cur;
  for (const auto& g0 : kinematic_guesses(p, W)) {
    cur = solve_fixed_belts(p, g0, W, out.iterations);
    if (cur) break;
  }
  if (!cur) {
    out.reason = fmt::format("no stationary circle: no steady state found at the low mean belt speed {} m/s", W);
    finish_counts();
    return out;
  }

  // 2. Continuation in the mean belt speed W (secant predictor; steps limited to 1 deg of side-slip
  //    change so that the fold of V(W) is resolved) until the CoG speed brackets the requested one.
  //    The friction limit ends the ordinary circles: the first maximum of V(W) (a fold), or, where
  //    V(W) keeps rising, the side-slip growing by more than max_side_slip_growth_deg from the slow
  //    circle's: beyond either the belts spin and the hull drifts sideways.
  std::optional<Point> prev, prev2;
  const double direction = cur->speed < V ? 1.0 : -1.0;
  double dW = direction * 0.25 * W;
  const double W_cap = 20.0 * V + 10.0;  // belts far faster than the hull: friction long exhausted
  const double max_slip_change = 1.0 * std::numbers::pi / 180.0;
  auto slip = [](const Point& q) { return std::atan2(q.y(1), q.y(0)); };
  const double slip0 = slip(*cur), drift_slip = max_side_slip_growth_deg * std::numbers::pi / 180.0;
  auto drifting = [&](const Point& q) { return std::abs(slip(q) - slip0) > drift_slip; };
  bool bracketed = (cur->speed - V) * direction >= 0.0, fold = false, ended = false, drift = false;
  std::string stop;
  while (!bracketed) {
    const double W_next = cur->W + dW;
    if (std::abs(W_next) > W_cap || W_next <= 0.0) {
      stop = fmt::format("the belts reached a mean speed of {:.3g} m/s", cur->W);
      break;
    }
    Vec guess = cur->y;
    if (prev) guess += (cur->y - prev->y) * ((W_next - cur->W) / (cur->W - prev->W));
    int its = 0;
    auto next = solve_fixed_belts(p, guess, W_next, its);
    if (!next) next = solve_fixed_belts(p, cur->y, W_next, its);
    out.iterations += its;
    const bool too_far = next && std::abs(slip(*next) - slip(*cur)) > max_slip_change;
    if (!next || too_far) {
      dW *= 0.5;
      if (std::abs(dW) < 1e-7 * std::abs(cur->W)) {
        stop = fmt::format("the steady state at prescribed belt speeds ends at a mean belt speed of {:.6g} m/s", cur->W);
        ended = true;
        break;
      }
      continue;
    }
    prev2 = prev;
    prev = cur;
    cur = next;
    if ((cur->speed - prev->speed) * direction < 0.0) {
      fold = true;
      break;
    }
    if (drifting(*cur) && (cur->speed - V) * direction < 0.0) {
      drift = true;
      break;
    }
    bracketed = (cur->speed - V) * direction >= 0.0;
    if (its <= 4 && std::abs(slip(*cur) - slip(*prev)) < 0.25 * max_slip_change) dW *= 1.5;
    dW = direction * std::min(std::abs(dW), 0.5 * cur->W);
  }

  auto drift_reason = [&](const Point& top) {
    const double a = top.speed * std::abs(top.y(2));
    return fmt::format(
        "beyond the friction limit: at the speed ratio {:.4g} stationary circles end at a CoG speed of about {:.4g} m/s "
        "(lateral acceleration {:.3g} m/s^2 = {:.2f} mu g): beyond, the side-slip grows by more than {:.3g} deg from "
        "the slow circle's - the belts spin and the hull drifts sideways (a spin-out) - so {:.4g} m/s is out of reach",
        speed_ratio, top.speed, a, a / mu_g, max_side_slip_growth_deg, V);
  };
  if (!bracketed) {
    finish_counts();
    if (direction < 0.0) {
      out.reason = fmt::format("no stationary circle: the CoG speed does not fall to {:.4g} m/s ({})", V, stop);
      return out;
    }
    if (ended) {
      out.max_speed_mps = std::max(cur->speed, prev ? prev->speed : 0.0);
      out.reason = fmt::format("no stationary circle: {}, where the CoG speed is {:.4g} m/s, below the requested {:.4g} m/s",
                               stop, cur->speed, V);
      return out;
    }
    // The highest speed: the vertex of the parabola through the last three points (V(W) near its
    // maximum), else the last point.
    Point top = prev ? *prev : *cur;  // with a drift: the last point before it
    if (fold && prev2) {
      const double w0 = prev2->W, w1 = prev->W, w2 = cur->W, s0 = prev2->speed, s1 = prev->speed, s2 = cur->speed;
      const double d01 = (s1 - s0) / (w1 - w0), d12 = (s2 - s1) / (w2 - w1), c = (d12 - d01) / (w2 - w0);
      if (c < 0.0) {
        const double wv = std::clamp(0.5 * (w0 + w1) - d01 / (2.0 * c), w0, w2);
        int its = 0;
        if (auto t = solve_fixed_belts(p, prev->y, wv, its); t && t->speed > top.speed) top = *t;
        out.iterations += its;
        out.evaluations = p.evaluations;
      }
    } else if (!fold && !drift && cur->speed > top.speed) {
      top = *cur;
    }
    out.max_speed_mps = top.speed;
    out.max_speed_lateral_acceleration_mps2 = top.speed * std::abs(top.y(2));
    const double a = out.max_speed_lateral_acceleration_mps2;
    out.status = StationaryStatus::BeyondFrictionLimit;
    if (fold)
      out.reason = fmt::format(
          "beyond the friction limit: at the speed ratio {:.4g} stationary circles exist up to a CoG speed of "
          "{:.4g} m/s (radius {:.3g} m, side-slip {:.3g} deg), where the lateral acceleration {:.3g} m/s^2 = {:.2f} mu g "
          "has used up the friction (mu g = {:.3g} m/s^2); faster belts only make the hull slide sideways, so "
          "{:.4g} m/s is out of reach",
          speed_ratio, top.speed, top.speed / std::abs(top.y(2)), slip(top) * 180.0 / std::numbers::pi, a, a / mu_g,
          mu_g, V);
    else if (drift)
      out.reason = drift_reason(top);
    else
      out.reason = fmt::format(
          "beyond the friction limit: at the speed ratio {:.4g} the CoG speed stays below {:.4g} m/s (lateral "
          "acceleration {:.3g} m/s^2, mu g = {:.3g} m/s^2), {:.4g} m/s is out of reach ({})",
          speed_ratio, top.speed, a, mu_g, V, stop);
    return out;
  }
  out.max_speed_mps = cur->speed;
  out.max_speed_lateral_acceleration_mps2 = cur->speed * std::abs(cur->y(2));

  // 3. Newton on the full system (u, v, r, W): zero hull accelerations and |(u, v)| = V, from the
  //    interpolation between the bracketing states.
  const int n = p.hull_size();
  Vec x(n + 1);
  if (prev && std::abs(cur->speed - prev->speed) > 0.0) {
    const double t = (V - prev->speed) / (cur->speed - prev->speed);
    x.head(n) = prev->y + t * (cur->y - prev->y);
    x(n) = prev->W + t * (cur->W - prev->W);
  } else {
    x.head(n) = cur->y * (V / cur->speed);
    x(n) = cur->W * (V / cur->speed);
  }
  auto full = [&](const Vec& z) {
    Vec f(n + 1);
    f.head(n) = p.hull_residual(z.head(n), z(n));
    f(n) = (cog_speed(z.head(n)) - V) / V;
    return f;
  };
  Vec scale(n + 1);
  scale.head(n) = p.hull_scale(x(n));
  scale(n) = std::max(std::abs(x(n)), 0.05);
  const auto nr = newton(full, x, scale);
  out.iterations += nr.iterations;
  if (!nr.converged) {
    // Fall back to bisection in W between the bracketing points, each a fixed-belt solve.
    Point lo = prev ? *prev : *cur, hi = *cur;
    bool ok = prev.has_value();
    for (int it = 0; ok && it < 200 && std::abs(hi.speed - V) > 1e-13 * V; ++it) {
      const double Wm = 0.5 * (lo.W + hi.W);
      auto mid = solve_fixed_belts(p, 0.5 * (lo.y + hi.y), Wm, out.iterations);
      if (!mid) {
        ok = false;
        break;
      }
      ((mid->speed - V) * direction < 0.0 ? lo : hi) = *mid;
      if (std::abs(hi.W - lo.W) < 1e-15 * hi.W) break;
    }
    if (!ok) {
      finish_counts();
      out.reason = fmt::format("no stationary circle: the Newton solution at {:.4g} m/s did not converge", V);
      return out;
    }
    x.head(n) = hi.y;
    x(n) = hi.W;
  }
  out.residual = full(x).lpNorm<Eigen::Infinity>();
  if (const Point sol{x.head(n), x(n), V}; drifting(sol)) {
    const Point& top = prev && !drifting(*prev) ? *prev : sol;
    out.status = StationaryStatus::BeyondFrictionLimit;
    out.max_speed_mps = top.speed;
    out.max_speed_lateral_acceleration_mps2 = top.speed * std::abs(top.y(2));
    out.reason = drift_reason(top);
    finish_counts();
    return out;
  }

  // 4. The circle, its forces and its stability.
  const double Wsol = x(n);
  out.hull = p.state(x.head(n));
  const auto& h = out.hull;
  const auto belts = p.belts(Wsol);
  out.belt_inner_mps = left_inner ? belts.left : belts.right;
  out.belt_outer_mps = left_inner ? belts.right : belts.left;
  out.speed_mps = std::hypot(h.u_mps, h.v_mps);
  out.yaw_rate_radps = h.yaw_rate_radps;
  out.radius_m = std::abs(h.yaw_rate_radps) > 0.0 ? out.speed_mps / std::abs(h.yaw_rate_radps)
                                                  : std::numeric_limits<double>::max();
  out.side_slip_rad = std::atan2(h.v_mps, h.u_mps);
  out.lateral_acceleration_mps2 = out.speed_mps * h.yaw_rate_radps;
  const auto f = drive_forces(p.eval(h, Wsol));
  out.force_inner_N = left_inner ? f.left : f.right;
  out.force_outer_N = left_inner ? f.right : f.left;

  const Mat J = ode_jacobian(p, h, Wsol);
  finish_counts();
  if (!J.allFinite()) {
    out.status = StationaryStatus::Unstable;
    out.reason = "unstable: the linearised hull equations are not finite at the circle";
    return out;
  }
  const Eigen::EigenSolver<Mat> es(J, false);
  out.largest_eigenvalue_real_per_s = -std::numeric_limits<double>::max();
  for (Eigen::Index k = 0; k < es.eigenvalues().size(); ++k) {
    out.eigenvalues.push_back(es.eigenvalues()(k));
    out.largest_eigenvalue_real_per_s = std::max(out.largest_eigenvalue_real_per_s, es.eigenvalues()(k).real());
  }
  if (out.largest_eigenvalue_real_per_s < 0.0) {
    out.status = StationaryStatus::Stable;
  } else {
    out.status = StationaryStatus::Unstable;
    out.reason = fmt::format(
        "unstable: the stationary circle at {:.4g} m/s exists, but the linearised hull motion has an eigenvalue with "
        "real part {:.3g} 1/s >= 0, so a disturbed vehicle leaves it",
        V, out.largest_eigenvalue_real_per_s);
  }
  return out;
}

}  // namespace trackdyn::dynamics
