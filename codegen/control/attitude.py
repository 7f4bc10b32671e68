"""The attitude axis of the controller: everything the law's two attitude representations do
differently, behind one small interface (docs/design.md, "The attitude axis"; the quaternion
law's equations and why they hold, its singularity at a 180 deg error and the sign of q_e:
"The quaternion law").

* :class:`Euler`: poses [p; Phi] of 6 numbers, Phi = (phi, theta, psi) zyx angles;
  J = blkdiag(R_zyx, T_zyx), singular at pitch +-90 deg; e = eta - x_r with the yaw wrapped.
* :class:`Quaternion`: poses [p; q] of 7 numbers, q the unit quaternion body -> NED, scalar
  first; rates and accelerations of the reference are [NED linear; the reference's body
  angular]. With q_e = q_r^* (x) q = [eta_e; eps_e] (R_e = R_r^T R):

      e     = [p - p_r; 2 eps_e]                 2 eps_e: the rotation vector for small errors
      nu_r  = [R^T pr_dot; R_e^T w_r],   J_q = blkdiag(R(q), T_e),   T_e = eta_e I + S(eps_e)
      e_dot = J_q (nu - nu_r)                    exact: d/dt 2 eps_e = T_e omega_e

Either way the law (control/law.py) is written once over ``errors``: e, e_dot, sigma = t11 e_dot
+ T12 e, sigma_q = J^-1 sigma = t11 nu - s_q, s_q of (21) with its exact time derivative (closed
forms from the measured nu and the reference's accelerations; no measured acceleration), J and R.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from codegen.control import reference
from codegen.facts import ssa
from codegen.model import dynamics, kinematics
from codegen.model.functions import Port


@dataclass(frozen=True)
class Errors:
    e: ca.SX
    e_dot: ca.SX
    sigma: ca.SX
    sigma_q: ca.SX
    s_q: ca.SX
    s_q_dot: ca.SX
    J: ca.SX        # e_dot = J nu - (the reference's part)
    R: ca.SX        # body -> NED


class Euler:
    name, pose = "euler", 6
    error_text = "tracking error eta - x_r, yaw wrapped"

    ports = {   # the pose and reference inputs of the controller functions
        "eta": Port("eta", (6, 1), "m, rad", "NED position and Euler angles (measured)"),
        "x_r": Port("x_r", (6, 1), "m, rad", "reference position (reference model state)"),
        "xr_dot": Port("xr_dot", (6, 1), "m/s, rad/s", "reference velocity (NED, Euler rates)",
                       "zeros"),
        "xr_ddot": Port("xr_ddot", (6, 1), "m/s^2, rad/s^2", "reference acceleration", "zeros"),
        "x_d": Port("x_d", (6, 1), "m, rad", "set-point (yaw wrapped to the nearest equivalent)"),
    }

    def errors(self, t11: float, T12: np.ndarray, eta, nu, x_r, xr_dot, xr_ddot) -> Errors:
        """d/dt R^T = -S(omega) R^T, so the linear half of s_q_dot is R^T a_dot - omega x s_q;
        the angular half takes d/dt T^-1 along the Euler rates T omega."""
        phi, theta = eta[3], eta[4]
        R = kinematics.Rzyx(phi, theta, eta[5])
        T = kinematics.Tzyx(phi, theta)
        T_inv = kinematics.Tzyx_inv(phi, theta)
        omega = nu[3:6]
        T12 = ca.DM(T12)
        d = eta - x_r
        e = ca.vertcat(d[0:5], ssa(d[5], ca))
        Theta_dot = ca.mtimes(T, omega)
        e_dot = ca.vertcat(ca.mtimes(R, nu[0:3]), Theta_dot) - xr_dot
        sigma = t11 * e_dot + T12 * e
        a = t11 * xr_dot - T12 * e
        a_dot = t11 * xr_ddot - T12 * e_dot
        s_lin, s_ang = ca.mtimes(R.T, a[0:3]), ca.mtimes(T_inv, a[3:6])
        T_inv_dot = kinematics.Tzyx_inv_dot(phi, theta, Theta_dot[0], Theta_dot[1])
        s_q_dot = ca.vertcat(ca.mtimes(R.T, a_dot[0:3]) - ca.cross(omega, s_lin),
                             ca.mtimes(T_inv, a_dot[3:6]) + ca.mtimes(T_inv_dot, a[3:6]))
        s_q = ca.vertcat(s_lin, s_ang)
        return Errors(e, e_dot, sigma, t11 * nu - s_q, s_q, s_q_dot, ca.diagcat(R, T), R)

    def restoring(self, p, eta, err: Errors) -> ca.SX:
        return dynamics.gvect(p, eta)

    reference_step = staticmethod(reference.reference_step)
    reference_accel = staticmethod(reference.reference_accel)
    reference_text = "(9) one exact step of {period:g} s (x_d held), yaw set-point wrapped"


class Quaternion:
    name, pose = "quaternion", 7
    error_text = "tracking error [p - p_r; 2 eps_e]"

    ports = {
        "eta": Port("eta", (7, 1), "m, -", "NED position and unit quaternion body->NED (measured)"),
        "x_r": Port("x_r", (7, 1), "m, -", "reference position and attitude quaternion"),
        "xr_dot": Port("xr_dot", (6, 1), "m/s, rad/s", "reference NED velocity and body rate",
                       "zeros"),
        "xr_ddot": Port("xr_ddot", (6, 1), "m/s^2, rad/s^2", "their derivatives", "zeros"),
        "x_d": Port("x_d", (7, 1), "m, -", "set-point position and attitude quaternion"),
    }

    def errors(self, t11: float, T12: np.ndarray, eta, nu, x_r, xr_dot, xr_ddot) -> Errors:
        """The position half as the Euler law's (R^T a, a = t11 pr_dot - T12 e_p); the attitude
        half with u_r = R_e^T w_r (d/dt R_e^T = -S(omega_e) R_e^T), w = T_e^-1 T12 e_a."""
        q, q_r = eta[3:7], x_r[3:7]
        R = kinematics.Rquat(q)
        q_e = kinematics.quat_product(kinematics.quat_conj(q_r), q)
        R_e = kinematics.Rquat(q_e)
        v, omega = nu[0:3], nu[3:6]
        Tp, Ta = ca.DM(T12[0:3]), ca.DM(T12[3:6])
        T_e, T_e_inv = kinematics.T_err(q_e), kinematics.T_err_inv(q_e)
        eps_e = q_e[1:4]
        e_a = 2 * eps_e
        pr_dot, w_r = xr_dot[0:3], xr_dot[3:6]
        e_p = eta[0:3] - x_r[0:3]
        e_p_dot = ca.mtimes(R, v) - pr_dot
        s_p = ca.mtimes(R.T, t11 * pr_dot - Tp * e_p)
        s_p_dot = ca.mtimes(R.T, t11 * xr_ddot[0:3] - Tp * e_p_dot) - ca.cross(omega, s_p)
        u_r = ca.mtimes(R_e.T, w_r)
        omega_e = omega - u_r
        e_a_dot = ca.mtimes(T_e, omega_e)
        eta_dot = -0.5 * ca.dot(eps_e, omega_e)
        w = ca.mtimes(T_e_inv, Ta * e_a)
        T_e_dot = eta_dot * ca.SX.eye(3) + kinematics.Smtrx(0.5 * e_a_dot)
        w_dot = ca.mtimes(T_e_inv, Ta * e_a_dot - ca.mtimes(T_e_dot, w))
        u_r_dot = ca.mtimes(R_e.T, xr_ddot[3:6]) - ca.cross(omega_e, u_r)
        e = ca.vertcat(e_p, e_a)
        e_dot = ca.vertcat(e_p_dot, e_a_dot)
        s_q = ca.vertcat(s_p, t11 * u_r - w)
        return Errors(e, e_dot, t11 * e_dot + ca.DM(T12) * e, t11 * nu - s_q, s_q,
                      ca.vertcat(s_p_dot, t11 * u_r_dot - w_dot), ca.diagcat(R, T_e), R)

    def restoring(self, p, eta, err: Errors) -> ca.SX:
        return dynamics.gvect_down(p, err.R[2, :].T)     # R^T e_3: NED down in the body frame

    reference_step = staticmethod(reference.sphere_step)
    reference_accel = staticmethod(reference.sphere_accel)
    reference_text = ("one {period:g} s step on the sphere (x_d held): position exact, attitude "
                      "RK4, q_r normalised; turns the short way")


ATTITUDES = {a.name: a for a in (Euler(), Quaternion())}
