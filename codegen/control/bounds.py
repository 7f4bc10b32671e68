"""Projection bounds of the base parameters that keep every estimate physical.

With p = bounds_percent / 100 (< 1), each base parameter theta_b,k of nominal v gets:

* a diagonal entry of M, D_L or d_Q (physically >= 0): [v (1 - p), v (1 + p)]; a damping entry
  that is zero gets [0, p s] with s a tenth of the largest nominal entry of its kind;
* a coupling (off-diagonal of M or D_L) or a restoring term: v +- p |v| when v != 0, so its sign
  is kept; a zero one gets +- p s with s = 5 % of sqrt(M_ii M_jj) (of D_ii D_jj) for
  couplings, 1 % of the weight W for W - B, and W times 1 cm for the restoring moments;
* ``control.bounds`` replaces the box of a parameter by the user's [min, max].

The box is then checked to be physical as a whole: every M in it is positive definite and every
D_L in it dissipative (symmetric part >= 0), by Gershgorin's theorem on the matrix scaled by its
smallest diagonal, which is sufficient. A box that fails is an error naming the row.
"""

from __future__ import annotations

import numpy as np

RESTORING = ("W_minus_B", "xgW_minus_xbB", "ygW_minus_ybB", "zgW_minus_zbB")
COUPLING_SHARE = 0.05   # zero coupling: +- p * 0.05 * sqrt(diag_i diag_j)
ZERO_SHARE = 0.1        # zero damping entry: [0, p * 0.1 * the largest entry of its kind]
BUOYANCY_SHARE = 0.01   # zero W - B: +- p * 1 % of the weight
MOMENT_ARM = 0.01       # m: zero restoring moment: +- p * W * 1 cm


def _entry(name: str):
    """(kind, i, j) of a base name: kind M, DL, DQ or R (restoring); 0-based indices."""
    if name in RESTORING:
        return "R", RESTORING.index(name), None
    kind, _, idx = name.partition("_")
    i = int(idx[0]) - 1
    j = int(idx[1]) - 1 if len(idx) == 2 else i
    return kind, i, j


def physical_bounds(names, nominal, weight: float, percent: float, user: dict | None = None):
    """(lower, upper) per base parameter by the rule of the module docstring.

    Parameters
    ----------
    names : base-parameter names (M_ij, DL_i or DL_ij, DQ_i, restoring)
    nominal : their nominal values
    weight : W = m g [N] of the vehicle
    percent : bounds_percent, 0 < percent < 100
    user : {name: (min, max)} overriding the rule

    Returns
    -------
    (lower, upper, problems) : two (n,) arrays and a list of "field: rule" problems (empty when
    the box is physical)
    """
    p = percent / 100.0
    v = np.asarray(nominal, dtype=float)
    entries = [_entry(n) for n in names]
    diag = {}
    for (kind, i, j), x in zip(entries, v):
        if kind in ("M", "DL", "DQ") and i == j:
            diag[kind, i] = x
    largest = {k: max((abs(x) for (kk, _), x in diag.items() if kk == k), default=0.0)
               for k in ("M", "DL", "DQ")}
    lower, upper = np.empty_like(v), np.empty_like(v)
    for k, ((kind, i, j), x) in enumerate(zip(entries, v)):
        if kind in ("M", "DL", "DQ") and i == j:
            width = p * x if x > 0 else p * ZERO_SHARE * largest[kind]
            lo, hi = (x - width, x + width) if x > 0 else (0.0, width)
        else:
            if x != 0:
                width = p * abs(x)
            elif kind == "R":
                width = p * weight * (BUOYANCY_SHARE if i == 0 else MOMENT_ARM)
            else:
                width = p * COUPLING_SHARE * np.sqrt(max(diag.get((kind, i), 0.0), 0.0)
                                                     * max(diag.get((kind, j), 0.0), 0.0))
            lo, hi = x - width, x + width
        lower[k], upper[k] = lo, hi
    for name, (lo, hi) in (user or {}).items():
        k = list(names).index(name)
        lower[k], upper[k] = lo, hi
    return lower, upper, box_problems(names, lower, upper)


def box_problems(names, lower, upper) -> list[str]:
    """Why some matrix in the box may be unphysical (empty: none can be).

    M must be positive definite and (D_L + D_L^T)/2 positive semi-definite for every choice in
    the box. Sufficient (Gershgorin, after scaling by the diagonal's lower bounds): every row's
    sum over j != i of max |X_ij| / sqrt(lo_i lo_j) < 1 (<= 1 for D_L); diagonal lower bounds
    > 0 for M and >= 0 for the damping entries."""
    idx = {_entry(n): k for k, n in enumerate(names)}

    def big(kind, i, j):        # largest |entry| in the box (0 when the entry is not a parameter)
        k = idx.get((kind, i, j))
        return 0.0 if k is None else max(abs(lower[k]), abs(upper[k]))

    problems = []
    for kind, what in (("M", "M = M_RB + M_A positive definite"),
                       ("DL", "the linear damping dissipative, (D_L + D_L^T)/2 >= 0")):
        lo = [lower[idx[kind, i, i]] for i in range(6)]
        bad = [i for i in range(6) if (lo[i] <= 0 if kind == "M" else lo[i] < 0)]
        for i in bad:
            problems.append(f"control.bounds.{names[idx[kind, i, i]]}: the lower bound "
                            f"{lo[i]:.6g} must be {'> 0' if kind == 'M' else '>= 0'} to keep {what}")
        for i in range(6):
            if i in bad:
                continue
            radius = 0.0
            for j in range(6):
                off = (big(kind, min(i, j), max(i, j)) if kind == "M"
                       else (big(kind, i, j) + big(kind, j, i)) / 2) if j != i else 0.0
                if off:
                    radius += off / np.sqrt(lo[i] * lo[j]) if lo[i] * lo[j] > 0 else np.inf
            if radius > 1.0 or (kind == "M" and radius == 1.0):
                problems.append(
                    f"control.bounds: row {i + 1} of the box may not keep {what} (Gershgorin: "
                    f"its couplings reach {radius:.3g} of the diagonal's lower bounds, needs < 1); "
                    "lower bounds_percent or give tighter control.bounds")
    for i in range(6):
        k = idx["DQ", i, i]
        if lower[k] < 0:
            problems.append(f"control.bounds.{names[k]}: the lower bound {lower[k]:.6g} must be "
                            ">= 0 (quadratic damping dissipates)")
    return problems
