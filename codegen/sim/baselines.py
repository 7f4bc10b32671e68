"""The laws people fly today, on the controller interface of codegen/sim/controller.py, each
written from its published description. Their equations, sources, simplifications and the
notation (e, e', nu_d, M_d, tau_max; hats: codegen.sim.controller.VehicleModel):
docs/compare.md, "The laws".
"""

from __future__ import annotations

import numpy as np

from codegen.sim.controller import Law, errors

LIN, ROT = slice(0, 3), slice(3, 6)


def _per_dof(lin: float, rot: float) -> np.ndarray:
    return np.array([lin] * 3 + [rot] * 3, float)


def _alpha(dt: float, hz: np.ndarray) -> np.ndarray:
    """ArduPilot's first-order low-pass coefficient dt / (dt + 1/(2 pi f)); 1 (no filter) at f = 0."""
    hz = np.asarray(hz, float)
    return np.where(hz > 0, dt / (dt + 1.0 / (2 * np.pi * np.where(hz > 0, hz, 1.0))), 1.0)


class PID:
    """AC_PID on a vector of axes (ArduPilot libraries/AC_PID/AC_PID.cpp, update_all/update_i)."""

    def __init__(self, kp, ki, kd, imax, filt_e_hz, filt_d_hz, dt):
        self.kp, self.ki, self.kd = (np.asarray(k, float) for k in (kp, ki, kd))
        self.imax, self.dt = np.asarray(imax, float), float(dt)
        self.alpha_e, self.alpha_d = _alpha(dt, filt_e_hz), _alpha(dt, filt_d_hz)
        n = self.kp.size
        self.integrator, self.error, self.derivative = np.zeros(n), np.zeros(n), np.zeros(n)
        self.started = False

    def update(self, error, limited: bool) -> np.ndarray:
        error = np.asarray(error, float)
        if not self.started:           # reset: the filters start at the first error
            self.error, self.derivative, self.started = error.copy(), np.zeros_like(error), True
        else:
            last = self.error
            self.error = last + self.alpha_e * (error - last)
            self.derivative = self.derivative + self.alpha_d * ((self.error - last) / self.dt
                                                                - self.derivative)
        # update_i: while limited, the integrator may only shrink
        grow = (not limited) | ((self.integrator > 0) & (self.error < 0)) | ((self.integrator < 0) & (self.error > 0))
        stepped = np.clip(self.integrator + self.error * self.ki * self.dt, -self.imax, self.imax)
        self.integrator = np.where(self.ki != 0, np.where(grow, stepped, self.integrator), 0.0)
        return self.kp * self.error + self.integrator + self.kd * self.derivative

    def state(self) -> np.ndarray:
        return np.concatenate([self.integrator, self.error, self.derivative])

    def set_state(self, x) -> None:
        n = self.kp.size
        self.integrator, self.error, self.derivative = (np.array(x[i * n:(i + 1) * n], float) for i in range(3))
        self.started = True


class ArduSub(Law):
    """ArduPilot's cascade (AC_PosControl, AC_AttitudeControl, AC_PID): position P -> velocity
    PID (NED), angle P -> body-rate PID, times M_d, plus a fixed hover throttle."""

    name = "ardusub"
    # tuned: position / angle P [1/s], velocity / rate P [1/s] (start: ArduSub's stock gains,
    # the rate P as ATC_RAT_RLL_P = 0.135 of the full output per rad/s); the rest: ArduSub's defaults
    GAINS = {"pos_p": 1.0, "vel_p": 1.0, "ang_p": 6.0, "rate_p": 8.0}
    I_RATIO = np.array([0.5, 0.5, 0.5, 0.09 / 0.135, 0.09 / 0.135, 0.018 / 0.18])  # VELXY, RAT_*: I/P
    D_RATIO = np.array([0, 0, 0, 0.0036 / 0.135, 0.0036 / 0.135, 0])
    IMAX_ACCEL = 10.0                                   # m/s^2, VELXY_IMAX 1000 cm/s^2
    IMAX_FRACTION = np.array([0.444, 0.444, 0.222])     # ATC_RAT_RLL/PIT/YAW_IMAX of the output
    FILT_E = np.array([5.0, 5.0, 5.0, 0.0, 0.0, 5.0])   # Hz, VEL*_FLTE; RAT_YAW_FLTE
    FILT_D = np.array([5.0, 5.0, 5.0, 30.0, 30.0, 0.0])  # Hz, VEL*_FLTD; RAT_RLL/PIT_FLTD

    def reset(self, model, adaptive=True):
        super().reset(model, adaptive)
        g = self.gains
        self.p = _per_dof(g["pos_p"], g["ang_p"])
        kp = _per_dof(g["vel_p"], g["rate_p"])
        imax = np.concatenate([[self.IMAX_ACCEL] * 3,
                               self.IMAX_FRACTION * model.tau_max[ROT] / model.M_diag[ROT]])
        self.pid = PID(kp, kp * self.I_RATIO, kp * self.D_RATIO, imax, self.FILT_E, self.FILT_D,
                       model.period)
        hover = model.restoring(np.zeros(6))
        self.hover = np.array([0, 0, hover[2], 0, 0, 0])  # MOT_THST_HOVER: fixed, body z

    def wrench(self, eta, nu, x_r, xr_dot, xr_ddot, limited):
        e, e_dot, J, J_inv, _ = errors(self.model, eta, nu, x_r, xr_dot)
        v_ned = (J @ nu)[LIN]
        v_target = xr_dot[LIN] - self.p[LIN] * e[LIN]
        rate_target = J_inv[ROT, ROT] @ (xr_dot[ROT] - self.p[ROT] * e[ROT])
        accel = self.pid.update(np.concatenate([v_target - v_ned, rate_target - nu[ROT]]), limited)
        accel[LIN] += xr_ddot[LIN]                         # AC_PosControl's acceleration feed-forward
        body = np.concatenate([J[LIN, LIN].T @ accel[LIN], accel[ROT]])
        return self.model.M_diag * body + self.hover

    def state(self):
        return self.pid.state()

    def set_state(self, x):
        self.pid.set_state(x)


class FossenPID(Law):
    """Fossen's nonlinear MIMO PID for dynamic positioning with restoring compensation,
    tau = g_hat(eta) - J^T (K_p e + K_i z) - K_d (nu - nu_d), z' = e (no anti-windup)."""

    name = "fossen"
    GAINS = {"wn_lin": 0.8, "wn_rot": 4.0, "zeta": 1.0}    # rad/s, rad/s, - (a start inside the limits)

    def reset(self, model, adaptive=True):
        super().reset(model, adaptive)
        wn = _per_dof(self.gains["wn_lin"], self.gains["wn_rot"])
        self.Kp = model.M_diag * wn ** 2
        self.Kd = model.M_diag * 2 * self.gains["zeta"] * wn
        self.Ki = self.Kp * wn / 10
        self.z = np.zeros(6)

    def wrench(self, eta, nu, x_r, xr_dot, xr_ddot, limited):
        e, _, J, J_inv, _ = errors(self.model, eta, nu, x_r, xr_dot)
        tau = (self.model.restoring(eta) - J.T @ (self.Kp * e + self.Ki * self.z)
               - self.Kd * (nu - J_inv @ xr_dot))
        self.z = self.z + self.model.period * e             # z[k+1] = z[k] + h e[k]
        return tau

    def state(self):
        return self.z.copy()

    def set_state(self, x):
        self.z = np.array(x, float)


class SlidingMode(Law):
    """uuv_simulator's model-based sliding-mode controller: s = nu - nu_r, nu_r = J^-1 (x_r' -
    lambda e), tau = M_hat nu_r' + C_hat(nu) nu + D_hat(nu) nu + g_hat(eta) - k s
    - rho (2/pi) atan(c s)."""

    name = "smc"
    # lambda [rad/s]; k = kappa M_d [1/s]; rho = rho_frac tau_max; c: uuv's default slopes
    GAINS = {"lambda_lin": 0.5, "lambda_rot": 2.0, "kappa": 0.5, "rho_frac": 0.005}  # a start inside the limits
    C = np.array([50.0, 50.0, 50.0, 1.0, 1.0, 1.0])      # s/m, s/rad: boundary layer 1/c

    def reset(self, model, adaptive=True):
        super().reset(model, adaptive)
        g = self.gains
        self.lam = _per_dof(g["lambda_lin"], g["lambda_rot"])
        self.k = g["kappa"] * model.M_diag
        self.rho = g["rho_frac"] * model.tau_max

    def wrench(self, eta, nu, x_r, xr_dot, xr_ddot, limited):
        m = self.model
        e, e_dot, J, J_inv, J_inv_dot = errors(m, eta, nu, x_r, xr_dot)
        w = xr_dot - self.lam * e
        s = nu - J_inv @ w
        accel = J_inv @ (xr_ddot - self.lam * e_dot) + J_inv_dot @ w     # d/dt nu_r
        equivalent = m.M @ accel + m.coriolis(nu) @ nu + m.damping(nu) @ nu + m.restoring(eta)
        return equivalent - self.k * s - self.rho * (2 / np.pi) * np.arctan(self.C * s)


BASELINES = {cls.name: cls for cls in (ArduSub, FossenPID, SlidingMode)}
