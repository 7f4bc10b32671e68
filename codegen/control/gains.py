"""Optimal gains of the paper's equation (13) with the simplification T11 = t11 I.

With z = [e_dot; e], Q = blkdiag(Q1, Q2), T = [[T11, T12], [0, I]], (13) asks for
    T11^T R^-1 T11 = Q1,   T12^T R^-1 T12 = Q2,   K = T11^T R^-1 T12 (symmetric PD).
For R = r1 I, Q1 = q1 I and Q2 = diag(q2):  t11 = sqrt(r1 q1),  T12 = diag(sqrt(r1 q2)),
K = t11 T12 / r1. Then sigma = t11 e_dot + T12 e and V = 1/2 s^T M s + 1/2 e^T K e has
dV/dt = -L along the exact closed loop (Theorem 1).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Gains:
    r: np.ndarray      # diagonal of R (all equal)
    q1: float
    q2: np.ndarray
    t11: float
    T12: np.ndarray    # diagonal
    K: np.ndarray      # 6x6

    @property
    def residual(self) -> float:
        """Largest absolute residual of the three equations of (13)."""
        R_inv = np.diag(1.0 / self.r)
        T11, T12 = self.t11 * np.eye(6), np.diag(self.T12)
        res = [T11.T @ R_inv @ T11 - self.q1 * np.eye(6), T12.T @ R_inv @ T12 - np.diag(self.q2),
               self.K - T11.T @ R_inv @ T12]
        return float(max(np.abs(x).max() for x in res))


def optimal_gains(r, q1: float, q2) -> Gains:
    """Solve (13) for t11, T12, K from R = diag(r), Q1 = q1 I, Q2 = diag(q2), the weights as the
    spec reader validated them (codegen/spec/control_table.py: R = r1 I, r1 > 0, q1 > 0, q2 > 0,
    so K = t11 T12 / r1 is diagonal and positive definite)."""
    r, q2 = np.asarray(r, float).reshape(6), np.asarray(q2, float).reshape(6)
    r1 = float(r[0])
    t11 = float(np.sqrt(r1 * q1))
    T12 = np.sqrt(r1 * q2)
    K = t11 * np.diag(T12) / r1
    return Gains(r=r, q1=float(q1), q2=q2, t11=t11, T12=T12, K=K)
