"""Base parameter vector theta_b of the controller, interpreted from its NAME LIST.

Only ``M = M_RB + M_A`` enters the law, so the controller uses the identifiable combinations
(37 with a diagonal D_L; order given by the name list, see :func:`base_names`):

=========================  =====================================================================
name                       meaning
=========================  =====================================================================
``M_ij`` (1<=i<=j<=6)      upper triangle of the TOTAL (symmetric) mass matrix ``M = M_RB + M_A``
``DL_i`` or ``DL_ij``      linear damping: diagonal (6) or full (36, row i col j)
``DQ_i``                   quadratic damping diagonal ``d_Q``
``W_minus_B``              W - B [N]
``xgW_minus_xbB`` etc.     x_g W - x_b B, y_g W - y_b B, z_g W - z_b B [N m]
``b_north b_east b_down``  optional bias (all six or none): a constant force along north, east,
``b_K b_M b_N``            down [N] and moment about the body axes [N m], entering the dynamics
                           as blkdiag(R^T, I3) b (not a function of the physical parameters)
=========================  =====================================================================
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache
from typing import Mapping, Sequence

import numpy as np

from .parameters import (ThetaNameError, VehicleParameters, classify_damping, damping_entries,
                         group_names)

__all__ = ["BaseLayout", "BIAS_NAMES", "base_names", "base_layout", "unpack_base", "bias_of",
           "pack_base", "base_from_parameters"]


_RESTORING_NAMES = ("W_minus_B", "xgW_minus_xbB", "ygW_minus_ybB", "zgW_minus_zbB")
BIAS_NAMES = ("b_north", "b_east", "b_down", "b_K", "b_M", "b_N")


_RE_M = re.compile(r"M_([1-6])([1-6])")


def base_names(full_DL: bool = False) -> list[str]:
    """Canonical order of the base parameter names.

    ``M_11 M_12 ... M_16 M_22 ... M_66`` (21, upper triangle row by row), ``DL_1..DL_6`` (or
    ``DL_11 ... DL_66`` row-major when ``full_DL``), ``DQ_1..DQ_6``, ``W_minus_B``,
    ``xgW_minus_xbB``, ``ygW_minus_ybB``, ``zgW_minus_zbB``: 37 names (67 with a full D_L).
    """
    names = [f"M_{i}{j}" for i in range(1, 7) for j in range(i, 7)]
    if full_DL:
        names += [f"DL_{i}{j}" for i in range(1, 7) for j in range(1, 7)]
    else:
        names += [f"DL_{i}" for i in range(1, 7)]
    names += [f"DQ_{i}" for i in range(1, 7)]
    names += list(_RESTORING_NAMES)
    return names


@dataclass(frozen=True)
class BaseLayout:
    """Index map of a base-parameter name list (0-based indices into ``theta_b``).

    ``M_entries`` and ``DL_entries`` hold ``(theta_index, row, col)``; ``M_entries`` lists the
    upper triangle only (the matrix is symmetric).
    """

    names: tuple[str, ...]
    M_entries: tuple[tuple[int, int, int], ...]
    DL_entries: tuple[tuple[int, int, int], ...]
    DL_full: bool
    DQ: tuple[int, ...]
    restoring: tuple[int, int, int, int]
    bias: tuple[int, ...] = ()          # indices of b_north ... b_N, or empty


def _classify(name: str):
    if name in _RESTORING_NAMES:
        return "restoring", _RESTORING_NAMES.index(name)
    if name in BIAS_NAMES:
        return "bias", BIAS_NAMES.index(name)
    if mt := _RE_M.fullmatch(name):
        i, j = int(mt.group(1)) - 1, int(mt.group(2)) - 1
        return ("M", (i, j)) if i <= j else None
    return classify_damping(name)


@lru_cache(maxsize=64)
def _base_layout(names: tuple[str, ...]) -> BaseLayout:
    groups, DL_full = group_names(
        names, _classify, "base parameter",
        "M_ij (1<=i<=j<=6, total mass matrix M_RB + M_A), DL_i or DL_ij, DQ_i, W_minus_B, "
        "xgW_minus_xbB/ygW_minus_ybB/zgW_minus_zbB, optionally b_north b_east b_down b_K b_M b_N", base_names)
    bias = groups.get("bias", {})
    if bias and len(bias) != len(BIAS_NAMES):
        raise ThetaNameError(f"base parameter names: the bias comes whole ({', '.join(BIAS_NAMES)}), "
                             f"got only {sorted(names[k] for k in bias.values())}")
    DL_entries = damping_entries(groups, DL_full)
    return BaseLayout(
        names=names,
        M_entries=tuple((k, i, j) for (i, j), k in sorted(groups["M"].items())),
        DL_entries=DL_entries, DL_full=DL_full,
        DQ=tuple(groups["DQ"][a] for a in range(6)),
        restoring=tuple(groups["restoring"][a] for a in range(4)),
        bias=tuple(bias[a] for a in range(len(bias))),
    )


def base_layout(names: Sequence[str]) -> BaseLayout:
    """Interpret a base-parameter name list (cached per name tuple).

    Raises
    ------
    ThetaNameError (ValueError)
        Unknown (including ``M_ij`` with i > j), duplicate or missing names, or mixed
        ``DL_i`` / ``DL_ij`` forms.
    """
    return _base_layout(tuple(names))


def unpack_base(theta_b, names: Sequence[str]):
    """Decode ``theta_b`` with its name list.

    .. math:: M = M^T = M_{RB} + M_A,\\quad D_L,\\quad d_Q,\\quad
              (W-B,\\; x_gW - x_bB,\\; y_gW - y_bB,\\; z_gW - z_bB)

    Returns
    -------
    (M (6, 6), D_L (6, 6), d_Q (6,), restoring (4,)) : ndarrays
        ``restoring = [W_minus_B, xgW_minus_xbB, ygW_minus_ybB, zgW_minus_zbB]``.

    Raises
    ------
    ThetaNameError (ValueError)
        Name list problems (see :func:`base_layout`), or a theta_b of the wrong shape.
    """
    layout = base_layout(names)
    theta_b = np.asarray(theta_b, dtype=float)
    n = len(layout.names)
    if theta_b.shape not in ((n,), (n, 1), (1, n)):
        raise ThetaNameError(f"theta_b has shape {theta_b.shape}, expected ({n},) to match its "
                             "name list")
    theta_b = theta_b.reshape(n)
    M = np.zeros((6, 6))
    for k, i, j in layout.M_entries:
        M[i, j] = M[j, i] = theta_b[k]
    D_L = np.zeros((6, 6))
    for k, i, j in layout.DL_entries:
        D_L[i, j] = theta_b[k]
    return M, D_L, theta_b[list(layout.DQ)].copy(), theta_b[list(layout.restoring)].copy()


def bias_of(theta_b, names: Sequence[str]) -> np.ndarray:
    """The bias b = [b_north, b_east, b_down, b_K, b_M, b_N] of ``theta_b`` (zeros when the names have none)."""
    layout = base_layout(names)
    theta_b = np.asarray(theta_b, dtype=float).reshape(len(layout.names))
    return theta_b[list(layout.bias)].copy() if layout.bias else np.zeros(6)


def pack_base(values: Mapping[str, float], names: Sequence[str]) -> np.ndarray:
    """Build ``theta_b`` in the order of ``names`` from a name -> value mapping (all required)."""
    layout = base_layout(names)
    missing = [n for n in layout.names if n not in values]
    extra = sorted(set(values) - set(layout.names))
    if missing or extra:
        raise ThetaNameError(f"pack_base: missing values for {missing}, values without a name "
                             f"slot {extra}")
    return np.array([float(values[n]) for n in layout.names])


def base_from_parameters(params: VehicleParameters, names: Sequence[str]) -> np.ndarray:
    """Map decoded physical parameters (47-vector theta) to the base vector ``theta_b``.

    ``M = M_RB + M_A``; damping and restoring are copied. A diagonal ``DL_i`` layout requires a
    diagonal ``params.D_L`` (ValueError otherwise: the base set could not represent it).
    """
    layout = base_layout(names)
    out = np.zeros(len(layout.names))
    M = params.M_RB + params.M_A
    M = 0.5 * (M + M.T)
    for k, i, j in layout.M_entries:
        out[k] = M[i, j]
    if not layout.DL_full and np.any(params.D_L != np.diag(np.diag(params.D_L))):
        raise ValueError("base_from_parameters: D_L is not diagonal but the base names use DL_i")
    for k, i, j in layout.DL_entries:
        out[k] = params.D_L[i, j]
    out[list(layout.DQ)] = params.d_Q
    out[list(layout.restoring)] = [params.W_minus_B, *params.rW_minus_rB]
    return out
