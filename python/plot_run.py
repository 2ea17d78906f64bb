#!/usr/bin/python3
"""Plots for `trackdyn run --plot`.

Usage: plot_run.py RUNDIR [RUNDIR ...] [--compare OUTDIR]
Each RUNDIR holds timeseries.csv and summary.json; writes trajectory.png, yaw_rate.png, forces.png
and drive.png into it. With --compare, also OUTDIR/comparison_trajectories.png and
OUTDIR/comparison_yaw_rate.png overlaying all runs (seed 000 Figs. 6.2, 6.3, 6.5).
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402


def load(run):
    data = np.genfromtxt(os.path.join(run, "timeseries.csv"), delimiter=",", names=True)
    with open(os.path.join(run, "summary.json")) as f:
        summary = json.load(f)
    return data, summary


def outline(ax, x, y, psi, length, gauge, cog_x, color, alpha):
    """Vehicle footprint: the two track strips, drawn around the CoG at heading psi."""
    c, s = math.cos(psi), math.sin(psi)
    w = 0.18 * gauge
    for side in (+1, -1):
        yc = side * gauge / 2
        pts = []
        for px, py in [(-length / 2, yc - w), (length / 2, yc - w), (length / 2, yc + w), (-length / 2, yc + w)]:
            bx, by = px - cog_x, py
            pts.append((x + c * bx - s * by, y + s * bx + c * by))
        ax.add_patch(Polygon(pts, closed=True, fc=color, ec="k", lw=0.5, alpha=alpha))
    hull = []
    for px, py in [(-length / 2, -gauge / 2), (length / 2, -gauge / 2), (length / 2, gauge / 2), (-length / 2, gauge / 2)]:
        bx = px - cog_x
        hull.append((x + c * bx - s * py, y + s * bx + c * py))
    ax.add_patch(Polygon(hull, closed=True, fill=False, ec="0.4", lw=0.6, alpha=alpha + 0.3))
    # heading arrow
    ax.annotate("", (x + 0.45 * length * c, y + 0.45 * length * s), (x, y),
                arrowprops=dict(arrowstyle="->", color="k", lw=0.7))


def event_times(summary):
    return [(e["t_s"], e["what"]) for e in summary.get("events", [])]


def title_of(summary):
    return summary["scenario"].get("name") or os.path.basename(summary["scenario_file"])


def plot_one(run):
    d, s = load(run)
    veh = s["vehicle"]
    L, B, cx = veh["track"]["contact_length_m"], veh["track"]["gauge_m"], veh["cog"]["x_m"]
    t = d["t_s"]
    name = title_of(s)
    verdict = s["status"] + (f" — {s['message']}" if s["message"] else "")

    fig, ax = plt.subplots(figsize=(7, 7))
    ax.plot(d["x_m"], d["y_m"], "C0", lw=1.2, label="CoG path")
    # vehicle outlines: every second, but at most about 24 of them
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 1.0
    every = max(1.0, round((t[-1] - t[0]) / 24.0)) if len(t) > 1 else 1.0
    step = max(1, int(round(every / max(dt, 1e-9))))
    for k in range(0, len(t), step):
        outline(ax, d["x_m"][k], d["y_m"][k], d["heading_rad"][k], L, B, cx, "C1", 0.35)
    for te, what in event_times(s):
        k = int(np.argmin(abs(t - te)))
        ax.plot(d["x_m"][k], d["y_m"][k], "o", color="C3", ms=7, label=f"{what} (t = {te:.3f} s)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("X [m]")
    ax.set_ylabel("Y [m]")
    ax.set_title(f"{name}\nvehicle outline every {every:g} s; {verdict}", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    fig.savefig(os.path.join(run, "trajectory.png"), dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(t, d["yaw_rate_radps"], "C0", label="yaw rate")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("yaw rate [rad/s]")
    ax2 = ax.twinx()
    ax2.plot(t, d["side_slip_deg"], "C2--", label="CoG side-slip")
    ax2.set_ylabel("side-slip angle [deg]")
    for te, what in event_times(s):
        ax.axvline(te, color="C3", lw=0.8, ls=":")
        ax.annotate(what, (te, ax.get_ylim()[1]), fontsize=8, color="C3", ha="left", va="top")
    lines = ax.get_lines()[:1] + ax2.get_lines()
    ax.legend(lines, [l.get_label() for l in lines], fontsize=8, loc="lower right")
    ax.set_title(name, fontsize=10)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(run, "yaw_rate.png"), dpi=110)
    plt.close(fig)

    fig, axs = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for side, ls in (("left", "-"), ("right", "--")):
        axs[0].plot(t, d[f"{side}_force_long_N"] / 1e3, ls, label=f"{side} track")
        axs[1].plot(t, d[f"{side}_force_lat_N"] / 1e3, ls, label=f"{side} track")
        axs[2].plot(t, d[f"{side}_moment_Nm"] / 1e3, ls, label=f"{side} track")
    axs[0].set_ylabel("longitudinal F_L [kN]")
    axs[1].set_ylabel("transverse F_T [kN]")
    axs[2].set_ylabel("moment M about C [kN·m]")
    axs[2].set_xlabel("time [s]")
    for a in axs:
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
        for te, _ in event_times(s):
            a.axvline(te, color="C3", lw=0.8, ls=":")
    axs[0].set_title(f"Track forces (ground on track, track axes): {name}", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(run, "forces.png"), dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(t, d["left_belt_speed_mps"], label="left belt speed")
    ax.plot(t, d["right_belt_speed_mps"], label="right belt speed")
    ax.plot(t, d["speed_mps"], "k", lw=0.8, label="CoG speed")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("speed [m/s]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(f"Belt and vehicle speeds: {name}", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(run, "drive.png"), dpi=110)
    plt.close(fig)


def compare(runs, out):
    fig, ax = plt.subplots(figsize=(7, 7))
    fig2, ax2 = plt.subplots(figsize=(8, 4.5))
    for k, run in enumerate(runs):
        d, s = load(run)
        label = f"{title_of(s)} [{s['status']}]"
        ax.plot(d["x_m"], d["y_m"], color=f"C{k}", label=label)
        ax2.plot(d["t_s"], d["yaw_rate_radps"], color=f"C{k}", label=label)
        for te, what in event_times(s):
            j = int(np.argmin(abs(d["t_s"] - te)))
            ax.plot(d["x_m"][j], d["y_m"][j], "o", color=f"C{k}", ms=6)
            ax2.plot(te, d["yaw_rate_radps"][j], "o", color=f"C{k}", ms=6)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("X [m]")
    ax.set_ylabel("Y [m]")
    ax.set_title("CoG trajectories (dots: first drive event, e.g. full braking)", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "comparison_trajectories.png"), dpi=110)
    ax2.set_xlabel("time [s]")
    ax2.set_ylabel("yaw rate [rad/s]")
    ax2.grid(alpha=0.3)
    ax2.legend(fontsize=8)
    fig2.tight_layout()
    fig2.savefig(os.path.join(out, "comparison_yaw_rate.png"), dpi=110)
    plt.close(fig)
    plt.close(fig2)


def main(argv):
    out = None
    if "--compare" in argv:
        i = argv.index("--compare")
        out = argv[i + 1]
        argv = argv[:i] + argv[i + 2:]
    for run in argv:
        plot_one(run)
    if out:
        compare(argv, out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
