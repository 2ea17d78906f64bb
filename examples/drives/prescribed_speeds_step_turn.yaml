# Kinematic steering input: both belts at 4 m/s, then at t = 1 s the left (inner) belt steps down to
# 4/1.5 m/s, i.e. the speed ratio U = 1.5 of the locked Cletrac brake (illustrative values).
type: prescribed_speeds
prescribed_speeds:
  left_belt_speed_mps:
    type: step
    t0_s: 1.0
    before: 4.0
    after: 2.6666666666666665
  right_belt_speed_mps:
    type: constant
    value: 4.0
