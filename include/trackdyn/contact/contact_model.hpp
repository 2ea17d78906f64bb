#pragma once
// The contact-model interface: one track's ground contact as a force element, like a tyre model.
// A contact model is a function of
//     track kinematics + normal load + parameters (+ its own states, if it has any)
//       -> forces, moment, state derivatives, per-wheel diagnostics.
// It is immutable; its states (if any) live in the caller's state vector: the caller passes the
// track's slice `x` (size state_size()) and receives its derivatives in `dxdt`. Stateless models
// (the track module of Thuvesen (1997)) have state_size() == 0 and ignore both spans.
//
// Repeated evaluations at one (kinematics, states) with different normal loads -- the hull's load-transfer
// iteration -- may share the load-independent work: models that can split it off override prepare()
// and evaluate_prepared() (see LoadFreePart).
//
// Track axes: origin at the contact mid-point C, x forward along the track, y to the left, z up.
// Forces are those the ground exerts on the track. Adding a contact model: docs/architecture.md.
#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "trackdyn/contact/track_module.hpp"
#include "trackdyn/core/model.hpp"
#include "trackdyn/core/variables.hpp"

namespace trackdyn::contact {

// How one track's longitudinal force answers a small sliding of its belt, for the time scales of a model
// the contact is part of (sim::Model::time_scales): a viscous slope (N per m/s of sliding speed) and an
// elastic slope (N per m of belt travel), each with the parameters that set it, in words; 0 = none.
// An inertia m moved against them has the time constants m / damping and sqrt(m / stiffness).
struct SlipCoupling {
  double damping_Ns_per_m = 0.0;
  std::string damping_origin;
  double stiffness_N_per_m = 0.0;
  std::string stiffness_origin;
};

// The load-independent part of one evaluation (kinematics and states fixed), kept by the caller
// between evaluations with different loads. Fixed size, no allocation; the contents are the model's.
struct LoadFreePart {
  static constexpr std::size_t kCapacity = 3 * kMaxRoadWheels + 16;
  std::array<double, kCapacity> data;  // NOLINT: written by prepare() before any read
};

class ContactModel {
 public:
  virtual ~ContactModel() = default;

  // Registry name ("track_module", "bristle", "shear_cells", ...).
  virtual std::string_view name() const = 0;
  // Geometry and friction every contact model shares (road-wheel positions, mu, free-span angles,
  // drive-wheel radius, regularisation speed); the hull uses it for load placement and wheel lift.
  virtual const TrackModuleParams& geometry() const = 0;
  // Internal states of one track (names and units, per track); empty for stateless models.
  virtual const VariableList& state_variables() const;
  std::size_t state_size() const { return state_variables().size(); }
  // Initial internal state (undeformed contact). Default: zeros.
  virtual void initial_state(std::span<double> x) const;
  // Forces on one track. `wheels` (optional, size geometry().wheel_x_m.size()) gets per-wheel forces.
  // Must be pure: the same arguments give the same result, nothing is remembered between calls.
  // Default: prepare() then evaluate_prepared() (a model overrides this, or those two, or all three).
  virtual TrackForces evaluate(const TrackKinematics& k, const TrackLoad& load, std::span<const double> x,
                               std::span<double> dxdt, WheelForce* wheels = nullptr) const;
  // Optional split of evaluate() for repeated evaluations at the same (k, x) with different loads:
  // prepare() writes dxdt exactly as evaluate() does, fills `part` and returns true; then
  // evaluate_prepared(k, load, part, wheels) returns what evaluate(k, load, x, dxdt, wheels) would.
  // Default: returns false (nothing prepared: the caller calls evaluate() for every load).
  virtual bool prepare(const TrackKinematics& k, std::span<const double> x, std::span<double> dxdt,
                       LoadFreePart& part) const;
  // Only after prepare() returned true for the same (k, x); ConfigError otherwise (default).
  virtual TrackForces evaluate_prepared(const TrackKinematics& k, const TrackLoad& load, const LoadFreePart& part,
                                        WheelForce* wheels = nullptr) const;
  // ---- time scales (for messages and cost estimates; see sim::Model::time_scales) ----
  // The slopes of one track's force at a normal load `load_N` (default: the regularised Coulomb law of
  // the track module, mu_L load / regularisation_speed_mps).
  virtual SlipCoupling slip_coupling(double load_N) const;
  // The time scales of the contact's own states at a normal load per track `load_N` and a belt speed
  // `speed_mps` (the run's largest), with the parameters that set them; empty for stateless models.
  virtual std::vector<sim::TimeScale> time_scales(double /*load_N*/, double /*speed_mps*/) const { return {}; }

  // Elastic energy stored in the contact (J) for energy balances; 0 for rigid-friction models.
  virtual double stored_energy_J(std::span<const double> /*x*/, const TrackLoad& /*load*/) const { return 0.0; }

  // ---- terrain memory (soft ground) ----
  // True for models that read the terrain memory (TrackKinematics::ruts) and press it: the planar
  // model then keeps one grid for both tracks, of this spacing, and calls after_step() after every
  // accepted step (the only place the memory changes).
  virtual bool uses_terrain_memory() const { return false; }
  virtual double terrain_grid_spacing_m() const { return 0.05; }
  virtual std::size_t terrain_grid_max_tiles() const { return 4096; }
  // One track's state after an accepted step.
  struct TrackStep {
    TrackKinematics k;
    TrackLoad load;  // load.tension_force_N: the track's longitudinal force F_L
    std::span<const double> x;
  };
  // After an accepted step of `dt_s`, for all tracks at once: judges each track on the memory the step
  // saw -- verdicts[i] gets why track i cannot go on (a physical verdict that ends the run: the hull's
  // belly on the ground in a rut deeper than the ground clearance), "" if it can -- then presses the
  // ground the tracks left during the step. Default: nothing.
  virtual void after_step(std::span<const TrackStep> /*tracks*/, double /*dt_s*/, soft::RutGrid& /*ruts*/,
                          std::span<std::string> /*verdicts*/) const {}

  // ---- per-track diagnostics (outputs `left_<name>`, `right_<name>` of the planar model) ----
  virtual const VariableList& diagnostic_variables() const;
  // Writes diagnostic_variables().size() values at (k, load, x); `load.tension_force_N` is the track's
  // longitudinal force F_L.
  virtual void diagnostics(const TrackKinematics& /*k*/, const TrackLoad& /*load*/, std::span<const double> /*x*/,
                           std::span<double> /*out*/) const {}

 protected:
  ContactModel() = default;
  ContactModel(const ContactModel&) = default;
  ContactModel& operator=(const ContactModel&) = default;
};

// the track module of Thuvesen (1997) as a (stateless) contact model: forwards to contact::evaluate().
class TrackModuleContact final : public ContactModel {
 public:
  explicit TrackModuleContact(TrackModuleParams p);
  std::string_view name() const override { return "track_module"; }
  const TrackModuleParams& geometry() const override { return p_; }
  TrackForces evaluate(const TrackKinematics& k, const TrackLoad& load, std::span<const double> x,
                       std::span<double> dxdt, WheelForce* wheels = nullptr) const override;
  bool prepare(const TrackKinematics& k, std::span<const double> x, std::span<double> dxdt,
               LoadFreePart& part) const override;
  TrackForces evaluate_prepared(const TrackKinematics& k, const TrackLoad& load, const LoadFreePart& part,
                                WheelForce* wheels = nullptr) const override;

 private:
  TrackModuleParams p_;
  std::array<double, 3> wheel_stats_{};  // mean wheel position, 1/sum (x_i - mean)^2, 1/n (fixed)
};

}  // namespace trackdyn::contact
