#include "trackdyn/driveline/drive.hpp"

#include "trackdyn/core/error.hpp"
#include "trackdyn/io/yaml.hpp"

namespace trackdyn::driveline {

namespace {
const char* group_of(DriveType t) {
  switch (t) {
    case DriveType::PrescribedSpeeds: return "prescribed_speeds";
    case DriveType::PrescribedTorques: return "prescribed_torques";
    case DriveType::Cletrac: return "cletrac";
  }
  return "?";
}

// Re-throws a ConfigError of a group's own validation with the group's name in the path.
template <class F>
auto within(const char* group, F&& build) {
  try {
    return build();
  } catch (const ConfigError& e) {
    throw ConfigError(e.file(), e.field().empty() ? std::string(group) : std::string(group) + "." + e.field(),
                      e.problem());
  }
}
}  // namespace

void DriveConfig::check(const schema::Context& ctx) const {
  const bool given[] = {prescribed_speeds.has_value(), prescribed_torques.has_value(), cletrac.has_value()};
  const DriveType types[] = {DriveType::PrescribedSpeeds, DriveType::PrescribedTorques, DriveType::Cletrac};
  for (std::size_t i = 0; i < 3; ++i) {
    if (types[i] == type && !given[i])
      ctx.fail(group_of(types[i]), std::string("missing: type '") + group_of(type) + "' needs this group");
    if (types[i] != type && given[i])
      ctx.fail(group_of(types[i]), std::string("not used with type '") + group_of(type) + "' (remove it or change type)");
  }
}

std::unique_ptr<DriveModel> make_drive(const DriveConfig& config, std::optional<double> vehicle_radius_m) {
  schema::validate(config);
  switch (config.type) {
    case DriveType::PrescribedSpeeds:
      return within("prescribed_speeds", [&]() -> std::unique_ptr<DriveModel> {
        return std::make_unique<PrescribedSpeedsDrive>(*config.prescribed_speeds, vehicle_radius_m);
      });
    case DriveType::PrescribedTorques:
      return within("prescribed_torques", [&]() -> std::unique_ptr<DriveModel> {
        return std::make_unique<PrescribedTorquesDrive>(*config.prescribed_torques, vehicle_radius_m);
      });
    case DriveType::Cletrac:
      return within("cletrac", [&]() -> std::unique_ptr<DriveModel> {
        return std::make_unique<CletracDrive>(*config.cletrac, vehicle_radius_m);
      });
  }
  throw ConfigError({}, "type", "unknown drive type");
}

DriveConfig load_drive(const std::string& path, const std::vector<std::string>& overrides) {
  return io::load_yaml_file<DriveConfig>(path, overrides);
}

}  // namespace trackdyn::driveline
