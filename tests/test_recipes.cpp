// The three recipes of docs/architecture.md, each a complete small example: a new transient model, a
// new contact model and a new drive, run on the same integrator layer as the bundled ones.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "trackdyn/contact/contact_model.hpp"
#include "trackdyn/driveline/drive_model.hpp"
#include "trackdyn/driveline/prescribed.hpp"
#include "trackdyn/models/planar/planar_model.hpp"
#include "trackdyn/io/files.hpp"
#include "trackdyn/solver/simulator.hpp"

using namespace trackdyn;

namespace {
// ---- Recipe 1: a transient model. A mass on a spring-damper (heave of a hull on its suspension).
class HeaveModel final : public sim::Model {
 public:
  HeaveModel(double m, double k, double c) : m_(m), k_(k), c_(c) {}
  std::string_view name() const override { return "heave"; }
  const VariableList& state_variables() const override { return states_; }
  const VariableList& output_variables() const override { return outputs_; }
  void initial_state(sim::ModelData&, std::span<double> x, int& mode) const override {
    x[0] = 0.1;  // released 0.1 m above equilibrium
    x[1] = 0.0;
    mode = 0;
  }
  void derivatives(double, std::span<const double> x, int, sim::ModelData&, std::span<double> dx) const override {
    dx[0] = x[1];
    dx[1] = -(k_ * x[0] + c_ * x[1]) / m_;
  }
  void outputs(double, std::span<const double> x, int, sim::ModelData&, std::span<double> y) const override {
    y[0] = x[0];
    y[1] = 0.5 * m_ * x[1] * x[1] + 0.5 * k_ * x[0] * x[0];
  }

 private:
  double m_, k_, c_;
  VariableList states_{{"z_m", "m", "heave, + up"}, {"w_mps", "m/s", "heave rate"}};
  VariableList outputs_{{"z_m", "m", "heave, + up"}, {"energy_J", "J", "kinetic + spring energy"}};
};

// ---- Recipe 2: a contact model. Viscous (linear) friction on every road wheel: F = -c N v_slide.
class ViscousContact final : public contact::ContactModel {
 public:
  ViscousContact(contact::TrackModuleParams g, double c_s_per_m) : g_(std::move(g)), c_(c_s_per_m) {}
  std::string_view name() const override { return "viscous"; }
  const contact::TrackModuleParams& geometry() const override { return g_; }
  contact::TrackForces evaluate(const contact::TrackKinematics& k, const contact::TrackLoad& load,
                                std::span<const double>, std::span<double>, contact::WheelForce* wheels) const override {
    std::vector<double> n(g_.wheel_x_m.size());
    contact::distribute_normal_load(g_, load, n.data());
    contact::TrackForces f;
    const double sx = k.vx_mps - k.belt_speed_mps;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const double sy = k.vy_mps + k.yaw_rate_radps * g_.wheel_x_m[i];
      const double fx = -c_ * n[i] * sx, fy = -c_ * n[i] * sy;
      f.longitudinal_N += fx;
      f.lateral_N += fy;
      f.moment_Nm += g_.wheel_x_m[i] * fy;
      if (wheels) wheels[i] = {g_.wheel_x_m[i], n[i], fx, fy, sx, sy};
    }
    f.drive_torque_Nm = f.longitudinal_N * g_.drive_wheel_radius_m;
    return f;
  }

 private:
  contact::TrackModuleParams g_;
  double c_;
};

// ---- Recipe 3: a drive. Both belts follow a first-order lag towards a set speed (one state).
class LagDrive final : public driveline::DriveModel {
 public:
  LagDrive(double v_set, double tau) : v_(v_set), tau_(tau) {}

 private:
  std::string_view do_name() const override { return "lag"; }
  std::size_t do_state_size() const override { return 1; }
  VariableList do_state_variables() const override { return {{"belt_speed_mps", "m/s", "both belts"}}; }
  std::optional<double> do_drive_wheel_radius() const override { return std::nullopt; }
  driveline::DriveState do_initial_state(double v0) const override { return {{v0}, 0}; }
  driveline::SidePair do_belt_speeds(double, driveline::StateRef s) const override { return {s.x[0], s.x[0]}; }
  void do_derivatives(double, driveline::StateRef s, driveline::SidePair, std::span<double> dx) const override {
    dx[0] = (v_ - s.x[0]) / tau_;
  }
  driveline::DriveOutputs do_outputs(double t, driveline::StateRef s, driveline::SidePair f) const override {
    driveline::DriveOutputs o;
    o.belt_speed_mps = do_belt_speeds(t, s);
    o.track_power_W = f.left * s.x[0] + f.right * s.x[0];
    o.source_power_W = o.track_power_W;
    return o;
  }
  std::vector<double> do_breakpoints() const override { return {}; }
  double v_, tau_;
};

dynamics::PlanarVehicle go_vehicle(const dynamics::ContactFactory& contact = {}) {
  return dynamics::make_planar_vehicle(load_vehicle(TRACKDYN_EXAMPLES_DIR "/vehicles/gerbert_olsson_1982.yaml"),
                                       load_terrain(TRACKDYN_EXAMPLES_DIR "/terrain/gerbert_olsson_1982.yaml"), {},
                                       dynamics::LoadTransfer::None, contact::FrictionLaw::LinearSaturated, 0.01, {},
                                       contact);
}
}  // namespace

TEST(Recipes, NewModelRunsOnTheIntegratorLayer) {
  const double m = 100, k = 4000, c = 0.0;  // undamped: energy is conserved, period 2 pi sqrt(m/k)
  const HeaveModel model(m, k, c);
  double e0 = -1, worst = 0;
  const auto r = sim::simulate(model, {3.0, 0.01, {.relative_tolerance = 1e-9, .absolute_tolerance = 1e-12}},
                               [&](const sim::Sample& s) {
                                 if (e0 < 0) e0 = s.y[1];
                                 worst = std::max(worst, std::abs(s.y[1] - e0) / e0);
                               });
  EXPECT_EQ(r.status, sim::Status::Completed);
  EXPECT_LT(worst, 1e-7);
  EXPECT_NEAR(r.final_state[0], 0.1 * std::cos(std::sqrt(k / m) * 3.0), 1e-7);
}

TEST(Recipes, NewContactModelPlugsIntoThePlanarVehicle) {
  // Viscous friction and belts at 2 m/s: straight running settles at the belt speed, exponentially
  // with the time constant 1 / (c g).
  const double cv = 2.0;
  const auto v = go_vehicle([cv](const contact::TrackModuleParams& g) { return std::make_shared<ViscousContact>(g, cv); });
  driveline::PrescribedSpeedsParams p;
  p.left_belt_speed_mps = p.right_belt_speed_mps = driveline::Schedule::constant(2.0);
  const dynamics::PlanarModel model(v, std::make_shared<driveline::PrescribedSpeedsDrive>(p, 0.275), {});
  const double tau = 1.0 / (cv * 9.81);
  const auto r = sim::simulate(model, {tau, 0.0, {}});
  EXPECT_NEAR(r.final_state[3], 2.0 * (1.0 - std::exp(-1.0)), 1e-4);
}

TEST(Recipes, NewDriveDrivesThePlanarVehicle) {
  const dynamics::PlanarModel model(go_vehicle(), std::make_shared<LagDrive>(3.0, 0.5), {});
  const auto r = sim::simulate(model, {5.0, 0.0, {}});
  ASSERT_EQ(r.status, sim::Status::Completed);
  EXPECT_NEAR(r.final_state[3], 3.0, 1e-2);  // the hull follows the belts (small regularised slip)
  EXPECT_EQ(model.state_variables().back().name, "belt_speed_mps");
}
