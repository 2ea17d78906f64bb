"""What every plot shares: figures without pyplot, results from folders or from Python, events and the verdict."""
import csv
import json
import os

import numpy as np


def figure(nrows=1, ncols=1, figsize=(8, 4.5), **kw):
    """A Figure with constrained layout (no clipped titles or labels) and its axes; no pyplot state."""
    from matplotlib.figure import Figure
    fig = Figure(figsize=figsize, layout="constrained")
    return fig, fig.subplots(nrows, ncols, **kw)


def save(fig, out_dir, name, dpi=110):
    path = os.path.join(out_dir, name)
    fig.savefig(path, dpi=dpi)
    return path


def read_csv_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def read_table(path):
    """A CSV file of numbers as {column: numpy array} (empty cells NaN, text columns NaN)."""
    data = np.genfromtxt(path, delimiter=",", names=True, dtype=float, encoding="utf-8")
    data = np.atleast_1d(data)
    return {n: np.asarray(data[n], dtype=float) for n in data.dtype.names}


class Run:
    """One transient run, from an output folder (timeseries.csv + summary.json) or a trackdyn.run() result."""

    def __init__(self, series, units, info, out_dir=None):
        self.series = series
        self.units = units
        self.out_dir = out_dir
        self.model = info.get("model", "planar")
        inputs = info.get("inputs", info)
        self.scenario = inputs.get("scenario") if isinstance(inputs.get("scenario"), dict) else {}
        self.vehicle = inputs.get("vehicle") if isinstance(inputs.get("vehicle"), dict) else {}
        self.source = info.get("scenario_file") or ""  # the scenario's file, or "<dict>"
        self.events = [(float(e["t_s"]), e["what"]) for e in info.get("events", [])]
        self.verdict = info.get("verdict") or {}
        self.status = info.get("status", "")
        self.message = info.get("message", "")
        # --set overrides (the CLI's provenance; a Python result's "overrides")
        self.overrides = list(info.get("overrides") or (info.get("provenance") or {}).get("overrides") or [])
        self.columns = info.get("columns") or [{"name": n, "unit": units.get(n, "")} for n in series]
        # the model's memory maps ({name: {column: array}}, e.g. the rut map of a soft-soil run)
        maps = info.get("memory_maps") or {}
        self.memory_maps = {}
        for name, m in maps.items():
            if isinstance(m, dict) and "file" in m:  # an output folder's summary.json: read the CSV
                path = os.path.join(out_dir or "", m["file"])
                if out_dir and os.path.exists(path):
                    self.memory_maps[name] = read_table(path)
            elif isinstance(m, dict):
                self.memory_maps[name] = m

    @classmethod
    def load(cls, what, out_dir=None):
        if isinstance(what, Run):
            return what
        if isinstance(what, dict):  # a trackdyn.run() result
            info = dict(what)
            info["scenario_file"] = what.get("scenario", "")
            return cls(what["series"], what.get("units", {}), info, out_dir)
        folder = os.fspath(what)
        with open(os.path.join(folder, "summary.json")) as f:
            info = json.load(f)
        series = read_table(os.path.join(folder, "timeseries.csv"))
        units = {c["name"]: c.get("unit", "") for c in info.get("columns", [])}
        run = cls(series, units, info, folder)
        run.out_dir = out_dir or folder
        return run

    @property
    def name(self):
        """The scenario's own name, else its file's stem."""
        n = self.scenario.get("name")
        if n:
            return n
        src = self.source
        return os.path.splitext(os.path.basename(src))[0] if src and not src.startswith("<") else (src or "run")

    @property
    def label(self):
        """The name with the overrides the run was made with: a scenario's fixed name ("kb = 1.3") no longer
        describes it after --set drive.cletrac.brake_factor=1.5 or another vehicle."""
        return with_overrides(self.name, self.overrides)

    @property
    def title(self):
        """label for a title: the overrides on a line of their own."""
        return with_overrides(self.name, self.overrides, sep="\n")

    @property
    def vehicle_name(self):
        return self.vehicle.get("name", "")

    @property
    def unstable_since(self):
        v = self.verdict
        return v.get("since_s") if v.get("unstable") and v.get("since_s") is not None else None

    def status_line(self):
        return self.status + (f": {self.message}" if self.message else "")


def with_overrides(name, overrides, width=90, sep=" "):
    """ "name [with a=1, b=2]" (at most `width` characters of overrides, then "and N more"); sep="\n" puts
    the overrides on a line of their own (titles)."""
    if not overrides:
        return name
    shown, n = [], 0
    for o in overrides:
        if shown and n + len(o) > width:
            break
        shown.append(o)
        n += len(o) + 2
    rest = len(overrides) - len(shown)
    return f"{name}{sep}[with {', '.join(shown)}" + (f" and {rest} more" if rest else "") + "]"


def mark_events(ax, run, text=True):
    """Drive events as dotted lines (named at the top) and the instant the run became unstable (spin-out ...)."""
    for t, what in run.events:
        ax.axvline(t, color="C3", lw=0.8, ls=":")
        if text:
            ax.text(t, 0.98, f" {what}", transform=ax.get_xaxis_transform(), rotation=90, va="top", ha="left",
                    fontsize=7, color="C3")
    since = run.unstable_since
    if since is not None:  # in the legend: "unstable from t = 1.83 s (spin-out)"
        reason = run.verdict.get("reason", "")
        short = reason.rsplit(": ", 1)[-1] if reason else "unstable"
        ax.axvline(since, color="k", lw=1.2, ls="--", label=f"unstable from t = {since:.2f} s ({short})")
        ax.axvspan(since, ax.get_xlim()[1], color="C3", alpha=0.08, lw=0)


def out_folder(out_dir, default):
    d = os.fspath(out_dir) if out_dir is not None else default
    if d is None:
        raise ValueError("out_dir: a folder to write the PNG files into is needed for a result given in memory")
    os.makedirs(d, exist_ok=True)
    return d
