"""The Eigen harness (c_runtime/eigen/): an independent C++ re-implementation of the tick,
templated on the scalar (double, float, and the fixed-point Q64 / Q32 of fixed_point.hpp).

eigen_build.py builds it per generated folder; this module wraps it with ctypes
(:class:`EigenTick`, :func:`replay`). The loop config takes the keys of
:data:`codegen.facts.LOOP_CONFIG_DEFAULTS`. A pose (eta, x_d, x_r) has ``EigenTick.pose``
numbers: 6 [p; phi theta psi], or 7 [p; q] for a folder generated with ``attitude =
"quaternion"`` (c_runtime/eigen/uvac_tick_quaternion.hpp).
"""

from __future__ import annotations

import ctypes
from pathlib import Path
from typing import Mapping, Optional

import numpy as np

from codegen.bindings.clib import declare, load_library, read_manifest
from codegen.bindings.eigen_build import available, build, has_fixed_point  # noqa: F401
from codegen.errors import CLibError, EigenUnavailable
from codegen.facts import ANTI_WINDUPS, LOOP_CONFIG_DEFAULTS as DEFAULT_CONFIG, SAFE_OUTPUTS

SCALARS = ("double", "float", "q64", "q32")


_P = ctypes.POINTER
_D, _I, _V = ctypes.c_double, ctypes.c_int, ctypes.c_void_p
_PD, _PI, _PLL = _P(ctypes.c_double), _P(ctypes.c_int), _P(ctypes.c_longlong)
# (name, restype, argtypes) of the harness's functions: scalar-independent ones, and those of
# each scalar s (uvac_eigen_<name>_<s>)
_COMMON = [
    ("uvac_eigen_n_signals", _I, []),
    ("uvac_eigen_signal_name", ctypes.c_char_p, [_I]),
    ("uvac_eigen_sizes", None, [_PI] * 4),
    ("uvac_eigen_pose_size", _I, []),
    ("uvac_eigen_spec_hash", ctypes.c_char_p, []),
    ("uvac_eigen_has_scalar", _I, [ctypes.c_char_p]),
    ("uvac_eigen_last_error", ctypes.c_char_p, []),
    ("uvac_eigen_config_error", ctypes.c_char_p, [_I]),
]
_PER_SCALAR = [
    ("create", _V, []),
    ("destroy", None, [_V]),
    ("configure", _I, [_V, _D, _D, _D, _D, _I, _I, _I, _I, _I, _PD]),
    ("step", ctypes.c_uint, [_V, _PD, _PD, _PD, _PD, _PD, _PD, _PD, _PD]),
    ("last_output", None, [_V, _PD, _PD, _PD, _PD]),
    ("state", None, [_V, _PD, _PD, _PD, _PD, _PI, _PI]),
    ("run", ctypes.c_long, [_V, ctypes.c_long, _PD, _PD, _PD]),
    ("range", _I, [_V, _I, _PD, _PD, _PLL, _PLL, _PLL]),
    ("reset_ranges", None, [_V]),
    ("overflows", ctypes.c_longlong, []),
    ("reset_overflows", None, []),
    ("bisection_iterations", _I, [_V]),
    ("command", _D, [_V, _I, _D]),
    ("n_constants", _I, [_V]),
    ("constant", ctypes.c_char_p, [_V, _I, _PD, _PD, _PI]),
]


def _ptr(arr: np.ndarray):
    return arr.ctypes.data_as(_PD)


class EigenTick:
    """One instance of the Eigen tick of a folder written by ``uvac generate`` (with a [control]
    table), in one scalar: "double", "float", "q64" or "q32" (the last two need fixed_point.hpp);
    ``config``: loop config, keys of :data:`DEFAULT_CONFIG`. All values cross the interface as
    float64; the harness converts them to its scalar."""

    def __init__(self, gen_dir: Path, scalar: str = "double",
                 config: Optional[Mapping] = None):
        if scalar not in SCALARS:
            raise ValueError(f"scalar: must be one of {SCALARS}, got {scalar!r}")
        self.gen_dir = Path(gen_dir)
        self.scalar = scalar
        self.manifest = read_manifest(self.gen_dir)
        self._lib = lib = load_library(build(self.gen_dir, require=(scalar,)))
        for symbol, res, args in _COMMON:
            declare(lib, symbol, res, args, "the Eigen harness")
        if not lib.uvac_eigen_has_scalar(scalar.encode()):
            raise EigenUnavailable(f"scalar {scalar!r} is not compiled into the harness "
                                   "(fixed_point.hpp missing from c_runtime/eigen/)")
        if lib.uvac_eigen_spec_hash().decode() != self.manifest.get("spec_hash", ""):
            raise CLibError(f"{self.gen_dir}: the Eigen harness was built for another spec")
        nb, nt, nlog = (ctypes.c_int() for _ in range(3))
        lib.uvac_eigen_sizes(ctypes.byref(nb), ctypes.byref(nt), None, ctypes.byref(nlog))
        self.n_b, self.m, self.n_log = nb.value, nt.value, nlog.value
        self.pose = int(lib.uvac_eigen_pose_size())
        if self.n_b != len(self.manifest["control"]["theta_b"]) or \
                self.m != len(self.manifest["allocation"]["thrusters"]):
            raise CLibError("Eigen harness sizes disagree with the manifest (stale build?)")
        self._fn = {name: declare(lib, f"uvac_eigen_{name}_{scalar}", res, args,
                                  "the Eigen harness")
                    for name, res, args in _PER_SCALAR}
        self._h = self._fn["create"]()
        if not self._h:
            raise CLibError(f"Eigen harness ({scalar}): {lib.uvac_eigen_last_error().decode()}")
        self.signals = [lib.uvac_eigen_signal_name(i).decode()
                        for i in range(lib.uvac_eigen_n_signals())]
        self.configure(config)

    def __del__(self):
        h = getattr(self, "_h", None)
        if h:
            self._fn["destroy"](h)
            self._h = None

    # -- config and state ---------------------------------------------------------------------
    def configure(self, config: Optional[Mapping] = None) -> None:
        """Apply a loop config and reset the state (like the C loop's init())."""
        unknown = sorted(set(config or ()) - set(DEFAULT_CONFIG))
        if unknown:
            raise ValueError(f"unknown loop config key(s) {unknown}; known: "
                             f"{sorted(DEFAULT_CONFIG)}")
        cfg = {**DEFAULT_CONFIG, **(config or {})}
        safe = cfg["safe_output"]
        if isinstance(safe, str):
            if safe not in SAFE_OUTPUTS:
                raise ValueError(f'safe_output: must be "zero" or "hold", got {safe!r}')
            safe = SAFE_OUTPUTS[safe]
        th0 = cfg["theta_hat0"]
        self._theta0 = None
        if th0 is not None:
            self._theta0 = np.ascontiguousarray(np.asarray(th0, dtype=float).reshape(-1))
            if self._theta0.size != self.n_b:
                raise ValueError(f"theta_hat0 must have {self.n_b} entries")
        rc = self._fn["configure"](
            self._h, float(cfg["pitch_margin"]), float(cfg["max_position"]),
            float(cfg["max_linear_speed"]), float(cfg["max_angular_speed"]), int(safe),
            int(cfg["adaptive"]), int(cfg["start_at_setpoint"]), int(cfg["diagnostics_every"]),
            int(ANTI_WINDUPS.get(cfg["anti_windup"], cfg["anti_windup"])),
            _ptr(self._theta0) if self._theta0 is not None else None)
        if rc != 0:
            raise ValueError(f"Eigen harness config: {self._lib.uvac_eigen_config_error(rc).decode()}")
        self.config = cfg

    def state(self) -> dict:
        """``x_r`` (pose,), ``xr_dot, xr_ddot`` (6,), ``theta_hat`` (n_b,), ``started``,
        ``faulted``."""
        x_r, xr_dot, xr_ddot = np.zeros(self.pose), np.zeros(6), np.zeros(6)
        th = np.zeros(self.n_b)
        started, faulted = ctypes.c_int(), ctypes.c_int()
        self._fn["state"](self._h, _ptr(x_r), _ptr(xr_dot), _ptr(xr_ddot), _ptr(th),
                          ctypes.byref(started), ctypes.byref(faulted))
        return {"x_r": x_r, "xr_dot": xr_dot, "xr_ddot": xr_ddot, "theta_hat": th,
                "started": bool(started.value), "faulted": bool(faulted.value)}

    @property
    def bisection_iterations(self) -> int:
        """Halvings of the command range in the polynomial inversion (0: no polynomial)."""
        return int(self._fn["bisection_iterations"](self._h))

    # -- the tick -----------------------------------------------------------------------------
    def step(self, eta, nu, x_d) -> dict:
        """One tick: ``tau, tau_achieved`` (6,), ``f, n`` (m,), ``V, L, sigma_norm,
        wrench_error, scale`` (floats), ``flags`` (int) -- the keys of the C loop's output."""
        eta = np.ascontiguousarray(np.asarray(eta, dtype=float).reshape(self.pose))
        nu = np.ascontiguousarray(np.asarray(nu, dtype=float).reshape(6))
        x_d = np.ascontiguousarray(np.asarray(x_d, dtype=float).reshape(self.pose))
        tau, f, n, ach = np.zeros(6), np.zeros(self.m), np.zeros(self.m), np.zeros(6)
        V, L, sn, we, sc = (ctypes.c_double() for _ in range(5))
        flags = self._fn["step"](self._h, _ptr(eta), _ptr(nu), _ptr(x_d), _ptr(tau), _ptr(f),
                                 _ptr(n), ctypes.byref(V), ctypes.byref(L))
        self._fn["last_output"](self._h, _ptr(ach), ctypes.byref(sn), ctypes.byref(we),
                                ctypes.byref(sc))
        return {"tau": tau, "tau_achieved": ach, "f": f, "n": n, "V": V.value, "L": L.value,
                "sigma_norm": sn.value, "wrench_error": we.value, "scale": sc.value,
                "flags": int(flags)}

    def run(self, measurements, setpoints) -> dict:
        """Batch of ticks inside C (the instance keeps its state); see :func:`replay`."""
        meas = np.ascontiguousarray(np.asarray(measurements, dtype=float))
        sps = np.ascontiguousarray(np.asarray(setpoints, dtype=float))
        P = self.pose
        if meas.ndim != 2 or meas.shape[1] != P + 6:
            raise ValueError(f"measurements must be (N, {P + 6}), got {meas.shape}")
        if sps.shape != (meas.shape[0], P):
            raise ValueError(f"setpoints must be ({meas.shape[0]}, {P}), got {sps.shape}")
        N, m, nb = meas.shape[0], self.m, self.n_b
        log = np.zeros((N, self.n_log))
        done = self._fn["run"](self._h, N, _ptr(meas), _ptr(sps), _ptr(log))
        log = log[:done]
        out, col = {}, 0
        for key, width in (("tau", 6), ("tau_achieved", 6), ("f", m), ("n", m), ("V", 1),
                           ("L", 1), ("sigma_norm", 1), ("wrench_error", 1), ("scale", 1),
                           ("flags", 1), ("x_r", P), ("xr_dot", 6), ("xr_ddot", 6),
                           ("theta_hat", nb), ("started", 1), ("overflows", 1)):
            block = log[:, col:col + width]
            out[key] = block[:, 0].copy() if width == 1 else block.copy()
            col += width
        for key, dtype in (("flags", np.int64), ("started", bool), ("overflows", np.int64)):
            out[key] = out[key].astype(dtype)
        return out

    def command(self, i: int, f: float) -> float:
        """Command of thruster i for the thrust f [N] (the tick's inversion, unclamped)."""
        if not 0 <= i < self.m:
            raise IndexError(f"thruster index {i} outside 0..{self.m - 1}")
        return float(self._fn["command"](self._h, int(i), float(f)))

    def constants(self) -> list[dict]:
        """Every constant of the tick as stored in the scalar (construction and config):
        ``{"name", "exact", "stored", "overflow"}``; for fixed point, ``overflow`` marks a
        constant that saturated and ``stored`` vs ``exact`` shows the rounding."""
        out = []
        exact, stored, ovf = ctypes.c_double(), ctypes.c_double(), ctypes.c_int()
        for i in range(self._fn["n_constants"](self._h)):
            name = self._fn["constant"](self._h, i, ctypes.byref(exact), ctypes.byref(stored),
                                        ctypes.byref(ovf))
            out.append({"name": name.decode(), "exact": exact.value, "stored": stored.value,
                        "overflow": bool(ovf.value)})
        return out

    # -- ranges and overflows -----------------------------------------------------------------
    def range_table(self) -> dict:
        """{signal: {"min", "max", "count", "nonfinite", "overflows"}} since the last reset;
        signals not computed yet have count 0 (min +inf, max -inf)."""
        table = {}
        mn, mx = ctypes.c_double(), ctypes.c_double()
        cnt, nonf, ovf = ctypes.c_longlong(), ctypes.c_longlong(), ctypes.c_longlong()
        for i, name in enumerate(self.signals):
            self._fn["range"](self._h, i, ctypes.byref(mn), ctypes.byref(mx), ctypes.byref(cnt),
                              ctypes.byref(nonf), ctypes.byref(ovf))
            table[name] = {"min": mn.value, "max": mx.value, "count": cnt.value,
                           "nonfinite": nonf.value, "overflows": ovf.value}
        return table

    def ranges(self) -> dict:
        """{signal: (min, max)} as doubles, over every value the tick computed."""
        return {k: (v["min"], v["max"]) for k, v in self.range_table().items()}

    def reset_ranges(self) -> None:
        self._fn["reset_ranges"](self._h)

    def overflows(self) -> int:
        """Fixed-point overflow (saturation) count of this thread (0 for double/float)."""
        return int(self._fn["overflows"]())

    def reset_overflows(self) -> None:
        self._fn["reset_overflows"]()


def replay(gen_dir: Path, scalar: str, measurements, setpoints,
           config: Optional[Mapping] = None) -> dict:
    """Run a fresh :class:`EigenTick` over a recorded sequence: the arguments and the arrays
    of :func:`codegen.oracle.replay` (measurements (N, P + 6) ``[eta | nu]``, set-points (N, P),
    P = 6, or 7 for a quaternion folder), plus ``overflows`` (N,): the fixed-point overflow count
    of the ticks so far (the counter is reset after construction); ``ranges``: {signal: (min,
    max)} over the run; ``saturated_constants``: the names of the constants whose conversion to
    the scalar saturated."""
    tick = EigenTick(gen_dir, scalar, config)
    tick.reset_overflows()
    out = tick.run(measurements, setpoints)
    out["ranges"] = tick.ranges()
    out["saturated_constants"] = [c["name"] for c in tick.constants() if c["overflow"]]
    return out
