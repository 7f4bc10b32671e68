"""`uvac`: the command line. Library code raises; only the command modules print, and main()
turns every UvacError into its exit status (the table of docs/cli.md, "Exit status")."""

from __future__ import annotations

import argparse
import sys

from codegen import spec as specmod
from codegen.cli import (build_cmds, compare_cmds, diff_cmds, fly_cmds, hil_cmds, identify_cmds,
                         sim_cmds, verify_cmds)
from codegen.errors import UvacError


def version() -> str:
    from importlib.metadata import PackageNotFoundError, version as dist_version

    import casadi
    try:
        own = dist_version("uvac")
    except PackageNotFoundError:
        own = "unknown"
    return f"uvac {own} (casadi {casadi.__version__}, python {sys.version.split()[0]})"


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors: the message and where to read more, no usage block."""

    def error(self, message):
        self.exit(2, f"{self.prog}: {message} (see {self.prog} --help)\n")


def parser() -> argparse.ArgumentParser:
    vehicles = ", ".join(specmod.shipped_vehicles())
    p = _Parser(
        prog="uvac", description="Optimal and adaptive underwater-vehicle control: vehicle spec -> "
        "CasADi model -> generated embedded C, verified against an independent oracle.",
        epilog=f"shipped vehicles: {vehicles}. Frames: NED / SNAME body axes; SI units.")
    p.add_argument("--version", action="version", version=version(),
                   help="the versions of uvac, casadi and python, then exit")
    p.add_argument("--debug", action="store_true",
                   help="on an internal error, print the traceback (for a bug report)")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for group in (build_cmds, verify_cmds, sim_cmds, fly_cmds, hil_cmds, diff_cmds, compare_cmds,
                  identify_cmds):
        group.register(sub)
    p.subcommands = sub.choices
    return p


def main(argv=None) -> int:
    p = parser()
    args, unknown = p.parse_known_args(argv)
    if unknown:     # the subcommand's error: it points to that command's help
        p.subcommands[args.command].error(f"unrecognized arguments: {' '.join(unknown)}")
    try:
        return args.run(args)
    except specmod.SpecError as exc:
        if len(exc.problems) == 1:
            print(f"uvac {args.command}: invalid vehicle spec: {exc.problems[0]}", file=sys.stderr)
        else:
            print(f"uvac {args.command}: invalid vehicle spec:", file=sys.stderr)
            for problem in exc.problems:
                print(f"  - {problem}", file=sys.stderr)
        return exc.exit_code
    except UvacError as exc:        # usage, build, C call, target: each knows its exit status
        print(f"uvac {args.command}: {exc}", file=sys.stderr)
        return exc.exit_code
    except OSError as exc:          # a file that could not be read or written, anywhere
        where = f": {exc.filename}" if exc.filename else ""
        print(f"uvac {args.command}: {exc.strerror or exc}{where}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"uvac {args.command}: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:        # not the user's input: a bug of uvac
        if args.debug:
            raise
        print(f"uvac {args.command}: internal error: {type(exc).__name__}: {exc} (a bug in uvac, "
              f"not in your input; please report it with the output of `uvac --debug "
              f"{args.command} ...` on the project's issue tracker, README.md)", file=sys.stderr)
        return 1
