"""The plants of the Python closed loop (codegen/sim/simulator.py ``fly``): the SIL plant of C
(:class:`CPlant`) and its mirror in Python (:class:`PythonPlant`, the python engine's, which
checks uvac_sil.c tick for tick), and the mirror of its sensors (:class:`Measurements`).

The mirror's arithmetic and the order of its operations are those of uvac_sil.c (double
precision; the model (a failed thruster gives no thrust, reported to the loop in
measurement.failed at once): docs/simulation.md, "A plant that bites back", and uvac_sil.h). Over a
plant step h the lag's mean thrust is target + (f - target)(1 - e^{-h/T}) T/h, a ramp's
f +- r h / 2. The noise is drawn eta[i] then nu[i] for i = 0..5 where the std is non-zero; with
a quaternion pose [p; q] the attitude draws d make a small body rotation, q (x) [1; d/2],
normalised.
"""

from __future__ import annotations

import math

import numpy as np

from codegen import oracle
from codegen.facts import PLANT_STOP_NAMES
from codegen.model.integrate import rk4

MASK = (1 << 64) - 1
DEFAULT_RNG = 0x9E3779B97F4A7C15   # plant_init()'s generator state


def seed_state(seed: int | None) -> int:
    """The generator state of a seed (as LoopLibrary.plant() sets it)."""
    return DEFAULT_RNG if seed is None else ((int(seed) * 0x9E3779B97F4A7C15 + 1) & MASK) or 1


class Noise:
    """xorshift64* uniform in (0, 1) (24 bits) and Box-Muller, as uvac_sil.c draws them."""

    def __init__(self, state: int = DEFAULT_RNG):
        self.state = state

    def uniform(self) -> float:
        x = self.state
        x ^= x >> 12
        x ^= (x << 25) & MASK
        x ^= x >> 27
        self.state = x
        return (float(((x * 0x2545F4914F6CDD1D) & MASK) >> 40) + 0.5) / 16777216.0

    def gaussian(self) -> float:
        u1, u2 = self.uniform(), self.uniform()
        return math.sqrt(-2.0 * math.log(u1)) * math.cos(2.0 * math.pi * u2)


class Thrusters:
    """Dynamics of m thrusters: per-thruster time constant [s], rate limit [N/s] (0: none) and
    command deadband; ``f`` is the thrust state [N], from rest."""

    def __init__(self, time_constant=(), rate_limit=(), deadband=()):
        self.time_constant, self.rate_limit, self.deadband = (
            np.asarray(v, dtype=float) for v in (time_constant, rate_limit, deadband))
        self.f = np.zeros(self.time_constant.size)

    def step(self, n: np.ndarray, target: np.ndarray, h: float) -> np.ndarray:
        """Advance the thrust state over h toward ``target`` = F(n); returns the mean thrust."""
        mean = np.empty_like(self.f)
        for i in range(self.f.size):
            f, T, r = float(self.f[i]), float(self.time_constant[i]), float(self.rate_limit[i])
            tgt = 0.0 if abs(float(n[i])) < self.deadband[i] else float(target[i])
            if T > 0:
                x = h / T
                decay = -math.expm1(-x)
                f_new = tgt + (f - tgt) * (1 - decay)
                m = tgt + (f - tgt) * decay / x
            else:
                f_new = m = tgt
            if r > 0 and abs(f_new - f) > r * h:
                step = r * h if f_new > f else -r * h
                f_new = f + step
                m = f + step / 2
            self.f[i] = f_new
            mean[i] = m
        return mean


class Measurements:
    """The loop's view of the plant: its state ``delay`` ticks ago, plus noise (std per eta, nu)."""

    def __init__(self, delay: int = 0, noise=None, rng_state: int = DEFAULT_RNG, pose: int = 6):
        self.delay, self.pose = int(delay), int(pose)
        self.std = np.zeros(12) if noise is None else np.asarray(noise, dtype=float).reshape(12)
        self.rng = Noise(rng_state)
        self.past: list[np.ndarray] = []

    def measure(self, eta: np.ndarray, nu: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        k = len(self.past)
        self.past.append(np.concatenate([eta, nu]))
        seen = self.past[k - min(self.delay, k)]
        m_eta, m_nu = seen[:self.pose].copy(), seen[self.pose:].copy()
        d = np.zeros(6)
        for i in range(6):
            if self.std[i] != 0:
                d[i] = self.std[i] * self.rng.gaussian()
            if self.std[6 + i] != 0:
                m_nu[i] += self.std[6 + i] * self.rng.gaussian()
        if self.pose == 6:
            return m_eta + d, m_nu
        q, h = m_eta[3:], d[3:] / 2
        turned = np.r_[q[0] - q[1:] @ h, q[1:] + q[0] * h + np.cross(q[1:], h)]
        return np.r_[m_eta[:3] + d[:3], turned / np.sqrt(turned @ turned)], m_nu


def stop_of(eta, nu) -> str | None:
    """Why the plant stops at this state (codegen.facts.PLANT_STOPS), None while it runs: as
    uvac_sil.c's plant_step decides."""
    if not (np.all(np.isfinite(eta)) and np.all(np.isfinite(nu))):
        return "NONFINITE"
    return "SURFACED" if eta[2] < 0 else None


class CPlant:
    """The SIL plant of c_runtime/src/uvac_sil.c through the loop library: ``eta, nu, f`` (copies)
    and ``advance(n, h, steps)`` (False when the plant stopped: ``stopped`` says why)."""

    def __init__(self, lp, plant):
        self.lp, self.plant = lp, plant

    @property
    def stopped(self) -> str | None:
        return PLANT_STOP_NAMES.get(self.plant.stopped)

    eta = property(lambda self: np.array(self.plant.eta[:]))
    nu = property(lambda self: np.array(self.plant.nu[:]))
    f = property(lambda self: np.array(self.plant.f[:]))

    def advance(self, n, h: float, steps: int) -> bool:
        return all(self.lp.plant_step(self.plant, n, h) == 0 for _ in range(steps))


class PythonPlant:
    """uvac_sil.c's plant in Python: the thrusters of :class:`Thrusters` with the oracle's thrust
    curves and allocation matrix, and the rigid body (:meth:`body_step`). ``thrusters``: the
    keyword arguments of :class:`Thrusters` (None: no thrusters, the rigid body alone)."""

    def __init__(self, lib, setup, theta, eta0, current=(0.0, 0.0, 0.0), external=None,
                 thrusters=None, failure=None):
        self._rate = lib.bind("plant_dynamics")
        self.theta = np.asarray(theta, dtype=float)
        self.v_c = np.asarray(current, dtype=float)
        self.external = np.zeros(6) if external is None else np.asarray(external, dtype=float)
        self.att = oracle.ATTITUDES[setup.attitude]
        self.models = [t["model"] for t in setup.thrusters]
        self.B = oracle.allocation_matrix(setup.thrusters)
        self.actuators = Thrusters(**(thrusters or {}))
        self.eta, self.nu = np.array(eta0, dtype=float), np.zeros(6)
        self.stopped = None
        # (mask, start tick, end tick or None[, silent]), as uvac_sil.c's plant
        self.failure = failure
        self.failed = 0             # the thrusters failed at the current tick

    def failed_at(self, tick: int) -> int:
        """The mask the loop is told at a tick (uvac_sil.c measure(): 0 for a silent failure);
        sets ``failed``, the thrusters that have failed in the plant."""
        self.failed, silent = 0, False
        if self.failure is not None:
            mask, start, end, *rest = self.failure
            silent = bool(rest and rest[0])
            if tick >= start and (end is None or tick < end):
                self.failed = int(mask)
        return 0 if silent else self.failed

    @property
    def f(self):
        return self.actuators.f.copy()

    def rate(self, eta, nu, tau):
        """(pose rate, nu_dot) under tau, the current and the external wrench."""
        if self.external.any():
            tau = tau + np.r_[self.att.rotation(eta).T @ self.external[:3], self.external[3:]]
        return tuple(a.copy() for a in self._rate(eta=eta, nu=nu, tau=tau, v_c=self.v_c,
                                                  theta=self.theta))

    def body_step(self, eta, nu, tau, h: float):
        """One RK4 step of the rigid body over h with tau held, a quaternion normalised."""
        eta, nu = rk4(lambda e, n: self.rate(e, n, tau), (eta, nu), h)
        return self.att.normalise(eta), nu

    def advance(self, n, h: float, steps: int) -> bool:
        """steps plant steps under the commands n; False when the plant stopped (``stopped``)."""
        target = np.array([0.0 if self.failed >> i & 1 else oracle.thrust(m, x)
                           for i, (m, x) in enumerate(zip(self.models, n))])
        for _ in range(steps):
            tau = self.B @ self.actuators.step(n, target, h)
            self.eta, self.nu = self.body_step(self.eta, self.nu, tau, h)
            self.stopped = stop_of(self.eta, self.nu)
            if self.stopped:
                return False
        return True
