#pragma once
// Transient scenario files: vehicle + terrain + slope + contact options + drive + integrator + output,
// one schema. `trackdyn run SCENARIO.yaml` reads one of these. Paths inside are relative to the file.
#include <optional>
#include <string>
#include <vector>

#include <memory>
#include <utility>

#include "trackdyn/scenarios/registry.hpp"
#include "trackdyn/driveline/drive.hpp"
#include "trackdyn/models/planar/planar_vehicle.hpp"
#include "trackdyn/models/planar/simulation.hpp"
#include "trackdyn/models/planar/stationary.hpp"
#include "trackdyn/io/document.hpp"
#include "trackdyn/terrain/soil.hpp"

namespace trackdyn::dynamics {

struct InitialConditions {
  double speed_mps = 0.0;  // straight running, belts at the same speed
  double heading_deg = 0.0;
  double x_m = 0.0, y_m = 0.0;

  template <class V>
  void visit(V& v) {
    v.field("speed_mps", speed_mps, {.unit = "m/s", .doc = "initial forward speed (straight running, no slip)", .min = -1e3, .max = 1e3, .plausible_min = -30.0, .plausible_max = 30.0});
    v.field("heading_deg", heading_deg, {.unit = "deg", .doc = "initial heading from the ground X axis", .min = -3600.0, .max = 3600.0, .plausible_min = -360.0, .plausible_max = 360.0});
    v.field("x_m", x_m, {.unit = "m", .doc = "initial CoG X", .min = -1e9, .max = 1e9});
    v.field("y_m", y_m, {.unit = "m", .doc = "initial CoG Y", .min = -1e9, .max = 1e9});
  }
};

struct ContactOptions {
  schema::Poly model{"track_module"};
  contact::FrictionLaw law = contact::FrictionLaw::LinearSaturated;
  double regularisation_speed_mps = 0.01;

  template <class V>
  void visit(V& v) {
    v.poly("model", model, analysis::contact_options(),
           {.doc = "contact model of both tracks; its own parameters go in the group of the same name"});
    v.choice("friction_law", law,
             {{"linear_saturated", contact::FrictionLaw::LinearSaturated}, {"smooth", contact::FrictionLaw::Smooth}},
             {.doc = "utilised friction vs sliding speed (Thuvesen 1997, Fig. 4.1): linear up to the regularisation speed, "
                     "or smooth |v|/sqrt(|v|^2+v_reg^2)"});
    v.field("regularisation_speed_mps", regularisation_speed_mps,
            {.unit = "m/s", .doc = "sliding speed below which friction is regularised", .min = 0.0, .max = 100.0, .min_open = true, .plausible_min = 0.0001, .plausible_max = 0.5});
  }
};

// Gerbert & Olsson's procedure: the engine torque and the stationary brake torque Mbs come from the
// stationary circle with the drum locked at this speed; the run then uses Mm and Mb = kb Mbs.
struct StationaryCalibration {
  double speed_mps = 4.0;

  template <class V>
  void visit(V& v) {
    v.field("speed_mps", speed_mps, {.unit = "m/s", .doc = "CoG speed of the stationary circle (brake locked)",
                                     .min = 0.0, .max = 1e3, .min_open = true, .plausible_min = 0.1, .plausible_max = 30.0});
  }
};

struct OutputOptions {
  double interval_s = 0.01;

  template <class V>
  void visit(V& v) {
    v.field("interval_s", interval_s, {.unit = "s", .doc = "time between output rows (0: events and end only)", .min = 0.0, .plausible_min = 0.0001, .plausible_max = 60.0, .zero_is_unset = true});
  }
};

struct Scenario {
  std::string name, description, model = "planar";
  std::string vehicle_file, terrain_file;  // relative to the scenario file; empty when given inline
  std::string soil_file;                   // optional (soft ground: contact soft_soil); empty: inline or none
  double duration_s = 10.0;
  InitialConditions initial;
  Slope slope;
  LoadTransfer load_transfer = LoadTransfer::QuasiStatic;
  ContactOptions contact;
  driveline::DriveConfig drive;
  std::optional<StationaryCalibration> stationary_calibration;
  IntegratorOptions integrator;
  StabilityOptions stability;
  OutputOptions output;

  template <class V>
  void visit(V& v) {
    v.field("name", name, {.doc = "display name"});
    v.field("description", description, {.doc = "what the scenario shows"});
    v.field("model", model, {.doc = "transient model (planar: this schema; see `trackdyn schema scenario --model NAME`)"});
    v.field("vehicle", vehicle_file,
            {.doc = "vehicle YAML file, relative to this file, or the vehicle's fields inline (a mapping)",
             .required = true, .or_mapping = true});
    v.field("terrain", terrain_file,
            {.doc = "terrain YAML file, relative to this file, or the terrain's fields inline (a mapping)",
             .required = true, .or_mapping = true});
    v.field("soil", soil_file,
            {.doc = "soil YAML file (Bekker/Wong/Janosi values, as the ride model's), relative to this file, or its fields "
                    "inline; needed by contact: soft_soil (overrides: soil.<field>)",
             .or_mapping = true});
    v.field("duration_s", duration_s, {.unit = "s", .doc = "simulated time", .min = 0.0, .max = 1e6, .min_open = true, .plausible_max = 3600.0});
    v.group("initial", initial, "initial conditions");
    v.group("slope", slope, "inclined ground plane");
    v.choice("load_transfer", load_transfer,
             {{"none", LoadTransfer::None}, {"quasi_static", LoadTransfer::QuasiStatic}, {"suspension", LoadTransfer::Suspension}},
             {.doc = "none: static loads; quasi_static: inertia forces through the CoG height; suspension: through "
                     "hull heave/pitch/roll on the vehicle's spring-dampers"});
    v.group("contact", contact, "track-ground friction options");
    v.group("drive", drive, "drive input / steering transmission");
    v.optional_group("stationary_calibration", stationary_calibration,
                     "derive the Cletrac engine and brake torques from the stationary circle");
    v.group("integrator", integrator, "time integration");
    v.group("stability", stability, "instability verdict");
    v.group("output", output, "time-series output");
  }
};

// A scenario with everything loaded and built.
struct PreparedRun {
  Scenario scenario;
  std::string scenario_file;  // the scenario's label in messages: its path, or e.g. "<dict>"
  Vehicle vehicle;
  Terrain terrain;
  std::optional<soft::Soil> soil;  // the scenario's soil, if it names one
  PlanarVehicle model;
  std::unique_ptr<driveline::DriveModel> drive;
  SimulationOptions options;
  // What stationary_calibration computed, as named values in SI units (empty otherwise).
  std::vector<std::pair<std::string, double>> calibration;
  double calibration_value(const std::string& name) const;  // ConfigError if absent
  std::string calibration_status;  // "stable", "unstable", "beyond_friction_limit", ... (empty: no calibration)
  // Non-empty when stationary_calibration found no stationary circle (a physical status, not bad input:
  // see solve_stationary_circle): the reason. The drive then has the file's torques and must not be run.
  std::string calibration_failure;
};

// The planar model's registry entry: loads the scenario (prepare_run) and builds a PlanarModel.
analysis::PreparedScenario prepare_planar(const io::Document& scenario, const std::vector<std::string>& overrides,
                                          const analysis::PrepareOptions& options = {});

// Loads, applies `key=value` overrides (scenario paths, e.g. drive.cletrac.brake_factor=1.4; or
// vehicle.<path> / terrain.<path> for the referenced files), validates and builds. ConfigError names the
// file and field. `vehicle:` and `terrain:` name files (relative to the scenario's base folder) or hold
// the fields inline. With stationary_calibration the torques come from solve_stationary_circle; when no
// circle exists, `calibration_failure` says why (no exception).
PreparedRun prepare_run(const io::Document& scenario, const std::vector<std::string>& overrides = {});

// One track's contact model on its own, as a force element (the C API's td_contact): the vehicle and
// terrain it stands for and the scenario's `contact:` group.
struct ContactElementSpec {
  std::string vehicle_file, terrain_file;  // relative to the document; empty when given inline
  std::string soil_file;                   // optional (contact soft_soil)
  ContactOptions contact;

  template <class V>
  void visit(V& v) {
    v.field("vehicle", vehicle_file,
            {.doc = "vehicle YAML file (road wheels, contact length, sprocket radius) or its fields inline",
             .required = true, .or_mapping = true});
    v.field("terrain", terrain_file,
            {.doc = "terrain YAML file (friction coefficients) or its fields inline", .required = true,
             .or_mapping = true});
    v.field("soil", soil_file,
            {.doc = "soil YAML file or its fields inline (contact: soft_soil)", .or_mapping = true});
    v.group("contact", contact, "the contact model and its friction options, as in a scenario");
  }
};
// Loads a ContactElementSpec and builds its contact model, as prepare_run builds each track's. ConfigError
// naming the file and field.
std::shared_ptr<const contact::ContactModel> load_contact_element(const io::Document& doc);

}  // namespace trackdyn::dynamics
