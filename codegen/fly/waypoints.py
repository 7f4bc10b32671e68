"""A waypoint file for `uvac fly --waypoints` (docs/fly.md, "Set-points"): a CSV with a header
row and the columns ``t`` [s from the mission's start], ``x``, ``y``, ``z`` [m, NED] and ``yaw``
[rad], optionally ``roll`` and ``pitch`` [rad] (0 where absent). The set-point at time t is the
last waypoint with t_i <= t (the loop's reference model (9) smooths the steps), as the
scenarios of `uvac simulate` are programs of steps."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from codegen.errors import InputError
from codegen.sim.scenarios import Scenario

REQUIRED = ("t", "x", "y", "z", "yaw")
OPTIONAL = ("roll", "pitch")


def load_waypoints(path: Path) -> Scenario:
    """The Scenario of a waypoint file; InputError naming the file, the row and the rule."""
    path = Path(path)
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
            header = rows[0].keys() if rows else []
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read the waypoint file ({exc})") from exc
    missing = [c for c in REQUIRED if c not in header]
    if not rows or missing:
        raise InputError(f"{path}: a waypoint file needs a header with the columns "
                         f"{', '.join(REQUIRED)} (optional {', '.join(OPTIONAL)}) and at least one "
                         f"row (missing: {', '.join(missing) or 'the rows'})")
    unknown = [c for c in header if c not in REQUIRED + OPTIONAL]
    if unknown:
        raise InputError(f"{path}: unknown column {unknown[0]!r}; valid: "
                         f"{', '.join(REQUIRED + OPTIONAL)}")
    times, poses = [], []
    for k, row in enumerate(rows, start=2):
        try:
            v = {c: float(row[c]) if row.get(c) not in (None, "") else 0.0
                 for c in REQUIRED + OPTIONAL if c in REQUIRED or c in row}
        except ValueError:
            raise InputError(f"{path}:{k}: every entry must be a number (got {row})") from None
        if not all(math.isfinite(x) for x in v.values()):
            raise InputError(f"{path}:{k}: every entry must be finite (got {row})")
        if times and v["t"] <= times[-1]:
            raise InputError(f"{path}:{k}: t must increase from row to row (got {v['t']:g} after "
                             f"{times[-1]:g})")
        if v["t"] < 0:
            raise InputError(f"{path}:{k}: t must be >= 0 s (got {v['t']:g})")
        times.append(v["t"])
        poses.append([v["x"], v["y"], v["z"], v.get("roll", 0.0), v.get("pitch", 0.0), v["yaw"]])
    times_a, poses_a = np.array(times), np.array(poses)

    def setpoint(t: float) -> np.ndarray:
        i = max(int(np.searchsorted(times_a, t, side="right")) - 1, 0)
        return poses_a[i].copy()
    return Scenario(path.name, f"{len(times)} waypoints of {path}", setpoint)
