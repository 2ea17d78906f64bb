#pragma once
#include <CLI/CLI.hpp>

namespace trackdyn::cli {
// Registers `trackdyn steady`; the callback stores its exit code in `exit_code`.
void add_steady_command(CLI::App& app, int& exit_code);
}  // namespace trackdyn::cli
