// The planar model's declared time scales against the eigenvalues of its own equations: at straight
// running every road wheel slides slower than the regularisation speed, so the track module's force is
// linear in the belt's sliding speed (slope mu G / v_reg per track) and the drive block of the Jacobian
// (hull held) has exactly the eigenvalues -1/tau of the drive's inertias on the belts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "trackdyn/core/variables.hpp"
#include "trackdyn/io/document.hpp"
#include "trackdyn/scenarios/registry.hpp"
#include "trackdyn/solver/simulator.hpp"

namespace {
using namespace trackdyn;

const std::string kScenarios = TRACKDYN_EXAMPLES_DIR "/scenarios/";

// The block d(dx_i/dt)/dx_j over the named states at the model's initial state, by central differences.
using Matrix = std::vector<std::vector<double>>;
Matrix jacobian_block(const sim::Model& m, const std::vector<std::string>& names) {
  auto data = m.make_data();
  std::vector<double> x(m.state_variables().size()), f1(x.size()), f2(x.size());
  int mode = 0;
  m.initial_state(*data, x, mode);
  m.resolve_mode(0.0, x, mode, *data);
  std::vector<std::size_t> idx;
  for (const auto& n : names) idx.push_back(*find_variable(m.state_variables(), n));
  Matrix J(idx.size(), std::vector<double>(idx.size()));
  for (std::size_t j = 0; j < idx.size(); ++j) {
    const double h = 1e-7 * std::max(1.0, std::abs(x[idx[j]]));
    auto xp = x, xm = x;
    xp[idx[j]] += h;
    xm[idx[j]] -= h;
    m.derivatives(0.0, xp, mode, *data, f1);
    m.derivatives(0.0, xm, mode, *data, f2);
    for (std::size_t i = 0; i < idx.size(); ++i) J[i][j] = (f1[idx[i]] - f2[idx[i]]) / (2 * h);
  }
  return J;
}

double declared(const sim::Model& m, const std::string& origin_start) {
  for (const auto& t : m.time_scales())
    if (t.origin.rfind(origin_start, 0) == 0) return t.seconds;
  ADD_FAILURE() << "no time scale from " << origin_start;
  return 0.0;
}

TEST(TimeScales, PrescribedTorqueWheelInertiaMatchesTheJacobian) {
  const std::string text = "vehicle: ../vehicles/gerbert_olsson_1982.yaml\nterrain: ../terrain/gerbert_olsson_1982.yaml\n"
                           "duration_s: 1\ninitial: {speed_mps: 4}\nload_transfer: none\n"
                           "drive:\n  type: prescribed_torques\n  prescribed_torques:\n    wheel_inertia_kgm2: 12\n"
                           "    drive_wheel_radius_m: 0.275\n    left_torque_Nm: {type: constant, value: 0}\n"
                           "    right_torque_Nm: {type: constant, value: 0}\n";
  const auto prep = analysis::prepare_scenario(io::Document::in_memory(text, "torques.yaml", kScenarios));
  const auto J = jacobian_block(*prep.model, {"left_wheel_speed_radps", "right_wheel_speed_radps"});
  const double tau = declared(*prep.model, "drive.prescribed_torques.wheel_inertia_kgm2 = 12 kg m^2");
  EXPECT_NEAR(-1.0 / J[0][0], tau, 1e-5 * tau);
  EXPECT_NEAR(-1.0 / J[1][1], tau, 1e-5 * tau);
  EXPECT_NEAR(J[0][1], 0.0, 1e-9 * std::abs(J[0][0]));
}

TEST(TimeScales, CletracCarrierAndDrumModesMatchTheJacobian) {
  const auto prep = analysis::prepare_scenario(kScenarios + "brake_turn_kb1.3.yaml", {"load_transfer=none"});
  const auto J = jacobian_block(*prep.model, {"carrier_speed_radps", "drum_speed_radps"});
  // Eigenvalues of the 2 x 2 block: tr/2 -+ sqrt(tr^2/4 - det), real (the modes are damped, not oscillating).
  const double tr = J[0][0] + J[1][1], det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
  const double disc = 0.25 * tr * tr - det;
  ASSERT_GT(disc, 0.0);
  std::vector<double> taus{-1.0 / (0.5 * tr - std::sqrt(disc)), -1.0 / (0.5 * tr + std::sqrt(disc))};
  std::sort(taus.begin(), taus.end());
  const double drum = declared(*prep.model, "drive.cletrac.brake_inertia_kgm2 = 0.7 kg m^2");
  const double carrier = declared(*prep.model, "drive.cletrac.carrier_inertia_kgm2 = 70 kg m^2");
  EXPECT_NEAR(taus[0], drum, 1e-5 * drum);
  EXPECT_NEAR(taus[1], carrier, 1e-5 * carrier);
  // The drum against the regularised tracks is the fastest the model knows: a failure names it.
  EXPECT_EQ(sim::fastest_time_scale(*prep.model).seconds, drum);
}

TEST(TimeScales, EveryContactModelNamesItsParameters) {
  const auto base = kScenarios + "shear_cells_step_steer_10mps.yaml";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"track_module", "contact regularisation_speed_mps = 0.01 m/s"},
      {"bristle", "bristle stiffness_per_m = 1000 1/m"},
      {"shear_cells", "contact shear_modulus_m = 0.02 m against a belt speed of 10.3239 m/s"},
      {"soft_soil", "soil shear_deformation_modulus_m"}};
  for (const auto& [model, words] : cases) {
    std::vector<std::string> sets{"contact.model=" + model};
    if (model == "soft_soil") sets.push_back("soil=../soils/lete_sand.yaml");
    const auto prep = analysis::prepare_scenario(base, sets);
    bool found = false;
    for (const auto& t : prep.model->time_scales()) {
      EXPECT_GT(t.seconds, 0.0) << t.origin;
      EXPECT_TRUE(std::isfinite(t.seconds)) << t.origin;
      found = found || t.origin.find(words) != std::string::npos;
    }
    EXPECT_TRUE(found) << model << ": no time scale naming '" << words << "'";
  }
  // The relaxation of the shear states is K / V at the largest scheduled belt speed.
  const auto prep = analysis::prepare_scenario(base, {});
  EXPECT_NEAR(declared(*prep.model, "contact shear_modulus_m = 0.02 m against"), 0.02 / 10.32385, 1e-12);
}

}  // namespace
