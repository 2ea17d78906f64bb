// Wall time of whole CLI runs, process start included (issue target: the 621-ratio CVR(T) sweep with
// CSV output in well under 50 ms).
#include <benchmark/benchmark.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace {
int run(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    if (!freopen("/dev/null", "w", stdout)) _exit(126);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
}  // namespace

static void BM_CliSteadySweep621Csv(benchmark::State& state) {
  const std::string out = (std::filesystem::temp_directory_path() / "trackdyn_bench_cli").string();
  for (auto _ : state) {
    if (run({TRACKDYN_CLI_PATH, "steady", TRACKDYN_EXAMPLES_DIR "/vehicles/cvrt.yaml", "--steer-ratio", "1.3:7.5:0.01",
             "--gradient", "5%", "--out", out}) != 0)
      state.SkipWithError("CLI failed");
  }
  std::filesystem::remove_all(out);
}
BENCHMARK(BM_CliSteadySweep621Csv)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
