# A tightening turn of the Gerbert & Olsson vehicle; with --set vehicle.cog.height_m=1.2 (B/2h = 0.67 < mu)
# it tips over before it slides: a terminal verdict for the C interface and FMU tests.
vehicle: ../../examples/vehicles/gerbert_olsson_1982.yaml
terrain: ../../examples/terrain/gerbert_olsson_1982.yaml
duration_s: 20
initial: {speed_mps: 1.25}
load_transfer: quasi_static
stability: {max_side_slip_deg: 80}
drive:
  type: prescribed_speeds
  prescribed_speeds:
    left_belt_speed_mps: {type: ramp, t0_s: 0, t1_s: 20, from: 1.25, to: 6}
    right_belt_speed_mps: {type: ramp, t0_s: 0, t1_s: 20, from: 1.25, to: 9}
