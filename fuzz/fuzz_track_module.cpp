// libFuzzer target: the track module with random parameters, kinematics and loads. Valid parameters
// (validate() passes) must give finite outputs and friction within mu times the normal load:
// |F_L| <= mu_L G, |F_T| <= mu_T G (each wheel's friction lies inside its friction ellipse), |M| <=
// max(mu) G (L/2 + ...) is not asserted (the moment arm depends on the wheel positions).
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <utility>
#include <cstdlib>
#include <vector>

#include "trackdyn/contact/track_module.hpp"
#include "trackdyn/core/error.hpp"

namespace {
// A double that is usually of physical size but may be anything finite.
double number(FuzzedDataProvider& in, double lo, double hi) {
  switch (in.ConsumeIntegralInRange<int>(0, 3)) {
    case 0: {  // bounds may come from earlier fuzzed values: order them, keep them finite
      if (!(lo <= hi)) std::swap(lo, hi);
      if (!std::isfinite(lo) || !std::isfinite(hi)) return 0.0;
      return in.ConsumeFloatingPointInRange<double>(lo, hi);
    }
    case 1: {
      const double e = in.ConsumeFloatingPointInRange<double>(-12.0, 12.0);
      return (in.ConsumeBool() ? -1.0 : 1.0) * std::pow(10.0, e);
    }
    case 2: return 0.0;
    default: {
      const double x = in.ConsumeFloatingPoint<double>();
      return std::isfinite(x) ? x : 0.0;
    }
  }
}

bool is_finite(double x) { return std::isfinite(x); }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace trackdyn::contact;
  FuzzedDataProvider in(data, size);
  TrackModuleParams p;
  p.contact_length_m = number(in, 0.1, 10.0);
  const int n = in.ConsumeIntegralInRange<int>(0, 24);
  std::vector<double> x;
  for (int i = 0; i < n; ++i) x.push_back(number(in, -0.5 * p.contact_length_m, 0.5 * p.contact_length_m));
  if (in.ConsumeBool()) std::sort(x.begin(), x.end());
  p.wheel_x_m = x;
  p.mu_longitudinal = number(in, 0.05, 1.5);
  p.mu_lateral = in.ConsumeBool() ? p.mu_longitudinal : number(in, 0.05, 1.5);
  p.front_track_angle_rad = number(in, 0.0, 1.2);
  p.rear_track_angle_rad = number(in, 0.0, 1.2);
  p.drive_wheel_radius_m = number(in, 0.05, 1.0);
  p.law = in.ConsumeBool() ? FrictionLaw::Smooth : FrictionLaw::LinearSaturated;
  p.regularisation_speed_mps = number(in, 1e-4, 0.5);
  try {
    validate(p);
  } catch (const trackdyn::ConfigError&) {
    return 0;
  }
  // States of up to 10^6 m/s, 10^4 rad/s and loads of 10^9 N (far beyond physics, as in a diverging
  // integration) must still give finite outputs; non-finite states are the integrator's to catch.
  const auto clamp = [](double x, double m) { return std::clamp(x, -m, m); };
  TrackKinematics k;
  k.vx_mps = clamp(number(in, -30.0, 30.0), 1e6);
  k.vy_mps = clamp(number(in, -10.0, 10.0), 1e6);
  k.yaw_rate_radps = clamp(number(in, -3.0, 3.0), 1e4);
  k.belt_speed_mps = clamp(number(in, -30.0, 30.0), 1e6);
  TrackLoad load;
  load.normal_load_N = std::abs(clamp(number(in, 0.0, 1e6), 1e9));
  load.load_centre_x_m = clamp(number(in, -p.contact_length_m, p.contact_length_m), 1e4);
  load.tension_force_N = clamp(number(in, -1e6, 1e6), 1e9);
  std::vector<WheelForce> wheels(p.wheel_x_m.size());
  const TrackForces f = evaluate(p, k, load, wheels.data());
  if (std::getenv("FUZZ_PRINT")) {  // triage: FUZZ_PRINT=1 ./fuzz_track_module CRASH_FILE
    std::fprintf(stderr, "L=%.17g n=%zu muL=%.17g muT=%.17g af=%.17g ar=%.17g r=%.17g law=%d vreg=%.17g\n",
                 p.contact_length_m, p.wheel_x_m.size(), p.mu_longitudinal, p.mu_lateral, p.front_track_angle_rad,
                 p.rear_track_angle_rad, p.drive_wheel_radius_m, static_cast<int>(p.law), p.regularisation_speed_mps);
    for (double xw : p.wheel_x_m) std::fprintf(stderr, "  x=%.17g\n", xw);
    std::fprintf(stderr, "vx=%.17g vy=%.17g r=%.17g belt=%.17g G=%.17g xc=%.17g T=%.17g\n", k.vx_mps, k.vy_mps,
                 k.yaw_rate_radps, k.belt_speed_mps, load.normal_load_N, load.load_centre_x_m, load.tension_force_N);
    std::fprintf(stderr, "FL=%g FT=%g M=%g Md=%g pole=%g,%g lift=%g\n", f.longitudinal_N, f.lateral_N, f.moment_Nm,
                 f.drive_torque_Nm, f.spin_pole_x_m, f.spin_pole_y_m, f.wheel_lift_N);
  }
  if (!is_finite(f.longitudinal_N) || !is_finite(f.lateral_N) || !is_finite(f.moment_Nm) || !is_finite(f.drive_torque_Nm) ||
      !is_finite(f.spin_pole_x_m) || !is_finite(f.spin_pole_y_m) || !is_finite(f.wheel_lift_N))
    std::abort();
  double g = 0.0;
  for (const auto& w : wheels) {
    if (!is_finite(w.normal_N) || !is_finite(w.fx_N) || !is_finite(w.fy_N) || !(w.normal_N >= 0.0)) std::abort();
    g += w.normal_N;
  }
  const double tiny = 1e-9 * (1.0 + g);
  if (std::abs(f.longitudinal_N) > p.mu_longitudinal * g * (1.0 + 1e-12) + tiny) std::abort();
  if (std::abs(f.lateral_N) > p.mu_lateral * g * (1.0 + 1e-12) + tiny) std::abort();
  return 0;
}
