#include "trackdyn/driveline/drive_model.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "trackdyn/core/error.hpp"

namespace trackdyn::driveline {

namespace {
void expect_size(const DriveModel& m, std::string_view what, std::size_t got, std::size_t want) {
  if (got != want)
    throw ConfigError({}, std::string(what),
                      fmt::format("drive '{}': expected {} entries, got {}", m.name(), want, got));
}
}  // namespace

VariableList DriveModel::do_state_variables() const {
  VariableList v;
  for (std::size_t k = 0; k < do_state_size(); ++k) v.push_back({"drive_state" + std::to_string(k), "-", "drive state"});
  return v;
}

DriveState DriveModel::initial_state(double v0_mps) const {
  if (!std::isfinite(v0_mps)) throw ConfigError({}, "v0_mps", fmt::format("expected a finite speed, got {}", v0_mps));
  DriveState s = do_initial_state(v0_mps);
  expect_size(*this, "initial state", s.x.size(), state_size());
  return s;
}

SidePair DriveModel::belt_speeds(double t, StateRef s) const {
  expect_size(*this, "drive state", s.x.size(), state_size());
  return do_belt_speeds(t, s);
}

void DriveModel::derivatives(double t, StateRef s, SidePair track_force_N, std::span<double> dxdt) const {
  expect_size(*this, "drive state", s.x.size(), state_size());
  expect_size(*this, "drive state derivative", dxdt.size(), state_size());
  do_derivatives(t, s, track_force_N, dxdt);
}

void DriveModel::event_functions(double t, StateRef s, SidePair track_force_N, std::span<double> g) const {
  expect_size(*this, "drive state", s.x.size(), state_size());
  expect_size(*this, "drive event functions", g.size(), event_count());
  do_event_functions(t, s, track_force_N, g);
}

ModeChange DriveModel::handle_event(std::size_t k, double t, std::span<double> x, int& mode,
                                    SidePair track_force_N, std::span<const double> inputs) const {
  expect_size(*this, "drive state", x.size(), state_size());
  if (k >= event_count())
    throw ConfigError({}, "event", fmt::format("drive '{}' has {} event functions, got index {}", name(), event_count(), k));
  return do_handle_event(k, t, x, mode, track_force_N, inputs);
}

ModeChange DriveModel::resolve_mode(double t, std::span<double> x, int& mode, SidePair track_force_N,
                                    std::span<const double> inputs) const {
  expect_size(*this, "drive state", x.size(), state_size());
  return do_resolve_mode(t, x, mode, track_force_N, inputs);
}

DriveOutputs DriveModel::outputs(double t, StateRef s, SidePair track_force_N) const {
  expect_size(*this, "drive state", s.x.size(), state_size());
  return do_outputs(t, s, track_force_N);
}

ModeChange DriveModel::do_handle_event(std::size_t, double, std::span<double>, int& mode, SidePair,
                                       std::span<const double>) const {
  return {false, mode, mode, {}};
}

}  // namespace trackdyn::driveline
