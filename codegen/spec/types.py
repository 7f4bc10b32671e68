"""The validated, immutable description of a vehicle: VehicleSpec and its parts."""

from __future__ import annotations

import hashlib
import json
import pathlib
from dataclasses import dataclass

import numpy as np

from codegen.spec.physics import _b_alloc, _m_rb


def integer_power(x: np.ndarray, p: int) -> np.ndarray:
    """x**p by p - 1 multiplications, left to right: the same bits on every CPU and numpy
    version (numpy's power dispatches to SIMD code that differs from libm's pow by an ulp on some
    of them, and the command tables built from F are in the golden files)."""
    out = np.ones_like(x)
    for _ in range(p):
        out = out * x
    return out


@dataclass(frozen=True)
class ThrustModel:
    """Static thrust curve F(n) [N] of a normalised command n in [n_min, n_max] within [-1, 1],
    and the thruster's dynamics for the SIL plant (docs/spec.md, "[thrust_models.NAME]")."""

    name: str
    kind: str
    powers: tuple[int, ...]
    coefficients: tuple[float, ...]
    K: float | None
    n_min: float = -1.0
    n_max: float = 1.0
    time_constant: float = 0.0   # s, first-order lag of the thrust (0: instantaneous)
    rate_limit: float = 0.0      # N/s, largest |dF/dt| (0: none)
    deadband: float = 0.0        # |n| below this gives no thrust

    def thrust(self, n: float | np.ndarray) -> float | np.ndarray:
        """Thrust F(n) in N for the command n (scalar in, float out; array in, array out)."""
        x = np.asarray(n, dtype=float)
        if self.kind == "quadratic":
            f = self.K * np.abs(x) * x
        else:
            f = sum((c * integer_power(x, p) for p, c in zip(self.powers, self.coefficients)),
                    np.zeros_like(x))
        return float(f) if np.ndim(n) == 0 else f

    def derivative(self, n: float | np.ndarray) -> float | np.ndarray:
        """dF/dn in N per unit command."""
        x = np.asarray(n, dtype=float)
        if self.kind == "quadratic":
            d = 2.0 * self.K * np.abs(x)
        else:
            d = sum((c * p * integer_power(x, p - 1)
                     for p, c in zip(self.powers, self.coefficients) if p),
                    np.zeros_like(x))
        return float(d) if np.ndim(n) == 0 else d

    @property
    def thrust_range(self) -> tuple[float, float]:
        """(F(n_min), F(n_max)) in N: the most negative and most positive thrust."""
        return self.thrust(self.n_min), self.thrust(self.n_max)


@dataclass(frozen=True, eq=False)
class Thruster:
    """A thruster: position r [m] and unit direction d of positive thrust, body frame."""

    name: str
    position: np.ndarray
    direction: np.ndarray
    model: ThrustModel
    thrust_min: float
    thrust_max: float


@dataclass(frozen=True, eq=False)
class ControlSpec:
    """Controller settings of the paper's optimal/adaptive law, the ``[control]`` table
    (docs/controller.md, "The [control] table"); ``r`` is the diagonal of R."""

    period: float
    r: np.ndarray
    q1: float
    q2: np.ndarray
    omega: np.ndarray
    zeta: np.ndarray
    adapt: tuple[str, ...]
    K_theta: dict
    projection: bool
    bounds_percent: float
    bounds: dict = None     # base-parameter name -> (min, max), overriding bounds_percent
    attitude: str = "euler"   # "euler" (the paper's law) or "quaternion" (docs/design.md)


def base_parameter_names(D_L_diagonal: bool) -> tuple[str, ...]:
    """Names of the base parameters (theta_b): entries of M = M_RB + M_A, damping, restoring."""
    dl = ([f"DL_{i}" for i in range(1, 7)] if D_L_diagonal
          else [f"DL_{i}{j}" for i in range(1, 7) for j in range(1, 7)])
    return (*(f"M_{i}{j}" for i in range(1, 7) for j in range(i, 7)), *dl,
            *(f"DQ_{i}" for i in range(1, 7)),
            "W_minus_B", "xgW_minus_xbB", "ygW_minus_ybB", "zgW_minus_zbB")


@dataclass(frozen=True, eq=False)
class VehicleSpec:
    """A validated vehicle. Arrays are read-only; matrices are about the body origin CO.

    ``M_A_diagonal`` / ``D_L_diagonal`` say how the matrix was declared (6 numbers = diagonal),
    not whether a full matrix happens to have zero off-diagonals. ``data`` is the parsed TOML as
    plain data with integers of float fields written as floats, so ``13`` and ``13.0`` hash alike.
    """

    name: str
    description: str
    sources: tuple[str, ...]
    path: pathlib.Path | None
    mass: float
    r_g: np.ndarray
    inertia_cg: np.ndarray
    inertia_co: np.ndarray
    inertia_about: str
    M_A: np.ndarray
    M_A_diagonal: bool
    D_L: np.ndarray
    D_L_diagonal: bool
    d_Q: np.ndarray
    rho: float
    g: float
    volume: float
    r_b: np.ndarray
    thrusters: tuple[Thruster, ...]
    controlled_dofs: tuple[int, ...]
    allocation_weights: np.ndarray
    data: dict
    control: ControlSpec | None = None
    source: str | None = None   # the file's text, copied verbatim into generated/<vehicle>/spec.toml
    allocation_method: str = "scale"        # "scale" (pseudo-inverse + scaling) | "constrained"
    allocation_priority: np.ndarray = None  # W_tau per DOF, SNAME order (6; 1 where not given)
    allocation_epsilon: float = 1e-3        # effort weight, relative to lambda_max(B_S^T W_tau B_S)
    pwm: tuple = ()                         # ThrusterPwm per thruster, the spec's order (docs/fly.md)
    fly: "FlySpec" = None                   # the [fly] table (its defaults when absent)
    pwm_tables: tuple = ()                  # PwmTable per thrust model that has a pwm_table

    @property
    def W(self) -> float:
        """Weight m g [N]."""
        return self.mass * self.g

    @property
    def B(self) -> float:
        """Buoyancy rho g V [N]."""
        return self.rho * self.g * self.volume

    @property
    def M_RB(self) -> np.ndarray:
        """Rigid-body mass matrix about CO, :math:`[[m I, -m S(r_g)], [m S(r_g), I_O]]`.

        Fossen (2011), eq. (3.44); symmetric positive definite.
        """
        return _m_rb(self.mass, self.r_g, self.inertia_co)

    @property
    def M(self) -> np.ndarray:
        """Total mass matrix M = M_RB + M_A (6x6, symmetric positive definite)."""
        return self.M_RB + self.M_A

    @property
    def B_alloc(self) -> np.ndarray:
        """Thrust configuration matrix (6 x m): column i is :math:`[d_i; r_i \\times d_i]` (22)."""
        return _b_alloc([t.position for t in self.thrusters], [t.direction for t in self.thrusters])

    def spec_hash(self) -> str:
        """SHA-256 hex digest of the canonical ``data`` (sorted-key JSON): stable across runs;
        with the digests of the maker's tables (``pwm_table``) when the spec names any."""
        data = self.data
        if self.pwm_tables:
            data = {"spec": data, "pwm_tables": {t.model: t.digest for t in self.pwm_tables}}
        text = json.dumps(data, sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode("utf-8")).hexdigest()


@dataclass(frozen=True, eq=False)
class PwmTable:
    """The maker's thrust tables of a thrust model (``pwm_table``, docs/thrust-tables.md): the
    CSV files as the spec names them (relative to its folder), where they are, their text, and
    a digest of it (part of the spec's hash: a changed table makes a generated folder stale).
    Read and checked when the spec loads; fitted and inverted by codegen/fly/thrust_table.py."""

    model: str
    files: tuple[str, ...]
    paths: tuple[pathlib.Path, ...]
    texts: tuple[str, ...]
    digest: str


@dataclass(frozen=True)
class ThrusterPwm:
    """How a thruster's ESC is driven: its PWM range and neutral [us], the deadband each side of
    neutral where the ESC gives nothing [us], a reversed propeller or wiring, and its output (RC)
    channel, 1-based (docs/spec.md, "[[thrusters]]"; docs/fly.md)."""

    pwm_min: float = 1100.0
    pwm_neutral: float = 1500.0
    pwm_max: float = 1900.0
    pwm_deadband: float = 30.0
    reversed: bool = False
    channel: int = 1


@dataclass(frozen=True)
class FlySpec:
    """The ``[fly]`` table: the companion-side bridge's settings (docs/spec.md, "[fly]")."""

    stale_periods: int = 5          # state older than this many control periods is stale
    esc_arming_hold: float = 3.0    # s of neutral PWM before any thrust
    state_rate: float = 50.0        # Hz of ATTITUDE_QUATERNION and LOCAL_POSITION_NED
    gcs_system_id: int = 255        # SYSID_MYGCS: the system id the overrides are sent from
    mode: str = "MANUAL"            # the ArduSub mode the vehicle must be in
    overrun_periods: float = 1.0    # a tick that starts later than this many periods overruns
