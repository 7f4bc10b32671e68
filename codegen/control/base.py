"""Base parameter set: the identifiable combinations theta_b = P theta of the regressor's
parameters (only M = M_RB + M_A enters the law: for the shipped vehicles 37 of the 47), found
automatically (docs/controller.md, "Base parameters").
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from codegen.facts import BIAS_NAMES

_PREFERENCE = ("MA_", "DL_", "DQ_", "W_", "xg", "yg", "zg", "m", "I_")
_RANK_TOL = 1e-9


@dataclass(frozen=True)
class BaseParameters:
    names: tuple[str, ...]          # base parameter names (M_ij for the mass entries)
    columns: tuple[int, ...]        # columns of theta kept as base columns
    P: np.ndarray                   # (n_b, n_theta): theta_b = P theta
    groups: tuple[str, ...]         # "mass", "damping" or "restoring" per base parameter
    combinations: tuple[str, ...]   # human-readable definition of each base parameter
    rank: int                       # rank of theta's part (the bias group comes on top)


def _group(name: str) -> str:
    if name.startswith(("D", )):
        return "damping"
    if name.startswith(("W_", "xg", "yg", "zg")):
        return "restoring"
    return "mass"


def _base_name(name: str) -> str:
    return "M_" + name[3:] if name.startswith("MA_") else name


def base_parameters(psi_of_theta_columns: ca.Function, theta_names: list[str],
                    n_states: int = 40, seed: int = 1) -> BaseParameters:
    """Choose the base set from a Function mapping random states to the 6 x n_theta regressor:
    its columns stacked over random states, taken greedily in a preferred order (added mass,
    damping, restoring, then rigid body); every dependent column expressed in the chosen ones."""
    rng = np.random.default_rng(seed)
    n_in = psi_of_theta_columns.n_in()
    rows = []
    for _ in range(n_states):
        args = [rng.normal(0, 1, psi_of_theta_columns.size1_in(i)) for i in range(n_in)]
        rows.append(np.array(psi_of_theta_columns(*args)))
    Y = np.vstack(rows)
    order = sorted(range(len(theta_names)),
                   key=lambda k: next(i for i, p in enumerate(_PREFERENCE) if theta_names[k].startswith(p)))
    scale = np.abs(Y).max()
    chosen: list[int] = []
    for k in order:
        trial = Y[:, chosen + [k]]
        if np.linalg.matrix_rank(trial, tol=_RANK_TOL * scale * np.sqrt(Y.shape[0])) > len(chosen):
            chosen.append(k)
    chosen.sort()
    beta, *_ = np.linalg.lstsq(Y[:, chosen], Y, rcond=None)   # Y = Y_B beta
    beta = np.round(beta, 9) + 0.0
    if np.abs(Y[:, chosen] @ beta - Y).max() > 1e-8 * scale:
        raise RuntimeError("base parameters: dependent regressor columns are not exact "
                           "combinations of the base columns")
    names = tuple(_base_name(theta_names[k]) for k in chosen)
    combos = []
    for b, k in enumerate(chosen):
        terms = [(beta[b, j], theta_names[j]) for j in range(len(theta_names)) if beta[b, j] != 0]
        combos.append(" + ".join(n if c == 1 else f"{c:g}*{n}" for c, n in terms))
    return BaseParameters(names=names, columns=tuple(chosen), P=beta,
                          groups=tuple(_group(theta_names[k]) for k in chosen),
                          combinations=tuple(combos), rank=len(chosen))


BIAS_DEFINITIONS = ("bias force along north [N]", "bias force along east [N]",
                    "bias force along down [N]", "bias moment about body x [N m]",
                    "bias moment about body y [N m]", "bias moment about body z [N m]")


def with_bias(base: BaseParameters) -> BaseParameters:
    """The base set with the bias group appended: six constants that no theta explains (their
    rows of P are zero, so their nominal value is 0), rank unchanged (the rank of theta's part)."""
    n_theta = base.P.shape[1]
    return BaseParameters(names=base.names + BIAS_NAMES, columns=base.columns,
                          P=np.vstack([base.P, np.zeros((len(BIAS_NAMES), n_theta))]),
                          groups=base.groups + ("bias",) * len(BIAS_NAMES),
                          combinations=base.combinations + BIAS_DEFINITIONS, rank=base.rank)
