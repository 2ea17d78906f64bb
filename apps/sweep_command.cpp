// `trackdyn sweep STUDY.yaml [--threads N] [--out DIR] [--plot] [-q] [--set ...]`.
#include "sweep_command.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli_checks.hpp"
#include "cli_common.hpp"
#include "process_group.hpp"
#include "provenance.hpp"
#include "trackdyn/analysis/parallel.hpp"
#include "trackdyn/analysis/sweep.hpp"
#include "trackdyn/core/version.hpp"
#include "trackdyn/io/cache.hpp"
#include "trackdyn/io/json.hpp"
#include "trackdyn/solver/cost.hpp"

namespace trackdyn::cli {

namespace {
struct SweepOptions {
  std::string study, out_dir;
  std::vector<std::string> sets;
  int threads = 0;  // 0: every core (one thread per rank under mpirun)
  long long max_cases = 0;  // 0: the study's max_cases
  double max_wall_time_s = 3600.0;  // refused before starting above this estimate (one process)
  bool plot = false, quiet = false;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string clock_text(double s) {
  if (s < 10.0) return fmt::format("{:.1f} s", s);
  if (s < 60.0) return fmt::format("{:.0f} s", s);
  if (s < 3600.0) return fmt::format("{:.0f} min {:02.0f} s", std::floor(s / 60.0), std::fmod(s, 60.0));
  return fmt::format("{:.0f} h {:02.0f} min", std::floor(s / 3600.0), std::fmod(s / 60.0, 60.0));
}

// Results of all ranks on rank 0, in case order (each other rank's results packed as bytes; rank 0's
// own stay in memory), and how many cases each rank ran.
std::vector<analysis::CaseResult> gather_results(const ProcessGroup& world, std::vector<analysis::CaseResult> mine,
                                                 std::size_t total, std::vector<std::size_t>& per_rank) {
  per_rank.assign(static_cast<std::size_t>(world.size()), 0);
  per_rank[static_cast<std::size_t>(world.rank())] = mine.size();
  if (world.size() == 1) return mine;
  const auto parts = world.gather(world.root() ? std::string() : analysis::pack_results(mine));
  if (!world.root()) return {};
  std::vector<analysis::CaseResult> all(total);
  std::vector<bool> seen(total, false);
  const auto place = [&](analysis::CaseResult r) {
    if (r.index >= total || seen[r.index]) throw std::runtime_error("MPI gather: a case came back twice or out of range");
    seen[r.index] = true;
    all[r.index] = std::move(r);
  };
  for (auto& r : mine) place(std::move(r));
  for (std::size_t k = 0; k < parts.size(); ++k)
    if (static_cast<int>(k) != world.rank())
      for (auto& r : analysis::unpack_results(parts[k])) {
        place(std::move(r));
        ++per_rank[k];
      }
  for (std::size_t i = 0; i < total; ++i)
    if (!seen[i]) throw std::runtime_error(fmt::format("MPI gather: case {} is missing", i));
  return all;
}

// The self-contained echo: DIR/scenario/ holds the base scenario with the fixed overrides applied (and
// its vehicle, terrain, ... beside it), DIR/study.yaml the study on it: `trackdyn sweep study.yaml` in
// DIR repeats the sweep.
void write_echo(const std::string& dir, const analysis::SweepPlan& p) {
  if (!p.base || p.base->echo.empty()) return;
  const OutputDir scenario(std::filesystem::path(dir) / "scenario");
  for (const auto& f : p.base->echo) scenario.write(f.name, f.text);
  nlohmann::json study = io::to_json(p.study);
  study["scenario"] = "scenario/scenario.yaml";
  study["set"] = nlohmann::json::array();  // applied in the echoed scenario
  OutputDir(dir).write("study.yaml", fmt::format("# {} as run by trackdyn {} on {}: `{}`.\n# Self-contained (the fixed "
                                                       "overrides are applied in scenario/): `trackdyn sweep study.yaml` "
                                                       "repeats the sweep.\n",
                                                       p.study_file, version(), provenance({})["utc_time"].get<std::string>(),
                                                       command_line()) +
                                               study.dump(2) + "\n");
}

int run_sweep_command(const SweepOptions& o) {
  const auto group = make_process_group();  // MPI_Init only under mpirun
  const ProcessGroup& world = *group;
  // Every rank plans (the same files give the same plan); all agree before anything runs or is written.
  std::optional<analysis::SweepPlan> plan;
  std::exception_ptr error;
  try {
    if (o.plot && o.out_dir.empty()) throw UsageError("--plot needs --out DIR");
    plan = analysis::plan_sweep(o.study, o.sets, o.max_cases);
    if (world.root() && !o.out_dir.empty()) check_output_folder(o.out_dir);  // before the work, not after it
  } catch (...) {
    error = std::current_exception();
  }
  if (!world.all_ok(!error)) {
    if (error && world.root()) std::rethrow_exception(error);
    if (world.root()) fmt::print(stderr, "trackdyn: error: another MPI rank could not read the study {}\n", o.study);
    return kBadInput;
  }
  const auto& p = *plan;
  const std::size_t total = p.cases.size();
  // One process: every case in one parallel run. Several ranks: the cases in chunks of decreasing size
  // (guided self-scheduling: a quarter of the remaining cases per rank, at least kMinChunk), each rank
  // taking the next chunk from a shared counter when it has finished one. A rank on a slower or busier
  // core takes fewer cases, and the ranks finish within about one small chunk of each other. The
  // chunk boundaries are the same on every rank; results are placed by case index, so the table does
  // not depend on which rank ran what.
  std::vector<std::size_t> chunk_start{0};
  if (world.size() > 1) {
    constexpr std::size_t kMinChunk = 8;
    const std::size_t share = 4 * static_cast<std::size_t>(world.size());
    while (chunk_start.back() < total) {
      const std::size_t rest = total - chunk_start.back();
      chunk_start.push_back(chunk_start.back() + std::min(rest, std::max(kMinChunk, (rest + share - 1) / share)));
    }
  } else {
    chunk_start.push_back(total);
  }
  const unsigned threads = analysis::worker_count(std::max<std::size_t>(total / static_cast<std::size_t>(world.size()), 1),
                                                  o.threads > 0 ? static_cast<unsigned>(o.threads) : world.size() > 1 ? 1u : 0u);

  const bool tty = world.root() && !o.quiet && isatty(STDERR_FILENO);
  const auto t0 = std::chrono::steady_clock::now();
  // The cost before starting (one process): the cases times a case's cost, from the base scenario's least
  // work (sim::estimate_cost: a bound no case beats) and, for a study of more than kPilotMin cases, from
  // kPilot cases spread over it, run first and timed (their results are kept). Beyond --max-wall-time the
  // study is refused (exit 2) with the estimate.
  std::vector<analysis::CaseResult> pilot;
  if (world.size() == 1 && total > 0) {
    constexpr std::size_t kPilotMin = 64, kPilot = 8;
    const double per_thread = static_cast<double>(total) / static_cast<double>(threads);
    const auto least = sim::estimate_cost(p.base->options(), *p.base->model);
    double estimate = least.wall_s * per_thread;
    std::string from = fmt::format("at least {:.3g} s per case from the base scenario's least work ({})", least.wall_s,
                                   least.text());
    auto refuse_beyond_budget = [&] {
      if (estimate > o.max_wall_time_s)
        throw UsageError(fmt::format("{}: {} cases on {} thread{} are estimated to take {} ({}), more than --max-wall-time "
                                     "= {:g} s: raise it to run anyway, or run fewer cases",
                                     o.study, total, threads, threads == 1 ? "" : "s", clock_text(estimate), from,
                                     o.max_wall_time_s));
    };
    refuse_beyond_budget();
    if (total > kPilotMin) {
      std::vector<std::size_t> idx(kPilot);
      for (std::size_t j = 0; j < kPilot; ++j) idx[j] = j * total / kPilot;
      pilot = analysis::run_cases(p, idx, threads);
      double sum = 0.0;
      for (const auto& r : pilot) sum += r.prepare_s + r.simulate_s;
      const double per_case = sum / static_cast<double>(kPilot);
      if (per_case * per_thread > estimate) {
        estimate = per_case * per_thread;
        from = fmt::format("{:.3g} ms per case on average over {} cases spread over the study", 1e3 * per_case, kPilot);
      }
      refuse_beyond_budget();
    }
    if (!o.quiet)
      fmt::print(stderr, "  sweep: {} cases on {} thread{}, estimated {} ({})\n", total, threads, threads == 1 ? "" : "s",
                 clock_text(estimate), from);
  }
  auto last = t0;
  // Progress: the cases before rank 0's current chunk have been handed out (nearly all done), plus
  // those of the chunk it has done.
  std::size_t before = 0;
  auto on_progress = [&](const analysis::SweepProgress& pr) {
    const auto now = std::chrono::steady_clock::now();
    const std::size_t done = std::min(total, before + pr.done);
    if (done != total && now - last < std::chrono::milliseconds(200)) return;
    last = now;
    const double elapsed = seconds_since(t0);
    const double eta = elapsed / static_cast<double>(std::max<std::size_t>(done, 1)) * static_cast<double>(total - done);
    fmt::print(stderr, "\r  sweep: {}{}/{} cases ({:.1f} %), {} elapsed, ETA {}   ", world.size() > 1 ? "about " : "", done,
               total, 100.0 * static_cast<double>(done) / static_cast<double>(total), clock_text(elapsed), clock_text(eta));
  };
  std::vector<analysis::CaseResult> results;
  error = nullptr;
  try {
    const io::CacheScope cache;  // YAML files parsed once for all chunks
    const auto counter = world.shared_counter();  // a collective: created and destroyed on every rank
    try {
      const auto chunks = static_cast<long long>(chunk_start.size() - 1);
      for (long long c = counter->fetch_add(1); c < chunks; c = counter->fetch_add(1)) {
        const auto k = static_cast<std::size_t>(c);
        std::vector<std::size_t> mine;
        for (std::size_t i = chunk_start[k]; i < chunk_start[k + 1]; ++i)
          if (std::none_of(pilot.begin(), pilot.end(), [&](const auto& r) { return r.index == i; })) mine.push_back(i);
        before = chunk_start[k];
        auto part = analysis::run_cases(p, mine, threads, tty ? analysis::SweepProgressObserver(on_progress)
                                                              : analysis::SweepProgressObserver());
        results.insert(results.end(), std::make_move_iterator(part.begin()), std::make_move_iterator(part.end()));
      }
    } catch (...) {
      error = std::current_exception();  // the counter is still destroyed on this rank (collectively)
    }
  } catch (...) {
    if (!error) error = std::current_exception();
  }
  if (tty) fmt::print(stderr, "\r{:80}\r", "");
  if (!world.all_ok(!error)) {
    if (error) std::rethrow_exception(error);
    throw std::runtime_error("another MPI rank failed while running its cases");
  }
  if (!pilot.empty()) {  // one process: the pilot cases join the others in case order
    results.insert(results.end(), std::make_move_iterator(pilot.begin()), std::make_move_iterator(pilot.end()));
    std::sort(results.begin(), results.end(), [](const auto& a, const auto& b) { return a.index < b.index; });
  }
  std::vector<std::size_t> per_rank;
  results = gather_results(world, std::move(results), total, per_rank);
  const double wall = seconds_since(t0);
  if (!world.root()) return kOk;

  double prepare_s = 0.0, simulate_s = 0.0;
  for (const auto& r : results) {
    prepare_s += r.prepare_s;
    simulate_s += r.simulate_s;
  }
  const auto counts = analysis::status_counts(results);
  nlohmann::json j;
  j["command"] = "trackdyn sweep";
  j["study_file"] = o.study;
  j["study"] = io::to_json(p.study);
  j["scenario_file"] = p.scenario_file;
  j["model"] = std::string(p.model->name);
  j["overrides"] = p.fixed;
  j["cases"] = total;
  j["status_counts"] = counts;
  // The base scenario's plausibility warnings (every case has them) and how many cases have any.
  auto warnings = nlohmann::json::array();
  for (const auto& w : p.base->warnings) warnings.push_back(w.text());
  j["warnings"] = warnings;
  j["cases_with_warnings"] = std::count_if(results.begin(), results.end(), [](const auto& r) { return !r.warnings.empty(); });
  auto columns = nlohmann::json::array();
  for (const auto& c : analysis::sweep_columns(p, results))
    columns.push_back({{"name", c.name}, {"unit", c.unit}, {"doc", c.doc}});
  j["columns"] = columns;
  j["wall_s"] = wall;
  j["threads_per_rank"] = threads;
  j["ranks"] = world.size();
  j["cases_per_rank"] = per_rank;
  j["built_with_mpi"] = built_with_mpi();
  j["time_per_case_s"] = {{"prepare", total ? prepare_s / static_cast<double>(total) : 0.0},
                          {"simulate", total ? simulate_s / static_cast<double>(total) : 0.0}};
  j["provenance"] = provenance(p.fixed);
  j["results_file"] = "sweep.csv";

  if (!o.out_dir.empty()) {
    const OutputDir out(o.out_dir);
    out.write("sweep.csv", analysis::sweep_csv(p, results));
    out.write("sweep.json", j.dump(2) + "\n");
    write_echo(o.out_dir, p);
  }
  const auto count = [&](const char* s) { return counts[s].get<long>(); };
  if (!o.quiet) {
    std::string tally;
    for (const auto& [k, v] : counts.items())
      if (v.get<long>() > 0) tally += fmt::format("{}{} {}", tally.empty() ? "" : ", ", v.get<long>(), k);
    fmt::print("trackdyn sweep: {}: {} cases in {:.2f} s ({} thread{} x {} rank{}): {}\n",
               p.study.name.empty() ? o.study : p.study.name, total, wall, threads, threads == 1 ? "" : "s", world.size(),
               world.size() == 1 ? "" : "s", tally.empty() ? "no cases" : tally);
    if (!o.out_dir.empty()) fmt::print("  wrote {}/sweep.csv and sweep.json\n", o.out_dir);
  }
  if (total > 0 && count("bad_input") == static_cast<long>(total))
    fmt::print(stderr, "trackdyn: warning: every case is bad_input (see the message column), e.g.: {}\n",
               results.front().message);
  if (o.plot) {
    const int rc = run_plot("sweep", {o.out_dir});
    if (rc != 0) {
      fmt::print(stderr, "trackdyn: plotting failed (exit {}); CSV and JSON are complete in {}\n", rc, o.out_dir);
      return kPlotFailed;
    }
    if (!o.quiet) fmt::print("  wrote the plots to {}\n", o.out_dir);
  }
  return kOk;
}
}  // namespace

void add_sweep_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<SweepOptions>();
  auto* cmd = app.add_subcommand(
      "sweep", "run a study: a grid, list or Latin hypercube of cases over one scenario (any model), on every core; "
               "under mpirun (built with MPI) the cases are split across the ranks");
  cmd->add_option("study", o->study, "study YAML file (trackdyn schema study)")->required();
  cmd->add_option("--threads", o->threads, "threads per process (default: every core; under mpirun: 1 per rank)")
      ->check(whole_number(1, 4096));
  cmd->add_option("--out", o->out_dir, "write sweep.csv and sweep.json to this folder");
  cmd->add_option("--set", o->sets, "override a scenario parameter in every case, e.g. load_transfer=quasi_static");
  cmd->add_option("--max-cases", o->max_cases, "refuse a study with more cases than this (default: the study's max_cases)")
      ->check(whole_number(1, 1000000LL));  // the study's max_cases bound: inputs and results are held in memory
  cmd->add_option("--max-wall-time", o->max_wall_time_s,
                  "refuse a study estimated (before starting: the base scenario's least work, and for more than 64 cases "
                  "8 cases spread over it, run first and kept) to take longer than this many seconds of wall time "
                  "(default 3600; one process only)")
      ->check(finite_number(0.0, 1e9, true, "s"));
  cmd->add_flag("--plot", o->plot, "also write PNG summary plots (needs --out)");
  cmd->add_flag("--quiet,-q", o->quiet, "no summary line, no progress");
  cmd->callback([o, &exit_code] { exit_code = run_sweep_command(*o); });
}

}  // namespace trackdyn::cli
