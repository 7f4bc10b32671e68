"""The SIL plant's thrusters and measurements in Python: the mirror of c_runtime/src/uvac_sil.c.

The python engine of the simulator (the oracle's tick around the plant in Python) uses these so
that it agrees with the C engine tick for tick, with thruster dynamics, measurement delay and
noise. The arithmetic and the order of the operations are those of uvac_sil.c (double
precision); see uvac_sil.h for the model:

* thrust target F_i(n_i), zero where |n_i| < deadband_i;
* first-order lag over a plant step h (exact with the target held):
  f+ = target + (f - target) e^{-h/T}, mean over the step target + (f - target)(1 - e^{-h/T}) T/h;
* then the rate limit: where |f+ - f| > r h, a ramp f+ = f +- r h with mean f +- r h / 2;
* the rigid body sees the mean thrust of the step;
* the loop sees the plant state ``delay`` ticks ago, plus Gaussian noise (xorshift64* and
  Box-Muller, drawn eta[i] then nu[i] for i = 0..5 where the std is non-zero); with a
  quaternion pose [p; q] the attitude draws d make a small body rotation, q (x) [1; d/2],
  normalised.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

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


@dataclass
class Thrusters:
    """Dynamics of m thrusters: per-thruster time constant [s], rate limit [N/s] (0: none) and
    command deadband; ``f`` is the thrust state [N]."""

    time_constant: np.ndarray
    rate_limit: np.ndarray
    deadband: np.ndarray
    f: np.ndarray = field(default=None)

    def __post_init__(self):
        self.time_constant = np.asarray(self.time_constant, dtype=float)
        self.rate_limit = np.asarray(self.rate_limit, dtype=float)
        self.deadband = np.asarray(self.deadband, dtype=float)
        if self.f is None:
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
