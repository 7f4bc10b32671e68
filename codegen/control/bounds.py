"""Size and projection bounds of each base parameter, in the parameter's own units, by the rules
of docs/controller.md: "Adaptation" (the size s_k: the gain normalisation of (26), Gamma_k =
s_k^2 / K_group, and the width of the bounds of zero entries; a zero or tiny entry is sized by
the DOFs it belongs to, never by entries of other units), "Projection" (the box, p =
bounds_percent / 100 < 1, then checked physical as a whole) and "Adaptive bias" (a bias entry is
sized by the thrust its DOF can take: never estimate a bias the thrusters cannot cancel).
"""

from __future__ import annotations

import numpy as np

from codegen.facts import BIAS_NAMES

RESTORING = ("W_minus_B", "xgW_minus_xbB", "ygW_minus_ybB", "zgW_minus_zbB")
SMALL = 0.1             # share of the DOF's scale that sizes a zero entry
BUOYANCY_SHARE = 0.01   # zero W - B: sized by 1 % of the weight
MOMENT_ARM = 0.01       # m: zero restoring moment: sized by W times 1 cm


def _entry(name: str):
    """(kind, i, j) of a base name: kind M, DL, DQ, R (restoring) or B (bias); 0-based indices."""
    if name in RESTORING:
        return "R", RESTORING.index(name), None
    if name in BIAS_NAMES:
        return "B", BIAS_NAMES.index(name), None
    kind, _, idx = name.partition("_")
    i = int(idx[0]) - 1
    j = int(idx[1]) - 1 if len(idx) == 2 else i
    return kind, i, j


def bias_box(positive, negative, restoring_adapted: bool) -> np.ndarray:
    """h_k of the six bias entries: the smaller of the pure wrench of either sign along the DOF
    (None: not controlled, h = 0, so the entry is not adapted); north and east both take the
    smaller of surge and sway, as the vehicle may face any way. With the restoring group adapted,
    the roll and pitch moments get h = 0 too: a constant roll/pitch moment (ballast, CG offset) is
    what that group models, and an integrator on the fast roll/pitch loops costs thrust-lag
    margin."""
    per_dof = [min(p, n) if p is not None and n is not None else 0.0
               for p, n in zip(positive, negative)]
    if restoring_adapted:
        per_dof[3] = per_dof[4] = 0.0
    return np.array([min(per_dof[0], per_dof[1])] * 2 + per_dof[2:])


def sizes(names, nominal, weight: float, bias) -> np.ndarray:
    """s_k of every base parameter ("Adaptation"), in its own units; bias: bias_box()."""
    entries = [_entry(n) for n in names]
    value = {e: x for e, x in zip(entries, np.abs(np.asarray(nominal, dtype=float)))}
    mass = [value["M", i, i] for i in range(6)]

    def diagonal(kind, i):
        if kind == "M":
            return mass[i]
        x = value.get((kind, i, i), 0.0)
        return max(x, SMALL * mass[i])        # per 1 s (D_L) or per 1 m (d_Q)

    out = np.empty(len(names))
    for k, (kind, i, j) in enumerate(entries):
        x = value[kind, i, j]
        if kind == "B":
            out[k] = bias[i]
        elif kind == "R":
            out[k] = max(x, weight * (BUOYANCY_SHARE if i == 0 else MOMENT_ARM))
        elif i == j:
            out[k] = diagonal(kind, i)
        else:
            out[k] = max(x, SMALL * np.sqrt(diagonal(kind, i) * diagonal(kind, j)))
    return out


def physical_bounds(names, nominal, size, percent: float, user: dict):
    """(lower, upper, problems): the box ("Projection"; ``user``: control.bounds, replacing a
    parameter's box) and why it may be unphysical (an empty list when no matrix in it can be);
    size: sizes()."""
    p = percent / 100.0
    v = np.asarray(nominal, dtype=float)
    lower, upper = np.empty_like(v), np.empty_like(v)
    for k, (name, x) in enumerate(zip(names, v)):
        kind, i, j = _entry(name)
        if kind == "B":
            lower[k], upper[k] = -size[k], size[k]
        elif kind in ("M", "DL", "DQ") and i == j:
            lower[k], upper[k] = (x * (1 - p), x * (1 + p)) if x > 0 else (0.0, p * size[k])
        else:
            half = p * abs(x) if x != 0 else p * size[k] / 2
            lower[k], upper[k] = x - half, x + half
    for name, (lo, hi) in user.items():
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
