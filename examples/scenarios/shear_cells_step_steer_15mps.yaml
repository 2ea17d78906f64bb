# Step steer at 15 m/s: straight running, at 1 s the belts step to 15 -+ 0.2159 m/s (a belt-speed
# difference for about 3 m/s^2 of kinematic lateral acceleration, dV = a B / V). Yaw rate, side-slip
# and track forces are outputs.
name: "shear_cells: step steer at 15 m/s"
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
  speed_mps: 15
load_transfer: quasi_static
drive:
  type: prescribed_speeds
  prescribed_speeds:
    left_belt_speed_mps: {type: step, t0_s: 1.0, before: 15, after: 14.7841}
    right_belt_speed_mps: {type: step, t0_s: 1.0, before: 15, after: 15.2159}
output:
  interval_s: 0.01
