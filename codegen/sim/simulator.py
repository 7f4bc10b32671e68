"""Closed-loop missions: the embedded loop against a plant, in C or in Python.

Plant: the generated forward dynamics with the true (spec) parameters, RK4 with a fixed step,
thrust f = F(n) of the commands, tau = B f held over the tick, optional current constant in NED.

Engines (the same mission, integrator, step and period, so their logs agree):
- "c": the embedded loop (c_runtime/src/uvac_loop.c) and the SIL plant, batch inside C;
- "python": the oracle's tick (codegen/oracle/, independent numpy) around the same
  plant integrated in Python.
With a control period of 0 (python only) the law, reference model and adaptation run
continuously inside the integrator with ideal actuators (tau applied as is): the setting in
which the paper's dV/dt = -L holds exactly.

A folder generated with ``attitude = "quaternion"`` flies with a pose [p; q] in both engines
(the scenarios' Euler set-points converted); its log gives the Euler angles of q in the eta and
xr columns, q itself in q_0..q_3 and qr_0..qr_3, and e = [p - p_r; 2 eps_e].
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from codegen.bindings.clib import Library
from codegen.facts import ssa
from codegen.oracle.quaternion import Rquat, Tquat, quat_conj, quat_mult, quat_to_euler
from codegen.sim.results import SimConfig, SimResult, _Log, loop_pose, result_from_log
from codegen.sim.scenarios import SCENARIOS, Scenario  # noqa: F401  (the simulator's scenarios)

ENGINES = ("c", "python")


# --- the simulator -------------------------------------------------------------------------------

class Simulator:
    """Closed loop of one generated vehicle (double precision library)."""

    def __init__(self, gen_dir: Path):
        self.lib = Library(gen_dir, "double")
        man = self.lib.manifest
        if not man.get("control"):
            raise ValueError(f"{gen_dir}: generated without a [control] table; nothing to simulate")
        self.control = man["control"]
        self.theta = np.array([p["nominal"] for p in man["theta"]])
        self.theta_b = np.array([p["nominal"] for p in self.control["theta_b"]])
        self.base_names = [p["name"] for p in self.control["theta_b"]]
        self.adapted_mask = np.array([p["gamma"] > 0 for p in self.control["theta_b"]])
        self.omega = np.array(self.control["omega"])
        self.zeta = np.array(self.control["zeta"])
        self.quaternion = self.control.get("attitude", "euler") == "quaternion"
        self.kinematics = self.lib.bind("kinematics")
        self.forward = self.lib.bind("forward_dynamics")
        if not self.quaternion:   # the continuous law is the Euler law's
            self.law = self.lib.bind("control_law")
            self.adaptation = self.lib.bind("adaptation")
        self.lyapunov = self.lib.bind("lyapunov")
        self._loop = None  # the C loop library, built on first use

    def initial_estimate(self, cfg: SimConfig) -> np.ndarray:
        signs = np.random.default_rng(cfg.seed).choice([-1.0, 1.0], self.theta_b.size)
        return self.theta_b * np.where(self.adapted_mask, 1.0 + cfg.param_error * signs, 1.0)

    def _reference_accel(self, x_r, xr_dot, x_d):
        x_d = x_d.copy()
        x_d[5] = x_r[5] + ssa(x_d[5] - x_r[5])
        return self.omega ** 2 * (x_d - x_r) - 2 * self.zeta * self.omega * xr_dot, x_d

    def pose(self, x) -> np.ndarray:
        """The loop's pose of [p; Euler angles]: itself, or [p; q] for a quaternion folder."""
        return loop_pose(x, self.quaternion)

    def tracking_error(self, eta, x_r) -> np.ndarray:
        """e of the log (uvac_sil.c): eta - x_r, yaw wrapped; quaternion: [p - p_r; 2 eps_e],
        q_e = q_r^* (x) q signed for the shorter rotation."""
        if self.quaternion:
            q_e = quat_mult(quat_conj(x_r[3:]), eta[3:])
            return np.r_[eta[:3] - x_r[:3], (2.0 if q_e[0] >= 0 else -2.0) * q_e[1:]]
        e = eta - x_r
        e[5] = ssa(e[5])
        return e

    def _plant_rhs_quaternion(self, pose, nu, tau, env):
        """[p_dot; q_dot], nu_dot as the SIL's quaternion_plant (R of q / |q|): the generated
        forward dynamics at the Euler angles of q (its restoring force needs only R's bottom row,
        defined at any attitude)."""
        v_c, external = env
        q = pose[3:] / np.sqrt(pose[3:] @ pose[3:])
        R = Rquat(q)
        nu_c = np.r_[R.T @ v_c, 0.0, 0.0, 0.0] if v_c.any() else None
        if external.any():
            tau = tau + np.r_[R.T @ external[:3], external[3:]]
        nu_dot = self.forward(eta=np.r_[pose[:3], quat_to_euler(q)], nu=nu, tau=tau, nu_c=nu_c,
                              theta=self.theta)[0].copy()
        return np.r_[R @ nu[:3], 0.5 * Tquat(pose[3:]) @ nu[3:]], nu_dot

    def _plant_rhs(self, eta, nu, tau, env):
        """env = (current NED [m/s], external wrench: force NED [N], moment body [N m])."""
        v_c, external = env
        J = self.kinematics(eta=eta)[0]
        nu_c = np.r_[J[0:3, 0:3].T @ v_c, 0.0, 0.0, 0.0] if v_c.any() else None
        if external.any():
            tau = tau + np.r_[J[0:3, 0:3].T @ external[:3], external[3:]]
        nu_dot = self.forward(eta=eta, nu=nu, tau=tau, nu_c=nu_c, theta=self.theta)[0].copy()
        return J @ nu, nu_dot

    def run(self, scenario: Scenario, cfg: SimConfig, engine: str | None = None,
            progress=None) -> SimResult:
        """Run a mission. engine "c": the embedded loop and SIL plant inside C (batch);
        "python": the oracle's tick in Python around the generated plant; with a control period
        of 0 (python only) the law runs continuously with ideal actuators (tau applied as is).
        Default: "c", or "python" for the continuous law."""
        period = self.control["period"] if cfg.control_period is None else cfg.control_period
        engine = engine or ("python" if period == 0 else "c")
        if engine not in ENGINES:
            raise ValueError(f"engine: must be one of {ENGINES} (got {engine!r})")
        h = cfg.plant_step
        if not (h > 0 and cfg.duration > 0):
            raise ValueError("plant step and duration must be > 0")
        eta0 = self.pose(scenario.setpoint(0.0) + np.asarray(cfg.initial_error, float))
        theta_hat = self.initial_estimate(cfg)
        env = (np.asarray(cfg.current, float), np.asarray(cfg.external, float))
        if env[1].shape != (6,) or not np.all(np.isfinite(env[1])):
            raise ValueError(f"external: must be 6 finite numbers, force NED [N] and moment body "
                             f"[N m] (got {cfg.external})")
        if period == 0:
            if self.quaternion:
                raise ValueError("the continuous law (control period 0) is the Euler law's: "
                                 "a quaternion folder flies at its control period")
            if engine == "c":
                raise ValueError("the continuous law (control period 0) runs in the python engine only")
            if (cfg.thrust_lag or cfg.rate_limit or cfg.deadband or cfg.delay
                    or any(cfg.noise)):
                raise ValueError("the continuous law (control period 0) has ideal actuators and "
                                 "sensors: thrust lag, rate limit, deadband, delay and noise "
                                 "need a control period")
            log = _Log(self.base_names, self.adapted_mask)
            self._run_continuous(scenario, cfg, eta0, np.zeros(6), scenario.setpoint(0.0).copy(),
                                 np.zeros(6), theta_hat, env, log, progress)
            return log.result()
        if abs(period - self.control["period"]) > 1e-12:
            raise ValueError(f"control period {period} s: the generated code runs at "
                             f"{self.control['period']} s (change [control] period and regenerate, "
                             "or use 0 for the continuous law)")
        n_sub = period / h
        if abs(n_sub - round(n_sub)) > 1e-9 or round(n_sub) < 1:
            raise ValueError(f"control period {period} s must be a multiple of the plant step {h} s")
        n_sub = int(round(n_sub))
        ticks = int(round(cfg.duration / period)) + 1
        setpoints = np.array([self.pose(scenario.setpoint(k * period)) for k in range(ticks)])
        loop_config = {"adaptive": cfg.adaptive, "start_at_setpoint": True, "theta_hat0": theta_hat}
        realism = self.realism(cfg)
        if engine == "c":
            rows = self._run_c(setpoints, n_sub, eta0, env, loop_config, realism, progress)
        else:
            rows = self._run_python(setpoints, n_sub, eta0, env, loop_config, realism, progress)
        return self._result(rows)

    def realism(self, cfg: SimConfig) -> dict:
        """The plant's thruster dynamics (the spec's, overridden by cfg), delay, noise and seed."""
        from codegen.bindings.loop import MAX_DELAY, thruster_dynamics

        dyn = thruster_dynamics(self.lib.manifest)
        for key, value, low in (("time_constant", cfg.thrust_lag, 0.0),
                                ("rate_limit", cfg.rate_limit, 0.0),
                                ("deadband", cfg.deadband, 0.0)):
            if value is not None:
                if not (np.isfinite(value) and value >= low):
                    raise ValueError(f"{key.replace('_', ' ')}: must be >= 0 (got {value})")
                dyn[key] = [float(value)] * len(dyn[key])
        if not 0 <= int(cfg.delay) <= MAX_DELAY or int(cfg.delay) != cfg.delay:
            raise ValueError(f"delay: must be a whole number of ticks in 0..{MAX_DELAY} (got {cfg.delay})")
        noise = cfg.noise_std()
        if not (np.all(np.isfinite(noise)) and np.all(noise >= 0)):
            raise ValueError(f"noise: std devs must be >= 0 (got {cfg.noise})")
        return {"thrusters": dyn, "delay": int(cfg.delay), "noise": noise, "seed": cfg.seed}

    # -- engines -------------------------------------------------------------------------------
    def _run_c(self, setpoints, n_sub, eta0, env, loop_config, realism, progress):
        from codegen.bindings.loop import LoopLibrary

        if self._loop is None:
            self._loop = LoopLibrary(self.lib.gen_dir, "double")
        lp = self._loop
        state = lp.new_state(lp.config(**loop_config))
        plant = lp.plant(eta0, env[0], self.theta, self.theta_b, noise=realism["noise"],
                         seed=realism["seed"], thrusters=realism["thrusters"],
                         delay=realism["delay"], external=env[1])
        T = self.control["period"]
        logs = []
        for chunk in np.array_split(np.arange(len(setpoints)), 50):
            if len(chunk):
                logs.append(lp.sil_run(state, plant, setpoints[chunk], n_sub))
                if progress:
                    progress(chunk[-1] * T, (len(setpoints) - 1) * T)
        return np.vstack(logs)

    def _run_python(self, setpoints, n_sub, eta0, env, loop_config, realism, progress):
        from codegen import oracle as tick
        from codegen.sim.plant import Measurements, Thrusters, seed_state

        setup = tick.folder_setup(self.lib.gen_dir)   # the oracle reads the folder's spec.toml
        loop = (tick.QuaternionOracleLoop if self.quaternion else tick.OracleLoop)(setup, loop_config)
        thrusters = setup.thrusters
        B = tick.allocation_matrix(thrusters)
        actuators = Thrusters(**realism["thrusters"])
        sensors = Measurements(realism["delay"], realism["noise"], seed_state(realism["seed"]),
                               pose=eta0.size)
        plant_rhs = self._plant_rhs_quaternion if self.quaternion else self._plant_rhs
        T = self.control["period"]
        h = T / n_sub
        eta, nu = eta0.copy(), np.zeros(6)
        rows = []
        for k, x_d in enumerate(setpoints):
            m_eta, m_nu = sensors.measure(eta, nu)
            theta_used = np.array(loop.theta_hat, dtype=float)
            f_actual = actuators.f.copy()
            out = loop.step(m_eta, m_nu, x_d)
            x_r = np.array(loop.x_r, dtype=float)
            V, L, V_e = (float(v[0]) for v in self.lyapunov(
                eta=eta, nu=nu, x_r=x_r, xr_dot=loop.xr_dot, xr_ddot=loop.xr_ddot,
                theta_b=self.theta_b, theta_hat=theta_used))
            e = self.tracking_error(eta, x_r)
            rows.append(np.concatenate([[k * T], eta, nu, x_r, e, out["tau"], [V, L, V_e], theta_used,
                                        out["f"], out["n"],
                                        [out["flags"], out["wrench_error"], out["scale"]],
                                        m_eta, m_nu, f_actual]))
            target = np.array([tick.thrust(t["model"], n) for t, n in zip(thrusters, out["n"])])
            for _ in range(n_sub):
                tau = B @ actuators.step(out["n"], target, h)
                eta, nu = _rk4(lambda e_, n_: plant_rhs(e_, n_, tau, env), eta, nu, h)
                if self.quaternion:   # as uvac_sil.c: q normalised after every step
                    eta[3:] = eta[3:] / np.sqrt(eta[3:] @ eta[3:])
            if progress and k % max(1, len(setpoints) // 50) == 0:
                progress(k * T, (len(setpoints) - 1) * T)
        return np.array(rows)

    def _result(self, rows: np.ndarray) -> SimResult:
        return result_from_log(rows, self.lib.manifest, self.base_names, self.adapted_mask)

    def _record(self, log, t, eta, nu, x_r, xr_dot, xr_ddot, tau, theta_hat):
        V, L, V_e = (float(v[0]) for v in self.lyapunov(
            eta=eta, nu=nu, x_r=x_r, xr_dot=xr_dot, xr_ddot=xr_ddot, theta_b=self.theta_b,
            theta_hat=theta_hat))
        log.add(t, eta, nu, x_r, tau, V, L, V_e, theta_hat)

    def _run_continuous(self, scenario, cfg, eta, nu, x_r, xr_dot, theta_hat, env, log, progress):
        n_b = theta_hat.size

        def rhs(t, y):
            eta, nu, x_r, xr_dot, th = y[0:6], y[6:12], y[12:18], y[18:24], y[24:]
            xr_ddot, _ = self._reference_accel(x_r, xr_dot, scenario.setpoint(t))
            tau = self.law(eta=eta, nu=nu, x_r=x_r, xr_dot=xr_dot, xr_ddot=xr_ddot, theta_hat=th)[0]
            eta_dot, nu_dot = self._plant_rhs(eta, nu, tau, env)
            rate = (self.adaptation(eta=eta, nu=nu, x_r=x_r, xr_dot=xr_dot, xr_ddot=xr_ddot,
                                    theta_hat=th)[0] if cfg.adaptive else np.zeros(n_b))
            return np.concatenate([eta_dot, nu_dot, xr_dot, xr_ddot, rate]), tau.copy(), xr_ddot

        y = np.concatenate([eta, nu, x_r, xr_dot, theta_hat])
        h = cfg.plant_step
        steps = int(round(cfg.duration / h))
        for k in range(steps + 1):
            t = k * h
            k1, tau, xr_ddot = rhs(t, y)
            if k % cfg.log_every == 0:
                self._record(log, t, y[0:6], y[6:12], y[12:18], y[18:24], xr_ddot, tau, y[24:])
            if k == steps:
                break
            k2 = rhs(t + h / 2, y + h / 2 * k1)[0]
            k3 = rhs(t + h / 2, y + h / 2 * k2)[0]
            k4 = rhs(t + h, y + h * k3)[0]
            y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            if progress and k % max(1, steps // 50) == 0:
                progress(t, cfg.duration)


def _rk4(f, eta, nu, h):
    """One classical Runge-Kutta step of (eta_dot, nu_dot) = f(eta, nu)."""
    a1, b1 = f(eta, nu)
    a2, b2 = f(eta + h / 2 * a1, nu + h / 2 * b1)
    a3, b3 = f(eta + h / 2 * a2, nu + h / 2 * b2)
    a4, b4 = f(eta + h * a3, nu + h * b3)
    return eta + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4), nu + h / 6 * (b1 + 2 * b2 + 2 * b3 + b4)


