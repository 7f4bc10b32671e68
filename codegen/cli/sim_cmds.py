"""`uvac simulate | mission | campaign | margins`: closed loops and experiments."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from codegen import spec as specmod
from codegen.cli.common import (VEHICLE_HELP, add_realism_options, floats, gen_dir_of,
                                realism_options)
from codegen.errors import UsageError
from codegen.verify.generation import ensure_generated


def cmd_simulate(args) -> int:
    from codegen.sim.plots import plot
    from codegen.sim.simulator import SCENARIOS, SimConfig, Simulator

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
                    initial_error=floats(args.initial_error, 6, "--initial-error"),
                    current=floats(args.current, 3, "--current"), **realism_options(args))
    gen_dir = gen_dir_of(args, spec)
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
    from codegen.sim.health import estimates_outside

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
    from codegen.sim.mission import run_mission

    spec = specmod.load_spec(args.vehicle)
    if spec.control is None:
        raise UsageError(f"{spec.name}: the spec has no [control] table, nothing to fly")
    gen_dir = gen_dir_of(args, spec)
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
    table, _ = run_mission(gen_dir, out_dir, progress, realism=realism_options(args))
    if tty:
        print(file=sys.stderr)
    print(table)
    print(f"wrote {out_dir}/mission_adaptive.csv, mission_non-adaptive.csv, mission.png, summary.md")
    return 0


def cmd_campaign(args) -> int:
    import time

    from codegen.sim.campaign import CampaignConfig, run_campaign, write_outputs

    spec = specmod.load_spec(args.vehicle)
    if spec.control is None:
        raise UsageError(f"{spec.name}: the spec has no [control] table, nothing to fly")
    if args.runs < 1:
        raise UsageError(f"--runs: must be >= 1 (got {args.runs})")
    if not 0 <= args.param_spread < 1:
        raise UsageError(f"--param-spread: must be in [0, 1) (got {args.param_spread})")
    realism = realism_options(args)
    cfg = CampaignConfig(runs=args.runs, param_spread=args.param_spread,
                         noise=tuple(floats(args.noise, 4, "--noise")), current=args.current,
                         duration=args.duration, seed=args.seed,
                         thrust_lag=realism.get("thrust_lag"), delay=realism["delay"])
    gen_dir = gen_dir_of(args, spec)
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
    from codegen.sim import margins as mg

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


def cmd_longrun(args) -> int:
    from codegen.export.pipeline import generate_variant
    from codegen.sim.longrun import long_run, report

    spec = specmod.load_spec(args.vehicle)
    if spec.control is None:
        raise UsageError(f"{spec.name}: the spec has no [control] table, nothing to fly")
    if not args.hours > 0:
        raise UsageError(f"--hours: must be > 0 (got {args.hours})")
    out = Path(args.out) if args.out else Path("out") / spec.name / "longrun"
    results = []
    for projection in (False, True):
        gen = generate_variant(spec.path, projection, out / "generated")

        def progress(t, total, p=projection):
            print(f"\r  {'projection' if p else 'pure law'}: {t:7.0f} / {total:.0f} s", end="",
                  file=sys.stderr, flush=True)

        results.append(long_run(gen, 3600.0 * args.hours, progress=progress))
        print(file=sys.stderr)
    text = report(spec.name, results)
    (out / "report.md").write_text(text)
    print(text)
    print(f"wrote {out / 'report.md'}")
    bad = [r for r in results if not r.commands_ok or (r.projection and r.min_margin < 0)]
    return 1 if bad else 0


def register(sub) -> None:
    from codegen.sim.simulator import SCENARIOS
    s = sub.add_parser("simulate", help="closed-loop simulation in Python around the generated C",
                       description="Closed-loop simulation: plant = generated forward dynamics "
                       "with the true parameters (RK4), controller = generated control and "
                       "adaptive laws. Scenarios: " + "; ".join(
                           f"{k}: {v.description}" for k, v in SCENARIOS.items()))
    s.add_argument("vehicle", nargs="?", default=specmod.DEFAULT_VEHICLE, metavar="VEHICLE", help=VEHICLE_HELP)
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
    add_realism_options(s)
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
    s.add_argument("vehicle", nargs="?", default=specmod.DEFAULT_VEHICLE, metavar="VEHICLE", help=VEHICLE_HELP)
    s.add_argument("--out", metavar="DIR", help="output folder (default out/<vehicle>)")
    s.add_argument("-o", "--output", metavar="DIR", help="generated folder (default generated/<vehicle>)")
    add_realism_options(s)
    s.set_defaults(run=cmd_mission)

    s = sub.add_parser("campaign", help="Monte-Carlo campaign of the C loop over sampled plants")
    s.add_argument("vehicle", nargs="?", default=specmod.DEFAULT_VEHICLE, metavar="VEHICLE", help=VEHICLE_HELP)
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
    add_realism_options(s, noise_default="campaign")
    s.add_argument("--out", metavar="DIR", help="output folder (default out/<vehicle>/campaign)")
    s.add_argument("-o", "--output", metavar="DIR", help="generated folder (default generated/<vehicle>)")
    s.set_defaults(run=cmd_campaign)

    s = sub.add_parser("margins", help="thrust-lag and delay limits of the non-adaptive, adaptive "
                       "and projected loops (bisection), table and plot")
    s.add_argument("vehicle", nargs="?", default=specmod.DEFAULT_VEHICLE, metavar="VEHICLE", help=VEHICLE_HELP)
    s.add_argument("--out", metavar="DIR", help="output folder (default out/<vehicle>)")
    s.set_defaults(run=cmd_margins)

    s = sub.add_parser("longrun", help="hours of noisy square runs, the pure adaptive law against "
                       "projection (estimate drift, margins to the bounds)")
    s.add_argument("vehicle", nargs="?", default=specmod.DEFAULT_VEHICLE, metavar="VEHICLE", help=VEHICLE_HELP)
    s.add_argument("--hours", type=float, default=1.0, help="length of each run (default 1)")
    s.add_argument("--out", metavar="DIR", help="output folder (default out/<vehicle>/longrun)")
    s.set_defaults(run=cmd_longrun)
