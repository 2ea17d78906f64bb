#include "cli_common.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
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

std::string count_text(double n) { return n <= 1e12 ? fmt::format("{:.0f}", n) : fmt::format("{:.3g}", n); }

std::string bytes_text(double b) {
  if (b < 1e3) return fmt::format("{:.0f} bytes", b);
  if (b < 1e6) return fmt::format("{:.3g} kB", b / 1e3);
  if (b < 1e9) return fmt::format("{:.3g} MB", b / 1e6);
  return fmt::format("{:.3g} GB", b / 1e9);
}

std::vector<double> parse_values(const std::string& text, const std::string& option, std::size_t max_count,
                                 const std::string& remedy, const std::string& noun) {
  std::vector<double> out;
  if (text.find(':') != std::string::npos) {
    const auto a = text.find(':'), b = text.find(':', a + 1);
    if (b == std::string::npos) throw UsageError(fmt::format("option {}: expected FROM:TO:STEP, got '{}'", option, text));
    const double from = to_number(text.substr(0, a), option), to = to_number(text.substr(a + 1, b - a - 1), option),
                 step = to_number(text.substr(b + 1), option);
    if (!(step > 0) || to < from)
      throw UsageError(fmt::format("option {}: expected FROM <= TO and STEP > 0, got '{}'", option, text));
    const double count = std::floor((to - from) / step + 1e-9);
    if (!(count + 1.0 <= static_cast<double>(max_count)))
      throw UsageError(fmt::format("option {}: '{}' gives {} {}, above the limit of {} ({})", option, text,
                                   count_text(count + 1.0), noun, max_count, remedy));
    for (long i = 0; i <= static_cast<long>(count); ++i) out.push_back(from + static_cast<double>(i) * step);
    return out;
  }
  std::size_t start = 0;
  while (true) {
    const auto comma = text.find(',', start);
    out.push_back(to_number(text.substr(start, comma - start), option));
    if (out.size() > max_count)
      throw UsageError(fmt::format("option {}: more than {} {} ({})", option, max_count, noun, remedy));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

double parse_gradient_deg(const std::string& text, const std::string& option) {
  if (!text.empty() && text.back() == '%') {
    const double pct = to_number(text.substr(0, text.size() - 1), option);
    if (!(std::abs(pct) <= 1e6))
      throw UsageError(fmt::format("option {}: expected a grade within +-1e6 %, got '{}'", option, text));
    return std::atan(pct / 100.0) * 180.0 / std::numbers::pi;
  }
  std::string s = text;
  if (s == "0") return 0.0;  // level ground: the same in every unit
  if (!(s.size() > 3 && s.ends_with("deg"))) {
    double bare = 0;
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), bare);
    if (ec == std::errc() && p == s.data() + s.size())
      throw UsageError(fmt::format("option {}: '{}' needs a unit: write {}% (rise over run) or {}deg", option, text,
                                   text, text));
    throw UsageError(fmt::format("option {}: expected a slope such as 5% or 3deg, got '{}'", option, text));
  }
  s.resize(s.size() - 3);
  const double deg = to_number(s, option);
  if (!(std::abs(deg) < 90.0))
    throw UsageError(fmt::format("option {}: expected a slope in (-90, 90) deg, got '{}'", option, text));
  return deg;
}

void check_output_folder(const fs::path& dir) {
  std::error_code ec;
  fs::path existing = dir;  // the folder itself, or its nearest existing parent
  while (!fs::exists(fs::symlink_status(existing, ec))) {
    fs::path up = existing.parent_path();
    if (up.empty()) up = ".";
    if (up == existing) break;
    existing = up;
  }
  if (!fs::is_directory(existing, ec))
    throw UsageError(existing == dir ? fmt::format("cannot write {}: it is a file, not a folder", dir.string())
                                     : fmt::format("cannot write {}: {} is a file, not a folder", dir.string(),
                                                   existing.string()));
  if (existing != dir) {  // to be made: its first missing folder is made and removed again
    fs::path first = dir;
    while (first.parent_path() != existing && !first.parent_path().empty() && first.parent_path() != first)
      first = first.parent_path();
    if (mkdir(first.c_str(), 0777) != 0)
      throw UsageError(fmt::format("cannot write {}: {}", dir.string(), std::strerror(errno)));
    rmdir(first.c_str());
    return;
  }
  const fs::path probe = dir / fmt::format(".trackdyn-write-check-{}.tmp", getpid());
  register_temp_file(probe);
  const int fd = open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  const int err = errno;
  if (fd >= 0) {
    close(fd);
    unlink(probe.c_str());
  }
  unregister_temp_file(probe);
  if (fd < 0) throw UsageError(fmt::format("cannot write {}: {}", dir.string(), std::strerror(err)));
}

OutputDir::OutputDir(fs::path dir) : dir_(std::move(dir)) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec || !fs::is_directory(dir_))
    throw UsageError(fmt::format("cannot write {}: cannot create the folder ({})", dir_.string(),
                                 ec ? ec.message() : "a file of that name is in the way"));
}

void OutputDir::write(const std::string& name, const std::string& content) const {
  const fs::path final_path = dir_ / name;
  const fs::path tmp = dir_ / (name + ".tmp");
  register_temp_file(tmp);
  int err = 0;
  errno = 0;
  if (std::FILE* f = std::fopen(tmp.c_str(), "wb")) {
    if (std::fwrite(content.data(), 1, content.size(), f) != content.size()) err = errno ? errno : EIO;
    if (std::fclose(f) != 0 && err == 0) err = errno ? errno : EIO;
  } else {
    err = errno ? errno : EIO;
  }
  std::error_code ec;
  if (err == 0) fs::rename(tmp, final_path, ec);
  if (err != 0 || ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
  }
  unregister_temp_file(tmp);
  if (err != 0) throw UsageError(fmt::format("cannot write {}: {}", dir_.string(), std::strerror(err)));
  if (ec) throw UsageError(fmt::format("cannot write {}: {}", dir_.string(), ec.message()));
}

namespace {
// Slots written by the main thread, read by the signal handler: a slot's path is complete before its
// flag is set (release), and cleared only after the flag is reset.
constexpr std::size_t kTempSlots = 64, kTempPathMax = 4096;
struct TempSlot {
  std::atomic<bool> used{false};
  std::array<char, kTempPathMax> path{};
};
std::array<TempSlot, kTempSlots> g_temp;

extern "C" void remove_temp_files_and_reraise(int sig) {
  for (auto& slot : g_temp)
    if (slot.used.load(std::memory_order_acquire)) unlink(slot.path.data());
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}
}  // namespace

void register_temp_file(const fs::path& path) {
  const std::string s = fs::absolute(path).string();
  if (s.size() >= kTempPathMax) return;
  for (auto& slot : g_temp) {
    if (slot.used.load(std::memory_order_relaxed)) continue;
    std::memcpy(slot.path.data(), s.c_str(), s.size() + 1);
    slot.used.store(true, std::memory_order_release);
    return;
  }
}

void unregister_temp_file(const fs::path& path) {
  const std::string s = fs::absolute(path).string();
  for (auto& slot : g_temp)
    if (slot.used.load(std::memory_order_relaxed) && s == slot.path.data()) {
      slot.used.store(false, std::memory_order_release);
      return;
    }
}

void install_signal_cleanup() {
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction sa {};
    sa.sa_handler = remove_temp_files_and_reraise;
    sigemptyset(&sa.sa_mask);
    sigaction(sig, &sa, nullptr);
  }
}

std::vector<std::string> unique_output_names(const std::vector<std::string>& inputs) {
  std::vector<fs::path> paths;
  std::vector<std::vector<std::string>> parents;  // parent folder names, nearest first
  for (const auto& in : inputs) {
    paths.push_back(fs::absolute(in).lexically_normal());
    std::vector<std::string> names;
    for (const auto& part : paths.back().parent_path()) {
      const std::string n = part.string();
      if (!n.empty() && n != "/") names.push_back(n);
    }
    std::reverse(names.begin(), names.end());
    parents.push_back(std::move(names));
  }
  // Name with `depth` parent folders; grow the depth of every clashing name until none clash.
  std::vector<std::size_t> depth(paths.size(), 0);
  auto name_of = [&](std::size_t i) {
    std::string n;
    const std::size_t d = std::min(depth[i], parents[i].size());
    for (std::size_t k = d; k-- > 0;) n += parents[i][k] + "_";
    return n + paths[i].stem().string();
  };
  for (int round = 0; round < 64; ++round) {
    std::map<std::string, std::vector<std::size_t>> by_name;
    for (std::size_t i = 0; i < paths.size(); ++i) by_name[name_of(i)].push_back(i);
    bool grew = false;
    for (const auto& [n, idx] : by_name) {
      if (idx.size() < 2) continue;
      for (std::size_t i : idx) {  // one more parent folder, unless the path has no more
        const std::string before = name_of(i);
        ++depth[i];
        if (name_of(i) != before) grew = true;
        else --depth[i];
      }
    }
    if (!grew) break;
  }
  std::vector<std::string> out;
  std::map<std::string, int> used;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const std::string base = name_of(i);
    std::string n = base;
    for (int k = 2; used.count(n); ++k) n = base + "_" + std::to_string(k);
    used[n] = 1;
    out.push_back(n);
  }
  return out;
}

int run_plot(const std::string& plot, const std::vector<std::string>& args) {
  std::vector<std::string> dirs;
  auto add = [&](const char* dir) {
    if (dir && *dir && fs::exists(fs::path(dir) / "trackdyn" / "plot")) dirs.emplace_back(dir);
  };
  add(std::getenv("TRACKDYN_PYTHONPATH"));
  add(TRACKDYN_BUILD_PYTHON_DIR);
  add(TRACKDYN_INSTALLED_PYTHON_DIR);
  if (const char* env = std::getenv("PYTHONPATH"); env && *env) dirs.emplace_back(env);
  std::string pythonpath;
  for (const auto& d : dirs) {
    if (!pythonpath.empty()) pythonpath.push_back(':');
    pythonpath.append(d);
  }
  std::string python = TRACKDYN_PYTHON;
  if (const char* env = std::getenv("TRACKDYN_PYTHON")) python = env;
  std::vector<std::string> argv_s{python, "-m", "trackdyn.plot", plot};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  // The environment with PYTHONPATH replaced.
  std::vector<std::string> env_s;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "PYTHONPATH=", 11) != 0) env_s.emplace_back(*e);
  if (!pythonpath.empty()) env_s.push_back("PYTHONPATH=" + pythonpath);
  return run_program(argv_s, env_s);
}

int run_program(std::vector<std::string> argv_s, std::vector<std::string> env_s, const std::string& cwd) {
  // Everything the child needs is made before fork() (the child only changes folder and calls exec).
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  if (env_s.empty())
    for (char** e = environ; *e; ++e) env_s.emplace_back(*e);
  std::vector<char*> envp;
  for (auto& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) return 126;
  if (pid == 0) {
    if (!cwd.empty() && chdir(cwd.c_str()) != 0) _exit(127);
    execve(argv[0], argv.data(), envp.data());
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return 126;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

}  // namespace trackdyn::cli
