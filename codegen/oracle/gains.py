"""Optimal gains of Johansson's construction, the paper's eq. (13), with T11 = t11 I."""

from __future__ import annotations

import math

import numpy as np

from .shapes import as_diag6

__all__ = ["optimal_gains", "riccati_residual"]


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
    r = as_diag6("r", r)
    q2 = as_diag6("q2", q2)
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
    r, q2, T12 = as_diag6("r", r), as_diag6("q2", q2), as_diag6("T12", T12)
    K = np.asarray(K, dtype=float)
    R_inv = np.diag(1.0 / r)
    T12m = np.diag(T12)
    res1 = float(q1) * np.eye(6) - t11 * R_inv * t11
    res2 = np.diag(q2) - T12m @ R_inv @ T12m
    res3 = K - t11 * R_inv @ T12m
    return float(max(np.abs(res1).max(), np.abs(res2).max(), np.abs(res3).max()))
