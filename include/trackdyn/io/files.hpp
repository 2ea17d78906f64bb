#pragma once
// Loading the shared parameter files (vehicle, terrain) from YAML, with `key=value` overrides and
// validation. ConfigError names the file (or the in-memory document's label) and the dotted field.
#include <optional>
#include <string>
#include <vector>

#include "trackdyn/core/terrain.hpp"
#include "trackdyn/core/vehicle.hpp"
#include "trackdyn/io/document.hpp"

namespace trackdyn {

namespace io {
// The kinds of file a user writes, told apart by their top-level keys: "vehicle" (steady state and
// the planar model), "ride vehicle", "terrain", "soil", "scenario", "study"; "" when none fits (or
// the document cannot be read).
std::string document_kind(const Document& doc);
// When `doc` looks like another kind of file than `expected` and `e` is an error at its top level (a
// missing or unknown field): the error to raise instead, naming what the file is, what to do with it
// and the format expected, e.g. "v20t.yaml: is a vehicle file, not a scenario: `trackdyn steady
// v20t.yaml -n 2`, or name it in a scenario's `vehicle:`". Otherwise nullopt.
std::optional<ConfigError> wrong_kind(const Document& doc, const std::string& expected, const ConfigError& e);
// Runs load(); a ConfigError from it goes through wrong_kind(doc, expected, ...).
template <class F>
auto expecting(const Document& doc, const std::string& expected, F&& load) -> decltype(load()) {
  try {
    return load();
  } catch (const ConfigError& e) {
    if (auto other = wrong_kind(doc, expected, e)) throw *other;
    throw;  // as it is (e.g. an UnreadableFile, which callers tell apart)
  }
}
}  // namespace io

// `doc` is a file path or an io::Document (e.g. text in memory).
Vehicle load_vehicle(const io::Document& doc, const std::vector<std::string>& overrides = {});
Terrain load_terrain(const io::Document& doc, const std::vector<std::string>& overrides = {});

}  // namespace trackdyn
