#include "trackdyn/scenarios/files.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "trackdyn/core/error.hpp"
#include "trackdyn/io/files.hpp"
#include "trackdyn/io/yaml.hpp"

namespace trackdyn::soft {

Soil load_soil(const std::string& path, const std::vector<std::string>& overrides) {
  return io::expecting(path, "soil", [&] { return io::load_yaml_file<Soil>(path, overrides); });
}

RideVehicle load_ride_vehicle(const std::string& path, const std::vector<std::string>& overrides) {
  return io::expecting(path, "ride vehicle", [&] { return io::load_yaml_file<RideVehicle>(path, overrides); });
}

RoadProfile read_road_csv(const std::string& path) {
  // A regular file of bounded size (not a folder, not /dev/zero read without end).
  constexpr std::uintmax_t kMaxBytes = 256u << 20;
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw io::UnreadableFile(path, {}, "no such file");
  if (fs::is_directory(st)) throw io::UnreadableFile(path, {}, "is a directory, expected a CSV file");
  if (!fs::is_regular_file(st)) throw io::UnreadableFile(path, {}, "is not a regular file, expected a CSV file");
  const auto size = fs::file_size(path, ec);
  if (ec) throw io::UnreadableFile(path, {}, "cannot read its size (" + ec.message() + ")");
  if (size > kMaxBytes)
    throw io::UnreadableFile(path, {},
                             fmt::format("{} bytes is above the size limit of {} bytes for a road profile", size, kMaxBytes));
  std::ifstream in(path);
  if (!in) throw io::UnreadableFile(path, {}, "cannot open the road profile file (permission denied?)");
  std::vector<double> x, z;
  std::string line;
  int lineno = 0;
  bool header_allowed = true;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto comma = line.find(',');
    const std::string where = fmt::format("line {}", lineno);
    auto parse = [&](const std::string& s, double& out) {
      std::istringstream is(s);
      is >> out;
      std::string rest;
      return !is.fail() && !(is >> rest) && std::isfinite(out);
    };
    double xv = 0, zv = 0;
    if (comma == std::string::npos || !parse(line.substr(0, comma), xv) || !parse(line.substr(comma + 1), zv)) {
      if (header_allowed) {
        header_allowed = false;
        if (line.find("distance") != std::string::npos) continue;
      }
      throw ConfigError(path, where, "expected 'distance_m,height_m' with two finite numbers, got '" + line + "'");
    }
    header_allowed = false;
    if (!x.empty() && !(xv > x.back()))
      throw ConfigError(path, where,
                        fmt::format("distance_m must be strictly increasing, got {:g} after {:g}", xv, x.back()));
    x.push_back(xv);
    z.push_back(zv);
  }
  if (x.size() < 2) throw ConfigError(path, {}, fmt::format("expected at least 2 data rows, got {}", x.size()));
  return RoadProfile::from_points(std::move(x), std::move(z), path);
}

}  // namespace trackdyn::soft
