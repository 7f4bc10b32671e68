"""The scripted inputs of the loop's checks, for both attitudes: the segments of the folder's
reference vectors (:mod:`codegen.verify.vectors`; one table per attitude, each segment naming
what it covers and mapping ticks to the corruptions injected: docs/selftest.md, "The reference
vectors") and the scripted ticks through pitch +-90 deg of the Eigen report
(:mod:`codegen.verify.eigen`). Deterministic: no clock, no random numbers, no C.
"""

from __future__ import annotations

import math

import numpy as np

from codegen.oracle import Rquat, euler_to_quat, quat_mult

INF, NAN = float("inf"), float("nan")
HUGE = [("eta", 0, 1e300), ("nu", 0, 1e300)]   # finite, in range: the law overflows
OPEN = {"max_position": 1e308, "max_linear_speed": 1e308}


# --- Euler angles ------------------------------------------------------------------------------

# tick -> corruptions of the measurement / set-point (what, index, value)
FAULTS_ZERO = {
    20: [("eta", 1, NAN)], 21: [("nu", 4, INF)],                      # FAULT_INPUT
    35: [("x_d", 5, NAN)],                                                # FAULT_SETPOINT
    36: [("eta", 2, -INF), ("x_d", 0, NAN)],                         # both
    50: [("eta", 0, 5000.0)], 60: [("nu", 0, 12.0)],                 # FAULT_RANGE
    70: [("nu", 5, -9.0)],
    95: [("eta", 4, np.radians(85.0))], 96: [("eta", 4, -np.radians(88.0))],   # PITCH
    120: [("nu", 1, 6.0), ("eta", 4, np.radians(86.0))],             # RANGE + PITCH
}
FAULTS_HOLD = {10: [("eta", 4, np.radians(85.0))], 11: [("eta", 3, NAN)],
               20: [("nu", 3, 7.0)]}
EULER_SEGMENTS = (
    # name, ticks, double only, config, initial pose, set-points {first tick: x_d}, faults
    ("mission, safe output zero", 160, False, {"start_at_setpoint": True, "safe_output": "zero"},
     [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
     {0: [1.5, -1.0, 2.0, 0.0, 0.0, 1.0], 80: [0.5, 0.5, 1.0, 0.0, 0.0, -2.8]}, FAULTS_ZERO),
    ("safe output hold, diagnostics every 3rd tick", 30, False,
     {"safe_output": "hold", "diagnostics_every": 3},
     [0.3, -0.2, 1.5, 0.05, -0.04, 0.6], {0: [0.5, -0.5, 2.0, 0.0, 0.0, 0.8]}, FAULTS_HOLD),
    # FAULT_INTERNAL needs inputs beyond float's range, with the range limits opened to 1e308;
    # one tick only: on the restart after it (x_r = eta, e = 0) whether the law overflows depends
    # on the order of its sums, which is not the law's meaning
    ("internal fault, limits opened, hold", 20, True, dict(OPEN, safe_output="hold"),
     [0.3, -0.2, 1.5, 0.05, -0.04, 0.6], {0: [0.5, -0.5, 2.0, 0.0, 0.0, 0.8]}, {10: HUGE}),
    # measurement.failed = thruster 0 at every tick (config key "failed", the measurement's): the
    # box QP allocates around it, its command is zero, FLAG_THRUSTER_FAILED at every tick; a
    # fault on the way (hold keeps the failed thruster at zero)
    FAILED_SEGMENT := ("thruster 0 failed, hold", 40, False,
                       {"failed": 1, "start_at_setpoint": True, "safe_output": "hold"},
                       [0.0, 0.0, 1.0, 0.0, 0.0, 0.0], {0: [1.0, -0.8, 1.6, 0.0, 0.0, 0.7]},
                       {20: [("nu", 3, NAN)]}),
)


# --- unit quaternion ---------------------------------------------------------------------------

NOTE = ("pose classes (quaternion): pitch_up_90 / pitch_down_90 = measured attitudes within "
        "pitch_margin of nose up / down (the Euler loop faults there, this one must not); "
        "non_unit_eta / _x_d = ||q|^2 - 1| beyond the tolerance (faults); normalised_eta / _x_d "
        "= off unit within it (the loop normalises)")


def _about(axis: int, angle: float) -> np.ndarray:
    return np.r_[math.cos(angle / 2), [math.sin(angle / 2) if j == axis else 0.0 for j in range(3)]]


def quat(phi: float, theta: float, psi: float) -> np.ndarray:
    """q_z(psi) (x) q_y(theta) (x) q_x(phi): the zyx attitude at any pitch, |theta| > 90 deg too."""
    return quat_mult(quat_mult(_about(2, psi), _about(1, theta)), _about(0, phi))


def pose(p, phi_theta_psi_deg, sign: float = 1.0) -> np.ndarray:
    """[p; q] of a position and zyx angles in degrees; sign -1: the other quaternion of it."""
    return np.r_[np.asarray(p, dtype=float), sign * quat(*np.radians(phi_theta_psi_deg))]


def _scaled(what: str, factor: float):
    """The quaternion of the measurement ("eta") or set-point ("x_d") times factor."""
    return (what, slice(3, 7), lambda q: factor * q)


# |q|^2 - 1: 1.01 -> 2.0e-2, 0.99 -> -2.0e-2 (faults, tolerance 1e-3); 1.0004 -> 8.0e-4 and
# 0.9996 -> -8.0e-4 (normalised by the loop)
FAULTS_MISSION = {
    20: [("eta", 1, NAN)], 21: [("nu", 4, INF)], 25: [("eta", 5, NAN)],          # FAULT_INPUT
    35: [("x_d", 5, NAN)], 36: [("eta", 2, -INF), ("x_d", 0, NAN)],             # SETPOINT, both
    40: [_scaled("eta", 1.01)], 45: [_scaled("x_d", 0.99)],                     # non-unit q
    46: [_scaled("eta", 0.98), _scaled("x_d", 1.02)],
    50: [("eta", 0, 5000.0)], 60: [("nu", 0, 12.0)], 70: [("nu", 5, -9.0)],     # FAULT_RANGE
    **{k: [_scaled("eta", 1.0004)] for k in range(100, 110)},                  # normalised
    **{k: [_scaled("x_d", 0.9996)] for k in range(110, 120)},
    130: [("eta", 6, INF)], 131: [("x_d", 6, -INF)], 132: [("eta", 3, -INF)],
    140: [("nu", 1, 6.0), _scaled("x_d", 1.01)],                               # RANGE + SETPOINT
}
FAULTS_POLE = {75: [("nu", 3, NAN)], 76: [("nu", 2, 7.0)], 120: [_scaled("eta", 1.01)]}
FAULTS_VERTICAL = {15: [_scaled("x_d", 0.995)], 16: [("x_d", 4, INF)]}
QUATERNION_SEGMENTS = (
    # name, ticks, double only, config, initial pose, set-points {first tick: x_d}, faults
    ("mission, safe output zero", 160, False, {"start_at_setpoint": True, "safe_output": "zero"},
     pose([0.0, 0.0, 1.0], [0, 0, 0]),
     {0: pose([1.5, -1.0, 2.0], [0, 0, 57.3]), 80: pose([0.5, 0.5, 1.0], [0, 0, -160.4]),
      120: pose([0.5, 0.5, 1.0], [0, 0, -160.4], sign=-1.0)}, FAULTS_MISSION),
    ("pitch up through +90 deg, safe output hold, diagnostics every 3rd tick", 150, False,
     {"safe_output": "hold", "diagnostics_every": 3},
     pose([0.3, -0.2, 1.5], [3, 76, 17]), {0: pose([0.5, -0.5, 2.0], [0, 165, 20])}, FAULTS_POLE),
    ("nose-down vertical hold, fixed estimates", 40, False, {"adaptive": False},
     pose([0.0, 0.0, 2.0], [2, -88, 30]), {0: pose([0.2, 0.1, 2.2], [0, -90, 30], sign=-1.0)},
     FAULTS_VERTICAL),
    # as the Euler segment: one tick beyond float's range with the range limits opened
    ("internal fault, limits opened, hold", 20, True, dict(OPEN, safe_output="hold"),
     pose([0.3, -0.2, 1.5], [3, -2, 34]), {0: pose([0.5, -0.5, 2.0], [0, 0, 46])}, {10: HUGE}),
    # as the Euler segment: thruster 0 failed at every tick
    (FAILED_SEGMENT[0], FAILED_SEGMENT[1], False, FAILED_SEGMENT[3], pose([0.0, 0.0, 1.0], [0, 0, 0]),
     {0: pose([1.0, -0.8, 1.6], [0, 0, 40.1])}, FAILED_SEGMENT[6]),
)


SEGMENTS = {"euler": EULER_SEGMENTS, "quaternion": QUATERNION_SEGMENTS}


def pose_coverage(inputs, pitch_margin: float, tolerance: float) -> dict[str, int]:
    """Ticks by what their quaternions are: finite measured attitudes within pitch_margin of
    nose up / nose down (where the Euler loop faults), non-unit measured and set-point
    quaternions (beyond the tolerance on ||q|^2 - 1|), and those off unit within it (the loop
    normalises them; float rounding of a unit quaternion, < 1e-6, is not counted)."""
    counts = dict.fromkeys(("pitch_up_90", "pitch_down_90", "non_unit_eta", "non_unit_x_d",
                            "normalised_eta", "normalised_x_d"), 0)
    for row in inputs:
        row = np.asarray(row, dtype=float)
        for what, q in (("eta", row[3:7]), ("x_d", row[16:20])):      # x_d = row[13:20]
            if not np.all(np.isfinite(q)):
                continue
            off = abs(float(q @ q) - 1.0)
            counts[f"non_unit_{what}"] += off > tolerance
            counts[f"normalised_{what}"] += 1e-6 < off <= tolerance
            if what == "eta" and off <= tolerance:
                down = Rquat(q / np.linalg.norm(q))[2, 0]     # -sin(pitch): body x, NED down
                if abs(down) > math.cos(pitch_margin):
                    counts["pitch_up_90" if down < 0 else "pitch_down_90"] += 1
    return counts


# --- the Eigen report's scripted ticks through the poles ---------------------------------------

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
    a script that sweeps pitch from -100 deg to +100 deg through both poles, the set-point the
    same sweep 0.3 s ahead, yaw across +-180 deg, stretches given as -q_d and as -q (with the
    faults of ``_faults``, when asked for, where they fall within the n ticks)."""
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
