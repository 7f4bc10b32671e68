"""Plots of closed-loop runs (PNG, matplotlib's Agg backend)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from codegen.facts import DOF_NAMES as DOF
from codegen.sim.results import SimResult

__all__ = ["plot", "plot_mission"]


def plot(result: SimResult, path: Path, title: str, theta_b_true: dict[str, float]) -> None:
    """Tracking errors, V(t), relative estimates and tau(t) in one PNG."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = result.t
    fig, ax = plt.subplots(4, 1, figsize=(10, 12), sharex=True)
    e = result.stacked("e")
    for i, name in enumerate(DOF):
        ax[0].plot(t, e[:, i], label=f"{name} [{'m' if i < 3 else 'rad'}]")
    ax[0].set_ylabel("e = eta - x_r")
    ax[0].legend(ncol=3, fontsize=8)
    ax[1].semilogy(t, np.maximum(result["V"], 1e-16), label="V")
    ax[1].semilogy(t, np.maximum(result["V_e"], 1e-16), label="V_e", alpha=0.7)
    ax[1].set_ylabel("Lyapunov")
    ax[1].legend(fontsize=8)
    for name in result.adapted:
        true = theta_b_true[name]
        if abs(true) > 1e-9:
            ax[2].plot(t, result[f"theta_hat_{name}"] / true, lw=0.8)
    ax[2].set_ylabel("theta_hat / theta (nonzero)")
    tau = result.stacked("tau")
    for i, name in enumerate("XYZKMN"):
        ax[3].plot(t, tau[:, i], label=name)
    ax[3].set_ylabel("tau [N, N m]")
    ax[3].set_xlabel("t [s]")
    ax[3].legend(ncol=6, fontsize=8)
    for a in ax:
        a.grid(alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def plot_mission(runs: dict[str, SimResult], path: Path, title: str, theta_true: dict) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(5, 1, figsize=(11, 15), sharex=True)
    styles = {"adaptive": "-", "non-adaptive": "--"}
    for label, r in runs.items():
        e = r.stacked("e")
        ax[0].plot(r.t, np.linalg.norm(e[:, 0:3], axis=1), styles[label], label=f"|position error| {label}")
        ax[0].plot(r.t, np.abs(e[:, 5]), styles[label], label=f"|yaw error| {label}", alpha=0.7)
        ax[1].semilogy(r.t, np.maximum(r["V"], 1e-12), styles[label], label=f"V {label}")
        ax[4].plot(r.t, 1 - r["saturation_scale"], styles[label], label=f"1 - saturation scale, {label}")
    ax[0].set_ylabel("tracking error [m, rad]")
    ax[1].set_ylabel("V")
    adaptive = runs["adaptive"]
    for name in adaptive.adapted:
        true = theta_true[name]
        if abs(true) > 1e-9:
            ax[2].plot(adaptive.t, adaptive[f"theta_hat_{name}"] / true, lw=0.8)
    ax[2].set_ylabel("theta_hat / theta (adaptive)")
    for name in adaptive.thrusters:
        ax[3].plot(adaptive.t, adaptive[f"n_{name}"], lw=0.8, label=name)
    ax[3].set_ylabel("thruster command n (adaptive)")
    ax[4].set_ylabel("saturation")
    ax[4].set_xlabel("t [s]")
    for a in ax:
        a.grid(alpha=0.3)
        if a is not ax[2]:
            a.legend(fontsize=7, ncol=4)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
