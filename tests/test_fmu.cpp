// FMI 2.0 and 3.0 co-simulation importers written from the standards' C signatures (capi/fmi2.h,
// capi/fmi3.h): they load the FMU's binary with dlopen, instantiate it, step it with communication steps
// of 1 ms and 10 ms, and compare with the native step API; misuse must be fmi2Error / fmi3Error with a
// logged message.
#include <dlfcn.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../capi/fmi2.h"
#include "../capi/fmi3.h"
#include "fmu_command.hpp"
#include "trackdyn/scenarios/registry.hpp"
#include "trackdyn/solver/simulator.hpp"

namespace fs = std::filesystem;
using namespace trackdyn;

namespace {
const std::string kScenarios = TRACKDYN_EXAMPLES_DIR "/scenarios/";

std::vector<std::string> g_log;  // messages the FMU logged (the tests run on one thread)

void logger(fmi2ComponentEnvironment, fmi2String, fmi2Status status, fmi2String category, fmi2String message, ...) {
  char buf[2048];
  va_list ap;
  va_start(ap, message);
  std::vsnprintf(buf, sizeof buf, message, ap);
  va_end(ap);
  g_log.push_back(std::string(category) + " [" + std::to_string(static_cast<int>(status)) + "] " + buf);
}

// The value of attribute `name` of the first element at or after `from` that has it (std::regex is avoided:
// GCC 12 warns inside it under the sanitizers).
std::string attribute(const std::string& xml, std::size_t from, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const std::size_t a = xml.find(key, from);
  if (a == std::string::npos) return {};
  const std::size_t b = a + key.size();
  return xml.substr(b, xml.find('"', b) - b);
}

std::string read_model_description(const fs::path& dir) {
  std::ifstream f(dir / "modelDescription.xml");
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// An unpacked FMU: its folder, model description (GUID, value references by name) and functions.
struct Fmu {
  fs::path dir;
  std::string guid, resources;
  std::map<std::string, fmi2ValueReference> vr;
  std::map<std::string, double> start;  // inputs' and parameters' start values
  std::map<std::string, std::string> causality, variability;
  std::vector<std::string> outputs;  // output names in value-reference order
  fmi2ValueReference first_output = 0;
  void* lib = nullptr;
  fmi2InstantiateTYPE* instantiate = nullptr;
  fmi2FreeInstanceTYPE* free_instance = nullptr;
  fmi2SetupExperimentTYPE* setup = nullptr;
  fmi2EnterInitializationModeTYPE* enter = nullptr;
  fmi2ExitInitializationModeTYPE* exit = nullptr;
  fmi2DoStepTYPE* do_step = nullptr;
  fmi2GetRealTYPE* get_real = nullptr;
  fmi2SetRealTYPE* set_real = nullptr;
  fmi2TerminateTYPE* terminate = nullptr;
  fmi2ResetTYPE* reset = nullptr;
  fmi2GetBooleanStatusTYPE* get_boolean_status = nullptr;
  fmi2GetVersionTYPE* version = nullptr;
  fmi2GetFMUstateTYPE* get_state = nullptr;
  fmi2SetFMUstateTYPE* set_state = nullptr;
  fmi2FreeFMUstateTYPE* free_state = nullptr;
  std::string xml;
  fmi2CallbackFunctions callbacks{logger, nullptr, nullptr, nullptr, nullptr};

  Fmu(const io::Document& scenario, const std::vector<std::string>& overrides, const std::string& id) {
    dir = fs::temp_directory_path() / ("trackdyn_fmu_test_" + id + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    const auto prep = analysis::prepare_scenario(scenario, overrides);
    cli::stage_fmu(prep, id, cli::fmu_binary(), dir);
    xml = read_model_description(dir);
    guid = attribute(xml, 0, "guid");
    for (std::size_t at = xml.find("<ScalarVariable "); at != std::string::npos; at = xml.find("<ScalarVariable ", at + 1)) {
      const std::string name = attribute(xml, at, "name");
      const auto r = static_cast<fmi2ValueReference>(std::stoul(attribute(xml, at, "valueReference")));
      vr[name] = r;
      causality[name] = attribute(xml, at, "causality");
      variability[name] = attribute(xml, at, "variability");
      if (attribute(xml, at, "causality") == "output") {
        if (outputs.empty()) first_output = r;
        outputs.push_back(name);
      } else {
        start[name] = std::stod(attribute(xml, xml.find("<Real", at), "start"));
      }
    }
    resources = "file://" + (dir / "resources").string();
    lib = dlopen((dir / "binaries" / "linux64" / (id + ".so")).c_str(), RTLD_NOW | RTLD_LOCAL);
    EXPECT_NE(lib, nullptr) << dlerror();
    auto sym = [&](const char* name) {
      void* p = lib ? dlsym(lib, name) : nullptr;
      EXPECT_NE(p, nullptr) << name;
      return p;
    };
    instantiate = reinterpret_cast<fmi2InstantiateTYPE*>(sym("fmi2Instantiate"));
    free_instance = reinterpret_cast<fmi2FreeInstanceTYPE*>(sym("fmi2FreeInstance"));
    setup = reinterpret_cast<fmi2SetupExperimentTYPE*>(sym("fmi2SetupExperiment"));
    enter = reinterpret_cast<fmi2EnterInitializationModeTYPE*>(sym("fmi2EnterInitializationMode"));
    exit = reinterpret_cast<fmi2ExitInitializationModeTYPE*>(sym("fmi2ExitInitializationMode"));
    do_step = reinterpret_cast<fmi2DoStepTYPE*>(sym("fmi2DoStep"));
    get_real = reinterpret_cast<fmi2GetRealTYPE*>(sym("fmi2GetReal"));
    set_real = reinterpret_cast<fmi2SetRealTYPE*>(sym("fmi2SetReal"));
    terminate = reinterpret_cast<fmi2TerminateTYPE*>(sym("fmi2Terminate"));
    reset = reinterpret_cast<fmi2ResetTYPE*>(sym("fmi2Reset"));
    get_boolean_status = reinterpret_cast<fmi2GetBooleanStatusTYPE*>(sym("fmi2GetBooleanStatus"));
    version = reinterpret_cast<fmi2GetVersionTYPE*>(sym("fmi2GetVersion"));
    get_state = reinterpret_cast<fmi2GetFMUstateTYPE*>(sym("fmi2GetFMUstate"));
    set_state = reinterpret_cast<fmi2SetFMUstateTYPE*>(sym("fmi2SetFMUstate"));
    free_state = reinterpret_cast<fmi2FreeFMUstateTYPE*>(sym("fmi2FreeFMUstate"));
    // every function of the co-simulation interface is exported
    for (const char* name : {"fmi2GetTypesPlatform", "fmi2SetDebugLogging", "fmi2GetInteger", "fmi2GetBoolean",
                             "fmi2GetString", "fmi2SetInteger", "fmi2SetBoolean", "fmi2SetString", "fmi2GetFMUstate",
                             "fmi2SetFMUstate", "fmi2FreeFMUstate", "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate",
                             "fmi2DeSerializeFMUstate", "fmi2GetDirectionalDerivative", "fmi2SetRealInputDerivatives",
                             "fmi2GetRealOutputDerivatives", "fmi2CancelStep", "fmi2GetStatus", "fmi2GetRealStatus",
                             "fmi2GetIntegerStatus", "fmi2GetStringStatus"})
      sym(name);
  }
  ~Fmu() {
    if (lib) dlclose(lib);
    fs::remove_all(dir);
  }
  Fmu(const Fmu&) = delete;
  Fmu& operator=(const Fmu&) = delete;

  fmi2Component make(const char* name = "test") {
    return instantiate(name, fmi2CoSimulation, guid.c_str(), resources.c_str(), &callbacks, fmi2False, fmi2False);
  }
  std::vector<double> read_outputs(fmi2Component c) const {
    std::vector<fmi2ValueReference> refs;
    for (std::size_t k = 0; k < outputs.size(); ++k) refs.push_back(first_output + static_cast<fmi2ValueReference>(k));
    std::vector<double> y(refs.size());
    EXPECT_EQ(get_real(c, refs.data(), refs.size(), y.data()), fmi2OK);
    return y;
  }
  // The calls of a run, as compare() makes them.
  bool begin_initialization(fmi2Component c) { return setup(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK && enter(c) == fmi2OK; }
  bool end_initialization(fmi2Component c) { return exit(c) == fmi2OK; }
  bool step(fmi2Component c, double t, double h) { return do_step(c, t, h, fmi2True) == fmi2OK; }
  bool finish(fmi2Component c) { return terminate(c) == fmi2OK; }
};

void logger3(fmi3InstanceEnvironment, fmi3Status status, fmi3String category, fmi3String message) {
  g_log.push_back(std::string(category) + " [" + std::to_string(static_cast<int>(status)) + "] " + message);
}

// An unpacked FMI 3.0 FMU (`trackdyn fmu --fmi-version 3`): its model description and functions.
struct Fmu3 {
  fs::path dir;
  std::string token, resources, xml;
  std::map<std::string, fmi3ValueReference> vr;
  std::map<std::string, double> start;
  std::vector<std::string> outputs;
  fmi3ValueReference first_output = 0;
  void* lib = nullptr;
  fmi3InstantiateCoSimulationTYPE* instantiate = nullptr;
  fmi3FreeInstanceTYPE* free_instance = nullptr;
  fmi3EnterInitializationModeTYPE* enter = nullptr;
  fmi3ExitInitializationModeTYPE* exit = nullptr;
  fmi3DoStepTYPE* do_step = nullptr;
  fmi3GetFloat64TYPE* get = nullptr;
  fmi3SetFloat64TYPE* set = nullptr;
  fmi3TerminateTYPE* terminate = nullptr;
  fmi3ResetTYPE* reset = nullptr;
  fmi3GetVersionTYPE* version = nullptr;
  fmi3GetFMUStateTYPE* get_state = nullptr;
  fmi3SetFMUStateTYPE* set_state = nullptr;
  fmi3FreeFMUStateTYPE* free_state = nullptr;

  Fmu3(const io::Document& scenario, const std::vector<std::string>& overrides, const std::string& id) {
    dir = fs::temp_directory_path() / ("trackdyn_fmu3_test_" + id + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    cli::stage_fmu(analysis::prepare_scenario(scenario, overrides), id, cli::fmu_binary(), dir, 3);
    xml = read_model_description(dir);
    token = attribute(xml, 0, "instantiationToken");
    for (std::size_t at = xml.find("<Float64 "); at != std::string::npos; at = xml.find("<Float64 ", at + 1)) {
      const std::string name = attribute(xml, at, "name");
      const auto r = static_cast<fmi3ValueReference>(std::stoul(attribute(xml, at, "valueReference")));
      vr[name] = r;
      if (attribute(xml, at, "causality") == "output") {
        if (outputs.empty()) first_output = r;
        outputs.push_back(name);
      } else {
        start[name] = std::stod(attribute(xml, at, "start"));
      }
    }
    resources = (dir / "resources").string() + "/";  // FMI 3.0: a native path with its trailing separator
    lib = dlopen((dir / "binaries" / "x86_64-linux" / (id + ".so")).c_str(), RTLD_NOW | RTLD_LOCAL);
    EXPECT_NE(lib, nullptr) << dlerror();
    auto sym = [&](const char* name) {
      void* p = lib ? dlsym(lib, name) : nullptr;
      EXPECT_NE(p, nullptr) << name;
      return p;
    };
    instantiate = reinterpret_cast<fmi3InstantiateCoSimulationTYPE*>(sym("fmi3InstantiateCoSimulation"));
    free_instance = reinterpret_cast<fmi3FreeInstanceTYPE*>(sym("fmi3FreeInstance"));
    enter = reinterpret_cast<fmi3EnterInitializationModeTYPE*>(sym("fmi3EnterInitializationMode"));
    exit = reinterpret_cast<fmi3ExitInitializationModeTYPE*>(sym("fmi3ExitInitializationMode"));
    do_step = reinterpret_cast<fmi3DoStepTYPE*>(sym("fmi3DoStep"));
    get = reinterpret_cast<fmi3GetFloat64TYPE*>(sym("fmi3GetFloat64"));
    set = reinterpret_cast<fmi3SetFloat64TYPE*>(sym("fmi3SetFloat64"));
    terminate = reinterpret_cast<fmi3TerminateTYPE*>(sym("fmi3Terminate"));
    reset = reinterpret_cast<fmi3ResetTYPE*>(sym("fmi3Reset"));
    version = reinterpret_cast<fmi3GetVersionTYPE*>(sym("fmi3GetVersion"));
    get_state = reinterpret_cast<fmi3GetFMUStateTYPE*>(sym("fmi3GetFMUState"));
    set_state = reinterpret_cast<fmi3SetFMUStateTYPE*>(sym("fmi3SetFMUState"));
    free_state = reinterpret_cast<fmi3FreeFMUStateTYPE*>(sym("fmi3FreeFMUState"));
    // every common and co-simulation function is exported
    for (const char* name :
         {"fmi3SetDebugLogging", "fmi3InstantiateModelExchange", "fmi3InstantiateScheduledExecution", "fmi3EnterEventMode",
          "fmi3GetFloat32", "fmi3SetFloat32", "fmi3GetInt8", "fmi3SetInt8", "fmi3GetUInt8", "fmi3SetUInt8", "fmi3GetInt16",
          "fmi3SetInt16", "fmi3GetUInt16", "fmi3SetUInt16", "fmi3GetInt32", "fmi3SetInt32", "fmi3GetUInt32", "fmi3SetUInt32",
          "fmi3GetInt64", "fmi3SetInt64", "fmi3GetUInt64", "fmi3SetUInt64", "fmi3GetBoolean", "fmi3SetBoolean",
          "fmi3GetString", "fmi3SetString", "fmi3GetBinary", "fmi3SetBinary", "fmi3GetClock", "fmi3SetClock",
          "fmi3GetNumberOfVariableDependencies", "fmi3GetVariableDependencies", "fmi3SerializedFMUStateSize",
          "fmi3SerializeFMUState", "fmi3DeserializeFMUState", "fmi3GetDirectionalDerivative", "fmi3GetAdjointDerivative",
          "fmi3EnterConfigurationMode", "fmi3ExitConfigurationMode", "fmi3GetIntervalDecimal", "fmi3GetIntervalFraction",
          "fmi3GetShiftDecimal", "fmi3GetShiftFraction", "fmi3SetIntervalDecimal", "fmi3SetIntervalFraction",
          "fmi3SetShiftDecimal", "fmi3SetShiftFraction", "fmi3EvaluateDiscreteStates", "fmi3UpdateDiscreteStates",
          "fmi3EnterStepMode", "fmi3GetOutputDerivatives"})
      sym(name);
  }
  ~Fmu3() {
    if (lib) dlclose(lib);
    fs::remove_all(dir);
  }
  Fmu3(const Fmu3&) = delete;
  Fmu3& operator=(const Fmu3&) = delete;

  fmi3Instance make(const char* name = "test") {
    return instantiate(name, token.c_str(), resources.c_str(), fmi3False, fmi3False, fmi3False, fmi3False, nullptr, 0,
                       nullptr, logger3, nullptr);
  }
  std::vector<double> read_outputs(fmi3Instance c) const {
    std::vector<fmi3ValueReference> refs;
    for (std::size_t k = 0; k < outputs.size(); ++k) refs.push_back(first_output + static_cast<fmi3ValueReference>(k));
    std::vector<double> y(refs.size());
    EXPECT_EQ(get(c, refs.data(), refs.size(), y.data(), y.size()), fmi3OK);
    return y;
  }
  // One doStep; its flags as they came back.
  struct Step {
    fmi3Status status;
    bool event, terminate, early;
    double last;
  };
  Step step_flags(fmi3Instance c, double t, double h) {
    Step s{fmi3Fatal, true, true, true, -1.0};
    s.status = do_step(c, t, h, fmi3True, &s.event, &s.terminate, &s.early, &s.last);
    return s;
  }
  bool begin_initialization(fmi3Instance c) { return enter(c, fmi3False, 0.0, 0.0, fmi3False, 0.0) == fmi3OK; }
  bool end_initialization(fmi3Instance c) { return exit(c) == fmi3OK; }
  bool step(fmi3Instance c, double t, double h) {
    const Step s = step_flags(c, t, h);  // a full step: no event, no early return, at its end
    return s.status == fmi3OK && !s.event && !s.terminate && !s.early && s.last == t + h;
  }
  bool finish(fmi3Instance c) { return terminate(c) == fmi3OK; }
};

// Largest relative output difference between the FMU and the native step API over `n` communication steps of
// `h`, and the steps at which each run's drive mode (an output) first changed.
struct Comparison {
  double worst = 0.0;
  int fmu_mode_step = -1, native_mode_step = -1;
};

// `set_up(c, initialization_mode)` is called before and in initialisation mode (e.g. to set parameters).
// `FmuT` is Fmu (FMI 2.0) or Fmu3 (FMI 3.0).
template <class FmuT>
Comparison compare(FmuT& fmu, const std::string& scenario, const std::vector<std::string>& overrides, double h, int n,
                   const std::function<void(void*, bool)>& set_up = {}) {
  Comparison r;
  const auto prep = analysis::prepare_scenario(scenario, overrides);
  sim::Simulator native(*prep.model, prep.setup.integrator);
  native.initialize();
  void* c = fmu.make();
  EXPECT_NE(c, nullptr);
  if (!c) return r;
  if (set_up) set_up(c, false);
  EXPECT_TRUE(fmu.begin_initialization(c));
  if (set_up) set_up(c, true);
  EXPECT_TRUE(fmu.end_initialization(c));
  const auto mode = find_variable(prep.model->output_variables(), "drive_mode");
  const double mode0 = mode ? native.outputs()[*mode] : 0.0;
  for (int k = 0; k < n; ++k) {
    EXPECT_TRUE(fmu.step(c, k * h, h)) << (g_log.empty() ? "" : g_log.back());
    EXPECT_TRUE(native.advance_to((k + 1) * h));
    const auto a = native.outputs();
    const auto b = fmu.read_outputs(c);
    for (std::size_t j = 0; j < a.size(); ++j)
      if (std::isfinite(a[j]) || std::isfinite(b[j])) r.worst = std::max(r.worst, std::abs(a[j] - b[j]) / (1.0 + std::abs(a[j])));
    if (mode && r.native_mode_step < 0 && a[*mode] != mode0) r.native_mode_step = k;
    if (mode && r.fmu_mode_step < 0 && b[*mode] != mode0) r.fmu_mode_step = k;
  }
  EXPECT_TRUE(fmu.finish(c));
  fmu.free_instance(c);
  return r;
}
}  // namespace

namespace {
// The brake turn (4 s) through FMU `FmuT` at 1 ms and 10 ms communication steps against the native step API.
template <class FmuT>
void brake_turn_matches_the_native_step_api(const std::string& id, const char* version) {
  const std::string file = kScenarios + "brake_turn_kb1.4.yaml";
  FmuT fmu(file, {}, id);
  EXPECT_STREQ(fmu.version(), version);
  EXPECT_NE(fmu.xml.find(fmt::format("fmiVersion=\"{}\"", version)), std::string::npos);
  EXPECT_EQ(fmu.vr.at("inputs.engine_torque_Nm"), 0u);
  EXPECT_EQ(fmu.vr.at("inputs.brake_torque_Nm"), 1u);
  ASSERT_TRUE(fmu.vr.count("outputs.yaw_rate_radps"));
  for (const double h : {1e-3, 1e-2}) {
    SCOPED_TRACE(h);
    const Comparison r = compare(fmu, file, {}, h, static_cast<int>(std::lround(4.0 / h)));
    EXPECT_LE(r.worst, 1e-9);
    EXPECT_GE(r.native_mode_step, 0);  // the brake locks within the run
    EXPECT_EQ(r.fmu_mode_step, r.native_mode_step);
  }
}

// The M113 steady turn (2 s), likewise.
template <class FmuT>
void m113_steady_turn_matches_the_native_step_api(const std::string& id) {
  const std::string file = kScenarios + "m113_steady_turn.yaml";
  const std::vector<std::string> overrides = {"duration_s=3"};
  FmuT fmu(file, overrides, id);
  for (const double h : {1e-3, 1e-2}) {
    SCOPED_TRACE(h);
    EXPECT_LE(compare(fmu, file, overrides, h, static_cast<int>(std::lround(2.0 / h))).worst, 1e-9);
  }
}
}  // namespace

TEST(Fmu, BrakeTurnMatchesTheNativeStepApiAtOneAndTenMillisecondSteps) {
  brake_turn_matches_the_native_step_api<Fmu>("brake_turn", "2.0");
}

TEST(Fmu, M113SteadyTurnMatchesTheNativeStepApi) { m113_steady_turn_matches_the_native_step_api<Fmu>("m113"); }

TEST(Fmu, InputsSetThroughTheFmuActAsInTheStepApi) {
  const std::string file = kScenarios + "brake_turn_kb1.4.yaml";
  Fmu fmu(file, {}, "inputs");
  const auto prep = analysis::prepare_scenario(file);
  sim::Simulator native(*prep.model, prep.setup.integrator);
  native.initialize();
  fmi2Component c = fmu.make();
  ASSERT_NE(c, nullptr);
  const fmi2ValueReference engine = fmu.vr.at("inputs.engine_torque_Nm"), yaw = fmu.vr.at("outputs.yaw_rate_radps");
  // An input not set reads as its schedule's value, the start value of the model description.
  ASSERT_EQ(fmu.enter(c), fmi2OK);
  const fmi2ValueReference brake = fmu.vr.at("inputs.brake_torque_Nm");
  double mb = 0;
  ASSERT_EQ(fmu.get_real(c, &brake, 1, &mb), fmi2OK);
  std::vector<double> u0(2);
  prep.model->scheduled_inputs(0.0, u0);
  EXPECT_EQ(mb, u0[1]);
  EXPECT_NEAR(fmu.start.at("inputs.brake_torque_Nm"), u0[1], 1e-9 * u0[1]);
  EXPECT_NEAR(fmu.start.at("inputs.engine_torque_Nm"), u0[0], 1e-9 * u0[0]);
  EXPECT_NEAR(1.4 * mb, native.output("brake_torque_Nm"), 1e-9 * mb);  // the file's kb Mbs acts on the drum
  ASSERT_EQ(fmu.reset(c), fmi2OK);
  const double before = 250.0;
  ASSERT_EQ(fmu.set_real(c, &engine, 1, &before), fmi2OK);  // before initialisation: from t = 0 on
  native.set_input("engine_torque_Nm", before);
  ASSERT_EQ(fmu.enter(c), fmi2OK);
  ASSERT_EQ(fmu.exit(c), fmi2OK);
  for (int k = 0; k < 300; ++k) {
    const double torque = 150.0 + 0.2 * k;
    ASSERT_EQ(fmu.set_real(c, &engine, 1, &torque), fmi2OK);
    native.set_input("engine_torque_Nm", torque);
    ASSERT_EQ(fmu.do_step(c, k * 0.01, 0.01, fmi2True), fmi2OK);
    ASSERT_TRUE(native.advance_to((k + 1) * 0.01));
    double r = 0, u = 0;
    ASSERT_EQ(fmu.get_real(c, &yaw, 1, &r), fmi2OK);
    ASSERT_EQ(fmu.get_real(c, &engine, 1, &u), fmi2OK);
    ASSERT_EQ(u, torque);
    ASSERT_NEAR(r, native.output("yaw_rate_radps"), 1e-9);
  }
  fmu.free_instance(c);
}

TEST(Fmu, MisuseIsAnErrorWithALoggedMessage) {
  const std::string file = kScenarios + "brake_turn_kb1.4.yaml";
  Fmu fmu(file, {}, "misuse");
  auto logged = [](const std::string& what) {
    for (const auto& m : g_log)
      if (m.find(what) != std::string::npos) return true;
    return false;
  };
  g_log.clear();
  // a wrong GUID or no resources: no instance, a message
  EXPECT_EQ(fmu.instantiate("x", fmi2CoSimulation, "{wrong}", fmu.resources.c_str(), &fmu.callbacks, 0, 0), nullptr);
  EXPECT_TRUE(logged("does not match")) << (g_log.empty() ? "" : g_log.back());
  EXPECT_EQ(fmu.instantiate("x", fmi2ModelExchange, fmu.guid.c_str(), fmu.resources.c_str(), &fmu.callbacks, 0, 0), nullptr);
  EXPECT_TRUE(logged("co-simulation only"));
  EXPECT_EQ(fmu.instantiate("x", fmi2CoSimulation, fmu.guid.c_str(), "file:///no/such/folder", &fmu.callbacks, 0, 0), nullptr);
  EXPECT_TRUE(logged("/no/such/folder"));

  fmi2Component c = fmu.make();
  ASSERT_NE(c, nullptr);
  g_log.clear();
  EXPECT_EQ(fmu.do_step(c, 0.0, 1e-3, fmi2True), fmi2Error);  // before initialisation
  EXPECT_TRUE(logged("fmi2DoStep: not allowed in state 'instantiated'")) << (g_log.empty() ? "" : g_log.back());
  ASSERT_EQ(fmu.enter(c), fmi2OK);
  ASSERT_EQ(fmu.exit(c), fmi2OK);
  EXPECT_EQ(fmu.do_step(c, 0.0, -1e-3, fmi2True), fmi2Error);  // a negative step
  EXPECT_TRUE(logged("expected a communication step size >= 0 s, got -0.001"));
  EXPECT_EQ(fmu.do_step(c, 0.5, 1e-3, fmi2True), fmi2Error);  // not the FMU's time
  EXPECT_TRUE(logged("is not the FMU's time"));
  const fmi2ValueReference yaw = fmu.vr.at("outputs.yaw_rate_radps"), brake = fmu.vr.at("inputs.brake_torque_Nm");
  const double one = 1.0, nan = std::nan(""), negative = -1.0;
  EXPECT_EQ(fmu.set_real(c, &yaw, 1, &one), fmi2Error);  // a set of an output
  EXPECT_TRUE(logged("'outputs.yaw_rate_radps' (value reference")) << (g_log.empty() ? "" : g_log.back());
  EXPECT_TRUE(logged("is an output; only inputs and parameters can be set"));
  EXPECT_EQ(fmu.set_real(c, &brake, 1, &nan), fmi2Error);
  EXPECT_TRUE(logged("'inputs.brake_torque_Nm': expected a finite value"));
  EXPECT_EQ(fmu.set_real(c, &brake, 1, &negative), fmi2Error);
  EXPECT_TRUE(logged("brake_torque_Nm"));
  const fmi2ValueReference beyond = 100000;
  double v = 0;
  EXPECT_EQ(fmu.get_real(c, &beyond, 1, &v), fmi2Error);
  EXPECT_TRUE(logged("no variable with value reference 100000"));
  // after all that the instance still steps; reset starts it again from t = 0
  EXPECT_EQ(fmu.do_step(c, 0.0, 0.5, fmi2True), fmi2OK);
  double r1 = 0;
  EXPECT_EQ(fmu.get_real(c, &yaw, 1, &r1), fmi2OK);
  EXPECT_EQ(fmu.terminate(c), fmi2OK);
  EXPECT_EQ(fmu.do_step(c, 0.5, 0.5, fmi2True), fmi2Error);  // after terminate
  EXPECT_EQ(fmu.reset(c), fmi2OK);
  ASSERT_EQ(fmu.enter(c), fmi2OK);
  ASSERT_EQ(fmu.exit(c), fmi2OK);
  EXPECT_EQ(fmu.do_step(c, 0.0, 0.5, fmi2True), fmi2OK);
  double r2 = 1;
  EXPECT_EQ(fmu.get_real(c, &yaw, 1, &r2), fmi2OK);
  EXPECT_EQ(r1, r2);
  EXPECT_GT(std::abs(r1), 0.1);
  fmi2Boolean terminated = fmi2True;
  EXPECT_EQ(fmu.get_boolean_status(c, fmi2Terminated, &terminated), fmi2OK);
  EXPECT_EQ(terminated, fmi2False);
  fmu.free_instance(c);
}

TEST(Fmu, ATerminalVerdictDiscardsTheStepWithItsReason) {
  // A high CoG in a tightening turn tips over: the FMU says fmi2Discard, logs why, and reports terminated.
  Fmu fmu(TRACKDYN_TEST_DATA_DIR "/tip_over_turn.yaml", {"vehicle.cog.height_m=1.2"}, "tip");
  fmi2Component c = fmu.make();
  ASSERT_NE(c, nullptr);
  ASSERT_EQ(fmu.enter(c), fmi2OK);
  ASSERT_EQ(fmu.exit(c), fmi2OK);
  g_log.clear();
  fmi2Status s = fmi2OK;
  int k = 0;
  for (; k < 2000 && s == fmi2OK; ++k) s = fmu.do_step(c, k * 0.01, 0.01, fmi2True);
  ASSERT_EQ(s, fmi2Discard);
  EXPECT_LT(k, 1900);
  ASSERT_FALSE(g_log.empty());
  EXPECT_NE(g_log.back().find("tips over"), std::string::npos) << g_log.back();
  fmi2Boolean terminated = fmi2False;
  EXPECT_EQ(fmu.get_boolean_status(c, fmi2Terminated, &terminated), fmi2OK);
  EXPECT_EQ(terminated, fmi2True);
  EXPECT_EQ(fmu.terminate(c), fmi2OK);
  fmu.free_instance(c);
}

TEST(Fmu, ParametersAreDeclaredWithStartValuesAndSetAsOverridesBeforeTheRun) {
  const std::string file = kScenarios + "brake_turn_kb1.4.yaml";
  Fmu fmu(file, {}, "params");
  const std::string kb = "parameters.drive.cletrac.brake_factor", mass = "parameters.vehicle.mass_kg";
  ASSERT_TRUE(fmu.vr.count(kb) && fmu.vr.count(mass));
  EXPECT_EQ(fmu.causality.at(kb), "parameter");
  EXPECT_EQ(fmu.variability.at(kb), "fixed");
  EXPECT_EQ(fmu.start.at(kb), 1.4);  // the resolved scenario's values
  const auto prep = analysis::prepare_scenario(file);
  EXPECT_EQ(fmu.start.at(mass), nlohmann::json::parse(prep.inputs_json)["vehicle"]["mass_kg"].get<double>());
  EXPECT_GE(fmu.vr.at(kb), fmu.first_output + fmu.outputs.size());  // after the outputs
  // Set before initialisation (brake factor) and in initialisation mode (mass): a native run with the
  // same --set overrides, to 1e-9 at every 1 ms communication point; the brake locks at the same step.
  const fmi2ValueReference r_kb = fmu.vr.at(kb), r_mass = fmu.vr.at(mass);
  const double kb_value = 1.55, mass_value = 0.9 * fmu.start.at(mass);
  const Comparison r = compare(fmu, file, {"drive.cletrac.brake_factor=1.55", fmt::format("vehicle.mass_kg={}", mass_value)},
                               1e-3, 3000, [&](fmi2Component c, bool init_mode) {
                                 if (!init_mode) {
                                   ASSERT_EQ(fmu.set_real(c, &r_kb, 1, &kb_value), fmi2OK) << g_log.back();
                                 } else {
                                   ASSERT_EQ(fmu.set_real(c, &r_mass, 1, &mass_value), fmi2OK) << g_log.back();
                                   double got = 0;
                                   ASSERT_EQ(fmu.get_real(c, &r_kb, 1, &got), fmi2OK);
                                   EXPECT_EQ(got, kb_value);
                                 }
                               });
  EXPECT_LE(r.worst, 1e-9);
  EXPECT_GE(r.native_mode_step, 0);
  EXPECT_EQ(r.fmu_mode_step, r.native_mode_step);
  // ... and they change the run: without them the brake locks at another step.
  const Comparison plain = compare(fmu, file, {}, 1e-3, 3000);
  EXPECT_NE(plain.native_mode_step, r.native_mode_step);
}

TEST(Fmu, ABadParameterIsAnErrorNamingTheFieldAndChangesNothing) {
  const std::string file = kScenarios + "brake_turn_kb1.4.yaml";
  Fmu fmu(file, {}, "badparams");
  auto logged = [](const std::string& what) {
    for (const auto& m : g_log)
      if (m.find(what) != std::string::npos) return true;
    return false;
  };
  const fmi2ValueReference kb = fmu.vr.at("parameters.drive.cletrac.brake_factor");
  fmi2Component c = fmu.make();
  ASSERT_NE(c, nullptr);
  g_log.clear();
  const double below = -1.0, nan = std::nan(""), good = 1.5;
  EXPECT_EQ(fmu.set_real(c, &kb, 1, &below), fmi2Error);  // valid range of the brake factor: > 0
  EXPECT_TRUE(logged("field 'drive.cletrac.brake_factor'")) << (g_log.empty() ? "" : g_log.back());
  // the message is --set's
  std::string set_message;
  try {
    analysis::prepare_scenario(file, {"drive.cletrac.brake_factor=-1"});
  } catch (const ConfigError& e) {
    set_message = e.problem();
  }
  ASSERT_FALSE(set_message.empty());
  EXPECT_TRUE(logged(set_message)) << set_message;
  EXPECT_EQ(fmu.set_real(c, &kb, 1, &nan), fmi2Error);
  EXPECT_TRUE(logged("'parameters.drive.cletrac.brake_factor': expected a finite value"));
  double v = 0;
  ASSERT_EQ(fmu.get_real(c, &kb, 1, &v), fmi2Error);  // no values before initialisation mode
  ASSERT_EQ(fmu.enter(c), fmi2OK);
  ASSERT_EQ(fmu.get_real(c, &kb, 1, &v), fmi2OK);
  EXPECT_EQ(v, 1.4);  // unchanged by the refused values
  ASSERT_EQ(fmu.exit(c), fmi2OK);
  g_log.clear();
  EXPECT_EQ(fmu.set_real(c, &kb, 1, &good), fmi2Error);  // fixed: not once the run has started
  EXPECT_TRUE(logged("is a fixed parameter"));
  // after a reset the packaged value is back, and a parameter may be set again
  ASSERT_EQ(fmu.reset(c), fmi2OK);
  EXPECT_EQ(fmu.set_real(c, &kb, 1, &good), fmi2OK);
  ASSERT_EQ(fmu.reset(c), fmi2OK);
  ASSERT_EQ(fmu.enter(c), fmi2OK);
  ASSERT_EQ(fmu.get_real(c, &kb, 1, &v), fmi2OK);
  EXPECT_EQ(v, 1.4);
  fmu.free_instance(c);
}

TEST(Fmu, ASavedStateRestoredContinuesBitForBitAsTheSavedRun) {
  const std::string file = kScenarios + "brake_turn_kb1.4.yaml";
  Fmu fmu(file, {}, "state");
  EXPECT_NE(fmu.xml.find("canGetAndSetFMUstate=\"true\""), std::string::npos);
  fmi2Component c = fmu.make();
  ASSERT_NE(c, nullptr);
  const fmi2ValueReference engine = fmu.vr.at("inputs.engine_torque_Nm");
  ASSERT_EQ(fmu.enter(c), fmi2OK);
  ASSERT_EQ(fmu.exit(c), fmi2OK);
  // Up to 0.6 s with an input set on the way (the brake locks at about 1 s, after the save).
  for (int k = 0; k < 60; ++k) {
    if (k == 30) {
      const double torque = 170.0;
      ASSERT_EQ(fmu.set_real(c, &engine, 1, &torque), fmi2OK);
    }
    ASSERT_EQ(fmu.do_step(c, k * 0.01, 0.01, fmi2True), fmi2OK);
  }
  fmi2FMUstate saved = nullptr;
  ASSERT_EQ(fmu.get_state(c, &saved), fmi2OK);
  ASSERT_NE(saved, nullptr);
  // The first advance: 1 ms steps to 1.6 s with another input change, every output at every step.
  auto advance = [&] {
    std::vector<std::vector<double>> y;
    for (int k = 0; k < 1000; ++k) {
      if (k == 500) {
        const double torque = 160.0;
        EXPECT_EQ(fmu.set_real(c, &engine, 1, &torque), fmi2OK);
      }
      EXPECT_EQ(fmu.do_step(c, 0.6 + k * 1e-3, 1e-3, fmi2True), fmi2OK);
      y.push_back(fmu.read_outputs(c));
    }
    return y;
  };
  const auto first = advance();
  ASSERT_EQ(fmu.set_state(c, saved), fmi2OK);
  double u = 0;
  ASSERT_EQ(fmu.get_real(c, &engine, 1, &u), fmi2OK);
  EXPECT_EQ(u, 170.0);  // the input as it was set at the save
  // Values differing in any bit (NaN outputs compare as equal bits).
  auto differing = [](const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b) {
    std::size_t n = a.size() == b.size() ? 0 : 1;
    for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k)
      for (std::size_t j = 0; j < a[k].size(); ++j) n += std::memcmp(&a[k][j], &b[k][j], sizeof(double)) != 0;
    return n;
  };
  EXPECT_EQ(differing(first, advance()), 0u);  // bit for bit
  const auto mode = std::find(fmu.outputs.begin(), fmu.outputs.end(), "outputs.drive_mode");
  ASSERT_NE(mode, fmu.outputs.end());
  const auto j = static_cast<std::size_t>(mode - fmu.outputs.begin());
  EXPECT_NE(first.front()[j], first.back()[j]);  // the brake locked within the advance
  // The state can be restored again, after a reset too; then freed.
  ASSERT_EQ(fmu.reset(c), fmi2OK);
  ASSERT_EQ(fmu.set_state(c, saved), fmi2OK);
  EXPECT_EQ(differing(first, advance()), 0u);
  EXPECT_EQ(fmu.set_state(c, nullptr), fmi2Error);
  ASSERT_EQ(fmu.free_state(c, &saved), fmi2OK);
  EXPECT_EQ(saved, nullptr);
  fmu.free_instance(c);
}

// ---- FMI 3.0: the same FMU binary, through its fmi3 functions ----

TEST(Fmu3, BrakeTurnMatchesTheNativeStepApiAtOneAndTenMillisecondSteps) {
  brake_turn_matches_the_native_step_api<Fmu3>("brake_turn3", "3.0");
}

TEST(Fmu3, M113SteadyTurnMatchesTheNativeStepApi) { m113_steady_turn_matches_the_native_step_api<Fmu3>("m113_3"); }

TEST(Fmu3, MisuseIsAnErrorWithALoggedMessage) {
  const std::string file = kScenarios + "brake_turn_kb1.4.yaml";
  Fmu3 fmu(file, {}, "misuse3");
  auto logged = [](const std::string& what) {
    for (const auto& m : g_log)
      if (m.find(what) != std::string::npos) return true;
    return false;
  };
  auto last = [] { return g_log.empty() ? std::string() : g_log.back(); };
  g_log.clear();
  // a wrong token, no resources, event mode asked for, model exchange: no instance, a message
  EXPECT_EQ(fmu.instantiate("x", "{wrong}", fmu.resources.c_str(), 0, 0, 0, 0, nullptr, 0, nullptr, logger3, nullptr),
            nullptr);
  EXPECT_TRUE(logged("fmi3InstantiateCoSimulation: instantiation token '{wrong}' does not match")) << last();
  EXPECT_EQ(fmu.instantiate("x", fmu.token.c_str(), nullptr, 0, 0, 0, 0, nullptr, 0, nullptr, logger3, nullptr), nullptr);
  EXPECT_TRUE(logged("resourcePath is NULL"));
  EXPECT_EQ(fmu.instantiate("x", fmu.token.c_str(), "/no/such/folder/", 0, 0, 0, 0, nullptr, 0, nullptr, logger3, nullptr),
            nullptr);
  EXPECT_TRUE(logged("/no/such/folder"));
  EXPECT_EQ(fmu.instantiate("x", fmu.token.c_str(), fmu.resources.c_str(), 0, 0, fmi3True, 0, nullptr, 0, nullptr, logger3,
                            nullptr),
            nullptr);
  EXPECT_TRUE(logged("eventModeUsed must be false"));
  auto* me = reinterpret_cast<fmi3InstantiateModelExchangeTYPE*>(dlsym(fmu.lib, "fmi3InstantiateModelExchange"));
  ASSERT_NE(me, nullptr);
  EXPECT_EQ(me("x", fmu.token.c_str(), fmu.resources.c_str(), 0, 0, nullptr, logger3), nullptr);
  EXPECT_TRUE(logged("co-simulation only"));
  // without a logger (optional in FMI 3.0) an instance is still made
  fmi3Instance quiet = fmu.instantiate("q", fmu.token.c_str(), fmu.resources.c_str(), 0, 0, 0, 0, nullptr, 0, nullptr,
                                       nullptr, nullptr);
  EXPECT_NE(quiet, nullptr);
  fmu.free_instance(quiet);

  fmi3Instance c = fmu.make();
  ASSERT_NE(c, nullptr);
  g_log.clear();
  EXPECT_EQ(fmu.step_flags(c, 0.0, 1e-3).status, fmi3Error);  // before initialisation
  EXPECT_TRUE(logged("fmi3DoStep: not allowed in state 'instantiated'")) << last();
  EXPECT_EQ(fmu.enter(c, fmi3True, 1.0, 0.0, fmi3False, 0.0), fmi3Error);  // a tolerance out of range
  EXPECT_TRUE(logged("fmi3EnterInitializationMode: tolerance 1 outside [1e-14, 0.1]")) << last();
  ASSERT_EQ(fmu.enter(c, fmi3False, 0.0, 0.0, fmi3True, 10.0), fmi3OK);
  EXPECT_EQ(fmu.enter(c, fmi3False, 0.0, 0.0, fmi3False, 0.0), fmi3Error);  // twice
  EXPECT_TRUE(logged("not allowed in state 'initialization mode'"));
  ASSERT_EQ(fmu.exit(c), fmi3OK);
  EXPECT_EQ(fmu.step_flags(c, 0.0, -1e-3).status, fmi3Error);  // a negative step
  EXPECT_TRUE(logged("fmi3DoStep: expected a communication step size >= 0 s, got -0.001"));
  EXPECT_EQ(fmu.step_flags(c, 0.5, 1e-3).status, fmi3Error);  // not the FMU's time
  EXPECT_TRUE(logged("is not the FMU's time"));
  bool flag = false;
  double when = 0;
  EXPECT_EQ(fmu.do_step(c, 0.0, 1e-3, fmi3True, &flag, nullptr, &flag, &when), fmi3Error);  // a NULL flag
  EXPECT_TRUE(logged("fmi3DoStep: NULL output argument"));
  const fmi3ValueReference yaw = fmu.vr.at("outputs.yaw_rate_radps"), brake = fmu.vr.at("inputs.brake_torque_Nm");
  const double one = 1.0, nan = std::nan(""), negative = -1.0;
  EXPECT_EQ(fmu.set(c, &yaw, 1, &one, 1), fmi3Error);  // a set of an output
  EXPECT_TRUE(logged("fmi3SetFloat64: 'outputs.yaw_rate_radps' (value reference")) << last();
  EXPECT_EQ(fmu.set(c, &brake, 1, &nan, 1), fmi3Error);
  EXPECT_TRUE(logged("'inputs.brake_torque_Nm': expected a finite value"));
  EXPECT_EQ(fmu.set(c, &brake, 1, &negative, 1), fmi3Error);
  EXPECT_TRUE(logged("brake_torque_Nm"));
  double two[2] = {0, 0};
  EXPECT_EQ(fmu.get(c, &yaw, 1, two, 2), fmi3Error);  // values and references disagree
  EXPECT_TRUE(logged("fmi3GetFloat64: 2 values for 1 value references"));
  const fmi3ValueReference beyond = 100000;
  double v = 0;
  EXPECT_EQ(fmu.get(c, &beyond, 1, &v, 1), fmi3Error);
  EXPECT_TRUE(logged("no variable with value reference 100000"));
  auto* get_int = reinterpret_cast<fmi3GetInt32TYPE*>(dlsym(fmu.lib, "fmi3GetInt32"));
  ASSERT_NE(get_int, nullptr);
  fmi3Int32 i = 0;
  EXPECT_EQ(get_int(c, &brake, 1, &i, 1), fmi3Error);
  EXPECT_TRUE(logged("fmi3GetInt32: the FMU has no such variables"));
  auto* event_mode = reinterpret_cast<fmi3EnterEventModeTYPE*>(dlsym(fmu.lib, "fmi3EnterEventMode"));
  ASSERT_NE(event_mode, nullptr);
  EXPECT_EQ(event_mode(c), fmi3Error);
  EXPECT_TRUE(logged("fmi3EnterEventMode: not supported"));
  // after all that the instance still steps; reset starts it again from t = 0
  EXPECT_TRUE(fmu.step(c, 0.0, 0.5)) << last();
  double r1 = 0;
  EXPECT_EQ(fmu.get(c, &yaw, 1, &r1, 1), fmi3OK);
  EXPECT_EQ(fmu.terminate(c), fmi3OK);
  EXPECT_EQ(fmu.step_flags(c, 0.5, 0.5).status, fmi3Error);  // after terminate
  EXPECT_EQ(fmu.reset(c), fmi3OK);
  ASSERT_TRUE(fmu.begin_initialization(c));
  ASSERT_TRUE(fmu.end_initialization(c));
  EXPECT_TRUE(fmu.step(c, 0.0, 0.5));
  double r2 = 1;
  EXPECT_EQ(fmu.get(c, &yaw, 1, &r2, 1), fmi3OK);
  EXPECT_EQ(r1, r2);
  EXPECT_GT(std::abs(r1), 0.1);
  fmu.free_instance(c);
}

TEST(Fmu3, ATerminalVerdictEndsTheStepWithTerminateSimulation) {
  // The tip-over of FMI 2.0's test: fmi3Discard, terminateSimulation, the time reached, the reason logged.
  Fmu3 fmu(TRACKDYN_TEST_DATA_DIR "/tip_over_turn.yaml", {"vehicle.cog.height_m=1.2"}, "tip3");
  fmi3Instance c = fmu.make();
  ASSERT_NE(c, nullptr);
  ASSERT_TRUE(fmu.begin_initialization(c));
  ASSERT_TRUE(fmu.end_initialization(c));
  g_log.clear();
  Fmu3::Step s{fmi3OK, false, false, false, 0.0};
  int k = 0;
  for (; k < 2000 && s.status == fmi3OK && !s.terminate; ++k) s = fmu.step_flags(c, k * 0.01, 0.01);
  ASSERT_EQ(s.status, fmi3Discard);
  EXPECT_TRUE(s.terminate);
  EXPECT_FALSE(s.event);
  EXPECT_FALSE(s.early);
  EXPECT_LT(k, 1900);
  EXPECT_GT(s.last, (k - 1) * 0.01 - 1e-12);  // within the last step
  EXPECT_LE(s.last, k * 0.01 + 1e-12);
  ASSERT_FALSE(g_log.empty());
  EXPECT_NE(g_log.back().find("tips over"), std::string::npos) << g_log.back();
  EXPECT_EQ(fmu.terminate(c), fmi3OK);
  fmu.free_instance(c);
}

TEST(Fmu3, ParametersAndStatesActAsInFmi2) {
  const std::string file = kScenarios + "brake_turn_kb1.4.yaml";
  Fmu3 fmu(file, {}, "params3");
  EXPECT_NE(fmu.xml.find("canGetAndSetFMUState=\"true\""), std::string::npos);
  const fmi3ValueReference r_kb = fmu.vr.at("parameters.drive.cletrac.brake_factor");
  EXPECT_EQ(fmu.start.at("parameters.drive.cletrac.brake_factor"), 1.4);
  const double kb_value = 1.55;
  // A parameter set before initialisation: the native run with the same --set override, to 1e-9.
  const Comparison r = compare(fmu, file, {"drive.cletrac.brake_factor=1.55"}, 1e-2, 300, [&](void* c, bool init_mode) {
    if (!init_mode) {
      ASSERT_EQ(fmu.set(c, &r_kb, 1, &kb_value, 1), fmi3OK) << g_log.back();
    }
  });
  EXPECT_LE(r.worst, 1e-9);
  EXPECT_GE(r.native_mode_step, 0);
  EXPECT_EQ(r.fmu_mode_step, r.native_mode_step);
  // A state saved at 0.5 s and restored continues bit for bit as the saved run did.
  fmi3Instance c = fmu.make();
  ASSERT_NE(c, nullptr);
  ASSERT_TRUE(fmu.begin_initialization(c));
  ASSERT_TRUE(fmu.end_initialization(c));
  for (int k = 0; k < 50; ++k) ASSERT_TRUE(fmu.step(c, k * 0.01, 0.01));
  g_log.clear();
  EXPECT_EQ(fmu.set(c, &r_kb, 1, &kb_value, 1), fmi3Error);  // fixed once the run has started
  EXPECT_NE(g_log.back().find("set it before fmi3ExitInitializationMode (or after fmi3Reset)"), std::string::npos)
      << g_log.back();
  fmi3FMUState saved = nullptr;
  ASSERT_EQ(fmu.get_state(c, &saved), fmi3OK);
  auto advance = [&] {
    std::vector<double> y;
    for (int k = 0; k < 100; ++k) {
      EXPECT_TRUE(fmu.step(c, 0.5 + k * 0.01, 0.01));
      for (double v : fmu.read_outputs(c)) y.push_back(v);
    }
    return y;
  };
  const auto first = advance();
  ASSERT_EQ(fmu.set_state(c, saved), fmi3OK);
  const auto again = advance();
  ASSERT_EQ(first.size(), again.size());
  EXPECT_EQ(std::memcmp(first.data(), again.data(), first.size() * sizeof(double)), 0);
  ASSERT_EQ(fmu.free_state(c, &saved), fmi3OK);
  EXPECT_EQ(saved, nullptr);
  fmu.free_instance(c);
}
