"""`uvac verify [--eigen] | report`: the verification ladder and the embedded targets."""

from __future__ import annotations

import sys
from pathlib import Path

from codegen import spec as specmod
from codegen.cli.common import EXIT_FAIL, VEHICLE_HELP, gen_dir_of
from codegen.errors import UsageError
from codegen.verify.generation import ensure_generated


def cmd_verify(args) -> int:
    from codegen.verify.functions import verify

    if args.eigen:
        return verify_eigen(args)
    spec = specmod.load_spec(args.vehicle)
    gen_dir = gen_dir_of(args, spec)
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
    from codegen.bindings import eigen
    from codegen.verify.eigen import report, verify_vehicle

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


def cmd_report(args) -> int:
    from codegen.verify import targets as tg
    from codegen.verify.target_check import check_section

    spec = specmod.load_spec(args.vehicle)
    if spec.control is None:
        raise UsageError(f"{spec.name}: the spec has no [control] table: no loop to measure")
    missing = tg.toolchain_missing()
    if missing:
        print(f"uvac report: cannot build for the targets: {missing}", file=sys.stderr)
        return EXIT_FAIL
    gen_dir = gen_dir_of(args, spec)
    ensure_generated(spec, gen_dir)
    out_dir = Path(args.out) if args.out else Path("out") / spec.name
    out_dir.mkdir(parents=True, exist_ok=True)
    print(f"building and running {spec.name} on {', '.join(tg.TARGETS)} (qemu) ...", file=sys.stderr)
    try:
        text = tg.report(gen_dir, gen_dir / "build" / "targets")
        lines, runs = check_section(gen_dir, gen_dir / "build" / "targets", tg.TARGETS)
    except tg.TargetError as exc:
        print(f"uvac report: {exc}", file=sys.stderr)
        return EXIT_FAIL
    text += "\n".join(lines) + "\n"
    (out_dir / "report.md").write_text(text)
    print(text)
    print(f"wrote {out_dir / 'report.md'}")
    if not all(r.ok for r in runs):
        print("FAILED: make check failed on a target (see the table)", file=sys.stderr)
        return EXIT_FAIL
    return 0


def register(sub) -> None:
    s = sub.add_parser("verify", help="generated C (double and float) vs the independent oracle")
    s.add_argument("vehicle", nargs="?", default=specmod.DEFAULT_VEHICLE, metavar="VEHICLE", help=VEHICLE_HELP)
    s.add_argument("-o", "--output", metavar="DIR", help="generated folder (default generated/<vehicle>)")
    s.add_argument("--samples", type=int, default=1000, metavar="N", help="random samples (default 1000)")
    s.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    s.add_argument("--eigen", action="store_true", help="instead: missions through the C loop, the "
                   "oracle and the Eigen harness in double, float and fixed point (markdown report)")
    s.add_argument("--all", action="store_true", help="with --eigen: every shipped vehicle")
    s.set_defaults(run=cmd_verify)

    s = sub.add_parser("report", help="footprint and cost on Cortex-M4F / Cortex-M7 (cross build, qemu)")
    s.add_argument("vehicle", nargs="?", default=specmod.DEFAULT_VEHICLE, metavar="VEHICLE", help=VEHICLE_HELP)
    s.add_argument("--out", metavar="DIR", help="output folder (default out/<vehicle>)")
    s.add_argument("-o", "--output", metavar="DIR", help="generated folder (default generated/<vehicle>)")
    s.set_defaults(run=cmd_report)
