"""Frames and attitude of the MAVLink state messages (docs/fly.md, "Frames").

ArduPilot's ATTITUDE_QUATERNION carries q = [w, x, y, z] of the body frame FRD (x forward, y
right, z down: SNAME's body frame) relative to NED, and the body rates [p, q, r];
LOCAL_POSITION_NED carries the position and the velocity in NED, not in the body frame. The
loop's measurement is eta (NED pose: [p; Euler ZYX angles], or [p; q] in a quaternion folder)
and nu (body velocity), so nu's linear part is R(q)^T v_NED.
"""

from __future__ import annotations

import math

import numpy as np


def rotation(q) -> np.ndarray:
    """R(q): body -> NED, of a unit quaternion q = [w, x, y, z] (Fossen (2.72))."""
    w, x, y, z = (float(v) for v in q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def euler_to_quat(phi: float, theta: float, psi: float) -> np.ndarray:
    """q = [w, x, y, z] of the ZYX Euler angles (R = Rz(psi) Ry(theta) Rx(phi)), w >= 0."""
    cr, sr = math.cos(phi / 2), math.sin(phi / 2)
    cp, sp = math.cos(theta / 2), math.sin(theta / 2)
    cy, sy = math.cos(psi / 2), math.sin(psi / 2)
    q = np.array([cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
                  cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy])
    return q if q[0] >= 0 else -q


def quat_to_euler(q) -> np.ndarray:
    """The ZYX Euler angles [phi, theta, psi] of a unit quaternion (Fossen (2.77)); theta
    within [-pi/2, pi/2], psi within (-pi, pi]."""
    w, x, y, z = (float(v) for v in q)
    phi = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    theta = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    psi = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return np.array([phi, theta, psi])


def normalised(q) -> np.ndarray:
    q = np.asarray(q, dtype=float)
    return q / math.sqrt(float(q @ q))


def measurement(q, rates, position, v_ned, quaternion: bool) -> tuple[np.ndarray, np.ndarray]:
    """(eta, nu) of the loop from the two messages: q [w, x, y, z] and body rates [rad/s] of
    ATTITUDE_QUATERNION, position [m] and velocity [m/s] in NED of LOCAL_POSITION_NED."""
    q = normalised(q)
    att = q if quaternion else quat_to_euler(q)
    v_body = rotation(q).T @ np.asarray(v_ned, dtype=float)
    return np.r_[np.asarray(position, dtype=float), att], np.r_[v_body, np.asarray(rates, float)]


def state_messages(eta, nu) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(q, body rates, position, v_NED) to publish of a plant state (eta with Euler angles or
    a quaternion, nu body): the inverse of :func:`measurement`."""
    eta = np.asarray(eta, dtype=float)
    q = normalised(eta[3:7]) if eta.size == 7 else euler_to_quat(*eta[3:6])
    return q, np.asarray(nu[3:], float), eta[:3].copy(), rotation(q) @ np.asarray(nu[:3], float)


def small_rotation(q, d) -> np.ndarray:
    """q (x) [1; d/2], normalised: q turned by a small body rotation d [rad] (attitude noise)."""
    w, v = float(q[0]), np.asarray(q[1:], float)
    h = np.asarray(d, float) / 2
    return normalised(np.r_[w - v @ h, v + w * h + np.cross(v, h)])
