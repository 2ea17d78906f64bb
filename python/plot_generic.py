#!/usr/bin/python3
"""Generic plots for `trackdyn run --plot` of models other than `planar` (e.g. `ride`).

Usage: plot_generic.py RUNDIR [RUNDIR ...]
Each RUNDIR holds timeseries.csv and summary.json (its "columns" give names and units). Writes one PNG
per group of columns sharing a unit and a name stem (e.g. all wheel_k_load_N in wheel_load_N.png) and
overview.png with the first four outputs.
"""
import json
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def plot_run(run):
    data = np.genfromtxt(os.path.join(run, "timeseries.csv"), delimiter=",", names=True)
    with open(os.path.join(run, "summary.json")) as f:
        summary = json.load(f)
    cols = [c for c in summary["columns"] if c["name"] != "t_s" and c.get("unit") != "mode"]
    t = data["t_s"]
    groups = {}
    for c in cols:
        stem = re.sub(r"_\d+_", "_", c["name"])
        groups.setdefault(stem, []).append(c)
    for stem, members in groups.items():
        fig, ax = plt.subplots(figsize=(8, 3.5))
        for c in members:
            if c["name"] in data.dtype.names:
                ax.plot(t, data[c["name"]], lw=0.8, label=c["name"])
        ax.set_xlabel("t [s]")
        ax.set_ylabel(f"{stem} [{members[0]['unit']}]")
        if len(members) > 1:
            ax.legend(fontsize=7, ncol=3)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(run, f"{stem}.png"), dpi=110)
        plt.close(fig)
    first = cols[:4]
    fig, axes = plt.subplots(len(first), 1, figsize=(8, 2.2 * len(first)), sharex=True, squeeze=False)
    for ax, c in zip(axes[:, 0], first):
        ax.plot(t, data[c["name"]], lw=0.8)
        ax.set_ylabel(f"{c['name']}\n[{c['unit']}]", fontsize=7)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle(summary.get("scenario", {}).get("name", run) if isinstance(summary.get("scenario"), dict) else run,
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(run, "overview.png"), dpi=110)
    plt.close(fig)


def main(argv):
    runs = [a for a in argv[1:] if not a.startswith("--")]
    if not runs:
        print(__doc__)
        return 2
    for r in runs:
        plot_run(r)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
