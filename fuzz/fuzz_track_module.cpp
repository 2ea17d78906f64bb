// libFuzzer target: the track module with random parameters, kinematics and loads. Valid parameters
// (validate() passes) must give finite outputs and friction within mu times the normal load:
// |F_L| <= mu_L G, |F_T| <= mu_T G (each wheel's friction lies inside its friction ellipse), |M| <=
// max(mu) G (L/2 + ...) is not asserted (the moment arm depends on the wheel positions).
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "trackdyn/contact/track_module.hpp"
#include "trackdyn/core/error.hpp"

namespace {
// A double that is usually of physical size but may be anything finite.
double number(FuzzedDataProvider& in, double lo, double hi) {
  switch (in.ConsumeIntegralInRange<int>(0, 3)) {
    case 0: return in.ConsumeFloatingPointInRange<double>(lo, hi);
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

bool finite(double x) { return std::isfinite(x); }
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
  TrackKinematics k;
  k.vx_mps = number(in, -30.0, 30.0);
  k.vy_mps = number(in, -10.0, 10.0);
  k.yaw_rate_radps = number(in, -3.0, 3.0);
  k.belt_speed_mps = number(in, -30.0, 30.0);
  TrackLoad load;
  load.normal_load_N = std::abs(number(in, 0.0, 1e6));
  load.load_centre_x_m = number(in, -p.contact_length_m, p.contact_length_m);
  load.tension_force_N = number(in, -1e6, 1e6);
  std::vector<WheelForce> wheels(p.wheel_x_m.size());
  const TrackForces f = evaluate(p, k, load, wheels.data());
  if (!finite(f.longitudinal_N) || !finite(f.lateral_N) || !finite(f.moment_Nm) || !finite(f.drive_torque_Nm) ||
      !finite(f.spin_pole_x_m) || !finite(f.spin_pole_y_m) || !finite(f.wheel_lift_N))
    std::abort();
  double g = 0.0;
  for (const auto& w : wheels) {
    if (!finite(w.normal_N) || !finite(w.fx_N) || !finite(w.fy_N) || !(w.normal_N >= 0.0)) std::abort();
    g += w.normal_N;
  }
  const double tiny = 1e-9 * (1.0 + g);
  if (std::abs(f.longitudinal_N) > p.mu_longitudinal * g * (1.0 + 1e-12) + tiny) std::abort();
  if (std::abs(f.lateral_N) > p.mu_lateral * g * (1.0 + 1e-12) + tiny) std::abort();
  return 0;
}
