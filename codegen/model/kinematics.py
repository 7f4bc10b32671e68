"""Kinematics in CasADi SX of both attitudes: Euler angles (J(eta), its inverse and the time
derivative of the inverse) and the unit quaternion (R(q), T(q), products).

Fossen (2011) section 2.2: eta_dot = J(eta) nu with J = blkdiag(R_zyx, T_zyx).
T_zyx is singular at pitch = +-90 deg (the Euler-angle singularity, paper assumption A9).
"""

from __future__ import annotations

import casadi as ca


def Smtrx(a: ca.SX) -> ca.SX:
    """Skew-symmetric matrix S(a) with S(a) b = a x b (Fossen (2011) (2.10))."""
    return ca.vertcat(
        ca.horzcat(0, -a[2], a[1]),
        ca.horzcat(a[2], 0, -a[0]),
        ca.horzcat(-a[1], a[0], 0),
    )


def Rzyx(phi, theta, psi) -> ca.SX:
    """Rotation body -> NED, R = Rz(psi) Ry(theta) Rx(phi) (Fossen (2011) (2.18))."""
    cphi, sphi = ca.cos(phi), ca.sin(phi)
    cth, sth = ca.cos(theta), ca.sin(theta)
    cpsi, spsi = ca.cos(psi), ca.sin(psi)
    return ca.vertcat(
        ca.horzcat(cpsi * cth, -spsi * cphi + cpsi * sth * sphi, spsi * sphi + cpsi * cphi * sth),
        ca.horzcat(spsi * cth, cpsi * cphi + sphi * sth * spsi, -cpsi * sphi + sth * spsi * cphi),
        ca.horzcat(-sth, cth * sphi, cth * cphi),
    )


def Tzyx(phi, theta) -> ca.SX:
    """Euler-angle rate transform, Theta_dot = T omega (Fossen (2011) (2.29))."""
    cphi, sphi = ca.cos(phi), ca.sin(phi)
    cth, sth = ca.cos(theta), ca.sin(theta)
    return ca.vertcat(
        ca.horzcat(1, sphi * sth / cth, cphi * sth / cth),
        ca.horzcat(0, cphi, -sphi),
        ca.horzcat(0, sphi / cth, cphi / cth),
    )


def Tzyx_inv(phi, theta) -> ca.SX:
    """Inverse of T_zyx: omega = T^-1 Theta_dot (Fossen (2011) (2.28)); defined everywhere."""
    cphi, sphi = ca.cos(phi), ca.sin(phi)
    cth, sth = ca.cos(theta), ca.sin(theta)
    return ca.vertcat(
        ca.horzcat(1, 0, -sth),
        ca.horzcat(0, cphi, cth * sphi),
        ca.horzcat(0, -sphi, cth * cphi),
    )


def Tzyx_inv_dot(phi, theta, phi_dot, theta_dot) -> ca.SX:
    """d/dt T^-1(phi, theta) along the Euler rates (phi_dot, theta_dot): closed form."""
    cphi, sphi = ca.cos(phi), ca.sin(phi)
    cth, sth = ca.cos(theta), ca.sin(theta)
    return ca.vertcat(
        ca.horzcat(0, 0, -cth * theta_dot),
        ca.horzcat(0, -sphi * phi_dot, -sth * sphi * theta_dot + cth * cphi * phi_dot),
        ca.horzcat(0, -cphi * phi_dot, -sth * cphi * theta_dot - cth * sphi * phi_dot),
    )


def J(eta: ca.SX) -> ca.SX:
    """J(eta) = blkdiag(R_zyx, T_zyx) (Fossen (2011) (2.40))."""
    return ca.diagcat(Rzyx(eta[3], eta[4], eta[5]), Tzyx(eta[3], eta[4]))


def J_inv(eta: ca.SX) -> ca.SX:
    """J^-1(eta) = blkdiag(R^T, T^-1), written in closed form (no symbolic inverse)."""
    return ca.diagcat(Rzyx(eta[3], eta[4], eta[5]).T, Tzyx_inv(eta[3], eta[4]))


def J_inv_dot(eta: ca.SX, nu: ca.SX) -> ca.SX:
    """d/dt J^-1(eta(t)) along eta_dot = J(eta) nu.

    Exact: sum_k dJ^-1/deta_k * eta_dot_k, by forward-mode AD (jtimes) of vec(J^-1).
    """
    Ji = J_inv(eta)
    eta_dot = ca.mtimes(J(eta), nu)
    dvec = ca.jtimes(ca.vec(Ji), eta, eta_dot)
    return ca.reshape(dvec, 6, 6)


# --- unit quaternion, scalar first: q = [eta; eps] rotates body -> NED (Fossen (2011) 2.2.2) ----
# Nothing here is singular at any attitude; the formulas hold for any q, and equal the rotation
# only when |q| = 1.

def Rquat(q) -> ca.SX:
    """Rotation matrix body -> NED of the unit quaternion q: I + 2 eta S(eps) + 2 S(eps)^2
    (Fossen (2011) (2.72))."""
    S = Smtrx(q[1:4])
    return ca.SX.eye(3) + 2 * q[0] * S + 2 * ca.mtimes(S, S)


def Tquat(q) -> ca.SX:
    """4 x 3 with q_dot = 1/2 Tquat(q) omega, omega the body angular velocity (Fossen (2.78))."""
    return ca.vertcat(-q[1:4].T, T_err(q))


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


# --- the pose of either attitude: [p; Euler angles] (6) or [p; q] (7) --------------------------

def rotation(pose, attitude: str) -> ca.SX:
    """R body -> NED of a pose; a quaternion pose's q is taken as q / |q| (a rotation also at RK4
    stages off the unit sphere)."""
    if attitude == "quaternion":
        return Rquat(pose[3:7] / ca.norm_2(pose[3:7]))
    return Rzyx(pose[3], pose[4], pose[5])


def pose_rate(pose, nu, attitude: str) -> ca.SX:
    """d/dt of a pose under the body velocity nu: J(eta) nu, or [R(q) v; 1/2 T(q) omega]
    (q_dot keeps |q| in continuous time)."""
    if attitude == "quaternion":
        return ca.vertcat(ca.mtimes(rotation(pose, attitude), nu[0:3]),
                          0.5 * ca.mtimes(Tquat(pose[3:7]), nu[3:6]))
    return ca.mtimes(J(pose), nu)
