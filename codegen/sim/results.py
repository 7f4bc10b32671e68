"""A simulation's configuration and its result: the per-tick columns, CSV and RMS errors."""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from codegen.facts import FAULT_MASK, ssa


@dataclass
class SimConfig:
    duration: float = 60.0                 # s
    control_period: float | None = None    # s; None: the spec's period; 0: continuous
    plant_step: float = 0.002              # s, RK4 step (divides the control period)
    adaptive: bool = True
    param_error: float = 0.0               # fraction: theta_hat(0) = theta_b (1 +- error), adapted groups
    initial_error: np.ndarray = field(default_factory=lambda: np.zeros(6))  # eta(0) - x_d(0)
    current: np.ndarray = field(default_factory=lambda: np.zeros(3))        # m/s, NED
    # a constant external wrench on the plant (a tether, a ballast error): force along north,
    # east, down [N], moment about the body axes [N m]
    external: np.ndarray = field(default_factory=lambda: np.zeros(6))
    seed: int = 0                          # sign pattern of the parameter error, noise seed
    plant_theta: np.ndarray | None = None  # the plant's true theta (None: the spec's nominal)
    # the SIL plant's realism (None: the spec's thrust models; not for the continuous law)
    thrust_lag: float | None = None        # s, first-order lag of every thruster
    rate_limit: float | None = None        # N/s, largest |df/dt| of every thruster (0: none)
    deadband: float | None = None          # |n| below it gives no thrust
    delay: int = 0                         # measurement delay [control ticks]
    # thrusters that fail in the plant: (mask, start [s], end [s] or None: no recovery[, silent]);
    # they give no thrust over the span and measurement.failed reports them to the loop (not
    # when silent: a fouled propeller the ESC does not see)
    failure: tuple | None = None
    # the loop's set-point governor while a thruster is failed: (degraded_speed [m/s],
    # degraded_turn_rate [rad/s]) of its config; None: the loop's defaults; (0, 0): off
    degraded: tuple | None = None
    # std: position [m], angle [rad] (quaternion folders: a small body rotation), velocity [m/s],
    # rate [rad/s]
    noise: tuple = (0.0, 0.0, 0.0, 0.0)


@dataclass
class SimResult:
    columns: dict[str, np.ndarray]
    adapted: list[str]
    thrusters: list[str] = field(default_factory=list)  # empty for ideal actuators (continuous)
    stopped: str | None = None    # why the plant stopped before the end (codegen.facts.PLANT_STOPS)

    def __getitem__(self, key):
        return self.columns[key]

    @property
    def t(self) -> np.ndarray:
        return self.columns["t"]

    def head(self, rows: int) -> "SimResult":
        """The first ``rows`` rows of the log."""
        return SimResult({k: v[:rows] for k, v in self.columns.items()}, self.adapted,
                         self.thrusters, self.stopped)

    def faulted(self) -> np.ndarray:
        """Per tick: a fault bit is set (the loop gave its safe output); all False without flags."""
        if "flags" not in self.columns:
            return np.zeros(len(self.t), bool)
        return (np.asarray(self.columns["flags"], dtype=int) & FAULT_MASK) != 0

    def estimates(self, control: dict) -> list[tuple[int, dict, np.ndarray]]:
        """(index, entry, estimate over the run) of each logged (adapted) base parameter of a
        manifest's control section."""
        keys = [f"theta_hat_{p['name']}" for p in control["theta_b"]]
        return [(j, p, np.asarray(self.columns[k], dtype=float))
                for j, (p, k) in enumerate(zip(control["theta_b"], keys)) if k in self.columns]

    def stacked(self, prefix: str, n: int = 6) -> np.ndarray:
        return np.column_stack([self.columns[f"{prefix}_{i}"] for i in range(n)])

    def rms_error(self, t_from: float = 0.0) -> tuple[float, np.ndarray]:
        """(sqrt(mean |e|^2), per-DOF RMS) of e = eta - x_r over t >= t_from (m and rad mixed)."""
        e = self.stacked("e")[self.t >= t_from]
        return float(np.sqrt(np.mean(np.sum(e * e, axis=1)))), np.sqrt(np.mean(e * e, axis=0))

    def write_csv(self, path: Path) -> None:
        """One row per logged tick, floats with 9 significant digits (%.9g): enough to round-trip
        every float32 output, and the double columns (tracking errors included) to ~1e-9
        relative, at half the size of full double precision."""
        keys = list(self.columns)
        with open(path, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(keys)
            for row in zip(*(self.columns[k] for k in keys)):
                w.writerow([f"{v:.9g}" for v in row])


def tracking_error(eta, x_r, quaternion: bool) -> np.ndarray:
    """e of the logs (uvac_sil.c's): eta - x_r, yaw wrapped; with quaternion poses
    [p - p_r; 2 eps_e], q_e = q_r^* (x) q signed for the shorter rotation."""
    eta, x_r = np.asarray(eta, dtype=float), np.asarray(x_r, dtype=float)
    if quaternion:
        from codegen.oracle import quat_conj, quat_mult
        q_e = quat_mult(quat_conj(x_r[3:]), eta[3:])
        return np.r_[eta[:3] - x_r[:3], (2.0 if q_e[0] >= 0 else -2.0) * q_e[1:]]
    e = eta - x_r
    e[5] = ssa(e[5])
    return e


def loop_pose(x, quaternion: bool) -> np.ndarray:
    """The loop's pose of [p; Euler angles]: itself, or [p; q] for a quaternion folder."""
    from codegen.oracle import euler_to_quat
    x = np.asarray(x, dtype=float)
    return np.r_[x[:3], euler_to_quat(*x[3:6])] if quaternion else x


def euler_columns(poses: np.ndarray) -> np.ndarray:
    """[p; Euler angles] of each row of quaternion poses [p; q], each angle unwrapped along the
    rows (a heading through 180 deg stays continuous, as the Euler plant's)."""
    from codegen.oracle import quat_to_euler
    return np.column_stack([poses[:, :3], np.unwrap(quat_to_euler(poses[:, 3:]), axis=0)])


def _columns(block: dict, control: dict) -> tuple[dict, list]:
    """(columns, adapted names) of the blocks of a log (a row a logged tick; t, V, L, V_e as
    vectors) that both logs have: t, eta, nu, xr, e, tau, V, L, V_e and the adapted estimates
    (``control``: the manifest's section). A quaternion pose [p; q] (eta, x_r, eta_meas) gives q
    in q_i, qr_i, q_meas_i, and its Euler angles take its place in ``block`` (what plots and
    checks read)."""
    quaternion = control.get("attitude", "euler") == "quaternion"
    cols = {"t": block["t"]}
    if quaternion:
        for key, prefix in (("eta", "q"), ("x_r", "qr"), ("eta_meas", "q_meas")):
            if key in block:
                cols.update({f"{prefix}_{i}": block[key][:, 3 + i] for i in range(4)})
                block[key] = euler_columns(block[key])
    for key, prefix in (("eta", "eta"), ("nu", "nu"), ("x_r", "xr"), ("e", "e"), ("tau", "tau")):
        cols.update({f"{prefix}_{i}": block[key][:, i] for i in range(6)})
    cols.update({k: block[k] for k in ("V", "L", "V_e")})
    adapted = [(j, p["name"]) for j, p in enumerate(control["theta_b"]) if p["gamma"] > 0]
    cols.update({f"theta_hat_{n}": block["theta_hat"][:, j] for j, n in adapted})
    return cols, [n for _, n in adapted]


def continuous_result(rows: list, control: dict) -> SimResult:
    """The columns of the continuous law's log: a row (t, eta, nu, x_r, e, tau, V, L, V_e,
    theta_hat) per logged plant step."""
    keys = ("t", "eta", "nu", "x_r", "e", "tau", "V", "L", "V_e", "theta_hat")
    block = {k: np.array(v, dtype=float) for k, v in zip(keys, zip(*rows))}
    return SimResult(*_columns(block, control))


def result_from_log(rows: np.ndarray, manifest: dict) -> SimResult:
    """The columns of a tick log (the row layout of uvac_sil.h, codegen.bindings.loop.LOG_FIELDS):
    both engines write their rows in that layout. Those of :func:`_columns`, then the thrusts,
    commands, flags, wrench error, saturation scale, measurements, the thrusters' actual
    thrusts, the failure mask reported at the tick and the DOFs it lost."""
    from codegen.bindings.loop import log_layout

    names = [t["name"] for t in manifest["allocation"]["thrusters"]]
    control = manifest["control"]
    pose = 7 if control.get("attitude") == "quaternion" else 6
    lay = log_layout(len(control["theta_b"]), len(names), pose)
    block = {k: rows[:, sl] for k, sl in lay.items()}
    block.update({k: rows[:, lay[k].start]
                  for k in ("t", "V", "L", "V_e", "flags", "wrench_error", "scale", "failed",
                            "lost_dofs")})
    cols, adapted = _columns(block, control)
    cols.update({f"{key}_{n}": block[key][:, j] for key in ("f", "n") for j, n in enumerate(names)})
    cols.update(flags=block["flags"], wrench_error=block["wrench_error"],
                saturation_scale=block["scale"])
    cols.update({f"{key}_{i}": block[key][:, i] for key in ("eta_meas", "nu_meas")
                 for i in range(6)})
    cols.update({f"thrust_{n}": block["f_actual"][:, j] for j, n in enumerate(names)})
    cols.update(failed=block["failed"], lost_dofs=block["lost_dofs"])
    return SimResult(cols, adapted, names)
