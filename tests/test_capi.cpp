// The C interface (include/trackdyn/trackdyn.h, libtrackdyn_c): force elements give the C++ contact
// models' numbers bit for bit, models give simulate()'s outputs at the same instants, bad input is a
// status with a message naming file and field, and two models run on two threads at once.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "trackdyn/trackdyn.h"
#include "trackdyn/analysis/run.hpp"
#include "trackdyn/contact/contact_model.hpp"
#include "trackdyn/io/files.hpp"
#include "trackdyn/scenarios/planar_scenario.hpp"
#include "trackdyn/scenarios/registry.hpp"

using namespace trackdyn;

namespace {
const std::string kScenarios = TRACKDYN_EXAMPLES_DIR "/scenarios/";

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::string contact_yaml(const std::string& contact, const std::string& vehicle = "gerbert_olsson_1982",
                         const std::string& terrain = "gerbert_olsson_1982") {
  return "vehicle: ../vehicles/" + vehicle + ".yaml\nterrain: ../terrain/" + terrain + ".yaml\ncontact: " + contact + "\n";
}

td_contact* make_contact(const std::string& yaml) {
  td_contact* c = nullptr;
  char error[512];
  const td_status s = td_contact_create(yaml.c_str(), "<contact>", kScenarios.c_str(), &c, error, sizeof error);
  EXPECT_EQ(s, TD_OK) << error;
  return c;
}

struct Case {
  contact::TrackKinematics k;
  contact::TrackLoad load;
};

std::vector<Case> random_cases(int n) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> v(-6.0, 6.0), w(-1.5, 1.5), g(0.0, 1e5), xc(-0.3, 0.3), f(-2e4, 2e4);
  std::vector<Case> out;
  for (int i = 0; i < n; ++i) out.push_back({{v(rng), 0.2 * v(rng), w(rng), v(rng)}, {g(rng), xc(rng), f(rng)}});
  out.push_back({{4.0, 0.0, 0.0, 4.0}, {5e4, 0.0, 0.0}});  // pure rolling: the regularised band
  return out;
}

td_track_kinematics c_of(const contact::TrackKinematics& k) { return {k.vx_mps, k.vy_mps, k.yaw_rate_radps, k.belt_speed_mps}; }
td_track_load c_of(const contact::TrackLoad& l) { return {l.normal_load_N, l.load_centre_x_m, l.tension_force_N}; }
}  // namespace

TEST(CApi, TrackModuleForceElementGivesTheCppForcesBitForBit) {
  td_contact* c = make_contact(contact_yaml("{model: track_module}"));
  ASSERT_NE(c, nullptr);
  const char* name = nullptr;
  ASSERT_EQ(td_contact_name(c, &name), TD_OK);
  EXPECT_STREQ(name, "track_module");
  size_t n = 99;
  ASSERT_EQ(td_contact_state_count(c, &n), TD_OK);
  EXPECT_EQ(n, 0u);
  // The C++ reference: the track module's own function on the same vehicle and terrain.
  const auto p = contact::make_track_module_params(load_vehicle(kScenarios + "../vehicles/gerbert_olsson_1982.yaml"),
                                                   load_terrain(kScenarios + "../terrain/gerbert_olsson_1982.yaml"));
  int regularised = 0;
  for (const auto& cs : random_cases(2000)) {
    const contact::TrackForces ref = contact::evaluate(p, cs.k, cs.load);
    const td_track_kinematics k = c_of(cs.k);
    const td_track_load l = c_of(cs.load);
    td_track_forces f{};
    ASSERT_EQ(td_contact_evaluate(c, &k, &l, nullptr, nullptr, 0, &f), TD_OK) << td_contact_last_error(c);
    ASSERT_TRUE(same_bits(f.longitudinal_N, ref.longitudinal_N));
    ASSERT_TRUE(same_bits(f.lateral_N, ref.lateral_N));
    ASSERT_TRUE(same_bits(f.moment_Nm, ref.moment_Nm));
    ASSERT_TRUE(same_bits(f.drive_torque_Nm, ref.drive_torque_Nm));
    ASSERT_EQ(f.regularised_wheels, ref.regularised_wheels);
    ASSERT_EQ(f.load_status, static_cast<int>(ref.load_status));
    regularised += f.regularised_wheels;
  }
  EXPECT_GT(regularised, 0);  // the cases reach the regularised band too
  td_contact_free(c);
}

TEST(CApi, StatefulForceElementsGiveTheCppForcesAndDerivativesBitForBit) {
  for (const std::string& yaml :
       {contact_yaml("{model: bristle, bristle: {stiffness_per_m: 1000}}"),
        contact_yaml("{model: shear_cells, shear_cells: {shear_modulus_m: 0.02, cells_along: 4, cells_across: 2}}", "m113",
                     "m113_hard_ground")}) {
    SCOPED_TRACE(yaml);
    td_contact* c = make_contact(yaml);
    ASSERT_NE(c, nullptr);
    const auto ref = dynamics::load_contact_element(io::Document::in_memory(yaml, "<contact>", kScenarios));
    size_t n = 0;
    ASSERT_EQ(td_contact_state_count(c, &n), TD_OK);
    ASSERT_EQ(n, ref->state_size());
    ASSERT_GT(n, 0u);
    const char* state_name = nullptr;
    ASSERT_EQ(td_contact_state_variable(c, 0, &state_name, nullptr), TD_OK);
    EXPECT_EQ(state_name, ref->state_variables()[0].name);
    std::vector<double> x(n), x_ref(n), dx(n), dx_ref(n);
    ASSERT_EQ(td_contact_initial_state(c, x.data(), n), TD_OK);
    ref->initial_state(x_ref);
    EXPECT_EQ(x, x_ref);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> z(-0.01, 0.01);
    for (const auto& cs : random_cases(300)) {
      for (auto& xi : x) xi = z(rng);
      const contact::TrackForces f_ref = ref->evaluate(cs.k, cs.load, x, dx_ref);
      const td_track_kinematics k = c_of(cs.k);
      const td_track_load l = c_of(cs.load);
      td_track_forces f{};
      ASSERT_EQ(td_contact_evaluate(c, &k, &l, x.data(), dx.data(), n, &f), TD_OK) << td_contact_last_error(c);
      ASSERT_TRUE(same_bits(f.longitudinal_N, f_ref.longitudinal_N));
      ASSERT_TRUE(same_bits(f.lateral_N, f_ref.lateral_N));
      ASSERT_TRUE(same_bits(f.moment_Nm, f_ref.moment_Nm));
      for (std::size_t i = 0; i < n; ++i) ASSERT_TRUE(same_bits(dx[i], dx_ref[i])) << i;
    }
    // the wrong number of states is refused
    const td_track_kinematics k{1, 0, 0, 1};
    const td_track_load l{1e4, 0, 0};
    td_track_forces f{};
    EXPECT_EQ(td_contact_evaluate(c, &k, &l, x.data(), dx.data(), n - 1, &f), TD_BAD_INPUT);
    EXPECT_NE(std::string(td_contact_last_error(c)).find("n_states"), std::string::npos) << td_contact_last_error(c);
    td_contact_free(c);
  }
}

TEST(CApi, ForceElementBadInputIsAStatusNamingTheFileAndField) {
  char error[512];
  td_contact* c = reinterpret_cast<td_contact*>(1);
  // a missing vehicle file: the document and its field
  EXPECT_EQ(td_contact_create("vehicle: nowhere.yaml\nterrain: ../terrain/gerbert_olsson_1982.yaml\n", "<contact>",
                              kScenarios.c_str(), &c, error, sizeof error),
            TD_BAD_INPUT);
  EXPECT_EQ(c, nullptr);
  EXPECT_NE(std::string(error).find("<contact>"), std::string::npos) << error;
  EXPECT_NE(std::string(error).find("vehicle"), std::string::npos) << error;
  EXPECT_NE(std::string(error).find("nowhere.yaml"), std::string::npos) << error;
  // a bad field of the contact group
  EXPECT_EQ(td_contact_create(contact_yaml("{model: bristle, bristle: {stiffness_per_m: -3}}").c_str(), "<contact>",
                              kScenarios.c_str(), &c, error, sizeof error),
            TD_BAD_INPUT);
  EXPECT_NE(std::string(error).find("contact.bristle.stiffness_per_m"), std::string::npos) << error;
  // an unknown model
  EXPECT_EQ(td_contact_create(contact_yaml("{model: tyre}").c_str(), nullptr, kScenarios.c_str(), &c, error, sizeof error),
            TD_BAD_INPUT);
  EXPECT_NE(std::string(error).find("contact.model"), std::string::npos) << error;
  // a message longer than the buffer is cut, and NUL-terminated
  char tiny[8];
  EXPECT_EQ(td_contact_create("vehicle: [", nullptr, nullptr, &c, tiny, sizeof tiny), TD_BAD_INPUT);
  EXPECT_EQ(std::strlen(tiny), 7u);
  // NaN kinematics
  td_contact* ok = make_contact(contact_yaml("{model: track_module}"));
  ASSERT_NE(ok, nullptr);
  const td_track_kinematics k{std::nan(""), 0, 0, 1};
  const td_track_load l{1e4, 0, 0};
  td_track_forces f{};
  EXPECT_EQ(td_contact_evaluate(ok, &k, &l, nullptr, nullptr, 0, &f), TD_BAD_INPUT);
  EXPECT_NE(std::string(td_contact_last_error(ok)).find("kinematics.vx_mps"), std::string::npos);
  EXPECT_EQ(td_contact_evaluate(ok, &k, nullptr, nullptr, nullptr, 0, &f), TD_BAD_INPUT);
  EXPECT_EQ(td_contact_evaluate(nullptr, &k, &l, nullptr, nullptr, 0, &f), TD_BAD_INPUT);
  td_contact_free(ok);
  td_contact_free(nullptr);
}

namespace {
// simulate()'s outputs on its output grid (events and the end are samples too; only grid instants kept).
struct GridRun {
  std::vector<double> t;
  std::vector<std::vector<double>> y;
  sim::SimulationResult result;
};

GridRun reference(const std::string& file, const std::vector<std::string>& overrides) {
  const auto prep = analysis::prepare_scenario(file, overrides);
  GridRun g;
  const double dt = prep.setup.output_interval_s;
  g.result = sim::simulate(*prep.model, prep.options(), [&](const sim::Sample& s) {
    const double k = std::round(s.t / dt);
    if (std::abs(s.t - k * dt) > 1e-12 * (1.0 + s.t) || (!g.t.empty() && s.t == g.t.back())) return;
    g.t.push_back(s.t);
    g.y.emplace_back(s.y.begin(), s.y.end());
  });
  return g;
}

td_model* open_model(const std::string& file, const std::vector<std::string>& overrides) {
  std::vector<const char*> o;
  for (const auto& s : overrides) o.push_back(s.c_str());
  td_model* m = nullptr;
  char error[512];
  EXPECT_EQ(td_model_create_from_file(file.c_str(), o.data(), o.size(), &m, error, sizeof error), TD_OK) << error;
  return m;
}

// Steps `m` to each grid time and returns the largest relative difference to `ref`'s outputs there.
double worst_difference(td_model* m, const GridRun& ref) {
  size_t ny = 0;
  EXPECT_EQ(td_model_variable_count(m, TD_OUTPUT, &ny), TD_OK);
  std::vector<double> y(ny);
  double worst = 0.0;
  for (std::size_t i = 0; i < ref.t.size(); ++i) {
    if (ref.t[i] > 0.0) {
      EXPECT_EQ(td_model_advance_to(m, ref.t[i]), TD_OK) << td_model_last_error(m);
    }
    EXPECT_EQ(td_model_outputs(m, y.data(), y.size()), TD_OK);
    for (std::size_t j = 0; j < ny; ++j) {
      const double a = ref.y[i][j], b = y[j];
      if (std::isnan(a) || std::isnan(b)) {
        EXPECT_EQ(std::isnan(a), std::isnan(b)) << "output " << j << " at t = " << ref.t[i];
        continue;
      }
      worst = std::max(worst, std::abs(a - b) / (1.0 + std::abs(a)));
    }
  }
  return worst;
}
}  // namespace

TEST(CApi, ModelGivesSimulateOutputsAtTheSameInstants) {
  struct Run {
    std::string file;
    std::vector<std::string> overrides;
  };
  for (const Run& r : {Run{kScenarios + "brake_turn_kb1.4.yaml", {}}, Run{kScenarios + "m113_steady_turn.yaml", {"duration_s=4"}}}) {
    SCOPED_TRACE(r.file);
    const GridRun ref = reference(r.file, r.overrides);
    ASSERT_GT(ref.t.size(), 50u);
    td_model* m = open_model(r.file, r.overrides);
    ASSERT_NE(m, nullptr);
    EXPECT_LE(worst_difference(m, ref), 1e-12);
    size_t ne = 0;
    ASSERT_EQ(td_model_event_count(m, &ne), TD_OK);
    ASSERT_EQ(ne, ref.result.events.size());
    for (size_t e = 0; e < ne; ++e) {
      double t = 0;
      const char* what = nullptr;
      ASSERT_EQ(td_model_event(m, e, &t, &what), TD_OK);
      EXPECT_NEAR(t, ref.result.events[e].t, 1e-12);
      EXPECT_EQ(what, ref.result.events[e].what);
    }
    td_verdict v{};
    ASSERT_EQ(td_model_verdict(m, &v), TD_OK);
    EXPECT_EQ(v.unstable != 0, ref.result.verdict.unstable);
    EXPECT_EQ(v.indicator, ref.result.verdict.indicator);
    EXPECT_NEAR(v.indicator_max, ref.result.verdict.indicator_max, 1e-12 * (1 + std::abs(v.indicator_max)));
    // reset: the same run again, bit for bit
    ASSERT_EQ(td_model_reset(m), TD_OK);
    double t0 = -1;
    ASSERT_EQ(td_model_time(m, &t0), TD_OK);
    EXPECT_EQ(t0, 0.0);
    EXPECT_LE(worst_difference(m, ref), 1e-12);
    td_model_free(m);
  }
}

TEST(CApi, ModelVariablesInputsAndMisuse) {
  td_model* m = open_model(kScenarios + "brake_turn_kb1.4.yaml", {});
  ASSERT_NE(m, nullptr);
  size_t nu = 0, ny = 0, nx = 0;
  ASSERT_EQ(td_model_variable_count(m, TD_INPUT, &nu), TD_OK);
  ASSERT_EQ(td_model_variable_count(m, TD_OUTPUT, &ny), TD_OK);
  ASSERT_EQ(td_model_variable_count(m, TD_STATE, &nx), TD_OK);
  EXPECT_EQ(nu, 2u);
  EXPECT_GT(ny, 20u);
  const char *name = nullptr, *unit = nullptr;
  ASSERT_EQ(td_model_variable(m, TD_INPUT, 0, &name, &unit, nullptr), TD_OK);
  EXPECT_STREQ(name, "engine_torque_Nm");
  EXPECT_STREQ(unit, "N m");
  size_t k = 0;
  ASSERT_EQ(td_model_find(m, TD_OUTPUT, "yaw_rate_radps", &k), TD_OK);
  ASSERT_EQ(td_model_variable(m, TD_OUTPUT, k, nullptr, &unit, nullptr), TD_OK);
  EXPECT_STREQ(unit, "rad/s");
  EXPECT_EQ(td_model_find(m, TD_INPUT, "throttle", &k), TD_BAD_INPUT);
  EXPECT_NE(std::string(td_model_last_error(m)).find("engine_torque_Nm, brake_torque_Nm"), std::string::npos)
      << td_model_last_error(m);
  EXPECT_EQ(td_model_variable(m, TD_STATE, nx, &name, nullptr, nullptr), TD_BAD_INPUT);
  // NaN, infinite and out-of-range inputs are refused; clearing goes back to the schedule
  EXPECT_EQ(td_model_set_input_by_name(m, "engine_torque_Nm", std::nan("")), TD_BAD_INPUT);
  EXPECT_NE(std::string(td_model_last_error(m)).find("engine_torque_Nm"), std::string::npos);
  EXPECT_EQ(td_model_set_input(m, 1, -1.0), TD_BAD_INPUT);
  EXPECT_EQ(td_model_set_input(m, 2, 1.0), TD_BAD_INPUT);
  // Without the brake the vehicle runs straight; with it it turns.
  ASSERT_EQ(td_model_set_input_by_name(m, "brake_torque_Nm", 0.0), TD_OK);
  ASSERT_EQ(td_model_advance_to(m, 2.0), TD_OK);
  double r = 1;
  ASSERT_EQ(td_model_output_by_name(m, "yaw_rate_radps", &r), TD_OK);
  EXPECT_LT(std::abs(r), 1e-9);
  ASSERT_EQ(td_model_clear_input(m, 1), TD_OK);
  ASSERT_EQ(td_model_advance_to(m, 6.0), TD_OK);
  ASSERT_EQ(td_model_output_by_name(m, "yaw_rate_radps", &r), TD_OK);
  EXPECT_GT(r, 0.5);
  const char* mode = nullptr;
  ASSERT_EQ(td_model_mode(m, &mode), TD_OK);
  EXPECT_STREQ(mode, "brake_locked");
  // time never goes backwards
  EXPECT_EQ(td_model_advance_to(m, 5.0), TD_BAD_INPUT);
  EXPECT_NE(std::string(td_model_last_error(m)).find("t_end_s"), std::string::npos);
  EXPECT_EQ(td_model_advance_to(m, std::nan("")), TD_BAD_INPUT);
  std::vector<double> small(3);
  EXPECT_EQ(td_model_outputs(m, small.data(), small.size()), TD_BAD_INPUT);
  EXPECT_EQ(td_model_outputs(m, nullptr, ny), TD_BAD_INPUT);
  td_model_free(m);
}

TEST(CApi, ModelBadInputAndTerminalVerdictAreStatuses) {
  char error[512];
  td_model* m = reinterpret_cast<td_model*>(1);
  EXPECT_EQ(td_model_create_from_file("no/such/scenario.yaml", nullptr, 0, &m, error, sizeof error), TD_BAD_INPUT);
  EXPECT_EQ(m, nullptr);
  EXPECT_NE(std::string(error).find("no/such/scenario.yaml"), std::string::npos) << error;
  const char* bad[] = {"drive.cletrac.brake_factor=-1"};
  EXPECT_EQ(td_model_create_from_file((kScenarios + "brake_turn_kb1.4.yaml").c_str(), bad, 1, &m, error, sizeof error),
            TD_BAD_INPUT);
  EXPECT_NE(std::string(error).find("drive.cletrac.brake_factor"), std::string::npos) << error;
  EXPECT_NE(std::string(error).find("brake_turn_kb1.4.yaml"), std::string::npos) << error;
  EXPECT_EQ(td_model_create_from_text("name: x\nvehicle: ../vehicles/gerbert_olsson_1982.yaml\n", "<mine>",
                                      kScenarios.c_str(), nullptr, 0, &m, error, sizeof error),
            TD_BAD_INPUT);
  EXPECT_NE(std::string(error).find("<mine>"), std::string::npos) << error;
  EXPECT_EQ(td_model_create_from_file(nullptr, nullptr, 0, &m, error, sizeof error), TD_BAD_INPUT);
  EXPECT_EQ(td_model_advance_to(nullptr, 1.0), TD_BAD_INPUT);

  // A high CoG in a tightening turn tips over: advance_to says TD_ENDED, then and at every later call.
  const char* high[] = {"vehicle.cog.height_m=1.2"};
  ASSERT_EQ(td_model_create_from_file(TRACKDYN_TEST_DATA_DIR "/tip_over_turn.yaml", high, 1, &m, error, sizeof error), TD_OK)
      << error;
  td_status s = TD_OK;
  double t = 0;
  for (int k = 1; k <= 200 && s == TD_OK; ++k) s = td_model_advance_to(m, 0.1 * k);
  ASSERT_EQ(s, TD_ENDED) << td_model_last_error(m);
  EXPECT_NE(std::string(td_model_last_error(m)).find("tips over"), std::string::npos) << td_model_last_error(m);
  ASSERT_EQ(td_model_time(m, &t), TD_OK);
  EXPECT_LT(t, 19.0);
  EXPECT_EQ(td_model_advance_to(m, 20.0), TD_ENDED);
  td_verdict v{};
  ASSERT_EQ(td_model_verdict(m, &v), TD_OK);
  EXPECT_EQ(v.terminal, 1);
  EXPECT_EQ(v.unstable, 1);
  td_model_free(m);
}

TEST(CApi, TwoModelsOnTwoThreadsGiveTheirSingleThreadResults) {
  // Under the sanitizer build this runs with ASan/UBSan: two handles used at once share nothing mutable.
  const std::vector<std::pair<std::string, std::vector<std::string>>> runs = {
      {kScenarios + "brake_turn_kb1.3.yaml", {"duration_s=3"}}, {kScenarios + "m113_steady_turn.yaml", {"duration_s=2"}}};
  auto final_outputs = [](const std::string& file, const std::vector<std::string>& overrides) {
    std::vector<double> y;
    td_model* m = open_model(file, overrides);
    if (!m) return y;
    double end = 0;
    td_model_duration(m, &end);
    for (int k = 1; k <= 100; ++k)
      if (td_model_advance_to(m, end * k / 100.0) != TD_OK) break;
    size_t ny = 0;
    td_model_variable_count(m, TD_OUTPUT, &ny);
    y.resize(ny);
    td_model_outputs(m, y.data(), ny);
    td_model_free(m);
    return y;
  };
  std::vector<std::vector<double>> alone, together(runs.size());
  for (const auto& [f, o] : runs) alone.push_back(final_outputs(f, o));
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < runs.size(); ++i)
    threads.emplace_back([&, i] { together[i] = final_outputs(runs[i].first, runs[i].second); });
  for (auto& th : threads) th.join();
  for (std::size_t i = 0; i < runs.size(); ++i) {
    ASSERT_FALSE(alone[i].empty());
    ASSERT_EQ(alone[i].size(), together[i].size());
    for (std::size_t j = 0; j < alone[i].size(); ++j)
      EXPECT_TRUE(same_bits(alone[i][j], together[i][j]) || (std::isnan(alone[i][j]) && std::isnan(together[i][j])))
          << i << " " << j;
  }
}
