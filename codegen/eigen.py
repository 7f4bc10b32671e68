"""The Eigen harness (c_runtime/eigen/): an independent C++ re-implementation of the tick,
templated on the scalar (double, float, and the fixed-point Q64 / Q32 of fixed_point.hpp).

This module finds Eigen and a C++ compiler, writes the vehicle description of a generated
folder as a C++ header (``<gen_dir>/build/eigen/uvac_eigen_vehicle.hpp``, from the oracle's
reading of the folder's spec.toml), builds ``c_runtime/eigen/shim.cpp`` into ``<gen_dir>/build/eigen/libuvac_eigen.so``
when that is older than any of its inputs, and wraps it with ctypes:

* :class:`EigenTick` -- one loop instance of one scalar: ``step(eta, nu, x_d) -> dict``,
  ``state()``, ``ranges()`` (min / max per signal), ``overflows()``;
* :func:`replay` -- a recorded sequence of measurements and set points through a fresh instance
  (the batch runs inside C), the same keys as :func:`codegen.oracle.tick.replay`.

The loop config takes the keys of :data:`codegen.oracle.tick.DEFAULT_CONFIG`.
"""

from __future__ import annotations

import ctypes
import math
import os
import shutil
import subprocess
import tempfile
from pathlib import Path
from typing import Mapping, Optional

import numpy as np

from .clib import CLibError, read_manifest

EIGEN_DIR = Path(__file__).resolve().parents[1] / "c_runtime" / "eigen"
SCALARS = ("double", "float", "q64", "q32")
# -O1: the harness is a witness, not a benchmark; with -ffp-contract=off and no fast-math every
# optimisation level gives the same IEEE results, and -O1 compiles the four scalars ~30 % faster
CXXFLAGS = ["-std=c++17", "-O1", "-Wall", "-Wextra", "-Werror", "-ffp-contract=off", "-fPIC"]

# the loop's config fields and defaults, as documented in c_runtime/README.md (one table)
from .oracle.tick import DEFAULT_CONFIG  # noqa: E402


class EigenUnavailable(CLibError):
    """Eigen headers or a C++17 compiler are missing on this machine."""


def find_eigen() -> list[str]:
    """Compiler flags that put Eigen on the include path (as -isystem, so that -Werror only
    judges our own code): ``pkg-config --cflags eigen3``, else /usr/include/eigen3."""
    candidates = []
    if shutil.which("pkg-config"):
        proc = subprocess.run(["pkg-config", "--cflags", "eigen3"], capture_output=True,
                              text=True)
        if proc.returncode == 0:
            candidates += [tok[2:] for tok in proc.stdout.split() if tok.startswith("-I")]
    candidates += ["/usr/include/eigen3", "/usr/local/include/eigen3"]
    for inc in candidates:
        if (Path(inc) / "Eigen" / "Dense").is_file():
            return ["-isystem", inc]
    raise EigenUnavailable(
        "Eigen 3 headers not found: tried `pkg-config --cflags eigen3`, /usr/include/eigen3 and "
        "/usr/local/include/eigen3 (install libeigen3-dev, or set PKG_CONFIG_PATH)")


def find_compiler() -> str:
    """The C++ compiler: $CXX, else g++, else c++."""
    for cand in (os.environ.get("CXX"), "g++", "c++"):
        if cand and shutil.which(cand):
            return cand
    raise EigenUnavailable("no C++ compiler found (set CXX, or install g++)")


def available() -> tuple[bool, str]:
    """(True, "") when the harness can be built here, else (False, the reason)."""
    try:
        find_eigen()
        find_compiler()
    except EigenUnavailable as exc:
        return False, str(exc)
    return True, ""


def has_fixed_point() -> bool:
    """fixed_point.hpp (uvac::Q64, uvac::Q32) is present next to uvac_tick.hpp."""
    return (EIGEN_DIR / "fixed_point.hpp").is_file()


# --- the vehicle header ----------------------------------------------------------------------

def _num(x) -> str:
    x = float(x)
    if math.isnan(x):
        return "std::numeric_limits<double>::quiet_NaN()"
    if math.isinf(x):
        return ("" if x > 0 else "-") + "std::numeric_limits<double>::infinity()"
    return repr(x)


def _str(s: str) -> str:
    return '"' + str(s).replace("\\", "\\\\").replace('"', '\\"') + '"'


def vehicle_header(manifest: Mapping, setup) -> str:
    """C++ header with the sizes and ``uvac::eigen::Vehicle uvac_eigen_vehicle()`` of a vehicle.

    The numbers come from ``setup``, the oracle's reading of the spec file
    (:func:`codegen.oracle.vehicle.folder_setup`), never from the generator's manifest, whose
    ``prefix`` and ``spec_hash`` only label the build; the harness derives the rest itself."""
    nb, m = len(setup.names), len(setup.thrusters)
    dofs = list(setup.dofs)
    weights = list(setup.weights)
    K = np.asarray(setup.K, dtype=float).reshape(6, 6)
    c = {"period": setup.period, "t11": setup.t11, "q1": setup.q1, "T12": setup.T12,
         "r": setup.r, "q2": setup.q2, "omega": setup.omega, "zeta": setup.zeta,
         "projection": setup.projection,
         "theta_b": [{"name": n, "nominal": v, "gamma": g, "lower": lo, "upper": hi}
                     for n, v, g, lo, hi in zip(setup.names, setup.theta_b_nominal, setup.gamma,
                                                setup.lower, setup.upper)]}
    a = {"thrusters": setup.thrusters}

    def arr6(name, values):
        vals = np.asarray(values, dtype=float).reshape(-1)
        if vals.size == 1:
            vals = np.full(6, vals[0])
        return f"  v.{name} = {{{{{', '.join(_num(x) for x in vals)}}}}};"

    lines = [
        "// Generated by codegen/eigen.py from the spec (the oracle's reading); do not edit.",
        f"// vehicle {manifest['prefix']}, spec sha256 {manifest.get('spec_hash', '')}",
        "#ifndef UVAC_EIGEN_VEHICLE_HPP",
        "#define UVAC_EIGEN_VEHICLE_HPP",
        "#include <limits>",
        '#include "uvac_tick.hpp"',
        f"#define UVAC_EIGEN_NB {nb}",
        f"#define UVAC_EIGEN_NT {m}",
        f"#define UVAC_EIGEN_NC {len(dofs)}",
        f"#define UVAC_EIGEN_VEHICLE_NAME {_str(manifest['prefix'])}",
        f"#define UVAC_EIGEN_SPEC_HASH {_str(manifest.get('spec_hash', ''))}",
        "inline uvac::eigen::Vehicle uvac_eigen_vehicle() {",
        "  uvac::eigen::Vehicle v;",
        f"  v.name = {_str(manifest['prefix'])};",
        f"  v.period = {_num(c['period'])};",
        f"  v.t11 = {_num(c['t11'])};",
        f"  v.q1 = {_num(c['q1'])};",
        arr6("T12", c["T12"]), arr6("r", c["r"]), arr6("q2", c["q2"]),
        arr6("omega", c["omega"]), arr6("zeta", c["zeta"]),
        f"  v.K = {{{{{', '.join(_num(x) for x in K.reshape(-1))}}}}};",
        f"  v.projection = {'true' if c['projection'] else 'false'};",
    ]
    for p in c["theta_b"]:
        lines.append(f"  v.theta_b.push_back({{{_str(p['name'])}, {_num(p['nominal'])}, "
                     f"{_num(p['gamma'])}, {_num(p['lower'])}, {_num(p['upper'])}}});")
    lines.append(f"  v.controlled_dofs = {{{', '.join(str(d) for d in dofs)}}};")
    lines.append(f"  v.weights = {{{', '.join(_num(w) for w in weights)}}};")
    for t in a["thrusters"]:
        mod = t["model"]
        kind = "QUADRATIC" if mod["kind"] == "quadratic" else "POLYNOMIAL"
        if mod["kind"] not in ("quadratic", "polynomial"):
            raise CLibError(f"thruster {t['name']}: unknown model kind {mod['kind']!r}")
        lines += [
            "  {",
            "    uvac::eigen::Thruster t;  // " + str(t.get("name", "")),
            f"    t.position = {{{{{', '.join(_num(x) for x in t['position'])}}}}};",
            f"    t.direction = {{{{{', '.join(_num(x) for x in t['direction'])}}}}};",
            f"    t.thrust_min = {_num(t['thrust_min'])};",
            f"    t.thrust_max = {_num(t['thrust_max'])};",
            f"    t.model.kind = uvac::eigen::ThrustModel::{kind};",
            f"    t.model.K = {_num(mod['K']) if mod.get('K') is not None else '0.0'};",
            f"    t.model.powers = {{{', '.join(str(int(p)) for p in mod.get('powers') or [])}}};",
            f"    t.model.coefficients = {{{', '.join(_num(x) for x in mod.get('coefficients') or [])}}};",
            f"    t.model.n_min = {_num(mod['n_min'])};",
            f"    t.model.n_max = {_num(mod['n_max'])};",
            "    v.thrusters.push_back(t);",
            "  }",
        ]
    lines += ["  return v;", "}", "#endif", ""]
    return "\n".join(lines)


# --- build -----------------------------------------------------------------------------------

def _write_if_changed(path: Path, text: str) -> None:
    if path.is_file() and path.read_text() == text:
        return
    tmp = path.with_name(path.name + f".{os.getpid()}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def build(gen_dir: Path, force: bool = False) -> Path:
    """Build (if stale) the harness of a generated folder; returns the shared library's path.

    Inputs: shim.cpp, uvac_tick.hpp, fixed_point.hpp (when present) and the vehicle header
    (rewritten only when the manifest's content changes it). The library is compiled into a
    temporary file and moved into place, so concurrent builds never load a partial file.
    """
    gen_dir = Path(gen_dir).resolve()
    manifest = read_manifest(gen_dir)
    if not manifest.get("control"):
        raise CLibError(f"{gen_dir}: generated without a [control] table: no tick to build")
    eigen_flags = find_eigen()
    cxx = find_compiler()
    out_dir = gen_dir / "build" / "eigen"
    out_dir.mkdir(parents=True, exist_ok=True)
    header = out_dir / "uvac_eigen_vehicle.hpp"
    from .oracle.vehicle import folder_setup

    _write_if_changed(header, vehicle_header(manifest, folder_setup(gen_dir)))
    lib = out_dir / "libuvac_eigen.so"
    inputs = [EIGEN_DIR / "shim.cpp", EIGEN_DIR / "uvac_tick.hpp", header]
    if has_fixed_point():
        inputs.append(EIGEN_DIR / "fixed_point.hpp")
    flags_file = out_dir / "cxxflags.txt"
    flags_text = " ".join([cxx, *CXXFLAGS, *eigen_flags]) + "\n"
    _write_if_changed(flags_file, flags_text)
    inputs.append(flags_file)
    if not force and lib.is_file():
        built = lib.stat().st_mtime_ns
        if all(p.stat().st_mtime_ns <= built for p in inputs):
            return lib
    fd, tmp = tempfile.mkstemp(prefix="libuvac_eigen.", suffix=".so", dir=out_dir)
    os.close(fd)
    base = [cxx, *CXXFLAGS, *eigen_flags, f"-I{EIGEN_DIR}", f"-I{out_dir}"]
    # two translation units (double + float + common, q64 + q32) compiled in parallel
    parts = [1, 2] if has_fixed_point() else [1]
    objs = [f"{tmp}.part{p}.o" for p in parts]
    procs = [(cmd, subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                    text=True))
             for cmd in ([*base, f"-DUVAC_EIGEN_PART={p}", "-c", str(EIGEN_DIR / "shim.cpp"),
                          "-o", obj] for p, obj in zip(parts, objs))]
    failures = []
    for cmd, proc in procs:
        output, _ = proc.communicate()
        if proc.returncode != 0:
            failures.append(f"{' '.join(cmd)}\n{output}")
    if not failures:
        cmd = [cxx, "-shared", "-fPIC", *objs, "-o", tmp]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0:
            failures.append(f"{' '.join(cmd)}\n{proc.stdout}{proc.stderr}")
    for obj in objs:
        if os.path.exists(obj):
            os.unlink(obj)
    if failures:
        os.unlink(tmp)
        raise CLibError(f"building the Eigen harness for {gen_dir} failed:\n" +
                        "\n".join(failures))
    os.replace(tmp, lib)
    return lib


# --- ctypes wrapper --------------------------------------------------------------------------

_P = ctypes.POINTER
_D = ctypes.c_double
_PD = _P(ctypes.c_double)


def _ptr(arr: np.ndarray):
    return arr.ctypes.data_as(_PD)


def _config(config: Optional[Mapping]) -> dict:
    cfg = dict(DEFAULT_CONFIG)
    if config:
        unknown = sorted(set(config) - set(DEFAULT_CONFIG))
        if unknown:
            raise ValueError(f"unknown loop config key(s) {unknown}; known: "
                             f"{sorted(DEFAULT_CONFIG)}")
        cfg.update(config)
    return cfg


class EigenTick:
    """One instance of the Eigen tick of a generated vehicle, in one scalar.

    Parameters
    ----------
    gen_dir : folder written by ``uvac generate`` (with a [control] table)
    scalar : "double", "float", "q64" or "q32" (the last two need fixed_point.hpp)
    config : loop config, keys of :data:`DEFAULT_CONFIG`

    All values cross the interface as float64; the harness converts them to its scalar.
    """

    def __init__(self, gen_dir: Path, scalar: str = "double",
                 config: Optional[Mapping] = None):
        if scalar not in SCALARS:
            raise ValueError(f"scalar: must be one of {SCALARS}, got {scalar!r}")
        self.gen_dir = Path(gen_dir)
        self.scalar = scalar
        self.manifest = read_manifest(self.gen_dir)
        self._lib = ctypes.CDLL(str(build(self.gen_dir)))
        lib = self._lib
        self._declare_common()
        if not lib.uvac_eigen_has_scalar(scalar.encode()):
            raise EigenUnavailable(f"scalar {scalar!r} is not compiled into the harness "
                                   "(fixed_point.hpp missing from c_runtime/eigen/)")
        if lib.uvac_eigen_spec_hash().decode() != self.manifest.get("spec_hash", ""):
            raise CLibError(f"{self.gen_dir}: the Eigen harness was built for another spec")
        nb, nt, nc, nlog = (ctypes.c_int() for _ in range(4))
        lib.uvac_eigen_sizes(ctypes.byref(nb), ctypes.byref(nt), ctypes.byref(nc),
                             ctypes.byref(nlog))
        self.n_b, self.m, self.n_controlled, self.n_log = nb.value, nt.value, nc.value, nlog.value
        if self.n_b != len(self.manifest["control"]["theta_b"]) or \
                self.m != len(self.manifest["allocation"]["thrusters"]):
            raise CLibError("Eigen harness sizes disagree with the manifest (stale build?)")
        s = scalar
        self._fn = {}
        for name, res, args in [
            ("create", ctypes.c_void_p, []),
            ("destroy", None, [ctypes.c_void_p]),
            ("configure", ctypes.c_int, [ctypes.c_void_p, _D, _D, _D, _D, ctypes.c_int,
                                         ctypes.c_int, ctypes.c_int, _PD]),
            ("step", ctypes.c_uint, [ctypes.c_void_p, _PD, _PD, _PD, _PD, _PD, _PD, _PD, _PD]),
            ("last_output", None, [ctypes.c_void_p, _PD, _PD, _PD, _PD]),
            ("state", None, [ctypes.c_void_p, _PD, _PD, _PD, _PD, _P(ctypes.c_int),
                             _P(ctypes.c_int)]),
            ("run", ctypes.c_long, [ctypes.c_void_p, ctypes.c_long, _PD, _PD, _PD]),
            ("range", ctypes.c_int, [ctypes.c_void_p, ctypes.c_int, _PD, _PD,
                                     _P(ctypes.c_longlong), _P(ctypes.c_longlong),
                                     _P(ctypes.c_longlong)]),
            ("reset_ranges", None, [ctypes.c_void_p]),
            ("record_ranges", None, [ctypes.c_void_p, ctypes.c_int]),
            ("overflows", ctypes.c_longlong, []),
            ("reset_overflows", None, []),
            ("bisection_iterations", ctypes.c_int, [ctypes.c_void_p]),
            ("command", ctypes.c_double, [ctypes.c_void_p, ctypes.c_int, _D]),
            ("thrust", ctypes.c_double, [ctypes.c_void_p, ctypes.c_int, _D]),
            ("n_constants", ctypes.c_int, [ctypes.c_void_p]),
            ("constant", ctypes.c_char_p, [ctypes.c_void_p, ctypes.c_int, _PD, _PD,
                                           _P(ctypes.c_int)]),
        ]:
            fn = getattr(lib, f"uvac_eigen_{name}_{s}")
            fn.restype, fn.argtypes = res, args
            self._fn[name] = fn
        self._h = self._fn["create"]()
        if not self._h:
            raise CLibError(f"Eigen harness ({scalar}): {lib.uvac_eigen_last_error().decode()}")
        self.signals = [lib.uvac_eigen_signal_name(i).decode()
                        for i in range(lib.uvac_eigen_n_signals())]
        self.configure(config)

    def _declare_common(self) -> None:
        lib = self._lib
        for name, res, args in [
            ("uvac_eigen_n_signals", ctypes.c_int, []),
            ("uvac_eigen_signal_name", ctypes.c_char_p, [ctypes.c_int]),
            ("uvac_eigen_sizes", None, [_P(ctypes.c_int)] * 4),
            ("uvac_eigen_vehicle_name", ctypes.c_char_p, []),
            ("uvac_eigen_spec_hash", ctypes.c_char_p, []),
            ("uvac_eigen_has_scalar", ctypes.c_int, [ctypes.c_char_p]),
            ("uvac_eigen_last_error", ctypes.c_char_p, []),
            ("uvac_eigen_config_error", ctypes.c_char_p, [ctypes.c_int]),
        ]:
            fn = getattr(lib, name)
            fn.restype, fn.argtypes = res, args

    def __del__(self):
        h = getattr(self, "_h", None)
        if h:
            self._fn["destroy"](h)
            self._h = None

    # -- config and state ---------------------------------------------------------------------
    def configure(self, config: Optional[Mapping] = None) -> None:
        """Apply a loop config and reset the state (like the C loop's init())."""
        cfg = _config(config)
        safe = cfg["safe_output"]
        if isinstance(safe, str):
            if safe not in ("zero", "hold"):
                raise ValueError(f'safe_output: must be "zero" or "hold", got {safe!r}')
            safe = {"zero": 0, "hold": 1}[safe]
        th0 = cfg["theta_hat0"]
        self._theta0 = None
        if th0 is not None:
            self._theta0 = np.ascontiguousarray(np.asarray(th0, dtype=float).reshape(-1))
            if self._theta0.size != self.n_b:
                raise ValueError(f"theta_hat0 must have {self.n_b} entries")
        rc = self._fn["configure"](
            self._h, float(cfg["pitch_margin"]), float(cfg["max_position"]),
            float(cfg["max_linear_speed"]), float(cfg["max_angular_speed"]), int(safe),
            int(cfg["adaptive"]), int(cfg["start_at_setpoint"]),
            _ptr(self._theta0) if self._theta0 is not None else None)
        if rc != 0:
            raise ValueError(f"Eigen harness config: {self._lib.uvac_eigen_config_error(rc).decode()}")
        self.config = cfg

    def state(self) -> dict:
        """``x_r, xr_dot, xr_ddot`` (6,), ``theta_hat`` (n_b,), ``started``, ``faulted``."""
        x_r, xr_dot, xr_ddot = np.zeros(6), np.zeros(6), np.zeros(6)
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
        eta = np.ascontiguousarray(np.asarray(eta, dtype=float).reshape(6))
        nu = np.ascontiguousarray(np.asarray(nu, dtype=float).reshape(6))
        x_d = np.ascontiguousarray(np.asarray(x_d, dtype=float).reshape(6))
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
        if meas.ndim != 2 or meas.shape[1] != 12:
            raise ValueError(f"measurements must be (N, 12), got {meas.shape}")
        if sps.shape != (meas.shape[0], 6):
            raise ValueError(f"setpoints must be ({meas.shape[0]}, 6), got {sps.shape}")
        N, m, nb = meas.shape[0], self.m, self.n_b
        log = np.zeros((N, self.n_log))
        done = self._fn["run"](self._h, N, _ptr(meas), _ptr(sps), _ptr(log))
        log = log[:done]
        out, col = {}, 0
        for key, width in (("tau", 6), ("tau_achieved", 6), ("f", m), ("n", m), ("V", 1),
                           ("L", 1), ("sigma_norm", 1), ("wrench_error", 1), ("scale", 1),
                           ("flags", 1), ("x_r", 6), ("xr_dot", 6), ("xr_ddot", 6),
                           ("theta_hat", nb), ("started", 1), ("overflows", 1)):
            block = log[:, col:col + width]
            out[key] = block[:, 0].copy() if width == 1 else block.copy()
            col += width
        out["flags"] = out["flags"].astype(np.int64)
        out["started"] = out["started"].astype(bool)
        out["overflows"] = out["overflows"].astype(np.int64)
        return out

    def command(self, i: int, f: float) -> float:
        """Command of thruster i for the thrust f [N] (the tick's inversion, unclamped)."""
        if not 0 <= i < self.m:
            raise IndexError(f"thruster index {i} outside 0..{self.m - 1}")
        return float(self._fn["command"](self._h, int(i), float(f)))

    def thrust(self, i: int, n: float) -> float:
        """Thrust F_i(n) [N] of thruster i, in the scalar of this instance."""
        if not 0 <= i < self.m:
            raise IndexError(f"thruster index {i} outside 0..{self.m - 1}")
        return float(self._fn["thrust"](self._h, int(i), float(n)))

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

    def record_ranges(self, on: bool = True) -> None:
        self._fn["record_ranges"](self._h, int(bool(on)))

    def overflows(self) -> int:
        """Fixed-point overflow (saturation) count of this thread (0 for double/float)."""
        return int(self._fn["overflows"]())

    def reset_overflows(self) -> None:
        self._fn["reset_overflows"]()


def replay(gen_dir: Path, scalar: str, measurements, setpoints,
           config: Optional[Mapping] = None) -> dict:
    """Run a fresh :class:`EigenTick` over a recorded sequence (like
    :func:`codegen.oracle.tick.replay`).

    Parameters
    ----------
    measurements : (N, 12) rows ``[eta | nu]``;  setpoints : (N, 6) rows ``x_d``

    Returns
    -------
    dict of arrays over the N ticks: ``tau, tau_achieved`` (N, 6), ``f, n`` (N, m), ``V, L,
    sigma_norm, wrench_error, scale`` (N,), ``flags`` (N,) int64, the state after each tick
    ``x_r, xr_dot, xr_ddot`` (N, 6), ``theta_hat`` (N, n_b), ``started`` (N,) bool, and
    ``overflows`` (N,) the fixed-point overflow count of the ticks so far (the counter is reset
    after construction: constants that saturate are in ``saturated_constants``);
    plus ``ranges``: {signal: (min, max)} over the run, and ``saturated_constants``: the names
    of the constants whose conversion to the scalar saturated.
    """
    tick = EigenTick(gen_dir, scalar, config)
    tick.reset_overflows()
    out = tick.run(measurements, setpoints)
    out["ranges"] = tick.ranges()
    out["saturated_constants"] = [c["name"] for c in tick.constants() if c["overflow"]]
    return out
