# Lane change at 10 m/s: the belt-speed difference ramps to +0.6 m/s (left turn), holds, reverses to
# -0.6 m/s, holds and returns to zero (table schedules, linear between points).
name: "shear_cells: lane change at 10 m/s"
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
  speed_mps: 10.0
load_transfer: quasi_static
drive:
  type: prescribed_speeds
  prescribed_speeds:
    left_belt_speed_mps:
      type: table
      t_s: [0, 1.0, 1.3, 2.2, 2.8, 3.7, 4.0, 10]
      values: [10, 10, 9.7, 9.7, 10.3, 10.3, 10, 10]
    right_belt_speed_mps:
      type: table
      t_s: [0, 1.0, 1.3, 2.2, 2.8, 3.7, 4.0, 10]
      values: [10, 10, 10.3, 10.3, 9.7, 9.7, 10, 10]
output:
  interval_s: 0.01
