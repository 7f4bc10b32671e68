"""The loop's C interface in the generated ``uvac_vehicle.h``, rendered from the table of
``codegen/facts.py`` (``LOOP_STRUCTS``, ``LOG_ROW``, ``INIT_ERRORS``): the typedef structs of the
loop and of the SIL plant, the column of each field of a sil_run() log row, and the init() codes
with their messages. ``codegen.bindings.loop`` builds its ctypes classes from the same table.
"""

from __future__ import annotations

import re
import textwrap

from codegen.facts import INIT_ERRORS, LOG_ROW, LOOP_STRUCTS, SIL_MAX_DELAY, count_dims, init_messages

WIDTH = 100                       # the header's line length
COMMENT_COLUMN = 48               # where a field's comment starts at the latest (if it fits)
SCALAR_TYPES = {"real": "uvac_real", "int": "int", "unsigned": "unsigned", "long": "long",
                "unsigned long": "unsigned long", "unsigned long long": "unsigned long long"}


def interface_sizes(manifest: dict) -> dict[str, int]:
    """{size name: value} of the table's counts for a folder with a loop, from its manifest."""
    control = manifest["control"]
    return {"N_POSE": 7 if control.get("attitude", "euler") == "quaternion" else 6,
            "N_THETA_B": len(control["theta_b"]), "N_THETA": len(manifest["theta"]),
            "N_THRUSTERS": len(manifest["allocation"]["thrusters"])}


def c_type(name: str) -> str:
    """The C spelling of a table type: a scalar, or a nested struct of the loop."""
    return SCALAR_TYPES.get(name) or f"UVAC_PREFIX({name})"


def c_dims(count) -> str:
    """``[UVAC_N_POSE]``, ``[UVAC_SIL_MAX_DELAY + 1][UVAC_N_POSE + 6]``; "" for a scalar."""
    if count == 1:
        return ""
    dims = count if isinstance(count, tuple) else (count,)
    return "".join("[" + re.sub(r"\b([A-Z][A-Z_]*)\b", r"UVAC_\1", str(d)) + "]" for d in dims)


def _commented(code: str, comment: str, column: int, indent: str = "") -> list[str]:
    """``code`` padded to ``column`` (or one space past it, when longer), then ``/* comment */``
    wrapped to WIDTH with its continuation lines under the first."""
    head = (indent + code + " ").ljust(column) + "/* "
    lines = textwrap.wrap(comment, WIDTH - len(head) - 3)
    lines[-1] += " */"
    return [head + lines[0]] + [" " * (len(head) - 2) + "* " + line for line in lines[1:]]


def struct_context(name: str) -> dict:
    """{name, lines}: the field lines of ``typedef struct { ... } UVAC_PREFIX(name);``."""
    decls = [(f"{c_type(t)} {field}{c_dims(count)};", comment)
             for field, t, count, comment in LOOP_STRUCTS[name]]
    column = min(2 + max(len(d) for d, _ in decls) + 1, COMMENT_COLUMN)
    return {"name": name, "lines": [line for d, c in decls for line in _commented(d, c, column, "  ")]}


def log_columns(sizes: dict[str, int]) -> list[dict]:
    """Per field of LOG_ROW: name, first column, width, and its C comment line."""
    out, col = [], 0
    for name, count, comment in LOG_ROW:
        width = (count_dims(count, sizes) or (1,))[0]
        out.append({"name": name, "column": col, "width": width,
                    "macro": f"UVAC_SIL_LOG_{name.upper()}", "what": f"{name}{c_dims(count)}: {comment}"})
        col += width
    return out


def c_string(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def interface_context(sizes: dict[str, int]) -> dict:
    """The ``interface`` of uvac_vehicle.h.j2 for one vehicle (``sizes``: interface_sizes())."""
    columns = log_columns(sizes)
    width = max(len(c["macro"]) for c in columns) + len("#define ") + 5
    log_lines = [line for c in columns
                 for line in _commented(f"#define {c['macro']} {c['column']}", c["what"], width)]
    codes = [("UVAC_INIT_OK", 0, "")] + [(f"UVAC_INIT_{field.upper()}", -k, rule)
                                          for k, (field, rule) in enumerate(INIT_ERRORS.items(), 1)]
    enum_column = 2 + max(len(f"{n} = {v},") for n, v, _ in codes) + 1
    enum_lines = []
    for k, (code, value, rule) in enumerate(codes):
        text = f"{code} = {value}{',' if k + 1 < len(codes) else ''}"
        enum_lines += _commented(text, rule, enum_column, "  ") if rule else ["  " + text]
    messages = [c_string(m) for m in init_messages()]
    return {"structs": [struct_context(n) for n in LOOP_STRUCTS if n != "plant"],
            "plant": struct_context("plant"), "sil_max_delay": SIL_MAX_DELAY,
            "log_lines": log_lines, "log_cols": sum(c["width"] for c in columns),
            "init_enum": enum_lines,
            "init_messages": [m + (", \\" if k + 1 < len(messages) else "")
                              for k, m in enumerate(messages)]}


def loop_interface(manifest: dict) -> dict | None:
    """interface_context() of a folder's manifest, None without a loop (no [control] table)."""
    return interface_context(interface_sizes(manifest)) if manifest.get("control") else None
