#include "trackdyn/core/model.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace trackdyn::sim {

const VariableList& Model::input_variables() const {
  static const VariableList none;
  return none;
}

void Model::scheduled_inputs(double, std::span<double> u) const {
  for (double& v : u) v = std::numeric_limits<double>::quiet_NaN();
}

std::unique_ptr<ModelData> Model::make_data() const {
  auto d = std::make_unique<ModelData>();
  d->inputs.assign(input_variables().size(), std::numeric_limits<double>::quiet_NaN());
  return d;
}

void Model::event_functions(double, std::span<const double>, int, ModelData&, std::span<double>) const {}

ModeChange Model::handle_event(std::size_t, double, std::span<double>, int& mode, ModelData&) const {
  return {false, mode, mode, {}};
}

ModeChange Model::resolve_mode(double, std::span<double>, int& mode, ModelData&) const { return {false, mode, mode, {}}; }

void Model::selected_outputs(double t, std::span<const double> x, int mode, ModelData& data,
                             std::span<const std::size_t>, std::span<double> y) const {
  outputs(t, x, mode, data, y);
}

std::string_view Model::mode_name(int) const { return "continuous"; }

std::string Model::describe_state(std::span<const double> x, int mode) const {
  const auto& vars = state_variables();
  std::string s;
  for (std::size_t k = 0; k < x.size() && k < vars.size() && k < 8; ++k)
    s += fmt::format("{}{} {:.4g} {}", k ? ", " : "", vars[k].name, x[k], vars[k].unit);
  if (x.size() > 8) s += fmt::format(", ... ({} states)", x.size());
  return s + fmt::format(", mode {}", mode_name(mode));
}

}  // namespace trackdyn::sim
