"""The controller as the oracle derives it from a spec file: gains, sizes and adaptation gains,
the physical projection box, the allocation, everything the tick needs (only names -- and the
loop's flag bits and config defaults -- come from a manifest)."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from .base import base_layout, unpack_base
from .gains import optimal_gains
from .base import BIAS_NAMES
from .vehicle import (_RESTORING, DEFAULT_ADAPT, GROUPS, Vehicle, allocation_matrices,
                      base_group, base_map, read_vehicle, theta_nominal)

__all__ = ["ControllerSetup", "adaptation_setup", "box_is_physical", "controller_setup",
           "canonical_theta_names", "folder_setup"]


def _kind_ij(name: str):
    """("M" | "DL" | "DQ" | "R" | "B", i, j) of a base name, 1-based DOF digits (restoring: 0, 0;
    bias: its DOF 1..6)."""
    if name in _RESTORING:
        return "R", 0, 0
    if name in BIAS_NAMES:
        return "B", BIAS_NAMES.index(name) + 1, BIAS_NAMES.index(name) + 1
    kind, _, digits = name.partition("_")
    return kind, int(digits[0]), int(digits[-1])


def bias_half_widths(v: Vehicle) -> np.ndarray:
    """How large a bias the thrusters can cancel, per bias entry [N, N m]: along each controlled
    DOF the largest pure wrench a T e_j with every thrust inside its limits, the smaller of the two
    signs; north and east both take the smaller of surge and sway (the vehicle may face any way);
    0 for a DOF the allocation leaves out, and for roll and pitch when the restoring group is
    adapted (it models constant roll/pitch moments; a second integrator there costs lag margin)."""
    _, T, _ = allocation_matrices(v)
    lo = np.array([t["thrust_min"] for t in v.thrusters])
    hi = np.array([t["thrust_max"] for t in v.thrusters])
    per_dof = np.zeros(6)
    for col, dof in zip(T.T, v.dofs):
        reach = []
        for f in (col, -col):
            a = [h / x if x > 1e-15 else (l_ / x if x < -1e-15 else np.inf)
                 for x, l_, h in zip(f, lo, hi)]
            reach.append(min(a))
        per_dof[dof] = min(reach)
    if "restoring" in (v.control or {}).get("adapt", DEFAULT_ADAPT):
        per_dof[3:5] = 0.0
    return np.r_[min(per_dof[0], per_dof[1]), min(per_dof[0], per_dof[1]), per_dof[2:]]


def adaptation_setup(control: Mapping, base_names: Sequence[str], theta_b: np.ndarray,
                     weight: float, bias=None):
    """Size s_i, gain Gamma_i = K_theta_i^-1 and projection bounds of every base parameter.

    Rules (docs/controller.md, "Adaptation" and "Projection"), written here from the text. Size: M_ii; linear damping
    max(|D_ii|, M_ii / 10 per second); quadratic max(|d_Q,i|, M_ii / 10 per metre); a coupling
    max(|X_ij|, sqrt(s_ii s_jj) / 10); W - B max(|W - B|, W / 100); a restoring moment
    max(|.|, W * 1 cm). Gamma_i = s_i^2 / K_group for adapted groups, else 0. Bounds with
    p = bounds_percent / 100: a diagonal of M, D_L, d_Q within v (1 -+ p), or [0, p s] when
    zero; any other entry v +- p |v|, or +- p s / 2 when zero; a bias entry: size and half-width
    of its box are ``bias`` (:func:`bias_half_widths`), box [-h, h]; ``control.bounds`` replaces
    a box.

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
        if kind == "B":
            scale[k] = bias[i - 1]
        elif kind == "R":
            scale[k] = max(x, weight * 0.01)      # 1 % of W, or W times a 1 cm arm
        elif i == j:
            scale[k] = diag_size(kind, i)
        else:
            scale[k] = max(x, 0.1 * math.sqrt(diag_size(kind, i) * diag_size(kind, j)))
    adapt = control.get("adapt", list(DEFAULT_ADAPT))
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
        if kind == "B":
            lower[k], upper[k] = -scale[k], scale[k]
        elif kind != "R" and i == j:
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
    loop: dict = field(repr=False, default=None)   # manifest "loop": flag bits, config defaults
    attitude: str = "euler"                         # control.attitude: "euler" | "quaternion"
    method: str = "scale"                           # allocation.method: "scale" | "constrained"
    priority: np.ndarray = None                     # W_tau per DOF (6, SNAME order)
    epsilon: float = 1e-3                           # allocation.epsilon (relative)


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
    scale, gamma, lower, upper = adaptation_setup(c, base_names, theta_b, v.W, bias_half_widths(v))
    return ControllerSetup(
        period=float(c["period"]), names=base_names, theta_b_nominal=theta_b, t11=t11, T12=T12,
        K=K, r=r, q1=float(c["q1"]), q2=np.asarray(c["q2"], dtype=float),
        omega=np.asarray(c["omega"], dtype=float), zeta=np.asarray(c["zeta"], dtype=float),
        projection=bool(c.get("projection", False)), scale=scale, gamma=gamma, lower=lower,
        upper=upper, thrusters=[dict(t) for t in v.thrusters], dofs=v.dofs, weights=v.weights,
        vehicle=v, attitude=str(c.get("attitude", "euler")), method=v.method,
        priority=v.priority, epsilon=v.epsilon)


def canonical_theta_names(D_L_full: bool) -> list[str]:
    """The physical parameter names in the documented order (docs/spec.md, "The parameter vector")."""
    return ["m", "m_xg", "m_yg", "m_zg", "I_xx", "I_xy", "I_xz", "I_yy", "I_yz", "I_zz",
            *(f"MA_{i}{j}" for i in range(1, 7) for j in range(i, 7)),
            *((f"DL_{i}{j}" for i in range(1, 7) for j in range(1, 7)) if D_L_full
              else (f"DL_{i}" for i in range(1, 7))),
            *(f"DQ_{i}" for i in range(1, 7)), "W_minus_B", "xgW_minus_xbB", "ygW_minus_ybB",
            "zgW_minus_zbB"]


def folder_setup(gen_dir: str | Path, spec_path: str | Path | None = None) -> ControllerSetup:
    """:func:`controller_setup` of a generated folder: the names (and the loop's conventions) from
    its ``manifest.json``, the numbers from ``spec_path`` (default: the folder's verbatim copy
    ``spec.toml``)."""
    gen_dir = Path(gen_dir)
    manifest = json.loads((gen_dir / "manifest.json").read_text())
    if not manifest.get("control"):
        raise ValueError(f"{gen_dir}: generated without a [control] table")
    setup = controller_setup(spec_path or gen_dir / "spec.toml",
                             [p["name"] for p in manifest["control"]["theta_b"]],
                             [p["name"] for p in manifest["theta"]])
    setup.loop = manifest["loop"]
    return setup
