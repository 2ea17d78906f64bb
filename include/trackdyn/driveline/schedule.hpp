#pragma once
// Time-varying scalar inputs for scenario files (engine torque, brake torque, belt speeds, ...):
// constant, step, ramp or piecewise-linear table. One schema `visit`; the unit of the value is the
// unit of the field that holds the schedule (e.g. `engine_torque_Nm`), times are in seconds.
// Equations and conventions: docs/driveline.md.
//
//   type: constant   value: 120
//   type: step       t0_s: 0.5   before: 0    after: 800      value(t) = t < t0 ? before : after
//   type: ramp       t0_s: 0     t1_s: 2      from: 0   to: 4  linear in [t0, t1], held outside
//   type: table      t_s: [0, 1, 3]           values: [0, 5, 5]  linear between points, held outside
//
// Only the fields of the chosen type may be given (check() names any other as "not used").
#include <optional>
#include <vector>

#include "trackdyn/core/schema.hpp"

namespace trackdyn::driveline {

enum class ScheduleType { Constant, Step, Ramp, Table };

struct Schedule {
  ScheduleType type = ScheduleType::Constant;
  std::optional<double> constant_value;  // YAML `value` (constant)
  std::optional<double> t0_s;            // step time / ramp start
  std::optional<double> t1_s;            // ramp end (> t0_s)
  std::optional<double> before, after;   // step: value for t < t0_s, for t >= t0_s
  std::optional<double> from, to;        // ramp: value for t <= t0_s, for t >= t1_s
  std::vector<double> t_s;               // table times, strictly increasing (>= 1 point)
  std::vector<double> values;            // table values, one per time

  template <class V>
  void visit(V& v) {
    v.choice("type", type,
             {{"constant", ScheduleType::Constant},
              {"step", ScheduleType::Step},
              {"ramp", ScheduleType::Ramp},
              {"table", ScheduleType::Table}},
             {.doc = "constant (value), step (t0_s, before, after), ramp (t0_s, t1_s, from, to) or table (t_s, values)",
              .required = true});
    v.field("value", constant_value, {.doc = "constant: the value (unit of the enclosing field)", .min = -1e12, .max = 1e12});
    v.field("t0_s", t0_s, {.unit = "s", .doc = "step: switching time (value = after from t0_s on); ramp: start time", .min = -1e7, .max = 1e7});
    v.field("t1_s", t1_s, {.unit = "s", .doc = "ramp: end time (> t0_s)", .min = -1e7, .max = 1e7});
    v.field("before", before, {.doc = "step: value for t < t0_s", .min = -1e12, .max = 1e12});
    v.field("after", after, {.doc = "step: value for t >= t0_s", .min = -1e12, .max = 1e12});
    v.field("from", from, {.doc = "ramp: value up to t0_s", .min = -1e12, .max = 1e12});
    v.field("to", to, {.doc = "ramp: value from t1_s on", .min = -1e12, .max = 1e12});
    v.field("t_s", t_s, {.unit = "s", .doc = "table: times, strictly increasing, at least one", .min = -1e7, .max = 1e7});
    v.field("values", values, {.doc = "table: values at t_s (linear in between, held outside)", .min = -1e12, .max = 1e12});
  }
  // Fields required by / foreign to the type, table size and strict monotonicity, NaN. ConfigError.
  void check(const schema::Context& ctx) const;

  // Validated constructors (throw ConfigError on bad arguments).
  static Schedule constant(double value);
  static Schedule step(double t0_s, double before, double after);
  static Schedule ramp(double t0_s, double t1_s, double from, double to);
  static Schedule table(std::vector<double> t_s, std::vector<double> values);

  // The value at time t (s). Requires a valid schedule (see check()); unset fields read as 0.
  double value(double t) const;
  // Times where the value jumps (step) or its slope jumps (ramp ends, table points), increasing.
  // An integrator should end a step exactly there.
  std::vector<double> breakpoints() const;
  // Smallest / largest value the schedule takes over all t.
  double min_value() const;
  double max_value() const;
};

// Sorted union of breakpoint lists without duplicates.
std::vector<double> merge_breakpoints(std::vector<double> a, const std::vector<double>& b);

}  // namespace trackdyn::driveline
