#pragma once
// `trackdyn fmu SCENARIO.yaml --out NAME.fmu`: an FMI 2.0 co-simulation FMU of a scenario
// (docs/cosimulation.md). The FMU's binary is the trackdyn_fmu library (capi/fmu.cpp).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>

#include "trackdyn/scenarios/registry.hpp"

namespace trackdyn::cli {

// Writes the FMU's files into the (new or empty) folder `dir`: modelDescription.xml (generated from the
// model's declared inputs and outputs: names, units, causality, variability, start values),
// binaries/linux64/<model_identifier>.so (a copy of `binary`) and resources/ (the resolved scenario with
// the files it names, and the GUID). Returns the GUID. ConfigError for a model identifier that is not a
// C identifier.
std::string stage_fmu(const analysis::PreparedScenario& prep, const std::string& model_identifier,
                      const std::filesystem::path& binary, const std::filesystem::path& dir);
// The trackdyn_fmu library to package: $TRACKDYN_FMU_BINARY, else this build's, else the installed one.
std::filesystem::path fmu_binary();
// Registers `trackdyn fmu`.
void add_fmu_command(CLI::App& app, int& exit_code);

}  // namespace trackdyn::cli
