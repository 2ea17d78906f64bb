// Tests of the shear_cells contact model (src/contact/shear_cells.cpp, docs/shear_cells.md).
// Expected values come from closed forms (the integral of the Janosi-Hanamoto law along the contact,
// Coulomb friction of the seed-000 track module, force balance on a slope, v^2 / (2 mu g)), from
// symmetry and from convergence, never from the model's own output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <memory>
#include <new>
#include <numbers>
#include <string>
#include <vector>

#include "trackdyn/contact/shear_cells.hpp"
#include "trackdyn/contact/track_module.hpp"
#include "trackdyn/io/files.hpp"
#include "trackdyn/core/error.hpp"
#include "trackdyn/core/vehicle.hpp"
#include "trackdyn/io/yaml.hpp"
#include "trackdyn/models/steady/skid_steer.hpp"

using namespace trackdyn;
using namespace trackdyn::contact;

// Counts heap allocations (replaces the global operator new for this test program) so that a test can
// check that contact evaluation allocates nothing. (GCC 12 warns that free() does not match new once the
// replacement is inlined into std::allocator; it is the matching malloc, so the warning is off here.)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
namespace {
thread_local long g_allocations = 0;
}
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

constexpr double kG = 9.81;
constexpr double kDeg = std::numbers::pi / 180.0;

// n wheels (default five), each carrying an equal share of the contact length (wheel q at (q + 1/2) L / n
// - L/2): with a central load, tributary spread and a whole number of shoes per wheel the pressure is
// uniform, W / (L b).
TrackModuleParams uniform_geometry(double L = 3.2, double mu = 0.8, int n = 5) {
  TrackModuleParams g;
  g.contact_length_m = L;
  for (int q = 0; q < n; ++q) g.wheel_x_m.push_back((q + 0.5) * L / n - 0.5 * L);
  g.mu_longitudinal = mu;
  g.mu_lateral = mu;
  g.drive_wheel_radius_m = 0.249;
  g.regularisation_speed_mps = 1e-9;
  return g;
}

// M113-like track (Project Chrono's M113: 5 road wheels at 0.667 m, shoe pitch 0.154 m, pad ~0.38 m).
TrackModuleParams m113_geometry() {
  TrackModuleParams g;
  g.contact_length_m = 4 * 0.667 + 0.154;
  for (int q = -2; q <= 2; ++q) g.wheel_x_m.push_back(0.667 * q);
  g.mu_longitudinal = 0.8;
  g.mu_lateral = 0.8;
  g.drive_wheel_radius_m = 0.249;
  g.regularisation_speed_mps = 0.01;
  return g;
}

// The same wheels with a shoe pitch of a quarter of the wheel spacing and 17 shoes: a column centre
// under every wheel and the tributary boundaries on shoe boundaries.
constexpr double kAlignedPitch = 0.667 / 4;
TrackModuleParams aligned_geometry() {
  TrackModuleParams g = m113_geometry();
  g.contact_length_m = 17 * kAlignedPitch;
  return g;
}

ShearCellsLayout layout(double pitch = 0.16, double width = 0.4) {
  ShearCellsLayout l;
  l.shoe_pitch_m = pitch;
  l.shoe_width_m = width;
  return l;
}

ShearCellsParams params(double K, int along, int across, ShearFormulation f = ShearFormulation::Transport,
                        PressureSpread spread = PressureSpread::Tributary) {
  ShearCellsParams p;
  p.shear_modulus_m = K;
  p.cells_along = along;
  p.cells_across = across;
  p.formulation = f;
  p.pressure_spread = spread;
  return p;
}

// Janosi-Hanamoto law integrated along a contact of length L under uniform pressure with j = i x:
// F = mu W [1 - K / (i L) (1 - exp(-i L / K))].
double closed_form_traction(double mu, double W, double K, double i, double L) {
  return mu * W * (1.0 - K / (i * L) * (1.0 - std::exp(-i * L / K)));
}

// Forces at the steady state of the discretised transport for constant kinematics.
TrackForces steady_forces(const ShearCellsContact& c, const TrackKinematics& k, const TrackLoad& load) {
  std::vector<double> x(c.state_size(), 0.0), dx(c.state_size(), 0.0);
  c.steady_state(k, x);
  return c.evaluate(k, load, x, dx);
}

// The contact states alone (kinematics held constant) from the undeformed contact, RK4 steps of ~dt.
std::vector<double> integrate_states(const ShearCellsContact& c, const TrackKinematics& k, const TrackLoad& load,
                                     double duration, double dt) {
  std::vector<double> x(c.state_size(), 0.0);
  advance_states(c, k, load, duration, static_cast<long>(std::ceil(duration / dt)), x);
  return x;
}

// A minimal rigid hull (x, y, yaw) on two contact models with static loads (no load transfer), on a
// plane inclined by `slope` with its ascent along ground X, integrated with classical RK4. Stands in
// for the planar model until it takes contact models. Tracks at +- gauge/2, CoG above the centres.
struct TestHull {
  explicit TestHull(const ContactModel& c) : contact(c) {}
  const ContactModel& contact;
  double mass = 11343, inertia = 28806, gauge = 2.159, slope = 0.0;
  std::function<double(double)> belt_left, belt_right;

  std::size_t size() const { return 6 + 2 * contact.state_size(); }
  struct Out {
    TrackForces left, right;
  };
  Out rhs(double t, const std::vector<double>& s, std::vector<double>& d) const {
    const std::size_t m = contact.state_size();
    const double psi = s[2], u = s[3], v = s[4], r = s[5];
    const double yl = 0.5 * gauge, yr = -0.5 * gauge;
    const double G = 0.5 * mass * kG * std::cos(slope);
    const TrackLoad load{G, 0.0, 0.0};
    const TrackKinematics kl{u - r * yl, v, r, belt_left(t)}, kr{u - r * yr, v, r, belt_right(t)};
    const std::span<const double> x(s);
    const std::span<double> dx(d);
    Out o;
    o.left = contact.evaluate(kl, load, x.subspan(6, m), dx.subspan(6, m));
    o.right = contact.evaluate(kr, load, x.subspan(6 + m, m), dx.subspan(6 + m, m));
    const double gx = -kG * std::sin(slope) * std::cos(psi), gy = kG * std::sin(slope) * std::sin(psi);
    const double Fx = o.left.longitudinal_N + o.right.longitudinal_N, Fy = o.left.lateral_N + o.right.lateral_N;
    const double Mz = o.left.moment_Nm + o.right.moment_Nm - (yl * o.left.longitudinal_N + yr * o.right.longitudinal_N);
    d[0] = u * std::cos(psi) - v * std::sin(psi);
    d[1] = u * std::sin(psi) + v * std::cos(psi);
    d[2] = r;
    d[3] = Fx / mass + gx + v * r;
    d[4] = Fy / mass + gy - u * r;
    d[5] = Mz / inertia;
    return o;
  }
  // Integrates from state s at time t over `duration` with step dt; `each` sees every accepted step.
  void run(double& t, std::vector<double>& s, double duration, double dt,
           const std::function<void(double, const std::vector<double>&, const Out&)>& each = {}) const {
    const std::size_t n = size();
    std::vector<double> k1(n), k2(n), k3(n), k4(n), tmp(n);
    const int steps = static_cast<int>(std::llround(duration / dt));
    for (int q = 0; q < steps; ++q) {
      const Out o = rhs(t, s, k1);
      if (each) each(t, s, o);
      for (std::size_t i = 0; i < n; ++i) tmp[i] = s[i] + 0.5 * dt * k1[i];
      rhs(t + 0.5 * dt, tmp, k2);
      for (std::size_t i = 0; i < n; ++i) tmp[i] = s[i] + 0.5 * dt * k2[i];
      rhs(t + 0.5 * dt, tmp, k3);
      for (std::size_t i = 0; i < n; ++i) tmp[i] = s[i] + dt * k3[i];
      rhs(t + dt, tmp, k4);
      for (std::size_t i = 0; i < n; ++i) s[i] += dt / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
      t += dt;
    }
  }
};

// The seed-000 track module as a stateless contact model (test-local, forwards to contact::evaluate).
class ModuleContact final : public ContactModel {
 public:
  explicit ModuleContact(TrackModuleParams p) : p_(std::move(p)) {}
  std::string_view name() const override { return "track_module"; }
  const TrackModuleParams& geometry() const override { return p_; }
  const VariableList& state_variables() const override { return none_; }
  void initial_state(std::span<double>) const override {}
  TrackForces evaluate(const TrackKinematics& k, const TrackLoad& load, std::span<const double>, std::span<double>,
                       WheelForce* wheels = nullptr) const override {
    return contact::evaluate(p_, k, load, wheels);
  }

 private:
  TrackModuleParams p_;
  VariableList none_;
};

double ramp(double t, double v, double t_ramp) { return v * std::clamp(t / t_ramp, 0.0, 1.0); }

bool all_finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

}  // namespace

// ---------------------------------------------------------------------------------------------------
// Straight-line traction vs slip, uniform pressure: the closed-form integral of the shear law.

TEST(ShearCells, TractionVsSlipMatchesClosedFormIntegral) {
  const double L = 3.2, K = 0.02, W = 40000.0, mu = 0.8, Vt = 2.0;
  const ShearCellsContact c(uniform_geometry(L, mu), layout(), params(K, 4, 2));
  const ShearCellsContact coarse(uniform_geometry(L, mu), layout(), params(K, 1, 2));
  const TrackLoad load{W, 0.0, 0.0};
  // Uniform pressure: every cell carries W / (L b).
  std::vector<CellDiagnostics> cells(c.cell_count());
  std::vector<double> x(c.state_size(), 0.0);
  c.cells({0, 0, 0, Vt}, load, x, cells);
  for (const auto& d : cells) ASSERT_NEAR(d.pressure_Pa, W / (L * 0.4), 1e-9 * W);
  for (double i : {0.002, 0.01, 0.05, 0.2, 0.6}) {
    const TrackKinematics k{Vt * (1.0 - i), 0.0, 0.0, Vt};  // slip i = 1 - v / V_t
    const double expected = closed_form_traction(mu, W, K, i, L);
    // The exponentially fitted transport is exact for steady uniform slip at any cell size (to rounding).
    const TrackForces f = steady_forces(c, k, load), fc1 = steady_forces(coarse, k, load);
    EXPECT_NEAR(f.longitudinal_N, expected, 1e-9 * expected) << "slip " << i;
    EXPECT_NEAR(fc1.longitudinal_N, expected, 1e-9 * expected) << "slip " << i << ", one cell per shoe";
    EXPECT_NEAR(f.lateral_N, 0.0, 1e-9 * W);
    EXPECT_NEAR(f.moment_Nm, 0.0, 1e-9 * W * L);
    // The classic contact-time formula is exact for straight-line slip (j = i x), up to the midpoint rule.
    const ShearCellsContact classic(uniform_geometry(L, mu), layout(), params(K, 4, 2, ShearFormulation::Classic));
    const TrackForces fcl = classic.evaluate(k, load, {}, {});
    EXPECT_NEAR(fcl.longitudinal_N, expected, 5e-3 * expected + 1e-6 * W) << "classic, slip " << i;
  }
}

// Steady uniform slip in any direction, either belt direction, one cell per shoe: the force equals the
// closed form F = -mu W [1 - K / (rho L) (1 - exp(-rho L / K))] v_s / |v_s| (rho = |v_s| / |V_t|: a
// material point has slid j = v_s d / |V_t| at distance d from the entering edge, the stress opposes
// v_s) over a range of rho L / K from 0.05 to 50, within 1e-9 (the issue's bound is 0.5 %; the old
// first-order upwind scheme was 5 % high at K = 0.05 m, i = 0.01, L = 1.6 m with 16 shoes). The time
// integration of the states reaches the same force.
TEST(ShearCells, OneCellPerShoeIsExactForSteadyUniformSlip) {
  const double L = 1.6, K = 0.05, W = 40000.0, mu = 0.8;
  const TrackLoad load{W, 0.0, 0.0};
  auto closed = [&](double vsx, double vsy, double Vt, double& Fx, double& Fy) {
    const double v = std::hypot(vsx, vsy), X = v * L / (K * std::abs(Vt));
    const double g = 1.0 - (1.0 - std::exp(-X)) / X;
    Fx = -mu * W * g * vsx / v;
    Fy = -mu * W * g * vsy / v;
  };
  for (const auto& [pitch, wheels] : std::vector<std::pair<double, int>>{{0.1, 4}, {0.16, 5}}) {  // 16, 10 shoes
    const ShearCellsContact c(uniform_geometry(L, mu, wheels), layout(pitch), params(K, 1, 2));
    for (double X : {0.05, 0.1, 0.32, 1.0, 3.2, 10.0, 50.0}) {  // rho L / K
      const double rho = X * K / L;
      for (double Vt : {2.0, -2.0, 0.3})
        for (double dir_deg : {0.0, 30.0, 90.0, 200.0}) {
          // Sliding velocity v_s = (v_x - V_t, v_y) of magnitude rho |V_t| in direction dir_deg.
          const double vsx = rho * std::abs(Vt) * std::cos(dir_deg * kDeg), vsy = rho * std::abs(Vt) * std::sin(dir_deg * kDeg);
          const TrackKinematics k{Vt + vsx, vsy, 0.0, Vt};
          double Fx = 0, Fy = 0;
          closed(vsx, vsy, Vt, Fx, Fy);
          const TrackForces f = steady_forces(c, k, load);
          const double tol = 1e-9 * std::hypot(Fx, Fy) + 1e-12 * W;
          EXPECT_NEAR(f.longitudinal_N, Fx, tol) << "pitch " << pitch << " rho L/K " << X << " V_t " << Vt << " dir " << dir_deg;
          EXPECT_NEAR(f.lateral_N, Fy, tol) << "pitch " << pitch << " rho L/K " << X << " V_t " << Vt << " dir " << dir_deg;
        }
    }
  }
  // The issue's case: K = 0.05 m, i = 0.01, L = 1.6 m, one cell per shoe of 0.1 m: F / (mu W) = 0.1442.
  const ShearCellsContact c(uniform_geometry(L, mu, 4), layout(0.1), params(K, 1, 1));
  const double Vt = 2.0, i = 0.01;
  const TrackKinematics k{Vt * (1.0 - i), 0.0, 0.0, Vt};
  const double expected = closed_form_traction(mu, W, K, i, L);
  EXPECT_NEAR(expected / (mu * W), 0.1442, 1e-4);
  EXPECT_NEAR(steady_forces(c, k, load).longitudinal_N, expected, 1e-9 * expected);
  const double dt = 0.5 / c.stiffness_rate(k);
  const std::vector<double> x = integrate_states(c, k, load, 8.0 * L / Vt + 8.0 * K / (i * Vt), dt);
  std::vector<double> dx(c.state_size());
  EXPECT_NEAR(c.evaluate(k, load, x, dx).longitudinal_N, expected, 1e-6 * expected);
}

// The fitted flux is continuous where the exponential fitting could divide by zero: at zero belt speed
// (theta = |v_s| dx / (K |V_t|) -> infinity) the transport vanishes, the state rates tend to the local
// law (v_s - |v_s| s) / K at most linearly in V_t (|change| <= 2 |V_t| / dx); at zero sliding (theta -> 0)
// they tend to the rates at v_s = 0 linearly in v_s; subnormal and zero speeds give finite rates.
TEST(ShearCells, FittedTransportIsContinuousAtZeroBeltSpeedAndZeroSlip) {
  const ShearCellsContact c(m113_geometry(), layout(0.154, 0.38), params(0.02, 2, 2));
  const TrackLoad load{55000.0, 0.0, 0.0};
  const std::size_t n = c.state_size();
  std::vector<double> x(n), d0(n), d1(n);
  for (std::size_t q = 0; q < n; ++q) x[q] = 0.6 * std::sin(1.7 * static_cast<double>(q));  // |s| < 1
  const double dx = c.cell_length_m();
  for (const TrackKinematics base : {TrackKinematics{0.3, 0.1, 0.2, 0.0}, TrackKinematics{0.0, 0.0, 0.4, 0.0}}) {
    c.evaluate(base, load, x, d0);
    for (double eps : {1e-2, 1e-4, 1e-8, 1e-12, 1e-300, -1e-4, -1e-12}) {
      TrackKinematics k = base;
      k.belt_speed_mps = eps;
      k.vx_mps += eps;  // the same sliding velocities
      c.evaluate(k, load, x, d1);
      for (std::size_t q = 0; q < n; ++q) {
        ASSERT_TRUE(std::isfinite(d1[q]));
        EXPECT_LE(std::abs(d1[q] - d0[q]), 2.0 * std::abs(eps) / dx * (1 + 1e-9) + 1e-12) << "V_t " << eps << " state " << q;
      }
    }
  }
  // Zero sliding with the belt running: rates at v_s = eps (uniform, along x) tend to those at v_s = 0.
  for (double Vt : {2.0, 1e-6, 1e-300}) {
    c.evaluate({Vt, 0.0, 0.0, Vt}, load, x, d0);
    for (double eps : {1e-3, 1e-6, 1e-10, 1e-300}) {
      c.evaluate({Vt + eps, 0.0, 0.0, Vt}, load, x, d1);
      for (std::size_t q = 0; q < n; ++q) {
        ASSERT_TRUE(std::isfinite(d1[q]));
        EXPECT_LE(std::abs(d1[q] - d0[q]), 4.0 * eps / 0.02 + 1e-12) << "V_t " << Vt << " v_s " << eps;
      }
    }
  }
}

TEST(ShearCells, TimeIntegrationReachesTheClosedFormSteadyState) {
  const double L = 3.2, K = 0.02, W = 40000.0, mu = 0.8, Vt = 2.0, i = 0.05;
  const ShearCellsContact c(uniform_geometry(L, mu), layout(), params(K, 2, 1));
  const TrackLoad load{W, 0.0, 0.0};
  const TrackKinematics k{Vt * (1.0 - i), 0.0, 0.0, Vt};
  const double dt = 0.5 / c.stiffness_rate(k);  // well inside RK4's stability limit (2.8 / rate)
  const std::vector<double> x = integrate_states(c, k, load, 3.0 * L / Vt, dt);
  std::vector<double> dx(c.state_size());
  const TrackForces f = c.evaluate(k, load, x, dx);
  EXPECT_NEAR(f.longitudinal_N, closed_form_traction(mu, W, K, i, L), 3e-3 * mu * W);
  double worst = 0.0;
  for (double v : dx) worst = std::max(worst, std::abs(v));
  EXPECT_LT(worst, 1e-6) << "not steady";
}

// ---------------------------------------------------------------------------------------------------
// K -> 0: Coulomb friction, i.e. the seed-000 track module with a vanishing regularisation speed.

TEST(ShearCells, SmallKIsCoulombLikeTheTrackModule) {
  // One column per wheel at the wheel position (under_wheel spread, one cell along, one across), so the
  // kinematics of each loaded cell are those of the track module's wheel.
  const TrackModuleParams g = aligned_geometry();
  TrackModuleParams coulomb = g;
  coulomb.regularisation_speed_mps = 1e-12;
  const ShearCellsLayout lay = layout(kAlignedPitch, 0.38);
  const TrackLoad load{50000.0, 0.2, 0.0};
  const std::vector<TrackKinematics> cases = {
      {3.0, 0.1, 0.3, 3.2},   // turning, driving
      {2.0, -0.2, -0.5, 1.5},
      {0.3, 0.05, 0.6, 0.0},  // held track, pivoting hull
      {-1.0, 0.1, 0.2, -1.3},  // reversing
      {0.0, 0.0, 0.4, 0.6},   // pivot
  };
  for (const auto& k : cases) {
    const TrackForces ref = evaluate(coulomb, k, load);
    double previous = 1e300;
    for (double K : {1e-2, 1e-3, 1e-4, 1e-5}) {
      const ShearCellsContact c(g, lay, params(K, 1, 1, ShearFormulation::Transport, PressureSpread::UnderWheel));
      const TrackForces f = steady_forces(c, k, load);
      const double err = std::abs(f.longitudinal_N - ref.longitudinal_N) + std::abs(f.lateral_N - ref.lateral_N) +
                         std::abs(f.moment_Nm - ref.moment_Nm) / g.contact_length_m;
      EXPECT_LE(err, previous + 1e-9 * load.normal_load_N) << "error must fall with K, K = " << K;
      previous = err;
      if (K == 1e-5) {
        EXPECT_LT(err, 2e-3 * 0.8 * load.normal_load_N) << "vx " << k.vx_mps << " belt " << k.belt_speed_mps;
      }
    }
  }
}

TEST(ShearCells, SmallKUniformPressureIsTheSteadyStateCoulombTrack) {
  // Seed 001 / RMCS closed forms for one track with uniform load on its centre-line and Coulomb
  // friction: X'(beta) = F / (mu W), M'(beta) = -M / (mu W L/2) with the spin pole at y = -beta L/2.
  const double Ltot = 3.2, half = 0.5 * Ltot, mu = 0.8, W = 40000.0, w = 0.7;
  const TrackLoad load{W, 0.0, 0.0};
  const ShearCellsContact c(uniform_geometry(Ltot, mu), layout(), params(1e-4, 8, 1));
  for (double beta : {-3.0, -1.0, -0.3, 0.3, 1.0, 3.0}) {
    TrackKinematics k;
    k.vx_mps = 4.0;
    k.belt_speed_mps = k.vx_mps - w * (-beta * half);
    k.yaw_rate_radps = w;
    const TrackForces f = steady_forces(c, k, load);
    EXPECT_NEAR(f.longitudinal_N / (mu * W), steady::track_force(beta), 5e-3) << "beta " << beta;
    EXPECT_NEAR(f.moment_Nm / (mu * W * half), -steady::slew_moment(beta), 5e-3) << "beta " << beta;
    // Coulomb: no net lateral force with the pole abeam the centre; the shear law's lag over a sliding
    // distance ~K at the entering edge leaves a residue of order K / L.
    EXPECT_NEAR(f.lateral_N / (mu * W), 0.0, 1e-3);
  }
}

// ---------------------------------------------------------------------------------------------------
// Zero belt speed: bounded states and forces; the classic formula diverges.

TEST(ShearCells, ClassicFormulaDivergesAsBeltSpeedGoesToZeroTransportStaysBounded) {
  const double L = 3.2, K = 0.02, W = 40000.0, mu = 0.8;
  const TrackModuleParams g = uniform_geometry(L, mu);
  const TrackLoad load{W, 0.0, 0.0};
  const ShearCellsContact classic(g, layout(), params(K, 2, 2, ShearFormulation::Classic));
  const ShearCellsContact transport(g, layout(), params(K, 2, 2));
  std::vector<CellDiagnostics> cells(classic.cell_count());
  for (double Vt : {1e-1, 1e-2, 1e-3, 1e-4, 1e-5}) {
    // Contact time of the cell nearest the trailing edge: t = d / V_t.
    classic.cells({Vt, 0, 0, Vt}, load, {}, cells);
    double t_max = 0.0;
    for (const auto& d : cells) t_max = std::max(t_max, d.contact_time_s);
    EXPECT_NEAR(t_max, (L - 0.5 * classic.cell_length_m()) / Vt, 1e-9 / Vt);
    // Force sensitivity to the hull speed at zero sliding: with j = v d / V_t and uniform pressure,
    // dF/dv = -mu W L / (2 K V_t) (midpoint rule exact for the linear part): it diverges as V_t -> 0.
    const double h = 1e-4 * K * Vt / L;
    const double gradient = (classic.evaluate({Vt + h, 0, 0, Vt}, load, {}, {}).longitudinal_N -
                             classic.evaluate({Vt - h, 0, 0, Vt}, load, {}, {}).longitudinal_N) /
                            (2 * h);
    const double expected = -mu * W * L / (2 * K * Vt);
    EXPECT_NEAR(gradient, expected, 1e-3 * std::abs(expected)) << "V_t " << Vt;
    // Transport: the forces depend on the states only (not on the hull speed), and the state
    // equations' rates stay below 2 |v| / K + |V_t| / dx: bounded as V_t -> 0.
    std::vector<double> x(transport.state_size(), 0.3), d1(transport.state_size()), d2(transport.state_size());
    TrackKinematics k{Vt - 1e-3, 0, 0, Vt};
    EXPECT_LE(transport.stiffness_rate(k), 1e-3 / K + Vt / transport.cell_length_m() + 1e-9);
    const double f1 = transport.evaluate(k, load, x, d1).longitudinal_N;
    EXPECT_TRUE(all_finite(d1));
    for (double v : d1) EXPECT_LE(std::abs(v), 2 * 1e-3 / K + Vt / transport.cell_length_m() + 1e-12);
    if (transport.damping_time_s() == 0.0) {
      k.vx_mps += 1.0;
      EXPECT_EQ(transport.evaluate(k, load, x, d2).longitudinal_N, f1);
    }
    EXPECT_LE(std::abs(f1), mu * W * (1 + 1e-12));
  }
  // At exactly zero belt speed and no sliding nothing changes: no creep, zero force.
  std::vector<double> x(transport.state_size(), 0.0), dx(transport.state_size());
  const TrackForces f0 = transport.evaluate({0.0, 0.0, 0.0, 0.0}, load, x, dx);
  EXPECT_EQ(f0.longitudinal_N, 0.0);
  for (double v : dx) EXPECT_EQ(v, 0.0);
  // Without damping the force depends on the states only, whatever the hull speed.
  ShearCellsParams undamped = params(K, 2, 2);
  undamped.damping_ratio = 0.0;
  const ShearCellsContact plain(g, layout(), undamped);
  std::vector<double> xs(plain.state_size(), 0.3), d(plain.state_size());
  EXPECT_EQ(plain.evaluate({0.0, 0, 0, 0}, load, xs, d).longitudinal_N,
            plain.evaluate({5.0, 0, 0, 0}, load, xs, d).longitudinal_N);
}

// The bundled study (trackdyn study classic-divergence) against its closed-form limits: classic contact
// time and shear of the trailing cell d / V_t and v_s d / V_t, its slip stiffness mu W L / (2 K V_t) and
// force -> mu W; transport: the trailing cell has slid what the track slid, force and stiffness
// bounded, at V_t -> 0 every cell follows ds/dt = v_s (1 - s) / K, i.e. F = mu W [(1 - e^(-j/K)) +
// T_d (v_s / K) e^(-j/K)] with j = v_s T; at high V_t the run has reached the steady state.
TEST(ShearCells, ClassicDivergenceStudyMatchesItsLimits) {
  const TrackModuleParams g = uniform_geometry();
  const ShearCellsContact c(g, layout(0.16, 0.4), params(0.02, 1, 2));
  const double W = 40000.0, muW = 0.8 * W, K = 0.02, vs = 1e-3, T = 1.0;
  const std::vector<double> speeds = {10.0, 1.0, 0.1, 1e-2, 1e-3, 1e-4, 1e-5};
  const auto rows = belt_speed_study(c, {W, 0.0, 0.0}, vs, T, speeds);
  ASSERT_EQ(rows.size(), speeds.size());
  const double d_trailing = g.contact_length_m - 0.5 * c.cell_length_m();
  const double Td = c.damping_time_s(), j = vs * T;
  for (const auto& r : rows) {
    const double vt = r.belt_speed_mps;
    EXPECT_NEAR(r.contact_time_s * vt, d_trailing, 1e-9);
    EXPECT_NEAR(r.classic_shear_m, vs * d_trailing / vt, 1e-9 * r.classic_shear_m);
    EXPECT_NEAR(r.classic_stiffness_Nspm * vt, muW * g.contact_length_m / (2 * K), 2e-3 * muW * g.contact_length_m / K);
    // Transport: dF/dv_x = -mu W T_d / K times the mean over the cells of d(ds_x/dt)/dv_x at s = 0. The
    // fitted flux of a cell is a phi s + psi v_s / K with psi -> 1/2 as v_s -> 0, so a cell with an
    // upwind neighbour has (1 - psi + psi) / K = 1 / K (as the continuous equation), the cell at the
    // entering edge (no inflow) 1 / (2 K): the mean is (1 - 1 / (2 n_x)) / K over n_x columns.
    const double nx = static_cast<double>(c.cells_x());
    EXPECT_NEAR(r.transport_stiffness_Nspm, muW * Td / K * (1.0 - 0.5 / nx), 1e-4 * muW * Td / K);
    EXPECT_LE(r.transport_shear_m, j * (1 + 1e-6));
    EXPECT_LE(r.transport_force_N, muW * ((1 - std::exp(-j / K)) + Td * vs / K * std::exp(-j / K)) * (1 + 1e-6));
    if (vt <= 1e-3) {
      EXPECT_GT(r.classic_force_N, 0.999 * muW);
      EXPECT_NEAR(r.transport_shear_m, j, 1e-3 * j);
    }
    if (vt >= 10.0) {  // contact time L / V_t well below T: steady
      EXPECT_NEAR(r.transport_force_N, r.steady_force_N, 1e-3 * muW);
    }
  }
  const auto& last = rows.back();  // V_t = 1e-5 m/s: no transport within T
  EXPECT_NEAR(last.transport_force_N, muW * ((1 - std::exp(-j / K)) + Td * vs / K * std::exp(-j / K)), 1e-3 * muW);
  EXPECT_THROW(belt_speed_study(c, {W, 0.0, 0.0}, vs, T, std::vector<double>{0.0}), ConfigError);
  EXPECT_THROW(belt_speed_study(c, {W, 0.0, 0.0}, 0.0, T, speeds), ConfigError);
  // A duration that would take hours of RK4 steps is refused before any work, naming the field.
  const double huge = 1e6;
  EXPECT_GT(belt_speed_study_cell_updates(c, vs, huge, speeds), kMaxBeltStudyCellUpdates);
  try {
    belt_speed_study(c, {W, 0.0, 0.0}, vs, huge, speeds);
    ADD_FAILURE() << "no ConfigError for a 1e6 s study";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "duration_s");
    EXPECT_NE(std::string(e.what()).find("cell updates"), std::string::npos) << e.what();
  }
  EXPECT_LE(belt_speed_study_cell_updates(c, vs, T, speeds), kMaxBeltStudyCellUpdates);  // the study above
}

TEST(ShearCells, PivotKinematicsGiveBoundedSmoothForcesAtZeroBeltSpeed) {
  // Held belt, hull yawing about the track centre from the undeformed contact: states stay in the
  // unit disc and the moment changes no faster than the bound from |ds/dt| <= 2 |v| / K:
  // |dM/dt| <= sum_cells mu p A |x| 2 |v| / K (undamped, so the stress is -mu p s).
  ShearCellsParams p = params(0.02, 2, 2);
  p.damping_ratio = 0.0;
  const ShearCellsContact c(m113_geometry(), layout(0.154, 0.38), p);
  const TrackLoad load{55000.0, 0.0, 0.0};
  for (double w : {-0.5, -0.05, -0.005, 0.0, 0.005, 0.05, 0.5}) {
    const TrackKinematics k{0.0, 0.0, w, 0.0};
    std::vector<CellDiagnostics> cells(c.cell_count());
    std::vector<double> x(c.state_size(), 0.0), dx(c.state_size());
    c.cells(k, load, x, cells);
    double bound = 0.0;
    for (const auto& d : cells)
      bound += 0.8 * d.pressure_Pa * c.cell_length_m() * c.cell_width_m() * std::abs(d.x_m) * 2 *
               std::hypot(d.slide_vx_mps, d.slide_vy_mps) / 0.02;
    const double dt = 1e-3;
    double previous = 0.0;
    for (int step = 1; step <= 2000; ++step) {
      advance_states(c, k, load, dt, 1, x);  // one RK4 step from x
      const std::size_t n = x.size();
      ASSERT_TRUE(all_finite(x));
      for (std::size_t i = 0; i + 1 < n; i += 2) ASSERT_LE(std::hypot(x[i], x[i + 1]), 1.0 + 1e-9);
      const TrackForces f = c.evaluate(k, load, x, dx);
      ASSERT_LE(std::abs(f.moment_Nm - previous), bound * dt * (1 + 1e-9) + 1e-9) << "w " << w << " step " << step;
      previous = f.moment_Nm;
    }
    // Yawing left (w > 0) the ground resists with a clockwise moment; none without yaw.
    if (w > 0.0) {
      EXPECT_LT(previous, 0.0);
    } else if (w == 0.0) {
      EXPECT_EQ(previous, 0.0);
    }
    // After 2 s of sliding (> K at all but the cells nearest the centre) the moment approaches the
    // Coulomb moment of the track module with the same load.
    if (std::abs(w) == 0.5) {
      TrackModuleParams coulomb = m113_geometry();
      coulomb.regularisation_speed_mps = 1e-12;
      const double ref = evaluate(coulomb, k, load).moment_Nm;
      EXPECT_NEAR(previous, ref, 0.1 * std::abs(ref));
    }
  }
}

// ---------------------------------------------------------------------------------------------------
// Convergence with the number of cells per shoe.

TEST(ShearCells, ForcesConvergeWithCellsPerShoe) {
  // A turning outer track: the sliding velocity varies along the patch (v_y + r x), so the fitted scheme
  // (exact for uniform slip per cell) has the error of taking v_s at the cell centre: second order.
  const TrackModuleParams g = aligned_geometry();
  const TrackLoad load{55000.0, 0.1, 0.0};
  // (From 2 cells per shoe: at one cell per shoe the cells on the tributary boundaries of this layout are
  // equidistant from two wheels, so the pressure distribution itself differs.)
  const std::vector<int> along = {2, 4, 8, 16, 32, 64};
  for (const TrackKinematics k : {TrackKinematics{4.0, 0.15, 0.25, 4.3}, TrackKinematics{1.0, -0.3, 0.6, 1.2},
                                  TrackKinematics{-2.0, 0.1, -0.4, -2.1}}) {
    std::vector<double> fx, fy, mz;
    for (int n : along) {
      const ShearCellsContact c(g, layout(kAlignedPitch, 0.38), params(0.02, n, 2));
      const TrackForces f = steady_forces(c, k, load);
      fx.push_back(f.longitudinal_N);
      fy.push_back(f.lateral_N);
      mz.push_back(f.moment_Nm);
    }
    // Errors against the finest grid fall at least 3.3-fold per doubling (second order: 4-fold less the
    // finest grid's own error) down to rounding.
    for (std::size_t q = 1; q + 1 < along.size(); ++q)
      for (const auto* v : {&fx, &fy, &mz}) {
        const double e0 = std::abs((*v)[q - 1] - v->back()), e1 = std::abs((*v)[q] - v->back());
        EXPECT_LT(e1, e0 / 3.3 + 1e-9 * load.normal_load_N) << "cells_along " << along[q];
      }
    for (const auto* v : {&fx, &fy, &mz})  // two cells per shoe: within 0.5 % of the finest grid
      EXPECT_LT(std::abs(v->front() - v->back()), 5e-3 * std::abs(v->back()));
  }
}

// ---------------------------------------------------------------------------------------------------
// Symmetry.

TEST(ShearCells, MirrorSymmetry) {
  const ShearCellsContact c(m113_geometry(), layout(0.154, 0.38), params(0.02, 2, 3));
  const TrackLoad load{55000.0, 0.0, 0.0};
  for (const TrackKinematics k : {TrackKinematics{3.0, 0.2, 0.3, 3.3}, TrackKinematics{0.5, -0.1, 0.4, 0.0},
                                  TrackKinematics{-2.0, 0.1, -0.2, -1.8}}) {
    // Left-right mirror (y -> -y): Fx same, Fy and M change sign. Transient from rest, not just steady.
    const TrackKinematics km{k.vx_mps, -k.vy_mps, -k.yaw_rate_radps, k.belt_speed_mps};
    const auto x = integrate_states(c, k, load, 0.5, 5e-4), xm = integrate_states(c, km, load, 0.5, 5e-4);
    std::vector<double> d(c.state_size());
    const TrackForces f = c.evaluate(k, load, x, d), fm = c.evaluate(km, load, xm, d);
    const double tol = 1e-9 * load.normal_load_N;
    EXPECT_NEAR(fm.longitudinal_N, f.longitudinal_N, tol);
    EXPECT_NEAR(fm.lateral_N, -f.lateral_N, tol);
    EXPECT_NEAR(fm.moment_Nm, -f.moment_Nm, tol * 3);
    // Fore-aft mirror (x -> -x, driving <-> reversing: material now enters at the rear).
    const TrackKinematics kr{-k.vx_mps, k.vy_mps, -k.yaw_rate_radps, -k.belt_speed_mps};
    const auto xr = integrate_states(c, kr, load, 0.5, 5e-4);
    const TrackForces fr = c.evaluate(kr, load, xr, d);
    EXPECT_NEAR(fr.longitudinal_N, -f.longitudinal_N, tol);
    EXPECT_NEAR(fr.lateral_N, f.lateral_N, tol);
    EXPECT_NEAR(fr.moment_Nm, -f.moment_Nm, tol * 3);
  }
}

// ---------------------------------------------------------------------------------------------------
// Normal loads per road wheel with the track-tension change on the end wheels.

TEST(ShearCells, WheelLoadsKeepTotalAndCentreUnderTrackTension) {
  TrackModuleParams g = m113_geometry();
  g.front_track_angle_rad = 20 * kDeg;
  g.rear_track_angle_rad = 15 * kDeg;
  ShearCellsLayout lay = layout(0.154, 0.38);
  lay.pretension_N = 10000.0;
  const ShearCellsContact c(g, lay, params(0.02, 1, 1));
  ShearCellsLayout slack = lay;
  slack.pretension_N = 0.0;
  TrackModuleParams flat = g;
  flat.front_track_angle_rad = flat.rear_track_angle_rad = 0.0;
  const ShearCellsContact none(flat, slack, params(0.02, 1, 1));
  const double G = 55000.0, xc = 0.1;
  std::vector<double> N(5), N0(5);
  none.wheel_loads({G, xc, 0.0}, N0);
  for (double F : {0.0, 20000.0, -20000.0}) {
    c.wheel_loads({G, xc, F}, N);
    double sum = 0.0, mom = 0.0;
    for (std::size_t q = 0; q < 5; ++q) {
      sum += N[q];
      mom += N[q] * g.wheel_x_m[q];
      EXPECT_GE(N[q], 0.0);
    }
    EXPECT_NEAR(sum, G, 1e-9 * G);
    EXPECT_NEAR(mom, G * xc, 1e-9 * G);
    // Span tensions: slack side keeps the pretension, T_rear = T_front + F.
    const auto [Tf, Tr] = c.span_tensions(F);
    EXPECT_NEAR(Tr - Tf, F, 1e-9);
    EXPECT_EQ(std::min(Tf, Tr), lay.pretension_N);
    // Both end wheels carry less than without tension; the inner ones more.
    EXPECT_LT(N[0], N0[0]);
    EXPECT_LT(N[4], N0[4]);
    EXPECT_GT(N[2], N0[2]);
  }
  c.wheel_loads({G, xc, 20000.0}, N);
  std::vector<double> Nb(5);
  c.wheel_loads({G, xc, -20000.0}, Nb);
  EXPECT_LT(N[0], Nb[0]);  // driving tightens the rear span: the rear wheel loses more
  EXPECT_GT(N[4], Nb[4]);
}

// ---------------------------------------------------------------------------------------------------
// Whole-vehicle manoeuvres on the minimal test hull (static loads).

TEST(ShearCells, ParkedOnTwentyDegreeSlopeWithBeltsHeldDoesNotCreep) {
  const double slope = 20 * kDeg, K = 0.02;
  const ShearCellsContact c(m113_geometry(), layout(0.154, 0.38), params(K, 1, 2));
  TestHull hull{c};
  hull.slope = slope;
  hull.belt_left = hull.belt_right = [](double) { return 0.0; };
  std::vector<double> s(hull.size(), 0.0);  // facing uphill, at rest, undeformed contact
  double t = 0.0;
  hull.run(t, s, 5.0, 1e-3);
  const double x5 = s[0], y5 = s[1];
  // Settling: the hull slides back until the shear states carry m g sin(theta); for monotonic loading
  // the displacement is K ln(1 / (1 - tan(theta) / mu)) (a few cm at most with the overshoot).
  const double settle = K * std::log(1.0 / (1.0 - std::tan(slope) / 0.8));
  EXPECT_LT(x5, 0.0);
  EXPECT_LT(std::abs(x5), 3.0 * settle);
  EXPECT_GT(std::abs(x5), 0.5 * settle);
  hull.run(t, s, 60.0, 2e-3);
  ASSERT_TRUE(all_finite(s));
  EXPECT_LT(std::hypot(s[0] - x5, s[1] - y5), 1e-3) << "moved in 60 s";
  EXPECT_LT(std::abs(s[3]), 1e-5);
  // The velocity-regularised track module creeps at v_reg tan(theta) / mu downhill.
  const ModuleContact module(m113_geometry());
  TestHull creeping{module};
  creeping.slope = slope;
  creeping.belt_left = creeping.belt_right = [](double) { return 0.0; };
  std::vector<double> s2(creeping.size(), 0.0);
  double t2 = 0.0;
  creeping.run(t2, s2, 60.0, 2e-3);
  EXPECT_LT(s2[0], -0.1);
  EXPECT_NEAR(s2[3], -0.01 * std::tan(slope) / 0.8, 1e-4);
}

TEST(ShearCells, PivotTurnFromRestIsSmoothAndConvergesWithTimeStep) {
  const ShearCellsContact c(m113_geometry(), layout(0.154, 0.38), params(0.02, 1, 2));
  TestHull hull{c};
  hull.belt_left = [](double t) { return ramp(t, -1.0, 0.5); };
  hull.belt_right = [](double t) { return ramp(t, 1.0, 0.5); };
  auto run = [&](double dt, double& max_jump) {
    std::vector<double> s(hull.size(), 0.0);
    double t = 0.0, previous = 0.0;
    max_jump = 0.0;
    hull.run(t, s, 4.0, dt, [&](double, const std::vector<double>&, const TestHull::Out& o) {
      const double m = o.left.moment_Nm + o.right.moment_Nm;
      max_jump = std::max(max_jump, std::abs(m - previous));
      previous = m;
    });
    return s;
  };
  double jump1 = 0.0, jump2 = 0.0;
  const auto s1 = run(1e-3, jump1), s2 = run(5e-4, jump2);
  ASSERT_TRUE(all_finite(s1));
  EXPECT_GT(s1[5], 0.1);               // turning left (counter-clockwise)
  EXPECT_LT(std::abs(s1[3]), 1e-6);    // no forward motion: symmetric pivot
  EXPECT_NEAR(s1[5], s2[5], 1e-6 * std::abs(s1[5]));  // time-step convergence
  // Forces change continuously: per 1 ms step by far less than the friction moment scale.
  const double scale = 0.8 * 11343 * kG * 0.5 * 2.822;
  EXPECT_LT(jump1, 0.02 * scale);
  EXPECT_LT(jump2, 0.6 * jump1 + 1e-9 * scale);
}

TEST(ShearCells, OneTrackHeldStartFromStandstillAndBrakingToAStop) {
  const ShearCellsContact c(m113_geometry(), layout(0.154, 0.38), params(0.02, 1, 2));
  {  // one track held, the other driving: a finite, steady turn about the held track
    TestHull hull{c};
    hull.belt_left = [](double) { return 0.0; };
    hull.belt_right = [](double t) { return ramp(t, 2.0, 1.0); };
    std::vector<double> s(hull.size(), 0.0);
    double t = 0.0;
    hull.run(t, s, 8.0, 1e-3);
    ASSERT_TRUE(all_finite(s));
    EXPECT_GT(s[5], 0.05);
    EXPECT_LT(s[5], 2.0 / (0.5 * 2.159));  // slower than the kinematic limit V / (B/2)
  }
  {  // start from standstill: the hull follows the belts with a small slip
    TestHull hull{c};
    hull.belt_left = hull.belt_right = [](double t) { return ramp(t, 3.0, 2.0); };
    std::vector<double> s(hull.size(), 0.0);
    double t = 0.0;
    hull.run(t, s, 6.0, 1e-3);
    EXPECT_NEAR(s[3], 3.0, 1e-3);
    EXPECT_NEAR(s[5], 0.0, 1e-12);
  }
  {  // braking to a stop: belts held from 5 m/s; skid distance ~ v^2 / (2 mu g), then at rest
    TestHull hull{c};
    const double v0 = 5.0, t_stop = 0.05;
    hull.belt_left = hull.belt_right = [&](double t) { return v0 * std::clamp(1.0 - t / t_stop, 0.0, 1.0); };
    std::vector<double> s(hull.size(), 0.0);
    s[3] = v0;
    double t = 0.0;
    hull.run(t, s, 4.0, 5e-4);
    const double x4 = s[0];
    // The belts slow within 50 ms, so the full friction mu m g acts almost from the start: the skid
    // distance is v0^2 / (2 mu g) up to the onset (|v0 t_stop / 2| at most) and the K-scale deformation.
    EXPECT_NEAR(x4, v0 * v0 / (2 * 0.8 * kG), 0.5 * v0 * t_stop);
    hull.run(t, s, 4.0, 1e-3);
    ASSERT_TRUE(all_finite(s));
    EXPECT_LT(std::abs(s[0] - x4), 1e-3) << "creep after the stop";
    EXPECT_LT(std::abs(s[3]), 1e-4);
  }
}

TEST(ShearCells, EvaluateDoesNotAllocate) {
  TrackModuleParams g = m113_geometry();
  g.front_track_angle_rad = 25 * kDeg;  // with the tension fixed point
  ShearCellsLayout lay = layout(0.154, 0.38);
  lay.pretension_N = 10000.0;
  for (auto f : {ShearFormulation::Transport, ShearFormulation::Classic}) {
    const ShearCellsContact c(g, lay, params(0.02, 2, 2, f));
    std::vector<double> x(c.state_size(), 0.1), dx(c.state_size());
    std::vector<WheelForce> wheels(g.wheel_x_m.size());
    const TrackKinematics k{3.0, 0.1, 0.3, 3.2};
    const TrackLoad load{55000.0, 0.1, 5000.0};
    const long before = g_allocations;
    const TrackForces a = c.evaluate(k, load, x, dx);
    const TrackForces b = c.evaluate(k, load, x, dx, wheels.data());
    EXPECT_EQ(g_allocations, before);
    EXPECT_EQ(a.longitudinal_N, b.longitudinal_N);
    double sum = 0.0;
    for (const auto& w : wheels) sum += w.fx_N;
    EXPECT_NEAR(sum, a.longitudinal_N, 1e-9 * load.normal_load_N);
  }
}

// ---------------------------------------------------------------------------------------------------
// Bad input.

TEST(ShearCells, BadParametersAreConfigErrors) {
  const TrackModuleParams g = m113_geometry();
  const auto field_of = [&](ShearCellsLayout l, ShearCellsParams p) -> std::string {
    try {
      ShearCellsContact c(g, l, p);
    } catch (const ConfigError& e) {
      return e.field();
    }
    return "";
  };
  const ShearCellsLayout good = layout(0.154, 0.38);
  EXPECT_EQ(field_of(good, params(0.0, 1, 1)), "shear_modulus_m");
  EXPECT_EQ(field_of(good, params(-0.01, 1, 1)), "shear_modulus_m");
  EXPECT_EQ(field_of(good, params(std::nan(""), 1, 1)), "shear_modulus_m");
  EXPECT_EQ(field_of(good, params(0.02, 0, 1)), "cells_along");
  EXPECT_EQ(field_of(good, params(0.02, 1, 0)), "cells_across");
  EXPECT_EQ(field_of(layout(0.7, 0.38), params(0.02, 1, 1)), "shoe_pitch_m");  // longer than the 0.667 m spacing
  EXPECT_EQ(field_of(layout(0.0, 0.38), params(0.02, 1, 1)), "shoe_pitch_m");
  EXPECT_EQ(field_of(layout(0.154, 0.0), params(0.02, 1, 1)), "shoe_width_m");
  EXPECT_EQ(field_of(good, params(0.02, 1, 1)), "");

  // Through the factory: fields named as in the input files.
  Vehicle v;
  v.track.contact_length_m = g.contact_length_m;
  v.track.gauge_m = 2.159;
  v.track.sprocket_radius_m = 0.249;
  v.track.shoe_width_m = 0.38;
  try {
    make_shear_cells_contact(g, v, params(0.02, 1, 1));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "vehicle.track.running_gear");
  }
  v.track.running_gear = RunningGear{SprocketPosition::Front, 0.154, 0.0};
  EXPECT_NO_THROW(make_shear_cells_contact(g, v, params(0.02, 1, 1)));
  try {
    make_shear_cells_contact(g, v, params(0.0, 1, 1));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "contact.shear_cells.shear_modulus_m");
  }
  v.track.running_gear->shoe_pitch_m = 0.9;
  try {
    make_shear_cells_contact(g, v, params(0.02, 1, 1));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "vehicle.track.running_gear.shoe_pitch_m");
  }
}

TEST(ShearCells, VehicleFileRunningGearIsValidated) {
  const std::string base = R"(
name: test
mass_kg: 11343
track:
  contact_length_m: 2.822
  gauge_m: 2.159
  sprocket_radius_m: 0.249
  shoe_width_m: 0.38
  road_wheels:
    count: 5
    positions_m: [-1.334, -0.667, 0.0, 0.667, 1.334]
)";
  const auto load = [](const std::string& text) {
    Vehicle v;
    io::YamlReader::from_string(text, "v.yaml").read(v);
    return v;
  };
  EXPECT_FALSE(load(base).track.running_gear.has_value());  // optional: existing files stay valid
  const Vehicle ok = load(base + "  running_gear:\n    sprocket: rear\n    shoe_pitch_m: 0.154\n    pretension_N: 5000\n");
  ASSERT_TRUE(ok.track.running_gear.has_value());
  EXPECT_EQ(ok.track.running_gear->sprocket, SprocketPosition::Rear);
  const auto expect_field = [&](const std::string& extra, const std::string& field) {
    try {
      load(base + extra);
      ADD_FAILURE() << field;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), "v.yaml");
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  expect_field("  running_gear:\n    shoe_pitch_m: 0.154\n", "track.running_gear.sprocket");
  expect_field("  running_gear:\n    sprocket: middle\n    shoe_pitch_m: 0.154\n", "track.running_gear.sprocket");
  expect_field("  running_gear:\n    sprocket: front\n", "track.running_gear.shoe_pitch_m");
  expect_field("  running_gear:\n    sprocket: front\n    shoe_pitch_m: 0.8\n", "track.running_gear.shoe_pitch_m");
  expect_field("  running_gear:\n    sprocket: front\n    shoe_pitch_m: 0.154\n    pretension_N: -1\n",
               "track.running_gear.pretension_N");
}

// ---------------------------------------------------------------------------------------------------
// On the planar model (dynamics::PlanarModel through dynamics::simulate), the bundled M113.

#include "trackdyn/driveline/prescribed.hpp"
#include "trackdyn/models/planar/simulation.hpp"

namespace {

Vehicle m113() { return load_vehicle(TRACKDYN_EXAMPLES_DIR "/vehicles/m113.yaml"); }
Terrain m113_ground() { return load_terrain(TRACKDYN_EXAMPLES_DIR "/terrain/m113_hard_ground.yaml"); }

dynamics::PlanarVehicle planar(const Vehicle& v, const std::optional<ShearCellsParams>& p, dynamics::Slope slope = {},
                               dynamics::LoadTransfer lt = dynamics::LoadTransfer::QuasiStatic) {
  dynamics::ContactFactory factory;
  if (p) factory = [&v, p](const TrackModuleParams& g) { return make_shear_cells_contact(g, v, *p); };
  return dynamics::make_planar_vehicle(v, m113_ground(), slope, lt, FrictionLaw::LinearSaturated, 0.01, {}, factory);
}

driveline::PrescribedSpeedsDrive belts(driveline::Schedule left, driveline::Schedule right) {
  driveline::PrescribedSpeedsParams p;
  p.left_belt_speed_mps = std::move(left);
  p.right_belt_speed_mps = std::move(right);
  return driveline::PrescribedSpeedsDrive(p, 0.249);
}

driveline::Schedule ramp_to(double v, double t1) {
  driveline::Schedule s;
  s.type = driveline::ScheduleType::Ramp;
  s.t0_s = 0.0;
  s.t1_s = t1;
  s.from = 0.0;
  s.to = v;
  return s;
}

}  // namespace

TEST(ShearCellsPlanar, ParkedOnTwentyDegreeSlopeWithBeltsHeld) {
  const Vehicle v = m113();
  dynamics::Slope slope;
  slope.angle_deg = 20.0;
  const auto drive = belts(driveline::Schedule::constant(0.0), driveline::Schedule::constant(0.0));
  dynamics::SimulationOptions o;
  o.duration_s = 65.0;
  o.output_interval_s = 0.5;
  auto position_at = [&](const dynamics::PlanarVehicle& m, double& x5, double& x65) {
    const auto r = dynamics::simulate(m, drive, o, [&](const dynamics::Sample& s) {
      if (std::abs(s.t - 5.0) < 1e-9) x5 = std::hypot(s.hull.x_m, s.hull.y_m);
    });
    x65 = std::hypot(r.final_hull.x_m, r.final_hull.y_m);
    return r;
  };
  double x5 = -1, x65 = -1;
  const auto r = position_at(planar(v, ShearCellsParams{}, slope), x5, x65);
  ASSERT_EQ(r.status, dynamics::SimStatus::Completed) << r.message;
  std::printf("shear_cells on 20 deg: settled %.4f m by 5 s, moved %.3g m from 5 s to 65 s, %ld steps\n", x5,
              x65 - x5, r.steps);
  EXPECT_LT(std::abs(x65 - x5), 1e-3);
  EXPECT_LT(x5, 0.1);
  double y5 = -1, y65 = -1;
  const auto rm = position_at(planar(v, std::nullopt, slope), y5, y65);
  std::printf("track_module on 20 deg: %.4f m by 5 s, %.3f m by 65 s\n", y5, y65);
  EXPECT_GT(y65 - y5, 0.1);  // the velocity-regularised module creeps
}

// The hull's load-transfer passes share one sweep per track (prepare / evaluate_prepared): the same
// hull evaluation as evaluating the contact in full on every pass (a wrapper without prepare()), and
// evaluate_prepared() for any load equals evaluate(). No heap allocation on either path.
namespace {
class FullEveryPass final : public ContactModel {
 public:
  explicit FullEveryPass(std::shared_ptr<const ContactModel> c) : c_(std::move(c)) {}
  std::string_view name() const override { return c_->name(); }
  const TrackModuleParams& geometry() const override { return c_->geometry(); }
  const VariableList& state_variables() const override { return c_->state_variables(); }
  TrackForces evaluate(const TrackKinematics& k, const TrackLoad& load, std::span<const double> x,
                       std::span<double> dxdt, WheelForce* wheels) const override {
    ++passes;
    return c_->evaluate(k, load, x, dxdt, wheels);
  }
  mutable int passes = 0;

 private:
  std::shared_ptr<const ContactModel> c_;
};
}  // namespace

TEST(ShearCellsPlanar, LoadTransferPassesShareOneSweepPerTrack) {
  const Vehicle v = m113();
  for (auto f : {ShearFormulation::Transport, ShearFormulation::Classic}) {
    ShearCellsParams p;
    p.formulation = f;
    p.cells_across = 3;
    const dynamics::PlanarVehicle shared = planar(v, p);
    dynamics::PlanarVehicle full = shared;
    const auto wrapper = std::make_shared<const FullEveryPass>(shared.contact);
    full.contact = wrapper;
    const std::size_t n = shared.contact->state_size();
    std::vector<double> xl(n), xr(n), dl1(n), dr1(n), dl2(n), dr2(n);
    for (std::size_t q = 0; q < n; ++q) {  // a deformed contact, |s| < 1
      xl[q] = 0.6 * std::sin(0.37 * static_cast<double>(q));
      xr[q] = 0.5 * std::cos(0.23 * static_cast<double>(q));
    }
    dynamics::HullState h;
    h.u_mps = 6.0;
    h.v_mps = -0.3;
    h.yaw_rate_radps = 0.35;
    const driveline::SidePair belts_mps{5.4, 6.9};
    const std::size_t nw = shared.track.wheel_x_m.size();
    std::vector<WheelForce> w1l(nw), w1r(nw), w2l(nw), w2r(nw);
    const long before = g_allocations;
    const auto a = dynamics::evaluate_hull(shared, h, belts_mps, {xl, xr, dl1, dr1}, w1l.data(), w1r.data());
    EXPECT_EQ(g_allocations, before);
    const auto b = dynamics::evaluate_hull(full, h, belts_mps, {xl, xr, dl2, dr2}, w2l.data(), w2r.data());
    EXPECT_GE(wrapper->passes, 6);  // the quasi-static iteration evaluates each track several times
    const double muW = 0.8 * v.mass_kg * kG;
    EXPECT_NEAR(a.ax_mps2, b.ax_mps2, 1e-12);
    EXPECT_NEAR(a.ay_mps2, b.ay_mps2, 1e-12);
    EXPECT_NEAR(a.yaw_acceleration_radps2, b.yaw_acceleration_radps2, 1e-12);
    EXPECT_NEAR(a.left.longitudinal_N, b.left.longitudinal_N, 1e-12 * muW);
    EXPECT_NEAR(a.right.lateral_N, b.right.lateral_N, 1e-12 * muW);
    EXPECT_NEAR(a.right.moment_Nm, b.right.moment_Nm, 1e-12 * muW);
    EXPECT_NEAR(a.load_left_N, b.load_left_N, 1e-12 * muW);
    EXPECT_EQ(a.load_iterations, b.load_iterations);
    for (std::size_t q = 0; q < n; ++q) {
      ASSERT_EQ(dl1[q], dl2[q]);
      ASSERT_EQ(dr1[q], dr2[q]);
    }
    for (std::size_t q = 0; q < nw; ++q) EXPECT_NEAR(w1l[q].normal_N, w2l[q].normal_N, 1e-12 * muW);
    // prepare() once, then several loads.
    const TrackKinematics k{3.0, 0.1, 0.3, 3.2};
    LoadFreePart part;
    std::vector<double> d3(n), d4(n);
    ASSERT_TRUE(shared.contact->prepare(k, xl, d3, part));
    for (const TrackLoad load : {TrackLoad{55000.0, 0.1, 0.0}, TrackLoad{30000.0, -0.2, 4000.0}, TrackLoad{70000.0, 0.3, -2000.0}}) {
      const TrackForces fp = shared.contact->evaluate_prepared(k, load, part);
      const TrackForces fe = shared.contact->evaluate(k, load, xl, d4);
      EXPECT_EQ(fp.longitudinal_N, fe.longitudinal_N);
      EXPECT_EQ(fp.lateral_N, fe.lateral_N);
      EXPECT_EQ(fp.moment_Nm, fe.moment_Nm);
      EXPECT_EQ(fp.wheel_lift_N, fe.wheel_lift_N);
    }
    EXPECT_EQ(d3, d4);
  }
}

TEST(ShearCellsPlanar, M113SteadyTurnAllContactModels) {
  const Vehicle v = m113();
  const double r_s = 0.249, w_in = 1.872, w_out = 12.875;
  const auto drive = belts(ramp_to(w_in * r_s, 2.0), ramp_to(w_out * r_s, 2.0));  // left inner: turning left
  dynamics::SimulationOptions o;
  o.duration_s = 30.0;
  o.output_interval_s = 0.0;
  struct Row {
    std::string name;
    dynamics::SimulationResult r;
  };
  std::vector<Row> rows;
  rows.push_back({"track_module", dynamics::simulate(planar(v, std::nullopt), drive, o)});
  ShearCellsParams p;
  rows.push_back({"shear_cells K=0.02", dynamics::simulate(planar(v, p), drive, o)});
  p.shear_modulus_m = 0.005;
  rows.push_back({"shear_cells K=0.005", dynamics::simulate(planar(v, p), drive, o)});
  p.shear_modulus_m = 0.02;
  p.formulation = ShearFormulation::Classic;
  rows.push_back({"shear_cells classic K=0.02", dynamics::simulate(planar(v, p), drive, o)});
  for (const auto& row : rows) {
    const auto& h = row.r.final_hull;
    const double speed = std::hypot(h.u_mps, h.v_mps);
    std::printf("%-28s %-10s R %.3f m  r %.4f rad/s  V %.3f m/s  steps %ld\n", row.name.c_str(),
                dynamics::to_string(row.r.status), speed / h.yaw_rate_radps, h.yaw_rate_radps, speed, row.r.steps);
    EXPECT_EQ(row.r.status, dynamics::SimStatus::Completed) << row.name << ": " << row.r.message;
  }
}

// Steady turns vs the theoretical (kinematic) turning radius R' = (B/2)(V_o + V_i)/(V_o - V_i), M113 at a
// mean belt speed of 1.5 m/s, K = 5, 20, 50 mm: the directions of the firm-ground trends of Wong & Chiang
// (2001) and of Wong's "Theory of Ground Vehicles" (section "A general theory for skid-steering on firm
// ground"): the actual radius exceeds R' (outer track slips, inner track skids) by a ratio that falls as
// R' grows; the outer sprocket drives and the inner one brakes; the torques fall at large radii, the more
// so the larger K (the lateral shear displacement ~ L^2 / R no longer reaches K, the turning resistance
// falls below its friction limit). The paper's curves themselves could not be retrieved
// (docs/shear_cells.md, sec. 10): these are trends, not values.
TEST(ShearCellsPlanar, SteadyTurnsVsTheoreticalRadiusFollowTheFirmGroundTrends) {
  const Vehicle v = m113();
  const double B = v.track.gauge_m, V = 1.5;
  const std::vector<double> radii = {1.5, 2.0, 3.0, 5.0, 8.0, 12.0, 20.0, 40.0};
  const std::vector<double> moduli = {0.005, 0.02, 0.05};
  dynamics::SimulationOptions o;
  o.duration_s = 40.0;
  o.output_interval_s = 0.0;
  std::vector<std::vector<double>> ratio(moduli.size()), t_in(moduli.size()), t_out(moduli.size());
  for (std::size_t m = 0; m < moduli.size(); ++m) {
    ShearCellsParams p;
    p.shear_modulus_m = moduli[m];
    const auto model = planar(v, p);
    for (double Rt : radii) {
      const auto drive = belts(ramp_to(V * (1 - B / (2 * Rt)), 2.0), ramp_to(V * (1 + B / (2 * Rt)), 2.0));
      const auto r = dynamics::simulate(model, drive, o);
      ASSERT_EQ(r.status, dynamics::SimStatus::Completed) << r.message;
      const auto& h = r.final_hull;
      const std::size_t n = model.contact->state_size();
      const std::span<const double> x(r.final_state);
      std::vector<double> dl(n), dr(n);
      const auto snap = dynamics::evaluate_hull(model, h, {V * (1 - B / (2 * Rt)), V * (1 + B / (2 * Rt))},
                                                {x.subspan(6, n), x.subspan(6 + n, n), dl, dr});
      EXPECT_LT(std::abs(snap.yaw_acceleration_radps2), 1e-4) << "not steady at R' = " << Rt;
      ratio[m].push_back(std::hypot(h.u_mps, h.v_mps) / h.yaw_rate_radps / Rt);
      t_in[m].push_back(snap.left.drive_torque_Nm);
      t_out[m].push_back(snap.right.drive_torque_Nm);
      std::printf("K %.3f m  R' %5.1f m  R/R' %.3f  sprocket torques inner %8.1f  outer %8.1f N m\n", moduli[m], Rt,
                  ratio[m].back(), t_in[m].back(), t_out[m].back());
    }
  }
  for (std::size_t m = 0; m < moduli.size(); ++m)
    for (std::size_t q = 0; q < radii.size(); ++q) {
      EXPECT_GT(ratio[m][q], 1.05) << q;
      EXPECT_LT(ratio[m][q], 1.6) << q;
      EXPECT_LT(t_in[m][q], 0.0);
      EXPECT_GT(t_out[m][q], 0.0);
      if (q == 0) continue;
      EXPECT_LT(ratio[m][q], ratio[m][q - 1] + 1e-3) << "K " << moduli[m] << ", R' " << radii[q];
      if (radii[q] > 3.0) {
        EXPECT_LT(t_out[m][q], t_out[m][q - 1] * (1 + 1e-3)) << "K " << moduli[m] << ", R' " << radii[q];
        EXPECT_GT(t_in[m][q], t_in[m][q - 1] * (1 + 1e-3)) << "K " << moduli[m] << ", R' " << radii[q];
      }
    }
  for (std::size_t q = 0; q < radii.size(); ++q)
    if (radii[q] >= 12.0) {
      EXPECT_GT(t_out[0][q], t_out[1][q]);
      EXPECT_GT(t_out[1][q], t_out[2][q]);
    }
  // The fall with K is a large effect at 40 m, as the lateral shear L^2 / (2 R K) suggests (4 at K = 20 mm).
  EXPECT_LT(t_out[2].back(), 0.6 * t_out[0].back());
}

// ---------------------------------------------------------------------------------------------------
// The bundled scenarios (contact: shear_cells, registry), run through the one integrator layer.

#include "trackdyn/scenarios/registry.hpp"

namespace {

struct ScenarioRun {
  sim::SimulationResult result;
  std::vector<double> final_outputs;
  double max_force_jump_N = 0.0;  // largest change of a track force between 10 ms samples
  std::shared_ptr<const sim::Model> model;
  double output(const std::string& name) const {
    const auto i = find_variable(model->output_variables(), name);
    EXPECT_TRUE(i.has_value()) << name;
    return i ? final_outputs[*i] : std::nan("");
  }
};

ScenarioRun run_scenario(const std::string& name, const std::vector<std::string>& overrides = {}) {
  const auto prepared = analysis::prepare_scenario(TRACKDYN_EXAMPLES_DIR "/scenarios/" + name, overrides);
  ScenarioRun r;
  r.model = prepared.model;
  const VariableList& outs = r.model->output_variables();
  std::vector<std::size_t> forces;
  for (std::size_t i = 0; i < outs.size(); ++i)
    if (outs[i].unit == "N" && outs[i].name.find("force") != std::string::npos) forces.push_back(i);
  std::vector<double> previous;
  r.result = sim::simulate(*r.model, prepared.options(), [&](const sim::Sample& sample) {
    const std::span<const double> y = sample.y;
    // (the planar model reports "not applicable" as NaN for the spin pole at infinity and for the
    // engine torque of a prescribed-speeds drive)
    for (std::size_t i = 0; i < y.size(); ++i)
      if (outs[i].name.find("spin_pole") == std::string::npos && outs[i].name != "engine_torque_Nm") {
        EXPECT_TRUE(std::isfinite(y[i])) << outs[i].name << " at " << sample.t;
      }
    if (!previous.empty())
      for (std::size_t i : forces) r.max_force_jump_N = std::max(r.max_force_jump_N, std::abs(y[i] - previous[i]));
    previous.assign(y.begin(), y.end());
    r.final_outputs = previous;
  });
  return r;
}

}  // namespace

TEST(ShearCellsScenarios, BundledManoeuvresRunSmoothly) {
  const double W = 11343 * kG, muW = 0.8 * W;
  // Ramped inputs: no track force changes by more than a tenth of mu W between 10 ms samples; when
  // braking (belts decelerating at a = 16.7 m/s^2) the friction builds up over the time the contact
  // needs to slide K, sqrt(2 K / a) = 50 ms, so up to a quarter of mu W per sample.
  for (const auto& [name, bound] : std::vector<std::pair<const char*, double>>{
           {"shear_cells_pivot_from_rest.yaml", 0.1},
           {"shear_cells_one_track_held.yaml", 0.1},
           {"shear_cells_start_from_standstill.yaml", 0.1},
           {"shear_cells_braking_to_stop.yaml", 0.25},
           {"shear_cells_lane_change.yaml", 0.1}}) {
    const ScenarioRun r = run_scenario(name);
    EXPECT_EQ(r.result.status, sim::Status::Completed) << name << ": " << r.result.message;
    EXPECT_LT(r.max_force_jump_N, bound * muW) << name;
  }
  // Step inputs (step steer): the transient damping term answers a belt-speed step with a force step
  // (bounded by the friction limit); the runs complete with finite outputs.
  for (const char* name : {"shear_cells_step_steer_5mps.yaml", "shear_cells_step_steer_10mps.yaml",
                           "shear_cells_step_steer_15mps.yaml"}) {
    const ScenarioRun r = run_scenario(name);
    EXPECT_EQ(r.result.status, sim::Status::Completed) << name << ": " << r.result.message;
    EXPECT_LE(r.max_force_jump_N, muW) << name;
  }
  {
    const ScenarioRun r = run_scenario("shear_cells_pivot_from_rest.yaml");
    EXPECT_GT(r.output("yaw_rate_radps"), 0.1);
    EXPECT_LT(std::abs(r.output("speed_mps")), 0.05);
  }
  {
    const ScenarioRun r = run_scenario("shear_cells_braking_to_stop.yaml");
    EXPECT_LT(std::abs(r.output("u_mps")), 1e-3);  // at rest, no creep
    // 1 s at 5 m/s, then the belts slow over 0.3 s: the skid is v^2 / (2 mu g) plus at most the
    // distance the belts still cover while slowing (0.75 m) when friction saturates at once.
    const double x = r.output("x_m"), skid = 5.0 * 5.0 / (2 * 0.8 * kG);
    EXPECT_GT(x, 5.0 + skid - 0.05);
    EXPECT_LT(x, 5.0 + skid + 0.75);
  }
  {
    // Steady yaw rate of the step steer near the kinematic value dV / (B/2) ... less, from track slip.
    const ScenarioRun r = run_scenario("shear_cells_step_steer_10mps.yaml");
    const double kinematic = 2 * 0.32385 / 2.159;
    EXPECT_GT(r.output("yaw_rate_radps"), 0.5 * kinematic);
    EXPECT_LT(r.output("yaw_rate_radps"), kinematic);
  }
}

TEST(ShearCellsScenarios, ParkedOnTwentyDegreesHoldsWhereTheTrackModuleCreeps) {
  const ScenarioRun r = run_scenario("shear_cells_parked_slope_20deg.yaml");
  ASSERT_EQ(r.result.status, sim::Status::Completed) << r.result.message;
  const double settled = std::hypot(r.output("x_m"), r.output("y_m"));
  EXPECT_LT(settled, 0.05);  // took up the load within a few K
  const ScenarioRun m = run_scenario("shear_cells_parked_slope_20deg.yaml", {"contact.model=track_module"});
  EXPECT_GT(std::hypot(m.output("x_m"), m.output("y_m")), 10 * settled);
}

TEST(ShearCellsScenarios, M113SteadyTurnFromEveryContactModel) {
  // Kinematic (no-slip) values of the sprocket speeds: R' = (B/2)(Vo + Vi)/(Vo - Vi), r' = (Vo - Vi)/B.
  const double Vi = 1.872 * 0.249, Vo = 12.875 * 0.249, B = 2.159;
  const double R_kin = 0.5 * B * (Vo + Vi) / (Vo - Vi), r_kin = (Vo - Vi) / B;
  std::printf("| contact model | radius (m) | yaw rate (rad/s) | speed (m/s) |\n|---|---|---|---|\n");
  std::printf("| kinematic (no slip) | %.3f | %.4f | %.3f |\n", R_kin, r_kin, 0.5 * (Vo + Vi));
  for (const auto& [label, overrides] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"track_module", {"contact.model=track_module"}},
           {"bristle", {"contact.model=bristle"}},
           {"shear_cells (K = 0.02 m)", {}},
           {"shear_cells (K = 0.005 m)", {"contact.shear_cells.shear_modulus_m=0.005"}},
           {"shear_cells classic (K = 0.02 m)", {"contact.shear_cells.formulation=classic"}}}) {
    const ScenarioRun r = run_scenario("m113_steady_turn.yaml", overrides);
    ASSERT_EQ(r.result.status, sim::Status::Completed) << label << ": " << r.result.message;
    const double w = r.output("yaw_rate_radps"), V = r.output("speed_mps");
    std::printf("| %s | %.3f | %.4f | %.3f |\n", label.c_str(), V / w, w, V);
    // Skid steering on firm ground: the actual radius exceeds the kinematic one (track slip), the
    // yaw rate is below the kinematic value (Wong & Chiang 2001; seed 001's RMCS method).
    EXPECT_GT(V / w, R_kin) << label;
    EXPECT_LT(w, r_kin) << label;
    EXPECT_GT(w, 0.5 * r_kin) << label;
  }
}

// Cell maps (trackdyn run --cell-maps): the cells' stresses times their areas add up to the track
// forces and moments the model reports at the same state, the pressures to the track loads, and no
// cell exceeds friction; a model without shear cells cannot give maps.
#include "trackdyn/analysis/cell_maps.hpp"

TEST(ShearCellsScenarios, CellMapsSumToTheTrackForces) {
  const auto prep = analysis::prepare_scenario(TRACKDYN_EXAMPLES_DIR "/scenarios/shear_cells_step_steer_10mps.yaml",
                                               {"contact.shear_cells.cells_along=2", "contact.shear_cells.cells_across=3"});
  const auto& planar = dynamics::cell_map_model(*prep.model);
  const auto& cells = dynamic_cast<const ShearCellsContact&>(*planar.vehicle().contact);
  const double area = cells.cell_length_m() * cells.cell_width_m();
  const VariableList& outs = prep.model->output_variables();
  auto out = [&](const std::vector<double>& y, const std::string& name) { return y[*find_variable(outs, name)]; };
  int maps = 0;
  const auto res = sim::simulate(*prep.model, prep.options(), {}, {}, nullptr,
                                 {{0.5, 1.0, 1.3, 4.0}, [&](const sim::Sample& s) {
                                    const auto rows = dynamics::cell_map(planar, s.t, s.x, s.mode);
                                    ASSERT_EQ(rows.size(), 2 * cells.cell_count());
                                    auto data = prep.model->make_data();
                                    std::vector<double> y(outs.size());
                                    prep.model->outputs(s.t, s.x, s.mode, *data, y);
                                    for (int side = 0; side < 2; ++side) {
                                      const std::string name = side ? "right" : "left";
                                      double fx = 0, fy = 0, m = 0, load = 0;
                                      for (const auto& r : rows) {
                                        if (r.track != side) continue;
                                        fx += r.d.stress_x_Pa * area;
                                        fy += r.d.stress_y_Pa * area;
                                        m += (r.d.x_m * r.d.stress_y_Pa - r.d.y_m * r.d.stress_x_Pa) * area;
                                        load += r.d.pressure_Pa * area;
                                        EXPECT_LE(std::hypot(r.d.stress_x_Pa, r.d.stress_y_Pa), 0.8 * r.d.pressure_Pa * (1 + 1e-12) + 1e-9);
                                        EXPECT_GE(r.shoe, 1);
                                        EXPECT_LE(r.shoe, static_cast<int>(cells.shoes()));
                                      }
                                      const double muW = 0.8 * out(y, name + "_load_N");
                                      EXPECT_NEAR(load, out(y, name + "_load_N"), 1e-9 * muW) << s.t;
                                      EXPECT_NEAR(fx, out(y, name + "_force_long_N"), 1e-9 * muW) << name << " at " << s.t;
                                      EXPECT_NEAR(fy, out(y, name + "_force_lat_N"), 1e-9 * muW) << name << " at " << s.t;
                                      EXPECT_NEAR(m, out(y, name + "_moment_Nm"), 1e-9 * muW) << name << " at " << s.t;
                                    }
                                    const std::string csv = dynamics::cell_map_csv(rows);
                                    EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), rows.size() + 1);
                                    ++maps;
                                  }, {}});
  EXPECT_EQ(res.status, sim::Status::Completed);
  EXPECT_EQ(maps, 4);
  const auto other = analysis::prepare_scenario(TRACKDYN_EXAMPLES_DIR "/scenarios/shear_cells_step_steer_10mps.yaml",
                                                {"contact.model=track_module"});
  EXPECT_THROW(dynamics::cell_map_model(*other.model), ConfigError);
}
