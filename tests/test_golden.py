"""Rung 5: the committed generated/ folder is exactly what the tool generates now."""

from __future__ import annotations

import difflib
import os
import subprocess
import sys
from pathlib import Path

import pytest

from codegen import spec as specmod
from codegen.verify.generation import render_folder

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("name", specmod.shipped_vehicles())
def test_committed_generated_folder_is_current(name):
    files = render_folder(specmod.load_spec(name))   # the code and the oracle's vectors
    committed = ROOT / "generated" / name
    problems = []
    for rel, text in sorted(files.items()):
        path = committed / rel
        old = path.read_text() if path.is_file() else None
        if old != text:
            diff = "".join(list(difflib.unified_diff((old or "").splitlines(True), text.splitlines(True),
                                                     f"committed/{rel}", f"regenerated/{rel}"))[:40])
            problems.append(f"{rel}: {'missing' if old is None else 'differs'}\n{diff}")
    tracked = {str(p.relative_to(committed)) for p in committed.rglob("*")
               if p.is_file() and "build" not in p.relative_to(committed).parts}
    extra = tracked - set(files)
    if extra:
        problems.append(f"files not produced by the generator: {sorted(extra)}")
    assert not problems, "run `make golden` and commit:\n" + "\n".join(problems)


def test_generation_is_deterministic_across_processes(tmp_path):
    """Byte-identical output from two processes with different hash seeds."""
    outputs = []
    for seed in ("1", "2"):
        out = tmp_path / seed
        env = dict(os.environ, PYTHONHASHSEED=seed)
        subprocess.run([sys.executable, "-m", "codegen.cli", "generate", specmod.DEFAULT_VEHICLE,
                        "-o", str(out)], check=True, env=env, capture_output=True, cwd=ROOT)
        outputs.append({str(p.relative_to(out)): p.read_bytes() for p in sorted(out.rglob("*")) if p.is_file()})
    assert outputs[0] == outputs[1]
    assert len(outputs[0]) >= 10
