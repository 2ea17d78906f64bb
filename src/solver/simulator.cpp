#include "trackdyn/solver/simulator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <boost/math/tools/toms748_solve.hpp>
#include <boost/numeric/odeint.hpp>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "stepper.hpp"
#include "trackdyn/solver/cost.hpp"
#include "trackdyn/core/error.hpp"

namespace trackdyn::sim {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;

const char* to_string(Status s) {
  switch (s) {
    case Status::Completed: return "completed";
    case Status::Unstable: return "unstable";
    case Status::IntegratorFailed: return "integrator_failed";
  }
  return "unknown";
}

namespace {
// Beyond these no vehicle part moves (the land speed record is 341 m/s; turbine rotors turn at about
// 1e4 rad/s): states in m/s or rad/s past them are reported as physically impossible.
constexpr double kMaxSpeed = 1e3;          // m/s
constexpr double kMaxAngularSpeed = 1e5;   // rad/s

bool finite(const State& y) {
  return std::all_of(y.begin(), y.end(), [](double v) { return std::isfinite(v); });
}

// The ODE right-hand side for odeint, with the mode frozen.
struct Rhs {
  const Model* model;
  ModelData* data;
  int mode = 0;
  long* count;
  void operator()(const State& x, State& dx, double t) const {
    ++*count;
    model->derivatives(t, x, mode, *data, dx);
  }
};

using Dopri = odeint::dense_output_runge_kutta<odeint::controlled_runge_kutta<odeint::runge_kutta_dopri5<State>>>;

using detail::Stepper;

class DopriStepper final : public Stepper {
 public:
  DopriStepper(const IntegratorOptions& o, Rhs& rhs)
      : d_(odeint::make_dense_output(o.absolute_tolerance, o.relative_tolerance, o.max_step_s,
                                     odeint::runge_kutta_dopri5<State>())),
        rhs_(rhs) {}
  void initialize(const State& x, double t, double dt) override { d_.initialize(x, t, dt); }
  void set_stop_time(double) override {}  // dopri5 steps over it; the loop cuts the step on the dense output
  double step() override {
    const long rhs0 = *rhs_.count;
    const double t1 = d_.do_step(std::ref(rhs_)).second;
    rejected_ += std::max(0L, (*rhs_.count - rhs0) / 6 - 1);  // 6 evaluations per try (FSAL)
    return t1;
  }
  void state_at(double t, State& out) override { d_.calc_state(t, out); }
  const State& current_state() override { return d_.current_state(); }
  double suggested_step() const override { return d_.current_time_step(); }
  long rejected_steps() const override { return rejected_; }
  const char* method() const override { return "dopri5"; }

 private:
  Dopri d_;
  Rhs& rhs_;
  long rejected_ = 0;
};

// integrator.method: auto. Dormand-Prince while its step is set by accuracy; CVODE BDF over a stretch
// where it is set by stability (stiff), and back when that ends. Stiffness test (after Hairer & Wanner,
// Solving ODEs II, IV.2, the test for DOPRI5): every kCheckEvery accepted steps the dominant eigenvalue
// rho of the Jacobian is estimated by a power iteration of difference quotients, two right-hand sides
// at the step's end in the error-weighted norm, the direction carried over from check to check. DOPRI5
// is stable for h rho up to about 3.3 on the negative real axis: h rho > kStiff at kConfirm checks in a
// row (and h below the largest step) means the step is held by stability, so CVODE takes over; in CVODE,
// h rho < kNonStiff at kConfirm checks in a row means Dormand-Prince could take that step, so it takes
// over again. The switch happens at the start of the next step, so the last step's dense output stays
// valid; a run switches at most kMaxSwitches times (then stays on CVODE).
class AutoStepper final : public Stepper {
 public:
  AutoStepper(const IntegratorOptions& o, Rhs& rhs, const Model& m, ModelData& d, std::size_t n)
      : opt_(o), rhs_(rhs), dopri_(o, rhs), model_(m), data_(d), n_(n) {}
  void initialize(const State& x, double t, double dt) override {  // a restart (event, breakpoint, input)
    if (pending_) flip();
    active()->initialize(x, t, dt);
    active()->set_stop_time(stop_);
    t_ = t;
  }
  void set_stop_time(double t_stop) override {
    stop_ = t_stop;
    active()->set_stop_time(t_stop);
  }
  double step() override {
    if (pending_) {  // switch here: the other method starts from where the last step ended
      const State x = active()->current_state();
      // CVODE starts from its own first step (its error test shrinks it if need be): a collapsed dopri5
      // step would hold it near integrator.min_step_s while its order builds up.
      const double dt = std::clamp(stiff_ ? active()->suggested_step() : std::max(active()->suggested_step(), 1e-6),
                                   opt_.min_step_s, opt_.max_step_s);
      flip();
      active()->initialize(x, t_, dt);
      active()->set_stop_time(stop_);
    }
    const double t0 = t_;
    t_ = active()->step();
    if (++steps_ % kCheckEvery == 0 && switches_ < kMaxSwitches) judge(t_ - t0);
    return t_;
  }
  void state_at(double t, State& out) override { active()->state_at(t, out); }
  const State& current_state() override { return active()->current_state(); }
  double suggested_step() const override { return stiff_ ? cvode_->suggested_step() : dopri_.suggested_step(); }
  long rejected_steps() const override { return dopri_.rejected_steps() + (cvode_ ? cvode_->rejected_steps() : 0); }
  const char* method() const override { return stiff_ ? "cvode" : "dopri5"; }
  // dopri5's step collapsed (a stiffness too strong to wait for the test): CVODE takes the next step.
  bool rescue() override {
    if (stiff_ || n_ > kMaxDenseStates || switches_ >= kMaxSwitches) return false;
    pending_ = true;
    return true;
  }

 private:
  static constexpr long kCheckEvery = 8;
  static constexpr int kConfirm = 4, kMaxSwitches = 100;
  // A step held at the stability limit is only worth a switch when it is small: below kSmall times the
  // largest step (the bundled brake turns sit near the limit at steps of a few ms and stay on dopri5).
  static constexpr double kStiff = 3.0, kNonStiff = 0.8, kSmall = 0.05;
  // CVODE here is dense (an n x n Jacobian by n right-hand sides and its LU): beyond this many states
  // (a fine shear-cell grid) it is not taken, and dopri5 goes on.
  static constexpr std::size_t kMaxDenseStates = 1000;

  Stepper* active() { return stiff_ ? cvode_.get() : static_cast<Stepper*>(&dopri_); }
  void flip() {
    pending_ = false;
    stiff_ = !stiff_;
    ++switches_;
    if (stiff_ && !cvode_) cvode_ = detail::make_cvode_stepper(opt_, model_, data_, rhs_.mode, *rhs_.count, n_);
  }

  // Dominant eigenvalue magnitude at the current point by one power-iteration step (two extra
  // right-hand sides), in the scaled variables z = y / (atol + rtol |y|).
  double spectral_radius() {
    const State& y = active()->current_state();
    w_.resize(n_);
    for (std::size_t i = 0; i < n_; ++i) w_[i] = opt_.absolute_tolerance + opt_.relative_tolerance * std::abs(y[i]);
    if (u_.size() != n_) u_.assign(n_, 1.0 / std::sqrt(static_cast<double>(n_)));
    f0_.resize(n_);
    f1_.resize(n_);
    yp_.resize(n_);
    rhs_(y, f0_, t_);
    constexpr double kSigma = 1e-3;  // perturbation in tolerance units
    for (std::size_t i = 0; i < n_; ++i) yp_[i] = y[i] + kSigma * u_[i] * w_[i];
    rhs_(yp_, f1_, t_);
    double norm = 0.0;
    for (std::size_t i = 0; i < n_; ++i) {
      const double d = (f1_[i] - f0_[i]) / w_[i];
      f1_[i] = d;
      norm += d * d;
    }
    norm = std::sqrt(norm);
    if (!(norm > 0.0) || !std::isfinite(norm)) return 0.0;
    for (std::size_t i = 0; i < n_; ++i) u_[i] = f1_[i] / norm;  // the next direction
    return norm / kSigma;
  }

  void judge(double h) {
    const double hr = h * spectral_radius();
    const bool held = stiff_ ? hr < kNonStiff : (hr > kStiff && h < kSmall * opt_.max_step_s && n_ <= kMaxDenseStates);
    streak_ = held ? streak_ + 1 : 0;
    if (streak_ >= kConfirm) {
      pending_ = true;
      streak_ = 0;
    }
  }

  const IntegratorOptions& opt_;
  Rhs& rhs_;
  DopriStepper dopri_;
  std::unique_ptr<Stepper> cvode_;
  const Model& model_;
  ModelData& data_;
  std::size_t n_;
  bool stiff_ = false, pending_ = false;
  int streak_ = 0, switches_ = 0;
  long steps_ = 0;
  double t_ = 0.0, stop_ = std::numeric_limits<double>::infinity();
  State w_, u_, f0_, f1_, yp_;
};
}  // namespace

struct Simulator::Impl {
  const Model& model;
  IntegratorOptions opt;
  std::unique_ptr<ModelData> data;
  Rhs rhs;
  // The reported (API) point and the integrator's own point; they differ when a dopri5 step reaches
  // past the requested end time (the state at the end is then interpolated on the dense output).
  double t = 0.0;
  State x;
  int mode = 0;
  double t_int = 0.0;
  State x_int;
  bool restart = true;  // the integrator must (re)start from (t, x): at the start, after events, inputs
  // A discontinuity (event k >= 0, or a breakpoint: k = -1) located inside the last dopri5 step but
  // beyond the end time asked for: applied when the run gets there, so that stopping on the way does
  // not change the integration.
  bool pending = false;
  int pending_k = -1;
  double pending_t = 0.0;
  // The last accepted step ends past the requested end time: its after-step hook and monitor wait
  // until its grid samples are out (as in one advance_to over the whole step), and are dropped if the
  // step is abandoned (an input changed inside it) or lies beyond the run's end.
  bool step_end_pending = false;
  std::unique_ptr<Stepper> stepper;
  std::vector<double> g_prev, g_new, g_tmp;
  State tmp, y_out, x_stop;
  std::vector<double> breakpoints;
  // Sampling
  double interval = 0.0;
  SampleObserver observer;
  std::vector<std::size_t> columns;  // outputs the observer reads (empty: all)
  long next_k = 1;
  ProgressObserver progress;
  double horizon = 0.0, next_progress = 0.0;
  // Result
  Status failed_status = Status::Completed;
  bool failed = false;
  std::string message;
  Verdict verdict;
  std::vector<Event> events;
  Stats stats;
  std::chrono::steady_clock::time_point wall0 = std::chrono::steady_clock::now();
  double dt_hint = 1e-4;
  double t_run0 = 0.0;  // where the run started (for the projection)
  std::vector<std::pair<std::size_t, double>> speed_limits;  // (state index, largest physical |value|)

  Impl(const Model& m, const IntegratorOptions& o, std::unique_ptr<ModelData> d)
      : model(m), opt(o), data(d ? std::move(d) : m.make_data()) {
    schema::validate(opt);
    if (data->inputs.size() != m.input_variables().size())
      throw ConfigError({}, "inputs", fmt::format("model data has {} inputs, the model declares {}", data->inputs.size(),
                                                  m.input_variables().size()));
    rhs = {&model, data.get(), 0, &stats.rhs_evaluations};
    breakpoints = m.breakpoints();
    const std::size_t n = m.state_variables().size();
    x.assign(n, 0.0);
    tmp.assign(n, 0.0);
    x_stop.assign(n, 0.0);
    y_out.assign(m.output_variables().size(), 0.0);
    g_prev.assign(m.event_count(), 0.0);
    g_new = g_tmp = g_prev;
    const auto& sv = m.state_variables();
    for (std::size_t i = 0; i < sv.size(); ++i) {
      if (sv[i].unit == "m/s") speed_limits.emplace_back(i, kMaxSpeed);
      if (sv[i].unit == "rad/s") speed_limits.emplace_back(i, kMaxAngularSpeed);
    }
  }

  void events_at(double tt, const State& xx, std::vector<double>& g) {
    if (!g.empty()) model.event_functions(tt, xx, mode, *data, g);
  }

  double next_breakpoint(double after) const {
    for (double b : breakpoints)
      if (b > after + 1e-12) return b;
    return std::numeric_limits<double>::infinity();
  }
  bool is_breakpoint(double tt) const {
    return std::any_of(breakpoints.begin(), breakpoints.end(), [&](double b) { return std::abs(b - tt) <= 1e-12; });
  }
  double sample_time(long k) const { return static_cast<double>(k) * interval; }

  void record(double tt, std::string what) { events.push_back({tt, std::move(what), x, mode}); }

  void resolve(double tt) {
    auto ch = model.resolve_mode(tt, x, mode, *data);
    if (ch.changed) record(tt, std::move(ch.what));
  }

  // The model's verdict, and one no model may contradict: a speed beyond any vehicle's (a state in m/s
  // beyond kMaxSpeed, or in rad/s beyond kMaxAngularSpeed) is physically impossible, so the run ends
  // there with that reason (before: "completed" with belts at 1.9e301 m/s).
  void judge(double tt, const State& xx) {
    model.monitor(tt, xx, mode, *data, verdict);
    if (verdict.terminal) return;
    for (const auto& [i, limit] : speed_limits) {
      if (std::abs(xx[i]) <= limit) continue;
      const auto& v = model.state_variables()[i];
      verdict.unstable = true;
      verdict.terminal = true;
      if (verdict.since_s < 0.0) verdict.since_s = tt;
      verdict.reason = fmt::format("physically impossible: {} reached {:.3g} {} at t = {:.6g} s, beyond any vehicle "
                                   "(|value| <= {:g} {}); an input far outside its plausible range (a unit slip?)",
                                   v.name, xx[i], v.unit, tt, limit, v.unit);
      return;
    }
  }

  void emit(double tt, const State& xx) {
    judge(tt, xx);
    if (!observer) return;
    if (columns.empty()) {
      model.outputs(tt, xx, mode, *data, y_out);
    } else {
      std::fill(y_out.begin(), y_out.end(), std::numeric_limits<double>::quiet_NaN());
      model.selected_outputs(tt, xx, mode, *data, columns, y_out);
    }
    observer(Sample{tt, mode, xx, y_out});
  }

  // A numerical failure: the message names the state, and (unless `why` already does) the fastest time
  // scale the model knows with the parameters that set it, so a unit slip is found from the message.
  void fail(double tt, const State& xx, const std::string& why, bool name_time_scale = true) {
    failed = true;
    t = tt;
    x = xx;
    const TimeScale fast = name_time_scale ? fastest_time_scale(model) : TimeScale{};
    message = fmt::format("{} (state at t = {:.6g} s: {}){}", why, tt, model.describe_state(xx, mode),
                          fast.seconds > 0.0 ? fmt::format("; the fastest time scale the model knows is {:.3g} s, from {}",
                                                           fast.seconds, fast.origin)
                                             : std::string());
  }

  bool guards(double tt, const State& xx) {
    if (stats.steps + stats.rejected_steps > opt.max_steps) {
      fail(tt, xx, fmt::format("step budget of {} steps exhausted at t = {:.6g} s (integrator.max_steps): the model is "
                               "too stiff for the chosen method or the run too long",
                               opt.max_steps, tt));
      return false;
    }
    if ((stats.steps & 3) == 0) {
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      if (!project(tt, xx, wall)) return false;  // hopeless: said with the projection, not just "exhausted"
      if (wall > opt.max_wall_time_s) {
        fail(tt, xx, fmt::format("wall-clock budget of {:g} s exhausted at t = {:.6g} s (integrator.max_wall_time_s)",
                                 opt.max_wall_time_s, tt));
        return false;
      }
    }
    return true;
  }

  // The running projection: from the pace so far (simulated time per wall-clock second, and the step the
  // integrator is held to), a run whose remaining work exceeds its budgets by far ends at once, with the
  // projection and the time scale that forces the step, instead of after the whole budget.
  bool project(double tt, const State& xx, double wall) {
    const double kJudgeAfter = std::min(2.0, 0.25 * opt.max_wall_time_s);  // s of wall time before the pace is judged
    constexpr double kFar = 2.0;         // "by far": the projection above this many budgets
    if (!(wall >= kJudgeAfter) || !std::isfinite(horizon) || !(tt > t_run0) || !(horizon > tt)) return true;
    const double done = (tt - t_run0) / (horizon - t_run0);
    const double wall_total = wall / done;
    const double h = (tt - t_run0) / static_cast<double>(std::max(1L, stats.steps));
    const double steps_total = static_cast<double>(stats.steps + stats.rejected_steps) / done;
    const bool too_slow = wall_total > kFar * opt.max_wall_time_s;
    const bool too_many = steps_total > kFar * static_cast<double>(opt.max_steps);
    if (!too_slow && !too_many) return true;
    const TimeScale fast = fastest_time_scale(model);
    fail(tt, xx,
         fmt::format("projected to need {:.3g} s of wall-clock time and {:.3g} steps for the {:g} s run ({:.2g} % done "
                     "after {:.3g} s, steps of {:.2g} s on average), more than {} (integrator.{}; raise it to run "
                     "anyway){}: the model is too stiff or too large for a quick answer (very small inertias, "
                     "regularisation speeds or shear moduli, many cells?)",
                     wall_total, steps_total, horizon - t_run0, 100.0 * done, wall, h,
                     too_slow ? fmt::format("the budget of {:g} s", opt.max_wall_time_s)
                              : fmt::format("the budget of {} steps", opt.max_steps),
                     too_slow ? "max_wall_time_s" : "max_steps",
                     fast.seconds > 0.0 ? fmt::format("; the fastest time scale the model knows is {:.3g} s, from {}",
                                                      fast.seconds, fast.origin)
                                        : std::string()),
         false);
    return false;
  }

  // Samples on the grid strictly inside (t, t1] and below the horizon, from an interpolant.
  template <class Interp>
  void samples_until(double t1, Interp&& state_at) {
    if (!(interval > 0.0) || !observer) return;
    while (sample_time(next_k) <= t1 + 1e-12 && sample_time(next_k) < horizon - 1e-12) {
      const double ts = sample_time(next_k++);
      emit(ts, state_at(ts));
    }
  }

  // The first event crossing in (t0, t1] on the interpolant, located by TOMS 748; -1 if none.
  template <class Interp>
  int locate(double t0, double t1, Interp&& state_at, double& t_event) {
    int first = -1;
    t_event = t1;
    for (std::size_t k = 0; k < g_prev.size(); ++k) {
      if (!(g_prev[k] > 0.0 && g_new[k] <= 0.0)) continue;
      auto g = [&](double tt) {
        events_at(tt, state_at(tt), g_tmp);
        return g_tmp[k];
      };
      double a = t0, b = t1;
      double ga = g_prev[k], gb = g_new[k];
      if (gb < 0.0) {
        std::uintmax_t iters = 100;
        const double tol = 1e-13 * std::max(1.0, std::abs(t1));
        auto r = boost::math::tools::toms748_solve(
            g, a, b, ga, gb, [tol](double lo, double hi) { return hi - lo <= tol; }, iters);
        a = r.first;
        b = r.second;
        // b must be on the crossed side (g <= 0)
        if (g(b) > 0.0) b = std::min(t1, b + tol);
      }
      if (b < t_event || first < 0) {
        t_event = b;
        first = static_cast<int>(k);
      }
    }
    return first;
  }

  void finish_step() {
    if (!step_end_pending) return;
    step_end_pending = false;
    model.after_step(t_int, x_int, mode, *data);
    judge(t_int, x_int);
  }

  void apply_event(int k, double tt) {
    auto ch = model.handle_event(static_cast<std::size_t>(k), tt, x, mode, *data);
    if (ch.changed) record(tt, std::move(ch.what));
    resolve(tt);
  }

  void start_here() {
    model.after_step(t, x, mode, *data);
    rhs.mode = mode;
    events_at(t, x, g_prev);
    x_int = x;
    t_int = t;
    if (opt.method != IntegrationMethod::FixedRk4) {
      if (!stepper) {
        if (opt.method == IntegrationMethod::Dopri5) stepper = std::make_unique<DopriStepper>(opt, rhs);
        else if (opt.method == IntegrationMethod::Auto) stepper = std::make_unique<AutoStepper>(opt, rhs, model, *data, x.size());
        else stepper = detail::make_cvode_stepper(opt, model, *data, rhs.mode, stats.rhs_evaluations, x.size());
      }
      stepper->initialize(x, t, std::clamp(dt_hint, opt.min_step_s, opt.max_step_s));
    }
    restart = false;
  }

  const char* method_name() const {
    switch (opt.method) {
      case IntegrationMethod::Auto: return stepper ? stepper->method() : "auto";
      case IntegrationMethod::Dopri5: return "dopri5";
      case IntegrationMethod::Cvode: return "cvode";
      case IntegrationMethod::FixedRk4: return "fixed_rk4";
    }
    return "?";
  }

  bool advance_adaptive(double t_end) {
    auto state_at = [&](double ts) -> const State& {  // dense output inside the last step
      stepper->state_at(ts, tmp);
      return tmp;
    };
    while (t < t_end - 1e-15) {
      if (restart) start_here();
      if (pending) {
        if (pending_t > t_end) {  // still beyond: interpolate to the end time
          samples_until(t_end, state_at);
          stepper->state_at(t_end, tmp);
          x = tmp;
          t = t_end;
          return true;
        }
        samples_until(pending_t, state_at);
        x = state_at(pending_t);
        t = pending_t;
        pending = false;
        if (pending_k >= 0) apply_event(pending_k, t);
        else resolve(t);
        if (observer && t < horizon - 1e-12) emit(t, x);
        restart = true;
        if (verdict.terminal) return true;
        report_progress(t);
        continue;
      }
      // The integrator may already be past t_end (a previous advance_to ended inside a step).
      if (t_int >= t_end - 1e-15) {
        stepper->state_at(t_end, tmp);
        samples_until(t_end, state_at);
        if (t_end >= t_int - 1e-15) finish_step();
        x = tmp;
        t = t_end;
        return true;
      }
      // Grid samples between a previous advance_to's end and the integrator's time are that step's
      // (dense output), not the next step's.
      if (t_int > t) samples_until(t_int, state_at);
      finish_step();
      if (verdict.terminal) return end_at_step();
      const double t0 = t_int;
      double t1 = t0;
      const long rejected0 = stepper->rejected_steps();
      try {
        stepper->set_stop_time(next_breakpoint(t0));
        t1 = stepper->step();
      } catch (const ConfigError&) {
        throw;  // API misuse stays an error
      } catch (const std::exception& e) {
        fail(t0, x_int, fmt::format("{} failed: {}: the model is too stiff for it here (very small inertias, "
                                    "regularisation speeds or shear moduli?)",
                                    method_name(), e.what()));
        return false;
      }
      ++stats.steps;
      stats.rejected_steps += stepper->rejected_steps() - rejected0;
      note_method(t0, stepper->method());
      dt_hint = stepper->suggested_step();
      if (!finite(stepper->current_state())) {
        fail(t0, x_int, fmt::format("non-finite state after t = {:.6g} s", t0));
        return false;
      }
      if (t1 - t0 < opt.min_step_s && t1 < t_end && !stepper->rescue()) {
        fail(t0, x_int, fmt::format("step size collapsed to {:.3g} s (< integrator.min_step_s = {:.3g} s): the model is "
                                    "too stiff for {} here (very small inertias or regularisation speeds?)",
                                    t1 - t0, opt.min_step_s, method_name()));
        return false;
      }
      if (!guards(t0, x_int)) return false;
      const double bp = next_breakpoint(t0);
      const double t_stop = std::min(t1, bp);
      const bool cut_bp = bp <= t1;  // a stepper stopping exactly at the breakpoint (cvode) also cuts
      if (cut_bp) x_stop = state_at(t_stop);
      else x_stop = stepper->current_state();  // the step's end: no interpolation needed
      events_at(t_stop, x_stop, g_new);
      double t_event = t_stop;
      const int k = locate(t0, t_stop, state_at, t_event);
      const double t_cut = k >= 0 ? t_event : t_stop;
      // Samples up to the cut, but never past the requested end.
      samples_until(std::min(t_cut, t_end), state_at);
      if (k < 0 && !cut_bp) {
        // A plain accepted step.
        x_int = stepper->current_state();
        t_int = t1;
        g_prev.swap(g_new);
        step_end_pending = true;
        if (t1 <= t_end) finish_step();  // else when its samples past t_end are out
        if (verdict.terminal) return end_at_step();
        report_progress(std::min(t_int, t_end));
        if (t1 >= t_end) {
          stepper->state_at(t_end, tmp);
          x = tmp;
          t = t_end;
          return true;
        }
        x = x_int;
        t = t_int;
        continue;
      }
      if (t_cut > t_end) {  // the discontinuity lies beyond the requested end: keep it for later
        pending = true;
        pending_k = k;
        pending_t = t_cut;
        stepper->state_at(t_end, tmp);
        x = tmp;
        t = t_end;
        return true;
      }
      x = state_at(t_cut);
      t = t_cut;
      if (k >= 0) apply_event(k, t);
      else resolve(t);
      if (observer && t < horizon - 1e-12) emit(t, x);
      restart = true;
      if (verdict.terminal) return true;  // judged at the event: the run ends here
      report_progress(t);
    }
    return true;
  }

  // A terminal verdict at the end of the last accepted step (x_int, t_int): the run ends there.
  bool end_at_step() {
    x = x_int;
    t = t_int;
    pending = false;
    return true;
  }

  bool advance_rk4(double t_end) {
    odeint::runge_kutta4<State> rk;
    const double h = opt.fixed_step_s;
    State x1(x.size());
    State x0;
    double t0 = 0;
    auto state_at = [&](double ts) -> const State& {  // one RK4 step of length ts - t0 from (t0, x0)
      if (ts <= t0) return x0;
      rk.do_step(std::ref(rhs), x0, t0, tmp, ts - t0);
      return tmp;
    };
    note_method(t, "fixed_rk4");
    while (t < t_end - 1e-15) {
      if (restart) start_here();
      t0 = t;
      x0 = x;
      const double t_stop = std::min({t + h, next_breakpoint(t), t_end});
      rk.do_step(std::ref(rhs), x0, t0, x1, t_stop - t0);
      ++stats.steps;
      if (!finite(x1)) {
        fail(t0, x0, fmt::format("non-finite state after t = {:.6g} s (fixed step {:g} s too large?)", t0, h));
        return false;
      }
      if (!guards(t0, x0)) return false;
      // A fixed step gives no error estimate; every few steps compare with two half steps, so that a
      // step far beyond the method's stability limit ends as a failure instead of "physics".
      if ((stats.steps & 3) == 1) {
        const double hh = 0.5 * (t_stop - t0);
        State& half = x_stop;  // scratch of the step check (unused otherwise in the RK4 loop)
        half.resize(x.size());
        rk.do_step(std::ref(rhs), x0, t0, half, hh);
        rk.do_step(std::ref(rhs), half, t0 + hh, tmp, hh);
        double worst = 0.0;
        for (std::size_t i = 0; i < x.size(); ++i)
          worst = std::max(worst, std::abs(tmp[i] - x1[i]) / (1.0 + std::abs(x0[i]) + std::abs(tmp[i])));
        if (!(worst < 0.5)) {
          fail(t0, x0, fmt::format("fixed step {:g} s too large for this model: one step and two half steps differ by "
                                   "{:.3g} (relative), the solution is diverging; use a smaller integrator.fixed_step_s "
                                   "or dopri5",
                                   t_stop - t0, worst));
          return false;
        }
      }
      events_at(t_stop, x1, g_new);
      double t_event = t_stop;
      const int k = locate(t0, t_stop, state_at, t_event);
      if (k >= 0) {
        const State xe = state_at(t_event);
        samples_until(t_event, state_at);
        x = xe;
        t = t_event;
        apply_event(k, t);
        if (observer && t < horizon - 1e-12) emit(t, x);
        restart = true;
        if (verdict.terminal) return true;
      } else {
        samples_until(t_stop, state_at);
        x = x1;
        t = t_stop;
        g_prev.swap(g_new);
        if (is_breakpoint(t)) {
          resolve(t);
          restart = true;
        } else {
          model.after_step(t, x, mode, *data);
        }
        judge(t, x);
        if (verdict.terminal) return true;
      }
      report_progress(t);
    }
    return true;
  }

  // The methods used and from when (auto switches between dopri5 and cvode).
  void note_method(double from, const char* name) {
    if (stats.methods.empty() || stats.methods.back().method != name) stats.methods.push_back({from, name});
  }

  void report_progress(double tt) {
    if (progress && horizon > 0.0 && tt >= next_progress) {
      progress(std::min(1.0, tt / horizon));
      next_progress = tt + 0.01 * horizon;
    }
  }
};

Simulator::Simulator(const Model& model, const IntegratorOptions& options, std::unique_ptr<ModelData> data)
    : impl_(std::make_unique<Impl>(model, options, std::move(data))) {}
Simulator::~Simulator() = default;

void Simulator::initialize(double t0) {
  auto& s = *impl_;
  int mode = 0;
  s.model.initial_state(*s.data, s.x, mode);
  initialize(t0, std::vector<double>(s.x), mode);
}

void Simulator::initialize(double t0, std::span<const double> x0, int mode) {
  auto& s = *impl_;
  if (x0.size() != s.x.size())
    throw ConfigError({}, "initial_state", fmt::format("expected {} states, got {}", s.x.size(), x0.size()));
  if (!std::isfinite(t0)) throw ConfigError({}, "t0", "expected a finite start time");
  s.t = t0;
  s.x.assign(x0.begin(), x0.end());
  if (!finite(s.x))
    throw ConfigError({}, {},
                      fmt::format("the initial state is not finite ({}): an input whose derived quantities overflow (a "
                                  "value far outside its plausible range?)",
                                  s.model.describe_state(s.x, mode)));
  s.mode = mode;
  s.failed = false;
  s.message.clear();
  s.events.clear();
  s.verdict = Verdict{};
  s.stats = Stats{};
  s.wall0 = std::chrono::steady_clock::now();
  s.t_run0 = t0;
  s.resolve(t0);
  s.restart = true;
  s.pending = false;
  s.step_end_pending = false;
  s.next_k = s.interval > 0.0 ? static_cast<long>(std::floor(t0 / s.interval + 1e-9)) + 1 : 1;
  s.emit(t0, s.x);
}

bool Simulator::advance_to(double t_end) {
  auto& s = *impl_;
  if (s.failed) return false;
  if (!std::isfinite(t_end) || (t_end < s.t - 1e-12 && !s.verdict.terminal))
    throw ConfigError({}, "t_end", fmt::format("advance_to({}) from t = {}: expected a finite time >= the current one", t_end, s.t));
  if (s.verdict.terminal) return true;  // the model could not go on: the run stays where it ended
  return s.opt.method == IntegrationMethod::FixedRk4 ? s.advance_rk4(t_end) : s.advance_adaptive(t_end);
}

void Simulator::set_sampling(double interval_s, SampleObserver observer, std::vector<std::size_t> columns) {
  if (!(interval_s >= 0.0) || !std::isfinite(interval_s))
    throw ConfigError({}, "output.interval_s", "expected an interval >= 0 s");
  for (std::size_t c : columns)
    if (c >= impl_->y_out.size())
      throw ConfigError({}, "output_columns",
                        fmt::format("output column {} of a model with {} outputs", c, impl_->y_out.size()));
  impl_->columns = std::move(columns);
  impl_->interval = interval_s;
  impl_->observer = std::move(observer);
  impl_->next_k = interval_s > 0.0 ? static_cast<long>(std::floor(impl_->t / interval_s + 1e-9)) + 1 : 1;
  if (impl_->horizon <= 0.0) impl_->horizon = std::numeric_limits<double>::infinity();
}

void Simulator::set_progress(ProgressObserver observer, double horizon_s) {
  impl_->progress = std::move(observer);
  impl_->horizon = horizon_s;
}

void Simulator::set_input(std::size_t index, double value) {
  auto& s = *impl_;
  if (index >= s.data->inputs.size())
    throw ConfigError({}, "inputs", fmt::format("input index {} out of range (the model has {})", index, s.data->inputs.size()));
  const Variable& var = s.model.input_variables()[index];
  if (std::isinf(value)) throw ConfigError({}, var.name, "expected a finite value or NaN");
  if (value < var.min || value > var.max)
    throw ConfigError({}, var.name, fmt::format("expected a value in [{:g}, {:g}] {}, got {:g}", var.min, var.max, var.unit, value));
  const double old = s.data->inputs[index];
  if (old == value || (std::isnan(old) && std::isnan(value))) return;
  s.data->inputs[index] = value;
  s.resolve(s.t);
  s.restart = true;  // the right-hand side jumps here
  s.pending = false;  // a discontinuity located with the old inputs no longer holds
  s.step_end_pending = false;  // the integrator restarts here: the step past t is abandoned
}

void Simulator::set_input(std::string_view name, double value) {
  const auto k = find_variable(impl_->model.input_variables(), name);
  if (!k) {
    std::string known;
    for (const auto& v : impl_->model.input_variables()) known += (known.empty() ? "" : ", ") + v.name;
    throw ConfigError({}, std::string(name), fmt::format("no such input of model '{}' (inputs: {})", impl_->model.name(),
                                                         known.empty() ? "none" : known));
  }
  set_input(*k, value);
}

void Simulator::emit_sample() { impl_->emit(impl_->t, impl_->x); }

double Simulator::time() const { return impl_->t; }
std::span<const double> Simulator::state() const { return impl_->x; }
int Simulator::mode() const { return impl_->mode; }
std::vector<double> Simulator::outputs() {
  auto& s = *impl_;
  std::vector<double> y(s.model.output_variables().size());
  s.model.outputs(s.t, s.x, s.mode, *s.data, y);
  return y;
}
double Simulator::output(std::string_view name) {
  const auto k = find_variable(impl_->model.output_variables(), name);
  if (!k) throw ConfigError({}, std::string(name), fmt::format("no such output of model '{}'", impl_->model.name()));
  return outputs()[*k];
}
const Model& Simulator::model() const { return impl_->model; }
ModelData& Simulator::data() { return *impl_->data; }
Status Simulator::status() const {
  if (impl_->failed) return Status::IntegratorFailed;
  return impl_->verdict.unstable ? Status::Unstable : Status::Completed;
}
const std::string& Simulator::message() const { return impl_->failed ? impl_->message : impl_->verdict.reason; }
const Verdict& Simulator::verdict() const { return impl_->verdict; }
bool Simulator::ended() const { return impl_->verdict.terminal; }
const std::vector<Event>& Simulator::events() const { return impl_->events; }
const Stats& Simulator::stats() const { return impl_->stats; }

TimeScale fastest_time_scale(const Model& model) {
  TimeScale best;
  for (auto& s : model.time_scales())
    if (s.seconds > 0.0 && (best.seconds == 0.0 || s.seconds < best.seconds)) best = std::move(s);
  return best;
}

std::string CostEstimate::text() const {
  const double mb = memory_bytes / 1e6;
  return fmt::format("at least {:.3g} steps ({}), {:.3g} right-hand sides of {} states, at least {:.3g} s of wall-clock "
                     "time, {}",
                     steps, limited_by, rhs, states, wall_s,
                     mb >= 1.0 ? fmt::format("{:.3g} MB", mb) : fmt::format("{:.3g} kB", memory_bytes / 1e3));
}

TimeScale fastest_bounding_time_scale(const Model& model) {
  TimeScale best;
  for (auto& s : model.time_scales())
    if (s.seconds > 0.0 && s.origin.find(kWhileMarker) == std::string::npos &&
        (best.seconds == 0.0 || s.seconds < best.seconds))
      best = std::move(s);
  return best;
}

CostEstimate estimate_cost(const SimulationOptions& options, const Model& model) {
  const auto& io = options.integrator;
  CostEstimate e;
  e.states = model.state_variables().size();
  const double n = static_cast<double>(e.states), T = options.duration_s;
  double rhs_per_step = 7.0;  // dopri5: 6 stages (FSAL) + the error control's share; cvode: a Newton iteration or two
  if (io.method == IntegrationMethod::FixedRk4) {
    e.steps = T / io.fixed_step_s;
    e.limited_by = fmt::format("duration_s = {:g} s / integrator.fixed_step_s = {:g} s", T, io.fixed_step_s);
    rhs_per_step = 4.0 * 1.375;  // and every fourth step the two half steps of the step check
  } else {
    e.steps = T / io.max_step_s;
    e.limited_by = fmt::format("duration_s = {:g} s / integrator.max_step_s = {:g} s", T, io.max_step_s);
    if (io.method == IntegrationMethod::Cvode) rhs_per_step = 1.5;
    // Dormand-Prince is stable for h |lambda| up to about 3.3 on the negative real axis: a time scale
    // tau holds its steps below 3.3 tau, whatever the tolerances.
    const TimeScale fast = io.method == IntegrationMethod::Dopri5 ? fastest_bounding_time_scale(model) : TimeScale{};
    constexpr double kDopriStability = 3.3;
    if (fast.seconds > 0.0 && T / (kDopriStability * fast.seconds) > e.steps) {
      e.steps = T / (kDopriStability * fast.seconds);
      e.limited_by = fmt::format("dopri5's stability limit 3.3 x {:.3g} s over duration_s = {:g} s, the fastest time "
                                 "scale from {}",
                                 fast.seconds, T, fast.origin);
    }
  }
  e.rhs = e.steps * rhs_per_step;
  e.wall_s = e.rhs * (kLeastSecondsPerRhs + kLeastSecondsPerStateRhs * n);
  // The state and the method's work vectors (about 12 vectors of n), and cvode's dense Jacobian.
  e.memory_bytes = 8.0 * 12.0 * n;
  if (io.method == IntegrationMethod::Cvode) e.memory_bytes += 8.0 * n * n;  // (the LU overwrites it)
  return e;
}

void check_budget(const SimulationOptions& options, const Model* model) {
  const auto& io = options.integrator;
  schema::validate(IntegratorOptions(io));
  if (model) {
    const CostEstimate e = estimate_cost(options, *model);
    constexpr double kFar = 2.0;  // as the running projection: beyond twice the wall-clock budget
    if (e.steps > io.max_steps && io.method != IntegrationMethod::FixedRk4)  // (fixed_rk4: named below)
      throw ConfigError({}, "integrator.max_steps",
                        fmt::format("this run needs {}, more than integrator.max_steps = {} (raise it to run anyway{})",
                                    e.text(), io.max_steps,
                                    io.method == IntegrationMethod::Dopri5 ? ", or use integrator.method: auto" : ""));
    if (e.wall_s > kFar * io.max_wall_time_s)
      throw ConfigError({}, "integrator.max_wall_time_s",
                        fmt::format("this run needs {}, more than twice integrator.max_wall_time_s = {:g} s (raise it to "
                                    "run anyway)",
                                    e.text(), io.max_wall_time_s));
    if (e.memory_bytes > kMaxIntegratorMemoryBytes)
      throw ConfigError({}, "integrator.method",
                        fmt::format("this run needs {}, more than the {:g} GB an integrator may hold (cvode's dense "
                                    "Jacobian of {} states): use integrator.method: auto or dopri5, or fewer cells",
                                    e.text(), kMaxIntegratorMemoryBytes / 1e9, e.states));
  }
  if (io.method != IntegrationMethod::FixedRk4) return;
  if (io.stop_when_unstable)  // simulate() looks at the verdict between advance_to calls, which cut fixed steps
    throw ConfigError({}, "integrator.stop_when_unstable",
                      "needs an adaptive method (dopri5 or cvode): fixed_rk4 would end a step at every check");
  const double least_steps = options.duration_s / io.fixed_step_s;
  if (least_steps > io.max_steps)
    throw ConfigError({}, "integrator.fixed_step_s",
                      fmt::format("{:g} s steps over {:g} s are {:.3g} steps, more than integrator.max_steps = {}",
                                  io.fixed_step_s, options.duration_s, least_steps, io.max_steps));
  // RK4 is stable for h |lambda| up to about 2.8 (2.83 on the imaginary axis, 2.79 on the real one):
  // a step beyond it diverges whatever the physics, so it is refused with the time scale that sets it.
  if (!model) return;
  const TimeScale fast = fastest_bounding_time_scale(*model);
  constexpr double kRk4Stability = 2.5;  // a margin below 2.8
  if (fast.seconds > 0.0 && io.fixed_step_s > kRk4Stability * fast.seconds)
    throw ConfigError({}, "integrator.fixed_step_s",
                      fmt::format("a fixed step of {:g} s is beyond RK4's stability limit for the fastest time scale of "
                                  "this model, {:.3g} s from {}: use steps below {:.2g} s, or integrator.method: "
                                  "dopri5 or cvode (they choose their steps)",
                                  io.fixed_step_s, fast.seconds, fast.origin, kRk4Stability * fast.seconds));
}

SimulationResult simulate(const Model& model, const SimulationOptions& options, const SampleObserver& on_sample,
                          const ProgressObserver& on_progress, std::unique_ptr<ModelData> data,
                          const Snapshots& snapshots, std::vector<std::size_t> output_columns) {
  if (!(options.duration_s > 0.0) || !std::isfinite(options.duration_s))
    throw ConfigError({}, "duration_s", fmt::format("expected a duration > 0 s, got {}", options.duration_s));
  check_budget(options, &model);
  double previous = 0.0;
  for (double ts : snapshots.times_s) {
    if (!(ts >= previous) || !(ts <= options.duration_s))
      throw ConfigError({}, "snapshot_times_s",
                        fmt::format("expected increasing times within [0, {:g}] s, got {:g} s", options.duration_s, ts));
    previous = ts;
  }
  Simulator sim(model, options.integrator, std::move(data));
  sim.set_progress(on_progress, options.duration_s);
  sim.set_sampling(options.output_interval_s, on_sample, std::move(output_columns));
  sim.initialize(0.0);
  bool ok = true, stopped = false;
  const bool stop = options.integrator.stop_when_unstable;
  const double every = options.output_interval_s > 0.0 ? options.output_interval_s : 1e-3 * options.duration_s;
  long k = 0;
  // With stop_when_unstable, the verdict is looked at on every output instant before t_to (every
  // 1/1000 of the run without a grid; the adaptive methods do not change their steps for that), and
  // the run ends at the first one found unstable.
  auto check_on_the_way = [&](double t_to) {
    while (stop && ok && !stopped) {
      const double tk = static_cast<double>(k + 1) * every;
      if (!(tk < t_to - 1e-12)) break;
      ++k;
      if (tk > sim.time()) ok = sim.advance_to(tk);
      stopped = ok && sim.verdict().unstable;
    }
  };
  for (double ts : snapshots.times_s) {
    check_on_the_way(ts);
    if (!ok || stopped) break;
    if (ts > sim.time() && !(ok = sim.advance_to(ts))) break;
    if (sim.ended()) break;  // the model could not go on before ts: no snapshot there
    if (snapshots.observer) snapshots.observer(Sample{ts, sim.mode(), sim.state(), {}});
  }
  check_on_the_way(options.duration_s);
  if (!stopped) {
    ok = ok && sim.advance_to(options.duration_s);
    if (ok) sim.emit_sample();
  } else if (!(options.output_interval_s > 0.0) || sim.ended()) {
    sim.emit_sample();  // the instant had no sample (no grid, or a terminal verdict between grid points)
  }
  SimulationResult r;
  r.status = sim.status();
  r.message = sim.message();
  r.t_end = sim.time();
  r.final_state.assign(sim.state().begin(), sim.state().end());
  r.final_mode = sim.mode();
  r.events = sim.events();
  r.stats = sim.stats();
  r.verdict = sim.verdict();
  if (snapshots.at_end) snapshots.at_end(sim.data());
  return r;
}

}  // namespace trackdyn::sim
