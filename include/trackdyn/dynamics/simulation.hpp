#pragma once
// Time integration of the planar vehicle with a drive (one integrator layer for every transient model):
// Boost.Odeint Dormand-Prince 5(4) with error control and dense output, or fixed-step classical RK4 for
// step-size studies; drive events (brake lock/release) located on the dense output; schedule
// breakpoints hit exactly. Numerical and physical events are status in the result, never exceptions.
#include <functional>
#include <string>
#include <vector>

#include "trackdyn/core/schema.hpp"
#include "trackdyn/dynamics/planar_vehicle.hpp"
#include "trackdyn/driveline/drive_model.hpp"

namespace trackdyn::dynamics {

enum class IntegrationMethod { Dopri5, FixedRk4 };

struct IntegratorOptions {
  IntegrationMethod method = IntegrationMethod::Dopri5;
  double relative_tolerance = 1e-6;
  double absolute_tolerance = 1e-8;
  double max_step_s = 0.05;
  double fixed_step_s = 1e-3;  // FixedRk4 only

  template <class V>
  void visit(V& v) {
    v.choice("method", method, {{"dopri5", IntegrationMethod::Dopri5}, {"fixed_rk4", IntegrationMethod::FixedRk4}},
             {.doc = "dopri5: adaptive Dormand-Prince 5(4) with dense output; fixed_rk4: classical RK4, fixed step"});
    v.field("relative_tolerance", relative_tolerance, {.doc = "dopri5 relative error per step", .min = 1e-14, .max = 0.1});
    v.field("absolute_tolerance", absolute_tolerance, {.doc = "dopri5 absolute error per step (state units)", .min = 1e-16, .max = 1.0});
    v.field("max_step_s", max_step_s, {.unit = "s", .doc = "largest step dopri5 may take", .min = 0.0, .min_open = true});
    v.field("fixed_step_s", fixed_step_s, {.unit = "s", .doc = "step of fixed_rk4", .min = 1e-7, .max = 1.0});
  }
};

struct StabilityOptions {
  double max_side_slip_deg = 30.0;  // CoG side-slip beyond this (at speed) = spin-out
  double min_speed_mps = 0.5;       // side-slip is judged only above this speed

  template <class V>
  void visit(V& v) {
    v.field("max_side_slip_deg", max_side_slip_deg,
            {.unit = "deg", .doc = "CoG side-slip angle beyond which the run is judged unstable (spin-out)", .min = 0.0,
             .max = 180.0, .min_open = true});
    v.field("min_speed_mps", min_speed_mps, {.unit = "m/s", .doc = "side-slip is judged only above this CoG speed", .min = 0.0});
  }
};

struct SimulationOptions {
  double duration_s = 10.0;
  double output_interval_s = 0.01;  // 0: no samples except events and the end
  HullState initial;
  IntegratorOptions integrator;
  StabilityOptions stability;
};

// One output instant.
struct Sample {
  double t = 0;
  HullState hull;
  HullEvaluation eval;
  driveline::DriveOutputs drive;
  std::vector<double> drive_state;
  int mode = 0;
  const std::vector<contact::WheelForce>* wheels_left = nullptr;
  const std::vector<contact::WheelForce>* wheels_right = nullptr;
  double side_slip_rad = 0;
};

struct SimEvent {
  double t = 0;
  std::string what;  // "brake locked", "brake released", ...
  HullState hull;
  std::vector<double> drive_state;
};

enum class SimStatus {
  Completed,         // reached duration, stable
  Unstable,          // reached duration (or stopped), but spun out / side-slip beyond the limit
  IntegratorFailed,  // step collapse or non-finite state: time and state are in the result
};
const char* to_string(SimStatus s);

struct SimulationResult {
  SimStatus status = SimStatus::Completed;
  std::string message;
  double t_end = 0;
  HullState final_hull;
  std::vector<double> final_drive_state;
  int final_mode = 0;
  std::vector<SimEvent> events;
  long steps = 0, rejected_steps = 0, rhs_evaluations = 0;
  double max_side_slip_rad = 0;
  double unstable_since_s = -1;  // first time the stability limit was exceeded, or -1
  bool regularisation_engaged = false;  // some wheel slid slower than the regularisation speed
};

using SampleObserver = std::function<void(const Sample&)>;
using ProgressObserver = std::function<void(double fraction)>;

// Runs one simulation. `on_sample` is called at every output instant (t = 0, k * interval, events,
// the end) and may be empty; memory does not grow with simulated time.
SimulationResult simulate(const PlanarVehicle& model, const driveline::DriveModel& drive, const SimulationOptions& options,
                          const SampleObserver& on_sample = {}, const ProgressObserver& on_progress = {});

}  // namespace trackdyn::dynamics
