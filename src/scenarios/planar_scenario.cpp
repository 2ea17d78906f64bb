#include "trackdyn/scenarios/planar_scenario.hpp"

#include <fmt/format.h>

#include <cmath>
#include <tuple>
#include <utility>
#include <numbers>

#include "trackdyn/driveline/cletrac.hpp"
#include "trackdyn/io/json.hpp"
#include "trackdyn/io/yaml.hpp"
#include "trackdyn/models/planar/planar_model.hpp"
#include "trackdyn/io/cache.hpp"
#include "trackdyn/io/files.hpp"
#include "trackdyn/scenarios/files.hpp"

#include <nlohmann/json.hpp>

namespace trackdyn::dynamics {

namespace {
// The scenario's `key:` (vehicle, terrain): a file, unless a --set gave none and the fields are inline.
// Returns the struct and the label of where it came from (the file, or the scenario for inline fields).
template <class T, class LoadFile>
std::pair<T, std::string> load_part(const io::YamlReader& scenario, const io::Document& doc, const std::string& key,
                                    const std::string& file, const std::vector<std::string>& overrides,
                                    LoadFile load_file) {
  if (file.empty()) {
    auto in = scenario.inline_mapping(key);
    if (!in) throw ConfigError(doc.label, key, "expected a file name or the " + key + "'s fields (a mapping)");
    return {io::load_yaml<T>(*in, overrides), doc.label};
  }
  const std::string path = doc.resolve(file);
  return {io::referenced(doc.label, key, [&] { return load_file(path, overrides); }), path};
}

// The vehicle's fields that the scenario's choices require (Spec::required_by: a shoe width for
// contact.model shear_cells, the suspension group for load_transfer suspension, ...), checked as the files
// are read: a ConfigError naming the vehicle file, the field and the choice.
template <class S>
void check_vehicle_requirements(const Vehicle& vehicle, const S& scenario, const std::string& vehicle_file) {
  std::optional<nlohmann::json> json;  // made only when a requirement needs a choice looked up
  const auto choice = [&](std::string_view path) -> std::string {
    if (!json) json = io::to_json(scenario);
    const nlohmann::json* at = &*json;
    for (std::string_view rest = path; !rest.empty();) {
      const auto dot = rest.find('.');
      const std::string key(rest.substr(0, dot));
      if (!at->is_object() || !at->contains(key)) return {};
      at = &(*at)[key];
      rest = dot == std::string_view::npos ? std::string_view{} : rest.substr(dot + 1);
    }
    return at->is_string() ? at->get<std::string>() : std::string();
  };
  try {
    schema::check_required(vehicle, "vehicle", choice);
  } catch (const ConfigError& e) {
    throw e.with_file(vehicle_file);
  }
}

// What determines the stationary calibration of a run: vehicle, terrain and the scenario without the
// fields that only the run uses (a field added to Scenario is in the key unless listed here).
std::string calibration_key(const PreparedRun& r) {
  schema::KeyWriter w({"name", "description", "duration_s", "initial", "integrator", "output",
                       "drive.cletrac.brake_factor", "drive.cletrac.engine_torque_Nm", "drive.cletrac.brake_torque_Nm"});
  schema::append_key(r.scenario, w);
  w.enter("vehicle", {}, true);
  schema::append_key(r.vehicle, w);
  w.leave();
  w.enter("terrain", {}, true);
  schema::append_key(r.terrain, w);
  w.leave();
  return std::move(w.key);
}
}  // namespace

PreparedRun prepare_run(const io::Document& doc, const std::vector<std::string>& overrides) {
  PreparedRun r;
  const std::string& scenario_file = doc.label;
  r.scenario_file = scenario_file;
  // vehicle.<path>=v and terrain.<path>=v go to those files' structs, everything else to the scenario.
  std::vector<std::string> own, veh, ter, soil;
  for (const auto& kv : overrides) {
    if (kv.rfind("vehicle.", 0) == 0) veh.push_back(kv.substr(8));
    else if (kv.rfind("terrain.", 0) == 0) ter.push_back(kv.substr(8));
    else if (kv.rfind("soil.", 0) == 0) soil.push_back(kv.substr(5));
    else own.push_back(kv);
  }
  auto reader = io::YamlReader::open(doc);
  r.scenario = io::load_yaml<Scenario>(reader, own);
  const Scenario& s = r.scenario;
  if (s.model != "planar")
    throw ConfigError(scenario_file, "model", fmt::format("this is the planar model's loader, the file names model '{}'", s.model));
  std::string vehicle_file, terrain_file;
  std::tie(r.vehicle, vehicle_file) =
      load_part<Vehicle>(reader, doc, "vehicle", s.vehicle_file, veh, [](const std::string& f, const auto& o) { return load_vehicle(f, o); });
  std::tie(r.terrain, terrain_file) =
      load_part<Terrain>(reader, doc, "terrain", s.terrain_file, ter, [](const std::string& f, const auto& o) { return load_terrain(f, o); });
  check_vehicle_requirements(r.vehicle, s, vehicle_file);
  std::string soil_file;
  const bool soil_inline = s.soil_file.empty() && reader.inline_mapping("soil").has_value();
  if (!s.soil_file.empty() || soil_inline) {
    soft::Soil loaded;
    std::tie(loaded, soil_file) = load_part<soft::Soil>(reader, doc, "soil", s.soil_file, soil,
                                                        [](const std::string& f, const auto& o) { return soft::load_soil(f, o); });
    r.soil = std::move(loaded);
  } else if (!soil.empty()) {
    throw ConfigError(scenario_file, "soil", fmt::format("'--set soil.{}' but the scenario names no soil", soil.front()));
  }
  // The drive first: its drive-wheel radius (when it has one) is the model's, so the built model is
  // never patched afterwards.
  std::optional<double> drive_radius;
  try {
    drive_radius = driveline::make_drive(s.drive, r.vehicle.track.sprocket_radius_m)->drive_wheel_radius_m();
  } catch (const ConfigError& e) {
    throw ConfigError(scenario_file, "drive." + e.field(), e.problem());
  }
  try {
    const auto& entry = analysis::contact_model(s.contact.model.token);
    const Vehicle& vehicle = r.vehicle;
    const schema::ParamBlock& params = *s.contact.model.params;
    const analysis::ContactGround ground{r.terrain, r.soil};
    r.model = make_planar_vehicle(r.vehicle, r.terrain, s.slope, s.load_transfer, s.contact.law,
                                  s.contact.regularisation_speed_mps, drive_radius,
                                  [&](const contact::TrackModuleParams& g) { return entry.build(g, vehicle, ground, params); });
  } catch (const ConfigError& e) {
    const bool in_vehicle = e.field().rfind("vehicle.", 0) == 0, in_terrain = e.field().rfind("terrain.", 0) == 0;
    const bool in_soil = e.field().rfind("soil.", 0) == 0 && !soil_file.empty();
    throw e.with_file(in_vehicle ? vehicle_file : in_terrain ? terrain_file : in_soil ? soil_file : scenario_file);
  }

  driveline::DriveConfig drive = s.drive;
  if (s.stationary_calibration) {
    auto* cletrac = drive.as<driveline::CletracParams>();
    if (!cletrac) throw ConfigError(scenario_file, "stationary_calibration", "needs drive.type: cletrac");
    const driveline::CletracDrive probe(*cletrac, r.model.track.drive_wheel_radius_m);
    const double U = probe.locked_speed_ratio();
    const bool left_inner = cletrac->turn == driveline::TurnSide::Left;
    const double speed = s.stationary_calibration->speed_mps;
    // The scenario's spin-out criterion also bounds the side-slip of an ordinary circle.
    // A contact model with states (bristles, shear cells) is calibrated on the track module of the same
    // geometry: in steady sliding its forces are the Coulomb forces the module gives.
    PlanarVehicle calib = r.model;
    if (calib.contact->state_size() > 0) calib.contact = std::make_shared<const contact::TrackModuleContact>(calib.track);
    // The circle depends on everything but the run's own settings: many cases of a sweep (speeds, brake
    // factors) share it. The key is every input minus the fields known not to enter the calibration.
    const auto solve = [&] { return solve_stationary_circle(calib, speed, U, left_inner, s.stability.max_side_slip_deg); };
    const auto circle = io::cache_active() ? io::cached<StationaryCircleResult>(calibration_key(r), solve) : solve();
    if (!circle.found()) {
      r.calibration_failure = circle.reason;
      r.calibration_status = to_string(circle.status);
      r.calibration = {{"speed_mps", speed},
                       {"speed_ratio", U},
                       {"max_speed_mps", circle.max_speed_mps},
                       {"iterations", static_cast<double>(circle.iterations)}};
    } else {
      const auto st = probe.stationary_torques(circle.force_inner_N, circle.force_outer_N);
      cletrac->engine_torque_Nm = driveline::Schedule::constant(st.engine_torque_Nm);
      cletrac->brake_torque_Nm = driveline::Schedule::constant(st.brake_torque_Nm);
      r.calibration = {{"speed_mps", circle.speed_mps},
                       {"speed_ratio", U},
                       {"belt_speed_inner_mps", circle.belt_inner_mps},
                       {"belt_speed_outer_mps", circle.belt_outer_mps},
                       {"yaw_rate_radps", circle.yaw_rate_radps},
                       {"radius_m", circle.radius_m},
                       {"side_slip_deg", circle.side_slip_rad * 180.0 / std::numbers::pi},
                       {"lateral_acceleration_mps2", circle.lateral_acceleration_mps2},
                       {"track_force_inner_N", circle.force_inner_N},
                       {"track_force_outer_N", circle.force_outer_N},
                       {"wheel_torque_inner_Nm", st.inner_wheel_torque_Nm},
                       {"wheel_torque_outer_Nm", st.outer_wheel_torque_Nm},
                       {"stationary_brake_torque_Nm", st.brake_torque_Nm},
                       {"engine_torque_Nm", st.engine_torque_Nm},
                       {"brake_torque_applied_Nm", cletrac->brake_factor * st.brake_torque_Nm},
                       {"largest_eigenvalue_real_per_s", circle.largest_eigenvalue_real_per_s},
                       {"iterations", static_cast<double>(circle.iterations)}};
      r.calibration_status = to_string(circle.status);
      if (circle.status == StationaryStatus::Unstable) r.calibration_failure = circle.reason;
    }
  }
  try {
    r.drive = driveline::make_drive(drive, r.vehicle.track.sprocket_radius_m);
  } catch (const ConfigError& e) {
    throw ConfigError(scenario_file, "drive." + e.field(), e.problem());
  }
  r.options.duration_s = s.duration_s;
  r.options.output_interval_s = s.output.interval_s;
  r.options.initial.x_m = s.initial.x_m;
  r.options.initial.y_m = s.initial.y_m;
  r.options.initial.heading_rad = s.initial.heading_deg * std::numbers::pi / 180.0;
  r.options.initial.u_mps = s.initial.speed_mps;
  r.options.integrator = s.integrator;
  r.options.stability = s.stability;
  return r;
}

double PreparedRun::calibration_value(const std::string& name) const {
  for (const auto& [k, v] : calibration)
    if (k == name) return v;
  throw ConfigError(scenario_file, "stationary_calibration", "no calibration value '" + name + "'");
}

std::shared_ptr<const contact::ContactModel> load_contact_element(const io::Document& doc) {
  auto reader = io::YamlReader::open(doc);
  const auto spec = io::load_yaml<ContactElementSpec>(reader, {});
  Vehicle vehicle;
  Terrain terrain;
  std::string vehicle_file, terrain_file;
  std::tie(vehicle, vehicle_file) = load_part<Vehicle>(reader, doc, "vehicle", spec.vehicle_file, {},
                                                       [](const std::string& f, const auto& o) { return load_vehicle(f, o); });
  std::tie(terrain, terrain_file) = load_part<Terrain>(reader, doc, "terrain", spec.terrain_file, {},
                                                       [](const std::string& f, const auto& o) { return load_terrain(f, o); });
  check_vehicle_requirements(vehicle, spec, vehicle_file);
  analysis::ContactGround ground{terrain, std::nullopt};
  std::string soil_file;
  if (!spec.soil_file.empty() || reader.inline_mapping("soil")) {
    soft::Soil loaded;
    std::tie(loaded, soil_file) = load_part<soft::Soil>(reader, doc, "soil", spec.soil_file, {},
                                                        [](const std::string& f, const auto& o) { return soft::load_soil(f, o); });
    ground.soil = std::move(loaded);
  }
  try {
    const auto& entry = analysis::contact_model(spec.contact.model.token);
    const auto geometry = contact::make_track_module_params(vehicle, terrain, spec.contact.law,
                                                            spec.contact.regularisation_speed_mps);
    auto model = entry.build(geometry, vehicle, ground, *spec.contact.model.params);
    if (!model) throw ConfigError({}, "contact", "the contact model could not be built");
    return model;
  } catch (const ConfigError& e) {
    const bool in_vehicle = e.field().rfind("vehicle.", 0) == 0, in_terrain = e.field().rfind("terrain.", 0) == 0;
    throw e.with_file(in_vehicle ? vehicle_file : in_terrain ? terrain_file : doc.label);
  }
}

analysis::PreparedScenario prepare_planar(const io::Document& scenario, const std::vector<std::string>& overrides,
                                          const analysis::PrepareOptions& options) {
  PreparedRun r = prepare_run(scenario, overrides);
  analysis::PreparedScenario p;
  p.file = scenario.label;
  p.setup = analysis::RunSetup::of(r.scenario.name, r.scenario.description, "planar",
                                   {r.options.duration_s, r.options.output_interval_s, r.options.integrator});
  const std::shared_ptr<const driveline::DriveModel> drive(std::move(r.drive));
  p.model = std::make_shared<const PlanarModel>(r.model, drive, r.options.initial, r.options.stability);
  if (!r.calibration_failure.empty()) p.impossible = "stationary calibration: " + r.calibration_failure;
  else if (!r.calibration.empty()) {
    p.report.push_back(fmt::format(
        "stationary circle at {:.3f} m/s: yaw rate {:.4f} rad/s, radius {:.3f} m, Mbs = {:.2f} N m, Mm = {:.2f} N m",
        r.calibration_value("speed_mps"), r.calibration_value("yaw_rate_radps"), r.calibration_value("radius_m"),
        r.calibration_value("stationary_brake_torque_Nm"), r.calibration_value("engine_torque_Nm")));
  }
  if (options.record_inputs) {
    nlohmann::json j;
    j["scenario"] = io::to_json(r.scenario);
    j["vehicle"] = io::to_json(r.vehicle);
    j["terrain"] = io::to_json(r.terrain);
    if (r.soil) j["soil"] = io::to_json(*r.soil);
    if (!r.calibration.empty()) {
      nlohmann::json c = nlohmann::json::object();
      for (const auto& [k, v] : r.calibration) c[k] = v;
      c["status"] = r.calibration_status;
      if (!r.calibration_failure.empty()) c["reason"] = r.calibration_failure;
      j["stationary_calibration"] = c;
    }
    p.inputs_json = j.dump();
    nlohmann::json echo = j["scenario"];
    echo["vehicle"] = "vehicle.yaml";
    echo["terrain"] = "terrain.yaml";
    if (r.soil) echo["soil"] = "soil.yaml";
    p.echo = {{"scenario.yaml", echo.dump(2) + "\n"}, {"vehicle.yaml", j["vehicle"].dump(2) + "\n"},
              {"terrain.yaml", j["terrain"].dump(2) + "\n"}};
    if (r.soil) p.echo.push_back({"soil.yaml", j["soil"].dump(2) + "\n"});
  }
  using K = analysis::SummaryStat::Kind;
  // State outputs only, so a run that keeps nothing but its summary (a sweep case) samples no forces.
  // (The most regularised wheels over a run says little: a run from straight running starts with all
  // wheels regularised. The time series has the count.)
  p.summary = {{"side_slip_deg", K::MaxAbs, 0.0}, {"speed_mps", K::Final, 0.0}, {"yaw_rate_radps", K::Final, 0.0}};
  // The contact's own per-track diagnostics (soft soil: sinkage, slip, drawbar pull) at the end.
  for (const char* side : {"left_", "right_"})
    for (const auto& v : r.model.contact->diagnostic_variables()) p.summary.push_back({side + v.name, K::Final, 0.0});
  return p;
}

}  // namespace trackdyn::dynamics
