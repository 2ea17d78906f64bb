// The self-contained echo of a scenario (what `trackdyn run --out` writes beside its results) and the
// version/commit that every output's provenance carries.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "trackdyn/scenarios/registry.hpp"
#include "trackdyn/core/version.hpp"

namespace fs = std::filesystem;
using namespace trackdyn;

namespace {
fs::path write_echo(const analysis::PreparedScenario& p, const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("trackdyn_echo_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& f : p.echo) std::ofstream(dir / f.name, std::ios::binary) << f.text;
  return dir / "scenario.yaml";
}
}  // namespace

TEST(Provenance, VersionIsTheProjectVersion) {
  // "MAJOR.MINOR.PATCH": digits and exactly two dots, neither first nor last.
  const std::string v(version());
  EXPECT_EQ(std::count(v.begin(), v.end(), '.'), 2) << v;
  EXPECT_EQ(v.find_first_not_of("0123456789."), std::string::npos) << v;
  EXPECT_TRUE(!v.empty() && v.front() != '.' && v.back() != '.' && v.find("..") == std::string::npos) << v;
  // "" or 40 hex digits, optionally "+dirty".
  std::string c(git_commit());
  if (c.size() > 6 && c.substr(c.size() - 6) == "+dirty") c.resize(c.size() - 6);
  EXPECT_TRUE(c.empty() || (c.size() == 40 && c.find_first_not_of("0123456789abcdef") == std::string::npos)) << c;
}

// Every bundled scenario, with overrides of the scenario, its vehicle and its terrain/soil, echoed
// into a fresh folder and prepared again from there: the same resolved inputs, field for field.
TEST(Provenance, EchoOfEveryBundledScenarioPreparesToTheSameInputs) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(fs::path(TRACKDYN_EXAMPLES_DIR) / "scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    const std::string f = e.path().string();
    const auto first = analysis::prepare_scenario(f);
    const bool ride = first.setup.model == "ride";
    const std::vector<std::string> sets = {"duration_s=2.5", "vehicle.cog.height_m=0.61",
                                           ride ? "soil.n=1.05" : "terrain.friction_coefficient=0.71"};
    const auto a = analysis::prepare_scenario(f, sets);
    ASSERT_FALSE(a.echo.empty()) << f;
    EXPECT_EQ(a.echo.front().name, "scenario.yaml");
    const auto b = analysis::prepare_scenario(write_echo(a, e.path().stem().string()).string());
    // Equal apart from the file references themselves (now the files beside the echo) and the name,
    // which in the echo records the overrides it was made with (issue 18: a fixed "kb = 1.3" would lie).
    auto ja = nlohmann::json::parse(a.inputs_json), jb = nlohmann::json::parse(b.inputs_json);
    EXPECT_EQ(jb["scenario"]["name"].get<std::string>(),
              ja["scenario"]["name"].get<std::string>() + " [with " + sets[0] + ", " + sets[1] + ", " + sets[2] + "]")
        << f;
    for (auto* j : {&ja, &jb}) {
      auto& sc = (*j)["scenario"];
      for (const char* k : {"vehicle", "terrain", "soil", "name"}) sc.erase(k);
      if (sc.contains("ground"))
        for (const char* k : {"soil", "road_csv"}) sc["ground"].erase(k);
    }
    EXPECT_EQ(ja, jb) << f << "\n" << ja.dump() << "\n" << jb.dump();
    EXPECT_EQ(a.setup.duration_s, 2.5);
    EXPECT_EQ(b.setup.duration_s, 2.5);
    ++n;
  }
  EXPECT_GE(n, 20);
}

// And the run itself repeats exactly: the brake turn with a changed brake factor.
TEST(Provenance, EchoedBrakeTurnRepeatsTheRunExactly) {
  const std::string f = std::string(TRACKDYN_EXAMPLES_DIR) + "/scenarios/brake_turn_kb1.3.yaml";
  const auto a = analysis::prepare_scenario(f, {"drive.cletrac.brake_factor=1.37", "vehicle.cog.x_m=0.05"});
  const auto b = analysis::prepare_scenario(write_echo(a, "brake_turn").string());
  const auto ra = sim::simulate(*a.model, a.options());
  const auto rb = sim::simulate(*b.model, b.options());
  ASSERT_FALSE(ra.events.empty());
  ASSERT_EQ(ra.events.size(), rb.events.size());
  EXPECT_EQ(ra.events.front().t, rb.events.front().t);
  EXPECT_EQ(ra.final_state, rb.final_state);
}
