"""Reading logs for identification: the project's CSV logs (`uvac simulate --csv`, `uvac mission`,
`uvac hil`, the bridge's `uvac fly --csv`) and MAVLink tlogs (`uvac fly --tlog`, a ground
station's), as segments of uniformly sampled rows with the thrust each thruster was asked for.

What a log must hold (docs/identify.md, "Logs"). CSV: ``t`` [s]; the pose as the vehicle measured
it, ``eta_meas_0..5`` (north, east, down [m], roll, pitch, yaw [rad]) or ``eta_0..5`` (a pose of 7,
``eta_3..6`` a quaternion, is turned into Euler angles); the body velocity ``nu_meas_0..5`` or
``nu_0..5`` [m/s, rad/s]; per thruster of the spec its pulse ``pwm_<name>`` [us] or its command
``n_<name>``. tlog: ATTITUDE_QUATERNION and LOCAL_POSITION_NED (paired by time_boot_ms, as the
firmware pairs them), RC_CHANNELS_OVERRIDE (the pulses sent) and BATTERY_STATUS. Rows with a NaN
are dropped and gaps split the log (a warning says where); jittered sampling is resampled.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from codegen.errors import InputError
from codegen.identify import thrust

MIN_SEGMENT = 10.0      # s: shorter pieces of a log are dropped (the smoother needs some seconds)
GAP = 3.0               # periods: a longer step in t splits the log
JITTER = 0.01           # share of the period: steps off by more are resampled


@dataclass
class Segment:
    """One uninterrupted piece of a log, sampled every ``period`` seconds."""

    source: str
    t: np.ndarray          # (N,) s
    eta: np.ndarray        # (N, 6) measured pose, Euler angles
    nu: np.ndarray         # (N, 6) measured body velocity
    t_cmd: np.ndarray      # (M,) s: when each thrust below was asked for
    target: np.ndarray     # (M, m) thrust asked of each thruster from then on [N]
    period: float


@dataclass
class Log:
    segments: list[Segment]
    warnings: list[str] = field(default_factory=list)

    @property
    def duration(self) -> float:
        return sum(s.t[-1] - s.t[0] for s in self.segments)


def read_log(path: Path, spec, voltage: float | None = None) -> Log:
    """A CSV or (by its suffix) a tlog of the spec's vehicle."""
    path = Path(path)
    if not path.is_file():
        raise InputError(f"{path}: no such log")
    if path.suffix.lower() in (".tlog", ".bin_tlog"):
        return read_tlog(path, spec, voltage)
    return read_csv(path, spec, voltage)


def _block(have, prefixes, n, path, what):
    for prefix in prefixes:
        names = [f"{prefix}_{i}" for i in range(n)]
        if all(c in have for c in names):
            return names
    raise InputError(f"{path}: no {what} columns ({' or '.join(f'{p}_0..{n - 1}' for p in prefixes)})")


def _columns(header: list[str], path: str, names) -> tuple[list[str], list[str], list[str], str]:
    have = set(header)
    if "t" not in have:
        raise InputError(f"{path}: no time column t")
    quaternion = "eta_meas_0" not in have and "eta_6" in have
    eta = _block(have, ("eta_meas", "eta"), 7 if quaternion else 6, path, "pose")
    nu = _block(have, ("nu_meas", "nu"), 6, path, "body velocity")
    for kind in ("pwm", "n"):
        logged = sorted(h[len(kind) + 1:] for h in header if h.startswith(f"{kind}_"))
        if logged:
            if sorted(names) != logged:
                raise InputError(f"{path}: a log of another vehicle: the spec's thrusters are "
                                 f"{', '.join(names)}, the log's {', '.join(logged)} (columns "
                                 f"{kind}_<thruster>)")
            return eta, nu, [f"{kind}_{n}" for n in names], kind
    raise InputError(f"{path}: no thruster columns (pwm_<thruster> or n_<thruster> for "
                     f"{', '.join(names)})")


def read_csv(path: Path, spec, voltage: float | None = None) -> Log:
    """The segments of one CSV log of the spec's vehicle."""
    path = Path(path)
    names = [t.name for t in spec.thrusters]
    try:
        with open(path, newline="") as fh:
            header = next(csv.reader(fh), [])
    except OSError as exc:
        raise InputError(f"{path}: cannot read the log ({exc.strerror})") from None
    eta_c, nu_c, th_c, kind = _columns(header, str(path), names)
    index = {h: k for k, h in enumerate(header)}
    wanted = ["t"] + eta_c + nu_c + th_c + (["voltage"] if "voltage" in index else [])
    cols = [index[c] for c in wanted]
    try:     # numpy's C reader: an hour of 100 Hz log in about 2 s (the csv module takes 17)
        data = np.loadtxt(path, delimiter=",", skiprows=1, usecols=cols, ndmin=2)
    except ValueError:
        try:     # empty cells (the bridge's log where a state was missing): NaN, the slow way
            data = np.loadtxt(path, delimiter=",", skiprows=1, usecols=cols, ndmin=2,
                              converters=lambda s: float(s) if s.strip() else np.nan)
        except ValueError as exc:
            raise InputError(f"{path}: a row that is not numbers ({exc})") from None
    if len(data) < 2:
        raise InputError(f"{path}: no rows")
    k = 1 + len(eta_c)
    eta = data[:, 1:k]
    if eta.shape[1] == 7:
        eta = _euler(eta)
    nu, raw = data[:, k:k + 6], data[:, k + 6:k + 6 + len(names)]
    if kind == "n":
        target = thrust.from_commands(np.nan_to_num(raw, nan=0.0), spec.thrusters)
        target[~np.isfinite(raw)] = np.nan
    else:
        volts = data[:, -1] if "voltage" in index else voltage
        target = thrust.from_pulses(raw, spec, volts)
    return split(str(path), data[:, 0], eta, nu, data[:, 0], target)


def _euler(pose: np.ndarray) -> np.ndarray:
    """[p; Euler ZYX] of rows [p; q] (q = [w, x, y, z]), the oracle's conversion."""
    from codegen.oracle import quat_to_euler
    return np.column_stack([pose[:, :3], quat_to_euler(pose[:, 3:7])])


def split(source: str, t, eta, nu, t_cmd, target) -> Log:
    """Uniform segments of state samples: non-finite rows dropped, cut at gaps of more than GAP
    periods, each piece resampled onto its own uniform grid when its steps are jittered,
    pieces shorter than MIN_SEGMENT dropped. The thrusts asked (at their own times t_cmd) go
    with the piece they fall in (from one second before it, for the lag's history)."""
    warnings = []
    good = np.isfinite(t) & np.all(np.isfinite(eta), 1) & np.all(np.isfinite(nu), 1)
    cmd_ok = np.isfinite(t_cmd) & np.all(np.isfinite(target), 1)
    if cmd_ok.size == t.size and np.array_equal(t_cmd, t, equal_nan=True):
        good &= cmd_ok
    if not good.all():
        bad = np.flatnonzero(~good)
        warnings.append(f"{source}: {bad.size} row(s) with NaN or Inf dropped (first at row "
                        f"{bad[0] + 1}); the log is split there")
    if good.sum() < 2:
        raise InputError(f"{source}: fewer than two valid rows")
    period = float(np.median(np.diff(t[good])))
    if not period > 0:
        raise InputError(f"{source}: t does not increase (median step {period} s)")
    cuts = np.flatnonzero(np.r_[True, ~good[1:] | ~good[:-1] | (np.diff(t) > GAP * period), True])
    gaps = int(np.sum(good[1:] & good[:-1] & (np.diff(t) > GAP * period)))
    if gaps:
        warnings.append(f"{source}: {gaps} gap(s) in t longer than {GAP:g} periods of {period:g} s; "
                        "the log is split there")
    out, short, resampled = [], 0, 0
    for a, b in zip(cuts[:-1], cuts[1:]):
        idx = np.arange(a, b)[good[a:b]]
        if idx.size < 2 or t[idx[-1]] - t[idx[0]] < MIN_SEGMENT:
            short += idx.size >= 1
            continue
        inside = cmd_ok & (t_cmd >= t[idx[0]] - 1.0) & (t_cmd <= t[idx[-1]])
        seg = Segment(source, t[idx], eta[idx], nu[idx], t_cmd[inside], target[inside], period)
        if np.max(np.abs(np.diff(seg.t) - period)) > JITTER * period:
            seg, resampled = _resampled(seg), resampled + 1
        out.append(seg)
    if resampled:
        warnings.append(f"{source}: sampling jittered; {resampled} piece(s) resampled every {period:g} s")
    if short:
        warnings.append(f"{source}: {short} piece(s) shorter than {MIN_SEGMENT:g} s left out")
    if not out:
        raise InputError(f"{source}: no piece of the log is {MIN_SEGMENT:g} s long: too short to "
                         "identify anything")
    return Log(out, warnings)


def _resampled(seg: Segment) -> Segment:
    grid = np.arange(seg.t[0], seg.t[-1] + 1e-9, seg.period)
    eta = seg.eta.copy()
    eta[:, 3:] = np.unwrap(eta[:, 3:], axis=0)

    def interp(x):
        return np.column_stack([np.interp(grid, seg.t, x[:, i]) for i in range(x.shape[1])])
    return Segment(seg.source, grid, interp(eta), interp(seg.nu), seg.t_cmd, seg.target, seg.period)


def read_tlog(path: Path, spec, voltage: float | None = None) -> Log:
    """The segments of a MAVLink tlog: the state pairs, the pulses of RC_CHANNELS_OVERRIDE held
    until the next (65535 keeps a channel, 0 releases it: neutral), on the tlog's clock."""
    from pymavlink import mavutil

    try:
        mlog = mavutil.mavlink_connection(str(path), dialect="ardupilotmega")
    except Exception as exc:   # pymavlink raises what the file gives it
        raise InputError(f"{path}: not a tlog ({exc})") from None
    att, pos, rc, volts = {}, {}, [], []
    channels = [p.channel for p in spec.pwm]
    while True:
        msg = mlog.recv_match(type=["ATTITUDE_QUATERNION", "LOCAL_POSITION_NED",
                                    "RC_CHANNELS_OVERRIDE", "BATTERY_STATUS"])
        if msg is None:
            break
        kind, stamp = msg.get_type(), msg._timestamp
        if kind == "ATTITUDE_QUATERNION":
            att[msg.time_boot_ms] = (stamp, [msg.q1, msg.q2, msg.q3, msg.q4],
                                     [msg.rollspeed, msg.pitchspeed, msg.yawspeed])
        elif kind == "LOCAL_POSITION_NED":
            pos[msg.time_boot_ms] = [msg.x, msg.y, msg.z, msg.vx, msg.vy, msg.vz]
        elif kind == "RC_CHANNELS_OVERRIDE":
            rc.append((stamp, [getattr(msg, f"chan{c}_raw") for c in channels]))
        elif msg.voltages[0] != 65535:
            volts.append((stamp, msg.voltages[0] / 1000.0))
    pairs = sorted(k for k in att if k in pos)
    if len(pairs) < 2 or not rc:
        raise InputError(f"{path}: no state pairs (ATTITUDE_QUATERNION + LOCAL_POSITION_NED of "
                         "one time_boot_ms) or no RC_CHANNELS_OVERRIDE: not a log of the bridge")
    t = np.array([att[k][0] for k in pairs])
    q = np.array([att[k][1] for k in pairs])
    p = np.array([pos[k] for k in pairs])
    eta = _euler(np.column_stack([p[:, :3], q]))
    v_body = np.einsum("kij,kj->ki", rotations_to_body(eta), p[:, 3:])
    nu = np.column_stack([v_body, np.array([att[k][2] for k in pairs])])
    pulses = _held_pulses(rc, [p.pwm_neutral for p in spec.pwm])
    rc_t = np.array([s for s, _ in rc])
    v = voltage
    if volts and voltage is None:
        vt = np.array(volts)
        v = np.interp(rc_t, vt[:, 0], vt[:, 1])
    return split(str(path), t, eta, nu, rc_t, thrust.from_pulses(pulses, spec, v))


def rotations_to_body(eta: np.ndarray) -> np.ndarray:
    """R(Theta)^T (N, 3, 3) of ZYX Euler angles (rows of eta): NED to body."""
    phi, th, psi = eta[:, 3], eta[:, 4], eta[:, 5]
    c, s = np.cos, np.sin
    R = np.empty((len(eta), 3, 3))
    R[:, 0, 0] = c(psi) * c(th)
    R[:, 0, 1] = -s(psi) * c(phi) + c(psi) * s(th) * s(phi)
    R[:, 0, 2] = s(psi) * s(phi) + c(psi) * c(phi) * s(th)
    R[:, 1, 0] = s(psi) * c(th)
    R[:, 1, 1] = c(psi) * c(phi) + s(phi) * s(th) * s(psi)
    R[:, 1, 2] = -c(psi) * s(phi) + s(th) * s(psi) * c(phi)
    R[:, 2, 0] = -s(th)
    R[:, 2, 1] = c(th) * s(phi)
    R[:, 2, 2] = c(th) * c(phi)
    return R.transpose(0, 2, 1)


def _held_pulses(rc, neutral) -> np.ndarray:
    """The pulse on each thruster's channel after each RC_CHANNELS_OVERRIDE."""
    out = np.empty((len(rc), len(neutral)))
    last = np.array(neutral, float)
    for k, (_, values) in enumerate(rc):
        for j, v in enumerate(values):
            if v == 0:
                last[j] = neutral[j]
            elif v != 65535:
                last[j] = v
        out[k] = last
    return out
