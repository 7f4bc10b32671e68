"""Unit-quaternion kinematics in CasADi SX (Fossen (2011) section 2.2.2), scalar first.

q = [eta; eps] rotates body -> NED: R(q) = I + 2 eta S(eps) + 2 S(eps)^2 (Rquat), and
q_dot = 1/2 T(q) omega with T(q) = [-eps^T; eta I + S(eps)] (Tquat). Nothing here is singular
at any attitude; the formulas hold for any q, and equal the rotation only when |q| = 1.
"""

from __future__ import annotations

import casadi as ca

from codegen.model.kinematics import Smtrx


def Rquat(q) -> ca.SX:
    """Rotation matrix body -> NED of the unit quaternion q (Fossen (2011) (2.72))."""
    S = Smtrx(q[1:4])
    return ca.SX.eye(3) + 2 * q[0] * S + 2 * ca.mtimes(S, S)


def Tquat(q) -> ca.SX:
    """4 x 3 with q_dot = 1/2 Tquat(q) omega, omega the body angular velocity (Fossen (2.78))."""
    return ca.vertcat(-q[1:4].T, q[0] * ca.SX.eye(3) + Smtrx(q[1:4]))


def quat_product(a, b) -> ca.SX:
    """Hamilton product a (x) b: the rotation b, then a (R(a (x) b) = R(a) R(b))."""
    return ca.vertcat(a[0] * b[0] - ca.dot(a[1:4], b[1:4]),
                      a[0] * b[1:4] + b[0] * a[1:4] + ca.cross(a[1:4], b[1:4]))


def quat_conj(q) -> ca.SX:
    """Conjugate [eta; -eps]: the inverse rotation of a unit quaternion."""
    return ca.vertcat(q[0], -q[1:4])


def T_err(q) -> ca.SX:
    """d/dt (2 eps) = T_err(q) omega: eta I + S(eps) (rows 2-4 of Tquat). 2 eps is the attitude
    error of the quaternion law: for small rotations it is the rotation vector."""
    return q[0] * ca.SX.eye(3) + Smtrx(q[1:4])


def T_err_inv(q) -> ca.SX:
    """T_err(q)^-1 in closed form: (eta^2 I + eps eps^T - eta S(eps)) / (eta |q|^2).

    Singular only at eta = 0: a rotation error of exactly 180 deg, never at an attitude."""
    eta, eps = q[0], q[1:4]
    n2 = eta * eta + ca.dot(eps, eps)
    return (eta * eta * ca.SX.eye(3) + ca.mtimes(eps, eps.T) - eta * Smtrx(eps)) / (eta * n2)
