"""Thrust from the maker's data: static thrust against PWM, one sheet per supply voltage, read
from CSV, fitted monotone with the deadband kept as a deadband, interpolated in the battery
voltage and inverted on the whole-microsecond PWMs an ESC takes (docs/thrust-tables.md).

The forward map F(p, V) [N] of a PWM p [µs] at a supply voltage V [V]: per sheet j a monotone
fit F_j (isotonic regression on each side of neutral, then the monotone cubic PCHIP through the
fitted nodes, identically zero between zero nodes), and between the sheets

    F(p, V) = (1 - w) F_j(p) + w F_{j+1}(p),   w = (V - V_j) / (V_{j+1} - V_j),

with V clamped to [V_first, V_last] (and flagged). The inverse takes, of the whole PWMs, the one
whose thrust is nearest the request, so |F(p(f, V), V) - f| is at most half the thrust change
of one PWM step there, below ``ThrustTable.bound / 2`` at every voltage (a step at V is a convex
combination of the sheets' steps).

Reading the files (the format and its checks) lives one layer down, in
``codegen/spec/thrust_csv.py``, so that the spec can check its ``pwm_table`` key at load.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import PchipInterpolator

from codegen.errors import InputError
from codegen.spec import ThrustModel
from codegen.spec.thrust_csv import (FORCE_COLUMN, KGF, NEUTRAL_PWM, PUBLISHED_COLUMNS,  # noqa: F401
                                     PWM_COLUMN, VOLTAGE_COLUMN, ThrustTableError, read_csv,
                                     read_sheets)


@dataclass(frozen=True, eq=False)
class Sheet:
    """One voltage's data and its monotone fit, on the data's PWMs with neutral added."""

    voltage: float            # V
    source: str               # the file and lines it was read from
    pwm: np.ndarray           # µs, strictly increasing nodes
    raw: np.ndarray           # N, the data at the nodes (0 at neutral)
    fitted: np.ndarray        # N, the monotone fit at the nodes: <= 0 below neutral, >= 0 above

    @property
    def deadband(self) -> tuple[float, float]:
        """(lowest, highest) node of zero fitted thrust [µs]: one run around neutral."""
        zero = self.pwm[self.fitted == 0.0]
        return float(zero.min()), float(zero.max())


@dataclass(frozen=True)
class PwmCommand:
    """The answer of :meth:`ThrustTable.pwm_for`, one entry per request."""

    pwm: np.ndarray           # µs, whole numbers in [pwm_min, pwm_max]; neutral for zero thrust
    thrust: np.ndarray        # N, what that PWM gives at the (clamped) voltage
    saturated: np.ndarray     # the request is beyond what the voltage gives: the end PWM
    voltage_clamped: np.ndarray   # the voltage is outside the sheets': the nearest sheet's


def isotonic(y) -> np.ndarray:
    """The non-decreasing sequence nearest to ``y`` in least squares (pool adjacent violators):
    a run that decreases is replaced by its mean."""
    means, counts = [], []
    for v in np.asarray(y, dtype=float):
        means.append(float(v))
        counts.append(1)
        while len(means) > 1 and means[-2] > means[-1]:
            m, n = means.pop(), counts.pop()
            means[-1] = (means[-1] * counts[-1] + m * n) / (counts[-1] + n)
            counts[-1] += n
    return np.repeat(means, counts)


def monotone_fit(pwm, force, neutral: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(nodes, raw, fitted): the isotonic fit of each side of ``neutral``, reverse thrust clipped
    to <= 0 and forward thrust to >= 0 (the bounded isotonic fit), zero at neutral. Zeros stay
    zeros: the deadband is a run of zero nodes, not a slope through them."""
    pwm, force = np.asarray(pwm, dtype=float), np.asarray(force, dtype=float)
    below, above = pwm < neutral, pwm > neutral
    nodes = np.r_[pwm[below], neutral, pwm[above]]
    raw = np.r_[force[below], 0.0, force[above]]
    fitted = np.r_[np.minimum(isotonic(force[below]), 0.0), 0.0,
                   np.maximum(isotonic(force[above]), 0.0)]
    return nodes, raw, fitted


class ThrustTable:
    """Static thrust F(p, V) [N] of a whole-µs PWM p at supply voltage V, from the maker's
    sheets; vectorised over numpy arrays (broadcast), numbers or arrays in, arrays out."""

    def __init__(self, sheets: list[Sheet], neutral: int = NEUTRAL_PWM):
        self.sheets = sorted(sheets, key=lambda s: s.voltage)
        self.voltages = np.array([s.voltage for s in self.sheets])
        self.neutral = int(neutral)
        self.pwm_min, self.pwm_max = int(self.sheets[0].pwm[0]), int(self.sheets[0].pwm[-1])
        self.pwm_grid = np.arange(self.pwm_min, self.pwm_max + 1)
        self._splines = [PchipInterpolator(s.pwm, s.fitted, extrapolate=False) for s in self.sheets]
        self._grid = self._sheet_values(self.pwm_grid)
        # N: the largest thrust change of one PWM step on any sheet, a bound at every voltage
        self.bound = float(np.max(np.diff(self._grid, axis=1)))

    @classmethod
    def from_files(cls, paths, voltages=None, neutral: int = NEUTRAL_PWM) -> "ThrustTable":
        """Read and fit the sheets of one or more CSV files (:func:`read_csv`); ``voltages``, if
        given, one per file (None where the file has its ``Voltage (V)`` column). Force in kgf
        becomes N (x 9.80665)."""
        raw = read_sheets(paths, voltages, neutral)
        sheets = [Sheet(v, where, *monotone_fit(pwm, kgf * KGF, neutral))
                  for v, pwm, kgf, where in raw]
        problems = [f"{s.source}: the fit gives no {side} thrust (a sheet needs force of that "
                    f"sign on that side of neutral {neutral} µs)"
                    for s in sheets for side, end in (("reverse", 0), ("forward", -1))
                    if s.fitted[end] == 0.0]
        if problems:
            raise ThrustTableError(problems)
        return cls(sheets, neutral)

    def _sheet_values(self, p: np.ndarray) -> np.ndarray:
        """F_j(p) for every sheet j (axis 0), p in range: the PCHIP value held between its
        interval's node values, which it lies between but for rounding (so a run of equal nodes,
        the deadband, is exactly constant and F_j is non-decreasing to the last bit)."""
        out = []
        for sheet, spline in zip(self.sheets, self._splines):
            i = np.clip(np.searchsorted(sheet.pwm, p, side="right") - 1, 0, len(sheet.pwm) - 2)
            out.append(np.clip(spline(p), sheet.fitted[i], sheet.fitted[i + 1]))
        return np.array(out)

    def _bracket(self, voltage):
        """(j, j + 1, w, clamped): the sheets around each voltage and the weight of the upper."""
        V = np.asarray(voltage, dtype=float)
        _finite(V, "voltage")
        Vs = self.voltages
        clamped = (V < Vs[0]) | (V > Vs[-1])
        Vc = np.clip(V, Vs[0], Vs[-1])
        if len(Vs) == 1:
            j = np.zeros(V.shape, dtype=int)
            return j, j, np.zeros(V.shape), clamped
        j = np.clip(np.searchsorted(Vs, Vc, side="right") - 1, 0, len(Vs) - 2)
        return j, j + 1, (Vc - Vs[j]) / (Vs[j + 1] - Vs[j]), clamped

    def thrust_at(self, pwm, voltage) -> np.ndarray:
        """F(p, V) [N]: a PWM outside [pwm_min, pwm_max] gives the end's thrust (the ESC
        saturates), a voltage outside the sheets' the nearest sheet's (:meth:`voltage_in_range`)."""
        p, V = np.broadcast_arrays(np.asarray(pwm, dtype=float), np.asarray(voltage, dtype=float))
        _finite(p, "PWM")
        p = np.clip(p, self.pwm_min, self.pwm_max)
        j0, j1, w, _ = self._bracket(V)
        values = self._sheet_values(p)
        pick = lambda j: np.take_along_axis(values, j[None], axis=0)[0]   # noqa: E731
        return (1.0 - w) * pick(j0) + w * pick(j1)

    def voltage_in_range(self, voltage) -> np.ndarray:
        """True where the voltage lies within the sheets' (no clamping)."""
        return ~self._bracket(voltage)[3]

    def pwm_for(self, thrust, voltage) -> PwmCommand:
        """The whole PWM whose thrust at ``voltage`` is nearest ``thrust`` [N] (ties: the one
        nearer neutral); zero thrust (the request, or the nearest) is the neutral PWM; beyond the
        voltage's range, the end PWM, flagged ``saturated``."""
        f, V = np.broadcast_arrays(np.asarray(thrust, dtype=float), np.asarray(voltage, dtype=float))
        _finite(f, "thrust")
        j0, j1, w, clamped = self._bracket(V)
        K = len(self.pwm_grid)
        G = lambda k: (1.0 - w) * self._grid[j0, k] + w * self._grid[j1, k]   # noqa: E731
        lo = np.empty(f.shape, dtype=int)
        for v in np.unique(V):   # one row of the table per voltage (a tick has one voltage)
            at = V == v          # the first k with G(k) >= f: G(k - 1) < f <= G(k)
            lo[at] = np.searchsorted(self._at(v), f[at], side="left")
        up, down = np.minimum(lo, K - 1), np.maximum(lo - 1, 0)
        miss_down, miss_up = f - G(down), G(up) - f
        take_down = np.where(f > 0, miss_down <= miss_up, miss_down < miss_up)
        over, under = lo == K, (lo == 0) & (G(0) > f)
        k = np.where(over, K - 1, np.where(under | ~take_down, up, down))
        delivered = G(k)
        pwm = np.where(delivered == 0.0, self.neutral, self.pwm_min + k)
        return PwmCommand(pwm, delivered, over | under, clamped)

    def thrust_range(self, voltage) -> tuple[np.ndarray, np.ndarray]:
        """(F(pwm_min, V), F(pwm_max, V)) [N]: the most negative and most positive thrust."""
        return self.thrust_at(self.pwm_min, voltage), self.thrust_at(self.pwm_max, voltage)

    def _at(self, voltage: float) -> np.ndarray:
        """F at every whole PWM at one voltage."""
        j0, j1, w, _ = self._bracket(float(voltage))
        return (1.0 - w) * self._grid[j0] + w * self._grid[j1]

    def deadband(self, voltage: float) -> tuple[int, int]:
        """(lowest, highest) whole PWM of zero thrust at ``voltage`` [µs]."""
        zero = self.pwm_grid[self._at(voltage) == 0.0]
        return int(zero.min()), int(zero.max())

    def step_bound(self, voltage: float) -> float:
        """The largest thrust change of one PWM step at ``voltage`` [N] (<= ``bound``)."""
        return float(np.max(np.diff(self._at(voltage))))


def _finite(x: np.ndarray, what: str) -> None:
    if not np.all(np.isfinite(x)):
        raise InputError(f"thrust table: every {what} must be a finite number (got "
                         f"{np.count_nonzero(~np.isfinite(x))} that are not)")


@dataclass(frozen=True)
class PolynomialFit:
    """The project's polynomial thrust model fitted to a table at one voltage: the command n is
    normalised, PWM = neutral + n * half_range (docs/spec.md, "[thrust_models.NAME]")."""

    model: ThrustModel        # accepted by the spec's own rules
    voltage: float            # V
    half_range: float         # µs per unit command: (pwm_max - pwm_min) / 2
    residual: float           # N: max |F(n(p)) - F(p, V)| over the whole PWMs outside the deadband

    def spec_table(self) -> dict:
        """The ``[thrust_models.NAME]`` table, as a dict for TOML."""
        m = self.model
        return {"kind": "polynomial", "powers": list(m.powers),
                "coefficients": list(m.coefficients), "n_range": [m.n_min, m.n_max],
                "deadband": m.deadband}


def polynomial_fit(table: ThrustTable, voltage: float, powers=(1, 2, 3, 4, 5),
                   name: str = "table") -> PolynomialFit:
    """Least squares F(n) = sum c_p n^p to the table at ``voltage`` over the whole PWMs outside
    its deadband, n = (p - neutral) / half_range; ``deadband`` the smaller half-width of the
    zero-thrust span in command units (the SIL plant's key: |n| below it gives no thrust).

    Raises
    ------
    InputError
        When the curve breaks a rule of the spec (checked by the spec's own parser: F(0) = 0,
        strictly increasing on n_range), with the spec's message: choose other ``powers``.
    """
    from codegen.spec.readers import _Problems
    from codegen.spec.thrusters import _parse_thrust_model

    h = (table.pwm_max - table.pwm_min) / 2.0
    F = table._at(voltage)
    lo, hi = table.deadband(voltage)
    outside = (table.pwm_grid < lo) | (table.pwm_grid > hi)
    n = (table.pwm_grid - table.neutral) / h
    A = n[outside, None] ** np.asarray(powers, dtype=float)
    coefficients = np.linalg.lstsq(A, F[outside], rcond=None)[0]
    spec = {"kind": "polynomial", "powers": [int(p) for p in powers],
            "coefficients": [float(c) for c in coefficients],
            "n_range": [(table.pwm_min - table.neutral) / h, (table.pwm_max - table.neutral) / h],
            "deadband": min(table.neutral - lo, hi - table.neutral) / h}
    problems = _Problems()
    model = _parse_thrust_model(problems, name, spec)   # the spec's rules, in one home
    if model is None:
        raise InputError(f"the polynomial of powers {list(powers)} fitted to the {voltage:g} V "
                         "table is no thrust model of the spec: " + "; ".join(problems) +
                         "; choose other powers")
    residual = float(np.max(np.abs(model.thrust(n[outside]) - F[outside])))
    return PolynomialFit(model, float(voltage), h, residual)


def spec_tables(spec) -> list:
    """The ThrustTable of every thruster of a spec, the spec's order: its model's ``pwm_table``
    read and fitted (one table per model, shared), None for a thruster without one. Raises
    ThrustTableError when a fit gives no thrust of a sign (the format was checked at load)."""
    by_model = {}
    for t in spec.pwm_tables:
        try:
            by_model[t.model] = ThrustTable.from_files(t.paths)
        except ThrustTableError as err:      # the field it came from, as the spec's problems
            raise ThrustTableError([f"thrust_models.{t.model}.pwm_table: {problem}"
                                    for problem in err.problems]) from err
    return [by_model.get(t.model.name) for t in spec.thrusters]


def nominal_voltage(tables) -> float | None:
    """The voltage a bridge assumes before the first BATTERY_STATUS: the middle of the sheets'
    range of the first table (14 V for sheets at 12 and 16 V); None without tables."""
    table = next((t for t in tables if t is not None), None)
    return None if table is None else float(0.5 * (table.voltages[0] + table.voltages[-1]))
