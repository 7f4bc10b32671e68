"""Oracle dynamics: mass, Coriolis, damping, restoring, inverse and forward dynamics (numpy).

Written from Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control* (2011),
chapters 3, 4, 6 and 10, for the 6-DOF model in relative velocity with an irrotational
ocean current that is constant in NED (Fossen (2011) sec. 10.3):

.. math::
    M_{RB}\\dot\\nu + C_{RB}(\\nu)\\nu + M_A\\dot\\nu_r + C_A(\\nu_r)\\nu_r + D(\\nu_r)\\nu_r
    + g(\\eta) = \\tau,\\qquad \\nu_r = \\nu - \\nu_c,\\quad
    \\dot\\nu_c = [-\\omega\\times v_c;\\ 0_3]

``nu_c`` is the current velocity expressed in the body frame (``[v_c; 0]``), ``omega = nu[3:6]``.
Forward dynamics solves the linear system with ``np.linalg.solve`` (no explicit M^-1).

Functions taking ``params`` expect a :class:`codegen.oracle.parameters.VehicleParameters`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .kinematics import Smtrx

if TYPE_CHECKING:  # pragma: no cover
    from .parameters import VehicleParameters

__all__ = ["mass_matrix", "m2c", "nu_c_dot", "coriolis", "damping_matrix",
           "damping", "gvect", "restoring", "inverse_dynamics", "forward_dynamics"]


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """3-vector cross product (faster than np.cross for single vectors)."""
    return np.array([a[1] * b[2] - a[2] * b[1],
                     a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


def mass_matrix(params: VehicleParameters) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """System inertia ``M = M_RB + M_A``, Fossen (2011) sec. 7.5 (6-DOF model).

    Returns
    -------
    (M, M_RB, M_A) : three (6, 6) ndarrays
    """
    return params.M_RB + params.M_A, params.M_RB.copy(), params.M_A.copy()


def m2c(M: np.ndarray, nu: np.ndarray) -> np.ndarray:
    """Coriolis-centripetal matrix from a 6x6 inertia matrix (skew-symmetric parametrisation).

    .. math::
        M \\leftarrow \\tfrac12 (M + M^T),\\;
        a = M_{11}\\nu_1 + M_{12}\\nu_2,\\; b = M_{21}\\nu_1 + M_{22}\\nu_2,\\;
        C(\\nu) = \\begin{bmatrix} 0 & -S(a) \\\\ -S(a) & -S(b) \\end{bmatrix}

    Fossen (2011) Theorem 3.2 (and its use for C_A, sec. 6.3); gnc ``m2c``. Linear in M.

    Parameters
    ----------
    M : (6, 6)   inertia matrix (only its symmetric part is used)
    nu : (6,)    velocity ``[nu_1; nu_2]`` (linear [m/s], angular [rad/s]) in the body frame
    """
    M = 0.5 * (M + M.T)
    nu1, nu2 = nu[0:3], nu[3:6]
    a = M[0:3, 0:3] @ nu1 + M[0:3, 3:6] @ nu2
    b = M[3:6, 0:3] @ nu1 + M[3:6, 3:6] @ nu2
    Sa, Sb = Smtrx(a), Smtrx(b)
    C = np.zeros((6, 6))
    C[0:3, 3:6] = -Sa
    C[3:6, 0:3] = -Sa
    C[3:6, 3:6] = -Sb
    return C


def nu_c_dot(nu: np.ndarray, nu_c: np.ndarray) -> np.ndarray:
    """Body-frame derivative of a current that is constant and irrotational in NED.

    .. math:: \\dot\\nu_c = \\begin{bmatrix} -\\omega \\times v_c \\\\ 0_3 \\end{bmatrix},
              \\quad \\omega = \\nu_{[3:6]},\\; v_c = \\nu_{c,[0:3]}

    Fossen (2011) sec. 10.3, from ``v_c = R^T v_c^n`` with ``R_dot = R S(omega)``.
    Depends on ``nu`` but not on ``nu_dot``.
    """
    out = np.zeros(6)
    out[0:3] = -_cross(nu[3:6], nu_c[0:3])
    return out


def coriolis(nu: np.ndarray, nu_c: np.ndarray,
             params: VehicleParameters) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Coriolis matrices of the rigid body (true velocity) and of the added mass (relative).

    .. math:: C_{RB} = \\mathrm{m2c}(M_{RB}, \\nu),\\quad C_A = \\mathrm{m2c}(M_A, \\nu_r),
              \\quad C = C_{RB} + C_A,\\quad \\nu_r = \\nu - \\nu_c

    Fossen (2011) Theorem 3.2, sec. 6.3 and sec. 10.3.

    Returns
    -------
    (C, C_RB, C_A) : three (6, 6) ndarrays
    """
    C_RB = m2c(params.M_RB, nu)
    C_A = m2c(params.M_A, nu - nu_c)
    return C_RB + C_A, C_RB, C_A


def damping_matrix(D_L: np.ndarray, d_Q: np.ndarray, nu_r: np.ndarray) -> np.ndarray:
    """Linear plus diagonal quadratic damping.

    .. math:: D(\\nu_r) = D_L + \\mathrm{diag}(d_Q \\circ |\\nu_r|)

    Fossen (2011) sec. 6.4 (coefficients as non-negative magnitudes).
    """
    return D_L + np.diag(d_Q * np.abs(nu_r))


def damping(nu: np.ndarray, nu_c: np.ndarray, params: VehicleParameters) -> np.ndarray:
    """Damping matrix at the relative velocity, ``D(nu - nu_c)``; see :func:`damping_matrix`."""
    return damping_matrix(params.D_L, params.d_Q, nu - nu_c)


def gvect(W_minus_B: float, rW_minus_rB: np.ndarray, phi: float, theta: float) -> np.ndarray:
    """Restoring forces and moments of a submerged body.

    With ``X, Y, Z = x_g W - x_b B, y_g W - y_b B, z_g W - z_b B``:

    .. math::
        g(\\eta) = \\begin{bmatrix}
        (W-B) s\\theta \\\\ -(W-B) c\\theta s\\phi \\\\ -(W-B) c\\theta c\\phi \\\\
        -Y c\\theta c\\phi + Z c\\theta s\\phi \\\\ Z s\\theta + X c\\theta c\\phi \\\\
        -X c\\theta s\\phi - Y s\\theta \\end{bmatrix}

    Fossen (2011) sec. 4.1 (restoring forces of underwater vehicles, eq. (4.6) in the
    2011 edition); gnc ``gvect``.

    Parameters
    ----------
    W_minus_B : float        weight minus buoyancy [N]
    rW_minus_rB : (3,)       ``r_g W - r_b B`` [N m]
    phi, theta : float       roll, pitch [rad]
    """
    X, Y, Z = (float(x) for x in rW_minus_rB)
    sphi, cphi = np.sin(phi), np.cos(phi)
    sth, cth = np.sin(theta), np.cos(theta)
    return np.array([
        W_minus_B * sth,
        -W_minus_B * cth * sphi,
        -W_minus_B * cth * cphi,
        -Y * cth * cphi + Z * cth * sphi,
        Z * sth + X * cth * cphi,
        -X * cth * sphi - Y * sth,
    ])


def restoring(eta: np.ndarray, params: VehicleParameters) -> np.ndarray:
    """``g(eta)`` from theta-decoded parameters; see :func:`gvect`."""
    return gvect(params.W_minus_B, params.rW_minus_rB, float(eta[3]), float(eta[4]))


def _velocity_terms(eta, nu, nu_c, params, g=None) -> tuple[np.ndarray, np.ndarray]:
    """``n(eta, nu) = C_RB(nu) nu + C_A(nu_r) nu_r + D(nu_r) nu_r + g(eta)`` and ``nu_c_dot``
    (``g``: the restoring force, default g(eta) of the Euler angles)."""
    nu_r = nu - nu_c
    C_RB = m2c(params.M_RB, nu)
    C_A = m2c(params.M_A, nu_r)
    D = damping_matrix(params.D_L, params.d_Q, nu_r)
    n = C_RB @ nu + (C_A + D) @ nu_r + (restoring(eta, params) if g is None else g)
    return n, nu_c_dot(nu, nu_c)


def inverse_dynamics(eta: np.ndarray, nu: np.ndarray, nu_dot: np.ndarray, nu_c: np.ndarray,
                     params: VehicleParameters) -> np.ndarray:
    """Generalised force needed for a given acceleration.

    .. math::
        \\tau = M_{RB}\\dot\\nu + C_{RB}(\\nu)\\nu + M_A\\dot\\nu_r + C_A(\\nu_r)\\nu_r
        + D(\\nu_r)\\nu_r + g(\\eta),\\qquad \\dot\\nu_r = \\dot\\nu - \\dot\\nu_c

    Fossen (2011) sec. 10.3 (equations of motion in relative velocity).

    Parameters
    ----------
    eta : (6,)     NED position [m] and Euler angles [rad]
    nu : (6,)      body velocity
    nu_dot : (6,)  body acceleration
    nu_c : (6,)    current velocity in the body frame (angular part normally 0)
    params : VehicleParameters
    """
    n, ncd = _velocity_terms(eta, nu, nu_c, params)
    return params.M_RB @ nu_dot + params.M_A @ (nu_dot - ncd) + n


def forward_dynamics(eta: np.ndarray, nu: np.ndarray, tau: np.ndarray, nu_c: np.ndarray,
                     params: VehicleParameters, g=None) -> np.ndarray:
    """Acceleration produced by a generalised force (solves the linear system, no M^-1).

    .. math::
        (M_{RB} + M_A)\\dot\\nu = \\tau - C_{RB}(\\nu)\\nu - C_A(\\nu_r)\\nu_r - D(\\nu_r)\\nu_r
        - g(\\eta) + M_A\\dot\\nu_c

    Fossen (2011) sec. 10.3, solved for ``nu_dot``; ``nu_c_dot`` depends on ``nu`` only. ``g``:
    the restoring force, default g(eta) of the Euler angles (a quaternion pose passes its own).
    """
    n, ncd = _velocity_terms(eta, nu, nu_c, params, g)
    return np.linalg.solve(params.M_RB + params.M_A, tau - n + params.M_A @ ncd)
