# Start from standstill: both belts ramp from zero to 3 m/s in 2 s.
name: "shear_cells: start from standstill"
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
duration_s: 8
load_transfer: quasi_static
drive:
  type: prescribed_speeds
  prescribed_speeds:
    left_belt_speed_mps: {type: ramp, t0_s: 0, t1_s: 2, from: 0, to: 3.0}
    right_belt_speed_mps: {type: ramp, t0_s: 0, t1_s: 2, from: 0, to: 3.0}
output:
  interval_s: 0.01
