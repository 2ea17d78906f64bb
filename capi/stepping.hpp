#pragma once
// How the C interface and the FMU step a prepared scenario: the one place that decides it.
#include <memory>
#include <string>

#include "trackdyn/core/variables.hpp"

#include "trackdyn/scenarios/registry.hpp"
#include "trackdyn/solver/simulator.hpp"

namespace trackdyn::capi {

// A simulator of `prep`'s model with its integrator options, initialised at t0. The verdict is judged on
// the scenario's output grid, as by `trackdyn run`, whatever steps the caller takes; the grid's samples
// themselves are not kept (one output that follows from the state is read).
inline std::unique_ptr<sim::Simulator> start_stepping(const analysis::PreparedScenario& prep, double t0 = 0.0) {
  auto s = std::make_unique<sim::Simulator>(*prep.model, prep.setup.integrator);
  s->set_sampling(prep.setup.output_interval_s, [](const sim::Sample&) {}, {0});
  s->initialize(t0);
  return s;
}

}  // namespace trackdyn::capi

namespace trackdyn::capi {

// The FMU's variables (docs/cosimulation.md): value references 0 .. nu-1 are the model's inputs in
// declared order, nu .. nu+ny-1 its outputs; their FMI names are "inputs.<name>" and "outputs.<name>"
// (the same name may be an input and an output, e.g. a Cletrac engine torque).
inline std::string fmu_variable_name(bool input, const Variable& v) { return (input ? "inputs." : "outputs.") + v.name; }
// Files in the FMU's resources/ folder: the resolved scenario (with the files it names beside it) and the
// GUID the modelDescription.xml carries.
inline constexpr const char* kFmuScenarioFile = "scenario.yaml";
inline constexpr const char* kFmuGuidFile = "guid.txt";

}  // namespace trackdyn::capi
