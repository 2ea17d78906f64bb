#pragma once
// A `model: ride` scenario file (the analysis layer: it names the integrator options).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "trackdyn/io/document.hpp"
#include "trackdyn/solver/simulator.hpp"
#include "trackdyn/models/ride/ride_model.hpp"

namespace trackdyn::soft {

struct RideOutput {
  double interval_s = 0.005;
  template <class V>
  void visit(V& v) {
    v.field("interval_s", interval_s, {.unit = "s", .doc = "time between output rows (0: events and end only)", .min = 0.0});
  }
};

// A `model: ride` scenario file.
struct RideScenario {
  std::string name, description, model = "ride";
  std::string vehicle_file;  // empty when the vehicle's fields are given inline
  double duration_s = 20.0;
  RideGround ground;
  RideDrive drive;
  sim::IntegratorOptions integrator;
  RideOutput output;

  template <class V>
  void visit(V& v) {
    v.field("name", name, {.doc = "display name"});
    v.field("description", description, {.doc = "what the scenario shows"});
    v.field("model", model, {.doc = "transient model: ride"});
    v.field("vehicle", vehicle_file,
            {.doc = "vehicle YAML file (with its `ride` group; or the older half-vehicle format), relative to this file, "
                    "or its fields inline (a mapping)", .required = true,
             .or_mapping = true});
    v.field("duration_s", duration_s, {.unit = "s", .doc = "simulated time", .min = 0.0, .max = 1e5, .min_open = true});
    v.group("ground", ground, "soil and road");
    v.group("drive", drive, "sprocket speed and slip");
    v.group("integrator", integrator, "time integration");
    v.group("output", output, "time-series output");
  }
  void check(const schema::Context& ctx) const;
};

}  // namespace trackdyn::soft

namespace trackdyn::soft {
// Loads a `model: ride` scenario (paths relative to it), applies `key=value` overrides, builds the model.
struct PreparedRide {
  RideScenario scenario;
  std::string file;
  std::shared_ptr<const RideModel> model;
  std::optional<Vehicle> full_vehicle;  // when the scenario names a vehicle file every model reads
  sim::SimulationOptions options;
};
PreparedRide prepare_ride(const io::Document& scenario, const std::vector<std::string>& overrides = {});

}  // namespace trackdyn::soft

namespace trackdyn::analysis {
struct PreparedScenario;
struct PrepareOptions;
}
namespace trackdyn::soft {
// The registry entry's prepare (`model: ride`): PreparedScenario with the summary statistics (peak and
// RMS hull vertical acceleration and mean tractive force over the steady part, t >= ramp_time_s).
analysis::PreparedScenario prepare_ride_scenario(const io::Document& scenario, const std::vector<std::string>& overrides,
                                                 const analysis::PrepareOptions& options);
}  // namespace trackdyn::soft
