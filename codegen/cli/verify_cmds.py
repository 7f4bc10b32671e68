"""`uvac verify [--eigen] | report`: the verification ladder and the embedded targets."""

from __future__ import annotations

import sys
from pathlib import Path

from codegen import spec as specmod
from codegen.cli.common import (EXIT_FAIL, add_gen, add_out, command, control_spec, gen_dir_of,
                                generated, out_dir_of, output_dir, say, status, write_report)
from codegen.bindings.clib import PendingBuild
from codegen.errors import UsageError
from codegen.export.casadi_backend import PRECISIONS
from codegen.verify.generation import ensure_generated


def cmd_verify(args) -> int:
    from codegen.verify.functions import verify

    if args.eigen:
        return verify_eigen(args)
    if args.all:
        raise UsageError("--all: only with --eigen (the function comparison verifies one vehicle)")
    if args.out:
        raise UsageError("--out: only with --eigen (the function comparison writes no file)")
    samples = 1000 if args.samples is None else args.samples
    if samples < 1:
        raise UsageError(f"--samples: must be >= 1 (got {samples}): a verification that compares "
                         "nothing proves nothing")
    spec = specmod.load_spec(args.vehicle)
    gen_dir = gen_dir_of(args, spec)
    progress = lambda done, total: status(f"  {done}/{total} samples")  # noqa: E731
    # the compilers start as soon as the code is on disk and run while the oracle computes
    # the reference vectors (in a forked process) and its cases: neither needs the C
    building = []   # started by a generation; else verify() starts the build itself
    vectors = ensure_generated(spec, gen_dir, log=say,
                               on_code=lambda: building.append(PendingBuild(gen_dir, PRECISIONS)))
    try:
        report = verify(gen_dir, samples=samples, seed=args.seed,
                        progress=progress if sys.stderr.isatty() else None,
                        spec_path=spec.path,   # the oracle reads the spec file itself
                        building=building[0] if building else None)
    finally:
        if vectors is not None:
            vectors()   # the folder's own vectors, computed meanwhile
    if sys.stderr.isatty():
        print(file=sys.stderr)
    print(f"vehicle {spec.name} ({gen_dir})")
    print(report.table())
    if not report.ok:
        say(f"FAILED: {len(report.spec_failures)} spec-level check(s) and "
            f"{len(report.failures)} output(s) above their bound")
        return EXIT_FAIL
    print(f"verification passed ({report.samples} samples)")
    return 0


def verify_eigen(args) -> int:
    from codegen.bindings import eigen
    from codegen.verify.eigen import report, verify_vehicle

    if args.samples is not None:
        raise UsageError("--samples: has no effect with --eigen (it replays whole missions)")
    if args.all and args.gen:
        raise UsageError("--gen: names one generated folder, not one per vehicle (--all)")
    out = args.out or output_dir(Path("out") if args.all else Path("out", specmod.load_spec(
        args.vehicle).name))
    ok, why = eigen.available()
    if not ok:
        say(f"uvac verify --eigen: {why}")
        return EXIT_FAIL
    names = specmod.shipped_vehicles() if args.all else [args.vehicle]
    results = []
    for name in names:
        spec = specmod.load_spec(name)
        gen_dir = generated(args, spec)
        say(f"verifying {spec.name} with the Eigen harness ...")
        results.append(verify_vehicle(gen_dir))
    write_report(out, "eigen-report.md", report(results))
    if not all(r.ok for r in results):
        say("FAILED: a bound is violated (see the table)")
        return EXIT_FAIL
    return 0


def cmd_report(args) -> int:
    from codegen.verify import target_report, targets as tg
    from codegen.verify.companion import companion_missing, companion_section
    from codegen.verify.target_check import check_section

    spec = control_spec(args.vehicle, "report")
    out_dir = out_dir_of(args, spec)
    missing = tg.toolchain_missing()
    if missing:     # a TargetError, like a failed build or run: main() prints it, exit 1
        raise tg.TargetError(f"cannot build for the targets: {missing}")
    gen_dir = generated(args, spec)
    say(f"building and running {spec.name} on {', '.join(tg.TARGETS)} (qemu) ...")
    text = target_report.report(gen_dir, gen_dir / "build" / "targets")
    lines, runs = check_section(gen_dir, gen_dir / "build" / "targets", tg.TARGETS)
    if companion_missing():
        say(f"skipping the aarch64 companion build: {companion_missing()}")
    more, companion_runs = companion_section(gen_dir, gen_dir / "build" / "targets")
    write_report(out_dir, "report.md", text + "\n".join(lines + more) + "\n")
    if not all(r.ok for r in runs + companion_runs):
        say("FAILED: make check failed on a target (see the table)")
        return EXIT_FAIL
    return 0


def register(sub) -> None:
    s = command(sub, "verify", cmd_verify, help="generated C (double and float) vs the independent "
                "oracle; with --eigen the C loop vs the oracle vs the Eigen harness")
    add_gen(s)
    s.add_argument("--samples", type=int, default=None, metavar="N",
                   help="random samples, >= 1 (default 1000)")
    s.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    s.add_argument("--eigen", action="store_true", help="instead: missions through the C loop, the "
                   "oracle and the Eigen harness in double, float and fixed point (markdown report)")
    s.add_argument("--all", action="store_true", help="with --eigen: every shipped vehicle")
    add_out(s, "with --eigen: out/<vehicle>, with --all out; eigen-report.md")

    s = command(sub, "report", cmd_report,
                help="footprint and cost on Cortex-M4F / Cortex-M7 (cross build, qemu)")
    add_gen(s)
    add_out(s, "out/<vehicle>")
