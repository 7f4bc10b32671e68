"""The bridge's log: one CSV row per tick (docs/fly.md, "The CSV"), and the figures of a run
(RMS tracking error, reason counts, tick lateness)."""

from __future__ import annotations

import csv
from collections import Counter
from pathlib import Path

import numpy as np

from codegen.fly.supervisor import reason_names
from codegen.sim.results import tracking_error


class TickLog:
    """Rows of ``t, late_ms, reasons, reason_names, flags, restart``, the failure mask and the
    loop's lost DOFs (bit masks; lost_dofs empty where it did not step), the set-point, the measured
    pose and velocity, the loop's reference x_r, e = eta - x_r (the SIL's, yaw wrapped), the
    commands n and the pulses of each thruster (empty where the loop did not step), the thrusts
    f [N] the allocation asked for, and the voltage the maker's tables were read at (empty
    without a pwm_table)."""

    def __init__(self, spec, pose: int, path: Path | None):
        self.names = [t.name for t in spec.thrusters]
        self.pose, self.quaternion = pose, pose == 7
        self.path, self._file, self._writer = path, None, None
        self.ticks, self.lates, self.errors = 0, [], []
        self.counts: Counter = Counter()
        if path is not None:
            self._file = open(path, "w", newline="")
            self._writer = csv.writer(self._file)
            self._writer.writerow(
                ["t", "late_ms", "state_age_ms", "reasons", "reason_names", "flags", "restart",
                 "failed", "lost_dofs"]
                + [f"x_d_{i}" for i in range(pose)] + [f"eta_{i}" for i in range(pose)]
                + [f"nu_{i}" for i in range(6)] + [f"x_r_{i}" for i in range(pose)]
                + [f"e_{i}" for i in range(6)] + [f"n_{n}" for n in self.names]
                + [f"pwm_{n}" for n in self.names] + [f"f_{n}" for n in self.names]
                + ["voltage"])

    def row(self, t, late, age, decision, out, x_d, eta, nu, x_r, voltage=None, failed=0) -> None:
        self.ticks += 1
        self.lates.append(late)
        for name in reason_names(decision.reasons):
            self.counts[name] += 1
        e = None
        if out is not None and decision.reasons == 0:
            e = tracking_error(eta, x_r, self.quaternion)
            self.errors.append(e)
        if self._writer is None:
            return

        def cells(v, n):
            return [""] * n if v is None else [f"{x:.6g}" for x in v]
        self._writer.writerow(
            [f"{t:.3f}", f"{late * 1e3:.3f}", f"{age * 1e3:.1f}", decision.reasons, "|".join(reason_names(decision.reasons)),
             "" if out is None else out["flags"], int(decision.restart), failed,
             "" if out is None else out["lost_dofs"]]
            + cells(x_d, self.pose) + cells(eta, self.pose) + cells(nu, 6)
            + cells(x_r, self.pose) + cells(e, 6)
            + cells(None if out is None else out["n"], len(self.names))
            + [str(p) for p in decision.pulses]
            + cells(None if out is None else out["f"], len(self.names))
            + ["" if voltage is None else f"{voltage:g}"])

    def reason_counts(self) -> dict[str, int]:
        return dict(self.counts)

    def rms(self) -> float:
        """sqrt(mean |e|^2) over the ticks the loop flew (m and rad mixed, as the SIL's)."""
        if not self.errors:
            return float("nan")
        e = np.array(self.errors)
        return float(np.sqrt(np.mean(np.sum(e * e, axis=1))))

    def late_percentile(self, q: float) -> float:
        return float(np.percentile(self.lates, q)) if self.lates else float("nan")

    def close(self) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None
