// The C interface (include/trackdyn/trackdyn.h) over the step API (sim::Simulator on a prepared
// scenario) and the contact models. Every entry point catches everything: no exception crosses into C.
#include "trackdyn/trackdyn.h"

#include "stepping.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <deque>
#include <exception>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "trackdyn/analysis/run.hpp"
#include "trackdyn/contact/contact_model.hpp"
#include "trackdyn/core/error.hpp"
#include "trackdyn/core/version.hpp"
#include "trackdyn/scenarios/planar_scenario.hpp"
#include "trackdyn/scenarios/registry.hpp"
#include "trackdyn/solver/simulator.hpp"

using namespace trackdyn;

struct td_model {
  analysis::PreparedScenario prep;
  std::unique_ptr<sim::Simulator> sim;
  std::string error;
  std::deque<std::string> mode_names;  // stable storage for td_model_mode (a deque never moves its strings)
  bool failed = false;                  // the integration failed: every later advance_to says so
};

struct td_contact {
  std::shared_ptr<const contact::ContactModel> model;
  std::string error;
};

namespace {
// What an error status carries: its code and message.
struct Failure {
  td_status status;
  std::string message;
};

Failure failure_of(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const ConfigError& c) {
    return {TD_BAD_INPUT, c.what()};
  } catch (const std::bad_alloc&) {
    return {TD_INTERNAL_ERROR, "out of memory"};
  } catch (const std::exception& x) {
    return {TD_INTERNAL_ERROR, std::string("internal error: ") + x.what()};
  } catch (...) {
    return {TD_INTERNAL_ERROR, "internal error: unknown exception"};
  }
}

void copy_message(const std::string& text, char* buffer, std::size_t size) {
  if (!buffer || size == 0) return;
  const std::size_t n = std::min(text.size(), size - 1);
  std::memcpy(buffer, text.data(), n);
  buffer[n] = '\0';
}

// Runs `fn` (returning td_status) on a handle with an `error` member: the message of a failure is
// kept there. A NULL handle is TD_BAD_INPUT (with nowhere to put the message).
template <class Handle, class Fn>
td_status guarded(Handle* h, Fn&& fn) {
  if (!h) return TD_BAD_INPUT;
  try {
    return fn();
  } catch (...) {
    Failure f = failure_of(std::current_exception());
    try {
      h->error = std::move(f.message);
    } catch (...) {  // no memory for the message: the status still says what happened
    }
    return f.status;
  }
}

// A NULL argument other than the handle: TD_BAD_INPUT naming it.
void need(const void* p, const char* what) {
  if (!p) throw ConfigError({}, what, "expected a pointer, got NULL");
}

const VariableList& variables(const td_model& m, td_variable_kind kind) {
  switch (kind) {
    case TD_INPUT: return m.prep.model->input_variables();
    case TD_OUTPUT: return m.prep.model->output_variables();
    case TD_STATE: return m.prep.model->state_variables();
  }
  throw ConfigError({}, "kind", fmt::format("expected TD_INPUT, TD_OUTPUT or TD_STATE, got {}", static_cast<int>(kind)));
}

const char* kind_name(td_variable_kind kind) {
  return kind == TD_INPUT ? "input" : kind == TD_OUTPUT ? "output" : "state";
}

std::size_t checked_index(const td_model& m, td_variable_kind kind, std::size_t index) {
  const auto& list = variables(m, kind);
  if (index >= list.size())
    throw ConfigError({}, kind_name(kind), fmt::format("index {} out of range (the model has {} {}s)", index, list.size(),
                                                       kind_name(kind)));
  return index;
}

std::size_t find_or_throw(const td_model& m, td_variable_kind kind, const char* name) {
  need(name, "name");
  const auto& list = variables(m, kind);
  if (const auto k = find_variable(list, name)) return *k;
  std::string known;
  for (const auto& v : list) known += (known.empty() ? "" : ", ") + v.name;
  throw ConfigError({}, name, fmt::format("no such {} of model '{}' ({}s: {})", kind_name(kind), m.prep.model->name(),
                                          kind_name(kind), known.empty() ? "none" : known));
}

std::vector<std::string> override_list(const char* const* overrides, std::size_t n) {
  std::vector<std::string> out;
  if (n > 0) need(overrides, "overrides");
  for (std::size_t k = 0; k < n; ++k) {
    if (!overrides[k]) throw ConfigError({}, "overrides", fmt::format("override {} is NULL", k));
    out.emplace_back(overrides[k]);
  }
  return out;
}

void start(td_model& m) {
  m.sim = capi::start_stepping(m.prep);
  m.failed = false;
}

void check_finite(const double (&in)[7], const double* x, std::size_t n) {
  static const char* const names[] = {"kinematics.vx_mps", "kinematics.vy_mps", "kinematics.yaw_rate_radps",
                                      "kinematics.belt_speed_mps", "load.normal_load_N", "load.load_centre_x_m",
                                      "load.tension_force_N"};
  for (std::size_t k = 0; k < 7; ++k)
    if (!std::isfinite(in[k])) throw ConfigError({}, names[k], fmt::format("expected a finite number, got {}", in[k]));
  for (std::size_t k = 0; k < n; ++k)
    if (!std::isfinite(x[k])) throw ConfigError({}, fmt::format("x[{}]", k), fmt::format("expected a finite number, got {}", x[k]));
}

td_status create_model(const io::Document& doc, const char* const* overrides, std::size_t n_overrides, td_model** out,
                       char* error, std::size_t error_size) {
  copy_message("", error, error_size);
  if (!out) {
    copy_message("td_model_create: `out` is NULL", error, error_size);
    return TD_BAD_INPUT;
  }
  *out = nullptr;
  try {
    auto m = std::make_unique<td_model>();
    try {
      m->prep = analysis::prepare_scenario(doc, override_list(overrides, n_overrides));
    } catch (const ConfigError& e) {
      if (e.file().empty()) throw e.with_file(doc.label);
      throw;
    }
    if (!m->prep.impossible.empty()) {
      copy_message(fmt::format("{}: cannot be run: {}", doc.label, m->prep.impossible), error, error_size);
      return TD_ENDED;
    }
    start(*m);
    *out = m.release();
    return TD_OK;
  } catch (...) {
    const Failure f = failure_of(std::current_exception());
    copy_message(f.message, error, error_size);
    return f.status;
  }
}
}  // namespace

extern "C" {

const char* td_version(void) {
  static const std::string v(trackdyn::version());
  return v.c_str();
}

td_status td_model_create_from_file(const char* path, const char* const* overrides, size_t n_overrides, td_model** out,
                                    char* error, size_t error_size) {
  if (!path) {
    copy_message("td_model_create_from_file: `path` is NULL", error, error_size);
    if (out) *out = nullptr;
    return TD_BAD_INPUT;
  }
  try {
    return create_model(io::Document(std::string(path)), overrides, n_overrides, out, error, error_size);
  } catch (...) {
    copy_message(failure_of(std::current_exception()).message, error, error_size);
    return TD_INTERNAL_ERROR;
  }
}

td_status td_model_create_from_text(const char* yaml, const char* label, const char* base_dir,
                                    const char* const* overrides, size_t n_overrides, td_model** out, char* error,
                                    size_t error_size) {
  if (!yaml) {
    copy_message("td_model_create_from_text: `yaml` is NULL", error, error_size);
    if (out) *out = nullptr;
    return TD_BAD_INPUT;
  }
  try {
    return create_model(io::Document::in_memory(yaml, label ? label : "<text>", base_dir ? base_dir : ""), overrides,
                        n_overrides, out, error, error_size);
  } catch (...) {
    copy_message(failure_of(std::current_exception()).message, error, error_size);
    return TD_INTERNAL_ERROR;
  }
}

void td_model_free(td_model* model) { delete model; }

const char* td_model_last_error(const td_model* model) {
  return model ? model->error.c_str() : "td_model_last_error: the model is NULL";
}

td_status td_model_reset(td_model* model) {
  return guarded(model, [&] {
    start(*model);
    return TD_OK;
  });
}

td_status td_model_duration(const td_model* model, double* duration_s) {
  return guarded(const_cast<td_model*>(model), [&] {
    need(duration_s, "duration_s");
    *duration_s = model->prep.setup.duration_s;
    return TD_OK;
  });
}

td_status td_model_output_interval(const td_model* model, double* interval_s) {
  return guarded(const_cast<td_model*>(model), [&] {
    need(interval_s, "interval_s");
    *interval_s = model->prep.setup.output_interval_s;
    return TD_OK;
  });
}

td_status td_model_variable_count(const td_model* model, td_variable_kind kind, size_t* count) {
  return guarded(const_cast<td_model*>(model), [&] {
    need(count, "count");
    *count = variables(*model, kind).size();
    return TD_OK;
  });
}

td_status td_model_variable(const td_model* model, td_variable_kind kind, size_t index, const char** name,
                            const char** unit, const char** doc) {
  return guarded(const_cast<td_model*>(model), [&] {
    const Variable& v = variables(*model, kind)[checked_index(*model, kind, index)];
    if (name) *name = v.name.c_str();
    if (unit) *unit = v.unit.c_str();
    if (doc) *doc = v.doc.c_str();
    return TD_OK;
  });
}

td_status td_model_find(const td_model* model, td_variable_kind kind, const char* name, size_t* index) {
  return guarded(const_cast<td_model*>(model), [&] {
    need(index, "index");
    *index = find_or_throw(*model, kind, name);
    return TD_OK;
  });
}

td_status td_model_set_input(td_model* model, size_t index, double value) {
  return guarded(model, [&] {
    const std::size_t k = checked_index(*model, TD_INPUT, index);
    if (!std::isfinite(value))
      throw ConfigError({}, model->prep.model->input_variables()[k].name,
                        fmt::format("expected a finite value, got {} (td_model_clear_input hands the input back to "
                                    "the scenario's schedule)",
                                    value));
    model->sim->set_input(k, value);
    return TD_OK;
  });
}

td_status td_model_set_input_by_name(td_model* model, const char* name, double value) {
  if (!model) return TD_BAD_INPUT;
  size_t k = 0;
  const td_status s = td_model_find(model, TD_INPUT, name, &k);
  return s == TD_OK ? td_model_set_input(model, k, value) : s;
}

td_status td_model_clear_input(td_model* model, size_t index) {
  return guarded(model, [&] {
    model->sim->set_input(checked_index(*model, TD_INPUT, index), std::nan(""));
    return TD_OK;
  });
}

td_status td_model_advance_to(td_model* model, double t_end_s) {
  return guarded(model, [&] {
    sim::Simulator& s = *model->sim;
    if (model->failed) {
      model->error = "the run failed before: " + s.message();
      return TD_INTEGRATOR_FAILED;
    }
    if (s.ended()) {
      model->error = fmt::format("the run ended at t = {:g} s: {} (td_model_reset starts again)", s.time(),
                                 s.verdict().reason);
      return TD_ENDED;
    }
    if (!std::isfinite(t_end_s) || t_end_s < s.time())
      throw ConfigError({}, "t_end_s", fmt::format("expected a finite time >= the current time {:g} s, got {}", s.time(),
                                                   t_end_s));
    if (!s.advance_to(t_end_s)) {
      model->failed = true;
      model->error = s.message();
      return TD_INTEGRATOR_FAILED;
    }
    if (s.ended()) {
      model->error = fmt::format("the run ended at t = {:g} s: {}", s.time(), s.verdict().reason);
      return TD_ENDED;
    }
    return TD_OK;
  });
}

td_status td_model_time(const td_model* model, double* t_s) {
  return guarded(const_cast<td_model*>(model), [&] {
    need(t_s, "t_s");
    *t_s = model->sim->time();
    return TD_OK;
  });
}

td_status td_model_outputs(td_model* model, double* values, size_t size) {
  return guarded(model, [&] {
    need(values, "values");
    const auto y = model->sim->outputs();
    if (size < y.size())
      throw ConfigError({}, "size", fmt::format("the model has {} outputs, the buffer holds {}", y.size(), size));
    std::copy(y.begin(), y.end(), values);
    return TD_OK;
  });
}

td_status td_model_output(td_model* model, size_t index, double* value) {
  return guarded(model, [&] {
    need(value, "value");
    const std::size_t k = checked_index(*model, TD_OUTPUT, index);
    *value = model->sim->outputs()[k];
    return TD_OK;
  });
}

td_status td_model_output_by_name(td_model* model, const char* name, double* value) {
  return guarded(model, [&] {
    need(value, "value");
    *value = model->sim->outputs()[find_or_throw(*model, TD_OUTPUT, name)];
    return TD_OK;
  });
}

td_status td_model_state(const td_model* model, double* values, size_t size) {
  return guarded(const_cast<td_model*>(model), [&] {
    need(values, "values");
    const auto x = model->sim->state();
    if (size < x.size())
      throw ConfigError({}, "size", fmt::format("the model has {} states, the buffer holds {}", x.size(), size));
    std::copy(x.begin(), x.end(), values);
    return TD_OK;
  });
}

td_status td_model_mode(const td_model* model, const char** mode_name) {
  auto* m = const_cast<td_model*>(model);
  return guarded(m, [&] {
    need(mode_name, "mode_name");
    const std::string name(m->prep.model->mode_name(m->sim->mode()));
    for (const auto& n : m->mode_names)
      if (n == name) {
        *mode_name = n.c_str();
        return TD_OK;
      }
    m->mode_names.push_back(name);
    *mode_name = m->mode_names.back().c_str();
    return TD_OK;
  });
}

td_status td_model_event_count(const td_model* model, size_t* count) {
  return guarded(const_cast<td_model*>(model), [&] {
    need(count, "count");
    *count = model->sim->events().size();
    return TD_OK;
  });
}

td_status td_model_event(const td_model* model, size_t index, double* t_s, const char** what) {
  return guarded(const_cast<td_model*>(model), [&] {
    const auto& ev = model->sim->events();
    if (index >= ev.size())
      throw ConfigError({}, "event", fmt::format("index {} out of range ({} events so far)", index, ev.size()));
    if (t_s) *t_s = ev[index].t;
    if (what) *what = ev[index].what.c_str();
    return TD_OK;
  });
}

td_status td_model_verdict(const td_model* model, td_verdict* verdict) {
  return guarded(const_cast<td_model*>(model), [&] {
    need(verdict, "verdict");
    const sim::Verdict& v = model->sim->verdict();
    verdict->unstable = v.unstable ? 1 : 0;
    verdict->terminal = v.terminal ? 1 : 0;
    verdict->integrator_failed = model->failed ? 1 : 0;
    verdict->since_s = v.since_s;
    verdict->indicator_max = v.indicator_max;
    verdict->indicator = v.indicator.c_str();
    verdict->reason = v.reason.c_str();
    return TD_OK;
  });
}

// ---------------------------------------------------------------- force elements

td_status td_contact_create(const char* yaml, const char* label, const char* base_dir, td_contact** out, char* error,
                            size_t error_size) {
  copy_message("", error, error_size);
  if (!out || !yaml) {
    copy_message(!out ? "td_contact_create: `out` is NULL" : "td_contact_create: `yaml` is NULL", error, error_size);
    if (out) *out = nullptr;
    return TD_BAD_INPUT;
  }
  *out = nullptr;
  try {
    auto c = std::make_unique<td_contact>();
    const auto doc = io::Document::in_memory(yaml, label ? label : "<text>", base_dir ? base_dir : "");
    try {
      c->model = dynamics::load_contact_element(doc);
    } catch (const ConfigError& e) {
      if (e.file().empty()) throw e.with_file(doc.label);
      throw;
    }
    *out = c.release();
    return TD_OK;
  } catch (...) {
    const Failure f = failure_of(std::current_exception());
    copy_message(f.message, error, error_size);
    return f.status;
  }
}

void td_contact_free(td_contact* contact) { delete contact; }

const char* td_contact_last_error(const td_contact* contact) {
  return contact ? contact->error.c_str() : "td_contact_last_error: the contact is NULL";
}

td_status td_contact_name(const td_contact* contact, const char** name) {
  return guarded(const_cast<td_contact*>(contact), [&] {
    need(name, "name");
    *name = contact->model->name().data();  // registry names are string literals
    return TD_OK;
  });
}

td_status td_contact_state_count(const td_contact* contact, size_t* count) {
  return guarded(const_cast<td_contact*>(contact), [&] {
    need(count, "count");
    *count = contact->model->state_size();
    return TD_OK;
  });
}

td_status td_contact_state_variable(const td_contact* contact, size_t index, const char** name, const char** unit) {
  return guarded(const_cast<td_contact*>(contact), [&] {
    const auto& sv = contact->model->state_variables();
    if (index >= sv.size())
      throw ConfigError({}, "state", fmt::format("index {} out of range (the contact has {} states)", index, sv.size()));
    if (name) *name = sv[index].name.c_str();
    if (unit) *unit = sv[index].unit.c_str();
    return TD_OK;
  });
}

td_status td_contact_initial_state(const td_contact* contact, double* x, size_t size) {
  return guarded(const_cast<td_contact*>(contact), [&] {
    const std::size_t n = contact->model->state_size();
    if (n == 0) return TD_OK;
    need(x, "x");
    if (size < n) throw ConfigError({}, "size", fmt::format("the contact has {} states, the buffer holds {}", n, size));
    contact->model->initial_state(std::span<double>(x, n));
    return TD_OK;
  });
}

td_status td_contact_evaluate(td_contact* contact, const td_track_kinematics* kinematics, const td_track_load* load,
                              const double* x, double* dxdt, size_t n_states, td_track_forces* forces) {
  if (!contact) return TD_BAD_INPUT;
  try {
    const contact::ContactModel& m = *contact->model;
    if (!kinematics || !load || !forces) need(nullptr, !kinematics ? "kinematics" : !load ? "load" : "forces");
    if (n_states != m.state_size())
      throw ConfigError({}, "n_states", fmt::format("contact '{}' has {} states per track, got {}", m.name(), m.state_size(),
                                                    n_states));
    if (n_states > 0 && (!x || !dxdt)) need(nullptr, !x ? "x" : "dxdt");
    const double in[] = {kinematics->vx_mps, kinematics->vy_mps, kinematics->yaw_rate_radps, kinematics->belt_speed_mps,
                         load->normal_load_N, load->load_centre_x_m, load->tension_force_N};
    check_finite(in, x, n_states);
    const contact::TrackKinematics k{kinematics->vx_mps, kinematics->vy_mps, kinematics->yaw_rate_radps,
                                     kinematics->belt_speed_mps};
    const contact::TrackLoad l{load->normal_load_N, load->load_centre_x_m, load->tension_force_N};
    const contact::TrackForces f =
        m.evaluate(k, l, std::span<const double>(x, n_states), std::span<double>(dxdt, n_states));
    forces->longitudinal_N = f.longitudinal_N;
    forces->lateral_N = f.lateral_N;
    forces->moment_Nm = f.moment_Nm;
    forces->drive_torque_Nm = f.drive_torque_Nm;
    forces->regularised_wheels = f.regularised_wheels;
    forces->load_status = static_cast<int>(f.load_status);
    return TD_OK;
  } catch (...) {
    Failure f = failure_of(std::current_exception());
    try {
      contact->error = std::move(f.message);
    } catch (...) {
    }
    return f.status;
  }
}

}  // extern "C"
