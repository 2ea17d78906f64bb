#pragma once
// Batch studies: one base scenario (any transient model) run for many cases, each a set of overrides
// addressed by the same dotted paths as `--set` (vehicle.*, terrain.*, drive.cletrac.brake_factor,
// initial.speed_mps, ...). Cases come from a full grid, an explicit list or a Latin hypercube. Each case
// is prepared and simulated without time-series output; its result is a status, the model's summary
// statistics, the verdict, event times, the final state and solver statistics. docs/sweep.md.
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "trackdyn/scenarios/registry.hpp"
#include "trackdyn/analysis/run.hpp"
#include "trackdyn/core/schema.hpp"

namespace trackdyn::analysis {

enum class Sampling { Grid, List, Lhs };

// One swept parameter. Grid: `values`, or `from`/`to` with `step` or `count`. List: the path only (the
// values are in the study's `cases`). Latin hypercube: `from`/`to`.
struct SweepParameter {
  std::string path;
  std::vector<std::string> values;
  std::optional<double> from, to, step;
  int count = 0;

  template <class V>
  void visit(V& v) {
    v.field("path", path, {.doc = "dotted parameter path, as for --set (e.g. drive.cletrac.brake_factor, vehicle.cog.height_m)",
                           .required = true});
    v.field("values", values, {.doc = "grid: the values, in order (numbers, or option names for a choice field)"});
    v.field("from", from, {.doc = "grid or lhs: first value / lower bound, in the parameter's unit", .min = -1e15, .max = 1e15});
    v.field("to", to, {.doc = "grid or lhs: last value (inclusive) / upper bound, in the parameter's unit", .min = -1e15, .max = 1e15});
    v.field("step", step, {.doc = "grid: spacing from `from` to `to` (to included when it lands on the grid)",
                           .min = 0.0, .min_open = true});
    v.field("count", count, {.doc = "grid: number of evenly spaced values from `from` to `to` (0: not given)", .min = 0.0, .max = 1e6});
  }
};

// One row of a list study: a value for each parameter, in the order of `parameters`.
struct StudyCase {
  std::vector<std::string> values;

  template <class V>
  void visit(V& v) {
    v.field("values", values, {.doc = "list: one value per parameter, in the order of `parameters`", .required = true});
  }
};

struct LhsOptions {
  int cases = 0;
  int seed = 1;

  template <class V>
  void visit(V& v) {
    v.field("cases", cases, {.doc = "lhs: number of cases (each parameter's range is cut into this many strata, each hit once)",
                             .min = 0.0, .max = 1e6});
    v.field("seed", seed, {.doc = "lhs: seed of the generator (mt19937_64): the same seed gives the same cases on any machine",
                           .min = 0.0, .max = 2147483647.0});
  }
};

inline constexpr int kDefaultMaxSweepCases = 100000;

struct Study {
  std::string name, description;
  std::string scenario_file;  // relative to the study file
  Sampling sampling = Sampling::Grid;
  std::vector<std::string> set;  // "path=value" applied to every case, before the swept values
  std::vector<SweepParameter> parameters;
  std::vector<StudyCase> cases;
  LhsOptions lhs;
  int max_cases = kDefaultMaxSweepCases;

  template <class V>
  void visit(V& v) {
    v.field("name", name, {.doc = "display name"});
    v.field("description", description, {.doc = "what the study shows"});
    v.field("scenario", scenario_file, {.doc = "base scenario YAML (any model), relative to this file", .required = true});
    v.choice("sampling", sampling, {{"grid", Sampling::Grid}, {"list", Sampling::List}, {"lhs", Sampling::Lhs}},
             {.doc = "grid: every combination of the parameters' values (the first parameter varies slowest); list: the "
                     "rows of `cases`; lhs: a Latin hypercube of lhs.cases cases over the parameters' ranges"});
    v.field("set", set, {.doc = "overrides applied to every case before the swept values, as for --set (\"path=value\")"});
    v.list("parameters", parameters, "the swept parameters (one input column each)");
    v.list("cases", cases, "list: the cases, one row of values each");
    v.group("lhs", lhs, "Latin hypercube options");
    v.field("max_cases", max_cases,
            {.doc = "refuse a study with more cases than this (counted before any case is made); at most 1e6, as every "
                    "case's inputs and results are held in memory (about 1 GB for 1e6 cases): split larger studies",
             .min = 1.0, .max = 1e6});
  }
  void check(const schema::Context& ctx) const;
};

// Loads and validates a study file (ConfigError with the file and field). Does not read the scenario.
Study load_study(const std::string& path);

// The cases' values (text, exactly as passed to the overrides), one vector per case in case order, one
// value per parameter. Grid values from `from`/`to` are rounded to 12 significant digits. ConfigError
// (field max_cases) when there would be more than `max_cases` cases (<= 0: the study's max_cases);
// counted before any case is made.
std::vector<std::vector<std::string>> study_cases(const Study& study, long long max_cases = 0);

// How a case ended.
enum class CaseStatus { Completed, Unstable, IntegratorFailed, Impossible, BadInput };
inline constexpr CaseStatus kCaseStatuses[] = {CaseStatus::Completed, CaseStatus::Unstable, CaseStatus::IntegratorFailed,
                                               CaseStatus::Impossible, CaseStatus::BadInput};
const char* to_string(CaseStatus s);
std::optional<CaseStatus> case_status_from(std::string_view s);

struct CaseResult {
  std::size_t index = 0;
  CaseStatus status = CaseStatus::BadInput;
  std::string message;
  std::string warnings;  // the case's plausibility warnings ("; " between them), empty when none
  double t_end_s = 0.0;
  bool unstable = false;
  std::optional<double> unstable_since_s;
  std::string indicator;  // the verdict's monitored quantity (e.g. max_side_slip_deg) and its largest value
  double indicator_max = 0.0;
  std::vector<SummaryValue> summary;
  std::vector<std::pair<std::string, double>> first_events;  // time of each kind of event's first occurrence
  std::size_t event_count = 0;
  std::vector<std::pair<std::string, double>> final_state;
  std::string final_mode;
  sim::Stats stats;
  double prepare_s = 0.0, simulate_s = 0.0;  // wall time of this case's two parts (not in the table)
};

// A study ready to run: the base scenario and every case's overrides, all checked that can be checked
// before running (ConfigError naming the study file and field).
struct SweepPlan {
  std::string study_file, scenario_file;  // the scenario's path resolved against the study file
  Study study;
  const ModelEntry* model = nullptr;
  std::vector<std::string> fixed;  // study.set, then the command line's overrides
  std::vector<std::vector<std::string>> cases;
  std::vector<schema::DocRow> parameter_rows;  // the schema row of each swept parameter (unit, meaning)
  std::shared_ptr<const PreparedScenario> base;  // the scenario with the fixed overrides only
};

// Loads the study, resolves its scenario, checks every parameter path against the model's schema and
// prepares the base scenario once (with the fixed overrides): a broken base is a ConfigError too.
// `extra_overrides` are applied to every case after the study's `set`.
SweepPlan plan_sweep(const std::string& study_file, const std::vector<std::string>& extra_overrides = {},
                     long long max_cases = 0);

// Prepares and runs case `i` of the plan. Never throws for a bad value: that is CaseStatus::BadInput.
CaseResult run_case(const SweepPlan& plan, std::size_t i);

struct SweepProgress {
  std::size_t done = 0, total = 0;
};
using SweepProgressObserver = std::function<void(const SweepProgress&)>;
// Runs the cases with indices `which` on `threads` threads (parallel_for; 0: every core), with the
// YAML files parsed once (io::CacheScope). Results in the order of `which`, identical whatever the
// thread count. `progress` (optional) is called from worker threads, one at a time, after each case.
std::vector<CaseResult> run_cases(const SweepPlan& plan, const std::vector<std::size_t>& which, unsigned threads,
                                  const SweepProgressObserver& progress = {});
// Every case of the plan, in case order.
std::vector<CaseResult> run_sweep(const SweepPlan& plan, unsigned threads, const SweepProgressObserver& progress = {});

// ---- the results table ----
struct SweepColumn {
  std::string name, unit, doc;
};
// The columns of sweep.csv for these results: case, the swept inputs, status, message, verdict,
// summary statistics, event times, final state, solver statistics. Columns that depend on a case's model
// (summary, events, states) are the union over the results in case order.
std::vector<SweepColumn> sweep_columns(const SweepPlan& plan, const std::vector<CaseResult>& results);
// The whole table as CSV text (header + one row per result, in the order given). No timing in it, so the
// same study gives the same bytes on any thread or process count.
std::string sweep_csv(const SweepPlan& plan, const std::vector<CaseResult>& results);
// Per-status case counts, e.g. {"completed": 90, "unstable": 10, ...} (every status named).
nlohmann::json status_counts(const std::vector<CaseResult>& results);

// Case results as bytes and back (exact doubles), to send them between processes of one build (the
// same byte order and type sizes: the ranks of one MPI run). unpack_results throws std::runtime_error
// for bytes that are not such a packing (truncated, an unknown status, bytes left over).
std::string pack_results(const std::vector<CaseResult>& results);
std::vector<CaseResult> unpack_results(std::string_view bytes);

}  // namespace trackdyn::analysis
