#include "trackdyn/contact/contact_model.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "trackdyn/core/error.hpp"

namespace trackdyn::contact {

const VariableList& ContactModel::state_variables() const {
  static const VariableList none;
  return none;
}

const VariableList& ContactModel::diagnostic_variables() const {
  static const VariableList none;
  return none;
}

void ContactModel::initial_state(std::span<double> x) const { std::fill(x.begin(), x.end(), 0.0); }

bool ContactModel::prepare(const TrackKinematics&, std::span<const double>, std::span<double>, LoadFreePart&) const {
  return false;
}

TrackForces ContactModel::evaluate(const TrackKinematics& k, const TrackLoad& load, std::span<const double> x,
                                   std::span<double> dxdt, WheelForce* wheels) const {
  LoadFreePart part;
  if (!prepare(k, x, dxdt, part))
    throw ConfigError({}, "contact", std::string(name()) + ": implements neither evaluate() nor prepare()");
  return evaluate_prepared(k, load, part, wheels);
}

TrackForces ContactModel::evaluate_prepared(const TrackKinematics&, const TrackLoad&, const LoadFreePart&,
                                            WheelForce*) const {
  throw ConfigError({}, "contact", std::string(name()) + ": evaluate_prepared() without prepare()");
}

SlipCoupling ContactModel::slip_coupling(double load_N) const {
  const auto& g = geometry();
  SlipCoupling c;
  c.damping_Ns_per_m = g.mu_longitudinal * load_N / g.regularisation_speed_mps;
  c.damping_origin = fmt::format("contact regularisation_speed_mps = {:g} m/s (slip damping mu {:g} x track load {:.3g} N / "
                                 "regularisation speed = {:.3g} N s/m) (while the road wheels slide slower than it)",
                                 g.regularisation_speed_mps, g.mu_longitudinal, load_N, c.damping_Ns_per_m);
  return c;
}

// TrackModuleContact: src/contact/track_module.cpp (beside the module it forwards to).

}  // namespace trackdyn::contact
