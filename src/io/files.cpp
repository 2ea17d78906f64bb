#include "trackdyn/io/files.hpp"

#include <array>
#include <string_view>

#include "trackdyn/io/yaml.hpp"

namespace trackdyn {

namespace io {
namespace {
struct Kind {
  std::string_view name;
  std::array<std::string_view, 2> keys;  // all present (an empty one is not asked for)
  std::string_view noun;                 // "a vehicle file"
  std::string_view use;                  // what to do with it; {} is the file name
  std::string_view format;               // where the expected format is described
};
// Checked in this order: the first whose keys are all present.
constexpr std::array<Kind, 6> kKinds{{
    {"study", {"scenario", "parameters"}, "a study file", "`trackdyn sweep {}`",
     "trackdyn schema study; docs/sweep.md"},
    {"scenario", {"vehicle", ""}, "a scenario file", "`trackdyn run {}`", "trackdyn schema scenario; docs/tutorial.md"},
    {"vehicle", {"mass_kg", "track"}, "a vehicle file",
     "`trackdyn steady {} -n 2`, or name it in a scenario's `vehicle:`",
     "trackdyn schema vehicle; docs/parameters.md"},
    {"ride vehicle", {"half_vehicle_mass_kg", ""}, "a half-vehicle file of the ride model",
     "name it in the `vehicle:` of a scenario with `model: ride`", "trackdyn schema half-vehicle; docs/ride.md"},
    {"soil", {"k_phi", ""}, "a soil file", "name it in a ride scenario's `ground.soil` or a planar scenario's `soil`",
     "trackdyn schema soil; docs/ride.md"},
    {"terrain", {"friction_coefficient", ""}, "a terrain file (hard ground)",
     "`trackdyn steady VEHICLE.yaml --terrain {}`, or name it in a scenario's `terrain:`",
     "trackdyn schema terrain; docs/parameters.md"},
}};

const Kind* kind_of(const std::string& name) {
  for (const auto& k : kKinds)
    if (k.name == name) return &k;
  return nullptr;
}

std::string replace_braces(std::string_view text, const std::string& file) {
  std::string out(text);
  if (const auto at = out.find("{}"); at != std::string::npos) out.replace(at, 2, file);
  return out;
}
}  // namespace

std::string document_kind(const Document& doc) {
  try {
    const auto reader = YamlReader::open(doc);
    for (const auto& k : kKinds) {
      bool all = true;
      for (const auto key : k.keys) all = all && (key.empty() || reader.has_key(std::string(key)));
      if (all) return std::string(k.name);
    }
  } catch (const ConfigError&) {
  }
  return {};
}

std::optional<ConfigError> wrong_kind(const Document& doc, const std::string& expected, const ConfigError& e) {
  const bool top_level = e.file() == doc.label && e.field().find('.') == std::string::npos &&
                         e.field().find('[') == std::string::npos;
  if (!top_level) return std::nullopt;
  const std::string kind = document_kind(doc);
  const Kind* is = kind_of(kind);
  const Kind* want = kind_of(expected);
  if (!is || !want || kind == expected) return std::nullopt;
  const std::string name = doc.is_file() ? doc.path : doc.label;
  return ConfigError(doc.label, {},
                     "is " + std::string(is->noun) + ", not " + std::string(want->noun) + ": " +
                         replace_braces(is->use, name) + " (expected here: " + std::string(want->noun) + ", " +
                         std::string(want->format) + ")");
}
}  // namespace io

Vehicle load_vehicle(const io::Document& doc, const std::vector<std::string>& overrides) {
  return io::expecting(doc, "vehicle", [&] { return io::load_yaml_file<Vehicle>(doc, overrides); });
}

Terrain load_terrain(const io::Document& doc, const std::vector<std::string>& overrides) {
  return io::expecting(doc, "terrain", [&] { return io::load_yaml_file<Terrain>(doc, overrides); });
}

}  // namespace trackdyn
