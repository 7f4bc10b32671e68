"""Closed-loop missions: the embedded loop against a plant, in C or in Python; one loop for both
(the engines: docs/simulation.md, "Engines"; the continuous law of control period 0: "uvac
simulate"). The python engine flies the oracle's tick around the plant's mirror
(codegen/sim/plant.py) by :func:`fly`, the one Python closed loop (the laws of `uvac compare` fly
it too, codegen/sim/controller.py). The same mission, integrator, step and period in each, so
their logs agree; both attitudes fly in every engine.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from codegen.bindings.clib import Library
from codegen.bindings.loop import LOG_FIELDS, MAX_DELAY, LoopLibrary, thruster_dynamics
from codegen.errors import InputError
from codegen.facts import PLANT_STOP_NAMES
from codegen.model.integrate import rk4
from codegen.sim.results import (SimConfig, SimResult, continuous_result, loop_pose,
                                 result_from_log, tracking_error)
from codegen.sim.scenarios import SCENARIOS, Scenario  # noqa: F401  (the simulator's scenarios)

ENGINES = ("c", "python")


class Simulator:
    """Closed loop of one generated vehicle (double precision library)."""

    def __init__(self, gen_dir: Path, cflags: str = "-O2"):
        self.lib = Library(gen_dir, "double", cflags=cflags)
        self.cflags = cflags
        man = self.lib.manifest
        if not man.get("control"):
            raise InputError(f"{gen_dir}: generated without a [control] table; nothing to simulate")
        self.control = man["control"]
        self.theta = np.array([p["nominal"] for p in man["theta"]])
        self.theta_b = np.array([p["nominal"] for p in self.control["theta_b"]])
        self.P = np.array(self.control["P"], float)
        self.adapted_mask = np.array([p["gamma"] > 0 for p in self.control["theta_b"]])
        self.quaternion = self.control.get("attitude", "euler") == "quaternion"
        self.lyapunov = self.lib.bind("lyapunov")
        self._loop = None  # the C loop library, built on first use

    def initial_estimate(self, cfg: SimConfig) -> np.ndarray:
        signs = np.random.default_rng(cfg.seed).choice([-1.0, 1.0], self.theta_b.size)
        return self.theta_b * np.where(self.adapted_mask, 1.0 + cfg.param_error * signs, 1.0)

    def pose(self, x) -> np.ndarray:
        """The loop's pose of [p; Euler angles]: itself, or [p; q] for a quaternion folder."""
        return loop_pose(x, self.quaternion)

    def tracking_error(self, eta, x_r) -> np.ndarray:
        return tracking_error(eta, x_r, self.quaternion)

    def loop(self):
        """The C loop library of the folder (double), built on first use."""
        if self._loop is None:
            self._loop = LoopLibrary(self.lib.gen_dir, "double", self.cflags)
        return self._loop

    def run(self, scenario: Scenario, cfg: SimConfig, engine: str | None = None,
            progress=None) -> SimResult:
        """Run a mission in an engine (docs/simulation.md, "Engines"): "c" by default, "python"
        for the continuous law (control period 0)."""
        period = self.control["period"] if cfg.control_period is None else cfg.control_period
        engine = engine or ("python" if period == 0 else "c")
        if engine not in ENGINES:
            raise InputError(f"engine: must be one of {ENGINES} (got {engine!r})")
        if not (cfg.plant_step > 0 and cfg.duration > 0):
            raise InputError("plant step and duration must be > 0")
        external = np.asarray(cfg.external, float)
        if external.shape != (6,) or not np.all(np.isfinite(external)):
            raise InputError(f"external: must be 6 finite numbers, force NED [N] and moment body "
                             f"[N m] (got {cfg.external})")
        eta0 = self.pose(scenario.setpoint(0.0) + np.asarray(cfg.initial_error, float))
        theta_hat = self.initial_estimate(cfg)
        theta = self.theta if cfg.plant_theta is None else np.asarray(cfg.plant_theta, float)
        if period == 0:
            return self._run_continuous(scenario, cfg, eta0, theta, theta_hat, engine, progress)
        if abs(period - self.control["period"]) > 1e-12:
            raise InputError(f"control period {period} s: the generated code runs at "
                             f"{self.control['period']} s (change [control] period and regenerate, "
                             "or use 0 for the continuous law)")
        n_sub = self.substeps(cfg.plant_step)
        setpoints = self.setpoints(scenario, cfg.duration)
        realism = self.realism(cfg)
        failure = self.failure_ticks(cfg.failure, period)
        env = dict(current=np.asarray(cfg.current, float), external=external)
        config = {"adaptive": cfg.adaptive, "start_at_setpoint": True, "theta_hat0": theta_hat}
        if cfg.degraded is not None:
            config["degraded_speed"], config["degraded_turn_rate"] = map(float, cfg.degraded)
        lp = self.loop()
        if engine == "c":
            state = lp.new_state(lp.config(**config))
            plant = lp.plant(eta0, env["current"], theta, self.P @ theta, noise=realism["noise"],
                             seed=realism["seed"], thrusters=realism["thrusters"],
                             delay=realism["delay"], external=external, failure=failure)
            logs = []
            for chunk in np.array_split(np.arange(len(setpoints)), 50):
                if len(chunk):
                    logs.append(lp.sil_run(state, plant, setpoints[chunk], n_sub))
                    if progress:
                        progress(chunk[-1] * period, (len(setpoints) - 1) * period)
                if plant.stopped:
                    break
            return self.result(np.vstack(logs), PLANT_STOP_NAMES.get(plant.stopped))
        from codegen import oracle
        from codegen.sim.plant import Measurements, PythonPlant, seed_state

        setup = oracle.folder_setup(self.lib.gen_dir)   # the oracle reads the folder's spec.toml
        plant = PythonPlant(self.lib, setup, theta, eta0, thrusters=realism["thrusters"],
                            failure=failure, **env)
        sensors = Measurements(realism["delay"], realism["noise"], seed_state(realism["seed"]),
                               pose=eta0.size)
        rows = fly(oracle.OracleLoop(setup, config), plant, sensors, setpoints, n_sub, period,
                   self.row(self.P @ theta), progress)
        return self.result(np.array(rows), plant.stopped)

    def substeps(self, h: float) -> int:
        """Plant steps of h per tick of the generated control period."""
        T = self.control["period"]
        n_sub = T / h
        if abs(n_sub - round(n_sub)) > 1e-9 or round(n_sub) < 1:
            raise InputError(f"control period {T} s must be a multiple of the plant step {h} s")
        return int(round(n_sub))

    def failure_ticks(self, failure, period: float):
        """(mask, start tick, end tick or None, silent) of a SimConfig failure (mask, start [s],
        end [s] or None[, silent]): the first tick at or after each time."""
        if failure is None:
            return None
        mask, start, end, *silent = failure
        m = len(self.lib.manifest["allocation"]["thrusters"])
        if not (0 < int(mask) < (1 << m)):
            raise InputError(f"failure: the mask must name thrusters 0..{m - 1} (got {mask})")
        if not (np.isfinite(start) and start >= 0) or (end is not None and not end > start):
            raise InputError(f"failure: must start at >= 0 s and end after it (got {start} .. {end})")
        tick = lambda t: int(np.ceil(t / period - 1e-9))   # noqa: E731
        return int(mask), tick(start), None if end is None else tick(end), bool(silent and silent[0])

    def setpoints(self, scenario: Scenario, duration: float) -> np.ndarray:
        """The loop's set-point of every tick of a run."""
        T = self.control["period"]
        return np.array([self.pose(scenario.setpoint(k * T))
                         for k in range(int(round(duration / T)) + 1)])

    def realism(self, cfg: SimConfig) -> dict:
        """The plant's thruster dynamics (the spec's, overridden by cfg), delay, noise and seed."""
        dyn = thruster_dynamics(self.lib.manifest)
        for key, value in (("time_constant", cfg.thrust_lag), ("rate_limit", cfg.rate_limit),
                           ("deadband", cfg.deadband)):
            if value is not None:
                if not (np.isfinite(value) and value >= 0):
                    raise InputError(f"{key.replace('_', ' ')}: must be >= 0 (got {value})")
                dyn[key] = [float(value)] * len(dyn[key])
        if not 0 <= int(cfg.delay) <= MAX_DELAY or int(cfg.delay) != cfg.delay:
            raise InputError(f"delay: must be a whole number of ticks in 0..{MAX_DELAY} (got {cfg.delay})")
        noise = np.repeat(np.asarray(cfg.noise, dtype=float), 3)   # the 12 of eta and nu
        if not (np.all(np.isfinite(noise)) and np.all(noise >= 0)):
            raise InputError(f"noise: std devs must be >= 0 (got {cfg.noise})")
        return {"thrusters": dyn, "delay": int(cfg.delay), "noise": noise, "seed": cfg.seed}

    def row(self, theta_b):
        """The log row of a tick in the layout of the C loop's sil_run (LOG_FIELDS, the one
        description of it): ``row(t, eta, nu, tick, out, theta_used, m_eta, m_nu, f_actual)``,
        with V, L, V_e at the true state and ``theta_b``, e of :func:`tracking_error`."""
        fields = LOG_FIELDS(self.theta_b.size, len(self.lib.manifest["allocation"]["thrusters"]),
                            7 if self.quaternion else 6)

        def row(t, eta, nu, tick, out, theta_used, m_eta, m_nu, f_actual, failed=0):
            V, L, V_e = (float(v[0]) for v in self.lyapunov(
                eta=eta, nu=nu, x_r=tick.x_r, xr_dot=tick.xr_dot, xr_ddot=tick.xr_ddot,
                theta_b=theta_b, theta_hat=theta_used))
            values = dict(out, t=t, eta=eta, nu=nu, x_r=tick.x_r, e=self.tracking_error(eta, tick.x_r),
                          V=V, L=L, V_e=V_e, theta_hat=theta_used, eta_meas=m_eta, nu_meas=m_nu,
                          f_actual=f_actual, failed=failed, lost_dofs=out.get("lost_dofs", 0))
            return np.concatenate([np.ravel(values[name]).astype(float) for name, _ in fields])
        return row

    def result(self, rows: np.ndarray, stopped: str | None = None) -> SimResult:
        result = result_from_log(rows, self.lib.manifest)
        result.stopped = stopped
        return result

    def _run_continuous(self, scenario, cfg, eta, theta, theta_hat, engine, progress) -> SimResult:
        """The law, reference model (9) and adaptation inside the integrator, ideal actuators."""
        if engine == "c":
            raise InputError("the continuous law (control period 0) runs in the python engine only")
        if not (cfg.thrust_lag in (None, 0) and not cfg.rate_limit and not cfg.deadband
                and cfg.delay == 0 and not any(cfg.noise)):
            raise InputError("the continuous law (control period 0) has ideal actuators and "
                             "sensors: thrust lag, rate limit, deadband, delay and noise need a "
                             "control period")
        from codegen import oracle
        from codegen.sim.plant import PythonPlant, stop_of

        plant = PythonPlant(self.lib, oracle.folder_setup(self.lib.gen_dir), theta, eta,
                            np.asarray(cfg.current, float), np.asarray(cfg.external, float))
        law, adaptation = self.lib.bind("control_law"), self.lib.bind("adaptation")
        accel, att = self.lib.bind("reference_accel"), plant.att
        log = []
        theta_b = self.P @ theta

        def pose_rate(x, v):   # the reference's pose: x_r' = xr_dot, or [pr_dot; 1/2 q_r (x) w_r]
            return np.r_[v[:3], 0.5 * oracle.Tquat(x[3:]) @ v[3:]] if self.quaternion else v

        def rates(t, eta, nu, x_r, xr_dot, th):
            x_d = self.pose(scenario.setpoint(t))
            xr_ddot = accel(x_r=x_r, xr_dot=xr_dot, x_d=x_d)[0].copy()
            state = dict(eta=eta, nu=nu, x_r=x_r, xr_dot=xr_dot, xr_ddot=xr_ddot)
            tau = law(**state, theta_hat=th)[0].copy()
            rate = adaptation(**state, theta_hat=th)[0].copy() if cfg.adaptive else 0 * th
            return (1.0, *plant.rate(eta, nu, tau), pose_rate(x_r, xr_dot), xr_ddot, rate), tau, state

        first = {}

        def stage(*y):   # the RK4's first stage is the one the log has just evaluated
            return first.pop("k1") if "k1" in first and first["y"] is y[1] else rates(*y)[0]

        y = (0.0, eta, np.zeros(6), self.pose(scenario.setpoint(0.0)), np.zeros(6), theta_hat)
        h, stopped = cfg.plant_step, None
        steps = int(round(cfg.duration / h))
        for k in range(steps + 1):
            y = (k * h, *y[1:])   # time is a state: the stages see t + h/2 and t + h
            first["k1"], tau, state = rates(*y)
            first["y"] = y[1]
            V, L, V_e = (float(v[0]) for v in self.lyapunov(**state, theta_b=theta_b,
                                                           theta_hat=y[5]))
            e = self.tracking_error(y[1], y[3])
            log.append((y[0], y[1], y[2], y[3], e, tau, V, L, V_e, y[5]))
            if k == steps:
                break
            y = rk4(stage, y, h)
            y = (y[0], att.normalise(y[1]), y[2], att.normalise(y[3]), y[4], y[5])
            stopped = stop_of(y[1], y[2])
            if stopped:
                break
            if progress and k % max(1, steps // 50) == 0:
                progress(k * h, cfg.duration)
        result = continuous_result(log, self.control)
        result.stopped = stopped
        return result


def fly(tick, plant, sensors, setpoints, n_sub: int, period: float, row, progress=None) -> list:
    """The Python closed loop, tick by tick: measure (delay, noise), one controller tick
    ``tick.step(eta, nu, x_d)`` (the oracle's tick, or a compared law's), log the row, advance the
    plant n_sub steps under the commands ``n``. Ends early when the plant or the wrench leaves
    the finite numbers (as sil_run does). ``tick`` carries ``theta_hat`` (used at the tick) and
    the reference ``x_r, xr_dot, xr_ddot`` after it."""
    rows, h = [], period / n_sub
    for k, x_d in enumerate(setpoints):
        eta, nu = plant.eta, plant.nu
        m_eta, m_nu = sensors.measure(eta, nu)
        theta_used, f_actual = np.array(tick.theta_hat, dtype=float), plant.f
        failed = plant.failed_at(k) if hasattr(plant, "failed_at") else 0
        out = tick.step(m_eta, m_nu, x_d, failed)
        if out is None:
            break
        rows.append(row(k * period, eta, nu, tick, out, theta_used, m_eta, m_nu, f_actual, failed))
        if not plant.advance(out["n"], h, n_sub):
            break
        if progress and k % max(1, len(setpoints) // 50) == 0:
            progress(k * period, (len(setpoints) - 1) * period)
    return rows
