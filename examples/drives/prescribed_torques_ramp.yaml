# Drive-wheel torques prescribed in time (illustrative values): both sides ramp up to 1500 N m over
# 2 s; from 4 s the left torque follows a table down to a braking -500 N m.
type: prescribed_torques
prescribed_torques:
  wheel_inertia_kgm2: 12.0         # assumed: engine and transmission share reduced to one drive wheel
  drive_wheel_radius_m: 0.275
  left_torque_Nm:
    type: table
    t_s: [0.0, 2.0, 4.0, 5.0]
    values: [0.0, 1500.0, 1500.0, -500.0]
  right_torque_Nm:
    type: ramp
    t0_s: 0.0
    t1_s: 2.0
    from: 0.0
    to: 1500.0
