"""Oracle of the optimal and adaptive control law (numpy), written from the equations.

Paper: "Optimal and adaptive control of underwater vehicles" (ACC 1993), sections 6-7, with
Johansson's (1990) optimal-gain construction; DESIGN.md sec. 4 for the body-frame form. The
equation numbers in the docstrings are the paper's. This module imports nothing outside
``codegen.oracle`` and never imports casadi.

Notation (SI units, rad)
------------------------
``eta`` (6)                  NED pose ``[x y z phi theta psi]``
``nu`` (6)                   body velocity ``[u v w p q r]``
``x_r, xr_dot, xr_ddot`` (6) reference-model position / velocity / acceleration (NED, like eta)
``x_d`` (6)                  set point of the reference model
``t11`` (scalar), ``T12`` (6,) diagonal, ``r`` (6,) diagonal of R, ``K`` (6, 6)

Errors and sliding quantities (yaw error wrapped with :func:`ssa`):

.. math::
    \\tilde x = \\eta - x_r,\\quad \\dot{\\tilde x} = J(\\eta)\\nu - \\dot x_r,\\quad
    \\sigma = t_{11}\\dot{\\tilde x} + T_{12}\\tilde x,\\quad \\sigma_q = J^{-1}(\\eta)\\sigma

so that ``sigma_q = t11 nu - s_q`` (Slotine-Li with ``nu_r = s_q / t11``).

Base parameter vector ``theta_b``
---------------------------------
Only ``M = M_RB + M_A`` enters the law, so the controller uses 37 identifiable combinations
(order given by the name list, see :func:`base_names`):

=========================  =====================================================================
name                       meaning
=========================  =====================================================================
``M_ij`` (1<=i<=j<=6)      upper triangle of the TOTAL (symmetric) mass matrix ``M = M_RB + M_A``
``DL_i`` or ``DL_ij``      linear damping: diagonal (6) or full (36, row i col j)
``DQ_i``                   quadratic damping diagonal ``d_Q``
``W_minus_B``              W - B [N]
``xgW_minus_xbB`` etc.     x_g W - x_b B, y_g W - y_b B, z_g W - z_b B [N m]
=========================  =====================================================================

Lyapunov identity implemented (Lemma 1 / Theorem 1, DESIGN.md sec. 4): with the TRUE
parameters in ``M`` and ``D``,

.. math::
    V = \\tfrac12\\sigma_q^T M\\sigma_q + \\tfrac12\\tilde x^T K\\tilde x,\\qquad
    L = \\tfrac12(q_1\\dot{\\tilde x}^T\\dot{\\tilde x} + \\tilde x^T Q_2\\tilde x)
        + \\tfrac12\\sigma^T R^{-1}\\sigma + \\sigma_q^T D(\\nu)\\sigma_q

(coefficient 1 on the damping term, ``u = -R^-1 sigma``), and ``dV/dt = -L`` exactly along the
closed loop with exact parameters. With adaptation
``V_e = V + 1/2 theta_tilde^T K_theta theta_tilde`` satisfies ``dV_e/dt = -L`` (no projection,
every parameter with a nonzero error adapted) and ``dV_e/dt <= -L`` with projection, provided
the true parameters lie inside the bounds.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from functools import lru_cache
from typing import Mapping, Optional, Sequence

import numpy as np

from .dynamics import gvect, m2c
from .kinematics import J, J_inv, J_inv_dot, ssa
from .parameters import (ThetaNameError, VehicleParameters, classify_damping, damping_entries,
                         group_names)

__all__ = [
    "BaseLayout", "base_names", "base_layout", "unpack_base", "pack_base",
    "base_from_parameters",
    "optimal_gains", "riccati_residual",
    "wrap_setpoint", "reference_rhs", "reference_step",
    "tracking_errors", "sliding_terms", "h_term", "control_law", "regressor", "adaptation",
    "lyapunov", "closed_loop_rhs",
]

YAW = 5  #: index of yaw in eta / x_r / x_d


# ---------------------------------------------------------------------------------------------
# Base parameter vector
# ---------------------------------------------------------------------------------------------

_RESTORING_NAMES = ("W_minus_B", "xgW_minus_xbB", "ygW_minus_ybB", "zgW_minus_zbB")
_RE_M = re.compile(r"M_([1-6])([1-6])")


def base_names(full_DL: bool = False) -> list[str]:
    """Canonical order of the base parameter names.

    ``M_11 M_12 ... M_16 M_22 ... M_66`` (21, upper triangle row by row), ``DL_1..DL_6`` (or
    ``DL_11 ... DL_66`` row-major when ``full_DL``), ``DQ_1..DQ_6``, ``W_minus_B``,
    ``xgW_minus_xbB``, ``ygW_minus_ybB``, ``zgW_minus_zbB``: 37 names (67 with a full D_L).
    """
    names = [f"M_{i}{j}" for i in range(1, 7) for j in range(i, 7)]
    if full_DL:
        names += [f"DL_{i}{j}" for i in range(1, 7) for j in range(1, 7)]
    else:
        names += [f"DL_{i}" for i in range(1, 7)]
    names += [f"DQ_{i}" for i in range(1, 7)]
    names += list(_RESTORING_NAMES)
    return names


@dataclass(frozen=True)
class BaseLayout:
    """Index map of a base-parameter name list (0-based indices into ``theta_b``).

    ``M_entries`` and ``DL_entries`` hold ``(theta_index, row, col)``; ``M_entries`` lists the
    upper triangle only (the matrix is symmetric).
    """

    names: tuple[str, ...]
    M_entries: tuple[tuple[int, int, int], ...]
    DL_entries: tuple[tuple[int, int, int], ...]
    DL_full: bool
    DQ: tuple[int, ...]
    restoring: tuple[int, int, int, int]


def _classify(name: str):
    if name in _RESTORING_NAMES:
        return "restoring", _RESTORING_NAMES.index(name)
    if mt := _RE_M.fullmatch(name):
        i, j = int(mt.group(1)) - 1, int(mt.group(2)) - 1
        return ("M", (i, j)) if i <= j else None
    return classify_damping(name)


@lru_cache(maxsize=64)
def _base_layout(names: tuple[str, ...]) -> BaseLayout:
    groups, DL_full = group_names(
        names, _classify, "base parameter",
        "M_ij (1<=i<=j<=6, total mass matrix M_RB + M_A), DL_i or DL_ij, DQ_i, W_minus_B, "
        "xgW_minus_xbB/ygW_minus_ybB/zgW_minus_zbB", base_names)
    DL_entries = damping_entries(groups, DL_full)
    return BaseLayout(
        names=names,
        M_entries=tuple((k, i, j) for (i, j), k in sorted(groups["M"].items())),
        DL_entries=DL_entries, DL_full=DL_full,
        DQ=tuple(groups["DQ"][a] for a in range(6)),
        restoring=tuple(groups["restoring"][a] for a in range(4)),
    )


def base_layout(names: Sequence[str]) -> BaseLayout:
    """Interpret a base-parameter name list (cached per name tuple).

    Raises
    ------
    ThetaNameError (ValueError)
        Unknown (including ``M_ij`` with i > j), duplicate or missing names, or mixed
        ``DL_i`` / ``DL_ij`` forms.
    """
    return _base_layout(tuple(names))


def unpack_base(theta_b, names: Sequence[str]):
    """Decode ``theta_b`` with its name list.

    .. math:: M = M^T = M_{RB} + M_A,\\quad D_L,\\quad d_Q,\\quad
              (W-B,\\; x_gW - x_bB,\\; y_gW - y_bB,\\; z_gW - z_bB)

    Returns
    -------
    (M (6, 6), D_L (6, 6), d_Q (6,), restoring (4,)) : ndarrays
        ``restoring = [W_minus_B, xgW_minus_xbB, ygW_minus_ybB, zgW_minus_zbB]``.

    Raises
    ------
    ThetaNameError (ValueError)
        Name list problems (see :func:`base_layout`), or a theta_b of the wrong shape.
    """
    layout = base_layout(names)
    theta_b = np.asarray(theta_b, dtype=float)
    n = len(layout.names)
    if theta_b.shape not in ((n,), (n, 1), (1, n)):
        raise ThetaNameError(f"theta_b has shape {theta_b.shape}, expected ({n},) to match its "
                             "name list")
    theta_b = theta_b.reshape(n)
    M = np.zeros((6, 6))
    for k, i, j in layout.M_entries:
        M[i, j] = M[j, i] = theta_b[k]
    D_L = np.zeros((6, 6))
    for k, i, j in layout.DL_entries:
        D_L[i, j] = theta_b[k]
    return M, D_L, theta_b[list(layout.DQ)].copy(), theta_b[list(layout.restoring)].copy()


def pack_base(values: Mapping[str, float], names: Sequence[str]) -> np.ndarray:
    """Build ``theta_b`` in the order of ``names`` from a name -> value mapping (all required)."""
    layout = base_layout(names)
    missing = [n for n in layout.names if n not in values]
    extra = sorted(set(values) - set(layout.names))
    if missing or extra:
        raise ThetaNameError(f"pack_base: missing values for {missing}, values without a name "
                             f"slot {extra}")
    return np.array([float(values[n]) for n in layout.names])


def base_from_parameters(params: VehicleParameters, names: Sequence[str]) -> np.ndarray:
    """Map decoded physical parameters (47-vector theta) to the base vector ``theta_b``.

    ``M = M_RB + M_A``; damping and restoring are copied. A diagonal ``DL_i`` layout requires a
    diagonal ``params.D_L`` (ValueError otherwise: the base set could not represent it).
    """
    layout = base_layout(names)
    out = np.zeros(len(layout.names))
    M = params.M_RB + params.M_A
    M = 0.5 * (M + M.T)
    for k, i, j in layout.M_entries:
        out[k] = M[i, j]
    if not layout.DL_full and np.any(params.D_L != np.diag(np.diag(params.D_L))):
        raise ValueError("base_from_parameters: D_L is not diagonal but the base names use DL_i")
    for k, i, j in layout.DL_entries:
        out[k] = params.D_L[i, j]
    out[list(layout.DQ)] = params.d_Q
    out[list(layout.restoring)] = [params.W_minus_B, *params.rW_minus_rB]
    return out


# ---------------------------------------------------------------------------------------------
# Optimal gains (13)
# ---------------------------------------------------------------------------------------------

def _diag6(name: str, value) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        arr = np.full(6, float(arr))
    if arr.shape != (6,):
        raise ValueError(f"{name} must be a scalar or a (6,) diagonal, got shape {arr.shape}")
    return arr


def _vec6(name: str, value) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.shape not in ((6,), (6, 1), (1, 6)):
        raise ValueError(f"{name} has shape {arr.shape}, expected (6,)")
    return arr.reshape(6)


def optimal_gains(r, q1: float, q2):
    """Optimal gains of Johansson's construction, paper eq. (13), with ``T11 = t11*I``.

    With ``R = diag(r)``, ``Q1 = q1 I`` and ``Q2 = diag(q2)``, equations (13) read

    .. math:: Q_1 = T_{11}^T R^{-1} T_{11},\\quad Q_2 = T_{12}^T R^{-1} T_{12},\\quad
              K = T_{11}^T R^{-1} T_{12}

    and ``T11 = t11 I`` forces ``R = r1 I``. Then

    .. math:: t_{11} = \\sqrt{r_1 q_1},\\quad T_{12,i} = \\sqrt{r_1 q_{2,i}},\\quad
              K = t_{11}\\,\\mathrm{diag}(T_{12}) / r_1

    Parameters
    ----------
    r : (6,) or scalar, > 0     diagonal of R (all entries must be equal)
    q1 : float, > 0             Q1 = q1 I
    q2 : (6,) or scalar, > 0    diagonal of Q2

    Returns
    -------
    (t11 : float, T12 : (6,) diagonal, K : (6, 6) symmetric positive definite)

    Raises
    ------
    ValueError
        Non-positive weights, or distinct entries of R (no solution with T11 = t11*I).
    """
    r = _diag6("r", r)
    q2 = _diag6("q2", q2)
    q1 = float(q1)
    if not np.all(np.isfinite(r)) or np.any(r <= 0):
        raise ValueError(f"R = diag(r) must be positive definite, got r = {r.tolist()}")
    if not math.isfinite(q1) or q1 <= 0:
        raise ValueError(f"Q1 = q1*I needs q1 > 0, got q1 = {q1}")
    if not np.all(np.isfinite(q2)) or np.any(q2 <= 0):
        raise ValueError(f"Q2 = diag(q2) must be positive definite, got q2 = {q2.tolist()}")
    if np.any(r != r[0]):
        raise ValueError(f"R = diag({r.tolist()}) has distinct entries: with T11 = t11*I "
                         "equation (13) Q1 = T11^T R^-1 T11 = q1*I requires R = r1*I")
    r1 = float(r[0])
    t11 = math.sqrt(r1 * q1)
    T12 = np.sqrt(r1 * q2)
    K = np.diag(t11 * T12 / r1)
    return t11, T12, K


def riccati_residual(t11: float, T12, K, r, q1: float, q2) -> float:
    """Largest absolute residual of the three equations (13) with ``T11 = t11 I``.

    .. math:: \\max\\big(|q_1 I - t_{11}^2 R^{-1}|,\\; |Q_2 - T_{12} R^{-1} T_{12}|,\\;
              |K - t_{11} R^{-1} T_{12}|\\big)\\quad\\text{(entrywise, 6x6 matrices)}
    """
    r, q2, T12 = _diag6("r", r), _diag6("q2", q2), _diag6("T12", T12)
    K = np.asarray(K, dtype=float)
    R_inv = np.diag(1.0 / r)
    T12m = np.diag(T12)
    res1 = float(q1) * np.eye(6) - t11 * R_inv * t11
    res2 = np.diag(q2) - T12m @ R_inv @ T12m
    res3 = K - t11 * R_inv @ T12m
    return float(max(np.abs(res1).max(), np.abs(res2).max(), np.abs(res3).max()))


# ---------------------------------------------------------------------------------------------
# Reference model (9)
# ---------------------------------------------------------------------------------------------

def wrap_setpoint(x_r, x_d) -> np.ndarray:
    """Set point with yaw replaced by ``x_r[5] + ssa(x_d[5] - x_r[5])`` (turn the short way)."""
    x_d = _vec6("x_d", x_d).copy()
    x_r = _vec6("x_r", x_r)
    x_d[YAW] = x_r[YAW] + ssa(x_d[YAW] - x_r[YAW])
    return x_d


def _omega_zeta(omega, zeta):
    omega, zeta = _diag6("omega", omega), _diag6("zeta", zeta)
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
    x_r, xr_dot = _vec6("x_r", x_r), _vec6("xr_dot", xr_dot)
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
    x_r, xr_dot = _vec6("x_r", x_r), _vec6("xr_dot", xr_dot)
    x_d = wrap_setpoint(x_r, x_d)
    x_next = np.empty(6)
    v_next = np.empty(6)
    for i in range(6):
        y, v = _oscillator_step(float(omega[i]), float(zeta[i]), h, x_r[i] - x_d[i], xr_dot[i])
        x_next[i] = x_d[i] + y
        v_next[i] = v
    acc = omega ** 2 * (x_d - x_next) - 2.0 * zeta * omega * v_next
    return x_next, v_next, acc


# ---------------------------------------------------------------------------------------------
# Control law (19)-(21) in the body frame
# ---------------------------------------------------------------------------------------------

def tracking_errors(eta, nu, x_r, xr_dot):
    """``e = eta - x_r`` (yaw wrapped with ssa) and ``e_dot = J(eta) nu - xr_dot``."""
    eta, nu = _vec6("eta", eta), _vec6("nu", nu)
    x_r, xr_dot = _vec6("x_r", x_r), _vec6("xr_dot", xr_dot)
    e = eta - x_r
    e[YAW] = ssa(e[YAW])
    return e, J(eta) @ nu - xr_dot


def sliding_terms(eta, nu, x_r, xr_dot, xr_ddot, t11: float, T12) -> dict[str, np.ndarray]:
    """Errors, sliding vectors and the reference velocity of the law.

    .. math::
        \\sigma = t_{11}\\dot{\\tilde x} + T_{12}\\tilde x,\\quad
        \\sigma_q = J^{-1}\\sigma,\\quad
        s_q = J^{-1}(\\eta)(t_{11}\\dot x_r - T_{12}\\tilde x)\\ \\text{(21)},

    .. math::
        \\dot s_q = \\dot J^{-1}(\\eta,\\nu)(t_{11}\\dot x_r - T_{12}\\tilde x)
                  + J^{-1}(\\eta)(t_{11}\\ddot x_r - T_{12}\\dot{\\tilde x})

    Returns
    -------
    dict with ``e, e_dot, sigma, sigma_q, s_q, s_q_dot`` (6,) and ``J, J_inv`` (6, 6).
    """
    T12 = _diag6("T12", T12)
    xr_dot, xr_ddot = _vec6("xr_dot", xr_dot), _vec6("xr_ddot", xr_ddot)
    eta, nu = _vec6("eta", eta), _vec6("nu", nu)
    e, e_dot = tracking_errors(eta, nu, x_r, xr_dot)
    Jm, Ji = J(eta), J_inv(eta)
    sigma = t11 * e_dot + T12 * e
    w = t11 * xr_dot - T12 * e
    s_q = Ji @ w
    s_q_dot = J_inv_dot(eta, nu) @ w + Ji @ (t11 * xr_ddot - T12 * e_dot)
    return {"e": e, "e_dot": e_dot, "sigma": sigma, "sigma_q": Ji @ sigma, "s_q": s_q,
            "s_q_dot": s_q_dot, "J": Jm, "J_inv": Ji}


def _h_from(M, D_L, d_Q, restoring, eta, nu, s_q, s_q_dot, t11) -> np.ndarray:
    """``(1/t11)[M s_q_dot + C(nu) s_q + D(nu) s_q] + g(eta)``, C = m2c(M, nu)."""
    D = D_L + np.diag(d_Q * np.abs(nu))
    return ((M @ s_q_dot + m2c(M, nu) @ s_q + D @ s_q) / t11
            + gvect(float(restoring[0]), restoring[1:4], float(eta[3]), float(eta[4])))


def h_term(eta, nu, x_r, xr_dot, xr_ddot, theta_b, names, t11: float, T12) -> np.ndarray:
    """Model-based part of the law (19), linear in ``theta_b``.

    .. math:: h(\\theta_b) = \\tfrac1{t_{11}}\\,[M\\dot s_q + C(\\nu)s_q + D(\\nu)s_q] + g(\\eta),
              \\quad C(\\nu) = \\mathrm{m2c}(M,\\nu),\\; D(\\nu) = D_L + \\mathrm{diag}(d_Q|\\nu|)
    """
    st = sliding_terms(eta, nu, x_r, xr_dot, xr_ddot, t11, T12)
    M, D_L, d_Q, rest = unpack_base(theta_b, names)
    return _h_from(M, D_L, d_Q, rest, _vec6("eta", eta), _vec6("nu", nu), st["s_q"],
                   st["s_q_dot"], t11)


def control_law(eta, nu, x_r, xr_dot, xr_ddot, theta_b, names, t11: float, T12,
                r) -> dict[str, np.ndarray]:
    """Optimal control law in the body frame, paper eqs. (19)-(21).

    .. math::
        \\tau = h(\\theta_b) + u_q^*,\\qquad
        u_q^* = -\\tfrac1{t_{11}} J^T(\\eta) R^{-1}\\sigma\\ \\text{(20)}

    with ``h`` from :func:`h_term` and ``sigma, s_q, s_q_dot`` from :func:`sliding_terms`.

    Returns
    -------
    dict with ``tau, sigma, s_q, s_q_dot`` (the brief's outputs) plus ``h, u_star, sigma_q,
    e, e_dot`` (all (6,)).
    """
    r = _diag6("r", r)
    eta, nu = _vec6("eta", eta), _vec6("nu", nu)
    st = sliding_terms(eta, nu, x_r, xr_dot, xr_ddot, t11, T12)
    M, D_L, d_Q, rest = unpack_base(theta_b, names)
    h = _h_from(M, D_L, d_Q, rest, eta, nu, st["s_q"], st["s_q_dot"], t11)
    u_star = -(st["J"].T @ (st["sigma"] / r)) / t11
    return {"tau": h + u_star, "sigma": st["sigma"], "s_q": st["s_q"], "s_q_dot": st["s_q_dot"],
            "h": h, "u_star": u_star, "sigma_q": st["sigma_q"], "e": st["e"],
            "e_dot": st["e_dot"]}


@lru_cache(maxsize=64)
def _unit_parameters(names: tuple[str, ...]):
    """(M, D_L, d_Q, restoring) decoded from every unit vector e_k, stacked on a first axis."""
    decoded = [unpack_base(unit, names) for unit in np.eye(len(names))]
    return tuple(np.array([d[i] for d in decoded]) for i in range(4))


def _h_batch(M, D_L, d_Q, rest, eta, nu, s_q, s_q_dot, t11) -> np.ndarray:
    """:func:`_h_from` for a stack of parameter sets (first axis k), the same formula vectorised:
    ``C(nu) s = [[0, -S(a)], [-S(a), -S(b)]] s`` (m2c, Fossen Theorem 3.2) with ``S(a) x = a x x``."""
    M = 0.5 * (M + M.transpose(0, 2, 1))
    a = M[:, :3, :3] @ nu[:3] + M[:, :3, 3:] @ nu[3:]
    b = M[:, 3:, :3] @ nu[:3] + M[:, 3:, 3:] @ nu[3:]
    Cs = np.concatenate([-np.cross(a, s_q[3:]), -np.cross(a, s_q[:3]) - np.cross(b, s_q[3:])],
                        axis=1)
    Ds = D_L @ s_q + d_Q * (np.abs(nu) * s_q)
    # g is linear in (W - B, r_g W - r_b B): gvect at the four unit coefficient sets
    phi, theta = float(eta[3]), float(eta[4])
    G = np.column_stack([gvect(1.0, np.zeros(3), phi, theta),
                         *(gvect(0.0, e, phi, theta) for e in np.eye(3))])
    return (M @ s_q_dot + Cs + Ds) / t11 + rest @ G.T


def _regressor_from(eta, nu, s_q, s_q_dot, names, t11) -> np.ndarray:
    """Columns h(e_k) of the regressor: h evaluated at each unit vector of theta_b (batched)."""
    names = tuple(base_layout(names).names)
    return _h_batch(*_unit_parameters(names), eta, nu, s_q, s_q_dot, t11).T


def regressor(eta, nu, x_r, xr_dot, xr_ddot, names, t11: float, T12) -> np.ndarray:
    """Regressor ``psi`` (6, n_b) with ``h(theta_b) = psi theta_b``.

    Built without symbolic algebra: h is linear in theta_b (M, m2c(M, nu), D and gvect are all
    linear in their coefficients), so column k is h evaluated at the unit vector e_k,
    ``psi[:, k] = h(e_k)``. It takes no theta, so it cannot depend on it.
    """
    st = sliding_terms(eta, nu, x_r, xr_dot, xr_ddot, t11, T12)
    return _regressor_from(_vec6("eta", eta), _vec6("nu", nu), st["s_q"], st["s_q_dot"], names,
                           t11)


# ---------------------------------------------------------------------------------------------
# Adaptive law (27)
# ---------------------------------------------------------------------------------------------

def _gamma(gamma, n: int) -> np.ndarray:
    if gamma is None:
        return np.zeros(n)
    g = np.asarray(gamma, dtype=float)
    if g.ndim == 0:
        g = np.full(n, float(g))
    if g.shape != (n,):
        raise ValueError(f"gamma has shape {g.shape}, expected ({n},)")
    if not np.all(np.isfinite(g)) or np.any(g < 0):
        raise ValueError("gamma (= K_theta^-1 diagonal) must be finite and >= 0")
    return g


def _bound(name: str, value, n: int, default: float) -> np.ndarray:
    if value is None:
        return np.full(n, default)
    b = np.asarray(value, dtype=float)
    if b.shape != (n,):
        raise ValueError(f"{name} has shape {b.shape}, expected ({n},)")
    return b


def adaptation(eta, nu, x_r, xr_dot, xr_ddot, theta_hat, names, t11: float, T12, gamma,
               lower=None, upper=None) -> np.ndarray:
    """Adaptive law (27) with optional projection.

    .. math:: \\dot{\\hat\\theta} = -t_{11}\\,\\Gamma\\,\\psi^T\\sigma_q,\\qquad
              \\sigma_q = J^{-1}(\\eta)\\sigma,\\quad \\Gamma = \\mathrm{diag}(\\gamma) = K_\\theta^{-1}

    The factor ``t11`` makes ``dV_e/dt = -L`` exact: the closed loop gives
    ``M sigma_q_dot = t11 psi theta_tilde - (C + D) sigma_q - J^T R^-1 sigma``.
    ``gamma_i = 0`` freezes parameter i. Projection (beyond the paper): component i is set to 0
    when ``theta_hat_i >= upper_i`` and the rate is > 0, or ``theta_hat_i <= lower_i`` and the
    rate is < 0 (bounds default to -inf / +inf).

    ``theta_hat`` only enters through its name list (the regressor does not depend on theta)
    and through the projection test.
    """
    layout = base_layout(names)
    n = len(layout.names)
    theta_hat = np.asarray(theta_hat, dtype=float).reshape(-1)
    if theta_hat.shape != (n,):
        raise ValueError(f"theta_hat has shape {theta_hat.shape}, expected ({n},)")
    g = _gamma(gamma, n)
    lo = _bound("lower", lower, n, -np.inf)
    hi = _bound("upper", upper, n, np.inf)
    if not np.any(g > 0):
        return np.zeros(n)
    st = sliding_terms(eta, nu, x_r, xr_dot, xr_ddot, t11, T12)
    psi = _regressor_from(_vec6("eta", eta), _vec6("nu", nu), st["s_q"], st["s_q_dot"], names,
                          t11)
    rate = -t11 * g * (psi.T @ st["sigma_q"])
    blocked = ((theta_hat >= hi) & (rate > 0)) | ((theta_hat <= lo) & (rate < 0))
    rate[blocked] = 0.0
    return rate


# ---------------------------------------------------------------------------------------------
# Lyapunov functions (11), (12), (26)
# ---------------------------------------------------------------------------------------------

def lyapunov(eta, nu, x_r, xr_dot, theta_b, theta_hat, names, t11: float, T12, K, r, q1: float,
             q2, gamma) -> dict[str, float]:
    """Lyapunov function, its dissipation and the adaptive extension.

    .. math::
        V = \\tfrac12\\sigma_q^T M\\sigma_q + \\tfrac12\\tilde x^T K\\tilde x\\ \\text{(12)}

    .. math::
        L = \\tfrac12(q_1\\dot{\\tilde x}^T\\dot{\\tilde x} + \\tilde x^T Q_2\\tilde x)
          + \\tfrac12\\sigma^T R^{-1}\\sigma + \\sigma_q^T D(\\nu)\\sigma_q\\ \\text{(11)}

    (coefficient 1 on the damping term; ``u = -R^-1 sigma``), and

    .. math::
        V_e = V + \\tfrac12\\sum_{\\gamma_i > 0}(\\hat\\theta_i - \\theta_i)^2/\\gamma_i\\ \\text{(26)}

    ``M`` and ``D`` come from the TRUE ``theta_b``; ``xr_ddot`` does not enter.

    Returns
    -------
    dict with ``V, L, V_e`` and the parts ``damping_term`` (= sigma_q^T D sigma_q) and
    ``V_theta`` (= V_e - V), all floats.
    """
    layout = base_layout(names)
    n = len(layout.names)
    r, q2 = _diag6("r", r), _diag6("q2", q2)
    K = np.asarray(K, dtype=float)
    eta, nu = _vec6("eta", eta), _vec6("nu", nu)
    e, e_dot = tracking_errors(eta, nu, x_r, xr_dot)
    sigma = t11 * e_dot + _diag6("T12", T12) * e
    sigma_q = J_inv(eta) @ sigma
    M, D_L, d_Q, _ = unpack_base(theta_b, names)
    D = D_L + np.diag(d_Q * np.abs(nu))
    V = 0.5 * sigma_q @ M @ sigma_q + 0.5 * e @ K @ e
    damping_term = float(sigma_q @ D @ sigma_q)
    L = (0.5 * (float(q1) * e_dot @ e_dot + e @ (q2 * e)) + 0.5 * sigma @ (sigma / r)
         + damping_term)
    g = _gamma(gamma, n)
    theta_tilde = (np.asarray(theta_hat, dtype=float).reshape(n)
                   - np.asarray(theta_b, dtype=float).reshape(n))
    adapted = g > 0
    V_theta = 0.5 * float(np.sum(theta_tilde[adapted] ** 2 / g[adapted]))
    return {"V": float(V), "L": float(L), "V_e": float(V) + V_theta,
            "damping_term": damping_term, "V_theta": V_theta}


# ---------------------------------------------------------------------------------------------
# Closed loop (tests and notebooks)
# ---------------------------------------------------------------------------------------------

def closed_loop_rhs(eta, nu, x_r, xr_dot, x_d, theta_true_b, theta_hat_b, names, t11: float,
                    T12, r, omega, zeta, gamma=None, lower=None, upper=None):
    """Vector field of plant + continuous reference model + control law + adaptive law.

    .. math::
        \\dot\\eta = J(\\eta)\\nu,\\quad
        M\\dot\\nu + C(\\nu)\\nu + D(\\nu)\\nu + g(\\eta) = \\tau\\ \\text{(true } \\theta_b,
        \\text{ no current)},

    .. math::
        \\ddot x_r = \\omega^2(x_d - x_r) - 2\\zeta\\omega\\dot x_r\\ \\text{(9, yaw wrapped)},\\quad
        \\tau = \\text{(19) with } \\hat\\theta_b,\\quad \\dot{\\hat\\theta} = \\text{(27)}

    ``gamma=None`` means no adaptation (theta_hat_dot = 0).

    Returns
    -------
    (eta_dot, nu_dot, xr_dot, xr_ddot, theta_hat_dot)
    """
    eta, nu = _vec6("eta", eta), _vec6("nu", nu)
    xr_vel, xr_acc = reference_rhs(omega, zeta, x_r, xr_dot, x_d)
    law = control_law(eta, nu, x_r, xr_vel, xr_acc, theta_hat_b, names, t11, T12, r)
    M, D_L, d_Q, rest = unpack_base(theta_true_b, names)
    D = D_L + np.diag(d_Q * np.abs(nu))
    n_terms = (m2c(M, nu) + D) @ nu + gvect(float(rest[0]), rest[1:4], float(eta[3]),
                                             float(eta[4]))
    nu_dot = np.linalg.solve(M, law["tau"] - n_terms)
    theta_hat_dot = adaptation(eta, nu, x_r, xr_vel, xr_acc, theta_hat_b, names, t11, T12,
                               gamma, lower, upper)
    return J(eta) @ nu, nu_dot, xr_vel, xr_acc, theta_hat_dot
