#!/usr/bin/python3
"""Plots for `trackdyn steady --plot`: the seed's Figs. 2, 4, 5, 6, 9 and a torque/power chart.

Usage: plot_steady.py OUTDIR VEHICLE_NAME GEOMETRIC_RATIO
Reads the CSV files the CLI wrote into OUTDIR and writes PNGs next to them.
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return rows


def col(rows, name):
    return [float(r[name]) for r in rows]


def save(fig, out, name):
    fig.tight_layout()
    fig.savefig(os.path.join(out, name), dpi=120)
    plt.close(fig)


def main():
    out, vehicle, c_over_l = sys.argv[1], sys.argv[2] or "vehicle", float(sys.argv[3])

    # Fig. 2: slip radius and slew moment against track force
    t = read_csv(os.path.join(out, "chart_track.csv"))
    fig, ax = plt.subplots(figsize=(7, 4.5))
    x = col(t, "force_nd")
    ax.plot(x, col(t, "beta"), "C0", label="slip radius β")
    ax.set_xlabel("non-dimensional track force X′ = X/(µZ)  [-]")
    ax.set_ylabel("non-dimensional slip radius β  [-]")
    ax.set_ylim(0, 4)
    ax2 = ax.twinx()
    ax2.plot(x, col(t, "moment_nd"), "C1", label="slew moment M′")
    ax2.set_ylabel("non-dimensional slew moment M′ = M/(µZL)  [-]")
    ax2.set_ylim(0, 0.55)
    lines = ax.get_lines() + ax2.get_lines()
    ax.legend(lines, [l.get_label() for l in lines], loc="upper center")
    ax.set_title("Track characteristics (seed 001, Fig. 2)")
    ax.grid(alpha=0.3)
    save(fig, out, "fig2_track_characteristics.png")

    # Fig. 4: X'o against X'i for C/L = 0.1..1.0 with lines of constant X'e
    f4 = read_csv(os.path.join(out, "chart_track_forces.csv"))
    fig, ax = plt.subplots(figsize=(6.5, 6.5))
    for xe in [-1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5]:
        ax.plot([-1, 1], [xe + 1, xe - 1], color="0.75", lw=0.8, ls="--")
        if -1 < xe - 0.95 < 1 or -1 < xe + 0.95 < 1:
            xi = max(-0.95, xe - 0.95)
            ax.annotate(f"X′e={xe:g}", (xi, xe - xi), fontsize=7, color="0.45")
    ratios = sorted({float(r["geometric_ratio"]) for r in f4})
    cmap = plt.get_cmap("viridis")
    for k, c in enumerate(ratios):
        rows = [r for r in f4 if abs(float(r["geometric_ratio"]) - c) < 1e-9]
        ax.plot(col(rows, "force_inner_nd"), col(rows, "force_outer_nd"), color=cmap(k / max(1, len(ratios) - 1)),
                label=f"C/L = {c:.1f}")
    ax.set_xlim(-1, 1)
    ax.set_ylim(-1, 1)
    ax.set_aspect("equal")
    ax.set_xlabel("inner track force X′i  [-]")
    ax.set_ylabel("outer track force X′o  [-]")
    ax.set_title("Track forces vs C/L and operating condition (Fig. 4)")
    ax.legend(fontsize=7, loc="lower left")
    ax.grid(alpha=0.3)
    save(fig, out, "fig4_track_forces.png")

    # Fig. 5 and 6: level-ground force and the steering limit against C/L
    lg = read_csv(os.path.join(out, "chart_level_ground.csv"))
    lim = read_csv(os.path.join(out, "chart_limit.csv"))
    for name, rows, ycol, ylabel, title in [
        ("fig5_level_ground_force.png", lg, "force_nd", "|X′o| = |X′i| on level ground  [-]",
         "Track force magnitude at X′e = 0 (Fig. 5)"),
        ("fig6_steering_limit.png", lim, "operating_condition_limit", "largest steerable X′e  [-]",
         "Limit of steering (Fig. 6)"),
    ]:
        fig, ax = plt.subplots(figsize=(7, 4.5))
        xs = col(rows, "geometric_ratio")
        ys = col(rows, ycol)
        ax.plot(xs, ys, "C0", label="RMCS method")
        yv = min(zip(xs, ys), key=lambda p: abs(p[0] - c_over_l))[1]
        ax.plot([c_over_l], [yv], "o", color="C3", label=f"{vehicle}: C/L = {c_over_l:.3f}")
        ax.set_xlabel("geometric ratio C/L  [-]")
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        ax.set_xlim(0, max(xs))
        ax.set_ylim(0, None)
        ax.legend()
        ax.grid(alpha=0.3)
        save(fig, out, name)

    # Fig. 9: radius of turn against steer ratio for this vehicle and case
    rows = read_csv(os.path.join(out, "steady.csv"))
    with open(os.path.join(out, "steady.json")) as f:
        summary = json.load(f)
    case = summary["case"]
    cond = (f"gradient {case.get('gradient_deg', 0):.2f}°, a = {case.get('acceleration_mps2', 0):g} m/s², "
            f"µ = {summary['terrain']['friction_coefficient']:g}, SRR = {summary['terrain']['specific_rolling_resistance']:g}")
    ok = [r for r in rows if r["status"] == "ok"]
    bad = [r for r in rows if r["status"] != "ok"]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    if ok:
        ax.plot(col(ok, "steer_ratio"), col(ok, "radius_m"), "C0", label="predicted (RMCS method)")
    if bad:
        xs = [float(r["steer_ratio"]) for r in bad if r["steer_ratio"]]
        if xs:
            ax.plot(xs, [0] * len(xs), "x", color="C3", label=f"not steerable ({bad[0]['status']})")
    ax.set_xlabel("steer ratio n = ωo/ωi  [-]")
    ax.set_ylabel("radius of turn R  [m]")
    ax.set_title(f"Radius of turn vs steer ratio: {vehicle} (Fig. 9)\n{cond}", fontsize=10)
    ax.set_ylim(0, None)
    ax.legend()
    ax.grid(alpha=0.3)
    save(fig, out, "fig9_radius_vs_steer_ratio.png")

    # Sprocket torques and power against curvature (cf. Fig. 8)
    if ok:
        curv = [1.0 / float(r["radius_m"]) for r in ok]
        fig, ax = plt.subplots(figsize=(7, 4.5))
        ax.plot(curv, [float(r["torque_outer_Nm"]) / 1e3 for r in ok], "C0", label="outer sprocket torque")
        ax.plot(curv, [float(r["torque_inner_Nm"]) / 1e3 for r in ok], "C1", label="inner sprocket torque")
        ax.set_xlabel("curvature 1/R  [1/m]")
        ax.set_ylabel("sprocket torque  [kN·m]")
        ax2 = ax.twinx()
        ax2.plot(curv, [float(r["power_regenerative_W"]) / 1e3 for r in ok], "C2--", label="power, regenerative")
        ax2.plot(curv, [float(r["power_non_regenerative_W"]) / 1e3 for r in ok], "C3--", label="power, non-regenerative")
        ax2.set_ylabel(f"sprocket power at {float(ok[0]['speed_mps']):g} m/s  [kW]")
        lines = ax.get_lines() + ax2.get_lines()
        ax.legend(lines, [l.get_label() for l in lines], fontsize=8, loc="center right")
        ax.set_title(f"Sprocket torque and power vs curvature: {vehicle} (cf. Fig. 8)")
        ax.grid(alpha=0.3)
        save(fig, out, "torque_power_vs_curvature.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
