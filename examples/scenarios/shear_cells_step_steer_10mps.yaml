# Step steer at 10 m/s: straight running, at 1 s the belts step to 10 -+ 0.32385 m/s (a belt-speed
# difference for about 3 m/s^2 of kinematic lateral acceleration, dV = a B / V). Yaw rate, side-slip
# and track forces are outputs.
name: "shear_cells: step steer at 10 m/s"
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
duration_s: 10
initial:
  speed_mps: 10
load_transfer: quasi_static
drive:
  type: prescribed_speeds
  prescribed_speeds:
    left_belt_speed_mps: {type: step, t0_s: 1.0, before: 10, after: 9.67615}
    right_belt_speed_mps: {type: step, t0_s: 1.0, before: 10, after: 10.32385}
output:
  interval_s: 0.01
