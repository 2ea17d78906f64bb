// Batch studies (`trackdyn sweep`): case generation, the study file's errors, per-case status,
// determinism across thread counts and process splits, and a sweep case against a plain run.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>

#include "trackdyn/analysis/run.hpp"
#include "trackdyn/analysis/sweep.hpp"
#include "trackdyn/scenarios/planar_scenario.hpp"
#include "trackdyn/io/cache.hpp"
#include "trackdyn/io/json.hpp"
#include "trackdyn/io/yaml.hpp"

using namespace trackdyn;
using namespace trackdyn::analysis;
namespace fs = std::filesystem;

namespace {
const std::string kScenarios = TRACKDYN_EXAMPLES_DIR "/scenarios/";
const std::string kBrakeTurn = kScenarios + "brake_turn_kb1.4.yaml";

// A folder of its own per test (ctest runs tests in parallel).
fs::path test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = fs::temp_directory_path() / (std::string("trackdyn_sweep_") + info->test_suite_name() + "_" + info->name());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string write(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

// A study of the bundled brake turn with `body` (sampling, parameters, ...).
std::string study(const fs::path& dir, const std::string& body, const std::string& name = "study.yaml") {
  return write(dir, name, "scenario: " + kBrakeTurn + "\n" + body);
}

ConfigError plan_error(const std::string& file, long long max_cases = 0) {
  try {
    plan_sweep(file, {}, max_cases);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError for " << file;
  return ConfigError({}, {}, {});
}

double num(const std::string& s) { return std::stod(s); }

// A swept parameter over [from, to] (with a step or a count for a grid).
SweepParameter range(const std::string& path, double from, double to, std::optional<double> step = {}, int count = 0) {
  return {.path = path, .values = {}, .from = from, .to = to, .step = step, .count = count};
}

struct Mass {
  double mass_kg = 0.0;
  template <class V>
  void visit(V& v) {
    v.field("mass_kg", mass_kg, {.unit = "kg", .min = 0.0, .min_open = true});
  }
};
}  // namespace

// ---------------------------------------------------------------- case generation

TEST(StudyCases, GridFromToStepIncludesTheEndAndTheFirstParameterVariesSlowest) {
  Study s;
  SweepParameter b;
  b.path = "b";
  b.values = {"x", "y", "z"};
  s.parameters = {range("a", 1.1, 2.0, 0.1), b};  // 1.1 + 9 * 0.1 = 2.0000000000000004: still the end, "2"
  const auto c = study_cases(s);
  ASSERT_EQ(c.size(), 30u);
  EXPECT_EQ(c[0], (std::vector<std::string>{"1.1", "x"}));
  EXPECT_EQ(c[1], (std::vector<std::string>{"1.1", "y"}));
  EXPECT_EQ(c[3], (std::vector<std::string>{"1.2", "x"}));
  EXPECT_EQ(c[29], (std::vector<std::string>{"2", "z"}));
  for (std::size_t k = 0; k < 10; ++k) EXPECT_NEAR(num(c[3 * k][0]), 1.1 + 0.1 * static_cast<double>(k), 1e-12);
}

TEST(StudyCases, GridCountSpansTheRangeExactly) {
  Study s;
  s.parameters = {range("a", 0.3, 1.7, {}, 8)};
  const auto c = study_cases(s);
  ASSERT_EQ(c.size(), 8u);
  EXPECT_EQ(c.front()[0], "0.3");
  EXPECT_EQ(c.back()[0], "1.7");
  EXPECT_NEAR(num(c[1][0]) - num(c[0][0]), 0.2, 1e-12);
}

TEST(StudyCases, ListRowsAreTheCases) {
  Study s;
  s.sampling = Sampling::List;
  s.parameters.resize(2);
  s.parameters[0].path = "a";
  s.parameters[1].path = "b";
  s.cases = {{{"1.3", "4"}}, {{"1.5", "6.5"}}};
  const auto c = study_cases(s);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[1], (std::vector<std::string>{"1.5", "6.5"}));
}

TEST(StudyCases, LatinHypercubeHitsEveryStratumOfEveryParameterOnce) {
  Study s;
  s.sampling = Sampling::Lhs;
  s.lhs.cases = 97;
  s.lhs.seed = 7;
  const double lo[] = {0.5, -3.0, 1000.0}, hi[] = {1.1, 4.0, 5000.0};
  for (std::size_t d = 0; d < 3; ++d) s.parameters.push_back(range("p" + std::to_string(d), lo[d], hi[d]));
  const auto c = study_cases(s);
  ASSERT_EQ(c.size(), 97u);
  for (std::size_t d = 0; d < 3; ++d) {
    std::vector<int> hits(97, 0);
    for (const auto& row : c) {
      const double v = num(row[d]);
      ASSERT_GT(v, lo[d]);
      ASSERT_LT(v, hi[d]);
      ++hits[static_cast<std::size_t>(std::floor((v - lo[d]) / (hi[d] - lo[d]) * 97.0))];
    }
    for (int h : hits) EXPECT_EQ(h, 1) << "parameter " << d;
  }
  // The strata are paired at random: the parameters are not in lock-step.
  int same_order = 0;
  for (std::size_t k = 1; k < c.size(); ++k) same_order += (num(c[k][0]) > num(c[k - 1][0])) == (num(c[k][1]) > num(c[k - 1][1]));
  EXPECT_LT(same_order, 80);
  EXPECT_EQ(study_cases(s), c);  // the seed alone decides
  s.lhs.seed = 8;
  EXPECT_NE(study_cases(s), c);
}

TEST(StudyCases, AStudyMadeInCodeIsCheckedLikeAFile) {
  Study s;
  s.parameters = {range("a", 2.0, 1.0, 0.1)};
  try {
    study_cases(s);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "parameters[0].to");
  }
}

TEST(StudyCases, TheCountIsCheckedBeforeAnyCaseIsMade) {
  Study s;
  s.parameters = {range("a", 0.0, 1.0, 1e-6), range("b", 0.0, 1.0, 1e-6), range("c", 0.0, 1.0, 1e-6)};  // 10^18 cases
  try {
    study_cases(s);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "max_cases");
    EXPECT_NE(e.problem().find("1e+18 cases"), std::string::npos) << e.problem();
  }
}

// ---------------------------------------------------------------- the study file

TEST(StudyFile, ReadsEveryFieldAndEchoesThemAsJson) {
  const auto dir = test_dir();
  const auto f = study(dir, "name: s\nsampling: grid\nset: [\"load_transfer=quasi_static\"]\nparameters:\n"
                            "  - {path: drive.cletrac.brake_factor, values: [1.2, 1.4]}\n"
                            "  - {path: initial.speed_mps, from: 3, to: 5, step: 1}\nmax_cases: 10\n");
  const auto st = load_study(f);
  ASSERT_EQ(st.parameters.size(), 2u);
  EXPECT_EQ(st.parameters[0].values, (std::vector<std::string>{"1.2", "1.4"}));
  EXPECT_EQ(*st.parameters[1].step, 1.0);
  EXPECT_EQ(st.set, (std::vector<std::string>{"load_transfer=quasi_static"}));
  const auto j = io::to_json(st);
  ASSERT_TRUE(j["parameters"].is_array());
  EXPECT_EQ(j["parameters"][1]["path"], "initial.speed_mps");
  EXPECT_EQ(j["parameters"][0]["values"][1], "1.4");
  EXPECT_EQ(j["sampling"], "grid");
  // The schema table lists an item's fields once, as parameters[].field.
  bool listed = false;
  for (const auto& r : schema::describe<Study>()) listed = listed || r.path == "parameters[].step";
  EXPECT_TRUE(listed);
  // --set reaches into list items.
  auto copy = st;
  schema::set_field(copy, "parameters[1].to", "6");
  EXPECT_EQ(*copy.parameters[1].to, 6.0);
  EXPECT_EQ(study_cases(copy).size(), 8u);
}

TEST(StudyFile, ErrorsNameTheFileAndTheItemsField) {
  const auto dir = test_dir();
  struct Bad {
    std::string body, field, words;
  };
  const std::vector<Bad> bad = {
      {"parameters:\n  - {path: initial.speed_mps, from: 3, to: 5, step: 0}\n", "parameters[0].step", "> 0"},
      {"parameters:\n  - {path: initial.speed_mps, from: 5, to: 3, step: 1}\n", "parameters[0].to", "empty range"},
      {"parameters:\n  - {path: initial.speed_mps, values: []}\n", "parameters[0].values", "non-empty"},
      {"parameters:\n  - {path: initial.speed_mps, from: 3, to: 5}\n", "parameters[0].step", "`step`"},
      {"parameters:\n  - {path: initial.speed_mps, values: [1], from: 3, to: 5, step: 1}\n", "parameters[0].values", "not both"},
      {"parameters:\n  - {path: a, values: [1]}\n  - {path: a, values: [2]}\n", "parameters[1].path", "twice"},
      {"parameters:\n  - {path: a, values: [1], colour: red}\n", "parameters[0].colour", "unknown field"},
      {"parameters: []\n", "parameters", "at least one"},
      {"parameters: 3\n", "parameters", "expected a list"},
      {"parameters:\n  - 3\n", "parameters[0]", "expected a mapping"},
      {"sampling: lhs\nparameters:\n  - {path: a, from: 0, to: 1}\n", "lhs.cases", ">= 1"},
      {"sampling: lhs\nlhs: {cases: 10}\nparameters:\n  - {path: a, from: 1, to: 1}\n", "parameters[0].to", "empty range"},
      {"sampling: lhs\nlhs: {cases: 10}\nparameters:\n  - {path: a, from: 0, to: 1, step: 0.1}\n", "parameters[0].values", "lhs"},
      {"sampling: list\nparameters:\n  - {path: a}\n  - {path: b}\ncases:\n  - {values: [1, 2]}\n  - {values: [1]}\n",
       "cases[1].values", "expected 2 values"},
      {"sampling: list\nparameters:\n  - {path: a}\n", "cases", "at least one"},
      {"sampling: cube\nparameters:\n  - {path: a, values: [1]}\n", "sampling", "expected one of"},
      {"set: [\"load_transfer\"]\nparameters:\n  - {path: a, values: [1]}\n", "set[0]", "path=value"},
      {"parameters:\n  - {path: model, values: [ride]}\n", "parameters[0].path", "cannot be swept"},
  };
  for (std::size_t k = 0; k < bad.size(); ++k) {
    const auto f = study(dir, bad[k].body, "bad" + std::to_string(k) + ".yaml");
    const auto e = plan_error(f);
    EXPECT_EQ(e.file(), f) << bad[k].body;
    EXPECT_EQ(e.field(), bad[k].field) << bad[k].body << e.what();
    EXPECT_NE(e.problem().find(bad[k].words), std::string::npos) << bad[k].body << e.what();
  }
}

TEST(StudyFile, AnUnknownParameterPathIsAStudyErrorWithAHint) {
  const auto dir = test_dir();
  const auto e = plan_error(study(dir, "parameters:\n  - {path: cog.height_m, values: [0.5]}\n"));
  EXPECT_EQ(e.field(), "parameters[0].path");
  EXPECT_NE(e.problem().find("not a parameter of the planar model"), std::string::npos) << e.what();
  EXPECT_NE(e.problem().find("vehicle.cog.height_m"), std::string::npos) << e.what();
}

TEST(StudyFile, TooManyCasesIsRefusedWithTheLimit) {
  const auto dir = test_dir();
  const auto f = study(dir, "parameters:\n  - {path: initial.speed_mps, from: 0, to: 10, step: 0.001}\n"
                            "  - {path: drive.cletrac.brake_factor, from: 1, to: 2, step: 0.001}\n");
  const auto e = plan_error(f);
  EXPECT_EQ(e.field(), "max_cases");
  EXPECT_NE(e.problem().find("1.0011e+07 cases, more than the limit of 100000"), std::string::npos) << e.what();
  EXPECT_EQ(plan_error(f, 5).field(), "max_cases");
}

TEST(StudyFile, AMissingOrBrokenScenarioIsAStudyError) {
  const auto dir = test_dir();
  const auto f = write(dir, "s.yaml", "scenario: nowhere.yaml\nparameters:\n  - {path: initial.speed_mps, values: [1]}\n");
  const auto e = plan_error(f);
  EXPECT_EQ(e.file(), f);
  EXPECT_EQ(e.field(), "scenario");
  // The fixed overrides break the base: every case would fail, so nothing runs.
  const auto g = study(dir, "set: [\"drive.cletrac.brake_factor=-1\"]\nparameters:\n  - {path: initial.speed_mps, values: [1]}\n",
                       "g.yaml");
  EXPECT_EQ(plan_error(g).field(), "drive.cletrac.brake_factor");
}

// ---------------------------------------------------------------- running

TEST(Sweep, ABadValueInOneCaseIsThatCasesStatus) {
  const auto dir = test_dir();
  const auto plan = plan_sweep(study(dir, "parameters:\n  - {path: drive.cletrac.brake_factor, values: [1.4, -2, abc]}\n"
                                          "  - {path: stationary_calibration.speed_mps, values: [4, 6]}\n"));
  const auto r = run_sweep(plan, 2);
  ASSERT_EQ(r.size(), 6u);
  EXPECT_EQ(r[0].status, CaseStatus::Completed) << r[0].message;
  EXPECT_EQ(r[1].status, CaseStatus::Impossible);  // no stationary circle at 6 m/s (friction limit)
  EXPECT_NE(r[1].message.find("stationary calibration"), std::string::npos) << r[1].message;
  for (std::size_t k = 2; k < 6; ++k) {
    EXPECT_EQ(r[k].status, CaseStatus::BadInput);
    EXPECT_NE(r[k].message.find("drive.cletrac.brake_factor"), std::string::npos) << r[k].message;
  }
  EXPECT_NE(r[4].message.find("'abc'"), std::string::npos) << r[4].message;
  const auto counts = status_counts(r);
  EXPECT_EQ(counts["completed"], 1);
  EXPECT_EQ(counts["impossible"], 1);
  EXPECT_EQ(counts["bad_input"], 4);
  // The table has a row per case, empty cells where a case has no value, no nan or inf anywhere.
  const auto csv = sweep_csv(plan, r);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  EXPECT_EQ(csv.find("inf"), std::string::npos);
}

TEST(Sweep, ACaseEqualsTheSameRunWithSet) {
  const auto dir = test_dir();
  const auto plan = plan_sweep(study(dir, "set: [\"load_transfer=quasi_static\"]\nparameters:\n"
                                          "  - {path: drive.cletrac.brake_factor, values: [1.3, 1.8]}\n"
                                          "  - {path: initial.speed_mps, values: [4, 7]}\n"
                                          "  - {path: vehicle.cog.height_m, values: [0.6]}\n"));
  const auto results = run_sweep(plan, 2);
  bool some_unstable = false;
  for (const auto& r : results) {
    const auto& v = plan.cases[r.index];
    const auto prep = prepare_scenario(kBrakeTurn, {"load_transfer=quasi_static", "drive.cletrac.brake_factor=" + v[0],
                                                    "initial.speed_mps=" + v[1], "vehicle.cog.height_m=" + v[2]});
    const auto run = run_prepared(prep);
    EXPECT_EQ(to_string(r.status), std::string(sim::to_string(run.result.status)));
    ASSERT_EQ(r.summary.size(), run.summary.size());
    for (std::size_t k = 0; k < run.summary.size(); ++k) {
      EXPECT_EQ(r.summary[k].name, run.summary[k].name);
      EXPECT_EQ(r.summary[k].value, run.summary[k].value) << r.summary[k].name;  // bit for bit
    }
    EXPECT_EQ(r.unstable, run.result.verdict.unstable);
    EXPECT_EQ(r.t_end_s, run.result.t_end);
    EXPECT_EQ(r.stats.steps, run.result.stats.steps);
    ASSERT_FALSE(r.first_events.empty());
    EXPECT_EQ(r.first_events[0].second, run.result.events.at(0).t);
    ASSERT_EQ(r.final_state.size(), run.result.final_state.size());
    for (std::size_t k = 0; k < r.final_state.size(); ++k) EXPECT_EQ(r.final_state[k].second, run.result.final_state[k]);
    some_unstable = some_unstable || r.status == CaseStatus::Unstable;
  }
  EXPECT_TRUE(some_unstable);  // kb 1.8 at 7 m/s spins out: the verdict columns are exercised
}

TEST(Sweep, TheTableIsIdenticalWhateverTheThreadCountAndTheSplit) {
  const auto dir = test_dir();
  const auto plan = plan_sweep(study(dir, "parameters:\n  - {path: drive.cletrac.brake_factor, from: 1.2, to: 1.8, count: 4}\n"
                                          "  - {path: initial.speed_mps, values: [3, 5.5, 7, -5000]}\n"));
  const auto one = sweep_csv(plan, run_sweep(plan, 1));
  EXPECT_EQ(sweep_csv(plan, run_sweep(plan, 2)), one);
  EXPECT_EQ(sweep_csv(plan, run_sweep(plan, 5)), one);
  // Two "ranks" (strided halves), each one's results packed as bytes, unpacked and merged by index.
  std::vector<CaseResult> merged(plan.cases.size());
  std::string last_packing;
  for (std::size_t rank = 0; rank < 2; ++rank) {
    std::vector<std::size_t> mine;
    for (std::size_t i = rank; i < plan.cases.size(); i += 2) mine.push_back(i);
    last_packing = pack_results(run_cases(plan, mine, 1));
    for (auto& back : unpack_results(last_packing)) merged[back.index] = std::move(back);
  }
  EXPECT_EQ(sweep_csv(plan, merged), one);
  // Bytes that are not a whole packing are an error, never a crash or a partial table.
  for (std::size_t cut : {std::size_t{0}, std::size_t{5}, last_packing.size() / 2, last_packing.size() - 1})
    EXPECT_THROW(unpack_results(std::string_view(last_packing).substr(0, cut)), std::runtime_error) << cut;
  EXPECT_THROW(unpack_results(last_packing + "x"), std::runtime_error);
  std::string huge = last_packing;
  huge.replace(0, 8, std::string(8, '\xff'));  // a case count beyond the data
  EXPECT_THROW(unpack_results(huge), std::runtime_error);
  // The header names the inputs and the columns sweep_columns describes.
  const auto header = one.substr(0, one.find('\n'));
  EXPECT_EQ(header.rfind("case,drive.cletrac.brake_factor,initial.speed_mps,status,message,", 0), 0u) << header;
  EXPECT_EQ(std::count(header.begin(), header.end(), ',') + 1,
            static_cast<long>(sweep_columns(plan, run_sweep(plan, 1)).size()));
}

TEST(Sweep, RideModelWithSoilParameters) {
  const auto dir = test_dir();
  const auto f = write(dir, "ride.yaml",
                       "scenario: " + kScenarios + "ride_grade_e_sandy_loam_60kmh.yaml\n"
                       "set: [\"duration_s=1\", \"drive.ramp_time_s=0.5\"]\nsampling: lhs\nlhs: {cases: 2, seed: 3}\n"
                       "parameters:\n  - {path: soil.cohesion_Pa, from: 500, to: 5000}\n");
  const auto plan = plan_sweep(f);
  EXPECT_EQ(plan.model->name, "ride");
  EXPECT_EQ(plan.parameter_rows.at(0).unit, "Pa");
  const auto r = run_sweep(plan, 2);
  ASSERT_EQ(r.size(), 2u);
  for (const auto& c : r) {
    EXPECT_EQ(c.status, CaseStatus::Completed) << c.message;
    ASSERT_FALSE(c.summary.empty());
  }
  EXPECT_NE(r[0].summary[0].value, r[1].summary[0].value);  // the soil changes the ride
}

// ---------------------------------------------------------------- the parsed-file cache

TEST(FileCache, ParsesOnceWhileAScopeLivesAndNoticesAnEditedFile) {
  const auto dir = test_dir();
  const auto f = write(dir, "v.yaml", "mass_kg: 5000\n");
  {
    const io::CacheScope scope;
    EXPECT_EQ(io::load_yaml_file<Mass>(f).mass_kg, 5000.0);
    EXPECT_EQ(io::load_yaml_file<Mass>(f, {"mass_kg=7000"}).mass_kg, 7000.0);  // overrides apply to a copy
    EXPECT_EQ(io::load_yaml_file<Mass>(f).mass_kg, 5000.0);
    std::ofstream(f) << "mass_kg: 12345\n";  // another size: read again
    EXPECT_EQ(io::load_yaml_file<Mass>(f).mass_kg, 12345.0);
    std::ofstream(f) << "mass_kg: -1\n";
    EXPECT_THROW(io::load_yaml_file<Mass>(f), ConfigError);
  }
  std::ofstream(f) << "mass_kg: 1\n";
  EXPECT_EQ(io::load_yaml_file<Mass>(f).mass_kg, 1.0);  // no scope: no cache
}

TEST(FileCache, SharedStationaryCirclesEqualTheOnesSolvedAlone) {
  const auto calibration = [](const std::vector<std::string>& overrides) {  // the circle, not kb * Mbs
    auto c = dynamics::prepare_run(kBrakeTurn, overrides).calibration;
    std::erase_if(c, [](const auto& kv) { return kv.first == "brake_torque_applied_Nm"; });
    return c;
  };
  const std::vector<std::string> low = {"load_transfer=quasi_static", "vehicle.cog.height_m=0.6"};
  const std::vector<std::string> high = {"load_transfer=quasi_static", "vehicle.cog.height_m=0.9"};
  const auto alone_low = calibration(low), alone_high = calibration(high);
  ASSERT_NE(alone_low, alone_high);  // the CoG height moves the circle (quasi-static load transfer)
  const io::CacheScope scope;
  auto kb = low;
  kb.push_back("drive.cletrac.brake_factor=1.8");  // not an input of the circle: shared
  kb.push_back("initial.speed_mps=6");
  EXPECT_EQ(calibration(low), alone_low);
  EXPECT_EQ(calibration(kb), alone_low);
  EXPECT_EQ(calibration(high), alone_high);  // a different vehicle is not mistaken for the cached one
  auto mu = low;
  mu.push_back("terrain.friction_coefficient=0.6");
  EXPECT_NE(calibration(mu), alone_low);
}
