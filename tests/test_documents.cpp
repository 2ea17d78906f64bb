// Inputs from memory (io::Document) and inline vehicle/terrain mappings: the same results as the
// files, messages naming the document's label and the dotted field.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "trackdyn/scenarios/registry.hpp"
#include "trackdyn/scenarios/planar_scenario.hpp"
#include "trackdyn/io/files.hpp"
#include "trackdyn/io/json.hpp"
#include "trackdyn/io/yaml.hpp"

using namespace trackdyn;

namespace {
const std::string kExamples = TRACKDYN_EXAMPLES_DIR;

std::string read(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The brake turn with its vehicle and terrain lines replaced by `vehicle_yaml` / `terrain_yaml`.
std::string brake_turn_with(const std::string& vehicle_yaml, const std::string& terrain_yaml) {
  std::string text = read(kExamples + "/scenarios/brake_turn_kb1.3.yaml");
  auto replace_line = [&](const std::string& key, const std::string& with) {
    const auto a = text.find("\n" + key + ":");
    const auto b = text.find('\n', a + 1);
    text.replace(a + 1, b - a - 1, with);
  };
  replace_line("vehicle", vehicle_yaml);
  replace_line("terrain", terrain_yaml);
  return text;
}

// A YAML file's mapping indented under `key:`.
std::string inline_block(const std::string& key, const std::string& file) {
  std::istringstream in(read(file));
  std::string out = key + ":", line;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') out += "\n  " + line;
  return out;
}

double lock_time(const analysis::PreparedScenario& p) {
  double t = -1;
  const auto res = sim::simulate(*p.model, p.options());
  if (!res.events.empty()) t = res.events.front().t;
  return t;
}
}  // namespace

TEST(Documents, InlineVehicleAndTerrainInMemoryMatchTheFiles) {
  const std::string text = brake_turn_with(inline_block("vehicle", kExamples + "/vehicles/gerbert_olsson_1982.yaml"),
                                           inline_block("terrain", kExamples + "/terrain/gerbert_olsson_1982.yaml"));
  const auto doc = io::Document::in_memory(text, "<dict>", kExamples + "/scenarios");
  const auto mem = analysis::prepare_scenario(doc);
  const auto file = analysis::prepare_scenario(kExamples + "/scenarios/brake_turn_kb1.3.yaml");
  EXPECT_EQ(mem.file, "<dict>");
  const auto a = nlohmann::json::parse(mem.inputs_json), b = nlohmann::json::parse(file.inputs_json);
  for (const char* part : {"vehicle", "terrain", "stationary_calibration"}) EXPECT_EQ(a[part], b[part]) << part;
  EXPECT_EQ(a["scenario"]["vehicle"], "");  // given inline
  EXPECT_EQ(b["scenario"]["vehicle"], "../vehicles/gerbert_olsson_1982.yaml");
  EXPECT_EQ(lock_time(mem), lock_time(file));
  EXPECT_NEAR(lock_time(file), 1.067, 0.001);  // docs/transient.md
}

TEST(Documents, RelativeFileNamesResolveAgainstTheBaseFolder) {
  const std::string text = brake_turn_with("vehicle: vehicles/gerbert_olsson_1982.yaml",
                                           "terrain: terrain/gerbert_olsson_1982.yaml");
  const auto p = dynamics::prepare_run(io::Document::in_memory(text, "<dict>", kExamples));
  EXPECT_EQ(p.vehicle.name, "Gerbert & Olsson test vehicle");
  try {
    (void)dynamics::prepare_run(io::Document::in_memory(text, "<dict>", kExamples + "/scenarios"));
    FAIL() << "no error for a missing file";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "<dict>");
    EXPECT_EQ(e.field(), "vehicle");
  }
}

TEST(Documents, ErrorsInsideAnInlineVehicleNameTheDocumentAndTheDottedField) {
  std::string veh = inline_block("vehicle", kExamples + "/vehicles/gerbert_olsson_1982.yaml");
  const auto at = veh.find("mass_kg:");
  veh.replace(at, veh.find('\n', at) - at, "mass_kg: -3");
  const std::string text = brake_turn_with(veh, "terrain: ../terrain/gerbert_olsson_1982.yaml");
  try {
    (void)analysis::prepare_scenario(io::Document::in_memory(text, "<dict>", kExamples + "/scenarios"));
    FAIL() << "no error for a negative mass";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "<dict>");
    EXPECT_EQ(e.field(), "vehicle.mass_kg");
  }
  // an unknown key inside the inline mapping, with its full path
  std::string typo = inline_block("vehicle", kExamples + "/vehicles/gerbert_olsson_1982.yaml") + "\n  mas_kg: 1";
  try {
    (void)analysis::prepare_scenario(io::Document::in_memory(
        brake_turn_with(typo, "terrain: ../terrain/gerbert_olsson_1982.yaml"), "<dict>", kExamples + "/scenarios"));
    FAIL() << "no error for an unknown key";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "vehicle.mas_kg");
  }
}

TEST(Documents, VehicleMustBeAFileNameOrAMapping) {
  const std::string text = brake_turn_with("vehicle: [1, 2]", "terrain: ../terrain/gerbert_olsson_1982.yaml");
  EXPECT_THROW((void)analysis::prepare_scenario(io::Document::in_memory(text, "<dict>", kExamples)), ConfigError);
  const std::string empty = brake_turn_with("vehicle: ''", "terrain: ../terrain/gerbert_olsson_1982.yaml");
  EXPECT_THROW((void)analysis::prepare_scenario(io::Document::in_memory(empty, "<dict>", kExamples)), ConfigError);
}

TEST(Documents, JsonTextReadsLikeYaml) {
  const auto v = load_vehicle(kExamples + "/vehicles/cvrt.yaml");
  const auto j = io::to_json(v).dump();  // what the Python bindings pass for a dict
  const auto w = load_vehicle(io::Document::in_memory(j, "<dict>", ""));
  EXPECT_EQ(io::to_json(w), io::to_json(v));
  try {
    (void)load_vehicle(io::Document::in_memory(j, "<dict>", ""), {"track.gauge_m=-1"});
    FAIL() << "no error for a negative gauge";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "<dict> (--set)");
  }
}
