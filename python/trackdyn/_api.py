"""The trackdyn API: thin wrappers over the compiled module that accept paths, dicts and dict overrides."""
import contextlib as _contextlib
import warnings as _warnings

from . import _inputs
from . import _results
from . import _trackdyn as _native
from ._results import UnknownName  # noqa: F401  (trackdyn.UnknownName)

ConfigError = _native.ConfigError
ScenarioImpossible = _native.ScenarioImpossible


class PlausibilityWarning(UserWarning):
    """A valid input value outside its plausible range, e.g. a gauge of 1600 m (millimetres for metres?).

    Issued through Python's ``warnings`` module by every function that reads inputs (also listed in each
    result's ``warnings``), so ``python -W error::trackdyn.PlausibilityWarning`` or
    ``warnings.catch_warnings()`` work; ``strict=True`` (the CLI's ``--strict``) makes it a ConfigError
    before anything runs.
    """


def _warn(texts, stacklevel=3):
    seen = set()
    for text in texts:
        if text not in seen:
            seen.add(text)
            _warnings.warn(text, PlausibilityWarning, stacklevel=stacklevel)


@_contextlib.contextmanager
def _loading(strict):
    """Inputs read on this thread inside the block: their warnings are issued after it (errors if strict)."""
    scope = _native.Loading(bool(strict))
    with scope:
        yield scope
    _warn(scope.warnings, stacklevel=5)  # _warn, this generator, contextlib, the API function, its caller
__version__ = _native.__version__  # the CMake project version
__git_commit__ = _native.__git_commit__  # the commit built from ("" when not built from a checkout)

_SCENARIO_ARG = """scenario: a scenario file (str or pathlib.Path), or the scenario as a dict (the same fields as the
            YAML file; its ``vehicle`` and ``terrain`` may be file names or dicts of their own).
            Relative file names inside a dict resolve against ``base_dir`` (default: the current folder)."""
_OVERRIDES_ARG = """overrides: changes applied after reading, by dotted path: a dict such as
            ``{"drive.cletrac.brake_factor": 1.4, "vehicle.cog.x_m": 0.2}``, or ``"path=value"`` strings (as
            the CLI's ``--set``). ``vehicle.``/``terrain.`` paths go to the scenario's vehicle and terrain.
        strict: True turns plausibility warnings (a valid value outside its plausible range) into a
            ConfigError, as the CLI's ``--strict``; otherwise they are issued as
            ``trackdyn.PlausibilityWarning`` and listed in the result's ``warnings``."""


def _doc(text):
    def wrap(f):
        f.__doc__ = text.replace("{scenario}", _SCENARIO_ARG).replace("{overrides}", _OVERRIDES_ARG)
        return f
    return wrap


@_doc("""Run one transient scenario (any model) and return its results.

    Args:
        {scenario}
        {overrides}
        output_interval_s: time between output rows in s (default: the scenario's ``output.interval_s``;
            0: only t = 0, events and the end).
        columns: names of the outputs to return (default: every declared output; ``t_s`` always comes).
        base_dir: folder for relative file names inside a dict scenario.

    Returns:
        dict with
          ``series``: {column name: numpy array}, ``t_s`` in s first, then every declared output in the
              units of ``units`` (SI, e.g. ``yaw_rate_radps`` in rad/s, ``side_slip_deg`` in deg, as in
              timeseries.csv); mode columns are arrays of mode names;
          ``units``: {column name: unit}; ``columns``: [{name, unit, doc}] in CSV order;
          ``status``: "completed", "unstable" (the model's monitor judged the run unstable, e.g. spin-out),
              "integrator_failed", or "impossible" (nothing simulated: e.g. no stationary circle for the
              calibration; ``message`` says why);
          ``message``: why, for any status but completed;
          ``events``: [{t_s, what, mode, state: {state name: value}}] (e.g. "brake locked");
          ``verdict``: {unstable, since_s (s, None if never), reason, indicator, indicator_max};
          ``summary``: the model's summary statistics as in summary.json, e.g. ``side_slip_deg_max_abs``
              (None where a statistic has no sample); an output that became infinite makes the status
              "integrator_failed", as in the CLI;
          ``t_end_s``, ``final_state``, ``final_mode``, ``solver`` (steps, rhs_evaluations);
          ``name``, ``scenario`` (its file or "<dict>"), ``model``, ``report`` (calibration lines);
          ``inputs``: the validated scenario, vehicle and terrain (and calibration) as dicts;
          ``overrides``: the overrides as "path=value" strings;
          ``warnings``: the plausibility warnings of the inputs (also issued as PlausibilityWarning).

    Raises:
        ConfigError (a ValueError): bad input, naming the file (or "<dict>") and the dotted field.

    The GIL is released while the scenario is prepared and simulated.
    """)
def run(scenario, overrides=None, *, output_interval_s=None, columns=None, base_dir=None, strict=False):
    doc = _inputs.document(scenario, "scenario", base_dir=base_dir)
    ov = _inputs.overrides(overrides)
    r = _native.run_batch([doc], [ov], output_interval_s, None if columns is None else list(columns), 1,
                          bool(strict))[0]
    r["overrides"] = ov
    _warn(r["warnings"])
    return _run_result(r)


def _run_result(r):
    r = _results.RunResult(r)
    r["series"] = _results.Outputs(r["series"])
    r["units"] = _results.Outputs(r["units"])
    r["summary"] = _results.Table(r["summary"])
    r["memory_maps"] = _results.Table({k: _results.Outputs(v) for k, v in r.get("memory_maps", {}).items()})
    return r


def run_batch(scenarios, overrides_list=None, *, threads=None, output_interval_s=None, columns=None, base_dir=None,
              strict=False):
    """Run many transient scenarios on C++ threads; results in input order, identical to running them one by one.

    Args:
        scenarios: list of scenarios, each a file (str or pathlib.Path) or a dict (see ``run``). Dicts are
            named ``scenarios[i]`` in error messages.
        overrides_list: None, or one overrides entry per scenario (each a dict or "path=value" strings,
            see ``run``).
        threads: worker threads (default None: all cores). The results do not depend on it.
        output_interval_s, columns, base_dir: as for ``run``; ``columns`` keeps memory small for large
            batches and computes only what is kept (e.g. ``columns=["yaw_rate_radps"]``).
        strict: True makes plausibility warnings ConfigErrors (the CLI's ``--strict``); otherwise each
            distinct warning is issued once as PlausibilityWarning and listed in its results' ``warnings``.

    Returns:
        list of result dicts as returned by ``run``.

    Raises:
        ConfigError: the first bad scenario (lowest index); no results are returned then.

    The GIL is released while the cases run; each case is prepared and run on a worker thread, with each
    file parsed once per thread and stationary calibrations shared among the cases that have the same,
    and the worker holds the GIL only to turn its finished case into Python objects.
    """
    scenarios = list(scenarios)
    docs = [_inputs.document(s, "scenarios[%d]" % i, label="scenarios[%d]" % i, base_dir=base_dir)
            for i, s in enumerate(scenarios)]
    if overrides_list is None:
        ov = []
    else:
        ov = [_inputs.overrides(o) for o in overrides_list]
        if len(ov) != len(docs):
            raise ValueError(f"overrides_list: expected {len(docs)} entries (one per scenario), got {len(ov)}")
    results = _native.run_batch(docs, ov, output_interval_s, None if columns is None else list(columns),
                                0 if threads is None else int(threads), bool(strict))
    for i, r in enumerate(results):
        r["overrides"] = ov[i] if ov else []
    _warn([w for r in results for w in r["warnings"]])
    return [_run_result(r) for r in results]


def _cli_capturing_stderr(argv):
    """Runs the command-line tool in this process; returns (exit code, what it wrote to stderr)."""
    import os
    import sys
    import tempfile
    # As `python -m trackdyn`: a --plot runs this interpreter with this package.
    os.environ["TRACKDYN_PYTHON"] = sys.executable
    os.environ["TRACKDYN_PYTHONPATH"] = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    sys.stderr.flush()
    with tempfile.TemporaryFile() as err:
        saved = os.dup(2)
        try:
            os.dup2(err.fileno(), 2)
            rc = _native.cli_main(["trackdyn"] + [str(a) for a in argv], "strict=True")
        finally:
            os.dup2(saved, 2)
            os.close(saved)
        err.seek(0)
        return rc, err.read().decode("utf-8", "replace")


def _table_from_csv(path, columns):
    """sweep.csv as {column: numpy array}: float arrays (empty cells NaN) where every cell is a number or
    empty, arrays of str otherwise (status, message, final_mode, text inputs)."""
    import csv
    import numpy as np
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    table = {}
    for k, name in enumerate(header):
        cells = [r[k] for r in body]
        try:
            table[name] = np.array([float(c) if c != "" else np.nan for c in cells], dtype=float)
        except ValueError:
            table[name] = np.array(cells, dtype=str)
    if columns and [c["name"] for c in columns] != header:
        raise RuntimeError("sweep.csv and sweep.json disagree on the columns")
    return table


def sweep(study, *, out=None, threads=0, plot=False, strict=False):
    """Run a sweep study (as ``trackdyn sweep STUDY.yaml``: a grid, list or Latin hypercube over any
    ``--set`` path; format in docs/sweep.md) and return its table.

    Args:
        study: the study file (str or pathlib.Path).
        out: folder for sweep.csv, sweep.json and the echoed scenario (default: a temporary folder,
            removed afterwards).
        threads: worker threads (0 or None: every core). The table does not depend on it.
        plot: also write the summary plots into ``out`` (needs ``out``).
        strict: plausibility warnings are errors (the CLI's ``--strict``); otherwise the base scenario's
            are issued as PlausibilityWarning (each case's are in the table's ``warnings`` column).

    Returns:
        dict with
          ``table``: {column: numpy array}, one entry per case in case order: ``case``, the swept inputs,
              ``status`` ("completed", "unstable", "integrator_failed", "impossible", "bad_input"),
              ``message``, the verdict, the summary statistics, first event times, final states, ``steps``...
              Numeric columns are float arrays (NaN where a case has no value), text columns arrays of str;
          ``units``: {column: unit}; ``columns``: [{name, unit, doc}] in table order;
          ``status_counts``: {status: number of cases}; ``wall_s``; ``study``: the study as read;
          ``json``: all of sweep.json (provenance, scenario file, model, threads).

    Raises:
        ConfigError: a bad study or scenario (the message names the file and the field); nothing is run.
        RuntimeError: any other failure of the tool (its message is included).

    Numbers in the table are the CSV's (7 significant digits), as a CLI user reads them.
    """
    import json
    import os
    import shutil
    import tempfile
    if plot and out is None:
        raise ValueError("plot=True needs an out folder")
    folder = str(out) if out is not None else tempfile.mkdtemp(prefix="trackdyn_sweep_")
    try:
        argv = ["sweep", os.fspath(study), "--out", folder, "-q"]
        if threads:
            argv += ["--threads", int(threads)]
        if plot:
            argv.append("--plot")
        if strict:
            argv.append("--strict")
        rc, err = _cli_capturing_stderr(argv)
        if rc == 2:
            raise ConfigError(err.strip() or "trackdyn sweep: bad input")
        if rc not in (0,):
            raise RuntimeError(f"trackdyn sweep failed (exit {rc}): {err.strip()}")
        with open(os.path.join(folder, "sweep.json")) as f:
            meta = json.load(f)
        columns = meta.get("columns", [])
        _warn(meta.get("warnings", []))
        return _results.SweepResult({
            "table": _results.Table(_table_from_csv(os.path.join(folder, meta.get("results_file", "sweep.csv")),
                                                    columns)),
            "units": _results.Table({c["name"]: c["unit"] for c in columns}),
            "columns": columns,
            "status_counts": meta.get("status_counts", {}),
            "wall_s": meta.get("wall_s"),
            "study": meta.get("study"),
            "warnings": meta.get("warnings", []),
            "json": meta,
        })
    finally:
        if out is None:
            shutil.rmtree(folder, ignore_errors=True)


def steady_sweep(vehicle, steer_ratios=None, radii_m=None, *, speed_mps=1.0, gradient_deg=0.0, acceleration_mps2=0.0,
                 available_power_kW=None, terrain=None, mu=None, srr=None, overrides=None, strict=False):
    """Steady-state low-speed skid steer (Merritt/Steeds RMCS method; Purdy & Wormell 2004): one case per value.

    Args:
        vehicle: vehicle file (str or pathlib.Path) or dict.
        steer_ratios: outer/inner sprocket speed ratios n > 1 (-), or
        radii_m: radii of turn to the vehicle centre-line in m (give exactly one of the two).
        speed_mps: vehicle speed along its path in m/s.
        gradient_deg: slope along the path in deg, uphill positive.
        acceleration_mps2: longitudinal acceleration in m/s^2.
        available_power_kW: prescribed sprocket power in kW: the acceleration it supports is solved.
        terrain: terrain file or dict (default: hard ground, mu = 0.8).
        mu: friction coefficient (-), replacing the terrain's.
        srr: specific rolling resistance (-), replacing the terrain's.
        overrides: ``vehicle.<path>`` / ``terrain.<path>`` changes (dict or "path=value" strings).
        strict: plausibility warnings are errors (the CLI's ``--strict``), else PlausibilityWarnings.

    Returns:
        dict: one numpy array per column of steady.csv (``units`` and ``docs`` give each column's unit and
        meaning, e.g. ``radius_m`` in m, ``torque_outer_Nm`` in N m, ``power_regenerative_W`` in W);
        cases that are not ok hold NaN (their requested steer ratio or radius stays); ``status`` and
        ``message`` per case; ``beyond_low_speed_validity`` (lateral acceleration > 3 m/s^2);
        ``geometric_ratio`` C/L; the validated ``vehicle`` and ``terrain``; ``warnings``.
    """
    def values(x):
        return [] if x is None else [float(v) for v in (x if hasattr(x, "__iter__") else [x])]
    power = None if available_power_kW is None else float(available_power_kW)
    with _loading(strict) as scope:
        r = _native.steady_sweep(
            _inputs.document(vehicle, "vehicle"), values(steer_ratios), values(radii_m), float(speed_mps),
            float(gradient_deg), float(acceleration_mps2), power,
            None if terrain is None else _inputs.document(terrain, "terrain"), None if mu is None else float(mu),
            None if srr is None else float(srr), _inputs.overrides(overrides))
        r["warnings"] = scope.warnings
    r["case"] = {"speed_mps": float(speed_mps), "gradient_deg": float(gradient_deg),
                 "acceleration_mps2": float(acceleration_mps2), "available_power_kW": power}
    r = _results.SteadyResult(r)
    r["units"] = _results.Table(r["units"])
    return r


@_doc("""The stationary circle with the steering brake locked (Gerbert & Olsson's calibration step).

    Args:
        {scenario}
            It needs a ``stationary_calibration`` group (and a Cletrac drive).
        {overrides}

    Returns:
        dict of the circle: ``speed_mps`` (m/s), ``yaw_rate_radps`` (rad/s), ``radius_m`` (m),
        ``side_slip_deg`` (deg), ``track_force_inner_N``/``_outer_N`` (N), ``stationary_brake_torque_Nm`` and
        ``engine_torque_Nm`` (N m), ..., ``status`` ("stable", "unstable", "beyond_friction_limit", ...) and
        ``reason`` (empty when stable).
    """)
def stationary_circle(scenario, overrides=None, *, base_dir=None, strict=False):
    with _loading(strict):
        return _native.stationary_circle(_inputs.document(scenario, "scenario", base_dir=base_dir),
                                         _inputs.overrides(overrides))


@_doc("""The output columns a run of this scenario returns (and writes to timeseries.csv).

    Args:
        {scenario}
        {overrides}

    Returns:
        list of {name, unit, doc}, ``t_s`` first.
    """)
def columns(scenario, overrides=None, *, base_dir=None, strict=False):
    with _loading(strict):
        return _native.columns(_inputs.document(scenario, "scenario", base_dir=base_dir), _inputs.overrides(overrides))


@_doc("""The inputs of this scenario's model that ``Simulator.set_input`` can change during a run.

    Args:
        {scenario}
        {overrides}

    Returns:
        list of {name, unit, doc} (e.g. belt speeds in m/s for prescribed-speed drives).
    """)
def input_variables(scenario, overrides=None, *, base_dir=None, strict=False):
    with _loading(strict):
        return _native.inputs(_inputs.document(scenario, "scenario", base_dir=base_dir), _inputs.overrides(overrides))


@_doc("""Read and validate a scenario (and its vehicle and terrain) without running it.

    Args:
        {scenario}
        {overrides}

    Returns:
        dict with ``scenario``, ``vehicle``, ``terrain`` (and ``stationary_calibration`` when the scenario
        has one): every field with its value, in the units of ``schema()``.
    """)
def load_scenario(scenario, overrides=None, *, base_dir=None, strict=False):
    with _loading(strict):
        return _native.scenario_inputs(_inputs.document(scenario, "scenario", base_dir=base_dir),
                                       _inputs.overrides(overrides))


def load_vehicle(vehicle, overrides=None, *, strict=False):
    """Read and validate a vehicle (file path or dict) with optional overrides; every field as a dict.

    Units are those of the field names (``mass_kg`` in kg, ``track.gauge_m`` in m; see ``schema("vehicle")``).
    Overrides use the vehicle's own paths (``{"track.gauge_m": 1.8}``). Values outside their plausible
    range are PlausibilityWarnings (ConfigErrors with ``strict=True``).
    """
    with _loading(strict):
        return _native.load_vehicle(_inputs.document(vehicle, "vehicle"), _inputs.overrides(overrides))


def load_terrain(terrain, overrides=None, *, strict=False):
    """Read and validate a terrain (file path or dict) with optional overrides; every field as a dict."""
    with _loading(strict):
        return _native.load_terrain(_inputs.document(terrain, "terrain"), _inputs.overrides(overrides))


def schema(which, model=None):
    """The parameter table of a file format, as ``trackdyn schema WHICH [--model MODEL]`` prints it.

    Args:
        which: "vehicle", "terrain", "soil", "scenario", "study", "steady-case", "drive", "contact",
            "ground" (or "road"); ``trackdyn.schemas()`` lists them.
        model: the transient model ("planar", "ride"): vehicle, scenario, drive... differ between models
            (default: planar, or the model that has the format, e.g. ride for "soil").

    Returns:
        {dotted path: {type, unit, default, range, plausible, doc, required_by}}; ``required_by`` says
        which choices make an optional field or group required ("required with contact.model shear_cells
        or soft_soil"), empty when none do.
    """
    return _native.schema(which, model or "")


def schemas():
    """The formats ``schema()`` and ``trackdyn schema`` describe: {name: what it is}."""
    return _native.schemas()


def models():
    """The transient models a scenario's ``model:`` can name: {name: description}."""
    return _native.models()


def track_force(beta):
    """Non-dimensional track force X'(beta) = beta asinh(1/|beta|) of one track (RMCS method), beta the slip radius (-).

    A float for a float; a numpy array (any shape, computed in C++) for an array or list."""
    return _native.track_force(beta)


def slew_moment(beta):
    """Non-dimensional slew moment M'(beta) = [sqrt(1+beta^2) - beta^2 asinh(1/|beta|)] / 2 of one track (-).

    A float for a float; a numpy array for an array or list."""
    return _native.slew_moment(beta)


def slip_radius(track_force):
    """The slip radius beta (-) for a non-dimensional track force X' in [-1, 1] (inverse of track_force).

    A float for a float; a numpy array for an array or list."""
    return _native.slip_radius(track_force)


class Simulator(_native.Simulator):
    """A scenario's model under the step API: integrate to any time, change inputs, read outputs.

        sim = trackdyn.Simulator("examples/scenarios/brake_turn_kb1.3.yaml")
        sim.initialize()
        while sim.time < sim.duration_s and sim.advance_to(sim.time + 0.1):
            print(sim.time, sim.output("yaw_rate_radps"))

    Mirrors the C++ ``trackdyn::sim::Simulator``: the same integrator (the scenario's ``integrator``
    group), events and stability monitor as ``run()``, so stepping to the end gives run()'s values to
    the integrator's tolerance. Times are in s, outputs and inputs in the units of ``output_variables``
    and ``input_variables``. ``advance_to`` releases the GIL.

    Args:
        scenario: a scenario file (str or pathlib.Path) or dict (see ``trackdyn.run``).
        overrides: dict or "path=value" strings (see ``trackdyn.run``).
        base_dir: folder for relative file names inside a dict scenario.
        strict: plausibility warnings are errors (the CLI's ``--strict``), else PlausibilityWarnings
            (also in ``warnings``).

    Raises:
        ConfigError: bad input. ScenarioImpossible (a RuntimeError): the scenario cannot run for a physical
        reason found while preparing it (e.g. no stationary circle for its calibration).
    """

    def __init__(self, scenario, overrides=None, *, base_dir=None, strict=False):
        """Prepare the scenario (file or dict, with overrides); call initialize() before advancing."""
        with _loading(strict):
            super().__init__(_inputs.document(scenario, "scenario", base_dir=base_dir), _inputs.overrides(overrides))

    def output(self, name):
        """One declared output at the current time, in its unit (``output_variables``); an unknown name
        raises trackdyn.UnknownName (a KeyError) with the closest names."""
        names = [v["name"] for v in self.output_variables]
        if name not in names:
            raise _results.unknown("output", name, names)
        return super().output(name)

    def __repr__(self):
        return f"<trackdyn.Simulator {self.name!r} ({self.model}) t = {self.time:g} s, {self.status}>"
