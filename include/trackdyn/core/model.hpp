#pragma once
// The one interface every transient model implements (planar vehicle, soft-terrain ride model, ...).
// In the spirit of MuJoCo's mjModel/mjData and Drake's System/Context:
//  * a `Model` is immutable once built: parameters, declared states/inputs/outputs, equations;
//  * everything that changes during a run lives outside it: the continuous state vector x and the
//    discrete mode (owned by the integrator, see sim::Simulator), and a model-specific `ModelData`
//    (inputs set from outside, memory such as soil compaction, scratch buffers).
//
// Contract (what sim::Simulator relies on):
//  * derivatives(), event_functions(), outputs() must not change memory in ModelData: they are called
//    on trial states that may be rejected. Scratch buffers may be used.
//  * after_step() is called once per *accepted* step (and after every event/breakpoint restart) with the
//    accepted state: the only place memory may change.
//  * within one mode, derivatives() is smooth in (t, x); the discontinuities are the events (a g_k
//    falling from > 0 to <= 0, located by the integrator) and breakpoints() (times where an input jumps).
//  * handle_event() / resolve_mode() may switch the mode and project the state (a locking drum is set
//    to exactly zero speed); resolve_mode() is idempotent.
//  * monitor() is called at every accepted step and output instant; it records a physical verdict
//    (spin-out, tip-over). A verdict marked `terminal` (the model cannot go on: the vehicle tips over)
//    ends the run at the accepted step or event where it was set; any other verdict never stops it.
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "trackdyn/core/variables.hpp"

namespace trackdyn::sim {

// What handle_event() / resolve_mode() did; `what` is shown in event lists ("brake locked").
struct ModeChange {
  bool changed = false;
  int from = 0, to = 0;
  std::string what;
};

// The physical verdict of a run, kept by monitor().
struct Verdict {
  bool unstable = false;
  double since_s = -1.0;       // first time a limit was exceeded, -1 if never
  std::string reason;          // "CoG side-slip exceeded 30 deg", ...
  double indicator_max = 0.0;  // the monitored quantity's largest value (e.g. side-slip in deg)
  std::string indicator;       // its name and unit, e.g. "max_side_slip_deg"
  bool terminal = false;       // with unstable: the model cannot go on (a track lifted off, the vehicle
                               // tips); the Simulator ends the run at the accepted step or event of it
};

// A time scale of the model's equations and the parameters that set it, for messages that must let a
// user find a unit slip: {2.4e-5, "suspension_stiffness_N_per_m = 1e+11 N/m on road_wheel_mass_kg = 150 kg
// (wheel hop)"}. `seconds` is 1 / |eigenvalue| (for an oscillation 1 / its angular frequency).
struct TimeScale {
  double seconds = 0.0;
  std::string origin;
};

// A table of model memory that a run leaves behind (e.g. the rut map of a soft-soil run: every pressed
// node of the terrain memory), declared by the model like its outputs: the columns are the one list the
// CSV header, the Python arrays and the docs' column dictionary are made from.
struct MemoryMapInfo {
  std::string name;  // file stem, e.g. "rut_map"
  std::string doc;   // one line: what a row is
  VariableList columns;
  std::size_t max_rows = 0;  // no run gives more rows (its memory budget): bounds output sizes up front
  std::string budget;        // the parameter that sets max_rows, for messages ("... = 4096 tiles of ...")
};

// Mutable per-run data besides the integrated state. Models derive their own (memory, scratch).
class ModelData {
 public:
  virtual ~ModelData() = default;
  // Values of the declared inputs; NaN means "not set: use the model's own schedule".
  std::vector<double> inputs;
};

class Model {
 public:
  virtual ~Model() = default;

  // Registry name: "planar", "ride", ...
  virtual std::string_view name() const = 0;
  // Declared continuous states (x), in order; slices of this list are the model's parts.
  virtual const VariableList& state_variables() const = 0;
  // Declared outputs (one value each per output instant), in order.
  virtual const VariableList& output_variables() const = 0;
  // Declared inputs that can be changed between steps from outside (NaN = model's own schedule).
  virtual const VariableList& input_variables() const;
  // The values the model's own schedules give its inputs at t (u.size() == input_variables().size();
  // NaN where it has none): what an input not set from outside acts with. Default: NaN.
  virtual void scheduled_inputs(double t, std::span<double> u) const;
  // Number of event functions (constant for a model).
  virtual std::size_t event_count() const { return 0; }

  // Fresh data for one run (inputs sized and NaN).
  virtual std::unique_ptr<ModelData> make_data() const;
  // Initial state (size state_variables().size()) and provisional mode (resolve_mode follows at t0).
  virtual void initial_state(ModelData& data, std::span<double> x, int& mode) const = 0;
  // dx/dt at (t, x) in `mode`.
  virtual void derivatives(double t, std::span<const double> x, int mode, ModelData& data,
                           std::span<double> dxdt) const = 0;
  // Event functions, g.size() == event_count(); event k fires when g_k falls from > 0 to <= 0.
  virtual void event_functions(double t, std::span<const double> x, int mode, ModelData& data,
                               std::span<double> g) const;
  // Applies event k located at t (state at the crossing).
  virtual ModeChange handle_event(std::size_t k, double t, std::span<double> x, int& mode, ModelData& data) const;
  // Makes the mode consistent with (t, x): at the start and after every breakpoint or input change.
  virtual ModeChange resolve_mode(double t, std::span<double> x, int& mode, ModelData& data) const;
  // Times where an input jumps or kinks, increasing.
  virtual std::vector<double> breakpoints() const { return {}; }
  // Called once per accepted step: the only place where memory in `data` may change.
  virtual void after_step(double /*t*/, std::span<const double> /*x*/, int /*mode*/, ModelData& /*data*/) const {}
  // Output values (size output_variables().size()) at (t, x).
  virtual void outputs(double t, std::span<const double> x, int mode, ModelData& data, std::span<double> y) const = 0;
  // The same for a caller that reads only `columns` (indices into output_variables()): writes at least
  // those entries of y, with the values outputs() gives; the other entries are left as they are.
  // Default: outputs(). A model overrides it to skip work the columns do not need (e.g. outputs that
  // follow from the state alone need no force evaluation).
  virtual void selected_outputs(double t, std::span<const double> x, int mode, ModelData& data,
                                std::span<const std::size_t> columns, std::span<double> y) const;
  // Physical verdict (spin-out, ...), updated at accepted steps and output instants.
  virtual void monitor(double /*t*/, std::span<const double> /*x*/, int /*mode*/, ModelData& /*data*/,
                       Verdict& /*verdict*/) const {}
  // Readable name of a discrete mode (outputs with unit "mode" are written with it).
  virtual std::string_view mode_name(int mode) const;
  // A one-line description of the state for failure messages ("u 3.2 m/s, r 0.4 rad/s, ...").
  virtual std::string describe_state(std::span<const double> x, int mode) const;
  // The time scales the model knows from its parameters (any order; empty: none known). The integrator
  // layer checks a fixed step against the fastest and names it when a run is too stiff or too costly.
  virtual std::vector<TimeScale> time_scales() const { return {}; }
  // The memory maps the model declares (empty: none), and the rows of map k held in `data` (row by row,
  // memory_maps()[k].columns.size() values each, at most max_rows rows). Default: none.
  virtual std::vector<MemoryMapInfo> memory_maps() const { return {}; }
  virtual std::vector<double> memory_map(std::size_t /*k*/, const ModelData& /*data*/) const { return {}; }

 protected:
  Model() = default;
  Model(const Model&) = default;
  Model& operator=(const Model&) = default;
};

}  // namespace trackdyn::sim
