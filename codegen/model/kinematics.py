"""Kinematics in CasADi SX: J(eta), its inverse and the time derivative of the inverse.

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


def _blkdiag(a: ca.SX, b: ca.SX) -> ca.SX:
    return ca.diagcat(a, b)


def J(eta: ca.SX) -> ca.SX:
    """J(eta) = blkdiag(R_zyx, T_zyx) (Fossen (2011) (2.40))."""
    return _blkdiag(Rzyx(eta[3], eta[4], eta[5]), Tzyx(eta[3], eta[4]))


def J_inv(eta: ca.SX) -> ca.SX:
    """J^-1(eta) = blkdiag(R^T, T^-1), written in closed form (no symbolic inverse)."""
    return _blkdiag(Rzyx(eta[3], eta[4], eta[5]).T, Tzyx_inv(eta[3], eta[4]))


def J_inv_dot(eta: ca.SX, nu: ca.SX) -> ca.SX:
    """d/dt J^-1(eta(t)) along eta_dot = J(eta) nu.

    Exact: sum_k dJ^-1/deta_k * eta_dot_k, by forward-mode AD (jtimes) of vec(J^-1).
    """
    Ji = J_inv(eta)
    eta_dot = ca.mtimes(J(eta), nu)
    dvec = ca.jtimes(ca.vec(Ji), eta, eta_dot)
    return ca.reshape(dvec, 6, 6)
