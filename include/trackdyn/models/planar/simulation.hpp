#pragma once
// Typed convenience over the one integrator layer (sim::simulate) for the planar vehicle: hull states,
// track forces and drive outputs as structs instead of declared output columns. Built on
// dynamics::PlanarModel + sim::Simulator; no integration code of its own.
#include <functional>
#include <string>
#include <vector>

#include "trackdyn/driveline/drive_model.hpp"
#include "trackdyn/models/planar/planar_model.hpp"
#include "trackdyn/models/planar/planar_vehicle.hpp"
#include "trackdyn/solver/simulator.hpp"

namespace trackdyn::dynamics {

using sim::IntegrationMethod;
using sim::IntegratorOptions;
using SimStatus = sim::Status;
using sim::to_string;

struct SimulationOptions {
  double duration_s = 10.0;
  double output_interval_s = 0.01;  // 0: no samples except t = 0, events and the end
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

struct SimulationResult {
  SimStatus status = SimStatus::Completed;
  std::string message;
  double t_end = 0;
  HullState final_hull;
  std::vector<double> final_drive_state;
  std::vector<double> final_state;  // the whole state vector (PlanarModel layout)
  int final_mode = 0;
  std::vector<SimEvent> events;
  long steps = 0, rejected_steps = 0, rhs_evaluations = 0;
  double max_side_slip_rad = 0;
  double unstable_since_s = -1;  // first time the stability limit was exceeded, or -1
  bool regularisation_engaged = false;  // some wheel slid slower than the regularisation speed (samples)
};

using SampleObserver = std::function<void(const Sample&)>;
using ProgressObserver = std::function<void(double fraction)>;

// Runs the planar vehicle with `drive` (which must outlive the call).
SimulationResult simulate(const PlanarVehicle& model, const driveline::DriveModel& drive, const SimulationOptions& options,
                          const SampleObserver& on_sample = {}, const ProgressObserver& on_progress = {});

}  // namespace trackdyn::dynamics
