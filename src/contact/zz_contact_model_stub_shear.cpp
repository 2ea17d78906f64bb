// TEMPORARY (branch shear): default implementations of the ContactModel base until the lead's
// src/contact/contact_model.cpp lands on main. Delete on merge.
#include <algorithm>

#include "trackdyn/contact/contact_model.hpp"

namespace trackdyn::contact {
const VariableList& ContactModel::state_variables() const {
  static const VariableList none;
  return none;
}
void ContactModel::initial_state(std::span<double> x) const { std::fill(x.begin(), x.end(), 0.0); }
}  // namespace trackdyn::contact
