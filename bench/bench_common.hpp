#pragma once
// Helpers shared by the benchmarks of the planar vehicle (bench_shear_cells, bench_soft_soil): the
// bundled M113 on its hard ground and prescribed belt-speed schedules.
#include <utility>

#include "trackdyn/core/terrain.hpp"
#include "trackdyn/core/vehicle.hpp"
#include "trackdyn/driveline/prescribed.hpp"
#include "trackdyn/driveline/schedule.hpp"
#include "trackdyn/io/files.hpp"

namespace trackdyn::bench {

inline Vehicle m113() { return load_vehicle(TRACKDYN_EXAMPLES_DIR "/vehicles/m113.yaml"); }
inline Terrain m113_ground() { return load_terrain(TRACKDYN_EXAMPLES_DIR "/terrain/m113_hard_ground.yaml"); }

// `before` until t0, then `after`.
inline driveline::Schedule step(double before, double after, double t0) {
  driveline::Schedule s;
  s.type = driveline::ScheduleType::Step;
  s.t0_s = t0;
  s.before = before;
  s.after = after;
  return s;
}

// Prescribed belt speeds (m/s) of the left and right track; M113 sprocket radius 0.249 m.
inline driveline::PrescribedSpeedsDrive belts(driveline::Schedule left, driveline::Schedule right) {
  driveline::PrescribedSpeedsParams p;
  p.left_belt_speed_mps = std::move(left);
  p.right_belt_speed_mps = std::move(right);
  return driveline::PrescribedSpeedsDrive(p, 0.249);
}

}  // namespace trackdyn::bench
