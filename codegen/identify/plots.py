"""The picture of an identification (NEW.png beside NEW.toml): per DOF the logged generalised
force against what the identified model and the prior predict along the same motion, and each
parameter's change with its standard error."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from codegen.facts import DOF_NAMES
from codegen.sim.plots import pyplot, save

UNITS = ("N",) * 3 + ("N m",) * 3
POINTS = 3000      # samples drawn per curve at most


def plot_identification(result, path: Path, title: str) -> None:
    plt = pyplot()
    fig = plt.figure(figsize=(14, 13))
    grid = fig.add_gridspec(4, 2, height_ratios=(1, 1, 1, 1.3))
    k = max(1, len(result.series["t"]) // POINTS)      # the picture needs no more points
    s = {key: v[::k] for key, v in result.series.items()}
    t = s["t"]
    for i in range(6):
        ax = fig.add_subplot(grid[i // 2, i % 2])
        ax.plot(t, s["tau"][:, i], color="k", lw=1.2, label="logged (smoothed)")
        rms = lambda key: float(np.sqrt(np.mean((s[key][:, i] - s["tau"][:, i]) ** 2)))  # noqa: E731
        ax.plot(t, s["prior"][:, i], color="tab:red", lw=0.9, ls="--",
                label=f"the spec's model (RMS error {rms('prior'):.3g} {UNITS[i]})")
        ax.plot(t, s["identified"][:, i], color="tab:blue", lw=0.9,
                label=f"identified (RMS error {rms('identified'):.3g} {UNITS[i]})")
        ax.set_title(f"{DOF_NAMES[i]}: tau - Delta [{UNITS[i]}]")
        ax.set_xlabel("log time t [s]")
        ax.legend(fontsize=7, loc="upper right")
        ax.grid(alpha=0.3)
    ax = fig.add_subplot(grid[3, :])
    x = np.arange(len(result.names))
    change = (result.estimate - result.prior) / result.size
    se = result.std_error / result.size
    ex = result.excited
    ax.bar(x[ex], 100 * change[ex], color="tab:blue", label="excited: estimate - prior")
    ax.errorbar(x, 100 * np.where(ex, change, 0.0), yerr=100 * np.minimum(se, 0.5), fmt="none",
                ecolor="k", capsize=2, lw=0.8, label="+- standard error (capped at 50 %)")
    ax.scatter(x[~ex], np.zeros((~ex).sum()), marker="x", color="tab:gray",
               label="not excited: kept at the prior")
    ax.set_xticks(x, result.names, rotation=90, fontsize=7)
    ax.set_ylabel("change, % of the parameter's size")
    ax.set_title("base parameters: identified minus the spec's, in units of each one's size")
    ax.axhline(0, color="k", lw=0.6)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, axis="y")
    fig.suptitle(title)
    save(fig, path, rect=(0, 0, 1, 0.97))
