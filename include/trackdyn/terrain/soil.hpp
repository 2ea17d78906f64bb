#pragma once
// Soft soil (docs/ride.md, sec. "Soil"):
//  * Bekker pressure-sinkage on virgin soil   p = (k_c / b + k_phi) z^n              (Bekker 1956/1969)
//  * unloading / reloading along a straight line of slope k_u = k_0 + A_u z_max down from the largest
//    sinkage z_max reached so far                p = p_max - k_u (z_max - z) >= 0      (Wong, Theory of
//    Ground Vehicles, ch. 2 "repetitive loading")
//  * Janosi-Hanamoto shear                       tau = (c + p tan phi)(1 - exp(-j / K))
// Pressures in Pa, sinkage z in m (down positive), shear displacement j in m.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "trackdyn/core/schema.hpp"

namespace trackdyn::soft {

struct Soil {
  std::string name, source;
  double n = std::nan("");
  double k_c = std::nan("");
  double k_phi = std::nan("");
  double cohesion_Pa = 0.0;
  double friction_angle_deg = std::nan("");
  double shear_deformation_modulus_m = std::nan("");
  double unloading_k0_N_per_m3 = 0.0;
  double unloading_Au_N_per_m4 = std::nan("");
  double bulk_density_kg_per_m3 = 1600.0;

  template <class V>
  void visit(V& v) {
    v.field("name", name, {.doc = "display name"});
    v.field("source", source, {.doc = "provenance of the values (cite; mark assumed values)"});
    v.field("n", n, {.doc = "Bekker pressure-sinkage exponent", .min = 0.0, .max = 5.0, .min_open = true, .required = true});
    v.field("k_c", k_c, {.unit = "N/m^(n+1)", .doc = "Bekker cohesive modulus", .min = 0.0, .required = true});
    v.field("k_phi", k_phi, {.unit = "N/m^(n+2)", .doc = "Bekker frictional modulus", .min = 0.0, .required = true});
    v.field("cohesion_Pa", cohesion_Pa, {.unit = "Pa", .doc = "Mohr-Coulomb cohesion c", .min = 0.0});
    v.field("friction_angle_deg", friction_angle_deg,
            {.unit = "deg", .doc = "internal friction angle phi", .min = 0.0, .max = 90.0, .max_open = true, .required = true});
    v.field("shear_deformation_modulus_m", shear_deformation_modulus_m,
            {.unit = "m", .doc = "Janosi-Hanamoto shear deformation modulus K", .min = 0.0, .min_open = true,
             .required = true});
    v.field("unloading_k0_N_per_m3", unloading_k0_N_per_m3,
            {.unit = "N/m^3", .doc = "unloading/reloading slope k_u = k_0 + A_u z_max: k_0", .min = 0.0});
    v.field("unloading_Au_N_per_m4", unloading_Au_N_per_m4,
            {.unit = "N/m^4", .doc = "unloading/reloading slope k_u = k_0 + A_u z_max: A_u", .min = 0.0, .required = true});
    v.field("bulk_density_kg_per_m3", bulk_density_kg_per_m3,
            {.unit = "kg/m^3", .doc = "bulk density of the soil (its weight enters the bulldozing resistance of the soft_soil "
                                      "contact); ASSUMED default 1600 kg/m^3",
             .min = 0.0, .max = 2e4, .plausible_min = 50.0, .plausible_max = 2600.0});
  }
  void check(const schema::Context& ctx) const;
};


// A linear elastic foundation p = k z (loading = unloading; no memory effect) with friction mu:
// the "rigid road" limit of the ride model when k is large.
Soil elastic_ground(double stiffness_N_per_m3, double friction_coefficient);

// The soil evaluated for one plate width b (all inline: called per quadrature point).
// z^n is tabulated on [0, kTableDepth] against u = sqrt(z / kTableDepth) (smooth in u for n >= 0.5, so
// linear interpolation is accurate to ~1e-6 relative); beyond the table and for n < 0.5: std::pow.
struct SoilLaw {
  static constexpr double kTableDepth = 1.0;  // m
  static constexpr int kTableSize = 4096;
  double k_eq = 0;     // k_c / b + k_phi
  double n = 1;
  double k0 = 0, Au = 0;
  double c = 0, tan_phi = 0, K = 1;
  double unit_weight = 0;  // rho g (N/m^3)
  std::shared_ptr<const std::vector<double>> table;  // k_eq z^n at u_i = i / kTableSize (empty: pow)

  double virgin_exact(double z) const { return z > 0.0 ? k_eq * std::pow(z, n) : 0.0; }
  // Pressure on virgin soil at sinkage z (0 for z <= 0).
  double virgin(double z) const {
    if (!(z > 0.0)) return 0.0;
    if (table && z < kTableDepth) {
      const double u = std::sqrt(z * (1.0 / kTableDepth)) * kTableSize;
      const auto i = static_cast<std::size_t>(u);
      const double w = u - static_cast<double>(i);
      const double* t = table->data();
      return t[i] + w * (t[i + 1] - t[i]);
    }
    return k_eq * std::pow(z, n);
  }
  double unloading_slope(double z_max) const { return k0 + Au * z_max; }
  // Pressure at sinkage z where the largest sinkage so far is z_max (>= 0): the virgin curve beyond
  // z_max, the unloading/reloading line below it (never negative: the plate leaves the soil; never
  // above the original surface, z <= 0).
  double pressure(double z, double z_max) const {
    if (!(z > 0.0)) return 0.0;
    if (z >= z_max) return virgin(z);
    const double p = virgin(z_max) - unloading_slope(z_max) * (z_max - z);
    return p > 0.0 ? p : 0.0;
  }
  // Sinkage on virgin soil under pressure p (>= 0).
  double virgin_sinkage(double p) const { return p > 0.0 ? std::pow(p / k_eq, 1.0 / n) : 0.0; }
  // Sinkage under pressure p where the ground was pressed before to z_max (Wong's repetitive loading):
  // on the reloading line below p_max = virgin(z_max), on the virgin curve beyond it. The inverse of
  // pressure(z, z_max) for p > 0.
  double sinkage(double p, double z_max) const {
    if (!(p > 0.0)) return 0.0;
    if (!(z_max > 0.0)) return virgin_sinkage(p);
    const double p_max = virgin_exact(z_max);
    if (p >= p_max) return virgin_sinkage(p);
    return z_max - (p_max - p) / unloading_slope(z_max);
  }
  // Work per unit area of pressing virgin soil from the surface to sinkage z: int_0^z p dz (J/m^2).
  double compaction_energy(double z) const { return z > 0.0 ? k_eq * std::pow(z, n + 1.0) / (n + 1.0) : 0.0; }
  // Janosi-Hanamoto shear stress at normal pressure p and shear displacement j (>= 0).
  double shear_stress(double p, double j) const { return (c + p * tan_phi) * (1.0 - std::exp(-j / K)); }
};

SoilLaw make_soil_law(const Soil& soil, double plate_width_m, double gravity_mps2 = 9.81);

// Rankine's passive earth-pressure coefficient K_p = tan^2(45 deg + phi/2) (phi in rad).
inline double passive_earth_pressure_coefficient(double phi_rad) {
  const double t = std::tan(0.25 * 3.14159265358979323846 + 0.5 * phi_rad);
  return t * t;
}
// Passive resistance per unit length of a vertical wall pushed into the soil to depth z (N/m):
// 0.5 gamma z^2 K_p + 2 c z sqrt(K_p) (Rankine / Bekker's bulldozing resistance of a vertical blade).
inline double bulldozing_resistance_per_m(const SoilLaw& law, double K_p, double z) {
  return z > 0.0 ? 0.5 * law.unit_weight * z * z * K_p + 2.0 * law.c * z * std::sqrt(K_p) : 0.0;
}

}  // namespace trackdyn::soft
