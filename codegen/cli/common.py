"""What the command modules share: the common options (one meaning each across commands), output
paths checked before any work, number lists, the SIL realism options, warnings and --strict.

Options, the same everywhere:
    VEHICLE        a shipped vehicle name or a path to a spec .toml
    -o, --out DIR  where the command writes what it makes (generate: the generated folder)
    --gen DIR      the generated folder a command reads (default generated/<vehicle>)
    --strict       warnings (thrust authority, run health) make the exit status 1
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import numpy as np

from codegen import spec as specmod
from codegen.errors import UsageError

EXIT_OK, EXIT_FAIL, EXIT_USAGE = 0, 1, 2


def add_vehicle(s, required: bool = False) -> None:
    if required:
        s.add_argument("vehicle", metavar="VEHICLE",
                       help="shipped vehicle name or path to a spec .toml")
    else:
        s.add_argument("vehicle", nargs="?", default=specmod.DEFAULT_VEHICLE, metavar="VEHICLE",
                       help="shipped vehicle name or path to a spec .toml (default "
                            f"{specmod.DEFAULT_VEHICLE})")


def add_gen(s) -> None:
    s.add_argument("--gen", metavar="DIR", help="the generated folder to use (default "
                   "generated/<vehicle>; regenerated when missing or stale)")


def add_out(s, default: str) -> None:
    s.add_argument("-o", "--out", metavar="DIR", help=f"output folder (default {default})")


def add_strict(s) -> None:
    s.add_argument("--strict", action="store_true",
                   help="exit with status 1 when there are warnings (for CI)")

# `uvac diff`'s verdicts beyond equivalent (0): changed, incompatible (API or theta layout)
EXIT_CHANGED, EXIT_INCOMPATIBLE = 3, 4


def gen_dir_of(args, spec) -> Path:
    """The generated folder a command reads (--gen), checked before any work: a folder, or one
    that can be created (it is generated there when missing or stale)."""
    if getattr(args, "gen", None):
        return output_dir(args.gen, "--gen")
    return Path("generated") / spec.name


def _writable_ancestor(path: Path, option: str) -> None:
    """The nearest existing ancestor of path must be a folder we may write into."""
    probe = path
    while not probe.exists():
        if probe.parent == probe:
            break
        probe = probe.parent
    if probe.exists() and not probe.is_dir():
        raise UsageError(f"{option}: {probe} is a file, not a folder (cannot create {path})")
    if not os.access(probe, os.W_OK | os.X_OK):
        raise UsageError(f"{option}: cannot write into {probe} (permission denied)")


def output_dir(path, option: str) -> Path:
    """An output folder, checked before any work: an existing writable folder, or one that can be
    created (it is not created here, so a bad argument leaves nothing behind)."""
    path = Path(path)
    if path.exists():
        if not path.is_dir():
            raise UsageError(f"{option}: {path} is a file, not a folder")
        if not os.access(path, os.W_OK | os.X_OK):
            raise UsageError(f"{option}: cannot write into {path} (permission denied)")
        return path
    _writable_ancestor(path, option)
    return path


def output_file(path, option: str, suffix: str | None = None) -> Path:
    """An output file, checked before any work (its folder is created when it is written)."""
    path = Path(path)
    if path.is_dir():
        raise UsageError(f"{option}: {path} is a folder; give a file name")
    if suffix and path.suffix.lower() != suffix:
        raise UsageError(f"{option}: {path} must end in {suffix}")
    if path.exists() and not os.access(path, os.W_OK):
        raise UsageError(f"{option}: cannot write {path} (permission denied)")
    _writable_ancestor(path.parent, option)
    return path


def control_spec(name, command: str):
    """The spec, which must have a [control] table for this command."""
    spec = specmod.load_spec(name)
    if spec.control is None:
        raise UsageError(f"{spec.name}: the spec has no [control] table: `uvac {command}` needs "
                         "the controller (see docs/controller.md)")
    return spec


def floats(text: str, n: int, option: str) -> np.ndarray:
    try:
        values = [float(x) for x in text.split(",")]
    except ValueError:
        raise UsageError(f"{option}: expected {n} comma-separated numbers (got {text!r})") from None
    if len(values) != n or not all(np.isfinite(values)):
        raise UsageError(f"{option}: expected {n} finite comma-separated numbers (got {text!r})")
    return np.array(values)


def realism_options(args) -> dict:
    """SimConfig fields of the SIL plant's realism options (absent options: the spec's)."""
    out = {}
    for option in ("thrust_lag", "rate_limit", "deadband"):
        value = getattr(args, option, None)
        if value is not None:
            if not (np.isfinite(value) and value >= 0):
                raise UsageError(f"--{option.replace('_', '-')}: must be >= 0 (got {value})")
            out[option] = value
    delay = getattr(args, "delay", 0) or 0
    if not 0 <= delay <= 64:
        raise UsageError(f"--delay: must be 0..64 control ticks (got {delay})")
    out["delay"] = delay
    if getattr(args, "noise", None):
        noise = floats(args.noise, 4, "--noise")
        if np.any(noise < 0):
            raise UsageError(f"--noise: std devs must be >= 0 (got {args.noise})")
        out["noise"] = tuple(float(x) for x in noise)
    return out


def add_realism_options(s, noise: bool = True) -> None:
    """The SIL plant's realism options of simulate, mission and campaign."""
    s.add_argument("--thrust-lag", type=float, metavar="SECONDS",
                   help="first-order lag of every thruster (default: the spec's time_constant)")
    s.add_argument("--delay", type=int, default=0, metavar="TICKS",
                   help="measurement delay in control ticks, 0..64 (default 0)")
    if noise:
        s.add_argument("--noise", metavar="POS,ANG,VEL,RATE",
                       help="measurement noise std [m, rad, m/s, rad/s] (default none)")


def warn(lines) -> int:
    """Print each warning as a `WARNING:` line on stderr; returns how many."""
    lines = list(lines)
    for line in lines:
        print(f"WARNING: {line}", file=sys.stderr)
    return len(lines)


def finish(warnings: int, strict: bool) -> int:
    """The exit status of a command that may warn: 1 with --strict and warnings, else 0."""
    if warnings and strict:
        print(f"--strict: {warnings} warning(s), exit status 1", file=sys.stderr)
        return EXIT_FAIL
    return EXIT_OK
