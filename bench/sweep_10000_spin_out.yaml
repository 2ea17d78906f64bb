# The timed sweep of issue 19 item 4: the spin-out map refined to 10 000 brake turns of Gerbert & Olsson's
# vehicle (100 brake factors 1.1-2.09 x 100 entry speeds 3-7.95 m/s), the torques calibrated on the 4 m/s
# stationary circle. Below kb = 1.2 the drum never locks and keeps slipping against the regularised
# inner track: with integrator.method dopri5 those cases cost ~75 000 right-hand sides each, with auto
# about what a locking case costs. `time trackdyn sweep bench/sweep_10000_spin_out.yaml --threads 2 -q
# [--set integrator.method=dopri5] --out DIR`; the per-case costs are sweep.csv's rhs_evaluations.
name: "Timing: 10 000 brake turns over the spin-out map (kb x speed)"
scenario: ../examples/scenarios/brake_turn_kb1.4.yaml
sampling: grid
parameters:
  - path: drive.cletrac.brake_factor
    from: 1.1
    to: 2.09
    step: 0.01
  - path: initial.speed_mps
    from: 3.0
    to: 7.95
    step: 0.05
