"""`uvac`: the command line. Library code raises; only this module prints and picks exit codes.

Exit status: 0 success, 1 verification failed or C call failed, 2 bad input (spec, arguments).
"""

from __future__ import annotations

import argparse
import difflib
import json
import sys
from pathlib import Path

import numpy as np

from . import spec as specmod
from .clib import CLibError, Library, build, read_manifest

EXIT_FAIL, EXIT_USAGE = 1, 2


class UsageError(Exception):
    """Bad command-line input; printed without a traceback, exit status 2."""


def _gen_dir(args, spec) -> Path:
    return Path(args.output) if getattr(args, "output", None) else Path("generated") / spec.name


def ensure_generated(spec, gen_dir: Path, precisions=None, log=print) -> None:
    """Generate gen_dir when it is missing or was generated from another spec or tool version."""
    from . import __version__
    from .export.casadi_backend import PRECISIONS
    from .export.generate import render, write_files

    precisions = tuple(precisions or PRECISIONS)
    try:
        man = read_manifest(gen_dir)
        fresh = (man["spec_hash"] == spec.spec_hash() and man["tool_version"] == __version__
                 and set(precisions) <= set(man["precisions"]))
    except (CLibError, KeyError, json.JSONDecodeError):
        fresh = False
    if not fresh:
        log(f"generating {gen_dir} ({', '.join(precisions)})")
        write_files(render(spec, precisions), gen_dir)


def cmd_check(args) -> int:
    spec = specmod.load_spec(args.spec)
    print(specmod.summary(spec))
    from .model.parameters import theta_layout
    print(f"theta      {theta_layout(spec).size} parameters (see `uvac generate` manifest for the layout)")
    if spec.control is not None:
        from .control.law import ControlModel
        cm = ControlModel(spec)  # checks what needs the base set (bounds around the nominal)
        c, g = spec.control, cm.gains
        print(f"control    t11 {g.t11:.4g}, T12 {np.round(g.T12, 4).tolist()}, residual of (13) "
              f"{g.residual:.1e}; base set {cm.base.rank} parameters, adapted groups "
              f"{', '.join(c.adapt) or 'none'}; projection {'on' if c.projection else 'off'}")
    print("spec OK")
    return 0


def cmd_generate(args) -> int:
    from .export.casadi_backend import PRECISIONS
    from .export.generate import render, write_files

    spec = specmod.load_spec(args.vehicle)
    gen_dir = _gen_dir(args, spec)
    precisions = (args.precision,) if args.precision else PRECISIONS
    files = render(spec, precisions)  # everything rendered before anything is written
    changed = write_files(files, gen_dir)
    print(f"{gen_dir}: {len(files)} files ({len(changed)} changed), precision {', '.join(precisions)}")
    return 0


def cmd_build(args) -> int:
    spec = specmod.load_spec(args.vehicle)
    gen_dir = _gen_dir(args, spec)
    ensure_generated(spec, gen_dir)
    for precision in read_manifest(gen_dir)["precisions"]:
        lib = build(gen_dir, precision)
        print(f"built {lib}")
    return 0


def cmd_verify(args) -> int:
    from .verify import verify

    if args.eigen:
        return verify_eigen(args)
    spec = specmod.load_spec(args.vehicle)
    gen_dir = _gen_dir(args, spec)
    ensure_generated(spec, gen_dir)

    def progress(done, total):
        print(f"\r  {done}/{total} samples", end="", file=sys.stderr, flush=True)

    report = verify(gen_dir, samples=args.samples, seed=args.seed,
                    progress=progress if sys.stderr.isatty() else None,
                    spec_path=spec.path)   # the oracle reads the spec file itself
    if sys.stderr.isatty():
        print(file=sys.stderr)
    print(f"vehicle {spec.name} ({gen_dir})")
    print(report.table())
    if not report.ok:
        print(f"FAILED: {len(report.spec_failures)} spec-level check(s) and "
              f"{len(report.failures)} output(s) above their bound", file=sys.stderr)
        return EXIT_FAIL
    print("verification passed")
    return 0


def verify_eigen(args) -> int:
    from . import eigen
    from .eigen_verify import report, verify_vehicle

    ok, why = eigen.available()
    if not ok:
        print(f"uvac verify --eigen: {why}", file=sys.stderr)
        return EXIT_FAIL
    names = specmod.shipped_vehicles() if args.all else [args.vehicle]
    results = []
    for name in names:
        spec = specmod.load_spec(name)
        gen_dir = Path(args.output) if args.output and not args.all else Path("generated") / spec.name
        ensure_generated(spec, gen_dir)
        print(f"verifying {spec.name} with the Eigen harness ...", file=sys.stderr)
        results.append(verify_vehicle(gen_dir))
    text = report(results)
    out = Path("out") / "eigen-report.md"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text)
    print(text)
    print(f"wrote {out}")
    if not all(r.ok for r in results):
        print("FAILED: a bound is violated (see the table)", file=sys.stderr)
        return EXIT_FAIL
    return 0


def cmd_eval(args) -> int:
    spec = specmod.load_spec(args.vehicle)
    gen_dir = _gen_dir(args, spec)
    ensure_generated(spec, gen_dir, log=lambda msg: print(msg, file=sys.stderr))
    try:
        inputs = json.loads(args.input)
    except json.JSONDecodeError as exc:
        raise UsageError(f"--input: not valid JSON ({exc})") from None
    if not isinstance(inputs, dict):
        raise UsageError("--input: must be a JSON object mapping input names to numbers or lists")
    lib = Library(gen_dir, args.precision)
    if args.function not in lib.functions:
        raise UsageError(f"FUNCTION: {args.function!r} is not generated for {spec.name} "
                         f"(choose from {', '.join(lib.functions)})")
    arrays = {}
    for name, value in inputs.items():
        try:
            arrays[name] = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError):
            raise UsageError(f"--input: {name!r} must be a number or a nested list of numbers") from None
        if not np.all(np.isfinite(arrays[name])):
            raise UsageError(f"--input: {name!r} holds NaN or Inf")
    try:
        out = lib.call(args.function, **arrays)
    except CLibError as exc:
        raise UsageError(str(exc)) from None
    print(json.dumps({k: v.tolist() for k, v in out.items()}, indent=2))
    return 0


def _floats(text: str, n: int, option: str) -> np.ndarray:
    try:
        values = [float(x) for x in text.split(",")]
    except ValueError:
        raise UsageError(f"{option}: expected {n} comma-separated numbers (got {text!r})") from None
    if len(values) != n or not all(np.isfinite(values)):
        raise UsageError(f"{option}: expected {n} finite comma-separated numbers (got {text!r})")
    return np.array(values)


def _realism(args) -> dict:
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
        noise = _floats(args.noise, 4, "--noise")
        if np.any(noise < 0):
            raise UsageError(f"--noise: std devs must be >= 0 (got {args.noise})")
        out["noise"] = tuple(float(x) for x in noise)
    return out


def _add_realism(s, noise_default=None) -> None:
    """The SIL plant's realism options of simulate, mission and campaign."""
    s.add_argument("--thrust-lag", type=float, metavar="SECONDS",
                   help="first-order lag of every thruster (default: the spec's time_constant)")
    s.add_argument("--delay", type=int, default=0, metavar="TICKS",
                   help="measurement delay in control ticks, 0..64 (default 0)")
    if noise_default is None:
        s.add_argument("--noise", metavar="POS,ANG,VEL,RATE",
                       help="measurement noise std [m, rad, m/s, rad/s] (default none)")


def cmd_simulate(args) -> int:
    from .sim import SCENARIOS, SimConfig, Simulator, plot

    spec = specmod.load_spec(args.vehicle)
    if spec.control is None:
        raise UsageError(f"{spec.name}: the spec has no [control] table, nothing to simulate")
    if args.scenario not in SCENARIOS:
        raise UsageError(f"--scenario: {args.scenario!r} is not one of {', '.join(SCENARIOS)}")
    for option, value in (("--duration", args.duration), ("--plant-step", args.plant_step)):
        if not value > 0:
            raise UsageError(f"{option}: must be > 0 (got {value})")
    if args.control_period is not None and not args.control_period >= 0:
        raise UsageError(f"--control-period: must be >= 0 (got {args.control_period})")
    if not args.param_error >= 0:
        raise UsageError(f"--param-error: must be >= 0 (got {args.param_error})")
    cfg = SimConfig(duration=args.duration, control_period=args.control_period,
                    plant_step=args.plant_step, adaptive=args.adaptive, param_error=args.param_error,
                    initial_error=_floats(args.initial_error, 6, "--initial-error"),
                    current=_floats(args.current, 3, "--current"), **_realism(args))
    gen_dir = _gen_dir(args, spec)
    ensure_generated(spec, gen_dir, log=lambda msg: print(msg, file=sys.stderr))
    sim = Simulator(gen_dir)

    def progress(t, total):
        print(f"\r  simulating {t:6.1f} / {total:.1f} s", end="", file=sys.stderr, flush=True)

    try:
        result = sim.run(SCENARIOS[args.scenario], cfg, args.engine,
                         progress if sys.stderr.isatty() else None)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    if sys.stderr.isatty():
        print(file=sys.stderr)
    total, per_dof = result.rms_error()
    last, per_dof_last = result.rms_error(max(0.0, args.duration - 30.0))
    print(f"{spec.name}, scenario {args.scenario}, {args.duration:g} s, engine "
          f"{args.engine or ('python' if cfg.control_period == 0 else 'c')}, "
          f"{'adaptive' if args.adaptive else 'non-adaptive'}, parameter error {args.param_error:g}")
    print(f"RMS |e| whole run {total:.4g}, last 30 s {last:.4g}  (e = eta - x_r, m and rad)")
    print("RMS per DOF, last 30 s: " + ", ".join(
        f"{d} {v:.3g}" for d, v in zip(("x", "y", "z", "phi", "theta", "psi"), per_dof_last)))
    print(f"V: start {result['V'][0]:.4g}, end {result['V'][-1]:.4g}; max |tau| "
          f"{np.abs(result.stacked('tau')).max():.4g}")
    from .health import estimates_outside

    outside = estimates_outside(result, sim.control)
    if outside:
        print("estimates outside their physical range: "
              + "; ".join(e.describe() for e in outside[:5])
              + (f"; and {len(outside) - 5} more" if len(outside) > 5 else ""))
    if args.csv:
        result.write_csv(Path(args.csv))
        print(f"wrote {args.csv}")
    if args.plot:
        truth = {p["name"]: p["nominal"] for p in sim.control["theta_b"]}
        plot(result, Path(args.plot), f"{spec.name}: {args.scenario}", truth)
        print(f"wrote {args.plot}")
    return 0


def cmd_mission(args) -> int:
    from .mission import run_mission

    spec = specmod.load_spec(args.vehicle)
    if spec.control is None:
        raise UsageError(f"{spec.name}: the spec has no [control] table, nothing to fly")
    gen_dir = _gen_dir(args, spec)
    ensure_generated(spec, gen_dir)
    out_dir = Path(args.out) if args.out else Path("out") / spec.name
    tty = sys.stderr.isatty()
    shown = {}

    def progress(label, t, total):
        pct = int(100 * t / total) if total else 100
        if tty:
            print(f"\r  mission {label:<13} {pct:3d} %", end="", file=sys.stderr, flush=True)
        elif pct // 25 != shown.get(label, -1):
            shown[label] = pct // 25
            print(f"  mission {label}: {pct} %", file=sys.stderr, flush=True)

    print(f"running the {spec.name} mission in C (adaptive, then non-adaptive) ...", file=sys.stderr)
    table, _ = run_mission(gen_dir, out_dir, progress, realism=_realism(args))
    if tty:
        print(file=sys.stderr)
    print(table)
    print(f"wrote {out_dir}/mission_adaptive.csv, mission_non-adaptive.csv, mission.png, summary.md")
    return 0


def cmd_report(args) -> int:
    from . import targets as tg

    spec = specmod.load_spec(args.vehicle)
    if spec.control is None:
        raise UsageError(f"{spec.name}: the spec has no [control] table: no loop to measure")
    missing = tg.toolchain_missing()
    if missing:
        print(f"uvac report: cannot build for the targets: {missing}", file=sys.stderr)
        return EXIT_FAIL
    gen_dir = _gen_dir(args, spec)
    ensure_generated(spec, gen_dir)
    out_dir = Path(args.out) if args.out else Path("out") / spec.name
    out_dir.mkdir(parents=True, exist_ok=True)
    print(f"building and running {spec.name} on {', '.join(tg.TARGETS)} (qemu) ...", file=sys.stderr)
    try:
        text = tg.report(gen_dir, gen_dir / "build" / "targets")
    except tg.TargetError as exc:
        print(f"uvac report: {exc}", file=sys.stderr)
        return EXIT_FAIL
    (out_dir / "report.md").write_text(text)
    print(text)
    print(f"wrote {out_dir / 'report.md'}")
    return 0


def cmd_campaign(args) -> int:
    import time

    from .campaign import CampaignConfig, run_campaign, write_outputs

    spec = specmod.load_spec(args.vehicle)
    if spec.control is None:
        raise UsageError(f"{spec.name}: the spec has no [control] table, nothing to fly")
    if args.runs < 1:
        raise UsageError(f"--runs: must be >= 1 (got {args.runs})")
    if not 0 <= args.param_spread < 1:
        raise UsageError(f"--param-spread: must be in [0, 1) (got {args.param_spread})")
    realism = _realism(args)
    cfg = CampaignConfig(runs=args.runs, param_spread=args.param_spread,
                         noise=tuple(_floats(args.noise, 4, "--noise")), current=args.current,
                         duration=args.duration, seed=args.seed,
                         thrust_lag=realism.get("thrust_lag"), delay=realism["delay"])
    gen_dir = _gen_dir(args, spec)
    ensure_generated(spec, gen_dir)
    out_dir = Path(args.out) if args.out else Path("out") / spec.name / "campaign"

    def progress(done, total):
        print(f"\r  {done}/{total} runs", end="", file=sys.stderr, flush=True)

    t0 = time.perf_counter()
    runs = run_campaign(gen_dir, cfg, args.dask, args.workers, progress)
    print(file=sys.stderr)
    text = write_outputs(runs, cfg, out_dir, spec.name)
    print(text)
    where = f"Dask at {args.dask}" if args.dask else f"{args.workers or 'all'} local cores"
    print(f"{len(runs)} runs in {time.perf_counter() - t0:.1f} s on {where}; wrote {out_dir}/runs.csv, "
          "summary.md, campaign.png")
    return 0


def cmd_margins(args) -> int:
    from . import margins as mg

    spec = specmod.load_spec(args.vehicle)
    if spec.control is None:
        raise UsageError(f"{spec.name}: the spec has no [control] table: no loop to measure")
    out_dir = Path(args.out) if args.out else Path("out") / spec.name
    out_dir.mkdir(parents=True, exist_ok=True)
    print(f"bisecting the thrust-lag and delay margins of {spec.name} (3 loops) ...", file=sys.stderr)
    results = mg.margins(spec.path, out_dir / "margins-build",
                         progress=lambda loop: print(f"  {loop}", file=sys.stderr))
    text = mg.report(spec.name, spec.control.period, results)
    (out_dir / "margins.md").write_text(text)
    mg.plot(results, out_dir / "margins.png", f"{spec.name}: stability margins (C loop, SIL plant)")
    print(text)
    print(f"wrote {out_dir / 'margins.md'}, {out_dir / 'margins.png'}")
    return 0


def cmd_golden(args) -> int:
    from .export.generate import render, write_files

    root = Path(args.root)
    names = args.vehicles or specmod.shipped_vehicles()
    stale = 0
    for name in names:
        spec = specmod.load_spec(name)
        gen_dir = root / spec.name
        files = render(spec)
        if args.update:
            changed = write_files(files, gen_dir)
            print(f"{gen_dir}: {len(changed)} file(s) updated")
            continue
        for rel, text in sorted(files.items()):
            path = gen_dir / rel
            old = path.read_text() if path.is_file() else ""
            if old != text:
                stale += 1
                diff = difflib.unified_diff(old.splitlines(True), text.splitlines(True),
                                            f"{path} (committed)", f"{path} (regenerated)", n=2)
                sys.stdout.writelines(list(diff)[:60])
        print(f"{gen_dir}: {'up to date' if not stale else 'STALE'}")
    if stale:
        print("generated files differ from a regeneration: run `make golden` and commit", file=sys.stderr)
        return EXIT_FAIL
    return 0


def parser() -> argparse.ArgumentParser:
    vehicles = ", ".join(specmod.shipped_vehicles())
    p = argparse.ArgumentParser(
        prog="uvac", description="Optimal and adaptive underwater-vehicle control: vehicle spec -> "
        "CasADi model -> generated embedded C, verified against an independent oracle.",
        epilog=f"shipped vehicles: {vehicles}. Frames: NED / SNAME body axes; SI units.")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    vehicle_help = f"shipped vehicle name or path to a spec .toml (default {specmod.DEFAULT_VEHICLE})"

    s = sub.add_parser("check", help="validate a vehicle spec and print a summary")
    s.add_argument("spec", metavar="SPEC_OR_NAME", help="shipped vehicle name or path to a spec .toml")
    s.set_defaults(run=cmd_check)

    s = sub.add_parser("generate", help="generate C code, header, manifest and build files")
    s.add_argument("vehicle", nargs="?", default=specmod.DEFAULT_VEHICLE, metavar="VEHICLE", help=vehicle_help)
    s.add_argument("-o", "--output", metavar="DIR", help="output folder (default generated/<vehicle>)")
    s.add_argument("--precision", choices=("double", "float"), help="only this precision (default both)")
    s.set_defaults(run=cmd_generate)

    s = sub.add_parser("build", help="compile the generated code for the host (both precisions)")
    s.add_argument("vehicle", nargs="?", default=specmod.DEFAULT_VEHICLE, metavar="VEHICLE", help=vehicle_help)
    s.add_argument("-o", "--output", metavar="DIR", help="generated folder (default generated/<vehicle>)")
    s.set_defaults(run=cmd_build)

    s = sub.add_parser("verify", help="generated C (double and float) vs the independent oracle")
    s.add_argument("vehicle", nargs="?", default=specmod.DEFAULT_VEHICLE, metavar="VEHICLE", help=vehicle_help)
    s.add_argument("-o", "--output", metavar="DIR", help="generated folder (default generated/<vehicle>)")
    s.add_argument("--samples", type=int, default=1000, metavar="N", help="random samples (default 1000)")
    s.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    s.add_argument("--eigen", action="store_true", help="instead: missions through the C loop, the "
                   "oracle and the Eigen harness in double, float and fixed point (markdown report)")
    s.add_argument("--all", action="store_true", help="with --eigen: every shipped vehicle")
    s.set_defaults(run=cmd_verify)

    s = sub.add_parser("eval", help="evaluate one generated function in the compiled C, print JSON",
                       description="Evaluate one generated function in the compiled C. Example: "
                       "uvac eval bluerov2_heavy restoring --input '{\"eta\": [0,0,0,0.1,0,0]}'")
    s.add_argument("vehicle", metavar="VEHICLE", help=vehicle_help)
    s.add_argument("function", metavar="FUNCTION", help="kinematics, mass_matrix, coriolis, damping, "
                   "restoring, inverse_dynamics, forward_dynamics; with a [control] table also "
                   "control_law, regressor, adaptation, lyapunov, reference_model")
    s.add_argument("--precision", choices=("double", "float"), default="double")
    s.add_argument("--input", required=True, metavar="JSON", help="JSON object: eta, nu, nu_dot, tau, "
                   "nu_c, theta (controller: x_r, xr_dot, xr_ddot, x_d, theta_hat, theta_b) as numbers "
                   "or row-major (nested) lists; omitted inputs take defaults")
    s.add_argument("-o", "--output", metavar="DIR", help="generated folder (default generated/<vehicle>)")
    s.set_defaults(run=cmd_eval)

    from .sim import SCENARIOS
    s = sub.add_parser("simulate", help="closed-loop simulation in Python around the generated C",
                       description="Closed-loop simulation: plant = generated forward dynamics "
                       "with the true parameters (RK4), controller = generated control and "
                       "adaptive laws. Scenarios: " + "; ".join(
                           f"{k}: {v.description}" for k, v in SCENARIOS.items()))
    s.add_argument("vehicle", nargs="?", default=specmod.DEFAULT_VEHICLE, metavar="VEHICLE", help=vehicle_help)
    s.add_argument("--scenario", default="square", metavar="NAME", help=f"{', '.join(SCENARIOS)} (default square)")
    s.add_argument("--duration", type=float, default=120.0, metavar="T", help="seconds (default 120)")
    s.add_argument("--adaptive", action=argparse.BooleanOptionalAction, default=True,
                   help="adapt the parameter estimates (default on)")
    s.add_argument("--param-error", type=float, default=0.0, metavar="FRACTION",
                   help="initial relative error of the adapted parameters (default 0)")
    s.add_argument("--initial-error", default="0,0,0,0,0,0", metavar="DX,DY,DZ,DPHI,DTHETA,DPSI",
                   help="vehicle pose minus reference at t = 0 [m, rad] (default zero)")
    s.add_argument("--control-period", type=float, default=None, metavar="SECONDS",
                   help="controller period (default: the spec's; 0 = continuous law)")
    s.add_argument("--plant-step", type=float, default=0.002, metavar="SECONDS", help="RK4 step (default 0.002)")
    s.add_argument("--current", default="0,0,0", metavar="VX,VY,VZ", help="ocean current in NED [m/s]")
    s.add_argument("--engine", choices=("c", "python"), default=None,
                   help="c: the embedded loop and SIL plant in C (default); python: the oracle's "
                   "tick around the plant in Python (default for --control-period 0)")
    _add_realism(s)
    s.add_argument("--rate-limit", type=float, metavar="N_PER_S",
                   help="largest |df/dt| of every thruster (default: the spec's; 0 none)")
    s.add_argument("--deadband", type=float, metavar="COMMAND",
                   help="|n| below which a thruster gives no thrust (default: the spec's)")
    s.add_argument("--csv", metavar="FILE", help="write the log as CSV")
    s.add_argument("--plot", metavar="FILE", help="write a PNG plot")
    s.add_argument("-o", "--output", metavar="DIR", help="generated folder (default generated/<vehicle>)")
    s.set_defaults(run=cmd_simulate)

    s = sub.add_parser("mission", help="the main job: a 120 s mission of the C loop, adaptive and "
                       "non-adaptive, with CSV, plot and summary table")
    s.add_argument("vehicle", nargs="?", default=specmod.DEFAULT_VEHICLE, metavar="VEHICLE", help=vehicle_help)
    s.add_argument("--out", metavar="DIR", help="output folder (default out/<vehicle>)")
    s.add_argument("-o", "--output", metavar="DIR", help="generated folder (default generated/<vehicle>)")
    _add_realism(s)
    s.set_defaults(run=cmd_mission)

    s = sub.add_parser("report", help="footprint and cost on Cortex-M4F / Cortex-M7 (cross build, qemu)")
    s.add_argument("vehicle", nargs="?", default=specmod.DEFAULT_VEHICLE, metavar="VEHICLE", help=vehicle_help)
    s.add_argument("--out", metavar="DIR", help="output folder (default out/<vehicle>)")
    s.add_argument("-o", "--output", metavar="DIR", help="generated folder (default generated/<vehicle>)")
    s.set_defaults(run=cmd_report)

    s = sub.add_parser("campaign", help="Monte-Carlo campaign of the C loop over sampled plants")
    s.add_argument("vehicle", nargs="?", default=specmod.DEFAULT_VEHICLE, metavar="VEHICLE", help=vehicle_help)
    s.add_argument("--runs", type=int, default=100, metavar="N", help="missions (default 100)")
    s.add_argument("--param-spread", type=float, default=0.3, metavar="X",
                   help="true parameters within +-X (relative, uniform) of nominal (default 0.3)")
    s.add_argument("--noise", default="0.02,0.005,0.02,0.005", metavar="POS,ANG,VEL,RATE",
                   help="measurement noise std [m, rad, m/s, rad/s] (default 0.02,0.005,0.02,0.005)")
    s.add_argument("--current", type=float, default=0.2, metavar="SPEED",
                   help="maximum current [m/s], random direction per run (default 0.2)")
    s.add_argument("--duration", type=float, default=120.0, metavar="T", help="mission length [s]")
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--workers", type=int, default=None, help="local processes (default: all cores)")
    s.add_argument("--dask", metavar="ADDRESS", help="submit to a Dask distributed scheduler instead")
    _add_realism(s, noise_default="campaign")
    s.add_argument("--out", metavar="DIR", help="output folder (default out/<vehicle>/campaign)")
    s.add_argument("-o", "--output", metavar="DIR", help="generated folder (default generated/<vehicle>)")
    s.set_defaults(run=cmd_campaign)

    s = sub.add_parser("margins", help="thrust-lag and delay limits of the non-adaptive, adaptive "
                       "and projected loops (bisection), table and plot")
    s.add_argument("vehicle", nargs="?", default=specmod.DEFAULT_VEHICLE, metavar="VEHICLE", help=vehicle_help)
    s.add_argument("--out", metavar="DIR", help="output folder (default out/<vehicle>)")
    s.set_defaults(run=cmd_margins)

    s = sub.add_parser("golden", help="compare generated/ with a fresh regeneration (or --update it)")
    s.add_argument("vehicles", nargs="*", metavar="VEHICLE", help="default: every shipped vehicle")
    s.add_argument("--root", default="generated", help="folder holding generated/<vehicle> (default generated)")
    s.add_argument("--update", action="store_true", help="rewrite the files instead of comparing")
    s.set_defaults(run=cmd_golden)
    return p


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    try:
        return args.run(args)
    except specmod.SpecError as exc:
        print(f"uvac {args.command}: invalid vehicle spec:", file=sys.stderr)
        for problem in exc.problems:
            print(f"  - {problem}", file=sys.stderr)
        return EXIT_USAGE
    except UsageError as exc:
        print(f"uvac {args.command}: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except CLibError as exc:
        print(f"uvac {args.command}: {exc}", file=sys.stderr)
        return EXIT_FAIL


if __name__ == "__main__":
    sys.exit(main())
