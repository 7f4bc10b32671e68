"""Vehicle spec: a TOML file -> a validated, immutable :class:`VehicleSpec`.

The spec is the single description of a vehicle (rigid body, added mass, damping, restoring,
thrusters, allocation). Conventions (DESIGN.md section 3): SI units, angles in rad, body frame
x forward / y starboard / z down (SNAME), earth frame NED, added mass and damping in *matrix*
sign (``M_A = -[X_udot ...] >= 0``, ``D_L = -[X_u ...] >= 0``).

Validation collects every problem before raising one :class:`SpecError`; each problem names the
field and the rule, says what was expected and what was found, and suggests a fix where one is
obvious. Validation is pure: it reads, it never writes.
"""

from __future__ import annotations

import copy
import difflib
import hashlib
import json
import math
import pathlib
import re
import sys
import textwrap
from dataclasses import dataclass
from importlib import resources

import numpy as np

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

DOF_NAMES = ("surge", "sway", "heave", "roll", "pitch", "yaw")
DEFAULT_VEHICLE = "bluerov2_heavy"
SI_UNITS = {"length": "m", "mass": "kg", "time": "s", "angle": "rad", "force": "N",
            "body_frame": "x forward, y starboard, z down (SNAME)", "earth_frame": "NED"}
THRUST_KINDS = ("polynomial", "quadratic")

# Top-level tables, name -> required. To add a table (e.g. [control] with controller weights):
# register it here, add a key schema to _KEYS, write a _parse_<table>() below, call it from
# parse_spec() and add its fields to VehicleSpec. Unregistered tables are reported as errors.
_TABLES = {"vehicle": True, "units": True, "rigid_body": True, "added_mass": True,
           "damping": True, "restoring": True, "thrust_models": True, "thrusters": True,
           "allocation": False, "control": False}
# Optional keys of every thrust model: the command range and the thruster's dynamics (SIL plant)
_DYNAMICS_KEYS = ("n_range", "time_constant", "rate_limit", "deadband")
# Keys of each table: (required, optional).
_KEYS = {
    "vehicle": (("name", "sources"), ("description",)),
    "units": (tuple(SI_UNITS), ()),
    "rigid_body": (("mass", "r_g", "inertia", "inertia_about"), ()),
    "added_mass": (("M_A",), ()),
    "damping": (("linear", "quadratic"), ()),
    "restoring": (("rho", "g", "volume", "r_b"), ()),
    "polynomial": (("kind", "powers", "coefficients"), _DYNAMICS_KEYS),
    "quadratic": (("kind", "K"), _DYNAMICS_KEYS),
    "thrusters": (("name", "position", "direction", "model"), ("thrust_min", "thrust_max")),
    "allocation": ((), ("controlled_dofs", "weights")),
    "control": (("period", "R", "q1", "q2", "omega", "zeta"),
                ("adapt", "K_theta", "projection", "bounds_percent", "bounds")),
}
ADAPT_GROUPS = ("mass", "damping", "restoring")   # groups of the base parameter set

_C_NAME = re.compile(r"[a-z][a-z0-9_]*\Z")        # vehicle name: prefix of every C symbol
_THRUSTER_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]*\Z")
_SYM_RTOL = 1e-9      # symmetry, relative to the largest |entry|
_PSD_RTOL = 1e-9      # smallest eigenvalue >= -_PSD_RTOL * largest |eigenvalue|
_TRIANGLE_RTOL = 1e-9
_UNIT_TOL = 1e-6      # | |d| - 1 | of a thruster direction
_RANK_RTOL = 1e-9     # singular values below _RANK_RTOL * sigma_max count as zero
_MAX_MAGNITUDE = 1e12  # |any number| in a spec
_GRID = 10001         # points on n_range where a thrust curve's derivative is checked


class SpecError(ValueError):
    """An invalid vehicle spec. ``problems`` holds one ``"field.path: rule (got ...)"`` per problem.

    ``str(err)`` lists all problems, one per line; ``path`` is the file, if any.
    """

    def __init__(self, problems: list[str] | str, path: pathlib.Path | None = None):
        self.problems = [problems] if isinstance(problems, str) else list(problems)
        self.path = path
        super().__init__("\n".join(self.problems))


@dataclass(frozen=True)
class ThrustModel:
    """Static thrust curve F(n) [N] of a normalised command n in [n_min, n_max] within [-1, 1].

    ``kind = "polynomial"``: :math:`F(n) = \\sum_k c_k n^{p_k}`; ``kind = "quadratic"``:
    :math:`F(n) = K |n| n`. Validated strictly increasing on [n_min, n_max] with F(0) = 0.
    ``time_constant``, ``rate_limit`` and ``deadband`` describe the thruster's dynamics for the
    SIL plant (the controller does not model them).
    """

    name: str
    kind: str
    powers: tuple[int, ...]
    coefficients: tuple[float, ...]
    K: float | None
    n_min: float = -1.0
    n_max: float = 1.0
    time_constant: float = 0.0   # s, first-order lag of the thrust (0: instantaneous)
    rate_limit: float = 0.0      # N/s, largest |dF/dt| (0: none)
    deadband: float = 0.0        # |n| below this gives no thrust

    def thrust(self, n: float | np.ndarray) -> float | np.ndarray:
        """Thrust F(n) in N for the command n (scalar in, float out; array in, array out)."""
        x = np.asarray(n, dtype=float)
        if self.kind == "quadratic":
            f = self.K * np.abs(x) * x
        else:
            f = sum((c * x**p for p, c in zip(self.powers, self.coefficients)), np.zeros_like(x))
        return float(f) if np.ndim(n) == 0 else f

    def derivative(self, n: float | np.ndarray) -> float | np.ndarray:
        """dF/dn in N per unit command."""
        x = np.asarray(n, dtype=float)
        if self.kind == "quadratic":
            d = 2.0 * self.K * np.abs(x)
        else:
            d = sum((c * p * x**(p - 1) for p, c in zip(self.powers, self.coefficients) if p),
                    np.zeros_like(x))
        return float(d) if np.ndim(n) == 0 else d

    @property
    def thrust_range(self) -> tuple[float, float]:
        """(F(n_min), F(n_max)) in N: the most negative and most positive thrust."""
        return self.thrust(self.n_min), self.thrust(self.n_max)


@dataclass(frozen=True, eq=False)
class Thruster:
    """A thruster: position r [m] and unit direction d of positive thrust, body frame."""

    name: str
    position: np.ndarray
    direction: np.ndarray
    model: ThrustModel
    thrust_min: float
    thrust_max: float


@dataclass(frozen=True, eq=False)
class ControlSpec:
    """Controller settings of the paper's optimal/adaptive law (the ``[control]`` table).

    ``r`` is the diagonal of R (weight on the control u), ``q1`` the scalar of Q1 = q1 I (weight
    on the velocity error), ``q2`` the diagonal of Q2 (weight on the position error), ``omega``
    [rad/s] and ``zeta`` the per-DOF reference model (9), ``period`` [s] the controller period.
    ``K_theta`` maps each adapted group to its adaptation gain (26)-(27); ``projection`` keeps
    the estimates within +-``bounds_percent`` % of nominal.
    """

    period: float
    r: np.ndarray
    q1: float
    q2: np.ndarray
    omega: np.ndarray
    zeta: np.ndarray
    adapt: tuple[str, ...]
    K_theta: dict
    projection: bool
    bounds_percent: float
    bounds: dict = None     # base-parameter name -> (min, max), overriding bounds_percent


def base_parameter_names(D_L_diagonal: bool) -> tuple[str, ...]:
    """Names of the base parameters (theta_b): entries of M = M_RB + M_A, damping, restoring."""
    dl = ([f"DL_{i}" for i in range(1, 7)] if D_L_diagonal
          else [f"DL_{i}{j}" for i in range(1, 7) for j in range(1, 7)])
    return (*(f"M_{i}{j}" for i in range(1, 7) for j in range(i, 7)), *dl,
            *(f"DQ_{i}" for i in range(1, 7)),
            "W_minus_B", "xgW_minus_xbB", "ygW_minus_ybB", "zgW_minus_zbB")


@dataclass(frozen=True, eq=False)
class VehicleSpec:
    """A validated vehicle. Arrays are read-only; matrices are about the body origin CO.

    ``M_A_diagonal`` / ``D_L_diagonal`` say how the matrix was declared (6 numbers = diagonal),
    not whether a full matrix happens to have zero off-diagonals. ``data`` is the parsed TOML as
    plain data with integers of float fields written as floats, so ``13`` and ``13.0`` hash alike.
    """

    name: str
    description: str
    sources: tuple[str, ...]
    path: pathlib.Path | None
    mass: float
    r_g: np.ndarray
    inertia_cg: np.ndarray
    inertia_co: np.ndarray
    inertia_about: str
    M_A: np.ndarray
    M_A_diagonal: bool
    D_L: np.ndarray
    D_L_diagonal: bool
    d_Q: np.ndarray
    rho: float
    g: float
    volume: float
    r_b: np.ndarray
    thrusters: tuple[Thruster, ...]
    controlled_dofs: tuple[int, ...]
    allocation_weights: np.ndarray
    data: dict
    control: ControlSpec | None = None
    source: str | None = None   # the file's text, copied verbatim into generated/<vehicle>/spec.toml

    @property
    def W(self) -> float:
        """Weight m g [N]."""
        return self.mass * self.g

    @property
    def B(self) -> float:
        """Buoyancy rho g V [N]."""
        return self.rho * self.g * self.volume

    @property
    def M_RB(self) -> np.ndarray:
        """Rigid-body mass matrix about CO, :math:`[[m I, -m S(r_g)], [m S(r_g), I_O]]`.

        Fossen (2011), eq. (3.44); symmetric positive definite.
        """
        return _m_rb(self.mass, self.r_g, self.inertia_co)

    @property
    def M(self) -> np.ndarray:
        """Total mass matrix M = M_RB + M_A (6x6, symmetric positive definite)."""
        return self.M_RB + self.M_A

    @property
    def B_alloc(self) -> np.ndarray:
        """Thrust configuration matrix (6 x m): column i is :math:`[d_i; r_i \\times d_i]` (22)."""
        return _b_alloc([t.position for t in self.thrusters], [t.direction for t in self.thrusters])

    def spec_hash(self) -> str:
        """SHA-256 hex digest of the canonical ``data`` (sorted-key JSON): stable across runs."""
        text = json.dumps(self.data, sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode("utf-8")).hexdigest()


# --------------------------------------------------------------------------------------------
# Small pure helpers


def _skew(r) -> np.ndarray:
    """S(r) with S(r) a = r x a (Fossen's Smtrx)."""
    x, y, z = r
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def _m_rb(m, r_g, inertia_co) -> np.ndarray:
    S = _skew(r_g)
    return np.block([[m * np.eye(3), -m * S], [m * S, inertia_co]])


def _b_alloc(positions, directions) -> np.ndarray:
    cols = [np.concatenate([d, np.cross(r, d)]) for r, d in zip(positions, directions)]
    return np.array(cols).T.reshape(6, len(cols))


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
    if isinstance(v, (str, list, tuple)):
        s = json.dumps(v, default=str)
    else:
        s = repr(v)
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


# --------------------------------------------------------------------------------------------
# Readers: each reports its own problems and returns None when the value is unusable, so that
# checks depending on it are skipped (one mistake -> one problem).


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


def _psd_ok(A) -> tuple[bool, float]:
    eig = np.linalg.eigvalsh(0.5 * (A + A.T))
    return bool(eig[0] >= -_PSD_RTOL * np.max(np.abs(eig))), float(eig[0])


# --------------------------------------------------------------------------------------------
# Table parsers


def _parse_vehicle(p, t):
    name, sources, description = None, None, ""
    if t is None:
        return name, sources, description
    if "name" in t:
        v = t["name"]
        if not isinstance(v, str) or not _C_NAME.match(v):
            fix = re.sub(r"[^a-z0-9_]", "_", v.lower()) if isinstance(v, str) else ""
            fix = f"; try {fix!r}" if _C_NAME.match(fix) else ""
            p.add("vehicle.name", "must be a lower-case C identifier [a-z][a-z0-9_]* (it prefixes "
                                  f"every generated C symbol) (got {_fmt(v)}){fix}")
        else:
            name = v
    if "sources" in t:
        v = t["sources"]
        if not _is_list(v) or not v or not all(isinstance(s, str) and s.strip() for s in v):
            p.add("vehicle.sources", "must be a list of at least one non-empty citation string "
                                     f"(got {_fmt(v)})")
        else:
            sources = tuple(v)
    if "description" in t:
        if isinstance(t["description"], str):
            description = t["description"]
        else:
            p.add("vehicle.description", f"must be a string (got {_fmt(t['description'])})")
    return name, sources, description


def _parse_units(p, t):
    for key, si in SI_UNITS.items():
        if t is not None and key in t and t[key] != si:
            p.add(f"units.{key}", f"must be {json.dumps(si)}: uvac works in SI units and these "
                                  f"frames; convert the file (got {_fmt(t[key])})")


def _parse_rigid_body(p, t):
    """-> (mass, r_g, I_CG, I_CO, about); entries None where invalid."""
    mass = _get_number(p, t, "mass", "rigid_body.mass", positive=True)
    r_g = _get_vector(p, t, "r_g", "rigid_body.r_g", 3, " [x, y, z] in m")
    inertia, _ = _square(p, t, "inertia", "rigid_body.inertia", 3)
    about = None
    if t is not None and "inertia_about" in t:
        v = t["inertia_about"]
        if v in ("CG", "CO"):
            about = v
        else:
            p.add("rigid_body.inertia_about", 'must be one of "CG", "CO" (the point the tensor '
                  f"is about) (got {_fmt(v)}){_hint(v, ('CG', 'CO'))}")
    I_cg = I_co = None
    if inertia is None or not _symmetric(p, inertia, "rigid_body.inertia") or about is None:
        return mass, r_g, I_cg, I_co, about
    if about == "CG":
        I_cg = inertia
    elif mass is not None and r_g is not None:
        I_cg = inertia + mass * _skew(r_g) @ _skew(r_g)    # I_CG = I_O + m S(r_g)^2
    if I_cg is None:
        return mass, r_g, I_cg, I_co, about
    what = "inertia about CG" + (" (converted from the tensor about CO)" if about == "CO" else "")
    eig = np.linalg.eigvalsh(I_cg)
    if eig[0] <= 0:
        p.add("rigid_body.inertia", f"{what} must be positive definite (got principal moments "
                                    f"{np.round(eig, 6).tolist()})")
        return mass, r_g, None, None, about
    if eig[0] + eig[1] < eig[2] * (1 - _TRIANGLE_RTOL):
        p.add("rigid_body.inertia", f"{what}: principal moments {np.round(eig, 6).tolist()} "
              f"violate the triangle inequality I1 + I2 >= I3 ({eig[0]:.6g} + {eig[1]:.6g} < "
              f"{eig[2]:.6g}); no rigid body has this inertia")
        return mass, r_g, None, None, about
    if mass is not None and r_g is not None:
        I_co = I_cg - mass * _skew(r_g) @ _skew(r_g)        # parallel-axis theorem
    return mass, r_g, I_cg, I_co, about


def _parse_added_mass(p, t):
    M_A, diagonal = _square(p, t, "M_A", "added_mass.M_A", 6)
    if M_A is None or not _symmetric(p, M_A, "added_mass.M_A"):
        return None, diagonal
    ok, low = _psd_ok(M_A)
    if not ok:
        p.add("added_mass.M_A", "must be positive semi-definite in matrix sign, M_A = -[X_udot "
              f"...] (smallest eigenvalue {low:.6g}); flip the sign of hydrodynamic derivatives")
        return None, diagonal
    return M_A, diagonal


def _parse_damping(p, t):
    D_L, diagonal = _square(p, t, "linear", "damping.linear", 6)
    if D_L is not None:
        neg = [f"{DOF_NAMES[i]} {D_L[i, i]}" for i in range(6) if D_L[i, i] < 0]
        if neg:
            p.add("damping.linear", f"diagonal must be >= 0 in matrix sign, D_L = -[X_u ...] (got "
                                    f"{', '.join(neg)}); flip the sign of hydrodynamic derivatives")
            D_L = None
        elif not diagonal and not _psd_ok(D_L)[0]:
            p.add("damping.linear", "symmetric part (D_L + D_L^T)/2 must be positive "
                  f"semi-definite so damping dissipates energy (smallest eigenvalue "
                  f"{_psd_ok(D_L)[1]:.6g})")
            D_L = None
    d_Q = _get_vector(p, t, "quadratic", "damping.quadratic", 6, " (diagonal d_Q)")
    if d_Q is not None and np.any(d_Q < 0):
        neg = [f"{DOF_NAMES[i]} {d_Q[i]}" for i in range(6) if d_Q[i] < 0]
        p.add("damping.quadratic", f"must be >= 0 in matrix sign, d_Q = -[X_u|u| ...] (got "
                                   f"{', '.join(neg)}); flip the sign of hydrodynamic derivatives")
        d_Q = None
    return D_L, diagonal, d_Q


def _parse_restoring(p, t):
    return (_get_number(p, t, "rho", "restoring.rho", positive=True),
            _get_number(p, t, "g", "restoring.g", positive=True),
            _get_number(p, t, "volume", "restoring.volume", positive=True),
            _get_vector(p, t, "r_b", "restoring.r_b", 3, " [x, y, z] in m"))


def _parse_thrust_model(p, name, t, where):
    kind = t.get("kind")
    if kind not in THRUST_KINDS:
        if "kind" in t:
            p.add(f"{where}.kind", f'must be one of "polynomial", "quadratic" (got {_fmt(kind)})'
                                   f"{_hint(str(kind), THRUST_KINDS)}")
        _check_keys(p, t, where, ("kind",), ("powers", "coefficients", "K", *_DYNAMICS_KEYS))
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
                p.add(f"{w}.direction", f"must be a unit vector (got |d| = 0 for {label})")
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


def _parse_bounds(p, v, where, D_L_diagonal):
    """control.bounds = { M_11 = [min, max], ... } over base-parameter names."""
    if not isinstance(v, dict):
        p.add(where, f"must be a table of base parameter = [min, max] (got {_fmt(v)})")
        return None
    names = base_parameter_names(True if D_L_diagonal is None else D_L_diagonal)
    out = {}
    for key, pair in v.items():
        w = f"{where}.{key}"
        if key not in names:
            p.add(w, f"unknown base parameter{_hint(key, names)}; valid: M_ij (i <= j), DL_*, "
                  "DQ_i, W_minus_B, xgW_minus_xbB, ygW_minus_ybB, zgW_minus_zbB")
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


def _parse_control(p, t, D_L_diagonal=None):
    """The [control] table: weights of (13), reference model (9), adaptation (26)-(27)."""
    if t is None:
        return None
    w = "control"
    period = _get_number(p, t, "period", f"{w}.period", positive=True)
    r = None
    if "R" in t:
        v = t["R"]
        if _is_list(v):
            r = _vector(p, v, f"{w}.R", 6, " (the diagonal of R) or one number (R = r1 I)")
        else:
            r1 = _number(p, v, f"{w}.R", positive=True)
            r = None if r1 is None else np.full(6, r1)
        if r is not None and np.any(r <= 0):
            p.add(f"{w}.R", f"must be positive definite: every entry > 0 (got {r.tolist()})")
            r = None
        elif r is not None and np.ptp(r) > 0:
            p.add(f"{w}.R", "with T11 = t11*I and scalar q1, (13) has a solution only for "
                  f"R = r1*I: give one number (got distinct entries {r.tolist()})")
            r = None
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
    adapt = ADAPT_GROUPS
    if "adapt" in t:
        v = t["adapt"]
        if not _is_list(v) or any(x not in ADAPT_GROUPS for x in v) or len(set(v)) != len(v):
            p.add(f"{w}.adapt", f"must be a list of distinct groups from {list(ADAPT_GROUPS)} "
                  f"(got {_fmt(v)})")
            adapt = None
        else:
            adapt = tuple(x for x in ADAPT_GROUPS if x in v)
    gains = {g: 1.0 for g in ADAPT_GROUPS}
    if "K_theta" in t:
        v = t["K_theta"]
        if isinstance(v, dict):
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
        else:
            k = _number(p, v, f"{w}.K_theta", positive=True)
            gains = None if k is None else {g: k for g in ADAPT_GROUPS}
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
    bounds = {}
    if "bounds" in t:
        bounds = _parse_bounds(p, t["bounds"], f"{w}.bounds", D_L_diagonal)
    values = (period, r, q1, *vectors.values(), adapt, gains, projection, percent, bounds)
    if any(x is None for x in values):
        return None
    return ControlSpec(period=period, r=_frozen(r), q1=q1, q2=_frozen(vectors["q2"]),
                       omega=_frozen(vectors["omega"]), zeta=_frozen(vectors["zeta"]),
                       adapt=adapt, K_theta=dict(gains), projection=projection,
                       bounds_percent=percent, bounds=dict(bounds))


def _check_rank(p, poses, dofs):
    """B_alloc restricted to the controlled rows must have full row rank."""
    B = _b_alloc([r for r, _ in poses], [d for _, d in poses])[list(dofs)]
    U, s, _ = np.linalg.svd(B)
    rank = int(np.sum(s > _RANK_RTOL * s[0])) if s.size and s[0] > 0 else 0
    if rank == len(dofs):
        return
    null = U[:, rank:]                       # DOF combinations no thrust vector can produce
    weight = np.linalg.norm(null, axis=1)    # how much of each DOF lies in that space
    lost = [DOF_NAMES[dofs[i]] for i in np.flatnonzero(weight > 0.1)]
    names = ", ".join(DOF_NAMES[i] for i in dofs)
    fix = (f"remove '{lost[0]}'" if len(lost) == 1 else f"remove {len(dofs) - rank} of them")
    p.add("allocation.controlled_dofs",
          f"the thrusters cannot actuate the controlled DOFs independently: rank of B_alloc over "
          f"[{names}] is {rank} < {len(dofs)}; not independently reachable: {', '.join(lost)}; "
          f"{fix} from controlled_dofs or change the thruster layout")


def _canonical(obj, key=None):
    """Plain data, integers of float fields as floats (powers stay integers)."""
    if isinstance(obj, dict):
        return {k: _canonical(v, k) for k, v in obj.items()}
    if _is_list(obj):
        return [_canonical(v, key) for v in obj]
    if isinstance(obj, int) and not isinstance(obj, bool) and key != "powers":
        return float(obj)
    return copy.deepcopy(obj)


# --------------------------------------------------------------------------------------------
# Public API


def parse_spec(data: dict, path: str | pathlib.Path | None = None,
               source: str | None = None) -> VehicleSpec:
    """Validate already-parsed spec data and build a :class:`VehicleSpec`.

    Parameters
    ----------
    data : dict
        The parsed TOML document (not modified).
    path : str or pathlib.Path, optional
        The file it came from, kept as ``VehicleSpec.path``.
    source : str, optional
        The file's text, kept as ``VehicleSpec.source`` (default: written from ``data``).

    Returns
    -------
    VehicleSpec

    Raises
    ------
    SpecError
        Listing every problem found, one ``"field.path: rule (got ...)"`` each.
    """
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
    for key, mt in (t or {}).items():
        mt = _table(p, t, key, f"thrust_models.{key}")
        models[key] = None if mt is None else _parse_thrust_model(p, key, mt,
                                                                  f"thrust_models.{key}")
    thrusters, poses = [], None
    if "thrusters" in data:
        thrusters, poses = _parse_thrusters(p, data["thrusters"], models)
    dofs, weights = _parse_allocation(p, top("allocation"), len(thrusters))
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
        data=_canonical(data), control=control,
        source=source if source is not None else dump_toml(data))


def _vehicles_dir():
    return resources.files("codegen").joinpath("vehicles")


def shipped_vehicles() -> list[str]:
    """Names of the shipped specs (``codegen/vehicles/*.toml``), sorted."""
    return sorted(r.name[:-5] for r in _vehicles_dir().iterdir() if r.name.endswith(".toml"))


def resolve(name_or_path: str | pathlib.Path) -> pathlib.Path:
    """The file of a shipped vehicle name, or an existing ``.toml`` path.

    Raises
    ------
    SpecError
        If it is neither (with the closest shipped name, if any).
    """
    s = str(name_or_path)
    shipped = shipped_vehicles()
    if s in shipped:
        return pathlib.Path(str(_vehicles_dir().joinpath(f"{s}.toml")))
    path = pathlib.Path(s).expanduser()
    if path.is_file():
        return path
    if "/" in s or "\\" in s or s.endswith(".toml"):
        raise SpecError(f"{s}: no such file", path)
    raise SpecError(f"{s}: not a shipped vehicle{_hint(s, shipped)} and not an existing file; "
                    f"shipped: {', '.join(shipped)}")


def load_spec(name_or_path: str | pathlib.Path = DEFAULT_VEHICLE) -> VehicleSpec:
    """Read, parse and validate a spec given by shipped name or path (see :func:`resolve`).

    Raises
    ------
    SpecError
        For an unreadable file, a TOML syntax error (with its line) or an invalid spec.
    """
    path = resolve(name_or_path)
    try:
        text = path.read_bytes().decode("utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise SpecError(f"{path}: cannot read the file ({exc})", path) from exc
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise SpecError(f"{path}: TOML syntax error: {exc}", path) from exc
    return parse_spec(data, path, text)


_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+\Z")


def dump_toml(data: dict) -> str:
    """A spec as TOML text (for specs built in memory): tables, ``[thrust_models.X]`` and
    ``[[thrusters]]``; ``tomllib.loads(dump_toml(d)) == d`` for every valid spec."""
    def key(k):
        return k if _BARE_KEY.match(k) else json.dumps(k)

    def value(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, (int, float)):
            return repr(v)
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


def summary(spec: VehicleSpec) -> str:
    """A one-screen human summary of a validated spec (for ``uvac check``)."""
    def v3(v):
        return "[" + ", ".join(f"{x:+.4f}" for x in v) + "]"

    def v6(v):
        return "[" + ", ".join(f"{x:.4g}" for x in v) + "]"

    W, B = spec.W, spec.B
    trim = "sinks" if W > B else "floats" if W < B else "neutral"
    form = {True: "diagonal", False: "full"}
    sources = [line for s in spec.sources for line in textwrap.wrap(s, 88)]
    lines = [f"vehicle    {spec.name}: {spec.description}",
             f"file       {spec.path if spec.path else '(in memory)'}",
             *[f"{'sources' if i == 0 else '':<10} {s}" for i, s in enumerate(sources)],
             "units      SI (m, kg, s, rad, N); body x forward, y starboard, z down (SNAME); "
             "earth NED",
             f"mass       {spec.mass:.4g} kg   W = {W:.2f} N   B = {B:.2f} N   "
             f"W - B = {W - B:+.2f} N ({trim})",
             f"r_g        {v3(spec.r_g)} m   r_b {v3(spec.r_b)} m",
             f"I_CG diag  {v6(np.diag(spec.inertia_cg))} kg m^2"
             + ("" if spec.inertia_about == "CG" else " (given about CO)"),
             f"M diag     {v6(np.diag(spec.M))}  (M_RB + M_A about CO; M_A "
             f"{form[spec.M_A_diagonal]})",
             f"D_L diag   {v6(np.diag(spec.D_L))}  ({form[spec.D_L_diagonal]})",
             f"d_Q        {v6(spec.d_Q)}",
             f"thrusters  {len(spec.thrusters)}",
             f"  {'name':<6} {'position [m]':<28} {'direction':<28} {'min [N]':>8} "
             f"{'max [N]':>8}  model"]
    for t in spec.thrusters:
        lines.append(f"  {t.name:<6} {v3(t.position):<28} {v3(t.direction):<28} "
                     f"{t.thrust_min:8.2f} {t.thrust_max:8.2f}  {t.model.name} ({t.model.kind})")
    s = np.linalg.svd(spec.B_alloc[list(spec.controlled_dofs)], compute_uv=False)
    rank = int(np.sum(s > _RANK_RTOL * s[0]))
    cond = s[0] / s[-1] if s[-1] > 0 else math.inf
    lines += [f"allocation controlled {', '.join(DOF_NAMES[i] for i in spec.controlled_dofs)}; "
              f"rank {rank} of {len(spec.controlled_dofs)}; condition number {cond:.3g}",
              f"spec hash  {spec.spec_hash()}"]
    return "\n".join(lines)
