"""Reading logs for identification: the project's CSV logs (`uvac simulate --csv`, `uvac mission`,
`uvac hil`, `uvac fly`), as segments of uniformly sampled rows.

What a log must hold (docs/identify.md, "Logs"): ``t`` [s]; the pose as the vehicle measured it,
``eta_meas_0..5`` (north, east, down [m], roll, pitch, yaw [rad]; ``eta_0..5`` when the log has no
measured columns) and the body velocity ``nu_meas_0..5`` (or ``nu_0..5``) [m/s, rad/s]; the command
of each of the spec's thrusters, ``n_<name>``. Rows with a NaN or Inf are dropped and split the log
(a warning says where); so does a gap in ``t``.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from codegen.errors import InputError

MIN_SEGMENT = 10.0      # s: shorter pieces of a log are dropped (the smoother needs some seconds)


@dataclass
class Segment:
    """One uninterrupted piece of a log, sampled every ``period`` seconds."""

    source: str
    t: np.ndarray          # (N,) s
    eta: np.ndarray        # (N, 6) measured pose, Euler angles
    nu: np.ndarray         # (N, 6) measured body velocity
    n: np.ndarray          # (N, m) thruster commands
    period: float


@dataclass
class Log:
    segments: list[Segment]
    warnings: list[str] = field(default_factory=list)

    @property
    def duration(self) -> float:
        return sum(s.t[-1] - s.t[0] for s in self.segments)


def _columns(header: list[str], path: str, thrusters) -> tuple[list[str], list[str], list[str]]:
    have = set(header)

    def block(prefixes, what):
        for prefix in prefixes:
            names = [f"{prefix}_{i}" for i in range(6)]
            if all(n in have for n in names):
                return names
        raise InputError(f"{path}: no {what} columns ({' or '.join(p + '_0..5' for p in prefixes)})")

    eta = block(("eta_meas", "eta"), "pose")
    nu = block(("nu_meas", "nu"), "body velocity")
    n = [f"n_{name}" for name in thrusters]
    logged = sorted(h[2:] for h in header if h.startswith("n_"))
    if sorted(thrusters) != logged:
        raise InputError(f"{path}: a log of another vehicle: the spec's thrusters are "
                         f"{', '.join(thrusters)}, the log commands {', '.join(logged) or 'none'} "
                         "(columns n_<thruster>)")
    if "t" not in have:
        raise InputError(f"{path}: no time column t")
    return eta, nu, n


def read_csv(path: Path, thrusters) -> Log:
    """The segments of one CSV log of a vehicle with these thruster names."""
    path = Path(path)
    try:
        with open(path, newline="") as fh:
            header = next(csv.reader(fh), [])
    except OSError as exc:
        raise InputError(f"{path}: cannot read the log ({exc.strerror})") from None
    eta_c, nu_c, n_c = _columns(header, str(path), thrusters)
    index = {h: k for k, h in enumerate(header)}
    wanted = ["t"] + eta_c + nu_c + n_c
    try:     # numpy's C reader: an hour of 100 Hz log in about 2 s (the csv module takes 17)
        data = np.loadtxt(path, delimiter=",", skiprows=1, usecols=[index[c] for c in wanted],
                          ndmin=2)
    except ValueError as exc:
        raise InputError(f"{path}: a row that is not numbers ({exc})") from None
    if len(data) < 2:
        raise InputError(f"{path}: no rows")
    return split(str(path), data, len(thrusters))


def split(source: str, data: np.ndarray, m: int) -> Log:
    """Segments of rows [t, eta (6), nu (6), n (m)]: cut at non-finite rows and time gaps."""
    warnings = []
    good = np.all(np.isfinite(data), axis=1)
    if not good.all():
        bad = np.flatnonzero(~good)
        warnings.append(f"{source}: {bad.size} row(s) with NaN or Inf dropped (first at row "
                        f"{bad[0] + 1}); the log is split there")
    t = data[:, 0]
    dt = np.diff(t[good]) if good.sum() > 1 else np.array([])
    if dt.size == 0 or not np.all(np.isfinite(dt)):
        raise InputError(f"{source}: fewer than two valid rows")
    period = float(np.median(dt))
    if not period > 0:
        raise InputError(f"{source}: t does not increase (median step {period} s)")
    cut = ~good.copy()
    step = np.r_[period, np.diff(t)]
    jump = np.abs(step - period) > 0.01 * period
    if np.any(jump & good):
        warnings.append(f"{source}: {int(np.sum(jump & good))} gap(s) in t (the sampling period "
                        f"is {period:g} s); the log is split there")
    segments, start = [], None
    for k in range(len(t) + 1):
        end = k == len(t) or cut[k] or (jump[k] and start is not None)
        if end and start is not None:
            segments.append(slice(start, k))
            start = None
        if k < len(t) and good[k] and start is None:
            start = k
    out, short = [], 0
    for sl in segments:
        rows = data[sl]
        if rows[-1, 0] - rows[0, 0] < MIN_SEGMENT:
            short += 1
            continue
        out.append(Segment(source, rows[:, 0], rows[:, 1:7], rows[:, 7:13], rows[:, 13:13 + m],
                           period))
    if short:
        warnings.append(f"{source}: {short} piece(s) shorter than {MIN_SEGMENT:g} s left out")
    if not out:
        raise InputError(f"{source}: no piece of the log is {MIN_SEGMENT:g} s long: too short to "
                         "identify anything")
    return Log(out, warnings)
