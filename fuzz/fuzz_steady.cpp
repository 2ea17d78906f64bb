// libFuzzer target: the steady-state skid-steer solve with random (valid or not) vehicles, terrains
// and cases. Bad inputs must be ConfigErrors; every result must be finite where it is computed, and
// a status otherwise; solving twice gives the same result.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <utility>
#include <cstdlib>
#include <cstdio>
#include <cstring>

#include "trackdyn/core/error.hpp"
#include "trackdyn/models/steady/skid_steer.hpp"

namespace {
double number(FuzzedDataProvider& in, double lo, double hi) {
  switch (in.ConsumeIntegralInRange<int>(0, 3)) {
    case 0: {  // bounds may come from earlier fuzzed values: order them, keep them finite
      if (!(lo <= hi)) std::swap(lo, hi);
      if (!std::isfinite(lo) || !std::isfinite(hi)) return 0.0;
      return in.ConsumeFloatingPointInRange<double>(lo, hi);
    }
    case 1: {
      const double e = in.ConsumeFloatingPointInRange<double>(-300.0, 300.0);
      return (in.ConsumeBool() ? -1.0 : 1.0) * std::pow(10.0, e);
    }
    case 2: return in.ConsumeBool() ? 0.0 : 5e-324;
    default: return in.ConsumeFloatingPoint<double>();
  }
}
bool same(const trackdyn::steady::SteadyResult& a, const trackdyn::steady::SteadyResult& b) {
  return a.status == b.status && std::memcmp(&a.radius_m, &b.radius_m, sizeof(double)) == 0 &&
         std::memcmp(&a.power_required_W, &b.power_required_W, sizeof(double)) == 0;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace trackdyn;
  FuzzedDataProvider in(data, size);
  Vehicle v;
  v.mass_kg = number(in, 100.0, 1e5);
  v.track.contact_length_m = number(in, 0.3, 10.0);
  v.track.gauge_m = number(in, 0.3, 5.0);
  v.track.sprocket_radius_m = number(in, 0.05, 1.0);
  v.driveline.engine_power_kW = in.ConsumeBool() ? 0.0 : number(in, 10.0, 2000.0);
  v.driveline.steering = in.ConsumeBool() ? SteeringPower::Regenerative : SteeringPower::NonRegenerative;
  Terrain t;
  t.friction_coefficient = number(in, 0.05, 1.5);
  t.specific_rolling_resistance = number(in, 0.0, 0.3);
  t.gravity_mps2 = in.ConsumeBool() ? 9.81 : number(in, 1.0, 30.0);
  steady::SteadyCase c;
  if (in.ConsumeBool()) c.steer_ratio = number(in, 1.0, 20.0);
  else c.radius_m = number(in, 0.1, 1000.0);
  c.speed_mps = number(in, 0.0, 30.0);
  c.gradient_deg = number(in, -45.0, 45.0);
  c.acceleration_mps2 = number(in, -5.0, 5.0);
  if (in.ConsumeBool()) c.available_power_kW = number(in, 0.0, 2000.0);
  try {
    if (std::getenv("FUZZ_PRINT"))
      std::fprintf(stderr, "m=%.17g L=%.17g C=%.17g r=%.17g P=%g mu=%.17g srr=%.17g g=%.17g n=%.17g R=%.17g v=%.17g grad=%.17g a=%.17g pw=%g\n", v.mass_kg, v.track.contact_length_m, v.track.gauge_m, v.track.sprocket_radius_m, v.driveline.engine_power_kW, t.friction_coefficient, t.specific_rolling_resistance, t.gravity_mps2, c.steer_ratio.value_or(-1), c.radius_m.value_or(-1), c.speed_mps, c.gradient_deg, c.acceleration_mps2, c.available_power_kW.value_or(-1));
    const steady::Model m(v, t);
    const auto r = m.solve(c);
    const double always[] = {r.geometric_ratio, r.operating_condition, r.operating_condition_limit, r.speed_mps,
                             r.acceleration_mps2};
    for (double x : always)
      if (!std::isfinite(x)) std::abort();
    if (r.computed()) {
      const double nums[] = {r.radius_m, r.steer_ratio, r.torque_outer_Nm, r.torque_inner_Nm, r.yaw_rate_radps,
                             r.sprocket_speed_outer_radps, r.sprocket_speed_inner_radps, r.slip_factor,
                             r.power_regenerative_W, r.power_non_regenerative_W, r.power_required_W,
                             r.lateral_acceleration_mps2};
      for (double x : nums)
        if (!std::isfinite(x)) std::abort();
    }
    if (!same(r, m.solve(c))) std::abort();
  } catch (const ConfigError&) {
  }
  return 0;
}
