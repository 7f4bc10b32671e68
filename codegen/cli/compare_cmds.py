"""`uvac compare`: the paper's law against ArduSub's cascade PID, Fossen's nonlinear PID and
uuv_simulator's sliding mode on the same missions (docs/compare.md)."""

from __future__ import annotations

import time

from codegen.cli.common import (add_gen, add_out, add_realism_options, command, control_spec,
                                floats, generated, out_dir_of, realism_options, require, say)
from codegen.errors import UsageError


def cmd_compare(args) -> int:
    spec = control_spec(args.vehicle, "compare")
    require(args.campaign is None or args.campaign >= 1, "--campaign", "must be >= 1 runs per law",
            args.campaign)
    require(0 < args.duration_scale <= 1, "--duration-scale", "must be in (0, 1]",
            args.duration_scale)
    require(0 <= args.param_spread < 1, "--param-spread", "must be in [0, 1)", args.param_spread)
    out_dir = out_dir_of(args, spec, "compare")
    gen_dir = generated(args, spec)
    out_dir.mkdir(parents=True, exist_ok=True)
    if args.tune:
        return _tune(args, spec, gen_dir, out_dir)
    from codegen.sim import compare as cmp

    c = cmp.contenders(spec, gen_dir, out_dir)
    note = ("" if c.source == spec.name else
            f"tuned gains of {c.source} (normalised by this vehicle's model)" if c.source else
            "untuned: the published default gains")
    if note:
        say(f"{spec.name}: no frozen gains of its own; using the {note}")
    t0 = time.perf_counter()
    results = cmp.run_matrix(c, args.duration_scale, realism_options(args),
                             progress=lambda run, cond, law: say(f"  {run}, {cond}: {law}"))
    text = (cmp.table(results, spec.name, args.duration_scale) + _plant_text(spec, args)
            + _gains_text(c) + (f"\nGains: {note}.\n" if note else ""))
    cmp.plot(results, out_dir / "compare.png", f"{spec.name}: the laws on the same missions")
    if args.campaign:
        from codegen.sim.campaign import CampaignConfig

        cfg = CampaignConfig(runs=args.campaign, param_spread=args.param_spread,
                             noise=tuple(floats(args.campaign_noise, 4, "--campaign-noise")),
                             current=args.current, duration=120.0 * args.duration_scale,
                             seed=args.seed)
        metrics = cmp.run_campaign(c, cfg, args.dask, args.workers,
                                   progress=lambda law, n, total: say(f"  campaign {law}: {n}/{total}"))
        text += "\n" + cmp.campaign_table(metrics, cfg, spec.name)
        cmp.campaign_plot(metrics, out_dir / "compare_campaign.png",
                          f"{spec.name}: {args.campaign} sampled plants per law")
    (out_dir / "compare.md").write_text(text)
    print(text)
    print(f"{time.perf_counter() - t0:.0f} s; wrote {out_dir}/compare.md, compare.png"
          + (", compare_campaign.png" if args.campaign else ""))
    return 0


def _plant_text(spec, args) -> str:
    """The plant every law flew: the spec's thrusters (or the realism options)."""
    lags = sorted({t.model.time_constant for t in spec.thrusters})
    lag = (f"{args.thrust_lag:g} s (--thrust-lag)" if args.thrust_lag is not None else
           " / ".join(f"{x:g}" for x in lags) + " s (the spec's time_constant)")
    return (f"Plant: {spec.name}'s true parameters and thrusters, thrust lag {lag}, measurement "
            f"delay {args.delay} tick(s).\n\n")


def _gains_text(c) -> str:
    lines = ["Gains (frozen by `uvac compare --tune`, codegen/sim/tuned_gains.json):", ""]
    def text(v) -> str:
        return f"[{', '.join(f'{x:.4g}' for x in v)}]" if isinstance(v, list) else f"{v:.4g}"

    for law, gains in c.gains.items():
        own = " (the spec's [control] weights)" if law == "paper" and c.paper_dir == c.gen_dir else ""
        lines.append(f"- {law}{own}: " + ", ".join(f"{k} = {text(v)}" for k, v in gains.items()))
    return "\n".join(lines) + "\n"


def _tune(args, spec, gen_dir, out_dir) -> int:
    from codegen.sim import tuning

    laws = args.laws.split(",") if args.laws else ["paper", "ardusub", "fossen", "smc"]
    from codegen.sim.baselines import BASELINES
    unknown = [law for law in laws if law != "paper" and law not in BASELINES]
    if unknown:
        raise UsageError(f"--laws: unknown {unknown} (have paper, {', '.join(BASELINES)})")
    command = f"uvac compare {spec.name} --tune" + (f" --evals {args.evals}" if args.evals != tuning.MAX_EVALS else "")
    for law in laws:
        t0 = time.perf_counter()
        say(f"tuning {law} ({args.evals} evaluations) ...")
        e = tuning.tune(law, spec.path, gen_dir, out_dir / "tune", args.evals,
                        progress=lambda n, best: say(f"  {law}: {n} evaluations, best cost {best:.4g}"))
        tuning.write_tuned(spec.name, {law: e}, command)
        print(f"{law}: cost {e['cost']:.4g}, gains "
              + ", ".join(f"{k} = {v:.4g}" for k, v in e["gains"].items())
              + f", crossover {e['bandwidth']} rad/s ({time.perf_counter() - t0:.0f} s)", flush=True)
    print(f"wrote {tuning.TUNED_FILE}")
    return 0


def register(sub) -> None:
    from codegen.sim.tuning import MAX_EVALS

    s = command(sub, "compare", cmd_compare, help="the paper's law against ArduSub's PID, Fossen's "
                "nonlinear PID and sliding mode on the same missions: table, plots, campaign")
    add_out(s, "out/<vehicle>/compare")
    add_gen(s)
    s.add_argument("--duration-scale", type=float, default=1.0, metavar="F",
                   help="shorten every run to F times its length (0 < F <= 1; default 1)")
    add_realism_options(s, fail=False)
    s.add_argument("--campaign", type=int, metavar="N", help="also N sampled plants per law (percentiles)")
    s.add_argument("--param-spread", type=float, default=0.3, metavar="X",
                   help="campaign: true parameters within +-X of nominal (default 0.3)")
    s.add_argument("--current", type=float, default=0.2, metavar="SPEED",
                   help="campaign: maximum current [m/s], random direction (default 0.2)")
    s.add_argument("--campaign-noise", default="0.02,0.005,0.02,0.005", metavar="POS,ANG,VEL,RATE",
                   help="campaign: measurement noise std (default 0.02,0.005,0.02,0.005)")
    s.add_argument("--seed", type=int, default=0, help="campaign sampling seed (default 0)")
    s.add_argument("--workers", type=int, help="campaign: local processes (default: all cores)")
    s.add_argument("--dask", metavar="ADDRESS", help="campaign: a Dask distributed scheduler instead")
    s.add_argument("--tune", action="store_true",
                   help="run the tuning procedure instead and freeze the gains (minutes; make tune)")
    s.add_argument("--laws", metavar="A,B", help="--tune: only these laws (paper, ardusub, fossen, smc)")
    s.add_argument("--evals", type=int, default=MAX_EVALS, metavar="N",
                   help=f"--tune: cost evaluations per law (default {MAX_EVALS})")
