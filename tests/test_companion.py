"""The companion computer's build (issue 33, item 4): the folder's own `make check` built with
aarch64-linux-gnu-gcc and run under qemu-aarch64, in double and float, with the same checks as
on the host; `uvac report`'s aarch64 rows come from the same functions
(codegen/verify/companion.py)."""

from __future__ import annotations

import json
import shutil
import subprocess

import pytest

from codegen import spec as specmod
from codegen.verify import companion

MISSING = companion.companion_missing()
pytestmark = pytest.mark.skipif(MISSING is not None, reason=f"aarch64 build: {MISSING}")


@pytest.fixture(scope="module")
def folder(generated_dirs, tmp_path_factory):
    """A copy of the default vehicle's folder (its build/ left behind)."""
    gen = tmp_path_factory.mktemp("companion") / "v"
    shutil.copytree(generated_dirs[specmod.DEFAULT_VEHICLE], gen,
                    ignore=shutil.ignore_patterns("build"))
    return gen


def test_make_check_passes_under_qemu_aarch64_in_double_and_float(folder, tmp_path):
    """The section `uvac report` writes: both precisions built for aarch64, every check the
    host's program has passes, the size measured."""
    lines, runs = companion.companion_section(folder, tmp_path)
    text = "\n".join(lines)
    print(text)
    host = subprocess.run(["make", "--no-print-directory", "-C", str(folder), "check",
                           f"BUILD_DIR={tmp_path / 'host'}"], capture_output=True, text=True)
    assert host.returncode == 0, host.stdout[-2000:]
    man = json.loads((folder / "manifest.json").read_text())
    checks = len(man["functions"]) + 3      # every function, then the loop's tau, n and flags
    assert host.stdout.count(f"{checks} passed, 0 failed") == 2
    assert sorted(r.precision for r in runs) == sorted(companion.PRECISIONS)
    for run in runs:
        assert run.ok and run.passed == len(run.rows) == checks and not run.failures, run.output
        row = next(line for line in lines if f"| {run.precision} | " in line)
        text_bytes = int(row.split("|")[3].split()[0])
        assert 10_000 < text_bytes < 500_000 and f"| {checks} | 0 |" in row   # tens of KB
        program = companion.check_program(folder, tmp_path / "aarch64" / "check", run.precision)
        assert companion.elf_machine(program) == companion.EM_AARCH64   # not the host's build


def test_the_section_says_why_when_the_tools_are_missing(folder, tmp_path, monkeypatch):
    monkeypatch.setattr(companion.shutil, "which", lambda tool: None)
    lines, runs = companion.companion_section(folder, tmp_path)
    assert runs == [] and any(line.startswith("Skipped: aarch64-linux-gnu-gcc not found")
                              for line in lines)


def test_a_corrupted_vector_fails_on_aarch64_too(folder, tmp_path):
    bad = tmp_path / "bad"
    shutil.copytree(folder, bad)
    vectors = bad / "test" / "vectors.h"
    text = vectors.read_text()
    start = text.index("{", text.index("vec_mass_matrix_out[")) + 1    # the table's "= {"
    start = text.index("{", start) + 1                                  # its first row
    end = text.index(",", start)
    value = float.fromhex(text[start:end]) if "0x" in text[start:end] else float(text[start:end])
    assert value != 0.0
    vectors.write_text(text[:start] + repr(value * 1.01) + text[end:])  # M_11 1 % off
    runs = companion.check_companion(bad, tmp_path / "a64")
    assert all(r.returncode != 0 for r in runs)
    assert all(r.failed >= 1 for r in runs) and all(r.failures for r in runs)
