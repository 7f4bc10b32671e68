"""Stability margins of the C loop against thruster lag and measurement delay (`uvac margins`;
the test run, the criterion and the bisection: docs/simulation.md, "Stability margins").

Per loop of ``LOOPS`` four sweeps: the lag without delay, the delay with the spec's own lag, the
lag at ``COMBINED_DELAY`` ticks and the delay at a ``COMBINED_LAG`` lag (each combined limit also
stable in its single sweep's condition). After the bisection, ``CHECKS`` values below the limit
are checked (a boundary that is not monotone is met at its first crossing). The limit is the
largest value shown stable, "at least" when it is the top of its range.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from codegen.export.pipeline import generate_variant
from codegen.sim.plots import pyplot, save
from codegen.sim.scenarios import STATION_OFFSET as OFFSET
from codegen.sim.simulator import SCENARIOS, SimConfig, Simulator

PARAM_ERROR = 0.3
DURATION = 60.0      # s
WINDOW = 20.0        # s, the final window that must be settled
SETTLE = 0.01        # peak-to-peak of each DOF's error in the window, relative to |e(0)|
LAG_MAX, LAG_TOL = 2.0, 0.005      # s
COMBINED_DELAY = 1                 # ticks, for the lag limit with delay
COMBINED_LAG = 0.1                 # s, for the delay limit with lag
CHECKS = 4                         # values below a bisected limit that must be stable too
LOOPS = {"non-adaptive": (False, False), "adaptive": (True, False), "projection": (True, True)}


@dataclass
class Margin:
    loop: str
    sweep: str            # "lag", "delay", "lag @ 1 tick", "delay @ 0.1 s"
    limit: float          # largest stable value (s or ticks)
    at_least: bool        # the limit is the top of the range (it may be larger)
    runs: int             # simulations the bisection needed
    curve: list = field(default_factory=list)   # (value, settling metric) of every run


def settling(sim: Simulator, adaptive: bool, lag: float | None, delay: int) -> float:
    """The criterion's metric of one test run (station keeping at 2 m depth from ``OFFSET`` with
    ``PARAM_ERROR`` in the adapted parameters, ``DURATION`` s of the C loop against the SIL plant,
    no current, no noise): max over DOFs of the error's peak-to-peak over the last ``WINDOW`` s,
    relative to |e(0)| (inf when a tick faulted or the run ended early)."""
    cfg = SimConfig(duration=DURATION, adaptive=adaptive, param_error=PARAM_ERROR,
                    initial_error=OFFSET, thrust_lag=lag, delay=delay)
    r = sim.run(SCENARIOS["station"], cfg, engine="c")
    if r.faulted().any() or len(r.t) < DURATION / sim.control["period"]:
        return float("inf")
    e = r.stacked("e")
    last = r.t >= r.t[-1] - WINDOW
    return float((e[last].max(axis=0) - e[last].min(axis=0)).max() / np.linalg.norm(e[0]))


def _bisect(stable, lo, hi, tol, integer=False):
    """Largest value in [lo, hi] with stable(value) and every value tried below it stable
    (stable(lo) given): bisection, then CHECKS values evenly spread below the limit; where one of
    them is unstable (a boundary that is not monotone) the limit is bisected again below it.
    Returns (limit, at_least)."""
    if stable(hi):
        limit, at_least = hi, True
    else:
        while hi - lo > tol:
            mid = (lo + hi) // 2 if integer else 0.5 * (lo + hi)
            if mid in (lo, hi):
                break
            lo, hi = (mid, hi) if stable(mid) else (lo, mid)
        limit, at_least = lo, False
    below = np.linspace(0, limit, CHECKS + 2)[1:-1]
    previous = 0
    for x in sorted(set(np.floor(below).astype(int).tolist()) if integer else below):
        if 0 < x < limit and not stable(x):
            return _bisect(stable, previous, x, tol, integer)[0], False
        previous = x
    return limit, at_least


def loop_margins(sim: Simulator, loop: str, max_delay: int = 64) -> list[Margin]:
    """The four margins of one loop. A combined one asks the single sweep's condition too (the
    lag at 1 tick of delay must also settle without delay; the delay at a 0.1 s lag also with
    the spec's lag), so that it never exceeds the single margin."""
    adaptive = LOOPS[loop][0]
    out = []
    for sweep, integer, fixed in (("lag", False, ({"delay": 0},)),
                                  ("delay (spec lag)", True, ({"lag": None},)),
                                  (f"lag @ {COMBINED_DELAY} tick", False,
                                   ({"delay": COMBINED_DELAY}, {"delay": 0})),
                                  (f"delay @ {COMBINED_LAG:g} s", True,
                                   ({"lag": COMBINED_LAG}, {"lag": None}))):
        curve = []

        def stable(x, fixed=fixed, integer=integer, curve=curve):
            for k, other in enumerate(fixed):
                args = dict(other, **({"delay": int(x)} if integer else {"lag": float(x)}))
                metric = settling(sim, adaptive, args["lag"], args["delay"])
                if k == 0:
                    curve.append((float(x), metric))
                if not metric < SETTLE:
                    return False
            return True

        lo, hi, tol = (0, max_delay, 1) if integer else (0.0, LAG_MAX, LAG_TOL)
        limit, at_least = _bisect(stable, lo, hi, tol, integer) if stable(lo) else (np.nan, False)
        out.append(Margin(loop, sweep, float(limit), at_least, len(curve), sorted(curve)))
    return out


def margins(spec_path, root: Path, progress=None) -> list[Margin]:
    """Every margin of every loop of a spec (variants generated under root)."""
    sims = {p: Simulator(generate_variant(spec_path, p, root)) for p in (False, True)}
    out = []
    for loop, (_, projection) in LOOPS.items():
        if progress:
            progress(loop)
        out += loop_margins(sims[projection], loop)
    return out


def _fmt(m: Margin) -> str:
    if np.isnan(m.limit):
        return "unstable at 0"
    text = f"{m.limit:.3f} s" if m.sweep.startswith("lag") else f"{int(m.limit)} ticks"
    return ("≥ " if m.at_least else "") + text


def report(vehicle: str, period: float, results: list[Margin]) -> str:
    sweeps = list(dict.fromkeys(m.sweep for m in results))
    head = "| loop | " + " | ".join(f"max {s}" for s in sweeps) + " |"
    lines = [f"# Stability margins of `{vehicle}`", "",
             f"Station keeping from an offset {OFFSET.tolist()} (m, rad), {PARAM_ERROR:.0%} error in "
             f"the adapted parameters, {DURATION:g} s in the C loop against the SIL plant. Stable: no "
             f"fault and every DOF's error settled to a peak-to-peak below {SETTLE:.0%} of |e(0)| over "
             f"the last {WINDOW:g} s. Bisection to {LAG_TOL * 1000:g} ms (lag) and 1 tick "
             f"({period * 1000:g} ms) (delay).", "", head, "|" + " --- |" * (len(sweeps) + 1)]
    for loop in LOOPS:
        row = {m.sweep: m for m in results if m.loop == loop}
        lines.append(f"| {loop} | " + " | ".join(_fmt(row[s]) for s in sweeps) + " |")
    return "\n".join(lines) + "\n"


def plot(results: list[Margin], path: Path, title: str) -> None:
    """The settling metric of every bisection run against lag and delay, per loop."""
    plt = pyplot()

    sweeps = list(dict.fromkeys(m.sweep for m in results))
    fig, axes = plt.subplots(1, len(sweeps), figsize=(4 * len(sweeps), 3.8))
    for ax, sweep in zip(axes, sweeps):
        for m in (m for m in results if m.sweep == sweep):
            x, y = zip(*m.curve) if m.curve else ((), ())
            y = np.minimum(np.array(y, dtype=float), 10.0)
            line, = ax.semilogy(x, np.maximum(y, 1e-6), "o-", ms=3, label=f"{m.loop}: {_fmt(m)}")
            if np.isfinite(m.limit):
                ax.axvline(m.limit, color=line.get_color(), lw=0.8, ls=":")
        ax.axhline(SETTLE, color="k", lw=0.8, ls="--")
        if sweep.startswith("lag"):
            ax.set_xlabel("thrust lag [s]")
        else:   # the limit is a few ticks, the sweep runs to 64: linear to 2, logarithmic beyond
            ax.set_xscale("symlog", linthresh=2.0)
            ticks = [0, 1, 2, 4, 8, 16, 32, 64]
            ax.set_xticks(ticks, [str(t) for t in ticks])
            ax.set_xlim(left=0)
            ax.set_xlabel("delay [ticks] (linear to 2, then log)")
        ax.set_title(f"max {sweep}", fontsize=10)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
    axes[0].set_ylabel(f"error peak-to-peak / |e(0)|, last {WINDOW:g} s\n(stable below the dashed line)")
    fig.suptitle(f"{title}; a metric below 1e-6 is drawn at 1e-6")
    save(fig, path, dpi=90)
