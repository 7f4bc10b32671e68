"""What changed between the manifests of two generated folders, sorted by consequence:
incompatible (the firmware's API or layout), changed (a number or setting beyond rounding,
relative NUMBER_RTOL) and notes (nothing the code computes); the verdicts they give are in
docs/selftest.md, "uvac diff".
"""

from __future__ import annotations

import math

# leaves that never change what the code computes (last path component, or a path prefix)
_NOTE_KEYS = {"tool_version", "casadi_version", "spec_hash", "sources", "description", "unit",
              "ops", "work", "casadi_symbol", "tool", "library", "conventions", "definition",
              "regenerate"}
NUMBER_RTOL = 1e-12


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _numeric_array(v) -> bool:
    return isinstance(v, list) and v and all(_is_number(x) or _numeric_array(x) for x in v)


def flatten(value, path: str = "") -> dict[str, object]:
    """{path: leaf}: lists of named dicts keyed by name (theta[DL_1].nominal), numeric arrays
    kept whole (allocation.B)."""
    out = {}
    if isinstance(value, dict):
        for k, v in value.items():
            out.update(flatten(v, f"{path}.{k}" if path else k))
    elif isinstance(value, list) and value and all(isinstance(x, dict) and "name" in x for x in value):
        for x in value:
            out.update(flatten({k: v for k, v in x.items() if k != "name"}, f"{path}[{x['name']}]"))
    elif isinstance(value, list) and value and not _numeric_array(value):
        for i, x in enumerate(value):
            out.update(flatten(x, f"{path}[{i}]"))
    else:
        out[path] = value
    return out


def _flat(v) -> list[float]:
    if isinstance(v, list):
        return [y for x in v for y in _flat(x)]
    return [float(v)]


def _describe_numbers(old, new) -> tuple[bool, str]:
    """(beyond rounding?, text) of two numbers or equally shaped numeric arrays."""
    a, b = _flat(old), _flat(new)
    if len(a) != len(b):
        return True, f"{len(a)} -> {len(b)} values"
    worst_abs, worst_rel, where = 0.0, 0.0, 0
    for i, (x, y) in enumerate(zip(a, b)):
        d = abs(y - x)
        rel = d / max(abs(x), 1e-300) if d else 0.0
        if d > worst_abs:
            worst_abs, where = d, i
        worst_rel = max(worst_rel, rel)
    beyond = any(not math.isclose(x, y, rel_tol=NUMBER_RTOL, abs_tol=1e-300) for x, y in zip(a, b))
    if len(a) == 1:
        x, y = a[0], b[0]
        pct = f" ({(y - x) / abs(x):+.3%})" if x else ""
        return beyond, f"{x:.10g} -> {y:.10g}{pct}"
    return beyond, f"max |diff| {worst_abs:.3g} (element {where}), max relative {worst_rel:.3g}"


def _short(v) -> str:
    text = repr(v)
    return text if len(text) <= 60 else text[:57] + "..."


def _incompatible_layout(old: dict, new: dict) -> list[str]:
    out = []

    def names(m, *keys):
        for k in keys:
            m = (m or {}).get(k) if isinstance(m, dict) else None
        return [p["name"] for p in m] if isinstance(m, list) else None

    if old.get("prefix") != new.get("prefix"):
        out.append(f"prefix {old.get('prefix')!r} -> {new.get('prefix')!r}: every C symbol is renamed")
    for label, keys in (("theta layout", ("theta",)), ("theta_b layout", ("control", "theta_b")),
                        ("thrusters", ("allocation", "thrusters"))):
        a, b = names(old, *keys), names(new, *keys)
        if a != b:
            out.append(f"{label}: {_layout_change(a, b)}")
    if bool(old.get("control")) != bool(new.get("control")):
        out.append(f"[control] table {'removed' if old.get('control') else 'added'}: the loop API "
                   f"{'disappears' if old.get('control') else 'appears'}")
    for p in old.get("precisions", {}):
        if p not in new.get("precisions", {}):
            out.append(f"precision {p} removed")
        elif old["precisions"][p].get("real_size") != new["precisions"][p].get("real_size"):
            out.append(f"precision {p}: real size changed")
    if old.get("casadi_int") != new.get("casadi_int"):
        out.append(f"casadi_int {old.get('casadi_int')} -> {new.get('casadi_int')}")
    if (old.get("loop") or {}).get("flags") != (new.get("loop") or {}).get("flags"):
        out.append("the loop's flag bits changed")
    return out


def _layout_change(a, b) -> str:
    a, b = a or [], b or []
    added = [n for n in b if n not in a]
    removed = [n for n in a if n not in b]
    parts = [f"{len(a)} -> {len(b)} entries"]
    if added:
        parts.append("added " + ", ".join(added))
    if removed:
        parts.append("removed " + ", ".join(removed))
    if not added and not removed:
        parts.append("order changed")
    return "; ".join(parts)


def _is_note(path: str) -> bool:
    parts = path.replace("[", ".[").split(".")
    return any(p in _NOTE_KEYS for p in parts) or path.startswith("functions")


def manifest_changes(old: dict, new: dict) -> tuple[list[str], list[str], list[str]]:
    """(incompatible, changed, notes) lines between two manifests (functions are compared by
    the caller, from the compiled code; here only their descriptive fields end up in notes)."""
    incompatible = _incompatible_layout(old, new)
    fo, fn = flatten(old), flatten(new)
    changed, notes = [], []
    for path in sorted(set(fo) | set(fn)):
        a, b = fo.get(path, "<absent>"), fn.get(path, "<absent>")
        if a == b:
            continue
        if _is_note(path):
            notes.append(f"{path}: {_short(a)} -> {_short(b)}")
        elif (_is_number(a) or _numeric_array(a)) and (_is_number(b) or _numeric_array(b)):
            beyond, text = _describe_numbers(a, b)
            (changed if beyond else notes).append(f"{path}: {text}" + ("" if beyond else " (rounding)"))
        else:
            changed.append(f"{path}: {_short(a)} -> {_short(b)}")
    return incompatible, changed, notes


def signature(f: dict) -> tuple:
    """A function's C signature: input and output names and shapes, in order."""
    return (tuple((p["name"], tuple(p["shape"])) for p in f["inputs"]),
            tuple((p["name"], tuple(p["shape"])) for p in f["outputs"]))
