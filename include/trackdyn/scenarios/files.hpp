#pragma once
// Reading the files a scenario names: soils, ride vehicles, road profiles. Models and terrain read no
// file themselves; scenario preparation reads these and hands the models plain, validated values.
#include <string>
#include <vector>

#include "trackdyn/models/ride/ride_model.hpp"
#include "trackdyn/terrain/road_profile.hpp"
#include "trackdyn/terrain/soil.hpp"

namespace trackdyn::soft {

// A soil file (examples/soils/), with `key=value` overrides; ConfigError names the file and field.
Soil load_soil(const std::string& path, const std::vector<std::string>& overrides = {});

// A half-vehicle file of the ride model, with overrides.
RideVehicle load_ride_vehicle(const std::string& path, const std::vector<std::string>& overrides = {});

// Reads `distance_m,height_m` rows (optional header line, '#' comments). ConfigError(file, "line N", ...).
RoadProfile read_road_csv(const std::string& path);

}  // namespace trackdyn::soft
