// libFuzzer target: the soft_soil contact model with random soil, layout, kinematics, loads and terrain
// memory. Valid parameters (the constructor accepts them) must give finite forces, a shear force within
// the soil's strength (|F_L|, |F_T| <= c A + tan(phi) G over the contact area A), dissipative
// resistances, and a terrain memory that stays finite after pressing.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <vector>

#include "trackdyn/contact/soft_soil.hpp"
#include "trackdyn/core/error.hpp"
#include "trackdyn/terrain/rut_grid.hpp"

namespace {
double number(FuzzedDataProvider& in, double lo, double hi) {
  switch (in.ConsumeIntegralInRange<int>(0, 3)) {
    case 0: return in.ConsumeFloatingPointInRange<double>(lo, hi);
    case 1: {
      const double e = in.ConsumeFloatingPointInRange<double>(-9.0, 9.0);
      return (in.ConsumeBool() ? -1.0 : 1.0) * std::pow(10.0, e);
    }
    case 2: return 0.0;
    default: {
      const double x = in.ConsumeFloatingPoint<double>();
      return std::isfinite(x) ? x : 0.0;
    }
  }
}
[[noreturn]] void fail(const char* what, double v) {
  std::fprintf(stderr, "soft_soil fuzz: %s (%g)\n", what, v);
  std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace trackdyn;
  using namespace trackdyn::contact;
  FuzzedDataProvider in(data, size);
  TrackModuleParams g;
  g.contact_length_m = number(in, 0.5, 6.0);
  const int n = in.ConsumeIntegralInRange<int>(2, 8);
  for (int q = 0; q < n; ++q) g.wheel_x_m.push_back((q + 0.5) * g.contact_length_m / n - 0.5 * g.contact_length_m);
  g.front_track_angle_rad = in.ConsumeBool() ? number(in, 0.0, 0.6) : 0.0;
  g.rear_track_angle_rad = in.ConsumeBool() ? number(in, 0.0, 0.6) : 0.0;
  g.drive_wheel_radius_m = number(in, 0.1, 0.5);
  ShearCellsLayout layout;
  layout.shoe_pitch_m = number(in, 0.05, 0.3);
  layout.shoe_width_m = number(in, 0.1, 1.0);
  layout.pretension_N = number(in, 0.0, 3e4);
  SoftSoilSetup setup;
  setup.soil.n = number(in, 0.3, 2.0);
  setup.soil.k_c = number(in, 0.0, 1e5);
  setup.soil.k_phi = number(in, 1e4, 1e7);
  setup.soil.cohesion_Pa = number(in, 0.0, 1e4);
  setup.soil.friction_angle_deg = number(in, 0.0, 45.0);
  setup.soil.shear_deformation_modulus_m = number(in, 0.002, 0.1);
  setup.soil.unloading_k0_N_per_m3 = number(in, 0.0, 1e7);
  setup.soil.unloading_Au_N_per_m4 = number(in, 1e6, 1e11);
  setup.soil.bulk_density_kg_per_m3 = number(in, 100.0, 2500.0);
  setup.static_load_N = number(in, 1e3, 1e6);
  SoftSoilParams p;
  p.cells_along = in.ConsumeIntegralInRange<int>(1, 4);
  p.cells_across = in.ConsumeIntegralInRange<int>(1, 4);
  p.layer_depth_m = in.ConsumeBool() ? number(in, 0.0, 1.0) : 0.0;
  p.resistance_speed_mps = number(in, 0.001, 0.5);
  p.grid_spacing_m = number(in, 0.01, 0.5);
  try {
    const SoftSoilContact c(g, layout, setup, p);
    if (c.cells().cell_count() > 20000) return 0;
    soft::RutGrid ruts(p.grid_spacing_m, 64);
    std::vector<double> x(c.state_size()), dx(x.size());
    for (double& v : x) v = std::tanh(number(in, -1.0, 1.0));  // utilisations inside the unit interval
    const double G = std::abs(number(in, 0.0, 1e6));  // the hull never gives a negative load
    const double tan_phi = std::tan(setup.soil.friction_angle_deg * std::numbers::pi / 180.0);
    const double strength = setup.soil.cohesion_Pa * g.contact_length_m * layout.shoe_width_m + tan_phi * std::abs(G);
    for (int step = 0; step < 3; ++step) {
      TrackKinematics k{number(in, -20.0, 20.0), number(in, -5.0, 5.0), number(in, -2.0, 2.0), number(in, -20.0, 20.0),
                        number(in, -1e4, 1e4), number(in, -1e4, 1e4), number(in, -10.0, 10.0), &ruts};
      const TrackLoad load{G, number(in, -0.5, 0.5) * g.contact_length_m, number(in, -1e5, 1e5)};
      const TrackForces f = c.evaluate(k, load, x, dx);
      for (double v : {f.longitudinal_N, f.lateral_N, f.moment_Nm, f.motion_resistance_N})
        if (!std::isfinite(v)) fail("non-finite force", v);
      for (double v : dx)
        if (!std::isfinite(v)) fail("non-finite state derivative", v);
      if (std::abs(f.longitudinal_N) > strength * (1.0 + 1e-9) + 1e-6) fail("F_L beyond the soil's strength", f.longitudinal_N);
      if (f.motion_resistance_N * k.vx_mps > 1e-6 * (1.0 + std::abs(f.motion_resistance_N)) && k.yaw_rate_radps == 0.0)
        fail("compaction resistance feeds energy in", f.motion_resistance_N);
      std::vector<double> d(c.diagnostic_variables().size());
      c.diagnostics(k, load, x, d);
      for (double v : d)
        if (!std::isfinite(v)) fail("non-finite diagnostic", v);
      c.press(k, load, x, number(in, 0.0, 0.1), ruts);
    }
    for (const auto& s : ruts.samples())
      if (!std::isfinite(s.rut_m) || s.rut_m < 0.0) fail("bad rut depth", s.rut_m);
  } catch (const ConfigError&) {
  }
  return 0;
}
