#pragma once
// Bristle (LuGre-type elasto-plastic) friction variant of the track module of Thuvesen (1997): the same road
// wheels, load distribution and anisotropic Coulomb limit, but each road wheel's contact carries a
// bristle deflection z = (z_x, z_y) (m) as a state, so that a track at rest holds a tangential load
// like a stiff spring instead of creeping at the regularisation speed. Equations: docs/track_module.md
// ("Bristle friction"). Source: C. Canudas de Wit, H. Olsson, K. J. Astrom, P. Lischinsky, "A new model
// for control of systems with friction", IEEE Trans. Automatic Control 40(3), 1995 (the LuGre model).
//
// Per road wheel i with normal load N_i and pad sliding velocity s_i = (s_x, s_y):
//   dz/dt = s - sigma0 |s| M^-1 z,       M = diag(mu_L, mu_T)
//   F_i   = -N_i (sigma0 z + sigma1(|s|) dz/dt),   sigma1(|s|) = sigma1 exp(-(|s| / v_d)^2)
// In steady sliding z = M s/(sigma0 |s|) and F_i = -N_i M s/|s|: exactly the Coulomb law of the track
// module (no regularisation speed). sigma0 and sigma1 are per unit normal load (1/m, s/m).
#include <span>
#include <string_view>

#include "trackdyn/contact/contact_model.hpp"
#include "trackdyn/core/schema.hpp"

namespace trackdyn::contact {

struct BristleParams {
  double stiffness_per_m = 1000.0;     // sigma0: tangential stiffness per unit normal load
  double damping_s_per_m = 20.0;       // sigma1: micro-damping per unit normal load (near stick)
  double damping_speed_mps = 0.1;      // v_d: sliding speed above which the micro-damping fades

  template <class V>
  void visit(V& v) {
    v.field("stiffness_per_m", stiffness_per_m,
            {.unit = "1/m", .doc = "bristle stiffness per unit normal load sigma0 (the pad slides 1/sigma0 m per unit of "
                                  "utilised friction before it breaks away)",
             .min = 1.0, .max = 1e7});
    v.field("damping_s_per_m", damping_s_per_m,
            {.unit = "s/m", .doc = "bristle micro-damping per unit normal load sigma1 (about 2 sqrt(sigma0/g) for critical "
                                  "damping of a stuck vehicle)",
             .min = 0.0, .max = 1e5});
    v.field("damping_speed_mps", damping_speed_mps,
            {.unit = "m/s", .doc = "sliding speed v_d above which the micro-damping fades (Gaussian)", .min = 1e-6,
             .max = 10.0});
  }
};

class BristleContact final : public ContactModel {
 public:
  BristleContact(TrackModuleParams geometry, BristleParams params);
  std::string_view name() const override { return "bristle"; }
  const TrackModuleParams& geometry() const override { return p_; }
  const VariableList& state_variables() const override { return states_; }
  TrackForces evaluate(const TrackKinematics& k, const TrackLoad& load, std::span<const double> x,
                       std::span<double> dxdt, WheelForce* wheels = nullptr) const override;
  double stored_energy_J(std::span<const double> x, const TrackLoad& load) const override;
  // Time scales: the bristles' stiffness sigma0 G and damping sigma1 G, their relaxation mu / (sigma0 V).
  SlipCoupling slip_coupling(double load_N) const override;
  std::vector<sim::TimeScale> time_scales(double load_N, double speed_mps) const override;
  const BristleParams& params() const { return b_; }

 private:
  TrackModuleParams p_;
  BristleParams b_;
  VariableList states_;
};

}  // namespace trackdyn::contact
