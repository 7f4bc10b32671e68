"""Specs from files and data: parse_spec() (every table, all problems at once), the shipped
vehicles, resolve() and load_spec(), and dump_toml() for specs built in memory."""

from __future__ import annotations

import copy
import json
import pathlib
import re
import sys
from importlib import resources

import numpy as np

from codegen.errors import SpecError
from codegen.spec.control_table import _parse_control
from codegen.spec.fly_table import _parse_fly, _parse_pwm
from codegen.spec.physics import _check_rank, _m_rb
from codegen.spec.readers import _check_keys, _fmt, _frozen, _hint, _is_list, _Problems, _table
from codegen.spec.schema import _KEYS, _TABLES, DEFAULT_VEHICLE
from codegen.spec.tables import (_parse_added_mass, _parse_damping, _parse_restoring,
                                     _parse_rigid_body, _parse_units, _parse_vehicle)
from codegen.spec.thrust_csv import NEUTRAL_PWM, _parse_pwm_table
from codegen.spec.thrusters import (_parse_allocation, _parse_allocation_method, _parse_thrust_model,
                                   _parse_thrusters)
from codegen.spec.types import VehicleSpec

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib


def _canonical(obj, key=None):
    """Plain data, integers of float fields as floats (powers stay integers)."""
    if isinstance(obj, dict):
        return {k: _canonical(v, k) for k, v in obj.items()}
    if _is_list(obj):
        return [_canonical(v, key) for v in obj]
    if isinstance(obj, int) and not isinstance(obj, bool) and key != "powers":
        return float(obj)
    return copy.deepcopy(obj)


def parse_spec(data: dict, path: str | pathlib.Path | None = None,
               source: str | None = None) -> VehicleSpec:
    """Validate already-parsed spec data (the TOML document, not modified) and build a
    :class:`VehicleSpec`, which keeps ``path`` (the file it came from) and ``source`` (the file's
    text; default: written from ``data``). Raises SpecError listing every problem found, one
    ``"field.path: rule (got ...)"`` each."""
    path = pathlib.Path(path) if path is not None else None
    if not isinstance(data, dict):
        raise SpecError(f"{path or 'spec'}: must be a TOML document (a table) "
                        f"(got {_fmt(data)})", path)
    p = _Problems()
    _check_keys(p, data, "", [k for k, req in _TABLES.items() if req],
                [k for k, req in _TABLES.items() if not req], noun="table")

    def top(name):          # a top-level table, its keys checked against _KEYS[name]
        return _table(p, data, name, name, name if name in _KEYS else None)

    name, sources, description = _parse_vehicle(p, top("vehicle"))
    _parse_units(p, top("units"))
    mass, r_g, I_cg, I_co, about = _parse_rigid_body(p, top("rigid_body"))
    M_A, M_A_diag = _parse_added_mass(p, top("added_mass"))
    if all(x is not None for x in (mass, r_g, I_co, M_A)):
        eig = np.linalg.eigvalsh(_m_rb(mass, r_g, I_co) + M_A)
        if eig[0] <= 1e-12 * eig[-1]:
            p.add("added_mass.M_A", f"M = M_RB + M_A must be positive definite (smallest "
                  f"eigenvalue {eig[0]:.6g}); the added mass is too negative for this body")
    D_L, D_L_diag, d_Q = _parse_damping(p, top("damping"))
    rho, g, volume, r_b = _parse_restoring(p, top("restoring"))

    models = {}
    t = top("thrust_models")
    if t is not None and not t:
        p.add("thrust_models", "must define at least one model, e.g. [thrust_models.T200]")
    tables = {}           # model name -> PwmTable, the maker's sheets (docs/thrust-tables.md)
    base = path.parent if path is not None else pathlib.Path.cwd()
    for key, mt in (t or {}).items():
        mt = _table(p, t, key, f"thrust_models.{key}")
        models[key] = None if mt is None else _parse_thrust_model(p, key, mt)
        if mt is not None and "pwm_table" in mt:
            tables[key] = _parse_pwm_table(p, key, mt["pwm_table"], base)
    thrusters, poses, pwm = [], None, []
    if "thrusters" in data:
        thrusters, poses = _parse_thrusters(p, data["thrusters"], models)
        if _is_list(data["thrusters"]):
            pwm = _parse_pwm(p, data["thrusters"])
    fly = _parse_fly(p, top("fly"))
    if "thrusters" in data and _is_list(data["thrusters"]):
        for i, (entry, tp) in enumerate(zip(data["thrusters"], pwm)):
            model = entry.get("model") if isinstance(entry, dict) else None
            if tp is not None and isinstance(model, str) and model in tables \
                    and tp.pwm_neutral != NEUTRAL_PWM:
                p.add(f"thrusters[{i}].pwm_neutral", f"must be {NEUTRAL_PWM} us, the neutral of "
                      f"the maker's tables of model {model!r} (its pwm_table; got "
                      f"{tp.pwm_neutral:g})")
    dofs, weights = _parse_allocation(p, top("allocation"), len(thrusters))
    method, priority, epsilon = _parse_allocation_method(p, top("allocation"), dofs,
                                                         len(thrusters))
    if poses is not None and dofs is not None:
        _check_rank(p, poses, dofs)
    control = _parse_control(p, top("control"), D_L_diag if D_L is not None else None)

    if p:
        raise SpecError(list(p), path)
    return VehicleSpec(
        name=name, description=description, sources=sources, path=path, mass=mass,
        r_g=_frozen(r_g), inertia_cg=_frozen(I_cg), inertia_co=_frozen(I_co), inertia_about=about,
        M_A=_frozen(M_A), M_A_diagonal=M_A_diag, D_L=_frozen(D_L), D_L_diagonal=D_L_diag,
        d_Q=_frozen(d_Q), rho=rho, g=g, volume=volume, r_b=_frozen(r_b),
        thrusters=tuple(thrusters), controlled_dofs=dofs, allocation_weights=_frozen(weights),
        data=_canonical(data), control=control, allocation_method=method,
        allocation_priority=_frozen(priority), allocation_epsilon=epsilon,
        pwm=tuple(pwm), fly=fly, pwm_tables=tuple(v for v in tables.values() if v is not None),
        source=source if source is not None else dump_toml(data))


def _vehicles_dir():
    return resources.files("codegen.spec").joinpath("vehicles")


def shipped_vehicles() -> list[str]:
    """Names of the shipped specs (``codegen/vehicles/*.toml``), sorted."""
    return sorted(r.name[:-5] for r in _vehicles_dir().iterdir() if r.name.endswith(".toml"))


def resolve(name_or_path: str | pathlib.Path) -> pathlib.Path:
    """The file of a shipped vehicle name, or an existing ``.toml`` path; SpecError if it is
    neither (with the closest shipped name, if any)."""
    s = str(name_or_path)
    shipped = shipped_vehicles()
    if s in shipped:
        return pathlib.Path(str(_vehicles_dir().joinpath(f"{s}.toml")))
    path = pathlib.Path(s).expanduser()
    if path.is_file():
        return path
    if path.is_dir():
        raise SpecError(f"{s}: is a folder; give the spec's .toml file (or a shipped vehicle "
                        "name)", path)
    if "/" in s or "\\" in s or s.endswith(".toml"):
        raise SpecError(f"{s}: no such file", path)
    raise SpecError(f"{s}: not a shipped vehicle{_hint(s, shipped)} and not an existing file; "
                    f"shipped: {', '.join(shipped)}")


def load_spec(name_or_path: str | pathlib.Path = DEFAULT_VEHICLE) -> VehicleSpec:
    """Read, parse and validate a spec given by shipped name or path (see :func:`resolve`);
    SpecError for an unreadable file, a TOML syntax error (with its line) or an invalid spec."""
    path = resolve(name_or_path)
    try:
        text = path.read_bytes().decode("utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise SpecError(f"{path}: cannot read the file ({exc})", path) from exc
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise SpecError(f"{path}: TOML syntax error: {_decode_error(exc, text)}", path) from exc
    return parse_spec(data, path, text)


def _decode_error(exc: Exception, text: str) -> str:
    """The parser's message, with the key's name when it is a key or table given twice (the
    parser names only the line)."""
    msg = str(exc)
    where = re.search(r"\(at line (\d+), column \d+\)", msg)
    if "Cannot overwrite a value" in msg and where:
        lines = text.splitlines()
        line_no = int(where.group(1))
        line = lines[line_no - 1] if 0 < line_no <= len(lines) else ""
        key = line.split("=", 1)[0].strip()
        if key:
            table = ""
            for previous in reversed(lines[:line_no - 1]):
                header = re.match(r"\s*\[\[?\s*([^\]]+?)\s*\]\]?", previous)
                if header:
                    table = header.group(1) + "."
                    break
            return f"key '{table}{key}' is given twice (line {line_no})"
    twice = re.match(r"Cannot declare \((.*)\) twice", msg)
    if twice and where:
        names = ".".join(n.strip().strip("'\"") for n in twice.group(1).split(",") if n.strip())
        return f"table [{names}] is declared twice (line {where.group(1)})"
    return msg


_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+\Z")


def dump_toml(data: dict) -> str:
    """A spec as TOML text (for specs built in memory): tables, ``[thrust_models.X]`` and
    ``[[thrusters]]``; ``tomllib.loads(dump_toml(d)) == d`` for every valid spec."""
    def key(k):
        return k if _BARE_KEY.match(k) else json.dumps(k)

    def value(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, int):
            return repr(int(v))
        if isinstance(v, float):   # a numpy float's repr is not TOML
            return repr(float(v))
        if isinstance(v, str):
            return json.dumps(v, ensure_ascii=False)
        if isinstance(v, dict):
            return "{ " + ", ".join(f"{key(k)} = {value(x)}" for k, x in v.items()) + " }"
        return "[" + ", ".join(value(x) for x in v) + "]"

    def body(t):
        return [f"{key(k)} = {value(v)}" for k, v in t.items()]

    lines = []
    for name, t in data.items():
        if _is_list(t):
            for entry in t:
                lines += ["", f"[[{key(name)}]]", *body(entry)]
        elif t and all(isinstance(v, dict) for v in t.values()) and name == "thrust_models":
            for sub, entry in t.items():
                lines += ["", f"[{key(name)}.{key(sub)}]", *body(entry)]
        else:
            lines += ["", f"[{key(name)}]", *body(t)]
    return "\n".join(lines).lstrip("\n") + "\n"
