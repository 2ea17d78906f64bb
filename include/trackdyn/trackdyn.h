/* trackdyn's C interface (libtrackdyn_c): any scenario as a model to step from another simulator, and
 * each track-ground contact model as a force element, like a tyre model. Plain C99; every language
 * with a C foreign-function interface can call it. Guide and examples: docs/cosimulation.md.
 *
 * Conventions
 *  - Opaque handles (td_model, td_contact), made by td_*_create and released by td_*_free only.
 *  - Every function returns a td_status. TD_OK is 0; on any other status the handle's message
 *    (td_model_last_error / td_contact_last_error) says why, naming the file and dotted field of a bad
 *    input as the command line does. A create that fails has no handle: it writes the message into the
 *    caller's buffer `error` (error_size bytes, always NUL-terminated; may be NULL).
 *  - No exception crosses this interface, and nothing it returns must be freed by the caller: strings
 *    (names, units, messages) belong to the handle and stay valid until the handle is freed, except the
 *    last-error text, valid until the next call on that handle.
 *  - Units are SI, as in the names (see td_model_variable for each variable's unit).
 *  - Threads: different handles may be used from different threads at once; one handle must not be
 *    used by two threads at the same time.
 */
#ifndef TRACKDYN_TRACKDYN_H
#define TRACKDYN_TRACKDYN_H

#include <stddef.h>

#if defined(_WIN32)
#define TD_API __declspec(dllexport)
#else
#define TD_API __attribute__((visibility("default")))
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* Status codes (the same numbers as the command line's exit codes where they mean the same). */
typedef enum td_status {
  TD_OK = 0,
  TD_INTEGRATOR_FAILED = 1, /* the run failed numerically (step collapse, non-finite state, work budget) */
  TD_BAD_INPUT = 2,         /* bad file, field or argument (NULL pointer, index out of range, NaN input) */
  TD_ENDED = 3,             /* the run cannot go on: a terminal verdict (tip-over), or the scenario is
                               physically impossible to run (e.g. no stationary circle to calibrate) */
  TD_INTERNAL_ERROR = 4     /* a bug: please report it with the message */
} td_status;

/* The library's version ("0.1.0"), static storage. */
TD_API const char* td_version(void);

/* ------------------------------------------------------------------------------------------------
 * Models: a scenario (planar vehicle with its drive, ride model, ...) under the step API.
 * ---------------------------------------------------------------------------------------------- */
typedef struct td_model td_model;

/* Which list td_model_variable / td_model_find reads. */
typedef enum td_variable_kind { TD_INPUT = 0, TD_OUTPUT = 1, TD_STATE = 2 } td_variable_kind;

/* Loads the scenario file `path` with `n_overrides` overrides "dotted.path=value" (the command line's
 * --set, e.g. "drive.cletrac.brake_factor=1.4", "vehicle.mass_kg=9000"; NULL when none), builds the
 * model and initialises it at t = 0. */
TD_API td_status td_model_create_from_file(const char* path, const char* const* overrides, size_t n_overrides,
                                           td_model** out, char* error, size_t error_size);
/* The same from YAML (or JSON) text in memory; `label` names it in messages (NULL: "<text>") and
 * relative file names inside resolve against `base_dir` (NULL or "": the current folder). */
TD_API td_status td_model_create_from_text(const char* yaml, const char* label, const char* base_dir,
                                           const char* const* overrides, size_t n_overrides, td_model** out,
                                           char* error, size_t error_size);
/* Releases the model (NULL is allowed). */
TD_API void td_model_free(td_model* model);
/* The message of the last call on `model` that did not return TD_OK ("" if none). */
TD_API const char* td_model_last_error(const td_model* model);

/* Back to t = 0: the initial state, every input back to the scenario's schedule, no events. */
TD_API td_status td_model_reset(td_model* model);

/* The scenario's duration and output interval (s) from its file. */
TD_API td_status td_model_duration(const td_model* model, double* duration_s);
TD_API td_status td_model_output_interval(const td_model* model, double* interval_s);

/* Declared variables: inputs (settable between steps), outputs (readable at any time), states. */
TD_API td_status td_model_variable_count(const td_model* model, td_variable_kind kind, size_t* count);
/* Name, unit and one-line meaning of variable `index` (any of the three pointers may be NULL). */
TD_API td_status td_model_variable(const td_model* model, td_variable_kind kind, size_t index, const char** name,
                                   const char** unit, const char** doc);
/* Index of the variable named `name`; TD_BAD_INPUT naming the known ones if there is none. */
TD_API td_status td_model_find(const td_model* model, td_variable_kind kind, const char* name, size_t* index);

/* Sets input `index` from now on (it replaces the scenario's schedule for that input until cleared).
 * A NaN, an infinite value or one outside the input's range is TD_BAD_INPUT. */
TD_API td_status td_model_set_input(td_model* model, size_t index, double value);
TD_API td_status td_model_set_input_by_name(td_model* model, const char* name, double value);
/* Hands input `index` back to the scenario's schedule. */
TD_API td_status td_model_clear_input(td_model* model, size_t index);

/* Integrates to t_end_s (>= the current time). TD_INTEGRATOR_FAILED once the run has failed (the
 * message has the time, the state and the likely cause); TD_ENDED after a terminal verdict (the time
 * stays where the model could not go on). */
TD_API td_status td_model_advance_to(td_model* model, double t_end_s);
TD_API td_status td_model_time(const td_model* model, double* t_s);

/* All outputs at the current time (size >= the output count); outputs not defined at this instant
 * (e.g. a spin pole at infinity) are NaN. */
TD_API td_status td_model_outputs(td_model* model, double* values, size_t size);
TD_API td_status td_model_output(td_model* model, size_t index, double* value);
TD_API td_status td_model_output_by_name(td_model* model, const char* name, double* value);
/* The state vector (size >= the state count) and the discrete mode's name (e.g. "brake_locked"). */
TD_API td_status td_model_state(const td_model* model, double* values, size_t size);
TD_API td_status td_model_mode(const td_model* model, const char** mode_name);

/* Events so far (a drum locking, an input change, ...): their number, and each one's time and text. */
TD_API td_status td_model_event_count(const td_model* model, size_t* count);
TD_API td_status td_model_event(const td_model* model, size_t index, double* t_s, const char** what);

/* The run's physical verdict so far. */
typedef struct td_verdict {
  int unstable;           /* 1 when the model's monitor judged the run unstable (spin-out, tip-over) */
  int terminal;           /* 1 when the run cannot go on (tip-over): advance_to returns TD_ENDED */
  int integrator_failed;  /* 1 once the integration failed (see td_model_last_error after the failing call) */
  double since_s;         /* first time a limit was exceeded, -1 if never */
  double indicator_max;   /* the monitored quantity's largest value so far */
  const char* indicator;  /* its name with unit, e.g. "max_side_slip_deg" ("" if none) */
  const char* reason;     /* why it is unstable ("" if stable) */
} td_verdict;
TD_API td_status td_model_verdict(const td_model* model, td_verdict* verdict);

/* ------------------------------------------------------------------------------------------------
 * Force elements: one track's ground contact (track module, bristle, shear cells), callable alone.
 * Track axes: origin at the contact mid-point, x forward along the track, y to the left, z up; forces
 * are those the ground exerts on the track (docs/track_module.md).
 * ---------------------------------------------------------------------------------------------- */
typedef struct td_contact td_contact;

typedef struct td_track_kinematics {
  double vx_mps;          /* velocity of the contact mid-point along the track */
  double vy_mps;          /* ... across the track, + left */
  double yaw_rate_radps;  /* + counter-clockwise seen from above */
  double belt_speed_mps;  /* track assembly relative to its pads, + when driving forward */
} td_track_kinematics;

typedef struct td_track_load {
  double normal_load_N;    /* total normal load on this track, >= 0 */
  double load_centre_x_m;  /* position of the resultant normal load from the mid-point, + forward */
  double tension_force_N;  /* F_L for the wheel-lift term (0: none) */
} td_track_load;

typedef struct td_track_forces {
  double longitudinal_N;   /* F_L, + forward */
  double lateral_N;        /* F_T, + left */
  double moment_Nm;        /* about the mid-point, + counter-clockwise */
  double drive_torque_Nm;  /* F_L times the drive-wheel radius */
  int regularised_wheels;  /* road wheels sliding slower than the regularisation speed */
  int load_status;         /* 0 linear load profile, 1 an end wheel lifted off, 2 all load on an end wheel */
} td_track_forces;

/* A contact model from YAML text (label and base_dir as for td_model_create_from_text):
 *   vehicle: FILE or the vehicle's fields inline     (road wheels, contact length, sprocket radius)
 *   terrain: FILE or the terrain's fields inline     (friction coefficients)
 *   contact: {model: track_module | bristle | shear_cells, friction_law: ..., regularisation_speed_mps: ...,
 *             <model>: {its own parameters}}          (the scenario file's `contact:` group)
 */
TD_API td_status td_contact_create(const char* yaml, const char* label, const char* base_dir, td_contact** out,
                                   char* error, size_t error_size);
TD_API void td_contact_free(td_contact* contact);
TD_API const char* td_contact_last_error(const td_contact* contact);
/* The model's name ("track_module", ...), and its number of internal states per track (0: stateless). */
TD_API td_status td_contact_name(const td_contact* contact, const char** name);
TD_API td_status td_contact_state_count(const td_contact* contact, size_t* count);
/* Name and unit of state `index`. */
TD_API td_status td_contact_state_variable(const td_contact* contact, size_t index, const char** name,
                                           const char** unit);
/* The undeformed internal state (size >= the state count). */
TD_API td_status td_contact_initial_state(const td_contact* contact, double* x, size_t size);
/* One evaluation: kinematics + load + states x (n_states = the state count; NULL when 0) -> forces
 * and the states' time derivatives dxdt (same size). Pure: nothing is remembered between calls. */
TD_API td_status td_contact_evaluate(td_contact* contact, const td_track_kinematics* kinematics,
                                     const td_track_load* load, const double* x, double* dxdt, size_t n_states,
                                     td_track_forces* forces);

#ifdef __cplusplus
}
#endif

#endif /* TRACKDYN_TRACKDYN_H */
