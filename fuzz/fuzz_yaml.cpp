// libFuzzer target: YAML text -> a schema'd struct. Every input must end in a value or a ConfigError;
// anything else (another exception, a crash, a sanitizer report, a hang) is a finding.
// Built three times with TRACKDYN_FUZZ_KIND = 0 (vehicle), 1 (terrain), 2 (scenario); see CMakeLists.txt.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <type_traits>

#include "trackdyn/core/error.hpp"
#include "trackdyn/core/terrain.hpp"
#include "trackdyn/core/vehicle.hpp"
#include "trackdyn/driveline/drive.hpp"
#include "trackdyn/scenarios/planar_scenario.hpp"
#include "trackdyn/io/yaml.hpp"
#include "trackdyn/models/steady/skid_steer.hpp"

#ifndef TRACKDYN_FUZZ_KIND
#define TRACKDYN_FUZZ_KIND 0
#endif

namespace {
using namespace trackdyn;

// A loaded value must also pass the validator (the reader checks the same schema).
template <class T>
void load(const std::string& text) {
  T value{};
  io::YamlReader::from_string(text, "fuzz.yaml").read(value);
  schema::validate(value);
  if constexpr (!std::is_same_v<T, dynamics::Scenario>)  // (the checker has no hook for run-time parameter blocks)
    (void)schema::plausibility_warnings(value);
  if constexpr (std::is_same_v<T, Vehicle>) {
    // A valid vehicle must give a steady model and finite results or a status, never inf/nan.
    try {
      const steady::Model m(value, default_hard_ground());
      steady::SteadyCase c;
      c.steer_ratio = 2.0;
      const auto r = m.solve(c);
      if (r.computed() && !(std::isfinite(r.radius_m) && std::isfinite(r.power_required_W))) std::abort();
    } catch (const ConfigError&) {
    }
  }
  if constexpr (std::is_same_v<T, dynamics::Scenario>) {
    try {
      (void)driveline::make_drive(value.drive, 0.3);
    } catch (const ConfigError&) {
    }
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
#if TRACKDYN_FUZZ_KIND == 0
    load<trackdyn::Vehicle>(text);
#elif TRACKDYN_FUZZ_KIND == 1
    load<trackdyn::Terrain>(text);
#else
    load<trackdyn::dynamics::Scenario>(text);
#endif
  } catch (const trackdyn::ConfigError&) {
    // the expected answer to bad input
  }
  return 0;
}
