// Input hygiene and plausibility (issue 7): every hostile input ends in a value, a warning or a
// ConfigError naming the file and the full dotted field.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "cli_common.hpp"
#include "trackdyn/core/terrain.hpp"
#include "trackdyn/core/vehicle.hpp"
#include "trackdyn/driveline/drive.hpp"
#include "trackdyn/scenarios/planar_scenario.hpp"
#include "trackdyn/io/yaml.hpp"
#include "trackdyn/models/steady/skid_steer.hpp"
#include "trackdyn/io/files.hpp"
#include "trackdyn/scenarios/ride_scenario.hpp"
#include "trackdyn/terrain/soil.hpp"

using namespace trackdyn;
namespace fs = std::filesystem;

namespace {
std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}
const std::string kCvrt = TRACKDYN_EXAMPLES_DIR "/vehicles/cvrt.yaml";

// Reads `text` as T and returns the ConfigError (fails the test when there is none).
template <class T>
ConfigError read_error(const std::string& text, const std::string& label = "in.yaml") {
  try {
    T v{};
    io::YamlReader::from_string(text, label).read(v);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError for:\n" << text;
  return ConfigError({}, {}, {});
}

// Restores the process-wide load policy after a test changes it.
struct PolicyGuard {
  io::LoadPolicy saved = io::load_policy();
  ~PolicyGuard() { io::load_policy() = saved; }
};
}  // namespace

TEST(Hardening, DuplicateKeysNameBothLines) {
  const auto e = read_error<Vehicle>(slurp(kCvrt) + "mass_kg: 9000\n", "cvrt.yaml");
  EXPECT_EQ(e.file(), "cvrt.yaml");
  EXPECT_EQ(e.field(), "mass_kg");
  EXPECT_NE(e.problem().find("line 8"), std::string::npos) << e.what();   // mass_kg: 8074 in the example
  EXPECT_NE(e.problem().find("line 26"), std::string::npos) << e.what();  // the appended one
  const auto nested = read_error<Vehicle>("mass_kg: 1\ntrack:\n  gauge_m: 1\n  gauge_m: 2\n");
  EXPECT_EQ(nested.field(), "track.gauge_m");
  EXPECT_NE(nested.problem().find("line 3 and again on line 4"), std::string::npos) << nested.what();
}

// A few lines of aliases of aliases (9^10 values once expanded, a "billion laughs") end in a
// ConfigError at once instead of a walk that would take hours; a small alias still works.
TEST(Hardening, AliasBombIsRefusedQuickly) {
  std::string bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x]\n";
  for (int level = 1; level <= 10; ++level) {
    const std::string name = std::to_string(level), prev = std::to_string(level - 1);
    bomb.append("a").append(name).append(": &a").append(name).append(" [");
    for (int k = 0; k < 9; ++k) bomb.append(k ? ", *a" : "*a").append(prev);
    bomb.append("]\n");
  }
  const auto t0 = std::chrono::steady_clock::now();
  const auto e = read_error<Vehicle>(bomb, "bomb.yaml");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(e.file(), "bomb.yaml");
  EXPECT_NE(e.problem().find("expands to more than 1000000 values"), std::string::npos) << e.what();
  EXPECT_LT(seconds, 20.0);  // a guard against the exponential walk (~0.2 s here; ~9^10 node visits without the count)
  Vehicle v;
  io::YamlReader::from_string(replaced(slurp(kCvrt), "x_m: 0.0\n  y_m: 0.0", "x_m: &zero 0.0\n  y_m: *zero"), "alias.yaml")
      .read(v);
  EXPECT_EQ(v.cog.y_m, 0.0);
}

TEST(Hardening, SecondDocumentIsRejected) {
  const auto e = read_error<Vehicle>(slurp(kCvrt) + "---\nmass_kg: 1\n");
  EXPECT_NE(e.problem().find("second YAML document"), std::string::npos) << e.what();
  EXPECT_NE(e.problem().find("starts on line 26"), std::string::npos) << e.what();
}

TEST(Hardening, UnterminatedQuoteIsASyntaxErrorWithItsPosition) {
  const auto e = read_error<Vehicle>(replaced(slurp(kCvrt), "name: CVR(T)", "name: \"CVR(T)"), "cvrt.yaml");
  EXPECT_EQ(e.file(), "cvrt.yaml");
  EXPECT_NE(e.problem().find("unterminated quoted string"), std::string::npos) << e.what();
  EXPECT_NE(e.problem().find("line 2, column 7"), std::string::npos) << e.what();
  EXPECT_EQ(e.problem().find("missing required field"), std::string::npos);
  // Properly closed quotes, escaped quotes and '' inside single quotes are fine.
  Vehicle v;
  io::YamlReader::from_string(replaced(slurp(kCvrt), "name: CVR(T)", "name: 'CVR''s \"T\"'"), "ok.yaml").read(v);
  EXPECT_EQ(v.name, "CVR's \"T\"");
  io::YamlReader::from_string(replaced(slurp(kCvrt), "name: CVR(T)", "name: \"a \\\" b\""), "ok.yaml").read(v);
  EXPECT_EQ(v.name, "a \" b");
}

TEST(Hardening, UnreadablePathsAreConfigErrorsNamingTheReferrer) {
  const fs::path dir = fs::temp_directory_path() / "trackdyn_hardening_dir";
  fs::create_directories(dir);
  try {
    (void)load_vehicle(dir.string());
    FAIL();
  } catch (const io::UnreadableFile& e) {
    EXPECT_EQ(e.file(), dir.string());
    EXPECT_NE(e.problem().find("is a directory"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)load_vehicle((dir / "none.yaml").string()), io::UnreadableFile);
  try {
    (void)io::referenced("scenario.yaml", "vehicle", [&] { return load_vehicle((dir / "none.yaml").string()); });
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "scenario.yaml");
    EXPECT_EQ(e.field(), "vehicle");
    EXPECT_NE(e.problem().find("none.yaml"), std::string::npos) << e.what();
    EXPECT_NE(e.problem().find("no such file"), std::string::npos) << e.what();
  }
  // Errors inside the referenced file keep naming that file.
  try {
    (void)io::referenced("scenario.yaml", "vehicle",
                         [] { return load_vehicle(TRACKDYN_TEST_DATA_DIR "/vehicle_negative_length.yaml"); });
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(e.file().find("vehicle_negative_length.yaml"), std::string::npos) << e.what();
    EXPECT_EQ(e.field(), "track.contact_length_m");
  }
  fs::remove_all(dir);
}

TEST(Hardening, FilesAboveTheSizeLimitAreRefusedUnread) {
  PolicyGuard guard;
  EXPECT_EQ(io::load_policy().max_file_bytes, std::size_t{1} << 20);
  io::load_policy().max_file_bytes = 100;
  try {
    (void)load_vehicle(kCvrt);
    FAIL();
  } catch (const io::UnreadableFile& e) {
    EXPECT_NE(e.problem().find("above the size limit of 100 bytes"), std::string::npos) << e.what();
  }
  EXPECT_THROW(io::YamlReader::from_string(std::string(101, '#'), "big.yaml"), io::UnreadableFile);
}

TEST(Hardening, ImplausibleValuesWarnWithFileFieldValueAndRange) {
  PolicyGuard guard;
  std::vector<schema::Warning> seen;
  io::load_policy().on_warning = [&](const schema::Warning& w) { seen.push_back(w); };
  Vehicle v;
  auto reader = io::YamlReader::from_string(replaced(slurp(kCvrt), "gauge_m: 1.716", "gauge_m: 1716"), "mm.yaml");
  reader.read(v);  // valid (> 0), so it loads
  EXPECT_EQ(v.track.gauge_m, 1716.0);
  ASSERT_EQ(reader.warnings().size(), 1u);
  const auto& w = reader.warnings().front();
  EXPECT_EQ(w.file, "mm.yaml");
  EXPECT_EQ(w.field, "track.gauge_m");
  EXPECT_NE(w.message.find("1716 m"), std::string::npos) << w.text();
  EXPECT_NE(w.message.find("[0.3, 6] m"), std::string::npos) << w.text();
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen.front().text(), w.text());
  // --strict: the same value is an error.
  io::load_policy().strict = true;
  const auto e = read_error<Vehicle>(replaced(slurp(kCvrt), "gauge_m: 1.716", "gauge_m: 1716"), "mm.yaml");
  EXPECT_EQ(e.field(), "track.gauge_m");
  EXPECT_NE(e.problem().find("--strict"), std::string::npos);
}

TEST(Hardening, ImplausibleOverridesWarnAsFileValuesDoOncePerBatch) {
  PolicyGuard guard;
  std::vector<schema::Warning> seen;
  io::load_policy().on_warning = [&](const schema::Warning& w) { seen.push_back(w); };
  const auto load = [](const std::string& value, std::vector<schema::Warning>* w = nullptr) {
    auto reader = io::YamlReader::from_string(slurp(kCvrt), "cvrt.yaml");
    return io::load_yaml<Vehicle>(reader, {"track.gauge_m=" + value}, w);
  };
  std::vector<schema::Warning> collected;
  EXPECT_EQ(load("1716", &collected).track.gauge_m, 1716.0);  // valid (> 0): it loads, with a warning
  ASSERT_EQ(collected.size(), 1u);
  EXPECT_EQ(collected.front().file, "cvrt.yaml (--set)");
  EXPECT_EQ(collected.front().field, "track.gauge_m");
  EXPECT_NE(collected.front().message.find("1716 m"), std::string::npos) << collected.front().text();
  EXPECT_NE(collected.front().message.find("[0.3, 6] m"), std::string::npos) << collected.front().text();
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen.front().text(), collected.front().text());
  (void)load("1.7");  // plausible: nothing
  EXPECT_EQ(seen.size(), 1u);
  (void)load("1716");  // no batch running: every run is told
  EXPECT_EQ(seen.size(), 2u);
  {
    const io::CacheScope batch;  // a sweep's cases: told once per file and field
    (void)load("1716");
    (void)load("2000");
    EXPECT_EQ(seen.size(), 3u);
  }
  // An integer field is checked too.
  {
    auto reader = io::YamlReader::from_string(slurp(kCvrt), "cvrt.yaml");
    collected.clear();
    EXPECT_EQ(io::load_yaml<Vehicle>(reader, {"track.road_wheels.count=20"}, &collected).track.road_wheels.count, 20);
    ASSERT_EQ(collected.size(), 1u);
    EXPECT_EQ(collected.front().field, "track.road_wheels.count");
  }
  // --strict: the same override is an error naming the file and field.
  io::load_policy().strict = true;
  try {
    (void)load("1716");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "cvrt.yaml (--set)");
    EXPECT_EQ(e.field(), "track.gauge_m");
    EXPECT_NE(e.problem().find("--strict"), std::string::npos);
  }
}

TEST(Hardening, BundledExamplesLoadWithoutWarnings) {
  for (const auto& entry : fs::recursive_directory_iterator(TRACKDYN_EXAMPLES_DIR)) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string p = entry.path().string();
    const std::string kind = entry.path().parent_path().filename().string();
    std::vector<schema::Warning> w;
    std::ifstream in(p);
    std::stringstream buf;
    buf << in.rdbuf();
    const std::string text = buf.str();
    const bool ride = text.find("model: ride") != std::string::npos;
    const bool half = text.find("half_vehicle_mass_kg:") != std::string::npos;  // the older half-vehicle format
    if (kind == "vehicles" && half) (void)io::load_yaml_file<soft::RideVehicle>(p, {}, &w);
    else if (kind == "vehicles") (void)io::load_yaml_file<Vehicle>(p, {}, &w);
    else if (kind == "terrain") (void)io::load_yaml_file<Terrain>(p, {}, &w);
    else if (kind == "soils") (void)io::load_yaml_file<soft::Soil>(p, {}, &w);
    else if (kind == "drives") (void)io::load_yaml_file<driveline::DriveConfig>(p, {}, &w);
    else if (kind == "scenarios" && ride) (void)io::load_yaml_file<soft::RideScenario>(p, {}, &w);
    else if (kind == "scenarios") (void)io::load_yaml_file<dynamics::Scenario>(p, {}, &w);
    else continue;
    for (const auto& x : w) ADD_FAILURE() << x.text();
  }
}

TEST(Hardening, EveryPhysicalFieldHasAPlausibleRange) {
  const auto check = [](const std::vector<schema::DocRow>& rows, const char* which) {
    for (const auto& r : rows) {
      if (r.type != "number" && r.type != "integer" && r.type != "list of numbers") continue;
      if (r.unit == "-" && r.path.find("ratio") == std::string::npos && r.path.find("coefficient") == std::string::npos &&
          r.path.find("factor") == std::string::npos && r.path.find("count") == std::string::npos)
        continue;  // tolerances and other pure numbers
      EXPECT_FALSE(r.plausible.empty()) << which << ": " << r.path;
    }
  };
  check(schema::describe<Vehicle>(), "vehicle");
  check(schema::describe<Terrain>(), "terrain");
  auto cl = schema::describe<driveline::CletracParams>();
  for (auto& r : cl)
    if (r.path.find("_Nm.") != std::string::npos) r.type = "schedule";  // unit set by the enclosing field
  check(cl, "cletrac");
}

TEST(Hardening, OverflowingDerivedQuantitiesAreBadInput) {
  // heading_deg: 1e308 would overflow to inf in radians: out of the valid range now.
  dynamics::InitialConditions ic;
  const auto e = read_error<dynamics::InitialConditions>("heading_deg: 1e308\n");
  EXPECT_EQ(e.field(), "heading_deg");
  (void)ic;
  // engine_side_ratio: 5e-324 (an infinite calibrated engine torque): named with its full path.
  const std::string scen = slurp(TRACKDYN_EXAMPLES_DIR "/scenarios/brake_turn_kb1.3.yaml");
  const auto ee = read_error<dynamics::Scenario>(replaced(scen, "engine_side_ratio: 2.5", "engine_side_ratio: 5e-324"),
                                                 "s.yaml");
  EXPECT_EQ(ee.file(), "s.yaml");
  EXPECT_EQ(ee.field(), "drive.cletrac.engine_side_ratio");
  const auto es = read_error<dynamics::Scenario>(replaced(scen, "stationary_calibration:\n  speed_mps: 4.0",
                                                          "stationary_calibration:\n  speed_mps: 1e308"));
  EXPECT_EQ(es.field(), "stationary_calibration.speed_mps");
  const auto eb = read_error<dynamics::Scenario>(replaced(scen, "brake_factor: 1.3", "brake_factor: 1.8e308"));
  EXPECT_EQ(eb.field(), "drive.cletrac.brake_factor");
  const auto et = read_error<driveline::Schedule>("type: table\nt_s: [0, 1]\nvalues: [0, 1e308]\n");
  EXPECT_EQ(et.field(), "values[1]");
  // mu = 5e-324 gives X'e = 2/mu * ... = inf: below the valid range.
  Terrain t = default_hard_ground();
  EXPECT_THROW(schema::set_field(t, "friction_coefficient", "5e-324"), ConfigError);
}

TEST(Hardening, SteadyResultsBeyondTheEnginePowerAreAStatus) {
  // M113-like (12.3 t, 160 kW): a tight turn at 8 m/s needs more than the engine gives.
  Vehicle v = load_vehicle(kCvrt);
  v.mass_kg = 12300;
  v.track.contact_length_m = 2.67;
  v.track.gauge_m = 2.16;
  v.driveline.engine_power_kW = 160;
  const steady::Model m(v, default_hard_ground());
  steady::SteadyCase c;
  c.speed_mps = 8.0;
  int exceeded = 0, ok = 0;
  for (double n : {1.2, 1.5, 2.0, 3.0, 5.0, 10.0}) {
    c.steer_ratio = n;
    const auto r = m.solve(c);
    ASSERT_TRUE(r.computed()) << n << ": " << r.message;
    const bool over = r.power_required_W > 160e3;
    EXPECT_EQ(r.status == steady::Status::EnginePowerExceeded, over) << n << ": " << r.power_required_W;
    if (over) {
      EXPECT_NE(r.message.find("160 kW"), std::string::npos) << r.message;
    }
    (over ? exceeded : ok)++;
  }
  EXPECT_GT(exceeded, 0);
  EXPECT_GT(ok, 0);
  // Without an engine power (0 = not given) nothing is flagged.
  v.driveline.engine_power_kW = 0;
  c.steer_ratio = 10.0;
  EXPECT_EQ(steady::Model(v, default_hard_ground()).solve(c).status, steady::Status::Ok);
}

TEST(Hardening, GradientNeedsAUnit) {
  EXPECT_NEAR(cli::parse_gradient_deg("5%", "--gradient"), std::atan(0.05) * 180.0 / std::numbers::pi, 1e-12);
  EXPECT_DOUBLE_EQ(cli::parse_gradient_deg("3deg", "--gradient"), 3.0);
  EXPECT_DOUBLE_EQ(cli::parse_gradient_deg("0", "--gradient"), 0.0);
  try {
    (void)cli::parse_gradient_deg("5", "--gradient");
    FAIL();
  } catch (const cli::UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("5% (rise over run) or 5deg"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)cli::parse_gradient_deg("steep", "--gradient"), cli::UsageError);
  EXPECT_THROW((void)cli::parse_gradient_deg("95deg", "--gradient"), cli::UsageError);
}

TEST(Hardening, SweepSizeIsEstimatedBeforeAnyValueIsMade) {
  EXPECT_EQ(cli::parse_values("1.3:7.5:0.1", "-n").size(), 63u);
  try {
    (void)cli::parse_values("1.1:10001.1:0.01", "--steer-ratio");
    FAIL();
  } catch (const cli::UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("1000001 cases, above the limit of 100000"), std::string::npos) << e.what();
  }
  EXPECT_EQ(cli::parse_values("1:2:0.5", "-n", 3).size(), 3u);
  EXPECT_THROW((void)cli::parse_values("1:2:0.25", "-n", 3), cli::UsageError);
  EXPECT_THROW((void)cli::parse_values("1,2,3,4", "-n", 3), cli::UsageError);
}

TEST(Hardening, OutputFolderNamesNeverCollide) {
  const auto n = cli::unique_output_names({"a/x.yaml", "b/x.yaml", "c/y.yaml", "/p/a/x.yaml", "b/x.yaml"});
  ASSERT_EQ(n.size(), 5u);
  EXPECT_EQ(n[2], "y");  // unique stems stay as they are
  for (std::size_t i = 0; i < n.size(); ++i)
    for (std::size_t j = i + 1; j < n.size(); ++j) EXPECT_NE(n[i], n[j]) << i << " " << j;
  EXPECT_EQ(cli::unique_output_names({"a/x.yaml", "b/x.yaml"}), (std::vector<std::string>{"a_x", "b_x"}));
}

TEST(Hardening, RegisteredTempFilesAreNotLeftBehindByOutputDir) {
  const fs::path dir = fs::temp_directory_path() / "trackdyn_hardening_out";
  fs::remove_all(dir);
  const cli::OutputDir out(dir);
  out.write("a.csv", "x\n");
  EXPECT_TRUE(fs::exists(dir / "a.csv"));
  EXPECT_FALSE(fs::exists(dir / "a.csv.tmp"));
  fs::remove_all(dir);
}

TEST(Hardening, DocumentMarkersOnlyStartASecondDocumentAfterContent) {
  Terrain t;
  // A leading '---', a trailing '...', '---' inside an indented block scalar and a stray ',' (on which
  // yaml-cpp's LoadAll would loop forever) are all handled.
  io::YamlReader::from_string("%YAML 1.2\n---\nfriction_coefficient: 0.5\n...\n", "a.yaml").read(t);
  EXPECT_EQ(t.friction_coefficient, 0.5);
  io::YamlReader::from_string("name: |\n  a\n  ---\n  b\nfriction_coefficient: 0.6\n", "b.yaml").read(t);
  EXPECT_EQ(t.name, "a\n---\nb\n");
  EXPECT_THROW(io::YamlReader::from_string(",\n", "c.yaml").read(t), ConfigError);
  const auto e = read_error<Terrain>("friction_coefficient: 0.5\n...\nfriction_coefficient: 0.7\n");
  EXPECT_NE(e.problem().find("starts on line 3"), std::string::npos) << e.what();
  const auto f = read_error<Terrain>("--- {friction_coefficient: 0.5}\n--- {friction_coefficient: 0.7}\n");
  EXPECT_NE(f.problem().find("starts on line 2"), std::string::npos) << f.what();
}
