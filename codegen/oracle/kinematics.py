"""Oracle kinematics: rotation, Euler-rate transform and the 6-DOF Jacobian J(eta).

Written from Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control* (2011),
chapter 2, in numpy. Deliberately takes other computational routes than the CasADi model:

- ``J_inv`` is ``blkdiag(R^T, T^-1)`` with T^-1 built from the definition of the Euler rates
  (products of the elementary rotations), not the textbook closed form the model writes; a
  numerical ``inv(J)`` loses ~1e-11 relative near pitch +-90 deg, where T is ill-conditioned,
  which is too coarse for a 1e-12 witness;
- ``J_inv_dot`` differentiates those products (``dR/dt = R S(omega)``) instead of writing out
  the derivative entry by entry. tests/test_oracle.py checks both against sympy's LU inverse
  of T and its derivative, and against finite differences.

Conventions: NED earth frame, body x forward / y starboard / z down,
``eta = [x y z phi theta psi]``, ``nu = [u v w p q r]``, SI units, angles in rad.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["DOF_NAMES", "Smtrx", "Rzyx", "Tzyx", "T_inv", "J", "J_inv", "J_inv_dot", "ssa",
           "quat_mult", "quat_conj", "Rquat", "Tquat", "euler_to_quat", "quat_to_euler"]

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

    Fossen (2011) sec. 2.2.1. R^-1 = R^T (orthonormal); T^-1 from the definition of the Euler
    rates (:func:`T_inv`): no division, so well conditioned up to the singularity, unlike
    ``inv(J)``.
    """
    phi, theta, psi = float(eta[3]), float(eta[4]), float(eta[5])
    out = np.zeros((6, 6))
    out[0:3, 0:3] = Rzyx(phi, theta, psi).T
    out[3:6, 3:6] = T_inv(phi, theta)
    return out


def _Rx(phi: float) -> np.ndarray:
    c, s = math.cos(phi), math.sin(phi)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _Ry(theta: float) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


_E1, _E2, _E3 = np.eye(3)


def T_inv(phi: float, theta: float) -> np.ndarray:
    """``[p, q, r] = T_inv(phi, theta) [phi_dot, theta_dot, psi_dot]``, from what the zyx Euler
    rates are: each turns about its own intermediate axis, carried into body axes,

    .. math:: \\omega = \\dot\\phi e_1 + \\dot\\theta R_x^T e_2 + \\dot\\psi R_x^T R_y^T e_3,

    so the columns of T^-1 are e_1, R_x(phi)^T e_2 and R_x(phi)^T R_y(theta)^T e_3 (Fossen (2011)
    sec. 2.2.1): products of the elementary rotations, never the closed form the model writes.
    """
    Rx_T = _Rx(phi).T
    return np.column_stack([_E1, Rx_T @ _E2, Rx_T @ (_Ry(theta).T @ _E3)])


def J_inv_dot(eta: np.ndarray, nu: np.ndarray) -> np.ndarray:
    """Time derivative of ``J^-1(eta(t))`` along ``eta_dot = J(eta) nu``.

    .. math::
        \\frac{d}{dt} R^T = -S(\\omega) R^T, \\qquad
        \\frac{d}{dt} T^{-1} = [0,\\; -\\dot\\phi S(e_1) R_x^T e_2,\\;
        -\\dot\\phi S(e_1) R_x^T R_y^T e_3 - \\dot\\theta R_x^T S(e_2) R_y^T e_3]

    from ``dR/dt = R S(omega)`` and ``dR_x/dt = R_x S(e_1) phi_dot``, ``dR_y/dt = R_y S(e_2)
    theta_dot`` (Fossen (2011) sec. 2.2), with the Euler rates ``T(phi, theta) omega``.
    Depends on the Euler angles of ``eta`` and on the angular velocity ``nu[3:6]`` only.
    """
    phi, theta, psi = float(eta[3]), float(eta[4]), float(eta[5])
    omega = np.asarray(nu[3:6], dtype=float)
    phi_dot, theta_dot, _ = Tzyx(phi, theta) @ omega
    Rx_T, Ry_T_e3 = _Rx(phi).T, _Ry(theta).T @ _E3
    S1 = Smtrx(_E1)
    out = np.zeros((6, 6))
    out[0:3, 0:3] = -Smtrx(omega) @ Rzyx(phi, theta, psi).T
    out[3:6, 3:6] = np.column_stack([
        np.zeros(3),
        -phi_dot * (S1 @ (Rx_T @ _E2)),
        -phi_dot * (S1 @ (Rx_T @ Ry_T_e3)) - theta_dot * (Rx_T @ (Smtrx(_E2) @ Ry_T_e3)),
    ])
    return out


def ssa(angle):
    """Smallest signed angle: wrap ``angle`` [rad] to the interval ``(-pi, pi]``.

    .. math:: \\mathrm{ssa}(x) = \\pi - ((\\pi - x) \\bmod 2\\pi)

    Fossen (2011) gnc ``ssa`` (here with the closed end at ``+pi``, as the design
    requires yaw errors in ``(-pi, pi]``). Works elementwise on arrays.
    """
    wrapped = np.pi - np.mod(np.pi - np.asarray(angle, dtype=float), 2.0 * np.pi)
    return float(wrapped) if np.ndim(wrapped) == 0 else wrapped


# --- unit quaternion, scalar first, q rotates body -> NED (Fossen (2011) 2.2.2) ---------------

def quat_mult(a, b) -> np.ndarray:
    """Hamilton product a (x) b, R(a (x) b) = R(a) R(b)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return np.r_[a[0] * b[0] - a[1:] @ b[1:], a[0] * b[1:] + b[0] * a[1:] + np.cross(a[1:], b[1:])]


def quat_conj(q) -> np.ndarray:
    q = np.asarray(q, dtype=float)
    return np.r_[q[0], -q[1:]]


def Rquat(q) -> np.ndarray:
    """R = I + 2 eta S(eps) + 2 S(eps)^2 (Fossen (2011) (2.72))."""
    q = np.asarray(q, dtype=float)
    S = Smtrx(q[1:])
    return np.eye(3) + 2 * q[0] * S + 2 * S @ S


def Tquat(q) -> np.ndarray:
    """q_dot = 1/2 Tquat(q) omega (4 x 3)."""
    q = np.asarray(q, dtype=float)
    return np.vstack([-q[1:], q[0] * np.eye(3) + Smtrx(q[1:])])


def euler_to_quat(phi: float, theta: float, psi: float) -> np.ndarray:
    """Unit quaternion of R_zyx(phi, theta, psi), scalar part >= 0; defined at every pitch."""
    cr, sr = np.cos(phi / 2), np.sin(phi / 2)
    cp, sp = np.cos(theta / 2), np.sin(theta / 2)
    cy, sy = np.cos(psi / 2), np.sin(psi / 2)
    q = np.array([cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
                  cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy])
    return q if q[0] >= 0 else -q


def quat_to_euler(q) -> np.ndarray:
    """(phi, theta, psi) of a unit quaternion, or of each row of an (n, 4) array; at pitch +-90 deg
    roll and yaw are not separable (the Euler singularity), and roll is returned as 0."""
    q = np.asarray(q, dtype=float)
    w, x, y, z = np.moveaxis(q / np.linalg.norm(q, axis=-1, keepdims=True), -1, 0)
    # the entries of Rquat(q) that the angles need
    r00, r01, r10, r11 = 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * y + w * z), 1 - 2 * (x * x + z * z)
    r20, r21, r22 = 2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)
    # atan2 of the bottom row: full precision near +-90 deg, where arcsin(R[2, 0]) loses half
    theta = np.arctan2(-r20, np.hypot(r21, r22))
    pole = np.abs(r20) > 1 - 1e-12
    phi = np.where(pole, 0.0, np.arctan2(r21, r22))
    psi = np.where(pole, np.arctan2(-r01, r11), np.arctan2(r10, r00))
    return np.stack([phi, theta, psi], axis=-1)
