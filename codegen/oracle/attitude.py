"""The oracle's two attitude representations, behind one interface, so that its law
(:mod:`codegen.oracle.law`) and its tick (:mod:`codegen.oracle.tick`) are written once
(docs/design.md, "The attitude axis"). Written from the text, independently of the generator.

* :data:`EULER`: poses ``[x y z phi theta psi]`` (6); ``e = eta - x_r`` (yaw wrapped),
  ``e_dot = J(eta) nu - xr_dot``, ``s_q = J^-1 (t11 xr_dot - T12 e)`` (21); singular within
  pitch_margin of +-90 deg.
* :data:`QUATERNION`: poses ``[p; q]`` (7), q the unit quaternion body -> NED, scalar first; the
  reference's rates are ``[pr_dot (NED); w_r (its body rate)]``. With ``q_e = q_r^* (x) q``:
  ``e = [p - p_r; 2 eps_e]``, ``e_dot = J_q (nu - nu_r)``, ``J_q = blkdiag(R(q), T_e)``,
  ``T_e = eta_e I + S(eps_e)``, ``nu_r = [R^T pr_dot; R_e^T w_r]``; singular nowhere (T_e^-1
  products are numeric solves here). A quaternion with ``||q|^2 - 1|`` beyond the loop's
  tolerance is an invalid input.

``errors`` returns ``e, e_dot, sigma, sigma_q`` and, given the reference's accelerations,
``s_q, s_q_dot`` (all (6,)), with ``J`` and ``R`` (body -> NED).
"""

from __future__ import annotations

import math

import numpy as np

from .dynamics import gvect
from .kinematics import J, J_inv, J_inv_dot, Rquat, Rzyx, Smtrx, Tquat, quat_conj, quat_mult, ssa
from .reference import reference_rhs, reference_step, sphere_accel, sphere_step
from .shapes import as_diag6, as_vec6

__all__ = ["EULER", "QUATERNION", "ATTITUDES", "attitude"]


def _vec(name: str, value, n: int) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.size != n:
        raise ValueError(f"{name} has shape {arr.shape}, expected ({n},)")
    return arr.reshape(n)


def _toward(start, target, step: float, diff=None) -> np.ndarray:
    """The point at most ``step`` from ``start`` on the straight line to ``target`` (its
    difference ``diff`` if given, else target - start); ``target`` itself when it is within the
    step or the step is 0 (no limit)."""
    d = target - start if diff is None else diff
    dist = float(np.linalg.norm(d))
    if step > 0 and dist > step:
        return start + d * (step / dist)
    return np.array(target, dtype=float)


class Euler:
    name, POSE = "euler", 6

    def pose(self, name: str, value) -> np.ndarray:
        return as_vec6(name, value)

    def errors(self, eta, nu, x_r, xr_dot, xr_ddot, t11: float, T12) -> dict:
        eta, nu, x_r, xr_dot = (as_vec6(k, v) for k, v in
                                (("eta", eta), ("nu", nu), ("x_r", x_r), ("xr_dot", xr_dot)))
        T12 = as_diag6("T12", T12)
        e = eta - x_r
        e[5] = ssa(e[5])
        Jm, Ji = J(eta), J_inv(eta)
        e_dot = Jm @ nu - xr_dot
        sigma = t11 * e_dot + T12 * e
        st = {"e": e, "e_dot": e_dot, "sigma": sigma, "sigma_q": Ji @ sigma, "J": Jm, "J_inv": Ji,
              "R": Rzyx(float(eta[3]), float(eta[4]), float(eta[5]))}
        if xr_ddot is not None:
            w = t11 * xr_dot - T12 * e
            st["s_q"] = Ji @ w
            st["s_q_dot"] = (J_inv_dot(eta, nu) @ w
                             + Ji @ (t11 * as_vec6("xr_ddot", xr_ddot) - T12 * e_dot))
        return st

    def restoring_basis(self, eta, st) -> np.ndarray:
        """(6, 4): g at the unit sets of (W - B, r_g W - r_b B); g is linear in them."""
        phi, theta = float(eta[3]), float(eta[4])
        return np.column_stack([gvect(1.0, np.zeros(3), phi, theta),
                                *(gvect(0.0, e, phi, theta) for e in np.eye(3))])

    def restoring(self, rest, eta, st) -> np.ndarray:
        return gvect(float(rest[0]), rest[1:4], float(eta[3]), float(eta[4]))

    def valid(self, pose, tolerance: float) -> bool:
        return True

    def singular(self, eta, pitch_margin: float) -> bool:
        """Pitch within pitch_margin of +-90 deg: T(Theta) blows up there."""
        return abs(math.cos(float(eta[4]))) < math.sin(pitch_margin)

    def normalise(self, pose):
        return pose

    def reference_accel(self, omega, zeta, x_r, xr_dot, x_d):
        return reference_rhs(omega, zeta, x_r, xr_dot, x_d)[1]

    def reference_step(self, omega, zeta, period, x_r, xr_dot, x_d):
        return reference_step(omega, zeta, period, x_r, xr_dot, x_d)

    def govern(self, start, x_d, step: float, turn: float) -> np.ndarray:
        """The governed set-point one period on from ``start`` toward ``x_d``: the position by at
        most ``step`` [m] along the line, the angles by at most ``turn`` [rad] as a vector (the
        yaw difference the short way)."""
        angles = x_d[3:] - start[3:]
        angles[2] = ssa(angles[2])
        return np.r_[_toward(start[:3], x_d[:3], step), _toward(start[3:], x_d[3:], turn, angles)]

    def pose_rate(self, eta, nu) -> np.ndarray:
        return J(eta) @ nu

    def rotation(self, eta) -> np.ndarray:
        return Rzyx(*(float(a) for a in eta[3:6]))


class Quaternion:
    name, POSE = "quaternion", 7

    def pose(self, name: str, value) -> np.ndarray:
        return _vec(name, value, 7)

    def errors(self, eta, nu, x_r, xr_dot, xr_ddot, t11: float, T12) -> dict:
        eta, x_r = _vec("eta", eta, 7), _vec("x_r", x_r, 7)
        nu, xr_dot = _vec("nu", nu, 6), _vec("xr_dot", xr_dot, 6)
        T12 = as_diag6("T12", T12)
        p, q, p_r, q_r, pr_dot, w_r = eta[:3], eta[3:], x_r[:3], x_r[3:], xr_dot[:3], xr_dot[3:]
        R = Rquat(q)
        q_e = quat_mult(quat_conj(q_r), q)
        R_e = Rquat(q_e)
        v, w = nu[:3], nu[3:]
        Tp, Ta = T12[:3], T12[3:]
        e_p = p - p_r
        e_p_dot = R @ v - pr_dot
        eps = q_e[1:]
        T_e = q_e[0] * np.eye(3) + Smtrx(eps)                           # d/dt (2 eps) = T_e w_e
        u_r = R_e.T @ w_r
        w_e = w - u_r
        e_a, e_a_dot = 2 * eps, T_e @ w_e
        e, e_dot = np.r_[e_p, e_a], np.r_[e_p_dot, e_a_dot]
        J_q = np.zeros((6, 6))
        J_q[:3, :3], J_q[3:, 3:] = R, T_e
        g_att = np.linalg.solve(T_e, Ta * e_a)                         # T_e^-1 T12 e_a
        s_q = np.r_[R.T @ (t11 * pr_dot - Tp * e_p), t11 * u_r - g_att]
        sigma = t11 * e_dot + T12 * e
        st = {"e": e, "e_dot": e_dot, "sigma": sigma, "sigma_q": t11 * nu - s_q, "s_q": s_q,
              "J": J_q, "R": R}
        if xr_ddot is not None:
            xr_ddot = _vec("xr_ddot", xr_ddot, 6)
            s_p_dot = R.T @ (t11 * xr_ddot[:3] - Tp * e_p_dot) - np.cross(w, s_q[:3])
            T_e_dot = -0.5 * (eps @ w_e) * np.eye(3) + Smtrx(0.5 * e_a_dot)
            g_att_dot = np.linalg.solve(T_e, Ta * e_a_dot - T_e_dot @ g_att)
            st["s_q_dot"] = np.r_[s_p_dot, t11 * (R_e.T @ xr_ddot[3:] - np.cross(w_e, u_r))
                                  - g_att_dot]
        return st

    def restoring_basis(self, eta, st) -> np.ndarray:
        k = st["R"][2, :]                                     # NED down in the body frame
        return -np.column_stack([np.r_[k, 0.0, 0.0, 0.0],
                                 *(np.r_[0.0, 0.0, 0.0, np.cross(e, k)] for e in np.eye(3))])

    def restoring(self, rest, eta, st) -> np.ndarray:
        k = st["R"][2, :]
        return -np.r_[rest[0] * k, np.cross(rest[1:4], k)]

    def valid(self, pose, tolerance: float) -> bool:
        """||q|^2 - 1| within the tolerance: a quaternion the loop normalises."""
        q = pose[3:]
        return abs(float(q @ q) - 1.0) <= tolerance

    def singular(self, eta, pitch_margin: float) -> bool:
        return False            # no attitude is singular

    def normalise(self, pose):
        return np.r_[pose[:3], pose[3:] / np.sqrt(pose[3:] @ pose[3:])]

    def reference_accel(self, omega, zeta, x_r, xr_dot, x_d):
        return sphere_accel(omega, zeta, x_r[:3], xr_dot[:3], x_r[3:], xr_dot[3:], x_d[:3], x_d[3:])

    def reference_step(self, omega, zeta, period, x_r, xr_dot, x_d):
        p, v, a, q, w, wd = sphere_step(omega, zeta, period, x_r[:3], xr_dot[:3], x_r[3:],
                                        xr_dot[3:], x_d[:3], x_d[3:])
        return np.r_[p, q], np.r_[v, w], np.r_[a, wd]

    def govern(self, start, x_d, step: float, turn: float) -> np.ndarray:
        """As :meth:`Euler.govern`, the attitude along the geodesic: q_g = q (x) r^t with r =
        q^* (x) q_d taken the short way, the rotation angle of r^t at most ``turn``."""
        q, qd = start[3:], x_d[3:]
        r = quat_mult(quat_conj(q), qd)
        r = -r if r[0] < 0 else r
        s = float(np.linalg.norm(r[1:]))
        angle = 2.0 * math.atan2(s, float(r[0]))
        if turn > 0 and angle > turn:
            u = np.r_[math.cos(turn / 2), math.sin(turn / 2) * r[1:] / s]
            g = quat_mult(q, u)
            q_g = g / np.linalg.norm(g)
        else:
            q_g = np.array(qd, dtype=float)
        return np.r_[_toward(start[:3], x_d[:3], step), q_g]

    def pose_rate(self, eta, nu) -> np.ndarray:
        """[R(q / |q|) v; 1/2 T(q) omega]."""
        q = eta[3:]
        return np.r_[Rquat(q / np.linalg.norm(q)) @ nu[:3], 0.5 * Tquat(q) @ nu[3:]]

    def rotation(self, eta) -> np.ndarray:
        return Rquat(eta[3:] / np.linalg.norm(eta[3:]))


EULER, QUATERNION = Euler(), Quaternion()
ATTITUDES = {"euler": EULER, "quaternion": QUATERNION}


def attitude(name_or_attitude) -> Euler | Quaternion:
    """The attitude of a name ("euler", "quaternion") or the attitude itself."""
    if isinstance(name_or_attitude, str):
        if name_or_attitude not in ATTITUDES:
            raise ValueError(f"attitude must be one of {sorted(ATTITUDES)}, got {name_or_attitude!r}")
        return ATTITUDES[name_or_attitude]
    return name_or_attitude
