#include "trackdyn/dynamics/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <numbers>
#include <span>

namespace trackdyn::dynamics {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;

const char* to_string(SimStatus s) {
  switch (s) {
    case SimStatus::Completed: return "completed";
    case SimStatus::Unstable: return "unstable";
    case SimStatus::IntegratorFailed: return "integrator_failed";
  }
  return "unknown";
}

namespace {
HullState unpack(const State& y) { return {y[0], y[1], y[2], y[3], y[4], y[5], y[6], y[7], y[8], y[9], y[10], y[11]}; }

void pack(const HullState& h, State& y) {
  const double v[kHullStates] = {h.x_m, h.y_m, h.heading_rad, h.u_mps, h.v_mps, h.yaw_rate_radps,
                                 h.heave_m, h.heave_rate_mps, h.roll_rad, h.roll_rate_radps, h.pitch_rad, h.pitch_rate_radps};
  std::copy(v, v + kHullStates, y.begin());
}

// The whole vehicle (hull + drive) for one frozen drive mode.
struct System {
  const PlanarVehicle* m;
  const driveline::DriveModel* d;
  int mode = 0;
  long* rhs = nullptr;

  driveline::StateRef drive_ref(const State& y) const {
    return {std::span<const double>(y).subspan(kHullStates), mode};
  }
  HullEvaluation evaluate(const State& y, double t, contact::WheelForce* wl = nullptr,
                          contact::WheelForce* wr = nullptr) const {
    return evaluate_hull(*m, unpack(y), d->belt_speeds(t, drive_ref(y)), wl, wr);
  }
  void operator()(const State& y, State& dy, double t) const {
    ++*rhs;
    const HullEvaluation e = evaluate(y, t);
    const double c = std::cos(y[2]), s = std::sin(y[2]);
    dy[0] = y[3] * c - y[4] * s;
    dy[1] = y[3] * s + y[4] * c;
    dy[2] = y[5];
    dy[3] = e.du_dt;
    dy[4] = e.dv_dt;
    dy[5] = e.yaw_acceleration_radps2;
    dy[6] = y[7];  // suspension states: all zero without the suspension option
    dy[7] = e.heave_acceleration_mps2;
    dy[8] = y[9];
    dy[9] = e.roll_acceleration_radps2;
    dy[10] = y[11];
    dy[11] = e.pitch_acceleration_radps2;
    d->derivatives(t, drive_ref(y), drive_forces(e), std::span<double>(dy).subspan(kHullStates));
  }
  std::vector<double> events(const State& y, double t) const {
    std::vector<double> g(d->event_count());
    if (!g.empty()) d->event_functions(t, drive_ref(y), drive_forces(evaluate(y, t)), g);
    return g;
  }
};

// First event k with g_prev[k] > 0 >= g_new[k], or -1.
int crossed(const std::vector<double>& a, const std::vector<double>& b) {
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k] > 0.0 && b[k] <= 0.0) return static_cast<int>(k);
  return -1;
}

bool finite(const State& y) {
  return std::all_of(y.begin(), y.end(), [](double v) { return std::isfinite(v); });
}

class Runner {
 public:
  Runner(const PlanarVehicle& m, const driveline::DriveModel& d, const SimulationOptions& o, const SampleObserver& obs,
         const ProgressObserver& prog)
      : m_(m), d_(d), o_(o), obs_(obs), prog_(prog), wl_(m.track.wheel_x_m.size()), wr_(m.track.wheel_x_m.size()) {
    sys_.m = &m;
    sys_.d = &d;
    sys_.rhs = &res_.rhs_evaluations;
    for (double b : d.breakpoints())
      if (b > 0.0 && b < o.duration_s) breakpoints_.push_back(b);
  }

  SimulationResult run() {
    State y(kHullStates + d_.state_size());
    pack(o_.initial, y);
    const auto ds = d_.initial_state(o_.initial.u_mps);
    std::copy(ds.x.begin(), ds.x.end(), y.begin() + kHullStates);
    int mode = ds.mode;
    double t = 0.0;
    resolve(t, y, mode);
    emit(t, y, mode);
    next_sample_k_ = 1;
    try {
      if (o_.integrator.method == IntegrationMethod::Dopri5) run_dopri(t, y, mode);
      else run_rk4(t, y, mode);
    } catch (const std::exception& e) {  // odeint step-size control giving up, or similar
      fail(t, y, mode, fmt::format("integrator failed at t = {:.6g} s: {}", t, e.what()));
    }
    if (res_.status != SimStatus::IntegratorFailed) {
      res_.t_end = t;
      emit(t, y, mode);
      if (res_.unstable_since_s >= 0) {
        res_.status = SimStatus::Unstable;
        res_.message = fmt::format("unstable: CoG side-slip exceeded {:g} deg at t = {:.3f} s (max {:.1f} deg)",
                                   o_.stability.max_side_slip_deg, res_.unstable_since_s,
                                   res_.max_side_slip_rad * 180.0 / std::numbers::pi);
      }
    }
    res_.final_hull = unpack(y);
    res_.final_drive_state.assign(y.begin() + kHullStates, y.end());
    res_.final_mode = mode;
    return res_;
  }

 private:
  double next_breakpoint(double t) const {
    for (double b : breakpoints_)
      if (b > t + 1e-12) return b;
    return o_.duration_s;
  }
  double sample_time(long k) const { return static_cast<double>(k) * o_.output_interval_s; }

  void resolve(double t, State& y, int& mode) {
    sys_.mode = mode;
    const auto e = sys_.evaluate(y, t);
    std::span<double> x(y.begin() + kHullStates, y.end());
    const auto ch = d_.resolve_mode(t, x, mode, drive_forces(e));
    if (ch.changed) record(t, y, std::string(ch.what));
  }

  void record(double t, const State& y, std::string what) {
    res_.events.push_back({t, std::move(what), unpack(y), State(y.begin() + kHullStates, y.end())});
  }

  void emit(double t, const State& y, int mode) {
    check_stability(t, y);
    if (!obs_) return;
    sys_.mode = mode;
    Sample s;
    s.t = t;
    s.hull = unpack(y);
    s.eval = sys_.evaluate(y, t, wl_.data(), wr_.data());
    if (s.eval.left.regularised_wheels + s.eval.right.regularised_wheels > 0) res_.regularisation_engaged = true;
    s.drive = d_.outputs(t, sys_.drive_ref(y), drive_forces(s.eval));
    s.drive_state.assign(y.begin() + kHullStates, y.end());
    s.mode = mode;
    s.wheels_left = &wl_;
    s.wheels_right = &wr_;
    s.side_slip_rad = side_slip(y);
    obs_(s);
  }

  double side_slip(const State& y) const { return std::atan2(y[4], std::abs(y[3])); }

  void check_stability(double t, const State& y) {
    const double speed = std::hypot(y[3], y[4]);
    if (speed < o_.stability.min_speed_mps) return;
    const double b = std::abs(side_slip(y));
    res_.max_side_slip_rad = std::max(res_.max_side_slip_rad, b);
    if (b > o_.stability.max_side_slip_deg * std::numbers::pi / 180.0 && res_.unstable_since_s < 0) res_.unstable_since_s = t;
  }

  void progress(double t) {
    if (prog_ && t >= next_progress_) {
      prog_(t / o_.duration_s);
      next_progress_ = t + 0.01 * o_.duration_s;
    }
  }

  void fail(double t, const State& y, int mode, std::string why) {
    res_.status = SimStatus::IntegratorFailed;
    res_.t_end = t;
    const auto h = unpack(y);
    res_.message = fmt::format("{} (state: x {:.4g} m, y {:.4g} m, heading {:.4g} rad, u {:.4g} m/s, v {:.4g} m/s, r {:.4g} rad/s, mode {})",
                               why, h.x_m, h.y_m, h.heading_rad, h.u_mps, h.v_mps, h.yaw_rate_radps, mode);
  }

  // Samples strictly inside (t0, t1] from an interpolant.
  template <class Interp>
  void samples_until(double t1, int mode, Interp&& state_at) {
    if (!(o_.output_interval_s > 0.0)) return;
    while (sample_time(next_sample_k_) <= t1 + 1e-12 && sample_time(next_sample_k_) < o_.duration_s - 1e-12) {
      const double ts = sample_time(next_sample_k_++);
      emit(ts, state_at(ts), mode);
    }
  }

  // After a located event or a breakpoint: apply it at (t, y).
  void apply_event(int k, double t, State& y, int& mode) {
    sys_.mode = mode;
    const auto e = sys_.evaluate(y, t);
    std::span<double> x(y.begin() + kHullStates, y.end());
    const auto ch = d_.handle_event(static_cast<std::size_t>(k), t, x, mode, drive_forces(e));
    if (ch.changed) record(t, y, std::string(ch.what));
    resolve(t, y, mode);
    emit(t, y, mode);
  }

  void run_dopri(double& t, State& y, int& mode) {
    const auto& io = o_.integrator;
    auto stepper = odeint::make_dense_output(io.absolute_tolerance, io.relative_tolerance, io.max_step_s,
                                             odeint::runge_kutta_dopri5<State>());
    double dt = std::min(1e-4, io.max_step_s);
    stepper.initialize(y, t, dt);
    sys_.mode = mode;
    auto g_prev = sys_.events(y, t);
    State tmp(y.size());
    auto state_at = [&](double ts) -> const State& {
      stepper.calc_state(ts, tmp);
      return tmp;
    };
    while (t < o_.duration_s - 1e-12) {
      sys_.mode = mode;
      const auto [t0, t1] = stepper.do_step(std::ref(sys_));
      ++res_.steps;
      const double t_stop = std::min({t1, next_breakpoint(t0), o_.duration_s});
      State y_stop = state_at(t_stop);
      if (!finite(y_stop)) return fail(t0, y, mode, fmt::format("non-finite state after t = {:.6g} s", t0));
      auto g_new = sys_.events(y_stop, t_stop);
      const int k = crossed(g_prev, g_new);
      double t_cut = t_stop;
      if (k >= 0) {  // bisection on the dense output for the first crossing of g_k
        double a = t0, b = t_stop;
        for (int i = 0; i < 60 && b - a > 1e-13 * std::max(1.0, b); ++i) {
          const double mid = 0.5 * (a + b);
          (sys_.events(state_at(mid), mid)[static_cast<std::size_t>(k)] > 0.0 ? a : b) = mid;
        }
        t_cut = b;
      }
      samples_until(t_cut, mode, state_at);
      if (k >= 0) {
        y = state_at(t_cut);
        t = t_cut;
        apply_event(k, t, y, mode);
      } else if (t_stop < t1) {
        y = y_stop;
        t = t_stop;
        if (t < o_.duration_s - 1e-12) {
          resolve(t, y, mode);
          emit(t, y, mode);
        }
      } else {
        y = stepper.current_state();
        t = t1;
        g_prev = std::move(g_new);
        check_stability(t, y);
        progress(t);
        continue;
      }
      // restart after a discontinuity
      dt = std::max(1e-8, std::min(stepper.current_time_step(), io.max_step_s));
      stepper.initialize(y, t, dt);
      sys_.mode = mode;
      g_prev = sys_.events(y, t);
      progress(t);
    }
  }

  void run_rk4(double& t, State& y, int& mode) {
    odeint::runge_kutta4<State> rk;
    const double h = o_.integrator.fixed_step_s;
    State y1(y.size()), tmp(y.size());
    sys_.mode = mode;
    auto g_prev = sys_.events(y, t);
    while (t < o_.duration_s - 1e-12) {
      sys_.mode = mode;
      const double t_stop = std::min(t + h, next_breakpoint(t));
      const double step = t_stop - t;
      rk.do_step(std::ref(sys_), y, t, y1, step);
      ++res_.steps;
      if (!finite(y1)) return fail(t, y, mode, fmt::format("non-finite state after t = {:.6g} s", t));
      auto g_new = sys_.events(y1, t_stop);
      const int k = crossed(g_prev, g_new);
      if (k >= 0) {  // bisection on the step length: one RK4 step of length tau from (t, y)
        double a = 0.0, b = step;
        for (int i = 0; i < 60 && b - a > 1e-13 * std::max(1.0, t); ++i) {
          const double mid = 0.5 * (a + b);
          rk.do_step(std::ref(sys_), y, t, tmp, mid);
          (sys_.events(tmp, t + mid)[static_cast<std::size_t>(k)] > 0.0 ? a : b) = mid;
        }
        rk.do_step(std::ref(sys_), y, t, y1, b);
        t += b;
        y = y1;
        samples_until(t, mode, [&](double) -> const State& { return y; });
        apply_event(k, t, y, mode);
        g_prev = sys_.events(y, t);
      } else {
        t = t_stop;
        y = y1;
        samples_until(t, mode, [&](double) -> const State& { return y; });
        g_prev = std::move(g_new);
        if (std::binary_search(breakpoints_.begin(), breakpoints_.end(), t)) {
          resolve(t, y, mode);
          g_prev = sys_.events(y, t);
        }
      }
      check_stability(t, y);
      progress(t);
    }
  }

  const PlanarVehicle& m_;
  const driveline::DriveModel& d_;
  const SimulationOptions& o_;
  const SampleObserver& obs_;
  const ProgressObserver& prog_;
  System sys_;
  SimulationResult res_;
  std::vector<double> breakpoints_;
  std::vector<contact::WheelForce> wl_, wr_;
  long next_sample_k_ = 1;
  double next_progress_ = 0.0;
};
}  // namespace

SimulationResult simulate(const PlanarVehicle& model, const driveline::DriveModel& drive, const SimulationOptions& options,
                          const SampleObserver& on_sample, const ProgressObserver& on_progress) {
  if (!(options.duration_s > 0.0) || !std::isfinite(options.duration_s))
    throw ConfigError({}, "duration_s", fmt::format("expected a duration > 0 s, got {}", options.duration_s));
  if (options.output_interval_s < 0.0 || !std::isfinite(options.output_interval_s))
    throw ConfigError({}, "output.interval_s", "expected an interval >= 0 s");
  schema::validate(IntegratorOptions(options.integrator));
  contact::validate(model.track);
  return Runner(model, drive, options, on_sample, on_progress).run();
}

}  // namespace trackdyn::dynamics
