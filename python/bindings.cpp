// Python bindings: the batch entry points with NumPy arrays out, and the parameter schemas.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <map>
#include <string>
#include <vector>

#include "trackdyn/analysis/registry.hpp"
#include "trackdyn/dynamics/scenario.hpp"
#include "trackdyn/io/json.hpp"
#include "trackdyn/steady/skid_steer.hpp"

namespace py = pybind11;
using namespace trackdyn;

namespace {
py::object json_to_py(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

py::dict rows_to_dict(const std::vector<schema::DocRow>& rows) {
  py::dict out;
  for (const auto& r : rows)
    out[py::str(r.path)] = py::dict(py::arg("type") = r.type, py::arg("unit") = r.unit,
                                    py::arg("default") = r.default_value, py::arg("range") = r.range,
                                    py::arg("doc") = r.doc);
  return out;
}

// Steady-state sweep: one case per steer ratio (or radius); columns as NumPy arrays.
py::dict steady_sweep(const std::string& vehicle_file, std::vector<double> steer_ratios, std::vector<double> radii_m,
                      double speed_mps, double gradient_deg, double acceleration_mps2, py::object terrain_file,
                      py::object mu, std::vector<std::string> overrides) {
  Vehicle v = load_vehicle(vehicle_file, overrides);
  Terrain t = terrain_file.is_none() ? default_hard_ground() : load_terrain(terrain_file.cast<std::string>());
  if (!mu.is_none()) t.friction_coefficient = mu.cast<double>();
  if (steer_ratios.empty() == radii_m.empty()) throw ConfigError({}, "steer_ratios", "give exactly one of steer_ratios and radii_m");
  std::vector<steady::SteadyCase> cases;
  for (double x : steer_ratios.empty() ? radii_m : steer_ratios) {
    steady::SteadyCase c;
    (steer_ratios.empty() ? c.radius_m : c.steer_ratio) = x;
    c.speed_mps = speed_mps;
    c.gradient_deg = gradient_deg;
    c.acceleration_mps2 = acceleration_mps2;
    cases.push_back(c);
  }
  const auto rs = steady::Model(v, t).solve_batch(cases);
  std::map<std::string, std::vector<double>> cols;
  py::list status;
  for (const auto& r : rs) {
    status.append(steady::to_string(r.status));
    const double nan = std::nan("");
    const bool ok = r.ok();
    cols["steer_ratio"].push_back(ok ? r.steer_ratio : nan);
    cols["radius_m"].push_back(ok ? r.radius_m : nan);
    cols["beta_outer"].push_back(ok ? r.tracks.beta_outer : nan);
    cols["beta_inner"].push_back(ok ? r.tracks.beta_inner : nan);
    cols["torque_outer_Nm"].push_back(ok ? r.torque_outer_Nm : nan);
    cols["torque_inner_Nm"].push_back(ok ? r.torque_inner_Nm : nan);
    cols["sprocket_speed_outer_radps"].push_back(ok ? r.sprocket_speed_outer_radps : nan);
    cols["sprocket_speed_inner_radps"].push_back(ok ? r.sprocket_speed_inner_radps : nan);
    cols["slip_factor"].push_back(ok ? r.slip_factor : nan);
    cols["power_regenerative_W"].push_back(ok ? r.power_regenerative_W : nan);
    cols["power_non_regenerative_W"].push_back(ok ? r.power_non_regenerative_W : nan);
    cols["operating_condition"].push_back(r.operating_condition);
    cols["operating_condition_limit"].push_back(r.operating_condition_limit);
  }
  py::dict out;
  for (auto& [k, vec] : cols) out[py::str(k)] = py::array_t<double>(static_cast<py::ssize_t>(vec.size()), vec.data());
  out["status"] = status;  // not-ok rows carry NaN in the numeric columns
  return out;
}

// One transient scenario (any registered model); every declared output column as a NumPy array
// (modes as lists of names), units, events and status. The GIL is released while it runs.
py::dict run_scenario(const std::string& scenario_file, std::vector<std::string> overrides, py::object output_interval_s) {
  auto prep = analysis::prepare_scenario(scenario_file, overrides);
  if (!prep.impossible.empty()) {  // e.g. no stationary circle: a physical status, nothing simulated
    py::dict out;
    out["model"] = prep.setup.model;
    out["series"] = py::dict();
    out["events"] = py::list();
    out["status"] = "impossible";
    out["message"] = prep.impossible;
    out["inputs"] = json_to_py(nlohmann::json::parse(prep.inputs_json));
    return out;
  }
  if (!output_interval_s.is_none()) prep.setup.output_interval_s = output_interval_s.cast<double>();
  const sim::Model& model = *prep.model;
  const auto& outs = model.output_variables();
  std::vector<std::vector<double>> cols(outs.size());
  std::vector<double> t;
  sim::SimulationResult res;
  {
    py::gil_scoped_release release;
    res = sim::simulate(model, prep.options(), [&](const sim::Sample& smp) {
      t.push_back(smp.t);
      for (std::size_t k = 0; k < smp.y.size(); ++k) cols[k].push_back(smp.y[k]);
    });
  }
  py::dict series, units;
  series["t_s"] = py::array_t<double>(static_cast<py::ssize_t>(t.size()), t.data());
  units["t_s"] = "s";
  for (std::size_t k = 0; k < outs.size(); ++k) {
    units[py::str(outs[k].name)] = outs[k].unit;
    if (outs[k].unit == "mode") {
      py::list names;
      for (double v : cols[k]) names.append(std::string(model.mode_name(static_cast<int>(v))));
      series[py::str(outs[k].name)] = names;
    } else {
      series[py::str(outs[k].name)] = py::array_t<double>(static_cast<py::ssize_t>(cols[k].size()), cols[k].data());
    }
  }
  const auto& sv = model.state_variables();
  auto named = [&](const std::vector<double>& x) {
    py::dict d;
    for (std::size_t k = 0; k < x.size() && k < sv.size(); ++k) d[py::str(sv[k].name)] = x[k];
    return d;
  };
  py::list events;
  for (const auto& e : res.events)
    events.append(py::dict(py::arg("t_s") = e.t, py::arg("what") = e.what, py::arg("state") = named(e.x)));
  py::dict out;
  out["model"] = std::string(model.name());
  out["series"] = series;
  out["units"] = units;
  out["events"] = events;
  out["status"] = sim::to_string(res.status);
  out["message"] = res.message;
  out["final_state"] = named(res.final_state);
  out["verdict"] = py::dict(py::arg("unstable") = res.verdict.unstable, py::arg("since_s") = res.verdict.since_s,
                            py::arg("reason") = res.verdict.reason, py::arg(res.verdict.indicator.empty() ? "indicator_max" : res.verdict.indicator.c_str()) = res.verdict.indicator_max);
  out["inputs"] = json_to_py(nlohmann::json::parse(prep.inputs_json));
  return out;
}
}  // namespace

PYBIND11_MODULE(_trackdyn, m) {
  m.doc() = "trackdyn: tracked-vehicle steering dynamics (see docs/python.md)";
  py::register_exception<ConfigError>(m, "ConfigError", PyExc_ValueError);
  m.def("steady_sweep", &steady_sweep, py::arg("vehicle_file"), py::arg("steer_ratios") = std::vector<double>{},
        py::arg("radii_m") = std::vector<double>{}, py::arg("speed_mps") = 1.0, py::arg("gradient_deg") = 0.0,
        py::arg("acceleration_mps2") = 0.0, py::arg("terrain_file") = py::none(), py::arg("mu") = py::none(),
        py::arg("overrides") = std::vector<std::string>{},
        "Steady-state skid-steer sweep (RMCS method): dict of NumPy arrays, one entry per case");
  m.def("run", &run_scenario, py::arg("scenario_file"), py::arg("overrides") = std::vector<std::string>{},
        py::arg("output_interval_s") = py::none(), "Run a transient scenario: {'series': arrays, 'events', 'status', ...}");
  m.def("load_vehicle", [](const std::string& f, std::vector<std::string> o) { return json_to_py(io::to_json(load_vehicle(f, o))); },
        py::arg("path"), py::arg("overrides") = std::vector<std::string>{}, "Validated vehicle file as a dict");
  m.def("schema", [](const std::string& which) {
    if (which == "vehicle") return rows_to_dict(schema::describe<Vehicle>());
    if (which == "terrain") return rows_to_dict(schema::describe<Terrain>());
    if (which == "scenario") return rows_to_dict(schema::describe<dynamics::Scenario>());
    if (which == "steady-case") return rows_to_dict(schema::describe<steady::SteadyCase>());
    throw ConfigError({}, "schema", "expected vehicle, terrain, scenario or steady-case, got '" + which + "'");
  }, py::arg("which"), "Parameter table: {path: {type, unit, default, range, doc}}");
  m.def("track_force", &steady::track_force, py::arg("beta"), "X'(beta) of the RMCS track model");
  m.def("slew_moment", &steady::slew_moment, py::arg("beta"), "M'(beta) of the RMCS track model");
  m.def("slip_radius", &steady::slip_radius, py::arg("track_force"), "beta(X'), the inverse");
}
