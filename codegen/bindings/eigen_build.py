"""Building the Eigen harness of a generated folder: find Eigen and a C++17 compiler, write the
vehicle header (export/templates/eigen_vehicle.hpp.j2 filled from the oracle's reading of the
folder's spec.toml), compile c_runtime/eigen/shim.cpp into <gen_dir>/build/eigen/libuvac_eigen.so
when that is older than any of its inputs."""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from pathlib import Path

from codegen import oracle
from codegen.bindings.clib import read_manifest
from codegen.errors import CLibError, EigenUnavailable
from codegen.export.eigen_header import render_eigen_vehicle
from codegen.facts import RUNTIME_DIR

EIGEN_DIR = RUNTIME_DIR / "eigen"
# -O1: the harness is a witness, not a benchmark; with -ffp-contract=off and no fast-math every
# optimisation level gives the same IEEE results, and -O1 compiles the four scalars ~30 % faster
CXXFLAGS = ["-std=c++17", "-O1", "-Wall", "-Wextra", "-Werror", "-ffp-contract=off", "-fPIC"]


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


def _write_if_changed(path: Path, text: str) -> None:
    if path.is_file() and path.read_text() == text:
        return
    tmp = path.with_name(path.name + f".{os.getpid()}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


# translation units of shim.cpp (UVAC_EIGEN_PART), compiled in parallel: the common functions
# go with double
PARTS = {"double": 1, "float": 3, "q64": 2, "q32": 2}


def build(gen_dir: Path, scalars=None, require=None) -> Path:
    """Build (if stale) the harness of a generated folder; returns the shared library's path.

    Inputs: shim.cpp, uvac_tick.hpp, uvac_tick_quaternion.hpp, fixed_point.hpp (when present)
    and the vehicle header (rewritten only when the manifest's content changes it). The library
    is compiled into a temporary file and moved into place, so concurrent builds never load a
    partial file. ``scalars``: what to compile (default: all this host can; ("double",
    "float") saves the fixed-point half of the compile time); ``require``: a fresh library is
    reused when it holds these scalars (default: ``scalars``), else the build compiles
    ``scalars``.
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
    _write_if_changed(header, render_eigen_vehicle(manifest["prefix"], manifest["spec_hash"],
                                                   manifest["loop"]["flags"],
                                                   oracle.folder_setup(gen_dir)))
    lib = out_dir / "libuvac_eigen.so"
    every = ["double", "float"] + (["q64", "q32"] if has_fixed_point() else [])
    wanted = every if scalars is None else [s for s in every if s in scalars or s == "double"]
    needed = set(wanted if require is None else require)
    held_file = out_dir / "scalars.txt"  # what the library holds
    held = set(held_file.read_text().split()) if held_file.is_file() else set(every)
    flags_file = out_dir / "cxxflags.txt"
    _write_if_changed(flags_file, " ".join([cxx, *CXXFLAGS, *eigen_flags]) + "\n")
    sources = ["shim.cpp", "uvac_tick.hpp", "uvac_tick_quaternion.hpp"] + \
        (["fixed_point.hpp"] if has_fixed_point() else [])
    inputs = [EIGEN_DIR / name for name in sources] + [header, flags_file]
    if lib.is_file() and needed <= held:
        built = lib.stat().st_mtime_ns
        if all(p.stat().st_mtime_ns <= built for p in inputs):
            return lib
    fd, tmp = tempfile.mkstemp(prefix="libuvac_eigen.", suffix=".so", dir=out_dir)
    os.close(fd)
    held_bits = 1 | (2 if "float" in wanted else 0) | (4 if "q64" in wanted else 0)
    base = [cxx, *CXXFLAGS, *eigen_flags, f"-I{EIGEN_DIR}", f"-I{out_dir}",
            f"-DUVAC_EIGEN_HELD={held_bits}"]
    parts = sorted({PARTS[s] for s in wanted})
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
        Path(obj).unlink(missing_ok=True)
    if failures:
        os.unlink(tmp)
        raise CLibError(f"building the Eigen harness for {gen_dir} failed:\n" +
                        "\n".join(failures))
    _write_if_changed(held_file, " ".join(wanted) + "\n")
    os.replace(tmp, lib)
    return lib
