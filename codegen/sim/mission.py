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

    @classmethod
    def of(cls, label: str, r: SimResult, period: float) -> "RunSummary":
        f = np.column_stack([r[f"f_{n}"] for n in r.thrusters])
        flags = r["flags"].astype(int)
        total, per_dof = r.rms_error()
        return cls(label, total, per_dof, float(np.abs(f).sum() * period), float(np.abs(f).max()),
                   float((flags & FLAG_SATURATED > 0).sum() * period), int(r.faulted().sum()))


def describe_realism(realism: dict) -> str:
    """", thrust lag 0.1 s, 1 tick delay, ..." for the SimConfig realism fields that are set."""
    units = {"thrust_lag": ("thrust lag", "s"), "rate_limit": ("thrust rate limit", "N/s"),
             "deadband": ("command deadband", "")}
    parts = [f"{units[k][0]} {v:g} {units[k][1]}".rstrip() for k, v in realism.items()
             if k in units and v is not None]
    if realism.get("delay"):
        parts.append(f"{realism['delay']} tick{'s' if realism['delay'] > 1 else ''} of measurement delay")
    if any(realism.get("noise", ())):
        pos, ang, vel, rate = realism["noise"]
        parts.append(f"noise std {pos:g} m, {ang:g} rad, {vel:g} m/s, {rate:g} rad/s")
    return (", with " + ", ".join(parts)) if parts else ""


def summary_table(vehicle: str, runs: list[RunSummary], realism: dict | None = None) -> str:
    head = ["run", "RMS ‖e‖"] + [f"RMS {d}" for d in ERROR_LABELS] + \
        ["energy [N s]", "max thrust [N]", "saturated [s]", "fault ticks"]
    lines = [f"# Mission of {vehicle}", "",
             f"{MISSION['duration']:g} s, scenario `mission` ({SCENARIOS['mission'].description}), "
             f"{MISSION['param_error']:.0%} error in the adapted parameters, current "
             f"{MISSION['current'][0]:g} / {MISSION['current'][1]:g} m/s (N / E); embedded C loop "
             "with thrust allocation and saturation, SIL plant with the true parameters"
             + describe_realism(realism or {}) + ".", "",
             "| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    for s in runs:
        cells = [s.label, f"{s.rms_total:.4g}"] + [f"{v:.3g}" for v in s.rms_dof] + \
            [f"{s.energy:.1f}", f"{s.max_thrust:.2f}", f"{s.time_saturated:.2f}", str(s.faults)]
        lines.append("| " + " | ".join(cells) + " |")
    if len(runs) == 2 and runs[0].rms_total > 0 and runs[1].rms_total > 0:
        lines += ["", comparison(runs[0].rms_total, runs[1].rms_total)]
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


def run_mission(gen_dir: Path, out_dir: Path, progress=None,
                realism: dict | None = None) -> tuple[str, dict[str, SimResult], list[str]]:
    """Run the mission with adaptation on and off; write CSVs, plot and summary into out_dir.

    ``realism``: SimConfig fields of the SIL plant (thrust_lag, delay, noise, ...). Returns the
    summary, the results and the health warnings ("<run>: <warning>")."""
    from codegen.sim.health import run_health

    sim = Simulator(gen_dir)
    vehicle = sim.lib.manifest["vehicle"]
    out_dir.mkdir(parents=True, exist_ok=True)
    period = sim.control["period"]
    results, summaries, health = {}, [], {}
    for label, adaptive in (("adaptive", True), ("non-adaptive", False)):
        cfg = SimConfig(duration=MISSION["duration"], adaptive=adaptive,
                        param_error=MISSION["param_error"], current=np.array(MISSION["current"]),
                        **(realism or {}))
        step = (lambda t, total, label=label: progress(label, t, total)) if progress else None
        r = sim.run(SCENARIOS["mission"], cfg, engine="c", progress=step)
        r.write_csv(out_dir / f"mission_{label}.csv")
        results[label] = r
        summaries.append(RunSummary.of(label, r, period))
        health[label] = run_health(r, sim.control)
    table = summary_table(vehicle, summaries, realism or {})
    table += "\n## Health\n"
    for label, h in health.items():
        table += f"\n{label}:\n\n" + "\n".join(h.lines()) + "\n"
    (out_dir / "summary.md").write_text(table)
    plot_runs(results, out_dir / "mission.png", f"{vehicle}: mission of the C loop, "
              f"{MISSION['param_error']:.0%} parameter error, current "
              f"{MISSION['current'][0]:g} / {MISSION['current'][1]:g} m/s (N / E)"
              + describe_realism(realism or {}), sim.lib.manifest, SCENARIOS["mission"].setpoint)
    warnings = [f"{label} run: {w}" for label, h in health.items() for w in h.warnings]
    return table, results, warnings
