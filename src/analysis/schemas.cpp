#include "trackdyn/analysis/schemas.hpp"

#include <optional>

#include "trackdyn/analysis/sweep.hpp"
#include "trackdyn/core/error.hpp"
#include "trackdyn/models/ride/ride_model.hpp"
#include "trackdyn/models/steady/skid_steer.hpp"
#include "trackdyn/scenarios/registry.hpp"

namespace trackdyn::analysis {

namespace {
// Where a per-model format lives in a model's tables: the rows under `prefix` of the scenario (own)
// or of the override paths (the files a scenario names, under their prefixes).
struct Source {
  std::string_view name, prefix;
  bool own;  // true: describe(), false: describe_overrides()
};
constexpr Source kPerModel[] = {
    {"vehicle", "vehicle.", false}, {"terrain", "terrain.", false}, {"soil", "soil.", false},
    {"drive", "drive.", true},      {"contact", "contact.", true},  {"ground", "ground.", true},
    {"road", "ground.", true},
};

std::vector<schema::DocRow> under(std::vector<schema::DocRow> rows, std::string_view prefix) {
  std::vector<schema::DocRow> out;
  for (auto& r : rows)
    if (r.path.starts_with(prefix)) {
      r.path.erase(0, prefix.size());
      out.push_back(std::move(r));
    }
  return out;
}
}  // namespace

const std::vector<SchemaEntry>& schemas() {
  static const std::vector<SchemaEntry> list{
      {"vehicle", "a vehicle file (every model; the ride model's own fields are its `ride` group)"},
      {"half-vehicle", "the ride model's older half-vehicle file (still read; a vehicle file replaces it)"},
      {"terrain", "a hard-ground terrain file (steady state, planar model)"},
      {"soil", "a soil file (Bekker/Wong parameters; ride model)"},
      {"scenario", "a scenario file of --model MODEL (default planar)"},
      {"study", "a study file of `trackdyn sweep`"},
      {"steady-case", "one case of `trackdyn steady` (the command's options)"},
      {"drive", "a scenario's drive group (planar: the steering transmission; ride: sprocket speed)"},
      {"contact", "a planar scenario's contact group: every contact model's parameters"},
      {"ground", "a ride scenario's ground group: soil type and road profile (also: road)"},
      {"road", "the same as ground"},
  };
  return list;
}

std::string schema_names() {
  std::string s;
  for (const auto& e : schemas()) s += (s.empty() ? "" : ", ") + std::string(e.name);
  return s;
}

std::vector<schema::DocRow> describe_schema(const std::string& which, const std::string& model) {
  if (which == "scenario") return model_entry(model.empty() ? "planar" : model).describe();
  if (which == "half-vehicle") {
    if (!model.empty() && model != "ride")
      throw ConfigError({}, "--model", "the half-vehicle format belongs to the ride model: drop --model");
    return schema::describe<soft::RideVehicle>();
  }
  if (which == "study" || which == "steady-case") {
    if (!model.empty() && model != "planar")
      throw ConfigError({}, "--model", "the " + which + " format is the same for every model: drop --model");
    return which == "study" ? schema::describe<Study>() : schema::describe<steady::SteadyCase>();
  }
  for (const auto& s : kPerModel) {
    if (s.name != which) continue;
    std::string names;
    for (const auto& m : models()) names += (names.empty() ? "" : ", ") + std::string(m.name);
    for (const auto& m : models()) {
      if (!model.empty() && m.name != model) continue;
      auto rows = under(s.own ? m.describe() : m.describe_overrides(), s.prefix);
      if (!rows.empty()) return rows;
      if (!model.empty())
        throw ConfigError({}, "--model", "the " + model + " model's scenarios have no " + which +
                                             " (models: " + names + "; trackdyn schema scenario --model " + model + ")");
    }
    if (!model.empty()) model_entry(model);  // an unknown model: its own message
    throw ConfigError({}, "schema", "no model has a " + which + " format");
  }
  throw ConfigError({}, "schema", "no format '" + which + "' (formats: " + schema_names() + ")");
}

}  // namespace trackdyn::analysis
