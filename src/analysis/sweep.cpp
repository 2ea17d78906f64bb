#include "trackdyn/analysis/sweep.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <type_traits>
#include <filesystem>
#include <mutex>
#include <random>
#include <set>

#include "trackdyn/analysis/parallel.hpp"
#include "trackdyn/io/cache.hpp"
#include "trackdyn/io/csv_format.hpp"
#include "trackdyn/io/files.hpp"
#include "trackdyn/io/json.hpp"
#include "trackdyn/io/yaml.hpp"

namespace trackdyn::analysis {

namespace {
bool has_range(const SweepParameter& p) { return p.from || p.to || p.step || p.count != 0; }

// Number of grid values of a from/to/step or from/to/count parameter (as a double: counted before
// anything is made, so a huge count cannot overflow).
double range_count(const SweepParameter& p) {
  if (p.count > 0) return p.count;
  const double q = (*p.to - *p.from) / *p.step;
  return std::floor(q + 1e-9 * std::max(1.0, q)) + 1.0;
}

double grid_count(const SweepParameter& p) {
  return p.values.empty() ? range_count(p) : static_cast<double>(p.values.size());
}

std::string grid_value_text(double v) {
  if (v == 0.0) v = 0.0;  // never "-0"
  return fmt::format("{:.12g}", v);
}

std::vector<std::string> grid_values(const SweepParameter& p) {
  if (!p.values.empty()) return p.values;
  const auto n = static_cast<std::size_t>(range_count(p));
  std::vector<std::string> out;
  out.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    double v = 0.0;
    if (p.count > 0)
      v = n == 1 ? *p.from : (k + 1 == n ? *p.to : *p.from + static_cast<double>(k) * (*p.to - *p.from) / static_cast<double>(n - 1));
    else
      v = *p.from + static_cast<double>(k) * *p.step;
    out.push_back(grid_value_text(v));
  }
  return out;
}

// Uniform integer in [0, bound) from a 64-bit generator, without modulo bias (rejection).
std::uint64_t uniform_index(std::mt19937_64& rng, std::uint64_t bound) {
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % bound;
  for (;;) {
    const std::uint64_t x = rng();
    if (x < limit) return x % bound;
  }
}
// Uniform double in (0, 1) (53 random bits, never 0 or 1: a value is never on a stratum boundary).
double uniform_open(std::mt19937_64& rng) { return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53; }

std::string sanitize(const std::string& what) {
  std::string s;
  for (char c : what) {
    const bool alnum = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    if (alnum) s += static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
    else if (!s.empty() && s.back() != '_') s += '_';
  }
  while (!s.empty() && s.back() == '_') s.pop_back();
  return s.empty() ? "event" : s;
}

std::string event_column(const std::string& what) { return "first_" + sanitize(what) + "_t_s"; }

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

// ---------------------------------------------------------------- the study file

void Study::check(const schema::Context& ctx) const {
  if (parameters.empty()) ctx.fail("parameters", "expected at least one swept parameter (a list of {path: ...} items)");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const auto& p = parameters[i];
    const auto f = [&](std::string_view field) { return fmt::format("parameters[{}].{}", i, field); };
    if (p.path.empty()) ctx.fail(f("path"), "expected a parameter path, got an empty string");
    if (p.path == "model") ctx.fail(f("path"), "the model cannot be swept (one model per study: one study per model)");
    if (p.path.find('=') != std::string::npos) ctx.fail(f("path"), "expected a path without '=' (values go in `values`)");
    if (!seen.insert(p.path).second) ctx.fail(f("path"), "'" + p.path + "' is swept twice (give each parameter once)");
    switch (sampling) {
      case Sampling::Grid:
        if (!p.values.empty() && has_range(p))
          ctx.fail(f("values"), "give either `values` or `from`/`to` with `step` or `count`, not both");
        if (p.values.empty()) {
          if (!has_range(p)) ctx.fail(f("values"), "expected `values` (a non-empty list) or `from`/`to` with `step` or `count`");
          if (!p.from) ctx.fail(f("from"), "missing: a range needs `from`");
          if (!p.to) ctx.fail(f("to"), "missing: a range needs `to`");
          if (*p.to < *p.from)
            ctx.fail(f("to"), fmt::format("expected `to` >= `from` = {:g}, got {:g} (an empty range)", *p.from, *p.to));
          if (p.step && p.count != 0) ctx.fail(f("count"), "give either `step` or `count`, not both");
          if (!p.step && p.count == 0) ctx.fail(f("step"), "missing: a range needs `step` (> 0) or `count` (>= 1)");
          if (p.count == 1 && *p.to != *p.from) ctx.fail(f("count"), "count 1 needs `to` = `from` (or give `values`)");
        }
        break;
      case Sampling::List:
        if (!p.values.empty() || has_range(p))
          ctx.fail(f("values"), "with sampling: list a parameter has only a `path`; the values are in `cases`");
        break;
      case Sampling::Lhs:
        if (!p.values.empty() || p.step || p.count != 0)
          ctx.fail(f("values"), "with sampling: lhs a parameter has a `path`, `from` and `to` only");
        if (!p.from) ctx.fail(f("from"), "missing: lhs needs the range's lower bound `from`");
        if (!p.to) ctx.fail(f("to"), "missing: lhs needs the range's upper bound `to`");
        if (!(*p.to > *p.from))
          ctx.fail(f("to"), fmt::format("expected `to` > `from` = {:g}, got {:g} (an empty range)", *p.from, *p.to));
        break;
    }
  }
  if (sampling != Sampling::List && !cases.empty()) ctx.fail("cases", "`cases` is only used with sampling: list");
  if (sampling != Sampling::Lhs && lhs.cases != 0) ctx.fail("lhs.cases", "only used with sampling: lhs");
  if (sampling == Sampling::List) {
    if (cases.empty()) ctx.fail("cases", "expected at least one case (a list of {values: [...]} rows)");
    for (std::size_t i = 0; i < cases.size(); ++i)
      if (cases[i].values.size() != parameters.size())
        ctx.fail(fmt::format("cases[{}].values", i),
                 fmt::format("expected {} values (one per parameter), got {}", parameters.size(), cases[i].values.size()));
  }
  if (sampling == Sampling::Lhs && lhs.cases < 1) ctx.fail("lhs.cases", "expected the number of cases (>= 1), got 0");
  for (std::size_t i = 0; i < set.size(); ++i)
    if (set[i].find('=') == std::string::npos || set[i].front() == '=')
      ctx.fail(fmt::format("set[{}]", i), "expected path=value, got '" + set[i] + "'");
}

Study load_study(const std::string& path) {
  return io::expecting(path, "study", [&] { return io::load_yaml_file<Study>(path); });
}

std::vector<std::vector<std::string>> study_cases(const Study& s, long long max_cases) {
  schema::validate(s);  // a Study made in code gets the checks of a file's
  const double limit = max_cases > 0 ? static_cast<double>(max_cases) : static_cast<double>(s.max_cases);
  double n = 0.0;
  switch (s.sampling) {
    case Sampling::Grid:
      n = 1.0;
      for (const auto& p : s.parameters) n *= grid_count(p);
      break;
    case Sampling::List: n = static_cast<double>(s.cases.size()); break;
    case Sampling::Lhs: n = s.lhs.cases; break;
  }
  if (n > limit)
    throw ConfigError({}, "max_cases",
                      fmt::format("the study has {:.6g} cases, more than the limit of {:.0f} (raise max_cases in the "
                                  "study file, or --max-cases)",
                                  n, limit));
  const auto count = static_cast<std::size_t>(n);
  const std::size_t dims = s.parameters.size();
  std::vector<std::vector<std::string>> out(count, std::vector<std::string>(dims));
  switch (s.sampling) {
    case Sampling::Grid: {
      std::vector<std::vector<std::string>> values;
      for (const auto& p : s.parameters) values.push_back(grid_values(p));
      for (std::size_t c = 0; c < count; ++c) {
        std::size_t rest = c;
        for (std::size_t d = dims; d-- > 0;) {  // the last parameter varies fastest
          out[c][d] = values[d][rest % values[d].size()];
          rest /= values[d].size();
        }
      }
      break;
    }
    case Sampling::List:
      for (std::size_t c = 0; c < count; ++c) out[c] = s.cases[c].values;
      break;
    case Sampling::Lhs: {
      // McKay, Beckman & Conover (1979): each range cut into `count` equal strata; every stratum of every
      // parameter holds exactly one case, at a uniform position inside it; strata paired at random.
      std::mt19937_64 rng(static_cast<std::uint64_t>(s.lhs.seed));
      std::vector<std::size_t> perm(count);
      for (std::size_t d = 0; d < dims; ++d) {
        for (std::size_t k = 0; k < count; ++k) perm[k] = k;
        for (std::size_t k = count; k > 1; --k) std::swap(perm[k - 1], perm[uniform_index(rng, k)]);  // Fisher-Yates
        const double lo = *s.parameters[d].from, hi = *s.parameters[d].to;
        for (std::size_t c = 0; c < count; ++c) {
          const double u = (static_cast<double>(perm[c]) + uniform_open(rng)) / static_cast<double>(count);
          out[c][d] = fmt::format("{}", lo + u * (hi - lo));
        }
      }
      break;
    }
  }
  return out;
}

const char* to_string(CaseStatus s) {
  switch (s) {
    case CaseStatus::Completed: return "completed";
    case CaseStatus::Unstable: return "unstable";
    case CaseStatus::IntegratorFailed: return "integrator_failed";
    case CaseStatus::Impossible: return "impossible";
    case CaseStatus::BadInput: return "bad_input";
  }
  return "?";
}

std::optional<CaseStatus> case_status_from(std::string_view s) {
  for (auto c : kCaseStatuses)
    if (s == to_string(c)) return c;
  return std::nullopt;
}

// ---------------------------------------------------------------- planning and running

SweepPlan plan_sweep(const std::string& study_file, const std::vector<std::string>& extra_overrides, long long max_cases) {
  namespace fs = std::filesystem;
  SweepPlan plan;
  plan.study_file = study_file;
  plan.study = load_study(study_file);
  const fs::path rel(plan.study.scenario_file);
  plan.scenario_file =
      rel.is_absolute() ? rel.string() : (fs::path(study_file).parent_path() / rel).lexically_normal().string();
  plan.fixed = plan.study.set;
  plan.fixed.insert(plan.fixed.end(), extra_overrides.begin(), extra_overrides.end());
  plan.model = &io::referenced(study_file, "scenario",
                               [&]() -> const ModelEntry& { return scenario_model(plan.scenario_file, plan.fixed); });
  const auto rows = plan.model->describe_overrides();
  for (std::size_t i = 0; i < plan.study.parameters.size(); ++i) {
    const std::string& path = plan.study.parameters[i].path;
    const auto it = std::find_if(rows.begin(), rows.end(), [&](const schema::DocRow& r) { return r.path == path; });
    if (it != rows.end()) {
      plan.parameter_rows.push_back(*it);
      continue;
    }
    std::vector<std::string> known;
    for (const auto& r : rows) known.push_back(r.path);
    const std::string hint = schema::suggest(path, known);
    throw ConfigError(study_file, fmt::format("parameters[{}].path", i),
                      fmt::format("'{}' is not a parameter of the {} model's scenarios{} (list: trackdyn schema scenario "
                                  "--model {}, vehicle, terrain)",
                                  path, plan.model->name, hint.empty() ? "" : " (did you mean " + hint + "?)",
                                  plan.model->name));
  }
  try {
    plan.cases = study_cases(plan.study, max_cases);
  } catch (const ConfigError& e) {
    throw e.with_file(study_file);
  }
  // The base scenario with the fixed overrides must load: a broken base is bad input for the whole study.
  plan.base = std::make_shared<const PreparedScenario>(prepare_scenario(*plan.model, plan.scenario_file, plan.fixed));
  return plan;
}

CaseResult run_case(const SweepPlan& plan, std::size_t i) {
  CaseResult r;
  r.index = i;
  std::vector<std::string> overrides = plan.fixed;
  for (std::size_t d = 0; d < plan.study.parameters.size(); ++d)
    overrides.push_back(plan.study.parameters[d].path + "=" + plan.cases.at(i)[d]);
  const auto t0 = std::chrono::steady_clock::now();
  PreparedScenario prep;
  try {
    prep = prepare_scenario(*plan.model, plan.scenario_file, overrides, {.record_inputs = false});
    sim::check_budget(prep.options(), prep.model.get());
  } catch (const ConfigError& e) {
    r.status = CaseStatus::BadInput;
    r.message = e.what();
    r.prepare_s = seconds_since(t0);
    return r;
  }
  r.prepare_s = seconds_since(t0);
  for (const auto& w : prep.warnings) r.warnings += (r.warnings.empty() ? "" : "; ") + w.text();
  if (!prep.impossible.empty()) {
    r.status = CaseStatus::Impossible;
    r.message = prep.impossible;
    return r;
  }
  const auto t1 = std::chrono::steady_clock::now();
  const auto out = run_prepared(prep);
  r.simulate_s = seconds_since(t1);
  const auto& res = out.result;
  const sim::Model& model = *prep.model;
  switch (res.status) {
    case sim::Status::Completed: r.status = CaseStatus::Completed; break;
    case sim::Status::Unstable: r.status = CaseStatus::Unstable; break;
    case sim::Status::IntegratorFailed: r.status = CaseStatus::IntegratorFailed; break;
  }
  r.message = res.message;
  r.t_end_s = res.t_end;
  r.unstable = res.verdict.unstable;
  if (res.verdict.since_s >= 0.0) r.unstable_since_s = res.verdict.since_s;
  r.indicator = res.verdict.indicator;
  r.indicator_max = res.verdict.indicator_max;
  r.summary = out.summary;
  for (const auto& e : res.events) {
    const bool known = std::any_of(r.first_events.begin(), r.first_events.end(), [&](const auto& f) { return f.first == e.what; });
    if (!known) r.first_events.emplace_back(e.what, e.t);
  }
  r.event_count = res.events.size();
  const auto& states = model.state_variables();
  for (std::size_t k = 0; k < res.final_state.size() && k < states.size(); ++k)
    r.final_state.emplace_back(states[k].name, res.final_state[k]);
  r.final_mode = std::string(model.mode_name(res.final_mode));
  r.stats = res.stats;
  return r;
}

std::vector<CaseResult> run_sweep(const SweepPlan& plan, unsigned threads, const SweepProgressObserver& progress) {
  std::vector<std::size_t> all(plan.cases.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return run_cases(plan, all, threads, progress);
}

std::vector<CaseResult> run_cases(const SweepPlan& plan, const std::vector<std::size_t>& idx, unsigned threads,
                                  const SweepProgressObserver& progress) {
  const io::CacheScope cache;  // every case's YAML comes from one parse of each file
  std::vector<CaseResult> results(idx.size());
  std::mutex progress_mutex;
  std::size_t done = 0;
  parallel_for(idx.size(), threads, [&](std::size_t k) {
    results[k] = run_case(plan, idx[k]);
    if (progress) {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      progress({++done, idx.size()});
    }
  });
  return results;
}

// ---------------------------------------------------------------- the table

namespace {
template <class Get>
void union_names(const std::vector<CaseResult>& results, std::vector<std::string>& names, Get get) {
  std::set<std::string> seen(names.begin(), names.end());
  for (const auto& r : results)
    for (const auto& n : get(r))
      if (seen.insert(n).second) names.push_back(n);
}

struct Layout {
  std::vector<std::string> indicators, summary, events, states;
};

Layout layout(const std::vector<CaseResult>& results) {
  Layout l;
  union_names(results, l.indicators, [](const CaseResult& r) {
    return r.indicator.empty() ? std::vector<std::string>{} : std::vector<std::string>{r.indicator};
  });
  union_names(results, l.summary, [](const CaseResult& r) {
    std::vector<std::string> n;
    for (const auto& s : r.summary) n.push_back(s.name);
    return n;
  });
  union_names(results, l.events, [](const CaseResult& r) {
    std::vector<std::string> n;
    for (const auto& e : r.first_events) n.push_back(e.first);
    return n;
  });
  union_names(results, l.states, [](const CaseResult& r) {
    std::vector<std::string> n;
    for (const auto& s : r.final_state) n.push_back(s.first);
    return n;
  });
  return l;
}

// A CSV cell: quoted (with inner quotes doubled) when it holds a comma, quote or line break.
void put_text(std::string& out, std::string_view s) {
  if (s.find_first_of(",\"\n\r") == std::string_view::npos) {
    out += s;
    return;
  }
  out += '"';
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

void put_number(std::string& out, double v) {
  if (!std::isfinite(v)) return;  // an empty cell: no results file holds inf or nan
  char tmp[40];
  out.append(tmp, io::format_number7(v, tmp));
}
void put_number(std::string& out, const std::optional<double>& v) {
  if (v) put_number(out, *v);
}

template <class Pairs>
std::optional<double> lookup(const Pairs& pairs, const std::string& name) {
  for (const auto& p : pairs)
    if (p.first == name) return p.second;
  return std::nullopt;
}
}  // namespace

namespace {
// The unit in a name that carries it (the convention for verdict indicators: max_side_slip_deg).
std::string unit_from_name(const std::string& name) {
  static const std::pair<std::string_view, std::string_view> suffixes[] = {
      {"_deg", "deg"}, {"_mps", "m/s"}, {"_mps2", "m/s^2"}, {"_radps", "rad/s"}, {"_m", "m"}, {"_s", "s"}, {"_N", "N"}};
  for (const auto& [suffix, unit] : suffixes)
    if (name.ends_with(suffix)) return std::string(unit);
  return "-";
}
}  // namespace

std::vector<SweepColumn> sweep_columns(const SweepPlan& plan, const std::vector<CaseResult>& results) {
  const Layout l = layout(results);
  // Units of the model's variables, from the base scenario (the model of most cases).
  VariableList outputs, states;
  std::vector<SummaryStat> stats;
  if (plan.base) {
    outputs = plan.base->model->output_variables();
    states = plan.base->model->state_variables();
    stats = plan.base->summary;
  }
  const auto unit_of = [](const VariableList& vars, const std::string& name) -> std::string {
    const auto k = find_variable(vars, name);
    return k ? vars[*k].unit : "";
  };
  std::vector<SweepColumn> c;
  c.push_back({"case", "-", "case index (0-based) in the study's order"});
  for (std::size_t d = 0; d < plan.study.parameters.size(); ++d) {
    const auto& row = plan.parameter_rows.at(d);
    c.push_back({plan.study.parameters[d].path, row.unit, "swept input: " + row.doc});
  }
  c.push_back({"status", "-", "completed | unstable | integrator_failed | impossible | bad_input"});
  c.push_back({"message", "-", "why the case is not completed (empty when it is)"});
  c.push_back({"warnings", "-", "plausibility warnings of the case's inputs: valid values outside their plausible range (empty: none)"});
  c.push_back({"t_end_s", "s", "time the run reached"});
  c.push_back({"unstable", "-", "1 when the model's monitor judged the run unstable (spin-out, ...), else 0"});
  c.push_back({"unstable_since_s", "s", "first time the instability limit was exceeded (empty: never)"});
  for (const auto& n : l.indicators) c.push_back({n, unit_from_name(n), "largest value of the verdict's monitored quantity"});
  for (const auto& n : l.summary) {
    SweepColumn col{n, "", "summary statistic of an output"};
    for (const auto& st : stats)
      if (st.name() == n) {
        col.unit = unit_of(outputs, st.output);
        const char* what = st.kind == SummaryStat::Kind::MaxAbs ? "largest magnitude"
                           : st.kind == SummaryStat::Kind::Max  ? "largest value"
                           : st.kind == SummaryStat::Kind::Rms  ? "root mean square"
                           : st.kind == SummaryStat::Kind::Mean ? "mean"
                                                                : "final value";
        col.doc = fmt::format("{} of output {} over the output samples{}", what, st.output,
                              st.from_s > 0.0 ? fmt::format(" from t = {:g} s", st.from_s) : std::string());
      }
    c.push_back(col);
  }
  for (const auto& n : l.events) c.push_back({event_column(n), "s", "time of the first '" + n + "' event (empty: none)"});
  c.push_back({"event_count", "-", "number of events (mode switches, input changes)"});
  for (const auto& n : l.states) c.push_back({"final_" + n, unit_of(states, n), "state at the end of the run"});
  c.push_back({"final_mode", "-", "mode at the end of the run"});
  c.push_back({"steps", "-", "accepted integrator steps"});
  c.push_back({"rejected_steps", "-", "rejected integrator steps"});
  c.push_back({"rhs_evaluations", "-", "right-hand-side evaluations"});
  return c;
}

std::string sweep_csv(const SweepPlan& plan, const std::vector<CaseResult>& results) {
  const Layout l = layout(results);
  std::string out;
  const auto columns = sweep_columns(plan, results);
  for (std::size_t k = 0; k < columns.size(); ++k) {
    if (k) out += ',';
    put_text(out, columns[k].name);
  }
  out += '\n';
  for (const auto& r : results) {
    out += std::to_string(r.index);
    for (const auto& v : plan.cases.at(r.index)) {
      out += ',';
      put_text(out, v);
    }
    out += ',';
    out += to_string(r.status);
    out += ',';
    put_text(out, r.message);
    out += ',';
    put_text(out, r.warnings);
    const bool ran = r.status != CaseStatus::BadInput && r.status != CaseStatus::Impossible;
    out += ',';
    if (ran) put_number(out, r.t_end_s);
    out += ',';
    if (ran) out += r.unstable ? '1' : '0';
    out += ',';
    put_number(out, r.unstable_since_s);
    for (const auto& n : l.indicators) {
      out += ',';
      if (r.indicator == n) put_number(out, r.indicator_max);
    }
    for (const auto& n : l.summary) {
      out += ',';
      for (const auto& sv : r.summary)
        if (sv.name == n) put_number(out, sv.value);
    }
    for (const auto& n : l.events) {
      out += ',';
      put_number(out, lookup(r.first_events, n));
    }
    out += ',';
    if (ran) out += std::to_string(r.event_count);
    for (const auto& n : l.states) {
      out += ',';
      put_number(out, lookup(r.final_state, n));
    }
    out += ',';
    put_text(out, r.final_mode);
    out += ',';
    if (ran) out += fmt::format("{},{},{}", r.stats.steps, r.stats.rejected_steps, r.stats.rhs_evaluations);
    else out += ",,";
    out += '\n';
  }
  return out;
}

nlohmann::json status_counts(const std::vector<CaseResult>& results) {
  nlohmann::json j = nlohmann::json::object();
  for (auto s : kCaseStatuses)
    j[to_string(s)] = std::count_if(results.begin(), results.end(), [&](const CaseResult& r) { return r.status == s; });
  return j;
}

namespace {
// The binary form of case results: numbers as their bytes, strings and lists with their lengths.
class Packer {
 public:
  std::string out;
  template <class T>
  void raw(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out.append(reinterpret_cast<const char*>(&v), sizeof v);  // NOLINT: the value's bytes
  }
  void text(const std::string& v) {
    raw(static_cast<std::uint64_t>(v.size()));
    out += v;
  }
  void pairs(const std::vector<std::pair<std::string, double>>& p) {
    raw(static_cast<std::uint64_t>(p.size()));
    for (const auto& [k, v] : p) {
      text(k);
      raw(v);
    }
  }
};

class Unpacker {
 public:
  explicit Unpacker(std::string_view in) : in_(in) {}
  template <class T>
  T raw() {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    std::memcpy(&v, take(sizeof v), sizeof v);
    return v;
  }
  std::string text() {
    const auto n = count();
    return std::string(take(n), n);
  }
  std::size_t count() {  // a length, at most what is left (every element takes at least one byte)
    const auto n = raw<std::uint64_t>();
    if (n > in_.size()) throw std::runtime_error("case results: a length beyond the data");
    return static_cast<std::size_t>(n);
  }
  std::vector<std::pair<std::string, double>> pairs() {
    std::vector<std::pair<std::string, double>> p(count());
    for (auto& [k, v] : p) {
      k = text();
      v = raw<double>();
    }
    return p;
  }
  bool done() const { return in_.empty(); }

 private:
  const char* take(std::size_t n) {
    if (n > in_.size()) throw std::runtime_error("case results: data ends early");
    const char* p = in_.data();
    in_.remove_prefix(n);
    return p;
  }
  std::string_view in_;
};
}  // namespace

std::string pack_results(const std::vector<CaseResult>& results) {
  Packer p;
  p.raw(static_cast<std::uint64_t>(results.size()));
  for (const auto& r : results) {
    p.raw(static_cast<std::uint64_t>(r.index));
    p.raw(static_cast<std::int32_t>(r.status));
    p.text(r.message);
    p.text(r.warnings);
    p.raw(r.t_end_s);
    p.raw(static_cast<char>(r.unstable));
    p.raw(static_cast<char>(r.unstable_since_s.has_value()));
    p.raw(r.unstable_since_s.value_or(0.0));
    p.text(r.indicator);
    p.raw(r.indicator_max);
    p.raw(static_cast<std::uint64_t>(r.summary.size()));
    for (const auto& v : r.summary) {
      p.text(v.name);
      p.raw(static_cast<char>(v.value.has_value()));
      p.raw(v.value.value_or(0.0));
    }
    p.pairs(r.first_events);
    p.raw(static_cast<std::uint64_t>(r.event_count));
    p.pairs(r.final_state);
    p.text(r.final_mode);
    p.raw(r.stats.steps);
    p.raw(r.stats.rejected_steps);
    p.raw(r.stats.rhs_evaluations);
    p.raw(r.prepare_s);
    p.raw(r.simulate_s);
  }
  return std::move(p.out);
}

std::vector<CaseResult> unpack_results(std::string_view bytes) {
  Unpacker u(bytes);
  std::vector<CaseResult> results(u.count());
  for (auto& r : results) {
    r.index = static_cast<std::size_t>(u.raw<std::uint64_t>());
    const auto status = u.raw<std::int32_t>();
    bool known = false;
    for (auto s : kCaseStatuses)
      if (static_cast<std::int32_t>(s) == status) {
        r.status = s;
        known = true;
      }
    if (!known) throw std::runtime_error(fmt::format("case results: unknown status {}", status));
    r.message = u.text();
    r.warnings = u.text();
    r.t_end_s = u.raw<double>();
    r.unstable = u.raw<char>() != 0;
    const bool since = u.raw<char>() != 0;
    const double since_s = u.raw<double>();
    if (since) r.unstable_since_s = since_s;
    r.indicator = u.text();
    r.indicator_max = u.raw<double>();
    r.summary.resize(u.count());
    for (auto& v : r.summary) {
      v.name = u.text();
      const bool has = u.raw<char>() != 0;
      const double x = u.raw<double>();
      if (has) v.value = x;
    }
    r.first_events = u.pairs();
    r.event_count = static_cast<std::size_t>(u.raw<std::uint64_t>());
    r.final_state = u.pairs();
    r.final_mode = u.text();
    r.stats.steps = u.raw<long>();
    r.stats.rejected_steps = u.raw<long>();
    r.stats.rhs_evaluations = u.raw<long>();
    r.prepare_s = u.raw<double>();
    r.simulate_s = u.raw<double>();
  }
  if (!u.done()) throw std::runtime_error("case results: bytes left over");
  return results;
}

}  // namespace trackdyn::analysis
