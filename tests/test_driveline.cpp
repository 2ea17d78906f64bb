// Driveline layer: schedules, prescribed speeds/torques, the Cletrac controlled differential
// (seed 000 Appendix A), events and YAML configuration. docs/driveline.md.
#include <gtest/gtest.h>

#include <stdexcept>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "trackdyn/core/error.hpp"
#include "trackdyn/driveline/drive.hpp"
#include "trackdyn/io/yaml.hpp"

using namespace trackdyn;
using namespace trackdyn::driveline;

namespace {

// Table 6.1 of seed 000 (Gerbert & Olsson) with constant engine and brake torques.
CletracParams table61(double engine_Nm, double brake_Nm, BrakeLaw law = BrakeLaw::LockEvent,
                      TurnSide turn = TurnSide::Left) {
  CletracParams p;
  p.turn = turn;
  p.carrier_inertia_kgm2 = 70.0;
  p.brake_inertia_kgm2 = 0.7;
  p.planetary_ratio = 0.2;
  p.engine_side_ratio = 2.5;
  p.track_side_ratio = 3.2;
  p.drive_wheel_radius_m = 0.275;
  p.engine_torque_Nm = Schedule::constant(engine_Nm);
  p.brake_torque_Nm = Schedule::constant(brake_Nm);
  p.brake_law = law;
  return p;
}

// Expects `f` to throw a ConfigError whose field is `field` and whose message contains `words`.
template <class F>
void expect_config_error(F&& f, const std::string& field, const std::string& words) {
  try {
    f();
    ADD_FAILURE() << "no ConfigError for field " << field;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

const CletracParams& cletrac_of(const DriveConfig& c) {
  const auto* p = c.as<CletracParams>();
  if (!p) throw std::runtime_error("not a cletrac drive: " + c.type.token);
  return *p;
}

DriveConfig config_from(const std::string& text) {
  DriveConfig c;
  io::YamlReader::from_string(text, "drive.yaml").read(c);
  return c;
}

Schedule schedule_from(const std::string& text) {
  Schedule s;
  io::YamlReader::from_string(text, "schedule.yaml").read(s);
  return s;
}

double rel_err(double a, double b, double scale) { return std::abs(a - b) / std::max(scale, 1e-300); }

// A minimal fixed-step RK4 integrator with event location (bisection on the step fraction) and
// breakpoints, following the call sequence documented in drive_model.hpp. `forces(t, belt)` gives the
// track forces from the belt speeds. `on_step` sees every accepted state (after events are applied).
struct MiniIntegrator {
  const DriveModel& m;
  std::function<SidePair(double, SidePair)> forces;
  std::vector<std::string> events;
  std::vector<double> event_times;

  SidePair force_at(double t, const DriveState& s) const { return forces(t, m.belt_speeds(t, s)); }

  DriveState rk4(double t, const DriveState& s, double h) const {
    const std::size_t n = s.x.size();
    auto f = [&](double tt, const std::vector<double>& x) {
      std::vector<double> d(n);
      const DriveState ss{x, s.mode};
      m.derivatives(tt, ss, force_at(tt, ss), d);
      return d;
    };
    auto axpy = [&](const std::vector<double>& x, const std::vector<double>& k, double a) {
      std::vector<double> y(n);
      for (std::size_t i = 0; i < n; ++i) y[i] = x[i] + a * k[i];
      return y;
    };
    const auto k1 = f(t, s.x);
    const auto k2 = f(t + h / 2, axpy(s.x, k1, h / 2));
    const auto k3 = f(t + h / 2, axpy(s.x, k2, h / 2));
    const auto k4 = f(t + h, axpy(s.x, k3, h));
    DriveState out{s.x, s.mode};
    for (std::size_t i = 0; i < n; ++i) out.x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    return out;
  }

  std::vector<double> g(double t, const DriveState& s) const {
    std::vector<double> v(m.event_count());
    m.event_functions(t, s, force_at(t, s), v);
    return v;
  }

  void run(double t0, double t1, double h, DriveState& s, const std::function<void(double, const DriveState&)>& on_step) {
    double t = t0;
    if (auto ch = m.resolve_mode(t, s, force_at(t, s)); ch.changed) events.emplace_back(ch.what), event_times.push_back(t);
    on_step(t, s);
    const auto bps = m.breakpoints();
    while (t < t1 - 1e-12) {
      double t_end = std::min(t + h, t1);
      for (double b : bps)
        if (b > t + 1e-12 && b < t_end) t_end = b;
      const auto g0 = g(t, s);
      DriveState s1 = rk4(t, s, t_end - t);
      const auto g1 = g(t_end, s1);
      int fired = -1;
      for (std::size_t k = 0; k < g0.size(); ++k)
        if (g0[k] > 0.0 && g1[k] <= 0.0) fired = static_cast<int>(k);
      if (fired >= 0) {
        double a = 0.0, b = 1.0;  // bracket on the step fraction; b is always at/after the crossing
        for (int it = 0; it < 80; ++it) {
          const double mid = 0.5 * (a + b);
          const DriveState sm = rk4(t, s, mid * (t_end - t));
          (g(t + mid * (t_end - t), sm)[static_cast<std::size_t>(fired)] > 0.0 ? a : b) = mid;
        }
        t_end = t + b * (t_end - t);
        s1 = rk4(t, s, t_end - t);
        const auto ch = m.handle_event(static_cast<std::size_t>(fired), t_end, s1, force_at(t_end, s1));
        if (ch.changed) events.emplace_back(ch.what), event_times.push_back(t_end);
      }
      t = t_end;
      s = s1;
      if (auto ch = m.resolve_mode(t, s, force_at(t, s)); ch.changed) events.emplace_back(ch.what), event_times.push_back(t);
      on_step(t, s);
    }
  }
};

}  // namespace

// ================================ schedules ================================

TEST(DrivelineSchedule, ConstantStepAndRampValues) {
  const auto c = Schedule::constant(3.5);
  EXPECT_EQ(c.value(-1e9), 3.5);
  EXPECT_EQ(c.value(7.0), 3.5);
  EXPECT_TRUE(c.breakpoints().empty());

  const auto s = Schedule::step(2.0, 10.0, -4.0);
  EXPECT_EQ(s.value(1.999999), 10.0);
  EXPECT_EQ(s.value(2.0), -4.0);  // right-continuous: the new value holds from t0 on
  EXPECT_EQ(s.value(50.0), -4.0);
  EXPECT_EQ(s.breakpoints(), std::vector<double>{2.0});
  EXPECT_EQ(s.min_value(), -4.0);
  EXPECT_EQ(s.max_value(), 10.0);

  const auto r = Schedule::ramp(1.0, 3.0, 2.0, 6.0);
  EXPECT_EQ(r.value(0.0), 2.0);
  EXPECT_EQ(r.value(1.0), 2.0);
  EXPECT_DOUBLE_EQ(r.value(1.5), 3.0);
  EXPECT_DOUBLE_EQ(r.value(2.0), 4.0);
  EXPECT_EQ(r.value(3.0), 6.0);
  EXPECT_EQ(r.value(9.0), 6.0);
  EXPECT_EQ(r.breakpoints(), (std::vector<double>{1.0, 3.0}));
}

TEST(DrivelineSchedule, TableInterpolatesLinearlyAndHoldsOutside) {
  const auto tab = Schedule::table({0.0, 1.0, 3.0, 4.0}, {0.0, 10.0, 10.0, -2.0});
  EXPECT_EQ(tab.value(-5.0), 0.0);
  EXPECT_EQ(tab.value(0.0), 0.0);
  EXPECT_DOUBLE_EQ(tab.value(0.25), 2.5);
  EXPECT_EQ(tab.value(1.0), 10.0);
  EXPECT_EQ(tab.value(2.0), 10.0);
  EXPECT_DOUBLE_EQ(tab.value(3.5), 4.0);
  EXPECT_EQ(tab.value(4.0), -2.0);
  EXPECT_EQ(tab.value(100.0), -2.0);
  EXPECT_EQ(tab.breakpoints(), (std::vector<double>{0.0, 1.0, 3.0, 4.0}));
  EXPECT_EQ(tab.min_value(), -2.0);
  EXPECT_EQ(tab.max_value(), 10.0);
  // Exactly at every knot the value is the tabulated one.
  for (std::size_t i = 0; i < tab.t_s.size(); ++i) EXPECT_EQ(tab.value(tab.t_s[i]), tab.values[i]);

  const auto one = Schedule::table({2.0}, {7.0});  // one point = a constant
  EXPECT_EQ(one.value(-1.0), 7.0);
  EXPECT_EQ(one.value(2.0), 7.0);
  EXPECT_EQ(one.value(5.0), 7.0);

  EXPECT_EQ(merge_breakpoints({3.0, 1.0}, {1.0, 2.0}), (std::vector<double>{1.0, 2.0, 3.0}));
}

TEST(DrivelineSchedule, TableTimesMustIncreaseStrictly) {
  expect_config_error([] { Schedule::table({0.0, 1.0, 1.0}, {1.0, 2.0, 3.0}); }, "t_s[2]", "strictly increasing");
  expect_config_error([] { Schedule::table({0.0, 2.0, 1.0}, {1.0, 2.0, 3.0}); }, "t_s[2]", "strictly increasing");
  // From YAML the path includes the enclosing groups.
  expect_config_error(
      [] {
        config_from(R"(
type: prescribed_speeds
prescribed_speeds:
  left_belt_speed_mps: {type: table, t_s: [0, 1, 0.5], values: [1, 2, 3]}
  right_belt_speed_mps: {type: constant, value: 1}
)");
      },
      "prescribed_speeds.left_belt_speed_mps.t_s[2]", "strictly increasing");
}

TEST(DrivelineSchedule, TableSizeEmptyAndNaNAreRejected) {
  expect_config_error([] { Schedule::table({0.0, 1.0}, {1.0}); }, "values", "expected 2 values");
  expect_config_error([] { Schedule::table({}, {}); }, "t_s", "at least one point");
  expect_config_error([] { Schedule::table({0.0, std::nan(""), 2.0}, {1.0, 2.0, 3.0}); }, "t_s[1]", "finite");
  expect_config_error([] { Schedule::table({0.0, 1.0}, {1.0, std::nan("")}); }, "values[1]", "finite");
  expect_config_error([] { Schedule::constant(std::nan("")); }, "value", "finite");
  // The in-memory validator reports the same paths.
  Schedule bad;
  bad.type = ScheduleType::Table;
  bad.t_s = {0.0, 1.0};
  bad.values = {1.0, std::nan("")};
  expect_config_error([&] { schema::validate(bad); }, "values[1]", "finite");
}

TEST(DrivelineSchedule, FieldsMustMatchTheType) {
  expect_config_error([] { schedule_from("type: step\nt0_s: 1\nbefore: 0\n"); }, "after", "missing");
  expect_config_error([] { schedule_from("type: constant\nvalue: 1\nt_s: [0, 1]\n"); }, "t_s", "not used");
  expect_config_error([] { schedule_from("type: constant\nvalue: 1\nafter: 3\n"); }, "after", "not used");
  expect_config_error([] { schedule_from("type: ramp\nt0_s: 2\nt1_s: 2\nfrom: 0\nto: 1\n"); }, "t1_s", "> t0_s");
  expect_config_error([] { schedule_from("value: 1\n"); }, "type", "missing required");
  expect_config_error([] { schedule_from("type: sine\nvalue: 1\n"); }, "type", "expected one of");
  expect_config_error([] { schedule_from("type: constant\nvalue: 1\nvalu: 1\n"); }, "valu", "unknown field");
  const auto s = schedule_from("type: ramp\nt0_s: 0\nt1_s: 2\nfrom: 1\nto: 5\n");
  EXPECT_DOUBLE_EQ(s.value(1.0), 3.0);
}

// ================================ Cletrac ================================

TEST(DrivelineCletrac, MeanBeltSpeedIsTheCarrierSpeedAndDifferentialHolds) {
  const CletracDrive d(table61(0.0, 0.0));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> w(-60.0, 60.0);
  for (int i = 0; i < 200; ++i) {
    const std::vector<double> x{w(rng), w(rng)};
    const auto k = d.kinematics(x);
    const SidePair v = d.belt_speeds(0.0, {x, 0});
    const double scale = std::abs(x[0]) + std::abs(x[1]);
    // mean belt speed = r wc / Ut (A.17, A.19)
    EXPECT_LE(rel_err(0.5 * (v.left + v.right), 0.275 * x[0] / 3.2, 0.275 * scale / 3.2), 1e-14);
    EXPECT_LE(rel_err(k.inner_shaft_radps + k.outer_shaft_radps, 2.0 * x[0], scale), 1e-14);
    // planetary (A.18): w2 - wc = Up (wb - wc)
    EXPECT_LE(rel_err(k.inner_shaft_radps - x[0], 0.2 * (x[1] - x[0]), scale), 1e-14);
    EXPECT_DOUBLE_EQ(k.engine_radps, 2.5 * x[0]);
    EXPECT_DOUBLE_EQ(v.left, 0.275 * k.inner_wheel_radps);  // left turn: left = inner
    EXPECT_DOUBLE_EQ(v.right, 0.275 * k.outer_wheel_radps);
  }
}

TEST(DrivelineCletrac, SpeedRatioIsOneStraightAndOnePointFiveLocked) {
  const CletracDrive d(table61(0.0, 0.0));
  EXPECT_DOUBLE_EQ(d.locked_speed_ratio(), 1.5);
  EXPECT_DOUBLE_EQ(d.kinematics(std::vector<double>{46.0, 0.0}).speed_ratio, 1.5);   // A.21
  EXPECT_DOUBLE_EQ(d.kinematics(std::vector<double>{46.0, 46.0}).speed_ratio, 1.0);  // A.16
  // A.20 for a drum in between
  const double wc = 40.0, wb = 13.0, up = 0.2;
  const double expected = (1 + up * (1 - wb / wc)) / (1 - up * (1 - wb / wc));
  EXPECT_NEAR(d.kinematics(std::vector<double>{wc, wb}).speed_ratio, expected, 1e-14);
  // Straight running initial state: both belts at v0, drum with the carrier.
  const DriveState s = d.initial_state(4.0);
  EXPECT_DOUBLE_EQ(s.x[0], 4.0 * 3.2 / 0.275);
  EXPECT_DOUBLE_EQ(s.x[1], s.x[0]);
  const SidePair v = d.belt_speeds(0.0, s);
  EXPECT_DOUBLE_EQ(v.left, 4.0);
  EXPECT_DOUBLE_EQ(v.right, 4.0);
  EXPECT_EQ(s.mode, static_cast<int>(CletracMode::SlipForward));
}

TEST(DrivelineCletrac, RightTurnBrakesTheRightTrack) {
  const CletracDrive left(table61(100.0, 50.0, BrakeLaw::LockEvent, TurnSide::Left));
  const CletracDrive right(table61(100.0, 50.0, BrakeLaw::LockEvent, TurnSide::Right));
  const std::vector<double> x{40.0, 10.0};
  const SidePair vl = left.belt_speeds(0.0, {x, 0}), vr = right.belt_speeds(0.0, {x, 0});
  EXPECT_LT(vl.left, vl.right);  // left turn: left (braked) belt slower
  EXPECT_EQ(vr.left, vl.right);  // mirror image
  EXPECT_EQ(vr.right, vl.left);
  // Mirrored forces give the same derivatives.
  std::vector<double> dl(2), dr(2);
  left.derivatives(0.0, {x, 0}, {-3000.0, 5000.0}, dl);
  right.derivatives(0.0, {x, 0}, {5000.0, -3000.0}, dr);
  EXPECT_EQ(dl, dr);
  EXPECT_EQ(left.lock_torque_Nm(0.0, {-3000.0, 5000.0}), right.lock_torque_Nm(0.0, {5000.0, -3000.0}));
}

TEST(DrivelineCletrac, DynamicEquationsMatchA28A29) {
  // Mu + Mi = Ut (Um Mm - Mb - Jc dwc/dt) and Mu - Mi = (Ut/Up)(Mb + Jb (dwb/dt - dwc/dt)), seed 000 A.28/A.29.
  const double Mm = 180.0, Mb = 260.0, Fi = -4000.0, Fo = 7000.0, r = 0.275;
  const CletracDrive d(table61(Mm, Mb));
  const std::vector<double> x{40.0, 12.0};
  std::vector<double> dx(2);
  d.derivatives(0.0, {x, static_cast<int>(CletracMode::SlipForward)}, {Fi, Fo}, dx);
  const double Mi = Fi * r, Mu = Fo * r;
  EXPECT_NEAR(Mu + Mi, 3.2 * (2.5 * Mm - Mb - 70.0 * dx[0]), 1e-9);
  EXPECT_NEAR(Mu - Mi, 3.2 / 0.2 * (Mb + 0.7 * (dx[1] - dx[0])), 1e-9);
  // Slipping backwards the brake torque changes sign.
  d.derivatives(0.0, {std::vector<double>{40.0, -12.0}, static_cast<int>(CletracMode::SlipBackward)}, {Fi, Fo}, dx);
  EXPECT_NEAR(Mu + Mi, 3.2 * (2.5 * Mm + Mb - 70.0 * dx[0]), 1e-9);
  EXPECT_NEAR(Mu - Mi, 3.2 / 0.2 * (-Mb + 0.7 * (dx[1] - dx[0])), 1e-9);
}

TEST(DrivelineCletrac, PowerBalanceForRandomStatesAndLoads) {
  // Mc wc = Mb wb + Mu wu + Mi wi + dE/dt with E = Jc wc^2/2 + Jb (wb - wc)^2/2, Mc = Um Mm.
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> w(-60.0, 60.0), F(-2.0e4, 2.0e4), Mm(-400.0, 600.0), Mb(0.0, 900.0),
      kb(0.5, 2.0);
  const double Jc = 70.0, Jb = 0.7;
  int cases = 0;
  for (int i = 0; i < 400; ++i) {
    const BrakeLaw law = i % 4 == 3 ? BrakeLaw::Regularised : BrakeLaw::LockEvent;
    auto p = table61(Mm(rng), Mb(rng), law, i % 2 ? TurnSide::Right : TurnSide::Left);
    p.brake_factor = kb(rng);
    const CletracDrive d(p);
    std::vector<double> x{w(rng), w(rng)};
    int mode = static_cast<int>(CletracMode::Regularised);
    if (law == BrakeLaw::LockEvent) {
      if (i % 4 == 2) x[1] = 0.0, mode = static_cast<int>(CletracMode::Locked);
      else mode = static_cast<int>(x[1] > 0 ? CletracMode::SlipForward : CletracMode::SlipBackward);
    }
    const SidePair f{F(rng), F(rng)};
    std::vector<double> dx(2);
    d.derivatives(0.0, {x, mode}, f, dx);
    const SidePair v = d.belt_speeds(0.0, {x, mode});
    const auto o = d.outputs(0.0, {x, mode}, f);
    // the brake torque, computed here independently of the model
    const double cap = p.brake_factor * p.brake_torque_Nm.value(0.0);
    double brake = 0.0;
    if (law == BrakeLaw::Regularised) brake = cap * x[1] / std::sqrt(x[1] * x[1] + 0.01);
    else if (mode != static_cast<int>(CletracMode::Locked)) brake = x[1] > 0 ? cap : -cap;
    if (mode != static_cast<int>(CletracMode::Locked)) {
      EXPECT_NEAR(o.brake_torque_Nm, brake, 1e-12 * cap);
    }
    const double source = 2.5 * p.engine_torque_Nm.value(0.0) * x[0];
    const double brake_power = brake * x[1];
    const double track_power = f.left * v.left + f.right * v.right;  // Mi wi + Mu wu
    const double dE = Jc * x[0] * dx[0] + Jb * (x[1] - x[0]) * (dx[1] - dx[0]);
    const double scale = std::abs(source) + std::abs(brake_power) + std::abs(track_power) + std::abs(dE);
    EXPECT_LE(rel_err(source, brake_power + track_power + dE, scale), 1e-12) << "case " << i;
    // The model's own diagnostics satisfy the same balance.
    EXPECT_LE(rel_err(o.source_power_W, o.dissipated_power_W + o.track_power_W + dE, scale), 1e-12) << "case " << i;
    EXPECT_GE(o.dissipated_power_W, 0.0);
    EXPECT_DOUBLE_EQ(o.kinetic_energy_J, 0.5 * Jc * x[0] * x[0] + 0.5 * Jb * (x[1] - x[0]) * (x[1] - x[0]));
    ++cases;
  }
  EXPECT_EQ(cases, 400);
}

TEST(DrivelineCletrac, StationaryTorquesAreAnEquilibriumOfTheDynamicEquations) {
  const CletracDrive probe(table61(0.0, 0.0));
  // Hand check: Fi = -2000 N, Fo = 6000 N, r = 0.275 -> Mi = -550, Mu = 1650 N m;
  // Mbs = 0.2/3.2 * 2200 = 137.5 N m; Um Mm = 137.5 + 1100/3.2 = 481.25 N m; Mm = 192.5 N m.
  const auto st = probe.stationary_torques(-2000.0, 6000.0);
  EXPECT_DOUBLE_EQ(st.inner_wheel_torque_Nm, -550.0);
  EXPECT_DOUBLE_EQ(st.outer_wheel_torque_Nm, 1650.0);
  EXPECT_DOUBLE_EQ(st.brake_torque_Nm, 137.5);
  EXPECT_DOUBLE_EQ(st.carrier_torque_Nm, 481.25);
  EXPECT_DOUBLE_EQ(st.engine_torque_Nm, 192.5);

  std::mt19937 rng(3);
  std::uniform_real_distribution<double> F(-1.5e4, 1.5e4);
  for (int i = 0; i < 100; ++i) {
    const double Fi = F(rng), Fo = F(rng);
    const auto s = probe.stationary_torques(Fi, Fo);
    // With Mm = stationary and a brake able to carry Mbs, the locked dynamics are at rest ...
    const CletracDrive d(table61(s.engine_torque_Nm, std::abs(s.brake_torque_Nm) + 1.0));
    const std::vector<double> x{40.0, 0.0};
    std::vector<double> dx(2);
    d.derivatives(0.0, {x, static_cast<int>(CletracMode::Locked)}, {Fi, Fo}, dx);
    const double scale = std::abs(s.carrier_torque_Nm) + std::abs(s.brake_torque_Nm) + 1.0;
    EXPECT_LE(std::abs(dx[0]) * 70.0 / scale, 1e-13);
    EXPECT_EQ(dx[1], 0.0);
    // ... the lock carries exactly Mbs ...
    EXPECT_LE(std::abs(d.lock_torque_Nm(0.0, {Fi, Fo}) - s.brake_torque_Nm) / scale, 1e-13);
    // ... and a slipping brake of exactly Mbs with the drum at rest gives the same zero rates (A.25/A.26).
    if (s.brake_torque_Nm > 0.0) {
      const CletracDrive e(table61(s.engine_torque_Nm, s.brake_torque_Nm));
      e.derivatives(0.0, {x, static_cast<int>(CletracMode::SlipForward)}, {Fi, Fo}, dx);
      EXPECT_LE(std::abs(dx[0]) * 70.0 / scale, 1e-13);
      EXPECT_LE(std::abs(dx[1]) * 0.7 / scale, 1e-13);
    }
  }
}

TEST(DrivelineCletrac, LockEventAndContinuityAtTheSwitch) {
  const SidePair f{-3000.0, 6000.0};
  const CletracDrive probe(table61(150.0, 0.0));
  const double lock = probe.lock_torque_Nm(0.0, f);
  ASSERT_GT(lock, 0.0);
  // Brake capacity exactly equal to the lock torque: at wb = 0 the slipping and the locked dynamics
  // coincide (the locked equation is the limit of the slipping ones).
  const CletracDrive d(table61(150.0, lock));
  const std::vector<double> at_rest{42.0, 0.0};
  std::vector<double> slip(2), locked(2);
  d.derivatives(0.0, {at_rest, static_cast<int>(CletracMode::SlipForward)}, f, slip);
  d.derivatives(0.0, {at_rest, static_cast<int>(CletracMode::Locked)}, f, locked);
  EXPECT_NEAR(slip[0], locked[0], 1e-12 * std::abs(locked[0]) + 1e-13);
  EXPECT_NEAR(slip[1], 0.0, 1e-11);
  // In general dwb/dt = (Jc + Jb)/(Jc Jb) (Mb,lock - Mb) while slipping.
  const CletracDrive weak(table61(150.0, 0.5 * lock));
  weak.derivatives(0.0, {at_rest, static_cast<int>(CletracMode::SlipForward)}, f, slip);
  EXPECT_NEAR(slip[1], (70.7 / (70.0 * 0.7)) * (lock - 0.5 * lock), 1e-9);

  // A stronger brake: the drum decelerates, event function g = wb falls through zero.
  const CletracDrive strong(table61(150.0, 2.0 * lock));
  ASSERT_EQ(strong.event_count(), 1u);
  DriveState s{{42.0, 1e-6}, static_cast<int>(CletracMode::SlipForward)};
  std::vector<double> g(1);
  strong.event_functions(0.0, s, f, g);
  EXPECT_DOUBLE_EQ(g[0], 1e-6);
  const SidePair v_before = strong.belt_speeds(0.0, s);
  s.x[1] = -1e-12;  // the located crossing, just after
  const auto ch = strong.handle_event(0, 0.0, s, f);
  EXPECT_TRUE(ch.changed);
  EXPECT_EQ(ch.what, "brake locked");
  EXPECT_EQ(s.mode, static_cast<int>(CletracMode::Locked));
  EXPECT_EQ(s.x[1], 0.0);    // projected to exactly zero
  EXPECT_EQ(s.x[0], 42.0);   // carrier speed continuous
  const SidePair v_after = strong.belt_speeds(0.0, s);
  EXPECT_NEAR(v_after.left, v_before.left, 1e-5);  // no speed jump (only the 1e-6 rad/s drum projection)
  EXPECT_NEAR(v_after.right, v_before.right, 1e-5);
  EXPECT_DOUBLE_EQ(strong.kinematics(s.x).speed_ratio, 1.5);
  // Locked: the event function is the spare capacity.
  strong.event_functions(0.0, s, f, g);
  EXPECT_DOUBLE_EQ(g[0], 2.0 * lock - std::abs(lock));
  EXPECT_FALSE(strong.resolve_mode(0.0, s, f).changed);  // idempotent
}

TEST(DrivelineCletrac, TooWeakABrakeLetsTheDrumReverse) {
  // With Mu < Mi the net torque pushes the drum backwards (negative lock torque).
  const SidePair g_force{6000.0, -3000.0};
  const CletracDrive probe(table61(0.0, 0.0));
  const double lock = probe.lock_torque_Nm(0.0, g_force);
  ASSERT_LT(lock, 0.0);
  const CletracDrive d(table61(0.0, 0.5 * std::abs(lock)));
  DriveState s{{42.0, -1e-12}, static_cast<int>(CletracMode::SlipForward)};
  const auto ch = d.handle_event(0, 0.0, s, g_force);
  EXPECT_TRUE(ch.changed);
  EXPECT_EQ(ch.what, "drum reversed");
  EXPECT_EQ(s.mode, static_cast<int>(CletracMode::SlipBackward));
  std::vector<double> dx(2);
  d.derivatives(0.0, s, g_force, dx);
  EXPECT_LT(dx[1], 0.0);  // and it does keep turning backwards
}

TEST(DrivelineCletrac, LockReleasesWhenTheLoadExceedsTheBrake) {
  const CletracDrive d(table61(150.0, 200.0));
  DriveState s{{42.0, 0.0}, static_cast<int>(CletracMode::Locked)};
  std::vector<double> g(1);
  const SidePair small{-1000.0, 2000.0}, large{-12000.0, 15000.0};
  ASSERT_LT(std::abs(d.lock_torque_Nm(0.0, small)), 200.0);
  ASSERT_GT(d.lock_torque_Nm(0.0, large), 200.0);
  d.event_functions(0.0, s, small, g);
  EXPECT_GT(g[0], 0.0);
  d.event_functions(0.0, s, large, g);
  EXPECT_LT(g[0], 0.0);
  EXPECT_FALSE(d.handle_event(0, 0.0, s, small).changed);
  const auto ch = d.handle_event(0, 0.0, s, large);
  EXPECT_TRUE(ch.changed);
  EXPECT_EQ(ch.what, "brake released");
  EXPECT_EQ(s.mode, static_cast<int>(CletracMode::SlipForward));  // pushed forwards
  std::vector<double> dx(2);
  d.derivatives(0.0, s, large, dx);
  EXPECT_GT(dx[1], 0.0);
  EXPECT_FALSE(d.resolve_mode(0.0, s, large).changed);  // consistent: slipping drum at rest, overloaded

  // A brake schedule that lets go at t = 2 s: resolve_mode at the breakpoint releases the lock.
  auto p = table61(150.0, 0.0);
  p.brake_torque_Nm = Schedule::step(2.0, 500.0, 0.0);
  const CletracDrive e(p);
  EXPECT_EQ(e.breakpoints(), std::vector<double>{2.0});
  DriveState locked{{42.0, 0.0}, static_cast<int>(CletracMode::Locked)};
  EXPECT_FALSE(e.resolve_mode(1.0, locked, small).changed);
  EXPECT_TRUE(e.resolve_mode(2.0, locked, small).changed);
  EXPECT_NE(locked.mode, static_cast<int>(CletracMode::Locked));
}

TEST(DrivelineCletrac, ResolveModeAtRestLocksAStrongBrake) {
  const CletracDrive d(table61(100.0, 500.0));
  DriveState s = d.initial_state(0.0);
  const auto ch = d.resolve_mode(0.0, s, {0.0, 0.0});
  EXPECT_TRUE(ch.changed);
  EXPECT_EQ(s.mode, static_cast<int>(CletracMode::Locked));
  // a turning drum always takes the mode of its direction
  DriveState t{{10.0, -3.0}, static_cast<int>(CletracMode::SlipForward)};
  EXPECT_TRUE(d.resolve_mode(0.0, t, {0.0, 0.0}).changed);
  EXPECT_EQ(t.mode, static_cast<int>(CletracMode::SlipBackward));
  EXPECT_EQ(t.x[1], -3.0);
}

TEST(DrivelineCletrac, TransientThroughTheLockIsContinuous) {
  // Straight running at 4 m/s, engine holding a mild load, brake applied at t = 0.1 s.
  auto p = table61(60.0, 0.0);
  p.brake_torque_Nm = Schedule::step(0.1, 0.0, 300.0);
  const CletracDrive d(p);
  const double c = 400.0;  // track load F = c v (N s/m)
  MiniIntegrator integ{d, [c](double, SidePair v) { return SidePair{c * v.left, c * v.right}; }, {}, {}};
  DriveState s = d.initial_state(4.0);
  std::vector<double> ts, wc, ratio;
  std::vector<int> modes;
  integ.run(0.0, 3.0, 1e-3, s, [&](double t, const DriveState& st) {
    ts.push_back(t);
    wc.push_back(st.x[0]);
    ratio.push_back(d.kinematics(st.x).speed_ratio);
    modes.push_back(st.mode);
  });
  ASSERT_EQ(integ.events.size(), 1u);
  EXPECT_EQ(integ.events[0], "brake locked");
  const double t_lock = integ.event_times[0];
  EXPECT_GT(t_lock, 0.1);
  EXPECT_LT(t_lock, 3.0);
  EXPECT_EQ(s.mode, static_cast<int>(CletracMode::Locked));
  EXPECT_DOUBLE_EQ(d.kinematics(s.x).speed_ratio, 1.5);
  // carrier speed continuous: no jump larger than one step's worth of acceleration
  for (std::size_t i = 1; i < wc.size(); ++i) EXPECT_LT(std::abs(wc[i] - wc[i - 1]), 0.05) << "t = " << ts[i];
  // the speed ratio rises monotonically from 1 to 1.5 and stays there
  for (std::size_t i = 1; i < ratio.size(); ++i) EXPECT_GE(ratio[i], ratio[i - 1] - 1e-12);
  EXPECT_EQ(ratio.front(), 1.0);
}

TEST(DrivelineCletrac, EnergyNeverIncreasesWithTheEngineOffAndTheBrakeOn) {
  for (const BrakeLaw law : {BrakeLaw::LockEvent, BrakeLaw::Regularised}) {
    auto p = table61(0.0, 50.0, law);
    const CletracDrive d(p);
    const double c = 500.0;  // dissipative track load, F v >= 0
    MiniIntegrator integ{d, [c](double, SidePair v) { return SidePair{c * v.left, c * v.right}; }, {}, {}};
    DriveState s = d.initial_state(4.0);
    double e_prev = d.outputs(0.0, s, integ.force_at(0.0, s)).kinetic_energy_J;
    const double e0 = e_prev;
    int increases = 0;
    integ.run(0.0, 4.0, law == BrakeLaw::Regularised ? 2e-4 : 1e-3, s, [&](double t, const DriveState& st) {
      const auto o = d.outputs(t, st, integ.force_at(t, st));
      if (o.kinetic_energy_J > e_prev * (1.0 + 1e-12)) ++increases;
      EXPECT_GE(o.dissipated_power_W, 0.0);
      EXPECT_GE(o.track_power_W, 0.0);
      e_prev = o.kinetic_energy_J;
    });
    EXPECT_EQ(increases, 0) << (law == BrakeLaw::LockEvent ? "lock_event" : "regularised");
    EXPECT_LT(e_prev, 0.7 * e0);
    if (law == BrakeLaw::LockEvent) {
      ASSERT_EQ(integ.events.size(), 1u);
      EXPECT_EQ(integ.events[0], "brake locked");
      EXPECT_EQ(s.x[1], 0.0);
    } else {
      EXPECT_TRUE(integ.events.empty());
      EXPECT_EQ(d.event_count(), 0u);
    }
  }
}

TEST(DrivelineCletrac, MisuseThrows) {
  const CletracDrive d(table61(0.0, 0.0));
  std::vector<double> dx(2);
  expect_config_error([&] { d.derivatives(0.0, {std::vector<double>{1.0}, 0}, {}, dx); }, "drive state", "expected 2");
  std::vector<double> small(1);
  expect_config_error([&] { d.derivatives(0.0, {std::vector<double>{1.0, 1.0}, 0}, {}, small); },
                      "drive state derivative", "expected 2");
  expect_config_error([&] { d.derivatives(0.0, {std::vector<double>{1.0, 1.0}, 9}, {}, dx); }, "drive mode", "invalid");
  DriveState s = d.initial_state(1.0);
  expect_config_error([&] { d.handle_event(1, 0.0, s, {}); }, "event", "index 1");
  auto p = table61(0.0, 0.0);
  p.drive_wheel_radius_m.reset();
  expect_config_error([&] { CletracDrive e(p); }, "drive_wheel_radius_m", "missing");
  EXPECT_EQ(CletracDrive(p, 0.3).radius_m(), 0.3);
  p.planetary_ratio = 1.0;
  expect_config_error([&] { CletracDrive e(p, 0.3); }, "planetary_ratio", "(0, 1)");
}

// ================================ prescribed drives ================================

TEST(DrivelinePrescribed, SpeedsFollowTheSchedules) {
  PrescribedSpeedsParams p;
  p.left_belt_speed_mps = Schedule::step(1.0, 4.0, 2.0);
  p.right_belt_speed_mps = Schedule::ramp(0.5, 1.5, 4.0, 5.0);
  const PrescribedSpeedsDrive d(p);
  EXPECT_EQ(d.state_size(), 0u);
  EXPECT_EQ(d.event_count(), 0u);
  const DriveState s = d.initial_state(4.0);
  EXPECT_TRUE(s.x.empty());
  EXPECT_EQ(d.belt_speeds(0.0, s).left, 4.0);
  EXPECT_EQ(d.belt_speeds(1.0, s).left, 2.0);
  EXPECT_DOUBLE_EQ(d.belt_speeds(1.0, s).right, 4.5);
  EXPECT_EQ(d.breakpoints(), (std::vector<double>{0.5, 1.0, 1.5}));
  const auto o = d.outputs(1.0, s, {100.0, -50.0});
  EXPECT_DOUBLE_EQ(o.track_power_W, 100.0 * 2.0 - 50.0 * 4.5);
  EXPECT_EQ(o.source_power_W, o.track_power_W);
  EXPECT_TRUE(std::isnan(o.wheel_torque_Nm.left));  // no radius known
  const PrescribedSpeedsDrive with_r(p, 0.25);
  EXPECT_DOUBLE_EQ(with_r.outputs(1.0, s, {100.0, -50.0}).wheel_torque_Nm.left, 25.0);
  EXPECT_DOUBLE_EQ(with_r.outputs(1.0, s, {100.0, -50.0}).wheel_speed_radps.left, 8.0);
}

TEST(DrivelinePrescribed, TorquesDriveTheWheelInertia) {
  PrescribedTorquesParams p;
  p.left_torque_Nm = Schedule::table({0.0, 2.0}, {0.0, 1000.0});
  p.right_torque_Nm = Schedule::constant(-200.0);
  p.wheel_inertia_kgm2 = 8.0;
  const PrescribedTorquesDrive d(p, 0.3);  // radius from the vehicle
  EXPECT_EQ(d.radius_m(), 0.3);
  const DriveState s0 = d.initial_state(6.0);
  EXPECT_DOUBLE_EQ(s0.x[0], 20.0);
  EXPECT_DOUBLE_EQ(d.belt_speeds(0.0, s0).right, 6.0);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> w(-50.0, 50.0), F(-1e4, 1e4), t(-1.0, 3.0);
  for (int i = 0; i < 100; ++i) {
    const DriveState s{{w(rng), w(rng)}, 0};
    const SidePair f{F(rng), F(rng)};
    const double ti = t(rng);
    std::vector<double> dx(2);
    d.derivatives(ti, s, f, dx);
    // J dw/dt = T - F r
    EXPECT_NEAR(8.0 * dx[0], p.left_torque_Nm.value(ti) - f.left * 0.3, 1e-9);
    EXPECT_NEAR(8.0 * dx[1], -200.0 - f.right * 0.3, 1e-9);
    const auto o = d.outputs(ti, s, f);
    EXPECT_DOUBLE_EQ(o.belt_speed_mps.left, s.x[0] * 0.3);
    const double dE = 8.0 * (s.x[0] * dx[0] + s.x[1] * dx[1]);
    const double scale = std::abs(o.source_power_W) + std::abs(o.track_power_W) + std::abs(dE);
    EXPECT_LE(rel_err(o.source_power_W, o.track_power_W + dE, scale), 1e-12);
  }
  // The group's own radius wins over the vehicle's; no radius at all is an error.
  p.drive_wheel_radius_m = 0.25;
  EXPECT_EQ(PrescribedTorquesDrive(p, 0.3).radius_m(), 0.25);
  p.drive_wheel_radius_m.reset();
  expect_config_error([&] { PrescribedTorquesDrive e(p); }, "drive_wheel_radius_m", "missing");
  p.wheel_inertia_kgm2 = 0.0;
  expect_config_error([&] { PrescribedTorquesDrive e(p, 0.3); }, "wheel_inertia_kgm2", "> 0");
}

// ================================ configuration ================================

TEST(DrivelineConfig, BundledExamplesLoadAndBuild) {
  const std::string dir = std::string(TRACKDYN_EXAMPLES_DIR) + "/drives/";
  const auto go = load_drive(dir + "cletrac_gerbert_olsson.yaml");
  ASSERT_EQ(go.type.token, "cletrac");
  ASSERT_NE(go.as<CletracParams>(), nullptr);
  EXPECT_EQ(cletrac_of(go).carrier_inertia_kgm2, 70.0);
  EXPECT_EQ(cletrac_of(go).brake_inertia_kgm2, 0.7);
  EXPECT_EQ(cletrac_of(go).planetary_ratio, 0.2);
  EXPECT_EQ(cletrac_of(go).engine_side_ratio, 2.5);
  EXPECT_EQ(cletrac_of(go).track_side_ratio, 3.2);
  EXPECT_EQ(cletrac_of(go).drive_wheel_radius_m.value(), 0.275);
  EXPECT_EQ(cletrac_of(go).turn, TurnSide::Left);
  const auto m = make_drive(go);
  EXPECT_EQ(m->name(), "cletrac");
  EXPECT_EQ(m->state_size(), 2u);
  const auto* cl = dynamic_cast<const CletracDrive*>(m.get());
  ASSERT_NE(cl, nullptr);
  EXPECT_DOUBLE_EQ(cl->brake_capacity_Nm(0.0), 1.3 * 304.1);

  const auto sp = load_drive(dir + "prescribed_speeds_step_turn.yaml");
  const auto ms = make_drive(sp, 0.25);
  EXPECT_EQ(ms->name(), "prescribed_speeds");
  EXPECT_NEAR(ms->belt_speeds(2.0, ms->initial_state(4.0)).right / ms->belt_speeds(2.0, ms->initial_state(4.0)).left,
              1.5, 1e-12);

  const auto pt = load_drive(dir + "prescribed_torques_ramp.yaml");
  const auto mt = make_drive(pt);
  EXPECT_EQ(mt->name(), "prescribed_torques");
  EXPECT_EQ(mt->breakpoints(), (std::vector<double>{0.0, 2.0, 4.0, 5.0}));
}

TEST(DrivelineConfig, ErrorsNameTheField) {
  const std::string good = R"(
type: cletrac
cletrac:
  turn: left
  carrier_inertia_kgm2: 70
  brake_inertia_kgm2: 0.7
  planetary_ratio: 0.2
  engine_side_ratio: 2.5
  track_side_ratio: 3.2
  engine_torque_Nm: {type: constant, value: 100}
  brake_torque_Nm: {type: step, t0_s: 0.5, before: 0, after: 300}
)";
  const auto c = config_from(good);
  EXPECT_EQ(cletrac_of(c).turn, TurnSide::Left);
  EXPECT_EQ(cletrac_of(c).brake_factor, 1.0);
  expect_config_error([&] { make_drive(c); }, "cletrac.drive_wheel_radius_m", "missing");
  EXPECT_EQ(make_drive(c, 0.275)->drive_wheel_radius_m(), 0.275);

  auto edit = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto p = s.find(from);
    EXPECT_NE(p, std::string::npos) << from;
    return s.replace(p, from.size(), to);
  };
  expect_config_error([&] { config_from(edit("planetary_ratio: 0.2", "planetary_ratio: 1.0")); }, "cletrac.planetary_ratio",
                      "(0, 1)");
  expect_config_error([&] { config_from(edit("brake_inertia_kgm2: 0.7", "brake_inertia_kgm2: 0")); },
                      "cletrac.brake_inertia_kgm2", "> 0");
  expect_config_error([&] { config_from(edit("  track_side_ratio: 3.2\n", "")); }, "cletrac.track_side_ratio",
                      "missing required");
  expect_config_error([&] { config_from(edit("before: 0", "before: -10")); }, "cletrac.brake_torque_Nm", ">= 0");
  expect_config_error([&] { config_from(edit("turn: left", "turn: up")); }, "cletrac.turn", "expected one of");
  // the other drive's group is reported first; with it removed, the chosen one is missing
  expect_config_error([&] { config_from(edit("type: cletrac", "type: prescribed_speeds")); }, "cletrac", "not used");
  expect_config_error([&] { config_from("type: prescribed_torques\n"); }, "prescribed_torques", "missing");
  expect_config_error([&] { config_from(edit("  engine_torque_Nm: {type: constant, value: 100}\n", "")); },
                      "cletrac.engine_torque_Nm.type", "missing required");
  expect_config_error([&] { config_from(edit("planetary_ratio: 0.2", "planetary_ratio: 0.2\n  brake_fact: 1.3")); }, "cletrac.brake_fact", "unknown");
  expect_config_error(
      [&] {
        config_from(good +
                    "prescribed_speeds:\n  left_belt_speed_mps: {type: constant, value: 1}\n"
                    "  right_belt_speed_mps: {type: constant, value: 1}\n");
      },
                      "prescribed_speeds", "not used");
}

TEST(DrivelineConfig, OverridesAndSchemaTable) {
  const std::string path = std::string(TRACKDYN_EXAMPLES_DIR) + "/drives/cletrac_gerbert_olsson.yaml";
  const auto c = load_drive(path, {"cletrac.brake_factor=1.5", "cletrac.turn=right"});
  EXPECT_EQ(cletrac_of(c).brake_factor, 1.5);
  EXPECT_EQ(cletrac_of(c).turn, TurnSide::Right);
  try {
    load_drive(path, {"cletrac.planetary_ratio=1.2"});
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "cletrac.planetary_ratio");
  }
  const auto rows = schema::describe<DriveConfig>();
  auto has = [&](const std::string& p) {
    return std::any_of(rows.begin(), rows.end(), [&](const auto& r) { return r.path == p; });
  };
  EXPECT_TRUE(has("type"));
  EXPECT_TRUE(has("cletrac.brake_torque_Nm.t_s"));
  EXPECT_TRUE(has("prescribed_torques.wheel_inertia_kgm2"));
}
