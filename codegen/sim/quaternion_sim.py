"""Closed loop of the quaternion law at model level (docs/design.md, "Quaternion attitude").

The CasADi quaternion law, its adaptive law and the reference on the sphere, evaluated in
Python against a rigid-body plant with quaternion kinematics (true parameters, RK4, q
normalised after every plant step), through the allocation and the direction-preserving
saturation of the thrusters (ideal thrust, no lag). It answers "does the law fly through
+-90 deg with this vehicle's thrusters" before the quaternion variant has its embedded C.

The Euler law is flown on the same plant through the generated C loop (ctypes): its pitch
fault shows where it stops.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import casadi as ca
import numpy as np

from codegen.control.allocation import allocation
from codegen.control.law import ControlModel
from codegen.control.quaternion_law import STATE, QuaternionLaw
from codegen.control.quaternion_reference import quaternion_reference_step
from codegen.model import dynamics
from codegen.model.parameters import unpack
from codegen.model.quaternion import Rquat, Tquat
from codegen.oracle.quaternion import euler_to_quat, quat_to_euler

PLANT_STEPS = 5   # RK4 steps of the plant per control period


def angle_between(a, b) -> float:
    """Rotation angle from a to b [rad], in [0, pi]."""
    return 2 * float(np.arccos(np.clip(abs(np.dot(a, b)) / (np.linalg.norm(a) * np.linalg.norm(b)),
                                       0.0, 1.0)))


@dataclass(frozen=True)
class QuatScenario:
    name: str
    description: str
    setpoint: Callable[[float], tuple]     # t -> (p_d (3), q_d (4))
    duration: float


def _quaternion_program(name):
    """The set-point program of a shipped scenario as (p_d, q_d)."""
    from codegen.sim.scenarios import SIM_SCENARIOS
    program = SIM_SCENARIOS[name].setpoint

    def setpoint(t):
        x_d = program(t)
        return x_d[0:3], euler_to_quat(*x_d[3:6])
    return setpoint


QUAT_SCENARIOS = {
    "pitch-loop": QuatScenario("pitch-loop", "a 360 deg pitch loop in 60 s at 2 m depth",
                               _quaternion_program("pitch-loop"), 75.0),
    "vertical-hold": QuatScenario("vertical-hold", "nose straight down (pitch -90 deg) at 2 m",
                                  _quaternion_program("vertical-hold"), 40.0),
    "mission": QuatScenario("mission", "the main job's square with yaw turns, level",
                            _quaternion_program("mission"), 120.0),
}


class QuaternionLoop:
    """The quaternion law, adaptation (27) with projection, reference on the sphere and the
    plant, one CasADi Function each for the controller and for a period of the plant."""

    def __init__(self, spec, theta_error: float = 0.0):
        cm = ControlModel(spec)
        ql = QuaternionLaw(cm)
        c = spec.control
        self.cm, self.period = cm, float(c.period)
        th = ca.SX.sym("theta_hat", len(cm.base.names))
        x = ql.sym
        self._law = ca.Function("law", [ca.vertcat(*(x[k] for k in STATE)), th],
                                [ql.tau(th), ql.theta_hat_dot()])
        s = {k: ca.SX.sym(k, n) for k, n in (("p_r", 3), ("pr_dot", 3), ("q_r", 4), ("w_r", 3),
                                              ("p_d", 3), ("q_d", 4))}
        self._ref = ca.Function("ref", list(s.values()),
                                list(quaternion_reference_step(c.omega, c.zeta, c.period, *s.values())))
        self._plant = self._plant_function(cm, self.period / PLANT_STEPS)
        alloc = allocation(spec)
        self.B, self.T, self.dofs = alloc.B, alloc.T, list(alloc.dofs)
        self.f_min = np.array([t.thrust_min for t in spec.thrusters])
        self.f_max = np.array([t.thrust_max for t in spec.thrusters])
        self.theta0 = cm.theta_b_nominal * (1.0 - theta_error)

    @staticmethod
    def _plant_function(cm, h):
        p = unpack(cm.layout, ca.DM(cm.layout.nominal))
        M = ca.DM(p.M_RB + p.M_A)
        z = ca.SX.sym("z", 13)
        tau = ca.SX.sym("tau", 6)

        def rhs(z):
            q, nu = z[3:7], z[7:13]
            R = Rquat(q)
            force = tau - ca.mtimes(dynamics.m2c(M, nu), nu) - ca.mtimes(dynamics.damping(p, nu), nu) \
                - dynamics.gvect_down(p, R[2, :].T)
            return ca.vertcat(ca.mtimes(R, nu[0:3]), 0.5 * ca.mtimes(Tquat(q), nu[3:6]),
                              ca.solve(M, force))

        x = z
        for _ in range(PLANT_STEPS):
            k1 = rhs(x)
            k2 = rhs(x + 0.5 * h * k1)
            k3 = rhs(x + 0.5 * h * k2)
            k4 = rhs(x + h * k3)
            x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            x = ca.vertcat(x[0:3], x[3:7] / ca.norm_2(x[3:7]), x[7:13])
        return ca.Function("plant", [z, tau], [x])

    def saturate(self, tau):
        """Allocation (22) over the controlled DOFs, then the direction-preserving saturation."""
        f = self.T @ tau[self.dofs]
        with np.errstate(divide="ignore", invalid="ignore"):
            ratios = np.where(f > self.f_max, self.f_max / f, np.where(f < self.f_min, self.f_min / f, 1.0))
        s = min(1.0, float(ratios.min()))
        return s * f, s < 1.0

    def run(self, scenario: QuatScenario, adaptive: bool = True) -> dict:
        """Fly the scenario; returns the log (t, p, q, p_r, q_r, tau, saturated) and a summary."""
        p_d, q_d = scenario.setpoint(0.0)
        z = np.r_[p_d, q_d, np.zeros(6)]
        ref = [p_d.copy(), np.zeros(3), np.zeros(3), q_d.copy(), np.zeros(3), np.zeros(3)]
        theta = self.theta0.copy()
        lower, upper = self.cm.lower, self.cm.upper
        n = int(round(scenario.duration / self.period))
        log = {k: [] for k in ("t", "p", "q", "nu", "p_r", "q_r", "saturated")}
        for k in range(n):
            t = k * self.period
            p_d, q_d = scenario.setpoint(t)
            ref = [np.array(v).ravel() for v in self._ref(ref[0], ref[1], ref[3], ref[4], p_d, q_d)]
            p_r, pr_dot, pr_ddot, q_r, w_r, w_r_dot = ref
            state = np.r_[z[0:3], z[3:7], z[7:13], p_r, q_r, pr_dot, w_r, pr_ddot, w_r_dot]
            tau, rate = (np.array(v).ravel() for v in self._law(state, theta))
            f, saturated = self.saturate(tau)
            if adaptive:
                theta = np.clip(theta + self.period * rate, lower, upper) \
                    if self.cm.spec.control.projection else theta + self.period * rate
            z = np.array(self._plant(z, self.B @ f)).ravel()
            for key, v in zip(log, (t, z[0:3], z[3:7], z[7:13], p_r, q_r, saturated)):
                log[key].append(v)
        log = {k: np.array(v) for k, v in log.items()}
        return {"log": log, "summary": summarise(log, self.period)}


def summarise(log: dict, period: float) -> dict:
    """RMS position and attitude-angle errors against the reference, max attitude error,
    time saturated, and whether every logged value is finite."""
    e_pos = np.linalg.norm(log["p"] - log["p_r"], axis=1)
    e_att = np.array([angle_between(a, b) for a, b in zip(log["q"], log["q_r"])])
    finite = all(np.all(np.isfinite(v)) for v in log.values())
    return {"rms_position": float(np.sqrt(np.mean(e_pos ** 2))),
            "rms_attitude": float(np.sqrt(np.mean(e_att ** 2))),
            "max_attitude": float(e_att.max()), "saturated_s": float(log["saturated"].sum() * period),
            "finite": bool(finite),
            "pitch_turned": float(log["nu"][:, 4].sum() * period),   # integral of q [rad]
            "pitch_min_max": (float(min(quat_to_euler(q)[1] for q in log["q"])),
                              float(max(quat_to_euler(q)[1] for q in log["q"])))}


def run_c_loop(loop: QuaternionLoop, gen_dir, scenario: QuatScenario) -> dict:
    """A generated C loop (folder ``gen_dir``, double) on the quaternion plant, its thrusts
    applied: the quaternion variant's loop gets [p; q], the Euler one the poses converted to
    Euler angles. Returns RMS position and attitude errors against the loop's own reference,
    the time of the first pitch fault, the flags seen and whether every command was finite."""
    from codegen.bindings.loop import FAULT_PITCH, LoopLibrary

    lp = LoopLibrary(gen_dir, "double")
    pose = (lambda p, q: np.r_[p, q]) if lp.quaternion else (lambda p, q: np.r_[p, quat_to_euler(q)])
    state = lp.new_state(lp.config(start_at_setpoint=1, theta_hat0=loop.theta0))
    p_d, q_d = scenario.setpoint(0.0)
    z = np.r_[p_d, q_d, np.zeros(6)]
    first_fault, flags_seen, finite, e_pos, e_att = None, 0, True, [], []
    for k in range(int(round(scenario.duration / loop.period))):
        t = k * loop.period
        p_d, q_d = scenario.setpoint(t)
        out = lp.step(state, pose(z[0:3], z[3:7]), z[7:13], pose(p_d, q_d))
        flags_seen |= out["flags"]
        finite = finite and bool(np.all(np.isfinite(out["f"])) and np.all(np.isfinite(out["n"])))
        if first_fault is None and out["flags"] & FAULT_PITCH:
            first_fault = t
        z = np.array(loop._plant(z, loop.B @ out["f"])).ravel()
        x_r = np.array(state.x_r[:])
        e_pos.append(np.linalg.norm(z[0:3] - x_r[0:3]))
        e_att.append(angle_between(z[3:7], x_r[3:7] if lp.quaternion else euler_to_quat(*x_r[3:6])))
    return {"first_pitch_fault_s": first_fault, "flags": flags_seen, "finite": finite,
            "pitch_at_end": float(quat_to_euler(z[3:7])[1]),
            "rms_position": float(np.sqrt(np.mean(np.square(e_pos)))),
            "rms_attitude": float(np.sqrt(np.mean(np.square(e_att))))}
