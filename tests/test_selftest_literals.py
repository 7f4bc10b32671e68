"""The folder's self-test probes every constant: a copy of the generated folder with one literal
of the double model code raised by 1 % fails `make check` (double), whichever literal it is:
the projection bounds of the adaptation, the wrap of the yaw error, the K_theta of a coupling
whose nominal is 0, every coefficient of the model.

`make test` corrupts a documented sample (the literals of the adaptation's projection, the
wrap, and every SAMPLE_STRIDE-th of the rest); `make test-slow` every literal of the file."""

from __future__ import annotations

import re
import shutil
import subprocess
from concurrent.futures import ThreadPoolExecutor

import pytest

from codegen import spec as specmod

LITERAL = re.compile(r"(?<![\w.])((?:\d+\.\d*|\.\d+)(?:[eE][+-]?\d+)?|\d+[eE][+-]?\d+)(?![\w.])")
SAMPLE_STRIDE = 25


def literals(text: str) -> list[tuple[int, int, str]]:
    """(start, end, text) of every non-zero decimal literal of the code lines (a 0 raised by
    1 % is still 0)."""
    out = []
    for m in LITERAL.finditer(text):
        line = text[text.rfind("\n", 0, m.start()) + 1:text.find("\n", m.end())]
        if not line.lstrip().startswith(("#", "/*", "*", "//")) and float(m.group(1)) != 0:
            out.append((m.start(), m.end(), m.group(1)))
    return out


def function_of(text: str, at: int) -> str:
    """The generated function (casadi_fN) a position of the model code is in."""
    i = text.rfind("static int casadi_f", 0, at)
    return text[i + len("static int "):text.find("(", i)] if i >= 0 else "-"


def survivors(folder, sites, root, workers: int = 2) -> list[str]:
    """The literals whose 1 % corruption `make check` (double) does not notice, each in a copy
    of the folder under root (one per worker)."""
    prefix = folder.name
    model = f"double/{prefix}_model.c"
    text = (folder / model).read_text()
    copies = []
    for w in range(workers):
        copy = root / f"literal-{w}" / prefix
        shutil.copytree(folder, copy, ignore=shutil.ignore_patterns("build"))
        copies.append(copy)

    def work(w):
        missed = []
        for start, end, lit in sites[w::workers]:
            (copies[w] / model).write_text(text[:start] + repr(float(lit) * 1.01) + text[end:])
            run = subprocess.run(["make", "-s", "-C", str(copies[w]), "check", "PRECISION=double",
                                  "CFLAGS=-O0"], capture_output=True, text=True)
            if run.returncode == 0:
                missed.append(f"{lit} at {start} in {function_of(text, start)}")
        return missed

    with ThreadPoolExecutor(workers) as pool:
        return [m for found in pool.map(work, range(workers)) for m in found]


@pytest.fixture(scope="module")
def model(generated_dirs):
    folder = generated_dirs[specmod.DEFAULT_VEHICLE]
    text = (folder / "double" / f"{folder.name}_model.c").read_text()
    return folder, text, literals(text)


def _adaptation(text: str, prefix: str) -> str:
    """The name of the generated function of the adaptation (27) in the model code."""
    at = text.index(f"int {prefix}_adaptation_casadi(")
    return text[text.index("return casadi_f", at) + len("return "):text.index("(arg", at)]


def test_a_sample_of_corrupted_literals_fails_make_check(model, tmp_path):
    folder, text, sites = model
    adaptation = _adaptation(text, folder.name)
    bounds = [s for s in sites if function_of(text, s[0]) == adaptation]
    wrap = [s for s in sites if s[2].startswith(("6.2831853071795862", "3.1415926535897931"))]
    sample = sorted(set(bounds[::4] + wrap[:2] + sites[::SAMPLE_STRIDE]))
    assert len(bounds) > 40 and len(wrap) >= 2 and len(sample) >= 20
    missed = survivors(folder, sample, tmp_path)
    assert not missed, f"{len(missed)} of {len(sample)} corrupted literals pass make check: {missed}"


def test_every_corrupted_literal_fails_make_check(model, tmp_path):
    folder, _, sites = model
    missed = survivors(folder, sites, tmp_path)
    assert not missed, f"{len(missed)} of {len(sites)} corrupted literals pass make check: {missed}"
