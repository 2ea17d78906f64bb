#pragma once
// The one integrator layer every transient model runs on, and its step API.
//
//   sim::Simulator s(model, integrator_options);
//   s.initialize();                       // model's initial state at t = 0, mode resolved
//   while (...) { s.set_input("left_belt_speed_mps", v); s.advance_to(s.time() + 1e-3); read s.outputs(); }
//
// `simulate()` is built on the same calls. Methods: Boost.Odeint Dormand-Prince 5(4) with error control
// and dense output, or fixed-step classical RK4 (step-size studies). Events are located by one routine
// for all methods (Boost.Math TOMS 748 on the dense output / on the RK4 step); breakpoints are hit
// exactly. Numerical failures (step collapse, non-finite state, work budget) are a status with time and
// state, never an exception; misuse of the API (bad options, unknown input name) throws ConfigError.
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "trackdyn/core/schema.hpp"
#include "trackdyn/core/model.hpp"

namespace trackdyn::sim {

enum class IntegrationMethod { Auto, Dopri5, Cvode, FixedRk4 };

struct IntegratorOptions {
  IntegrationMethod method = IntegrationMethod::Auto;
  double relative_tolerance = 1e-6;
  double absolute_tolerance = 1e-8;
  double max_step_s = 0.05;
  double fixed_step_s = 1e-3;  // FixedRk4 only
  // Guards: a run that would exceed them ends as an integrator failure with time, state and cause.
  double min_step_s = 1e-12;     // dopri5: a step collapsing below this is a failure
  int max_steps = 20000000;     // accepted + rejected steps over the whole run
  double max_wall_time_s = 20;   // wall-clock budget of one run (also judged ahead: see max_wall_time_s's doc)
  // simulate(): end the run at the first output instant at or after the model's monitor judged it
  // unstable (a spin-out map needs the verdict, not the spinning vehicle).
  bool stop_when_unstable = false;

  template <class V>
  void visit(V& v) {
    v.choice("method", method,
             {{"auto", IntegrationMethod::Auto},
              {"dopri5", IntegrationMethod::Dopri5},
              {"cvode", IntegrationMethod::Cvode},
              {"fixed_rk4", IntegrationMethod::FixedRk4}},
             {.doc = "auto: dopri5, switching to cvode over stretches where its step is held by stability (stiff) and "
                     "back; dopri5: adaptive Dormand-Prince 5(4) with dense output; cvode: SUNDIALS CVODE BDF (implicit, "
                     "for stiff runs: low sliding speeds, small regularisation speeds); fixed_rk4: classical RK4, fixed "
                     "step"});
    v.field("relative_tolerance", relative_tolerance, {.doc = "relative error per step (dopri5, cvode)", .min = 1e-14, .max = 0.1});
    v.field("absolute_tolerance", absolute_tolerance, {.doc = "absolute error per step, state units (dopri5, cvode)", .min = 1e-16, .max = 1.0});
    v.field("max_step_s", max_step_s, {.unit = "s", .doc = "largest step dopri5 or cvode may take", .min = 1e-6, .max = 10.0});
    v.field("fixed_step_s", fixed_step_s, {.unit = "s", .doc = "step of fixed_rk4", .min = 1e-6, .max = 1.0});
    v.field("min_step_s", min_step_s, {.unit = "s", .doc = "adaptive step below which the run fails (step collapse)",
                                       .min = 1e-15, .max = 1e-3});
    v.field("max_steps", max_steps, {.doc = "most integrator steps (accepted + rejected) of one run", .min = 1.0, .max = 1e9});
    v.field("max_wall_time_s", max_wall_time_s,
            {.unit = "s",
             .doc = "wall-clock budget of one run; beyond it the run fails, and after 2 s (or a quarter of this) a run "
                    "whose pace projects more than twice this (or twice max_steps) ends at once with the projection",
             .min = 0.0, .max = 86400.0, .min_open = true});
    v.field("stop_when_unstable", stop_when_unstable,
            {.doc = "end the run at the first output instant after the model's monitor judged it unstable (e.g. a "
                    "spin-out; status unstable, t_end_s that instant) instead of running to duration_s; dopri5 and "
                    "cvode only"});
  }
};

enum class Status {
  Completed,         // reached the end time; the verdict is stable
  Unstable,          // the model's monitor judged it unstable (spin-out, ...): the run reached the end time,
                     // or, with integrator.stop_when_unstable, ended at the next output instant, or, for a
                     // terminal verdict (tip-over), ended at the step where it was found
  IntegratorFailed,  // step collapse, non-finite state or work budget: time and state are in the message
};
const char* to_string(Status s);

struct Event {
  double t = 0;
  std::string what;  // "brake locked", "input changed", ...
  std::vector<double> x;
  int mode = 0;
};

// A stretch of a run integrated by one method, from `from_s` to the next stretch (or the end).
struct MethodSpan {
  double from_s = 0.0;
  std::string method;  // dopri5, cvode, fixed_rk4
};

struct Stats {
  long steps = 0, rejected_steps = 0, rhs_evaluations = 0;
  std::vector<MethodSpan> methods;  // in order; auto switches between dopri5 and cvode
};

// One output instant: time, mode, state and the declared outputs (model.output_variables() order).
struct Sample {
  double t = 0;
  int mode = 0;
  std::span<const double> x;
  std::span<const double> y;
};
using SampleObserver = std::function<void(const Sample&)>;
using ProgressObserver = std::function<void(double fraction)>;

class Simulator {
 public:
  // The model must outlive the simulator. `data` defaults to model.make_data().
  Simulator(const Model& model, const IntegratorOptions& options, std::unique_ptr<ModelData> data = nullptr);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  // Starts at t0 from the model's initial state (or x0 and mode), resolves the mode, records t0.
  void initialize(double t0 = 0.0);
  void initialize(double t0, std::span<const double> x0, int mode);
  // Integrates to t_end (>= time()). Returns false once the run has failed (then status() and
  // message() say why; time() and state() are where it failed). Output instants on the sampling grid
  // inside (time(), t_end] are passed to the observer. After a terminal verdict (ended()) it returns
  // true at once: time() and state() stay where the model could not go on.
  bool advance_to(double t_end);
  // True once the model's monitor gave a terminal verdict (e.g. the vehicle tips over).
  bool ended() const;

  // Output instants every `interval_s` (0: none on a grid) plus events; `horizon_s` bounds the grid.
  // `columns` (indices into output_variables(), empty: all) are the outputs the observer reads; the
  // samples' other entries are NaN. ConfigError for an index out of range.
  void set_sampling(double interval_s, SampleObserver observer, std::vector<std::size_t> columns = {});
  void set_progress(ProgressObserver observer, double horizon_s);
  // Changes an input from now on (NaN: back to the model's schedule); the integration restarts here.
  void set_input(std::string_view name, double value);
  void set_input(std::size_t index, double value);
  // Emits one sample at the current time (the end of a run).
  void emit_sample();

  double time() const;
  std::span<const double> state() const;
  int mode() const;
  std::vector<double> outputs();  // at the current time
  double output(std::string_view name);
  const Model& model() const;
  ModelData& data();

  Status status() const;  // Completed/Unstable from the verdict unless the integrator failed
  const std::string& message() const;
  const Verdict& verdict() const;
  const std::vector<Event>& events() const;
  const Stats& stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct SimulationOptions {
  double duration_s = 10.0;
  double output_interval_s = 0.01;  // 0: no samples except t = 0, events and the end
  IntegratorOptions integrator;
};

struct SimulationResult {
  Status status = Status::Completed;
  std::string message;
  double t_end = 0;
  std::vector<double> final_state;
  int final_mode = 0;
  std::vector<Event> events;
  Stats stats;
  Verdict verdict;
};

// Work decided before starting: throws ConfigError when a run could not finish within its budget
// (fixed-step count above integrator.max_steps) or, given the model, when a fixed step lies beyond
// RK4's stability limit for the fastest of model.time_scales() (the message names its parameters).
// simulate() calls it; front ends call it before writing.
void check_budget(const SimulationOptions& options, const Model* model = nullptr);
// The fastest of model.time_scales(), or none (seconds 0) when the model knows none.
TimeScale fastest_time_scale(const Model& model);

// States at chosen instants besides the output grid (diagnostics that need the whole state, e.g.
// cell maps): `observer` gets the state at each of `times_s` (increasing, within [0, duration_s]; its
// Sample has no outputs). The adaptive methods interpolate there without changing their steps;
// fixed_rk4 ends a step there.
// `at_end` (if set) sees the model's data where the run ended (its memory: Model::memory_map).
struct Snapshots {
  std::vector<double> times_s;
  SampleObserver observer;
  std::function<void(const ModelData&)> at_end;
};

// Runs `model` from its initial state to duration_s. Samples at t = 0, k * interval, events and the end.
// `output_columns`: the outputs on_sample reads (empty: all), as for Simulator::set_sampling.
SimulationResult simulate(const Model& model, const SimulationOptions& options, const SampleObserver& on_sample = {},
                          const ProgressObserver& on_progress = {}, std::unique_ptr<ModelData> data = nullptr,
                          const Snapshots& snapshots = {}, std::vector<std::size_t> output_columns = {});

}  // namespace trackdyn::sim
