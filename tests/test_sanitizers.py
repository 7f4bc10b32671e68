"""The loop and the generated code under AddressSanitizer + UndefinedBehaviorSanitizer and under
valgrind memcheck, over recorded mission ticks that include injected faults."""

from __future__ import annotations

import shutil
import subprocess

import pytest

from codegen.verify import targets as tg
from codegen.bindings.loop import RUNTIME_DIR


@pytest.fixture(scope="module")
def inputs(generated_dirs):
    return {v: tg.record_inputs(d) for v, d in generated_dirs.items()}


def _build(gen, precision, build, extra):
    build.mkdir(parents=True, exist_ok=True)
    exe = build / "pil"
    cmd = ["gcc", *tg.COMMON_FLAGS, "-g", *extra, f"-I{gen / precision}", f"-I{RUNTIME_DIR / 'include'}",
           f"-I{build}", *map(str, tg._sources(gen, precision)), str(tg.TARGET_DIR / "pil_main.c"),
           "-o", str(exe), "-lm"]
    subprocess.run(cmd, check=True, capture_output=True)
    return exe


@pytest.mark.parametrize("precision", ["double", "float"])
def test_asan_ubsan_clean(generated_dirs, inputs, vehicle, precision, tmp_path):
    rows, theta0 = inputs[vehicle]
    (tmp_path / "pil_vectors.h").write_text(tg.vectors_header(rows, theta0, precision))
    exe = _build(generated_dirs[vehicle], precision, tmp_path,
                 ["-fsanitize=address,undefined", "-fno-sanitize-recover=all", "-fno-omit-frame-pointer"])
    proc = subprocess.run([str(exe)], capture_output=True, text=True, timeout=300,
                          env={"ASAN_OPTIONS": "detect_leaks=1:abort_on_error=1", "UBSAN_OPTIONS": "print_stacktrace=1"})
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "runtime error" not in proc.stderr and "AddressSanitizer" not in proc.stderr
    assert len(tg.parse_outputs(proc.stdout)) == len(rows)


@pytest.mark.skipif(shutil.which("valgrind") is None, reason="valgrind not installed")
def test_valgrind_memcheck_clean(generated_dirs, inputs, tmp_path):
    from codegen.spec import DEFAULT_VEHICLE
    rows, theta0 = inputs[DEFAULT_VEHICLE]
    (tmp_path / "pil_vectors.h").write_text(tg.vectors_header(rows, theta0, "double"))
    exe = _build(generated_dirs[DEFAULT_VEHICLE], "double", tmp_path, ["-O1"])
    proc = subprocess.run(["valgrind", "--error-exitcode=3", "--leak-check=full", "--track-origins=yes",
                           str(exe)], capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "ERROR SUMMARY: 0 errors" in proc.stderr
