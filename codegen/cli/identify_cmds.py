"""`uvac identify`: the base parameters from logs, written back into a spec (docs/identify.md)."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np

from codegen.cli.common import (add_output_file, command, control_spec, floats, require, say, warn)
from codegen.errors import InputError, UsageError


def report(spec, result, logs, notes) -> str:
    """The table of what the logs told, as Markdown."""
    lines = [f"# {spec.name}: parameters identified from {len(logs)} log(s)", "",
             f"{result.duration:.1f} s of log, {result.samples} smoothed samples; rank "
             f"{result.rank} of {len(result.names)}; condition number of the excited parameters "
             f"(scaled by their sizes) {result.condition:.3g}; weighted fit "
             f"{result.fit:.6f}; current (NED) {', '.join(f'{v:.4f}' for v in result.current)} m/s "
             f"({'estimated' if result.current_estimated else 'given'}).", "",
             "| parameter | prior | estimate | std error | se / size | excited |",
             "| --- | --- | --- | --- | --- | --- |"]
    for n, p, e, s, z, x in zip(result.names, result.prior, result.estimate, result.std_error,
                                result.size, result.excited):
        lines.append(f"| {n} | {p:.6g} | {e if x else p:.6g} | {s:.3g} | {s / z:.2%} | "
                     f"{'yes' if x else 'no: kept at the prior'} |")
    lines += ["", "Residual RMS per DOF (N, N m): "
              + ", ".join(f"{v:.3g}" for v in result.residual_rms) + "."]
    missing = result.not_excited()
    lines += ["", "Not excited (kept at the prior): " + (", ".join(missing) if missing else "none") + "."]
    if result.clipped:
        lines += ["", "On a physical bound (its sign rule): " + ", ".join(result.clipped) + "."]
    lines += ["", "Changed in the spec:" if notes else "Nothing changed in the spec."]
    lines += [f"- {n}" for n in notes]
    return "\n".join(lines) + "\n"


def _header(spec, result, logs, notes) -> str:
    out = [f"# Identified by `uvac identify` from {spec.name} ({spec.path.name if spec.path else 'spec'}) "
           f"and {', '.join(Path(p).name for p in logs)}:",
           f"# {result.duration:.1f} s of log, condition number {result.condition:.3g}, current "
           f"{', '.join(f'{v:.4f}' for v in result.current)} m/s NED "
           f"({'estimated' if result.current_estimated else 'given'}).",
           "# Changed entries (old -> new, standard error):"]
    out += [f"#   {n}" for n in notes] or ["#   none"]
    missing = result.not_excited()
    out += [f"# Not excited, kept at the prior: {', '.join(missing) if missing else 'none'}.",
            "# The original's comments are in its own file; this file was written from its values.",
            ""]
    return "\n".join(out) + "\n"


def cmd_identify(args) -> int:
    from codegen.identify.estimate import Settings, identify
    from codegen.identify.logs import Log, read_log
    from codegen.identify.regressor import regressor
    from codegen.identify.specs import identified

    spec = control_spec(args.vehicle, "identify")
    if args.o is None:
        raise UsageError("-o: the new spec's file is required (uvac identify VEHICLE LOG... -o NEW.toml)")
    m = len(spec.thrusters)
    lag = [t.model.time_constant for t in spec.thrusters] if args.thrust_lag is None else \
        [args.thrust_lag] * m
    require(all(np.isfinite(lag)) and min(lag) >= 0, "--thrust-lag", "must be >= 0 s", args.thrust_lag)
    require(0 <= args.delay <= 64, "--delay", "must be 0..64 ticks", args.delay)
    require(np.isfinite(args.cutoff) and args.cutoff > 0, "--cutoff", "must be > 0 Hz", args.cutoff)
    current = None if args.current == "estimate" else floats(args.current, 3, "--current")
    rate_limited = [t.name for t in spec.thrusters if t.model.rate_limit > 0]
    logs = [read_log(Path(p), spec, args.voltage) for p in args.logs]
    log = Log([s for lg in logs for s in lg.segments], [w for lg in logs for w in lg.warnings])
    if rate_limited:
        log.warnings.append(f"the thrusters' rate limit ({', '.join(rate_limited)}) is not "
                            "modelled: the thrust is taken as F(n) through the lag")
    say(f"identifying {spec.name} from {len(args.logs)} log(s), {log.duration:.1f} s ...")
    result = identify(regressor(spec), log, spec, Settings(
        thrust_lag=lag, delay=args.delay,
        current=current, cutoff=args.cutoff))
    text, notes = identified(spec, result, args.name)
    out = Path(args.o)
    table = report(spec, result, args.logs, notes)
    from codegen.identify.plots import plot_identification
    png = out.with_suffix(".png")
    tmp_png = png.with_name(f".{png.name}.tmp.png")
    try:           # the picture first: a failure leaves none of the three files
        plot_identification(result, tmp_png, f"{spec.name}: identified from "
                            f"{', '.join(Path(p).name for p in args.logs)} ({result.duration:.0f} s)")
        _write(out, _header(spec, result, args.logs, notes) + text)
        _write(out.with_suffix(".md"), table)
        os.replace(tmp_png, png)
    finally:
        tmp_png.unlink(missing_ok=True)
    print(table)
    print(f"wrote {out}, {out.with_suffix('.md')} and {out.with_suffix('.png')}")
    warn(result.warnings)
    return 0


def _write(path: Path, text: str) -> None:
    """Write whole or not at all: a temporary file beside it, renamed into place."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise InputError(f"{path}: cannot write ({exc.strerror})") from None


def register(sub) -> None:
    s = command(sub, "identify", cmd_identify, required=True,
                help="the base parameters from logs (least squares), written into a new spec")
    s.add_argument("logs", nargs="+", metavar="LOG", help="logs of the vehicle: CSV (uvac simulate "
                   "--csv, uvac mission, uvac hil, uvac fly --csv) or MAVLink .tlog (uvac fly --tlog)")
    add_output_file(s, "-o", ".toml", "the new spec (its report and picture beside it, the "
                    "same name with .md and .png)")
    s.add_argument("--thrust-lag", type=float, metavar="SECONDS",
                   help="the thrusters' first-order lag (default: the spec's time_constant)")
    s.add_argument("--delay", type=int, default=0, metavar="TICKS",
                   help="the state's delay in the log, in ticks (default 0)")
    s.add_argument("--current", default="estimate", metavar="VX,VY,VZ",
                   help="the current in NED [m/s], or `estimate` (default)")
    s.add_argument("--cutoff", type=float, default=0.5, metavar="HZ",
                   help="the smoother's cutoff (default 0.5 Hz)")
    s.add_argument("--voltage", type=float, metavar="V", help="the battery voltage the maker's "
                   "tables are read at (default: the log's voltage column or BATTERY_STATUS)")
    s.add_argument("--name", help="the new spec's vehicle name (default <vehicle>_identified)")
