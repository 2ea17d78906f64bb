#include "trackdyn/io/files.hpp"

#include "trackdyn/io/yaml.hpp"

namespace trackdyn {

Vehicle load_vehicle(const std::string& path, const std::vector<std::string>& overrides) {
  return io::load_yaml_file<Vehicle>(path, overrides);
}

Terrain load_terrain(const std::string& path, const std::vector<std::string>& overrides) {
  return io::load_yaml_file<Terrain>(path, overrides);
}

}  // namespace trackdyn
