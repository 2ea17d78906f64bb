// The registries. Adding a contact model, transient model or drive: write its file (the model and a
// schema'd parameter struct) and add ONE line to the matching list below. Recipe: docs/architecture.md.
#include "trackdyn/scenarios/registry.hpp"

#include <fmt/format.h>

#include <array>

#include <nlohmann/json.hpp>

#include "trackdyn/contact/bristle.hpp"
#include "trackdyn/contact/shear_cells.hpp"
#include "trackdyn/contact/soft_soil.hpp"
#include "trackdyn/scenarios/planar_scenario.hpp"
#include "trackdyn/io/files.hpp"
#include "trackdyn/io/param_block_impl.hpp"
#include "trackdyn/io/yaml.hpp"
#include "trackdyn/scenarios/ride_scenario.hpp"
#include "trackdyn/terrain/soil.hpp"

namespace trackdyn::analysis {

namespace {
// A contact model without parameters of its own.
struct NoParams {
  template <class V>
  void visit(V&) {}
};

// `build(geometry, vehicle, params)` for hard-ground models; with `needs_soil`,
// `build(geometry, vehicle, ground, params)` (the scenario must name a soil).
template <class P, bool NeedsSoil = false, class Build>
ContactEntry contact_entry(std::string_view name, std::string_view doc, Build build) {
  return {name, doc, [] { return io::make_block<P>(); },
          [build](const contact::TrackModuleParams& g, const Vehicle& v, const ContactGround& ground,
                  const schema::ParamBlock& p) {
            if constexpr (NeedsSoil)
              return std::shared_ptr<const contact::ContactModel>(build(g, v, ground, io::block_value<P>(p)));
            else
              return std::shared_ptr<const contact::ContactModel>(build(g, v, io::block_value<P>(p)));
          },
          NeedsSoil};
}

template <class Scenario>
std::vector<schema::DocRow> describe_scenario() {
  return schema::describe<Scenario>();
}

// The scenario's rows, then each referenced file's rows under its override prefix.
template <class Scenario, class... Files>
std::function<std::vector<schema::DocRow>()> describe_with(std::array<std::string_view, sizeof...(Files)> prefixes) {
  return [prefixes] {
    auto rows = schema::describe<Scenario>();
    std::size_t k = 0;
    (
        [&] {
          for (auto r : schema::describe<Files>()) {
            r.path = std::string(prefixes[k]) + "." + r.path;
            rows.push_back(std::move(r));
          }
          ++k;
        }(),
        ...);
    return rows;
  };
}
}  // namespace

const std::vector<ContactEntry>& contact_models() {
  static const std::vector<ContactEntry> list = {
      contact_entry<NoParams>("track_module",
                              "track module (Thuvesen 1997): discrete road-wheel loads, anisotropic Coulomb friction "
                              "regularised below the regularisation speed (stateless)",
                              [](const contact::TrackModuleParams& g, const Vehicle&, const NoParams&) {
                                return std::make_shared<contact::TrackModuleContact>(g);
                              }),
      contact_entry<contact::BristleParams>(
          "bristle", "track module with LuGre bristle friction per road wheel: holds a parked vehicle without creep",
          [](const contact::TrackModuleParams& g, const Vehicle&, const contact::BristleParams& p) {
            return std::make_shared<contact::BristleContact>(g, p);
          }),
      contact_entry<contact::ShearCellsParams>(
          "shear_cells", "Janosi-Hanamoto shear states on track-shoe cells, transported along the patch: valid at zero belt speed",
          [](const contact::TrackModuleParams& g, const Vehicle& v, const contact::ShearCellsParams& p) {
            return contact::make_shear_cells_contact(g, v, p);
          }),
      contact_entry<contact::SoftSoilParams, true>(
          "soft_soil",
          "shear cells on a Bekker/Wong soil (the scenario's soil:): sinkage, Janosi shear with cohesion, compaction and "
          "bulldozing resistance, ruts in a terrain memory",
          [](const contact::TrackModuleParams& g, const Vehicle& v, const ContactGround& ground,
             const contact::SoftSoilParams& p) {
            if (!ground.soil)
              throw ConfigError({}, "soil", "the soft_soil contact model needs a soil: name a soil file (soil: FILE) "
                                            "or give its fields inline in the scenario");
            return contact::make_soft_soil_contact(g, v, *ground.soil, ground.terrain.gravity_mps2, p);
          }),
  };
  return list;
}

std::span<const schema::PolyOption> contact_options() {
  static const std::vector<schema::PolyOption> options = schema::poly_options(contact_models());
  return options;
}

const ContactEntry& contact_model(std::string_view name) {
  for (const auto& e : contact_models())
    if (e.name == name) return e;
  throw ConfigError({}, "contact.model", fmt::format("unknown contact model '{}'", name));
}

const std::vector<ModelEntry>& models() {
  static const std::vector<ModelEntry> list = {
      {"planar", "rigid hull in the ground plane on two contact models, with a drive (Thuvesen 1997)",
       dynamics::prepare_planar, describe_scenario<dynamics::Scenario>,
       describe_with<dynamics::Scenario, Vehicle, Terrain, soft::Soil>({"vehicle", "terrain", "soil"})},
      {"ride", "half vehicle (hull heave/pitch, road wheels) on soft random terrain with soil memory (Li & Tang 2015)",
       soft::prepare_ride_scenario, describe_scenario<soft::RideScenario>,
       describe_with<soft::RideScenario, Vehicle, soft::Soil>({"vehicle", "soil"})},
  };
  return list;
}

const ModelEntry& model_entry(std::string_view name) {
  std::string known;
  for (const auto& e : models()) {
    if (e.name == name) return e;
    known += (known.empty() ? "" : ", ") + std::string(e.name);
  }
  throw ConfigError({}, "model", fmt::format("unknown model '{}' (known: {})", name, known));
}

std::string SummaryStat::name() const {
  switch (kind) {
    case Kind::MaxAbs: return output + "_max_abs";
    case Kind::Max: return output + "_max";
    case Kind::Rms: return output + "_rms";
    case Kind::Mean: return output + "_mean";
    case Kind::Final: return output + "_final";
  }
  return output;
}

const ModelEntry& scenario_model(const io::Document& scenario, const std::vector<std::string>& overrides) {
  std::string model = "planar";
  for (const auto& kv : overrides)
    if (kv.rfind("model=", 0) == 0) model = kv.substr(6);
  if (model == "planar") {
    const auto reader = io::YamlReader::open(scenario);
    model = reader.scalar("model", "planar");
    // No model named, and the ride's groups instead of the planar model's terrain: say what is missing
    // (not "terrain: missing required field").
    if (!reader.has_key("model") && !reader.has_key("terrain") && reader.has_key("ground"))
      throw ConfigError(scenario.label, "model",
                        "missing: this scenario has 'ground' but no 'terrain', as a ride scenario has: add 'model: "
                        "ride' (a planar scenario needs 'terrain')");
  }
  try {
    return model_entry(model);
  } catch (const ConfigError& e) {
    throw e.with_file(scenario.label);
  }
}

std::string with_overrides(const std::string& name, const std::vector<std::string>& overrides) {
  std::string list;
  for (const auto& kv : overrides) {
    if (kv.starts_with("name=")) return name;
    list += (list.empty() ? "" : ", ") + kv;
  }
  return list.empty() ? name : name + " [with " + list + "]";
}

namespace {
// The echoed scenario's name shows the overrides it was run with: a fixed name ("kb = 1.3") no longer
// describes a run with --set drive.cletrac.brake_factor=1.5 (unless an override sets the name itself).
void label_echo(PreparedScenario& p, const std::vector<std::string>& overrides) {
  if (overrides.empty() || p.echo.empty()) return;
  auto j = nlohmann::json::parse(p.echo.front().text, nullptr, false);
  if (!j.is_object()) return;
  const std::string name = j.value("name", std::string());
  j["name"] = with_overrides(name.empty() ? p.file : name, overrides);
  p.echo.front().text = j.dump(2) + "\n";
}
}  // namespace

PreparedScenario prepare_scenario(const ModelEntry& model, const io::Document& scenario,
                                  const std::vector<std::string>& overrides, const PrepareOptions& options) {
  try {
    const io::WarningCollector collect;
    PreparedScenario p = model.prepare(scenario, overrides, options);
    p.warnings = collect.warnings();
    label_echo(p, overrides);
    if (!p.impossible.empty() && !p.warnings.empty()) {
      // The likelier cause of an impossible result is then an input typed in the wrong unit.
      std::string list;
      for (const auto& w : p.warnings) list += (list.empty() ? "" : "; ") + w.field + ": " + w.message;
      p.impossible += " (check the implausible input" + std::string(p.warnings.size() > 1 ? "s" : "") + " first: " + list + ")";
    }
    return p;
  } catch (const ConfigError& e) {
    if (e.problem().starts_with(schema::kNoSuchParameter)) {
      // An override's path: the hint from every path an override of this model may address (a
      // scenario's `cog.height_m` -> vehicle.cog.height_m), as a study file's parameter gets.
      for (const auto& kv : overrides) {
        const std::string key = kv.substr(0, kv.find('='));
        if (key != e.field() && !key.ends_with("." + e.field())) continue;
        std::vector<std::string> known;
        for (const auto& r : model.describe_overrides()) known.push_back(r.path);
        throw ConfigError(e.file().empty() ? scenario.label : e.file(), key,
                          schema::no_such_parameter(key, known, "trackdyn schema scenario --model " + std::string(model.name)));
      }
    }
    if (e.file().empty()) {
      const ConfigError named = e.with_file(scenario.label);
      throw io::wrong_kind(scenario, "scenario", named).value_or(named);
    }
    if (auto other = io::wrong_kind(scenario, "scenario", e)) throw *other;
    throw;
  }
}

PreparedScenario prepare_scenario(const io::Document& scenario, const std::vector<std::string>& overrides) {
  return prepare_scenario(scenario_model(scenario, overrides), scenario, overrides);
}

}  // namespace trackdyn::analysis
