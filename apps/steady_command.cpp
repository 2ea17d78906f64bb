// `trackdyn steady`: the steady-state low-speed skid-steer analysis (Purdy & Wormell 2004) from the shell.
#include "steady_command.hpp"

#include <fmt/format.h>

#include <functional>
#include <map>
#include <nlohmann/json.hpp>

#include "cli_checks.hpp"
#include "cli_common.hpp"
#include "provenance.hpp"
#include "trackdyn/io/json.hpp"
#include "trackdyn/io/yaml.hpp"
#include "trackdyn/models/steady/charts.hpp"
#include "trackdyn/models/steady/columns.hpp"
#include "trackdyn/models/steady/skid_steer.hpp"
#include "trackdyn/io/files.hpp"

namespace trackdyn::cli {

namespace {
struct SteadyOptions {
  std::string vehicle_file, terrain_file, out_dir;
  std::optional<double> mu, srr, accel, power_kW;
  std::string steer_ratio, radius, gradient = "0";
  double speed = 1.0;
  std::vector<std::string> sets;
  bool plot = false, quiet = false;
  bool out_given = false;  // --out was on the command line (an empty value is an error)
  bool steer_given = false, radius_given = false;  // --steer-ratio / --radius were (an empty value is an error)
  std::size_t max_cases = kDefaultMaxCases;
};

using Column = steady::ResultColumn;
const std::vector<Column>& columns() { return steady::result_columns(); }

std::string to_csv(const std::vector<steady::SteadyResult>& rs, const std::vector<steady::SteadyCase>& cases) {
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out), "status");
  for (const auto& c : columns()) fmt::format_to(std::back_inserter(out), ",{}", c.name);
  out.push_back('\n');
  for (std::size_t i = 0; i < rs.size(); ++i) {
    fmt::format_to(std::back_inserter(out), "{}", steady::to_string(rs[i].status));
    for (const auto& c : columns()) {
      if (const auto x = steady::table_cell(c, rs[i], cases[i])) fmt::format_to(std::back_inserter(out), ",{:.10g}", *x);
      else out.push_back(',');  // never inf/nan in a results file
    }
    out.push_back('\n');
  }
  return fmt::to_string(out);
}

// The JSON file is a summary: inputs, limits, status counts, the range of results and every
// non-ok case with its reason. Per-case numbers are in the CSV (one source, no duplication).
nlohmann::json summarise(const std::vector<steady::SteadyResult>& rs, const std::vector<steady::SteadyCase>& cases) {
  nlohmann::json s;
  std::map<std::string, int> counts;
  auto failures = nlohmann::json::array();
  const steady::SteadyResult* lo = nullptr;
  const steady::SteadyResult* hi = nullptr;
  bool beyond = false;
  for (std::size_t i = 0; i < rs.size(); ++i) {
    const auto& r = rs[i];
    ++counts[steady::to_string(r.status)];
    if (!r.ok()) {
      nlohmann::json f{{"case", i}, {"status", steady::to_string(r.status)}, {"message", r.message}};
      if (cases[i].steer_ratio) f["steer_ratio"] = *cases[i].steer_ratio;
      if (cases[i].radius_m) f["radius_m"] = *cases[i].radius_m;
      failures.push_back(std::move(f));
      continue;
    }
    beyond = beyond || r.beyond_low_speed_validity;
    if (!lo || r.radius_m < lo->radius_m) lo = &r;
    if (!hi || r.radius_m > hi->radius_m) hi = &r;
  }
  s["cases"] = rs.size();
  s["status_counts"] = counts;
  s["not_ok"] = failures;
  s["any_beyond_low_speed_validity"] = beyond;
  auto pick = [](const steady::SteadyResult& r) {
    return nlohmann::json{{"steer_ratio", r.steer_ratio}, {"radius_m", r.radius_m},
                          {"torque_outer_Nm", r.torque_outer_Nm}, {"torque_inner_Nm", r.torque_inner_Nm},
                          {"power_regenerative_W", r.power_regenerative_W},
                          {"power_non_regenerative_W", r.power_non_regenerative_W}, {"slip_factor", r.slip_factor}};
  };
  if (lo) {
    s["smallest_radius"] = pick(*lo);
    s["largest_radius"] = pick(*hi);
    s["operating_condition"] = lo->operating_condition;
    s["tracks"] = {{"beta_outer", lo->tracks.beta_outer}, {"beta_inner", lo->tracks.beta_inner},
                   {"force_outer_nd", lo->tracks.force_outer}, {"force_inner_nd", lo->tracks.force_inner},
                   {"moment_outer_nd", lo->tracks.moment_outer}, {"moment_inner_nd", lo->tracks.moment_inner}};
  }
  return s;
}

void print_table(const Vehicle& v, const Terrain& t, const std::vector<steady::SteadyResult>& rs,
                 const std::vector<steady::SteadyCase>& cases) {
  fmt::memory_buffer out;
  auto it = std::back_inserter(out);
  const auto& first = rs.front();
  fmt::format_to(it, "trackdyn steady: {} on {} (mu = {:g})\n", v.name.empty() ? "vehicle" : v.name,
                 t.name.empty() ? "terrain" : t.name, t.mu_longitudinal());
  const auto& c = cases.front();  // the operating condition is the same for every case
  fmt::format_to(it, "speed {:g} m/s, acceleration {}, gradient {:g} deg\n", c.speed_mps,
                 c.available_power_kW ? fmt::format("solved for {:g} kW at the sprockets", *c.available_power_kW)
                                      : fmt::format("{:g} m/s^2", c.acceleration_mps2),
                 c.gradient_deg);
  fmt::format_to(it, "C/L = {:.4f}   X'e limit = +-{:.4f}   X'e = {:.4f}\n\n", first.geometric_ratio,
                 first.operating_condition_limit, first.operating_condition);
  fmt::format_to(it, "{:>8} {:>9} {:>8} {:>8} {:>7} {:>7} {:>9} {:>9} {:>8} {:>8} {:>6} {:>9} {:>9}  {}\n", "n", "R[m]",
                 "beta_o", "beta_i", "X'o", "X'i", "To[kNm]", "Ti[kNm]", "wo[r/s]", "wi[r/s]", "SF", "Preg[kW]",
                 "Pnrg[kW]", "status");
  for (std::size_t i = 0; i < rs.size(); ++i) {
    const auto& r = rs[i];
    if (!r.computed()) {
      const auto show = [](std::optional<double> x) { return x ? fmt::format("{:.3f}", *x) : std::string("-"); };
      fmt::format_to(it, "{:>8} {:>9}  {}: {}\n", show(cases[i].steer_ratio), show(cases[i].radius_m),
                     steady::to_string(r.status), r.message);
      continue;
    }
    fmt::format_to(it, "{:>8.3f} {:>9.3f} {:>8.4f} {:>8.4f} {:>7.4f} {:>7.4f} {:>9.3f} {:>9.3f} {:>8.3f} {:>8.3f} {:>6.4f} {:>9.2f} {:>9.2f}  {}{}\n",
                   r.steer_ratio, r.radius_m, r.tracks.beta_outer, r.tracks.beta_inner, r.tracks.force_outer,
                   r.tracks.force_inner, r.torque_outer_Nm / 1e3, r.torque_inner_Nm / 1e3,
                   r.sprocket_speed_outer_radps, r.sprocket_speed_inner_radps, r.slip_factor,
                   r.power_regenerative_W / 1e3, r.power_non_regenerative_W / 1e3, steady::to_string(r.status),
                   r.beyond_low_speed_validity ? " (lateral acceleration > 0.3 g: beyond low-speed validity)" : "");
    if (!r.ok()) fmt::format_to(it, "{:>8}   {}\n", "", r.message);
  }
  fwrite(out.data(), 1, out.size(), stdout);
}

std::string charts_csv(const std::vector<steady::ChartRow>& rows, const char* header) {
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out), "{}\n", header);
  for (const auto& r : rows) {
    for (std::size_t k = 0; k < r.size(); ++k) fmt::format_to(std::back_inserter(out), "{}{:.10g}", k ? "," : "", r[k]);
    out.push_back('\n');
  }
  return fmt::to_string(out);
}

// Plausibility warnings of values given on the command line: printed and listed, or errors with --strict.
void report(const std::vector<schema::Warning>& warnings) {
  for (const auto& w : warnings) io::report_warning(w);
}

int run_steady(const SteadyOptions& o) {
  const io::WarningCollector collect;  // every warning of the inputs, for steady.json
  // Everything is read and validated before any file is written.
  if (o.out_given && o.out_dir.empty()) throw UsageError("--out: expected a folder name, got an empty string");
  if (o.steer_given && o.steer_ratio.empty())
    throw UsageError("--steer-ratio: expected N, N1,N2,... or FROM:TO:STEP, got an empty string");
  if (o.radius_given && o.radius.empty())
    throw UsageError("--radius: expected R, R1,R2,... or FROM:TO:STEP (m), got an empty string");
  if (o.accel && o.power_kW)
    throw UsageError("give at most one of --accel and --power-kW: with --power-kW the acceleration is the one that "
                     "power supports (solved, not given)");
  std::vector<std::string> vehicle_sets, terrain_sets;
  for (const auto& s : o.sets) {
    if (s.rfind("vehicle.", 0) == 0) vehicle_sets.push_back(s.substr(8));
    else if (s.rfind("terrain.", 0) == 0) terrain_sets.push_back(s.substr(8));
    else throw UsageError(fmt::format("--set {}: expected vehicle.<field>=value or terrain.<field>=value", s));
  }
  for (const auto& kv : terrain_sets) {  // the same value twice: which one wins would be a silent choice
    if (o.mu && kv.rfind("friction_coefficient=", 0) == 0)
      throw UsageError("give the friction coefficient once: --mu or --set terrain.friction_coefficient=..., not both");
    if (o.srr && kv.rfind("specific_rolling_resistance=", 0) == 0)
      throw UsageError("give the specific rolling resistance once: --srr or --set "
                       "terrain.specific_rolling_resistance=..., not both");
  }
  const Vehicle vehicle = load_vehicle(o.vehicle_file, vehicle_sets);  // reports the overrides' warnings too
  Terrain terrain = o.terrain_file.empty() ? default_hard_ground() : load_terrain(o.terrain_file);
  if (o.mu) terrain_sets.push_back(fmt::format("friction_coefficient={}", *o.mu));
  if (o.srr) terrain_sets.push_back(fmt::format("specific_rolling_resistance={}", *o.srr));
  for (const auto& kv : terrain_sets) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) throw UsageError("--set terrain." + kv + ": expected key=value");
    std::string implausible;
    try {
      implausible = schema::set_field(terrain, kv.substr(0, eq), kv.substr(eq + 1));
    } catch (const ConfigError& e) {
      throw ConfigError(o.terrain_file.empty() ? "command line" : o.terrain_file, "terrain." + e.field(), e.problem());
    }
    // The value given here only (the file's own values were checked as it was read).
    if (!implausible.empty())
      io::report_warning({"command line (--mu/--srr/--set)", "terrain." + kv.substr(0, eq), implausible});
  }
  if (o.steer_ratio.empty() == o.radius.empty()) throw UsageError("give exactly one of --steer-ratio and --radius");
  steady::SteadyCase base;
  base.speed_mps = o.speed;
  base.gradient_deg = parse_gradient_deg(o.gradient, "--gradient");
  base.acceleration_mps2 = o.accel.value_or(0.0);
  base.available_power_kW = o.power_kW;
  std::vector<steady::SteadyCase> cases;
  const bool by_ratio = !o.steer_ratio.empty();
  for (double x : parse_values(by_ratio ? o.steer_ratio : o.radius, by_ratio ? "--steer-ratio" : "--radius", o.max_cases)) {
    steady::SteadyCase c = base;
    (by_ratio ? c.steer_ratio : c.radius_m) = x;
    cases.push_back(c);
  }
  {
    auto ws = schema::plausibility_warnings(base);
    const std::map<std::string, std::string> option = {{"speed_mps", "--speed"}, {"acceleration_mps2", "--accel"},
                                                        {"available_power_kW", "--power-kW"}, {"radius_m", "--radius"},
                                                        {"gradient_deg", "--gradient"}, {"steer_ratio", "--steer-ratio"}};
    for (auto& w : ws) {
      const auto it = option.find(w.field);
      w.file = "command line";
      w.field = it == option.end() ? w.field : it->second;
    }
    report(ws);
  }
  // The model's own checks name the file the offending value came from.
  std::optional<steady::Model> model;
  try {
    model.emplace(vehicle, terrain);
  } catch (const ConfigError& e) {
    const bool in_terrain = e.field().rfind("terrain.", 0) == 0;
    throw ConfigError(in_terrain ? (o.terrain_file.empty() ? "command line (--mu/--set)" : o.terrain_file) : o.vehicle_file,
                      e.field(), e.problem());
  }
  if (!o.out_dir.empty()) check_output_folder(o.out_dir);  // before the work, not after it
  std::vector<steady::SteadyResult> results;
  try {
    results = model->solve_batch(cases);
  } catch (const ConfigError& e) {  // a case value out of range: name the option
    throw UsageError(fmt::format("command line: {} ({})", e.problem(), e.field()));
  }

  if (!o.quiet) print_table(vehicle, terrain, results, cases);
  if (!o.out_dir.empty()) {
    const OutputDir out(o.out_dir);
    out.write("steady.csv", to_csv(results, cases));
    nlohmann::json summary;
    summary["command"] = "trackdyn steady";
    summary["vehicle_file"] = o.vehicle_file;
    summary["vehicle"] = io::to_json(vehicle);
    summary["terrain"] = io::to_json(terrain);
    summary["case"] = io::to_json(base);
    summary["geometric_ratio"] = results.front().geometric_ratio;
    summary["operating_condition_limit"] = results.front().operating_condition_limit;
    summary["summary"] = summarise(results, cases);
    auto warnings = nlohmann::json::array();  // as in run's summary.json and sweep.json
    for (const auto& w : collect.warnings()) warnings.push_back(w.text());
    summary["warnings"] = warnings;
    summary["results_file"] = "steady.csv";
    summary["provenance"] = provenance(o.sets);
    out.write("steady.json", summary.dump(2) + "\n");
    if (o.plot) {
      const auto ch = steady::make_charts();
      out.write("chart_track.csv", charts_csv(ch.track, "force_nd,beta,moment_nd"));
      out.write("chart_track_forces.csv", charts_csv(ch.track_forces, "geometric_ratio,operating_condition,force_inner_nd,force_outer_nd"));
      out.write("chart_level_ground.csv", charts_csv(ch.level_ground, "geometric_ratio,force_nd,beta"));
      out.write("chart_limit.csv", charts_csv(ch.limit, "geometric_ratio,operating_condition_limit"));
      const int rc = run_plot("steady", {o.out_dir});
      if (rc != 0) {
        fmt::print(stderr, "trackdyn: plotting failed (exit {}); CSV and JSON are complete in {}\n", rc, o.out_dir);
        return kPlotFailed;
      }
    }
    if (!o.quiet) fmt::print("\nwrote {}/steady.csv, steady.json{}\n", o.out_dir, o.plot ? " and PNG plots" : "");
  } else if (o.plot) {
    throw UsageError("--plot needs --out DIR");
  }
  std::map<std::string, std::size_t> not_ok;
  std::size_t n_bad = 0;
  const steady::SteadyResult* first_bad = nullptr;
  for (const auto& r : results)
    if (!r.ok()) {
      ++not_ok[steady::to_string(r.status)];
      ++n_bad;
      if (!first_bad) first_bad = &r;
    }
  if (n_bad == 0) return kOk;
  if (o.quiet) {  // the table is not shown: say on stderr why the exit code is not 0
    std::string list;
    for (const auto& [status, n] : not_ok) list += fmt::format("{}{} {}", list.empty() ? "" : ", ", n, status);
    fmt::print(stderr, "trackdyn: {} of {} cases not ok ({}); first: {}\n", n_bad, results.size(), list,
               first_bad->message);
  }
  return kImpossible;
}
}  // namespace

void add_steady_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<SteadyOptions>();
  auto* cmd = app.add_subcommand("steady", "steady-state low-speed skid steer (Merritt/Steeds, RMCS): radius, torques, power");
  cmd->add_option("vehicle", o->vehicle_file, "vehicle YAML file")->required();
  cmd->add_option("--terrain", o->terrain_file, "terrain YAML file (default: hard ground, mu = 0.8)");
  cmd->add_option("--mu", o->mu, "override the friction coefficient")->check(finite_number());
  cmd->add_option("--srr", o->srr, "override the specific rolling resistance (-)")->check(finite_number());
  auto* steer_opt = cmd->add_option("--steer-ratio,-n", o->steer_ratio, "steer ratio(s): N, N1,N2,... or FROM:TO:STEP");
  auto* radius_opt =
      cmd->add_option("--radius,-R", o->radius, "radius of turn(s) in m (list or FROM:TO:STEP) instead of steer ratios");
  cmd->add_option("--speed", o->speed, "vehicle speed in m/s (default 1)")->check(finite_number(-kNoLimit, kNoLimit, false, "m/s"));
  cmd->add_option("--gradient", o->gradient, "slope: 5% or 3deg (uphill +)");
  cmd->add_option("--accel", o->accel, "longitudinal acceleration in m/s^2 (not with --power-kW)")
      ->check(finite_number(-kNoLimit, kNoLimit, false, "m/s^2"));
  cmd->add_option("--power-kW", o->power_kW,
                  "prescribed sprocket power in kW: solve the acceleration it supports (not with --accel)")
      ->check(finite_number(-kNoLimit, kNoLimit, false, "kW"));
  cmd->add_option("--set", o->sets, "override a parameter: vehicle.<path>=value or terrain.<path>=value");
  auto* out_opt = cmd->add_option("--out", o->out_dir, "write steady.csv and steady.json to this folder");
  cmd->add_option("--max-cases", o->max_cases,
                  fmt::format("refuse sweeps of more cases than this (default {})", kDefaultMaxCases))
      ->check(whole_number(1));
  cmd->add_flag("--plot", o->plot, "also write PNG plots (needs --out)");
  cmd->add_flag("--quiet,-q", o->quiet, "no table on stdout");
  cmd->callback([o, out_opt, steer_opt, radius_opt, &exit_code] {
    o->out_given = out_opt->count() > 0;
    o->steer_given = steer_opt->count() > 0;
    o->radius_given = radius_opt->count() > 0;
    exit_code = run_steady(*o);
  });
}

}  // namespace trackdyn::cli
