#pragma once
// The Cletrac controlled-differential steering transmission with steering brakes (Gerbert & Olsson
// 1982, as summarised in Thuvesen 1997 Appendix A, eqs. A.16-A.31). Derivation, sign conventions and
// events: docs/driveline.md.
//
// Shafts: carrier c (engine side, engine speed Um wc, carrier torque Um Mm), brake drum b of the braked
// side, differential outputs 2 (inner = braked side) and 4 (outer), drive wheels wi = w2/Ut, wu = w4/Ut.
//   differential   w2 + w4 = 2 wc                    planetary   w2 - wc = Up (wb - wc)
//   slipping       Jc dwc/dt = Um Mm - Mb - (Mu + Mi)/Ut
//                  Jb (dwb/dt - dwc/dt) = (Up/Ut)(Mu - Mi) - Mb
//   locked (wb=0)  (Jc + Jb) dwc/dt = Um Mm - (Up/Ut)(Mu - Mi) - (Mu + Mi)/Ut
// with Mi = F_Li r, Mu = F_Lu r the torques the drive wheels deliver to the inner/outer track and Mb the
// torque the brake exerts on its drum (+ opposing + drum rotation): Mb = kb Mb(t) sign(wb) while slipping.
#include <cmath>
#include <optional>
#include <span>

#include "trackdyn/core/schema.hpp"
#include "trackdyn/driveline/drive_model.hpp"
#include "trackdyn/driveline/schedule.hpp"

namespace trackdyn::driveline {

// Which steering brake acts: its side is the inner track of the turn.
enum class TurnSide { Left, Right };

// How the dry-friction brake is modelled at zero drum speed.
enum class BrakeLaw {
  LockEvent,    // Coulomb torque kb Mb(t) sign(wb); the drum locks at wb = 0 (event) and releases when the
                // torque the lock must carry exceeds kb Mb(t). Exact, non-stiff. Recommended.
  Regularised,  // Mb = kb Mb(t) wb / sqrt(wb^2 + w_reg^2): no events, the drum creeps instead of locking;
                // stiff for small w_reg (time constant Jc Jb / (Jc + Jb) * w_reg / (kb Mb)).
};

struct CletracParams {
  TurnSide turn = TurnSide::Left;
  double carrier_inertia_kgm2 = std::nan("");  // Jc
  double brake_inertia_kgm2 = std::nan("");    // Jb
  double planetary_ratio = std::nan("");       // Up
  double engine_side_ratio = std::nan("");     // Um
  double track_side_ratio = std::nan("");      // Ut
  std::optional<double> drive_wheel_radius_m;  // r_d
  double brake_factor = 1.0;                   // kb
  Schedule engine_torque_Nm;                   // Mm(t)
  Schedule brake_torque_Nm;                    // Mb(t) >= 0 (the capacity is kb Mb(t))
  BrakeLaw brake_law = BrakeLaw::LockEvent;
  double brake_regularisation_radps = 0.1;     // w_reg, BrakeLaw::Regularised only

  template <class V>
  void visit(V& v) {
    v.choice("turn", turn, {{"left", TurnSide::Left}, {"right", TurnSide::Right}},
             {.doc = "side of the steering brake that acts (= inner track of the turn)"});
    v.field("carrier_inertia_kgm2", carrier_inertia_kgm2,
            {.unit = "kg m^2", .doc = "Jc: engine, transmission and brake drum inertia reduced to the carrier shaft", .min = 0.0, .min_open = true, .required = true, .plausible_min = 0.1, .plausible_max = 1e4});
    v.field("brake_inertia_kgm2", brake_inertia_kgm2,
            {.unit = "kg m^2", .doc = "Jb: transmission and brake drum inertia reduced to the brake shaft", .min = 0.0, .min_open = true, .required = true, .plausible_min = 0.01, .plausible_max = 1e3});
    v.field("planetary_ratio", planetary_ratio,
            {.doc = "Up = (w2 - wc)/(wb - wc), planetary speed ratio (zC zE)/(zD zF)", .min = 0.0, .max = 1.0, .min_open = true, .max_open = true, .required = true, .plausible_min = 0.05, .plausible_max = 0.95});
    v.field("engine_side_ratio", engine_side_ratio,
            {.doc = "Um = engine speed / carrier speed (carrier torque = Um Mm)", .min = 0.001, .max = 1e3, .required = true, .plausible_min = 0.2, .plausible_max = 20.0});
    v.field("track_side_ratio", track_side_ratio,
            {.doc = "Ut = differential output speed / drive-wheel speed", .min = 0.001, .max = 1e3, .required = true, .plausible_min = 0.5, .plausible_max = 20.0});
    v.field("drive_wheel_radius_m", drive_wheel_radius_m,
            {.unit = "m", .doc = "r_d, (fictitious) drive-wheel radius: wheel torque = F_L r_d (absent: the vehicle's "
                                 "sprocket radius)", .min = 0.0, .max = 1e3, .min_open = true, .plausible_min = 0.05, .plausible_max = 1.5});
    v.field("brake_factor", brake_factor,
            {.doc = "kb: the brake torque applied is kb * brake_torque_Nm(t) (Gerbert & Olsson: Mb = kb Mbs)", .min = 0.0, .max = 1e3, .min_open = true, .plausible_min = 0.5, .plausible_max = 3.0});
    v.group("engine_torque_Nm", engine_torque_Nm, "engine torque Mm(t), N m, + driving forward");
    v.group("brake_torque_Nm", brake_torque_Nm, "steering-brake torque Mb(t) >= 0, N m (before brake_factor)");
    v.choice("brake_law", brake_law, {{"lock_event", BrakeLaw::LockEvent}, {"regularised", BrakeLaw::Regularised}},
             {.doc = "lock_event: Coulomb brake that locks the drum at zero speed (events); regularised: smooth, no "
                     "events"});
    v.field("brake_regularisation_radps", brake_regularisation_radps,
            {.unit = "rad/s", .doc = "w_reg of the regularised brake law", .min = 0.0, .max = 1e3, .min_open = true, .plausible_min = 0.001, .plausible_max = 10.0});
  }
  void check(const schema::Context& ctx) const;
};

// Discrete modes of CletracDrive (DriveState::mode).
enum class CletracMode : int {
  SlipForward = 0,   // drum turning (or about to turn) with wb > 0: Mb = +kb Mb(t)
  SlipBackward = 1,  // wb < 0: Mb = -kb Mb(t)
  Locked = 2,        // wb = 0 held by the brake ("full braking")
  Regularised = 3,   // BrakeLaw::Regularised (the only mode)
};

struct CletracKinematics {
  double carrier_radps = 0.0;      // wc
  double drum_radps = 0.0;         // wb
  double engine_radps = 0.0;       // Um wc
  double inner_shaft_radps = 0.0;  // w2 = wc - Up (wc - wb)
  double outer_shaft_radps = 0.0;  // w4 = wc + Up (wc - wb)
  double inner_wheel_radps = 0.0;  // wi = w2 / Ut
  double outer_wheel_radps = 0.0;  // wu = w4 / Ut
  double speed_ratio = 0.0;        // U = wu / wi (A.20); +-inf when wi = 0
};

// Stationary circular motion (all rates zero, brake locked), eqs. A.22-A.24 with A.27.
struct CletracStationary {
  double inner_wheel_torque_Nm = 0.0;  // Mi = F_Li r
  double outer_wheel_torque_Nm = 0.0;  // Mu = F_Lu r
  double brake_torque_Nm = 0.0;        // Mbs = (Up/Ut)(Mu - Mi)
  double carrier_torque_Nm = 0.0;      // Um Mm = Mbs + (Mu + Mi)/Ut
  double engine_torque_Nm = 0.0;       // Mm
};

// States x = [wc, wb] (rad/s). Events (BrakeLaw::LockEvent): one, g0 = wb (SlipForward), -wb
// (SlipBackward), kb Mb(t) - |lock torque| (Locked). Inputs (set from outside, they replace the
// schedules while set): engine_torque_Nm (Mm) and brake_torque_Nm (Mb >= 0, before brake_factor).
// Every function taking `inputs` reads them as StateRef does (empty or NaN: the schedule).
class CletracDrive final : public DriveModel {
 public:
  static constexpr std::size_t kCarrier = 0, kDrum = 1;
  static constexpr std::size_t kEngineTorqueInput = 0, kBrakeTorqueInput = 1;
  // Validates `p` (ConfigError); throws when neither p nor `vehicle_radius_m` give a radius.
  explicit CletracDrive(CletracParams p, std::optional<double> vehicle_radius_m = {});

  const CletracParams& params() const { return p_; }
  double radius_m() const { return r_; }
  // U = (1 + Up)/(1 - Up) with the drum locked (A.21).
  double locked_speed_ratio() const;
  CletracKinematics kinematics(std::span<const double> x) const;
  // Engine torque Mm(t) (the input when set).
  double engine_torque_Nm(double t, std::span<const double> inputs = {}) const;
  // The brake's torque capacity kb Mb(t) >= 0 (Mb the input when set).
  double brake_capacity_Nm(double t, std::span<const double> inputs = {}) const;
  // Torque the brake must carry to hold the drum at rest (from the locked equations):
  // Mb,lock = (Up/Ut)(Mu - Mi) + Jb dwc/dt|locked. Independent of the speeds.
  double lock_torque_Nm(double t, SidePair track_force_N, std::span<const double> inputs = {}) const;
  CletracStationary stationary_torques(double inner_force_N, double outer_force_N) const;
  // Inner/outer values to left/right and back, by `turn`.
  SidePair to_sides(double inner, double outer) const;
  double inner_of(SidePair s) const;
  double outer_of(SidePair s) const;

 private:
  std::string_view do_name() const override { return "cletrac"; }
  std::size_t do_state_size() const override { return 2; }
  VariableList do_state_variables() const override {
    return {{"carrier_speed_radps", "rad/s", "planetary carrier angular speed"},
            {"drum_speed_radps", "rad/s", "steering-brake drum angular speed"}};
  }
  std::size_t do_event_count() const override;
  VariableList do_input_variables() const override;
  std::vector<double> do_scheduled_inputs(double t) const override {
    return {p_.engine_torque_Nm.value(t), p_.brake_torque_Nm.value(t)};
  }
  std::optional<double> do_drive_wheel_radius() const override { return r_; }
  DriveState do_initial_state(double v0_mps) const override;
  SidePair do_belt_speeds(double t, StateRef s) const override;
  void do_derivatives(double t, StateRef s, SidePair track_force_N, std::span<double> dxdt) const override;
  void do_event_functions(double t, StateRef s, SidePair track_force_N, std::span<double> g) const override;
  ModeChange do_handle_event(std::size_t k, double t, std::span<double> x, int& mode, SidePair track_force_N,
                             std::span<const double> inputs) const override;
  ModeChange do_resolve_mode(double t, std::span<double> x, int& mode, SidePair track_force_N,
                             std::span<const double> inputs) const override;
  DriveOutputs do_outputs(double t, StateRef s, SidePair track_force_N) const override;
  std::vector<double> do_breakpoints() const override;
  std::string_view do_mode_name(int mode) const override;
  std::vector<BeltInertia> do_belt_inertias() const override;
  std::vector<sim::TimeScale> do_time_scales() const override;

  // Brake torque on the drum in a slipping / regularised mode.
  double applied_brake_torque(double t, double drum_radps, int mode, std::span<const double> inputs) const;
  ModeChange drum_at_rest(double t, std::span<double> x, int& mode, SidePair track_force_N,
                          std::span<const double> inputs) const;
  ModeChange release_if_overloaded(double t, int& mode, SidePair track_force_N, std::span<const double> inputs) const;

  CletracParams p_;
  double r_ = 0.0;
};

}  // namespace trackdyn::driveline
