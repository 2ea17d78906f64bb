// One vehicle file for every model (issue 20 item 3, docs/ride.md "One vehicle file"): the ride model's
// half vehicle derived from the vehicle file; travel stops; front and rear sprocket; end wheels placed
// from the track angles.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include <nlohmann/json.hpp>

#include "trackdyn/core/error.hpp"
#include "trackdyn/io/files.hpp"
#include "trackdyn/io/json.hpp"
#include "trackdyn/scenarios/files.hpp"
#include "trackdyn/scenarios/ride_scenario.hpp"
#include "trackdyn/solver/simulator.hpp"

using namespace trackdyn;
using namespace trackdyn::soft;

namespace {
const std::string kExamples = TRACKDYN_EXAMPLES_DIR;
const std::string kScenario = kExamples + "/scenarios/ride_grade_e_sandy_loam_60kmh.yaml";
const std::string kFull = kExamples + "/vehicles/li_tang_2015.yaml";
const std::string kHalf = kExamples + "/vehicles/li_tang_2015_half.yaml";

struct RideRun {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;  // every output sample
  sim::SimulationResult result;
  double column_max(const std::string& name) const {
    const auto k = static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
    EXPECT_LT(k, names.size()) << name;
    double m = -1e300;
    for (const auto& r : rows) m = std::max(m, r[k]);
    return m;
  }
  // Peak |a|, RMS a over t >= from_s.
  std::pair<double, double> acceleration(double from_s) const {
    const auto k = static_cast<std::size_t>(
        std::find(names.begin(), names.end(), "hull_vertical_acceleration_mps2") - names.begin());
    double peak = 0, ss = 0;
    long n = 0;
    for (const auto& r : rows) {
      if (r.back() < from_s) continue;
      peak = std::max(peak, std::abs(r[k]));
      ss += r[k] * r[k];
      ++n;
    }
    return {peak, std::sqrt(ss / static_cast<double>(n))};
  }
};

RideRun run(const std::vector<std::string>& overrides, const std::string& scenario = kScenario) {
  const auto p = prepare_ride(scenario, overrides);
  RideRun out;
  for (const auto& v : p.model->output_variables()) out.names.push_back(v.name);
  out.result = sim::simulate(*p.model, p.options, [&](const sim::Sample& s) {
    out.rows.emplace_back(s.y.begin(), s.y.end());
    out.rows.back().push_back(s.t);
  });
  return out;
}

double max_wheel_travel(const RideRun& r, std::size_t wheels, double sign) {
  double m = 0;
  for (std::size_t k = 1; k <= wheels; ++k) {
    const auto i = static_cast<std::size_t>(
        std::find(r.names.begin(), r.names.end(), "wheel_" + std::to_string(k) + "_travel_m") - r.names.begin());
    for (const auto& row : r.rows) m = std::max(m, sign * row[i]);
  }
  return m;
}
}  // namespace

TEST(RideVehicle, HalfVehicleFromTheVehicleFileEqualsTheHalfVehicleFile) {
  const RideVehicle derived = half_vehicle(load_vehicle(kFull));
  const RideVehicle half = load_ride_vehicle(kHalf);
  const auto a = io::to_json(derived), b = io::to_json(half);
  int compared = 0;
  for (const auto& [key, value] : b.items()) {
    if (key == "name" || key == "source" || key == "rebound_travel_m") continue;  // the half file has no rebound stop
    ASSERT_TRUE(a.contains(key)) << key;
    if (value.is_number()) {
      EXPECT_NEAR(a[key].get<double>(), value.get<double>(), 1e-12 * (1.0 + std::abs(value.get<double>()))) << key;
      ++compared;
    } else if (value.is_array()) {
      ASSERT_EQ(a[key].size(), value.size()) << key;
      for (std::size_t i = 0; i < value.size(); ++i)
        EXPECT_NEAR(a[key][i].get<double>(), value[i].get<double>(), 1e-12) << key << "[" << i << "]";
      ++compared;
    } else {
      EXPECT_EQ(a[key], value) << key;
    }
  }
  EXPECT_GE(compared, 20);
  EXPECT_DOUBLE_EQ(derived.rebound_travel_m, 0.20);
}

TEST(RideVehicle, FullAndHalfFilesGiveTheSameRideToTheIntegratorTolerance) {
  // The derived values differ from the half file's in the last digit (0.6 - 0.3 is not 0.3 in binary);
  // the ride's trajectory is sensitive to such digits after a few seconds (shoe indexing), its
  // statistics are not: within the RK4 step's own error (docs/ride.md: 4 ms vs 1 ms changes the peak
  // by 0.4 %, the RMS by 1 %, the mean tractive force by 2.5 %). Stops off in the full file, as in the
  // half file (no rebound stop; no wheel of seed 1 reaches the jounce stop).
  const RideRun full = run({"duration_s=12", "vehicle.ride.rebound_travel_m=10"});
  const std::string half = "vehicle=" + kHalf;
  const RideRun h = run({"duration_s=12", half});
  ASSERT_EQ(full.result.status, sim::Status::Completed);
  ASSERT_EQ(h.result.status, sim::Status::Completed);
  const auto [pf, rf] = full.acceleration(6.0);
  const auto [ph, rh] = h.acceleration(6.0);
  EXPECT_NEAR(pf, ph, 0.004 * ph);
  EXPECT_NEAR(rf, rh, 0.01 * rh);
}

TEST(RideVehicle, TravelStopsActOnlyWhereAWheelReachesThem) {
  // Seed 9 never reaches a stop: with the stops (0.30 m jounce, 0.20 m rebound) the run is bit for bit
  // the run without them. Seed 4's front wheel rises 0.41 m without a jounce stop; with it, the travel
  // ends a few centimetres into the stop (stop rate 10 x the spring: 1.7 MN/m) and the stop carries force.
  const std::vector<std::string> off = {"vehicle.ride.jounce_travel_m=10", "vehicle.ride.rebound_travel_m=10"};
  for (const char* seed : {"ground.iso8608.seed=9"}) {
    auto o = off;
    o.emplace_back(seed);
    const RideRun with = run({seed}), without = run(o);
    ASSERT_EQ(with.rows.size(), without.rows.size());
    for (std::size_t i = 0; i < with.rows.size(); ++i) ASSERT_EQ(with.rows[i], without.rows[i]) << "row " << i;
    EXPECT_EQ(with.column_max("stop_force_N"), 0.0);
  }
  auto o = off;
  o.emplace_back("ground.iso8608.seed=4");
  const RideRun free = run(o), stopped = run({"ground.iso8608.seed=4"});
  ASSERT_EQ(stopped.result.status, sim::Status::Completed) << stopped.result.message;
  EXPECT_GT(max_wheel_travel(free, 6, 1.0), 0.35);
  const double jounce = max_wheel_travel(stopped, 6, 1.0);
  EXPECT_GT(jounce, 0.30);
  // Beyond the stop by its force over its rate (the spring's own force has no share in the excess).
  const double k_stop = 10.0 * 170e3;
  EXPECT_LE(jounce - 0.30, stopped.column_max("stop_force_N") / k_stop + 1e-6);
  EXPECT_LT(jounce, 0.35);
  EXPECT_GT(stopped.column_max("stop_force_N"), 1e3);
}

TEST(RideVehicle, FrontAndRearSprocketRunTheSameWithEqualEndWheels) {
  // With equal end wheels the lower run does not know which end drives: the ground run's tension is
  // T0 + the thrust generated ahead of a point either way (a rear sprocket pulls the lower run; a front
  // one pulls the upper run, whose tension reaches the ground run around the rear idler), so the two
  // runs agree bit for bit, with the sprocket's and the idler's forces exchanged.
  const std::vector<std::string> base = {"duration_s=8", "vehicle.ride.idler.radius_m=0.25"};
  auto front = base;
  front.insert(front.end(), {"vehicle.track.running_gear.sprocket=front", "vehicle.ride.idler.x_m=-3.15",
                             "vehicle.ride.sprocket.x_m=3.15"});
  const RideRun r = run(base), f = run(front);
  ASSERT_EQ(r.result.status, sim::Status::Completed);
  ASSERT_EQ(r.rows.size(), f.rows.size());
  const auto col = [&](const std::string& n) {
    return static_cast<std::size_t>(std::find(r.names.begin(), r.names.end(), n) - r.names.begin());
  };
  const std::size_t s = col("sprocket_force_z_N"), i = col("idler_force_z_N");
  for (std::size_t k = 0; k < r.rows.size(); ++k) {
    auto a = r.rows[k], b = f.rows[k];
    std::swap(b[s], b[i]);
    ASSERT_EQ(a, b) << "row " << k;
  }
  // A front sprocket with the end wheels left where they were: the idler is ahead of the rear road
  // wheel, refused naming the field.
  try {
    (void)prepare_ride(kScenario, {"vehicle.track.running_gear.sprocket=front"});
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "ride.idler.x_m") << e.what();
  }
}

TEST(RideVehicle, EndWheelsPlacedFromTheTrackAnglesAreTangentToTheFreeSpans) {
  // Without x_m, idler and sprocket sit where the free span leaving the end road wheel at the track
  // angle touches them. Independent check: the line through the wheel's bottom tangent point at that
  // angle keeps the distance of each radius from the wheel's and the end wheel's centre. The bundled
  // angles were read off the Li & Tang geometry (idler and sprocket 3.15 m from the CoG): within 1 mm.
  Vehicle v = load_vehicle(kFull);
  v.ride->idler.x_m = std::nan("");
  v.ride->sprocket.x_m = std::nan("");
  const RideVehicle h = half_vehicle(v);
  EXPECT_NEAR(h.idler_x_m, 3.15, 1e-3);
  EXPECT_NEAR(h.sprocket_x_m, -3.15, 1e-3);
  auto distance_to_span = [](double xw, double rw, double alpha_deg, double outward, double cx, double cz) {
    const double a = alpha_deg * std::numbers::pi / 180.0;
    // The span leaves the wheel's circle (centre (xw, rw)) tangentially, rising outward at angle a.
    const double px = xw + outward * rw * std::sin(a), pz = rw - rw * std::cos(a);
    const double dx = outward * std::cos(a), dz = std::sin(a);
    return std::abs((cx - px) * dz - (cz - pz) * dx);
  };
  const double rw = 0.30, cog_h = 0.60;
  EXPECT_NEAR(distance_to_span(2.30, rw, v.track.front_track_angle_deg, 1.0, h.idler_x_m, cog_h + h.idler_axle_above_cog_m),
              h.idler_radius_m, 1e-9);
  EXPECT_NEAR(distance_to_span(-2.30, rw, v.track.rear_track_angle_deg, -1.0, h.sprocket_x_m,
                               cog_h + h.sprocket_axle_above_cog_m),
              h.sprocket_pitch_radius_m, 1e-9);
  // No angle and no position: the field is named.
  v.track.front_track_angle_deg = 0.0;
  try {
    (void)half_vehicle(v);
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "ride.idler.x_m");
  }
}

TEST(RideVehicle, AVehicleWithoutTheRideModelsGroupsSaysWhatIsMissing) {
  // The M113 file of the planar models has no suspension group; the Gerbert & Olsson vehicle neither.
  auto field_of = [](const std::string& vehicle_file, const std::vector<std::string>& more = {}) {
    std::vector<std::string> ov{"vehicle=" + kExamples + "/vehicles/" + vehicle_file};
    ov.insert(ov.end(), more.begin(), more.end());
    try {
      (void)prepare_ride(kScenario, ov);
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("model: ride"), std::string::npos) << e.what();
      EXPECT_NE(e.file().find(vehicle_file), std::string::npos) << e.what();
      return e.field();
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(field_of("gerbert_olsson_1982.yaml"), "ride");
}

TEST(RideVehicle, TheM113FileRunsTheRideModel) {
  // The vehicle file of the planar models' M113 scenarios, with its ride group, on the bundled road.
  const RideRun m = run({"vehicle=" + kExamples + "/vehicles/m113.yaml", "duration_s=8", "drive.max_sprocket_speed_radps=40",
                     "drive.ramp_time_s=4"});
  ASSERT_EQ(m.result.status, sim::Status::Completed) << m.result.message;
  const auto [peak, rms] = m.acceleration(4.0);
  EXPECT_GT(rms, 0.1);
  EXPECT_LT(peak, 60.0);
  // Front sprocket: the sprocket is the front end wheel.
  const auto p = prepare_ride(kScenario, {"vehicle=" + kExamples + "/vehicles/m113.yaml"});
  EXPECT_EQ(p.model->setup().vehicle.sprocket, SprocketPosition::Front);
  EXPECT_GT(p.model->setup().vehicle.sprocket_x_m, p.model->setup().vehicle.road_wheel_x_m.back());
  EXPECT_NEAR(p.model->setup().vehicle.half_vehicle_mass_kg, 11343.0 / 2, 1e-9);
}

TEST(RideInputs, SprocketSpeedSetEveryStepEqualsTheSameScheduleInTheFile) {
  // A constant sprocket speed from the start, given in the file or set from outside before every 4 ms
  // step: the same run (issue 17: inputs a controller needs, for the ride model the sprocket speed).
  const auto p = prepare_ride(kScenario, {"duration_s=3", "drive.ramp_time_s=0", "drive.max_sprocket_speed_radps=40"});
  auto opt = p.options;
  opt.output_interval_s = 0.0;
  const auto ref = sim::simulate(*p.model, opt);
  ASSERT_EQ(ref.status, sim::Status::Completed);
  sim::Simulator s(*p.model, opt.integrator);
  s.initialize();
  for (int k = 1; k <= 750; ++k) {
    s.set_input("sprocket_speed_radps", 40.0);
    ASSERT_TRUE(s.advance_to(0.004 * k));
  }
  ASSERT_EQ(ref.final_state.size(), s.state().size());
  for (std::size_t i = 0; i < ref.final_state.size(); ++i)
    EXPECT_NEAR(s.state()[i], ref.final_state[i], 1e-9 * (1.0 + std::abs(ref.final_state[i]))) << i;
  // Beyond the speed the terrain was laid out for: refused, naming the input.
  try {
    s.set_input("sprocket_speed_radps", 41.0);
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "sprocket_speed_radps");
  }
}

TEST(RideInputs, ASpeedControllerFromOutsideHoldsTheVehicleSpeed) {
  // A proportional-integral controller on the sprocket speed, closed through the step API every 10 ms,
  // holds 8 m/s within 5 cm/s over the grade E road on sandy loam (measured: mean
  // error 0.003 m/s, largest 0.011 m/s over the last 4 s) (the schedule would go to 16.75 m/s).
  const auto p = prepare_ride(kScenario, {"duration_s=12"});
  sim::Simulator s(*p.model, p.options.integrator);
  s.initialize();
  const auto v = *find_variable(p.model->output_variables(), "vehicle_speed_mps");
  const double r = p.model->setup().vehicle.sprocket_pitch_radius_m, target = 8.0;
  double integral = 0.0, worst_late = 0.0, mean_late = 0.0;
  for (int k = 1; k <= 1200; ++k) {
    const double err = target - s.outputs()[v];
    integral += err * 0.01;
    const double omega = std::clamp((target + 1.0 * err + 2.0 * integral) / r, 0.0, 67.0);
    s.set_input("sprocket_speed_radps", omega);
    ASSERT_TRUE(s.advance_to(0.01 * k));
    if (k > 800) {
      worst_late = std::max(worst_late, std::abs(s.outputs()[v] - target));
      mean_late += (s.outputs()[v] - target) / 400.0;
    }
  }
  EXPECT_LT(std::abs(mean_late), 0.02);
  EXPECT_LT(worst_late, 0.05);
}
