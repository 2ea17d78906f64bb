# From standstill the belts ramp to 3 m/s in 1 s; the vehicle runs straight until 5 s, when the right
# belt ramps up to 4.5 m/s (U = 1.5) and the vehicle settles into a steady turn. Straight running with
# the regularised Coulomb law is stiff for an explicit method (the slip stays inside the regularisation
# band): the benchmark of the implicit integrator.
name: "Start from rest, then a steady turn"
vehicle: ../vehicles/gerbert_olsson_1982.yaml
terrain: ../terrain/gerbert_olsson_1982.yaml
duration_s: 10
load_transfer: none
contact:
  friction_law: linear_saturated
  regularisation_speed_mps: 0.01
drive:
  type: prescribed_speeds
  prescribed_speeds:
    left_belt_speed_mps: {type: ramp, t0_s: 0, t1_s: 1, from: 0, to: 3}
    right_belt_speed_mps: {type: table, t_s: [0, 1, 5, 5.5], values: [0, 3, 3, 4.5]}
integrator:
  max_step_s: 0.5
output:
  interval_s: 0.01
