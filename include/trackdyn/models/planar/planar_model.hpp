#pragma once
// The planar vehicle (rigid hull in x, y, yaw on two contact models, optional heave/pitch/roll
// suspension, a drive) as a sim::Model: declared states, inputs and outputs, drive events, spin-out
// verdict. Equations: docs/transient.md.
//
// State layout (named slices):
//   hull        x_m, y_m, heading_rad, u_mps, v_mps, yaw_rate_radps
//   suspension  heave_m, heave_rate_mps, roll_rad, roll_rate_radps, pitch_rad, pitch_rate_radps
//               (only with load_transfer: suspension)
//   contact     left_<state>..., right_<state>... (only for contact models with states)
//   drive       the drive's own states (e.g. carrier_speed_radps, drum_speed_radps)
#include <memory>
#include <span>
#include <vector>

#include "trackdyn/core/schema.hpp"
#include "trackdyn/driveline/drive_model.hpp"
#include "trackdyn/models/planar/planar_vehicle.hpp"
#include "trackdyn/core/model.hpp"

namespace trackdyn::dynamics {

struct StabilityOptions {
  double max_side_slip_deg = 30.0;  // CoG side-slip beyond this (at speed) = spin-out
  double min_speed_mps = 0.5;       // side-slip is judged only above this speed

  template <class V>
  void visit(V& v) {
    v.field("max_side_slip_deg", max_side_slip_deg,
            {.unit = "deg", .doc = "CoG side-slip angle beyond which the run is judged unstable (spin-out)", .min = 0.0,
             .max = 180.0, .min_open = true});
    v.field("min_speed_mps", min_speed_mps,
            {.unit = "m/s", .doc = "side-slip is judged only above this CoG speed", .min = 0.0, .max = 1e3});
  }
};

// Everything the planar model computes at one instant (for tests, plots and the Python bindings).
struct PlanarSnapshot {
  HullState hull;
  HullEvaluation eval;
  driveline::DriveOutputs drive;
  std::vector<contact::WheelForce> wheels_left, wheels_right;
  double side_slip_rad = 0;
};

class PlanarModel final : public sim::Model {
 public:
  // `initial`: the hull's initial state (the drive starts in straight running at initial.u_mps).
  PlanarModel(PlanarVehicle vehicle, std::shared_ptr<const driveline::DriveModel> drive, HullState initial,
              StabilityOptions stability = {});

  std::string_view name() const override { return "planar"; }
  const VariableList& state_variables() const override { return states_; }
  const VariableList& output_variables() const override { return outputs_; }
  const VariableList& input_variables() const override { return inputs_; }
  void scheduled_inputs(double t, std::span<double> u) const override;
  std::size_t event_count() const override { return drive_->event_count(); }
  std::unique_ptr<sim::ModelData> make_data() const override;
  void initial_state(sim::ModelData& data, std::span<double> x, int& mode) const override;
  void derivatives(double t, std::span<const double> x, int mode, sim::ModelData& data,
                   std::span<double> dxdt) const override;
  void event_functions(double t, std::span<const double> x, int mode, sim::ModelData& data,
                       std::span<double> g) const override;
  sim::ModeChange handle_event(std::size_t k, double t, std::span<double> x, int& mode,
                               sim::ModelData& data) const override;
  sim::ModeChange resolve_mode(double t, std::span<double> x, int& mode, sim::ModelData& data) const override;
  std::vector<double> breakpoints() const override { return drive_->breakpoints(); }
  void outputs(double t, std::span<const double> x, int mode, sim::ModelData& data, std::span<double> y) const override;
  // Columns that follow from the state alone (CoG position, velocities, side-slip, speed, the drive's
  // states) need no force evaluation: a selection of only those skips it.
  void selected_outputs(double t, std::span<const double> x, int mode, sim::ModelData& data,
                        std::span<const std::size_t> columns, std::span<double> y) const override;
  void monitor(double t, std::span<const double> x, int mode, sim::ModelData& data, sim::Verdict& v) const override;
  // Contact models with terrain memory (soft_soil): presses the ground both tracks left during the step.
  void after_step(double t, std::span<const double> x, int mode, sim::ModelData& data) const override;
  // The terrain memory of a run (nullptr for contact models without one).
  static const soft::RutGrid* terrain_memory(const sim::ModelData& data);
  std::string_view mode_name(int mode) const override { return drive_->mode_name(mode); }
  std::string describe_state(std::span<const double> x, int mode) const override;
  // The hull's and the drive's inertias on the belts against the contact's slip slopes (at the static
  // track load), the contact's own states at the run's largest belt speed, the suspension's modes;
  // each names its parameters (docs/transient.md, "Time scales").
  std::vector<sim::TimeScale> time_scales() const override;
  // With a contact model on terrain memory (soft_soil): "rut_map", every node of the ground the tracks
  // pressed (X, Y, rut depth, largest pressure), ordered by X then Y.
  std::vector<sim::MemoryMapInfo> memory_maps() const override;
  std::vector<double> memory_map(std::size_t k, const sim::ModelData& data) const override;

  // Parts and layout.
  const PlanarVehicle& vehicle() const { return m_; }
  const driveline::DriveModel& drive() const { return *drive_; }
  const StabilityOptions& stability() const { return stability_; }
  Slice hull_slice() const { return {0, 6}; }
  Slice suspension_slice() const { return suspension_; }
  Slice contact_slice_left() const { return contact_left_; }
  Slice contact_slice_right() const { return contact_right_; }
  Slice drive_slice() const { return drive_slice_; }
  HullState hull_state(std::span<const double> x) const;
  std::span<const double> drive_state(std::span<const double> x) const;
  // Full evaluation at (t, x) (no inputs set unless `inputs` given).
  PlanarSnapshot snapshot(double t, std::span<const double> x, int mode, std::span<const double> inputs = {}) const;

 private:
  HullEvaluation evaluate(double t, std::span<const double> x, int mode, std::span<const double> inputs,
                          std::span<double> dxdt, contact::WheelForce* wl, contact::WheelForce* wr,
                          const soft::RutGrid* ruts = nullptr) const;
  // "" or why the vehicle is immobilised (soft ground): tracks spinning without headway for 2 s.
  std::string no_headway(double t, std::span<const double> x, int mode, sim::ModelData& data) const;
  // Why the vehicle tips over at the accepted state (x at t), "" if it does not (see monitor()).
  std::string tip_over(double t, std::span<const double> x, int mode, sim::ModelData& data) const;
  // Writes the state-only columns: the first kStateOutputs and the drive's states (the last columns).
  void put_state_outputs(std::span<const double> x, sim::ModelData& data, std::span<double> y) const;
  static constexpr std::size_t kStateOutputs = 8;  // x_m ... speed_mps
  PlanarVehicle m_;
  std::shared_ptr<const driveline::DriveModel> drive_;
  HullState initial_;
  StabilityOptions stability_;
  Slice suspension_, contact_left_, contact_right_, drive_slice_;
  VariableList states_, outputs_, inputs_;
  std::size_t wheels_ = 0;
  std::size_t diagnostics_ = 0;  // contact diagnostics per track (outputs left_/right_<name>)
};

}  // namespace trackdyn::dynamics
