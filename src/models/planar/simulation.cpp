#include "trackdyn/models/planar/simulation.hpp"

#include <cmath>
#include <numbers>

namespace trackdyn::dynamics {

SimulationResult simulate(const PlanarVehicle& vehicle, const driveline::DriveModel& drive,
                          const SimulationOptions& options, const SampleObserver& on_sample,
                          const ProgressObserver& on_progress) {
  // Non-owning: the caller keeps the drive alive for the call.
  const std::shared_ptr<const driveline::DriveModel> d(&drive, [](const driveline::DriveModel*) {});
  const PlanarModel model(vehicle, d, options.initial, options.stability);
  SimulationResult res;
  sim::SampleObserver obs;
  if (on_sample) {
    obs = [&](const sim::Sample& s) {
      const PlanarSnapshot snap = model.snapshot(s.t, s.x, s.mode);
      if (snap.eval.left.regularised_wheels + snap.eval.right.regularised_wheels > 0) res.regularisation_engaged = true;
      Sample out;
      out.t = s.t;
      out.hull = snap.hull;
      out.eval = snap.eval;
      out.drive = snap.drive;
      const auto ds = model.drive_state(s.x);
      out.drive_state.assign(ds.begin(), ds.end());
      out.mode = s.mode;
      out.wheels_left = &snap.wheels_left;
      out.wheels_right = &snap.wheels_right;
      out.side_slip_rad = snap.side_slip_rad;
      on_sample(out);
    };
  }
  const auto r = sim::simulate(model, {options.duration_s, options.output_interval_s, options.integrator}, obs, on_progress);
  res.status = r.status;
  res.message = r.message;
  res.t_end = r.t_end;
  res.final_state = r.final_state;
  res.final_hull = model.hull_state(r.final_state);
  const auto fd = model.drive_state(r.final_state);
  res.final_drive_state.assign(fd.begin(), fd.end());
  res.final_mode = r.final_mode;
  for (const auto& e : r.events) {
    const auto ed = model.drive_state(e.x);
    res.events.push_back({e.t, e.what, model.hull_state(e.x), std::vector<double>(ed.begin(), ed.end())});
  }
  res.steps = r.stats.steps;
  res.rejected_steps = r.stats.rejected_steps;
  res.rhs_evaluations = r.stats.rhs_evaluations;
  res.max_side_slip_rad = r.verdict.indicator_max * std::numbers::pi / 180.0;
  res.unstable_since_s = r.verdict.since_s;
  return res;
}

}  // namespace trackdyn::dynamics
