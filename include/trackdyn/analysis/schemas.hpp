#pragma once
// Every format a user writes, by name, for `trackdyn schema NAME [--model M]` and trackdyn.schema():
// the files (vehicle, terrain, soil, scenario, study) and the groups of a scenario that have formats of
// their own (drive, contact, ground/road), for each transient model that has them.
#include <string>
#include <string_view>
#include <vector>

#include "trackdyn/core/schema.hpp"

namespace trackdyn::analysis {

struct SchemaEntry {
  std::string_view name, doc;
};
// The names, in the order `trackdyn schema --help` lists them.
const std::vector<SchemaEntry>& schemas();
// The table of `which` for `model` (empty: the first model, planar before ride, that has it).
// ConfigError naming the field "schema" for an unknown name, or "--model" for a model without it.
std::vector<schema::DocRow> describe_schema(const std::string& which, const std::string& model = {});
// "vehicle, terrain, ..." (for messages).
std::string schema_names();

}  // namespace trackdyn::analysis
