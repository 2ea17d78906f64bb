// trackdyn command-line tool. Library errors are mapped to exit codes here and only here.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "cli.hpp"
#include "cli_checks.hpp"
#include "cli_common.hpp"
#include "fmu_command.hpp"
#include "provenance.hpp"
#include "run_command.hpp"
#include "shear_cells_study.hpp"
#include "steady_command.hpp"
#include "sweep_command.hpp"
#include "trackdyn/scenarios/registry.hpp"
#include "trackdyn/analysis/sweep.hpp"
#include "trackdyn/core/terrain.hpp"
#include "trackdyn/core/version.hpp"
#include "trackdyn/core/vehicle.hpp"
#include "trackdyn/scenarios/planar_scenario.hpp"
#include "trackdyn/io/yaml.hpp"
#include "trackdyn/models/steady/skid_steer.hpp"
#include "trackdyn/io/files.hpp"

namespace {
void add_schema_command(CLI::App& app) {
  static std::string which, model = "planar";
  auto* cmd = app.add_subcommand("schema", "print the parameter table (name, type, unit, default, range, meaning)");
  cmd->add_option("struct", which, "vehicle | terrain | steady-case | scenario | study")
      ->required()
      ->check(CLI::IsMember({"vehicle", "terrain", "steady-case", "scenario", "study"}));
  cmd->add_option("--model", model, "with scenario: the transient model whose scenario schema to print (planar, ride)");
  cmd->callback([] {
    using namespace trackdyn;
    const auto rows = which == "vehicle"      ? schema::describe<Vehicle>()
                      : which == "terrain"    ? schema::describe<Terrain>()
                      : which == "scenario"   ? analysis::model_entry(model).describe()
                      : which == "study"      ? schema::describe<analysis::Study>()
                                              : schema::describe<steady::SteadyCase>();
    fmt::print("{}", schema::markdown_table(rows));
  });
}

// Global options (before or after the command) that take a value.
bool global_with_value(const std::string& a) { return a == "--max-yaml-bytes"; }

// The first word that is not a global option, or "" when there is none.
std::string command_word(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (global_with_value(a)) {
      ++i;
      continue;
    }
    if (a.rfind("-", 0) == 0) continue;
    return a;
  }
  return {};
}
}  // namespace

int trackdyn::cli::run_cli(int argc, char** argv) {
  using namespace trackdyn::cli;
  install_signal_cleanup();
  record_command_line(argc, argv);
  CLI::App app{"trackdyn: fast, checkable tracked-vehicle steering dynamics"};
  const std::string commit(trackdyn::git_commit());
  app.set_version_flag("--version", fmt::format("trackdyn {}{}", trackdyn::version(), commit.empty() ? "" : " (git " + commit + ")"));
  app.require_subcommand(1);
  app.fallthrough();  // global options may also follow the command
  int exit_code = kOk;
  add_steady_command(app, exit_code);
  add_run_commands(app, exit_code);
  add_study_commands(app, exit_code);
  add_sweep_command(app, exit_code);
  add_shear_cells_study(app, exit_code);
  add_fmu_command(app, exit_code);
  add_schema_command(app);
  auto& policy = trackdyn::io::load_policy();
  policy.on_warning = [](const trackdyn::schema::Warning& w) { fmt::print(stderr, "trackdyn: warning: {}\n", w.text()); };
  app.add_flag_callback("--strict", [&policy] { policy.strict = true; },
                        "treat warnings (values outside their plausible range) as errors (exit 2)");
  app.add_option_function<std::size_t>(
      "--max-yaml-bytes", [&policy](std::size_t n) { policy.max_file_bytes = n; },
      fmt::format("refuse YAML files larger than this many bytes (default {} = 1 MiB)", trackdyn::io::kDefaultMaxYamlBytes))
      ->check(whole_number(1));
  // Checks CLI11 does not make the way we want: an unknown command, an empty --out.
  std::vector<std::string> names;
  for (const auto* sub : app.get_subcommands([](CLI::App*) { return true; })) names.push_back(sub->get_name());
  if (const std::string cmd = command_word(argc, argv); !cmd.empty()) {
    bool known = false;
    std::string list;
    for (const auto& n : names) {
      known = known || n == cmd;
      list += (list.empty() ? "" : ", ") + n;
    }
    if (!known) {
      fmt::print(stderr, "trackdyn: error: unknown command '{}' (commands: {}; see trackdyn --help)\n", cmd, list);
      return kBadInput;
    }
  }
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--out" && i + 1 < argc && argv[i + 1][0] == '\0') || a == "--out=") {
      fmt::print(stderr, "trackdyn: error: --out: expected a folder name, got an empty string\n");
      return kBadInput;
    }
  }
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
