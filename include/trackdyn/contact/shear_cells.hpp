#pragma once
// Transient shear-displacement contact model on a grid of track-shoe cells (rebuilt after the seed
// "A new contact & slip model for tracked vehicle transient dynamics on hard ground", likely Özdemir,
// Kılıç & Ünlüsoy 2016, from Janosi & Hanamoto 1961, Wong & Chiang 2001, Kitano & Jyozaki 1976 and
// Dahl 1968). Equations, derivation, sign conventions and the choices made: docs/shear_cells.md.
//
// The contact patch of one track (length L, width b) is an Eulerian grid fixed to the hull: n_s shoes
// along the track, each split into `cells_along` x `cells_across` cells. Track material moves through
// the grid at c = -V_t (V_t = belt speed, + when driving forward: material enters at the front; when
// reversing it enters at the rear). Each cell carries the shear state s = (s_x, s_y), |s| < 1, the
// Janosi-Hanamoto utilisation 1 - exp(-|j|/K) in the direction of the shear displacement j. It obeys
//     ds/dt + c ds/dx = (v_slide - |v_slide| s) / K          (s = 0 at the entering edge)
// which for monotonic sliding is exactly dj/dt + c dj/dx = v_slide with tau = p mu (1 - e^{-|j|/K}),
// stays bounded and smooth at zero belt speed, and becomes Coulomb friction for K -> 0. Discretised
// with finite volumes and an exponentially fitted upwind flux (each cell's outflow face value from the
// exact steady profile inside the cell): exact for steady uniform slip at any cell size.
// Stress: tau = -p (mu_L u_x, mu_T u_y), u = sat(s + T_d ds/dt) (|u| <= 1; the damping term acts only
// while the states change, see docs). Track axes as contact_model.hpp (x forward, y left, origin C).
#include <array>
#include <cmath>
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "trackdyn/contact/contact_model.hpp"
#include "trackdyn/contact/track_module.hpp"
#include "trackdyn/core/error.hpp"
#include "trackdyn/core/schema.hpp"
#include "trackdyn/core/vehicle.hpp"

namespace trackdyn::contact {

enum class ShearFormulation {
  Transport,  // states s per cell, transported along the patch (valid at any belt speed)
  Classic,    // stateless: contact time t = distance from the entering edge / |V_t| (singular as V_t -> 0)
};

enum class PressureSpread {
  Tributary,   // each wheel's load uniformly over the cells within +- half the spacing to its neighbours
  UnderWheel,  // each wheel's load uniformly over the cells within +- half a shoe pitch of the wheel
};

// Parameters of the model (the scenario's `contact: {model: shear_cells, shear_cells: {...}}` group).
struct ShearCellsParams {
  double shear_modulus_m = 0.02;  // K
  double damping_ratio = 0.5;     // zeta of the hull's vibration on the contact's shear stiffness
  int cells_along = 1;            // per shoe, along the track
  int cells_across = 2;           // per shoe, across the track
  ShearFormulation formulation = ShearFormulation::Transport;
  PressureSpread pressure_spread = PressureSpread::Tributary;

  template <class V>
  void visit(V& v) {
    v.field("shear_modulus_m", shear_modulus_m,
            {.unit = "m", .doc = "shear deformation modulus K of tau = p mu (1 - exp(-j/K)); ASSUMED default, rubber pads "
                                 "on firm ground are of the order of centimetres",
             .min = 0.0, .max = 10.0, .min_open = true});
    v.field("damping_ratio", damping_ratio,
            {.doc = "transient damping of the shear states: damping ratio zeta of the hull's rigid-body vibration on "
                    "the initial shear stiffness mu W / K, i.e. tau = -p mu sat(s + T_d ds/dt), T_d = 2 zeta sqrt(K / (mu "
                    "g)); acts only while the states change (steady results do not depend on it); ASSUMED default",
             .min = 0.0, .max = 10.0});
    v.field("cells_along", cells_along, {.doc = "cells per shoe along the track", .min = 1, .max = 64});
    v.field("cells_across", cells_across, {.doc = "cells per shoe across the track", .min = 1, .max = 64});
    v.choice("formulation", formulation,
             {{"transport", ShearFormulation::Transport}, {"classic", ShearFormulation::Classic}},
             {.doc = "transport: shear states advected along the patch (valid at zero belt speed); classic: contact "
                     "time = distance / belt speed (diverges as the belt speed goes to zero; for comparison only)"});
    v.choice("pressure_spread", pressure_spread,
             {{"tributary", PressureSpread::Tributary}, {"under_wheel", PressureSpread::UnderWheel}},
             {.doc = "how a road wheel's load is spread over the cells: tributary (+- half the wheel spacing) or "
                     "under_wheel (+- half a shoe pitch)"});
  }
};

// Track layout the model needs besides the shared geometry (from Vehicle::track.running_gear).
struct ShearCellsLayout {
  double shoe_pitch_m = 0.0;
  double shoe_width_m = 0.0;
  double pretension_N = 0.0;
  SprocketPosition sprocket = SprocketPosition::Front;
};

// One cell's state for plots (shear displacement and stress maps).
struct CellDiagnostics {
  double x_m = 0, y_m = 0;                   // cell centre in track axes
  int wheel = -1;                            // road wheel whose load the cell carries (-1: none)
  double pressure_Pa = 0;
  double slide_vx_mps = 0, slide_vy_mps = 0;  // cell sliding velocity on the ground (track axes)
  double utilisation_x = 0, utilisation_y = 0;  // s
  double shear_x_m = 0, shear_y_m = 0;        // equivalent shear displacement j = -K ln(1 - |s|) s/|s|
  double stress_x_Pa = 0, stress_y_Pa = 0;    // ground on track
  double contact_time_s = 0;                  // classic formulation: distance / |V_t| (transport: 0)
};

class ShearCellsContact final : public ContactModel {
 public:
  // Throws ConfigError naming the field (of ShearCellsParams, ShearCellsLayout or TrackModuleParams).
  ShearCellsContact(TrackModuleParams geometry, ShearCellsLayout layout, ShearCellsParams params);

  std::string_view name() const override { return "shear_cells"; }
  const TrackModuleParams& geometry() const override { return geom_; }
  const VariableList& state_variables() const override { return states_; }
  void initial_state(std::span<double> x) const override;
  // One sweep over the cells (state derivatives, per-wheel stress sums); the forces for any load then
  // cost O(wheels). evaluate() is prepare() + evaluate_prepared() (the interface's default).
  bool prepare(const TrackKinematics& k, std::span<const double> x, std::span<double> dxdt,
               LoadFreePart& part) const override;
  TrackForces evaluate_prepared(const TrackKinematics& k, const TrackLoad& load, const LoadFreePart& part,
                                WheelForce* wheels = nullptr) const override;

  // Grid
  std::size_t shoes() const { return shoes_; }
  std::size_t cells_x() const { return nx_; }
  std::size_t cells_y() const { return ny_; }
  std::size_t cell_count() const { return nx_ * ny_; }
  double cell_length_m() const { return dx_; }
  double cell_width_m() const { return dy_; }
  double damping_time_s() const { return damping_time_s_; }
  // Time scales: the initial shear stiffness strength / K (and its damping T_d), the relaxation of the
  // shear states K / V and their transport through a cell dx / V at a belt speed V.
  SlipCoupling slip_coupling(double load_N) const override;
  std::vector<sim::TimeScale> time_scales(double load_N, double speed_mps) const override;
  // The same for a shear strength `strength_N` of the whole patch (in words: `strength_words`) and a
  // shear modulus named `modulus` (soft_soil: the soil's).
  SlipCoupling slip_coupling(double strength_N, const std::string& strength_words, const std::string& modulus) const;
  std::vector<sim::TimeScale> time_scales(double speed_mps, const std::string& modulus) const;
  const ShearCellsParams& params() const { return params_; }
  const ShearCellsLayout& layout() const { return layout_; }

  // Normal load per road wheel (size geometry().wheel_x_m.size()) with the track-tension change on the
  // end wheels; returns the load status.
  LoadStatus wheel_loads(const TrackLoad& load, std::span<double> loads_N) const;
  // Front and rear free-span tensions for a longitudinal track force F (N): {front, rear}.
  std::array<double, 2> span_tensions(double longitudinal_force_N) const;
  // The wheel loads at the track's own longitudinal force: the span tensions that move load off the end
  // wheels come from F_L, which depends on the loads. `fx()` returns F_L for the loads just written into
  // N. Secant steps on r(T) = F_L(T) - T (piecewise linear: two or three passes), starting from the
  // hull's value load.tension_force_N. Returns the load status; N and `tension` hold the solution.
  template <class Fx>
  LoadStatus solve_wheel_loads(const TrackLoad& load, std::span<double> N, double& tension, Fx&& fx) const;
  // Cell layout: the road wheel whose load column ix carries (-1: none), cell centres, the pressure
  // under wheel w for its load N_w (uniform over its cells).
  int column_wheel(std::size_t ix) const { return column_wheel_[ix]; }
  double cell_x_m(std::size_t ix) const { return xc_[ix]; }
  double cell_y_m(std::size_t iy) const { return yc_[iy]; }
  double cell_area_m2() const { return area_; }
  double wheel_pressure_Pa(std::size_t w, double load_N) const { return load_N * inv_wheel_area_[w]; }
  // Per-cell diagnostics (out.size() == cell_count()), cell index = iy * cells_x() + ix, ix from the rear.
  void cells(const TrackKinematics& k, const TrackLoad& load, std::span<const double> x,
             std::span<CellDiagnostics> out) const;
  // The steady state of the discretised transport for constant kinematics (the fixed point the
  // integrator approaches), written into x. At V_t = 0 a cell's steady state is its sliding direction
  // (or, with no sliding, unchanged).
  void steady_state(const TrackKinematics& k, std::span<double> x) const;
  // Largest decay rate of the state equations at these kinematics, max(|v|/K + |V_t|/dx) (1/s): an
  // explicit integrator needs steps below ~3.3 / rate (dopri5) for stability.
  double stiffness_rate(const TrackKinematics& k) const;

 private:
  template <bool Classic>
  void sweep(const TrackKinematics& k, std::span<const double> x, std::span<double> dxdt, double* sx, double* sy,
             double* sm) const;

  TrackModuleParams geom_;
  TrackModuleParams base_;  // geom_ without the wheel-lift angles (the tension model is this model's own)
  ShearCellsLayout layout_;
  ShearCellsParams params_;
  std::size_t shoes_ = 0, nx_ = 0, ny_ = 0;
  double dx_ = 0, dy_ = 0, area_ = 0;
  double damping_time_s_ = 0;  // T_d
  std::vector<double> xc_, yc_;      // column / row centres
  std::vector<int> column_wheel_;    // wheel index per column (-1 none)
  std::vector<double> inv_wheel_area_;  // 1 / area carrying each wheel's load
  struct Run {
    std::size_t begin, end;  // columns [begin, end)
    int wheel;               // the wheel they carry (-1 none)
  };
  std::vector<Run> runs_;  // consecutive columns carrying the same wheel, rear to front
  double sin_front_ = 0, sin_rear_ = 0;        // of the free-span angles
  double wheel_mean_x_ = 0, wheel_sxx_ = 0;     // mean wheel position and sum of squared deviations
  VariableList states_;
};

template <class Fx>
LoadStatus ShearCellsContact::solve_wheel_loads(const TrackLoad& load, std::span<double> N, double& tension,
                                                Fx&& fx) const {
  tension = std::isfinite(load.tension_force_N) ? load.tension_force_N : 0.0;
  LoadStatus status = LoadStatus::Linear;
  const bool tension_matters = geom_.front_track_angle_rad > 0.0 || geom_.rear_track_angle_rad > 0.0;
  const double tol = 1e-12 * (std::abs(load.normal_load_N) + 1.0);
  double t_prev = 0.0, r_prev = 0.0;
  for (int it = 0; it < 50; ++it) {
    TrackLoad at = load;
    at.tension_force_N = tension;
    status = wheel_loads(at, N);
    const double f = fx();
    const double r = f - tension;
    if (!tension_matters || std::abs(r) <= tol) break;
    double next = f;
    if (it > 0 && r != r_prev) {
      const double secant = tension - r * (tension - t_prev) / (r - r_prev);
      if (std::isfinite(secant)) next = secant;
    }
    t_prev = tension;
    r_prev = r;
    tension = next;
  }
  return status;
}

// The running-gear layout of `vehicle` for the cell models (shear_cells, soft_soil); ConfigError naming
// vehicle.track.running_gear when the vehicle has none (`model` names the contact model in the message).
ShearCellsLayout cell_layout(const Vehicle& vehicle, std::string_view model);
// A cell model's ConfigError with its field named as a scenario names it: vehicle.track.running_gear.*,
// vehicle.track.shoe_width_m, the geometry's and the soil's fields as they are, the rest contact.<group>.*.
ConfigError scenario_field_error(const ConfigError& e, std::string_view group);

// The contact factory of the registry: geometry shared with the hull, the vehicle's running gear and
// shoe width, and this model's parameters. ConfigError names vehicle.track.* / shear_cells.* fields.
std::shared_ptr<const ContactModel> make_shear_cells_contact(const TrackModuleParams& geometry, const Vehicle& vehicle,
                                                             const ShearCellsParams& params);

const char* to_string(ShearFormulation f);

// The contact's states advanced from `x` over `duration_s` at constant kinematics and load: classical
// RK4 in `steps` equal steps (for studies and tests; whole-vehicle runs use the integrator layer).
void advance_states(const ShearCellsContact& c, const TrackKinematics& k, const TrackLoad& load, double duration_s,
                    long steps, std::span<double> x);

// Classic against transport formulation as the belt speed V_t goes to zero (docs/shear_cells.md, sec. 7):
// the track driving with its belt at V_t and sliding longitudinally at `slide_speed_mps` over the ground
// (v_x = V_t - slide speed, no yaw) since t = 0 from an undeformed contact, evaluated at t = duration_s.
struct BeltSpeedPoint {
  double belt_speed_mps = 0;
  double contact_time_s = 0;         // classic: contact time of the trailing cell, distance / V_t
  double slid_distance_m = 0;        // what a material point can have slid: slide speed x duration
  double classic_shear_m = 0;        // shear displacement of the trailing cell (along x, magnitude)
  double transport_shear_m = 0;      //   transport formulation, states integrated over duration_s
  double classic_force_N = 0;        // longitudinal force of the track
  double transport_force_N = 0;      //   transport formulation after duration_s
  double steady_force_N = 0;         //   transport formulation, steady state (duration -> infinity)
  double classic_stiffness_Nspm = 0;    // -dF_x/dv_x at zero sliding and an undeformed contact
  double transport_stiffness_Nspm = 0;  //   transport (instantaneous, states held: the damping term)
};
// `model` must use the transport formulation; its classic twin is built here. Belt speeds > 0 m/s.
// ConfigError (field duration_s) when the work, belt_speed_study_cell_updates(), exceeds
// kMaxBeltStudyCellUpdates (about 10 s).
std::vector<BeltSpeedPoint> belt_speed_study(const ShearCellsContact& model, const TrackLoad& load,
                                             double slide_speed_mps, double duration_s,
                                             std::span<const double> belt_speeds_mps);
// The study's work: RK4 steps (at least 2000, more when the states are stiff) times the cells of one
// track, summed over the belt speeds. Known before any work is done.
double belt_speed_study_cell_updates(const ShearCellsContact& model, double slide_speed_mps, double duration_s,
                                     std::span<const double> belt_speeds_mps);
inline constexpr double kMaxBeltStudyCellUpdates = 2e8;

}  // namespace trackdyn::contact
