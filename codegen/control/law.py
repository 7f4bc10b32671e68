"""The paper's control law, regressor, adaptive law and Lyapunov functions in CasADi SX, written
once for both attitudes (the tracking errors, J and R come from control/attitude.py). The
equations, in the body frame with the paper's numbers, are in docs/design.md, "The control law";
the bias group in docs/controller.md, "Adaptive bias".
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from codegen.model import dynamics
from codegen.model.parameters import mass_and_damping, theta_layout, unpack
from codegen.control.attitude import ATTITUDES, Errors
from codegen.control.authority import pure_wrench
from codegen.control.base import base_parameters, with_bias
from codegen.control.bounds import bias_box, physical_bounds, sizes
from codegen.control.gains import optimal_gains
from codegen.errors import InputError, SpecError

STATE = ("eta", "nu", "x_r", "xr_dot", "xr_ddot")   # the law's inputs besides the estimates


def psi_b(err: Errors) -> ca.SX:
    """blkdiag(R^T, I3): how the bias b (NED force, body moment) enters the body dynamics."""
    return ca.diagcat(err.R.T, ca.SX.eye(3))


class ControlModel:
    """Symbolic controller of one vehicle: gains, base parameters, law, adaptation, Lyapunov."""

    def __init__(self, spec):
        if spec.control is None:
            raise InputError(f"{spec.name}: the spec has no [control] table")
        c = spec.control
        self.spec = spec
        self.gains = optimal_gains(c.r, c.q1, c.q2)
        self.layout = theta_layout(spec)
        self.attitude = ATTITUDES[c.attitude]
        self.sym = {k: ca.SX.sym(k, 6 if k == "nu" else self.attitude.ports[k].shape[0])
                    for k in STATE}
        self.theta_sym = ca.SX.sym("theta", self.layout.size)
        states = [self.sym[k] for k in STATE]
        self.err = self.attitude.errors(self.gains.t11, self.gains.T12, *states)
        self.psi_full = ca.jacobian(self._h(self.theta_sym), self.theta_sym)
        self.base = base_parameters(ca.Function("psi_full", states, [self.psi_full]),
                                    self.layout.names)
        self.psi = self.psi_full[:, list(self.base.columns)]
        if "bias" in c.adapt:
            self.base = with_bias(self.base)
            self.psi = ca.horzcat(self.psi, -psi_b(self.err))
        self.theta_b_nominal = self.base.P @ self.layout.nominal
        # the size of each base parameter in its own units (control/bounds.py): the gain
        # normalisation of (26) and the width of the bounds of zero entries; the bias entries'
        # from the thrust the allocation gives (never estimate a bias the thrusters cannot cancel)
        self.scale = sizes(self.base.names, self.theta_b_nominal, spec.W,
                           bias_box(*pure_wrench(spec), "restoring" in c.adapt))
        # K_theta = diag(K_group / scale^2): K_group is the gain on the relative error theta_i/scale_i,
        # so one number per group serves parameters of very different size (kg vs kg m^2).
        self.gamma = np.array([s * s / c.K_theta[g] if g in c.adapt else 0.0
                               for s, g in zip(self.scale, self.base.groups)])
        self.lower, self.upper = self._bounds(c.bounds or {})

    # -- parameters ---------------------------------------------------------------------------
    def _bounds(self, user: dict):
        """Projection bounds that keep the estimates physical (control/bounds.py), with the
        spec's per-parameter [min, max]; the nominal (true) value must lie inside, or projection
        would pull the estimate away from the truth (and void V_e's decrease)."""
        missing = sorted(n for n in user if n not in self.base.names)
        if missing:
            raise SpecError([f"control.bounds.{n}: not a base parameter of this spec (bias "
                             "bounds need \"bias\" in control.adapt)" for n in missing],
                            self.spec.path)
        lower, upper, problems = physical_bounds(self.base.names, self.theta_b_nominal, self.scale,
                                                 self.spec.control.bounds_percent, user)
        for name, (lo, hi) in sorted(user.items()):
            v = self.theta_b_nominal[self.base.names.index(name)]
            if not lo <= v <= hi:
                problems.append(f"control.bounds.{name}: must contain the nominal value {v:.6g} "
                                f"(got [{lo:g}, {hi:g}])")
        if problems:
            raise SpecError(problems, self.spec.path)
        return lower, upper

    def unpack_base(self, theta_b):
        """M (6x6), D_L and d_Q from a base vector (names M_ij, DL_*, DQ_*)."""
        return mass_and_damping(self.base.names, theta_b, "M")

    # -- the law ------------------------------------------------------------------------------
    def _h(self, theta):
        """psi_q theta = (1/t11)(M s_q_dot + C(nu) s_q + D(nu) s_q) + g (18), linear in theta."""
        p, nu, err = unpack(self.layout, theta), self.sym["nu"], self.err
        M = p.M_RB + p.M_A
        C = dynamics.m2c(M, nu)
        D = dynamics.damping(p, nu)
        return (ca.mtimes(M, err.s_q_dot) + ca.mtimes(C, err.s_q) + ca.mtimes(D, err.s_q)) \
            * (1 / self.gains.t11) + self.attitude.restoring(p, self.sym["eta"], err)

    def tau(self, theta_hat):
        """(19)-(20): tau = psi_q theta_hat + u_q*, u_q* = -(1/t11) J^T R^-1 sigma, with psi_q
        theta_hat evaluated as h(theta) at the base entries (h is linear in theta, the other
        columns at zero): no 6 x n_b regressor is formed, which halves the operations of the law.
        The bias entries enter through -psi_b."""
        # products with the reciprocals of the constant gains, not divisions by them
        u_star = -ca.mtimes(self.err.J.T, self.err.sigma * ca.DM(1 / self.gains.r)) * (1 / self.gains.t11)
        n_theta = len(self.base.columns)
        theta = ca.SX.zeros(self.layout.size)   # the base entries in their columns, 0 elsewhere
        theta[list(self.base.columns)] = theta_hat[0:n_theta]
        tau = self._h(theta) + u_star
        if self.base.names[n_theta:]:
            tau -= ca.mtimes(psi_b(self.err), theta_hat[n_theta:])
        return tau

    def psi_T_sigma_q(self):
        """psi_q^T sigma_q as the gradient of the scalar sigma_q^T h(theta) (reverse mode: about
        the cost of h itself, against 6 n_b products for the regressor's transpose)."""
        theta = self.theta_sym
        phi = ca.dot(self.err.sigma_q, self._h(theta))
        out = ca.gradient(phi, theta)[list(self.base.columns)]
        if len(self.base.names) > len(self.base.columns):
            out = ca.vertcat(out, -ca.mtimes(psi_b(self.err).T, self.err.sigma_q))
        return out

    def theta_hat_dot(self, theta_hat, projection: bool):
        """(27): theta_hat_dot = -t11 Gamma psi_q^T J^-1 sigma, Gamma = K_theta^-1 (0 for known
        parameters; t11 makes dV_e/dt = -L exact); optional projection."""
        rate = -self.gains.t11 * ca.DM(self.gamma) * self.psi_T_sigma_q()
        if not projection:
            return rate
        out = []
        for k in range(rate.shape[0]):
            stop = ca.logic_or(ca.logic_and(theta_hat[k] >= self.upper[k], rate[k] > 0),
                               ca.logic_and(theta_hat[k] <= self.lower[k], rate[k] < 0))
            out.append(ca.if_else(stop, 0, rate[k]))
        return ca.vertcat(*out)

    def v_and_l(self, theta_b, nu, e, e_dot, sigma, sigma_q):
        """V = 1/2 sigma_q^T M sigma_q + 1/2 e^T K e (12) and L = 1/2 (q1 e_dot^T e_dot + e^T Q2 e)
        + 1/2 sigma^T R^-1 sigma + sigma_q^T D(nu) sigma_q (11), with M, D from theta_b."""
        g = self.gains
        M, D_L, d_Q = self.unpack_base(theta_b)
        D = D_L + ca.diag(d_Q * ca.fabs(nu))
        V = 0.5 * ca.dot(sigma_q, ca.mtimes(M, sigma_q)) + 0.5 * ca.dot(e, ca.mtimes(ca.DM(g.K), e))
        L = (0.5 * (g.q1 * ca.dot(e_dot, e_dot) + ca.dot(e, ca.DM(g.q2) * e))
             + 0.5 * ca.dot(sigma, sigma * ca.DM(1 / g.r))
             + ca.dot(sigma_q, ca.mtimes(D, sigma_q)))
        return V, L

    def diagnostics(self, nu, e, sigma, sigma_q, theta_b):
        """V (12), L (11) from values the tick already has: e_dot = (sigma - T12 e) / t11, no
        trigonometry (the loop computes them off the hot path)."""
        e_dot = (sigma - ca.DM(self.gains.T12) * e) * (1 / self.gains.t11)
        return self.v_and_l(theta_b, nu, e, e_dot, sigma, sigma_q)

    def lyapunov(self, theta_b, theta_hat):
        """V (12), L (11) and V_e = V + 1/2 theta_tilde^T K_theta theta_tilde (26) over the adapted
        parameters, theta_tilde = theta_hat - theta_b, with M, D from theta_b (the true ones)."""
        err = self.err
        V, L = self.v_and_l(theta_b, self.sym["nu"], err.e, err.e_dot, err.sigma, err.sigma_q)
        adapted = self.gamma > 0
        K_theta = np.where(adapted, 1.0 / np.where(adapted, self.gamma, 1.0), 0.0)
        tilde = theta_hat - theta_b
        return V, L, V + 0.5 * ca.dot(tilde, ca.DM(K_theta) * tilde)
