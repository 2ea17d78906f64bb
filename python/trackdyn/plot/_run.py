"""Figures of a planar-model run (`trackdyn run --plot`): trajectory, yaw rate, track forces, drive; comparisons."""
import math

import numpy as np

from . import _references
from ._common import Run, figure, mark_events, out_folder, save, with_overrides


def _outline(ax, x, y, psi, length, gauge, cog_x, color, alpha):
    """Vehicle footprint: the two track strips and the hull, drawn around the CoG at heading psi."""
    from matplotlib.patches import Polygon
    c, s = math.cos(psi), math.sin(psi)
    w = 0.18 * gauge

    def place(px, py):
        bx = px - cog_x
        return (x + c * bx - s * py, y + s * bx + c * py)
    for side in (+1, -1):
        yc = side * gauge / 2
        pts = [place(px, py) for px, py in [(-length / 2, yc - w), (length / 2, yc - w), (length / 2, yc + w),
                                            (-length / 2, yc + w)]]
        ax.add_patch(Polygon(pts, closed=True, fc=color, ec="k", lw=0.5, alpha=alpha))
    hull = [place(px, py) for px, py in [(-length / 2, -gauge / 2), (length / 2, -gauge / 2), (length / 2, gauge / 2),
                                         (-length / 2, gauge / 2)]]
    ax.add_patch(Polygon(hull, closed=True, fill=False, ec="0.4", lw=0.6, alpha=min(1.0, alpha + 0.3)))
    ax.annotate("", (x + 0.45 * length * c, y + 0.45 * length * s), (x, y),
                arrowprops=dict(arrowstyle="->", color="k", lw=0.7))


def _title(run):
    name = run.name + (f" — {run.vehicle_name}" if run.vehicle_name and run.vehicle_name not in run.name else "")
    return with_overrides(name, run.overrides, sep="\n")


def _index_at(t, te):
    return int(np.argmin(np.abs(t - te)))


def plot_one(run, out_dir):
    """trajectory.png, yaw_rate.png, forces.png and drive.png of one run; returns the paths."""
    d = run.series
    t = d["t_s"]
    title = _title(run)
    refs = _references.lookup(run.name, run.vehicle_name, run.overrides)
    paths = []

    fig, ax = figure(figsize=(7, 7))
    ax.plot(d["x_m"], d["y_m"], "C0", lw=1.2, label="CoG path")
    track = run.vehicle.get("track", {})
    if track and len(t) > 1:  # vehicle outlines at about 24 instants
        length, gauge, cog_x = track["contact_length_m"], track["gauge_m"], run.vehicle.get("cog", {}).get("x_m", 0.0)
        every = max(1.0, round((t[-1] - t[0]) / 24.0))
        dt = float(np.median(np.diff(t)))
        step = max(1, int(round(every / max(dt, 1e-9))))
        for k in range(0, len(t), step):
            _outline(ax, d["x_m"][k], d["y_m"][k], d["heading_rad"][k], length, gauge, cog_x, "C1", 0.35)
        subtitle = f"vehicle outline every {every:g} s; {run.status_line()}"
    else:
        subtitle = run.status_line()
    for te, what in run.events:
        k = _index_at(t, te)
        ax.plot(d["x_m"][k], d["y_m"][k], "o", color="C3", ms=7, label=f"{what} (t = {te:.3f} s)")
    since = run.unstable_since
    if since is not None:
        k = _index_at(t, since)
        ax.plot(d["x_m"][k], d["y_m"][k], "X", color="k", ms=9, label=f"unstable from t = {since:.2f} s")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("X [m]")
    ax.set_ylabel("Y [m]")
    ax.set_title(f"{title}\n{subtitle}", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    paths.append(save(fig, out_dir, "trajectory.png"))

    fig, ax = figure()
    ax.plot(t, d["yaw_rate_radps"], "C0", label="yaw rate")
    for value, label in refs.get("yaw_rate_at_full_braking_radps", [])[:1]:
        for t_ref, _ in refs.get("full_braking_s", []):
            ax.plot([t_ref], [value], "D", color="C4", ms=6, label=f"{label}: {value:g} rad/s at {t_ref:g} s")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("yaw rate [rad/s]")
    ax2 = ax.twinx()
    ax2.plot(t, d["side_slip_deg"], "C2--", label="CoG side-slip")
    ax2.set_ylabel("side-slip angle [deg]")
    ax.set_xlim(t[0], t[-1])
    mark_events(ax, run)
    lines = [ln for ln in ax.get_lines() if not ln.get_label().startswith("_")] + ax2.get_lines()
    ax.legend(lines, [ln.get_label() for ln in lines], fontsize=8, loc="best")
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)
    paths.append(save(fig, out_dir, "yaw_rate.png"))

    fig, axs = figure(3, 1, figsize=(8, 8), sharex=True)
    for side, ls in (("left", "-"), ("right", "--")):
        axs[0].plot(t, d[f"{side}_force_long_N"] / 1e3, ls, label=f"{side} track")
        axs[1].plot(t, d[f"{side}_force_lat_N"] / 1e3, ls, label=f"{side} track")
        axs[2].plot(t, d[f"{side}_moment_Nm"] / 1e3, ls, label=f"{side} track")
    axs[0].set_ylabel("longitudinal F_L [kN]")
    axs[1].set_ylabel("transverse F_T [kN]")
    axs[2].set_ylabel("moment M about C [kN·m]")
    axs[2].set_xlabel("time [s]")
    axs[2].set_xlim(t[0], t[-1])
    for k, a in enumerate(axs):
        a.grid(alpha=0.3)
        mark_events(a, run, text=k == 0)
    # one legend, beside the panels: inside, it covered the event labels and the curves
    axs[0].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    axs[0].set_title(f"{title}\ntrack forces (ground on track, track axes)", fontsize=10)
    paths.append(save(fig, out_dir, "forces.png"))

    fig, ax = figure()
    ax.plot(t, d["left_belt_speed_mps"], label="left belt speed")
    ax.plot(t, d["right_belt_speed_mps"], label="right belt speed")
    ax.plot(t, d["speed_mps"], "k", lw=0.8, label="CoG speed")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("speed [m/s]")
    ax.set_xlim(t[0], t[-1])
    mark_events(ax, run)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)  # not over the event labels
    ax.set_title(f"{title}\nbelt and vehicle speeds", fontsize=10)
    paths.append(save(fig, out_dir, "drive.png"))
    ruts = run.memory_maps.get("rut_map")
    if ruts is not None and len(ruts.get("X_m", [])) > 0:
        paths.append(_rut_map(run, ruts, title, out_dir))
    return paths


def _rut_map(run, ruts, title, out_dir):
    """rut_map.png: the rut depth the run left on the ground (the terrain memory at its end), with the CoG
    path and the two tracks' centre lines."""
    X, Y, z = (np.asarray(ruts[k], dtype=float) for k in ("X_m", "Y_m", "rut_depth_m"))
    xs = np.unique(X)
    steps = np.diff(xs)
    h = float(np.min(steps[steps > 1e-9])) if np.any(steps > 1e-9) else 0.05
    # a raster of at most about 1000 x 1000 pixels (the deepest rut per pixel): bounded however long the run
    span = max(X.max() - X.min(), Y.max() - Y.min(), h)
    cell = max(h, span / 1000.0)
    x0, y0 = X.min() - cell / 2, Y.min() - cell / 2
    nx = int((X.max() - x0) / cell) + 1
    ny = int((Y.max() - y0) / cell) + 1
    grid = np.full((ny, nx), np.nan)
    ix = np.clip(((X - x0) / cell).astype(int), 0, nx - 1)
    iy = np.clip(((Y - y0) / cell).astype(int), 0, ny - 1)
    flat = np.full(nx * ny, -np.inf)
    np.maximum.at(flat, iy * nx + ix, z)
    grid = np.where(np.isfinite(flat), flat, np.nan).reshape(ny, nx)
    fig, ax = figure(figsize=(7.5, 7))
    im = ax.imshow(1e3 * grid, origin="lower", extent=(x0, x0 + nx * cell, y0, y0 + ny * cell), cmap="viridis",
                   interpolation="nearest")
    fig.colorbar(im, ax=ax, shrink=0.8, label="rut depth [mm]")
    d = run.series
    ax.plot(d["x_m"], d["y_m"], "w", lw=1.0, label="CoG path")
    track = run.vehicle.get("track", {})
    if track and "heading_rad" in d:
        gauge, cog_x = track["gauge_m"], run.vehicle.get("cog", {}).get("x_m", 0.0)
        c, s = np.cos(d["heading_rad"]), np.sin(d["heading_rad"])
        for side, style in ((+1, "--"), (-1, ":")):
            py = side * gauge / 2
            ax.plot(d["x_m"] - c * cog_x - s * py, d["y_m"] - s * cog_x + c * py, "w", ls=style, lw=0.8,
                    label=("left" if side > 0 else "right") + " track centre line")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("X [m]")
    ax.set_ylabel("Y [m]")
    ax.set_title(f"{title}\nrut depth left on the ground (deepest {1e3 * np.nanmax(z):.3g} mm; grid {100 * h:.3g} cm)",
                 fontsize=9)
    ax.legend(fontsize=8, loc="best", facecolor="0.6")
    return save(fig, out_dir, "rut_map.png")


def compare(runs, out_dir):
    """comparison_trajectories.png and comparison_yaw_rate.png overlaying the runs; returns the paths."""
    fig, ax = figure(figsize=(7, 7))
    fig2, ax2 = figure()
    for k, run in enumerate(runs):
        d = run.series
        label = f"{run.label} [{run.status}]"
        ax.plot(d["x_m"], d["y_m"], color=f"C{k}", label=label)
        ax2.plot(d["t_s"], d["yaw_rate_radps"], color=f"C{k}", label=label)
        for te, _ in run.events[:1]:
            j = _index_at(d["t_s"], te)
            ax.plot(d["x_m"][j], d["y_m"][j], "o", color=f"C{k}", ms=6)
            ax2.plot(te, d["yaw_rate_radps"][j], "o", color=f"C{k}", ms=6)
        since = run.unstable_since
        if since is not None:
            j = _index_at(d["t_s"], since)
            ax.plot(d["x_m"][j], d["y_m"][j], "X", color=f"C{k}", ms=8)
            ax2.plot(since, d["yaw_rate_radps"][j], "X", color=f"C{k}", ms=8)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("X [m]")
    ax.set_ylabel("Y [m]")
    ax.set_title("CoG trajectories (dots: first drive event; crosses: unstable from)", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax2.set_xlabel("time [s]")
    ax2.set_ylabel("yaw rate [rad/s]")
    ax2.set_title("Yaw rate (dots: first drive event; crosses: unstable from)", fontsize=10)
    ax2.grid(alpha=0.3)
    ax2.legend(fontsize=8)
    return [save(fig, out_dir, "comparison_trajectories.png"), save(fig2, out_dir, "comparison_yaw_rate.png")]


def plot(runs, out_dir=None, compare_dir=None):
    runs = [Run.load(r) for r in runs]
    paths = []
    for r in runs:
        paths += plot_one(r, out_folder(out_dir, r.out_dir))
    if compare_dir is not None:
        paths += compare(runs, out_folder(compare_dir, None))
    return paths
