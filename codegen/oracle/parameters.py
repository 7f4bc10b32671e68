"""Oracle interpretation of the parameter vector theta from its NAME LIST.

The layout of theta comes from the generated manifest; the oracle does not trust any layout
code of the model and reads the names itself. Accepted names (order arbitrary):

=========================  ==========  =====================================================
name                       unit        meaning
=========================  ==========  =====================================================
``m``                      kg          mass
``m_xg m_yg m_zg``         kg m        ``m * r_g`` (CG in body frame, times mass)
``I_xx I_xy ... I_zz``     kg m^2      entries of the inertia tensor I_O about the origin CO
``MA_ij`` (1<=i<=j<=6)     SI          upper triangle of symmetric added mass M_A (>= 0)
``DL_i`` or ``DL_ij``      SI          linear damping: diagonal (6) or full (36, row i col j)
``DQ_i``                   SI          quadratic damping diagonal d_Q
``W_minus_B``              N           W - B
``xgW_minus_xbB`` etc.     N m         x_g W - x_b B, y_g W - y_b B, z_g W - z_b B
=========================  ==========  =====================================================

Unknown, duplicated or missing names raise :class:`ThetaNameError` (a ``ValueError``).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache
from typing import Mapping, Sequence

import numpy as np

from .kinematics import Smtrx

__all__ = ["ThetaNameError", "ThetaLayout", "VehicleParameters", "theta_layout",
           "unpack_theta", "pack_theta", "M_RB_matrix"]


class ThetaNameError(ValueError):
    """A theta name list that the oracle cannot interpret (unknown / missing / duplicate)."""


_INERTIA = {"I_xx": (0, 0), "I_xy": (0, 1), "I_xz": (0, 2),
            "I_yy": (1, 1), "I_yz": (1, 2), "I_zz": (2, 2)}
_M_RG = {"m_xg": 0, "m_yg": 1, "m_zg": 2}
_RESTORING_MOMENT = {"xgW_minus_xbB": 0, "ygW_minus_ybB": 1, "zgW_minus_zbB": 2}
_RE_MA = re.compile(r"MA_([1-6])([1-6])")
_RE_DL_DIAG = re.compile(r"DL_([1-6])")
_RE_DL_FULL = re.compile(r"DL_([1-6])([1-6])")
_RE_DQ = re.compile(r"DQ_([1-6])")


@dataclass(frozen=True)
class ThetaLayout:
    """Index map from a theta name list to the model quantities (0-based indices into theta).

    Each ``*_entries`` tuple holds ``(theta_index, row, col)``; symmetric matrices list the upper
    triangle only.
    """

    names: tuple[str, ...]
    m: int
    m_rg: tuple[int, int, int]
    inertia_entries: tuple[tuple[int, int, int], ...]
    MA_entries: tuple[tuple[int, int, int], ...]
    DL_entries: tuple[tuple[int, int, int], ...]
    DL_full: bool
    DQ: tuple[int, ...]
    W_minus_B: int
    moment: tuple[int, int, int]


@dataclass(frozen=True)
class VehicleParameters:
    """Model quantities decoded from theta (SI units, body frame, about the origin CO).

    Attributes
    ----------
    m : float                mass [kg]
    m_rg : (3,) ndarray      ``m r_g`` [kg m]
    I_O : (3, 3) ndarray     inertia tensor about CO [kg m^2]
    M_RB : (6, 6) ndarray    rigid-body mass matrix, Fossen (2011) sec. 3.3
    M_A : (6, 6) ndarray     added-mass matrix (symmetric, matrix sign)
    D_L : (6, 6) ndarray     linear damping matrix
    d_Q : (6,) ndarray       quadratic damping diagonal
    W_minus_B : float        ``W - B`` [N]
    rW_minus_rB : (3,) ndarray  ``r_g W - r_b B`` [N m]
    """

    m: float
    m_rg: np.ndarray
    I_O: np.ndarray
    M_RB: np.ndarray
    M_A: np.ndarray
    D_L: np.ndarray
    d_Q: np.ndarray
    W_minus_B: float
    rW_minus_rB: np.ndarray


def _classify(name: str):
    """Return (group, key) for a single theta name, or None when unknown."""
    if name == "m":
        return "m", None
    if name in _M_RG:
        return "m_rg", _M_RG[name]
    if name in _INERTIA:
        return "inertia", _INERTIA[name]
    if name == "W_minus_B":
        return "W_minus_B", None
    if name in _RESTORING_MOMENT:
        return "moment", _RESTORING_MOMENT[name]
    if mt := _RE_MA.fullmatch(name):
        i, j = int(mt.group(1)) - 1, int(mt.group(2)) - 1
        return ("MA", (i, j)) if i <= j else None
    return classify_damping(name)


def classify_damping(name: str):
    """(group, key) of a damping name (DL_i, DL_ij, DQ_i), shared by theta and theta_b."""
    if mt := _RE_DL_FULL.fullmatch(name):
        return "DL_full", (int(mt.group(1)) - 1, int(mt.group(2)) - 1)
    if mt := _RE_DL_DIAG.fullmatch(name):
        return "DL_diag", int(mt.group(1)) - 1
    if mt := _RE_DQ.fullmatch(name):
        return "DQ", int(mt.group(1)) - 1
    return None


def group_names(names: tuple, classify, noun: str, hint: str, expected):
    """Check a parameter name list and group it: {group: {key: index}}, DL_full.

    Unknown, duplicate or missing names (``expected(DL_full)``) and a mix of diagonal and
    full damping names raise ThetaNameError naming them.
    """
    if not all(isinstance(n, str) for n in names):
        raise ThetaNameError(f"{noun} names must be strings, got {names!r}")
    unknown = [n for n in names if classify(n) is None]
    if unknown:
        raise ThetaNameError(f"unknown {noun} name(s) {unknown}; expected {hint}")
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise ThetaNameError(f"duplicate {noun} name(s) {duplicates}")
    groups: dict[str, dict] = {}
    for k, n in enumerate(names):
        group, key = classify(n)
        groups.setdefault(group, {})[key] = k
    if "DL_full" in groups and "DL_diag" in groups:
        raise ThetaNameError(f"{noun} vector mixes diagonal DL_i and full DL_ij damping names; "
                             "use one form")
    DL_full = "DL_full" in groups
    missing = [n for n in expected(DL_full) if n not in names]
    if missing:
        raise ThetaNameError(f"missing {noun} name(s) {missing}")
    return groups, DL_full


def damping_entries(groups: dict, DL_full: bool) -> tuple:
    """(index, row, col) of every D_L entry of a grouped name list."""
    if DL_full:
        return tuple((k, i, j) for (i, j), k in sorted(groups["DL_full"].items()))
    return tuple((k, i, i) for i, k in sorted(groups["DL_diag"].items()))


def _expected_theta(DL_full: bool) -> list[str]:
    return ["m", *_M_RG, *_INERTIA,
            *(f"MA_{i}{j}" for i in range(1, 7) for j in range(i, 7)),
            *((f"DL_{i}{j}" for i in range(1, 7) for j in range(1, 7)) if DL_full
              else (f"DL_{i}" for i in range(1, 7))),
            *(f"DQ_{i}" for i in range(1, 7)),
            "W_minus_B", *_RESTORING_MOMENT]


@lru_cache(maxsize=64)
def _layout(names: tuple[str, ...]) -> ThetaLayout:
    groups, DL_full = group_names(
        names, _classify, "theta",
        "m, m_xg/m_yg/m_zg, I_xx..I_zz, MA_ij (1<=i<=j<=6), DL_i or DL_ij, DQ_i, W_minus_B, "
        "xgW_minus_xbB/ygW_minus_ybB/zgW_minus_zbB", _expected_theta)
    DL_entries = damping_entries(groups, DL_full)
    return ThetaLayout(
        names=names,
        m=groups["m"][None],
        m_rg=tuple(groups["m_rg"][a] for a in range(3)),
        inertia_entries=tuple((k, i, j) for (i, j), k in sorted(groups["inertia"].items())),
        MA_entries=tuple((k, i, j) for (i, j), k in sorted(groups["MA"].items())),
        DL_entries=DL_entries,
        DL_full=DL_full,
        DQ=tuple(groups["DQ"][a] for a in range(6)),
        W_minus_B=groups["W_minus_B"][None],
        moment=tuple(groups["moment"][a] for a in range(3)),
    )


def theta_layout(names: Sequence[str]) -> ThetaLayout:
    """Interpret a theta name list (cached per name tuple).

    Raises
    ------
    ThetaNameError
        For unknown, duplicate or missing names, or mixed ``DL_i`` / ``DL_ij`` forms.
    """
    return _layout(tuple(names))


def _symmetric(theta: np.ndarray, entries, size: int) -> np.ndarray:
    k, i, j = _index_arrays(entries)
    out = np.zeros((size, size))
    out[i, j] = theta[k]
    out[j, i] = theta[k]
    return out


@lru_cache(maxsize=256)
def _index_arrays(entries: tuple[tuple[int, int, int], ...]):
    """``(theta_index, row, col)`` triples as three index arrays (cached; fancy indexing)."""
    k, i, j = zip(*entries)
    return np.array(k), np.array(i), np.array(j)


def unpack_theta(theta: np.ndarray, names: Sequence[str]) -> VehicleParameters:
    """Decode theta (values) with its name list into :class:`VehicleParameters`.

    .. math::
        M_{RB} = \\begin{bmatrix} m I_3 & -S(m r_g) \\\\ S(m r_g) & I_O \\end{bmatrix},\\quad
        M_A = M_A^T,\\quad D_L,\\; d_Q,\\; W-B,\\; r_g W - r_b B

    Fossen (2011) sec. 3.3 for M_RB, sec. 6.3 for M_A, sec. 4.1 (gvect) for the restoring terms.

    Parameters
    ----------
    theta : (n,) array_like
        Parameter values, ``n = len(names)``.
    names : sequence of str
        Parameter names (see module docstring).
    """
    layout = theta_layout(names)
    theta = np.asarray(theta, dtype=float)
    if theta.shape != (len(layout.names),):
        raise ValueError(f"theta has shape {theta.shape}, expected ({len(layout.names)},) "
                         "to match its name list")
    m = float(theta[layout.m])
    m_rg = theta[list(layout.m_rg)].copy()
    I_O = _symmetric(theta, layout.inertia_entries, 3)
    M_A = _symmetric(theta, layout.MA_entries, 6)
    D_L = np.zeros((6, 6))
    k, i, j = _index_arrays(layout.DL_entries)
    D_L[i, j] = theta[k]
    return VehicleParameters(
        m=m, m_rg=m_rg, I_O=I_O, M_RB=M_RB_matrix(m, m_rg, I_O), M_A=M_A, D_L=D_L,
        d_Q=theta[list(layout.DQ)].copy(), W_minus_B=float(theta[layout.W_minus_B]),
        rW_minus_rB=theta[list(layout.moment)].copy())


def pack_theta(values: Mapping[str, float], names: Sequence[str]) -> np.ndarray:
    """Build a theta vector in the order of ``names`` from a name -> value mapping.

    Every name must be present in ``values``; ``values`` may not carry names outside ``names``.
    The names are validated with :func:`theta_layout`.
    """
    layout = theta_layout(names)
    missing = [n for n in layout.names if n not in values]
    extra = sorted(set(values) - set(layout.names))
    if missing or extra:
        raise ThetaNameError(f"pack_theta: missing values for {missing}, values without a name "
                             f"slot {extra}")
    return np.array([float(values[n]) for n in layout.names])


def M_RB_matrix(m: float, m_rg: np.ndarray, I_O: np.ndarray) -> np.ndarray:
    """Rigid-body mass matrix about the body origin CO.

    .. math:: M_{RB} = \\begin{bmatrix} m I_3 & -S(m r_g) \\\\ S(m r_g) & I_O \\end{bmatrix}

    Fossen (2011) sec. 3.3.1 (M_RB about CO), with the parallel-axis theorem
    ``I_O = I_g - m S^2(r_g)`` already applied to the inertia tensor.

    Parameters
    ----------
    m : float          mass [kg]
    m_rg : (3,)        ``m r_g``, mass times CG position in the body frame [kg m]
    I_O : (3, 3)       inertia tensor about CO [kg m^2]
    """
    S = Smtrx(m_rg)
    out = np.empty((6, 6))
    out[0:3, 0:3] = m * np.eye(3)
    out[0:3, 3:6] = -S
    out[3:6, 0:3] = S
    out[3:6, 3:6] = I_O
    return out
