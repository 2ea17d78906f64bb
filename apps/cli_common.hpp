#pragma once
// Helpers shared by the CLI's subcommands: value lists, units in option values, output files.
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

// "1.3:7.5:0.1" (inclusive range), "1.5,2,3" (list) or "2" (one value).
std::vector<double> parse_values(const std::string& text, const std::string& option);
// "5%" (rise over run), "3deg" or "3" (degrees) -> degrees.
double parse_gradient_deg(const std::string& text, const std::string& option);

// Writes files as name.tmp then renames, so no reader ever sees a half-written file.
class OutputDir {
 public:
  explicit OutputDir(std::filesystem::path dir);
  void write(const std::string& name, const std::string& content) const;
  const std::filesystem::path& path() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

// Runs python/<script> with Debian's python3; returns its exit status (non-zero on failure).
int run_python_script(const std::string& script, const std::vector<std::string>& args);

}  // namespace trackdyn::cli
