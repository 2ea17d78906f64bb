"""Figures of any model's run from its declared outputs (`trackdyn run --plot` for models other than planar)."""
import re

from ._common import Run, figure, mark_events, out_folder, save


def _meaning(c, width=60):
    """What a column is, for a label: its doc (the meaning, from the model's declared outputs) or its name."""
    doc = (c.get("doc") or c["name"]).strip()
    return doc if len(doc) <= width else doc[:width - 1].rstrip() + "…"


def _group_meaning(members):
    """The words the members' docs share (wheel 1 load, wheel 2 load -> the common part), else the first doc."""
    if len(members) == 1:
        return _meaning(members[0])
    words = [(c.get("doc") or c["name"]).split() for c in members]
    common = [w for w in words[0] if all(w in ws for ws in words[1:])]
    return " ".join(common) if len(common) >= 2 else _meaning(members[0])


def plot_one(run, out_dir):
    """One PNG per group of outputs sharing a name stem (wheel_1_load_N, wheel_2_load_N... -> wheel_load_N.png)
    and overview.png with the first four outputs; events and the unstable instant marked. Returns the paths."""
    d = run.series
    t = d["t_s"]
    cols = [c for c in run.columns if c["name"] != "t_s" and c.get("unit") != "mode" and c["name"] in d]
    groups = {}
    for c in cols:
        groups.setdefault(re.sub(r"_\d+_", "_", c["name"]), []).append(c)
    paths = []
    for stem, members in groups.items():
        fig, ax = figure(figsize=(8, 3.5))
        for c in members:
            num = re.search(r"_(\d+)_", c["name"])  # a member of a group: its number (the title says what it is)
            ax.plot(t, d[c["name"]], lw=0.8, label=f"no. {num.group(1)}" if num else _meaning(c, 40))
        ax.set_xlabel("time [s]")
        ax.set_ylabel(f"[{members[0].get('unit', '')}]")
        ax.set_xlim(t[0], t[-1])
        mark_events(ax, run)
        if len(members) > 1 or run.unstable_since is not None:  # beside the axes: not over the curves
            ax.legend(fontsize=7, ncol=1 + len(members) // 12, loc="upper left", bbox_to_anchor=(1.01, 1.0),
                      borderaxespad=0)
        ax.set_title(f"{_group_meaning(members)}\n{run.title}", fontsize=9)
        ax.grid(alpha=0.3)
        paths.append(save(fig, out_dir, f"{stem}.png"))
    first = cols[:4]
    if first:
        fig, axes = figure(len(first), 1, figsize=(8, 2.2 * len(first)), sharex=True, squeeze=False)
        for k, (ax, c) in enumerate(zip(axes[:, 0], first)):
            ax.plot(t, d[c["name"]], lw=0.8)
            ax.set_ylabel(f"[{c.get('unit', '')}]", fontsize=7)
            ax.set_title(_meaning(c, 90), fontsize=8, loc="left")
            ax.set_xlim(t[0], t[-1])
            mark_events(ax, run, text=k == 0)
            ax.grid(alpha=0.3)
        axes[-1, 0].set_xlabel("time [s]")
        fig.suptitle(f"{run.title}\n{run.status_line()}", fontsize=9)
        paths.append(save(fig, out_dir, "overview.png"))
    prof = run.memory_maps.get("rut_profile")
    if prof is not None and len(prof.get("x_m", [])) > 0:
        paths.append(_rut_profile(run, prof, out_dir))
    return paths


def _rut_profile(run, prof, out_dir):
    """rut_profile.png: the road surface and the bottom of the rut the track left (the ride model's terrain
    memory where the run ended)."""
    x, h, z = prof["x_m"], prof["road_height_m"], prof["rut_depth_m"]
    fig, (ax, ax2) = figure(2, 1, figsize=(8, 4.5), sharex=True)
    ax.plot(x, 1e3 * h, lw=0.7, label="road surface")
    ax.plot(x, 1e3 * (h - z), lw=0.7, label="rut bottom")
    ax.set_ylabel("height [mm]")
    ax.legend(fontsize=7, loc="upper right")
    ax.grid(alpha=0.3)
    ax2.plot(x, 1e3 * z, "C1", lw=0.7)
    ax2.set_ylabel("rut depth [mm]")
    ax2.set_xlabel("distance along the road [m]")
    ax2.grid(alpha=0.3)
    fig.suptitle(f"{run.title}\nthe rut the track left (deepest {1e3 * max(z):.3g} mm)", fontsize=9)
    return save(fig, out_dir, "rut_profile.png")


def plot(runs, out_dir=None):
    paths = []
    for r in runs:
        run = Run.load(r)
        paths += plot_one(run, out_folder(out_dir, run.out_dir))
    return paths
