"""trackdyn from Python: the steady-state and transient models with NumPy arrays out.

    import trackdyn
    r = trackdyn.steady_sweep("examples/vehicles/cvrt.yaml", steer_ratios=[1.3, 2, 7.5])
    run = trackdyn.run("examples/scenarios/brake_turn_kb1.3.yaml")
"""
from ._trackdyn import (ConfigError, load_vehicle, run, schema, slew_moment, slip_radius, steady_sweep,  # noqa: F401
                        track_force)
