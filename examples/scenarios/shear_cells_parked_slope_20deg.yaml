# Parked on a 20 deg slope, facing uphill, both belts held, mu = 0.8. The shear states take up
# m g sin(20 deg) like a spring after ~1.5 cm; then the hull does not move (the velocity-regularised
# track module creeps downhill at v_reg tan(20 deg) / mu instead).
name: "shear_cells: parked on a 20 deg slope"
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
duration_s: 60
slope:
  angle_deg: 20
  ascent_direction_deg: 0
load_transfer: quasi_static
drive:
  type: prescribed_speeds
  prescribed_speeds:
    left_belt_speed_mps: {type: constant, value: 0.0}
    right_belt_speed_mps: {type: constant, value: 0.0}
output:
  interval_s: 0.1
