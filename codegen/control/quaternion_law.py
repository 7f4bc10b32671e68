"""The optimal/adaptive law with unit-quaternion attitude, in CasADi SX (docs/design.md,
"Quaternion attitude").

The Euler law of control/law.py with J(eta) replaced by a Jacobian that is singular nowhere on
the attitude sphere. State: p (NED) and q (unit quaternion body -> NED, scalar first), nu body.
Reference: p_r, q_r, pr_dot (NED), w_r (the reference's body rate), pr_ddot, w_r_dot.

    q_e   = q_r^* (x) q = [eta_e; eps_e]      the body relative to the reference, R_e = R_r^T R
    e     = [p - p_r; 2 eps_e]                 2 eps_e: the rotation vector for small errors
    nu_r  = [R^T pr_dot; R_e^T w_r],   J_q = blkdiag(R(q), T_e),   T_e = eta_e I + S(eps_e)
    e_dot = J_q (nu - nu_r)                    exact: d/dt 2 eps_e = T_e omega_e, omega_e = omega - R_e^T w_r
    sigma = t11 e_dot + T12 e,   sigma_q = J_q^-1 sigma = t11 nu - s_q,   s_q = t11 nu_r - J_q^-1 T12 e
    tau   = (1/t11)(M s_q_dot + C(nu) s_q + D(nu) s_q) + g(q) + u*,   u* = -(1/t11) J_q^T R^-1 sigma

V = 1/2 sigma_q^T M sigma_q + 1/2 e^T K e and L (the Euler law's (11), (12) with these e, sigma,
sigma_q) satisfy dV/dt = -L exactly, by the same steps: M sigma_q_dot + (C + D) sigma_q =
-J_q^T R^-1 sigma and d/dt e = e_dot. T_e is singular only at eta_e = 0 (a 180 deg error), where
J_q^-1 T12 e = [R^T T12 e_p; 2 T12 eps_e / eta_e] and V grow without bound; q_e and -q_e give the
same law (T_e^-1 and eps_e both change sign), so it always acts along the shorter rotation.
Near zero error e, e_dot and J_q are the Euler law's to first order, so the same weights give
the same loop.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from codegen.control.law import ControlModel
from codegen.model import dynamics
from codegen.model.kinematics import Smtrx
from codegen.model.parameters import unpack
from codegen.model.quaternion import Rquat, T_err, T_err_inv, quat_conj, quat_product

STATE = ("p", "q", "nu", "p_r", "q_r", "pr_dot", "w_r", "pr_ddot", "w_r_dot")
SIZES = {"p": 3, "q": 4, "nu": 6, "p_r": 3, "q_r": 4, "pr_dot": 3, "w_r": 3, "pr_ddot": 3,
         "w_r_dot": 3}


@dataclass(frozen=True)
class QuatErrors:
    e: ca.SX
    e_dot: ca.SX
    sigma: ca.SX
    sigma_q: ca.SX
    s_q: ca.SX
    s_q_dot: ca.SX
    J_q: ca.SX
    R: ca.SX


def quaternion_errors(t11: float, T12: np.ndarray, x: dict) -> QuatErrors:
    """e, e_dot, sigma, sigma_q and s_q with its exact time derivative (closed form, from the
    measured nu and the reference's accelerations; no measured acceleration)."""
    R = Rquat(x["q"])
    q_e = quat_product(quat_conj(x["q_r"]), x["q"])
    R_e = Rquat(q_e)
    v, omega = x["nu"][0:3], x["nu"][3:6]
    Tp, Ta = ca.DM(T12[0:3]), ca.DM(T12[3:6])
    T_e, T_e_inv = T_err(q_e), T_err_inv(q_e)
    eps_e = q_e[1:4]
    e_a = 2 * eps_e
    # position half: as the Euler law's (R^T a, a = t11 pr_dot - T12 e_p)
    e_p = x["p"] - x["p_r"]
    e_p_dot = ca.mtimes(R, v) - x["pr_dot"]
    a_p = t11 * x["pr_dot"] - Tp * e_p
    s_p = ca.mtimes(R.T, a_p)
    s_p_dot = ca.mtimes(R.T, t11 * x["pr_ddot"] - Tp * e_p_dot) - ca.cross(omega, s_p)
    # attitude half: u_r = R_e^T w_r (d/dt R_e^T = -S(omega_e) R_e^T), w = T_e^-1 T12 e_a
    u_r = ca.mtimes(R_e.T, x["w_r"])
    omega_e = omega - u_r
    e_a_dot = ca.mtimes(T_e, omega_e)
    eta_dot = -0.5 * ca.dot(eps_e, omega_e)
    w = ca.mtimes(T_e_inv, Ta * e_a)
    T_e_dot = eta_dot * ca.SX.eye(3) + Smtrx(0.5 * e_a_dot)
    w_dot = ca.mtimes(T_e_inv, Ta * e_a_dot - ca.mtimes(T_e_dot, w))
    u_r_dot = ca.mtimes(R_e.T, x["w_r_dot"]) - ca.cross(omega_e, u_r)
    s_a = t11 * u_r - w
    s_a_dot = t11 * u_r_dot - w_dot
    e = ca.vertcat(e_p, e_a)
    e_dot = ca.vertcat(e_p_dot, e_a_dot)
    sigma = t11 * e_dot + ca.DM(T12) * e
    s_q = ca.vertcat(s_p, s_a)
    J_q = ca.diagcat(R, T_e)
    return QuatErrors(e, e_dot, sigma, t11 * x["nu"] - s_q, s_q, ca.vertcat(s_p_dot, s_a_dot), J_q, R)


class QuaternionLaw:
    """The quaternion variant of a ControlModel: same gains, base parameters theta_b (so
    theta_hat means the same in both variants), adaptation gains and bounds."""

    def __init__(self, cm: ControlModel):
        self.cm = cm
        self.sym = {k: ca.SX.sym(k, n) for k, n in SIZES.items()}
        self.err = quaternion_errors(cm.gains.t11, np.asarray(cm.gains.T12, dtype=float), self.sym)

    def _h(self, theta):
        """(1/t11)(M s_q_dot + C(nu) s_q + D(nu) s_q) + g(q), linear in the full theta."""
        p = unpack(self.cm.layout, theta)
        M = p.M_RB + p.M_A
        nu, err = self.sym["nu"], self.err
        C, D = dynamics.m2c(M, nu), dynamics.damping(p, nu)
        k = err.R[2, :].T                        # R^T e_3: NED down in the body frame
        return (ca.mtimes(M, err.s_q_dot) + ca.mtimes(C, err.s_q) + ca.mtimes(D, err.s_q)) \
            / self.cm.gains.t11 + dynamics.gvect_down(p, k)

    def _psi_b(self):
        return ca.diagcat(self.err.R.T, ca.SX.eye(3))

    def tau(self, theta_hat):
        """The law: h(theta_hat) - psi_b b_hat + u*."""
        g, err = self.cm.gains, self.err
        u_star = -ca.mtimes(err.J_q.T, err.sigma / g.r) / g.t11
        tau = self._h(self.cm.full_theta(theta_hat)) + u_star
        n_theta = len(self.cm.base.columns)
        if len(self.cm.base.names) > n_theta:
            tau -= ca.mtimes(self._psi_b(), theta_hat[n_theta:])
        return tau

    def theta_hat_dot(self):
        """(27) with the quaternion regressor: -t11 Gamma psi_q^T sigma_q (before projection)."""
        theta = self.cm.theta_sym
        phi = ca.dot(self.err.sigma_q, self._h(theta))
        grad = ca.gradient(phi, theta)[list(self.cm.base.columns)]
        if len(self.cm.base.names) > len(self.cm.base.columns):
            grad = ca.vertcat(grad, -ca.mtimes(self._psi_b().T, self.err.sigma_q))
        return -self.cm.gains.t11 * ca.DM(self.cm.gamma) * grad

    def lyapunov(self, theta_b, theta_hat):
        """V, L_q (the forms of (12), (11) with the quaternion errors) and V_e."""
        err = self.err
        V, L = self.cm.v_and_l(theta_b, self.sym["nu"], err.e, err.e_dot, err.sigma, err.sigma_q)
        return V, L, V + self.cm.parameter_energy(theta_b, theta_hat)
