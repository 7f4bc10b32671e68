"""The controller interface of `uvac compare`: every law flies the same tick around the same
plant, only the law differs (the tick step by step: docs/compare.md, "What is shared").

The closed loop is the simulator's one Python loop (codegen/sim/simulator.py ``fly``) and its log
row (``Simulator.row``: the layout of the C loop's ``sil_run``), so the results, metrics and plots
of the C loop apply unchanged. Not part of the interface: the C loop's input checks and safe
output (a law whose wrench is not finite ends the run, as a diverging plant ends ``sil_run``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from codegen.errors import InputError
from codegen.facts import DOF_NAMES, FLAG_RECOVERED, FLAG_SATURATED
from codegen.sim.plant import CPlant, Measurements, seed_state
from codegen.sim.results import SimConfig, SimResult, result_from_log, tracking_error
from codegen.sim.scenarios import Scenario
from codegen.sim.simulator import Simulator, fly


class VehicleModel:
    """What a model-based law knows of the vehicle: the generated model functions evaluated at the
    controller's estimate. The base estimate theta_b_hat (the paper's identifiable set) is lifted to
    a full theta with P theta = theta_b_hat (the nominal theta plus the least-norm correction); M,
    C, D and g depend on theta only through P theta, so the lift is exact for them."""

    def __init__(self, lib, theta_b_hat: np.ndarray):
        man = lib.manifest
        P = np.array(man["control"]["P"], float)
        theta = np.array([p["nominal"] for p in man["theta"]])
        self.theta_b_hat = np.asarray(theta_b_hat, float).copy()
        self.theta = theta + np.linalg.pinv(P) @ (self.theta_b_hat - P @ theta)
        self._kin, self._cor = lib.bind("kinematics"), lib.bind("coriolis")
        self._damp, self._rest = lib.bind("damping"), lib.bind("restoring")
        self.M = lib.bind("mass_matrix")(theta=self.theta)[0].copy()
        self.M_diag = np.diag(self.M).copy()
        alloc = man["allocation"]
        B = np.array(alloc["B"], float)
        limit = np.array([max(abs(t["thrust_min"]), abs(t["thrust_max"])) for t in alloc["thrusters"]])
        self.tau_max = np.abs(B) @ limit        # the largest |tau_i| the thrusters give alone [N, N m]
        self.period = float(man["control"]["period"])

    def kinematics(self, eta, nu):
        """(J, J^-1, d/dt J^-1) at eta, nu (copies)."""
        return [a.copy() for a in self._kin(eta=eta, nu=nu)]

    def coriolis(self, nu) -> np.ndarray:
        return self._cor(nu=nu, theta=self.theta)[0].copy()

    def damping(self, nu) -> np.ndarray:
        return self._damp(nu=nu, theta=self.theta)[0].copy()

    def restoring(self, eta) -> np.ndarray:
        return self._rest(eta=eta, theta=self.theta)[0].copy()


def errors(model: VehicleModel, eta, nu, x_r, xr_dot):
    """(e, e_dot, J, J^-1, d/dt J^-1): e = eta - x_r (yaw wrapped), e_dot = J nu - x_r' (NED)."""
    J, J_inv, J_inv_dot = model.kinematics(eta, nu)
    return tracking_error(eta, x_r, False), J @ nu - xr_dot, J, J_inv, J_inv_dot


class Law:
    """A control law on the interface. ``reset`` before a run; ``wrench`` once per tick.

    The internal state (integrators, filters, estimates) is ``state()`` / ``set_state(x)`` as one
    vector, so that the closed loop can be linearised the same way for every law
    (codegen/sim/tuning.py). ``theta_hat`` is the base-parameter estimate the law uses (logged;
    a fixed model for the laws that do not adapt)."""

    name = "law"
    GAINS: dict = {}      # the tuned gains and their published defaults

    def __init__(self, **gains):
        self.gains = {**self.GAINS, **gains}

    def reset(self, model: VehicleModel, adaptive: bool = True) -> None:
        self.model, self.adaptive = model, adaptive
        self.theta_hat = model.theta_b_hat.copy()

    def wrench(self, eta, nu, x_r, xr_dot, xr_ddot, limited: bool) -> np.ndarray:
        raise NotImplementedError

    def delivered(self, saturated: bool) -> None:
        """Called after the allocation of the tick's wrench (``saturated``: it was scaled)."""

    def state(self) -> np.ndarray:
        return np.zeros(0)

    def set_state(self, x: np.ndarray) -> None:
        pass


class PaperLaw(Law):
    """The paper's law on the interface: the generated ``control_step`` (19)-(21), (27) at this
    tick's estimate, then explicit Euler over the period and the projection bounds, as the C loop
    does. Its library is the generated folder of the weights (each weight set is its own C)."""

    name = "paper"

    def __init__(self, lib):
        control = lib.manifest["control"]
        self._step = lib.bind("control_step")
        self.period = float(control["period"])
        self.projection = bool(control["projection"])
        self.lower = np.array([p["lower"] for p in control["theta_b"]])
        self.upper = np.array([p["upper"] for p in control["theta_b"]])
        self.gains = {k: control[k] for k in ("r", "q1", "q2", "K_theta")}

    def wrench(self, eta, nu, x_r, xr_dot, xr_ddot, limited):
        tau, _sigma, _sigma_q, _e, rate = self._step(eta=eta, nu=nu, x_r=x_r, xr_dot=xr_dot,
                                                     xr_ddot=xr_ddot, theta_hat=self.theta_hat)
        self._rate = rate.copy()
        return tau.copy()

    def delivered(self, saturated: bool) -> None:
        """The estimate's step once the tick's saturation is known: held on a saturated tick,
        as the C loop's default anti-windup (UVAC_WINDUP_FREEZE, docs/controller.md)."""
        if self.adaptive and not saturated:
            theta = self.theta_hat + self.period * self._rate
            self.theta_hat = np.clip(theta, self.lower, self.upper) if self.projection else theta

    def state(self):
        return self.theta_hat.copy()

    def set_state(self, x):
        self.theta_hat = np.array(x, float)


class LawTick:
    """The shared tick of every compared law (steps 2-4 above): the reference model, the law's
    wrench, allocation, saturation and the clamped commands of the loop library. Its
    ``theta_hat`` and reference ``x_r, xr_dot, xr_ddot`` are the ones :func:`fly` logs."""

    def __init__(self, runner: "LawRunner", law: Law):
        self.runner, self.law, self.ref, self.saturated = runner, law, None, False

    theta_hat = property(lambda self: self.law.theta_hat)
    x_r = property(lambda self: self.ref[0])
    xr_dot = property(lambda self: self.ref[1])
    xr_ddot = property(lambda self: self.ref[2])

    def step(self, eta, nu, x_d, failed: int = 0) -> dict | None:
        """The tick's output (None: the law's wrench is not finite, which ends the run). The
        compared laws know nothing of failed thrusters: ``failed`` is ignored."""
        r, lp = self.runner, self.runner.loop
        if self.ref is None:   # started at the set-point (x_r' = x_r'' = 0), as the C loop
            self.ref, flags = (x_d.copy(), np.zeros(6), np.zeros(6)), FLAG_RECOVERED
        else:
            self.ref, flags = tuple(a.copy() for a in r.reference(x_r=self.x_r, xr_dot=self.xr_dot,
                                                                  x_d=x_d)), 0
        tau = np.asarray(self.law.wrench(eta, nu, *self.ref, self.saturated), float)
        if not np.all(np.isfinite(tau)):
            return None
        f, scale, self.saturated = lp.saturate(lp.allocate(tau))
        self.law.delivered(self.saturated)
        gap = (tau - lp.wrench(f))[r.controlled]
        return {"tau": tau, "f": f, "n": np.clip(lp.thrust_to_command(f), r.n_min, r.n_max),
                "flags": flags | (FLAG_SATURATED if self.saturated else 0),
                "wrench_error": float(np.sqrt(np.sum(gap * gap))), "scale": scale}


class LawRunner:
    """Runs any :class:`Law` on a generated vehicle's SIL plant with the shared tick."""

    def __init__(self, gen_dir: Path):
        self.sim = Simulator(gen_dir)
        self.lib = self.sim.lib
        self.loop = self.sim.loop()
        man = self.lib.manifest
        self.period = float(man["control"]["period"])
        self.reference = self.lib.bind("reference_model")
        thrusters = man["allocation"]["thrusters"]
        self.n_min = np.array([t["model"]["n_min"] for t in thrusters], float)
        self.n_max = np.array([t["model"]["n_max"] for t in thrusters], float)
        self.controlled = [DOF_NAMES.index(d) for d in man["allocation"]["controlled_dofs"]]

    def run(self, law: Law, scenario: Scenario, cfg: SimConfig, progress=None) -> SimResult:
        """Fly ``law`` on the scenario. The law's model is the simulator's estimate at
        cfg.param_error (the same for every law); the plant, cfg.current, thruster dynamics, delay,
        noise, seed as in the simulator; cfg.control_period must be the generated one."""
        T = self.period
        if cfg.control_period not in (None, T):
            raise InputError(f"control period: the laws run at the generated {T} s")
        n_sub = self.sim.substeps(cfg.plant_step)
        setpoints = self.sim.setpoints(scenario, cfg.duration)
        realism = self.sim.realism(cfg)
        theta = self.sim.theta if cfg.plant_theta is None else np.asarray(cfg.plant_theta, float)
        theta_b = self.sim.P @ theta
        law.reset(VehicleModel(self.lib, self.sim.initial_estimate(cfg)), cfg.adaptive)
        eta0 = setpoints[0] + np.asarray(cfg.initial_error, float)
        plant = CPlant(self.loop, self.loop.plant(eta0, np.asarray(cfg.current, float), theta,
                                                  theta_b, thrusters=realism["thrusters"]))
        sensors = Measurements(realism["delay"], realism["noise"], seed_state(realism["seed"]))
        rows = fly(LawTick(self, law), plant, sensors, setpoints, n_sub, T, self.sim.row(theta_b),
                   progress)
        return result_from_log(np.array(rows), self.lib.manifest)
