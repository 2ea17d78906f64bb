# M113 on sandy loam (soft_soil contact) on a 15 deg side slope: the hull heads along the contour
# (ascent to its left) and turns uphill at a steer ratio of 2 (inner 6.4375 rad/s, outer 12.875 rad/s,
# ramped in 2 s). The downhill track carries more load and sinks deeper. At the steer ratio of the
# steady turn (--set drive.prescribed_speeds.left_belt_speed_mps.to=0.466128) the hull slides downhill
# past 30 deg of side-slip and the run ends `unstable` (spin-out): tan(phi) = 0.55 of the loam against
# mu = 0.8 of hard ground, where the same turn holds.
name: "M113 on sandy loam: turn on a 15 deg side slope"
vehicle: ../vehicles/m113.yaml
terrain: ../terrain/m113_hard_ground.yaml
soil: ../soils/sandy_loam.yaml
slope: {angle_deg: 15, ascent_direction_deg: 90}
contact:
  model: soft_soil
  soft_soil: {cells_along: 1, cells_across: 2}
duration_s: 15
load_transfer: quasi_static
drive:
  type: prescribed_speeds
  prescribed_speeds:
    left_belt_speed_mps: {type: ramp, t0_s: 0, t1_s: 2, from: 0, to: 1.602938}
    right_belt_speed_mps: {type: ramp, t0_s: 0, t1_s: 2, from: 0, to: 3.205875}
    drive_wheel_radius_m: 0.249
output:
  interval_s: 0.05
