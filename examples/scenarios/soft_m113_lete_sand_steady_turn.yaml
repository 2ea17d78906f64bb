# M113 on LETE sand (soft_soil contact) with the sprocket speeds of the hard-ground steady turn
# (m113_steady_turn.yaml): 1.872 rad/s inner (left), 12.875 rad/s outer, ramped up from rest in 2 s.
# Compare with the hard ground: --set contact.model=shear_cells (docs/soft_soil.md).
name: "M113 steady turn on LETE sand (sprocket speeds 1.872 / 12.875 rad/s)"
vehicle: ../vehicles/m113.yaml
terrain: ../terrain/m113_hard_ground.yaml
soil: ../soils/lete_sand.yaml
contact:
  model: soft_soil
  soft_soil:
    cells_along: 1
    cells_across: 2
duration_s: 20
load_transfer: quasi_static
drive:
  type: prescribed_speeds
  prescribed_speeds:
    left_belt_speed_mps: {type: ramp, t0_s: 0, t1_s: 2, from: 0, to: 0.466128}
    right_belt_speed_mps: {type: ramp, t0_s: 0, t1_s: 2, from: 0, to: 3.205875}
    drive_wheel_radius_m: 0.249
output:
  interval_s: 0.05
