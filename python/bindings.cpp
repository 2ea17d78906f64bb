// The compiled half of the Python package (`trackdyn._trackdyn`). The public API, with argument
// conversion (str / pathlib.Path / dict inputs, dict overrides) and the docstrings users read, is
// python/trackdyn/__init__.py; these functions take already-normalised arguments. Every call that
// simulates or solves releases the GIL; run_batch runs its cases on C++ threads.
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "cli.hpp"
#include "trackdyn/analysis/parallel.hpp"
#include "trackdyn/scenarios/registry.hpp"
#include "trackdyn/analysis/run.hpp"
#include "trackdyn/analysis/schemas.hpp"
#include "trackdyn/core/version.hpp"
#include "trackdyn/scenarios/planar_scenario.hpp"
#include "trackdyn/io/cache.hpp"
#include "trackdyn/io/files.hpp"
#include "trackdyn/io/json.hpp"
#include "trackdyn/io/yaml.hpp"
#include "trackdyn/models/steady/charts.hpp"
#include "trackdyn/models/steady/columns.hpp"
#include "trackdyn/models/steady/skid_steer.hpp"

namespace py = pybind11;
using namespace trackdyn;

namespace {
// How Python callers ask for strict mode: named in the errors it makes.
constexpr const char* kStrictSwitch = "strict=True";
py::object json_text_to_py(const std::string& text) { return py::module_::import("json").attr("loads")(text); }
py::object json_to_py(const nlohmann::json& j) { return json_text_to_py(j.dump()); }
py::array_t<double> array_of(const std::vector<double>& v) {
  return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}
py::object none_if_negative(double v) { return v >= 0 ? py::object(py::float_(v)) : py::object(py::none()); }

py::dict rows_to_dict(const std::vector<schema::DocRow>& rows) {
  py::dict out;
  for (const auto& r : rows)
    out[py::str(r.path)] = py::dict(py::arg("type") = r.type, py::arg("unit") = r.unit,
                                    py::arg("default") = r.default_value, py::arg("range") = r.range,
                                    py::arg("plausible") = r.plausible, py::arg("doc") = r.doc,
                                    py::arg("required_by") = r.required_by);
  return out;
}

py::list variables(const VariableList& list, bool with_time) {
  py::list out;
  if (with_time) out.append(py::dict(py::arg("name") = "t_s", py::arg("unit") = "s", py::arg("doc") = "time"));
  for (const auto& v : list) out.append(py::dict(py::arg("name") = v.name, py::arg("unit") = v.unit, py::arg("doc") = v.doc));
  return out;
}

py::dict named(const sim::Model& m, const std::vector<double>& x) {
  py::dict d;
  const auto& sv = m.state_variables();
  for (std::size_t k = 0; k < x.size() && k < sv.size(); ++k) d[py::str(sv[k].name)] = x[k];
  return d;
}

py::dict verdict_dict(const sim::Verdict& v) {
  return py::dict(py::arg("unstable") = v.unstable, py::arg("since_s") = none_if_negative(v.since_s),
                  py::arg("reason") = v.reason, py::arg("indicator") = v.indicator,
                  py::arg("indicator_max") = v.indicator_max, py::arg("terminal") = v.terminal);
}

py::list events_list(const sim::Model& m, const std::vector<sim::Event>& events) {
  py::list out;
  for (const auto& e : events)
    out.append(py::dict(py::arg("t_s") = e.t, py::arg("what") = e.what, py::arg("mode") = std::string(m.mode_name(e.mode)),
                        py::arg("state") = named(m, e.x)));
  return out;
}

// ---------------------------------------------------------------- transient runs

struct RunRequest {
  io::Document scenario;
  std::vector<std::string> overrides;
};

// One run, all in C++ (no Python objects): safe on a worker thread without the GIL.
struct RunRecord {
  analysis::PreparedScenario prep;
  sim::SimulationResult res;
  std::vector<analysis::SummaryValue> summary;
  std::vector<std::size_t> kept;  // indices of the declared outputs returned
  std::vector<double> t;
  std::vector<std::vector<double>> cols;
  std::vector<std::vector<double>> maps;  // the model's memory maps where the run ended (rows, row by row)
};

RunRecord run_one(const RunRequest& rq, std::optional<double> output_interval_s,
                  const std::optional<std::vector<std::string>>& columns, bool strict) {
  RunRecord r;
  const io::WarningCollector strict_scope(strict, kStrictSwitch);  // on this (worker) thread: warnings are errors if strict
  r.prep = analysis::prepare_scenario(rq.scenario, rq.overrides);
  if (!r.prep.impossible.empty()) return r;  // a physical status: nothing to simulate
  if (output_interval_s) {
    if (!(*output_interval_s >= 0.0) || !std::isfinite(*output_interval_s))
      throw ConfigError(rq.scenario.label, "output_interval_s", "expected an interval >= 0 s");
    r.prep.setup.output_interval_s = *output_interval_s;
  }
  const sim::Model& model = *r.prep.model;
  const auto& outs = model.output_variables();
  if (columns) {
    for (const auto& name : *columns) {
      if (name == "t_s") continue;
      const auto k = find_variable(outs, name);
      if (!k) {
        std::vector<std::string> known;
        for (const auto& v : outs) known.push_back(v.name);
        const std::string hint = schema::suggest(name, known);
        throw ConfigError(rq.scenario.label, "columns",
                          "no output '" + name + "'" + (hint.empty() ? "" : " (did you mean " + hint + "?)") +
                              " (every output: trackdyn.columns(scenario))");
      }
      r.kept.push_back(*k);
    }
  } else {
    for (std::size_t k = 0; k < outs.size(); ++k) r.kept.push_back(k);
  }
  r.cols.resize(r.kept.size());
  try {
    // The CLI's run: the same summary, and an output that became infinite ends as integrator_failed.
    // Only the kept columns are computed (all of them when none were named).
    auto out = analysis::run_prepared(
        r.prep,
        [&](const sim::Sample& s) {
          r.t.push_back(s.t);
          for (std::size_t j = 0; j < r.kept.size(); ++j) r.cols[j].push_back(s.y[r.kept[j]]);
        },
        {}, sim::Snapshots{{}, {}, [&](const sim::ModelData& d) {
                             const std::size_t n = model.memory_maps().size();
                             for (std::size_t k = 0; k < n; ++k) r.maps.push_back(model.memory_map(k, d));
                           }},
        columns ? std::span<const std::size_t>(r.kept) : std::span<const std::size_t>());
    r.res = std::move(out.result);
    r.summary = std::move(out.summary);
  } catch (const ConfigError& e) {
    if (e.file().empty()) throw e.with_file(rq.scenario.label);
    throw;
  }
  return r;
}

py::list warning_texts(const std::vector<schema::Warning>& warnings) {
  py::list out;
  for (const auto& w : warnings) out.append(w.text());
  return out;
}

py::dict record_to_py(RunRecord& r) {
  py::dict out;
  out["warnings"] = warning_texts(r.prep.warnings);
  out["name"] = r.prep.setup.name;
  out["scenario"] = r.prep.file;
  out["model"] = r.prep.setup.model;
  out["inputs"] = json_text_to_py(r.prep.inputs_json);
  out["report"] = r.prep.report;
  if (!r.prep.impossible.empty()) {
    out["status"] = "impossible";
    out["message"] = r.prep.impossible;
    out["series"] = py::dict();
    out["memory_maps"] = py::dict();
    out["units"] = py::dict();
    out["columns"] = py::list();
    out["events"] = py::list();
    out["verdict"] = py::none();
    out["summary"] = py::dict();
    return out;
  }
  const sim::Model& model = *r.prep.model;
  const auto& outs = model.output_variables();
  py::dict series, units;
  py::list columns;
  series["t_s"] = array_of(r.t);
  units["t_s"] = "s";
  columns.append(py::dict(py::arg("name") = "t_s", py::arg("unit") = "s", py::arg("doc") = "time"));
  const py::object np_array = py::module_::import("numpy").attr("array");
  for (std::size_t j = 0; j < r.kept.size(); ++j) {
    const auto& v = outs[r.kept[j]];
    units[py::str(v.name)] = v.unit;
    columns.append(py::dict(py::arg("name") = v.name, py::arg("unit") = v.unit, py::arg("doc") = v.doc));
    if (v.unit == "mode") {
      py::list names;
      for (double m : r.cols[j]) names.append(std::string(model.mode_name(static_cast<int>(m))));
      series[py::str(v.name)] = np_array(names);
    } else {
      series[py::str(v.name)] = array_of(r.cols[j]);
    }
    std::vector<double>().swap(r.cols[j]);  // free as we go: batches can be large
  }
  out["status"] = sim::to_string(r.res.status);
  out["message"] = r.res.message;
  out["t_end_s"] = r.res.t_end;
  out["series"] = series;
  out["units"] = units;
  out["columns"] = columns;
  out["events"] = events_list(model, r.res.events);
  out["verdict"] = verdict_dict(r.res.verdict);
  py::dict summary;
  for (const auto& sv : r.summary) summary[py::str(sv.name)] = sv.value ? py::object(py::float_(*sv.value)) : py::none();
  out["summary"] = summary;
  // memory maps: {name: {column: array}} (the rut map of a soft-soil run; docs/columns.md)
  py::dict maps;
  const auto infos = model.memory_maps();
  for (std::size_t k = 0; k < infos.size() && k < r.maps.size(); ++k) {
    const auto& cols = infos[k].columns;
    const std::size_t rows = cols.empty() ? 0 : r.maps[k].size() / cols.size();
    py::dict table;
    for (std::size_t c = 0; c < cols.size(); ++c) {
      std::vector<double> v(rows);
      for (std::size_t i = 0; i < rows; ++i) v[i] = r.maps[k][i * cols.size() + c];
      table[py::str(cols[c].name)] = array_of(v);
    }
    maps[py::str(infos[k].name)] = table;
    std::vector<double>().swap(r.maps[k]);
  }
  out["memory_maps"] = maps;
  out["final_state"] = named(model, r.res.final_state);
  out["final_mode"] = std::string(model.mode_name(r.res.final_mode));
  out["solver"] = py::dict(py::arg("steps") = r.res.stats.steps, py::arg("rejected_steps") = r.res.stats.rejected_steps,
                           py::arg("rhs_evaluations") = r.res.stats.rhs_evaluations);
  return out;
}

py::list run_batch(const std::vector<io::Document>& scenarios, const std::vector<std::vector<std::string>>& overrides,
                   std::optional<double> output_interval_s, std::optional<std::vector<std::string>> columns,
                   unsigned threads, bool strict) {
  if (!overrides.empty() && overrides.size() != scenarios.size())
    throw ConfigError({}, "overrides", "expected one override list per scenario");
  // Each worker turns its finished case into Python objects itself, holding the GIL only for that:
  // the conversion of one case overlaps the simulation of the others instead of running serially
  // after them all (and a case's arrays are freed as soon as they are converted).
  py::list out(scenarios.size());
  {
    py::gil_scoped_release release;
    const io::CacheScope cache;  // each file parsed once per thread, shared calibrations (as in a sweep)
    analysis::parallel_for(scenarios.size(), threads, [&](std::size_t i) {
      const RunRequest rq{scenarios[i], overrides.empty() ? std::vector<std::string>{} : overrides[i]};
      RunRecord r = run_one(rq, output_interval_s, columns, strict);
      const py::gil_scoped_acquire gil;
      out[i] = record_to_py(r);
    });
  }
  return out;
}

// Inputs read on this thread while a `with Loading(strict)` block runs: their plausibility warnings
// (errors when strict), for the Python functions that read files on the calling thread.
class PyLoading {
 public:
  explicit PyLoading(bool strict) : strict_(strict) {}
  PyLoading& enter() {
    collector_.emplace(strict_, kStrictSwitch);
    return *this;
  }
  void exit(const py::object&, const py::object&, const py::object&) {
    if (collector_) texts_ = collector_->warnings();
    collector_.reset();
  }
  py::list warnings() const { return warning_texts(collector_ ? collector_->warnings() : texts_); }

 private:
  bool strict_;
  std::optional<io::WarningCollector> collector_;
  std::vector<schema::Warning> texts_;
};

// ---------------------------------------------------------------- the step API

struct ScenarioImpossible : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class PySimulator {
 public:
  PySimulator(const io::Document& scenario, const std::vector<std::string>& overrides)
      : prep_(analysis::prepare_scenario(scenario, overrides)) {
    if (!prep_.impossible.empty()) throw ScenarioImpossible(prep_.file + ": " + prep_.impossible);
    sim_ = std::make_unique<sim::Simulator>(*prep_.model, prep_.setup.integrator);
  }
  void initialize(double t0) {
    std::lock_guard lock(mutex_);
    sim_->initialize(t0);
    initialized_ = true;
  }
  bool advance_to(double t) {
    py::gil_scoped_release release;
    std::lock_guard lock(mutex_);
    need_initialized();
    if (!(t >= sim_->time()) || !std::isfinite(t))
      throw ConfigError({}, "t_s",
                        fmt::format("advance_to(t_s={}): expected a finite time >= the current time {} s (the "
                                    "simulator only goes forward; initialize() starts again)",
                                    t, sim_->time()));
    return sim_->advance_to(t);
  }
  void set_input(const std::string& name, double value) {
    std::lock_guard lock(mutex_);
    sim_->set_input(name, value);
  }
  double time() const {
    std::lock_guard lock(mutex_);
    return sim_->time();
  }
  py::array_t<double> state() const {
    std::lock_guard lock(mutex_);
    const auto x = sim_->state();
    return py::array_t<double>(static_cast<py::ssize_t>(x.size()), x.data());
  }
  std::string mode() const {
    std::lock_guard lock(mutex_);
    return std::string(prep_.model->mode_name(sim_->mode()));
  }
  py::dict outputs() {
    std::lock_guard lock(mutex_);
    need_initialized();
    const auto y = sim_->outputs();
    const auto& outs = prep_.model->output_variables();
    py::dict d;
    for (std::size_t k = 0; k < y.size(); ++k) {
      if (outs[k].unit == "mode") d[py::str(outs[k].name)] = std::string(prep_.model->mode_name(static_cast<int>(y[k])));
      else d[py::str(outs[k].name)] = y[k];
    }
    return d;
  }
  py::array_t<double> output_array() {
    std::lock_guard lock(mutex_);
    need_initialized();
    return array_of(sim_->outputs());
  }
  double output(const std::string& name) {
    std::lock_guard lock(mutex_);
    need_initialized();
    return sim_->output(name);
  }
  std::string status() const {
    std::lock_guard lock(mutex_);
    return sim::to_string(sim_->status());
  }
  std::string message() const {
    std::lock_guard lock(mutex_);
    return sim_->message();
  }
  py::dict verdict() const {
    std::lock_guard lock(mutex_);
    return verdict_dict(sim_->verdict());
  }
  py::list events() const {
    std::lock_guard lock(mutex_);
    return events_list(*prep_.model, sim_->events());
  }
  py::dict stats() const {
    std::lock_guard lock(mutex_);
    const auto& s = sim_->stats();
    return py::dict(py::arg("steps") = s.steps, py::arg("rejected_steps") = s.rejected_steps,
                    py::arg("rhs_evaluations") = s.rhs_evaluations);
  }
  const analysis::PreparedScenario& prepared() const { return prep_; }

 private:
  void need_initialized() const {
    if (!initialized_) throw std::logic_error("Simulator: call initialize() first");
  }
  analysis::PreparedScenario prep_;
  std::unique_ptr<sim::Simulator> sim_;
  bool initialized_ = false;
  mutable std::mutex mutex_;  // advance_to runs without the GIL: another Python thread may call in meanwhile
};

// ---------------------------------------------------------------- steady state

// A terrain from its document (or hard ground), with the friction and rolling-resistance shortcuts and
// `terrain.` overrides applied; messages name where each value came from.
Terrain steady_terrain(const std::optional<io::Document>& doc, std::optional<double> mu, std::optional<double> srr,
                       std::vector<std::string> sets) {
  Terrain t = doc ? load_terrain(*doc) : default_hard_ground();
  if (mu) sets.push_back("friction_coefficient=" + py::repr(py::float_(*mu)).cast<std::string>());
  if (srr) sets.push_back("specific_rolling_resistance=" + py::repr(py::float_(*srr)).cast<std::string>());
  for (const auto& kv : sets) {
    const auto eq = kv.find('=');
    std::string implausible;
    try {
      if (eq == std::string::npos) throw ConfigError({}, kv, "expected key=value");
      implausible = schema::set_field(t, kv.substr(0, eq), kv.substr(eq + 1));
    } catch (const ConfigError& e) {
      throw ConfigError(doc ? doc->label + " (overrides)" : "overrides", "terrain." + e.field(), e.problem());
    }
    if (!implausible.empty())
      io::report_override_warning(doc ? doc->label : "terrain", "terrain." + kv.substr(0, eq), implausible, nullptr);
  }
  return t;
}

py::dict steady_sweep(const io::Document& vehicle_doc, std::vector<double> steer_ratios, std::vector<double> radii_m,
                      double speed_mps, double gradient_deg, double acceleration_mps2,
                      std::optional<double> available_power_kW, std::optional<io::Document> terrain_doc,
                      std::optional<double> mu, std::optional<double> srr, const std::vector<std::string>& overrides) {
  std::vector<std::string> veh, ter;
  for (const auto& kv : overrides) {
    if (kv.rfind("vehicle.", 0) == 0) veh.push_back(kv.substr(8));
    else if (kv.rfind("terrain.", 0) == 0) ter.push_back(kv.substr(8));
    else throw ConfigError("overrides", kv, "expected vehicle.<field>=value or terrain.<field>=value");
  }
  const Vehicle v = load_vehicle(vehicle_doc, veh);
  const Terrain t = steady_terrain(terrain_doc, mu, srr, ter);
  if (steer_ratios.empty() == radii_m.empty())
    throw ConfigError("arguments", "steer_ratios", "give exactly one of steer_ratios and radii_m");
  std::vector<steady::SteadyCase> cases;
  for (double x : steer_ratios.empty() ? radii_m : steer_ratios) {
    steady::SteadyCase c;
    (steer_ratios.empty() ? c.radius_m : c.steer_ratio) = x;
    c.speed_mps = speed_mps;
    c.gradient_deg = gradient_deg;
    c.acceleration_mps2 = acceleration_mps2;
    c.available_power_kW = available_power_kW;
    cases.push_back(c);
  }
  std::vector<steady::SteadyResult> rs;
  std::optional<steady::Model> model;
  {
    py::gil_scoped_release release;
    try {
      model.emplace(v, t);
    } catch (const ConfigError& e) {
      const bool in_terrain = e.field().rfind("terrain.", 0) == 0;
      throw ConfigError(in_terrain ? (terrain_doc ? terrain_doc->label : "terrain") : vehicle_doc.label, e.field(),
                        e.problem());
    }
    try {
      rs = model->solve_batch(cases);
    } catch (const ConfigError& e) {
      throw ConfigError("arguments", e.field(), e.problem());
    }
  }
  py::dict out, units, docs;
  py::list status, message;
  for (const auto& r : rs) {
    status.append(steady::to_string(r.status));
    message.append(r.message);
  }
  for (const auto& c : steady::result_columns()) {
    std::vector<double> col;
    for (std::size_t i = 0; i < rs.size(); ++i) col.push_back(steady::table_cell(c, rs[i], cases[i]).value_or(std::nan("")));
    out[c.name] = array_of(col);
    units[c.name] = c.unit;
    docs[c.name] = c.doc;
  }
  std::vector<bool> beyond;
  for (const auto& r : rs) beyond.push_back(r.beyond_low_speed_validity);
  out["beyond_low_speed_validity"] = py::module_::import("numpy").attr("array")(beyond);
  out["status"] = status;
  out["message"] = message;
  out["units"] = units;
  out["docs"] = docs;
  out["geometric_ratio"] = model->geometric_ratio();
  out["operating_condition_limit_at_ratio"] = model->operating_condition_limit();
  out["vehicle"] = json_to_py(io::to_json(v));
  out["terrain"] = json_to_py(io::to_json(t));
  return out;
}

// ---------------------------------------------------------------- the stationary circle

py::dict stationary_circle(const io::Document& scenario, const std::vector<std::string>& overrides) {
  std::optional<dynamics::PreparedRun> prep;
  {
    py::gil_scoped_release release;
    prep.emplace(dynamics::prepare_run(scenario, overrides));
  }
  if (prep->calibration.empty())
    throw ConfigError(scenario.label, "stationary_calibration", "the scenario has no stationary_calibration group");
  py::dict out;
  for (const auto& [k, v] : prep->calibration) out[py::str(k)] = v;
  out["status"] = prep->calibration_status;
  out["reason"] = prep->calibration_failure;
  return out;
}

py::dict schema_of(const std::string& which, const std::string& model) {
  return rows_to_dict(analysis::describe_schema(which, model));
}

// f applied to a number (a float back) or to every element of an array or list (an array of its shape
// back), in C++: numpy habits without a Python loop.
py::object elementwise(double (*f)(double), const py::object& x) {
  if (py::isinstance<py::float_>(x) || py::isinstance<py::int_>(x)) return py::float_(f(x.cast<double>()));
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(x);
  if (!a) throw py::type_error("expected a number or an array of numbers");
  std::vector<py::ssize_t> shape(a.shape(), a.shape() + a.ndim());
  py::array_t<double> out(shape);
  double* o = out.mutable_data();
  const double* in = a.data();
  for (py::ssize_t k = 0; k < a.size(); ++k) o[k] = f(in[k]);
  return out;
}

// `strict_switch`: how the caller asks for --strict, named in its errors (trackdyn.sweep: "strict=True").
int cli_main(std::vector<std::string> args, const std::string& strict_switch) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  py::gil_scoped_release release;
  auto& policy = io::load_policy();
  struct Restore {
    std::string& s;
    std::string saved;
    ~Restore() { s = saved; }
  } restore{policy.strict_switch, policy.strict_switch};
  policy.strict_switch = strict_switch;
  return cli::run_cli(static_cast<int>(args.size()), argv.data());
}
}  // namespace

PYBIND11_MODULE(_trackdyn, m) {
  m.doc() = "The compiled half of trackdyn; use the functions of the trackdyn package (help(trackdyn)).";
  m.attr("__version__") = std::string(trackdyn::version());
  m.attr("__git_commit__") = std::string(trackdyn::git_commit());
  py::register_exception<ConfigError>(m, "ConfigError", PyExc_ValueError);
  py::register_exception<ScenarioImpossible>(m, "ScenarioImpossible", PyExc_RuntimeError);

  py::class_<io::Document>(m, "Document")
      .def_static("file", [](const std::string& path) { return io::Document(path); }, py::arg("path"))
      .def_static("in_memory", &io::Document::in_memory, py::arg("text"), py::arg("label"), py::arg("base_dir"))
      .def_readonly("label", &io::Document::label)
      .def("__repr__", [](const io::Document& d) { return "<trackdyn document " + d.label + ">"; });

  m.def("run_batch", &run_batch, py::arg("scenarios"), py::arg("overrides"), py::arg("output_interval_s"),
        py::arg("columns"), py::arg("threads"), py::arg("strict"));
  py::class_<PyLoading>(m, "Loading", "with Loading(strict) as w: inputs read on this thread; w.warnings")
      .def(py::init<bool>(), py::arg("strict"))
      .def("__enter__", &PyLoading::enter, py::return_value_policy::reference)
      .def("__exit__", &PyLoading::exit)
      .def_property_readonly("warnings", &PyLoading::warnings);
  m.def("steady_sweep", &steady_sweep, py::arg("vehicle"), py::arg("steer_ratios"), py::arg("radii_m"),
        py::arg("speed_mps"), py::arg("gradient_deg"), py::arg("acceleration_mps2"), py::arg("available_power_kW"),
        py::arg("terrain"), py::arg("mu"), py::arg("srr"), py::arg("overrides"));
  m.def("stationary_circle", &stationary_circle, py::arg("scenario"), py::arg("overrides"));
  m.def("columns", [](const io::Document& d, const std::vector<std::string>& o) {
    return variables(analysis::prepare_scenario(d, o).model->output_variables(), true);
  }, py::arg("scenario"), py::arg("overrides"));
  m.def("inputs", [](const io::Document& d, const std::vector<std::string>& o) {
    return variables(analysis::prepare_scenario(d, o).model->input_variables(), false);
  }, py::arg("scenario"), py::arg("overrides"));
  m.def("scenario_inputs", [](const io::Document& d, const std::vector<std::string>& o) {
    return json_text_to_py(analysis::prepare_scenario(d, o).inputs_json);
  }, py::arg("scenario"), py::arg("overrides"));
  m.def("load_vehicle", [](const io::Document& d, const std::vector<std::string>& o) { return json_to_py(io::to_json(load_vehicle(d, o))); },
        py::arg("vehicle"), py::arg("overrides"));
  m.def("load_terrain", [](const io::Document& d, const std::vector<std::string>& o) { return json_to_py(io::to_json(load_terrain(d, o))); },
        py::arg("terrain"), py::arg("overrides"));
  m.def("schema", &schema_of, py::arg("which"), py::arg("model"));
  m.def("schemas", [] {
    py::dict d;
    for (const auto& e : analysis::schemas()) d[py::str(std::string(e.name))] = std::string(e.doc);
    return d;
  });
  m.def("models", [] {
    py::dict d;
    for (const auto& e : analysis::models()) d[py::str(std::string(e.name))] = std::string(e.doc);
    return d;
  });
  m.def("steady_charts", [] {
    const auto c = steady::make_charts();
    return py::dict(py::arg("track") = c.track, py::arg("track_forces") = c.track_forces,
                    py::arg("level_ground") = c.level_ground, py::arg("limit") = c.limit);
  });
  m.def("track_force", [](const py::object& x) { return elementwise(&steady::track_force, x); }, py::arg("beta"));
  m.def("slew_moment", [](const py::object& x) { return elementwise(&steady::slew_moment, x); }, py::arg("beta"));
  m.def("slip_radius", [](const py::object& x) { return elementwise(&steady::slip_radius, x); }, py::arg("track_force"));
  m.def("suggest", [](const std::string& name, const std::vector<std::string>& known) { return schema::suggest(name, known); },
        py::arg("name"), py::arg("known"));
  m.def("cli_main", &cli_main, py::arg("argv"), py::arg("strict_switch") = "--strict");

  py::class_<PySimulator>(m, "Simulator", "The step API of a prepared scenario (see trackdyn.Simulator).")
      .def(py::init<const io::Document&, const std::vector<std::string>&>(), py::arg("scenario"), py::arg("overrides"))
      .def("initialize", &PySimulator::initialize, py::arg("t0") = 0.0,
           "Start at time t0 (s) from the model's initial state; resolves the mode and clears events and verdict.")
      .def("advance_to", &PySimulator::advance_to, py::arg("t_s"),
           "Integrate to time t_s (s, >= time). Returns False once the run has failed (status and message say "
           "why; time and state are where it failed). Releases the GIL.")
      .def("set_input", &PySimulator::set_input, py::arg("name"), py::arg("value"),
           "Change a declared input (see input_variables, in its unit) from now on; NaN hands it back to the "
           "model's own schedule. The integration restarts at the current time.")
      .def_property_readonly("time", &PySimulator::time, "Current time in s.")
      .def_property_readonly("state", &PySimulator::state,
                             "Current state vector (numpy array, order and units of state_variables).")
      .def_property_readonly("mode", &PySimulator::mode, "Current discrete mode by name (e.g. 'brake_locked').")
      .def("outputs", &PySimulator::outputs,
           "Every declared output at the current time: {name: value} in the units of output_variables (mode "
           "outputs as names).")
      .def("output_array", &PySimulator::output_array,
           "Every declared output at the current time as a numpy array in output_variables order (modes as "
           "their numbers).")
      .def("output", &PySimulator::output, py::arg("name"), "One declared output at the current time, in its unit.")
      .def_property_readonly("status", &PySimulator::status,
                             "'completed', 'unstable' (the model's monitor judged the run unstable so far) or "
                             "'integrator_failed'.")
      .def_property_readonly("message", &PySimulator::message, "Why the run failed or is unstable ('' otherwise).")
      .def_property_readonly("verdict", &PySimulator::verdict,
                             "{unstable, since_s (s, None if never), reason, indicator, indicator_max, terminal (the run ended there: "
                             "the vehicle tips over)}.")
      .def_property_readonly("events", &PySimulator::events, "Events so far: [{t_s, what, mode, state}].")
      .def_property_readonly("stats", &PySimulator::stats, "Integrator work: {steps, rejected_steps, rhs_evaluations}.")
      .def_property_readonly("duration_s", [](const PySimulator& s) { return s.prepared().setup.duration_s; },
                             "The scenario's duration_s (s).")
      .def_property_readonly("output_interval_s", [](const PySimulator& s) { return s.prepared().setup.output_interval_s; },
                             "The scenario's output interval (s).")
      .def_property_readonly("name", [](const PySimulator& s) { return s.prepared().setup.name; }, "The scenario's name.")
      .def_property_readonly("warnings", [](const PySimulator& s) { return warning_texts(s.prepared().warnings); },
                             "Plausibility warnings of the scenario's inputs (valid values outside their plausible range).")
      .def_property_readonly("model", [](const PySimulator& s) { return s.prepared().setup.model; },
                             "The transient model ('planar', 'ride', ...).")
      .def_property_readonly("state_variables", [](const PySimulator& s) { return variables(s.prepared().model->state_variables(), false); },
                             "The states: [{name, unit, doc}].")
      .def_property_readonly("output_variables", [](const PySimulator& s) { return variables(s.prepared().model->output_variables(), false); },
                             "The declared outputs: [{name, unit, doc}] (the CSV columns after t_s).")
      .def_property_readonly("input_variables", [](const PySimulator& s) { return variables(s.prepared().model->input_variables(), false); },
                             "The inputs set_input can change: [{name, unit, doc}].");
}
