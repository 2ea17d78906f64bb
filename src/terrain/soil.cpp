#include "trackdyn/terrain/soil.hpp"

#include <numbers>

namespace trackdyn::soft {

void Soil::check(const schema::Context& ctx) const {
  if (!(k_c > 0.0 || k_phi > 0.0)) ctx.fail("k_phi", "expected k_c or k_phi > 0 (the soil must carry load)");
  if (!(unloading_k0_N_per_m3 > 0.0 || unloading_Au_N_per_m4 > 0.0))
    ctx.fail("unloading_Au_N_per_m4", "expected k_0 or A_u > 0 (an unloading line of positive slope)");
}

Soil elastic_ground(double k, double mu) {
  Soil s;
  s.name = "elastic ground";
  s.source = "linear foundation p = k z, loading = unloading";
  s.n = 1.0;
  s.k_c = 0.0;
  s.k_phi = k;
  s.cohesion_Pa = 0.0;
  s.friction_angle_deg = std::atan(mu) * 180.0 / std::numbers::pi;
  s.shear_deformation_modulus_m = 0.01;
  s.unloading_k0_N_per_m3 = k;
  s.unloading_Au_N_per_m4 = 0.0;
  schema::validate(s);
  return s;
}

SoilLaw make_soil_law(const Soil& s, double b, double g) {
  SoilLaw law;
  law.unit_weight = s.bulk_density_kg_per_m3 * g;
  law.k_eq = s.k_c / b + s.k_phi;
  law.n = s.n;
  law.k0 = s.unloading_k0_N_per_m3;
  law.Au = s.unloading_Au_N_per_m4;
  law.c = s.cohesion_Pa;
  law.tan_phi = std::tan(s.friction_angle_deg * std::numbers::pi / 180.0);
  law.K = s.shear_deformation_modulus_m;
  if (law.n >= 0.5) {
    auto t = std::make_shared<std::vector<double>>(SoilLaw::kTableSize + 2);
    for (std::size_t i = 0; i < t->size(); ++i) {
      const double u = static_cast<double>(i) / SoilLaw::kTableSize;
      (*t)[i] = law.virgin_exact(SoilLaw::kTableDepth * u * u);
    }
    law.table = std::move(t);
  }
  return law;
}

}  // namespace trackdyn::soft
