"""The self-test of a generated folder (`make check`): the test program ``test/check.c``, the
copy of the embedded loop in ``runtime/``, and the layout and text of the reference vectors
``test/vectors.h`` that the program replays. The layout is defined here once, for both the
program and the data; docs/selftest.md and the header's own comment describe it.

The vectors' *numbers* come from the independent oracle, which the generator's layers must not
call: a higher layer (``codegen.verify.vectors``) computes them and hands them to
:func:`render_vectors`, as the Eigen harness's header is rendered from the oracle's numbers
(``eigen_header.py``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from codegen import __version__
from codegen.export.jinja_env import environment
from codegen.export.loop_interface import interface_sizes
from codegen.facts import RUNTIME_DIR

VECTORS_FILE = "test/vectors.h"
CHECK_FILE = "test/check.c"
# verbatim copies of the embedded loop, so that the folder checks (and builds) on its own
RUNTIME_FILES = {"runtime/uvac_loop.h": RUNTIME_DIR / "include" / "uvac_loop.h",
                 "runtime/uvac_loop.c": RUNTIME_DIR / "src" / "uvac_loop.c"}
# vec_segment fields after first/ticks: the loop config of uvac_loop.h (theta_hat0 last)
SEGMENT_INTS = ("safe_output", "adaptive", "start_at_setpoint", "diagnostics_every", "anti_windup")
SEGMENT_REALS = ("pitch_margin", "max_position", "max_linear_speed", "max_angular_speed",
                 "degraded_speed", "degraded_turn_rate")
LOOP_CHECKS = ("tau", "n", "scale")   # bound names of the loop (scale: the saturation flag)


def _ports(sizes) -> list[dict]:
    """[{name, offset, size}] of (name, size) pairs laid end to end in a row."""
    out, offset = [], 0
    for name, size in sizes:
        out.append({"name": name, "offset": offset, "size": size})
        offset += size
    return out


def function_layout(manifest: dict) -> list[dict]:
    """Per generated function: name, inputs and outputs as [{name, offset, size}], n_in, n_out."""
    out = []
    for f in manifest["functions"]:
        ins = _ports((p["name"], math.prod(p["shape"])) for p in f["inputs"])
        outs = _ports((p["name"], math.prod(p["shape"])) for p in f["outputs"])
        out.append({"name": f["name"], "inputs": ins, "outputs": outs,
                    "n_in": sum(p["size"] for p in ins), "n_out": sum(p["size"] for p in outs)})
    return out


def loop_layout(manifest: dict) -> dict | None:
    """Columns of the loop's vectors, None without a [control] table (no loop): ``pose`` numbers
    of eta and x_d (6 Euler, 7 quaternion), ``inputs`` [{name, offset, size}] of a row."""
    if not manifest.get("control"):
        return None
    sizes = interface_sizes(manifest)
    pose, m = sizes["N_POSE"], sizes["N_THRUSTERS"]
    return {"m": m, "n_b": sizes["N_THETA_B"], "pose": pose, "n_in": 2 * pose + 6, "n_out": 7 + m,
            "inputs": _ports([("eta", pose), ("nu", 6), ("x_d", pose)])}


@dataclass
class ReferenceVectors:
    """The numbers of test/vectors.h (computed by the oracle, see ``codegen.verify.vectors``).

    ``functions``: {name: (input rows, output rows)} in the layout of :func:`function_layout`,
    ``edges`` likewise (the controller's edge rows, replayed by the double build only);
    ``bounds``: {"double" | "float": {function or "loop_<check>": bound}}; ``loop_*`` are empty
    without a loop; ``segments``: dicts with first, ticks, the config fields and theta_hat0;
    ``notes``: lines for the header comment (what the samples and the ticks cover)."""

    functions: dict
    bounds: dict
    edges: dict = field(default_factory=dict)   # {name: (input rows, output rows)}, double only
    segments: list = field(default_factory=list)
    loop_inputs: list = field(default_factory=list)
    loop_outputs: list = field(default_factory=list)
    loop_flags: list = field(default_factory=list)
    notes: list = field(default_factory=list)


def c_double(x) -> str:
    """An exact C double constant: the shorter of repr() and the C99 hex form."""
    x = float(x)
    if math.isnan(x):
        return "VEC_NAN"
    if math.isinf(x):
        return "VEC_INF" if x > 0 else "-VEC_INF"
    mantissa, _, exponent = x.hex().partition("p")     # e.g. -0x1.8000000000000p+3
    hexa = f"{mantissa.rstrip('0').rstrip('.')}p{exponent}"
    return min(repr(x), hexa, key=len)     # the decimal on a tie


def _rows(rows) -> str:
    return ",\n".join("  {" + ", ".join(c_double(v) for v in row) + "}" for row in rows)


def banner_context(manifest: dict) -> dict:
    """What check.c.j2 and vectors.h.j2 share: the banner's fields, the loop, the segment fields
    (render() starts every template's context from it, and replaces functions and loop)."""
    return {"prefix": manifest["prefix"], "PREFIX": manifest["prefix"].upper(),
            "vehicle": manifest["vehicle"], "regenerate": manifest["regenerate"],
            "tool_version": __version__, "casadi_version": manifest["casadi_version"],
            "spec_hash": manifest["spec_hash"], "precision": " and ".join(manifest["precisions"]),
            "functions": [{"name": f["name"], "ops": f["ops"]} for f in manifest["functions"]],
            "loop": loop_layout(manifest),
            "segment_ints": SEGMENT_INTS, "segment_reals": SEGMENT_REALS}


def check_files(env, manifest: dict) -> dict[str, str]:
    """test/check.c and (with a loop) the runtime/ copies, as {relative path: text}."""
    ctx = dict(banner_context(manifest), layout=function_layout(manifest), vectors_file=VECTORS_FILE)
    files = {CHECK_FILE: env.get_template("check.c.j2").render(ctx)}
    if ctx["loop"]:
        for rel, source in RUNTIME_FILES.items():
            files[rel] = (f"/* {rel}: a verbatim copy of c_runtime/{source.parent.name}/"
                          f"{source.name}, written by uvac {__version__} with the generated code "
                          "(do not edit here). */\n" + source.read_text())
    return files


def render_vectors(manifest: dict, vectors: ReferenceVectors) -> str:
    """Text of test/vectors.h from the oracle's numbers, in the layout of this module."""
    functions = []
    for f in function_layout(manifest):
        ins, outs = vectors.functions[f["name"]]
        if any(len(r) != f["n_in"] for r in ins) or any(len(r) != f["n_out"] for r in outs):
            raise ValueError(f"reference vectors of {f['name']}: rows do not match the layout")
        edge_ins, edge_outs = vectors.edges.get(f["name"], ([], []))
        functions.append(dict(f, in_rows=_rows(ins), out_rows=_rows(outs), edges=len(edge_ins),
                              edge_in_rows=_rows(edge_ins), edge_out_rows=_rows(edge_outs)))
    samples = {len(v[0]) for v in vectors.functions.values()}
    if len(samples) != 1:
        raise ValueError("reference vectors: every function needs the same number of samples")
    segments = [{"head": ", ".join([str(int(s[k])) for k in ("first", "ticks", "double_only")]
                                   + [f"0x{int(s.get('failed', 0)):X}u"]
                                   + [str(int(s[k])) for k in SEGMENT_INTS]
                                   + [c_double(s[k]) for k in SEGMENT_REALS]),
                 "theta": ", ".join(c_double(v) for v in s["theta_hat0"])}
                for s in vectors.segments]
    ctx = dict(banner_context(manifest), functions_layout=functions, samples=samples.pop(),
               bounds=vectors.bounds, segments=segments,
               loop_in=_rows(vectors.loop_inputs), loop_out=_rows(vectors.loop_outputs),
               loop_flags=[f"0x{int(v):04X}u" for v in vectors.loop_flags],
               ticks=len(vectors.loop_inputs), checks=LOOP_CHECKS, notes=vectors.notes,
               c_double=c_double)
    return environment().get_template("vectors.h.j2").render(ctx)
