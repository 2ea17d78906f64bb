#pragma once
// The vehicle description shared by every model: plain, validated, immutable once loaded.
// Lengths are full lengths (contact_length_m = 2L of the RMCS method, gauge_m = 2C).
#include <optional>
#include <string>
#include <vector>

#include "trackdyn/core/schema.hpp"

namespace trackdyn {

struct CentreOfGravity {
  double x_m = 0.0;       // forward of the midpoint between the two tracks' contact centres
  double y_m = 0.0;       // to the left of that midpoint
  double height_m = 0.0;  // above the ground plane

  template <class V>
  void visit(V& v) {
    v.field("x_m", x_m, {.unit = "m", .doc = "CoG ahead of the contact-patch centre (+ forward)", .min = -1e3, .max = 1e3, .plausible_min = -5.0, .plausible_max = 5.0});
    v.field("y_m", y_m, {.unit = "m", .doc = "CoG to the left of the vehicle centre-line", .min = -1e3, .max = 1e3, .plausible_min = -3.0, .plausible_max = 3.0});
    v.field("height_m", height_m, {.unit = "m", .doc = "CoG height above the ground", .min = 0.0, .max = 1e3, .plausible_min = 0.1, .plausible_max = 5.0});
  }
};

struct RoadWheels {
  int count = 5;
  std::vector<double> positions_m;  // empty: evenly spaced over the contact length, rear to front

  template <class V>
  void visit(V& v) {
    v.field("count", count, {.doc = "road (support) wheels per track", .min = 2, .max = 200, .plausible_min = 2, .plausible_max = 16});
    v.field("positions_m", positions_m,
            {.unit = "m", .doc = "wheel positions from the contact centre, + forward, rear to front; "
                                 "empty = evenly spaced from -contact_length/2 to +contact_length/2", .min = -1e4, .max = 1e4, .plausible_min = -10.0, .plausible_max = 10.0});
  }
};

// Where the drive sprocket sits (the shear_cells contact model, docs/shear_cells.md).
enum class SprocketPosition { Front, Rear };

// Track running gear needed by the shear_cells contact model (docs/shear_cells.md); optional so that
// vehicle files for the other models stay valid. Shoe width and the approach/departure angles are the
// track's shoe_width_m and front_/rear_track_angle_deg.
struct RunningGear {
  SprocketPosition sprocket = SprocketPosition::Front;
  double shoe_pitch_m = std::nan("");
  double pretension_N = 0.0;

  template <class V>
  void visit(V& v) {
    v.choice("sprocket", sprocket, {{"front", SprocketPosition::Front}, {"rear", SprocketPosition::Rear}},
             {.doc = "drive sprocket at the front or the rear of the track", .required = true});
    v.field("shoe_pitch_m", shoe_pitch_m,
            {.unit = "m", .doc = "track shoe pitch (length of one shoe along the track); at most the road-wheel spacing", .min = 0.0, .min_open = true, .required = true, .plausible_min = 0.03, .plausible_max = 0.5});
    v.field("pretension_N", pretension_N,
            {.unit = "N", .doc = "static track pretension (tension of the slack spans)", .min = 0.0, .max = 1e8, .plausible_max = 5e5});
  }
};

// The contact models that lay shoes on the ground (a contact patch of cells): they need the shoe width
// and the running gear (Spec::required_by; the scenario's contact.model).
inline constexpr std::string_view kShoeContactModels = "contact.model=shear_cells|soft_soil;model=ride";

struct Track {
  double contact_length_m = std::nan("");   // 2L
  double gauge_m = std::nan("");            // distance between track centre-lines, 2C
  double sprocket_radius_m = std::nan("");  // pitch radius (Thuvesen 1997: D_drive/2 incl. link height)
  double shoe_width_m = 0.0;
  double front_track_angle_deg = 0.0;  // alpha of the free track span at the front (wheel-lift term)
  double rear_track_angle_deg = 0.0;
  RoadWheels road_wheels;
  std::optional<RunningGear> running_gear;

  template <class V>
  void visit(V& v) {
    v.field("contact_length_m", contact_length_m,
            {.unit = "m", .doc = "ground-contact length of one track (2L)", .min = 0.0, .min_open = true, .required = true, .plausible_min = 0.3, .plausible_max = 12.0});
    v.field("gauge_m", gauge_m,
            {.unit = "m", .doc = "distance between the track centre-lines (2C)", .min = 0.0, .min_open = true, .required = true, .plausible_min = 0.3, .plausible_max = 6.0});
    v.field("sprocket_radius_m", sprocket_radius_m,
            {.unit = "m", .doc = "sprocket pitch radius (torque = track force x radius)", .min = 0.0, .min_open = true, .required = true, .plausible_min = 0.05, .plausible_max = 1.5});
    v.field("shoe_width_m", shoe_width_m, {.unit = "m", .doc = "track shoe width, the contact-patch width (0 = not given; unused by track_module and bristle)", .min = 0.0, .max = 1e3, .plausible_min = 0.05, .plausible_max = 2.0, .zero_is_unset = true, .required_by = kShoeContactModels});
    v.field("front_track_angle_deg", front_track_angle_deg,
            {.unit = "deg", .doc = "angle between ground and the free track span at the front", .min = 0.0, .max = 90.0, .max_open = true, .plausible_max = 60.0});
    v.field("rear_track_angle_deg", rear_track_angle_deg,
            {.unit = "deg", .doc = "angle between ground and the free track span at the rear", .min = 0.0, .max = 90.0, .max_open = true, .plausible_max = 60.0});
    v.group("road_wheels", road_wheels);
    v.optional_group("running_gear", running_gear, "sprocket position, shoe pitch, pretension (unused by track_module and bristle)",
                     kShoeContactModels);
  }
  void check(const schema::Context& ctx) const;
  void check_positions(const schema::Context& ctx) const;
  // Road-wheel x positions (m, + forward, rear to front), explicit or evenly spaced.
  std::vector<double> wheel_positions() const;
};

enum class SteeringPower { Regenerative, NonRegenerative };

struct Driveline {
  SteeringPower steering = SteeringPower::Regenerative;
  double engine_power_kW = 0.0;  // 0: not given

  template <class V>
  void visit(V& v) {
    v.choice("steering", steering,
             {{"regenerative", SteeringPower::Regenerative}, {"non_regenerative", SteeringPower::NonRegenerative}},
             {.doc = "steering transmission: regenerative (inner-track power returned) or not (dissipated in brakes)"});
    v.field("engine_power_kW", engine_power_kW,
            {.unit = "kW", .doc = "power available at the sprockets (0 = not given)", .min = 0.0, .max = 1e6, .plausible_min = 5.0, .plausible_max = 3000.0, .zero_is_unset = true});
  }
};

// Spring-dampers between hull and each track (Thuvesen 1997, sec. 3.1.3 / ch. 5: a translational and a
// rotational spring-damper per track module), used by load_transfer: suspension.
struct Suspension {
  double heave_stiffness_N_per_m = std::nan("");
  double heave_damping_Ns_per_m = std::nan("");
  double pitch_stiffness_Nm_per_rad = std::nan("");
  double pitch_damping_Nms_per_rad = std::nan("");
  double roll_radius_of_gyration_m = std::nan("");
  double pitch_radius_of_gyration_m = std::nan("");

  template <class V>
  void visit(V& v) {
    v.field("heave_stiffness_N_per_m", heave_stiffness_N_per_m,
            {.unit = "N/m", .doc = "vertical stiffness between hull and one track", .min = 0.0, .max = 1e12, .min_open = true, .required = true, .plausible_min = 1e4, .plausible_max = 1e8});
    v.field("heave_damping_Ns_per_m", heave_damping_Ns_per_m,
            {.unit = "N s/m", .doc = "vertical damping between hull and one track", .min = 0.0, .max = 1e12, .required = true, .plausible_max = 1e6});
    v.field("pitch_stiffness_Nm_per_rad", pitch_stiffness_Nm_per_rad,
            {.unit = "N m/rad", .doc = "pitch stiffness between hull and one track", .min = 0.0, .max = 1e12, .min_open = true, .required = true, .plausible_min = 1e3, .plausible_max = 1e9});
    v.field("pitch_damping_Nms_per_rad", pitch_damping_Nms_per_rad,
            {.unit = "N m s/rad", .doc = "pitch damping between hull and one track", .min = 0.0, .max = 1e12, .required = true, .plausible_max = 1e7});
    v.field("roll_radius_of_gyration_m", roll_radius_of_gyration_m,
            {.unit = "m", .doc = "hull radius of gyration about its longitudinal axis", .min = 0.0, .max = 1e3, .min_open = true, .required = true, .plausible_min = 0.1, .plausible_max = 10.0});
    v.field("pitch_radius_of_gyration_m", pitch_radius_of_gyration_m,
            {.unit = "m", .doc = "hull radius of gyration about its lateral axis", .min = 0.0, .max = 1e3, .min_open = true, .required = true, .plausible_min = 0.1, .plausible_max = 10.0});
  }
};

// An end wheel of the track (idler or drive sprocket) as the ride model needs it: where its axle is.
// Positions are from the contact centre (as the road wheels'), heights above the ground plane.
struct EndWheel {
  double x_m = std::nan("");             // absent: from the track angle at that end
  double axle_height_m = std::nan("");
  double radius_m = 0.0;                  // idler only (the sprocket's is track.sprocket_radius_m)

  template <class V>
  void visit(V& v, bool idler) {
    v.field("x_m", x_m,
            {.unit = "m", .doc = "axle position from the contact centre, + forward; absent: where the free span at the "
                                 "track's front_/rear_track_angle_deg from the end road wheel meets this wheel",
             .min = -1e3, .max = 1e3, .plausible_min = -10.0, .plausible_max = 10.0});
    v.field("axle_height_m", axle_height_m,
            {.unit = "m", .doc = "axle height above the ground plane (vehicle at its design position)", .min = 0.0,
             .max = 100.0, .min_open = true, .required = true, .plausible_min = 0.1, .plausible_max = 3.0});
    if (idler)
      v.field("radius_m", radius_m, {.unit = "m", .doc = "idler radius (to the track's inner face)", .min = 0.0,
                                     .max = 10.0, .min_open = true, .required = true, .plausible_min = 0.05,
                                     .plausible_max = 1.5});
  }
};
struct Idler : EndWheel {
  template <class V>
  void visit(V& v) { EndWheel::visit(v, true); }
};
struct SprocketAxle : EndWheel {
  template <class V>
  void visit(V& v) { EndWheel::visit(v, false); }
};

// What only the ride model (model: ride) needs besides the rest of the vehicle: the road wheels' own
// mass and size, the suspension's travel stops, and where idler and sprocket sit. The ride model takes
// the rest (half mass, pitch inertia, per-wheel springs and dampers, wheel positions, shoes) from the
// vehicle's other groups (docs/ride.md, "One vehicle file").
struct RideGear {
  double road_wheel_mass_kg = std::nan("");
  double road_wheel_radius_m = std::nan("");
  double jounce_travel_m = std::nan("");
  double rebound_travel_m = std::nan("");
  double stop_stiffness_ratio = 10.0;
  double max_sinkage_m = 0.0;  // 0: the vehicle's ground_clearance_m
  Idler idler;
  SprocketAxle sprocket;

  template <class V>
  void visit(V& v) {
    v.field("road_wheel_mass_kg", road_wheel_mass_kg,
            {.unit = "kg", .doc = "unsprung mass per road wheel (wheel, arm share, hub)", .min = 0.0, .max = 1e6,
             .min_open = true, .required = true, .plausible_min = 5.0, .plausible_max = 2000.0});
    v.field("road_wheel_radius_m", road_wheel_radius_m,
            {.unit = "m", .doc = "road-wheel radius (to the track's inner face)", .min = 0.0, .max = 10.0,
             .min_open = true, .required = true, .plausible_min = 0.05, .plausible_max = 1.0});
    v.field("jounce_travel_m", jounce_travel_m,
            {.unit = "m", .doc = "upward wheel travel from the design position to the bump (jounce) stop", .min = 0.0,
             .max = 10.0, .min_open = true, .required = true, .plausible_min = 0.02, .plausible_max = 1.0});
    v.field("rebound_travel_m", rebound_travel_m,
            {.unit = "m", .doc = "downward wheel travel from the design position to the rebound stop", .min = 0.0,
             .max = 10.0, .min_open = true, .required = true, .plausible_min = 0.02, .plausible_max = 1.0});
    v.field("stop_stiffness_ratio", stop_stiffness_ratio,
            {.doc = "rate of each travel stop as a multiple of the wheel's spring rate", .min = 0.0, .max = 1e4,
             .min_open = true, .plausible_min = 2.0, .plausible_max = 100.0});
    v.field("max_sinkage_m", max_sinkage_m,
            {.unit = "m", .doc = "sinkage at which the ride model calls the vehicle immobilised (0 = ground_clearance_m)",
             .min = 0.0, .max = 100.0, .plausible_min = 0.02, .plausible_max = 2.0, .zero_is_unset = true});
    v.group("idler", idler, "the idler (the track's end wheel that is not the sprocket)");
    v.group("sprocket", sprocket, "the drive sprocket's axle (its radius is track.sprocket_radius_m)");
  }
};

struct Vehicle {
  std::string name;
  std::string source;  // where the numbers come from
  double mass_kg = std::nan("");
  double yaw_radius_of_gyration_m = 0.0;  // 0: not given (transient models require it)
  std::optional<double> ground_clearance_m;  // hull belly above the ground (soft soil: immobilised beyond it)
  CentreOfGravity cog;
  Track track;
  Driveline driveline;
  std::optional<Suspension> suspension;
  std::optional<RideGear> ride;

  template <class V>
  void visit(V& v) {
    v.field("name", name, {.doc = "display name"});
    v.field("source", source, {.doc = "provenance of the data (cite, or mark values as assumed)"});
    v.field("mass_kg", mass_kg, {.unit = "kg", .doc = "vehicle mass (the largest tracked machines, bucket-wheel excavators, weigh about 1.4e7 kg)", .min = 0.0, .max = 1e8, .min_open = true, .required = true, .plausible_min = 100.0, .plausible_max = 2e5});
    v.field("yaw_radius_of_gyration_m", yaw_radius_of_gyration_m,
            {.unit = "m", .doc = "radius of gyration about the vertical axis through the CoG (0 = not given; the steady-state analysis does not use it)", .min = 0.0, .max = 1e3, .plausible_min = 0.1, .plausible_max = 10.0, .zero_is_unset = true, .required_by = "model=planar"});
    v.field("ground_clearance_m", ground_clearance_m,
            {.unit = "m", .doc = "height of the hull's belly above the ground; on soft soil (contact: soft_soil) a rut "
                                 "deeper than this leaves the vehicle immobilised (absent: not checked)",
             .min = 0.0, .max = 100.0, .min_open = true, .plausible_min = 0.05, .plausible_max = 2.0});
    v.group("cog", cog, "centre of gravity");
    v.group("track", track, "one track (both tracks are alike)");
    v.group("driveline", driveline, "driveline and steering transmission");
    v.optional_group("suspension", suspension,
                     "hull-track spring-dampers (transient load_transfer: suspension; the ride model's per-wheel "
                     "springs and pitch inertia)",
                     "load_transfer=suspension;model=ride");
    v.optional_group("ride", ride, "road wheels, travel stops, idler and sprocket axles of the ride model",
                     "model=ride");
  }
  void check(const schema::Context& ctx) const;

  double weight_N(double g) const { return mass_kg * g; }
  double semi_length_m() const { return 0.5 * track.contact_length_m; }  // RMCS L
  double semi_track_m() const { return 0.5 * track.gauge_m; }            // RMCS C
};

}  // namespace trackdyn
