#pragma once
// The work of a run judged before it starts (sim::check_budget refuses on it; `trackdyn sweep` multiplies
// it by the cases), from the options and the model's size and time scales: the least number of steps
// the method must take (fixed_rk4: duration / fixed_step_s; adaptive: duration / max_step_s, and for
// dopri5 also duration / (3.3 tau) for the fastest time scale tau the model declares: its stability
// limit), the right-hand sides for them, a lower bound of the wall time (kLeastSecondsPerRhs per
// right-hand side plus kLeastSecondsPerStateRhs per state, below what any bundled model costs on one
// core) and the memory of the integrator's state (cvode: its dense n x n Jacobian). A lower bound: a run
// refused on it could not have finished within its budget.
//
// check_budget(options, model) throws ConfigError when the least steps exceed integrator.max_steps, the
// least wall time exceeds twice integrator.max_wall_time_s (the running projection's limit) or the memory
// exceeds kMaxIntegratorMemoryBytes, each with the estimate and the option that raises the budget.
#include <cstddef>
#include <string>

#include "trackdyn/solver/simulator.hpp"

namespace trackdyn::sim {

struct CostEstimate {
  std::size_t states = 0;
  double steps = 0.0, rhs = 0.0, wall_s = 0.0, memory_bytes = 0.0;
  std::string limited_by;  // what sets the least steps, in words
  std::string text() const;  // "at least 2e+06 steps (...), 1.4e+07 right-hand sides of 8 states, ..."
};
// A time scale that holds only in part of the state space (a friction law in its linear range near zero
// sliding, a relaxation at a sliding speed) says so in its origin with this marker, "(while ...)": it is
// named in messages but bounds no step (a fixed RK4 step or dopri5's stability limit), since the run may
// spend no time there (the brake turns leave the regularised range at once and run on RK4 at 0.01 s).
inline constexpr const char* kWhileMarker = " (while ";
// The fastest of the model's time scales that hold everywhere (none: seconds 0).
TimeScale fastest_bounding_time_scale(const Model& model);
inline constexpr double kLeastSecondsPerRhs = 5e-8, kLeastSecondsPerStateRhs = 2e-9;
inline constexpr double kMaxIntegratorMemoryBytes = 2e9;  // cvode's dense Jacobian beyond this is refused
CostEstimate estimate_cost(const SimulationOptions& options, const Model& model);

}  // namespace trackdyn::sim
