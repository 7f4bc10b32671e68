"""Reference model (9) of both attitudes, in one place: the linear filter per DOF and its exact
zero-order-hold steps (the generated reference_model, the authority analysis), and the filter on
the attitude sphere of the quaternion variant (docs/design.md, "The quaternion law": its
"Reference model on the sphere").

Linear, per DOF: x_r'' + K_d x_r' + K_p x_r = K_p x_d (K_p = omega^2, K_d = 2 zeta omega), x_d
held over each period; the yaw set-point moved to the nearest equivalent angle (the reference
turns the short way).
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from codegen.facts import ssa
from codegen.model.integrate import rk4
from codegen.model.kinematics import quat_conj, quat_product

SMALL_ANGLE = 1e-6   # |eps| below this: the series of atan2(s, eta) / s


def transition(omega, zeta, t):
    """The reference model's state transition over a time t, per DOF: the entries (p00, p01,
    p10, p11) of e^{A t}, A = [[0, 1], [-omega^2, -2 zeta omega]], for arrays of t (broadcast
    against omega). From e^{A t} = e^{s t} (cosh(q t) I + sinh(q t) / q (A - s I)), s = -zeta
    omega, q^2 = omega^2 (zeta^2 - 1), written with exponents of real part <= 0 (no overflow)."""
    omega, zeta = np.asarray(omega, dtype=float), np.asarray(zeta, dtype=float)
    s = -zeta * omega
    q = np.sqrt((omega * omega * (zeta * zeta - 1.0)).astype(complex))
    up, down = np.exp((s + q) * t), np.exp((s - q) * t)
    cosh = (0.5 * (up + down)).real                              # e^{st} cosh(qt)
    tiny = np.abs(q) < 1e-9 * np.maximum(omega, 1e-300)
    # q -> 0: sinh(q t) / q -> t, so e^{st} sinh(qt)/q -> t e^{st} = t e^{st} cosh(0); the
    # complex exp of both terms, never numpy's real one (its SIMD exp differs from libm's by an
    # ulp on some CPUs and numpy versions, and the constants are in the golden files)
    sinh = np.where(tiny, t * cosh, ((up - down) / (2 * np.where(tiny, 1.0, q))).real)
    zw = zeta * omega
    return cosh + zw * sinh, sinh, -omega * omega * sinh, cosh - zw * sinh


def reference_run(omega, zeta, period: float, setpoints: np.ndarray):
    """(x_r, x_r', x_r'') of the reference model (9) over a set-point program (N, 6), started at
    the first set point, at the control period: the exact (zero-order-hold) steps of the
    generated code, each constant stretch of set points in closed form, and the yaw set point
    moved to the nearest equivalent angle where it changes (the reference turns the short way).
    omega may be (K, 6), K reference models side by side: then every output is (N, K, 6)."""
    omega = np.asarray(omega, dtype=float)
    batch = omega.reshape(-1, 6)
    zeta = np.asarray(zeta, dtype=float)
    w2, d = batch ** 2, 2 * zeta * batch
    setpoints = np.asarray(setpoints, dtype=float)
    n = len(setpoints)
    changes = np.flatnonzero(np.any(setpoints[1:] != setpoints[:-1], axis=1)) + 1
    starts = np.concatenate([[0], changes]).astype(int)
    stops = np.concatenate([changes, [n]]).astype(int)
    xs, vs, acc = (np.empty((n,) + batch.shape) for _ in range(3))
    x = np.repeat(setpoints[:1], len(batch), axis=0)
    v = np.zeros_like(x)
    for k0, k1 in zip(starts, stops):
        target = np.repeat(setpoints[k0][None, :], len(batch), axis=0)
        target[:, 5] = x[:, 5] + ssa(target[:, 5] - x[:, 5])
        y0 = x - target
        t = (np.arange(1, k1 - k0 + 1) * period)[:, None, None]
        p00, p01, p10, p11 = transition(batch, zeta, t)
        xs[k0:k1] = target + p00 * y0 + p01 * v
        vs[k0:k1] = p10 * y0 + p11 * v
        acc[k0:k1] = w2 * (target - xs[k0:k1]) - d * vs[k0:k1]
        x, v = xs[k1 - 1].copy(), vs[k1 - 1].copy()
    out = xs, vs, acc
    return out if omega.ndim == 2 else tuple(a[:, 0, :] for a in out)


def reference_step(omega, zeta, h: float, x_r: ca.SX, xr_dot: ca.SX, x_d: ca.SX):
    """One exact step of (9); the yaw set-point is first moved to the nearest equivalent angle
    (the reference turns the short way). Returns (x_r+, xr_dot+, xr_ddot+)."""
    p00, p01, p10, p11 = (ca.DM(p) for p in transition(omega, zeta, h))
    x_d = ca.vertcat(x_d[0:5], x_r[5] + ssa(x_d[5] - x_r[5], ca))
    # in error coordinates y = x_r - x_d (x_d held): [y; v]+ = Phi [y; v]. The same exact step as
    # Phi [x; v] + Gamma x_d, but the equilibrium x_r = x_d is exact in floating point (with
    # Gamma, Phi_00 + Gamma_0 != 1 after rounding left x_r ~1e-4 m off in float)
    y = x_r - x_d
    x = x_d + p00 * y + p01 * xr_dot
    v = p10 * y + p11 * xr_dot
    W, Z = ca.DM(np.asarray(omega, dtype=float)), ca.DM(np.asarray(zeta, dtype=float))
    return x, v, W * W * (x_d - x) - 2 * Z * W * v


def reference_accel(omega, zeta, x_r, xr_dot, x_d):
    """The acceleration of (9) at a state (the loop's restart), the yaw set-point wrapped."""
    W, Z = ca.DM(np.asarray(omega, dtype=float)), ca.DM(np.asarray(zeta, dtype=float))
    x_d = ca.vertcat(x_d[0:5], x_r[5] + ssa(x_d[5] - x_r[5], ca))
    return W * W * (x_d - x_r) - 2 * Z * W * xr_dot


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
    """(q_r_dot, w_r_dot) of the filter on the sphere: w_r_dot = -Omega^2 a - 2 Z Omega w_r,
    q_r_dot = 1/2 q_r (x) [0; w_r], a the rotation vector of q_d^* (x) q_r (the reference relative
    to the set-point); Omega, Z the spec's omega, zeta of roll, pitch, yaw."""
    W, Z = ca.DM(omega[3:6]), ca.DM(zeta[3:6])
    a = rotation_vector(quat_product(quat_conj(q_d), q_r))
    w_dot = -W * W * a - 2 * Z * W * w_r
    q_dot = 0.5 * quat_product(q_r, ca.vertcat(0, w_r))
    return q_dot, w_dot


def sphere_step(omega, zeta, period: float, x_r, xr_dot, x_d):
    """One period of the quaternion reference, poses [p; q], rates [NED linear; body angular]:
    (x_r+, xr_dot+, xr_ddot+), the accelerations those of the filter at the new state. The
    position steps exactly by (9), the attitude by one classical RK4 step of (q_r, w_r), q_r then
    normalised (local error O((omega T)^5))."""
    six = lambda x: ca.vertcat(x[0:3], ca.SX.zeros(3))  # noqa: E731
    ones = np.ones(3)
    lin = np.r_[np.asarray(omega, dtype=float)[0:3], ones], np.r_[np.asarray(zeta, dtype=float)[0:3], ones]
    x_n, v_n, a_n = reference_step(*lin, period, six(x_r), six(xr_dot), six(x_d))
    q_d = x_d[3:7]
    q_n, w_n = rk4(lambda q, w: attitude_rates(omega, zeta, q, w, q_d), (x_r[3:7], xr_dot[3:6]),
                   period)
    q_n = q_n / ca.norm_2(q_n)
    _, wdot_n = attitude_rates(omega, zeta, q_n, w_n, q_d)
    return (ca.vertcat(x_n[0:3], q_n), ca.vertcat(v_n[0:3], w_n), ca.vertcat(a_n[0:3], wdot_n))


def sphere_accel(omega, zeta, x_r, xr_dot, x_d):
    """The quaternion reference's accelerations at a state (the loop's restart)."""
    W, Z = np.asarray(omega, dtype=float)[0:3], np.asarray(zeta, dtype=float)[0:3]
    accel_p = ca.DM(W * W) * (x_d[0:3] - x_r[0:3]) - ca.DM(2 * Z * W) * xr_dot[0:3]
    _, accel_w = attitude_rates(omega, zeta, x_r[3:7], xr_dot[3:6], x_d[3:7])
    return ca.vertcat(accel_p, accel_w)
