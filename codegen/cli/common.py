"""Helpers of the command modules: where the generated folder is, number lists, the SIL
realism options."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from codegen import spec as specmod
from codegen.errors import UsageError

EXIT_OK, EXIT_FAIL, EXIT_USAGE = 0, 1, 2
# `uvac diff`'s verdicts beyond equivalent (0): changed, incompatible (API or theta layout)
EXIT_CHANGED, EXIT_INCOMPATIBLE = 3, 4
VEHICLE_HELP = (f"shipped vehicle name or path to a spec .toml (default {specmod.DEFAULT_VEHICLE})")


def gen_dir_of(args, spec) -> Path:
    return Path(args.output) if getattr(args, "output", None) else Path("generated") / spec.name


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
    for option, key in (("thrust_lag", "thrust_lag"), ("rate_limit", "rate_limit"),
                        ("deadband", "deadband")):
        value = getattr(args, option, None)
        if value is not None:
            if not value >= 0:
                raise UsageError(f"--{option.replace('_', '-')}: must be >= 0 (got {value})")
            out[key] = value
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


def add_realism_options(s, noise_default=None) -> None:
    """The SIL plant's realism options of simulate, mission and campaign."""
    s.add_argument("--thrust-lag", type=float, metavar="SECONDS",
                   help="first-order lag of every thruster (default: the spec's time_constant)")
    s.add_argument("--delay", type=int, default=0, metavar="TICKS",
                   help="measurement delay in control ticks, 0..64 (default 0)")
    if noise_default is None:
        s.add_argument("--noise", metavar="POS,ANG,VEL,RATE",
                       help="measurement noise std [m, rad, m/s, rad/s] (default none)")
