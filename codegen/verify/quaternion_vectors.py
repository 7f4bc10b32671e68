"""The loop's reference vectors for a folder with ``attitude = "quaternion"`` (the data of
:mod:`codegen.verify.vectors`, which drives the ticks): 7-number poses [p; q], the oracle's
quaternion tick (:class:`codegen.oracle.QuaternionOracleLoop`) and a numpy plant in quaternion
kinematics.

* **Plant:** p_dot = R(q) v, q_dot = 1/2 T(q) omega, RK4 over the period, q normalised after
  the step; nu_dot is the oracle's ``forward_dynamics`` at the Euler angles of q (the restoring
  force depends only on R's bottom row, well defined at any attitude, pitch +-90 deg included).
* **Segments** (mirroring the Euler ones, minus the pitch fault): a mission with set-point steps
  that saturate and a yaw step the short way round, NaN / +-Inf in every input element class
  (position, quaternion and velocity of the measurement, position and quaternion of the
  set-point), non-unit measured and set-point quaternions (faults), nearly unit ones that the
  loop normalises, the set-point quaternion's sign flipped, range faults and recovery; a pitch-up
  through +90 deg with hold output and diagnostics every third tick, faulted at the pole; a
  nose-down vertical hold (-90 deg) with fixed estimates; the internal fault (double only).

Deterministic: no clock, no random numbers, no C.
"""

from __future__ import annotations

import math

import numpy as np

from codegen.oracle.quaternion import Rquat, quat_mult
from codegen.verify.quaternion_functions import quaternion_plant_oracle

INF, NAN = float("inf"), float("nan")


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
HUGE = [("eta", 0, 1e300), ("nu", 0, 1e300)]   # finite, in range: the law overflows
OPEN = {"max_position": 1e308, "max_linear_speed": 1e308}
SEGMENTS = (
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
)


def plant(theta, names, current):
    """step(x, tau, T) of the plant, x = [p; q; nu] (13): RK4, q normalised; a step that leaves
    the finite numbers is refused (x unchanged), as the Euler plant's."""
    current = np.asarray(current, dtype=float)

    def rhs(s, tau):
        out = quaternion_plant_oracle({"eta": s[:7], "nu": s[7:], "tau": tau, "v_c": current,
                                       "theta": theta}, names)
        return np.r_[out["eta_dot"], out["nu_dot"]]

    def step(x, tau, T):
        k1 = rhs(x, tau)
        k2 = rhs(x + 0.5 * T * k1, tau)
        k3 = rhs(x + 0.5 * T * k2, tau)
        k4 = rhs(x + T * k3, tau)
        nxt = x + T / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        if not np.all(np.isfinite(nxt)):
            return x
        return np.r_[nxt[:3], nxt[3:7] / np.linalg.norm(nxt[3:7]), nxt[7:]]

    return step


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
