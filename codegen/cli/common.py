"""What the command modules share: the parser of a vehicle command, the common options (one
meaning each across commands: the table of docs/cli.md), the generated folder, output paths
checked before any work, option checks, number lists, the SIL realism options, status lines on
stderr, reports, warnings and --strict."""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

from codegen import spec as specmod
from codegen.errors import UsageError
from codegen.verify.generation import ensure_generated

EXIT_OK, EXIT_FAIL = 0, 1
# `uvac diff`'s verdicts beyond equivalent (0): changed, incompatible (API or theta layout)
EXIT_CHANGED, EXIT_INCOMPATIBLE = 3, 4


def command(sub, name: str, run, *, required: bool = False, **parser_kw):
    """The parser of `uvac NAME VEHICLE ...`, which calls run(args); VEHICLE is optional (the
    default vehicle) unless required."""
    s = sub.add_parser(name, **parser_kw)
    s.set_defaults(run=run)
    what = "shipped vehicle name or path to a spec .toml"
    if required:
        s.add_argument("vehicle", metavar="VEHICLE", help=what)
    else:
        s.add_argument("vehicle", nargs="?", default=specmod.DEFAULT_VEHICLE, metavar="VEHICLE",
                       help=f"{what} (default {specmod.DEFAULT_VEHICLE})")
    return s


def add_gen(s) -> None:
    s.add_argument("--gen", metavar="DIR", type=_checked(gen_folder),
                   help="the generated folder to use (default generated/<vehicle>; regenerated "
                   "when missing or stale; a missing one only inside the working folder)")


def add_out(s, default: str) -> None:
    s.add_argument("-o", "--out", metavar="DIR", type=_checked(output_dir),
                   help=f"output folder (default {default})")


def add_output_file(s, option: str, suffix: str, help: str) -> None:
    s.add_argument(option, metavar="FILE", type=_checked(lambda p: output_file(p, suffix)),
                   help=f"{help} (its folder must exist)")


def add_strict(s) -> None:
    s.add_argument("--strict", action="store_true",
                   help="exit with status 1 when there are warnings (for CI)")


def say(msg: str) -> None:
    """A line on stderr (what a command is doing; its results go to stdout)."""
    print(msg, file=sys.stderr, flush=True)


def status(msg: str) -> None:
    """A progress line on stderr, overwritten by the next one."""
    print(f"\r{msg}", end="", file=sys.stderr, flush=True)


def gen_dir_of(args, spec) -> Path:
    """The generated folder a command reads: --gen (checked as it was parsed), else
    generated/<vehicle>."""
    return args.gen or Path("generated") / spec.name


def generated(args, spec) -> Path:
    """gen_dir_of(args, spec), generated first when it is missing or stale."""
    gen_dir = gen_dir_of(args, spec)
    ensure_generated(spec, gen_dir, log=say)
    return gen_dir


# Every output path is checked where it is parsed (argparse calls the checks as the options'
# types, so a bad path stops the command before any work and names the option), the defaults
# where a command computes them, before its work. A check writes nothing: it creates and removes
# a probe file in the nearest existing folder, which also catches what permissions do not (a
# read-only mount, /proc, a full quota).

def _checked(check):
    """An argparse type of a path option: check(Path), its UsageError as argparse's error."""
    def convert(text: str) -> Path:
        try:
            return check(Path(text))
        except UsageError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None
    return convert


def _writable(folder: Path, target: Path) -> None:
    """The nearest existing of folder and its ancestors must be a folder we can create files in
    (target: the path the option names)."""
    probe = folder
    while not probe.exists() and probe.parent != probe:
        probe = probe.parent
    if not probe.is_dir():
        also = "" if probe == target else f" (cannot create {folder})"
        raise UsageError(f"{probe} is a file, not a folder{also}")
    try:
        with tempfile.NamedTemporaryFile(dir=probe, prefix=".uvac-probe-"):
            pass
    except OSError as exc:
        raise UsageError(f"cannot write into {probe} ({exc.strerror or exc})") from None


def output_dir(path: Path) -> Path:
    """An output folder: an existing one we can write into, or one that can be created (it is
    created when the command writes, so a bad argument leaves nothing behind)."""
    _writable(path, path)
    return path


def gen_folder(path: Path) -> Path:
    """A generated folder to read or (re)generate: an output folder; a missing one only inside
    the working folder (a typo must not create folders elsewhere: create it first to generate
    there)."""
    if not path.exists() and not path.absolute().is_relative_to(Path.cwd()):
        raise UsageError(f"{path} does not exist and is outside the working folder; create it "
                         f"first (mkdir -p {path}) to generate there")
    return output_dir(path)


def out_dir_of(args, spec, *default) -> Path:
    """The folder a command writes into: --out (checked as parsed), else out/<vehicle>/*default
    (checked here)."""
    return args.out or output_dir(Path("out", spec.name, *default))


def output_file(path: Path, suffix: str | None = None) -> Path:
    """An output file in an existing folder (a missing folder is most likely a typo)."""
    if path.is_dir():
        raise UsageError(f"{path} is a folder; give a file name")
    if suffix and path.suffix.lower() != suffix:
        raise UsageError(f"{path} must end in {suffix}")
    folder = path.parent
    if not folder.exists():
        above = next((p for p in folder.parents if p.exists()), None)
        if above is not None and not above.is_dir():
            raise UsageError(f"{above} is a file, not a folder")
        raise UsageError(f"the folder {folder} does not exist; create it first")
    if path.exists() and not os.access(path, os.W_OK):
        raise UsageError(f"cannot write {path} (permission denied)")
    _writable(folder, path)
    return path


def write_report(out_dir: Path, name: str, text: str, also: str = "") -> None:
    """Write text to out_dir/name, print it and where it went (and also)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / name).write_text(text)
    print(text)
    print(f"wrote {out_dir / name}{also}")


def control_spec(name, command: str):
    """The spec, which must have a [control] table for this command."""
    spec = specmod.load_spec(name)
    if spec.control is None:
        raise UsageError(f"{spec.name}: the spec has no [control] table: `uvac {command}` needs "
                         "the controller (see docs/controller.md)")
    return spec


def require(ok: bool, option: str, rule: str, value) -> None:
    """Bad input unless ok: `option: rule (got value)`."""
    if not ok:
        raise UsageError(f"{option}: {rule} (got {value})")


def floats(text: str, n: int, option: str) -> np.ndarray:
    try:
        values = [float(x) for x in text.split(",")]
    except ValueError:
        raise UsageError(f"{option}: expected {n} comma-separated numbers (got {text!r})") from None
    require(len(values) == n and all(np.isfinite(values)), option,
            f"expected {n} finite comma-separated numbers", repr(text))
    return np.array(values)


def realism_options(args) -> dict:
    """SimConfig fields of the SIL plant's realism options (absent options: the spec's)."""
    out = {}
    for option in ("thrust_lag", "rate_limit", "deadband"):
        value = getattr(args, option, None)
        if value is not None:
            require(np.isfinite(value) and value >= 0, f"--{option.replace('_', '-')}",
                    "must be >= 0", value)
            out[option] = value
    out["delay"] = getattr(args, "delay", 0) or 0
    require(0 <= out["delay"] <= 64, "--delay", "must be 0..64 control ticks", out["delay"])
    if getattr(args, "noise", None):
        noise = floats(args.noise, 4, "--noise")
        require(np.all(noise >= 0), "--noise", "std devs must be >= 0", args.noise)
        out["noise"] = tuple(float(x) for x in noise)
    if getattr(args, "degraded", None):
        out["degraded"] = degraded_option(args.degraded)
    return out


DEGRADED_HELP = ("the loop's set-point governor while a thruster is failed: the fastest its "
                 "set-point moves [m/s] and turns [rad/s] (default 0.25,0.2: "
                 "config.degraded_speed, degraded_turn_rate; 0,0: off; uvac check says what "
                 "the vehicle holds)")


def degraded_option(text: str) -> tuple:
    """--degraded SPEED,TURN: (config.degraded_speed, config.degraded_turn_rate)."""
    degraded = floats(text, 2, "--degraded")
    require(np.all(np.isfinite(degraded)) and np.all(degraded >= 0), "--degraded",
            "the speed [m/s] and turn rate [rad/s] must be finite and >= 0", text)
    return tuple(float(x) for x in degraded)


FAIL_FORM = "THRUSTERS@START[-END]"


def thruster_mask(text: str, thrusters: list[str], option: str) -> int:
    """The measurement.failed mask of "T3" or "T3,T5": thrusters by their spec names or their
    indices 0..N-1 (bit i: thruster i)."""
    mask = 0
    for name in (w.strip() for w in text.split(",")):
        if name in thrusters:
            mask |= 1 << thrusters.index(name)
        elif name.isdigit() and int(name) < len(thrusters):
            mask |= 1 << int(name)
        else:
            raise UsageError(f"{option}: {name!r} is not a thruster: one of {', '.join(thrusters)} "
                             f"or an index 0..{len(thrusters) - 1}")
    return mask


def failure_option(text: str | None, thrusters: list[str], silent: bool = False,
                   duration: float | None = None):
    """SimConfig.failure of ``--fail``: "T3@40" (thruster T3 fails at t = 40 s for good),
    "T3@40-80" (and recovers at 80 s), "T3,T5@40" (two at once); a thruster by its spec name or
    its index 0..N-1 (the bit of measurement.failed); ``silent``: the loop is not told
    (``--fail-silent``); ``duration``: the run's, which the failure must start within. None
    without the option."""
    if text is None:
        return None
    which, at, span = text.partition("@")
    if not at or not which.strip() or not span.strip():
        raise UsageError(f"--fail: expected {FAIL_FORM}, e.g. T3@40 or T3@40-80 (got {text!r})")
    mask = thruster_mask(which, thrusters, "--fail")
    start_text, dash, end_text = span.partition("-")
    try:
        start = float(start_text)
        end = float(end_text) if dash else None
    except ValueError:
        raise UsageError(f"--fail: the times must be seconds, {FAIL_FORM} (got {span!r})") from None
    require(np.isfinite(start) and start >= 0, "--fail", "the start must be >= 0 s", start)
    if duration is not None:
        require(start < duration, "--fail", f"the failure must start within the run's "
                f"{duration:g} s", start)
    if end is not None:
        require(np.isfinite(end) and end > start, "--fail", "the end must come after the start",
                f"{start:g}-{end:g}")
    return mask, start, end, bool(silent)


def add_realism_options(s, noise: bool = True, fail: bool = True) -> None:
    """The SIL plant's realism options of simulate, mission and campaign."""
    s.add_argument("--thrust-lag", type=float, metavar="SECONDS",
                   help="first-order lag of every thruster (default: the spec's time_constant)")
    s.add_argument("--delay", type=int, default=0, metavar="TICKS",
                   help="measurement delay in control ticks, 0..64 (default 0)")
    if noise:
        s.add_argument("--noise", metavar="POS,ANG,VEL,RATE",
                       help="measurement noise std [m, rad, m/s, rad/s] (default none)")
    if fail:
        s.add_argument("--fail", metavar=FAIL_FORM,
                       help="thrusters that fail in the plant (no thrust, reported to the loop "
                            "in measurement.failed): T3@40 fails T3 at t = 40 s, T3@40-80 "
                            "recovers at 80 s, T3,T5@40 fails two; a name or an index 0..N-1")
        s.add_argument("--fail-silent", action="store_true",
                       help="with --fail: the loop is not told (measurement.failed stays 0: a "
                            "fouled propeller the ESC does not see)")
        s.add_argument("--degraded", metavar="SPEED,TURN", help=DEGRADED_HELP)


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
