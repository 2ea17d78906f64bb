// An FMI 2.0 and 3.0 co-simulation FMU of any scenario (`trackdyn fmu`, docs/cosimulation.md): the binary in
// binaries/linux64/<model>.so (FMI 2.0) or binaries/x86_64-linux/<model>.so (FMI 3.0); it exports both
// versions' functions, each a thin wrapper of one implementation. It reads the resolved scenario from the
// FMU's resources folder and steps it with the step API, as the C interface does (capi/stepping.hpp).
// Misuse (a call in the wrong state, a negative step, a set of an output, NaN) is fmi2Error / fmi3Error
// with a logged message; no exception leaves it.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "fmi2.h"
#include "fmi3.h"
#include "stepping.hpp"
#include "trackdyn/core/error.hpp"
#include "trackdyn/scenarios/registry.hpp"

#define FMI_EXPORT extern "C" __attribute__((visibility("default")))

FMI_EXPORT fmi2GetTypesPlatformTYPE fmi2GetTypesPlatform;
FMI_EXPORT fmi2GetVersionTYPE fmi2GetVersion;
FMI_EXPORT fmi2SetDebugLoggingTYPE fmi2SetDebugLogging;
FMI_EXPORT fmi2InstantiateTYPE fmi2Instantiate;
FMI_EXPORT fmi2FreeInstanceTYPE fmi2FreeInstance;
FMI_EXPORT fmi2SetupExperimentTYPE fmi2SetupExperiment;
FMI_EXPORT fmi2EnterInitializationModeTYPE fmi2EnterInitializationMode;
FMI_EXPORT fmi2ExitInitializationModeTYPE fmi2ExitInitializationMode;
FMI_EXPORT fmi2TerminateTYPE fmi2Terminate;
FMI_EXPORT fmi2ResetTYPE fmi2Reset;
FMI_EXPORT fmi2GetRealTYPE fmi2GetReal;
FMI_EXPORT fmi2GetIntegerTYPE fmi2GetInteger;
FMI_EXPORT fmi2GetBooleanTYPE fmi2GetBoolean;
FMI_EXPORT fmi2GetStringTYPE fmi2GetString;
FMI_EXPORT fmi2SetRealTYPE fmi2SetReal;
FMI_EXPORT fmi2SetIntegerTYPE fmi2SetInteger;
FMI_EXPORT fmi2SetBooleanTYPE fmi2SetBoolean;
FMI_EXPORT fmi2SetStringTYPE fmi2SetString;
FMI_EXPORT fmi2GetFMUstateTYPE fmi2GetFMUstate;
FMI_EXPORT fmi2SetFMUstateTYPE fmi2SetFMUstate;
FMI_EXPORT fmi2FreeFMUstateTYPE fmi2FreeFMUstate;
FMI_EXPORT fmi2SerializedFMUstateSizeTYPE fmi2SerializedFMUstateSize;
FMI_EXPORT fmi2SerializeFMUstateTYPE fmi2SerializeFMUstate;
FMI_EXPORT fmi2DeSerializeFMUstateTYPE fmi2DeSerializeFMUstate;
FMI_EXPORT fmi2GetDirectionalDerivativeTYPE fmi2GetDirectionalDerivative;
FMI_EXPORT fmi2SetRealInputDerivativesTYPE fmi2SetRealInputDerivatives;
FMI_EXPORT fmi2GetRealOutputDerivativesTYPE fmi2GetRealOutputDerivatives;
FMI_EXPORT fmi2DoStepTYPE fmi2DoStep;
FMI_EXPORT fmi2CancelStepTYPE fmi2CancelStep;
FMI_EXPORT fmi2GetStatusTYPE fmi2GetStatus;
FMI_EXPORT fmi2GetRealStatusTYPE fmi2GetRealStatus;
FMI_EXPORT fmi2GetIntegerStatusTYPE fmi2GetIntegerStatus;
FMI_EXPORT fmi2GetBooleanStatusTYPE fmi2GetBooleanStatus;
FMI_EXPORT fmi2GetStringStatusTYPE fmi2GetStringStatus;

// FMI 3.0: the common functions and those of co-simulation.
FMI_EXPORT fmi3GetVersionTYPE fmi3GetVersion;
FMI_EXPORT fmi3SetDebugLoggingTYPE fmi3SetDebugLogging;
FMI_EXPORT fmi3InstantiateModelExchangeTYPE fmi3InstantiateModelExchange;
FMI_EXPORT fmi3InstantiateCoSimulationTYPE fmi3InstantiateCoSimulation;
FMI_EXPORT fmi3InstantiateScheduledExecutionTYPE fmi3InstantiateScheduledExecution;
FMI_EXPORT fmi3FreeInstanceTYPE fmi3FreeInstance;
FMI_EXPORT fmi3EnterInitializationModeTYPE fmi3EnterInitializationMode;
FMI_EXPORT fmi3ExitInitializationModeTYPE fmi3ExitInitializationMode;
FMI_EXPORT fmi3EnterEventModeTYPE fmi3EnterEventMode;
FMI_EXPORT fmi3TerminateTYPE fmi3Terminate;
FMI_EXPORT fmi3ResetTYPE fmi3Reset;
FMI_EXPORT fmi3GetFloat32TYPE fmi3GetFloat32;
FMI_EXPORT fmi3SetFloat32TYPE fmi3SetFloat32;
FMI_EXPORT fmi3GetFloat64TYPE fmi3GetFloat64;
FMI_EXPORT fmi3SetFloat64TYPE fmi3SetFloat64;
FMI_EXPORT fmi3GetInt8TYPE fmi3GetInt8;
FMI_EXPORT fmi3SetInt8TYPE fmi3SetInt8;
FMI_EXPORT fmi3GetUInt8TYPE fmi3GetUInt8;
FMI_EXPORT fmi3SetUInt8TYPE fmi3SetUInt8;
FMI_EXPORT fmi3GetInt16TYPE fmi3GetInt16;
FMI_EXPORT fmi3SetInt16TYPE fmi3SetInt16;
FMI_EXPORT fmi3GetUInt16TYPE fmi3GetUInt16;
FMI_EXPORT fmi3SetUInt16TYPE fmi3SetUInt16;
FMI_EXPORT fmi3GetInt32TYPE fmi3GetInt32;
FMI_EXPORT fmi3SetInt32TYPE fmi3SetInt32;
FMI_EXPORT fmi3GetUInt32TYPE fmi3GetUInt32;
FMI_EXPORT fmi3SetUInt32TYPE fmi3SetUInt32;
FMI_EXPORT fmi3GetInt64TYPE fmi3GetInt64;
FMI_EXPORT fmi3SetInt64TYPE fmi3SetInt64;
FMI_EXPORT fmi3GetUInt64TYPE fmi3GetUInt64;
FMI_EXPORT fmi3SetUInt64TYPE fmi3SetUInt64;
FMI_EXPORT fmi3GetBooleanTYPE fmi3GetBoolean;
FMI_EXPORT fmi3SetBooleanTYPE fmi3SetBoolean;
FMI_EXPORT fmi3GetStringTYPE fmi3GetString;
FMI_EXPORT fmi3SetStringTYPE fmi3SetString;
FMI_EXPORT fmi3GetBinaryTYPE fmi3GetBinary;
FMI_EXPORT fmi3SetBinaryTYPE fmi3SetBinary;
FMI_EXPORT fmi3GetClockTYPE fmi3GetClock;
FMI_EXPORT fmi3SetClockTYPE fmi3SetClock;
FMI_EXPORT fmi3GetNumberOfVariableDependenciesTYPE fmi3GetNumberOfVariableDependencies;
FMI_EXPORT fmi3GetVariableDependenciesTYPE fmi3GetVariableDependencies;
FMI_EXPORT fmi3GetFMUStateTYPE fmi3GetFMUState;
FMI_EXPORT fmi3SetFMUStateTYPE fmi3SetFMUState;
FMI_EXPORT fmi3FreeFMUStateTYPE fmi3FreeFMUState;
FMI_EXPORT fmi3SerializedFMUStateSizeTYPE fmi3SerializedFMUStateSize;
FMI_EXPORT fmi3SerializeFMUStateTYPE fmi3SerializeFMUState;
FMI_EXPORT fmi3DeserializeFMUStateTYPE fmi3DeserializeFMUState;
FMI_EXPORT fmi3GetDirectionalDerivativeTYPE fmi3GetDirectionalDerivative;
FMI_EXPORT fmi3GetAdjointDerivativeTYPE fmi3GetAdjointDerivative;
FMI_EXPORT fmi3EnterConfigurationModeTYPE fmi3EnterConfigurationMode;
FMI_EXPORT fmi3ExitConfigurationModeTYPE fmi3ExitConfigurationMode;
FMI_EXPORT fmi3GetIntervalDecimalTYPE fmi3GetIntervalDecimal;
FMI_EXPORT fmi3GetIntervalFractionTYPE fmi3GetIntervalFraction;
FMI_EXPORT fmi3GetShiftDecimalTYPE fmi3GetShiftDecimal;
FMI_EXPORT fmi3GetShiftFractionTYPE fmi3GetShiftFraction;
FMI_EXPORT fmi3SetIntervalDecimalTYPE fmi3SetIntervalDecimal;
FMI_EXPORT fmi3SetIntervalFractionTYPE fmi3SetIntervalFraction;
FMI_EXPORT fmi3SetShiftDecimalTYPE fmi3SetShiftDecimal;
FMI_EXPORT fmi3SetShiftFractionTYPE fmi3SetShiftFraction;
FMI_EXPORT fmi3EvaluateDiscreteStatesTYPE fmi3EvaluateDiscreteStates;
FMI_EXPORT fmi3UpdateDiscreteStatesTYPE fmi3UpdateDiscreteStates;
FMI_EXPORT fmi3EnterStepModeTYPE fmi3EnterStepMode;
FMI_EXPORT fmi3GetOutputDerivativesTYPE fmi3GetOutputDerivatives;
FMI_EXPORT fmi3DoStepTYPE fmi3DoStep;

using namespace trackdyn;

namespace {
// The implementation speaks FMI 2.0's statuses; FMI 3.0 numbers OK .. Fatal the same way.
static_assert(int{fmi2OK} == int{fmi3OK} && int{fmi2Warning} == int{fmi3Warning} &&
              int{fmi2Discard} == int{fmi3Discard} && int{fmi2Error} == int{fmi3Error} &&
              int{fmi2Fatal} == int{fmi3Fatal});
fmi3Status v3(fmi2Status s) { return static_cast<fmi3Status>(s); }

// The co-simulation states (FMI 2.0 section 4.2.4; FMI 3.0 section 4.2.1, without event mode, where
// "step complete" is "step mode").
enum class State { Instantiated, InitializationMode, StepComplete, Terminated, Error };

const char* state_name(State s, int version) {
  switch (s) {
    case State::Instantiated: return "instantiated";
    case State::InitializationMode: return "initialization mode";
    case State::StepComplete: return version == 3 ? "step mode" : "step complete";
    case State::Terminated: return "terminated";
    case State::Error: return "error";
  }
  return "?";
}

// The importer's logger: FMI 2.0's (printf-like, with the instance name) or FMI 3.0's (a message).
struct Logger {
  std::string name;
  fmi2CallbackFunctions callbacks2{};  // FMI 2.0
  fmi3LogMessageCallback log3 = nullptr;  // FMI 3.0
  fmi3InstanceEnvironment environment3 = nullptr;
  void operator()(fmi2Status status, const char* category, const std::string& message) const {
    if (log3) log3(environment3, v3(status), category, message.c_str());
    else if (callbacks2.logger)
      callbacks2.logger(callbacks2.componentEnvironment, name.c_str(), status, category, "%s", message.c_str());
  }
};

struct Instance {
  Logger logger;
  int version = 2;  // the FMI version the importer speaks (the functions it instantiated with)
  bool logging = false;
  std::string resources;
  analysis::PreparedScenario prep;  // the packaged scenario with the parameters set so far
  std::unique_ptr<sim::Simulator> sim;
  State state = State::Instantiated;
  double start_time = 0.0;
  std::optional<double> tolerance;  // fmi2SetupExperiment's, kept when a parameter prepares the scenario again
  std::vector<double> inputs;  // values set by the importer (NaN: not set, the scenario's schedule acts)
  std::vector<capi::FmuParameter> params;  // the model description's parameters (value references after outputs)
  std::vector<double> param_values;        // NaN: not set, the packaged scenario's value acts
  bool failed = false;
  // Every call that changed the run since it started (an input set, an advance_to), from the inputs it
  // started with: replaying them on a new simulator gives the same run bit for bit (FMU states).
  struct Call {
    std::size_t input;  // the input set, or kAdvance
    double value;       // its value, or the end time of the advance
  };
  static constexpr std::size_t kAdvance = static_cast<std::size_t>(-1);
  std::vector<double> start_inputs;
  std::vector<Call> calls;

  void log(fmi2Status status, const char* category, const std::string& message) const {
    if (logging || status >= fmi2Discard) logger(status, category, message);
  }
  // The importer's name of one of the functions: "fmi2DoStep" or "fmi3DoStep" for "DoStep".
  std::string api(const char* function) const { return fmt::format("fmi{}{}", version, function); }
  fmi2Status error(const std::string& message) {
    log(fmi2Error, "logError", message);
    return fmi2Error;
  }
  std::size_t n_inputs() const { return prep.model->input_variables().size(); }
  std::size_t n_outputs() const { return prep.model->output_variables().size(); }
  std::size_t n_variables() const { return n_inputs() + n_outputs() + params.size(); }
  std::string scenario_file() const { return resources + "/" + capi::kFmuScenarioFile; }

  // Prepares the packaged scenario with the parameters set (as --set overrides: the same checks and
  // messages). ConfigError on a bad value; the instance is unchanged then.
  void prepare(const std::vector<double>& values) {
    std::vector<std::string> overrides;
    for (std::size_t k = 0; k < params.size(); ++k)
      if (!std::isnan(values[k])) overrides.push_back(fmt::format("{}={}", params[k].path, values[k]));
    auto p = analysis::prepare_scenario(scenario_file(), overrides);
    if (!p.impossible.empty())
      throw ConfigError(scenario_file(), "", "the scenario cannot be run with these parameters: " + p.impossible);
    if (p.model->input_variables().size() != n_inputs() || p.model->output_variables().size() != n_outputs())
      throw ConfigError(scenario_file(), "", "these parameters change the FMU's inputs or outputs: package it with --set instead");
    for (const auto& w : p.warnings) log(fmi2Warning, "logAll", "plausibility warning: " + w.text());
    if (tolerance) p.setup.integrator.relative_tolerance = *tolerance;
    sim.reset();  // it steps the model being replaced
    prep = std::move(p);
    param_values = values;
  }
};

Instance* as_instance(void* c) { return static_cast<Instance*>(c); }

// Runs `fn` on instance `c` in one of the `allowed` states; any exception becomes fmi2Error with its message.
// `function` is the name without its "fmi2"/"fmi3" prefix (messages carry the one the importer called).
template <class Fn>
fmi2Status guarded(void* c, const char* function, std::initializer_list<State> allowed, Fn&& fn) {
  Instance* in = as_instance(c);
  if (!in) return fmi2Error;
  try {
    bool ok = false;
    for (State s : allowed) ok = ok || s == in->state;
    if (!ok)
      return in->error(fmt::format("{}: not allowed in state '{}'", in->api(function), state_name(in->state, in->version)));
    return fn(*in);
  } catch (const std::exception& e) {
    return in->error(fmt::format("{}: {}", in->api(function), e.what()));
  } catch (...) {
    return in->error(fmt::format("{}: internal error", in->api(function)));
  }
}

// "file:///a/b%20c" or "file:/a/b" -> "/a/b c".
std::string path_of_uri(const std::string& uri) {
  std::string p = uri;
  if (p.rfind("file://", 0) == 0) {
    p = p.substr(7);
    if (p.rfind("localhost/", 0) == 0) p = p.substr(9);
  } else if (p.rfind("file:", 0) == 0) {
    p = p.substr(5);
  }
  std::string out;
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (p[k] == '%' && k + 2 < p.size()) {
      out.push_back(static_cast<char>(std::stoi(p.substr(k + 1, 2), nullptr, 16)));
      k += 2;
    } else {
      out.push_back(p[k]);
    }
  }
  while (out.size() > 1 && out.back() == '/') out.pop_back();
  return out;
}

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw ConfigError(path, "", "cannot read the FMU resource");
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

void check_refs(const Instance& in, const fmi2ValueReference vr[], std::size_t nvr) {
  if (nvr > 0 && !vr) throw ConfigError({}, "vr", "NULL value references");
  for (std::size_t k = 0; k < nvr; ++k)
    if (vr[k] >= in.n_variables())
      throw ConfigError({}, "vr", fmt::format("no variable with value reference {} (the FMU has {})", vr[k],
                                              in.n_variables()));
}

void start(Instance& in) {
  in.sim = capi::start_stepping(in.prep, in.start_time);
  in.failed = false;
  for (std::size_t k = 0; k < in.inputs.size(); ++k)
    if (!std::isnan(in.inputs[k])) in.sim->set_input(k, in.inputs[k]);
  in.start_inputs = in.inputs;
  in.calls.clear();
}

// An FMU state (fmi2GetFMUstate): what the instance was started with and every call since. The
// simulator's data (integrator history, the model's memory) is not copied: it is made again by
// replaying the calls on a new simulator, which the step API does identically (deterministic), so a
// restored run continues bit for bit as the saved one did; restoring costs the run up to that point.
struct SavedState {
  State state;
  double start_time;
  std::optional<double> tolerance;
  std::vector<double> inputs, param_values, start_inputs;
  std::vector<Instance::Call> calls;
  bool failed;
  bool started;
};

fmi2Status not_supported(void* c, const char* function) {
  Instance* in = as_instance(c);
  if (!in) return fmi2Error;
  return in->error(fmt::format("{}: not supported by this FMU (see its modelDescription.xml)", function));
}
}  // namespace

// The one implementation of each operation; the fmi2* and fmi3* functions below only translate arguments.
namespace {

// Makes an instance, or returns NULL after logging why. `resources` is the resources folder's path.
Instance* instantiate(const Logger& logger, int version, const char* token, const char* resources, bool logging) {
  const std::string fn = fmt::format("fmi{}{}", version, version == 3 ? "InstantiateCoSimulation" : "Instantiate");
  const char* token_name = version == 3 ? "instantiation token" : "GUID";
  auto log = [&](const std::string& m) { logger(fmi2Error, "logError", fn + ": " + m); };
  try {
    if (!resources) {
      log(fmt::format("{} is NULL (the FMU reads its scenario from its resources folder)",
                      version == 3 ? "resourcePath" : "fmuResourceLocation"));
      return nullptr;
    }
    auto in = std::make_unique<Instance>();
    in->logger = logger;
    in->version = version;
    in->logging = logging;
    in->resources = resources;
    std::string guid = read_text(in->resources + "/" + capi::kFmuGuidFile);
    while (!guid.empty() && (guid.back() == '\n' || guid.back() == '\r')) guid.pop_back();
    if (!token || guid != token) {
      log(fmt::format("{} '{}' does not match this FMU's '{}'", token_name, token ? token : "(NULL)", guid));
      return nullptr;
    }
    in->prep = analysis::prepare_scenario(in->scenario_file());
    if (!in->prep.impossible.empty()) {
      log("the scenario cannot be run: " + in->prep.impossible);
      return nullptr;
    }
    in->inputs.assign(in->n_inputs(), std::nan(""));
    in->params = capi::fmu_parameters(in->prep);
    in->param_values.assign(in->params.size(), std::nan(""));
    in->log(fmi2OK, "logAll", fmt::format("instantiated '{}' ({} model)", in->prep.setup.name, in->prep.setup.model));
    return in.release();
  } catch (const std::exception& e) {
    log(e.what());
  } catch (...) {
    log("internal error");
  }
  return nullptr;
}

fmi2Status set_debug_logging(void* c, bool on) {
  Instance* in = as_instance(c);
  if (!in) return fmi2Error;
  in->logging = on;
  return fmi2OK;
}

// Tolerance and start time (fmi2SetupExperiment; the first half of fmi3EnterInitializationMode).
fmi2Status setup_experiment(void* c, const char* function, bool tolerance_defined, double tolerance, double start_time) {
  return guarded(c, function, {State::Instantiated}, [&](Instance& in) {
    if (!std::isfinite(start_time)) return in.error(in.api(function) + ": startTime must be finite");
    if (tolerance_defined) {
      if (!(tolerance >= 1e-14 && tolerance <= 0.1))
        return in.error(fmt::format("{}: tolerance {} outside [1e-14, 0.1]", in.api(function), tolerance));
      in.prep.setup.integrator.relative_tolerance = tolerance;
      in.tolerance = tolerance;
    }
    in.start_time = start_time;
    return fmi2OK;
  });
}

fmi2Status enter_initialization_mode(void* c) {
  return guarded(c, "EnterInitializationMode", {State::Instantiated}, [&](Instance& in) {
    start(in);
    in.state = State::InitializationMode;
    return fmi2OK;
  });
}

fmi2Status exit_initialization_mode(void* c) {
  return guarded(c, "ExitInitializationMode", {State::InitializationMode}, [&](Instance& in) {
    in.state = State::StepComplete;
    return fmi2OK;
  });
}

fmi2Status terminate(void* c) {
  return guarded(c, "Terminate", {State::InitializationMode, State::StepComplete, State::Error}, [&](Instance& in) {
    in.state = State::Terminated;
    return fmi2OK;
  });
}

fmi2Status reset(void* c) {
  return guarded(c, "Reset",
                 {State::Instantiated, State::InitializationMode, State::StepComplete, State::Terminated, State::Error},
                 [&](Instance& in) {
                   in.sim.reset();
                   in.tolerance.reset();
                   if (std::any_of(in.param_values.begin(), in.param_values.end(), [](double v) { return !std::isnan(v); }))
                     in.prepare(std::vector<double>(in.params.size(), std::nan("")));  // the packaged values again
                   in.inputs.assign(in.n_inputs(), std::nan(""));
                   in.start_time = 0.0;
                   in.failed = false;
                   in.state = State::Instantiated;
                   return fmi2OK;
                 });
}

// `function` is "GetReal" or "GetFloat64"; FMI 3.0 also passes the size of `value` (one per reference).
fmi2Status get_reals(void* c, const char* function, const fmi2ValueReference vr[], size_t nvr, double value[],
                     size_t nvalues) {
  return guarded(c, function, {State::InitializationMode, State::StepComplete, State::Terminated, State::Error},
                 [&](Instance& in) {
                   check_refs(in, vr, nvr);
                   if (nvr > 0 && !value) return in.error(in.api(function) + ": NULL value array");
                   if (nvalues != nvr)
                     return in.error(fmt::format("{}: {} values for {} value references (every variable is a scalar)",
                                                 in.api(function), nvalues, nvr));
                   std::vector<double> y, scheduled(in.n_inputs());
                   in.prep.model->scheduled_inputs(in.sim->time(), scheduled);
                   const std::size_t nu = in.n_inputs(), ny = in.n_outputs();
                   for (std::size_t k = 0; k < nvr; ++k) {
                     if (vr[k] >= nu + ny) {  // a parameter: the value set, else the packaged scenario's
                       const std::size_t j = vr[k] - nu - ny;
                       value[k] = std::isnan(in.param_values[j]) ? in.params[j].start : in.param_values[j];
                       continue;
                     }
                     if (vr[k] < nu) {  // the value set, else the schedule's value acting now
                       const double u = in.sim->data().inputs[vr[k]];
                       value[k] = std::isnan(u) ? scheduled[vr[k]] : u;
                       continue;
                     }
                     if (y.empty()) y = in.sim->outputs();
                     value[k] = y[vr[k] - nu];
                   }
                   return fmi2OK;
                 });
}

fmi2Status set_reals(void* c, const char* function, const fmi2ValueReference vr[], size_t nvr, const double value[],
                     size_t nvalues) {
  return guarded(c, function, {State::Instantiated, State::InitializationMode, State::StepComplete},
                 [&](Instance& in) {
                   check_refs(in, vr, nvr);
                   if (nvr > 0 && !value) return in.error(in.api(function) + ": NULL value array");
                   if (nvalues != nvr)
                     return in.error(fmt::format("{}: {} values for {} value references (every variable is a scalar)",
                                                 in.api(function), nvalues, nvr));
                   const auto& vars = in.prep.model->input_variables();
                   const std::size_t nu = in.n_inputs(), ny = in.n_outputs();
                   auto name_of = [&](fmi2ValueReference r) {
                     return r < nu ? capi::fmu_variable_name(true, vars[r])
                                   : r < nu + ny ? capi::fmu_variable_name(false, in.prep.model->output_variables()[r - nu])
                                                 : capi::fmu_parameter_name(in.params[r - nu - ny]);
                   };
                   std::vector<double> params = in.param_values;
                   bool any_param = false;
                   for (std::size_t k = 0; k < nvr; ++k) {
                     if (vr[k] >= nu && vr[k] < nu + ny)
                       return in.error(fmt::format("{}: '{}' (value reference {}) is an output; only inputs "
                                                   "and parameters can be set",
                                                   in.api(function), name_of(vr[k]), vr[k]));
                     if (!std::isfinite(value[k]))
                       return in.error(fmt::format("{}: '{}': expected a finite value, got {}", in.api(function),
                                                   name_of(vr[k]), value[k]));
                     if (vr[k] >= nu + ny) {
                       // Fixed parameters: before the first step only (variability "fixed").
                       if (in.state == State::StepComplete)
                         return in.error(fmt::format("{}: '{}' is a fixed parameter: set it before "
                                                     "{} (or after {})",
                                                     in.api(function), name_of(vr[k]), in.api("ExitInitializationMode"),
                                                     in.api("Reset")));
                       params[vr[k] - nu - ny] = value[k];
                       any_param = true;
                     }
                   }
                   if (any_param) {  // checked and applied as --set overrides; a bad value changes nothing
                     const bool running = in.sim != nullptr;
                     try {
                       in.prepare(params);
                     } catch (const ConfigError& e) {
                       return in.error(fmt::format("{}: {}", in.api(function), e.what()));
                     }
                     if (running) start(in);  // in initialization mode: the run starts again with them
                   }
                   for (std::size_t k = 0; k < nvr; ++k) {
                     if (vr[k] >= nu) continue;
                     if (in.sim) {
                       in.sim->set_input(vr[k], value[k]);  // range checked here (ConfigError)
                       in.calls.push_back({vr[k], value[k]});
                     }
                     in.inputs[vr[k]] = value[k];
                   }
                   return fmi2OK;
                 });
}

// One communication step. fmi2Discard (logged with the reason) when the run has ended at a terminal
// verdict, in this step or before.
fmi2Status do_step(void* c, double current, double step) {
  return guarded(c, "DoStep", {State::StepComplete}, [&](Instance& in) {
    sim::Simulator& s = *in.sim;
    const std::string fn = in.api("DoStep");
    if (!(step >= 0.0) || !std::isfinite(step))
      return in.error(fmt::format("{}: expected a communication step size >= 0 s, got {}", fn, step));
    if (!(std::abs(current - s.time()) <= 1e-9 * (1.0 + std::abs(s.time()))))
      return in.error(fmt::format("{}: the communication point {} s is not the FMU's time {} s", fn, current, s.time()));
    if (in.failed) return in.error(fn + ": the run failed before: " + s.message());
    auto ended = [&] {
      in.log(fmi2Discard, "logStatusDiscard",
             fmt::format("{}: the run ended at t = {:g} s: {}", fn, s.time(), s.verdict().reason));
      return fmi2Discard;
    };
    if (s.ended()) return ended();
    in.calls.push_back({Instance::kAdvance, current + step});
    if (!s.advance_to(current + step)) {
      in.failed = true;
      in.state = State::Error;
      return in.error(fn + ": " + s.message());
    }
    return s.ended() ? ended() : fmi2OK;
  });
}

fmi2Status get_state(void* c, void** FMUstate) {
  return guarded(c, "GetFMUstate",
                 {State::Instantiated, State::InitializationMode, State::StepComplete, State::Terminated},
                 [&](Instance& in) {
                   if (!FMUstate) return in.error(in.api("GetFMUstate") + ": NULL FMUstate pointer");
                   auto saved = std::make_unique<SavedState>(SavedState{in.state, in.start_time, in.tolerance, in.inputs,
                                                                        in.param_values, in.start_inputs, in.calls,
                                                                        in.failed, in.sim != nullptr});
                   // A state given back is overwritten (the standard lets the FMU reuse it).
                   delete static_cast<SavedState*>(*FMUstate);
                   *FMUstate = saved.release();
                   return fmi2OK;
                 });
}

fmi2Status set_state(void* c, void* FMUstate) {
  return guarded(c, "SetFMUstate",
                 {State::Instantiated, State::InitializationMode, State::StepComplete, State::Terminated, State::Error},
                 [&](Instance& in) {
                   if (!FMUstate) return in.error(in.api("SetFMUstate") + ": NULL FMUstate");
                   const SavedState& saved = *static_cast<const SavedState*>(FMUstate);
                   if (saved.param_values != in.param_values || saved.tolerance != in.tolerance) {
                     in.tolerance = saved.tolerance;
                     in.prepare(saved.param_values);  // the model as it was (its checks passed then)
                   }
                   in.sim.reset();
                   in.start_time = saved.start_time;
                   in.inputs = saved.start_inputs;
                   if (saved.started) {
                     start(in);  // the run replayed: the same calls on a new simulator
                     for (const auto& call : saved.calls) {
                       if (call.input != Instance::kAdvance) in.sim->set_input(call.input, call.value);
                       else if (!in.sim->advance_to(call.value)) break;
                       in.calls.push_back(call);
                     }
                   }
                   in.inputs = saved.inputs;
                   in.failed = saved.failed;
                   in.state = saved.state;
                   return fmi2OK;
                 });
}

fmi2Status free_state(void* c, void** FMUstate) {
  if (!as_instance(c)) return fmi2Error;
  if (FMUstate) {
    delete static_cast<SavedState*>(*FMUstate);
    *FMUstate = nullptr;
  }
  return fmi2OK;
}

// Access to variables of a type the FMU has none of: only empty requests succeed.
fmi2Status no_variables(void* c, const char* function, size_t nvr) {
  Instance* in = as_instance(c);
  if (!in) return fmi2Error;
  return nvr == 0 ? fmi2OK : in->error(in->api(function) + ": the FMU has no such variables");
}
}  // namespace

// ---- FMI 2.0 ----

const char* fmi2GetTypesPlatform(void) { return "default"; }
const char* fmi2GetVersion(void) { return "2.0"; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t, const fmi2String[]) {
  return set_debug_logging(c, loggingOn != fmi2False);
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions* functions,
                              fmi2Boolean, fmi2Boolean loggingOn) {
  if (!functions || !functions->logger) return nullptr;  // the standard requires a logger
  Logger logger;
  logger.name = instanceName ? instanceName : "";
  logger.callbacks2 = *functions;
  if (fmuType != fmi2CoSimulation) {
    logger(fmi2Error, "logError", "fmi2Instantiate: this FMU supports co-simulation only");
    return nullptr;
  }
  std::string resources;
  if (fmuResourceLocation) {
    try {
      resources = path_of_uri(fmuResourceLocation);
    } catch (const std::exception&) {
      logger(fmi2Error, "logError", std::string("fmi2Instantiate: not a file URI: ") + fmuResourceLocation);
      return nullptr;
    }
  }
  return instantiate(logger, 2, fmuGUID, fmuResourceLocation ? resources.c_str() : nullptr, loggingOn != fmi2False);
}

void fmi2FreeInstance(fmi2Component c) { delete as_instance(c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance, fmi2Real startTime,
                               fmi2Boolean, fmi2Real) {
  return setup_experiment(c, "SetupExperiment", toleranceDefined != fmi2False, tolerance, startTime);
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { return enter_initialization_mode(c); }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { return exit_initialization_mode(c); }
fmi2Status fmi2Terminate(fmi2Component c) { return terminate(c); }
fmi2Status fmi2Reset(fmi2Component c) { return reset(c); }

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
  return get_reals(c, "GetReal", vr, nvr, value, nvr);
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
  return set_reals(c, "SetReal", vr, nvr, value, nvr);
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize, fmi2Boolean) {
  return do_step(c, currentCommunicationPoint, communicationStepSize);
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind kind, fmi2Boolean* value) {
  return guarded(c, "GetBooleanStatus", {State::StepComplete, State::Terminated, State::Error}, [&](Instance& in) {
    if (kind != fmi2Terminated || !value) return fmi2Discard;
    *value = in.sim && in.sim->ended() ? fmi2True : fmi2False;
    return fmi2OK;
  });
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind kind, fmi2Real* value) {
  return guarded(c, "GetRealStatus", {State::StepComplete, State::Terminated, State::Error}, [&](Instance& in) {
    if (kind != fmi2LastSuccessfulTime || !value) return fmi2Discard;
    *value = in.sim->time();
    return fmi2OK;
  });
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind, fmi2Status*) {
  return as_instance(c) ? fmi2Discard : fmi2Error;  // no asynchronous steps: nothing is pending
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind, fmi2Integer*) {
  return as_instance(c) ? fmi2Discard : fmi2Error;
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind, fmi2String*) {
  return as_instance(c) ? fmi2Discard : fmi2Error;
}

// No Integer, Boolean or String variables.
#define TRACKDYN_NO_VARIABLES(T, type)                                                              \
  fmi2Status fmi2Get##T(fmi2Component c, const fmi2ValueReference[], size_t nvr, type[]) {         \
    return no_variables(c, "Get" #T, nvr);                                                         \
  }                                                                                                \
  fmi2Status fmi2Set##T(fmi2Component c, const fmi2ValueReference[], size_t nvr, const type[]) {   \
    return no_variables(c, "Set" #T, nvr);                                                         \
  }
TRACKDYN_NO_VARIABLES(Integer, fmi2Integer)
TRACKDYN_NO_VARIABLES(Boolean, fmi2Boolean)
TRACKDYN_NO_VARIABLES(String, fmi2String)
#undef TRACKDYN_NO_VARIABLES

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate* FMUstate) { return get_state(c, FMUstate); }
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) { return set_state(c, FMUstate); }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* FMUstate) { return free_state(c, FMUstate); }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate, size_t*) {
  return not_supported(c, "fmi2SerializedFMUstateSize");
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate, fmi2Byte[], size_t) {
  return not_supported(c, "fmi2SerializeFMUstate");
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte[], size_t, fmi2FMUstate*) {
  return not_supported(c, "fmi2DeSerializeFMUstate");
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2ValueReference[],
                                        size_t, const fmi2Real[], fmi2Real[]) {
  return not_supported(c, "fmi2GetDirectionalDerivative");
}
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2Integer[],
                                       const fmi2Real[]) {
  return not_supported(c, "fmi2SetRealInputDerivatives");
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2Integer[],
                                        fmi2Real[]) {
  return not_supported(c, "fmi2GetRealOutputDerivatives");
}
fmi2Status fmi2CancelStep(fmi2Component c) { return not_supported(c, "fmi2CancelStep"); }

// ---- FMI 3.0 (co-simulation without event mode, early return or intermediate update) ----

const char* fmi3GetVersion(void) { return "3.0"; }

fmi3Status fmi3SetDebugLogging(fmi3Instance c, fmi3Boolean loggingOn, size_t, const fmi3String[]) {
  return v3(set_debug_logging(c, loggingOn));
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
                                         fmi3Boolean, fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
                                         fmi3Boolean, const fmi3ValueReference[], size_t,
                                         fmi3InstanceEnvironment instanceEnvironment, fmi3LogMessageCallback logMessage,
                                         fmi3IntermediateUpdateCallback) {
  Logger logger;
  logger.name = instanceName ? instanceName : "";
  logger.log3 = logMessage;  // optional in FMI 3.0: without it nothing is logged
  logger.environment3 = instanceEnvironment;
  if (eventModeUsed) {
    logger(fmi2Error, "logError",
           "fmi3InstantiateCoSimulation: this FMU has no event mode (hasEventMode=\"false\"): eventModeUsed must be false");
    return nullptr;
  }
  // A native path, with or without its trailing separator.
  std::string resources = resourcePath ? resourcePath : "";
  while (resources.size() > 1 && resources.back() == '/') resources.pop_back();
  return instantiate(logger, 3, instantiationToken, resourcePath ? resources.c_str() : nullptr, loggingOn);
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String, fmi3String, fmi3String, fmi3Boolean, fmi3Boolean,
                                          fmi3InstanceEnvironment instanceEnvironment, fmi3LogMessageCallback logMessage) {
  if (logMessage)
    logMessage(instanceEnvironment, fmi3Error, "logError", "fmi3InstantiateModelExchange: this FMU supports co-simulation only");
  return nullptr;
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String, fmi3String, fmi3String, fmi3Boolean, fmi3Boolean,
                                               fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback,
                                               fmi3LockPreemptionCallback, fmi3UnlockPreemptionCallback) {
  if (logMessage)
    logMessage(instanceEnvironment, fmi3Error, "logError",
               "fmi3InstantiateScheduledExecution: this FMU supports co-simulation only");
  return nullptr;
}

void fmi3FreeInstance(fmi3Instance c) { delete as_instance(c); }

fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean, fmi3Float64) {
  const fmi2Status s = setup_experiment(c, "EnterInitializationMode", toleranceDefined, tolerance, startTime);
  return v3(s == fmi2OK ? enter_initialization_mode(c) : s);
}
fmi3Status fmi3ExitInitializationMode(fmi3Instance c) { return v3(exit_initialization_mode(c)); }
fmi3Status fmi3Terminate(fmi3Instance c) { return v3(terminate(c)); }
fmi3Status fmi3Reset(fmi3Instance c) { return v3(reset(c)); }

fmi3Status fmi3GetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 values[], size_t nValues) {
  return v3(get_reals(c, "GetFloat64", vr, nvr, values, nValues));
}
fmi3Status fmi3SetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3Float64 values[],
                          size_t nValues) {
  return v3(set_reals(c, "SetFloat64", vr, nvr, values, nValues));
}

fmi3Status fmi3DoStep(fmi3Instance c, fmi3Float64 currentCommunicationPoint, fmi3Float64 communicationStepSize,
                      fmi3Boolean, fmi3Boolean* eventHandlingNeeded, fmi3Boolean* terminateSimulation,
                      fmi3Boolean* earlyReturn, fmi3Float64* lastSuccessfulTime) {
  Instance* in = as_instance(c);
  if (!in) return fmi3Error;
  if (!eventHandlingNeeded || !terminateSimulation || !earlyReturn || !lastSuccessfulTime)
    return v3(in->error("fmi3DoStep: NULL output argument (eventHandlingNeeded, terminateSimulation, earlyReturn, "
                        "lastSuccessfulTime)"));
  const fmi2Status s = do_step(c, currentCommunicationPoint, communicationStepSize);
  *eventHandlingNeeded = false;
  *earlyReturn = false;
  // A terminal verdict ends the run: fmi3Discard with terminateSimulation, at the time it was reached.
  *terminateSimulation = in->sim && in->sim->ended();
  *lastSuccessfulTime = in->sim ? in->sim->time() : currentCommunicationPoint;
  return v3(s);
}

// Variables of other types: the FMU has none.
#define TRACKDYN_NO_VARIABLES(T)                                                                              \
  fmi3Status fmi3Get##T(fmi3Instance c, const fmi3ValueReference[], size_t nvr, fmi3##T[], size_t) {          \
    return v3(no_variables(c, "Get" #T, nvr));                                                                \
  }                                                                                                           \
  fmi3Status fmi3Set##T(fmi3Instance c, const fmi3ValueReference[], size_t nvr, const fmi3##T[], size_t) {    \
    return v3(no_variables(c, "Set" #T, nvr));                                                                \
  }
TRACKDYN_NO_VARIABLES(Float32)
TRACKDYN_NO_VARIABLES(Int8)
TRACKDYN_NO_VARIABLES(UInt8)
TRACKDYN_NO_VARIABLES(Int16)
TRACKDYN_NO_VARIABLES(UInt16)
TRACKDYN_NO_VARIABLES(Int32)
TRACKDYN_NO_VARIABLES(UInt32)
TRACKDYN_NO_VARIABLES(Int64)
TRACKDYN_NO_VARIABLES(UInt64)
TRACKDYN_NO_VARIABLES(Boolean)
TRACKDYN_NO_VARIABLES(String)
#undef TRACKDYN_NO_VARIABLES
fmi3Status fmi3GetBinary(fmi3Instance c, const fmi3ValueReference[], size_t nvr, size_t[], fmi3Binary[], size_t) {
  return v3(no_variables(c, "GetBinary", nvr));
}
fmi3Status fmi3SetBinary(fmi3Instance c, const fmi3ValueReference[], size_t nvr, const size_t[], const fmi3Binary[],
                         size_t) {
  return v3(no_variables(c, "SetBinary", nvr));
}
fmi3Status fmi3GetClock(fmi3Instance c, const fmi3ValueReference[], size_t nvr, fmi3Clock[]) {
  return v3(no_variables(c, "GetClock", nvr));
}
fmi3Status fmi3SetClock(fmi3Instance c, const fmi3ValueReference[], size_t nvr, const fmi3Clock[]) {
  return v3(no_variables(c, "SetClock", nvr));
}

fmi3Status fmi3GetFMUState(fmi3Instance c, fmi3FMUState* FMUState) { return v3(get_state(c, FMUState)); }
fmi3Status fmi3SetFMUState(fmi3Instance c, fmi3FMUState FMUState) { return v3(set_state(c, FMUState)); }
fmi3Status fmi3FreeFMUState(fmi3Instance c, fmi3FMUState* FMUState) { return v3(free_state(c, FMUState)); }

// What the model description declares absent (no event mode, clocks, serialisation, derivatives).
fmi3Status fmi3EnterEventMode(fmi3Instance c) { return v3(not_supported(c, "fmi3EnterEventMode")); }
fmi3Status fmi3EnterStepMode(fmi3Instance c) { return v3(not_supported(c, "fmi3EnterStepMode")); }
fmi3Status fmi3EnterConfigurationMode(fmi3Instance c) { return v3(not_supported(c, "fmi3EnterConfigurationMode")); }
fmi3Status fmi3ExitConfigurationMode(fmi3Instance c) { return v3(not_supported(c, "fmi3ExitConfigurationMode")); }
fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance c) { return v3(not_supported(c, "fmi3EvaluateDiscreteStates")); }
fmi3Status fmi3UpdateDiscreteStates(fmi3Instance c, fmi3Boolean*, fmi3Boolean*, fmi3Boolean*, fmi3Boolean*, fmi3Boolean*,
                                    fmi3Float64*) {
  return v3(not_supported(c, "fmi3UpdateDiscreteStates"));
}
fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance c, fmi3ValueReference, size_t*) {
  return v3(not_supported(c, "fmi3GetNumberOfVariableDependencies"));
}
fmi3Status fmi3GetVariableDependencies(fmi3Instance c, fmi3ValueReference, size_t[], fmi3ValueReference[], size_t[],
                                       fmi3DependencyKind[], size_t) {
  return v3(not_supported(c, "fmi3GetVariableDependencies"));
}
fmi3Status fmi3SerializedFMUStateSize(fmi3Instance c, fmi3FMUState, size_t*) {
  return v3(not_supported(c, "fmi3SerializedFMUStateSize"));
}
fmi3Status fmi3SerializeFMUState(fmi3Instance c, fmi3FMUState, fmi3Byte[], size_t) {
  return v3(not_supported(c, "fmi3SerializeFMUState"));
}
fmi3Status fmi3DeserializeFMUState(fmi3Instance c, const fmi3Byte[], size_t, fmi3FMUState*) {
  return v3(not_supported(c, "fmi3DeserializeFMUState"));
}
fmi3Status fmi3GetDirectionalDerivative(fmi3Instance c, const fmi3ValueReference[], size_t, const fmi3ValueReference[],
                                        size_t, const fmi3Float64[], size_t, fmi3Float64[], size_t) {
  return v3(not_supported(c, "fmi3GetDirectionalDerivative"));
}
fmi3Status fmi3GetAdjointDerivative(fmi3Instance c, const fmi3ValueReference[], size_t, const fmi3ValueReference[],
                                    size_t, const fmi3Float64[], size_t, fmi3Float64[], size_t) {
  return v3(not_supported(c, "fmi3GetAdjointDerivative"));
}
fmi3Status fmi3GetOutputDerivatives(fmi3Instance c, const fmi3ValueReference[], size_t, const fmi3Int32[], fmi3Float64[],
                                    size_t) {
  return v3(not_supported(c, "fmi3GetOutputDerivatives"));
}
#define TRACKDYN_NO_CLOCKS(fn, ...) \
  fmi3Status fn(fmi3Instance c, const fmi3ValueReference[], size_t, __VA_ARGS__) { return v3(not_supported(c, #fn)); }
TRACKDYN_NO_CLOCKS(fmi3GetIntervalDecimal, fmi3Float64[], fmi3IntervalQualifier[])
TRACKDYN_NO_CLOCKS(fmi3GetIntervalFraction, fmi3UInt64[], fmi3UInt64[], fmi3IntervalQualifier[])
TRACKDYN_NO_CLOCKS(fmi3GetShiftDecimal, fmi3Float64[])
TRACKDYN_NO_CLOCKS(fmi3GetShiftFraction, fmi3UInt64[], fmi3UInt64[])
TRACKDYN_NO_CLOCKS(fmi3SetIntervalDecimal, const fmi3Float64[])
TRACKDYN_NO_CLOCKS(fmi3SetIntervalFraction, const fmi3UInt64[], const fmi3UInt64[])
TRACKDYN_NO_CLOCKS(fmi3SetShiftDecimal, const fmi3Float64[])
TRACKDYN_NO_CLOCKS(fmi3SetShiftFraction, const fmi3UInt64[], const fmi3UInt64[])
#undef TRACKDYN_NO_CLOCKS
