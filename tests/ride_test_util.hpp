#pragma once
// Test helper: a fixed-step classical RK4 loop over a sim::Model with after_step() once per step
// (the contract sim::Simulator follows), so the ride model can be tested on its own.
#include <functional>
#include <span>
#include <vector>

#include "trackdyn/core/model.hpp"

namespace trackdyn::testing {

using Observer = std::function<void(double t, std::span<const double> x, std::span<const double> y)>;

inline void run_rk4(const sim::Model& m, sim::ModelData& d, double dt, double t_end, const Observer& obs = {},
                    int every = 1) {
  const std::size_t n = m.state_variables().size();
  std::vector<double> x(n), k1(n), k2(n), k3(n), k4(n), tmp(n), y(m.output_variables().size());
  int mode = 0;
  m.initial_state(d, x, mode);
  m.after_step(0.0, x, mode, d);
  const long steps = static_cast<long>(t_end / dt + 0.5);
  for (long s = 0; s < steps; ++s) {
    const double t = static_cast<double>(s) * dt;
    m.derivatives(t, x, mode, d, k1);
    for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + 0.5 * dt * k1[i];
    m.derivatives(t + 0.5 * dt, tmp, mode, d, k2);
    for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + 0.5 * dt * k2[i];
    m.derivatives(t + 0.5 * dt, tmp, mode, d, k3);
    for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + dt * k3[i];
    m.derivatives(t + dt, tmp, mode, d, k4);
    for (std::size_t i = 0; i < n; ++i) x[i] += dt / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    m.after_step(t + dt, x, mode, d);
    if (obs && (s + 1) % every == 0) {
      m.outputs(t + dt, x, mode, d, y);
      obs(t + dt, x, y);
    }
  }
}

}  // namespace trackdyn::testing
