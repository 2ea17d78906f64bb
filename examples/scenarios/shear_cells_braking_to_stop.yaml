# Braking to a stop: straight running at 5 m/s, at 1 s both belts are brought to zero in 0.3 s and
# held. The hull skids about v^2 / (2 mu g) = 1.6 m, stops, and stays (no creep at rest).
name: "shear_cells: braking to a stop"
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
duration_s: 6
initial:
  speed_mps: 5.0
load_transfer: quasi_static
drive:
  type: prescribed_speeds
  prescribed_speeds:
    left_belt_speed_mps: {type: ramp, t0_s: 1.0, t1_s: 1.3, from: 5.0, to: 0.0}
    right_belt_speed_mps: {type: ramp, t0_s: 1.0, t1_s: 1.3, from: 5.0, to: 0.0}
output:
  interval_s: 0.01
