# Li & Tang 2015, case study: the Table 1 vehicle on a grade E random road over sandy loam, sprocket
# speed a cubic STEP from 0 to 67 rad/s over 0-6 s (60 km/h track speed), then constant; 20 s.
# Li & Tang reports a peak vertical CoG acceleration of 5.808 m/s^2 (RecurDyn 5.938); docs/ride.md
# compares this model over many road seeds.
name: "Ride: grade E road, sandy loam, 60 km/h (Li & Tang 2015)"
description: Vertical acceleration of the hull and sprocket tractive force on soft random terrain
model: ride
vehicle: ../vehicles/li_tang_2015.yaml
duration_s: 20
ground:
  type: soft
  soil: ../soils/sandy_loam.yaml
  road: iso8608
  iso8608:
    iso_class: E
    seed: 1
  sample_spacing_m: 0.02
drive:
  max_sprocket_speed_radps: 67
  ramp_time_s: 6
  slip: 0.05                 # assumed (Li & Tang's value is lost in the text)
integrator:
  method: fixed_rk4
  fixed_step_s: 0.004        # converged to ~1 % in RMS acceleration (docs/ride.md)
output:
  interval_s: 0.005
