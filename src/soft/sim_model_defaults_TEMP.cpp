// TEMPORARY (branch ride only): default definitions of sim::Model's non-pure virtuals until the lead's
// implementation lands on main. DELETE on merge.
#include <limits>

#include "trackdyn/sim/model.hpp"

namespace trackdyn::sim {
const VariableList& Model::input_variables() const {
  static const VariableList none;
  return none;
}
std::unique_ptr<ModelData> Model::make_data() const { return std::make_unique<ModelData>(); }
void Model::event_functions(double, std::span<const double>, int, ModelData&, std::span<double>) const {}
ModeChange Model::handle_event(std::size_t, double, std::span<double>, int&, ModelData&) const { return {}; }
ModeChange Model::resolve_mode(double, std::span<double>, int&, ModelData&) const { return {}; }
std::string_view Model::mode_name(int) const { return "normal"; }
std::string Model::describe_state(std::span<const double>, int) const { return {}; }
}  // namespace trackdyn::sim
