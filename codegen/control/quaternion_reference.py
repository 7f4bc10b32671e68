"""Reference model (9) on the attitude sphere, in CasADi SX (docs/design.md, "Quaternion attitude").

Position: the linear second-order filter of (9) per NED axis, as in the Euler variant.
Attitude, with q_r the reference quaternion and w_r its body rate:

    q_de  = q_d^* (x) q_r (the reference relative to the set-point), taken with eta >= 0
    a     = log(q_de) = 2 atan2(|eps|, eta) eps / |eps|     rotation vector, |a| <= pi: the short way
    w_r_dot = -Omega^2 a - 2 Z Omega w_r,   q_r_dot = 1/2 q_r (x) [0; w_r]

Omega, Z: the spec's omega, zeta of roll, pitch, yaw (about the reference's own axes). For small
errors a is the roll/pitch/yaw error, so near level flight this is the Euler filter. One period
is one classical RK4 step of (q_r, w_r), q_r then normalised (local error O((omega T)^5); the
position part is the exact step of the linear filter).
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from codegen.control.reference import reference_step
from codegen.model.quaternion import quat_conj, quat_product

SMALL_ANGLE = 1e-6   # |eps| below this: the series of atan2(s, eta) / s


def rotation_vector(q) -> ca.SX:
    """log of a unit quaternion as a rotation vector, |a| <= pi: the sign of q is chosen so
    that eta >= 0, i.e. the shorter of the two rotations that q and -q describe."""
    sign = ca.if_else(q[0] < 0, -1, 1)
    eta, eps = sign * q[0], sign * q[1:4]
    s = ca.norm_2(eps)
    ratio = ca.if_else(s < SMALL_ANGLE, (1 - s * s / (3 * eta * eta)) / eta,
                       ca.atan2(s, eta) / ca.fmax(s, SMALL_ANGLE))
    return 2 * ratio * eps


def attitude_rates(omega, zeta, q_r, w_r, q_d):
    """(q_r_dot, w_r_dot) of the attitude filter."""
    W, Z = ca.DM(omega[3:6]), ca.DM(zeta[3:6])
    a = rotation_vector(quat_product(quat_conj(q_d), q_r))
    w_dot = -W * W * a - 2 * Z * W * w_r
    q_dot = 0.5 * quat_product(q_r, ca.vertcat(0, w_r))
    return q_dot, w_dot


def quaternion_reference_step(omega, zeta, period: float, p_r, pr_dot, q_r, w_r, p_d, q_d):
    """One period: (p_r, pr_dot, pr_ddot, q_r, w_r, w_r_dot) at the end of it, the accelerations
    those of the filter at the new state (what the law needs with it)."""
    x_r6 = ca.vertcat(p_r, ca.SX.zeros(3))
    v_r6 = ca.vertcat(pr_dot, ca.SX.zeros(3))
    x_d6 = ca.vertcat(p_d, ca.SX.zeros(3))
    omega6 = np.r_[np.asarray(omega, dtype=float)[0:3], np.ones(3)]
    zeta6 = np.r_[np.asarray(zeta, dtype=float)[0:3], np.ones(3)]
    x_n, v_n, a_n = reference_step(omega6, zeta6, period, x_r6, v_r6, x_d6)

    def f(q, w):
        return attitude_rates(omega, zeta, q, w, q_d)

    h = period
    k1q, k1w = f(q_r, w_r)
    k2q, k2w = f(q_r + 0.5 * h * k1q, w_r + 0.5 * h * k1w)
    k3q, k3w = f(q_r + 0.5 * h * k2q, w_r + 0.5 * h * k2w)
    k4q, k4w = f(q_r + h * k3q, w_r + h * k3w)
    q_n = q_r + h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q)
    q_n = q_n / ca.norm_2(q_n)
    w_n = w_r + h / 6 * (k1w + 2 * k2w + 2 * k3w + k4w)
    _, wdot_n = f(q_n, w_n)
    return x_n[0:3], v_n[0:3], a_n[0:3], q_n, w_n, wdot_n
