#pragma once
// Named, unit-carrying variables: what a model declares as its states, inputs and outputs. The CSV
// header, the JSON summary, the Python arrays and the docs' column dictionary are all generated from
// these lists (one list per model, written once).
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace trackdyn {

struct Variable {
  std::string name;  // column / state name, snake_case with the unit as suffix where it has one
  std::string unit;  // SI unit ("m/s", "N", "rad/s", "-" for dimensionless, "mode" for a mode name)
  std::string doc;   // one line: what it is, sign convention
  // Valid range of an input (sim::Simulator::set_input refuses a value outside it); unused otherwise.
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
};

using VariableList = std::vector<Variable>;

// Index of `name` in `list`, or nullopt.
inline std::optional<std::size_t> find_variable(const VariableList& list, std::string_view name) {
  for (std::size_t k = 0; k < list.size(); ++k)
    if (list[k].name == name) return k;
  return std::nullopt;
}

// A named slice of a state vector: [offset, offset + size).
struct Slice {
  std::size_t offset = 0, size = 0;
  std::size_t end() const { return offset + size; }
};

}  // namespace trackdyn
