"""trackdyn: tracked-vehicle steering and ride dynamics, from Python.

Every analysis of the command-line tool, with NumPy arrays out and SI units (the unit is in each name
or listed beside it):

    import trackdyn
    r = trackdyn.run("examples/scenarios/brake_turn_kb1.3.yaml", overrides={"drive.cletrac.brake_factor": 1.4})
    r["series"]["yaw_rate_radps"], r["units"]["yaw_rate_radps"], r["events"], r["verdict"], r["status"]

    s = trackdyn.steady_sweep("examples/vehicles/cvrt.yaml", steer_ratios=[1.3, 2, 7.5])
    runs = trackdyn.run_batch([scenario] * 100, [{"initial.speed_mps": v} for v in speeds], threads=2)
    t = trackdyn.sweep("examples/studies/spin_out_map.yaml")["table"]   # t["status"], t["drive.cletrac.brake_factor"]
    sim = trackdyn.Simulator(scenario); sim.initialize(); sim.advance_to(1.0); sim.outputs()

    trackdyn.plot.run(r, "out/")          # the CLI's --plot figures, from a result or an output folder

Inputs are files (str or pathlib.Path) or dicts; overrides are dicts {"dotted.path": value} or
"path=value" strings. Bad input raises trackdyn.ConfigError (a ValueError) naming the file (or "<dict>")
and the field. `python -m trackdyn ARGS` is the command-line tool. User guide: docs/python.md.
"""
import importlib as _importlib

try:
    _importlib.import_module(__name__ + "._trackdyn")  # the compiled module
except ModuleNotFoundError as e:  # a build without it (e.g. under the sanitizers): only trackdyn.plot works
    if e.name != __name__ + "._trackdyn":
        raise
    _missing = e

    def __getattr__(name):
        raise ImportError(f"trackdyn.{name} needs the compiled module trackdyn._trackdyn, which is not built here "
                          "(pip install . or a CMake build with python3-dev and pybind11-dev); only trackdyn.plot "
                          "works without it") from _missing
else:
    from ._api import (ConfigError, PlausibilityWarning, ScenarioImpossible, Simulator,  # noqa: F401
                       UnknownName, __git_commit__, __version__, columns, input_variables, load_scenario,
                       load_terrain, load_vehicle, models, run, run_batch, schema, schemas, slew_moment,
                       slip_radius, stationary_circle, steady_sweep, sweep, track_force)
    from . import plot  # noqa: F401

__all__ = ["ConfigError", "PlausibilityWarning", "ScenarioImpossible", "Simulator", "UnknownName", "__version__",
           "columns", "input_variables", "load_scenario", "load_terrain", "load_vehicle", "models", "plot", "run",
           "run_batch", "schema", "schemas", "slew_moment", "slip_radius", "stationary_circle", "steady_sweep",
           "sweep", "track_force"]
