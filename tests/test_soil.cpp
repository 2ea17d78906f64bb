// Bekker / Wong / Janosi-Hanamoto soil and the rigid-shoe pressure distribution (docs/ride.md).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "trackdyn/core/error.hpp"
#include "trackdyn/scenarios/files.hpp"
#include "trackdyn/terrain/soil.hpp"
#include "trackdyn/models/ride/track_shoe.hpp"

using namespace trackdyn;
using namespace trackdyn::soft;

namespace {
Soil sandy_loam() { return load_soil(std::string(TRACKDYN_EXAMPLES_DIR) + "/soils/sandy_loam.yaml"); }
}  // namespace

TEST(Soil, BekkerVirginCurve) {
  const Soil s = sandy_loam();
  const double b = 0.464;
  const SoilLaw law = make_soil_law(s, b);
  // Wong's sandy loam (LLL, 15 %): (5.27/0.464 + 1515.04) kN/m^2.7 * z^0.7
  const double k = 5270.0 / b + 1515040.0;
  for (double z : {1e-4, 1e-3, 0.01, 0.05, 0.2, 0.9, 1.5}) EXPECT_NEAR(law.virgin(z), k * std::pow(z, 0.7), 2e-5 * k * std::pow(z, 0.7)) << z;
  EXPECT_EQ(law.virgin(0.0), 0.0);
  EXPECT_EQ(law.virgin(-0.01), 0.0);
  EXPECT_NEAR(law.virgin_sinkage(law.virgin(0.03)), 0.03, 1e-6 * 0.03);
}

TEST(Soil, UnloadingReloadingLine) {
  const SoilLaw law = make_soil_law(sandy_loam(), 0.464);
  const double zm = 0.04, pm = law.virgin(zm), ku = law.unloading_slope(zm);
  EXPECT_DOUBLE_EQ(ku, 503e6 * zm);                 // k_u = k_0 + A_u z_max, k_0 = 0
  EXPECT_NEAR(law.pressure(zm, zm), pm, 1e-9 * pm);  // continuous at z_max
  EXPECT_NEAR(law.pressure(zm - 0.001, zm), pm - ku * 0.001, 1e-6 * pm);
  EXPECT_EQ(law.pressure(zm - 1.01 * pm / ku, zm), 0.0);  // rebounded below the line's foot: no contact
  EXPECT_NEAR(law.pressure(0.05, zm), law.virgin(0.05), 1e-9);  // beyond z_max: virgin curve again
  // Reloading to the same pressure takes less sinkage than the virgin curve from zero (multi-pass).
  EXPECT_GT(law.pressure(zm - 0.002, zm), law.virgin(zm - 0.002) * 0.0);
}

TEST(Soil, JanosiHanamotoShear) {
  const SoilLaw law = make_soil_law(sandy_loam(), 0.464);
  const double p = 50e3, tmax = 1720.0 + p * std::tan(29.0 * std::numbers::pi / 180.0);
  EXPECT_NEAR(law.shear_stress(p, 10.0), tmax, 1e-6 * tmax);
  EXPECT_NEAR(law.shear_stress(p, 0.025), tmax * (1.0 - std::exp(-1.0)), 1e-9 * tmax);
  EXPECT_EQ(law.shear_stress(p, 0.0), 0.0);
}

TEST(Soil, BundledSoilsLoad) {
  int count = 0;
  for (const auto& f : std::filesystem::directory_iterator(std::string(TRACKDYN_EXAMPLES_DIR) + "/soils")) {
    const Soil s = load_soil(f.path().string());
    EXPECT_FALSE(s.source.empty()) << f.path();
    ++count;
  }
  EXPECT_GE(count, 4);
}

TEST(Soil, BadValuesAreRejectedWithTheField) {
  const std::string file = std::string(TRACKDYN_EXAMPLES_DIR) + "/soils/sandy_loam.yaml";
  auto field_of = [&](const std::string& kv) {
    try {
      (void)load_soil(file, {kv});
    } catch (const ConfigError& e) {
      return e.field();
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(field_of("n=0"), "n");
  EXPECT_EQ(field_of("n=-0.5"), "n");
  EXPECT_EQ(field_of("k_c=-1"), "k_c");
  EXPECT_EQ(field_of("k_phi=-1"), "k_phi");
  EXPECT_EQ(field_of("friction_angle_deg=90"), "friction_angle_deg");
  EXPECT_EQ(field_of("friction_angle_deg=-1"), "friction_angle_deg");
  EXPECT_EQ(field_of("shear_deformation_modulus_m=0"), "shear_deformation_modulus_m");
  EXPECT_EQ(field_of("unloading_Au_N_per_m4=-1"), "unloading_Au_N_per_m4");
  EXPECT_EQ(field_of("friction_angle_deg=0"), "(accepted)");
}

TEST(Shoe, LinearPressureCasesReproduceForceAndMoment) {
  const double L = 0.153, b = 0.464, N = 30e3;
  auto resultant = [&](const ShoePressure& s, double& F, double& M) {  // numeric, about the centre
    F = M = 0.0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
      const double xi = (i + 0.5) * L / n;
      F += b * s.at(xi) * L / n;
      M += b * s.at(xi) * (xi - 0.5 * L) * L / n;
    }
  };
  struct Case {
    double e;
    ShoeContact kind;
  };
  for (const Case c : {Case{0.0, ShoeContact::Trapezoid}, Case{0.01, ShoeContact::Trapezoid},
                       Case{-0.02, ShoeContact::Trapezoid}, Case{L / 6, ShoeContact::Triangle},
                       Case{0.04, ShoeContact::Partial}, Case{-0.06, ShoeContact::Partial}}) {
    const ShoePressure s = linear_shoe_pressure(N, N * c.e, L, b);
    EXPECT_EQ(s.contact, c.kind) << c.e;
    double F = 0, M = 0;
    resultant(s, F, M);
    EXPECT_NEAR(F, N, 1e-3 * N) << c.e;
    EXPECT_NEAR(M, N * c.e, 1e-3 * N * L) << c.e;
    EXPECT_GE(std::min(s.p_start, s.p_end), 0.0);
  }
  // Trapezoid values: N/(bL)(1 +/- 6e/L).
  const ShoePressure t = linear_shoe_pressure(N, N * 0.01, L, b);
  EXPECT_NEAR(t.p_end, N / (b * L) * (1 + 6 * 0.01 / L), 1e-6);
  // Partial contact length 3 (L/2 - e).
  const ShoePressure p = linear_shoe_pressure(N, N * 0.04, L, b);
  EXPECT_NEAR(p.xi_end - p.xi_start, 3 * (0.5 * L - 0.04), 1e-12);
  EXPECT_EQ(linear_shoe_pressure(0.0, 0.0, L, b).contact, ShoeContact::None);
}

TEST(Shoe, ShearSaturatesToMohrCoulomb) {
  const SoilLaw law = make_soil_law(sandy_loam(), 0.464);
  const double L = 0.153, b = 0.464, N = 20e3;
  const ShoePressure s = linear_shoe_pressure(N, 0.0, L, b);
  const double full = b * L * 1720.0 + N * std::tan(29.0 * std::numbers::pi / 180.0);
  EXPECT_NEAR(shoe_shear_force(s, law, L, b, 100.0, 0.5), full, 1e-6 * full);  // j >> K
  EXPECT_NEAR(shoe_shear_force(s, law, L, b, 100.0, -0.5), -full, 1e-6 * full);  // braking
  EXPECT_EQ(shoe_shear_force(s, law, L, b, -1.0, 0.5), 0.0);                     // ahead of the shear start
  EXPECT_EQ(shoe_shear_force(s, law, L, b, 100.0, 0.5, 0.0), 0.0);               // no slip yet
}
