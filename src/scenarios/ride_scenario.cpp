#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

#include "trackdyn/scenarios/registry.hpp"
#include "trackdyn/io/json.hpp"
#include "trackdyn/io/files.hpp"
#include "trackdyn/io/yaml.hpp"
#include "trackdyn/scenarios/files.hpp"
#include "trackdyn/scenarios/ride_scenario.hpp"

namespace trackdyn::soft {

void RideScenario::check(const schema::Context& ctx) const {
  if (model != "ride") ctx.fail("model", "expected 'ride' for this scenario schema, got '" + model + "'");
  if (ground.type == GroundType::Soft && ground.soil_file.empty())
    ctx.fail("ground.soil", "expected a soil file for ground.type: soft");
  if (ground.road == RoadType::Csv && ground.road_csv_file.empty())
    ctx.fail("ground.road_csv", "expected a CSV file for ground.road: csv");
}

// ---------------------------------------------------------------- scenario

PreparedRide prepare_ride(const io::Document& doc, const std::vector<std::string>& overrides) {
  PreparedRide out;
  const std::string& scenario_file = doc.label;
  out.file = scenario_file;
  std::vector<std::string> own, veh, soil;
  for (const auto& kv : overrides) {
    if (kv.rfind("vehicle.", 0) == 0) veh.push_back(kv.substr(8));
    else if (kv.rfind("soil.", 0) == 0) soil.push_back(kv.substr(5));
    else own.push_back(kv);
  }
  auto reader = io::YamlReader::open(doc);
  out.scenario = io::load_yaml<RideScenario>(reader, own);
  const auto& sc = out.scenario;
  auto rel = [&](const std::string& f) { return doc.resolve(f); };
  RideSetup setup;
  // The vehicle: a vehicle file every model reads (the half vehicle derived from it), or the older
  // half-vehicle format; told apart by their keys (mass_kg against half_vehicle_mass_kg).
  auto derive = [&](const Vehicle& full, const std::string& where) {
    out.full_vehicle = full;
    try {
      return half_vehicle(full);
    } catch (const ConfigError& e) {
      if (e.file().empty()) throw e.with_file(where);
      throw;
    }
  };
  if (!sc.vehicle_file.empty()) {
    const std::string path = rel(sc.vehicle_file);
    setup.vehicle = io::referenced(scenario_file, "vehicle", [&] {
      if (io::document_kind(io::Document(path)) == "vehicle") return derive(load_vehicle(path, veh), path);
      return load_ride_vehicle(path, veh);
    });
  } else if (auto in = reader.inline_mapping("vehicle")) {
    if (in->has_key("mass_kg")) setup.vehicle = derive(io::load_yaml<Vehicle>(*in, veh), scenario_file);
    else setup.vehicle = io::load_yaml<RideVehicle>(*in, veh);
  } else {
    throw ConfigError(scenario_file, "vehicle", "expected a file name or the vehicle's fields (a mapping)");
  }
  if (sc.ground.type == GroundType::Soft)
    setup.soil = io::referenced(scenario_file, "ground.soil", [&] { return load_soil(rel(sc.ground.soil_file), soil); });
  else setup.soil = elastic_ground(sc.ground.rigid_stiffness_N_per_m3, sc.ground.rigid_friction_coefficient);
  switch (sc.ground.road) {
    case RoadType::Flat: setup.road = RoadProfile::flat(); break;
    case RoadType::Iso8608: setup.road = RoadProfile::random(sc.ground.iso8608); break;
    case RoadType::Csv:
      setup.road = io::referenced(scenario_file, "ground.road_csv", [&] { return read_road_csv(rel(sc.ground.road_csv_file)); });
      break;
  }
  setup.drive = sc.drive;
  setup.duration_s = sc.duration_s;
  setup.sample_spacing_m = sc.ground.sample_spacing_m;
  try {
    out.model = std::make_shared<const RideModel>(std::move(setup));
  } catch (const ConfigError& e) {
    if (e.file().empty()) throw e.with_file(scenario_file);
    throw;
  }
  out.options.duration_s = sc.duration_s;
  out.options.output_interval_s = sc.output.interval_s;
  out.options.integrator = sc.integrator;
  return out;
}



analysis::PreparedScenario prepare_ride_scenario(const io::Document& scenario, const std::vector<std::string>& overrides,
                                                 const analysis::PrepareOptions& options) {
  PreparedRide r = prepare_ride(scenario, overrides);
  analysis::PreparedScenario p;
  p.file = scenario.label;
  p.setup = analysis::RunSetup::of(r.scenario.name, r.scenario.description, "ride", r.options);
  p.model = r.model;
  p.impossible = r.model->no_static_equilibrium();  // a status (exit 3), not bad input
  if (options.record_inputs) {
    nlohmann::json j;
    j["scenario"] = io::to_json(r.scenario);
    if (r.full_vehicle) {
      j["vehicle"] = io::to_json(*r.full_vehicle);
      j["half_vehicle"] = io::to_json(r.model->setup().vehicle);
    } else {
      j["vehicle"] = io::to_json(r.model->setup().vehicle);
    }
    j["soil"] = io::to_json(r.model->setup().soil);
    p.inputs_json = j.dump();
    // The self-contained echo: the resolved vehicle and soil beside the scenario, a CSV road copied.
    nlohmann::json echo = j["scenario"];
    echo["vehicle"] = "vehicle.yaml";
    p.echo.push_back({"scenario.yaml", ""});
    p.echo.push_back({"vehicle.yaml", j["vehicle"].dump(2) + "\n"});
    if (r.scenario.ground.type == GroundType::Soft) {
      echo["ground"]["soil"] = "soil.yaml";
      p.echo.push_back({"soil.yaml", j["soil"].dump(2) + "\n"});
    }
    if (r.scenario.ground.road == RoadType::Csv) {
      std::ifstream in(scenario.resolve(r.scenario.ground.road_csv_file), std::ios::binary);
      std::ostringstream text;
      text << in.rdbuf();
      echo["ground"]["road_csv"] = "road.csv";
      p.echo.push_back({"road.csv", text.str()});
    }
    p.echo.front().text = echo.dump(2) + "\n";
  }
  const double from = r.scenario.drive.ramp_time_s;
  using K = analysis::SummaryStat::Kind;
  p.summary = {{"hull_vertical_acceleration_mps2", K::MaxAbs, from},
               {"hull_vertical_acceleration_mps2", K::Rms, from},
               {"tractive_force_N", K::Mean, from},
               {"slip", K::Mean, from},
               {"max_sinkage_m", K::Max, 0.0},
               {"vehicle_speed_mps", K::Final, 0.0}};
  return p;
}

}  // namespace trackdyn::soft
