# The transient model needs the yaw radius of gyration, which this vehicle file lacks.
name: vehicle without yaw inertia
vehicle: vehicle_no_inertia.yaml
terrain: ../../examples/terrain/gerbert_olsson_1982.yaml
drive:
  type: prescribed_speeds
  prescribed_speeds:
    left_belt_speed_mps: {type: constant, value: 1.0}
    right_belt_speed_mps: {type: constant, value: 1.5}
