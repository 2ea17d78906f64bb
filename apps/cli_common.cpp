#include "cli_common.hpp"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>

namespace trackdyn::cli {

namespace fs = std::filesystem;

namespace {
double to_number(const std::string& s, const std::string& option) {
  double v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v))
    throw UsageError(fmt::format("option {}: expected a number, got '{}'", option, s));
  return v;
}
}  // namespace

std::vector<double> parse_values(const std::string& text, const std::string& option) {
  std::vector<double> out;
  if (text.find(':') != std::string::npos) {
    const auto a = text.find(':'), b = text.find(':', a + 1);
    if (b == std::string::npos) throw UsageError(fmt::format("option {}: expected FROM:TO:STEP, got '{}'", option, text));
    const double from = to_number(text.substr(0, a), option), to = to_number(text.substr(a + 1, b - a - 1), option),
                 step = to_number(text.substr(b + 1), option);
    if (!(step > 0) || to < from)
      throw UsageError(fmt::format("option {}: expected FROM <= TO and STEP > 0, got '{}'", option, text));
    const double count = std::floor((to - from) / step + 1e-9);
    if (count > 1e7) throw UsageError(fmt::format("option {}: more than 10^7 values in '{}'", option, text));
    for (long i = 0; i <= static_cast<long>(count); ++i) out.push_back(from + static_cast<double>(i) * step);
    return out;
  }
  std::size_t start = 0;
  while (true) {
    const auto comma = text.find(',', start);
    out.push_back(to_number(text.substr(start, comma - start), option));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

double parse_gradient_deg(const std::string& text, const std::string& option) {
  if (!text.empty() && text.back() == '%') {
    const double pct = to_number(text.substr(0, text.size() - 1), option);
    return std::atan(pct / 100.0) * 180.0 / std::numbers::pi;
  }
  std::string s = text;
  if (s.size() > 3 && s.ends_with("deg")) s.resize(s.size() - 3);
  const double deg = to_number(s, option);
  if (!(std::abs(deg) < 90.0))
    throw UsageError(fmt::format("option {}: expected a slope in (-90, 90) deg, got '{}'", option, text));
  return deg;
}

OutputDir::OutputDir(fs::path dir) : dir_(std::move(dir)) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec || !fs::is_directory(dir_))
    throw UsageError(fmt::format("--out {}: cannot create the output folder ({})", dir_.string(), ec.message()));
}

void OutputDir::write(const std::string& name, const std::string& content) const {
  const fs::path final_path = dir_ / name;
  const fs::path tmp = dir_ / (name + ".tmp");
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << content;
    f.close();
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, final_path);
}

int run_python_script(const std::string& script, const std::vector<std::string>& args) {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("TRACKDYN_PYTHON_DIR")) dirs.emplace_back(env);
  dirs.emplace_back(TRACKDYN_SOURCE_PYTHON_DIR);
  dirs.emplace_back(TRACKDYN_INSTALLED_PYTHON_DIR);
  fs::path found;
  for (const auto& d : dirs)
    if (fs::exists(d / script)) {
      found = d / script;
      break;
    }
  if (found.empty()) {
    fmt::print(stderr, "trackdyn: plotting script {} not found (set TRACKDYN_PYTHON_DIR)\n", script);
    return 127;
  }
  std::string python = TRACKDYN_PYTHON;
  if (const char* env = std::getenv("TRACKDYN_PYTHON")) python = env;
  std::vector<std::string> argv_s{python, found.string()};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return 126;
  if (pid == 0) {
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return 126;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

}  // namespace trackdyn::cli
