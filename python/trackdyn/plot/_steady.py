"""Figures of a steady-state sweep (`trackdyn steady --plot`): the RMCS method's charts with this vehicle on them,
its radius of turn against steer ratio, and sprocket torque and power against curvature."""
import json
import os

import numpy as np

from ._common import figure, out_folder, read_csv_rows, read_table, save

LOW_SPEED_LATERAL_LIMIT_MPS2 = 3.0  # as trackdyn::steady::kLowSpeedLateralLimit_mps2 (the console's flag)
METHOD = "RMCS method (Purdy & Wormell, Handling of tracked vehicles at low speed, 2004)"
CHARTS = {  # name: columns, as the CLI writes them (chart_<name>.csv)
    "track": ["force_nd", "beta", "moment_nd"],
    "track_forces": ["geometric_ratio", "operating_condition", "force_inner_nd", "force_outer_nd"],
    "level_ground": ["geometric_ratio", "force_nd", "beta"],
    "limit": ["geometric_ratio", "operating_condition_limit"],
}


class Sweep:
    def __init__(self, what):
        if isinstance(what, dict):  # a trackdyn.steady_sweep() result
            self.out_dir = None
            self.rows = {k: np.asarray(v, dtype=float) for k, v in what.items()
                         if k in what.get("units", {})}
            self.status = list(what["status"])
            self.vehicle, self.terrain = what.get("vehicle", {}), what.get("terrain", {})
            self.case = what.get("case", {})
            self.ratio = float(what["geometric_ratio"])
            self.charts = None
            self.beyond = np.asarray(what.get("beyond_low_speed_validity", []), dtype=bool)
        else:
            self.out_dir = os.fspath(what)
            with open(os.path.join(self.out_dir, "steady.json")) as f:
                summary = json.load(f)
            path = os.path.join(self.out_dir, summary.get("results_file", "steady.csv"))
            self.rows = read_table(path)
            self.status = [r["status"] for r in read_csv_rows(path)]
            self.vehicle, self.terrain = summary.get("vehicle", {}), summary.get("terrain", {})
            self.case = summary.get("case", {})
            self.ratio = float(summary["geometric_ratio"])
            files = {n: os.path.join(self.out_dir, f"chart_{n}.csv") for n in CHARTS}
            self.charts = {n: read_table(p) for n, p in files.items()} if all(map(os.path.exists, files.values())) else None
            # steady.csv has the lateral acceleration; the method's low-speed validity ends at 0.3 g (3 m/s^2)
            lat = self.rows.get("lateral_acceleration_mps2")
            self.beyond = (np.abs(lat) > LOW_SPEED_LATERAL_LIMIT_MPS2) if lat is not None else np.zeros(0, bool)
        if self.beyond.shape != (len(self.status),):
            self.beyond = np.zeros(len(self.status), dtype=bool)
        if self.charts is None:  # computed by the library (the same tables the CLI writes)
            from .. import _trackdyn
            self.charts = {n: dict(zip(CHARTS[n], np.asarray(rows, dtype=float).T))
                           for n, rows in _trackdyn.steady_charts().items()}
        self.vehicle_name = self.vehicle.get("name") or "vehicle"


def plot(what, out_dir=None):
    """PNGs of one sweep into out_dir (default: the sweep's folder); returns their paths."""
    s = Sweep(what)
    out = out_folder(out_dir, s.out_dir)
    vehicle, c_over_l = s.vehicle_name, s.ratio
    paths = []

    t = s.charts["track"]
    fig, ax = figure(figsize=(7, 4.5))
    ax.plot(t["force_nd"], t["beta"], "C0", label="slip radius β")
    ax.set_xlabel("non-dimensional track force X′ = X/(µZ)  [-]")
    ax.set_ylabel("non-dimensional slip radius β  [-]")
    ax.set_ylim(0, 4)
    ax2 = ax.twinx()
    ax2.plot(t["force_nd"], t["moment_nd"], "C1", label="slew moment M′")
    ax2.set_ylabel("non-dimensional slew moment M′ = M/(µZL)  [-]")
    ax2.set_ylim(0, 0.55)
    lines = ax.get_lines() + ax2.get_lines()
    ax.legend(lines, [ln.get_label() for ln in lines], loc="upper center")
    ax.set_title(f"Track characteristics\n{METHOD}", fontsize=9)
    ax.grid(alpha=0.3)
    paths.append(save(fig, out, "track_characteristics.png", dpi=120))

    f4 = s.charts["track_forces"]
    fig, ax = figure(figsize=(6.5, 6.5))
    for xe in [-1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5]:
        ax.plot([-1, 1], [xe + 1, xe - 1], color="0.75", lw=0.8, ls="--")
        if -1 < xe - 0.95 < 1 or -1 < xe + 0.95 < 1:
            xi = max(-0.95, xe - 0.95)
            ax.annotate(f"X′e={xe:g}", (xi, xe - xi), fontsize=7, color="0.45")
    ratios = np.unique(np.round(f4["geometric_ratio"], 9))
    from matplotlib import colormaps
    cmap = colormaps["viridis"]
    for k, c in enumerate(ratios):
        sel = np.abs(f4["geometric_ratio"] - c) < 1e-9
        ax.plot(f4["force_inner_nd"][sel], f4["force_outer_nd"][sel], color=cmap(k / max(1, len(ratios) - 1)),
                label=f"C/L = {c:.1f}")
    ax.set_xlim(-1, 1)
    ax.set_ylim(-1, 1)
    ax.set_aspect("equal")
    ax.set_xlabel("inner track force X′i  [-]")
    ax.set_ylabel("outer track force X′o  [-]")
    ax.set_title("Track forces against C/L and the operating condition X′e", fontsize=10)
    ax.legend(fontsize=7, loc="lower left")
    ax.grid(alpha=0.3)
    paths.append(save(fig, out, "track_forces.png", dpi=120))

    for name, table, ycol, ylabel, title in [
        ("level_ground_force.png", s.charts["level_ground"], "force_nd", "|X′o| = |X′i| on level ground  [-]",
         "Track force magnitude at X′e = 0"),
        ("steering_limit.png", s.charts["limit"], "operating_condition_limit", "largest steerable X′e  [-]",
         "Limit of steering"),
    ]:
        fig, ax = figure(figsize=(7, 4.5))
        xs, ys = table["geometric_ratio"], table[ycol]
        ax.plot(xs, ys, "C0", label=METHOD.split(" (")[0])
        yv = ys[int(np.argmin(np.abs(xs - c_over_l)))]
        ax.plot([c_over_l], [yv], "o", color="C3", label=f"{vehicle}: C/L = {c_over_l:.3f}")
        ax.set_xlabel("geometric ratio C/L  [-]")
        ax.set_ylabel(ylabel)
        ax.set_title(f"{title}: {vehicle}", fontsize=10)
        ax.set_xlim(0, float(np.max(xs)))
        ax.set_ylim(0, None)
        ax.legend()
        ax.grid(alpha=0.3)
        paths.append(save(fig, out, name, dpi=120))

    r, status = s.rows, np.array(s.status)
    case = s.case
    power = case.get("available_power_kW")
    accel = f"a from {power:g} kW" if power else f"a = {case.get('acceleration_mps2', 0):g} m/s²"
    cond = (f"v = {case.get('speed_mps', float('nan')):g} m/s, {accel}, gradient {case.get('gradient_deg', 0):.2f}°, "
            f"µ = {s.terrain.get('friction_coefficient', float('nan')):g}, "
            f"SRR = {s.terrain.get('specific_rolling_resistance', float('nan')):g}")
    ok = status == "ok"
    fig, ax = figure(figsize=(7, 4.5))
    if np.any(ok):
        ax.plot(r["steer_ratio"][ok], r["radius_m"][ok], "C0", label="predicted (RMCS method)")
    # Cases that are not ok but have a radius (engine_power_exceeded: the turn needs more power than the
    # engine has) are drawn at that radius; only cases without one sit on the axis.
    has_r = np.isfinite(r["radius_m"]) & np.isfinite(r["steer_ratio"])
    for k, st in enumerate(sorted(set(status[~ok & has_r]))):
        m = (status == st) & has_r
        ax.plot(r["steer_ratio"][m], r["radius_m"][m], "x", color=f"C{3 + k}", label=f"{st} (radius computed)")
    none = ~ok & ~has_r & np.isfinite(r["steer_ratio"])
    if np.any(none):
        ax.plot(r["steer_ratio"][none], np.zeros(int(np.sum(none))), "|", color="C3", ms=12, clip_on=False,
                label=f"no radius ({', '.join(sorted(set(status[none])))})")
    beyond = s.beyond & has_r
    if np.any(beyond):
        ax.plot(r["steer_ratio"][beyond], r["radius_m"][beyond], "o", mfc="none", color="0.3", ms=7,
                label=f"beyond low-speed validity (lateral acc. > {LOW_SPEED_LATERAL_LIMIT_MPS2:g} m/s²)")
    ax.set_xlabel("steer ratio n = ωo/ωi  [-]")
    ax.set_ylabel("radius of turn R  [m]")
    ax.set_title(f"Radius of turn against steer ratio: {vehicle}\n{cond}", fontsize=10)
    ax.set_ylim(0, None)
    ax.legend()
    ax.grid(alpha=0.3)
    paths.append(save(fig, out, "radius_vs_steer_ratio.png", dpi=120))

    if np.any(ok):
        curv = 1.0 / r["radius_m"][ok]
        fig, ax = figure(figsize=(7, 4.5))
        ax.plot(curv, r["torque_outer_Nm"][ok] / 1e3, "C0", label="outer sprocket torque")
        ax.plot(curv, r["torque_inner_Nm"][ok] / 1e3, "C1", label="inner sprocket torque")
        ax.set_xlabel("curvature 1/R  [1/m]")
        ax.set_ylabel("sprocket torque  [kN·m]")
        ax2 = ax.twinx()
        ax2.plot(curv, r["power_regenerative_W"][ok] / 1e3, "C2--", label="power, regenerative")
        ax2.plot(curv, r["power_non_regenerative_W"][ok] / 1e3, "C3--", label="power, non-regenerative")
        ax2.set_ylabel(f"sprocket power at {float(r['speed_mps'][ok][0]):g} m/s  [kW]")
        lines = ax.get_lines() + ax2.get_lines()
        ax.legend(lines, [ln.get_label() for ln in lines], fontsize=8, loc="center right")
        ax.set_title(f"Sprocket torque and power against curvature: {vehicle}", fontsize=10)
        ax.grid(alpha=0.3)
        paths.append(save(fig, out, "torque_power_vs_curvature.png", dpi=120))
    return paths
