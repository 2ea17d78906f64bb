#include "trackdyn/models/steady/skid_steer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "trackdyn/core/roots.hpp"

namespace trackdyn::steady {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// Above this |beta| the closed forms of M' and dX'/dbeta cancel badly; use their series in 1/beta^2.
constexpr double kSeriesBeta = 8.0;

// ln(y / sinh y), accurate for all y >= 0.
double log_y_over_sinh(double y) {
  if (y < 0.1) {
    const double y2 = y * y;
    return y2 * (-1.0 / 6 + y2 * (1.0 / 180 + y2 * (-1.0 / 2835 + y2 / 37800)));
  }
  return std::log(y) - y + std::numbers::ln2 - std::log1p(-std::exp(-2.0 * y));
}
double d_log_y_over_sinh(double y) {
  if (y < 0.1) {
    const double y2 = y * y;
    return y * (-1.0 / 3 + y2 * (1.0 / 45 - 2.0 * y2 / 945));
  }
  return 1.0 / y - 1.0 / std::tanh(y);
}

// With y = asinh(1/|beta|), X' = y / sinh(y). ln(y/sinh y) is concave and decreasing in y, so
// Newton converges monotonically after its first step. `y` is the start value (<= 0: own guess).
double solve_y(double ax, double y) {
  if (!(y > 0.0)) {
    if (ax >= 0.5) {
      y = std::sqrt(6.0 * (1.0 - ax));
    } else {
      const double l = std::log(2.0 / ax);
      y = l + std::log(l);
    }
  }
  const double target = std::log(ax);
  // Quadratic convergence: once a step is below 1e-7 y, one more step reaches full precision.
  // (A tighter stopping test can stall on rounding noise.)
  for (int it = 0; it < 60; ++it) {
    const double f = log_y_over_sinh(y) - target;
    double next = y - f / d_log_y_over_sinh(y);
    if (!(next > 0.0)) next = 0.5 * y;
    const bool last = std::abs(next - y) <= 1e-7 * y;
    y = next;
    if (last) {
      y -= (log_y_over_sinh(y) - target) / d_log_y_over_sinh(y);
      break;
    }
  }
  return y;
}

// Inverse with warm start: `y_hint` is updated with the solution's y.
double slip_radius_warm(double x, double& y_hint) {
  const double ax = std::abs(x);
  if (ax == 0.0) return 0.0;
  if (ax >= 1.0) return std::copysign(kInf, x);
  if (ax < 1e-250) {  // beta*ln(2/beta) = x by fixed point: sinh(y) would overflow
    double b = ax;
    for (int i = 0; i < 8; ++i) b = ax / std::asinh(1.0 / b);
    return std::copysign(b, x);
  }
  y_hint = solve_y(ax, y_hint);
  return std::copysign(1.0 / std::sinh(y_hint), x);
}
}  // namespace

double track_force(double beta) {
  if (beta == 0.0) return 0.0;
  if (std::isinf(beta)) return std::copysign(1.0, beta);
  return beta * std::asinh(1.0 / std::abs(beta));
}

double slew_moment(double beta) {
  const double b = std::abs(beta);
  if (std::isinf(b)) return 0.0;
  if (b >= kSeriesBeta) {
    // M' = (1/b) sum_k binom(-1/2, k) b^(-2k) / (2k + 3)
    const double t2 = 1.0 / (b * b);
    double coeff = 1.0, sum = 0.0, p = 1.0;
    for (int k = 0; k < 12; ++k) {
      sum += coeff * p / (2 * k + 3);
      coeff *= -(2.0 * k + 1) / (2.0 * k + 2);
      p *= t2;
    }
    return sum / b;
  }
  if (b == 0.0) return 0.5;
  return 0.5 * (std::sqrt(1.0 + b * b) - b * b * std::asinh(1.0 / b));
}

double track_force_slope(double beta) {
  const double b = std::abs(beta);
  if (std::isinf(b)) return 0.0;
  if (b == 0.0) return kInf;
  if (b >= kSeriesBeta) {
    // sum_k binom(-1/2, k) t^(2k+1) (-2k/(2k+1)), t = 1/b
    const double t = 1.0 / b, t2 = t * t;
    double coeff = -0.5, sum = 0.0, p = t * t2;
    for (int k = 1; k < 12; ++k) {
      sum += coeff * p * (-2.0 * k / (2.0 * k + 1));
      coeff *= -(2.0 * k + 1) / (2.0 * k + 2);
      p *= t2;
    }
    return sum;
  }
  return std::asinh(1.0 / b) - 1.0 / std::sqrt(1.0 + b * b);
}

double slip_radius(double x) {
  if (!(x >= -1.0 && x <= 1.0))
    throw ConfigError({}, "track_force", fmt::format("slip_radius needs a track force X' in [-1, 1], got {}", x));
  double y = 0.0;
  return slip_radius_warm(x, y);
}

double operating_condition_limit(double c) {
  if (!(c > 0.0) || !std::isfinite(c))
    throw ConfigError({}, "geometric_ratio", fmt::format("operating_condition_limit needs a finite C/L > 0, got {}", c));
  // At the limit the outer track saturates (X'o = 1, M'o = 0): g(X) = c(2 - X) - M'(beta(X - 1)) = 0.
  // g is decreasing on [0, 1 + X'(c)] (dg/dX = beta_i - c), g(0) = 2c > 0 and g < 0 at the right end.
  double y = 0.0;
  auto g = [&](double X) {
    const double bi = slip_radius_warm(X - 1.0, y);
    return std::pair{c * (2.0 - X) - slew_moment(bi), bi - c};
  };
  const double hi = 1.0 + track_force(c);
  return newton_bracketed(g, 0.0, hi, 0.5 * hi, 1e-10).x;
}

PairSolution solve_track_pair(double c, double xe) { return solve_track_pair(c, xe, operating_condition_limit(c)); }

namespace {
// Level-ground slip radius beta0(C/L), solving C/L = M'(beta)/X'(beta), tabulated once on first use
// at C/L = 0.02 k; it seeds the two-track Newton iteration.
constexpr int kSeedCount = 151;
constexpr double kSeedStep = 0.02;
const std::array<double, kSeedCount>& level_ground_seeds() {
  static const auto table = [] {
    std::array<double, kSeedCount> t{};
    for (int k = 1; k < kSeedCount; ++k) {
      const double c = kSeedStep * k;
      double lo = 1e-12, hi = 1e6;  // M'/X' falls monotonically from inf to 0
      for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
        const double m = std::sqrt(lo * hi) > 1e-3 && hi / lo < 4 ? 0.5 * (lo + hi) : std::sqrt(lo * hi);
        (slew_moment(m) > c * track_force(m) ? lo : hi) = m;
      }
      t[static_cast<std::size_t>(k)] = 0.5 * (lo + hi);
    }
    t[0] = t[1];
    return t;
  }();
  return table;
}

double level_ground_seed(double c) {
  const auto& t = level_ground_seeds();
  const double u = std::min(c / kSeedStep, kSeedCount - 1.000001);
  const auto k = static_cast<std::size_t>(u);
  const double w = u - static_cast<double>(k);
  return (1.0 - w) * t[k] + w * t[std::min(k + 1, t.size() - 1)];
}

// Newton in (beta_o, beta_i) with analytic Jacobian. Fast for the usual case; returns false when it
// leaves the physical branch or does not converge, and the caller falls back to the bracketed solve.
bool solve_pair_newton(double c, double xe, TrackPair& t, int& iterations) {
  double bo = level_ground_seed(c), bi = -bo;
  for (int it = 1; it <= 12; ++it) {
    const double ao = std::asinh(1.0 / std::abs(bo)), ai = std::asinh(1.0 / std::abs(bi));
    const double so = std::sqrt(1.0 + bo * bo), si = std::sqrt(1.0 + bi * bi);
    const double xo = bo * ao, xi = bi * ai;
    const double mo = std::abs(bo) >= kSeriesBeta ? slew_moment(bo) : 0.5 * (so - bo * bo * ao);
    const double mi = std::abs(bi) >= kSeriesBeta ? slew_moment(bi) : 0.5 * (si - bi * bi * ai);
    const double r1 = xo + xi - xe, r2 = c * (xo - xi) - mo - mi;
    const double D = 2.0 * c + bo - bi;
    // Step in force space (dM'/dX' = -beta), mapped back through dX'/dbeta.
    const double dxo = ((bi - c) * r1 - r2) / D, dxi = -r1 - dxo;
    const double so_slope = std::abs(bo) >= kSeriesBeta ? track_force_slope(bo) : ao - 1.0 / so;
    const double si_slope = std::abs(bi) >= kSeriesBeta ? track_force_slope(bi) : ai - 1.0 / si;
    const double nbo = bo + dxo / so_slope, nbi = bi + dxi / si_slope;
    if (!std::isfinite(nbo) || !std::isfinite(nbi) || !(nbo > nbi) || std::abs(nbo) > 1e4 || std::abs(nbi) > 1e4 ||
        !(D > 0.0))
      return false;
    const bool done = std::abs(nbo - bo) <= 1e-9 * (1.0 + std::abs(bo)) && std::abs(nbi - bi) <= 1e-9 * (1.0 + std::abs(bi));
    bo = nbo;
    bi = nbi;
    if (done) {  // quadratic convergence: the step just taken brought full precision
      iterations = it;
      t.beta_outer = bo;
      t.beta_inner = bi;
      t.force_outer = track_force(bo);
      t.force_inner = track_force(bi);
      t.moment_outer = slew_moment(bo);
      t.moment_inner = slew_moment(bi);
      return true;
    }
  }
  return false;
}
}  // namespace

PairSolution solve_track_pair(double c, double xe, double limit) {
  PairSolution out;
  out.limit = limit;
  if (!(std::abs(xe) < limit) || !(limit <= 2.0)) return out;  // the limit is < 2 for every C/L
  out.steerable = true;
  if (solve_pair_newton(c, xe, out.tracks, out.iterations)) return out;
  // Robust path. The equations are symmetric under (beta_o, beta_i, X'e) -> (-beta_i, -beta_o, -X'e),
  // so solve for |X'e|, where only the outer track can saturate, with unknown s = asinh(beta_o):
  // X'o is then computed forward (accurate up to saturation) and only the inner track is inverted.
  // f(s) = c(X'o - X'i) - M'o - M'i rises with s (f' = cosh(s) X'o'(2c + beta_o - beta_i) > 0), is
  // negative where X'o = X'i and, inside the limit, positive as beta_o -> inf.
  const double a = std::abs(xe);
  double yi = 0.0, bo = 0.0, bi = 0.0;
  auto f = [&](double sv) {
    bo = std::sinh(sv);
    const double xo = track_force(bo);
    bi = slip_radius_warm(a - xo, yi);
    const double val = c * (2.0 * xo - a) - slew_moment(bo) - slew_moment(bi);
    return std::pair{val, std::cosh(sv) * track_force_slope(bo) * (2.0 * c + bo - bi)};
  };
  const double lo = std::asinh(slip_radius(0.5 * a)), hi = std::asinh(1e15);
  const double s0 = std::clamp(std::asinh(level_ground_seed(c)), lo, hi);
  const auto r = newton_bracketed(f, lo, hi, s0, 1e-12);
  f(r.x);  // leave bo, bi at the root
  out.iterations = 100 + r.iterations;  // > 100 marks the robust path in diagnostics
  auto& t = out.tracks;
  t.beta_outer = xe >= 0 ? bo : -bi;
  t.beta_inner = xe >= 0 ? bi : -bo;
  t.force_outer = track_force(t.beta_outer);
  t.force_inner = track_force(t.beta_inner);
  t.moment_outer = slew_moment(t.beta_outer);
  t.moment_inner = slew_moment(t.beta_inner);
  return out;
}

double operating_condition(double mu, double gradient_rad, double srr, double accel, double g) {
  return 2.0 / mu * (std::tan(gradient_rad) + srr + accel / (g * std::cos(gradient_rad)));
}

void SteadyCase::check(const schema::Context& ctx) const {
  if (steer_ratio.has_value() == radius_m.has_value())
    ctx.fail(steer_ratio ? "radius_m" : "steer_ratio", "give exactly one of steer_ratio and radius_m");
  if (available_power_kW && !(speed_mps > 0.0))
    ctx.fail("speed_mps", "a prescribed power needs a speed > 0 m/s");
}

const char* to_string(Status s) {
  switch (s) {
    case Status::Ok: return "ok";
    case Status::NotSteerable: return "not_steerable";
    case Status::RadiusUnreachable: return "radius_unreachable";
    case Status::PowerBeyondSteering: return "power_beyond_steering_limit";
    case Status::EnginePowerExceeded: return "engine_power_exceeded";
    case Status::NumericalFailure: return "numerical_failure";
    case Status::PhysicallyImpossible: return "physically_impossible";
  }
  return "unknown";
}

Model::Model(Vehicle vehicle, Terrain terrain) : vehicle_(std::move(vehicle)), terrain_(std::move(terrain)) {
  try {
    schema::validate(vehicle_);
  } catch (const ConfigError& e) {
    throw ConfigError(e.file(), "vehicle." + e.field(), e.problem());
  }
  try {
    schema::validate(terrain_);
  } catch (const ConfigError& e) {
    throw ConfigError(e.file(), "terrain." + e.field(), e.problem());
  }
  if (!terrain_.isotropic())
    throw ConfigError({}, "terrain.lateral_friction_coefficient",
                      "the steady-state RMCS method assumes isotropic friction (give no lateral coefficient)");
  L_ = vehicle_.semi_length_m();
  C_ = vehicle_.semi_track_m();
  c_ = C_ / L_;
  // Far outside this the method has no meaning (a track 10^3 times longer than wide, or the reverse),
  // and C/L underflows or overflows for extreme lengths.
  if (!(c_ >= 1e-3 && c_ <= 1e3))
    throw ConfigError({}, "vehicle.track.gauge_m",
                      fmt::format("expected gauge_m / contact_length_m within [0.001, 1000], got {:g} / {:g} = {:g}",
                                  vehicle_.track.gauge_m, vehicle_.track.contact_length_m, c_));
  limit_ = steady::operating_condition_limit(c_);
}

namespace {

// Everything that follows from the operating condition, at a given acceleration.
}  // namespace

SteadyResult Model::evaluate(const SteadyCase& c, double accel) const {
  SteadyResult r;
  const double theta = c.gradient_deg * std::numbers::pi / 180.0;
  const double srr = terrain_.specific_rolling_resistance;
  const double mu = terrain_.mu_longitudinal(), g = terrain_.gravity_mps2;
  r.geometric_ratio = c_;
  r.operating_condition = operating_condition(mu, theta, srr, accel, g);
  r.operating_condition_limit = limit_;
  r.speed_mps = c.speed_mps;
  r.acceleration_mps2 = accel;
  const auto pair = solve_track_pair(c_, r.operating_condition, limit_);
  if (!pair.steerable) {
    r.status = Status::NotSteerable;
    r.message = fmt::format(
        "operating condition X'e = {:.4f} is beyond the limit +-{:.4f} for C/L = {:.3f} "
        "(gradient {:g} deg, SRR {:g}, acceleration {:g} m/s^2, mu {:g})",
        r.operating_condition, limit_, c_, c.gradient_deg, srr, accel, mu);
    return r;
  }
  r.tracks = pair.tracks;
  r.iterations = pair.iterations;
  const auto& tr = pair.tracks;
  const double W = vehicle_.mass_kg * g;
  r.normal_load_per_track_N = 0.5 * W * std::cos(theta);
  const double muZ = mu * r.normal_load_per_track_N;
  const double Rs = vehicle_.track.sprocket_radius_m;
  r.force_outer_N = tr.force_outer * muZ;
  r.force_inner_N = tr.force_inner * muZ;
  r.torque_outer_Nm = r.force_outer_N * Rs;
  r.torque_inner_Nm = r.force_inner_N * Rs;

  const double L = L_, C = C_;
  if (c.steer_ratio) {
    const double n = *c.steer_ratio;
    r.steer_ratio = n;
    r.radius_m = (C * (n + 1.0) + L * (tr.beta_outer - n * tr.beta_inner)) / (n - 1.0);
  } else {
    const double R = *c.radius_m;
    const double inner = R - C + tr.beta_inner * L;
    if (!(inner > 0.0)) {
      r.status = Status::RadiusUnreachable;
      r.message = fmt::format(
          "radius {:g} m is unreachable with both sprockets turning forward: the smallest radius at this "
          "operating condition is C - beta_i L = {:.4f} m (inner sprocket stopped)",
          R, C - tr.beta_inner * L);
      return r;
    }
    r.radius_m = R;
    r.steer_ratio = (R + C + tr.beta_outer * L) / inner;
  }
  const double R = r.radius_m;
  r.yaw_rate_radps = c.speed_mps / R;
  r.sprocket_speed_outer_radps = r.yaw_rate_radps * (R + C + tr.beta_outer * L) / Rs;
  r.sprocket_speed_inner_radps = r.yaw_rate_radps * (R - C + tr.beta_inner * L) / Rs;
  r.slip_factor = 1.0 + (tr.beta_outer + tr.beta_inner) * L / (2.0 * R);
  const double po = r.torque_outer_Nm * r.sprocket_speed_outer_radps;
  const double pi = r.torque_inner_Nm * r.sprocket_speed_inner_radps;
  r.power_regenerative_W = po + pi;
  r.power_non_regenerative_W = po + std::max(0.0, pi);
  r.power_required_W = vehicle_.driveline.steering == SteeringPower::Regenerative ? r.power_regenerative_W
                                                                                   : r.power_non_regenerative_W;
  r.lateral_acceleration_mps2 = c.speed_mps * c.speed_mps / R;
  r.beyond_low_speed_validity = r.lateral_acceleration_mps2 > kLowSpeedLateralLimit_mps2;
  if (!std::isfinite(r.radius_m) || !std::isfinite(r.power_regenerative_W) || !std::isfinite(r.sprocket_speed_outer_radps)) {
    // Only reachable within rounding of the limit, where slip radius and radius of turn become infinite.
    SteadyResult lim;
    lim.status = Status::NotSteerable;
    lim.geometric_ratio = c_;
    lim.operating_condition = r.operating_condition;
    lim.operating_condition_limit = limit_;
    lim.speed_mps = c.speed_mps;
    lim.acceleration_mps2 = accel;
    lim.message = fmt::format("at the steering limit: X'e = {:.6f} equals the limit within rounding", r.operating_condition);
    return lim;
  }
  return r;
}

// The one case that needs iteration: find the acceleration at which the required power equals the
// available power. Power rises with acceleration; the bracket is the steerable range of X'e.
SteadyResult Model::solve_for_power(const SteadyCase& c) const {
  const double P = *c.available_power_kW * 1e3;
  const double theta = c.gradient_deg * std::numbers::pi / 180.0;
  const double srr = terrain_.specific_rolling_resistance;
  const double mu = terrain_.mu_longitudinal(), g = terrain_.gravity_mps2;
  // X'e(a) = (2/mu)(tan + srr) + 2a/(mu g cos): invert for the acceleration at X'e = +-limit.
  const double k = 2.0 / (mu * g * std::cos(theta));
  const double base = 2.0 / mu * (std::tan(theta) + srr);
  const double shrink = 1.0 - 1e-6;  // at the limit itself the radius is infinite
  const double a_lo = (-limit_ * shrink - base) / k, a_hi = (limit_ * shrink - base) / k;
  auto excess = [&](double a) {
    const auto r = evaluate(c, a);
    return r.ok() ? r.power_required_W - P : std::numeric_limits<double>::quiet_NaN();
  };
  const SteadyResult top = evaluate(c, a_hi);
  if (top.ok() && top.power_required_W < P) {
    SteadyResult r = top;
    r.status = Status::PowerBeyondSteering;
    r.message = fmt::format(
        "{:g} kW would accelerate the vehicle beyond the steering limit: at the limit (a = {:.3f} m/s^2) the "
        "turn needs only {:.1f} kW",
        P / 1e3, a_hi, top.power_required_W / 1e3);
    return r;
  }
  if (!top.ok()) return top;  // e.g. the radius is unreachable even at the largest acceleration
  // A prescribed radius becomes reachable as the acceleration grows (beta_i rises, so C - beta_i L
  // falls): move the lower end of the bracket up to where it is.
  double lo = a_lo;
  SteadyResult bottom = evaluate(c, lo);
  if (!bottom.ok()) {
    double hi = a_hi;
    for (int i = 0; i < 60 && hi - lo > 1e-12 * (1.0 + std::abs(hi)); ++i) {
      const double mid = 0.5 * (lo + hi);
      (evaluate(c, mid).ok() ? hi : lo) = mid;
    }
    lo = hi;
    bottom = evaluate(c, lo);
  }
  if (bottom.power_required_W > P) {  // even the least acceleration at which the turn exists needs more power
    bottom.status = Status::RadiusUnreachable;
    bottom.message = fmt::format("{:g} kW cannot hold this turn: it needs at least {:.1f} kW (at a = {:.3f} m/s^2)",
                                 P / 1e3, bottom.power_required_W / 1e3, lo);
    return bottom;
  }
  if (!(lo < a_hi)) return top;  // the bracket closed to rounding: the top end already meets the power
  boost::uintmax_t iters = 100;
  const auto [a0, a1] = boost::math::tools::toms748_solve(
      excess, lo, a_hi, bottom.power_required_W - P, top.power_required_W - P,
      boost::math::tools::eps_tolerance<double>(45), iters);
  SteadyResult r = evaluate(c, 0.5 * (a0 + a1));
  r.iterations = static_cast<int>(iters);
  return r;
}

SteadyResult Model::finish(SteadyResult r) const {
  const double numbers[] = {r.geometric_ratio, r.operating_condition, r.operating_condition_limit, r.speed_mps,
                            r.acceleration_mps2};
  const double computed[] = {r.tracks.beta_outer, r.tracks.beta_inner, r.tracks.force_outer, r.tracks.force_inner,
                             r.tracks.moment_outer, r.tracks.moment_inner, r.normal_load_per_track_N, r.force_outer_N,
                             r.force_inner_N, r.torque_outer_Nm, r.torque_inner_Nm, r.steer_ratio, r.radius_m,
                             r.yaw_rate_radps, r.sprocket_speed_outer_radps, r.sprocket_speed_inner_radps,
                             r.slip_factor, r.power_regenerative_W, r.power_non_regenerative_W, r.power_required_W,
                             r.lateral_acceleration_mps2};
  bool finite = true;
  for (double x : numbers) finite = finite && std::isfinite(x);
  if (r.ok())
    for (double x : computed) finite = finite && std::isfinite(x);
  if (!finite) {
    SteadyResult bad;
    bad.status = Status::NumericalFailure;
    bad.message = "a derived quantity is not finite (inputs at the edge of the floating-point range)";
    bad.geometric_ratio = std::isfinite(c_) ? c_ : 0.0;
    bad.operating_condition_limit = std::isfinite(limit_) ? limit_ : 0.0;
    bad.speed_mps = std::isfinite(r.speed_mps) ? r.speed_mps : 0.0;
    bad.acceleration_mps2 = std::isfinite(r.acceleration_mps2) ? r.acceleration_mps2 : 0.0;
    return bad;
  }
  // No sprocket turns faster than a turbine rotor (about 1e4 rad/s): beyond 1e5 rad/s the inputs are
  // wrong (a radius in mm given as m?), and the numbers are reported as impossible, not "ok".
  constexpr double kMaxSprocketSpeed = 1e5;  // rad/s
  const double w = std::max(std::abs(r.sprocket_speed_outer_radps), std::abs(r.sprocket_speed_inner_radps));
  if (r.ok() && w > kMaxSprocketSpeed) {
    r.status = Status::PhysicallyImpossible;
    r.message = fmt::format("a sprocket would turn at {:.3g} rad/s, beyond any vehicle (<= {:g} rad/s): check "
                            "track.sprocket_radius_m = {:g} m and the speed",
                            w, kMaxSprocketSpeed, vehicle_.track.sprocket_radius_m);
    return r;
  }
  const double engine_W = vehicle_.driveline.engine_power_kW * 1e3;
  if (r.ok() && engine_W > 0.0 && r.power_required_W > engine_W * (1.0 + 1e-12)) {
    r.status = Status::EnginePowerExceeded;
    r.message = fmt::format("the turn needs {:.1f} kW at the sprockets, more than the engine's {:g} kW "
                            "(vehicle driveline.engine_power_kW)",
                            r.power_required_W / 1e3, vehicle_.driveline.engine_power_kW);
  }
  return r;
}

SteadyResult Model::solve(const SteadyCase& c) const {
  schema::validate(c);
  return finish(c.available_power_kW ? solve_for_power(c) : evaluate(c, c.acceleration_mps2));
}

SteadyResult solve(const Vehicle& vehicle, const Terrain& terrain, const SteadyCase& c) {
  return Model(vehicle, terrain).solve(c);
}

std::vector<SteadyResult> solve_batch(const Vehicle& vehicle, const Terrain& terrain, std::span<const SteadyCase> cases) {
  return Model(vehicle, terrain).solve_batch(cases);
}

std::vector<SteadyResult> Model::solve_batch(std::span<const SteadyCase> cases) const {
  for (std::size_t i = 0; i < cases.size(); ++i) {
    try {
      schema::validate(cases[i]);
    } catch (const ConfigError& e) {
      throw ConfigError(e.file(), fmt::format("cases[{}].{}", i, e.field()), e.problem());
    }
  }
  std::vector<SteadyResult> out;
  out.reserve(cases.size());
  for (const auto& c : cases)
    out.push_back(finish(c.available_power_kW ? solve_for_power(c) : evaluate(c, c.acceleration_mps2)));
  return out;
}

}  // namespace trackdyn::steady
