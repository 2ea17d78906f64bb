#include "trackdyn/analysis/run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace trackdyn::analysis {

SummaryAccumulator::SummaryAccumulator(const std::vector<SummaryStat>& stats, const VariableList& outputs) {
  for (const auto& st : stats) {
    Acc a;
    a.stat = st;
    if (const auto k = find_variable(outputs, st.output)) {
      a.column = *k;
      a.found = true;
    }
    accs_.push_back(a);
  }
}

void SummaryAccumulator::add(double t, std::span<const double> y) {
  using K = SummaryStat::Kind;
  for (auto& a : accs_) {
    if (!a.found || t < a.stat.from_s) continue;
    const double v = y[a.column];
    if (!std::isfinite(v)) continue;
    switch (a.stat.kind) {
      case K::MaxAbs: a.value = a.n ? std::max(a.value, std::abs(v)) : std::abs(v); break;
      case K::Max: a.value = a.n ? std::max(a.value, v) : v; break;
      case K::Final: a.value = v; break;
      case K::Rms:
      case K::Mean: break;
    }
    a.sum += v;
    a.sum2 += v * v;
    ++a.n;
  }
}

std::vector<std::size_t> SummaryAccumulator::columns() const {
  std::vector<std::size_t> c;
  for (const auto& a : accs_)
    if (a.found) c.push_back(a.column);
  std::sort(c.begin(), c.end());
  c.erase(std::unique(c.begin(), c.end()), c.end());
  return c;
}

std::vector<SummaryValue> SummaryAccumulator::values() const {
  using K = SummaryStat::Kind;
  std::vector<SummaryValue> out;
  out.reserve(accs_.size());
  for (const auto& a : accs_) {
    if (a.n == 0) {
      out.push_back({a.stat.name(), std::nullopt});
      continue;
    }
    double v = a.value;
    if (a.stat.kind == K::Rms) v = std::sqrt(a.sum2 / static_cast<double>(a.n));
    if (a.stat.kind == K::Mean) v = a.sum / static_cast<double>(a.n);
    out.push_back({a.stat.name(), std::isfinite(v) ? std::optional<double>(v) : std::nullopt});
  }
  return out;
}

RunOutcome run_prepared(const PreparedScenario& prep, const sim::SampleObserver& also,
                        const sim::ProgressObserver& progress, const sim::Snapshots& snapshots,
                        std::span<const std::size_t> also_columns) {
  const sim::Model& model = *prep.model;
  const auto& outputs = model.output_variables();
  SummaryAccumulator stats(prep.summary, outputs);
  std::string infinite;  // the first output that became infinite
  // Only the outputs someone reads are computed (the others are NaN), and those are checked: the
  // summary's, and `also`'s (all of them unless also_columns names some).
  const bool all = also && also_columns.empty();
  std::vector<std::size_t> read;
  if (!all) {
    read = stats.columns();
    if (also) {
      for (const std::size_t k : also_columns) {
        if (k >= outputs.size())
          throw ConfigError({}, "columns", fmt::format("output column {} of a model with {} outputs", k, outputs.size()));
        read.push_back(k);
      }
      std::sort(read.begin(), read.end());
      read.erase(std::unique(read.begin(), read.end()), read.end());
    }
  }
  std::vector<std::size_t> checked = read;
  if (all) {
    checked.resize(outputs.size());
    std::iota(checked.begin(), checked.end(), std::size_t{0});
  }
  // The largest magnitude of the checked outputs (NaN, "not defined here", is skipped: a < NaN is
  // false): one vectorisable pass; only an infinite one is then looked for.
  auto largest = [&](std::span<const double> y) {
    double m = 0.0;
    if (all) {
      for (const double v : y) m = m < std::abs(v) ? std::abs(v) : m;
    } else {
      for (const std::size_t k : checked) m = m < std::abs(y[k]) ? std::abs(y[k]) : m;
    }
    return m;
  };
  auto on_sample = [&](const sim::Sample& s) {
    if (infinite.empty() && std::isinf(largest(s.y)))
      for (std::size_t k : checked)
        if (std::isinf(s.y[k])) {
          infinite = fmt::format("output {} became infinite at t = {:.6g} s", outputs[k].name, s.t);
          break;
        }
    if (!infinite.empty()) return;  // nothing infinite reaches a table: the rows end before it
    stats.add(s.t, s.y);
    if (also) also(s);
  };
  const bool observe = also || !prep.summary.empty();
  RunOutcome out;
  try {
    out.result = sim::simulate(model, prep.options(), observe ? sim::SampleObserver(on_sample) : sim::SampleObserver(),
                               progress, nullptr, snapshots, read);
  } catch (const ConfigError& e) {  // found at the start (e.g. an initial state that overflows): the scenario's
    if (e.file().empty()) throw e.with_file(prep.file);
    throw;
  }
  if (!infinite.empty() && out.result.status != sim::Status::IntegratorFailed) {
    out.result.status = sim::Status::IntegratorFailed;
    out.result.message = infinite + " (inputs whose derived quantities overflow?)";
  }
  out.summary = stats.values();
  return out;
}

}  // namespace trackdyn::analysis
