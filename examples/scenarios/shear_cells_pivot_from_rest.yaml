# Pivot turn from rest on the shear_cells contact model: the belts ramp from zero to -1 m/s (left) and
# +1 m/s (right) in 1 s. The belt speeds pass through zero at the start: the classic contact-time
# formula (distance / belt speed) is singular there, the transported shear states are not.
name: "shear_cells: pivot turn from rest"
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
load_transfer: quasi_static
drive:
  type: prescribed_speeds
  prescribed_speeds:
    left_belt_speed_mps: {type: ramp, t0_s: 0, t1_s: 1, from: 0, to: -1.0}
    right_belt_speed_mps: {type: ramp, t0_s: 0, t1_s: 1, from: 0, to: 1.0}
output:
  interval_s: 0.01
