"""`uvac`: the command line. Library code raises; only the command modules print, and main()
turns every UvacError into its exit status (0 success, 1 a check, build or C call failed,
2 bad input: spec or arguments)."""

from __future__ import annotations

import argparse
import sys

from codegen import spec as specmod
from codegen.cli import build_cmds, compare_cmds, sim_cmds, verify_cmds
from codegen.errors import UvacError


def parser() -> argparse.ArgumentParser:
    vehicles = ", ".join(specmod.shipped_vehicles())
    p = argparse.ArgumentParser(
        prog="uvac", description="Optimal and adaptive underwater-vehicle control: vehicle spec -> "
        "CasADi model -> generated embedded C, verified against an independent oracle.",
        epilog=f"shipped vehicles: {vehicles}. Frames: NED / SNAME body axes; SI units.")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for group in (build_cmds, verify_cmds, sim_cmds, compare_cmds):
        group.register(sub)
    return p


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    try:
        return args.run(args)
    except specmod.SpecError as exc:
        print(f"uvac {args.command}: invalid vehicle spec:", file=sys.stderr)
        for problem in exc.problems:
            print(f"  - {problem}", file=sys.stderr)
        return exc.exit_code
    except UvacError as exc:        # usage, build, C call, target: each knows its exit status
        print(f"uvac {args.command}: {exc}", file=sys.stderr)
        return exc.exit_code


if __name__ == "__main__":
    sys.exit(main())
