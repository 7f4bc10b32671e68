"""Run health: what a closed-loop run did that an operator must know about (the rules:
docs/simulation.md, "Run health"; their thresholds are the constants below). A loop that settles,
or follows a scenario's set-point changes, stays well below ``GROWTH``; one that diverges does not.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from codegen.facts import DOF_NAMES, FAULT_MASK, FLAG_SATURATED, FLAGS, PLANT_STOPS

# the fault bits a run counts: name -> (bit, meaning), as out.flags spells them
FAULTS = {name.removeprefix("FAULT_"): v for name, v in FLAGS.items() if name.startswith("FAULT_")}

SATURATED = 0.20      # fraction of the ticks
DRIFT = 1.0           # |theta_hat - theta| / size
GROWTH = 3.0          # RMS |e| last quarter / the three quarters before


def _share(x: float, limit: float, digits: int = 0) -> str:
    """x as a percentage with enough digits that a share above ``limit`` never reads as it."""
    while f"{x:.{digits}%}" == f"{limit:.{digits}%}" and x != limit and digits < 6:
        digits += 1
    return f"{x:.{digits}%}"


@dataclass(frozen=True)
class EstimateExcursion:
    name: str
    lowest: float     # over the run
    highest: float
    lower: float      # the physical range
    upper: float

    def describe(self) -> str:
        side = (f"down to {self.lowest:.4g}" if self.lowest < self.lower else "") + \
            (" and " if self.lowest < self.lower and self.highest > self.upper else "") + \
            (f"up to {self.highest:.4g}" if self.highest > self.upper else "")
        return f"{self.name} {side} (physical range [{self.lower:.4g}, {self.upper:.4g}])"


def estimates_outside(result, control: dict) -> list[EstimateExcursion]:
    """The adapted estimates of a run (SimResult) that left their physical range, worst first
    (by the excursion relative to the range's width). ``control`` is a manifest's section."""
    out = []
    for _, p, v in result.estimates(control):
        lo, hi = float(p["lower"]), float(p["upper"])
        # the clamp of the loop puts an estimate exactly on its bound; only beyond is outside
        if v.min() < lo or v.max() > hi:
            out.append(EstimateExcursion(p["name"], float(v.min()), float(v.max()), lo, hi))
    width = {e.name: max(e.upper - e.lower, 1e-300) for e in out}
    return sorted(out, key=lambda e: -max(e.lower - e.lowest, e.highest - e.upper) / width[e.name])


@dataclass
class Health:
    fault_ticks: int
    saturated: float                 # fraction of the ticks
    drift: float                     # the largest |theta_hat - theta| / size
    drift_name: str
    growth: float                    # RMS |e| last quarter / the three quarters before
    outside: list = field(default_factory=list)
    adapting: bool = True            # some estimate moved during the run (False: non-adaptive)
    faults: dict = field(default_factory=dict)   # fault kind (INPUT, RANGE, ...) -> its ticks
    stopped: str | None = None       # why the plant stopped before the end (PLANT_STOPS)
    stopped_at: float = 0.0          # s, the last tick logged
    # failure spans: (start [s], end [s] or None: to the end, names of the failed thrusters,
    # names of the controlled DOFs lost over the span)
    failures: list = field(default_factory=list)

    @property
    def lost_dofs_names(self) -> str:
        """The DOFs lost over any failure span, comma separated ("" for none)."""
        lost = [d for d in DOF_NAMES if any(d in span[3] for span in self.failures)]
        return ", ".join(lost)

    def failure_lines(self) -> list[str]:
        return [f"{', '.join(names)} failed from {start:.2f} s "
                + (f"to {end:.2f} s (recovered)" if end is not None else "to the end")
                + (f", DOFs lost: {', '.join(lost)}" if lost else
                   ", no DOF lost (the healthy thrusters make up for it)")
                for start, end, names, lost in self.failures]

    @property
    def warnings(self) -> list[str]:
        out = []
        if self.stopped:
            out.append(f"the run stopped at t = {self.stopped_at:.2f} s: "
                       f"{PLANT_STOPS[self.stopped][1]}")
        if self.fault_ticks:
            kinds = "; ".join(f"{kind} {n} ({FAULTS[kind][1]})" for kind, n in self.faults.items())
            out.append(f"{self.fault_ticks} tick(s) faulted (safe output): {kinds}")
        if self.pitch_faults:
            out.append(f"{self.pitch_faults} of them pitch faults: the Euler law stops within "
                       "pitch_margin of +-90 deg; a spec with [control] attitude = \"quaternion\" "
                       "flies through (docs/design.md, The quaternion law)")
        if self.saturated > SATURATED:
            out.append(f"thrusters saturated {_share(self.saturated, SATURATED)} of the run (above "
                       f"{SATURATED:.0%}): the reference asks more than they give (uvac check)")
        if self.drift > DRIFT and self.adapting:   # fixed estimates are the run's input, not drift
            out.append(f"estimate {self.drift_name} drifted {self.drift:.3g}x its size from "
                       f"the plant's value (above {DRIFT:g}x)")
        if self.outside:
            out.append("estimates outside their physical range: "
                       + "; ".join(e.describe() for e in self.outside[:3])
                       + (f"; and {len(self.outside) - 3} more" if len(self.outside) > 3 else ""))
        for start, end, names, lost in self.failures:
            if lost:
                out.append(f"{', '.join(names)} failed from t = {start:.2f} s: the vehicle lost "
                           f"control of {', '.join(lost)}")
        if self.growth > GROWTH:
            out.append(f"tracking error grows: the last quarter's RMS is {self.growth:.3g}x that "
                       f"of the three quarters before (above {GROWTH:g}x)")
        return out

    @property
    def pitch_faults(self) -> int:
        return self.faults.get("PITCH", 0)

    def lines(self) -> list[str]:
        """The health section of a summary (markdown lines)."""
        kinds = ", ".join(f"{kind} {n}" for kind, n in self.faults.items())
        stop = (f"stopped at t = {self.stopped_at:.2f} s: {PLANT_STOPS[self.stopped][1]}"
                if self.stopped else "ran to the end")
        return [f"- run: {stop}",
                f"- fault ticks: {self.fault_ticks}" + (f" ({kinds})" if kinds else ""),
                f"- time saturated: {_share(self.saturated, SATURATED, 1)} of the run (warning above "
                f"{SATURATED:.0%})",
                (f"- largest estimate drift: {self.drift_name} {self.drift:.3g}x its size "
                 f"(warning above {DRIFT:g}x)" if self.adapting else
                 f"- estimates fixed (non-adaptive run); the largest error: {self.drift_name} "
                 f"{self.drift:.3g}x its size"),
                f"- estimates outside their physical range: {len(self.outside)}",
                "- failed thrusters: " + ("; ".join(self.failure_lines()) if self.failures
                                          else "none"),
                f"- error growth, RMS last quarter / the three before: {self.growth:.3g} "
                f"(warning above {GROWTH:g})",
                "- verdict: " + ("unhealthy: " + "; ".join(self.warnings) if self.warnings
                                 else "healthy")]


def run_health(result, control: dict, truth=None) -> Health:
    """The health of one run (SimResult) of a loop whose manifest control section is given.
    truth: the plant's base parameters theta_b (default: the spec's nominal values)."""
    truth = [p["nominal"] for p in control["theta_b"]] if truth is None else list(truth)
    flags = np.asarray(result["flags"], dtype=int) if "flags" in result.columns else np.zeros(1, int)
    faults = int(np.count_nonzero(flags & FAULT_MASK))
    saturated = float(np.count_nonzero(flags & FLAG_SATURATED)) / max(len(flags), 1)
    drift, drift_name, adapting = 0.0, "-", False
    for j, p, v in result.estimates(control):
        adapting |= bool(np.any(v != v[0]))
        d = float(np.max(np.abs(v - truth[j])) / p["scale"])
        if d > drift:
            drift, drift_name = d, p["name"]
    e = np.linalg.norm(result.stacked("e"), axis=1)
    q = len(e) // 4
    growth = 0.0
    if q > 0:
        second = np.sqrt(np.mean(e[:-q] ** 2))
        last = np.sqrt(np.mean(e[-q:] ** 2))
        growth = float(last / second) if second > 0 else (np.inf if last > 0 else 0.0)
    kinds = {kind: int(np.count_nonzero(flags & bit)) for kind, (bit, _) in FAULTS.items()}
    return Health(faults, saturated, drift, drift_name, growth, estimates_outside(result, control),
                  adapting, {kind: n for kind, n in kinds.items() if n}, result.stopped,
                  float(result.t[-1]) if len(result.t) else 0.0, failure_spans(result))


def failure_spans(result) -> list:
    """The spans of a run (SimResult) over which thrusters were reported failed, from its log's
    ``failed`` and ``lost_dofs`` columns: (start [s], end [s] or None, thruster names, lost DOF
    names), one per change of the mask."""
    if "failed" not in result.columns or not len(result.t):
        return []
    failed = np.asarray(result["failed"], dtype=np.int64)
    lost = np.asarray(result["lost_dofs"], dtype=np.int64)
    names = list(result.thrusters) or [str(i) for i in range(32)]
    spans, k = [], 0
    while k < len(failed):
        if failed[k] == 0:
            k += 1
            continue
        j = k
        while j < len(failed) and failed[j] == failed[k]:
            j += 1
        mask, dofs = int(failed[k]), int(np.bitwise_or.reduce(lost[k:j]))
        spans.append((float(result.t[k]), float(result.t[j]) if j < len(failed) else None,
                      [n for i, n in enumerate(names) if mask >> i & 1],
                      [d for i, d in enumerate(DOF_NAMES) if dofs >> i & 1]))
        k = j
    return spans
