"""Render the generated folder of a vehicle: CasADi C + jinja2 templates + manifest.

Pipeline stage `export`: VehicleSpec -> {relative path: text} (pure, in memory) -> files.
Everything is produced before anything is written, so a failure leaves no half-written folder;
each file is replaced atomically and files whose text did not change are left untouched.
"""

from __future__ import annotations

import json
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import jinja2

from .. import __version__
from ..model.functions import ModelFunction, model_functions
from ..model.parameters import theta_layout
from .casadi_backend import (CASADI_INT, PRECISIONS, REAL_SIZE, generate_c, op_count, row_major,
                             uses_work_vector, work_sizes)

TEMPLATE_DIR = Path(__file__).parent / "templates"
# template -> output path (relative to the vehicle folder); "{p}" is the precision folder
PER_PRECISION_TEMPLATES = {"vehicle.h.j2": "{p}/{prefix}.h", "vehicle.c.j2": "{p}/{prefix}.c"}
SHARED_TEMPLATES = {"Makefile.j2": "Makefile", "CMakeLists.txt.j2": "CMakeLists.txt",
                    "README.md.j2": "README.md"}


def _environment() -> jinja2.Environment:
    return jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(TEMPLATE_DIR)),
        undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True,
        keep_trailing_newline=True, autoescape=False)


@dataclass(frozen=True)
class ExportedFunction:
    model: ModelFunction
    exported: ca.Function  # row-major outputs, named <prefix>_<name>_casadi

    def context(self, prefix: str) -> dict:
        def port(p):
            return {"name": p.name, "rows": p.shape[0], "cols": p.shape[1], "unit": p.unit,
                    "description": p.description, "default": p.default,
                    "nominal_array": f"{prefix}_{p.nominal}_nominal"}
        return {"name": self.model.name, "description": self.model.description,
                "casadi_symbol": self.exported.name(),
                "inputs": [port(p) for p in self.model.inputs],
                "outputs": [port(p) for p in self.model.outputs],
                "ops": op_count(self.exported), "work": work_sizes(self.exported)}


def control_model(spec):
    """The symbolic controller of a spec with a [control] table, else None."""
    from ..control.law import ControlModel
    return ControlModel(spec) if spec.control is not None else None


def exported_functions(spec, cm=None) -> list[ExportedFunction]:
    from ..control.functions import control_functions

    layout = theta_layout(spec)
    functions = model_functions(layout, spec.name)
    if cm is not None:
        functions += control_functions(cm, spec.name)
    out = []
    for mf in functions:
        f = row_major(mf.function)
        exported = ca.Function(f"{spec.name}_{mf.name}_casadi", f.sx_in(), f.call(f.sx_in()),
                               f.name_in(), f.name_out())
        out.append(ExportedFunction(mf, exported))
    return out


def _c_literal(value: float, precision: str) -> str:
    text = repr(float(value))
    if "e" not in text and "." not in text and "inf" not in text and "nan" not in text:
        text += ".0"
    return text + ("F" if precision == "float" else "")


def control_manifest(cm) -> dict:
    """Everything an independent checker needs to re-derive the controller's outputs."""
    c, g, b = cm.spec.control, cm.gains, cm.base
    return {
        "period": c.period, "r": g.r.tolist(), "q1": g.q1, "q2": g.q2.tolist(),
        "t11": g.t11, "T12": g.T12.tolist(), "K": g.K.tolist(), "riccati_residual": g.residual,
        "omega": c.omega.tolist(), "zeta": c.zeta.tolist(),
        "adapt": list(c.adapt), "K_theta": dict(sorted(c.K_theta.items())),
        "projection": c.projection, "bounds_percent": c.bounds_percent,
        "theta_b": [{"index": k, "name": n, "group": grp, "definition": comb, "nominal": float(v),
                     "scale": float(sc), "gamma": float(gam), "lower": float(lo), "upper": float(hi)}
                    for k, (n, grp, comb, v, sc, gam, lo, hi) in enumerate(zip(
                        b.names, b.groups, b.combinations, cm.theta_b_nominal, cm.scale, cm.gamma,
                        cm.lower, cm.upper))],
        "base_rank": b.rank,
    }


def manifest(spec, ctx: list[dict], cm=None) -> dict:
    """manifest.json from the spec and the function contexts (ExportedFunction.context)."""
    layout = theta_layout(spec)
    return {
        "control": control_manifest(cm) if cm is not None else None,
        "tool": "uvac", "tool_version": __version__, "casadi_version": ca.__version__,
        "vehicle": spec.name, "prefix": spec.name, "spec_hash": spec.spec_hash(),
        "sources": list(spec.sources),
        "conventions": {"earth_frame": "NED", "body_frame": "x forward, y starboard, z down (SNAME)",
                        "units": "SI, angles in rad", "matrix_storage": "row-major"},
        "precisions": {p: {"dir": p, "real": p, "real_size": REAL_SIZE[p],
                           "library": f"build/{p}/lib{spec.name}.so"} for p in PRECISIONS},
        "casadi_int": {"type": CASADI_INT, "size": 4},
        "theta": layout.as_manifest(),
        "functions": [{"name": c["name"], "c_symbol": f"{spec.name}_{c['name']}",
                       "casadi_symbol": c["casadi_symbol"], "description": c["description"],
                       "inputs": [{"name": p["name"], "shape": [p["rows"], p["cols"]], "unit": p["unit"],
                                   "default": p["default"], "description": p["description"]}
                                  for p in c["inputs"]],
                       "outputs": [{"name": p["name"], "shape": [p["rows"], p["cols"]], "unit": p["unit"],
                                    "description": p["description"]} for p in c["outputs"]],
                       "ops": c["ops"], "work": c["work"]} for c in ctx],
    }


def render(spec, precisions: tuple[str, ...] = PRECISIONS) -> dict[str, str]:
    """All files of generated/<vehicle>/ as {relative path: text}; writes nothing."""
    cm = control_model(spec)
    functions = exported_functions(spec, cm)
    contexts = [f.context(spec.name) for f in functions]  # op counts are computed once here
    man = manifest(spec, contexts, cm)
    man["precisions"] = {p: man["precisions"][p] for p in precisions}
    env = _environment()
    prefix = spec.name
    base = {"prefix": prefix, "PREFIX": prefix.upper(), "vehicle": spec.name,
            "tool_version": __version__, "casadi_version": ca.__version__,
            "spec_hash": man["spec_hash"], "description": spec.description,
            "sources": list(spec.sources), "precisions": list(precisions),
            "functions": contexts}

    def context(precision: str) -> dict:
        literal_precision = precision if precision in PRECISIONS else "double"
        return dict(base, precision=precision, real=literal_precision,
                    real_size=REAL_SIZE.get(precision, 0),
                    theta=[dict(p, literal=_c_literal(p["nominal"], literal_precision),
                                nominal_text=f"{p['nominal']:.6g}") for p in man["theta"]],
                    theta_b=[dict(p, literal=_c_literal(p["nominal"], literal_precision),
                                  nominal_text=f"{p['nominal']:.6g}")
                             for p in (man["control"] or {}).get("theta_b", [])])

    files: dict[str, str] = {}
    for precision in precisions:
        c_text, h_text = generate_c([f.exported for f in functions], f"{prefix}_model", precision)
        ctx = context(precision)
        if not uses_work_vector(c_text):
            # SX code keeps its temporaries in locals: do not put an unused w[] on the stack
            ctx["functions"] = [dict(f, work=dict(f["work"], w=0)) for f in ctx["functions"]]
        for template, target in PER_PRECISION_TEMPLATES.items():
            files[target.format(p=precision, prefix=prefix)] = env.get_template(template).render(ctx)
        banner = env.get_template("_macros.j2").make_module(ctx).banner("CasADi CodeGenerator")
        files[f"{precision}/{prefix}_model.c"] = f"{banner}\n{c_text}"
        files[f"{precision}/{prefix}_model.h"] = f"{banner}\n{h_text}"
    shared = context(" and ".join(precisions))
    for template, target in SHARED_TEMPLATES.items():
        files[target] = env.get_template(template).render(shared)
    files["manifest.json"] = json.dumps(man, indent=2, sort_keys=True) + "\n"
    return files


def write_files(files: dict[str, str], out_dir: Path) -> list[Path]:
    """Write rendered files under out_dir atomically; returns the paths that changed."""
    out_dir = Path(out_dir)
    changed = []
    for rel, text in sorted(files.items()):
        path = out_dir / rel
        if path.is_file() and path.read_text() == text:
            continue
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
        try:
            with os.fdopen(fd, "w") as fh:
                fh.write(text)
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        changed.append(path)
    return changed
