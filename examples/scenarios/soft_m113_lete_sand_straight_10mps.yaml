# M113 on LETE sand (soft_soil contact): straight acceleration from rest to 10 m/s, belts ramped to
# 10.5 m/s over 8 s. The other soils: --set soil=../soils/sandy_loam.yaml (or snow_us.yaml).
# Sinkage, compaction resistance, slip and drawbar pull per track: docs/soft_soil.md.
name: "M113 on LETE sand: straight acceleration to 10 m/s"
vehicle: ../vehicles/m113.yaml
terrain: ../terrain/m113_hard_ground.yaml
soil: ../soils/lete_sand.yaml
contact:
  model: soft_soil
  soft_soil: {cells_along: 1, cells_across: 2}
duration_s: 12
load_transfer: quasi_static
drive:
  type: prescribed_speeds
  prescribed_speeds:
    left_belt_speed_mps: {type: ramp, t0_s: 0, t1_s: 8, from: 0, to: 10.5}
    right_belt_speed_mps: {type: ramp, t0_s: 0, t1_s: 8, from: 0, to: 10.5}
    drive_wheel_radius_m: 0.249
output:
  interval_s: 0.05
