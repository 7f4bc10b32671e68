"""Oracle of the optimal and adaptive control law (numpy), written from the equations: the
errors, sliding vectors and the law (19)-(21), the regressor (18), the adaptive law (27) and the
Lyapunov functions (11), (12), (26).

Paper: "Optimal and adaptive control of underwater vehicles" (ACC 1993), sections 6-7, with
Johansson's (1990) optimal-gain construction; docs/design.md for the body-frame form. The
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

The base parameters ``theta_b`` are decoded by :mod:`codegen.oracle.base`.

Lyapunov identity implemented (Lemma 1 / Theorem 1, docs/design.md): with the TRUE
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

from functools import lru_cache

import numpy as np

from .attitude import EULER, attitude as _attitude
from .base import base_layout, bias_of, unpack_base
from .dynamics import m2c
from .kinematics import J
from .reference import reference_rhs
from .shapes import as_diag6, as_vec6, last_call

__all__ = ["tracking_errors", "sliding_terms", "h_term", "control_law", "regressor",
           "adaptation", "lyapunov", "closed_loop_rhs"]


# ---------------------------------------------------------------------------------------------
# Control law (19)-(21) in the body frame
# ---------------------------------------------------------------------------------------------

def tracking_errors(eta, nu, x_r, xr_dot, attitude=EULER):
    """``e = eta - x_r`` (yaw wrapped with ssa) and ``e_dot = J(eta) nu - xr_dot``; quaternion
    poses: ``e = [p - p_r; 2 eps_e]``, ``e_dot = J_q (nu - nu_r)``."""
    st = _attitude(attitude).errors(eta, nu, x_r, xr_dot, None, 1.0, np.zeros(6))
    return st["e"], st["e_dot"]


@last_call
def sliding_terms(eta, nu, x_r, xr_dot, xr_ddot, t11: float, T12, attitude=EULER) -> dict[str, np.ndarray]:
    """Errors, sliding vectors and the reference velocity of the law.

    .. math::
        \\sigma = t_{11}\\dot{\\tilde x} + T_{12}\\tilde x,\\quad
        \\sigma_q = J^{-1}\\sigma,\\quad
        s_q = J^{-1}(\\eta)(t_{11}\\dot x_r - T_{12}\\tilde x)\\ \\text{(21)},

    .. math::
        \\dot s_q = \\dot J^{-1}(\\eta,\\nu)(t_{11}\\dot x_r - T_{12}\\tilde x)
                  + J^{-1}(\\eta)(t_{11}\\ddot x_r - T_{12}\\dot{\\tilde x})

    (the attitude's: :mod:`codegen.oracle.attitude`).

    Returns
    -------
    dict with ``e, e_dot, sigma, sigma_q, s_q, s_q_dot`` (6,) and ``J, R``.
    """
    return _attitude(attitude).errors(eta, nu, x_r, xr_dot, xr_ddot, t11, T12)


def _psi_b(st) -> np.ndarray:
    """``blkdiag(R^T, I3)``: a bias of NED force and body moment in the body dynamics."""
    out = np.eye(6)
    out[:3, :3] = st["R"].T
    return out


def _h_from(M, D_L, d_Q, restoring, eta, nu, st, t11, attitude, bias=None) -> np.ndarray:
    """``(1/t11)[M s_q_dot + C(nu) s_q + D(nu) s_q] + g - psi_b b``, C = m2c(M, nu)
    (the law cancels the bias b the plant feels as + psi_b b)."""
    D = D_L + np.diag(d_Q * np.abs(nu))
    h = ((M @ st["s_q_dot"] + m2c(M, nu) @ st["s_q"] + D @ st["s_q"]) / t11
         + attitude.restoring(restoring, eta, st))
    return h if bias is None else h - _psi_b(st) @ bias


def h_term(eta, nu, x_r, xr_dot, xr_ddot, theta_b, names, t11: float, T12,
           attitude=EULER) -> np.ndarray:
    """Model-based part of the law (19), linear in ``theta_b``.

    .. math:: h(\\theta_b) = \\tfrac1{t_{11}}\\,[M\\dot s_q + C(\\nu)s_q + D(\\nu)s_q] + g(\\eta),
              \\quad C(\\nu) = \\mathrm{m2c}(M,\\nu),\\; D(\\nu) = D_L + \\mathrm{diag}(d_Q|\\nu|)
    """
    att = _attitude(attitude)
    st = sliding_terms(eta, nu, x_r, xr_dot, xr_ddot, t11, T12, att)
    M, D_L, d_Q, rest = unpack_base(theta_b, names)
    return _h_from(M, D_L, d_Q, rest, att.pose("eta", eta), as_vec6("nu", nu), st, t11, att,
                   bias_of(theta_b, names))


def control_law(eta, nu, x_r, xr_dot, xr_ddot, theta_b, names, t11: float, T12,
                r, attitude=EULER) -> dict[str, np.ndarray]:
    """Optimal control law in the body frame, paper eqs. (19)-(21).

    .. math::
        \\tau = h(\\theta_b) + u_q^*,\\qquad
        u_q^* = -\\tfrac1{t_{11}} J^T(\\eta) R^{-1}\\sigma\\ \\text{(20)}

    with ``h`` from :func:`h_term` and ``sigma, s_q, s_q_dot`` from :func:`sliding_terms`
    (J is J_q with quaternion poses).

    Returns
    -------
    dict with ``tau, sigma, s_q, s_q_dot`` (the brief's outputs) plus ``h, u_star, sigma_q,
    e, e_dot`` (all (6,)).
    """
    att = _attitude(attitude)
    r = as_diag6("r", r)
    eta, nu = att.pose("eta", eta), as_vec6("nu", nu)
    st = sliding_terms(eta, nu, x_r, xr_dot, xr_ddot, t11, T12, att)
    M, D_L, d_Q, rest = unpack_base(theta_b, names)
    h = _h_from(M, D_L, d_Q, rest, eta, nu, st, t11, att, bias_of(theta_b, names))
    u_star = -(st["J"].T @ (st["sigma"] / r)) / t11
    return {"tau": h + u_star, "sigma": st["sigma"], "s_q": st["s_q"], "s_q_dot": st["s_q_dot"],
            "h": h, "u_star": u_star, "sigma_q": st["sigma_q"], "e": st["e"],
            "e_dot": st["e_dot"]}


@lru_cache(maxsize=64)
def _unit_parameters(names: tuple[str, ...]):
    """(M, D_L, d_Q, restoring, bias) decoded from every unit vector e_k, stacked on a first axis."""
    decoded = [(*unpack_base(unit, names), bias_of(unit, names)) for unit in np.eye(len(names))]
    return tuple(np.array([d[i] for d in decoded]) for i in range(5))


def _cross_rows(A: np.ndarray, v: np.ndarray) -> np.ndarray:
    """a x v for every row a of A (k x 3): np.cross spends ~60 us a call on broadcasting."""
    return np.column_stack([A[:, 1] * v[2] - A[:, 2] * v[1],
                            A[:, 2] * v[0] - A[:, 0] * v[2],
                            A[:, 0] * v[1] - A[:, 1] * v[0]])


def _h_batch(M, D_L, d_Q, rest, bias, eta, nu, st, t11, attitude) -> np.ndarray:
    """:func:`_h_from` for a stack of parameter sets (first axis k), the same formula vectorised:
    ``C(nu) s = [[0, -S(a)], [-S(a), -S(b)]] s`` (m2c, Fossen Theorem 3.2) with ``S(a) x = a x x``."""
    s_q, s_q_dot = st["s_q"], st["s_q_dot"]
    M = 0.5 * (M + M.transpose(0, 2, 1))
    a = M[:, :3, :3] @ nu[:3] + M[:, :3, 3:] @ nu[3:]
    b = M[:, 3:, :3] @ nu[:3] + M[:, 3:, 3:] @ nu[3:]
    Cs = np.concatenate([-_cross_rows(a, s_q[3:]), -_cross_rows(a, s_q[:3]) - _cross_rows(b, s_q[3:])],
                        axis=1)
    Ds = D_L @ s_q + d_Q * (np.abs(nu) * s_q)
    # g is linear in (W - B, r_g W - r_b B): g at the four unit coefficient sets
    G = attitude.restoring_basis(eta, st)
    return (M @ s_q_dot + Cs + Ds) / t11 + rest @ G.T - bias @ _psi_b(st).T


def _regressor_from(eta, nu, x_r, xr_dot, xr_ddot, names, t11, T12, att) -> np.ndarray:
    """Columns h(e_k) of the regressor: h evaluated at each unit vector of theta_b (batched)."""
    return _regressor(att.pose("eta", eta), as_vec6("nu", nu), x_r, xr_dot, xr_ddot,
                      tuple(base_layout(names).names), t11, T12, att)


@last_call
def _regressor(eta, nu, x_r, xr_dot, xr_ddot, names, t11, T12, att) -> np.ndarray:
    st = sliding_terms(eta, nu, x_r, xr_dot, xr_ddot, t11, T12, att)
    return _h_batch(*_unit_parameters(names), eta, nu, st, t11, att).T


def regressor(eta, nu, x_r, xr_dot, xr_ddot, names, t11: float, T12, attitude=EULER) -> np.ndarray:
    """Regressor ``psi`` (6, n_b) with ``h(theta_b) = psi theta_b``.

    Built without symbolic algebra: h is linear in theta_b (M, m2c(M, nu), D and gvect are all
    linear in their coefficients), so column k is h evaluated at the unit vector e_k,
    ``psi[:, k] = h(e_k)``. It takes no theta, so it cannot depend on it.
    """
    return _regressor_from(eta, nu, x_r, xr_dot, xr_ddot, names, t11, T12, _attitude(attitude))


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
               lower=None, upper=None, attitude=EULER) -> np.ndarray:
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
    att = _attitude(attitude)
    st = sliding_terms(eta, nu, x_r, xr_dot, xr_ddot, t11, T12, att)
    psi = _regressor_from(eta, nu, x_r, xr_dot, xr_ddot, names, t11, T12, att)
    rate = -t11 * g * (psi.T @ st["sigma_q"])
    blocked = ((theta_hat >= hi) & (rate > 0)) | ((theta_hat <= lo) & (rate < 0))
    rate[blocked] = 0.0
    return rate


# ---------------------------------------------------------------------------------------------
# Lyapunov functions (11), (12), (26)
# ---------------------------------------------------------------------------------------------

def lyapunov(eta, nu, x_r, xr_dot, theta_b, theta_hat, names, t11: float, T12, K, r, q1: float,
             q2, gamma, attitude=EULER) -> dict[str, float]:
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
    n = len(base_layout(names).names)
    st = _attitude(attitude).errors(eta, nu, x_r, xr_dot, None, t11, T12)
    V, L, damping_term = _v_and_l(as_vec6("nu", nu), st["e"], st["e_dot"], st["sigma"],
                                  st["sigma_q"], theta_b, names, K, r, q1, q2)
    V_theta = parameter_energy(theta_hat, theta_b, gamma, n)
    return {"V": float(V), "L": float(L), "V_e": float(V) + V_theta,
            "damping_term": damping_term, "V_theta": V_theta}


def parameter_energy(theta_hat, theta_b, gamma, n: int | None = None) -> float:
    """V_e - V of (26): 1/2 sum over the adapted parameters (gamma_i > 0) of theta_tilde_i^2 /
    gamma_i; n: the number of base parameters the vectors must have (default: theta_hat's)."""
    n = np.size(theta_hat) if n is None else n
    theta_tilde = (np.asarray(theta_hat, dtype=float).reshape(n)
                   - np.asarray(theta_b, dtype=float).reshape(n))
    g = _gamma(gamma, n)
    adapted = g > 0
    return 0.5 * float(np.sum(theta_tilde[adapted] ** 2 / g[adapted]))


def _v_and_l(nu, e, e_dot, sigma, sigma_q, theta_b, names, K, r, q1, q2):
    """(12), (11) and the damping term sigma_q^T D(nu) sigma_q, M and D from theta_b."""
    r, q2 = as_diag6("r", r), as_diag6("q2", q2)
    M, D_L, d_Q, _ = unpack_base(theta_b, names)
    D = D_L + np.diag(d_Q * np.abs(nu))
    V = 0.5 * sigma_q @ M @ sigma_q + 0.5 * e @ np.asarray(K, dtype=float) @ e
    damping_term = float(sigma_q @ D @ sigma_q)
    L = (0.5 * (float(q1) * e_dot @ e_dot + e @ (q2 * e)) + 0.5 * sigma @ (sigma / r)
         + damping_term)
    return V, L, damping_term


def diagnostics(nu, e, sigma, sigma_q, theta_b, names, t11: float, T12, K, r, q1: float,
                q2) -> dict[str, float]:
    """V (12) and L (11) from the tracking error ``e``, the sliding vectors ``sigma`` (inertial)
    and ``sigma_q`` (body) and ``nu``: the rate error follows from sigma = t11 e_dot + T12 e."""
    e, sigma = as_vec6("e", e), as_vec6("sigma", sigma)
    e_dot = (sigma - as_diag6("T12", T12) * e) / t11
    V, L, _ = _v_and_l(as_vec6("nu", nu), e, e_dot, sigma, as_vec6("sigma_q", sigma_q), theta_b,
                       names, K, r, q1, q2)
    return {"V": float(V), "L": float(L)}


# ---------------------------------------------------------------------------------------------
# Closed loop (tests and notebooks)
# ---------------------------------------------------------------------------------------------

def closed_loop_rhs(eta, nu, x_r, xr_dot, x_d, theta_true_b, theta_hat_b, names, t11: float,
                    T12, r, omega, zeta, gamma=None, lower=None, upper=None):  # Euler poses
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
    eta, nu = as_vec6("eta", eta), as_vec6("nu", nu)
    xr_vel, xr_acc = reference_rhs(omega, zeta, x_r, xr_dot, x_d)
    law = control_law(eta, nu, x_r, xr_vel, xr_acc, theta_hat_b, names, t11, T12, r)
    M, D_L, d_Q, rest = unpack_base(theta_true_b, names)
    D = D_L + np.diag(d_Q * np.abs(nu))
    st = {"R": EULER.rotation(eta)}
    n_terms = ((m2c(M, nu) + D) @ nu + EULER.restoring(rest, eta, st)
               - _psi_b(st) @ bias_of(theta_true_b, names))    # the plant feels + psi_b b
    nu_dot = np.linalg.solve(M, law["tau"] - n_terms)
    theta_hat_dot = adaptation(eta, nu, x_r, xr_vel, xr_acc, theta_hat_b, names, t11, T12,
                               gamma, lower, upper)
    return J(eta) @ nu, nu_dot, xr_vel, xr_acc, theta_hat_dot
