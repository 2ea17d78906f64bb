// An FMI 2.0 co-simulation FMU of any scenario (`trackdyn fmu`, docs/cosimulation.md): the binary in
// binaries/linux64/<model>.so. It reads the resolved scenario from the FMU's resources folder and steps it
// with the step API, as the C interface does (capi/stepping.hpp). Misuse (a call in the wrong state, a
// negative step, a set of an output, NaN) is fmi2Error with a logged message; no exception leaves it.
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
#include "stepping.hpp"
#include "trackdyn/core/error.hpp"
#include "trackdyn/scenarios/registry.hpp"

#define FMI2_EXPORT extern "C" __attribute__((visibility("default")))

FMI2_EXPORT fmi2GetTypesPlatformTYPE fmi2GetTypesPlatform;
FMI2_EXPORT fmi2GetVersionTYPE fmi2GetVersion;
FMI2_EXPORT fmi2SetDebugLoggingTYPE fmi2SetDebugLogging;
FMI2_EXPORT fmi2InstantiateTYPE fmi2Instantiate;
FMI2_EXPORT fmi2FreeInstanceTYPE fmi2FreeInstance;
FMI2_EXPORT fmi2SetupExperimentTYPE fmi2SetupExperiment;
FMI2_EXPORT fmi2EnterInitializationModeTYPE fmi2EnterInitializationMode;
FMI2_EXPORT fmi2ExitInitializationModeTYPE fmi2ExitInitializationMode;
FMI2_EXPORT fmi2TerminateTYPE fmi2Terminate;
FMI2_EXPORT fmi2ResetTYPE fmi2Reset;
FMI2_EXPORT fmi2GetRealTYPE fmi2GetReal;
FMI2_EXPORT fmi2GetIntegerTYPE fmi2GetInteger;
FMI2_EXPORT fmi2GetBooleanTYPE fmi2GetBoolean;
FMI2_EXPORT fmi2GetStringTYPE fmi2GetString;
FMI2_EXPORT fmi2SetRealTYPE fmi2SetReal;
FMI2_EXPORT fmi2SetIntegerTYPE fmi2SetInteger;
FMI2_EXPORT fmi2SetBooleanTYPE fmi2SetBoolean;
FMI2_EXPORT fmi2SetStringTYPE fmi2SetString;
FMI2_EXPORT fmi2GetFMUstateTYPE fmi2GetFMUstate;
FMI2_EXPORT fmi2SetFMUstateTYPE fmi2SetFMUstate;
FMI2_EXPORT fmi2FreeFMUstateTYPE fmi2FreeFMUstate;
FMI2_EXPORT fmi2SerializedFMUstateSizeTYPE fmi2SerializedFMUstateSize;
FMI2_EXPORT fmi2SerializeFMUstateTYPE fmi2SerializeFMUstate;
FMI2_EXPORT fmi2DeSerializeFMUstateTYPE fmi2DeSerializeFMUstate;
FMI2_EXPORT fmi2GetDirectionalDerivativeTYPE fmi2GetDirectionalDerivative;
FMI2_EXPORT fmi2SetRealInputDerivativesTYPE fmi2SetRealInputDerivatives;
FMI2_EXPORT fmi2GetRealOutputDerivativesTYPE fmi2GetRealOutputDerivatives;
FMI2_EXPORT fmi2DoStepTYPE fmi2DoStep;
FMI2_EXPORT fmi2CancelStepTYPE fmi2CancelStep;
FMI2_EXPORT fmi2GetStatusTYPE fmi2GetStatus;
FMI2_EXPORT fmi2GetRealStatusTYPE fmi2GetRealStatus;
FMI2_EXPORT fmi2GetIntegerStatusTYPE fmi2GetIntegerStatus;
FMI2_EXPORT fmi2GetBooleanStatusTYPE fmi2GetBooleanStatus;
FMI2_EXPORT fmi2GetStringStatusTYPE fmi2GetStringStatus;

using namespace trackdyn;

namespace {
// The FMI 2.0 co-simulation states (standard, section 4.2.4).
enum class State { Instantiated, InitializationMode, StepComplete, Terminated, Error };

const char* state_name(State s) {
  switch (s) {
    case State::Instantiated: return "instantiated";
    case State::InitializationMode: return "initialization mode";
    case State::StepComplete: return "step complete";
    case State::Terminated: return "terminated";
    case State::Error: return "error";
  }
  return "?";
}

struct Instance {
  std::string name;
  fmi2CallbackFunctions callbacks{};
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
    if (callbacks.logger && (logging || status >= fmi2Discard))
      callbacks.logger(callbacks.componentEnvironment, name.c_str(), status, category, "%s", message.c_str());
  }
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

Instance* as_instance(fmi2Component c) { return static_cast<Instance*>(c); }

// Runs `fn` on instance `c` in one of the `allowed` states; any exception becomes fmi2Error with its message.
template <class Fn>
fmi2Status guarded(fmi2Component c, const char* function, std::initializer_list<State> allowed, Fn&& fn) {
  Instance* in = as_instance(c);
  if (!in) return fmi2Error;
  try {
    bool ok = false;
    for (State s : allowed) ok = ok || s == in->state;
    if (!ok) return in->error(fmt::format("{}: not allowed in state '{}'", function, state_name(in->state)));
    return fn(*in);
  } catch (const std::exception& e) {
    return in->error(fmt::format("{}: {}", function, e.what()));
  } catch (...) {
    return in->error(fmt::format("{}: internal error", function));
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

fmi2Status not_supported(fmi2Component c, const char* function) {
  Instance* in = as_instance(c);
  if (!in) return fmi2Error;
  return in->error(fmt::format("{}: not supported by this FMU (see its modelDescription.xml)", function));
}
}  // namespace

const char* fmi2GetTypesPlatform(void) { return "default"; }
const char* fmi2GetVersion(void) { return "2.0"; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t, const fmi2String[]) {
  Instance* in = as_instance(c);
  if (!in) return fmi2Error;
  in->logging = loggingOn != fmi2False;
  return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions* functions,
                              fmi2Boolean, fmi2Boolean loggingOn) {
  if (!functions || !functions->logger) return nullptr;  // the standard requires a logger
  auto log = [&](const std::string& m) {
    functions->logger(functions->componentEnvironment, instanceName ? instanceName : "", fmi2Error, "logError", "%s",
                      m.c_str());
  };
  try {
    if (fmuType != fmi2CoSimulation) {
      log("fmi2Instantiate: this FMU supports co-simulation only");
      return nullptr;
    }
    if (!fmuResourceLocation) {
      log("fmi2Instantiate: fmuResourceLocation is NULL (the FMU reads its scenario from its resources folder)");
      return nullptr;
    }
    auto in = std::make_unique<Instance>();
    in->name = instanceName ? instanceName : "";
    in->callbacks = *functions;
    in->logging = loggingOn != fmi2False;
    in->resources = path_of_uri(fmuResourceLocation);
    std::string guid = read_text(in->resources + "/" + capi::kFmuGuidFile);
    while (!guid.empty() && (guid.back() == '\n' || guid.back() == '\r')) guid.pop_back();
    if (!fmuGUID || guid != fmuGUID) {
      log(fmt::format("fmi2Instantiate: GUID '{}' does not match this FMU's '{}'", fmuGUID ? fmuGUID : "(NULL)", guid));
      return nullptr;
    }
    in->prep = analysis::prepare_scenario(in->scenario_file());
    if (!in->prep.impossible.empty()) {
      log("fmi2Instantiate: the scenario cannot be run: " + in->prep.impossible);
      return nullptr;
    }
    in->inputs.assign(in->n_inputs(), std::nan(""));
    in->params = capi::fmu_parameters(in->prep);
    in->param_values.assign(in->params.size(), std::nan(""));
    in->log(fmi2OK, "logAll", fmt::format("instantiated '{}' ({} model)", in->prep.setup.name, in->prep.setup.model));
    return in.release();
  } catch (const std::exception& e) {
    log(std::string("fmi2Instantiate: ") + e.what());
  } catch (...) {
    log("fmi2Instantiate: internal error");
  }
  return nullptr;
}

void fmi2FreeInstance(fmi2Component c) { delete as_instance(c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance, fmi2Real startTime,
                               fmi2Boolean, fmi2Real) {
  return guarded(c, "fmi2SetupExperiment", {State::Instantiated}, [&](Instance& in) {
    if (!std::isfinite(startTime)) return in.error("fmi2SetupExperiment: startTime must be finite");
    if (toleranceDefined) {
      if (!(tolerance >= 1e-14 && tolerance <= 0.1))
        return in.error(fmt::format("fmi2SetupExperiment: tolerance {} outside [1e-14, 0.1]", tolerance));
      in.prep.setup.integrator.relative_tolerance = tolerance;
      in.tolerance = tolerance;
    }
    in.start_time = startTime;
    return fmi2OK;
  });
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
  return guarded(c, "fmi2EnterInitializationMode", {State::Instantiated}, [&](Instance& in) {
    start(in);
    in.state = State::InitializationMode;
    return fmi2OK;
  });
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
  return guarded(c, "fmi2ExitInitializationMode", {State::InitializationMode}, [&](Instance& in) {
    in.state = State::StepComplete;
    return fmi2OK;
  });
}

fmi2Status fmi2Terminate(fmi2Component c) {
  return guarded(c, "fmi2Terminate", {State::InitializationMode, State::StepComplete, State::Error}, [&](Instance& in) {
    in.state = State::Terminated;
    return fmi2OK;
  });
}

fmi2Status fmi2Reset(fmi2Component c) {
  return guarded(c, "fmi2Reset",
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

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
  return guarded(c, "fmi2GetReal", {State::InitializationMode, State::StepComplete, State::Terminated, State::Error},
                 [&](Instance& in) {
                   check_refs(in, vr, nvr);
                   if (nvr > 0 && !value) return in.error("fmi2GetReal: NULL value array");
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

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
  return guarded(c, "fmi2SetReal", {State::Instantiated, State::InitializationMode, State::StepComplete},
                 [&](Instance& in) {
                   check_refs(in, vr, nvr);
                   if (nvr > 0 && !value) return in.error("fmi2SetReal: NULL value array");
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
                       return in.error(fmt::format("fmi2SetReal: '{}' (value reference {}) is an output; only inputs "
                                                   "and parameters can be set",
                                                   name_of(vr[k]), vr[k]));
                     if (!std::isfinite(value[k]))
                       return in.error(fmt::format("fmi2SetReal: '{}': expected a finite value, got {}", name_of(vr[k]),
                                                   value[k]));
                     if (vr[k] >= nu + ny) {
                       // Fixed parameters: before the first step only (FMI 2.0, variability "fixed").
                       if (in.state == State::StepComplete)
                         return in.error(fmt::format("fmi2SetReal: '{}' is a fixed parameter: set it before "
                                                     "fmi2ExitInitializationMode (or after fmi2Reset)",
                                                     name_of(vr[k])));
                       params[vr[k] - nu - ny] = value[k];
                       any_param = true;
                     }
                   }
                   if (any_param) {  // checked and applied as --set overrides; a bad value changes nothing
                     const bool running = in.sim != nullptr;
                     try {
                       in.prepare(params);
                     } catch (const ConfigError& e) {
                       return in.error(fmt::format("fmi2SetReal: {}", e.what()));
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

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize, fmi2Boolean) {
  return guarded(c, "fmi2DoStep", {State::StepComplete}, [&](Instance& in) {
    sim::Simulator& s = *in.sim;
    if (!(communicationStepSize >= 0.0) || !std::isfinite(communicationStepSize))
      return in.error(fmt::format("fmi2DoStep: expected a communication step size >= 0 s, got {}", communicationStepSize));
    if (!(std::abs(currentCommunicationPoint - s.time()) <= 1e-9 * (1.0 + std::abs(s.time()))))
      return in.error(fmt::format("fmi2DoStep: the communication point {} s is not the FMU's time {} s",
                                  currentCommunicationPoint, s.time()));
    if (in.failed) return in.error("fmi2DoStep: the run failed before: " + s.message());
    if (s.ended()) {
      in.log(fmi2Discard, "logStatusDiscard",
             fmt::format("fmi2DoStep: the run ended at t = {:g} s: {}", s.time(), s.verdict().reason));
      return fmi2Discard;
    }
    in.calls.push_back({Instance::kAdvance, currentCommunicationPoint + communicationStepSize});
    if (!s.advance_to(currentCommunicationPoint + communicationStepSize)) {
      in.failed = true;
      in.state = State::Error;
      return in.error("fmi2DoStep: " + s.message());
    }
    if (s.ended()) {
      in.log(fmi2Discard, "logStatusDiscard",
             fmt::format("fmi2DoStep: the run ended at t = {:g} s: {}", s.time(), s.verdict().reason));
      return fmi2Discard;
    }
    return fmi2OK;
  });
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind kind, fmi2Boolean* value) {
  return guarded(c, "fmi2GetBooleanStatus", {State::StepComplete, State::Terminated, State::Error}, [&](Instance& in) {
    if (kind != fmi2Terminated || !value) return fmi2Discard;
    *value = in.sim && in.sim->ended() ? fmi2True : fmi2False;
    return fmi2OK;
  });
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind kind, fmi2Real* value) {
  return guarded(c, "fmi2GetRealStatus", {State::StepComplete, State::Terminated, State::Error}, [&](Instance& in) {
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

// No Integer, Boolean or String variables: only empty requests succeed.
#define TRACKDYN_NO_VARIABLES(fn, type)                                                         \
  fmi2Status fn(fmi2Component c, const fmi2ValueReference[], size_t nvr, type) {                \
    if (!as_instance(c)) return fmi2Error;                                                      \
    return nvr == 0 ? fmi2OK : as_instance(c)->error(#fn ": the FMU has no such variables");    \
  }
TRACKDYN_NO_VARIABLES(fmi2GetInteger, fmi2Integer[])
TRACKDYN_NO_VARIABLES(fmi2GetBoolean, fmi2Boolean[])
TRACKDYN_NO_VARIABLES(fmi2GetString, fmi2String[])
TRACKDYN_NO_VARIABLES(fmi2SetInteger, const fmi2Integer[])
TRACKDYN_NO_VARIABLES(fmi2SetBoolean, const fmi2Boolean[])
TRACKDYN_NO_VARIABLES(fmi2SetString, const fmi2String[])
#undef TRACKDYN_NO_VARIABLES

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate* FMUstate) {
  return guarded(c, "fmi2GetFMUstate",
                 {State::Instantiated, State::InitializationMode, State::StepComplete, State::Terminated},
                 [&](Instance& in) {
                   if (!FMUstate) return in.error("fmi2GetFMUstate: NULL FMUstate pointer");
                   auto saved = std::make_unique<SavedState>(SavedState{in.state, in.start_time, in.tolerance, in.inputs,
                                                                        in.param_values, in.start_inputs, in.calls,
                                                                        in.failed, in.sim != nullptr});
                   // A state given back is overwritten (the standard lets the FMU reuse it).
                   delete static_cast<SavedState*>(*FMUstate);
                   *FMUstate = saved.release();
                   return fmi2OK;
                 });
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
  return guarded(c, "fmi2SetFMUstate",
                 {State::Instantiated, State::InitializationMode, State::StepComplete, State::Terminated, State::Error},
                 [&](Instance& in) {
                   if (!FMUstate) return in.error("fmi2SetFMUstate: NULL FMUstate");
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

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* FMUstate) {
  if (!as_instance(c)) return fmi2Error;
  if (FMUstate) {
    delete static_cast<SavedState*>(*FMUstate);
    *FMUstate = nullptr;
  }
  return fmi2OK;
}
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
