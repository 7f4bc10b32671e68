"""Reference model (9) per DOF: its continuous right-hand side and its exact zero-order-hold
step (closed form, no matrix exponential), the yaw set point moved to turn the short way; and
the quaternion variant's filter on the attitude sphere (docs/design.md, "The quaternion law")."""

from __future__ import annotations

import math

import numpy as np

from .kinematics import quat_conj, quat_mult, ssa
from .shapes import as_diag6, as_vec6

__all__ = ["YAW", "wrap_setpoint", "reference_rhs", "reference_step", "rotation_vector",
           "sphere_step", "sphere_accel"]


YAW = 5  #: index of yaw in eta / x_r / x_d


def wrap_setpoint(x_r, x_d) -> np.ndarray:
    """Set point with yaw replaced by ``x_r[5] + ssa(x_d[5] - x_r[5])`` (turn the short way)."""
    x_d = as_vec6("x_d", x_d).copy()
    x_r = as_vec6("x_r", x_r)
    x_d[YAW] = x_r[YAW] + ssa(x_d[YAW] - x_r[YAW])
    return x_d


def _omega_zeta(omega, zeta):
    omega, zeta = as_diag6("omega", omega), as_diag6("zeta", zeta)
    if not np.all(np.isfinite(omega)) or np.any(omega <= 0):
        raise ValueError(f"reference model: omega must be > 0, got {omega.tolist()}")
    if not np.all(np.isfinite(zeta)) or np.any(zeta < 0):
        raise ValueError(f"reference model: zeta must be >= 0, got {zeta.tolist()}")
    return omega, zeta


def reference_rhs(omega, zeta, x_r, xr_dot, x_d):
    """Continuous reference model (9), per DOF, with the yaw set point wrapped.

    .. math:: \\ddot x_r = \\omega^2 (x_d - x_r) - 2\\zeta\\omega\\dot x_r

    Returns
    -------
    (xr_dot (6,), xr_ddot (6,))
    """
    omega, zeta = _omega_zeta(omega, zeta)
    x_r, xr_dot = as_vec6("x_r", x_r), as_vec6("xr_dot", xr_dot)
    x_d = wrap_setpoint(x_r, x_d)
    return xr_dot.copy(), omega ** 2 * (x_d - x_r) - 2.0 * zeta * omega * xr_dot


def _series_cos_sinc(z: float, terms: int = 24):
    """``cos(sqrt z)`` and ``sin(sqrt z)/sqrt z`` by their power series (any sign of z)."""
    c = s = 0.0
    term_c, term_s = 1.0, 1.0
    for k in range(terms):
        c += term_c
        s += term_s
        term_c *= -z / ((2 * k + 1) * (2 * k + 2))
        term_s *= -z / ((2 * k + 2) * (2 * k + 3))
    return c, s


def _oscillator_step(omega: float, zeta: float, h: float, y0: float, v0: float):
    """Exact solution of ``y'' + 2 zeta omega y' + omega^2 y = 0`` after time h.

    With ``a = zeta omega`` and ``s = 1 - zeta^2``:

    .. math::
        y(h) = e^{-ah}\\,[\\,c\\,y_0 + S\\,(v_0 + a y_0)\\,],\\quad
        v(h) = e^{-ah}\\,[\\,c\\,v_0 - S\\,(\\omega^2 y_0 + a v_0)\\,]

    where ``c = cos(w h)``, ``S = sin(w h)/w`` with ``w = omega sqrt(s)`` (under-damped),
    ``c = 1``, ``S = h`` (critical), ``c = cosh(b h)``, ``S = sinh(b h)/b`` with
    ``b = omega sqrt(-s)`` (over-damped). Near critical damping (``|s omega^2 h^2| < 0.5``)
    ``c`` and ``S`` come from their power series in ``z = s omega^2 h^2``, which is exact to
    rounding and continuous through ``zeta = 1``.
    """
    a = zeta * omega
    s = (1.0 - zeta) * (1.0 + zeta)
    z = s * omega * omega * h * h
    if abs(z) < 0.5:
        c, sinc = _series_cos_sinc(z)
        e = math.exp(-a * h)
        ec, eS = e * c, e * h * sinc
    elif s > 0:
        w = omega * math.sqrt(s)
        e = math.exp(-a * h)
        ec, eS = e * math.cos(w * h), e * math.sin(w * h) / w
    else:
        # over-damped: e^{-ah} cosh(bh) = e^{(b-a)h} (1 + e^{-2bh}) / 2 etc. (no overflow)
        root = math.sqrt((zeta - 1.0) * (zeta + 1.0))
        b = omega * root
        slow = math.exp(-omega * h / (zeta + root))       # e^{(b - a) h}, b - a < 0
        fast = math.exp(-2.0 * b * h)
        ec = slow * (1.0 + fast) / 2.0
        eS = slow * (-math.expm1(-2.0 * b * h)) / (2.0 * b)
    y = ec * y0 + eS * (v0 + a * y0)
    v = ec * v0 - eS * (omega * omega * y0 + a * v0)
    return y, v


def reference_step(omega, zeta, h: float, x_r, xr_dot, x_d):
    """One exact (zero-order-hold) step of the reference model (9) over a period h.

    Per DOF, with ``x_d`` held constant over the step (yaw set point first replaced by
    ``x_r[5] + ssa(x_d[5] - x_r[5])``),

    .. math:: \\ddot x_r + 2\\zeta\\omega\\dot x_r + \\omega^2 x_r = \\omega^2 x_d

    is solved in closed form for ``y = x_r - x_d`` (see :func:`_oscillator_step`); no matrix
    exponential is used. ``x_r`` is not wrapped (it stays continuous; errors are wrapped).

    Parameters
    ----------
    omega : scalar or (6,), > 0     natural frequency [rad/s]
    zeta : scalar or (6,), >= 0     relative damping
    h : float, >= 0                 step [s]
    x_r, xr_dot, x_d : (6,)

    Returns
    -------
    (x_r_next, xr_dot_next, xr_ddot_next) : three (6,) ndarrays, the acceleration being the
    model's at the new state with the same (wrapped) set point:
    ``omega^2 (x_d - x_r_next) - 2 zeta omega xr_dot_next``.
    """
    omega, zeta = _omega_zeta(omega, zeta)
    h = float(h)
    if not math.isfinite(h) or h < 0:
        raise ValueError(f"reference_step: h must be >= 0, got {h}")
    x_r, xr_dot = as_vec6("x_r", x_r), as_vec6("xr_dot", xr_dot)
    x_d = wrap_setpoint(x_r, x_d)
    x_next = np.empty(6)
    v_next = np.empty(6)
    for i in range(6):
        y, v = _oscillator_step(float(omega[i]), float(zeta[i]), h, x_r[i] - x_d[i], xr_dot[i])
        x_next[i] = x_d[i] + y
        v_next[i] = v
    acc = omega ** 2 * (x_d - x_next) - 2.0 * zeta * omega * v_next
    return x_next, v_next, acc


def rotation_vector(q) -> np.ndarray:
    """Rotation vector of the shorter of q, -q: 2 atan2(|eps|, eta) eps / |eps|, |a| <= pi."""
    q = np.asarray(q, dtype=float)
    q = -q if q[0] < 0 else q
    s = float(np.linalg.norm(q[1:]))
    if s == 0.0:
        return 2 * q[1:] / q[0]
    return 2 * np.arctan2(s, q[0]) * q[1:] / s


def sphere_accel(omega, zeta, p_r, pr_dot, q_r, w_r, p_d, q_d) -> np.ndarray:
    """The filter's accelerations at a state: omega^2 (p_d - p_r) - 2 zeta omega pr_dot and
    -Omega^2 log(q_d^* (x) q_r) - 2 Z Omega w_r."""
    omega, zeta = np.asarray(omega, dtype=float), np.asarray(zeta, dtype=float)
    a = rotation_vector(quat_mult(quat_conj(q_d), q_r))
    return np.r_[omega[:3] ** 2 * (np.asarray(p_d) - p_r) - 2 * zeta[:3] * omega[:3] * pr_dot,
                 -omega[3:] ** 2 * a - 2 * zeta[3:] * omega[3:] * w_r]


def sphere_step(omega, zeta, period: float, p_r, pr_dot, q_r, w_r, p_d, q_d):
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
