"""`make check` of a generated folder, on the host or on the emulated Cortex-M cores: test/check.c
cross-compiled with the PIL start-up code and run under qemu (docs/selftest.md, "On the
targets").
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from codegen.errors import TargetError
from codegen.verify.targets import TARGET_DIR, Target, cross_build, run_qemu

# a check's name may hold spaces ("loop.F(n) [N]"): it ends where the first number begins
_LINE = re.compile(r"^(.*?\S)\s+([-+]?(?:\d[\d.]*(?:e[-+]?\d+)?|nan|inf))\s+(\S+)\s+(ok|FAIL)\b\s*(.*)$",
                   re.IGNORECASE)
_SUMMARY = re.compile(r"^(\d+) passed, (\d+) failed$", re.M)


@dataclass
class CheckRun:
    """The output of one run of the check program: {check: (error, bound, ok, detail)}."""

    precision: str
    returncode: int
    output: str
    rows: dict = field(default_factory=dict)
    passed: int = -1
    failed: int = -1

    @property
    def ok(self) -> bool:
        return self.returncode == 0 and self.failed == 0 and self.passed > 0

    @property
    def failures(self) -> list[str]:
        return [name for name, (_, _, ok, _) in self.rows.items() if not ok]


def parse_check_output(text: str) -> list[CheckRun]:
    """Split the output of `make check` (one or more precisions) into runs."""
    runs, current = [], None
    for line in text.splitlines():
        head = re.match(r"^\S+ (double|float): make check", line)
        if head:
            current = CheckRun(head.group(1), 0, "")
            runs.append(current)
            continue
        if current is None:
            continue
        current.output += line + "\n"
        m = _LINE.match(line)
        if m and m.group(1) != "check":
            current.rows[m.group(1)] = (float(m.group(2)), float(m.group(3)), m.group(4) == "ok",
                                        m.group(5))
        s = _SUMMARY.match(line)
        if s:
            current.passed, current.failed = int(s.group(1)), int(s.group(2))
    return runs


def worst_check(run: CheckRun) -> str:
    """The run's check nearest its bound, as "name: error / bound"."""
    name, (error, bound, _, _) = max(run.rows.items(),
                                     key=lambda kv: kv[1][0] / kv[1][1] if kv[1][1] else 0.0)
    return f"{name}: {error:.3g} / {bound:.0e}"


def build_check_target(gen_dir: Path, target: Target, build_dir: Path) -> Path:
    """Cross-compile test/check.c with the folder's sources of the target's precision."""
    gen_dir, build_dir = Path(gen_dir).resolve(), Path(build_dir).resolve()
    build_dir.mkdir(parents=True, exist_ok=True)
    precision = gen_dir / target.precision
    sources = sorted(precision.glob("*.c")) + sorted((gen_dir / "runtime").glob("*.c")) + \
        [gen_dir / "test" / "check.c", TARGET_DIR / "startup.c"]
    return cross_build(target, sources, [precision, gen_dir / "runtime", gen_dir / "test"],
                       build_dir / "check.elf", f"{target.name} link of the check program")


def check_on_target(gen_dir: Path, target: Target, build_dir: Path) -> CheckRun:
    """Build and run `make check`'s program on the emulated core; the parsed run."""
    rc, out = run_qemu(build_check_target(gen_dir, target, build_dir), target)
    runs = parse_check_output(out)
    if len(runs) != 1 or runs[0].passed < 0:
        raise TargetError(f"{target.name}: the check program did not finish (exit {rc}):\n{out[-2000:]}")
    run = runs[0]
    run.returncode = rc
    return run


def check_section(gen_dir: Path, build_root: Path, targets: dict) -> tuple[list[str], list[CheckRun]]:
    """The markdown section of `uvac report` on `make check` run on each emulated core: one row
    per target (checks passed and failed, the worst error relative to its bound), and the runs."""
    lines = ["", "## `make check` on the targets", "",
             "The folder's own self-test (test/check.c replaying the oracle's reference vectors of "
             "test/vectors.h) cross-compiled with the PIL start-up code and run on the emulated "
             "core; output over semihosting.", "",
             "| target | precision | passed | failed | worst check (error / bound) |",
             "| --- | --- | --- | --- | --- |"]
    runs = []
    for name, target in targets.items():
        run = check_on_target(gen_dir, target, Path(build_root) / name / "check")
        runs.append(run)
        lines.append(f"| {name} | {run.precision} | {run.passed} | {run.failed}"
                     f"{' (' + ', '.join(run.failures) + ')' if run.failures else ''} | "
                     f"{worst_check(run)} |")
    return lines, runs
