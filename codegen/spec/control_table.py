"""Parser of the [control] table: the weights of (13), the reference model (9) and the
adaptation (26)-(27) with its projection bounds."""

from __future__ import annotations

import numpy as np

from codegen.spec.readers import (_fmt, _frozen, _get_number, _get_vector, _hint, _is_list,
                                      _number, _vector)
from codegen.facts import BIAS_NAMES
from codegen.spec.schema import ADAPT_GROUPS, ATTITUDES, DEFAULT_ADAPT
from codegen.spec.types import ControlSpec, base_parameter_names


def _parse_bounds(p, v, where, D_L_diagonal):
    """control.bounds = { M_11 = [min, max], ... } over base-parameter names."""
    if not isinstance(v, dict):
        p.add(where, f"must be a table of base parameter = [min, max] (got {_fmt(v)})")
        return None
    names = base_parameter_names(True if D_L_diagonal is None else D_L_diagonal) + BIAS_NAMES
    out = {}
    for key, pair in v.items():
        w = f"{where}.{key}"
        if key not in names:
            p.add(w, f"unknown base parameter{_hint(key, names)}; valid: M_ij (i <= j), DL_*, "
                  "DQ_i, W_minus_B, xgW_minus_xbB, ygW_minus_ybB, zgW_minus_zbB, "
                  f"{', '.join(BIAS_NAMES)}")
            out = None
            continue
        lo_hi = _vector(p, pair, w, 2, " [min, max]")
        if lo_hi is None:
            out = None
        elif not lo_hi[0] < lo_hi[1]:
            p.add(w, f"min must be < max (got {lo_hi.tolist()})")
            out = None
        elif out is not None:
            out[key] = (float(lo_hi[0]), float(lo_hi[1]))
    return out


def _parse_R(p, t, w):
    """R = r1 I: one number, or 6 equal positive numbers (the only R that (13) allows)."""
    if "R" not in t:
        return None
    v = t["R"]
    if _is_list(v):
        r = _vector(p, v, f"{w}.R", 6, " (the diagonal of R) or one number (R = r1 I)")
    else:
        r1 = _number(p, v, f"{w}.R", positive=True)
        r = None if r1 is None else np.full(6, r1)
    if r is not None and np.any(r <= 0):
        p.add(f"{w}.R", f"must be positive definite: every entry > 0 (got {r.tolist()})")
        return None
    if r is not None and np.ptp(r) > 0:
        p.add(f"{w}.R", "with T11 = t11*I and scalar q1, (13) has a solution only for "
              f"R = r1*I: give one number (got distinct entries {r.tolist()})")
        return None
    return r


def _parse_K_theta(p, t, w):
    """K_theta: one number for every group, or a table {group: number}; default 1."""
    gains = {g: 1.0 for g in ADAPT_GROUPS}
    if "K_theta" not in t:
        return gains
    v = t["K_theta"]
    if not isinstance(v, dict):
        k = _number(p, v, f"{w}.K_theta", positive=True)
        return None if k is None else {g: k for g in ADAPT_GROUPS}
    for key, x in v.items():
        if key not in ADAPT_GROUPS:
            p.add(f"{w}.K_theta.{key}", f"unknown group{_hint(key, ADAPT_GROUPS)}; "
                  f"valid: {', '.join(ADAPT_GROUPS)}")
            gains = None
        elif gains is not None:
            k = _number(p, x, f"{w}.K_theta.{key}", positive=True)
            if k is None:
                gains = None
            else:
                gains[key] = k
    return gains


def _parse_adaptation(p, t, w, D_L_diagonal):
    """(adapt, K_theta, projection, bounds_percent, bounds) of (26)-(27); None where invalid."""
    adapt = DEFAULT_ADAPT
    if "adapt" in t:
        v = t["adapt"]
        if not _is_list(v) or any(x not in ADAPT_GROUPS for x in v) or len(set(v)) != len(v):
            p.add(f"{w}.adapt", f"must be a list of distinct groups from {list(ADAPT_GROUPS)} "
                  f"(got {_fmt(v)})")
            adapt = None
        else:
            adapt = tuple(x for x in ADAPT_GROUPS if x in v)
    projection = t.get("projection", False)
    if not isinstance(projection, bool):
        p.add(f"{w}.projection", f"must be true or false (got {_fmt(projection)})")
        projection = None
    percent = 50.0
    if "bounds_percent" in t:
        percent = _number(p, t["bounds_percent"], f"{w}.bounds_percent", positive=True)
        if percent is not None and not percent < 100.0:
            p.add(f"{w}.bounds_percent", "must be < 100: a bound of nominal - 100 % would let "
                  f"a mass or damping estimate reach zero (got {percent:g})")
            percent = None
    bounds = _parse_bounds(p, t["bounds"], f"{w}.bounds", D_L_diagonal) if "bounds" in t else {}
    return adapt, _parse_K_theta(p, t, w), projection, percent, bounds


def _parse_control(p, t, D_L_diagonal=None):
    """The [control] table: weights of (13), reference model (9), adaptation (26)-(27)."""
    if t is None:
        return None
    w = "control"
    period = _get_number(p, t, "period", f"{w}.period", positive=True)
    r = _parse_R(p, t, w)
    q1 = _get_number(p, t, "q1", f"{w}.q1", positive=True)
    vectors = {}
    for key, what in (("q2", " (diagonal of Q2, > 0 so that K is positive definite)"),
                      ("omega", " (reference-model natural frequency per DOF, rad/s, > 0)"),
                      ("zeta", " (reference-model damping ratio per DOF, > 0)")):
        v = _get_vector(p, t, key, f"{w}.{key}", 6, what)
        if v is not None and np.any(v <= 0):
            bad = [i for i in range(6) if v[i] <= 0]
            p.add(f"{w}.{key}", f"every entry must be > 0{what} (got {v.tolist()}, "
                  f"entries {bad})")
            v = None
        vectors[key] = v
    adapt, gains, projection, percent, bounds = _parse_adaptation(p, t, w, D_L_diagonal)
    attitude = t.get("attitude", "euler")
    if attitude not in ATTITUDES:
        p.add(f"{w}.attitude", f"must be one of {', '.join(repr(a) for a in ATTITUDES)} "
              f"(got {_fmt(attitude)})")
        attitude = None
    values = (period, r, q1, *vectors.values(), adapt, gains, projection, percent, bounds, attitude)
    if any(x is None for x in values):
        return None
    return ControlSpec(period=period, r=_frozen(r), q1=q1, q2=_frozen(vectors["q2"]),
                       omega=_frozen(vectors["omega"]), zeta=_frozen(vectors["zeta"]),
                       adapt=adapt, K_theta=dict(gains), projection=projection,
                       bounds_percent=percent, bounds=dict(bounds), attitude=attitude)
