#pragma once
// Soft-soil contact model of one track on track-shoe cells (docs/soft_soil.md): the shear-displacement
// cells of `shear_cells` (shear states transported along the patch: valid at zero belt speed and in
// reverse) with the Mohr-Coulomb/Janosi-Hanamoto shear strength of a soil, plus sinkage, compaction
// resistance and lateral bulldozing from the Bekker/Wong soil, on terrain memory in the ground frame:
//  * pressure per cell: each road wheel's load spread over the cells it carries (as shear_cells);
//  * sinkage: Bekker's p = (k_c/b + k_phi) z^n on first loading, Wong's unloading/reloading line
//    p = p_max - k_u (z_max - z) where the ground was pressed before (by this pass, the other track or
//    an earlier pass: the terrain memory);
//  * shear stress tau = -(c + p tan phi) s (|s| = 1 - exp(-|j|/K), in the direction of the shear
//    displacement j): the ground's force through the belt;
//  * compaction (motion) resistance: the work of pressing the soil per distance travelled, per row of
//    cells b_row * sum (E(z_i) - E(z_before)) with E(z) = k z^(n+1)/(n+1), opposing the row's motion;
//  * lateral bulldozing: the passive earth pressure of the soil a skidding track pushes sideways
//    (Rankine / Bekker), per cell column 0.5 gamma z^2 K_p + 2 c z sqrt(K_p) per metre, opposing the
//    column's lateral sliding.
// Track axes as contact_model.hpp (x forward, y left, origin C); sinkage z down positive (m).
#include <cmath>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "trackdyn/contact/contact_model.hpp"
#include "trackdyn/contact/shear_cells.hpp"
#include "trackdyn/core/schema.hpp"
#include "trackdyn/core/vehicle.hpp"
#include "trackdyn/terrain/soil.hpp"

namespace trackdyn::contact {

// The scenario's `contact: {model: soft_soil, soft_soil: {...}}` group. The soil itself is the
// scenario's `soil:` (a soil file or its fields inline).
struct SoftSoilParams {
  double damping_ratio = 0.5;
  int cells_along = 2;
  int cells_across = 2;
  double grid_spacing_m = 0.05;
  int max_grid_tiles = 4096;
  double resistance_speed_mps = 0.05;
  double layer_depth_m = 0.0;  // 0: deep soil
  bool compaction_resistance = true;
  bool bulldozing = true;

  template <class V>
  void visit(V& v) {
    v.field("damping_ratio", damping_ratio,
            {.doc = "transient damping of the shear states (as shear_cells; the effective friction is tan(phi) + c A / "
                    "W); ASSUMED default",
             .min = 0.0, .max = 10.0});
    v.field("cells_along", cells_along, {.doc = "cells per shoe along the track", .min = 1, .max = 64});
    v.field("cells_across", cells_across, {.doc = "cells per shoe across the track", .min = 1, .max = 64});
    v.field("grid_spacing_m", grid_spacing_m,
            {.unit = "m", .doc = "node spacing of the terrain memory (ruts) in the ground frame", .min = 0.001, .max = 10.0,
             .plausible_min = 0.01, .plausible_max = 0.5});
    v.field("max_grid_tiles", max_grid_tiles,
            {.doc = "terrain-memory tiles (32 x 32 nodes, 8 KiB each) kept; the oldest ground is forgotten beyond it",
             .min = 1, .max = 1000000});
    v.field("resistance_speed_mps", resistance_speed_mps,
            {.unit = "m/s", .doc = "speed over which the compaction and bulldozing resistances build up against the motion "
                                   "(their direction is regularised below it)",
             .min = 0.0, .max = 10.0, .min_open = true, .plausible_min = 0.001, .plausible_max = 0.5});
    v.field("layer_depth_m", layer_depth_m,
            {.unit = "m", .doc = "depth of the soft layer over firm ground (a snow cover, a sand layer): the sinkage stops "
                                 "there; 0: deep soil (Bekker's law at any depth)",
             .min = 0.0, .max = 100.0, .plausible_max = 5.0, .zero_is_unset = true});
    v.field("compaction_resistance", compaction_resistance,
            {.doc = "the compaction (motion) resistance of the rut acts on the hull"});
    v.field("bulldozing", bulldozing, {.doc = "the lateral bulldozing resistance of a skidding track acts on the hull"});
  }
};

// What the model takes from the vehicle and the ground besides the shared geometry.
struct SoftSoilSetup {
  soft::Soil soil;
  double ground_clearance_m = std::nan("");  // NaN: the belly check is off
  double gravity_mps2 = 9.81;
  double static_load_N = 0.0;  // per track, for the effective friction of the damping time
};

class SoftSoilContact final : public ContactModel {
 public:
  // Throws ConfigError naming the field.
  SoftSoilContact(TrackModuleParams geometry, ShearCellsLayout layout, SoftSoilSetup setup, SoftSoilParams params);

  std::string_view name() const override { return "soft_soil"; }
  const TrackModuleParams& geometry() const override { return geom_; }
  const VariableList& state_variables() const override { return shear_.state_variables(); }
  void initial_state(std::span<double> x) const override { shear_.initial_state(x); }
  bool prepare(const TrackKinematics& k, std::span<const double> x, std::span<double> dxdt,
               LoadFreePart& part) const override;
  TrackForces evaluate_prepared(const TrackKinematics& k, const TrackLoad& load, const LoadFreePart& part,
                                WheelForce* wheels = nullptr) const override;

  bool uses_terrain_memory() const override { return true; }
  double terrain_grid_spacing_m() const override { return params_.grid_spacing_m; }
  std::size_t terrain_grid_max_tiles() const override { return static_cast<std::size_t>(params_.max_grid_tiles); }
  // Judges both tracks (belly on the ground: the deepest sinkage beyond the ground clearance), then
  // presses what they left; one evaluation per track serves both.
  void after_step(std::span<const TrackStep> tracks, double dt_s, soft::RutGrid& ruts,
                  std::span<std::string> verdicts) const override;
  // The press of one track alone (as after_step() does for each track).
  void press(const TrackKinematics& k, const TrackLoad& load, std::span<const double> x, double dt_s,
             soft::RutGrid& ruts) const;
  const VariableList& diagnostic_variables() const override { return diagnostics_; }
  void diagnostics(const TrackKinematics& k, const TrackLoad& load, std::span<const double> x,
                   std::span<double> out) const override;
  // Time scales of the shear cells with the soil's strength c A + tan(phi) G and shear modulus K.
  SlipCoupling slip_coupling(double load_N) const override;
  std::vector<sim::TimeScale> time_scales(double load_N, double speed_mps) const override;

  // The soil under this track and its shear cells.
  const soft::SoilLaw& soil_law() const { return law_; }
  const SoftSoilSetup& setup() const { return setup_; }
  const SoftSoilParams& params() const { return params_; }
  const ShearCellsContact& cells() const { return shear_; }

  // What the soil does at (k, loads N per wheel): the resistances and their moments and the sinkage
  // statistics; with `z`, the sinkage of every cell (index iy * cells_x + ix).
  struct SoilState {
    double resistance_x_N = 0, bulldozing_y_N = 0, moment_Nm = 0;  // on the track, + forward / left / CCW
    double compaction_N = 0, bulldozing_N = 0;                     // magnitudes (of the full resistance)
    double sinkage_front_m = 0, sinkage_rear_m = 0, sinkage_mean_m = 0, sinkage_max_m = 0;
  };
  SoilState soil_state(const TrackKinematics& k, const double* wheel_loads_N, double* z = nullptr) const;

 private:
  // The load-independent part of the soil terms at kinematics k (prep_size() values): per row and wheel
  // run whether ground pressed before lies under it, per wheel run the bulldozing weights of the outer
  // rows sum dx sat(v_lat) (and their moments), the terrain memory under every cell and the virgin
  // pressure at that depth, per column sat(v_lat).
  std::size_t prep_size() const { return 1 + ny_ * runs_.size() + 4 * runs_.size() + 2 * nx_ * ny_ + nx_; }
  void prepare_soil(const TrackKinematics& k, double* prep) const;
  // The soil terms for wheel loads N from a prepared part; z (optional) gets every cell's sinkage.
  SoilState soil_from(const TrackKinematics& k, const double* N, const double* prep, double* z) const;
  // Shear force sums -> forces for wheel loads N: fx, fy, moment (through the belt).
  void shear_forces(const double* sums, const double* N, double& fx, double& fy, double& m) const;
  // From a prepared part: the wheel loads N (with the span tensions of the track's own force), the
  // forces and the soil state; z (optional) gets every cell's sinkage.
  struct Solved {
    TrackForces forces;
    SoilState soil;
  };
  Solved solve(const TrackKinematics& k, const TrackLoad& load, const LoadFreePart& part, double* N, double* z) const;
  // One whole evaluation at (k, load, x) for the after-step work: loads, forces, soil state, and the
  // sinkage of every cell when `with_sinkage`.
  struct Ground {
    std::vector<double> N, z;
    Solved solved;
  };
  Ground ground(const TrackKinematics& k, const TrackLoad& load, std::span<const double> x, bool with_sinkage) const;
  std::string verdict(const SoilState& s) const;
  void press_ground(const TrackKinematics& k, const Ground& g, double dt_s, soft::RutGrid& ruts) const;
  struct Run {
    std::size_t begin, end;  // columns [begin, end), rear to front
    int wheel;               // the wheel they carry (-1 none)
  };
  std::vector<Run> runs_;
  std::size_t nx_ = 0, ny_ = 0;

  TrackModuleParams geom_;
  SoftSoilSetup setup_;
  SoftSoilParams params_;
  ShearCellsContact shear_;  // unit friction: its sums are pure utilisation sums
  soft::SoilLaw law_;
  double K_p_ = 1.0, sqrt_K_p_ = 1.0;
  VariableList diagnostics_;
};

std::shared_ptr<const ContactModel> make_soft_soil_contact(const TrackModuleParams& geometry, const Vehicle& vehicle,
                                                           const soft::Soil& soil, double gravity_mps2,
                                                           const SoftSoilParams& params);

}  // namespace trackdyn::contact
