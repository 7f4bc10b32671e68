"""Run health: what a closed-loop run did that an operator must know about.

For now: the parameter estimates that left their physical range (the projection box of the
spec, docs/controller.md "Projection": positive masses and damping, kept signs, a positive definite M),
whether or not the loop ran with projection.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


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
    for p in control["theta_b"]:
        key = f"theta_hat_{p['name']}"
        if key not in result.columns:
            continue
        v = np.asarray(result[key], dtype=float)
        lo, hi = float(p["lower"]), float(p["upper"])
        # the clamp of the loop puts an estimate exactly on its bound; only beyond is outside
        if v.min() < lo or v.max() > hi:
            out.append(EstimateExcursion(p["name"], float(v.min()), float(v.max()), lo, hi))
    width = {e.name: max(e.upper - e.lower, 1e-300) for e in out}
    return sorted(out, key=lambda e: -max(e.lower - e.lowest, e.highest - e.upper) / width[e.name])
