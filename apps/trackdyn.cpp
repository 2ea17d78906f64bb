// trackdyn command-line tool. Library errors are mapped to exit codes here and only here.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <exception>

#include "cli_common.hpp"
#include "run_command.hpp"
#include "steady_command.hpp"
#include "trackdyn/analysis/registry.hpp"
#include "trackdyn/core/terrain.hpp"
#include "trackdyn/core/vehicle.hpp"
#include "trackdyn/dynamics/scenario.hpp"
#include "trackdyn/steady/skid_steer.hpp"
#include "trackdyn/io/files.hpp"

namespace {
void add_schema_command(CLI::App& app) {
  static std::string which, model = "planar";
  auto* cmd = app.add_subcommand("schema", "print the parameter table (name, type, unit, default, range, meaning)");
  cmd->add_option("struct", which, "vehicle | terrain | steady-case | scenario")
      ->required()
      ->check(CLI::IsMember({"vehicle", "terrain", "steady-case", "scenario"}));
  cmd->add_option("--model", model, "with scenario: the transient model whose scenario schema to print (planar, ride)");
  cmd->callback([] {
    using namespace trackdyn;
    const auto rows = which == "vehicle"      ? schema::describe<Vehicle>()
                      : which == "terrain"    ? schema::describe<Terrain>()
                      : which == "scenario"   ? analysis::model_entry(model).describe()
                                              : schema::describe<steady::SteadyCase>();
    fmt::print("{}", schema::markdown_table(rows));
  });
}
}  // namespace

int main(int argc, char** argv) {
  using namespace trackdyn::cli;
  CLI::App app{"trackdyn: fast, checkable tracked-vehicle steering dynamics"};
  app.require_subcommand(1);
  int exit_code = kOk;
  add_steady_command(app, exit_code);
  add_run_commands(app, exit_code);
  add_study_commands(app, exit_code);
  add_schema_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kOk : kBadInput;
  } catch (const trackdyn::ConfigError& e) {
    fmt::print(stderr, "trackdyn: error: {}\n", e.what());
    return kBadInput;
  } catch (const UsageError& e) {
    fmt::print(stderr, "trackdyn: error: {}\n", e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "trackdyn: internal error: {}\n", e.what());
    return kInternal;
  }
  return exit_code;
}
