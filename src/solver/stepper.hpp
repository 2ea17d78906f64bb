#pragma once
// Private to the sim layer: an adaptive method with dense output over its last step. The one loop in
// simulator.cpp (events, breakpoints, samples, guards) drives every implementation.
#include <cstddef>
#include <memory>
#include <vector>

#include "trackdyn/core/model.hpp"
#include "trackdyn/solver/simulator.hpp"

namespace trackdyn::sim::detail {

using State = std::vector<double>;

class Stepper {
 public:
  virtual ~Stepper() = default;
  virtual void initialize(const State& x, double t, double dt) = 0;
  // Integration must not pass t_stop (a breakpoint) in the next step; +inf when none.
  virtual void set_stop_time(double t_stop) = 0;
  // One accepted step from the current time; returns its end. Throws std::runtime_error on failure
  // (and rethrows a ConfigError raised by the model).
  virtual double step() = 0;
  virtual void state_at(double t, State& out) = 0;  // within the last step
  virtual const State& current_state() = 0;
  virtual double suggested_step() const = 0;
  // Steps rejected so far by its error control (0 where not known).
  virtual long rejected_steps() const { return 0; }
  // The method that took the last step ("dopri5", "cvode").
  virtual const char* method() const = 0;
  // The last step collapsed below integrator.min_step_s: true if another method takes the next step
  // (auto), false if the run fails.
  virtual bool rescue() { return false; }
};

// SUNDIALS CVODE (BDF) over `model` in the frozen mode `mode` (read at every right-hand side call).
std::unique_ptr<Stepper> make_cvode_stepper(const IntegratorOptions& o, const Model& m, ModelData& d, const int& mode,
                                            long& rhs_count, std::size_t n);

}  // namespace trackdyn::sim::detail
