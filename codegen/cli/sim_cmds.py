"""`uvac simulate | mission | campaign | margins | longrun`: closed loops and experiments."""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from codegen.cli.common import (add_gen, add_out, add_output_file, add_realism_options, add_strict,
                                command, control_spec, failure_option, finish, floats, generated,
                                out_dir_of, realism_options, require, say, status, warn,
                                write_report)
from codegen.errors import UsageError
from codegen.facts import DOF_NAMES


def _add_allocation_option(s) -> None:
    s.add_argument("--allocation", choices=("spec", "both"), default="spec",
                   help="spec: the spec's [allocation] method (default); both: scale and "
                        "constrained side by side (the other method's twin is generated under "
                        "<out>/variants)")


def _thruster_names(spec) -> list[str]:
    return [t.name for t in spec.thrusters]


def _simulate_config(args, spec):
    from codegen.sim.scenarios import SIM_SCENARIOS
    from codegen.sim.simulator import SimConfig

    if args.scenario not in SIM_SCENARIOS:
        raise UsageError(f"--scenario: {args.scenario!r} is not one of {', '.join(SIM_SCENARIOS)}")
    require(args.duration > 0, "--duration", "must be > 0", args.duration)
    require(args.plant_step > 0, "--plant-step", "must be > 0", args.plant_step)
    require(args.control_period is None or args.control_period >= 0, "--control-period",
            "must be >= 0", args.control_period)
    if args.control_period == 0 and args.engine == "c":
        raise UsageError("--engine c: the continuous law (--control-period 0) runs in python only")
    require(args.param_error >= 0, "--param-error", "must be >= 0", args.param_error)
    return SimConfig(duration=args.duration, control_period=args.control_period,
                     plant_step=args.plant_step, adaptive=args.adaptive,
                     param_error=args.param_error,
                     initial_error=floats(args.initial_error, 6, "--initial-error"),
                     current=floats(args.current, 3, "--current"),
                     external=floats(args.external, 6, "--external"),
                     failure=failure_option(args.fail, _thruster_names(spec), args.fail_silent,
                                            args.duration),
                     **realism_options(args))


def cmd_simulate(args) -> int:
    from codegen.sim.health import run_health
    from codegen.sim.plots import ERROR_NAMES, plot_runs
    from codegen.sim.scenarios import SIM_SCENARIOS as SCENARIOS
    from codegen.sim.simulator import Simulator

    spec = control_spec(args.vehicle, "simulate")
    cfg = _simulate_config(args, spec)
    csv_path, png_path = args.csv, args.plot   # checked as they were parsed
    sim = Simulator(generated(args, spec))
    if args.plant:
        cfg.plant_theta = _plant_theta(args.plant, sim)
    progress = lambda t, total: status(f"  simulating {t:6.1f} / {total:.1f} s")  # noqa: E731
    result = sim.run(SCENARIOS[args.scenario], cfg, args.engine,
                     progress if sys.stderr.isatty() else None)
    if sys.stderr.isatty():
        print(file=sys.stderr)
    total, _ = result.rms_error()
    tail = min(30.0, args.duration)          # the last 30 s, or the whole of a shorter run
    last, per_dof_last = result.rms_error(args.duration - tail)
    print(f"{spec.name}, scenario {args.scenario}, {args.duration:g} s, engine "
          f"{args.engine or ('python' if cfg.control_period == 0 else 'c')}, "
          f"{'adaptive' if args.adaptive else 'non-adaptive'}, parameter error {args.param_error:g}")
    quaternion = (sim.control or {}).get("attitude") == "quaternion"
    print(f"RMS |e| whole run {total:.4g}, last {tail:g} s {last:.4g}  (e = "
          + ("[p - p_r; 2 eps_e of q_r* q]" if quaternion else "eta - x_r")
          + ", m and rad; position in NED)")
    print(f"RMS per DOF, last {tail:g} s: " + ", ".join(
        f"{d} {v:.3g}" for d, v in zip(ERROR_NAMES, per_dof_last)))
    print(f"V: start {result['V'][0]:.4g}, end {result['V'][-1]:.4g}; max |tau| "
          f"{np.abs(result.stacked('tau')).max():.4g} (N or N m)")
    health = run_health(result, sim.control)
    for line in health.failure_lines():
        print(f"failed thrusters: {line}")
    warnings = warn(health.warnings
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


def _plant_theta(name, sim) -> np.ndarray:
    """theta of the spec ``--plant`` names, which must have the folder's layout of theta."""
    from codegen import spec as specmod
    from codegen.model.parameters import theta_layout

    layout = theta_layout(specmod.load_spec(name))
    names = [p["name"] for p in sim.lib.manifest["theta"]]
    if layout.names != names:
        raise UsageError(f"--plant: {name} has another parameter layout than the folder's (theta "
                         f"{len(layout.names)} entries against {len(names)}: linear damping "
                         "diagonal in one, a matrix in the other)")
    return layout.nominal


def _plant_settings(args) -> str:
    """The options that change the plant or the start, for the plot's title (runs that differ
    in them must not look alike): the realism options as the mission's title words them, then
    the comma lists whose defaults are all zero."""
    from codegen.sim.mission import describe_realism

    parts = [label.format(getattr(args, key)) for key, label in
             (("current", "current {} m/s (NED)"),
              ("external", "external wrench {} (N in NED, N m in body axes)"),
              ("initial_error", "initial error {} (m, rad)"))
             if any(float(x) != 0 for x in getattr(args, key).split(","))]
    if getattr(args, "plant", None):
        parts.append(f"plant {args.plant}")
    return describe_realism(realism_options(args)) + "".join(f", {p}" for p in parts)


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
            status(f"  mission {label:<13} {pct:3d} %")
        elif pct // 25 != shown.get(label, -1):
            shown[label] = pct // 25
            say(f"  mission {label}: {pct} %")

    return progress


def cmd_mission(args) -> int:
    from codegen.sim.mission import MISSION, run_mission

    spec = control_spec(args.vehicle, "mission")
    out_dir = out_dir_of(args, spec)
    realism = realism_options(args)
    failure = failure_option(args.fail, _thruster_names(spec), args.fail_silent,
                             MISSION["duration"])
    if failure:
        realism["failure"] = failure
    gen_dir = generated(args, spec)
    allocations = None
    if args.allocation == "both":
        from codegen.export.pipeline import generate_allocation_variant

        other = "constrained" if spec.allocation_method == "scale" else "scale"
        say(f"generating the {other} twin of {spec.name} under {out_dir / 'variants'} ...")
        twin = generate_allocation_variant(spec.path, other, out_dir / "variants")
        allocations = {spec.allocation_method: gen_dir, other: twin}
        allocations = {m: allocations[m] for m in ("scale", "constrained")}
    say(f"running the {spec.name} mission in C (adaptive, then non-adaptive"
        + (", scale and constrained" if allocations else "") + ") ...")
    table, results, health = run_mission(gen_dir, out_dir, _progress_printer(), realism=realism,
                                         allocations=allocations)
    if sys.stderr.isatty():
        print(file=sys.stderr)
    print(table)
    csvs = ", ".join(f"mission_{label.replace(', ', '_')}.csv" for label in results)
    print(f"wrote {out_dir}/{csvs}, mission.png, summary.md")
    return finish(warn(health), args.strict)


def cmd_campaign(args) -> int:
    from codegen.sim.campaign import CampaignConfig, run_campaign, write_outputs

    spec = control_spec(args.vehicle, "campaign")
    require(args.runs >= 1, "--runs", "must be >= 1", args.runs)
    require(0 <= args.param_spread < 1, "--param-spread", "must be in [0, 1)", args.param_spread)
    if not (args.current >= 0 and args.duration > 0):
        raise UsageError("--current must be >= 0 m/s and --duration > 0 s")
    require(args.ballast >= 0, "--ballast", "must be >= 0 N", args.ballast)
    if args.dask and args.workers:
        raise UsageError("--workers: the local process count has no effect with --dask")
    require(args.workers is None or args.workers >= 1, "--workers", "must be >= 1", args.workers)
    require(0 <= args.fail_rate <= 1, "--fail-rate", "must be in [0, 1]", args.fail_rate)
    realism = realism_options(args)
    cfg = CampaignConfig(runs=args.runs, param_spread=args.param_spread,
                         noise=tuple(floats(args.noise, 4, "--noise")), current=args.current,
                         ballast=args.ballast, duration=args.duration, seed=args.seed,
                         thrust_lag=realism.get("thrust_lag"), delay=realism["delay"],
                         fail_rate=args.fail_rate)
    out_dir = out_dir_of(args, spec, "campaign")
    gen_dir = generated(args, spec)
    t0 = time.perf_counter()
    runs = run_campaign(gen_dir, cfg, args.dask, args.workers,
                        lambda done, total: status(f"  {done}/{total} runs"))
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
    out_dir = out_dir_of(args, spec)
    say(f"bisecting the thrust-lag and delay margins of {spec.name} (3 loops) ...")
    out_dir.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as build:   # the loops' variants: nothing to keep
        results = mg.margins(spec.path, Path(build), progress=lambda loop: say(f"  {loop}"))
    mg.plot(results, out_dir / "margins.png", f"{spec.name}: stability margins (C loop, SIL plant)")
    write_report(out_dir, "margins.md", mg.report(spec.name, spec.control.period, results),
                 f", {out_dir / 'margins.png'}")
    return 0


def cmd_longrun(args) -> int:
    from codegen.export.pipeline import generate_variant
    from codegen.sim.longrun import long_run, report

    spec = control_spec(args.vehicle, "longrun")
    require(args.hours > 0, "--hours", "must be > 0", args.hours)
    out = out_dir_of(args, spec, "longrun")
    results = []
    for projection in (False, True):
        gen = generate_variant(spec.path, projection, out / "generated")
        label = "projection" if projection else "pure law"
        results.append(long_run(gen, 3600.0 * args.hours, progress=lambda t, total: status(
            f"  {label}: {t:7.0f} / {total:.0f} s")))
        print(file=sys.stderr)
    write_report(out, "report.md", report(spec.name, results))
    bad = [r for r in results if not r.commands_ok or (r.projection and r.min_margin < 0)]
    return 1 if bad else 0


def register(sub) -> None:
    from codegen.sim.scenarios import SIM_SCENARIOS as SCENARIOS

    s = command(sub, "simulate", cmd_simulate, help="closed-loop simulation: the C loop against "
                "the SIL plant (default), or the oracle's tick in Python; CSV and PNG",
                description="Closed-loop simulation: plant = generated forward dynamics "
                "with the true parameters (RK4) and the thrusters' dynamics, controller = "
                "the embedded C loop (engine c, default) or the independent oracle's tick "
                "(engine python). Scenarios: " + "; ".join(
                    f"{k}: {v.description}" for k, v in SCENARIOS.items()))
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
    s.add_argument("--plant", metavar="SPEC", help="the plant's rigid body, hydrodynamics and "
                   "restoring from another spec of the same layout (default: the vehicle's own)")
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
    add_output_file(s, "--csv", ".csv", "write the log as CSV (floats with 9 digits)")
    add_output_file(s, "--plot", ".png", "write a PNG plot")
    add_gen(s)
    add_strict(s)

    s = command(sub, "mission", cmd_mission, help="the main job: a 120 s mission of the C loop, "
                "adaptive and non-adaptive, with CSV, plot, summary table and run health")
    add_out(s, "out/<vehicle>")
    add_gen(s)
    add_realism_options(s)
    _add_allocation_option(s)
    add_strict(s)

    s = command(sub, "campaign", cmd_campaign,
                help="Monte-Carlo campaign of the C loop over sampled plants")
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
    s.add_argument("--fail-rate", type=float, default=0.0, metavar="P",
                   help="probability that a run loses one thruster, drawn at random, at a random "
                        "time in the middle half of the mission, for good (default 0)")
    add_realism_options(s, noise=False, fail=False)
    add_out(s, "out/<vehicle>/campaign")
    add_gen(s)
    add_strict(s)

    s = command(sub, "margins", cmd_margins, help="thrust-lag and delay limits of the "
                "non-adaptive, adaptive and projected loops (bisection), table and plot")
    add_out(s, "out/<vehicle>")

    s = command(sub, "longrun", cmd_longrun, help="hours of noisy square runs, the pure adaptive "
                "law against projection (estimate drift, margins to the bounds)")
    s.add_argument("--hours", type=float, default=1.0, help="length of each run (default 1)")
    add_out(s, "out/<vehicle>/longrun")
