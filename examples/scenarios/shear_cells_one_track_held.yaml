# One track held at zero belt speed while the other drives up to 2 m/s: the held track's cells never
# leave the patch (no transport), their shear states follow the hull's yaw.
name: "shear_cells: one track held"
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
    left_belt_speed_mps: {type: constant, value: 0.0}
    right_belt_speed_mps: {type: ramp, t0_s: 0, t1_s: 1, from: 0, to: 2.0}
output:
  interval_s: 0.01
