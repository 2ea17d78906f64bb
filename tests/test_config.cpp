// Vehicle/terrain files: every kind of bad input is a ConfigError naming file and field.
#include <gtest/gtest.h>

#include <fstream>

#include "trackdyn/analysis/sweep.hpp"
#include "trackdyn/core/terrain.hpp"
#include "trackdyn/driveline/schedule.hpp"
#include "trackdyn/core/vehicle.hpp"
#include "trackdyn/io/cache.hpp"
#include "trackdyn/io/json.hpp"
#include "trackdyn/io/yaml.hpp"
#include "trackdyn/scenarios/planar_scenario.hpp"
#include "trackdyn/models/steady/skid_steer.hpp"
#include "trackdyn/io/files.hpp"

using namespace trackdyn;

namespace {
const char* kGood = R"(
name: test
mass_kg: 5000
track:
  contact_length_m: 1.6
  gauge_m: 1.6
  sprocket_radius_m: 0.275
)";

Vehicle from_text(const std::string& text) {
  Vehicle v;
  io::YamlReader::from_string(text, "test.yaml").read(v);
  return v;
}

// Expects a ConfigError whose field and message contain the given parts.
void expect_error(const std::string& text, const std::string& field, const std::string& words) {
  try {
    from_text(text);
    ADD_FAILURE() << "no error for field " << field;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "test.yaml");
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return s.replace(p, from.size(), to);
}
}  // namespace

TEST(Config, GoodFileLoadsWithDefaults) {
  const Vehicle v = from_text(kGood);
  EXPECT_EQ(v.mass_kg, 5000);
  EXPECT_EQ(v.track.road_wheels.count, 5);
  EXPECT_EQ(v.cog.x_m, 0.0);
  EXPECT_EQ(v.driveline.steering, SteeringPower::Regenerative);
  const auto x = v.track.wheel_positions();
  ASSERT_EQ(x.size(), 5u);
  EXPECT_DOUBLE_EQ(x.front(), -0.8);
  EXPECT_DOUBLE_EQ(x.back(), 0.8);
}

TEST(Config, MissingRequiredField) {
  expect_error(replace(kGood, "mass_kg: 5000\n", ""), "mass_kg", "missing required field");
  expect_error(replace(kGood, "  gauge_m: 1.6\n", ""), "track.gauge_m", "missing required field");
}

TEST(Config, UnknownFieldWithSuggestion) {
  expect_error(replace(kGood, "mass_kg: 5000", "mass_kg: 5000\nmas_kg: 1"), "mas_kg", "did you mean 'mass_kg'");
  expect_error(replace(kGood, "gauge_m: 1.6", "gauge_m: 1.6\n  colour: red"), "track.colour", "unknown field");
}

TEST(Config, MistypedValues) {
  expect_error(replace(kGood, "5000", "heavy"), "mass_kg", "expected a number, got 'heavy'");
  expect_error(replace(kGood, "5000", "[1, 2]"), "mass_kg", "expected a number");
  expect_error(replace(kGood, "gauge_m: 1.6", "gauge_m: .nan"), "track.gauge_m", "expected a number");
  expect_error(std::string(kGood) + "driveline:\n  steering: hydraulic\n", "driveline.steering",
               "expected one of regenerative, non_regenerative");
  expect_error(std::string(kGood) + "cog: 3\n", "cog", "expected a mapping");
  expect_error(replace(kGood, "track:\n", "track:\n  road_wheels:\n    count: 2.5\n"), "track.road_wheels.count",
               "expected an integer");
}

TEST(Config, OutOfRangeValues) {
  expect_error(replace(kGood, "contact_length_m: 1.6", "contact_length_m: -1.6"), "track.contact_length_m",
               "expected a finite number > 0 m, got -1.6");
  expect_error(replace(kGood, "5000", "0"), "mass_kg", "(0, 1e+08] kg");
  expect_error(replace(kGood, "5000", "1e308"), "mass_kg", "(0, 1e+08] kg, got 1e+308");  // products would overflow
  expect_error(replace(kGood, "5000", "-0.9999999"), "mass_kg", "got -0.9999999");  // as given, not "-1"
  expect_error(std::string(kGood) + "cog:\n  x_m: 0.9\n", "cog.x_m", "within the contact length");
  expect_error(replace(kGood, "track:\n", "track:\n  road_wheels:\n    count: 3\n    positions_m: [-0.8, 0.9, 0.1]\n"),
               "track.road_wheels.positions_m[1]", "within");
  expect_error(replace(kGood, "track:\n", "track:\n  road_wheels:\n    count: 3\n    positions_m: [-0.8, 0.1]\n"),
               "track.road_wheels.positions_m", "expected 3 positions");
  expect_error(replace(kGood, "track:\n", "track:\n  front_track_angle_deg: 90\n"), "track.front_track_angle_deg",
               "[0, 90)");
}

TEST(Config, NotYamlOrNotAMapping) {
  try {
    io::YamlReader::from_string("a: [1, 2", "broken.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.yaml: not valid YAML (line"), std::string::npos) << e.what();
  }
  EXPECT_THROW(io::YamlReader::from_string("- 1\n- 2\n", "list.yaml"), ConfigError);
  EXPECT_THROW(io::YamlReader::from_string("", "empty.yaml"), ConfigError);
  try {
    load_vehicle("/nonexistent/v.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/v.yaml");
  }
}

TEST(Config, TerrainFrictionMustBePositive) {
  Terrain t;
  for (const char* bad : {"friction_coefficient: 0\n", "friction_coefficient: -0.3\n"}) {
    try {
      io::YamlReader::from_string(bad, "t.yaml").read(t);
      FAIL() << bad;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.field(), "friction_coefficient");
    }
  }
}

TEST(Config, SetOverridesAreValidatedLikeTheFile) {
  Vehicle v = from_text(kGood);
  schema::set_field(v, "track.gauge_m", "1.7");
  EXPECT_EQ(v.track.gauge_m, 1.7);
  schema::set_field(v, "driveline.steering", "non_regenerative");
  EXPECT_EQ(v.driveline.steering, SteeringPower::NonRegenerative);
  schema::set_field(v, "track.road_wheels.positions_m", "[-0.8,-0.4,0,0.4,0.8]");
  EXPECT_EQ(v.track.road_wheels.positions_m.size(), 5u);
  EXPECT_THROW(schema::set_field(v, "track.gauge_m", "-1"), ConfigError);
  EXPECT_THROW(schema::set_field(v, "track.gauge", "1"), ConfigError);
  EXPECT_THROW(schema::set_field(v, "mass_kg", "abc"), ConfigError);
}

TEST(Config, DocsTableComesFromTheSchema) {
  const auto rows = schema::describe<Vehicle>();
  bool found = false;
  for (const auto& r : rows)
    if (r.path == "track.contact_length_m") {
      found = true;
      EXPECT_EQ(r.unit, "m");
      EXPECT_EQ(r.default_value, "required");
      EXPECT_EQ(r.range, "> 0");
    }
  EXPECT_TRUE(found);
  // docs/parameters.md must be the current generated table (regenerate with scripts/gen_docs.sh).
  std::ifstream f(TRACKDYN_EXAMPLES_DIR "/../docs/parameters.md");
  std::stringstream ss;
  ss << f.rdbuf();
  EXPECT_NE(ss.str().find(schema::markdown_table(rows)), std::string::npos)
      << "docs/parameters.md is out of date: run scripts/gen_docs.sh";
  EXPECT_NE(ss.str().find(schema::markdown_table(schema::describe<Terrain>())), std::string::npos);
  EXPECT_NE(ss.str().find(schema::markdown_table(schema::describe<steady::SteadyCase>())), std::string::npos);
  EXPECT_NE(ss.str().find(schema::markdown_table(schema::describe<dynamics::Scenario>())), std::string::npos);
}

TEST(Config, BundledExamplesLoadAndEchoToJson) {
  const Vehicle v = load_vehicle(TRACKDYN_EXAMPLES_DIR "/vehicles/cvrt.yaml");
  const auto j = io::to_json(v);
  EXPECT_EQ(j["track"]["contact_length_m"], 2.62);
  EXPECT_EQ(j["driveline"]["steering"], "regenerative");
  for (const char* t : {"/terrain/dry_asphalt.yaml", "/terrain/wet_grass.yaml"})
    EXPECT_NO_THROW(load_terrain(std::string(TRACKDYN_EXAMPLES_DIR) + t));
}

TEST(Config, UnknownKeysAreReportedBeforeCrossFieldChecks) {
  // A typo must be named as such, not as the field it failed to set.
  driveline::Schedule s;
  try {
    io::YamlReader::from_string("type: constant\nvalu: 1\n", "s.yaml").read(s);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "valu");
    EXPECT_NE(std::string(e.what()).find("did you mean 'value'"), std::string::npos) << e.what();
  }
  Vehicle v;
  try {
    io::YamlReader::from_string(std::string(kGood) + "cog:\n  x_m: 0.9\n  heigth_m: 1\n", "v.yaml").read(v);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "cog.heigth_m");
  }
}

TEST(Config, MarkdownTableEscapesPipes) {
  const std::vector<schema::DocRow> rows{{"a", "number", "-", "1", "any", "x | y"}};
  EXPECT_NE(schema::markdown_table(rows).find("x \\| y"), std::string::npos);
}

TEST(YamlReadCache, OverridesApplyToACopyOfTheCachedRead) {
  // While a cache scope is alive a file's root is read into its struct once; every load applies its
  // own overrides to a copy, so one case's overrides never reach the next.
  const std::string file = TRACKDYN_EXAMPLES_DIR "/vehicles/gerbert_olsson_1982.yaml";
  const Vehicle plain = load_vehicle(file);
  const io::CacheScope cache;
  const Vehicle a = load_vehicle(file, {"cog.height_m=0.9"});
  const Vehicle b = load_vehicle(file);
  const Vehicle c = load_vehicle(file, {"mass_kg=12345"});
  EXPECT_EQ(a.cog.height_m, 0.9);
  EXPECT_EQ(b.cog.height_m, plain.cog.height_m);
  EXPECT_EQ(b.mass_kg, plain.mass_kg);
  EXPECT_EQ(c.mass_kg, 12345.0);
  EXPECT_EQ(c.cog.height_m, plain.cog.height_m);
  // A bad override is still an error naming the field, also on a cached read.
  try {
    (void)load_vehicle(file, {"mass_kg=-1"});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mass_kg"), std::string::npos) << e.what();
  }
}

// The binary cache key of schema'd structs: a function of the values only, every field in it, the
// skipped paths out of it; scenarios with a poly (drive) block go through its parameters too.
TEST(KeyWriter, EqualValuesEqualKeysAndEveryFieldCounts) {
  const auto key = [](const auto& value, std::vector<std::string> skip = {}) {
    schema::KeyWriter w(std::move(skip));
    schema::append_key(value, w);
    return w.key;
  };
  const Vehicle v = load_vehicle(TRACKDYN_EXAMPLES_DIR "/vehicles/gerbert_olsson_1982.yaml");
  EXPECT_EQ(key(v), key(Vehicle(v)));
  EXPECT_EQ(key(v), key(load_vehicle(TRACKDYN_EXAMPLES_DIR "/vehicles/gerbert_olsson_1982.yaml")));
  // Each of several fields, changed alone, changes the key; a skipped one does not.
  for (const std::string set : {"mass_kg=12000", "cog.height_m=0.81", "track.road_wheels.count=7", "name=other"}) {
    const Vehicle changed = load_vehicle(TRACKDYN_EXAMPLES_DIR "/vehicles/gerbert_olsson_1982.yaml", {set});
    EXPECT_NE(key(v), key(changed)) << set;
  }
  const Vehicle renamed = load_vehicle(TRACKDYN_EXAMPLES_DIR "/vehicles/gerbert_olsson_1982.yaml", {"name=other"});
  EXPECT_EQ(key(v, {"name"}), key(renamed, {"name"}));
  const Vehicle heavier = load_vehicle(TRACKDYN_EXAMPLES_DIR "/vehicles/gerbert_olsson_1982.yaml", {"cog.height_m=0.81"});
  EXPECT_EQ(key(v, {"cog"}), key(heavier, {"cog"}));  // a skipped group: nothing under it counts
  EXPECT_NE(key(v, {"cog.x_m"}), key(heavier, {"cog.x_m"}));
  // The drive's own parameters (a block chosen at run time) are in the key.
  const auto a = dynamics::prepare_run(TRACKDYN_EXAMPLES_DIR "/scenarios/brake_turn_kb1.3.yaml");
  const auto b = dynamics::prepare_run(TRACKDYN_EXAMPLES_DIR "/scenarios/brake_turn_kb1.3.yaml", {"drive.cletrac.planetary_ratio=0.25"});
  EXPECT_NE(key(a.scenario), key(b.scenario));
  EXPECT_EQ(key(a.scenario), key(dynamics::prepare_run(TRACKDYN_EXAMPLES_DIR "/scenarios/brake_turn_kb1.3.yaml").scenario));
}

// --set paths through lists and nested groups (the Setter compares paths without forming them).
TEST(Config, SetReachesListItemsAndNestedGroupsOnly) {
  analysis::Study s;
  s.scenario_file = "scenario.yaml";
  s.parameters.resize(2);
  s.parameters[0].path = "drive.cletrac.brake_factor";
  s.parameters[0].from = 1.2;
  s.parameters[0].to = 1.6;
  s.parameters[0].count = 3;
  s.parameters[1].path = "initial.speed_mps";
  s.parameters[1].values = {"3", "4"};
  schema::validate(s);
  schema::set_field(s, "parameters[0].count", "5");
  EXPECT_EQ(s.parameters[0].count, 5);
  EXPECT_EQ(s.parameters[1].count, 0);
  schema::set_field(s, "parameters[0].from", "1.3");
  EXPECT_EQ(s.parameters[0].from.value_or(0.0), 1.3);
  EXPECT_FALSE(s.parameters[1].from.has_value());
  for (const char* bad : {"parameters[2].count", "parameters.count", "parameters[1]count", "count", "parameters[1].coun"})
    EXPECT_THROW(schema::set_field(s, bad, "3"), ConfigError) << bad;
  Vehicle v = load_vehicle(TRACKDYN_EXAMPLES_DIR "/vehicles/gerbert_olsson_1982.yaml");
  schema::set_field(v, "cog.height_m", "0.7");
  EXPECT_EQ(v.cog.height_m, 0.7);
  EXPECT_THROW(schema::set_field(v, "cog.height", "0.7"), ConfigError);
  EXPECT_THROW(schema::set_field(v, "co.height_m", "0.7"), ConfigError);
  try {
    schema::set_field(v, "cog.heigth_m", "0.7");
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {  // the message lists the known paths
    EXPECT_NE(std::string(e.what()).find("cog.height_m"), std::string::npos) << e.what();
  }
}
