#pragma once
// Loading the shared parameter files (vehicle, terrain) from YAML, with `key=value` overrides and
// validation. ConfigError names the file and the dotted field.
#include <string>
#include <vector>

#include "trackdyn/core/terrain.hpp"
#include "trackdyn/core/vehicle.hpp"

namespace trackdyn {

Vehicle load_vehicle(const std::string& path, const std::vector<std::string>& overrides = {});
Terrain load_terrain(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace trackdyn
