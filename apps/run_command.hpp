#pragma once
#include <CLI/CLI.hpp>

namespace trackdyn::cli {
// Registers `trackdyn run` (one transient scenario) and `trackdyn study timestep`.
void add_run_commands(CLI::App& app, int& exit_code);
// Registers `trackdyn study timestep`.
void add_study_commands(CLI::App& app, int& exit_code);
}  // namespace trackdyn::cli
