#!/usr/bin/python3
"""Plots for `trackdyn study timestep --plot` (seed 000 Figs. 6.6 and 6.7). Usage: plot_timestep.py DIR"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(out):
    with open(os.path.join(out, "timestep_study.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    ref = [r for r in rows if r["method"] == "dopri5"]
    fixed = [r for r in rows if r["method"] == "fixed_rk4" and r["yaw_rate_at_event_radps"]]
    dts = [float(r["step_s"]) for r in fixed]

    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.semilogx(dts, [float(r["yaw_rate_at_event_radps"]) for r in fixed], "o-", label="fixed-step RK4")
    if ref and ref[0]["yaw_rate_at_event_radps"]:
        ax.axhline(float(ref[0]["yaw_rate_at_event_radps"]), color="C2", ls="--",
                   label="adaptive Dormand-Prince, rtol 1e-10")
    ax.axhline(0.748, color="C3", ls=":", label="seed 000 (ADAMS), converged: 0.748")
    ax.axhline(0.757, color="C4", ls="-.", label="Gerbert & Olsson (Δt = 0.1 s): 0.757")
    ax.set_xlabel("integration time step Δt [s]")
    ax.set_ylabel("yaw velocity at full braking ω_z [rad/s]")
    ax.set_title("Convergence of the yaw velocity at full braking (cf. Fig. 6.6)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig6_6_yaw_rate_vs_step.png"), dpi=110)
    plt.close(fig)

    all_fixed = [r for r in rows if r["method"] == "fixed_rk4"]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.loglog([float(r["step_s"]) for r in all_fixed], [1e3 * float(r["cpu_s"]) for r in all_fixed], "o-",
              label="fixed-step RK4, whole manoeuvre")
    if ref:
        ax.axhline(1e3 * float(ref[0]["cpu_s"]), color="C2", ls="--", label="adaptive, rtol 1e-10")
    ax.set_xlabel("integration time step Δt [s]")
    ax.set_ylabel("CPU time [ms]")
    ax.set_title("CPU time of the manoeuvre vs time step (cf. Fig. 6.7; ADAMS default: 23.3 s)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig6_7_cpu_vs_step.png"), dpi=110)
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
