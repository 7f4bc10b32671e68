"""`uvac simulate | mission | campaign | margins | longrun`: closed loops and experiments."""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from codegen.cli.common import (add_gen, add_out, add_realism_options, add_strict, add_vehicle,
                                control_spec, finish, floats, gen_dir_of, output_dir,
                                output_file, realism_options, warn)
from codegen.errors import UsageError
from codegen.facts import DOF_NAMES
from codegen.verify.generation import ensure_generated


def _stderr(msg: str) -> None:
    print(msg, file=sys.stderr)


def _simulate_config(args):
    from codegen.sim.scenarios import SIM_SCENARIOS
    from codegen.sim.simulator import SimConfig

    if args.scenario not in SIM_SCENARIOS:
        raise UsageError(f"--scenario: {args.scenario!r} is not one of {', '.join(SIM_SCENARIOS)}")
    for option, value in (("--duration", args.duration), ("--plant-step", args.plant_step)):
        if not value > 0:
            raise UsageError(f"{option}: must be > 0 (got {value})")
    if args.control_period is not None and not args.control_period >= 0:
        raise UsageError(f"--control-period: must be >= 0 (got {args.control_period})")
    if args.control_period == 0 and args.engine == "c":
        raise UsageError("--engine c: the continuous law (--control-period 0) runs in python only")
    if not args.param_error >= 0:
        raise UsageError(f"--param-error: must be >= 0 (got {args.param_error})")
    return SimConfig(duration=args.duration, control_period=args.control_period,
                     plant_step=args.plant_step, adaptive=args.adaptive,
                     param_error=args.param_error,
                     initial_error=floats(args.initial_error, 6, "--initial-error"),
                     current=floats(args.current, 3, "--current"),
                     external=floats(args.external, 6, "--external"), **realism_options(args))


def cmd_simulate(args) -> int:
    from codegen.sim.health import run_health
    from codegen.sim.plots import plot_runs
    from codegen.sim.scenarios import SIM_SCENARIOS as SCENARIOS
    from codegen.sim.simulator import Simulator

    spec = control_spec(args.vehicle, "simulate")
    cfg = _simulate_config(args)
    csv_path = output_file(args.csv, "--csv", ".csv") if args.csv else None
    png_path = output_file(args.plot, "--plot", ".png") if args.plot else None
    gen_dir = gen_dir_of(args, spec)
    ensure_generated(spec, gen_dir, log=_stderr)
    sim = Simulator(gen_dir)

    def progress(t, total):
        print(f"\r  simulating {t:6.1f} / {total:.1f} s", end="", file=sys.stderr, flush=True)

    result = sim.run(SCENARIOS[args.scenario], cfg, args.engine,
                     progress if sys.stderr.isatty() else None)
    if sys.stderr.isatty():
        print(file=sys.stderr)
    total, _ = result.rms_error()
    last, per_dof_last = result.rms_error(max(0.0, args.duration - 30.0))
    print(f"{spec.name}, scenario {args.scenario}, {args.duration:g} s, engine "
          f"{args.engine or ('python' if cfg.control_period == 0 else 'c')}, "
          f"{'adaptive' if args.adaptive else 'non-adaptive'}, parameter error {args.param_error:g}")
    quaternion = (sim.control or {}).get("attitude") == "quaternion"
    print(f"RMS |e| whole run {total:.4g}, last 30 s {last:.4g}  (e = "
          + ("[p - p_r; 2 eps_e of q_r* q]" if quaternion else "eta - x_r")
          + ", m and rad; position in NED)")
    print("RMS per DOF, last 30 s: " + ", ".join(
        f"{d} {v:.3g}" for d, v in zip(("north", "east", "down", "roll", "pitch", "yaw"),
                                        per_dof_last)))
    print(f"V: start {result['V'][0]:.4g}, end {result['V'][-1]:.4g}; max |tau| "
          f"{np.abs(result.stacked('tau')).max():.4g} (N or N m)")
    warnings = warn(run_health(result, sim.control).warnings
                    + _uncontrolled_warnings(spec, SCENARIOS[args.scenario], args.duration))
    if csv_path:
        result.write_csv(csv_path)
        print(f"wrote {csv_path}")
    if png_path:
        plot_runs({"adaptive" if args.adaptive else "non-adaptive": result}, png_path,
                  f"{spec.name}: {args.scenario}, {args.duration:g} s, parameter error "
                  f"{args.param_error:g}{_plant_settings(args)}", sim.lib.manifest,
                  SCENARIOS[args.scenario].setpoint)
        print(f"wrote {png_path}")
    return finish(warnings, args.strict)


def _plant_settings(args) -> str:
    """The options that change the plant or the start, for the plot's title (runs that differ
    in them must not look alike)."""
    def given(value) -> bool:   # numbers, or comma lists whose defaults are all zero
        return value is not None and any(float(x) != 0 for x in str(value).split(","))

    parts = [label.format(getattr(args, key)) for key, label in
             (("thrust_lag", "thrust lag {} s"), ("rate_limit", "rate limit {} N/s"),
              ("deadband", "deadband {}"), ("noise", "noise {}"),
              ("current", "current {} m/s (NED)"),
              ("external", "external wrench {} (N in NED, N m in body axes)"),
              ("initial_error", "initial error {} (m, rad)"))
             if given(getattr(args, key, None))]
    if getattr(args, "delay", 0):
        parts.append(f"delay {args.delay} ticks")
    return "".join(f", {p}" for p in parts)


def _uncontrolled_warnings(spec, scenario, duration: float) -> list[str]:
    from codegen.sim.scenarios import moved_uncontrolled

    moved = moved_uncontrolled(scenario, spec.controlled_dofs, duration)
    if not moved:
        return []
    names = " and ".join(DOF_NAMES[d] for d in moved)
    return [f"scenario {scenario.name} moves the {names} set-point, which {spec.name} does not "
            f"control (controlled: {', '.join(DOF_NAMES[d] for d in spec.controlled_dofs)}): "
            "that error cannot shrink and still drives the adaptive law (docs/controller.md)"]


def _progress_printer():
    tty, shown = sys.stderr.isatty(), {}

    def progress(label, t, total):
        pct = int(100 * t / total) if total else 100
        if tty:
            print(f"\r  mission {label:<13} {pct:3d} %", end="", file=sys.stderr, flush=True)
        elif pct // 25 != shown.get(label, -1):
            shown[label] = pct // 25
            print(f"  mission {label}: {pct} %", file=sys.stderr, flush=True)

    return progress


def cmd_mission(args) -> int:
    from codegen.sim.mission import run_mission

    spec = control_spec(args.vehicle, "mission")
    out_dir = output_dir(args.out, "--out") if args.out else Path("out") / spec.name
    realism = realism_options(args)
    gen_dir = gen_dir_of(args, spec)
    ensure_generated(spec, gen_dir, log=_stderr)
    _stderr(f"running the {spec.name} mission in C (adaptive, then non-adaptive) ...")
    table, _, health = run_mission(gen_dir, out_dir, _progress_printer(), realism=realism)
    if sys.stderr.isatty():
        print(file=sys.stderr)
    print(table)
    print(f"wrote {out_dir}/mission_adaptive.csv, mission_non-adaptive.csv, mission.png, summary.md")
    return finish(warn(health), args.strict)


def cmd_campaign(args) -> int:
    from codegen.sim.campaign import CampaignConfig, run_campaign, write_outputs

    spec = control_spec(args.vehicle, "campaign")
    if args.runs < 1:
        raise UsageError(f"--runs: must be >= 1 (got {args.runs})")
    if not 0 <= args.param_spread < 1:
        raise UsageError(f"--param-spread: must be in [0, 1) (got {args.param_spread})")
    if not (args.current >= 0 and args.duration > 0):
        raise UsageError("--current must be >= 0 m/s and --duration > 0 s")
    if not args.ballast >= 0:
        raise UsageError(f"--ballast: must be >= 0 N (got {args.ballast})")
    if args.dask and args.workers:
        raise UsageError("--workers: the local process count has no effect with --dask")
    if args.workers is not None and args.workers < 1:
        raise UsageError(f"--workers: must be >= 1 (got {args.workers})")
    realism = realism_options(args)
    cfg = CampaignConfig(runs=args.runs, param_spread=args.param_spread,
                         noise=tuple(floats(args.noise, 4, "--noise")), current=args.current,
                         ballast=args.ballast, duration=args.duration, seed=args.seed,
                         thrust_lag=realism.get("thrust_lag"), delay=realism["delay"])
    out_dir = output_dir(args.out, "--out") if args.out else Path("out") / spec.name / "campaign"
    gen_dir = gen_dir_of(args, spec)
    ensure_generated(spec, gen_dir, log=_stderr)

    def progress(done, total):
        print(f"\r  {done}/{total} runs", end="", file=sys.stderr, flush=True)

    t0 = time.perf_counter()
    runs = run_campaign(gen_dir, cfg, args.dask, args.workers, progress)
    print(file=sys.stderr)
    text, unhealthy = write_outputs(runs, cfg, out_dir, spec.name)
    print(text)
    where = f"Dask at {args.dask}" if args.dask else f"{args.workers or 'all'} local cores"
    print(f"{len(runs)} runs in {time.perf_counter() - t0:.1f} s on {where}; wrote {out_dir}/runs.csv, "
          "summary.md, campaign.png")
    warnings = warn([f"{unhealthy} of {len(runs)} runs unhealthy (see summary.md, Health)"]
                    if unhealthy else [])
    return finish(warnings, args.strict)


def cmd_margins(args) -> int:
    from codegen.sim import margins as mg

    spec = control_spec(args.vehicle, "margins")
    out_dir = output_dir(args.out, "--out") if args.out else Path("out") / spec.name
    _stderr(f"bisecting the thrust-lag and delay margins of {spec.name} (3 loops) ...")
    out_dir.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as build:   # the loops' variants: nothing to keep
        results = mg.margins(spec.path, Path(build), progress=lambda loop: _stderr(f"  {loop}"))
    text = mg.report(spec.name, spec.control.period, results)
    (out_dir / "margins.md").write_text(text)
    mg.plot(results, out_dir / "margins.png", f"{spec.name}: stability margins (C loop, SIL plant)")
    print(text)
    print(f"wrote {out_dir / 'margins.md'}, {out_dir / 'margins.png'}")
    return 0


def cmd_longrun(args) -> int:
    from codegen.export.pipeline import generate_variant
    from codegen.sim.longrun import long_run, report

    spec = control_spec(args.vehicle, "longrun")
    if not args.hours > 0:
        raise UsageError(f"--hours: must be > 0 (got {args.hours})")
    out = output_dir(args.out, "--out") if args.out else Path("out") / spec.name / "longrun"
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


def _register_simulate(sub) -> None:
    from codegen.sim.scenarios import SIM_SCENARIOS as SCENARIOS

    s = sub.add_parser("simulate", help="closed-loop simulation: the C loop against the SIL plant "
                       "(default), or the oracle's tick in Python; CSV and PNG",
                       description="Closed-loop simulation: plant = generated forward dynamics "
                       "with the true parameters (RK4) and the thrusters' dynamics, controller = "
                       "the embedded C loop (engine c, default) or the independent oracle's tick "
                       "(engine python). Scenarios: " + "; ".join(
                           f"{k}: {v.description}" for k, v in SCENARIOS.items()))
    add_vehicle(s)
    s.add_argument("--scenario", default="square", metavar="NAME", help=f"{', '.join(SCENARIOS)} (default square)")
    s.add_argument("--duration", type=float, default=120.0, metavar="T", help="seconds (default 120)")
    s.add_argument("--adaptive", action=argparse.BooleanOptionalAction, default=True,
                   help="adapt the parameter estimates (default on)")
    s.add_argument("--param-error", type=float, default=0.0, metavar="FRACTION",
                   help="initial relative error of the adapted parameters (default 0)")
    s.add_argument("--initial-error", default="0,0,0,0,0,0", metavar="DX,DY,DZ,DPHI,DTHETA,DPSI",
                   help="vehicle pose minus reference at t = 0 [m, rad] (default zero)")
    s.add_argument("--control-period", type=float, default=None, metavar="SECONDS",
                   help="controller period (default: the spec's; 0 = continuous law, python engine)")
    s.add_argument("--plant-step", type=float, default=0.002, metavar="SECONDS", help="RK4 step (default 0.002)")
    s.add_argument("--current", default="0,0,0", metavar="VX,VY,VZ", help="ocean current in NED [m/s]")
    s.add_argument("--external", default="0,0,0,0,0,0", metavar="FN,FE,FD,MK,MM,MN",
                   help="constant external wrench on the plant (a tether, a ballast error): force "
                        "along north, east, down [N], moment about the body axes [N m]")
    s.add_argument("--engine", choices=("c", "python"), default=None,
                   help="c: the embedded loop and SIL plant in C (default); python: the oracle's "
                   "tick around the plant in Python (default for --control-period 0)")
    add_realism_options(s)
    s.add_argument("--rate-limit", type=float, metavar="N_PER_S",
                   help="largest |df/dt| of every thruster (default: the spec's; 0 none)")
    s.add_argument("--deadband", type=float, metavar="COMMAND",
                   help="|n| below which a thruster gives no thrust (default: the spec's)")
    s.add_argument("--csv", metavar="FILE", help="write the log as CSV (floats with 9 digits)")
    s.add_argument("--plot", metavar="FILE", help="write a PNG plot")
    add_gen(s)
    add_strict(s)
    s.set_defaults(run=cmd_simulate)


def register(sub) -> None:
    _register_simulate(sub)
    s = sub.add_parser("mission", help="the main job: a 120 s mission of the C loop, adaptive and "
                       "non-adaptive, with CSV, plot, summary table and run health")
    add_vehicle(s)
    add_out(s, "out/<vehicle>")
    add_gen(s)
    add_realism_options(s)
    add_strict(s)
    s.set_defaults(run=cmd_mission)

    s = sub.add_parser("campaign", help="Monte-Carlo campaign of the C loop over sampled plants")
    add_vehicle(s)
    s.add_argument("--runs", type=int, default=100, metavar="N", help="missions (default 100)")
    s.add_argument("--param-spread", type=float, default=0.3, metavar="X",
                   help="true parameters within +-X (relative, uniform) of nominal (default 0.3)")
    s.add_argument("--noise", default="0.02,0.005,0.02,0.005", metavar="POS,ANG,VEL,RATE",
                   help="measurement noise std [m, rad, m/s, rad/s] (default 0.02,0.005,0.02,0.005)")
    s.add_argument("--current", type=float, default=0.2, metavar="SPEED",
                   help="maximum current [m/s], random direction per run (default 0.2)")
    s.add_argument("--ballast", type=float, default=2.0, metavar="NEWTON",
                   help="largest ballast error: a constant extra down force, uniform in "
                        "+-NEWTON per run (default 2)")
    s.add_argument("--duration", type=float, default=120.0, metavar="T", help="mission length [s]")
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--workers", type=int, default=None, help="local processes (default: all cores)")
    s.add_argument("--dask", metavar="ADDRESS", help="submit to a Dask distributed scheduler instead")
    add_realism_options(s, noise=False)
    add_out(s, "out/<vehicle>/campaign")
    add_gen(s)
    add_strict(s)
    s.set_defaults(run=cmd_campaign)

    s = sub.add_parser("margins", help="thrust-lag and delay limits of the non-adaptive, adaptive "
                       "and projected loops (bisection), table and plot")
    add_vehicle(s)
    add_out(s, "out/<vehicle>")
    s.set_defaults(run=cmd_margins)

    s = sub.add_parser("longrun", help="hours of noisy square runs, the pure adaptive law against "
                       "projection (estimate drift, margins to the bounds)")
    add_vehicle(s)
    s.add_argument("--hours", type=float, default=1.0, help="length of each run (default 1)")
    add_out(s, "out/<vehicle>/longrun")
    s.set_defaults(run=cmd_longrun)
