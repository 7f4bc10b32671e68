"""Parsers of the thrust models, the thrusters and the allocation table."""

from __future__ import annotations

import math

import numpy as np

from codegen.facts import DOF_NAMES
from codegen.spec.readers import (_check_keys, _fmt, _frozen, _get_number,
                                      _get_vector, _hint, _is_list, _number, _vector)
from codegen.spec.schema import (ALLOCATION_METHODS, DEFAULT_EPSILON, MAX_CONSTRAINED_THRUSTERS,
                                 _DYNAMICS_KEYS, _GRID, _KEYS, _THRUSTER_NAME, _UNIT_TOL, THRUST_KINDS)
from codegen.spec.types import Thruster, ThrustModel


def _parse_thrust_model(p, name, t):
    where = f"thrust_models.{name}"
    kind = t.get("kind")
    if kind not in THRUST_KINDS:
        if "kind" in t:
            p.add(f"{where}.kind", f'must be one of "polynomial", "quadratic" (got {_fmt(kind)})'
                                   f"{_hint(str(kind), THRUST_KINDS)}")
        _check_keys(p, t, where, ("kind",), ("powers", "coefficients", "K", *_DYNAMICS_KEYS,
                                                   "pwm_table"))
        return None
    other = "quadratic" if kind == "polynomial" else "polynomial"
    foreign = {k: f'only used by kind = "{other}", not "{kind}"'
               for k in _KEYS[other][0] if k not in _KEYS[kind][0]}
    before = len(p)
    _check_keys(p, t, where, *_KEYS[kind], foreign=foreign)
    n_min, n_max = -1.0, 1.0
    if "n_range" in t:
        r = _vector(p, t["n_range"], f"{where}.n_range", 2, " [n_min, n_max]")
        if r is not None and not -1.0 <= r[0] < 0.0 < r[1] <= 1.0:
            p.add(f"{where}.n_range",
                  f"must satisfy -1 <= n_min < 0 < n_max <= 1 (got {r.tolist()})")
        elif r is not None:
            n_min, n_max = float(r[0]), float(r[1])
    dyn = _thruster_dynamics(p, t, where, n_min, n_max)
    if kind == "quadratic":
        K = _get_number(p, t, "K", f"{where}.K", positive=True)
        model = ThrustModel(name, kind, (), (), K, n_min, n_max, **dyn)
        return model if len(p) == before else None
    powers, coeffs = t.get("powers"), t.get("coefficients")
    if powers is None or coeffs is None:       # missing: reported by _check_keys
        return None
    if (not _is_list(powers) or not powers or not all(
            isinstance(k, int) and not isinstance(k, bool) and k >= 0 for k in powers)):
        p.add(f"{where}.powers", f"must be a non-empty list of integers >= 0 (got {_fmt(powers)})")
    elif len(set(powers)) != len(powers):
        p.add(f"{where}.powers", f"must not repeat a power (got {_fmt(powers)})")
    elif not _is_list(coeffs) or len(coeffs) != len(powers):
        p.add(f"{where}.coefficients", f"must be a list of {len(powers)} numbers, one per power "
                                       f"(got {_fmt(coeffs)})")
    else:
        vals = [_number(p, c, f"{where}.coefficients[{i}]") for i, c in enumerate(coeffs)]
        if None not in vals and len(p) == before:
            model = ThrustModel(name, kind, tuple(powers), tuple(vals), None, n_min, n_max, **dyn)
            return model if _thrust_curve_ok(p, model, where) else None
    return None


def _thruster_dynamics(p, t, where, n_min, n_max) -> dict:
    """time_constant [s] (0 <= T <= 10), rate_limit [N/s] (> 0) and deadband (0 <= d < the
    smaller end of n_range) of a thrust model; absent keys take 0 (ideal)."""
    out = {}
    T = _get_number(p, t, "time_constant", f"{where}.time_constant")
    if T is not None and not 0.0 <= T <= 10.0:
        p.add(f"{where}.time_constant", f"must be in [0, 10] s (first-order lag of the thrust; "
              f"0 = instantaneous) (got {T})")
    elif T is not None:
        out["time_constant"] = T
    r = _get_number(p, t, "rate_limit", f"{where}.rate_limit", positive=True)
    if r is not None:
        out["rate_limit"] = r
    d = _get_number(p, t, "deadband", f"{where}.deadband")
    if d is not None and not 0.0 <= d < min(-n_min, n_max):
        p.add(f"{where}.deadband", f"must be >= 0 and below the command range "
              f"{min(-n_min, n_max):g} (|n| under it gives no thrust) (got {d})")
    elif d is not None:
        out["deadband"] = d
    return out


def _thrust_curve_ok(p, model, where) -> bool:
    """F(0) = 0 and F strictly increasing on [n_min, n_max] (derivative >= 0 on a fine grid)."""
    f0 = model.thrust(0.0)
    if f0 != 0.0:
        p.add(f"{where}.coefficients", f"F(0) must be 0, no thrust at zero command (got F(0) = "
                                       f"{f0}); remove the power-0 term")
        return False
    n = np.linspace(model.n_min, model.n_max, _GRID)
    dF = model.derivative(n)
    bad = dF < -1e-12 * np.max(np.abs(dF))
    if not bad.any() and np.max(dF) > 0:
        return True
    runs = np.flatnonzero(np.diff(np.r_[0, bad.astype(int), 0]))
    spans = ", ".join(f"[{n[a]:.4g}, {n[b - 1]:.4g}]" for a, b in zip(runs[::2], runs[1::2]))
    i0 = int(np.argmin(np.abs(n)))
    fix = "; fix the coefficients"
    if not bad[i0] and dF[i0] > 0:
        left = np.flatnonzero(bad[:i0])
        right = np.flatnonzero(bad[i0:])
        lo = n[left[-1] + 1] if left.size else model.n_min
        hi = n[i0 + right[0] - 1] if right.size else model.n_max
        fix = (f"; restrict n_range to where it increases, e.g. n_range = "
               f"[{math.ceil(lo * 1000) / 1000}, {math.floor(hi * 1000) / 1000}]")
    worst = int(np.argmin(dF))
    got = (f"F'(n) < 0 on {spans}, F'({n[worst]:.4g}) = {dF[worst]:.4g}" if spans
           else "F is constant")
    p.add(where, f"F(n) must be strictly increasing on n_range [{model.n_min}, {model.n_max}] "
                 f"(got {got}){fix}")
    return False


def _parse_thrusters(p, entries, models):
    """-> (Thruster or None per entry, [(r, d)] per entry or None if any geometry is invalid).

    ``models`` maps every defined model name to its ThrustModel, or None if it is invalid
    (already reported, so a thruster using it is not reported again).
    """
    if not _is_list(entries) or not all(isinstance(e, dict) for e in entries):
        p.add("thrusters", f"must be an array of tables, one [[thrusters]] per thruster (got "
                           f"{_fmt(entries)})")
        return [], None
    if not entries:
        p.add("thrusters", "at least one [[thrusters]] entry is required (got 0)")
        return [], None
    out, poses, seen = [], [], {}
    for i, t in enumerate(entries):
        w = f"thrusters[{i}]"
        _check_keys(p, t, w, *_KEYS["thrusters"])
        name = t.get("name")
        label = f"thruster {name!r}" if isinstance(name, str) else f"thruster {i}"
        if "name" in t and (not isinstance(name, str) or not _THRUSTER_NAME.match(name)):
            p.add(f"{w}.name", f"must be an identifier [A-Za-z][A-Za-z0-9_]* (got {_fmt(name)})")
            name = None
        elif name in seen:
            p.add(f"{w}.name", f"duplicate thruster name {name!r} (also thrusters[{seen[name]}]); "
                               "names must be unique")
        elif name is not None:
            seen[name] = i
        r = _get_vector(p, t, "position", f"{w}.position", 3, " [x, y, z] in m")
        d = _get_vector(p, t, "direction", f"{w}.direction", 3, " (unit vector)")
        if d is not None:
            norm = float(np.linalg.norm(d))
            if norm == 0.0:
                p.add(f"{w}.direction", f"must have unit length (got |d| = 0 for {label}: no "
                      "direction to normalise)")
                d = None
            elif abs(norm - 1.0) > _UNIT_TOL:
                p.add(f"{w}.direction", f"must have unit length (got |d| = {norm:.9g} for "
                      f"{label}); normalise it: {(d / norm).tolist()}")
                d = None
            else:
                d = d / norm
        poses.append((r, d))
        model = None
        if "model" in t:
            key = t["model"]
            if not isinstance(key, str) or key not in models:
                p.add(f"{w}.model", f"unknown thrust model {_fmt(key)}{_hint(str(key), models)}; "
                                    f"defined in [thrust_models]: {', '.join(models) or 'none'}")
            else:
                model = models[key]     # None if invalid: reported with the model
        limits = [_get_number(p, t, k, f"{w}.{k}") for k in ("thrust_min", "thrust_max")]
        if model is not None:
            rng = model.thrust_range
            tol = 1e-9 * max(abs(rng[0]), abs(rng[1]))
            for k, (key, v) in enumerate(zip(("thrust_min", "thrust_max"), limits)):
                if key not in t:
                    limits[k] = rng[k]
                elif v is not None and not rng[0] - tol <= v <= rng[1] + tol:
                    p.add(f"{w}.{key}", f"must be within the range [{rng[0]:.6g}, {rng[1]:.6g}] "
                          f"N of model {model.name!r} (got {v}); change the limit or the model")
                    limits[k] = None
        if None not in limits and limits[0] >= limits[1]:
            p.add(f"{w}.thrust_min", f"must be < thrust_max (got thrust_min = {limits[0]}, "
                                     f"thrust_max = {limits[1]})")
            limits = [None, None]
        ok = name is not None and r is not None and d is not None and model is not None
        out.append(Thruster(name, _frozen(r), _frozen(d), model, *limits)
                   if ok and None not in limits else None)
    geometry_ok = all(r is not None and d is not None for r, d in poses)
    return out, (poses if geometry_ok else None)


def _parse_allocation(p, t, n_thrusters):
    dofs, weights = tuple(range(6)), (np.ones(n_thrusters) if n_thrusters else None)
    if t is None:
        return dofs, weights
    if "controlled_dofs" in t:
        v, w = t["controlled_dofs"], "allocation.controlled_dofs"
        if not _is_list(v) or not v:
            p.add(w, f"must be a non-empty list of DOF names from {list(DOF_NAMES)} "
                     f"(got {_fmt(v)})")
            dofs = None
        else:
            for x in v:
                if x not in DOF_NAMES:
                    p.add(w, f"unknown DOF {_fmt(x)}{_hint(str(x), DOF_NAMES)}; valid: "
                             f"{', '.join(DOF_NAMES)}")
                    dofs = None
            dup = sorted({x for x in v if isinstance(x, str) and v.count(x) > 1})
            if dup:
                p.add(w, f"duplicate DOF {', '.join(map(repr, dup))}: list each DOF once")
                dofs = None
            if dofs is not None:
                dofs = tuple(sorted(DOF_NAMES.index(x) for x in v))
    if "weights" in t:
        v, w = t["weights"], "allocation.weights"
        if not _is_list(v) or len(v) != n_thrusters:
            got = f"{len(v)} values" if _is_list(v) else _fmt(v)
            p.add(w, f"must have one weight per thruster, {n_thrusters} numbers (got {got})")
            weights = None
        else:
            vals = [_number(p, x, f"{w}[{i}]", positive=True) for i, x in enumerate(v)]
            weights = None if None in vals else np.array(vals)
    return dofs, weights


def _parse_allocation_method(p, t, dofs, n_thrusters):
    """(method, priority, epsilon) of [allocation]: the allocator ("scale": the pseudo-inverse
    (22) and uniform scaling; "constrained": the box QP of docs/loop.md), the per-DOF priority
    weights W_tau (6, SNAME order, 1 where not given) and the relative effort weight epsilon."""
    method, priority, epsilon = ALLOCATION_METHODS[0], np.ones(6), DEFAULT_EPSILON
    if t is None:
        return method, priority, epsilon
    if "method" in t:
        v = t["method"]
        if v not in ALLOCATION_METHODS:
            p.add("allocation.method", f"must be one of {', '.join(map(repr, ALLOCATION_METHODS))}"
                                       f" (got {_fmt(v)}){_hint(str(v), ALLOCATION_METHODS)}")
            method = None
        else:
            method = v
    if method == "constrained" and n_thrusters > MAX_CONSTRAINED_THRUSTERS:
        p.add("allocation.method", f'"constrained" solves a box QP of at most '
                                   f"{MAX_CONSTRAINED_THRUSTERS} thrusters (got {n_thrusters}); "
                                   'use "scale"')
    if "priority" in t:
        v, w = t["priority"], "allocation.priority"
        if not isinstance(v, dict):
            p.add(w, "must be a table of DOF names to weights > 0, e.g. "
                     f"{{heave = 100.0, roll = 100.0}} (got {_fmt(v)})")
            priority = None
        else:
            for key, x in v.items():
                if key not in DOF_NAMES:
                    p.add(f"{w}.{key}", f"unknown DOF{_hint(key, DOF_NAMES)}; valid: "
                                        f"{', '.join(DOF_NAMES)}")
                    priority = None
                    continue
                if dofs is not None and DOF_NAMES.index(key) not in dofs:
                    p.add(f"{w}.{key}", "must name a controlled DOF (allocation.controlled_dofs): "
                                        "the allocation ignores the others")
                    priority = None
                    continue
                val = _number(p, x, f"{w}.{key}", positive=True)
                if val is None:
                    priority = None
                elif priority is not None:
                    priority[DOF_NAMES.index(key)] = val
    if "epsilon" in t:
        val = _number(p, t["epsilon"], "allocation.epsilon", positive=True)
        if val is not None and val > 1:
            p.add("allocation.epsilon", f"must be in (0, 1] (relative to the largest eigenvalue "
                                        f"of B_S^T W_tau B_S; got {val:g}): above 1 the effort "
                                        "outweighs the wrench")
            val = None
        epsilon = val
    return method, priority, epsilon
