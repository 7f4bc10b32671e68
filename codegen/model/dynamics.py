"""6-DOF vehicle dynamics in CasADi SX (Fossen (2011) chapters 3-8, matrix-sign convention).

    M_RB nu_dot + C_RB(nu) nu + M_A nu_r_dot + C_A(nu_r) nu_r + D(nu_r) nu_r + g(eta) = tau

nu_c is the ocean-current velocity in the body frame, taken constant and irrotational in NED:
its body-frame rate is nu_c_dot = [-omega x v_c; 0], so nu_r = nu - nu_c, nu_r_dot = nu_dot - nu_c_dot.
"""

from __future__ import annotations

import casadi as ca

from codegen.model.kinematics import Smtrx
from codegen.model.parameters import SymbolicParameters


def m2c(M: ca.SX, nu: ca.SX) -> ca.SX:
    """Coriolis-centripetal matrix from a 6x6 mass matrix (Fossen (2011) Theorem 3.2).

    C = [[0, -S(M11 nu1 + M12 nu2)], [-S(M11 nu1 + M12 nu2), -S(M21 nu1 + M22 nu2)]],
    skew-symmetric and linear in M.
    """
    M = 0.5 * (M + M.T)
    nu1, nu2 = nu[0:3], nu[3:6]
    a = ca.mtimes(M[0:3, 0:3], nu1) + ca.mtimes(M[0:3, 3:6], nu2)
    b = ca.mtimes(M[3:6, 0:3], nu1) + ca.mtimes(M[3:6, 3:6], nu2)
    Z = ca.SX(3, 3)
    return ca.vertcat(ca.horzcat(Z, -Smtrx(a)), ca.horzcat(-Smtrx(a), -Smtrx(b)))


def damping(p: SymbolicParameters, nu_r: ca.SX) -> ca.SX:
    """D(nu_r) = D_L + diag(d_Q o |nu_r|) (non-negative magnitudes, matrix sign)."""
    return p.D_L + ca.diag(p.d_Q * ca.fabs(nu_r))


def gvect(p: SymbolicParameters, eta: ca.SX) -> ca.SX:
    """Restoring forces g(eta) (Fossen (2011) (4.6)), with W - B and r_g W - r_b B as parameters."""
    phi, theta = eta[3], eta[4]
    cphi, sphi, cth, sth = ca.cos(phi), ca.sin(phi), ca.cos(theta), ca.sin(theta)
    Wb = p.W_minus_B
    X, Y, Z = p.r_W_minus_r_B[0], p.r_W_minus_r_B[1], p.r_W_minus_r_B[2]
    return ca.vertcat(
        Wb * sth,
        -Wb * cth * sphi,
        -Wb * cth * cphi,
        -Y * cth * cphi + Z * cth * sphi,
        Z * sth + X * cth * cphi,
        -X * cth * sphi - Y * sth,
    )


def gvect_down(p: SymbolicParameters, k: ca.SX) -> ca.SX:
    """g from k = R^T e_3, the NED down axis in the body frame (any attitude representation):
    -[(W - B) k; (r_g W - r_b B) x k]. With R = R_zyx it is gvect: k = [-s_th, c_th s_phi, c_th c_phi]."""
    return -ca.vertcat(p.W_minus_B * k, ca.cross(p.r_W_minus_r_B, k))


def current_rate(nu: ca.SX, nu_c: ca.SX) -> ca.SX:
    """Body-frame rate of a current constant in NED: [-omega x v_c; 0]."""
    return ca.vertcat(-ca.cross(nu[3:6], nu_c[0:3]), ca.SX.zeros(3))


def coriolis(p: SymbolicParameters, nu: ca.SX, nu_c: ca.SX) -> tuple[ca.SX, ca.SX]:
    """(C_RB(nu), C_A(nu_r)): rigid body at the true velocity, added mass at the relative one."""
    return m2c(p.M_RB, nu), m2c(p.M_A, nu - nu_c)


def non_inertial_forces(p: SymbolicParameters, eta, nu, nu_c, g=None) -> ca.SX:
    """C_RB(nu) nu + C_A(nu_r) nu_r + D(nu_r) nu_r + g (default g(eta) of the Euler angles)."""
    nu_r = nu - nu_c
    C_RB, C_A = coriolis(p, nu, nu_c)
    return (ca.mtimes(C_RB, nu) + ca.mtimes(C_A, nu_r)
            + ca.mtimes(damping(p, nu_r), nu_r) + (gvect(p, eta) if g is None else g))


def inverse_dynamics(p: SymbolicParameters, eta, nu, nu_dot, nu_c) -> ca.SX:
    """tau = M_RB nu_dot + M_A nu_r_dot + C_RB(nu) nu + C_A(nu_r) nu_r + D(nu_r) nu_r + g(eta)."""
    nu_r_dot = nu_dot - current_rate(nu, nu_c)
    return (ca.mtimes(p.M_RB, nu_dot) + ca.mtimes(p.M_A, nu_r_dot)
            + non_inertial_forces(p, eta, nu, nu_c))


def forward_dynamics(p: SymbolicParameters, eta, nu, tau, nu_c, g=None) -> ca.SX:
    """nu_dot = M^-1 (tau - C_RB nu - C_A nu_r - D nu_r - g + M_A nu_c_dot), M = M_RB + M_A
    (g: the restoring force, default g(eta); a quaternion plant passes gvect_down's)."""
    rhs = tau - non_inertial_forces(p, eta, nu, nu_c, g) + ca.mtimes(p.M_A, current_rate(nu, nu_c))
    return cholesky_solve(p.M_RB + p.M_A, rhs)


def cholesky_solve(M: ca.SX, b: ca.SX) -> ca.SX:
    """Solve M x = b for symmetric positive-definite M by an unrolled Cholesky factorisation.

    Cheaper than a symbolic QR (~n^3/6 multiplies, n square roots) and without pivoting
    branches, which a mass matrix does not need.
    """
    n = M.shape[0]
    L = [[None] * n for _ in range(n)]
    # 1 / L_jj once per column, as sqrt(1 / s): every other division becomes a product. Written
    # 1 / sqrt(s) it would be an inverse node, which CasADi folds back into x / sqrt(s) at each
    # use (19 more divisions, each ~13 cycles of latency in the factorisation's chain)
    inv_d = [None] * n
    for j in range(n):
        s = M[j, j]
        for k in range(j):
            s = s - L[j][k] * L[j][k]
        inv_d[j] = ca.sqrt(1.0 / s)
        for i in range(j + 1, n):
            s = M[i, j]
            for k in range(j):
                s = s - L[i][k] * L[j][k]
            L[i][j] = s * inv_d[j]
    y = [None] * n
    for i in range(n):
        s = b[i]
        for k in range(i):
            s = s - L[i][k] * y[k]
        y[i] = s * inv_d[i]
    x = [None] * n
    for i in reversed(range(n)):
        s = y[i]
        for k in range(i + 1, n):
            s = s - L[k][i] * x[k]
        x[i] = s * inv_d[i]
    return ca.vertcat(*x)
