"""Oracle kinematics: rotation, Euler-rate transform and the 6-DOF Jacobian J(eta).

Written from Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control* (2011),
chapter 2, in numpy. Deliberately takes other computational routes than the CasADi model:

- ``J_inv`` is ``blkdiag(R^T, T^-1)`` with T^-1 obtained by sympy (LU solve of T X = I, simplified),
  not the textbook closed form; a numerical ``inv(J)`` loses ~1e-11 relative near pitch +-90 deg,
  where T is ill-conditioned, which is too coarse for a 1e-12 witness;
- ``J_inv_dot`` differentiates a sympy inverse of J(eta) along ``eta_dot = J(eta) nu``; the
  expression is built and lambdified once (first call) and cached.

Conventions: NED earth frame, body x forward / y starboard / z down,
``eta = [x y z phi theta psi]``, ``nu = [u v w p q r]``, SI units, angles in rad.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import TYPE_CHECKING, Callable

import numpy as np

if TYPE_CHECKING:   # sympy itself is imported where a symbolic form is built
    import sympy as sp

__all__ = ["DOF_NAMES", "Smtrx", "Rzyx", "Tzyx", "J", "J_inv", "J_inv_dot", "ssa"]

#: the six degrees of freedom in SNAME order: the order of eta, nu and tau
DOF_NAMES = ("surge", "sway", "heave", "roll", "pitch", "yaw")


def Smtrx(a: np.ndarray) -> np.ndarray:
    """Skew-symmetric cross-product matrix, ``Smtrx(a) @ b = a x b``.

    .. math:: S(a) = \\begin{bmatrix} 0 & -a_3 & a_2 \\\\ a_3 & 0 & -a_1 \\\\ -a_2 & a_1 & 0 \\end{bmatrix}

    Fossen (2011) sec. 2.1 (cross-product operator); gnc ``Smtrx``.

    Parameters
    ----------
    a : array_like, shape (3,)

    Returns
    -------
    ndarray, shape (3, 3)
    """
    a1, a2, a3 = a[0], a[1], a[2]
    return np.array([[0.0, -a3, a2],
                     [a3, 0.0, -a1],
                     [-a2, a1, 0.0]])


def Rzyx(phi: float, theta: float, psi: float) -> np.ndarray:
    """Rotation matrix body -> NED for zyx Euler angles, ``R = Rz(psi) Ry(theta) Rx(phi)``.

    .. math::
        R = \\begin{bmatrix}
        c\\psi c\\theta & -s\\psi c\\phi + c\\psi s\\theta s\\phi & s\\psi s\\phi + c\\psi c\\phi s\\theta \\\\
        s\\psi c\\theta & c\\psi c\\phi + s\\phi s\\theta s\\psi & -c\\psi s\\phi + s\\theta s\\psi c\\phi \\\\
        -s\\theta & c\\theta s\\phi & c\\theta c\\phi \\end{bmatrix}

    Fossen (2011) eq. (2.18); gnc ``Rzyx``.

    Parameters
    ----------
    phi, theta, psi : float
        Roll, pitch, yaw [rad].
    """
    cphi, sphi = math.cos(phi), math.sin(phi)
    cth, sth = math.cos(theta), math.sin(theta)
    cpsi, spsi = math.cos(psi), math.sin(psi)
    return np.array([
        [cpsi * cth, -spsi * cphi + cpsi * sth * sphi, spsi * sphi + cpsi * cphi * sth],
        [spsi * cth, cpsi * cphi + sphi * sth * spsi, -cpsi * sphi + sth * spsi * cphi],
        [-sth, cth * sphi, cth * cphi],
    ])


def Tzyx(phi: float, theta: float) -> np.ndarray:
    """Euler-angle rate transform, ``[phi_dot, theta_dot, psi_dot] = Tzyx(phi, theta) [p, q, r]``.

    .. math::
        T = \\begin{bmatrix} 1 & s\\phi t\\theta & c\\phi t\\theta \\\\ 0 & c\\phi & -s\\phi \\\\
        0 & s\\phi / c\\theta & c\\phi / c\\theta \\end{bmatrix}

    Fossen (2011) sec. 2.2.1, eq. (2.28)-(2.29); gnc ``Tzyx``. Singular at ``theta = +-pi/2``.
    """
    cphi, sphi = math.cos(phi), math.sin(phi)
    cth, tth = math.cos(theta), math.tan(theta)
    return np.array([
        [1.0, sphi * tth, cphi * tth],
        [0.0, cphi, -sphi],
        [0.0, sphi / cth, cphi / cth],
    ])


def J(eta: np.ndarray) -> np.ndarray:
    """6-DOF kinematic transform, ``eta_dot = J(eta) nu``.

    .. math:: J(\\eta) = \\mathrm{blkdiag}(R_{zyx}(\\phi,\\theta,\\psi),\\; T_{zyx}(\\phi,\\theta))

    Fossen (2011) sec. 2.2.1, eq. (2.40); gnc ``eulerang``.

    Parameters
    ----------
    eta : array_like, shape (6,)
        ``[x y z phi theta psi]`` (NED position [m], Euler angles [rad]).
    """
    phi, theta, psi = float(eta[3]), float(eta[4]), float(eta[5])
    out = np.zeros((6, 6))
    out[0:3, 0:3] = Rzyx(phi, theta, psi)
    out[3:6, 3:6] = Tzyx(phi, theta)
    return out


def J_inv(eta: np.ndarray) -> np.ndarray:
    """Inverse kinematic transform, ``nu = J(eta)^-1 eta_dot``.

    .. math:: J^{-1}(\\eta) = \\mathrm{blkdiag}(R^T, T^{-1})

    Fossen (2011) sec. 2.2.1. R^-1 = R^T (orthonormal); T^-1 is sympy's simplified LU solve
    of T, lambdified once: well conditioned up to the singularity, unlike ``inv(J)``.
    """
    phi, theta, psi = float(eta[3]), float(eta[4]), float(eta[5])
    out = np.zeros((6, 6))
    out[0:3, 0:3] = Rzyx(phi, theta, psi).T
    out[3:6, 3:6] = np.array(_T_inv_function()(phi, theta), dtype=float)
    return out


def _T_symbolic(phi, theta) -> sp.Matrix:
    import sympy as sp   # only where a symbolic form is built: the import costs ~0.5 s
    cphi, sphi, cth = sp.cos(phi), sp.sin(phi), sp.cos(theta)
    return sp.Matrix([[1, sphi * sp.tan(theta), cphi * sp.tan(theta)],
                      [0, cphi, -sphi],
                      [0, sphi / cth, cphi / cth]])


@lru_cache(maxsize=1)
def _T_inv_symbolic() -> sp.Matrix:
    """T_zyx(phi, theta)^-1 by sympy's LU solve of T X = I, simplified once per process for both
    users: cancel then trigsimp per entry (the entries simplify() gives, in a third of the time
    of inv() + simplify(); inv() alone spends most of it proving det T != 0 symbolically)."""
    import sympy as sp
    phi, theta = sp.symbols("phi theta", real=True)
    return _T_symbolic(phi, theta).LUsolve(sp.eye(3)).applyfunc(lambda e: sp.trigsimp(sp.cancel(e)))


@lru_cache(maxsize=1)
def _T_inv_function() -> Callable[..., list]:
    """The simplified inverse of T_zyx, lambdified once."""
    import sympy as sp
    phi, theta = sp.symbols("phi theta", real=True)
    return sp.lambdify((phi, theta), _T_inv_symbolic().tolist(), modules="math")


@lru_cache(maxsize=1)
def _J_inv_dot_function() -> Callable[..., list]:
    """Build (once) the lambdified ``d/dt J^-1(eta)`` as a function of (phi, theta, psi, p, q, r).

    The sympy inverse of J (block-wise) is differentiated w.r.t. the Euler angles and contracted with the
    Euler-angle rates ``T(phi, theta) [p q r]`` and the position rates ``R [u v w]`` (the latter
    do not enter, since J does not depend on position).
    """
    import sympy as sp
    phi, theta, psi = sp.symbols("phi theta psi", real=True)
    p, q, r = sp.symbols("p q r", real=True)
    cphi, sphi = sp.cos(phi), sp.sin(phi)
    cth, sth = sp.cos(theta), sp.sin(theta)
    Rx = sp.Matrix([[1, 0, 0], [0, cphi, -sphi], [0, sphi, cphi]])
    Ry = sp.Matrix([[cth, 0, sth], [0, 1, 0], [-sth, 0, cth]])
    Rz = sp.Matrix([[sp.cos(psi), -sp.sin(psi), 0], [sp.sin(psi), sp.cos(psi), 0], [0, 0, 1]])
    R = Rz * Ry * Rx
    T = _T_symbolic(phi, theta)
    # R is orthonormal, so R^-1 = R^T (Fossen sec. 2.2.1; orthonormality is checked in the tests);
    # T has no such property: its inverse is computed by sympy (LU) and simplified.
    R_inv = R.T
    T_inv = _T_inv_symbolic()
    euler_rates = T * sp.Matrix([p, q, r])
    angles = (phi, theta, psi)

    def d_dt(block: sp.Matrix) -> sp.Matrix:
        return sum((block.diff(a) * euler_rates[k] for k, a in enumerate(angles)),
                   sp.zeros(3, 3))

    # the derivative is left unsimplified: simplify() cost 1.5-3 s of every process, and the
    # lambdified forms agree to 1.5e-15 relative, within 1e-3 rad of pitch +-90 deg too
    full = sp.diag(d_dt(R_inv), d_dt(T_inv))
    return sp.lambdify((phi, theta, psi, p, q, r), full.tolist(), modules="math", cse=True)


def J_inv_dot(eta: np.ndarray, nu: np.ndarray) -> np.ndarray:
    """Time derivative of ``J^-1(eta(t))`` along ``eta_dot = J(eta) nu``.

    .. math::
        \\dot{J}^{-1} = \\sum_{k} \\frac{\\partial J^{-1}}{\\partial \\eta_k}(\\eta)\\,
        [J(\\eta)\\nu]_k

    Fossen (2011) sec. 2.2 (differentiated kinematics); computed by sympy differentiation of
    the sympy inverse of J, lambdified once and cached. Depends on the Euler angles of ``eta``
    and on the angular velocity ``nu[3:6]`` only.
    """
    f = _J_inv_dot_function()
    return np.array(f(float(eta[3]), float(eta[4]), float(eta[5]),
                      float(nu[3]), float(nu[4]), float(nu[5])), dtype=float)


def ssa(angle):
    """Smallest signed angle: wrap ``angle`` [rad] to the interval ``(-pi, pi]``.

    .. math:: \\mathrm{ssa}(x) = \\pi - ((\\pi - x) \\bmod 2\\pi)

    Fossen (2011) gnc ``ssa`` (here with the closed end at ``+pi``, as the design
    requires yaw errors in ``(-pi, pi]``). Works elementwise on arrays.
    """
    wrapped = np.pi - np.mod(np.pi - np.asarray(angle, dtype=float), 2.0 * np.pi)
    return float(wrapped) if np.ndim(wrapped) == 0 else wrapped
