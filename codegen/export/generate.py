"""Render the generated folder of a vehicle: CasADi C + jinja2 templates + manifest.

Pipeline stage `export`: VehicleSpec -> {relative path: text} (pure, in memory) -> files.
Everything is produced before anything is written, so a failure leaves no half-written folder;
each file is replaced atomically and files whose text did not change are left untouched.
"""

from __future__ import annotations

import json
import os
import tempfile
from dataclasses import asdict, dataclass
from pathlib import Path

import casadi as ca

from codegen import __version__
from codegen import spec as specmod
from codegen.facts import (DOF_NAMES, FLAGS, LOOP_CONFIG_DEFAULTS, QP_ITERATIONS_PER_THRUSTER,
                           QUATERNION_TOLERANCE, RANK_TOLERANCE, SAFE_OUTPUTS, ANTI_WINDUP_CODES,
                           manifest_section)
from codegen.model.functions import ModelFunction, model_functions, plant_rk4
from codegen.control.allocation import TABLE_POINTS, allocation, bisect_command
from codegen.control.authority import authority
from codegen.control.functions import control_functions
from codegen.control.law import ControlModel
from codegen.model.parameters import theta_layout
from codegen.export.check_program import banner_context, check_files
from codegen.export.firmware import firmware_files
from codegen.export.jinja_env import environment
from codegen.export.loop_interface import loop_interface
from codegen.export.casadi_backend import (CASADI_INT, PRECISIONS, REAL_SIZE, float_literal,
                                           generate_c, op_count, row_major, uses_work_vector,
                                           work_sizes)

# template -> output path (relative to the vehicle folder); "{p}" is the precision folder
PER_PRECISION_TEMPLATES = {"vehicle.h.j2": "{p}/{prefix}.h", "vehicle.c.j2": "{p}/{prefix}.c",
                           "allocation.c.j2": "{p}/{prefix}_allocation.c"}
CONTROL_TEMPLATES = {"uvac_vehicle.h.j2": "{p}/uvac_vehicle.h"}  # only with a [control] table
_LIBM = ("sqrt", "fabs", "cos", "sin", "floor", "log", "expm1", "pow")
MATH = {"double": {f: f for f in _LIBM}, "float": {f: f + "f" for f in _LIBM}}
SHARED_TEMPLATES = {"Makefile.j2": "Makefile", "CMakeLists.txt.j2": "CMakeLists.txt",
                    "README.md.j2": "README.md"}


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
    return ControlModel(spec) if spec.control is not None else None


def exported_functions(spec, cm=None) -> list[ExportedFunction]:
    attitude = spec.control.attitude if spec.control is not None else "euler"
    functions = model_functions(theta_layout(spec), spec.name, attitude)
    if cm is not None:   # the controller and the SIL's RK4 step of its plant, one call per step
        functions += control_functions(cm, spec.name)
        functions.append(plant_rk4(next(f for f in functions if f.name == "plant_dynamics"),
                                   spec.name, attitude))
    out = []
    for mf in functions:
        f = row_major(mf.function)
        # cse: common subexpressions once, across the outputs of a function
        exported = ca.Function(f"{spec.name}_{mf.name}_casadi", f.sx_in(), f.call(f.sx_in()),
                               f.name_in(), f.name_out(), {"cse": True})
        out.append(ExportedFunction(mf, exported))
    return out


def _c_literal(value: float, precision: str) -> str:
    text = repr(float(value))
    if "e" not in text and "." not in text and "inf" not in text and "nan" not in text:
        text += ".0"
    return float_literal(text) if precision == "float" else text


def _dot_terms(row, names, lit) -> str:
    """`c0 * x0 + c2 * x2 ...` over the nonzero coefficients (left to right, as a loop from 0
    would sum them: the same result bit for bit), or a zero literal."""
    text = ""
    for c, x in ((c, x) for c, x in zip(row, names) if c != 0):
        if not text:
            text = f"{lit(c)} * {x}"
        else:   # a - c x is a + (-c) x exactly
            text += f" {'-' if c < 0 else '+'} {lit(abs(c))} * {x}"
    return text or lit(0.0)


def allocation_context(spec, alloc, precision: str) -> dict:
    lit = lambda v: _c_literal(v, precision)  # noqa: E731
    cname = lambda name: "".join(ch if ch.isalnum() else "_" for ch in name)  # noqa: E731
    models = []
    for mo in {t.model.name: t.model for t in spec.thrusters}.values():   # in order of first use
        entry = {"name": mo.name, "cname": cname(mo.name), "kind": mo.kind, "n_min": lit(mo.n_min),
                 "n_max": lit(mo.n_max)}
        if mo.kind == "quadratic":
            entry.update(K=lit(mo.K), formula=f"F = {mo.K:g} |n| n")
        else:
            table = alloc.tables[mo.name]
            entry.update(F={"coefficients": [lit(c) for c in table.F.coefficients],
                            "step2": table.F.step2, "odd": table.F.odd},
                         dF={"coefficients": [lit(c) for c in table.dF.coefficients],
                             "step2": table.dF.step2, "odd": table.dF.odd},
                         table=[lit(v) for v in table.n], f_lo=lit(table.f_lo), f_hi=lit(table.f_hi),
                         inv_spacing=lit((len(table.n) - 1) / (table.f_hi - table.f_lo)),
                         slopes=[lit(v) for v in table.slope], steps=table.steps,
                         n_zero=None if table.n_zero is None else lit(table.n_zero),
                         flat=table.flat and {"power": table.flat[0], "c": lit(table.flat[1]),
                                              "root": lit(1.0 / table.flat[0]),
                                              "reach": lit(table.flat[2])},
                         bound=table.bound[precision if precision in table.bound else "double"],
                         formula="F = " + " + ".join(f"{c:g} n^{p}" for p, c in zip(mo.powers, mo.coefficients)))
        models.append(entry)
    return {"m": alloc.B.shape[1], "k": len(alloc.dofs), "square": alloc.square,
            "condition": alloc.condition, "dofs": list(alloc.dofs),
            "dof_names": [DOF_NAMES[i] for i in alloc.dofs],
            "B": [[lit(v) for v in row] for row in alloc.B],
            # the products unrolled over the nonzero entries, in the loops' order of summation
            "T_terms": [_dot_terms(row, [f"tau[{d}]" for d in alloc.dofs], lit) for row in alloc.T],
            "B_terms": [_dot_terms(row, [f"f[{j}]" for j in range(alloc.B.shape[1])], lit)
                        for row in alloc.B],
            "method": alloc.method, "epsilon": alloc.epsilon,
            "priority": [f"{w:g}" for w in alloc.priority],
            # the box QP's H and G, and K = H^-1 G (the minimiser with every thruster free)
            **{name: [[lit(v) for v in row] for row in getattr(alloc, name)] for name in "HGK"},
            "thrust_min": [lit(t.thrust_min) for t in spec.thrusters],
            "thrust_max": [lit(t.thrust_max) for t in spec.thrusters],
            "n_min": [lit(t.model.n_min) for t in spec.thrusters],
            "n_max": [lit(t.model.n_max) for t in spec.thrusters],
            "models": models,
            # per thruster, in the spec's [[thrusters]] order; the ranges for the README's table
            "thrusters": [{"name": t.name, "cname": cname(t.model.name), "index": i,
                           "tabled": t.model.kind != "quadratic", "model": t.model.name,
                           "n_range": f"[{t.model.n_min:g}, {t.model.n_max:g}]",
                           "f_range": f"[{t.thrust_min:g}, {t.thrust_max:g}]"}
                          for i, t in enumerate(spec.thrusters)]}


def allocation_manifest(spec, alloc) -> dict:
    return {
        "controlled_dofs": [DOF_NAMES[i] for i in alloc.dofs], "weights": alloc.weights.tolist(),
        "B": alloc.B.tolist(), "T": alloc.T.tolist(), "square": alloc.square,
        "condition": alloc.condition, "saturation": "direction-preserving uniform scaling",
        "method": alloc.method, "priority": alloc.priority.tolist(), "epsilon": alloc.epsilon,
        "epsilon_relative": spec.allocation_epsilon, "H": alloc.H.tolist(), "G": alloc.G.tolist(),
        "inverse": {"table_points": TABLE_POINTS,
                    "curves": {name: {"newton_steps": t.steps, "bound_N": t.bound,
                                      "measured_N": t.error}
                               for name, t in alloc.tables.items()}},
        "thrusters": [{"name": t.name, "position": t.position.tolist(),
                       "direction": t.direction.tolist(), "thrust_min": t.thrust_min,
                       "thrust_max": t.thrust_max, "model": asdict(t.model)}
                      for t in spec.thrusters],
    }


def control_manifest(cm) -> dict:
    """Everything an independent checker needs to re-derive the controller's outputs."""
    c, g, b = cm.spec.control, cm.gains, cm.base
    return {
        "period": c.period, "r": g.r.tolist(), "q1": g.q1, "q2": g.q2.tolist(),
        "t11": g.t11, "T12": g.T12.tolist(), "K": g.K.tolist(), "riccati_residual": g.residual,
        "omega": c.omega.tolist(), "zeta": c.zeta.tolist(),
        "adapt": list(c.adapt), "K_theta": dict(sorted(c.K_theta.items())),
        "projection": c.projection, "bounds_percent": c.bounds_percent, "attitude": c.attitude,
        "theta_b": [{"index": k, "name": n, "group": grp, "definition": comb, "nominal": float(v),
                     "scale": float(sc), "gamma": float(gam), "lower": float(lo), "upper": float(hi)}
                    for k, (n, grp, comb, v, sc, gam, lo, hi) in enumerate(zip(
                        b.names, b.groups, b.combinations, cm.theta_b_nominal, cm.scale, cm.gamma,
                        cm.lower, cm.upper))],
        "base_rank": b.rank,
        "P": b.P.tolist(),  # theta_b = P theta (rows: theta_b, columns: theta)
    }


def manifest(spec, ctx: list[dict], cm=None) -> dict:
    """manifest.json from the spec and the function contexts (ExportedFunction.context)."""
    layout = theta_layout(spec)
    return {
        "allocation": allocation_manifest(spec, allocation(spec)),
        "authority": authority(spec).refuse().as_manifest(),   # what the thrusters can do (uvac check)
        "control": control_manifest(cm) if cm is not None else None,
        "loop": manifest_section(),   # the embedded loop's flag bits and config defaults
        "tool": "uvac", "tool_version": __version__, "casadi_version": ca.__version__,
        "regenerate": regenerate_command(spec),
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


def regenerate_command(spec) -> str:
    """What the folder's banners tell a reader to run: the shipped name for a shipped spec, else
    the folder's own verbatim copy of its spec (a spec's name alone finds only shipped ones)."""
    if spec.path is not None and spec.name in specmod.shipped_vehicles() \
            and Path(spec.path).resolve() == specmod.resolve(spec.name).resolve():
        return f"uvac generate {spec.name}"
    return "uvac generate <this folder>/spec.toml -o <this folder>"


def _thruster_rows(spec) -> list[dict]:
    """The README's table of out.n[i], in the spec's [[thrusters]] order."""
    return [{"index": i, "name": t.name, "n_min": f"{t.model.n_min:g}",
             "n_max": f"{t.model.n_max:g}", "f_min": f"{t.thrust_min:g}",
             "f_max": f"{t.thrust_max:g}", "model": t.model.name,
             "command_min": f"{float(bisect_command(t.model, t.thrust_min)):.4g}",
             "command_max": f"{float(bisect_command(t.model, t.thrust_max)):.4g}",
             "direction": ", ".join(f"{d:.4g}" for d in t.direction)}
            for i, t in enumerate(spec.thrusters)]


def render(spec, precisions: tuple[str, ...] = PRECISIONS) -> dict[str, str]:
    """All files of generated/<vehicle>/ as {relative path: text}; writes nothing."""
    cm = control_model(spec)
    functions = exported_functions(spec, cm)
    contexts = [f.context(spec.name) for f in functions]  # op counts are computed once here
    man = manifest(spec, contexts, cm)
    man["precisions"] = {p: man["precisions"][p] for p in precisions}
    env = environment()
    prefix, c = spec.name, spec.control
    base = {**banner_context(man), "description": spec.description,
            "sources": list(spec.sources), "precisions": list(precisions),
            "functions": contexts, "has_loop": cm is not None,
            "quaternion": c is not None and c.attitude == "quaternion",
            "quaternion_tolerance": _c_literal(QUATERNION_TOLERANCE, "double"),
            "zeros_size": max(p["rows"] * p["cols"] for f in contexts for p in f["inputs"]),
            "period": c.period if c is not None else None,
            "thruster_rows": _thruster_rows(spec),
            "controlled": [DOF_NAMES[i] for i in spec.controlled_dofs],
            "uncontrolled": [d for i, d in enumerate(DOF_NAMES) if i not in spec.controlled_dofs],
            "loop": {"flags": [{"name": k, "value": f"0x{v[0]:02X}u", "meaning": v[1]}
                               for k, v in FLAGS.items()],
                     "qp_iterations_per_thruster": QP_ITERATIONS_PER_THRUSTER,
                     "rank_tolerance": _c_literal(RANK_TOLERANCE, "double"),
                     "safe_outputs": SAFE_OUTPUTS, "interface": loop_interface(man),
                     "anti_windups": ANTI_WINDUP_CODES,
                     "defaults": {k: _c_literal(v, "double")     # UVAC_R() adds the float suffix
                                  for k, v in LOOP_CONFIG_DEFAULTS.items()
                                  if isinstance(v, float)}}}
    alloc = allocation(spec)

    def context(precision: str) -> dict:
        lp = precision if precision in PRECISIONS else "double"    # the literals' precision
        lit = lambda v: _c_literal(v, lp)  # noqa: E731
        control = None if cm is None else {
            "projection": c.projection, "period_literal": lit(c.period),
            **{k: [lit(v) for v in values] for k, values in (
                ("lower", cm.lower), ("upper", cm.upper), ("omega", c.omega), ("zeta", c.zeta))}}
        nominals = lambda rows: [dict(p, literal=lit(p["nominal"]),  # noqa: E731
                                      nominal_text=f"{p['nominal']:.6g}") for p in rows]
        return dict(base, precision=precision, real=lp, control=control,
                    alloc=allocation_context(spec, alloc, lp), math=MATH[lp], zero=lit(0.0),
                    one=lit(1.0), real_size=REAL_SIZE.get(precision, 0),
                    theta=nominals(man["theta"]),
                    theta_b=nominals((man["control"] or {}).get("theta_b", [])))

    files: dict[str, str] = {}
    templates = dict(PER_PRECISION_TEMPLATES, **(CONTROL_TEMPLATES if cm is not None else {}))
    for precision in precisions:
        c_text, h_text = generate_c([f.exported for f in functions], f"{prefix}_model", precision)
        ctx = context(precision)
        if not uses_work_vector(c_text):
            # SX code keeps its temporaries in locals: do not put an unused w[] on the stack
            ctx["functions"] = [dict(f, work=dict(f["work"], w=0)) for f in ctx["functions"]]
        for template, target in templates.items():
            files[target.format(p=precision, prefix=prefix)] = env.get_template(template).render(ctx)
        banner = env.get_template("_macros.j2").make_module(ctx).banner("CasADi CodeGenerator")
        files[f"{precision}/{prefix}_model.c"] = f"{banner}\n{c_text}"
        files[f"{precision}/{prefix}_model.h"] = f"{banner}\n{h_text}"
    shared = context(" and ".join(precisions))
    for template, target in SHARED_TEMPLATES.items():
        files[target] = env.get_template(template).render(shared)
    files["manifest.json"] = json.dumps(man, indent=2, sort_keys=True) + "\n"
    # the spec itself, verbatim: the independent oracle reads its numbers from this file
    files["spec.toml"] = spec.source
    # the maker's thrust tables it names (pwm_table), at the same places relative to the copy
    for table in spec.pwm_tables:
        files.update(zip(table.files, table.texts))
    # the self-test program and the loop it needs; its data (test/vectors.h) come from the
    # oracle, which a higher layer adds (codegen.verify.generation.render_folder)
    files.update(check_files(env, man))
    if cm is not None and "float" in precisions:    # the STM32F405 firmware of the float loop
        files.update(firmware_files(env, dict(shared, pwm=list(spec.pwm),
                                              has_tables=bool(spec.pwm_tables))))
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
