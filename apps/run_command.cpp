// `trackdyn run`: one transient scenario (seed 000 track module + planar hull + drive), streamed CSV,
// JSON summary, optional plots. `trackdyn study timestep`: fixed-step convergence (seed 000 Figs. 6.6-6.7).
#include "run_command.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <numbers>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "trackdyn/dynamics/scenario.hpp"
#include "trackdyn/io/json.hpp"

namespace trackdyn::cli {

namespace {
namespace dyn = trackdyn::dynamics;

struct RunOptions {
  std::vector<std::string> scenarios;
  std::string scenario, out_dir;
  std::vector<std::string> sets;
  bool plot = false, quiet = false;
};

// Streams rows to DIR/name.tmp and renames on close: memory stays flat however long the run.
class CsvStream {
 public:
  CsvStream(const std::string& dir, const std::string& name) : final_(dir + "/" + name), tmp_(final_ + ".tmp") {
    f_ = std::fopen(tmp_.c_str(), "w");
    if (!f_) throw UsageError("cannot write " + tmp_);
  }
  ~CsvStream() {
    if (f_) close();
  }
  void write(const fmt::memory_buffer& b) { std::fwrite(b.data(), 1, b.size(), f_); }
  void close() {
    std::fclose(f_);
    f_ = nullptr;
    std::rename(tmp_.c_str(), final_.c_str());
  }

 private:
  std::string final_, tmp_;
  std::FILE* f_ = nullptr;
};

std::string header(std::size_t wheels, std::size_t drive_states) {
  std::string h = "t_s,x_m,y_m,heading_rad,u_mps,v_mps,yaw_rate_radps,side_slip_deg,speed_mps,ax_mps2,ay_mps2";
  for (const char* side : {"left", "right"}) {
    for (const char* c : {"belt_speed_mps", "force_long_N", "force_lat_N", "moment_Nm", "drive_torque_Nm",
                          "spin_pole_x_m", "spin_pole_y_m", "load_N", "regularised_wheels"})
      h += fmt::format(",{}_{}", side, c);
    for (std::size_t q = 0; q < wheels; ++q) h += fmt::format(",{}_wheel{}_load_N", side, q + 1);
  }
  h += ",load_centre_x_m,load_centre_right_x_m,heave_m,roll_deg,pitch_deg,drive_mode,engine_torque_Nm,brake_torque_Nm,brake_power_W,drive_energy_J,hull_energy_J";
  for (std::size_t k = 0; k < drive_states; ++k) h += fmt::format(",drive_state{}", k);
  return h + "\n";
}

void row(fmt::memory_buffer& b, const dyn::PlanarVehicle& m, const dyn::Sample& s) {
  auto it = std::back_inserter(b);
  const auto& h = s.hull;
  fmt::format_to(it, "{:.6f},{:.6g},{:.6g},{:.7g},{:.7g},{:.7g},{:.7g},{:.6g},{:.7g},{:.6g},{:.6g}", s.t, h.x_m, h.y_m,
                 h.heading_rad, h.u_mps, h.v_mps, h.yaw_rate_radps, s.side_slip_rad * 180.0 / std::numbers::pi,
                 std::hypot(h.u_mps, h.v_mps), s.eval.ax_mps2, s.eval.ay_mps2);
  const double belts[2] = {s.drive.belt_speed_mps.left, s.drive.belt_speed_mps.right};
  const contact::TrackForces* f[2] = {&s.eval.left, &s.eval.right};
  const double loads[2] = {s.eval.load_left_N, s.eval.load_right_N};
  const std::vector<contact::WheelForce>* w[2] = {s.wheels_left, s.wheels_right};
  for (int k = 0; k < 2; ++k) {
    fmt::format_to(it, ",{:.7g},{:.7g},{:.7g},{:.7g},{:.7g}", belts[k], f[k]->longitudinal_N, f[k]->lateral_N,
                   f[k]->moment_Nm, f[k]->drive_torque_Nm);
    if (f[k]->spin_pole_at_infinity) fmt::format_to(it, ",,");
    else fmt::format_to(it, ",{:.6g},{:.6g}", f[k]->spin_pole_x_m, f[k]->spin_pole_y_m);
    fmt::format_to(it, ",{:.7g},{}", loads[k], f[k]->regularised_wheels);
    for (const auto& wf : *w[k]) fmt::format_to(it, ",{:.6g}", wf.normal_N);
  }
  const auto nan_blank = [](double v) { return std::isfinite(v) ? fmt::format("{:.7g}", v) : std::string(); };
  fmt::format_to(it, ",{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}", s.eval.load_centre_x_m, s.eval.load_centre_right_x_m, h.heave_m,
                 h.roll_rad * 180.0 / std::numbers::pi, h.pitch_rad * 180.0 / std::numbers::pi);
  fmt::format_to(it, ",{},{},{:.7g},{:.7g},{:.7g},{:.7g}", s.mode,
                 nan_blank(s.drive.engine_torque_Nm), s.drive.brake_torque_Nm, s.drive.dissipated_power_W,
                 s.drive.kinetic_energy_J, dyn::hull_kinetic_energy(m, s.hull));
  for (double x : s.drive_state) fmt::format_to(it, ",{:.9g}", x);
  b.push_back('\n');
}

nlohmann::json hull_json(const dyn::HullState& h) {
  return {{"x_m", h.x_m}, {"y_m", h.y_m}, {"heading_rad", h.heading_rad}, {"u_mps", h.u_mps},
          {"v_mps", h.v_mps}, {"yaw_rate_radps", h.yaw_rate_radps}};
}

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

int run_scenario(const RunOptions& o) {
  auto prep = dyn::prepare_run(o.scenario, o.sets);  // all validation before any output
  if (!prep.calibration_failure.empty()) {
    // A physical status, not bad input: the summary says why, and nothing is simulated.
    if (!o.out_dir.empty())
      OutputDir(o.out_dir).write("summary.json", nlohmann::json{{"command", "trackdyn run"},
                                                                {"scenario_file", o.scenario},
                                                                {"stationary_calibration", prep.calibration},
                                                                {"status", prep.calibration["status"]},
                                                                {"message", prep.calibration_failure}}
                                                     .dump(2) + "\n");
    fmt::print("trackdyn run: {}\n  stationary calibration: {}\n", prep.scenario.name.empty() ? o.scenario : prep.scenario.name,
               prep.calibration_failure);
    return kImpossible;
  }
  std::unique_ptr<OutputDir> out;
  std::unique_ptr<CsvStream> csv;
  if (!o.out_dir.empty()) {
    out = std::make_unique<OutputDir>(o.out_dir);
    csv = std::make_unique<CsvStream>(o.out_dir, "timeseries.csv");
    fmt::memory_buffer b;
    fmt::format_to(std::back_inserter(b), "{}", header(prep.model.track.wheel_x_m.size(), prep.drive->state_size()));
    csv->write(b);
  } else if (o.plot) {
    throw UsageError("--plot needs --out DIR");
  }
  const bool tty = !o.quiet && isatty(STDERR_FILENO);
  fmt::memory_buffer buf;
  long rows = 0;
  auto on_sample = [&](const dyn::Sample& s) {
    row(buf, prep.model, s);
    ++rows;
    if (buf.size() > (1 << 16)) {
      csv->write(buf);
      buf.clear();
    }
  };
  auto on_progress = [&](double f) { fmt::print(stderr, "\r  simulating {:5.1f} %", 100.0 * f); };
  const double c0 = cpu_seconds();
  const auto res = dyn::simulate(prep.model, *prep.drive, prep.options, csv ? dyn::SampleObserver(on_sample) : dyn::SampleObserver(),
                                 tty ? dyn::ProgressObserver(on_progress) : dyn::ProgressObserver());
  const double cpu = cpu_seconds() - c0;
  if (tty) fmt::print(stderr, "\r                          \r");
  if (csv) {
    csv->write(buf);
    csv->close();
  }

  nlohmann::json j;
  j["command"] = "trackdyn run";
  j["scenario_file"] = o.scenario;
  j["scenario"] = io::to_json(prep.scenario);
  j["vehicle"] = io::to_json(prep.vehicle);
  j["terrain"] = io::to_json(prep.terrain);
  if (!prep.calibration.is_null()) j["stationary_calibration"] = prep.calibration;
  j["status"] = dyn::to_string(res.status);
  j["message"] = res.message;
  j["stable"] = res.status == dyn::SimStatus::Completed;
  j["t_end_s"] = res.t_end;
  auto events = nlohmann::json::array();
  for (const auto& e : res.events)
    events.push_back({{"t_s", e.t}, {"what", e.what}, {"hull", hull_json(e.hull)}, {"drive_state", e.drive_state}});
  j["events"] = events;
  const auto& h = res.final_hull;
  const double speed = std::hypot(h.u_mps, h.v_mps);
  j["final"] = {{"hull", hull_json(h)},
                {"speed_mps", speed},
                {"radius_m", std::abs(h.yaw_rate_radps) > 1e-9 ? nlohmann::json(speed / std::abs(h.yaw_rate_radps))
                                                               : nlohmann::json(nullptr)},
                {"drive_state", res.final_drive_state},
                {"drive_mode", prep.drive->mode_name(res.final_mode)}};
  j["max_side_slip_deg"] = res.max_side_slip_rad * 180.0 / std::numbers::pi;
  j["regularisation_engaged"] = res.regularisation_engaged;
  j["solver"] = {{"steps", res.steps}, {"rhs_evaluations", res.rhs_evaluations}, {"cpu_s", cpu}, {"rows", rows}};
  if (out) out->write("summary.json", j.dump(2) + "\n");

  if (!o.quiet) {
    fmt::print("trackdyn run: {}\n", prep.scenario.name.empty() ? o.scenario : prep.scenario.name);
    if (!prep.calibration.is_null())
      fmt::print("  stationary circle at {:.3f} m/s: yaw rate {:.4f} rad/s, radius {:.3f} m, Mbs = {:.2f} N m, Mm = {:.2f} N m\n",
                 prep.calibration["speed_mps"].get<double>(), prep.calibration["yaw_rate_radps"].get<double>(),
                 prep.calibration["radius_m"].get<double>(), prep.calibration["stationary_brake_torque_Nm"].get<double>(),
                 prep.calibration["engine_torque_Nm"].get<double>());
    for (const auto& e : res.events)
      fmt::print("  t = {:8.4f} s  {:<16} yaw rate {:.4f} rad/s, speed {:.3f} m/s\n", e.t, e.what, e.hull.yaw_rate_radps,
                 std::hypot(e.hull.u_mps, e.hull.v_mps));
    fmt::print("  end t = {:.3f} s: yaw rate {:.4f} rad/s, speed {:.3f} m/s, max side-slip {:.2f} deg\n", res.t_end,
               h.yaw_rate_radps, speed, res.max_side_slip_rad * 180.0 / std::numbers::pi);
    fmt::print("  status: {}{}{}\n", dyn::to_string(res.status), res.message.empty() ? "" : ": ", res.message);
    fmt::print("  {} steps, {} RHS evaluations, {:.2f} ms CPU\n", res.steps, res.rhs_evaluations, 1e3 * cpu);
  }
  if (out && o.plot) {
    const int rc = run_python_script("plot_run.py", {o.out_dir});
    if (rc != 0) {
      fmt::print(stderr, "trackdyn: plotting failed (exit {}); CSV and JSON are complete in {}\n", rc, o.out_dir);
      return kPlotFailed;
    }
  }
  if (!o.quiet && out) fmt::print("  wrote {}/timeseries.csv, summary.json{}\n", o.out_dir, o.plot ? " and PNG plots" : "");
  if (res.status == dyn::SimStatus::IntegratorFailed) return kInternal;
  return res.status == dyn::SimStatus::Completed ? kOk : kImpossible;
}
}  // namespace

// Several scenarios: each into OUT/<file stem>/, then comparison plots in OUT. Every scenario is
// validated before the first one runs, so bad input still writes nothing.
int run_scenarios(const RunOptions& o) {
  if (o.scenarios.size() == 1) {
    RunOptions one = o;
    one.scenario = o.scenarios.front();
    return run_scenario(one);
  }
  for (const auto& f : o.scenarios) dyn::prepare_run(f, o.sets);
  int worst = kOk;
  std::vector<std::string> dirs;
  for (const auto& f : o.scenarios) {
    RunOptions one = o;
    one.scenario = f;
    if (!o.out_dir.empty()) {
      one.out_dir = o.out_dir + "/" + std::filesystem::path(f).stem().string();
      dirs.push_back(one.out_dir);
    }
    one.plot = false;
    worst = std::max(worst, run_scenario(one));
  }
  if (o.plot && !o.out_dir.empty()) {
    dirs.push_back("--compare");
    dirs.push_back(o.out_dir);
    if (run_python_script("plot_run.py", dirs) != 0) return kPlotFailed;
  }
  return worst;
}

void add_run_commands(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<RunOptions>();
  auto* cmd = app.add_subcommand("run", "run transient scenarios (track module + planar hull + drive)");
  cmd->add_option("scenario", o->scenarios, "scenario YAML file(s); several: one sub-folder each plus comparison plots")
      ->required();
  cmd->add_option("--set", o->sets, "override a scenario parameter, e.g. drive.cletrac.brake_factor=1.4");
  cmd->add_option("--out", o->out_dir, "write timeseries.csv and summary.json to this folder");
  cmd->add_flag("--plot", o->plot, "also write PNG plots (needs --out)");
  cmd->add_flag("--quiet,-q", o->quiet, "no report on stdout, no progress");
  cmd->callback([o, &exit_code] { exit_code = run_scenarios(*o); });
}

namespace {
struct StudyOptions {
  std::string scenario, out_dir, steps = "0.1,0.03,0.01,0.003,0.001,0.0003,0.0001";
  std::vector<std::string> sets;
  bool plot = false;
};

// Fixed-step RK4 at each step size, plus the adaptive reference: yaw rate at the first drive event
// (full braking) and CPU time, as in seed 000 Figs. 6.6 and 6.7.
int run_timestep_study(const StudyOptions& o) {
  const auto steps = parse_values(o.steps, "--steps");
  auto prep = dynamics::prepare_run(o.scenario, o.sets);
  if (!prep.calibration_failure.empty()) {
    fmt::print("stationary calibration: {}\n", prep.calibration_failure);
    return kImpossible;
  }
  std::unique_ptr<OutputDir> out;
  if (!o.out_dir.empty()) out = std::make_unique<OutputDir>(o.out_dir);
  else if (o.plot) throw UsageError("--plot needs --out DIR");
  fmt::memory_buffer csv;
  fmt::format_to(std::back_inserter(csv), "method,step_s,event_time_s,yaw_rate_at_event_radps,cpu_s,steps,rhs_evaluations,status\n");
  fmt::print("{:>10} {:>12} {:>14} {:>18} {:>10} {:>9}\n", "method", "step [s]", "event t [s]", "yaw rate [rad/s]",
             "CPU [ms]", "steps");
  auto one = [&](const char* method, double dt, dynamics::SimulationOptions opt) {
    opt.output_interval_s = 0.0;
    const double c0 = cpu_seconds();
    const auto res = dynamics::simulate(prep.model, *prep.drive, opt);
    const double cpu = cpu_seconds() - c0;
    const bool has = !res.events.empty();
    const double te = has ? res.events.front().t : std::nan(""), yr = has ? res.events.front().hull.yaw_rate_radps : std::nan("");
    fmt::format_to(std::back_inserter(csv), "{},{},{},{},{:.6g},{},{},{}\n", method, dt, has ? fmt::format("{:.9g}", te) : "",
                   has ? fmt::format("{:.9g}", yr) : "", cpu, res.steps, res.rhs_evaluations, dynamics::to_string(res.status));
    fmt::print("{:>10} {:>12.6g} {:>14.6f} {:>18.6f} {:>10.3f} {:>9}  {}\n", method, dt, te, yr, 1e3 * cpu, res.steps,
               has ? "" : "(no event)");
  };
  auto reference = prep.options;
  reference.integrator.method = dynamics::IntegrationMethod::Dopri5;
  reference.integrator.relative_tolerance = 1e-10;
  reference.integrator.absolute_tolerance = 1e-12;
  one("dopri5", 0.0, reference);
  for (double dt : steps) {
    auto opt = prep.options;
    opt.integrator.method = dynamics::IntegrationMethod::FixedRk4;
    opt.integrator.fixed_step_s = dt;
    one("fixed_rk4", dt, opt);
  }
  if (out) {
    out->write("timestep_study.csv", fmt::to_string(csv));
    if (o.plot && run_python_script("plot_timestep.py", {o.out_dir}) != 0) return kPlotFailed;
  }
  return kOk;
}
}  // namespace

// The stationary circle with the drum locked (seed 000 sec. 6.2, first manoeuvre): track forces,
// stationary brake torque Mbs and engine torque Mm, the inputs of the brake-turn runs.
int run_stationary(const std::string& scenario, const std::vector<std::string>& sets, const std::string& out_dir) {
  const auto prep = dynamics::prepare_run(scenario, sets);
  if (prep.calibration.is_null())
    throw ConfigError(scenario, "stationary_calibration", "the scenario has no stationary_calibration group");
  const auto& c = prep.calibration;
  fmt::print("stationary circle, brake locked (U = {:.4f}): {}\n", c["speed_ratio"].get<double>(), prep.scenario.name);
  for (const auto& [k, v] : c.items())
    if (v.is_number()) fmt::print("  {:<30} {:>14.6g}\n", k, v.get<double>());
  fmt::print("  {:<30} {:>14}\n", "status", c["status"].get<std::string>());
  if (c.contains("reason")) fmt::print("  {}\n", c["reason"].get<std::string>());
  if (!out_dir.empty()) OutputDir(out_dir).write("stationary.json", nlohmann::json{{"scenario_file", scenario}, {"stationary", c}}.dump(2) + "\n");
  // No circle (beyond the friction limit, ...) or an unstable one: computed and reported, exit 3.
  return c["status"] == "stable" ? kOk : kImpossible;
}

void add_study_commands(CLI::App& app, int& exit_code) {
  {
    struct StationaryOptions {
      std::string scenario, out;
      std::vector<std::string> sets;
    };
    auto so = std::make_shared<StationaryOptions>();
    auto* st = app.add_subcommand("stationary", "stationary circle with the steering brake locked: track forces, Mbs, Mm");
    st->add_option("scenario", so->scenario, "scenario YAML with a stationary_calibration group")->required();
    st->add_option("--set", so->sets, "override a scenario parameter");
    st->add_option("--out", so->out, "write stationary.json here");
    st->callback([so, &exit_code] { exit_code = run_stationary(so->scenario, so->sets, so->out); });
  }
  auto* study = app.add_subcommand("study", "parameter studies");
  study->require_subcommand(1);
  auto o = std::make_shared<StudyOptions>();
  auto* ts = study->add_subcommand("timestep", "fixed-step convergence of the yaw rate at the first drive event (seed 000 Figs. 6.6-6.7)");
  ts->add_option("scenario", o->scenario, "scenario YAML file")->required();
  ts->add_option("--steps", o->steps, "fixed step sizes in s (list)");
  ts->add_option("--set", o->sets, "override a scenario parameter");
  ts->add_option("--out", o->out_dir, "write timestep_study.csv here");
  ts->add_flag("--plot", o->plot, "also write PNG plots (needs --out)");
  ts->callback([o, &exit_code] { exit_code = run_timestep_study(*o); });
}

}  // namespace trackdyn::cli
