#pragma once
// The driveline layer: one configuration struct for every drive, and the factory that turns it into
// an immutable DriveModel (interface: drive_model.hpp; equations: docs/driveline.md).
//
//   type: cletrac
//   cletrac: { carrier_inertia_kgm2: 70, ..., engine_torque_Nm: {type: constant, value: 300}, ... }
//
// Exactly the group named by `type` must be given.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "trackdyn/core/schema.hpp"
#include "trackdyn/driveline/cletrac.hpp"
#include "trackdyn/driveline/drive_model.hpp"
#include "trackdyn/driveline/prescribed.hpp"
#include "trackdyn/driveline/schedule.hpp"

namespace trackdyn::driveline {

enum class DriveType { PrescribedSpeeds, PrescribedTorques, Cletrac };

struct DriveConfig {
  DriveType type = DriveType::PrescribedSpeeds;
  std::optional<PrescribedSpeedsParams> prescribed_speeds;
  std::optional<PrescribedTorquesParams> prescribed_torques;
  std::optional<CletracParams> cletrac;

  template <class V>
  void visit(V& v) {
    v.choice("type", type,
             {{"prescribed_speeds", DriveType::PrescribedSpeeds},
              {"prescribed_torques", DriveType::PrescribedTorques},
              {"cletrac", DriveType::Cletrac}},
             {.doc = "drive model; the group of the same name holds its parameters", .required = true});
    v.optional_group("prescribed_speeds", prescribed_speeds, "belt speeds prescribed as functions of time");
    v.optional_group("prescribed_torques", prescribed_torques, "drive-wheel torques prescribed as functions of time");
    v.optional_group("cletrac", cletrac, "Cletrac controlled differential with steering brakes (Gerbert & Olsson)");
  }
  // The group named by `type` is present, no other group is.
  void check(const schema::Context& ctx) const;
};

// Validates `config` (ConfigError with dotted paths) and builds the drive. `vehicle_radius_m` (the
// vehicle's sprocket radius) is used by groups that do not give drive_wheel_radius_m.
std::unique_ptr<DriveModel> make_drive(const DriveConfig& config, std::optional<double> vehicle_radius_m = {});

// Reads a DriveConfig from a YAML file (root = the config), applies `key=value` overrides. ConfigError.
DriveConfig load_drive(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace trackdyn::driveline
