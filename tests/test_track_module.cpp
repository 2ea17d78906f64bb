// Tests of the seed-000 track module (src/contact/track_module.cpp, docs/track_module.md).
// Expected values come from the seed's equations (3.1, 3.3, A.14, A.15), from the RMCS closed forms
// X'(beta), M'(beta) (steady/skid_steer.hpp) or from invariants (sums, centre, symmetry, sign of power),
// never from the module's own output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "trackdyn/contact/track_module.hpp"
#include "trackdyn/core/error.hpp"
#include "trackdyn/models/steady/skid_steer.hpp"
#include "trackdyn/io/files.hpp"

using namespace trackdyn;
using namespace trackdyn::contact;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// n wheels equally spaced from x_rear to x_front (the seed's layout, eq. 3.15, with both end wheels
// on the contact ends when the span is the contact length).
std::vector<double> equally_spaced(int n, double x_rear, double x_front) {
  std::vector<double> x(static_cast<std::size_t>(n));
  for (int q = 0; q < n; ++q) x[static_cast<std::size_t>(q)] = x_rear + (x_front - x_rear) * q / (n - 1);
  return x;
}

TrackModuleParams make_params(std::vector<double> x, double contact_length = 1.6) {
  TrackModuleParams p;
  p.contact_length_m = contact_length;
  p.wheel_x_m = std::move(x);
  p.mu_longitudinal = 0.8;
  p.mu_lateral = 0.8;
  p.regularisation_speed_mps = 1e-3;
  return p;
}

// Table 6.1 vehicle: contact length 1.6 m, 6 road wheels over it.
TrackModuleParams thesis_params() { return make_params(equally_spaced(6, -0.8, 0.8)); }

// Eq. 3.1 / A.14 exactly as printed: q = 1..n, C_G = 1 at the middle, k_q increasing with q for C_G > 1.
double eq31(int n, int q, double CG) { return (1.0 / n) * (1.0 - 3.0 * (CG - 1.0) * (n - 2 * q + 1) / (n + 1.0)); }

std::vector<double> loads_of(const TrackModuleParams& p, const TrackLoad& load, LoadStatus* status = nullptr) {
  std::vector<double> N(p.wheel_x_m.size(), std::numeric_limits<double>::quiet_NaN());
  const LoadStatus s = distribute_normal_load(p, load, N.data());
  if (status) *status = s;
  return N;
}

double sum(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s;
}
double moment(const std::vector<double>& x, const std::vector<double>& N) {
  double s = 0;
  for (std::size_t i = 0; i < x.size(); ++i) s += x[i] * N[i];
  return s;
}

// Sum G, centre x_c, nothing negative or NaN.
void expect_physical(const TrackModuleParams& p, const TrackLoad& load, const std::vector<double>& N) {
  for (double v : N) {
    ASSERT_TRUE(std::isfinite(v));
    ASSERT_GE(v, 0.0);
  }
  const double G = load.normal_load_N;
  EXPECT_NEAR(sum(N), G, 1e-12 * G);
  EXPECT_NEAR(moment(p.wheel_x_m, N), G * load.load_centre_x_m, 1e-11 * G * p.contact_length_m);
}

// Loads on wheels [lo, hi] lie on one straight line over x.
void expect_linear(const std::vector<double>& x, const std::vector<double>& N, std::size_t lo, std::size_t hi,
                   double scale) {
  if (hi < lo + 2) return;
  const double slope = (N[lo + 1] - N[lo]) / (x[lo + 1] - x[lo]);
  for (std::size_t i = lo + 1; i < hi; ++i)
    EXPECT_NEAR((N[i + 1] - N[i]) / (x[i + 1] - x[i]), slope, 1e-10 * scale) << "wheel " << i;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------
// (1) Cross-model check against the RMCS closed forms (uniform load, isotropic Coulomb friction).
// Pure spin with yaw rate w about a pole on the lateral line through C at y = -beta L (L = half
// contact length): the pads slide with (w beta L, w x), so with many point loads
//   F_L / (mu G) = sign(w) X'(beta),  M / (mu G L) = -sign(w) M'(beta),  F_T = 0.
// The wheels sit at the midpoints of n equal segments of [-L, L]; then the sums are the composite
// midpoint rule of the integrals of X' and M' and their error is bounded by h^2 max|f''| / 24 with
// h = 2/n in u = x/L: max|f''| = 1/beta^2 for X' (f = beta/sqrt(beta^2+u^2)) and 2/|beta| for M'
// (g = u^2/sqrt(beta^2+u^2)). These bounds are the test tolerances; they shrink as n^-2.
// All pads slide faster than v_reg, so the regularised law is exactly Coulomb here.
TEST(TrackModuleCrossModel, PureSpinMatchesRmcsClosedForms) {
  const double L = 0.8, G = 24525.0, mu = 0.8;
  for (int n : {50, 100, 200, 400}) {
    std::vector<double> x(static_cast<std::size_t>(n));
    for (int q = 0; q < n; ++q) x[static_cast<std::size_t>(q)] = L * (-1.0 + (2.0 * q + 1.0) / n);
    TrackModuleParams p = make_params(x, 2 * L);
    p.mu_longitudinal = p.mu_lateral = mu;
    p.regularisation_speed_mps = 1e-4;
    const double h = 2.0 / n;
    for (double w : {0.7, -0.7}) {
      for (double beta : {-3.0, -1.0, -0.3, -0.05, 0.05, 0.3, 1.0, 3.0}) {
        TrackKinematics k;
        k.vx_mps = 4.0;
        k.belt_speed_mps = k.vx_mps - w * (-beta * L);  // vx - belt = w * y_pole
        k.vy_mps = 0.0;                                 // x_pole = 0
        k.yaw_rate_radps = w;
        TrackLoad load;
        load.normal_load_N = G;
        std::vector<WheelForce> wheels(x.size());
        const TrackForces f = evaluate(p, k, load, wheels.data());
        for (const auto& wf : wheels) ASSERT_NEAR(wf.normal_N, G / n, 1e-12 * G);  // uniform load
        ASSERT_FALSE(f.spin_pole_at_infinity);
        EXPECT_NEAR(f.spin_pole_y_m, -beta * L, 1e-12);
        EXPECT_EQ(f.regularised_wheels, 0);
        const double sw = w > 0 ? 1.0 : -1.0;
        const double tol_x = h * h / (24.0 * beta * beta);
        const double tol_m = h * h / (12.0 * std::abs(beta));
        EXPECT_NEAR(f.longitudinal_N / (mu * G), sw * steady::track_force(beta), tol_x)
            << "n=" << n << " beta=" << beta << " w=" << w;
        EXPECT_NEAR(f.moment_Nm / (mu * G * L), -sw * steady::slew_moment(beta), tol_m)
            << "n=" << n << " beta=" << beta << " w=" << w;
        EXPECT_NEAR(f.lateral_N / (mu * G), 0.0, 1e-12);
      }
    }
  }
}

// The error itself falls as n grows (here by at least 3x per doubling: O(n^-2)).
TEST(TrackModuleCrossModel, DiscretisationErrorShrinksWithWheelCount) {
  const double L = 0.8, G = 1000.0, mu = 0.8, w = 1.0;
  for (double beta : {0.1, 0.5, 2.0}) {
    double prev_x = std::numeric_limits<double>::infinity(), prev_m = prev_x;
    for (int n : {25, 50, 100, 200, 400}) {
      std::vector<double> x(static_cast<std::size_t>(n));
      for (int q = 0; q < n; ++q) x[static_cast<std::size_t>(q)] = L * (-1.0 + (2.0 * q + 1.0) / n);
      TrackModuleParams p = make_params(x, 2 * L);
      TrackKinematics k;
      k.vx_mps = 0.0;
      k.belt_speed_mps = w * beta * L;
      k.yaw_rate_radps = w;
      TrackLoad load;
      load.normal_load_N = G;
      const TrackForces f = evaluate(p, k, load);
      const double ex = std::abs(f.longitudinal_N / (mu * G) - steady::track_force(beta));
      const double em = std::abs(f.moment_Nm / (mu * G * L) + steady::slew_moment(beta));
      EXPECT_LT(ex, prev_x / 3.0) << "beta=" << beta << " n=" << n;
      EXPECT_LT(em, prev_m / 3.0) << "beta=" << beta << " n=" << n;
      prev_x = ex;
      prev_m = em;
    }
  }
}

// beta = 0 (spin about C): X' = 0, M' = 1/2. The midpoint rule is exact for |u| on each half.
TEST(TrackModuleCrossModel, SpinAboutCentre) {
  const int n = 400;
  const double L = 0.8, G = 1000.0;
  std::vector<double> x(static_cast<std::size_t>(n));
  for (int q = 0; q < n; ++q) x[static_cast<std::size_t>(q)] = L * (-1.0 + (2.0 * q + 1.0) / n);
  const TrackModuleParams p = make_params(x, 2 * L);
  TrackKinematics k;
  k.yaw_rate_radps = 0.5;
  TrackLoad load;
  load.normal_load_N = G;
  const TrackForces f = evaluate(p, k, load);
  EXPECT_NEAR(f.longitudinal_N, 0.0, 1e-12 * G);
  EXPECT_NEAR(f.lateral_N, 0.0, 1e-12 * G);
  EXPECT_NEAR(f.moment_Nm / (0.8 * G * L), -steady::slew_moment(0.0), 1e-12);
}

// ---------------------------------------------------------------------------------------------------
// (2) Pure slip states and the anisotropic friction ellipse (eq. 3.3).
TEST(TrackModuleSlip, PureLongitudinalSlipGivesMuLTimesLoad) {
  TrackModuleParams p = thesis_params();
  p.mu_longitudinal = 0.9;
  p.mu_lateral = 0.6;
  TrackLoad load;
  load.normal_load_N = 20000.0;
  load.load_centre_x_m = 0.2;  // uneven load: the totals must not care
  struct Case {
    double vx, belt, sign;
  };
  for (const Case c : {Case{3.0, 0.0, -1.0},    // locked track sliding forward (macro-slip, braking)
                       Case{3.0, 5.0, +1.0},    // driving with slip: pads slide backwards
                       Case{-2.0, 0.0, +1.0},   // locked, rolling backwards
                       Case{0.0, -1.0, -1.0}})  // reversing on the spot
  {
    TrackKinematics k;
    k.vx_mps = c.vx;
    k.belt_speed_mps = c.belt;
    const TrackForces f = evaluate(p, k, load);
    EXPECT_NEAR(f.longitudinal_N, c.sign * p.mu_longitudinal * load.normal_load_N, 1e-12 * load.normal_load_N);
    EXPECT_EQ(f.lateral_N, 0.0);
    EXPECT_EQ(f.moment_Nm, 0.0);
    EXPECT_TRUE(f.spin_pole_at_infinity);
    EXPECT_DOUBLE_EQ(f.drive_torque_Nm, f.longitudinal_N * p.drive_wheel_radius_m);  // eq. 3.17
  }
}

TEST(TrackModuleSlip, PureLateralSlideGivesMuTTimesLoad) {
  TrackModuleParams p = thesis_params();
  p.mu_longitudinal = 0.9;
  p.mu_lateral = 0.6;
  TrackLoad load;
  load.normal_load_N = 20000.0;
  load.load_centre_x_m = -0.15;
  for (double vy : {0.4, -0.4}) {
    TrackKinematics k;
    k.vx_mps = k.belt_speed_mps = 2.0;  // no longitudinal slip
    k.vy_mps = vy;
    const TrackForces f = evaluate(p, k, load);
    const double s = vy > 0 ? 1.0 : -1.0;
    EXPECT_NEAR(f.lateral_N, -s * p.mu_lateral * load.normal_load_N, 1e-12 * load.normal_load_N);
    EXPECT_EQ(f.longitudinal_N, 0.0);
    // Every wheel pushes -mu_T N_q sign(vy): the moment is that of the load resultant.
    EXPECT_NEAR(f.moment_Nm, -s * p.mu_lateral * load.normal_load_N * load.load_centre_x_m, 1e-10 * load.normal_load_N);
  }
}

// Uniform sliding in direction theta (no spin): eq. 3.3 gives F = -G (mu_L cos theta, mu_T sin theta):
// the force lies on the Micklethwait ellipse (F_L/mu_L)^2 + (F_T/mu_T)^2 = G^2 (eq. 4.6) and, unless
// mu_L = mu_T or theta is a multiple of 90 deg, is not antiparallel to the sliding velocity:
// tan(force direction) = (mu_T/mu_L) tan(theta).
TEST(TrackModuleSlip, AnisotropicFrictionEllipse) {
  TrackModuleParams p = thesis_params();
  p.mu_longitudinal = 0.9;
  p.mu_lateral = 0.45;
  TrackLoad load;
  load.normal_load_N = 10000.0;
  load.load_centre_x_m = 0.1;
  const double G = load.normal_load_N;
  for (double theta_deg = -170.0; theta_deg <= 180.0; theta_deg += 10.0) {
    const double th = theta_deg * kDeg, speed = 0.5;
    TrackKinematics k;
    k.vx_mps = 1.0 + speed * std::cos(th);
    k.belt_speed_mps = 1.0;
    k.vy_mps = speed * std::sin(th);
    const TrackForces f = evaluate(p, k, load);
    EXPECT_NEAR(f.longitudinal_N, -G * p.mu_longitudinal * std::cos(th), 1e-9 * G) << theta_deg;
    EXPECT_NEAR(f.lateral_N, -G * p.mu_lateral * std::sin(th), 1e-9 * G) << theta_deg;
    const double e = std::pow(f.longitudinal_N / p.mu_longitudinal, 2) + std::pow(f.lateral_N / p.mu_lateral, 2);
    EXPECT_NEAR(std::sqrt(e), G, 1e-9 * G) << theta_deg;
    // direction: atan2 of the force vs the mapped sliding direction
    const double force_dir = std::atan2(-f.lateral_N, -f.longitudinal_N);
    const double expected = std::atan2(p.mu_lateral * std::sin(th), p.mu_longitudinal * std::cos(th));
    EXPECT_NEAR(std::remainder(force_dir - expected, 2 * std::numbers::pi), 0.0, 1e-9) << theta_deg;
  }
  // At 45 deg the force is visibly off the sliding direction (not antiparallel).
  TrackKinematics k;
  k.vx_mps = 1.0 + 0.5;
  k.belt_speed_mps = 1.0;
  k.vy_mps = 0.5;
  const TrackForces f = evaluate(p, k, load);
  const double angle_between = std::atan2(-f.lateral_N, -f.longitudinal_N) - std::atan2(0.5, 0.5);
  EXPECT_GT(std::abs(angle_between), 10.0 * kDeg);
}

// The spin pole is where the sliding field (sx - w y, vy + w x) of eq. 3.4 vanishes.
TEST(TrackModuleSlip, SpinPoleIsWhereSlidingVanishes) {
  const TrackModuleParams p = thesis_params();
  TrackLoad load;
  load.normal_load_N = 1000.0;
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int i = 0; i < 200; ++i) {
    TrackKinematics k{u(rng), u(rng), 0.3 * u(rng), u(rng)};
    const TrackForces f = evaluate(p, k, load);
    ASSERT_FALSE(f.spin_pole_at_infinity);
    const double sx = k.vx_mps - k.belt_speed_mps - k.yaw_rate_radps * f.spin_pole_y_m;
    const double sy = k.vy_mps + k.yaw_rate_radps * f.spin_pole_x_m;
    EXPECT_NEAR(sx, 0.0, 1e-12 * (1 + std::abs(k.vx_mps) + std::abs(k.belt_speed_mps)));
    EXPECT_NEAR(sy, 0.0, 1e-12 * (1 + std::abs(k.vy_mps)));
  }
  TrackKinematics k{1.0, 0.2, 1e-13, 0.5};
  EXPECT_TRUE(evaluate(p, k, load).spin_pole_at_infinity);
  k.yaw_rate_radps = -1e-13;
  EXPECT_TRUE(evaluate(p, k, load).spin_pole_at_infinity);
  k.yaw_rate_radps = 2e-12;
  EXPECT_FALSE(evaluate(p, k, load).spin_pole_at_infinity);
}

// Per-wheel output adds up to the totals and carries the documented sliding velocity.
TEST(TrackModuleSlip, WheelOutputSumsToTotals) {
  TrackModuleParams p = thesis_params();
  p.mu_lateral = 0.6;
  TrackKinematics k{3.0, 0.3, 0.4, 3.5};
  TrackLoad load{20000.0, 0.12, 5000.0};
  p.front_track_angle_rad = 20 * kDeg;
  std::vector<WheelForce> w(p.wheel_x_m.size());
  const TrackForces f = evaluate(p, k, load, w.data());
  double fl = 0, ft = 0, m = 0, g = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    EXPECT_EQ(w[i].x_m, p.wheel_x_m[i]);
    EXPECT_DOUBLE_EQ(w[i].slide_vx_mps, k.vx_mps - k.belt_speed_mps);
    EXPECT_DOUBLE_EQ(w[i].slide_vy_mps, k.vy_mps + k.yaw_rate_radps * p.wheel_x_m[i]);
    fl += w[i].fx_N;
    ft += w[i].fy_N;
    m += w[i].x_m * w[i].fy_N;
    g += w[i].normal_N;
  }
  EXPECT_NEAR(f.longitudinal_N, fl, 1e-9);
  EXPECT_NEAR(f.lateral_N, ft, 1e-9);
  EXPECT_NEAR(f.moment_Nm, m, 1e-9);
  EXPECT_NEAR(g, load.normal_load_N, 1e-9);
  EXPECT_DOUBLE_EQ(f.drive_torque_Nm, f.longitudinal_N * p.drive_wheel_radius_m);
  EXPECT_GT(f.wheel_lift_N, 0.0);
}

// ---------------------------------------------------------------------------------------------------
// (3) Symmetry.
namespace {
void expect_mirrored(double a, double b, double scale) { EXPECT_NEAR(a, -b, 1e-12 * scale); }
}  // namespace

// Mirror about the track's x axis (y -> -y): vy and the yaw rate change sign, F_T and M too.
TEST(TrackModuleSymmetry, LateralMirrorFlipsLateralForceAndMoment) {
  TrackModuleParams p = thesis_params();
  p.mu_lateral = 0.55;
  p.front_track_angle_rad = 25 * kDeg;
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (FrictionLaw law : {FrictionLaw::LinearSaturated, FrictionLaw::Smooth}) {
    p.law = law;
    for (int i = 0; i < 100; ++i) {
      TrackKinematics k{3 * u(rng), u(rng), u(rng), 3 * u(rng)};
      TrackLoad load{20000.0, 0.5 * u(rng), 5000 * u(rng)};
      TrackKinematics m = k;
      m.vy_mps = -k.vy_mps;
      m.yaw_rate_radps = -k.yaw_rate_radps;
      const TrackForces a = evaluate(p, k, load), b = evaluate(p, m, load);
      EXPECT_NEAR(a.longitudinal_N, b.longitudinal_N, 1e-12 * load.normal_load_N);
      expect_mirrored(a.lateral_N, b.lateral_N, load.normal_load_N);
      expect_mirrored(a.moment_Nm, b.moment_Nm, load.normal_load_N);
      expect_mirrored(a.spin_pole_y_m, b.spin_pole_y_m, 1.0);
    }
  }
}

// Mirror fore-aft (x -> -x): wheel positions, load centre, vx, belt speed and yaw rate change sign;
// the leading wheel and the span angles swap with the sign of the tension. F_L and M flip, F_T stays.
TEST(TrackModuleSymmetry, ForeAftMirror) {
  TrackModuleParams p = make_params({-0.8, -0.5, -0.1, 0.2, 0.45, 0.75});
  p.mu_lateral = 0.6;
  p.front_track_angle_rad = 25 * kDeg;
  p.rear_track_angle_rad = 10 * kDeg;
  TrackModuleParams q = p;
  q.wheel_x_m.clear();
  for (auto it = p.wheel_x_m.rbegin(); it != p.wheel_x_m.rend(); ++it) q.wheel_x_m.push_back(-*it);
  std::swap(q.front_track_angle_rad, q.rear_track_angle_rad);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    TrackKinematics k{3 * u(rng), u(rng), u(rng), 3 * u(rng)};
    TrackLoad load{20000.0, 0.6 * u(rng), 8000 * u(rng)};
    TrackKinematics km{-k.vx_mps, k.vy_mps, -k.yaw_rate_radps, -k.belt_speed_mps};
    TrackLoad lm{load.normal_load_N, -load.load_centre_x_m, -load.tension_force_N};
    std::vector<WheelForce> wa(6), wb(6);
    const TrackForces a = evaluate(p, k, load, wa.data()), b = evaluate(q, km, lm, wb.data());
    expect_mirrored(a.longitudinal_N, b.longitudinal_N, load.normal_load_N);
    EXPECT_NEAR(a.lateral_N, b.lateral_N, 1e-9 * load.normal_load_N);
    expect_mirrored(a.moment_Nm, b.moment_Nm, 1e3 * load.normal_load_N);
    EXPECT_NEAR(a.wheel_lift_N, b.wheel_lift_N, 1e-9 * load.normal_load_N);
    for (std::size_t j = 0; j < 6; ++j) EXPECT_NEAR(wa[j].normal_N, wb[5 - j].normal_N, 1e-9 * load.normal_load_N);
  }
}

// Reversing all velocities reverses all friction forces.
TEST(TrackModuleSymmetry, ReversingAllVelocitiesReversesForces) {
  TrackModuleParams p = thesis_params();
  p.mu_lateral = 0.5;
  TrackKinematics k{2.0, 0.3, 0.5, 2.4};
  TrackKinematics r{-2.0, -0.3, -0.5, -2.4};
  TrackLoad load{15000.0, 0.1, 0.0};
  const TrackForces a = evaluate(p, k, load), b = evaluate(p, r, load);
  expect_mirrored(a.longitudinal_N, b.longitudinal_N, load.normal_load_N);
  expect_mirrored(a.lateral_N, b.lateral_N, load.normal_load_N);
  expect_mirrored(a.moment_Nm, b.moment_Nm, load.normal_load_N);
}

// ---------------------------------------------------------------------------------------------------
// (4) Zero states: straight running (zero slip), standstill, zero load.
TEST(TrackModuleZero, StraightRunningAndStandstillGiveZeroForces) {
  for (FrictionLaw law : {FrictionLaw::LinearSaturated, FrictionLaw::Smooth}) {
    TrackModuleParams p = thesis_params();
    p.law = law;
    TrackLoad load{24525.0, 0.1, 0.0};
    for (const TrackKinematics k : {TrackKinematics{4.0, 0.0, 0.0, 4.0}, TrackKinematics{}}) {
      std::vector<WheelForce> w(6);
      const TrackForces f = evaluate(p, k, load, w.data());
      EXPECT_EQ(f.longitudinal_N, 0.0);
      EXPECT_EQ(f.lateral_N, 0.0);
      EXPECT_EQ(f.moment_Nm, 0.0);
      EXPECT_EQ(f.drive_torque_Nm, 0.0);
      EXPECT_TRUE(f.spin_pole_at_infinity);
      EXPECT_EQ(f.regularised_wheels, 6);
      for (const auto& wf : w) EXPECT_TRUE(std::isfinite(wf.fx_N) && std::isfinite(wf.fy_N));
    }
  }
}

// Only loaded wheels count as regularised: with the rear wheels lifted off, straight running
// reports the loaded ones.
TEST(TrackModuleZero, RegularisedWheelsCountsLoadedWheelsOnly) {
  const TrackModuleParams p = thesis_params();
  const TrackLoad load{20000.0, 0.7, 0.0};
  const auto N = loads_of(p, load);
  int loaded = 0;
  for (double v : N) loaded += v > 0.0 ? 1 : 0;
  ASSERT_LT(loaded, 6);
  EXPECT_EQ(evaluate(p, TrackKinematics{2.0, 0.0, 0.0, 2.0}, load).regularised_wheels, loaded);
}

// Even with parameters that validate() would reject (v_reg = 0), standstill gives zeros, not NaN.
TEST(TrackModuleZero, NoNaNAtStandstillWithoutRegularisation) {
  for (FrictionLaw law : {FrictionLaw::LinearSaturated, FrictionLaw::Smooth}) {
    TrackModuleParams p = thesis_params();
    p.law = law;
    p.regularisation_speed_mps = 0.0;
    const TrackForces f = evaluate(p, TrackKinematics{1.0, 0.0, 0.0, 1.0}, TrackLoad{1000.0, 0.0, 0.0});
    EXPECT_EQ(f.longitudinal_N, 0.0);
    EXPECT_EQ(f.lateral_N, 0.0);
    EXPECT_EQ(f.moment_Nm, 0.0);
  }
}

TEST(TrackModuleZero, ZeroLoadGivesZeroForces) {
  TrackModuleParams p = thesis_params();
  p.front_track_angle_rad = 30 * kDeg;
  TrackKinematics k{3.0, 0.5, 0.7, 0.0};
  for (double G : {0.0, -100.0, std::numeric_limits<double>::quiet_NaN()}) {
    TrackLoad load{G, 0.3, 5000.0};
    std::vector<WheelForce> w(6);
    const TrackForces f = evaluate(p, k, load, w.data());
    EXPECT_EQ(f.longitudinal_N, 0.0);
    EXPECT_EQ(f.lateral_N, 0.0);
    EXPECT_EQ(f.moment_Nm, 0.0);
    EXPECT_EQ(f.regularised_wheels, 0);
    EXPECT_EQ(f.wheel_lift_N, 0.0);
    for (const auto& wf : w) EXPECT_EQ(wf.normal_N, 0.0);
  }
}

// ---------------------------------------------------------------------------------------------------
// (5) Regularisation (ch. 4, Fig. 4.1).
namespace {
// Coulomb limit of eq. 3.3 per wheel, loads from eq. 3.1 (equal spacing), computed here from scratch.
struct Totals {
  double fl = 0, ft = 0, m = 0;
};
Totals coulomb(const TrackModuleParams& p, const TrackKinematics& k, double G, double CG) {
  Totals t;
  const int n = static_cast<int>(p.wheel_x_m.size());
  for (int q = 1; q <= n; ++q) {
    const double x = p.wheel_x_m[static_cast<std::size_t>(q - 1)];
    const double N = eq31(n, q, CG) * G;
    const double sx = k.vx_mps - k.belt_speed_mps, sy = k.vy_mps + k.yaw_rate_radps * x;
    const double s = std::sqrt(sx * sx + sy * sy);
    t.fl += -p.mu_longitudinal * N * sx / s;
    t.ft += -p.mu_lateral * N * sy / s;
    t.m += -x * p.mu_lateral * N * sy / s;
  }
  return t;
}
}  // namespace

// A spinning, slipping state with the spin pole 1 cm from a wheel (that pad slides at ~5 mm/s, the
// others at >= 0.15 m/s). As v_reg shrinks from 1e-1 to 1e-5 m/s both laws converge to the Coulomb
// forces; the linear-saturated law is exactly Coulomb once v_reg is below the slowest pad.
// The table printed here is the one in docs/track_module.md.
TEST(TrackModuleRegularisation, ConvergesToCoulombAsRegularisationSpeedShrinks) {
  TrackModuleParams p = thesis_params();
  p.mu_lateral = 0.7;
  const double G = 24525.0, xc = 0.1, CG = 1.0 + 2.0 * xc / 1.6;
  const double w = 0.5, xp = p.wheel_x_m[2] + 0.01, yp = 0.004;
  TrackKinematics k;
  k.yaw_rate_radps = w;
  k.vy_mps = -w * xp;
  k.vx_mps = 4.0;
  k.belt_speed_mps = k.vx_mps - w * yp;
  const TrackLoad load{G, xc, 0.0};
  const Totals c = coulomb(p, k, G, CG);
  const auto slower_than = [&](double v) {  // pads sliding slower than v (all wheels are loaded here)
    int count = 0;
    for (double x : p.wheel_x_m)
      count += std::hypot(k.vx_mps - k.belt_speed_mps, k.vy_mps + k.yaw_rate_radps * x) < v ? 1 : 0;
    return count;
  };
  std::printf("[ table ] v_reg [m/s] | law | |F_L - F_L,C|/(mu G) | |F_T - F_T,C|/(mu G) | |M - M_C|/(mu G L) | regularised wheels\n");
  for (FrictionLaw law : {FrictionLaw::LinearSaturated, FrictionLaw::Smooth}) {
    p.law = law;
    double prev = std::numeric_limits<double>::infinity();
    for (double v_reg : {1e-1, 1e-2, 1e-3, 1e-4, 1e-5}) {
      p.regularisation_speed_mps = v_reg;
      const TrackForces f = evaluate(p, k, load);
      const double el = std::abs(f.longitudinal_N - c.fl) / (0.8 * G);
      const double et = std::abs(f.lateral_N - c.ft) / (0.8 * G);
      const double em = std::abs(f.moment_Nm - c.m) / (0.8 * G * 0.8);
      const double e = std::max({el, et, em});
      EXPECT_EQ(f.regularised_wheels, slower_than(v_reg)) << v_reg;
      std::printf("[ table ] %g | %s | %.3e | %.3e | %.3e | %d\n", v_reg,
                  law == FrictionLaw::Smooth ? "Smooth" : "LinearSaturated", el, et, em, f.regularised_wheels);
      if (law == FrictionLaw::Smooth) {
        EXPECT_LT(e, prev) << v_reg;
      } else {
        EXPECT_LE(e, prev) << v_reg;
      }
      if (law == FrictionLaw::LinearSaturated && v_reg < 5e-3) {
        EXPECT_LT(e, 1e-13) << v_reg;
      }
      prev = e;
    }
    EXPECT_LT(prev, 1e-5);
  }
}

// Below v_reg the force is linear in the sliding velocity (LinearSaturated: exactly -mu N v/v_reg),
// odd, zero at zero slip and Lipschitz with constant mu N / v_reg for both laws: the force has no
// jump at v = 0 that an integrator could chatter on.
TEST(TrackModuleRegularisation, LinearBelowRegularisationSpeed) {
  TrackModuleParams p = thesis_params();
  p.mu_longitudinal = 0.9;
  const double G = 10000.0, v_reg = 0.02;
  p.regularisation_speed_mps = v_reg;
  const TrackLoad load{G, 0.0, 0.0};
  const auto force = [&](double slide) {
    TrackKinematics k;
    k.vx_mps = 1.0 + slide;
    k.belt_speed_mps = 1.0;
    return evaluate(p, k, load).longitudinal_N;
  };
  p.law = FrictionLaw::LinearSaturated;
  for (double r : {0.05, 0.2, 0.5, 0.99}) {
    const double s = r * v_reg;
    EXPECT_NEAR(force(s), -p.mu_longitudinal * G * s / v_reg, 1e-9 * G) << r;
    EXPECT_NEAR(force(-s), -force(s), 1e-12 * G);
  }
  EXPECT_NEAR(force(0.4 * v_reg), 2.0 * force(0.2 * v_reg), 1e-9 * G);
  EXPECT_NEAR(force(3 * v_reg), -p.mu_longitudinal * G, 1e-9 * G);  // saturated: Coulomb
  for (FrictionLaw law : {FrictionLaw::LinearSaturated, FrictionLaw::Smooth}) {
    p.law = law;
    EXPECT_EQ(force(0.0), 0.0);
    const double slope_limit = p.mu_longitudinal * G / v_reg;
    double prev_s = -5 * v_reg, prev_f = force(prev_s);
    for (int i = 1; i <= 1000; ++i) {
      const double s = -5 * v_reg + 10 * v_reg * i / 1000.0;
      const double f = force(s);
      EXPECT_LE(std::abs(f - prev_f), slope_limit * std::abs(s - prev_s) * (1 + 1e-9)) << s;
      EXPECT_LE(f * s, 0.0);
      prev_s = s;
      prev_f = f;
    }
    // Smooth: slope at zero is mu N / v_reg as well.
    const double ds = 1e-6 * v_reg;
    EXPECT_NEAR((force(ds) - force(-ds)) / (2 * ds), -slope_limit, 1e-6 * slope_limit);
  }
}

// ---------------------------------------------------------------------------------------------------
// (6) Normal load distribution.
// For equally spaced wheels the general linear profile (sum G, centre x_c) is eq. 3.1 with
// C_G = 1 + 2 (x_c - x_mid) / (x_n - x_1), q = 1 the rear wheel.
TEST(TrackModuleLoad, ReducesToEq31ForEqualSpacing) {
  for (int n : {2, 3, 4, 5, 6, 8, 12, 25}) {
    for (double span : {1.6, 1.2}) {  // wheels over the whole contact length, or inside it
      const TrackModuleParams p = make_params(equally_spaced(n, -0.5 * span, 0.5 * span));
      const double limit = (n + 1.0) / (3.0 * (n - 1));  // A.15: |C_G - 1| < limit
      for (double frac : {-0.99, -0.6, -0.2, 0.0, 0.3, 0.7, 0.99}) {
        const double CG = 1.0 + frac * limit;
        TrackLoad load{30000.0, (CG - 1.0) * 0.5 * span, 0.0};
        LoadStatus st;
        const auto N = loads_of(p, load, &st);
        EXPECT_EQ(st, LoadStatus::Linear) << n << " " << CG;
        for (int q = 1; q <= n; ++q)
          EXPECT_NEAR(N[static_cast<std::size_t>(q - 1)], eq31(n, q, CG) * load.normal_load_N, 1e-10 * load.normal_load_N)
              << "n=" << n << " q=" << q << " C_G=" << CG;
        expect_physical(p, load, N);
      }
    }
  }
}

// Arbitrary wheel positions: the profile is linear in x, sums to G and keeps the centre.
TEST(TrackModuleLoad, ArbitraryPositionsGiveLinearProfile) {
  const TrackModuleParams p = make_params({-0.78, -0.55, -0.1, 0.05, 0.5, 0.8});
  for (double xc : {-0.2, 0.0, 0.13, 0.25}) {
    TrackLoad load{20000.0, xc, 0.0};
    LoadStatus st;
    const auto N = loads_of(p, load, &st);
    EXPECT_EQ(st, LoadStatus::Linear) << xc;
    expect_physical(p, load, N);
    expect_linear(p.wheel_x_m, N, 0, 5, load.normal_load_N);
  }
}

// A.15: at the validity limit the rear wheel's load reaches zero; beyond it the wheel lifts off
// (exactly zero) and the remaining wheels carry a linear profile with the same total and centre.
TEST(TrackModuleLoad, LiftOffBeyondEq31Validity) {
  const int n = 6;
  const TrackModuleParams p = thesis_params();
  const double limit = (n + 1.0) / (3.0 * (n - 1));
  {
    TrackLoad load{30000.0, (limit - 1e-6) * 0.8, 0.0};
    LoadStatus st;
    const auto N = loads_of(p, load, &st);
    EXPECT_EQ(st, LoadStatus::Linear);
    EXPECT_GT(N[0], 0.0);
    EXPECT_LT(N[0], 1e-4 * load.normal_load_N);
  }
  for (double xc : {(limit + 0.01) * 0.8, 0.5, 0.7, 0.79}) {
    TrackLoad load{30000.0, xc, 0.0};
    LoadStatus st;
    const auto N = loads_of(p, load, &st);
    EXPECT_EQ(st, LoadStatus::Reshaped) << xc;
    EXPECT_EQ(N[0], 0.0) << xc;
    expect_physical(p, load, N);
    // zeros only at the rear, then a linear profile
    std::size_t first = 0;
    while (first < N.size() && N[first] == 0.0) ++first;
    for (std::size_t i = first; i < N.size(); ++i) EXPECT_GT(N[i], 0.0);
    expect_linear(p.wheel_x_m, N, first, 5, load.normal_load_N);
    // The same for the mirrored centre (front wheels lift).
    TrackLoad mirrored{30000.0, -xc, 0.0};
    const auto M = loads_of(p, mirrored, &st);
    EXPECT_EQ(st, LoadStatus::Reshaped);
    for (std::size_t i = 0; i < N.size(); ++i) EXPECT_NEAR(M[i], N[N.size() - 1 - i], 1e-9 * load.normal_load_N);
  }
}

// Centre exactly on an end wheel: everything on it, centre preserved (Reshaped, not Clamped).
// Centre beyond the outermost wheel: everything on that wheel, Clamped.
TEST(TrackModuleLoad, CentreAtOrBeyondEndWheel) {
  const TrackModuleParams p = make_params(equally_spaced(6, -0.7, 0.7));
  LoadStatus st;
  auto N = loads_of(p, TrackLoad{1000.0, 0.7, 0.0}, &st);
  EXPECT_EQ(st, LoadStatus::Reshaped);
  EXPECT_NEAR(N[5], 1000.0, 1e-9);
  expect_physical(p, TrackLoad{1000.0, 0.7, 0.0}, N);
  for (double xc : {0.75, 3.0, std::numeric_limits<double>::infinity()}) {
    N = loads_of(p, TrackLoad{1000.0, xc, 2000.0}, &st);
    EXPECT_EQ(st, LoadStatus::Clamped) << xc;
    EXPECT_EQ(N[5], 1000.0);
    for (int i = 0; i < 5; ++i) EXPECT_EQ(N[static_cast<std::size_t>(i)], 0.0);
    N = loads_of(p, TrackLoad{1000.0, -xc, -2000.0}, &st);
    EXPECT_EQ(st, LoadStatus::Clamped) << -xc;
    EXPECT_EQ(N[0], 1000.0);
  }
  N = loads_of(p, TrackLoad{1000.0, std::numeric_limits<double>::quiet_NaN(), 0.0}, &st);
  EXPECT_EQ(st, LoadStatus::Clamped);
  EXPECT_NEAR(sum(N), 1000.0, 1e-12);
  for (double v : N) EXPECT_TRUE(std::isfinite(v) && v >= 0.0);
}

// Wheel lift (eq. 3.2) at the front for F_L >= 0: the front wheel loses exactly F_L sin(alpha_front)
// from its eq. 3.1 load, the other wheels take a steeper linear profile, total and centre unchanged.
TEST(TrackModuleLoad, WheelLiftAtFrontPreservesTotalAndCentre) {
  const int n = 6;
  TrackModuleParams p = thesis_params();
  p.front_track_angle_rad = 20 * kDeg;
  p.rear_track_angle_rad = 35 * kDeg;  // must not matter here
  const double G = 24525.0, xc = 0.05, CG = 1.0 + 2.0 * xc / 1.6, F = 6000.0;
  const TrackLoad load{G, xc, F};
  LoadStatus st;
  const auto N = loads_of(p, load, &st);
  EXPECT_EQ(st, LoadStatus::Linear);
  const double dG = F * std::sin(p.front_track_angle_rad);
  EXPECT_NEAR(N[5], eq31(n, n, CG) * G - dG, 1e-9 * G);
  expect_physical(p, load, N);
  expect_linear(p.wheel_x_m, N, 0, 4, G);
  const double base_slope = (eq31(n, 2, CG) - eq31(n, 1, CG)) * G / (p.wheel_x_m[1] - p.wheel_x_m[0]);
  const double slope = (N[1] - N[0]) / (p.wheel_x_m[1] - p.wheel_x_m[0]);
  EXPECT_GT(slope, base_slope + 0.5 * dG / 1.6);  // steeper
  const TrackForces f = evaluate(p, TrackKinematics{}, load);
  EXPECT_NEAR(f.wheel_lift_N, dG, 1e-9 * G);
  EXPECT_EQ(f.load_status, LoadStatus::Linear);
}

// For F_L < 0 (braking) the rear wheel is the one unloaded, with the rear span angle.
TEST(TrackModuleLoad, WheelLiftAtRearWhenBraking) {
  const int n = 6;
  TrackModuleParams p = thesis_params();
  p.front_track_angle_rad = 40 * kDeg;  // must not matter here
  p.rear_track_angle_rad = 15 * kDeg;
  const double G = 24525.0, xc = -0.1, CG = 1.0 + 2.0 * xc / 1.6, F = -7000.0;
  const TrackLoad load{G, xc, F};
  LoadStatus st;
  const auto N = loads_of(p, load, &st);
  EXPECT_EQ(st, LoadStatus::Linear);
  EXPECT_NEAR(N[0], eq31(n, 1, CG) * G - std::abs(F) * std::sin(p.rear_track_angle_rad), 1e-9 * G);
  expect_physical(p, load, N);
  expect_linear(p.wheel_x_m, N, 1, 5, G);
  // Changing the front angle changes nothing.
  p.front_track_angle_rad = 5 * kDeg;
  const auto N2 = loads_of(p, load);
  for (std::size_t i = 0; i < N.size(); ++i) EXPECT_EQ(N[i], N2[i]);
}

// A lift larger than the wheel's load unloads it to exactly zero (lift-off); the others keep total
// and centre. When the centre lies between the last two wheels, the lead wheel keeps the load the
// centre needs (lever rule with all other load on the neighbouring wheel).
TEST(TrackModuleLoad, WheelLiftOffAndLimit) {
  const int n = 6;
  TrackModuleParams p = thesis_params();
  p.front_track_angle_rad = 30 * kDeg;
  const double G = 24525.0;
  {
    const double xc = 0.05, CG = 1.0 + 2.0 * xc / 1.6;
    const TrackLoad load{G, xc, 1e5};
    LoadStatus st;
    const auto N = loads_of(p, load, &st);
    EXPECT_EQ(st, LoadStatus::Reshaped);
    EXPECT_EQ(N[5], 0.0);
    expect_physical(p, load, N);
    const TrackForces f = evaluate(p, TrackKinematics{}, load);
    EXPECT_NEAR(f.wheel_lift_N, eq31(n, n, CG) * G, 1e-9 * G);
  }
  {
    const double x4 = p.wheel_x_m[4], x5 = p.wheel_x_m[5], xc = 0.5 * (x4 + x5);
    const TrackLoad load{G, xc, 1e6};
    LoadStatus st;
    const auto N = loads_of(p, load, &st);
    EXPECT_EQ(st, LoadStatus::Reshaped);
    const double lead = G * (xc - x4) / (x5 - x4);
    EXPECT_NEAR(N[5], lead, 1e-9 * G);
    EXPECT_NEAR(N[4], G - lead, 1e-9 * G);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(N[static_cast<std::size_t>(i)], 0.0);
    expect_physical(p, load, N);
  }
}

// Randomised: any centre within the wheels, any tension and angles: never negative or NaN, total and
// centre exact, loaded wheels contiguous, never Clamped; all wheels loaded <=> Linear.
TEST(TrackModuleLoad, RandomisedDistributionStaysPhysical) {
  std::mt19937 rng(20240501);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 3000; ++trial) {
    const int n = 2 + static_cast<int>(u(rng) * 23);
    std::vector<double> x(static_cast<std::size_t>(n));
    for (auto& v : x) v = -0.8 + 1.6 * u(rng);
    std::sort(x.begin(), x.end());
    bool distinct = true;
    for (int i = 1; i < n; ++i) distinct = distinct && x[static_cast<std::size_t>(i)] > x[static_cast<std::size_t>(i - 1)];
    if (!distinct) continue;
    TrackModuleParams p = make_params(x);
    p.front_track_angle_rad = 60 * kDeg * u(rng);
    p.rear_track_angle_rad = 60 * kDeg * u(rng);
    validate(p);
    const double G = 1000.0 + 30000.0 * u(rng);
    const TrackLoad load{G, x.front() + (x.back() - x.front()) * u(rng), (u(rng) - 0.5) * 4 * G};
    LoadStatus st;
    const auto N = loads_of(p, load, &st);
    expect_physical(p, load, N);
    ASSERT_NE(st, LoadStatus::Clamped);
    std::size_t lo = 0, hi = N.size() - 1;
    while (N[lo] == 0.0) ++lo;
    while (N[hi] == 0.0) --hi;
    for (std::size_t i = lo; i <= hi; ++i) EXPECT_GT(N[i], 0.0) << "trial " << trial;
    EXPECT_EQ(st == LoadStatus::Linear, lo == 0 && hi == N.size() - 1) << "trial " << trial;
  }
}

// ---------------------------------------------------------------------------------------------------
// Dissipation: friction never feeds power into the system, sum f . v_slide <= 0, and every wheel's
// force lies within its friction ellipse (f_x/mu_L)^2 + (f_y/mu_T)^2 <= N^2.
TEST(TrackModuleDissipation, FrictionPowerNeverPositive) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> pos(0.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = 2 + static_cast<int>(pos(rng) * 14);
    TrackModuleParams p = make_params(equally_spaced(n, -0.8, 0.8));
    p.mu_longitudinal = 0.1 + pos(rng);
    p.mu_lateral = 0.1 + pos(rng);
    p.law = trial % 2 ? FrictionLaw::Smooth : FrictionLaw::LinearSaturated;
    p.regularisation_speed_mps = std::pow(10.0, -5 + 4 * pos(rng));
    p.front_track_angle_rad = 45 * kDeg * pos(rng);
    p.rear_track_angle_rad = 45 * kDeg * pos(rng);
    const double scale = std::pow(10.0, -4 + 5 * pos(rng));  // speeds from 0.1 mm/s to 10 m/s
    TrackKinematics k{scale * u(rng), scale * u(rng), scale * u(rng), scale * u(rng)};
    if (trial % 7 == 0) k.yaw_rate_radps = 0.0;
    if (trial % 11 == 0) k.belt_speed_mps = k.vx_mps;
    const TrackLoad load{30000.0 * pos(rng), 0.9 * u(rng), 20000 * u(rng)};
    std::vector<WheelForce> w(static_cast<std::size_t>(n));
    const TrackForces f = evaluate(p, k, load, w.data());
    double power = 0.0;
    for (const auto& wf : w) {
      const double pw = wf.fx_N * wf.slide_vx_mps + wf.fy_N * wf.slide_vy_mps;
      EXPECT_LE(pw, 0.0) << "trial " << trial;
      power += pw;
      const double e = std::pow(wf.fx_N / p.mu_longitudinal, 2) + std::pow(wf.fy_N / p.mu_lateral, 2);
      EXPECT_LE(std::sqrt(e), wf.normal_N * (1 + 1e-12) + 1e-300) << "trial " << trial;
      EXPECT_GE(wf.normal_N, 0.0);
    }
    EXPECT_LE(power, 0.0) << "trial " << trial;
    EXPECT_TRUE(std::isfinite(f.longitudinal_N) && std::isfinite(f.lateral_N) && std::isfinite(f.moment_Nm));
  }
}

// ---------------------------------------------------------------------------------------------------
// (7) Validation.
namespace {
void expect_field(const TrackModuleParams& p, const std::string& field) {
  try {
    validate(p);
    ADD_FAILURE() << "no ConfigError for " << field;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
  }
}
}  // namespace

TEST(TrackModuleValidation, AcceptsValidParameters) {
  EXPECT_NO_THROW(validate(thesis_params()));
  TrackModuleParams p = thesis_params();
  p.front_track_angle_rad = 89.9 * kDeg;
  p.law = FrictionLaw::Smooth;
  EXPECT_NO_THROW(validate(p));
  EXPECT_NO_THROW(validate(make_params(equally_spaced(static_cast<int>(kMaxRoadWheels), -0.8, 0.8))));
}

TEST(TrackModuleValidation, RejectsBadParametersNamingTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  TrackModuleParams p;
  p = thesis_params(); p.wheel_x_m = {0.0}; expect_field(p, "wheel_x_m");
  p = thesis_params(); p.wheel_x_m.clear(); expect_field(p, "wheel_x_m");
  p = make_params(equally_spaced(static_cast<int>(kMaxRoadWheels) + 1, -0.8, 0.8)); expect_field(p, "wheel_x_m");
  p = thesis_params(); std::swap(p.wheel_x_m[2], p.wheel_x_m[3]); expect_field(p, "wheel_x_m[3]");
  p = thesis_params(); p.wheel_x_m[4] = p.wheel_x_m[3]; expect_field(p, "wheel_x_m[4]");
  p = thesis_params(); p.wheel_x_m[5] = 0.85; expect_field(p, "wheel_x_m[5]");
  p = thesis_params(); p.wheel_x_m[0] = -0.81; expect_field(p, "wheel_x_m[0]");
  p = thesis_params(); p.wheel_x_m[1] = nan; expect_field(p, "wheel_x_m[1]");
  const double inf = std::numeric_limits<double>::infinity();
  p = thesis_params(); p.contact_length_m = 0.0; expect_field(p, "contact_length_m");
  p = thesis_params(); p.contact_length_m = inf; expect_field(p, "contact_length_m");
  p = thesis_params(); p.mu_lateral = inf; expect_field(p, "mu_lateral");
  p = thesis_params(); p.drive_wheel_radius_m = inf; expect_field(p, "drive_wheel_radius_m");
  p = thesis_params(); p.regularisation_speed_mps = nan; expect_field(p, "regularisation_speed_mps");
  p = thesis_params(); p.mu_longitudinal = -1e-9; expect_field(p, "mu_longitudinal");  // 0 is allowed (frictionless)
  p = thesis_params(); p.mu_longitudinal = nan; expect_field(p, "mu_longitudinal");
  p = thesis_params(); p.mu_lateral = -0.5; expect_field(p, "mu_lateral");
  p = thesis_params(); p.front_track_angle_rad = -1 * kDeg; expect_field(p, "front_track_angle_rad");
  p = thesis_params(); p.front_track_angle_rad = 90 * kDeg; expect_field(p, "front_track_angle_rad");
  p = thesis_params(); p.rear_track_angle_rad = 95 * kDeg; expect_field(p, "rear_track_angle_rad");
  p = thesis_params(); p.drive_wheel_radius_m = 0.0; expect_field(p, "drive_wheel_radius_m");
  p = thesis_params(); p.regularisation_speed_mps = 0.0; expect_field(p, "regularisation_speed_mps");
  p = thesis_params(); p.regularisation_speed_mps = -1e-3; expect_field(p, "regularisation_speed_mps");
  p = thesis_params(); p.law = static_cast<FrictionLaw>(7); expect_field(p, "law");
}

// evaluate() and distribute_normal_load() never index past their buffers: a wheel count outside
// [2, kMaxRoadWheels] is API misuse and throws.
TEST(TrackModuleValidation, EvaluateRejectsWheelCountOutsideBuffer) {
  TrackModuleParams p = thesis_params();
  p.wheel_x_m = {0.0};
  EXPECT_THROW(evaluate(p, TrackKinematics{}, TrackLoad{1000.0, 0.0, 0.0}), ConfigError);
  p = make_params(equally_spaced(static_cast<int>(kMaxRoadWheels) + 1, -0.8, 0.8));
  EXPECT_THROW(evaluate(p, TrackKinematics{}, TrackLoad{1000.0, 0.0, 0.0}), ConfigError);
  std::vector<double> N(p.wheel_x_m.size());
  EXPECT_THROW(distribute_normal_load(p, TrackLoad{1000.0, 0.0, 0.0}, N.data()), ConfigError);
}

TEST(TrackModuleValidation, ParamsFromVehicleAndTerrain) {
  const Vehicle v = load_vehicle(TRACKDYN_EXAMPLES_DIR "/vehicles/cvrt.yaml");
  Terrain t = default_hard_ground();
  t.lateral_friction_coefficient = 0.6;
  const TrackModuleParams p = make_track_module_params(v, t, FrictionLaw::Smooth, 0.02);
  EXPECT_EQ(p.contact_length_m, v.track.contact_length_m);
  EXPECT_EQ(p.wheel_x_m, v.track.wheel_positions());
  EXPECT_EQ(p.mu_longitudinal, t.friction_coefficient);
  EXPECT_EQ(p.mu_lateral, 0.6);
  EXPECT_NEAR(p.front_track_angle_rad, v.track.front_track_angle_deg * kDeg, 1e-15);
  EXPECT_NEAR(p.rear_track_angle_rad, v.track.rear_track_angle_deg * kDeg, 1e-15);
  EXPECT_EQ(p.drive_wheel_radius_m, v.track.sprocket_radius_m);
  EXPECT_EQ(p.law, FrictionLaw::Smooth);
  EXPECT_EQ(p.regularisation_speed_mps, 0.02);
  try {
    make_track_module_params(v, Terrain{}, FrictionLaw::Smooth, 0.02);  // mu not set (NaN)
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "terrain.friction_coefficient");
  }
  try {
    make_track_module_params(v, t, FrictionLaw::Smooth, 0.0);
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "regularisation_speed_mps");
  }
}

// ---------------------------------------------------------------------------------------------------
// (7) The split evaluation (prepare once per kinematics, then any number of loads) and the load
// sensitivities the hull's load-transfer Newton iteration uses.
namespace {
struct SplitCase {
  TrackKinematics k;
  TrackLoad load;
};
std::vector<SplitCase> split_cases(const TrackModuleParams& p, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> v(-3.0, 3.0), w(-1.5, 1.5), g(0.0, 3e4), f(-2e4, 2e4);
  const double half = 0.5 * p.contact_length_m;
  std::uniform_real_distribution<double> xc(-1.3 * half, 1.3 * half);  // inside, near and beyond the ends
  std::vector<SplitCase> out;
  for (int i = 0; i < 400; ++i) out.push_back({{v(rng), v(rng), w(rng), v(rng)}, {g(rng), xc(rng), f(rng)}});
  out.push_back({{1.0, 0.0, 0.0, 1.0}, {1e4, 0.0, 0.0}});   // no sliding at all: every wheel regularised
  out.push_back({{2.0, 0.1, 0.3, 1.5}, {0.0, 0.0, 0.0}});   // no load
  out.push_back({{2.0, 0.1, 0.3, 1.5}, {1e4, half, 0.0}});  // centre on the front wheel
  return out;
}
void expect_same(const TrackForces& a, const TrackForces& b) {
  EXPECT_EQ(a.longitudinal_N, b.longitudinal_N);
  EXPECT_EQ(a.lateral_N, b.lateral_N);
  EXPECT_EQ(a.moment_Nm, b.moment_Nm);
  EXPECT_EQ(a.regularised_wheels, b.regularised_wheels);
  EXPECT_EQ(a.load_status, b.load_status);
  EXPECT_EQ(a.wheel_lift_N, b.wheel_lift_N);
  EXPECT_EQ(a.has_load_sensitivities, b.has_load_sensitivities);
}
}  // namespace

TEST(TrackModuleSplit, PreparedEvaluationIsEvaluateForEveryLoad) {
  for (const FrictionLaw law : {FrictionLaw::LinearSaturated, FrictionLaw::Smooth})
    for (const double lift_deg : {0.0, 15.0}) {
      TrackModuleParams p = make_params({-0.8, -0.45, -0.1, 0.2, 0.55, 0.8});
      p.law = law;
      p.regularisation_speed_mps = 0.05;
      p.front_track_angle_rad = lift_deg * kDeg;
      p.rear_track_angle_rad = 0.5 * lift_deg * kDeg;
      std::vector<double> part(prepared_size(p));
      for (const auto& c : split_cases(p, 7)) {
        prepare(p, c.k, part);
        // Several loads on one prepared part, as the hull's passes do.
        for (const double scale : {1.0, 0.3, 1.7}) {
          const TrackLoad load{scale * c.load.normal_load_N, c.load.load_centre_x_m, c.load.tension_force_N};
          expect_same(evaluate(p, c.k, load), evaluate_prepared(p, c.k, load, part));
        }
      }
    }
}

TEST(TrackModuleSplit, LinearProfileTotalsEqualTheWheelSums) {
  // The O(1) path (moments of the unit friction) against the per-wheel forces it also reports.
  const TrackModuleParams p = make_params({-0.8, -0.45, -0.1, 0.2, 0.55, 0.8});
  int linear = 0;
  for (const auto& c : split_cases(p, 11)) {
    TrackLoad load = c.load;
    load.tension_force_N = 0.0;
    std::vector<WheelForce> w(p.wheel_x_m.size());
    const TrackForces f = evaluate(p, c.k, load, w.data());
    if (!f.has_load_sensitivities) continue;
    ++linear;
    EXPECT_EQ(f.load_status, LoadStatus::Linear);
    double fl = 0, ft = 0, m = 0;
    for (const auto& wf : w) {
      EXPECT_GT(wf.normal_N, 0.0);
      fl += wf.fx_N;
      ft += wf.fy_N;
      m += wf.x_m * wf.fy_N;
    }
    const double tol = 1e-12 * (1.0 + 0.8 * load.normal_load_N);
    EXPECT_NEAR(f.longitudinal_N, fl, tol);
    EXPECT_NEAR(f.lateral_N, ft, tol);
    EXPECT_NEAR(f.moment_Nm, m, tol);
  }
  EXPECT_GT(linear, 100);  // the sample reaches the linear path often
}

TEST(TrackModuleSplit, LoadSensitivitiesAreTheDerivativesOfTheForces) {
  const TrackModuleParams p = make_params({-0.8, -0.45, -0.1, 0.2, 0.55, 0.8});
  int checked = 0;
  for (const auto& c : split_cases(p, 13)) {
    const TrackForces f = evaluate(p, c.k, c.load);
    if (!f.has_load_sensitivities) continue;
    // Central differences; the forces are bilinear in (G, x_c) on the linear profile, so they are exact
    // up to rounding wherever the profile stays linear over the step.
    const double hG = 1e-3 * c.load.normal_load_N, hx = 1e-6;
    const auto at = [&](double G, double xc) { return evaluate(p, c.k, {G, xc, c.load.tension_force_N}); };
    const TrackForces gp = at(c.load.normal_load_N + hG, c.load.load_centre_x_m);
    const TrackForces gm = at(c.load.normal_load_N - hG, c.load.load_centre_x_m);
    const TrackForces xp = at(c.load.normal_load_N, c.load.load_centre_x_m + hx);
    const TrackForces xm = at(c.load.normal_load_N, c.load.load_centre_x_m - hx);
    if (!gp.has_load_sensitivities || !gm.has_load_sensitivities || !xp.has_load_sensitivities ||
        !xm.has_load_sensitivities)
      continue;  // the step leaves the linear profile
    ++checked;
    const double mu = 0.8, G = c.load.normal_load_N;
    EXPECT_NEAR(f.dFL_dG, (gp.longitudinal_N - gm.longitudinal_N) / (2 * hG), 1e-9 * mu);
    EXPECT_NEAR(f.dFT_dG, (gp.lateral_N - gm.lateral_N) / (2 * hG), 1e-9 * mu);
    EXPECT_NEAR(f.dFL_dxc_N_per_m, (xp.longitudinal_N - xm.longitudinal_N) / (2 * hx), 1e-6 * mu * G);
    EXPECT_NEAR(f.dFT_dxc_N_per_m, (xp.lateral_N - xm.lateral_N) / (2 * hx), 1e-6 * mu * G);
  }
  EXPECT_GT(checked, 100);
}

TEST(TrackModuleSplit, ForcesAreContinuousWhereTheProfileStopsBeingLinear) {
  // Moving the load centre forward, the rear wheel's load reaches zero and the profile is refitted on
  // the remaining wheels (the per-wheel path): the forces must not jump there.
  const TrackModuleParams p = make_params({-0.8, -0.45, -0.1, 0.2, 0.55, 0.8});
  const TrackKinematics k{2.0, 0.4, 0.6, 1.0};
  const double G = 2e4;
  double previous_fl = 0.0, previous_ft = 0.0;
  bool was_linear = true, crossed = false;
  const double dx = 1e-7;
  for (double xc = 0.25; xc < 0.5; xc += dx * 1e3) {
    const TrackForces f = evaluate(p, k, {G, xc, 0.0});
    if (xc > 0.25) {
      // Between samples 1e-4 m apart the force changes by at most its x_c-slope times the step.
      EXPECT_NEAR(f.longitudinal_N, previous_fl, 0.8 * G * 1e-4 * 10.0) << "x_c " << xc;
      EXPECT_NEAR(f.lateral_N, previous_ft, 0.8 * G * 1e-4 * 10.0) << "x_c " << xc;
    }
    if (was_linear && !f.has_load_sensitivities) {
      crossed = true;
      // Just before and just after the switch (2e-7 m apart): no more change than the slopes allow
      // (|dF/dx_c| = G |sum (x_i - mean) u_i| / S <= mu G sum |x_i - mean| / S < mu G / 0.35 m and
      // |dM/dx_c| < mu G for these wheels), far below a jump of a wheel's load (~ G / 6).
      const TrackForces before = evaluate(p, k, {G, xc - dx, 0.0}), after = evaluate(p, k, {G, xc + dx, 0.0});
      const double df = 2 * dx * 0.8 * G / 0.35, dm = 2 * dx * 0.8 * G;
      EXPECT_NEAR(before.longitudinal_N, after.longitudinal_N, df);
      EXPECT_NEAR(before.lateral_N, after.lateral_N, df);
      EXPECT_NEAR(before.moment_Nm, after.moment_Nm, dm);
    }
    was_linear = f.has_load_sensitivities;
    previous_fl = f.longitudinal_N;
    previous_ft = f.lateral_N;
  }
  EXPECT_TRUE(crossed);
}
