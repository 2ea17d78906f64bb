#pragma once
// The columns of a steady-state results table (`trackdyn steady`'s steady.csv, Python's steady_sweep):
// one list with names, units and meanings, so the CLI, the bindings and the docs agree.
#include <functional>
#include <optional>
#include <vector>

#include "trackdyn/models/steady/skid_steer.hpp"

namespace trackdyn::steady {

struct ResultColumn {
  const char* name;
  const char* unit;  // "-" for non-dimensional
  const char* doc;
  std::function<double(const SteadyResult&)> get;
  bool always = false;  // also meaningful for results that are not computed (not steerable, ...)
};

const std::vector<ResultColumn>& result_columns();

// The value a results table shows in column `c` for case `in` and its result `r`: nullopt (a blank)
// where the result is not computed or not finite, except that a failed case still shows the steer ratio
// or radius it asked for.
std::optional<double> table_cell(const ResultColumn& c, const SteadyResult& r, const SteadyCase& in);

}  // namespace trackdyn::steady
