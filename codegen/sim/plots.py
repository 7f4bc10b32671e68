"""The picture of a closed-loop run (PNG, matplotlib's Agg backend), laid out in the order an
engineer looks (the panels: docs/simulation.md, "Plots"). One picture serves `uvac simulate
--plot` (one run) and the mission (adaptive and non-adaptive: solid and dashed lines).
"""

from __future__ import annotations

import textwrap
from pathlib import Path
from typing import Callable

import numpy as np

from codegen.facts import DOF_NAMES, FLAG_SATURATED, ssa
from codegen.sim.results import SimResult

STYLES = ("-", "--", ":", "-.")
MAX_MARKED = 20              # distinct set points drawn as squares in the top view; more: a line
# e = eta - x_r: its position part is in NED (north, east, down), not along the body axes
ERROR_NAMES = ("north", "east", "down", "roll", "pitch", "yaw")
LABELLED_ESTIMATES = 5      # the estimates that moved most get a legend entry
START_UP = 0.05             # V's useful scale: the range after this share of the run


def pyplot():
    """matplotlib.pyplot on the Agg backend: every picture here is a file, none a window."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def save(fig, path: Path, dpi: int = 80, **layout) -> None:
    """Lay the figure out (``layout``: tight_layout's arguments), write the PNG, close it."""
    fig.tight_layout(**layout)
    fig.savefig(path, dpi=dpi)
    pyplot().close(fig)


def _setpoints(result: SimResult, setpoint: Callable | None) -> np.ndarray | None:
    """The set points along a run, their yaw unwrapped onto the reference's (which turns the
    short way and so runs on past +-180 deg)."""
    if setpoint is None:
        return None
    xd = np.array([setpoint(t) for t in result.t])
    xr_yaw = np.asarray(result["xr_5"])
    xd[:, 5] = xr_yaw + ssa(xd[:, 5] - xr_yaw)
    return xd


def _useful_log_limits(values: list[np.ndarray], t: np.ndarray) -> tuple[float, float]:
    """Log-axis limits that show the run after its start-up, not ten decades of the start."""
    after = t >= t[0] + START_UP * (t[-1] - t[0])
    tail = np.concatenate([np.asarray(v)[after] for v in values])
    tail = tail[np.isfinite(tail) & (tail > 0)]
    if tail.size == 0:
        return 1e-12, 1.0
    return float(tail.min()) / 3.0, float(tail.max()) * 3.0


def _min_span(ax, span: float) -> None:
    """At least ``span`` on the y axis, centred on the data: a station keeping run should not
    draw rounding noise as motion."""
    lo, hi = sorted(ax.get_ylim())
    if hi - lo < span:
        mid = 0.5 * (lo + hi)
        ax.set_ylim(mid - span / 2, mid + span / 2)


def _spans(t, on) -> list[tuple[float, float]]:
    """The time spans of consecutive ticks where ``on`` holds."""
    t = np.asarray(t, dtype=float)
    step = float(t[1] - t[0]) if len(t) > 1 else 0.0
    edges = np.flatnonzero(np.diff(np.r_[0, np.asarray(on).astype(int), 0]))
    return [(t[a], t[b - 1] + step) for a, b in zip(edges[::2], edges[1::2])]


def _fault_spans(result: SimResult) -> list[tuple[float, float]]:
    """The time spans of consecutive faulted ticks (a fault bit set: the safe output)."""
    return _spans(result.t, result.faulted())


def _top_view(top, runs, first, xd, styles) -> None:
    """Where the vehicle went: north up, east right."""
    if xd is not None and len(np.unique(xd[:, :2], axis=0)) <= MAX_MARKED:
        top.plot(xd[:, 1], xd[:, 0], "s", color="tab:red", ms=9, mfc="none", label="set point x_d")
    elif xd is not None:     # a moving set point (the excitation run): its path, not a smear
        top.plot(xd[:, 1], xd[:, 0], color="tab:red", lw=0.8, label="set point x_d")
    top.plot(first["xr_1"], first["xr_0"], color="k", lw=1.2, label="reference x_r")
    for label, r in runs.items():
        top.plot(r["eta_1"], r["eta_0"], styles[label], color="tab:blue", lw=1.5,
                 label=f"vehicle ({label})")
    top.plot(first["eta_1"][0], first["eta_0"][0], "o", color="tab:green", label="start")
    top.set_xlabel("east y [m]")
    top.set_ylabel("north x [m]")
    top.set_title("top view")
    # at least 20 cm across (the data limits, which the equal aspect may still widen)
    (x0, x1), (y0, y1) = top.get_xlim(), top.get_ylim()
    cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
    top.update_datalim([(cx - 0.1, cy - 0.1), (cx + 0.1, cy + 0.1)])
    top.autoscale_view()
    top.set_aspect("equal", adjustable="datalim")
    top.legend(fontsize=8, loc="best")


def _tilt(x, i0):
    """Angle between the body z axis and NED down [rad]: arccos(cos(phi) cos(theta))."""
    return np.arccos(np.clip(np.cos(x(i0)) * np.cos(x(i0 + 1)), -1.0, 1.0))


def _against_reference(depth, heading, runs, first, xd, styles) -> None:
    """Depth and heading against the set point and the reference; for a run whose vehicle or
    reference pitches past 60 deg (the attitude scenarios) the tilt from level instead of the
    heading, which the Euler angles flip by 180 deg at the pole."""
    tilted = any(np.abs(r["eta_4"]).max() > np.radians(60) for r in runs.values()) \
        or np.abs(first["xr_4"]).max() > np.radians(60)
    second = ((lambda x, i: _tilt(x, 3), "tilt from level") if tilted else
              (lambda x, i: x(i), "heading psi"))
    for ax, idx, scale, unit, (value, name) in (
            (depth, 2, 1.0, "m", (lambda x, i: x(i), "depth z")),
            (heading, 5, 180 / np.pi, "deg", second)):
        if xd is not None:
            ax.step(first.t, value(lambda i: xd[:, i], idx) * scale, where="post", color="tab:red",
                    lw=1, alpha=0.7, label="set point")
        ax.plot(first.t, value(lambda i: first[f"xr_{i}"], idx) * scale, color="k", lw=1.2,
                label="reference")
        for label, r in runs.items():
            ax.plot(r.t, value(lambda i, r=r: r[f"eta_{i}"], idx) * scale, styles[label],
                    color="tab:blue", label=f"vehicle ({label})")
        ax.set_ylabel(f"{name} [{unit}]")
        ax.legend(fontsize=8, loc="best")
        _min_span(ax, 0.05 if ax is depth else 2.0)   # 5 cm, 2 deg
    depth.invert_yaxis()          # NED: down is positive, drawn downwards
    depth.set_title(f"depth and {'tilt' if tilted else 'heading'} against the reference")


def _errors(pos_err, ang_err, runs, styles, colours, quaternion: bool = False) -> None:
    """The tracking error per DOF, with its unit (a quaternion loop's attitude error is 2 eps_e
    of q_e = q_r* q, the rotation vector for small errors)."""
    for ax, dofs, scale, unit in ((pos_err, range(3), 1.0, "m"),
                                  (ang_err, range(3, 6), 180 / np.pi, "deg")):
        for c, i in enumerate(dofs):
            for label, r in runs.items():
                ax.plot(r.t, r[f"e_{i}"] * scale, styles[label], color=colours[c], lw=1,
                        label=f"{ERROR_NAMES[i]}" + (f" ({label})" if len(runs) > 1 else ""))
        ax.set_ylabel(f"2 eps_e of q_r* q [{unit}]" if quaternion and ax is ang_err
                      else f"e = eta - x_r [{unit}]")
        ax.legend(fontsize=7, ncol=3 if len(runs) == 1 else 2, loc="best")
        _min_span(ax, 1e-6)   # below that it is rounding, not tracking
    pos_err.set_title("position error (north, east, down)")
    ang_err.set_title("attitude error (roll, pitch, yaw)")


def _lyapunov(lyap, runs, first, styles) -> None:
    """V and V_e on the scale of the run after its start."""
    shown = []
    for label, r in runs.items():
        for key, colour in (("V", "tab:purple"), ("V_e", "tab:orange")):
            v = np.asarray(r[key], dtype=float)
            lyap.semilogy(r.t, np.maximum(v, 1e-300), styles[label], color=colour,
                          label=f"{key} ({label})")
            shown.append(v)
    lyap.set_ylim(*_useful_log_limits(shown, first.t))
    lyap.set_ylabel("Lyapunov function")
    lyap.set_title(f"V and V_e (scale of the run after its first {START_UP:.0%})")
    lyap.legend(fontsize=7, ncol=2, loc="best")


def _estimates(estimates, first, first_label, control, truth, colours) -> None:
    """The estimate errors (theta_hat - theta) / size, size the parameter's scale: all in grey,
    the LABELLED_ESTIMATES that moved most labelled, with their projection bounds dashed (an
    estimate flat on one is clamped there, not clipped)."""
    errors = [(p, truth[j], (v - truth[j]) / p["scale"]) for j, p, v in first.estimates(control)]
    errors.sort(key=lambda item: -float(np.ptp(item[2])))
    moved = [item for item in errors[:LABELLED_ESTIMATES] if np.ptp(item[2]) > 0]
    rest = errors[len(moved):]
    for _, _, rel in rest:
        estimates.plot(first.t, rel, color="0.75", lw=0.6)
    for c, (p, true, rel) in enumerate(moved):
        # a bias holds what currents and ballast errors need: its "truth" here is only 0
        estimates.plot(first.t, rel, color=colours[c], lw=1.2,
                       label=p["name"] + (" (against 0)" if p.get("group") == "bias" else ""))
        if control.get("projection"):
            for edge in (p["lower"], p["upper"]):
                estimates.axhline((edge - true) / p["scale"], color=colours[c], lw=0.6, ls="--")
    estimates.axhline(0.0, color="k", lw=0.6)
    estimates.set_ylabel("(theta_hat - theta) / size")
    if moved:
        dashed = ", bounds dashed" if control.get("projection") else ""
        estimates.set_title(f"estimate errors ({first_label}): {len(moved)} moved most, "
                            f"{len(rest)} more grey{dashed}")
        estimates.legend(fontsize=7, ncol=2, loc="best")
    else:
        estimates.set_title(f"estimate errors ({first_label}: {len(rest)} fixed, none adapts)")


def undelivered(r: SimResult, manifest: dict) -> np.ndarray:
    """Per tick the share of the wrench the thrusters did not deliver, |tau_S - (B f)_S| /
    |tau_S| over the controlled DOFs, in [0, 1]: 1 - s of the scaling (B f = s tau), and the QP's
    miss with the constrained allocation or a failed thruster (its scale reads 1)."""
    dofs = [DOF_NAMES.index(d) for d in manifest["allocation"]["controlled_dofs"]]
    size = np.linalg.norm(r.stacked("tau")[:, dofs], axis=1)
    return np.clip(np.asarray(r["wrench_error"]) / np.where(size > 0, size, 1.0), 0.0, 1.0)


def _thrusters(thrust, saturation, runs, first, first_label, manifest, styles, colours) -> None:
    """The commanded thrusts f (after saturation; the loop's commands n are F^-1(f)) against
    their limits, and saturation (tau for ideal actuators)."""
    names = first.thrusters
    if names:
        for c, name in enumerate(names):
            thrust.plot(first.t, first[f"f_{name}"], color=colours[c % len(colours)], lw=0.8,
                        label=name)
        limits = [(t["thrust_min"], t["thrust_max"]) for t in manifest["allocation"]["thrusters"]]
        if len(set(limits)) == 1:
            for bound in limits[0]:
                thrust.axhline(bound, color="tab:red", lw=1, ls="--")
            said = f"dashed: the limits {limits[0][0]:g} / {limits[0][1]:g} N"
        else:               # each thruster's own, in its colour
            for c, bounds in enumerate(limits):
                for bound in bounds:
                    thrust.axhline(bound, color=colours[c % len(colours)], lw=1, ls="--")
            said = "dashed: each thruster's limits in its colour"
        thrust.set_ylabel("commanded thrust f [N]")
        thrust.set_title(f"commanded thrusts ({first_label}; {said})")
        thrust.legend(fontsize=7, ncol=4, loc="best")
        for label, r in runs.items():
            sat = (np.asarray(r["flags"], dtype=int) & FLAG_SATURATED) > 0
            faulted = f", faulted {r.faulted().mean():.0%} (safe output)" if r.faulted().any() else ""
            saturation.plot(r.t, undelivered(r, manifest), styles[label], color="tab:red", lw=1,
                            label=f"{label}: saturated {sat.mean():.0%} of the run{faulted}")
        saturation.set_ylim(-0.05, 1.05)
        saturation.set_ylabel("|tau - B f| / |tau| (controlled DOFs)")
        saturation.set_title("saturation: the share of the wrench not delivered (0: all of it)")
        saturation.legend(fontsize=7, loc="best")
    else:   # the continuous law in python: ideal actuators, the wrench itself
        tau = first.stacked("tau")
        for i, name in enumerate("XYZKMN"):
            thrust.plot(first.t, tau[:, i], lw=0.8, label=name)
        thrust.set_ylabel("tau [N, N m]")
        thrust.set_title("body wrench (ideal actuators: no thrusters in this run)")
        thrust.legend(fontsize=7, ncol=6, loc="best")
        saturation.text(0.5, 0.5, "ideal actuators: no saturation", ha="center", va="center",
                        transform=saturation.transAxes)


def plot_runs(runs: dict[str, SimResult], path: Path, title: str, manifest: dict,
              setpoint: Callable | None = None, truth=None) -> None:
    """One PNG of one or more runs of the same scenario (the first run gives the estimates and
    the thrusters). setpoint: t -> x_d of the scenario; truth: the plant's theta_b (default the
    nominal values)."""
    plt = pyplot()

    control = manifest["control"]
    truth = [p["nominal"] for p in control["theta_b"]] if truth is None else list(truth)
    first_label, first = next(iter(runs.items()))
    styles = dict(zip(runs, STYLES))
    xd = _setpoints(first, setpoint)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]

    fig = plt.figure(figsize=(15, 17))
    grid = fig.add_gridspec(5, 2, height_ratios=[1, 1, 1, 1, 1])
    top = fig.add_subplot(grid[0:2, 0])
    depth = fig.add_subplot(grid[0, 1])
    heading = fig.add_subplot(grid[1, 1], sharex=depth)
    pos_err = fig.add_subplot(grid[2, 0])
    ang_err = fig.add_subplot(grid[2, 1], sharex=pos_err)
    lyap = fig.add_subplot(grid[3, 0], sharex=pos_err)
    estimates = fig.add_subplot(grid[3, 1], sharex=pos_err)
    thrust = fig.add_subplot(grid[4, 0], sharex=pos_err)
    saturation = fig.add_subplot(grid[4, 1], sharex=pos_err)

    _top_view(top, runs, first, xd, styles)
    _against_reference(depth, heading, runs, first, xd, styles)
    _errors(pos_err, ang_err, runs, styles, colours, control.get("attitude") == "quaternion")
    _lyapunov(lyap, runs, first, styles)
    _estimates(estimates, first, first_label, control, truth, colours)
    _thrusters(thrust, saturation, runs, first, first_label, manifest, styles, colours)

    spans = _fault_spans(first)
    failed = _spans(first.t, np.asarray(first.columns.get("failed", np.zeros(len(first.t)))) != 0)
    for ax in (top, depth, heading, pos_err, ang_err, lyap, estimates, thrust, saturation):
        ax.grid(alpha=0.3)
        if ax is not top:
            ax.set_xlabel("t [s]")
            for t0, t1 in failed:  # a thruster reported failed (measurement.failed)
                ax.axvspan(t0, t1, color="0.5", alpha=0.1, lw=0)
            for t0, t1 in spans:   # the loop gave its safe output there
                ax.axvspan(t0, t1, color="tab:red", alpha=0.12, lw=0)
    if failed:
        title += "; shaded grey: a thruster reported failed"
    if spans:
        title += (f"; shaded red: {int(first.faulted().sum())} faulted ticks of the {first_label} "
                  "run (safe output)")
    fig.suptitle(textwrap.fill(title, 150), fontsize=13)
    save(fig, path, rect=(0, 0, 1, 0.98))
