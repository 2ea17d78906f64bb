// `trackdyn run`: one transient scenario (track module of Thuvesen 1997 + planar hull + drive), streamed CSV,
// JSON summary, optional plots. `trackdyn study timestep`: fixed-step convergence (Thuvesen 1997, Figs. 6.6-6.7).
#include "run_command.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <chrono>
#include <numbers>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_checks.hpp"
#include "cli_common.hpp"
#include "provenance.hpp"
#include "trackdyn/scenarios/registry.hpp"
#include "trackdyn/analysis/run.hpp"
#include "trackdyn/analysis/cell_maps.hpp"
#include "trackdyn/scenarios/planar_scenario.hpp"
#include "trackdyn/io/csv_format.hpp"
#include "trackdyn/core/version.hpp"
#include "trackdyn/io/json.hpp"

namespace trackdyn::cli {

namespace {
namespace dyn = trackdyn::dynamics;

// A declared column list as summary.json lists it: [{name, unit, doc}, ...], after `first` if given.
nlohmann::json columns_json(const VariableList& columns, const nlohmann::json& first = nullptr) {
  auto out = nlohmann::json::array();
  if (!first.is_null()) out.push_back(first);
  for (const auto& v : columns) out.push_back({{"name", v.name}, {"unit", v.unit}, {"doc", v.doc}});
  return out;
}

// A declared column list as the Markdown table `trackdyn columns` prints (modes are written as names),
// after a `t_s` row when `with_time`.
void print_column_table(const VariableList& columns, bool with_time = false) {
  fmt::print("| column | unit | meaning |\n|---|---|---|\n{}", with_time ? "| `t_s` | s | time |\n" : "");
  for (const auto& v : columns) fmt::print("| `{}` | {} | {} |\n", v.name, v.unit == "mode" ? "name" : v.unit, v.doc);
}

struct RunOptions {
  std::vector<std::string> scenarios;
  std::string scenario, out_dir;
  std::vector<std::string> sets;
  std::string cell_maps;  // --cell-maps T1,T2,...
  std::vector<std::string> columns;  // --columns: the outputs timeseries.csv holds (empty: all)
  bool plot = false, quiet = false;
  double max_csv_bytes = 2e9;  // refused before starting above this estimate
};

// --cell-maps T1,T2,...: the shear displacement and stress of every contact cell at these times
// (shear_cells contact only), one cells_t<T>.csv each (columns: dynamics::cell_map_columns(), listed
// in summary.json). Everything is checked by plan(), before any output is written.
struct CellMaps {
  std::vector<double> times;
  std::vector<std::pair<std::string, std::string>> files;  // file name, CSV text
  const dynamics::PlanarModel* model = nullptr;
  std::size_t rows_per_map = 0;  // cells of both tracks

  static CellMaps plan(const std::string& option, const analysis::PreparedScenario& prep, bool has_out) {
    CellMaps m;
    if (option.empty()) return m;
    if (!has_out) throw UsageError("--cell-maps needs --out DIR");
    try {
      m.model = &dynamics::cell_map_model(*prep.model);
    } catch (const ConfigError& e) {
      throw UsageError(fmt::format("option --cell-maps: {}: {}", prep.file, e.problem()));
    }
    m.rows_per_map = 2 * dynamic_cast<const contact::ShearCellsContact&>(*m.model->vehicle().contact).cell_count();
    m.times = parse_values(option, "--cell-maps", kDefaultMaxCases, "one cells_t<T>.csv each: use a larger STEP",
                           "map times");
    std::sort(m.times.begin(), m.times.end());
    m.times.erase(std::unique(m.times.begin(), m.times.end()), m.times.end());
    for (double t : m.times)
      if (!(t >= 0.0 && t <= prep.setup.duration_s))
        throw UsageError(fmt::format("option --cell-maps: {:g} s is outside the run, [0, {:g}] s", t, prep.setup.duration_s));
    return m;
  }
  // The CSV text of all maps, estimated as timeseries.csv is (kCsvBytesPerValue per value).
  double bytes_estimate() const;
  sim::Snapshots snapshots() {
    if (times.empty()) return {};
    return {times, [this](const sim::Sample& s) {
              files.emplace_back(fmt::format("cells_t{}.csv", s.t), dynamics::cell_map_csv(dynamics::cell_map(*model, s.t, s.x, s.mode)));
            }, {}};
  }
  void write(const OutputDir& out) const {
    for (const auto& [name, text] : files) out.write(name, text);
  }
  nlohmann::json json() const {
    auto names = nlohmann::json::array();
    for (const auto& f : files) names.push_back(f.first);
    return {{"times_s", times}, {"files", names}, {"columns", columns_json(dynamics::cell_map_columns())}};
  }
};

// A generous width of one value in a CSV file (digits, sign, exponent, comma), for the size estimates.
constexpr double kCsvBytesPerValue = 12.0;

double CellMaps::bytes_estimate() const {
  return static_cast<double>(times.size()) * static_cast<double>(rows_per_map + 1) * kCsvBytesPerValue *
         static_cast<double>(dynamics::cell_map_columns().size());
}

// The model's memory maps (e.g. rut_map.csv of a soft-soil run: sim::Model::memory_maps), written
// with --out as <name>.csv from the data the run ended with; listed in summary.json.
struct MemoryMaps {
  std::vector<sim::MemoryMapInfo> info;
  std::vector<std::vector<double>> rows;  // filled at the end of the run

  static MemoryMaps plan(const analysis::PreparedScenario& prep, bool has_out) {
    MemoryMaps m;
    if (has_out) m.info = prep.model->memory_maps();
    return m;
  }
  // A map's largest size (its max_rows), estimated as timeseries.csv is.
  static double bytes_estimate(const sim::MemoryMapInfo& i) {
    return (static_cast<double>(i.max_rows) + 1.0) * kCsvBytesPerValue * static_cast<double>(i.columns.size());
  }
  // Adds the collection at the end of the run to `s`.
  void attach(sim::Snapshots& s, const sim::Model& model) {
    if (info.empty()) return;
    s.at_end = [this, &model](const sim::ModelData& d) {
      rows.clear();
      for (std::size_t k = 0; k < info.size(); ++k) rows.push_back(model.memory_map(k, d));
    };
  }
  std::size_t row_count(std::size_t k) const {
    return k < rows.size() && !info[k].columns.empty() ? rows[k].size() / info[k].columns.size() : 0;
  }
  void write(const OutputDir& out) const {
    for (std::size_t k = 0; k < info.size(); ++k)
      out.write(info[k].name + ".csv", io::table_csv(info[k].columns, k < rows.size() ? rows[k] : std::vector<double>{}));
  }
  nlohmann::json json() const {
    nlohmann::json j = nlohmann::json::object();
    for (std::size_t k = 0; k < info.size(); ++k)
      j[info[k].name] = {{"file", info[k].name + ".csv"}, {"doc", info[k].doc}, {"rows", row_count(k)},
                         {"columns", columns_json(info[k].columns)}};
    return j;
  }
};

// Streams rows to DIR/name.tmp and renames on close: memory stays flat however long the run.
class CsvStream {
 public:
  CsvStream(const std::string& dir, const std::string& name)
      : dir_(dir), final_(dir + "/" + name), tmp_(final_ + ".tmp") {
    register_temp_file(tmp_);  // an interrupted run removes it (signal handler)
    errno = 0;
    f_ = std::fopen(tmp_.c_str(), "w");
    if (!f_) {
      const int err = errno ? errno : EIO;
      unregister_temp_file(tmp_);
      throw UsageError(fmt::format("cannot write {}: {}", dir_, std::strerror(err)));
    }
    // The table comes in whole chunks (io::OutputCsv): each is one write(2), not split by stdio's buffer.
    std::setvbuf(f_, nullptr, _IONBF, 0);
  }
  ~CsvStream() {  // not closed: the run ended by an exception (bad input found late): nothing is left
    if (!f_) return;
    std::fclose(f_);
    std::remove(tmp_.c_str());
    unregister_temp_file(tmp_);
  }
  CsvStream(const CsvStream&) = delete;
  CsvStream& operator=(const CsvStream&) = delete;
  void write(std::string_view b) {
    if (ok_ && std::fwrite(b.data(), 1, b.size(), f_) != b.size()) fail();
  }
  void close() {
    if (std::fclose(f_) != 0 && ok_) fail();
    f_ = nullptr;
    if (ok_ && std::rename(tmp_.c_str(), final_.c_str()) != 0) fail();
    if (!ok_) std::remove(tmp_.c_str());
    unregister_temp_file(tmp_);
    if (!ok_) throw UsageError(fmt::format("cannot write {}: {}", dir_, std::strerror(err_)));
  }

 private:
  void fail() {
    ok_ = false;
    err_ = errno ? errno : EIO;
  }
  std::string dir_, final_, tmp_;
  int err_ = 0;
  std::FILE* f_ = nullptr;
  bool ok_ = true;
};

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json named_state(const sim::Model& m, const std::vector<double>& x) {
  nlohmann::json j = nlohmann::json::object();
  const auto& vars = m.state_variables();
  for (std::size_t k = 0; k < x.size() && k < vars.size(); ++k) j[vars[k].name] = number_or_null(x[k]);
  return j;
}

// The self-contained echo beside the results: `trackdyn run scenario.yaml` in DIR repeats the run.
// `utc_time`: the run's provenance time (the one in summary.json).
void write_echo(const OutputDir& out, const analysis::PreparedScenario& prep, const std::string& utc_time) {
  for (const auto& f : prep.echo) {
    std::string text = f.text;
    if (f.name == "scenario.yaml")
      text = fmt::format("# {} as run by trackdyn {} on {}: `{}`.\n# Self-contained (every override applied; vehicle and "
                         "terrain files beside it): `trackdyn run scenario.yaml` repeats the run.\n",
                         prep.file, version(), utc_time, command_line()) + text;
    out.write(f.name, text);
  }
}

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

// The summary statistics as JSON (null where a statistic has no value).
// The plausibility warnings of the inputs (also printed to stderr as they are read).
// The report's first line: the scenario's name and the overrides it was run with (as the plots' titles).
std::string run_label(const analysis::PreparedScenario& prep, const RunOptions& o) {
  return analysis::with_overrides(prep.setup.name.empty() ? o.scenario : prep.setup.name, o.sets);
}

nlohmann::json warnings_json(const analysis::PreparedScenario& prep) {
  auto a = nlohmann::json::array();
  for (const auto& w : prep.warnings) a.push_back(w.text());
  return a;
}

nlohmann::json summary_json(const std::vector<analysis::SummaryValue>& values) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& v : values) j[v.name] = v.value ? nlohmann::json(*v.value) : nlohmann::json(nullptr);
  return j;
}

// --columns NAME,...: indices of the declared outputs, in the order given (t_s, always first, may be
// named); empty for all of them.
std::vector<std::size_t> chosen_columns(const std::vector<std::string>& names, const sim::Model& model,
                                        const std::string& scenario) {
  std::vector<std::size_t> kept;
  const auto& outs = model.output_variables();
  for (const auto& name : names) {
    if (name == "t_s") continue;
    if (name.empty() || name.front() == '-')  // an empty list (--columns ,) takes the next option as its value
      throw UsageError(fmt::format("option --columns: expected output names separated by commas, got {}",
                                   name.empty() ? "an empty name" : "the option '" + name + "' (an empty list?)"));
    const auto k = find_variable(outs, name);
    if (!k)
      throw UsageError(fmt::format("option --columns: {} has no output column '{}' (`trackdyn columns {}` lists them)",
                                   scenario, name, scenario));
    if (std::find(kept.begin(), kept.end(), *k) != kept.end())
      throw UsageError(fmt::format("option --columns: '{}' is named twice", name));
    kept.push_back(*k);
  }
  if (!names.empty() && kept.empty()) throw UsageError("option --columns: name at least one output besides t_s");
  return kept;
}

// Output decided before starting, against --max-csv-bytes: timeseries.csv (rows on the grid, events add
// a few) and the cell maps (every cell of both tracks at each time), at a generous width per value.
void check_output_bytes(const RunOptions& o, const std::string& scenario, const analysis::PreparedScenario& prep,
                        const CellMaps& maps, const MemoryMaps& memory, std::size_t outputs) {
  const double interval = prep.setup.output_interval_s;
  const double rows_est = interval > 0.0 ? prep.setup.duration_s / interval + 2.0 : 2.0;
  const double csv_bytes = rows_est * kCsvBytesPerValue * static_cast<double>(outputs + 1);
  if (csv_bytes > o.max_csv_bytes)
    throw UsageError(fmt::format("{}: output.interval_s = {:g} s over duration_s = {:g} s gives {} rows, about {} of CSV, "
                                 "more than --max-csv-bytes = {}: use a longer output.interval_s",
                                 scenario, interval, prep.setup.duration_s, count_text(rows_est), bytes_text(csv_bytes),
                                 bytes_text(o.max_csv_bytes)));
  const double map_bytes = maps.bytes_estimate();
  if (csv_bytes + map_bytes > o.max_csv_bytes)
    throw UsageError(fmt::format("{}: --cell-maps {} gives {} maps of {} cells each, about {} of CSV ({} with timeseries.csv), "
                                 "more than --max-csv-bytes = {}: use fewer --cell-maps times or fewer cells "
                                 "(contact.shear_cells.cells_along, cells_across)",
                                 scenario, o.cell_maps, maps.times.size(), maps.rows_per_map, bytes_text(map_bytes),
                                 bytes_text(csv_bytes + map_bytes), bytes_text(o.max_csv_bytes)));
  double total = csv_bytes + map_bytes;
  for (const auto& i : memory.info) {
    const double b = MemoryMaps::bytes_estimate(i);
    total += b;
    if (total > o.max_csv_bytes)
      throw UsageError(fmt::format("{}: {}.csv can hold up to {} of CSV ({}; {} with the other files), more than "
                                   "--max-csv-bytes = {}: lower that budget or raise --max-csv-bytes",
                                   scenario, i.name, bytes_text(b), i.budget, bytes_text(total), bytes_text(o.max_csv_bytes)));
  }
}

int run_scenario(const RunOptions& o) {
  const auto prep = analysis::prepare_scenario(o.scenario, o.sets);  // all validation before any output
  const sim::Model& model = *prep.model;
  const std::vector<std::size_t> kept = chosen_columns(o.columns, model, o.scenario);
  io::OutputCsv table(model, kept);  // header and rows (text in memory, streamed to the file in chunks)
  table.set_time_resolution(prep.setup.output_interval_s);
  const VariableList outputs = table.variables();  // the CSV's columns after t_s
  if (!prep.impossible.empty()) {
    // A physical status, not bad input (e.g. no stationary circle for the calibration): the summary says
    // why, and nothing is simulated.
    nlohmann::json j = nlohmann::json::parse(prep.inputs_json);
    j["command"] = "trackdyn run";
    j["scenario_file"] = o.scenario;
    j["status"] = "impossible";
    j["message"] = prep.impossible;
    j["warnings"] = warnings_json(prep);
    j["provenance"] = provenance(o.sets);
    if (!o.out_dir.empty()) {
      const OutputDir dir(o.out_dir);
      dir.write("summary.json", j.dump(2) + "\n");
      write_echo(dir, prep, j["provenance"]["utc_time"].get<std::string>());
    }
    if (!o.quiet)
      fmt::print("trackdyn run: {}\n  status: impossible: {}\n", run_label(prep, o), prep.impossible);
    else
      fmt::print(stderr, "trackdyn: {}\n", prep.impossible);
    return kImpossible;
  }
  try {
    sim::check_budget(prep.options(), prep.model.get());
  } catch (const ConfigError& e) {
    throw e.with_file(o.scenario);
  }
  CellMaps maps = CellMaps::plan(o.cell_maps, prep, !o.out_dir.empty());
  MemoryMaps memory = MemoryMaps::plan(prep, !o.out_dir.empty());
  std::unique_ptr<OutputDir> out;
  std::unique_ptr<CsvStream> csv;
  if (!o.out_dir.empty()) {
    check_output_bytes(o, o.scenario, prep, maps, memory, outputs.size());
    check_output_folder(o.out_dir);
    out = std::make_unique<OutputDir>(o.out_dir);
    csv = std::make_unique<CsvStream>(o.out_dir, "timeseries.csv");
    csv->write(table.header());
  } else if (o.plot) {
    throw UsageError("--plot needs --out DIR");
  } else if (!o.columns.empty()) {
    throw UsageError("--columns needs --out DIR");
  }
  const bool tty = !o.quiet && isatty(STDERR_FILENO);
  long rows = 0;
  auto on_sample = [&](const sim::Sample& s) {
    if (!csv) return;
    table.add_row(s.t, s.y);
    ++rows;
    if (table.full()) {
      csv->write(table.text());
      table.clear();
    }
  };
  auto on_progress = [&](double f) { fmt::print(stderr, "\r  simulating {:5.1f} %", 100.0 * f); };
  const double c0 = cpu_seconds();
  // With --columns only those outputs (and the summary's) are computed at a sample.
  sim::Snapshots snapshots = maps.snapshots();
  memory.attach(snapshots, model);
  const auto outcome = analysis::run_prepared(prep, csv ? sim::SampleObserver(on_sample) : sim::SampleObserver(),
                                              tty ? sim::ProgressObserver(on_progress) : sim::ProgressObserver(),
                                              snapshots, kept);
  const auto& res = outcome.result;
  const double cpu = cpu_seconds() - c0;
  if (tty) fmt::print(stderr, "\r                          \r");
  if (csv) {
    csv->write(table.text());
    csv->close();
  }

  const auto status = res.status;
  const std::string& message = res.message;
  nlohmann::json j = nlohmann::json::parse(prep.inputs_json);
  j["command"] = "trackdyn run";
  j["scenario_file"] = o.scenario;
  j["model"] = std::string(model.name());
  j["status"] = sim::to_string(status);
  j["message"] = message;
  j["warnings"] = warnings_json(prep);
  j["stable"] = status == sim::Status::Completed;
  j["t_end_s"] = res.t_end;
  auto events = nlohmann::json::array();
  for (const auto& e : res.events)
    events.push_back({{"t_s", e.t}, {"what", e.what}, {"mode", std::string(model.mode_name(e.mode))}, {"state", named_state(model, e.x)}});
  j["events"] = events;
  j["final"] = {{"state", named_state(model, res.final_state)}, {"mode", std::string(model.mode_name(res.final_mode))}};
  j["verdict"] = {{"unstable", res.verdict.unstable},
                  {"since_s", res.verdict.since_s >= 0 ? nlohmann::json(res.verdict.since_s) : nlohmann::json(nullptr)},
                  {"reason", res.verdict.reason}};
  if (!res.verdict.indicator.empty()) j[res.verdict.indicator] = res.verdict.indicator_max;
  j["summary"] = summary_json(outcome.summary);
  auto methods = nlohmann::json::array();
  for (const auto& m : res.stats.methods) methods.push_back({{"method", m.method}, {"from_s", m.from_s}});
  j["solver"] = {{"steps", res.stats.steps}, {"rejected_steps", res.stats.rejected_steps},
                 {"rhs_evaluations", res.stats.rhs_evaluations}, {"cpu_s", cpu}, {"rows", rows}, {"methods", methods}};
  j["columns"] = columns_json(outputs, {{"name", "t_s"}, {"unit", "s"}, {"doc", "time"}});
  j["provenance"] = provenance(o.sets);
  if (!maps.times.empty()) j["cell_maps"] = maps.json();
  if (!memory.info.empty()) j["memory_maps"] = memory.json();
  if (out) {
    maps.write(*out);
    memory.write(*out);
    out->write("summary.json", j.dump(2) + "\n");
    write_echo(*out, prep, j["provenance"]["utc_time"].get<std::string>());
  }

  if (!o.quiet) {
    fmt::print("trackdyn run: {}\n", run_label(prep, o));
    for (const auto& line : prep.report) fmt::print("  {}\n", line);
    const auto yaw = find_variable(model.state_variables(), "yaw_rate_radps");
    for (const auto& e : res.events) {
      if (yaw && std::isfinite(e.x[*yaw])) fmt::print("  t = {:8.4f} s  {:<16} yaw rate {:.4f} rad/s\n", e.t, e.what, e.x[*yaw]);
      else fmt::print("  t = {:8.4f} s  {}\n", e.t, e.what);
    }
    fmt::print("  end t = {:.3f} s", res.t_end);
    const nlohmann::json summary = summary_json(outcome.summary);
    for (const auto& [k, v] : summary.items())
      if (v.is_number() && std::isfinite(v.get<double>())) fmt::print(", {} {:.4g}", k, v.get<double>());
    fmt::print("\n  status: {}{}{}\n", sim::to_string(status), message.empty() ? "" : ": ", message);
    std::string used;
    for (const auto& m : res.stats.methods)
      used += fmt::format("{}{} from {:.4g} s", used.empty() ? "" : ", ", m.method, m.from_s);
    fmt::print("  {} steps, {} RHS evaluations, {:.2f} ms CPU{}{}\n", res.stats.steps, res.stats.rhs_evaluations, 1e3 * cpu,
               used.empty() ? "" : "; ", used);
  }
  if (out && o.plot) {
    const int rc = run_plot(model.name() == "planar" ? "run" : "generic", {o.out_dir});
    const int rc_cells = rc == 0 && !maps.files.empty() ? run_plot("cells", {o.out_dir}) : 0;
    if (rc != 0 || rc_cells != 0) {
      fmt::print(stderr, "trackdyn: plotting failed (exit {}); CSV and JSON are complete in {}\n", rc ? rc : rc_cells, o.out_dir);
      return kPlotFailed;
    }
  }
  if (!o.quiet && out) {
    std::string also;
    for (const auto& i : memory.info) also += ", " + i.name + ".csv";
    fmt::print("  wrote {}/timeseries.csv{}, summary.json{}\n", o.out_dir, also, o.plot ? " and PNG plots" : "");
  }
  if (status == sim::Status::IntegratorFailed) {
    if (o.quiet) fmt::print(stderr, "trackdyn: integrator failed: {}\n", message);
    return kInternal;
  }
  if (status == sim::Status::Unstable && o.quiet) fmt::print(stderr, "trackdyn: unstable: {}\n", message);
  return status == sim::Status::Completed ? kOk : kImpossible;
}
}  // namespace

// Several scenarios: each into OUT/<file stem>/, then comparison plots in OUT. Every scenario is
// validated before the first one runs, so bad input still writes nothing.
int run_scenarios(const RunOptions& o) {
  if (o.plot && !o.columns.empty()) throw UsageError("--plot draws from every column: leave out --columns");
  if (o.scenarios.size() == 1) {
    RunOptions one = o;
    one.scenario = o.scenarios.front();
    return run_scenario(one);
  }
  for (const auto& f : o.scenarios) {  // every scenario's options are checked before any runs
    const auto prep = analysis::prepare_scenario(f, o.sets);
    const CellMaps maps = CellMaps::plan(o.cell_maps, prep, !o.out_dir.empty());
    const auto kept = chosen_columns(o.columns, *prep.model, f);  // as run_scenario checks them, impossible or not
    if (!o.out_dir.empty())
      check_output_bytes(o, f, prep, maps, MemoryMaps::plan(prep, true), io::OutputCsv(*prep.model, kept).variables().size());
  }
  if (!o.out_dir.empty()) check_output_folder(o.out_dir);
  int worst = kOk;
  std::vector<std::string> dirs;
  const auto names = unique_output_names(o.scenarios);  // two x.yaml in different folders never share one
  for (std::size_t i = 0; i < o.scenarios.size(); ++i) {
    const auto& f = o.scenarios[i];
    RunOptions one = o;
    one.scenario = f;
    if (!o.out_dir.empty()) {
      one.out_dir = o.out_dir + "/" + names[i];
      dirs.push_back(one.out_dir);
    }
    one.plot = false;
    worst = std::max(worst, run_scenario(one));
  }
  if (o.plot && !o.out_dir.empty()) {
    dirs.push_back("--compare");
    dirs.push_back(o.out_dir);
    if (run_plot("run", dirs) != 0) return kPlotFailed;
  }
  return worst;
}

// The column dictionary of a scenario's model (the declared outputs), as a Markdown table; with
// `cell_maps`, that of its cells_t<T>.csv (run --cell-maps).
int print_columns(const std::string& scenario, const std::vector<std::string>& sets, bool cell_maps = false,
                  bool memory_maps = false) {
  const auto prep = analysis::prepare_scenario(scenario, sets);
  if (memory_maps) {
    const auto maps = prep.model->memory_maps();
    if (maps.empty())
      throw UsageError(fmt::format("{}: the {} model keeps no memory maps here (a rut map needs soft ground: "
                                   "contact.model: soft_soil, or the ride model)",
                                   scenario, prep.model->name()));
    for (const auto& m : maps) {
      fmt::print("{}.csv: {}\n\n", m.name, m.doc);
      print_column_table(m.columns);
    }
    return kOk;
  }
  if (cell_maps) {
    CellMaps::plan("0", prep, true);  // the same checks as run --cell-maps
    print_column_table(dynamics::cell_map_columns());
    return kOk;
  }
  print_column_table(prep.model->output_variables(), true);
  return kOk;
}

void add_run_commands(CLI::App& app, int& exit_code) {
  {
    struct ColumnsOptions {
      std::string scenario;
      std::vector<std::string> sets;
      bool cell_maps = false, memory_maps = false;
    };
    auto co = std::make_shared<ColumnsOptions>();
    auto* c = app.add_subcommand("columns", "print the output columns (name, unit, meaning) a scenario's run writes");
    c->add_option("scenario", co->scenario, "scenario YAML file")->required();
    c->add_option("--set", co->sets, "override a scenario parameter");
    c->add_flag("--cell-maps", co->cell_maps, "the columns of the cell maps (run --cell-maps) instead");
    c->add_flag("--memory-maps", co->memory_maps,
                "the columns of the model's memory maps (rut_map.csv of a soft-soil run) instead");
    c->callback([co, &exit_code] { exit_code = print_columns(co->scenario, co->sets, co->cell_maps, co->memory_maps); });
  }
  auto o = std::make_shared<RunOptions>();
  auto* cmd = app.add_subcommand("run", "run transient scenarios (track module + planar hull + drive)");
  cmd->add_option("scenario", o->scenarios, "scenario YAML file(s); several: one sub-folder each plus comparison plots")
      ->required();
  cmd->add_option("--set", o->sets, "override a scenario parameter, e.g. drive.cletrac.brake_factor=1.4");
  cmd->add_option("--out", o->out_dir,
                  "write timeseries.csv and summary.json to this folder (and the model's memory maps where it keeps "
                  "any: rut_map.csv of a soft-soil run, the terrain memory where the run ended)");
  cmd->add_flag("--plot", o->plot, "also write PNG plots (needs --out)");
  cmd->add_option("--cell-maps", o->cell_maps,
                  "shear_cells contact: write the shear displacement and stress of every contact cell at these times "
                  "(s; list or FROM:TO:STEP) to cells_t<T>.csv (needs --out)");
  cmd->add_option("--columns", o->columns,
                  "write only these output columns to timeseries.csv, in this order after t_s (names as `trackdyn "
                  "columns` lists them; comma-separated or repeated); only they are computed at each sample (needs --out)")
      ->delimiter(',');
  cmd->add_flag("--quiet,-q", o->quiet, "no report on stdout, no progress");
  cmd->add_option("--max-csv-bytes", o->max_csv_bytes,
                  "refuse a run whose CSV files (timeseries.csv, the cell maps and the rut map) could be larger than "
                  "this many bytes "
                  "(estimated before starting; default 2e9)")
      ->check(finite_number(0.0, 1e15, true, "bytes"));
  cmd->callback([o, &exit_code] { exit_code = run_scenarios(*o); });
}

namespace {
// `stationary` and `study timestep` run the planar model's own drive (dynamics::prepare_run): a scenario of
// another model is named as such, not by the first planar field it lacks.
void require_planar(const std::string& scenario, const std::vector<std::string>& sets, const std::string& command) {
  const auto& entry = analysis::scenario_model(scenario, sets);
  if (entry.name != "planar")
    throw ConfigError(scenario, "model",
                      fmt::format("`trackdyn {}` needs a scenario of the planar model (model: planar), this scenario's "
                                  "model is '{}'",
                                  command, entry.name));
}

struct StudyOptions {
  std::string scenario, out_dir, steps = "0.1,0.03,0.01,0.003,0.001,0.0003,0.0001";
  std::vector<std::string> sets;
  bool plot = false, quiet = false;
};

// Fixed-step RK4 at each step size, plus the adaptive reference: yaw rate at the first drive event
// (full braking) and CPU time, as in Thuvesen 1997, Figs. 6.6 and 6.7.
int run_timestep_study(const StudyOptions& o) {
  const auto steps = parse_values(o.steps, "--steps", kDefaultMaxCases, "give fewer step sizes", "step sizes");
  for (double dt : steps) {  // every step is checked before anything runs or is written
    auto check = sim::IntegratorOptions{};
    check.fixed_step_s = dt;
    try {
      schema::validate(check);
    } catch (const ConfigError& e) {
      throw UsageError(fmt::format("option --steps: {}", e.problem()));
    }
  }
  require_planar(o.scenario, o.sets, "study timestep");
  if (o.plot && o.out_dir.empty()) throw UsageError("--plot needs --out DIR");
  auto prep = dynamics::prepare_run(o.scenario, o.sets);
  if (!o.out_dir.empty()) check_output_folder(o.out_dir);  // before the runs, not after them
  if (!prep.calibration_failure.empty()) {
    fmt::print(o.quiet ? stderr : stdout, "{}stationary calibration: {}\n", o.quiet ? "trackdyn: " : "",
               prep.calibration_failure);
    return kImpossible;
  }
  std::unique_ptr<OutputDir> out;
  if (!o.out_dir.empty()) out = std::make_unique<OutputDir>(o.out_dir);
  fmt::memory_buffer csv;
  fmt::format_to(std::back_inserter(csv), "method,step_s,event_time_s,yaw_rate_at_event_radps,cpu_s,steps,rhs_evaluations,status\n");
  if (!o.quiet)
    fmt::print("{:>10} {:>12} {:>14} {:>18} {:>10} {:>9}\n", "method", "step [s]", "event t [s]", "yaw rate [rad/s]",
               "CPU [ms]", "steps");
  auto one = [&](const char* method, double dt, dynamics::SimulationOptions opt) {
    opt.output_interval_s = 0.0;
    const double c0 = cpu_seconds();
    const auto res = dynamics::simulate(prep.model, *prep.drive, opt);
    const double cpu = cpu_seconds() - c0;
    const bool has = !res.events.empty();
    const double te = has ? res.events.front().t : std::nan(""), yr = has ? res.events.front().hull.yaw_rate_radps : std::nan("");
    fmt::format_to(std::back_inserter(csv), "{},{},{},{},{:.6g},{},{},{}\n", method, dt, has ? fmt::format("{:.9g}", te) : "",
                   has ? fmt::format("{:.9g}", yr) : "", cpu, res.steps, res.rhs_evaluations, dynamics::to_string(res.status));
    // No event: "-" in the table (an empty cell in the CSV), never a "nan".
    const auto cell = [&](double v) { return has && std::isfinite(v) ? fmt::format("{:.6f}", v) : std::string("-"); };
    if (!o.quiet)
      fmt::print("{:>10} {:>12.6g} {:>14} {:>18} {:>10.3f} {:>9}  {}\n", method, dt, cell(te), cell(yr), 1e3 * cpu,
                 res.steps, has ? "" : "(no event)");
  };
  auto reference = prep.options;
  reference.integrator.method = dynamics::IntegrationMethod::Dopri5;
  reference.integrator.relative_tolerance = 1e-10;
  reference.integrator.absolute_tolerance = 1e-12;
  one("dopri5", 0.0, reference);
  for (double dt : steps) {
    auto opt = prep.options;
    opt.integrator.method = dynamics::IntegrationMethod::FixedRk4;
    opt.integrator.fixed_step_s = dt;
    one("fixed_rk4", dt, opt);
  }
  if (out) {
    out->write("timestep_study.csv", fmt::to_string(csv));
    out->write("timestep_study.json", nlohmann::json{{"command", "trackdyn study timestep"},
                                                     {"scenario_file", o.scenario},
                                                     {"scenario_name", prep.scenario.name},
                                                     {"vehicle_name", prep.vehicle.name},
                                                     {"results_file", "timestep_study.csv"},
                                                     {"provenance", provenance(o.sets)}}.dump(2) + "\n");
    if (o.plot && run_plot("timestep", {o.out_dir}) != 0) return kPlotFailed;
  }
  return kOk;
}
}  // namespace

// The stationary circle with the drum locked (Thuvesen 1997, sec. 6.2, first manoeuvre): track forces,
// stationary brake torque Mbs and engine torque Mm, the inputs of the brake-turn runs.
int run_stationary(const std::string& scenario, const std::vector<std::string>& sets, const std::string& out_dir,
                   bool quiet) {
  require_planar(scenario, sets, "stationary");
  const auto prep = dynamics::prepare_run(scenario, sets);
  if (!out_dir.empty()) check_output_folder(out_dir);
  if (prep.calibration.empty())
    throw ConfigError(scenario, "stationary_calibration", "the scenario has no stationary_calibration group");
  fmt::memory_buffer text;
  auto it = std::back_inserter(text);
  fmt::format_to(it, "stationary circle, brake locked (U = {:.4f}): {}\n", prep.calibration_value("speed_ratio"),
                 prep.scenario.name);
  nlohmann::json c = nlohmann::json::object();
  for (const auto& [k, v] : prep.calibration) {
    fmt::format_to(it, "  {:<30} {:>14}\n", k, std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string("-"));
    c[k] = v;
  }
  c["status"] = prep.calibration_status;
  fmt::format_to(it, "  {:<30} {:>14}\n", "status", prep.calibration_status);
  if (!prep.calibration_failure.empty()) {
    c["reason"] = prep.calibration_failure;
    fmt::format_to(it, "  {}\n", prep.calibration_failure);
  }
  if (!quiet) fwrite(text.data(), 1, text.size(), stdout);
  if (!out_dir.empty())
    OutputDir(out_dir).write("stationary.json",
                             nlohmann::json{{"scenario_file", scenario}, {"stationary", c}, {"provenance", provenance(sets)}}.dump(2) + "\n");
  // No circle (beyond the friction limit, ...) or an unstable one: computed and reported, exit 3.
  if (prep.calibration_status == "stable") return kOk;
  if (quiet)  // the report is not shown: say on stderr why the exit code is not 0
    fmt::print(stderr, "trackdyn: stationary circle {}{}{}\n", prep.calibration_status,
               prep.calibration_failure.empty() ? "" : ": ", prep.calibration_failure);
  return kImpossible;
}

void add_study_commands(CLI::App& app, int& exit_code) {
  {
    struct StationaryOptions {
      std::string scenario, out;
      std::vector<std::string> sets;
      bool quiet = false;
    };
    auto so = std::make_shared<StationaryOptions>();
    auto* st = app.add_subcommand("stationary", "stationary circle with the steering brake locked: track forces, Mbs, Mm");
    st->add_option("scenario", so->scenario, "scenario YAML with a stationary_calibration group")->required();
    st->add_option("--set", so->sets, "override a scenario parameter");
    st->add_option("--out", so->out, "write stationary.json here");
    st->add_flag("--quiet,-q", so->quiet, "no report on stdout");
    st->callback([so, &exit_code] { exit_code = run_stationary(so->scenario, so->sets, so->out, so->quiet); });
  }
  auto* study = app.add_subcommand("study", "parameter studies");
  study->require_subcommand(1);
  auto o = std::make_shared<StudyOptions>();
  auto* ts = study->add_subcommand("timestep", "fixed-step convergence of the yaw rate at the first drive event (Thuvesen 1997, Figs. 6.6-6.7)");
  ts->add_option("scenario", o->scenario, "scenario YAML file")->required();
  ts->add_option("--steps", o->steps, "fixed step sizes in s (list)");
  ts->add_option("--set", o->sets, "override a scenario parameter");
  ts->add_option("--out", o->out_dir, "write timestep_study.csv here");
  ts->add_flag("--plot", o->plot, "also write PNG plots (needs --out)");
  ts->add_flag("--quiet,-q", o->quiet, "no table on stdout");
  ts->callback([o, &exit_code] { exit_code = run_timestep_study(*o); });
}

}  // namespace trackdyn::cli
