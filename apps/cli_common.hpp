#pragma once
// Helpers shared by the CLI's subcommands: value lists, units in option values, output files.
#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace trackdyn::cli {

// Exit codes: 0 all results physical; 2 bad input (nothing written); 3 computed, but some results are
// physically impossible (not steerable / unreachable), reported as such; 4 plotting failed; 1 internal.
enum Exit : int { kOk = 0, kInternal = 1, kBadInput = 2, kImpossible = 3, kPlotFailed = 4 };

// Bad command-line values: reported like ConfigError, exit 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Largest number of values a FROM:TO:STEP range (one case each) may expand to, unless raised
// (steady --max-cases). 10^5 steady cases take about 60 MB and a few seconds.
inline constexpr std::size_t kDefaultMaxCases = 100000;

// "1.3:7.5:0.1" (inclusive range), "1.5,2,3" (list) or "2" (one value). The count is estimated before
// any value is made; above `max_count` it is a UsageError naming the option, the limit and `remedy`
// (how to stay within it: an option that exists for the command at hand); `noun` names what is counted.
std::vector<double> parse_values(const std::string& text, const std::string& option,
                                 std::size_t max_count = kDefaultMaxCases,
                                 const std::string& remedy = "raise it with --max-cases N",
                                 const std::string& noun = "cases");
// "5%" (rise over run) or "3deg" -> degrees. A bare number is a UsageError (5 could be % or deg).
double parse_gradient_deg(const std::string& text, const std::string& option);

// Temporary files that a signal (SIGINT, SIGTERM, SIGHUP) must remove before the process ends.
// register_temp_file() before creating the file, unregister_temp_file() once it is renamed or removed.
// Fixed capacity (64 paths of up to 4095 bytes); the handler only calls unlink(), then re-raises.
void register_temp_file(const std::filesystem::path& path);
void unregister_temp_file(const std::filesystem::path& path);
// Installs the handler (once, from main).
void install_signal_cleanup();

// One output folder name per input file: its stem, or, where two inputs share a stem, the stem
// prefixed with as many parent folders as needed to tell them apart ("a/x.yaml", "b/x.yaml" ->
// "a_x", "b_x"); an identical path twice gets a numeric suffix. Names never collide.
std::vector<std::string> unique_output_names(const std::vector<std::string>& inputs);

// A count or size for users: whole up to 1e12 ("1000001"), else 3 digits ("5e+299").
std::string count_text(double n);
// A number of bytes for users: "812 bytes", "3.2 kB", "92 MB", "2 GB".
std::string bytes_text(double bytes);

// The output folder `dir` (--out) can be made and written: checked before any work, creating nothing
// (an existing folder gets a probe file, removed at once). UsageError "cannot write DIR: reason".
void check_output_folder(const std::filesystem::path& dir);

// Writes files as name.tmp then renames, so no reader ever sees a half-written file.
// A failed write is a UsageError "cannot write DIR: reason" (exit 2).
class OutputDir {
 public:
  explicit OutputDir(std::filesystem::path dir);
  void write(const std::string& name, const std::string& content) const;
  const std::filesystem::path& path() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

// Runs `python3 -m trackdyn.plot PLOT ARGS...` (Debian's python3, or $TRACKDYN_PYTHON) and returns
// its exit status (non-zero on failure). The trackdyn package is looked up first in $TRACKDYN_PYTHONPATH,
// then in this build's python/ folder and the install's site-packages folder (each prepended to
// PYTHONPATH when it holds the package), then wherever that python finds it (e.g. a venv).
int run_plot(const std::string& plot, const std::vector<std::string>& args);
// Runs the program argv[0] (a full path) with `env` (empty: this process's environment) in folder `cwd`
// (empty: the current one) and returns its exit status (126: no process, 127: could not start it).
int run_program(std::vector<std::string> argv, std::vector<std::string> env = {}, const std::string& cwd = {});

}  // namespace trackdyn::cli
