"""The vehicle as the oracle reads it: the spec TOML itself, and every number derived from it.

The generator's numbers (``manifest.json`` and the constants of the generated C) are checked
against these, so a bug in the generator's spec -> theta, spec -> gains or spec -> allocation
step is caught instead of reproduced. Written from the equations; it imports nothing outside
``codegen.oracle``, never casadi, and takes from a manifest only *names* (the order of theta and
theta_b), never numbers.

Conventions as in the rest of the oracle: SI units, angles in rad, body frame x forward /
y starboard / z down (SNAME), earth frame NED, added mass and damping in matrix sign (>= 0).
The spec file is assumed to have passed ``uvac check``; this reader validates only what it needs
to compute (shapes, known kinds) and raises ``ValueError`` naming the field otherwise.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from .control import _h_from, base_from_parameters, base_layout, optimal_gains, unpack_base
from .dynamics import M_RB_matrix
from .kinematics import Smtrx
from .parameters import VehicleParameters, pack_theta, unpack_theta
from .tick import min_norm_allocation, thrust

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = ["DOF_NAMES", "GROUPS", "Vehicle", "ControllerSetup", "read_vehicle", "theta_values",
           "theta_nominal", "base_map", "regressor_rank", "adaptation_setup",
           "allocation_matrices", "controller_setup"]

DOF_NAMES = ("surge", "sway", "heave", "roll", "pitch", "yaw")
GROUPS = ("mass", "damping", "restoring")   #: adaptation groups of the base parameters
_RESTORING = ("W_minus_B", "xgW_minus_xbB", "ygW_minus_ybB", "zgW_minus_zbB")


@dataclass(frozen=True)
class Vehicle:
    """Physical description read from a spec file (about the body origin CO).

    ``inertia_co`` is the tensor about CO (converted with the parallel-axis theorem when the
    file gives it about CG); ``D_L_full`` says whether the file gave a 6x6 linear damping.
    ``thrusters`` are dicts with ``name, position, direction`` (unit), ``thrust_min,
    thrust_max`` [N] and ``model`` (``kind, powers, coefficients, K, n_min, n_max``).
    ``control`` is the raw ``[control]`` table (or None).
    """

    name: str
    mass: float
    r_g: np.ndarray
    inertia_co: np.ndarray
    M_A: np.ndarray
    D_L: np.ndarray
    D_L_full: bool
    d_Q: np.ndarray
    rho: float
    g: float
    volume: float
    r_b: np.ndarray
    thrusters: tuple
    dofs: tuple
    weights: np.ndarray
    control: dict | None

    @property
    def W(self) -> float:
        """Weight m g [N]."""
        return self.mass * self.g

    @property
    def B(self) -> float:
        """Buoyancy rho g V [N]."""
        return self.rho * self.g * self.volume


# ---------------------------------------------------------------------------------------------
# Reading the file
# ---------------------------------------------------------------------------------------------

def _array(value, shape, where: str) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.shape != shape:
        raise ValueError(f"{where}: expected shape {shape}, got {arr.shape}")
    return arr


def _square(value, n: int, where: str) -> tuple[np.ndarray, bool]:
    """n numbers (a diagonal) or an n x n nested list -> (matrix, given_full)."""
    arr = np.asarray(value, dtype=float)
    if arr.shape == (n,):
        return np.diag(arr), False
    if arr.shape == (n, n):
        return arr, True
    raise ValueError(f"{where}: expected {n} numbers or an {n}x{n} matrix, got shape {arr.shape}")


def _thrust_model(name: str, t: Mapping) -> dict:
    """A thrust model: curve, command range and the thruster's dynamics (0 = ideal)."""
    kind = t.get("kind")
    n_min, n_max = (float(x) for x in t.get("n_range", (-1.0, 1.0)))
    model = {"name": name, "kind": kind, "n_min": n_min, "n_max": n_max,
             **{k: float(t.get(k, 0.0)) for k in ("time_constant", "rate_limit", "deadband")}}
    if kind == "quadratic":
        return dict(model, powers=[], coefficients=[], K=float(t["K"]))
    if kind == "polynomial":
        return dict(model, powers=[int(p) for p in t["powers"]],
                    coefficients=[float(c) for c in t["coefficients"]], K=None)
    raise ValueError(f"thrust_models.{name}.kind: unknown kind {kind!r}")


def read_vehicle(path: str | Path) -> Vehicle:
    """Read a vehicle spec TOML file with the oracle's own reader.

    Parameters
    ----------
    path : the ``.toml`` file (a shipped spec or a user's; ``generated/<vehicle>/spec.toml`` is
        a verbatim copy of the file it was generated from)
    """
    data = tomllib.loads(Path(path).read_text(encoding="utf-8"))
    rb, am, dp, rs = (data[k] for k in ("rigid_body", "added_mass", "damping", "restoring"))
    mass = float(rb["mass"])
    r_g = _array(rb["r_g"], (3,), "rigid_body.r_g")
    inertia, _ = _square(rb["inertia"], 3, "rigid_body.inertia")
    if rb["inertia_about"] == "CG":
        # parallel-axis theorem (Steiner): I_O = I_CG + m (|r_g|^2 I - r_g r_g^T)
        inertia = inertia + mass * (float(r_g @ r_g) * np.eye(3) - np.outer(r_g, r_g))
    elif rb["inertia_about"] != "CO":
        raise ValueError(f"rigid_body.inertia_about: {rb['inertia_about']!r} is not CG or CO")
    M_A, _ = _square(am["M_A"], 6, "added_mass.M_A")
    D_L, D_L_full = _square(dp["linear"], 6, "damping.linear")
    d_Q = _array(dp["quadratic"], (6,), "damping.quadratic")
    models = {k: _thrust_model(k, v) for k, v in data["thrust_models"].items()}
    thrusters = []
    for i, t in enumerate(data["thrusters"]):
        d = _array(t["direction"], (3,), f"thrusters[{i}].direction")
        model = models[t["model"]]
        thrusters.append({
            "name": t["name"], "position": _array(t["position"], (3,), f"thrusters[{i}].position"),
            "direction": d / np.linalg.norm(d), "model": model,
            "thrust_min": float(t.get("thrust_min", thrust(model, model["n_min"]))),
            "thrust_max": float(t.get("thrust_max", thrust(model, model["n_max"])))})
    alloc = data.get("allocation", {})
    dofs = tuple(sorted(DOF_NAMES.index(d) for d in alloc.get("controlled_dofs", DOF_NAMES)))
    weights = np.asarray(alloc.get("weights", [1.0] * len(thrusters)), dtype=float)
    return Vehicle(
        name=data["vehicle"]["name"], mass=mass, r_g=r_g, inertia_co=inertia, M_A=M_A, D_L=D_L,
        D_L_full=D_L_full, d_Q=d_Q, rho=float(rs["rho"]), g=float(rs["g"]),
        volume=float(rs["volume"]), r_b=_array(rs["r_b"], (3,), "restoring.r_b"),
        thrusters=tuple(thrusters), dofs=dofs, weights=weights, control=data.get("control"))


# ---------------------------------------------------------------------------------------------
# theta and the base parameters
# ---------------------------------------------------------------------------------------------

def theta_values(v: Vehicle) -> dict[str, float]:
    """Nominal value of every physical parameter name (all damping names, both forms).

    ``m``, ``m r_g``, the inertia about CO, ``MA_ij`` (i <= j), ``DL_i`` and ``DL_ij``, ``DQ_i``,
    ``W - B`` and ``r_g W - r_b B`` (Fossen's gvect coefficients).
    """
    out = {"m": v.mass}
    for k, a in enumerate("xyz"):
        out[f"m_{a}g"] = v.mass * v.r_g[k]
        out[f"{a}gW_minus_{a}bB"] = v.r_g[k] * v.W - v.r_b[k] * v.B
    for i, a in enumerate("xyz"):
        for j, b in enumerate("xyz"):
            if i <= j:
                out[f"I_{a}{b}"] = v.inertia_co[i, j]
    for i in range(6):
        out[f"DL_{i + 1}"] = v.D_L[i, i]
        out[f"DQ_{i + 1}"] = v.d_Q[i]
        for j in range(6):
            out[f"DL_{i + 1}{j + 1}"] = v.D_L[i, j]
            if i <= j:
                out[f"MA_{i + 1}{j + 1}"] = v.M_A[i, j]
    out["W_minus_B"] = v.W - v.B
    return {k: float(x) for k, x in out.items()}


def theta_nominal(v: Vehicle, names: Sequence[str]) -> np.ndarray:
    """theta in the order of ``names`` (a manifest's name list), from the spec alone."""
    values = theta_values(v)
    return pack_theta({n: values[n] for n in names}, names)


def base_map(theta_names: Sequence[str], base_names: Sequence[str]) -> np.ndarray:
    """P (n_b x n_theta) with theta_b = P theta, by decoding each unit vector of theta.

    Only M = M_RB + M_A enters the law (plus damping and restoring, copied), so column k is the
    base vector of the parameters decoded from e_k: the map is linear, and this builds it from
    the oracle's own decoding (:func:`unpack_theta`, :func:`base_from_parameters`), not from a
    regressor.
    """
    n = len(theta_names)
    P = np.zeros((len(base_names), n))
    for k in range(n):
        unit = np.zeros(n)
        unit[k] = 1.0
        P[:, k] = base_from_parameters(unpack_theta(unit, theta_names), base_names)
    return P


def regressor_rank(theta_names: Sequence[str], states: int = 40, seed: int = 7) -> int:
    """Numerical rank of the regressor over the physical theta, stacked at random states.

    Column k of the physical regressor is the law's model term h evaluated with the parameters
    decoded from e_k (h is linear in them). The rank is the number of identifiable combinations,
    i.e. the size any base set must have.
    """
    rng = np.random.default_rng(seed)
    n = len(theta_names)
    decoded = []
    for k in range(n):
        unit = np.zeros(n)
        unit[k] = 1.0
        p: VehicleParameters = unpack_theta(unit, theta_names)
        decoded.append((p.M_RB + p.M_A, p.D_L, p.d_Q, np.r_[p.W_minus_B, p.rW_minus_rB]))
    rows = []
    for _ in range(states):
        eta = np.r_[rng.normal(0, 1, 3), rng.uniform(-1.2, 1.2, 3)]
        nu, s_q, s_q_dot = (rng.normal(0, 1, 6) for _ in range(3))
        rows.append(np.column_stack([_h_from(M, D_L, d_Q, rest, eta, nu, s_q, s_q_dot, 1.0)
                                     for M, D_L, d_Q, rest in decoded]))
    s = np.linalg.svd(np.vstack(rows), compute_uv=False)
    return int(np.sum(s > 1e-9 * s[0]))


def base_group(name: str) -> str:
    """Adaptation group of a base parameter name: mass (M_ij), damping (DL_*, DQ_*), restoring."""
    if name in _RESTORING:
        return "restoring"
    if name.startswith(("DL_", "DQ_")):
        return "damping"
    if name.startswith("M_"):
        return "mass"
    raise ValueError(f"base parameter {name!r}: not an M_ij, DL_*, DQ_* or restoring name")


def _kind_ij(name: str):
    """("M" | "DL" | "DQ" | "R", i, j) of a base name, 1-based DOF digits (restoring: 0, 0)."""
    if name in _RESTORING:
        return "R", 0, 0
    kind, _, digits = name.partition("_")
    return kind, int(digits[0]), int(digits[-1])


def adaptation_setup(control: Mapping, base_names: Sequence[str], theta_b: np.ndarray,
                     weight: float):
    """Size s_i, gain Gamma_i = K_theta_i^-1 and projection bounds of every base parameter.

    Rules (README, "The controller"), written here from the text. Size: M_ii; linear damping
    max(|D_ii|, M_ii / 10 per second); quadratic max(|d_Q,i|, M_ii / 10 per metre); a coupling
    max(|X_ij|, sqrt(s_ii s_jj) / 10); W - B max(|W - B|, W / 100); a restoring moment
    max(|.|, W * 1 cm). Gamma_i = s_i^2 / K_group for adapted groups, else 0. Bounds with
    p = bounds_percent / 100: a diagonal of M, D_L, d_Q within v (1 -+ p), or [0, p s] when
    zero; any other entry v +- p |v|, or +- p s / 2 when zero; ``control.bounds`` replaces a box.

    Returns
    -------
    (scale, gamma, lower, upper) : four (n_b,) ndarrays
    """
    theta_b = np.asarray(theta_b, dtype=float)
    value = {_kind_ij(n): abs(x) for n, x in zip(base_names, theta_b)}
    mass = {i: value["M", i, i] for i in range(1, 7)}

    def diag_size(kind: str, i: int) -> float:
        return mass[i] if kind == "M" else max(value.get((kind, i, i), 0.0), 0.1 * mass[i])

    scale = np.empty_like(theta_b)
    for k, name in enumerate(base_names):
        kind, i, j = _kind_ij(name)
        x = abs(theta_b[k])
        if kind == "R":
            scale[k] = max(x, weight * 0.01)      # 1 % of W, or W times a 1 cm arm
        elif i == j:
            scale[k] = diag_size(kind, i)
        else:
            scale[k] = max(x, 0.1 * math.sqrt(diag_size(kind, i) * diag_size(kind, j)))
    adapt = control.get("adapt", list(GROUPS))
    K = control.get("K_theta", 1.0)
    K = {g: float(K) for g in GROUPS} if not isinstance(K, Mapping) else \
        {g: float(K.get(g, 1.0)) for g in GROUPS}
    groups = [base_group(n) for n in base_names]
    gamma = np.array([s * s / K[g] if g in adapt else 0.0 for s, g in zip(scale, groups)])
    p = float(control.get("bounds_percent", 50.0)) / 100.0
    lower, upper = np.empty_like(theta_b), np.empty_like(theta_b)
    for k, name in enumerate(base_names):
        kind, i, j = _kind_ij(name)
        x = theta_b[k]
        if kind != "R" and i == j:
            lower[k], upper[k] = (x * (1 - p), x * (1 + p)) if x > 0 else (0.0, p * scale[k])
        else:
            half = p * abs(x) if x else p * scale[k] / 2
            lower[k], upper[k] = x - half, x + half
    for name, (lo, hi) in control.get("bounds", {}).items():
        k = list(base_names).index(name)
        lower[k], upper[k] = float(lo), float(hi)
    return scale, gamma, lower, upper


def box_is_physical(base_names: Sequence[str], lower, upper, samples: int = 2000,
                    seed: int = 3) -> dict:
    """How physical the projection box is, by sampling it (random vertices and random interior
    points): the smallest eigenvalue of M and of (D_L + D_L^T)/2, each relative to its largest,
    and the smallest lower bound of the damping diagonals."""
    rng = np.random.default_rng(seed)
    lower, upper = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
    worst_M, worst_D = np.inf, np.inf
    for s in range(samples):
        pick = rng.integers(0, 2, lower.size).astype(bool) if s % 2 == 0 else \
            rng.uniform(0, 1, lower.size)
        theta = np.where(pick, upper, lower) if s % 2 == 0 else lower + pick * (upper - lower)
        M, D_L, d_Q, _ = unpack_base(theta, base_names)
        e = np.linalg.eigvalsh(M)
        worst_M = min(worst_M, e[0] / e[-1])
        d = np.linalg.eigvalsh(0.5 * (D_L + D_L.T))
        worst_D = min(worst_D, d[0] / max(abs(d[-1]), 1e-300))
    damping_low = [lower[k] for k, n in enumerate(base_names) if n.startswith("DQ_")
                   or (n.startswith("DL_") and (len(n) == 4 or n[3] == n[4]))]
    return {"min_eig_M": worst_M, "min_eig_D": worst_D, "min_damping": min(damping_low)}


# ---------------------------------------------------------------------------------------------
# Allocation (22)
# ---------------------------------------------------------------------------------------------

def allocation_matrices(v: Vehicle) -> tuple[np.ndarray, np.ndarray, float]:
    """(B (6 x m), T (m x k), cond(B_S)) from the thruster geometry and the weights.

    Column i of B is ``[d_i; r_i x d_i]`` (force and moment about CO of a unit thrust); column j
    of T is the minimum W-norm thrust vector giving the unit wrench of the j-th controlled DOF
    (KKT solve, not the closed-form pseudo-inverse the generator uses).
    """
    B = np.column_stack([np.r_[t["direction"], Smtrx(t["position"]) @ t["direction"]]
                         for t in v.thrusters])
    T = np.column_stack([min_norm_allocation(B, v.dofs, v.weights, unit)
                         for unit in np.eye(len(v.dofs))])
    s = np.linalg.svd(B[list(v.dofs)], compute_uv=False)
    return B, T, float(s[0] / s[-1])


# ---------------------------------------------------------------------------------------------
# The controller of the tick, everything from the spec
# ---------------------------------------------------------------------------------------------

@dataclass
class ControllerSetup:
    """Every number the tick needs, derived from the spec file (names from the manifest).

    ``names`` are the base-parameter names in the generated order; ``thrusters``, ``dofs`` and
    ``weights`` as in :class:`Vehicle`.
    """

    period: float
    names: list
    theta_b_nominal: np.ndarray
    t11: float
    T12: np.ndarray
    K: np.ndarray
    r: np.ndarray
    q1: float
    q2: np.ndarray
    omega: np.ndarray
    zeta: np.ndarray
    projection: bool
    scale: np.ndarray
    gamma: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    thrusters: list
    dofs: tuple
    weights: np.ndarray
    vehicle: Vehicle = field(repr=False, default=None)


def controller_setup(spec_path: str | Path, base_names: Sequence[str],
                     theta_names: Sequence[str] | None = None) -> ControllerSetup:
    """The oracle's controller of a spec file (it must have a ``[control]`` table).

    Parameters
    ----------
    spec_path : the vehicle spec file
    base_names : base-parameter names in the generated order (a manifest's ``theta_b`` names)
    theta_names : physical parameter names (default: the canonical order for this spec)
    """
    v = read_vehicle(spec_path)
    c = v.control
    if c is None:
        raise ValueError(f"{spec_path}: the spec has no [control] table")
    base_names = list(base_names)
    base_layout(base_names)   # the names must be ones the oracle can interpret
    if theta_names is None:
        theta_names = canonical_theta_names(v.D_L_full)
    P = base_map(theta_names, base_names)
    theta_b = P @ theta_nominal(v, theta_names)
    R = c["R"]
    r = np.asarray(R if isinstance(R, list) else [R] * 6, dtype=float)
    t11, T12, K = optimal_gains(r, float(c["q1"]), np.asarray(c["q2"], dtype=float))
    scale, gamma, lower, upper = adaptation_setup(c, base_names, theta_b, v.W)
    return ControllerSetup(
        period=float(c["period"]), names=base_names, theta_b_nominal=theta_b, t11=t11, T12=T12,
        K=K, r=r, q1=float(c["q1"]), q2=np.asarray(c["q2"], dtype=float),
        omega=np.asarray(c["omega"], dtype=float), zeta=np.asarray(c["zeta"], dtype=float),
        projection=bool(c.get("projection", False)), scale=scale, gamma=gamma, lower=lower,
        upper=upper, thrusters=[dict(t) for t in v.thrusters], dofs=v.dofs, weights=v.weights,
        vehicle=v)


def canonical_theta_names(D_L_full: bool) -> list[str]:
    """The physical parameter names in the documented order (README, "The parameter vector")."""
    return ["m", "m_xg", "m_yg", "m_zg", "I_xx", "I_xy", "I_xz", "I_yy", "I_yz", "I_zz",
            *(f"MA_{i}{j}" for i in range(1, 7) for j in range(i, 7)),
            *((f"DL_{i}{j}" for i in range(1, 7) for j in range(1, 7)) if D_L_full
              else (f"DL_{i}" for i in range(1, 7))),
            *(f"DQ_{i}" for i in range(1, 7)), "W_minus_B", "xgW_minus_xbB", "ygW_minus_ybB",
            "zgW_minus_zbB"]


def rigid_body_matrix(v: Vehicle) -> np.ndarray:
    """M_RB about CO of the vehicle (Fossen (2011) eq. (3.44))."""
    return M_RB_matrix(v.mass, v.mass * v.r_g, v.inertia_co)


def folder_setup(gen_dir: str | Path, spec_path: str | Path | None = None) -> ControllerSetup:
    """:func:`controller_setup` of a generated folder: the names from its ``manifest.json``, the
    numbers from ``spec_path`` (default: the folder's verbatim copy ``spec.toml``)."""
    import json

    gen_dir = Path(gen_dir)
    manifest = json.loads((gen_dir / "manifest.json").read_text())
    if not manifest.get("control"):
        raise ValueError(f"{gen_dir}: generated without a [control] table")
    return controller_setup(spec_path or gen_dir / "spec.toml",
                            [p["name"] for p in manifest["control"]["theta_b"]],
                            [p["name"] for p in manifest["theta"]])
