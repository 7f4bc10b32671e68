"""ctypes access to the embedded loop (c_runtime/) built with one vehicle's generated code; the
structures come from codegen/facts.py (docs/design.md, "The C/Python interface table") and are
checked against the C sizeof of each struct and the log row's width before anything is called.
"""

from __future__ import annotations

import ctypes
import subprocess
from pathlib import Path

import numpy as np

from codegen.bindings.clib import (CTYPES, DTYPES, c_vector, call_map, declare, load_library,
                                   read_manifest)
from codegen.errors import CLibError
from codegen.export.loop_interface import interface_sizes
from codegen.facts import (FAULT_INPUT, FAULT_INTERNAL, FAULT_MASK, FAULT_PITCH,  # noqa: F401
                           FAULT_RANGE, FAULT_SETPOINT, FLAG_RECOVERED, FLAG_SAFE_OUTPUT,
                           FLAG_SATURATED, LOG_ROW, LOOP_STRUCTS, QP_ITERATIONS_PER_THRUSTER,
                           RUNTIME_DIR, SAFE_OUTPUTS, ANTI_WINDUPS,
                           SIL_MAX_DELAY, count_dims)

# the table's scalar C types ("real" is the precision's); on LP64, ctypes' c_ulonglong is c_ulong
SCALAR_CTYPES = {"int": ctypes.c_int, "unsigned": ctypes.c_uint, "long": ctypes.c_long,
                 "unsigned long": ctypes.c_ulong, "unsigned long long": ctypes.c_ulonglong}

MAX_DELAY = SIL_MAX_DELAY   # UVAC_SIL_MAX_DELAY: ticks of measurement delay the plant holds


def LOG_FIELDS(n_b: int, m: int, pose: int = 6) -> list[tuple[str, int]]:
    """(name, width) of the columns of a sil_run() log row, in order (codegen/facts.py LOG_ROW,
    UVAC_SIL_LOG_* of uvac_vehicle.h); pose 6 (Euler angles) or 7 (quaternion)."""
    sizes = {"N_POSE": pose, "N_THETA_B": n_b, "N_THRUSTERS": m}
    return [(name, (count_dims(count, sizes) or (1,))[0]) for name, count, _ in LOG_ROW]


def log_layout(n_b: int, m: int, pose: int = 6) -> dict[str, slice]:
    """{field: column slice} of a sil_run() log."""
    out, col = {}, 0
    for name, width in LOG_FIELDS(n_b, m, pose):
        out[name] = slice(col, col + width)
        col += width
    return out


def struct_types(manifest: dict, precision: str) -> dict[str, type]:
    """{struct name: ctypes.Structure} of the loop's structs and the SIL plant for a folder's
    manifest and a precision, field by field from codegen/facts.py LOOP_STRUCTS."""
    sizes, real = interface_sizes(manifest), CTYPES[precision]
    out: dict[str, type] = {}
    for name, fields in LOOP_STRUCTS.items():
        members = []
        for field, c_type, count, _ in fields:
            t = real if c_type == "real" else SCALAR_CTYPES.get(c_type) or out[c_type]
            for d in reversed(count_dims(count, sizes)):
                t = t * d
            members.append((field, t))
        out[name] = type(name.capitalize(), (ctypes.Structure,), {"_fields_": members})
    return out


def build_loop(gen_dir: Path, precision: str, cflags: str = "-O2") -> Path:
    """Compile generated code + runtime into one shared library; returns its path."""
    gen_dir = Path(gen_dir).resolve()
    out = gen_dir / "build" / precision / "loop"
    cmd = ["make", "-s", "-C", str(RUNTIME_DIR), f"GEN={gen_dir}", f"PRECISION={precision}",
           f"CFLAGS={cflags}", f"BUILD_DIR={out}", "shared"]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise CLibError(f"building the loop for {gen_dir} ({precision}) failed:\n{proc.stdout}{proc.stderr}")
    return out / "libuvac_loop.so"


def thruster_dynamics(manifest: dict) -> dict[str, list[float]]:
    """Per-thruster ``time_constant``, ``rate_limit``, ``deadband`` from a manifest's models."""
    models = [t["model"] for t in manifest["allocation"]["thrusters"]]
    return {k: [float(mo.get(k, 0.0)) for mo in models]
            for k in ("time_constant", "rate_limit", "deadband")}


class LoopLibrary:
    """The loop of one vehicle and precision: structs, init/step and the SIL batch runner."""

    def __init__(self, gen_dir: Path, precision: str = "double", cflags: str = "-O2"):
        self.gen_dir = Path(gen_dir)
        self.manifest = read_manifest(self.gen_dir)
        if not self.manifest.get("control"):
            raise CLibError(f"{gen_dir}: generated without a [control] table: no loop to build")
        self.prefix = self.manifest["prefix"]
        self.precision = precision
        self.dtype = DTYPES[precision]
        self._lib = load_library(build_loop(self.gen_dir, precision, cflags))
        self._R = R = CTYPES[precision]
        self.n_b = n_b = len(self.manifest["control"]["theta_b"])
        self.m = m = len(self.manifest["allocation"]["thrusters"])
        self.period = self.manifest["control"]["period"]
        self.quaternion = self.manifest["control"].get("attitude", "euler") == "quaternion"
        self.pose = pose = 7 if self.quaternion else 6
        types = struct_types(self.manifest, precision)
        Config, Measurement, Setpoint = types["config"], types["measurement"], types["setpoint"]
        Output, State, Plant = types["output"], types["state"], types["plant"]
        self.Config, self.Measurement, self.Setpoint = Config, Measurement, Setpoint
        self.Output, self.State, self.Plant = Output, State, Plant
        self.log_layout = log_layout(n_b, m, pose)
        self.log_cols = sum(w for _, w in LOG_FIELDS(n_b, m, pose))
        self._check_sizes()
        p, P = self.prefix, ctypes.POINTER
        PR = P(R)
        self._default_config = self._fn(f"{p}_default_config", None, [P(Config)])
        self._init = self._fn(f"{p}_init", ctypes.c_int, [P(State), P(Config)])
        self._config_error = self._fn(f"{p}_config_error", ctypes.c_char_p, [ctypes.c_int])
        self._step = self._fn(f"{p}_step", ctypes.c_uint, [P(State), P(Measurement), P(Setpoint), P(Output)])
        self._plant_init = self._fn(f"{p}_plant_init", None, [P(Plant), PR])
        self._sil_run = self._fn(f"{p}_sil_run", ctypes.c_long,
                                 [P(State), P(Plant), PR, ctypes.c_long, ctypes.c_int, PR])
        self._plant_step = self._fn(f"{p}_plant_step", ctypes.c_int, [P(Plant), PR, R])
        self._allocate = self._fn(f"{p}_allocate", ctypes.c_int, [PR, PR])
        self._saturate = self._fn(f"{p}_saturate", ctypes.c_int, [PR, PR, PR])
        self._wrench = self._fn(f"{p}_wrench", None, [PR, PR])
        self._to_command = self._fn(f"{p}_thrust_to_command", None, [PR, PR])
        self._to_thrust = self._fn(f"{p}_command_to_thrust", None, [PR, PR])
        PI = P(ctypes.c_int)
        self._allocate_qp = self._fn(f"{p}_allocate_qp", ctypes.c_int,
                                     [PR, PR, PR, ctypes.c_int, PI, PR, PI])

    def _fn(self, name, restype, argtypes):
        return declare(self._lib, name, restype, argtypes, f"the loop library of {self.prefix}")

    def _check_sizes(self) -> None:
        cols = self._fn(f"{self.prefix}_sil_log_cols", ctypes.c_int, [])()
        if cols != self.log_cols:
            raise CLibError(f"{self.prefix}_sil_log_cols() = {cols}, LOG_FIELDS has {self.log_cols}: "
                            "uvac_sil.h and codegen/bindings/loop.py disagree on the log row")
        fn = self._fn(f"{self.prefix}_loop_sizes", ctypes.c_int, [ctypes.POINTER(ctypes.c_int)] * 5)
        sizes = [ctypes.c_int() for _ in range(5)]
        fn(*sizes)
        plant = self._fn(f"{self.prefix}_sil_plant_size", ctypes.c_int, [])()
        for (name, cls), got in zip((("config", self.Config), ("state", self.State),
                                     ("measurement", self.Measurement), ("setpoint", self.Setpoint),
                                     ("output", self.Output), ("plant", self.Plant)),
                                    [s.value for s in sizes] + [plant]):
            if ctypes.sizeof(cls) != got:
                raise CLibError(f"{self.prefix}_{name}: C sizeof {got} != ctypes {ctypes.sizeof(cls)}")

    # -- the loop ----------------------------------------------------------------------------
    def config(self, **fields):
        """A default config with the given fields changed (theta_hat0 as an array)."""
        cfg = self.Config()
        self._default_config(ctypes.byref(cfg))
        for key, value in fields.items():
            if key == "theta_hat0":
                cfg.theta_hat0[:] = [float(v) for v in value]
            elif key == "safe_output":
                cfg.safe_output = SAFE_OUTPUTS.get(value, value)
            elif key == "anti_windup":
                cfg.anti_windup = ANTI_WINDUPS.get(value, value)
            else:
                setattr(cfg, key, type(getattr(cfg, key))(value) if isinstance(getattr(cfg, key), int) else value)
        return cfg

    def new_state(self, config=None):
        state = self.State()
        rc = self._init(ctypes.byref(state), ctypes.byref(config if config is not None else self.config()))
        if rc != 0:
            raise CLibError(f"{self.prefix}_init: {self._config_error(rc).decode()}")
        return state

    def step(self, state, eta, nu, x_d, failed: int = 0) -> dict:
        """One tick; ``failed`` the measurement's mask of failed thrusters (bit i: thruster i)."""
        m, sp, out = self.Measurement(), self.Setpoint(), self.Output()
        m.eta[:], m.nu[:], sp.x_d[:] = list(map(float, eta)), list(map(float, nu)), list(map(float, x_d))
        m.failed = int(failed)
        self._step(ctypes.byref(state), ctypes.byref(m), ctypes.byref(sp), ctypes.byref(out))
        res = {k: np.array(getattr(out, k)[:]) for k in ("tau", "tau_achieved", "f", "n")}
        res.update({k: float(getattr(out, k)) for k in ("V", "L", "sigma_norm", "wrench_error", "scale")})
        res.update(flags=int(out.flags), iterations=int(out.iterations), lost_dofs=int(out.lost_dofs))
        return res

    def allocate_qp(self, tau, lo, hi, active=None, max_iterations: int | None = None) -> dict:
        """The loop's box QP (uvac_loop.h allocate_qp): ``f`` (m), ``rc`` (0 optimum, 1 cap, -1
        refused), ``iterations``, ``active`` (the final working set); ``active`` in: the warm
        start (default all free), ``max_iterations`` (default the loop's, 3 N)."""
        p = self.precision
        (_, pt), (_, plo), (_, phi) = c_vector(p, tau, 6), c_vector(p, lo, self.m), c_vector(p, hi, self.m)
        f, pf = c_vector(p, n=self.m)
        act = (ctypes.c_int * self.m)(*([0] * self.m if active is None else [int(a) for a in active]))
        it = ctypes.c_int()
        cap = QP_ITERATIONS_PER_THRUSTER * self.m if max_iterations is None else int(max_iterations)
        rc = self._allocate_qp(pt, plo, phi, cap, act, pf, ctypes.byref(it))
        return {"f": f.astype(float), "rc": int(rc), "iterations": int(it.value),
                "active": list(act)}

    # -- allocation (generated) ---------------------------------------------------------------
    def allocate(self, tau) -> np.ndarray:
        return call_map(self._allocate, self.precision, tau, self.m, 6)

    def saturate(self, f) -> tuple[np.ndarray, float, bool]:
        (_, pf), (fs, pfs) = c_vector(self.precision, f, self.m), c_vector(self.precision, n=self.m)
        scale = self._R()
        saturated = self._saturate(pf, pfs, ctypes.byref(scale))
        return fs.astype(float), float(scale.value), bool(saturated)

    def wrench(self, f) -> np.ndarray:
        return call_map(self._wrench, self.precision, f, 6, self.m)

    def thrust_to_command(self, f) -> np.ndarray:
        return call_map(self._to_command, self.precision, f, self.m, self.m)

    def command_to_thrust(self, n) -> np.ndarray:
        return call_map(self._to_thrust, self.precision, n, self.m, self.m)

    def columns(self, log: np.ndarray) -> dict[str, np.ndarray]:
        """A sil_run() log split by field (see :func:`log_layout`); 1-wide fields as vectors."""
        return {k: log[:, sl] if sl.stop - sl.start > 1 else log[:, sl.start]
                for k, sl in self.log_layout.items()}

    # -- SIL ---------------------------------------------------------------------------------
    def plant_step(self, plant, n, h: float) -> int:
        _, pn = c_vector(self.precision, n, self.m)
        return int(self._plant_step(ctypes.byref(plant), pn, h))

    def plant(self, eta0, current=(0.0, 0.0, 0.0), theta=None, theta_b=None, noise=None, seed=None,
              thrusters=None, delay: int = 0, external=None, failure=None):
        """SIL plant at rest at eta0 (the loop's pose: 6 with Euler angles, 7 [p; q]).

        noise: std devs of the measurement noise (12: position, attitude, nu; with a quaternion
        pose the attitude noise is a small body rotation [rad]); thrusters: the thrusters'
        dynamics, a dict of per-thruster sequences ``time_constant`` [s], ``rate_limit`` [N/s],
        ``deadband`` (default: the manifest's thrust models); delay: measurement delay [ticks];
        external: a constant wrench, force along north, east, down [N], moment body [N m];
        failure: (mask, start tick, end tick or None[, silent]) of thrusters that fail (no
        thrust, reported in measurement.failed unless silent), recovering at the end tick."""
        p = self.Plant()
        eta0 = [float(v) for v in eta0]
        if len(eta0) != self.pose:
            raise ValueError(f"eta0: must have {self.pose} numbers, the loop's pose (got {len(eta0)})")
        self._plant_init(ctypes.byref(p), (self._R * self.pose)(*eta0))
        dyn = thrusters if thrusters is not None else thruster_dynamics(self.manifest)
        fields = {key: dyn[key] for key in ("time_constant", "rate_limit", "deadband")}
        if not 0 <= int(delay) <= MAX_DELAY:
            raise ValueError(f"delay: must be 0..{MAX_DELAY} ticks (got {delay})")
        p.delay = int(delay)
        if seed is not None:
            p.rng = (int(seed) * 0x9E3779B97F4A7C15 + 1) % 2**64 or 1
        if failure is not None:
            mask, start, end, *silent = failure
            p.fail_mask, p.fail_start = int(mask), int(start)
            p.fail_end = -1 if end is None else int(end)
            p.fail_silent = int(bool(silent and silent[0]))
        fields.update(current=current, external=external, noise=noise, theta=theta, theta_b=theta_b)
        for key, values in fields.items():
            if values is not None:
                getattr(p, key)[:] = [float(v) for v in values]
        return p

    def sil_run(self, state, plant, setpoints: np.ndarray, substeps: int, log=None) -> np.ndarray:
        """Run len(setpoints) ticks inside C; returns the log (ticks x log_cols, float64: a
        view of ``log`` in the double build). ``log``: a C-contiguous (ticks x log_cols) array
        of the build's precision to write into (default: a new one), for repeated runs."""
        sp = np.ascontiguousarray(setpoints, dtype=self.dtype).reshape(-1, self.pose)
        if log is None:
            log = np.zeros((sp.shape[0], self.log_cols), dtype=self.dtype)
        elif (log.shape != (sp.shape[0], self.log_cols) or log.dtype != self.dtype
              or not log.flags.c_contiguous):
            raise ValueError(f"log: must be a C-contiguous {self.dtype.__name__} array of shape "
                             f"({sp.shape[0]}, {self.log_cols}), got {log.dtype} {log.shape}")
        P = ctypes.POINTER(self._R)
        done = self._sil_run(ctypes.byref(state), ctypes.byref(plant), sp.ctypes.data_as(P),
                             sp.shape[0], int(substeps), log.ctypes.data_as(P))
        if done < 0:
            raise CLibError(f"{self.prefix}_sil_run: plant delay {plant.delay} outside 0..{MAX_DELAY}")
        return log[:done].astype(np.float64, copy=False)
