"""The Eigen harness's quaternion tick (c_runtime/eigen/uvac_tick_quaternion.hpp) against the
oracle's (codegen/oracle/quaternion_tick.py), tick for tick, over a scripted sequence: no
mission, no SIL plant (the quaternion plant is not in the library yet), so the inputs are
written here rather than flown.

The script (``scripted_ticks``): pitch swept from -100 deg to +100 deg, through both poles, the
set-point the same sweep 0.3 s ahead; the set-point quaternion given as -q_d for a stretch (the
reference must still turn the short way) and the measured one as -q for another (the law must
not care); yaw across +-180 deg; and faulted ticks: NaN / Inf in eta, nu and x_d, non-unit
quaternions beyond the tolerance (faults) and within it (normalised), a range fault, two
consecutive faults.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from codegen import oracle
from codegen.oracle.quaternion import euler_to_quat

__all__ = ["scripted_ticks", "configs", "compare", "oracle_replay", "N_BOUND"]

# compared with the Euler harness's bounds (codegen/verify/eigen.py: double 1e-9, float 1e-2
# relative, floor 1 N; Q64 1e-3 against double); commands |n| to 1e-7 in double, as the C loop's
N_BOUND = 1e-7
N_TICKS = 500
PERIOD = 0.01    # s between the script's ticks, for its pitch rate (the shipped specs' period)


def _faults(meas: np.ndarray, sps: np.ndarray) -> None:
    """Corrupt the script in place at fixed ticks (columns: eta 0..6, nu 7..12)."""
    meas[100, 4] = np.nan              # a quaternion element
    meas[101, 9] = np.inf              # nu
    sps[120, 1] = np.nan               # the set-point
    meas[140, 3:7] *= 1.01             # ||q|^2 = 1.0201: FAULT_INPUT
    sps[160, 3:7] *= 0.99              # a non-unit set-point: FAULT_SETPOINT
    meas[180, 3:7] *= 1.0002           # within the tolerance: normalised, no fault
    sps[190, 3:7] *= 0.9999
    meas[350, 0] = 5000.0              # FAULT_RANGE
    meas[400, 2], sps[400, 6] = np.nan, -np.inf
    meas[401, 5] = -np.inf             # two faults in a row
    meas[450, 3:7] = 0.0               # not a rotation at all


def scripted_ticks(n: int = N_TICKS, faults: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """(measurements (n, 13) [p; q | nu], set-points (n, 7) [p_d; q_d]): the first n ticks of
    the script above (with its faults, when asked for, where they fall within them)."""
    full = max(n, N_TICKS)
    k = np.arange(full)
    pitch = -1.75 + 3.5 * k / (N_TICKS - 1)            # -100 deg .. +100 deg over N_TICKS
    lead = 3.5 * 30 / (N_TICKS - 1)                    # 0.3 s ahead
    yaw = 3.0 + 0.3 * np.sin(2 * np.pi * k / N_TICKS)  # crosses +-180 deg
    roll = 0.05 * np.cos(0.02 * k)
    q = np.array([euler_to_quat(r, p, y) for r, p, y in zip(roll, pitch, yaw)])
    q_d = np.array([euler_to_quat(0.05, p + lead, y) for p, y in zip(pitch, yaw + 0.05)])
    q_d[150:300] *= -1                                  # the same attitudes, given as -q_d
    q[200:260] *= -1                                    # and the measurement as -q
    p = np.column_stack([0.2 * np.sin(0.01 * k), 0.1 * np.cos(0.013 * k), 2.0 + 0.001 * k])
    nu = np.column_stack([0.1 + 0.02 * np.sin(0.03 * k), 0.02 * np.cos(0.02 * k),
                          0.03 * np.ones(full), 0.01 * np.sin(0.05 * k),
                          np.full(full, 3.5 / ((N_TICKS - 1) * PERIOD)), 0.05 * np.cos(0.04 * k)])
    meas = np.column_stack([p, q, nu])
    sps = np.column_stack([np.tile([1.0, 0.5, 2.0], (full, 1)), q_d])
    if faults:
        _faults(meas, sps)
    return meas[:n], sps[:n]


def configs(setup) -> dict[str, dict]:
    """Loop configs of the comparison: adaptive from a 30 % wrong estimate holding its output;
    fixed estimates starting at the measured pose, the diagnostics every third tick (no
    adaptation: the oracle's regressor, a numpy h per base parameter, is most of its time)."""
    th0 = 1.3 * np.asarray(setup.theta_b_nominal, dtype=float)
    return {"adaptive-hold": {"adaptive": True, "start_at_setpoint": True, "theta_hat0": th0,
                              "safe_output": "hold"},
            "every-3rd": {"adaptive": False, "start_at_setpoint": False, "theta_hat0": th0,
                          "diagnostics_every": 3}}


def oracle_replay(setup, meas, sps, config) -> dict:
    """The oracle's quaternion tick over the script: outputs and reference state per tick."""
    loop = oracle.QuaternionOracleLoop(setup, config)
    rows = []
    for m, sp in zip(meas, sps):
        with np.errstate(all="ignore"):
            o = loop.step(m[:7], m[7:], sp)
        rows.append(dict(o, x_r=loop.x_r.copy(), xr_ddot=loop.xr_ddot.copy()))
    return {key: np.array([r[key] for r in rows]) for key in rows[0]}


def _rel(a, b, floor=1.0) -> np.ndarray:
    a, b = np.atleast_2d(a.T).T, np.atleast_2d(b.T).T
    return np.linalg.norm(a - b, axis=1) / np.maximum(np.linalg.norm(b, axis=1), floor)


def compare(gen_dir: Path, scalar: str, config: dict, meas=None, sps=None, reference=None) -> dict:
    """Eigen<scalar> vs ``reference`` (default: the oracle) over the script: the largest
    relative differences of tau, f, V, L (floor 1), |n|, x_r, and the ticks whose flags differ."""
    from codegen.bindings import eigen

    if meas is None:
        meas, sps = scripted_ticks()
    ref = reference or oracle_replay(oracle.folder_setup(gen_dir), meas, sps, config)
    e = eigen.replay(gen_dir, scalar, meas, sps, config)
    return {"ticks": len(meas), "tau": float(_rel(e["tau"], ref["tau"]).max()),
            "f": float(_rel(e["f"], ref["f"]).max()), "n": float(np.abs(e["n"] - ref["n"]).max()),
            "V": float(_rel(e["V"], ref["V"]).max()), "L": float(_rel(e["L"], ref["L"]).max()),
            "x_r": float(np.abs(e["x_r"] - ref["x_r"]).max()),
            "flag_mismatches": np.flatnonzero(e["flags"] != ref["flags"]).tolist(),
            "flags": e["flags"], "ref_flags": ref["flags"], "scale": e["scale"],
            "ref_scale": ref["scale"], "overflows": int(e["overflows"][-1])}
