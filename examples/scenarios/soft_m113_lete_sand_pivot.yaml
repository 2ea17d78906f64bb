# M113 on LETE sand (soft_soil contact): pivot turn from rest, belts counter-running at 1 m/s (ramped
# in 1 s). The tracks pass their own ruts every half turn; bulldozing resists the rotation.
# The other soils: --set soil=../soils/sandy_loam.yaml (or snow_us.yaml).
name: "M113 on LETE sand: pivot turn from rest"
vehicle: ../vehicles/m113.yaml
terrain: ../terrain/m113_hard_ground.yaml
soil: ../soils/lete_sand.yaml
contact:
  model: soft_soil
  soft_soil: {cells_along: 1, cells_across: 2}
duration_s: 10
load_transfer: quasi_static
drive:
  type: prescribed_speeds
  prescribed_speeds:
    left_belt_speed_mps: {type: ramp, t0_s: 0, t1_s: 1, from: 0, to: -1.0}
    right_belt_speed_mps: {type: ramp, t0_s: 0, t1_s: 1, from: 0, to: 1.0}
    drive_wheel_radius_m: 0.249
output:
  interval_s: 0.02
