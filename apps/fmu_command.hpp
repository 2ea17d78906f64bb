#pragma once
// `trackdyn fmu SCENARIO.yaml --out NAME.fmu [--fmi-version 3]`: an FMI 2.0 (or 3.0) co-simulation FMU of a scenario
// (docs/cosimulation.md). The FMU's binary is the trackdyn_fmu library (capi/fmu.cpp).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>

#include "trackdyn/scenarios/registry.hpp"

namespace trackdyn::cli {

// Writes the FMU's files into the (new or empty) folder `dir`: modelDescription.xml for FMI `fmi_version`
// 2 or 3 (generated from the model's declared inputs, outputs and parameters: names, units, causality,
// variability, start values), the binary (a copy of `binary`: binaries/linux64/<model_identifier>.so for
// FMI 2.0, binaries/x86_64-linux/<model_identifier>.so for FMI 3.0) and resources/ (the resolved scenario
// with the files it names, and the GUID, FMI 3.0's instantiation token). Returns the GUID. ConfigError for
// a model identifier that is not a C identifier.
std::string stage_fmu(const analysis::PreparedScenario& prep, const std::string& model_identifier,
                      const std::filesystem::path& binary, const std::filesystem::path& dir, int fmi_version = 2);
// The folder of binaries/ that holds the FMU's binary for FMI `fmi_version` on this platform.
const char* fmu_platform_folder(int fmi_version);
// The trackdyn_fmu library to package: $TRACKDYN_FMU_BINARY, else this build's, else the installed one.
std::filesystem::path fmu_binary();
// Registers `trackdyn fmu`.
void add_fmu_command(CLI::App& app, int& exit_code);

}  // namespace trackdyn::cli
