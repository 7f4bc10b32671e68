"""Reference model (9), x_r'' + K_d x_r' + K_p x_r = K_p x_d per DOF (K_p = omega^2,
K_d = 2 zeta omega), discretised exactly for the controller period with x_d held (ZOH).
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from codegen.facts import ssa


def _expm(A: np.ndarray) -> np.ndarray:
    """Matrix exponential by scaling and squaring of a Taylor series (small dense matrices)."""
    norm = np.abs(A).sum(axis=1).max()
    squarings = max(0, int(math.ceil(math.log2(norm))) + 1) if norm > 0.5 else 0
    X = A / 2 ** squarings
    term, out = np.eye(A.shape[0]), np.eye(A.shape[0])
    for k in range(1, 30):
        term = term @ X / k
        out = out + term
    for _ in range(squarings):
        out = out @ out
    return out


def discrete_reference(omega, zeta, h: float) -> tuple[np.ndarray, np.ndarray]:
    """Per-DOF exact ZOH discretisation: [x; v]+ = Phi_i [x; v] + Gamma_i x_d.

    Returns Phi (6, 2, 2) and Gamma (6, 2).
    """
    Phi, Gam = np.zeros((6, 2, 2)), np.zeros((6, 2))
    for i in range(6):
        w, z = float(omega[i]), float(zeta[i])
        aug = np.zeros((3, 3))
        aug[0:2, 0:2] = [[0.0, 1.0], [-w * w, -2.0 * z * w]]
        aug[1, 2] = w * w
        E = _expm(aug * h)
        Phi[i], Gam[i] = E[0:2, 0:2], E[0:2, 2]
    return Phi, Gam


def reference_step(omega, zeta, h: float, x_r: ca.SX, xr_dot: ca.SX, x_d: ca.SX):
    """One exact step of (9); the yaw set-point is first moved to the nearest equivalent angle
    (the reference turns the short way). Returns (x_r+, xr_dot+, xr_ddot+)."""
    Phi, _ = discrete_reference(omega, zeta, h)
    x_d = ca.vertcat(x_d[0:5], x_r[5] + ssa(x_d[5] - x_r[5], ca))
    xn, vn, an = [], [], []
    for i in range(6):
        # in error coordinates y = x_r - x_d (x_d held): [y; v]+ = Phi [y; v]. The same exact
        # step as Phi [x; v] + Gamma x_d, but the equilibrium x_r = x_d is exact in floating point
        # (with Gamma, Phi_00 + Gamma_0 != 1 after rounding left x_r ~1e-4 m off in float)
        y = x_r[i] - x_d[i]
        x = x_d[i] + Phi[i, 0, 0] * y + Phi[i, 0, 1] * xr_dot[i]
        v = Phi[i, 1, 0] * y + Phi[i, 1, 1] * xr_dot[i]
        w, z = float(omega[i]), float(zeta[i])
        xn.append(x)
        vn.append(v)
        an.append(w * w * (x_d[i] - x) - 2 * z * w * v)
    return ca.vertcat(*xn), ca.vertcat(*vn), ca.vertcat(*an)
