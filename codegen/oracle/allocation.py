"""Oracle of the thrust allocation (22), the saturation and the thrust curves with their
inverse: a KKT solve where the C uses a closed-form pseudo-inverse, bisection where the C uses a
table and Newton steps. Units: thrusts in N, commands normalised, positions in m."""

from __future__ import annotations

import math
from typing import Mapping, Sequence

import numpy as np

from .kinematics import DOF_NAMES

__all__ = ["allocation_matrix", "min_norm_allocation", "box_qp_allocation", "lost_dofs",
           "saturate", "thrust", "command"]


def _dof_indices(dofs) -> list[int]:
    out = []
    for d in dofs:
        if isinstance(d, str):
            if d not in DOF_NAMES:
                raise ValueError(f"unknown DOF name {d!r}; expected one of {DOF_NAMES}")
            out.append(DOF_NAMES.index(d))
        else:
            k = int(d)
            if not 0 <= k < 6:
                raise ValueError(f"DOF index {k} outside 0..5")
            out.append(k)
    if len(set(out)) != len(out) or not out:
        raise ValueError(f"controlled DOFs must be distinct and non-empty, got {list(dofs)}")
    return out


def allocation_matrix(thrusters: Sequence[Mapping]) -> np.ndarray:
    """Thruster configuration matrix ``B`` (6 x m), column i = ``[d_i; r_i x d_i]``.

    ``thrusters`` are entries (dicts) with ``position`` r_i [m] and unit ``direction`` d_i (body
    frame). A thrust f_i along d_i at r_i gives the body force d_i f_i and moment
    (r_i x d_i) f_i about the origin CO.
    """
    cols = []
    for t in thrusters:
        r = np.asarray(t["position"], dtype=float).reshape(3)
        d = np.asarray(t["direction"], dtype=float).reshape(3)
        moment = np.array([r[1] * d[2] - r[2] * d[1],
                           r[2] * d[0] - r[0] * d[2],
                           r[0] * d[1] - r[1] * d[0]])
        cols.append(np.concatenate([d, moment]))
    if not cols:
        raise ValueError("allocation_matrix: no thrusters")
    return np.column_stack(cols)


def min_norm_allocation(B, dofs, weights, tau) -> np.ndarray:
    """Minimum W-norm thrusts with ``B_S f = tau_S`` (W = diag(weights) > 0).

    Solved as the KKT system of ``min 1/2 f^T W f  s.t.  B_S f = tau_S``:

    .. math:: \\begin{bmatrix} W & B_S^T \\\\ B_S & 0 \\end{bmatrix}
              \\begin{bmatrix} f \\\\ \\lambda \\end{bmatrix} =
              \\begin{bmatrix} 0 \\\\ \\tau_S \\end{bmatrix}

    with one step of iterative refinement. ``tau`` is the full (6,) wrench (rows outside
    ``dofs`` are ignored) or already the (k,) restriction ``tau_S``.
    """
    B = np.asarray(B, dtype=float)
    idx = _dof_indices(dofs)
    B_S = B[idx, :]
    k, m = B_S.shape
    w = np.asarray(weights, dtype=float).reshape(-1)
    if w.shape != (m,) or not np.all(np.isfinite(w)) or np.any(w <= 0):
        raise ValueError(f"weights must be {m} positive numbers, got {w.tolist()}")
    tau = np.asarray(tau, dtype=float).reshape(-1)
    if tau.shape == (6,):
        tau_S = tau[idx]
    elif tau.shape == (k,):
        tau_S = tau
    else:
        raise ValueError(f"tau has shape {tau.shape}, expected (6,) or ({k},)")
    A = np.zeros((m + k, m + k))
    A[:m, :m] = np.diag(w)
    A[:m, m:] = B_S.T
    A[m:, :m] = B_S
    rhs = np.concatenate([np.zeros(m), tau_S])
    with np.errstate(all="ignore"):
        x = np.linalg.solve(A, rhs)
        x = x + np.linalg.solve(A, rhs - A @ x)     # iterative refinement
    return x[:m].copy()


def _null_projector(B_S, w) -> np.ndarray:
    """P with P f the part of f that makes no wrench, measured in the W-norm: f - f_0 where f_0
    is the minimum W-norm thrust of the same wrench B_S f (the KKT solve of
    :func:`min_norm_allocation`, column by column); zero for a square B_S."""
    k, m = B_S.shape
    if k == m:
        return np.zeros((m, m))
    K = np.block([[np.diag(w), B_S.T], [B_S, np.zeros((k, k))]])
    rhs = np.vstack([np.zeros((m, m)), B_S])        # for each unit thrust e_j: B_S e_j
    f0 = np.linalg.solve(K, rhs)[:m]                  # min-norm thrusts of each column's wrench
    return np.eye(m) - f0


def _stacked(B, dofs, weights, priority, epsilon):
    """(A, row weights sqrt(W_tau) over S, index) of the stacked least-squares form of the
    allocation QP: A = [W_tau^1/2 B_S; sqrt(eps) W^1/2 P], eps = epsilon lambda_max(B_S^T W_tau B_S),
    P the W-oblique projector onto the null space of B_S (:func:`_null_projector`)."""
    idx = _dof_indices(dofs)
    B_S = np.asarray(B, dtype=float)[idx, :]
    wt = np.asarray(priority, dtype=float).reshape(-1)
    wt = wt[idx] if wt.shape == (6,) else wt
    w = np.asarray(weights, dtype=float).reshape(-1)
    eps = float(epsilon) * float(np.linalg.eigvalsh(B_S.T @ (wt[:, None] * B_S))[-1])
    P = _null_projector(B_S, w)
    A = np.vstack([np.sqrt(wt)[:, None] * B_S, np.sqrt(eps * w)[:, None] * P])
    return A, np.sqrt(wt), idx


def box_qp_allocation(B, dofs, weights, priority, epsilon, tau, lo, hi) -> np.ndarray:
    r"""The thrusts of the constrained allocation:

    .. math:: \min_f \tfrac12 \|W_\tau^{1/2}(B_S f - \tau_S)\|^2 + \tfrac12 \epsilon (P f)^T W P f
              \quad \text{s.t.} \quad lo \le f \le hi

    with :math:`\epsilon` = ``epsilon`` times the largest eigenvalue of
    :math:`B_S^T W_\tau B_S` and P the W-oblique projector onto the null space of B_S (the
    effort of the thrusts that make no wrench), solved as the bounded least-squares problem
    min ||A f - b|| (A = [W_tau^1/2 B_S; sqrt(eps) W^1/2 P], b = [W_tau^1/2 tau_S; 0]) by
    scipy's BVLS (Stark and Parker), a different algorithm from the C's primal active set on the
    normal equations; then its active set is re-solved by a QR least-squares step and accepted
    when the result keeps the bounds and the KKT signs. ``lo == hi`` pins a thruster (a failed
    one: [0, 0]). ``priority`` is per DOF (6, SNAME order) or over ``dofs``.
    """
    try:
        from scipy.optimize import lsq_linear
    except ImportError as exc:   # a test-only dependency (pyproject.toml [test])
        raise ImportError("the oracle's constrained allocation needs scipy "
                          "(pip install -e '.[test]')") from exc
    A, sw, idx = _stacked(B, dofs, weights, priority, epsilon)
    m = A.shape[1]
    tau = np.asarray(tau, dtype=float).reshape(-1)
    tau_S = tau[idx] if tau.shape == (6,) else tau
    b = np.r_[sw * tau_S, np.zeros(m)]
    lo = np.asarray(lo, dtype=float).reshape(m)
    hi = np.asarray(hi, dtype=float).reshape(m)
    if not np.all(lo <= hi):
        raise ValueError(f"box_qp_allocation: lo <= hi is required (got {lo} and {hi})")
    if not (np.all(np.isfinite(b)) and np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))):
        return np.full(m, np.nan)
    f = lo.copy()
    free = lo < hi
    if np.any(free):
        r = b - A[:, ~free] @ lo[~free]
        res = lsq_linear(A[:, free], r, bounds=(lo[free], hi[free]), method="bvls", tol=1e-15,
                         max_iter=100 * m)
        f[free] = np.clip(res.x, lo[free], hi[free])
        f = _polish(A, b, f, lo, hi)
    return f


def _polish(A, b, f, lo, hi):
    """Re-solve the free thrusters of f's active set (thrusters at a bound within 1e-9 of their
    range) by a least-squares step; keep it when it stays in the box and the multipliers of
    the bounds have the KKT signs (gradient >= 0 at lo, <= 0 at hi, within rounding)."""
    span = np.maximum(hi - lo, 1e-300)
    at_lo = (f - lo) <= 1e-9 * span
    at_hi = ((hi - f) <= 1e-9 * span) & ~at_lo
    free = ~(at_lo | at_hi)
    g = f.copy()
    g[at_lo], g[at_hi] = lo[at_lo], hi[at_hi]
    if np.any(free):
        r = b - A[:, ~free] @ g[~free]
        g[free] = np.linalg.lstsq(A[:, free], r, rcond=None)[0]
    grad = A.T @ (A @ g - b)
    tol = 1e-9 * (np.abs(A.T @ b).max() + 1e-300)
    ok = (np.all(g >= lo) and np.all(g <= hi) and np.all(grad[at_lo & (lo < hi)] >= -tol)
          and np.all(grad[at_hi & (lo < hi)] <= tol))
    return g if ok else f


def kept_columns(B_S, columns, tolerance: float = 1e-4) -> list:
    """The columns of ``B_S`` (indices in ``columns``, in that order) the loop's rank test keeps
    (docs/loop.md): a column is kept when its residual after the least-squares projection onto
    the columns kept before it is above ``tolerance`` of its own norm (a zero column never is).
    Order-dependent by definition; here by least squares, not the C's Gram-Schmidt. A ratio test
    on the singular values is another definition: a near-dependent column (residual 1e-3 of its
    norm, smallest singular value 6e-5 of the largest) is kept by this one and dropped by that."""
    kept = []
    for i in columns:
        col = np.asarray(B_S[:, i], dtype=float)
        resid = col
        if kept:
            K = B_S[:, kept]
            resid = col - K @ np.linalg.lstsq(K, col, rcond=None)[0]
        if np.linalg.norm(resid) > tolerance * np.linalg.norm(col):
            kept.append(i)
    return kept


def lost_dofs(B, dofs, failed, tolerance: float = 1e-4) -> int:
    """Mask of the controlled DOFs (bit k: DOF k, SNAME order) that the thrusters not in the
    mask ``failed`` (bit i: thruster i) cannot produce: DOF k is lost when e_k leaves a residual
    above ``tolerance`` after its least-squares projection onto the span of the healthy columns
    of B_S that :func:`kept_columns` keeps."""
    idx = _dof_indices(dofs)
    B_S = np.asarray(B, dtype=float)[idx, :]
    kept = kept_columns(B_S, [i for i in range(B_S.shape[1]) if not (int(failed) >> i) & 1],
                        tolerance)
    lost = 0
    for j, k in enumerate(idx):
        e = np.zeros(len(idx))
        e[j] = 1.0
        resid = e - B_S[:, kept] @ np.linalg.lstsq(B_S[:, kept], e, rcond=None)[0] if kept else e
        if np.linalg.norm(resid) > tolerance:
            lost |= 1 << k
    return lost


def saturate(f, f_min, f_max):
    """Direction-preserving saturation: ``(s f, s)`` with

    .. math:: s = \\min\\Big(1,\\ \\min_{f_i > f_{max,i}} f_{max,i}/f_i,\\
              \\min_{f_i < f_{min,i}} f_{min,i}/f_i\\Big)

    (``f_min <= 0 <= f_max``, so each ratio lies in [0, 1)). ``s = 1`` when f is inside.
    """
    f = np.asarray(f, dtype=float).reshape(-1)
    f_min = np.broadcast_to(np.asarray(f_min, dtype=float), f.shape)
    f_max = np.broadcast_to(np.asarray(f_max, dtype=float), f.shape)
    s = 1.0
    for fi, lo, hi in zip(f, f_min, f_max):
        if fi > hi:
            s = min(s, hi / fi)
        elif fi < lo:
            s = min(s, lo / fi)
    return s * f, float(s)


def thrust(model: Mapping, n):
    """Thrust F(n) [N] of a thrust model (dict): ``K |n| n`` (quadratic) or
    ``sum_k c_k n^p_k`` (polynomial). Scalar in, float out; array in, array out."""
    x = np.asarray(n, dtype=float)
    kind = model["kind"]
    if kind == "quadratic":
        f = float(model["K"]) * np.abs(x) * x
    elif kind == "polynomial":
        dense = np.zeros(max(int(p) for p in model["powers"]) + 1)
        for p, c in zip(model["powers"], model["coefficients"]):
            dense[int(p)] += float(c)
        f = np.full_like(x, dense[-1])
        for c in dense[-2::-1]:          # Horner, highest power first
            f = f * x + c
    else:
        raise ValueError(f"unknown thrust model kind {kind!r}")
    return float(f) if np.ndim(n) == 0 else f


def _dense(model: Mapping) -> tuple[float, ...]:
    """Polynomial coefficients c_0 .. c_P (dense, by power) of a polynomial model."""
    dense = [0.0] * (max(int(p) for p in model["powers"]) + 1)
    for p, c in zip(model["powers"], model["coefficients"]):
        dense[int(p)] += float(c)
    return tuple(dense)


def _command_scalar(model: Mapping, dense, f: float) -> float:
    lo, hi = float(model["n_min"]), float(model["n_max"])
    if not math.isfinite(f):
        return math.nan
    if model["kind"] == "quadratic":
        n = math.sqrt(abs(f) / float(model["K"]))
        return -n if f < 0 else n

    def F(x: float) -> float:          # Horner in plain floats (the hot loop of the oracle)
        acc = dense[-1]
        for c in dense[-2::-1]:
            acc = acc * x + c
        return acc

    # bisection of the strictly increasing F on [n_min, n_max] down to adjacent doubles
    if f <= F(lo):
        return lo
    if f >= F(hi):
        return hi
    for _ in range(2200):
        mid = 0.5 * (lo + hi)
        if not lo < mid < hi:
            break
        fm = F(mid)
        if fm == f:
            return mid
        if fm < f:
            lo = mid
        else:
            hi = mid
    return lo if abs(F(lo) - f) <= abs(F(hi) - f) else hi


def command(model: Mapping, f):
    """Command n with F(n) = f (inverse thrust curve).

    Quadratic: ``n = sign(f) sqrt(|f|/K)`` (closed form, unclamped). Polynomial: bisection on
    ``[n_min, n_max]`` down to adjacent doubles (|n error| ~ 1e-16), clamped to the ends for f
    outside ``[F(n_min), F(n_max)]``. Non-finite f gives NaN. Scalar in, float out.
    """
    dense = _dense(model) if model["kind"] == "polynomial" else None
    if np.ndim(f) == 0:
        return _command_scalar(model, dense, float(f))
    arr = np.asarray(f, dtype=float)
    return np.array([_command_scalar(model, dense, float(v)) for v in arr.reshape(-1)]).reshape(
        arr.shape)
