"""`uvac diff OLD NEW`: what a regeneration changes, numerically, with a verdict for CI
(docs/selftest.md, "uvac diff": the inputs, even and odd samples, the rounding bound and the
verdicts). The manifests: :mod:`codegen.verify.manifest_diff`.
"""

from __future__ import annotations

import json
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from codegen.bindings.clib import Library, read_manifest
from codegen.export.generate import render, write_files
from codegen.verify.functions import ErrorStat, bound
from codegen.verify.samples import controller_samples, sample_pairs
from codegen.verify.manifest_diff import manifest_changes, signature

PARAMETER_INPUTS = ("theta", "theta_hat", "theta_b")
EQUIVALENT, CHANGED, INCOMPATIBLE = "equivalent", "changed", "incompatible"


@dataclass
class OutputDiff(ErrorStat):
    """The worst difference of NEW's output from OLD's, as rung 1 measures the C's from the
    oracle's (add(new, old); a NaN is the worst difference)."""
    function: str = ""
    output: str = ""
    precision: str = ""

    @property
    def bound(self) -> float:
        return bound(self.precision, self.function)

    @property
    def changed(self) -> bool:
        return not self.max_rel <= self.bound


@dataclass
class DiffReport:
    old: str
    new: str
    samples: int
    precisions: list
    outputs: list = field(default_factory=list)          # OutputDiff
    added: list = field(default_factory=list)            # functions only NEW generates
    removed: list = field(default_factory=list)          # functions only OLD generates
    signature_changed: list = field(default_factory=list)
    incompatible: list = field(default_factory=list)     # reasons
    changes: list = field(default_factory=list)          # manifest numbers and settings
    notes: list = field(default_factory=list)

    @property
    def changed_functions(self) -> list[str]:
        return list(dict.fromkeys(o.function for o in self.outputs if o.changed))

    @property
    def verdict(self) -> str:
        if self.incompatible:
            return INCOMPATIBLE
        if self.changed_functions or self.added or self.changes:
            return CHANGED
        return EQUIVALENT

    def summary(self) -> str:
        """One line: the verdict and what it rests on."""
        if self.verdict == INCOMPATIBLE:
            return f"{INCOMPATIBLE}: " + "; ".join(self.incompatible)
        if self.verdict == CHANGED:
            parts = []
            for fn in self.changed_functions:
                worst = max((o for o in self.outputs if o.function == fn and o.changed),
                            key=lambda o: o.max_rel)
                parts.append(f"{fn} (max relative {worst.max_rel:.2g} in {worst.output}, "
                             f"{worst.precision})")
            if self.added:
                parts.append("added " + ", ".join(self.added))
            if self.changes:
                parts.append(f"{len(self.changes)} manifest value(s): "
                             + ", ".join(c.split(":")[0] for c in self.changes[:6])
                             + (", ..." if len(self.changes) > 6 else ""))
            return f"{CHANGED}: " + "; ".join(parts)
        return f"{EQUIVALENT} (every common function within rounding, {self.samples} samples, " \
               f"{', '.join(self.precisions)})"

    def table(self) -> str:
        head = (f"{'function':<18} {'output':<14} {'precision':<9} {'max abs':>10} {'max rel':>10} "
                f"{'rounding':>9}  status")
        lines = [f"uvac diff {self.old} -> {self.new}: {self.samples} shared samples, "
                 f"precision {', '.join(self.precisions) or 'none in common'}", head, "-" * len(head)]
        for o in self.outputs:
            lines.append(f"{o.function:<18} {o.output:<14} {o.precision:<9} {o.max_abs:10.3g} "
                         f"{o.max_rel:10.3g} {o.bound:9.0e}  {'CHANGED' if o.changed else 'same'}")
        for title, items in (("functions added", self.added), ("functions removed", self.removed),
                             ("signatures changed", self.signature_changed),
                             ("incompatible", self.incompatible), ("manifest changes", self.changes),
                             ("notes (no effect on the computed values)", self.notes)):
            if items:
                lines.append(f"{title}:")
                lines += [f"  {x}" for x in items[:40]] + ([f"  ... {len(items) - 40} more"]
                                                           if len(items) > 40 else [])
        lines.append(f"verdict: {self.summary()}")
        return "\n".join(lines)


def _call(lib, f: dict, xin: dict, nominal: bool) -> dict:
    return lib.call(f["name"], **{p["name"]: xin[p["name"]] for p in f["inputs"]
                                  if not (nominal and p["name"] in PARAMETER_INPUTS)})


def _compare_functions(report: DiffReport, libs: dict, common: list[dict], samples,
                       manifest: dict) -> None:
    for precision, (old, new) in libs.items():
        for f in common:
            stats = {p["name"]: OutputDiff(function=f["name"], output=p["name"],
                                           precision=precision) for p in f["outputs"]}
            for k, (x, xc) in enumerate(samples):
                xin = xc if controller_samples(f["name"], manifest) else x
                a, b = _call(old, f, xin, k % 2 == 0), _call(new, f, xin, k % 2 == 0)
                for name, st in stats.items():
                    st.add(b[name], a[name])
            report.outputs += stats.values()


def _compare_allocation(report: DiffReport, libs: dict, man: dict, rng) -> None:
    thrusters = man["allocation"]["thrusters"]
    m = len(thrusters)
    lo = np.array([t["thrust_min"] for t in thrusters])
    hi = np.array([t["thrust_max"] for t in thrusters])
    n_max = np.array([t["model"]["n_max"] for t in thrusters])
    cases = {"allocate": ("f", [rng.normal(0, 30, 6) for _ in range(50)]),
             "thrust_to_command": ("n", [lo + rng.uniform(0, 1, m) * (hi - lo) for _ in range(50)]),
             "command_to_thrust": ("f", [rng.uniform(-1, 1, m) * n_max for _ in range(50)])}
    for precision, (old, new) in libs.items():
        for fn, (out, xs) in cases.items():
            st = OutputDiff(function=fn, output=out, precision=precision)
            for x in xs:
                st.add(new.map_vector(fn, x, m), old.map_vector(fn, x, m))
            report.outputs.append(st)


def compare(old_dir: Path, new_dir: Path, samples: int = 64, seed: int = 0,
            precisions=None, old_label=None, new_label=None) -> DiffReport:
    """Compare two generated folders (their manifests and compiled libraries)."""
    mo, mn = read_manifest(old_dir), read_manifest(new_dir)
    common_p = [p for p in ("double", "float") if p in mo["precisions"] and p in mn["precisions"]
                and (precisions is None or p in precisions)]
    report = DiffReport(old_label or str(old_dir), new_label or str(new_dir), samples, common_p)
    report.incompatible, report.changes, report.notes = manifest_changes(mo, mn)
    fo = {f["name"]: f for f in mo["functions"]}
    fnew = {f["name"]: f for f in mn["functions"]}
    report.added = [n for n in fnew if n not in fo]
    report.removed = [n for n in fo if n not in fnew]
    report.signature_changed = [n for n in fo if n in fnew and signature(fo[n]) != signature(fnew[n])]
    report.incompatible += [f"function {n} removed" for n in report.removed]
    report.incompatible += [f"function {n}: signature changed" for n in report.signature_changed]
    common = [fo[n] for n in fo if n in fnew and n not in report.signature_changed]
    libs = {p: (Library(old_dir, p), Library(new_dir, p)) for p in common_p}
    rng = np.random.default_rng(seed)
    _compare_functions(report, libs, common, list(sample_pairs(rng, samples, mo)), mo)
    if [t["name"] for t in mo["allocation"]["thrusters"]] == \
            [t["name"] for t in mn["allocation"]["thrusters"]]:
        _compare_allocation(report, libs, mo, rng)
    return report


def golden_verdict(spec, gen_dir: Path, samples: int = 32) -> str:
    """`uvac diff`'s verdict between a committed folder and a fresh regeneration of its spec."""
    with tempfile.TemporaryDirectory(prefix="uvac-golden-") as tmp:
        fresh = Path(tmp) / spec.name
        write_files(render(spec), fresh)
        if not (Path(gen_dir) / "manifest.json").is_file():
            return f"{INCOMPATIBLE}: {gen_dir} has no manifest.json"
        return compare(gen_dir, fresh, samples=samples).summary()


def is_generated_folder(path: Path) -> bool:
    path = Path(path)
    if not (path / "manifest.json").is_file():
        return False
    try:
        return "functions" in json.loads((path / "manifest.json").read_text())
    except (OSError, json.JSONDecodeError):
        return False
