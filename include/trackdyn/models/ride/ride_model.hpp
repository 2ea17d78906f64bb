#pragma once
// Ride and traction of a tracked vehicle on soft random terrain: half-vehicle (one track), hull heave
// and pitch, road wheels on suspension spring-dampers, a taut track of rigid shoes on Bekker/Wong soil
// with memory, Janosi shear, sprocket speed prescribed (Li & Tang 2015). Equations: docs/ride.md.
//
// Axes: ground x forward (direction of travel), z up; pitch positive nose-up. Road wheels are numbered
// 1 = front ... n = rear in outputs (Li & Tang's numbering); parameters list them rear to front.
#include <memory>
#include <optional>
#include <limits>
#include <string>
#include <vector>

#include "trackdyn/core/model.hpp"
#include "trackdyn/core/vehicle.hpp"
#include "trackdyn/terrain/road_profile.hpp"
#include "trackdyn/terrain/soil.hpp"
#include "trackdyn/terrain/terrain_memory.hpp"

namespace trackdyn::soft {

// The half vehicle (one track side) of a ride run. Derived from the full vehicle file by half_vehicle()
// (docs/ride.md, "One vehicle file"); the older half-vehicle file format is still read.
struct RideVehicle {
  std::string name, source;
  double half_vehicle_mass_kg = 20000.0;
  double pitch_inertia_kgm2 = 115680.6;
  double road_wheel_mass_kg = 150.0;
  double road_wheel_radius_m = 0.30;
  std::vector<double> road_wheel_x_m{-2.30, -1.38, -0.46, 0.46, 1.38, 2.30};
  double road_wheel_axle_below_cog_m = 0.30;
  double suspension_stiffness_N_per_m = 170e3;
  double suspension_damping_Ns_per_m = 5e3;
  double suspension_travel_m = 0.30;
  double rebound_travel_m = 0.0;  // 0: no rebound stop
  double stop_stiffness_ratio = 10.0;
  SprocketPosition sprocket = SprocketPosition::Rear;
  double idler_x_m = 3.15, idler_axle_above_cog_m = 0.10, idler_radius_m = 0.20;
  double sprocket_x_m = -3.15, sprocket_axle_above_cog_m = 0.10, sprocket_pitch_radius_m = 0.25;
  double track_pretension_N = 40e3;
  double shoe_width_m = 0.464;
  double shoe_pitch_m = 0.153;
  double max_sinkage_m = 0.20;
  bool derived_from_vehicle_file = false;  // not a field: set by half_vehicle(), names parameters in messages

  template <class V>
  void visit(V& v) {
    v.field("name", name, {.doc = "display name"});
    v.field("source", source, {.doc = "provenance of the data (cite, or mark values as assumed)"});
    v.field("half_vehicle_mass_kg", half_vehicle_mass_kg,
            {.unit = "kg", .doc = "mass of half the vehicle (one track side), road wheels included", .min = 0.0, .max = 1e8,
             .min_open = true});
    v.field("pitch_inertia_kgm2", pitch_inertia_kgm2,
            {.unit = "kg m^2", .doc = "pitch moment of inertia of the half hull about its CoG", .min = 0.0, .min_open = true});
    v.field("road_wheel_mass_kg", road_wheel_mass_kg, {.unit = "kg", .doc = "unsprung mass per road wheel", .min = 0.0, .min_open = true});
    v.field("road_wheel_radius_m", road_wheel_radius_m, {.unit = "m", .doc = "road-wheel radius", .min = 0.0, .min_open = true});
    v.field("road_wheel_x_m", road_wheel_x_m,
            {.unit = "m", .doc = "road-wheel axle positions from the CoG, + forward, rear to front", .min = -1e3, .max = 1e3});
    v.field("road_wheel_axle_below_cog_m", road_wheel_axle_below_cog_m,
            {.unit = "m", .doc = "road-wheel axles below the CoG at the design position (spring preload = hull weight / wheel count)"});
    v.field("suspension_stiffness_N_per_m", suspension_stiffness_N_per_m,
            {.unit = "N/m", .doc = "spring rate per road wheel", .min = 0.0, .min_open = true});
    v.field("suspension_damping_Ns_per_m", suspension_damping_Ns_per_m,
            {.unit = "N s/m", .doc = "damping per road wheel", .min = 0.0});
    v.field("suspension_travel_m", suspension_travel_m,
            {.unit = "m", .doc = "jounce travel: upward wheel travel from the design position to the bump stop", .min = 0.0,
             .max = 10.0, .min_open = true});
    v.field("rebound_travel_m", rebound_travel_m,
            {.unit = "m", .doc = "downward wheel travel from the design position to the rebound stop (0 = no rebound stop)",
             .min = 0.0, .max = 10.0, .zero_is_unset = true});
    v.field("stop_stiffness_ratio", stop_stiffness_ratio,
            {.doc = "rate of each travel stop as a multiple of the wheel's spring rate", .min = 0.0, .max = 1e4,
             .min_open = true});
    v.choice("sprocket", sprocket, {{"rear", SprocketPosition::Rear}, {"front", SprocketPosition::Front}},
             {.doc = "drive sprocket at the rear (idler at the front) or at the front (idler at the rear)"});
    v.field("idler_x_m", idler_x_m, {.unit = "m", .doc = "idler axle from the CoG, + forward", .min = -1e3, .max = 1e3});
    v.field("idler_axle_above_cog_m", idler_axle_above_cog_m, {.unit = "m", .doc = "idler axle above the CoG"});
    v.field("idler_radius_m", idler_radius_m, {.unit = "m", .doc = "idler radius", .min = 0.0, .min_open = true});
    v.field("sprocket_x_m", sprocket_x_m,
            {.unit = "m", .doc = "driving sprocket axle from the CoG, + forward", .min = -1e3, .max = 1e3});
    v.field("sprocket_axle_above_cog_m", sprocket_axle_above_cog_m, {.unit = "m", .doc = "sprocket axle above the CoG"});
    v.field("sprocket_pitch_radius_m", sprocket_pitch_radius_m,
            {.unit = "m", .doc = "sprocket pitch radius (track speed = radius x sprocket speed)", .min = 0.0, .min_open = true});
    v.field("track_pretension_N", track_pretension_N, {.unit = "N", .doc = "track pretension (slack side tension)", .min = 0.0});
    v.field("shoe_width_m", shoe_width_m, {.unit = "m", .doc = "track shoe width b", .min = 0.0, .min_open = true});
    v.field("shoe_pitch_m", shoe_pitch_m, {.unit = "m", .doc = "track shoe pitch (pin to pin) L", .min = 0.0, .min_open = true});
    v.field("max_sinkage_m", max_sinkage_m,
            {.unit = "m", .doc = "sinkage at which the vehicle counts as immobilised (verdict)", .min = 0.0, .min_open = true});
  }
  void check(const schema::Context& ctx) const;
  double hull_mass_kg() const { return half_vehicle_mass_kg - road_wheel_mass_kg * static_cast<double>(road_wheel_x_m.size()); }
  // The track's end wheels, rear and front (sprocket or idler): axle from the CoG (+ forward), above it, radius.
  struct End {
    double x_m, above_cog_m, radius_m;
  };
  End rear_end() const;
  End front_end() const;
};

// The half vehicle of the ride model from the vehicle file every model reads: half the mass, pitch
// inertia (m/2) k_pitch^2 and per-wheel spring and damper (heave rate / wheel count) from `suspension`,
// wheel positions from `track.road_wheels` (relative to the CoG), shoes from `track.running_gear`, and
// what only the ride model needs from `ride`. ConfigError names the vehicle file's field (file empty).
RideVehicle half_vehicle(const Vehicle& vehicle);

// Sprocket speed: RecurDyn/ADAMS cubic STEP from 0 at t = 0 to omega_max at ramp_time, then constant.
// Slip: `dynamic` (default) integrates the forward motion of the half vehicle under soil thrust minus
// compaction and internal resistance, so the slip i = 1 - v / (r omega) follows from the force balance;
// `prescribed` imposes v = (1 - slip) r omega as Li & Tang 2015 do.
enum class SlipModel { Dynamic, Prescribed };

struct RideDrive {
  double max_sprocket_speed_radps = 67.0;
  double ramp_time_s = 6.0;
  SlipModel slip_model = SlipModel::Dynamic;
  double slip = 0.05;
  double internal_resistance_coefficient = 0.0;

  template <class V>
  void visit(V& v) {
    v.field("max_sprocket_speed_radps", max_sprocket_speed_radps,
            {.unit = "rad/s", .doc = "final sprocket angular speed (Li & Tang 2015: 67 rad/s ~ 60 km/h)", .min = 0.0,
             .max = 1e4});
    v.field("ramp_time_s", ramp_time_s, {.unit = "s", .doc = "duration of the cubic STEP from rest", .min = 0.0, .max = 1e5});
    v.choice("slip_model", slip_model, {{"dynamic", SlipModel::Dynamic}, {"prescribed", SlipModel::Prescribed}},
             {.doc = "dynamic: forward motion from thrust - resistance (slip follows); prescribed: constant slip"});
    v.field("slip", slip, {.doc = "track slip i = 1 - v / (r omega) for slip_model: prescribed (Li & Tang's value is lost: "
                                  "assumed)",
                           .min = 0.0, .max = 1.0, .max_open = true});
    v.field("internal_resistance_coefficient", internal_resistance_coefficient,
            {.doc = "running-gear internal resistance / weight (slip_model: dynamic; Li & Tang neglect it)", .min = 0.0,
             .max = 1.0});
  }
  double sprocket_speed(double t) const;
  double sprocket_acceleration(double t) const;
  double sprocket_angle(double t) const;  // integral of the speed from 0
};

enum class RoadType { Flat, Iso8608, Csv };
enum class GroundType { Soft, Rigid };

struct RideGround {
  GroundType type = GroundType::Soft;
  std::string soil_file;  // relative to the scenario file
  double rigid_stiffness_N_per_m3 = 2e8;
  double rigid_friction_coefficient = 0.8;
  RoadType road = RoadType::Iso8608;
  RandomRoadParams iso8608;
  std::string road_csv_file;
  double sample_spacing_m = 0.02;

  template <class V>
  void visit(V& v) {
    v.choice("type", type, {{"soft", GroundType::Soft}, {"rigid", GroundType::Rigid}},
             {.doc = "soft: Bekker/Wong soil from soil_file; rigid: stiff linear foundation (soft-soil terms off)"});
    v.field("soil", soil_file, {.doc = "soil YAML (type soft), relative to this file"});
    v.field("rigid_stiffness_N_per_m3", rigid_stiffness_N_per_m3,
            {.unit = "N/m^3", .doc = "foundation modulus of the rigid ground", .min = 0.0, .min_open = true});
    v.field("rigid_friction_coefficient", rigid_friction_coefficient,
            {.doc = "shoe-ground friction coefficient of the rigid ground", .min = 0.0, .max = 5.0});
    v.choice("road", road, {{"flat", RoadType::Flat}, {"iso8608", RoadType::Iso8608}, {"csv", RoadType::Csv}},
             {.doc = "road profile: flat, ISO 8608 random (iso8608 group) or measured (road_csv)"});
    v.group("iso8608", iso8608, "ISO 8608 random road");
    v.field("road_csv", road_csv_file, {.doc = "CSV distance_m,height_m (road: csv), relative to this file"});
    v.field("sample_spacing_m", sample_spacing_m,
            {.unit = "m", .doc = "terrain grid spacing (road heights and soil memory)", .min = 1e-4, .max = 1.0});
  }
};


// Everything the model needs, resolved (files loaded).
struct RideSetup {
  RideVehicle vehicle;
  Soil soil;
  RoadProfile road;
  RideDrive drive;
  double duration_s = 20.0;
  double sample_spacing_m = 0.02;
};

// Per-evaluation results, used by derivatives and outputs.
struct RideForces {
  double hull_force_z = 0, hull_moment = 0;  // excluding gravity
  std::vector<double> wheel_track_force;     // on each wheel from the track (up), rear to front
  std::vector<double> wheel_susp_force;      // spring+damper (compression +), rear to front
  std::vector<double> wheel_sinkage;         // at each wheel's track node
  std::vector<double> wheel_travel;          // up from the design position (jounce +), rear to front
  double stop_force = 0;                     // sum of the travel stops' force magnitudes
  std::vector<double> wheel_shoe_pressure;   // largest pressure of the shoe under the wheel
  double idler_force_z = 0, sprocket_force_z = 0;
  double thrust = 0, compaction_resistance = 0, soil_normal_total = 0;
  double max_sinkage = 0;
  double shoe_phase = 0;
  long shoe_first = 0;  // index of the first shoe in the scratch arrays
};

struct RideData : sim::ModelData {
  TerrainGrid grid;
  // scratch (sized once in make_data; derivatives never allocate)
  std::vector<double> shoe_N, shoe_M, shoe_shear, shoe_ahead, node_F, node_x, node_z, span_T;
  RideForces f;
};

class RideModel final : public sim::Model {
 public:
  explicit RideModel(RideSetup setup);
  std::string_view name() const override { return "ride"; }
  const VariableList& state_variables() const override { return states_; }
  const VariableList& output_variables() const override { return outputs_; }
  // Input: sprocket_speed_radps (NaN: the drive's schedule), in [0, drive.max_sprocket_speed_radps].
  const VariableList& input_variables() const override;
  void scheduled_inputs(double t, std::span<double> u) const override;
  std::unique_ptr<sim::ModelData> make_data() const override;
  void initial_state(sim::ModelData& data, std::span<double> x, int& mode) const override;
  void derivatives(double t, std::span<const double> x, int mode, sim::ModelData& data,
                   std::span<double> dxdt) const override;
  void after_step(double t, std::span<const double> x, int mode, sim::ModelData& data) const override;
  void outputs(double t, std::span<const double> x, int mode, sim::ModelData& data, std::span<double> y) const override;
  void monitor(double t, std::span<const double> x, int mode, sim::ModelData& data, sim::Verdict& v) const override;
  std::vector<double> breakpoints() const override;
  std::string describe_state(std::span<const double> x, int mode) const override;
  std::vector<sim::TimeScale> time_scales() const override;
  // "rut_profile": the terrain memory where the run ended, every grid point the track pressed (x, the
  // road's height there, the rut depth: the largest sinkage).
  std::vector<sim::MemoryMapInfo> memory_maps() const override;
  std::vector<double> memory_map(std::size_t k, const sim::ModelData& data) const override;

  const RideSetup& setup() const { return s_; }
  std::size_t wheel_count() const { return nw_; }
  // Upper bound of the distance travelled by t (no slip): sizes the terrain grid.
  double distance_bound(double t) const;
  // Static equilibrium at t = 0 (state without velocities) and the loads there.
  const std::vector<double>& static_state() const { return x_static_; }
  // Non-empty when the vehicle has no static equilibrium on this soil (it sinks without limit): a
  // physical finding, not bad input. Such a model cannot run (initial_state throws ConfigError).
  const std::string& no_static_equilibrium() const { return no_equilibrium_; }
  // Evaluates all forces at (t, x) with the memory in `data` (no memory change).
  void evaluate(double t, std::span<const double> x, RideData& data, RideForces& f) const;
  // Sinkage along the track line at ground position X (uses the grid in data).
  double hull_static_height() const { return x_static_.empty() ? std::numeric_limits<double>::quiet_NaN() : x_static_[0]; }

 private:
  void node_geometry(double t, std::span<const double> x, RideData& d) const;
  double omega(double t, const sim::ModelData& d) const;
  double omega_rate(double t, const sim::ModelData& d) const;
  double speed(double t, std::span<const double> x, const sim::ModelData& d) const;
  void solve_static();
  std::string no_equilibrium_;
  RideSetup s_;
  SoilLaw law_;
  std::size_t nw_ = 0;
  double m_h_ = 0, free_length_ = 0;
  RideVehicle::End rear_{}, front_{};
  double k_stop_ = 0, jounce_ = 0, rebound_ = 0;  // stop rate N/m, travels m (rebound_ = inf: none)
  double grid_x0_ = 0;
  std::vector<double> road_h_;
  std::vector<double> x_static_, zmax_static_;
  VariableList states_, outputs_, inputs_;
};

}  // namespace trackdyn::soft
