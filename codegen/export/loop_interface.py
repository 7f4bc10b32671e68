"""The loop's C interface in the generated ``uvac_vehicle.h``, from the table of
``codegen/facts.py`` (``LOOP_STRUCTS``, ``LOG_ROW``, ``INIT_ERRORS``): the typedef structs of the
loop and of the SIL plant, the column of each field of a sil_run() log row, and the init() codes
with their messages. ``codegen.bindings.loop`` builds its ctypes classes from the same table.
"""

from __future__ import annotations

import json
import re

from codegen.facts import (INIT_ERRORS, LOG_ROW, LOOP_STRUCTS, PLANT_STOPS, SIL_MAX_DELAY, count_dims,
                           init_messages)

# the table's types in C: the build's real, a struct of the table, else a C scalar type as it is
C_TYPES = {"real": "uvac_real", **{name: f"UVAC_PREFIX({name})" for name in LOOP_STRUCTS}}


def interface_sizes(manifest: dict) -> dict[str, int]:
    """{size name: value} of the table's counts for a folder with a loop, from its manifest."""
    control = manifest["control"]
    return {"N_POSE": 7 if control.get("attitude", "euler") == "quaternion" else 6,
            "N_THETA_B": len(control["theta_b"]), "N_THETA": len(manifest["theta"]),
            "N_THRUSTERS": len(manifest["allocation"]["thrusters"])}


def c_dims(count) -> str:
    """``[UVAC_N_POSE]``, ``[UVAC_SIL_MAX_DELAY + 1][UVAC_N_POSE + 6]``; "" for a scalar."""
    if count == 1:
        return ""
    dims = count if isinstance(count, tuple) else (count,)
    return "".join("[" + re.sub(r"\b([A-Z][A-Z_]*)\b", r"UVAC_\1", str(d)) + "]" for d in dims)


def loop_interface(manifest: dict) -> dict | None:
    """The ``interface`` of uvac_vehicle.h.j2 for a folder's manifest, None without a loop."""
    if not manifest.get("control"):
        return None
    sizes, column, log = interface_sizes(manifest), 0, []
    for name, count, comment in LOG_ROW:
        log.append({"macro": f"UVAC_SIL_LOG_{name.upper()}", "column": column,
                    "comment": f"{name}{c_dims(count)}: {comment}"})
        column += (count_dims(count, sizes) or (1,))[0]
    structs = [{"name": name, "fields": [
        {"decl": f"{C_TYPES.get(t, t)} {field}{c_dims(count)};", "comment": comment}
        for field, t, count, comment in fields]} for name, fields in LOOP_STRUCTS.items()]
    return {"structs": structs, "sil_max_delay": SIL_MAX_DELAY, "log": log, "log_cols": column,
            "stops": [{"code": f"UVAC_PLANT_{name}", "value": code, "reason": reason}
                      for name, (code, reason) in PLANT_STOPS.items()],
            "init": [{"code": f"UVAC_INIT_{field.upper()}", "value": -k, "rule": rule}
                     for k, (field, rule) in enumerate(INIT_ERRORS.items(), 1)],
            "messages": [json.dumps(m) for m in init_messages()]}
