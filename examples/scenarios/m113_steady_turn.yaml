# M113 steady turn with the sprocket speeds held at 1.872 rad/s (inner, left) and 12.875 rad/s (outer),
# sprocket pitch radius 0.249 m: belt speeds 0.466128 and 3.205875 m/s, ramped up from rest in 2 s.
# Compare the contact models with --set contact.model=track_module / bristle (docs/shear_cells.md).
name: "M113 steady turn (sprocket speeds 1.872 / 12.875 rad/s)"
vehicle: ../vehicles/m113.yaml
terrain: ../terrain/m113_hard_ground.yaml
contact:
  model: shear_cells
  shear_cells:
    shear_modulus_m: 0.02
    damping_ratio: 0.5
    cells_along: 1
    cells_across: 2
    formulation: transport
    pressure_spread: tributary
duration_s: 30
load_transfer: quasi_static
drive:
  type: prescribed_speeds
  prescribed_speeds:
    left_belt_speed_mps: {type: ramp, t0_s: 0, t1_s: 2, from: 0, to: 0.466128}
    right_belt_speed_mps: {type: ramp, t0_s: 0, t1_s: 2, from: 0, to: 3.205875}
    drive_wheel_radius_m: 0.249
output:
  interval_s: 0.05
