# Drawbar pull on a slope: the M113 climbs straight up a slope on sandy loam (soft_soil contact) with its
# belts at 3 m/s (ramped in 2 s). In the steady climb the tracks' drawbar pull balances the weight
# component m g sin(slope): sweeping the slope (examples/studies/soft_soil_drawbar_pull_vs_slip.yaml)
# gives drawbar pull against slip for each soil.
name: "M113 on sandy loam: straight climb of a 10 deg slope at 3 m/s belt speed"
vehicle: ../vehicles/m113.yaml
terrain: ../terrain/m113_hard_ground.yaml
soil: ../soils/sandy_loam.yaml
slope: {angle_deg: 10, ascent_direction_deg: 0}
contact:
  model: soft_soil
  soft_soil: {cells_along: 1, cells_across: 2}
duration_s: 15
load_transfer: quasi_static
drive:
  type: prescribed_speeds
  prescribed_speeds:
    left_belt_speed_mps: {type: ramp, t0_s: 0, t1_s: 2, from: 0, to: 3.0}
    right_belt_speed_mps: {type: ramp, t0_s: 0, t1_s: 2, from: 0, to: 3.0}
    drive_wheel_radius_m: 0.249
output:
  interval_s: 0.05
