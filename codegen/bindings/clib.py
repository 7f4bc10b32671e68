"""ctypes loader of a compiled generated library.

Builds the library with the generated folder's own Makefile (make decides what is stale), checks
that the compiled real/int sizes and symbol prefix agree with manifest.json, declares every
argtypes/restype in one place and turns a non-zero return code into CLibError.
"""

from __future__ import annotations

import ctypes
import json
import shutil
import subprocess
from pathlib import Path

import numpy as np

from codegen.errors import CLibError

CTYPES = {"double": ctypes.c_double, "float": ctypes.c_float}   # the real of each precision
DTYPES = {"double": np.float64, "float": np.float32}


# what this process has loaded: path -> (the file's identity then, the file dlopen was given).
# dlopen hands back a library it has loaded by the same name, so a folder regenerated and
# rebuilt in one process (a notebook, a fuzz run, a test) would call the old code: a new build
# is loaded from a copy under a name of its own
_LOADED: dict[str, tuple] = {}


def load_library(path: Path) -> ctypes.CDLL:
    """ctypes.CDLL of the library at path as the file is now."""
    path = Path(path).resolve()
    try:
        st = path.stat()
        identity = (st.st_ino, st.st_mtime_ns, st.st_size)
        seen, loaded = _LOADED.get(str(path), (identity, path))
        if seen != identity:
            loaded = path.with_name(f"{path.stem}-{st.st_mtime_ns}{path.suffix}")
            shutil.copyfile(path, loaded)
        _LOADED[str(path)] = identity, loaded
        return ctypes.CDLL(str(loaded))
    except OSError as exc:
        raise CLibError(f"loading {path}: {exc}") from exc


def declare(lib, name: str, restype, argtypes, where: str):
    """The C function ``name`` of a loaded library, typed; CLibError when ``where`` (the
    library, in words) lacks it."""
    try:
        fn = getattr(lib, name)
    except AttributeError:
        raise CLibError(f"{name}: symbol missing from {where}") from None
    fn.restype, fn.argtypes = restype, argtypes
    return fn


def c_vector(precision: str, x=None, n: int = -1):
    """(array, C pointer) of x as n contiguous reals of the precision (n -1: as many as x has;
    x None: n zeros)."""
    arr = (np.zeros(n, DTYPES[precision]) if x is None else np.ascontiguousarray(
        np.asarray(x, dtype=np.float64).reshape(n), dtype=DTYPES[precision]))
    return arr, arr.ctypes.data_as(ctypes.POINTER(CTYPES[precision]))


def call_map(fn, precision: str, x, n_out: int, n_in: int = -1) -> np.ndarray:
    """y of a generated map ``fn(const real *x, real *y)`` (allocation, thrust maps), float64."""
    (_, px), (y, py) = c_vector(precision, x, n_in), c_vector(precision, n=n_out)
    fn(px, py)
    return y.astype(np.float64)


def read_manifest(gen_dir: Path) -> dict:
    path = Path(gen_dir) / "manifest.json"
    if not path.is_file():
        raise CLibError(f"{path}: no manifest; run `uvac generate` first")
    return json.loads(path.read_text())


class PendingBuild:
    """The shared libraries of several precisions compiling side by side (the generated
    Makefile, with cflags): one make process per precision, started here, with no Python thread waiting on
    them (the caller may fork while they run). result() waits for all of them and returns the
    library paths."""

    def __init__(self, gen_dir: Path, precisions, cflags: str = "-O2"):
        self.gen_dir = Path(gen_dir)
        manifest = read_manifest(self.gen_dir)
        self._jobs = []
        for precision in precisions:
            if precision not in manifest["precisions"]:
                raise CLibError(f"precision: {precision!r} was not generated in {gen_dir} "
                                f"(have {sorted(manifest['precisions'])})")
            cmd = ["make", "-s", "-C", str(self.gen_dir), f"PRECISION={precision}",
                   f"CFLAGS={cflags}", "shared"]
            proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            library = self.gen_dir / manifest["precisions"][precision]["library"]
            self._jobs.append((precision, proc, library))

    def result(self) -> list[Path]:
        for precision, proc, _ in self._jobs:
            stdout, stderr = proc.communicate()
            if proc.returncode != 0:
                raise CLibError(f"building {self.gen_dir} ({precision}) failed:\n{stdout}{stderr}")
        return [library for _, _, library in self._jobs]


class Library:
    """A compiled generated library of one vehicle and one precision.

    `call(name, **inputs)` evaluates a generated function with numpy inputs and returns its
    outputs as float64 arrays shaped as in the manifest (matrices (rows, cols)).
    """

    def __init__(self, gen_dir: Path, precision: str = "double", *, build_first: bool = True,
                 cflags: str = "-O2"):
        self.gen_dir = Path(gen_dir)
        self.precision = precision
        self.manifest = read_manifest(self.gen_dir)
        self.prefix = self.manifest["prefix"]
        if build_first:
            PendingBuild(self.gen_dir, (precision,), cflags).result()
        self._lib = load_library(self.gen_dir / self.manifest["precisions"][precision]["library"])
        self._real = CTYPES[precision]
        self._dtype = DTYPES[precision]
        self._where = (f"the {precision} library of {self.prefix} (stale build or wrong "
                       "prefix?)")
        self._check_sizes()
        self.functions = {f["name"]: f for f in self.manifest["functions"]}
        self._entry = {name: self._declare(f) for name, f in self.functions.items()}

    def _check_sizes(self) -> None:
        expected = self.manifest["precisions"][self.precision]["real_size"]
        checks = [(f"{self.prefix}_real_size", expected),
                  (f"{self.prefix}_model_casadi_real_size", expected),
                  (f"{self.prefix}_model_casadi_int_size", self.manifest["casadi_int"]["size"]),
                  (f"{self.prefix}_n_theta", len(self.manifest["theta"]))]
        for symbol, want in checks:
            got = declare(self._lib, symbol, ctypes.c_int, [], self._where)()
            if got != want:
                raise CLibError(f"{symbol}() = {got}, manifest says {want}: library and manifest disagree")

    def _declare(self, f: dict):
        return declare(self._lib, f["c_symbol"], ctypes.c_int,
                       [ctypes.POINTER(self._real)] * (len(f["inputs"]) + len(f["outputs"])),
                       self._where)

    @property
    def theta_nominal(self) -> np.ndarray:
        return self.constant("theta_nominal", len(self.manifest["theta"]))

    def constant(self, symbol: str, n: int, integer: bool = False) -> np.ndarray:
        """The exported constant array ``<prefix>_<symbol>[n]`` as float64 (or int) values."""
        ctype = ctypes.c_int if integer else self._real
        try:
            arr = (ctype * n).in_dll(self._lib, f"{self.prefix}_{symbol}")
        except ValueError:
            raise CLibError(f"{self.prefix}_{symbol}: constant missing from the {self.precision} "
                            f"library of {self.prefix}") from None
        return np.array(arr[:], dtype=np.int64 if integer else np.float64)

    def map_vector(self, function: str, x, n_out: int) -> np.ndarray:
        """Call ``<prefix>_<function>(const real *x, real *y)`` (allocation, thrust maps): y."""
        fn = declare(self._lib, f"{self.prefix}_{function}", ctypes.c_int,
                     [ctypes.POINTER(self._real)] * 2, self._where)
        return call_map(fn, self.precision, x, n_out)

    def bind(self, name: str) -> "BoundFunction":
        """A low-overhead callable of one function (see BoundFunction)."""
        if name not in self.functions:
            raise CLibError(f"function: {name!r} is not in the manifest (have {sorted(self.functions)})")
        return BoundFunction(self, name)

    def call(self, name: str, **inputs) -> dict[str, np.ndarray]:
        bound = self.bind(name)
        f = self.functions[name]
        known = {p["name"] for p in f["inputs"]}
        unknown = set(inputs) - known
        if unknown:
            raise CLibError(f"{name}: unknown input(s) {sorted(unknown)} (takes {sorted(known)})")
        given = {}
        for p in f["inputs"]:
            value = inputs.get(p["name"])
            if value is None:
                if p["default"] is None:
                    raise CLibError(f"{name}: input {p['name']!r} is required")
                continue  # NULL: the C wrapper applies the default
            arr = np.asarray(value, dtype=np.float64).reshape(-1)
            want = p["shape"][0] * p["shape"][1]
            if arr.size != want:
                raise CLibError(f"{name}: input {p['name']!r} must have {want} elements (got {arr.size})")
            given[p["name"]] = arr
        outs = bound(**given)
        return {p["name"]: a.astype(np.float64) for p, a in zip(f["outputs"], outs)}


class BoundFunction:
    """A generated function with preallocated buffers, for loops (simulation): inputs are
    copied into fixed arrays, outputs come back as views of fixed arrays (copy to keep them).
    Inputs not given are NULL, i.e. the C default (zeros or nominal)."""

    def __init__(self, lib: Library, name: str):
        f = lib.functions[name]
        self._fn = lib._entry[name]
        ptr = ctypes.POINTER(lib._real)
        self._in = {p["name"]: np.zeros(p["shape"][0] * p["shape"][1], lib._dtype) for p in f["inputs"]}
        self._in_ptr = {k: v.ctypes.data_as(ptr) for k, v in self._in.items()}
        self._order = [p["name"] for p in f["inputs"]]
        self._out = [np.zeros(p["shape"][0] * p["shape"][1], lib._dtype) for p in f["outputs"]]
        self._out_ptr = [a.ctypes.data_as(ptr) for a in self._out]
        self._shapes = [tuple(p["shape"]) for p in f["outputs"]]
        self.output_names = [p["name"] for p in f["outputs"]]
        self.name = f["c_symbol"]

    def __call__(self, **inputs) -> list[np.ndarray]:
        args = []
        for k in self._order:
            v = inputs.get(k)
            if v is None:
                args.append(None)
            else:
                self._in[k][:] = v
                args.append(self._in_ptr[k])
        rc = self._fn(*args, *self._out_ptr)
        if rc != 0:
            raise CLibError(f"{self.name} returned {rc}")
        return [a.reshape(s) if s[1] > 1 else a for a, s in zip(self._out, self._shapes)]
