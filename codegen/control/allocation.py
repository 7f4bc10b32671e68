"""Thrust allocation (22): the constant matrices of the generated allocator, and the build-time
monotone inverse of each thrust curve.

B (6 x m) has columns [d_i; r_i x d_i]. Over the controlled DOFs S (rows of B), the minimum
W-norm solution of B_S f = tau_S is f = W^-1 B_S^T (B_S W^-1 B_S^T)^-1 tau_S (B_S^-1 if square).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

TABLE_POINTS = 193      # uniform thrust grid of the inverse table (cubic Hermite initial guess)
NEWTON_STEPS = 1        # Newton steps from the Hermite guess: |F(n) - f| <= 1e-6 N (T200: 3.2e-7
                        # measured; 65 points and two steps gave 6.7e-10 for 18 % more
                        # instructions per tick on the M4F, a table 1 KB smaller)


@dataclass(frozen=True)
class InverseTable:
    """n at uniformly spaced thrusts f_k = f_lo + k (f_hi - f_lo) / (N - 1) of one model."""

    model: str
    f_lo: float
    f_hi: float
    n: np.ndarray
    slope: np.ndarray   # dn/df = 1 / F'(n) at the nodes, for the Hermite interpolation


@dataclass(frozen=True)
class Allocation:
    B: np.ndarray               # 6 x m
    dofs: tuple[int, ...]       # controlled DOF indices
    weights: np.ndarray         # m
    T: np.ndarray               # m x k: f = T tau_S
    square: bool
    tables: dict                # model name -> InverseTable (polynomial models)
    condition: float            # condition number of B_S


def allocation(spec) -> Allocation:
    B = np.asarray(spec.B_alloc, float)
    dofs = tuple(spec.controlled_dofs)
    B_S = B[list(dofs), :]
    k, m = B_S.shape
    W_inv = np.diag(1.0 / np.asarray(spec.allocation_weights, float))
    if k == m:
        T = np.linalg.inv(B_S)
    else:
        T = W_inv @ B_S.T @ np.linalg.inv(B_S @ W_inv @ B_S.T)
    # entries below 1e-12 of the largest are the rounding residue of exact zeros (a symmetric
    # thruster layout); zero, so that the generated product skips them
    T[np.abs(T) < 1e-12 * np.abs(T).max()] = 0.0
    sv = np.linalg.svd(B_S, compute_uv=False)
    tables = {}
    for model in {t.model.name: t.model for t in spec.thrusters}.values():
        if model.kind == "polynomial":
            # over the thrust limits only: near the ends of n_range the curve flattens and its
            # inverse steepens, which a linear table would guess badly
            users = [u for u in spec.thrusters if u.model.name == model.name]
            tables[model.name] = _inverse_table(model, min(u.thrust_min for u in users),
                                                max(u.thrust_max for u in users))
    return Allocation(B, dofs, np.asarray(spec.allocation_weights, float), T, k == m, tables,
                      float(sv[0] / sv[-1]))


def _inverse_table(model, f_lo: float, f_hi: float) -> InverseTable:
    """Invert the strictly increasing F on [n_min, n_max] at uniform thrusts in [f_lo, f_hi]
    by bisection."""
    targets = np.linspace(f_lo, f_hi, TABLE_POINTS)
    lo = np.full(TABLE_POINTS, model.n_min)
    hi = np.full(TABLE_POINTS, model.n_max)
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        below = model.thrust(mid) < targets
        lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
    n = 0.5 * (lo + hi)
    return InverseTable(model.name, float(f_lo), float(f_hi), n, 1.0 / model.derivative(n))
