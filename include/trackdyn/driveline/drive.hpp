#pragma once
// The driveline layer: one configuration struct for every drive, and the factory that turns it into
// an immutable DriveModel (interface: drive_model.hpp; equations: docs/driveline.md).
//
//   type: cletrac
//   cletrac: { carrier_inertia_kgm2: 70, ..., engine_torque_Nm: {type: constant, value: 300}, ... }
//
// The group named by `type` holds that drive's parameters; another drive's group is an error.
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "trackdyn/core/schema.hpp"
#include "trackdyn/driveline/cletrac.hpp"
#include "trackdyn/driveline/drive_model.hpp"
#include "trackdyn/driveline/prescribed.hpp"
#include "trackdyn/driveline/schedule.hpp"
#include "trackdyn/io/param_block.hpp"

namespace trackdyn::driveline {

// A registered drive: its token, what it is, its parameter struct and how to build it. Adding a drive
// is one file (the DriveModel with its schema'd parameters) plus one line in drives() (drive.cpp).
struct DriveEntry {
  std::string_view name, doc;
  std::function<std::unique_ptr<schema::ParamBlock>()> make_params;
  std::function<std::unique_ptr<DriveModel>(const schema::ParamBlock& params, std::optional<double> vehicle_radius_m)>
      build;
};
const std::vector<DriveEntry>& drives();
std::span<const schema::PolyOption> drive_options();

struct DriveConfig {
  schema::Poly type{"prescribed_speeds"};

  template <class V>
  void visit(V& v) {
    v.poly("type", type, drive_options(),
           {.doc = "drive model; the group of the same name holds its parameters", .required = true});
  }
  // The chosen drive's parameters if they are of type P, else nullptr.
  template <class P>
  const P* as() const {
    const auto* b = dynamic_cast<const io::Block<P>*>(type.params.get());
    return b ? &b->value : nullptr;
  }
  template <class P>
  P* as() {
    auto* b = dynamic_cast<io::Block<P>*>(type.params.get());
    return b ? &b->value : nullptr;
  }
};

// Validates `config` (ConfigError with dotted paths) and builds the drive. `vehicle_radius_m` (the
// vehicle's sprocket radius) is used by groups that do not give drive_wheel_radius_m.
std::unique_ptr<DriveModel> make_drive(const DriveConfig& config, std::optional<double> vehicle_radius_m = {});

// Reads a DriveConfig from a YAML file (root = the config), applies `key=value` overrides. ConfigError.
DriveConfig load_drive(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace trackdyn::driveline
