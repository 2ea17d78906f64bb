#pragma once
// How the C interface and the FMU step a prepared scenario: the one place that decides it.
#include <cmath>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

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

// One parameter of the FMU: a number of the resolved scenario (its own fields and those of the files it
// names) that an override (`--set PATH=VALUE`) may address. Its FMI name is "parameters.<path>", its value
// reference nu + ny + k (after the inputs and outputs), its start value the scenario's value.
struct FmuParameter {
  std::string path, unit, doc;
  double start = 0.0;
};
inline std::string fmu_parameter_name(const FmuParameter& p) { return "parameters." + p.path; }

// The number at override path `path` in a PreparedScenario::inputs_json: "vehicle.mass_kg" is the vehicle
// file's (every top-level group but the scenario's own: vehicle, terrain, soil), anything else the scenario's.
inline std::optional<double> resolved_number(const nlohmann::json& inputs, const std::string& path) {
  const auto dot = path.find('.');
  const std::string head = path.substr(0, dot);
  const bool file = dot != std::string::npos && head != "scenario" && inputs.contains(head) && inputs[head].is_object();
  const nlohmann::json* at = file ? &inputs[head] : inputs.contains("scenario") ? &inputs["scenario"] : nullptr;
  std::string rest = file ? path.substr(dot + 1) : path;
  while (at && !rest.empty()) {
    const auto d = rest.find('.');
    const std::string key = rest.substr(0, d);
    at = at->is_object() && at->contains(key) ? &(*at)[key] : nullptr;
    rest = d == std::string::npos ? std::string() : rest.substr(d + 1);
  }
  if (!at || !at->is_number()) return std::nullopt;
  const double v = at->get<double>();
  return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

// The FMU's parameters: every override path of the scenario's model whose type is a number and that has a
// value in the resolved scenario (the chosen contact model's group, not the others'), in schema order.
inline std::vector<FmuParameter> fmu_parameters(const analysis::PreparedScenario& prep) {
  std::vector<FmuParameter> out;
  if (prep.inputs_json.empty()) return out;
  const auto inputs = nlohmann::json::parse(prep.inputs_json);
  for (const auto& row : analysis::model_entry(prep.setup.model).describe_overrides()) {
    if (row.type != "number") continue;
    if (const auto v = resolved_number(inputs, row.path)) out.push_back({row.path, row.unit, row.doc, *v});
  }
  return out;
}

}  // namespace trackdyn::capi
