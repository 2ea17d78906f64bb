#pragma once
// The registries: which transient models, contact models and drives a scenario file can name.
// Adding one is one file (the model with its schema'd parameter struct) plus one line in
// src/scenarios/registry.cpp; the scenario schema, `trackdyn schema`, the docs and the Python bindings
// all read these lists. Recipe: docs/architecture.md.
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "trackdyn/contact/contact_model.hpp"
#include "trackdyn/core/schema.hpp"
#include "trackdyn/core/vehicle.hpp"
#include "trackdyn/io/document.hpp"
#include "trackdyn/core/terrain.hpp"
#include "trackdyn/solver/simulator.hpp"
#include "trackdyn/terrain/soil.hpp"

namespace trackdyn::analysis {

// ---- contact models (of the planar vehicle's tracks) ----
// The ground a contact model is built for: the terrain (friction, rolling resistance, gravity) and,
// where the scenario names one, the soil.
struct ContactGround {
  Terrain terrain = default_hard_ground();
  std::optional<soft::Soil> soil;
};
struct ContactEntry {
  std::string_view name, doc;
  std::function<std::unique_ptr<schema::ParamBlock>()> make_params;
  // Builds one track's contact model from the shared geometry, the vehicle, the ground and its own parameters.
  std::function<std::shared_ptr<const contact::ContactModel>(const contact::TrackModuleParams& geometry,
                                                             const Vehicle& vehicle, const ContactGround& ground,
                                                             const schema::ParamBlock& params)>
      build;
  bool needs_soil = false;  // the scenario must name a soil (`soil:`)
};
const std::vector<ContactEntry>& contact_models();
std::span<const schema::PolyOption> contact_options();
const ContactEntry& contact_model(std::string_view name);  // ConfigError if unknown

// ---- transient models (the scenario's `model:`) ----
// A summary statistic of one declared output over the run, for the JSON summary.
struct SummaryStat {
  enum class Kind { MaxAbs, Max, Rms, Mean, Final };
  std::string output;
  Kind kind = Kind::MaxAbs;
  double from_s = 0.0;  // only samples at t >= from_s
  std::string name() const;  // "<output>_<kind>"
};

// Common fields of every scenario file.
struct RunSetup {
  std::string name, description, model = "planar";
  double duration_s = 10.0;
  sim::IntegratorOptions integrator;
  double output_interval_s = 0.01;
  static RunSetup of(std::string name, std::string description, std::string model, const sim::SimulationOptions& o) {
    return {std::move(name), std::move(description), std::move(model), o.duration_s, o.integrator, o.output_interval_s};
  }
};

// One file of a scenario's self-contained echo.
struct EchoFile {
  std::string name, text;
};

// A scenario loaded, validated and built, ready to run.
struct PreparedScenario {
  std::string file;  // the scenario's label: its path, or e.g. "<dict>" for one given in memory
  RunSetup setup;
  std::shared_ptr<const sim::Model> model;
  std::string inputs_json;       // the scenario with its vehicle/terrain etc. (JSON text) for the summary
  std::string calibration_json;  // what a calibration step computed (JSON text), or empty
  std::vector<std::string> report;  // model-specific lines for the CLI report (calibration, ...)
  std::vector<SummaryStat> summary;
  // The scenario as it was run, self-contained: "scenario.yaml" first (its file references pointing at
  // the files beside it), then the resolved vehicle, terrain, soil, road... with every override applied.
  // Written into one folder, `trackdyn run scenario.yaml` there repeats the run exactly.
  std::vector<EchoFile> echo;
  // Non-empty when the scenario cannot be run for a physical reason found while preparing it (e.g. no
  // stationary circle for a calibration): a status (exit 3), not bad input.
  std::string impossible;
  // Plausibility warnings of the scenario's files and overrides (values valid but outside their
  // plausible range, e.g. a gauge of 1600 m): each result lists them.
  std::vector<schema::Warning> warnings;
  sim::SimulationOptions options() const { return {setup.duration_s, setup.output_interval_s, setup.integrator}; }
};

// What preparing records besides the model.
struct PrepareOptions {
  // false: inputs_json and echo stay empty (a sweep case, of which nothing but a table row is kept).
  bool record_inputs = true;
};

struct ModelEntry {
  std::string_view name, doc;
  std::function<PreparedScenario(const io::Document& scenario, const std::vector<std::string>& overrides,
                                 const PrepareOptions& options)>
      prepare;
  std::function<std::vector<schema::DocRow>()> describe;  // the whole scenario schema of this model
  // Every parameter an override (`--set`, a sweep) may address: the scenario's own fields and those of
  // the files it names, under their prefixes (vehicle.*, terrain.*, soil.*).
  std::function<std::vector<schema::DocRow>()> describe_overrides;
};
const std::vector<ModelEntry>& models();
const ModelEntry& model_entry(std::string_view name);  // ConfigError if unknown

// Reads the scenario's `model:` (default planar) and prepares it with that model's entry. ConfigError.
// `scenario` is a file path or an io::Document (text in memory, e.g. a Python dict as JSON, with a
// label for messages and a base folder for the relative file names inside).
PreparedScenario prepare_scenario(const io::Document& scenario, const std::vector<std::string>& overrides = {});
// The same with the model already known (many cases of one scenario: the scenario is not read for its
// `model:` each time). ConfigErrors name the scenario.
PreparedScenario prepare_scenario(const ModelEntry& model, const io::Document& scenario,
                                  const std::vector<std::string>& overrides, const PrepareOptions& options = {});
// A run's label: "NAME [with a=1, b=2]" (the overrides it was run with), or NAME when there are none or
// one of them sets the name itself. The echoed scenario's name and the CLI's report use it (the plots
// label their titles the same way).
std::string with_overrides(const std::string& name, const std::vector<std::string>& overrides);
// The model a scenario (with overrides, `model=NAME` among them) names: what prepare_scenario uses.
const ModelEntry& scenario_model(const io::Document& scenario, const std::vector<std::string>& overrides = {});

}  // namespace trackdyn::analysis
