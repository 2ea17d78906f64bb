#pragma once
// One transient run of a prepared scenario with its summary statistics: what `trackdyn run`, the sweep
// and the Python bindings share.
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "trackdyn/scenarios/registry.hpp"
#include "trackdyn/core/variables.hpp"
#include "trackdyn/solver/simulator.hpp"

namespace trackdyn::analysis {

// A summary statistic's value; empty when no finite sample fell in its window (or the output is not
// declared by the model).
struct SummaryValue {
  std::string name;  // SummaryStat::name(), e.g. "side_slip_deg_max_abs"
  std::optional<double> value;
};

// Running statistics of the declared outputs named in a model's summary list, fed sample by sample.
// Non-finite samples are skipped; samples before a statistic's from_s are ignored.
class SummaryAccumulator {
 public:
  SummaryAccumulator(const std::vector<SummaryStat>& stats, const VariableList& outputs);
  void add(double t, std::span<const double> y);
  std::vector<SummaryValue> values() const;
  // The output columns the statistics read (increasing, no repeats).
  std::vector<std::size_t> columns() const;

 private:
  struct Acc {
    SummaryStat stat;
    std::size_t column = 0;
    bool found = false;
    double value = 0.0, sum = 0.0, sum2 = 0.0;
    long n = 0;
  };
  std::vector<Acc> accs_;
};

// A finished run: the simulator's result, with an output that became infinite turned into an
// integrator failure (no physics gives an infinite number), and the summary statistics.
struct RunOutcome {
  sim::SimulationResult result;
  std::vector<SummaryValue> summary;
};

// Simulates `prep` (which must not be `impossible`) sampling on its output grid; every sample goes to
// the summary and then to `also` (e.g. a CSV writer); `snapshots` as for sim::simulate. `also` sees
// every output, or only those of `also_columns` (indices into the model's outputs; the others are NaN,
// and are not computed when the model can skip them). Throws ConfigError if the run's work budget is
// exceeded before starting (sim::check_budget), or for a column index out of range.
RunOutcome run_prepared(const PreparedScenario& prep, const sim::SampleObserver& also = {},
                        const sim::ProgressObserver& progress = {}, const sim::Snapshots& snapshots = {},
                        std::span<const std::size_t> also_columns = {});

}  // namespace trackdyn::analysis
