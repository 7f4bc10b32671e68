"""`uvac diff OLD NEW`: the numerical comparison of two generated folders (or a folder and a
spec, generated on the fly) with a verdict for CI (codegen/verify/diff.py; docs/cli.md).

Exit status: 0 equivalent (within rounding), 3 changed, 4 incompatible (API or theta layout);
1 a build or C failure, 2 bad input, as for every command."""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

from codegen import spec as specmod
from codegen.cli.common import EXIT_CHANGED, EXIT_INCOMPATIBLE, EXIT_OK, require
from codegen.errors import UsageError


def _folder(text: str, label: str, tmp: Path) -> Path:
    """A copy in tmp of the generated folder given (its libraries are built there: a checkout
    compared in CI is left as it was), or the spec (name or .toml) generated into tmp."""
    from codegen.verify.diff import is_generated_folder

    path = Path(text)
    if path.is_dir():
        if not is_generated_folder(path):
            raise UsageError(f"{label}: {text} is a folder without a generated manifest.json "
                             "(give a generated folder, a shipped vehicle name or a spec .toml)")
        copy = tmp / label / path.name
        shutil.copytree(path, copy, ignore=shutil.ignore_patterns("build"))
        return copy
    from codegen.export.generate import render, write_files

    spec = specmod.load_spec(text)    # a SpecError names the field; unknown names exit 2
    out = tmp / label / spec.name
    write_files(render(spec), out)
    return out


def cmd_diff(args) -> int:
    from codegen.verify.diff import CHANGED, INCOMPATIBLE, compare

    require(args.samples >= 2, "--samples", "must be >= 2", args.samples)
    with tempfile.TemporaryDirectory(prefix="uvac-diff-") as tmp:
        old = _folder(args.old, "OLD", Path(tmp))
        new = _folder(args.new, "NEW", Path(tmp))
        report = compare(old, new, samples=args.samples, seed=args.seed,
                         precisions=(args.precision,) if args.precision else None,
                         old_label=args.old, new_label=args.new)
        print(report.table())
    return {INCOMPATIBLE: EXIT_INCOMPATIBLE, CHANGED: EXIT_CHANGED}.get(report.verdict, EXIT_OK)


def register(sub) -> None:
    s = sub.add_parser("diff", help="compare two generated folders (or a folder and a spec) "
                       "numerically; verdict equivalent / changed / incompatible",
                       description="Evaluate every common function of OLD and NEW in their "
                       "compiled libraries at shared inputs, compare manifests and theta layouts, "
                       "and give a verdict. Exit status 0 equivalent (within rounding), 3 changed, "
                       "4 incompatible (API or theta layout), 1 build failure, 2 bad input.")
    s.add_argument("old", metavar="OLD", help="generated folder, shipped vehicle name or spec .toml")
    s.add_argument("new", metavar="NEW", help="generated folder, shipped vehicle name or spec .toml")
    s.add_argument("--samples", type=int, default=64, help="shared input samples (default 64)")
    s.add_argument("--seed", type=int, default=0, help="seed of the samples (default 0)")
    s.add_argument("--precision", choices=("double", "float"), help="only this precision "
                   "(default: every precision both folders have)")
    s.set_defaults(run=cmd_diff)
