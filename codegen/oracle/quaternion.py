"""Unit-quaternion attitude and the quaternion variant of the law, in numpy (docs/design.md,
"Quaternion attitude"), written from the text: scalar first, q rotates body -> NED.

Independent of the generator's CasADi code; T_e^-1 products are numeric solves here.
"""

from __future__ import annotations

import numpy as np

from .base import bias_of, unpack_base
from .dynamics import m2c
from .law import _v_and_l
from .kinematics import Smtrx
from .reference import reference_step
from .shapes import as_diag6

__all__ = ["quat_mult", "quat_conj", "Rquat", "Tquat", "euler_to_quat", "quat_to_euler",
           "quaternion_law", "quaternion_lyapunov", "rotation_vector", "quaternion_reference_step",
           "quaternion_adaptation", "quaternion_reference_accel"]


def quat_mult(a, b) -> np.ndarray:
    """Hamilton product a (x) b, R(a (x) b) = R(a) R(b)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return np.r_[a[0] * b[0] - a[1:] @ b[1:], a[0] * b[1:] + b[0] * a[1:] + np.cross(a[1:], b[1:])]


def quat_conj(q) -> np.ndarray:
    q = np.asarray(q, dtype=float)
    return np.r_[q[0], -q[1:]]


def Rquat(q) -> np.ndarray:
    """R = I + 2 eta S(eps) + 2 S(eps)^2 (Fossen (2011) (2.72))."""
    q = np.asarray(q, dtype=float)
    S = Smtrx(q[1:])
    return np.eye(3) + 2 * q[0] * S + 2 * S @ S


def Tquat(q) -> np.ndarray:
    """q_dot = 1/2 Tquat(q) omega (4 x 3)."""
    q = np.asarray(q, dtype=float)
    return np.vstack([-q[1:], q[0] * np.eye(3) + Smtrx(q[1:])])


def euler_to_quat(phi: float, theta: float, psi: float) -> np.ndarray:
    """Unit quaternion of R_zyx(phi, theta, psi), scalar part >= 0; defined at every pitch."""
    cr, sr = np.cos(phi / 2), np.sin(phi / 2)
    cp, sp = np.cos(theta / 2), np.sin(theta / 2)
    cy, sy = np.cos(psi / 2), np.sin(psi / 2)
    q = np.array([cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
                  cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy])
    return q if q[0] >= 0 else -q


def quat_to_euler(q) -> np.ndarray:
    """(phi, theta, psi) of a unit quaternion, or of each row of an (n, 4) array; at pitch +-90 deg
    roll and yaw are not separable (the Euler singularity), and roll is returned as 0."""
    q = np.asarray(q, dtype=float)
    w, x, y, z = np.moveaxis(q / np.linalg.norm(q, axis=-1, keepdims=True), -1, 0)
    # the entries of Rquat(q) that the angles need
    r00, r01, r10, r11 = 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * y + w * z), 1 - 2 * (x * x + z * z)
    r20, r21, r22 = 2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)
    # atan2 of the bottom row: full precision near +-90 deg, where arcsin(R[2, 0]) loses half
    theta = np.arctan2(-r20, np.hypot(r21, r22))
    pole = np.abs(r20) > 1 - 1e-12
    phi = np.where(pole, 0.0, np.arctan2(r21, r22))
    psi = np.where(pole, np.arctan2(-r01, r11), np.arctan2(r10, r00))
    return np.stack([phi, theta, psi], axis=-1)


def _errors(p, q, nu, p_r, q_r, pr_dot, w_r, pr_ddot, w_r_dot, t11, T12):
    R = Rquat(q)
    q_e = quat_mult(quat_conj(q_r), q)
    R_e = Rquat(q_e)
    v, w = nu[:3], nu[3:]
    Tp, Ta = T12[:3], T12[3:]
    e_p = p - p_r
    e_p_dot = R @ v - pr_dot
    a_p = t11 * pr_dot - Tp * e_p
    s_p = R.T @ a_p
    s_p_dot = R.T @ (t11 * pr_ddot - Tp * e_p_dot) - np.cross(w, s_p)
    eps = q_e[1:]
    T_e = q_e[0] * np.eye(3) + Smtrx(eps)                           # d/dt (2 eps) = T_e w_e
    u_r = R_e.T @ w_r
    w_e = w - u_r
    e_a, e_a_dot = 2 * eps, T_e @ w_e
    T_e_dot = -0.5 * (eps @ w_e) * np.eye(3) + Smtrx(0.5 * e_a_dot)
    g_att = np.linalg.solve(T_e, Ta * e_a)                         # T_e^-1 T12 e_a
    g_att_dot = np.linalg.solve(T_e, Ta * e_a_dot - T_e_dot @ g_att)
    s_q = np.r_[s_p, t11 * u_r - g_att]
    s_q_dot = np.r_[s_p_dot, t11 * (R_e.T @ w_r_dot - np.cross(w_e, u_r)) - g_att_dot]
    e, e_dot = np.r_[e_p, e_a], np.r_[e_p_dot, e_a_dot]
    J_q = np.zeros((6, 6))
    J_q[:3, :3], J_q[3:, 3:] = R, T_e
    sigma = t11 * e_dot + T12 * e
    return {"e": e, "e_dot": e_dot, "sigma": sigma, "sigma_q": t11 * nu - s_q, "s_q": s_q,
            "s_q_dot": s_q_dot, "J_q": J_q, "R": R}


def quaternion_law(p, q, nu, p_r, q_r, pr_dot, w_r, pr_ddot, w_r_dot, theta_b, names,
                   t11: float, T12, r) -> dict[str, np.ndarray]:
    """tau = (1/t11)(M s_q_dot + C s_q + D s_q) + g(q) - psi_b b + u*, u* = -(1/t11) J_q^T R^-1 sigma;
    returns tau and the error terms (e, e_dot, sigma, sigma_q, s_q, s_q_dot)."""
    vec = lambda x, n: np.asarray(x, dtype=float).reshape(n)  # noqa: E731
    nu = vec(nu, 6)
    st = _errors(vec(p, 3), vec(q, 4), nu, vec(p_r, 3), vec(q_r, 4), vec(pr_dot, 3), vec(w_r, 3),
                 vec(pr_ddot, 3), vec(w_r_dot, 3), float(t11), as_diag6("T12", T12))
    h = _h(st, nu, theta_b, names, float(t11))
    u_star = -(st["J_q"].T @ (st["sigma"] / as_diag6("r", r))) / t11
    return dict(st, tau=h + u_star)


def _h(st: dict, nu, theta_b, names, t11: float) -> np.ndarray:
    """(1/t11)(M s_q_dot + C(nu) s_q + D(nu) s_q) + g(q) - psi_b b, linear in theta_b."""
    M, D_L, d_Q, rest = unpack_base(theta_b, names)
    D = D_L + np.diag(d_Q * np.abs(nu))
    k = st["R"][2, :]                                     # NED down in the body frame
    g = -np.r_[rest[0] * k, np.cross(rest[1:4], k)]
    h = (M @ st["s_q_dot"] + m2c(M, nu) @ st["s_q"] + D @ st["s_q"]) / t11 + g
    bias = bias_of(theta_b, names)
    if bias is not None:
        h = h - np.r_[st["R"].T @ bias[:3], bias[3:]]
    return h


def quaternion_adaptation(st: dict, nu, names, t11: float, gamma) -> np.ndarray:
    """(27) with the quaternion regressor, before projection: -t11 Gamma psi^T sigma_q, psi's
    columns h at the unit base vectors (h is linear in theta_b)."""
    nu = np.asarray(nu, dtype=float).reshape(6)
    n = len(names)
    psi = np.column_stack([_h(st, nu, np.eye(n)[j], names, float(t11)) for j in range(n)])
    return -float(t11) * np.asarray(gamma, dtype=float) * (psi.T @ st["sigma_q"])


def quaternion_reference_accel(omega, zeta, p_r, pr_dot, q_r, w_r, p_d, q_d) -> np.ndarray:
    """The filter's accelerations at a state: omega^2 (p_d - p_r) - 2 zeta omega pr_dot and
    -Omega^2 log(q_d^* (x) q_r) - 2 Z Omega w_r."""
    omega, zeta = np.asarray(omega, dtype=float), np.asarray(zeta, dtype=float)
    a = rotation_vector(quat_mult(quat_conj(q_d), q_r))
    return np.r_[omega[:3] ** 2 * (np.asarray(p_d) - p_r) - 2 * zeta[:3] * omega[:3] * pr_dot,
                 -omega[3:] ** 2 * a - 2 * zeta[3:] * omega[3:] * w_r]


def quaternion_lyapunov(st: dict, nu, theta_b, names, K, r, q1: float, q2) -> dict[str, float]:
    """V (12) and L_q (11) with quaternion_law's error terms e, e_dot, sigma, sigma_q."""
    V, L, _ = _v_and_l(np.asarray(nu, dtype=float).reshape(6), st["e"], st["e_dot"], st["sigma"],
                       st["sigma_q"], theta_b, names, K, r, q1, q2)
    return {"V": float(V), "L": float(L)}


def rotation_vector(q) -> np.ndarray:
    """Rotation vector of the shorter of q, -q: 2 atan2(|eps|, eta) eps / |eps|, |a| <= pi."""
    q = np.asarray(q, dtype=float)
    q = -q if q[0] < 0 else q
    s = float(np.linalg.norm(q[1:]))
    if s == 0.0:
        return 2 * q[1:] / q[0]
    return 2 * np.arctan2(s, q[0]) * q[1:] / s


def quaternion_reference_step(omega, zeta, period: float, p_r, pr_dot, q_r, w_r, p_d, q_d):
    """One period of the reference on the sphere: position by the exact step of (9), attitude
    w_r_dot = -Omega^2 log(q_d^* (x) q_r) - 2 Z Omega w_r, q_r_dot = 1/2 q_r (x) [0; w_r] by one
    RK4 step, q_r normalised. Returns p_r, pr_dot, pr_ddot, q_r, w_r, w_r_dot after the step."""
    omega, zeta = np.asarray(omega, dtype=float), np.asarray(zeta, dtype=float)
    six = lambda x: np.r_[np.asarray(x, dtype=float), np.zeros(3)]  # noqa: E731
    x_n, v_n, a_n = reference_step(np.r_[omega[:3], np.ones(3)], np.r_[zeta[:3], np.ones(3)],
                                   period, six(p_r), six(pr_dot), six(p_d))
    W, Z = omega[3:], zeta[3:]
    q_d = np.asarray(q_d, dtype=float)

    def rates(q, w):
        a = rotation_vector(quat_mult(quat_conj(q_d), q))
        return 0.5 * quat_mult(q, np.r_[0.0, w]), -W * W * a - 2 * Z * W * w

    q, w, h = np.asarray(q_r, dtype=float), np.asarray(w_r, dtype=float), float(period)
    k1 = rates(q, w)
    k2 = rates(q + 0.5 * h * k1[0], w + 0.5 * h * k1[1])
    k3 = rates(q + 0.5 * h * k2[0], w + 0.5 * h * k2[1])
    k4 = rates(q + h * k3[0], w + h * k3[1])
    q_n = q + h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
    q_n = q_n / np.linalg.norm(q_n)
    w_n = w + h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
    return x_n[:3], v_n[:3], a_n[:3], q_n, w_n, rates(q_n, w_n)[1]
