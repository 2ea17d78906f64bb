#include "trackdyn/driveline/drive.hpp"

#include "trackdyn/core/error.hpp"
#include "trackdyn/io/param_block_impl.hpp"
#include "trackdyn/io/yaml.hpp"

namespace trackdyn::driveline {

namespace {
// Re-throws a ConfigError of a group's own validation with the group's name in the path.
template <class F>
auto within(std::string_view group, F&& build) {
  try {
    return build();
  } catch (const ConfigError& e) {
    throw ConfigError(e.file(), e.field().empty() ? std::string(group) : std::string(group) + "." + e.field(),
                      e.problem());
  }
}

template <class P, class D>
DriveEntry entry(std::string_view name, std::string_view doc) {
  return {name, doc, [] { return io::make_block<P>(); },
          [](const schema::ParamBlock& p, std::optional<double> r) -> std::unique_ptr<DriveModel> {
            return std::make_unique<D>(io::block_value<P>(p), r);
          }};
}
}  // namespace

// The registry of drives: one line each.
const std::vector<DriveEntry>& drives() {
  static const std::vector<DriveEntry> list = {
      entry<PrescribedSpeedsParams, PrescribedSpeedsDrive>("prescribed_speeds", "belt speeds prescribed as functions of time"),
      entry<PrescribedTorquesParams, PrescribedTorquesDrive>("prescribed_torques",
                                                             "drive-wheel torques prescribed as functions of time"),
      entry<CletracParams, CletracDrive>("cletrac", "Cletrac controlled differential with steering brakes (Gerbert & Olsson)"),
  };
  return list;
}

std::span<const schema::PolyOption> drive_options() {
  static const std::vector<schema::PolyOption> options = schema::poly_options(drives());
  return options;
}

std::unique_ptr<DriveModel> make_drive(const DriveConfig& config, std::optional<double> vehicle_radius_m) {
  schema::validate(config);
  for (const auto& e : drives())
    if (e.name == config.type.token)
      return within(e.name, [&] { return e.build(*config.type.params, vehicle_radius_m); });
  throw ConfigError({}, "type", "unknown drive type '" + config.type.token + "'");
}

DriveConfig load_drive(const std::string& path, const std::vector<std::string>& overrides) {
  return io::load_yaml_file<DriveConfig>(path, overrides);
}

}  // namespace trackdyn::driveline
