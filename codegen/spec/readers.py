"""Readers of spec values: each reports its own problems ("field.path: rule (got ...)") and
returns None when the value is unusable, so that checks depending on it are skipped (one mistake,
one problem)."""

from __future__ import annotations

import difflib
import json
import math

import numpy as np

from codegen.spec.schema import _KEYS, _MAX_MAGNITUDE, _SYM_RTOL


def _frozen(a) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


def _fmt(v) -> str:
    """A value as the user wrote it (TOML spelling for booleans), shortened."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, dict):
        return "a table"
    s = json.dumps(v, default=str) if isinstance(v, (str, list, tuple)) else repr(v)
    return s if len(s) <= 70 else s[:67] + "..."


def _closest(word, choices) -> str | None:
    """The valid choice the user most likely meant (difflib, then case-insensitive), or None."""
    word, choices = str(word), [str(c) for c in choices]
    close = difflib.get_close_matches(word, choices, n=1, cutoff=0.6)
    close = close or [c for c in choices if c.lower() == word.lower()][:1]
    return close[0] if close else None


def _hint(word, choices) -> str:
    close = _closest(word, choices)
    return f" (did you mean '{close}'?)" if close else ""


def _is_list(v) -> bool:
    return isinstance(v, (list, tuple))


class _Problems(list):
    def add(self, where: str, rule: str) -> None:
        self.append(f"{where}: {rule}")


def _check_keys(p, table, where, required, optional=(), noun="key", foreign=None):
    """Report unknown and missing keys; a misspelt required key is reported once."""
    allowed = (*required, *optional)
    missing = [k for k in required if k not in table]
    for key in table:
        if key in allowed:
            continue
        path = f"{where}.{key}" if where else key
        if foreign and key in foreign:
            p.add(path, f"{foreign[key]} (remove it)")
            continue
        close = _closest(key, allowed)
        hint = f" (did you mean '{close}'?)" if close else ""
        if close in missing:
            missing.remove(close)
            hint = f" (did you mean '{close}'? it is required and missing)"
        p.add(path, f"unknown {noun}{hint}; valid: {', '.join(allowed)}")
    for key in missing:
        p.add(f"{where}.{key}" if where else key, f"missing required {noun}")


def _table(p, parent, key, where, schema=None):
    """parent[key] as a dict (keys checked against _KEYS[schema]) or None."""
    if parent is None or key not in parent:
        return None
    v = parent[key]
    if not isinstance(v, dict):
        p.add(where, f"must be a table [{where}] (got {_fmt(v)})")
        return None
    if schema:
        _check_keys(p, v, where, *_KEYS[schema])
    return v


def _number(p, v, where, *, positive=False):
    if isinstance(v, bool):
        p.add(where, f"must be a number, not a boolean (got {_fmt(v)})")
    elif not isinstance(v, (int, float)):
        p.add(where, f"must be a number (got {_fmt(v)})")
    elif not math.isfinite(float(v)):
        p.add(where, f"must be finite (got {float(v)})")
    elif abs(float(v)) > _MAX_MAGNITUDE:
        # no SI quantity of an underwater vehicle is this large; products would overflow
        p.add(where, f"must be within +-{_MAX_MAGNITUDE:g} (got {float(v):g})")
    elif positive and v <= 0:
        p.add(where, f"must be > 0 (got {float(v)})")
    else:
        return float(v)
    return None


def _get_number(p, table, key, where, **kw):
    return None if table is None or key not in table else _number(p, table[key], where, **kw)


def _vector(p, v, where, n, what=""):
    if not _is_list(v) or len(v) != n or any(_is_list(x) or isinstance(x, dict) for x in v):
        p.add(where, f"must be a list of {n} numbers{what} (got {_fmt(v)})")
        return None
    vals = [_number(p, x, f"{where}[{i}]") for i, x in enumerate(v)]
    return None if any(x is None for x in vals) else np.array(vals)


def _get_vector(p, table, key, where, n, what=""):
    return None if table is None or key not in table else _vector(p, table[key], where, n, what)


def _square(p, table, key, where, n):
    """n numbers (diagonal) or an n x n nested list -> (matrix, declared_diagonal) or (None, _)."""
    if table is None or key not in table:
        return None, False
    v = table[key]
    if _is_list(v) and len(v) == n and all(_is_list(r) for r in v):
        ragged = [f"row {i} has {len(r)}" for i, r in enumerate(v) if len(r) != n]
        if ragged:
            p.add(where, f"ragged {n}x{n} matrix: {', '.join(ragged)} entries, expected {n} each")
            return None, False
        rows = [_vector(p, r, f"{where}[{i}]", n) for i, r in enumerate(v)]
        return (None if any(r is None for r in rows) else np.array(rows)), False
    if _is_list(v) and len(v) == n and not any(_is_list(x) for x in v):
        d = _vector(p, v, where, n)
        return (None if d is None else np.diag(d)), True
    shape = f"{len(v)} entries" if _is_list(v) else _fmt(v)
    p.add(where, f"must be {n} numbers (diagonal) or a {n}x{n} nested list (got {shape})")
    return None, False


def _symmetric(p, A, where) -> bool:
    scale = max(np.max(np.abs(A)), np.finfo(float).tiny)
    i, j = np.unravel_index(np.argmax(np.abs(A - A.T)), A.shape)
    if abs(A[i, j] - A[j, i]) > _SYM_RTOL * scale:
        p.add(where, f"must be symmetric (got [{i}][{j}] = {A[i, j]} but [{j}][{i}] = {A[j, i]}); "
                     "make the two entries equal")
        return False
    return True
