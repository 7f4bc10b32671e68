"""The main job (`make run`, `uvac mission`; docs/simulation.md, "The main job"): the mission of
the embedded C loop, adaptive and non-adaptive, with CSV logs, a plot and a summary table.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from codegen.facts import FLAG_SATURATED
from codegen.sim.plots import plot_runs
from codegen.sim.simulator import SCENARIOS, SimConfig, SimResult, Simulator

MISSION = dict(duration=120.0, param_error=0.3, current=(0.15, -0.10, 0.0))
ERROR_LABELS = ("x [m]", "y [m]", "z [m]", "roll [rad]", "pitch [rad]", "yaw [rad]")  # e in NED


@dataclass
class RunSummary:
    label: str
    rms_total: float
    rms_dof: np.ndarray
    energy: float          # sum |f| dt over thrusters [N s]
    max_thrust: float      # N
    time_saturated: float  # s
    faults: int            # ticks with a fault bit
    wrench_integral: float = 0.0       # integral of |tau_S - (B f)_S| dt [N s, N m s mixed]
    rms_after: float | None = None     # RMS |e| from the failure's start on (a --fail run)

    @classmethod
    def of(cls, label: str, r: SimResult, period: float, after: float | None = None) -> "RunSummary":
        f = np.column_stack([r[f"f_{n}"] for n in r.thrusters])
        flags = r["flags"].astype(int)
        total, per_dof = r.rms_error()
        rms_after = None
        if after is not None:
            e = np.linalg.norm(r.stacked("e"), axis=1)[r.t >= after]
            rms_after = float(np.sqrt(np.mean(e ** 2))) if e.size else float("nan")
        return cls(label, total, per_dof, float(np.abs(f).sum() * period), float(np.abs(f).max()),
                   float((flags & FLAG_SATURATED > 0).sum() * period), int(r.faulted().sum()),
                   float(np.sum(r["wrench_error"]) * period), rms_after)


def describe_realism(realism: dict) -> str:
    """", thrust lag 0.1 s, 1 tick delay, ..." for the SimConfig realism fields that are set."""
    units = {"thrust_lag": ("thrust lag", "s"), "rate_limit": ("thrust rate limit", "N/s"),
             "deadband": ("command deadband", "")}
    parts = [f"{units[k][0]} {v:g} {units[k][1]}".rstrip() for k, v in realism.items()
             if k in units and v is not None]
    if realism.get("delay"):
        parts.append(f"{realism['delay']} tick{'s' if realism['delay'] > 1 else ''} of measurement delay")
    if realism.get("failure"):
        parts.append(describe_failure(realism["failure"], realism.get("thruster_names")))
    if realism.get("degraded") is not None:
        speed, turn = realism["degraded"]
        parts.append("no set-point governor" if speed == turn == 0 else
                     f"set-point governor {speed:g} m/s, {turn:g} rad/s")
    if any(realism.get("noise", ())):
        pos, ang, vel, rate = realism["noise"]
        parts.append(f"noise std {pos:g} m, {ang:g} rad, {vel:g} m/s, {rate:g} rad/s")
    return (", with " + ", ".join(parts)) if parts else ""


def describe_failure(failure, names=None) -> str:
    """"T3 failed from t = 40 s (recovering at 80 s)" of a SimConfig failure."""
    mask, start, end, *silent = failure
    which = [names[i] if names else str(i) for i in range(32) if mask >> i & 1]
    return (f"{', '.join(which)} failed from t = {start:g} s"
            + (f" (recovering at {end:g} s)" if end is not None else " (for good)")
            + (", not reported to the loop" if silent and silent[0] else ""))


def summary_table(vehicle: str, runs: list[RunSummary], realism: dict | None = None) -> str:
    after = next((s for s in runs if s.rms_after is not None), None)
    since = [f"RMS ‖e‖ from {realism['failure'][1]:g} s"] if after else []
    head = ["run", "RMS ‖e‖"] + since + [f"RMS {d}" for d in ERROR_LABELS] + \
        ["∫‖τ − Bf‖ dt", "energy [N s]", "max thrust [N]", "saturated [s]", "fault ticks"]
    lines = [f"# Mission of {vehicle}", "",
             f"{MISSION['duration']:g} s, scenario `mission` ({SCENARIOS['mission'].description}), "
             f"{MISSION['param_error']:.0%} error in the adapted parameters, current "
             f"{MISSION['current'][0]:g} / {MISSION['current'][1]:g} m/s (N / E); embedded C loop "
             "with thrust allocation and saturation, SIL plant with the true parameters"
             + describe_realism(realism or {}) + ".", "",
             "| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    for s in runs:
        cells = [s.label, f"{s.rms_total:.4g}"] + ([f"{s.rms_after:.4g}"] if after else []) + \
            [f"{v:.3g}" for v in s.rms_dof] + \
            [f"{s.wrench_integral:.1f}", f"{s.energy:.1f}", f"{s.max_thrust:.2f}",
             f"{s.time_saturated:.2f}", str(s.faults)]
        lines.append("| " + " | ".join(cells) + " |")
    if len(runs) == 2 and runs[0].rms_total > 0 and runs[1].rms_total > 0:
        lines += ["", comparison(runs[0].rms_total, runs[1].rms_total)]
    by = {s.label: s for s in runs}
    for mode in ("adaptive", "non-adaptive"):
        a, b = by.get(f"{mode}, scale"), by.get(f"{mode}, constrained")
        if a and b and a.wrench_integral > 0:
            lines += ["", f"{mode.capitalize()}: the constrained allocation's ∫‖τ − Bf‖ dt is "
                      f"{b.wrench_integral:.1f} against {a.wrench_integral:.1f} with scale "
                      f"({abs(1 - b.wrench_integral / a.wrench_integral):.0%} "
                      f"{'lower' if b.wrench_integral <= a.wrench_integral else 'higher'}), "
                      f"RMS ‖e‖ "
                      f"{b.rms_total:.4g} against {a.rms_total:.4g}."]
    return "\n".join(lines) + "\n"


def comparison(adaptive: float, fixed: float) -> str:
    """The effect of adaptation on the RMS error, worded the right way round."""
    if adaptive < fixed:
        return (f"Adaptation reduces the RMS tracking error by a factor {fixed / adaptive:.2f} "
                f"({adaptive:.4g} instead of {fixed:.4g}).")
    if adaptive > fixed:
        return (f"Adaptation increases the RMS tracking error x{adaptive / fixed:.2f} "
                f"({adaptive:.4g} instead of {fixed:.4g}).")
    return f"Adaptation leaves the RMS tracking error unchanged ({adaptive:.4g})."


def run_mission(gen_dir: Path, out_dir: Path, progress=None, realism: dict | None = None,
                allocations: dict[str, Path] | None = None
                ) -> tuple[str, dict[str, SimResult], list[str]]:
    """Run the mission with adaptation on and off; write CSVs, plot and summary into out_dir.

    ``realism``: SimConfig fields of the SIL plant (thrust_lag, delay, noise, failure, ...).
    ``allocations``: {method: generated folder} to fly side by side (`--allocation both`: the
    spec's folder and its twin with the other method); None: gen_dir alone. Returns the summary,
    the results and the health warnings ("<run>: <warning>")."""
    from codegen.sim.health import run_health

    folders = allocations or {None: gen_dir}
    realism = dict(realism or {})
    sims = {method: Simulator(folder) for method, folder in folders.items()}
    first = next(iter(sims.values()))
    vehicle = first.lib.manifest["vehicle"]
    names = [t["name"] for t in first.lib.manifest["allocation"]["thrusters"]]
    out_dir.mkdir(parents=True, exist_ok=True)
    period = first.control["period"]
    failure = realism.get("failure")
    results, summaries, health = {}, [], {}
    for adaptive_label, adaptive in (("adaptive", True), ("non-adaptive", False)):
        for method, sim in sims.items():
            label = adaptive_label if method is None else f"{adaptive_label}, {method}"
            cfg = SimConfig(duration=MISSION["duration"], adaptive=adaptive,
                            param_error=MISSION["param_error"], current=np.array(MISSION["current"]),
                            **realism)
            step = (lambda t, total, label=label: progress(label, t, total)) if progress else None
            r = sim.run(SCENARIOS["mission"], cfg, engine="c", progress=step)
            r.write_csv(out_dir / f"mission_{label.replace(', ', '_')}.csv")
            results[label] = r
            summaries.append(RunSummary.of(label, r, period, failure[1] if failure else None))
            health[label] = run_health(r, sim.control)
    table = summary_table(vehicle, summaries, dict(realism, thruster_names=names))
    table += "\n## Health\n"
    for label, h in health.items():
        table += f"\n{label}:\n\n" + "\n".join(h.lines()) + "\n"
    (out_dir / "summary.md").write_text(table)
    plot_runs(results, out_dir / "mission.png", f"{vehicle}: mission of the C loop, "
              f"{MISSION['param_error']:.0%} parameter error, current "
              f"{MISSION['current'][0]:g} / {MISSION['current'][1]:g} m/s (N / E)"
              + describe_realism(dict(realism, thruster_names=names)), first.lib.manifest,
              SCENARIOS["mission"].setpoint)
    warnings = [f"{label} run: {w}" for label, h in health.items() for w in h.warnings]
    return table, results, warnings
