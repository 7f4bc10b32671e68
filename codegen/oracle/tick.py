"""Oracle of the embedded control tick (``c_runtime/README.md``), numpy, from the equations.

This is the independent witness of the hand-written C loop: input checks, reference model (9)
with start / bumpless restart, control law (19)-(21), Euler adaptation (27) with the optional
clamp, thrust allocation (22) over the controlled DOFs, direction-preserving saturation, command
inversion, diagnostics (11)-(12), faults, safe output and flags. It takes the vehicle from
the oracle's reading of the spec file (:mod:`codegen.oracle.vehicle`) and computes every derived
quantity itself:

* the allocation matrix ``B`` from the thruster positions and directions;
* the allocation by a KKT solve (not the closed-form pseudo-inverse the C uses);
* the command inversion by bisection on ``[n_min, n_max]`` (not the C's table).

It imports nothing outside ``codegen.oracle`` and never imports casadi.

Units: SI, angles in rad; ``eta`` NED pose, ``nu`` body velocity, thrusts ``f`` in N, commands
``n`` normalised.
"""

from __future__ import annotations

import math
from typing import Mapping, Optional

import numpy as np

from .allocation import (_dof_indices, allocation_matrix, box_qp_allocation, command, lost_dofs,
                         min_norm_allocation, saturate)
from .attitude import attitude
from .law import adaptation, control_law, lyapunov

__all__ = ["OracleLoop", "replay"]


def _config(config: Optional[Mapping], defaults: Mapping) -> dict:
    cfg = dict(defaults)
    if config:
        unknown = sorted(set(config) - set(defaults))
        if unknown:
            raise ValueError(f"unknown loop config key(s) {unknown}; known: {sorted(defaults)}")
        cfg.update(config)
    pm = float(cfg["pitch_margin"])
    if not (math.isfinite(pm) and 0.0 < pm < math.pi / 2):
        raise ValueError(f"pitch_margin must be in (0, pi/2), got {pm}")
    for key in ("max_position", "max_linear_speed", "max_angular_speed", "degraded_speed",
                "degraded_turn_rate"):
        v, zero = float(cfg[key]), key.startswith("degraded")     # 0: the governor's "no limit"
        if not (math.isfinite(v) and (v >= 0 if zero else v > 0)):
            raise ValueError(f"{key} must be finite and {'>=' if zero else '>'} 0, got {v}")
        cfg[key] = v
    cfg["pitch_margin"] = pm
    if cfg["safe_output"] not in ("zero", "hold"):
        raise ValueError(f'safe_output must be "zero" or "hold", got {cfg["safe_output"]!r}')
    cfg["adaptive"] = bool(cfg["adaptive"])
    cfg["start_at_setpoint"] = bool(cfg["start_at_setpoint"])
    every = cfg.get("diagnostics_every", 1)
    if isinstance(every, bool) or not isinstance(every, int) or every < 0:
        raise ValueError(f"diagnostics_every must be an integer >= 0, got {every!r}")
    cfg["diagnostics_every"] = every
    windup = cfg.get("anti_windup", "off")
    if windup not in ("off", "scale", "freeze"):
        raise ValueError(f'anti_windup must be "off", "scale" or "freeze", got {windup!r}')
    cfg["anti_windup"] = windup
    return cfg


class OracleLoop:
    """Tick-by-tick oracle of ``<P>_step`` (``c_runtime/README.md``, "The tick, in order").

    Parameters
    ----------
    setup : ControllerSetup
        The controller as the oracle derives it from the spec file
        (:func:`codegen.oracle.vehicle.controller_setup`; only names come from a manifest).
    config : dict, optional
        Keys of the setup's ``loop['config_defaults']`` (the C loop's default_config()).

    State attributes (committed only by fault-free ticks): ``x_r, xr_dot, xr_ddot`` (6,),
    ``theta_hat`` (n_b,), ``started`` (bool), ``f_last, n_last`` (m,) (last valid output, the
    "hold" safe output), ``restart_pending`` (a fault happened since the last valid tick).

    Conventions fixed here (where the README leaves a choice):

    * ``FLAG_RECOVERED`` marks every tick at which the reference is (re)started, including the
      very first valid tick (README table: "the reference was (re)started at this tick").
    * The first valid tick ever uses the start rule (``x_d`` if ``start_at_setpoint`` else
      ``eta``) even if faulted ticks preceded it; later restarts use ``eta``.
    * The range and pitch checks are evaluated only when eta and nu are finite, so a non-finite
      measurement gives FAULT_INPUT alone (plus FAULT_SETPOINT when x_d is also bad).
    * On a faulted tick ``V, L, sigma_norm, wrench_error`` are 0 and ``scale`` is 1.
    * Those four diagnostics are computed only when the count of step() calls (faulted ones
      included) is a multiple of ``diagnostics_every`` (0: never); otherwise they are 0 and
      ``FLAG_DIAGNOSTICS_SKIPPED`` is set.
    """

    def __init__(self, setup, config: Optional[Mapping] = None):
        if not setup.loop:
            raise ValueError("the setup carries no loop conventions (flags, config defaults): "
                             "build it with folder_setup() or pass the manifest's loop section")
        self.bits = dict(setup.loop["flags"])          # the C loop's flag bits, by name
        self.attitude = attitude(setup.attitude)        # poses of 6 (Euler) or 7 (quaternion)
        self.POSE = self.attitude.POSE
        self.tolerance = float(setup.loop.get("quaternion_tolerance", 0.0))
        self.config = _config(config, setup.loop["config_defaults"])
        self.period = float(setup.period)
        self.names = list(setup.names)
        self.t11 = float(setup.t11)
        self.T12 = np.asarray(setup.T12, dtype=float)
        self.K = np.asarray(setup.K, dtype=float)
        self.r = np.asarray(setup.r, dtype=float)
        self.q1 = float(setup.q1)
        self.q2 = np.asarray(setup.q2, dtype=float)
        self.omega = np.asarray(setup.omega, dtype=float)
        self.zeta = np.asarray(setup.zeta, dtype=float)
        self.projection = bool(setup.projection)
        self.gamma = np.asarray(setup.gamma, dtype=float)
        self.lower = np.asarray(setup.lower, dtype=float)
        self.upper = np.asarray(setup.upper, dtype=float)
        self.theta_nominal = np.asarray(setup.theta_b_nominal, dtype=float)

        self.thrusters = list(setup.thrusters)
        self.dofs = _dof_indices(setup.dofs)
        self.m = len(self.thrusters)
        self.weights = np.asarray(setup.weights, dtype=float)
        self.B = allocation_matrix(self.thrusters)
        self.models = [t["model"] for t in self.thrusters]
        groups = {}
        for i, mod in enumerate(self.models):
            groups.setdefault(mod.get("name", id(mod)), (mod, []))[1].append(i)
        self._model_groups = [(mod, np.array(idx)) for mod, idx in groups.values()]
        self.f_min = np.array([float(t["thrust_min"]) for t in self.thrusters])
        self.f_max = np.array([float(t["thrust_max"]) for t in self.thrusters])
        self.n_min = np.array([float(t["model"]["n_min"]) for t in self.thrusters])
        self.n_max = np.array([float(t["model"]["n_max"]) for t in self.thrusters])
        self.method = str(getattr(setup, "method", "scale"))
        self.priority = (np.ones(6) if getattr(setup, "priority", None) is None
                         else np.asarray(setup.priority, dtype=float))
        self.epsilon = float(getattr(setup, "epsilon", 1e-3))
        self.rank_tolerance = float(setup.loop.get("rank_tolerance", 1e-4))

        th0 = self.config["theta_hat0"]
        th0 = self.theta_nominal if th0 is None else np.asarray(th0, dtype=float).reshape(-1)
        if th0.shape != self.theta_nominal.shape or not np.all(np.isfinite(th0)):
            raise ValueError(f"theta_hat0 must be {self.theta_nominal.size} finite numbers")
        self.reset(th0)

    # -- state --------------------------------------------------------------------------------
    def reset(self, theta_hat0=None) -> None:
        """Back to the initial state (not started, theta_hat0 or the current initial value)."""
        if theta_hat0 is not None:
            self._theta0 = np.array(theta_hat0, dtype=float).reshape(-1)
        self.x_r = np.zeros(self.POSE)
        self.x_g = np.zeros(self.POSE)      # the set-point the reference chased at the last tick
        self.xr_dot = np.zeros(6)
        self.xr_ddot = np.zeros(6)
        self.theta_hat = self._theta0.copy()
        self.started = False
        self.restart_pending = False
        self.f_last = np.zeros(self.m)
        self.n_last = np.zeros(self.m)
        self.ticks = 0
        self.failed = 0          # the failure mask of the last tick and its lost DOFs
        self.lost = 0

    # -- one tick -----------------------------------------------------------------------------
    def check_inputs(self, eta, nu, x_d) -> int:
        """Fault bits of step 1 (input checks) for these inputs."""
        cfg = self.config
        flags = 0
        if not (np.all(np.isfinite(eta)) and np.all(np.isfinite(nu)) and self.valid_pose(eta)):
            flags |= self.bits["FAULT_INPUT"]
        else:
            if (np.any(np.abs(eta[:3]) > cfg["max_position"])
                    or np.any(np.abs(nu[:3]) > cfg["max_linear_speed"])
                    or np.any(np.abs(nu[3:]) > cfg["max_angular_speed"])):
                flags |= self.bits["FAULT_RANGE"]
            if self.singular(eta):
                flags |= self.bits["FAULT_PITCH"]
        if not (np.all(np.isfinite(x_d)) and self.valid_pose(x_d)):
            flags |= self.bits["FAULT_SETPOINT"]
        return flags

    def governed(self, start, x_d):
        """The set-point the reference chases: ``x_d``, or with a thruster failed one period on
        from ``start`` toward it at the degraded speed and turn rate (docs/loop.md)."""
        if not self.failed:
            return x_d.copy()
        cfg = self.config
        return self.attitude.govern(start, x_d, cfg["degraded_speed"] * self.period,
                                    cfg["degraded_turn_rate"] * self.period)

    def _failed_bits(self) -> int:
        return self.bits["FLAG_THRUSTER_FAILED"] if self.failed else 0

    def _safe(self, flags: int) -> dict:
        self.restart_pending = True
        off = self._off()
        if self.config["safe_output"] == "hold":
            f, n = np.where(off, 0.0, self.f_last), np.where(off, 0.0, self.n_last)
        else:
            f, n = np.zeros(self.m), np.zeros(self.m)
        return {"tau": np.zeros(6), "tau_achieved": self.B @ f, "f": f, "n": n,
                "V": 0.0, "L": 0.0, "sigma_norm": 0.0, "wrench_error": 0.0, "scale": 1.0,
                "lost_dofs": self.lost,
                "flags": int(flags | self.bits["FLAG_SAFE_OUTPUT"] | self._failed_bits())}

    def _off(self) -> np.ndarray:
        """Per thruster: reported failed at this tick."""
        return np.array([(self.failed >> i) & 1 == 1 for i in range(self.m)])

    def allocate(self, tau):
        """(f, scale, saturated) of steps 5-6: the box QP (method "constrained", or any failed
        thruster: its box [0, 0]) or the pseudo-inverse (22) and the uniform scaling."""
        off = self._off()
        if self.method == "constrained" or off.any():
            lo, hi = np.where(off, 0.0, self.f_min), np.where(off, 0.0, self.f_max)
            f = box_qp_allocation(self.B, self.dofs, self.weights, self.priority, self.epsilon,
                                  tau, lo, hi)
            span = np.maximum(self.f_max - self.f_min, 1.0)
            at_bound = (np.abs(f - lo) <= 1e-9 * span) | (np.abs(hi - f) <= 1e-9 * span)
            return f, 1.0, bool(np.any(at_bound & ~off))
        f_sat, s = saturate(min_norm_allocation(self.B, self.dofs, self.weights, tau),
                            self.f_min, self.f_max)
        return f_sat, s, s < 1.0

    def adapt(self, law, eta, nu, x_r, xr_dot, xr_ddot, theta_hat, k: float):
        """Step 6: theta_hat after the adaptation (27) with its rate times k, explicit Euler over
        the period, then the projection clamp (the estimates unchanged when not adaptive)."""
        if not self.config["adaptive"]:
            return theta_hat.copy()
        rate = k * self.rate(law, eta, nu, x_r, xr_dot, xr_ddot, theta_hat)
        theta_new = theta_hat + self.period * rate
        if self.projection:
            theta_new = np.minimum(np.maximum(theta_new, self.lower), self.upper)
        return theta_new

    def windup_factor(self, tau, tau_achieved, saturated: bool) -> float:
        """The factor k of the adaptation rate (docs/controller.md, "Adaptation and saturation"):
        1 on a tick whose wrench was delivered (no healthy thruster at a limit, no controlled DOF
        lost to a failure: the healthy thrusters make up for a failed one) or
        with anti_windup "off"; else 0 ("freeze") or the delivered fraction of tau along itself
        over the controlled DOFs, <tau_a, tau>_S / |tau_S|^2 in [0, 1] ("scale")."""
        mode = self.config["anti_windup"]
        if mode == "off" or not (saturated or self.lost):
            return 1.0
        if mode == "freeze":
            return 0.0
        t, a = tau[self.dofs], tau_achieved[self.dofs]
        den = float(t @ t)
        return float(np.clip(a @ t / den, 0.0, 1.0)) if den > 0 else 1.0

    def step(self, eta, nu, x_d, failed: int = 0) -> dict:
        """One control tick. ``failed``: the measurement's mask of failed thrusters (bit i:
        thruster i). Returns ``tau`` (6), ``tau_achieved`` (6, B f), ``f`` (m, after
        saturation), ``n`` (m), ``V``, ``L``, ``sigma_norm``, ``wrench_error``, ``scale``,
        ``lost_dofs`` (int), ``flags`` (int)."""
        eta = np.array(eta, dtype=float).reshape(self.POSE)
        nu = np.array(nu, dtype=float).reshape(6)
        x_d = np.array(x_d, dtype=float).reshape(self.POSE)
        self.ticks += 1
        failed = int(failed) & ((1 << self.m) - 1)       # bits beyond the thrusters ignored
        if failed != self.failed:
            self.failed = failed
            self.lost = lost_dofs(self.B, self.dofs, failed, self.rank_tolerance)
        every = self.config["diagnostics_every"]
        diagnose = every > 0 and self.ticks % every == 0

        # 1. input checks
        flags = self.check_inputs(eta, nu, x_d)
        if flags:
            return self._safe(flags)

        with np.errstate(all="ignore"):
            eta, x_d = self.normalise(eta), self.normalise(x_d)
            # 2. reference model (9), chasing x_d or, while a thruster is failed, the governed
            # set-point one period on toward it (from the restart pose, else the last one)
            if not self.started or self.restart_pending:
                if not self.started and self.config["start_at_setpoint"]:
                    x_r = x_d.copy()
                else:
                    x_r = eta.copy()
                x_g = self.governed(x_r, x_d)
                xr_dot = np.zeros(6)
                xr_ddot = self.reference_accel(x_r, xr_dot, x_g)
                flags |= self.bits["FLAG_RECOVERED"]
            else:
                x_g = self.governed(self.x_g, x_d)
                x_r, xr_dot, xr_ddot = self.reference_step(x_g)
            theta_hat = self.theta_hat
            # 3. control law (19)-(21) with the estimate before the update
            law = self.law(eta, nu, x_r, xr_dot, xr_ddot, theta_hat)
            tau = law["tau"]
            # 4.-5. allocation (22) over the controlled DOFs and the saturation (or the box QP)
            f_sat, s, saturated = self.allocate(tau)
            f_alloc = f_sat
            if saturated:
                flags |= self.bits["FLAG_SATURATED"]
            # 6. adaptation (27), the rate times the windup factor
            theta_new = self.adapt(law, eta, nu, x_r, xr_dot, xr_ddot, theta_hat,
                                   self.windup_factor(tau, self.B @ f_sat, saturated))
            tau_achieved = self.B @ f_sat
            # 7. command inversion
            n = np.empty(self.m)
            for model, idx in self._model_groups:
                n[idx] = command(model, f_sat[idx])
            # 8. diagnostics (estimate stands in for the truth), at every k-th tick
            if diagnose:
                diag = self._diagnostics(law, eta, nu, x_r, xr_dot, theta_hat, tau - tau_achieved)
            else:
                diag = dict.fromkeys(("V", "L", "sigma_norm", "wrench_error"), 0.0)
                flags |= self.bits["FLAG_DIAGNOSTICS_SKIPPED"]
            # 9. final guard, clamp of the commands
            finite = (np.all(np.isfinite(tau)) and np.all(np.isfinite(theta_new))
                      and np.all(np.isfinite(f_alloc)) and np.all(np.isfinite(f_sat))
                      and np.all(np.isfinite(n)))
        if not finite:
            return self._safe(self.bits["FAULT_INTERNAL"])
        n = np.minimum(np.maximum(n, self.n_min), self.n_max)
        n[self._off()] = 0.0          # a failed thruster: the zero-thrust command

        # commit
        self.x_g = x_g
        self.x_r, self.xr_dot, self.xr_ddot = x_r, xr_dot, xr_ddot
        self.theta_hat = theta_new
        self.started = True
        self.restart_pending = False
        self.f_last, self.n_last = f_sat.copy(), n.copy()
        return {"tau": tau.copy(), "tau_achieved": tau_achieved, "f": f_sat.copy(), "n": n,
                **diag, "scale": s, "lost_dofs": self.lost,
                "flags": int(flags | self._failed_bits())}

    def _diagnostics(self, law, eta, nu, x_r, xr_dot, theta_hat, wrench_gap) -> dict:
        """V (12), L (11) with the estimate as truth, |sigma|, |tau - B f| over the controlled DOFs."""
        ly = self.lyapunov(law, eta, nu, x_r, xr_dot, theta_hat)
        return {"V": ly["V"], "L": ly["L"], "sigma_norm": float(np.linalg.norm(law["sigma"])),
                "wrench_error": float(np.linalg.norm(wrench_gap[self.dofs]))}

    # -- the attitude's pieces (codegen/oracle/attitude.py) ---------------------------------
    def valid_pose(self, pose) -> bool:
        return self.attitude.valid(pose, self.tolerance)

    def singular(self, eta) -> bool:
        return self.attitude.singular(eta, self.config["pitch_margin"])

    def normalise(self, pose):
        return self.attitude.normalise(pose)

    def reference_accel(self, x_r, xr_dot, x_d):
        return self.attitude.reference_accel(self.omega, self.zeta, x_r, xr_dot, x_d)

    def reference_step(self, x_d):
        return self.attitude.reference_step(self.omega, self.zeta, self.period, self.x_r,
                                            self.xr_dot, x_d)

    def law(self, eta, nu, x_r, xr_dot, xr_ddot, theta_hat) -> dict:
        return control_law(eta, nu, x_r, xr_dot, xr_ddot, theta_hat, self.names, self.t11,
                           self.T12, self.r, self.attitude)

    def rate(self, law, eta, nu, x_r, xr_dot, xr_ddot, theta_hat):
        bounds = {"lower": self.lower, "upper": self.upper} if self.projection else {}
        return adaptation(eta, nu, x_r, xr_dot, xr_ddot, theta_hat, self.names, self.t11,
                          self.T12, self.gamma, **bounds, attitude=self.attitude)

    def lyapunov(self, law, eta, nu, x_r, xr_dot, theta_hat) -> dict:
        return lyapunov(eta, nu, x_r, xr_dot, theta_hat, theta_hat, self.names, self.t11,
                        self.T12, self.K, self.r, self.q1, self.q2, self.gamma, self.attitude)


def replay(setup, measurements, setpoints, config: Optional[Mapping] = None) -> dict:
    """Run :class:`OracleLoop` over a recorded sequence, tick by tick.

    Parameters
    ----------
    measurements : (N, P + 6) array_like, rows ``[eta | nu]`` (P: the attitude's pose, 6 or 7)
    setpoints : (N, P) array_like, rows ``x_d``

    Returns
    -------
    dict of arrays over the N ticks: the step outputs ``tau, tau_achieved`` (N, 6), ``f, n``
    (N, m), ``V, L, sigma_norm, wrench_error, scale`` (N,), ``flags`` (N,) int64, and the state
    after each tick ``x_r`` (N, P), ``xr_dot, xr_ddot`` (N, 6), ``theta_hat`` (N, n_b),
    ``started`` (N,) bool.
    """
    loop = OracleLoop(setup, config)
    P = loop.POSE
    meas = np.asarray(measurements, dtype=float)
    sps = np.asarray(setpoints, dtype=float)
    if meas.ndim != 2 or meas.shape[1] != P + 6:
        raise ValueError(f"measurements must be (N, {P + 6}), got {meas.shape}")
    if sps.shape != (meas.shape[0], P):
        raise ValueError(f"setpoints must be ({meas.shape[0]}, {P}), got {sps.shape}")
    rows = []
    for k in range(meas.shape[0]):
        with np.errstate(all="ignore"):
            res = loop.step(meas[k, :P], meas[k, P:], sps[k])
        rows.append(dict(res, x_r=loop.x_r, xr_dot=loop.xr_dot, xr_ddot=loop.xr_ddot,
                         theta_hat=loop.theta_hat, started=loop.started))
    out = {key: np.array([r[key] for r in rows]) for key in rows[0]}
    out["flags"] = out["flags"].astype(np.int64)
    return out
