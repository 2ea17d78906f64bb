# A belt-speed table whose times go backwards: must be rejected with the field named.
name: bad table
vehicle: ../../examples/vehicles/gerbert_olsson_1982.yaml
terrain: ../../examples/terrain/gerbert_olsson_1982.yaml
duration_s: 5
drive:
  type: prescribed_speeds
  prescribed_speeds:
    left_belt_speed_mps: {type: table, t_s: [0, 2, 1], values: [0, 1, 2]}
    right_belt_speed_mps: {type: constant, value: 1.0}
