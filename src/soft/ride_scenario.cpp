#include <nlohmann/json.hpp>

#include "trackdyn/analysis/registry.hpp"
#include "trackdyn/io/json.hpp"
#include "trackdyn/soft/ride_model.hpp"

namespace trackdyn::soft {

analysis::PreparedScenario prepare_ride_scenario(const std::string& scenario_file,
                                                 const std::vector<std::string>& overrides) {
  PreparedRide r = prepare_ride(scenario_file, overrides);
  analysis::PreparedScenario p;
  p.file = scenario_file;
  p.setup.name = r.scenario.name;
  p.setup.description = r.scenario.description;
  p.setup.model = "ride";
  p.setup.duration_s = r.options.duration_s;
  p.setup.integrator = r.options.integrator;
  p.setup.output_interval_s = r.options.output_interval_s;
  p.model = r.model;
  nlohmann::json j;
  j["scenario"] = io::to_json(r.scenario);
  j["vehicle"] = io::to_json(r.model->setup().vehicle);
  j["soil"] = io::to_json(r.model->setup().soil);
  p.inputs_json = j.dump();
  const double from = r.scenario.drive.ramp_time_s;
  using K = analysis::SummaryStat::Kind;
  p.summary = {{"hull_vertical_acceleration_mps2", K::MaxAbs, from},
               {"hull_vertical_acceleration_mps2", K::Rms, from},
               {"tractive_force_N", K::Mean, from},
               {"slip", K::Mean, from},
               {"max_sinkage_m", K::Max, 0.0},
               {"vehicle_speed_mps", K::Final, 0.0}};
  return p;
}

}  // namespace trackdyn::soft
