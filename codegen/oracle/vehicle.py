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

import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from .allocation import min_norm_allocation, thrust
from .base import BIAS_NAMES, base_from_parameters
from .kinematics import DOF_NAMES, Smtrx
from .attitude import EULER
from .law import _h_from
from .parameters import M_RB_matrix, VehicleParameters, pack_theta, unpack_theta

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = ["GROUPS", "Vehicle", "read_vehicle", "theta_values", "theta_nominal", "base_map",
           "regressor_rank", "base_group", "allocation_matrices", "rigid_body_matrix"]

GROUPS = ("mass", "damping", "restoring", "bias")   #: adaptation groups of the base parameters
DEFAULT_ADAPT = ("mass", "damping", "restoring")    #: adapted when the spec does not say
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
    method: str = "scale"          # allocation.method: "scale" | "constrained"
    priority: np.ndarray = None    # allocation.priority: W_tau per DOF (6, SNAME order)
    epsilon: float = 1e-3          # allocation.epsilon (relative; docs/spec.md's default)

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
    priority = np.ones(6)
    for dof, w in alloc.get("priority", {}).items():
        priority[DOF_NAMES.index(dof)] = float(w)
    return Vehicle(
        name=data["vehicle"]["name"], mass=mass, r_g=r_g, inertia_co=inertia, M_A=M_A, D_L=D_L,
        D_L_full=D_L_full, d_Q=d_Q, rho=float(rs["rho"]), g=float(rs["g"]),
        volume=float(rs["volume"]), r_b=_array(rs["r_b"], (3,), "restoring.r_b"),
        thrusters=tuple(thrusters), dofs=dofs, weights=weights, control=data.get("control"),
        method=str(alloc.get("method", "scale")), priority=priority,
        epsilon=float(alloc.get("epsilon", 1e-3)))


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
        st = {"s_q": s_q, "s_q_dot": s_q_dot}
        rows.append(np.column_stack([_h_from(M, D_L, d_Q, rest, eta, nu, st, 1.0, EULER)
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
    if name in BIAS_NAMES:
        return "bias"
    raise ValueError(f"base parameter {name!r}: not an M_ij, DL_*, DQ_*, restoring or bias name")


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


def rigid_body_matrix(v: Vehicle) -> np.ndarray:
    """M_RB about CO of the vehicle (Fossen (2011) eq. (3.44))."""
    return M_RB_matrix(v.mass, v.mass * v.r_g, v.inertia_co)


