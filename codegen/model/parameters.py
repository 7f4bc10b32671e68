"""The parameter vector theta: layout (names, order, units) and its symbolic unpacking.

theta is a run-time input of every generated model function, so the same C serves a plant with
the true parameters and a controller with estimates. Everything in theta enters the dynamics
linearly (what makes the regressor of the adaptive law possible); its groups and names:
docs/spec.md, "The parameter vector theta". The oracle interprets the same names on its own; the
manifest carries this layout.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from codegen.model.kinematics import Smtrx

# unit strings per 3x3 block of a 6x6 matrix that maps velocities to forces
_MASS_BLOCK_UNITS = (("kg", "kg m"), ("kg m", "kg m^2"))
_DL_BLOCK_UNITS = (("N s/m", "N s/rad"), ("N s", "N m s/rad"))
_DQ_UNITS = ("N s^2/m^2",) * 3 + ("N m s^2/rad^2",) * 3


@dataclass(frozen=True)
class Parameter:
    name: str
    unit: str
    description: str
    group: str


@dataclass(frozen=True)
class ThetaLayout:
    """Names, units and nominal values of theta, in order."""

    parameters: tuple[Parameter, ...]
    nominal: np.ndarray

    @property
    def names(self) -> list[str]:
        return [p.name for p in self.parameters]

    @property
    def size(self) -> int:
        return len(self.parameters)

    def as_manifest(self) -> list[dict]:
        return [
            {"index": i, "name": p.name, "unit": p.unit, "group": p.group,
             "description": p.description, "nominal": float(v)}
            for i, (p, v) in enumerate(zip(self.parameters, self.nominal))
        ]


def theta_layout(spec) -> ThetaLayout:
    """Build the theta layout and nominal values from a validated VehicleSpec."""
    params: list[Parameter] = []
    values: list[float] = []

    def add(name, unit, description, group, value):
        params.append(Parameter(name, unit, description, group))
        values.append(float(value))

    m = spec.mass
    add("m", "kg", "rigid-body mass", "rigid_body", m)
    for k, axis in enumerate("xyz"):
        add(f"m_{axis}g", "kg m", f"first mass moment m*{axis}_g", "rigid_body", m * spec.r_g[k])
    I_O = spec.inertia_co
    for (i, j) in ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)):
        name = "I_" + "xyz"[i] + "xyz"[j]
        add(name, "kg m^2", f"inertia tensor about CO, entry ({i + 1},{j + 1})", "rigid_body", I_O[i, j])
    for i in range(6):
        for j in range(i, 6):
            add(f"MA_{i + 1}{j + 1}", _MASS_BLOCK_UNITS[i // 3][j // 3],
                f"added mass M_A({i + 1},{j + 1})" + (f" = M_A({j + 1},{i + 1})" if i != j else ""),
                "added_mass", spec.M_A[i, j])
    for i in range(6):
        for j in [i] if spec.D_L_diagonal else range(6):    # DL_i of a diagonal, else DL_ij
            add(f"DL_{i + 1}" + ("" if spec.D_L_diagonal else f"{j + 1}"),
                _DL_BLOCK_UNITS[i // 3][j // 3], f"linear damping D_L({i + 1},{j + 1})", "damping",
                spec.D_L[i, j])
    for i in range(6):
        add(f"DQ_{i + 1}", _DQ_UNITS[i], f"quadratic damping d_Q({i + 1})", "damping", spec.d_Q[i])
    W, B = spec.W, spec.B
    add("W_minus_B", "N", "weight minus buoyancy W - B", "restoring", W - B)
    for k, axis in enumerate("xyz"):
        add(f"{axis}gW_minus_{axis}bB", "N m", f"{axis}_g W - {axis}_b B", "restoring",
            spec.r_g[k] * W - spec.r_b[k] * B)
    return ThetaLayout(tuple(params), np.array(values))


@dataclass(frozen=True)
class SymbolicParameters:
    """theta unpacked into the matrices of the model (all linear in theta)."""

    M_RB: ca.SX
    M_A: ca.SX
    D_L: ca.SX
    d_Q: ca.SX
    W_minus_B: ca.SX
    r_W_minus_r_B: ca.SX  # (3,) r_g W - r_b B


def unpack(layout: ThetaLayout, theta: ca.SX) -> SymbolicParameters:
    """Map a symbolic theta (layout.size x 1) to M_RB, M_A, D_L, d_Q and the restoring terms."""
    idx = {name: k for k, name in enumerate(layout.names)}

    def t(name):
        return theta[idx[name]]

    m = t("m")
    m_rg = ca.vertcat(t("m_xg"), t("m_yg"), t("m_zg"))
    I_O = ca.SX(3, 3)
    for (i, j) in ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)):
        I_O[i, j] = I_O[j, i] = t("I_" + "xyz"[i] + "xyz"[j])
    M_RB = ca.vertcat(
        ca.horzcat(m * ca.SX.eye(3), -Smtrx(m_rg)),
        ca.horzcat(Smtrx(m_rg), I_O),
    )
    M_A, D_L, d_Q = mass_and_damping(layout.names, theta, "MA")
    r_WB = ca.vertcat(*[t(f"{a}gW_minus_{a}bB") for a in "xyz"])
    return SymbolicParameters(M_RB, M_A, D_L, d_Q, t("W_minus_B"), r_WB)


def mass_and_damping(names, vector, mass: str) -> tuple[ca.SX, ca.SX, ca.SX]:
    """(M, D_L, d_Q) of a vector of named entries: M symmetric from ``<mass>_ij`` (i <= j), D_L
    from DL_i (a diagonal) or DL_ij, d_Q from DQ_i. The prefix is MA for theta's M_A, M for the
    controller's base set (M = M_RB + M_A)."""
    idx = {name: k for k, name in enumerate(names)}
    M, D_L = ca.SX(6, 6), ca.SX(6, 6)
    for i in range(6):
        for j in range(i, 6):
            M[i, j] = M[j, i] = vector[idx[f"{mass}_{i + 1}{j + 1}"]]
    for name, k in idx.items():
        if name.startswith("DL_"):     # DL_i: D_L(i, i); DL_ij: D_L(i, j)
            D_L[int(name[3]) - 1, int(name[-1]) - 1] = vector[k]
    d_Q = ca.vertcat(*[vector[idx[f"DQ_{i + 1}"]] for i in range(6)])
    return M, D_L, d_Q
